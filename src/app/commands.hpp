#pragma once
/// Subcommands of the `linkfem` program. Each returns the process exit code.
namespace linkfem {

/// `linkfem DECK [-o OUTDIR] [PETSc options]`: run the analysis a deck describes.
int run_deck_command(int argc, char** argv);

/// `linkfem pack --n N --seed S [--radius R] --out FILE`: make a jammed periodic packing.
int pack_command(int argc, char** argv);

/// `linkfem --list`: print the registered materials and elements.
int list_command(int argc, char** argv);

}  // namespace linkfem
