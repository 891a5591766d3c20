// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The 3D validator judged on meshes made by hand (a voxel mesh: every voxel cut into half-voxel
// boxes, each box into 6 Kuhn tetrahedra), valid ones and broken copies; the reference topology
// on 2x2x2 labelings and implicit shapes whose topology is known by hand; the medit reader; the
// Voronoi generator; and `ldcmesh check`.

#include <CGAL/Labeled_dual_contouring/IO/read_medit_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/internal/reference_topology_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
using LDC::Check_3;
typedef LDC::Tetrahedral_mesh_3::Point_3 Point_3;
typedef LDC::Labeled_image_3<std::uint16_t> Image;

namespace {

// Voxel mesh of `img`: lattice coordinates c_k = -0.5 + k/2 (k = 0..2n) per axis, so that grid
// points are lattice points and the voxel box is covered; every half-voxel box lies in one voxel
// and gets its label; 6 Kuhn tets per box (conforming: shared box faces are cut along the same
// diagonal). Interface triangles are found by brute force with a std::map, independently of the
// validator's sort-based matching.
LDC::Tetrahedral_mesh_3 voxel_mesh(const Image& img, bool background)
{
  const auto n = img.dimensions();
  const std::size_t m[3] = {2 * n[0] + 1, 2 * n[1] + 1, 2 * n[2] + 1};
  LDC::Tetrahedral_mesh_3 mesh;
  auto coord = [&](int d, std::size_t k) { return img.origin()[d] + (-0.5 + 0.5 * double(k)) * img.spacing()[d]; };
  for(std::size_t z = 0; z < m[2]; ++z)
    for(std::size_t y = 0; y < m[1]; ++y)
      for(std::size_t x = 0; x < m[0]; ++x) mesh.points.emplace_back(coord(0, x), coord(1, y), coord(2, z));
  auto vid = [&](std::size_t x, std::size_t y, std::size_t z) { return std::uint32_t(x + m[0] * (y + m[1] * z)); };
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for(std::size_t z = 0; z + 1 < m[2]; ++z)
    for(std::size_t y = 0; y + 1 < m[1]; ++y)
      for(std::size_t x = 0; x + 1 < m[0]; ++x) {
        const std::uint32_t l = img.label(x / 2, y / 2, z / 2);
        if(l == 0 && !background) continue;
        for(const auto& p : perms) {
          std::size_t c[3] = {x, y, z};
          std::array<std::uint32_t, 4> t;
          t[0] = vid(c[0], c[1], c[2]);
          for(int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = vid(c[0], c[1], c[2]);
          }
          if(CGAL::orientation(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]) == CGAL::NEGATIVE)
            std::swap(t[2], t[3]);
          mesh.tetrahedra.push_back(t);
          mesh.tetrahedron_materials.push_back(l);
        }
      }
  // Interface: faces by brute force.
  std::map<std::array<std::uint32_t, 3>, std::vector<std::pair<std::uint32_t, int>>> faces;
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
    for(int i = 0; i < 4; ++i) {
      std::array<std::uint32_t, 3> f;
      int c = 0;
      for(int j = 0; j < 4; ++j)
        if(j != i) f[c++] = mesh.tetrahedra[t][j];
      std::sort(f.begin(), f.end());
      faces[f].push_back({std::uint32_t(t), i});
    }
  auto lattice = [&](std::uint32_t v, int d) {
    const std::size_t x = v % m[0], y = (v / m[0]) % m[1], z = v / (m[0] * m[1]);
    return d == 0 ? x : d == 1 ? y : z;
  };
  for(const auto& kv : faces) {
    const auto& f = kv.first;
    std::uint32_t a, b, side_tet;
    int side_local;
    if(kv.second.size() == 1) {
      side_tet = kv.second[0].first;
      side_local = kv.second[0].second;
      a = mesh.tetrahedron_materials[side_tet];
      bool on_box = false;
      for(int d = 0; d < 3; ++d)
        for(std::size_t plane : {std::size_t(0), m[d] - 1})
          if(lattice(f[0], d) == plane && lattice(f[1], d) == plane && lattice(f[2], d) == plane) on_box = true;
      b = on_box ? LDC::outside_label : 0;
    } else {
      const auto t0 = kv.second[0], t1 = kv.second[1];
      const std::uint32_t m0 = mesh.tetrahedron_materials[t0.first], m1 = mesh.tetrahedron_materials[t1.first];
      if(m0 == m1) continue;
      const auto lo = m0 < m1 ? t0 : t1;
      side_tet = lo.first;
      side_local = lo.second;
      a = std::min(m0, m1);
      b = std::max(m0, m1);
    }
    std::array<std::uint32_t, 3> tri = f;
    const std::uint32_t apex = mesh.tetrahedra[side_tet][side_local];
    if(CGAL::orientation(mesh.points[tri[0]], mesh.points[tri[1]], mesh.points[tri[2]], mesh.points[apex]) == CGAL::POSITIVE)
      std::swap(tri[1], tri[2]);
    mesh.interface_triangles.push_back(tri);
    mesh.triangle_materials.push_back({a, b});
  }
  return mesh;
}

Image image_from(std::size_t nx, std::size_t ny, std::size_t nz, const std::vector<int>& labels)
{
  Image img(nx, ny, nz);
  for(std::size_t i = 0; i < labels.size(); ++i) img.data()[i] = std::uint16_t(labels[i]);
  return img;
}

// Block [lo, hi) of label l.
void fill(Image& img, std::array<std::size_t, 3> lo, std::array<std::size_t, 3> hi, std::uint16_t l)
{
  for(std::size_t k = lo[2]; k < hi[2]; ++k)
    for(std::size_t j = lo[1]; j < hi[1]; ++j)
      for(std::size_t i = lo[0]; i < hi[0]; ++i) img.set_label(i, j, k, l);
}

const LDC::Material_report_3* material(const LDC::Validation_report_3& r, std::uint32_t l)
{
  for(const auto& m : r.materials)
    if(m.label == l) return &m;
  return nullptr;
}

std::string show(const LDC::Validation_report_3& r) { return r.text(); }

} // namespace

// ---------------------------------------------------------------- valid hand-made meshes

TEST(Validator_3, UniformBoxVoxelMeshIsValid)
{
  Image img(3, 4, 2, {1.0, 0.5, 2.0}, {1.0, -2.0, 0.25}, 1);
  const auto mesh = voxel_mesh(img, false);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_TRUE(r.ok()) << show(r);
  ASSERT_EQ(r.materials.size(), 1u);
  EXPECT_EQ(r.materials[0].components, 1);
  EXPECT_EQ(r.materials[0].euler, 1); // a box is a ball
  EXPECT_EQ(r.materials[0].reference_components, 1);
  EXPECT_EQ(r.materials[0].reference_euler, 1);
  EXPECT_EQ(r.materials[0].tetrahedra, 3u * 4 * 2 * 8 * 6);
  EXPECT_NEAR(r.mesh_volume, 3 * 1.0 * 4 * 0.5 * 2 * 2.0, 1e-12);
  EXPECT_NEAR(r.box_volume, r.mesh_volume, 1e-12);
  // The box's 6 sides, each half-voxel square cut in 2 triangles: 2 * 4 * (xy + yz + zx) voxel faces.
  EXPECT_EQ(r.number_of_interface_triangles, 2u * 4 * 2 * (3 * 4 + 4 * 2 + 2 * 3));
}

