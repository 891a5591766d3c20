// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_TO_IMAGE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_TO_IMAGE_3_H

#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <CGAL/Image_3.h>

#include <cstring>
#include <stdexcept>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// A copy of `image` as a `CGAL::Image_3` (unsigned voxels of the same size, same spacing and
/// origin: voxel (i,j,k) at `origin + (i,j,k) * spacing` in both), for CGAL functions that take
/// one, e.g. `CGAL::Labeled_mesh_domain_3::create_labeled_image_mesh_domain()`.
template <class Label>
CGAL::Image_3 to_image_3(const Labeled_image_3<Label>& image)
{
  const auto& d = image.dimensions();
  const auto& s = image.spacing();
  _image* im = _createImage(d[0], d[1], d[2], 1, s[0], s[1], s[2], sizeof(Label), WK_FIXED, SGN_UNSIGNED);
  if(im == nullptr) throw std::runtime_error("to_image_3: _createImage failed");
  im->tx = float(image.origin()[0]);
  im->ty = float(image.origin()[1]);
  im->tz = float(image.origin()[2]);
  std::memcpy(im->data, image.data().data(), image.data().size() * sizeof(Label));
  return CGAL::Image_3(im);
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_TO_IMAGE_3_H
