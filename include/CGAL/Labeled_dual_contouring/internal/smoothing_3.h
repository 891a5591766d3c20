// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_SMOOTHING_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_SMOOTHING_3_H

// Optional quality improvement of Zhang & Qian 2012, section 6 (geometric-flow smoothing part
// only): vertices move, the connectivity never changes. A move is kept only when every incident
// tetrahedron stays positive under the exact `CGAL::orientation`, the worst minimum dihedral angle
// of the star does not decrease, its worst Joe-Liu parameter stays at least the mesh's initial
// worst, and the star's sum of minimum dihedral angles increases. So the mesh's worst minimum
// dihedral angle and worst Joe-Liu never drop and its mean minimum dihedral angle rises with every
// accepted move. Otherwise half the step is tried, then the vertex stays.

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

/// Smooths `mesh` in place for `iterations` Gauss-Seidel sweeps (serial, in vertex order, so the
/// result is deterministic).
///  - `fixed[v] != 0` (or `v >= fixed.size()`): never moves (grid points, edge nodes, ...).
///  - Vertices on the image box (on a box interface triangle, or on a plane of the bounding box of
///    the points), vertices where two or more material pairs meet (triple lines, corners) and
///    vertices with a non-manifold interface star never move.
///  - Interior vertices (no interface triangle, one material) move towards the average of their
///    neighbours; interface vertices of one pair move towards the average of their interface
///    neighbours projected onto the tangent plane of their interface triangles.
///  - `bounds`, when given, is per vertex {xmin, ymin, zmin, xmax, ymax, zmax}: the move is clamped
///    into it (the mesher passes the vertex's hybrid cell, which keeps every element local).
/// Acceptance: see the top of this file. Returns the number of accepted moves.
inline std::size_t smooth_tetrahedral_mesh_3(Tetrahedral_mesh_3& mesh, int iterations, const std::vector<char>& fixed,
                                             const std::vector<std::array<double, 6>>* bounds = nullptr)
{
  typedef Tetrahedral_mesh_3::Point_3 Point_3;
  const std::size_t nv = mesh.points.size(), nt = mesh.tetrahedra.size();
  if(iterations <= 0 || nv == 0 || nt == 0) return 0;

  // Vertex -> tets (CSR).
  std::vector<std::size_t> tb(nv + 1, 0);
  for(const auto& T : mesh.tetrahedra)
    for(int i = 0; i < 4; ++i) ++tb[T[i] + 1];
  for(std::size_t v = 0; v < nv; ++v) tb[v + 1] += tb[v];
  std::vector<std::uint32_t> tl(tb[nv]);
  {
    std::vector<std::size_t> fill(tb.begin(), tb.end() - 1);
    for(std::size_t t = 0; t < nt; ++t)
      for(int i = 0; i < 4; ++i) tl[fill[mesh.tetrahedra[t][i]]++] = std::uint32_t(t);
  }
  // Vertex -> interface triangles (CSR).
  const std::size_t nf = mesh.interface_triangles.size();
  std::vector<std::size_t> fb(nv + 1, 0);
  for(const auto& F : mesh.interface_triangles)
    for(int i = 0; i < 3; ++i) ++fb[F[i] + 1];
  for(std::size_t v = 0; v < nv; ++v) fb[v + 1] += fb[v];
  std::vector<std::uint32_t> fl(fb[nv]);
  {
    std::vector<std::size_t> fill(fb.begin(), fb.end() - 1);
    for(std::size_t f = 0; f < nf; ++f)
      for(int i = 0; i < 3; ++i) fl[fill[mesh.interface_triangles[f][i]]++] = std::uint32_t(f);
  }

  // Bounding box of the points: the image box.
  double bmin[3], bmax[3];
  for(int d = 0; d < 3; ++d) { bmin[d] = std::numeric_limits<double>::infinity(); bmax[d] = -bmin[d]; }
  for(const Point_3& p : mesh.points)
    for(int d = 0; d < 3; ++d) {
      bmin[d] = std::min(bmin[d], p[d]);
      bmax[d] = std::max(bmax[d], p[d]);
    }

  // Classification: 0 fixed, 1 interior, 2 interface (one pair, manifold star).
  std::vector<std::uint8_t> kind(nv, 0);
  for(std::size_t v = 0; v < nv; ++v) {
    if(v < fixed.size() ? fixed[v] != 0 : true) continue;
    if(tb[v] == tb[v + 1]) continue;
    const Point_3& p = mesh.points[v];
    bool on_box = false;
    for(int d = 0; d < 3; ++d) on_box |= (p[d] == bmin[d] || p[d] == bmax[d]);
    if(on_box) continue;
    if(fb[v] == fb[v + 1]) {
      const std::uint32_t m = mesh.tetrahedron_materials[tl[tb[v]]];
      bool one = true;
      for(std::size_t i = tb[v]; i < tb[v + 1]; ++i) one &= (mesh.tetrahedron_materials[tl[i]] == m);
      if(one) kind[v] = 1;
      continue;
    }
    const auto pair0 = mesh.triangle_materials[fl[fb[v]]];
    bool ok = true;
    std::map<std::uint32_t, int> edge_count; // other vertex of an interface edge at v -> triangles
    for(std::size_t i = fb[v]; i < fb[v + 1] && ok; ++i) {
      const auto& pr = mesh.triangle_materials[fl[i]];
      if(pr[0] != pair0[0] || pr[1] != pair0[1] || pr[1] == outside_label || pr[0] == outside_label) ok = false;
      for(std::uint32_t w : mesh.interface_triangles[fl[i]])
        if(w != v) ++edge_count[w];
    }
    for(const auto& e : edge_count) ok &= (e.second == 2);
    if(ok) kind[v] = 2;
  }

  // Quality of a star: worst min dihedral angle, worst Joe-Liu, sum of min dihedral angles.
  struct Star_quality { double dihedral, joe_liu, sum; };
  auto star_quality = [&](std::size_t v) {
    Star_quality q{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0.0};
    for(std::size_t i = tb[v]; i < tb[v + 1]; ++i) {
      const auto& T = mesh.tetrahedra[tl[i]];
      const Tetrahedron_quality t = tetrahedron_quality(mesh.points[T[0]], mesh.points[T[1]], mesh.points[T[2]], mesh.points[T[3]]);
      q.dihedral = std::min(q.dihedral, t.min_dihedral);
      q.joe_liu = std::min(q.joe_liu, t.joe_liu);
      q.sum += t.min_dihedral;
    }
    return q;
  };
  auto star_positive = [&](std::size_t v) {
    for(std::size_t i = tb[v]; i < tb[v + 1]; ++i) {
      const auto& T = mesh.tetrahedra[tl[i]];
      if(CGAL::orientation(mesh.points[T[0]], mesh.points[T[1]], mesh.points[T[2]], mesh.points[T[3]]) != CGAL::POSITIVE)
        return false;
    }
    return true;
  };

  double worst_joe_liu = std::numeric_limits<double>::infinity();
  for(const auto& T : mesh.tetrahedra)
    worst_joe_liu = std::min(worst_joe_liu, tetrahedron_quality(mesh.points[T[0]], mesh.points[T[1]], mesh.points[T[2]], mesh.points[T[3]]).joe_liu);
  std::size_t accepted = 0;
  std::vector<std::uint32_t> nb;
  for(int it = 0; it < iterations; ++it) {
    for(std::size_t v = 0; v < nv; ++v) {
      if(kind[v] == 0) continue;
      const Point_3 x = mesh.points[v];
      double tgt[3] = {0, 0, 0};
      nb.clear();
      if(kind[v] == 1) {
        for(std::size_t i = tb[v]; i < tb[v + 1]; ++i)
          for(std::uint32_t w : mesh.tetrahedra[tl[i]])
            if(w != v) nb.push_back(w);
      } else {
        for(std::size_t i = fb[v]; i < fb[v + 1]; ++i)
          for(std::uint32_t w : mesh.interface_triangles[fl[i]])
            if(w != v) nb.push_back(w);
      }
      std::sort(nb.begin(), nb.end());
      nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
      if(nb.empty()) continue;
      for(std::uint32_t w : nb)
        for(int d = 0; d < 3; ++d) tgt[d] += mesh.points[w][d];
      double step[3];
      for(int d = 0; d < 3; ++d) step[d] = tgt[d] / double(nb.size()) - x[d];
      if(kind[v] == 2) {
        // Tangent plane: area-weighted normal of the incident interface triangles (all of one
        // pair, so consistently oriented).
        Q_3 n = {0, 0, 0};
        for(std::size_t i = fb[v]; i < fb[v + 1]; ++i) {
          const auto& F = mesh.interface_triangles[fl[i]];
          const Point_3 &a = mesh.points[F[0]], &b = mesh.points[F[1]], &c = mesh.points[F[2]];
          const Q_3 c3 = q_cross_3({b.x() - a.x(), b.y() - a.y(), b.z() - a.z()}, {c.x() - a.x(), c.y() - a.y(), c.z() - a.z()});
          for(int d = 0; d < 3; ++d) n[d] += c3[d];
        }
        const double l = q_norm_3(n);
        if(!(l > 0)) continue;
        for(double& c : n) c /= l;
        const double s = step[0] * n[0] + step[1] * n[1] + step[2] * n[2];
        for(int d = 0; d < 3; ++d) step[d] -= s * n[d];
      }
      const Star_quality before = star_quality(v);
      bool done = false;
      for(int h = 0; h < 2 && !done; ++h) {
        const double f = h == 0 ? 1.0 : 0.5;
        double y[3];
        for(int d = 0; d < 3; ++d) {
          y[d] = x[d] + f * step[d];
          if(bounds) y[d] = std::min(std::max(y[d], (*bounds)[v][d]), (*bounds)[v][d + 3]);
        }
        if(y[0] == x.x() && y[1] == x.y() && y[2] == x.z()) break;
        mesh.points[v] = Point_3(y[0], y[1], y[2]);
        bool good = star_positive(v);
        if(good) {
          const Star_quality after = star_quality(v);
          // The star's worst Joe-Liu may drop, but never below the mesh's initial worst.
          good = after.dihedral >= before.dihedral && after.joe_liu >= worst_joe_liu && after.sum > before.sum;
        }
        if(good) { done = true; ++accepted; }
        else mesh.points[v] = x;
      }
    }
  }
  return accepted;
}

