#pragma once
/// Registry of link elements keyed by name. One line at the end of an element's
/// .cpp registers it: LINKFEM_REGISTER_ELEMENT(PeriodicLink, "PeriodicLink");
/// the class provides `static std::unique_ptr<LinkElement> make(const LinkSpec&)`.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "registry/registry.hpp"
#include "elements/link_element.hpp"

namespace linkfem {

/// Everything an element needs to be built from the link graph.
struct LinkSpec {
  Index i = 0, j = 0;              ///< particle nodes
  Vec3 branch = Vec3::Zero();      ///< x_j + k∘C − x_i
  Eigen::Vector3i shift = Eigen::Vector3i::Zero();  ///< image shift k
  double area = 0;                 ///< facet area A
  std::optional<Vec3> facet;       ///< facet point − x_i (none: the midpoint)
  Vec3 cell = Vec3::Zero();        ///< cell sides C
  Index control_node = -1;         ///< node of the macroscopic strains
};

struct ElementFactory {
  std::string name;
  std::string origin = "built-in";
  std::function<std::unique_ptr<LinkElement>(const LinkSpec&)> make;
};

class ElementRegistry : public Registry<ElementFactory> {
 public:
  static ElementRegistry& instance();

 private:
  ElementRegistry() : Registry("element") {}
};

bool register_element_or_die(ElementFactory f);

}  // namespace linkfem

#define LINKFEM_REGISTER_ELEMENT(Class, Name)                                \
  static const bool linkfem_registered_element_##Class [[maybe_unused]] = \
      ::linkfem::register_element_or_die({Name, "built-in", &Class::make})
