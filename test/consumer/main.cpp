// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <iostream>

int main()
{
  CGAL::Labeled_dual_contouring::Labeled_image_3<std::uint16_t> image(3, 4, 5, {0.5, 1, 2});
  image.set_label(2, 3, 4, 42);
  if(image.label(2, 3, 4) != 42 || image.label(0, 0, 0) != 0 || image.number_of_voxels() != 60) {
    std::cerr << "wrong label read back\n";
    return 1;
  }
  std::cout << "label 42 read back\n";
  return 0;
}
