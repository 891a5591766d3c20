// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_MESH_STATISTICS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_MESH_STATISTICS_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <ostream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#endif

// Two tetrahedra per SSE2 register in the statistics pass (every x86-64 has SSE2); defining
// CGAL_LDC_NO_QUALITY_PAIRS keeps the scalar loop (the same statistics).
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(CGAL_LDC_NO_QUALITY_PAIRS)
#include <emmintrin.h>
#define CGAL_LDC_QUALITY_PAIRS 1
#endif

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// What `labeled_dual_contouring_3()` did and how good the result is. Filled when
/// `parameters::statistics(&s)` is given; `compute_mesh_quality_3()` fills the quality part of
/// any mesh.
struct Mesh_statistics_3
{
  /// A quality measure over all elements: worst/best, mean, and a histogram of `bins` equal bins on
  /// [lo, hi] (values outside go to the end bins).
  struct Measure
  {
    std::string name;
    double min = 0, max = 0, mean = 0;
    double lo = 0, hi = 1;
    std::vector<std::size_t> histogram;
  };
  struct Material
  {
    std::uint32_t label = 0;
    std::size_t tetrahedra = 0;
    double mesh_volume = 0;
    /// Number of voxels with this label times the voxel volume (filled by the mesher).
    double voxel_volume = 0;
  };

  // Input and octree.
  std::array<std::size_t, 3> image_dimensions{{0, 0, 0}};
  std::array<std::size_t, 3> grid_points{{0, 0, 0}};
  std::size_t cell_size = 1;
  int octree_depth = 0;
  std::size_t image_cells = 0;
  std::size_t pad_cells = 0;
  std::size_t ambiguous_face_cells = 0; ///< some face has a diagonal pattern
  std::size_t ambiguous_body_cells = 0; ///< ambiguous, no ambiguous face
  std::size_t split_cells = 0;          ///< image cells split into 12 tetrahedra
  std::size_t split_pad_cells = 0;      ///< pad cells represented by two collapsed pieces
  std::size_t pieces = 0;
  std::size_t coarse_leaves = 0;        ///< adaptive octree: leaves larger than one cell
  int max_leaf_level = 0;               ///< adaptive octree: largest leaf is 2^level cells wide
  /// Adaptive octree diagnostics (bench_adaptive_3): why merges were refused, how many leaves
  /// balance split, cells per leaf level ("cells_level_L"), as (name, count).
  std::vector<std::pair<std::string, std::size_t>> adaptive_counts;
  std::size_t minimizers_reset = 0;     ///< moved towards their safe position by the orientation repair
  std::size_t coarse_minimizers_reset = 0; ///< of those, minimizers of leaves above one cell
  std::size_t repair_rounds = 0;
  /// Adaptive octree: materials meshed again with their cells at the finest level because their
  /// mesh volume was off their voxel volume by more than `volume_tolerance`, and the passes that
  /// took (parameters::volume_tolerance).
  std::vector<std::uint32_t> volume_refined_labels;
  std::size_t volume_passes = 0;
  /// The mesher's prediction of its peak memory (bytes; the mesh and one write of it included),
  /// made before the large allocations; what `parameters::max_memory` is compared with.
  std::size_t estimated_peak_bytes = 0;

  // Output.
  std::size_t vertices = 0;
  std::size_t tetrahedra = 0;
  std::size_t interface_triangles = 0;
  std::size_t boundary_triangles = 0;   ///< interface triangles on the image box

  /// Wall-clock seconds per stage, in pipeline order.
  std::vector<std::pair<std::string, double>> stage_seconds;
  double extraction_tets_per_second = 0;

  std::vector<Material> materials;
  Measure edge_ratio, volume, joe_liu, min_dihedral, max_dihedral, triangle_aspect;
};

