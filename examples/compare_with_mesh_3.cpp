// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// One label image, four meshes: (a) CGAL Mesh_3 on the image, (b) Mesh_3 with this package's
// domain, (c) this package, (d) this package then CGAL's tetrahedral remeshing with fixed
// interfaces. One table: tets, time, dihedral angles, the validator's verdict.
// Usage: compare_with_mesh_3 [IMAGE | --voronoi N GRAINS] [--size S] [--remesh-length L]
//                            [--no-optimisers] [--manifold] [--same-patch] [--max-vertices N] [--skip-remesh] [--rows abcd]
//                            [--verbose]
//   S: Mesh_3 edge, facet and cell size in voxels (default 2); L: remeshing target edge length
//   in voxels (default 2); --manifold: Mesh_3's manifold() option for (a) and (b); --same-patch:
//   the facet criterion facet_topology(FACET_VERTICES_ON_SAME_SURFACE_PATCH) for (a) and (b)
//   (a facet whose surface vertices lie on two label pairs is refined; it can refine without end,
//   see cgal_interoperation.md, so Mesh_3 is then stopped at 2 vertices per voxel unless
//   --max-vertices N says otherwise; 0: no limit); --voronoi: an
//   N^3 polycrystal (voronoi_polycrystal_3, seed 1) instead of a file; --rows: the meshes to make
//   (e.g. "ab" for the two Mesh_3 runs on a large image; not made by default: "e", Mesh_3 with the
//   domain of our adaptive mesh instead of the factory's improved uniform one, "f", with the domain
//   of the uniform mesh without the improvement, "g", with the domain of the improved adaptive
//   mesh, the one for images too large to improve uniformly); --verbose: the validator's report of
//   every row (components and Euler characteristic per material) after the table.
//   Exit status 1 when (c) or (d) fails the validator.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Labeled_dual_contouring_mesh_domain_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/c3t3_conversion.h>
#include <CGAL/Labeled_dual_contouring/internal/located_grains_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/to_image_3.h>
#include <CGAL/Labeled_dual_contouring/validate_mesh_complex_3.h>

#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_domain_with_polyline_features_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/tetrahedral_remeshing.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <variant>

namespace LDC = CGAL::Labeled_dual_contouring;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
// (a) and (b) share one Mesh_3 instantiation: our domain is used through its CGAL base class.
typedef CGAL::Mesh_domain_with_polyline_features_3<CGAL::Labeled_mesh_domain_3<K>> Mesh_domain;
typedef CGAL::Mesh_triangulation_3<Mesh_domain>::type Tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Tr, Mesh_domain::Corner_index, Mesh_domain::Curve_index> C3t3;
typedef CGAL::Mesh_criteria_3<Tr> Mesh_criteria;
typedef CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K> Remeshing_tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Remeshing_tr, int, int> Remeshing_c3t3;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// The checks that encode this package's lattice construction (the mesh fills the voxel box,
// elements within a voxel cell, grains found at mesh vertices on grid points); Mesh_3 and
// remeshed meshes fail them by design. Lost grains are counted by point location instead.
bool is_lattice_check(LDC::Check_3 c)
{
  return c == LDC::Check_3::boundary || c == LDC::Check_3::interface || c == LDC::Check_3::locality
         || c == LDC::Check_3::coverage || c == LDC::Check_3::lost_grain;
}

struct Row
{
  std::string name;
  std::size_t tets = 0;
  double seconds = 0, min_dihedral = 0, max_dihedral = 0;
  std::size_t lost_grains = 0; // by point location
  LDC::Validation_report_3 report;
};

std::size_t neutral_failures(const LDC::Validation_report_3& r)
{
  std::size_t n = 0;
  for(std::size_t c = 0; c < std::size_t(LDC::Check_3::number_of_checks); ++c)
    if(!is_lattice_check(LDC::Check_3(c))) n += r.failure_counts[c];
  return n;
}

template <class Image>
Row make_row(const std::string& name, const Image& image, const LDC::Tetrahedral_mesh_3& mesh, double seconds,
             const LDC::Validation_report_3& report)
{
  Row r;
  r.name = name;
  r.tets = mesh.tetrahedra.size();
  r.seconds = seconds;
  LDC::Mesh_statistics_3 q;
  LDC::compute_mesh_quality_3(mesh, q);
  r.min_dihedral = q.min_dihedral.min;
  r.max_dihedral = q.max_dihedral.max;
  r.report = report;
  r.lost_grains = LDC::internal::lost_grains_by_location_3(mesh, image, false);
  return r;
}

