// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_VERTEX_IDS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_VERTEX_IDS_3_H

// Numbering of the 3D mesh's vertices before the extraction: pieces of the hybrid cells (one
// minimizer each), then mesh vertex ids for grid points, used pieces and centres of split cells.
// Edge nodes come last and are numbered by the extraction's count pass (extraction_walk_3.h).

#include <CGAL/Labeled_dual_contouring/internal/adaptive_octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Piece_counts_3
{
  std::size_t pieces = 0, split_cells = 0;
};

// tree.first_piece and tree.split_ordinal: a single or coarse leaf has one piece (held by its
// origin cell; the other cells of a coarse leaf have none), a split image cell 12, a split pad
// cell 2 (algorithm.md sections 3 and 8).
template <class Oracle>
Piece_counts_3 number_pieces_3(Octree_3& tree, const Adaptive_octree_3<Oracle>& adapt)
{
  const std::size_t ncell = tree.number_of_cells();
  const bool adaptive = adapt.active();
  tree.first_piece.resize(ncell + 1);
  tree.split_ordinal.assign(ncell, no_vertex_3);
  std::size_t npieces = 0, nsplit = 0;
  for(std::size_t c = 0; c < ncell; ++c) {
    if(npieces > std::size_t(no_vertex_3) - 16) throw std::length_error("labeled_dual_contouring_3: too many cells");
    tree.first_piece[c] = std::uint32_t(npieces);
    const std::uint8_t k = tree.kind[c];
    if(adaptive && adapt.level(c) > 0) { npieces += adapt.is_origin(c) ? 1 : 0; continue; }
    npieces += (k == Octree_3::single_piece) ? 1 : (k == Octree_3::split_image ? 12 : 2);
    if(k == Octree_3::split_image) tree.split_ordinal[c] = std::uint32_t(nsplit++);
  }
  tree.first_piece[ncell] = std::uint32_t(npieces);
  Piece_counts_3 n;
  n.pieces = npieces;
  n.split_cells = nsplit;
  return n;
}

// Mesh vertex ids, each block in layer order: grid points, used pieces, centres of split cells
// whose label is meshed; no_vertex_3 where a point is not a vertex.
struct Vertex_ids_3
{
  std::vector<std::uint32_t> grid_point; // by extended point index
  std::vector<std::uint32_t> piece;      // by piece
  std::vector<std::uint32_t> centre;     // by split ordinal
  std::vector<std::uint32_t> centre_label;
  std::vector<std::size_t> split_cells;  // the split image cells, by split ordinal
  // Split faces between two pad cells (image one grid point thick): the lower pad cell owns the
  // diagonal. Stored as (cell, axis).
  std::vector<std::pair<std::size_t, int>> pad_diagonals;
  std::size_t grid_points = 0, piece_base = 0, used_pieces = 0;
  std::size_t count = 0; // vertices numbered so far (edge nodes follow)
};

