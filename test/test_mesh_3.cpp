// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Implicit_labeling_oracle_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/read_medit_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#if __has_include(<CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>)
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>
#define LDC_TEST_HAS_VALIDATOR 1
#endif

#include <gtest/gtest.h>

#include "progress_events.h"
#include "tbb_threads.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>
#include <unistd.h>

namespace LDC = CGAL::Labeled_dual_contouring;
namespace params = LDC::parameters;
using Mesh = LDC::Tetrahedral_mesh_3;
using Point_3 = Mesh::Point_3;

namespace {

// Box planes of an oracle's voxel box: lo[a] = origin - s/2, hi[a] = origin + (n - 1/2) s.
template <class Oracle>
void box_planes(const Oracle& o, double lo[3], double hi[3])
{
  for(int a = 0; a < 3; ++a) {
    lo[a] = o.origin()[a] - 0.5 * o.spacing()[a];
    hi[a] = o.origin()[a] + (double(o.dimensions()[a]) - 0.5) * o.spacing()[a];
  }
}

double coord(const Point_3& p, int a) { return a == 0 ? p.x() : (a == 1 ? p.y() : p.z()); }

// Plane (axis, side) that holds all three points exactly, or -1.
int common_box_plane(const Point_3* p, const double lo[3], const double hi[3])
{
  for(int a = 0; a < 3; ++a) {
    if(coord(p[0], a) == lo[a] && coord(p[1], a) == lo[a] && coord(p[2], a) == lo[a]) return 2 * a;
    if(coord(p[0], a) == hi[a] && coord(p[1], a) == hi[a] && coord(p[2], a) == hi[a]) return 2 * a + 1;
  }
  return -1;
}

struct Check_result
{
  std::size_t boundary_faces = 0, box_faces = 0;
  std::map<std::uint32_t, double> volume;
};

// Everything the mesher promises, checked independently of how it was built:
// positive tets (exact), conformity (a face in at most two tets), boundary faces = interface
// triangles against an unmeshed label, box-boundary faces on the box planes, interface triangle
// normals from the first material to the second, every vertex used, vertices in the box.
template <class Oracle>
Check_result check_mesh(const Mesh& m, const Oracle& o, bool mesh_background = false, std::size_t cell_size = 1,
                        bool adaptive = false)
{
  Check_result r;
#ifdef LDC_TEST_HAS_VALIDATOR
  {
    const auto report = LDC::validate_tetrahedral_mesh_3(m, o, params::adaptive(adaptive).mesh_background(mesh_background).cell_size(cell_size).lattice_checks(true));
    EXPECT_TRUE(report.ok()) << report.text();
  }
#endif
  double lo[3], hi[3];
  box_planes(o, lo, hi);
  EXPECT_EQ(m.tetrahedra.size(), m.tetrahedron_materials.size());
  EXPECT_EQ(m.interface_triangles.size(), m.triangle_materials.size());
  std::vector<char> used(m.points.size(), 0);
  for(const auto& p : m.points)
    for(int a = 0; a < 3; ++a) {
      EXPECT_GE(coord(p, a), lo[a]);
      EXPECT_LE(coord(p, a), hi[a]);
    }
  typedef std::array<std::uint32_t, 3> Face;
  // sorted face -> (tet, 4th vertex)
  std::map<Face, std::vector<std::pair<std::size_t, std::uint32_t>>> faces;
  std::size_t negative = 0;
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    bool in_range = true;
    for(auto v : T) {
      in_range &= v < m.points.size();
      if(v < m.points.size()) used[v] = 1;
    }
    if(!in_range) { ADD_FAILURE() << "vertex index out of range"; return r; }
    if(CGAL::orientation(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]) != CGAL::POSITIVE) ++negative;
    const std::uint32_t mat = m.tetrahedron_materials[t];
    EXPECT_TRUE(LDC::internal::is_meshed_label_3(mat, mesh_background));
    for(int i = 0; i < 4; ++i) {
      Face f = {T[(i + 1) % 4], T[(i + 2) % 4], T[(i + 3) % 4]};
      std::sort(f.begin(), f.end());
      faces[f].push_back({t, T[i]});
    }
    r.volume[mat] += CGAL::volume(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
  }
  EXPECT_EQ(negative, 0u) << "non-positive tetrahedra";
  std::set<Face> boundary;
  for(const auto& f : faces) {
    EXPECT_LE(f.second.size(), 2u) << "a face in more than two tetrahedra";
    if(f.second.size() == 1) boundary.insert(f.first);
  }
  r.boundary_faces = boundary.size();
  std::set<Face> unmeshed_side;
  for(std::size_t i = 0; i < m.interface_triangles.size(); ++i) {
    const auto& tr = m.interface_triangles[i];
    for(auto v : tr) {
      EXPECT_LT(v, m.points.size());
      used[v] = 1;
    }
    const auto a = m.triangle_materials[i][0], b = m.triangle_materials[i][1];
    EXPECT_TRUE(LDC::internal::is_meshed_label_3(a, mesh_background));
    const bool b_meshed = LDC::internal::is_meshed_label_3(b, mesh_background);
    if(b_meshed) EXPECT_LT(a, b);
    Face f = tr;
    std::sort(f.begin(), f.end());
    const auto it = faces.find(f);
    if(it == faces.end()) { ADD_FAILURE() << "interface triangle is no tet face"; continue; }
    EXPECT_EQ(it->second.size(), b_meshed ? 2u : 1u);
    const Point_3 P[3] = {m.points[tr[0]], m.points[tr[1]], m.points[tr[2]]};
    for(const auto& tv : it->second) {
      const auto mat = m.tetrahedron_materials[tv.first];
      const auto ori = CGAL::orientation(P[0], P[1], P[2], m.points[tv.second]);
      if(mat == a) EXPECT_EQ(ori, CGAL::NEGATIVE) << "normal does not point away from the first material";
      else if(mat == b) EXPECT_EQ(ori, CGAL::POSITIVE);
      else ADD_FAILURE() << "tet of material " << mat << " at an interface " << a << "/" << b;
    }
    if(!b_meshed) {
      unmeshed_side.insert(f);
      const int plane = common_box_plane(P, lo, hi);
      if(b == LDC::outside_label) { EXPECT_GE(plane, 0) << "box triangle off the box planes"; ++r.box_faces; }
    }
  }
  EXPECT_EQ(unmeshed_side, boundary) << "boundary faces are not the interface triangles against unmeshed labels";
  // Box planarity: every mesh vertex on a box plane is exactly on it (no vertex sticks out, checked
  // above) and every boundary face touching the box lies in one plane.
  std::size_t unused = 0;
  for(char u : used) unused += !u;
  EXPECT_EQ(unused, 0u) << "unused vertices";
  return r;
}

