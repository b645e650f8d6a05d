/// The deck tokenizer: text -> records of words, numbers and strings with
/// file:line:col, and the file reader with its size limit.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "deck/record.hpp"
#include "deck/token_text.hpp"

namespace linkfem {

namespace deck_detail {

std::string describe(const Token& t) {
  switch (t.kind) {
    case Token::Kind::Word:
      return "word '" + t.text + "'";
    case Token::Kind::Number:
      return "number " + t.text;
    case Token::Kind::String:
      return "string \"" + t.text + "\"";
  }
  return t.text;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace deck_detail

namespace {

bool is_word_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool is_word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || (c && std::strchr("_.-/+", c));
}
bool is_number_char(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) || (c && std::strchr(".-+eE", c));
}
// Where a bare token ends: blanks, a comment, a string or a continuation.
bool ends_bare(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '#' || c == '"' || c == '\\';
}

// Length of the valid UTF-8 sequence starting at s[i] (1 for a printable ASCII
// byte or an allowed blank), 0 if the byte cannot appear in a text deck.
size_t text_char_length(const std::string& s, size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return (c >= 0x20 && c != 0x7f) || c == '\t' || c == '\r' || c == '\n' ? 1 : 0;
  const size_t n = c < 0xc2 ? 0 : c < 0xe0 ? 2 : c < 0xf0 ? 3 : c < 0xf5 ? 4 : 0;  // lead byte
  unsigned cp = c & (0x7f >> n);
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (b & 0x3f);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  const bool surrogate = cp >= 0xd800 && cp <= 0xdfff;
  return overlong || surrogate || cp > 0x10ffff ? 0 : n;
}

// Binary files (a packing dump, an HDF5 file given by mistake) are rejected
// before tokenizing so the user is not shown a confusing token error.
void check_is_text(const std::string& text, const std::string& path) {
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < text.size();) {
    const size_t n = text_char_length(text, i);
    if (n == 0) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[i]));
      throw InputError(SourceLoc{path, line, static_cast<int>(i - line_start) + 1},
                       std::string("file does not look like a text deck (byte ") + byte + " at line " +
                           std::to_string(line) + ")");
    }
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
    i += n;
  }
}

