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
// (one-sided Hausdorff distance, sampled at the vertices and centroids of `from`'s triangles).
inline double interface_distance(const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& from,
                                 const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& to)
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
    for(const auto& p : {a, b, c, CGAL::centroid(a, b, c)}) d = std::max(d, std::sqrt(tree.squared_distance(p)));
  }
  return d;
}

} // namespace ldc_bench

#endif