TEST(Validator_3, BlockInShellIsValidWithAndWithoutBackground)
{
  // A 2x2x2 block of 1 inside label 2 inside background 0: nested balls.
  Image img(6, 6, 6, {1, 1, 1}, {0, 0, 0}, 0);
  fill(img, {1, 1, 1}, {5, 5, 5}, 2);
  fill(img, {2, 2, 2}, {4, 4, 4}, 1);
  for(bool bg : {false, true}) {
    const auto mesh = voxel_mesh(img, bg);
    const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::mesh_background(bg));
    EXPECT_TRUE(r.ok()) << "background " << bg << "\n" << show(r);
    const auto* m1 = material(r, 1);
    const auto* m2 = material(r, 2);
    ASSERT_TRUE(m1 && m2);
    EXPECT_EQ(m1->euler, 1);
    EXPECT_EQ(m2->euler, 2); // S^2 x I
    EXPECT_EQ(m2->reference_euler, 2);
    EXPECT_EQ(m1->grains, 1u);
    if(bg) {
      const auto* m0 = material(r, 0);
      ASSERT_TRUE(m0);
      EXPECT_EQ(m0->euler, 2);
      EXPECT_EQ(m0->reference_euler, 2);
      EXPECT_NEAR(r.mesh_volume, r.box_volume, 1e-9);
    } else {
      EXPECT_EQ(material(r, 0), nullptr);
    }
  }
}

// ---------------------------------------------------------------- broken copies must fail

class Broken_mesh_3 : public ::testing::Test
{
protected:
  void SetUp() override
  {
    img = Image(4, 4, 4, {1, 1, 1}, {0, 0, 0}, 1);
    fill(img, {1, 1, 1}, {3, 3, 3}, 2);
    good = voxel_mesh(img, false);
    ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(good, img).ok());
  }
  // Index of a tet of material `m` whose vertices are all away from the box.
  std::size_t interior_tet(std::uint32_t m) const
  {
    for(std::size_t t = 0; t < good.tetrahedra.size(); ++t) {
      if(good.tetrahedron_materials[t] != m) continue;
      bool inner = true;
      for(auto v : good.tetrahedra[t])
        for(int d = 0; d < 3; ++d) inner = inner && good.points[v][d] > 0.6 && good.points[v][d] < 2.4;
      if(inner) return t;
    }
    return good.tetrahedra.size();
  }
  Image img;
  LDC::Tetrahedral_mesh_3 good;
};

TEST_F(Broken_mesh_3, FlippedTetFailsOrientation)
{
  auto mesh = good;
  std::swap(mesh.tetrahedra[17][0], mesh.tetrahedra[17][1]);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.count(Check_3::orientation), 1u) << show(r);
  EXPECT_NE(r.failures[0].find("tet 17"), std::string::npos) << show(r);
}

TEST_F(Broken_mesh_3, FlatTetFailsOrientation)
{
  auto mesh = good;
  mesh.tetrahedra[5][3] = mesh.tetrahedra[5][2];
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_GE(r.count(Check_3::orientation), 1u) << show(r);
}

TEST_F(Broken_mesh_3, RemovedInteriorTetIsAHole)
{
  const std::size_t t = interior_tet(2);
  ASSERT_LT(t, good.tetrahedra.size());
  auto mesh = good;
  mesh.tetrahedra.erase(mesh.tetrahedra.begin() + std::ptrdiff_t(t));
  mesh.tetrahedron_materials.erase(mesh.tetrahedron_materials.begin() + std::ptrdiff_t(t));
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.count(Check_3::boundary), 0u) << show(r);  // neutral: a face against the unmeshed space
  EXPECT_EQ(r.count(Check_3::interface), 4u) << show(r); // expected (2,0) triangles missing
  EXPECT_GE(r.count(Check_3::topology), 1u) << show(r);  // a cavity: chi 1 + 1
  EXPECT_EQ(material(r, 2)->euler, 2);
  // Lattice: the 4 faces of the cavity have no background grid point anywhere near.
  const auto rl = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(rl.count(Check_3::boundary), 4u) << show(rl);
}

TEST_F(Broken_mesh_3, RemovedInteriorTetIsAHoleWhenBackgroundIsMeshed)
{
  Image img0 = img;
  fill(img0, {0, 0, 0}, {4, 4, 4}, 0);
  fill(img0, {1, 1, 1}, {3, 3, 3}, 2);
  auto mesh = voxel_mesh(img0, true);
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, img0, LDC::parameters::mesh_background(true)).ok());
  mesh.tetrahedra.pop_back(); // on the box corner (the last voxel is background)
  mesh.tetrahedron_materials.pop_back();
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img0, LDC::parameters::mesh_background(true));
  EXPECT_GE(r.count(Check_3::boundary), 1u) << show(r);
  EXPECT_EQ(r.count(Check_3::coverage), 1u) << show(r);
}

TEST_F(Broken_mesh_3, DuplicatedTetFails)
{
  auto mesh = good;
  auto t = mesh.tetrahedra[40];
  std::swap(t[0], t[1]);
  std::swap(t[2], t[3]); // same orientation, same vertex set
  mesh.tetrahedra.push_back(t);
  mesh.tetrahedron_materials.push_back(mesh.tetrahedron_materials[40]);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::duplicate), 1u) << show(r);
  EXPECT_GE(r.count(Check_3::face), 1u) << show(r);
  EXPECT_EQ(r.count(Check_3::orientation), 0u) << show(r);
}

TEST_F(Broken_mesh_3, WrongInterfacePairFails)
{
  auto mesh = good;
  std::size_t f = 0;
  while(!(mesh.triangle_materials[f][0] == 1 && mesh.triangle_materials[f][1] == 2)) ++f;
  mesh.triangle_materials[f] = {1, LDC::outside_label};
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
  EXPECT_GE(r.count(Check_3::interface_closed), 1u) << show(r); // material 2's interface is open there
}

TEST_F(Broken_mesh_3, ReversedInterfaceTriangleFailsTheLatticeConventionOnly)
{
  auto mesh = good;
  std::swap(mesh.interface_triangles[3][1], mesh.interface_triangles[3][2]);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
  EXPECT_NE(r.failures[0].find("oriented"), std::string::npos) << show(r);
  // Neutral: either orientation is consistent with the tets on either side.
  EXPECT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, img).ok()) << show(LDC::validate_tetrahedral_mesh_3(mesh, img));
}

