// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Quality improvement (improve_tetrahedral_mesh_3) and its robustness: the TDS round trip, the
// vertex strata, what the improvement must keep, and operations fed configurations on which the
// double-precision orientation gives the wrong sign.

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/task_arena.h>
#endif
#include "robust_predicates_3.h"

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <variant>
#include <vector>

namespace {

namespace LDC = CGAL::Labeled_dual_contouring;
namespace params = LDC::parameters;
using Mesh = LDC::Tetrahedral_mesh_3;
using Point_3 = Mesh::Point_3;
using namespace ldc_robust;

// The mesher-neutral validator (its default), nothing in it skipped.
template <class Oracle>
std::size_t neutral_failures(const Mesh& m, const Oracle& o, bool background = false)
{
  const auto r = LDC::validate_tetrahedral_mesh_3(m, o, params::mesh_background(background));
  if(!r.ok()) ADD_FAILURE() << r.text();
  return r.number_of_failures();
}

std::set<std::array<std::uint32_t, 5>> tet_set(const Mesh& m)
{
  std::set<std::array<std::uint32_t, 5>> s;
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    s.insert({T[0], T[1], T[2], T[3], m.tetrahedron_materials[t]});
  }
  return s;
}

// Oriented triangles, rotated to start at the smallest index, with their pair.
std::multiset<std::array<std::uint32_t, 5>> triangle_set(const Mesh& m)
{
  std::multiset<std::array<std::uint32_t, 5>> s;
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    auto v = m.interface_triangles[f];
    while(v[0] > v[1] || v[0] > v[2]) std::rotate(v.begin(), v.begin() + 1, v.end());
    s.insert({v[0], v[1], v[2], m.triangle_materials[f][0], m.triangle_materials[f][1]});
  }
  return s;
}

// The same with each interface vertex numbered by its rank among the interface vertices: equal for
// two meshes whose interfaces are the same but whose other vertices differ (a contraction removes
// material-interior vertices and the output is renumbered, in the order of the vertices left).
std::multiset<std::array<std::uint32_t, 5>> ranked_triangle_set(const Mesh& m)
{
  std::set<std::uint32_t> used;
  for(const auto& t : m.interface_triangles) used.insert(t.begin(), t.end());
  std::map<std::uint32_t, std::uint32_t> rank;
  for(std::uint32_t v : used) rank.emplace(v, std::uint32_t(rank.size()));
  Mesh r = m;
  for(auto& t : r.interface_triangles)
    for(auto& v : t) v = rank.at(v);
  return triangle_set(r);
}

// How many vertices lie exactly on each box plane (coordinate d at lo or hi), and whether every
// boundary face (a face of one tetrahedron) lies in one of those planes.
std::array<std::size_t, 6> box_plane_vertices(const Mesh& m, double lo, double hi, bool& faces_planar)
{
  std::array<std::size_t, 6> n{};
  std::set<std::uint32_t> used;
  for(const auto& T : m.tetrahedra) used.insert(T.begin(), T.end());
  for(std::uint32_t v : used)
    for(int d = 0; d < 3; ++d) {
      n[2 * d] += m.points[v][d] == lo;
      n[2 * d + 1] += m.points[v][d] == hi;
    }
  std::map<std::array<std::uint32_t, 3>, int> faces;
  for(const auto& T : m.tetrahedra)
    for(int i = 0; i < 4; ++i) {
      std::array<std::uint32_t, 3> f;
      for(int k = 0, j = 0; k < 4; ++k)
        if(k != i) f[j++] = T[k];
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  faces_planar = true;
  for(const auto& f : faces) {
    if(f.second != 1) continue;
    bool in_a_plane = false;
    for(int d = 0; d < 3; ++d)
      for(double plane : {lo, hi}) {
        bool all = true;
        for(std::uint32_t v : f.first) all &= m.points[v][d] == plane;
        in_a_plane |= all;
      }
    faces_planar &= in_a_plane;
  }
  return n;
}

double worst_min_dihedral(const Mesh& m, double* worst_max = nullptr)
{
  double w = 180, x = 0;
  for(const auto& T : m.tetrahedra) {
    const auto q = LDC::tetrahedron_quality(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
    w = std::min(w, q.min_dihedral);
    x = std::max(x, q.max_dihedral);
  }
  if(worst_max) *worst_max = x;
  return w;
}

std::map<std::uint32_t, double> volumes(const Mesh& m)
{
  std::map<std::uint32_t, double> v;
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    v[m.tetrahedron_materials[t]] += CGAL::volume(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
  }
  return v;
}

auto ball_oracle(std::size_t n = 11, double h = 1)
{
  auto ball = [](const CGAL::Epick::Point_3& p) -> std::uint32_t {
    const double r2 = p.x() * p.x() + p.y() * p.y() + p.z() * p.z();
    return r2 < 1.5 * 1.5 ? 2 : (r2 < 3.3 * 3.3 ? 1 : 0);
  };
  return LDC::make_implicit_labeling_oracle_3(ball, {n, n, n}, {h, h, h}, {-5, -5, -5});
}

// The naive double determinant: what an orientation test without exact arithmetic computes.
double naive_orientation(const Point_3& p, const Point_3& q, const Point_3& r, const Point_3& s)
{
  const double ax = q.x() - p.x(), ay = q.y() - p.y(), az = q.z() - p.z();
  const double bx = r.x() - p.x(), by = r.y() - p.y(), bz = r.z() - p.z();
  const double cx = s.x() - p.x(), cy = s.y() - p.y(), cz = s.z() - p.z();
  return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

} // namespace

TEST(Improvement, ComplexRoundTripKeepsTetsAndInterfaces)
{
  using namespace LDC::internal;
  const Mesh a = LDC::labeled_dual_contouring_3(LDC::voronoi_polycrystal_3({10, 10, 10}, 6, 2));
  const Mesh b = LDC::labeled_dual_contouring_3(ball_oracle()); // background 0 around a ball
  for(const Mesh* m : {&a, &b}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(*m, C);
    EXPECT_TRUE(C.tds.is_valid(false)) << "TDS not valid";
    const Mesh back = improvement_complex_to_mesh_3(C);
    EXPECT_EQ(back.points, m->points);
    EXPECT_EQ(tet_set(back), tet_set(*m));
    EXPECT_EQ(triangle_set(back), triangle_set(*m));
    // Canonical order: by sorted vertices, whatever the order of the complex's cells.
    std::vector<std::array<std::uint32_t, 4>> keys;
    for(auto T : back.tetrahedra) {
      std::sort(T.begin(), T.end());
      keys.push_back(T);
    }
    EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
    EXPECT_EQ(std::adjacent_find(keys.begin(), keys.end()), keys.end());
  }
}

// The complex's own star walk replaces the TDS's incident_cells, is_edge and is_cell in the
// operations: same cells in the same order (the operations' results depend on it), every
// walk's marks cleared, on a polycrystal (infinite cells on the box) and a ball in background,
// whose stars include cells around the infinite vertex.
TEST(Improvement, StarWalkIsTheTdsIncidentCells)
{
  using namespace LDC::internal;
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  const Mesh a = LDC::labeled_dual_contouring_3(LDC::voronoi_polycrystal_3({10, 10, 10}, 6, 2));
  const Mesh b = LDC::labeled_dual_contouring_3(ball_oracle());
  for(const Mesh* m : {&a, &b}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(*m, C);
    std::size_t edges = 0, cells = 0;
    for(std::size_t v = 0; v < C.vertices.size(); ++v) {
      const Vertex_handle u = C.vertices[v];
      std::vector<Cell_handle> ours(1, Cell_handle()), theirs;
      C.star(u, ours); // appends, as a back_inserter would
      C.tds.incident_cells(u, std::back_inserter(theirs));
      ASSERT_EQ(ours.size(), theirs.size() + 1) << "vertex " << v;
      EXPECT_TRUE(std::equal(theirs.begin(), theirs.end(), ours.begin() + 1)) << "vertex " << v;
      // Every neighbour found through the star, by both searches: the same cell and indices.
      for(std::size_t k = 1; k < ours.size(); k += 3) {
        const Cell_handle x = ours[k];
        for(int j = 0; j < 4; ++j) {
          const Vertex_handle w = x->vertex(j);
          if(w == u) continue;
          Cell_handle c1, c2;
          int i1 = -1, j1 = -1, i2 = -1, j2 = -1;
          ASSERT_TRUE(C.is_edge(u, w, c1, i1, j1));
          ASSERT_TRUE(C.tds.is_edge(u, w, c2, i2, j2));
          EXPECT_TRUE(c1 == c2 && i1 == i2 && j1 == j2);
          ++edges;
        }
        int i[4], k2[4];
        Cell_handle c1, c2;
        const int iu = x->index(u);
        Vertex_handle o[3];
        for(int j = 0, n = 0; j < 4; ++j)
          if(j != iu) o[n++] = x->vertex(j);
        ASSERT_TRUE(C.is_cell(u, o[0], o[1], o[2], c1, i[0], i[1], i[2], i[3]));
        ASSERT_TRUE(C.tds.is_cell(u, o[0], o[1], o[2], c2, k2[0], k2[1], k2[2], k2[3]));
        EXPECT_TRUE(c1 == x && c2 == x);
        EXPECT_TRUE(std::equal(i, i + 4, k2));
        ++cells;
      }
      // Not an edge: the vertex itself, and a vertex of another region of the mesh.
      EXPECT_FALSE(C.is_edge(u, u));
      const Vertex_handle far = C.vertices[(v + C.vertices.size() / 2) % C.vertices.size()];
      EXPECT_EQ(C.is_edge(u, far), C.tds.is_edge(u, far));
    }
    EXPECT_GT(edges, 1000u);
    EXPECT_GT(cells, 100u);
    // No mark left behind: CGAL's own walk, which needs clear marks, still agrees.
    for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) ASSERT_TRUE(it->tds_data().is_clear());
    EXPECT_TRUE(C.tds.is_valid(false));
  }
}

// The quality cached in each cell must be the measure of its tetrahedron as it is now: after
// vertex moves (and moves back), flips that replace cells' vertices, and a switch of the
// measure. Compared bit for bit with the measure computed from the points.
TEST(Improvement, CachedQualityIsTheMeasureOfTheTetrahedronAsItIsNow)
{
  using namespace LDC::internal;
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  const Mesh m = LDC::labeled_dual_contouring_3(LDC::voronoi_polycrystal_3({12, 12, 12}, 8, 3));
  Improvement_complex_3 C;
  build_improvement_complex_3(m, C);
  std::size_t cached = 0;
  auto check = [&](const char* when) {
    std::size_t finite = 0, wrong = 0;
    for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) {
      if(C.is_infinite(it)) continue;
      ++finite;
      const bool had = it->cached_for != 0;
      const double q = C.quality(it);
      const double direct =
          C.measure(it->vertex(0)->point(), it->vertex(1)->point(), it->vertex(2)->point(), it->vertex(3)->point());
      wrong += std::memcmp(&q, &direct, sizeof q) != 0;
      cached += had;
    }
    EXPECT_EQ(wrong, 0u) << when;
    return finite;
  };
  EXPECT_GT(check("first"), 1000u);
  cached = 0;
  check("again");
  EXPECT_GT(cached, 1000u); // the second pass reads the cache
  // Every 5th vertex moved a little, then the measure again; then moved back.
  std::vector<Point_3> old(C.vertices.size());
  for(std::size_t v = 0; v < C.vertices.size(); v += 5) {
    old[v] = C.vertices[v]->point();
    C.vertices[v]->set_point(Point_3(old[v].x() + 0.013, old[v].y() - 0.007, old[v].z() + 0.011));
  }
  check("moved");
  for(std::size_t v = 0; v < C.vertices.size(); v += 5) C.vertices[v]->set_point(old[v]);
  check("moved back");
  C.measure.edge_ratio = true;
  check("edge ratio in the measure");
  C.measure.edge_ratio = false;
  check("edge ratio out again");
  // Flips around the worst cells (the TDS reuses cells and replaces their vertices).
  std::vector<std::array<Improvement_complex_3::Vertex_handle, 4>> worst;
  std::vector<std::pair<double, std::size_t>> order;
  std::vector<Cell_handle> cells;
  for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it)
    if(!C.is_infinite(it)) {
      order.push_back({C.quality(it), cells.size()});
      cells.push_back(it);
    }
  std::sort(order.begin(), order.end());
  for(std::size_t k = 0; k < 300 && k < order.size(); ++k) {
    const Cell_handle c = cells[order[k].second];
    worst.push_back({c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)});
  }
  Cell_flipper_3 flipper(C);
  std::size_t flips = 0;
  for(const auto& w : worst) {
    Cell_handle c;
    int i0, i1, i2, i3;
    if(C.is_cell(w[0], w[1], w[2], w[3], c, i0, i1, i2, i3) && flipper.improve(c)) ++flips;
  }
  EXPECT_GT(flips, 10u);
  check("flipped");
  EXPECT_TRUE(C.tds.is_valid(false));
}

// The regular tetrahedron perturbed by up to `jitter` per coordinate, z scaled by `stretch`.
template <class Rng>
std::array<Point_3, 4> perturbed_regular_tetrahedron(Rng& rng, double jitter, double stretch = 1)
{
  static const Point_3 regular[4] = {Point_3(1, 1, 1), Point_3(1, -1, -1), Point_3(-1, 1, -1), Point_3(-1, -1, 1)};
  std::uniform_real_distribution<double> u(-1, 1);
  std::array<Point_3, 4> p;
  for(int i = 0; i < 4; ++i)
    p[i] = Point_3(regular[i].x() + jitter * u(rng), regular[i].y() + jitter * u(rng), stretch * (regular[i].z() + jitter * u(rng)));
  return p;
}

