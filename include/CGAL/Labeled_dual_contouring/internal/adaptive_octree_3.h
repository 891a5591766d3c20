// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ADAPTIVE_OCTREE_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_ADAPTIVE_OCTREE_3_H

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/ambiguity_3.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/qef_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Sum of Hermite planes in a block (algorithm.md section 8): what the error test and the
// minimizer of a coarse leaf need. Positions relative to the first grid point, so sums of
// squares keep their precision.
struct Qef_sum_3
{
  double ata[6] = {0, 0, 0, 0, 0, 0}; // xx xy xz yy yz zz
  double atb[3] = {0, 0, 0};
  double btb = 0;
  double mass[3] = {0, 0, 0};
  std::uint32_t n = 0;

  void add_plane(const Vec_3& p, const Vec_3& nr)
  {
    const double d = nr[0] * p[0] + nr[1] * p[1] + nr[2] * p[2];
    ata[0] += nr[0] * nr[0]; ata[1] += nr[0] * nr[1]; ata[2] += nr[0] * nr[2];
    ata[3] += nr[1] * nr[1]; ata[4] += nr[1] * nr[2]; ata[5] += nr[2] * nr[2];
    for(int a = 0; a < 3; ++a) { atb[a] += nr[a] * d; mass[a] += p[a]; }
    btb += d * d;
    ++n;
  }
  void add(const Qef_sum_3& o)
  {
    for(int i = 0; i < 6; ++i) ata[i] += o.ata[i];
    for(int a = 0; a < 3; ++a) { atb[a] += o.atb[a]; mass[a] += o.mass[a]; }
    btb += o.btb;
    n += o.n;
  }
  // The minimizer of a block without planes.
  static Vec_3 centre(const Vec_3& lo, const Vec_3& hi)
  {
    Vec_3 x;
    for(int a = 0; a < 3; ++a) x[a] = 0.5 * (lo[a] + hi[a]);
    return x;
  }
  // Minimizer clamped into [lo, hi] shrunk by the box margin (as for a uniform cube), and the
  // root mean square distance from it to the planes.
  Vec_3 solve(double threshold, const Vec_3& lo, const Vec_3& hi, double& rms) const
  {
    Vec_3 x = centre(lo, hi);
    rms = 0;
    if(n == 0) return x;
    Eigen::Matrix3d A;
    A << ata[0], ata[1], ata[2], ata[1], ata[3], ata[4], ata[2], ata[4], ata[5];
    const Eigen::Vector3d b(atb[0], atb[1], atb[2]);
    const Eigen::Vector3d m = Eigen::Vector3d(mass[0], mass[1], mass[2]) / double(n);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(A);
    const double lmax = eig.eigenvalues().cwiseAbs().maxCoeff();
    Eigen::Vector3d s = m;
    const Eigen::Vector3d r = b - A * m;
    if(lmax > 0)
      for(int i = 0; i < 3; ++i)
        if(eig.eigenvalues()[i] > threshold * threshold * lmax)
          s += eig.eigenvectors().col(i) * (eig.eigenvectors().col(i).dot(r) / eig.eigenvalues()[i]);
    if(!s.allFinite()) s = m;
    for(int a = 0; a < 3; ++a) {
      const double mg = box_margin_3 * (hi[a] - lo[a]);
      x[a] = std::min(std::max(s[a], lo[a] + mg), hi[a] - mg);
    }
    const Eigen::Vector3d xv(x[0], x[1], x[2]);
    const double e = xv.dot(A * xv) - 2 * b.dot(xv) + btb;
    rms = std::sqrt(std::max(0.0, e) / double(n));
    return x;
  }
};

// Leaves of the adaptive octree over the cells of an Octree_3 (algorithm.md section 8).
// A dense level per extended cell: the leaf holding cell C at level L has its origin at C rounded
// down to a multiple of 2^L (counted from the first image cell) along the unpadded axes and ends
// 2^L cells further or at the image's last grid point (clipped); along a padded axis a pad leaf is
// one cell thick. Pad leaves are the projections of the image leaves
// behind them. A leaf is named by its origin cell. Level 0 everywhere is the uniform mesher.
// The four cells around a unit segment along axis a, in the ring order of Rings_3: offsets
// along the axes (a + 1) % 3 and (a + 2) % 3.
constexpr int ring_db_3[4] = {0, 1, 1, 0}, ring_dc_3[4] = {0, 0, 1, 1};

// Leaves this many levels above the finest (8 cells wide) or more are split rather than have
// their minimizer moved by the orientation repair (Adaptive_octree_3::split_unsafe_at_qef).
constexpr int split_level_3 = 3;

template <class Oracle>
class Adaptive_octree_3
{
public:
  Adaptive_octree_3(const Oracle& oracle, const Octree_3& tree, const Minimizers_3<Oracle>& mins)
    : o_(oracle), t_(tree), m_(mins), rings_(tree) {}

  bool active() const { return !level_.empty(); }
  int level(std::size_t cid) const { return level_.empty() ? 0 : level_[cid]; }
  std::size_t coarse_leaves() const { return coarse_leaves_; }
  int max_level() const { return max_level_; }
  std::size_t merges_refused_by_topology() const { return refused_topology_; }
  // Why merges were refused, leaves split by balance, cells per level (bench_adaptive_3).
  std::vector<std::pair<std::string, std::size_t>> counts() const
  {
    std::vector<std::pair<std::string, std::size_t>> c = {
      {"refused_child", count_[0]}, {"refused_protection", count_[1]}, {"refused_ambiguous", count_[2]},
      {"refused_samples", count_[3]}, {"refused_tolerance", count_[4]}, {"balance_splits", count_[5]},
      {"clipped_splits", count_[6]}, {"qef_splits", count_[7]}, {"near_split_splits", count_[8]},
      {"split_cells_next_to_coarse_leaves", split_next_to_coarse()}};
    static const char* why[5] = {"child", "protection", "ambiguous", "samples", "tolerance"};
    for(std::size_t L = 0; L < level_counts_.size(); ++L)
      for(int i = 0; i < 5; ++i)
        if(level_counts_[L][i]) c.emplace_back("level_" + std::to_string(L + 1) + "_refused_" + why[i], level_counts_[L][i]);
    std::vector<std::size_t> h;
    for(std::size_t K = 1; K + 1 < t_.ext_cells(2); ++K)
      for(std::size_t J = 1; J + 1 < t_.ext_cells(1); ++J)
        for(std::size_t I = 1; I + 1 < t_.ext_cells(0); ++I) {
          const int L = level(t_.cell_index(I, J, K));
          if(h.size() <= std::size_t(L)) h.resize(L + 1, 0);
          ++h[L];
        }
    for(std::size_t L = 0; L < h.size(); ++L) c.emplace_back("cells_level_" + std::to_string(L), h[L]);
    return c;
  }

  // Builds the leaves as the mesher's named parameters ask: `approximation_error` in voxels of
  // the smallest spacing, `max_cell_size` in voxels, balanced, large leaves split where their
  // QEF minimizers would need the repair.
  template <class Loop>
  void build(const parameters::Named_parameters& np, const Loop& loop)
  {
    const auto& sp = o_.spacing();
    const double vox = std::min(std::min(double(sp[0]), double(sp[1])), double(sp[2]));
    build(np.approximation_error_ * vox, np.max_cell_size_ / t_.cell_size(), np.svd_threshold_, true, np.use_qef_,
          np.mesh_background_, loop);
  }

  // Labels whose interface cells the next build keeps at the finest level (algorithm.md section
  // 8, "Material volumes"): every vertex of their interfaces is then a finest minimizer, as in
  // the uniform mesh. A label given again gets the 26 neighbours of those cells too (the repair
  // moves of the coarse leaves next to a thin grain are what is left otherwise), and so is a label
  // in `far` (a subset of `labels`) at once. Sorted, without repeats; returns whether anything was
  // added.
  bool protect_labels(const std::vector<std::uint32_t>& labels, const std::vector<std::uint32_t>& far = {})
  {
    std::vector<std::uint32_t> seen, again, u, d;
    std::set_intersection(protected_.begin(), protected_.end(), labels.begin(), labels.end(), std::back_inserter(seen));
    std::set_union(seen.begin(), seen.end(), far.begin(), far.end(), std::back_inserter(again));
    std::set_union(protected_.begin(), protected_.end(), labels.begin(), labels.end(), std::back_inserter(u));
    std::set_union(dilated_.begin(), dilated_.end(), again.begin(), again.end(), std::back_inserter(d));
    const bool grew = u.size() > protected_.size() || d.size() > dilated_.size();
    protected_.swap(u);
    dilated_.swap(d);
    return grew;
  }
  const std::vector<std::uint32_t>& protected_labels() const { return protected_; }
  // Whether the last build took the merge verdicts and checks of the one before (build()).
  bool built_again() const { return built_again_; }

  // Split image cells with a coarse leaf among their 26 neighbours (build(), merge rule (a)).
  std::size_t split_next_to_coarse() const
  {
    std::size_t n = 0;
    for(std::size_t cid : loose_split_) n += coarse_neighbour(cid);
    return n;
  }