template <class F>
LDC::Labeled_image_3<std::uint16_t> make_image(std::size_t nx, std::size_t ny, std::size_t nz, const F& f,
                                               std::array<double, 3> spacing = {1, 1, 1},
                                               std::array<double, 3> origin = {0, 0, 0})
{
  LDC::Labeled_image_3<std::uint16_t> img(nx, ny, nz, spacing, origin);
  for(std::size_t k = 0; k < nz; ++k)
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i) img.set_label(i, j, k, std::uint16_t(f(i, j, k)));
  return img;
}

std::uint64_t splitmix(std::uint64_t& s)
{
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

LDC::Labeled_image_3<std::uint16_t> random_image(std::size_t n, int labels, std::uint64_t seed)
{
  return make_image(n, n, n, [&](std::size_t, std::size_t, std::size_t) { return splitmix(seed) % labels; });
}

double box_volume(const LDC::Labeled_image_3<std::uint16_t>& img)
{
  return double(img.dimensions()[0]) * img.spacing()[0] * double(img.dimensions()[1]) * img.spacing()[1]
         * double(img.dimensions()[2]) * img.spacing()[2];
}

} // namespace

TEST(Mesh_3, SingleVoxelInBackground)
{
  auto img = make_image(3, 3, 3, [](std::size_t i, std::size_t j, std::size_t k) { return i == 1 && j == 1 && k == 1; });
  for(bool qef : {false, true}) {
    LDC::Mesh_statistics_3 st;
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).use_qef(qef).statistics(&st));
    const auto r = check_mesh(m, img);
    // Edges from the voxel: 6 change edges, each with a ring of 4 cubes -> 24 tets and 24 triangles.
    EXPECT_EQ(m.tetrahedra.size(), 24u);
    EXPECT_EQ(m.interface_triangles.size(), 24u);
    EXPECT_EQ(r.boundary_faces, 24u);
    EXPECT_EQ(r.box_faces, 0u);
    // 1 grid point, 6 edge nodes, 8 cubes.
    EXPECT_EQ(m.points.size(), 15u);
    EXPECT_EQ(st.split_cells, 0u);
    // Without QEF the minimizers are the cube centres and each tet is a pyramid of height 1/2 on a
    // triangle of area 1/4: 24 / 24 = 1, the voxel's volume.
    if(!qef) EXPECT_NEAR(r.volume.at(1), 1.0, 1e-12);
  }
}

TEST(Mesh_3, TwoMaterialHalfSpaceFillsBox)
{
  // Material 1 below x + y + z = 6, material 2 above: no background, so the mesh fills the box.
  auto img = make_image(5, 6, 4, [](std::size_t i, std::size_t j, std::size_t k) { return i + j + k < 6 ? 1 : 2; },
                        {1.0, 0.5, 2.0}, {-3, 1, 7});
  for(bool qef : {false, true}) {
    LDC::Mesh_statistics_3 st;
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).use_qef(qef).statistics(&st));
    const auto r = check_mesh(m, img);
    double total = 0;
    for(const auto& v : r.volume) total += v.second;
    EXPECT_NEAR(total, box_volume(img), 1e-9 * box_volume(img));
    EXPECT_EQ(r.volume.size(), 2u);
    EXPECT_GT(r.box_faces, 0u);
    EXPECT_EQ(r.boundary_faces, r.box_faces);
    if(!qef) EXPECT_EQ(st.minimizers_reset, 0u);
  }
}

TEST(Mesh_3, CheckerboardSplitsEveryCell)
{
  // 2x2x2 checkerboard: the single image cell has diagonal faces.
  auto img = make_image(2, 2, 2, [](std::size_t i, std::size_t j, std::size_t k) { return 1 + (i + j + k) % 2; });
  LDC::Mesh_statistics_3 st;
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).statistics(&st));
  const auto r = check_mesh(m, img);
  EXPECT_EQ(st.image_cells, 1u);
  EXPECT_EQ(st.split_cells, 1u);
  EXPECT_EQ(st.ambiguous_face_cells, 1u);
  EXPECT_EQ(st.split_pad_cells, 6u);
  double total = 0;
  for(const auto& v : r.volume) total += v.second;
  EXPECT_NEAR(total, 8.0, 1e-12);
  // Larger checkerboard with background: every image cell is ambiguous.
  auto big = make_image(5, 4, 4, [](std::size_t i, std::size_t j, std::size_t k) { return (i + j + k) % 3; });
  for(bool qef : {false, true}) {
    const Mesh mb = LDC::labeled_dual_contouring_3(big, params::adaptive(false).use_qef(qef).statistics(&st));
    check_mesh(mb, big);
    EXPECT_EQ(st.split_cells, 4u * 3u * 3u);
  }
}

TEST(Mesh_3, BodyAmbiguity)
{
  // Two opposite corners of material 1 in a cube of material 2: no face has a diagonal pattern.
  auto img = make_image(2, 2, 2, [](std::size_t i, std::size_t j, std::size_t k) { return (i + j + k == 0 || i + j + k == 3) ? 1 : 2; });
  LDC::Mesh_statistics_3 st;
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).statistics(&st));
  check_mesh(m, img);
  EXPECT_EQ(st.ambiguous_body_cells, 1u);
  EXPECT_EQ(st.ambiguous_face_cells, 0u);
  EXPECT_EQ(st.split_cells, 1u);
  // The body centre is material 2 (6 of 8 corners): the two material-1 corners stay apart.
  EXPECT_EQ(st.materials.size(), 2u);
}

TEST(Mesh_3, BallFromImplicitOracle)
{
  const double R = 3.3;
  auto ball = [R](const CGAL::Epick::Point_3& p) -> std::uint32_t {
    const double r2 = p.x() * p.x() + p.y() * p.y() + p.z() * p.z();
    return r2 < 1.5 * 1.5 ? 2 : (r2 < R * R ? 1 : 0);
  };
  auto oracle = LDC::make_implicit_labeling_oracle_3(ball, {11, 11, 11}, {1, 1, 1}, {-5, -5, -5});
  for(bool qef : {false, true}) {
    LDC::Mesh_statistics_3 st;
    const Mesh m = LDC::labeled_dual_contouring_3(oracle, params::adaptive(false).use_qef(qef).statistics(&st));
    const auto r = check_mesh(m, oracle);
    EXPECT_EQ(r.box_faces, 0u);
    const double v = r.volume.at(1) + r.volume.at(2);
    EXPECT_NEAR(v, 4.0 / 3.0 * M_PI * R * R * R, 0.15 * v);
    EXPECT_NEAR(r.volume.at(2), 4.0 / 3.0 * M_PI * 1.5 * 1.5 * 1.5, 0.5 * r.volume.at(2));
  }
}

