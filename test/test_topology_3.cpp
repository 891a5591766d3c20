// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The 3D mesher judged by the independent validator on sweeps of labelings: every 2-material
// 2x2x2 grid, random 2x2x2 grids with 3 to 8 materials, random 4^3 and 6^3 grids, implicit
// phantoms of known topology and a small Voronoi polycrystal, with the background meshed and not.
// A failure prints the seed, the labeling, and a shrunk labeling that still fails.

#include <CGAL/Labeled_dual_contouring/IO/read_medit_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <gtest/gtest.h>

#include "topology_sweep_3.h"

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
typedef LDC::Labeled_image_3<std::uint16_t> Image;
typedef LDC::Tetrahedral_mesh_3::Point_3 Point_3;

using ldc_test::params;
using ldc_test::run_case;
using ldc_test::sweep_case;
using ldc_test::random_image;

TEST(Topology_3, AllTwoMaterialCells)
{
  int reported = 0, failures = 0;
  for(bool bg : {false, true})
    for(int bits = 0; bits < 256; ++bits) {
      Image img(2, 2, 2);
      for(int c = 0; c < 8; ++c) img.data()[c] = std::uint16_t((bits >> c) & 1);
      failures += !sweep_case(img, bg, "2x2x2 bits " + std::to_string(bits), reported);
    }
  EXPECT_EQ(failures, 0);
}

TEST(Topology_3, OneVoxelThickImages)
{
  // No image cell at all: every cell is a pad cell, and an ambiguous face must still be resolved
  // (the reference is the 2D complex of the faces). Every 2- and 3-material 2x2 square, each axis flat.
  int reported = 0, failures = 0;
  for(int flat = 0; flat < 3; ++flat)
    for(bool bg : {false, true})
      for(int code = 0; code < 81; ++code) {
        std::size_t d[3] = {2, 2, 2};
        d[flat] = 1;
        Image img(d[0], d[1], d[2]);
        int c = code;
        for(int v = 0; v < 4; ++v, c /= 3) img.data()[v] = std::uint16_t(c % 3);
        failures += !sweep_case(img, bg, "thin square, flat axis " + std::to_string(flat), reported);
      }
  EXPECT_EQ(failures, 0);
}

TEST(Topology_3, RandomCellsWithThreeToEightMaterials)
{
  std::mt19937_64 rng(20260401);
  int reported = 0, failures = 0;
  for(int it = 0; it < 20000; ++it) {
    const int materials = 3 + int(rng() % 6);
    const Image img = random_image(2, materials, rng);
    failures += !sweep_case(img, it % 2 == 1, "random 2x2x2 case " + std::to_string(it) + " (seed 20260401)", reported);
  }
  EXPECT_EQ(failures, 0);
}

TEST(Topology_3, RandomSmallGrids)
{
  std::mt19937_64 rng(4242);
  int reported = 0, failures = 0;
  for(int it = 0; it < 300; ++it) {
    const std::size_t n = it < 200 ? 4 : 6;
    const int materials = 2 + int(rng() % 4);
    const Image img = random_image(n, materials, rng);
    failures += !sweep_case(img, it % 2 == 1, "random " + std::to_string(n) + "^3 case " + std::to_string(it) + " (seed 4242)", reported);
  }
  EXPECT_EQ(failures, 0);
}

