// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_PARAMETERS_H
#define CGAL_LABELED_DUAL_CONTOURING_PARAMETERS_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

struct Mesh_statistics_3;
struct Mesh_statistics_2;
struct Improvement_statistics_3;

namespace parameters {

/// Named parameters of `labeled_dual_contouring_2()` and `labeled_dual_contouring_3()`, chained in
/// CGAL's style: `parameters::cell_size(2).mesh_background(true)`.
struct Named_parameters
{
  /// Edge length of a leaf cell, in voxels (1: every voxel centre is a grid point).
  std::size_t cell_size_ = 1;
  /// Mesh label 0 as a material instead of treating it as background.
  bool mesh_background_ = false;
  /// Place boundary minimizers with the QEF (true) or at cell centres (false).
  bool use_qef_ = true;
  /// Singular values below this fraction of the largest are dropped in the QEF solve.
  double svd_threshold_ = 0.1;
  /// Use TBB where the library was built with it.
  bool parallel_ = true;
  /// Called with a stage name and the fraction done; only stages longer than `progress_delay_`
  /// report, and each reports 1 exactly once, when it ends.
  std::function<void(const std::string&, double)> progress_;
  /// Seconds a stage runs before it reports to `progress_` (default 1: short stages stay silent).
  double progress_delay_ = 1.0;
  /// 2D: largest leaf of the adaptive quadtree, in voxels (`cell_size` times a power of two,
  /// rounded down to one); leaves coarsen up to it where no label's topology changes and the
  /// interface stays within `approximation_error`. At most `cell_size` (the default) gives the
  /// uniform grid.
  /// 3D (with `adaptive`): largest leaf edge in voxels; 0 (the default): no limit but the image.
  std::size_t max_cell_size_ = 0;
  /// 3D only: sweeps of the optional quality improvement (Zhang & Qian section 6, geometric
  /// flow): interior and interface vertices move, connectivity never changes. 0 (default): off.
  int smoothing_iterations_ = 0;
  /// 3D: adaptive octree (algorithm.md section 8, the default): leaves merge where every
  /// material's topology and the interfaces within `approximation_error` allow it; false: one
  /// cell per voxel (the uniform hybrid octree, about 12 tets per voxel). The validator reads it
  /// too, for its lattice checks only: an adaptive mesh's elements may span several cells, so its
  /// locality radius grows by each element's extent; pass `adaptive(false)` to hold a uniform
  /// mesh to the strict one-cell radius.
  bool adaptive_ = true;
  /// Adaptive octree (3D) and quadtree (2D, with `max_cell_size` > `cell_size`): largest RMS
  /// distance, in voxels (pixels) of the finest spacing, from a merged leaf's minimizer to the
  /// interface planes (lines; Hermite data) inside it.
  double approximation_error_ = 0.5;
  /// 3D, adaptive: a meshed material of at least `volume_check_voxels` voxels whose mesh volume
  /// differs from its voxel volume by more than this fraction of it is meshed again with its
  /// cells, and their neighbours, at the finest level, as often as that adds a material
  /// (algorithm.md section 8, "Material volumes"). 0: no check. Default 0.01.
  double volume_tolerance_ = 0.01;
  std::size_t volume_check_voxels_ = 1000;
  /// Refuse (throw `Memory_limit_error`) when the predicted peak of the memory the mesher
  /// allocates, the returned mesh and one write of it included, exceeds this many bytes.
  /// 0 (default): no limit.
  std::size_t max_memory_ = 0;
  Mesh_statistics_3* statistics_3_ = nullptr;
  Mesh_statistics_2* statistics_2_ = nullptr;
  // --- Quality improvement (improve_tetrahedral_mesh_3.h, improve_triangle_mesh_2.h) ---
  /// Run improve_tetrahedral_mesh_3() (improve_triangle_mesh_2()) as the last stage of
  /// labeled_dual_contouring_3() (labeled_dual_contouring_2()).
  bool improve_quality_ = false;
  /// Worst-first rounds of the improvement (in 3D then as many needle rounds, with the edge ratio
  /// in the measure).
  int improvement_rounds_ = 6;
  /// Elements of a lower quality, in degrees, are worked on: tetrahedra by
  /// min(min dihedral, 0.6 (180 - max dihedral)) (above 18 degrees at most 18 + (20/3) Joe-Liu),
  /// triangles by their smallest angle.
  double improvement_threshold_ = 20;
  /// Largest net change of each material's volume (area in 2D) that interface moves may make, as
  /// a fraction of it.
  double improvement_volume_tolerance_ = 0.004;
  /// Largest distance, in the mesh's units, from the centre of an interface face that an
  /// improvement move changes to the unimproved interface (a move may keep a face already
  /// farther), and how far curve vertices and junction points may leave the unimproved junction
  /// curves and points. 0 (default): no bound on faces, curves and junction points kept as they
  /// are, except when labeled_dual_contouring_3() runs the improvement, which takes 0.4 of the
  /// smallest spacing.
  double improvement_interface_distance_ = 0;
  /// 3D: volumes the materials should have, as (label, volume) sorted by label (labelled image:
  /// voxel count times voxel volume): a move is also refused where it takes such a material
  /// farther than `volume_tolerance` of that volume from it, and farther than it was. Null
  /// (default): none; labeled_dual_contouring_3() passes the voxel volumes of the materials its
  /// volume check looks at, so that the improvement keeps what the check gave.
  const std::vector<std::pair<std::uint32_t, double>>* improvement_target_volumes_ = nullptr;
  Improvement_statistics_3* improvement_statistics_ = nullptr;
  Named_parameters& improve_quality(bool v) { improve_quality_ = v; return *this; }
  Named_parameters& improvement_rounds(int v) { improvement_rounds_ = v; return *this; }
  Named_parameters& improvement_threshold(double v) { improvement_threshold_ = v; return *this; }
  Named_parameters& improvement_volume_tolerance(double v) { improvement_volume_tolerance_ = v; return *this; }
  Named_parameters& improvement_interface_distance(double v) { improvement_interface_distance_ = v; return *this; }
  Named_parameters& improvement_statistics(Improvement_statistics_3* s) { improvement_statistics_ = s; return *this; }
  Named_parameters& improvement_target_volumes(const std::vector<std::pair<std::uint32_t, double>>* v)
  {
    improvement_target_volumes_ = v;
    return *this;
  }
  // ---
  /// validate_tetrahedral_mesh_3() only: also run the checks that hold for this package's lattice
  /// meshes alone (locality, grains at grid points, interface orientation convention). Default:
  /// the mesher-neutral checks only.
  bool lattice_checks_ = false;
  Named_parameters& lattice_checks(bool v) { lattice_checks_ = v; return *this; }

