// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_QUADTREE_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_QUADTREE_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/grid_geometry.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// The finest level of the quadtree: grid points every `step` pixels, labels cached once so that
// the tree and the extraction never go back to the oracle for labels. Grid indices are signed:
// -1 and g[axis] are the virtual outside layer.
struct Grid_2
{
  std::array<long, 2> pixels{0, 0}; // image size in pixels
  long step = 1;                    // cell_size, in pixels
  std::array<long, 2> g{0, 0};      // grid points per axis
  std::array<double, 2> spacing{1, 1};
  std::array<double, 2> origin{0, 0};
  std::vector<std::uint32_t> labels; // g[0]*g[1], x fastest

  bool inside(long i, long j) const { return i >= 0 && j >= 0 && i < g[0] && j < g[1]; }
  std::uint32_t label(long i, long j) const
  { return inside(i, j) ? labels[std::size_t(i + g[0] * j)] : outside_label; }
  std::uint32_t vertex_id(long i, long j) const { return std::uint32_t(i + g[0] * j); }
  std::size_t number_of_points() const { return std::size_t(g[0] * g[1]); }
  double coordinate(int axis, long i) const
  { return origin[axis] + double(step * i) * spacing[axis]; }
  // The image rectangle: half a pixel beyond the outermost pixel centres. The validator uses the
  // same expressions, so that "on the rectangle" is an exact comparison.
  double box_min(int axis) const { return origin[axis] - 0.5 * spacing[axis]; }
  double box_max(int axis) const { return origin[axis] + (double(pixels[axis]) - 0.5) * spacing[axis]; }
};

template <class Oracle>
void sample_grid_2(const Oracle& oracle, std::size_t cell_size, Grid_2& grid)
{
  if(cell_size == 0) throw std::invalid_argument("labeled_dual_contouring_2: cell_size must be positive");
  const auto& dims = oracle.dimensions();
  grid.pixels = {long(dims[0]), long(dims[1])};
  grid.step = long(cell_size);
  for(int a = 0; a < 2; ++a) {
    if(dims[a] == 0) throw std::invalid_argument("labeled_dual_contouring_2: empty image");
    grid.g[a] = (long(dims[a]) - 1) / grid.step + 1;
    grid.spacing[a] = oracle.spacing()[a];
    grid.origin[a] = oracle.origin()[a];
  }
  check_grid_geometry("labeled_dual_contouring_2", 2, dims, oracle.spacing(), oracle.origin());
  grid.labels.resize(grid.number_of_points());
  for(long j = 0; j < grid.g[1]; ++j)
    for(long i = 0; i < grid.g[0]; ++i) {
      const std::uint32_t l = std::uint32_t(oracle.label(std::size_t(i * grid.step), std::size_t(j * grid.step)));
      if(l == outside_label)
        throw std::invalid_argument("labeled_dual_contouring_2: the image uses the reserved label " +
                                    std::to_string(outside_label));
      grid.labels[std::size_t(i + grid.g[0] * j)] = l;
    }
}

// A leaf of the quadtree over the extended cell grid: cell (i,j) spans grid points (i..i+1, j..j+1),
// i in [-1, g0-1]. Image leaves are squares of 2^level cells aligned on multiples of their size,
// clipped to the image (a rectangle at the far sides, algorithm.md section 8b); pad leaves
// (touching the outside layer) are one cell thick across the padded axes and as long as the image
// leaf they face, so that every side of a leaf is a whole side of its neighbour or of one of its
// two halves.
struct Leaf_2
{
  // 32-bit fields keep a leaf at 24 bytes: a uniform tree has one leaf per pixel.
  std::int32_t x0 = 0, y0 = 0, w = 1, h = 1;
  std::int32_t level = 0;
  bool pad_x = false, pad_y = false;
  signed char diagonal = -1;         // -1 unsplit, 0 split along c0-c2, 1 along c1-c3
  std::uint32_t piece = 0;           // its piece, or the first of its two triangles

  bool pad() const { return pad_x || pad_y; }
};

struct Quadtree_2
{
  std::vector<Leaf_2> leaves;
  std::vector<std::uint32_t> cell_leaf; // (g0+1)*(g1+1), extended cells
  long ex = 0, ey = 0;                  // extended cell grid size

  std::uint32_t leaf_at(long i, long j) const { return cell_leaf[std::size_t((i + 1) + ex * (j + 1))]; }
  bool has_cell(long i, long j) const { return i >= -1 && j >= -1 && i < ex - 1 && j < ey - 1; }
};

