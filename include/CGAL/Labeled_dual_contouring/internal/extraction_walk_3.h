// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_EXTRACTION_WALK_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_EXTRACTION_WALK_3_H

// Extraction by edges over the z-layers of the hybrid complex (algorithm.md sections 5 and 8).
// The walk of one layer is run twice with the same code: counting (a sink without mesh), then
// writing at the layer's offsets, so that the output order is the layer order whatever the
// schedule.

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/adaptive_octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/extraction_3.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/minimizers_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/internal/vertex_ids_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Nodes, tets and triangles before each layer: layer K writes [x[K], x[K + 1]). Node offsets are
// vertex ids (they start at the first edge node).
struct Layer_offsets_3
{
  std::vector<std::size_t> nodes, tets, tris;
  std::size_t node_base = 0;
};

template <class Oracle>
class Extraction_walk_3
{
public:
  typedef Tetrahedral_mesh_3::Point_3 Point_3;

  Extraction_walk_3(const Octree_3& tree, const Hybrid_complex_3& hyb, const Minimizers_3<Oracle>& mins,
                    const Mixed_level_edges_3<Oracle>& mixed, const Vertex_ids_3& ids, bool adaptive, bool bg)
    : t_(tree), hyb_(hyb), rings_(tree), mins_(mins), mixed_(mixed), ids_(ids), adaptive_(adaptive), bg_(bg),
      split_begin_(tree.ext_cells(2) + 1, 0), pad_diag_begin_(tree.ext_cells(2) + 1, 0)
  {
    const std::size_t ncz = tree.ext_cells(2), layer = tree.ext_cells(0) * tree.ext_cells(1);
    std::size_t i = 0, j = 0;
    for(std::size_t K = 0; K <= ncz; ++K) {
      while(i < ids.split_cells.size() && ids.split_cells[i] < K * layer) ++i;
      while(j < ids.pad_diagonals.size() && ids.pad_diagonals[j].first < K * layer) ++j;
      split_begin_[K] = i;
      pad_diag_begin_[K] = j;
    }
  }

