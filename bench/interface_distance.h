// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Distances between the interface triangles of two meshes of one image (bench_improve: how far
// the improvement moved the interfaces; bench_adaptive_3: adaptive against uniform interfaces).
#ifndef LDC_BENCH_INTERFACE_DISTANCE_H
#define LDC_BENCH_INTERFACE_DISTANCE_H

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ldc_bench {

// Largest distance from an interface triangle of `from` to the interface triangles of `to`
// (one-sided Hausdorff distance), sampled on each triangle of `from` at the points of a barycentric
// grid of at most `step` between neighbours (corners included; at most 32 intervals per side).
// The distance to a set of triangles is 1-Lipschitz, so the true figure is at most the sampled
// one plus step / sqrt(3). Sampling the corners and centroids alone, as the first version did,
// missed the inside of large faces on curved interfaces (0.40 reported where 0.79 was reached,
// bench/README "Interface distance inside the faces").
inline double interface_distance(const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& from,
                                 const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& to, double step)
{
  typedef CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3::Kernel K;
  typedef std::vector<K::Triangle_3>::const_iterator It;
  typedef CGAL::AABB_triangle_primitive<K, It> Primitive;
  typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>> Tree;
  if(to.interface_triangles.empty() || from.interface_triangles.empty()) return 0;
  std::vector<K::Triangle_3> tris;
  tris.reserve(to.interface_triangles.size());
  for(const auto& t : to.interface_triangles) tris.emplace_back(to.points[t[0]], to.points[t[1]], to.points[t[2]]);
  Tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  double d = 0;
  for(const auto& t : from.interface_triangles) {
    const auto &a = from.points[t[0]], &b = from.points[t[1]], &c = from.points[t[2]];
    const double longest = std::sqrt(std::max(CGAL::squared_distance(a, b), std::max(CGAL::squared_distance(b, c), CGAL::squared_distance(c, a))));
    const int n = std::max(1, std::min(32, int(std::ceil(longest / step))));
    for(int i = 0; i <= n; ++i)
      for(int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n, w = double(n - i - j) / n;
        const K::Point_3 p(u * a.x() + v * b.x() + w * c.x(), u * a.y() + v * b.y() + w * c.y(), u * a.z() + v * b.z() + w * c.z());
        d = std::max(d, std::sqrt(tree.squared_distance(p)));
      }
  }
  return d;
}

} // namespace ldc_bench

#endif
