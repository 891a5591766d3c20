// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// 100,000 random legal operations on perturbed meshes, every new tetrahedron checked with exact
// constructions, and the 2D counterpart (label slow).

#include "robust_predicates_3.h"

#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/validate_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/triangle_complex_2.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_2.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;

TEST(SlowRobustPredicates, HundredThousandRandomOperations)
{
  using namespace ldc_robust;
  const auto img = LDC::voronoi_polycrystal_3({14, 12, 10}, 9, 4);
  // Grid-snapped (cell centres) and QEF meshes; the first 50,000 operations also perturb the
  // second run's input.
  for(int qef = 0; qef < 2; ++qef) {
    const LDC::Tetrahedral_mesh_3 m = LDC::labeled_dual_contouring_3(img, LDC::parameters::use_qef(qef == 1));
    LDC::Tetrahedral_mesh_3 out;
    const std::size_t applied = random_operations(m, 50000, 1000 + qef, &out);
    EXPECT_GT(applied, 5000u);
    const auto r = LDC::validate_tetrahedral_mesh_3(out, img);
    EXPECT_EQ(r.count(LDC::Check_3::orientation), 0u);
    EXPECT_EQ(r.count(LDC::Check_3::topology), 0u);
    EXPECT_EQ(r.count(LDC::Check_3::interface), 0u);
    EXPECT_EQ(r.count(LDC::Check_3::face), 0u);
  }
}