// The smoother rejects most trial positions from cosines alone; that must never reject a
// tetrahedron whose quality is above the floor, and must reject those clearly below it whose
// quality is their angles.
TEST(Improvement, QualityFloorRejectsExactlyWhatTheQualityRejects)
{
  using namespace LDC::internal;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::size_t rejected = 0, tested = 0, by_angle = 0;
  for(int n = 0; n < 20000; ++n) {
    // Random tetrahedra, every fourth one flattened towards its base (slivers and caps).
    Point_3 p[4];
    for(auto& x : p) x = Point_3(u(rng), u(rng), u(rng));
    if(n % 4 == 0) p[3] = Point_3(p[3].x(), p[3].y(), 0.01 * p[3].z());
    if(CGAL::orientation(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) std::swap(p[2], p[3]);
    const double q = improvement_quality_3(p[0], p[1], p[2], p[3]);
    if(!(q > 0.2)) continue;
    double cmin, cmax;
    ASSERT_TRUE(improvement_dihedral_cosines_3(p[0], p[1], p[2], p[3], cmin, cmax));
    const double angle = improvement_quality_from_cosines_3(cmin, cmax);
    ++tested;
    by_angle += q == angle;
    for(double d : {-1e-3, -1e-6, -1e-9, 1e-9, 1e-6, 1e-3}) {
      const double floor = q + d;
      const bool reject = Improvement_quality_floor_3(floor).certainly_at_most(p[0], p[1], p[2], p[3]);
      if(q > floor) EXPECT_FALSE(reject) << "quality " << q << " floor " << floor;
      // The cosines see the angles only: a tetrahedron scored by its shape may pass them.
      if(q < floor - 1e-6 && q == angle) EXPECT_TRUE(reject) << "quality " << q << " floor " << floor;
      rejected += reject;
    }
  }
  EXPECT_GT(tested, 10000u);
  EXPECT_GT(by_angle, 5000u);
  EXPECT_GE(rejected, 2 * by_angle); // the floors 1e-6 and 1e-3 above
  // Inverted: always at most any floor.
  EXPECT_TRUE(Improvement_quality_floor_3(5).certainly_at_most(Point_3(0, 0, 0), Point_3(0, 1, 0), Point_3(1, 0, 0), Point_3(0, 0, 1)));
}

// The smoother scores a trial position from the star's extreme dihedral cosines, its smallest
// Joe-Liu parameter and its smallest ratio of shortest to longest edge (two acos per trial, not
// two per tetrahedron); that must give the bits of the worst of the tetrahedra's own qualities,
// with and without the edge ratio in the measure, on stars whose worst is an angle and on stars
// of good angles whose worst is a shape.
TEST(Improvement, StarQualityIsTheWorstOfItsTetrahedra)
{
  using namespace LDC::internal;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::size_t by_shape = 0, by_angle = 0, by_edges = 0;
  for(int n = 0; n < 4000; ++n) {
    const bool edge_ratio = n % 4 >= 2;
    // Perturbed regular tetrahedra (good angles, Joe-Liu 0.3 to 1), with some stretched into
    // needles, and every third star holding a random one.
    const double jitter = 0.05 + 0.3 * (n % 5) / 4.0;
    double worst = std::numeric_limits<double>::infinity(), cmin_all = 1, cmax_all = -1, jl = worst, sl = 1;
    const int k = 2 + n % 12;
    for(int t = 0; t < k; ++t) {
      std::array<Point_3, 4> p = perturbed_regular_tetrahedron(rng, jitter);
      if(t == 0 && n % 2) p[0] = Point_3(p[0].x() * 1.8, p[0].y() * 1.8, p[0].z() * 1.8);
      if(t == 1 && n % 3 == 0) p[3] = Point_3(u(rng), u(rng), u(rng));
      // Good angles (24 to 101 degrees) and edge ratio 3.1, where the edge ratio's term is below
      // the Joe-Liu parameter's (21.8 against 22.1).
      if(t == 2 && n % 2) {
        const Point_3 w[4] = {Point_3(2.3316, 0.0731233, 0.86509), Point_3(3.19155, 0.522287, 0.187379),
                              Point_3(1.64926, 0.540305, 0.13928), Point_3(2.96169, 0.847022, 0.475153)};
        for(int i = 0; i < 4; ++i) p[i] = Point_3(w[i].x() + 0.01 * u(rng), w[i].y() + 0.01 * u(rng), w[i].z() + 0.01 * u(rng));
      }
      if(CGAL::orientation(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) std::swap(p[2], p[3]);
      double cmin, cmax;
      ASSERT_TRUE(improvement_dihedral_cosines_3(p[0], p[1], p[2], p[3], cmin, cmax));
      cmin_all = std::min(cmin_all, cmin);
      cmax_all = std::max(cmax_all, cmax);
      double j, s;
      improvement_shape_parts_3(p[0], p[1], p[2], p[3], j, s);
      EXPECT_EQ(j, LDC::tetrahedron_joe_liu(p[0], p[1], p[2], p[3]));
      EXPECT_NEAR(s, 1 / LDC::tetrahedron_quality(p[0], p[1], p[2], p[3]).edge_ratio, 1e-12);
      jl = std::min(jl, j);
      sl = std::min(sl, s);
      worst = std::min(worst, improvement_quality_3(p[0], p[1], p[2], p[3], edge_ratio));
    }
    const double d = improvement_quality_from_cosines_3(cmin_all, cmax_all);
    EXPECT_EQ(improvement_quality_from_parts_3(d, jl, sl, edge_ratio), worst) << "star " << n;
    (d < worst + 1e-12 ? by_angle : by_shape) += 1;
    by_edges += edge_ratio && improvement_quality_from_parts_3(d, jl) > worst + 1e-12;
  }
  EXPECT_GT(by_shape, 500u);
  EXPECT_GT(by_angle, 500u);
  EXPECT_GT(by_edges, 100u);
}

// Above the 15 degree floor a tetrahedron scores its shape: a needle of good angles is below a
// regular tetrahedron, and no shape brings a tetrahedron of good angles under the floor.
TEST(Improvement, NeedlesOfGoodAnglesScoreBelowRegularTetrahedra)
{
  using namespace LDC::internal;
  const Point_3 a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(0.75), 0), top(0.5, std::sqrt(0.75) / 3, std::sqrt(2.0 / 3));
  const double regular = improvement_quality_3(a, b, c, top);
  EXPECT_NEAR(regular, improvement_shape_floor + improvement_joe_liu_weight, 1e-9); // Joe-Liu 1
  // A cap of a 20-degree min dihedral: its quality is its angle, as before.
  for(double h : {0.05, 0.1, 0.2}) {
    const Point_3 low(0.5, std::sqrt(0.75) / 3, h);
    const double q = improvement_quality_3(a, b, c, low);
    const auto tq = LDC::tetrahedron_quality(a, b, c, low);
    if(std::min(tq.min_dihedral, 0.6 * (180 - tq.max_dihedral)) < improvement_shape_floor)
      EXPECT_NEAR(q, std::min(tq.min_dihedral, 0.6 * (180 - tq.max_dihedral)), 1e-6) << h;
    else
      EXPECT_GE(q, improvement_shape_floor) << h;
  }
  // Stretched along one axis: angles still above 15, Joe-Liu falling, quality falling with it.
  double previous = regular;
  for(double s : {1.5, 2.0, 3.0}) {
    const Point_3 tall(0.5, std::sqrt(0.75) / 3, s * std::sqrt(2.0 / 3));
    const auto tq = LDC::tetrahedron_quality(a, b, c, tall);
    ASSERT_GE(std::min(tq.min_dihedral, 0.6 * (180 - tq.max_dihedral)), improvement_shape_floor) << s;
    const double q = improvement_quality_3(a, b, c, tall);
    EXPECT_LT(q, previous) << s;
    EXPECT_GE(q, improvement_shape_floor) << s;
    previous = q;
  }
}

// Above the shape floor the measure skips the Joe-Liu cube root where a test on cubes shows the
// Joe-Liu term above the dihedral measure; the quality must be the full computation's, bit for
// bit, also where the two terms are within rounding of each other.
TEST(Improvement, JoeLiuShortcutGivesTheFullQuality)
{
  using namespace LDC::internal;
  std::mt19937 rng(23);
  std::size_t skipped = 0, computed = 0, close = 0;
  for(int n = 0; n < 200000; ++n) {
    const double jitter = 0.02 + 0.5 * (n % 7) / 6.0, stretch = 1 + 2.5 * (n % 11) / 10.0;
    std::array<Point_3, 4> p = perturbed_regular_tetrahedron(rng, jitter, stretch);
    if(CGAL::orientation(p[0], p[1], p[2], p[3]) != CGAL::POSITIVE) std::swap(p[2], p[3]);
    double cmin, cmax;
    if(!improvement_dihedral_cosines_3(p[0], p[1], p[2], p[3], cmin, cmax)) continue;
    const double d = improvement_quality_from_cosines_3(cmin, cmax);
    if(d < improvement_shape_floor) continue;
    for(bool edge_ratio : {false, true}) {
      double j, s;
      improvement_shape_parts_3(p[0], p[1], p[2], p[3], j, s, edge_ratio); // no d: no shortcut
      EXPECT_EQ(improvement_quality_3(p[0], p[1], p[2], p[3], edge_ratio), improvement_quality_from_parts_3(d, j, s, edge_ratio));
      const Q_3 v[4] = {{p[0].x(), p[0].y(), p[0].z()}, {p[1].x(), p[1].y(), p[1].z()}, {p[2].x(), p[2].y(), p[2].z()},
                        {p[3].x(), p[3].y(), p[3].z()}};
      const Tet_lengths_3 lengths(v);
      const bool above = improvement_joe_liu_above_3(lengths, d);
      (above ? skipped : computed) += 1;
      // At dihedral measures around the Joe-Liu term (where the two nearly tie): what the
      // shortcut claims holds, and it is refused only within its margin.
      const double term = improvement_shape_floor + improvement_joe_liu_weight * j;
      for(double r : {-1e-3, -1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6}) {
        const double dr = term * (1 + r);
        if(dr < improvement_shape_floor) continue;
        const bool a = improvement_joe_liu_above_3(lengths, dr);
        if(a) EXPECT_GT(term, dr) << "relative offset " << r;
        if(r <= -1e-6) EXPECT_TRUE(a) << "relative offset " << r;
        close += 1;
      }
    }
  }
  EXPECT_GT(skipped, 10000u);
  EXPECT_GT(computed, 10000u);
  EXPECT_GT(close, 100000u);
}

// Edge removal maximises the worst new tetrahedron over every triangulation of the ring; the
// dynamic programme skips split points that cannot win. Its value and its tetrahedra must be those
// of the plain programme (written out here, every split point evaluated), with and without the
// improvement asked of it, on rings of 3 to 7 cells around an edge.
TEST(Improvement, EdgeRemovalFindsTheBestRingTriangulation)
{
  using namespace LDC::internal;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  std::uint64_t seed = 99;
  std::size_t compared = 0, improving = 0;
  for(int t = 0; t < 3000; ++t) {
    const int n = 3 + t % 5;
    Mesh mesh;
    mesh.points = {Point_3(0, 0, -1 + 0.3 * (uniform(seed) - 0.5)), Point_3(0, 0, 1 + 0.3 * (uniform(seed) - 0.5))};
    for(int k = 0; k < n; ++k) {
      const double angle = 2 * 3.14159265358979 * (k + 0.7 * (uniform(seed) - 0.5)) / n, r = 0.4 + 1.2 * uniform(seed);
      mesh.points.push_back(Point_3(r * std::cos(angle), r * std::sin(angle), 0.8 * (uniform(seed) - 0.5)));
    }
    for(int k = 0; k < n; ++k) {
      mesh.tetrahedra.push_back({0, 1, std::uint32_t(2 + k), std::uint32_t(2 + (k + 1) % n)});
      mesh.tetrahedron_materials.push_back(1);
    }
    bool positive = true;
    for(const auto& T : mesh.tetrahedra)
      positive &= CGAL::orientation(mesh.points[T[0]], mesh.points[T[1]], mesh.points[T[2]], mesh.points[T[3]]) == CGAL::POSITIVE;
    if(!positive) continue;
    Improvement_complex_3 C;
    build_improvement_complex_3(mesh, C);
    Cell_flipper_3 flipper(C);
    Improvement_complex_3::Cell_handle c;
    int i0, i1, i2, i3;
    ASSERT_TRUE(C.tds.is_cell(C.vertices[0], C.vertices[1], C.vertices[2], C.vertices[3], c, i0, i1, i2, i3));
    // The plain programme over the ring in its own order (a triangulation's value does not depend
    // on where the polygon starts), and the set of its tetrahedra.
    const Vertex_handle a = C.vertices[0], b = C.vertices[1];
    std::vector<Vertex_handle> poly;
    for(int k = 0; k < n; ++k) poly.push_back(C.vertices[2 + k]);
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> best(n * n, inf);
    std::vector<int> arg(n * n, -1);
    for(int len = 2; len < n; ++len)
      for(int p = 0; p + len < n; ++p) {
        const int q = p + len;
        double bq = -inf;
        for(int k = p + 1; k < q; ++k) {
          const double v = std::min({flipper.quality(Cell_flipper_3::Tet{a, poly[p], poly[k], poly[q]}),
                                     flipper.quality(Cell_flipper_3::Tet{b, poly[q], poly[k], poly[p]}), best[p * n + k],
                                     best[k * n + q]});
          if(v > bq) { bq = v; arg[p * n + q] = k; }
        }
        best[p * n + q] = bq;
      }
    std::set<std::array<std::uint32_t, 4>> plain;
    std::vector<std::pair<int, int>> todo = {{0, n - 1}};
    while(!todo.empty()) {
      const auto pq = todo.back();
      todo.pop_back();
      if(pq.second - pq.first < 2) continue;
      const int k = arg[pq.first * n + pq.second];
      for(std::array<std::uint32_t, 4> T : {std::array<std::uint32_t, 4>{0, poly[pq.first]->info(), poly[k]->info(), poly[pq.second]->info()},
                                            std::array<std::uint32_t, 4>{1, poly[pq.second]->info(), poly[k]->info(), poly[pq.first]->info()}}) {
        std::sort(T.begin(), T.end());
        plain.insert(T);
      }
      todo.push_back({pq.first, k});
      todo.push_back({k, pq.second});
    }
    const int ia = c->index(a), ib = c->index(b);
    for(bool require : {false, true}) {
      Cell_flipper_3::Candidate cand;
      const bool legal = flipper.evaluate_edge(c, ia, ib, cand, require);
      double before = inf;
      for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it)
        if(!C.is_infinite(it)) before = std::min(before, C.quality(it));
      EXPECT_EQ(cand.before, before);
      if(require && !(best[n - 1] > before)) {
        EXPECT_FALSE(legal);
        continue;
      }
      ++compared;
      improving += require;
      EXPECT_EQ(cand.after, best[n - 1]) << "ring of " << n << (require ? ", improvement required" : "");
      if(!legal) continue; // a new tetrahedron not positive, or a chord already an edge
      std::set<std::array<std::uint32_t, 4>> got;
      for(const auto& T : cand.tets) {
        std::array<std::uint32_t, 4> x = {T[0]->info(), T[1]->info(), T[2]->info(), T[3]->info()};
        std::sort(x.begin(), x.end());
        got.insert(x);
      }
      EXPECT_EQ(got, plain) << "ring of " << n;
    }
  }
  EXPECT_GT(compared, 2000u);
  EXPECT_GT(improving, 300u);
}

