#pragma once
/// Errors a person can act on: every input error carries file:line:col.
#include <stdexcept>
#include <string>
#include <vector>

namespace linkfem {

/// A place in an input file (1-based line and column; 0 = unknown).
struct SourceLoc {
  std::string file;
  int line = 0;
  int col = 0;
  /// "file:line:col" (parts that are unknown are left out).
  std::string str() const;
};

/// Bad user input (deck, packing file, command line). Thrown during set-up only,
/// caught by the command-line front end, printed as "file:line:col: message".
class InputError : public std::runtime_error {
 public:
  InputError(SourceLoc loc, const std::string& message);
  explicit InputError(const std::string& message);
  const SourceLoc& loc() const { return loc_; }
  const std::string& message() const { return message_; }

 private:
  SourceLoc loc_;
  std::string message_;
};

/// " (did you mean 'x'?)" for the closest candidate within a small edit
/// distance, or "" when none is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// Levenshtein distance (used for suggestions).
int edit_distance(const std::string& a, const std::string& b);

}  // namespace linkfem
