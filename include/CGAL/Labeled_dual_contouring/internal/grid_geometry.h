// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_GRID_GEOMETRY_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_GRID_GEOMETRY_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// The grid rule (algorithm.md section 1, "Coordinates the meshers accept"). Along every axis:
//  - the spacing s is finite and in [1e-30, 1e30], and
//  - every coordinate of the voxel box, origin - s/2 .. origin + (n - 1/2) s, lies within
//    2^32 spacings of 0.
// The second rule keeps every voxel 2^20 representable doubles wide (ulp(x) <= s 2^-20), so grid
// points, cell centres and the minimizers' margins stay distinct; with the first it bounds every
// coordinate by 4.3e39, so the sixth powers in the quality measures (and the cubes in volumes)
// neither overflow nor lose themselves in subnormals.
constexpr double min_grid_spacing = 1e-30;
constexpr double max_grid_spacing = 1e30;
constexpr double max_grid_coordinate_in_spacings = 4294967296.0; // 2^32

template <class Dims, class Spacing, class Origin>
void check_grid_geometry(const char* who, int dimension, const Dims& dims, const Spacing& spacing, const Origin& origin)
{
  static const char* const axis[] = {"x", "y", "z"};
  for(int a = 0; a < dimension; ++a) {
    const double s = spacing[a], o = origin[a];
    std::ostringstream m;
    m.precision(6);
    m << who << ": ";
    if(!(std::isfinite(s) && s >= min_grid_spacing && s <= max_grid_spacing)) {
      m << "voxel spacing " << s << " along " << axis[a] << " is not a number in [1e-30, 1e30]";
      throw std::invalid_argument(m.str());
    }
    if(!std::isfinite(o)) {
      m << "origin " << o << " along " << axis[a] << " is not a finite number";
      throw std::invalid_argument(m.str());
    }
    const double lo = o - 0.5 * s, hi = o + (double(dims[a]) - 0.5) * s;
    const double far = std::max(std::fabs(lo), std::fabs(hi));
    if(!(far <= max_grid_coordinate_in_spacings * s)) {
      m << "the voxel box reaches " << (std::fabs(lo) > std::fabs(hi) ? lo : hi) << " along " << axis[a] << ", "
        << far / s << " voxel spacings (" << s << ") from 0; at most 2^32 spacings keep the grid exact"
        << " (move the origin nearer to 0)";
      throw std::invalid_argument(m.str());
    }
  }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
