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
#include <CGAL/Labeled_dual_contouring/internal/validate_sweep_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <gtest/gtest.h>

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

inline LDC::parameters::Named_parameters params(bool bg, bool parallel = false)
{
  // The mesher ignores lattice_checks; the validator judges the mesher's own meshes by all checks.
  return LDC::parameters::mesh_background(bg).parallel(parallel).lattice_checks(true);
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

} // namespace ldc_test

#endif // LDC_TEST_TOPOLOGY_SWEEP_3_H
