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

  void add_to_total(std::uint32_t material, double measure) { m_material[material].start += measure; }

  /// Measures the materials should have: a change is also refused where it takes a listed
  /// material farther than `tolerance` of its target from it, and farther than it was (the
  /// mesher's volume check, material_volumes_3.h, is not undone by the improvement).
  void set_targets(const Measures& targets, double tolerance)
  {
    for(const auto& t : targets) m_material[t.first].target = t.second;
    m_target_tolerance = tolerance;
  }

  /// Whether the change from `before` to `after` (same materials: a move never changes an
  /// element's material) keeps every material within its budget.
  bool allows(const Measures& before, const Measures& after) const
  {
    for(std::size_t i = 0; i < before.size(); ++i) {
      const Material& m = m_material.at(before[i].first);
      const double change = after[i].second - before[i].second;
      if(std::abs(m.change + change) > m_tolerance * m.start) return false;
      if(!(m.target >= 0)) continue;
      const double now = std::abs(m.start + m.change - m.target), next = std::abs(m.start + m.change + change - m.target);
      if(next > m_target_tolerance * m.target && next > now) return false;
    }
    return true;
  }

  void charge(const Measures& before, const Measures& after)
  {
    for(std::size_t i = 0; i < before.size(); ++i) m_material[before[i].first].change += after[i].second - before[i].second;
  }

private:
  struct Material
  {
    double start = 0, change = 0; // measure at the start, net change
    double target = -1;           // set_targets(); negative: none
  };
  double m_tolerance;
  std::unordered_map<std::uint32_t, Material> m_material;
  double m_target_tolerance = 0;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H
