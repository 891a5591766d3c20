// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// CGAL interoperation: to_c3t3 / from_c3t3 round trips, the validator on a C3t3, CGAL's medit
// writer, CGAL's tetrahedral remeshing with fixed interfaces, and Mesh_3 with our domain.

#include <CGAL/Labeled_dual_contouring/Labeled_dual_contouring_mesh_domain_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/c3t3_conversion.h>
#include <CGAL/Labeled_dual_contouring/internal/located_grains_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_mesh_complex_3.h>

#include <CGAL/IO/File_medit.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/tetrahedral_remeshing.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <array>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
using Mesh = LDC::Tetrahedral_mesh_3;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef LDC::Labeled_dual_contouring_mesh_domain_3<K> Domain;
typedef CGAL::Mesh_triangulation_3<Domain>::type Tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index> C3t3;
typedef CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K> Remeshing_tr;
typedef CGAL::Mesh_complex_3_in_triangulation_3<Remeshing_tr, int, int> Remeshing_c3t3;

namespace {

// Tets as (sorted vertices, material, orientation sign); triangles as (rotation starting at the
// smallest id, pair): two meshes on the same vertex numbering are equal iff these multisets are.
typedef std::tuple<std::array<std::uint32_t, 4>, std::uint32_t> Tet_key;
typedef std::tuple<std::array<std::uint32_t, 3>, std::uint32_t, std::uint32_t> Tri_key;

std::vector<Tet_key> tet_keys(const Mesh& m)
{
  std::vector<Tet_key> k;
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    auto s = m.tetrahedra[t];
    std::sort(s.begin(), s.end());
    k.emplace_back(s, m.tetrahedron_materials[t]);
  }
  std::sort(k.begin(), k.end());
  return k;
}

std::vector<Tri_key> tri_keys(const Mesh& m)
{
  std::vector<Tri_key> k;
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    auto r = m.interface_triangles[f];
    while(r[0] > r[1] || r[0] > r[2]) r = {r[1], r[2], r[0]};
    k.emplace_back(r, m.triangle_materials[f][0], m.triangle_materials[f][1]);
  }
  std::sort(k.begin(), k.end());
  return k;
}

// Interface triangles by coordinates (for meshes whose numbering differs).
typedef std::tuple<std::array<std::array<double, 3>, 3>, std::uint32_t, std::uint32_t> Geo_tri;
std::vector<Geo_tri> geo_tris(const Mesh& m)
{
  std::vector<Geo_tri> k;
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    std::array<std::array<double, 3>, 3> p;
    for(int i = 0; i < 3; ++i) {
      const auto& q = m.points[m.interface_triangles[f][i]];
      p[i] = {q.x(), q.y(), q.z()};
    }
    while(p[0] > p[1] || p[0] > p[2]) p = {p[1], p[2], p[0]};
    k.emplace_back(p, m.triangle_materials[f][0], m.triangle_materials[f][1]);
  }
  std::sort(k.begin(), k.end());
  return k;
}

void expect_all_positive(const Mesh& m)
{
  for(const auto& t : m.tetrahedra)
    ASSERT_EQ(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), CGAL::POSITIVE);
}

void expect_same_mesh(const Mesh& a, const Mesh& b)
{
  ASSERT_EQ(a.points.size(), b.points.size());
  for(std::size_t v = 0; v < a.points.size(); ++v) ASSERT_EQ(a.points[v], b.points[v]) << "vertex " << v;
  ASSERT_EQ(a.tetrahedra.size(), b.tetrahedra.size());
  EXPECT_TRUE(tet_keys(a) == tet_keys(b));
  expect_all_positive(b);
  ASSERT_EQ(a.interface_triangles.size(), b.interface_triangles.size());
  EXPECT_TRUE(tri_keys(a) == tri_keys(b)); // vertex order too: the orientation survives
}

std::size_t count_curve_edges(const LDC::internal::Junction_curves_3& J)
{
  std::size_t n = 0;
  for(const auto& l : J.polylines) n += l.size() - 1;
  return n;
}

