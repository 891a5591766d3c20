// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// CGAL Mesh_3 on this package's topology: the label image is meshed by this package, the mesh
// becomes a Mesh_3 domain (Labeled_dual_contouring_mesh_domain_3, junction curves as protected
// features), and CGAL::make_mesh_3 meshes that domain with Mesh_criteria_3, optionally followed
// by CGAL's perturber and exuder. The C3t3 is written with CGAL's medit writer and judged by this
// package's validator (its default, mesher-neutral checks) against the image.
// Usage: mesh_with_mesh_3_plugin [IMAGE] [-o OUT.mesh] [--size S] [--same-patch] [--max-vertices N]
//                                [--optimise]
//   S: edge, facet and cell size in voxels (default 2; at 3, on the default input, Mesh_3 leaves
//   non-manifold vertices on the box faces, which the validator reports); --same-patch: the facet
//   criterion facet_topology(FACET_VERTICES_ON_SAME_SURFACE_PATCH), which refines facets bridging
//   two label pairs (it removed the non-manifold vertices and edges on five of six small
//   polycrystals, but can refine without end: see cgal_interoperation.md; Mesh_3 is then stopped
//   at 2 vertices per voxel unless --max-vertices N says otherwise, 0 for no limit); --optimise:
//   perturb_mesh_3 then exude_mesh_3 after make_mesh_3 (10 s each at most).
//   Prints "verdict: VALID" or "verdict: INVALID"; exit status 1 when INVALID or on an error.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Labeled_dual_contouring_mesh_domain_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/c3t3_conversion.h>
#include <CGAL/Labeled_dual_contouring/internal/located_grains_3.h>
#include <CGAL/Labeled_dual_contouring/validate_mesh_complex_3.h>

#include <CGAL/IO/File_medit.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h> // also CGAL::perturb_mesh_3 and CGAL::exude_mesh_3 (CGAL 5.5's
                              // exude_mesh_3.h does not compile when included before it)

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <variant>

namespace LDC = CGAL::Labeled_dual_contouring;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef LDC::Labeled_dual_contouring_mesh_domain_3<K> Mesh_domain;
typedef CGAL::Mesh_triangulation_3<Mesh_domain>::type Tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Tr, Mesh_domain::Corner_index, Mesh_domain::Curve_index> C3t3;
typedef CGAL::Mesh_criteria_3<Tr> Mesh_criteria;

namespace {

void print_quality(const char* when, const C3t3& c3t3)
{
  LDC::Mesh_statistics_3 q;
  LDC::compute_mesh_quality_3(LDC::from_c3t3(c3t3), q);
  std::printf("%s: %zu tetrahedra in the complex, dihedral angles %.2f .. %.2f degrees\n", when,
              std::size_t(c3t3.number_of_cells_in_complex()), q.min_dihedral.min, q.max_dihedral.max);
}

template <class Image>
int run(const Image& image, const std::string& out, double size, bool same_patch, std::size_t max_vertices, bool optimise)
{
  // The domain: our mesh of the image, point location for the subdomain index, and the junction
  // curves, which make_mesh_3 protects (features are on by default for a domain that has them).
  const Mesh_domain domain = LDC::make_labeled_dual_contouring_mesh_domain_3(image);
  std::printf("our mesh: %zu tetrahedra, %zu junction polylines given to Mesh_3 as features\n",
              domain.mesh().tetrahedra.size(), domain.junction_polylines().size());

  const double h = std::min({image.spacing()[0], image.spacing()[1], image.spacing()[2]});
  namespace p = CGAL::parameters;
  const Mesh_criteria criteria(p::edge_size = size * h, p::facet_angle = 25, p::facet_size = size * h,
                               p::facet_distance = 0.25 * size * h, p::cell_radius_edge_ratio = 3,
                               p::cell_size = size * h,
                               p::facet_topology = same_patch ? CGAL::FACET_VERTICES_ON_SAME_SURFACE_PATCH
                                                              : CGAL::FACET_VERTICES_ON_SURFACE);
  // CGAL 5.5's undocumented mesh_3_options bound the refinement (0: no bound).
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(), p::no_exude(),
                                      p::mesh_3_options(p::maximal_number_of_vertices = max_vertices,
                                                        p::pointer_to_error_code = &error));
  if(error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED)
    std::printf("make_mesh_3 stopped at %zu vertices, unfinished\n", max_vertices);
  print_quality("make_mesh_3", c3t3);
  if(optimise) {
    CGAL::perturb_mesh_3(c3t3, domain, p::time_limit = 10);
    print_quality("perturb_mesh_3", c3t3);
    CGAL::exude_mesh_3(c3t3, p::time_limit = 10);
    print_quality("exude_mesh_3", c3t3);
  }

