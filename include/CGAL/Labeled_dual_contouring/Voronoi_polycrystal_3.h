// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_VORONOI_POLYCRYSTAL_3_H
#define CGAL_LABELED_DUAL_CONTOURING_VORONOI_POLYCRYSTAL_3_H

#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// The seeds of `voronoi_polycrystal_3()`, relative to the image origin (world units): uniform
/// in the voxel box, from a splitmix64 stream started at `seed`.
inline std::vector<std::array<double, 3>>
voronoi_polycrystal_seeds_3(const std::array<std::size_t, 3>& dims, std::size_t number_of_grains,
                            std::uint64_t seed, const std::array<double, 3>& spacing = {1, 1, 1})
{
  // splitmix64: tiny, well mixed, identical everywhere (unlike <random>'s distributions).
  std::uint64_t state = seed;
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  auto uniform = [&next]() { return double(next() >> 11) * (1.0 / 9007199254740992.0); };
  std::vector<std::array<double, 3>> seeds(number_of_grains);
  for(auto& s : seeds)
    for(int d = 0; d < 3; ++d) s[d] = -0.5 * spacing[d] + uniform() * (double(dims[d]) * spacing[d]);
  return seeds;
}

/// \ingroup PkgLabeledDualContouringRef
/// A synthetic polycrystal: `number_of_grains` seeds uniformly distributed in the voxel box, each
/// voxel labelled by its nearest seed (Euclidean distance in world units, ties to the lower seed).
/// The result depends only on the arguments, so tests and benchmarks can quote a seed.
/// Labels are `1..k` in seed order, where `k <= number_of_grains` counts the seeds that own at
/// least one voxel (on coarse grids a seed can own none); there is no background `0`.
inline Labeled_image_3<std::uint16_t>
voronoi_polycrystal_3(const std::array<std::size_t, 3>& dims, std::size_t number_of_grains,
                      std::uint64_t seed, const std::array<double, 3>& spacing = {1, 1, 1},
                      const std::array<double, 3>& origin = {0, 0, 0})
{
  if(number_of_grains == 0 || number_of_grains > 65535)
    throw std::invalid_argument("voronoi_polycrystal_3: number of grains must be in 1..65535");
  Labeled_image_3<std::uint16_t> image(dims[0], dims[1], dims[2], spacing, origin);
  const std::size_t n = number_of_grains;
  const std::vector<std::array<double, 3>> seeds = voronoi_polycrystal_seeds_3(dims, n, seed, spacing);
  std::array<double, 3> extent;
  for(int d = 0; d < 3; ++d) extent[d] = double(dims[d]) * spacing[d];

  // Cubic buckets of about one seed each, so that a voxel looks at O(1) seeds.
  const double volume = extent[0] * extent[1] * extent[2];
  double w = std::cbrt(volume / double(n));
  std::array<std::size_t, 3> nb;
  for(int d = 0; d < 3; ++d) {
    nb[d] = std::max<std::size_t>(1, std::size_t(std::ceil(extent[d] / w)));
    nb[d] = std::min<std::size_t>(nb[d], 256);
  }
  w = std::max({extent[0] / double(nb[0]), extent[1] / double(nb[1]), extent[2] / double(nb[2])});
  auto bucket_of = [&](double x, int d) {
    const double b = std::floor((x + 0.5 * spacing[d]) / w);
    return std::size_t(std::min<double>(std::max<double>(b, 0), double(nb[d] - 1)));
  };
  const std::size_t nbuckets = nb[0] * nb[1] * nb[2];
  std::vector<std::uint32_t> start(nbuckets + 1, 0), members(n);
  std::vector<std::size_t> seed_bucket(n);
  for(std::size_t s = 0; s < n; ++s) {
    seed_bucket[s] = bucket_of(seeds[s][0], 0) + nb[0] * (bucket_of(seeds[s][1], 1) + nb[1] * bucket_of(seeds[s][2], 2));
    ++start[seed_bucket[s] + 1];
  }
  for(std::size_t b = 0; b < nbuckets; ++b) start[b + 1] += start[b];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for(std::size_t s = 0; s < n; ++s) members[fill[seed_bucket[s]]++] = std::uint32_t(s); // seed order kept
  }

  std::vector<std::uint32_t> owner(image.number_of_voxels());
  std::vector<char> used(n, 0);
  const std::size_t maxring = std::max({nb[0], nb[1], nb[2]});
  for(std::size_t k = 0; k < dims[2]; ++k)
    for(std::size_t j = 0; j < dims[1]; ++j)
      for(std::size_t i = 0; i < dims[0]; ++i) {
        const double p[3] = {double(i) * spacing[0], double(j) * spacing[1], double(k) * spacing[2]};
        const long b[3] = {long(bucket_of(p[0], 0)), long(bucket_of(p[1], 1)), long(bucket_of(p[2], 2))};
        double best = std::numeric_limits<double>::infinity();
        std::uint32_t best_s = 0;
        for(std::size_t r = 0; r <= maxring; ++r) {
          const long lr = long(r);
          for(long bz = b[2] - lr; bz <= b[2] + lr; ++bz) {
            if(bz < 0 || bz >= long(nb[2])) continue;
            for(long by = b[1] - lr; by <= b[1] + lr; ++by) {
              if(by < 0 || by >= long(nb[1])) continue;
              const bool shell_yz = (bz == b[2] - lr || bz == b[2] + lr || by == b[1] - lr || by == b[1] + lr);
              for(long bx = b[0] - lr; bx <= b[0] + lr; ++bx) {
                if(bx < 0 || bx >= long(nb[0])) continue;
                if(!shell_yz && bx != b[0] - lr && bx != b[0] + lr) continue; // only the ring r
                const std::size_t bi = std::size_t(bx) + nb[0] * (std::size_t(by) + nb[1] * std::size_t(bz));
                for(std::uint32_t m = start[bi]; m < start[bi + 1]; ++m) {
                  const std::uint32_t s = members[m];
                  const double dx = seeds[s][0] - p[0], dy = seeds[s][1] - p[1], dz = seeds[s][2] - p[2];
                  const double d2 = dx * dx + dy * dy + dz * dz;
                  if(d2 < best || (d2 == best && s < best_s)) { best = d2; best_s = s; }
                }
              }
            }
          }
          // Every seed beyond ring r is at least r*w away; strict, so that ties are all seen.
          const double reach = double(r) * w;
          if(best < reach * reach) break;
        }
        owner[i + dims[0] * (j + dims[1] * k)] = best_s;
        used[best_s] = 1;
      }

  std::vector<std::uint16_t> compact(n, 0);
  std::uint16_t next_label = 0;
  for(std::size_t s = 0; s < n; ++s)
    if(used[s]) compact[s] = ++next_label;
  auto& data = image.data();
  for(std::size_t v = 0; v < data.size(); ++v) data[v] = compact[owner[v]];
  return image;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