TEST(Mesh_3, RandomLabelsAreValid)
{
  std::size_t total_split = 0;
  for(std::uint64_t seed = 1; seed <= 6; ++seed) {
    auto img = random_image(6, 4, seed);
    // Variants 0-3 on the uniform octree; 4 and 5 with the defaults (the adaptive octree), with
    // and without the background.
    for(int variant = 0; variant < 6; ++variant) {
      const bool adaptive = variant >= 4;
      params::Named_parameters np;
      LDC::Mesh_statistics_3 st;
      np.statistics(&st).use_qef(variant != 1).mesh_background(variant == 2 || variant == 5).cell_size(variant == 3 ? 2 : 1);
      if(!adaptive) np.adaptive(false);
      const Mesh m = LDC::labeled_dual_contouring_3(img, np);
      const auto r = check_mesh(m, img, variant == 2 || variant == 5, variant == 3 ? 2 : 1, adaptive);
      if(variant == 2 || variant == 5) {
        double total = 0;
        for(const auto& v : r.volume) total += v.second;
        EXPECT_NEAR(total, box_volume(img), 1e-9 * box_volume(img));
      }
      if(variant == 1) EXPECT_EQ(st.minimizers_reset, 0u);
      if(variant == 0) total_split += st.split_cells;
    }
  }
  EXPECT_GT(total_split, 100u);
}

TEST(Mesh_3, BoxFacesArePlanar)
{
  auto img = random_image(7, 5, 42);
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).mesh_background(true));
  double lo[3], hi[3];
  box_planes(img, lo, hi);
  const auto r = check_mesh(m, img, true);
  // Every face on the box boundary has its three vertices on one box plane, and the box triangles
  // cover each face of the box: their areas add up to the box faces' areas.
  double area[6] = {0, 0, 0, 0, 0, 0};
  for(std::size_t i = 0; i < m.interface_triangles.size(); ++i) {
    const auto& t = m.interface_triangles[i];
    const Point_3 P[3] = {m.points[t[0]], m.points[t[1]], m.points[t[2]]};
    if(m.triangle_materials[i][1] != LDC::outside_label) {
      EXPECT_LT(common_box_plane(P, lo, hi), 0) << "an interior interface triangle on a box plane";
      continue;
    }
    const int plane = common_box_plane(P, lo, hi);
    ASSERT_GE(plane, 0);
    area[plane] += std::sqrt(CGAL::squared_area(P[0], P[1], P[2]));
  }
  for(int a = 0; a < 3; ++a) {
    const double expect = (hi[(a + 1) % 3] - lo[(a + 1) % 3]) * (hi[(a + 2) % 3] - lo[(a + 2) % 3]);
    EXPECT_NEAR(area[2 * a], expect, 1e-9);
    EXPECT_NEAR(area[2 * a + 1], expect, 1e-9);
  }
  EXPECT_EQ(r.box_faces, r.boundary_faces);
}

TEST(Mesh_3, TwoSlabVolumesMatchVoxels)
{
  // z < 3 is material 4, the rest material 9: the interface is the plane z = 2.5.
  auto img = make_image(4, 5, 7, [](std::size_t, std::size_t, std::size_t k) { return k < 3 ? 4 : 9; }, {0.5, 2.0, 1.5}, {1, 2, 3});
  for(bool qef : {false, true}) {
    LDC::Mesh_statistics_3 st;
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).use_qef(qef).statistics(&st));
    const auto r = check_mesh(m, img);
    const double vox = 0.5 * 2.0 * 1.5;
    EXPECT_NEAR(r.volume.at(4), 4 * 5 * 3 * vox, 1e-10);
    EXPECT_NEAR(r.volume.at(9), 4 * 5 * 4 * vox, 1e-10);
    ASSERT_EQ(st.materials.size(), 2u);
    for(const auto& mat : st.materials) EXPECT_NEAR(mat.mesh_volume, mat.voxel_volume, 1e-10);
  }
}

TEST(Mesh_3, CellSizeTwoKeepsTheBox)
{
  auto img = make_image(9, 8, 7, [](std::size_t i, std::size_t j, std::size_t k) { return 1 + (i / 3 + j / 4 + k / 2) % 3; });
  LDC::Mesh_statistics_3 st;
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).cell_size(2).statistics(&st));
  const auto r = check_mesh(m, img, false, 2);
  EXPECT_EQ(st.grid_points[0], 5u); // 0 2 4 6 8
  EXPECT_EQ(st.grid_points[1], 5u); // 0 2 4 6 7
  EXPECT_EQ(st.grid_points[2], 4u); // 0 2 4 6
  double total = 0;
  for(const auto& v : r.volume) total += v.second;
  EXPECT_NEAR(total, box_volume(img), 1e-9 * box_volume(img));
}

namespace {
std::string file_bytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
} // namespace

namespace {


// The determinism gate (issue 7, item 5): .mesh and .vtu written after meshing with 1, 2 and 4
// threads are the same bytes, with and without smoothing.
template <class Oracle>
void expect_same_files_for_1_2_4_threads_3(const Oracle& oracle, const std::string& what)
{
  const std::string dir = LDC_BINARY_DIR;
  for(int smooth : {0, 2}) {
    SCOPED_TRACE(what + (smooth ? " smooth 2" : ""));
    std::vector<std::string> first;
    for(int threads : {1, 2, 4}) {
      std::vector<std::string> bytes;
      with_tbb_threads(threads, [&] {
        LDC::Mesh_statistics_3 st;
        const Mesh m = LDC::labeled_dual_contouring_3(oracle, params::adaptive(false).smoothing_iterations(smooth).statistics(&st));
        for(const char* ext : {".mesh", ".vtu"}) {
          const std::string path = dir + "/test_mesh_3_threads" + ext;
          LDC::IO::write_tetrahedral_mesh_3(path, m);
          bytes.push_back(file_bytes(path));
          EXPECT_GT(bytes.back().size(), 1000u);
        }
        std::ostringstream json;
        LDC::write_statistics_json(json, st);
        // Timings differ from run to run; everything else in the report must not.
        std::string j = json.str();
        const auto a = j.find("\"stage_seconds\""), b = j.find("\"quality\"");
        if(a != std::string::npos && b != std::string::npos) j.erase(a, b - a);
        bytes.push_back(j);
      });
      if(first.empty()) first = bytes;
      else
        for(std::size_t i = 0; i < bytes.size(); ++i)
          EXPECT_TRUE(bytes[i] == first[i]) << "output " << i << " (.mesh, .vtu, statistics) differs with " << threads << " threads";
    }
  }
}

} // namespace

