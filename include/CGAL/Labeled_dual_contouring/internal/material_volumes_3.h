// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MATERIAL_VOLUMES_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MATERIAL_VOLUMES_3_H

// Each material's mesh volume against its voxel volume (algorithm.md section 8, "Material
// volumes"): the adaptive mesher meshes again, with their cells at the finest level, the
// materials it took out of `volume_tolerance`.

#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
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

typedef std::vector<std::pair<std::uint32_t, double>> Material_volumes_3; // sorted by label

/// The voxel volumes of the materials the volume check looks at (meshed, at least
/// `volume_check_voxels` voxels), sorted by label: what the check compares with, and the
/// improvement's targets.
template <class Spacing>
Material_volumes_3 checked_voxel_volumes_3(const Voxel_counts_3& voxels, const Spacing& sp,
                                           const parameters::Named_parameters& np)
{
  Material_volumes_3 out;
  for(const auto& v : voxels)
    if(v.second >= np.volume_check_voxels_ && is_meshed_label_3(v.first, np.mesh_background_))
      out.emplace_back(v.first, double(v.second) * double(sp[0]) * double(sp[1]) * double(sp[2]));
  return out;
}

/// The volume of each material's tetrahedra, sorted by label; in the parallel chunks of the
/// statistics, merged in chunk order (the sums do not depend on the schedule).
inline Material_volumes_3 material_volumes_3(const Tetrahedral_mesh_3& mesh)
{
  const std::size_t nt = mesh.tetrahedra.size(), chunks = quality_chunks_3(nt);
  std::vector<Material_volumes_3> runs(chunks); // runs of one material, as the tets come
  for_each_chunk_3(chunks, [&](std::size_t k) {
    for(std::size_t t = k * nt / chunks, e = (k + 1) * nt / chunks; t < e; ++t) {
      const std::uint32_t m = mesh.tetrahedron_materials[t];
      if(runs[k].empty() || runs[k].back().first != m) runs[k].emplace_back(m, 0.0);
      runs[k].back().second += tetrahedron_volume_3(mesh, t);
    }
  });
  std::unordered_map<std::uint32_t, double> sum;
  for(const auto& r : runs)
    for(const auto& x : r) sum[x.first] += x.second;
  Material_volumes_3 out(sum.begin(), sum.end());
  std::sort(out.begin(), out.end());
  return out;
}

/// The materials of `targets` whose tetrahedra's volume differs from their target by more than
/// `tolerance` of it (`off`), and by more than twice that (`far`, a subset of `off`), sorted.
struct Volume_check_3
{
  std::vector<std::uint32_t> off, far;
};

inline Volume_check_3 materials_off_volume_3(const Tetrahedral_mesh_3& mesh, const Material_volumes_3& targets,
                                            double tolerance)
{
  const Material_volumes_3 volumes = material_volumes_3(mesh);
  Volume_check_3 r;
  for(const auto& t : targets) {
    const auto it = std::lower_bound(volumes.begin(), volumes.end(), std::make_pair(t.first, -HUGE_VAL));
    const double got = it != volumes.end() && it->first == t.first ? it->second : 0.0;
    const double off = std::abs(got - t.second);
    if(off > tolerance * t.second) r.off.push_back(t.first);
    if(off > 2 * tolerance * t.second) r.far.push_back(t.first);
  }
  return r;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MATERIAL_VOLUMES_3_H
