#pragma once
/// LinkFEM's own PETSc-style options (-linkfem_*, declared in
/// util/linkfem_option.hpp) on a command line: checked before any work, so that
/// a misspelt name or a value out of range (-1, nan, 1e300) stops the run at
/// once instead of making it diverge later; and their table for the reference.
#include <string>
#include <vector>

#include "app/command_line.hpp"

namespace linkfem {

/// Throws InputError for a word of `args` that names an unknown -linkfem_
/// option (with a suggestion) or gives a known one a malformed value.
/// `args`: the command line's options and values as PETSc sees them.
void check_linkfem_options(const std::vector<std::string>& args);

/// The table as a command line's declarations (no setters: the components read
/// the options database), for the reference.
CommandSpec linkfem_options_spec();

/// The --help line of one -linkfem_ option (for the usage text of the command it steers).
std::string linkfem_option_help(const std::string& name);

/// The names of every -linkfem_ option (for the usage text and suggestions).
std::vector<std::string> linkfem_option_names();

}  // namespace linkfem
