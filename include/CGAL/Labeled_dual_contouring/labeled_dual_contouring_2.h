// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_2_H
#define CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Memory_limit_error.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>
#include <CGAL/Labeled_dual_contouring/Triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/improve_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_quadtree_2.h>
#include <CGAL/Labeled_dual_contouring/internal/ambiguity_2.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_2.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_2.h>
#include <CGAL/Labeled_dual_contouring/internal/quadtree_2.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

namespace internal {

// 2 r_in / r_out = 16 A^2 / (a b c (a + b + c)).
inline double triangle_aspect_ratio_2(const std::array<double, 2>& p, const std::array<double, 2>& q,
                                      const std::array<double, 2>& r)
{
  auto len = [](const std::array<double, 2>& u, const std::array<double, 2>& v) {
    return std::sqrt((u[0] - v[0]) * (u[0] - v[0]) + (u[1] - v[1]) * (u[1] - v[1]));
  };
  const double a = len(q, r), b = len(p, r), c = len(p, q);
  const double area2 = (q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]);
  const double denom = a * b * c * (a + b + c);
  return denom > 0 ? 4 * area2 * area2 / denom : 0;
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Conforming multi-material triangle mesh of a 2D labeled image by hybrid quadtree dual
/// contouring (Zhang & Qian 2012, section 4).
///
/// The quadtree is uniform at `cell_size` unless `max_cell_size` is larger: then blocks coarsen
/// up to it (2:1 balanced) where no material's topology changes and the interface inside stays
/// within `approximation_error` pixels of the leaf's vertex (algorithm.md section 8b). Ambiguous
/// quads are split into two triangles along the diagonal of the material at their centre. One minimizer per piece; the
/// mesh is built edge by edge and fills the image rectangle, whose sides are straight.
///
/// \tparam LabeledImageOracle_2 a model of `LabeledImageOracle_2` (`dimensions()`, `spacing()`,
///         `origin()`, `label(i,j)`, `crossing(i,j,axis)`).
/// \param oracle the labeled image.
/// \param np `cell_size`, `max_cell_size`, `approximation_error`, `mesh_background`, `use_qef`,
///         `svd_threshold`, `statistics(Mesh_statistics_2*)`, `max_memory` (throws `Memory_limit_error` before the
///         pieces and the mesh are allocated when the predicted peak exceeds it), `improve_quality`
///         (run `improve_triangle_mesh_2()` on the result, with its `improvement_*` parameters;
///         default off; the statistics are those of the improved mesh).
/// Throws `std::invalid_argument` for a grid outside the rule of algorithm.md section 1.
template <class LabeledImageOracle_2>
Triangle_mesh_2 labeled_dual_contouring_2(const LabeledImageOracle_2& oracle,
                                          const parameters::Named_parameters& np = parameters::default_values())
{
  using namespace internal;
  const auto start = std::chrono::steady_clock::now();
  // One progress stage, "mesh": `reach(f)` at the end of each part, from the parts' shares of the
  // time measured on a 3000^2 image of 49 labels (35 M triangles).
  Stage_progress_3 progress(np, "mesh", 0);
  const double F_SAMPLE = 0.06, F_TREE = 0.12, F_CLASSIFY = 0.17, F_MINIMIZERS = 0.36, F_EXTRACT = 0.65,
               F_ORIENT = 0.71, F_VERTICES = 0.93;
  Grid_2 grid;
  sample_grid_2(oracle, np.cell_size_, grid);
  progress.reach(F_SAMPLE);
  int max_level = 0;
  const std::size_t ratio = np.max_cell_size_ / np.cell_size_;
  while(max_level < 30 && (std::size_t(2) << max_level) <= ratio) ++max_level;

  // Tolerance in pixels of the finest spacing, as in 3D.
  Quadtree_levels_2 levels;
  coarsen_quadtree_2(oracle, grid, max_level, np.approximation_error_ * std::min(grid.spacing[0], grid.spacing[1]),
                     np.svd_threshold_, levels);
  Quadtree_2 tree;
  build_adaptive_quadtree_2(grid, levels, tree);
  progress.reach(F_TREE);

  Mesh_statistics_2 st;
  for(Leaf_2& leaf : tree.leaves) {
    if(leaf.pad()) {
      ++st.pad_cells;
      continue;
    }
    ++st.leaf_quads;
    st.coarsest_leaf_size = std::max(st.coarsest_leaf_size, std::size_t(std::max(leaf.w, leaf.h) * grid.step));
    const Quad_labels_2 c = {grid.label(leaf.x0, leaf.y0), grid.label(leaf.x0 + leaf.w, leaf.y0),
                             grid.label(leaf.x0 + leaf.w, leaf.y0 + leaf.h), grid.label(leaf.x0, leaf.y0 + leaf.h)};
    const std::uint32_t centre = quad_centre_label_2(c);
    const Quad_case_2 kind = classify_quad_2(c, centre);
    ++st.cells_by_case[std::size_t(kind)];
    if(leaf.level > 0) { // never ambiguous (the merge rule)
      st.coarse_interface_leaves += kind != Quad_case_2::case_1;
      continue;
    }
    ++st.finest_leaf_quads;
    if(quad_is_ambiguous_2(c)) {
      leaf.diagonal = (signed char)quad_diagonal_2(c, centre);
      ++st.split_quads;
    }
  }

  // Predicted peak, before the pieces and the mesh are allocated: grid, leaves and cell map (held),
  // pieces, the triangle arrays reserved below, segments (a guess: one per piece), the vertex
  // map and points; 10% and 4 MB more, as in 3D (internal/memory_estimate_3.h).
  if(np.max_memory_ != 0) {
    const std::size_t P = tree.leaves.size() + st.split_quads, N = grid.number_of_points();
    const std::size_t sum = 4 * N + sizeof(Leaf_2) * tree.leaves.size() + 4 * tree.cell_leaf.size() + sizeof(Piece_2) * P
                            + 16 * (4 * P + 16) + 16 * P + P + 20 * (N + P);
    const std::size_t need = sum + sum / 10 + (4u << 20);
    if(need > np.max_memory_) throw Memory_limit_error("labeled_dual_contouring_2", need, np.max_memory_);
  }
  progress.reach(F_CLASSIFY);
  std::vector<Piece_2> pieces;
  place_minimizers_2(oracle, grid, tree, np.use_qef_, np.svd_threshold_,
                     [&levels](const Leaf_2& leaf) { return levels.coarse_minimizer(leaf); }, pieces);
  progress.reach(F_MINIMIZERS);
  Raw_mesh_2 raw;
  // At most two triangles per edge, about two edges per piece: one allocation, no regrowth.
  raw.triangles.reserve(4 * pieces.size() + 16);
  raw.materials.reserve(4 * pieces.size() + 16);
  extract_mesh_2(grid, tree, np.mesh_background_, raw);
  progress.reach(F_EXTRACT);

  const std::uint32_t npts = std::uint32_t(grid.number_of_points());
  typedef Triangle_mesh_2::Point_2 Point_2;
  auto point_of = [&](std::uint32_t v) {
    if(v < npts) {
      const long i = long(v % std::uint32_t(grid.g[0])), j = long(v / std::uint32_t(grid.g[0]));
      return std::array<double, 2>{grid.coordinate(0, i), grid.coordinate(1, j)};
    }
    return pieces[v - npts].position;
  };
  // The exact orientation check: a minimizer of a non-positive triangle goes back to its safe
  // position, where every triangle around it is positive (algorithm.md section 4), so this ends.
  std::vector<char> is_safe(pieces.size(), 0);
  for(bool first_round = true;; first_round = false) {
    std::size_t bad = 0, seen = 0;
    for(const auto& t : raw.triangles) {
      if(first_round && (++seen & 0xFFFF) == 0)
        progress.reach(F_EXTRACT + (F_ORIENT - F_EXTRACT) * double(seen) / double(raw.triangles.size()));
      const auto a = point_of(t[0]), b = point_of(t[1]), c = point_of(t[2]);
      if(CGAL::orientation(Point_2(a[0], a[1]), Point_2(b[0], b[1]), Point_2(c[0], c[1])) == CGAL::POSITIVE)
        continue;
      ++bad;
      bool moved = false;
      for(std::uint32_t v : t)
        if(v >= npts && !is_safe[v - npts]) {
          pieces[v - npts].position = pieces[v - npts].safe;
          is_safe[v - npts] = 1;
          ++st.minimizers_reset;
          moved = true;
        }
      if(!moved)
        throw std::logic_error("labeled_dual_contouring_2: non-positive triangle with safe minimizers");
    }
    if(bad == 0) break;
  }
  progress.reach(F_ORIENT);

  // Keep only the vertices that triangles or segments use, grid points first.
  Triangle_mesh_2 mesh;
  std::vector<std::uint32_t> index(npts + pieces.size(), std::uint32_t(-1));
  auto use = [&](std::uint32_t v) {
    if(index[v] == std::uint32_t(-1)) {
      index[v] = std::uint32_t(mesh.points.size());
      const auto x = point_of(v);
      mesh.points.emplace_back(x[0], x[1]);
    }
    return index[v];
  };
  mesh.points.reserve(index.size());
  mesh.triangles = std::move(raw.triangles);
  for(auto& t : mesh.triangles) t = {use(t[0]), use(t[1]), use(t[2])};
  mesh.triangle_materials = std::move(raw.materials);
  mesh.interface_segments = std::move(raw.segments);
  for(auto& s : mesh.interface_segments) s = {use(s[0]), use(s[1])};
  mesh.segment_materials = std::move(raw.segment_materials);
  progress.reach(F_VERTICES);
  if(np.improve_quality_) mesh = improve_triangle_mesh_2(mesh, np);

  if(np.statistics_2_) {
    st.vertices = mesh.points.size();
    st.triangles = mesh.triangles.size();
    st.interface_segments = mesh.interface_segments.size();
    // Runs of one material are long: a sorted set of the few distinct ones, checked per run.
    std::vector<std::uint32_t> mats;
    std::uint32_t last = outside_label;
    for(std::uint32_t m : mesh.triangle_materials) {
      if(m == last) continue;
      last = m;
      auto it = std::lower_bound(mats.begin(), mats.end(), m);
      if(it == mats.end() || *it != m) mats.insert(it, m);
    }
    st.materials = mats.size();
    double worst = 1, best = 0, sum = 0, worst_angle = 180, angle_sum = 0;
    for(const auto& t : mesh.triangles) {
      auto pt = [&](std::uint32_t v) { return std::array<double, 2>{mesh.points[v].x(), mesh.points[v].y()}; };
      const double q = triangle_aspect_ratio_2(pt(t[0]), pt(t[1]), pt(t[2]));
      worst = std::min(worst, q);
      best = std::max(best, q);
      sum += q;
      ++st.aspect_histogram[std::min<std::size_t>(9, std::size_t(std::max(0.0, q) * 10))];
      const double a = triangle_min_angle_2(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
      worst_angle = std::min(worst_angle, a);
      angle_sum += a;
    }
    if(!mesh.triangles.empty()) {
      st.worst_aspect_ratio = worst;
      st.best_aspect_ratio = best;
      st.mean_aspect_ratio = sum / double(mesh.triangles.size());
      st.worst_min_angle = worst_angle;
      st.mean_min_angle = angle_sum / double(mesh.triangles.size());
    }
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    *np.statistics_2_ = st;
  }
  return mesh;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
