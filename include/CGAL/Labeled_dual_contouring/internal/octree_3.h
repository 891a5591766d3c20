// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_OCTREE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_OCTREE_3_H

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

inline bool is_meshed_label_3(std::uint32_t l, bool mesh_background)
{
  return l != outside_label && (l != 0 || mesh_background);
}

// Most frequent of n labels, ties to the lower label: the indicator rule of algorithm.md section 2.
inline std::uint32_t majority_label_3(const std::uint32_t* l, int n)
{
  std::uint32_t best = 0;
  int best_count = 0;
  for(int i = 0; i < n; ++i) {
    int c = 0;
    for(int j = 0; j < n; ++j) c += (l[j] == l[i]);
    if(c > best_count || (c == best_count && l[i] < best)) {
      best = l[i];
      best_count = c;
    }
  }
  return best;
}

// The leaf layer of the octree plus the virtual outside layer.
//
// Everything is addressed in *extended* indices: along axis a, extended grid index I in
// [0, G_a + 2) is grid index I - 1; I = 0 and I = G_a + 1 are the virtual outside points, whose
// world coordinate is the image box plane, so a pad cell is a real (thin) cell whose outer face is
// the box face and "collapsing" a minimizer means putting it on that face.
// A cell is named by its lowest extended corner, C in [0, G_a + 1).
//
// Refinement is uniform today: every leaf is at level `depth()` and spans `cell_size` voxels. The
// bookkeeping is the one adaptive refinement needs: pieces of a leaf are a contiguous range
// (first_piece), edges are minimal edges named by (lower point, axis), and nothing assumes a fixed
// number of pieces per cell. A tree balanced to one level adds leaves of two sizes whose minimal
// edges are still (point, axis) pairs on the finest point lattice.
class Octree_3
{
public:
  enum Cell_kind : std::uint8_t { single_piece = 0, split_image = 1, split_pad = 2 };

  template <class Oracle>
  Octree_3(const Oracle& oracle, std::size_t cell_size)
  {
    if(cell_size == 0) throw std::invalid_argument("labeled_dual_contouring_3: cell_size must be positive");
    const auto& dims = oracle.dimensions();
    const auto& sp = oracle.spacing();
    const auto& org = oracle.origin();
    for(int a = 0; a < 3; ++a)
      if(dims[a] == 0) throw std::invalid_argument("labeled_dual_contouring_3: empty image");
    check_grid_geometry("labeled_dual_contouring_3", 3, dims, sp, org);
    std::size_t levels = 0;
    for(int a = 0; a < 3; ++a) {
      const std::size_t n = dims[a];
      if(n == 0) throw std::invalid_argument("labeled_dual_contouring_3: empty image");
      voxel_[a].clear();
      for(std::size_t v = 0; v + 1 < n; v += cell_size) voxel_[a].push_back(v);
      voxel_[a].push_back(n - 1);
      G_[a] = voxel_[a].size();
      coord_[a].resize(G_[a] + 2);
      coord_[a][0] = org[a] - 0.5 * sp[a];
      for(std::size_t i = 0; i < G_[a]; ++i) coord_[a][i + 1] = org[a] + double(voxel_[a][i]) * sp[a];
      coord_[a][G_[a] + 1] = org[a] + (double(n) - 0.5) * sp[a];
      ne_[a] = G_[a] + 2;
      nc_[a] = G_[a] + 1;
      std::size_t l = 0;
      while((std::size_t(1) << l) < nc_[a]) ++l;
      levels = std::max(levels, l);
    }
    depth_ = int(levels);
    cell_size_ = cell_size;
  }

  std::size_t grid_points(int a) const { return G_[a]; }
  std::size_t ext_points(int a) const { return ne_[a]; }
  std::size_t ext_cells(int a) const { return nc_[a]; }
  std::size_t number_of_ext_points() const { return ne_[0] * ne_[1] * ne_[2]; }
  std::size_t number_of_cells() const { return nc_[0] * nc_[1] * nc_[2]; }
  int depth() const { return depth_; }
  std::size_t cell_size() const { return cell_size_; }

  std::size_t point_index(std::size_t I, std::size_t J, std::size_t K) const { return I + ne_[0] * (J + ne_[1] * K); }
  std::size_t cell_index(std::size_t I, std::size_t J, std::size_t K) const { return I + nc_[0] * (J + nc_[1] * K); }
  // The inverses of point_index and cell_index.
  void point_coords(std::size_t pid, std::size_t P[3]) const
  {
    P[0] = pid % ne_[0];
    P[1] = (pid / ne_[0]) % ne_[1];
    P[2] = pid / (ne_[0] * ne_[1]);
  }
  void cell_coords(std::size_t cid, std::size_t C[3]) const
  {
    C[0] = cid % nc_[0];
    C[1] = (cid / nc_[0]) % nc_[1];
    C[2] = cid / (nc_[0] * nc_[1]);
  }
  std::size_t point_stride(int a) const { return a == 0 ? 1 : (a == 1 ? ne_[0] : ne_[0] * ne_[1]); }
  std::size_t cell_stride(int a) const { return a == 0 ? 1 : (a == 1 ? nc_[0] : nc_[0] * nc_[1]); }

  double coord(int a, std::size_t I) const { return coord_[a][I]; }
  // Voxel index of extended grid index I (1 <= I <= G).
  std::size_t voxel(int a, std::size_t I) const { return voxel_[a][I - 1]; }
  bool is_virtual(int a, std::size_t I) const { return I == 0 || I == G_[a] + 1; }
  // A cell along axis a is padded when it touches the virtual layer.
  bool cell_padded(int a, std::size_t C) const { return C == 0 || C == G_[a]; }

  std::uint32_t label(std::size_t pid) const { return labels_[pid]; }
  std::uint32_t label(std::size_t I, std::size_t J, std::size_t K) const { return labels_[point_index(I, J, K)]; }
  const std::uint32_t* labels() const { return labels_.data(); }

  // Copies the oracle's labels of the grid points (32-bit, with the outside layer), so that the hot
  // loops read one array without branches on the border.
  template <class Oracle, class Parallel_for>
  void load_labels(const Oracle& oracle, const Parallel_for& parallel_for)
  {
    labels_.assign(number_of_ext_points(), outside_label);
    bool bad = false;
    parallel_for(std::size_t(1), ne_[2] - 1, [&](std::size_t K) {
      bool local_bad = false;
      for(std::size_t J = 1; J + 1 < ne_[1]; ++J)
        for(std::size_t I = 1; I + 1 < ne_[0]; ++I) {
          const std::uint32_t l = std::uint32_t(oracle.label(voxel_[0][I - 1], voxel_[1][J - 1], voxel_[2][K - 1]));
          local_bad |= (l == outside_label);
          labels_[point_index(I, J, K)] = l;
        }
      if(local_bad) bad = true; // benign race: only ever set to true
    });
    if(bad) throw std::invalid_argument("labeled_dual_contouring_3: the image uses the reserved label 4294967295");
  }

  // Per-cell bookkeeping filled by the ambiguity pass.
  std::vector<std::uint8_t> kind;          // Cell_kind
  std::vector<std::uint32_t> first_piece;  // pieces of cell c: [first_piece[c], first_piece[c+1])
  std::vector<std::uint32_t> split_ordinal; // index of a split image cell among split cells, or ~0

private:
  std::array<std::vector<std::size_t>, 3> voxel_;
  std::array<std::vector<double>, 3> coord_;
  std::array<std::size_t, 3> G_{}, ne_{}, nc_{};
  std::vector<std::uint32_t> labels_;
  int depth_ = 0;
  std::size_t cell_size_ = 1;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
