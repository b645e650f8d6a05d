#include "registry/material_registry.hpp"

#include "registry/plugin_material.hpp"

namespace linkfem {

MaterialRegistry& MaterialRegistry::instance() {
  static MaterialRegistry registry;  // constructed on first use: safe during static initialisation
  return registry;
}

std::unique_ptr<LinkMaterial> MaterialFactory::create(const ParamValues& v, int id, const SourceLoc& where) const {
  const bool builtin = origin == "built-in";
  const std::string who = "Material " + std::to_string(id) + " (" + name +
                          (builtin ? std::string() : ", from plug-in '" + origin + "'") + ")";
  auto failed = [&](const std::string& what) { return InputError(where, who + ": its constructor failed: " + what); };
  try {
    std::unique_ptr<LinkMaterial> m = make(v);
    if (builtin) return m;
    // What the plug-in throws later (in evaluate() inside a Newton iteration)
    // names this record too.
    return std::make_unique<PluginMaterial>(std::move(m), where.str() + ": " + who);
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