TEST_F(Broken_mesh_3, MissingAndExtraInterfaceTrianglesFail)
{
  auto mesh = good;
  mesh.interface_triangles.pop_back();
  mesh.triangle_materials.pop_back();
  auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
  EXPECT_GE(r.count(Check_3::interface_closed), 1u) << show(r);
  mesh = good;
  mesh.interface_triangles.push_back(mesh.interface_triangles[0]); // duplicate
  mesh.triangle_materials.push_back(mesh.triangle_materials[0]);
  r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
  // A face interior to material 2 declared as an interface.
  mesh = good;
  const std::size_t t = interior_tet(2);
  mesh.interface_triangles.push_back({mesh.tetrahedra[t][0], mesh.tetrahedra[t][1], mesh.tetrahedra[t][2]});
  mesh.triangle_materials.push_back({1, 2});
  r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
}

TEST_F(Broken_mesh_3, WrongMaterialFailsLocalityAndTopology)
{
  auto mesh = good;
  const std::size_t t = interior_tet(2);
  mesh.tetrahedron_materials[t] = 1; // a tet of 1 in the middle of the block of 2
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(r.count(Check_3::locality), 1u) << show(r);
  EXPECT_GE(r.count(Check_3::topology), 1u) << show(r);
  EXPECT_GE(r.count(Check_3::interface), 4u) << show(r);
  const auto rn = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(rn.count(Check_3::locality), 0u) << show(rn);
  EXPECT_GE(rn.count(Check_3::topology), 1u) << show(rn); // a second component of 1
  EXPECT_GE(rn.count(Check_3::interface), 4u) << show(rn);
}

TEST_F(Broken_mesh_3, IndexOutOfRangeIsReportedNotCrashed)
{
  auto mesh = good;
  mesh.tetrahedra[0][2] = std::uint32_t(mesh.points.size());
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::input), 1u) << show(r);
}

TEST(Validator_3, PinchedVertexFailsManifoldAndTopology)
{
  // 1 at two opposite corners of a 2x2x2 image: the voxel mesh joins the two voxels of 1 at the
  // image centre (non-manifold), the reference has them apart: 2 components, chi 2.
  Image img = image_from(2, 2, 2, {1, 2, 2, 2, 2, 2, 2, 1});
  const auto mesh = voxel_mesh(img, false);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_FALSE(r.ok());
  EXPECT_GE(r.count(Check_3::manifold_vertex), 1u) << show(r);
  EXPECT_EQ(r.non_manifold_vertices, 1u) << show(r); // the image centre only
  const auto* m1 = material(r, 1);
  ASSERT_TRUE(m1);
  EXPECT_EQ(m1->reference_components, 2);
  EXPECT_EQ(m1->reference_euler, 2);
  EXPECT_EQ(m1->components, 2); // face-connected
  EXPECT_EQ(m1->euler, 1);      // two cubes sharing a point
  EXPECT_GE(r.count(Check_3::topology), 1u);
}

TEST(Validator_3, PinchedEdgeFailsManifoldEdge)
{
  // Two voxels of 1 sharing only an edge (in a 2x2x1 image): the voxel mesh's region 1 is
  // non-manifold along that edge.
  Image img = image_from(2, 2, 1, {1, 2, 2, 1});
  const auto mesh = voxel_mesh(img, false);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_GE(r.count(Check_3::manifold_edge), 1u) << show(r);
  EXPECT_EQ(r.non_manifold_edges, 4u) << show(r); // both materials, 2 half-voxel edges each
}

TEST(Validator_3, MissingGrainAndLabelAreLost)
{
  // Two separate blocks of 1 and a voxel of 3, background 0 around; mesh one block of 1 only.
  Image img(8, 5, 5, {1, 1, 1}, {0, 0, 0}, 0);
  fill(img, {1, 1, 1}, {3, 3, 3}, 1);
  fill(img, {5, 1, 1}, {7, 3, 3}, 1);
  img.set_label(4, 3, 3, 3);
  Image meshed = img;
  fill(meshed, {5, 1, 1}, {7, 3, 3}, 0);
  meshed.set_label(4, 3, 3, 0);
  const auto mesh = voxel_mesh(meshed, false);
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, meshed).ok());
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::lost_grain), 2u) << show(r);
  EXPECT_EQ(r.lost_grains, 2u);
  ASSERT_EQ(r.lost_labels.size(), 1u);
  EXPECT_EQ(r.lost_labels[0], 3u);
  EXPECT_EQ(material(r, 1)->grains, 2u);
  EXPECT_EQ(material(r, 1)->lost_grains, 1u);
  EXPECT_EQ(material(r, 1)->reference_components, 2);
  EXPECT_EQ(material(r, 1)->components, 1);
  // The whole image meshed is valid.
  EXPECT_TRUE(LDC::validate_tetrahedral_mesh_3(voxel_mesh(img, false), img).ok());
}

TEST(Validator_3, ShiftedGridPointIsLostToTheLatticeRuleOnly)
{
  // Lattice: grid points are compared exactly, one ulp off and a one-voxel grain is lost.
  // Neutral: the grain's voxel centre still lies in the tets of its material.
  Image img(3, 3, 3, {0.1, 0.1, 0.1}, {0.3, 0.7, 1.1}, 0);
  img.set_label(1, 1, 1, 5);
  auto mesh = voxel_mesh(img, false);
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, img).ok());
  const Point_3 centre(0.3 + 1.0 * 0.1, 0.7 + 1.0 * 0.1, 1.1 + 1.0 * 0.1);
  for(auto& p : mesh.points)
    if(p == centre) p = Point_3(std::nextafter(p.x(), 1e9), p.y(), p.z());
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(r.count(Check_3::grid_point_grain), 1u) << show(r);
  EXPECT_EQ(r.count(Check_3::lost_grain), 0u) << show(r);
  const auto rn = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_TRUE(rn.ok()) << show(rn);
  EXPECT_EQ(material(rn, 5)->grains, 1u);
  EXPECT_EQ(material(rn, 5)->lost_grains, 0u);
}

TEST(Validator_3, BackgroundFacesMustBeNearTheBackground)
{
  // Mesh of an image with a 0 hole, judged against the image without it.
  Image img(4, 4, 4, {1, 1, 1}, {0, 0, 0}, 1);
  Image holed = img;
  holed.set_label(1, 2, 1, 0);
  const auto mesh = voxel_mesh(holed, false);
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, holed).ok());
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(r.count(Check_3::boundary), 6u * 4 * 2) << show(r); // every face of the voxel cavity
  EXPECT_GE(r.count(Check_3::topology), 1u);
  // Neutral: the cavity is a face against the unmeshed space; its topology gives it away.
  const auto rn = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(rn.count(Check_3::boundary), 0u) << show(rn);
  EXPECT_GE(rn.count(Check_3::topology), 1u) << show(rn);
}

// ---------------------------------------------------------------- meshes from elsewhere: neutral checks

