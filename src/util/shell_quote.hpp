#pragma once
/// Commands printed for a person to paste (a restart hint) must survive the shell.
#include <string>

namespace linkfem {

/// `word` as one POSIX shell word: unchanged when it holds only characters the
/// shell takes literally, else in single quotes.
std::string shell_quoted(const std::string& word);

}  // namespace linkfem