// An image with background: two materials in a cube of label 0 (a ball and a slab).
LDC::Labeled_image_3<std::uint8_t> image_with_background()
{
  LDC::Labeled_image_3<std::uint8_t> im(12, 10, 9);
  for(std::size_t k = 0; k < 9; ++k)
    for(std::size_t j = 0; j < 10; ++j)
      for(std::size_t i = 0; i < 12; ++i) {
        const double x = double(i) - 4, y = double(j) - 4.5, z = double(k) - 4;
        std::uint8_t l = 0;
        if(x * x + y * y + z * z < 9) l = 1;
        else if(i >= 8 && i <= 10) l = 2;
        im.data()[im.linear_index(i, j, k)] = l;
      }
  return im;
}

// Checks that hold for any conforming multi-material mesh (not the lattice ones; lost grains are
// counted by point location instead, see located_grains_3.h).
bool neutral_ok(const LDC::Validation_report_3& r)
{
  for(LDC::Check_3 c : {LDC::Check_3::input, LDC::Check_3::orientation, LDC::Check_3::duplicate, LDC::Check_3::face,
                        LDC::Check_3::manifold_vertex, LDC::Check_3::manifold_edge, LDC::Check_3::topology,
                        LDC::Check_3::interface_closed})
    if(r.count(c)) return false;
  return true;
}

} // namespace

TEST(C3t3, RoundTripPolycrystalIsExact)
{
  const auto image = LDC::voronoi_polycrystal_3({14, 12, 10}, 9, 3);
  const Mesh mesh = LDC::labeled_dual_contouring_3(image);
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, image).ok());
  C3t3 c3t3;
  LDC::to_c3t3(mesh, c3t3);
  // The TDS is valid (a regular triangulation's is_valid() also asks for regularity, which a
  // mesh of an image has no reason to have).
  EXPECT_TRUE(c3t3.triangulation().tds().is_valid());
  EXPECT_EQ(c3t3.number_of_cells_in_complex(), mesh.tetrahedra.size());
  EXPECT_EQ(c3t3.number_of_facets_in_complex(), mesh.interface_triangles.size());
  const auto J = LDC::internal::junction_curves_3(mesh);
  EXPECT_GT(J.polylines.size(), 12u); // at least the 12 box edges
  EXPECT_EQ(c3t3.number_of_edges_in_complex(), count_curve_edges(J));
  EXPECT_EQ(c3t3.number_of_vertices_in_complex(), J.corners.size());
  // Every subdomain index is a material of the tet, every facet's patch its pair.
  std::map<std::pair<int, int>, std::size_t> patches;
  for(auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    const auto p = c3t3.surface_patch_index(*f);
    const int a = c3t3.is_in_complex(f->first) ? c3t3.subdomain_index(f->first) : 0;
    const auto n = f->first->neighbor(f->second);
    const int b = c3t3.is_in_complex(n) ? c3t3.subdomain_index(n) : 0;
    EXPECT_EQ(p, std::make_pair(std::min(a, b), std::max(a, b)));
    ++patches[p];
  }
  std::map<std::pair<int, int>, std::size_t> expected;
  for(const auto& p : mesh.triangle_materials)
    ++expected[std::make_pair(p[1] == LDC::outside_label ? 0 : int(p[0]), p[1] == LDC::outside_label ? int(p[0]) : int(p[1]))];
  EXPECT_EQ(patches, expected);
  expect_same_mesh(mesh, LDC::from_c3t3(c3t3));
}