namespace {
// The label-1/label-2 halves of a 4x2x2 image meshed by a mesh that knows nothing of its grid:
// the voxel mesh of the 2x1x1 image with twice the spacing, whose vertices (at -0.5 + k) are no
// grid points and whose tets span two voxels.
struct Coarse_halves
{
  Image fine{4, 2, 2, {1, 1, 1}, {0, 0, 0}, 1};
  LDC::Tetrahedral_mesh_3 mesh;
  Coarse_halves()
  {
    fill(fine, {2, 0, 0}, {4, 2, 2}, 2);
    Image coarse(2, 1, 1, {2, 2, 2}, {0.5, 0.5, 0.5}, 1);
    coarse.set_label(1, 0, 0, 2);
    mesh = voxel_mesh(coarse, false);
  }
};
} // namespace

TEST(Validator_3, CoarseMeshFromElsewherePassesTheNeutralChecksOnly)
{
  Coarse_halves c;
  const auto r = LDC::validate_tetrahedral_mesh_3(c.mesh, c.fine);
  EXPECT_TRUE(r.ok()) << show(r);
  EXPECT_EQ(material(r, 1)->grains, 1u);
  EXPECT_EQ(material(r, 2)->lost_grains, 0u);
  EXPECT_EQ(material(r, 2)->reference_euler, 1);
  const auto rl = LDC::validate_tetrahedral_mesh_3(c.mesh, c.fine, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(rl.count(Check_3::grid_point_grain), 2u) << show(rl);
}

TEST(Validator_3, InterfaceTrianglesInEitherOrientationAndPairOrder)
{
  Coarse_halves c;
  // Every triangle reversed with its pair swapped, and the box triangles named (m, 0): still
  // consistent with the tets on either side.
  auto m = c.mesh;
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    std::swap(m.interface_triangles[f][1], m.interface_triangles[f][2]);
    auto& p = m.triangle_materials[f];
    if(p[1] == LDC::outside_label) p[1] = 0;
    else std::swap(p[0], p[1]);
  }
  auto r = LDC::validate_tetrahedral_mesh_3(m, c.fine);
  EXPECT_TRUE(r.ok()) << show(r);
  EXPECT_GE(LDC::validate_tetrahedral_mesh_3(m, c.fine, LDC::parameters::adaptive(false).lattice_checks(true)).count(Check_3::interface), 1u);
  // Once per side: each (1,2) triangle also given in the other orientation.
  m = c.mesh;
  std::size_t copies = 0;
  for(std::size_t f = 0, nf = m.interface_triangles.size(); f < nf; ++f)
    if(m.triangle_materials[f][1] == 2) {
      m.interface_triangles.push_back({m.interface_triangles[f][0], m.interface_triangles[f][2], m.interface_triangles[f][1]});
      m.triangle_materials.push_back({2, 1});
      ++copies;
    }
  ASSERT_GT(copies, 0u);
  r = LDC::validate_tetrahedral_mesh_3(m, c.fine);
  EXPECT_TRUE(r.ok()) << show(r);
  EXPECT_EQ(LDC::validate_tetrahedral_mesh_3(m, c.fine, LDC::parameters::adaptive(false).lattice_checks(true)).count(Check_3::interface), copies);
  // A second copy in the same orientation, a third copy, a copy naming other materials: fail.
  auto m2 = m;
  m2.interface_triangles.push_back(m.interface_triangles[0]);
  m2.triangle_materials.push_back(m.triangle_materials[0]);
  EXPECT_EQ(LDC::validate_tetrahedral_mesh_3(m2, c.fine).count(Check_3::interface), 1u);
  m2 = m;
  m2.interface_triangles.push_back(m.interface_triangles.back());
  m2.triangle_materials.push_back(m.triangle_materials.back());
  EXPECT_EQ(LDC::validate_tetrahedral_mesh_3(m2, c.fine).count(Check_3::interface), 1u);
  m2 = m;
  m2.triangle_materials.back() = {2, LDC::outside_label};
  r = LDC::validate_tetrahedral_mesh_3(m2, c.fine);
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
  // A box triangle named against a material: not the unmeshed space it faces.
  m2 = c.mesh;
  std::size_t f = 0;
  while(m2.triangle_materials[f][1] != LDC::outside_label) ++f;
  m2.triangle_materials[f][1] = m2.triangle_materials[f][0] == 1 ? 2 : 1;
  r = LDC::validate_tetrahedral_mesh_3(m2, c.fine);
  EXPECT_EQ(r.count(Check_3::interface), 1u) << show(r);
}

TEST(Validator_3, GrainFoundByLocatingItsVoxelCentre)
{
  // One tet of material 2 whose centroid is in a voxel of label 1 but which contains the voxel
  // centre (0,0,0) of the one-voxel grain of 2: found by the exact point location. Moved off that
  // centre, the grain is lost.
  const Image img = image_from(4, 1, 1, {2, 1, 1, 1});
  for(double ax : {-0.5, 0.2}) {
    LDC::Tetrahedral_mesh_3 m;
    m.points = {Point_3(ax, -0.5, -0.5), Point_3(ax, 0.5, 0.5), Point_3(3.4, 0.5, -0.5), Point_3(3.4, -0.5, 0.5)};
    std::array<std::uint32_t, 4> t{0, 1, 2, 3};
    if(CGAL::orientation(m.points[0], m.points[1], m.points[2], m.points[3]) == CGAL::NEGATIVE) std::swap(t[2], t[3]);
    m.tetrahedra = {t};
    m.tetrahedron_materials = {2};
    const auto r = LDC::validate_tetrahedral_mesh_3(m, img);
    ASSERT_TRUE(material(r, 2));
    EXPECT_EQ(material(r, 2)->lost_grains, ax < 0 ? 0u : 1u) << "x " << ax << "\n" << show(r);
    EXPECT_EQ(material(r, 1)->lost_grains, 1u) << show(r); // label 1 has no tet at all
  }
}

TEST_F(Broken_mesh_3, RelabelledGrainIsLostByOverlap)
{
  // The block of 2 meshed as 1: grain of 2 lost, its label too, and 1's topology wrong.
  auto mesh = good;
  for(auto& m : mesh.tetrahedron_materials) m = 1;
  mesh.interface_triangles.clear();
  mesh.triangle_materials.clear();
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_EQ(r.count(Check_3::lost_grain), 1u) << show(r);
  EXPECT_EQ(r.lost_labels, std::vector<std::uint32_t>{2});
  EXPECT_GE(r.count(Check_3::interface), 1u) << show(r); // the box triangles are missing
}

TEST_F(Broken_mesh_3, JitteredVoxelMeshPassesTheNeutralChecks)
{
  // Every vertex moved by up to 1e-6 (along the box planes only on the box): still a valid mesh
  // of the image; no grid point is a vertex any more, so the lattice grain rule fails.
  auto mesh = good;
  std::uint64_t s = 12345;
  auto rnd = [&s]() { s = s * 6364136223846793005ull + 1442695040888963407ull; return double(s >> 11) / double(1ull << 53) - 0.5; };
  for(auto& p : mesh.points) {
    double c[3] = {p.x(), p.y(), p.z()};
    for(int d = 0; d < 3; ++d)
      if(c[d] != -0.5 && c[d] != 3.5) c[d] += 2e-6 * rnd();
    p = Point_3(c[0], c[1], c[2]);
  }
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img);
  EXPECT_TRUE(r.ok()) << show(r);
  const auto rl = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::adaptive(false).lattice_checks(true));
  EXPECT_EQ(rl.count(Check_3::grid_point_grain), 2u) << show(rl);
}

