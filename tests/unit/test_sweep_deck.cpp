// The sweep deck (`Analysis sweep` + `Sweep` records) read into SweepOptions:
// the lists and scalars as written, packing files relative to the deck, and
// refusals with file:line:col.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "analysis/sweep_deck.hpp"
#include "deck/record.hpp"
#include "model/model_input.hpp"
#include "util/error.hpp"

using namespace linkfem;

namespace {

ModelInput read(const std::string& text, const std::string& path = "d.in") {
  Deck deck;
  deck.path = path;
  deck.text = text;
  deck.records = tokenize_deck(text, path);
  return read_model_input(deck, [](const std::string& p, const SourceLoc& at) -> std::string {
    throw InputError(at, "no file reading in this test: " + p);
  });
}

SweepOptions options(const std::string& text, const std::string& path = "d.in") {
  const ModelInput in = read(text, path);
  EXPECT_EQ(in.analysis, "sweep");
  return sweep_options_from_deck(in.analysis_params, in.analysis_records, in.deck_dir);
}

/// The InputError of `text`, as "line:col: message".
std::string error_of(const std::string& text) {
  try {
    options(text);
  } catch (const InputError& e) {
    return std::to_string(e.loc().line) + ":" + std::to_string(e.loc().col) + ": " + e.message();
  }
  return "no error";
}

}  // namespace

TEST(SweepDeck, ListsAndScalarsAsWritten) {
  const SweepOptions o = options(
      "Analysis sweep csv \"runs/s.csv\" kn 2.5 radius 0.5 threads 1 count_modes\n"
      "Sweep n 100 200 seeds 1 2 3\n"
      "Sweep ratio 1.05 1.3 \\\n"
      "      ksr 0.1 1 1e1\n");
  EXPECT_EQ(o.n, (std::vector<std::int64_t>{100, 200}));
  EXPECT_EQ(o.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(o.ratios, (std::vector<double>{1.05, 1.3}));
  EXPECT_EQ(o.ksr, (std::vector<double>{0.1, 1.0, 10.0}));
  EXPECT_TRUE(o.packing_files.empty());
  EXPECT_EQ(o.csv, "runs/s.csv");  // the runner puts it in the output folder
  EXPECT_EQ(o.cache_dir, "");      // the runner's default: the CSV's folder/packings
  EXPECT_DOUBLE_EQ(o.kn, 2.5);
  EXPECT_DOUBLE_EQ(o.radius, 0.5);
  EXPECT_EQ(o.threads, 1);
  EXPECT_TRUE(o.count_modes);
  EXPECT_TRUE(o.reuse);
}

TEST(SweepDeck, DefaultsAreThoseOfTheCommandLine) {
  const SweepOptions o = options("Analysis sweep\nSweep n 50 seeds 7 ratio 1.3 ksr 1\n");
  EXPECT_EQ(o.csv, "sweep.csv");
  EXPECT_DOUBLE_EQ(o.kn, 1.0);
  EXPECT_DOUBLE_EQ(o.radius, 1.0);
  EXPECT_EQ(o.threads, 0);
  EXPECT_FALSE(o.count_modes);
}

TEST(SweepDeck, PackingFilesAreRelativeToTheDeck) {
  const std::string dir = LINKFEM_TEST_DATA;
  const SweepOptions o =
      options("Analysis sweep\nSweep packings \"yade_N100_s1.txt\" ratio 1.3 ksr 1\n", dir + "/sweep.in");
  ASSERT_EQ(o.packing_files.size(), 1u);
  EXPECT_TRUE(std::filesystem::equivalent(o.packing_files[0], dir + "/yade_N100_s1.txt"))
      << o.packing_files[0];
}

TEST(SweepDeck, RefusalsSayWhereAndWhat) {
  const std::string head = "Analysis sweep\n";
  EXPECT_EQ(error_of(head + "Sweep n 100 seeds 1 ratio 1.3 ksr 1\nSweep ksr 2\n"),
            "3:7: Sweep: key 'ksr' given twice (first at d.in:2:31)");
  EXPECT_EQ(error_of(head + "Sweep n 100.5 seeds 1 ratio 1.3 ksr 1\n"),
            "2:9: Sweep: key 'n' expects integers, got 100.5");
  EXPECT_EQ(error_of(head + "Sweep n 8 seeds 1 ratio 1.3 ksr 1\n"),
            "2:9: Sweep: n values must be >= 16 (the generator's minimum) and <= 1000000000, got 8");
  // k_S = 0 (a central-force network) is a valid run; below it is not.
  EXPECT_EQ(error_of(head + "Sweep n 100 seeds 1 ratio 1.3 ksr -0.1\n"),
            "2:35: Sweep: ksr values must be >= 0, got -0.1");
  EXPECT_EQ(error_of(head + "Sweep n 100 seeds 1 ratio 1.3 ksr nan\n"),
            "2:35: Sweep: key 'ksr' expects finite numbers, got word 'nan'");
  EXPECT_EQ(error_of(head + "Sweep n 100 seeds 1 ratio ksr 1\n"),
            "2:21: Sweep: key 'ratio' expects one or more numbers, got word 'ksr'");
  EXPECT_EQ(error_of(head + "Sweep 1.3\n"),
            "2:7: Sweep: expected a key (n, seeds, packings, ratio or ksr), got number 1.3");
  EXPECT_EQ(error_of(head + "Sweep n 100 ratio 1.3 ksr 1\n"),
            "2:7: Sweep: 'n' needs 'seeds' (the generator seeds, e.g. 'seeds 1 2 3')");
  EXPECT_EQ(
      error_of(head + "Sweep n 100 seeds 1 packings \"a.txt\" ratio 1.3 ksr 1\n"),
      "2:21: Sweep: 'packings' replaces 'n' and 'seeds' ('n' is given at d.in:2:7): use one or the other");
  EXPECT_EQ(error_of(head + "Sweep packings \"no_such_packing.txt\" ratio 1.3 ksr 1\n"),
            "2:16: Sweep: packing file 'no_such_packing.txt' not found");
  EXPECT_EQ(error_of(head + "Sweep packings 3 ratio 1.3 ksr 1\n"),
            "2:16: Sweep: key 'packings' expects file names (quoted strings), got number 3");
  EXPECT_EQ(error_of(head + "Sweep n 100 seeds 1 ksr 1\n"),
            "1:1: Analysis (sweep): expected 'Sweep ratio R1 R2 ...' (the interaction ratios I_R)");
  EXPECT_EQ(
      error_of(head + "Sweep ratio 1.3 ksr 1\n"),
      "1:1: Analysis (sweep): no packings: expected 'Sweep n N1 N2 ... seeds S1 S2 ...' or 'Sweep packings "
      "\"FILE\" ...'");
  EXPECT_EQ(error_of("Analysis sweep kn -1\nSweep n 100 seeds 1 ratio 1.3 ksr 1\n"),
            "1:19: Analysis (sweep): kn must be > 0, got -1");
  // Model records: the sweep makes its own.
  const std::string e =
      error_of(head + "Sweep n 100 seeds 1 ratio 1.3 ksr 1\nMaterial 1 LinkElastic kn 1 ks 1\n");
  EXPECT_EQ(e.rfind("3:1: a 'Material' record does not belong in an 'Analysis sweep' deck", 0), 0u) << e;
}
