// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_3_H
#define CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_3_H

#include <CGAL/Labeled_dual_contouring/Memory_limit_error.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_walk_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/material_volumes_3.h>
#include <CGAL/Labeled_dual_contouring/internal/memory_estimate_3.h>
#include <CGAL/Labeled_dual_contouring/internal/meshing_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/orientation_repair_3.h>
#include <CGAL/Labeled_dual_contouring/internal/place_minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/smoothing_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/internal/vertex_ids_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <cstddef>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// The octree arrays alone may be too many: refuse before allocating them.
inline void check_octree_memory_3(const Octree_3& tree, const parameters::Named_parameters& np)
{
  if(np.max_memory_ == 0) return;
  const std::size_t need = octree_bytes_3(tree.number_of_ext_points(), tree.number_of_cells());
  if(need > np.max_memory_) throw Memory_limit_error("labeled_dual_contouring_3", need, np.max_memory_);
}

// Everything large is still to come (points, tets, repair, smoothing): predicts the peak once
// the count pass knows the sizes, and refuses when it exceeds max_memory.
inline std::size_t check_peak_memory_3(const Octree_3& tree, const Piece_counts_3& pc, const Vertex_ids_3& ids,
                                       const Layer_offsets_3& layers, const parameters::Named_parameters& np)
{
  const std::size_t nez = tree.ext_points(2);
  Memory_counts_3 mc;
  mc.ext_points = tree.number_of_ext_points();
  mc.cells = tree.number_of_cells();
  mc.pieces = pc.pieces;
  mc.split_cells = pc.split_cells;
  mc.pad_diagonals = ids.pad_diagonals.size();
  mc.vertices = layers.nodes[nez];
  mc.tetrahedra = layers.tets[nez];
  mc.triangles = layers.tris[nez];
  mc.used_pieces = ids.used_pieces;
  mc.smoothing = np.smoothing_iterations_ > 0;
  const std::size_t peak = estimated_peak_bytes_3(mc);
  if(np.max_memory_ != 0 && peak > np.max_memory_)
    throw Memory_limit_error("labeled_dual_contouring_3", peak, np.max_memory_);
  return peak;
}

// The grid points that are vertices, at their coordinates; the other vertices are placed later.
template <class Loop>
void place_grid_points_3(Tetrahedral_mesh_3& mesh, std::size_t nv, const Octree_3& tree, const Vertex_ids_3& ids,
                         const Loop& loop, Stage_progress_3& progress)
{
  const std::size_t nex = tree.ext_points(0), ney = tree.ext_points(1), nez = tree.ext_points(2);
  resize_with_progress_3(mesh.points, nv, nez, progress);
  loop(1, nez - 1, [&](std::size_t K) {
    for(std::size_t J = 1; J + 1 < ney; ++J)
      for(std::size_t I = 1; I + 1 < nex; ++I) {
        const std::uint32_t v = ids.grid_point[tree.point_index(I, J, K)];
        if(v != no_vertex_3) mesh.points[v] = Tetrahedral_mesh_3::Point_3(tree.coord(0, I), tree.coord(1, J), tree.coord(2, K));
      }
  });
}

// Where the minimizers and centres of a leaf mesh are (smooth_within_cells_3 moves those).
struct Leaf_mesh_ranges_3
{
  std::size_t piece_base = 0, node_base = 0;
};

