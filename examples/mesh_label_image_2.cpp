// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Meshes a 2D label image (a grain map) to triangles with the adaptive quadtree, checks the mesh
// and draws it as SVG. Usage: mesh_label_image_2 [IMAGE] [OUT.svg]

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/validate_triangle_mesh_2.h>

#include <fstream>
#include <iostream>
#include <string>
#include <variant>

namespace LDC = CGAL::Labeled_dual_contouring;

int main(int argc, char** argv)
{
  const std::string in = argc > 1 ? argv[1] : LDC_EXAMPLE_DATA_DIR "/grains_2d.nrrd";
  const std::string out = argc > 2 ? argv[2] : "grains_2d.svg";
  try {
    const LDC::IO::Any_label_image_3 image = LDC::IO::read_label_image(in);
    return std::visit([&](const auto& img3) {
      const auto img = LDC::to_labeled_image_2(img3);
      const auto np = LDC::parameters::max_cell_size(8);
      const LDC::Triangle_mesh_2 mesh = LDC::labeled_dual_contouring_2(img, np);
      const auto report = LDC::validate_triangle_mesh_2(mesh, img, np);
      std::cout << mesh.triangles.size() << " triangles, " << mesh.interface_segments.size()
                << " interface segments: " << (report.ok() ? "valid" : "INVALID") << "\n";
      if(!report.ok()) {
        std::cerr << report.summary();
        return 1;
      }
      std::ofstream svg(out);
      LDC::IO::write_svg_2(svg, mesh);
      std::cout << "wrote " << out << "\n";
      return svg ? 0 : 1;
    }, image);
  } catch(const std::exception& e) {
    std::cerr << "mesh_label_image_2: " << e.what() << "\n";
    return 1;
  }
}
