// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_FLIPS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_FLIPS_3_H

// Topological operations inside one material (Zhang & Qian 2012 section 6; Shewchuk, "Two discrete
// optimization algorithms for the topological improvement of tetrahedral meshes", 2002):
//  - 2-3 flip of a face between two finite cells of the same label (the TDS's own flip),
//  - 3-2 flip of an edge with three finite cells of one label (the TDS's own flip),
//  - edge removal for 4 to `max_ring` cells around an edge of one label: the ring polygon is
//    triangulated by Shewchuk's dynamic programme maximising the worst new tetrahedron.
// Every cell an operation touches has the label of the others and is finite, so no operation
// crosses an interface, the box or the background, changes a label or moves an interface face.
// An operation is applied only if every new tetrahedron is positive under the exact
// `CGAL::orientation`, the worst new quality is strictly above the worst removed one and, given the
// vertex strata, no new tetrahedron has two edges on one junction curve (curve_edges_3.h).

#include <CGAL/Labeled_dual_contouring/internal/improvement/curve_edges_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Flip_counts_3
{
  std::size_t flips_2_3 = 0, flips_3_2 = 0, edge_removals = 0;
};

class Cell_flipper_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  typedef std::array<Vertex_handle, 4> Tet;

  explicit Cell_flipper_3(Improvement_complex_3& C, int max_ring = 7) : m_c(C), m_max_ring(max_ring) {}

  /// With `strata`, no new tetrahedron may have two edges on one junction curve
  /// (curve_edges_3.h); null (the default): no such rule.
  void set_one_curve_edge_rule(const std::vector<Vertex_stratum_3>* strata) { m_strata = strata; }

  Flip_counts_3 counts;

  double quality(const Tet& t) const { return m_c.measure(t[0]->point(), t[1]->point(), t[2]->point(), t[3]->point()); }
  bool two_curve_edges(const Tet& t) const
  {
    if(!m_strata) return false;
    const std::uint32_t ids[4] = {t[0]->info(), t[1]->info(), t[2]->info(), t[3]->info()};
    return improvement_two_curve_edges_3(*m_strata, ids);
  }
  double quality(Cell_handle c) const { return m_c.quality(c); }
  static bool positive(const Tet& t)
  {
    return improvement_positive_3(t[0]->point(), t[1]->point(), t[2]->point(), t[3]->point());
  }

  /// A proposed operation on cell c: a face (kind 1, index i) or an edge (kind 2, indices i, j),
  /// with the worst quality before and after.
  struct Candidate
  {
    int kind = 0, i = -1, j = -1;
    double before = 0, after = -std::numeric_limits<double>::infinity();
    std::vector<Tet> tets;          // the new tetrahedra
    std::vector<Cell_handle> cells; // the removed cells
  };

  /// The 2-3 flip of face i of c, if legal (and, with `require_improvement`, if it raises the
  /// worst quality).
  bool evaluate_face(Cell_handle c, int i, Candidate& out, bool require_improvement = true) const
  {
    if(m_c.is_infinite(c)) return false;
    const Cell_handle n = c->neighbor(i);
    if(m_c.is_infinite(n) || n->info() != c->info()) return false;
    const Vertex_handle w = n->vertex(n->index(c));
    if(untouchable(w)) return false;
    for(int k = 0; k < 4; ++k)
      if(untouchable(c->vertex(k))) return false;
    out = Candidate();
    out.kind = 1;
    out.i = i;
    out.before = std::min(quality(c), quality(n));
    out.after = std::numeric_limits<double>::infinity();
    for(int k = 0; k < 4; ++k) {
      if(k == i) continue;
      Tet t = {c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)};
      t[k] = w;
      out.after = std::min(out.after, quality(t));
      out.tets.push_back(t);
    }
    out.cells = {c, n};
    if(require_improvement && !(out.after > out.before)) return false;
    for(const Tet& t : out.tets)
      if(!positive(t) || two_curve_edges(t)) return false;
    return !m_c.is_edge(c->vertex(i), w);
  }

  /// Removal of edge (i, j) of c (3-2 flip for three cells), if legal.
  bool evaluate_edge(Cell_handle c, int i, int j, Candidate& out, bool require_improvement = true) const
  {
    if(m_c.is_infinite(c)) return false;
    const Vertex_handle a = c->vertex(i), b = c->vertex(j);
    if(untouchable(a) || untouchable(b)) return false;
    std::vector<Cell_handle> ring;
    auto cc = m_c.tds.incident_cells(c, i, j), done = cc;
    do {
      Cell_handle r = cc;
      if(m_c.is_infinite(r) || r->info() != c->info()) return false;
      ring.push_back(r);
      if(int(ring.size()) > m_max_ring) return false;
      ++cc;
    } while(cc != done);
    const std::size_t n = ring.size();
    if(n < 3) return false;
    // Ring vertices r_0 .. r_{n-1} with (a, b, r_k, r_{k+1}) positive.
    std::vector<std::pair<Vertex_handle, Vertex_handle>> next;
    for(Cell_handle r : ring) {
      int idx[4] = {r->index(a), r->index(b), -1, -1};
      int m = 2;
      for(int k = 0; k < 4; ++k)
        if(k != idx[0] && k != idx[1]) idx[m++] = k;
      if(improvement_odd_3(idx)) std::swap(idx[2], idx[3]);
      next.push_back({r->vertex(idx[2]), r->vertex(idx[3])});
    }
    std::vector<Vertex_handle> poly;
    poly.push_back(next[0].first);
    for(std::size_t k = 1; k < n; ++k) {
      Vertex_handle x = poly.back(), y;
      for(const auto& e : next)
        if(e.first == x) { y = e.second; break; }
      if(y == Vertex_handle() || untouchable(y)) return false;
      poly.push_back(y);
    }
    if(untouchable(poly[0])) return false;
    out = Candidate();
    out.kind = 2;
    out.i = i;
    out.j = j;
    out.before = std::numeric_limits<double>::infinity();
    for(Cell_handle r : ring) out.before = std::min(out.before, quality(r));
    out.cells = ring;
    // Shewchuk's programme over the sub-polygons poly[p..q]. A split point whose sub-polygons
    // cannot beat the best so far (nor, when an improvement is required, the worst removed
    // quality) needs no tetrahedron evaluated: its value could not be taken, and a sub-polygon of
    // value at most `before` leaves every triangulation through it at most `before` too, so the
    // triangulation returned is the same as with every split point evaluated.
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> best(n * n, inf);
    std::vector<int> arg(n * n, -1);
    for(std::size_t len = 2; len < n; ++len)
      for(std::size_t p = 0; p + len < n; ++p) {
        const std::size_t q = p + len;
        double bq = -inf;
        int bk = -1;
        for(std::size_t k = p + 1; k < q; ++k) {
          const double sub = std::min(best[p * n + k], best[k * n + q]);
          if(!(sub > bq) || (require_improvement && !(sub > out.before))) continue;
          // A pair breaking the junction-curve rule scores below any legal one.
          // The second tetrahedron only if the first leaves the split point a chance.
          const Tet ta{a, poly[p], poly[k], poly[q]}, tb{b, poly[q], poly[k], poly[p]};
          double v = -std::numeric_limits<double>::max();
          if(!two_curve_edges(ta) && !two_curve_edges(tb)) {
            v = std::min(sub, quality(ta));
            if(!(v > bq) || (require_improvement && !(v > out.before))) continue;
            v = std::min(v, quality(tb));
          }
          if(v > bq) { bq = v; bk = int(k); }
        }
        best[p * n + q] = bq;
        arg[p * n + q] = bk;
      }
    out.after = best[n - 1];
    if(require_improvement && !(out.after > out.before)) return false;
    std::vector<std::pair<std::size_t, std::size_t>> todo = {{0, n - 1}};
    while(!todo.empty()) {
      const auto pq = todo.back();
      todo.pop_back();
      if(pq.second - pq.first < 2) continue;
      const std::size_t k = std::size_t(arg[pq.first * n + pq.second]);
      out.tets.push_back({a, poly[pq.first], poly[k], poly[pq.second]});
      out.tets.push_back({b, poly[pq.second], poly[k], poly[pq.first]});
      // New ring chords must not be edges already.
      if(k - pq.first >= 2 && m_c.is_edge_unmarked(poly[pq.first], poly[k])) return false;
      if(pq.second - k >= 2 && m_c.is_edge_unmarked(poly[k], poly[pq.second])) return false;
      todo.push_back({pq.first, k});
      todo.push_back({k, pq.second});
    }
    for(const Tet& t : out.tets)
      if(!positive(t) || two_curve_edges(t)) return false;
    return true;
  }

  /// The best legal operation on c among its 4 faces and 6 edges (with `require_improvement`,
  /// among those raising the worst quality) that `wanted(after, before)` accepts, in `best`;
  /// false if none.
  template <class Wanted>
  bool best_operation(Cell_handle c, bool require_improvement, const Wanted& wanted, Candidate& best) const
  {
    best = Candidate();
    if(m_c.is_infinite(c)) return false;
    Candidate cand;
    for(int i = 0; i < 4; ++i)
      if(evaluate_face(c, i, cand, require_improvement) && wanted(cand.after, cand.before) && cand.after > best.after) best = cand;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        if(evaluate_edge(c, i, j, cand, require_improvement) && wanted(cand.after, cand.before) && cand.after > best.after)
          best = cand;
    return best.kind != 0;
  }

  /// The best legal operation on c that raises the worst quality; applies it. True if applied.
  bool improve(Cell_handle c)
  {
    Candidate best;
    if(!best_operation(c, true, [](double, double) { return true; }, best)) return false;
    apply(c, best);
    return true;
  }

  /// Applies a candidate `evaluate_*` returned true for (on the unchanged complex).
  void apply(Cell_handle c, const Candidate& k)
  {
    m_last_vertices.clear();
    for(const Tet& t : k.tets) m_last_vertices.insert(m_last_vertices.end(), t.begin(), t.end());
    apply_(c, k);
  }

  /// Finite cells around the vertices of the last applied operation's new tetrahedra.
  const std::vector<Cell_handle>& last_cells()
  {
    m_last.clear();
    // Each vertex once: an edge removal's new tetrahedra share their vertices many times over.
    std::sort(m_last_vertices.begin(), m_last_vertices.end());
    m_last_vertices.erase(std::unique(m_last_vertices.begin(), m_last_vertices.end()), m_last_vertices.end());
    for(Vertex_handle v : m_last_vertices)
      if(v != m_c.infinite) m_c.star(v, m_last);
    m_last_vertices.clear();
    return m_last;
  }

