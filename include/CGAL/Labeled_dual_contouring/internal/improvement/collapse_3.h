// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_COLLAPSE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_COLLAPSE_3_H

// Edge contraction of a vertex onto a neighbour, for the slivers that neither flips nor smoothing
// can fix: a tetrahedron with two short opposite edges (the worst left after smoothing on the
// polycrystals; Klingner & Shewchuk 2007 find contraction one of the operations that matter most).
// The removed vertex v is one whose cells are all finite (not on the box) and
//  - of one label (a material-interior vertex, group 4): any neighbour u;
//  - or, with its finite cells of one label and its other cells over the box (group 3, on one box
//    face): the same with u in v's box plane; the infinite
//    cells over v's box triangles become those over u's fan, which lies in the plane and covers
//    the same part of the face once every new finite tetrahedron (each holds one of the fan's
//    triangles) is positive, so the material's region and the box are the same point sets;
//  - of the two labels of its interface sheet (group 5): u along an edge of that sheet;
//  - of the three labels of its junction curve (group 6): u its neighbour along the curve.
// u stays where it is, so the cavity (the star of v, a ball) is retriangulated by the cone from u
// over its boundary, every new cell keeping the label of the cell it replaces. The contraction is
// made only if every new tetrahedron is positive under the exact `CGAL::orientation`, which makes
// the cone a triangulation of the cavity (each point inside is covered as often as the cavity's
// boundary winds around it, once), and the worst new quality is strictly above the worst of the
// star. Inside one material nothing else changes: no interface face, box face, label or volume.
// On an interface the sheet (or curve) through v is replaced by the fan from u, so three more
// conditions hold: the link condition of every material, patch and curve through v
// (link_condition_3.h), which keeps each one's topology; v within a quarter of |uv| of the new
// fan (and curve segment), and each new interface face (sampled, smoothing_3.h) within a quarter of |uv| of
// the unimproved interface (so that contractions one after the other do not drift); and the
// volume budget.

#include <CGAL/Labeled_dual_contouring/internal/improvement/curve_edges_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/flips_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/link_condition_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/smoothing_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/volume_budget_3.h>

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

