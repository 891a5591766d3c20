// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MINIMIZERS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_MINIMIZERS_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/internal/hybrid_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/octree_3.h>
#include <CGAL/Labeled_dual_contouring/internal/qef_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

typedef std::array<double, 3> Vec_3;

// Margins that keep a minimizer strictly inside its piece: a point on a piece's boundary gives
// flat tetrahedra. Relative to the cell width (boxes) or in barycentric coordinates (simplices).
constexpr double box_margin_3 = 0.05;
constexpr double simplex_margin_3 = 0.02;
// Edge nodes stay this far (relative) from the edge ends.
constexpr double node_margin_3 = 0.01;

// Moves x along the segment from the simplex's centroid towards x until its smallest barycentric
// coordinate is `simplex_margin_3` ("pulled towards the centroid"). N = 2 (triangle) or 3 (tet).
template <int N>
Eigen::Matrix<double, N, 1> pull_into_simplex_3(const Eigen::Matrix<double, N, 1>* v, const Eigen::Matrix<double, N, 1>& x)
{
  typedef Eigen::Matrix<double, N, 1> V;
  typedef Eigen::Matrix<double, N, N> M;
  V g = v[0];
  for(int i = 1; i <= N; ++i) g += v[i];
  g /= double(N + 1);
  M m;
  for(int i = 0; i < N; ++i) m.col(i) = v[i + 1] - v[0];
  const V l = m.inverse() * (x - v[0]);
  double lam[N + 1];
  lam[0] = 1 - l.sum();
  for(int i = 0; i < N; ++i) lam[i + 1] = l[i];
  const double gc = 1.0 / double(N + 1);
  double s = 1;
  for(int i = 0; i <= N; ++i)
    if(!(lam[i] >= simplex_margin_3)) {
      const double si = (gc - simplex_margin_3) / (gc - lam[i]);
      if(!(si >= 0)) { s = 0; break; }
      s = std::min(s, si);
    }
  if(!(s >= 0 && s <= 1)) s = 0;
  return g + s * (x - g);
}

// Minimizers of every piece of the hybrid complex (algorithm.md section 4).
template <class Oracle>
class Minimizers_3
{
public:
  Minimizers_3(const Oracle& oracle, const Octree_3& tree, double svd_threshold)
    : o_(oracle), t_(tree), h_(tree), thr_(svd_threshold) {}

  Vec_3 point(std::size_t I, std::size_t J, std::size_t K) const
  { return {t_.coord(0, I), t_.coord(1, J), t_.coord(2, K)}; }

  // Crossing of the grid edge from image point e to e + e_axis (extended indices, labels differ):
  // the fraction along the edge and the oracle's normal. For cell_size > 1 the first change along
  // the voxels of the edge is used.
  double edge_crossing(const std::array<std::size_t, 3>& e, int axis, Vec_3* normal) const
  {
    std::size_t v[3] = {t_.voxel(0, e[0]), t_.voxel(1, e[1]), t_.voxel(2, e[2])};
    const std::size_t len = t_.voxel(axis, e[axis] + 1) - v[axis];
    std::size_t s = 0;
    if(len > 1) {
      const auto l0 = o_.label(v[0], v[1], v[2]);
      for(s = 0; s + 1 < len; ++s) {
        std::size_t w[3] = {v[0], v[1], v[2]};
        w[axis] += s + 1;
        if(!(o_.label(w[0], w[1], w[2]) == l0)) break;
      }
      v[axis] += s;
    }
    const Hermite_data<3> hd = o_.crossing(v[0], v[1], v[2], axis);
    if(normal) *normal = {hd.normal[0], hd.normal[1], hd.normal[2]};
    double tc = (double(s) + hd.t) / double(len);
    if(!(tc >= node_margin_3)) tc = node_margin_3;
    if(!(tc <= 1 - node_margin_3)) tc = 1 - node_margin_3;
    return tc;
  }