  // Builds the leaves. t_.kind must hold the uniform split decisions. `tolerance` is in world
  // units, `max_cells` the largest leaf edge in cells (0: no limit).
  template <class Loop>
  void build(double tolerance, std::size_t max_cells, double svd_threshold, bool balance, bool split_at_qef,
             bool mesh_background, const Loop& loop)
  {
    const std::size_t ncx = t_.ext_cells(0), ncy = t_.ext_cells(1), ncz = t_.ext_cells(2);
    const std::size_t ncell = t_.number_of_cells();
    thr_ = svd_threshold;
    // A build again with the same settings (after protect_labels(), which only adds refusals)
    // takes the merge tests and the split checks' verdicts from the previous one: algorithm.md
    // section 8, "Material volumes".
    const Build_settings settings{tolerance, max_cells, svd_threshold, balance, split_at_qef, mesh_background};
    const bool again = !why_.empty() && settings == settings_ && level_.size() == ncell;
    std::vector<std::uint8_t> before;
    if(again) before.swap(level_);
    else why_.clear();
    settings_ = settings;
    built_again_ = again;
    level_.assign(ncell, 0);
    checked_levels_.clear();
    clipped_levels_.clear();
    balanced_once_ = false;
    split_log_.clear();
    merged_top_ = 0;
    // A build after protect_labels() starts over: its counts are its own.
    coarse_leaves_ = refused_topology_ = 0;
    std::fill(std::begin(count_), std::end(count_), std::size_t(0));
    level_counts_.clear();
    max_level_ = 0;
    std::array<std::size_t, 3>& M = M_; // image cells per axis
    for(int a = 0; a < 3; ++a) M[a] = t_.grid_points(a) >= 2 ? t_.grid_points(a) - 1 : 0;
    if(M[0] == 0 || M[1] == 0 || M[2] == 0) { level_.clear(); return; }
    // A split image cell with no pad cell among its 26 neighbours is never merged, but its
    // neighbours may be: the rings around its edges and face diagonals that then hold a coarse
    // leaf are checked at safe positions after balance, and the coarse leaves of a failing one
    // split (split_unsafe_near_split). Near the box, and for split pad cells, the face and edge
    // neighbours stay at the finest level, so that every ring holding such a split piece is a
    // uniform ring: a ring is the cells around one edge, so it never holds a neighbour that
    // shares only a corner, and those may merge.
    std::vector<std::uint8_t> prot(ncell, 0);
    loose_split_.clear();
    // The split cells, found by layers in parallel (few: their neighbours are marked in order).
    std::vector<std::vector<std::size_t>> split_in(ncz);
    loop(0, ncz, [&](std::size_t K) {
      for(std::size_t J = 0; J < ncy; ++J)
        for(std::size_t I = 0; I < ncx; ++I) {
          const std::size_t cid = t_.cell_index(I, J, K);
          if(t_.kind[cid] != Octree_3::single_piece) split_in[K].push_back(cid);
        }
    });
    for(const auto& layer : split_in)
      for(const std::size_t cid : layer) {
        std::size_t C[3];
        t_.cell_coords(cid, C);
        const std::size_t I = C[0], J = C[1], K = C[2];
        bool loose = t_.kind[cid] == Octree_3::split_image;
        for(int a = 0; a < 3 && loose; ++a)
          loose = C[a] >= 1 && C[a] + 1 < t_.ext_cells(a) && !t_.cell_padded(a, C[a] - 1) && !t_.cell_padded(a, C[a] + 1);
        if(loose) {
          prot[cid] = 1;
          loose_split_.push_back(cid);
          continue;
        }
        for(std::size_t k = (K ? K - 1 : 0); k <= std::min(K + 1, ncz - 1); ++k)
          for(std::size_t j = (J ? J - 1 : 0); j <= std::min(J + 1, ncy - 1); ++j)
            for(std::size_t i = (I ? I - 1 : 0); i <= std::min(I + 1, ncx - 1); ++i)
              if((i != I) + (j != J) + (k != K) < 3) prot[t_.cell_index(i, j, k)] = 1;
      }
    protect_label_cells(prot, loop);
    const Vec_3 ref = qef_ref();
    // The QEF sums of the previous and this level's blocks that merged with a crossing in them,
    // per layer of blocks, where mins_ has their minimizers (Level_minimizers). Most blocks hold
    // one label and no crossing; a dense array of sums (112 bytes a first-level block) and its
    // zeroing were 5% of a 256^3 run. Empty sums add nothing (their zeros leave every bit).
    std::vector<std::vector<Qef_sum_3>> prev, cur;
    std::array<std::size_t, 3> pnb{{0, 0, 0}};
    if(!again) {
      mins_.assign(1, {});
      nb_.assign(1, {{0, 0, 0}});
    }
    const std::uint32_t* lab = t_.labels();
    for(int L = 1; L < 30; ++L) {
      const std::size_t h = std::size_t(1) << (L - 1), H = 2 * h;
      if(max_cells != 0 && H > max_cells) break;
      // The children already span the image along every axis: nothing above them.
      if(h >= M[0] && h >= M[1] && h >= M[2]) break;
      // Blocks that stick out of the image are clipped to it (algorithm.md section 8).
      std::array<std::size_t, 3> nb;
      for(int a = 0; a < 3; ++a) nb[a] = (M[a] + H - 1) / H;
      const std::size_t nblocks = nb[0] * nb[1] * nb[2];
      // The previous build stopped before this level: no block of the one below merged then,
      // and this build's merges are a subset of that build's.
      if(again && std::size_t(L) > why_.size()) break;
      Level_minimizers mn;
      std::vector<std::uint8_t> ok(nblocks, 0);
      if(!again) {
        cur.assign(nb[2], {});
        mn.index.assign(nblocks, 0);
        mn.layer.assign(nb[2], {});
        why_.emplace_back(nblocks, std::uint8_t(0));
      }
      std::uint8_t* why = why_[L - 1].data();
      std::vector<std::array<std::size_t, 5>> refused(nb[2], {{0, 0, 0, 0, 0}});
      loop(0, nb[2], [&](std::size_t bk) {
        for(std::size_t bj = 0; bj < nb[1]; ++bj)
          for(std::size_t bi = 0; bi < nb[0]; ++bi) {
            const std::size_t B = bi + nb[0] * (bj + nb[1] * bk);
            const std::size_t O[3] = {1 + bi * H, 1 + bj * H, 1 + bk * H}; // origin cell = lowest point
            // Width in cells (clipped to the image) and whether the block has two children along
            // each axis (a clipped block may have one).
            std::size_t w[3];
            bool two[3];
            for(int a = 0; a < 3; ++a) {
              w[a] = std::min(H, M[a] + 1 - O[a]);
              two[a] = w[a] > h;
            }
            // The children are leaves of level L - 1 (not split, not near a split cell).
            int children = 0;
            for(int c = 0; c < 8 && children == 0; ++c) {
              if(((c & 1) && !two[0]) || ((c & 2) && !two[1]) || ((c & 4) && !two[2])) continue;
              const std::size_t cid = t_.cell_index(O[0] + (c & 1) * h, O[1] + ((c >> 1) & 1) * h, O[2] + ((c >> 2) & 1) * h);
              if(level_[cid] != L - 1) children = 1;
              else if(L == 1 && prot[cid]) children = 2;
            }
            if(children) {
              ++refused[bk][children - 1];
              why[B] = std::uint8_t(children);
              continue;
            }
            // The previous build's test of the same block with the same children and data.
            if(again) {
              if(why[B]) ++refused[bk][why[B] - 1];
              else ok[B] = 1;
              continue;
            }
            // The 27 points; along an axis with one child the midpoint is the low end, which
            // makes every test on it hold trivially (nothing is merged along that axis).
            std::size_t X[3][3];
            for(int a = 0; a < 3; ++a) {
              X[a][0] = O[a];
              X[a][1] = two[a] ? O[a] + h : O[a];
              X[a][2] = O[a] + w[a];
            }
            std::uint32_t l27[27];
            for(int k = 0; k < 3; ++k)
              for(int j = 0; j < 3; ++j)
                for(int i = 0; i < 3; ++i) l27[i + 3 * j + 9 * k] = lab[t_.point_index(X[0][i], X[1][j], X[2][k])];
            const int ts = topology_safe(l27);
            if(ts) {
              ++refused[bk][1 + ts];
              why[B] = std::uint8_t(2 + ts);
              continue;
            }
            Qef_sum_3 q;
            if(L == 1) {
              // The 27 points are the block's grid points: one label there, no crossing in it.
              if(std::find_if(l27 + 1, l27 + 27, [&](std::uint32_t x) { return x != l27[0]; }) != l27 + 27)
                add_block_planes(O, w, ref, q);
            } else
              for(int c = 0; c < 8; ++c) {
                if(((c & 1) && !two[0]) || ((c & 2) && !two[1]) || ((c & 4) && !two[2])) continue;
                const std::size_t ci = 2 * bi + (c & 1), cj = 2 * bj + ((c >> 1) & 1), ck = 2 * bk + ((c >> 2) & 1);
                const std::uint32_t x = mins_[L - 1].index[ci + pnb[0] * (cj + pnb[1] * ck)];
                if(x) q.add(prev[ck][x - 1]);
              }
            const std::size_t E[3] = {O[0] + w[0], O[1] + w[1], O[2] + w[2]};
            Vec_3 lo, hi;
            qef_box(O, E, lo, hi);
            double rms = 0;
            Vec_3 x = q.solve(svd_threshold, lo, hi, rms);
            if(!(rms <= tolerance)) {
              ++refused[bk][4];
              why[B] = 5;
              continue;
            }
            for(int a = 0; a < 3; ++a) x[a] += ref[a];
            ok[B] = 1;
            if(q.n > 0) { // else the minimizer is the block's centre (coarse_piece)
              cur[bk].push_back(q);
              mn.layer[bk].push_back(x);
              mn.index[B] = std::uint32_t(cur[bk].size());
            }
          }
      });
      for(const auto& r : refused) {
        refused_topology_ += r[2] + r[3];
        for(int i = 0; i < 5; ++i) count_[i] += r[i];
        if(level_counts_.size() < std::size_t(L)) level_counts_.resize(L);
        for(int i = 0; i < 5; ++i) level_counts_[L - 1][i] += r[i];
      }
      bool any = false;
      for(std::size_t bk = 0; bk < nb[2]; ++bk)
        for(std::size_t bj = 0; bj < nb[1]; ++bj)
          for(std::size_t bi = 0; bi < nb[0]; ++bi) {
            if(!ok[bi + nb[0] * (bj + nb[1] * bk)]) continue;
            any = true;
            merged_top_ = L;
            set_block_level(1 + bi * H, 1 + bj * H, 1 + bk * H, H, L);
          }
      if(!again) {
        mins_.push_back(std::move(mn));
        nb_.push_back(nb);
      }
      if(!any) break;
      std::swap(prev, cur);
      pnb = nb;
    }
    // The sums were many small vectors grown in the layer loop's threads: give their pages back
    // (glibc keeps freed memory in per-thread arenas, which cost a 512^3 run 190 MB of peak).
    std::vector<std::vector<Qef_sum_3>>().swap(prev);
    std::vector<std::vector<Qef_sum_3>>().swap(cur);
#ifdef __GLIBC__
    malloc_trim(0);
#endif
    if(balance) balance_levels(M);
    project_pads();
    // Every ring and large leaf of the previous build's leaves passed its checks at the end of
    // that build: only those with a level changed since are looked at again.
    if(again) {
      checked_levels_ = before;
      clipped_levels_.swap(before);
    }
    // Clipped leaves are boxes: their rings are checked at safe positions, failing leaves split.
    // Then leaves whose minimizer the repair would move from its QEF position are split.
    for(;;) {
      std::size_t n = split_unsafe_clipped(loop);
      if(n == 0) n = split_unsafe_near_split(loop);
      if(n == 0 && split_at_qef) n = split_unsafe_at_qef(mesh_background, loop);
      if(n == 0) break;
      if(balance) balance_levels(M);
      project_pads();
    }
    // The split checks' snapshots of the levels are a byte per cell: not kept past the build.
    std::vector<std::uint8_t>().swap(checked_levels_);
    std::vector<std::uint8_t>().swap(clipped_levels_);
    std::vector<std::size_t> coarse_in(ncz, 0);
    std::vector<int> top_in(ncz, 0);
    loop(0, ncz, [&](std::size_t K) {
      for(std::size_t c = t_.cell_index(0, 0, K), e = c + ncx * ncy; c < e; ++c)
        if(level_[c] > 0 && is_origin(c)) {
          ++coarse_in[K];
          top_in[K] = std::max(top_in[K], int(level_[c]));
        }
    });
    for(std::size_t K = 0; K < ncz; ++K) {
      coarse_leaves_ += coarse_in[K];
      max_level_ = std::max(max_level_, top_in[K]);
    }
    mark_corners(loop);
  }

