// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VERTEX_STRATA_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VERTEX_STRATA_2_H

// The 2D counterpart of the paper's vertex groups: how each vertex of a triangle mesh may move.
//   rectangle corner: fixed          rectangle side inside one material: along the side
//   material interior: free          interface curve (exactly two interface edges): along it
//   junction (three or more interface edges, an interface meeting the side) and anything that is
//   not one fan of triangles: fixed.
// An interface edge lies between two materials, or on the mesh boundary off the rectangle (against
// the unmeshed background). The rectangle is the bounding box of the points; a vertex is on a side
// when its coordinate equals the side's exactly, and keeps it exactly.

#include <CGAL/Labeled_dual_contouring/internal/improvement/triangle_complex_2.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

enum class Move_kind_2 : std::uint8_t { fixed, free, side, curve };

struct Vertex_stratum_2
{
  Move_kind_2 kind = Move_kind_2::fixed;
  int axis = -1;    ///< side: the coordinate held exactly (0: x, 1: y)
  double value = 0; ///< side: its value
  std::uint32_t curve_neighbors[2] = {0, 0};
};

inline std::vector<Vertex_stratum_2> compute_vertex_strata_2(const Triangle_complex_2& C)
{
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for(const auto& p : C.points)
    for(int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  auto on_side = [&](std::uint32_t v, int a) { return C.points[v][a] == lo[a] || C.points[v][a] == hi[a]; };
  std::vector<Vertex_stratum_2> S(C.points.size());
  struct Edge { std::uint32_t w; bool boundary, interface; };
  std::vector<Edge> edges;
  std::vector<std::uint32_t> iface;
  for(std::uint32_t v = 0; v < C.points.size(); ++v) {
    if(C.star[v].empty()) continue;
    edges.clear();
    for(std::uint32_t t : C.star[v]) {
      const int k = int(std::find(C.tris[t].begin(), C.tris[t].end(), v) - C.tris[t].begin());
      for(int o : {(k + 1) % 3, (k + 2) % 3}) {
        // The edge opposite vertex o of t joins v and the third vertex.
        const std::uint32_t w = C.tris[t][3 - k - o];
        const std::uint32_t n = C.across[t][o];
        edges.push_back({w, n == Triangle_complex_2::none, n == Triangle_complex_2::none || C.material[n] != C.material[t]});
      }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.w < b.w; });
    std::size_t distinct = 0, boundary = 0;
    iface.clear();
    for(std::size_t i = 0; i < edges.size(); ++i) {
      if(i > 0 && edges[i].w == edges[i - 1].w) continue;
      ++distinct;
      const std::uint32_t w = edges[i].w;
      if(edges[i].boundary) {
        ++boundary;
        const bool rect = (on_side(v, 0) && on_side(w, 0) && C.points[v][0] == C.points[w][0]) ||
                          (on_side(v, 1) && on_side(w, 1) && C.points[v][1] == C.points[w][1]);
        if(!rect) iface.push_back(w); // against the background
      } else if(edges[i].interface)
        iface.push_back(w);
    }
    // One fan: closed (as many edges as triangles) or open with its two boundary edges.
    const std::size_t nt = C.star[v].size();
    const bool fan = boundary == 0 ? distinct == nt : (boundary == 2 && distinct == nt + 1);
    if(!fan) continue;
    Vertex_stratum_2& s = S[v];
    const bool sx = on_side(v, 0), sy = on_side(v, 1);
    if(sx && sy) continue;
    if(sx || sy) {
      if(!iface.empty()) continue;
      s.kind = Move_kind_2::side;
      s.axis = sx ? 0 : 1;
      s.value = C.points[v][s.axis];
      continue;
    }
    if(iface.empty()) s.kind = Move_kind_2::free;
    else if(iface.size() == 2) {
      s.kind = Move_kind_2::curve;
      s.curve_neighbors[0] = iface[0];
      s.curve_neighbors[1] = iface[1];
    }
  }
  return S;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VERTEX_STRATA_2_H
