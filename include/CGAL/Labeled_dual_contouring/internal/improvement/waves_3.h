// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_WAVES_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_WAVES_3_H

// Waves of the improvement's rounds (improve_tetrahedral_mesh_3.h). A round treats its
// scheduled cells worst first. A wave takes from the cells still to be treated, in that order,
// each cell whose region (the vertices of the stars of its four vertices) meets no vertex claimed
// in the wave so far; a cell that meets one is left for a later wave and claims its region all
// the same, so that no later cell overlapping it is treated before it. Within a wave the regions are
// disjoint. What the operations on a cell read (its faces' and edges' neighbours, the edge
// rings and their chords, the stars of its vertices, their positions and the labels across
// their faces) lies in cells with a vertex in its region, and what they change (flips,
// contractions onto a vertex of the cell, moves of its vertices, its label, a split of one of
// its edges) lies in cells that hold one of its vertices, all of whose vertices are in its
// region; so no cell one of them changes is read by another. Hence the flips, contractions and
// smoothing of a wave's cells are worked out from the wave's start, in parallel, and are what
// they would be at each cell's turn. The one state shared beyond the regions is the volume
// budget, read through a speculation (material_budget.h): at its turn a cell's plan is checked
// against the budget as it is then, and worked out again where that no longer allows it. The
// waves depend on the mesh alone, so the output depends neither on the threads nor on
// `parallel`.

#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Improvement_waves_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;

  explicit Improvement_waves_3(const Improvement_complex_3& C) : m_c(C) {}

  /// Starts a wave (no vertex claimed).
  void start()
  {
    if(m_claim.size() < m_c.vertices.size()) m_claim.resize(m_c.vertices.size(), 0);
    ++m_wave;
  }

  /// Claims the vertices `v`; whether none of them was claimed in this wave before.
  bool claim_vertices(const std::array<std::uint32_t, 4>& v)
  {
    bool free = true;
    for(std::uint32_t x : v) free &= m_claim[x] != m_wave;
    for(std::uint32_t x : v) m_claim[x] = m_wave;
    return free;
  }

  /// Claims c's region (the vertices of the stars of its vertices); whether none of them was
  /// claimed in this wave before.
  bool claim_region(Cell_handle c)
  {
    m_cells.clear();
    for(int i = 0; i < 4; ++i) m_c.star(c->vertex(i), m_cells);
    // A vertex is in several of the cells: all are tested before any is claimed.
    bool free = true;
    for(Cell_handle s : m_cells)
      for(int i = 0; i < 4; ++i)
        if(s->vertex(i) != m_c.infinite) free &= m_claim[s->vertex(i)->info()] != m_wave;
    for(Cell_handle s : m_cells)
      for(int i = 0; i < 4; ++i)
        if(s->vertex(i) != m_c.infinite) m_claim[s->vertex(i)->info()] = m_wave;
    return free;
  }

private:
  const Improvement_complex_3& m_c;
  std::vector<std::uint32_t> m_claim; // the wave that claimed each vertex
  std::uint32_t m_wave = 0;
  std::vector<Cell_handle> m_cells;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_WAVES_3_H
