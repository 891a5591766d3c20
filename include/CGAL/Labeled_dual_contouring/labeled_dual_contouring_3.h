// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_3_H
#define CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Memory_limit_error.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/ambiguity_3.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/memory_estimate_3.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/smoothing_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Runs f(i) for i in [b, e), with TBB when asked and available. Callers write only to
// per-index storage, so the result never depends on the schedule.
class Layer_loop_3
{
public:
  explicit Layer_loop_3(bool parallel) : parallel_(parallel) {}
  template <class F>
  void operator()(std::size_t b, std::size_t e, const F& f) const
  {
    if(b >= e) return;
#ifdef CGAL_LINKED_WITH_TBB
    if(parallel_) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(b, e, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for(std::size_t i = r.begin(); i != r.end(); ++i) f(i);
      });
      return;
    }
#endif
    for(std::size_t i = b; i < e; ++i) f(i);
  }

private:
  bool parallel_;
};

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Conforming multi-material tetrahedral mesh of the labelled domain given by `oracle` (a model of
/// `LabeledImageOracle_3`), after Zhang & Qian 2012: dual contouring on the octree of grid points,
/// ambiguous cells split into 12 tetrahedra, interface triangles between materials. The mesh fills
/// the image box (voxel box, half a voxel beyond the outer voxel centres) with planar box faces.
/// Every tetrahedron is positively oriented under exact `CGAL::orientation`.
///
/// Named parameters: `adaptive` (default true: the topology-safe adaptive octree, with
/// `approximation_error` in voxels and `max_cell_size`; false: one cell per voxel),
/// `cell_size` (finest leaf edge in voxels; above 1 small grains can be lost), `mesh_background`,
/// `use_qef`, `svd_threshold`, `parallel`, `progress`, `statistics`,
/// `smoothing_iterations` (optional vertex smoothing, Zhang & Qian section 6; 0 = off),
/// `improve_quality` (run `improve_tetrahedral_mesh_3()` on the result; default off) with its
/// `improvement_rounds`, `improvement_threshold`, `improvement_statistics`,
/// `max_memory` (throws `Memory_limit_error` before the large allocations when the predicted peak
/// exceeds it). Throws `std::invalid_argument` for a grid outside the rule of algorithm.md
/// section 1 ("Coordinates the meshers accept").
template <class Oracle>
Tetrahedral_mesh_3 labeled_dual_contouring_3(const Oracle& oracle,
                                             const parameters::Named_parameters& np = parameters::default_values())
{
  using namespace internal;
  typedef Tetrahedral_mesh_3::Point_3 Point_3;
  Mesh_statistics_3* stats = np.statistics_3_;
  const bool bg = np.mesh_background_;
  const Layer_loop_3 loop(np.parallel_);
  auto now = [] { return std::chrono::steady_clock::now(); };
  auto secs = [](std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  std::vector<std::pair<std::string, double>> times;

  // --- Octree leaves and labels --------------------------------------------------------------
  auto t0 = now();
  Octree_3 tree(oracle, np.cell_size_);
  // Labels, ambiguity and pad splits: three passes over the layers.
  Stage_progress_3 octree_progress(np, "octree", tree.ext_points(2) - 2 + 2 * tree.ext_cells(2));
  const Stepping_loop_3<Layer_loop_3> octree_loop{loop, octree_progress};
  // The octree arrays alone may be too many: refuse before allocating them.
  if(np.max_memory_ != 0) {
    const std::size_t need = octree_bytes_3(tree.number_of_ext_points(), tree.number_of_cells());
    if(need > np.max_memory_) throw Memory_limit_error("labeled_dual_contouring_3", need, np.max_memory_);
  }
  tree.load_labels(oracle, octree_loop);
  const std::size_t ncx = tree.ext_cells(0), ncy = tree.ext_cells(1), ncz = tree.ext_cells(2);
  const std::size_t nex = tree.ext_points(0), ney = tree.ext_points(1), nez = tree.ext_points(2);
  const std::size_t ncell = tree.number_of_cells();
  const Hybrid_complex_3 hyb(tree);

  // --- Ambiguity: which cells are split ------------------------------------------------------
  tree.kind.assign(ncell, Octree_3::single_piece);
  std::vector<std::size_t> face_amb(ncz, 0), body_amb(ncz, 0);
  octree_loop(0, ncz, [&](std::size_t K) {
    if(tree.cell_padded(2, K)) return;
    std::uint32_t c[8];
    for(std::size_t J = 1; J + 1 < ncy; ++J)
      for(std::size_t I = 1; I + 1 < ncx; ++I) {
        hyb.cell_labels(I, J, K, c);
        const Cell_ambiguity a = classify_cell_3(c);
        if(a == Cell_ambiguity::none) continue;
        tree.kind[tree.cell_index(I, J, K)] = Octree_3::split_image;
        if(a == Cell_ambiguity::face) ++face_amb[K]; else ++body_amb[K];
      }
  });
  // A face-pad cell takes two pieces when its image neighbour is split (its face is then split).
  std::vector<std::size_t> pad_split(ncz, 0);
  const std::uint32_t* lab0 = tree.labels();
  octree_loop(0, ncz, [&](std::size_t K) {
    for(std::size_t J = 0; J < ncy; ++J)
      for(std::size_t I = 0; I < ncx; ++I) {
        const std::size_t CC[3] = {I, J, K};
        int npad = 0, pa = -1;
        for(int a = 0; a < 3; ++a)
          if(tree.cell_padded(a, CC[a])) { ++npad; pa = a; }
        if(npad != 1) continue;
        std::size_t N[3] = {I, J, K};
        if(CC[pa] == 0) ++N[pa]; else --N[pa];
        bool split;
        if(tree.cell_padded(pa, N[pa])) {
          // One grid point thick along pa: no image cell behind the face, which is split when it
          // has a diagonal pattern itself (both pad cells see the same face).
          const std::size_t base = tree.point_index(I, J, K) + (CC[pa] == 0 ? tree.point_stride(pa) : 0);
          split = face_has_diagonal_pattern_3(lab0[hyb.face_point(base, pa, 0)], lab0[hyb.face_point(base, pa, 1)],
                                              lab0[hyb.face_point(base, pa, 2)], lab0[hyb.face_point(base, pa, 3)]);
        } else
          split = tree.kind[tree.cell_index(N[0], N[1], N[2])] == Octree_3::split_image;
        if(split) {
          tree.kind[tree.cell_index(I, J, K)] = Octree_3::split_pad;
          ++pad_split[K];
        }
      }
  });
  octree_progress.finish();
  // --- Adaptive octree (algorithm.md section 8): leaves above one cell, one piece each -----------
  const Minimizers_3<Oracle> tree_mins(oracle, tree, np.svd_threshold_);
  Adaptive_octree_3<Oracle> adapt(oracle, tree, tree_mins);
  if(np.adaptive_) {
    const auto& sp = oracle.spacing();
    const double vox = std::min(std::min(double(sp[0]), double(sp[1])), double(sp[2]));
    const std::size_t max_cells = np.max_cell_size_ / tree.cell_size();
    adapt.build(np.approximation_error_ * vox, max_cells, np.svd_threshold_, true,
                np.use_qef_, bg, loop);
  }
  const bool adaptive = adapt.active();
  tree.first_piece.resize(ncell + 1);
  tree.split_ordinal.assign(ncell, no_vertex_3);
  std::size_t npieces = 0, nsplit = 0;
  for(std::size_t c = 0; c < ncell; ++c) {
    if(npieces > std::size_t(no_vertex_3) - 16) throw std::length_error("labeled_dual_contouring_3: too many cells");
    tree.first_piece[c] = std::uint32_t(npieces);
    const std::uint8_t k = tree.kind[c];
    if(adaptive && adapt.level(c) > 0) { npieces += adapt.is_origin(c) ? 1 : 0; continue; }
    npieces += (k == Octree_3::single_piece) ? 1 : (k == Octree_3::split_image ? 12 : 2);
    if(k == Octree_3::split_image) tree.split_ordinal[c] = std::uint32_t(nsplit++);
  }
  tree.first_piece[ncell] = std::uint32_t(npieces);
  auto t1 = now();
  times.emplace_back("octree", secs(t0, t1));

  // --- Vertex ids: grid points, pieces, centres, then edge nodes; each block in layer order ---
  auto meshed = [bg](std::uint32_t l) { return is_meshed_label_3(l, bg); };
  const std::uint32_t* lab = tree.labels();
  std::vector<std::uint32_t> gp_vid(tree.number_of_ext_points(), no_vertex_3);
  std::size_t nv = 0;
  for(std::size_t p = 0; p < gp_vid.size(); ++p)
    if(meshed(lab[p]) && adapt.is_corner(p)) gp_vid[p] = std::uint32_t(nv++);
  const std::size_t n_gp = nv;
  // Pieces: used iff one of their lattice vertices is meshed (then every edge of the piece with
  // that vertex as an end puts it in a tet).
  std::vector<std::uint32_t> piece_vid(npieces, 0);
  std::vector<std::uint32_t> centre_label(nsplit, 0);
  // Pieces, the count pass and the grid points: three passes over the layers.
  Stage_progress_3 ids_progress(np, "vertex ids", ncz + nez + nez - 2 + nez);
  const Stepping_loop_3<Layer_loop_3> ids_loop{loop, ids_progress};
  ids_loop(0, ncz, [&](std::size_t K) {
    std::uint32_t c[8];
    for(std::size_t J = 0; J < ncy; ++J)
      for(std::size_t I = 0; I < ncx; ++I) {
        const std::size_t cid = tree.cell_index(I, J, K);
        const std::uint32_t f = tree.first_piece[cid];
        hyb.cell_labels(I, J, K, c);
        const std::uint8_t kind = tree.kind[cid];
        if(adaptive && adapt.level(cid) > 0) {
          if(f == tree.first_piece[cid + 1]) continue;
          const std::size_t C[3] = {I, J, K};
          std::size_t lo[3], hi[3];
          adapt.extent(C, lo, hi);
          bool any = false;
          for(int i = 0; i < 8; ++i)
            any |= meshed(lab[tree.point_index((i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2])]);
          piece_vid[f] = any;
          continue;
        }
        if(kind == Octree_3::single_piece) {
          bool any = false;
          for(int i = 0; i < 8; ++i) any |= meshed(c[i]);
          piece_vid[f] = any;
          continue;
        }
        const std::size_t cp = tree.point_index(I, J, K);
        if(kind == Octree_3::split_image) {
          const std::uint32_t lc = majority_label_3(c, 8);
          centre_label[tree.split_ordinal[cid]] = lc;
          for(int a = 0; a < 3; ++a)
            for(int s = 0; s < 2; ++s) {
              const std::size_t base = cp + (s ? tree.point_stride(a) : 0);
              const int d = hyb.diagonal_of_face(base, a);
              for(int t = 0; t < 2; ++t) {
                const int* tri = face_triangle_3(d, t);
                bool any = meshed(lc);
                for(int i = 0; i < 3; ++i) any |= meshed(lab[hyb.face_point(base, a, tri[i])]);
                piece_vid[f + 2 * (2 * a + s) + t] = any;
              }
            }
          continue;
        }
        // split_pad
        const std::size_t CC[3] = {I, J, K};
        int pa = 0;
        while(!tree.cell_padded(pa, CC[pa])) ++pa;
        const std::size_t base = cp + (CC[pa] == 0 ? tree.point_stride(pa) : 0);
        const int d = hyb.diagonal_of_face(base, pa);
        for(int t = 0; t < 2; ++t) {
          const int* tri = face_triangle_3(d, t);
          bool any = false;
          for(int i = 0; i < 3; ++i) any |= meshed(lab[hyb.face_point(base, pa, tri[i])]);
          piece_vid[f + t] = any;
        }
      }
  });
  const std::size_t piece_base = nv;
  for(std::size_t i = 0; i < npieces; ++i) piece_vid[i] = piece_vid[i] ? std::uint32_t(nv++) : no_vertex_3;
  const std::size_t n_used_pieces = nv - piece_base;
  std::vector<std::uint32_t> centre_vid(nsplit, no_vertex_3);
  for(std::size_t i = 0; i < nsplit; ++i)
    if(meshed(centre_label[i])) centre_vid[i] = std::uint32_t(nv++);
  std::vector<std::size_t> split_cells;
  split_cells.reserve(nsplit);
  for(std::size_t c = 0; c < ncell; ++c)
    if(tree.kind[c] == Octree_3::split_image) split_cells.push_back(c);
  // Split faces between two pad cells (image one grid point thick): the lower pad cell owns the
  // diagonal. Stored as (cell, axis).
  std::vector<std::pair<std::size_t, int>> pad_diagonals;
  for(std::size_t c = 0; c < ncell; ++c) {
    if(tree.kind[c] != Octree_3::split_pad) continue;
    const std::size_t CC[3] = {c % ncx, (c / ncx) % ncy, c / (ncx * ncy)};
    for(int a = 0; a < 3; ++a)
      if(CC[a] == 0 && tree.grid_points(a) == 1) pad_diagonals.emplace_back(c, a);
  }

  // The walk of one z-layer: grid edges whose lower point is in layer K, then the internal edges
  // and owned face diagonals of the split cells of layer K, then diagonals owned by pad cells.
  // Run twice with the same code: counting (sink without mesh), then writing at the layer's
  // offsets, so that the output order is the layer order whatever the schedule.
  const Rings_3 rings(tree);
  auto owns_face = [&](std::size_t cid, int a, int s) {
    return s == 1 || tree.kind[cid - tree.cell_stride(a)] != Octree_3::split_image;
  };
  std::vector<std::size_t> split_begin(ncz + 1, 0), pad_diag_begin(ncz + 1, 0);
  {
    std::size_t i = 0, j = 0;
    for(std::size_t K = 0; K <= ncz; ++K) {
      while(i < split_cells.size() && split_cells[i] < K * ncx * ncy) ++i;
      while(j < pad_diagonals.size() && pad_diagonals[j].first < K * ncx * ncy) ++j;
      split_begin[K] = i;
      pad_diag_begin[K] = j;
    }
  }
  Tetrahedral_mesh_3 mesh;
  const Minimizers_3<Oracle> mins(oracle, tree, np.svd_threshold_);
  const Mixed_level_edges_3<Oracle> mixed(tree, adapt, mins, bg);
  auto walk_layer = [&](std::size_t K, Edge_sink_3& out) {
    const bool write = (out.mesh != nullptr);
    std::uint32_t ring[8], vring[8];
    auto to_vids = [&](int k) {
      for(int i = 0; i < k; ++i) vring[i] = piece_vid[ring[i]];
    };
    auto diagonal = [&](const std::size_t C[3], int a, int s2) {
      std::size_t pp, qq;
      const int k = rings.diagonal_ring(C, a, s2, ring, pp, qq);
      const std::uint32_t lp = lab[pp], lq = lab[qq];
      if(!meshed(lp) && !meshed(lq)) return;
      to_vids(k);
      std::uint32_t c = no_vertex_3;
      if(lp != lq) {
        c = out.node++;
        if(write) {
          const std::size_t A[3] = {pp % nex, (pp / nex) % ney, pp / (nex * ney)};
          const std::size_t B[3] = {qq % nex, (qq / nex) % ney, qq / (nex * ney)};
          mesh.points[c] = Point_3(0.5 * (tree.coord(0, A[0]) + tree.coord(0, B[0])),
                                   0.5 * (tree.coord(1, A[1]) + tree.coord(1, B[1])),
                                   0.5 * (tree.coord(2, A[2]) + tree.coord(2, B[2])));
        }
      }
      emit_edge_3(out, lp, gp_vid[pp], lq, gp_vid[qq], vring, k, c, bg);
    };
    for(std::size_t J = 0; J < ney; ++J)
      for(std::size_t I = 0; I < nex; ++I) {
        const std::size_t p = tree.point_index(I, J, K);
        const std::size_t P[3] = {I, J, K};
        const std::uint32_t lp = lab[p];
        for(int a = 0; a < 3; ++a) {
          if(P[a] + 1 >= tree.ext_points(a)) continue;
          const std::size_t q = p + tree.point_stride(a);
          const std::uint32_t lq = lab[q];
          // Mixed levels around the edge: the minimal edge starting here, if any (section 8).
          if(adaptive && mixed.is_mixed(P, a)) {
            mixed.walk(P, a, out, gp_vid, piece_vid, mesh);
            continue;
          }
          if(!meshed(lp) && !meshed(lq)) continue;
          const int k = rings.grid_edge_ring(P, a, ring);
          to_vids(k);
          std::uint32_t c = no_vertex_3;
          if(lp != lq) {
            c = out.node++;
            if(write) {
              const Vec_3 x = mins.edge_node({I, J, K}, a);
              mesh.points[c] = Point_3(x[0], x[1], x[2]);
            }
          }
          emit_edge_3(out, lp, gp_vid[p], lq, gp_vid[q], vring, k, c, bg);
        }
      }
    if(K >= ncz) return;
    for(std::size_t i = split_begin[K]; i < split_begin[K + 1]; ++i) {
      const std::size_t cid = split_cells[i];
      const std::size_t C[3] = {cid % ncx, (cid / ncx) % ncy, K};
      const std::uint32_t so = tree.split_ordinal[cid];
      const std::uint32_t lc = centre_label[so], vc = centre_vid[so];
      const std::size_t cp = tree.point_index(C[0], C[1], C[2]);
      const Vec_3 cx = mins.cell_centre(C);
      for(int ci = 0; ci < 8; ++ci) {
        const std::size_t q = hyb.corner_point(cp, ci);
        const std::uint32_t lq = lab[q];
        if(!meshed(lc) && !meshed(lq)) continue;
        const int k = rings.internal_ring(C, ci, ring);
        to_vids(k);
        std::uint32_t c = no_vertex_3;
        if(lc != lq) {
          c = out.node++;
          if(write) {
            const std::size_t Q[3] = {q % nex, (q / nex) % ney, q / (nex * ney)};
            mesh.points[c] = Point_3(0.5 * (cx[0] + tree.coord(0, Q[0])), 0.5 * (cx[1] + tree.coord(1, Q[1])),
                                     0.5 * (cx[2] + tree.coord(2, Q[2])));
          }
        }
        emit_edge_3(out, lc, vc, lq, gp_vid[q], vring, k, c, bg);
      }
      for(int a = 0; a < 3; ++a)
        for(int s2 = 0; s2 < 2; ++s2)
          if(owns_face(cid, a, s2)) diagonal(C, a, s2);
    }
    for(std::size_t i = pad_diag_begin[K]; i < pad_diag_begin[K + 1]; ++i) {
      const std::size_t cid = pad_diagonals[i].first;
      const std::size_t C[3] = {cid % ncx, (cid / ncx) % ncy, K};
      diagonal(C, pad_diagonals[i].second, 1);
    }
  };
  // Count pass: nodes, tets and triangles per layer.
  std::vector<std::size_t> layer_nodes(nez + 1, 0), layer_tets(nez + 1, 0), layer_tris(nez + 1, 0);
  ids_loop(0, nez, [&](std::size_t K) {
    Edge_sink_3 cnt;
    walk_layer(K, cnt);
    layer_nodes[K + 1] = cnt.node;
    layer_tets[K + 1] = cnt.tet;
    layer_tris[K + 1] = cnt.tri;
  });
  for(std::size_t K = 0; K < nez; ++K) {
    layer_tets[K + 1] += layer_tets[K];
    layer_tris[K + 1] += layer_tris[K];
  }
  const std::size_t node_base = nv;
  for(std::size_t K = 0; K < nez; ++K) layer_nodes[K + 1] += layer_nodes[K];
  nv += layer_nodes[nez];
  if(nv >= std::size_t(no_vertex_3)) throw std::length_error("labeled_dual_contouring_3: too many vertices");
  for(std::size_t K = 0; K <= nez; ++K) layer_nodes[K] += node_base;

  // Everything large is still to come (points, tets, repair, smoothing): predict the peak now.
  Memory_counts_3 mc;
  mc.ext_points = tree.number_of_ext_points();
  mc.cells = ncell;
  mc.pieces = npieces;
  mc.split_cells = nsplit;
  mc.pad_diagonals = pad_diagonals.size();
  mc.vertices = nv;
  mc.tetrahedra = layer_tets[nez];
  mc.triangles = layer_tris[nez];
  mc.used_pieces = n_used_pieces;
  mc.smoothing = np.smoothing_iterations_ > 0;
  const std::size_t estimated_peak = estimated_peak_bytes_3(mc);
  if(np.max_memory_ != 0 && estimated_peak > np.max_memory_)
    throw Memory_limit_error("labeled_dual_contouring_3", estimated_peak, np.max_memory_);

  resize_with_progress_3(mesh.points, nv, nez, ids_progress);
  ids_loop(1, nez - 1, [&](std::size_t K) {
    for(std::size_t J = 1; J + 1 < ney; ++J)
      for(std::size_t I = 1; I + 1 < nex; ++I) {
        const std::uint32_t v = gp_vid[tree.point_index(I, J, K)];
        if(v != no_vertex_3) mesh.points[v] = Point_3(tree.coord(0, I), tree.coord(1, J), tree.coord(2, K));
      }
  });
  ids_progress.finish();
  auto t2 = now();
  times.emplace_back("vertex_ids", secs(t1, t2));

  // --- Minimizers ------------------------------------------------------------------------------
  // The repair moves a minimizer in steps from its QEF position towards its safe one:
  // safe + repair_fraction[step] (qef - safe); the last step is the safe position.
  static const double repair_fraction[] = {1.0, 0.8, 0.6, 0.4, 0.2, 0.0};
  const std::uint8_t safe_step = std::uint8_t(sizeof repair_fraction / sizeof repair_fraction[0] - 1);
  // coarse: the piece is a leaf above one cell (its steps are gradual; a finest piece's safe
  // position is at most half a cell away, and jumping there gives the better tets). Recorded by
  // the first placement, which visits every piece anyway.
  std::vector<std::uint8_t> coarse(adaptive ? n_used_pieces : 0, 0);
  auto place_pieces = [&](std::size_t K, bool qef, const std::vector<std::uint8_t>* only,
                          const std::vector<std::uint8_t>* step = nullptr) {
    for(std::size_t J = 0; J < ncy; ++J)
      for(std::size_t I = 0; I < ncx; ++I) {
        const std::size_t cid = tree.cell_index(I, J, K);
        const std::uint32_t f = tree.first_piece[cid], e = tree.first_piece[cid + 1];
        for(std::uint32_t pc = f; pc < e; ++pc) {
          const std::uint32_t v = piece_vid[pc];
          if(v == no_vertex_3) continue;
          if(only && (*only)[v - piece_base] != 1) continue;
          const std::size_t C[3] = {I, J, K};
          const bool is_coarse = adaptive && adapt.level(cid) > 0;
          if(is_coarse && !step) coarse[v - piece_base] = 1;
          auto at = [&](bool q) { return is_coarse ? adapt.coarse_piece(C, q) : mins.piece(I, J, K, int(pc - f), q); };
          Vec_3 x = at(qef);
          if(step && (*step)[v - piece_base] < safe_step) {
            const Vec_3 y = at(true);
            const double fr = repair_fraction[(*step)[v - piece_base]];
            for(int a = 0; a < 3; ++a) x[a] += fr * (y[a] - x[a]);
          }
          mesh.points[v] = Point_3(x[0], x[1], x[2]);
        }
      }
  };
  {
    Stage_progress_3 prog(np, "minimizers", ncz);
    loop(0, ncz, [&](std::size_t K) {
      place_pieces(K, np.use_qef_, nullptr);
      prog.step();
    });
  }
  for(std::size_t i = 0; i < nsplit; ++i)
    if(centre_vid[i] != no_vertex_3) {
      const std::size_t cid = split_cells[i];
      const std::size_t C[3] = {cid % ncx, (cid / ncx) % ncy, cid / (ncx * ncy)};
      const Vec_3 x = mins.cell_centre(C);
      mesh.points[centre_vid[i]] = Point_3(x[0], x[1], x[2]);
    }
  auto t3 = now();
  times.emplace_back("minimizers", secs(t2, t3));

  // --- Extraction by edges, each layer into its own range -------------------------------------
  {
    // Allocating the output counts as half the stage: on some machines it is most of it.
    const std::size_t nt = layer_tets[nez], nr = layer_tris[nez];
    const double bytes = 20.0 * double(nt) + 20.0 * double(nr) + 1;
    auto steps = [&](double b) { return std::size_t(double(nez) * b / bytes) + 1; };
    Stage_progress_3 prog(np, "extraction", nez + steps(16.0 * nt) + steps(4.0 * nt) + steps(12.0 * nr) + steps(8.0 * nr));
    resize_with_progress_3(mesh.tetrahedra, nt, steps(16.0 * nt), prog);
    resize_with_progress_3(mesh.tetrahedron_materials, nt, steps(4.0 * nt), prog);
    resize_with_progress_3(mesh.interface_triangles, nr, steps(12.0 * nr), prog);
    resize_with_progress_3(mesh.triangle_materials, nr, steps(8.0 * nr), prog);
    loop(0, nez, [&](std::size_t K) {
      Edge_sink_3 out;
      out.mesh = &mesh;
      out.tet = layer_tets[K];
      out.tri = layer_tris[K];
      out.node = std::uint32_t(layer_nodes[K]);
      walk_layer(K, out);
      if(out.node != layer_nodes[K + 1] || out.tet != layer_tets[K + 1] || out.tri != layer_tris[K + 1])
        throw std::logic_error("labeled_dual_contouring_3: count and write passes differ");
      prog.step();
    });
  }
  auto t4 = now();
  times.emplace_back("extraction", secs(t3, t4));

  // --- Orientation repair (algorithm.md section 4) --------------------------------------------
  // Only the minimizers (tet slots 2 and 3) move towards their safe positions: those of coarse
  // leaves one step per round, so that they stay as close to their QEF positions as the tets
  // around them allow (jumping straight to the centre of a large leaf cost a grain of
  // quadDomainCube 22% of its volume, 9.5% with the steps), those of finest cells straight there.
  // A tet whose minimizers are both at their safe positions is positive, and every round advances
  // at least one minimizer, so the loop ends.
  // step: how far towards the safe position (0 = QEF, safe_step = safe); moved: in this round.
  std::vector<std::uint8_t> step(n_used_pieces, np.use_qef_ ? 0 : safe_step), moved(n_used_pieces, 0);
  std::size_t n_reset = 0, n_coarse_reset = 0, rounds = 0;
  const std::size_t ntet = mesh.tetrahedra.size();
  const std::size_t nchunks = std::max<std::size_t>(1, std::min<std::size_t>(256, ntet / 4096));
  std::vector<std::vector<std::uint32_t>> bad(nchunks), sliver(nchunks);
  bool first_round = true;
  // The first round looks at every tet and counts as half the stage; each later round only looks
  // at the tets of moved minimizers and counts as half of what is left.
  Stage_progress_3 repair_progress(np, "repair", 2 * nchunks);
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
      if(first_round) repair_progress.step();
    });
    first_round = false;
    std::fill(moved.begin(), moved.end(), std::uint8_t(0));
    std::size_t newly = 0;
    // One step per minimizer and round; the number of minimizers that leave their QEF position.
    auto advance = [&](std::uint32_t v) {
      std::uint8_t& st = step[v - piece_base];
      if(moved[v - piece_base]) return true;
      if(st == safe_step) return false;
      n_reset += (st == 0);
      n_coarse_reset += (st == 0 && !coarse.empty() && coarse[v - piece_base]);
      st = (!coarse.empty() && coarse[v - piece_base]) ? std::uint8_t(st + 1) : safe_step;
      moved[v - piece_base] = 1;
      ++newly;
      return true;
    };
    // A finest minimizer moves first: it is at most half a cell from its safe position, so
    // moving it costs little volume, while a coarse leaf's minimizer moves by up to half the
    // leaf. A coarse one moves only once the finest minimizers of the tet are safe (or are
    // being moved this round, whose effect the next round sees).
    auto fine_pending = [&](std::uint32_t v) {
      const std::size_t i = v - piece_base;
      return (coarse.empty() || !coarse[i]) && (step[i] < safe_step || moved[i]);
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
    ++rounds;
    repair_progress.reach(1.0 - std::pow(0.5, double(rounds)));
    loop(0, ncz, [&](std::size_t K) { place_pieces(K, false, &moved, &step); });
  }
  repair_progress.finish();
  auto t5 = now();
  times.emplace_back("repair", secs(t4, t5));

  // --- Optional smoothing (Zhang & Qian section 6, geometric flow) ----------------------------
  // Only pieces (minimizers) and centres move, each within its hybrid cell (so every element
  // stays local); grid points and edge nodes are fixed, box and triple-line vertices are fixed by
  // the smoother itself.
  if(np.smoothing_iterations_ > 0) {
    std::vector<char> fixed(nv, 1);
    std::vector<std::array<double, 6>> bounds(nv);
    for(std::size_t v = piece_base; v < node_base; ++v) {
      fixed[v] = 0;
      for(int a = 0; a < 3; ++a) {
        const double x = mesh.points[v][a];
        std::size_t lo = 0, hi = tree.ext_points(a) - 1; // largest coord <= x, smallest >= x
        if(!(tree.coord(a, lo) <= x) || !(x <= tree.coord(a, hi))) { fixed[v] = 1; break; }
        std::size_t b = lo, e = hi;
        while(e - b > 1) {
          const std::size_t m = (b + e) / 2;
          if(tree.coord(a, m) <= x) b = m; else e = m;
        }
        lo = b; hi = e;
        if(tree.coord(a, hi) <= x) lo = hi;
        if(x <= tree.coord(a, lo)) hi = lo;
        bounds[v][a] = tree.coord(a, lo);
        bounds[v][a + 3] = tree.coord(a, hi);
      }
    }
    smooth_tetrahedral_mesh_3(mesh, np.smoothing_iterations_, fixed, &bounds);
    times.emplace_back("smoothing", secs(t5, now()));
    t5 = now();
  }

  // --- Optional quality improvement (improve_tetrahedral_mesh_3.h) ---------------------------
  if(np.improve_quality_) {
    mesh = improve_tetrahedral_mesh_3(mesh, np);
    times.emplace_back("improvement", secs(t5, now()));
    t5 = now();
  }

  if(stats) {
    Mesh_statistics_3& s = *stats;
    s = Mesh_statistics_3();
    const auto& dims = oracle.dimensions();
    s.image_dimensions = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
    s.grid_points = {tree.grid_points(0), tree.grid_points(1), tree.grid_points(2)};
    s.cell_size = tree.cell_size();
    s.octree_depth = tree.depth();
    s.image_cells = (ncx - 2 + 0) * (ncy - 2) * (ncz - 2);
    s.pad_cells = ncell - s.image_cells;
    for(std::size_t K = 0; K < ncz; ++K) {
      s.ambiguous_face_cells += face_amb[K];
      s.ambiguous_body_cells += body_amb[K];
      s.split_pad_cells += pad_split[K];
    }
    s.split_cells = nsplit;
    s.pieces = npieces;
    s.coarse_leaves = adapt.coarse_leaves();
    s.max_leaf_level = adapt.max_level();
    if(adaptive) s.adaptive_counts = adapt.counts();
    s.minimizers_reset = n_reset;
    s.coarse_minimizers_reset = n_coarse_reset;
    s.repair_rounds = rounds;
    s.estimated_peak_bytes = estimated_peak;
    s.stage_seconds = times;
    const double ext = secs(t3, t4);
    s.extraction_tets_per_second = ext > 0 ? double(mesh.tetrahedra.size()) / ext : 0;
    // Voxel volume per label present (statistics only: one pass, cached lookups).
    const auto& sp = oracle.spacing();
    const double vv = sp[0] * sp[1] * sp[2];
    // Progress: one step per voxel slice counted, one per chunk of the quality passes.
    Stage_progress_3 prog(np, "statistics", std::size_t(dims[2]) + 2 * quality_chunks_3(mesh.tetrahedra.size()));
    // Counted per slice in parallel, merged in slice order.
    std::vector<std::vector<std::pair<std::uint32_t, std::size_t>>> slice_counts(static_cast<std::size_t>(dims[2]));
    Stepping_loop_3<Layer_loop_3>{loop, prog}(0, std::size_t(dims[2]), [&](std::size_t k) {
      std::unordered_map<std::uint32_t, std::size_t> c;
      std::uint32_t last = outside_label;
      std::size_t* lastc = nullptr;
      for(std::size_t j = 0; j < std::size_t(dims[1]); ++j)
        for(std::size_t i = 0; i < std::size_t(dims[0]); ++i) {
          const std::uint32_t l = std::uint32_t(oracle.label(i, j, k));
          if(l != last || !lastc) { lastc = &c[l]; last = l; }
          ++*lastc;
        }
      slice_counts[k].assign(c.begin(), c.end());
    });
    std::unordered_map<std::uint32_t, std::size_t> counts;
    for(const auto& sc : slice_counts)
      for(const auto& x : sc) counts[x.first] += x.second;
    for(const auto& c : counts) {
      if(!meshed(c.first)) continue;
      Mesh_statistics_3::Material m;
      m.label = c.first;
      m.voxel_volume = double(c.second) * vv;
      s.materials.push_back(m);
    }
    auto t6 = now();
    compute_mesh_quality_3(mesh, s, [&prog] { prog.step(); });
    s.stage_seconds.emplace_back("statistics", secs(t5, now()));
    (void)t6;
  }
  return mesh;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
