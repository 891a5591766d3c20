// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABELED_IMAGE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_LABELED_IMAGE_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/huge_pages.h>
#include <CGAL/Labeled_dual_contouring/internal/indicator_normal.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// An owning dense label image, x fastest. Model of `LabeledImageOracle_3`.
/// Grid point (i,j,k) is the voxel centre `origin + (i,j,k) * spacing`.
/// Crossings are at segment midpoints; normals come from the gradient of the two materials'
/// indicator functions over the neighbouring grid points.
/// \tparam LabelType an unsigned integral type of 8, 16 or 32 bits.
template <class LabelType = std::uint16_t>
class Labeled_image_3
{
  static_assert(std::is_integral<LabelType>::value && std::is_unsigned<LabelType>::value,
                "labels are unsigned integers");

public:
  typedef LabelType Label;
  typedef std::array<std::size_t, 3> Index;

  Labeled_image_3() = default;

  Labeled_image_3(std::size_t nx, std::size_t ny, std::size_t nz,
                  const std::array<double, 3>& spacing = {1, 1, 1},
                  const std::array<double, 3>& origin = {0, 0, 0},
                  Label fill = 0)
    : dims_{nx, ny, nz}, spacing_(spacing), origin_(origin)
  {
    if(nx == 0 || ny == 0 || nz == 0)
      throw std::invalid_argument("Labeled_image_3: every dimension must be positive");
    for(double s : spacing)
      if(!(s > 0)) throw std::invalid_argument("Labeled_image_3: spacing must be positive");
    internal::reserve_huge(data_, nx * ny * nz);  // a 512^3 image: 65 k page faults -> 128
    data_.assign(nx * ny * nz, fill);
  }

  const Index& dimensions() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }
  void set_spacing(const std::array<double, 3>& s) { spacing_ = s; }
  void set_origin(const std::array<double, 3>& o) { origin_ = o; }

  std::size_t linear_index(std::size_t i, std::size_t j, std::size_t k) const
  { return i + dims_[0] * (j + dims_[1] * k); }

  Label label(std::size_t i, std::size_t j, std::size_t k) const { return data_[linear_index(i, j, k)]; }
  Label label(const Index& p) const { return label(p[0], p[1], p[2]); }
  void set_label(std::size_t i, std::size_t j, std::size_t k, Label l) { data_[linear_index(i, j, k)] = l; }

  /// Hermite data of the material change from grid point (i,j,k) to its neighbour along `axis`.
  /// \pre the two labels differ.
  Hermite_data<3> crossing(std::size_t i, std::size_t j, std::size_t k, int axis) const
  {
    return internal::indicator_crossing<3>([this](const Index& p) { return label(p); },
                                           dims_, spacing_, Index{i, j, k}, axis);
  }

  std::size_t number_of_voxels() const { return data_.size(); }
  const std::vector<Label>& data() const { return data_; }
  std::vector<Label>& data() { return data_; }

private:
  Index dims_{0, 0, 0};
  std::array<double, 3> spacing_{1, 1, 1};
  std::array<double, 3> origin_{0, 0, 0};
  std::vector<Label> data_;
};

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
