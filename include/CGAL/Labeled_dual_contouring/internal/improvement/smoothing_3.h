// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SMOOTHING_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SMOOTHING_3_H

// Optimization-based smoothing of one vertex (after Freitag & Ollivier-Gooch): the vertex moves along
// the steepest ascent of the worst quality of its star (the point nearest the origin of the convex
// hull of the near-worst tetrahedra's gradients, restricted to its stratum), else along the gradient
// of the worst, the summed unit gradients of the near-worst, or towards the star's centroid, with a
// halving line search. A position is taken
// only if every finite tetrahedron of the star is positive under the exact `CGAL::orientation` and
// the star's worst quality strictly rises. Sheet vertices move in their tangent plane and are then
// projected back onto the interface of the unimproved mesh, so interfaces stay where the mesher put
// them; box vertices get their plane coordinates assigned exactly. Without an interface distance,
// curve vertices move along their curve, projected back onto the unimproved polyline, and
// junction points stay. With an interface distance D, a curve vertex may leave the unimproved
// polyline and a junction point its position by at most D: the polylines are lattice staircases
// (a turn at almost every voxel) and the worst tetrahedra of polycrystals sat at them, held by
// vertices that could only slide along a staircase (bench/README, "Junctions within the interface
// distance").

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/gradient.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>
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

typedef std::array<double, 3> Improvement_vector_3;

/// The interfaces of the unimproved mesh, to project moved interface vertices back onto.
struct Improvement_reference_3
{
  std::vector<Improvement_vector_3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<std::uint32_t, 2>> pairs; // sorted labels
  std::vector<std::size_t> begin;                   // vertex -> triangles (CSR)
  std::vector<std::uint32_t> incident;

  void build(const Tetrahedral_mesh_3& m)
  {
    points.resize(m.points.size());
    for(std::size_t v = 0; v < m.points.size(); ++v) points[v] = {m.points[v].x(), m.points[v].y(), m.points[v].z()};
    triangles = m.interface_triangles;
    pairs.resize(triangles.size());
    for(std::size_t f = 0; f < triangles.size(); ++f) {
      pairs[f] = m.triangle_materials[f];
      if(pairs[f][0] > pairs[f][1]) std::swap(pairs[f][0], pairs[f][1]);
    }
    begin.assign(points.size() + 1, 0);
    for(const auto& t : triangles)
      for(std::uint32_t v : t) ++begin[v + 1];
    for(std::size_t v = 0; v < points.size(); ++v) begin[v + 1] += begin[v];
    incident.resize(begin.back());
    std::vector<std::size_t> fill(begin.begin(), begin.end() - 1);
    for(std::size_t f = 0; f < triangles.size(); ++f)
      for(std::uint32_t v : triangles[f]) incident[fill[v]++] = std::uint32_t(f);
  }
};

