// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The large 3D sweeps (CTest label "slow"): 100,000 random 2x2x2 labelings with 3 to 8 materials,
// thousands of random 4^3 / 6^3 / 8^3 grids, one-voxel-thick images, Voronoi polycrystals of 20
// to 300 grains, and the real label volumes of test/data, each with the background meshed and
// not. A failure prints the seed, the labeling, and a shrunk labeling failing the same checks.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <gtest/gtest.h>

#include "topology_sweep_3.h"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>
#include <variant>

namespace LDC = CGAL::Labeled_dual_contouring;
typedef LDC::Labeled_image_3<std::uint16_t> Image;

using ldc_test::run_case;
using ldc_test::sweep_case;
using ldc_test::random_image;

TEST(Slow_topology_3, HundredThousandRandomCells)
{
  std::mt19937_64 rng(777);
  int reported = 0, failures = 0;
  for(int it = 0; it < 100000; ++it) {
    const int materials = 3 + int(rng() % 6);
    const Image img = random_image(2, 2, 2, materials, rng);
    failures += !sweep_case(img, it % 2 == 1, "random 2x2x2 case " + std::to_string(it) + " (seed 777)", reported, 5);
  }
  EXPECT_EQ(failures, 0);
}

TEST(Slow_topology_3, RandomGrids)
{
  std::mt19937_64 rng(99);
  int reported = 0, failures = 0;
  for(int it = 0; it < 3000; ++it) {
    const std::size_t n = it < 2000 ? 4 : (it < 2800 ? 6 : 8);
    const int materials = 2 + int(rng() % 4);
    const Image img = random_image(n, n, n, materials, rng);
    failures += !sweep_case(img, it % 2 == 1, "random " + std::to_string(n) + "^3 case " + std::to_string(it) + " (seed 99)", reported, 5);
  }
  EXPECT_EQ(failures, 0);
}

TEST(Slow_topology_3, RandomGridsWithFewMaterialsAndBlobs)
{
  // Smoother labelings than iid noise: each voxel copies a random earlier neighbour half the time.
  std::mt19937_64 rng(31337);
  int reported = 0, failures = 0;
  for(int it = 0; it < 600; ++it) {
    const std::size_t n = 5 + std::size_t(rng() % 4);
    const int materials = 2 + int(rng() % 5);
    Image img(n, n, n);
    for(std::size_t k = 0; k < n; ++k)
      for(std::size_t j = 0; j < n; ++j)
        for(std::size_t i = 0; i < n; ++i) {
          std::uint16_t l = std::uint16_t(rng() % std::uint64_t(materials));
          const int pick = int(rng() % 6);
          if(pick == 0 && i > 0) l = img.label(i - 1, j, k);
          if(pick == 1 && j > 0) l = img.label(i, j - 1, k);
          if(pick == 2 && k > 0) l = img.label(i, j, k - 1);
          img.set_label(i, j, k, l);
        }
    failures += !sweep_case(img, it % 2 == 1, "blobby " + std::to_string(n) + "^3 case " + std::to_string(it) + " (seed 31337)", reported, 5);
  }
  EXPECT_EQ(failures, 0);
}

TEST(Slow_topology_3, OneVoxelThickImages)
{
  // Images with a dimension of 1 have no image cell: every cell is a pad cell.
  std::mt19937_64 rng(5);
  int reported = 0, failures = 0;
  for(int it = 0; it < 600; ++it) {
    const int flat = it % 3;
    std::size_t d[3] = {2 + std::size_t(rng() % 4), 2 + std::size_t(rng() % 4), 2 + std::size_t(rng() % 4)};
    d[flat] = 1;
    const Image img = random_image(d[0], d[1], d[2], 2 + int(rng() % 3), rng);
    failures += !sweep_case(img, it % 2 == 1, "thin case " + std::to_string(it) + " (seed 5)", reported, 5, 1);
  }
  EXPECT_EQ(failures, 0);
}