namespace {
double len(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

// Meshes a phantom, validates, and checks the mesh's own figures against the values known by hand.
template <class F>
void phantom(const char* name, const F& f, std::array<std::size_t, 3> dims, double h, std::array<double, 3> origin,
             const std::vector<std::array<std::int64_t, 3>>& expected) // {label, components, euler}
{
  auto oracle = LDC::make_implicit_labeling_oracle_3(f, dims, {h, h, h}, origin);
  for(bool bg : {false, true}) {
    LDC::Validation_report_3 r;
    std::string what;
    EXPECT_TRUE(run_case(oracle, bg, &what, &r)) << name << " background " << bg << "\n" << what;
    for(const auto& e : expected) {
      if(e[0] == 0 && !bg) continue;
      const LDC::Material_report_3* m = nullptr;
      for(const auto& x : r.materials)
        if(x.label == std::uint32_t(e[0])) m = &x;
      ASSERT_TRUE(m != nullptr) << name << " label " << e[0];
      EXPECT_EQ(m->components, e[1]) << name << " label " << e[0] << " background " << bg;
      EXPECT_EQ(m->euler, e[2]) << name << " label " << e[0] << " background " << bg;
    }
  }
}
} // namespace

TEST(Topology_3, Phantoms)
{
  phantom("ball", [](const Point_3& p) -> std::uint32_t { return len(p.x(), p.y(), p.z()) < 5 ? 1 : 0; },
          {14, 14, 14}, 1, {-6.5, -6.5, -6.5}, {{1, 1, 1}, {0, 1, 2}});
  phantom("shell", [](const Point_3& p) -> std::uint32_t {
            const double r = len(p.x(), p.y(), p.z());
            return (r >= 3.5 && r < 6.5) ? 1 : 0;
          }, {18, 18, 18}, 1, {-8.5, -8.5, -8.5}, {{1, 1, 2}, {0, 2, 3}});
  phantom("torus", [](const Point_3& p) -> std::uint32_t {
            const double q = std::sqrt(p.x() * p.x() + p.y() * p.y()) - 6;
            return q * q + p.z() * p.z() < 2.5 * 2.5 ? 1 : 0;
          }, {22, 22, 12}, 1, {-10.5, -10.5, -5.5}, {{1, 1, 0}, {0, 1, 1}});
  phantom("linked tori", [](const Point_3& p) -> std::uint32_t {
            const double q1 = std::sqrt(p.x() * p.x() + p.y() * p.y()) - 5;
            if(q1 * q1 + p.z() * p.z() < 1.6 * 1.6) return 1;
            const double x = p.x() - 5;
            const double q2 = std::sqrt(x * x + p.z() * p.z()) - 5;
            if(q2 * q2 + p.y() * p.y() < 1.6 * 1.6) return 2;
            return 0;
          }, {48, 30, 30}, 0.5, {-7.75, -7.25, -7.25}, {{1, 1, 0}, {2, 1, 0}, {0, 1, 1}});
  phantom("eight octants", [](const Point_3& p) -> std::uint32_t {
            return 1 + (p.x() > 0 ? 1 : 0) + (p.y() > 0 ? 2 : 0) + (p.z() > 0 ? 4 : 0);
          }, {8, 8, 8}, 1, {-3.5, -3.5, -3.5},
          {{1, 1, 1}, {2, 1, 1}, {3, 1, 1}, {4, 1, 1}, {5, 1, 1}, {6, 1, 1}, {7, 1, 1}, {8, 1, 1}});
}

TEST(Topology_3, SmallVoronoiPolycrystal)
{
  Image img = LDC::voronoi_polycrystal_3({24, 24, 24}, 20, 2026, {0.5, 0.5, 0.5}, {1, 2, 3});
  std::string what;
  EXPECT_TRUE(run_case(img, false, &what)) << "voronoi 24^3 20 grains seed 2026\n" << what;
  // Grain 1 as background: meshed, and not.
  for(auto& x : img.data()) x = x == 1 ? 0 : x;
  for(bool bg : {false, true}) {
    LDC::Validation_report_3 r;
    std::string what;
    EXPECT_TRUE(run_case(img, bg, &what, &r)) << "voronoi with grain 1 as background, mesh_background " << bg << "\n" << what;
    EXPECT_EQ(r.materials.size(), bg ? 20u : 19u);
  }
}

TEST(Topology_3, MeditRoundTripOfTheMesherOutput)
{
  // The package's writer and this reader agree: same arrays back, and still valid.
  Image img = LDC::voronoi_polycrystal_3({10, 9, 8}, 12, 3, {0.1, 0.25, 0.3}, {-1, 0.5, 2});
  for(auto& x : img.data()) x = x == 2 ? 0 : x;
  const auto mesh = LDC::labeled_dual_contouring_3(img, params(false));
  std::stringstream io;
  LDC::IO::write_medit(io, mesh);
  LDC::IO::Medit_read_info_3 info;
  const auto back = LDC::IO::read_medit_mesh_3(io, &info);
  EXPECT_TRUE(info.has_pair_map);
  EXPECT_EQ(back.points, mesh.points);
  EXPECT_EQ(back.tetrahedra, mesh.tetrahedra);
  EXPECT_EQ(back.tetrahedron_materials, mesh.tetrahedron_materials);
  EXPECT_EQ(back.interface_triangles, mesh.interface_triangles);
  EXPECT_EQ(back.triangle_materials, mesh.triangle_materials);
  const auto r = LDC::validate_tetrahedral_mesh_3(back, img, params(false));
  EXPECT_TRUE(r.ok()) << r.text();
}

TEST(Topology_3, AnisotropicSpacingAndOddOrigins)
{
  // Spacings and origins that are not binary fractions: grid points must still be exact and the
  // box planes planar; orientation under stretched cells.
  EXPECT_EQ(ldc_test::anisotropic_sweep(123, 60), 0);
}

TEST(Topology_3, RandomOverlappingBalls)
{
  // Smooth interfaces with real Hermite data (bisection crossings, estimated normals): the QEF
  // minimizers move off the safe positions, which is where inverted tets would come from.
  EXPECT_EQ(ldc_test::overlapping_balls_sweep(8080, 20), 0);
}

TEST(Topology_3, ValidatorCatchesMutationsOfTheMesherOutput)
{
  // The validator on real (non-voxel) meshes: the mesher's output passes, small corruptions fail.
  Image img = LDC::voronoi_polycrystal_3({8, 8, 8}, 6, 9);
  for(auto& x : img.data()) x = x == 1 ? 0 : x;
  const auto mesh = LDC::labeled_dual_contouring_3(img, params(false));
  ASSERT_TRUE(LDC::validate_tetrahedral_mesh_3(mesh, img, params(false)).ok());
  using LDC::Check_3;
  {
    auto m = mesh;
    std::swap(m.tetrahedra[7][1], m.tetrahedra[7][2]);
    EXPECT_EQ(LDC::validate_tetrahedral_mesh_3(m, img, params(false)).count(Check_3::orientation), 1u);
  }
  {
    auto m = mesh;
    m.interface_triangles.erase(m.interface_triangles.begin() + 11);
    m.triangle_materials.erase(m.triangle_materials.begin() + 11);
    const auto r = LDC::validate_tetrahedral_mesh_3(m, img, params(false));
    EXPECT_EQ(r.count(Check_3::interface), 1u) << r.text();
    EXPECT_GE(r.count(Check_3::interface_closed), 1u) << r.text();
  }
  {
    // A crack: one tet gets its own copy of a vertex.
    auto m = mesh;
    m.points.push_back(m.points[m.tetrahedra[100][0]]);
    m.tetrahedra[100][0] = std::uint32_t(m.points.size() - 1);
    const auto r = LDC::validate_tetrahedral_mesh_3(m, img, params(false));
    EXPECT_FALSE(r.ok());
    EXPECT_GE(r.count(Check_3::interface) + r.count(Check_3::boundary), 1u) << r.text();
  }
  {
    // Background meshed judged as if it were not: tets of label 0 are not allowed.
    const auto m = LDC::labeled_dual_contouring_3(img, params(true));
    EXPECT_TRUE(LDC::validate_tetrahedral_mesh_3(m, img, params(true)).ok());
    EXPECT_GE(LDC::validate_tetrahedral_mesh_3(m, img, params(false)).count(Check_3::input), 1u);
    // And the mesh without background judged as if the background were meshed: holes, coverage.
    const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, params(true));
    EXPECT_GE(r.count(Check_3::boundary), 1u);
    EXPECT_EQ(r.count(Check_3::coverage), 1u);
    EXPECT_EQ(r.lost_labels.size(), 1u);
  }
}

