// The `linkfem` command: dispatches to a subcommand (src/app/).
#include <cstdio>
#include <cstring>
#include <string>

#include "app/commands.hpp"

static void usage() {
  std::printf("LinkFEM %s: particle models of solids on PETSc\n\nusage:\n", LINKFEM_VERSION);
  for (const auto& t : {linkfem::deck_command_text(), linkfem::pack_command_text(), linkfem::sweep_command_text(),
                        linkfem::calibrate_command_text(), linkfem::list_command_text()})
    std::printf("  %s\n      %s\n", t.synopsis.c_str(), t.summary.c_str());
  std::printf("  linkfem --help | --version\n\n"
              "Each command's --help lists its options; all of them: docs/deck-reference.md.\n");
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage();
    return argc < 2 ? 1 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "--version") { std::printf("linkfem %s\n", LINKFEM_VERSION); return 0; }
  if (cmd == "--list") return linkfem::list_command(argc - 1, argv + 1);
  if (cmd == "pack") return linkfem::pack_command(argc - 1, argv + 1);
  if (cmd == "sweep") return linkfem::sweep_command(argc - 1, argv + 1);
  if (cmd == "calibrate") return linkfem::calibrate_command(argc - 1, argv + 1);
  return linkfem::run_deck_command(argc, argv);
}
