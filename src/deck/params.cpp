/// Declared parameters: the declaration builder, the validated values and the
/// one validation pass over a record (docs/architecture.md, "Data flow").
#include "deck/params.hpp"
#include "deck/param_text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "deck/token_text.hpp"

namespace linkfem {

using deck_detail::describe;
using deck_detail::format_number;

namespace {

constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53: beyond it doubles skip integers

bool is_integer(double v) {
  return std::floor(v) == v && std::fabs(v) <= kMaxExactInteger;
}

std::string join(const std::vector<std::string>& words, const std::string& sep = ", ") {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : sep) + w;
  return s;
}

}  // namespace

std::string type_name(const ParamDecl& d) {
  static const char* names[] = {"real", "integer", "string", "word", "flag"};
  std::string s = names[static_cast<int>(d.type)];
  if ((d.type == ParamType::Real || d.type == ParamType::Int) && d.count != 1)
    s += "[" + std::to_string(d.count) + "]";
  return s;
}

std::string range_text(const ParamDecl& d) {
  std::vector<std::string> parts;
  if (std::isfinite(d.min)) parts.push_back((d.min_exclusive ? "> " : ">= ") + format_number(d.min));
  if (std::isfinite(d.max)) parts.push_back("<= " + format_number(d.max));
  return join(parts, " and ");
}

std::string default_text(const ParamDecl& d) {
  if (d.required) return "required";
  if (!d.has_default) return "";
  if (d.type == ParamType::String || d.type == ParamType::Word) return "\"" + d.default_text + "\"";
  std::vector<std::string> v;
  for (double x : d.default_numbers) v.push_back(format_number(x));
  return join(v, " ");
}

namespace {

bool in_range(const ParamDecl& d, double v) {
  return (d.min_exclusive ? v > d.min : v >= d.min) && v <= d.max;
}

// "nan" and "inf" lex as words; say what is wrong instead of "expects a number".
bool names_non_finite(const Token& t) {
  std::string s = t.text;
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t.kind == Token::Kind::Word && (s == "nan" || s == "inf" || s == "infinity");
}

// Walks a record's arguments; every error names the record.
struct Cursor {
  const Record& rec;
  ParamValues& v;
  size_t pos = 0;

  const Token* peek() const { return pos < rec.args.size() ? &rec.args[pos] : nullptr; }
  const SourceLoc& here() const { return peek() ? peek()->loc : rec.loc(); }
  std::string found() const { return peek() ? describe(*peek()) : "the end of the record"; }
  [[noreturn]] void fail(const SourceLoc& at, const std::string& msg) const {
    throw InputError(at, v.record_name() + ": " + msg);
  }
};

void parse_numbers(Cursor& c, const ParamDecl& d, const Token& key, ParamValues::Entry& e) {
  const bool is_int = d.type == ParamType::Int;
  const std::string what = is_int ? "integer" : "number";
  for (int i = 0; i < d.count; ++i) {
    const Token* t = c.peek();
    if (!t || t->kind != Token::Kind::Number) {
      if (t && names_non_finite(*t))
        c.fail(t->loc, "key '" + d.name + "' expected a finite number, got '" + t->text + "'");
      if (d.count == 1)
        c.fail(key.loc,
               "key '" + d.name + "' expects " + (is_int ? "an " : "a ") + what + ", got " + c.found());
      c.fail(key.loc, "key '" + d.name + "' expects " + std::to_string(d.count) + " " + what + "s, got " +
                          std::to_string(i) + (t ? " (then " + describe(*t) + ")" : ""));
    }
    if (is_int && !is_integer(t->number))
      c.fail(t->loc, "key '" + d.name + "' expects integers, got " + t->text);
    if (!in_range(d, t->number)) c.fail(t->loc, d.name + " must be " + range_text(d) + ", got " + t->text);
    e.numbers.push_back(t->number);
    ++c.pos;
  }
}

void parse_key(Cursor& c, const ParamSpec& spec, const RecordShape& shape) {
  const Token& key = *c.peek();
  const std::string keys = "; keys: " + join(spec.names());
  if (key.kind != Token::Kind::Word) {
    const bool extra = key.kind == Token::Kind::Number && shape.positional_max > 0 &&
                       static_cast<int>(c.v.positional_.size()) == shape.positional_max;
    c.fail(key.loc, "expected a key, got " + describe(key) +
                        (extra ? " (at most " + std::to_string(shape.positional_max) + " numbers follow '" +
                                     c.rec.keyword.text + "')"
                               : keys));
  }
  const ParamDecl* d = spec.find(key.text);
  if (!d) c.fail(key.loc, "unknown key '" + key.text + "'" + did_you_mean(key.text, spec.names()) + keys);
  if (auto it = c.v.entries_.find(d->name); it != c.v.entries_.end())
    c.fail(key.loc, "key '" + d->name + "' given twice (first at " + it->second.loc.str() + ")");
  ++c.pos;

  ParamValues::Entry e;
  e.given = true;
  e.loc = key.loc;
  const Token* t = c.peek();
  switch (d->type) {
    case ParamType::Flag:
      break;
    case ParamType::Real:
    case ParamType::Int:
      parse_numbers(c, *d, key, e);
      break;
    case ParamType::String:  // a bare word is also accepted: `Output dir out`
    case ParamType::Word: {
      const bool word = d->type == ParamType::Word;
      const std::string expected = !word                ? "a string"
                                   : d->choices.empty() ? "a word"
                                                        : "one of " + join(d->choices);
      if (!t || t->kind == Token::Kind::Number || (word && t->kind != Token::Kind::Word))
        c.fail(key.loc, "key '" + d->name + "' expects " + expected + ", got " + c.found());
      if (word && !d->choices.empty() &&
          std::find(d->choices.begin(), d->choices.end(), t->text) == d->choices.end())
        c.fail(t->loc, "key '" + d->name + "' expects " + expected + ", got '" + t->text + "'" +
                           did_you_mean(t->text, d->choices));
      e.text = t->text;
      ++c.pos;
      break;
    }
  }
  c.v.entries_.emplace(d->name, std::move(e));
}

}  // namespace

