// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VALENCE_4_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VALENCE_4_3_H

// Zhang & Qian 2012, section 6: "there might be vertices embedded in ... a tetrahedron with an
// element valence of 4. Such vertices are first removed." A material-interior vertex with four
// tetrahedra is the centre of a 1-4 split; removing it (the 4-1 flip) is its contraction onto any
// of its four neighbours, which leaves the outer tetrahedron. The extracted meshes have none (they
// would be a flat centre of a lattice cell); the rounds leave a few (none to four per input), of
// good quality since the rounds would otherwise have treated them. A pass after the rounds
// removes each one whose outer tetrahedron is positive (the contraction's exact test) and of
// quality at least the smaller of `floor` and the worst of the four.

#include <CGAL/Labeled_dual_contouring/internal/improvement/collapse_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Valence_4_removal_3
{
  std::size_t found = 0, removed = 0;
};

inline Valence_4_removal_3 remove_valence_4_vertices_3(Improvement_complex_3& C, const std::vector<Vertex_stratum_3>& S,
                                                      Edge_collapser_3& collapser, double floor)
{
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  Valence_4_removal_3 r;
  std::vector<Vertex_handle> around;
  for(std::size_t v = 0; v < C.vertices.size(); ++v) {
    const Vertex_handle vh = C.vertices[v];
    if(vh == Vertex_handle() || S[v].kind != Move_kind_3::free || C.tds.degree(vh) != 4) continue;
    ++r.found;
    around.clear();
    C.tds.adjacent_vertices(vh, std::back_inserter(around));
    for(const Vertex_handle u : around) {
      double q, before;
      if(collapser.evaluate(vh, u, q, false, &before) && q >= std::min(before, floor)) {
        collapser.contract(vh, u);
        ++r.removed;
        break;
      }
    }
  }
  return r;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VALENCE_4_3_H
