// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Helpers shared by test_topology_3.cpp and slow_topology_3.cpp: the mesher judged by the
// validator on one labeling, a failing labeling shrunk and reported, random labelings, and the
// two randomized sweeps (anisotropic images, overlapping balls) that both files run with their
// own seeds and counts. Only tests include this header (it uses GoogleTest's ADD_FAILURE).

#ifndef LDC_TEST_TOPOLOGY_SWEEP_3_H
#define LDC_TEST_TOPOLOGY_SWEEP_3_H

#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/internal/validate_sweep_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace ldc_test {

namespace LDC = CGAL::Labeled_dual_contouring;
typedef LDC::Labeled_image_3<std::uint16_t> Image;

// How the sweeps mesh: uniform (the default) or with the adaptive octree at a tolerance and
// largest leaf. The validator gets the same parameters (it judges against the finest reference
// in both cases).
struct Sweep_mesher
{
  bool adaptive = false;
  double tolerance = 0.5;
  std::size_t max_cell_size = 0;
};

inline Sweep_mesher& sweep_mesher()
{
  static Sweep_mesher m;
  return m;
}

// Sets the sweeps' mesher for the lifetime of the object.
class Scoped_sweep_mesher
{
public:
  explicit Scoped_sweep_mesher(const Sweep_mesher& m) : saved_(sweep_mesher()) { sweep_mesher() = m; }
  ~Scoped_sweep_mesher() { sweep_mesher() = saved_; }

private:
  Sweep_mesher saved_;
};

inline LDC::parameters::Named_parameters params(bool bg, bool parallel = false)
{
  // The mesher ignores lattice_checks; the validator judges the mesher's own meshes by all checks.
  auto np = LDC::parameters::mesh_background(bg).parallel(parallel).lattice_checks(true);
  const Sweep_mesher& m = sweep_mesher();
  np.adaptive(m.adaptive);
  if(m.adaptive) np.approximation_error(m.tolerance).max_cell_size(m.max_cell_size);
  return np;
}

// The mesher and the validator; an exception of the mesher is a failure too. `parallel` applies
// to the mesher only; the validator always runs sequentially.
template <class Oracle>
bool run_case(const Oracle& oracle, bool bg, std::string* what, LDC::Validation_report_3* out = nullptr,
              bool parallel = false)
{
  try {
    const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(oracle, params(bg, parallel));
    LDC::Validation_report_3 r = LDC::validate_tetrahedral_mesh_3(mesh, oracle, params(bg));
    if(what) *what = r.text();
    const bool ok = r.ok();
    if(out) *out = std::move(r);
    return ok;
  } catch(const std::exception& e) {
    if(what) *what = std::string("mesher threw: ") + e.what();
    return false;
  }
}

// Which checks fail (bit per Check_3; the top bit: the mesher threw).
template <class Oracle>
unsigned failure_signature(const Oracle& oracle, bool bg)
{
  LDC::Validation_report_3 r;
  std::string what;
  if(run_case(oracle, bg, &what, &r)) return 0;
  if(what.compare(0, 12, "mesher threw") == 0) return 1u << 31;
  unsigned s = 0;
  for(int c = 0; c < int(LDC::Check_3::number_of_checks); ++c)
    if(r.count(LDC::Check_3(c))) s |= 1u << c;
  return s;
}

// Reports a failing labeling with a shrunk copy (no dimension below `min_dim`) that fails the
// same checks.
inline void report_failure(const Image& img, bool bg, const std::string& context, const std::string& what,
                           std::size_t min_dim = 2)
{
  const unsigned sig = failure_signature(img, bg);
  auto fails = [bg, sig](const Image& c) { return failure_signature(c, bg) == sig; };
  const Image small = LDC::internal::minimize_failing_labeling_3(img, fails, 1500, min_dim);
  std::string small_what;
  run_case(small, bg, &small_what);
  ADD_FAILURE() << context << ", mesh_background " << bg << "\n  labeling: " << LDC::internal::describe_labeling_3(img)
                << "\n  report: " << what.substr(0, 3000) << "\n  shrunk: " << LDC::internal::describe_labeling_3(small)
                << "\n  shrunk report: " << small_what.substr(0, 3000);
}

// Runs one labeling; true if valid. At most `max_reports` failures are shrunk and printed.
inline bool sweep_case(const Image& img, bool bg, const std::string& context, int& reported, int max_reports = 3,
                       std::size_t min_dim = 2)
{
  std::string what;
  if(run_case(img, bg, &what)) return true;
  if(reported++ < max_reports) report_failure(img, bg, context, what, min_dim);
  return false;
}

