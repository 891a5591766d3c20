// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IMPLICIT_LABELING_ORACLE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IMPLICIT_LABELING_ORACLE_3_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/implicit_sampling.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// A labeling function `Point_3 -> label`, sampled on a grid. Model of `LabeledImageOracle_3`.
/// Labels at grid points are sampled once, at construction; crossings are located by bisection
/// on the function and normals from the crossings of nearby parallel segments, so the Hermite
/// data has sub-voxel accuracy. Analytic shapes (balls, shells, tori) have exactly known topology,
/// which makes this the oracle of choice for tests.
/// \tparam LabelingFunction a functor `Label operator()(const Epick::Point_3&) const`.
template <class LabelingFunction, class LabelType = std::uint32_t>
class Implicit_labeling_oracle_3
{
public:
  typedef LabelType Label;
  typedef std::array<std::size_t, 3> Index;
  typedef CGAL::Exact_predicates_inexact_constructions_kernel::Point_3 Point_3;

  Implicit_labeling_oracle_3(const LabelingFunction& f, const Index& dims,
                             const std::array<double, 3>& spacing,
                             const std::array<double, 3>& origin)
    : f_(f), dims_(dims), spacing_(spacing), origin_(origin)
  {
    if(dims[0] == 0 || dims[1] == 0 || dims[2] == 0)
      throw std::invalid_argument("Implicit_labeling_oracle_3: every dimension must be positive");
    labels_.resize(dims[0] * dims[1] * dims[2]);
    for(std::size_t k = 0; k < dims[2]; ++k)
      for(std::size_t j = 0; j < dims[1]; ++j)
        for(std::size_t i = 0; i < dims[0]; ++i)
          labels_[i + dims[0] * (j + dims[1] * k)] = Label(f_(point(i, j, k)));
  }

  const Index& dimensions() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }

  Point_3 point(std::size_t i, std::size_t j, std::size_t k) const
  {
    return Point_3(origin_[0] + double(i) * spacing_[0], origin_[1] + double(j) * spacing_[1],
                   origin_[2] + double(k) * spacing_[2]);
  }

  Label label(std::size_t i, std::size_t j, std::size_t k) const
  { return labels_[i + dims_[0] * (j + dims_[1] * k)]; }

  Hermite_data<3> crossing(std::size_t i, std::size_t j, std::size_t k, int axis) const
  {
    const Point_3 p = point(i, j, k);
    auto at = [this](const std::array<double, 3>& x) { return Label(f_(Point_3(x[0], x[1], x[2]))); };
    return internal::bisect_crossing<3>(at, std::array<double, 3>{p.x(), p.y(), p.z()}, axis,
                                        spacing_[axis]);
  }

private:
  LabelingFunction f_;
  Index dims_;
  std::array<double, 3> spacing_;
  std::array<double, 3> origin_;
  std::vector<Label> labels_;
};

template <class LabelingFunction>
Implicit_labeling_oracle_3<LabelingFunction>
make_implicit_labeling_oracle_3(const LabelingFunction& f, const std::array<std::size_t, 3>& dims,
                                const std::array<double, 3>& spacing = {1, 1, 1},
                                const std::array<double, 3>& origin = {0, 0, 0})
{
  return Implicit_labeling_oracle_3<LabelingFunction>(f, dims, spacing, origin);
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