TEST(Mesh_3, SameFilesWithOneTwoAndFourThreads)
{
  // A Voronoi polycrystal, a real image (a 24^3 block of the Neper example), an implicit oracle
  // (ball in a shell), and random labels (every cell ambiguous somewhere).
  expect_same_files_for_1_2_4_threads_3(LDC::voronoi_polycrystal_3({18, 16, 14}, 12, 5), "voronoi");
  {
    const auto image = LDC::IO::read_label_image(LDC_SOURCE_DIR "/examples/data/n27_grains.nrrd");
    std::visit([](const auto& im) {
      auto block = make_image(24, 24, 24, [&](std::size_t i, std::size_t j, std::size_t k) { return im.label(i + 20, j + 20, k + 20); },
                              im.spacing(), im.origin());
      expect_same_files_for_1_2_4_threads_3(block, "n27_grains block");
    }, image);
  }
  auto ball = [](const CGAL::Epick::Point_3& p) -> std::uint32_t {
    const double r2 = p.x() * p.x() + p.y() * p.y() + p.z() * p.z();
    return r2 < 1.7 * 1.7 ? 2 : (r2 < 3.4 * 3.4 ? 1 : 0);
  };
  expect_same_files_for_1_2_4_threads_3(LDC::make_implicit_labeling_oracle_3(ball, {12, 11, 13}, {0.9, 1, 1.1}, {-5, -5, -6}), "ball");
  expect_same_files_for_1_2_4_threads_3(random_image(12, 6, 7), "random");
}

TEST(Mesh_3, RunningTwiceGivesIdenticalFiles)
{
  auto img = random_image(12, 6, 7);
  const std::string dir = LDC_BINARY_DIR;
  std::vector<std::string> first;
  for(int run = 0; run < 3; ++run) {
    // Runs 0 and 1 parallel, run 2 sequential: the output never depends on the schedule.
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).parallel(run != 2));
    std::vector<std::string> bytes;
    for(const char* ext : {".mesh", ".vtu", ".off", ".ply"}) {
      const std::string path = dir + "/test_mesh_3_twice" + ext;
      LDC::IO::write_tetrahedral_mesh_3(path, m);
      bytes.push_back(file_bytes(path));
      EXPECT_GT(bytes.back().size(), 100u);
    }
    if(run == 0) first = bytes;
    else
      for(std::size_t i = 0; i < bytes.size(); ++i) EXPECT_TRUE(bytes[i] == first[i]) << "format " << i << " run " << run;
  }
}

TEST(Mesh_3, MeditReadBack)
{
  auto img = random_image(5, 3, 11);
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false));
  std::ostringstream os;
  LDC::IO::write_medit(os, m);
  std::istringstream in(os.str());
  std::string tok;
  std::size_t nv = 0, ntri = 0, ntet = 0;
  std::map<std::uint32_t, std::array<std::uint32_t, 2>> pair_of;
  std::vector<std::array<double, 3>> pts;
  std::vector<std::uint32_t> tri_ref, tet_ref;
  std::vector<std::array<std::size_t, 4>> tets;
  std::string line;
  while(in >> tok) {
    if(tok == "#") {
      std::getline(in, line);
      std::istringstream ls(line);
      std::string w;
      std::uint32_t id, a, b;
      if(ls >> w && w == "pair" && ls >> id >> a >> b) pair_of[id] = {a, b};
    } else if(tok == "Vertices") {
      in >> nv;
      pts.resize(nv);
      int ref;
      for(auto& p : pts) in >> p[0] >> p[1] >> p[2] >> ref;
    } else if(tok == "Triangles") {
      in >> ntri;
      for(std::size_t i = 0; i < ntri; ++i) {
        std::size_t a, b, c;
        std::uint32_t ref;
        in >> a >> b >> c >> ref;
        tri_ref.push_back(ref);
      }
    } else if(tok == "Tetrahedra") {
      in >> ntet;
      for(std::size_t i = 0; i < ntet; ++i) {
        std::array<std::size_t, 4> t;
        std::uint32_t ref;
        in >> t[0] >> t[1] >> t[2] >> t[3] >> ref;
        tets.push_back(t);
        tet_ref.push_back(ref);
      }
    }
  }
  EXPECT_EQ(nv, m.points.size());
  EXPECT_EQ(ntri, m.interface_triangles.size());
  EXPECT_EQ(ntet, m.tetrahedra.size());
  ASSERT_EQ(tets.size(), m.tetrahedra.size());
  for(std::size_t i = 0; i < tets.size(); ++i) {
    for(int k = 0; k < 4; ++k) EXPECT_EQ(tets[i][k], m.tetrahedra[i][k] + 1);
    EXPECT_EQ(tet_ref[i], m.tetrahedron_materials[i]);
  }
  for(std::size_t i = 0; i < tri_ref.size(); ++i) {
    ASSERT_TRUE(pair_of.count(tri_ref[i]));
    EXPECT_EQ(pair_of[tri_ref[i]], m.triangle_materials[i]);
  }
  // %.17g round-trips doubles exactly.
  for(std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(pts[i][0], m.points[i].x());
    EXPECT_EQ(pts[i][2], m.points[i].z());
  }
}

TEST(Mesh_3, StatisticsReport)
{
  auto img = random_image(6, 3, 5);
  LDC::Mesh_statistics_3 st;
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).statistics(&st).mesh_background(true));
  EXPECT_EQ(st.tetrahedra, m.tetrahedra.size());
  EXPECT_EQ(st.vertices, m.points.size());
  EXPECT_EQ(st.ambiguous_face_cells + st.ambiguous_body_cells, st.split_cells);
  std::size_t hist = 0;
  for(auto c : st.joe_liu.histogram) hist += c;
  EXPECT_EQ(hist, m.tetrahedra.size());
  EXPECT_GT(st.joe_liu.min, 0);
  EXPECT_LE(st.joe_liu.max, 1 + 1e-12);
  EXPECT_GT(st.min_dihedral.min, 0);
  EXPECT_LT(st.max_dihedral.max, 180);
  // Every voxel label is meshed (background too): volumes add up to the box.
  double mv = 0, vv = 0;
  for(const auto& mat : st.materials) { mv += mat.mesh_volume; vv += mat.voxel_volume; }
  EXPECT_NEAR(mv, 216.0, 1e-9);
  EXPECT_NEAR(vv, 216.0, 1e-12);
  std::ostringstream json;
  LDC::write_statistics_json(json, st);
  EXPECT_NE(json.str().find("\"tetrahedra\": " + std::to_string(m.tetrahedra.size())), std::string::npos);
}

TEST(Mesh_3, RejectsReservedLabel)
{
  LDC::Labeled_image_3<std::uint32_t> img(2, 2, 2);
  img.set_label(0, 0, 0, LDC::outside_label);
  EXPECT_THROW(LDC::labeled_dual_contouring_3(img, params::adaptive(false)), std::invalid_argument);
}

