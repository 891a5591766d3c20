// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_LOCATED_GRAINS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_LOCATED_GRAINS_3_H

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/reference_topology_3.h>
#include <CGAL/Labeled_dual_contouring/internal/tetrahedron_locator_3.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Lost grains for any mesher: a 6-connected grain of a meshed label is kept when one of its voxel
// centres lies in a tetrahedron of its material. The validator's own lost-grain check asks for a
// mesh vertex at a grid point of the grain, which holds for this package's lattice meshes only
// (Mesh_3 and remeshing move or remove those vertices).
template <class Oracle>
std::size_t lost_grains_by_location_3(const Tetrahedral_mesh_3& mesh, const Oracle& oracle, bool mesh_background)
{
  const std::size_t n[3] = {std::size_t(oracle.dimensions()[0]), std::size_t(oracle.dimensions()[1]),
                            std::size_t(oracle.dimensions()[2])};
  const std::size_t N = n[0] * n[1] * n[2];
  std::vector<std::uint32_t> lab(N);
  for(std::size_t k = 0, g = 0; k < n[2]; ++k)
    for(std::size_t j = 0; j < n[1]; ++j)
      for(std::size_t i = 0; i < n[0]; ++i, ++g) lab[g] = std::uint32_t(oracle.label(i, j, k));
  Union_find uf(N);
  const std::size_t st[3] = {1, n[0], n[0] * n[1]};
  for(std::size_t k = 0, g = 0; k < n[2]; ++k)
    for(std::size_t j = 0; j < n[1]; ++j)
      for(std::size_t i = 0; i < n[0]; ++i, ++g) {
        if(i + 1 < n[0] && lab[g] == lab[g + st[0]]) uf.unite(std::uint32_t(g), std::uint32_t(g + st[0]));
        if(j + 1 < n[1] && lab[g] == lab[g + st[1]]) uf.unite(std::uint32_t(g), std::uint32_t(g + st[1]));
        if(k + 1 < n[2] && lab[g] == lab[g + st[2]]) uf.unite(std::uint32_t(g), std::uint32_t(g + st[2]));
      }
  const Tetrahedron_locator_3 locator(mesh);
  std::vector<char> found(N, 0);
  for(std::size_t k = 0, g = 0; k < n[2]; ++k)
    for(std::size_t j = 0; j < n[1]; ++j)
      for(std::size_t i = 0; i < n[0]; ++i, ++g) {
        if(lab[g] == 0 && !mesh_background) continue;
        const std::uint32_t r = uf.find(std::uint32_t(g));
        if(found[r]) continue;
        const Tetrahedral_mesh_3::Point_3 p(oracle.origin()[0] + double(i) * oracle.spacing()[0],
                                            oracle.origin()[1] + double(j) * oracle.spacing()[1],
                                            oracle.origin()[2] + double(k) * oracle.spacing()[2]);
        if(locator.material(p) == lab[g]) found[r] = 1;
      }
  std::size_t lost = 0;
  for(std::size_t g = 0; g < N; ++g)
    if(uf.is_root(std::uint32_t(g)) && (lab[g] != 0 || mesh_background) && !found[g]) ++lost;
  return lost;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_LOCATED_GRAINS_3_H
