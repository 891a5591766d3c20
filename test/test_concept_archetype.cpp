// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The algorithms must need nothing beyond the LabeledImageOracle_2/_3 concepts: these stand-in
// models have exactly the concepts' operations (no data(), no point(), no set_label()), and the
// entry points are instantiated with them. They also check that the algorithms only ask for
// crossings of segments whose labels differ, as the concepts' precondition says.

#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace LDC = CGAL::Labeled_dual_contouring;

namespace {

// Two materials split by the plane x + 2y + 3z = c, background nowhere.
class Archetype_oracle_3
{
public:
  typedef std::uint8_t Label;
  const std::array<std::size_t, 3>& dimensions() const { return dims_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  const std::array<double, 3>& origin() const { return origin_; }
  Label label(std::size_t i, std::size_t j, std::size_t k) const { return i + 2 * j + 3 * k < 9 ? 1 : 2; }
  LDC::Hermite_data<3> crossing(std::size_t i, std::size_t j, std::size_t k, int axis) const
  {
    std::array<std::size_t, 3> q{i, j, k};
    ++q[axis];
    if(label(i, j, k) == label(q[0], q[1], q[2]))
      throw std::logic_error("crossing asked for a segment without a material change");
    LDC::Hermite_data<3> h;
    const double n = std::sqrt(14.0);
    h.normal = {1 / n, 2 / n, 3 / n};
    if(label(i, j, k) == 2)
      for(double& c : h.normal) c = -c;
    return h;
  }

private:
  std::array<std::size_t, 3> dims_{5, 4, 3};
  std::array<double, 3> spacing_{1, 1, 1};
  std::array<double, 3> origin_{0, 0, 0};
};

class Archetype_oracle_2
{
public:
  typedef std::uint16_t Label;
  const std::array<std::size_t, 2>& dimensions() const { return dims_; }
  const std::array<double, 2>& spacing() const { return spacing_; }
  const std::array<double, 2>& origin() const { return origin_; }
  Label label(std::size_t i, std::size_t j) const { return (i + j) % 2 == 0 ? 3 : 7; }
  LDC::Hermite_data<2> crossing(std::size_t i, std::size_t j, int axis) const
  {
    std::array<std::size_t, 2> q{i, j};
    ++q[axis];
    if(label(i, j) == label(q[0], q[1]))
      throw std::logic_error("crossing asked for a segment without a material change");
    LDC::Hermite_data<2> h;
    h.normal = {0, 0};
    h.normal[axis] = label(i, j) == 3 ? 1 : -1;
    return h;
  }

private:
  std::array<std::size_t, 2> dims_{4, 3};
  std::array<double, 2> spacing_{1, 1};
  std::array<double, 2> origin_{0, 0};
};

} // namespace

TEST(Concept_archetype, Mesher_3_needs_only_the_concept)
{
  const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(Archetype_oracle_3());
  ASSERT_FALSE(mesh.tetrahedra.empty());
  bool seen[3] = {false, false, false};
  for(auto m : mesh.tetrahedron_materials) {
    ASSERT_TRUE(m == 1 || m == 2);
    seen[m] = true;
  }
  EXPECT_TRUE(seen[1] && seen[2]);
  for(const auto& t : mesh.tetrahedra)
    EXPECT_EQ(CGAL::orientation(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]),
              CGAL::POSITIVE);
}

TEST(Concept_archetype, Mesher_2_needs_only_the_concept)
{
  // A checkerboard: every quad is ambiguous, so this also exercises the split cells.
  const LDC::Triangle_mesh_2 mesh = LDC::labeled_dual_contouring_2(Archetype_oracle_2());
  ASSERT_FALSE(mesh.triangles.empty());
  for(auto m : mesh.triangle_materials) EXPECT_TRUE(m == 3 || m == 7);
  for(const auto& t : mesh.triangles)
    EXPECT_EQ(CGAL::orientation(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]), CGAL::LEFT_TURN);
}
