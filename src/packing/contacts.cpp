#include "packing/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "packing/neighbor_list.hpp"

namespace linkfem {

std::vector<bool> find_rattlers(std::size_t n,
                                const std::vector<std::pair<std::int32_t, std::int32_t>>& pairs) {
  // Adjacency in compressed rows, then peel particles of degree < 4.
  std::vector<std::int64_t> start(n + 1, 0);
  for (const auto& [i, j] : pairs) ++start[i + 1], ++start[j + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::int32_t> adj(start[n]);
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (const auto& [i, j] : pairs) adj[fill[i]++] = j, adj[fill[j]++] = i;
  }
  std::vector<int> degree(n);
  std::vector<bool> rattler(n, false);
  std::vector<std::int32_t> stack;
  for (std::size_t i = 0; i < n; ++i) {
    degree[i] = static_cast<int>(start[i + 1] - start[i]);
    if (degree[i] < 4) rattler[i] = true, stack.push_back(static_cast<std::int32_t>(i));
  }
  while (!stack.empty()) {
    const std::int32_t i = stack.back();
    stack.pop_back();
    for (std::int64_t m = start[i]; m < start[i + 1]; ++m) {
      const std::int32_t j = adj[m];
      if (!rattler[j] && --degree[j] < 4) rattler[j] = true, stack.push_back(j);
    }
  }
  return rattler;
}

ContactStats contact_stats(const Packing& p, double touch_tol, int threads, ContactNetwork* network) {
  ContactStats st;
  const std::size_t n = p.size();
  st.particles = static_cast<std::int64_t>(n);
  if (n == 0) return st;
  const double rmax = *std::max_element(p.r.begin(), p.r.end());
  // Slightly beyond the contact range, so no contact is lost to rounding.
  const double cutoff = 2 * rmax * (1 + touch_tol) * (1 + 1e-9);
  // Positions must lie in [0, C) for the cell list; a packing read or made by
  // the generator does.
  NeighborList list;
  list.build(p.x, p.cell, cutoff, threads);
  const double edges[] = {-1e-3, -1e-4, -1e-5, -1e-6, 0.0, 1e-6, 1e-5, 1e-4, 1e-3};
  st.gaps.push_back({-std::numeric_limits<double>::infinity(), edges[0], 0});
  for (size_t k = 0; k + 1 < std::size(edges); ++k) st.gaps.push_back({edges[k], edges[k + 1], 0});
  st.gaps.push_back({edges[std::size(edges) - 1], std::numeric_limits<double>::infinity(), 0});
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
  st.min_distance_ratio = std::numeric_limits<double>::infinity();
  double overlap_sum = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t m = list.start[i]; m < list.start[i + 1]; ++m) {
      const std::int32_t j = list.nbr[m];
      if (static_cast<std::size_t>(j) < i) continue;
      const double sig = p.r[i] + p.r[j];
      const double d = min_image(p.x[j] - p.x[i], p.cell).norm();
      const double h = d / sig - 1;
      st.min_distance_ratio = std::min(st.min_distance_ratio, d / sig);
      const double ov = std::max(0.0, sig - d) / (0.5 * sig);
      st.max_overlap = std::max(st.max_overlap, ov);
      if (h > touch_tol) continue;
      pairs.emplace_back(static_cast<std::int32_t>(i), j);
      overlap_sum += ov;
      for (auto& g : st.gaps)
        if (h >= g.lo && h < g.hi) ++g.count;
    }
  if (!std::isfinite(st.min_distance_ratio)) st.min_distance_ratio = 0;
  st.contacts = static_cast<std::int64_t>(pairs.size());
  st.z_all = 2.0 * st.contacts / n;
  st.mean_overlap = st.contacts ? overlap_sum / st.contacts : 0.0;
  const std::vector<bool> rattler = find_rattlers(n, pairs);
  std::int64_t kept = 0;
  for (const auto& [i, j] : pairs)
    if (!rattler[i] && !rattler[j]) ++kept;
  st.rattlers = std::count(rattler.begin(), rattler.end(), true);
  const std::int64_t others = st.particles - st.rattlers;
  st.z_nonrattler = others > 0 ? 2.0 * kept / others : 0.0;
  if (network) network->pairs = std::move(pairs), network->rattler = rattler;
  return st;
}

}  // namespace linkfem