TEST(C3t3, RoundTripWithBackgroundIsExact)
{
  const auto image = image_with_background();
  const Mesh mesh = LDC::labeled_dual_contouring_3(image, LDC::parameters::mesh_background(true));
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, image, LDC::parameters::mesh_background(true)).ok());
  std::size_t zero = 0, zero_box = 0;
  for(std::uint32_t l : mesh.tetrahedron_materials) zero += (l == 0);
  for(const auto& p : mesh.triangle_materials) zero_box += (p[0] == 0 && p[1] == LDC::outside_label);
  ASSERT_GT(zero, 0u);
  C3t3 c3t3;
  LDC::to_c3t3(mesh, c3t3);
  // Label 0 is out of the complex, as Mesh_3 and the remesher expect.
  EXPECT_EQ(c3t3.number_of_cells_in_complex(), mesh.tetrahedra.size() - zero);
  EXPECT_EQ(c3t3.number_of_facets_in_complex(), mesh.interface_triangles.size() - zero_box);
  expect_same_mesh(mesh, LDC::from_c3t3(c3t3, LDC::parameters::mesh_background(true)));
  // Without the background: the materials' tets only, background faces as (m, 0).
  const Mesh fg = LDC::from_c3t3(c3t3);
  EXPECT_EQ(fg.tetrahedra.size(), mesh.tetrahedra.size() - zero);
  EXPECT_TRUE(LDC::validate_tetrahedral_mesh_3(fg, image).ok()) << LDC::validate_tetrahedral_mesh_3(fg, image).text();
  // A mesh with holes (unmeshed background) has no triangulation of its box.
  C3t3 other;
  EXPECT_THROW(LDC::to_c3t3(LDC::labeled_dual_contouring_3(image), other), std::invalid_argument);
}

TEST(C3t3, ValidatorAndMeditWriterTakeTheComplex)
{
  const auto image = LDC::voronoi_polycrystal_3({10, 10, 10}, 6, 5);
  const Mesh mesh = LDC::labeled_dual_contouring_3(image);
  C3t3 c3t3;
  LDC::to_c3t3(mesh, c3t3);
  const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(c3t3, image);
  EXPECT_TRUE(r.ok()) << r.text();
  EXPECT_EQ(r.number_of_tetrahedra, mesh.tetrahedra.size());
  // show_patches = true: each facet once, with its patch; CGAL's default writes each twice.
  for(bool show_patches : {true, false}) {
    std::ostringstream os;
    CGAL::IO::output_to_medit(os, c3t3, false, show_patches);
    std::istringstream is(os.str());
    std::string word;
    std::size_t nv = 0, nt = 0, nf = 0;
    while(is >> word) {
      if(word == "Vertices") is >> nv;
      else if(word == "Tetrahedra") is >> nt;
      else if(word == "Triangles") is >> nf;
    }
    EXPECT_EQ(nv, mesh.points.size());
    EXPECT_EQ(nt, mesh.tetrahedra.size());
    EXPECT_EQ(nf, (show_patches ? 1 : 2) * mesh.interface_triangles.size());
  }
}

TEST(C3t3, RemeshingWithFixedBoundariesKeepsTheInterfaces)
{
  const auto image = LDC::voronoi_polycrystal_3({10, 10, 10}, 6, 7);
  const Mesh mesh = LDC::labeled_dual_contouring_3(image);
  Remeshing_c3t3 c3t3;
  LDC::to_c3t3(mesh, c3t3);
  CGAL::tetrahedral_isotropic_remeshing(c3t3, 1.5, CGAL::parameters::remesh_boundaries(false).number_of_iterations(2));
  const Mesh after = LDC::from_c3t3(c3t3);
  EXPECT_NE(after.tetrahedra.size(), mesh.tetrahedra.size()); // it did something
  expect_all_positive(after);
  // The interfaces, box faces included, are the same triangles with the same pairs.
  EXPECT_TRUE(geo_tris(after) == geo_tris(mesh));
  const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(after, image);
  EXPECT_TRUE(neutral_ok(r)) << r.text();
  EXPECT_EQ(LDC::internal::lost_grains_by_location_3(after, image, false), 0u);
  EXPECT_EQ(r.count(LDC::Check_3::interface), 0u);
  EXPECT_EQ(r.count(LDC::Check_3::coverage), 0u);
}