// With a finite `enough`, the sampled distance of a face to the unimproved interface stops at the
// first reference triangle within it and skips the grid of a face whose corners lie within it of
// one reference triangle. Whether the distance exceeds `enough` must not change, nor its value
// where it does.
TEST(Improvement, InterfaceDistanceDecisionMatchesTheFullDistance)
{
  using namespace LDC::internal;
  // A wavy sheet of the pair (1, 2) on a 12 x 12 grid of step 0.5.
  Mesh ref;
  const int g = 13;
  auto height = [](double x, double y) { return 0.4 * std::sin(1.3 * x) * std::cos(0.9 * y); };
  for(int j = 0; j < g; ++j)
    for(int i = 0; i < g; ++i) ref.points.push_back(Point_3(0.5 * i, 0.5 * j, height(0.5 * i, 0.5 * j)));
  for(int j = 0; j + 1 < g; ++j)
    for(int i = 0; i + 1 < g; ++i) {
      const std::uint32_t v = std::uint32_t(j * g + i);
      ref.interface_triangles.push_back({v, v + 1, v + g + 1});
      ref.interface_triangles.push_back({v, v + g + 1, v + g});
      ref.triangle_materials.push_back({1, 2});
      ref.triangle_materials.push_back({2, 1});
    }
  Improvement_reference_3 R;
  R.build(ref);
  std::uint64_t seed = 4242;
  std::size_t above = 0, within = 0;
  for(int t = 0; t < 20000; ++t) {
    // A face with corners near the sheet (each given the nearest reference vertex's id), 0.3 to
    // 3 long, lifted off it by up to 0.6.
    Improvement_vector_3 P[3];
    std::uint32_t ids[3];
    const double x0 = 1 + 4 * uniform(seed), y0 = 1 + 4 * uniform(seed), size = 0.3 + 2.7 * uniform(seed);
    const double lift = 0.6 * uniform(seed) * (t % 3 == 0 ? 1 : 0.2);
    for(int k = 0; k < 3; ++k) {
      const double x = x0 + size * (uniform(seed) - 0.5), y = y0 + size * (uniform(seed) - 0.5);
      P[k] = {x, y, height(x, y) + lift * (uniform(seed) - 0.5)};
      auto grid = [&](double z) { return std::min<long>(g - 1, std::max<long>(0, std::lround(z / 0.5))); };
      ids[k] = std::uint32_t(grid(y) * g + grid(x));
    }
    const double full = triangle_reference_squared_distance_3(R, P[0], P[1], P[2], ids, 3, 1, 2, 0.4);
    ASSERT_LT(full, std::numeric_limits<double>::infinity());
    for(double e : {0.1, 0.2, 0.4}) {
      const double decided = triangle_reference_squared_distance_3(R, P[0], P[1], P[2], ids, 3, 1, 2, 0.4, e * e);
      // Above: some sampled point's distance, at most the largest.
      EXPECT_EQ(full > e * e, decided > e * e) << "face " << t << ", enough " << e;
      if(full > e * e) EXPECT_LE(decided, full);
      (full > e * e ? above : within) += 1;
    }
  }
  EXPECT_GT(above, 5000u);
  EXPECT_GT(within, 5000u);

  // A face of the 64^3 Voronoi's improvement (bench_improve voronoi:64:27) whose two moved corners
  // the smoother held at the interface distance 0.4 of one reference triangle: they come out
  // within it, points of the grid between them 5e-15 beyond it. A corner test without a margin
  // took the face as within, where the grid does not.
  Mesh one;
  one.points = {Point_3(63.5, 45.5, 10), Point_3(63, 45.5, 12), Point_3(63.5, 45.5, 14)};
  one.interface_triangles = {{0, 1, 2}};
  one.triangle_materials = {{1, 2}};
  Improvement_reference_3 O;
  O.build(one);
  const Improvement_vector_3 f0 = {63, 45.5, 12}, f1 = {63.5, 45.899999999999999, 13.875248141326365},
                             f2 = {63.5, 45.899999999999999, 10.143491375267095};
  const std::uint32_t fid[3] = {1, 7, 8}; // the moved corners are not reference vertices here
  const double e2 = 0.16000000000000003;
  const double full = triangle_reference_squared_distance_3(O, f0, f1, f2, fid, 3, 1, 2, 0.4);
  EXPECT_GT(full, e2);
  EXPECT_GT(triangle_reference_squared_distance_3(O, f0, f1, f2, fid, 3, 1, 2, 0.4, e2), e2);
}

// The statistics pass computes two tetrahedra per SSE2 register: each lane must carry the bits
// of tetrahedron_quality() (the scalar arithmetic the improvement's measure and the .vtu cell data
// share), on shapes from regular to flat, inverted, repeated points, tiny and overflowing.
TEST(Statistics, PairedQualityHasTheBitsOfTetrahedronQuality)
{
#ifndef CGAL_LDC_QUALITY_PAIRS
  GTEST_SKIP() << "no SSE2 here: the statistics use tetrahedron_quality() itself";
#else
  using Pair = LDC::internal::Tetrahedron_quality_pair_3;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  auto same = [](const LDC::Tetrahedron_quality& a, const LDC::Tetrahedron_quality& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
  };
  auto random_tet = [&](int kind) {
    std::array<Point_3, 4> p;
    for(auto& q : p) q = Point_3(u(rng), u(rng), u(rng));
    switch(kind) {
    case 1: p[3] = CGAL::barycenter(p[0], 0.3, p[1], 0.5, p[2]); break;    // flat
    case 2: p[2] = p[1]; break;                                             // a repeated point
    case 3: std::swap(p[0], p[1]); break;                                   // either orientation
    case 4: for(auto& q : p) q = Point_3(q.x() * 1e-160, q.y() * 1e-160, q.z() * 1e-160); break; // underflow
    case 5: for(auto& q : p) q = Point_3(q.x() * 1e160, q.y() * 1e160, q.z() * 1e160); break;    // overflow
    case 6: p[3] = Point_3(p[2].x(), p[2].y(), std::nextafter(p[2].z(), 2.0)); break;            // a sliver edge
    case 7: p[1] = p[2] = p[3] = p[0]; break;                               // one point
    default: break;
    }
    return p;
  };
  std::size_t compared = 0, mismatches = 0;
  for(int i = 0; i < 40000; ++i) {
    const auto a = random_tet(i % 8), b = random_tet((i / 8) % 8);
    const LDC::Tetrahedron_quality qa = LDC::tetrahedron_quality(a[0], a[1], a[2], a[3]);
    const LDC::Tetrahedron_quality qb = LDC::tetrahedron_quality(b[0], b[1], b[2], b[3]);
    Pair pair;
    pair.set({&a[0], &a[1], &a[2], &a[3]}, {&b[0], &b[1], &b[2], &b[3]});
    LDC::Tetrahedron_quality q[2];
    pair.compute(q, 2);
    mismatches += !same(q[0], qa) + !same(q[1], qb);
    LDC::Tetrahedron_quality one;
    pair.compute(&one, 1);
    mismatches += !same(one, qa);
    compared += 3;
  }
  EXPECT_EQ(compared, 120000u);
  EXPECT_EQ(mismatches, 0u);
  // A regular tetrahedron's known values come through a lane.
  const Point_3 r[4] = {Point_3(0, 0, 0), Point_3(1, 0, 0), Point_3(0.5, std::sqrt(0.75), 0),
                        Point_3(0.5, std::sqrt(0.75) / 3, std::sqrt(2.0 / 3))};
  Pair pair;
  pair.set({&r[0], &r[1], &r[2], &r[3]}, {&r[1], &r[0], &r[2], &r[3]});
  LDC::Tetrahedron_quality q[2];
  pair.compute(q, 2);
  EXPECT_NEAR(q[0].min_dihedral, std::acos(1.0 / 3) * 180 / 3.14159265358979323846, 1e-9);
  EXPECT_NEAR(q[0].joe_liu, 1.0, 1e-12);
  EXPECT_NEAR(q[0].edge_ratio, 1.0, 1e-12);
  EXPECT_GT(q[0].volume, 0);
  EXPECT_EQ(q[1].volume, -q[0].volume);
  EXPECT_EQ(q[1].joe_liu, 0.0);
#endif
}

