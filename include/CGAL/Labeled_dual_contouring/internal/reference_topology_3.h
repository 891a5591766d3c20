// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_REFERENCE_TOPOLOGY_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_REFERENCE_TOPOLOGY_3_H

// The reference topology of algorithm.md section 7, written from the rules of sections 1 and 2
// only, without any of the mesher's code, so that the validator is an independent judge.
//
// Every image cell is split into 12 tetrahedra (each face into 2 triangles by the face-diagonal
// rule, each triangle coned to the body centre, which is labelled by the most-frequent-corner rule).
// The material-m region of the mesh is homotopy equivalent to the full subcomplex on the m-labelled
// lattice vertices, so we count, in one pass over the grid and for all labels at once, the
// simplices whose vertices all carry the same label, and join such vertices in a union-find.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

struct Reference_topology_3
{
  /// Distinct labels of the image, increasing.
  std::vector<std::uint32_t> labels;
  /// Per label (same order): simplices of the full subcomplex and its connected components.
  std::vector<std::int64_t> vertices, edges, triangles, tetrahedra;
  std::vector<std::int64_t> components;

  std::int64_t euler(std::size_t l) const { return vertices[l] - edges[l] + triangles[l] - tetrahedra[l]; }
  /// Position of `label` in `labels`, or `labels.size()` if the image does not have it.
  std::size_t index_of(std::uint32_t label) const
  {
    auto it = std::lower_bound(labels.begin(), labels.end(), label);
    return (it != labels.end() && *it == label) ? std::size_t(it - labels.begin()) : labels.size();
  }
};

