// `linkfem --list`: what is registered, with each class's parameters.
#include <cstdio>

#include "app/commands.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/element_registry.hpp"
#include "registry/material_registry.hpp"

namespace linkfem {

int list_command(int, char**) {
  std::printf("Materials:\n");
  for (const auto& name : MaterialRegistry::instance().names()) {
    const auto* f = MaterialRegistry::instance().find(name);
    std::printf("  %s  [%s]\n%s", name.c_str(), f->origin.c_str(), f->params().describe("      ").c_str());
  }
  std::printf("Elements:\n");
  for (const auto& name : ElementRegistry::instance().names())
    std::printf("  %s  [%s]\n", name.c_str(), ElementRegistry::instance().find(name)->origin.c_str());
  std::printf("Analyses:\n");
  for (const auto& name : AnalysisRegistry::instance().names()) {
    const auto* f = AnalysisRegistry::instance().find(name);
    std::printf("  %s  - %s\n%s", name.c_str(), f->doc.c_str(), f->params().describe("      ").c_str());
  }
  return 0;
}

}  // namespace linkfem
