// The `linkfem` command: dispatches to a subcommand (src/app/).
#include <cstdio>
#include <cstring>
#include <string>

#include "app/commands.hpp"

static void usage() {
  std::printf(
      "LinkFEM %s: particle models of solids on PETSc\n\n"
      "usage:\n"
      "  linkfem DECK [-o OUTDIR] [--plugin LIB]... [--restart CKPT] [--overwrite] [PETSc options]\n"
      "                                              run the analysis described by a deck;\n"
      "                                              an output folder holding an earlier run is\n"
      "                                              refused unless --overwrite (which removes\n"
      "                                              that run's files); --restart continues a\n"
      "                                              quasistatic run in its checkpoint's folder;\n"
      "                                              --plugin loads a material plug-in\n"
      "                                              (also: the deck's Plugin records; search\n"
      "                                              path: LINKFEM_PLUGIN_PATH, ':'-separated)\n"
      "  linkfem pack --n N --seed S [--radius R] --out FILE\n"
      "                                              make a jammed periodic packing\n"
      "  linkfem sweep --n LIST --seeds LIST --ratio LIST --ksr LIST --out FILE.csv\n"
      "                                              micro-macro study, one CSV row per run\n"
      "  linkfem calibrate --E E --nu NU --ratio I_R [--n N --seeds K] [--json]\n"
      "                                              k_N, k_S that give the target E, nu\n"
      "  linkfem --list [--plugin LIB]...            list registered materials and elements\n"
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
  if (cmd == "sweep") return linkfem::sweep_command(argc - 1, argv + 1);
  if (cmd == "calibrate") return linkfem::calibrate_command(argc - 1, argv + 1);
  return linkfem::run_deck_command(argc, argv);
}
