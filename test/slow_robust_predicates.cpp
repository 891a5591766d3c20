// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// 100,000 random legal operations on perturbed meshes, every new tetrahedron checked with exact
// constructions (label slow).

#include "robust_predicates_3.h"

#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <gtest/gtest.h>

namespace LDC = CGAL::Labeled_dual_contouring;

TEST(SlowRobustPredicates, HundredThousandRandomOperations)
{
  using namespace ldc_robust;
  const auto img = LDC::voronoi_polycrystal_3({14, 12, 10}, 9, 4);
  // Grid-snapped (cell centres) and QEF meshes; the first 50,000 operations also perturb the
  // second run's input.
  for(int qef = 0; qef < 2; ++qef) {
    const LDC::Tetrahedral_mesh_3 m = LDC::labeled_dual_contouring_3(img, LDC::parameters::use_qef(qef == 1));
    LDC::Tetrahedral_mesh_3 out;
    const std::size_t applied = random_operations(m, 50000, 1000 + qef, &out);
    EXPECT_GT(applied, 5000u);
    const auto r = LDC::validate_tetrahedral_mesh_3(out, img);
    EXPECT_EQ(r.count(LDC::Check_3::orientation), 0u);
    EXPECT_EQ(r.count(LDC::Check_3::topology), 0u);
    EXPECT_EQ(r.count(LDC::Check_3::interface), 0u);
    EXPECT_EQ(r.count(LDC::Check_3::face), 0u);
  }
}