TEST(Slow_topology_3, VoronoiPolycrystals)
{
  struct Case { std::size_t n; std::size_t grains; std::uint64_t seed; };
  for(const Case c : {Case{24, 20, 1}, Case{32, 50, 2}, Case{40, 100, 3}, Case{48, 200, 4}, Case{56, 300, 5}}) {
    Image img = LDC::voronoi_polycrystal_3({c.n, c.n, c.n}, c.grains, c.seed);
    for(bool bg : {false, true}) {
      if(bg) // grain 1 becomes the background
        for(auto& x : img.data()) x = x == 1 ? 0 : x;
      const auto t0 = std::chrono::steady_clock::now();
      std::string what;
      EXPECT_TRUE(run_case(img, bg, &what, nullptr, true))
          << "voronoi " << c.n << "^3, " << c.grains << " grains, seed " << c.seed << ", background " << bg << "\n" << what;
      std::printf("voronoi %zu^3 %zu grains bg %d: %.2f s\n", c.n, c.grains, int(bg),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
}

namespace {
void real_volume(const std::string& rel)
{
  const std::string path = std::string(LDC_TEST_DATA_DIR) + "/" + rel;
  auto any = LDC::IO::read_label_image(path);
  std::visit([&](const auto& img) {
    for(bool bg : {false, true}) {
      const auto t0 = std::chrono::steady_clock::now();
      LDC::Validation_report_3 r;
      std::string what;
      EXPECT_TRUE(run_case(img, bg, &what, &r, true)) << rel << " background " << bg << "\n" << what;
      std::printf("%s bg %d: %zu tets, %zu materials, %.2f s\n", rel.c_str(), int(bg), r.number_of_tetrahedra,
                  r.materials.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }, any);
}
} // namespace

TEST(Slow_topology_3, LabDctAl1050) { real_volume("labdct_al1050/al1050_grainid.nrrd"); }
TEST(Slow_topology_3, In100CropOriginalIds) { real_volume("in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd"); }
TEST(Slow_topology_3, In100CropConnected) { real_volume("in100_ebsd_crop/smallin100_crop60x80x100_connected406.nrrd"); }
TEST(Slow_topology_3, NeperN100) { real_volume("neper_polycrystals/n100_grains.nrrd"); }
TEST(Slow_topology_3, CleaverMickey) { real_volume("cleaver_mickey/mickey.nrrd"); }
TEST(Slow_topology_3, CgalQuadDomainCube) { real_volume("cgal_quad_domain_cube/quadDomainCube.inr"); }

TEST(Slow_topology_3, AnisotropicSpacingAndOddOrigins)
{
  // Spacings and origins that are not binary fractions: grid points must still be exact and the
  // box planes planar; orientation under stretched cells. Not test_topology_3's seed: new cases.
  EXPECT_EQ(ldc_test::anisotropic_sweep(124, 1000, 5), 0);
}

TEST(Slow_topology_3, RandomOverlappingBalls)
{
  // Smooth interfaces with real Hermite data (bisection crossings, estimated normals): the QEF
  // minimizers move off the safe positions, which is where inverted tets would come from.
  // Not test_topology_3's seed: new cases.
  EXPECT_EQ(ldc_test::overlapping_balls_sweep(8081, 200), 0);
}

// ---- The same sweeps and volumes with the adaptive octree (algorithm.md section 8), judged
// against the finest reference.

namespace {
ldc_test::Sweep_mesher adaptive_mesher(double tolerance, std::size_t max_cell_size = 0)
{
  ldc_test::Sweep_mesher m;
  m.adaptive = true;
  m.tolerance = tolerance;
  m.max_cell_size = max_cell_size;
  return m;
}
} // namespace

TEST(Slow_topology_3, AdaptiveCoarseningSweep)
{
  EXPECT_EQ(ldc_test::adaptive_sweep(9901, 400, {0.5, 0.1, 2.0, 1e9}), 0);
  EXPECT_EQ(ldc_test::adaptive_sweep(9902, 100, {0.5, 1e9}, 2), 0);
  EXPECT_EQ(ldc_test::adaptive_sweep(9903, 100, {1e9}, 4), 0);
}

TEST(Slow_topology_3, AdaptiveRandomGridsAndBalls)
{
  ldc_test::Scoped_sweep_mesher scope(adaptive_mesher(1e9));
  EXPECT_EQ(ldc_test::anisotropic_sweep(125, 300, 5), 0);
  EXPECT_EQ(ldc_test::overlapping_balls_sweep(8082, 100), 0);
}

TEST(Slow_topology_3, AdaptiveVoronoiPolycrystals)
{
  for(double tol : {0.5, 1e9}) {
    ldc_test::Scoped_sweep_mesher scope(adaptive_mesher(tol));
    struct Case { std::size_t n; std::size_t grains; std::uint64_t seed; };
    for(const Case c : {Case{24, 20, 1}, Case{40, 100, 3}, Case{56, 300, 5}}) {
      Image img = LDC::voronoi_polycrystal_3({c.n, c.n, c.n}, c.grains, c.seed);
      for(bool bg : {false, true}) {
        if(bg)
          for(auto& x : img.data()) x = x == 1 ? 0 : x;
        std::string what;
        EXPECT_TRUE(run_case(img, bg, &what, nullptr, true))
            << "adaptive tolerance " << tol << ", voronoi " << c.n << "^3, " << c.grains << " grains, background " << bg
            << "\n" << what;
      }
    }
  }
}

TEST(Slow_topology_3, AdaptiveRealVolumes)
{
  ldc_test::Scoped_sweep_mesher scope(adaptive_mesher(0.5));
  for(const char* rel : {"labdct_al1050/al1050_grainid.nrrd", "in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd",
                         "in100_ebsd_crop/smallin100_crop60x80x100_connected406.nrrd", "neper_polycrystals/n100_grains.nrrd",
                         "cleaver_mickey/mickey.nrrd", "cgal_quad_domain_cube/quadDomainCube.inr"})
    real_volume(rel);
}