namespace internal {

inline void init_measure_3(Mesh_statistics_3::Measure& m, const char* name, double lo, double hi, std::size_t bins)
{
  m.name = name;
  m.lo = lo;
  m.hi = hi;
  m.histogram.assign(bins, 0);
  m.min = std::numeric_limits<double>::infinity();
  m.max = -std::numeric_limits<double>::infinity();
  m.mean = 0;
}

// A measure while values are added: the bin scale computed once and the bins in the object, so
// that adding a value (five per tet) costs no division and no indirection.
struct Measure_accumulator_3
{
  double min, max, sum = 0, lo, scale;
  std::size_t n;
  std::array<std::size_t, 16> bins{};
  // At most 16 bins (init_measure_3 is given 9 or 10).
  explicit Measure_accumulator_3(const Mesh_statistics_3::Measure& m)
    : min(m.min), max(m.max), lo(m.lo), scale(double(m.histogram.size()) / (m.hi - m.lo)),
      n(std::min<std::size_t>(16, m.histogram.size()))
  {}
  void add(double x)
  {
    min = std::min(min, x);
    max = std::max(max, x);
    sum += x;
    const double f = (x - lo) * scale;
    ++bins[(f <= 0 || !(f == f)) ? 0 : std::min<std::size_t>(n - 1, std::size_t(f))];
  }
  void merge_into(Mesh_statistics_3::Measure& m) const
  {
    m.min = std::min(m.min, min);
    m.max = std::max(m.max, max);
    m.mean += sum;
    for(std::size_t i = 0; i < n; ++i) m.histogram[i] += bins[i];
  }
};

inline void finish_measure_3(Mesh_statistics_3::Measure& m, std::size_t count)
{
  if(count == 0) { m.min = m.max = m.mean = 0; return; }
  m.mean /= double(count);
}

typedef std::array<double, 3> Q_3;
inline Q_3 q_sub_3(const Q_3& a, const Q_3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Q_3 q_cross_3(const Q_3& a, const Q_3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
inline double q_dot_3(const Q_3& a, const Q_3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double q_norm_3(const Q_3& a) { return std::sqrt(q_dot_3(a, a)); }

} // namespace internal

/// Tet quality values of one tetrahedron: edge ratio (longest / shortest edge), signed volume,
/// Joe-Liu parameter 12 (3V)^(2/3) / sum of squared edges (1 for the regular tetrahedron), and the
/// smallest and largest dihedral angles in degrees.
struct Tetrahedron_quality
{
  double edge_ratio, volume, joe_liu, min_dihedral, max_dihedral;
};

namespace internal {

// The Joe-Liu parameter from a signed volume and the sum of the squared edges, and a dihedral
// angle in degrees from its cosine: the scalar tails of tetrahedron_quality(), tetrahedron_joe_liu()
// and the statistics' pairs, written once so that all give the same bits.
inline double joe_liu_3(double volume, double l2sum)
{
  const double v3 = 3.0 * std::max(0.0, volume);
  return l2sum > 0 ? 12.0 * std::cbrt(v3 * v3) / l2sum : 0.0;
}
inline double dihedral_degrees_3(double cosine) { return std::acos(cosine) * (180.0 / 3.14159265358979323846); }

// The squared edge lengths (in a fixed edge order), the signed volume and the Joe-Liu parameter
// from them: one piece of arithmetic for tetrahedron_quality() and tetrahedron_joe_liu(), so that
// both give the same bits.
struct Tet_lengths_3
{
  double l2[6];
  double l2sum = 0, volume = 0;
  explicit Tet_lengths_3(const Q_3 (&v)[4])
  {
    static const int E[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for(int i = 0; i < 6; ++i) {
      l2[i] = q_dot_3(q_sub_3(v[E[i][1]], v[E[i][0]]), q_sub_3(v[E[i][1]], v[E[i][0]]));
      l2sum += l2[i];
    }
    volume = q_dot_3(q_sub_3(v[1], v[0]), q_cross_3(q_sub_3(v[2], v[0]), q_sub_3(v[3], v[0]))) / 6.0;
  }
  double joe_liu() const { return joe_liu_3(volume, l2sum); }
};

} // namespace internal

/// The Joe-Liu parameter alone (the .vtu writer's cell data), the same value as
/// `tetrahedron_quality().joe_liu` without the dihedral angles' square roots and arc cosines.
inline double tetrahedron_joe_liu(const Tetrahedral_mesh_3::Point_3& p0, const Tetrahedral_mesh_3::Point_3& p1,
                                  const Tetrahedral_mesh_3::Point_3& p2, const Tetrahedral_mesh_3::Point_3& p3)
{
  using namespace internal;
  const Q_3 v[4] = {{p0.x(), p0.y(), p0.z()}, {p1.x(), p1.y(), p1.z()}, {p2.x(), p2.y(), p2.z()}, {p3.x(), p3.y(), p3.z()}};
  return Tet_lengths_3(v).joe_liu();
}

inline Tetrahedron_quality tetrahedron_quality(const Tetrahedral_mesh_3::Point_3& p0, const Tetrahedral_mesh_3::Point_3& p1,
                                               const Tetrahedral_mesh_3::Point_3& p2, const Tetrahedral_mesh_3::Point_3& p3)
{
  using namespace internal;
  const Q_3 v[4] = {{p0.x(), p0.y(), p0.z()}, {p1.x(), p1.y(), p1.z()}, {p2.x(), p2.y(), p2.z()}, {p3.x(), p3.y(), p3.z()}};
  const Tet_lengths_3 tl(v);
  double lmin2 = std::numeric_limits<double>::infinity(), lmax2 = 0;
  for(double l2 : tl.l2) {
    lmin2 = std::min(lmin2, l2);
    lmax2 = std::max(lmax2, l2);
  }
  Tetrahedron_quality q;
  // Divisions and square roots are most of this function's cost (it runs once per tet of every
  // mesh): one of each for the edge ratio, one division per face normal.
  q.edge_ratio = lmin2 > 0 ? std::sqrt(lmax2 / lmin2) : std::numeric_limits<double>::infinity();
  q.volume = tl.volume;
  q.joe_liu = tl.joe_liu();
  // Face normals (outward for a positive tet): face i is opposite vertex i.
  static const int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  Q_3 n[4];
  for(int i = 0; i < 4; ++i) {
    n[i] = q_cross_3(q_sub_3(v[F[i][1]], v[F[i][0]]), q_sub_3(v[F[i][2]], v[F[i][0]]));
    const double l = q_norm_3(n[i]);
    const double r = l > 0 ? 1.0 / l : 0.0;
    for(double& c : n[i]) c *= r;
  }
  // acos is decreasing: the extreme angles come from the extreme cosines, two acos per tet.
  double cmin = 1, cmax = -1;
  for(int i = 0; i < 4; ++i)
    for(int j = i + 1; j < 4; ++j) {
      const double c = std::max(-1.0, std::min(1.0, -q_dot_3(n[i], n[j])));
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
    }
  q.min_dihedral = dihedral_degrees_3(cmax);
  q.max_dihedral = dihedral_degrees_3(cmin);
  return q;
}

namespace internal {

#ifdef CGAL_LDC_QUALITY_PAIRS
// tetrahedron_quality() of two tetrahedra at once, one per lane: lane by lane the same IEEE
// operations in the same order (so the same bits, test Statistics.PairedQualityHasTheBitsOfTetrahedronQuality),
// with everything but the arc cosines and cube roots done for both in one instruction. The
// statistics pass runs once per tetrahedron of every mesh; this took a third off it (bench/README,
// "Statistics in pairs").
struct Tetrahedron_quality_pair_3
{
  __m128d x[3][4]; // coordinate, vertex; lane 0 the first tetrahedron, lane 1 the second

  typedef std::array<const Tetrahedral_mesh_3::Point_3*, 4> Corners;
  void set(const Corners& a, const Corners& b)
  {
    for(int i = 0; i < 4; ++i) {
      x[0][i] = _mm_set_pd(b[i]->x(), a[i]->x());
      x[1][i] = _mm_set_pd(b[i]->y(), a[i]->y());
      x[2][i] = _mm_set_pd(b[i]->z(), a[i]->z());
    }
  }

  // out[0] and, if n == 2, out[1].
  void compute(Tetrahedron_quality* out, int n) const
  {
    static const int E[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    static const int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    // std::min(a, b) is (b < a ? b : a), which is MINPD(b, a); the same for max.
    auto vmin = [](__m128d a, __m128d b) { return _mm_min_pd(b, a); };
    auto vmax = [](__m128d a, __m128d b) { return _mm_max_pd(b, a); };
    auto sub = [](__m128d a, __m128d b) { return _mm_sub_pd(a, b); };
    auto mul = [](__m128d a, __m128d b) { return _mm_mul_pd(a, b); };
    auto dot = [&](const __m128d* a, const __m128d* b) {
      return _mm_add_pd(_mm_add_pd(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]));
    };
    auto cross = [&](const __m128d* a, const __m128d* b, __m128d* r) {
      r[0] = sub(mul(a[1], b[2]), mul(a[2], b[1]));
      r[1] = sub(mul(a[2], b[0]), mul(a[0], b[2]));
      r[2] = sub(mul(a[0], b[1]), mul(a[1], b[0]));
    };
    auto edge = [&](int from, int to, __m128d* d) {
      for(int c = 0; c < 3; ++c) d[c] = sub(x[c][to], x[c][from]);
    };
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), minus_one = _mm_set1_pd(-1.0),
                  inf = _mm_set1_pd(std::numeric_limits<double>::infinity()), sign = _mm_set1_pd(-0.0);
    // Tet_lengths_3.
    __m128d l2sum = zero, lmin2 = inf, lmax2 = zero;
    for(int e = 0; e < 6; ++e) {
      __m128d d[3];
      edge(E[e][0], E[e][1], d);
      const __m128d l2 = dot(d, d);
      l2sum = _mm_add_pd(l2sum, l2);
      lmin2 = vmin(lmin2, l2);
      lmax2 = vmax(lmax2, l2);
    }
    __m128d u[3], v[3], w[3], vw[3];
    edge(0, 1, u);
    edge(0, 2, v);
    edge(0, 3, w);
    cross(v, w, vw);
    const __m128d volume = _mm_div_pd(dot(u, vw), _mm_set1_pd(6.0));
    const __m128d positive = _mm_cmpgt_pd(lmin2, zero);
    const __m128d ratio = _mm_or_pd(_mm_and_pd(positive, _mm_sqrt_pd(_mm_div_pd(lmax2, lmin2))), _mm_andnot_pd(positive, inf));
    __m128d n4[4][3];
    for(int i = 0; i < 4; ++i) {
      __m128d a[3], b[3];
      edge(F[i][0], F[i][1], a);
      edge(F[i][0], F[i][2], b);
      cross(a, b, n4[i]);
      const __m128d l = _mm_sqrt_pd(dot(n4[i], n4[i]));
      const __m128d r = _mm_and_pd(_mm_cmpgt_pd(l, zero), _mm_div_pd(one, l));
      for(int c = 0; c < 3; ++c) n4[i][c] = mul(n4[i][c], r);
    }
    __m128d cmin = one, cmax = minus_one;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j) {
        const __m128d c = vmax(minus_one, vmin(one, _mm_xor_pd(dot(n4[i], n4[j]), sign)));
        cmin = vmin(cmin, c);
        cmax = vmax(cmax, c);
      }
    double l2s[2], vol[2], er[2], cn[2], cx[2];
    _mm_storeu_pd(l2s, l2sum);
    _mm_storeu_pd(vol, volume);
    _mm_storeu_pd(er, ratio);
    _mm_storeu_pd(cn, cmin);
    _mm_storeu_pd(cx, cmax);
    for(int b = 0; b < n; ++b) {
      Tetrahedron_quality& q = out[b];
      q.edge_ratio = er[b];
      q.volume = vol[b];
      q.joe_liu = joe_liu_3(vol[b], l2s[b]);
      q.min_dihedral = dihedral_degrees_3(cx[b]);
      q.max_dihedral = dihedral_degrees_3(cn[b]);
    }
  }
};
#endif

} // namespace internal

/// Aspect ratio 2 r_in / r_out of a triangle (1 for the equilateral one, 0 when flat).
inline double triangle_aspect_ratio(const Tetrahedral_mesh_3::Point_3& p0, const Tetrahedral_mesh_3::Point_3& p1,
                                    const Tetrahedral_mesh_3::Point_3& p2)
{
  using namespace internal;
  const Q_3 a = {p0.x(), p0.y(), p0.z()}, b = {p1.x(), p1.y(), p1.z()}, c = {p2.x(), p2.y(), p2.z()};
  const double la = q_norm_3(q_sub_3(b, c)), lb = q_norm_3(q_sub_3(c, a)), lc = q_norm_3(q_sub_3(a, b));
  const double area = 0.5 * q_norm_3(q_cross_3(q_sub_3(b, a), q_sub_3(c, a)));
  const double s = 0.5 * (la + lb + lc);
  if(!(area > 0) || !(s > 0)) return 0;
  const double r_in = area / s, r_out = la * lb * lc / (4 * area);
  return 2 * r_in / r_out;
}

namespace internal {
// Runs f(chunk) for chunks 0..n-1, in parallel when TBB is there. Chunks are fixed by the input
// size only, and merged in chunk order, so the statistics do not depend on the schedule.
template <class F>
void for_each_chunk_3(std::size_t n, const F& f)
{
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t c) { f(c); });
#else
  for(std::size_t c = 0; c < n; ++c) f(c);
#endif
}

// The parallel chunks of compute_mesh_quality_3() for nt tetrahedra; it makes two passes over them.
inline std::size_t quality_chunks_3(std::size_t nt) { return std::max<std::size_t>(1, std::min<std::size_t>(64, nt / 8192)); }

// Signed volume of tetrahedron t of `mesh`.
inline double tetrahedron_volume_3(const Tetrahedral_mesh_3& mesh, std::size_t t)
{
  const auto& T = mesh.tetrahedra[t];
  const auto &a = mesh.points[T[0]], &b = mesh.points[T[1]], &c = mesh.points[T[2]], &d = mesh.points[T[3]];
  const Q_3 u = {b.x() - a.x(), b.y() - a.y(), b.z() - a.z()}, v = {c.x() - a.x(), c.y() - a.y(), c.z() - a.z()},
            w = {d.x() - a.x(), d.y() - a.y(), d.z() - a.z()};
  return q_dot_3(u, q_cross_3(v, w)) / 6.0;
}
} // namespace internal

