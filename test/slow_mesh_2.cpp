// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Large sweeps of the 2D mesher against the validator (label "slow").
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/validate_triangle_mesh_2.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <variant>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
namespace P = CGAL::Labeled_dual_contouring::parameters;
using Image = LDC::Labeled_image_2<std::uint8_t>;

namespace {

// Every labeling of an nx x ny grid with `labels` labels (0 included), uniform and adaptive
// (max_cell_size 2 and 4, tolerance 1e9 so that every block the topology rule allows merges).
void exhaustive(std::size_t nx, std::size_t ny, int labels)
{
  std::size_t total = 1;
  for(std::size_t k = 0; k < nx * ny; ++k) total *= std::size_t(labels);
  Image img(nx, ny);
  for(int bg = 0; bg < 2; ++bg)
    for(std::size_t code = 0; code < total; ++code) {
      std::size_t c = code;
      for(std::size_t k = 0; k < nx * ny; ++k, c /= std::size_t(labels)) img.data()[k] = std::uint8_t(c % std::size_t(labels));
      for(std::size_t maxc : {std::size_t(1), std::size_t(2 + 2 * (code % 2))}) {
        const auto np = P::mesh_background(bg != 0).use_qef(code % 5 != 0).max_cell_size(maxc).approximation_error(1e9);
        const auto m = LDC::labeled_dual_contouring_2(img, np);
        const auto r = LDC::validate_triangle_mesh_2(m, img, np);
        ASSERT_TRUE(r.ok()) << nx << "x" << ny << " code " << code << " bg " << bg << " max " << maxc << ": " << r.summary();
        if(bg) ASSERT_NEAR(r.area, double(nx * ny), 1e-9) << code;
      }
    }
}

} // namespace

TEST(Slow_mesh_2, Exhaustive3x3FourLabels) { exhaustive(3, 3, 4); }
TEST(Slow_mesh_2, Exhaustive4x4TwoLabels) { exhaustive(4, 4, 2); }
TEST(Slow_mesh_2, Exhaustive2x4FourLabels) { exhaustive(2, 4, 4); exhaustive(4, 2, 4); }

TEST(Slow_mesh_2, RandomLargeAdaptive)
{
  for(unsigned seed = 1; seed <= 400; ++seed) {
    std::mt19937 rng(seed);
    const std::size_t nx = 8 + rng() % 90, ny = 8 + rng() % 90;
    const int materials = 2 + int(rng() % 12);
    Image img(nx, ny, {0.5 + double(rng() % 4) * 0.25, 0.5 + double(rng() % 3) * 0.5});
    // Voronoi-like grains with a little noise: large homogeneous regions plus thin features.
    std::vector<std::array<double, 3>> sites(std::size_t(3 + rng() % 20));
    for(auto& s : sites) s = {double(rng() % nx), double(rng() % ny), double(rng() % std::uint32_t(materials))};
    const double noise = double(rng() % 4) * 0.02;
    std::uniform_real_distribution<double> u(0, 1);
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i) {
        double best = 1e300;
        std::uint8_t l = 0;
        for(const auto& s : sites) {
          const double d = (double(i) - s[0]) * (double(i) - s[0]) + (double(j) - s[1]) * (double(j) - s[1]);
          if(d < best) { best = d; l = std::uint8_t(s[2]); }
        }
        if(u(rng) < noise) l = std::uint8_t(rng() % std::uint32_t(materials));
        img.set_label(i, j, l);
      }
    const std::size_t cell = 1 + rng() % 3;
    const std::size_t maxc = cell << (rng() % 6);
    const bool bg = rng() % 2 == 0;
    const double tolerances[3] = {0.5, 2, 1e9};
    const double tol = tolerances[rng() % 3];
    const auto np = P::cell_size(cell).max_cell_size(maxc).mesh_background(bg).approximation_error(tol);
    const auto m = LDC::labeled_dual_contouring_2(img, np);
    const auto r = LDC::validate_triangle_mesh_2(m, img, np);
    ASSERT_TRUE(r.ok()) << "seed " << seed << " " << nx << "x" << ny << " cell " << cell << " max " << maxc << " tol " << tol << ": " << r.summary();
    // Adaptive and uniform: the same topology (merges keep every material's topology).
    const auto mu = LDC::labeled_dual_contouring_2(img, P::cell_size(cell).mesh_background(bg));
    const auto ru = LDC::validate_triangle_mesh_2(mu, img, np);
    ASSERT_TRUE(ru.ok()) << "seed " << seed << ru.summary();
    ASSERT_EQ(r.mesh_topology, ru.mesh_topology) << "seed " << seed;
  }
}

TEST(Slow_mesh_2, EveryThirdSliceOfTheSharedVolumes)
{
  const std::string dir = LDC_TEST_DATA_DIR;
  for(const char* file : {"/neper_polycrystals/n100_grains.nrrd", "/labdct_al1050/al1050_grainid.nrrd",
                          "/in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd"}) {
    const auto any = LDC::IO::read_label_image(dir + file);
    std::visit([&](const auto& vol) {
      typedef typename std::decay_t<decltype(vol)>::Label Label;
      const auto& d = vol.dimensions();
      for(std::size_t z = 0; z < d[2]; z += 3) {
        LDC::Labeled_image_2<Label> img(d[0], d[1], {vol.spacing()[0], vol.spacing()[1]});
        for(std::size_t j = 0; j < d[1]; ++j)
          for(std::size_t i = 0; i < d[0]; ++i) img.set_label(i, j, vol.label(i, j, z));
        for(std::size_t maxc : {std::size_t(1), std::size_t(16)}) {
          const auto np = P::max_cell_size(maxc).mesh_background(z % 2 == 0).approximation_error(z % 3 == 0 ? 0.5 : 1e9);
          const auto m = LDC::labeled_dual_contouring_2(img, np);
          const auto r = LDC::validate_triangle_mesh_2(m, img, np);
          ASSERT_TRUE(r.ok()) << file << " z " << z << " max " << maxc << ": " << r.summary();
        }
      }
    }, any);
  }
}

TEST(Slow_mesh_2, RandomSmallAdaptiveAllTolerances)
{
  // 5x5 to 9x9 random images of 2-4 labels, largest blocks 4 and 8 cells: the merge rule on two
  // and three levels, every tolerance of the sweeps, background meshed and not.
  std::size_t coarse = 0;
  for(unsigned seed = 1; seed <= 20000; ++seed) {
    std::mt19937 rng(seed);
    const std::size_t nx = 5 + rng() % 5, ny = 5 + rng() % 5;
    const int labels = 2 + int(rng() % 3);
    Image img(nx, ny);
    // Mostly one label with a few others: the interesting merges are near-homogeneous blocks.
    const std::uint8_t base = std::uint8_t(rng() % std::uint32_t(labels));
    const std::uint32_t p = 1 + rng() % 4;
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i) img.set_label(i, j, rng() % 8 < p ? std::uint8_t(rng() % std::uint32_t(labels)) : base);
    for(double tol : {0.5, 2.0, 1e9}) {
      LDC::Mesh_statistics_2 st;
      const auto np = P::max_cell_size(4 << (seed % 2)).approximation_error(tol).mesh_background(seed % 3 == 0).statistics(&st);
      const auto m = LDC::labeled_dual_contouring_2(img, np);
      const auto r = LDC::validate_triangle_mesh_2(m, img, np);
      ASSERT_TRUE(r.ok()) << "seed " << seed << " tol " << tol << ": " << r.summary();
      coarse += st.coarse_interface_leaves;
    }
  }
  EXPECT_GT(coarse, 10000u);
}
