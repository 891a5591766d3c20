// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H

// What each material's measure (volume in 3D, area in 2D) may still change during the quality
// improvement: a move is charged with the change of each material around the vertex, and refused
// once a material's net change would pass `tolerance` of its measure at the start. The geometry
// (which cells, which measure) is the caller's: volume_budget_3.h, smoothing_2.h.

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Material_budget
{
public:
  /// A measure per material, sorted by material (a star's, before or after a move).
  typedef std::vector<std::pair<std::uint32_t, double>> Measures;

  explicit Material_budget(double tolerance) : m_tolerance(tolerance) {}

  void add_to_total(std::uint32_t material, double measure) { m_material[material].first += measure; }

  /// Whether the change from `before` to `after` (same materials: a move never changes an
  /// element's material) keeps every material within its budget.
  bool allows(const Measures& before, const Measures& after) const
  {
    for(std::size_t i = 0; i < before.size(); ++i) {
      const auto& m = m_material.at(before[i].first);
      if(std::abs(m.second + after[i].second - before[i].second) > m_tolerance * m.first) return false;
    }
    return true;
  }

  void charge(const Measures& before, const Measures& after)
  {
    for(std::size_t i = 0; i < before.size(); ++i) m_material[before[i].first].second += after[i].second - before[i].second;
  }

private:
  double m_tolerance;
  std::unordered_map<std::uint32_t, std::pair<double, double>> m_material; // measure at the start, net change
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H