// The statistics of a mesh with an odd number of tetrahedra (the last one alone in its pair)
// agree with tetrahedron_quality() over every tetrahedron.
TEST(Statistics, MeshQualityCoversEveryTetrahedron)
{
  auto im = LDC::voronoi_polycrystal_3({9, 8, 7}, 5, 3);
  Mesh m = LDC::labeled_dual_contouring_3(im, params::adaptive(false));
  if(m.tetrahedra.size() % 2 == 0) {
    m.tetrahedra.pop_back();
    m.tetrahedron_materials.pop_back();
  }
  ASSERT_EQ(m.tetrahedra.size() % 2, 1u);
  LDC::Mesh_statistics_3 s;
  LDC::compute_mesh_quality_3(m, s);
  double min_d = 180, max_d = 0, min_jl = 1, sum_d = 0;
  std::size_t under = 0;
  for(const auto& T : m.tetrahedra) {
    const auto q = LDC::tetrahedron_quality(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
    min_d = std::min(min_d, q.min_dihedral);
    max_d = std::max(max_d, q.max_dihedral);
    min_jl = std::min(min_jl, q.joe_liu);
    sum_d += q.min_dihedral;
    under += q.min_dihedral < 10;
  }
  EXPECT_EQ(s.tetrahedra, m.tetrahedra.size());
  EXPECT_EQ(s.min_dihedral.min, min_d);
  EXPECT_EQ(s.max_dihedral.max, max_d);
  EXPECT_EQ(s.joe_liu.min, min_jl);
  EXPECT_EQ(s.min_dihedral.mean, sum_d / double(m.tetrahedra.size()));
  EXPECT_EQ(s.min_dihedral.histogram[0], under); // bins of 10 degrees from 0
  EXPECT_EQ(std::accumulate(s.min_dihedral.histogram.begin(), s.min_dihedral.histogram.end(), std::size_t(0)),
            m.tetrahedra.size());
}

TEST(Improvement, SevenVertexGroups)
{
  using namespace LDC::internal;
  const Mesh m = LDC::labeled_dual_contouring_3(LDC::voronoi_polycrystal_3({10, 10, 10}, 6, 2));
  Improvement_complex_3 C;
  build_improvement_complex_3(m, C);
  const Box_planes_3 B = improvement_box_3(C);
  const auto S = compute_vertex_strata_3(C, B);
  std::array<std::size_t, 8> n{};
  for(const auto& s : S) ++n[s.group];
  EXPECT_EQ(n[1], 8u); // box corners
  for(int g = 2; g <= 6; ++g) EXPECT_GT(n[g], 0u) << "group " << g;
  for(std::size_t v = 0; v < S.size(); ++v) {
    const auto& p = m.points[v];
    int planes = 0;
    for(int d = 0; d < 3; ++d) planes += (p[d] == B.lo[d] || p[d] == B.hi[d]);
    if(planes == 3) EXPECT_EQ(S[v].group, 1);
    if(planes == 2) EXPECT_EQ(S[v].group, 2);
    if(planes == 1) EXPECT_EQ(S[v].group, 3);
    if(planes == 0) EXPECT_GE(S[v].group, 4);
    if(S[v].group == 1) EXPECT_EQ(S[v].kind, Move_kind_3::fixed);
    if(S[v].group == 7) EXPECT_TRUE(S[v].kind == Move_kind_3::point || S[v].kind == Move_kind_3::fixed);
    if(S[v].group == 4) EXPECT_NE(S[v].kind, Move_kind_3::surface);
  }
}

TEST(Improvement, RaisesWorstElementsKeepsMaterialsInterfacesAndBox)
{
  const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 5, 1);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  LDC::Improvement_statistics_3 st;
  const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_statistics(&st));
  double max0, max1;
  const double min0 = worst_min_dihedral(m, &max0), min1 = worst_min_dihedral(im, &max1);
  EXPECT_LT(min0, 5.0);
  EXPECT_GE(min1, 15.0);
  EXPECT_GT(max0, 170.0);
  EXPECT_LE(max1, 155.0);
  EXPECT_GT(st.flips_2_3 + st.flips_3_2 + st.edge_removals, 0u);
  EXPECT_GT(st.vertex_moves, 0u);
  EXPECT_EQ(count_not_positive_epeck(im), 0u);
  EXPECT_EQ(neutral_failures(im, img), 0u);
  // Interfaces: flips, smoothing and splits never touch them. A tetrahedron moved across one
  // does: a tent's three triangles become its base (and its apex leaves the interface), an
  // interface flip exchanges two for two. A contraction of a sheet vertex removes its vertex and
  // two triangles, of a curve vertex its vertex and one triangle per patch along the curve edge
  // (three, or four where a material meets the edge twice), of a box-face vertex its vertex and
  // two box triangles. A split of a sheet edge (for the rule of one edge per junction curve)
  // adds its vertex and cuts the edge's two triangles in two; no other interface vertex is new.
  EXPECT_GT(st.tent_removals + st.interface_flips, 0u);
  EXPECT_GT(st.interface_collapses, 0u);
  const std::size_t removed = m.interface_triangles.size() + 2 * st.interface_splits - im.interface_triangles.size();
  EXPECT_GE(removed, 2 * st.tent_removals + 2 * st.interface_collapses + 2 * st.box_collapses);
  EXPECT_LE(removed, 2 * st.tent_removals + 4 * st.interface_collapses + 2 * st.box_collapses);
  auto interface_vertices = [](const Mesh& x) {
    std::set<std::uint32_t> s;
    for(const auto& t : x.interface_triangles) s.insert(t.begin(), t.end());
    return s.size();
  };
  EXPECT_LE(interface_vertices(im) + st.interface_collapses + st.box_collapses, interface_vertices(m) + st.interface_splits);
  EXPECT_GE(interface_vertices(im) + st.interface_collapses + st.box_collapses + st.tent_removals,
            interface_vertices(m) + st.interface_splits);
  // Contractions remove vertices, splits add them; no point is left unused.
  EXPECT_GT(st.edge_collapses, 0u);
  EXPECT_EQ(im.points.size() + st.edge_collapses, m.points.size() + st.edge_splits);
  std::set<std::uint32_t> used;
  for(const auto& T : im.tetrahedra) used.insert(T.begin(), T.end());
  EXPECT_EQ(used.size(), im.points.size());
  const auto v0 = volumes(m), v1 = volumes(im);
  ASSERT_EQ(v0.size(), v1.size());
  for(const auto& e : v0) EXPECT_NEAR(v1.at(e.first), e.second, 0.005 * e.second) << "material " << e.first;
  // Box: as many vertices exactly on the planes as before but the contracted box-face vertices
  // (each on one plane), and every boundary face in a plane.
  bool planar0 = false, planar1 = false;
  const auto on0 = box_plane_vertices(m, -0.5, 11.5, planar0), on1 = box_plane_vertices(im, -0.5, 11.5, planar1);
  for(int k = 0; k < 6; ++k) EXPECT_LE(on1[k], on0[k]) << k;
  EXPECT_EQ(std::accumulate(on1.begin(), on1.end(), std::size_t(0)) + st.box_collapses,
            std::accumulate(on0.begin(), on0.end(), std::size_t(0)));
  EXPECT_TRUE(planar0);
  EXPECT_TRUE(planar1);
}

// Needles (edge ratio above 6) are worked on whatever their angles: with a threshold of 0 no
// tetrahedron is below it, so only needles are scheduled, and the improvement still contracts and
// flips, the worst edge ratio falls, the worst quality does not, and the mesh stays valid.
TEST(Improvement, NeedlesAreWorkedOnWhateverTheirAngles)
{
  const auto img = LDC::voronoi_polycrystal_3({16, 16, 16}, 10, 2);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  auto worst_edge_ratio = [](const Mesh& x) {
    LDC::Mesh_statistics_3 q;
    LDC::compute_mesh_quality_3(x, q);
    return q.edge_ratio.max;
  };
  LDC::Improvement_statistics_3 st;
  const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_threshold(0).improvement_statistics(&st));
  ASSERT_GT(worst_edge_ratio(m), 6.0);
  EXPECT_GE(st.rounds, 1u);
  EXPECT_GT(st.edge_collapses + st.flips_2_3 + st.flips_3_2 + st.edge_removals, 0u);
  EXPECT_GT(st.box_collapses, 0u);
  EXPECT_LT(worst_edge_ratio(im), worst_edge_ratio(m));
  EXPECT_GE(st.worst_quality_after, st.worst_quality_before);
  EXPECT_EQ(count_not_positive_epeck(im), 0u);
  EXPECT_EQ(neutral_failures(im, img), 0u);
}

// With the shape in the measure the worst Joe-Liu parameter of a 12^3 polycrystal's mesh rises
// to 0.25 or more (0.207 and 0.215 with the dihedral measure alone), and the angles hold.
TEST(Improvement, WorstJoeLiuRisesWhileTheAnglesHold)
{
  const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 5, 1);
  for(bool adaptive : {false, true}) {
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(adaptive));
    const Mesh im = LDC::improve_tetrahedral_mesh_3(m);
    LDC::Mesh_statistics_3 q0, q1;
    LDC::compute_mesh_quality_3(m, q0);
    LDC::compute_mesh_quality_3(im, q1);
    EXPECT_LT(q0.joe_liu.min, 0.15) << adaptive;
    EXPECT_GE(q1.joe_liu.min, 0.25) << adaptive;
    EXPECT_GE(q1.min_dihedral.min, 18.0) << adaptive;
    EXPECT_LE(q1.edge_ratio.max, 6.0) << adaptive;
    EXPECT_EQ(count_not_positive_epeck(im), 0u);
    EXPECT_EQ(neutral_failures(im, img), 0u);
  }
}

// The needle rounds count the edge ratio too: a 24^3 polycrystal of 6 grains, whose adaptive mesh
// the plain rounds leave at a worst edge ratio of 6.41 (measured with the needle rounds switched
// off), is brought to issue 9's 6, its angles and Joe-Liu parameter kept.
TEST(Improvement, NeedleRoundsBringTheEdgeRatioToSix)
{
  const auto img = LDC::voronoi_polycrystal_3({24, 24, 24}, 6, 1);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  // The interface distance the mesher gives its own improvement (0.4 voxel).
  const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_interface_distance(0.4));
  LDC::Mesh_statistics_3 q0, q1;
  LDC::compute_mesh_quality_3(m, q0);
  LDC::compute_mesh_quality_3(im, q1);
  EXPECT_GT(q0.edge_ratio.max, 10.0);
  EXPECT_LE(q1.edge_ratio.max, 6.0);
  EXPECT_GE(q1.min_dihedral.min, 20.0);
  EXPECT_LE(q1.max_dihedral.max, 150.0);
  EXPECT_GE(q1.joe_liu.min, 0.29);
  EXPECT_EQ(count_not_positive_epeck(im), 0u);
  EXPECT_EQ(neutral_failures(im, img), 0u);
}

TEST(Improvement, VolumeBudgetBoundsEveryMaterialsChange)
{
  // Unbounded, interface moves change some material's volume by more than 1e-4 of it; with
  // improvement_volume_tolerance(1e-4) none does, and the quality still rises.
  const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 5, 1);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  const auto v0 = volumes(m);
  auto worst_change = [&](const Mesh& im) {
    const auto v1 = volumes(im);
    double w = 0;
    for(const auto& e : v0) w = std::max(w, std::abs(v1.at(e.first) - e.second) / e.second);
    return w;
  };
  const Mesh loose = LDC::improve_tetrahedral_mesh_3(m, params::improvement_volume_tolerance(1.0));
  EXPECT_GT(worst_change(loose), 1e-4);
  const Mesh tight = LDC::improve_tetrahedral_mesh_3(m, params::improvement_volume_tolerance(1e-4));
  EXPECT_LE(worst_change(tight), 1e-4 * (1 + 1e-9));
  EXPECT_GT(worst_min_dihedral(tight), worst_min_dihedral(m) + 5);
  EXPECT_EQ(count_not_positive_epeck(tight), 0u);
  EXPECT_EQ(neutral_failures(tight, img), 0u);
}

TEST(Improvement, TargetVolumesHoldEveryListedMaterial)
{
  // The budget unbounded, the volumes the materials should have given instead (what
  // labeled_dual_contouring_3 passes: the voxel volumes): every listed material ends within
  // volume_tolerance of its target or no farther than it started; one unlisted is free.
  const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 5, 1);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  const auto v0 = volumes(m);
  ASSERT_GE(v0.size(), 3u);
  std::vector<std::pair<std::uint32_t, double>> targets;
  for(const auto& e : v0) targets.emplace_back(e.first, e.second);
  std::sort(targets.begin(), targets.end());
  targets[0].second *= 1.01; // 1% off at the start: may only come nearer
  const std::uint32_t unlisted = targets.back().first;
  targets.pop_back();
  const auto loose = volumes(LDC::improve_tetrahedral_mesh_3(m, params::improvement_volume_tolerance(1.0)));
  double loose_worst = 0;
  for(const auto& t : targets) loose_worst = std::max(loose_worst, std::abs(loose.at(t.first) - v0.at(t.first)) / v0.at(t.first));
  EXPECT_GT(loose_worst, 1e-4);
  const Mesh held = LDC::improve_tetrahedral_mesh_3(
      m, params::improvement_volume_tolerance(1.0).improvement_target_volumes(&targets).volume_tolerance(1e-4));
  const auto v1 = volumes(held);
  for(const auto& t : targets) {
    const double before = std::abs(v0.at(t.first) - t.second), after = std::abs(v1.at(t.first) - t.second);
    EXPECT_TRUE(after <= 1e-4 * t.second * (1 + 1e-9) || after <= before * (1 + 1e-12))
        << t.first << ": " << v0.at(t.first) << " -> " << v1.at(t.first) << " for " << t.second;
  }
  EXPECT_LE(std::abs(v1.at(targets[0].first) - targets[0].second), std::abs(v0.at(targets[0].first) - targets[0].second));
  EXPECT_TRUE(v1.count(unlisted));
  EXPECT_GT(worst_min_dihedral(held), worst_min_dihedral(m) + 5);
  EXPECT_EQ(count_not_positive_epeck(held), 0u);
  EXPECT_EQ(neutral_failures(held, img), 0u);
}

TEST(Improvement, VolumeBudgetAlsoChargesMovesAgainstTheBackground)
{
  // The outer sheet of the ball's shell lies against the unmeshed background: its vertices' stars
  // hold one material only, yet moving them changes the shell's volume. The budget must hold there
  // too (it did not when one-material stars were exempt), and nothing may move without limit.
  const auto o = ball_oracle();
  const Mesh m = LDC::labeled_dual_contouring_3(o);
  const auto v0 = volumes(m);
  auto change = [&](const Mesh& im, std::uint32_t material) {
    return std::abs(volumes(im).at(material) - v0.at(material)) / v0.at(material);
  };
  const Mesh loose = LDC::improve_tetrahedral_mesh_3(m, params::improvement_volume_tolerance(1.0));
  EXPECT_GT(change(loose, 1), 1e-4);
  const Mesh tight = LDC::improve_tetrahedral_mesh_3(m, params::improvement_volume_tolerance(1e-4));
  for(const std::uint32_t material : {1u, 2u}) EXPECT_LE(change(tight, material), 1e-4 * (1 + 1e-9)) << material;
  EXPECT_EQ(count_not_positive_epeck(tight), 0u);
  EXPECT_EQ(neutral_failures(tight, o), 0u);
}

TEST(Improvement, BackgroundAndDeterminism)
{
  const auto o = ball_oracle();
  const Mesh m = LDC::labeled_dual_contouring_3(o);
  LDC::Improvement_statistics_3 st;
  const Mesh a = LDC::improve_tetrahedral_mesh_3(m, params::improvement_statistics(&st).parallel(true));
  const Mesh b = LDC::improve_tetrahedral_mesh_3(m, params::parallel(false));
  EXPECT_GT(st.worst_quality_after, st.worst_quality_before);
  EXPECT_GT(worst_min_dihedral(a), worst_min_dihedral(m));
  EXPECT_EQ(count_not_positive_epeck(a), 0u);
  EXPECT_EQ(neutral_failures(a, o), 0u);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.interface_triangles, b.interface_triangles);
  // A finer ball, uniform: more cells than two parallel chunks of the quality scans (8192 each).
  const Mesh u = LDC::labeled_dual_contouring_3(ball_oracle(26, 0.4), params::adaptive(false));
  ASSERT_GT(u.tetrahedra.size(), 2u * 8192u);
  const Mesh ua = LDC::improve_tetrahedral_mesh_3(u, params::parallel(true));
  const Mesh ub = LDC::improve_tetrahedral_mesh_3(u, params::parallel(false));
  EXPECT_EQ(ua.points, ub.points);
  EXPECT_EQ(ua.tetrahedra, ub.tetrahedra);
  EXPECT_EQ(ua.interface_triangles, ub.interface_triangles);
}

