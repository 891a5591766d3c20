// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ADAPTIVE_QUADTREE_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ADAPTIVE_QUADTREE_2_H

#include <CGAL/Labeled_dual_contouring/internal/ambiguity_2.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_2.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_2.h>
#include <CGAL/Labeled_dual_contouring/internal/qef_2.h>
#include <CGAL/Labeled_dual_contouring/internal/quadtree_2.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/enum.h>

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
  std::size_t clipped_splits = 0; // clipped leaves split because a triangle next to them failed

  // The minimizer of image leaf `leaf` (level > 0), clamped into it; null for a block merged
  // without crossings (slot 0: one label inside).
  const std::array<double, 2>* coarse_minimizer(const Leaf_2& leaf) const
  {
    const std::size_t L = std::size_t(leaf.level);
    const long H = 1L << leaf.level;
    const std::uint32_t s = slot[L][std::size_t(leaf.x0 / H + blocks_x[L] * (leaf.y0 / H))];
    return s == 0 ? nullptr : &minimizer[L][s];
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
// from the first image cell and clipped to the image (a clipped block has one child along an axis
// where it is at most 2^(L-1) cells wide). `tolerance` is in world units.
template <class Oracle>
void coarsen_quadtree_2(const Oracle& oracle, const Grid_2& grid, int max_level, double tolerance,
                        double svd_threshold, Quadtree_levels_2& out)
{
  const long icx = grid.g[0] - 1, icy = grid.g[1] - 1;
  out = Quadtree_levels_2();
  if(max_level <= 0 || icx < 1 || icy < 1 || (icx == 1 && icy == 1)) return;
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
    if(h >= icx && h >= icy) break; // the children span the image: nothing above them
    const long bx = (icx + H - 1) / H, by = (icy + H - 1) / H;
    std::vector<std::uint32_t> slot(std::size_t(bx * by), 0);
    std::vector<std::array<double, 2>> mn(1, {0, 0});
    bool any = false;
    // Blocks are disjoint and the tests read only the block's own cells: a merge is written at once.
    auto merge = [&](long x0, long y0, long w, long hg) {
      any = true;
      for(long j = y0; j < y0 + hg; ++j)
        for(long i = x0; i < x0 + w; ++i) out.level[cell(i, j)] = (unsigned char)L;
    };
    cur.assign(1, Qef_2());
    for(long b = 0; b < bx * by; ++b) {
      const long x0 = (b % bx) * H, y0 = (b / bx) * H;
      const long w = std::min(H, icx - x0), hg = std::min(H, icy - y0);
      const bool two_x = w > h, two_y = hg > h;
      int why = 0;
      for(int c = 0; c < 4 && why == 0; ++c) {
        if(((c & 1) && !two_x) || ((c & 2) && !two_y)) continue;
        const std::size_t k = cell(x0 + (c & 1) * h, y0 + (c >> 1) * h);
        if(out.level[k] != L - 1) why = 1;
        else if(L == 1 && prot[k]) why = 2;
      }
      if(why == 0) {
        // Along an axis with one child the midpoint is taken at the low end: every test on it
        // holds trivially, and the rest is the test on the children's corners (as in 3D).
        const long X[3] = {x0, two_x ? x0 + h : x0, x0 + w}, Y[3] = {y0, two_y ? y0 + h : y0, y0 + hg};
        std::uint32_t l9[9];
        for(int k = 0; k < 9; ++k) l9[k] = grid.label(X[k % 3], Y[k / 3]);
        const int ts = quadtree_topology_safe_2(l9);
        if(ts) why = 2 + ts;
      }
      if(why) { ++out.refused[std::size_t(why - 1)]; continue; }
      Qef_2 q;
      if(L == 1) {
        for(long j = 0; j <= hg; ++j)
          for(long i = 0; i <= w; ++i) {
            if(i < w) add_segment(x0 + i, y0 + j, 0, q);
            if(j < hg) add_segment(x0 + i, y0 + j, 1, q);
          }
      } else {
        // Sides the children share are counted twice, as in 3D (Qef_sum_3).
        const std::vector<std::uint32_t>& ps = out.slot[std::size_t(L - 1)];
        for(int c = 0; c < 4; ++c)
          if((!(c & 1) || two_x) && (!(c & 2) || two_y))
            q.add(prev[ps[std::size_t(2 * (b % bx) + (c & 1) + pbx * (2 * (b / bx) + (c >> 1)))]]);
      }
      if(q.size() == 0) { merge(x0, y0, w, hg); continue; } // one label: nothing to approximate
      std::array<double, 2> x;
      const std::array<double, 2> s = q.solve(svd_threshold);
      for(int a = 0; a < 2; ++a) {
        const double lo = grid.coordinate(a, a == 0 ? x0 : y0) - ref[a], hi = grid.coordinate(a, a == 0 ? x0 + w : y0 + hg) - ref[a];
        const double m = minimizer_margin_2 * (hi - lo);
        x[a] = std::min(std::max(s[a], lo + m), hi - m);
      }
      if(!(q.rms_distance(x) <= tolerance)) { ++out.refused[4]; continue; }
      merge(x0, y0, w, hg);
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

// A leaf narrower than 2^level along an axis it is not padded on: a far side of the image clips
// it (a pad leaf: the image leaf it faces).
inline bool leaf_clipped_2(const Leaf_2& leaf)
{
  if(leaf.level == 0) return false;
  const long s = 1L << leaf.level;
  return (!leaf.pad_x && leaf.w < s) || (!leaf.pad_y && leaf.h < s);
}

// The sector argument of algorithm.md section 8b is made for squares. Every material-change edge
// next to a clipped leaf is checked with the exact orientation of the triangles the extraction
// will build there, at safe positions (interior-edge triangles are positive at any point inside
// the leaves); the clipped leaves of a failing edge are split into their children (a pad leaf:
// the image leaf it faces). Call before the split decisions (no leaf is split yet). Returns the
// number of leaves split; then `tree` must be built again from `lev`.
inline std::size_t split_unsafe_clipped_2(const Grid_2& grid, Quadtree_2& tree, std::vector<unsigned char>& lev)
{
  typedef CGAL::Exact_predicates_inexact_constructions_kernel::Point_2 Point_2;
  const long icx = grid.g[0] - 1, icy = grid.g[1] - 1;
  // Unsplit leaves: a leaf's piece is its index until place_minimizers_2 numbers the pieces.
  for(std::uint32_t i = 0; i < tree.leaves.size(); ++i) tree.leaves[i].piece = i;
  auto point = [&grid](const std::array<double, 2>& x) { return Point_2(x[0], x[1]); };
  std::vector<std::uint32_t> bad;
  for_each_hybrid_edge_2(tree, [&](const Hybrid_edge_2& e) {
    const Leaf_2 &l = tree.leaves[e.left], &r = tree.leaves[e.right];
    if(!leaf_clipped_2(l) && !leaf_clipped_2(r)) return;
    if(grid.label(e.p[0], e.p[1]) == grid.label(e.q[0], e.q[1])) return;
    const Point_2 p(grid.coordinate(0, e.p[0]), grid.coordinate(1, e.p[1]));
    const Point_2 q(grid.coordinate(0, e.q[0]), grid.coordinate(1, e.q[1]));
    const Point_2 ml = point(leaf_safe_position_2(grid, l)), mr = point(leaf_safe_position_2(grid, r));
    if(CGAL::orientation(p, mr, ml) == CGAL::POSITIVE && CGAL::orientation(q, ml, mr) == CGAL::POSITIVE) return;
    for(const Leaf_2* x : {&l, &r}) {
      if(!leaf_clipped_2(*x)) continue;
      if(!x->pad()) { bad.push_back(tree.leaf_at(x->x0, x->y0)); continue; }
      const long i = x->pad_x ? (x->x0 == -1 ? 0 : icx - 1) : x->x0, j = x->pad_y ? (x->y0 == -1 ? 0 : icy - 1) : x->y0;
      bad.push_back(tree.leaf_at(i, j));
    }
  });
  std::sort(bad.begin(), bad.end());
  bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
  for(std::uint32_t id : bad) {
    const Leaf_2& x = tree.leaves[id];
    for(long j = x.y0; j < x.y0 + x.h; ++j)
      for(long i = x.x0; i < x.x0 + x.w; ++i) lev[std::size_t(i + icx * j)] = (unsigned char)(x.level - 1);
  }
  return bad.size();
}

// The adaptive tree: merge, 2:1 balance, and clipped leaves split until every edge next to one
// is safe. With `levels.level` empty (no coarsening) the uniform tree.
inline void build_adaptive_quadtree_2(const Grid_2& grid, Quadtree_levels_2& levels, Quadtree_2& tree)
{
  build_quadtree_2(grid, levels.level, tree);
  if(levels.level.empty()) return;
  while(std::size_t n = split_unsafe_clipped_2(grid, tree, levels.level)) {
    levels.clipped_splits += n;
    build_quadtree_2(grid, levels.level, tree);
  }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
