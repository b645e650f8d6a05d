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

}  // namespace

PowerDiagram power_diagram(const Packing& p) {
  const int n = static_cast<int>(p.size());
  PowerDiagram d;
  d.volume.assign(p.size(), 0.0);
  if (n == 0) return d;
  // About 5 particles per block (Voro++'s advice for its search).
  const int nb = std::max(1, static_cast<int>(std::round(std::cbrt(n / 5.0))));
  voro::container_periodic_poly con(p.cell[0], 0, p.cell[1], 0, 0, p.cell[2], nb, nb, nb, 8);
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
      if (!(best_cos > 1 - 1e-8))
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

}  // namespace linkfem