class Edge_collapser_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  typedef Improvement_kernel::Point_3 Point_3;

  /// `S` is kept right (a curve vertex's neighbours along the curve); `budget` (may be null: no
  /// limit) is charged with the volume an interface contraction moves between materials; `R`
  /// (may be null) the unimproved interfaces, which the new interface faces must stay near:
  /// within a quarter of the contracted edge or, if `interface_distance` > 0, within the larger
  /// of that and half of it, and never farther than it.
  Edge_collapser_3(Improvement_complex_3& C, std::vector<Vertex_stratum_3>& S,
                   Material_volume_budget_3* budget = nullptr, const Improvement_reference_3* R = nullptr,
                   double interface_distance = 0, int max_star = 64)
    : m_c(C), m_s(S), m_budget(budget), m_r(R), m_max_star(max_star),
      m_distance2(interface_distance > 0 ? interface_distance * interface_distance : std::numeric_limits<double>::infinity())
  {}

  /// Refuse contractions that leave a tetrahedron with two edges on one junction curve
  /// (curve_edges_3.h); off by default.
  bool one_curve_edge_rule = false;

  std::size_t collapses = 0;            ///< all contractions
  std::size_t interface_collapses = 0;  ///< of them, of sheet and curve vertices
  std::size_t box_collapses = 0;        ///< of them, of box-face vertices
  std::size_t interface_faces_removed = 0; ///< the interface faces around the contracted edges

  /// Contracts the best edge of c that has a removable end onto its other end, if that raises the
  /// worst quality of the removed end's star. True if done (the removed vertex's handle in
  /// `C.vertices` is null from then on; `last_cells()` are the new cells).
  bool improve(Cell_handle c)
  {
    int bv, bu;
    if(!best_contraction(c, bv, bu)) return false;
    contract(c->vertex(bv), c->vertex(bu));
    return true;
  }

  /// What `improve(c)` would do, without doing it: contract c's vertex `bv` onto its vertex `bu`.
  bool best_contraction(Cell_handle c, int& bv, int& bu)
  {
    bv = bu = -1;
    if(m_c.is_infinite(c)) return false;
    double best = -std::numeric_limits<double>::infinity();
    for(int i = 0; i < 4; ++i) {
      // v's star and its worst quality once, for the three other ends.
      double before;
      if(!collect_star(c->vertex(i), before)) continue;
      for(int j = 0; j < 4; ++j) {
        // Only a contraction better than the best so far can be taken: its cone is given up as
        // soon as a tetrahedron is no better, before the exact and interface tests.
        double q;
        if(j != i && evaluate_star(c->vertex(i), c->vertex(j), before, true, q, best) && q > best) {
          best = q;
          bv = i;
          bu = j;
        }
      }
    }
    return bv >= 0;
  }

  /// Whether the contraction of v onto u is legal (and, with `require_improvement`, raises the
  /// worst quality of v's star); the worst new quality in `quality`, the star's in `star_worst`.
  bool evaluate(Vertex_handle v, Vertex_handle u, double& quality, bool require_improvement = true,
                double* star_worst = nullptr) const
  {
    double before;
    if(!collect_star(v, before)) return false;
    if(star_worst) *star_worst = before;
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
    m_c.star(v, m_star);
    const std::size_t n = m_star.size();
    const std::uint32_t vid = v->info(), uid = u->info();
    Vertex_stratum_3& sv = m_s[vid];
    const bool on_interface = sv.kind != Move_kind_3::free && sv.kind != Move_kind_3::plane;
    if(on_interface && m_budget) {
      const Material_volume_budget_3::Volumes before = m_budget->star_volumes(m_star);
      m_budget->charge(before, cone_volumes(v, u, before));
    }
    for(Cell_handle s : m_star) {
      if(!s->has_vertex(u)) continue;
      const int iu = s->index(u), iv = s->index(v);
      for(int k = 0; k < 4; ++k)
        if(k != iu && k != iv && s->info() < s->neighbor(k)->info()) ++interface_faces_removed;
    }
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
    m_c.vertices[vid] = Vertex_handle();
    tds.delete_vertex(v);
    m_new.erase(std::remove(m_new.begin(), m_new.end(), Cell_handle()), m_new.end());
    if(on_interface) {
      ++interface_collapses;
      if(sv.kind == Move_kind_3::curve) {
        // The curve w - v - u becomes w - u.
        const std::uint32_t w = sv.curve_neighbors[0] == uid ? sv.curve_neighbors[1] : sv.curve_neighbors[0];
        auto relink = [&](std::uint32_t x, std::uint32_t from, std::uint32_t to) {
          if(m_s[x].kind != Move_kind_3::curve) return;
          for(std::uint32_t& y : m_s[x].curve_neighbors)
            if(y == from) y = to;
        };
        relink(uid, vid, w);
        relink(w, vid, uid);
      }
    }
    if(sv.kind == Move_kind_3::plane) ++box_collapses;
    sv.kind = Move_kind_3::fixed;
    ++collapses;
  }