TEST(MeshDomain, LabelsArePointLocationInOurMesh)
{
  const auto image = LDC::voronoi_polycrystal_3({10, 9, 8}, 5, 11);
  const Domain domain = LDC::make_labeled_dual_contouring_mesh_domain_3(image);
  const Mesh& mesh = domain.mesh();
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); t += 7) {
    const auto& T = mesh.tetrahedra[t];
    const K::Point_3 c = CGAL::centroid(mesh.points[T[0]], mesh.points[T[1]], mesh.points[T[2]], mesh.points[T[3]]);
    ASSERT_EQ(domain.material(c), int(mesh.tetrahedron_materials[t])) << "tet " << t;
    const auto in = domain.is_in_domain_object()(c);
    ASSERT_TRUE(bool(in));
    ASSERT_EQ(*in, int(mesh.tetrahedron_materials[t]));
  }
  EXPECT_EQ(domain.material(K::Point_3(-0.6, 1, 1)), 0);
  EXPECT_EQ(domain.material(K::Point_3(1, 1, 7.6)), 0);
  EXPECT_EQ(domain.junction_polylines().size(), LDC::internal::junction_curves_3(mesh).polylines.size());
  // The factory's mesh is the improved uniform one, even when the parameters ask for the adaptive
  // octree or no improvement; the constructor takes any mesh.
  const Mesh uniform = LDC::labeled_dual_contouring_3(image, LDC::parameters::adaptive(false));
  const Mesh improved = LDC::labeled_dual_contouring_3(image, LDC::parameters::adaptive(false).improve_quality(true));
  const Mesh adaptive = LDC::labeled_dual_contouring_3(image);
  ASSERT_LT(adaptive.tetrahedra.size(), uniform.tetrahedra.size());
  ASSERT_NE(improved.tetrahedra, uniform.tetrahedra);
  EXPECT_EQ(mesh.tetrahedra, improved.tetrahedra);
  EXPECT_EQ(mesh.points, improved.points);
  EXPECT_EQ(LDC::make_labeled_dual_contouring_mesh_domain_3(image, LDC::parameters::adaptive(true).improve_quality(false))
                .mesh().tetrahedra,
            improved.tetrahedra);
  EXPECT_EQ(Domain(uniform).mesh().tetrahedra, uniform.tetrahedra);
  EXPECT_EQ(Domain(adaptive).mesh().tetrahedra, adaptive.tetrahedra);
}

TEST(MeshDomain, MakeMesh3KeepsTheGrains)
{
  const auto image = LDC::voronoi_polycrystal_3({12, 12, 12}, 8, 2);
  const Domain domain = LDC::make_labeled_dual_contouring_mesh_domain_3(image);
  namespace p = CGAL::parameters;
  CGAL::Mesh_criteria_3<Tr> criteria(p::edge_size = 1.0, p::facet_angle = 25, p::facet_size = 1.5,
                                     p::facet_distance = 0.3, p::cell_radius_edge_ratio = 3, p::cell_size = 1.5);
  // (p::manifold() does not terminate here: it keeps refining at the triple lines.)
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(), p::no_exude());
  ASSERT_GT(c3t3.number_of_cells_in_complex(), 0u);
  // Every curve of the domain is protected: the complex has curve edges.
  EXPECT_GT(c3t3.number_of_edges_in_complex(), 0u);
  const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(c3t3, image);
  EXPECT_EQ(LDC::internal::lost_grains_by_location_3(LDC::from_c3t3(c3t3), image, false), 0u);
  EXPECT_TRUE(r.lost_labels.empty()) << r.text();
  EXPECT_EQ(r.materials.size(), 8u);
  EXPECT_EQ(r.count(LDC::Check_3::orientation) + r.count(LDC::Check_3::face) + r.count(LDC::Check_3::duplicate), 0u);
  // Mesh_3 at this size does not promise manifold materials: measured, not asserted (see
  // doc/Labeled_dual_contouring/cgal_interoperation.md for the figures; with the improved domain
  // this image gave 10,589 tets, no non-manifold vertex or edge, no topology failure, 2026-12-24).
  std::cout << "Mesh_3 with our domain: " << c3t3.number_of_cells_in_complex() << " tets, non-manifold vertices "
            << r.non_manifold_vertices << ", edges " << r.non_manifold_edges << ", topology failures "
            << r.count(LDC::Check_3::topology) << "\n";
}