inline Image random_image(std::size_t nx, std::size_t ny, std::size_t nz, int materials, std::mt19937_64& rng)
{
  Image img(nx, ny, nz);
  for(auto& x : img.data()) x = std::uint16_t(rng() % std::uint64_t(materials));
  return img;
}

inline Image random_image(std::size_t n, int materials, std::mt19937_64& rng)
{
  return random_image(n, n, n, materials, rng);
}

// `count` random images of 3^3 to 5^3 voxels (one axis one longer) with spacings and origins that
// are not binary fractions, alternately without and with the background meshed. Returns the
// number of failing cases; at most `max_reports` are shrunk and printed with the seed and index.
inline int anisotropic_sweep(std::uint64_t seed, int count, int max_reports = 3)
{
  std::mt19937_64 rng(seed);
  int reported = 0, failures = 0;
  const double spacings[] = {0.1, 0.3, 2.5, 0.007, 1.0 / 3.0};
  for(int it = 0; it < count; ++it) {
    const std::size_t n = 3 + std::size_t(rng() % 3);
    Image img(n, n + 1, n, {spacings[rng() % 5], spacings[rng() % 5], spacings[rng() % 5]},
              {0.1 * double(rng() % 100) - 5, 0.37 * double(rng() % 10), -1.3});
    const int materials = 2 + int(rng() % 4);
    for(auto& x : img.data()) x = std::uint16_t(rng() % std::uint64_t(materials));
    failures += !sweep_case(img, it % 2 == 1,
                            "anisotropic case " + std::to_string(it) + " (seed " + std::to_string(seed) + ")",
                            reported, max_reports);
  }
  return failures;
}

// `count` implicit phantoms of 2 to 6 random overlapping balls on an 11^3 grid, each meshed with
// and without the background. Returns the number of failing runs; at most `max_reports` are
// printed with the seed and index.
inline int overlapping_balls_sweep(std::uint64_t seed, int count, int max_reports = 3)
{
  std::mt19937_64 rng(seed);
  int failures = 0;
  for(int it = 0; it < count; ++it) {
    struct Ball { double x, y, z, r; };
    std::vector<Ball> balls(2 + rng() % 5);
    for(auto& b : balls) {
      b.x = double(rng() % 1000) / 100.0;
      b.y = double(rng() % 1000) / 100.0;
      b.z = double(rng() % 1000) / 100.0;
      b.r = 1.0 + double(rng() % 400) / 100.0;
    }
    auto f = [balls](const CGAL::Epick::Point_3& p) -> std::uint32_t {
      for(std::size_t i = 0; i < balls.size(); ++i) {
        const double dx = p.x() - balls[i].x, dy = p.y() - balls[i].y, dz = p.z() - balls[i].z;
        if(dx * dx + dy * dy + dz * dz < balls[i].r * balls[i].r) return std::uint32_t(i + 1);
      }
      return 0;
    };
    auto oracle = LDC::make_implicit_labeling_oracle_3(f, {11, 11, 11}, {1, 1, 1}, {0, 0, 0});
    for(bool bg : {false, true}) {
      std::string what;
      if(!run_case(oracle, bg, &what)) {
        if(++failures <= max_reports)
          ADD_FAILURE() << "balls case " << it << " (seed " << seed << "), background " << bg << "\n"
                        << what.substr(0, 3000);
      }
    }
  }
  return failures;
}

