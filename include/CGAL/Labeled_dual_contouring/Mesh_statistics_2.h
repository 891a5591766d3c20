// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_MESH_STATISTICS_2_H
#define CGAL_LABELED_DUAL_CONTOURING_MESH_STATISTICS_2_H

#include <CGAL/Labeled_dual_contouring/Triangle_mesh_2.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace CGAL {
namespace Labeled_dual_contouring {

/// The paper's eight configurations of a quad (Zhang & Qian 2012, Fig. 3), in this order in
/// `Mesh_statistics_2::cells_by_case`.
enum class Quad_case_2 : unsigned char {
  case_1 = 0, case_2_1, case_2_2_1, case_2_2_2, case_3_1, case_3_2_1, case_3_2_2, case_4
};
constexpr std::size_t number_of_quad_cases_2 = 8;

inline const char* quad_case_name(Quad_case_2 c)
{
  static const char* const names[] = {"1", "2-1", "2-2-1", "2-2-2", "3-1", "3-2-1", "3-2-2", "4"};
  return names[static_cast<int>(c)];
}

/// \ingroup PkgLabeledDualContouringRef
/// What `labeled_dual_contouring_2()` built, filled when passed with `parameters::statistics()`.
struct Mesh_statistics_2
{
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  std::size_t interface_segments = 0;
  std::size_t materials = 0; ///< distinct meshed materials in the mesh

  /// Quadtree leaves inside the image (pad cells of the outside layer not counted).
  std::size_t leaf_quads = 0;
  std::size_t finest_leaf_quads = 0;
  std::size_t coarsest_leaf_size = 0; ///< edge of the largest leaf, in voxels
  std::size_t pad_cells = 0;
  /// Leaves split into two triangles because they are ambiguous.
  std::size_t split_quads = 0;
  /// Image leaves by configuration of their four corners (a coarse leaf counts once).
  std::array<std::size_t, number_of_quad_cases_2> cells_by_case{};
  /// Leaves larger than one cell with a label change inside (adaptive quadtree).
  std::size_t coarse_interface_leaves = 0;
  /// Minimizers put back to their safe position by the orientation check.
  std::size_t minimizers_reset = 0;

  /// Aspect ratio 2 r_in / r_out: 1 for an equilateral triangle, 0 for a flat one.
  double worst_aspect_ratio = 0;
  double best_aspect_ratio = 0;
  double mean_aspect_ratio = 0;
  /// aspect_histogram[b] counts triangles with ratio in [b/10, (b+1)/10) (the last bin includes 1).
  std::array<std::size_t, 10> aspect_histogram{};
  /// Smallest angle of each triangle, in degrees (60 for an equilateral triangle): worst and mean.
  double worst_min_angle = 0;
  double mean_min_angle = 0;

  double seconds = 0;

  std::size_t ambiguous_cells() const
  {
    return cells_by_case[2] + cells_by_case[3] + cells_by_case[5] + cells_by_case[6];
  }
};

namespace internal {

/// The smallest angle of triangle (a, b, c) in degrees (`Mesh_statistics_2::worst_min_angle`, and
/// the measure improve_triangle_mesh_2() raises); -1 unless it is counterclockwise and not flat in
/// floating point (legality is the exact test, this only ranks).
inline double triangle_min_angle_2(const Triangle_mesh_2::Point_2& a, const Triangle_mesh_2::Point_2& b,
                                   const Triangle_mesh_2::Point_2& c)
{
  const double P[3][2] = {{a.x(), a.y()}, {b.x(), b.y()}, {c.x(), c.y()}};
  const double cross = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[1][1] - P[0][1]) * (P[2][0] - P[0][0]);
  if(!(cross > 0)) return -1.0;
  // The smallest angle is opposite the shortest edge.
  int k = 0;
  double best = std::numeric_limits<double>::infinity();
  for(int i = 0; i < 3; ++i) {
    const double* u = P[(i + 1) % 3];
    const double* w = P[(i + 2) % 3];
    const double l2 = (u[0] - w[0]) * (u[0] - w[0]) + (u[1] - w[1]) * (u[1] - w[1]);
    if(l2 < best) { best = l2; k = i; }
  }
  const double* o = P[k];
  const double* u = P[(k + 1) % 3];
  const double* w = P[(k + 2) % 3];
  const double dot = (u[0] - o[0]) * (w[0] - o[0]) + (u[1] - o[1]) * (w[1] - o[1]);
  return std::atan2(cross, dot) * (180.0 / 3.14159265358979323846);
}

} // namespace internal

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
