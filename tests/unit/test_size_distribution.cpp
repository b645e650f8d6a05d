// The generator's size distributions, sampled with a fixed seed, against
// values derived here independently: the moments of the number distributions
// by quadrature or closed form, and for the grading curves (given by volume)
// the volume fraction passing each size, which the sampling by number must
// reproduce (docs/derivations.md, "Sampling a grading curve by number").
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "packing/size_distribution.hpp"

using namespace linkfem;

namespace {

constexpr int kSamples = 40000;

std::vector<double> sample(const SizeDistribution& d, std::uint64_t seed = 7) {
  PackingRng rng(seed);
  std::vector<double> r(kSamples);
  for (auto& x : r) x = d.sample_radius(rng);
  return r;
}

/// Mean and variance of the sample, with their standard errors.
struct Moments {
  double mean, var, se_mean, se_var;
};
Moments moments(const std::vector<double>& r) {
  const double n = r.size();
  double m = 0;
  for (double x : r) m += x;
  m /= n;
  double m2 = 0, m4 = 0;
  for (double x : r) m2 += (x - m) * (x - m), m4 += std::pow(x - m, 4);
  m2 /= n, m4 /= n;
  return {m, m2, std::sqrt(m2 / n), std::sqrt((m4 - m2 * m2) / n)};
}

/// Simpson's rule with n (even) intervals.
template <class F>
double simpson(F f, double a, double b, int n = 20000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4 : 2);
  return s * h / 3;
}

/// The fraction of the sampled volume with diameter below `d`, and its
/// standard error (delta method for a ratio of sums).
std::pair<double, double> volume_passing(const std::vector<double>& r, double d) {
  double vs = 0, below = 0;
  for (double x : r) vs += x * x * x, below += (2 * x < d) ? x * x * x : 0;
  const double p = below / vs;
  double e2 = 0;
  for (double x : r) {
    const double v = x * x * x, ind = 2 * x < d ? 1 : 0;
    e2 += v * v * (ind - p) * (ind - p);
  }
  return {p, std::sqrt(e2) / vs};
}

SizeDistribution fuller(double dmin, double dmax, double q) {
  SizeDistribution d;
  d.kind = SizeDistribution::Kind::fuller;
  d.a = dmin, d.b = dmax, d.q = q;
  return d;
}

}  // namespace

TEST(SizeDistribution, UniformMeanAndVarianceMatchTheClosedForm) {
  const SizeDistribution d = parse_radii_spec("uniform 0.5 2", "test");
  const auto r = sample(d);
  const Moments m = moments(r);
  EXPECT_NEAR(m.mean, 1.25, 4 * m.se_mean);
  EXPECT_NEAR(m.var, 1.5 * 1.5 / 12, 4 * m.se_var);
  for (double x : r) ASSERT_TRUE(x >= 0.5 && x <= 2);
  EXPECT_NEAR(d.radius_moment(1), 1.25, 1e-14);
  EXPECT_NEAR(d.radius_moment(2) - 1.25 * 1.25, 1.5 * 1.5 / 12, 1e-14);
}

TEST(SizeDistribution, TruncatedLognormalMatchesQuadrature) {
  const double median = 1.3, sigma = 0.35;
  const SizeDistribution d = parse_radii_spec("lognormal, 1.3, 0.35", "test");
  // Density of R with ln R ~ N(ln median, sigma²), cut at ±3 sigma.
  const double lo = median * std::exp(-3 * sigma), hi = median * std::exp(3 * sigma);
  auto pdf = [&](double x) {
    const double z = std::log(x / median) / sigma;
    return std::exp(-0.5 * z * z) / x;
  };
  const double z0 = simpson(pdf, lo, hi);
  const double mean = simpson([&](double x) { return x * pdf(x); }, lo, hi) / z0;
  const double mean2 = simpson([&](double x) { return x * x * pdf(x); }, lo, hi) / z0;
  EXPECT_NEAR(d.radius_moment(1), mean, 1e-9);
  EXPECT_NEAR(d.radius_moment(2), mean2, 1e-9);
  const auto r = sample(d);
  const Moments m = moments(r);
  EXPECT_NEAR(m.mean, mean, 4 * m.se_mean);
  EXPECT_NEAR(m.var, mean2 - mean * mean, 4 * m.se_var);
  for (double x : r) ASSERT_TRUE(x >= lo * (1 - 1e-15) && x <= hi * (1 + 1e-15));
}

TEST(SizeDistribution, FullerSampledByNumberGivesTheCurveByVolume) {
  // Passing by volume (d/dmax)^q, truncated below dmin and renormalised:
  // P(d) = (d^q − dmin^q) / (dmax^q − dmin^q).
  for (double q : {0.5, 0.3, 1.0}) {
    const double dmin = 2, dmax = 8;
    const SizeDistribution d = fuller(dmin, dmax, q);
    const auto r = sample(d, 11);
    for (double size : {2.5, 3.0, 4.0, 5.0, 6.5, 7.5}) {
      const auto [p, se] = volume_passing(r, size);
      const double expect = (std::pow(size, q) - std::pow(dmin, q)) / (std::pow(dmax, q) - std::pow(dmin, q));
      EXPECT_NEAR(p, expect, 4 * se) << "q " << q << " d " << size;
    }
    const Moments m = moments(r);
    EXPECT_NEAR(m.mean, d.radius_moment(1), 4 * m.se_mean) << q;
    EXPECT_NEAR(m.var, d.radius_moment(2) - std::pow(d.radius_moment(1), 2), 4 * m.se_var) << q;
    for (double x : r) ASSERT_TRUE(x >= 1 && x <= 4);
  }
  EXPECT_EQ(parse_radii_spec("fuller 1 4", "test").q, 0.5);
}

