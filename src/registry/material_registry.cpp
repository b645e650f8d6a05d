#include "registry/material_registry.hpp"

namespace linkfem {

MaterialRegistry& MaterialRegistry::instance() {
  static MaterialRegistry registry;  // constructed on first use: safe during static initialisation
  return registry;
}

std::unique_ptr<LinkMaterial> MaterialFactory::create(const ParamValues& v, int id, const SourceLoc& where) const {
  auto failed = [&](const std::string& what) {
    return InputError(where, "Material " + std::to_string(id) + " (" + name +
                                 (origin == "built-in" ? std::string() : ", from plug-in '" + origin + "'") +
                                 "): its constructor failed: " + what);
  };
  try {
    return make(v);
  } catch (const InputError&) {
    throw;  // already names the record and the key
  } catch (const std::exception& e) {
    throw failed(e.what());
  } catch (...) {
    throw failed("an exception that is not a std::exception");
  }
}

bool register_material_or_die(MaterialFactory f) { return register_or_die(MaterialRegistry::instance(), std::move(f)); }

}  // namespace linkfem
