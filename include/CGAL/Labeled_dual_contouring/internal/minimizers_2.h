// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MINIMIZERS_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MINIMIZERS_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/qef_2.h>
#include <CGAL/Labeled_dual_contouring/internal/quadtree_2.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// One piece of the hybrid tree (a quad leaf, one triangle of a split leaf, or a collapsed pad
// leaf) and its minimizer. `safe` is the position at which every triangle around the piece is
// positively oriented (algorithm.md section 4).
struct Piece_2
{
  std::array<double, 2> position{0, 0};
  std::array<double, 2> safe{0, 0};
  std::uint32_t leaf = 0;
};

// Fraction of a cell (or of the barycentric range of a triangle) kept free around a minimizer:
// minimizers strictly inside their piece are what makes the fans around edges non-degenerate.
constexpr double minimizer_margin_2 = 0.1;

// Side s of a leaf: 0 bottom, 1 right, 2 top, 3 left. Which piece of the leaf borders it.
inline std::uint32_t piece_at_side_2(const Leaf_2& leaf, int side)
{
  if(leaf.diagonal < 0) return leaf.piece;
  if(leaf.diagonal == 0) return leaf.piece + ((side == 0 || side == 1) ? 0u : 1u);
  return leaf.piece + ((side == 0 || side == 3) ? 0u : 1u);
}

