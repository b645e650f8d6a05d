#include "registry/element_registry.hpp"

namespace linkfem {

ElementRegistry& ElementRegistry::instance() {
  static ElementRegistry registry;  // constructed on first use: safe during static initialisation
  return registry;
}

bool register_element_or_die(ElementFactory f) { return register_or_die(ElementRegistry::instance(), std::move(f)); }

}  // namespace linkfem
