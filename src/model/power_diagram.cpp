// Voro++ computes the cells; here each face is matched to the periodic image
// of its neighbour (Voro++ names the neighbour, not its image) and its
// centroid is taken from its polygon.
#include "model/power_diagram.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <voro++.hh>

#include "util/error.hpp"

namespace linkfem {
namespace {

/// Centroid and area of a planar polygon (vertices in order), by a fan of
/// triangles from its first vertex.
std::pair<Eigen::Vector3d, double> polygon_centroid(const std::vector<Eigen::Vector3d>& v) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), nsum = Eigen::Vector3d::Zero();
  double area = 0;
  for (size_t k = 1; k + 1 < v.size(); ++k) {
    const Eigen::Vector3d n = (v[k] - v[0]).cross(v[k + 1] - v[0]);
    nsum += n;
  }
  const Eigen::Vector3d unit = nsum.normalized();
  for (size_t k = 1; k + 1 < v.size(); ++k) {
    const double a = 0.5 * (v[k] - v[0]).cross(v[k + 1] - v[0]).dot(unit);
    c += a * (v[0] + v[k] + v[k + 1]) / 3;
    area += a;
  }
  return {c / area, area};
}

bool positive_shift(const Eigen::Vector3i& s) {
  return s[0] > 0 || (s[0] == 0 && (s[1] > 0 || (s[1] == 0 && s[2] > 0)));
}

/// The diagram with nb[k] blocks of Voro++'s container along axis k.
PowerDiagram compute(const Packing& p, const int nb[3]) {
  const int n = static_cast<int>(p.size());
  PowerDiagram d;
  d.volume.assign(p.size(), 0.0);
  voro::container_periodic_poly con(p.cell[0], 0, p.cell[1], 0, 0, p.cell[2], nb[0], nb[1], nb[2], 8);
  for (int i = 0; i < n; ++i) con.put(i, p.x[i][0], p.x[i][1], p.x[i][2], p.r[i]);
  // Cells in particle order (the loop visits them by block).
  struct Cell {
    std::vector<int> nbr, fv;
    std::vector<double> area, normal, vert;
  };
  std::vector<Cell> cells(p.size());
  voro::c_loop_all_periodic loop(con);
  voro::voronoicell_neighbor c;
  if (loop.start()) do {
      if (!con.compute_cell(c, loop)) continue;  // empty power cell: no faces
      const int id = loop.pid();
      Cell& k = cells[id];
      c.neighbors(k.nbr);
      c.face_areas(k.area);
      c.normals(k.normal);
      c.face_vertices(k.fv);
      c.vertices(k.vert);  // relative to the particle's centre
      d.volume[id] = c.volume();
    } while (loop.inc());
  for (int i = 0; i < n; ++i) {
    const Cell& k = cells[i];
    size_t at = 0;  // position in face_vertices: count, then the vertex indices
    for (size_t f = 0; f < k.nbr.size(); ++f) {
      const int nv = k.fv[at];
      std::vector<Eigen::Vector3d> poly(nv);
      for (int m = 0; m < nv; ++m) {
        const int q = k.fv[at + 1 + m];
        poly[m] = Eigen::Vector3d(k.vert[3 * q], k.vert[3 * q + 1], k.vert[3 * q + 2]);
      }
      at += nv + 1;
      const int j = k.nbr[f];
      if (j < i || j < 0) continue;  // the face is taken from its lower particle
      const Eigen::Vector3d normal(k.normal[3 * f], k.normal[3 * f + 1], k.normal[3 * f + 2]);
      // Voro++ gives no normal (zero) for a face below its tolerance: such a
      // sliver (seen at N = 1e5: area 1e-13 r²) carries no stiffness; leave it out.
      if (normal.squaredNorm() < 0.25) {
        if (k.area[f] > 1e-9 * p.r[i] * p.r[i])
          throw InputError("geometry power: the face of particles " + std::to_string(i) + " and " + std::to_string(j) +
                           " has an area of " + std::to_string(k.area[f]) + " but no normal");
        continue;
      }
      // The image of j that lies along the outward normal: the face of a power
      // diagram is normal to the line of centres.
      Eigen::Vector3i best{0, 0, 0};
      double best_cos = -2, best_len = 0;
      for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b)
          for (int e = -2; e <= 2; ++e) {
            const Eigen::Vector3i s(a, b, e);
            const Eigen::Vector3d br = p.x[j] + s.cast<double>().cwiseProduct(p.cell) - p.x[i];
            const double len = br.norm();
            if (!(len > 0)) continue;
            const double cs = br.dot(normal) / len;
            if (cs > best_cos + 1e-12 || (cs > best_cos - 1e-12 && len < best_len)) best = s, best_cos = cs, best_len = len;
          }
      // Two images of j lie at least a cell side apart, in far apart directions;
      // the tolerance only absorbs the rounding of small faces' normals.
      if (!(best_cos > 1 - 1e-4))
        throw InputError("geometry power: a face of particle " + std::to_string(i) + " matches no periodic image of "
                         "particle " + std::to_string(j) + " (cos " + std::to_string(best_cos) + ")");
      if (j == i && !positive_shift(best)) continue;  // a particle's face with its own image: once
      PowerFace face;
      face.i = i, face.j = j, face.shift = best;
      face.branch = p.x[j] + best.cast<double>().cwiseProduct(p.cell) - p.x[i];
      const auto [cen, area] = polygon_centroid(poly);
      face.centroid = cen;
      face.area = k.area[f];
      (void)area;
      d.faces.push_back(face);
    }
  }
  return d;
}

