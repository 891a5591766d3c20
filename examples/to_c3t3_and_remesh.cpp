// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// This package's mesh, improved inside each material by CGAL's tetrahedral remeshing while the
// interfaces stay exactly ours: labeled_dual_contouring_3, to_c3t3, tetrahedral_isotropic_remeshing
// with remesh_boundaries(false), from_c3t3, and the validator before and after.
// Usage: to_c3t3_and_remesh [IMAGE] [--length L] [--iterations N] [--remesh-background]
//   L: target edge length in voxels (default 2); N: remeshing iterations (default 2).
//   Label 0 (background) is meshed (mesh_background(true), to_c3t3 needs the whole box) and put
//   out of the complex, which CGAL's remesher leaves untouched; --remesh-background relabels it
//   to an unused label for the remeshing and back afterwards, so the background is remeshed too.
//   Prints "verdict: VALID" when both meshes pass the validator and the interfaces are unchanged;
//   exit status 1 otherwise.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/c3t3_conversion.h>
#include <CGAL/Labeled_dual_contouring/internal/located_grains_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <CGAL/tetrahedral_remeshing.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K> Remeshing_tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Remeshing_tr, int, int> C3t3;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// An interface triangle by its coordinates and its two materials, whatever the vertex numbering,
// the vertex order and the pair order: the remesher renumbers vertices, and from_c3t3 orders pairs
// by subdomain index.
typedef std::tuple<std::array<std::array<double, 3>, 3>, std::uint32_t, std::uint32_t> Interface_key;

std::vector<Interface_key> interface_keys(const LDC::Tetrahedral_mesh_3& m)
{
  std::vector<Interface_key> k;
  k.reserve(m.interface_triangles.size());
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    std::array<std::array<double, 3>, 3> p;
    for(int i = 0; i < 3; ++i) {
      const auto& q = m.points[m.interface_triangles[f][i]];
      p[i] = {q.x(), q.y(), q.z()};
    }
    std::sort(p.begin(), p.end());
    const auto& ab = m.triangle_materials[f];
    k.emplace_back(p, std::min(ab[0], ab[1]), std::max(ab[0], ab[1]));
  }
  std::sort(k.begin(), k.end());
  return k;
}

void relabel(LDC::Tetrahedral_mesh_3& m, std::uint32_t from, std::uint32_t to)
{
  for(auto& l : m.tetrahedron_materials)
    if(l == from) l = to;
  for(auto& ab : m.triangle_materials)
    for(auto& l : ab)
      if(l == from) l = to;
}

void print_row(const char* name, const LDC::Tetrahedral_mesh_3& m, double seconds, const LDC::Validation_report_3& r,
               std::size_t located_lost)
{
  LDC::Mesh_statistics_3 q;
  LDC::compute_mesh_quality_3(m, q);
  std::printf("| %s | %zu | %zu | %.2f | %.2f | %.2f | %.3f | %.2f | %s | %zu / %zu | %zu |\n", name, m.tetrahedra.size(),
              m.points.size(), seconds, q.min_dihedral.min, q.max_dihedral.max, q.joe_liu.mean, q.edge_ratio.max,
              r.ok() ? "VALID" : ("INVALID (" + std::to_string(r.number_of_failures()) + ")").c_str(),
              r.non_manifold_vertices, r.non_manifold_edges, located_lost);
}