namespace {

// A mesh of hand-placed tetrahedra, each turned positive by the exact predicate.
Mesh hand_mesh(const std::vector<Point_3>& points, const std::vector<std::array<std::uint32_t, 4>>& tets,
               const std::vector<std::uint32_t>& labels)
{
  Mesh m;
  m.points = points;
  for(std::size_t t = 0; t < tets.size(); ++t) {
    auto T = tets[t];
    if(CGAL::orientation(points[T[0]], points[T[1]], points[T[2]], points[T[3]]) == CGAL::NEGATIVE) std::swap(T[0], T[1]);
    EXPECT_EQ(CGAL::orientation(points[T[0]], points[T[1]], points[T[2]], points[T[3]]), CGAL::POSITIVE);
    m.tetrahedra.push_back(T);
    m.tetrahedron_materials.push_back(labels[t]);
  }
  return m;
}

// The interface triangles between materials (not against the background 0 around a hand-made
// mesh), as sorted vertex triples with their sorted pair.
std::set<std::array<std::uint32_t, 5>> unoriented_interfaces(const Mesh& m)
{
  std::set<std::array<std::uint32_t, 5>> s;
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    auto v = m.interface_triangles[f];
    auto p = m.triangle_materials[f];
    std::sort(v.begin(), v.end());
    if(p[0] > p[1]) std::swap(p[0], p[1]);
    if(p[0] == 0) continue;
    s.insert({v[0], v[1], v[2], p[0], p[1]});
  }
  return s;
}

} // namespace

// A bipyramid over triangle abc: below it one tetrahedron of material 1, above it material 2 split
// at v, just over abc's centre, except the flat tetrahedron abcv, which is of material 1 too: a tent
// whose three faces on material 2 bend the interface at v, so that no tangential move of v fixes it.
// Moved to material 2 (v's removal from the interface), the interface is abc and v is free.
TEST(Improvement, TentOverAnInterfaceJoinsTheMaterialAboveIt)
{
  using namespace LDC::internal;
  const std::vector<Point_3> P = {{0, 0, 0}, {2, 0, 0}, {1, 2, 0}, {1, 2.0 / 3, -1}, {1, 2.0 / 3, 1}, {1, 2.0 / 3, 0.04}};
  enum { a, b, c, d, e, v };
  const Mesh m = hand_mesh(P, {{a, b, c, d}, {a, b, c, v}, {a, b, v, e}, {b, c, v, e}, {c, a, v, e}}, {1, 1, 2, 2, 2});
  const double tent_volume = std::abs(CGAL::volume(P[a], P[b], P[c], P[v])), below = std::abs(CGAL::volume(P[a], P[b], P[c], P[d]));
  const auto tent_faces = std::set<std::array<std::uint32_t, 5>>{{a, b, v, 1, 2}, {a, c, v, 1, 2}, {b, c, v, 1, 2}};
  ASSERT_EQ(unoriented_interfaces(LDC::improve_tetrahedral_mesh_3(m, params::improvement_rounds(0))), tent_faces);
  for(const double tolerance : {0.1, 0.004}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(m, C);
    auto strata = compute_vertex_strata_3(C, improvement_box_3(C));
    ASSERT_EQ(strata[v].kind, Move_kind_3::surface);
    Material_volume_budget_3 budget(C, tolerance);
    Cell_relabeler_3 relabeler(C, strata, &budget);
    const auto* V = &C.vertices[0];
    Improvement_complex_3::Cell_handle tent, under;
    int i0, i1, i2, i3;
    ASSERT_TRUE(C.tds.is_cell(V[a], V[b], V[c], V[v], tent, i0, i1, i2, i3));
    ASSERT_TRUE(C.tds.is_cell(V[a], V[b], V[c], V[d], under, i0, i1, i2, i3));
    Cell_relabeler_3::Change change;
    EXPECT_FALSE(relabeler.relabel(under, change)); // against the background
    if(tolerance < 0.01) {
      // The tent holds 4% of material 1: a budget of 0.4% refuses to move it, and nothing changes.
      EXPECT_FALSE(relabeler.relabel(tent, change));
      EXPECT_EQ(tent->info(), 1u);
      EXPECT_EQ(unoriented_interfaces(improvement_complex_to_mesh_3(C)), tent_faces);
      continue;
    }
    ASSERT_TRUE(relabeler.relabel(tent, change));
    EXPECT_TRUE(change.tent);
    EXPECT_EQ(change.apex, std::uint32_t(v));
    EXPECT_EQ(strata[v].kind, Move_kind_3::free);
    const Mesh moved = improvement_complex_to_mesh_3(C);
    EXPECT_EQ(unoriented_interfaces(moved), (std::set<std::array<std::uint32_t, 5>>{{a, b, c, 1, 2}}));
    const auto vol = volumes(moved);
    EXPECT_NEAR(vol.at(1), below, 1e-12);
    EXPECT_NEAR(vol.at(2), below, 1e-12); // the upper half abce, all of v's star
    // Free inside material 2, v can rise: the tent's worst quality goes up.
    Improvement_reference_3 reference;
    reference.build(m);
    Vertex_smoother_3 smoother(C, strata, reference, &budget);
    const double q0 = smoother.cell_quality(tent);
    EXPECT_TRUE(smoother.smooth(v));
    EXPECT_GT(smoother.cell_quality(tent), q0 + 10);
    EXPECT_EQ(count_not_positive_epeck(improvement_complex_to_mesh_3(C)), 0u);
    relabeler.undo(change);
    EXPECT_EQ(tent->info(), 1u);
    EXPECT_EQ(strata[v].kind, Move_kind_3::surface);
    EXPECT_EQ(relabeler.tents, 0u);
  }
}

// A sliver vwxy folded over the interface: its faces on material 2 (below) meet along vw, its faces on
// material 1 (above) along xy. Moved to material 2, it flips the interface edge vw to xy; vw is then
// inside material 2, and the 3-2 flip that removes it is legal.
namespace {
// The sliver vwxy of the next tests, x and y h = 0.1 above vw, with material 2 below and 1 above.
enum { sliver_v, sliver_w, sliver_x, sliver_y, sliver_bot, sliver_top };
Mesh folded_sliver_mesh()
{
  const double h = 0.1;
  const std::vector<Point_3> P = {{0, 0, 0}, {2, 0, 0}, {1, -1, h}, {1, 1, h}, {1, 0, -1.5}, {1, 0, 1.5 + h}};
  return hand_mesh(P,
                   {{sliver_v, sliver_w, sliver_x, sliver_y}, {sliver_v, sliver_w, sliver_y, sliver_bot},
                    {sliver_v, sliver_w, sliver_bot, sliver_x}, {sliver_x, sliver_y, sliver_w, sliver_top},
                    {sliver_x, sliver_y, sliver_top, sliver_v}},
                   {1, 2, 2, 1, 1});
}
} // namespace

TEST(Improvement, SliverOverAnInterfaceFlipsTheInterfaceEdge)
{
  using namespace LDC::internal;
  enum { v = sliver_v, w = sliver_w, x = sliver_x, y = sliver_y };
  const Mesh m = folded_sliver_mesh();
  ASSERT_EQ(unoriented_interfaces(LDC::improve_tetrahedral_mesh_3(m, params::improvement_rounds(0))),
            (std::set<std::array<std::uint32_t, 5>>{{v, w, x, 1, 2}, {v, w, y, 1, 2}}));
  Improvement_complex_3 C;
  build_improvement_complex_3(m, C);
  auto strata = compute_vertex_strata_3(C, improvement_box_3(C));
  Material_volume_budget_3 budget(C, 0.5);
  Cell_relabeler_3 relabeler(C, strata, &budget);
  Cell_flipper_3 flipper(C);
  const auto* V = &C.vertices[0];
  Improvement_complex_3::Cell_handle sliver;
  int i0, i1, i2, i3;
  ASSERT_TRUE(C.tds.is_cell(V[v], V[w], V[x], V[y], sliver, i0, i1, i2, i3));
  const auto before = strata;
  Cell_relabeler_3::Change change;
  ASSERT_TRUE(relabeler.relabel(sliver, change));
  EXPECT_FALSE(change.tent);
  EXPECT_EQ(relabeler.edge_flips, 1u);
  for(std::size_t i = 0; i < strata.size(); ++i) EXPECT_EQ(strata[i].kind, before[i].kind) << i;
  EXPECT_EQ(unoriented_interfaces(improvement_complex_to_mesh_3(C)), (std::set<std::array<std::uint32_t, 5>>{{v, x, y, 1, 2}, {w, x, y, 1, 2}}));
  const double q0 = C.quality(sliver);
  ASSERT_TRUE(flipper.improve(sliver));
  const Mesh im = improvement_complex_to_mesh_3(C);
  EXPECT_EQ(im.tetrahedra.size(), 4u);
  EXPECT_GT(worst_min_dihedral(im), q0 + 10);
  EXPECT_EQ(count_not_positive_epeck(im), 0u);
  for(const auto& T : im.tetrahedra)
    EXPECT_FALSE(std::count(T.begin(), T.end(), std::uint32_t(v)) && std::count(T.begin(), T.end(), std::uint32_t(w)));
  EXPECT_EQ(unoriented_interfaces(im), (std::set<std::array<std::uint32_t, 5>>{{v, x, y, 1, 2}, {w, x, y, 1, 2}}));
}

// The same sliver, with an interface distance: the new interface faces vxy and wxy have their
// centres 1/15 from the unimproved interface (vwx, vwy: x and y lie h = 0.1 above vw), so a
// distance of 0.05 refuses the move and 0.1 allows it.
TEST(Improvement, InterfaceDistanceBoundsAMoveAcrossAnInterface)
{
  using namespace LDC::internal;
  enum { v = sliver_v, w = sliver_w, x = sliver_x, y = sliver_y };
  const Mesh m = folded_sliver_mesh();
  for(const double distance : {0.05, 0.1}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(m, C);
    Improvement_reference_3 reference;
    reference.build(improvement_complex_interfaces_3(C));
    ASSERT_EQ(std::count(reference.pairs.begin(), reference.pairs.end(), std::array<std::uint32_t, 2>{1, 2}), 2);
    auto strata = compute_vertex_strata_3(C, improvement_box_3(C));
    Cell_relabeler_3 relabeler(C, strata, nullptr, &reference, distance);
    const auto* V = &C.vertices[0];
    Improvement_complex_3::Cell_handle sliver;
    int i0, i1, i2, i3;
    ASSERT_TRUE(C.tds.is_cell(V[v], V[w], V[x], V[y], sliver, i0, i1, i2, i3));
    Cell_relabeler_3::Change change;
    EXPECT_EQ(relabeler.relabel(sliver, change), distance > 1.0 / 15) << distance;
    EXPECT_EQ(sliver->info(), distance > 1.0 / 15 ? 2u : 1u);
  }
}

// The same sliver where moving it would join pieces of one material: a separate piece of material
// 2 touches xy from above (moved, the sliver would join it to material 2 below through xy), or a
// separate piece of material 1 touches vw from below. Both are refused, and nothing changes.
TEST(Improvement, SliverMovesOnlyWhereBothMaterialsMeetItInADisc)
{
  using namespace LDC::internal;
  const double h = 0.1;
  const std::vector<Point_3> P = {{0, 0, 0}, {2, 0, 0}, {1, -1, h}, {1, 1, h}, {1, 0, -1.5}, {1, 0, 1.5 + h},
                                  {1.6, 0, 1.6}, {0.4, 0, 1.6}, {1, 0.6, -1.5}, {1, -0.6, -1.5}};
  enum { v, w, x, y, bot, top, t1, t2, b1, b2 };
  const Mesh above = hand_mesh(P, {{v, w, x, y}, {v, w, y, bot}, {v, w, bot, x}, {x, y, w, t1}, {x, y, t1, t2}, {x, y, t2, v}},
                               {1, 2, 2, 1, 2, 1});
  const Mesh below = hand_mesh(P, {{v, w, x, y}, {v, w, y, b1}, {v, w, b1, b2}, {v, w, b2, x}, {x, y, w, top}, {x, y, top, v}},
                               {1, 2, 1, 2, 1, 1});
  for(const Mesh* m : {&above, &below}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(*m, C);
    auto strata = compute_vertex_strata_3(C, improvement_box_3(C));
    Cell_relabeler_3 relabeler(C, strata, nullptr);
    const auto* V = &C.vertices[0];
    Improvement_complex_3::Cell_handle sliver;
    int i0, i1, i2, i3;
    ASSERT_TRUE(C.tds.is_cell(V[v], V[w], V[x], V[y], sliver, i0, i1, i2, i3));
    Cell_relabeler_3::Change change;
    EXPECT_FALSE(relabeler.relabel(sliver, change)) << (m == &above ? "material 2 above xy" : "material 1 below vw");
    EXPECT_EQ(sliver->info(), 1u);
  }
}

