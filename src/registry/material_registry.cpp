#include "registry/material_registry.hpp"

namespace linkfem {

MaterialRegistry& MaterialRegistry::instance() {
  static MaterialRegistry registry;  // constructed on first use: safe during static initialisation
  return registry;
}

bool register_material_or_die(MaterialFactory f) { return register_or_die(MaterialRegistry::instance(), std::move(f)); }

}  // namespace linkfem
