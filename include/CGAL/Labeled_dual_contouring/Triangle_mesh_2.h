// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_TRIANGLE_MESH_2_H
#define CGAL_LABELED_DUAL_CONTOURING_TRIANGLE_MESH_2_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>

#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// A conforming multi-material triangle mesh of a 2D image, with its interface segments.
/// Every triangle is counterclockwise under `CGAL::orientation` (exact predicates).
/// Each interface segment separates the materials `segment_materials[s] = (a, b)`, `a` on its left:
/// `a < b` between two meshed materials, `(m, 0)` against the unmeshed background and
/// `(m, outside_label)` on the image rectangle.
struct Triangle_mesh_2
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel Kernel;
  typedef Kernel::Point_2 Point_2;

  std::vector<Point_2> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> triangle_materials;
  std::vector<std::array<std::uint32_t, 2>> interface_segments;
  std::vector<std::array<std::uint32_t, 2>> segment_materials;
};

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
