// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IMPLICIT_LABELING_ORACLE_2_H
#define CGAL_LABELED_DUAL_CONTOURING_IMPLICIT_LABELING_ORACLE_2_H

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
/// A labeling function `Point_2 -> label`, sampled on a grid. Model of `LabeledImageOracle_2`.
/// See `Implicit_labeling_oracle_3`.
/// \tparam LabelingFunction a functor `Label operator()(const Epick::Point_2&) const`.
template <class LabelingFunction, class LabelType = std::uint32_t>
class Implicit_labeling_oracle_2
{
public:
  typedef LabelType Label;
  typedef std::array<std::size_t, 2> Index;
  typedef CGAL::Exact_predicates_inexact_constructions_kernel::Point_2 Point_2;

  Implicit_labeling_oracle_2(const LabelingFunction& f, const Index& dims,
                             const std::array<double, 2>& spacing,
                             const std::array<double, 2>& origin)
    : f_(f), dims_(dims), spacing_(spacing), origin_(origin)
  {
    if(dims[0] == 0 || dims[1] == 0)
      throw std::invalid_argument("Implicit_labeling_oracle_2: every dimension must be positive");
    labels_.resize(dims[0] * dims[1]);
    for(std::size_t j = 0; j < dims[1]; ++j)
      for(std::size_t i = 0; i < dims[0]; ++i)
        labels_[i + dims[0] * j] = Label(f_(point(i, j)));
  }

  const Index& dimensions() const { return dims_; }
  const std::array<double, 2>& spacing() const { return spacing_; }
  const std::array<double, 2>& origin() const { return origin_; }

  Point_2 point(std::size_t i, std::size_t j) const
  { return Point_2(origin_[0] + double(i) * spacing_[0], origin_[1] + double(j) * spacing_[1]); }

  Label label(std::size_t i, std::size_t j) const { return labels_[i + dims_[0] * j]; }

  Hermite_data<2> crossing(std::size_t i, std::size_t j, int axis) const
  {
    const Point_2 p = point(i, j);
    auto at = [this](const std::array<double, 2>& x) { return Label(f_(Point_2(x[0], x[1]))); };
    return internal::bisect_crossing<2>(at, std::array<double, 2>{p.x(), p.y()}, axis, spacing_[axis]);
  }

private:
  LabelingFunction f_;
  Index dims_;
  std::array<double, 2> spacing_;
  std::array<double, 2> origin_;
  std::vector<Label> labels_;
};

template <class LabelingFunction>
Implicit_labeling_oracle_2<LabelingFunction>
make_implicit_labeling_oracle_2(const LabelingFunction& f, const std::array<std::size_t, 2>& dims,
                                const std::array<double, 2>& spacing = {1, 1},
                                const std::array<double, 2>& origin = {0, 0})
{
  return Implicit_labeling_oracle_2<LabelingFunction>(f, dims, spacing, origin);
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