/// Fills the counts, per-material mesh volumes and quality measures of `s` from `mesh`
/// (keeps `voxel_volume` of materials already listed). `chunk_done`, when given, is called (from
/// any thread) after each of the `2 * internal::quality_chunks_3(tetrahedra)` pieces of work.
inline void compute_mesh_quality_3(const Tetrahedral_mesh_3& mesh, Mesh_statistics_3& s,
                                   const std::function<void()>& chunk_done = {})
{
  using namespace internal;
  s.vertices = mesh.points.size();
  s.tetrahedra = mesh.tetrahedra.size();
  s.interface_triangles = mesh.interface_triangles.size();
  s.boundary_triangles = 0;
  for(const auto& m : mesh.triangle_materials) s.boundary_triangles += (m[1] == outside_label);
  init_measure_3(s.edge_ratio, "edge_ratio", 1, 11, 10);
  init_measure_3(s.volume, "volume", 0, 1, 10);
  init_measure_3(s.joe_liu, "joe_liu", 0, 1, 10);
  init_measure_3(s.min_dihedral, "min_dihedral_deg", 0, 90, 9);
  init_measure_3(s.max_dihedral, "max_dihedral_deg", 90, 180, 9);
  init_measure_3(s.triangle_aspect, "triangle_aspect", 0, 1, 10);
  const std::size_t nt = mesh.tetrahedra.size(), nf = mesh.interface_triangles.size();
  const std::size_t chunks = quality_chunks_3(nt);
  struct Chunk
  {
    Measure_accumulator_3 er, jl, mind, maxd, ta, vol; // vol: binned again after the first pass
    double vmax = 0;
    std::vector<std::pair<std::uint32_t, std::pair<double, std::size_t>>> mats; // runs of one material
  };
  std::vector<Chunk> ch(chunks, Chunk{Measure_accumulator_3(s.edge_ratio), Measure_accumulator_3(s.joe_liu),
                                      Measure_accumulator_3(s.min_dihedral), Measure_accumulator_3(s.max_dihedral),
                                      Measure_accumulator_3(s.triangle_aspect), Measure_accumulator_3(s.volume), 0, {}});
  for_each_chunk_3(chunks, [&](std::size_t k) {
    Chunk& c = ch[k];
#ifdef CGAL_LDC_QUALITY_PAIRS
    Tetrahedron_quality_pair_3 pair;
    Tetrahedron_quality qs[2];
#endif
    const std::size_t b = k * nt / chunks;
    for(std::size_t t = b, e = (k + 1) * nt / chunks; t < e; ++t) {
#ifdef CGAL_LDC_QUALITY_PAIRS
      if((t - b) % 2 == 0) {
        auto corners = [&](std::size_t u) {
          const auto& T = mesh.tetrahedra[u];
          return Tetrahedron_quality_pair_3::Corners{&mesh.points[T[0]], &mesh.points[T[1]], &mesh.points[T[2]], &mesh.points[T[3]]};
        };
        pair.set(corners(t), corners(t + 1 < e ? t + 1 : t));
        pair.compute(qs, t + 1 < e ? 2 : 1);
      }
      const Tetrahedron_quality& q = qs[(t - b) % 2];
#else
      const auto& T = mesh.tetrahedra[t];
      const auto q = tetrahedron_quality(mesh.points[T[0]], mesh.points[T[1]], mesh.points[T[2]], mesh.points[T[3]]);
#endif
      c.er.add(q.edge_ratio);
      c.jl.add(q.joe_liu);
      c.mind.add(q.min_dihedral);
      c.maxd.add(q.max_dihedral);
      c.vmax = std::max(c.vmax, q.volume);
      const std::uint32_t m = mesh.tetrahedron_materials[t];
      if(c.mats.empty() || c.mats.back().first != m) c.mats.push_back({m, {0.0, 0}});
      c.mats.back().second.first += q.volume;
      ++c.mats.back().second.second;
    }
    for(std::size_t f = k * nf / chunks, e = (k + 1) * nf / chunks; f < e; ++f) {
      const auto& tr = mesh.interface_triangles[f];
      c.ta.add(triangle_aspect_ratio(mesh.points[tr[0]], mesh.points[tr[1]], mesh.points[tr[2]]));
    }
    if(chunk_done) chunk_done();
  });
  double vmax = 0;
  for(const auto& c : ch) vmax = std::max(vmax, c.vmax);
  // Volumes are binned relative to the largest tetrahedron, since the scale is the image's.
  s.volume.hi = vmax > 0 ? vmax : 1;
  for(auto& c : ch) c.vol = Measure_accumulator_3(s.volume);
  for_each_chunk_3(chunks, [&](std::size_t k) {
    Measure_accumulator_3& vol = ch[k].vol;
    for(std::size_t t = k * nt / chunks, e = (k + 1) * nt / chunks; t < e; ++t) vol.add(internal::tetrahedron_volume_3(mesh, t));
    if(chunk_done) chunk_done();
  });
  std::unordered_map<std::uint32_t, std::size_t> index;
  for(std::size_t i = 0; i < s.materials.size(); ++i) {
    index[s.materials[i].label] = i;
    s.materials[i].mesh_volume = 0;
    s.materials[i].tetrahedra = 0;
  }
  for(const auto& c : ch) {
    c.er.merge_into(s.edge_ratio);
    c.jl.merge_into(s.joe_liu);
    c.mind.merge_into(s.min_dihedral);
    c.maxd.merge_into(s.max_dihedral);
    c.vol.merge_into(s.volume);
    c.ta.merge_into(s.triangle_aspect);
    for(const auto& r : c.mats) {
      auto it = index.find(r.first);
      if(it == index.end()) {
        it = index.emplace(r.first, s.materials.size()).first;
        Mesh_statistics_3::Material mat;
        mat.label = r.first;
        s.materials.push_back(mat);
      }
      s.materials[it->second].mesh_volume += r.second.first;
      s.materials[it->second].tetrahedra += r.second.second;
    }
  }
  for(auto* m : {&s.edge_ratio, &s.volume, &s.joe_liu, &s.min_dihedral, &s.max_dihedral}) finish_measure_3(*m, nt);
  finish_measure_3(s.triangle_aspect, nf);
  std::sort(s.materials.begin(), s.materials.end(),
            [](const Mesh_statistics_3::Material& a, const Mesh_statistics_3::Material& b) { return a.label < b.label; });
}

