// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SMOOTHING_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SMOOTHING_2_H

// Optimization-based smoothing of one vertex of a triangle mesh, the 2D counterpart of
// smoothing_3.h: the vertex moves along the steepest ascent of the worst angle of its star (from the
// near-worst triangles' gradients, gradient.h), else along the gradient of the worst triangle, of
// the near-worst together, or towards the star's centroid, restricted to its stratum, with a
// halving line search. A position is taken only if every triangle of the star is counterclockwise under
// the exact `CGAL::orientation` and the star's smallest angle strictly rises. Curve vertices are
// projected back onto the unimproved interface polyline, side vertices keep their coordinate
// exactly; as a curve vertex's move changes the areas on both sides, it is charged to an area
// budget per material (`improvement_volume_tolerance` of each material's area).

#include <CGAL/Labeled_dual_contouring/internal/improvement/gradient.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/material_budget.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/triangle_complex_2.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Vertex_smoother_2
{
public:
  typedef Triangle_complex_2::Point_2 Point_2;
  typedef std::array<double, 2> V2;

  Vertex_smoother_2(Triangle_complex_2& C, const std::vector<Vertex_stratum_2>& S, double area_tolerance)
    : m_c(C), m_s(S), m_ref(C.points), m_budget(area_tolerance)
  {
    for(std::uint32_t t = 0; t < C.tris.size(); ++t) m_budget.add_to_total(C.material[t], area(t));
  }

  std::size_t moves = 0;

  /// What a trial the caller may take back changes: the reference positions, the budget's
  /// charges and the count of moves.
  struct Saved
  {
    std::vector<Point_2> ref;
    Material_budget budget;
    std::size_t moves;
  };
  Saved save() const { return {m_ref, m_budget, moves}; }
  void restore(Saved s)
  {
    m_ref = std::move(s.ref);
    m_budget = std::move(s.budget);
    moves = s.moves;
  }

  /// The vertex just appended to the complex is its own unimproved position.
  void add_vertex() { m_ref.push_back(m_c.points.back()); }

  /// Tries to raise the smallest angle of v's star; true if v moved.
  bool smooth(std::uint32_t v, int max_iterations = 4)
  {
    const Vertex_stratum_2& s = m_s[v];
    if(s.kind == Move_kind_2::fixed) return false;
    const std::vector<std::uint32_t>& star = m_c.star[v];
    double lmin = std::numeric_limits<double>::infinity();
    for(std::uint32_t t : star)
      for(std::uint32_t w : m_c.tris[t])
        if(w != v) lmin = std::min(lmin, std::sqrt(CGAL::squared_distance(m_c.points[w], m_c.points[v])));
    if(!(lmin > 0)) return false;
    double best = star_quality(star);
    const double start = best;
    const bool charged = s.kind == Move_kind_2::curve;
    const Areas before = charged ? star_areas(star) : Areas();
    for(int it = 0; it < max_iterations; ++it) {
      const V2 x = vec(m_c.points[v]);
      V2 worst_g = {0, 0}, sum = {0, 0}, cen = {0, 0};
      double worst = std::numeric_limits<double>::infinity();
      m_active.clear();
      for(std::uint32_t t : star) {
        const double q = m_c.quality(t);
        if(q > best + 1.0) continue;
        const V2 g = gradient(t, v, 1e-5 * lmin);
        const double l = std::hypot(g[0], g[1]);
        if(l > 0) { sum[0] += g[0] / l; sum[1] += g[1] / l; }
        if(q < worst) { worst = q; worst_g = g; }
        m_active.push_back(tangent(v, g));
      }
      double nc = 0;
      for(std::uint32_t t : star)
        for(std::uint32_t w : m_c.tris[t]) {
          cen[0] += m_c.points[w].x();
          cen[1] += m_c.points[w].y();
          nc += 1;
        }
      const V2 dirs[4] = {m_active.size() > 1 ? min_norm_point<2>(m_active) : V2{0, 0}, worst_g, sum,
                          {cen[0] / nc - x[0], cen[1] / nc - x[1]}};
      bool moved = false;
      for(int k = 0; k < 4 && !moved; ++k) {
        V2 d = tangent(v, dirs[k]);
        const double l = std::hypot(d[0], d[1]);
        if(!(l > 1e-12 * lmin)) continue;
        d = {d[0] / l, d[1] / l};
        double step = k == 3 ? std::min(l, 0.5 * lmin) : 0.25 * lmin;
        for(int h = 0; h < 5 && !moved; ++h, step *= 0.5) {
          const V2 y = constrain(v, {x[0] + step * d[0], x[1] + step * d[1]});
          const Point_2 py(y[0], y[1]);
          if(py == m_c.points[v]) continue;
          const Point_2 old = m_c.points[v];
          m_c.points[v] = py;
          bool ok = true;
          for(std::uint32_t t : star)
            if(CGAL::orientation(m_c.points[m_c.tris[t][0]], m_c.points[m_c.tris[t][1]], m_c.points[m_c.tris[t][2]]) != CGAL::LEFT_TURN) {
              ok = false;
              break;
            }
          const double q = ok ? star_quality(star) : -1;
          if(ok && q > best && charged && !m_budget.allows(before, star_areas(star))) ok = false;
          if(ok && q > best) {
            best = q;
            moved = true;
          } else
            m_c.points[v] = old;
        }
      }
      if(!moved) break;
    }
    if(!(best > start)) return false;
    if(charged) m_budget.charge(before, star_areas(star));
    ++moves;
    return true;
  }

private:
  typedef Material_budget::Measures Areas;

  static V2 vec(const Point_2& p) { return {p.x(), p.y()}; }

  double area(std::uint32_t t) const
  {
    const auto& T = m_c.tris[t];
    return CGAL::area(m_c.points[T[0]], m_c.points[T[1]], m_c.points[T[2]]);
  }
  double star_quality(const std::vector<std::uint32_t>& star) const
  {
    double q = std::numeric_limits<double>::infinity();
    for(std::uint32_t t : star) q = std::min(q, m_c.quality(t));
    return q;
  }
  Areas star_areas(const std::vector<std::uint32_t>& star) const
  {
    Areas a;
    for(std::uint32_t t : star) {
      auto it = std::find_if(a.begin(), a.end(), [&](const std::pair<std::uint32_t, double>& e) { return e.first == m_c.material[t]; });
      if(it == a.end()) a.emplace_back(m_c.material[t], area(t));
      else it->second += area(t);
    }
    std::sort(a.begin(), a.end());
    return a;
  }
  V2 gradient(std::uint32_t t, std::uint32_t v, double h) const
  {
    Point_2 p[3];
    int iv = 0;
    for(int i = 0; i < 3; ++i) {
      p[i] = m_c.points[m_c.tris[t][i]];
      if(m_c.tris[t][i] == v) iv = i;
    }
    return central_difference_gradient<2>(vec(p[iv]), h, [&](const V2& y) {
      p[iv] = Point_2(y[0], y[1]);
      return triangle_min_angle_2(p[0], p[1], p[2]);
    });
  }

  V2 tangent(std::uint32_t v, V2 d) const
  {
    const Vertex_stratum_2& s = m_s[v];
    switch(s.kind) {
    case Move_kind_2::free: return d;
    case Move_kind_2::side: d[s.axis] = 0; return d;
    case Move_kind_2::curve: {
      const V2 a = vec(m_c.points[s.curve_neighbors[0]]), b = vec(m_c.points[s.curve_neighbors[1]]);
      const V2 t = {b[0] - a[0], b[1] - a[1]};
      const double l2 = t[0] * t[0] + t[1] * t[1];
      if(!(l2 > 0)) return {0, 0};
      const double f = (d[0] * t[0] + d[1] * t[1]) / l2;
      return {t[0] * f, t[1] * f};
    }
    default: return {0, 0};
    }
  }

  // y moved back onto the stratum: the side coordinate exactly, the unimproved interface polyline
  // (the curve edges at v and the next ones; interface edges never change, so neither do these).
  V2 constrain(std::uint32_t v, V2 y) const
  {
    const Vertex_stratum_2& s = m_s[v];
    if(s.kind == Move_kind_2::side) {
      y[s.axis] = s.value;
      return y;
    }
    if(s.kind != Move_kind_2::curve) return y;
    double best = std::numeric_limits<double>::infinity();
    V2 r = y;
    auto try_segment = [&](std::uint32_t a, std::uint32_t b) {
      const V2 A = vec(m_ref[a]), B = vec(m_ref[b]);
      const V2 ab = {B[0] - A[0], B[1] - A[1]};
      const double l2 = ab[0] * ab[0] + ab[1] * ab[1];
      double f = l2 > 0 ? ((y[0] - A[0]) * ab[0] + (y[1] - A[1]) * ab[1]) / l2 : 0;
      f = std::min(1.0, std::max(0.0, f));
      const V2 c = {A[0] + f * ab[0], A[1] + f * ab[1]};
      const double d2 = (c[0] - y[0]) * (c[0] - y[0]) + (c[1] - y[1]) * (c[1] - y[1]);
      if(d2 < best) { best = d2; r = c; }
    };
    for(int k = 0; k < 2; ++k) {
      const std::uint32_t w = s.curve_neighbors[k];
      try_segment(v, w);
      const Vertex_stratum_2& t = m_s[w];
      if(t.kind == Move_kind_2::curve)
        for(int l = 0; l < 2; ++l)
          if(t.curve_neighbors[l] != v) try_segment(w, t.curve_neighbors[l]);
    }
    return r;
  }

  Triangle_complex_2& m_c;
  const std::vector<Vertex_stratum_2>& m_s;
  std::vector<Point_2> m_ref; // unimproved positions (of new vertices: where they were made)
  Material_budget m_budget;
  std::vector<V2> m_active; // tangential gradients of the near-worst qualities
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_SMOOTHING_2_H