  Vec_3 edge_node(const std::array<std::size_t, 3>& e, int axis) const
  {
    Vec_3 p = point(e[0], e[1], e[2]);
    std::array<std::size_t, 3> f = e;
    ++f[axis];
    // A pad edge has its node on the box plane: the virtual end's position.
    if(t_.is_virtual(axis, e[axis])) { p[axis] = t_.coord(axis, e[axis]); return p; }
    if(t_.is_virtual(axis, f[axis])) { p[axis] = t_.coord(axis, f[axis]); return p; }
    const double tc = edge_crossing(e, axis, nullptr);
    const double a = t_.coord(axis, e[axis]), b = t_.coord(axis, f[axis]);
    p[axis] = a + tc * (b - a);
    if(!(p[axis] > a && p[axis] < b)) p[axis] = 0.5 * (a + b);
    return p;
  }

  // Position of piece `local` of cell (I,J,K). With qef false: the safe position.
  Vec_3 piece(std::size_t I, std::size_t J, std::size_t K, int local, bool qef) const
  {
    const std::size_t C[3] = {I, J, K};
    const std::uint8_t kind = t_.kind[t_.cell_index(I, J, K)];
    if(kind == Octree_3::split_image) return tet_piece(C, local / 2, local % 2, qef);
    // Padded axes are fixed on the box planes; the others form the image part.
    Vec_3 x;
    int free_axes[3], nfree = 0;
    std::size_t img[3];
    for(int a = 0; a < 3; ++a) {
      if(t_.cell_padded(a, C[a])) {
        const bool lo = (C[a] == 0);
        x[a] = t_.coord(a, lo ? 0 : C[a] + 1);
        img[a] = lo ? 1 : C[a];
      } else {
        free_axes[nfree++] = a;
        img[a] = C[a];
      }
    }
    if(nfree == 3) return cube_piece(C, qef);
    if(nfree == 2) {
      int pa = 0;
      while(free_axes[0] == pa || free_axes[1] == pa) ++pa;
      const std::array<std::size_t, 3> base = {img[0], img[1], img[2]};
      const Eigen::Vector2d y = (kind == Octree_3::split_pad) ? pad_triangle(base, pa, local, qef)
                                                              : pad_face(base, pa, qef);
      x[free_axes[0]] = y[0];
      x[free_axes[1]] = y[1];
      return x;
    }
    if(nfree == 1) {
      const int a = free_axes[0];
      const double lo = t_.coord(a, C[a]), hi = t_.coord(a, C[a] + 1);
      x[a] = 0.5 * (lo + hi);
      std::array<std::size_t, 3> e = {img[0], img[1], img[2]};
      std::array<std::size_t, 3> f = e;
      ++f[a];
      if(qef && t_.label(e[0], e[1], e[2]) != t_.label(f[0], f[1], f[2])) {
        const double tc = edge_crossing(e, a, nullptr);
        x[a] = clamp_box(lo + tc * (hi - lo), lo, hi);
      }
      return x;
    }
    return x;
  }

  // Label of the body centre of a split cell.
  std::uint32_t centre_label(std::size_t I, std::size_t J, std::size_t K) const
  {
    std::uint32_t c[8];
    h_.cell_labels(I, J, K, c);
    return majority_label_3(c, 8);
  }

  Vec_3 cell_centre(const std::size_t C[3]) const
  {
    return {0.5 * (t_.coord(0, C[0]) + t_.coord(0, C[0] + 1)), 0.5 * (t_.coord(1, C[1]) + t_.coord(1, C[1] + 1)),
            0.5 * (t_.coord(2, C[2]) + t_.coord(2, C[2] + 1))};
  }

private:
  static double clamp_box(double x, double lo, double hi)
  {
    const double m = box_margin_3 * (hi - lo);
    if(!(x >= lo + m)) x = lo + m;
    if(!(x <= hi - m)) x = hi - m;
    return x;
  }