namespace internal {
inline std::string fmt_double_3(double x)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}
inline void measure_json_3(std::ostream& out, const Mesh_statistics_3::Measure& m)
{
  out << "{\"min\": " << fmt_double_3(m.min) << ", \"max\": " << fmt_double_3(m.max) << ", \"mean\": " << fmt_double_3(m.mean)
      << ", \"histogram_range\": [" << fmt_double_3(m.lo) << ", " << fmt_double_3(m.hi) << "], \"histogram\": [";
  for(std::size_t i = 0; i < m.histogram.size(); ++i) out << (i ? ", " : "") << m.histogram[i];
  out << "]}";
}
} // namespace internal

/// Human-readable report.
inline void write_statistics_text(std::ostream& out, const Mesh_statistics_3& s)
{
  using internal::fmt_double_3;
  out << "image " << s.image_dimensions[0] << "x" << s.image_dimensions[1] << "x" << s.image_dimensions[2]
      << ", cell size " << s.cell_size << ", grid " << s.grid_points[0] << "x" << s.grid_points[1] << "x"
      << s.grid_points[2] << ", octree depth " << s.octree_depth << "\n";
  out << "cells: " << s.image_cells << " image, " << s.pad_cells << " pad; ambiguous: " << s.ambiguous_face_cells
      << " face, " << s.ambiguous_body_cells << " body; split: " << s.split_cells << " cells, " << s.split_pad_cells
      << " pad cells; pieces " << s.pieces << "\n";
  if(s.coarse_leaves)
    out << "adaptive octree: " << s.coarse_leaves << " leaves above one cell, largest " << (std::size_t(1) << s.max_leaf_level)
        << " cells wide\n";
  out << "minimizers reset by the orientation repair: " << s.minimizers_reset;
  if(s.coarse_leaves) out << ", " << s.coarse_minimizers_reset << " of them of coarse leaves";
  out << " (" << s.repair_rounds << " rounds)\n";
  if(!s.volume_refined_labels.empty()) {
    out << "materials meshed again at the finest level for their volume (" << s.volume_passes
        << (s.volume_passes == 1 ? " more pass):" : " more passes):");
    for(std::uint32_t l : s.volume_refined_labels) out << " " << l;
    out << "\n";
  }
  out << "mesh: " << s.vertices << " vertices, " << s.tetrahedra << " tetrahedra, " << s.interface_triangles
      << " interface triangles (" << s.boundary_triangles << " on the box)\n";
  out << "time:";
  for(const auto& st : s.stage_seconds) out << " " << st.first << " " << fmt_double_3(st.second) << "s";
  out << "\nextraction: " << fmt_double_3(s.extraction_tets_per_second) << " tets/s\n";
  for(const auto* m : {&s.edge_ratio, &s.volume, &s.joe_liu, &s.min_dihedral, &s.max_dihedral, &s.triangle_aspect}) {
    out << m->name << ": min " << fmt_double_3(m->min) << " max " << fmt_double_3(m->max) << " mean " << fmt_double_3(m->mean)
        << "  histogram [" << fmt_double_3(m->lo) << ", " << fmt_double_3(m->hi) << "]:";
    for(std::size_t c : m->histogram) out << " " << c;
    out << "\n";
  }
  out << "materials (label: tets, mesh volume / voxel volume):\n";
  for(const auto& m : s.materials)
    out << "  " << m.label << ": " << m.tetrahedra << ", " << fmt_double_3(m.mesh_volume) << " / " << fmt_double_3(m.voxel_volume) << "\n";
}

