// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IMAGE_3_ORACLE_H
#define CGAL_LABELED_DUAL_CONTOURING_IMAGE_3_ORACLE_H

#include <CGAL/Image_3.h>
#include <CGAL/ImageIO.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/indicator_normal.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// Adaptor that lets a `CGAL::Image_3` be used as a `LabeledImageOracle_3` without a copy.
/// \tparam VoxelType the C type the image stores (`unsigned char`, `std::uint16_t`, `std::uint32_t`).
/// The constructor throws `std::invalid_argument` when the image's word type is not `VoxelType`;
/// `visit_image_3()` picks the right instantiation.
template <class VoxelType>
class Image_3_oracle
{
public:
  typedef VoxelType Label;
  typedef std::array<std::size_t, 3> Index;

  explicit Image_3_oracle(const CGAL::Image_3& image) : image_(image)
  {
    const _image* im = image.image();
    if(im == nullptr || im->data == nullptr)
      throw std::invalid_argument("Image_3_oracle: empty image");
    if(im->wordKind != WK_FIXED || im->wdim != sizeof(VoxelType) || im->sign == SGN_SIGNED
       || im->vdim != 1)
      throw std::invalid_argument("Image_3_oracle: the image's voxel type is not the adaptor's");
    dims_ = {image.xdim(), image.ydim(), image.zdim()};
    spacing_ = {image.vx(), image.vy(), image.vz()};
    origin_ = {double(image.tx()), double(image.ty()), double(image.tz())};
    data_ = static_cast<const VoxelType*>(image.data());
  }

  const Index& dimensions() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }

  Label label(std::size_t i, std::size_t j, std::size_t k) const
  { return data_[i + dims_[0] * (j + dims_[1] * k)]; }
  Label label(const Index& p) const { return label(p[0], p[1], p[2]); }

  Hermite_data<3> crossing(std::size_t i, std::size_t j, std::size_t k, int axis) const
  {
    return internal::indicator_crossing<3>([this](const Index& p) { return label(p); },
                                           dims_, spacing_, Index{i, j, k}, axis);
  }

private:
  const CGAL::Image_3& image_;
  Index dims_{};
  std::array<double, 3> spacing_{};
  std::array<double, 3> origin_{};
  const VoxelType* data_ = nullptr;
};

/// Calls `f(Image_3_oracle<T>(image))` with `T` the image's unsigned 8, 16 or 32 bit voxel type.
/// Throws `std::invalid_argument` for any other voxel type ("not a label image").
template <class F>
decltype(auto) visit_image_3(const CGAL::Image_3& image, F&& f)
{
  const _image* im = image.image();
  if(im == nullptr || im->wordKind != WK_FIXED || im->sign == SGN_SIGNED || im->vdim != 1)
    throw std::invalid_argument("not a label image (labels are unsigned 8, 16 or 32 bit integers)");
  switch(im->wdim) {
  case 1: return f(Image_3_oracle<std::uint8_t>(image));
  case 2: return f(Image_3_oracle<std::uint16_t>(image));
  case 4: return f(Image_3_oracle<std::uint32_t>(image));
  default: throw std::invalid_argument("not a label image (unsupported word size)");
  }
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
