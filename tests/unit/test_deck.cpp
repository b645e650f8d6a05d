// The deck tokenizer, the declared-parameter machinery and the deck reader.
// Expected columns are counted by hand from the literal deck text in each test.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "deck/params.hpp"
#include "deck/record.hpp"
#include "temp_paths.hpp"

using namespace linkfem;

namespace {

const std::string kFile = "t.in";

// Runs fn, expects an InputError whose message holds `part`, located at line:col.
template <class Fn>
void expect_input_error(Fn&& fn, const std::string& part, int line, int col) {
  try {
    fn();
    ADD_FAILURE() << "no InputError; expected one with '" << part << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
    EXPECT_EQ(e.loc().line, line) << e.what();
    EXPECT_EQ(e.loc().col, col) << e.what();
  }
}

std::vector<Record> lex(const std::string& text) {
  return tokenize_deck(text, kFile);
}
Record one(const std::string& line) {
  auto r = lex(line);
  EXPECT_EQ(r.size(), 1u);
  return r.at(0);
}

void expect_at(const Token& t, int line, int col) {
  EXPECT_EQ(t.loc.file, kFile);
  EXPECT_EQ(t.loc.line, line) << t.text;
  EXPECT_EQ(t.loc.col, col) << t.text;
}

}  // namespace

// ---------------------------------------------------------------- tokenizer

TEST(DeckLexer, RecordTokensKindsAndColumns) {
  const Record r = one("Material 1 LinkElastic kn 1.0 ks 0.25");
  EXPECT_EQ(r.keyword.text, "Material");
  expect_at(r.keyword, 1, 1);
  ASSERT_EQ(r.args.size(), 6u);
  EXPECT_EQ(r.args[0].kind, Token::Kind::Number);
  EXPECT_EQ(r.args[0].number, 1.0);
  EXPECT_EQ(r.args[1].kind, Token::Kind::Word);
  EXPECT_EQ(r.args[1].text, "LinkElastic");
  EXPECT_EQ(r.args[5].number, 0.25);
  const int cols[] = {10, 12, 24, 27, 31, 34};
  for (int k = 0; k < 6; ++k) expect_at(r.args[k], 1, cols[k]);
}

TEST(DeckLexer, CommentsAndBlankLinesAreSkipped) {
  const auto r = lex("# a header comment\n\n   \t\nCell 17.5 17.5 17.5   # the periodic cell\n# end\n");
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].keyword.text, "Cell");
  expect_at(r[0].keyword, 4, 1);
  ASSERT_EQ(r[0].args.size(), 3u);
  expect_at(r[0].args[2], 4, 16);
  EXPECT_TRUE(lex("").empty());
  EXPECT_TRUE(lex("# only a comment").empty());
}

TEST(DeckLexer, StringsHoldSpacesHashesAndEscapedQuotes) {
  const Record r = one("Packing file \"my pack #2.txt\" # comment");
  ASSERT_EQ(r.args.size(), 2u);
  EXPECT_EQ(r.args[1].kind, Token::Kind::String);
  EXPECT_EQ(r.args[1].text, "my pack #2.txt");
  expect_at(r.args[1], 1, 14);  // the opening quote
  EXPECT_EQ(one(R"(Output dir "a\"b\\")").args[1].text, "a\"b\\");
  EXPECT_EQ(one("Output dir \"\"").args[1].text, "");
  EXPECT_EQ(one("Output dir \"caf\xc3\xa9\"").args[1].text, "caf\xc3\xa9");  // UTF-8 is text
}

TEST(DeckLexer, NumbersAndWords) {
  const Record r = one("Link 1 image -1 +2 2.5e-3 .5 name pack_2.txt a/b-c+d _x");
  ASSERT_EQ(r.args.size(), 10u);
  EXPECT_EQ(r.args[2].number, -1.0);
  EXPECT_EQ(r.args[3].number, 2.0);
  EXPECT_EQ(r.args[4].number, 0.0025);
  EXPECT_EQ(r.args[5].number, 0.5);
  EXPECT_EQ(r.args[5].text, ".5");
  for (int k : {7, 8, 9}) EXPECT_EQ(r.args[k].kind, Token::Kind::Word) << r.args[k].text;
  EXPECT_EQ(r.args[7].text, "pack_2.txt");
  EXPECT_EQ(r.args[8].text, "a/b-c+d");
}