  // Marks the cells with a corner of a protected label and a corner of another in `prot`, and
  // their 26 neighbours where that label was protected twice. Layers in parallel; the few cells
  // whose neighbours are marked too afterwards, in order.
  template <class Loop>
  void protect_label_cells(std::vector<std::uint8_t>& prot, const Loop& loop) const
  {
    if(protected_.empty()) return;
    const std::size_t ncx = t_.ext_cells(0), ncy = t_.ext_cells(1), ncz = t_.ext_cells(2);
    auto in = [](const std::vector<std::uint32_t>& v, std::uint32_t l) { return std::binary_search(v.begin(), v.end(), l); };
    std::vector<std::vector<std::size_t>> dilate(ncz);
    loop(0, ncz, [&](std::size_t K) {
      for(std::size_t J = 0; J < ncy; ++J)
        for(std::size_t I = 0; I < ncx; ++I) {
          // Only cells on the label's interfaces: its volume is that of the region they bound.
          std::uint32_t l[8];
          bool other = false;
          for(int c = 0; c < 8; ++c) {
            l[c] = t_.label(I + (c & 1), J + ((c >> 1) & 1), K + ((c >> 2) & 1));
            other |= l[c] != l[0];
          }
          if(!other) continue;
          bool hit = false, dil = false;
          for(int c = 0; c < 8; ++c)
            if((c == 0 || l[c] != l[c - 1]) && in(protected_, l[c])) {
              hit = true;
              dil |= in(dilated_, l[c]);
            }
          if(!hit) continue;
          const std::size_t cid = t_.cell_index(I, J, K);
          prot[cid] = 1;
          if(dil) dilate[K].push_back(cid);
        }
    });
    for(const auto& layer : dilate)
      for(std::size_t cid : layer) {
        std::size_t C[3];
        t_.cell_coords(cid, C);
        const std::size_t I = C[0], J = C[1], K = C[2];
        for(std::size_t k = (K ? K - 1 : 0); k <= std::min(K + 1, ncz - 1); ++k)
          for(std::size_t j = (J ? J - 1 : 0); j <= std::min(J + 1, ncy - 1); ++j)
            for(std::size_t i = (I ? I - 1 : 0); i <= std::min(I + 1, ncx - 1); ++i) prot[t_.cell_index(i, j, k)] = 1;
      }
  }

  // Origin cell of the leaf holding cell (I,J,K).
  std::size_t leaf(std::size_t I, std::size_t J, std::size_t K) const
  {
    const std::size_t C[3] = {I, J, K};
    std::size_t O[3];
    origin(C, O);
    return t_.cell_index(O[0], O[1], O[2]);
  }
  bool is_origin(std::size_t cid) const
  {
    std::size_t C[3];
    t_.cell_coords(cid, C);
    std::size_t O[3];
    origin(C, O);
    return O[0] == C[0] && O[1] == C[1] && O[2] == C[2];
  }
  // Extended points [lo, hi] spanned by the leaf with origin cell C.
  void extent(const std::size_t C[3], std::size_t lo[3], std::size_t hi[3]) const
  {
    const int L = level(t_.cell_index(C[0], C[1], C[2]));
    for(int a = 0; a < 3; ++a) {
      lo[a] = C[a];
      hi[a] = leaf_end(C, L, a);
    }
  }
  // The far point along a of the leaf with origin C and level L.
  std::size_t leaf_end(const std::size_t C[3], int L, int a) const
  {
    return t_.cell_padded(a, C[a]) ? C[a] + 1 : std::min(C[a] + (std::size_t(1) << L), M_[a] + 1);
  }
  // QEFs are summed and solved relative to the first grid point (build()); the box [lo, hi] so.
  Vec_3 qef_ref() const { return {t_.coord(0, 1), t_.coord(1, 1), t_.coord(2, 1)}; }
  void qef_box(const std::size_t lo[3], const std::size_t hi[3], Vec_3& l, Vec_3& h) const
  {
    const Vec_3 r = qef_ref();
    for(int a = 0; a < 3; ++a) {
      l[a] = t_.coord(a, lo[a]) - r[a];
      h[a] = t_.coord(a, hi[a]) - r[a];
    }
  }
  bool is_corner(std::size_t pid) const { return corner_.empty() || corner_[pid]; }

  // Leaves (origin cells) of the four finest cells around the unit segment from P along a, in
  // the ring order of Rings_3.
  void leaves_around(const std::size_t P[3], int a, std::size_t lv[4]) const
  {
    std::size_t cells[4][3];
    cells_around(P, a, cells);
    for(int q = 0; q < 4; ++q) lv[q] = leaf(cells[q][0], cells[q][1], cells[q][2]);
  }
  // The four finest cells around the unit segment from P along a, in the same order.
  static void cells_around(const std::size_t P[3], int a, std::size_t cells[4][3])
  {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for(int q = 0; q < 4; ++q) {
      for(int x = 0; x < 3; ++x) cells[q][x] = P[x];
      cells[q][b] -= ring_db_3[q];
      cells[q][c] -= ring_dc_3[q];
    }
  }
  // The members of the ring around the unit segment from P along a whose four leaves are lv, in
  // ring order: one per leaf (local -1), and for a split image cell (its own leaf) its two pieces
  // at the segment, as in the uniform ring (local: their indices in the cell). q: the position
  // (0..3) of the member's cell around the segment. Returns the count (at most 8). A split pad
  // cell keeps its face and edge neighbours at the finest level, so no ring of leaves holds one.
  struct Ring_member { int q, local; };
  int ring_members(const std::size_t P[3], int a, const std::size_t lv[4], Ring_member* m) const
  {
    int k = 0;
    for(int q = 0; q < 4; ++q) {
      if(q > 0 && lv[q] == lv[q - 1]) continue;
      const std::uint8_t kind = t_.kind[lv[q]];
      if(kind == Octree_3::split_image) {
        int local[2];
        rings_.split_pieces_around_grid_edge(P, a, q, local);
        m[k++] = {q, local[0]};
        m[k++] = {q, local[1]};
      } else if(kind == Octree_3::single_piece)
        m[k++] = {q, -1};
      else
        throw std::logic_error("labeled_dual_contouring_3: a split pad cell in a mixed ring");
    }
    if(k > 1 && lv[3] == lv[0]) --k;
    return k;
  }
  // A shortcut of minimal_edge's test for most segments of coarse regions (two thirds of a
  // 256^3 run's time was in leaves_around): when the four cells around the unit segment from P
  // along a have one level L and none is padded across the segment, their leaves pair up along
  // the axis b or c where the two cell coordinates lie in one block of 2^L cells, and then at
  // most two distinct leaves are around it. False when that does not decide it.
  bool inside_a_leaf_face(const std::size_t P[3], int a) const
  {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    if(P[b] < 2 || P[c] < 2 || t_.cell_padded(b, P[b]) || t_.cell_padded(c, P[c]) || t_.cell_padded(b, P[b] - 1) ||
       t_.cell_padded(c, P[c] - 1))
      return false;
    std::size_t C[3] = {P[0], P[1], P[2]};
    const int L = level_[t_.cell_index(C[0], C[1], C[2])];
    if(L == 0) return false;
    for(int q = 1; q < 4; ++q) {
      C[b] = P[b] - ring_db_3[q];
      C[c] = P[c] - ring_dc_3[q];
      if(level_[t_.cell_index(C[0], C[1], C[2])] != L) return false;
    }
    // Cell coordinate x is in the block (x - 1) >> L (origins at 1 + multiples of 2^L).
    return ((P[b] - 2) >> L) == ((P[b] - 1) >> L) || ((P[c] - 2) >> L) == ((P[c] - 1) >> L);
  }