// Moving tetrahedra across interfaces must keep every material's topology: random polycrystals and
// shells, with a threshold high enough that most interface tetrahedra are tried and a volume budget
// that never refuses; judged by the mesher-neutral validator against the image. (About 400 moves;
// the conditions that refuse a move are exercised by the hand-made meshes above, which these
// images never needed.)
TEST(Improvement, TetrahedraMovedAcrossInterfacesKeepEveryMaterialsTopology)
{
  std::size_t moved = 0;
  const auto np = [](LDC::Improvement_statistics_3* st) {
    return params::improvement_threshold(35).improvement_volume_tolerance(1e9).improvement_statistics(st);
  };
  for(std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto img = LDC::voronoi_polycrystal_3({10, 9, 11}, 4 + 3 * seed, seed);
    const Mesh m = LDC::labeled_dual_contouring_3(img);
    LDC::Improvement_statistics_3 st;
    const Mesh im = LDC::improve_tetrahedral_mesh_3(m, np(&st));
    moved += st.tent_removals + st.interface_flips;
    EXPECT_EQ(count_not_positive_epeck(im), 0u) << seed;
    EXPECT_EQ(neutral_failures(im, img), 0u) << seed;
  }
  const auto o = ball_oracle();
  LDC::Improvement_statistics_3 st;
  const Mesh im = LDC::improve_tetrahedral_mesh_3(LDC::labeled_dual_contouring_3(o), np(&st));
  moved += st.tent_removals + st.interface_flips;
  EXPECT_EQ(neutral_failures(im, o), 0u);
  EXPECT_GT(moved, 100u);
}

// A 2-3 flip whose new tetrahedron (a, b, w, u) is nearly flat: u and w are placed so that
// segment uw passes within rounding error of edge ab. The flip's legality must be the exact
// predicate's verdict, also where the double determinant has the other sign.
TEST(RobustPredicates, FlipRefusesWhatTheExactPredicateRejects)
{
  using namespace LDC::internal;
  std::uint64_t seed = 12345;
  std::size_t mismatches = 0, refused_mismatches = 0, trials = 0, accepted = 0;
  for(int t = 0; t < 4000; ++t) {
    auto jitter = [&](double x) { return x + (uniform(seed) - 0.5) * 1e-15; };
    const Point_3 a(jitter(0.1), jitter(0.2), 0.3), b(jitter(1.7), jitter(0.9), 0.3), c(0.5, 3.1, 0.3);
    // u above, w below, on a line through a point of ab.
    const double s = 0.1 + 0.8 * uniform(seed);
    const Point_3 m(a.x() + s * (b.x() - a.x()), a.y() + s * (b.y() - a.y()), 0.3);
    const double dx = 0.3 * (uniform(seed) - 0.5), dy = 0.3 * (uniform(seed) - 0.5);
    const Point_3 u(m.x() + dx, m.y() + dy, 1.3), w(jitter(m.x() - dx), jitter(m.y() - dy), -0.7);
    Mesh mesh;
    mesh.points = {a, b, c, u, w};
    mesh.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}};
    mesh.tetrahedron_materials = {1, 1};
    if(CGAL::orientation(a, b, c, u) != CGAL::POSITIVE || CGAL::orientation(a, c, b, w) != CGAL::POSITIVE) continue;
    ++trials;
    Improvement_complex_3 C;
    build_improvement_complex_3(mesh, C);
    Cell_flipper_3 flipper(C);
    Improvement_complex_3::Cell_handle c0;
    int i0, i1, i2, i3;
    ASSERT_TRUE(C.tds.is_cell(C.vertices[0], C.vertices[1], C.vertices[2], C.vertices[3], c0, i0, i1, i2, i3));
    // The flip of the face opposite u creates (a, b, w, u), (w, b, c, u), (a, w, c, u).
    const bool exact = CGAL::orientation(a, b, w, u) == CGAL::POSITIVE && CGAL::orientation(w, b, c, u) == CGAL::POSITIVE &&
                       CGAL::orientation(a, w, c, u) == CGAL::POSITIVE;
    const bool naive = naive_orientation(a, b, w, u) > 0 && naive_orientation(w, b, c, u) > 0 && naive_orientation(a, w, c, u) > 0;
    Cell_flipper_3::Candidate cand;
    const bool legal = flipper.evaluate_face(c0, i3, cand, false);
    EXPECT_EQ(legal, exact);
    accepted += legal;
    if(naive != exact) {
      ++mismatches;
      refused_mismatches += !legal && naive;
    }
    if(legal) {
      flipper.apply(c0, cand);
      const Mesh out = improvement_complex_to_mesh_3(C);
      EXPECT_EQ(out.tetrahedra.size(), 3u);
      EXPECT_EQ(count_not_positive_epeck(out), 0u);
    }
  }
  EXPECT_GT(trials, 3000u);
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(mismatches, 0u) << "no configuration where double orientation is wrong";
  EXPECT_GT(refused_mismatches, 0u) << "no flip the double test would have accepted wrongly";
}

// A vertex moved to a point within rounding error of the plane of a star face.
TEST(RobustPredicates, MoveRefusesWhatTheExactPredicateRejects)
{
  using namespace LDC::internal;
  std::uint64_t seed = 777;
  std::size_t mismatches = 0, refused_mismatches = 0;
  const Point_3 a(0.1, 0.2, 0.3), b(1.7, 0.9, 0.4), c(0.5, 3.1, 0.2), d(0.7, 1.1, 2.3);
  Mesh mesh;
  mesh.points = {a, b, c, d};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  mesh.tetrahedron_materials = {1};
  ASSERT_EQ(CGAL::orientation(a, b, c, d), CGAL::POSITIVE);
  Improvement_complex_3 C;
  build_improvement_complex_3(mesh, C);
  Improvement_reference_3 R;
  R.build(improvement_complex_to_mesh_3(C));
  const auto S = compute_vertex_strata_3(C, improvement_box_3(C));
  Vertex_smoother_3 smoother(C, S, R);
  for(int t = 0; t < 4000; ++t) {
    const double s = uniform(seed), r = uniform(seed) * (1 - s);
    const Point_3 p(a.x() + s * (b.x() - a.x()) + r * (c.x() - a.x()) + (uniform(seed) - 0.5) * 1e-15,
                    a.y() + s * (b.y() - a.y()) + r * (c.y() - a.y()) + (uniform(seed) - 0.5) * 1e-15,
                    a.z() + s * (b.z() - a.z()) + r * (c.z() - a.z()));
    const bool exact = CGAL::orientation(a, b, c, p) == CGAL::POSITIVE;
    const bool naive = naive_orientation(a, b, c, p) > 0;
    const bool moved = smoother.try_move(3, p);
    EXPECT_EQ(moved, exact);
    if(naive != exact) {
      ++mismatches;
      refused_mismatches += naive && !moved;
    }
    smoother.try_move(3, d); // back
    ASSERT_EQ(C.vertices[3]->point(), d);
  }
  EXPECT_GT(mismatches, 0u);
  EXPECT_GT(refused_mismatches, 0u);
}

// Cell centres instead of QEF minimizers: every coordinate on the half-voxel grid, so many
// quadruples are exactly coplanar or cospherical.
TEST(RobustPredicates, GridSnappedMeshImprovedStaysPositiveExactly)
{
  const auto img = LDC::voronoi_polycrystal_3({10, 9, 8}, 7, 5);
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::use_qef(false));
  std::size_t on_grid = 0;
  for(const auto& p : m.points) on_grid += (std::fmod(p.x() * 4, 1.0) == 0 && std::fmod(p.y() * 4, 1.0) == 0 && std::fmod(p.z() * 4, 1.0) == 0);
  EXPECT_GT(on_grid, m.points.size() / 2);
  LDC::Improvement_statistics_3 st;
  const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_statistics(&st));
  EXPECT_GE(st.worst_quality_after, st.worst_quality_before);
  EXPECT_EQ(count_not_positive_epeck(im), 0u);
  EXPECT_EQ(neutral_failures(im, img), 0u);
  // Interface and box faces go only with tents (two each), interface contractions (two for a
  // sheet vertex, one per patch along the edge, three or four, for a curve vertex) and box-face
  // contractions (two).
  const std::size_t removed = m.interface_triangles.size() - im.interface_triangles.size();
  EXPECT_GE(removed, 2 * st.tent_removals + 2 * st.interface_collapses + 2 * st.box_collapses);
  EXPECT_LE(removed, 2 * st.tent_removals + 4 * st.interface_collapses + 2 * st.box_collapses);
}

// A material-interior vertex v at the centre of an octahedron, contracted onto its apex u = +x:
// the new tetrahedra are the cones from u over the four faces around the other apex p, and the one
// over (p, +y, +z) is within rounding error of flat when p is near the plane x + y + z = 1.
TEST(RobustPredicates, ContractionRefusesWhatTheExactPredicateRejects)
{
  using namespace LDC::internal;
  std::uint64_t seed = 4242;
  std::size_t mismatches = 0, refused_mismatches = 0, accepted = 0;
  const Point_3 v(0, 0, 0), u(1, 0, 0), y0(0, 1, 0), y1(0, -1, 0), z0(0, 0, 1), z1(0, 0, -1);
  for(int t = 0; t < 4000; ++t) {
    const double s = 0.1 + 0.8 * uniform(seed);
    // On the plane through u, +y, +z, moved off it in the last bits; x < 0 keeps the star valid.
    const double py = 2 * s + (uniform(seed) - 0.5) * 1e-15;
    const Point_3 p(1 - py - s + (uniform(seed) - 0.5) * 1e-15, py, s);
    if(!(p.x() < 0)) continue;
    const std::vector<Point_3> pts = {v, u, y0, y1, z0, z1, p};
    std::vector<std::array<std::uint32_t, 4>> tets;
    for(std::uint32_t apex : {1u, 6u})
      for(std::uint32_t a : {2u, 3u})
        for(std::uint32_t b : {4u, 5u}) tets.push_back({0, apex, a, b});
    const Mesh m = hand_mesh(pts, tets, std::vector<std::uint32_t>(8, 1));
    Improvement_complex_3 C;
    build_improvement_complex_3(m, C);
    auto S = compute_vertex_strata_3(C, improvement_box_3(C));
    ASSERT_EQ(S[0].kind, Move_kind_3::free);
    Edge_collapser_3 collapser(C, S);
    // The new tetrahedra: each of p's, with v replaced by u.
    bool exact = true, naive = true;
    for(const auto& T : m.tetrahedra) {
      if(std::find(T.begin(), T.end(), 1u) != T.end()) continue;
      std::array<Point_3, 4> q;
      for(int k = 0; k < 4; ++k) q[k] = T[k] == 0 ? u : pts[T[k]];
      exact &= CGAL::orientation(q[0], q[1], q[2], q[3]) == CGAL::POSITIVE;
      naive &= naive_orientation(q[0], q[1], q[2], q[3]) > 0;
    }
    double quality;
    const bool legal = collapser.evaluate(C.vertices[0], C.vertices[1], quality, false);
    EXPECT_EQ(legal, exact);
    if(naive != exact) {
      ++mismatches;
      refused_mismatches += naive && !legal;
    }
    if(legal) {
      ++accepted;
      collapser.contract(C.vertices[0], C.vertices[1]);
      EXPECT_TRUE(C.tds.is_valid(false));
      const Mesh out = improvement_complex_to_mesh_3(C);
      EXPECT_EQ(out.points.size(), 6u);
      EXPECT_EQ(out.tetrahedra.size(), 4u);
      EXPECT_EQ(count_not_positive_epeck(out), 0u);
      EXPECT_EQ(out.interface_triangles.size(), 8u); // the octahedron's faces
    }
  }
  EXPECT_GT(accepted, 0u);
  EXPECT_GT(mismatches, 0u) << "no configuration where double orientation is wrong";
  EXPECT_GT(refused_mismatches, 0u) << "no contraction the double test would have accepted wrongly";
}

// Contracts vh onto the first neighbour it legally may be (no quality condition); counts the
// refused neighbours.
bool contract_onto_a_neighbour(LDC::internal::Improvement_complex_3& C, LDC::internal::Edge_collapser_3& collapser,
                               LDC::internal::Improvement_complex_3::Vertex_handle vh, std::size_t& refused)
{
  std::vector<LDC::internal::Improvement_complex_3::Vertex_handle> around;
  C.tds.adjacent_vertices(vh, std::back_inserter(around));
  for(auto uh : around) {
    double q;
    if(!collapser.evaluate(vh, uh, q, false)) { ++refused; continue; }
    collapser.contract(vh, uh);
    return true;
  }
  return false;
}

// The mesh of a 12^3 polycrystal in an improvement complex with its strata and a contractor (the
// contractor refers to C and S: built in place, never copied).
struct Contraction_setup
{
  const LDC::Labeled_image_3<std::uint16_t> img = LDC::voronoi_polycrystal_3({12, 12, 12}, 5, 3);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  LDC::internal::Improvement_complex_3 C;
  LDC::internal::Box_planes_3 B;
  std::vector<LDC::internal::Vertex_stratum_3> S;
  std::unique_ptr<LDC::internal::Edge_collapser_3> collapser;
  Contraction_setup()
  {
    LDC::internal::build_improvement_complex_3(m, C);
    B = LDC::internal::improvement_box_3(C);
    S = LDC::internal::compute_vertex_strata_3(C, B);
    collapser.reset(new LDC::internal::Edge_collapser_3(C, S));
  }
  Contraction_setup(const Contraction_setup&) = delete;
};