TEST(Topology_3, JitteredMesherOutputPassesTheNeutralChecks)
{
  // The mesher's output with every vertex moved by up to 1e-6 voxel (along the box planes on the
  // box), a move undone where it would make a tet non-positive: the mesher-neutral checks still
  // pass; no grid point is a vertex any more, so the lattice grain rule fails for every grain.
  Image img = LDC::voronoi_polycrystal_3({14, 12, 10}, 10, 77, {0.5, 0.7, 0.9}, {0.1, -2, 3});
  for(auto& x : img.data()) x = x == 3 ? 0 : x;
  const auto mesh = LDC::labeled_dual_contouring_3(img, params(false));
  auto m = mesh;
  std::uint64_t s = 99;
  auto rnd = [&s]() { s = s * 6364136223846793005ull + 1442695040888963407ull; return double(s >> 11) / double(1ull << 53) - 0.5; };
  std::array<double, 3> lo, hi;
  for(int d = 0; d < 3; ++d) {
    lo[d] = img.origin()[d] - 0.5 * img.spacing()[d];
    hi[d] = img.origin()[d] + (double(img.dimensions()[d]) - 0.5) * img.spacing()[d];
  }
  for(auto& p : m.points) {
    double c[3] = {p.x(), p.y(), p.z()};
    for(int d = 0; d < 3; ++d)
      if(c[d] != lo[d] && c[d] != hi[d]) c[d] += 2e-6 * img.spacing()[d] * rnd();
    p = LDC::Tetrahedral_mesh_3::Point_3(c[0], c[1], c[2]);
  }
  for(bool changed = true; changed;) {
    changed = false;
    for(const auto& t : m.tetrahedra)
      if(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) != CGAL::POSITIVE)
        for(auto v : t)
          if(m.points[v] != mesh.points[v]) { m.points[v] = mesh.points[v]; changed = true; }
  }
  const auto neutral = params(false).lattice_checks(false);
  const auto r = LDC::validate_tetrahedral_mesh_3(m, img, neutral);
  EXPECT_TRUE(r.ok()) << r.text();
  const auto rl = LDC::validate_tetrahedral_mesh_3(m, img, params(false));
  std::size_t grains = 0;
  for(const auto& mr : rl.materials) grains += mr.grains;
  EXPECT_GT(rl.count(LDC::Check_3::grid_point_grain), grains / 2) << rl.text();
}