  // The minimal edge (algorithm.md section 8) that starts with the unit segment from P along a
  // (an interior segment: its four cells exist): false when the segment lies inside a leaf or a
  // leaf's face (fewer than three distinct leaves around it) or is not the first segment of its
  // minimal edge; else the four leaves and the edge's length in segments.
  // The segments of a minimal edge are those with the same four leaves, and leaves are boxes: a
  // neighbouring segment along a has the same four leaves iff it stays inside each of them along
  // a, so the first segment and the length follow from the leaves' extents along a.
  bool minimal_edge(const std::size_t P[3], int a, std::size_t lv[4], std::size_t& len) const
  {
    if(inside_a_leaf_face(P, a)) return false;
    std::size_t cells[4][3], end = t_.ext_cells(a);
    cells_around(P, a, cells);
    bool first = false;
    for(int q = 0; q < 4; ++q) {
      std::size_t O[3];
      origin(cells[q], O);
      lv[q] = t_.cell_index(O[0], O[1], O[2]);
      first = first || O[a] == P[a];
      end = std::min(end, leaf_end(O, level(lv[q]), a));
    }
    int n = 0;
    for(int q = 0; q < 4; ++q) n += lv[q] != lv[(q + 3) % 4];
    if(n < 3 || !first) return false;
    len = end - P[a];
    return true;
  }
  // The node of a minimal edge whose end labels differ: the labels along it change once
  // (section 8), and the node is the edge node of that segment.
  Vec_3 minimal_edge_node(const std::size_t P[3], int a, std::size_t len) const
  {
    const std::uint32_t* lab = t_.labels();
    const std::size_t p = t_.point_index(P[0], P[1], P[2]), st = t_.point_stride(a);
    std::size_t s = 0;
    while(s + 1 < len && lab[p + s * st] == lab[p + (s + 1) * st]) ++s;
    std::array<std::size_t, 3> e = {P[0], P[1], P[2]};
    e[a] += s;
    return m_.edge_node(e, a);
  }

  // Position of the single piece of the coarse leaf with origin C (level > 0). With qef false:
  // the safe position (centre of the cube, of the pad face, of the pad segment).
  Vec_3 coarse_piece(const std::size_t C[3], bool qef) const
  {
    const int L = level(t_.cell_index(C[0], C[1], C[2]));
    std::size_t lo[3], hi[3];
    extent(C, lo, hi);
    int free_axes[3], nfree = 0;
    Vec_3 x;
    for(int a = 0; a < 3; ++a) {
      if(t_.cell_padded(a, C[a])) x[a] = t_.coord(a, C[a] == 0 ? 0 : C[a] + 1);
      else { free_axes[nfree++] = a; x[a] = 0.5 * (t_.coord(a, lo[a]) + t_.coord(a, hi[a])); }
    }
    if(!qef) return x;
    if(nfree == 3) {
      const std::size_t H = std::size_t(1) << L;
      const auto& nb = nb_[L];
      const std::size_t bi = (C[0] - 1) / H, bj = (C[1] - 1) / H, bk = (C[2] - 1) / H;
      const std::uint32_t i = mins_[L].index[bi + nb[0] * (bj + nb[1] * bk)];
      if(i) return mins_[L].layer[bk][i - 1];
      // No crossing: the centre, as build() solved it.
      Vec_3 l, h;
      qef_box(lo, hi, l, h);
      const Vec_3 c = Qef_sum_3::centre(l, h), ref = qef_ref();
      for(int a = 0; a < 3; ++a) x[a] = c[a] + ref[a];
      return x;
    }
    // The image part of the pad leaf: a face (2 free axes) or a segment (1).
    std::array<std::size_t, 3> img;
    for(int a = 0; a < 3; ++a) img[a] = t_.cell_padded(a, C[a]) ? (C[a] == 0 ? 1 : C[a]) : lo[a];
    if(nfree == 2) {
      const int u = free_axes[0], v = free_axes[1];
      const Eigen::Vector2d c(x[u], x[v]);
      Qef_face_3 q(c);
      const std::size_t Wu = hi[u] - lo[u], Wv = hi[v] - lo[v];
      for(std::size_t j = 0; j <= Wv; ++j)
        for(std::size_t i = 0; i <= Wu; ++i) {
          std::array<std::size_t, 3> e = img;
          e[u] += i;
          e[v] += j;
          if(i < Wu) add_plane_2(q, e, u, u, v);
          if(j < Wv) add_plane_2(q, e, v, u, v);
        }
      if(q.number_of_points() == 0) return x;
      const Eigen::Vector2d y = q.solve(m_thr());
      const double ulo = t_.coord(u, lo[u]), uhi = t_.coord(u, hi[u]), vlo = t_.coord(v, lo[v]), vhi = t_.coord(v, hi[v]);
      x[u] = clamp(y[0], ulo, uhi);
      x[v] = clamp(y[1], vlo, vhi);
      return x;
    }
    if(nfree == 1) {
      const int a = free_axes[0];
      for(std::size_t s = 0; s < hi[a] - lo[a]; ++s) {
        std::array<std::size_t, 3> e = img, f = img;
        e[a] += s;
        f[a] += s + 1;
        if(t_.label(e[0], e[1], e[2]) == t_.label(f[0], f[1], f[2])) continue;
        const double tc = m_.edge_crossing(e, a, nullptr);
        const double p = t_.coord(a, e[a]) + tc * (t_.coord(a, f[a]) - t_.coord(a, e[a]));
        x[a] = clamp(p, t_.coord(a, lo[a]), t_.coord(a, hi[a]));
        break;
      }
    }
    return x;
  }

private:
  double m_thr() const { return thr_; }
  static double clamp(double x, double lo, double hi)
  {
    const double m = box_margin_3 * (hi - lo);
    return std::min(std::max(x, lo + m), hi - m);
  }

  void origin(const std::size_t C[3], std::size_t O[3]) const
  {
    const int L = level(t_.cell_index(C[0], C[1], C[2]));
    for(int a = 0; a < 3; ++a)
      O[a] = t_.cell_padded(a, C[a]) ? C[a] : 1 + (((C[a] - 1) >> L) << L);
  }

  // Ju, Losasso, Schaefer & Warren 2002, section 4.1, per label, on the 27 points (x + 3y + 9z)
  // of the parent: unambiguous corners, every edge midpoint, face centre and the centre labelled
  // like one of the corners of its edge, face, cube.
  // 0: safe; 1: the corners are ambiguous; 2: an edge, face or centre sample fails.
  static int topology_safe(const std::uint32_t l[27])
  {
    auto P = [&](int i, int j, int k) { return l[i + 3 * j + 9 * k]; };
    std::uint32_t c[8];
    for(int i = 0; i < 8; ++i) c[i] = P(2 * (i & 1), 2 * ((i >> 1) & 1), 2 * ((i >> 2) & 1));
    if(classify_cell_3(c) != Cell_ambiguity::none) return 1;
    auto in = [](std::uint32_t x, const std::uint32_t* s, int n) {
      for(int i = 0; i < n; ++i)
        if(s[i] == x) return true;
      return false;
    };
    // Edges: along a, at the other two coordinates in {0, 2}.
    for(int a = 0; a < 3; ++a)
      for(int s = 0; s < 4; ++s) {
        int q0[3], q1[3], qm[3];
        const int b = (a + 1) % 3, d = (a + 2) % 3;
        q0[a] = 0; q1[a] = 2; qm[a] = 1;
        q0[b] = q1[b] = qm[b] = 2 * (s & 1);
        q0[d] = q1[d] = qm[d] = 2 * (s >> 1);
        const std::uint32_t e[2] = {P(q0[0], q0[1], q0[2]), P(q1[0], q1[1], q1[2])};
        if(!in(P(qm[0], qm[1], qm[2]), e, 2)) return 2;
      }
    // Faces: normal a at side s.
    for(int a = 0; a < 3; ++a)
      for(int s = 0; s < 2; ++s) {
        std::uint32_t f[4];
        for(int k = 0; k < 4; ++k) f[k] = c[face_corner_3(a, s, k)];
        int q[3] = {1, 1, 1};
        q[a] = 2 * s;
        if(!in(P(q[0], q[1], q[2]), f, 4)) return 2;
      }
    return in(P(1, 1, 1), c, 8) ? 0 : 2;
  }

  // Hermite planes of the material-change grid edges of the 3x3x3 points of a level-1 block.
  void add_block_planes(const std::size_t O[3], const std::size_t w[3], const Vec_3& ref, Qef_sum_3& q) const
  {
    for(std::size_t k = 0; k <= w[2]; ++k)
      for(std::size_t j = 0; j <= w[1]; ++j)
        for(std::size_t i = 0; i <= w[0]; ++i) {
          const std::array<std::size_t, 3> e = {O[0] + i, O[1] + j, O[2] + k};
          const std::size_t loc[3] = {i, j, k};
          for(int a = 0; a < 3; ++a) {
            if(loc[a] == w[a]) continue;
            std::array<std::size_t, 3> f = e;
            ++f[a];
            if(t_.label(e[0], e[1], e[2]) == t_.label(f[0], f[1], f[2])) continue;
            Vec_3 n;
            const double tc = m_.edge_crossing(e, a, &n);
            Vec_3 p = {t_.coord(0, e[0]) - ref[0], t_.coord(1, e[1]) - ref[1], t_.coord(2, e[2]) - ref[2]};
            p[a] += tc * (t_.coord(a, f[a]) - t_.coord(a, e[a]));
            q.add_plane(p, n);
          }
        }
  }

  // A face-pad leaf's 2D QEF: the plane of the grid edge from e along `axis`, in (u, v).
  void add_plane_2(Qef_face_3& q, const std::array<std::size_t, 3>& e, int axis, int u, int v) const
  {
    std::array<std::size_t, 3> f = e;
    ++f[axis];
    if(t_.label(e[0], e[1], e[2]) == t_.label(f[0], f[1], f[2])) return;
    Vec_3 n;
    const double tc = m_.edge_crossing(e, axis, &n);
    Vec_3 p = {t_.coord(0, e[0]), t_.coord(1, e[1]), t_.coord(2, e[2])};
    p[axis] += tc * (t_.coord(axis, f[axis]) - t_.coord(axis, e[axis]));
    q.add_plane(Eigen::Vector2d(p[u], p[v]), Eigen::Vector2d(n[u], n[v]));
  }

