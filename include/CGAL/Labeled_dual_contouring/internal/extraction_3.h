// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_EXTRACTION_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_EXTRACTION_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

constexpr std::uint32_t no_vertex_3 = 0xffffffffu;

// A positive tetrahedron this flat (6 V / l_max^3, 0.7 for the regular one; at safe positions the
// mesher's tets stay far above) is treated as a sliver by the repair loop.
constexpr double sliver_ratio_3 = 1e-2;

template <class P>
bool is_sliver_3(const P& a, const P& b, const P& c, const P& d)
{
  const double u[3] = {b.x() - a.x(), b.y() - a.y(), b.z() - a.z()};
  const double v[3] = {c.x() - a.x(), c.y() - a.y(), c.z() - a.z()};
  const double w[3] = {d.x() - a.x(), d.y() - a.y(), d.z() - a.z()};
  const double vol6 = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
  auto l2 = [](const double* x, const double* y) {
    const double e0 = x[0] - y[0], e1 = x[1] - y[1], e2 = x[2] - y[2];
    return e0 * e0 + e1 * e1 + e2 * e2;
  };
  const double z[3] = {0, 0, 0};
  double m = std::max(std::max(l2(u, z), l2(v, z)), std::max(l2(w, z), l2(u, v)));
  m = std::max(m, std::max(l2(u, w), l2(v, w)));
  return vol6 < sliver_ratio_3 * m * std::sqrt(m);
}

// Where the tets and triangles of a walk go: counted only (mesh == nullptr), or written at the
// positions tet / tri of the final arrays, so that each z-layer writes its own range.
struct Edge_sink_3
{
  Tetrahedral_mesh_3* mesh = nullptr;
  std::size_t tet = 0, tri = 0;
  std::uint32_t node = 0;
};

// Rings of pieces around the edges of the hybrid complex (algorithm.md section 5), ordered so that
// orient(p, q, m_i, m_{i+1}) > 0 for the edge p -> q: counterclockwise around q - p.
// Rings are built from the combinatorics only (which sector a piece lies in), never by sorting
// angles, so that they are exact and do not depend on where the minimizers are.
class Rings_3
{
public:
  explicit Rings_3(const Octree_3& t) : t_(t), h_(t) {}

  // Ring around the grid edge from point (I,J,K) along axis a. Returns its size (4..8).
  int grid_edge_ring(const std::size_t P[3], int a, std::uint32_t* ring) const
  {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    static const int db[4] = {0, 1, 1, 0}, dc[4] = {0, 0, 1, 1};
    int n = 0;
    for(int q = 0; q < 4; ++q) {
      std::size_t C[3] = {P[0], P[1], P[2]};
      C[b] -= db[q];
      C[c] -= dc[q];
      const std::size_t cid = t_.cell_index(C[0], C[1], C[2]);
      const std::uint32_t first = t_.first_piece[cid];
      const std::uint8_t kind = t_.kind[cid];
      if(kind == Octree_3::single_piece) { ring[n++] = first; continue; }
      const std::size_t cp = t_.point_index(C[0], C[1], C[2]);
      if(kind == Octree_3::split_image) {
        int local[2];
        split_pieces_around_grid_edge(P, a, q, local);
        ring[n++] = first + local[0];
        ring[n++] = first + local[1];
        continue;
      }
      // split_pad: exactly one padded axis.
      int pa = 0;
      while(!t_.cell_padded(pa, C[pa])) ++pa;
      if(pa == b) { ring[n++] = first + face_triangle_holding_edge(cp, b, db[q], a, dc[q]); continue; }
      if(pa == c) { ring[n++] = first + face_triangle_holding_edge(cp, c, dc[q], a, db[q]); continue; }
      // A pad edge: triangles of the image face (normal a) holding the image corner of the edge.
      const int side = (C[a] == 0) ? 1 : 0;
      const std::size_t base = cp + (side ? t_.point_stride(a) : 0);
      int u, v;
      face_axes_3(a, u, v);
      int loc[3] = {0, 0, 0};
      loc[b] = db[q];
      loc[c] = dc[q];
      const int k = cyclic_corner_3(loc[u], loc[v]);
      const int d = h_.diagonal_of_face(base, a);
      if(corner_on_diagonal_3(d, k)) {
        const int x = (db[q] == dc[q]) ? b : c;
        const int tf = triangle_of_face_edge_3(d, face_edge_index_3(x == u, x == u ? loc[v] : loc[u]));
        ring[n++] = first + tf;
        ring[n++] = first + (1 - tf);
      } else
        ring[n++] = first + triangle_of_corner_3(d, k);
    }
    return n;
  }