class Lexer {
 public:
  Lexer(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  std::vector<Record> run() {
    if (s_.compare(0, 3, "\xef\xbb\xbf") == 0) i_ = line_start_ = 3;  // UTF-8 byte-order mark
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        end_record();
        next_line();
      } else if (c == ' ' || c == '\t' || c == '\r')
        ++i_;
      else if (c == '#')
        skip_comment();
      else if (c == '\\')
        continuation();
      else if (c == '"')
        tokens_.push_back(string_token());
      else
        tokens_.push_back(bare_token());
    }
    end_record();
    return std::move(records_);
  }

 private:
  SourceLoc here() const { return SourceLoc{path_, line_, static_cast<int>(i_ - line_start_) + 1}; }
  void next_line() {
    ++i_;
    ++line_;
    line_start_ = i_;
  }
  void skip_comment() {
    while (i_ < s_.size() && s_[i_] != '\n') ++i_;
  }

  // A backslash followed only by blanks (or a comment) joins the next line to this record.
  void continuation() {
    const SourceLoc at = here();
    ++i_;
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
    if (i_ < s_.size() && s_[i_] == '#') skip_comment();
    if (i_ < s_.size() && s_[i_] != '\n')
      throw InputError(at, "a backslash may only end a line (to continue the record on the next line)");
    if (i_ < s_.size()) next_line();
  }

  Token string_token() {
    Token t;
    t.kind = Token::Kind::String;
    t.loc = here();
    for (++i_; i_ < s_.size() && s_[i_] != '\n'; ++i_) {
      const char c = s_[i_];
      if (c == '"') {
        ++i_;
        return t;
      }
      if (c == '\\' && i_ + 1 < s_.size() && (s_[i_ + 1] == '"' || s_[i_ + 1] == '\\')) ++i_;
      t.text += s_[i_];
    }
    throw InputError(t.loc, "unterminated string (a string ends with '\"' on the same line)");
  }

  Token bare_token() {
    Token t;
    t.loc = here();
    const size_t start = i_;
    while (i_ < s_.size() && !ends_bare(s_[i_])) ++i_;
    t.text = s_.substr(start, i_ - start);
    auto bad_char = [&](bool (*ok)(char)) {
      for (size_t k = 0; k < t.text.size(); ++k)
        if (!ok(t.text[k])) return static_cast<int>(k);
      return -1;
    };
    if (is_word_start(t.text[0])) {
      if (const int k = bad_char(is_word_char); k >= 0)
        throw InputError(SourceLoc{path_, t.loc.line, t.loc.col + k},
                         "unexpected character in word '" + t.text +
                             "' (words hold letters, digits and _ . - / +; put other text in double quotes)");
      return t;
    }
    if (!is_number_char(t.text[0]))
      throw InputError(t.loc, "unexpected text '" + t.text +
                                  "' (a word starts with a letter or _; put other text in double quotes)");
    t.kind = Token::Kind::Number;
    char* end = nullptr;
    t.number = std::strtod(t.text.c_str(), &end);
    // Only plain decimal numbers: strtod alone would also take hex, "inf" and "nan".
    if (bad_char(is_number_char) >= 0 || end != t.text.c_str() + t.text.size() || !std::isfinite(t.number))
      throw InputError(t.loc, "expected a finite number, got '" + t.text +
                                  "' (text that does not start with a letter goes in double quotes)");
    return t;
  }

  void end_record() {
    if (tokens_.empty()) return;
    if (tokens_[0].kind != Token::Kind::Word)
      throw InputError(tokens_[0].loc, "expected a record keyword (a word such as 'Material'), got " +
                                           deck_detail::describe(tokens_[0]));
    Record r;
    r.keyword = std::move(tokens_[0]);
    r.args.assign(std::make_move_iterator(tokens_.begin() + 1), std::make_move_iterator(tokens_.end()));
    records_.push_back(std::move(r));
    tokens_.clear();
  }

  const std::string& s_;
  const std::string& path_;
  size_t i_ = 0, line_start_ = 0;
  int line_ = 1;
  std::vector<Token> tokens_;
  std::vector<Record> records_;
};

std::string mib(size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g MiB", static_cast<double>(bytes) / (1 << 20));
  return buf;
}

[[noreturn]] void too_large(const std::string& path, const std::string& size, size_t max_bytes) {
  throw InputError(SourceLoc{path, 0, 0}, "the deck is " + size + ", larger than the limit of " +
                                              std::to_string(max_bytes) + " bytes (" + mib(max_bytes) +
                                              "); raise the limit with `linkfem --max-input-mb N`");
}

}  // namespace

std::vector<Record> tokenize_deck(const std::string& text, const std::string& path) {
  check_is_text(text, path);
  return Lexer(text, path).run();
}

Deck read_deck(const std::string& path, size_t max_bytes) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f)
    throw InputError(SourceLoc{path, 0, 0}, std::string("cannot open the deck: ") + std::strerror(errno));
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);  // fails for pipes: the read loop checks those
  if (!ec && size > max_bytes)
    too_large(path, std::to_string(size) + " bytes (" + mib(size) + ")", max_bytes);

  Deck deck;
  deck.path = path;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    deck.text.append(buf, n);
    if (deck.text.size() > max_bytes)
      too_large(path, "more than " + std::to_string(max_bytes) + " bytes", max_bytes);
  }
  if (std::ferror(f.get()))
    throw InputError(SourceLoc{path, 0, 0}, std::string("cannot read the deck: ") + std::strerror(errno));
  deck.records = tokenize_deck(deck.text, path);
  return deck;
}

}  // namespace linkfem