  // A leaf that a far face of the image clips (a box, not a cube). Pad leaves project image leaves.
  bool clipped(const std::size_t C[3]) const
  {
    const int L = level(t_.cell_index(C[0], C[1], C[2]));
    if(L == 0) return false;
    std::size_t O[3];
    origin(C, O);
    for(int a = 0; a < 3; ++a)
      if(!t_.cell_padded(a, C[a]) && O[a] + (std::size_t(1) << L) > M_[a] + 1) return true;
    return false;
  }
  Vec_3 safe_position(const std::size_t C[3]) const
  {
    if(level(t_.cell_index(C[0], C[1], C[2])) == 0) return m_.piece(C[0], C[1], C[2], 0, false);
    std::size_t O[3];
    origin(C, O);
    return coarse_piece(O, false);
  }

  // The sector argument of algorithm.md section 8 is made for cubes. Every ring (minimal-edge
  // segment) holding a clipped leaf is checked with the exact orientation at safe positions, as
  // the extraction will build it; the clipped leaves of a failing ring are split into their
  // children (image leaves; a pad leaf's image leaf behind it). Returns the number split.
  // Layers in parallel (sequential, it was 12% of the profile of a 256^3 adaptive run); the split
  // set is sorted afterwards, so the result does not depend on the schedule. A ring's verdict
  // depends only on the levels of its four cells (their leaves, clipping and safe positions), so
  // after the first scan only rings with a cell whose level changed since are looked at again
  // (the repeated scans of the far slabs were 5% of a 256^3 run).
  template <class Loop>
  std::size_t split_unsafe_clipped(const Loop& loop)
  {
    typedef Tetrahedral_mesh_3::Point_3 Point_3;
    const std::size_t ne[3] = {t_.ext_points(0), t_.ext_points(1), t_.ext_points(2)};
    const std::size_t nc[3] = {t_.ext_cells(0), t_.ext_cells(1), t_.ext_cells(2)};
    std::vector<std::vector<std::size_t>> bad_in(ne[2]); // per layer: image cells whose leaf is split
    // Rows of cells (J, K) with a level changed since the last scan; empty: look at every ring.
    std::vector<std::uint8_t> row_changed;
    if(clipped_levels_.size() == level_.size()) {
      row_changed.assign(nc[1] * nc[2], 0);
      loop(0, nc[2], [&](std::size_t K) {
        for(std::size_t J = 0; J < nc[1]; ++J) {
          const std::size_t c0 = t_.cell_index(0, J, K);
          row_changed[J + nc[1] * K] = std::memcmp(&level_[c0], &clipped_levels_[c0], nc[0]) != 0;
        }
      });
    }
    auto row_may_change = [&](std::size_t J, std::size_t K) {
      if(row_changed.empty()) return true;
      for(std::size_t k = (K ? K - 1 : 0); k <= std::min(K, nc[2] - 1); ++k)
        for(std::size_t j = (J ? J - 1 : 0); j <= std::min(J, nc[1] - 1); ++j)
          if(row_changed[j + nc[1] * k]) return true;
      return false;
    };
    // A leaf of level L is clipped along a only in the last, partial block of 2^L cells, which
    // starts at or after the last whole block of the coarsest level present, at thr[a]. The four
    // cells around an edge at point P have coordinates <= P: below thr on every axis, none is
    // clipped, so only the slabs at the far faces are looked at.
    const int top = merged_top_; // splits since only lowered levels: still an upper bound
    std::size_t thr[3];
    for(int a = 0; a < 3; ++a) thr[a] = 1 + ((M_[a] >> top) << top);
    // Even there most cells are in small leaves, far from the last partial block of theirs: the
    // clipped cells of each row of cells (J, K), as a range [first, last] of I (first > last:
    // none). A ring at point P holds cells among (I-1..I, J-1..J, K-1..K), so a row of points is
    // looked at only over the range its four rows of cells give (scanning the whole slabs was half
    // of the meshing of CGAL's liver, where they are 38% of the image).
    // An image cell in a leaf of level L is clipped (clipped()) iff along some axis it lies in
    // the last, partial block of 2^L cells: from first_clipped[L][a] to the last image cell.
    std::vector<std::array<std::size_t, 3>> first_clipped(top + 1);
    for(int L = 0; L <= top; ++L)
      for(int a = 0; a < 3; ++a) first_clipped[L][a] = 1 + ((M_[a] >> L) << L);
    std::vector<std::array<std::size_t, 2>> clip_range(nc[1] * nc[2], {{1, 0}});
    loop(0, nc[2], [&](std::size_t K) {
      for(std::size_t J = 0; J < nc[1]; ++J) {
        std::array<std::size_t, 2>& r = clip_range[J + nc[1] * K];
        const std::size_t c0 = t_.cell_index(0, J, K);
        for(std::size_t I = (K < thr[2] && J < thr[1]) ? thr[0] : 0; I < nc[0]; ++I) {
          const int L = level_[c0 + I];
          if(L == 0) continue;
          const std::array<std::size_t, 3>& f = first_clipped[L];
          const bool clip = (I >= f[0] && I <= M_[0]) || (J >= f[1] && J <= M_[1]) || (K >= f[2] && K <= M_[2]);
          CGAL_assertion(clip == clipped(std::array<std::size_t, 3>{{I, J, K}}.data()));
          if(!clip) continue;
          if(r[0] > r[1]) r[0] = I;
          r[1] = I;
        }
      }
    });
    loop(0, ne[2], [&](std::size_t K) {
      std::vector<std::size_t>& bad = bad_in[K];
      for(std::size_t J = 0; J < ne[1]; ++J) {
        if(!row_may_change(J, K)) continue; // every cell of its rings as last time
        std::size_t first = ne[0], last = 0;
        for(std::size_t k = (K ? K - 1 : 0); k <= std::min(K, nc[2] - 1); ++k)
          for(std::size_t j = (J ? J - 1 : 0); j <= std::min(J, nc[1] - 1); ++j) {
            const std::array<std::size_t, 2>& r = clip_range[j + nc[1] * k];
            if(r[0] > r[1]) continue;
            first = std::min(first, r[0]);
            last = std::max(last, r[1] + 1);
          }
        for(std::size_t I = first; I <= last && I < ne[0]; ++I) {
          const std::size_t P[3] = {I, J, K};
          // Along which axes P is inside the coarse leaf of cell P (not on its low face): a
          // segment from P with both other axes inside has its four cells in that one leaf.
          bool inside[3] = {false, false, false};
          if(I + 1 < ne[0] && J + 1 < ne[1] && K + 1 < ne[2] && level_[t_.cell_index(I, J, K)] > 0) {
            std::size_t O[3];
            origin(P, O);
            for(int x = 0; x < 3; ++x) inside[x] = O[x] != P[x];
          }
          for(int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            if(P[a] + 1 >= ne[a] || P[b] == 0 || P[c] == 0 || P[b] + 1 >= ne[b] || P[c] + 1 >= ne[c]) continue;
            if(inside[b] && inside[c]) continue; // one leaf around it: no minimal edge
            std::size_t cells[4][3], lv[4];
            cells_around(P, a, cells);
            bool any = false, split = false;
            for(int q = 0; q < 4; ++q) {
              any = any || clipped(cells[q]);
              split = split || t_.kind[t_.cell_index(cells[q][0], cells[q][1], cells[q][2])] == Octree_3::split_image;
            }
            // Rings holding split pieces are split_unsafe_near_split's.
            if(!any || split) continue;
            if(!row_changed.empty()) {
              bool changed = false;
              for(int q = 0; q < 4 && !changed; ++q) {
                const std::size_t ci = t_.cell_index(cells[q][0], cells[q][1], cells[q][2]);
                changed = level_[ci] != clipped_levels_[ci];
              }
              if(!changed) continue;
            }
            leaves_around(P, a, lv);
            int n = 0;
            for(int q = 0; q < 4; ++q) n += lv[q] != lv[(q + 3) % 4];
            if(n < 3) continue;
            Ring_member mem[8];
            const int k = ring_members(P, a, lv, mem);
            Point_3 ring[8];
            for(int i = 0; i < k; ++i) {
              const Vec_3 x = safe_position(cells[mem[i].q]);
              ring[i] = Point_3(x[0], x[1], x[2]);
            }
            const Point_3 p(t_.coord(0, I), t_.coord(1, J), t_.coord(2, K));
            std::size_t Q[3] = {I, J, K};
            ++Q[a];
            const Point_3 r(t_.coord(0, Q[0]), t_.coord(1, Q[1]), t_.coord(2, Q[2]));
            bool ok = true;
            for(int i = 0; i < k && ok; ++i) ok = CGAL::orientation(p, r, ring[i], ring[(i + 1) % k]) == CGAL::POSITIVE;
            if(ok) continue;
            for(int q = 0; q < 4; ++q) {
              if(!clipped(cells[q])) continue;
              std::size_t C[3] = {cells[q][0], cells[q][1], cells[q][2]};
              for(int x = 0; x < 3; ++x)
                if(t_.cell_padded(x, C[x])) C[x] = (C[x] == 0) ? 1 : C[x] - 1;
              bad.push_back(leaf(C[0], C[1], C[2]));
            }
          }
        }
      }
    });
    clipped_levels_ = level_; // before the splits: the split leaves' rings are looked at next time
    const std::size_t n = split_leaves(bad_in);
    count_[6] += n;
    return n;
  }

