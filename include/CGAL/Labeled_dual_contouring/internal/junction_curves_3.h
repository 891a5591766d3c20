// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_JUNCTION_CURVES_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_JUNCTION_CURVES_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// The 1D skeleton of a mesh's interfaces: edges where the interface is not one smooth patch,
// chained into polylines that meet only at corners. Mesh_3 protects these curves, and a C3t3
// stores them as its curves, so that neither a refinement nor a remeshing rounds them off.
struct Junction_curves_3
{
  // Vertex ids; a closed curve repeats its first vertex at the end.
  std::vector<std::vector<std::uint32_t>> polylines;
  // Vertices where a number of curves other than two meet, or where a curve ends.
  std::vector<std::uint32_t> corners;
};

// Patch of an interface triangle: its material pair, and for triangles on the box the box face
// (0..5), since the box's faces meet at its edges and corners at an angle.
struct Patch_key_3
{
  std::uint32_t a, b;
  int box_face; // -1 off the box
  bool operator==(const Patch_key_3& o) const { return a == o.a && b == o.b && box_face == o.box_face; }
  bool operator<(const Patch_key_3& o) const
  {
    if(a != o.a) return a < o.a;
    if(b != o.b) return b < o.b;
    return box_face < o.box_face;
  }
};

inline std::vector<Patch_key_3> patch_keys_3(const Tetrahedral_mesh_3& mesh)
{
  const auto& P = mesh.points;
  std::array<double, 3> lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::max()};
  std::array<double, 3> hi{-lo[0], -lo[1], -lo[2]};
  for(const auto& p : P)
    for(int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  std::vector<Patch_key_3> keys(mesh.interface_triangles.size());
  for(std::size_t f = 0; f < keys.size(); ++f) {
    const auto& F = mesh.interface_triangles[f];
    keys[f] = {mesh.triangle_materials[f][0], mesh.triangle_materials[f][1], -1};
    if(keys[f].b != outside_label) continue;
    // The box faces are planar (the mesher puts their vertices exactly on them).
    for(int d = 0; d < 3 && keys[f].box_face < 0; ++d)
      for(int s = 0; s < 2; ++s) {
        const double x = s ? hi[d] : lo[d];
        if(P[F[0]][d] == x && P[F[1]][d] == x && P[F[2]][d] == x) { keys[f].box_face = 2 * d + s; break; }
      }
  }
  return keys;
}

// An edge of the interface is a curve edge unless exactly two triangles of one patch meet there.
inline Junction_curves_3 junction_curves_3(const Tetrahedral_mesh_3& mesh)
{
  const std::vector<Patch_key_3> keys = patch_keys_3(mesh);
  struct Edge_use { std::uint32_t u, v; std::uint32_t tri; };
  std::vector<Edge_use> uses;
  uses.reserve(3 * mesh.interface_triangles.size());
  for(std::size_t f = 0; f < mesh.interface_triangles.size(); ++f)
    for(int i = 0; i < 3; ++i) {
      std::uint32_t u = mesh.interface_triangles[f][i], v = mesh.interface_triangles[f][(i + 1) % 3];
      if(u > v) std::swap(u, v);
      uses.push_back({u, v, std::uint32_t(f)});
    }
  std::sort(uses.begin(), uses.end(), [](const Edge_use& x, const Edge_use& y) {
    return x.u != y.u ? x.u < y.u : (x.v != y.v ? x.v < y.v : x.tri < y.tri);
  });
  std::vector<std::array<std::uint32_t, 2>> edges;
  for(std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while(j < uses.size() && uses[j].u == uses[i].u && uses[j].v == uses[i].v) ++j;
    const bool smooth = (j - i == 2) && keys[uses[i].tri] == keys[uses[i + 1].tri];
    if(!smooth) edges.push_back({uses[i].u, uses[i].v});
    i = j;
  }

  // Chain the edges: a walk starts at a corner (degree != 2) and stops at the next one; what is
  // left are closed loops.
  const std::size_t nv = mesh.points.size();
  std::vector<std::uint32_t> first(nv + 1, 0);
  for(const auto& e : edges) { ++first[e[0] + 1]; ++first[e[1] + 1]; }
  for(std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<std::uint32_t> adj(first[nv]), fill(first.begin(), first.end() - 1);
  for(std::uint32_t e = 0; e < edges.size(); ++e) {
    adj[fill[edges[e][0]]++] = e;
    adj[fill[edges[e][1]]++] = e;
  }
  Junction_curves_3 J;
  std::vector<char> used(edges.size(), 0);
  auto other = [&](std::uint32_t e, std::uint32_t v) { return edges[e][0] == v ? edges[e][1] : edges[e][0]; };
  auto is_corner = [&](std::uint32_t v) { return first[v + 1] - first[v] != 2; };
  auto walk = [&](std::uint32_t start, std::uint32_t e) {
    std::vector<std::uint32_t> line{start};
    std::uint32_t v = start;
    for(;;) {
      used[e] = 1;
      v = other(e, v);
      line.push_back(v);
      if(is_corner(v) || v == start) break;
      const std::uint32_t a = adj[first[v]], b = adj[first[v] + 1];
      e = used[a] ? b : a;
      if(used[e]) break;
    }
    J.polylines.push_back(std::move(line));
  };
  for(std::uint32_t v = 0; v < nv; ++v) {
    if(first[v + 1] == first[v] || !is_corner(v)) continue;
    J.corners.push_back(v);
    for(std::uint32_t k = first[v]; k < first[v + 1]; ++k)
      if(!used[adj[k]]) walk(v, adj[k]);
  }
  for(std::uint32_t e = 0; e < edges.size(); ++e)
    if(!used[e]) walk(edges[e][0], e);
  return J;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_JUNCTION_CURVES_3_H
