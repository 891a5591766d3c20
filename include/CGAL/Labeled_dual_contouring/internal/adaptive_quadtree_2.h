// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ADAPTIVE_QUADTREE_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ADAPTIVE_QUADTREE_2_H

#include <CGAL/Labeled_dual_contouring/internal/ambiguity_2.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_2.h>
#include <CGAL/Labeled_dual_contouring/internal/qef_2.h>
#include <CGAL/Labeled_dual_contouring/internal/quadtree_2.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Levels of the image cells after the bottom-up merge of algorithm.md section 8b, and the QEF
// minimizer of every merged block that holds crossings (a leaf that balance splits again falls
// back to its children, which merged one level lower, so each leaf finds its minimizer here).
// Most blocks hold none: per block only a slot number (0: none) into compact arrays, since a
// QEF per level-1 block (80 bytes) would cost 20 bytes per pixel.
struct Quadtree_levels_2
{
  std::vector<unsigned char> level;                       // per image cell, x fastest; empty: uniform
  std::vector<std::vector<std::uint32_t>> slot;           // [L][block], L >= 1
  std::vector<std::vector<std::array<double, 2>>> minimizer; // [L][slot]; slot 0 unused
  std::vector<long> blocks_x;                             // [L]: blocks per row
  // Refused merges: a child not a leaf of the level below, protection ring, ambiguous corners,
  // a side midpoint or the centre, the tolerance.
  std::array<std::size_t, 5> refused{{0, 0, 0, 0, 0}};

  // The minimizer of image leaf `leaf` (level > 0, labels change in it), clamped into it.
  const std::array<double, 2>& coarse_minimizer(const Leaf_2& leaf) const
  {
    const std::size_t L = std::size_t(leaf.level);
    const long H = 1L << leaf.level;
    return minimizer[L][slot[L][std::size_t(leaf.x0 / H + blocks_x[L] * (leaf.y0 / H))]];
  }
};

// Ju, Losasso, Schaefer & Warren 2002, section 4.1, per label, on the 3x3 lattice points of a
// parent (x + 3y): its corners are not ambiguous, every side midpoint is labelled like one of its
// side's ends and the centre like one of the corners. Per label this is the sign test; for all
// labels at once it reduces to these membership tests. 0: safe; 1: ambiguous corners; 2: a
// midpoint or the centre fails.
inline int quadtree_topology_safe_2(const std::uint32_t l[9])
{
  const Quad_labels_2 c = {l[0], l[2], l[8], l[6]};
  if(quad_is_ambiguous_2(c)) return 1;
  static const int side[4][3] = {{0, 1, 2}, {2, 5, 8}, {6, 7, 8}, {0, 3, 6}}; // end, midpoint, end
  for(const auto& s : side)
    if(l[s[1]] != l[s[0]] && l[s[1]] != l[s[2]]) return 2;
  return (l[4] == c[0] || l[4] == c[1] || l[4] == c[2] || l[4] == c[3]) ? 0 : 2;
}

