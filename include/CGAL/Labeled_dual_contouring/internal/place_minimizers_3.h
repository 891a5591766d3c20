// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_PLACE_MINIMIZERS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_PLACE_MINIMIZERS_3_H

// Positions of the minimizers (one per used piece) and of the centres of split cells in the
// mesh (algorithm.md section 4): at the QEF or the safe position, or, for the orientation repair
// (orientation_repair_3.h), part of the way from one to the other.

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/internal/vertex_ids_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

template <class Oracle>
class Minimizer_placement_3
{
public:
  typedef Tetrahedral_mesh_3::Point_3 Point_3;
  // A minimizer at step s sits at safe + repair_fraction(s) (qef - safe); the last step is the
  // safe position.
  static constexpr std::uint8_t safe_step = 5;
  static double repair_fraction(std::uint8_t s)
  {
    static const double f[safe_step + 1] = {1.0, 0.8, 0.6, 0.4, 0.2, 0.0};
    return f[s];
  }

  Minimizer_placement_3(const Octree_3& tree, const Adaptive_octree_3<Oracle>& adapt, const Minimizers_3<Oracle>& mins,
                        const Vertex_ids_3& ids)
    : t_(tree), a_(adapt), m_(mins), ids_(ids), coarse_(adapt.active() ? ids.used_pieces : 0, 0) {}

  // Used pieces are vertices [piece_base(), piece_base() + used_pieces()).
  std::size_t piece_base() const { return ids_.piece_base; }
  std::size_t used_pieces() const { return ids_.used_pieces; }
  // Used piece i (from piece_base) is a leaf above one cell: its repair steps are gradual (a
  // finest piece's safe position is at most half a cell away, and jumping there gives the better
  // tets).
  bool is_coarse(std::size_t i) const { return !coarse_.empty() && coarse_[i]; }

  // Every minimizer at its QEF position (qef) or its safe one, every centre at its cell's centre.
  template <class Loop>
  void place_all(Tetrahedral_mesh_3& mesh, bool qef, const Loop& loop, const parameters::Named_parameters& np)
  {
    {
      Stage_progress_3 prog(np, "minimizers", t_.ext_cells(2));
      loop(0, t_.ext_cells(2), [&](std::size_t K) {
        place_layer(mesh, K, qef, nullptr, nullptr);
        prog.step();
      });
    }
    for(std::size_t i = 0; i < ids_.split_cells.size(); ++i)
      if(ids_.centre[i] != no_vertex_3) {
        std::size_t C[3];
        t_.cell_coords(ids_.split_cells[i], C);
        const Vec_3 x = m_.cell_centre(C);
        mesh.points[ids_.centre[i]] = Point_3(x[0], x[1], x[2]);
      }
  }

  // The used pieces i with moved[i] == 1 at the position of their step[i].
  template <class Loop>
  void place_moved(Tetrahedral_mesh_3& mesh, const std::vector<std::uint8_t>& moved, const std::vector<std::uint8_t>& step,
                   const Loop& loop)
  {
    loop(0, t_.ext_cells(2), [&](std::size_t K) { place_layer(mesh, K, false, &moved, &step); });
  }

private:
  void place_layer(Tetrahedral_mesh_3& mesh, std::size_t K, bool qef, const std::vector<std::uint8_t>* only,
                   const std::vector<std::uint8_t>* step)
  {
    const std::size_t base = ids_.piece_base;
    const bool adaptive = a_.active();
    for(std::size_t J = 0; J < t_.ext_cells(1); ++J)
      for(std::size_t I = 0; I < t_.ext_cells(0); ++I) {
        const std::size_t cid = t_.cell_index(I, J, K);
        const std::uint32_t f = t_.first_piece[cid], e = t_.first_piece[cid + 1];
        for(std::uint32_t pc = f; pc < e; ++pc) {
          const std::uint32_t v = ids_.piece[pc];
          if(v == no_vertex_3) continue;
          if(only && (*only)[v - base] != 1) continue;
          const std::size_t C[3] = {I, J, K};
          const bool is_coarse = adaptive && a_.level(cid) > 0;
          // Recorded by the first placement, which visits every piece anyway; each entry is
          // written from one layer only.
          if(is_coarse && !step) coarse_[v - base] = 1;
          auto at = [&](bool q) { return is_coarse ? a_.coarse_piece(C, q) : m_.piece(I, J, K, int(pc - f), q); };
          Vec_3 x = at(qef);
          if(step && (*step)[v - base] < safe_step) {
            const Vec_3 y = at(true);
            const double fr = repair_fraction((*step)[v - base]);
            for(int a = 0; a < 3; ++a) x[a] += fr * (y[a] - x[a]);
          }
          mesh.points[v] = Point_3(x[0], x[1], x[2]);
        }
      }
  }

  const Octree_3& t_;
  const Adaptive_octree_3<Oracle>& a_;
  const Minimizers_3<Oracle>& m_;
  const Vertex_ids_3& ids_;
  std::vector<std::uint8_t> coarse_;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
