#include "registry/material_registry.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace linkfem {

MaterialRegistry& MaterialRegistry::instance() {
  static MaterialRegistry registry;  // constructed on first use: safe during static init
  return registry;
}

void MaterialRegistry::add(MaterialFactory f) {
  auto it = factories_.find(f.name);
  if (it != factories_.end())
    throw std::runtime_error("material '" + f.name + "' from " + f.origin +
                             " is already registered (by " + it->second.origin + ")");
  const std::string key = f.name;
  factories_.emplace(key, std::move(f));
}

const MaterialFactory* MaterialRegistry::find(const std::string& name) const {
  auto it = factories_.find(name);
  return it == factories_.end() ? nullptr : &it->second;
}

std::vector<std::string> MaterialRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories_) out.push_back(name);
  return out;
}

bool register_material_or_die(MaterialFactory f) {
  try {
    MaterialRegistry::instance().add(std::move(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linkfem: fatal: %s\n", e.what());
    std::exit(2);
  }
  return true;
}

}  // namespace linkfem
