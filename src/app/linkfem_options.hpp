#pragma once
/// LinkFEM's own PETSc-style options (-linkfem_*): the one table of their names,
/// kinds and ranges, checked before any work so that a misspelt name or a value
/// out of range (-1, nan, 1e300) stops the run at once instead of making it
/// diverge later. The components read them where they are used; this table
/// only guarantees that whatever they read is valid.
#include <string>
#include <vector>

namespace linkfem {

/// Throws InputError for a word of `args` that names an unknown -linkfem_
/// option (with a suggestion) or gives a known one a malformed value.
/// `args`: the command line's options and values as PETSc sees them.
void check_linkfem_options(const std::vector<std::string>& args);

/// The names of every -linkfem_ option (for the usage text and suggestions).
std::vector<std::string> linkfem_option_names();

}  // namespace linkfem