// Corners (cell-grid offsets from the leaf origin) of triangle t (0 or 1) of a split level-0 leaf.
inline void split_triangle_corners_2(int diagonal, int t, int corners[3][2])
{
  static const int quad[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  static const int tri[2][2][3] = {{{0, 1, 2}, {0, 2, 3}}, {{0, 1, 3}, {1, 2, 3}}};
  for(int k = 0; k < 3; ++k) {
    corners[k][0] = quad[tri[diagonal][t][k]][0];
    corners[k][1] = quad[tri[diagonal][t][k]][1];
  }
}

// Hermite data on the grid segment (i,j) -> (i,j) + e_axis, whose ends differ. With cell_size > 1
// the segment covers several pixel steps; the crossing is at the first pixel step where the label
// of (i,j) ends, which is where the oracle has a crossing.
template <class Oracle>
void grid_crossing_2(const Oracle& oracle, const Grid_2& grid, long i, long j, int axis,
                     std::array<double, 2>& point, std::array<double, 2>& normal)
{
  std::size_t p[2] = {std::size_t(i * grid.step), std::size_t(j * grid.step)};
  const auto a = oracle.label(p[0], p[1]);
  for(long k = 0; k + 1 < grid.step; ++k) {
    std::size_t q[2] = {p[0], p[1]};
    ++q[axis];
    if(oracle.label(q[0], q[1]) != a) break;
    p[axis] = q[axis];
  }
  const Hermite_data<2> h = oracle.crossing(p[0], p[1], axis);
  point[0] = grid.origin[0] + double(p[0]) * grid.spacing[0];
  point[1] = grid.origin[1] + double(p[1]) * grid.spacing[1];
  point[axis] += h.t * grid.spacing[axis];
  normal = h.normal;
}

// The safe position of an unsplit leaf: its centre; a pad leaf's on the rectangle side, at the
// middle of its image segment (algorithm.md sections 4 and 8b).
inline std::array<double, 2> leaf_safe_position_2(const Grid_2& grid, const Leaf_2& leaf)
{
  std::array<double, 2> x;
  for(int a = 0; a < 2; ++a) {
    const bool padded = a == 0 ? leaf.pad_x : leaf.pad_y;
    const long lo = a == 0 ? leaf.x0 : leaf.y0;
    const long len = a == 0 ? leaf.w : leaf.h;
    x[a] = padded ? (lo == -1 ? grid.box_min(a) : grid.box_max(a))
                  : 0.5 * (grid.coordinate(a, lo) + grid.coordinate(a, lo + len));
  }
  return x;
}

// Pulls x towards the centroid of triangle (a,b,c) until every barycentric coordinate is at least
// the margin.
inline std::array<double, 2> pull_into_triangle_2(const std::array<double, 2>& a, const std::array<double, 2>& b,
                                                  const std::array<double, 2>& c, const std::array<double, 2>& x)
{
  const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
  const double l1 = ((x[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (x[1] - a[1])) / det;
  const double l2 = ((b[0] - a[0]) * (x[1] - a[1]) - (x[0] - a[0]) * (b[1] - a[1])) / det;
  const double l[3] = {1 - l1 - l2, l1, l2};
  const double third = 1.0 / 3.0;
  double lambda = 1;
  for(double lk : l)
    if(lk < minimizer_margin_2) lambda = std::min(lambda, (third - minimizer_margin_2) / (third - lk));
  const std::array<double, 2> g{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
  if(lambda >= 1) return x;
  return {g[0] + lambda * (x[0] - g[0]), g[1] + lambda * (x[1] - g[1])};
}

// Assigns pieces to the leaves (after the split decisions) and places every minimizer.
// `coarse_minimizer(leaf)`: a pointer to the QEF minimizer of an image leaf of level > 0 over all
// the crossings it covers, clamped into it (adaptive_quadtree_2.h made it while merging), or null
// when the leaf holds one label.
template <class Oracle, class CoarseMinimizer>
void place_minimizers_2(const Oracle& oracle, const Grid_2& grid, Quadtree_2& tree, bool use_qef,
                        double svd_threshold, const CoarseMinimizer& coarse_minimizer, std::vector<Piece_2>& pieces)
{
  std::size_t n = 0;
  for(Leaf_2& leaf : tree.leaves) {
    leaf.piece = std::uint32_t(n);
    n += leaf.diagonal < 0 ? 1 : 2;
  }
  pieces.assign(n, Piece_2());
  auto gp = [&grid](long i, long j) {
    return std::array<double, 2>{grid.coordinate(0, i), grid.coordinate(1, j)};
  };
  // Adds the Hermite data of every changing grid segment on a side of the leaf.
  auto add_side = [&](const Leaf_2& leaf, int side, Qef_2& qef) {
    const int axis = (side % 2 == 0) ? 0 : 1;
    const long len = axis == 0 ? leaf.w : leaf.h;
    for(long k = 0; k < len; ++k) {
      long i = leaf.x0, j = leaf.y0;
      if(side == 0) i += k;
      else if(side == 1) { i += leaf.w; j += k; }
      else if(side == 2) { i += k; j += leaf.h; }
      else j += k;
      const long i1 = i + (axis == 0), j1 = j + (axis == 1);
      if(!grid.inside(i, j) || !grid.inside(i1, j1) || grid.label(i, j) == grid.label(i1, j1)) continue;
      std::array<double, 2> p, nrm;
      grid_crossing_2(oracle, grid, i, j, axis, p, nrm);
      qef.add(p, nrm);
    }
  };
  for(std::uint32_t li = 0; li < tree.leaves.size(); ++li) {
    const Leaf_2& leaf = tree.leaves[li];
    if(leaf.pad()) {
      // Collapsed: padded coordinates on the rectangle's sides, the other one from the 1D problem
      // of its image segment.
      Piece_2& pc = pieces[leaf.piece];
      pc.leaf = li;
      pc.safe = leaf_safe_position_2(grid, leaf);
      std::array<double, 2> x = pc.safe;
      if(use_qef && leaf.pad_x != leaf.pad_y) {
        const int a = leaf.pad_x ? 1 : 0; // the free axis
        const long fi = leaf.pad_x ? (leaf.x0 == -1 ? 0 : grid.g[0] - 1) : leaf.x0;
        const long fj = leaf.pad_y ? (leaf.y0 == -1 ? 0 : grid.g[1] - 1) : leaf.y0;
        const long len = a == 0 ? leaf.w : leaf.h;
        // The image segment is a side of the image leaf: its labels change at most once
        // (algorithm.md section 8b), so the first change is the crossing.
        for(long k = 0; k < len; ++k) {
          const long si = fi + (a == 0 ? k : 0), sj = fj + (a == 1 ? k : 0);
          if(grid.label(si, sj) == grid.label(si + (a == 0), sj + (a == 1))) continue;
          std::array<double, 2> p, nrm;
          grid_crossing_2(oracle, grid, si, sj, a, p, nrm);
          const double lo = grid.coordinate(a, a == 0 ? fi : fj), hi = grid.coordinate(a, (a == 0 ? fi : fj) + len);
          const double m = minimizer_margin_2 * (hi - lo);
          x[a] = std::min(std::max(p[a], lo + m), hi - m);
          break;
        }
      }
      pc.position = x;
      continue;
    }
    const std::array<double, 2> lo = gp(leaf.x0, leaf.y0), hi = gp(leaf.x0 + leaf.w, leaf.y0 + leaf.h);
    if(leaf.diagonal < 0) {
      Piece_2& pc = pieces[leaf.piece];
      pc.leaf = li;
      pc.safe = leaf_safe_position_2(grid, leaf);
      pc.position = pc.safe;
      if(!use_qef) continue;
      if(leaf.level > 0) {
        if(const std::array<double, 2>* x = coarse_minimizer(leaf)) pc.position = *x; // else the centre stays
        continue;
      }
      Qef_2 qef;
      for(int s = 0; s < 4; ++s) add_side(leaf, s, qef);
      if(qef.size() == 0) continue;
      const std::array<double, 2> x = qef.solve(svd_threshold);
      for(int a = 0; a < 2; ++a) {
        const double m = minimizer_margin_2 * (hi[a] - lo[a]);
        pc.position[a] = std::min(std::max(x[a], lo[a] + m), hi[a] - m);
      }
      continue;
    }
    for(int t = 0; t < 2; ++t) {
      Piece_2& pc = pieces[leaf.piece + t];
      pc.leaf = li;
      int c[3][2];
      split_triangle_corners_2(leaf.diagonal, t, c);
      std::array<std::array<double, 2>, 3> v;
      for(int k = 0; k < 3; ++k) v[k] = gp(leaf.x0 + c[k][0], leaf.y0 + c[k][1]);
      pc.safe = {(v[0][0] + v[1][0] + v[2][0]) / 3, (v[0][1] + v[1][1] + v[2][1]) / 3};
      pc.position = pc.safe;
      if(!use_qef) continue;
      Qef_2 qef;
      for(int s = 0; s < 4; ++s)
        if(piece_at_side_2(leaf, s) == leaf.piece + std::uint32_t(t)) add_side(leaf, s, qef);
      // The diagonal has no oracle crossing; a change on it (fixed-rule split) only pulls the
      // mass point to its midpoint.
      const long d0[2][2] = {{0, 0}, {1, 0}}, d1[2][2] = {{1, 1}, {0, 1}};
      const int dg = leaf.diagonal;
      if(grid.label(leaf.x0 + d0[dg][0], leaf.y0 + d0[dg][1]) != grid.label(leaf.x0 + d1[dg][0], leaf.y0 + d1[dg][1])) {
        const std::array<double, 2> a = gp(leaf.x0 + d0[dg][0], leaf.y0 + d0[dg][1]);
        const std::array<double, 2> b = gp(leaf.x0 + d1[dg][0], leaf.y0 + d1[dg][1]);
        qef.add_mass_point({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])});
      }
      if(qef.size() == 0) continue;
      pc.position = pull_into_triangle_2(v[0], v[1], v[2], qef.solve(svd_threshold));
    }
  }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
