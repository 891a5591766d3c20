// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABEL_IMAGE_STATISTICS_H
#define CGAL_LABELED_DUAL_CONTOURING_LABEL_IMAGE_STATISTICS_H

#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// One label of an image: how many voxels carry it and in how many 6-connected pieces
/// (face-adjacent voxels of the same label are connected).
struct Label_statistics
{
  std::uint32_t label = 0;
  std::uint64_t voxels = 0;
  std::uint64_t components = 0;
};

/// Per-label voxel counts and connected components, labels in increasing order.
struct Label_image_statistics
{
  std::vector<Label_statistics> labels;
  std::uint64_t number_of_voxels = 0;
};

namespace internal {

// Labels map to dense slots in order of first appearance: a table for 8 and 16-bit labels, a hash
// map (with a one-entry cache, since neighbouring rows repeat labels) for 32-bit ones.
template <class L, bool Dense = (sizeof(L) <= 2)>
class Label_slots
{
public:
  Label_slots() : table_(std::size_t(1) << (8 * sizeof(L)), none) {}
  std::uint32_t operator()(L l, std::vector<std::uint32_t>& labels)
  {
    std::uint32_t& s = table_[l];
    if(s == none) {
      s = std::uint32_t(labels.size());
      labels.push_back(l);
    }
    return s;
  }

private:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> table_;
};

template <class L>
class Label_slots<L, false>
{
public:
  std::uint32_t operator()(L l, std::vector<std::uint32_t>& labels)
  {
    if(has_last_ && l == last_label_) return last_slot_;
    const auto it = map_.emplace(l, std::uint32_t(labels.size()));
    if(it.second) labels.push_back(l);
    has_last_ = true;
    last_label_ = l;
    last_slot_ = it.first->second;
    return last_slot_;
  }

private:
  std::unordered_map<L, std::uint32_t> map_;
  bool has_last_ = false;
  L last_label_ = 0;
  std::uint32_t last_slot_ = 0;
};

inline std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t a)
{
  while(parent[a] != a) {
    parent[a] = parent[parent[a]];  // path halving
    a = parent[a];
  }
  return a;
}

inline void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b)
{
  a = find_root(parent, a);
  b = find_root(parent, b);
  if(a == b) return;
  if(a < b) parent[b] = a;
  else parent[a] = b;
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Label histogram and 6-connected components per label of a dense image (x fastest).
/// Works on runs of equal labels along x: one pass builds the runs of every row, and union-find
/// joins overlapping runs of the same label in the row below and the slice below. Time is linear
/// in the voxels (plus near-linear union-find on the runs), whatever the number of labels.
/// `progress`, when set, hears rising fractions below 1 as the rows are scanned, then 1.
template <class L>
Label_image_statistics label_image_statistics(const L* data, const std::array<std::size_t, 3>& dims,
                                              const std::function<void(double)>& progress = {})
{
  const std::size_t nx = dims[0], ny = dims[1], nz = dims[2];
  Label_image_statistics result;
  result.number_of_voxels = std::uint64_t(nx) * ny * nz;
  if(result.number_of_voxels == 0) return result;
  const std::size_t rows = ny * nz;

  std::vector<std::uint32_t> labels;        // slot -> label
  std::vector<std::uint64_t> voxels;        // slot -> voxel count
  std::vector<std::uint32_t> run_begin;     // x of each run's first voxel
  std::vector<std::uint32_t> run_slot;      // label slot of each run
  std::vector<std::uint32_t> parent;        // union-find over runs
  std::vector<std::uint32_t> row_first(rows + 1);
  internal::Label_slots<L> slot_of;
  if(nx > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("label_image_statistics: rows longer than 2^32 voxels");

  // Joins the runs of rows a and b that overlap in x and share a label. Runs tile [0, nx) in each
  // row, so two pointers that always advance the run ending first visit exactly the overlapping pairs.
  auto join_rows = [&](std::size_t a, std::size_t b) {
    std::uint32_t ia = row_first[a], ib = row_first[b];
    const std::uint32_t ea = row_first[a + 1], eb = row_first[b + 1];
    while(ia < ea && ib < eb) {
      if(run_slot[ia] == run_slot[ib]) internal::unite(parent, ia, ib);
      const std::size_t end_a = ia + 1 < ea ? run_begin[ia + 1] : nx;
      const std::size_t end_b = ib + 1 < eb ? run_begin[ib + 1] : nx;
      if(end_a <= end_b) ++ia;
      if(end_b <= end_a) ++ib;
    }
  };

  for(std::size_t r = 0; r < rows; ++r) {
    if(run_begin.size() >= std::numeric_limits<std::uint32_t>::max() - nx)
      throw std::length_error("label_image_statistics: more than 2^32 runs");
    row_first[r] = std::uint32_t(run_begin.size());
    const L* row = data + r * nx;
    std::size_t x = 0;
    while(x < nx) {
      const L l = row[x];
      std::size_t e = x + 1;
      while(e < nx && row[e] == l) ++e;
      const std::uint32_t s = slot_of(l, labels);
      if(s >= voxels.size()) voxels.resize(s + 1, 0);
      voxels[s] += e - x;
      parent.push_back(std::uint32_t(run_begin.size()));
      run_begin.push_back(std::uint32_t(x));
      run_slot.push_back(s);
      x = e;
    }
    row_first[r + 1] = std::uint32_t(run_begin.size());
    const std::size_t j = r % ny;
    if(j > 0) join_rows(r - 1, r);
    if(r >= ny) join_rows(r - ny, r);
    // The rows are nearly all the work; the components' count after them is a few percent.
    if(progress && r % 4096 == 4095) progress(0.95 * double(r + 1) / double(rows));
  }

  std::vector<std::uint64_t> components(labels.size(), 0);
  for(std::uint32_t i = 0; i < std::uint32_t(parent.size()); ++i)
    if(internal::find_root(parent, i) == i) ++components[run_slot[i]];

  result.labels.resize(labels.size());
  for(std::size_t s = 0; s < labels.size(); ++s) {
    result.labels[s].label = labels[s];
    result.labels[s].voxels = voxels[s];
    result.labels[s].components = components[s];
  }
  std::sort(result.labels.begin(), result.labels.end(),
            [](const Label_statistics& a, const Label_statistics& b) { return a.label < b.label; });
  if(progress) progress(1.0);
  return result;
}

/// \ingroup PkgLabeledDualContouringRef
template <class L>
Label_image_statistics label_image_statistics(const Labeled_image_3<L>& image,
                                              const std::function<void(double)>& progress = {})
{
  return label_image_statistics(image.data().data(), image.dimensions(), progress);
}

/// \ingroup PkgLabeledDualContouringRef
/// 4-connected components for a 2D image.
template <class L>
Label_image_statistics label_image_statistics(const Labeled_image_2<L>& image)
{
  return label_image_statistics(image.data().data(),
                                std::array<std::size_t, 3>{image.dimensions()[0], image.dimensions()[1], 1});
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
