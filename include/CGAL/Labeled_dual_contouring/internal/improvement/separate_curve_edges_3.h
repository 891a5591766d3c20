// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SEPARATE_CURVE_EDGES_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SEPARATE_CURVE_EDGES_3_H

// The paper's rule of at most one junction-curve edge per tetrahedron (curve_edges_3.h), as a
// pass after the improvement's rounds. Refusing every operation that breaks the rule cost up to
// 2.5 degrees of worst dihedral angle (bench/README, "One edge per junction curve, valence-4
// vertices"), since the rounds then lose the flips and contractions that fix their worst
// tetrahedra; the tetrahedra that break it are of good angles (20 degrees or more on every input
// measured). So the rounds may make them, and this pass then removes each one it can without
// lowering the quality around it: the best flip or edge removal of one of its faces or edges,
// else the contraction of its curve vertex onto one of its two curve neighbours, with no new
// tetrahedron breaking the rule or under the smaller of the threshold and the worst of the cells
// replaced (the measure read lexicographically: first fewer tetrahedra breaking the rule, then
// quality up to the threshold); else the split of the chord between the two curve neighbours at
// its midpoint, inside a material or on an interface sheet (whose two faces through the chord
// are cut in their plane), each half holding one of the curve edges, with no new tetrahedron
// under the threshold. Flips and contractions alone removed 7% on the bundled example; most
// contractions would invert a tetrahedron. Every legality test of the operations (exact
// orientation, labels, link condition, interface distance, volume budget) is theirs.

#include <CGAL/Labeled_dual_contouring/internal/improvement/collapse_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/curve_edges_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/flips_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/insertion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Curve_edge_separation_3
{
  std::size_t found = 0;     ///< tetrahedra breaking the rule before the pass
  std::size_t left = 0;      ///< tetrahedra breaking it after
};

/// Tetrahedra (as sorted vertex ids, in the TDS's order) with two edges on one junction curve.
inline std::vector<std::array<std::uint32_t, 4>> two_curve_edge_tetrahedra_3(const Improvement_complex_3& C,
                                                                            const std::vector<Vertex_stratum_3>& S)
{
  std::vector<std::array<std::uint32_t, 4>> out;
  for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) {
    if(C.is_infinite(it)) continue;
    const std::uint32_t ids[4] = {it->vertex(0)->info(), it->vertex(1)->info(), it->vertex(2)->info(), it->vertex(3)->info()};
    if(improvement_two_curve_edges_3(S, ids)) out.push_back({ids[0], ids[1], ids[2], ids[3]});
  }
  return out;
}

/// Runs the pass (at most `sweeps` times over what is left); `flipper` and `collapser` keep the
/// rule from then on. A flip or contraction must leave no new tetrahedron under the smaller of
/// `floor` and the worst quality of the cells it replaces, a chord split none under `floor`.
inline Curve_edge_separation_3 separate_curve_edges_3(Improvement_complex_3& C, std::vector<Vertex_stratum_3>& S,
                                                      Cell_flipper_3& flipper, Edge_collapser_3& collapser,
                                                      Edge_splitter_3& splitter, double floor, int sweeps = 3)
{
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  flipper.set_one_curve_edge_rule(&S);
  collapser.one_curve_edge_rule = true;
  Curve_edge_separation_3 r;
  std::vector<std::array<std::uint32_t, 4>> todo = two_curve_edge_tetrahedra_3(C, S);
  r.found = todo.size();
  for(int sweep = 0; sweep < sweeps && !todo.empty(); ++sweep) {
    std::size_t applied = 0;
    for(const auto& ids : todo) {
      Vertex_handle V[4];
      bool gone = false;
      for(int k = 0; k < 4; ++k) gone |= (V[k] = C.vertices[ids[k]]) == Vertex_handle();
      Cell_handle c;
      int i0, i1, i2, i3;
      if(gone || !C.is_cell(V[0], V[1], V[2], V[3], c, i0, i1, i2, i3)) continue;
      // The curve vertex with both its curve neighbours in c (the first, if two).
      int iv = -1;
      for(int i = 0; i < 4 && iv < 0; ++i) {
        const Vertex_stratum_3& s = S[ids[i]];
        if(s.kind == Move_kind_3::curve && s.curve_neighbors[0] != s.curve_neighbors[1] &&
           c->has_vertex(C.vertices[s.curve_neighbors[0]]) && c->has_vertex(C.vertices[s.curve_neighbors[1]]))
          iv = c->index(V[i]);
      }
      if(iv < 0) continue;
      const Vertex_handle v = c->vertex(iv);
      const Vertex_stratum_3& sv = S[v->info()];
      auto wanted = [floor](double after, double before) { return after >= std::min(before, floor); };
      // A flip or edge removal (of the face between the two curve edges, if it is inside c's
      // material, or of the chord, if it is).
      Cell_flipper_3::Candidate best;
      if(flipper.best_operation(c, false, wanted, best)) {
        flipper.apply(c, best);
        ++applied;
        continue;
      }
      // The contraction of v onto a curve neighbour, along the curve.
      Vertex_handle cu;
      double cq = -std::numeric_limits<double>::infinity();
      for(const std::uint32_t u : sv.curve_neighbors) {
        double q, before;
        if(collapser.evaluate(v, C.vertices[u], q, false, &before) && wanted(q, before) && q > cq) {
          cq = q;
          cu = C.vertices[u];
        }
      }
      if(cu != Vertex_handle()) {
        collapser.contract(v, cu);
        ++applied;
        continue;
      }
      // The split of the chord between v's curve neighbours: each half holds one curve edge.
      const int iu = c->index(C.vertices[sv.curve_neighbors[0]]), iw = c->index(C.vertices[sv.curve_neighbors[1]]);
      if(splitter.split_at_midpoint(c, iu, iw, floor)) ++applied;
    }
    todo = two_curve_edge_tetrahedra_3(C, S);
    if(applied == 0) break;
  }
  r.left = todo.size();
  return r;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SEPARATE_CURVE_EDGES_3_H
