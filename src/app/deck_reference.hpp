#pragma once
/// The deck and command-line reference (docs/deck-reference.md) as Markdown, made
/// from the declarations the parsers use: `linkfem --list --markdown`.
#include <string>

namespace linkfem {

/// Every record with its keys (type, default, range, unit), the registered
/// materials, elements and analyses, the -linkfem_* options and the
/// subcommands' flags. Plug-ins loaded before the call are included.
std::string deck_reference_markdown();

}  // namespace linkfem