  static Eigen::Vector3d ev(const Vec_3& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

  // Adds the Hermite plane of the grid edge between image points e and e + e_axis if it changes
  // material.
  template <class Q, class Project>
  void add_edge(Q& q, const std::array<std::size_t, 3>& e, int axis, const Project& project) const
  {
    std::array<std::size_t, 3> f = e;
    ++f[axis];
    if(t_.label(e[0], e[1], e[2]) == t_.label(f[0], f[1], f[2])) return;
    Vec_3 n;
    const double tc = edge_crossing(e, axis, &n);
    Vec_3 p = point(e[0], e[1], e[2]);
    const double a = t_.coord(axis, e[axis]), b = t_.coord(axis, f[axis]);
    p[axis] = a + tc * (b - a);
    q.add_plane(project(p), project(n));
  }

  Vec_3 cube_piece(const std::size_t C[3], bool qef) const
  {
    const Vec_3 c = cell_centre(C);
    if(!qef) return c;
    Qef_3 q(ev(c));
    auto id = [](const Vec_3& p) { return ev(p); };
    for(int a = 0; a < 3; ++a)
      for(int i = 0; i < 8; ++i) {
        if((i >> a) & 1) continue;
        const std::array<std::size_t, 3> e = {C[0] + (i & 1), C[1] + ((i >> 1) & 1), C[2] + ((i >> 2) & 1)};
        add_edge(q, e, a, id);
      }
    if(q.number_of_points() == 0) return c;
    const Eigen::Vector3d x = q.solve(thr_);
    Vec_3 r;
    for(int a = 0; a < 3; ++a) r[a] = clamp_box(x[a], t_.coord(a, C[a]), t_.coord(a, C[a] + 1));
    return r;
  }

  std::array<std::size_t, 3> face_corner_index(const std::array<std::size_t, 3>& base, int a, int k) const
  {
    int u, v;
    face_axes_3(a, u, v);
    static const int cu[4] = {0, 1, 1, 0}, cv[4] = {0, 0, 1, 1};
    std::array<std::size_t, 3> r = base;
    r[u] += cu[k];
    r[v] += cv[k];
    return r;
  }

  int face_diag(const std::array<std::size_t, 3>& base, int a) const
  {
    std::uint32_t l[4];
    for(int k = 0; k < 4; ++k) {
      const auto p = face_corner_index(base, a, k);
      l[k] = t_.label(p[0], p[1], p[2]);
    }
    return face_diagonal_3(l[0], l[1], l[2], l[3]);
  }

  // Face-pad cell: 2D problem on its image face (normal a, lowest point base).
  Eigen::Vector2d pad_face(const std::array<std::size_t, 3>& base, int a, bool qef) const
  {
    int u, v;
    face_axes_3(a, u, v);
    const double ulo = t_.coord(u, base[u]), uhi = t_.coord(u, base[u] + 1);
    const double vlo = t_.coord(v, base[v]), vhi = t_.coord(v, base[v] + 1);
    const Eigen::Vector2d c(0.5 * (ulo + uhi), 0.5 * (vlo + vhi));
    if(!qef) return c;
    Qef_face_3 q(c);
    auto proj = [u, v](const Vec_3& p) { return Eigen::Vector2d(p[u], p[v]); };
    // Edges c0-c1 and c3-c2 along u, c0-c3 and c1-c2 along v.
    add_edge(q, face_corner_index(base, a, 0), u, proj);
    add_edge(q, face_corner_index(base, a, 3), u, proj);
    add_edge(q, face_corner_index(base, a, 0), v, proj);
    add_edge(q, face_corner_index(base, a, 1), v, proj);
    if(q.number_of_points() == 0) return c;
    const Eigen::Vector2d x = q.solve(thr_);
    return Eigen::Vector2d(clamp_box(x[0], ulo, uhi), clamp_box(x[1], vlo, vhi));
  }

  // Adds the Hermite data of the triangle side k0-k1 (cyclic face corners) of the face (base, a):
  // a plane for a face edge, the midpoint for the diagonal.
  template <class Q, class Project>
  void add_triangle_side(Q& q, const std::array<std::size_t, 3>& base, int a, int k0, int k1, const Project& project) const
  {
    int u, v;
    face_axes_3(a, u, v);
    const auto p0 = face_corner_index(base, a, k0), p1 = face_corner_index(base, a, k1);
    const std::uint32_t l0 = t_.label(p0[0], p0[1], p0[2]), l1 = t_.label(p1[0], p1[1], p1[2]);
    if(l0 == l1) return;
    if(((k0 - k1) & 1) == 0) { // diagonal
      const Vec_3 x0 = point(p0[0], p0[1], p0[2]), x1 = point(p1[0], p1[1], p1[2]);
      q.add_mass_point(project(Vec_3{0.5 * (x0[0] + x1[0]), 0.5 * (x0[1] + x1[1]), 0.5 * (x0[2] + x1[2])}));
      return;
    }
    // The lower end along the edge's axis.
    int axis = (p0[u] != p1[u]) ? u : v;
    const auto& e = (p0[axis] < p1[axis]) ? p0 : p1;
    add_edge(q, e, axis, project);
  }

  Eigen::Vector2d pad_triangle(const std::array<std::size_t, 3>& base, int a, int t, bool qef) const
  {
    int u, v;
    face_axes_3(a, u, v);
    const int d = face_diag(base, a);
    const int* tri = face_triangle_3(d, t);
    Eigen::Vector2d w[3];
    for(int i = 0; i < 3; ++i) {
      const auto p = face_corner_index(base, a, tri[i]);
      w[i] = Eigen::Vector2d(t_.coord(u, p[u]), t_.coord(v, p[v]));
    }
    const Eigen::Vector2d g = (w[0] + w[1] + w[2]) / 3.0;
    if(!qef) return g;
    Qef_face_3 q(g);
    auto proj = [u, v](const Vec_3& p) { return Eigen::Vector2d(p[u], p[v]); };
    for(int i = 0; i < 3; ++i) add_triangle_side(q, base, a, tri[i], tri[(i + 1) % 3], proj);
    if(q.number_of_points() == 0) return g;
    return pull_into_simplex_3<2>(w, q.solve(thr_));
  }

  Vec_3 tet_piece(const std::size_t C[3], int f, int t, bool qef) const
  {
    const int a = f / 2, s = f % 2;
    std::array<std::size_t, 3> base = {C[0], C[1], C[2]};
    base[a] += s;
    const int d = face_diag(base, a);
    const int* tri = face_triangle_3(d, t);
    Eigen::Vector3d w[4];
    for(int i = 0; i < 3; ++i) {
      const auto p = face_corner_index(base, a, tri[i]);
      w[i] = ev(point(p[0], p[1], p[2]));
    }
    w[3] = ev(cell_centre(C));
    const Eigen::Vector3d g = (w[0] + w[1] + w[2] + w[3]) / 4.0;
    if(!qef) return {g[0], g[1], g[2]};
    Qef_3 q(g);
    auto id = [](const Vec_3& p) { return ev(p); };
    for(int i = 0; i < 3; ++i) add_triangle_side(q, base, a, tri[i], tri[(i + 1) % 3], id);
    const std::uint32_t lc = centre_label(C[0], C[1], C[2]);
    for(int i = 0; i < 3; ++i) {
      const auto p = face_corner_index(base, a, tri[i]);
      if(t_.label(p[0], p[1], p[2]) != lc) q.add_mass_point(0.5 * (w[i] + w[3]));
    }
    if(q.number_of_points() == 0) return {g[0], g[1], g[2]};
    const Eigen::Vector3d x = pull_into_simplex_3<3>(w, q.solve(thr_));
    return {x[0], x[1], x[2]};
  }

  const Oracle& o_;
  const Octree_3& t_;
  Hybrid_complex_3 h_;
  double thr_;
};

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