// Labelings where the adaptive octree coarsens often, on an n^3 grid: kind 0 large boxes with
// thin features (planes, lines, single voxels), 1 nested shells (balls or cubes), 2 a Voronoi
// polycrystal with single-voxel grains, 3 checkerboards of 2 or 3 materials at scale 2 to 5.
inline Image coarsening_image(int kind, std::size_t n, std::mt19937_64& rng)
{
  Image img(n, n, n);
  auto rnd = [&](std::size_t m) { return std::size_t(rng() % std::uint64_t(m)); };
  auto set = [&](std::size_t i, std::size_t j, std::size_t k, std::uint16_t l) {
    if(i < n && j < n && k < n) img.set_label(i, j, k, l);
  };
  if(kind == 0) {
    const std::uint16_t base = std::uint16_t(rnd(2));
    for(auto& x : img.data()) x = base;
    for(int b = 0, nb = 1 + int(rnd(3)); b < nb; ++b) {
      std::size_t lo[3], hi[3];
      for(int a = 0; a < 3; ++a) { lo[a] = rnd(n); hi[a] = std::min(n, lo[a] + 2 + rnd(n)); }
      const std::uint16_t l = std::uint16_t(1 + rnd(4));
      for(std::size_t k = lo[2]; k < hi[2]; ++k)
        for(std::size_t j = lo[1]; j < hi[1]; ++j)
          for(std::size_t i = lo[0]; i < hi[0]; ++i) set(i, j, k, l);
    }
    for(int f = 0, nf = 1 + int(rnd(3)); f < nf; ++f) {
      const std::uint16_t l = std::uint16_t(rnd(6));
      const int what = int(rnd(3)), a = int(rnd(3));
      const std::size_t c0 = rnd(n), c1 = rnd(n), c2 = rnd(n);
      for(std::size_t u = 0; u < n; ++u)
        for(std::size_t v = 0; v < n; ++v) {
          if(what == 2 && (u != c1 || v != c2)) continue; // single voxel
          if(what == 1 && v != c2) continue;              // line
          std::size_t p[3];
          p[a] = c0;
          p[(a + 1) % 3] = what == 2 ? c1 : u;
          p[(a + 2) % 3] = v;
          set(p[0], p[1], p[2], l);
        }
    }
  } else if(kind == 1) {
    const double c[3] = {double(n) / 2 + double(rnd(5)) - 2.0, double(n) / 2 + double(rnd(5)) - 2.0,
                         double(n) / 2 + double(rnd(5)) - 2.0};
    const double step = 1.5 + double(rnd(20)) / 10.0;
    const bool cube = rnd(2) == 1;
    const int materials = 2 + int(rnd(3));
    for(std::size_t k = 0; k < n; ++k)
      for(std::size_t j = 0; j < n; ++j)
        for(std::size_t i = 0; i < n; ++i) {
          const double d[3] = {double(i) - c[0], double(j) - c[1], double(k) - c[2]};
          const double r = cube ? std::max(std::fabs(d[0]), std::max(std::fabs(d[1]), std::fabs(d[2])))
                                : std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          set(i, j, k, std::uint16_t(int(r / step) % materials));
        }
  } else if(kind == 2) {
    img = LDC::voronoi_polycrystal_3({n, n, n}, 2 + rnd(6), rng());
    for(auto& x : img.data()) x = std::uint16_t(x % 7);
    for(int g = 0, ng = 1 + int(rnd(4)); g < ng; ++g) set(rnd(n), rnd(n), rnd(n), std::uint16_t(10 + g));
  } else {
    const std::size_t sc = 2 + rnd(4), off = rnd(sc);
    const std::size_t materials = 2 + rnd(2);
    for(std::size_t k = 0; k < n; ++k)
      for(std::size_t j = 0; j < n; ++j)
        for(std::size_t i = 0; i < n; ++i)
          set(i, j, k, std::uint16_t(((i + off) / sc + (j + off) / sc + (k + off) / sc) % materials));
  }
  return img;
}

// `count` coarsening images of 9^3 to 17^3 voxels meshed with the adaptive octree at each of
// `tolerances` (huge ones leave topology as the only limit), alternately without and with the
// background meshed. Returns the number of failing runs.
inline int adaptive_sweep(std::uint64_t seed, int count, const std::vector<double>& tolerances,
                          std::size_t max_cell_size = 0, int max_reports = 3)
{
  std::mt19937_64 rng(seed);
  int reported = 0, failures = 0;
  for(int it = 0; it < count; ++it) {
    const std::size_t n = 9 + rng() % 9;
    const int kind = it % 4;
    const Image img = coarsening_image(kind, n, rng);
    for(double tol : tolerances) {
      Sweep_mesher m;
      m.adaptive = true;
      m.tolerance = tol;
      m.max_cell_size = max_cell_size;
      Scoped_sweep_mesher scope(m);
      failures += !sweep_case(img, (it / 4) % 2 == 1,
                              "adaptive case " + std::to_string(it) + " kind " + std::to_string(kind) + " tolerance " +
                                std::to_string(tol) + " (seed " + std::to_string(seed) + ")",
                              reported, max_reports);
    }
  }
  return failures;
}

} // namespace ldc_test

#endif // LDC_TEST_TOPOLOGY_SWEEP_3_H
