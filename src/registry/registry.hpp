#pragma once
/// The name → factory map behind the material, element and analysis registries.
/// A Factory has `name` and `origin` ("built-in" or a plug-in path). Duplicate
/// names are an error naming both origins.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace linkfem {

template <class Factory>
class Registry {
 public:
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  /// Throws std::runtime_error on a duplicate name.
  void add(Factory f) {
    auto it = factories_.find(f.name);
    if (it != factories_.end())
      throw std::runtime_error(kind_ + " '" + f.name + "' from " + f.origin + " is already registered (by " +
                               it->second.origin + ")");
    const std::string key = f.name;
    factories_.emplace(key, std::move(f));
  }

  const Factory* find(const std::string& name) const {
    auto it = factories_.find(name);
    return it == factories_.end() ? nullptr : &it->second;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : factories_) out.push_back(entry.first);
    return out;
  }

 private:
  std::string kind_;
  std::map<std::string, Factory> factories_;
};

/// For static registrars (built-in classes): add, or print the clash and exit,
/// since there is no caller to report to during static initialisation.
template <class R, class Factory>
bool register_or_die(R& registry, Factory f) {
  try {
    registry.add(std::move(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linkfem: fatal: %s\n", e.what());
    std::exit(2);
  }
  return true;
}

}  // namespace linkfem
