// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_INSERTION_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_INSERTION_3_H

// Vertex insertion by edge split, for tetrahedra that neither flips nor smoothing can fix (all
// four vertices on interfaces or the box, so none may move freely). Only an edge whose cells are
// all finite and of one label is split: its interior lies inside that material, so the new vertex
// is a material-interior vertex (group 4) and no interface changes. The new vertex is placed by
// maximising the worst of the new tetrahedra (gradient steps from the midpoint); the split is made
// (the TDS's insert_in_edge) only if every new tetrahedron is positive under the exact
// `CGAL::orientation` and the worst new quality is strictly above the worst of the ring.

#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/smoothing_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Edge_splitter_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  typedef Improvement_kernel::Point_3 Point_3;

  Edge_splitter_3(Improvement_complex_3& C, std::vector<Vertex_stratum_3>& S, Improvement_reference_3& R, int max_ring = 8)
    : m_c(C), m_s(S), m_r(R), m_max_ring(max_ring)
  {}

  std::size_t splits = 0;
  std::size_t sheet_splits = 0; ///< of them, by `split_at_midpoint` on an interface sheet

  /// Splits the best edge of c, if one raises the worst quality around it. True if split.
  bool improve(Cell_handle c)
  {
    if(m_c.is_infinite(c)) return false;
    int bi = -1, bj = -1;
    double best = -std::numeric_limits<double>::infinity();
    Point_3 bp;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j) {
        Point_3 p;
        double q;
        if(evaluate(c, i, j, p, q) && q > best) { best = q; bi = i; bj = j; bp = p; }
      }
    if(bi < 0) return false;
    const std::uint32_t label = c->info();
    Vertex_stratum_3 st;
    st.group = 4;
    st.kind = Move_kind_3::free;
    const Vertex_handle v = insert(c, bi, bj, bp, st);
    std::vector<Cell_handle> star;
    m_c.star(v, star);
    for(Cell_handle s : star) s->info() = label;
    return true;
  }

  /// Splits edge (i, j) of c at its midpoint if the edge lies inside one material or on one
  /// interface sheet (its cells finite, of one label, or of two with two interface faces around
  /// it), every new tetrahedron is positive and the worst new quality is at least `floor`. On a
  /// sheet the new vertex is a sheet vertex: the interface faces through the edge are cut in two
  /// in their plane (up to the rounding of the midpoint), so no interface moves and no volume
  /// changes. For the rule of one edge per junction curve (separate_curve_edges_3.h).
  bool split_at_midpoint(Cell_handle c, int i, int j, double floor)
  {
    const Vertex_handle a = c->vertex(i), b = c->vertex(j);
    if(m_c.is_infinite(c) || m_c.pinched[a->info()] || m_c.pinched[b->info()]) return false;
    m_ring.clear();
    std::uint32_t labels[2] = {c->info(), c->info()};
    int changes = 0;
    auto cc = m_c.tds.incident_cells(c, i, j), done = cc;
    do {
      Cell_handle r = cc;
      if(m_c.is_infinite(r) || int(m_ring.size()) >= m_max_ring) return false;
      m_ring.push_back(r);
      ++cc;
      const std::uint32_t l = r->info(), n = Cell_handle(cc)->info();
      if(l != labels[0]) {
        if(labels[1] != labels[0] && l != labels[1]) return false;
        labels[1] = l;
      }
      changes += l != n;
    } while(cc != done);
    if(changes != 0 && changes != 2) return false;
    const Point_3 p = CGAL::midpoint(a->point(), b->point());
    double q = std::numeric_limits<double>::infinity();
    for(Cell_handle r : m_ring)
      for(Vertex_handle e : {a, b}) {
        std::array<Point_3, 4> t;
        for(int k = 0; k < 4; ++k) t[k] = r->vertex(k) == e ? p : r->vertex(k)->point();
        if(!improvement_positive_3(t[0], t[1], t[2], t[3])) return false;
        q = std::min(q, m_c.measure(t[0], t[1], t[2], t[3]));
      }
    if(!(q >= floor)) return false;
    // insert_in_edge replaces the ring by the cone from v over its boundary: each new cell takes
    // the label of the ring cell it came from, the one holding its two vertices other than a, b, v.
    struct Side { Vertex_handle x, y; std::uint32_t label; };
    std::vector<Side> sides;
    for(Cell_handle r : m_ring) {
      Side sd{Vertex_handle(), Vertex_handle(), r->info()};
      for(int k = 0; k < 4; ++k) {
        const Vertex_handle x = r->vertex(k);
        if(x == a || x == b) continue;
        (sd.x == Vertex_handle() ? sd.x : sd.y) = x;
      }
      sides.push_back(sd);
    }
    Vertex_stratum_3 st;
    if(labels[0] == labels[1]) {
      st.group = 4;
      st.kind = Move_kind_3::free;
    } else {
      st.group = 5;
      st.kind = Move_kind_3::surface;
      st.pair[0] = std::min(labels[0], labels[1]);
      st.pair[1] = std::max(labels[0], labels[1]);
      ++sheet_splits;
    }
    const Vertex_handle v = insert(c, i, j, p, st);
    std::vector<Cell_handle> star;
    m_c.star(v, star);
    for(Cell_handle s : star)
      for(const Side& sd : sides)
        if(s->has_vertex(sd.x) && s->has_vertex(sd.y)) { s->info() = sd.label; break; }
    return true;
  }

