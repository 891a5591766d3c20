// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ORIENTATION_REPAIR_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ORIENTATION_REPAIR_3_H

// Orientation repair of the extracted 3D mesh (algorithm.md section 4). Only the minimizers (tet
// slots 2 and 3) move towards their safe positions: those of coarse leaves one step per round, so
// that they stay as close to their QEF positions as the tets around them allow (jumping straight
// to the centre of a large leaf cost a grain of quadDomainCube 22% of its volume, 9.5% with the
// steps), those of finest cells straight there. A tet whose minimizers are both at their safe
// positions is positive, and every round advances at least one minimizer, so the loop ends.

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_3.h>
#include <CGAL/Labeled_dual_contouring/internal/place_minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Repair_counts_3
{
  std::size_t minimizers_reset = 0, coarse_minimizers_reset = 0, rounds = 0;
};

// Until every tet is positive under exact CGAL::orientation: minimizers of negative or flat tets,
// then of slivers, step towards their safe positions. Throws std::logic_error if a tet is not
// positive with both minimizers safe (the safe-position argument failed). With use_qef false
// every minimizer already is at its safe position.
template <class Oracle, class Loop>
Repair_counts_3 repair_orientation_3(Tetrahedral_mesh_3& mesh, Minimizer_placement_3<Oracle>& placement, bool use_qef,
                                     const Loop& loop, const parameters::Named_parameters& np)
{
  typedef Tetrahedral_mesh_3::Point_3 Point_3;
  const std::uint8_t safe_step = Minimizer_placement_3<Oracle>::safe_step;
  const std::size_t piece_base = placement.piece_base(), n = placement.used_pieces();
  // step: how far towards the safe position (0 = QEF, safe_step = safe); moved: in this round.
  std::vector<std::uint8_t> step(n, use_qef ? 0 : safe_step), moved(n, 0);
  Repair_counts_3 counts;
  const std::size_t ntet = mesh.tetrahedra.size();
  const std::size_t nchunks = std::max<std::size_t>(1, std::min<std::size_t>(256, ntet / 4096));
  std::vector<std::vector<std::uint32_t>> bad(nchunks), sliver(nchunks);
  bool first_round = true;
  // The first round looks at every tet and counts as half the stage; each later round only looks
  // at the tets of moved minimizers and counts as half of what is left.
  Stage_progress_3 progress(np, "repair", 2 * nchunks);
  for(;;) {
    loop(0, nchunks, [&](std::size_t ch) {
      bad[ch].clear();
      sliver[ch].clear();
      const std::size_t b0 = ch * ntet / nchunks, e0 = (ch + 1) * ntet / nchunks;
      for(std::size_t t = b0; t < e0; ++t) {
        const auto& T = mesh.tetrahedra[t];
        if(!first_round && !moved[T[2] - piece_base] && !moved[T[3] - piece_base]) continue;
        const Point_3 &a = mesh.points[T[0]], &b = mesh.points[T[1]], &c = mesh.points[T[2]], &d = mesh.points[T[3]];
        if(CGAL::orientation(a, b, c, d) != CGAL::POSITIVE) { bad[ch].push_back(std::uint32_t(t)); continue; }
        if(is_sliver_3(a, b, c, d)) sliver[ch].push_back(std::uint32_t(t));
      }
      if(first_round) progress.step();
    });
    first_round = false;
    std::fill(moved.begin(), moved.end(), std::uint8_t(0));
    std::size_t newly = 0;
    // One step per minimizer and round; counts the minimizers that leave their QEF position.
    auto advance = [&](std::uint32_t v) {
      const std::size_t i = v - piece_base;
      std::uint8_t& st = step[i];
      if(moved[i]) return true;
      if(st == safe_step) return false;
      counts.minimizers_reset += (st == 0);
      counts.coarse_minimizers_reset += (st == 0 && placement.is_coarse(i));
      st = placement.is_coarse(i) ? std::uint8_t(st + 1) : safe_step;
      moved[i] = 1;
      ++newly;
      return true;
    };
    // A finest minimizer moves first: it is at most half a cell from its safe position, so
    // moving it costs little volume, while a coarse leaf's minimizer moves by up to half the
    // leaf. A coarse one moves only once the finest minimizers of the tet are safe (or are
    // being moved this round, whose effect the next round sees).
    auto fine_pending = [&](std::uint32_t v) {
      const std::size_t i = v - piece_base;
      return !placement.is_coarse(i) && (step[i] < safe_step || moved[i]);
    };
    auto advance_tet = [&](const std::array<std::uint32_t, 4>& T) {
      const bool f2 = fine_pending(T[2]), f3 = fine_pending(T[3]);
      if(f2 || f3) {
        bool m = false;
        if(f2) m = advance(T[2]) || m;
        if(f3) m = advance(T[3]) || m;
        return m;
      }
      const bool m2 = advance(T[2]), m3 = advance(T[3]);
      return m2 || m3;
    };
    for(const auto& b : bad)
      for(std::uint32_t t : b)
        if(!advance_tet(mesh.tetrahedra[t]))
          throw std::logic_error("labeled_dual_contouring_3: a tetrahedron is not positive with its minimizers at "
                                 "their safe positions (tet " + std::to_string(t) + ")");
    // Slivers (positive but nearly flat, from the QEF) get their QEF minimizers reset too; safe
    // positions do not promise to cure them, so this is never an error.
    for(const auto& b : sliver)
      for(std::uint32_t t : b) advance_tet(mesh.tetrahedra[t]);
    if(newly == 0) break;
    ++counts.rounds;
    progress.reach(1.0 - std::pow(0.5, double(counts.rounds)));
    placement.place_moved(mesh, moved, step, loop);
  }
  progress.finish();
  return counts;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
