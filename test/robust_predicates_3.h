// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDC_TEST_ROBUST_PREDICATES_3_H
#define LDC_TEST_ROBUST_PREDICATES_3_H

// Shared by test_robust_predicates.cpp and slow_robust_predicates.cpp: random legal operations
// on a perturbed mesh, every new tetrahedron checked with exact constructions (EPECK).

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace ldc_robust {

namespace LDC = CGAL::Labeled_dual_contouring;
typedef CGAL::Exact_predicates_exact_constructions_kernel Epeck;

inline std::uint64_t splitmix(std::uint64_t& s)
{
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
inline double uniform(std::uint64_t& s) { return double(splitmix(s) >> 11) * (1.0 / 9007199254740992.0); }

template <class P>
bool epeck_positive(const P& a, const P& b, const P& c, const P& d)
{
  const Epeck::Point_3 A(a.x(), a.y(), a.z()), B(b.x(), b.y(), b.z()), C(c.x(), c.y(), c.z()), D(d.x(), d.y(), d.z());
  return CGAL::orientation(A, B, C, D) == CGAL::POSITIVE;
}

inline std::size_t count_not_positive_epeck(const LDC::Tetrahedral_mesh_3& m)
{
  std::size_t bad = 0;
  for(const auto& T : m.tetrahedra) bad += !epeck_positive(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
  return bad;
}

/// `operations` random operations (2-3 flips, edge removals incl. 3-2, vertex moves to random
/// nearby points), each applied only if legal under the exact predicate, with no quality
/// condition; the cells each one creates are checked with EPECK. Returns the number applied.
inline std::size_t random_operations(const LDC::Tetrahedral_mesh_3& mesh, std::size_t operations, std::uint64_t seed,
                                     LDC::Tetrahedral_mesh_3* result = nullptr)
{
  using namespace LDC::internal;
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  Improvement_complex_3 C;
  build_improvement_complex_3(mesh, C);
  Improvement_reference_3 R;
  R.build(improvement_complex_to_mesh_3(C));
  auto strata = compute_vertex_strata_3(C, improvement_box_3(C));
  Cell_flipper_3 flipper(C);
  Vertex_smoother_3 smoother(C, strata, R);
  Edge_collapser_3 collapser(C, strata);
  std::size_t applied = 0, bad = 0;
  std::vector<Cell_handle> star;
  for(std::size_t op = 0; op < operations; ++op) {
    // A random finite cell around a random vertex still there (contractions remove some).
    const auto vh = C.vertices[splitmix(seed) % C.vertices.size()];
    if(vh == Improvement_complex_3::Vertex_handle()) continue;
    star.clear();
    C.tds.incident_cells(vh, std::back_inserter(star));
    std::vector<Cell_handle> finite;
    for(Cell_handle s : star)
      if(!C.is_infinite(s)) finite.push_back(s);
    if(finite.empty()) continue;
    Cell_handle c = finite[splitmix(seed) % finite.size()];
    const int kind = int(splitmix(seed) % 4);
    Cell_flipper_3::Candidate cand;
    bool ok = false;
    if(kind == 3) {
      // A contraction of an edge of c, legal or not, without regard to quality (rarely: each
      // removes a vertex).
      if(splitmix(seed) % 8 != 0) continue;
      const int i = int(splitmix(seed) % 4), j = (i + 1 + int(splitmix(seed) % 3)) % 4;
      const auto v = c->vertex(i), u = c->vertex(j);
      double q;
      if(!collapser.evaluate(v, u, q, false)) continue;
      collapser.contract(v, u);
      ++applied;
      for(Cell_handle s : collapser.last_cells())
        if(!C.is_infinite(s))
          bad += !epeck_positive(s->vertex(0)->point(), s->vertex(1)->point(), s->vertex(2)->point(), s->vertex(3)->point());
      continue;
    }
    if(kind == 0) ok = flipper.evaluate_face(c, int(splitmix(seed) % 4), cand, false);
    else if(kind == 1) {
      const int i = int(splitmix(seed) % 4), j = (i + 1 + int(splitmix(seed) % 3)) % 4;
      ok = flipper.evaluate_edge(c, i, j, cand, false);
    } else {
      // Interior vertices only: box and interface vertices have their own strata.
      const std::uint32_t v = c->vertex(int(splitmix(seed) % 4))->info();
      if(strata[v].kind != Move_kind_3::free) continue;
      const auto p = C.vertices[v]->point();
      const double r = 0.3 * std::pow(2.0, -double(splitmix(seed) % 40));
      const Improvement_kernel::Point_3 q(p.x() + r * (2 * uniform(seed) - 1), p.y() + r * (2 * uniform(seed) - 1), p.z() + r * (2 * uniform(seed) - 1));
      if(smoother.try_move(v, q)) {
        ++applied;
        star.clear();
        C.tds.incident_cells(C.vertices[v], std::back_inserter(star));
        for(Cell_handle s : star)
          if(!C.is_infinite(s))
            bad += !epeck_positive(s->vertex(0)->point(), s->vertex(1)->point(), s->vertex(2)->point(), s->vertex(3)->point());
      }
      continue;
    }
    if(!ok) continue;
    for(const auto& t : cand.tets) bad += !epeck_positive(t[0]->point(), t[1]->point(), t[2]->point(), t[3]->point());
    flipper.apply(c, cand);
    ++applied;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_TRUE(C.tds.is_valid(false)) << "TDS not valid";
  const LDC::Tetrahedral_mesh_3 out = improvement_complex_to_mesh_3(C);
  EXPECT_EQ(count_not_positive_epeck(out), 0u);
  // Contractions of interface vertices remove the interface faces around their edge; nothing
  // else changes the interfaces.
  EXPECT_EQ(out.interface_triangles.size() + collapser.interface_faces_removed, R.triangles.size());
  if(result) *result = out;
  return applied;
}

} // namespace ldc_robust

#endif