  // The two pieces (local indices, in ring order) of the split image cell at position q of the
  // ring around the grid edge from P along a (the cell P - ring offsets, as in grid_edge_ring).
  void split_pieces_around_grid_edge(const std::size_t P[3], int a, int q, int local[2]) const
  {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    static const int db[4] = {0, 1, 1, 0}, dc[4] = {0, 0, 1, 1};
    std::size_t C[3] = {P[0], P[1], P[2]};
    C[b] -= db[q];
    C[c] -= dc[q];
    const std::size_t cp = t_.point_index(C[0], C[1], C[2]);
    const int t_c = face_triangle_holding_edge(cp, c, dc[q], a, db[q]);
    const int t_b = face_triangle_holding_edge(cp, b, db[q], a, dc[q]);
    const int pc = 2 * (2 * c + dc[q]) + t_c, pb = 2 * (2 * b + db[q]) + t_b;
    local[0] = db[q] == dc[q] ? pc : pb;
    local[1] = db[q] == dc[q] ? pb : pc;
  }

  // Ring around the diagonal of face (normal a, side s) of split cell C, and its ends, as the
  // cells of the pieces and their local indices (a single-piece cell: 0; the extraction maps a
  // cell of a coarse leaf to the leaf's piece).
  int diagonal_ring_local(const std::size_t C[3], int a, int s, std::size_t* cell, int* local, std::size_t& p,
                          std::size_t& q) const
  {
    std::size_t lo[3] = {C[0], C[1], C[2]}, hi[3] = {C[0], C[1], C[2]};
    if(s == 1) ++hi[a]; else --lo[a];
    const std::size_t base = t_.point_index(C[0], C[1], C[2]) + (s ? t_.point_stride(a) : 0);
    const int d = h_.diagonal_of_face(base, a);
    p = h_.face_point(base, a, d == 0 ? 0 : 1);
    q = h_.face_point(base, a, d == 0 ? 2 : 3);
    const int plus = d ^ (a == 1 ? 1 : 0), minus = 1 - plus;
    int n = 0;
    const std::size_t hid = t_.cell_index(hi[0], hi[1], hi[2]), lid = t_.cell_index(lo[0], lo[1], lo[2]);
    auto put = [&](std::size_t c, int l) { cell[n] = c; local[n++] = l; };
    switch(t_.kind[hid]) {
    case Octree_3::split_image: put(hid, 2 * (2 * a) + minus); put(hid, 2 * (2 * a) + plus); break;
    case Octree_3::split_pad: put(hid, minus); put(hid, plus); break;
    default: put(hid, 0);
    }
    switch(t_.kind[lid]) {
    case Octree_3::split_image: put(lid, 2 * (2 * a + 1) + plus); put(lid, 2 * (2 * a + 1) + minus); break;
    case Octree_3::split_pad: put(lid, plus); put(lid, minus); break;
    default: put(lid, 0);
    }
    return n;
  }

