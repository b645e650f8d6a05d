#pragma once
/// The deck as tokens: one record per line, `Keyword [id] key value ...`, '#' comments.
#include <string>
#include <vector>

#include "util/error.hpp"

namespace linkfem {

struct Token {
  enum class Kind { Word, Number, String };
  Kind kind = Kind::Word;
  std::string text;   ///< as written (a String token without its quotes)
  double number = 0;  ///< value of a Number token
  SourceLoc loc;
};

struct Record {
  Token keyword;              ///< first word of the line
  std::vector<Token> args;    ///< everything after it, up to the end of line or '#'
  const SourceLoc& loc() const { return keyword.loc; }
};

/// The whole deck: its path (for messages and for resolving relative paths),
/// its text (kept for provenance) and its records in file order.
struct Deck {
  std::string path;
  std::string text;
  std::vector<Record> records;
};

/// Split deck text into records. Throws InputError with file:line:col for
/// binary garbage, an unterminated string, or a malformed number.
std::vector<Record> tokenize_deck(const std::string& text, const std::string& path);

/// Read and tokenize a deck file. Throws InputError if the file cannot be read
/// or is larger than max_bytes (a limit the user can raise).
Deck read_deck(const std::string& path, size_t max_bytes = size_t(64) << 20);

}  // namespace linkfem