TEST(Topology_3, CellSizeTwoSkipsTheReferenceButChecksGeometry)
{
  const Image img = LDC::voronoi_polycrystal_3({12, 12, 12}, 8, 4);
  const auto np = params(false).cell_size(2);
  const auto mesh = LDC::labeled_dual_contouring_3(img, np);
  const auto r = LDC::validate_tetrahedral_mesh_3(mesh, img, np);
  EXPECT_TRUE(r.ok()) << r.text();
  EXPECT_FALSE(r.reference_computed);
  EXPECT_FALSE(r.notes.empty());
}

// ---- Adaptive octree (algorithm.md section 8): the same judge, against the finest reference.

TEST(Topology_3, AdaptiveSweepAtSeveralTolerances)
{
  EXPECT_EQ(ldc_test::adaptive_sweep(8801, 24, {0.5, 0.05, 1e9}), 0);
  EXPECT_EQ(ldc_test::adaptive_sweep(8802, 8, {1e9}, 4), 0);
}

TEST(Topology_3, AdaptiveRandomSmallGridsAndPhantoms)
{
  ldc_test::Sweep_mesher m;
  m.adaptive = true;
  m.tolerance = 1e9;
  ldc_test::Scoped_sweep_mesher scope(m);
  EXPECT_EQ(ldc_test::anisotropic_sweep(124, 20), 0);
  EXPECT_EQ(ldc_test::overlapping_balls_sweep(8081, 8), 0);
}

namespace {
int max_leaf_level(const Image& img, bool bg)
{
  LDC::Mesh_statistics_3 st;
  auto np = params(bg).adaptive(true).approximation_error(1e9).statistics(&st);
  const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(img, np);
  const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(mesh, img, params(bg).adaptive(true));
  EXPECT_TRUE(r.ok()) << r.text();
  return st.max_leaf_level;
}
} // namespace

