#include "util/error.hpp"

#include <algorithm>

namespace linkfem {

std::string SourceLoc::str() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && col > 0) s += ":" + std::to_string(col);
  return s;
}

static std::string with_loc(const SourceLoc& loc, const std::string& message) {
  if (loc.file.empty() && loc.line == 0) return message;
  return loc.str() + ": " + message;
}

InputError::InputError(SourceLoc loc, const std::string& message)
    : std::runtime_error(with_loc(loc, message)), loc_(std::move(loc)), message_(message) {}

InputError::InputError(const std::string& message)
    : std::runtime_error(message), message_(message) {}

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string* best = nullptr;
  int best_d = 0;
  for (const auto& c : candidates) {
    const int d = edit_distance(word, c);
    if (!best || d < best_d) { best = &c; best_d = d; }
  }
  const int limit = std::max<int>(2, static_cast<int>(word.size()) / 3);
  if (!best || best_d > limit) return "";
  return " (did you mean '" + *best + "'?)";
}

}  // namespace linkfem
