// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_EXTRACTION_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_EXTRACTION_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_2.h>
#include <CGAL/Labeled_dual_contouring/internal/quadtree_2.h>

#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// An edge of the hybrid complex, p -> q, with the piece on its left and the one on its right.
struct Hybrid_edge_2
{
  long p[2], q[2];
  std::uint32_t left, right;
};

// Calls f(edge) once per minimal edge of the tree (every leaf side that is not cut by a finer
// neighbour's corner, plus the diagonals of split leaves). An edge shared by two leaves of the
// same extent is reported by the lower/left one.
template <class F>
void for_each_hybrid_edge_2(const Quadtree_2& tree, F&& f)
{
  for(const Leaf_2& x : tree.leaves) {
    for(int side = 0; side < 4; ++side) {
      long ni = x.x0, nj = x.y0;
      if(side == 0) nj = x.y0 - 1;
      else if(side == 1) ni = x.x0 + x.w;
      else if(side == 2) nj = x.y0 + x.h;
      else ni = x.x0 - 1;
      if(!tree.has_cell(ni, nj)) continue; // beyond the outside layer: both ends outside
      const Leaf_2& n = tree.leaves[tree.leaf_at(ni, nj)];
      const long mine = side % 2 == 0 ? x.w : x.h, theirs = side % 2 == 0 ? n.w : n.h;
      if(theirs < mine || (theirs == mine && (side == 0 || side == 3))) continue;
      const std::uint32_t px = piece_at_side_2(x, side), pn = piece_at_side_2(n, (side + 2) % 4);
      Hybrid_edge_2 e;
      switch(side) {
      case 0: e = {{x.x0, x.y0}, {x.x0 + x.w, x.y0}, px, pn}; break;
      case 1: e = {{x.x0 + x.w, x.y0}, {x.x0 + x.w, x.y0 + x.h}, px, pn}; break;
      case 2: e = {{x.x0, x.y0 + x.h}, {x.x0 + x.w, x.y0 + x.h}, pn, px}; break;
      default: e = {{x.x0, x.y0}, {x.x0, x.y0 + x.h}, pn, px}; break;
      }
      f(e);
    }
    if(x.diagonal == 0) f(Hybrid_edge_2{{x.x0, x.y0}, {x.x0 + 1, x.y0 + 1}, x.piece + 1, x.piece});
    else if(x.diagonal == 1) f(Hybrid_edge_2{{x.x0 + 1, x.y0}, {x.x0, x.y0 + 1}, x.piece, x.piece + 1});
  }
}

// The mesh in grid-point / piece ids: vertex id v < number_of_points is grid point v, otherwise
// piece v - number_of_points.
struct Raw_mesh_2
{
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> materials;
  std::vector<std::array<std::uint32_t, 2>> segments;
  std::vector<std::array<std::uint32_t, 2>> segment_materials;
};

// The order of the two materials of an interface: meshed materials by label, then the unmeshed
// background, then the outside.
inline std::uint64_t interface_order_key_2(std::uint32_t l, bool mesh_background)
{
  if(l == outside_label) return std::uint64_t(1) << 33;
  if(l == 0 && !mesh_background) return std::uint64_t(1) << 32;
  return l;
}

// Triangles by edges (algorithm.md section 6).
inline void extract_mesh_2(const Grid_2& grid, const Quadtree_2& tree, bool mesh_background, Raw_mesh_2& out)
{
  const std::uint32_t np = std::uint32_t(grid.number_of_points());
  auto meshed = [mesh_background](std::uint32_t l) { return l != outside_label && (l != 0 || mesh_background); };
  for_each_hybrid_edge_2(tree, [&](const Hybrid_edge_2& e) {
    const std::uint32_t lp = grid.label(e.p[0], e.p[1]), lq = grid.label(e.q[0], e.q[1]);
    const bool mp = meshed(lp), mq = meshed(lq);
    if(!mp && !mq && lp == lq) return;
    const std::uint32_t ml = np + e.left, mr = np + e.right;
    if(lp == lq) {
      const std::uint32_t p = grid.vertex_id(e.p[0], e.p[1]), q = grid.vertex_id(e.q[0], e.q[1]);
      out.triangles.push_back({p, q, ml});
      out.materials.push_back(lp);
      out.triangles.push_back({q, p, mr});
      out.materials.push_back(lp);
      return;
    }
    if(mp) {
      out.triangles.push_back({grid.vertex_id(e.p[0], e.p[1]), mr, ml});
      out.materials.push_back(lp);
    }
    if(mq) {
      out.triangles.push_back({grid.vertex_id(e.q[0], e.q[1]), ml, mr});
      out.materials.push_back(lq);
    }
    if(!mp && !mq) return;
    // (mr, ml) has p's material on its left.
    if(interface_order_key_2(lp, mesh_background) < interface_order_key_2(lq, mesh_background)) {
      out.segments.push_back({mr, ml});
      out.segment_materials.push_back({lp, lq});
    } else {
      out.segments.push_back({ml, mr});
      out.segment_materials.push_back({lq, lp});
    }
  });
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
