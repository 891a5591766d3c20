// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_TETRAHEDRON_LOCATOR_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_TETRAHEDRON_LOCATOR_3_H

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <CGAL/Bbox_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Material of the tetrahedron of a mesh that contains a point, through a uniform grid of
// buckets. The mesher's elements are local (each within about a voxel cell), so a bucket of a
// few cells holds a few dozen tetrahedra and a query is a few exact orientation tests: the
// labeling function Mesh_3 bisects on sees our tetrahedra, not the voxels.
class Tetrahedron_locator_3
{
public:
  typedef Tetrahedral_mesh_3::Point_3 Point_3;

  explicit Tetrahedron_locator_3(Tetrahedral_mesh_3 mesh, double tets_per_bucket = 8)
    : m_mesh(std::move(mesh))
  {
    const auto& P = m_mesh.points;
    if(P.empty()) return;
    m_lo = {P[0].x(), P[0].y(), P[0].z()};
    m_hi = m_lo;
    for(const auto& p : P)
      for(int d = 0; d < 3; ++d) {
        m_lo[d] = std::min(m_lo[d], p[d]);
        m_hi[d] = std::max(m_hi[d], p[d]);
      }
    double vol = 1;
    for(int d = 0; d < 3; ++d) vol *= std::max(m_hi[d] - m_lo[d], 1e-300);
    const double buckets = std::max(1.0, double(m_mesh.tetrahedra.size()) / tets_per_bucket);
    const double h = std::cbrt(vol / buckets);
    for(int d = 0; d < 3; ++d) {
      m_n[d] = std::size_t(std::max(1.0, std::min(1024.0, std::ceil((m_hi[d] - m_lo[d]) / h))));
      m_h[d] = (m_hi[d] - m_lo[d]) / double(m_n[d]);
      if(!(m_h[d] > 0)) m_h[d] = 1;
    }
    const std::size_t nb = m_n[0] * m_n[1] * m_n[2];
    m_first.assign(nb + 1, 0);
    auto for_buckets = [&](std::size_t t, auto&& f) {
      std::array<std::size_t, 3> b0, b1;
      for(int d = 0; d < 3; ++d) {
        double lo = P[m_mesh.tetrahedra[t][0]][d], hi = lo;
        for(int i = 1; i < 4; ++i) {
          lo = std::min(lo, P[m_mesh.tetrahedra[t][i]][d]);
          hi = std::max(hi, P[m_mesh.tetrahedra[t][i]][d]);
        }
        b0[d] = bucket(d, lo);
        b1[d] = bucket(d, hi);
      }
      for(std::size_t k = b0[2]; k <= b1[2]; ++k)
        for(std::size_t j = b0[1]; j <= b1[1]; ++j)
          for(std::size_t i = b0[0]; i <= b1[0]; ++i) f(i + m_n[0] * (j + m_n[1] * k));
    };
    for(std::size_t t = 0; t < m_mesh.tetrahedra.size(); ++t) for_buckets(t, [&](std::size_t b) { ++m_first[b + 1]; });
    for(std::size_t b = 0; b < nb; ++b) m_first[b + 1] += m_first[b];
    m_tets.resize(m_first[nb]);
    std::vector<std::size_t> fill(m_first.begin(), m_first.end() - 1);
    for(std::size_t t = 0; t < m_mesh.tetrahedra.size(); ++t)
      for_buckets(t, [&](std::size_t b) { m_tets[fill[b]++] = std::uint32_t(t); });
  }

  const Tetrahedral_mesh_3& mesh() const { return m_mesh; }
  CGAL::Bbox_3 bbox() const { return CGAL::Bbox_3(m_lo[0], m_lo[1], m_lo[2], m_hi[0], m_hi[1], m_hi[2]); }

  // 0 outside every tetrahedron (outside the box, or in unmeshed background).
  std::uint32_t material(const Point_3& p) const
  {
    if(m_mesh.points.empty()) return 0;
    for(int d = 0; d < 3; ++d)
      if(!(p[d] >= m_lo[d] && p[d] <= m_hi[d])) return 0;
    const std::size_t b = bucket(0, p.x()) + m_n[0] * (bucket(1, p.y()) + m_n[1] * bucket(2, p.z()));
    const auto& P = m_mesh.points;
    for(std::size_t k = m_first[b]; k < m_first[b + 1]; ++k) {
      const auto& T = m_mesh.tetrahedra[m_tets[k]];
      const Point_3 &a = P[T[0]], &bb = P[T[1]], &c = P[T[2]], &d = P[T[3]];
      if(CGAL::orientation(p, bb, c, d) != CGAL::NEGATIVE && CGAL::orientation(a, p, c, d) != CGAL::NEGATIVE
         && CGAL::orientation(a, bb, p, d) != CGAL::NEGATIVE && CGAL::orientation(a, bb, c, p) != CGAL::NEGATIVE)
        return m_mesh.tetrahedron_materials[m_tets[k]];
    }
    return 0;
  }

private:
  std::size_t bucket(int d, double x) const
  {
    const double f = std::floor((x - m_lo[d]) / m_h[d]);
    if(!(f > 0)) return 0;
    return std::min(m_n[d] - 1, std::size_t(f));
  }

  Tetrahedral_mesh_3 m_mesh;
  std::array<double, 3> m_lo{0, 0, 0}, m_hi{0, 0, 0}, m_h{1, 1, 1};
  std::array<std::size_t, 3> m_n{1, 1, 1};
  std::vector<std::size_t> m_first;
  std::vector<std::uint32_t> m_tets;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_TETRAHEDRON_LOCATOR_3_H