// The mesh of the leaves (sections 4-8): vertex ids, the extraction's count pass numbering the
// edge nodes, minimizers at their QEF positions, tets and triangles by edges, then the repair
// that makes every tet positive.
template <class Oracle>
Leaf_mesh_ranges_3 mesh_leaves_3(const Octree_3& tree, const Hybrid_complex_3& hyb,
                                 const Minimizers_3<Oracle>& mins, const Adaptive_octree_3<Oracle>& adapt,
                                 Tetrahedral_mesh_3& mesh, Meshing_counts_3& counts, Stage_clock_3& clock,
                                 const Layer_loop_3& loop, const parameters::Named_parameters& np)
{
  const bool bg = np.mesh_background_;
  Stage_progress_3 ids_progress(np, "vertex ids", tree.ext_cells(2) + 3 * tree.ext_points(2) - 2);
  const Stepping_loop_3<Layer_loop_3> ids_loop{loop, ids_progress};
  const Vertex_ids_3 ids = number_vertices_3(tree, hyb, adapt, counts.pieces, bg, ids_loop);
  const Mixed_level_edges_3<Oracle> mixed(tree, adapt, mins, bg);
  const Extraction_walk_3<Oracle> walk(tree, hyb, mins, mixed, ids, adapt.active(), bg);
  const Layer_offsets_3 layers = walk.count(ids_loop);
  counts.estimated_peak_bytes = check_peak_memory_3(tree, counts.pieces, ids, layers, np);
  place_grid_points_3(mesh, layers.nodes.back(), tree, ids, ids_loop, ids_progress);
  ids_progress.finish();
  clock.lap("vertex_ids");

  Minimizer_placement_3<Oracle> placement(tree, adapt, mins, ids);
  placement.place_all(mesh, np.use_qef_, loop, np);
  clock.lap("minimizers");
  walk.extract(layers, mesh, loop, np);
  counts.extraction_seconds = clock.lap("extraction");
  counts.repair = repair_orientation_3(mesh, placement, np.use_qef_, loop, np);
  clock.lap("repair");
  return {ids.piece_base, layers.node_base};
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Conforming multi-material tetrahedral mesh of the labelled domain given by `oracle` (a model of
/// `LabeledImageOracle_3`), after Zhang & Qian 2012: dual contouring on the octree of grid points,
/// ambiguous cells split into 12 tetrahedra, interface triangles between materials. The mesh fills
/// the image box (voxel box, half a voxel beyond the outer voxel centres) with planar box faces.
/// Every tetrahedron is positively oriented under exact `CGAL::orientation`.
///
/// Named parameters: `adaptive` (default true: the topology-safe adaptive octree, with
/// `approximation_error` in voxels and `max_cell_size`; false: one cell per voxel; a material of
/// at least `volume_check_voxels` (default 1000) voxels whose mesh volume is off its voxel volume
/// by more than `volume_tolerance` (default 0.01 of it; 0: no check) is meshed again with its
/// cells at the finest level, up to three times),
/// `cell_size` (finest leaf edge in voxels; above 1 small grains can be lost), `mesh_background`,
/// `use_qef`, `svd_threshold`, `parallel`, `progress`, `statistics`,
/// `smoothing_iterations` (optional vertex smoothing, Zhang & Qian section 6; 0 = off),
/// `improve_quality` (run `improve_tetrahedral_mesh_3()` on the result; default off) with its
/// `improvement_rounds`, `improvement_threshold`, `improvement_statistics`,
/// `max_memory` (throws `Memory_limit_error` before the large allocations when the predicted peak
/// exceeds it). Throws `std::invalid_argument` for a grid outside the rule of algorithm.md
/// section 1 ("Coordinates the meshers accept").
template <class Oracle>
Tetrahedral_mesh_3 labeled_dual_contouring_3(const Oracle& oracle,
                                             const parameters::Named_parameters& np = parameters::default_values())
{
  using namespace internal;
  const bool bg = np.mesh_background_;
  const Layer_loop_3 loop(np.parallel_);
  Stage_clock_3 clock;
  Meshing_counts_3 counts;

  // Octree of grid points and labels; which cells split into 12 tets (sections 1-3).
  Octree_3 tree(oracle, np.cell_size_);
  Stage_progress_3 octree_progress(np, "octree", tree.ext_points(2) - 2 + 2 * tree.ext_cells(2));
  const Stepping_loop_3<Layer_loop_3> octree_loop{loop, octree_progress};
  check_octree_memory_3(tree, np);
  tree.load_labels(oracle, octree_loop);
  const Hybrid_complex_3 hyb(tree);
  counts.splits = mark_split_cells_3(tree, hyb, octree_loop);
  octree_progress.finish();
  // Adaptive octree (section 8): topology-safe leaves above one cell, one piece each.
  const Minimizers_3<Oracle> mins(oracle, tree, np.svd_threshold_);
  Adaptive_octree_3<Oracle> adapt(oracle, tree, mins);
  // Leaves, then their mesh; materials out of volume_tolerance are meshed again with their
  // interface cells at the finest level, in at most volume_passes_3 passes more (each protects
  // more cells than the one before; material_volumes_3.h).
  const bool check_volumes = np.adaptive_ && np.volume_tolerance_ > 0 && tree.cell_size() == 1;
  Voxel_counts_3 voxels;
  Material_volumes_3 targets; // the checked materials' voxel volumes
  Tetrahedral_mesh_3 mesh;
  std::size_t piece_base = 0, node_base = 0; // the minimizers and centres, for smoothing
  for(;;) {
    if(np.adaptive_) adapt.build(np, loop);
    counts.pieces = number_pieces_3(tree, adapt);
    clock.lap("octree");
    mesh = Tetrahedral_mesh_3();
    const Leaf_mesh_ranges_3 r = mesh_leaves_3(tree, hyb, mins, adapt, mesh, counts, clock, loop, np);
    piece_base = r.piece_base;
    node_base = r.node_base;
    if(!check_volumes || counts.volume_passes == volume_passes_3) break;
    if(voxels.empty()) {
      voxels = voxel_counts_3(oracle, loop);
      targets = checked_voxel_volumes_3(voxels, oracle.spacing(), np);
    }
    const Volume_check_3 check = materials_off_volume_3(mesh, targets, np.volume_tolerance_);
    clock.lap("volume_check");
    if(!adapt.protect_labels(check.off, check.far)) break; // none off, or all as fine as protection makes them
    ++counts.volume_passes;
  }

  // Optional smoothing (section 6, geometric flow) and quality improvement (section 9).
  if(np.smoothing_iterations_ > 0) {
    smooth_within_cells_3(mesh, tree, piece_base, node_base, np.smoothing_iterations_);
    clock.lap("smoothing");
  }
  if(np.improve_quality_) {
    // Interfaces stay within 0.4 voxel of the mesher's (a bound the improver cannot know).
    parameters::Named_parameters inp = np;
    if(!(inp.improvement_interface_distance_ > 0))
      inp.improvement_interface_distance(internal::mesher_interface_distance_3(oracle.spacing()));
    // And the materials the volume check looked at within its tolerance of their voxel volumes.
    if(check_volumes && !inp.improvement_target_volumes_) inp.improvement_target_volumes(&targets);
    mesh = improve_tetrahedral_mesh_3(mesh, inp);
    clock.lap("improvement");
  }
  if(np.statistics_3_)
    fill_meshing_statistics_3(*np.statistics_3_, oracle, mesh, tree, adapt, counts, clock, loop, np, check_volumes ? &voxels : nullptr);
  return mesh;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
