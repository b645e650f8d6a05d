#include "analysis/sweep_deck.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "deck/record_doc.hpp"
#include "model/model_input.hpp"
#include "util/error.hpp"

namespace linkfem {

namespace {

/// The keys of Sweep records: the parser accepts these, the reference lists them.
struct ListKey {
  const char* name;
  const char* values;  ///< what its values must be (checked where they are read)
  const char* doc;
};
const ListKey kListKeys[] = {
    {"n", "integers >= 16", "particle counts of generated packings (with `seeds`)"},
    {"seeds", "integers >= 0", "generator seeds"},
    {"packings", "quoted paths", "packing files instead of n and seeds, relative to the deck"},
    {"ratio", "numbers >= 1", "interaction ratios I_R"},
    {"ksr", "numbers >= 0", "k_S/k_N values"}};

std::vector<std::string> list_key_names() {
  std::vector<std::string> names;
  for (const auto& k : kListKeys) names.push_back(k.name);
  return names;
}

/// "n, seeds, packings, ratio or ksr".
std::string list_keys_text() {
  const auto names = list_key_names();
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

/// "number 1.5", "word 'x'", "string \"a.txt\"": what a message says was found.
std::string found(const Token& t) {
  switch (t.kind) {
    case Token::Kind::Number:
      return "number " + t.text;
    case Token::Kind::String:
      return "string \"" + t.text + "\"";
    case Token::Kind::Word:
      break;
  }
  return "word '" + t.text + "'";
}

[[noreturn]] void fail(const SourceLoc& at, const std::string& msg) {
  throw InputError(at, "Sweep: " + msg);
}

bool names_non_finite(const Token& t) {
  std::string s = t.text;
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return t.kind == Token::Kind::Word && (s == "nan" || s == "inf" || s == "infinity");
}

struct List {
  SourceLoc key;  ///< where the key was written
  std::vector<const Token*> values;
};

/// Key → its values, over all Sweep records; each key once per deck.
std::map<std::string, List> read_lists(const std::vector<Record>& records) {
  std::map<std::string, List> lists;
  for (const Record& rec : records) {
    if (rec.args.empty())
      fail(rec.loc(), "expected a key and its values, e.g. 'Sweep ratio 1.05 1.3' (keys: " + list_keys_text() + ")");
    size_t p = 0;
    while (p < rec.args.size()) {
      const Token& key = rec.args[p++];
      if (key.kind != Token::Kind::Word) fail(key.loc, "expected a key (" + list_keys_text() + "), got " + found(key));
      const auto names = list_key_names();
      if (std::find(names.begin(), names.end(), key.text) == names.end())
        fail(key.loc, "unknown key '" + key.text + "'" + did_you_mean(key.text, names) + " (keys: " +
                          list_keys_text() + ")");
      if (auto it = lists.find(key.text); it != lists.end())
        fail(key.loc, "key '" + key.text + "' given twice (first at " + it->second.key.str() + ")");
      List& l = lists[key.text];
      l.key = key.loc;
      // Values run to the next word (the next key); "nan" and "inf" lex as words.
      while (p < rec.args.size() &&
             (rec.args[p].kind != Token::Kind::Word || names_non_finite(rec.args[p]))) {
        if (names_non_finite(rec.args[p]))
          fail(rec.args[p].loc, "key '" + key.text + "' expects finite numbers, got " + found(rec.args[p]));
        l.values.push_back(&rec.args[p++]);
      }
      if (l.values.empty())
        fail(key.loc, "key '" + key.text + "' expects one or more " +
                          (key.text == "packings" ? "file names (quoted strings)" : "numbers") + ", got " +
                          (p < rec.args.size() ? found(rec.args[p]) : "the end of the record"));
    }
  }
  return lists;
}

/// The values of a numeric list, each checked by `ok` (false: `rule` is what was expected).
std::vector<double> numbers(const std::string& key, const List& l, bool integer,
                            const std::function<bool(double)>& ok, const std::string& rule) {
  std::vector<double> v;
  for (const Token* t : l.values) {
    if (t->kind != Token::Kind::Number) fail(t->loc, "key '" + key + "' expects numbers, got " + found(*t));
    if (integer && t->number != std::floor(t->number))
      fail(t->loc, "key '" + key + "' expects integers, got " + t->text);
    if (!ok(t->number)) fail(t->loc, key + " values must be " + rule + ", got " + t->text);
    v.push_back(t->number);
  }
  return v;
}

std::vector<RecordDoc> sweep_record_docs() {
  RecordDoc d;
  d.keyword = "Sweep";
  d.form = "Sweep KEY VALUE... [KEY VALUE...]";
  d.doc = "The lists of an `Analysis sweep`: one homogenization per combination, one CSV row each. Each key "
          "once per deck, in any Sweep record.";
  for (const auto& k : kListKeys) d.extra_keys.push_back({k.name, k.values, k.doc});
  return {d};
}
LINKFEM_REGISTER_RECORD_DOCS(sweep, sweep_record_docs);

}  // namespace

ParamSpec sweep_analysis_params() {
  ParamSpec s;
  s.string("csv", "output CSV, one row per run, relative to the output folder (re-run the deck to resume)")
      .text("sweep.csv");
  s.real("kn", "k_N (the CSV's stresses and E are in its unit)").positive().value(1.0);
  s.real("radius", "particle radius R of generated packings").positive().value(1.0);
  s.string("cache",
           "folder for generated packings, relative to the output folder (default: CSV's folder/packings)");
  s.integer("threads", "packing generator threads (0: all)").min(0).max(4096).value(0);
  s.flag("count_modes", "count zero-energy modes in every run (slow)");
  s.check([](const ParamValues& v) {
    if (v.string("csv").empty()) throw v.error("csv", "csv must name a file");
  });
  return s;
}

SweepOptions sweep_options_from_deck(const ParamValues& analysis, const std::vector<Record>& sweep_records,
                                     const std::string& deck_dir) {
  SweepOptions o;
  o.csv = analysis.string("csv");
  if (analysis.given("cache")) o.cache_dir = analysis.string("cache");
  o.kn = analysis.real("kn");
  o.radius = analysis.real("radius");
  o.threads = int(analysis.integer("threads"));
  o.count_modes = analysis.flag("count_modes");

  const auto lists = read_lists(sweep_records);
  auto given = [&](const char* k) { return lists.count(k) != 0; };
  // 2^53: every integer up to it is a double; the generator wants n >= 16.
  constexpr double kMaxInt = 9007199254740992.0;
  if (given("n"))
    for (double n : numbers(
             "n", lists.at("n"), true, [](double x) { return x >= 16 && x <= 1e9; },
             ">= 16 (the generator's minimum) and <= 1000000000"))
      o.n.push_back(std::int64_t(n));
  if (given("seeds"))
    for (double s : numbers(
             "seeds", lists.at("seeds"), true, [&](double x) { return x >= 0 && x <= kMaxInt; },
             ">= 0 and <= 2^53"))
      o.seeds.push_back(std::uint64_t(s));
  if (given("ratio"))
    o.ratios = numbers(
        "ratio", lists.at("ratio"), false, [](double x) { return x >= 1; }, ">= 1 (I_R: L <= 2*I_R*R)");
  if (given("ksr"))
    o.ksr = numbers(
        "ksr", lists.at("ksr"), false, [](double x) { return x >= 0; }, ">= 0");
  if (given("packings")) {
    const List& l = lists.at("packings");
    for (const char* k : {"n", "seeds"})
      if (given(k))
        fail(l.key, "'packings' replaces 'n' and 'seeds' ('" + std::string(k) + "' is given at " +
                        lists.at(k).key.str() + "): use one or the other");
    for (const Token* t : l.values) {
      if (t->kind != Token::Kind::String)
        fail(t->loc, "key 'packings' expects file names (quoted strings), got " + found(*t));
      const std::string path = resolve_path(deck_dir, t->text);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) fail(t->loc, "packing file '" + path + "' not found");
      o.packing_files.push_back(path);
    }
  } else if (given("n") != given("seeds")) {
    const bool has_n = given("n");
    fail(lists.at(has_n ? "n" : "seeds").key,
         has_n ? "'n' needs 'seeds' (the generator seeds, e.g. 'seeds 1 2 3')"
               : "'seeds' needs 'n' (the particle counts, e.g. 'n 200 400')");
  } else if (!given("n")) {
    throw analysis.error("",
                         "no packings: expected 'Sweep n N1 N2 ... seeds S1 S2 ...' or "
                         "'Sweep packings \"FILE\" ...'");
  }
  if (!given("ratio"))
    throw analysis.error("", "expected 'Sweep ratio R1 R2 ...' (the interaction ratios I_R)");
  if (!given("ksr")) throw analysis.error("", "expected 'Sweep ksr A1 A2 ...' (the k_S/k_N values)");
  return o;
}

}  // namespace linkfem
