#include "registry/analysis_registry.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace linkfem {

AnalysisRegistry& AnalysisRegistry::instance() {
  static AnalysisRegistry registry;
  return registry;
}

void AnalysisRegistry::add(AnalysisFactory f) {
  if (factories_.count(f.name)) throw std::runtime_error("analysis '" + f.name + "' is already registered");
  const std::string key = f.name;
  factories_.emplace(key, std::move(f));
}

const AnalysisFactory* AnalysisRegistry::find(const std::string& name) const {
  auto it = factories_.find(name);
  return it == factories_.end() ? nullptr : &it->second;
}

std::vector<std::string> AnalysisRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, f] : factories_) out.push_back(name);
  return out;
}

bool register_analysis_or_die(AnalysisFactory f) {
  try {
    AnalysisRegistry::instance().add(std::move(f));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linkfem: fatal: %s\n", e.what());
    std::exit(2);
  }
  return true;
}

}  // namespace linkfem