TEST(DeckLexer, BackslashContinuesTheRecord) {
  const auto r = lex("Particle 3 coords 1 2 3 \\\n   radius 0.5\nCell 1 \\  # why\n 2 3\\\n");
  ASSERT_EQ(r.size(), 2u);
  ASSERT_EQ(r[0].args.size(), 7u);
  expect_at(r[0].args[5], 2, 4);  // radius
  ASSERT_EQ(r[1].args.size(), 3u);
  expect_at(r[1].args[2], 4, 4);
}

TEST(DeckLexer, CrlfAndByteOrderMark) {
  const auto r =
      lex("\xef\xbb\xbf"
          "Cell 1 2 3\r\nOutput dir \"out\"\r\n\r\n");
  ASSERT_EQ(r.size(), 2u);
  expect_at(r[0].keyword, 1, 1);
  EXPECT_EQ(r[0].args[2].text, "3");
  EXPECT_EQ(r[1].args[1].text, "out");
  expect_at(r[1].args[1], 2, 12);
}

TEST(DeckLexer, MalformedNumbers) {
  expect_input_error([] { lex("Cell 1.2.3"); }, "expected a finite number, got '1.2.3'", 1, 6);
  expect_input_error([] { lex("Cell\n  -inf"); }, "expected a finite number", 2, 3);
  expect_input_error([] { lex("Cell +nan"); }, "expected a finite number", 1, 6);
  expect_input_error([] { lex("Cell 1e999"); }, "expected a finite number", 1, 6);
  expect_input_error([] { lex("Cell 0x10"); }, "expected a finite number", 1, 6);
  expect_input_error([] { lex("Cell 1 2 3rd"); }, "expected a finite number, got '3rd'", 1, 10);
  expect_input_error([] { lex("Packing file ./p.txt"); }, "double quotes", 1, 14);
}

TEST(DeckLexer, BadTextAndStructure) {
  expect_input_error([] { lex("Output dir \"out\nCell 1"); }, "unterminated string", 1, 12);
  expect_input_error([] { lex("17 Cell"); }, "expected a record keyword", 1, 1);
  expect_input_error([] { lex("\n  \"x\" Cell"); }, "expected a record keyword", 2, 3);
  expect_input_error([] { lex("Material 1 kn, 2"); }, "unexpected character in word 'kn,'", 1, 14);
  expect_input_error([] { lex("Cell = 2"); }, "unexpected text '='", 1, 6);
  expect_input_error([] { lex("Cell 1 \\ 2"); }, "backslash may only end a line", 1, 8);
}

TEST(DeckLexer, BinaryGarbageIsNotADeck) {
  const std::string nul = std::string("Cell 1\nOut", 10) + std::string(1, '\0') + "x";
  expect_input_error([&] { lex(nul); }, "file does not look like a text deck (byte 0x00 at line 2)", 2, 4);
  expect_input_error([] { lex("# \xff\xfe"); }, "(byte 0xff at line 1)", 1, 3);
  expect_input_error([] { lex("Cell\x01"); }, "(byte 0x01 at line 1)", 1, 5);
  expect_input_error([] { lex("# \xc0\xaf"); }, "byte 0xc0", 1, 3);      // overlong '/'
  expect_input_error([] { lex("# \xed\xa0\x80"); }, "byte 0xed", 1, 3);  // a UTF-16 surrogate
  expect_input_error([] { lex("# caf\xc3"); }, "byte 0xc3", 1, 6);       // cut short
  EXPECT_NO_THROW(lex("# \xe2\x80\x94 \xf0\x9f\x99\x82\tok\n"));         // dash, emoji, tab
}

// ---------------------------------------------------------------- parameters

