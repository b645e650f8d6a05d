#pragma once
/// Registry of link materials keyed by their deck name. Built-in materials and
/// plug-ins register the same way: one line at the end of the material's .cpp,
///   LINKFEM_REGISTER_MATERIAL(LinkElastic, "LinkElastic");
/// The class provides `static ParamSpec params();` and a constructor taking
/// `const ParamValues&`. Duplicate names are an error.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "deck/params.hpp"
#include "materials/link_material.hpp"

namespace linkfem {

struct MaterialFactory {
  std::string name;
  std::string origin = "built-in";  ///< "built-in" or the plug-in path
  std::function<ParamSpec()> params;
  std::function<std::unique_ptr<LinkMaterial>(const ParamValues&)> make;

  /// make(v) for the deck's Material `id` at `where`: a constructor that
  /// throws something other than an InputError (a plug-in's std::runtime_error)
  /// becomes an InputError naming the record, the material and its plug-in.
  /// A plug-in's material comes wrapped in a PluginMaterial, so that what it
  /// throws later names the same three.
  std::unique_ptr<LinkMaterial> create(const ParamValues& v, int id, const SourceLoc& where) const;

  template <class M>
  static MaterialFactory of(const std::string& name) {
    return {name, "built-in", [] { return M::params(); },
            [](const ParamValues& v) { return std::make_unique<M>(v); }};
  }
};

class MaterialRegistry : public Registry<MaterialFactory> {
 public:
  static MaterialRegistry& instance();

 private:
  MaterialRegistry() : Registry("material") {}
};

/// Used by the registration macro: adds, or prints the clash and exits.
bool register_material_or_die(MaterialFactory f);

}  // namespace linkfem

#define LINKFEM_REGISTER_MATERIAL(Class, Name)                               \
  static const bool linkfem_registered_material_##Class [[maybe_unused]] = \
      ::linkfem::register_material_or_die(::linkfem::MaterialFactory::of<Class>(Name))