/// The same as one JSON object.
inline void write_statistics_json(std::ostream& out, const Mesh_statistics_3& s)
{
  using internal::fmt_double_3;
  out << "{\n  \"image_dimensions\": [" << s.image_dimensions[0] << ", " << s.image_dimensions[1] << ", "
      << s.image_dimensions[2] << "],\n  \"grid_points\": [" << s.grid_points[0] << ", " << s.grid_points[1] << ", "
      << s.grid_points[2] << "],\n  \"cell_size\": " << s.cell_size << ",\n  \"octree_depth\": " << s.octree_depth
      << ",\n  \"image_cells\": " << s.image_cells << ",\n  \"pad_cells\": " << s.pad_cells
      << ",\n  \"ambiguous_face_cells\": " << s.ambiguous_face_cells << ",\n  \"ambiguous_body_cells\": "
      << s.ambiguous_body_cells << ",\n  \"split_cells\": " << s.split_cells << ",\n  \"split_pad_cells\": "
      << s.split_pad_cells << ",\n  \"pieces\": " << s.pieces << ",\n  \"coarse_leaves\": " << s.coarse_leaves
      << ",\n  \"max_leaf_level\": " << s.max_leaf_level << ",\n  \"minimizers_reset\": " << s.minimizers_reset
      << ",\n  \"coarse_minimizers_reset\": " << s.coarse_minimizers_reset
      << ",\n  \"repair_rounds\": " << s.repair_rounds << ",\n  \"volume_passes\": " << s.volume_passes
      << ",\n  \"volume_refined_labels\": [";
  for(std::size_t i = 0; i < s.volume_refined_labels.size(); ++i) out << (i ? ", " : "") << s.volume_refined_labels[i];
  out << "]"
      << ",\n  \"estimated_peak_bytes\": " << s.estimated_peak_bytes << ",\n  \"vertices\": " << s.vertices
      << ",\n  \"tetrahedra\": " << s.tetrahedra << ",\n  \"interface_triangles\": " << s.interface_triangles
      << ",\n  \"boundary_triangles\": " << s.boundary_triangles << ",\n  \"stage_seconds\": {";
  for(std::size_t i = 0; i < s.stage_seconds.size(); ++i)
    out << (i ? ", " : "") << "\"" << s.stage_seconds[i].first << "\": " << fmt_double_3(s.stage_seconds[i].second);
  out << "},\n  \"extraction_tets_per_second\": " << fmt_double_3(s.extraction_tets_per_second) << ",\n  \"quality\": {";
  bool first = true;
  for(const auto* m : {&s.edge_ratio, &s.volume, &s.joe_liu, &s.min_dihedral, &s.max_dihedral, &s.triangle_aspect}) {
    out << (first ? "\n    \"" : ",\n    \"") << m->name << "\": ";
    internal::measure_json_3(out, *m);
    first = false;
  }
  out << "\n  },\n  \"materials\": [";
  for(std::size_t i = 0; i < s.materials.size(); ++i)
    out << (i ? ",\n    " : "\n    ") << "{\"label\": " << s.materials[i].label << ", \"tetrahedra\": " << s.materials[i].tetrahedra
        << ", \"mesh_volume\": " << fmt_double_3(s.materials[i].mesh_volume) << ", \"voxel_volume\": "
        << fmt_double_3(s.materials[i].voxel_volume) << "}";
  out << "\n  ]\n}\n";
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
