// Sampling by number from distributions given by number (uniform, lognormal)
// or by volume (Fuller curve, sieve table); the number densities of the
// latter are derived in docs/derivations.md, "Sampling a grading curve by number".
#include "packing/size_distribution.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace linkfem {
namespace {

double phi_normal(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// ∫_lo^hi d^p dd (p = −1 gives the logarithm).
double power_integral(double lo, double hi, double p) {
  if (p == -1) return std::log(hi / lo);
  return (std::pow(hi, p + 1) - std::pow(lo, p + 1)) / (p + 1);
}

/// Number weight of sieve interval k: its volume fraction spread evenly over
/// [d_k, d_k+1] (passing linear in d), divided by the particle volume ∝ d³.
double sieve_weight(const SizeDistribution& d, size_t k) {
  const double lo = d.sieve_d[k], hi = d.sieve_d[k + 1];
  return (d.sieve_passing[k + 1] - d.sieve_passing[k]) / (hi - lo) * power_integral(lo, hi, -3);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

double SizeDistribution::radius_min() const {
  switch (kind) {
    case Kind::equal: return 0;
    case Kind::uniform: return a;
    case Kind::lognormal: return a * std::exp(-kLognormalCut * b);
    case Kind::fuller: return 0.5 * a;
    case Kind::sieve: return sieve_d.empty() ? 0 : 0.5 * sieve_d.front();
  }
  return 0;
}

double SizeDistribution::radius_max() const {
  switch (kind) {
    case Kind::equal: return 0;
    case Kind::uniform: return b;
    case Kind::lognormal: return a * std::exp(kLognormalCut * b);
    case Kind::fuller: return 0.5 * b;
    case Kind::sieve: return sieve_d.empty() ? 0 : 0.5 * sieve_d.back();
  }
  return 0;
}

double SizeDistribution::sample_radius(PackingRng& rng) const {
  switch (kind) {
    case Kind::equal: return 0;
    case Kind::uniform: return a + (b - a) * rng.uniform();
    case Kind::lognormal:
      for (;;) {  // Box–Muller, tails beyond the cut rejected
        const double u1 = 1 - rng.uniform(), u2 = rng.uniform();
        const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
        if (std::abs(z) <= kLognormalCut) return a * std::exp(b * z);
      }
    case Kind::fuller: {
      // Number CDF F(d) = (dmin^(q−3) − d^(q−3)) / (dmin^(q−3) − dmax^(q−3)), inverted.
      const double e = q - 3, lo = std::pow(a, e), hi = std::pow(b, e);
      const double d = std::pow(lo - rng.uniform() * (lo - hi), 1 / e);
      return 0.5 * std::clamp(d, a, b);
    }
    case Kind::sieve: {
      // The interval by its number weight, then d in it from the density ∝ d^−3.
      const size_t m = sieve_d.size() - 1;
      double total = 0;
      for (size_t k = 0; k < m; ++k) total += sieve_weight(*this, k);
      const double u = rng.uniform() * total, v = rng.uniform();
      double acc = 0;
      size_t k = 0;
      for (; k + 1 < m; ++k) {
        acc += sieve_weight(*this, k);
        if (u < acc) break;
      }
      while (k > 0 && sieve_passing[k + 1] == sieve_passing[k]) --k;  // rounding at an empty interval's edge
      const double lo = sieve_d[k], hi = sieve_d[k + 1];
      const double d = 1 / std::sqrt(1 / (lo * lo) - v * (1 / (lo * lo) - 1 / (hi * hi)));
      return 0.5 * std::clamp(d, lo, hi);
    }
  }
  return 0;
}

double SizeDistribution::radius_moment(int k) const {
  switch (kind) {
    case Kind::equal: return 0;
    case Kind::uniform: return power_integral(a, b, k) / (b - a);
    case Kind::lognormal: {
      const double c = kLognormalCut, ks = k * b;
      return std::pow(a, k) * std::exp(0.5 * ks * ks) * (phi_normal(c - ks) - phi_normal(-c - ks)) /
             (phi_normal(c) - phi_normal(-c));
    }
    case Kind::fuller: {
      // Number density ∝ d^(q−4) on [dmin, dmax].
      const double md = power_integral(a, b, q - 4 + k) / power_integral(a, b, q - 4);
      return md / std::pow(2.0, k);
    }
    case Kind::sieve: {
      double total = 0, sum = 0;
      for (size_t j = 0; j + 1 < sieve_d.size(); ++j) {
        const double w = sieve_weight(*this, j);
        if (w == 0) continue;
        const double lo = sieve_d[j], hi = sieve_d[j + 1];
        total += w;
        sum += w * power_integral(lo, hi, k - 3) / power_integral(lo, hi, -3);
      }
      return sum / total / std::pow(2.0, k);
    }
  }
  return 0;
}

std::string SizeDistribution::describe() const {
  switch (kind) {
    case Kind::equal: return "equal";
    case Kind::uniform: return "uniform rmin " + num(a) + " rmax " + num(b);
    case Kind::lognormal: return "lognormal median " + num(a) + " sigma " + num(b);
    case Kind::fuller: return "fuller dmin " + num(a) + " dmax " + num(b) + " q " + num(q);
    case Kind::sieve:
      if (sieve_d.empty()) return "sieve '" + sieve_file + "'";  // the table not read (here)
      return "sieve '" + sieve_file + "' (" + std::to_string(sieve_d.size()) + " sizes, " + num(sieve_d.front()) +
             " to " + num(sieve_d.back()) + ")";
  }
  return "";
}

void check_size_distribution(const SizeDistribution& d, const std::string& where) {
  auto bad = [&](const std::string& m) { throw InputError(where + ": " + m); };
  auto finite_positive = [&](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) bad(std::string(what) + " must be positive and finite, got " + num(v));
  };
  switch (d.kind) {
    case SizeDistribution::Kind::equal: return;
    case SizeDistribution::Kind::uniform:
      finite_positive(d.a, "uniform: rmin");
      finite_positive(d.b, "uniform: rmax");
      if (d.a > d.b) bad("uniform: rmin " + num(d.a) + " is larger than rmax " + num(d.b));
      break;
    case SizeDistribution::Kind::lognormal:
      finite_positive(d.a, "lognormal: median");
      if (!(d.b >= 0) || !std::isfinite(d.b)) bad("lognormal: sigma must be >= 0 and finite, got " + num(d.b));
      break;
    case SizeDistribution::Kind::fuller:
      finite_positive(d.a, "fuller: dmin");
      finite_positive(d.b, "fuller: dmax");
      if (d.a > d.b) bad("fuller: dmin " + num(d.a) + " is larger than dmax " + num(d.b));
      if (!(d.q > 0 && d.q < 3)) bad("fuller: q must be in (0, 3), got " + num(d.q));
      break;
    case SizeDistribution::Kind::sieve:
      if (d.sieve_d.size() < 2) bad("sieve: the table needs at least two sizes");
      break;
  }
  const double ratio = d.radius_max() / d.radius_min();
  if (!(ratio <= kMaxSizeRatio))
    bad("the size ratio rmax/rmin = " + num(ratio) + " is above " + num(kMaxSizeRatio) +
        " (the neighbour search sizes its cells by the largest particle, so its cost per small particle grows "
        "as the ratio cubed)");
}

SizeDistribution parse_radii_spec(const std::string& spec, const std::string& where) {
  std::vector<std::string> w;
  {
    std::string cur;
    for (char c : spec + " ") {
      if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
        if (!cur.empty()) w.push_back(cur), cur.clear();
      } else {
        cur += c;
      }
    }
  }
  const std::string forms = "'uniform RMIN RMAX', 'lognormal MEDIAN SIGMA', 'fuller DMIN DMAX [Q]', 'sieve FILE' "
                            "or 'equal'";
  if (w.empty()) throw InputError(where + ": expected " + forms);
  SizeDistribution d;
  auto number = [&](size_t i, const char* what) {
    const char* s = w[i].c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      throw InputError(where + ": " + w[0] + ": expected a number for " + what + ", found '" + w[i] + "'");
    return v;
  };
  auto count = [&](size_t lo, size_t hi) {
    if (w.size() - 1 < lo || w.size() - 1 > hi)
      throw InputError(where + ": '" + w[0] + "' takes " + (lo == hi ? std::to_string(lo) : std::to_string(lo) + " or " + std::to_string(hi)) +
                       " value" + (hi == 1 ? "" : "s") + ", got " + std::to_string(w.size() - 1) + " (expected " +
                       forms + ")");
  };
  if (w[0] == "equal") {
    count(0, 0);
  } else if (w[0] == "uniform") {
    count(2, 2);
    d.kind = SizeDistribution::Kind::uniform, d.a = number(1, "rmin"), d.b = number(2, "rmax");
  } else if (w[0] == "lognormal") {
    count(2, 2);
    d.kind = SizeDistribution::Kind::lognormal, d.a = number(1, "median"), d.b = number(2, "sigma");
  } else if (w[0] == "fuller") {
    count(2, 3);
    d.kind = SizeDistribution::Kind::fuller, d.a = number(1, "dmin"), d.b = number(2, "dmax");
    if (w.size() == 4) d.q = number(3, "q");
  } else if (w[0] == "sieve") {
    count(1, 1);
    d.kind = SizeDistribution::Kind::sieve, d.sieve_file = w[1];
    return d;
  } else {
    throw InputError(where + ": unknown distribution '" + w[0] + "'" +
                     did_you_mean(w[0], {"equal", "uniform", "lognormal", "fuller", "sieve"}) + " (expected " +
                     forms + ")");
  }
  check_size_distribution(d, where);
  return d;
}

void parse_sieve_table(const std::string& text, const std::string& name, SizeDistribution& d) {
  d.sieve_d.clear(), d.sieve_passing.clear();
  std::istringstream in(text);
  std::string line;
  int ln = 0, last_line = 0;
  while (std::getline(in, line)) {
    ++ln;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    struct W {
      std::string t;
      int col;
    };
    std::vector<W> w;
    for (size_t i = 0; i < line.size();) {
      if (std::isspace(static_cast<unsigned char>(line[i]))) { ++i; continue; }
      const size_t s = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      w.push_back({line.substr(s, i - s), static_cast<int>(s) + 1});
    }
    if (w.empty()) continue;
    if (w.size() != 2)
      throw InputError(SourceLoc{name, ln, 1}, "expected 2 numbers 'size passing' (a sieve size and the volume "
                                               "fraction passing it), found " + std::to_string(w.size()) + " words");
    double v[2];
    const char* what[2] = {"the size", "the passing fraction"};
    for (int k = 0; k < 2; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(w[k].t.c_str(), &end);
      if (end == w[k].t.c_str() || *end != '\0' || !std::isfinite(v[k]))
        throw InputError(SourceLoc{name, ln, w[k].col},
                         "expected a finite number for " + std::string(what[k]) + ", found '" + w[k].t + "'");
    }
    if (!(v[0] > 0)) throw InputError(SourceLoc{name, ln, w[0].col}, "the size must be positive, found " + w[0].t);
    if (!(v[1] >= 0 && v[1] <= 1))
      throw InputError(SourceLoc{name, ln, w[1].col},
                       "the passing fraction must be in [0, 1] (a fraction of the volume, not a percentage), found " +
                           w[1].t);
    if (!d.sieve_d.empty() && !(v[0] > d.sieve_d.back()))
      throw InputError(SourceLoc{name, ln, w[0].col}, "sizes must increase: " + w[0].t + " follows " +
                                                          num(d.sieve_d.back()) + " (line " +
                                                          std::to_string(last_line) + ")");
    if (!d.sieve_passing.empty() && v[1] < d.sieve_passing.back())
      throw InputError(SourceLoc{name, ln, w[1].col}, "the passing fraction cannot fall with the size: " + w[1].t +
                                                          " follows " + num(d.sieve_passing.back()) + " (line " +
                                                          std::to_string(last_line) + ")");
    d.sieve_d.push_back(v[0]);
    d.sieve_passing.push_back(v[1]);
    last_line = ln;
  }
  if (d.sieve_d.size() < 2)
    throw InputError(SourceLoc{name, ln, 0}, "a sieve table needs at least two lines 'size passing', found " +
                                                 std::to_string(d.sieve_d.size()));
  if (!(d.sieve_passing.back() > d.sieve_passing.front()))
    throw InputError(SourceLoc{name, last_line, 0},
                     "the passing fraction does not rise over the table: no volume between the smallest and the "
                     "largest size");
}

}  // namespace linkfem
