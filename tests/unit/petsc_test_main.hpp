#pragma once
/// main() for unit tests that need PETSc (and so MPI): PetscInitialize around
/// RUN_ALL_TESTS. Include once, in the test's .cpp; it wins over gtest_main.
/// Also small helpers to build a model from deck text in memory.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "deck/record.hpp"
#include "model/model_input.hpp"
#include "util/error.hpp"

namespace linkfem::test {

/// Read a model from deck text; `files` maps the paths named in the deck
/// (relative to an empty deck folder) to their contents.
inline ModelInput model_input_from_text(const std::string& deck_text,
                                        const std::map<std::string, std::string>& files = {}) {
  Deck deck;
  deck.path = "test.in";
  deck.text = deck_text;
  deck.records = tokenize_deck(deck.text, deck.path);
  const TextFileReader reader = [&](const std::string& path, const SourceLoc& where) -> std::string {
    auto it = files.find(path);
    if (it == files.end()) throw InputError(where, "test: no in-memory file '" + path + "'");
    return it->second;
  };
  return read_model_input(deck, reader);
}

/// A packing file's text (`# cell`, then `x y z r` with round-trip precision).
template <class Packing>
std::string packing_text(const Packing& p) {
  std::ostringstream o;
  o.precision(17);
  o << "# cell " << p.cell.x() << " " << p.cell.y() << " " << p.cell.z() << "\n";
  for (size_t a = 0; a < p.size(); ++a)
    o << p.x[a].x() << " " << p.x[a].y() << " " << p.x[a].z() << " " << p.r[a] << "\n";
  return o.str();
}

/// Scoped PETSc option: set on construction, cleared on destruction.
class ScopedOption {
 public:
  ScopedOption(const char* name, const char* value) : name_(name) {
    PetscOptionsSetValue(nullptr, name, value);
  }
  ~ScopedOption() { PetscOptionsClearValue(nullptr, name_.c_str()); }

 private:
  std::string name_;
};

/// Runs `set_up` once for the whole test program, after PetscInitialize (a
/// PETSc option all of a file's tests share, say). At namespace scope:
///   const bool kQuiet = linkfem::test::for_all_tests([] { ... });
inline bool for_all_tests(std::function<void()> set_up) {
  struct Once : ::testing::Environment {
    std::function<void()> fn;
    void SetUp() override { fn(); }
  };
  auto* env = new Once;  // gtest owns registered environments
  env->fn = std::move(set_up);
  ::testing::AddGlobalTestEnvironment(env);
  return true;
}

}  // namespace linkfem::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 3;
  const int code = RUN_ALL_TESTS();
  PetscFinalize();
  return code;
}