#if defined(LDC_TEST_HAS_VALIDATOR)
namespace {

// Meshes `oracle` with and without smoothing and compares: same connectivity, fixed vertices
// unchanged, valid, worst min dihedral not worse, mean better.
template <class Oracle>
void check_smoothing(const Oracle& oracle, const char* what)
{
  SCOPED_TRACE(what);
  LDC::Mesh_statistics_3 s0, s1;
  const Mesh m0 = LDC::labeled_dual_contouring_3(oracle, params::adaptive(false).statistics(&s0));
  const Mesh m1 = LDC::labeled_dual_contouring_3(oracle, params::adaptive(false).smoothing_iterations(3).statistics(&s1));
  ASSERT_FALSE(m0.tetrahedra.empty());
  const auto rep = LDC::validate_tetrahedral_mesh_3(m1, oracle, params::adaptive(false).smoothing_iterations(3).lattice_checks(true));
  EXPECT_TRUE(rep.ok()) << rep.text();
  ASSERT_EQ(m0.points.size(), m1.points.size());
  EXPECT_EQ(m0.tetrahedra, m1.tetrahedra);
  EXPECT_EQ(m0.tetrahedron_materials, m1.tetrahedron_materials);
  EXPECT_EQ(m0.interface_triangles, m1.interface_triangles);
  EXPECT_EQ(m0.triangle_materials, m1.triangle_materials);
  double lo[3], hi[3];
  box_planes(oracle, lo, hi);
  std::size_t moved = 0;
  for(std::size_t v = 0; v < m0.points.size(); ++v) {
    const Point_3& p = m0.points[v];
    bool grid = true, box = false;
    for(int a = 0; a < 3; ++a) {
      const double g = (coord(p, a) - oracle.origin()[a]) / oracle.spacing()[a];
      grid &= (g == std::floor(g) && g >= 0 && g < double(oracle.dimensions()[a]));
      box |= (coord(p, a) == lo[a] || coord(p, a) == hi[a]);
    }
    if(grid || box) EXPECT_EQ(p, m1.points[v]) << "vertex " << v;
    if(p != m1.points[v]) ++moved;
  }
  EXPECT_GT(moved, 0u);
  bool has_stage = false;
  for(const auto& st : s1.stage_seconds) has_stage |= (st.first == "smoothing");
  EXPECT_TRUE(has_stage);
  EXPECT_GE(s1.min_dihedral.min, s0.min_dihedral.min);
  EXPECT_GT(s1.min_dihedral.mean, s0.min_dihedral.mean);
  EXPECT_GT(s1.joe_liu.mean, s0.joe_liu.mean);
  std::cout << what << ": moved " << moved << "/" << m0.points.size() << ", min dihedral worst " << s0.min_dihedral.min
            << " -> " << s1.min_dihedral.min << ", mean " << s0.min_dihedral.mean << " -> " << s1.min_dihedral.mean
            << "; joe-liu worst " << s0.joe_liu.min << " -> " << s1.joe_liu.min << ", mean " << s0.joe_liu.mean << " -> "
            << s1.joe_liu.mean << "\n";
}

} // namespace

TEST(Mesh_3, SmoothingImprovesQualityKeepsConnectivity)
{
  {
    const auto image = LDC::IO::read_label_image(LDC_SOURCE_DIR "/examples/data/n27_grains.nrrd");
    std::visit([](const auto& im) { check_smoothing(im, "n27_grains"); }, image);
  }
  check_smoothing(LDC::voronoi_polycrystal_3({16, 14, 12}, 10, 7), "voronoi");
  const double R = 3.3;
  auto ball = [R](const CGAL::Epick::Point_3& p) -> std::uint32_t {
    const double r2 = p.x() * p.x() + p.y() * p.y() + p.z() * p.z();
    return r2 < 1.5 * 1.5 ? 2 : (r2 < R * R ? 1 : 0);
  };
  check_smoothing(LDC::make_implicit_labeling_oracle_3(ball, {11, 11, 11}, {1, 1, 1}, {-5, -5, -5}), "ball");
}

TEST(Mesh_3, SmoothingOffByDefault)
{
  const auto img = LDC::voronoi_polycrystal_3({8, 8, 8}, 5, 3);
  const Mesh a = LDC::labeled_dual_contouring_3(img, params::adaptive(false));
  const Mesh b = LDC::labeled_dual_contouring_3(img, params::adaptive(false).smoothing_iterations(0));
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(params::default_values().smoothing_iterations_, 0);
}
#endif

// ---------------------------------------------------------------------------------------------
// Hostile and degenerate inputs (issue 7, item 4).

TEST(Mesh_3, GridRuleRefusesOverflowingOrInexactCoordinates)
{
  auto one = [](std::size_t i, std::size_t j, std::size_t k) { return i == 1 && j == 1 && k == 1 ? 3 : 0; };
  struct Case { std::array<double, 3> spacing, origin; const char* message; };
  const Case refused[] = {
    {{1e300, 1, 1}, {0, 0, 0}, "voxel spacing 1e+300 along x is not a number in [1e-30, 1e30]"},
    {{1, 1, 1e-300}, {0, 0, 0}, "voxel spacing 1e-300 along z is not a number in [1e-30, 1e30]"},
    {{1, std::numeric_limits<double>::quiet_NaN(), 1}, {0, 0, 0}, "voxel spacing nan along y"},
    {{1, 1, 1}, {1e300, 0, 0}, "the voxel box reaches 1e+300 along x"},
    {{1, 1, 1}, {0, 0, -1e17}, "the voxel box reaches -1e+17 along z"},
    {{1e-3, 1e-3, 1e-3}, {0, 5e6, 0}, "at most 2^32 spacings keep the grid exact"},
    {{1, 1, 1}, {0, -std::numeric_limits<double>::infinity(), 0}, "origin -inf along y is not a finite number"},
  };
  for(const Case& c : refused) {
    SCOPED_TRACE(c.message);
    // Labeled_image_3 refuses a NaN spacing itself; set_spacing lets it through to the mesher.
    auto img = make_image(3, 3, 3, one);
    img.set_spacing(c.spacing);
    img.set_origin(c.origin);
    try {
      LDC::labeled_dual_contouring_3(img, params::adaptive(false));
      ADD_FAILURE() << "accepted";
    } catch(const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  // Inside the rule, however far out: meshes and validates, box volume kept.
  const Case accepted[] = {{{1, 1, 1}, {2147483648.0, -2147483648.0, 1e9}, ""},
                           {{1e-30, 2e-30, 1e-30}, {0, 0, 0}, ""},
                           {{1e30, 1e29, 3e29}, {-3e30, 1e31, 0}, ""}};
  for(const Case& c : accepted) {
    const auto img = make_image(3, 3, 3, one, c.spacing, c.origin);
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false));
    check_mesh(m, img);
    EXPECT_EQ(m.tetrahedra.size(), 24u);
  }
}