// ---------------------------------------------------------------- the reference topology

namespace {
struct Ref_figures { std::int64_t components, euler; };
Ref_figures ref_of(const LDC::internal::Reference_topology_3& R, std::uint32_t label)
{
  const std::size_t i = R.index_of(label);
  if(i == R.labels.size()) return {0, 0};
  return {R.components[i], R.euler(i)};
}
LDC::internal::Reference_topology_3 ref2(const std::vector<int>& l)
{
  return LDC::internal::reference_topology_3(image_from(2, 2, 2, l));
}
} // namespace

// Corners listed x fastest: (0,0,0) (1,0,0) (0,1,0) (1,1,0) (0,0,1) (1,0,1) (0,1,1) (1,1,1).
TEST(Reference_topology_3, FaceDiagonalPairIsJoined)
{
  // (0,0,0) and (1,1,0) are 1: the z=0 face ties 1 and 2, so its label is 1 and its diagonal c0-c2
  // joins them. The centre is 2 and cones 2's corners: contractible.
  const auto R = ref2({1, 2, 2, 1, 2, 2, 2, 2});
  EXPECT_EQ(ref_of(R, 1).components, 1);
  EXPECT_EQ(ref_of(R, 1).euler, 1);
  EXPECT_EQ(ref_of(R, 2).components, 1);
  EXPECT_EQ(ref_of(R, 2).euler, 1);
  // Every lattice vertex has one label: 8 corners + 1 centre.
  EXPECT_EQ(R.vertices[0] + R.vertices[1], 9);
  // Tets of 2: the centre over each face triangle with three corners 2. Faces x=0, y=0, x=1, y=1
  // each have one corner 1 and a diagonal of 2s (their label), so one such triangle; z=1 has two.
  EXPECT_EQ(R.tetrahedra[0], 0);
  EXPECT_EQ(R.tetrahedra[1], 6);
}

TEST(Reference_topology_3, BodyDiagonalPairIsApart)
{
  const auto R = ref2({1, 2, 2, 2, 2, 2, 2, 1});
  EXPECT_EQ(ref_of(R, 1).components, 2);
  EXPECT_EQ(ref_of(R, 1).euler, 2);
  EXPECT_EQ(ref_of(R, 2).components, 1);
  EXPECT_EQ(ref_of(R, 2).euler, 1);
}

TEST(Reference_topology_3, CentreJoinsOppositeCorners)
{
  // 1 at (0,1,0) and (1,0,1), which share no face; 1 and 3 tie for the centre, which takes 1 and
  // joins them: a path of two edges. (A sweep found the reference counting 0 components here.)
  const auto R = ref2({0, 4, 1, 3, 2, 1, 6, 3});
  EXPECT_EQ(ref_of(R, 1).components, 1);
  EXPECT_EQ(ref_of(R, 1).euler, 1);
  EXPECT_EQ(ref_of(R, 3).components, 1); // (1,1,0)-(1,1,1) is a cell edge
  EXPECT_EQ(ref_of(R, 3).euler, 1);
  EXPECT_EQ(ref_of(R, 0).components, 1);
}

TEST(Reference_topology_3, CheckerboardTiesGoToTheLowerLabel)
{
  // Every face and the centre tie, so they take the lower label, and every face diagonal joins
  // the lower label's corners: it is a cone (chi 1), the other label is 4 isolated corners.
  for(int even : {1, 2}) {
    const int odd = 3 - even;
    std::vector<int> l(8);
    for(int c = 0; c < 8; ++c) l[c] = (((c & 1) + ((c >> 1) & 1) + ((c >> 2) & 1)) % 2 == 0) ? even : odd;
    const auto R = ref2(l);
    EXPECT_EQ(ref_of(R, 1).components, 1) << "even " << even;
    EXPECT_EQ(ref_of(R, 1).euler, 1);
    EXPECT_EQ(ref_of(R, 2).components, 4);
    EXPECT_EQ(ref_of(R, 2).euler, 4);
  }
}

TEST(Reference_topology_3, FaceRuleFallsBackToTheOtherDiagonal)
{
  // z=0 face: (0,0,0)=2, (1,0,0)=1, (0,1,0)=1, (1,1,0)=2; z=1 face all 3. The z=0 face ties 1 and
  // 2 -> label 1, c0,c2 are 2, c1,c3 are 1: diagonal c1-c3 joins the 1s and leaves the 2s apart.
  // The y=0 face (2,1,3,3 in c0..c3) has label 3 and neither diagonal of 3: fixed c0-c2 (2-3).
  const auto R = ref2({2, 1, 1, 2, 3, 3, 3, 3});
  EXPECT_EQ(ref_of(R, 1).components, 1);
  EXPECT_EQ(ref_of(R, 1).euler, 1);
  EXPECT_EQ(ref_of(R, 2).components, 2);
  EXPECT_EQ(ref_of(R, 2).euler, 2);
  EXPECT_EQ(ref_of(R, 3).components, 1); // the z=1 face and the centre
  EXPECT_EQ(ref_of(R, 3).euler, 1);
}

TEST(Reference_topology_3, SingleLabelCellIsTheTwelveTetSplit)
{
  const auto R = ref2({4, 4, 4, 4, 4, 4, 4, 4});
  ASSERT_EQ(R.labels.size(), 1u);
  EXPECT_EQ(R.vertices[0], 9);
  EXPECT_EQ(R.edges[0], 12 + 6 + 8);
  EXPECT_EQ(R.triangles[0], 12 + 12 + 6);
  EXPECT_EQ(R.tetrahedra[0], 12);
  EXPECT_EQ(R.components[0], 1);
}

TEST(Reference_topology_3, DegenerateImagesAreLowerDimensional)
{
  // A 3x1x1 row: a path, and a 2x2x1 square: two triangles.
  const auto row = LDC::internal::reference_topology_3(image_from(3, 1, 1, {1, 1, 1}));
  EXPECT_EQ(row.vertices[0], 3);
  EXPECT_EQ(row.edges[0], 2);
  EXPECT_EQ(row.euler(0), 1);
  const auto sq = LDC::internal::reference_topology_3(image_from(2, 2, 1, {1, 2, 2, 1}));
  EXPECT_EQ(ref_of(sq, 1).components, 1); // ties -> label 1 -> diagonal c0-c2 joins the 1s
  EXPECT_EQ(ref_of(sq, 2).components, 2);
}

namespace {
template <class F>
LDC::internal::Reference_topology_3 ref_implicit(const F& f, std::array<std::size_t, 3> dims, double h,
                                                 std::array<double, 3> origin)
{
  auto oracle = LDC::make_implicit_labeling_oracle_3(f, dims, {h, h, h}, origin);
  return LDC::internal::reference_topology_3(oracle);
}
double len(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }
} // namespace

