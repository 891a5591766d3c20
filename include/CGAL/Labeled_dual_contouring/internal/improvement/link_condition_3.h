// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_LINK_CONDITION_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_LINK_CONDITION_3_H

// Whether the contraction of an edge (v, u) onto u keeps the topology of every piece of the mesh's
// stratification that v lies in: each material's closed region, its boundary, each interface
// patch (the faces between two given labels) and the patch's boundary, and the junction curves.
// For each of these subcomplexes K the link condition of Dey, Edelsbrunner, Guha & Nekhayev
// (1999), Lk_K(u) ∩ Lk_K(v) ⊆ Lk_K(uv), and, for one with boundary, the same on the boundary and
// "if u and v are both on the boundary, so is uv" (their condition on K coned from a dummy
// vertex). A contraction meeting it on a manifold piece is a homeomorphism of that piece. That the
// whole complex stays a triangulation is the caller's exact orientation test.
//
// Only the stars of u and v are read; a simplex of a link is a sorted triple of vertex ids,
// unused slots `none`.

#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

class Link_condition_3
{
public:
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;

  /// `star_v`, `star_u`: the cells around v and u; `labels`: the labels of v's cells, sorted.
  bool holds(Vertex_handle v, Vertex_handle u, const std::vector<Cell_handle>& star_v,
             const std::vector<Cell_handle>& star_u, const std::vector<std::uint32_t>& labels)
  {
    m_v = v->info();
    m_u = u->info();
    for(std::uint32_t m : labels)
      if(!material_holds(v, u, star_v, star_u, m)) return false;
    for(std::size_t i = 0; i < labels.size(); ++i)
      for(std::size_t j = i + 1; j < labels.size(); ++j)
        if(!patch_holds(v, u, star_v, star_u, labels[i], labels[j])) return false;
    return junctions_hold(v, u, star_v, star_u);
  }

private:
  typedef std::array<std::uint32_t, 3> Simplex;
  static constexpr std::uint32_t none = Improvement_complex_3::infinite_id - 1;

  static Simplex simplex(std::uint32_t a, std::uint32_t b = none, std::uint32_t c = none)
  {
    Simplex s{a, b, c};
    std::sort(s.begin(), s.end());
    return s;
  }
  // The faces of the simplex `w[0..n)` that do not hold `other`.
  static void add_faces(const std::uint32_t* w, int n, std::uint32_t other, std::vector<Simplex>& out)
  {
    for(int mask = 1; mask < (1 << n); ++mask) {
      std::uint32_t s[3] = {none, none, none};
      int k = 0;
      bool skip = false;
      for(int i = 0; i < n; ++i)
        if(mask & (1 << i)) {
          skip |= w[i] == other;
          s[k++] = w[i];
        }
      if(!skip) out.push_back(simplex(s[0], s[1], s[2]));
    }
  }
  static void normalise(std::vector<Simplex>& s)
  {
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
  }
  // Lk(u) ∩ Lk(v) ⊆ Lk(uv), all three sorted and unique.
  static bool intersection_within(const std::vector<Simplex>& a, const std::vector<Simplex>& b,
                                  const std::vector<Simplex>& ab)
  {
    std::size_t i = 0, j = 0;
    while(i < a.size() && j < b.size()) {
      if(a[i] < b[j]) ++i;
      else if(b[j] < a[i]) ++j;
      else {
        if(!std::binary_search(ab.begin(), ab.end(), a[i])) return false;
        ++i;
        ++j;
      }
    }
    return true;
  }
  // The ids of c's vertices other than the one at index `skip` (and `skip2`, if given).
  static int others(Cell_handle c, int skip, int skip2, std::uint32_t* w)
  {
    int n = 0;
    for(int k = 0; k < 4; ++k)
      if(k != skip && k != skip2) w[n++] = c->vertex(k)->info();
    return n;
  }

  // Material m's closed region and its boundary (the faces of m's cells to another label).
  bool material_holds(Vertex_handle v, Vertex_handle u, const std::vector<Cell_handle>& star_v,
                      const std::vector<Cell_handle>& star_u, std::uint32_t m)
  {
    bool boundary_v = false, boundary_u = false, boundary_uv = false;
    auto link = [&](Vertex_handle x, std::uint32_t other, const std::vector<Cell_handle>& star, std::vector<Simplex>& lk,
                    std::vector<Simplex>& blk, bool& on_boundary) {
      lk.clear();
      blk.clear();
      for(Cell_handle c : star) {
        if(c->info() != m) continue;
        const int ix = c->index(x);
        std::uint32_t w[3];
        add_faces(w, others(c, ix, -1, w), other, lk);
        for(int i = 0; i < 4; ++i) {
          if(i == ix || c->neighbor(i)->info() == m) continue;
          on_boundary = true;
          const int n = others(c, ix, i, w);
          add_faces(w, n, other, blk);
          if(x == v && (w[0] == other || w[1] == other)) boundary_uv = true;
        }
      }
      normalise(lk);
      normalise(blk);
    };
    link(v, m_u, star_v, m_lv, m_blv, boundary_v);
    link(u, m_v, star_u, m_lu, m_blu, boundary_u);
    if(boundary_v && boundary_u && !boundary_uv) return false;
    // The links of the edge: opposite edges of m's cells around it, third vertices of its
    // boundary faces.
    m_luv.clear();
    m_bluv.clear();
    for(Cell_handle c : star_v) {
      if(c->info() != m || !c->has_vertex(u)) continue;
      const int iv = c->index(v), iu = c->index(u);
      std::uint32_t w[2];
      add_faces(w, others(c, iv, iu, w), none, m_luv);
      for(int k = 0; k < 4; ++k)
        if(k != iv && k != iu && c->neighbor(k)->info() != m) {
          // The face opposite k holds u, v and the vertex of the other index.
          for(int l = 0; l < 4; ++l)
            if(l != iv && l != iu && l != k) m_bluv.push_back(simplex(c->vertex(l)->info()));
        }
    }
    normalise(m_luv);
    normalise(m_bluv);
    return intersection_within(m_lv, m_lu, m_luv) && intersection_within(m_blv, m_blu, m_bluv);
  }