  // The orientation repair makes a tet positive (and not a sliver) by moving its minimizers
  // towards their safe positions; the minimizer of a leaf 2^L cells wide moves by up to
  // 2^(L-1) sqrt(3) cells, which is what cost the adaptive meshes their volume accuracy
  // (bench/README, "Where the volume error comes from"). A leaf of level split_level_3 or more
  // is split instead when a tet of a ring around its surface is not positive, or is a sliver,
  // with the coarse minimizers at their QEF positions and each finest one at its QEF or its
  // safe position (the repair moves finest minimizers first). Smaller leaves are left to the
  // repair: splitting them too doubled the tets for little volume (bench/README). Returns the
  // number of leaves split; leaves in parallel, the split set sorted, so the result does not
  // depend on the schedule.
  template <class Loop>
  std::size_t split_unsafe_at_qef(bool mesh_background, const Loop& loop)
  {
    const std::size_t nc[3] = {t_.ext_cells(0), t_.ext_cells(1), t_.ext_cells(2)};
    std::vector<std::vector<std::size_t>> per_layer(nc[2]);
    loop(0, nc[2], [&](std::size_t K) {
      for(std::size_t J = 0; J < nc[1]; ++J)
        for(std::size_t I = 0; I < nc[0]; ++I) {
          const std::size_t cid = t_.cell_index(I, J, K);
          if(level_[cid] >= split_level_3 && is_origin(cid)) per_layer[K].push_back(cid);
        }
    });
    std::vector<std::size_t> big;
    for(const auto& l : per_layer) big.insert(big.end(), l.begin(), l.end());
    // After the first pass a leaf's rings can only have changed if it, or a leaf touching it, is
    // new: the leaf's own level at its origin or a level on the shell around it differs from the
    // levels its last check saw.
    if(checked_levels_.size() == level_.size()) {
      std::vector<std::uint8_t> keep(big.size(), 0);
      loop(0, big.size(), [&](std::size_t n) {
        const std::size_t cid = big[n];
        if(checked_levels_[cid] != level_[cid]) { keep[n] = 1; return; }
        std::size_t C[3];
        t_.cell_coords(cid, C);
        std::size_t lo[3], hi[3];
        extent(C, lo, hi);
        for(int x = 0; x < 3; ++x) {
          lo[x] = lo[x] ? lo[x] - 1 : 0;
          hi[x] = std::min(hi[x], nc[x] - 1); // extent() is in points: the last cell is hi - 1
        }
        for(std::size_t k = lo[2]; k <= hi[2] && !keep[n]; ++k)
          for(std::size_t j = lo[1]; j <= hi[1] && !keep[n]; ++j)
            for(std::size_t i = lo[0]; i <= hi[0]; ++i) {
              const bool shell = k == lo[2] || k == hi[2] || j == lo[1] || j == hi[1] || i == lo[0] || i == hi[0];
              if(!shell) { i = hi[0] - 1; continue; }
              const std::size_t c = t_.cell_index(i, j, k);
              if(checked_levels_[c] != level_[c]) { keep[n] = 1; break; }
            }
      });
      std::size_t w = 0;
      for(std::size_t n = 0; n < big.size(); ++n)
        if(keep[n]) big[w++] = big[n];
      big.resize(w);
    }
    checked_levels_ = level_;
    if(big.empty()) return 0;
    std::vector<std::vector<std::size_t>> bad_in(big.size());
    loop(0, big.size(), [&](std::size_t n) {
      const std::size_t cid = big[n];
      std::size_t C[3];
      t_.cell_coords(cid, C);
      std::size_t lo[3], hi[3];
      extent(C, lo, hi);
      // Every unit segment on the leaf's surface, along either axis of its face.
      for(int f = 0; f < 3; ++f)
        for(int side = 0; side < 2; ++side)
          for(int du = 1; du <= 2; ++du) {
            const int a = (f + du) % 3, o = (f + 3 - du) % 3;
            std::size_t P[3];
            P[f] = side ? hi[f] : lo[f];
            for(P[o] = lo[o]; P[o] <= hi[o]; ++P[o])
              for(P[a] = lo[a]; P[a] < hi[a]; ++P[a]) check_ring_at_qef(P, a, mesh_background, bad_in[n]);
          }
    });
    const std::size_t n = split_leaves(bad_in);
    count_[7] += n;
    return n;
  }

  // A split image cell away from the box may have coarse neighbours (build()); the safe-position
  // argument of algorithm.md section 8 is made for rings of leaves, not of split pieces. So every
  // ring around an edge or face diagonal of such a cell that holds a coarse leaf is built as the
  // extraction will build it and tested with the exact orientation at safe positions; the coarse
  // leaves of a failing ring are split into their children. Returns the number split; cells in
  // parallel, the split set sorted, so the result does not depend on the schedule. It ends: the
  // levels only go down, and a ring of finest cells is a uniform ring.
  template <class Loop>
  std::size_t split_unsafe_near_split(const Loop& loop)
  {
    if(loose_split_.empty()) return 0;
    std::vector<std::vector<std::size_t>> bad_in(loose_split_.size());
    loop(0, loose_split_.size(), [&](std::size_t n) {
      if(!coarse_neighbour(loose_split_[n])) return;
      std::size_t C[3];
      t_.cell_coords(loose_split_[n], C);
      for(int a = 0; a < 3; ++a)
        for(int e = 0; e < 4; ++e) {
          std::size_t P[3] = {C[0], C[1], C[2]};
          P[(a + 1) % 3] += std::size_t(e & 1);
          P[(a + 2) % 3] += std::size_t(e >> 1);
          check_grid_edge_near_split(P, a, bad_in[n]);
        }
      for(int a = 0; a < 3; ++a)
        for(int side = 0; side < 2; ++side) check_diagonal_near_split(C, a, side, bad_in[n]);
    });
    const std::size_t n = split_leaves(bad_in);
    count_[8] += n;
    return n;
  }

  // Splits each distinct leaf (origin cell) of the lists into its children, in sorted order so
  // that the result does not depend on how the lists were filled. Returns the number split.
  std::size_t split_leaves(const std::vector<std::vector<std::size_t>>& lists)
  {
    std::vector<std::size_t> bad;
    for(const auto& b : lists) bad.insert(bad.end(), b.begin(), b.end());
    std::sort(bad.begin(), bad.end());
    bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
    for(std::size_t c : bad) { // distinct leaves: splitting one leaves the others as they are
      const int L = level_[c];
      std::size_t O[3];
      t_.cell_coords(c, O);
      set_block_level(O[0], O[1], O[2], std::size_t(1) << L, L - 1);
      split_log_.emplace_back(c, L);
    }
    return bad.size();
  }

  // Whether one of the 26 neighbours of cell cid (not on the extended grid's border) is in a
  // coarse leaf.
  bool coarse_neighbour(std::size_t cid) const
  {
    std::size_t C[3];
    t_.cell_coords(cid, C);
    for(std::size_t k = C[2] - 1; k <= C[2] + 1; ++k)
      for(std::size_t j = C[1] - 1; j <= C[1] + 1; ++j)
        for(std::size_t i = C[0] - 1; i <= C[0] + 1; ++i)
          if(level_[t_.cell_index(i, j, k)] > 0) return true;
    return false;
  }

  // Whether every tet (p, q, x_i, x_i+1) of a ring is positive (the tets with the edge node have
  // the same signs: the node lies on p-q).
  static bool ring_positive(const Tetrahedral_mesh_3::Point_3& p, const Tetrahedral_mesh_3::Point_3& q,
                            const Tetrahedral_mesh_3::Point_3* x, int k)
  {
    for(int i = 0; i < k; ++i)
      if(CGAL::orientation(p, q, x[i], x[(i + 1) % k]) != CGAL::POSITIVE) return false;
    return true;
  }

  Tetrahedral_mesh_3::Point_3 point_at(const std::size_t P[3]) const
  {
    return Tetrahedral_mesh_3::Point_3(t_.coord(0, P[0]), t_.coord(1, P[1]), t_.coord(2, P[2]));
  }

  // The unit segment from P along a, an edge of a split image cell: its ring as
  // Mixed_level_edges_3::walk builds it (two pieces of each split cell, one per leaf).
  void check_grid_edge_near_split(const std::size_t P[3], int a, std::vector<std::size_t>& bad) const
  {
    typedef Tetrahedral_mesh_3::Point_3 Point_3;
    std::size_t cells[4][3], lv[4];
    cells_around(P, a, cells);
    bool coarse = false;
    for(int q = 0; q < 4; ++q) coarse = coarse || level_[t_.cell_index(cells[q][0], cells[q][1], cells[q][2])] > 0;
    if(!coarse) return; // a uniform ring
    leaves_around(P, a, lv);
    Ring_member mem[8];
    const int k = ring_members(P, a, lv, mem);
    Point_3 ring[8];
    for(int i = 0; i < k; ++i) {
      const std::size_t* X = cells[mem[i].q];
      const Vec_3 x = mem[i].local >= 0 ? m_.piece(X[0], X[1], X[2], mem[i].local, false) : safe_position(X);
      ring[i] = Point_3(x[0], x[1], x[2]);
    }
    std::size_t Q[3] = {P[0], P[1], P[2]};
    ++Q[a];
    if(ring_positive(point_at(P), point_at(Q), ring, k)) return;
    for(int q = 0; q < 4; ++q)
      if(level_[lv[q]] > 0) bad.push_back(lv[q]);
  }

  // The diagonal of face (normal a, side) of split image cell C, when the cell across is in a
  // coarse leaf: the ring of Rings_3::diagonal_ring with that leaf's piece.
  void check_diagonal_near_split(const std::size_t C[3], int a, int side, std::vector<std::size_t>& bad) const
  {
    typedef Tetrahedral_mesh_3::Point_3 Point_3;
    std::size_t N[3] = {C[0], C[1], C[2]};
    N[a] = side ? N[a] + 1 : N[a] - 1;
    const std::size_t nid = t_.cell_index(N[0], N[1], N[2]);
    if(level_[nid] == 0) return;
    std::size_t cell[4], pp, qq;
    int local[4];
    const int k = rings_.diagonal_ring_local(C, a, side, cell, local, pp, qq);
    Point_3 ring[4];
    for(int i = 0; i < k; ++i) {
      std::size_t X[3];
      t_.cell_coords(cell[i], X);
      const Vec_3 x = cell[i] == nid ? safe_position(X) : m_.piece(X[0], X[1], X[2], local[i], false);
      ring[i] = Point_3(x[0], x[1], x[2]);
    }
    std::size_t P[3], Q[3];
    t_.point_coords(pp, P);
    t_.point_coords(qq, Q);
    if(!ring_positive(point_at(P), point_at(Q), ring, k)) bad.push_back(leaf(N[0], N[1], N[2]));
  }