namespace {

ParamSpec elastic_spec() {
  ParamSpec s;
  s.real("kn", "normal stiffness k_N").required().positive();
  s.real("ks", "shear stiffness k_S").required().min(0.0);
  return s;
}

ParamSpec damage_spec() {
  ParamSpec s;
  s.real("kn", "normal stiffness k_N").required().positive();
  s.real("epsf", "strain at the end of softening").required().positive();
  s.real("eps0", "strain at the onset of damage").required().positive();
  s.check([](const ParamValues& v) {
    if (v.real("epsf") <= v.real("eps0")) throw v.error("epsf", "epsf must exceed eps0");
  });
  return s;
}

// Material records: `Material ID TypeName key value ...`, the spec picked by the type word.
ParamValues material(const std::string& line) {
  static const ParamSpec elastic = elastic_spec(), damage = damage_spec();
  return parse_record(one(line), RecordShape{.id = true, .type = true},
                      [](const Token& t) -> const ParamSpec& {
                        if (t.text == "LinkElastic") return elastic;
                        if (t.text == "LinkDamagePlastic") return damage;
                        throw InputError(t.loc, "unknown material '" + t.text + "'");
                      });
}

ParamSpec particle_spec() {
  ParamSpec s;
  s.real("coords", "centre x y z [m]", 3).required();
  s.real("radius", "radius [m]").required().positive();
  return s;
}
ParamValues particle(const std::string& line) {
  return parse_record(one(line), RecordShape{.id = true}, particle_spec());
}

ParamSpec packing_spec() {
  ParamSpec s;
  s.string("file", "packing file to read");
  s.flag("generate", "generate a packing");
  s.integer("n", "number of particles").min(1);
  s.integer("seed", "random seed").min(0).value(0);
  s.real("radius", "mean radius [m]").positive().value(1.0);
  s.check([](const ParamValues& v) {
    if (v.has("file") == v.flag("generate")) throw v.error("", "give either 'file' or 'generate'");
    if (v.flag("generate") && !v.has("n")) throw v.error("generate", "'generate' needs 'n'");
  });
  return s;
}
ParamValues packing(const std::string& line) {
  return parse_record(one(line), RecordShape{}, packing_spec());
}

ParamSpec output_spec() {
  ParamSpec s;
  s.string("dir", "output folder").text("results");
  s.word("format", {"json", "csv", "vtk"}, "file format").text("json");
  return s;
}
ParamValues output(const std::string& line) {
  return parse_record(one(line), RecordShape{}, output_spec());
}

}  // namespace

TEST(DeckParams, AnalysisTypeWord) {
  const ParamSpec none;
  const auto v = parse_record(one("Analysis homogenization"), RecordShape{.type = true},
                              [&](const Token& t) -> const ParamSpec& {
                                if (t.text != "homogenization") throw InputError(t.loc, "unknown analysis");
                                return none;
                              });
  EXPECT_EQ(v.type(), "homogenization");
  EXPECT_FALSE(v.id().has_value());
  EXPECT_EQ(v.record_name(), "Analysis (homogenization)");
  expect_input_error([&] { parse_record(one("Analysis 3"), RecordShape{.type = true}, none); },
                     "Analysis: expected a type name after 'Analysis', got number 3", 1, 10);
}

TEST(DeckParams, CellPositionalNumbers) {
  const ParamSpec none;
  const RecordShape cell{.positional_min = 1, .positional_max = 3};
  EXPECT_EQ(parse_record(one("Cell 17.5 17.5 17.5"), cell, none).positional(),
            (std::vector<double>{17.5, 17.5, 17.5}));
  EXPECT_EQ(parse_record(one("Cell 12"), cell, none).positional(), (std::vector<double>{12}));
  expect_input_error([&] { parse_record(one("Cell"), cell, none); },
                     "expected 1 to 3 numbers after 'Cell', got 0", 1, 1);
  expect_input_error([&] { parse_record(one("Cell 1 2 3 4"), cell, none); }, "at most 3 numbers", 1, 12);
}