TEST(Reference_topology_3, BallAndItsComplement)
{
  auto f = [](const Point_3& p) -> std::uint32_t { return len(p.x(), p.y(), p.z()) < 5 ? 1 : 0; };
  const auto R = ref_implicit(f, {14, 14, 14}, 1, {-6.5, -6.5, -6.5});
  EXPECT_EQ(ref_of(R, 1).components, 1);
  EXPECT_EQ(ref_of(R, 1).euler, 1);
  EXPECT_EQ(ref_of(R, 0).components, 1);
  EXPECT_EQ(ref_of(R, 0).euler, 2); // box minus a ball ~ S^2
}

TEST(Reference_topology_3, SphericalShell)
{
  auto f = [](const Point_3& p) -> std::uint32_t {
    const double r = len(p.x(), p.y(), p.z());
    return r < 3.5 ? 2 : (r < 6.5 ? 1 : 0);
  };
  const auto R = ref_implicit(f, {18, 18, 18}, 1, {-8.5, -8.5, -8.5});
  EXPECT_EQ(ref_of(R, 1).components, 1);
  EXPECT_EQ(ref_of(R, 1).euler, 2); // S^2 x I
  EXPECT_EQ(ref_of(R, 2).euler, 1);
  // The same shell with an empty inside: background in two pieces, a ball and a box minus a ball.
  auto g = [](const Point_3& p) -> std::uint32_t {
    const double r = len(p.x(), p.y(), p.z());
    return (r >= 3.5 && r < 6.5) ? 1 : 0;
  };
  const auto G = ref_implicit(g, {18, 18, 18}, 1, {-8.5, -8.5, -8.5});
  EXPECT_EQ(ref_of(G, 0).components, 2);
  EXPECT_EQ(ref_of(G, 0).euler, 1 + 2);
}

TEST(Reference_topology_3, SolidTorus)
{
  auto f = [](const Point_3& p) -> std::uint32_t {
    const double q = std::sqrt(p.x() * p.x() + p.y() * p.y()) - 6;
    return q * q + p.z() * p.z() < 2.5 * 2.5 ? 1 : 0;
  };
  const auto R = ref_implicit(f, {22, 22, 12}, 1, {-10.5, -10.5, -5.5});
  EXPECT_EQ(ref_of(R, 1).components, 1);
  EXPECT_EQ(ref_of(R, 1).euler, 0);
  // Ball minus an unknotted solid torus ~ S^1 v S^2: chi 1 = chi(B) - chi(T) + chi(torus surface).
  EXPECT_EQ(ref_of(R, 0).components, 1);
  EXPECT_EQ(ref_of(R, 0).euler, 1);
}

TEST(Reference_topology_3, LinkedSolidTori)
{
  // Core circles: radius 5 in z=0 about the origin, and radius 5 in y=0 about (5,0,0); they are
  // 5 apart, the tubes have radius 1.6.
  auto f = [](const Point_3& p) -> std::uint32_t {
    const double q1 = std::sqrt(p.x() * p.x() + p.y() * p.y()) - 5;
    if(q1 * q1 + p.z() * p.z() < 1.6 * 1.6) return 1;
    const double x = p.x() - 5;
    const double q2 = std::sqrt(x * x + p.z() * p.z()) - 5;
    if(q2 * q2 + p.y() * p.y() < 1.6 * 1.6) return 2;
    return 0;
  };
  const auto R = ref_implicit(f, {48, 30, 30}, 0.5, {-7.75, -7.25, -7.25});
  for(std::uint32_t l : {1u, 2u}) {
    EXPECT_EQ(ref_of(R, l).components, 1) << l;
    EXPECT_EQ(ref_of(R, l).euler, 0) << l;
  }
  EXPECT_EQ(ref_of(R, 0).components, 1);
  EXPECT_EQ(ref_of(R, 0).euler, 1); // 1 - 0 - 0 + 0 + 0
}

TEST(Reference_topology_3, EightOctantsMeetingAtAPoint)
{
  // The planes x,y,z = 0 lie between grid points: the central cell has 8 labels, its centre and
  // its faces take the lowest; each octant is a block of grid points (a ball), octant 1 also gets
  // the centre through one edge.
  auto f = [](const Point_3& p) -> std::uint32_t {
    return 1 + (p.x() > 0 ? 1 : 0) + (p.y() > 0 ? 2 : 0) + (p.z() > 0 ? 4 : 0);
  };
  const auto R = ref_implicit(f, {8, 8, 8}, 1, {-3.5, -3.5, -3.5});
  ASSERT_EQ(R.labels.size(), 8u);
  for(std::uint32_t l = 1; l <= 8; ++l) {
    EXPECT_EQ(ref_of(R, l).components, 1) << l;
    EXPECT_EQ(ref_of(R, l).euler, 1) << l;
  }
}

TEST(Reference_topology_3, ScalesLinearly)
{
  // 128^3, 300 grains: one pass; every lattice vertex (grid point or cell centre) has one label.
  const auto img = LDC::voronoi_polycrystal_3({128, 128, 128}, 300, 7);
  const auto t0 = std::chrono::steady_clock::now();
  const auto R = LDC::internal::reference_topology_3(img);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::int64_t v = 0;
  for(auto x : R.vertices) v += x;
  EXPECT_EQ(v, 128 * 128 * 128 + 127 * 127 * 127);
  EXPECT_LT(sec, 20.0);
  std::printf("reference topology of 128^3 / 300 grains: %.2f s\n", sec);
}

// ---------------------------------------------------------------- Voronoi generator

TEST(Voronoi_polycrystal_3, DeterministicAndComplete)
{
  const auto a = LDC::voronoi_polycrystal_3({24, 24, 24}, 20, 1);
  const auto b = LDC::voronoi_polycrystal_3({24, 24, 24}, 20, 1);
  const auto c = LDC::voronoi_polycrystal_3({24, 24, 24}, 20, 2);
  EXPECT_EQ(a.data(), b.data());
  EXPECT_NE(a.data(), c.data());
  std::set<std::uint16_t> labels(a.data().begin(), a.data().end());
  EXPECT_EQ(labels.size(), 20u);
  EXPECT_EQ(*labels.begin(), 1);
  EXPECT_EQ(*labels.rbegin(), 20);
}

