// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_HYBRID_CELLS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_HYBRID_CELLS_3_H

#include <CGAL/Labeled_dual_contouring/internal/ambiguity_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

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

// Ambiguous cells (by their corner labels, ambiguity_3.h) and the cells that split with them.
struct Split_cell_counts_3
{
  std::size_t ambiguous_face = 0, ambiguous_body = 0, split_pad = 0;
};

// Sets tree.kind for every cell: an ambiguous image cell is split_image (12 tetrahedra); a
// face-pad cell is split_pad (two pieces) when the face it shares with the image is split, so
// that both cells of every face take the same decision. `loop` runs over the z-layers of cells.
template <class Loop>
Split_cell_counts_3 mark_split_cells_3(Octree_3& tree, const Hybrid_complex_3& hyb, const Loop& loop)
{
  const std::size_t ncx = tree.ext_cells(0), ncy = tree.ext_cells(1), ncz = tree.ext_cells(2);
  tree.kind.assign(tree.number_of_cells(), Octree_3::single_piece);
  std::vector<std::size_t> face_amb(ncz, 0), body_amb(ncz, 0), pad_split(ncz, 0);
  loop(0, ncz, [&](std::size_t K) {
    if(tree.cell_padded(2, K)) return;
    std::uint32_t c[8];
    for(std::size_t J = 1; J + 1 < ncy; ++J)
      for(std::size_t I = 1; I + 1 < ncx; ++I) {
        hyb.cell_labels(I, J, K, c);
        const Cell_ambiguity a = classify_cell_3(c);
        if(a == Cell_ambiguity::none) continue;
        tree.kind[tree.cell_index(I, J, K)] = Octree_3::split_image;
        if(a == Cell_ambiguity::face) ++face_amb[K]; else ++body_amb[K];
      }
  });
  const std::uint32_t* lab = tree.labels();
  loop(0, ncz, [&](std::size_t K) {
    for(std::size_t J = 0; J < ncy; ++J)
      for(std::size_t I = 0; I < ncx; ++I) {
        const std::size_t CC[3] = {I, J, K};
        int npad = 0, pa = -1;
        for(int a = 0; a < 3; ++a)
          if(tree.cell_padded(a, CC[a])) { ++npad; pa = a; }
        if(npad != 1) continue;
        std::size_t N[3] = {I, J, K};
        if(CC[pa] == 0) ++N[pa]; else --N[pa];
        bool split;
        if(tree.cell_padded(pa, N[pa])) {
          // One grid point thick along pa: no image cell behind the face, which is split when it
          // has a diagonal pattern itself (both pad cells see the same face).
          const std::size_t base = tree.point_index(I, J, K) + (CC[pa] == 0 ? tree.point_stride(pa) : 0);
          split = face_has_diagonal_pattern_3(lab[hyb.face_point(base, pa, 0)], lab[hyb.face_point(base, pa, 1)],
                                              lab[hyb.face_point(base, pa, 2)], lab[hyb.face_point(base, pa, 3)]);
        } else
          split = tree.kind[tree.cell_index(N[0], N[1], N[2])] == Octree_3::split_image;
        if(split) {
          tree.kind[tree.cell_index(I, J, K)] = Octree_3::split_pad;
          ++pad_split[K];
        }
      }
  });
  Split_cell_counts_3 n;
  for(std::size_t K = 0; K < ncz; ++K) {
    n.ambiguous_face += face_amb[K];
    n.ambiguous_body += body_amb[K];
    n.split_pad += pad_split[K];
  }
  return n;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
