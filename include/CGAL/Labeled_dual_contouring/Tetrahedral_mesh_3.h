// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_TETRAHEDRAL_MESH_3_H
#define CGAL_LABELED_DUAL_CONTOURING_TETRAHEDRAL_MESH_3_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>

#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// A conforming multi-material tetrahedral mesh together with its interface triangles.
/// Every tetrahedron is positively oriented under `CGAL::orientation` (exact predicates).
/// Each interface triangle separates the materials `triangle_materials[t] = (a, b)`: `a < b` between
/// two meshed materials, `(m, 0)` against the unmeshed background and `(m, outside_label)` on the
/// image box. Its normal points from the first material to the second.
struct Tetrahedral_mesh_3
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel Kernel;
  typedef Kernel::Point_3 Point_3;

  std::vector<Point_3> points;
  std::vector<std::array<std::uint32_t, 4>> tetrahedra;
  std::vector<std::uint32_t> tetrahedron_materials;
  std::vector<std::array<std::uint32_t, 3>> interface_triangles;
  std::vector<std::array<std::uint32_t, 2>> triangle_materials;

  void clear()
  {
    points.clear();
    tetrahedra.clear();
    tetrahedron_materials.clear();
    interface_triangles.clear();
    triangle_materials.clear();
  }
};

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
