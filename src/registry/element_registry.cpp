#include "registry/element_registry.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace linkfem {

ElementRegistry& ElementRegistry::instance() {
  static ElementRegistry registry;
  return registry;
}

void ElementRegistry::add(ElementFactory f) {
  auto it = factories_.find(f.name);
  if (it != factories_.end())
    throw std::runtime_error("element '" + f.name + "' from " + f.origin + " is already registered (by " +
                             it->second.origin + ")");
  const std::string key = f.name;
  factories_.emplace(key, std::move(f));
}

const ElementFactory* ElementRegistry::find(const std::string& name) const {
  auto it = factories_.find(name);
  return it == factories_.end() ? nullptr : &it->second;
}

std::vector<std::string> ElementRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories_) out.push_back(name);
  return out;
}

bool register_element_or_die(ElementFactory f) {
  try {
    ElementRegistry::instance().add(std::move(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linkfem: fatal: %s\n", e.what());
    std::exit(2);
  }
  return true;
}

}  // namespace linkfem
