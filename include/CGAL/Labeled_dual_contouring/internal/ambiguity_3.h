// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_AMBIGUITY_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_AMBIGUITY_3_H

#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>

#include <array>
#include <cstdint>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Cube corners are numbered x + 2y + 4z. A face with normal a at side s has (u, v) = the other two
// axes, u < v, and cyclic corners c0=(0,0), c1=(1,0), c2=(1,1), c3=(0,1) in (u, v).
inline void face_axes_3(int a, int& u, int& v)
{
  u = (a == 0) ? 1 : 0;
  v = (a == 2) ? 1 : 2;
}

inline int face_corner_3(int a, int s, int k)
{
  int u, v;
  face_axes_3(a, u, v);
  static const int cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
  return (s << a) | (cu[k] << u) | (cv[k] << v);
}

// True when the corners in `mask` form a connected subgraph of the cube's edge graph
// (the empty set counts as connected). A table, since the collapsing rule asks this per material.
inline const std::array<bool, 256>& cube_connected_table_3()
{
  static const std::array<bool, 256> table = [] {
    std::array<bool, 256> t{};
    for(int m = 0; m < 256; ++m) {
      if(m == 0) { t[m] = true; continue; }
      int first = 0;
      while(!((m >> first) & 1)) ++first;
      int reached = 1 << first, frontier = reached;
      while(frontier) {
        int next = 0;
        for(int c = 0; c < 8; ++c)
          if((frontier >> c) & 1)
            for(int a = 0; a < 3; ++a) {
              const int n = c ^ (1 << a);
              if(((m >> n) & 1) && !((reached >> n) & 1)) next |= 1 << n;
            }
        reached |= next;
        frontier = next;
      }
      t[m] = (reached == m);
    }
    return t;
  }();
  return table;
}

// A face whose material m sits exactly on one diagonal (2D cases 2-2 and 3-2 of the paper).
inline bool face_has_diagonal_pattern_3(std::uint32_t l0, std::uint32_t l1, std::uint32_t l2, std::uint32_t l3)
{
  return (l0 == l2 && l1 != l0 && l3 != l0) || (l1 == l3 && l0 != l1 && l2 != l1);
}

// The face diagonal rule of algorithm.md section 2: 0 is c0-c2, 1 is c1-c3.
inline int face_diagonal_3(std::uint32_t l0, std::uint32_t l1, std::uint32_t l2, std::uint32_t l3)
{
  const std::uint32_t l[4] = {l0, l1, l2, l3};
  const std::uint32_t L = majority_label_3(l, 4);
  if(l0 == L && l2 == L) return 0;
  if(l1 == L && l3 == L) return 1;
  return 0;
}

enum class Cell_ambiguity : std::uint8_t { none = 0, face = 1, body = 2 };

// Collapsing rule, looked at only for the materials present in the cell.
inline Cell_ambiguity classify_cell_3(const std::uint32_t c[8])
{
  const auto& connected = cube_connected_table_3();
  bool ambiguous = false;
  unsigned done = 0;
  for(int i = 0; i < 8 && !ambiguous; ++i) {
    if((done >> i) & 1) continue;
    unsigned mask = 0;
    for(int j = i; j < 8; ++j) mask |= unsigned(c[j] == c[i]) << j;
    done |= mask;
    if(mask == 255) return Cell_ambiguity::none;
    if(!connected[mask] || !connected[~mask & 255u]) ambiguous = true;
  }
  if(!ambiguous) return Cell_ambiguity::none;
  for(int a = 0; a < 3; ++a)
    for(int s = 0; s < 2; ++s)
      if(face_has_diagonal_pattern_3(c[face_corner_3(a, s, 0)], c[face_corner_3(a, s, 1)],
                                   c[face_corner_3(a, s, 2)], c[face_corner_3(a, s, 3)]))
        return Cell_ambiguity::face;
  return Cell_ambiguity::body;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
