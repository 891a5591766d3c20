// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_TRIANGLE_COMPLEX_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_TRIANGLE_COMPLEX_2_H

// Connectivity of a triangle mesh for the 2D quality improvement: the triangle across each edge,
// the triangles around each vertex, and the edge flip. A flip is made only across an edge between
// two triangles of one material, so interfaces (and the image rectangle) never change; it is
// legal only if both new triangles are counterclockwise under the exact `CGAL::orientation`.
// The same holds for the split of an edge at a new vertex (on the edge if it is an interface or
// on the rectangle, so that no area changes) and for contractions.

#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>
#include <CGAL/Labeled_dual_contouring/Triangle_mesh_2.h>

#include <CGAL/Kernel/global_functions.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Triangle_complex_2
{
  typedef Triangle_mesh_2::Point_2 Point_2;
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  std::vector<Point_2> points;
  std::vector<std::array<std::uint32_t, 3>> tris;
  std::vector<std::uint32_t> material;
  std::vector<std::array<std::uint32_t, 3>> across; // triangle across the edge opposite vertex i, or none
  std::vector<std::vector<std::uint32_t>> star;     // triangles around each vertex

  /// The key of the undirected edge ab.
  static std::uint64_t edge_key(std::uint64_t a, std::uint64_t b) { return a < b ? (a << 32) | b : (b << 32) | a; }

  explicit Triangle_complex_2(const Triangle_mesh_2& m)
    : points(m.points), tris(m.triangles), material(m.triangle_materials), across(m.triangles.size()), star(m.points.size())
  {
    struct Half { std::uint64_t key; std::uint32_t t; int i; };
    std::vector<Half> h;
    h.reserve(3 * tris.size());
    for(std::uint32_t t = 0; t < tris.size(); ++t)
      for(int i = 0; i < 3; ++i) {
        h.push_back({edge_key(tris[t][(i + 1) % 3], tris[t][(i + 2) % 3]), t, i});
        across[t][i] = none;
      }
    std::sort(h.begin(), h.end(), [](const Half& x, const Half& y) { return x.key != y.key ? x.key < y.key : x.t < y.t; });
    for(std::size_t s = 0; s < h.size();) {
      std::size_t e = s + 1;
      while(e < h.size() && h[e].key == h[s].key) ++e;
      if(e - s > 2) throw std::invalid_argument("improve: an edge is shared by " + std::to_string(e - s) + " triangles");
      if(e - s == 2) {
        across[h[s].t][h[s].i] = h[s + 1].t;
        across[h[s + 1].t][h[s + 1].i] = h[s].t;
      }
      s = e;
    }
    for(std::uint32_t t = 0; t < tris.size(); ++t)
      for(std::uint32_t v : tris[t]) star[v].push_back(t);
  }

  double quality(std::uint32_t t) const { return triangle_min_angle_2(points[tris[t][0]], points[tris[t][1]], points[tris[t][2]]); }

  /// Whether the edge opposite vertex i of t lies between two triangles of one material.
  bool flippable(std::uint32_t t, int i) const { return across[t][i] != none && material[across[t][i]] == material[t]; }

  /// The quality after flipping the edge opposite vertex i of t (-1 if illegal), and the new pair.
  double flipped_quality(std::uint32_t t, int i) const
  {
    const Quad k = quad(t, i);
    if(CGAL::orientation(points[k.r], points[k.p], points[k.s]) != CGAL::LEFT_TURN ||
       CGAL::orientation(points[k.r], points[k.s], points[k.q]) != CGAL::LEFT_TURN)
      return -1;
    return std::min(triangle_min_angle_2(points[k.r], points[k.p], points[k.s]),
                    triangle_min_angle_2(points[k.r], points[k.s], points[k.q]));
  }

  /// Flips the edge opposite vertex i of t: t = (r, p, q), u = (s, q, p) become (r, p, s), (r, s, q)
  /// in the same two slots.
  void flip(std::uint32_t t, int i)
  {
    const Quad k = quad(t, i);
    const std::uint32_t u = k.u;
    tris[t] = {k.r, k.p, k.s};
    across[t] = {k.ps, u, k.rp};
    tris[u] = {k.r, k.s, k.q};
    across[u] = {k.sq, k.qr, t};
    if(k.ps != none) repoint(k.ps, u, t);
    if(k.qr != none) repoint(k.qr, t, u);
    drop(k.p, u);
    drop(k.q, t);
    star[k.r].push_back(u);
    star[k.s].push_back(t);
  }

  /// The worst quality of the four triangles that splitting the edge opposite vertex i of t at x
  /// would make (-1 if one of them is not counterclockwise under the exact `CGAL::orientation`).
  double split_quality(std::uint32_t t, int i, const Point_2& x) const
  {
    const Quad k = quad(t, i);
    const std::array<std::array<std::uint32_t, 2>, 4> sides = {{{k.r, k.p}, {k.q, k.r}, {k.s, k.q}, {k.p, k.s}}};
    double w = std::numeric_limits<double>::infinity();
    for(const auto& e : sides) {
      if(CGAL::orientation(points[e[0]], points[e[1]], x) != CGAL::LEFT_TURN) return -1;
      w = std::min(w, triangle_min_angle_2(points[e[0]], points[e[1]], x));
    }
    return w;
  }

  /// Splits the edge opposite vertex i of t at a new vertex x, returned: t = (r, p, q) becomes
  /// (r, p, x) in its slot and (r, x, q) appended, of t's material; the triangle u = (s, q, p)
  /// across pq, if any, becomes (s, q, x) in its slot and (s, x, p) appended, of u's material.
  /// On an interface or a rectangle side x must lie on pq for the areas to stay.
  std::uint32_t split(std::uint32_t t, int i, const Point_2& x)
  {
    const Quad k = quad(t, i);
    const std::uint32_t u = k.u;
    const std::uint32_t v = std::uint32_t(points.size()), t2 = std::uint32_t(tris.size());
    const std::uint32_t u2 = u != none ? t2 + 1 : none;
    points.push_back(x);
    tris[t] = {k.r, k.p, v};
    across[t] = {u2, t2, k.rp};
    tris.push_back({k.r, v, k.q});
    across.push_back({u, k.qr, t});
    material.push_back(material[t]);
    if(k.qr != none) repoint(k.qr, t, t2);
    drop(k.q, t);
    star[k.q].push_back(t2);
    star[k.r].push_back(t2);
    if(u == none) {
      star.push_back({t, t2});
      return v;
    }
    tris[u] = {k.s, k.q, v};
    across[u] = {t2, u2, k.sq};
    tris.push_back({k.s, v, k.p});
    across.push_back({t, k.ps, u});
    material.push_back(material[u]);
    if(k.ps != none) repoint(k.ps, u, u2);
    drop(k.p, u);
    star[k.p].push_back(u2);
    star[k.s].push_back(u2);
    star.push_back({t, t2, u, u2});
    return v;
  }

  /// The worst quality of the triangles left by moving the vertex v of t onto a new point x of
  /// the edge opposite v (index i) and dropping t: v's other triangles with x for v, and the
  /// triangle across the edge split at x. -1 if one of them is not counterclockwise under the
  /// exact `CGAL::orientation`, or if the apex across the edge is a neighbour of v (the split
  /// followed by the contraction of v onto x would join them twice).
  double snap_quality(std::uint32_t t, int i, const Point_2& x) const
  {
    const Quad k = quad(t, i);
    double w = std::numeric_limits<double>::infinity();
    auto add = [&](const Point_2& a, const Point_2& b, const Point_2& c) {
      if(CGAL::orientation(a, b, c) != CGAL::LEFT_TURN) return false;
      w = std::min(w, triangle_min_angle_2(a, b, c));
      return true;
    };
    for(std::uint32_t o : star[k.r]) {
      if(o == t) continue;
      std::array<Point_2, 3> P;
      for(int j = 0; j < 3; ++j) {
        if(k.u != none && tris[o][j] == k.s) return -1;
        P[j] = tris[o][j] == k.r ? x : points[tris[o][j]];
      }
      if(!add(P[0], P[1], P[2])) return -1;
    }
    if(k.u != none && (!add(points[k.s], points[k.q], x) || !add(points[k.s], x, points[k.p]))) return -1;
    return w;
  }

  /// Moves v = the vertex i of t onto x (see snap_quality, which must have been positive): the
  /// split of the edge opposite it at x, then the contraction of v onto x. Returns x's index.
  std::uint32_t snap(std::uint32_t t, int i, const Point_2& x)
  {
    const std::uint32_t v = tris[t][i];
    const std::uint32_t n = split(t, i, x);
    contract(v, n);
    return n;
  }

  /// Triangles removed by contractions (their slots are kept until the output is made).
  std::vector<char> dead;
  bool is_dead(std::uint32_t t) const { return t < dead.size() && dead[t]; }

  /// The worst quality of the triangles that contracting the free vertex v onto its neighbour w
  /// would leave (-1 if illegal): the two triangles at edge vw go, v is replaced by w in the
  /// others, which must be counterclockwise under the exact `CGAL::orientation`; v and w must
  /// have no common neighbour but the two apexes (the link condition).
  double contraction_quality(std::uint32_t v, std::uint32_t w) const
  {
    const std::vector<std::uint32_t> gone = triangles_at(v, w);
    if(gone.size() != 2) return -1;
    std::vector<std::uint32_t> common;
    for(std::uint32_t t : star[v])
      for(std::uint32_t x : tris[t])
        if(x != v && x != w && std::find(common.begin(), common.end(), x) == common.end()) {
          for(std::uint32_t u : star[w])
            if(std::find(tris[u].begin(), tris[u].end(), x) != tris[u].end()) {
              common.push_back(x);
              break;
            }
        }
    if(common.size() != 2) return -1;
    double q = std::numeric_limits<double>::infinity();
    for(std::uint32_t t : star[v]) {
      if(t == gone[0] || t == gone[1]) continue;
      std::array<Point_2, 3> P;
      for(int k = 0; k < 3; ++k) P[k] = points[tris[t][k] == v ? w : tris[t][k]];
      if(CGAL::orientation(P[0], P[1], P[2]) != CGAL::LEFT_TURN) return -1;
      q = std::min(q, triangle_min_angle_2(P[0], P[1], P[2]));
    }
    return q;
  }

  /// Contracts v onto w (see contraction_quality, which must have been positive).
  void contract(std::uint32_t v, std::uint32_t w)
  {
    if(dead.size() < tris.size()) dead.resize(tris.size(), 0);
    const std::vector<std::uint32_t> gone = triangles_at(v, w);
    for(std::uint32_t t : gone) {
      // t = {v, w, a}: the triangles across (v, a) and (w, a) become neighbours across (w, a).
      const int iv = int(std::find(tris[t].begin(), tris[t].end(), v) - tris[t].begin());
      const int iw = int(std::find(tris[t].begin(), tris[t].end(), w) - tris[t].begin());
      const int ia = 3 - iv - iw;
      const std::uint32_t n_va = across[t][iw], n_wa = across[t][iv];
      if(n_va != none) repoint(n_va, t, n_wa);
      if(n_wa != none) repoint(n_wa, t, n_va);
      drop(tris[t][ia], t);
      drop(w, t);
    }
    for(std::uint32_t t : star[v]) {
      if(std::find(gone.begin(), gone.end(), t) != gone.end()) continue;
      for(auto& x : tris[t])
        if(x == v) x = w;
      star[w].push_back(t);
    }
    for(std::uint32_t t : gone) {
      dead[t] = 1;
      tris[t] = {none, none, none};
      across[t] = {none, none, none};
    }
    star[v].clear();
  }

private:
  // The two triangles at the edge opposite vertex i of t: t = (r, p, q) with r at index i, u =
  // (s, q, p) across pq, and the triangles across the quad's four sides (named by their ends);
  // u, s, ps and sq are none on the mesh boundary.
  struct Quad
  {
    std::uint32_t r, p, q, s, u, qr, rp, ps, sq;
  };
  Quad quad(std::uint32_t t, int i) const
  {
    Quad k;
    k.u = across[t][i];
    k.r = tris[t][i];
    k.p = tris[t][(i + 1) % 3];
    k.q = tris[t][(i + 2) % 3];
    k.qr = across[t][(i + 1) % 3];
    k.rp = across[t][(i + 2) % 3];
    k.s = k.ps = k.sq = none;
    if(k.u == none) return k;
    const int j = index_of_apex(k.u, t);
    k.s = tris[k.u][j];
    k.ps = across[k.u][(j + 1) % 3];
    k.sq = across[k.u][(j + 2) % 3];
    return k;
  }
  // The triangles of v's star that have w too.
  std::vector<std::uint32_t> triangles_at(std::uint32_t v, std::uint32_t w) const
  {
    std::vector<std::uint32_t> r;
    for(std::uint32_t t : star[v])
      if(std::find(tris[t].begin(), tris[t].end(), w) != tris[t].end()) r.push_back(t);
    return r;
  }
  int index_of_apex(std::uint32_t u, std::uint32_t t) const
  {
    for(int j = 0; j < 3; ++j)
      if(across[u][j] == t) return j;
    throw std::logic_error("improve: inconsistent adjacency");
  }
  void repoint(std::uint32_t n, std::uint32_t from, std::uint32_t to)
  {
    for(int k = 0; k < 3; ++k)
      if(across[n][k] == from) { across[n][k] = to; return; }
  }
  void drop(std::uint32_t v, std::uint32_t t)
  {
    auto& s = star[v];
    s.erase(std::find(s.begin(), s.end(), t));
  }
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_TRIANGLE_COMPLEX_2_H