  // Grid edges whose lower point is in layer K, then the internal edges and owned face diagonals
  // of the split cells of layer K, then diagonals owned by pad cells. Writes when out.mesh is set.
  void operator()(std::size_t K, Edge_sink_3& out) const
  {
    const Octree_3& tree = t_;
    const std::uint32_t* lab = tree.labels();
    const std::size_t nex = tree.ext_points(0), ney = tree.ext_points(1);
    // The node of a changing diagonal or internal edge: the midpoint of its ends.
    auto grid_position = [&](std::size_t pid) {
      std::size_t P[3];
      tree.point_coords(pid, P);
      return mins_.point(P[0], P[1], P[2]);
    };
    auto midpoint = [](const Vec_3& x, const Vec_3& y) {
      return Point_3(0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1]), 0.5 * (x[2] + y[2]));
    };
    const std::size_t ncx = tree.ext_cells(0), ncy = tree.ext_cells(1), ncz = tree.ext_cells(2);
    const std::vector<std::uint32_t>& gp_vid = ids_.grid_point;
    Tetrahedral_mesh_3* mesh = out.mesh;
    std::uint32_t ring[8], vring[8];
    auto to_vids = [&](int k) {
      for(int i = 0; i < k; ++i) vring[i] = ids_.piece[ring[i]];
    };
    auto diagonal = [&](const std::size_t C[3], int a, int s2) {
      std::size_t pp, qq, cell[4];
      int local[4];
      const int k = rings_.diagonal_ring_local(C, a, s2, cell, local, pp, qq);
      const std::uint32_t lp = lab[pp], lq = lab[qq];
      if(!meshed(lp) && !meshed(lq)) return;
      // The cell across may be in a coarse leaf (split cells away from the box, section 8).
      for(int i = 0; i < k; ++i)
        ring[i] = adaptive_ ? mixed_.piece(cell[i], local[i]) : tree.first_piece[cell[i]] + std::uint32_t(local[i]);
      to_vids(k);
      std::uint32_t c = no_vertex_3;
      if(lp != lq) {
        c = out.node++;
        if(mesh) mesh->points[c] = midpoint(grid_position(pp), grid_position(qq));
      }
      emit_edge_3(out, lp, gp_vid[pp], lq, gp_vid[qq], vring, k, c, bg_);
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
          if(adaptive_ && mixed_.is_mixed(P, a)) {
            mixed_.walk(P, a, out, gp_vid, ids_.piece);
            continue;
          }
          if(!meshed(lp) && !meshed(lq)) continue;
          const int k = rings_.grid_edge_ring(P, a, ring);
          to_vids(k);
          std::uint32_t c = no_vertex_3;
          if(lp != lq) {
            c = out.node++;
            if(mesh) {
              const Vec_3 x = mins_.edge_node({I, J, K}, a);
              mesh->points[c] = Point_3(x[0], x[1], x[2]);
            }
          }
          emit_edge_3(out, lp, gp_vid[p], lq, gp_vid[q], vring, k, c, bg_);
        }
      }
    if(K >= ncz) return;
    for(std::size_t i = split_begin_[K]; i < split_begin_[K + 1]; ++i) {
      const std::size_t cid = ids_.split_cells[i];
      const std::size_t C[3] = {cid % ncx, (cid / ncx) % ncy, K};
      const std::uint32_t so = tree.split_ordinal[cid];
      const std::uint32_t lc = ids_.centre_label[so], vc = ids_.centre[so];
      const std::size_t cp = tree.point_index(C[0], C[1], C[2]);
      const Vec_3 cx = mins_.cell_centre(C);
      for(int ci = 0; ci < 8; ++ci) {
        const std::size_t q = hyb_.corner_point(cp, ci);
        const std::uint32_t lq = lab[q];
        if(!meshed(lc) && !meshed(lq)) continue;
        const int k = rings_.internal_ring(C, ci, ring);
        to_vids(k);
        std::uint32_t c = no_vertex_3;
        if(lc != lq) {
          c = out.node++;
          if(mesh) mesh->points[c] = midpoint(cx, grid_position(q));
        }
        emit_edge_3(out, lc, vc, lq, gp_vid[q], vring, k, c, bg_);
      }
      for(int a = 0; a < 3; ++a)
        for(int s2 = 0; s2 < 2; ++s2)
          if(owns_face(cid, a, s2)) diagonal(C, a, s2);
    }
    for(std::size_t i = pad_diag_begin_[K]; i < pad_diag_begin_[K + 1]; ++i) {
      const std::size_t cid = ids_.pad_diagonals[i].first;
      const std::size_t C[3] = {cid % ncx, (cid / ncx) % ncy, K};
      diagonal(C, ids_.pad_diagonals[i].second, 1);
    }
  }

  // Count pass: layer offsets; the edge nodes are numbered after the vertices of `ids`.
  template <class Loop>
  Layer_offsets_3 count(const Loop& loop) const
  {
    const std::size_t nez = t_.ext_points(2);
    Layer_offsets_3 o;
    o.nodes.assign(nez + 1, 0);
    o.tets.assign(nez + 1, 0);
    o.tris.assign(nez + 1, 0);
    loop(0, nez, [&](std::size_t K) {
      Edge_sink_3 cnt;
      (*this)(K, cnt);
      o.nodes[K + 1] = cnt.node;
      o.tets[K + 1] = cnt.tet;
      o.tris[K + 1] = cnt.tri;
    });
    for(std::size_t K = 0; K < nez; ++K) {
      o.tets[K + 1] += o.tets[K];
      o.tris[K + 1] += o.tris[K];
      o.nodes[K + 1] += o.nodes[K];
    }
    o.node_base = ids_.count;
    if(o.node_base + o.nodes[nez] >= std::size_t(no_vertex_3))
      throw std::length_error("labeled_dual_contouring_3: too many vertices");
    for(std::size_t K = 0; K <= nez; ++K) o.nodes[K] += o.node_base;
    return o;
  }

  // Write pass, each layer into its range; mesh.points already holds every vertex.
  template <class Loop>
  void extract(const Layer_offsets_3& o, Tetrahedral_mesh_3& mesh, const Loop& loop,
               const parameters::Named_parameters& np) const
  {
    const std::size_t nez = t_.ext_points(2);
    // Allocating the output counts as half the stage: on some machines it is most of it.
    const std::size_t nt = o.tets[nez], nr = o.tris[nez];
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
      out.tet = o.tets[K];
      out.tri = o.tris[K];
      out.node = std::uint32_t(o.nodes[K]);
      (*this)(K, out);
      if(out.node != o.nodes[K + 1] || out.tet != o.tets[K + 1] || out.tri != o.tris[K + 1])
        throw std::logic_error("labeled_dual_contouring_3: count and write passes differ");
      prog.step();
    });
  }

private:
  bool meshed(std::uint32_t l) const { return is_meshed_label_3(l, bg_); }
  bool owns_face(std::size_t cid, int a, int s) const
  {
    return s == 1 || t_.kind[cid - t_.cell_stride(a)] != Octree_3::split_image;
  }

  const Octree_3& t_;
  const Hybrid_complex_3& hyb_;
  const Rings_3 rings_;
  const Minimizers_3<Oracle>& mins_;
  const Mixed_level_edges_3<Oracle>& mixed_;
  const Vertex_ids_3& ids_;
  bool adaptive_, bg_;
  std::vector<std::size_t> split_begin_, pad_diag_begin_;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
