// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPLICIT_SAMPLING_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPLICIT_SAMPLING_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>

#include <array>
#include <cmath>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Crossing of the segment p -> p + len * e_axis, where `at(x)` (x a D-array in world units)
// gives the label. The crossing is the first change from label(p), found by bisection.
// The normal is estimated from the crossings on parallel segments shifted by +-h along each
// other axis (the local slope of the interface), which is exact for planes and second-order
// for smooth interfaces; where a shifted segment has no change, that slope is taken as zero.
template <int D, class At>
Hermite_data<D> bisect_crossing(const At& at, std::array<double, D> p, int axis, double len)
{
  const auto a = at(p);
  auto crossing_t = [&](const std::array<double, D>& start, bool& found) {
    std::array<double, D> x = start;
    x[axis] = start[axis] + len;
    found = !(at(x) == a) && (at(start) == a);
    double lo = 0, hi = 1;
    if(!found) return 0.5;
    for(int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      x[axis] = start[axis] + mid * len;
      if(at(x) == a) lo = mid; else hi = mid;
    }
    return 0.5 * (lo + hi);
  };
  bool found = false;
  Hermite_data<D> h;
  h.t = crossing_t(p, found);
  if(!found) h.t = 0.5;
  const double t0 = h.t;
  // Shift small against the cell so that the shifted segments see the same piece of interface.
  const double step = 0.05 * len;
  double n2 = 0;
  for(int d = 0; d < D; ++d) {
    if(d == axis) { h.normal[d] = 1; n2 += 1; continue; }
    std::array<double, D> qp = p, qm = p;
    qp[d] += step;
    qm[d] -= step;
    bool fp = false, fm = false;
    const double tp = crossing_t(qp, fp), tm = crossing_t(qm, fm);
    double slope = 0; // d(crossing position)/d(shift), in world units
    if(fp && fm) slope = (tp - tm) * len / (2 * step);
    else if(fp) slope = (tp - t0) * len / step;
    else if(fm) slope = (t0 - tm) * len / step;
    // Interface x_axis = c + slope * x_d  => normal ~ (e_axis - slope * e_d)
    h.normal[d] = -slope;
    n2 += slope * slope;
  }
  const double n = std::sqrt(n2);
  for(int d = 0; d < D; ++d) h.normal[d] /= n;
  return h;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