// Any legal contraction, wanted or not, keeps every interface, box face and material volume: the
// cavity is retriangulated inside one material.
TEST(Improvement, LegalContractionsKeepInterfacesVolumesAndTopology)
{
  using namespace LDC::internal;
  Contraction_setup X;
  const auto& img = X.img;
  const Mesh& m = X.m;
  Improvement_complex_3& C = X.C;
  const auto& S = X.S;
  Edge_collapser_3& collapser = *X.collapser;
  std::size_t done = 0, refused = 0;
  for(std::size_t v = 0; v < C.vertices.size() && done < 300; v += 3) {
    const auto vh = C.vertices[v];
    if(vh == Improvement_complex_3::Vertex_handle() || S[v].kind != Move_kind_3::free) continue;
    done += contract_onto_a_neighbour(C, collapser, vh, refused);
  }
  EXPECT_GT(done, 100u);
  EXPECT_GT(refused, 0u);
  EXPECT_TRUE(C.tds.is_valid(false));
  const Mesh out = improvement_complex_to_mesh_3(C);
  EXPECT_EQ(out.points.size() + done, m.points.size());
  EXPECT_EQ(count_not_positive_epeck(out), 0u);
  EXPECT_EQ(ranked_triangle_set(out), ranked_triangle_set(m));
  const auto v0 = volumes(m), v1 = volumes(out);
  for(const auto& e : v0) EXPECT_NEAR(v1.at(e.first), e.second, 1e-9 * e.second) << "material " << e.first;
  EXPECT_EQ(neutral_failures(out, img), 0u);
}

// Box-face vertices (group 3, one material) contracted onto neighbours in their box plane, legal
// ones only: interfaces and material volumes stay, every box vertex stays exactly in its planes,
// and the mesh passes the mesher-neutral validator; a neighbour off the plane is refused.
TEST(Improvement, LegalBoxFaceContractionsKeepTheBoxInterfacesAndVolumes)
{
  using namespace LDC::internal;
  Contraction_setup X;
  const auto& img = X.img;
  const Mesh& m = X.m;
  Improvement_complex_3& C = X.C;
  const Box_planes_3& B = X.B;
  const auto& S = X.S;
  Edge_collapser_3& collapser = *X.collapser;
  std::size_t done = 0, refused = 0, off_plane = 0;
  for(std::size_t v = 0; v < C.vertices.size(); ++v) {
    const auto vh = C.vertices[v];
    if(vh == Improvement_complex_3::Vertex_handle() || S[v].kind != Move_kind_3::plane || S[v].group != 3) continue;
    std::vector<Improvement_complex_3::Vertex_handle> around;
    C.tds.adjacent_vertices(vh, std::back_inserter(around));
    for(auto uh : around) {
      if(uh == C.infinite) continue;
      double q;
      const bool legal = collapser.evaluate(vh, uh, q, false);
      if(uh->point()[S[v].axis] != S[v].plane_value[0]) {
        ++off_plane;
        EXPECT_FALSE(legal);
      }
    }
    done += contract_onto_a_neighbour(C, collapser, vh, refused);
  }
  EXPECT_GT(done, 50u);
  EXPECT_GT(off_plane, 0u);
  EXPECT_EQ(collapser.interface_collapses, 0u);
  EXPECT_TRUE(C.tds.is_valid(false));
  const Mesh out = improvement_complex_to_mesh_3(C);
  EXPECT_EQ(out.points.size() + done, m.points.size());
  EXPECT_EQ(count_not_positive_epeck(out), 0u);
  const auto v0 = volumes(m), v1 = volumes(out);
  for(const auto& e : v0) EXPECT_NEAR(v1.at(e.first), e.second, 1e-9 * e.second) << "material " << e.first;
  // Every vertex on a box face of the input's box, by its exact coordinate, before and after.
  auto on_box = [&](const Mesh& x) {
    std::size_t n = 0;
    for(const auto& p : x.points)
      for(int d = 0; d < 3; ++d) n += p[d] == B.lo[d] || p[d] == B.hi[d];
    return n;
  };
  EXPECT_EQ(on_box(out) + done, on_box(m));
  EXPECT_EQ(neutral_failures(out, img), 0u);
}

// Sheet and curve vertices contracted along their sheet or curve, legal ones only, without regard
// to quality or volume: every material keeps the image's components and Euler characteristic,
// every tetrahedron stays positive under EPECK, the TDS stays valid.
TEST(Improvement, LegalInterfaceContractionsKeepEveryMaterialsTopology)
{
  using namespace LDC::internal;
  std::size_t curves = 0;
  for(std::uint64_t seed : {3u, 11u}) {
    const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 8, seed);
    const Mesh m = LDC::labeled_dual_contouring_3(img);
    Improvement_complex_3 C;
    build_improvement_complex_3(m, C);
    auto S = compute_vertex_strata_3(C, improvement_box_3(C));
    Edge_collapser_3 collapser(C, S);
    std::size_t sheet = 0, curve = 0, refused = 0;
    for(std::size_t v = 0; v < C.vertices.size(); ++v) {
      const auto vh = C.vertices[v];
      if(vh == Improvement_complex_3::Vertex_handle()) continue;
      const bool is_sheet = S[v].group == 5 && S[v].kind == Move_kind_3::surface;
      const bool is_curve = S[v].group == 6 && S[v].kind == Move_kind_3::curve;
      if(!is_sheet && !is_curve) continue;
      if(contract_onto_a_neighbour(C, collapser, vh, refused)) ++(is_sheet ? sheet : curve);
    }
    EXPECT_GT(sheet, 50u) << seed;
    curves += curve; // rare: the cone from a curve neighbour is seldom positive before smoothing
    EXPECT_GT(refused, 0u) << seed;
    EXPECT_EQ(collapser.interface_collapses, sheet + curve);
    EXPECT_TRUE(C.tds.is_valid(false));
    const Mesh out = improvement_complex_to_mesh_3(C);
    EXPECT_EQ(out.points.size() + sheet + curve, m.points.size());
    EXPECT_EQ(count_not_positive_epeck(out), 0u);
    EXPECT_EQ(neutral_failures(out, img), 0u) << seed;
    // Each curve vertex left still has its two curve neighbours (edges in more than two interface
    // faces) in the stratum the contractions kept up to date.
    std::vector<Improvement_complex_3::Cell_handle> star;
    std::map<std::uint32_t, int> edge_faces;
    std::size_t curve_vertices = 0;
    for(std::size_t v = 0; v < C.vertices.size(); ++v) {
      if(C.vertices[v] == Improvement_complex_3::Vertex_handle() || S[v].kind != Move_kind_3::curve || S[v].group != 6) continue;
      star.clear();
      C.tds.incident_cells(C.vertices[v], std::back_inserter(star));
      improvement_interface_edges_3(C.vertices[v], star, edge_faces);
      std::vector<std::uint32_t> on_curve;
      for(const auto& e : edge_faces)
        if(e.second > 2) on_curve.push_back(e.first);
      std::array<std::uint32_t, 2> kept{S[v].curve_neighbors[0], S[v].curve_neighbors[1]};
      std::sort(kept.begin(), kept.end());
      ASSERT_EQ(on_curve.size(), 2u) << v;
      EXPECT_EQ(on_curve[0], kept[0]) << v;
      EXPECT_EQ(on_curve[1], kept[1]) << v;
      ++curve_vertices;
    }
    EXPECT_GT(curve_vertices, 0u);
  }
  EXPECT_GT(curves, 0u);
}

// The smoother keeps a moved interface vertex on the unimproved interface, not its faces' centres;
// `interface_distance` bounds those: no move takes them farther than the bound and than before.
// Without the bound some moves do (so the bound is what holds them).
TEST(Improvement, InterfaceDistanceBoundsTheFacesOfMovedInterfaceVertices)
{
  using namespace LDC::internal;
  const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 5, 1);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  const double bound = 0.05;
  for(double distance : {bound, 0.0}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(m, C);
    Improvement_reference_3 R;
    R.build(improvement_complex_interfaces_3(C));
    const auto S = compute_vertex_strata_3(C, improvement_box_3(C));
    Vertex_smoother_3 smoother(C, S, R, nullptr, distance), judge(C, S, R);
    std::size_t moved = 0, farther = 0;
    for(std::uint32_t v = 0; v < C.vertices.size(); ++v) {
      if(S[v].kind != Move_kind_3::surface && S[v].kind != Move_kind_3::curve) continue;
      const double before = judge.interface_deviation(v);
      if(!smoother.smooth(v)) continue;
      ++moved;
      farther += judge.interface_deviation(v) > std::max(bound, before) + 1e-12;
    }
    EXPECT_GT(moved, 50u) << distance;
    if(distance > 0) EXPECT_EQ(farther, 0u);
    else EXPECT_GT(farther, 0u);
  }
}

// The improved interfaces, sampled inside their faces (a barycentric grid of 0.2 voxel), lie
// within issue 9's half voxel of the unimproved ones under the mesher's interface distance (0.4
// voxel). The operations judged only the faces' centres before: faces of 5-10 voxels on
// quadDomainCube's curved surface against the background then bulged 0.86 voxel off it inside,
// and mickey's 0.71 (bench/README, "Interface distance inside the faces").
TEST(Improvement, ImprovedInterfacesStayWithinHalfAVoxelInsideTheirFaces)
{
  typedef LDC::Tetrahedral_mesh_3::Kernel K;
  typedef std::vector<K::Triangle_3>::const_iterator It;
  typedef CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, It>>> Tree;
  for(const char* f : {"/test/data/cgal_quad_domain_cube/quadDomainCube.inr", "/test/data/cleaver_mickey/mickey.nrrd"}) {
    std::visit([&](const auto& image) {
      const auto& sp = image.spacing();
      const double vox = std::min(std::min(double(sp[0]), double(sp[1])), double(sp[2]));
      const Mesh m = LDC::labeled_dual_contouring_3(image);
      const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_interface_distance(0.4 * vox));
      std::vector<K::Triangle_3> tris;
      for(const auto& t : m.interface_triangles) tris.emplace_back(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
      Tree tree(tris.begin(), tris.end());
      tree.accelerate_distance_queries();
      double worst = 0;
      std::size_t moved = 0;
      for(const auto& t : im.interface_triangles) {
        const auto &a = im.points[t[0]], &b = im.points[t[1]], &c = im.points[t[2]];
        const double longest = std::sqrt(std::max(CGAL::squared_distance(a, b), std::max(CGAL::squared_distance(b, c), CGAL::squared_distance(c, a))));
        const int n = std::max(1, int(std::ceil(longest / (0.2 * vox))));
        for(int i = 0; i <= n; ++i)
          for(int j = 0; i + j <= n; ++j) {
            const double u = double(i) / n, v = double(j) / n, w = double(n - i - j) / n;
            const K::Point_3 p(u * a.x() + v * b.x() + w * c.x(), u * a.y() + v * b.y() + w * c.y(), u * a.z() + v * b.z() + w * c.z());
            const double d = std::sqrt(tree.squared_distance(p)) / vox;
            worst = std::max(worst, d);
            moved += d > 0.05;
          }
      }
      EXPECT_LE(worst, 0.5) << f;
      EXPECT_GT(moved, 100u) << f; // the interfaces did move
      EXPECT_EQ(count_not_positive_epeck(im), 0u) << f;
      EXPECT_EQ(neutral_failures(im, image), 0u) << f;
    }, LDC::IO::read_label_image(std::string(LDC_SOURCE_DIR) + f));
  }
}

// The rounds' waves (waves_3.h): the cells of a wave are worked on in parallel, so the mesh must
// not depend on the threads: the same bits with `parallel` off, with TBB's default threads and in
// arenas of one and of two threads; and it is a valid improved mesh.
TEST(Improvement, WavesGiveTheSameMeshOnAnyNumberOfThreads)
{
  const auto image = LDC::IO::read_label_image(std::string(LDC_SOURCE_DIR) + "/test/data/cleaver_mickey/mickey.nrrd");
  std::visit([&](const auto& im) {
    const Mesh m = LDC::labeled_dual_contouring_3(im);
    auto improve = [&](bool parallel, LDC::Improvement_statistics_3& st) {
      return LDC::improve_tetrahedral_mesh_3(m, params::parallel(parallel).improvement_interface_distance(0.4).improvement_statistics(&st));
    };
    LDC::Improvement_statistics_3 s0, s1;
    const Mesh a = improve(false, s0), b = improve(true, s1);
    std::vector<Mesh> others = {b};
#ifdef CGAL_LINKED_WITH_TBB
    for(int threads : {1, 2}) {
      tbb::task_arena arena(threads);
      LDC::Improvement_statistics_3 s;
      arena.execute([&] { others.push_back(improve(true, s)); });
      EXPECT_EQ(s.waves, s0.waves) << threads;
    }
#endif
    for(const Mesh& o : others) {
      EXPECT_TRUE(o.points == a.points);
      EXPECT_TRUE(o.tetrahedra == a.tetrahedra);
      EXPECT_TRUE(o.tetrahedron_materials == a.tetrahedron_materials);
      EXPECT_TRUE(o.interface_triangles == a.interface_triangles);
      EXPECT_TRUE(o.triangle_materials == a.triangle_materials);
    }
    EXPECT_EQ(s1.waves, s0.waves);
    EXPECT_EQ(s1.wave_cells, s0.wave_cells);
    EXPECT_GT(s0.wave_cells, 1000u);          // mickey: 4,287 cells in 761 waves
    EXPECT_GT(s0.wave_cells, 2 * s0.waves);   // waves of more than one cell
    EXPECT_GT(s0.worst_quality_after, s0.worst_quality_before + 5);
    EXPECT_EQ(count_not_positive_epeck(a), 0u);
    EXPECT_EQ(neutral_failures(a, im), 0u);
  }, image);
}

