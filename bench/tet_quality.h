// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDC_BENCH_TET_QUALITY_H
#define LDC_BENCH_TET_QUALITY_H

// One quality function applied to both meshes of a comparison, so that a difference in the
// figures comes from the meshes and not from two definitions of the same word.

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ldc_bench {

struct Tet_quality
{
  std::size_t tetrahedra = 0;
  double min_dihedral_deg = 180;
  double max_dihedral_deg = 0;
  double worst_edge_ratio = 1;  // longest / shortest edge; 1 is best
  double worst_joe_liu = 1;     // 12 (3V)^(2/3) / sum of squared edges; 1 for the regular tet
  double min_volume = std::numeric_limits<double>::infinity();
  std::size_t below_5_deg = 0;  // tets with a dihedral angle below 5 degrees (slivers)
  std::size_t non_positive = 0; // tets with volume <= 0 in floating point
};

inline Tet_quality tet_quality(const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& m)
{
  typedef std::array<double, 3> V;
  auto sub = [](const V& a, const V& b) { return V{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto cross = [](const V& a, const V& b) {
    return V{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const double pi = 3.14159265358979323846;
  // Edge (i,j) of a tet and the two vertices opposite it: the dihedral angle at that edge is the
  // angle between the faces (i,j,k) and (i,j,l).
  static const int E[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                              {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  Tet_quality q;
  q.tetrahedra = m.tetrahedra.size();
  for(const auto& t : m.tetrahedra) {
    V p[4];
    for(int i = 0; i < 4; ++i) {
      const auto& P = m.points[t[i]];
      p[i] = V{P.x(), P.y(), P.z()};
    }
    const double vol = dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0]))) / 6;
    q.min_volume = std::min(q.min_volume, vol);
    if(!(vol > 0)) ++q.non_positive;
    double lmin2 = std::numeric_limits<double>::infinity(), lmax2 = 0, lsum2 = 0;
    double amin = 180, amax = 0;
    for(const auto& e : E) {
      const V d = sub(p[e[1]], p[e[0]]);
      const double l2 = dot(d, d);
      lmin2 = std::min(lmin2, l2);
      lmax2 = std::max(lmax2, l2);
      lsum2 += l2;
      // Face normals projected on the plane orthogonal to the edge give the interior angle.
      const V nk = cross(d, sub(p[e[2]], p[e[0]]));
      const V nl = cross(d, sub(p[e[3]], p[e[0]]));
      const double c = dot(nk, nl) / std::sqrt(dot(nk, nk) * dot(nl, nl));
      const double a = std::acos(std::max(-1.0, std::min(1.0, c))) * 180 / pi;
      if(a == a) { amin = std::min(amin, a); amax = std::max(amax, a); }
    }
    q.min_dihedral_deg = std::min(q.min_dihedral_deg, amin);
    q.max_dihedral_deg = std::max(q.max_dihedral_deg, amax);
    if(amin < 5) ++q.below_5_deg;
    if(lmin2 > 0) q.worst_edge_ratio = std::max(q.worst_edge_ratio, std::sqrt(lmax2 / lmin2));
    else q.worst_edge_ratio = std::numeric_limits<double>::infinity();
    const double jl = vol > 0 ? 12 * std::pow(3 * vol, 2.0 / 3.0) / lsum2 : 0;
    q.worst_joe_liu = std::min(q.worst_joe_liu, jl);
  }
  if(m.tetrahedra.empty()) q.min_volume = 0;
  return q;
}

} // namespace ldc_bench

#endif