TEST(DeckParams, PackingFromFileOrGenerated) {
  const auto f = packing("Packing file \"pack.txt\"");
  EXPECT_EQ(f.string("file"), "pack.txt");
  EXPECT_FALSE(f.flag("generate"));
  EXPECT_FALSE(f.has("n"));

  const auto g = packing("Packing generate n 800 seed 1 radius 1.0");
  EXPECT_TRUE(g.flag("generate"));
  EXPECT_FALSE(g.has("file"));
  EXPECT_EQ(g.integer("n"), 800);
  EXPECT_EQ(g.integer("seed"), 1);
  EXPECT_EQ(g.real("radius"), 1.0);

  const auto d = packing("Packing generate n 10");  // defaults filled in, not "given"
  EXPECT_TRUE(d.has("seed"));
  EXPECT_FALSE(d.given("seed"));
  EXPECT_EQ(d.integer("seed"), 0);
  EXPECT_EQ(d.real("radius"), 1.0);
  EXPECT_EQ(d.loc("seed").col, 1);  // a default points at the record
  EXPECT_EQ(d.loc("n").col, 18);

  // Cross-parameter checks run once, after all values are read.
  expect_input_error([] { packing("Packing"); }, "Packing: give either 'file' or 'generate'", 1, 1);
  expect_input_error([] { packing("Packing file \"p\" generate n 3"); }, "give either", 1, 1);
  expect_input_error([] { packing("Packing seed 2 generate"); }, "Packing: 'generate' needs 'n'", 1, 16);
  expect_input_error([] { packing("Packing generate n 2.5"); }, "key 'n' expects integers, got 2.5", 1, 20);
  expect_input_error([] { packing("Packing generate n 0"); }, "n must be >= 1, got 0", 1, 20);
}

TEST(DeckParams, LinksRatioAndMaterial) {
  ParamSpec s;
  s.real("ratio", "interaction ratio I_R").min(1.0).value(1.0);
  s.integer("material", "material id").required().min(0);
  const auto v = parse_record(one("Links ratio 1.05 material 1"), RecordShape{}, s);
  EXPECT_EQ(v.real("ratio"), 1.05);
  EXPECT_EQ(v.integer("material"), 1);
  expect_input_error([&] { parse_record(one("Links ratio 0.5 material 1"), RecordShape{}, s); },
                     "Links: ratio must be >= 1, got 0.5", 1, 13);
  expect_input_error([&] { parse_record(one("Links ratio 1.1"), RecordShape{}, s); },
                     "Links: missing required key 'material' (material id)", 1, 1);
}

TEST(DeckParams, MaterialWithIdAndType) {
  const auto v = material("Material 1 LinkElastic kn 1.0 ks 0.25");
  EXPECT_EQ(v.id(), 1);
  EXPECT_EQ(v.type(), "LinkElastic");
  EXPECT_EQ(v.keyword(), "Material");
  EXPECT_EQ(v.real("kn"), 1.0);
  EXPECT_EQ(v.real("ks"), 0.25);
  EXPECT_TRUE(v.given("ks"));

  expect_input_error([] { material("Material 1 LinkElastic kn -1 ks 0"); },
                     "Material 1 (LinkElastic): kn must be > 0, got -1", 1, 27);
  expect_input_error([] { material("Material 1 LinkElastic kn 0 ks 0"); }, "kn must be > 0, got 0", 1, 27);
  expect_input_error([] { material("Material 1 LinkElastic kn 1"); }, "missing required key 'ks'", 1, 1);
  expect_input_error([] { material("Material 1 LinkElastic kn 1 ks 2 kn 3"); },
                     "key 'kn' given twice (first at t.in:1:24)", 1, 34);
  expect_input_error([] { material("Material 1 LinkElastic kn nan ks 1"); },
                     "key 'kn' expected a finite number, got 'nan'", 1, 27);
  expect_input_error([] { material("Material 1 LinkElastic kn ks 1"); },
                     "key 'kn' expects a number, got word 'ks'", 1, 24);
  expect_input_error([] { material("Material 1 LinkElastic ks 1 kn"); },
                     "expects a number, got the end of the record", 1, 29);
  expect_input_error([] { material("Material 1 LinkElastic 2 kn 1"); }, "expected a key, got number 2", 1,
                     24);
  expect_input_error([] { material("Material 1 Elastic kn 1"); }, "unknown material 'Elastic'", 1, 12);
}

