#pragma once
/// Subcommands of the `linkfem` program. Each returns the process exit code.
#include "app/command_line.hpp"

namespace linkfem {

/// `linkfem DECK [-o OUTDIR] [PETSc options]`: run the analysis a deck describes.
int run_deck_command(int argc, char** argv);

/// `linkfem pack --n N --seed S [--radius R] --out FILE`: make a jammed periodic packing.
int pack_command(int argc, char** argv);

/// `linkfem sweep --n LIST --seeds LIST --ratio LIST --ksr LIST --out FILE.csv`: the
/// micro-macro study, one CSV row per homogenization, resumable (src/analysis/sweep.hpp).
int sweep_command(int argc, char** argv);

/// `linkfem calibrate --E E --nu NU --ratio I_R [--n N --seeds K] [--json]`: link
/// stiffnesses k_N, k_S that reproduce E, nu (src/analysis/calibrate.hpp).
int calibrate_command(int argc, char** argv);

/// `linkfem --list [--plugin LIB]... [--markdown]`: print the registered materials,
/// elements and analyses; --markdown: the whole reference (docs/deck-reference.md).
int list_command(int argc, char** argv);

/// The command lines as the parsers declare them (app/command_line.hpp), for
/// `linkfem --help` and the reference, in the order `linkfem --help` lists them.
CommandText deck_command_text();
CommandText pack_command_text();
CommandText sweep_command_text();
CommandText calibrate_command_text();
CommandText list_command_text();

}  // namespace linkfem