  // The tets of the minimal edge that starts with the segment from P along a, as the extraction
  // will build them (Mixed_level_edges_3::walk, emit_edge_3); leaves of level split_level_3 or
  // more in a failing pair of the ring go to `bad` (image leaves: a pad leaf's image leaf).
  void check_ring_at_qef(const std::size_t P[3], int a, bool mesh_background, std::vector<std::size_t>& bad) const
  {
    typedef Tetrahedral_mesh_3::Point_3 Point_3;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    if(P[a] + 1 >= t_.ext_points(a) || P[b] == 0 || P[c] == 0 || P[b] + 1 >= t_.ext_points(b) ||
       P[c] + 1 >= t_.ext_points(c))
      return;
    std::size_t lv[4], len = 0;
    if(!minimal_edge(P, a, lv, len)) return;
    std::size_t cells[4][3];
    cells_around(P, a, cells);
    // 2:1 balance keeps split cells away from these leaves; their rings are checked elsewhere.
    for(int q = 0; q < 4; ++q)
      if(t_.kind[t_.cell_index(cells[q][0], cells[q][1], cells[q][2])] == Octree_3::split_image) return;
    const std::uint32_t* lab = t_.labels();
    const std::size_t pid = t_.point_index(P[0], P[1], P[2]), qid = pid + len * t_.point_stride(a);
    const std::uint32_t lp = lab[pid], lq = lab[qid];
    const bool mp = is_meshed_label_3(lp, mesh_background), mq = is_meshed_label_3(lq, mesh_background);
    if(!mp && !mq) return;
    // The ring at QEF and safe positions (a finest member may be at either).
    Point_3 pos[4][2];
    int cq[4];
    bool fine[4];
    Ring_member mem[8];
    const int k = ring_members(P, a, lv, mem); // one per leaf: no split cell here
    for(int i = 0; i < k; ++i) {
      const std::size_t* X = cells[mem[i].q];
      fine[i] = level_[t_.cell_index(X[0], X[1], X[2])] == 0;
      std::size_t O[3];
      origin(X, O);
      const Vec_3 x = fine[i] ? m_.piece(X[0], X[1], X[2], 0, true) : coarse_piece(O, true);
      const Vec_3 y = fine[i] ? m_.piece(X[0], X[1], X[2], 0, false) : coarse_piece(O, false);
      pos[i][0] = Point_3(x[0], x[1], x[2]);
      pos[i][1] = Point_3(y[0], y[1], y[2]);
      cq[i] = mem[i].q;
    }
    std::size_t Q[3] = {P[0], P[1], P[2]};
    Q[a] += len;
    const Point_3 pp(t_.coord(0, P[0]), t_.coord(1, P[1]), t_.coord(2, P[2]));
    const Point_3 qq(t_.coord(0, Q[0]), t_.coord(1, Q[1]), t_.coord(2, Q[2]));
    Point_3 node = pp;
    if(lp != lq) {
      const Vec_3 x = minimal_edge_node(P, a, len);
      node = Point_3(x[0], x[1], x[2]);
    }
    auto good = [](const Point_3& w, const Point_3& x, const Point_3& y, const Point_3& z) {
      return CGAL::orientation(w, x, y, z) == CGAL::POSITIVE && !is_sliver_3(w, x, y, z);
    };
    for(int i = 0; i < k; ++i) {
      const int j = (i + 1) % k;
      const int Li = level_[lv[cq[i]]], Lj = level_[lv[cq[j]]];
      if(Li < split_level_3 && Lj < split_level_3) continue;
      bool ok = false;
      for(int si = 0; si < (fine[i] ? 2 : 1) && !ok; ++si)
        for(int sj = 0; sj < (fine[j] ? 2 : 1) && !ok; ++sj) {
          const Point_3 &x = pos[i][si], &y = pos[j][sj];
          if(lp == lq) ok = good(pp, qq, x, y);
          else ok = (!mp || good(pp, node, x, y)) && (!mq || good(qq, node, y, x));
        }
      if(ok) continue;
      for(int m : {i, j}) {
        // A minimizer at its safe position is not moved by the repair: nothing to save.
        if(level_[lv[cq[m]]] < split_level_3 || pos[m][0] == pos[m][1]) continue;
        std::size_t X[3] = {cells[cq[m]][0], cells[cq[m]][1], cells[cq[m]][2]};
        for(int x = 0; x < 3; ++x)
          if(t_.cell_padded(x, X[x])) X[x] = (X[x] == 0) ? 1 : X[x] - 1;
        bad.push_back(leaf(X[0], X[1], X[2]));
      }
    }
  }

  void set_block_level(std::size_t i0, std::size_t j0, std::size_t k0, std::size_t H, int L)
  {
    const std::size_t ie = std::min(i0 + H, M_[0] + 1), je = std::min(j0 + H, M_[1] + 1), ke = std::min(k0 + H, M_[2] + 1);
    for(std::size_t k = k0; k < ke; ++k)
      for(std::size_t j = j0; j < je; ++j)
        for(std::size_t i = i0; i < ie; ++i) level_[t_.cell_index(i, j, k)] = std::uint8_t(L);
  }

  // Splits any image leaf with a neighbour (face, edge or corner) more than one level finer (more
  // than two for a leaf of one material), until none is left. The children of a split leaf are
  // the leaves it was merged from. A one-material leaf's minimizer is its centre, its safe
  // position, which the repair never moves; so grading two levels at a time next to it costs
  // tets' shape, not accuracy (bench/README, "Two-level grading inside grains").
  // Splits only lower levels and a leaf that must split in a tree must split in every finer one,
  // so the result (and the number of splits) is the coarsest balanced refinement whatever the
  // order: the first call tests every leaf, later ones the leaves around those split since
  // (split_log_), each split then queueing its children and the coarser leaves touching it.
  void balance_levels(const std::array<std::size_t, 3>& M)
  {
    std::vector<std::size_t> work;
    if(!balanced_once_) {
      for(std::size_t K = 1; K <= M[2]; ++K)
        for(std::size_t J = 1; J <= M[1]; ++J)
          for(std::size_t I = 1; I <= M[0];) {
            const std::size_t C[3] = {I, J, K};
            std::size_t O[3];
            origin(C, O);
            const int L = level_[t_.cell_index(I, J, K)];
            if(L >= 2 && O[0] == I && O[1] == J && O[2] == K) work.push_back(t_.cell_index(I, J, K));
            I = O[0] + (std::size_t(1) << L); // the next leaf along the row
          }
      balanced_once_ = true;
    } else
      for(const auto& s : split_log_) queue_after_split(s.first, s.second, M, work);
    split_log_.clear();
    while(!work.empty()) {
      std::sort(work.begin(), work.end());
      work.erase(std::unique(work.begin(), work.end()), work.end());
      std::vector<std::size_t> next;
      for(std::size_t cid : work) {
        const int L = level_[cid];
        if(L < 2 || !is_origin(cid) || !unbalanced(cid, M)) continue;
        ++count_[5];
        std::size_t C[3];
        t_.cell_coords(cid, C);
        set_block_level(C[0], C[1], C[2], std::size_t(1) << L, L - 1);
        queue_after_split(cid, L, M, next);
      }
      work.swap(next);
    }
  }

  // Whether the image leaf with origin cid has a neighbour cell more than its gap finer.
  bool unbalanced(std::size_t cid, const std::array<std::size_t, 3>& M) const
  {
    const int L = level_[cid];
    std::size_t C[3];
    t_.cell_coords(cid, C);
    std::size_t lo[3], hi[3], e[3];
    extent(C, lo, e);
    for(int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::size_t>(1, C[a] - 1);
      hi[a] = std::min(M[a], e[a]);
    }
    const int gap = one_material_leaf(C, e) ? 2 : 1;
    for(std::size_t k = lo[2]; k <= hi[2]; ++k)
      for(std::size_t j = lo[1]; j <= hi[1]; ++j)
        for(std::size_t i = lo[0]; i <= hi[0]; ++i) {
          const bool inside = i >= C[0] && i < e[0] && j >= C[1] && j < e[1] && k >= C[2] && k < e[2];
          if(inside) { i = e[0] - 1; continue; }
          if(level_[t_.cell_index(i, j, k)] + gap < L) return true;
        }
    return false;
  }

  // After the leaf with origin cid and level L became its children: the children that may be
  // unbalanced (level >= 2) and the leaves touching it that are now more than one level coarser.
  void queue_after_split(std::size_t cid, int L, const std::array<std::size_t, 3>& M, std::vector<std::size_t>& out) const
  {
    std::size_t C[3];
    t_.cell_coords(cid, C);
    const std::size_t h = std::size_t(1) << (L - 1);
    std::size_t lo[3], hi[3];
    for(int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::size_t>(1, C[a] - 1);
      hi[a] = std::min(M[a], C[a] + 2 * h); // the block [C, C + 2h) clipped, and one cell around
    }
    if(L - 1 >= 2)
      for(std::size_t k = C[2]; k < std::min(C[2] + 2 * h, M[2] + 1); k += h)
        for(std::size_t j = C[1]; j < std::min(C[1] + 2 * h, M[1] + 1); j += h)
          for(std::size_t i = C[0]; i < std::min(C[0] + 2 * h, M[0] + 1); i += h) out.push_back(t_.cell_index(i, j, k));
    for(std::size_t k = lo[2]; k <= hi[2]; ++k)
      for(std::size_t j = lo[1]; j <= hi[1]; ++j)
        for(std::size_t i = lo[0]; i <= hi[0]; ++i) {
          const bool inside = i >= C[0] && i < C[0] + 2 * h && j >= C[1] && j < C[1] + 2 * h && k >= C[2] && k < C[2] + 2 * h;
          if(inside) { i = std::min(M[0], C[0] + 2 * h - 1); continue; }
          // Cells of level L - 1 now border it: only a leaf above level L can be unbalanced by them.
          if(level_[t_.cell_index(i, j, k)] > L) out.push_back(leaf(i, j, k));
        }
  }

