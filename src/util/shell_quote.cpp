#include "util/shell_quote.hpp"

namespace linkfem {

std::string shell_quoted(const std::string& word) {
  static const char* literal = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=+,@%-";
  if (!word.empty() && word.find_first_not_of(literal) == std::string::npos) return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);  // ' ends, \' , ' reopens
  return q + "'";
}

}  // namespace linkfem
