// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MESHING_STATISTICS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MESHING_STATISTICS_3_H

// The `statistics` named parameter of labeled_dual_contouring_3: what each stage counted, the
// stage times, the voxel volume of every meshed label and the mesh's quality.

#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/material_volumes_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/orientation_repair_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/internal/vertex_ids_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Meshing_counts_3
{
  Split_cell_counts_3 splits;
  Piece_counts_3 pieces;
  Repair_counts_3 repair;
  std::size_t estimated_peak_bytes = 0;
  double extraction_seconds = 0;
  std::size_t volume_passes = 0; // meshing passes after the first (material_volumes_3.h)
};

// Fills `s`; its own time is the clock's running stage, recorded as "statistics".
template <class Oracle>
void fill_meshing_statistics_3(Mesh_statistics_3& s, const Oracle& oracle, const Tetrahedral_mesh_3& mesh,
                               const Octree_3& tree, const Adaptive_octree_3<Oracle>& adapt, const Meshing_counts_3& n,
                               const Stage_clock_3& clock, const Layer_loop_3& loop,
                               const parameters::Named_parameters& np, const Voxel_counts_3* voxels = nullptr)
{
  s = Mesh_statistics_3();
  const auto& dims = oracle.dimensions();
  s.image_dimensions = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  s.grid_points = {tree.grid_points(0), tree.grid_points(1), tree.grid_points(2)};
  s.cell_size = tree.cell_size();
  s.octree_depth = tree.depth();
  s.image_cells = (tree.ext_cells(0) - 2) * (tree.ext_cells(1) - 2) * (tree.ext_cells(2) - 2);
  s.pad_cells = tree.number_of_cells() - s.image_cells;
  s.ambiguous_face_cells = n.splits.ambiguous_face;
  s.ambiguous_body_cells = n.splits.ambiguous_body;
  s.split_pad_cells = n.splits.split_pad;
  s.split_cells = n.pieces.split_cells;
  s.pieces = n.pieces.pieces;
  s.coarse_leaves = adapt.coarse_leaves();
  s.max_leaf_level = adapt.max_level();
  if(adapt.active()) s.adaptive_counts = adapt.counts();
  s.minimizers_reset = n.repair.minimizers_reset;
  s.coarse_minimizers_reset = n.repair.coarse_minimizers_reset;
  s.repair_rounds = n.repair.rounds;
  s.estimated_peak_bytes = n.estimated_peak_bytes;
  s.stage_seconds = clock.times();
  const double ext = n.extraction_seconds;
  s.extraction_tets_per_second = ext > 0 ? double(mesh.tetrahedra.size()) / ext : 0;
  // Voxel volume per label present (counted already when the mesher checked the volumes).
  const auto& sp = oracle.spacing();
  const double vv = sp[0] * sp[1] * sp[2];
  // Progress: one step per voxel slice counted, one per chunk of the quality passes.
  Stage_progress_3 prog(np, "statistics", std::size_t(dims[2]) + 2 * quality_chunks_3(mesh.tetrahedra.size()));
  const Voxel_counts_3 counted = voxels ? Voxel_counts_3() : voxel_counts_3(oracle, Stepping_loop_3<Layer_loop_3>{loop, prog});
  for(const auto& c : voxels ? *voxels : counted) {
    if(!is_meshed_label_3(c.first, np.mesh_background_)) continue;
    Mesh_statistics_3::Material m;
    m.label = c.first;
    m.voxel_volume = double(c.second) * vv;
    s.materials.push_back(m);
  }
  s.volume_refined_labels = adapt.protected_labels();
  s.volume_passes = n.volume_passes;
  compute_mesh_quality_3(mesh, s, [&prog] { prog.step(); });
  s.stage_seconds.emplace_back("statistics", clock.running());
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
