#pragma once
/// How a declared parameter reads in text: `linkfem --list` and the reference.
#include <string>

#include "deck/params.hpp"

namespace linkfem {

std::string type_name(const ParamDecl& d);     ///< "real", "integer[3]", "word", ...
std::string range_text(const ParamDecl& d);    ///< ">= 1 and <= 10", "" if unbounded
std::string default_text(const ParamDecl& d);  ///< "required", "1e-8", "\"out\"", "" if none

}  // namespace linkfem
