// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABELED_IMAGE_2_H
#define CGAL_LABELED_DUAL_CONTOURING_LABELED_IMAGE_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/internal/indicator_normal.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// An owning dense 2D label image, x fastest. Model of `LabeledImageOracle_2`.
/// Grid point (i,j) is the pixel centre `origin + (i,j) * spacing`.
template <class LabelType = std::uint16_t>
class Labeled_image_2
{
  static_assert(std::is_integral<LabelType>::value && std::is_unsigned<LabelType>::value,
                "labels are unsigned integers");

public:
  typedef LabelType Label;
  typedef std::array<std::size_t, 2> Index;

  Labeled_image_2() = default;

  Labeled_image_2(std::size_t nx, std::size_t ny,
                  const std::array<double, 2>& spacing = {1, 1},
                  const std::array<double, 2>& origin = {0, 0},
                  Label fill = 0)
    : dims_{nx, ny}, spacing_(spacing), origin_(origin)
  {
    if(nx == 0 || ny == 0)
      throw std::invalid_argument("Labeled_image_2: every dimension must be positive");
    for(double s : spacing)
      if(!(s > 0)) throw std::invalid_argument("Labeled_image_2: spacing must be positive");
    data_.assign(nx * ny, fill);
  }

  const Index& dimensions() const { return dims_; }
  const std::array<double, 2>& spacing() const { return spacing_; }
  const std::array<double, 2>& origin() const { return origin_; }

  Label label(std::size_t i, std::size_t j) const { return data_[i + dims_[0] * j]; }
  Label label(const Index& p) const { return label(p[0], p[1]); }
  void set_label(std::size_t i, std::size_t j, Label l) { data_[i + dims_[0] * j] = l; }

  /// Hermite data of the material change from grid point (i,j) to its neighbour along `axis`.
  /// \pre the two labels differ.
  Hermite_data<2> crossing(std::size_t i, std::size_t j, int axis) const
  {
    return internal::indicator_crossing<2>([this](const Index& p) { return label(p); },
                                           dims_, spacing_, Index{i, j}, axis);
  }

  std::size_t number_of_pixels() const { return data_.size(); }
  const std::vector<Label>& data() const { return data_; }
  std::vector<Label>& data() { return data_; }

private:
  Index dims_{0, 0};
  std::array<double, 2> spacing_{1, 1};
  std::array<double, 2> origin_{0, 0};
  std::vector<Label> data_;
};

/// The 2D image of a single-slice 3D image (what the readers return for a 2D file), sharing its
/// layout, spacing and origin in x and y. Throws `std::invalid_argument` when `nz != 1`.
template <class LabelType>
Labeled_image_2<LabelType> to_labeled_image_2(const Labeled_image_3<LabelType>& image)
{
  const auto& d = image.dimensions();
  if(d[2] != 1)
    throw std::invalid_argument("a 3D image (" + std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " +
                                std::to_string(d[2]) + "), not a single slice");
  Labeled_image_2<LabelType> out(d[0], d[1], {image.spacing()[0], image.spacing()[1]},
                                 {image.origin()[0], image.origin()[1]});
  out.data() = image.data();
  return out;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
