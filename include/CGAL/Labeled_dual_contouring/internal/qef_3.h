// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_QEF_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_QEF_3_H

#include <Eigen/Dense>

#include <array>
#include <cmath>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// QEF sum_i (n_i . (x - p_i))^2 in N dimensions (N = 3 for cells, 2 for pad faces), accumulated
// relative to a reference point so that large world coordinates do not eat the precision.
// Solved around the mass point with a truncated pseudo-inverse: singular values of A below
// `threshold` times the largest are dropped, so flat or straight interfaces leave the minimizer at
// the mass point along the directions they do not constrain.
template <int N>
class Qef_nd
{
public:
  typedef Eigen::Matrix<double, N, 1> Vector;
  typedef Eigen::Matrix<double, N, N> Matrix;

  explicit Qef_nd(const Vector& reference) : ref_(reference)
  {
    ata_.setZero();
    atb_.setZero();
    mass_.setZero();
  }

  void add_plane(const Vector& p, const Vector& n)
  {
    const Vector q = p - ref_;
    ata_ += n * n.transpose();
    atb_ += n * n.dot(q);
    mass_ += q;
    ++n_mass_;
    ++n_planes_;
  }
  // A point that pulls the mass point without constraining the solution (no normal known).
  void add_mass_point(const Vector& p)
  {
    mass_ += p - ref_;
    ++n_mass_;
  }
  int number_of_points() const { return n_mass_; }

  Vector solve(double threshold) const
  {
    if(n_mass_ == 0) return ref_;
    const Vector mass = mass_ / double(n_mass_);
    if(n_planes_ == 0) return ref_ + mass;
    Eigen::SelfAdjointEigenSolver<Matrix> eig;
    eig.computeDirect(ata_);
    const Vector lambda = eig.eigenvalues();
    const Matrix V = eig.eigenvectors();
    const double lmax = lambda.cwiseAbs().maxCoeff();
    const Vector r = atb_ - ata_ * mass;
    Vector x = mass;
    if(lmax > 0) {
      const double cut = threshold * threshold * lmax; // eigenvalues of A^T A are squared singular values
      for(int i = 0; i < N; ++i)
        if(lambda[i] > cut) x += V.col(i) * (V.col(i).dot(r) / lambda[i]);
    }
    if(!x.allFinite()) x = mass;
    return ref_ + x;
  }

private:
  Vector ref_;
  Matrix ata_;
  Vector atb_;
  Vector mass_;
  int n_mass_ = 0;
  int n_planes_ = 0;
};

typedef Qef_nd<3> Qef_3;
typedef Qef_nd<2> Qef_face_3;

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
