#include "util/linkfem_option.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "util/error.hpp"

namespace linkfem {

const std::vector<AnyOption>& linkfem_options() {
  static const std::vector<AnyOption> all = {&opts::partition,      &opts::stabilization,
                                             &opts::count_modes,    &opts::hardware_bound,
                                             &opts::sweep_reuse,    &opts::stop_after_step};
  return all;
}

const char* option_name(const AnyOption& o) {
  return std::visit([](auto* p) { return p->name; }, o);
}

namespace {

/// PETSc's spellings of a boolean (PetscOptionsStringToBool); "" is an option given without a value.
std::optional<bool> parse_bool(const std::string& v) {
  for (const char* w : {"", "1", "true", "yes", "on", "TRUE", "YES", "ON", "True", "Yes", "On"})
    if (v == w) return true;
  for (const char* w : {"0", "false", "no", "off", "FALSE", "NO", "OFF", "False", "No", "Off"})
    if (v == w) return false;
  return std::nullopt;
}

std::string got(const std::string& v) { return v.empty() ? "no value" : "'" + v + "'"; }

/// A finite number, all of `v`; none otherwise.
std::optional<double> parse_number(const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x)) return std::nullopt;
  return x;
}

std::string integer_range(const IntegerOption& o) {
  return "an integer in [" + std::to_string(o.min) + ", " + std::to_string(o.max) + "]";
}

std::string real_range(const RealOption& o) {
  char b[64];
  std::snprintf(b, sizeof b, "a number in (%g, %g]", o.min, o.max);
  return b;
}

bool parse(const BoolOption& o, const std::string& v) {
  const auto b = parse_bool(v);
  if (!b) throw InputError(std::string(o.name) + " expects true or false, got " + got(v));
  return *b;
}

PetscInt parse(const IntegerOption& o, const std::string& v) {
  const auto x = parse_number(v);
  if (!x || *x != std::floor(*x) || *x < double(o.min) || *x > double(o.max))
    throw InputError(std::string(o.name) + " expects " + integer_range(o) + ", got " + got(v));
  return PetscInt(*x);
}

double parse(const RealOption& o, const std::string& v) {
  const auto x = parse_number(v);
  if (!x || !(*x > o.min) || *x > o.max)
    throw InputError(std::string(o.name) + " expects " + real_range(o) + ", got " + got(v));
  return *x;
}

std::string parse(const WordOption& o, const std::string& v) {
  std::string list;
  std::vector<std::string> words;
  for (const char* w : o.words) {
    if (v == w) return v;
    list += (list.empty() ? "'" : ", '") + std::string(w) + "'";
    words.push_back(w);
  }
  throw InputError(std::string(o.name) + " expects one of " + list + ", got " + got(v) + did_you_mean(v, words));
}

/// The option's text in the database (empty when given without a value); none when not given.
std::optional<std::string> database_value(const char* name) {
  char value[256] = "";
  PetscBool set = PETSC_FALSE;
  if (PetscOptionsGetString(nullptr, nullptr, name, value, sizeof value, &set) != 0)
    throw std::runtime_error(std::string("PETSc could not read the option ") + name);
  if (!set) return std::nullopt;
  return std::string(value);
}

}  // namespace

std::string option_range(const AnyOption& o) {
  if (auto* i = std::get_if<const IntegerOption*>(&o)) return integer_range(**i);
  if (auto* r = std::get_if<const RealOption*>(&o)) return real_range(**r);
  return "";
}

void check_option_value(const AnyOption& o, const std::string& value) {
  std::visit([&](auto* p) { (void)parse(*p, value); }, o);
}

bool option_fallback(const BoolOption& o, std::int64_t dofs) {
  return o.true_up_to_dofs >= 0 && dofs <= o.true_up_to_dofs ? true : o.fallback;
}

bool read_option(const BoolOption& o, std::int64_t dofs) {
  const auto v = database_value(o.name);
  return v ? parse(o, *v) : option_fallback(o, dofs);
}

bool read_option(const BoolOption& o) {
  if (o.true_up_to_dofs >= 0) throw std::logic_error(std::string(o.name) + " needs the system's size");
  return read_option(o, 0);
}

std::optional<PetscInt> read_option(const IntegerOption& o) {
  const auto v = database_value(o.name);
  return v ? std::optional<PetscInt>(parse(o, *v)) : o.fallback;
}

double read_option(const RealOption& o) {
  const auto v = database_value(o.name);
  return v ? parse(o, *v) : o.fallback;
}

std::string read_option(const WordOption& o) {
  const auto v = database_value(o.name);
  return v ? parse(o, *v) : std::string(o.fallback);
}

}  // namespace linkfem
