// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_RELABEL_CELLS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_RELABEL_CELLS_3_H

// The interface operations of Zhang & Qian 2012, section 6, done by moving one tetrahedron across
// the interface. On the polycrystals nearly all of the worst tetrahedra left by flips and smoothing
// lie folded over one interface with a material B: their dihedral angles at the interface edges are
// the interface's own bends, which no tangential move changes. A tetrahedron T of material A
//   - with three faces on B around a vertex v (a "tent"): v is a valence-3 interface vertex over
//     T's base abc ("vertices embedded in a triangle with valence number 3 ... are first removed").
//     T joins B: the interface there becomes abc, v becomes a free vertex inside B;
//   - with two faces on B around an edge vw: T joins B, which flips the interface edge vw to the
//     opposite edge xy (the paper's 2-2 flip, on an interface); vw is then inside B and can be
//     removed by the ordinary flips.
// The driver keeps the change only if a flip or a move then raises the worst quality.
//
// Why topology is kept: T meets the rest of A exactly in the closed disc of its faces on A, and B
// exactly in the closed disc of its faces on B. For a tent: v and its edges lie in no other cell of
// A, and T's base has A beyond it. For an edge flip: every other cell around vw is of B, and every
// other cell around xy is of A (so B does not touch xy, which would close the disc into an annulus,
// and xy does not become a junction edge). Moving a ball glued along a closed disc from one region to
// the other changes neither region's topology nor its manifoldness. Every vertex and edge keeps the
// set of materials around it, except vw (then inside B) and the tent's apex, so the other
// vertices' strata stay right. The volume T carries from A to B is charged to the volume budget; the
// interface moves by at most T's height over the new interface faces, and, with an interface
// distance D, not at all where a new interface face (sampled, smoothing_3.h) would lie farther than D from the
// unimproved interface (tents and interface flips were what kept the Voronoi polycrystals'
// interfaces 0.54-0.58 voxel from the unimproved ones under D = 0.4; bench/README).

#include <CGAL/Labeled_dual_contouring/internal/improvement/smoothing_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/volume_budget_3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Cell_relabeler_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;

  /// What was changed, to undo it if nothing improves afterwards.
  struct Change
  {
    Cell_handle cell;
    bool tent = false;
    std::uint32_t apex = 0, from = 0, to = 0; // apex: tents only
    double volume = 0;
    Vertex_stratum_3 stratum;
  };

  /// `R` (may be null) and `interface_distance` (if > 0): the new interface faces (sampled) must
  /// lie within that distance of the unimproved interface of their pair.
  Cell_relabeler_3(Improvement_complex_3& C, std::vector<Vertex_stratum_3>& S, Material_volume_budget_3* budget,
                   const Improvement_reference_3* R = nullptr, double interface_distance = 0)
    : m_c(C), m_s(S), m_budget(budget), m_r(R), m_distance(interface_distance)
  {}

  std::size_t tents = 0, edge_flips = 0;

  /// If c is a tent or lies on an interface edge it may flip, and the volume budget allows it: c
  /// joins the material beyond those faces; true then, with what to undo in `change`.
  bool relabel(Cell_handle c, Change& change)
  {
    if(m_c.is_infinite(c)) return false;
    const std::uint32_t a = c->info();
    std::uint32_t b = 0;
    int on_a[4], on_b[4], na = 0, nb = 0;
    for(int i = 0; i < 4; ++i) {
      const Cell_handle n = c->neighbor(i);
      if(m_c.is_infinite(n)) return false;
      if(n->info() == a)
        on_a[na++] = i;
      else {
        if(nb > 0 && n->info() != b) return false;
        b = n->info();
        on_b[nb++] = i;
      }
      if(m_c.pinched[c->vertex(i)->info()]) return false;
    }
    if(nb == 3) {
      // Faces on B are those opposite the other three vertices: they meet at v = vertex(on_a[0]).
      const Vertex_handle v = c->vertex(on_a[0]);
      if(m_s[v->info()].kind != Move_kind_3::surface) return false;
      m_cells.clear();
      m_c.star(v, m_cells);
      if(!all_of_label(m_cells, c, b)) return false;
      change.tent = true;
      change.apex = v->info();
    } else if(nb == 2) {
      // Faces on B are opposite x and y: they meet along vw; the faces on A along xy.
      if(!around_edge_of_label(c, on_a[0], on_a[1], b) || !around_edge_of_label(c, on_b[0], on_b[1], a)) return false;
      change.tent = false;
    } else
      return false;
    if(!near_reference(c, on_a, na, a, b)) return false;
    const double vol = CGAL::volume(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
    if(m_budget) {
      const Material_budget::Measures before{{a, 0.0}, {b, 0.0}}, after{{a, -vol}, {b, vol}};
      if(!m_budget->allows(before, after)) return false;
      m_budget->charge(before, after);
    }
    change.cell = c;
    change.from = a;
    change.to = b;
    change.volume = vol;
    c->info() = b;
    if(change.tent) {
      change.stratum = m_s[change.apex];
      Vertex_stratum_3 inside;
      inside.group = 4;
      inside.kind = Move_kind_3::free;
      m_s[change.apex] = inside;
      ++tents;
    } else
      ++edge_flips;
    return true;
  }

  /// Undoes `relabel` (the cell must still exist: nothing else was applied since).
  void undo(const Change& change)
  {
    change.cell->info() = change.from;
    if(change.tent) {
      m_s[change.apex] = change.stratum;
      --tents;
    } else
      --edge_flips;
    if(m_budget) {
      const Material_budget::Measures before{{change.from, 0.0}, {change.to, 0.0}},
          after{{change.from, change.volume}, {change.to, -change.volume}};
      m_budget->charge(before, after);
    }
  }

private:
  // Whether c's faces `faces[0..n)`, between a and b once c has joined b, lie within
  // the interface distance of the unimproved interface of (a, b) around their vertices.
  bool near_reference(Cell_handle c, const int* faces, int n, std::uint32_t a, std::uint32_t b) const
  {
    if(!m_r || !(m_distance > 0)) return true;
    for(int k = 0; k < n; ++k) {
      const double d2 = face_reference_squared_distance_3(*m_r, c, faces[k], a, b, m_distance, m_distance * m_distance);
      // No reference triangle of the pair around the face (vertices inserted since): not judged.
      if(d2 < std::numeric_limits<double>::infinity() && d2 > m_distance * m_distance) return false;
    }
    return true;
  }

  // Whether every cell around the edge (i, j) of c but c is finite and of `label`.
  bool around_edge_of_label(Cell_handle c, int i, int j, std::uint32_t label) const
  {
    auto it = m_c.tds.incident_cells(c, i, j), end = it;
    do {
      if(Cell_handle(it) != c && (m_c.is_infinite(it) || it->info() != label)) return false;
    } while(++it != end);
    return true;
  }

  // Whether every cell of `cells` but `except` is finite and of `label`.
  bool all_of_label(const std::vector<Cell_handle>& cells, Cell_handle except, std::uint32_t label) const
  {
    for(Cell_handle s : cells)
      if(s != except && (m_c.is_infinite(s) || s->info() != label)) return false;
    return true;
  }

  Improvement_complex_3& m_c;
  std::vector<Vertex_stratum_3>& m_s;
  Material_volume_budget_3* m_budget;
  const Improvement_reference_3* m_r;
  double m_distance;
  std::vector<Cell_handle> m_cells;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_RELABEL_CELLS_3_H