TEST(Voronoi_polycrystal_3, MatchesBruteForceNearestSeed)
{
  // The bucket search against a scan of all seeds (ties to the lower seed), on an anisotropic grid.
  const std::array<std::size_t, 3> dims{30, 20, 10};
  const std::array<double, 3> sp{1.0, 0.7, 1.9};
  const auto img = LDC::voronoi_polycrystal_3(dims, 37, 11, sp, {3, 4, 5});
  const auto seeds = LDC::voronoi_polycrystal_seeds_3(dims, 37, 11, sp);
  ASSERT_EQ(seeds.size(), 37u);
  std::vector<std::uint32_t> owner(img.number_of_voxels());
  std::vector<char> used(37, 0);
  for(std::size_t k = 0, g = 0; k < dims[2]; ++k)
    for(std::size_t j = 0; j < dims[1]; ++j)
      for(std::size_t i = 0; i < dims[0]; ++i, ++g) {
        const double p[3] = {double(i) * sp[0], double(j) * sp[1], double(k) * sp[2]};
        double best = 1e300;
        for(std::uint32_t s = 0; s < 37; ++s) {
          const double dx = seeds[s][0] - p[0], dy = seeds[s][1] - p[1], dz = seeds[s][2] - p[2];
          const double d2 = dx * dx + dy * dy + dz * dz;
          if(d2 < best) { best = d2; owner[g] = s; }
        }
        used[owner[g]] = 1;
      }
  std::vector<std::uint16_t> rank(37, 0);
  std::uint16_t r = 0;
  for(std::size_t s = 0; s < 37; ++s)
    if(used[s]) rank[s] = ++r;
  std::size_t mismatches = 0;
  for(std::size_t g = 0; g < owner.size(); ++g) mismatches += (img.data()[g] != rank[owner[g]]);
  EXPECT_EQ(mismatches, 0u);
  EXPECT_GE(r, 30);
}

// ---------------------------------------------------------------- medit reader and ldcmesh check

namespace {
std::string to_medit(const LDC::Tetrahedral_mesh_3& mesh, bool with_pairs)
{
  std::ostringstream o;
  o << std::setprecision(17) << "MeshVersionFormatted 1\nDimension 3\nVertices\n" << mesh.points.size() << "\n";
  for(const auto& p : mesh.points) o << p.x() << " " << p.y() << " " << p.z() << " 0\n";
  std::map<std::array<std::uint32_t, 2>, int> ids;
  for(const auto& pr : mesh.triangle_materials) ids.emplace(pr, 0);
  int next = 1;
  for(auto& kv : ids) {
    kv.second = next++;
    if(with_pairs) o << "# pair " << kv.second << " " << kv.first[0] << " " << (kv.first[1] == LDC::outside_label ? std::string("outside") : std::to_string(kv.first[1])) << "\n";
  }
  o << "Triangles\n" << mesh.interface_triangles.size() << "\n";
  for(std::size_t f = 0; f < mesh.interface_triangles.size(); ++f) {
    const auto& t = mesh.interface_triangles[f];
    o << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << " " << ids[mesh.triangle_materials[f]] << "\n";
  }
  o << "Tetrahedra\n" << mesh.tetrahedra.size() << "\n";
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& v = mesh.tetrahedra[t];
    o << v[0] + 1 << " " << v[1] + 1 << " " << v[2] + 1 << " " << v[3] + 1 << " " << mesh.tetrahedron_materials[t] << "\n";
  }
  o << "End\n";
  return o.str();
}

// A minimal uncompressed INRIMAGE-4 file (256-byte header), readable by CGAL's ImageIO.
void write_inr(const std::string& path, const Image& img)
{
  std::ostringstream h;
  const auto n = img.dimensions();
  h << "#INRIMAGE-4#{\nXDIM=" << n[0] << "\nYDIM=" << n[1] << "\nZDIM=" << n[2]
    << "\nVDIM=1\nTYPE=unsigned fixed\nPIXSIZE=16 bits\nSCALE=2**0\nCPU=decm\nVX=" << img.spacing()[0]
    << "\nVY=" << img.spacing()[1] << "\nVZ=" << img.spacing()[2] << "\n";
  std::string header = h.str();
  header.append(256 - 4 - header.size(), '\n');
  header += "##}\n";
  std::ofstream out(path, std::ios::binary);
  out << header;
  out.write(reinterpret_cast<const char*>(img.data().data()), std::streamsize(img.data().size() * 2));
}

int run(const std::string& cmd, std::string* output = nullptr)
{
  const std::string out_file = std::string(LDC_BINARY_DIR) + "/test_validator_3.out." + std::to_string(::getpid());
  const int st = std::system((cmd + " > " + out_file + " 2>&1").c_str());
  if(output) {
    std::ifstream in(out_file);
    std::stringstream ss;
    ss << in.rdbuf();
    *output = ss.str();
  }
  std::remove(out_file.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
} // namespace

TEST(Read_medit_mesh_3, RoundTrip)
{
  Image img(3, 3, 3, {0.1, 0.2, 0.3}, {0.05, 0, -1}, 1);
  img.set_label(1, 1, 1, 2);
  const auto mesh = voxel_mesh(img, false);
  LDC::IO::Medit_read_info_3 info;
  std::istringstream in(to_medit(mesh, true));
  const auto back = LDC::IO::read_medit_mesh_3(in, &info);
  EXPECT_TRUE(info.has_pair_map);
  EXPECT_EQ(back.points, mesh.points); // 17 digits round-trip exactly
  EXPECT_EQ(back.tetrahedra, mesh.tetrahedra);
  EXPECT_EQ(back.tetrahedron_materials, mesh.tetrahedron_materials);
  EXPECT_EQ(back.interface_triangles, mesh.interface_triangles);
  EXPECT_EQ(back.triangle_materials, mesh.triangle_materials);
  EXPECT_TRUE(LDC::validate_tetrahedral_mesh_3(back, img).ok());

  // Without the pair lines, pairs are rebuilt from the tetrahedra.
  std::istringstream in2(to_medit(mesh, false));
  auto bare = LDC::IO::read_medit_mesh_3(in2, &info);
  EXPECT_FALSE(info.has_pair_map);
  std::array<double, 3> lo, hi;
  for(int d = 0; d < 3; ++d) {
    lo[d] = img.origin()[d] - 0.5 * img.spacing()[d];
    hi[d] = img.origin()[d] + 2.5 * img.spacing()[d];
  }
  EXPECT_EQ(LDC::IO::rebuild_triangle_pairs_3(bare, lo, hi), 0u);
  EXPECT_EQ(bare.triangle_materials, mesh.triangle_materials);

  std::istringstream bad("MeshVersionFormatted 1\nDimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n1 2 1 1 1\nEnd\n");
  EXPECT_THROW(LDC::IO::read_medit_mesh_3(bad), std::runtime_error);
  std::istringstream junk("hello");
  EXPECT_THROW(LDC::IO::read_medit_mesh_3(junk), std::runtime_error);
}

TEST(Ldcmesh_check, ExitStatusFollowsTheVerdict)
{
  const std::string dir = std::string(LDC_BINARY_DIR) + "/test_validator_3." + std::to_string(::getpid());
  ASSERT_EQ(run("mkdir -p " + dir), 0);
  Image img(4, 3, 3, {1, 1, 1}, {0, 0, 0}, 1);
  fill(img, {2, 0, 0}, {4, 3, 3}, 2);
  write_inr(dir + "/img.inr", img);
  auto mesh = voxel_mesh(img, false);
  { std::ofstream(dir + "/good.mesh") << to_medit(mesh, true); }
  std::swap(mesh.tetrahedra[3][0], mesh.tetrahedra[3][1]);
  { std::ofstream(dir + "/bad.mesh") << to_medit(mesh, true); }
  const std::string exe = LDC_LDCMESH;
  std::string out;
  EXPECT_EQ(run(exe + " check " + dir + "/good.mesh " + dir + "/img.inr", &out), 0) << out;
  EXPECT_NE(out.find("VALID"), std::string::npos) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/bad.mesh " + dir + "/img.inr --json", &out), 1) << out;
  EXPECT_NE(out.find("\"valid\": false"), std::string::npos) << out;
  EXPECT_NE(out.find("\"orientation\": 1"), std::string::npos) << out;
  // Lattice checks from the file's generator line, or forced either way.
  Coarse_halves c;
  write_inr(dir + "/halves.inr", c.fine);
  std::string coarse = to_medit(c.mesh, true);
  { std::ofstream(dir + "/coarse.mesh") << coarse; }
  coarse.insert(coarse.find('\n') + 1, "# generator ldcmesh lattice\n");
  { std::ofstream(dir + "/coarse_ldc.mesh") << coarse; }
  EXPECT_EQ(run(exe + " check " + dir + "/coarse.mesh " + dir + "/halves.inr", &out), 0) << out;
  EXPECT_NE(out.find("mesher-neutral checks only"), std::string::npos) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/coarse.mesh " + dir + "/halves.inr --lattice", &out), 1) << out;
  EXPECT_NE(out.find("grid_point_grain: 2"), std::string::npos) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/coarse_ldc.mesh " + dir + "/halves.inr", &out), 1) << out;
  EXPECT_NE(out.find("generator ldcmesh lattice"), std::string::npos) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/coarse_ldc.mesh " + dir + "/halves.inr --no-lattice", &out), 0) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/good.mesh", &out), 2) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/good.mesh " + dir + "/img.inr --frobnicate", &out), 2) << out;
  EXPECT_EQ(run(exe + " check " + dir + "/missing.mesh " + dir + "/img.inr", &out), 1) << out;
  EXPECT_NE(out.find("ldcmesh check: "), std::string::npos) << out;
  run("rm -rf " + dir);
}

