// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VOLUME_BUDGET_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VOLUME_BUDGET_3_H

// What each material's volume may still change. An interface vertex projected back onto the
// unimproved interface keeps the interface in place but not the volumes on its sides: the new
// triangles are chords of the old ones. Many small moves on a small grain add up (17% for one
// IN100 grain before this budget), so every move is charged to the materials around the vertex,
// and refused once a material's net change would pass `tolerance` of its volume. Flips, edge
// removals and splits inside one material change no material's volume and are not charged.

#include <CGAL/Labeled_dual_contouring/internal/improvement/material_budget.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>

#include <CGAL/Kernel/global_functions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Material_volume_budget_3 : public Material_budget
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Measures Volumes;

  Material_volume_budget_3(const Improvement_complex_3& C, double tolerance) : Material_budget(tolerance), m_c(C)
  {
    for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it)
      if(!C.is_infinite(it)) add_to_total(it->info(), volume(Cell_handle(it)));
  }

  /// The volume of each material among `cells` (finite ones), sorted by material.
  Volumes star_volumes(const std::vector<Cell_handle>& cells) const
  {
    Volumes v;
    for(Cell_handle c : cells) {
      if(m_c.is_infinite(c)) continue;
      auto it = std::find_if(v.begin(), v.end(), [&](const std::pair<std::uint32_t, double>& e) { return e.first == c->info(); });
      if(it == v.end()) v.emplace_back(c->info(), volume(c));
      else it->second += volume(c);
    }
    std::sort(v.begin(), v.end());
    return v;
  }

  /// Whether moving a vertex whose star (`cells`, infinite ones included) has these volumes can
  /// change a material's volume. Not inside one material, whose volume is the star's, which a move
  /// inside the star keeps; nor on the box, where moves stay in the box planes. But a star of one
  /// material against the unmeshed background (an infinite cell of label 0) can: the background's
  /// side of the move is not in the star.
  bool charged(const Volumes& before, const std::vector<Cell_handle>& cells) const
  {
    if(before.size() >= 2) return true;
    for(Cell_handle c : cells)
      if(m_c.is_infinite(c) && c->info() != outside_label) return true;
    return false;
  }

private:
  static double volume(Cell_handle c)
  {
    return CGAL::volume(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
  }

  const Improvement_complex_3& m_c;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_VOLUME_BUDGET_3_H