TEST(Mesh_3, ThinImagesSingleVoxelsAndLabelsNearTwoToThe32)
{
  // 1x1x1, 1x1xN (each axis), 1xNxM (each axis), random labels: mesh and validate, fill the box.
  const std::array<std::size_t, 3> shapes[] = {{1, 1, 1}, {1, 1, 7}, {1, 6, 1}, {5, 1, 1},
                                               {1, 5, 6}, {6, 1, 5}, {5, 6, 1}};
  std::uint64_t seed = 17;
  for(const auto& d : shapes)
    for(bool bg : {false, true}) {
      SCOPED_TRACE(std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]) + (bg ? " bg" : ""));
      const auto img = make_image(d[0], d[1], d[2], [&](std::size_t, std::size_t, std::size_t) { return 1 + splitmix(seed) % 3; });
      const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).mesh_background(bg));
      ASSERT_FALSE(m.tetrahedra.empty());
      const auto r = check_mesh(m, img, bg);
      double v = 0;
      for(const auto& kv : r.volume) v += kv.second;
      EXPECT_NEAR(v, box_volume(img), 1e-9);
    }
  // A single voxel of the largest meshable label, alone (1x1x1) and inside background, next to
  // 0 and to 2^32 - 3: uint32 labels all the way to the interface pairs.
  const std::uint32_t top = 0xFFFFFFFEu;
  {
    LDC::Labeled_image_3<std::uint32_t> img(1, 1, 1);
    img.set_label(0, 0, 0, top);
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false));
    check_mesh(m, img);
    EXPECT_EQ(std::set<std::uint32_t>(m.tetrahedron_materials.begin(), m.tetrahedron_materials.end()), std::set<std::uint32_t>{top});
  }
  for(bool bg : {false, true}) {
    LDC::Labeled_image_3<std::uint32_t> img(4, 3, 3);
    img.set_label(1, 1, 1, top);
    img.set_label(2, 1, 1, top - 1);
    const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).mesh_background(bg));
    check_mesh(m, img, bg);
    const std::set<std::uint32_t> mats(m.tetrahedron_materials.begin(), m.tetrahedron_materials.end());
    const std::set<std::uint32_t> want = bg ? std::set<std::uint32_t>{0, top - 1, top} : std::set<std::uint32_t>{top - 1, top};
    EXPECT_EQ(mats, want);
    typedef std::array<std::uint32_t, 2> Pair;
    const std::set<Pair> pairs(m.triangle_materials.begin(), m.triangle_materials.end());
    EXPECT_EQ(pairs.count(Pair{{top - 1, top}}), 1u);
    EXPECT_EQ(pairs.count(Pair{{top, 0u}}), bg ? 0u : 1u);
    EXPECT_EQ(pairs.count(Pair{{0u, top}}), bg ? 1u : 0u);
  }
  // All background: an empty mesh (ldcmesh refuses it: "nothing to mesh").
  const Mesh empty = LDC::labeled_dual_contouring_3(LDC::Labeled_image_3<std::uint8_t>(4, 3, 2), params::adaptive(false));
  EXPECT_TRUE(empty.tetrahedra.empty());
  EXPECT_TRUE(empty.interface_triangles.empty());
}

