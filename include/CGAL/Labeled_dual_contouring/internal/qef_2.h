// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_QEF_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_QEF_2_H

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Quadratic error function sum_i (n_i . (x - p_i))^2 of the Hermite data of a cell, accumulated
// without allocation. The mass point (mean of the p_i) is the regularisation centre: directions
// the normals do not constrain stay at it.
class Qef_2
{
public:
  void add(const std::array<double, 2>& p, const std::array<double, 2>& n)
  {
    a00_ += n[0] * n[0];
    a01_ += n[0] * n[1];
    a11_ += n[1] * n[1];
    const double d = n[0] * p[0] + n[1] * p[1];
    b0_ += n[0] * d;
    b1_ += n[1] * d;
    btb_ += d * d;
    add_mass_point(p);
  }
  // The QEF of the union of two point sets (a quadtree parent from its children).
  void add(const Qef_2& o)
  {
    a00_ += o.a00_; a01_ += o.a01_; a11_ += o.a11_;
    b0_ += o.b0_; b1_ += o.b1_; btb_ += o.btb_;
    m0_ += o.m0_; m1_ += o.m1_;
    count_ += o.count_;
  }
  // A point that only pulls the mass point (a crossing without a reliable normal).
  void add_mass_point(const std::array<double, 2>& p)
  {
    m0_ += p[0];
    m1_ += p[1];
    ++count_;
  }
  int size() const { return count_; }
  std::array<double, 2> mass_point() const { return {m0_ / count_, m1_ / count_}; }
  // Root mean square distance from x to the lines, counting every point as a line (callers that
  // ask for it add no bare mass points). 0 without points.
  double rms_distance(const std::array<double, 2>& x) const
  {
    if(count_ == 0) return 0;
    const double e = a00_ * x[0] * x[0] + 2 * a01_ * x[0] * x[1] + a11_ * x[1] * x[1] -
                     2 * (b0_ * x[0] + b1_ * x[1]) + btb_;
    return std::sqrt(std::max(0.0, e) / count_);
  }

  // Truncated pseudo-inverse solve around the mass point: eigenvalues of the (symmetric) normal
  // matrix below `threshold` times the largest are dropped, which is the SVD truncation for a
  // symmetric positive semi-definite matrix. \pre size() > 0.
  std::array<double, 2> solve(double threshold) const
  {
    const std::array<double, 2> c = mass_point();
    Eigen::Matrix2d a;
    a << a00_, a01_, a01_, a11_;
    Eigen::Vector2d r(b0_ - (a00_ * c[0] + a01_ * c[1]), b1_ - (a01_ * c[0] + a11_ * c[1]));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(a);
    const Eigen::Vector2d ev = es.eigenvalues();
    const double top = std::max(std::abs(ev[0]), std::abs(ev[1]));
    Eigen::Vector2d x(0, 0);
    if(top > 0)
      for(int k = 0; k < 2; ++k)
        if(std::abs(ev[k]) > threshold * top) {
          const Eigen::Vector2d v = es.eigenvectors().col(k);
          x += (v.dot(r) / ev[k]) * v;
        }
    return {c[0] + x[0], c[1] + x[1]};
  }

private:
  double a00_ = 0, a01_ = 0, a11_ = 0, b0_ = 0, b1_ = 0, btb_ = 0, m0_ = 0, m1_ = 0;
  int count_ = 0;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
