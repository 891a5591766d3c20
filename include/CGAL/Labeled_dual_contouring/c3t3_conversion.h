// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_C3T3_CONVERSION_H
#define CGAL_LABELED_DUAL_CONTOURING_C3T3_CONVERSION_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/junction_curves_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <CGAL/Mesh_3/tet_soup_to_c3t3.h>
#include <CGAL/Triangulation_utils_3.h>

#include <array>
#include <climits>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

// Surface patch index of the interface between subdomains a and b (0: out of the complex):
// the pair itself when the complex uses pairs (as Labeled_mesh_domain_3 does), else `id`.
template <class Surface_patch_index>
Surface_patch_index make_surface_patch_index_3(int a, int b, int id)
{
  if constexpr(std::is_integral<Surface_patch_index>::value) {
    (void)a; (void)b;
    return Surface_patch_index(id);
  } else {
    (void)id;
    return Surface_patch_index(std::min(a, b), std::max(a, b));
  }
}

// from_c3t3() with the label given to the finite cells out of the complex, and whether those
// cells are kept as tetrahedra.
template <class C3t3>
Tetrahedral_mesh_3 from_c3t3_3(const C3t3& c3t3, bool keep_outside_cells, std::uint32_t outside_cells_label)
{
  typedef typename C3t3::Triangulation Tr;
  typedef typename Tr::Vertex_handle Vh;
  typedef typename Tr::Cell_handle Ch;
  typedef Tetrahedral_mesh_3::Point_3 Point_3;
  const Tr& tr = c3t3.triangulation();
  auto cp = tr.geom_traits().construct_point_3_object();
  auto kept = [&](Ch c) { return !tr.is_infinite(c) && (keep_outside_cells || c3t3.is_in_complex(c)); };
  auto material = [&](Ch c) -> std::uint32_t {
    if(tr.is_infinite(c)) return outside_label;
    if(c3t3.is_in_complex(c)) return std::uint32_t(c3t3.subdomain_index(c));
    return outside_cells_label;
  };
  Tetrahedral_mesh_3 m;
  // Vertices of kept cells, numbered in the triangulation's order (the order to_c3t3() created them in).
  std::unordered_map<Vh, std::uint32_t> index;
  for(auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c)
    if(kept(c))
      for(int i = 0; i < 4; ++i) index.emplace(c->vertex(i), 0u);
  m.points.reserve(index.size());
  for(auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    auto it = index.find(v);
    if(it == index.end()) continue;
    it->second = std::uint32_t(m.points.size());
    m.points.push_back(Point_3(cp(tr.point(v))));
  }
  for(auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    if(!kept(c)) continue;
    std::array<std::uint32_t, 4> t{index[c->vertex(0)], index[c->vertex(1)], index[c->vertex(2)], index[c->vertex(3)]};
    if(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == CGAL::NEGATIVE)
      std::swap(t[2], t[3]);
    m.tetrahedra.push_back(t);
    m.tetrahedron_materials.push_back(material(c));
  }
  // Interface triangles: each is written by the cell of its pair's first material, which is
  // always a kept cell (the meshed side, or the lower of two meshed sides).
  for(auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    if(!kept(c)) continue;
    const std::uint32_t mc = material(c);
    for(int i = 0; i < 4; ++i) {
      const Ch n = c->neighbor(i);
      const std::uint32_t mn = material(n);
      if(mn == mc) continue;
      if(kept(n) && mn < mc) continue;
      std::array<std::uint32_t, 3> f{index[c->vertex(Triangulation_utils_3::vertex_triple_index(i, 0))],
                                     index[c->vertex(Triangulation_utils_3::vertex_triple_index(i, 1))],
                                     index[c->vertex(Triangulation_utils_3::vertex_triple_index(i, 2))]};
      // The normal points away from the first material: c's own vertex i is on its negative side.
      const Point_3& apex = m.points[index[c->vertex(i)]];
      if(CGAL::orientation(m.points[f[0]], m.points[f[1]], m.points[f[2]], apex) == CGAL::POSITIVE)
        std::swap(f[1], f[2]);
      m.interface_triangles.push_back(f);
      m.triangle_materials.push_back({mc, mn});
    }
  }
  return m;
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Builds a `CGAL::Mesh_complex_3_in_triangulation_3` from `mesh`, so that CGAL's tools (writers
/// such as `CGAL::IO::output_to_medit()`, `CGAL::tetrahedral_isotropic_remeshing()`) take it.
///
/// - every tetrahedron becomes a finite cell (same vertex order, same coordinates); a cell of
///   material `m != 0` is in the complex with subdomain index `m`; cells of material 0 (present
///   when the mesh was made with `mesh_background(true)`) are out of the complex;
/// - the box surface is closed by the infinite vertex;
/// - every interface triangle whose two sides are not both out of the complex is a facet in the
///   complex; its surface patch index is the pair of subdomain indices (box side: 0) when
///   `C3t3::Surface_patch_index` is a pair, else a number per pair starting at 1;
/// - the junction curves (edges where the interface is not one patch: three or more materials,
///   box edges, material boundaries on the box faces) are edges in the complex, one curve index
///   per polyline starting at 1; their corners are corners of the complex. Vertex dimensions are
///   set to 0 (corner), 1 (curve), 2 (interface) or 3.
///
/// \tparam C3t3 a `Mesh_complex_3_in_triangulation_3` whose triangulation's cells model
///         `SimplicialMeshCellBase_3` (e.g. from `Mesh_triangulation_3`, or
///         `Tetrahedral_remeshing::Remeshing_triangulation_3`), with integral
///         `Subdomain_index`, `Curve_index` and `Corner_index`.
/// \pre The tetrahedra fill the image box (no unmeshed background: use `mesh_background(true)`
///      for images with label 0), as `labeled_dual_contouring_3()` makes them; materials fit an `int`.
/// \throws std::invalid_argument when the mesh has holes or labels too large.
template <class C3t3>
void to_c3t3(const Tetrahedral_mesh_3& mesh, C3t3& c3t3)
{
  typedef typename C3t3::Triangulation Tr;
  typedef typename Tr::Vertex_handle Vh;
  typedef typename Tr::Cell::Surface_patch_index Surface_patch_index;
  typedef typename C3t3::Curve_index Curve_index;
  typedef typename C3t3::Corner_index Corner_index;

  bool has_zero = false;
  for(std::uint32_t l : mesh.tetrahedron_materials) {
    if(l > std::uint32_t(INT_MAX)) throw std::invalid_argument("to_c3t3: material " + std::to_string(l) + " does not fit a subdomain index");
    has_zero |= (l == 0);
  }
  for(const auto& p : mesh.triangle_materials)
    if(p[1] == 0 && !has_zero)
      throw std::invalid_argument("to_c3t3: the mesh does not fill its box (unmeshed background); mesh it with mesh_background(true)");
  c3t3.clear();
  Tr& tr = c3t3.triangulation();
  if(mesh.points.empty()) return;

  std::vector<typename Tr::Point> points;
  points.reserve(mesh.points.size());
  for(const auto& p : mesh.points) points.push_back(typename Tr::Point(p));
  std::vector<std::array<int, 5>> cells(mesh.tetrahedra.size());
  for(std::size_t t = 0; t < cells.size(); ++t)
    cells[t] = {int(mesh.tetrahedra[t][0]), int(mesh.tetrahedra[t][1]), int(mesh.tetrahedra[t][2]),
                int(mesh.tetrahedra[t][3]), int(mesh.tetrahedron_materials[t])};
  // Facets in the complex, keyed as tet_soup_to_c3t3 looks them up (smallest id first).
  std::map<std::array<int, 3>, Surface_patch_index> border;
  std::map<std::pair<int, int>, int> patch_ids;
  for(std::size_t f = 0; f < mesh.interface_triangles.size(); ++f) {
    const int a = int(mesh.triangle_materials[f][0]);
    const int b = mesh.triangle_materials[f][1] == outside_label ? 0 : int(mesh.triangle_materials[f][1]);
    if(a == 0 && b == 0) continue; // between two cells out of the complex
    const int id = patch_ids.emplace(std::make_pair(a, b), int(patch_ids.size()) + 1).first->second;
    std::array<int, 3> k{int(mesh.interface_triangles[f][0]), int(mesh.interface_triangles[f][1]),
                         int(mesh.interface_triangles[f][2])};
    while(k[0] > k[1] || k[0] > k[2]) k = {k[1], k[2], k[0]};
    border[k] = internal::make_surface_patch_index_3<Surface_patch_index>(a, b, id);
  }
  std::vector<Vh> vh;
  if(!CGAL::build_triangulation<Tr, true>(tr, points, cells, border, vh, false))
    throw std::invalid_argument("to_c3t3: the tetrahedra are not a manifold tetrahedralization");
  c3t3.rescan_after_load_of_triangulation();

  for(const auto& F : mesh.interface_triangles)
    for(std::uint32_t v : F) vh[v + 1]->set_dimension(2);
  const internal::Junction_curves_3 J = internal::junction_curves_3(mesh);
  for(std::size_t c = 0; c < J.polylines.size(); ++c) {
    const auto& line = J.polylines[c];
    for(std::size_t i = 0; i + 1 < line.size(); ++i) {
      c3t3.add_to_complex(vh[line[i] + 1], vh[line[i + 1] + 1], Curve_index(int(c) + 1));
      vh[line[i] + 1]->set_dimension(1);
      vh[line[i + 1] + 1]->set_dimension(1);
    }
  }
  for(std::size_t k = 0; k < J.corners.size(); ++k) {
    vh[J.corners[k] + 1]->set_dimension(0);
    c3t3.add_to_complex(vh[J.corners[k] + 1], Corner_index(int(k) + 1));
  }
}

/// \ingroup PkgLabeledDualContouringRef
/// The mesh of a `CGAL::Mesh_complex_3_in_triangulation_3`: its cells in the complex as
/// positively oriented tetrahedra with their subdomain index as material, the vertices they use
/// (in the triangulation's order), and one interface triangle per facet between two different
/// materials, with the conventions of `Tetrahedral_mesh_3` (the side of the infinite vertex is
/// `outside_label`, a finite cell out of the complex is material 0).
/// With `np.mesh_background(true)` the finite cells out of the complex are kept as tetrahedra of
/// material 0, which makes `from_c3t3(to_c3t3(m))` give back `m` for a mesh made with
/// `mesh_background(true)`; without it, for one made without.
template <class C3t3>
Tetrahedral_mesh_3 from_c3t3(const C3t3& c3t3, const parameters::Named_parameters& np = parameters::default_values())
{
  return internal::from_c3t3_3(c3t3, np.mesh_background_, 0u);
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_C3T3_CONVERSION_H