template <class Image>
int run(const Image& image, double length, int iterations, bool remesh_background)
{
  bool has_zero = false;
  std::uint32_t max_label = 0;
  for(auto l : image.data()) {
    has_zero |= (l == 0);
    max_label = std::max(max_label, std::uint32_t(l));
  }
  const double h = std::min({image.spacing()[0], image.spacing()[1], image.spacing()[2]});
  // to_c3t3 needs tetrahedra filling the box, so the background is meshed when there is one.
  const auto np = LDC::parameters::mesh_background(has_zero);

  const double t0 = now();
  LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(image, np);
  const double t1 = now();
  const LDC::Validation_report_3 before = LDC::validate_tetrahedral_mesh_3(mesh, image, LDC::parameters::mesh_background(has_zero).lattice_checks(true));
  const std::vector<Interface_key> interfaces_before = interface_keys(mesh);
  const std::size_t lost_before = LDC::internal::lost_grains_by_location_3(mesh, image, has_zero);

  // CGAL 5.5's remesher skips subdomain 0, and to_c3t3 leaves material 0 out of the complex.
  // To remesh the background, it gets an unused label for the time of the remeshing.
  const bool relabelled = has_zero && remesh_background;
  const std::uint32_t background_stand_in = max_label + 1;
  LDC::Tetrahedral_mesh_3 input = mesh;
  if(relabelled) relabel(input, 0, background_stand_in);

  const double t2 = now();
  C3t3 c3t3;
  LDC::to_c3t3(input, c3t3);
  namespace p = CGAL::parameters;
  CGAL::tetrahedral_isotropic_remeshing(c3t3, length * h, p::remesh_boundaries(false).number_of_iterations(iterations));
  const double t3 = now();
  // Background cells out of the complex come back as material 0 with mesh_background(true).
  LDC::Tetrahedral_mesh_3 after = LDC::from_c3t3(c3t3, LDC::parameters::mesh_background(has_zero && !relabelled));
  if(relabelled) relabel(after, background_stand_in, 0);
  // A remeshed mesh is no lattice mesh: it is judged by the mesher-neutral checks.
  const LDC::Validation_report_3 report_after = LDC::validate_tetrahedral_mesh_3(after, image, np);
  const bool same_interfaces = interface_keys(after) == interfaces_before;
  const std::size_t lost_after = LDC::internal::lost_grains_by_location_3(after, image, has_zero);

  std::printf("| mesh | tets | vertices | time [s] | min dihedral | max dihedral | mean Joe-Liu | max edge ratio | validator | non-manifold vertices / edges | lost grains (located) |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|\n");
  print_row("labeled_dual_contouring_3 (lattice checks)", mesh, t1 - t0, before, lost_before);
  print_row("+ to_c3t3, remeshing, from_c3t3 (mesher-neutral checks)", after, t3 - t2, report_after, lost_after);
  std::printf("\ninterface triangles: %zu before, %zu after, %s\n", interfaces_before.size(), after.interface_triangles.size(),
              same_interfaces ? "identical (coordinates and material pairs)" : "DIFFERENT");
  const bool ok = before.ok() && report_after.ok() && same_interfaces && lost_before == 0 && lost_after == 0;
  if(!before.ok()) std::cerr << "before remeshing:\n" << before.text();
  if(!report_after.ok()) std::cerr << "after remeshing:\n" << report_after.text();
  std::printf("verdict: %s\n", ok ? "VALID" : "INVALID");
  return ok ? 0 : 1;
}

} // namespace

int main(int argc, char** argv)
{
  std::string in = LDC_EXAMPLE_DATA_DIR "/n27_crop20.nrrd";
  double length = 2;
  int iterations = 2;
  bool remesh_background = false;
  for(int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if(a == "--length" && i + 1 < argc) length = std::stod(argv[++i]);
    else if(a == "--iterations" && i + 1 < argc) iterations = std::stoi(argv[++i]);
    else if(a == "--remesh-background") remesh_background = true;
    else if(!a.empty() && a[0] == '-') {
      std::cerr << "usage: to_c3t3_and_remesh [IMAGE] [--length L] [--iterations N] [--remesh-background]\n";
      return 2;
    } else in = a;
  }
  try {
    const LDC::IO::Any_label_image_3 image = LDC::IO::read_label_image(in);
    std::printf("%s; remeshing: target edge %g voxels, %d iterations, remesh_boundaries(false)%s\n\n", in.c_str(), length,
                iterations, remesh_background ? ", background remeshed too" : "");
    return std::visit([&](const auto& img) { return run(img, length, iterations, remesh_background); }, image);
  } catch(const std::exception& e) {
    std::cerr << "to_c3t3_and_remesh: " << e.what() << "\n";
    return 1;
  }
}