private:
  void apply_(Cell_handle c, const Candidate& k)
  {
    const std::uint32_t label = c->info();
    if(k.kind == 1) {
      const Vertex_handle u = c->vertex(k.i), w = c->neighbor(k.i)->vertex(c->neighbor(k.i)->index(c));
      m_c.tds.flip_flippable(c, k.i);
      Cell_handle e;
      int ei, ej;
      if(m_c.is_edge(u, w, e, ei, ej)) {
        auto cc = m_c.tds.incident_cells(e, ei, ej), done = cc;
        do { cc->info() = label; ++cc; } while(cc != done);
      }
      ++counts.flips_2_3;
      return;
    }
    if(k.cells.size() == 3) {
      m_c.tds.flip_flippable(c, k.i, k.j); // the two remaining cells keep their label
      ++counts.flips_3_2;
      return;
    }
    replace_cavity(k.cells, k.tets, label);
    ++counts.edge_removals;
  }

  bool untouchable(Vertex_handle v) const
  {
    return v == m_c.infinite || m_c.pinched[v->info()];
  }

  // Replaces `old` (a cavity) by `tets`, gluing them to the cavity's outside and to each other.
  void replace_cavity(const std::vector<Cell_handle>& old, const std::vector<Tet>& tets, std::uint32_t label)
  {
    typedef std::array<Vertex_handle, 3> Key;
    auto key_of = [](Vertex_handle x, Vertex_handle y, Vertex_handle z) {
      Key k = {x, y, z};
      std::sort(k.begin(), k.end());
      return k;
    };
    struct Side { Key key; Cell_handle cell; int index; };
    std::vector<Side> outside;
    for(Cell_handle o : old)
      for(int i = 0; i < 4; ++i) {
        Cell_handle nb = o->neighbor(i);
        if(std::find(old.begin(), old.end(), nb) != old.end()) continue;
        outside.push_back({key_of(o->vertex((i + 1) & 3), o->vertex((i + 2) & 3), o->vertex((i + 3) & 3)), nb, nb->index(o)});
      }
    std::vector<Side> inside;
    for(const Tet& t : tets) {
      Cell_handle n = m_c.tds.create_cell(t[0], t[1], t[2], t[3]);
      n->info() = label;
      for(int i = 0; i < 4; ++i) {
        t[i]->set_cell(n);
        const Key key = key_of(t[(i + 1) & 3], t[(i + 2) & 3], t[(i + 3) & 3]);
        bool done = false;
        for(const Side& s : outside)
          if(s.key == key) { m_c.tds.set_adjacency(n, i, s.cell, s.index); done = true; break; }
        if(done) continue;
        for(auto it = inside.begin(); it != inside.end(); ++it)
          if(it->key == key) {
            m_c.tds.set_adjacency(n, i, it->cell, it->index);
            inside.erase(it);
            done = true;
            break;
          }
        if(!done) inside.push_back({key, n, i});
      }
    }
    CGAL_assertion(inside.empty());
    for(Cell_handle o : old) m_c.tds.delete_cell(o);
  }

  Improvement_complex_3& m_c;
  const std::vector<Vertex_stratum_3>* m_strata = nullptr;
  int m_max_ring;
  std::vector<Cell_handle> m_last;
  std::vector<Vertex_handle> m_last_vertices;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_FLIPS_3_H
