// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MATERIAL_VOLUMES_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MATERIAL_VOLUMES_3_H

// Each material's mesh volume against its voxel volume (algorithm.md section 8, "Material
// volumes"): the adaptive mesher meshes again, with their cells at the finest level, the
// materials it took out of `volume_tolerance`.

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

typedef std::vector<std::pair<std::uint32_t, std::size_t>> Voxel_counts_3;

// Meshing passes after the first that the volume check may ask for.
constexpr std::size_t volume_passes_3 = 3;

/// Voxels per label of the image (every label, the background too), sorted by label. Counted
/// per slice with `loop` (`loop(first, last, f)` calls f(k) for every slice k), merged in slice
/// order.
template <class Oracle, class Loop>
Voxel_counts_3 voxel_counts_3(const Oracle& oracle, const Loop& loop)
{
  const auto& dims = oracle.dimensions();
  const std::size_t nx = std::size_t(dims[0]), ny = std::size_t(dims[1]), nz = std::size_t(dims[2]);
  std::vector<Voxel_counts_3> slices(nz);
  loop(0, nz, [&](std::size_t k) {
    std::unordered_map<std::uint32_t, std::size_t> c;
    std::uint32_t last = outside_label;
    std::size_t* lastc = nullptr;
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i) {
        const std::uint32_t l = std::uint32_t(oracle.label(i, j, k));
        if(l != last || !lastc) { lastc = &c[l]; last = l; }
        ++*lastc;
      }
    slices[k].assign(c.begin(), c.end());
  });
  std::unordered_map<std::uint32_t, std::size_t> all;
  for(const auto& s : slices)
    for(const auto& x : s) all[x.first] += x.second;
  Voxel_counts_3 out(all.begin(), all.end());
  std::sort(out.begin(), out.end());
  return out;
}

/// Meshed labels of at least `min_voxels` voxels whose tetrahedra's volume differs from their
/// voxel volume (`voxels` times `voxel_volume`) by more than `tolerance` of it, sorted; those
/// more than twice that off also in `far`.
inline std::vector<std::uint32_t> materials_off_volume_3(const Tetrahedral_mesh_3& mesh, const Voxel_counts_3& voxels,
                                                         double voxel_volume, double tolerance,
                                                         std::size_t min_voxels, bool mesh_background,
                                                         std::vector<std::uint32_t>& far)
{
  far.clear();
  std::unordered_map<std::uint32_t, double> volume;
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& T = mesh.tetrahedra[t];
    const auto &p = mesh.points[T[0]], &q = mesh.points[T[1]], &r = mesh.points[T[2]], &s = mesh.points[T[3]];
    const double ax = q.x() - p.x(), ay = q.y() - p.y(), az = q.z() - p.z();
    const double bx = r.x() - p.x(), by = r.y() - p.y(), bz = r.z() - p.z();
    const double cx = s.x() - p.x(), cy = s.y() - p.y(), cz = s.z() - p.z();
    volume[mesh.tetrahedron_materials[t]] += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6;
  }
  std::vector<std::uint32_t> off;
  for(const auto& v : voxels) {
    if(v.second < min_voxels || !is_meshed_label_3(v.first, mesh_background)) continue;
    const double want = double(v.second) * voxel_volume;
    const auto it = volume.find(v.first);
    const double got = it == volume.end() ? 0.0 : it->second;
    if(std::abs(got - want) > tolerance * want) off.push_back(v.first);
    if(std::abs(got - want) > 2 * tolerance * want) far.push_back(v.first);
  }
  return off;
}

/// The voxel volumes of the materials the volume check looks at (meshed, at least
/// `volume_check_voxels` voxels), sorted by label: the improvement's targets.
template <class Spacing>
std::vector<std::pair<std::uint32_t, double>> checked_voxel_volumes_3(const Voxel_counts_3& voxels, const Spacing& sp,
                                                                      const parameters::Named_parameters& np)
{
  std::vector<std::pair<std::uint32_t, double>> out;
  for(const auto& v : voxels)
    if(v.second >= np.volume_check_voxels_ && is_meshed_label_3(v.first, np.mesh_background_))
      out.emplace_back(v.first, double(v.second) * double(sp[0]) * double(sp[1]) * double(sp[2]));
  return out;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MATERIAL_VOLUMES_3_H