TEST(Topology_3, AdaptiveMergeRefusedByASmallGrainInsideTheParent)
{
  // 9^3 voxels: 8 image cells per axis, one level-3 parent. A one-voxel grain at the parent's
  // centre (4,4,4) is seen by no corner of it: the merge is refused (Ju et al. centre test), the
  // grain survives. At a corner of the level-1 and level-2 parents, (2,2,2) is no obstacle there.
  Image img(9, 9, 9, {1, 1, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(max_leaf_level(img, false), 3);
  img.set_label(4, 4, 4, 2);
  EXPECT_EQ(max_leaf_level(img, false), 2);
  for(bool bg : {false, true}) {
    const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(img, params(bg).adaptive(true).approximation_error(1e9));
    std::size_t grain = 0;
    for(std::uint32_t m : mesh.tetrahedron_materials) grain += (m == 2);
    EXPECT_GT(grain, 0u);
    const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(mesh, img, params(bg).adaptive(true));
    EXPECT_TRUE(r.ok()) << r.text();
    // Far fewer tets than the uniform mesh of the same image.
    const LDC::Tetrahedral_mesh_3 uni = LDC::labeled_dual_contouring_3(img, params(bg));
    EXPECT_LT(2 * mesh.tetrahedra.size(), uni.tetrahedra.size());
  }
}

namespace {
std::size_t adaptive_count(const LDC::Mesh_statistics_3& st, const std::string& name)
{
  for(const auto& c : st.adaptive_counts)
    if(c.first == name) return c.second;
  ADD_FAILURE() << "no adaptive count " << name;
  return 0;
}
} // namespace

// Split cells away from the box keep only themselves at the finest level (algorithm.md section
// 8, "Split cells next to coarse leaves"): coarse leaves are their neighbours, their rings mix
// split pieces with leaves, every mesh is judged against the finest reference, and the rings that
// fail at safe positions get their leaves split.
TEST(Topology_3, AdaptiveLeavesNextToSplitCells)
{
  std::size_t next_to_coarse = 0;
  for(std::uint64_t seed : {77, 78, 79}) {
    Image img = LDC::voronoi_polycrystal_3({32, 32, 32}, 12, seed);
    // An ambiguous face (a 2 x 2 checkerboard of two grains) in the middle of grain interiors.
    img.set_label(16, 16, 16, 60);
    img.set_label(17, 17, 16, 60);
    img.set_label(17, 16, 16, 61);
    img.set_label(16, 17, 16, 61);
    for(double tol : {0.5, 1e9})
      for(bool bg : {false, true}) {
        LDC::Mesh_statistics_3 st;
        const LDC::Tetrahedral_mesh_3 mesh =
            LDC::labeled_dual_contouring_3(img, params(bg).adaptive(true).approximation_error(tol).statistics(&st));
        const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(mesh, img, params(bg).adaptive(true));
        EXPECT_TRUE(r.ok()) << "seed " << seed << " tolerance " << tol << " background " << bg << "\n" << r.text();
        next_to_coarse += adaptive_count(st, "split_cells_next_to_coarse_leaves");
        for(const auto& t : mesh.tetrahedra)
          ASSERT_EQ(CGAL::orientation(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]), CGAL::POSITIVE);
      }
  }
  EXPECT_GT(next_to_coarse, 0u);
}

TEST(Topology_3, AdaptiveVoronoiWithSmallGrains)
{
  Image img = LDC::voronoi_polycrystal_3({32, 32, 32}, 12, 77);
  img.set_label(10, 11, 12, 40);
  img.set_label(20, 20, 20, 41);
  img.set_label(21, 20, 20, 41);
  for(double tol : {0.5, 1e9}) {
    LDC::Mesh_statistics_3 st;
    const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(img, params(false).adaptive(true).approximation_error(tol).statistics(&st));
    const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(mesh, img, params(false).adaptive(true));
    EXPECT_TRUE(r.ok()) << "tolerance " << tol << "\n" << r.text();
    EXPECT_EQ(r.materials.size(), 14u);
    EXPECT_GT(st.coarse_leaves, 0u);
  }
}

// Leaves that stick out of the image are clipped to it (algorithm.md section 8): odd and prime
// sizes, the far faces coarsen like the near ones, every mesh judged against the finest reference.
TEST(Topology_3, AdaptiveClippedLeavesAtTheFarFaces)
{
  // 13^3 voxels, 12 image cells per axis: the level-4 block (16 cells) clipped to the image is the
  // one image leaf (whole blocks only: 8 cells at most, a staircase of finer leaves beyond).
  const Image one(13, 13, 13, {1, 1, 1}, {0, 0, 0}, 1);
  LDC::Mesh_statistics_3 st;
  const LDC::Tetrahedral_mesh_3 m1 = LDC::labeled_dual_contouring_3(one, params(false).adaptive(true).statistics(&st));
  EXPECT_EQ(st.max_leaf_level, 4);
  const LDC::Validation_report_3 r1 = LDC::validate_tetrahedral_mesh_3(m1, one, params(false).adaptive(true));
  EXPECT_TRUE(r1.ok()) << r1.text();
  // One box leaf and its pad leaves: 4 tets around each of the box's 12 edges and 3 x 4 around
  // the three edges from each box corner to the outside layer.
  EXPECT_LE(m1.tetrahedra.size(), 12u * 4u + 8u * 3u * 4u);
  double vol = 0;
  for(const auto& t : m1.tetrahedra) vol += CGAL::volume(m1.points[t[0]], m1.points[t[1]], m1.points[t[2]], m1.points[t[3]]);
  EXPECT_NEAR(vol, 13.0 * 13.0 * 13.0, 1e-9);

  const std::array<std::size_t, 3> dims[] = {{13, 13, 13}, {17, 31, 7}, {11, 5, 19}, {3, 7, 2}};
  std::uint64_t seed = 5;
  for(const auto& d : dims) {
    Image img = LDC::voronoi_polycrystal_3(d, 6, seed++);
    // One-voxel grains in the far corner and on a far face, where clipped leaves are.
    img.set_label(d[0] - 1, d[1] - 1, d[2] - 1, 50);
    img.set_label(d[0] / 2, d[1] - 1, d[2] / 2, 51);
    for(double tol : {0.5, 1e9})
      for(bool bg : {false, true}) {
        LDC::Mesh_statistics_3 s;
        const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(img, params(bg).adaptive(true).approximation_error(tol).statistics(&s));
        const LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(mesh, img, params(bg).adaptive(true));
        EXPECT_TRUE(r.ok()) << d[0] << "x" << d[1] << "x" << d[2] << " tolerance " << tol << " background " << bg << "\n" << r.text();
        if(d[2] > 2) EXPECT_GT(s.coarse_leaves, 0u) << d[0] << "x" << d[1] << "x" << d[2];
      }
  }
}