/// The identities every tessellation of the cell meets (docs/derivations.md,
/// "Power diagram"): the cells fill the cell and each one closes.
bool consistent(const Packing& p, const PowerDiagram& d) {
  double v = 0;
  for (double vi : d.volume) v += vi;
  if (!(std::abs(v - p.volume()) <= 1e-10 * p.volume())) return false;
  std::vector<Eigen::Vector3d> an(p.size(), Eigen::Vector3d::Zero());
  std::vector<double> a(p.size(), 0.0);
  for (const PowerFace& f : d.faces) {
    const Eigen::Vector3d n = f.branch.normalized();
    an[f.i] += f.area * n, an[f.j] -= f.area * n;
    a[f.i] += f.area, a[f.j] += f.area;
  }
  for (size_t i = 0; i < p.size(); ++i)
    if (!(an[i].norm() <= 1e-9 * a[i])) return false;
  return true;
}

}  // namespace

PowerDiagram power_diagram(const Packing& p) {
  if (p.size() == 0) return {};
  // About 5 particles per block (Voro++'s advice for its search), but blocks
  // of at least two largest diameters: with smaller ones Voro++ 0.4.6's
  // periodic radical cells were now and then wrong (a cell lost, or the volumes
  // off by 1e-7, at N = 1e5 with a size ratio 4). Each result is checked;
  // a failed check is retried with blocks twice as large.
  const double rmax = *std::max_element(p.r.begin(), p.r.end());
  const int by_count = std::max(1, static_cast<int>(std::round(std::cbrt(p.size() / 5.0))));
  int nb[3];
  for (int k = 0; k < 3; ++k) nb[k] = std::clamp(static_cast<int>(std::floor(p.cell[k] / (4 * rmax))), 1, by_count);
  for (;;) {
    PowerDiagram d = compute(p, nb);
    if (consistent(p, d)) return d;
    if (nb[0] == 1 && nb[1] == 1 && nb[2] == 1)
      throw InputError("geometry power: the power diagram of the packing does not tile the periodic cell (its cells' "
                       "volumes or faces do not add up); the packing may be degenerate");
    for (int& b : nb) b = std::max(1, b / 2);
  }
}

}  // namespace linkfem
