// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_2.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>
#include <CGAL/Labeled_dual_contouring/improve_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_quadtree_2.h>
#include <CGAL/Labeled_dual_contouring/internal/ambiguity_2.h>
#include <CGAL/Labeled_dual_contouring/internal/quadtree_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/validate_triangle_mesh_2.h>

#include <gtest/gtest.h>

#include "progress_events.h"
#include "tbb_threads.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sys/wait.h>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
namespace P = CGAL::Labeled_dual_contouring::parameters;
using Image = LDC::Labeled_image_2<std::uint8_t>;

namespace {

Image make_image(std::size_t nx, std::size_t ny, const std::vector<int>& labels_row_major,
                 std::array<double, 2> spacing = {1, 1}, std::array<double, 2> origin = {0, 0})
{
  Image img(nx, ny, spacing, origin);
  for(std::size_t j = 0; j < ny; ++j)
    for(std::size_t i = 0; i < nx; ++i) img.set_label(i, j, std::uint8_t(labels_row_major[i + nx * j]));
  return img;
}

double box_area(const std::array<std::size_t, 2>& d, const std::array<double, 2>& s)
{ return double(d[0]) * s[0] * double(d[1]) * s[1]; }

// Meshes and validates; returns the report (and the mesh through `out`).
template <class Oracle>
LDC::Triangle_mesh_2_report mesh_and_check(const Oracle& o, const P::Named_parameters& np,
                                           LDC::Triangle_mesh_2* out = nullptr, LDC::Mesh_statistics_2* st = nullptr)
{
  P::Named_parameters q = np;
  LDC::Mesh_statistics_2 local;
  q.statistics(st ? st : &local);
  LDC::Triangle_mesh_2 m = LDC::labeled_dual_contouring_2(o, q);
  auto r = LDC::validate_triangle_mesh_2(m, o, q);
  if(out) *out = std::move(m);
  return r;
}

std::uint32_t topo(const std::vector<LDC::Material_topology_2>& t, std::uint32_t material, long* euler)
{
  for(const auto& x : t)
    if(x.material == material) {
      *euler = x.euler_characteristic;
      return std::uint32_t(x.components);
    }
  *euler = 0;
  return 0;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Cases and the diagonal rule, worked out by hand from the paper's definitions.

TEST(Ambiguity_2, EightCases)
{
  using LDC::internal::classify_quad_2;
  using LDC::internal::quad_centre_label_2;
  using C = LDC::Quad_case_2;
  struct Row { std::uint32_t c[4]; C expected; std::uint32_t centre; bool ambiguous; };
  const Row rows[] = {
    {{3, 3, 3, 3}, C::case_1, 3, false},
    {{1, 1, 1, 2}, C::case_2_1, 1, false},
    {{1, 1, 2, 2}, C::case_2_1, 1, false},
    {{2, 5, 2, 5}, C::case_2_2_1, 2, true},
    {{5, 2, 5, 2}, C::case_2_2_1, 2, true},
    {{1, 1, 2, 3}, C::case_3_1, 1, false},
    {{4, 1, 4, 3}, C::case_3_2_1, 4, true},
    {{1, 7, 2, 7}, C::case_3_2_1, 7, true},
    {{1, 2, 3, 4}, C::case_4, 1, false},
  };
  for(const Row& r : rows) {
    EXPECT_EQ(quad_centre_label_2(r.c), r.centre) << r.c[0] << r.c[1] << r.c[2] << r.c[3];
    EXPECT_EQ(classify_quad_2(r.c, quad_centre_label_2(r.c)), r.expected) << r.c[0] << r.c[1] << r.c[2] << r.c[3];
    EXPECT_EQ(LDC::internal::quad_is_ambiguous_2(r.c), r.ambiguous);
  }
  // The two cases the indicator argmax never produces, with another centre label.
  const std::uint32_t two[4] = {2, 5, 2, 5}, three[4] = {4, 1, 4, 3};
  EXPECT_EQ(classify_quad_2(two, 5), C::case_2_2_2);
  EXPECT_EQ(classify_quad_2(three, 1), C::case_3_2_2);
  // Diagonal: along the centre material; the fixed rule c0-c2 otherwise.
  const std::uint32_t a[4] = {5, 2, 5, 2}, b[4] = {1, 7, 2, 7};
  EXPECT_EQ(LDC::internal::quad_diagonal_2(a, 2), 1);
  EXPECT_EQ(LDC::internal::quad_diagonal_2(b, 7), 1);
  EXPECT_EQ(LDC::internal::quad_diagonal_2(three, 4), 0);
  EXPECT_EQ(LDC::internal::quad_diagonal_2(three, 1), 0);
}

// ---------------------------------------------------------------------------------------------
// Counts worked out by hand.

TEST(Mesh_2, SingleCellByHand)
{
  // 2x2 pixels, one material: one image cell, 8 pad cells. Triangles: 4 interior cell edges x 2,
  // and one per grid-point-to-outside edge (8). Vertices: 4 grid points + 9 minimizers.
  // Interface: the 8 outside edges give 8 segments around the rectangle.
  const Image img = make_image(2, 2, {1, 1, 1, 1});
  LDC::Triangle_mesh_2 m;
  LDC::Mesh_statistics_2 st;
  const auto r = mesh_and_check(img, P::default_values(), &m, &st);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(m.triangles.size(), 16u);
  EXPECT_EQ(m.points.size(), 13u);
  EXPECT_EQ(m.interface_segments.size(), 8u);
  for(const auto& sm : m.segment_materials) {
    EXPECT_EQ(sm[0], 1u);
    EXPECT_EQ(sm[1], LDC::outside_label);
  }
  EXPECT_NEAR(r.area, 4.0, 1e-12);
  EXPECT_EQ(st.cells_by_case[0], 1u);
  EXPECT_EQ(st.pad_cells, 8u);
  // The rectangle corners are mesh vertices: the corner pads' minimizers.
  int corners = 0;
  for(const auto& p : m.points)
    if((p.x() == -0.5 || p.x() == 1.5) && (p.y() == -0.5 || p.y() == 1.5)) ++corners;
  EXPECT_EQ(corners, 4);
}

TEST(Mesh_2, CheckerCellIsSplitAlongLowerLabel)
{
  // 1 2 / 2 1 (row j=0 is "1 2"): corners c0=1, c1=2, c2=1, c3=2: case 2-2-1, material 1 joined.
  const Image img = make_image(2, 2, {1, 2, 2, 1});
  LDC::Triangle_mesh_2 m;
  LDC::Mesh_statistics_2 st;
  const auto r = mesh_and_check(img, P::default_values(), &m, &st);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(st.split_quads, 1u);
  EXPECT_EQ(st.cells_by_case[std::size_t(LDC::Quad_case_2::case_2_2_1)], 1u);
  long e1 = 0, e2 = 0;
  EXPECT_EQ(topo(r.mesh_topology, 1, &e1), 1u);
  EXPECT_EQ(e1, 1);
  EXPECT_EQ(topo(r.mesh_topology, 2, &e2), 2u);
  EXPECT_EQ(e2, 2);
  // Splitting adds a minimizer: 4 grid points + 2 triangles + 8 pads.
  EXPECT_EQ(m.points.size(), 14u);
}

TEST(Mesh_2, BackgroundIsLeftOut)
{
  // A 3x3 image with a single material pixel in the middle, background around.
  const Image img = make_image(3, 3, {0, 0, 0, 0, 1, 0, 0, 0, 0});
  LDC::Triangle_mesh_2 m;
  auto r = mesh_and_check(img, P::mesh_background(false), &m);
  EXPECT_TRUE(r.ok()) << r.summary();
  // The material region: the four triangles (p, m_R, m_L) around the centre pixel's 4 edges.
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.interface_segments.size(), 4u);
  for(auto mat : m.triangle_materials) EXPECT_EQ(mat, 1u);
  for(const auto& sm : m.segment_materials) EXPECT_EQ((std::array<std::uint32_t, 2>{sm[0], sm[1]}), (std::array<std::uint32_t, 2>{1u, 0u}));
  r = mesh_and_check(img, P::mesh_background(true), &m);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_NEAR(r.area, 9.0, 1e-12);
  long e0 = 0;
  EXPECT_EQ(topo(r.mesh_topology, 0, &e0), 1u);
  EXPECT_EQ(e0, 0); // an annulus
}

TEST(Mesh_2, ThinImagesAndCellSize)
{
  // 1-pixel-wide images have only pad cells.
  for(auto dims : {std::array<std::size_t, 2>{1, 1}, {1, 5}, {7, 1}}) {
    Image img(dims[0], dims[1]);
    for(std::size_t j = 0; j < dims[1]; ++j)
      for(std::size_t i = 0; i < dims[0]; ++i) img.set_label(i, j, std::uint8_t(1 + (i + j) / 3));
    LDC::Triangle_mesh_2 m;
    const auto r = mesh_and_check(img, P::default_values(), &m);
    EXPECT_TRUE(r.ok()) << dims[0] << "x" << dims[1] << " " << r.summary();
    EXPECT_NEAR(r.area, double(dims[0] * dims[1]), 1e-12);
  }
  // cell_size 3 on a 10x8 image: grid 4x3; the mesh still fills the pixel rectangle.
  Image img(10, 8, {0.5, 2.0}, {3, -1});
  for(std::size_t j = 0; j < 8; ++j)
    for(std::size_t i = 0; i < 10; ++i) img.set_label(i, j, std::uint8_t(i < 5 ? 1 : (j < 4 ? 2 : 3)));
  LDC::Triangle_mesh_2 m;
  const auto r = mesh_and_check(img, P::cell_size(3).mesh_background(true), &m);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_NEAR(r.area, box_area(img.dimensions(), img.spacing()), 1e-9);
}

TEST(Mesh_2, RefusesTheOutsideLabel)
{
  LDC::Labeled_image_2<std::uint32_t> img(3, 3);
  img.set_label(1, 1, LDC::outside_label);
  EXPECT_THROW(LDC::labeled_dual_contouring_2(img), std::invalid_argument);
  EXPECT_THROW(LDC::labeled_dual_contouring_2(img, P::cell_size(0)), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Exhaustive small grids.

TEST(Mesh_2, Exhaustive2x2FourLabels)
{
  for(int bg = 0; bg < 2; ++bg)
    for(int code = 0; code < 256; ++code) {
      std::vector<int> l(4);
      for(int k = 0, c = code; k < 4; ++k, c /= 4) l[k] = c % 4;
      const Image img = make_image(2, 2, l);
      LDC::Triangle_mesh_2 m;
      const auto r = mesh_and_check(img, P::mesh_background(bg != 0), &m);
      ASSERT_TRUE(r.ok()) << "labels " << l[0] << l[1] << l[2] << l[3] << " bg " << bg << ": " << r.summary();
      double background = 0;
      if(!bg) {
        // The unmeshed background is exactly the complement: its area is what the mesh lacks,
        // so with no label 0 the mesh fills the rectangle.
        bool any0 = false;
        for(int x : l) any0 = any0 || x == 0;
        if(!any0) EXPECT_NEAR(r.area, 4.0, 1e-12);
        background = 4.0 - r.area;
        EXPECT_GE(background, -1e-12);
      } else {
        EXPECT_NEAR(r.area, 4.0, 1e-12);
      }
    }
}

TEST(Mesh_2, Exhaustive3x3ThreeLabels)
{
  // Uniform, and adaptive with one 2x2-cell block that merges whenever the merge rule lets it
  // (tolerance 1e9): every 9-point pattern of the rule of algorithm.md section 8b.
  for(std::size_t maxc : {std::size_t(1), std::size_t(2)})
    for(int bg = 0; bg < 2; ++bg) {
      std::size_t triangles = 0, merged = 0, interface_merged = 0;
      for(int code = 0; code < 19683; ++code) {
        std::vector<int> l(9);
        for(int k = 0, c = code; k < 9; ++k, c /= 3) l[k] = c % 3;
        const Image img = make_image(3, 3, l);
        LDC::Triangle_mesh_2 m;
        LDC::Mesh_statistics_2 st;
        const auto r = mesh_and_check(img, P::mesh_background(bg != 0).max_cell_size(maxc).approximation_error(1e9), &m, &st);
        ASSERT_TRUE(r.ok()) << "code " << code << " bg " << bg << " max " << maxc << ": " << r.summary();
        if(bg) ASSERT_NEAR(r.area, 9.0, 1e-12) << code;
        triangles += m.triangles.size();
        merged += st.leaf_quads == 1;
        interface_merged += st.coarse_interface_leaves;
        if(maxc == 1) continue;
        // The rule written out on the 3x3 labels l[i + 3j]: no cell ambiguous, corners not
        // ambiguous, side midpoints and centre labelled like an end / a corner.
        auto amb = [](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
          const std::uint32_t q[4] = {a, b, c, d};
          return LDC::internal::quad_is_ambiguous_2(q);
        };
        auto L = [&l](int i, int j) { return std::uint32_t(l[std::size_t(i + 3 * j)]); };
        bool rule = !amb(L(0, 0), L(2, 0), L(2, 2), L(0, 2));
        for(int j = 0; j < 2; ++j)
          for(int i = 0; i < 2; ++i) rule = rule && !amb(L(i, j), L(i + 1, j), L(i + 1, j + 1), L(i, j + 1));
        rule = rule && (L(1, 0) == L(0, 0) || L(1, 0) == L(2, 0)) && (L(1, 2) == L(0, 2) || L(1, 2) == L(2, 2)) &&
               (L(0, 1) == L(0, 0) || L(0, 1) == L(0, 2)) && (L(2, 1) == L(2, 0) || L(2, 1) == L(2, 2)) &&
               (L(1, 1) == L(0, 0) || L(1, 1) == L(2, 0) || L(1, 1) == L(2, 2) || L(1, 1) == L(0, 2));
        ASSERT_EQ(st.leaf_quads == 1, rule) << "code " << code;
      }
      EXPECT_GT(triangles, 0u);
      if(maxc == 1) EXPECT_EQ(merged, 0u);
      else EXPECT_GT(interface_merged, 0u);
    }
}

TEST(Mesh_2, Exhaustive3x3WithoutQef)
{
  // Safe positions only: the orientation argument of algorithm.md section 4 without the QEF.
  for(int code = 0; code < 19683; code += 7) {
    std::vector<int> l(9);
    for(int k = 0, c = code; k < 9; ++k, c /= 3) l[k] = c % 3;
    const Image img = make_image(3, 3, l);
    for(std::size_t maxc : {std::size_t(1), std::size_t(2)}) {
      const auto r = mesh_and_check(img, P::use_qef(false).mesh_background(code % 2 == 0).max_cell_size(maxc).approximation_error(1e9));
      ASSERT_TRUE(r.ok()) << "code " << code << " max " << maxc << ": " << r.summary();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Random images, uniform and adaptive.

namespace {

Image random_image(std::mt19937& rng, std::size_t nx, std::size_t ny, int materials, bool blocky)
{
  Image img(nx, ny);
  std::uniform_int_distribution<int> lab(0, materials - 1);
  if(!blocky) {
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i) img.set_label(i, j, std::uint8_t(lab(rng)));
    return img;
  }
  // Overlapping rectangles: large homogeneous regions, so that the adaptive tree coarsens.
  std::uniform_int_distribution<std::size_t> px(0, nx - 1), py(0, ny - 1);
  const int rects = 3 + int(rng() % 6);
  for(int r = 0; r < rects; ++r) {
    std::size_t x0 = px(rng), x1 = px(rng), y0 = py(rng), y1 = py(rng);
    if(x0 > x1) std::swap(x0, x1);
    if(y0 > y1) std::swap(y0, y1);
    const auto l = std::uint8_t(lab(rng));
    for(std::size_t j = y0; j <= y1; ++j)
      for(std::size_t i = x0; i <= x1; ++i) img.set_label(i, j, l);
  }
  return img;
}

} // namespace

TEST(Mesh_2, Random16x16)
{
  const unsigned base = 20260501u;
  for(unsigned it = 0; it < 300; ++it) {
    const unsigned seed = base + it;
    std::mt19937 rng(seed);
    const int materials = 2 + int(rng() % 5);
    const bool blocky = rng() % 2 == 0;
    const Image img = random_image(rng, 16, 16, materials, blocky);
    const std::size_t cell = 1 + rng() % 2;
    const std::size_t maxc = cell << (rng() % 5);
    const bool bg = rng() % 2 == 0;
    const auto np = P::cell_size(cell).max_cell_size(maxc).mesh_background(bg);
    LDC::Triangle_mesh_2 m;
    const auto r = mesh_and_check(img, np, &m);
    ASSERT_TRUE(r.ok()) << "seed " << seed << " cell " << cell << " max " << maxc << " bg " << bg << ": " << r.summary();
    if(bg) ASSERT_NEAR(r.area, 256.0, 1e-9) << "seed " << seed;
  }
}

TEST(Mesh_2, AdaptiveAgreesWithUniformAndCoarsens)
{
  std::size_t uniform_tris = 0, adaptive_tris = 0;
  for(unsigned seed = 7; seed < 57; ++seed) {
    std::mt19937 rng(seed);
    const Image img = random_image(rng, 16 + rng() % 20, 16 + rng() % 20, 2 + int(rng() % 5), true);
    for(int bg = 0; bg < 2; ++bg) {
      LDC::Mesh_statistics_2 su, sa;
      LDC::Triangle_mesh_2 mu, ma;
      const auto ru = mesh_and_check(img, P::mesh_background(bg != 0), &mu, &su);
      const auto ra = mesh_and_check(img, P::mesh_background(bg != 0).max_cell_size(8), &ma, &sa);
      ASSERT_TRUE(ru.ok()) << "seed " << seed << ru.summary();
      ASSERT_TRUE(ra.ok()) << "seed " << seed << ra.summary();
      EXPECT_EQ(ru.mesh_topology, ra.mesh_topology) << "seed " << seed;
      EXPECT_LE(sa.leaf_quads, su.leaf_quads);
      EXPECT_EQ(su.leaf_quads, (img.dimensions()[0] - 1) * (img.dimensions()[1] - 1));
      EXPECT_EQ(sa.split_quads, su.split_quads); // ambiguous cells are always finest
      if(bg) EXPECT_NEAR(ra.area, ru.area, 1e-9);
      uniform_tris += mu.triangles.size();
      adaptive_tris += ma.triangles.size();
    }
  }
  EXPECT_LT(double(adaptive_tris), 0.8 * double(uniform_tris));
}

namespace {

// Test images for the interface coarsening: nested rings, Voronoi grains with some one-pixel
// grains, checkerboards of square size `scale`.
Image rings_image(std::size_t n, double cx, double cy, double width, int materials)
{
  Image img(n, n);
  for(std::size_t j = 0; j < n; ++j)
    for(std::size_t i = 0; i < n; ++i)
      img.set_label(i, j, std::uint8_t(int(std::hypot(double(i) - cx, double(j) - cy) / width) % materials));
  return img;
}

Image voronoi_image(std::mt19937& rng, std::size_t nx, std::size_t ny, int materials, int small_grains)
{
  Image img(nx, ny);
  std::vector<std::array<double, 3>> sites(std::size_t(3 + rng() % 12));
  for(auto& s : sites) s = {double(rng() % nx), double(rng() % ny), double(rng() % std::uint32_t(materials))};
  for(std::size_t j = 0; j < ny; ++j)
    for(std::size_t i = 0; i < nx; ++i) {
      double best = 1e300;
      std::uint8_t l = 0;
      for(const auto& s : sites) {
        const double d = std::hypot(double(i) - s[0], double(j) - s[1]);
        if(d < best) { best = d; l = std::uint8_t(s[2]); }
      }
      img.set_label(i, j, l);
    }
  for(int g = 0; g < small_grains; ++g) img.set_label(rng() % nx, rng() % ny, std::uint8_t(rng() % std::uint32_t(materials)));
  return img;
}

Image checker_image(std::size_t nx, std::size_t ny, std::size_t scale, int low)
{
  Image img(nx, ny);
  for(std::size_t j = 0; j < ny; ++j)
    for(std::size_t i = 0; i < nx; ++i) img.set_label(i, j, std::uint8_t(low + int((i / scale + j / scale) % 2)));
  return img;
}

// The adaptive tree of `img` at cell size 1 with every merge the topology rule allows.
void adaptive_tree(const Image& img, int max_level, LDC::internal::Grid_2& grid, LDC::internal::Quadtree_levels_2& levels,
                   LDC::internal::Quadtree_2& tree)
{
  LDC::internal::sample_grid_2(img, 1, grid);
  LDC::internal::coarsen_quadtree_2(img, grid, max_level, 1e9, 0.1, levels);
  LDC::internal::build_adaptive_quadtree_2(grid, levels, tree);
}

// Meshes `img` adaptively at the tolerances of the sweeps, background meshed and not; every mesh
// must validate against the finest reference. Returns the coarse interface leaves seen.
std::size_t sweep_tolerances(const Image& img, std::size_t cell, std::size_t maxc, const std::string& what)
{
  std::size_t coarse = 0;
  for(double tol : {0.5, 2.0, 1e9})
    for(int bg = 0; bg < 2; ++bg) {
      LDC::Mesh_statistics_2 st;
      const auto np = P::cell_size(cell).max_cell_size(maxc).approximation_error(tol).mesh_background(bg != 0);
      const auto r = mesh_and_check(img, np, nullptr, &st);
      EXPECT_TRUE(r.ok()) << what << " cell " << cell << " max " << maxc << " tol " << tol << " bg " << bg << ": " << r.summary();
      if(bg) EXPECT_NEAR(r.area, box_area(img.dimensions(), img.spacing()), 1e-9) << what;
      coarse += st.coarse_interface_leaves;
    }
  return coarse;
}

} // namespace

TEST(Mesh_2, InterfaceCoarseningSweep)
{
  std::size_t coarse = 0;
  for(unsigned seed = 101; seed < 131; ++seed) {
    std::mt19937 rng(seed);
    const std::size_t nx = 12 + rng() % 30, ny = 12 + rng() % 30;
    const std::size_t cell = 1 + rng() % 2, maxc = cell << (2 + rng() % 3);
    const std::string s = "seed " + std::to_string(seed);
    coarse += sweep_tolerances(random_image(rng, nx, ny, 2 + int(rng() % 5), true), cell, maxc, "rectangles " + s);
    coarse += sweep_tolerances(voronoi_image(rng, nx, ny, 2 + int(rng() % 6), int(rng() % 6)), cell, maxc, "voronoi " + s);
  }
  for(double width : {1.0, 1.5, 2.5, 4.0})
    coarse += sweep_tolerances(rings_image(33, 15.3, 17.8, width, 3), 1, 16, "rings " + std::to_string(width));
  for(std::size_t scale : {1, 2, 3, 4, 5, 8})
    for(int low : {0, 1}) coarse += sweep_tolerances(checker_image(29, 26, scale, low), 1, 16, "checker " + std::to_string(scale));
  EXPECT_GT(coarse, 1000u);
}

TEST(Mesh_2, ClippedLeavesFailingAtSafePositionsAreSplit)
{
  // Leaves clipped by the far sides are rectangles, for which the safe-position argument does not
  // hold (algorithm.md section 8b): some fail the exact check and are split, and the meshes of
  // those images are valid (the mesher throws if a triangle is not positive at safe positions).
  std::size_t splits = 0;
  for(unsigned seed = 1; seed < 400 && splits == 0; ++seed) {
    std::mt19937 rng(seed);
    const Image img = voronoi_image(rng, 9 + rng() % 40, 9 + rng() % 40, 2 + int(rng() % 6), int(rng() % 4));
    LDC::internal::Grid_2 grid;
    LDC::internal::Quadtree_levels_2 levels;
    LDC::internal::Quadtree_2 tree;
    adaptive_tree(img, 5, grid, levels, tree);
    if(levels.clipped_splits == 0) continue;
    splits += levels.clipped_splits;
    for(int bg = 0; bg < 2; ++bg) {
      const auto r = mesh_and_check(img, P::max_cell_size(32).approximation_error(1e9).mesh_background(bg != 0).use_qef(false));
      EXPECT_TRUE(r.ok()) << "seed " << seed << ": " << r.summary();
    }
  }
  EXPECT_GT(splits, 0u);
}

TEST(Mesh_2, GrainAtTheCentreOfABlockRefusesItsMerge)
{
  // A one-pixel grain of label 2 at the centre point (2,2) of the 4x4-cell block at the origin,
  // label 1 elsewhere: the four 2x2 blocks around it merge (the grain is their corner), the 4x4
  // block does not (its centre is labelled like none of its corners), and the mesh keeps the grain.
  Image img(9, 9);
  for(std::size_t j = 0; j < 9; ++j)
    for(std::size_t i = 0; i < 9; ++i) img.set_label(i, j, 1);
  img.set_label(2, 2, 2);
  LDC::internal::Grid_2 grid;
  LDC::internal::Quadtree_levels_2 levels;
  LDC::internal::Quadtree_2 tree;
  adaptive_tree(img, 3, grid, levels, tree);
  const auto& leaf = tree.leaves[tree.leaf_at(0, 0)];
  EXPECT_EQ(leaf.level, 1);
  EXPECT_EQ(tree.leaves[tree.leaf_at(3, 3)].level, 1);
  EXPECT_EQ(tree.leaves[tree.leaf_at(5, 5)].level, 2); // the homogeneous block beside merges
  EXPECT_GE(levels.refused[3], 1u);
  LDC::Mesh_statistics_2 st;
  const auto r = mesh_and_check(img, P::max_cell_size(8).approximation_error(1e9), nullptr, &st);
  EXPECT_TRUE(r.ok()) << r.summary();
  long euler = 0;
  EXPECT_EQ(topo(r.mesh_topology, 2, &euler), 1u);
  EXPECT_EQ(euler, 1);
  EXPECT_EQ(st.coarse_interface_leaves, 4u);
}

TEST(Mesh_2, InterfaceLeavesCoarsenOnADisc)
{
  // A disc of radius 20 in a 64x64 image: at tolerance 0.5 pixel leaves larger than one cell hold
  // the interface, and the mesh has far fewer triangles than with a tolerance that refuses every
  // merge across the curved interface (the homogeneous-only quadtree).
  struct Disc { std::uint32_t operator()(const CGAL::Epick::Point_2& p) const { return std::hypot(p.x() - 31.7, p.y() - 30.2) < 20 ? 1 : 2; } };
  const auto oracle = LDC::make_implicit_labeling_oracle_2(Disc{}, {64, 64});
  LDC::Mesh_statistics_2 coarse, fine;
  LDC::Triangle_mesh_2 mc, mf;
  const auto rc = mesh_and_check(oracle, P::max_cell_size(16), &mc, &coarse);
  const auto rf = mesh_and_check(oracle, P::max_cell_size(16).approximation_error(1e-12), &mf, &fine);
  EXPECT_TRUE(rc.ok()) << rc.summary();
  EXPECT_TRUE(rf.ok()) << rf.summary();
  EXPECT_EQ(rc.mesh_topology, rf.mesh_topology);
  EXPECT_GT(coarse.coarse_interface_leaves, 0u);
  EXPECT_LT(fine.coarse_interface_leaves, coarse.coarse_interface_leaves / 4);
  EXPECT_LT(double(mc.triangles.size()), 0.6 * double(mf.triangles.size()));
  // The vertices of coarse interface leaves still follow the circle within the tolerance.
  double worst = 0;
  for(std::size_t s = 0; s < mc.interface_segments.size(); ++s)
    if(mc.segment_materials[s][1] == 2)
      for(auto v : mc.interface_segments[s])
        worst = std::max(worst, std::abs(std::hypot(mc.points[v].x() - 31.7, mc.points[v].y() - 30.2) - 20));
  EXPECT_LT(worst, 1.0);
}

TEST(Quadtree_2, BalancedCoveringAndTopologySafe)
{
  // A disc on a non-power-of-two grid: leaves cover every extended cell once, side neighbours
  // differ by at most one level, and every coarse leaf satisfies what extraction relies on
  // (algorithm.md section 8b): along each side the labels change at most once, and a leaf whose
  // corners carry one label holds only that label.
  LDC::internal::Grid_2 grid;
  Image img(45, 29);
  for(std::size_t j = 0; j < 29; ++j)
    for(std::size_t i = 0; i < 45; ++i)
      img.set_label(i, j, (double(i) - 30) * (double(i) - 30) + (double(j) - 12) * (double(j) - 12) < 64 ? 2 : 1);
  LDC::internal::Quadtree_levels_2 levels;
  LDC::internal::Quadtree_2 tree;
  adaptive_tree(img, 4, grid, levels, tree);
  std::size_t interface_leaves = 0, clipped = 0;
  std::vector<int> cover(std::size_t(tree.ex * tree.ey), 0);
  int max_level = 0;
  for(const auto& leaf : tree.leaves) {
    for(long j = leaf.y0; j < leaf.y0 + leaf.h; ++j)
      for(long i = leaf.x0; i < leaf.x0 + leaf.w; ++i) ++cover[std::size_t((i + 1) + tree.ex * (j + 1))];
    if(leaf.pad()) continue;
    max_level = std::max(max_level, leaf.level);
    // Squares of 2^level cells on multiples of their size, clipped by the far sides.
    const long size = 1L << leaf.level;
    EXPECT_EQ(leaf.w, std::min(size, 44L - leaf.x0));
    EXPECT_EQ(leaf.h, std::min(size, 28L - leaf.y0));
    EXPECT_EQ(leaf.x0 % size, 0);
    EXPECT_EQ(leaf.y0 % size, 0);
    clipped += leaf.w != leaf.h;
    if(leaf.level > 0) {
      const long X[2] = {leaf.x0, leaf.x0 + leaf.w}, Y[2] = {leaf.y0, leaf.y0 + leaf.h};
      const std::uint32_t l0 = grid.label(X[0], Y[0]);
      const bool one = grid.label(X[1], Y[0]) == l0 && grid.label(X[0], Y[1]) == l0 && grid.label(X[1], Y[1]) == l0;
      interface_leaves += !one;
      if(one)
        for(long j = Y[0]; j <= Y[1]; ++j)
          for(long i = X[0]; i <= X[1]; ++i) ASSERT_EQ(grid.label(i, j), l0);
      for(int side = 0; side < 4; ++side) {
        const bool horizontal = side < 2;
        int changes = 0;
        for(long k = 0; k < (horizontal ? leaf.w : leaf.h); ++k) {
          const long i = horizontal ? X[0] + k : X[side - 2], j = horizontal ? Y[side] : Y[0] + k;
          changes += grid.label(i, j) != grid.label(i + horizontal, j + !horizontal);
        }
        ASSERT_LE(changes, 1) << "leaf at " << leaf.x0 << "," << leaf.y0 << " side " << side;
      }
    }
    for(long k = 0; k < std::max(leaf.w, leaf.h); ++k) {
      const long nb[4][2] = {{leaf.x0 + k, leaf.y0 - 1}, {leaf.x0 + k, leaf.y0 + leaf.h}, {leaf.x0 - 1, leaf.y0 + k}, {leaf.x0 + leaf.w, leaf.y0 + k}};
      for(int q = 0; q < 4; ++q) {
        if(k >= (q < 2 ? leaf.w : leaf.h)) continue;
        const auto& n = nb[q];
        const auto& o = tree.leaves[tree.leaf_at(n[0], n[1])];
        if(!o.pad()) EXPECT_LE(std::abs(o.level - leaf.level), 1);
      }
    }
  }
  for(int c : cover) ASSERT_EQ(c, 1);
  EXPECT_GE(max_level, 3); // the disc's refinement and the 2:1 balance cap it
  EXPECT_GT(interface_leaves, 0u);
  EXPECT_GT(clipped, 0u); // 44 x 28 cells: the far sides clip leaves
}

// ---------------------------------------------------------------------------------------------
// Analytic shapes with known topology.

namespace {

struct Shape
{
  int kind;
  std::uint32_t operator()(const CGAL::Epick::Point_2& p) const
  {
    const double x = p.x(), y = p.y();
    auto d = [&](double cx, double cy) { return std::hypot(x - cx, y - cy); };
    switch(kind) {
    case 0: return d(10.3, 9.7) < 6.2 ? 1 : 2;                                 // disc in a square
    case 1: { const double r = d(12.1, 11.8); return r < 3.5 ? 2 : (r < 7.5 ? 1 : 0); } // annulus
    case 2: return d(7, 10) < 4.6 ? 1 : (d(15.5, 10) < 4.6 ? 2 : 0);          // two touching discs
    case 3: return std::uint32_t(((int(std::floor(x / 4)) + int(std::floor(y / 4))) % 2) + 1); // checkerboard 1/2
    default: return std::uint32_t((int(std::floor(x / 4)) + int(std::floor(y / 4))) % 2);     // checkerboard 0/1
    }
  }
};

} // namespace

TEST(Mesh_2, AnalyticShapes)
{
  struct Expect { int kind; bool bg; std::vector<std::array<long, 3>> topo; }; // material, components, euler
  const Expect cases[] = {
    {0, false, {{1, 1, 1}, {2, 1, 0}}},
    {1, false, {{1, 1, 0}, {2, 1, 1}}},
    {1, true, {{0, 1, 0}, {1, 1, 0}, {2, 1, 1}}},
    {2, false, {{1, 1, 1}, {2, 1, 1}}},
    {2, true, {{0, 1, 0}, {1, 1, 1}, {2, 1, 1}}},
    // 4x4 blocks of 4 pixels: the lower label joins at every block corner, so material 1 is one
    // piece around the two interior 2-blocks (euler 1 - 2) and the eight 2-blocks stay apart.
    {3, false, {{1, 1, -1}, {2, 8, 8}}},
    {4, true, {{0, 1, -1}, {1, 8, 8}}},
    {4, false, {{1, 8, 8}}},
  };
  for(const Expect& e : cases)
    for(std::size_t maxc : {std::size_t(1), std::size_t(4)}) {
      const std::array<std::size_t, 2> dims = e.kind >= 3 ? std::array<std::size_t, 2>{16, 16} : std::array<std::size_t, 2>{23, 21};
      const auto oracle = LDC::make_implicit_labeling_oracle_2(Shape{e.kind}, dims);
      LDC::Triangle_mesh_2 m;
      const auto r = mesh_and_check(oracle, P::mesh_background(e.bg).max_cell_size(maxc), &m);
      EXPECT_TRUE(r.ok()) << "shape " << e.kind << ": " << r.summary();
      ASSERT_EQ(r.mesh_topology.size(), e.topo.size()) << "shape " << e.kind;
      for(std::size_t k = 0; k < e.topo.size(); ++k) {
        EXPECT_EQ(r.mesh_topology[k].material, std::uint32_t(e.topo[k][0])) << "shape " << e.kind;
        EXPECT_EQ(long(r.mesh_topology[k].components), e.topo[k][1]) << "shape " << e.kind << " material " << e.topo[k][0];
        EXPECT_EQ(r.mesh_topology[k].euler_characteristic, e.topo[k][2]) << "shape " << e.kind << " material " << e.topo[k][0];
      }
    }
}

TEST(Mesh_2, DiscInterfaceFollowsTheCircle)
{
  // QEF minimizers on the interface of a disc of radius 6.2 lie within a quarter of the smaller
  // pixel spacing of the circle (pixel centres are up to half a pixel diagonal off it);
  // anisotropic spacing included.
  struct Disc { std::uint32_t operator()(const CGAL::Epick::Point_2& p) const { return std::hypot(p.x() - 10.3, p.y() - 9.7) < 6.2 ? 1 : 2; } };
  const auto oracle = LDC::make_implicit_labeling_oracle_2(Disc{}, {41, 21}, {0.5, 1.0});
  LDC::Triangle_mesh_2 m;
  const auto r = mesh_and_check(oracle, P::default_values(), &m);
  EXPECT_TRUE(r.ok()) << r.summary();
  double worst = 0;
  std::size_t n = 0;
  for(std::size_t s = 0; s < m.interface_segments.size(); ++s) {
    if(m.segment_materials[s][1] != 2) continue;
    for(auto v : m.interface_segments[s]) {
      worst = std::max(worst, std::abs(std::hypot(m.points[v].x() - 10.3, m.points[v].y() - 9.7) - 6.2));
      ++n;
    }
  }
  EXPECT_GT(n, 40u);
  EXPECT_LT(worst, 0.125);
}

// ---------------------------------------------------------------------------------------------
// Output.

namespace {

struct Medit_2
{
  std::vector<std::array<double, 2>> points;
  std::vector<std::array<std::uint32_t, 4>> triangles;
  std::vector<std::array<std::uint32_t, 3>> edges;
  int dimension = 0;
};

Medit_2 read_medit_2(std::istream& in)
{
  Medit_2 m;
  std::string w;
  while(in >> w) {
    if(w[0] == '#') { std::getline(in, w); continue; }
    std::size_t n = 0;
    if(w == "Dimension") in >> m.dimension;
    else if(w == "Vertices") {
      in >> n;
      m.points.resize(n);
      double z;
      for(auto& p : m.points) in >> p[0] >> p[1] >> z;
    } else if(w == "Triangles") {
      in >> n;
      m.triangles.resize(n);
      for(auto& t : m.triangles) in >> t[0] >> t[1] >> t[2] >> t[3];
    } else if(w == "Edges") {
      in >> n;
      m.edges.resize(n);
      for(auto& e : m.edges) in >> e[0] >> e[1] >> e[2];
    }
  }
  return m;
}

std::size_t count(const std::string& s, const std::string& what)
{
  std::size_t n = 0;
  for(std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

} // namespace

TEST(Output_2, MeditRoundTripVtuSvg)
{
  const auto oracle = LDC::make_implicit_labeling_oracle_2(Shape{1}, {27, 21}, {0.7, 1.3}, {2, 1});
  LDC::Triangle_mesh_2 m;
  const auto r = mesh_and_check(oracle, P::mesh_background(false), &m);
  ASSERT_TRUE(r.ok()) << r.summary();
  std::stringstream s;
  LDC::IO::write_medit_2(s, m);
  const Medit_2 back = read_medit_2(s);
  EXPECT_EQ(back.dimension, 2);
  ASSERT_EQ(back.points.size(), m.points.size());
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  ASSERT_EQ(back.edges.size(), m.interface_segments.size());
  for(std::size_t v = 0; v < m.points.size(); ++v) {
    EXPECT_EQ(back.points[v][0], m.points[v].x());
    EXPECT_EQ(back.points[v][1], m.points[v].y());
  }
  for(std::size_t t = 0; t < m.triangles.size(); ++t) {
    for(int k = 0; k < 3; ++k) EXPECT_EQ(back.triangles[t][k], m.triangles[t][k] + 1);
    EXPECT_EQ(back.triangles[t][3], m.triangle_materials[t]);
  }
  // Edge references: one id per (material, material) pair. The annulus stays off the image border
  // and the unmeshed background does not meet the outside in a segment: ids for 1|0 and 1|2 only.
  const auto pairs = LDC::IO::interface_pairs_2(m);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], (std::array<std::uint32_t, 2>{1, 0}));
  EXPECT_EQ(pairs[1], (std::array<std::uint32_t, 2>{1, 2}));
  for(std::size_t e = 0; e < back.edges.size(); ++e)
    EXPECT_EQ(back.edges[e][2], m.segment_materials[e][1] == 0 ? 1u : 2u);

  std::stringstream vtu;
  LDC::IO::write_vtu_2(vtu, m);
  EXPECT_EQ(count(vtu.str(), "NumberOfCells=\"" + std::to_string(m.triangles.size()) + "\""), 1u);
  std::stringstream svg;
  LDC::IO::write_svg_2(svg, m);
  EXPECT_EQ(count(svg.str(), "<polygon"), m.triangles.size());
  EXPECT_EQ(count(svg.str(), "<line"), m.interface_segments.size());
}

TEST(Statistics_2, CasesAndQuality)
{
  const auto oracle = LDC::make_implicit_labeling_oracle_2(Shape{3}, {16, 16});
  LDC::Mesh_statistics_2 st;
  LDC::Triangle_mesh_2 m;
  const auto r = mesh_and_check(oracle, P::default_values(), &m, &st);
  ASSERT_TRUE(r.ok()) << r.summary();
  // 15x15 cells; block boundaries at pixel 3|4, 7|8, 11|12: 3 vertical and 3 horizontal lines of
  // cells cross at 9 block corners (case 2-2-1), the other 3*15*2 - 2*9 = 72 cells on a line are 2-1.
  EXPECT_EQ(st.leaf_quads, 225u);
  EXPECT_EQ(st.cells_by_case[std::size_t(LDC::Quad_case_2::case_2_2_1)], 9u);
  EXPECT_EQ(st.cells_by_case[std::size_t(LDC::Quad_case_2::case_2_1)], 72u);
  EXPECT_EQ(st.cells_by_case[0], 225u - 81u);
  EXPECT_EQ(st.split_quads, 9u);
  EXPECT_EQ(st.ambiguous_cells(), 9u);
  EXPECT_EQ(st.triangles, m.triangles.size());
  EXPECT_EQ(st.vertices, m.points.size());
  std::size_t h = 0;
  for(auto c : st.aspect_histogram) h += c;
  EXPECT_EQ(h, m.triangles.size());
  EXPECT_GT(st.worst_aspect_ratio, 0.0);
  EXPECT_LE(st.worst_aspect_ratio, st.mean_aspect_ratio);
  EXPECT_LE(st.best_aspect_ratio, 1.0 + 1e-12);
  EXPECT_EQ(st.materials, 2u);
}

// ---------------------------------------------------------------------------------------------
// The validator itself: the reference by hand, and broken meshes it must reject.

TEST(Validator_2, ReferenceByHand)
{
  // A ring of 1 around a 2: every square has three 1-corners and is split along its 1-1
  // diagonal, giving material 1 V = 8, E = 8 + 4, F = 4: one component, euler 0.
  const std::vector<int> ring = {1, 1, 1, 1, 2, 1, 1, 1, 1};
  auto r = LDC::internal::reference_topology_2([&](long i, long j) { return std::uint32_t(ring[std::size_t(i + 3 * j)]); }, 3, 3, false);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].vertices, 8);
  EXPECT_EQ(r[1].edges, 12);
  EXPECT_EQ(r[1].triangles, 4);
  EXPECT_EQ(r[1].components, 1u);
  EXPECT_EQ(r[2].components, 1u);
  // 1 2 / 2 1: the lower label joins, the other one is cut in two.
  const std::vector<int> chk = {1, 2, 2, 1};
  r = LDC::internal::reference_topology_2([&](long i, long j) { return std::uint32_t(chk[std::size_t(i + 2 * j)]); }, 2, 2, true);
  EXPECT_EQ(r[1].components, 1u);
  EXPECT_EQ(r[1].edges, 1);
  EXPECT_EQ(r[2].components, 2u);
  EXPECT_EQ(r[2].edges, 0);
  // Background dropped unless meshed.
  const std::vector<int> bg = {0, 0, 1, 0};
  r = LDC::internal::reference_topology_2([&](long i, long j) { return std::uint32_t(bg[std::size_t(i + 2 * j)]); }, 2, 2, false);
  EXPECT_EQ(r.size(), 1u);
  EXPECT_EQ(r.count(0u), 0u);
}

namespace {

bool has_error(const LDC::Triangle_mesh_2_report& r, const std::string& what)
{
  for(const auto& e : r.errors)
    if(e.find(what) != std::string::npos) return true;
  return false;
}

} // namespace

TEST(Validator_2, RejectsBrokenMeshes)
{
  // 0 and three materials, with an interior region and interfaces of every kind.
  const Image img = make_image(5, 4, {1, 1, 2, 2, 0,
                                      1, 1, 2, 3, 3,
                                      0, 1, 3, 3, 3,
                                      1, 1, 3, 2, 2});
  const auto np = P::mesh_background(false);
  const LDC::Triangle_mesh_2 good = LDC::labeled_dual_contouring_2(img, np);
  ASSERT_TRUE(LDC::validate_triangle_mesh_2(good, img, np).ok());
  // A triangle whose three vertices are not grid points' neighbours of the border: pick one of
  // material 1 with an interior edge.
  std::size_t t1 = 0;
  while(good.triangle_materials[t1] != 1) ++t1;

  {
    auto m = good; // inverted
    std::swap(m.triangles[t1][0], m.triangles[t1][1]);
    const auto r = LDC::validate_triangle_mesh_2(m, img, np);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "inverted")) << r.summary();
  }
  {
    auto m = good; // flat: a vertex moved onto the line of the two others
    const auto& t = m.triangles[t1];
    const auto a = m.points[t[0]], b = m.points[t[1]];
    m.points[t[2]] = CGAL::midpoint(a, b);
    const auto r = LDC::validate_triangle_mesh_2(m, img, np);
    EXPECT_TRUE(has_error(r, "flat")) << r.summary();
  }
  {
    auto m = good; // a hole
    m.triangles.erase(m.triangles.begin() + long(t1));
    m.triangle_materials.erase(m.triangle_materials.begin() + long(t1));
    const auto r = LDC::validate_triangle_mesh_2(m, img, np);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "bounds one triangle")) << r.summary();
  }
  {
    auto m = good; // a triangle given to another material: interfaces no longer match
    m.triangle_materials[t1] = 2;
    EXPECT_FALSE(LDC::validate_triangle_mesh_2(m, img, np).ok());
  }
  {
    auto m = good; // a missing interface segment
    m.interface_segments.pop_back();
    m.segment_materials.pop_back();
    const auto r = LDC::validate_triangle_mesh_2(m, img, np);
    EXPECT_TRUE(has_error(r, "no interface segment")) << r.summary();
  }
  {
    auto m = good; // a segment with its materials on the wrong sides
    std::swap(m.interface_segments[0][0], m.interface_segments[0][1]);
    const auto r = LDC::validate_triangle_mesh_2(m, img, np);
    EXPECT_TRUE(has_error(r, "interface segment 0 says")) << r.summary();
  }
  {
    auto m = good; // a duplicated triangle
    m.triangles.push_back(m.triangles[t1]);
    m.triangle_materials.push_back(1);
    EXPECT_FALSE(LDC::validate_triangle_mesh_2(m, img, np).ok());
  }
  {
    // The right mesh for another image: only the topology comparison notices.
    Image other = img;
    other.set_label(2, 0, 1); // material 2's upper piece becomes 1: one component less
    other.set_label(3, 0, 1);
    other.set_label(2, 1, 1);
    const auto r = LDC::validate_triangle_mesh_2(good, other, np);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r, "topology differs")) << r.summary();
  }
  {
    // Two triangles of one material meeting at a single vertex.
    LDC::Triangle_mesh_2 m;
    m.points = {{0, 0}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    m.triangles = {{0, 1, 2}, {0, 3, 4}};
    m.triangle_materials = {1, 1};
    const Image one = make_image(1, 1, {1});
    const auto r = LDC::validate_triangle_mesh_2(m, one, np);
    EXPECT_TRUE(has_error(r, "pinched")) << r.summary();
  }
}