// ---- ParamSpec ----

ParamSpec::Ref ParamSpec::add(ParamDecl d) {
  if (find(d.name)) throw std::logic_error("parameter '" + d.name + "' is declared twice");
  decls_.push_back(std::move(d));
  return Ref(decls_.back());
}

static ParamDecl make_decl(const std::string& name, ParamType type, int count, const std::string& doc) {
  ParamDecl d;
  d.name = name;
  d.type = type;
  d.count = count;
  d.doc = doc;
  return d;
}

ParamSpec::Ref ParamSpec::real(const std::string& name, const std::string& doc, int count) {
  return add(make_decl(name, ParamType::Real, count, doc));
}
ParamSpec::Ref ParamSpec::integer(const std::string& name, const std::string& doc, int count) {
  return add(make_decl(name, ParamType::Int, count, doc));
}
ParamSpec::Ref ParamSpec::string(const std::string& name, const std::string& doc) {
  return add(make_decl(name, ParamType::String, 1, doc));
}
ParamSpec::Ref ParamSpec::word(const std::string& name, std::vector<std::string> choices,
                               const std::string& doc) {
  ParamDecl d = make_decl(name, ParamType::Word, 1, doc);
  d.choices = std::move(choices);
  return add(std::move(d));
}
ParamSpec::Ref ParamSpec::flag(const std::string& name, const std::string& doc) {
  return add(make_decl(name, ParamType::Flag, 0, doc));
}

const ParamDecl* ParamSpec::find(const std::string& name) const {
  for (const auto& d : decls_)
    if (d.name == name) return &d;
  return nullptr;
}

std::vector<std::string> ParamSpec::names() const {
  std::vector<std::string> out;
  for (const auto& d : decls_) out.push_back(d.name);
  return out;
}

std::string ParamSpec::describe(const std::string& indent) const {
  size_t name_w = 0, type_w = 0;
  for (const auto& d : decls_) {
    name_w = std::max(name_w, d.name.size());
    type_w = std::max(type_w, type_name(d).size());
  }
  std::string out;
  for (const auto& d : decls_) {
    const std::string status = d.required ? "required" : d.has_default ? "default " + default_text(d) : "optional";
    const std::string range = range_text(d);
    std::string name = d.name, type = type_name(d);
    name.resize(name_w, ' ');
    type.resize(type_w, ' ');
    out += indent + name + "  " + type + "  " + status + (range.empty() ? "" : ", " + range) +
           (d.choices.empty() ? "" : ", one of " + join(d.choices, "|")) + "  " + d.doc + "\n";
  }
  return out;
}

// ---- ParamValues ----

std::string ParamValues::record_name() const {
  std::string s = keyword_;
  if (id_) s += " " + std::to_string(*id_);
  if (!type_.empty()) s += " (" + type_ + ")";
  return s;
}

const ParamValues::Entry& ParamValues::entry(const std::string& name) const {
  if (auto it = entries_.find(name); it != entries_.end()) return it->second;
  if (types_.count(name))
    throw std::logic_error(record_name() + ": parameter '" + name + "' was not given and has no default");
  throw std::logic_error(record_name() + ": no parameter '" + name + "' is declared");
}

// Asking for the wrong type is a programming error, caught the first time it runs.
static void expect(const ParamValues& v, const std::string& name, std::initializer_list<ParamType> ok,
                   const char* accessor) {
  auto it = v.types_.find(name);
  if (it != v.types_.end() && std::find(ok.begin(), ok.end(), it->second) == ok.end())
    throw std::logic_error(v.record_name() + ": parameter '" + name + "' cannot be read with " + accessor +
                           "()");
}

bool ParamValues::has(const std::string& name) const {
  if (entries_.count(name)) return true;
  if (types_.count(name)) return false;
  throw std::logic_error(record_name() + ": no parameter '" + name + "' is declared");
}