  // The interface patch between labels a < b, and its boundary (edges in other than two of its
  // faces).
  bool patch_holds(Vertex_handle v, Vertex_handle u, const std::vector<Cell_handle>& star_v,
                   const std::vector<Cell_handle>& star_u, std::uint32_t a, std::uint32_t b)
  {
    // Per vertex x: the patch faces at x as the pairs of their other vertices.
    auto faces = [&](Vertex_handle x, const std::vector<Cell_handle>& star, std::vector<std::array<std::uint32_t, 2>>& out) {
      out.clear();
      for(Cell_handle c : star) {
        if(c->info() != a) continue;
        const int ix = c->index(x);
        for(int i = 0; i < 4; ++i) {
          if(i == ix || c->neighbor(i)->info() != b) continue;
          std::uint32_t w[2];
          others(c, ix, i, w);
          out.push_back({w[0], w[1]});
        }
      }
    };
    faces(v, star_v, m_fv);
    if(m_fv.empty()) return true; // v is not on this patch
    faces(u, star_u, m_fu);
    // Link, boundary neighbours (edges of x in one or more than two faces), link of uv.
    auto links = [&](const std::vector<std::array<std::uint32_t, 2>>& f, std::uint32_t other, std::vector<Simplex>& lk,
                     std::vector<Simplex>& bnb) {
      lk.clear();
      bnb.clear();
      m_ends.clear();
      for(const auto& e : f) {
        add_faces(e.data(), 2, other, lk);
        m_ends.push_back(e[0]);
        m_ends.push_back(e[1]);
      }
      normalise(lk);
      std::sort(m_ends.begin(), m_ends.end());
      for(std::size_t i = 0; i < m_ends.size();) {
        std::size_t j = i;
        while(j < m_ends.size() && m_ends[j] == m_ends[i]) ++j;
        if(j - i != 2) bnb.push_back(simplex(m_ends[i]));
        i = j;
      }
    };
    links(m_fv, m_u, m_lv, m_blv);
    links(m_fu, m_v, m_lu, m_blu);
    m_luv.clear();
    for(const auto& e : m_fv)
      if(e[0] == m_u || e[1] == m_u) m_luv.push_back(simplex(e[0] == m_u ? e[1] : e[0]));
    normalise(m_luv);
    if(!intersection_within(m_lv, m_lu, m_luv)) return false;
    // The boundary is a set of curves: no common boundary neighbour but each other, and u, v both
    // on it only along a boundary edge uv.
    const bool uv_boundary = std::binary_search(m_blv.begin(), m_blv.end(), simplex(m_u));
    auto strip = [&](std::vector<Simplex>& s, std::uint32_t x) {
      s.erase(std::remove(s.begin(), s.end(), simplex(x)), s.end());
    };
    const bool v_on = !m_blv.empty(), u_on = !m_blu.empty();
    strip(m_blv, m_u);
    strip(m_blu, m_v);
    m_bluv.clear();
    if(!intersection_within(m_blv, m_blu, m_bluv)) return false;
    return !(v_on && u_on && !uv_boundary);
  }

  // The junction curves: edges in more than two interface faces (box faces included).
  bool junctions_hold(Vertex_handle v, Vertex_handle u, const std::vector<Cell_handle>& star_v,
                      const std::vector<Cell_handle>& star_u)
  {
    auto neighbours = [&](Vertex_handle x, const std::vector<Cell_handle>& star, std::vector<std::uint32_t>& out) {
      improvement_interface_edges_3(x, star, m_edge_faces);
      out.clear();
      for(const auto& e : m_edge_faces)
        if(e.second > 2) out.push_back(e.first);
    };
    neighbours(v, star_v, m_jv);
    if(m_jv.empty()) return true;
    neighbours(u, star_u, m_ju);
    const bool uv = std::find(m_jv.begin(), m_jv.end(), m_u) != m_jv.end();
    // On a curve, v moves along it: uv is a curve edge, not the whole curve between two ends.
    if(!uv) return false;
    if(m_jv.size() != 2 && m_ju.size() != 2) return false;
    for(std::uint32_t w : m_jv)
      if(w != m_u && std::find(m_ju.begin(), m_ju.end(), w) != m_ju.end()) return false;
    return true;
  }

  std::uint32_t m_v = 0, m_u = 0;
  std::vector<Simplex> m_lv, m_lu, m_luv, m_blv, m_blu, m_bluv;
  std::vector<std::array<std::uint32_t, 2>> m_fv, m_fu;
  std::vector<std::uint32_t> m_ends, m_jv, m_ju;
  std::map<std::uint32_t, int> m_edge_faces;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_LINK_CONDITION_3_H