// ---------------------------------------------------------------------------------------------
// The command line.

namespace {

// A 2D image as a raw NRRD, written here so that the test does not depend on the writers.
void write_nrrd_2(const std::string& path, std::size_t nx, std::size_t ny, std::size_t nz, const std::vector<std::uint8_t>& v)
{
  std::ofstream out(path, std::ios::binary);
  out << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: " << nx << " " << ny << " " << nz
      << "\nspacings: 0.5 0.25 1\nendian: little\nencoding: raw\n\n";
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size()));
}

int run(const std::string& args)
{
  const int rc = std::system((std::string(LDC_LDCMESH) + " " + args + " > " + LDC_BINARY_DIR + "/mesh2d_out.txt 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string last_output()
{
  std::ifstream in(std::string(LDC_BINARY_DIR) + "/mesh2d_out.txt");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

TEST(Cli_2, Mesh2d)
{
  const std::string dir = LDC_BINARY_DIR;
  const std::string img = dir + "/mesh2d_disc.nrrd", img3 = dir + "/mesh2d_3d.nrrd";
  std::vector<std::uint8_t> v(30 * 20);
  for(std::size_t j = 0; j < 20; ++j)
    for(std::size_t i = 0; i < 30; ++i) v[i + 30 * j] = std::hypot(double(i) - 12, double(j) - 9) < 6 ? 2 : (i < 20 ? 1 : 0);
  write_nrrd_2(img, 30, 20, 1, v);
  write_nrrd_2(img3, 5, 4, 3, std::vector<std::uint8_t>(60, 1));
  const std::string mesh = dir + "/mesh2d_disc.mesh", svg = dir + "/mesh2d_disc.svg", vtu = dir + "/mesh2d_disc.vtu";
  ASSERT_EQ(run("mesh2d " + img + " -o " + mesh + " -o " + svg + " -o " + vtu + " --adaptive --max-cell-size 4 --validate --json"), 0) << last_output();
  const std::string json = last_output();
  EXPECT_NE(json.find("\"valid\": true"), std::string::npos) << json;
  std::ifstream in(mesh);
  const Medit_2 back = read_medit_2(in);
  EXPECT_NE(json.find("\"triangles\": " + std::to_string(back.triangles.size()) + ","), std::string::npos) << json;
  EXPECT_NE(json.find("\"vertices\": " + std::to_string(back.points.size()) + ","), std::string::npos) << json;
  // The same as the library on the same image.
  Image lib(30, 20, {0.5, 0.25});
  lib.data().assign(v.begin(), v.end());
  const auto m = LDC::labeled_dual_contouring_2(lib, P::max_cell_size(4));
  EXPECT_EQ(back.triangles.size(), m.triangles.size());
  EXPECT_EQ(back.edges.size(), m.interface_segments.size());
  std::ifstream s(svg);
  std::stringstream ss;
  ss << s.rdbuf();
  EXPECT_EQ(count(ss.str(), "<polygon"), m.triangles.size());

  EXPECT_EQ(run("mesh2d " + img3 + " -o " + mesh), 1);
  EXPECT_NE(last_output().find("nz = 1"), std::string::npos) << last_output();
  EXPECT_EQ(run("mesh2d " + img + " -o " + dir + "/x.txt"), 2);
  EXPECT_EQ(run("mesh2d " + img + " -o " + mesh + " --max-cell-size 4"), 2);
  EXPECT_EQ(run("mesh2d " + img + " -o " + mesh + " --cell-size 0"), 2);
  EXPECT_EQ(run("mesh2d " + img + " -o " + mesh + " --frobnicate"), 2);
  // --tolerance: the library's approximation_error; refused without --adaptive or when not a
  // positive number, in one line.
  ASSERT_EQ(run("mesh2d " + img + " -o " + mesh + " --adaptive --max-cell-size 8 --tolerance 2 --validate --json"), 0) << last_output();
  const std::string json2 = last_output();
  EXPECT_NE(json2.find("\"tolerance\": 2,"), std::string::npos) << json2;
  const auto m2 = LDC::labeled_dual_contouring_2(lib, P::max_cell_size(8).approximation_error(2));
  EXPECT_NE(json2.find("\"triangles\": " + std::to_string(m2.triangles.size()) + ","), std::string::npos) << json2;
  for(const char* bad : {" --adaptive --tolerance 0", " --adaptive --tolerance x", " --adaptive --tolerance -1", " --tolerance 2"}) {
    EXPECT_EQ(run("mesh2d " + img + " -o " + mesh + bad), 2) << bad;
    EXPECT_EQ(count(last_output(), "\n"), 1u) << bad << ": " << last_output();
  }
  // --improve: the library's improve_quality; the report's smallest angle is the improved mesh's.
  ASSERT_EQ(run("mesh2d " + img + " -o " + mesh + " --adaptive --max-cell-size 8 --improve --validate --json"), 0) << last_output();
  const std::string json3 = last_output();
  EXPECT_NE(json3.find("\"improved\": true"), std::string::npos) << json3;
  EXPECT_NE(json3.find("\"valid\": true"), std::string::npos) << json3;
  LDC::Mesh_statistics_2 st0, st1;
  LDC::labeled_dual_contouring_2(lib, P::max_cell_size(8).statistics(&st0));
  LDC::labeled_dual_contouring_2(lib, P::max_cell_size(8).improve_quality(true).statistics(&st1));
  EXPECT_GT(st1.worst_min_angle, st0.worst_min_angle);
  char worst[64];
  std::snprintf(worst, sizeof worst, "\"min_angle_deg\": {\"worst\": %.6g,", st1.worst_min_angle);
  EXPECT_NE(json3.find(worst), std::string::npos) << worst << " in " << json3;
  EXPECT_EQ(run("mesh2d " + dir + "/no_such_image.nrrd -o " + mesh), 1);
  EXPECT_EQ(run("mesh2d --help"), 0);
}

// ---------------------------------------------------------------------------------------------
// Hostile and degenerate grids (issue 7, item 4) and the determinism gate (item 5).

TEST(Mesh_2, GridRuleRefusesOverflowingOrInexactCoordinates)
{
  std::vector<int> l(12, 0);
  l[5] = 1;
  struct Case { std::array<double, 2> spacing, origin; const char* message; };
  const Case cases[] = {
    {{1e300, 1}, {0, 0}, "voxel spacing 1e+300 along x is not a number in [1e-30, 1e30]"},
    {{1, 1e-31}, {0, 0}, "voxel spacing 1e-31 along y is not a number in [1e-30, 1e30]"},
    {{1, 1}, {1e300, 0}, "the voxel box reaches 1e+300 along x"},
    {{1, 1}, {0, 1e17}, "the voxel box reaches 1e+17 along y"},
    {{1e-6, 1}, {-1e4, 0}, "at most 2^32 spacings keep the grid exact"},
    {{1, 1}, {0, std::numeric_limits<double>::infinity()}, "origin inf along y is not a finite number"},
  };
  for(const Case& c : cases) {
    SCOPED_TRACE(c.message);
    const Image img = make_image(4, 3, l, c.spacing, c.origin);
    try {
      LDC::labeled_dual_contouring_2(img);
      ADD_FAILURE() << "accepted";
    } catch(const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  // Just inside the rule: 2^31 spacings from 0, tiny and huge spacings.
  for(const Case& c : {Case{{1, 1}, {2147483648.0, -2147483648.0}, ""}, Case{{1e-30, 1e-30}, {0, 0}, ""},
                       Case{{1e30, 2e29}, {-3e30, 1e31}, ""}}) {
    const Image img = make_image(4, 3, l, c.spacing, c.origin);
    LDC::Triangle_mesh_2 m;
    const auto r = mesh_and_check(img, P::default_values(), &m);
    EXPECT_TRUE(r.ok()) << r.summary();
    EXPECT_FALSE(m.triangles.empty());
  }
}

TEST(Mesh_2, LabelsNearTwoToThe32AndSinglePixels)
{
  // 2^32 - 2 (the largest meshable label) next to 0 and to 2^32 - 3, a lone pixel in a 1x1 and in
  // a background image, a single row: all mesh and validate.
  LDC::Labeled_image_2<std::uint32_t> big(5, 4);
  for(std::size_t j = 0; j < 4; ++j)
    for(std::size_t i = 0; i < 5; ++i) big.set_label(i, j, (i + j) % 2 ? 0xFFFFFFFEu : (i < 3 ? 0u : 0xFFFFFFFDu));
  for(bool bg : {false, true}) {
    LDC::Triangle_mesh_2 m;
    const auto r = mesh_and_check(big, P::mesh_background(bg), &m);
    EXPECT_TRUE(r.ok()) << r.summary();
    std::set<std::uint32_t> mats(m.triangle_materials.begin(), m.triangle_materials.end());
    EXPECT_EQ(mats.count(0xFFFFFFFEu), 1u);
    EXPECT_EQ(mats.count(0u), bg ? 1u : 0u);
  }
  {
    LDC::Labeled_image_2<std::uint32_t> one(1, 1);
    one.set_label(0, 0, 0xFFFFFFFEu);
    LDC::Triangle_mesh_2 m;
    const auto r = mesh_and_check(one, P::default_values(), &m);
    EXPECT_TRUE(r.ok()) << r.summary();
    EXPECT_NEAR(r.area, 1.0, 1e-12);
  }
  {
    Image lone(5, 5);
    lone.set_label(2, 2, 7);
    LDC::Triangle_mesh_2 m;
    const auto r = mesh_and_check(lone, P::default_values(), &m);
    EXPECT_TRUE(r.ok()) << r.summary();
    EXPECT_NEAR(r.area, 1.0, 0.5); // the pixel's diamond-to-square region
    std::set<std::uint32_t> mats(m.triangle_materials.begin(), m.triangle_materials.end());
    EXPECT_EQ(mats, std::set<std::uint32_t>{7});
  }
  // All background: nothing to mesh, an empty mesh (the CLI refuses it).
  EXPECT_TRUE(LDC::labeled_dual_contouring_2(Image(4, 4)).triangles.empty());
}

namespace {


template <class Oracle>
void expect_same_bytes_for_1_2_4_threads_2(const Oracle& oracle, const char* what)
{
  for(std::size_t maxc : {std::size_t(1), std::size_t(8)}) {
    SCOPED_TRACE(std::string(what) + (maxc > 1 ? " adaptive" : " uniform"));
    std::vector<std::string> first;
    for(int threads : {1, 2, 4}) {
      std::vector<std::string> bytes(3);
      with_tbb_threads(threads, [&] {
        const LDC::Triangle_mesh_2 m = LDC::labeled_dual_contouring_2(oracle, P::max_cell_size(maxc));
        std::ostringstream a(std::ios::binary), b(std::ios::binary), c(std::ios::binary);
        LDC::IO::write_medit_2(a, m);
        LDC::IO::write_vtu_2(b, m);
        LDC::IO::write_svg_2(c, m);
        bytes = {a.str(), b.str(), c.str()};
      });
      for(const std::string& s : bytes) EXPECT_GT(s.size(), 200u);
      if(first.empty()) first = bytes;
      else
        for(std::size_t i = 0; i < bytes.size(); ++i)
          EXPECT_TRUE(bytes[i] == first[i]) << "format " << i << " differs with " << threads << " threads";
    }
  }
}

} // namespace

TEST(Mesh_2, SameBytesWithOneTwoAndFourThreads)
{
  // A real image (the example grains), an implicit oracle (annulus), random labels.
  const auto grains = LDC::IO::read_label_image(LDC_SOURCE_DIR "/examples/data/grains_2d.nrrd");
  std::visit([](const auto& im) { expect_same_bytes_for_1_2_4_threads_2(LDC::to_labeled_image_2(im), "grains_2d"); }, grains);
  expect_same_bytes_for_1_2_4_threads_2(LDC::make_implicit_labeling_oracle_2(Shape{1}, {23, 21}, {0.7, 1.3}), "annulus");
  std::mt19937 rng(11);
  Image random(24, 19);
  for(auto& l : random.data()) l = std::uint8_t(rng() % 5);
  expect_same_bytes_for_1_2_4_threads_2(random, "random");
}

TEST(Mesh_2, MaxMemoryRefusesBeforeAllocating)
{
  std::mt19937 rng(5);
  Image img(300, 200);
  for(auto& l : img.data()) l = std::uint8_t(rng() % 3);
  // 60000 pieces at least: above 4 MB + 60000 * 141 bytes, so 8 MB is refused, 64 MB is not.
  try {
    LDC::labeled_dual_contouring_2(img, P::max_memory(8u << 20));
    ADD_FAILURE() << "accepted";
  } catch(const LDC::Memory_limit_error& e) {
    EXPECT_EQ(e.limit_bytes, std::size_t(8u << 20));
    EXPECT_GT(e.needed_bytes, std::size_t(8u << 20));
    EXPECT_LT(e.needed_bytes, std::size_t(64u << 20));
    EXPECT_NE(std::string(e.what()).find("labeled_dual_contouring_2: needs about "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(" MB, limit 8 MB"), std::string::npos) << e.what();
  }
  const LDC::Triangle_mesh_2 a = LDC::labeled_dual_contouring_2(img, P::max_memory(64u << 20));
  const LDC::Triangle_mesh_2 b = LDC::labeled_dual_contouring_2(img);
  EXPECT_EQ(a.triangles, b.triangles);
}

// parameters::progress (progress_events.h) from the 2D mesher and the 2D validator.
TEST(Mesh_2, MeshAndValidateReportRisingFractionsThenOneEnd)
{
  std::vector<std::pair<std::string, double>> events;
  auto np = P::progress([&events](const std::string& s, double f) { events.emplace_back(s, f); }).progress_delay(0);
  std::mt19937 rng(5);
  const Image img = random_image(rng, 40, 30, 4, true);
  const LDC::Triangle_mesh_2 m = LDC::labeled_dual_contouring_2(img, np);
  const auto r = LDC::validate_triangle_mesh_2(m, img, np);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(progress_stages(events), (std::vector<std::string>{"mesh", "validate"}));
  EXPECT_GT(events.size(), 4u); // fractions on the way, not only the end
}

// improve_triangle_mesh_2 (issue 9 item 7).
namespace {
double worst_min_angle_2(const LDC::Triangle_mesh_2& m)
{
  double w = 180;
  for(const auto& t : m.triangles) w = std::min(w, LDC::internal::triangle_min_angle_2(m.points[t[0]], m.points[t[1]], m.points[t[2]]));
  return w;
}
std::map<std::uint32_t, double> material_areas_2(const LDC::Triangle_mesh_2& m)
{
  std::map<std::uint32_t, double> a;
  for(std::size_t t = 0; t < m.triangles.size(); ++t)
    a[m.triangle_materials[t]] += CGAL::area(m.points[m.triangles[t][0]], m.points[m.triangles[t][1]], m.points[m.triangles[t][2]]);
  return a;
}
// What every improved mesh keeps: validity and topology, the interface segments' materials (a
// segment split at a vertex moved onto it keeps its slot and its second half comes last, of its
// materials), exact orientation, each material's area within the default budget.
template <class Oracle>
void expect_improvement_keeps_2(const LDC::Triangle_mesh_2& m, const LDC::Triangle_mesh_2& b, const Oracle& img,
                                const LDC::parameters::Named_parameters& np)
{
  const auto r = LDC::validate_triangle_mesh_2(b, img, np);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.mesh_topology, r.reference_topology);
  EXPECT_EQ(b.interface_segments.size(), b.segment_materials.size());
  ASSERT_GE(b.segment_materials.size(), m.segment_materials.size());
  EXPECT_TRUE(std::equal(m.segment_materials.begin(), m.segment_materials.end(), b.segment_materials.begin()));
  for(std::size_t e = m.segment_materials.size(); e < b.segment_materials.size(); ++e)
    EXPECT_NE(std::find(m.segment_materials.begin(), m.segment_materials.end(), b.segment_materials[e]), m.segment_materials.end());
  for(const auto& e : b.interface_segments)
    for(std::uint32_t v : e) EXPECT_LT(v, b.points.size());
  for(std::size_t t = 0; t < b.triangles.size(); ++t)
    EXPECT_EQ(CGAL::orientation(b.points[b.triangles[t][0]], b.points[b.triangles[t][1]], b.points[b.triangles[t][2]]), CGAL::LEFT_TURN);
  const auto a0 = material_areas_2(m), a1 = material_areas_2(b);
  double worst = 0;
  for(const auto& e : a0) worst = std::max(worst, std::abs(a1.at(e.first) - e.second) / e.second);
  EXPECT_LE(worst, 0.004 * (1 + 1e-9));
}
} // namespace

TEST(Improvement_2, AdaptiveGrainsReachTwentyDegreesWithInterfacesAreasAndRectangleKept)
{
  const auto grains = LDC::IO::read_label_image(LDC_SOURCE_DIR "/examples/data/grains_2d.nrrd");
  std::visit([](const auto& im) {
    const auto img = LDC::to_labeled_image_2(im);
    const auto np = P::max_cell_size(64);
    const LDC::Triangle_mesh_2 m = LDC::labeled_dual_contouring_2(img, np);
    const LDC::Triangle_mesh_2 b = LDC::improve_triangle_mesh_2(m);
    // The coarse leaves leave slivers (under 2 degrees); the 2D target is 20.
    EXPECT_LT(worst_min_angle_2(m), 5.0);
    EXPECT_GE(worst_min_angle_2(b), 20.0);
    // Valid, same topology and materials, exactly oriented, areas within the default budget.
    expect_improvement_keeps_2(m, b, img, np);
    // No triangle gained or lost, interfaces are the same vertex pairs; something did move.
    EXPECT_EQ(b.triangles.size(), m.triangles.size());
    EXPECT_EQ(b.interface_segments, m.interface_segments);
    EXPECT_NE(b.points, m.points);
    // Vertices on the rectangle stay exactly on their sides.
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for(const auto& p : m.points)
      for(int a = 0; a < 2; ++a) { lo[a] = std::min(lo[a], p[a]); hi[a] = std::max(hi[a], p[a]); }
    for(std::size_t v = 0; v < m.points.size(); ++v)
      for(int a = 0; a < 2; ++a)
        if(m.points[v][a] == lo[a] || m.points[v][a] == hi[a]) EXPECT_EQ(b.points[v][a], m.points[v][a]) << v;
  }, grains);
}

namespace {
// A Voronoi polycrystal of `grains` sites on a 1/1000-pixel grid (std::mt19937 draws only, so
// the same image everywhere), labels 1..grains.
Image site_voronoi_2(std::size_t n, std::size_t grains, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<std::array<double, 2>> sites(grains);
  for(auto& p : sites) {
    p[0] = double(rng() % (n * 1000)) / 1000.0;
    p[1] = double(rng() % (n * 1000)) / 1000.0;
  }
  Image img(n, n);
  for(std::size_t j = 0; j < n; ++j)
    for(std::size_t i = 0; i < n; ++i) {
      double best = 1e300;
      std::size_t l = 0;
      for(std::size_t k = 0; k < sites.size(); ++k) {
        const double d = std::hypot(double(i) - sites[k][0], double(j) - sites[k][1]);
        if(d < best) { best = d; l = k; }
      }
      img.set_label(i, j, std::uint8_t(1 + l));
    }
  return img;
}

// The adaptive mesh (cells up to 16 pixels) of site_voronoi_2 and its improvement, which must
// lift its slivers to the 20-degree threshold.
struct Improved_voronoi_2
{
  Image img;
  LDC::Triangle_mesh_2 mesh, improved;
  Improved_voronoi_2(std::size_t n, std::size_t grains, unsigned seed)
    : img(site_voronoi_2(n, grains, seed)), mesh(LDC::labeled_dual_contouring_2(img, P::max_cell_size(16))),
      improved(LDC::improve_triangle_mesh_2(mesh))
  {
    EXPECT_LT(worst_min_angle_2(mesh), 5.0);
    EXPECT_GE(worst_min_angle_2(improved), 20.0);
  }
};
} // namespace

// Where flips and smoothing leave a triangle under the threshold (next to a short interface
// segment between two fixed junction points), an edge split inside one material lifts it: a
// 240^2 Voronoi polycrystal of 100 grains reaches 20 degrees with one new vertex and two new
// triangles (19.38 without splits); the interface segments stay as they were.
TEST(Improvement_2, EdgeSplitsLiftWhatFlipsAndSmoothingCannot)
{
  const Improved_voronoi_2 v(240, 100, 4);
  const LDC::Triangle_mesh_2 &m = v.mesh, &b = v.improved;
  // Splits only: one vertex and two triangles each, appended; the new vertices are on no
  // interface segment.
  ASSERT_GT(b.points.size(), m.points.size());
  EXPECT_EQ(b.triangles.size() - m.triangles.size(), 2 * (b.points.size() - m.points.size()));
  EXPECT_EQ(b.interface_segments, m.interface_segments);
  expect_improvement_keeps_2(m, b, v.img, P::max_cell_size(16));
}

// A wedge at a fixed junction held by more triangles than its angle allows: contracting the
// free vertex inside it leaves fewer, wider triangles. A 120^2 Voronoi polycrystal of 40 grains
// reaches 20 degrees with one vertex and two triangles fewer (19.27 with flips and moves alone,
// 19.38 with splits too).
TEST(Improvement_2, ContractionsWidenWedgesAtFixedJunctions)
{
  const Improved_voronoi_2 v(120, 40, 3);
  const LDC::Triangle_mesh_2 &m = v.mesh, &b = v.improved;
  ASSERT_LT(b.points.size(), m.points.size());
  expect_improvement_keeps_2(m, b, v.img, P::max_cell_size(16));
  // Deterministic.
  const LDC::Triangle_mesh_2 c = LDC::improve_triangle_mesh_2(m);
  EXPECT_EQ(b.points, c.points);
  EXPECT_EQ(b.triangles, c.triangles);
}

// A wedge at a fixed junction whose free vertex no neighbour can take, because the next vertices
// along the side or the interface are too far: the vertex moves onto a new point of the side or
// interface segment opposite it (the triangle there goes, the one across the segment is split).
// A 100^2 Voronoi polycrystal of 40 grains: 14.94 degrees with flips, moves, contractions and
// splits, 20.04 with one move onto a rectangle side (one triangle fewer, one segment more); a
// 100^2 one of 20 grains: 19.91 -> 20.08 with one onto an interface between two grains.
TEST(Improvement_2, FreeVerticesMoveOntoSidesAndInterfacesAtWedges)
{
  for(int k = 0; k < 2; ++k) {
    const Improved_voronoi_2 v(100, k == 0 ? 40 : 20, k == 0 ? 1 : 2);
    const LDC::Triangle_mesh_2 &m = v.mesh, &b = v.improved;
    expect_improvement_keeps_2(m, b, v.img, P::max_cell_size(16));
    // One vertex gone, one made (the last), on one segment more; the triangle on the rectangle
    // side goes, the two on either side of an interface are split into four.
    EXPECT_EQ(b.points.size(), m.points.size());
    ASSERT_EQ(b.interface_segments.size(), m.interface_segments.size() + 1);
    EXPECT_EQ(b.triangles.size() + (k == 0 ? 1 : 0), m.triangles.size());
    const std::uint32_t x = std::uint32_t(b.points.size() - 1);
    const auto& last = b.interface_segments.back();
    std::size_t on = 0;
    for(const auto& s : b.interface_segments) on += (s[0] == x) + (s[1] == x);
    EXPECT_EQ(on, 2u);
    EXPECT_EQ(last[0], x);
    if(k == 0) {
      // On the rectangle, exactly.
      EXPECT_EQ(b.segment_materials.back()[1], LDC::outside_label);
      const auto& p = b.points[x];
      EXPECT_TRUE(p.x() == -0.5 || p.y() == -0.5 || p.x() == 99.5 || p.y() == 99.5) << p;
    } else {
      EXPECT_NE(b.segment_materials.back()[1], LDC::outside_label);
      EXPECT_NE(b.segment_materials.back()[1], 0u);
    }
  }
}

// Where no move of a free vertex onto a segment raises the worst triangle alone, the best one
// followed by smoothing around it may: an 80^2 Voronoi polycrystal of 20 grains reaches 20.04
// degrees with one such move onto an interface (19.80 without the smoothing after it).
TEST(Improvement_2, MovesOntoSegmentsWithSmoothingAfterThem)
{
  const Improved_voronoi_2 v(80, 20, 3);
  const LDC::Triangle_mesh_2 &m = v.mesh, &b = v.improved;
  expect_improvement_keeps_2(m, b, v.img, P::max_cell_size(16));
  EXPECT_EQ(b.points.size(), m.points.size());
  EXPECT_EQ(b.triangles.size(), m.triangles.size());
  ASSERT_EQ(b.interface_segments.size(), m.interface_segments.size() + 1);
  EXPECT_NE(b.segment_materials.back()[1], LDC::outside_label);
  const LDC::Triangle_mesh_2 c = LDC::improve_triangle_mesh_2(m);
  EXPECT_EQ(b.points, c.points);
  EXPECT_EQ(b.triangles, c.triangles);
}

TEST(Improvement_2, RandomImagesStayValidNeverWorseAndDeterministic)
{
  // Uniform and adaptive (tolerance 0.5 and topology only), background meshed and not.
  std::mt19937 rng(11);
  std::size_t improved = 0;
  for(int k = 0; k < 160; ++k) {
    const Image img = random_image(rng, 4 + rng() % 28, 4 + rng() % 28, 2 + int(rng() % 4), k % 3 != 0);
    auto np = P::mesh_background(k % 2 == 1);
    if(k % 4 >= 2) np.max_cell_size(16).approximation_error(k % 8 >= 4 ? 1e9 : 0.5);
    const LDC::Triangle_mesh_2 m = LDC::labeled_dual_contouring_2(img, np);
    const LDC::Triangle_mesh_2 b = LDC::improve_triangle_mesh_2(m, np);
    const auto r = LDC::validate_triangle_mesh_2(b, img, np);
    ASSERT_TRUE(r.ok()) << "image " << k << ": " << r.summary();
    EXPECT_GE(worst_min_angle_2(b), worst_min_angle_2(m)) << k;
    improved += worst_min_angle_2(b) > worst_min_angle_2(m);
    const LDC::Triangle_mesh_2 c = LDC::improve_triangle_mesh_2(m, np);
    EXPECT_EQ(b.points, c.points) << k;
    EXPECT_EQ(b.triangles, c.triangles) << k;
  }
  EXPECT_GT(improved, 20u);
}

namespace {
// The double determinant the exact predicate guards against, and a seeded uniform draw in [0, 1)
// (an LCG, the same sequence everywhere), for the near-degenerate configurations below.
double naive_orientation_2(const LDC::Triangle_mesh_2::Point_2& a, const LDC::Triangle_mesh_2::Point_2& b,
                           const LDC::Triangle_mesh_2::Point_2& c)
{
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
struct Uniform_lcg
{
  std::uint64_t seed;
  double operator()()
  {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) * (1.0 / 9007199254740992.0);
  }
};
} // namespace

// The 2D counterpart of RobustPredicates.FlipRefusesWhatTheExactPredicateRejects (3D): a flip of
// pq in the quadrilateral r p s q where s lies within rounding error of the line through r and p,
// so the new triangle (r, p, s) is nearly flat. A flip the exact predicate rejects must be refused,
// also where the naive double determinant accepts it; what improve_triangle_mesh_2 returns
// for such meshes has every triangle counterclockwise by the exact predicate.
TEST(RobustPredicates_2, FlipRefusesWhatTheExactPredicateRejects)
{
  using LDC::internal::Triangle_complex_2;
  typedef LDC::Triangle_mesh_2::Point_2 Point_2;
  const auto naive = naive_orientation_2;
  Uniform_lcg uniform{2026};
  std::size_t trials = 0, accepted = 0, mismatches = 0, refused_mismatches = 0;
  for(int t = 0; t < 4000; ++t) {
    const Point_2 r(0.1 + 1e-3 * uniform(), 0.3 + 1e-3 * uniform()), p(1.7 + 1e-3 * uniform(), 0.9 + 1e-3 * uniform());
    const Point_2 q(0.8, 2.5);
    // s beyond p on the line r p, then moved by a few units in the last place.
    const double k = 1.2 + 0.6 * uniform();
    const Point_2 s(r.x() + k * (p.x() - r.x()) + (uniform() - 0.5) * 4e-15, r.y() + k * (p.y() - r.y()) + (uniform() - 0.5) * 4e-15);
    LDC::Triangle_mesh_2 m;
    m.points = {r, p, q, s};
    m.triangles = {{0, 1, 2}, {3, 2, 1}};
    m.triangle_materials = {1, 1};
    if(CGAL::orientation(r, p, q) != CGAL::LEFT_TURN || CGAL::orientation(s, q, p) != CGAL::LEFT_TURN) continue;
    ++trials;
    Triangle_complex_2 C(m);
    // Vertex 0 (r) of triangle 0 is opposite pq: the flip makes (r, p, s) and (r, s, q).
    const bool exact = CGAL::orientation(r, p, s) == CGAL::LEFT_TURN && CGAL::orientation(r, s, q) == CGAL::LEFT_TURN;
    const bool by_double = naive(r, p, s) > 0 && naive(r, s, q) > 0;
    // Legal: a quality, not -1. A triangle the exact test calls counterclockwise but the double
    // one does not also gets -1 (triangle_min_angle_2), which only refuses more.
    const bool legal = C.flipped_quality(0, 0) >= 0;
    if(!exact) EXPECT_FALSE(legal);
    accepted += legal;
    if(by_double != exact) {
      ++mismatches;
      refused_mismatches += !legal && by_double;
    }
    const LDC::Triangle_mesh_2 out = LDC::improve_triangle_mesh_2(m, LDC::parameters::improvement_threshold(60));
    ASSERT_EQ(out.triangles.size(), 2u);
    for(const auto& T : out.triangles) EXPECT_EQ(CGAL::orientation(out.points[T[0]], out.points[T[1]], out.points[T[2]]), CGAL::LEFT_TURN);
  }
  EXPECT_GT(trials, 3000u);
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(mismatches, 0u) << "no configuration where the double orientation is wrong";
  EXPECT_GT(refused_mismatches, 0u) << "no flip the double test would have accepted wrongly";
}

// The same for a move of a free vertex r onto a point x of the segment qp opposite it: its other
// triangle (r, p, w) becomes (x, p, w), with w within rounding error of the line through x and p.
// The move must be refused where the exact predicate finds (x, p, w) not counterclockwise, also
// where the double determinant does.
TEST(RobustPredicates_2, MoveOntoASegmentRefusesWhatTheExactPredicateRejects)
{
  using LDC::internal::Triangle_complex_2;
  typedef LDC::Triangle_mesh_2::Point_2 Point_2;
  const auto naive = naive_orientation_2;
  Uniform_lcg uniform{2027};
  std::size_t trials = 0, accepted = 0, refused_mismatches = 0;
  for(int t = 0; t < 4000; ++t) {
    const Point_2 q(0.1 + 1e-3 * uniform(), 0.3 + 1e-3 * uniform()), p(1.7 + 1e-3 * uniform(), 0.9 + 1e-3 * uniform());
    const Point_2 r(0.9, -1.5);
    const double f = 0.3 + 0.4 * uniform();
    const Point_2 x(q.x() + f * (p.x() - q.x()), q.y() + f * (p.y() - q.y()));
    // w beyond p on the line x p, then moved by a few units in the last place.
    const double k = 1.2 + 0.6 * uniform();
    const Point_2 w(x.x() + k * (p.x() - x.x()) + (uniform() - 0.5) * 4e-15, x.y() + k * (p.y() - x.y()) + (uniform() - 0.5) * 4e-15);
    LDC::Triangle_mesh_2 m;
    m.points = {r, p, q, w};
    m.triangles = {{0, 1, 2}, {0, 3, 1}};
    m.triangle_materials = {1, 1};
    if(CGAL::orientation(r, p, q) != CGAL::LEFT_TURN || CGAL::orientation(r, w, p) != CGAL::LEFT_TURN) continue;
    ++trials;
    Triangle_complex_2 C(m);
    // Vertex 0 (r) of triangle 0 is opposite pq; its other triangle (r, w, p) becomes (x, w, p).
    const bool exact = CGAL::orientation(x, w, p) == CGAL::LEFT_TURN;
    const bool by_double = naive(x, w, p) > 0;
    const bool legal = C.snap_quality(0, 0, x) >= 0;
    if(!exact) EXPECT_FALSE(legal) << t;
    accepted += legal;
    refused_mismatches += !exact && by_double && !legal;
  }
  EXPECT_GT(trials, 3000u);
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(refused_mismatches, 0u) << "no move the double test would have accepted wrongly";
}
