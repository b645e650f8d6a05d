#pragma once
/// Parsing of the sweep and calibrate command lines: numbers and comma lists,
/// with messages that name the option and what was expected.
#include <cstdint>
#include <string>
#include <vector>

namespace linkfem {

/// "a.txt,b.txt" → {"a.txt", "b.txt"}; throws InputError naming `opt` on an empty entry.
std::vector<std::string> parse_word_list(const std::string& opt, const std::string& text);
/// "0.01,0.1,1" → {0.01, 0.1, 1}; throws InputError naming `opt` on a bad entry.
std::vector<double> parse_double_list(const std::string& opt, const std::string& text);
/// "200,400" → {200, 400}; "1-5" → {1, 2, 3, 4, 5}; entries must be >= 0.
std::vector<std::int64_t> parse_integer_list(const std::string& opt, const std::string& text);
double parse_double(const std::string& opt, const std::string& text);
std::int64_t parse_integer(const std::string& opt, const std::string& text);

}  // namespace linkfem