TEST(DeckParams, UnknownKeySuggestsTheDeclaredOne) {
  try {
    material("Material 1 LinkDamagePlastic kn 1 espf 0.1 eps0 0.01");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(
        e.message(),
        "Material 1 (LinkDamagePlastic): unknown key 'espf' (did you mean 'epsf'?); keys: kn, epsf, eps0");
    EXPECT_EQ(std::string(e.what()), "t.in:1:35: " + e.message());
  }
  // No suggestion for a word that is nothing like a key.
  expect_input_error([] { material("Material 1 LinkElastic kn 1 ks 1 zzzzzz 1"); },
                     "unknown key 'zzzzzz'; keys:", 1, 34);
}

TEST(DeckParams, CrossCheckPointsAtTheValue) {
  EXPECT_NO_THROW(material("Material 2 LinkDamagePlastic kn 1 epsf 0.1 eps0 0.01"));
  expect_input_error([] { material("Material 2 LinkDamagePlastic kn 1 epsf 0.01 eps0 0.1"); },
                     "Material 2 (LinkDamagePlastic): epsf must exceed eps0", 1, 35);
}

TEST(DeckParams, RecordIds) {
  expect_input_error([] { material("Material LinkElastic kn 1 ks 1"); },
                     "expected a non-negative integer id after 'Material', got word 'LinkElastic'", 1, 10);
  expect_input_error([] { material("Material -1 LinkElastic kn 1 ks 1"); }, "non-negative integer id", 1, 10);
  expect_input_error([] { material("Material 1.5 LinkElastic kn 1 ks 1"); }, "non-negative integer id", 1,
                     10);
  expect_input_error([] { material("Material"); }, "got the end of the record", 1, 1);
  expect_input_error([] { material("Material 4"); }, "Material 4: expected a type name", 1, 1);
}

