// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VERTEX_STRATA_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VERTEX_STRATA_3_H

// The seven vertex groups of Zhang & Qian 2012, section 6, computed from the labels of the cells
// around each vertex (the background and the box count as labels, see tds_conversion_3.h) and from
// the box planes the vertex lies on exactly. A group fixes how the vertex may move:
//   1 box corner: fixed            2 box edge: along the edge (2b, where grains meet: fixed)
//   3 box face: in the plane (3b on a curve between two grains on the face: along it; 3a: fixed)
//   4 material interior: free      5 interface sheet between two labels: tangentially
//   6 junction curve: along it     7 junction point: fixed
// Anything the rules do not recognise as a manifold piece of its stratum is fixed. Junction
// points (7, and 2b and 3a on the box) are of kind `point`: fixed unless the improvement is given
// an interface distance, within which they may then move (see smoothing_3.h).

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

enum class Move_kind_3 : std::uint8_t { fixed, free, plane, line, surface, curve, point };

struct Vertex_stratum_3
{
  std::uint8_t group = 0;              ///< the paper's group, 1..7 (0: not in any tetrahedron)
  Move_kind_3 kind = Move_kind_3::fixed;
  std::int8_t axis = -1;               ///< plane: its normal axis; line: the free axis
  std::int8_t plane_axis[2] = {-1, -1}; ///< box planes the vertex stays on exactly
  double plane_value[2] = {0, 0};
  std::uint32_t pair[2] = {0, 0};      ///< surface: the two labels; curve: unused
  std::uint32_t curve_neighbors[2] = {0, 0}; ///< curve: its two neighbours along the curve
};

struct Box_planes_3
{
  double lo[3], hi[3];
  bool known = false;
};

/// The box: bounding box of the vertices of faces against `outside_label`.
inline Box_planes_3 improvement_box_3(const Improvement_complex_3& C)
{
  Box_planes_3 B;
  for(int d = 0; d < 3; ++d) { B.lo[d] = std::numeric_limits<double>::infinity(); B.hi[d] = -B.lo[d]; }
  for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) {
    if(!it->has_vertex(C.infinite) || it->info() != outside_label) continue;
    for(int k = 0; k < 4; ++k) {
      if(it->vertex(k) == C.infinite) continue;
      const auto& p = it->vertex(k)->point();
      for(int d = 0; d < 3; ++d) { B.lo[d] = std::min(B.lo[d], p[d]); B.hi[d] = std::max(B.hi[d], p[d]); }
      B.known = true;
    }
  }
  return B;
}

/// For every edge (v, w) carrying interface faces (faces between cells of different labels): how many.
template <class Cell_handle, class Vertex_handle>
void improvement_interface_edges_3(Vertex_handle v, const std::vector<Cell_handle>& star,
                                   std::map<std::uint32_t, int>& edge_faces)
{
  edge_faces.clear();
  for(Cell_handle c : star) {
    const int iv = c->index(v);
    for(int i = 0; i < 4; ++i) {
      if(i == iv) continue;
      Cell_handle n = c->neighbor(i);
      if(n->info() == c->info()) continue;
      // Count each face once: from the cell with the smaller label (labels differ).
      if(!(c->info() < n->info())) continue;
      for(int k = 0; k < 4; ++k)
        if(k != i && k != iv) ++edge_faces[c->vertex(k)->info()];
    }
  }
}

inline std::vector<Vertex_stratum_3> compute_vertex_strata_3(const Improvement_complex_3& C, const Box_planes_3& B)
{
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  const std::size_t nv = C.vertices.size();
  std::vector<Vertex_stratum_3> S(nv);
  std::vector<Cell_handle> star;
  std::map<std::uint32_t, int> edge_faces;
  for(std::size_t v = 0; v < nv; ++v) {
    Vertex_stratum_3& s = S[v];
    if(C.pinched[v]) { s.group = 7; continue; }
    const auto vh = C.vertices[v];
    star.clear();
    C.star(vh, star);
    std::vector<std::uint32_t> labels;
    bool outside = false;
    for(Cell_handle c : star) {
      if(c->info() == outside_label) outside = true;
      else labels.push_back(c->info());
    }
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    const auto& p = vh->point();
    int planes = 0;
    if(B.known)
      for(int d = 0; d < 3; ++d)
        if(p[d] == B.lo[d] || p[d] == B.hi[d]) {
          if(planes < 2) { s.plane_axis[planes] = std::int8_t(d); s.plane_value[planes] = p[d]; }
          ++planes;
        }
    improvement_interface_edges_3(vh, star, edge_faces);
    // Curve edges: more than two interface faces around them.
    std::vector<std::uint32_t> curve;
    bool manifold = true;
    for(const auto& e : edge_faces) {
      if(e.second > 2) curve.push_back(e.first);
      else if(e.second != 2) manifold = false;
    }
    if(outside != (planes > 0)) { s.group = planes >= 3 ? 1 : 7; continue; } // inconsistent: keep it
    if(planes >= 3) { s.group = 1; continue; }
    if(planes == 2) {
      s.group = 2;
      s.kind = Move_kind_3::point;
      if(labels.size() == 1) {
        s.kind = Move_kind_3::line;
        s.axis = std::int8_t(3 - s.plane_axis[0] - s.plane_axis[1]);
      }
      continue;
    }
    if(planes == 1) {
      s.group = 3;
      if(labels.size() == 1 && manifold) { s.kind = Move_kind_3::plane; s.axis = s.plane_axis[0]; }
      else if(labels.size() == 2 && curve.size() == 2) {
        s.kind = Move_kind_3::curve;
        s.curve_neighbors[0] = curve[0];
        s.curve_neighbors[1] = curve[1];
      } else if(labels.size() >= 2)
        s.kind = Move_kind_3::point;
      continue;
    }
    if(labels.size() == 1) {
      s.group = 4;
      if(edge_faces.empty()) s.kind = Move_kind_3::free;
      continue;
    }
    if(labels.size() == 2) {
      s.group = 5;
      if(manifold && curve.empty()) {
        s.kind = Move_kind_3::surface;
        s.pair[0] = labels[0];
        s.pair[1] = labels[1];
      }
      continue;
    }
    if(labels.size() == 3 && curve.size() == 2) {
      s.group = 6;
      s.kind = Move_kind_3::curve;
      s.curve_neighbors[0] = curve[0];
      s.curve_neighbors[1] = curve[1];
      continue;
    }
    s.group = 7;
    s.kind = Move_kind_3::point;
  }
  return S;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VERTEX_STRATA_3_H