// `loop` runs over the z-layers of cells.
template <class Oracle, class Loop>
Vertex_ids_3 number_vertices_3(const Octree_3& tree, const Hybrid_complex_3& hyb, const Adaptive_octree_3<Oracle>& adapt,
                               const Piece_counts_3& pc, bool bg, const Loop& loop)
{
  auto meshed = [bg](std::uint32_t l) { return is_meshed_label_3(l, bg); };
  const bool adaptive = adapt.active();
  const std::uint32_t* lab = tree.labels();
  const std::size_t ncx = tree.ext_cells(0), ncy = tree.ext_cells(1), ncz = tree.ext_cells(2);
  const std::size_t ncell = tree.number_of_cells();
  Vertex_ids_3 ids;
  ids.grid_point.assign(tree.number_of_ext_points(), no_vertex_3);
  std::size_t nv = 0;
  for(std::size_t p = 0; p < ids.grid_point.size(); ++p)
    if(meshed(lab[p]) && adapt.is_corner(p)) ids.grid_point[p] = std::uint32_t(nv++);
  ids.grid_points = nv;
  // Pieces: used iff one of their lattice vertices is meshed (then every edge of the piece with
  // that vertex as an end puts it in a tet).
  std::vector<std::uint32_t>& piece_vid = ids.piece;
  piece_vid.assign(pc.pieces, 0);
  ids.centre_label.assign(pc.split_cells, 0);
  loop(0, ncz, [&](std::size_t K) {
    std::uint32_t c[8];
    for(std::size_t J = 0; J < ncy; ++J)
      for(std::size_t I = 0; I < ncx; ++I) {
        const std::size_t cid = tree.cell_index(I, J, K);
        const std::uint32_t f = tree.first_piece[cid];
        hyb.cell_labels(I, J, K, c);
        const std::uint8_t kind = tree.kind[cid];
        if(adaptive && adapt.level(cid) > 0) {
          if(f == tree.first_piece[cid + 1]) continue;
          const std::size_t C[3] = {I, J, K};
          std::size_t lo[3], hi[3];
          adapt.extent(C, lo, hi);
          bool any = false;
          for(int i = 0; i < 8; ++i)
            any |= meshed(lab[tree.point_index((i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2])]);
          piece_vid[f] = any;
          continue;
        }
        if(kind == Octree_3::single_piece) {
          bool any = false;
          for(int i = 0; i < 8; ++i) any |= meshed(c[i]);
          piece_vid[f] = any;
          continue;
        }
        const std::size_t cp = tree.point_index(I, J, K);
        if(kind == Octree_3::split_image) {
          const std::uint32_t lc = majority_label_3(c, 8);
          ids.centre_label[tree.split_ordinal[cid]] = lc;
          for(int a = 0; a < 3; ++a)
            for(int s = 0; s < 2; ++s) {
              const std::size_t base = cp + (s ? tree.point_stride(a) : 0);
              const int d = hyb.diagonal_of_face(base, a);
              for(int t = 0; t < 2; ++t) {
                const int* tri = face_triangle_3(d, t);
                bool any = meshed(lc);
                for(int i = 0; i < 3; ++i) any |= meshed(lab[hyb.face_point(base, a, tri[i])]);
                piece_vid[f + 2 * (2 * a + s) + t] = any;
              }
            }
          continue;
        }
        // split_pad
        const std::size_t CC[3] = {I, J, K};
        int pa = 0;
        while(!tree.cell_padded(pa, CC[pa])) ++pa;
        const std::size_t base = cp + (CC[pa] == 0 ? tree.point_stride(pa) : 0);
        const int d = hyb.diagonal_of_face(base, pa);
        for(int t = 0; t < 2; ++t) {
          const int* tri = face_triangle_3(d, t);
          bool any = false;
          for(int i = 0; i < 3; ++i) any |= meshed(lab[hyb.face_point(base, pa, tri[i])]);
          piece_vid[f + t] = any;
        }
      }
  });
  ids.piece_base = nv;
  for(std::size_t i = 0; i < pc.pieces; ++i) piece_vid[i] = piece_vid[i] ? std::uint32_t(nv++) : no_vertex_3;
  ids.used_pieces = nv - ids.piece_base;
  ids.centre.assign(pc.split_cells, no_vertex_3);
  for(std::size_t i = 0; i < pc.split_cells; ++i)
    if(meshed(ids.centre_label[i])) ids.centre[i] = std::uint32_t(nv++);
  ids.split_cells.reserve(pc.split_cells);
  for(std::size_t c = 0; c < ncell; ++c)
    if(tree.kind[c] == Octree_3::split_image) ids.split_cells.push_back(c);
  for(std::size_t c = 0; c < ncell; ++c) {
    if(tree.kind[c] != Octree_3::split_pad) continue;
    std::size_t CC[3];
    tree.cell_coords(c, CC);
    for(int a = 0; a < 3; ++a)
      if(CC[a] == 0 && tree.grid_points(a) == 1) ids.pad_diagonals.emplace_back(c, a);
  }
  ids.count = nv;
  return ids;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