bool ParamValues::given(const std::string& name) const {
  return has(name) && entries_.at(name).given;
}

// real() and integer() read one value; a multi-valued parameter needs reals()/integers().
static double single(const ParamValues::Entry& e, const std::string& name, const char* plural) {
  if (e.numbers.size() != 1)
    throw std::logic_error("parameter '" + name + "' has " + std::to_string(e.numbers.size()) +
                           " values; use " + plural + "()");
  return e.numbers[0];
}

double ParamValues::real(const std::string& name) const {
  expect(*this, name, {ParamType::Real}, "real");
  return single(entry(name), name, "reals");
}

std::vector<double> ParamValues::reals(const std::string& name) const {
  expect(*this, name, {ParamType::Real}, "reals");
  return entry(name).numbers;
}

long ParamValues::integer(const std::string& name) const {
  expect(*this, name, {ParamType::Int}, "integer");
  return static_cast<long>(single(entry(name), name, "integers"));
}

std::vector<long> ParamValues::integers(const std::string& name) const {
  expect(*this, name, {ParamType::Int}, "integers");
  const auto& x = entry(name).numbers;
  return std::vector<long>(x.begin(), x.end());
}

const std::string& ParamValues::string(const std::string& name) const {
  expect(*this, name, {ParamType::String, ParamType::Word}, "string");
  return entry(name).text;
}

bool ParamValues::flag(const std::string& name) const {
  expect(*this, name, {ParamType::Flag}, "flag");
  return has(name) && entries_.at(name).given;
}

SourceLoc ParamValues::loc(const std::string& name) const {
  if (name.empty() || !has(name)) return record_loc_;
  return entries_.at(name).loc;
}

InputError ParamValues::error(const std::string& name, const std::string& message) const {
  return InputError(loc(name), record_name() + ": " + message);
}

// ---- parse_record ----

ParamValues parse_record(const Record& rec, const RecordShape& shape,
                         const std::function<const ParamSpec&(const Token& type)>& spec_for) {
  ParamValues v;
  v.record_loc_ = rec.loc();
  v.keyword_ = rec.keyword.text;
  Cursor c{rec, v};
  const std::string after = " after '" + rec.keyword.text + "'";

  if (shape.id) {
    const Token* t = c.peek();
    if (!t || t->kind != Token::Kind::Number || !is_integer(t->number) || t->number < 0)
      c.fail(c.here(), "expected a non-negative integer id" + after + ", got " + c.found());
    // Ids end up in int fields (material ids): a larger one must not wrap onto another.
    if (t->number > std::numeric_limits<int>::max())
      c.fail(c.here(), "id " + t->text + after + " is too large (at most " +
                           std::to_string(std::numeric_limits<int>::max()) + ")");
    v.id_ = static_cast<long>(t->number);
    ++c.pos;
  }
  Token type_token;
  type_token.loc = rec.loc();
  if (shape.type) {
    const Token* t = c.peek();
    if (!t || t->kind != Token::Kind::Word)
      c.fail(c.here(), "expected a type name" + after + ", got " + c.found());
    type_token = *t;
    v.type_ = t->text;
    ++c.pos;
  }
  const ParamSpec& spec = spec_for(type_token);

  while (static_cast<int>(v.positional_.size()) < shape.positional_max && c.peek() &&
         c.peek()->kind == Token::Kind::Number)
    v.positional_.push_back(rec.args[c.pos++].number);
  if (static_cast<int>(v.positional_.size()) < shape.positional_min) {
    const std::string n =
        shape.positional_min == shape.positional_max
            ? std::to_string(shape.positional_min)
            : std::to_string(shape.positional_min) + " to " + std::to_string(shape.positional_max);
    c.fail(c.here(), "expected " + n + " numbers" + after + ", got " + std::to_string(v.positional_.size()) +
                         (c.peek() ? " (then " + c.found() + ")" : ""));
  }

  for (const auto& d : spec.decls()) v.types_[d.name] = d.type;
  while (c.peek()) parse_key(c, spec, shape);

  std::vector<std::string> missing;
  for (const auto& d : spec.decls()) {
    if (v.entries_.count(d.name)) continue;
    if (d.required)
      missing.push_back("'" + d.name + "' (" + d.doc + ")");
    else if (d.has_default)
      v.entries_.emplace(d.name, ParamValues::Entry{d.default_numbers, d.default_text, false, rec.loc()});
  }
  if (!missing.empty())
    c.fail(rec.loc(),
           (missing.size() == 1 ? "missing required key " : "missing required keys ") + join(missing));

  for (const auto& check : spec.checks()) check(v);
  return v;
}

ParamValues parse_record(const Record& rec, const RecordShape& shape, const ParamSpec& spec) {
  return parse_record(rec, shape, [&](const Token&) -> const ParamSpec& { return spec; });
}

}  // namespace linkfem