  // Ring around the internal edge centre -> corner `ci` of split cell C (3..6 tets).
  int internal_ring(const std::size_t C[3], int ci, std::uint32_t* ring) const
  {
    const std::size_t cid = t_.cell_index(C[0], C[1], C[2]);
    const std::uint32_t first = t_.first_piece[cid];
    const std::size_t cp = t_.point_index(C[0], C[1], C[2]);
    const int loc[3] = {ci & 1, (ci >> 1) & 1, (ci >> 2) & 1};
    const int zeros = 3 - loc[0] - loc[1] - loc[2];
    const bool even = (zeros % 2) == 0;
    const int order[3] = {0, even ? 1 : 2, even ? 2 : 1};
    int n = 0;
    for(int i = 0; i < 3; ++i) {
      const int a = order[i];
      const int side = loc[a];
      const std::size_t base = cp + (side ? t_.point_stride(a) : 0);
      int u, v;
      face_axes_3(a, u, v);
      const int k = cyclic_corner_3(loc[u], loc[v]);
      const int d = h_.diagonal_of_face(base, a);
      const std::uint32_t fb = first + 2 * (2 * a + side);
      if(corner_on_diagonal_3(d, k)) {
        const int x = even ? (a + 1) % 3 : (a + 2) % 3;
        const int tf = triangle_of_face_edge_3(d, face_edge_index_3(x == u, x == u ? loc[v] : loc[u]));
        ring[n++] = fb + tf;
        ring[n++] = fb + (1 - tf);
      } else
        ring[n++] = fb + triangle_of_corner_3(d, k);
    }
    return n;
  }

private:
  // Triangle of the face (normal n, side s) of the cell with lowest point cp that holds the face
  // edge along axis `along`, at local coordinate `other` of the face's remaining axis.
  int face_triangle_holding_edge(std::size_t cp, int n, int s, int along, int other) const
  {
    const std::size_t base = cp + (s ? t_.point_stride(n) : 0);
    int u, v;
    face_axes_3(n, u, v);
    return triangle_of_face_edge_3(h_.diagonal_of_face(base, n), face_edge_index_3(along == u, other));
  }

  const Octree_3& t_;
  Hybrid_complex_3 h_;
};

// Writes the tets and interface triangles of one edge (algorithm.md section 5).
// lp, lq: labels of the ends; vp, vq their vertex ids (no_vertex_3 when unmeshed); `node` the edge
// node's vertex id (used only when lp != lq); ring: vertex ids of the ring's minimizers.
inline void emit_edge_3(Edge_sink_3& out, std::uint32_t lp, std::uint32_t vp, std::uint32_t lq, std::uint32_t vq,
                        const std::uint32_t* ring, int k, std::uint32_t node, bool mesh_background)
{
  const bool mp = is_meshed_label_3(lp, mesh_background), mq = is_meshed_label_3(lq, mesh_background);
  if(!out.mesh) {
    if(lp == lq) out.tet += std::size_t(k);
    else {
      out.tet += std::size_t(k) * (std::size_t(mp) + std::size_t(mq));
      out.tri += std::size_t(k);
    }
    return;
  }
  auto* T = out.mesh->tetrahedra.data();
  auto* TM = out.mesh->tetrahedron_materials.data();
  if(lp == lq) {
    for(int i = 0; i < k; ++i) {
      T[out.tet] = {vp, vq, ring[i], ring[i + 1 == k ? 0 : i + 1]};
      TM[out.tet++] = lp;
    }
    return;
  }
  if(mp)
    for(int i = 0; i < k; ++i) {
      T[out.tet] = {vp, node, ring[i], ring[i + 1 == k ? 0 : i + 1]};
      TM[out.tet++] = lp;
    }
  if(mq)
    for(int i = 0; i < k; ++i) {
      T[out.tet] = {vq, node, ring[i + 1 == k ? 0 : i + 1], ring[i]};
      TM[out.tet++] = lq;
    }
  // The first material of a pair is the meshed one, or the lower of two meshed ones; the
  // triangle's normal points from it to the other.
  const bool p_first = mp && (!mq || lp < lq);
  auto* F = out.mesh->interface_triangles.data();
  auto* FM = out.mesh->triangle_materials.data();
  const std::array<std::uint32_t, 2> pair = p_first ? std::array<std::uint32_t, 2>{lp, lq} : std::array<std::uint32_t, 2>{lq, lp};
  for(int i = 0; i < k; ++i) {
    const std::uint32_t r0 = ring[i], r1 = ring[i + 1 == k ? 0 : i + 1];
    F[out.tri] = p_first ? std::array<std::uint32_t, 3>{node, r0, r1} : std::array<std::uint32_t, 3>{node, r1, r0};
    FM[out.tri++] = pair;
  }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
