// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_INDICATOR_NORMAL_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_INDICATOR_NORMAL_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>

#include <array>
#include <cmath>
#include <cstddef>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Normal of the interface between materials a = label(g) and b = label(g + e_axis), as the
// normalised gradient of f = chi_b - chi_a. Along the segment the derivative is the exact
// difference sign is kept (so the normal is never zero and never points backwards); every
// component is the average of central differences at both ends. `label(idx)` takes a D-array of
// grid indices; `dims` are the grid sizes; `spacing` scales to world units.
template <int D, class LabelAt>
Hermite_data<D> indicator_crossing(const LabelAt& label,
                                   const std::array<std::size_t, D>& dims,
                                   const std::array<double, D>& spacing,
                                   const std::array<std::size_t, D>& g, int axis)
{
  using Idx = std::array<std::size_t, D>;
  Idx q = g;
  ++q[axis];
  const auto a = label(g);
  const auto b = label(q);
  auto f = [&](const Idx& p) -> double {
    const auto l = label(p);
    return (l == b ? 1.0 : 0.0) - (l == a ? 1.0 : 0.0);
  };
  Hermite_data<D> h;
  h.t = 0.5;
  double n2 = 0;
  for(int d = 0; d < D; ++d) {
    // Central differences at both ends, averaged: a 45-degree staircase then gives a 45-degree normal.
    double grad = 0;
    for(const Idx* e : {&g, static_cast<const Idx*>(&q)}) {
      Idx lo = *e, hi = *e;
      if(lo[d] > 0) --lo[d];
      if(hi[d] + 1 < dims[d]) ++hi[d];
      const double span = double(hi[d] - lo[d]) * spacing[d];
      if(span > 0) grad += 0.5 * (f(hi) - f(lo)) / span;
    }
    // Along the segment f goes from -1 to +1; keep the normal pointing that way even where the
    // neighbourhood is thin (a one-voxel layer).
    if(d == axis && grad <= 0) grad = 1.0 / spacing[d];
    h.normal[d] = grad;
    n2 += grad * grad;
  }
  const double n = std::sqrt(n2);
  for(int d = 0; d < D; ++d) h.normal[d] /= n;
  return h;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