TEST(DeckParams, ParticleCoordsCount) {
  const auto p = particle("Particle 3 coords 1 2 3 radius 0.5");
  EXPECT_EQ(p.id(), 3);
  EXPECT_EQ(p.reals("coords"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(p.real("radius"), 0.5);
  expect_input_error([] { particle("Particle 3 coords 1 2 radius 0.5"); },
                     "Particle 3: key 'coords' expects 3 numbers, got 2 (then word 'radius')", 1, 12);
  expect_input_error([] { particle("Particle 3 radius 1 coords 1"); }, "expects 3 numbers, got 1", 1, 21);
}

TEST(DeckParams, LinkIntegers) {
  ParamSpec s;
  s.integer("particles", "the two particle ids", 2).required().min(0);
  s.integer("image", "periodic image shift k of the second particle", 3).values({0, 0, 0});
  s.integer("material", "material id").required();
  const RecordShape shape{.id = true};
  const auto v = parse_record(one("Link 1 particles 0 1 image 1 0 0 material 1"), shape, s);
  EXPECT_EQ(v.integers("particles"), (std::vector<long>{0, 1}));
  EXPECT_EQ(v.integers("image"), (std::vector<long>{1, 0, 0}));
  EXPECT_EQ(v.integer("material"), 1);
  const auto d = parse_record(one("Link 2 particles 4 5 material 1"), shape, s);
  EXPECT_EQ(d.integers("image"), (std::vector<long>{0, 0, 0}));
  EXPECT_EQ(parse_record(one("Link 2 particles 4 5 image -1 0 1 material 1"), shape, s).integers("image")[0],
            -1);
  expect_input_error([&] { parse_record(one("Link 2 particles 4 -5 material 1"), shape, s); },
                     "Link 2: particles must be >= 0, got -5", 1, 20);
}

TEST(DeckParams, OutputStringsAndWords) {
  EXPECT_EQ(output("Output dir \"out\"").string("dir"), "out");
  EXPECT_EQ(output("Output dir out").string("dir"), "out");  // a bare word is fine for a string
  const auto d = output("Output");
  EXPECT_EQ(d.string("dir"), "results");
  EXPECT_EQ(d.string("format"), "json");
  EXPECT_EQ(output("Output format vtk").string("format"), "vtk");
  expect_input_error([] { output("Output format vtx"); },
                     "key 'format' expects one of json, csv, vtk, got 'vtx' (did you mean 'vtk'?)", 1, 15);
  expect_input_error([] { output("Output format \"vtk\""); }, "expects one of json, csv, vtk, got string", 1,
                     8);
  expect_input_error([] { output("Output dir 3"); }, "key 'dir' expects a string, got number 3", 1, 8);
}

TEST(DeckParams, AccessorsAndErrors) {
  const auto v = material("Material 7 LinkElastic kn 2 ks 1");
  EXPECT_THROW(v.real("kt"), std::logic_error);  // not declared: a programming error
  EXPECT_THROW(v.has("kt"), std::logic_error);
  EXPECT_THROW(v.integer("kn"), std::logic_error);  // declared as real
  EXPECT_THROW(v.flag("kn"), std::logic_error);
  const auto p = packing("Packing file \"x\"");
  EXPECT_THROW(p.integer("n"), std::logic_error);  // optional, not given, no default
  EXPECT_THROW(p.reals("file"), std::logic_error);
  EXPECT_THROW(particle("Particle 0 coords 1 2 3 radius 1").real("coords"), std::logic_error);  // 3 values

  const InputError e = v.error("ks", "ks is too large");
  EXPECT_EQ(e.message(), "Material 7 (LinkElastic): ks is too large");
  EXPECT_EQ(e.loc().col, 29);
  EXPECT_EQ(v.error("", "bad").loc().col, 1);
}

TEST(DeckParams, DescribeListsEveryParameter) {
  const std::string d = packing_spec().describe("  ");
  EXPECT_EQ(std::count(d.begin(), d.end(), '\n'), 5);
  EXPECT_NE(d.find("  file      string   optional  packing file to read\n"), std::string::npos) << d;
  EXPECT_NE(d.find("  n         integer  optional, >= 1  number of particles\n"), std::string::npos) << d;
  EXPECT_NE(d.find("  radius    real     default 1, > 0  mean radius [m]\n"), std::string::npos) << d;
  EXPECT_NE(particle_spec().describe().find("coords  real[3]  required  centre"), std::string::npos);
  EXPECT_NE(output_spec().describe().find("default \"json\", one of json|csv|vtk"), std::string::npos);
  ParamSpec s;
  s.real("a", "");
  EXPECT_THROW(s.real("a", ""), std::logic_error);  // declared twice
}

// ---------------------------------------------------------------- files

namespace {
std::string temp_path(const std::string& name) {
  return linkfem::test::temp_path("linkfem_test_deck_" + name).string();
}
void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
}  // namespace

TEST(DeckFile, ReadsAndKeepsTheText) {
  const std::string path = temp_path("ok.in");
  const std::string text = "# test\nCell 10 10 10\nOutput dir \"out\"\n";
  write_file(path, text);
  const Deck deck = read_deck(path);
  EXPECT_EQ(deck.path, path);
  EXPECT_EQ(deck.text, text);
  ASSERT_EQ(deck.records.size(), 2u);
  EXPECT_EQ(deck.records[1].keyword.loc.file, path);
  EXPECT_EQ(deck.records[1].keyword.loc.line, 3);
  std::filesystem::remove(path);
}

TEST(DeckFile, MissingFile) {
  const std::string path = temp_path("does_not_exist.in");
  try {
    read_deck(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST(DeckFile, SizeLimit) {
  const std::string path = temp_path("big.in");
  write_file(path, "Cell 1 2 3\n" + std::string(1989, '#'));  // 2000 bytes
  EXPECT_NO_THROW(read_deck(path, 2000));
  try {
    read_deck(path, 1000);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2000 bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("limit of 1000 bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("--max-input-mb N"), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

TEST(DeckFile, BinaryFile) {
  const std::string path = temp_path("binary.h5");
  write_file(path, std::string("\x89HDF\r\n\x1a\n\0\0", 10));
  expect_input_error([&] { read_deck(path); }, "file does not look like a text deck (byte 0x89 at line 1)", 1,
                     1);
  std::filesystem::remove(path);
}