// Bottom-up merge (algorithm.md section 8b). Blocks of 2^L cells are aligned on multiples of 2^L
// from the first image cell and lie inside the image. `tolerance` is in world units.
template <class Oracle>
void coarsen_quadtree_2(const Oracle& oracle, const Grid_2& grid, int max_level, double tolerance,
                        double svd_threshold, Quadtree_levels_2& out)
{
  const long icx = grid.g[0] - 1, icy = grid.g[1] - 1;
  out = Quadtree_levels_2();
  if(max_level <= 0 || icx <= 1 || icy <= 1) return;
  out.level.assign(std::size_t(icx * icy), 0);
  out.slot.resize(1);
  out.minimizer.resize(1);
  out.blocks_x.assign(1, 0);
  auto cell = [icx](long i, long j) { return std::size_t(i + icx * j); };
  // Split cells and their 8 neighbours stay at the finest level, so that every triangle around a
  // split piece is one of the uniform mesher's.
  std::vector<unsigned char> prot(out.level.size(), 0);
  for(long j = 0; j < icy; ++j)
    for(long i = 0; i < icx; ++i) {
      const Quad_labels_2 c = {grid.label(i, j), grid.label(i + 1, j), grid.label(i + 1, j + 1), grid.label(i, j + 1)};
      if(!quad_is_ambiguous_2(c)) continue;
      for(long y = std::max(0L, j - 1); y <= std::min(icy - 1, j + 1); ++y)
        for(long x = std::max(0L, i - 1); x <= std::min(icx - 1, i + 1); ++x) prot[cell(x, y)] = 1;
    }
  // Positions relative to the first grid point, so that the sums of squares keep their precision.
  const std::array<double, 2> ref{grid.coordinate(0, 0), grid.coordinate(1, 0)};
  auto add_segment = [&](long i, long j, int axis, Qef_2& q) {
    if(grid.label(i, j) == grid.label(i + (axis == 0), j + (axis == 1))) return;
    std::array<double, 2> p, n;
    grid_crossing_2(oracle, grid, i, j, axis, p, n);
    q.add({p[0] - ref[0], p[1] - ref[1]}, n);
  };
  // The QEFs of the merged blocks of the level below and of this level, by slot.
  std::vector<Qef_2> prev(1), cur;
  long pbx = 0;
  for(int L = 1; L <= max_level; ++L) {
    const long H = 1L << L, h = H / 2;
    const long bx = icx / H, by = icy / H;
    if(bx == 0 || by == 0) break;
    std::vector<std::uint32_t> slot(std::size_t(bx * by), 0);
    std::vector<std::array<double, 2>> mn(1, {0, 0});
    bool any = false;
    // Blocks are disjoint and the tests read only the block's own cells: a merge is written at once.
    auto merge = [&](long x0, long y0) {
      any = true;
      for(long j = y0; j < y0 + H; ++j)
        for(long i = x0; i < x0 + H; ++i) out.level[cell(i, j)] = (unsigned char)L;
    };
    cur.assign(1, Qef_2());
    for(long b = 0; b < bx * by; ++b) {
      const long x0 = (b % bx) * H, y0 = (b / bx) * H;
      int why = 0;
      for(int c = 0; c < 4 && why == 0; ++c) {
        const std::size_t k = cell(x0 + (c & 1) * h, y0 + (c >> 1) * h);
        if(out.level[k] != L - 1) why = 1;
        else if(L == 1 && prot[k]) why = 2;
      }
      if(why == 0) {
        std::uint32_t l9[9];
        for(int k = 0; k < 9; ++k) l9[k] = grid.label(x0 + (k % 3) * h, y0 + (k / 3) * h);
        const int ts = quadtree_topology_safe_2(l9);
        if(ts) why = 2 + ts;
      }
      if(why) { ++out.refused[std::size_t(why - 1)]; continue; }
      Qef_2 q;
      if(L == 1) {
        for(long j = 0; j <= 2; ++j)
          for(long i = 0; i <= 2; ++i) {
            if(i < 2) add_segment(x0 + i, y0 + j, 0, q);
            if(j < 2) add_segment(x0 + i, y0 + j, 1, q);
          }
      } else {
        // Sides the children share are counted twice, as in 3D (Qef_sum_3).
        const std::vector<std::uint32_t>& ps = out.slot[std::size_t(L - 1)];
        for(int c = 0; c < 4; ++c) q.add(prev[ps[std::size_t(2 * (b % bx) + (c & 1) + pbx * (2 * (b / bx) + (c >> 1)))]]);
      }
      if(q.size() == 0) { merge(x0, y0); continue; } // one label: nothing to approximate
      std::array<double, 2> x;
      const std::array<double, 2> s = q.solve(svd_threshold);
      for(int a = 0; a < 2; ++a) {
        const double lo = grid.coordinate(a, a == 0 ? x0 : y0) - ref[a], hi = grid.coordinate(a, a == 0 ? x0 + H : y0 + H) - ref[a];
        const double m = minimizer_margin_2 * (hi - lo);
        x[a] = std::min(std::max(s[a], lo + m), hi - m);
      }
      if(!(q.rms_distance(x) <= tolerance)) { ++out.refused[4]; continue; }
      merge(x0, y0);
      slot[std::size_t(b)] = std::uint32_t(cur.size());
      cur.push_back(q);
      mn.push_back({x[0] + ref[0], x[1] + ref[1]});
    }
    out.slot.push_back(std::move(slot));
    out.minimizer.push_back(std::move(mn));
    out.blocks_x.push_back(bx);
    if(!any) break;
    prev.swap(cur);
    pbx = bx;
  }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