  Named_parameters& cell_size(std::size_t v) { cell_size_ = v; return *this; }
  Named_parameters& mesh_background(bool v) { mesh_background_ = v; return *this; }
  Named_parameters& use_qef(bool v) { use_qef_ = v; return *this; }
  Named_parameters& svd_threshold(double v) { svd_threshold_ = v; return *this; }
  Named_parameters& parallel(bool v) { parallel_ = v; return *this; }
  Named_parameters& progress(std::function<void(const std::string&, double)> f) { progress_ = std::move(f); return *this; }
  Named_parameters& progress_delay(double seconds) { progress_delay_ = seconds; return *this; }
  Named_parameters& max_cell_size(std::size_t v) { max_cell_size_ = v; return *this; }
  Named_parameters& smoothing_iterations(int v) { smoothing_iterations_ = v; return *this; }
  Named_parameters& adaptive(bool v) { adaptive_ = v; return *this; }
  Named_parameters& approximation_error(double v) { approximation_error_ = v; return *this; }
  Named_parameters& volume_tolerance(double v) { volume_tolerance_ = v; return *this; }
  Named_parameters& volume_check_voxels(std::size_t v) { volume_check_voxels_ = v; return *this; }
  Named_parameters& max_memory(std::size_t bytes) { max_memory_ = bytes; return *this; }
  Named_parameters& statistics(Mesh_statistics_3* s) { statistics_3_ = s; return *this; }
  Named_parameters& statistics(Mesh_statistics_2* s) { statistics_2_ = s; return *this; }
};

inline Named_parameters default_values() { return Named_parameters(); }
inline Named_parameters cell_size(std::size_t v) { return Named_parameters().cell_size(v); }
inline Named_parameters mesh_background(bool v) { return Named_parameters().mesh_background(v); }
inline Named_parameters use_qef(bool v) { return Named_parameters().use_qef(v); }
inline Named_parameters svd_threshold(double v) { return Named_parameters().svd_threshold(v); }
inline Named_parameters parallel(bool v) { return Named_parameters().parallel(v); }
inline Named_parameters progress(std::function<void(const std::string&, double)> f) { return Named_parameters().progress(std::move(f)); }
inline Named_parameters progress_delay(double seconds) { return Named_parameters().progress_delay(seconds); }
inline Named_parameters max_cell_size(std::size_t v) { return Named_parameters().max_cell_size(v); }
inline Named_parameters smoothing_iterations(int v) { return Named_parameters().smoothing_iterations(v); }
inline Named_parameters adaptive(bool v) { return Named_parameters().adaptive(v); }
inline Named_parameters approximation_error(double v) { return Named_parameters().approximation_error(v); }
inline Named_parameters volume_tolerance(double v) { return Named_parameters().volume_tolerance(v); }
inline Named_parameters volume_check_voxels(std::size_t v) { return Named_parameters().volume_check_voxels(v); }
inline Named_parameters max_memory(std::size_t bytes) { return Named_parameters().max_memory(bytes); }
inline Named_parameters statistics(Mesh_statistics_3* s) { return Named_parameters().statistics(s); }
inline Named_parameters statistics(Mesh_statistics_2* s) { return Named_parameters().statistics(s); }
inline Named_parameters improve_quality(bool v) { return Named_parameters().improve_quality(v); }
inline Named_parameters improvement_rounds(int v) { return Named_parameters().improvement_rounds(v); }
inline Named_parameters improvement_threshold(double v) { return Named_parameters().improvement_threshold(v); }
inline Named_parameters improvement_volume_tolerance(double v) { return Named_parameters().improvement_volume_tolerance(v); }
inline Named_parameters improvement_interface_distance(double v) { return Named_parameters().improvement_interface_distance(v); }
inline Named_parameters improvement_statistics(Improvement_statistics_3* s) { return Named_parameters().improvement_statistics(s); }
inline Named_parameters lattice_checks(bool v) { return Named_parameters().lattice_checks(v); }

} // namespace parameters
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
