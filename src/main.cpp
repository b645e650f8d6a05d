// The `linkfem` command: dispatches to a subcommand (src/app/).
#include <cstdio>
#include <cstring>
#include <string>

#include "app/commands.hpp"

static void usage() {
  std::printf(
      "LinkFEM %s: particle models of solids on PETSc\n\n"
      "usage:\n"
      "  linkfem DECK [-o OUTDIR] [PETSc options]   run the analysis described by a deck\n"
      "  linkfem pack --n N --seed S [--radius R] --out FILE\n"
      "                                              make a jammed periodic packing\n"
      "  linkfem --list                              list registered materials and elements\n"
      "  linkfem --help | --version\n",
      LINKFEM_VERSION);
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
  return linkfem::run_deck_command(argc, argv);
}
