#pragma once
/// Internal to src/deck: how tokens and numbers are quoted in messages.
#include <string>

#include "deck/record.hpp"

namespace linkfem::deck_detail {

/// "word 'kn'", "number -1", "string \"out\"": what a message says was found.
std::string describe(const Token& t);

/// A number as a person would write it (up to 10 significant digits).
std::string format_number(double v);

}  // namespace linkfem::deck_detail
