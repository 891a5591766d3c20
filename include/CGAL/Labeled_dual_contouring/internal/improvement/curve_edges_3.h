// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_CURVE_EDGES_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_CURVE_EDGES_3_H

// Zhang & Qian 2012, section 6: "if one tetrahedron has two edges lying on the same boundary curve,
// these two edges form a big angle and the local quality is usually bad ... we make sure that each
// tetrahedron has at most one edge on the boundary curve." The extracted meshes measured have no
// such tetrahedron (bench_improve counts them), but the improvement made hundreds (528 on the
// bundled example), all of good angles, since its measure already refuses bad ones. Only two of
// its operations can make one: a flip or edge removal joining two curve edges at a curve vertex in
// a new tetrahedron, and the contraction of a curve vertex, which makes its two curve neighbours
// neighbours. Both refuse it, so an input that keeps the rule keeps it. Splits (the new vertex is
// on no curve and the new tetrahedra's other vertices are an old one's), moves, tents and interface
// flips (which keep the materials around every curve edge, relabel_cells_3.h) cannot break it.
//
// A curve vertex is one of kind `curve` (group 6, and 3b on a box face); its two neighbours along
// the curve are in its stratum. Two curve edges through a junction point belong to two curves and
// are not counted; nor are box edges, on which three vertices of a tetrahedron cannot lie.

#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

/// The curve as a contraction would leave it: curve vertex v contracted onto its curve neighbour
/// u, w its other neighbour, so that u and w become neighbours. All `none` for no contraction.
struct Curve_contraction_3
{
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t v = none, u = none, w = none;
};

/// Does the tetrahedron of vertex ids `ids` have two edges on one junction curve, that is, a curve
/// vertex with both its curve neighbours among the other three?
inline bool improvement_two_curve_edges_3(const std::vector<Vertex_stratum_3>& S, const std::uint32_t ids[4],
                                          const Curve_contraction_3& k = Curve_contraction_3())
{
  for(int i = 0; i < 4; ++i) {
    const std::uint32_t x = ids[i];
    if(x >= S.size() || S[x].kind != Move_kind_3::curve) continue;
    std::uint32_t a = S[x].curve_neighbors[0], b = S[x].curve_neighbors[1];
    if(k.v != Curve_contraction_3::none && (x == k.u || x == k.w)) {
      const std::uint32_t to = x == k.u ? k.w : k.u;
      if(a == k.v) a = to;
      if(b == k.v) b = to;
    }
    if(a == b) continue;
    bool ha = false, hb = false;
    for(int j = 0; j < 4; ++j) {
      if(j == i) continue;
      ha |= ids[j] == a;
      hb |= ids[j] == b;
    }
    if(ha && hb) return true;
  }
  return false;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_CURVE_EDGES_3_H
