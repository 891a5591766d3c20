// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IMPROVE_TRIANGLE_MESH_2_H
#define CGAL_LABELED_DUAL_CONTOURING_IMPROVE_TRIANGLE_MESH_2_H

#include <CGAL/Labeled_dual_contouring/Triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/smoothing_2.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/triangle_complex_2.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_2.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// Quality improvement of a labelled triangle mesh (the 2D part of Zhang & Qian 2012, section 6):
/// rounds over the triangles whose smallest angle is below `improvement_threshold` (degrees,
/// default 20), worst first; per triangle the best edge flip across one of its edges inside one
/// material, else smoothing of its three vertices within their strata (internal/improvement/
/// vertex_strata_2.h). If some triangle is still below the threshold after those rounds, as many
/// rounds again may also contract one of its material-interior vertices onto a neighbour (a
/// wedge at a fixed junction held by more triangles than its angle allows), split one of its
/// edges between two triangles of one material at a new material-interior vertex (next to a
/// short interface segment between fixed junction points), or move one of its material-interior
/// vertices onto a new point of an interface or rectangle segment opposite it in its star (the
/// triangle there goes, the one across the segment is split; a wedge whose free vertex no
/// neighbour can take), that move followed by smoothing of the vertices around it where the
/// move alone does not raise the worst triangle (undone unless the worst around them rises):
/// flips and smoothing alone could not lift those (bench/README.md, "2D:
/// edge splits and contractions", "2D: free vertices onto sides and interfaces"). A mesh the
/// first rounds bring above the threshold keeps its vertices and triangles; otherwise the points
/// are renumbered without the removed vertices, in the order of the rest (new vertices last),
/// and the interface segments with them; a segment split at a new vertex keeps its slot for the
/// half at its first end, and the other half is appended, with the same materials.
/// Every operation is legal only if all new triangles are counterclockwise
/// under the exact `CGAL::orientation` and the smallest angle of what it touches strictly rises.
/// Interface segments and the image rectangle are never moved (only split at points on them): the
/// topology per material is the input's, the interface vertices stay on the interface polylines
/// (a vertex moved onto a segment, on that segment as it was then), and each material's area
/// changes by at most `improvement_volume_tolerance` (default 0.004) of it.
/// Named parameters: `improvement_rounds` (default 6), `improvement_threshold`,
/// `improvement_volume_tolerance`. Sequential: the output depends on the input only.
inline Triangle_mesh_2 improve_triangle_mesh_2(const Triangle_mesh_2& mesh,
                                               const parameters::Named_parameters& np = parameters::default_values())
{
  using namespace internal;
  Triangle_complex_2 C(mesh);
  std::vector<Vertex_stratum_2> strata = compute_vertex_strata_2(C);
  Vertex_smoother_2 smoother(C, strata, np.improvement_volume_tolerance_);
  const double threshold = np.improvement_threshold_;
  struct Bad { double q; std::array<std::uint32_t, 3> v; std::uint32_t t; };
  std::vector<Bad> bad;
  // Round of the last change around each vertex: a triangle whose vertices saw no change since the
  // previous round failed everything then and would fail again.
  std::vector<int> changed(C.points.size(), 0);
  std::vector<char> removed(C.points.size(), 0); // vertices contracted away
  auto mark = [&](std::uint32_t t, int round) {
    for(std::uint32_t w : C.tris[t]) changed[w] = round + 1;
  };
  // The best split of an edge of t inside one material at a new free vertex, if the worst of the
  // four new triangles is above the worst of the two it replaces: a compass search from the
  // edge's midpoint (the vertex may leave the edge: both sides are one material, so no area
  // changes). For triangles that flips and smoothing leave below the threshold, e.g. next to a
  // short interface segment between two fixed junction points.
  auto split = [&](std::uint32_t t, int round) {
    int bi = -1;
    double bq = -1;
    Triangle_complex_2::Point_2 bx;
    for(int i = 0; i < 3; ++i) {
      if(!C.flippable(t, i)) continue;
      const double before = std::min(C.quality(t), C.quality(C.across[t][i]));
      const auto& a = C.points[C.tris[t][(i + 1) % 3]];
      const auto& b = C.points[C.tris[t][(i + 2) % 3]];
      Triangle_complex_2::Point_2 x = CGAL::midpoint(a, b);
      double q = C.split_quality(t, i, x);
      const double len = std::sqrt(CGAL::squared_distance(a, b));
      for(double step = 0.25 * len; step > 1e-3 * len;) {
        bool moved = false;
        for(int d = 0; d < 4 && !moved; ++d) {
          const Triangle_complex_2::Point_2 y(x.x() + (d == 0 ? step : d == 1 ? -step : 0),
                                              x.y() + (d == 2 ? step : d == 3 ? -step : 0));
          const double qy = C.split_quality(t, i, y);
          if(qy > q) { q = qy; x = y; moved = true; }
        }
        if(!moved) step *= 0.5;
      }
      if(q > before && q > bq) { bq = q; bi = i; bx = x; }
    }
    if(bi < 0) return false;
    const std::uint32_t v = C.split(t, bi, bx);
    smoother.add_vertex();
    Vertex_stratum_2 st;
    st.kind = Move_kind_2::free;
    strata.push_back(st);
    changed.push_back(round + 1);
    removed.push_back(0);
    for(std::uint32_t n : C.star[v]) mark(n, round);
    return true;
  };
  // The best contraction of a free vertex of t onto a neighbour, if the worst triangle left is
  // above the worst of the vertex's star: a wedge at a fixed junction held by more triangles than
  // its angle allows (two of 17 degrees in a wedge of 34) becomes fewer, wider ones.
  auto contracted = [&](std::uint32_t t, int round) {
    std::uint32_t bv = Triangle_complex_2::none, bw = Triangle_complex_2::none;
    double bq = -1;
    for(std::uint32_t v : C.tris[t]) {
      if(strata[v].kind != Move_kind_2::free) continue;
      double before = std::numeric_limits<double>::infinity();
      std::vector<std::uint32_t> around;
      for(std::uint32_t s : C.star[v]) {
        before = std::min(before, C.quality(s));
        for(std::uint32_t w : C.tris[s])
          if(w != v && std::find(around.begin(), around.end(), w) == around.end()) around.push_back(w);
      }
      std::sort(around.begin(), around.end());
      for(std::uint32_t w : around) {
        const double q = C.contraction_quality(v, w);
        if(q > before && q > bq) { bq = q; bv = v; bw = w; }
      }
    }
    if(bv == Triangle_complex_2::none) return false;
    C.contract(bv, bw);
    strata[bv].kind = Move_kind_2::fixed;
    removed[bv] = 1;
    for(std::uint32_t n : C.star[bw]) mark(n, round);
    return true;
  };
  // Interface segments (the rectangle's too) as they are split, and the one on each edge.
  std::vector<std::array<std::uint32_t, 2>> segments = mesh.interface_segments;
  std::vector<std::array<std::uint32_t, 2>> segment_materials = mesh.segment_materials;
  std::unordered_map<std::uint64_t, std::uint32_t> segment_at;
  for(std::uint32_t e = 0; e < segments.size(); ++e) segment_at[Triangle_complex_2::edge_key(segments[e][0], segments[e][1])] = e;
  // The best move of a free vertex v of t onto a new point of an interface or rectangle segment
  // opposite it in its star (the triangle there goes, the one across is split), if the worst
  // triangle left is above the worst of v's star and of that one: a wedge at a fixed junction
  // whose free vertex no neighbour can take, because the vertices along the interfaces are too
  // far, gets one on an interface near the junction instead. A search of the point along the
  // segment; on a rectangle side its coordinate there stays exact (p + f (q - p) with q - p = 0).
  // With `lookahead`, where no such move alone is taken: the best one, then two sweeps of
  // smoothing over the vertices around it, kept if the worst triangle of their stars is above
  // what it was, else undone (a copy of the state; only for the few triangles nothing else lifts).
  auto snapped = [&](std::uint32_t t, int round, bool lookahead) {
    std::uint32_t bo = Triangle_complex_2::none;
    int bi = -1;
    double bq = -1;
    Triangle_complex_2::Point_2 bx;
    for(std::uint32_t v : C.tris[t]) {
      if(strata[v].kind != Move_kind_2::free) continue;
      // With lookahead the comparison is with the region's worst after smoothing, below.
      double before = std::numeric_limits<double>::infinity();
      if(!lookahead)
        for(std::uint32_t o : C.star[v]) before = std::min(before, C.quality(o));
      for(std::uint32_t o : C.star[v]) {
        const int i = int(std::find(C.tris[o].begin(), C.tris[o].end(), v) - C.tris[o].begin());
        if(C.flippable(o, i) || segment_at.count(Triangle_complex_2::edge_key(C.tris[o][(i + 1) % 3], C.tris[o][(i + 2) % 3])) == 0) continue;
        const std::uint32_t u = C.across[o][i];
        const double b = lookahead || u == Triangle_complex_2::none ? before : std::min(before, C.quality(u));
        const auto& P = C.points[C.tris[o][(i + 1) % 3]];
        const auto& Q = C.points[C.tris[o][(i + 2) % 3]];
        auto at = [&](double f) { return Triangle_complex_2::Point_2(P.x() + f * (Q.x() - P.x()), P.y() + f * (Q.y() - P.y())); };
        double f = 0, q = -1;
        for(int k = 1; k < 8; ++k) {
          const double qk = C.snap_quality(o, i, at(k / 8.0));
          if(qk > q) { q = qk; f = k / 8.0; }
        }
        if(q < 0) continue;
        for(double step = 1.0 / 16; step > 1e-3;) {
          bool moved = false;
          for(double g : {f + step, f - step})
            if(g > 0 && g < 1) {
              const double qg = C.snap_quality(o, i, at(g));
              if(qg > q) { q = qg; f = g; moved = true; break; }
            }
          if(!moved) step *= 0.5;
        }
        if((lookahead || q > b) && q > bq) { bq = q; bo = o; bi = i; bx = at(f); }
      }
    }
    if(bo == Triangle_complex_2::none) return false;
    const std::uint32_t v = C.tris[bo][bi], p = C.tris[bo][(bi + 1) % 3], q = C.tris[bo][(bi + 2) % 3];
    // With lookahead: the move, then smoothing of the vertices around, kept only if the worst
    // triangle around them is then above what it was (else everything is as before).
    std::vector<std::uint32_t> around;
    double region_before = std::numeric_limits<double>::infinity();
    auto region_worst = [&](std::uint32_t centre) {
      double w = std::numeric_limits<double>::infinity();
      for(std::uint32_t o : C.star[centre]) w = std::min(w, C.quality(o));
      for(std::uint32_t a : around)
        for(std::uint32_t o : C.star[a]) w = std::min(w, C.quality(o));
      return w;
    };
    struct Saved
    {
      Triangle_complex_2 complex;
      std::vector<Vertex_stratum_2> strata;
      std::vector<std::array<std::uint32_t, 2>> segments, segment_materials;
      std::unordered_map<std::uint64_t, std::uint32_t> segment_at;
      std::vector<int> changed;
      std::vector<char> removed;
      Vertex_smoother_2::Saved smoother;
    };
    std::unique_ptr<Saved> saved;
    if(lookahead) {
      for(std::uint32_t o : C.star[v])
        for(std::uint32_t w : C.tris[o])
          if(w != v) around.push_back(w);
      if(C.across[bo][bi] != Triangle_complex_2::none)
        for(std::uint32_t w : C.tris[C.across[bo][bi]]) around.push_back(w);
      std::sort(around.begin(), around.end());
      around.erase(std::unique(around.begin(), around.end()), around.end());
      region_before = region_worst(v);
      saved.reset(new Saved{C, strata, segments, segment_materials, segment_at, changed, removed, smoother.save()});
    }
    const bool boundary = C.across[bo][bi] == Triangle_complex_2::none;
    const std::uint32_t e = segment_at.at(Triangle_complex_2::edge_key(p, q));
    const std::uint32_t n = C.snap(bo, bi, bx);
    smoother.add_vertex();
    Vertex_stratum_2 st;
    if(boundary && segment_materials[e][1] == outside_label) {
      st.kind = Move_kind_2::side;
      st.axis = C.points[p].x() == C.points[q].x() ? 0 : 1;
      st.value = C.points[p][st.axis];
    } else {
      st.kind = Move_kind_2::curve;
      st.curve_neighbors[0] = p;
      st.curve_neighbors[1] = q;
    }
    strata.push_back(st);
    for(auto [a, b] : {std::make_pair(p, q), std::make_pair(q, p)})
      if(strata[a].kind == Move_kind_2::curve)
        for(auto& w : strata[a].curve_neighbors)
          if(w == b) w = n;
    strata[v].kind = Move_kind_2::fixed;
    removed[v] = 1;
    changed.push_back(round + 1);
    removed.push_back(0);
    const std::array<std::uint32_t, 2> ends = segments[e];
    segment_at.erase(Triangle_complex_2::edge_key(p, q));
    segments[e] = {ends[0], n};
    segment_at[Triangle_complex_2::edge_key(ends[0], n)] = e;
    segment_at[Triangle_complex_2::edge_key(n, ends[1])] = std::uint32_t(segments.size());
    segments.push_back({n, ends[1]});
    segment_materials.push_back(segment_materials[e]);
    if(lookahead) {
      for(int pass = 0; pass < 2; ++pass) {
        smoother.smooth(n);
        for(std::uint32_t a : around) smoother.smooth(a);
      }
      if(!(region_worst(n) > region_before)) {
        C = std::move(saved->complex);
        strata = std::move(saved->strata);
        segments = std::move(saved->segments);
        segment_materials = std::move(saved->segment_materials);
        segment_at = std::move(saved->segment_at);
        changed = std::move(saved->changed);
        removed = std::move(saved->removed);
        smoother.restore(std::move(saved->smoother));
        return false;
      }
      for(std::uint32_t a : around)
        for(std::uint32_t o : C.star[a]) mark(o, round);
    }
    for(std::uint32_t o : C.star[n]) mark(o, round);
    return true;
  };
  // `refine`: contractions and splits are allowed (after the plain rounds, so that a mesh those
  // bring above the threshold keeps its vertices and triangles); `all`: every triangle below the
  // threshold is looked at, changed around or not.
  auto pass = [&](int round, bool refine, bool all) {
    bad.clear();
    for(std::uint32_t t = 0; t < C.tris.size(); ++t) {
      if(C.is_dead(t)) continue;
      const auto& T = C.tris[t];
      if(!all && changed[T[0]] < round && changed[T[1]] < round && changed[T[2]] < round) continue;
      const double q = C.quality(t);
      if(q >= threshold) continue;
      Bad b{q, T, t};
      std::sort(b.v.begin(), b.v.end());
      bad.push_back(b);
    }
    std::sort(bad.begin(), bad.end(), [](const Bad& a, const Bad& b) { return a.q != b.q ? a.q < b.q : a.v < b.v; });
    std::size_t changes = 0;
    for(const Bad& b : bad) {
      // The slot may hold another triangle since a flip or a split.
      std::array<std::uint32_t, 3> now = C.tris[b.t];
      std::sort(now.begin(), now.end());
      if(now != b.v) continue;
      const double q = C.quality(b.t);
      if(q >= threshold) continue;
      // The best flip across one of its edges, if it raises the worst of the two triangles (which is
      // at most q: above q is above it).
      int bi = -1;
      double bq = q;
      for(int i = 0; i < 3; ++i) {
        if(!C.flippable(b.t, i)) continue;
        const double after = C.flipped_quality(b.t, i);
        if(after > bq) { bq = after; bi = i; }
      }
      if(bi >= 0) {
        const std::uint32_t u = C.across[b.t][bi];
        C.flip(b.t, bi);
        mark(b.t, round);
        mark(u, round);
        ++changes;
        continue;
      }
      for(std::uint32_t v : b.v)
        if(smoother.smooth(v)) {
          ++changes;
          for(std::uint32_t t : C.star[v]) mark(t, round);
        }
      if(refine && !C.is_dead(b.t) && C.quality(b.t) < threshold && (contracted(b.t, round) || split(b.t, round) || snapped(b.t, round, false) || snapped(b.t, round, true))) ++changes;
    }
    return changes;
  };
  // The refining rounds' first pass looks at every triangle: with none below the threshold it
  // changes nothing and they end there.
  const int rounds = np.improvement_rounds_;
  for(int round = 0; round < rounds; ++round)
    if(pass(round, false, round == 0) == 0) break;
  for(int round = rounds; round < 2 * rounds; ++round)
    if(pass(round, true, round == rounds) == 0) break;
  // Without the contracted vertices and their triangles, in the order of the rest.
  Triangle_mesh_2 out;
  std::vector<std::uint32_t> id(C.points.size(), Triangle_complex_2::none);
  for(std::uint32_t v = 0; v < C.points.size(); ++v)
    if(!removed[v]) {
      id[v] = std::uint32_t(out.points.size());
      out.points.push_back(C.points[v]);
    }
  for(std::uint32_t t = 0; t < C.tris.size(); ++t) {
    if(C.is_dead(t)) continue;
    out.triangles.push_back({id[C.tris[t][0]], id[C.tris[t][1]], id[C.tris[t][2]]});
    out.triangle_materials.push_back(C.material[t]);
  }
  out.interface_segments = std::move(segments);
  for(auto& e : out.interface_segments)
    for(auto& v : e) v = id[v];
  out.segment_materials = std::move(segment_materials);
  return out;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_IMPROVE_TRIANGLE_MESH_2_H
