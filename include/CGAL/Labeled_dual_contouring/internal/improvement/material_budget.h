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

  /// A thread's charges held back while it works ahead of the budget (the improvement's waves,
  /// improve_tetrahedral_mesh_3.h): `allows` sees the budget as it would be after them, with the
  /// same arithmetic; the materials it looked at are listed, so that the caller knows whether a
  /// charge made since (`charged_since`) could have changed an answer.
  struct Speculation
  {
    std::vector<std::pair<std::uint32_t, double>> change; // the material's change after the held charges
    std::vector<std::pair<Measures, Measures>> charges;   // held: before, after, in order
    std::vector<std::uint32_t> consulted;                 // materials `allows` looked at, once each
    void clear()
    {
      change.clear();
      charges.clear();
      consulted.clear();
    }
  };
  /// The calling thread's speculation (null: charges are made at once).
  static Speculation*& speculation()
  {
    static thread_local Speculation* s = nullptr;
    return s;
  }
  /// Makes `s` the calling thread's speculation for its lifetime.
  struct Speculating
  {
    explicit Speculating(Speculation& s) : outer(speculation()) { speculation() = &s; }
    ~Speculating() { speculation() = outer; }
    Speculating(const Speculating&) = delete;
    Speculating& operator=(const Speculating&) = delete;
    Speculation* outer;
  };

  /// Charges made so far; whether one of `materials` was charged after the count was `count`.
  std::uint64_t charge_count() const { return m_charges; }
  bool charged_since(const std::vector<std::uint32_t>& materials, std::uint64_t count) const
  {
    for(std::uint32_t m : materials) {
      auto it = m_material.find(m);
      if(it != m_material.end() && it->second.charged_at > count) return true;
    }
    return false;
  }
  /// Makes the charges a speculation held, in their order, if the budget allows each of them
  /// now (true), else none (false).
  bool commit(const Speculation& s)
  {
    bool ok = true;
    {
      Speculation check;
      const Speculating speculating(check);
      for(const auto& c : s.charges) {
        if(!(ok = allows(c.first, c.second))) break;
        charge(c.first, c.second);
      }
    }
    if(ok)
      for(const auto& c : s.charges) charge(c.first, c.second);
    return ok;
  }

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
    Speculation* const s = speculation();
    for(std::size_t i = 0; i < before.size(); ++i) {
      const Material& m = m_material.at(before[i].first);
      double m_change = m.change;
      if(s) {
        if(std::find(s->consulted.begin(), s->consulted.end(), before[i].first) == s->consulted.end())
          s->consulted.push_back(before[i].first);
        for(const auto& e : s->change)
          if(e.first == before[i].first) m_change = e.second;
      }
      const double change = after[i].second - before[i].second;
      if(std::abs(m_change + change) > m_tolerance * m.start) return false;
      if(!(m.target >= 0)) continue;
      const double now = std::abs(m.start + m_change - m.target), next = std::abs(m.start + m_change + change - m.target);
      if(next > m_target_tolerance * m.target && next > now) return false;
    }
    return true;
  }

  void charge(const Measures& before, const Measures& after)
  {
    Speculation* const s = speculation();
    if(s) s->charges.emplace_back(before, after);
    for(std::size_t i = 0; i < before.size(); ++i) {
      const std::uint32_t material = before[i].first;
      const double change = after[i].second - before[i].second;
      if(!s) {
        charge_one(material, change);
        continue;
      }
      auto it = std::find_if(s->change.begin(), s->change.end(), [&](const std::pair<std::uint32_t, double>& e) { return e.first == material; });
      if(it == s->change.end()) s->change.emplace_back(material, m_material.at(material).change + change);
      else it->second += change;
    }
  }

private:
  void charge_one(std::uint32_t material, double change)
  {
    Material& m = m_material[material];
    m.change += change;
    m.charged_at = ++m_charges;
  }

  struct Material
  {
    double start = 0, change = 0; // measure at the start, net change
    double target = -1;           // set_targets(); negative: none
    std::uint64_t charged_at = 0; // the charge count after its last charge
  };
  std::uint64_t m_charges = 0;
  double m_tolerance;
  std::unordered_map<std::uint32_t, Material> m_material;
  double m_target_tolerance = 0;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_MATERIAL_BUDGET_H
