// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_QUALITY_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_QUALITY_3_H

// The quality measure every improvement operation maximises (the worst over the tetrahedra it
// touches). Its dihedral part is d = min(smallest dihedral angle, 0.6 * (180 - largest dihedral
// angle)) in degrees: both ends matter to solvers, and with the factor 0.6 the targets "min
// dihedral >= 15, max <= 155" are the single condition d >= 15. Where d is at least
// `improvement_shape_floor` (18) the quality is min(d, 18 + (20/3) Joe-Liu): a needle of good
// angles (Joe-Liu 0.3, issue 9's bound, scores the 20 degrees of the default threshold) is worked
// on, and an operation taken for it cannot take a tetrahedron it touches under 18 degrees. A
// weighted Joe-Liu term for every tetrahedron cost up to 5.5 degrees of worst angle; floors of 15,
// 17 and 19 degrees or a weight of 5 lost up to 4 (bench/README, "Needles of good angles in the
// quality measure"). The needle rounds that follow the improvement's rounds count the edge ratio
// too (`Improvement_measure_3::edge_ratio`): there, where d >= 18, also at most 18 + 12 / (edge
// ratio), so that edge ratio 6 (issue 9's bound) scores 20 as well; in the first rounds the same
// term cost up to 2.4 degrees of worst angle (bench/README, "Edge ratio in needle rounds").
// Legality never rests on it: that is the exact orientation test.

