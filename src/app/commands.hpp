#pragma once
/// Subcommands of the `linkfem` program. Each returns the process exit code.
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

/// The usage texts of pack, sweep and calibrate (their --help), for the reference.
const char* pack_usage();
const char* sweep_usage();
const char* calibrate_usage();

}  // namespace linkfem
