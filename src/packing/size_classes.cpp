#include "packing/size_classes.hpp"

#include <algorithm>
#include <cmath>

namespace linkfem {

std::vector<double> size_class_edges(const SizeDistribution& d, const std::vector<double>& r) {
  if (r.empty()) return {};
  const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
  if (d.kind == SizeDistribution::Kind::sieve) {
    std::vector<double> e;
    for (double s : d.sieve_d) e.push_back(0.5 * s);
    return e;
  }
  if (*hi <= *lo * (1 + 1e-12)) return {*lo, *hi};
  constexpr int kClasses = 4;
  std::vector<double> e(kClasses + 1);
  for (int k = 0; k <= kClasses; ++k) e[k] = *lo * std::pow(*hi / *lo, double(k) / kClasses);
  e.front() = *lo, e.back() = *hi;
  return e;
}

std::vector<SizeClass> size_class_stats(const Packing& p, const std::vector<double>& edges, const ContactNetwork& net) {
  const size_t nc = edges.size() < 2 ? 0 : edges.size() - 1;
  std::vector<SizeClass> c(nc);
  if (nc == 0) return c;
  for (size_t k = 0; k < nc; ++k) c[k].r_lo = edges[k], c[k].r_hi = edges[k + 1];
  auto class_of = [&](double r) {
    const size_t k = std::upper_bound(edges.begin(), edges.end(), r) - edges.begin();
    return std::min(nc - 1, k == 0 ? 0 : k - 1);
  };
  const size_t n = p.size();
  std::vector<std::int32_t> cls(n);
  std::vector<std::int64_t> contacts(n, 0), firm(n, 0);  // all contacts; between non-rattlers
  for (const auto& [i, j] : net.pairs) {
    ++contacts[i], ++contacts[j];
    if (!net.rattler[i] && !net.rattler[j]) ++firm[i], ++firm[j];
  }
  std::vector<double> z_sum(nc, 0), firm_sum(nc, 0);
  for (size_t i = 0; i < n; ++i) {
    SizeClass& s = c[cls[i] = static_cast<std::int32_t>(class_of(p.r[i]))];
    ++s.count;
    s.phi += 4.0 / 3.0 * M_PI * p.r[i] * p.r[i] * p.r[i];
    z_sum[cls[i]] += contacts[i];
    if (net.rattler[i])
      ++s.rattlers;
    else
      firm_sum[cls[i]] += firm[i];
  }
  for (size_t k = 0; k < nc; ++k) {
    c[k].phi /= p.volume();
    c[k].z = c[k].count ? z_sum[k] / c[k].count : 0;
    const std::int64_t others = c[k].count - c[k].rattlers;
    c[k].z_nonrattler = others ? firm_sum[k] / others : 0;
  }
  return c;
}

}  // namespace linkfem
