// `linkfem --list [--plugin LIB]... [--markdown]`: what is registered, with each
// class's parameters and where it comes from ("built-in" or the plug-in's path);
// --markdown prints the reference of docs/deck-reference.md instead.
#include <cstdio>
#include <string>

#include "app/commands.hpp"
#include "app/deck_reference.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/element_registry.hpp"
#include "registry/material_registry.hpp"
#include "registry/plugin_loader.hpp"

namespace linkfem {

int list_command(int argc, char** argv) {
  // argv[0] is "--list"; the plug-ins named here are listed with the built-ins.
  bool markdown = false;
  try {
    for (int a = 1; a < argc; ++a) {
      const std::string s = argv[a];
      if (s == "--markdown") {
        markdown = true;
        continue;
      }
      if (s != "--plugin" || a + 1 >= argc)
        throw InputError("linkfem --list accepts only '--plugin LIB' and '--markdown', got '" + s + "'");
      find_and_load_plugin(argv[++a], "", SourceLoc{});
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "linkfem: error: %s\n", e.what());
    return 1;
  }
  if (markdown) {
    std::fputs(deck_reference_markdown().c_str(), stdout);
    return 0;
  }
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
