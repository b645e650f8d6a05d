// `linkfem --list [--plugin LIB]... [--markdown]`: what is registered, with each
// class's parameters and where it comes from ("built-in" or the plug-in's path);
// --markdown prints the reference of docs/deck-reference.md instead.
#include <cstdio>
#include <string>

#include "app/command_line.hpp"
#include "app/commands.hpp"
#include "app/deck_reference.hpp"
#include "registry/analysis_registry.hpp"
#include "registry/element_registry.hpp"
#include "registry/material_registry.hpp"
#include "registry/plugin_loader.hpp"

namespace linkfem {

namespace {

struct ListCommandLine {
  bool markdown = false;
};

CommandSpec list_spec(ListCommandLine& cl) {
  return {"--list",
          "linkfem --list [--plugin LIB]... [--markdown]",
          "The registered materials, elements and analyses with their keys and where each comes from.",
          {{"--plugin", "LIB", "", "list a plug-in's materials with the built-in ones; repeatable",
            [](const std::string& v) { find_and_load_plugin(v, "", SourceLoc{}); }},
           {"--markdown", "", "", "print this reference (docs/deck-reference.md) instead",
            [&cl](const std::string&) { cl.markdown = true; }}},
          ""};
}

}  // namespace

int list_command(int argc, char** argv) {
  // argv[0] is "--list"; the plug-ins named here are listed with the built-ins.
  ListCommandLine cl;
  try {
    if (!parse_command_line(list_spec(cl), argc, argv)) return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "linkfem: error: %s\n", e.what());
    return 1;
  }
  const bool markdown = cl.markdown;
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

CommandText list_command_text() {
  ListCommandLine cl;
  return describe(list_spec(cl));
}

}  // namespace linkfem