TEST(SizeDistribution, SieveTableSampledByNumberGivesItsVolumeFractions) {
  SizeDistribution d = parse_radii_spec("sieve grading.txt", "test");
  parse_sieve_table("# size passing\n1 0.1\n2 0.3\n  \n4 0.6 # comment\n5 0.6\n8 1.0\n", "grading.txt", d);
  check_size_distribution(d, "test");
  ASSERT_EQ(d.sieve_d.size(), 5u);
  const auto r = sample(d, 3);
  // The fines below the first sieve are left out: fractions of the 0.9 above it.
  const double sizes[] = {2, 4, 5, 8}, passing[] = {0.3, 0.6, 0.6, 1.0};
  for (int k = 0; k < 4; ++k) {
    const auto [p, se] = volume_passing(r, sizes[k] * (1 + 1e-12));
    EXPECT_NEAR(p, (passing[k] - 0.1) / 0.9, 4 * se + 1e-12) << sizes[k];
  }
  for (double x : r) ASSERT_FALSE(x > 2 && x < 2.5) << "no particle in the empty interval [4, 5]";
  const Moments m = moments(r);
  EXPECT_NEAR(m.mean, d.radius_moment(1), 4 * m.se_mean);
  EXPECT_NEAR(m.var, d.radius_moment(2) - std::pow(d.radius_moment(1), 2), 4 * m.se_var);
}

TEST(SizeDistribution, SameSeedSameRadii) {
  const SizeDistribution d = fuller(1, 4, 0.5);
  EXPECT_EQ(sample(d, 5), sample(d, 5));
  EXPECT_NE(sample(d, 5), sample(d, 6));
}

TEST(SizeDistribution, BadSpecsAreInputErrors) {
  auto message = [](const std::string& spec) {
    try {
      parse_radii_spec(spec, "pack: --radii");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("gauss 1 2").rfind("pack: --radii: unknown distribution 'gauss'", 0), 0u) << message("gauss 1 2");
  EXPECT_NE(message("unifrom 1 2").find("(did you mean 'uniform'?)"), std::string::npos);
  EXPECT_EQ(message("uniform 2 1"), "pack: --radii: uniform: rmin 2 is larger than rmax 1");
  EXPECT_EQ(message("uniform -1 1"), "pack: --radii: uniform: rmin must be positive and finite, got -1");
  EXPECT_NE(message("uniform 1").find("'uniform' takes 2 values, got 1"), std::string::npos);
  EXPECT_NE(message("fuller 1 4 0.5 2").find("'fuller' takes 2 or 3 values, got 4"), std::string::npos);
  EXPECT_EQ(message("fuller 1 4 3"), "pack: --radii: fuller: q must be in (0, 3), got 3");
  EXPECT_NE(message("fuller 1 4 x").find("expected a number for q, found 'x'"), std::string::npos);
  EXPECT_NE(message("uniform 0.01 1").find("size ratio rmax/rmin = 100 is above 20"), std::string::npos);
  EXPECT_NE(message("lognormal 1 -0.1").find("sigma must be >= 0"), std::string::npos);
  EXPECT_NE(message("").find("expected 'uniform RMIN RMAX'"), std::string::npos);
}

TEST(SizeDistribution, BadSieveTablesNameTheLine) {
  auto message = [](const std::string& text) {
    SizeDistribution d;
    d.kind = SizeDistribution::Kind::sieve;
    try {
      parse_sieve_table(text, "g.txt", d);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("1 0.1\n2 0.5\n1.5 0.7\n"), "g.txt:3:1: sizes must increase: 1.5 follows 2 (line 2)");
  EXPECT_EQ(message("1 0.1\n2 0.5\n3 0.4\n"),
            "g.txt:3:3: the passing fraction cannot fall with the size: 0.4 follows 0.5 (line 2)");
  EXPECT_NE(message("1 10\n2 100\n").find("g.txt:1:3: the passing fraction must be in [0, 1]"), std::string::npos);
  EXPECT_EQ(message("1 0.1\n-2 0.5\n"), "g.txt:2:1: the size must be positive, found -2");
  EXPECT_NE(message("1 0.1 3\n").find("g.txt:1:1: expected 2 numbers 'size passing'"), std::string::npos);
  EXPECT_NE(message("1 0.1\n2 abc\n").find("g.txt:2:3: expected a finite number for the passing fraction"),
            std::string::npos);
  EXPECT_NE(message("# only\n1 0.5\n").find("a sieve table needs at least two lines"), std::string::npos);
  EXPECT_NE(message("1 0.5\n2 0.5\n").find("g.txt:2: the passing fraction does not rise"), std::string::npos);
}
