// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_VALIDATE_SWEEP_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_VALIDATE_SWEEP_3_H

// Tools for topology sweeps: print a labeling so that a failure can be replayed, and shrink a
// failing labeling to a small one that still fails (what the mesher's author needs first).

#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

/// "dims 2x2x2 labels {1,2,2,1,2,2,2,1} (x fastest)": pastes into `image_from()` in the tests.
template <class Label>
std::string describe_labeling_3(const Labeled_image_3<Label>& img)
{
  std::ostringstream o;
  const auto n = img.dimensions();
  o << "dims " << n[0] << "x" << n[1] << "x" << n[2] << " labels {";
  for(std::size_t i = 0; i < img.data().size(); ++i) o << (i ? "," : "") << std::uint64_t(img.data()[i]);
  o << "} (x fastest)";
  return o.str();
}

template <class Label>
Labeled_image_3<Label> crop_3(const Labeled_image_3<Label>& img, const std::array<std::size_t, 3>& lo,
                              const std::array<std::size_t, 3>& hi)
{
  Labeled_image_3<Label> out(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], img.spacing(), img.origin());
  for(std::size_t k = lo[2]; k < hi[2]; ++k)
    for(std::size_t j = lo[1]; j < hi[1]; ++j)
      for(std::size_t i = lo[0]; i < hi[0]; ++i) out.set_label(i - lo[0], j - lo[1], k - lo[2], img.label(i, j, k));
  return out;
}

/// Greedy shrinking of a labeling for which `fails(image)` is true: drop boundary slices, then
/// relabel voxels to labels already present (fewer, lower labels), then renumber the labels to
/// 0/1.., keeping every step after which it still fails. `budget` bounds the calls to `fails`;
/// no dimension is cropped below `min_dim` (a one-voxel-thick image is a case of its own).
template <class Label, class Fails>
Labeled_image_3<Label> minimize_failing_labeling_3(Labeled_image_3<Label> img, const Fails& fails,
                                                   std::size_t budget = 4000, std::size_t min_dim = 2)
{
  std::size_t calls = 0;
  auto still = [&](const Labeled_image_3<Label>& c) { return calls++ < budget && fails(c); };
  bool progress = true;
  while(progress && calls < budget) {
    progress = false;
    // Crop one slice off a side.
    for(int d = 0; d < 3 && !progress; ++d)
      for(int side = 0; side < 2 && !progress; ++side) {
        auto n = img.dimensions();
        if(n[d] <= min_dim) continue;
        std::array<std::size_t, 3> lo{0, 0, 0}, hi{n[0], n[1], n[2]};
        if(side == 0) lo[d] = 1; else hi[d] = n[d] - 1;
        auto c = crop_3(img, lo, hi);
        if(still(c)) { img = c; progress = true; }
      }
    if(progress) continue;
    // Relabel one voxel to a lower label present in the image.
    std::vector<Label> present(img.data().begin(), img.data().end());
    std::sort(present.begin(), present.end());
    present.erase(std::unique(present.begin(), present.end()), present.end());
    for(std::size_t v = 0; v < img.data().size() && !progress; ++v)
      for(Label l : present) {
        if(l >= img.data()[v]) break;
        auto c = img;
        c.data()[v] = l;
        if(still(c)) { img = c; progress = true; break; }
      }
    if(progress) continue;
    // Renumber labels to consecutive small values, keeping their order.
    {
      auto c = img;
      const Label base = present.empty() ? Label(0) : std::min<Label>(present[0], Label(1));
      for(auto& x : c.data())
        x = Label(base + Label(std::lower_bound(present.begin(), present.end(), x) - present.begin()));
      if(c.data() != img.data() && still(c)) { img = c; progress = true; }
    }
  }
  return img;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