// Builds the leaves from the levels of the image cells (x fastest; empty: the uniform grid), as
// coarsen_quadtree_2 (adaptive_quadtree_2.h) leaves them, after the 2:1 balance across sides,
// which it writes back into `lev`. A leaf of level L is the block of 2^L cells aligned on
// multiples of 2^L, clipped to the image; balance splits a leaf into the leaves it was merged from.
inline void build_quadtree_2(const Grid_2& grid, std::vector<unsigned char>& lev, Quadtree_2& tree)
{
  const long gx = grid.g[0], gy = grid.g[1];
  const long icx = gx - 1, icy = gy - 1; // image cells per axis
  tree.ex = gx + 1;
  tree.ey = gy + 1;
  tree.leaves.clear();
  if(lev.empty()) lev.assign(std::size_t(std::max(0L, icx) * std::max(0L, icy)), 0);
  // 2:1 balance across sides: split a leaf while a side neighbour is more than one level finer.
  for(bool changed = true; changed;) {
    changed = false;
    for(long y0 = 0; y0 < icy; ++y0)
      for(long x0 = 0; x0 < icx; ++x0) {
        const int l = lev[std::size_t(x0 + icx * y0)];
        const long s = 1L << l;
        if(l < 2 || x0 % s != 0 || y0 % s != 0) continue;
        const long w = std::min(s, icx - x0), h = std::min(s, icy - y0);
        bool split = false;
        for(long k = 0; k < std::max(w, h) && !split; ++k) {
          const long nb[4][2] = {{x0 + k, y0 - 1}, {x0 + k, y0 + h}, {x0 - 1, y0 + k}, {x0 + w, y0 + k}};
          for(int q = 0; q < 4; ++q) {
            const auto& n = nb[q];
            if(k >= (q < 2 ? w : h)) continue;
            if(n[0] >= 0 && n[1] >= 0 && n[0] < icx && n[1] < icy && lev[std::size_t(n[0] + icx * n[1])] + 1 < l)
              split = true;
          }
        }
        if(!split) continue;
        for(long j = y0; j < y0 + h; ++j)
          for(long i = x0; i < x0 + w; ++i) lev[std::size_t(i + icx * j)] = (unsigned char)(l - 1);
        changed = true;
      }
  }
  if(gx > (1L << 30) || gy > (1L << 30)) throw std::invalid_argument("labeled_dual_contouring_2: image too large");
  tree.cell_leaf.assign(std::size_t(tree.ex * tree.ey), 0);
  std::size_t image_leaves = 0;
  for(long y0 = 0; y0 < icy; ++y0)
    for(long x0 = 0; x0 < icx; ++x0) {
      const long s = 1L << lev[std::size_t(x0 + icx * y0)];
      image_leaves += (x0 % s == 0 && y0 % s == 0);
    }
  tree.leaves.reserve(image_leaves + std::size_t(2 * (gx + gy) + 4));
  auto add_leaf = [&](const Leaf_2& leaf) {
    const std::uint32_t id = std::uint32_t(tree.leaves.size());
    tree.leaves.push_back(leaf);
    for(long j = leaf.y0; j < leaf.y0 + leaf.h; ++j)
      for(long i = leaf.x0; i < leaf.x0 + leaf.w; ++i) tree.cell_leaf[std::size_t((i + 1) + tree.ex * (j + 1))] = id;
  };
  for(long y0 = 0; y0 < icy; ++y0)
    for(long x0 = 0; x0 < icx; ++x0) {
      const int l = lev[std::size_t(x0 + icx * y0)];
      const long s = 1L << l;
      if(x0 % s != 0 || y0 % s != 0) continue;
      Leaf_2 leaf;
      leaf.x0 = std::int32_t(x0); leaf.y0 = std::int32_t(y0);
      leaf.w = std::int32_t(std::min(s, icx - x0));
      leaf.h = std::int32_t(std::min(s, icy - y0));
      leaf.level = l;
      add_leaf(leaf);
    }
  // Pads: one per run of extended cells facing one image leaf (or one cell where no image leaf is).
  for(long j = -1; j < gy; ++j)
    for(long i = -1; i < gx; ++i) {
      const bool px = (i == -1 || i == gx - 1), py = (j == -1 || j == gy - 1);
      if(!px && !py) continue;
      Leaf_2 leaf;
      leaf.x0 = std::int32_t(i); leaf.y0 = std::int32_t(j);
      leaf.pad_x = px; leaf.pad_y = py;
      if(px && !py && icx > 0) {
        const Leaf_2& m = tree.leaves[tree.leaf_at(i == -1 ? 0 : icx - 1, j)];
        if(m.y0 != j) continue;
        leaf.h = m.h; leaf.level = m.level;
      } else if(py && !px && icy > 0) {
        const Leaf_2& m = tree.leaves[tree.leaf_at(i, j == -1 ? 0 : icy - 1)];
        if(m.x0 != i) continue;
        leaf.w = m.w; leaf.level = m.level;
      }
      add_leaf(leaf);
    }
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
