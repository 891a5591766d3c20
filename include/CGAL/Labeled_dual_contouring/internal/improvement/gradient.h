// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_GRADIENT_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_GRADIENT_H

// The directions the smoothers of both dimensions (smoothing_2.h, smoothing_3.h) climb along: the
// gradient of an element's quality as a function of one of its vertices, and the steepest ascent
// of the worst of several such qualities.

#include <algorithm>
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

/// The point of the convex hull of `g` (not empty) nearest to the origin, by Gilbert's iteration.
/// For the gradients of the near-worst qualities of a star, it is the direction that raises all of
/// them at once (Freitag & Ollivier-Gooch's non-smooth steepest ascent), where the gradient of
/// the worst alone would lower another one; zero where no direction raises them all.
template <std::size_t D, class Vectors>
std::array<double, D> min_norm_point(const Vectors& g)
{
  auto dot = [](const std::array<double, D>& a, const std::array<double, D>& b) {
    double s = 0;
    for(std::size_t d = 0; d < D; ++d) s += a[d] * b[d];
    return s;
  };
  std::array<double, D> x = g[0];
  for(int it = 0; it < 64; ++it) {
    std::size_t j = 0;
    double lo = dot(g[0], x);
    for(std::size_t i = 1; i < g.size(); ++i) {
      const double d = dot(g[i], x);
      if(d < lo) { lo = d; j = i; }
    }
    const double xx = dot(x, x);
    if(xx - lo <= 1e-12 * xx) break;
    std::array<double, D> e;
    for(std::size_t d = 0; d < D; ++d) e[d] = g[j][d] - x[d];
    const double ee = dot(e, e);
    if(!(ee > 0)) break;
    const double t = std::min(1.0, (xx - lo) / ee);
    for(std::size_t d = 0; d < D; ++d) x[d] += t * e[d];
  }
  return x;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_GRADIENT_H