void print(const std::vector<Row>& rows)
{
  std::printf("| mesher | tets | time [s] | min dihedral | max dihedral | verdict (all checks) | mesher-neutral checks | lost grains (located) | non-manifold vertices / edges | materials with wrong topology |\n");
  std::printf("|---|---:|---:|---:|---:|---|---|---:|---:|---:|\n");
  for(const Row& r : rows) {
    std::size_t wrong = 0;
    for(const auto& m : r.report.materials)
      if(m.has_reference && (m.components != m.reference_components || m.euler != m.reference_euler)) ++wrong;
    const std::size_t neutral = neutral_failures(r.report);
    std::printf("| %s | %zu | %.2f | %.2f | %.2f | %s | %s | %zu | %zu / %zu | %zu |\n", r.name.c_str(), r.tets,
                r.seconds, r.min_dihedral, r.max_dihedral,
                r.report.ok() ? "VALID" : ("INVALID (" + std::to_string(r.report.number_of_failures()) + ")").c_str(),
                neutral == 0 ? "VALID" : ("INVALID (" + std::to_string(neutral) + ")").c_str(), r.lost_grains,
                r.report.non_manifold_vertices, r.report.non_manifold_edges, wrong);
  }
}

template <class Image>
int compare(const Image& image, double size, double remesh_length, bool optimisers, bool manifold,
            bool same_patch, std::size_t max_vertices, const std::string& which, bool verbose)
{
  auto wanted = [&](char r) { return which.find(r) != std::string::npos; };
  const bool remesh = wanted('d');
  bool has_zero = false;
  for(auto l : image.data()) has_zero |= (l == 0);
  const double h = std::min({image.spacing()[0], image.spacing()[1], image.spacing()[2]});
  namespace p = CGAL::parameters;
  const Mesh_criteria criteria(p::edge_size = size * h, p::facet_angle = 25, p::facet_size = size * h,
                               p::facet_distance = 0.25 * size * h, p::cell_radius_edge_ratio = 3,
                               p::cell_size = size * h,
                               p::facet_topology = same_patch ? CGAL::FACET_VERTICES_ON_SAME_SURFACE_PATCH
                                                              : CGAL::FACET_VERTICES_ON_SURFACE);
  // One make_mesh_3 instantiation for every option set (the options are values of one type).
  // A row's name says when Mesh_3 stopped at the vertex limit (CGAL 5.5's undocumented
  // mesh_3_options; the mesh is then what the refinement had reached).
  auto mesh_3 = [&](const Mesh_domain& domain, std::string& name) {
    CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
    C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, manifold ? p::manifold() : p::non_manifold(),
                                        optimisers ? p::perturb() : p::no_perturb(),
                                        optimisers ? p::exude() : p::no_exude(),
                                        p::mesh_3_options(p::maximal_number_of_vertices = max_vertices,
                                                          p::pointer_to_error_code = &error));
    if(error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED)
      name += " (stopped at " + std::to_string(max_vertices) + " vertices)";
    return c3t3;
  };
  std::vector<Row> rows;

  if(wanted('a')) { // (a) Mesh_3 on the image
    const CGAL::Image_3 image_3 = LDC::to_image_3(image);
    CGAL::Random rng(1);
    const double t0 = now();
    const Mesh_domain domain(CGAL::Labeled_mesh_domain_3<K>::create_labeled_image_mesh_domain(image_3, p::p_rng = &rng));
    std::string name = "(a) Mesh_3 on the image";
    const C3t3 c3t3 = mesh_3(domain, name);
    const double t1 = now();
    rows.push_back(make_row(name, image, LDC::from_c3t3(c3t3), t1 - t0,
                                   LDC::validate_tetrahedral_mesh_3(c3t3, image)));
  }
  // Mesh_3 with our domain, built by `make` (the time includes our meshing, any improvement of it
  // and the domain's set-up).
  typedef LDC::Labeled_dual_contouring_mesh_domain_3<K> Our_domain;
  auto our_domain_row = [&](std::string name, auto make) {
    const double t0 = now();
    const Our_domain domain = make();
    const C3t3 c3t3 = mesh_3(domain, name);
    const double t1 = now();
    rows.push_back(make_row(name, image, LDC::from_c3t3(c3t3), t1 - t0, LDC::validate_tetrahedral_mesh_3(c3t3, image)));
  };
  if(wanted('b')) // (b) the factory's domain: the improved uniform mesh
    our_domain_row("(b) Mesh_3, our domain", [&] { return LDC::make_labeled_dual_contouring_mesh_domain_3(image); });
  if(wanted('e')) // (e) the adaptive mesh (not the factory's uniform one)
    our_domain_row("(e) Mesh_3, our adaptive mesh as domain", [&] { return Our_domain(LDC::labeled_dual_contouring_3(image)); });
  if(wanted('g')) // (g) the improved adaptive mesh: for images whose uniform mesh (about 12 tets per voxel) is too large to improve
    our_domain_row("(g) Mesh_3, our improved adaptive mesh as domain",
                   [&] { return Our_domain(LDC::labeled_dual_contouring_3(image, LDC::parameters::improve_quality(true))); });
  if(wanted('f')) // (f) the uniform mesh without the improvement
    our_domain_row("(f) Mesh_3, our unimproved uniform mesh as domain",
                   [&] { return Our_domain(LDC::labeled_dual_contouring_3(image, LDC::parameters::adaptive(false))); });
  if(wanted('c')) { // (c) this package
    const double t0 = now();
    const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(image);
    const double t1 = now();
    rows.push_back(make_row("(c) this package", image, mesh, t1 - t0, LDC::validate_tetrahedral_mesh_3(mesh, image)));
  }
  if(remesh) { // (d) this package, then CGAL's remeshing with the interfaces fixed. to_c3t3 needs the whole
    // box, so label 0 is meshed and then left out of the complex (the remesher skips it).
    const double t0 = now();
    const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(image, LDC::parameters::mesh_background(has_zero));
    Remeshing_c3t3 c3t3;
    LDC::to_c3t3(mesh, c3t3);
    CGAL::tetrahedral_isotropic_remeshing(c3t3, remesh_length * h,
                                          p::remesh_boundaries(false).number_of_iterations(2));
    const double t1 = now();
    const LDC::Tetrahedral_mesh_3 after = LDC::from_c3t3(c3t3);
    rows.push_back(make_row("(d) this package + remeshing", image, after, t1 - t0,
                                   LDC::validate_tetrahedral_mesh_3(after, image)));
  }
  print(rows);
  bool ours_ok = true;
  for(const Row& r : rows) {
    if(verbose) std::printf("\n%s:\n%s", r.name.c_str(), r.report.text().c_str());
    if(r.name[1] == 'c' && !r.report.ok()) ours_ok = false;
    if(r.name[1] == 'd' && (neutral_failures(r.report) != 0 || r.lost_grains != 0 || r.report.count(LDC::Check_3::interface) != 0))
      ours_ok = false;
  }
  if(!ours_ok) {
    std::cerr << "compare_with_mesh_3: this package's meshes fail the validator\n";
    for(const Row& r : rows)
      if(r.name[1] == 'c' || r.name[1] == 'd') std::cerr << r.report.text();
    return 1;
  }
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  std::string in = LDC_EXAMPLE_DATA_DIR "/n27_crop20.nrrd";
  double size = 2, remesh_length = 2;
  bool optimisers = true, manifold = false, same_patch = false, verbose = false, max_vertices_given = false;
  std::size_t max_vertices = 0;
  std::string which = "abcd";
  std::size_t voronoi_n = 0, voronoi_grains = 0;
  for(int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if(a == "--size" && i + 1 < argc) size = std::stod(argv[++i]);
    else if(a == "--remesh-length" && i + 1 < argc) remesh_length = std::stod(argv[++i]);
    else if(a == "--no-optimisers") optimisers = false;
    else if(a == "--manifold") manifold = true;
    else if(a == "--same-patch") same_patch = true;
    else if(a == "--max-vertices" && i + 1 < argc) { max_vertices = std::stoul(argv[++i]); max_vertices_given = true; }
    else if(a == "--skip-remesh") which.erase(std::remove(which.begin(), which.end(), 'd'), which.end());
    else if(a == "--rows" && i + 1 < argc) which = argv[++i];
    else if(a == "--verbose") verbose = true;
    else if(a == "--voronoi" && i + 2 < argc) { voronoi_n = std::stoul(argv[++i]); voronoi_grains = std::stoul(argv[++i]); }
    else if(!a.empty() && a[0] == '-') {
      std::cerr << "usage: compare_with_mesh_3 [IMAGE] [--size S] [--remesh-length L] [--no-optimisers] [--manifold] [--same-patch] [--max-vertices N] [--skip-remesh] [--rows abcd] [--verbose] [--voronoi N GRAINS]\n";
      return 2;
    } else in = a;
  }
  try {
    const LDC::IO::Any_label_image_3 image =
      voronoi_n ? LDC::IO::Any_label_image_3(LDC::voronoi_polycrystal_3({voronoi_n, voronoi_n, voronoi_n}, voronoi_grains, 1))
                : LDC::IO::read_label_image(in);
    if(voronoi_n) in = "Voronoi polycrystal " + std::to_string(voronoi_n) + "^3, " + std::to_string(voronoi_grains) + " grains, seed 1";
    if(same_patch && !max_vertices_given)
      max_vertices = std::visit([](const auto& img) { return 2 * img.data().size(); }, image);
    const std::string limit = max_vertices ? ", at most " + std::to_string(max_vertices) + " vertices" : "";
    std::printf("%s; Mesh_3: edge/facet/cell size %g voxels, facet distance %g, optimisers %s%s%s%s; remeshing: %s\n\n",
                in.c_str(), size, 0.25 * size, optimisers ? "perturb + exude" : "off", manifold ? ", manifold()" : "",
                same_patch ? ", facet vertices on the same surface patch" : "", limit.c_str(),
                which.find('d') != std::string::npos ? ("target " + std::to_string(remesh_length) + " voxels, remesh_boundaries(false)").c_str() : "skipped");
    return std::visit([&](const auto& img) { return compare(img, size, remesh_length, optimisers, manifold, same_patch, max_vertices, which, verbose); }, image);
  } catch(const std::exception& e) {
    std::cerr << "compare_with_mesh_3: " << e.what() << "\n";
    return 1;
  }
}
