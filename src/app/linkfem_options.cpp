#include "app/linkfem_options.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "util/error.hpp"

namespace linkfem {

namespace {

enum class Kind { Bool, Integer, Real, Word };

struct OptionSpec {
  const char* name;
  Kind kind;
  double min = 0, max = 0;          // Integer, Real: the closed range allowed
  std::vector<std::string> words;  // Word: the values allowed
  const char* value;               // the value's placeholder in the reference (Integer, Real)
  const char* default_text;        // what the reader of the option uses without it
  const char* doc;
};

const std::vector<OptionSpec>& specs() {
  static const std::vector<OptionSpec> s = {
      {"-linkfem_partition", Kind::Word, 0, 0, {"metis", "ptscotch", "contiguous"}, "", "metis",
       "partitioner of the particles over the ranks (docs/parallel.md)"},
      // The relative diagonal shift of the stabilised preconditioner (linear_solver.hpp):
      // it must stay small against 1 or the preconditioner no longer resembles K.
      {"-linkfem_stabilization", Kind::Real, 1e-300, 0.1, {}, "EPS", "1e-8",
       "relative shift ε·S of the preconditioning matrix that keeps the zero-energy modes "
       "(docs/architecture.md)"},
      {"-linkfem_count_modes", Kind::Bool, 0, 0, {}, "", "true up to 3 000 DOFs",
       "count the zero-energy modes (a sparse factorisation) in a homogenization"},
      {"-linkfem_hardware_bound", Kind::Bool, 0, 0, {}, "", "false",
       "a homogenization measures the memory bandwidth and one SpMV and reports its phases in those units"},
      {"-linkfem_sweep_reuse", Kind::Bool, 0, 0, {}, "", "true",
       "a sweep keeps the link graph, matrices and solver set-up of a (packing, I_R) for all k_S/k_N"},
      {"-linkfem_stop_after_step", Kind::Integer, 1, 2147483647.0, {}, "K", "never",
       "end a quasistatic run after step K's outputs and checkpoint, as an interruption would (tests)"},
  };
  return s;
}

/// PETSc's spellings of a boolean (PetscOptionsStringToBool).
bool is_bool(const std::string& v) {
  for (const char* w : {"", "1", "0", "true", "false", "yes", "no", "on", "off", "TRUE", "FALSE", "YES", "NO", "ON",
                        "OFF", "True", "False", "Yes", "No", "On", "Off"})
    if (v == w) return true;
  return false;
}

std::string range_text(const OptionSpec& o) {
  auto num = [&](double x) {
    char b[32];
    std::snprintf(b, sizeof b, o.kind == Kind::Integer ? "%.0f" : "%g", x);
    return std::string(b);
  };
  return o.kind == Kind::Integer ? "an integer in [" + num(o.min) + ", " + num(o.max) + "]"
                                 : "a number in (0, " + num(o.max) + "]";
}

/// The values an option accepts, as the reference's value column shows them.
std::string value_text(const OptionSpec& o) {
  switch (o.kind) {
    case Kind::Bool:
      return "true|false";
    case Kind::Word: {
      std::string w;
      for (const auto& v : o.words) w += (w.empty() ? "" : "|") + v;
      return w;
    }
    default:
      return o.value;
  }
}

CommandFlag as_flag(const OptionSpec& o) {
  const bool ranged = o.kind == Kind::Integer || o.kind == Kind::Real;
  return {o.name, value_text(o), o.default_text, std::string(o.doc) + (ranged ? "; " + range_text(o) : ""), {}};
}

void check_value(const OptionSpec& o, const std::string& v) {
  const std::string got = v.empty() ? "no value" : "'" + v + "'";
  switch (o.kind) {
    case Kind::Bool:
      if (!is_bool(v)) throw InputError(std::string(o.name) + " expects true or false, got " + got);
      return;
    case Kind::Word: {
      std::string list;
      for (const auto& w : o.words) {
        if (v == w) return;
        list += (list.empty() ? "'" : ", '") + w + "'";
      }
      throw InputError(std::string(o.name) + " expects one of " + list + ", got " + got + did_you_mean(v, o.words));
    }
    case Kind::Integer:
    case Kind::Real: {
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(v.c_str(), &end);
      const bool number = !v.empty() && *end == '\0' && errno != ERANGE && std::isfinite(x);
      const bool whole = o.kind == Kind::Real || (number && x == std::floor(x));
      if (!number || !whole || x < o.min || x > o.max)
        throw InputError(std::string(o.name) + " expects " + range_text(o) + ", got " + got);
      return;
    }
  }
}

}  // namespace

CommandSpec linkfem_options_spec() {
  CommandSpec spec{"", "linkfem ... -linkfem_NAME VALUE", "LinkFEM's own options in the PETSc options database, "
                   "given to any command that runs under PETSc (a deck, sweep, calibrate); a misspelt name or a "
                   "value out of range stops the run before any work.", {}, ""};
  for (const auto& o : specs()) spec.flags.push_back(as_flag(o));
  return spec;
}

std::string linkfem_option_help(const std::string& name) {
  for (const auto& o : specs())
    if (o.name == name) return flag_lines({as_flag(o)});
  throw std::logic_error("no -linkfem_ option " + name);
}

std::vector<std::string> linkfem_option_names() {
  std::vector<std::string> names;
  for (const auto& o : specs()) names.push_back(o.name);
  return names;
}

void check_linkfem_options(const std::vector<std::string>& args) {
  for (size_t a = 0; a < args.size(); ++a) {
    const std::string& s = args[a];
    if (s.rfind("-linkfem_", 0) != 0) continue;
    const OptionSpec* spec = nullptr;
    for (const auto& o : specs())
      if (s == o.name) spec = &o;
    if (!spec)
      throw InputError("unknown option '" + s + "'" + did_you_mean(s, linkfem_option_names()) +
                       " (LinkFEM's own options: " + [] {
                         std::string l;
                         for (const auto& n : linkfem_option_names()) l += (l.empty() ? "" : ", ") + n;
                         return l;
                       }() + ")");
    // The value is the next word unless that is another option (a negative
    // number is a value, as PETSc reads it).
    std::string value;
    if (a + 1 < args.size()) {
      const std::string& n = args[a + 1];
      const bool option = n.size() > 1 && n[0] == '-' && !(std::isdigit((unsigned char)n[1]) || n[1] == '.');
      if (!option) value = args[++a];
    }
    check_value(*spec, value);
  }
}

}  // namespace linkfem
