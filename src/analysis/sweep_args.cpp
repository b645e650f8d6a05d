#include "analysis/sweep_args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "util/error.hpp"

namespace linkfem {

double parse_double(const std::string& opt, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError(opt + " expects a number, found '" + s + "'");
  return v;
}

std::int64_t parse_integer(const std::string& opt, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || v < 0)
    throw InputError(opt + " expects a non-negative integer, found '" + s + "'");
  return v;
}

namespace {
std::vector<std::string> split(const std::string& opt, const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    if (item.empty()) throw InputError(opt + ": empty entry in the list '" + text + "'");
    out.push_back(item);
  }
  if (out.empty()) throw InputError(opt + " expects a comma-separated list, found '" + text + "'");
  return out;
}
}  // namespace

std::vector<std::string> parse_word_list(const std::string& opt, const std::string& text) { return split(opt, text); }

std::vector<double> parse_double_list(const std::string& opt, const std::string& text) {
  std::vector<double> v;
  for (const auto& s : split(opt, text)) v.push_back(parse_double(opt, s));
  return v;
}

std::vector<std::int64_t> parse_integer_list(const std::string& opt, const std::string& text) {
  std::vector<std::int64_t> v;
  for (const auto& s : split(opt, text)) {
    const size_t dash = s.find('-', 1);
    if (dash == std::string::npos) {
      v.push_back(parse_integer(opt, s));
      continue;
    }
    const auto a = parse_integer(opt, s.substr(0, dash)), b = parse_integer(opt, s.substr(dash + 1));
    if (b < a || b - a > 100000) throw InputError(opt + ": bad range '" + s + "' (expected FIRST-LAST)");
    for (auto k = a; k <= b; ++k) v.push_back(k);
  }
  return v;
}

}  // namespace linkfem
