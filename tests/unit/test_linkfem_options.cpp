// The -linkfem_* options: each declared once (util/linkfem_option.hpp); the
// value the code reads without the option is the declared default, and the
// reference's default column says that same value.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "app/linkfem_options.hpp"
#include "fem/linear_solver.hpp"
#include "petsc_test_main.hpp"
#include "util/error.hpp"
#include "util/linkfem_option.hpp"

namespace linkfem {
namespace {

using test::ScopedOption;

bool is_set(const char* name) {
  PetscBool set = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name, &set);
  return set == PETSC_TRUE;
}

/// The reference's row of an option.
CommandFlag reference_row(const std::string& name) {
  for (const auto& f : linkfem_options_spec().flags)
    if (f.name == name) return f;
  ADD_FAILURE() << name << " is not in the reference";
  return {};
}

TEST(LinkfemOptions, EveryOptionReadWithoutItIsItsDeclaredDefaultAndTheReferenceSaysSo) {
  ASSERT_EQ(linkfem_options().size(), linkfem_options_spec().flags.size());
  for (const auto& any : linkfem_options()) {
    const std::string name = option_name(any);
    SCOPED_TRACE(name);
    ASSERT_FALSE(is_set(name.c_str()));
    const std::string shown = reference_row(name).default_text;
    if (auto* b = std::get_if<const BoolOption*>(&any)) {
      const BoolOption& o = **b;
      if (o.true_up_to_dofs >= 0) {
        // The size rule at its edge, and the column's number is that edge.
        EXPECT_TRUE(read_option(o, o.true_up_to_dofs));
        EXPECT_EQ(read_option(o, o.true_up_to_dofs + 1), o.fallback);
        EXPECT_NE(shown.find("up to " + std::to_string(o.true_up_to_dofs) + " DOFs"), std::string::npos) << shown;
      } else {
        EXPECT_EQ(read_option(o), o.fallback);
        EXPECT_EQ(shown, read_option(o) ? "true" : "false");
      }
    } else if (auto* i = std::get_if<const IntegerOption*>(&any)) {
      const IntegerOption& o = **i;
      EXPECT_EQ(read_option(o), o.fallback);
      if (o.fallback) EXPECT_EQ(std::stoll(shown), *read_option(o));
      else EXPECT_EQ(shown, o.unset);
    } else if (auto* r = std::get_if<const RealOption*>(&any)) {
      const RealOption& o = **r;
      EXPECT_EQ(read_option(o), o.fallback);
      EXPECT_DOUBLE_EQ(std::strtod(shown.c_str(), nullptr), read_option(o));
      EXPECT_TRUE(o.fallback > o.min && o.fallback <= o.max);
    } else {
      const WordOption& o = *std::get<const WordOption*>(any);
      EXPECT_EQ(read_option(o), o.fallback);
      EXPECT_EQ(shown, read_option(o));
      check_option_value(any, o.fallback);  // the default is one of the allowed words
    }
  }
}

TEST(LinkfemOptions, TheSolverReadsTheDeclaredStabilization) {
  EXPECT_EQ(stabilization_from_options(), opts::stabilization.fallback);
  ScopedOption eps("-linkfem_stabilization", "1e-6");
  EXPECT_EQ(stabilization_from_options(), 1e-6);
}

TEST(LinkfemOptions, AGivenValueIsReadAndOneOutOfTheDeclaredRangeRefused) {
  {
    ScopedOption o("-linkfem_stop_after_step", "7");
    EXPECT_EQ(read_option(opts::stop_after_step), PetscInt(7));
  }
  {
    ScopedOption o("-linkfem_sweep_reuse", "false");
    EXPECT_FALSE(read_option(opts::sweep_reuse));
  }
  {
    ScopedOption o("-linkfem_count_modes", "");  // given without a value: true, whatever the size
    EXPECT_TRUE(read_option(opts::count_modes, 1 << 30));
  }
  {
    ScopedOption o("-linkfem_partition", "ptscoth");
    try {
      read_option(opts::partition);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("did you mean 'ptscotch'"), std::string::npos) << e.what();
    }
  }
  for (const char* bad : {"0", "-1", "0.2", "nan", "1e300"}) {
    ScopedOption o("-linkfem_stabilization", bad);
    EXPECT_THROW(read_option(opts::stabilization), InputError) << bad;
  }
  ScopedOption o("-linkfem_stop_after_step", "2.5");
  EXPECT_THROW(read_option(opts::stop_after_step), InputError);
}

// The declarations are the only way in: no source reads a -linkfem_ option
// from PETSc's database by its name.
TEST(LinkfemOptions, NoSourceReadsAnOptionPastItsDeclaration) {
  const std::regex direct(R"(PetscOptionsGet\w+\s*\([^;]*"-linkfem_)");
  int files = 0;
  for (const char* dir : {"src", "elements", "materials"})
    for (const auto& e : std::filesystem::recursive_directory_iterator(std::filesystem::path(LINKFEM_SOURCE_DIR) / dir)) {
      if (e.path().extension() != ".cpp" && e.path().extension() != ".hpp") continue;
      std::ifstream in(e.path());
      std::stringstream text;
      text << in.rdbuf();
      ++files;
      EXPECT_FALSE(std::regex_search(text.str(), direct)) << e.path();
    }
  EXPECT_GT(files, 50);
}

TEST(LinkfemOptions, NamesAreUniqueAndCheckedOnTheCommandLine) {
  std::set<std::string> names;
  for (const auto& o : linkfem_options()) {
    EXPECT_EQ(std::string(option_name(o)).rfind("-linkfem_", 0), 0u);
    EXPECT_TRUE(names.insert(option_name(o)).second) << option_name(o);
  }
  EXPECT_NO_THROW(check_linkfem_options({"-linkfem_stabilization", "1e-9", "-ksp_type", "cg"}));
  EXPECT_THROW(check_linkfem_options({"-linkfem_stabilisation", "1e-9"}), InputError);
  EXPECT_THROW(check_linkfem_options({"-linkfem_stop_after_step", "0"}), InputError);
}

}  // namespace
}  // namespace linkfem
