// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_AMBIGUITY_2_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_AMBIGUITY_2_H

#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>

#include <cstdint>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Corners of a quad in cyclic order c0=(0,0), c1=(1,0), c2=(1,1), c3=(0,1).
typedef std::uint32_t Quad_labels_2[4];

// Bitmask of the corners carrying label m (bit k = corner c_k).
inline unsigned corner_mask_2(const Quad_labels_2 c, std::uint32_t m)
{
  return unsigned(c[0] == m) | (unsigned(c[1] == m) << 1) | (unsigned(c[2] == m) << 2) |
         (unsigned(c[3] == m) << 3);
}

// Argmax of the bilinear indicators at the quad centre (each is count/4): the most frequent
// corner label, ties to the lower label. Only the labels present are looked at.
inline std::uint32_t quad_centre_label_2(const Quad_labels_2 c)
{
  std::uint32_t best = c[0];
  int best_count = 0;
  for(int k = 0; k < 4; ++k) {
    int n = 0;
    for(int l = 0; l < 4; ++l) n += (c[l] == c[k]);
    if(n > best_count || (n == best_count && c[k] < best)) {
      best = c[k];
      best_count = n;
    }
  }
  return best;
}

// The collapsing rule on the four cell edges: a corner set of a 4-cycle is disconnected exactly
// when it is one diagonal pair.
inline bool corner_set_disconnected_2(unsigned mask) { return mask == 0x5u || mask == 0xAu; }

// Ambiguous: for some material present, its corners or the other corners are not connected
// through the quad's edges.
inline bool quad_is_ambiguous_2(const Quad_labels_2 c)
{
  for(int k = 0; k < 4; ++k) {
    const unsigned m = corner_mask_2(c, c[k]);
    if(corner_set_disconnected_2(m) || corner_set_disconnected_2(~m & 0xFu)) return true;
  }
  return false;
}

// Diagonal of a split quad: 0 for c0-c2, 1 for c1-c3. The diagonal whose ends carry the centre
// label (the material that spreads across); the fixed rule c0-c2 when neither does.
inline int quad_diagonal_2(const Quad_labels_2 c, std::uint32_t centre)
{
  if(c[0] == centre && c[2] == centre) return 0;
  if(c[1] == centre && c[3] == centre) return 1;
  return 0;
}

// The paper's eight cases. `centre` is the material at the quad centre; with the indicator
// argmax (quad_centre_label_2) the material of a diagonal pair always wins (1/2 against 1/4 in a
// 3-2 quad, the tie to the lower label in a 2-2 quad), so cases 2-2-2 (the higher label joins) and
// 3-2-2 (the pair is separated) only arise for another choice of centre label.
inline Quad_case_2 classify_quad_2(const Quad_labels_2 c, std::uint32_t centre)
{
  int distinct = 0;
  for(int k = 0; k < 4; ++k) {
    bool seen = false;
    for(int l = 0; l < k; ++l) seen = seen || (c[l] == c[k]);
    distinct += !seen;
  }
  if(distinct == 1) return Quad_case_2::case_1;
  if(distinct == 4) return Quad_case_2::case_4;
  // The material on a diagonal pair, if any (in a 2-2 quad both are; take the lower).
  bool paired = false;
  std::uint32_t pair_label = 0;
  for(int k = 0; k < 2; ++k)
    if(c[k] == c[k + 2] && c[k + 1] != c[k] && c[(k + 3) % 4] != c[k]) {
      if(!paired || c[k] < pair_label) pair_label = c[k];
      paired = true;
    }
  if(distinct == 2) {
    if(!paired) return Quad_case_2::case_2_1;
    return centre == pair_label ? Quad_case_2::case_2_2_1 : Quad_case_2::case_2_2_2;
  }
  if(!paired) return Quad_case_2::case_3_1;
  return centre == pair_label ? Quad_case_2::case_3_2_1 : Quad_case_2::case_3_2_2;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
