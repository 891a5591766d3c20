// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Reads a 3D label image, meshes every material, checks the mesh with the package's validator and
// writes it as medit .mesh. Usage: mesh_label_image_3 [IMAGE] [OUT.mesh]

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <iostream>
#include <string>
#include <variant>

namespace LDC = CGAL::Labeled_dual_contouring;

int main(int argc, char** argv)
{
  const std::string in = argc > 1 ? argv[1] : LDC_EXAMPLE_DATA_DIR "/n27_grains.nrrd";
  const std::string out = argc > 2 ? argv[2] : "n27_grains.mesh";
  try {
    const LDC::IO::Any_label_image_3 image = LDC::IO::read_label_image(in);
    return std::visit([&](const auto& img) {
      const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(img);
      const LDC::Validation_report_3 report = LDC::validate_tetrahedral_mesh_3(mesh, img);
      std::cout << mesh.tetrahedra.size() << " tetrahedra, " << mesh.interface_triangles.size()
                << " interface triangles: " << (report.ok() ? "valid" : "INVALID") << "\n";
      if(!report.ok()) {
        std::cerr << report.text();
        return 1;
      }
      LDC::IO::write_tetrahedral_mesh_3(out, mesh);
      std::cout << "wrote " << out << "\n";
      return 0;
    }, image);
  } catch(const std::exception& e) {
    std::cerr << "mesh_label_image_3: " << e.what() << "\n";
    return 1;
  }
}