  // The leaf with lowest point lo and far corner hi carries one label at its corners, hence
  // (merge rule (b), by induction) at every lattice point inside it.
  bool one_material_leaf(const std::size_t lo[3], const std::size_t hi[3]) const
  {
    const std::uint32_t* lab = t_.labels();
    const std::uint32_t l0 = lab[t_.point_index(lo[0], lo[1], lo[2])];
    for(int c = 1; c < 8; ++c)
      if(lab[t_.point_index((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2])] != l0) return false;
    return true;
  }

  // A pad cell takes the level of the image cell behind it (clamping each padded axis into the
  // image), so its image face or segment is exactly the face or edge of that image leaf.
  // The pad cells are the outer layer of the extended cells: a row with J or K padded is padded
  // whole, the others at their two ends only (scanning every cell was 0.03 s a call, and the
  // split checks call it a dozen times on CGAL's liver).
  void project_pads()
  {
    const std::size_t nc[3] = {t_.ext_cells(0), t_.ext_cells(1), t_.ext_cells(2)};
    for(std::size_t K = 0; K < nc[2]; ++K)
      for(std::size_t J = 0; J < nc[1]; ++J) {
        const bool whole = t_.cell_padded(1, J) || t_.cell_padded(2, K);
        for(std::size_t I = 0; I < nc[0]; I = (whole || I != 0) ? I + 1 : std::max<std::size_t>(1, nc[0] - 1)) {
          std::size_t C[3] = {I, J, K};
          bool pad = false;
          for(int a = 0; a < 3; ++a)
            if(t_.cell_padded(a, C[a])) {
              pad = true;
              C[a] = (C[a] == 0) ? 1 : C[a] - 1;
            }
          if(!pad) continue;
          bool image = true;
          for(int a = 0; a < 3; ++a) image &= !t_.cell_padded(a, C[a]);
          level_[t_.cell_index(I, J, K)] = image ? level_[t_.cell_index(C[0], C[1], C[2])] : 0;
        }
      }
  }

  // The leaf corners: the points where a leaf's vertex may be. Layers of cells in parallel, even
  // ones then odd ones (a finest cell's corners are in its two point layers); the coarse leaves'
  // corners, which may lie many layers up, afterwards in order.
  template <class Loop>
  void mark_corners(const Loop& loop)
  {
    corner_.assign(t_.number_of_ext_points(), 0);
    const std::size_t nc[3] = {t_.ext_cells(0), t_.ext_cells(1), t_.ext_cells(2)};
    std::vector<std::vector<std::size_t>> origins(nc[2]);
    for(std::size_t parity = 0; parity < 2; ++parity)
      loop(0, (nc[2] + 1 - parity) / 2, [&](std::size_t h) {
        const std::size_t K = 2 * h + parity;
        for(std::size_t J = 0; J < nc[1]; ++J)
          for(std::size_t I = 0; I < nc[0]; ++I) {
            const std::size_t cid = t_.cell_index(I, J, K);
            if(level_[cid] == 0) {
              for(int c = 0; c < 8; ++c) corner_[t_.point_index(I + (c & 1), J + ((c >> 1) & 1), K + ((c >> 2) & 1))] = 1;
              continue;
            }
            if(is_origin(cid)) origins[K].push_back(cid);
          }
      });
    for(const auto& layer : origins)
      for(const std::size_t cid : layer) {
        std::size_t C[3];
        t_.cell_coords(cid, C);
        std::size_t lo[3], hi[3];
        extent(C, lo, hi);
        for(int c = 0; c < 8; ++c)
          corner_[t_.point_index((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2])] = 1;
      }
  }

  const Oracle& o_;
  const Octree_3& t_;
  const Minimizers_3<Oracle>& m_;
  double thr_ = 0.1;
  std::vector<std::uint8_t> level_, corner_;
  std::vector<std::uint8_t> checked_levels_; // level_ when split_unsafe_at_qef last looked
  std::vector<std::uint8_t> clipped_levels_; // level_ when split_unsafe_clipped last looked
  bool balanced_once_ = false;
  std::vector<std::pair<std::size_t, int>> split_log_; // leaves split (origin, level) since balance
  std::array<std::size_t, 3> M_{{0, 0, 0}};
  int merged_top_ = 0; // highest level any block merged to
  // Per level, the QEF minimizers of the merged blocks with a crossing: index per block (0 for
  // none, else the position in the block's layer plus one), the minimizers per layer of blocks.
  struct Level_minimizers
  {
    std::vector<std::uint32_t> index;
    std::vector<std::vector<Vec_3>> layer;
  };
  std::vector<Level_minimizers> mins_;
  std::vector<std::array<std::size_t, 3>> nb_;         // per level: blocks per axis
  std::size_t coarse_leaves_ = 0, refused_topology_ = 0;
  std::size_t count_[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<std::size_t> loose_split_; // split image cells whose neighbours may merge
  Rings_3 rings_;
  std::vector<std::array<std::size_t, 5>> level_counts_;
  int max_level_ = 0;
  std::vector<std::uint32_t> protected_, dilated_; // protect_labels()
  // What a build again may take from the last one: its settings, and per level and block why its
  // merge was refused (0: merged, else 1 + the index of count_: child, protection, ambiguous,
  // samples, tolerance).
  struct Build_settings
  {
    double tolerance = 0;
    std::size_t max_cells = 0;
    double svd_threshold = 0;
    bool balance = false, split_at_qef = false, mesh_background = false;
    bool operator==(const Build_settings& o) const
    {
      return tolerance == o.tolerance && max_cells == o.max_cells && svd_threshold == o.svd_threshold &&
             balance == o.balance && split_at_qef == o.split_at_qef && mesh_background == o.mesh_background;
    }
  };
  Build_settings settings_;
  std::vector<std::vector<std::uint8_t>> why_;
  bool built_again_ = false;
};

// Minimal edges of the grid-edge kind where leaves of several levels meet (algorithm.md
// section 8). A unit segment of the finest lattice is looked at through the four cells around it;
// when one of them is in a coarse leaf, the segment belongs to a minimal edge iff at least three
// distinct leaves are around it, and that edge is the maximal run of segments with the same four
// leaves. It is emitted once, from its first segment. No split piece is ever in such a ring
// (cells near split cells stay at the finest level), so each leaf gives one piece.
template <class Oracle>
class Mixed_level_edges_3
{
public:
  Mixed_level_edges_3(const Octree_3& t, const Adaptive_octree_3<Oracle>& a, const Minimizers_3<Oracle>& m, bool bg)
    : t_(t), a_(a), m_(m), bg_(bg) {}

  // The piece `local` of cell cid, or the piece of its coarse leaf.
  std::uint32_t piece(std::size_t cid, int local) const
  {
    if(a_.level(cid) == 0) return t_.first_piece[cid] + std::uint32_t(local);
    std::size_t C[3];
    t_.cell_coords(cid, C);
    return t_.first_piece[a_.leaf(C[0], C[1], C[2])];
  }

  // True when some cell around the segment from P along a is in a coarse leaf.
  bool is_mixed(const std::size_t P[3], int a) const
  {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    if(P[b] == 0 || P[c] == 0 || P[b] + 1 >= t_.ext_points(b) || P[c] + 1 >= t_.ext_points(c)) return false;
    for(int q = 0; q < 4; ++q) {
      std::size_t C[3] = {P[0], P[1], P[2]};
      C[b] -= ring_db_3[q];
      C[c] -= ring_dc_3[q];
      if(a_.level(t_.cell_index(C[0], C[1], C[2])) > 0) return true;
    }
    return false;
  }

  void walk(const std::size_t P[3], int a, Edge_sink_3& out, const std::vector<std::uint32_t>& gp_vid,
            const std::vector<std::uint32_t>& piece_vid) const
  {
    std::size_t lv[4], len = 0;
    if(!a_.minimal_edge(P, a, lv, len)) return;
    const std::size_t p = t_.point_index(P[0], P[1], P[2]), q = p + len * t_.point_stride(a);
    const std::uint32_t* lab = t_.labels();
    const std::uint32_t lp = lab[p], lq = lab[q];
    const bool mp = is_meshed_label_3(lp, bg_), mq = is_meshed_label_3(lq, bg_);
    if(!mp && !mq) return;
    if((mp && gp_vid[p] == no_vertex_3) || (mq && gp_vid[q] == no_vertex_3))
      throw std::logic_error("labeled_dual_contouring_3: a minimal edge ends at a point that is no leaf corner");
    // One piece per leaf; a split image cell (its own leaf, away from the box: build()) gives the
    // two pieces at the edge.
    typename Adaptive_octree_3<Oracle>::Ring_member mem[8];
    const int k = a_.ring_members(P, a, lv, mem);
    std::uint32_t ring[8];
    for(int i = 0; i < k; ++i)
      ring[i] = piece_vid[t_.first_piece[lv[mem[i].q]] + std::uint32_t(mem[i].local >= 0 ? mem[i].local : 0)];
    for(int i = 0; i < k; ++i)
      if(ring[i] == no_vertex_3) throw std::logic_error("labeled_dual_contouring_3: an unused leaf in a mixed ring");
    std::uint32_t node = no_vertex_3;
    if(lp != lq) {
      node = out.node++;
      if(out.mesh) {
        const Vec_3 x = a_.minimal_edge_node(P, a, len);
        out.mesh->points[node] = Tetrahedral_mesh_3::Point_3(x[0], x[1], x[2]);
      }
    }
    emit_edge_3(out, lp, gp_vid[p], lq, gp_vid[q], ring, k, node, bg_);
  }

private:
  const Octree_3& t_;
  const Adaptive_octree_3<Oracle>& a_;
  const Minimizers_3<Oracle>& m_;
  bool bg_;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