private:
  // The TDS's split of edge (i, j) of c by a new vertex at p of stratum `st` (its cells' labels
  // are the caller's to set); the new vertex has no reference triangles.
  Vertex_handle insert(Cell_handle c, int i, int j, const Point_3& p, const Vertex_stratum_3& st)
  {
    const Vertex_handle v = m_c.tds.insert_in_edge(c, i, j);
    v->set_point(p);
    v->info() = std::uint32_t(m_c.vertices.size());
    m_c.vertices.push_back(v);
    m_c.pinched.push_back(0);
    m_s.push_back(st);
    m_r.points.push_back({p.x(), p.y(), p.z()});
    m_r.begin.push_back(m_r.begin.back());
    ++splits;
    return v;
  }

  // Quality of the split of edge (i, j) of c at the best position found; false if illegal or no gain.
  bool evaluate(Cell_handle c, int i, int j, Point_3& p, double& quality) const
  {
    const Vertex_handle a = c->vertex(i), b = c->vertex(j);
    if(m_c.pinched[a->info()] || m_c.pinched[b->info()]) return false;
    m_ring.clear();
    auto cc = m_c.tds.incident_cells(c, i, j), done = cc;
    do {
      Cell_handle r = cc;
      if(m_c.is_infinite(r) || r->info() != c->info()) return false;
      m_ring.push_back(r);
      if(int(m_ring.size()) > m_max_ring) return false;
      ++cc;
    } while(cc != done);
    double before = std::numeric_limits<double>::infinity();
    for(Cell_handle r : m_ring)
      before = std::min(before, m_c.quality(r));
    // New tetrahedra: each ring cell with a, then b, replaced by the new vertex.
    m_tets.clear();
    for(Cell_handle r : m_ring)
      for(Vertex_handle e : {a, b}) {
        std::array<Point_3, 4> t;
        int slot = -1;
        for(int k = 0; k < 4; ++k) {
          t[k] = r->vertex(k)->point();
          if(r->vertex(k) == e) slot = k;
        }
        m_tets.push_back({t, slot});
      }
    auto evaluate_at = [&](const Point_3& x) {
      double q = std::numeric_limits<double>::infinity();
      for(auto& t : m_tets) {
        t.first[t.second] = x;
        q = std::min(q, m_c.measure(t.first[0], t.first[1], t.first[2], t.first[3]));
      }
      return q;
    };
    const Point_3& pa = a->point();
    const Point_3& pb = b->point();
    p = CGAL::midpoint(pa, pb);
    double q = evaluate_at(p);
    const double len = std::sqrt(CGAL::squared_distance(pa, pb));
    // Compass search around the midpoint: the new vertex is free inside the ring.
    double step = 0.25 * len;
    for(int it = 0; it < 24 && step > 1e-3 * len; ++it) {
      bool moved = false;
      for(int d = 0; d < 6 && !moved; ++d) {
        double o[3] = {0, 0, 0};
        o[d / 2] = (d & 1) ? -step : step;
        const Point_3 y(p.x() + o[0], p.y() + o[1], p.z() + o[2]);
        const double qy = evaluate_at(y);
        if(qy > q) { q = qy; p = y; moved = true; }
      }
      if(!moved) step *= 0.5;
    }
    if(!(q > before)) return false;
    for(auto& t : m_tets) {
      t.first[t.second] = p;
      if(!improvement_positive_3(t.first[0], t.first[1], t.first[2], t.first[3])) return false;
    }
    quality = q;
    return true;
  }

  Improvement_complex_3& m_c;
  std::vector<Vertex_stratum_3>& m_s;
  Improvement_reference_3& m_r;
  int m_max_ring;
  mutable std::vector<Cell_handle> m_ring;
  mutable std::vector<std::pair<std::array<Point_3, 4>, int>> m_tets;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_INSERTION_3_H
