// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H

// What each material's measure (volume in 3D, area in 2D) may still change during the quality
// improvement: a move is charged with the change of each material around the vertex, and refused
// once a material's net change would pass `tolerance` of its measure at the start. The geometry
// (which cells, which measure) is the caller's: volume_budget_3.h, smoothing_2.h.

#include <algorithm>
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

  /// Measures the materials should have (sorted by material): a change is also refused where it
  /// takes a listed material farther than `tolerance` of its target from it, and farther than it
  /// was (the mesher's volume check, material_volumes_3.h, is not undone by the improvement).
  void set_targets(const Measures& targets, double tolerance)
  {
    m_targets = targets;
    m_target_tolerance = tolerance;
  }

  /// Whether the change from `before` to `after` (same materials: a move never changes an
  /// element's material) keeps every material within its budget.
  bool allows(const Measures& before, const Measures& after) const
  {
    for(std::size_t i = 0; i < before.size(); ++i) {
      const auto& m = m_material.at(before[i].first);
      const double change = after[i].second - before[i].second;
      if(std::abs(m.second + change) > m_tolerance * m.first) return false;
      if(m_targets.empty()) continue;
      const auto t = std::lower_bound(m_targets.begin(), m_targets.end(), std::make_pair(before[i].first, -HUGE_VAL));
      if(t == m_targets.end() || t->first != before[i].first) continue;
      const double now = std::abs(m.first + m.second - t->second), next = std::abs(m.first + m.second + change - t->second);
      if(next > m_target_tolerance * t->second && next > now) return false;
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
  Measures m_targets;
  double m_target_tolerance = 0;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H
