// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_label_image.h>
#include <CGAL/Labeled_dual_contouring/label_image_statistics.h>

#include <iostream>

namespace LDC = CGAL::Labeled_dual_contouring;

int main(int argc, char** argv)
{
  if(argc != 2) return 2;
  LDC::Labeled_image_3<std::uint32_t> image(3, 4, 5, {0.5, 1, 2}, {1, 2, 3});
  image.set_label(2, 3, 4, 70000);
  image.set_label(1, 1, 1, 5);
  LDC::IO::write_nrrd(argv[1], image);
  const auto back = LDC::IO::read_label_image(argv[1]);
  const auto& im = std::get<LDC::Labeled_image_3<std::uint32_t>>(back);
  const auto stats = LDC::label_image_statistics(im);
  if(im.data() != image.data() || im.origin() != image.origin() || stats.labels.size() != 3) {
    std::cerr << "round trip failed\n";
    return 1;
  }
  std::cout << "round trip of " << im.number_of_voxels() << " voxels, " << stats.labels.size() << " labels\n";
  return 0;
}