TEST(Mesh_3, MaxMemoryRefusesBeforeAllocating)
{
  const auto img = LDC::voronoi_polycrystal_3({16, 14, 12}, 10, 7);
  LDC::Mesh_statistics_3 st;
  const Mesh m = LDC::labeled_dual_contouring_3(img, params::adaptive(false).statistics(&st));
  // The prediction covers at least the mesh itself and stays within 1.5x of the arrays it names
  // (mesh, octree, one write) plus its fixed allowances (2 MB for the writer, 4 MB for TBB).
  const std::size_t mesh_bytes = 24 * m.points.size() + 20 * m.tetrahedra.size() + 20 * m.interface_triangles.size();
  const std::size_t ext = 18 * 16 * 14;
  EXPECT_GT(st.estimated_peak_bytes, mesh_bytes);
  EXPECT_LT(st.estimated_peak_bytes, 3 * (mesh_bytes + 24 * ext + 16 * m.tetrahedra.size()) / 2 + (7u << 20));
  // Under the prediction: refused with the figures; at it: meshed, the same mesh.
  for(std::size_t limit : {std::size_t(1000), st.estimated_peak_bytes - 1}) {
    try {
      LDC::labeled_dual_contouring_3(img, params::adaptive(false).max_memory(limit));
      ADD_FAILURE() << "accepted under " << limit;
    } catch(const LDC::Memory_limit_error& e) {
      EXPECT_EQ(e.limit_bytes, limit);
      EXPECT_GT(e.needed_bytes, limit);
      EXPECT_NE(std::string(e.what()).find("labeled_dual_contouring_3: needs about "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(", limit "), std::string::npos) << e.what();
    }
  }
  const Mesh again = LDC::labeled_dual_contouring_3(img, params::adaptive(false).max_memory(st.estimated_peak_bytes));
  EXPECT_EQ(again.tetrahedra, m.tetrahedra);
  // Smoothing needs more (on a small mesh the writer's fixed buffer allowance can dominate).
  LDC::Mesh_statistics_3 st2;
  LDC::labeled_dual_contouring_3(img, params::adaptive(false).smoothing_iterations(1).statistics(&st2));
  EXPECT_GE(st2.estimated_peak_bytes, st.estimated_peak_bytes);
  LDC::internal::Memory_counts_3 c;
  c.ext_points = c.cells = 1000000;
  c.pieces = 1100000;
  c.vertices = 2000000;
  c.tetrahedra = 10000000;
  c.triangles = 1000000;
  c.used_pieces = 1000000;
  const std::size_t plain = LDC::internal::estimated_peak_bytes_3(c);
  c.smoothing = true;
  EXPECT_GT(LDC::internal::estimated_peak_bytes_3(c), plain + 100000000u);
  EXPECT_GT(plain, 24u * 2000000 + 20u * 11000000);
}

// parameters::progress (progress_events.h) from every stage of the mesher, the validator, the
// medit reader and the improver. progress_delay(0): reported from the first step on.
TEST(Mesh_3, EveryStageReportsRisingFractionsThenOneEnd)
{
  std::vector<std::pair<std::string, double>> events;
  auto np = params::progress([&events](const std::string& s, double f) { events.emplace_back(s, f); }).progress_delay(0);
  LDC::Mesh_statistics_3 st;
  np.statistics(&st);
  auto img = random_image(12, 5, 3);
  const Mesh m = LDC::labeled_dual_contouring_3(img, np);
  const auto report = LDC::validate_tetrahedral_mesh_3(m, img, np);
  EXPECT_TRUE(report.ok()) << report.text();
  const std::string path = ::testing::TempDir() + "progress_" + std::to_string(::getpid()) + ".mesh";
  LDC::IO::write_tetrahedral_mesh_3(path, m);
  const Mesh back = LDC::IO::read_medit_mesh_3(path, nullptr, np);
  std::remove(path.c_str());
  EXPECT_EQ(back.tetrahedra.size(), m.tetrahedra.size());
  const Mesh improved = LDC::improve_tetrahedral_mesh_3(m, np);
  EXPECT_FALSE(improved.tetrahedra.empty());

  const std::vector<std::string> expected = {"octree", "vertex ids", "minimizers", "extraction", "repair", "statistics",
                                             "validate", "read mesh", "improvement"};
  EXPECT_EQ(progress_stages(events), expected);
}

// Issue 8: the adaptive octree is what a caller gets without asking; adaptive(false) is the
// uniform mesh of one cell per voxel.
TEST(Mesh_3, AdaptiveOctreeIsTheDefault)
{
  auto img = make_image(16, 16, 16, [](std::size_t i, std::size_t j, std::size_t k) {
    return std::uint16_t(1 + (i >= 7) + 2 * (j + k >= 20));
  });
  LDC::Mesh_statistics_3 sd, su;
  const Mesh d = LDC::labeled_dual_contouring_3(img, params::statistics(&sd));
  const Mesh a = LDC::labeled_dual_contouring_3(img, params::adaptive(true));
  const Mesh u = LDC::labeled_dual_contouring_3(img, params::adaptive(false).statistics(&su));
  EXPECT_EQ(d.tetrahedra, a.tetrahedra);
  EXPECT_EQ(d.points, a.points);
  EXPECT_GT(sd.coarse_leaves, 0u);
  EXPECT_EQ(su.coarse_leaves, 0u);
  EXPECT_LT(5 * d.tetrahedra.size(), u.tetrahedra.size());
  check_mesh(d, img, false, 1, true);
  check_mesh(u, img);
#ifdef LDC_TEST_HAS_VALIDATOR
  // The validator's defaults judge the default mesh, lattice checks included.
  const auto r = LDC::validate_tetrahedral_mesh_3(d, img, params::lattice_checks(true));
  EXPECT_TRUE(r.ok()) << r.text();
#endif
}

// Leaves of 8 cells or more whose minimizer the orientation repair would have to move are split
// instead (algorithm.md section 8): every grain of 1000 voxels or more keeps its voxel volume
// within 1%. When the repair moved them, quadDomainCube's worst grain was 9.5% off and the
// bundled example's 1.8%.
TEST(Mesh_3, AdaptiveGrainVolumesWithinOnePercent)
{
  for(const char* f : {"/test/data/cgal_quad_domain_cube/quadDomainCube.inr", "/examples/data/n27_grains.nrrd"}) {
    const auto image = LDC::IO::read_label_image(std::string(LDC_SOURCE_DIR) + f);
    std::visit([&](const auto& im) {
      LDC::Mesh_statistics_3 st;
      const Mesh m = LDC::labeled_dual_contouring_3(im, params::statistics(&st));
      std::size_t splits = 0;
      for(const auto& c : st.adaptive_counts)
        if(c.first == "qef_splits") splits = c.second;
      EXPECT_GT(splits, 0u) << f;
      const double vv = double(im.spacing()[0]) * double(im.spacing()[1]) * double(im.spacing()[2]);
      std::size_t checked = 0;
      for(const auto& mat : st.materials) {
        if(mat.voxel_volume < 1000 * vv) continue;
        ++checked;
        EXPECT_LT(std::fabs(mat.mesh_volume - mat.voxel_volume), 0.01 * mat.voxel_volume)
          << f << " material " << mat.label << ": " << mat.mesh_volume << " against " << mat.voxel_volume;
      }
      EXPECT_GT(checked, 3u) << f;
      check_mesh(m, im, false, 1, true);
    }, image);
  }
}

// Materials whose adaptive mesh volume is more than volume_tolerance off their voxel volume are
// meshed again with their interface cells at the finest level (algorithm.md section 8,
// "Material volumes"). On the IN100 crop without the check, six grains of 1000 voxels or more
// are 1.06-3.48% off (the worst, label 1407, a sheet about a voxel thick); with it none is over
// 1%, and the mesh is still judged against the finest reference.
TEST(Mesh_3, AdaptiveMaterialsOffTheirVolumeAreMeshedAgain)
{
  const auto image = LDC::IO::read_label_image(std::string(LDC_SOURCE_DIR) +
                                               "/test/data/in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd");
  std::visit([&](const auto& im) {
    const double vv = double(im.spacing()[0]) * double(im.spacing()[1]) * double(im.spacing()[2]);
    auto off_labels = [&](const LDC::Mesh_statistics_3& st, double tol) {
      std::vector<std::uint32_t> off;
      for(const auto& mat : st.materials)
        if(mat.voxel_volume >= 1000 * vv && std::fabs(mat.mesh_volume - mat.voxel_volume) > tol * mat.voxel_volume)
          off.push_back(mat.label);
      return off;
    };
    LDC::Mesh_statistics_3 unchecked, checked;
    const Mesh u = LDC::labeled_dual_contouring_3(im, params::volume_tolerance(0).statistics(&unchecked));
    const Mesh m = LDC::labeled_dual_contouring_3(im, params::statistics(&checked));
    const std::vector<std::uint32_t> off = off_labels(unchecked, 0.01);
    EXPECT_GE(off.size(), 3u);
    EXPECT_TRUE(std::find(off.begin(), off.end(), 1407u) != off.end());
    EXPECT_FALSE(off_labels(unchecked, 0.03).empty());
    EXPECT_EQ(unchecked.volume_passes, 0u);
    EXPECT_TRUE(unchecked.volume_refined_labels.empty());

    EXPECT_TRUE(off_labels(checked, 0.01).empty());
    EXPECT_GE(checked.volume_passes, 1u);
    for(std::uint32_t l : off)
      EXPECT_TRUE(std::binary_search(checked.volume_refined_labels.begin(), checked.volume_refined_labels.end(), l)) << l;
    // The finer interfaces cost tets, a fraction of what the uniform mesh has.
    EXPECT_GT(m.tetrahedra.size(), u.tetrahedra.size());
    EXPECT_LT(m.tetrahedra.size(), u.tetrahedra.size() * 5 / 4);
    // Every stage once in the report, the passes' times added up.
    std::set<std::string> names;
    for(const auto& x : checked.stage_seconds) EXPECT_TRUE(names.insert(x.first).second) << x.first;
    EXPECT_EQ(names.count("volume_check"), 1u);
#ifdef LDC_TEST_HAS_VALIDATOR
    // 2.6 M tets: the validator alone (check_mesh's face map would take most of a minute).
    const auto report = LDC::validate_tetrahedral_mesh_3(m, im, params::adaptive(true).lattice_checks(true));
    EXPECT_TRUE(report.ok()) << report.text();
    EXPECT_TRUE(report.reference_computed);
#endif
  }, image);
}

namespace {
// The labels and split cells of the finest octree, as labeled_dual_contouring_3() makes them
// before the adaptive leaves.
template <class Image>
void load_finest_octree_3(LDC::internal::Octree_3& tree, const Image& im, const LDC::internal::Layer_loop_3& loop)
{
  tree.load_labels(im, loop);
  const LDC::internal::Hybrid_complex_3 hyb(tree);
  LDC::internal::mark_split_cells_3(tree, hyb, loop);
}
} // namespace

// A build after protect_labels() takes the last build's merge verdicts and split checks
// (algorithm.md section 8, "Material volumes"): its leaves, minimizers and counts must be those
// of a fresh octree given the same protection, pass after pass (the third with neighbours too).
TEST(Mesh_3, AdaptiveBuildAgainEqualsBuildFromScratch)
{
  using namespace LDC::internal;
  const auto image = LDC::IO::read_label_image(std::string(LDC_SOURCE_DIR) +
                                               "/test/data/in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd");
  std::visit([&](const auto& im) {
    typedef std::decay_t<decltype(im)> Image;
    const Layer_loop_3 loop(true);
    Octree_3 tree(im, 1);
    load_finest_octree_3(tree, im, loop);
    const auto np = params::default_values();
    const Minimizers_3<Image> mins(im, tree, np.svd_threshold_);
    Adaptive_octree_3<Image> again(im, tree, mins);
    again.build(np, loop);
    EXPECT_FALSE(again.built_again());
    // Some of the labels the volume check protects on this image, then all of them (those given
    // again, and 2199 at once, with neighbours), then 1156 again, with neighbours.
    const std::vector<std::vector<std::uint32_t>> passes = {{866, 916, 1407}, {866, 916, 1156, 1407, 1578, 2199}, {1156}};
    const std::vector<std::vector<std::uint32_t>> far = {{}, {2199}, {}};
    std::vector<std::uint8_t> before(tree.number_of_cells());
    for(std::size_t c = 0; c < before.size(); ++c) before[c] = std::uint8_t(again.level(c));
    for(std::size_t p = 0; p < passes.size(); ++p) {
      ASSERT_TRUE(again.protect_labels(passes[p], far[p]));
      again.build(np, loop);
      EXPECT_TRUE(again.built_again());
      Adaptive_octree_3<Image> fresh(im, tree, mins);
      for(std::size_t q = 0; q <= p; ++q) fresh.protect_labels(passes[q], far[q]);
      fresh.build(np, loop);
      EXPECT_FALSE(fresh.built_again());
      std::size_t differ = 0, coarse = 0, moved = 0, finer = 0;
      for(std::size_t K = 0; K < tree.ext_cells(2); ++K)
        for(std::size_t J = 0; J < tree.ext_cells(1); ++J)
          for(std::size_t I = 0; I < tree.ext_cells(0); ++I) {
            const std::size_t cid = tree.cell_index(I, J, K);
            differ += again.level(cid) != fresh.level(cid);
            finer += again.level(cid) < before[cid];
            if(again.level(cid) == 0 || !again.is_origin(cid)) continue;
            ++coarse;
            const std::size_t C[3] = {I, J, K};
            const Vec_3 x = again.coarse_piece(C, true), y = fresh.coarse_piece(C, true);
            moved += x[0] != y[0] || x[1] != y[1] || x[2] != y[2];
          }
      EXPECT_EQ(differ, 0u) << "pass " << p;
      EXPECT_EQ(moved, 0u) << "pass " << p;
      EXPECT_GT(coarse, 1000u);
      EXPECT_GT(finer, 0u) << "pass " << p << " protected nothing new";
      EXPECT_EQ(again.coarse_leaves(), fresh.coarse_leaves());
      EXPECT_TRUE(again.counts() == fresh.counts()) << "pass " << p;
      for(std::size_t c = 0; c < before.size(); ++c) before[c] = std::uint8_t(again.level(c));
    }
  }, image);
}

// 2:1 balance, except that a leaf of one material may have neighbours two levels finer
// (algorithm.md section 8, "Balance"): its minimizer is its centre, which the repair never moves.
// Checked on the octree itself: no interface leaf has a neighbour more than one level finer, no
// leaf one more than two, and the bundled example has one-material leaves graded two levels.
TEST(Mesh_3, AdaptiveBalanceTwoLevelsOnlyNextToOneMaterialLeaves)
{
  using namespace LDC::internal;
  const auto image = LDC::IO::read_label_image(std::string(LDC_SOURCE_DIR) + "/examples/data/n27_grains.nrrd");
  std::visit([&](const auto& im) {
    typedef std::decay_t<decltype(im)> Image;
    const Layer_loop_3 loop(false);
    Octree_3 tree(im, 1);
    load_finest_octree_3(tree, im, loop);
    const Minimizers_3<Image> mins(im, tree, params::default_values().svd_threshold_);
    Adaptive_octree_3<Image> adapt(im, tree, mins);
    adapt.build(params::default_values(), loop);
    ASSERT_TRUE(adapt.active());
    const std::uint32_t* lab = tree.labels();
    const std::size_t M[3] = {tree.ext_cells(0) - 2, tree.ext_cells(1) - 2, tree.ext_cells(2) - 2};
    std::size_t two_level = 0, one_material_leaves = 0, interface_leaves = 0;
    for(std::size_t K = 1; K <= M[2]; ++K)
      for(std::size_t J = 1; J <= M[1]; ++J)
        for(std::size_t I = 1; I <= M[0]; ++I) {
          const std::size_t cid = tree.cell_index(I, J, K);
          const int L = adapt.level(cid);
          if(L < 2 || !adapt.is_origin(cid)) continue;
          const std::size_t C[3] = {I, J, K};
          std::size_t lo[3], hi[3];
          adapt.extent(C, lo, hi);
          bool one = true;
          for(int c = 1; c < 8; ++c)
            one &= lab[tree.point_index((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2])]
                   == lab[tree.point_index(lo[0], lo[1], lo[2])];
          ++(one ? one_material_leaves : interface_leaves);
          int finest = L;
          for(std::size_t k = std::max<std::size_t>(1, K - 1); k <= std::min(M[2], hi[2]); ++k)
            for(std::size_t j = std::max<std::size_t>(1, J - 1); j <= std::min(M[1], hi[1]); ++j)
              for(std::size_t i = std::max<std::size_t>(1, I - 1); i <= std::min(M[0], hi[0]); ++i)
                finest = std::min(finest, adapt.level(tree.cell_index(i, j, k)));
          EXPECT_LE(L - finest, one ? 2 : 1) << "leaf at " << I << " " << J << " " << K << " level " << L;
          two_level += (L - finest == 2);
        }
    EXPECT_GT(two_level, 0u);
    EXPECT_GT(one_material_leaves, 0u);
    EXPECT_GT(interface_leaves, 0u);
  }, image);
}