/// Union-find with path halving and union by size; indices are 32-bit to halve the memory.
class Union_find
{
public:
  explicit Union_find(std::size_t n = 0) { reset(n); }
  void reset(std::size_t n)
  {
    parent_.resize(n);
    size_.assign(n, 1);
    for(std::size_t i = 0; i < n; ++i) parent_[i] = std::uint32_t(i);
  }
  std::uint32_t find(std::uint32_t x)
  {
    while(parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  bool unite(std::uint32_t a, std::uint32_t b)
  {
    a = find(a);
    b = find(b);
    if(a == b) return false;
    if(size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return true;
  }
  bool is_root(std::uint32_t x) const { return parent_[x] == x; }

private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

/// Most frequent of `n` labels, ties to the lower label (algorithm.md section 2).
inline std::uint32_t majority_label(const std::uint32_t* l, int n)
{
  std::uint32_t best = 0;
  int best_count = 0;
  for(int a = 0; a < n; ++a) {
    int c = 0;
    for(int b = 0; b < n; ++b) c += (l[b] == l[a]);
    if(c > best_count || (c == best_count && l[a] < best)) {
      best = l[a];
      best_count = c;
    }
  }
  return best;
}

/// Face diagonal rule. `c` = labels of the corners c0=(0,0), c1=(1,0), c2=(1,1), c3=(0,1) in the
/// face's (u,v) axes, u the lower axis index. True: the diagonal is c0-c2; false: c1-c3.
inline bool face_diagonal_is_c0_c2(const std::uint32_t c[4])
{
  const std::uint32_t L = majority_label(c, 4);
  if(c[0] == L && c[2] == L) return true;
  if(c[1] == L && c[3] == L) return false;
  return true;
}

/// The reference topology of a labeled grid. `dense[g]` is the index in `labels` of the label of
/// grid point g (x fastest). Linear in the grid size, for every label at once.
inline Reference_topology_3 reference_topology_3(const std::array<std::size_t, 3>& n,
                                                 const std::vector<std::uint32_t>& labels,
                                                 const std::vector<std::uint32_t>& dense)
{
  Reference_topology_3 R;
  R.labels = labels;
  const std::size_t L = labels.size();
  R.vertices.assign(L, 0);
  R.edges.assign(L, 0);
  R.triangles.assign(L, 0);
  R.tetrahedra.assign(L, 0);
  R.components.assign(L, 0);

  const std::size_t nx = n[0], ny = n[1], nz = n[2];
  const std::size_t N = nx * ny * nz;
  const std::size_t cx = nx > 1 ? nx - 1 : 0, cy = ny > 1 ? ny - 1 : 0, cz = nz > 1 ? nz - 1 : 0;
  const std::size_t C = cx * cy * cz;
  const std::array<std::size_t, 3> stride{1, nx, nx * ny};
  auto gid = [&](std::size_t i, std::size_t j, std::size_t k) { return i + nx * (j + ny * k); };
  // Labels are compared through their dense indices: the rules only need equality and order,
  // and `labels` is increasing, so dense order is label order.
  Union_find uf(N + C);
  std::vector<std::uint32_t> centre_label(C);

  for(std::size_t g = 0; g < N; ++g) ++R.vertices[dense[g]];

  // Grid edges.
  for(int a = 0; a < 3; ++a) {
    if(n[a] < 2) continue;
    for(std::size_t k = 0; k + (a == 2) < nz; ++k)
      for(std::size_t j = 0; j + (a == 1) < ny; ++j)
        for(std::size_t i = 0; i + (a == 0) < nx; ++i) {
          const std::size_t p = gid(i, j, k), q = p + stride[a];
          if(dense[p] == dense[q]) {
            ++R.edges[dense[p]];
            uf.unite(std::uint32_t(p), std::uint32_t(q));
          }
        }
  }

  // Faces normal to axis a, spanned by u < v (the other two axes): diagonal and two triangles.
  // The corner offsets of c0..c3 are 0, e_u, e_u+e_v, e_v.
  for(int a = 0; a < 3; ++a) {
    const int u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;
    if(n[u] < 2 || n[v] < 2) continue;
    const std::size_t off[4] = {0, stride[u], stride[u] + stride[v], stride[v]};
    for(std::size_t k = 0; k + (a != 2) < nz; ++k)
      for(std::size_t j = 0; j + (a != 1) < ny; ++j)
        for(std::size_t i = 0; i + (a != 0) < nx; ++i) {
          const std::size_t base = gid(i, j, k);
          const std::uint32_t c[4] = {dense[base + off[0]], dense[base + off[1]], dense[base + off[2]],
                                      dense[base + off[3]]};
          const bool d02 = face_diagonal_is_c0_c2(c);
          const int s = d02 ? 0 : 1; // diagonal c_s - c_{s+2}; triangles with c_{s+1}, c_{s+3}
          const std::uint32_t ls = c[s], lt = c[s + 2];
          if(ls == lt) {
            ++R.edges[ls];
            uf.unite(std::uint32_t(base + off[s]), std::uint32_t(base + off[s + 2]));
            if(c[s + 1] == ls) ++R.triangles[ls];
            if(c[(s + 3) & 3] == ls) ++R.triangles[ls];
          }
        }
  }

  // Cells: body centre, 8 centre-corner edges, 12 + 6 internal triangles, 12 tetrahedra.
  if(C > 0) {
    // Cell corners in the order (di,dj,dk) = bit 0,1,2 of the corner index.
    std::size_t corner_off[8];
    for(int c = 0; c < 8; ++c)
      corner_off[c] = (c & 1) * stride[0] + ((c >> 1) & 1) * stride[1] + ((c >> 2) & 1) * stride[2];
    // The 12 cell edges as corner pairs.
    int cell_edges[12][2];
    int ne = 0;
    for(int c = 0; c < 8; ++c)
      for(int a = 0; a < 3; ++a)
        if(!(c & (1 << a))) { cell_edges[ne][0] = c; cell_edges[ne][1] = c | (1 << a); ++ne; }
    // The 6 faces: normal axis a, side s; corners c0..c3 in (u,v) order.
    int face_corner[6][4];
    for(int a = 0; a < 3; ++a) {
      const int u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;
      for(int s = 0; s < 2; ++s) {
        const int b = s << a;
        face_corner[2 * a + s][0] = b;
        face_corner[2 * a + s][1] = b | (1 << u);
        face_corner[2 * a + s][2] = b | (1 << u) | (1 << v);
        face_corner[2 * a + s][3] = b | (1 << v);
      }
    }
    for(std::size_t k = 0; k < cz; ++k)
      for(std::size_t j = 0; j < cy; ++j)
        for(std::size_t i = 0; i < cx; ++i) {
          const std::size_t base = gid(i, j, k);
          const std::uint32_t centre = std::uint32_t(N + i + cx * (j + cy * k));
          std::uint32_t cl[8];
          for(int c = 0; c < 8; ++c) cl[c] = dense[base + corner_off[c]];
          const std::uint32_t m = majority_label(cl, 8);
          centre_label[centre - N] = m;
          ++R.vertices[m];
          for(int c = 0; c < 8; ++c)
            if(cl[c] == m) {
              ++R.edges[m];
              uf.unite(centre, std::uint32_t(base + corner_off[c]));
            }
          for(int e = 0; e < 12; ++e)
            if(cl[cell_edges[e][0]] == m && cl[cell_edges[e][1]] == m) ++R.triangles[m];
          for(int f = 0; f < 6; ++f) {
            const int* fc = face_corner[f];
            const std::uint32_t c[4] = {cl[fc[0]], cl[fc[1]], cl[fc[2]], cl[fc[3]]};
            const int s = face_diagonal_is_c0_c2(c) ? 0 : 1;
            if(c[s] == m && c[s + 2] == m) {
              ++R.triangles[m]; // centre + diagonal
              if(c[s + 1] == m) ++R.tetrahedra[m];
              if(c[(s + 3) & 3] == m) ++R.tetrahedra[m];
            }
          }
        }
  }

  // Union by size can leave a component's root at a body centre.
  for(std::size_t g = 0; g < N; ++g)
    if(uf.is_root(std::uint32_t(g))) ++R.components[dense[g]];
  for(std::size_t c = 0; c < C; ++c)
    if(uf.is_root(std::uint32_t(N + c))) ++R.components[centre_label[c]];
  return R;
}

/// Dense label indices of an oracle's grid: `labels` increasing, `dense[g]` per grid point.
template <class Oracle>
void dense_labels_3(const Oracle& oracle, std::vector<std::uint32_t>& labels, std::vector<std::uint32_t>& dense)
{
  const auto n = oracle.dimensions();
  const std::size_t N = n[0] * n[1] * n[2];
  dense.resize(N);
  for(std::size_t k = 0, g = 0; k < n[2]; ++k)
    for(std::size_t j = 0; j < n[1]; ++j)
      for(std::size_t i = 0; i < n[0]; ++i, ++g) dense[g] = std::uint32_t(oracle.label(i, j, k));
  labels = dense;
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  // Runs of equal labels are common in label images: remember the last look-up.
  std::uint32_t last_label = labels.empty() ? 0 : labels[0], last_index = 0;
  for(std::size_t g = 0; g < N; ++g) {
    if(dense[g] != last_label) {
      last_label = dense[g];
      last_index = std::uint32_t(std::lower_bound(labels.begin(), labels.end(), last_label) - labels.begin());
    }
    dense[g] = last_index;
  }
}

template <class Oracle>
Reference_topology_3 reference_topology_3(const Oracle& oracle)
{
  std::vector<std::uint32_t> labels, dense;
  dense_labels_3(oracle, labels, dense);
  return reference_topology_3(oracle.dimensions(), labels, dense);
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