#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// The extreme cosines of the dihedral angles (cmin of the largest angle, cmax of the smallest);
// false if the tetrahedron is flat or inverted in double arithmetic.
template <class P>
bool improvement_dihedral_cosines_3(const P& p0, const P& p1, const P& p2, const P& p3, double& cmin, double& cmax)
{
  // From the outward face normals.
  const double v[4][3] = {{p0.x(), p0.y(), p0.z()}, {p1.x(), p1.y(), p1.z()}, {p2.x(), p2.y(), p2.z()}, {p3.x(), p3.y(), p3.z()}};
  static const int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  double n[4][3];
  for(int i = 0; i < 4; ++i) {
    const double* a = v[F[i][0]];
    const double u[3] = {v[F[i][1]][0] - a[0], v[F[i][1]][1] - a[1], v[F[i][1]][2] - a[2]};
    const double w[3] = {v[F[i][2]][0] - a[0], v[F[i][2]][1] - a[1], v[F[i][2]][2] - a[2]};
    n[i][0] = u[1] * w[2] - u[2] * w[1];
    n[i][1] = u[2] * w[0] - u[0] * w[2];
    n[i][2] = u[0] * w[1] - u[1] * w[0];
    const double l = std::sqrt(n[i][0] * n[i][0] + n[i][1] * n[i][1] + n[i][2] * n[i][2]);
    if(!(l > 0)) return false;
    n[i][0] /= l; n[i][1] /= l; n[i][2] /= l;
  }
  const double e0[3] = {v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
  // Signed volume: the outward normal of face 0 points away from vertex 0.
  if(!((n[0][0] * e0[0] + n[0][1] * e0[1] + n[0][2] * e0[2]) > 0)) return false;
  cmin = 1;
  cmax = -1;
  for(int i = 0; i < 4; ++i)
    for(int j = i + 1; j < 4; ++j) {
      const double c = -(n[i][0] * n[j][0] + n[i][1] * n[j][1] + n[i][2] * n[j][2]);
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
    }
  return true;
}

// The dihedral measure from the extreme cosines of `improvement_dihedral_cosines_3`.
inline double improvement_quality_from_cosines_3(double cmin, double cmax)
{
  const double k = 180.0 / 3.14159265358979323846;
  const double min_d = std::acos(std::min(1.0, cmax)) * k, max_d = std::acos(std::max(-1.0, cmin)) * k;
  return std::min(min_d, 0.6 * (180.0 - max_d));
}

/// Above this dihedral measure [degrees] a tetrahedron's shape counts too (see above).
constexpr double improvement_shape_floor = 18;
/// Degrees per unit of Joe-Liu parameter above `improvement_shape_floor`.
constexpr double improvement_joe_liu_weight = 20.0 / 3;

/// Degrees per unit of shortest over longest edge above `improvement_shape_floor`, in the needle
/// rounds: edge ratio 6 scores 20.
constexpr double improvement_edge_ratio_weight = 12;

/// The quality from the dihedral measure d, the Joe-Liu parameter j and the shortest over the
/// longest edge s (counted only with `edge_ratio`). Monotone in each, so the worst over a set of
/// tetrahedra is this function of the set's worst d, worst j and worst s.
inline double improvement_quality_from_parts_3(double d, double j, double s = 1, bool edge_ratio = false)
{
  if(d < improvement_shape_floor) return d;
  const double q = std::min(d, improvement_shape_floor + improvement_joe_liu_weight * j);
  return edge_ratio ? std::min(q, improvement_shape_floor + improvement_edge_ratio_weight * s) : q;
}

/// Whether the Joe-Liu term of the quality is certainly above a dihedral measure d >= the floor,
/// so that it cannot lower the quality: 18 + (20/3) j > d, tested on cubes with a relative
/// margin of 1e-6 (far above the rounding of either side, so a tetrahedron it passes gets the
/// same quality bits from the full computation) and without the cube root, which was 6% of the
/// improvement on the IN100 crop.
inline bool improvement_joe_liu_above_3(const Tet_lengths_3& t, double d)
{
  const double v3 = 3.0 * std::max(0.0, t.volume);
  const double r = (d - improvement_shape_floor) * t.l2sum / improvement_joe_liu_weight;
  return 1728.0 * v3 * v3 > r * r * r * (1 + 1e-6);
}

/// The Joe-Liu parameter (the bits of Mesh_statistics_3) and, with `edge_ratio`, the shortest over
/// the longest edge (else 1: the quality's hot loops skip the root where it does not count).
/// Given the dihedral measure `d` of the tetrahedron or of a set holding it, j is infinite where
/// `improvement_joe_liu_above_3` (it cannot count there either).
template <class P>
void improvement_shape_parts_3(const P& p0, const P& p1, const P& p2, const P& p3, double& j, double& s,
                               bool edge_ratio = true, double d = -1)
{
  const Q_3 v[4] = {{p0.x(), p0.y(), p0.z()}, {p1.x(), p1.y(), p1.z()}, {p2.x(), p2.y(), p2.z()}, {p3.x(), p3.y(), p3.z()}};
  const Tet_lengths_3 t(v);
  j = d >= improvement_shape_floor && improvement_joe_liu_above_3(t, d) ? std::numeric_limits<double>::infinity()
                                                                        : t.joe_liu();
  s = 1;
  if(!edge_ratio) return;
  const auto e = std::minmax_element(t.l2, t.l2 + 6);
  s = std::sqrt(*e.first / *e.second);
}

/// The measure, with or without the edge ratio (see above).
template <class P>
double improvement_quality_3(const P& p0, const P& p1, const P& p2, const P& p3, bool edge_ratio = false)
{
  double cmin, cmax;
  if(!improvement_dihedral_cosines_3(p0, p1, p2, p3, cmin, cmax)) return -1.0;
  const double d = improvement_quality_from_cosines_3(cmin, cmax);
  // The shape only where it can count.
  if(d < improvement_shape_floor) return d;
  double j, s;
  improvement_shape_parts_3(p0, p1, p2, p3, j, s, edge_ratio, d);
  return improvement_quality_from_parts_3(d, j, s, edge_ratio);
}

/// Which measure the operations maximise: every operation reads it from the complex it works on,
/// and the improvement's driver switches it for its needle rounds.
struct Improvement_measure_3
{
  bool edge_ratio = false;
  template <class P>
  double operator()(const P& p0, const P& p1, const P& p2, const P& p3) const
  {
    return improvement_quality_3(p0, p1, p2, p3, edge_ratio);
  }
};

/// Whether `improvement_quality_3` is certainly at most `floor` without an acos: the cosine bounds
/// of a floor lowered by 1e-7 degrees, far more than the rounding of acos and cos, so that a
/// cell it rejects is one the full computation rejects too (the decisions do not change).
struct Improvement_quality_floor_3
{
  double cmax_bound = 2, cmin_bound = -2; // no rejection below a floor of 0.1 degrees
  explicit Improvement_quality_floor_3(double floor)
  {
    if(!(floor > 0.1)) return;
    const double k = 3.14159265358979323846 / 180.0, f = floor - 1e-7;
    cmax_bound = std::cos(f * k);
    cmin_bound = -std::cos(f / 0.6 * k);
  }
  /// From the extreme cosines of a tetrahedron that is not flat or inverted.
  bool certainly_at_most(double cmin, double cmax) const { return cmax > cmax_bound || cmin < cmin_bound; }
  template <class P>
  bool certainly_at_most(const P& p0, const P& p1, const P& p2, const P& p3) const
  {
    double cmin, cmax;
    return !improvement_dihedral_cosines_3(p0, p1, p2, p3, cmin, cmax) || certainly_at_most(cmin, cmax);
  }
};

/// Issue 9's bound on the edge ratio (longest over shortest edge of a tetrahedron).
constexpr double improvement_needle_edge_ratio = 6;

/// Whether the tetrahedron's edge ratio is above `improvement_needle_edge_ratio` (no root taken;
/// the squared edges of Mesh_statistics_3).
template <class P>
bool improvement_needle_3(const P& p0, const P& p1, const P& p2, const P& p3)
{
  const Q_3 v[4] = {{p0.x(), p0.y(), p0.z()}, {p1.x(), p1.y(), p1.z()}, {p2.x(), p2.y(), p2.z()}, {p3.x(), p3.y(), p3.z()}};
  const Tet_lengths_3 t(v);
  const auto e = std::minmax_element(t.l2, t.l2 + 6);
  return *e.second > improvement_needle_edge_ratio * improvement_needle_edge_ratio * *e.first;
}

/// Exact (EPICK's filtered predicate): is (a, b, c, d) positively oriented?
template <class P>
bool improvement_positive_3(const P& a, const P& b, const P& c, const P& d)
{
  return CGAL::orientation(a, b, c, d) == CGAL::POSITIVE;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_QUALITY_3_H
