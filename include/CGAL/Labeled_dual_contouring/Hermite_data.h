// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_HERMITE_DATA_H
#define CGAL_LABELED_DUAL_CONTOURING_HERMITE_DATA_H

#include <array>
#include <cstdint>
#include <limits>

namespace CGAL {
namespace Labeled_dual_contouring {

/// Where a material change crosses the grid segment from grid point `g` to `g + e_axis`,
/// and the unit normal of the interface there, in world coordinates.
/// `t` is in (0,1): the crossing point is `(1-t) * point(g) + t * point(g + e_axis)`.
/// The normal points from the material of `g` towards the material of `g + e_axis`.
template <int D>
struct Hermite_data
{
  double t = 0.5;
  std::array<double, D> normal{};
};

/// The label the algorithms give to the virtual layer of grid points around the image.
/// It is never meshed; an image that uses it as a label is refused.
constexpr std::uint32_t outside_label = std::numeric_limits<std::uint32_t>::max();

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
