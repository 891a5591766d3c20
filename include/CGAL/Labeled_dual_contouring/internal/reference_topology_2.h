// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_REFERENCE_TOPOLOGY_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_REFERENCE_TOPOLOGY_2_H

// The topology a 2D mesh must have (algorithm.md section 7), computed straight from the labels:
// every grid square split into two triangles by the face diagonal rule, and for each material the
// full subcomplex on its grid points. Written apart from the mesher on purpose (it shares no code
// with it), so that the validator does not inherit the mesher's mistakes.

#include <cstddef>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Reference_count_2
{
  long vertices = 0, edges = 0, triangles = 0;
  std::size_t components = 0;
};

// label_at(i, j), 0 <= i < nx, 0 <= j < ny: the grid labels. Returns, per material (label 0 only
// with mesh_background), its number of components and counts of the full subcomplex.
template <class LabelAt>
std::map<std::uint32_t, Reference_count_2>
reference_topology_2(const LabelAt& label_at, long nx, long ny, bool mesh_background)
{
  std::vector<std::uint32_t> lab(std::size_t(nx * ny));
  for(long j = 0; j < ny; ++j)
    for(long i = 0; i < nx; ++i) lab[std::size_t(j * nx + i)] = std::uint32_t(label_at(i, j));
  std::vector<std::size_t> up(lab.size());
  std::iota(up.begin(), up.end(), std::size_t(0));
  auto root = [&up](std::size_t a) {
    while(up[a] != a) a = up[a] = up[up[a]];
    return a;
  };
  std::map<std::uint32_t, Reference_count_2> res;
  auto link = [&](std::size_t a, std::size_t b) {
    if(lab[a] != lab[b]) return;
    ++res[lab[a]].edges;
    up[root(a)] = root(b);
  };
  for(std::size_t v = 0; v < lab.size(); ++v) ++res[lab[v]].vertices;
  for(long j = 0; j < ny; ++j)
    for(long i = 0; i < nx; ++i) {
      const std::size_t v = std::size_t(j * nx + i);
      if(i + 1 < nx) link(v, v + 1);
      if(j + 1 < ny) link(v, v + std::size_t(nx));
    }
  for(long j = 0; j + 1 < ny; ++j)
    for(long i = 0; i + 1 < nx; ++i) {
      // Square corners counterclockwise from (i,j).
      const std::size_t s[4] = {std::size_t(j * nx + i), std::size_t(j * nx + i + 1),
                                std::size_t((j + 1) * nx + i + 1), std::size_t((j + 1) * nx + i)};
      // Centre label: the most frequent corner label, the lower one on ties.
      std::uint32_t centre = 0;
      int best = -1;
      for(std::size_t a : s) {
        int count = 0;
        for(std::size_t b : s) count += lab[b] == lab[a] ? 1 : 0;
        if(count > best || (count == best && lab[a] < centre)) {
          best = count;
          centre = lab[a];
        }
      }
      const bool along_13 = !(lab[s[0]] == centre && lab[s[2]] == centre) &&
                            (lab[s[1]] == centre && lab[s[3]] == centre);
      const std::size_t d0 = along_13 ? s[1] : s[0], d1 = along_13 ? s[3] : s[2];
      link(d0, d1);
      const std::size_t tris[2][3] = {{d0, along_13 ? s[2] : s[1], d1}, {d0, d1, along_13 ? s[0] : s[3]}};
      for(const auto& t : tris)
        if(lab[t[0]] == lab[t[1]] && lab[t[1]] == lab[t[2]]) ++res[lab[t[0]]].triangles;
    }
  for(std::size_t v = 0; v < lab.size(); ++v)
    if(root(v) == v) ++res[lab[v]].components;
  if(!mesh_background) res.erase(0u);
  return res;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