  if(!out.empty()) { // CGAL's writer, into a temporary file renamed on success
    const std::string tmp = out + ".tmp";
    std::ofstream os(tmp);
    CGAL::IO::output_to_medit(os, c3t3);
    os.close();
    if(!os || std::rename(tmp.c_str(), out.c_str()) != 0) {
      std::remove(tmp.c_str());
      std::cerr << "mesh_with_mesh_3_plugin: cannot write " << out << "\n";
      return 1;
    }
    std::printf("wrote %s\n", out.c_str());
  }

  // Mesh_3 meshes the topology of our mesh, so the mesher-neutral checks must hold: topology per
  // material against the image, manifold vertices and edges, every grain present.
  const LDC::Validation_report_3 report = LDC::validate_tetrahedral_mesh_3(c3t3, image);
  const std::size_t located_lost = LDC::internal::lost_grains_by_location_3(LDC::from_c3t3(c3t3), image, false);
  std::printf("\n%s", report.text().c_str());
  std::printf("lost grains (a voxel centre in a tet of its material): %zu\n", located_lost);
  const bool ok = report.ok() && located_lost == 0;
  std::printf("verdict: %s\n", ok ? "VALID" : "INVALID");
  return ok ? 0 : 1;
}

} // namespace

int main(int argc, char** argv)
{
  std::string in = LDC_EXAMPLE_DATA_DIR "/n27_crop20.nrrd", out = "mesh_with_mesh_3_plugin.mesh";
  double size = 2;
  bool optimise = false, same_patch = false, max_vertices_given = false;
  std::size_t max_vertices = 0;
  for(int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if(a == "-o" && i + 1 < argc) out = argv[++i];
    else if(a == "--size" && i + 1 < argc) size = std::stod(argv[++i]);
    else if(a == "--optimise") optimise = true;
    else if(a == "--same-patch") same_patch = true;
    else if(a == "--max-vertices" && i + 1 < argc) { max_vertices = std::stoul(argv[++i]); max_vertices_given = true; }
    else if(!a.empty() && a[0] == '-') {
      std::cerr << "usage: mesh_with_mesh_3_plugin [IMAGE] [-o OUT.mesh] [--size S] [--same-patch] [--max-vertices N] [--optimise]\n";
      return 2;
    } else in = a;
  }
  try {
    const LDC::IO::Any_label_image_3 image = LDC::IO::read_label_image(in);
    std::printf("%s; Mesh_3 edge/facet/cell size %g voxels, facet distance %g%s%s\n", in.c_str(), size, 0.25 * size,
                same_patch ? ", facet vertices on the same surface patch" : "", optimise ? ", then perturb + exude" : "");
    if(same_patch && !max_vertices_given)
      max_vertices = std::visit([](const auto& img) { return 2 * img.data().size(); }, image);
    return std::visit([&](const auto& img) { return run(img, out, size, same_patch, max_vertices, optimise); }, image);
  } catch(const std::exception& e) {
    std::cerr << "mesh_with_mesh_3_plugin: " << e.what() << "\n";
    return 1;
  }
}
