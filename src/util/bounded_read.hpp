#pragma once
/// Every input file is read through this bound, whatever it is: a regular file
/// is refused by its size, anything else (/dev/zero, a pipe, a device) by
/// what it gave once that passes the limit, so no input can exhaust memory.
#include <string>

#include "util/error.hpp"

namespace linkfem {

/// The whole of `path`, or InputError at `where` (cannot open, a folder, more
/// than max_bytes; the message says how to raise the limit).
std::string read_bounded(const std::string& path, size_t max_bytes, const SourceLoc& where);

}  // namespace linkfem