TEST(Ldcmesh_mesh, ValidatesBeforeWriting)
{
  const std::string dir = std::string(LDC_BINARY_DIR) + "/test_validator_3_mesh." + std::to_string(::getpid());
  ASSERT_EQ(run("mkdir -p " + dir), 0);
  Image img(5, 4, 3, {1, 1, 1}, {0, 0, 0}, 1);
  fill(img, {2, 0, 0}, {5, 4, 3}, 2);
  img.set_label(4, 3, 2, 3);
  write_inr(dir + "/img.inr", img);
  const std::string exe = LDC_LDCMESH;
  std::string out;
  EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/a.mesh", &out), 0) << out;
  EXPECT_NE(out.find("validation: VALID"), std::string::npos) << out;
  std::ifstream written(dir + "/a.mesh");
  std::string first, second;
  std::getline(written, first);
  std::getline(written, second);
  EXPECT_EQ(second, "# generator ldcmesh lattice adaptive") << "the adaptive octree is the default";
  EXPECT_EQ(run(exe + " check " + dir + "/a.mesh " + dir + "/img.inr", &out), 0) << out;
  EXPECT_NE(out.find("mesher-neutral and lattice checks (the file says"), std::string::npos) << out;
  EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/u.mesh --uniform", &out), 0) << out;
  std::ifstream uniform(dir + "/u.mesh");
  std::getline(uniform, first);
  std::getline(uniform, second);
  EXPECT_EQ(second, "# generator ldcmesh lattice");
  EXPECT_EQ(run(exe + " check " + dir + "/u.mesh " + dir + "/img.inr", &out), 0) << out;
  EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/x.mesh --uniform --adaptive", &out), 2) << out;
  EXPECT_NE(out.find("--adaptive and --uniform exclude each other"), std::string::npos) << out;
  EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/b.mesh --json --quiet", &out), 0) << out;
  EXPECT_NE(out.find("\"validation\": {\"valid\": true"), std::string::npos) << out;
  EXPECT_NE(out.find("\"volume_passes\": 0"), std::string::npos) << out;
  // --volume-tolerance: a fraction; refused when not one, and with --uniform.
  EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/v.mesh --volume-tolerance 0 --quiet", &out), 0) << out;
  for(const char* bad : {" --volume-tolerance -0.1", " --volume-tolerance 1", " --volume-tolerance x", " --uniform --volume-tolerance 0.02"}) {
    EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/w.mesh" + bad, &out), 2) << bad << ": " << out;
    EXPECT_NE(out.find("--volume-tolerance"), std::string::npos) << bad << ": " << out;
    EXPECT_FALSE(std::ifstream(dir + "/w.mesh").good()) << bad;
  }
  EXPECT_EQ(run(exe + " mesh " + dir + "/img.inr -o " + dir + "/c.mesh --json --no-check", &out), 0) << out;
  EXPECT_EQ(out.find("\"validation\""), std::string::npos) << out;
  // An invalid mesh (a tet flipped on purpose) is not written, exit status 3; --keep-invalid writes it.
  EXPECT_EQ(run("LDCMESH_INJECT_FAULT=flip-tet " + exe + " mesh " + dir + "/img.inr -o " + dir + "/d.mesh --quiet", &out), 3) << out;
  EXPECT_NE(out.find("INVALID"), std::string::npos) << out;
  EXPECT_NE(out.find("orientation: 1"), std::string::npos) << out;
  EXPECT_FALSE(std::ifstream(dir + "/d.mesh").good());
  EXPECT_EQ(run("LDCMESH_INJECT_FAULT=flip-tet " + exe + " mesh " + dir + "/img.inr -o " + dir + "/e.mesh --quiet --keep-invalid", &out), 3) << out;
  EXPECT_TRUE(std::ifstream(dir + "/e.mesh").good());
  EXPECT_EQ(run(exe + " check " + dir + "/e.mesh " + dir + "/img.inr", &out), 1) << out;
  EXPECT_EQ(run("LDCMESH_INJECT_FAULT=flip-tet " + exe + " mesh " + dir + "/img.inr -o " + dir + "/f.mesh --quiet --no-check", &out), 0) << out;
  run("rm -rf " + dir);
}

TEST(Validator_3, SameReportForAnyNumberOfThreads)
{
  // Failures are merged in chunk order: the report of a broken mesh is the same in parallel.
  const Image img = LDC::voronoi_polycrystal_3({12, 12, 12}, 9, 5);
  auto mesh = voxel_mesh(img, false);
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); t += 997) std::swap(mesh.tetrahedra[t][0], mesh.tetrahedra[t][1]);
  mesh.interface_triangles.resize(mesh.interface_triangles.size() - 50);
  mesh.triangle_materials.resize(mesh.triangle_materials.size() - 50);
  const auto a = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::parallel(false).adaptive(false).lattice_checks(true));
  const auto b = LDC::validate_tetrahedral_mesh_3(mesh, img, LDC::parameters::parallel(true).adaptive(false).lattice_checks(true));
  EXPECT_FALSE(a.ok());
  EXPECT_GE(a.count(Check_3::orientation), 10u);
  EXPECT_EQ(a.text(), b.text());
  EXPECT_EQ(a.json(), b.json());
}
