// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MEMORY_ESTIMATE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MEMORY_ESTIMATE_3_H

#include <algorithm>
#include <cstddef>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// What labeled_dual_contouring_3() will hold at its peak, from counts it knows before the large
// allocations (the count pass of the extraction gives the exact vertex, tet and triangle counts).
// The terms follow the arrays of the 3D stages (vertex_ids_3.h, orientation_repair_3.h,
// smoothing_3.h) and the writers; they are bytes per item, rounded up. Calibrated against VmHWM in bench/README.md ("Memory estimate").
struct Memory_counts_3
{
  std::size_t ext_points = 0, cells = 0, pieces = 0, split_cells = 0, pad_diagonals = 0;
  std::size_t vertices = 0, tetrahedra = 0, triangles = 0, used_pieces = 0;
  bool smoothing = false;
};

// Octree labels, cell kinds, piece ranges, split ordinals, grid-point vertex ids: live from the
// octree to the end. Known as soon as the image size is.
inline std::size_t octree_bytes_3(std::size_t ext_points, std::size_t cells)
{
  return 8 * ext_points + 9 * cells;
}

inline std::size_t mesh_bytes_3(std::size_t vertices, std::size_t tetrahedra, std::size_t triangles)
{
  return 24 * vertices + 20 * tetrahedra + 20 * triangles;
}

inline std::size_t estimated_peak_bytes_3(const Memory_counts_3& c)
{
  const std::size_t fixed = octree_bytes_3(c.ext_points, c.cells) + 4 * c.pieces + 16 * c.split_cells
                            + 16 * c.pad_diagonals;
  // Repair: one state byte per used piece, lists of flagged tets (a small fraction of all tets;
  // a quarter is generous).
  const std::size_t repair = c.used_pieces + c.tetrahedra;
  // Smoothing: fixed flags, cell bounds (48 B), vertex->tet and vertex->triangle CSR, kinds.
  const std::size_t smoothing = c.smoothing ? 74 * c.vertices + 16 * c.tetrahedra + 12 * c.triangles : 0;
  // Writing: the largest single block the .vtu writer builds (connectivity, Int64 when it does
  // not fit Int32), or the point coordinates; the medit writer's buffer is 1 MB.
  const bool wide = c.vertices > 0x7fffffffull || 4 * c.tetrahedra > 0x7fffffffull;
  const std::size_t write = std::max<std::size_t>(24 * c.vertices, (wide ? 32 : 16) * c.tetrahedra) + (2u << 20);
  // The sum matched VmHWM within 2% on five images (bench/README.md); 10% more for the
  // allocator and what the sum leaves out, and 4 MB for the TBB workers' stacks and arenas (which
  // dominate on small images), so that the prediction stays above.
  const std::size_t sum = mesh_bytes_3(c.vertices, c.tetrahedra, c.triangles) + std::max(fixed + repair + smoothing, write);
  return sum + sum / 10 + (4u << 20);
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
