// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_GRADIENT_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_GRADIENT_H

// The direction the smoothers of both dimensions (smoothing_2.h, smoothing_3.h) climb along: the
// gradient of an element's quality as a function of one of its vertices.

#include <array>
#include <cstddef>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

/// Central differences with step h around x; `quality_at(y)` is the quality with the vertex at y.
template <std::size_t D, class Quality_at>
std::array<double, D> central_difference_gradient(const std::array<double, D>& x, double h, const Quality_at& quality_at)
{
  std::array<double, D> g;
  for(std::size_t d = 0; d < D; ++d) {
    std::array<double, D> a = x, b = x;
    a[d] += h;
    b[d] -= h;
    g[d] = (quality_at(a) - quality_at(b)) / (2 * h);
  }
  return g;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_GRADIENT_H