// The mesher's smoothing stage: only minimizers and centres (vertices [first, end)) move, each
// within its hybrid cell, so every element stays local; grid points and edge nodes are fixed,
// box and triple-line vertices are fixed by the smoother itself.
inline std::size_t smooth_within_cells_3(Tetrahedral_mesh_3& mesh, const Octree_3& tree, std::size_t first,
                                         std::size_t end, int iterations)
{
  std::vector<char> fixed(mesh.points.size(), 1);
  std::vector<std::array<double, 6>> bounds(mesh.points.size());
  for(std::size_t v = first; v < end; ++v) {
    fixed[v] = 0;
    for(int a = 0; a < 3; ++a) {
      const double x = mesh.points[v][a];
      std::size_t lo = 0, hi = tree.ext_points(a) - 1; // largest coord <= x, smallest >= x
      if(!(tree.coord(a, lo) <= x) || !(x <= tree.coord(a, hi))) { fixed[v] = 1; break; }
      std::size_t b = lo, e = hi;
      while(e - b > 1) {
        const std::size_t m = (b + e) / 2;
        if(tree.coord(a, m) <= x) b = m; else e = m;
      }
      lo = b; hi = e;
      if(tree.coord(a, hi) <= x) lo = hi;
      if(x <= tree.coord(a, lo)) hi = lo;
      bounds[v][a] = tree.coord(a, lo);
      bounds[v][a + 3] = tree.coord(a, hi);
    }
  }
  return smooth_tetrahedral_mesh_3(mesh, iterations, fixed, &bounds);
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