// The paper's rule of one junction-curve edge per tetrahedron (curve_edges_3.h): a curve vertex
// with both its curve neighbours in a tetrahedron breaks it; two curve edges through a junction
// point (two curves) do not; once a curve vertex is contracted onto a neighbour, its two
// neighbours are neighbours.
TEST(Improvement, TwoEdgesOnOneJunctionCurve)
{
  using namespace LDC::internal;
  // The curve 0 - 1 - 2 - 3 between junction points 0 and 3; another curve 0 - 7 - 8 leaves 0;
  // vertices 4 to 6 lie on sheets.
  std::vector<Vertex_stratum_3> S(9);
  for(auto& s : S) { s.group = 5; s.kind = Move_kind_3::surface; }
  for(std::uint32_t p : {0u, 3u}) { S[p].group = 7; S[p].kind = Move_kind_3::point; }
  auto curve = [&](std::uint32_t v, std::uint32_t a, std::uint32_t b) {
    S[v].group = 6;
    S[v].kind = Move_kind_3::curve;
    S[v].curve_neighbors[0] = a;
    S[v].curve_neighbors[1] = b;
  };
  curve(1, 0, 2);
  curve(2, 1, 3);
  curve(7, 0, 8);
  curve(8, 7, 6);
  auto two = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, const Curve_contraction_3& k) {
    const std::uint32_t ids[4] = {a, b, c, d};
    return improvement_two_curve_edges_3(S, ids, k);
  };
  const Curve_contraction_3 none;
  EXPECT_TRUE(two(0, 1, 2, 4, none));
  EXPECT_TRUE(two(4, 2, 1, 3, none));
  EXPECT_TRUE(two(0, 1, 2, Improvement_complex_3::infinite_id, none));
  EXPECT_FALSE(two(0, 1, 4, 5, none));  // one curve edge
  EXPECT_FALSE(two(1, 0, 7, 4, none));  // two curves through the junction point 0
  EXPECT_FALSE(two(0, 1, 3, 4, none));
  // Contract 2 onto 1: the curve becomes 0 - 1 - 3.
  Curve_contraction_3 k;
  k.v = 2;
  k.u = 1;
  k.w = 3;
  EXPECT_TRUE(two(0, 1, 3, 4, k));
  EXPECT_FALSE(two(1, 3, 4, 5, k));
  EXPECT_FALSE(two(0, 1, 4, 5, k));
}

// The improvement's rounds make tetrahedra with two edges on one junction curve (the extraction
// makes none); the pass after them separates a quarter or more of them (a third here, 60% on the
// larger polycrystals) with the quality figures still those the rounds reach on this input, and
// the count it reports is what the strata of the output give.
TEST(Improvement, TetrahedraWithTwoEdgesOnOneCurveAreSeparated)
{
  using namespace LDC::internal;
  const auto img = LDC::voronoi_polycrystal_3({24, 24, 24}, 6, 1);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  auto count = [](const Mesh& x) {
    Improvement_complex_3 C;
    build_improvement_complex_3(x, C);
    return two_curve_edge_tetrahedra_3(C, compute_vertex_strata_3(C, improvement_box_3(C))).size();
  };
  EXPECT_EQ(count(m), 0u);
  LDC::Improvement_statistics_3 st;
  const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_interface_distance(0.4).improvement_statistics(&st));
  EXPECT_GT(st.two_curve_edge_tetrahedra, 20u);
  EXPECT_LE(4 * st.two_curve_edge_tetrahedra_left, 3 * st.two_curve_edge_tetrahedra);
  EXPECT_EQ(count(im), st.two_curve_edge_tetrahedra_left);
  LDC::Mesh_statistics_3 q;
  LDC::compute_mesh_quality_3(im, q);
  EXPECT_GE(q.min_dihedral.min, 20.0);
  EXPECT_LE(q.edge_ratio.max, 6.0);
  EXPECT_EQ(count_not_positive_epeck(im), 0u);
  EXPECT_EQ(neutral_failures(im, img), 0u);
}

// A vertex inside one material with four tetrahedra (the centre of a 1-4 split of a regular
// tetrahedron) is removed after the rounds (the paper's valence-4 removal): one tetrahedron is
// left, the regular one. With one of the four of another material the vertex is on an interface
// and stays, as do the two materials.
TEST(Improvement, ValenceFourVerticesInsideAMaterialAreRemoved)
{
  const double r = std::sqrt(2.0);
  const std::vector<Point_3> P = {{1, 0, -1 / r}, {-1, 0, -1 / r}, {0, 1, 1 / r}, {0, -1, 1 / r}, {0.05, 0.02, -0.03}};
  const std::vector<std::array<std::uint32_t, 4>> T = {{0, 1, 2, 4}, {0, 1, 3, 4}, {0, 2, 3, 4}, {1, 2, 3, 4}};
  for(const std::uint32_t other : {1u, 2u}) {
    const Mesh m = hand_mesh(P, T, {1, 1, 1, other});
    LDC::Improvement_statistics_3 st;
    const Mesh im = LDC::improve_tetrahedral_mesh_3(m, params::improvement_rounds(0).improvement_statistics(&st));
    if(other == 1) {
      EXPECT_EQ(st.valence_4_vertices, 1u);
      EXPECT_EQ(st.valence_4_removals, 1u);
      ASSERT_EQ(im.tetrahedra.size(), 1u);
      EXPECT_EQ(im.points.size(), 4u);
      EXPECT_GT(worst_min_dihedral(im), 70.5);
    } else {
      EXPECT_EQ(st.valence_4_vertices, 0u);
      EXPECT_EQ(im.tetrahedra.size(), 4u);
      EXPECT_EQ(std::set<std::uint32_t>(im.tetrahedron_materials.begin(), im.tetrahedron_materials.end()),
                (std::set<std::uint32_t>{1, 2}));
    }
    EXPECT_EQ(count_not_positive_epeck(im), 0u);
  }
}

// Junction points and curve vertices: without an interface distance the smoother leaves junction
// points where they are and curve vertices on the unimproved polylines; with a distance D they move,
// each within D of its junction point or polyline, box vertices keeping their planes exactly, every
// tetrahedron positive and each material's topology that of the image.
TEST(Improvement, JunctionsMoveOnlyWithinTheInterfaceDistance)
{
  using namespace LDC::internal;
  const auto img = LDC::voronoi_polycrystal_3({12, 12, 12}, 8, 3);
  const Mesh m = LDC::labeled_dual_contouring_3(img);
  const double D = 0.3;
  for(double distance : {0.0, D}) {
    Improvement_complex_3 C;
    build_improvement_complex_3(m, C);
    Improvement_reference_3 R;
    R.build(improvement_complex_interfaces_3(C));
    const Box_planes_3 B = improvement_box_3(C);
    const auto S = compute_vertex_strata_3(C, B);
    // The unimproved polylines: every curve edge, in the reference's coordinates.
    std::vector<std::array<std::uint32_t, 2>> curve_edges;
    std::size_t points = 0, on_box = 0;
    for(std::uint32_t v = 0; v < S.size(); ++v) {
      if(S[v].kind == Move_kind_3::curve)
        for(std::uint32_t w : S[v].curve_neighbors) curve_edges.push_back({v, w});
      if(S[v].kind == Move_kind_3::point) {
        ++points;
        on_box += S[v].plane_axis[0] >= 0;
        EXPECT_TRUE(S[v].group == 7 || S[v].group == 3 || S[v].group == 2) << v;
      }
    }
    ASSERT_GT(points, 10u);
    ASSERT_GT(on_box, 0u);
    ASSERT_GT(curve_edges.size(), 20u);
    Vertex_smoother_3 smoother(C, S, R, nullptr, distance);
    std::size_t moved_points = 0, moved_curves = 0;
    for(int sweep = 0; sweep < 3; ++sweep)
      for(std::uint32_t v = 0; v < S.size(); ++v)
        if(S[v].kind == Move_kind_3::point || S[v].kind == Move_kind_3::curve)
          if(smoother.smooth(v)) ++(S[v].kind == Move_kind_3::point ? moved_points : moved_curves);
    double point_far = 0, curve_far = 0;
    std::size_t off_curve = 0;
    for(std::uint32_t v = 0; v < S.size(); ++v) {
      const auto& p = C.vertices[v]->point();
      const Improvement_vector_3 x = {p.x(), p.y(), p.z()};
      for(int k = 0; k < 2; ++k)
        if(S[v].plane_axis[k] >= 0) EXPECT_EQ(p[S[v].plane_axis[k]], S[v].plane_value[k]) << v;
      if(S[v].kind == Move_kind_3::point) {
        const auto e = iv_sub(x, R.points[v]);
        point_far = std::max(point_far, std::sqrt(iv_dot(e, e)));
      }
      if(S[v].kind == Move_kind_3::curve) {
        double d2 = std::numeric_limits<double>::infinity();
        for(const auto& e : curve_edges) {
          const auto c = iv_sub(closest_on_segment_3(x, R.points[e[0]], R.points[e[1]]), x);
          d2 = std::min(d2, iv_dot(c, c));
        }
        curve_far = std::max(curve_far, std::sqrt(d2));
        off_curve += std::sqrt(d2) > 1e-6;
      }
    }
    if(distance == 0) {
      EXPECT_EQ(moved_points, 0u);
      EXPECT_EQ(point_far, 0.0);
      EXPECT_LT(curve_far, 1e-9);
      EXPECT_GT(moved_curves, 0u); // along the polylines
    } else {
      EXPECT_GT(moved_points, 5u);
      EXPECT_GT(off_curve, 10u);
      EXPECT_LE(point_far, D * (1 + 1e-12));
      EXPECT_LE(curve_far, D * (1 + 1e-12));
    }
    const Mesh out = improvement_complex_to_mesh_3(C);
    EXPECT_EQ(count_not_positive_epeck(out), 0u);
    EXPECT_EQ(neutral_failures(out, img), 0u) << distance;
  }
}

// A grain of one tetrahedron inside another material: contracting any of its edges would remove
// the grain (or pinch it), and the link condition of its material refuses each one; an edge of an
// interface sheet elsewhere passes it.
TEST(Improvement, LinkConditionRefusesContractingAOneTetrahedronGrain)
{
  using namespace LDC::internal;
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  const auto img = LDC::voronoi_polycrystal_3({8, 8, 8}, 1, 5);
  Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false));
  Improvement_complex_3 C0;
  build_improvement_complex_3(m, C0);
  const auto S0 = compute_vertex_strata_3(C0, improvement_box_3(C0));
  // An interior tetrahedron whose vertices are all material-interior becomes a grain.
  std::size_t grain = m.tetrahedra.size();
  for(std::size_t t = 0; t < m.tetrahedra.size() && grain == m.tetrahedra.size(); ++t) {
    bool free = true;
    for(std::uint32_t v : m.tetrahedra[t]) free &= S0[v].kind == Move_kind_3::free;
    if(free) grain = t;
  }
  ASSERT_LT(grain, m.tetrahedra.size());
  const std::uint32_t other = m.tetrahedron_materials[grain] + 1;
  m.tetrahedron_materials[grain] = other;
  Improvement_complex_3 C;
  build_improvement_complex_3(m, C);
  const auto T = m.tetrahedra[grain];
  std::vector<Cell_handle> star_v, star_u;
  Link_condition_3 lc;
  for(int i = 0; i < 4; ++i)
    for(int j = 0; j < 4; ++j) {
      if(i == j) continue;
      const auto v = C.vertices[T[i]], u = C.vertices[T[j]];
      star_v.clear();
      star_u.clear();
      C.tds.incident_cells(v, std::back_inserter(star_v));
      C.tds.incident_cells(u, std::back_inserter(star_u));
      const std::vector<std::uint32_t> labels{other - 1, other};
      EXPECT_FALSE(lc.holds(v, u, star_v, star_u, labels)) << i << " onto " << j;
    }
  // A sheet edge of a real interface passes.
  const auto img2 = LDC::voronoi_polycrystal_3({10, 10, 10}, 4, 7);
  const Mesh m2 = LDC::labeled_dual_contouring_3(img2);
  Improvement_complex_3 C2;
  build_improvement_complex_3(m2, C2);
  const auto S2 = compute_vertex_strata_3(C2, improvement_box_3(C2));
  std::size_t passed = 0;
  std::vector<Improvement_complex_3::Vertex_handle> around;
  for(std::size_t v = 0; v < C2.vertices.size() && passed == 0; ++v) {
    if(S2[v].kind != Move_kind_3::surface || S2[v].group != 5) continue;
    const auto vh = C2.vertices[v];
    star_v.clear();
    C2.tds.incident_cells(vh, std::back_inserter(star_v));
    std::vector<std::uint32_t> labels{S2[v].pair[0], S2[v].pair[1]};
    around.clear();
    C2.tds.adjacent_vertices(vh, std::back_inserter(around));
    for(auto uh : around) {
      if(S2[uh->info()].kind != Move_kind_3::surface) continue;
      star_u.clear();
      C2.tds.incident_cells(uh, std::back_inserter(star_u));
      passed += lc.holds(vh, uh, star_v, star_u, labels);
    }
  }
  EXPECT_GT(passed, 0u);
}

TEST(RobustPredicates, RandomOperationsOnGridSnappedMesh)
{
  const auto img = LDC::voronoi_polycrystal_3({8, 8, 8}, 5, 9);
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::use_qef(false));
  Mesh out;
  const std::size_t applied = random_operations(m, 4000, 99, &out);
  EXPECT_GT(applied, 500u);
  EXPECT_EQ(neutral_failures(out, img), 0u);
}