namespace {
// The interface segments of a triangle mesh with no background, rebuilt from its triangles: an
// edge of one triangle lies on the rectangle, an edge between two materials a < b is oriented
// with a on its left (the validator's conventions).
void rebuild_interface_segments_2(LDC::Triangle_mesh_2& m)
{
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> at;
  for(std::size_t t = 0; t < m.triangles.size(); ++t)
    for(int k = 0; k < 3; ++k) {
      const std::uint32_t a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
      at[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  m.interface_segments.clear();
  m.segment_materials.clear();
  auto directed = [&](std::size_t t, std::uint32_t a, std::uint32_t b) {
    // The direction of edge ab in t's counterclockwise order (t on its left).
    for(int k = 0; k < 3; ++k)
      if(m.triangles[t][k] == a && m.triangles[t][(k + 1) % 3] == b) return std::array<std::uint32_t, 2>{a, b};
    return std::array<std::uint32_t, 2>{b, a};
  };
  for(const auto& e : at) {
    const auto& ts = e.second;
    if(ts.size() == 1) {
      m.interface_segments.push_back(directed(ts[0], e.first.first, e.first.second));
      m.segment_materials.push_back({m.triangle_materials[ts[0]], LDC::outside_label});
    } else if(m.triangle_materials[ts[0]] != m.triangle_materials[ts[1]]) {
      const std::size_t lo = m.triangle_materials[ts[0]] < m.triangle_materials[ts[1]] ? ts[0] : ts[1];
      const std::size_t hi = lo == ts[0] ? ts[1] : ts[0];
      m.interface_segments.push_back(directed(lo, e.first.first, e.first.second));
      m.segment_materials.push_back({m.triangle_materials[lo], m.triangle_materials[hi]});
    }
  }
}
} // namespace

// The 2D counterpart: 100,000 random operations (the legal ones applied) of the 2D improvement's complex (flips and
// splits inside a material, contractions of material-interior vertices, moves of them onto new
// points of interface or rectangle segments) at random positions, whether they improve anything
// or not, on the grid-snapped and the QEF mesh of a Voronoi image; every triangle an operation
// makes must be counterclockwise by the exact predicate with exact constructions, and the
// result must keep every material's topology.
TEST(SlowRobustPredicates_2, HundredThousandRandomOperations)
{
  using namespace LDC::internal;
  typedef CGAL::Exact_predicates_exact_constructions_kernel EK;
  LDC::Labeled_image_2<std::uint8_t> img(40, 30);
  std::mt19937 rng(7);
  std::vector<std::array<double, 2>> sites(12);
  for(auto& s : sites) s = {double(rng() % 40000) / 1000.0, double(rng() % 30000) / 1000.0};
  for(std::size_t j = 0; j < 30; ++j)
    for(std::size_t i = 0; i < 40; ++i) {
      std::size_t best = 0;
      for(std::size_t k = 1; k < sites.size(); ++k)
        if(std::hypot(i - sites[k][0], j - sites[k][1]) < std::hypot(i - sites[best][0], j - sites[best][1])) best = k;
      img.set_label(i, j, std::uint8_t(1 + best));
    }
  for(int qef = 0; qef < 2; ++qef) {
    const auto np = LDC::parameters::use_qef(qef == 1);
    const LDC::Triangle_mesh_2 m = LDC::labeled_dual_contouring_2(img, np);
    Triangle_complex_2 C(m);
    std::vector<Vertex_stratum_2> strata = compute_vertex_strata_2(C);
    std::uniform_real_distribution<double> unit(0, 1);
    std::size_t applied[4] = {0, 0, 0, 0}, bad = 0;
    auto exact_ccw = [&](std::uint32_t t) {
      const auto& T = C.tris[t];
      auto e = [&](std::uint32_t v) { return EK::Point_2(C.points[v].x(), C.points[v].y()); };
      return CGAL::orientation(e(T[0]), e(T[1]), e(T[2])) == CGAL::LEFT_TURN;
    };
    auto check_star = [&](std::uint32_t v) {
      for(std::uint32_t t : C.star[v]) bad += !exact_ccw(t);
    };
    for(int n = 0; n < 50000; ++n) {
      const std::uint32_t t = std::uint32_t(rng() % C.tris.size());
      if(C.is_dead(t)) continue;
      const int op = int(rng() % 4), i = int(rng() % 3);
      const std::uint32_t v = C.tris[t][i];
      if(op == 0 && C.flippable(t, i) && C.flipped_quality(t, i) >= 0) {
        const std::uint32_t u = C.across[t][i];
        C.flip(t, i);
        bad += !exact_ccw(t) + !exact_ccw(u);
        ++applied[0];
      } else if(op == 1 && C.flippable(t, i)) {
        const auto& a = C.points[C.tris[t][(i + 1) % 3]];
        const auto& b = C.points[C.tris[t][(i + 2) % 3]];
        const double f = unit(rng), g = unit(rng) - 0.5;
        const Triangle_complex_2::Point_2 x(a.x() + f * (b.x() - a.x()) - g * (b.y() - a.y()), a.y() + f * (b.y() - a.y()) + g * (b.x() - a.x()));
        if(C.split_quality(t, i, x) < 0) continue;
        const std::uint32_t w = C.split(t, i, x);
        Vertex_stratum_2 s;
        s.kind = Move_kind_2::free;
        strata.push_back(s);
        check_star(w);
        ++applied[1];
      } else if(op == 2 && strata[v].kind == Move_kind_2::free) {
        const std::uint32_t w = C.tris[t][(i + 1 + rng() % 2) % 3];
        if(C.contraction_quality(v, w) < 0) continue;
        C.contract(v, w);
        strata[v].kind = Move_kind_2::fixed;
        check_star(w);
        ++applied[2];
      } else if(op == 3 && strata[v].kind == Move_kind_2::free) {
        // A triangle of v's star whose edge opposite v is an interface or rectangle segment.
        std::vector<std::pair<std::uint32_t, int>> on;
        for(std::uint32_t o : C.star[v]) {
          const int j = int(std::find(C.tris[o].begin(), C.tris[o].end(), v) - C.tris[o].begin());
          if(!C.flippable(o, j)) on.push_back({o, j});
        }
        if(on.empty()) continue;
        const auto [o, j] = on[rng() % on.size()];
        const auto& a = C.points[C.tris[o][(j + 1) % 3]];
        const auto& b = C.points[C.tris[o][(j + 2) % 3]];
        const double f = 0.05 + 0.9 * unit(rng);
        const Triangle_complex_2::Point_2 x(a.x() + f * (b.x() - a.x()), a.y() + f * (b.y() - a.y()));
        if(C.snap_quality(o, j, x) < 0) continue;
        const std::uint32_t w = C.snap(o, j, x);
        strata[v].kind = Move_kind_2::fixed;
        strata.push_back(Vertex_stratum_2()); // on a segment: never moved or contracted here
        check_star(w);
        ++applied[3];
      }
    }
    EXPECT_EQ(bad, 0u) << qef;
    for(int k = 0; k < 4; ++k) EXPECT_GT(applied[k], 100u) << qef << " op " << k;
    // Every live triangle exactly counterclockwise, and the topology of every material kept.
    LDC::Triangle_mesh_2 out;
    out.points = C.points;
    for(std::uint32_t t = 0; t < C.tris.size(); ++t) {
      if(C.is_dead(t)) continue;
      EXPECT_TRUE(exact_ccw(t)) << t;
      out.triangles.push_back(C.tris[t]);
      out.triangle_materials.push_back(C.material[t]);
    }
    rebuild_interface_segments_2(out);
    const auto r = LDC::validate_triangle_mesh_2(out, img, np);
    EXPECT_EQ(r.mesh_topology, r.reference_topology) << qef;
  }
}
