// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_2.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <gtest/gtest.h>

#include <cmath>

namespace LDC = CGAL::Labeled_dual_contouring;

TEST(Labeled_image_3, LayoutIsXFastest)
{
  LDC::Labeled_image_3<std::uint8_t> img(3, 4, 5);
  img.set_label(2, 1, 3, 7);
  EXPECT_EQ(img.data()[2 + 3 * (1 + 4 * 3)], 7);
  EXPECT_EQ(img.label(2, 1, 3), 7);
  EXPECT_THROW(LDC::Labeled_image_3<std::uint8_t>(0, 1, 1), std::invalid_argument);
}

TEST(Labeled_image_3, PlanarInterfaceNormalIsAxis)
{
  // x < 3 is material 1, x >= 3 is material 2: every crossing is at mid-segment, normal +x.
  LDC::Labeled_image_3<std::uint16_t> img(6, 5, 4, {2.0, 1.0, 0.5});
  for(std::size_t k = 0; k < 4; ++k)
    for(std::size_t j = 0; j < 5; ++j)
      for(std::size_t i = 0; i < 6; ++i) img.set_label(i, j, k, i < 3 ? 1 : 2);
  for(std::size_t j = 0; j < 5; ++j) {
    const auto h = img.crossing(2, j, 1, 0);
    EXPECT_DOUBLE_EQ(h.t, 0.5);
    EXPECT_DOUBLE_EQ(h.normal[0], 1.0);
    EXPECT_DOUBLE_EQ(h.normal[1], 0.0);
    EXPECT_DOUBLE_EQ(h.normal[2], 0.0);
  }
}

TEST(Labeled_image_2, DiagonalStaircaseNormalIsDiagonal)
{
  // Material 2 where i + j >= 8: a 45-degree staircase.
  LDC::Labeled_image_2<std::uint8_t> img(8, 8, {1.0, 1.0});
  for(std::size_t j = 0; j < 8; ++j)
    for(std::size_t i = 0; i < 8; ++i) img.set_label(i, j, i + j >= 8 ? 2 : 1);
  const auto h = img.crossing(3, 4, 0); // (3,4) -> (4,4)
  EXPECT_NEAR(h.normal[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(h.normal[1], std::sqrt(0.5), 1e-12);
}

TEST(Implicit_labeling_oracle_3, BallCrossingIsOnTheSphere)
{
  const double r = 3.3;
  auto ball = [r](const CGAL::Epick::Point_3& p) -> std::uint32_t {
    return p.x() * p.x() + p.y() * p.y() + p.z() * p.z() < r * r ? 1 : 0;
  };
  auto oracle = LDC::make_implicit_labeling_oracle_3(ball, {9, 9, 9}, {1, 1, 1}, {-4, -4, -4});
  std::size_t checked = 0;
  for(std::size_t k = 0; k < 9; ++k)
    for(std::size_t j = 0; j < 9; ++j)
      for(std::size_t i = 0; i + 1 < 9; ++i) {
        if(oracle.label(i, j, k) == oracle.label(i + 1, j, k)) continue;
        const auto h = oracle.crossing(i, j, k, 0);
        const double x = -4 + double(i) + h.t, y = -4 + double(j), z = -4 + double(k);
        EXPECT_NEAR(std::sqrt(x * x + y * y + z * z), r, 1e-9);
        // The normal of a sphere is radial; the sign follows the segment direction 1 -> 0 or 0 -> 1.
        const double len = std::sqrt(x * x + y * y + z * z);
        const double sign = oracle.label(i, j, k) == 1 ? 1.0 : -1.0;
        EXPECT_GT(sign * (h.normal[0] * x + h.normal[1] * y + h.normal[2] * z) / len, 0.99);
        ++checked;
      }
  EXPECT_GT(checked, 20u);
}

