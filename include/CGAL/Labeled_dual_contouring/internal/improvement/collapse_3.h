// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_COLLAPSE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_COLLAPSE_3_H

// Edge contraction of a material-interior vertex onto a neighbour, for the slivers that neither
// flips nor smoothing can fix: a tetrahedron with two short opposite edges, one of them ending at
// a free vertex (the worst left after smoothing on the polycrystals; Klingner & Shewchuk 2007 find
// contraction one of the operations that matter most). Only a vertex whose cells are all finite
// and of one label is removed, and the neighbour u stays where it is, so the cavity (the star of
// v, a ball inside one material) is retriangulated by the cone from u over its boundary: no
// interface face, box face, label or material volume changes, and no other vertex's group does.
// The contraction is made only if every new tetrahedron is positive under the exact
// `CGAL::orientation`, which makes the cone a triangulation of the cavity (each point inside is
// covered as often as the cavity's boundary winds around it, once), and the worst new quality is
// strictly above the worst of the star.

#include <CGAL/Labeled_dual_contouring/internal/improvement/flips_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Edge_collapser_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  typedef Improvement_kernel::Point_3 Point_3;

  Edge_collapser_3(Improvement_complex_3& C, const std::vector<Vertex_stratum_3>& S, int max_star = 64)
    : m_c(C), m_s(S), m_max_star(max_star)
  {}

  std::size_t collapses = 0;

  /// Contracts the best edge of c that has a free end onto its other end, if that raises the
  /// worst quality of the free end's star. True if done (the removed vertex's handle in
  /// `C.vertices` is null from then on; `last_cells()` are the new cells).
  bool improve(Cell_handle c)
  {
    if(m_c.is_infinite(c)) return false;
    int bv = -1, bu = -1;
    double best = -std::numeric_limits<double>::infinity();
    for(int i = 0; i < 4; ++i) {
      // v's star and its worst quality once, for the three other ends.
      double before;
      if(!collect_star(c->vertex(i), before)) continue;
      for(int j = 0; j < 4; ++j) {
        double q;
        if(j != i && evaluate_star(c->vertex(i), c->vertex(j), before, true, q) && q > best) { best = q; bv = i; bu = j; }
      }
    }
    if(bv < 0) return false;
    contract(c->vertex(bv), c->vertex(bu));
    ++collapses;
    return true;
  }

  /// Whether the contraction of v onto u is legal (and, with `require_improvement`, raises the
  /// worst quality of v's star); the worst new quality in `quality`.
  bool evaluate(Vertex_handle v, Vertex_handle u, double& quality, bool require_improvement = true) const
  {
    double before;
    if(!collect_star(v, before)) return false;
    return evaluate_star(v, u, before, require_improvement, quality);
  }

  /// The cells made by the last contraction.
  const std::vector<Cell_handle>& last_cells() const { return m_new; }

  /// Contracts v onto u; `evaluate(v, u, q, false)` must have accepted it. v's cells without u
  /// become cells of u (vertex order kept, so orientation too); the cells of the edge (u, v) go,
  /// their two outer neighbours meet.
  void contract(Vertex_handle v, Vertex_handle u)
  {
    auto& tds = m_c.tds;
    m_star.clear();
    tds.incident_cells(v, std::back_inserter(m_star));
    const std::size_t n = m_star.size();
    m_new.assign(n, Cell_handle());
    for(std::size_t k = 0; k < n; ++k) {
      Cell_handle s = m_star[k];
      if(s->has_vertex(u)) continue;
      Vertex_handle w[4];
      for(int i = 0; i < 4; ++i) w[i] = s->vertex(i) == v ? u : s->vertex(i);
      m_new[k] = tds.create_cell(w[0], w[1], w[2], w[3]);
      m_new[k]->info() = s->info();
    }
    // Where a star cell's face now leads: the new cell in its place, or, for a cell of the edge,
    // the outer cell beyond its face opposite v (which becomes the face of u there).
    auto index_of = [&](Cell_handle s) {
      return std::size_t(std::find(m_star.begin(), m_star.end(), s) - m_star.begin());
    };
    for(std::size_t k = 0; k < n; ++k) {
      Cell_handle s = m_star[k], ns = m_new[k];
      if(ns == Cell_handle()) continue;
      for(int i = 0; i < 4; ++i) {
        Cell_handle m = s->neighbor(i);
        const std::size_t km = m->has_vertex(v) ? index_of(m) : n;
        if(km == n) {
          tds.set_adjacency(ns, i, m, m->index(s));
        } else if(m_new[km] != Cell_handle()) {
          if(k < km) tds.set_adjacency(ns, i, m_new[km], m->index(s));
        } else {
          // m holds u and v: beyond its face opposite v.
          Cell_handle o = m->neighbor(m->index(v));
          tds.set_adjacency(ns, i, o, o->index(m));
        }
      }
    }
    for(Cell_handle ns : m_new)
      if(ns != Cell_handle())
        for(int i = 0; i < 4; ++i) ns->vertex(i)->set_cell(ns);
    for(Cell_handle s : m_star) tds.delete_cell(s);
    m_c.vertices[v->info()] = Vertex_handle();
    tds.delete_vertex(v);
    m_new.erase(std::remove(m_new.begin(), m_new.end(), Cell_handle()), m_new.end());
  }

private:
  // v's star into m_star if v may be removed (a free vertex whose cells are checked to be finite
  // and of one label, not only by its group), with the star's worst quality.
  bool collect_star(Vertex_handle v, double& before) const
  {
    const std::uint32_t id = v->info();
    if(id == Improvement_complex_3::infinite_id || m_c.pinched[id] || m_s[id].kind != Move_kind_3::free) return false;
    m_star.clear();
    m_c.tds.incident_cells(v, std::back_inserter(m_star));
    if(int(m_star.size()) > m_max_star) return false;
    const std::uint32_t label = m_star.front()->info();
    before = std::numeric_limits<double>::infinity();
    for(Cell_handle s : m_star) {
      if(m_c.is_infinite(s) || s->info() != label) return false;
      before = std::min(before, Cell_flipper_3::quality(s));
    }
    return true;
  }

  // The cone from u over m_star's cells without u: legal if all positive, wanted if its worst
  // quality is above `before`, the star's.
  bool evaluate_star(Vertex_handle v, Vertex_handle u, double before, bool require_improvement, double& quality) const
  {
    m_tets.clear();
    double after = std::numeric_limits<double>::infinity();
    for(Cell_handle s : m_star) {
      if(s->has_vertex(u)) continue;
      std::array<Point_3, 4> t;
      for(int k = 0; k < 4; ++k) t[k] = s->vertex(k) == v ? u->point() : s->vertex(k)->point();
      after = std::min(after, improvement_quality_3(t[0], t[1], t[2], t[3]));
      if(require_improvement && !(after > before)) return false;
      m_tets.push_back(t);
    }
    for(const auto& t : m_tets)
      if(!improvement_positive_3(t[0], t[1], t[2], t[3])) return false;
    quality = after;
    return true;
  }

  Improvement_complex_3& m_c;
  const std::vector<Vertex_stratum_3>& m_s;
  int m_max_star;
  mutable std::vector<Cell_handle> m_star;
  mutable std::vector<std::array<Point_3, 4>> m_tets;
  std::vector<Cell_handle> m_new;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_COLLAPSE_3_H
