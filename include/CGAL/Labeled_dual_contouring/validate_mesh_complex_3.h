// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_VALIDATE_MESH_COMPLEX_3_H
#define CGAL_LABELED_DUAL_CONTOURING_VALIDATE_MESH_COMPLEX_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/c3t3_conversion.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <cstddef>
#include <cstdint>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// Judges a `CGAL::Mesh_complex_3_in_triangulation_3` (from `CGAL::make_mesh_3()`, a remeshing,
/// `to_c3t3()`) against the labeled image `oracle`, with the checks of
/// `validate_tetrahedral_mesh_3()` applied to `from_c3t3(c3t3)`. Cells in the complex are the
/// tetrahedra, their subdomain index the material. Finite cells out of the complex stand for label
/// 0 when the image has it, else for the outside of the image (`outside_label`); with
/// `np.mesh_background(true)` they are tetrahedra of material 0.
///
/// Mesh_3 meshes do not fill the voxel box and their elements span several voxels, so on them
/// the checks `boundary`, `interface`, `locality` and `coverage`, which encode this package's
/// lattice construction, fail by design; the others (orientation, conformity, manifoldness,
/// topology per material, lost grains, closed interfaces) are the ones to read.
template <class C3t3, class Oracle>
Validation_report_3 validate_tetrahedral_mesh_3(const C3t3& c3t3, const Oracle& oracle,
                                                const parameters::Named_parameters& np = parameters::default_values())
{
  bool has_zero = false;
  const auto& n = oracle.dimensions();
  for(std::size_t k = 0; k < std::size_t(n[2]) && !has_zero; ++k)
    for(std::size_t j = 0; j < std::size_t(n[1]) && !has_zero; ++j)
      for(std::size_t i = 0; i < std::size_t(n[0]); ++i)
        if(oracle.label(i, j, k) == 0) { has_zero = true; break; }
  const std::uint32_t out = (has_zero || np.mesh_background_) ? 0u : outside_label;
  return validate_tetrahedral_mesh_3(internal::from_c3t3_3(c3t3, np.mesh_background_, out), oracle, np);
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_VALIDATE_MESH_COMPLEX_3_H