inline Improvement_vector_3 iv_sub(const Improvement_vector_3& a, const Improvement_vector_3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Improvement_vector_3 iv_add(const Improvement_vector_3& a, const Improvement_vector_3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Improvement_vector_3 iv_mul(const Improvement_vector_3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double iv_dot(const Improvement_vector_3& a, const Improvement_vector_3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Improvement_vector_3 iv_cross(const Improvement_vector_3& a, const Improvement_vector_3& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
inline Improvement_vector_3 closest_on_triangle_3(const Improvement_vector_3& p, const Improvement_vector_3& a,
                                                  const Improvement_vector_3& b, const Improvement_vector_3& c)
{
  const auto ab = iv_sub(b, a), ac = iv_sub(c, a), ap = iv_sub(p, a);
  const double d1 = iv_dot(ab, ap), d2 = iv_dot(ac, ap);
  if(d1 <= 0 && d2 <= 0) return a;
  const auto bp = iv_sub(p, b);
  const double d3 = iv_dot(ab, bp), d4 = iv_dot(ac, bp);
  if(d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if(vc <= 0 && d1 >= 0 && d3 <= 0) return iv_add(a, iv_mul(ab, d1 / (d1 - d3)));
  const auto cp = iv_sub(p, c);
  const double d5 = iv_dot(ab, cp), d6 = iv_dot(ac, cp);
  if(d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if(vb <= 0 && d2 >= 0 && d6 <= 0) return iv_add(a, iv_mul(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if(va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return iv_add(b, iv_mul(iv_sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double den = 1.0 / (va + vb + vc);
  return iv_add(a, iv_add(iv_mul(ab, vb * den), iv_mul(ac, vc * den)));
}

inline Improvement_vector_3 closest_on_segment_3(const Improvement_vector_3& p, const Improvement_vector_3& a, const Improvement_vector_3& b)
{
  const auto ab = iv_sub(b, a);
  const double l2 = iv_dot(ab, ab);
  if(!(l2 > 0)) return a;
  const double t = std::min(1.0, std::max(0.0, iv_dot(iv_sub(p, a), ab) / l2));
  return iv_add(a, iv_mul(ab, t));
}

/// The largest squared distance from points of triangle (p, q, r) to the unimproved interface of
/// the pair (a, b) around the reference vertices `ids[0..n)` (the triangles of that pair of `R`
/// incident to one of them; vertices inserted since have none; infinite if none): its centre and the points of a barycentric grid of about `step` (2 to 24
/// intervals per side; the edge midpoints at least), corners excluded. A triangle whose corners
/// lie on a curved interface leaves it most between them: with the centre alone, faces made by
/// contractions and moves were 0.7-0.9 voxel off the unimproved interfaces inside them under an
/// interface distance of 0.4 (bench/README, "Interface distance inside the faces").
/// With a finite `enough` (squared) every caller asks only whether that largest distance exceeds
/// it: the result is then above `enough` exactly when the largest distance is (the distance of
/// the first point found beyond it; some value at most `enough` otherwise), which lets a point
/// stop at the first reference triangle within `enough` and a face whose three corners lie within
/// `enough` (less a relative margin) of one reference triangle skip its grid (the distance to one
/// triangle is convex, so it is largest at a corner). This function was 28% of `ldcmesh mesh
/// --improve` on the bundled example before those shortcuts.
inline double triangle_reference_squared_distance_3(const Improvement_reference_3& R, const Improvement_vector_3& p,
                                                    const Improvement_vector_3& q, const Improvement_vector_3& r,
                                                    const std::uint32_t* ids, int n, std::uint32_t a, std::uint32_t b,
                                                    double step, double enough = std::numeric_limits<double>::infinity())
{
  // The pair's reference triangles around the vertices, once each (past 128, the rest are left
  // out, which can only make the distance larger).
  std::uint32_t tris[128];
  int nt = 0;
  for(int k = 0; k < n; ++k) {
    const std::uint32_t x = ids[k];
    if(x + 1 >= R.begin.size()) continue;
    for(std::size_t i = R.begin[x]; i < R.begin[x + 1] && nt < 128; ++i) {
      const std::uint32_t f = R.incident[i];
      if(R.pairs[f][0] != a || R.pairs[f][1] != b || std::find(tris, tris + nt, f) != tris + nt) continue;
      tris[nt++] = f;
    }
  }
  if(nt == 0) return std::numeric_limits<double>::infinity();
  auto to_triangle2 = [&](const Improvement_vector_3& x, int i) {
    const auto& U = R.triangles[tris[i]];
    const auto e = iv_sub(closest_on_triangle_3(x, R.points[U[0]], R.points[U[1]], R.points[U[2]]), x);
    return iv_dot(e, e);
  };
  const bool decision = enough < std::numeric_limits<double>::infinity();
  // The squared distance from x to them, or some value <= floor once one is that near. Neighbouring
  // grid points are mostly nearest the same triangle: the search starts at the last one found
  // near enough (the minimum, when no triangle is, does not depend on the order).
  int last = 0;
  auto distance2 = [&](const Improvement_vector_3& x, double floor) {
    double d2 = std::numeric_limits<double>::infinity();
    for(int k = 0; k < nt && d2 > floor; ++k) {
      const int i = last + k < nt ? last + k : last + k - nt;
      const double t = to_triangle2(x, i);
      if(t < d2) {
        d2 = t;
        if(d2 <= floor) last = i;
      }
    }
    return d2;
  };
  const double longest = std::sqrt(std::max(iv_dot(iv_sub(p, q), iv_sub(p, q)),
                                            std::max(iv_dot(iv_sub(q, r), iv_sub(q, r)), iv_dot(iv_sub(r, p), iv_sub(r, p)))));
  const int m = step > 0 ? std::min(24, std::max(2, int(std::ceil(longest / step)))) : 2;
  double d2 = distance2(iv_mul(iv_add(iv_add(p, q), r), 1.0 / 3), decision ? enough : -1);
  // The corners with a margin: the smoother holds vertices at exactly the interface distance, and
  // grid points between two such corners came out 5e-15 beyond it in double arithmetic (the
  // grid's verdict, which the shortcut must not change).
  const double inside = enough * (1 - 1e-6);
  if(decision && d2 <= enough && to_triangle2(p, last) <= inside && to_triangle2(q, last) <= inside &&
     to_triangle2(r, last) <= inside)
    return d2;
  for(int i = 0; i <= m && !(d2 > enough); ++i)
    for(int j = 0; i + j <= m && !(d2 > enough); ++j) {
      const int k = m - i - j;
      if(i == m || j == m || k == m) continue;
      d2 = std::max(d2, distance2(iv_mul(iv_add(iv_add(iv_mul(p, i), iv_mul(q, j)), iv_mul(r, k)), 1.0 / m),
                                  decision ? std::max(d2, enough) : d2));
    }
  return d2;
}

/// The same for face `i` of `c`, around its vertices.
template <class Cell_handle>
double face_reference_squared_distance_3(const Improvement_reference_3& R, Cell_handle c, int i, std::uint32_t a,
                                         std::uint32_t b, double step,
                                         double enough = std::numeric_limits<double>::infinity())
{
  std::uint32_t ids[3];
  Improvement_vector_3 P[3];
  int k = 0;
  for(int j = 0; j < 4; ++j)
    if(j != i) {
      const auto& p = c->vertex(j)->point();
      ids[k] = c->vertex(j)->info();
      P[k++] = Improvement_vector_3{p.x(), p.y(), p.z()};
    }
  return triangle_reference_squared_distance_3(R, P[0], P[1], P[2], ids, 3, std::min(a, b), std::max(a, b), step, enough);
}

class Vertex_smoother_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  typedef Improvement_kernel::Point_3 Point_3;

  /// `budget` (may be null: no limit) is charged with every accepted move's volume changes. An
  /// interface vertex's move is refused if it takes one of its interface faces (sampled as above)
  /// farther than `interface_distance` (if > 0) from the unimproved interface, and farther than
  /// before the move; that distance also frees curve vertices and junction points (see above).
  Vertex_smoother_3(Improvement_complex_3& C, const std::vector<Vertex_stratum_3>& S, const Improvement_reference_3& R,
                    Material_volume_budget_3* budget = nullptr, double interface_distance = 0)
    : m_c(C), m_s(S), m_r(R), m_budget(budget), m_distance(interface_distance)
  {}

  /// Tries to raise the worst quality of v's star; true if v moved.
  bool smooth(std::uint32_t v, int max_iterations = 4)
  {
    const Vertex_stratum_3& s = m_s[v];
    if(s.kind == Move_kind_3::fixed || m_c.pinched[v]) return false;
    // Junction points move only within the interface distance of their unimproved positions.
    if(s.kind == Move_kind_3::point && !(m_distance > 0 && v < m_r.points.size())) return false;
    const Vertex_handle vh = m_c.vertices[v];
    m_star.clear();
    m_c.star(vh, m_star);
    m_finite.clear();
    for(Cell_handle c : m_star)
      if(!m_c.is_infinite(c)) m_finite.push_back(c);
    if(m_finite.empty()) return false;
    double lmin = std::numeric_limits<double>::infinity();
    for(Cell_handle c : m_finite)
      for(int i = 0; i < 4; ++i)
        if(c->vertex(i) != vh) lmin = std::min(lmin, std::sqrt(CGAL::squared_distance(c->vertex(i)->point(), vh->point())));
    if(!(lmin > 0)) return false;
    m_q.resize(m_finite.size());
    for(std::size_t i = 0; i < m_finite.size(); ++i) m_q[i] = cell_quality(m_finite[i]);
    double best = *std::min_element(m_q.begin(), m_q.end());
    const double start = best;
    const Material_volume_budget_3::Volumes before =
        m_budget ? m_budget->star_volumes(m_finite) : Material_volume_budget_3::Volumes();
    // Most vertices lie inside one material: no volume to charge, none to recompute per trial.
    Material_volume_budget_3* const budget = m_budget && m_budget->charged(before, m_star) ? m_budget : nullptr;
    // Chords: the smoother keeps v on the unimproved interface, but not its faces.
    const bool chorded = m_distance > 0 && (s.kind == Move_kind_3::surface || s.kind == Move_kind_3::curve ||
                                            s.kind == Move_kind_3::point);
    // The star's deviation matters only above m_distance: measured fully only then.
    double chord_bound = 0;
    if(chorded) {
      chord_bound = interface_deviation(vh, m_finite, m_distance);
      chord_bound = chord_bound > m_distance ? interface_deviation(vh, m_finite) : m_distance;
    }
    for(int it = 0; it < max_iterations; ++it) {
      const Improvement_vector_3 x = vec(vh->point());
      // Directions: gradient of the worst, summed unit gradients of the near-worst, centroid.
      std::vector<Improvement_vector_3> dirs;
      Improvement_vector_3 sum = {0, 0, 0};
      Improvement_vector_3 worst_g = {0, 0, 0};
      double worst = std::numeric_limits<double>::infinity();
      m_active.clear();
      const Improvement_vector_3 normal = s.kind == Move_kind_3::surface ? surface_normal(v) : Improvement_vector_3{0, 0, 0};
      for(std::size_t i = 0; i < m_finite.size(); ++i) {
        const Cell_handle c = m_finite[i];
        const double q = m_q[i];
        if(q > best + 1.0) continue;
        const Improvement_vector_3 g = gradient(c, vh, 1e-5 * lmin);
        const double l = std::sqrt(iv_dot(g, g));
        if(l > 0) sum = iv_add(sum, iv_mul(g, 1.0 / l));
        if(q < worst) { worst = q; worst_g = g; }
        m_active.push_back(tangent(v, g, normal));
      }
      if(m_active.size() > 1) dirs.push_back(min_norm_point<3>(m_active));
      dirs.push_back(worst_g);
      dirs.push_back(sum);
      Improvement_vector_3 cen = {0, 0, 0};
      double nc = 0;
      for(Cell_handle c : m_finite)
        for(int i = 0; i < 4; ++i) {
          cen = iv_add(cen, vec(c->vertex(i)->point()));
          nc += 1;
        }
      dirs.push_back(iv_sub(iv_mul(cen, 1.0 / nc), x));
      bool moved = false;
      for(std::size_t k = 0; k < dirs.size() && !moved; ++k) {
        Improvement_vector_3 d = tangent(v, dirs[k], normal);
        const double l = std::sqrt(iv_dot(d, d));
        if(!(l > 1e-12 * lmin)) continue;
        d = iv_mul(d, 1.0 / l);
        double step = k + 1 == dirs.size() ? std::min(l, 0.5 * lmin) : 0.25 * lmin;
        for(int h = 0; h < 5 && !moved; ++h, step *= 0.5) {
          const Improvement_vector_3 y = constrain(v, iv_add(x, iv_mul(d, step)));
          const Point_3 py(y[0], y[1], y[2]);
          if(py == vh->point()) continue;
          const Point_3 old = vh->point();
          vh->set_point(py);
          // Quality first: most trials fail it at the cell that was worst, and then need no exact
          // orientation test of the whole star (a rejected position is rejected either way).
          double q = star_quality_above(best);
          bool ok = q > best;
          for(std::size_t i = 0; ok && i < m_finite.size(); ++i) {
            const Cell_handle c = m_finite[i];
            ok = improvement_positive_3(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
          }
          if(ok && budget && !budget->allows(before, budget->star_volumes(m_finite))) ok = false;
          if(ok && chorded && interface_deviation(vh, m_finite, chord_bound) > chord_bound) ok = false;
          if(ok && q > best) {
            best = q;
            moved = true;
            for(std::size_t i = 0; i < m_finite.size(); ++i) m_q[i] = cell_quality(m_finite[i]);
          } else
            vh->set_point(old);
        }
      }
      if(!moved) break;
    }
    if(best > start && budget) budget->charge(before, budget->star_volumes(m_finite));
    return best > start;
  }

  /// Moves v to p if every finite tetrahedron of its star stays positive under the exact
  /// predicate (no quality or stratum condition: for tests).
  bool try_move(std::uint32_t v, const Point_3& p)
  {
    if(m_c.pinched[v]) return false;
    const Vertex_handle vh = m_c.vertices[v];
    m_star.clear();
    m_c.star(vh, m_star);
    const Point_3 old = vh->point();
    vh->set_point(p);
    for(Cell_handle c : m_star)
      if(!m_c.is_infinite(c) &&
         !improvement_positive_3(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point())) {
        vh->set_point(old);
        return false;
      }
    return true;
  }

  /// The largest distance from an interface face at v (between two finite cells, or against the
  /// background; sampled as above) to
  /// the unimproved interface of its pair around the face's vertices.
  double interface_deviation(std::uint32_t v)
  {
    const Vertex_handle vh = m_c.vertices[v];
    std::vector<Cell_handle> star, finite;
    m_c.star(vh, star);
    for(Cell_handle c : star)
      if(!m_c.is_infinite(c)) finite.push_back(c);
    return interface_deviation(vh, finite);
  }

  double cell_quality(Cell_handle c) const { return m_c.quality(c); }

private:
  // The same over `finite`, vh's finite cells (the smoother's m_finite during a move).
  double interface_deviation(Vertex_handle vh, const std::vector<Cell_handle>& finite,
                             double enough = std::numeric_limits<double>::infinity()) const
  {
    double worst = 0;
    const double enough2 = enough * enough;
    for(Cell_handle c : finite) {
      const int iv = c->index(vh);
      for(int i = 0; i < 4; ++i) {
        if(i == iv) continue;
        const Cell_handle n = c->neighbor(i);
        const std::uint32_t a = c->info(), b = n->info();
        // Each face between two materials once, and each against the unmeshed background (an
        // infinite cell of label 0, seen from c only); the box stays in its planes.
        if(a == b || (m_c.is_infinite(n) ? b == outside_label : !(a < b))) continue;
        const double d2 = face_reference_squared_distance_3(m_r, c, i, a, b, m_distance, enough2);
        if(d2 < std::numeric_limits<double>::infinity()) worst = std::max(worst, std::sqrt(d2));
        if(worst > enough) return worst;
      }
    }
    return worst;
  }

  static Improvement_vector_3 vec(const Point_3& p) { return {p.x(), p.y(), p.z()}; }

  // The star's worst quality if it is above `floor`, else some value <= floor. Most trial
  // positions fail: the cell that was worst fails first, so it is tried first and the rest are
  // not evaluated. The star's worst dihedral measure is one function of the largest and
  // smallest cosines over the star (acos is monotone), and its worst quality one function of
  // that and the star's smallest Joe-Liu parameter and edge ratio (improvement_quality_from_parts_3), so a
  // trial takes two acos, not two per cell, and gives the bits the cells' own qualities give.
  double star_quality_above(double floor)
  {
    const std::size_t n = m_finite.size();
    std::size_t w = 0;
    for(std::size_t i = 1; i < n; ++i)
      if(m_q[i] < m_q[w]) w = i;
    // The cosine bounds change only when a move is accepted (floor = the star's best so far).
    if(!(m_floor_value == floor)) {
      m_floor = Improvement_quality_floor_3(floor);
      m_floor_value = floor;
    }
    double cmin_all = 1, cmax_all = -1;
    for(std::size_t k = 0; k < n; ++k) {
      const Cell_handle c = m_finite[k == 0 ? w : (k <= w ? k - 1 : k)];
      double cmin, cmax;
      if(!improvement_dihedral_cosines_3(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                                         c->vertex(3)->point(), cmin, cmax))
        return -1.0;
      if(m_floor.certainly_at_most(cmin, cmax)) return floor;
      cmin_all = std::min(cmin_all, cmin);
      cmax_all = std::max(cmax_all, cmax);
    }
    const double d = improvement_quality_from_cosines_3(cmin_all, cmax_all);
    if(!(d > floor) || d < improvement_shape_floor) return d;
    double j = std::numeric_limits<double>::infinity(), s = 1;
    for(Cell_handle c : m_finite) {
      double jc, sc;
      improvement_shape_parts_3(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point(), jc, sc,
                                m_c.measure.edge_ratio, d);
      j = std::min(j, jc);
      s = std::min(s, sc);
    }
    return improvement_quality_from_parts_3(d, j, s, m_c.measure.edge_ratio);
  }

  Improvement_vector_3 gradient(Cell_handle c, Vertex_handle vh, double h) const
  {
    const int iv = c->index(vh);
    Point_3 p[4];
    for(int i = 0; i < 4; ++i) p[i] = c->vertex(i)->point();
    return central_difference_gradient<3>(vec(p[iv]), h, [&](const Improvement_vector_3& y) {
      p[iv] = Point_3(y[0], y[1], y[2]);
      return m_c.measure(p[0], p[1], p[2], p[3]);
    });
  }

  // Area-weighted normal of the current interface faces at a sheet vertex (from the lower label's
  // side); computed once per smoothing iteration, as every direction of it is projected with it.
  Improvement_vector_3 surface_normal(std::uint32_t v) const
  {
    const Vertex_stratum_3& s = m_s[v];
    Improvement_vector_3 n = {0, 0, 0};
    const Vertex_handle vh = m_c.vertices[v];
    for(Cell_handle c : m_star) {
      if(m_c.is_infinite(c) || (c->info() != s.pair[0] && c->info() != s.pair[1])) continue;
      const std::uint32_t other = c->info() == s.pair[0] ? s.pair[1] : s.pair[0];
      const double sign = c->info() == s.pair[0] ? 1.0 : -1.0;
      const int iv = c->index(vh);
      for(int i = 0; i < 4; ++i) {
        if(i == iv || c->neighbor(i)->info() != other) continue;
        const auto a = vec(c->vertex(improvement_face_3[i][0])->point()), b = vec(c->vertex(improvement_face_3[i][1])->point()),
                   cc = vec(c->vertex(improvement_face_3[i][2])->point());
        n = iv_add(n, iv_mul(iv_cross(iv_sub(b, a), iv_sub(cc, a)), sign));
      }
    }
    return n;
  }

  // The part of d the stratum allows (n: surface_normal(v) for a sheet vertex).
  Improvement_vector_3 tangent(std::uint32_t v, Improvement_vector_3 d, const Improvement_vector_3& n) const
  {
    const Vertex_stratum_3& s = m_s[v];
    switch(s.kind) {
    case Move_kind_3::free: return d;
    case Move_kind_3::plane: return in_box_planes(s, d);
    case Move_kind_3::line: {
      Improvement_vector_3 r = {0, 0, 0};
      r[s.axis] = d[s.axis];
      return r;
    }
    case Move_kind_3::point: return in_box_planes(s, d);
    case Move_kind_3::curve: {
      if(m_distance > 0) return in_box_planes(s, d); // constrain() keeps it near the polyline
      const Improvement_vector_3 t = iv_sub(vec(m_c.vertices[s.curve_neighbors[1]]->point()), vec(m_c.vertices[s.curve_neighbors[0]]->point()));
      const double l2 = iv_dot(t, t);
      if(!(l2 > 0)) return {0, 0, 0};
      return iv_mul(t, iv_dot(d, t) / l2);
    }
    case Move_kind_3::surface: {
      const double l2 = iv_dot(n, n);
      if(!(l2 > 0)) return {0, 0, 0};
      return iv_sub(d, iv_mul(n, iv_dot(d, n) / l2));
    }
    default: return {0, 0, 0};
    }
  }

  // d without its components across the box planes of s.
  static Improvement_vector_3 in_box_planes(const Vertex_stratum_3& s, Improvement_vector_3 d)
  {
    for(int k = 0; k < 2; ++k)
      if(s.plane_axis[k] >= 0) d[s.plane_axis[k]] = 0;
    return d;
  }

  // y, if farther than the interface distance from c, brought back to that distance towards c.
  Improvement_vector_3 within_distance(const Improvement_vector_3& y, const Improvement_vector_3& c) const
  {
    const auto e = iv_sub(y, c);
    const double l = std::sqrt(iv_dot(e, e));
    return l > m_distance ? iv_add(c, iv_mul(e, m_distance / l)) : y;
  }

  // y moved back onto the stratum: exact box coordinates, reference interfaces.
  Improvement_vector_3 constrain(std::uint32_t v, Improvement_vector_3 y) const
  {
    const Vertex_stratum_3& s = m_s[v];
    if(s.kind == Move_kind_3::point) y = within_distance(y, m_r.points[v]);
    if(s.kind == Move_kind_3::surface) {
      double best = std::numeric_limits<double>::infinity();
      Improvement_vector_3 r = y;
      // Reference triangles of the pair around v's original position: moves are a fraction of
      // the shortest star edge, so v stays over its original one-ring, or is held at its rim.
      for(std::size_t i = m_r.begin[v]; i < m_r.begin[v + 1]; ++i) {
        const std::uint32_t f = m_r.incident[i];
        if(m_r.pairs[f][0] != s.pair[0] || m_r.pairs[f][1] != s.pair[1]) continue;
        const auto& U = m_r.triangles[f];
        const auto c = closest_on_triangle_3(y, m_r.points[U[0]], m_r.points[U[1]], m_r.points[U[2]]);
        const auto e = iv_sub(c, y);
        const double d2 = iv_dot(e, e);
        if(d2 < best) { best = d2; r = c; }
      }
      return r;
    }
    if(s.kind == Move_kind_3::curve) {
      // Reference polyline through v: its curve edges and the next ones.
      double best = std::numeric_limits<double>::infinity();
      Improvement_vector_3 r = y;
      auto try_segment = [&](std::uint32_t a, std::uint32_t b) {
        const auto c = closest_on_segment_3(y, m_r.points[a], m_r.points[b]);
        const auto e = iv_sub(c, y);
        const double d2 = iv_dot(e, e);
        if(d2 < best) { best = d2; r = c; }
      };
      for(int k = 0; k < 2; ++k) {
        const std::uint32_t w = s.curve_neighbors[k];
        try_segment(v, w);
        const Vertex_stratum_3& t = m_s[w];
        if(t.kind == Move_kind_3::curve)
          for(int l = 0; l < 2; ++l)
            if(t.curve_neighbors[l] != v) try_segment(w, t.curve_neighbors[l]);
      }
      y = m_distance > 0 ? within_distance(y, r) : r;
    }
    for(int k = 0; k < 2; ++k)
      if(s.plane_axis[k] >= 0) y[s.plane_axis[k]] = s.plane_value[k];
    return y;
  }

  Improvement_complex_3& m_c;
  const std::vector<Vertex_stratum_3>& m_s;
  const Improvement_reference_3& m_r;
  Material_volume_budget_3* m_budget;
  double m_distance;
  std::vector<Cell_handle> m_star, m_finite;
  std::vector<Improvement_vector_3> m_active; // tangential gradients of the near-worst qualities
  std::vector<double> m_q; // qualities of m_finite at the vertex's position
  Improvement_quality_floor_3 m_floor{0};
  double m_floor_value = std::numeric_limits<double>::quiet_NaN();
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SMOOTHING_3_H
