// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_HYBRID_CELLS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_HYBRID_CELLS_3_H

#include <CGAL/Labeled_dual_contouring/internal/ambiguity_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>

#include <cstddef>
#include <cstdint>
#include <functional>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Pieces of a hybrid cell (algorithm.md section 3):
//  - single_piece: one cube or one collapsed pad cell;
//  - split_image: 12 tetrahedra, piece 2 * f + t, face f = 2 * axis + side, t the face triangle;
//  - split_pad: a face-pad cell whose image face is split, piece t per face triangle.
// Face triangles for diagonal d: d = 0: T0 = {c0,c1,c2}, T1 = {c0,c2,c3};
//                                d = 1: T0 = {c0,c1,c3}, T1 = {c1,c2,c3}.
inline const int* face_triangle_3(int d, int t)
{
  static const int tri[2][2][3] = {{{0, 1, 2}, {0, 2, 3}}, {{0, 1, 3}, {1, 2, 3}}};
  return tri[d][t];
}

// Triangle holding the face edge c_k - c_{k+1}.
inline int triangle_of_face_edge_3(int d, int k)
{
  static const int t[2][4] = {{0, 0, 1, 1}, {0, 1, 1, 0}};
  return t[d][k];
}

// Cyclic index of the face edge along u (along_u) or along v, at the other coordinate `other`.
inline int face_edge_index_3(bool along_u, int other)
{
  return along_u ? (other == 0 ? 0 : 2) : (other == 0 ? 3 : 1);
}

inline int cyclic_corner_3(int cu, int cv)
{
  static const int k[2][2] = {{0, 3}, {1, 2}}; // [cu][cv]
  return k[cu][cv];
}

inline bool corner_on_diagonal_3(int d, int k) { return (k & 1) == d; }
// The one triangle holding corner k when it is not on the diagonal.
inline int triangle_of_corner_3(int d, int k)
{
  static const int t[2][4] = {{-1, 0, -1, 1}, {0, -1, 1, -1}};
  return t[d][k];
}

// Labels, diagonal and split status of the faces of the hybrid complex, on an Octree_3.
class Hybrid_complex_3
{
public:
  explicit Hybrid_complex_3(const Octree_3& t) : t_(t) {}

  // Labels of the 8 corners of cell (I,J,K), corner x + 2y + 4z.
  void cell_labels(std::size_t I, std::size_t J, std::size_t K, std::uint32_t out[8]) const
  {
    const std::size_t p = t_.point_index(I, J, K);
    const std::size_t sy = t_.point_stride(1), sz = t_.point_stride(2);
    const std::uint32_t* l = t_.labels();
    out[0] = l[p]; out[1] = l[p + 1]; out[2] = l[p + sy]; out[3] = l[p + sy + 1];
    out[4] = l[p + sz]; out[5] = l[p + sz + 1]; out[6] = l[p + sz + sy]; out[7] = l[p + sz + sy + 1];
  }

  // Extended point index of corner `corner` of the cell whose lowest point is p.
  std::size_t corner_point(std::size_t p, int corner) const
  {
    return p + ((corner & 1) ? 1 : 0) + ((corner & 2) ? t_.point_stride(1) : 0)
             + ((corner & 4) ? t_.point_stride(2) : 0);
  }

  // Point index of cyclic corner k of the face with normal a whose lowest point is p.
  std::size_t face_point(std::size_t p, int a, int k) const
  {
    int u, v;
    face_axes_3(a, u, v);
    static const int cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    return p + (cu[k] ? t_.point_stride(u) : 0) + (cv[k] ? t_.point_stride(v) : 0);
  }

  int diagonal_of_face(std::size_t p, int a) const
  {
    const std::uint32_t* l = t_.labels();
    return face_diagonal_3(l[face_point(p, a, 0)], l[face_point(p, a, 1)], l[face_point(p, a, 2)],
                         l[face_point(p, a, 3)]);
  }

private:
  const Octree_3& t_;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