private:
  // v's star into m_star, its labels into m_labels, if v may be removed (its cells are checked to
  // be finite and of its stratum's labels, not only by its group), with the star's worst quality.
  bool collect_star(Vertex_handle v, double& before) const
  {
    const std::uint32_t id = v->info();
    if(id == Improvement_complex_3::infinite_id || m_c.pinched[id]) return false;
    const Vertex_stratum_3& s = m_s[id];
    std::size_t labels;
    if(s.kind == Move_kind_3::free || (s.kind == Move_kind_3::plane && s.group == 3)) labels = 1;
    else if(s.kind == Move_kind_3::surface && s.group == 5) labels = 2;
    else if(s.kind == Move_kind_3::curve && s.group == 6 && s.curve_neighbors[0] != s.curve_neighbors[1]) labels = 3;
    else return false;
    m_star.clear();
    m_c.star(v, m_star);
    if(int(m_star.size()) > m_max_star) return false;
    m_labels.clear();
    before = std::numeric_limits<double>::infinity();
    for(Cell_handle c : m_star) {
      if(m_c.is_infinite(c)) {
        // A box-face vertex: its star closes over the box face through infinite cells.
        if(s.kind == Move_kind_3::plane && c->info() == outside_label) continue;
        return false;
      }
      m_labels.push_back(c->info());
      before = std::min(before, m_c.quality(c));
    }
    std::sort(m_labels.begin(), m_labels.end());
    m_labels.erase(std::unique(m_labels.begin(), m_labels.end()), m_labels.end());
    return m_labels.size() == labels;
  }

  // The volume per material of `before`'s materials in the cone from u over m_star (v's star)'s
  // cells without u.
  Material_volume_budget_3::Volumes cone_volumes(Vertex_handle v, Vertex_handle u,
                                                 const Material_volume_budget_3::Volumes& before) const
  {
    Material_volume_budget_3::Volumes after = before;
    for(auto& e : after) e.second = 0;
    for(Cell_handle s : m_star) {
      if(s->has_vertex(u)) continue;
      Point_3 t[4];
      for(int k = 0; k < 4; ++k) t[k] = s->vertex(k) == v ? u->point() : s->vertex(k)->point();
      for(auto& e : after)
        if(e.first == s->info()) e.second += CGAL::volume(t[0], t[1], t[2], t[3]);
    }
    return after;
  }

  // For an interface vertex v: u is on v's sheet or curve (the cells around uv have all of v's
  // labels).
  bool along_stratum(Vertex_handle v, Vertex_handle u) const
  {
    const Vertex_stratum_3& s = m_s[v->info()];
    if(u->info() == Improvement_complex_3::infinite_id || m_c.pinched[u->info()]) return false;
    if(s.kind == Move_kind_3::curve && s.curve_neighbors[0] != u->info() && s.curve_neighbors[1] != u->info()) return false;
    m_edge_labels.clear();
    for(Cell_handle c : m_star)
      if(c->has_vertex(u)) m_edge_labels.push_back(c->info());
    std::sort(m_edge_labels.begin(), m_edge_labels.end());
    m_edge_labels.erase(std::unique(m_edge_labels.begin(), m_edge_labels.end()), m_edge_labels.end());
    return m_edge_labels == m_labels;
  }

  // For an interface vertex v contracted along its stratum onto u: the new interface stays near
  // the old, the link condition holds and the budget allows the cone's volumes.
  bool interface_contraction_allowed(Vertex_handle v, Vertex_handle u) const
  {
    const Vertex_stratum_3& s = m_s[v->info()];
    // The new interface faces: those of v's cells without u, with u for v, against the label
    // beyond (a cell of the edge uv gives way to its outer neighbour). v must be near them, and
    // their points near the unimproved interface of the same pair around their vertices (so
    // that contractions one after the other do not drift).
    const Point_3& pv = v->point();
    // A quarter of |uv|; with an interface distance D, at least D/2 (short curve edges are what
    // the contraction is for) and at most D.
    const double quarter = 0.25 * 0.25 * CGAL::squared_distance(pv, u->point());
    const double bound = std::isfinite(m_distance2) ? std::min(std::max(quarter, 0.25 * m_distance2), m_distance2) : quarter;
    double d = std::numeric_limits<double>::infinity();
    for(Cell_handle c : m_star) {
      if(c->has_vertex(u)) continue;
      const int iv = c->index(v);
      for(int i = 0; i < 4; ++i) {
        if(i == iv) continue;
        Cell_handle m = c->neighbor(i);
        const std::uint32_t beyond = m->has_vertex(u) ? m->neighbor(m->index(v))->info() : m->info();
        if(beyond == c->info()) continue;
        Point_3 t[3];
        std::uint32_t ids[4] = {v->info(), 0, 0, 0};
        int n = 0;
        for(int k = 0; k < 4; ++k)
          if(k != i) {
            const Vertex_handle x = k == iv ? u : c->vertex(k);
            t[n] = x->point();
            ids[++n] = x->info();
          }
        d = std::min(d, CGAL::squared_distance(pv, Improvement_kernel::Triangle_3(t[0], t[1], t[2])));
        auto vec = [](const Point_3& x) { return Improvement_vector_3{x.x(), x.y(), x.z()}; };
        if(m_r && !(triangle_reference_squared_distance_3(*m_r, vec(t[0]), vec(t[1]), vec(t[2]), ids, 4,
                                                          std::min(c->info(), beyond), std::max(c->info(), beyond),
                                                          std::sqrt(bound), bound) <= bound))
          return false;
      }
    }
    if(!(d <= bound)) return false;
    if(s.kind == Move_kind_3::curve) {
      const std::uint32_t w = s.curve_neighbors[0] == u->info() ? s.curve_neighbors[1] : s.curve_neighbors[0];
      const Vertex_handle wh = m_c.vertices[w];
      if(wh == Vertex_handle() || !(CGAL::squared_distance(pv, Improvement_kernel::Segment_3(u->point(), wh->point())) <= bound))
        return false;
    }
    m_star_u.clear();
    m_c.star(u, m_star_u);
    if(!m_link.holds(v, u, m_star, m_star_u, m_labels)) return false;
    if(!m_budget) return true;
    const Material_volume_budget_3::Volumes before = m_budget->star_volumes(m_star);
    return m_budget->allows(before, cone_volumes(v, u, before));
  }

  // The cone from u over m_star's cells without u: legal if all positive, wanted if its worst
  // quality is above `before`, the star's (and, given, above `floor` >= before).
  bool evaluate_star(Vertex_handle v, Vertex_handle u, double before, bool require_improvement, double& quality,
                     double floor = -std::numeric_limits<double>::infinity()) const
  {
    floor = std::max(floor, before);
    const bool on_interface = m_labels.size() > 1;
    if(on_interface && !along_stratum(v, u)) return false;
    const Vertex_stratum_3& sv = m_s[v->info()];
    // A box-face vertex goes onto a neighbour in its box plane, so that the box faces stay in it.
    if(sv.kind == Move_kind_3::plane &&
       (u->info() == Improvement_complex_3::infinite_id || u->point()[sv.axis] != sv.plane_value[0]))
      return false;
    m_tets.clear();
    double after = std::numeric_limits<double>::infinity();
    for(Cell_handle s : m_star) {
      if(s->has_vertex(u) || m_c.is_infinite(s)) continue;
      std::array<Point_3, 4> t;
      for(int k = 0; k < 4; ++k) t[k] = s->vertex(k) == v ? u->point() : s->vertex(k)->point();
      after = std::min(after, m_c.measure(t[0], t[1], t[2], t[3]));
      if(require_improvement && !(after > floor)) return false;
      m_tets.push_back(t);
    }
    for(const auto& t : m_tets)
      if(!improvement_positive_3(t[0], t[1], t[2], t[3])) return false;
    if(one_curve_edge_rule && two_curve_edges_after(v, u)) return false;
    if(on_interface && !interface_contraction_allowed(v, u)) return false;
    quality = after;
    return true;
  }

  // Would contracting v onto u leave a tetrahedron with two edges on one junction curve
  // (curve_edges_3.h)? The cone's tetrahedra, and, for a curve vertex v, those around u and around
  // its other neighbour w, which become neighbours on the curve.
  bool two_curve_edges_after(Vertex_handle v, Vertex_handle u) const
  {
    const Vertex_stratum_3& sv = m_s[v->info()];
    Curve_contraction_3 k;
    if(sv.kind == Move_kind_3::curve) {
      k.v = v->info();
      k.u = u->info();
      k.w = sv.curve_neighbors[0] == k.u ? sv.curve_neighbors[1] : sv.curve_neighbors[0];
    }
    auto breaks = [&](Cell_handle s, Vertex_handle from, Vertex_handle to) {
      std::uint32_t ids[4];
      for(int i = 0; i < 4; ++i) ids[i] = (s->vertex(i) == from ? to : s->vertex(i))->info();
      return improvement_two_curve_edges_3(m_s, ids, k);
    };
    for(Cell_handle s : m_star)
      if(!s->has_vertex(u) && breaks(s, v, u)) return true;
    if(k.v == Curve_contraction_3::none) return false;
    for(const std::uint32_t x : {k.u, k.w}) {
      const Vertex_handle xh = m_c.vertices[x];
      if(xh == Vertex_handle()) continue;
      m_around.clear();
      m_c.star(xh, m_around);
      for(Cell_handle s : m_around)
        if(!s->has_vertex(v) && breaks(s, v, u)) return true;
    }
    return false;
  }

  Improvement_complex_3& m_c;
  std::vector<Vertex_stratum_3>& m_s;
  Material_volume_budget_3* m_budget;
  const Improvement_reference_3* m_r;
  int m_max_star;
  double m_distance2;
  mutable std::vector<Cell_handle> m_star, m_star_u, m_around;
  mutable std::vector<std::uint32_t> m_labels, m_edge_labels;
  mutable std::vector<std::array<Point_3, 4>> m_tets;
  mutable Link_condition_3 m_link;
  std::vector<Cell_handle> m_new;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_COLLAPSE_3_H
