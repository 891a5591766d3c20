// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_MESH_DOMAIN_3_H
#define CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_MESH_DOMAIN_3_H

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/junction_curves_3.h>
#include <CGAL/Labeled_dual_contouring/internal/tetrahedron_locator_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_domain_with_polyline_features_3.h>

#include <climits>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// A model of CGAL's `MeshDomainWithFeatures_3` built from a mesh of this package, so that
/// `CGAL::make_mesh_3()` (with `CGAL::Mesh_criteria_3`, including `edge_size` for the features)
/// and the optimisers `CGAL::perturb_mesh_3()`, `CGAL::exude_mesh_3()`, `CGAL::odt_optimize_mesh_3()`,
/// `CGAL::lloyd_optimize_mesh_3()` mesh exactly the topology this package resolved:
///
/// - the subdomain index at a point is the material of the tetrahedron of the mesh that contains
///   it (0 outside the image box and in unmeshed background), found through a grid of buckets
///   and exact orientation tests, not the label of the nearest voxel;
/// - surface intersections are found by bisection on that function (the `Labeled_mesh_domain_3`
///   machinery, here with a relative error bound of 1e-10 by default), so they lie on the
///   mesh's interface triangles up to that bound; surface patches are material pairs. (The
///   bisection returns a midpoint, which on the box faces can lie outside the box by up to the
///   bound; 1e-10 keeps it within the validator's box tolerance, 1e-9 of the box size, where
///   1e-6 put Mesh_3 vertices visibly outside it.)
/// - the 1D features are the junction curves of the mesh (edges where three or more interface
///   patches meet, box edges, material boundaries on box faces), cut at their corners, added with
///   `add_features()` so that Mesh_3 protects them with balls.
///
/// \cgalModels `MeshDomainWithFeatures_3`
///
/// It derives from `CGAL::Mesh_domain_with_polyline_features_3<CGAL::Labeled_mesh_domain_3<K>>`
/// and has all its types and functors.
///
/// \tparam K a CGAL kernel, by default `CGAL::Exact_predicates_inexact_constructions_kernel`.
template <class K = CGAL::Exact_predicates_inexact_constructions_kernel>
class Labeled_dual_contouring_mesh_domain_3
  : public CGAL::Mesh_domain_with_polyline_features_3<CGAL::Labeled_mesh_domain_3<K>>
{
  typedef CGAL::Mesh_domain_with_polyline_features_3<CGAL::Labeled_mesh_domain_3<K>> Base;
  typedef internal::Tetrahedron_locator_3 Locator_;

public:
  typedef typename K::Point_3 Point_3;
  typedef typename K::FT FT;
  typedef std::vector<Point_3> Polyline_3;

  /// Builds the domain of `mesh` (a result of `labeled_dual_contouring_3()`); the domain keeps
  /// its own copy. `relative_error_bound` is the precision of the surface intersections as a
  /// fraction of the box diagonal.
  explicit Labeled_dual_contouring_mesh_domain_3(Tetrahedral_mesh_3 mesh, const FT& relative_error_bound = FT(1e-10))
    : Labeled_dual_contouring_mesh_domain_3(make_locator(std::move(mesh)), relative_error_bound)
  {}

  /// The mesh the domain was built from.
  const Tetrahedral_mesh_3& mesh() const { return m_locator->mesh(); }
  /// The junction curves given to Mesh_3 as features (closed ones repeat their first point).
  const std::vector<Polyline_3>& junction_polylines() const { return m_polylines; }
  /// The material of the mesh at `p` (what Mesh_3 sees as the subdomain index).
  int material(const Point_3& p) const { return int(m_locator->material(to_mesh_point(p))); }

private:
  static Tetrahedral_mesh_3::Point_3 to_mesh_point(const Point_3& p)
  {
    return Tetrahedral_mesh_3::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }

  static std::shared_ptr<const Locator_> make_locator(Tetrahedral_mesh_3 mesh)
  {
    for(std::uint32_t l : mesh.tetrahedron_materials)
      if(l > std::uint32_t(INT_MAX))
        throw std::invalid_argument("Labeled_dual_contouring_mesh_domain_3: material " + std::to_string(l) + " does not fit a subdomain index");
    return std::make_shared<const Locator_>(std::move(mesh));
  }

  // The bisection domain reaches one box-diagonal percent beyond the box, so that rays clipped to
  // it cross the box faces, where the labeling drops to 0.
  static CGAL::Bbox_3 enlarged(const CGAL::Bbox_3& b)
  {
    const double m = 0.01 * std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin())
                                      + CGAL::square(b.zmax() - b.zmin()));
    return CGAL::Bbox_3(b.xmin() - m, b.ymin() - m, b.zmin() - m, b.xmax() + m, b.ymax() + m, b.zmax() + m);
  }

  Labeled_dual_contouring_mesh_domain_3(std::shared_ptr<const Locator_> locator, const FT& error)
    : Base(std::function<int(const Point_3&)>([locator](const Point_3& p) { return int(locator->material(to_mesh_point(p))); }),
           enlarged(locator->bbox()), error),
      m_locator(locator)
  {
    const Tetrahedral_mesh_3& mesh = m_locator->mesh();
    const internal::Junction_curves_3 J = internal::junction_curves_3(mesh);
    m_polylines.reserve(J.polylines.size());
    for(const auto& line : J.polylines) {
      Polyline_3 pl;
      pl.reserve(line.size());
      for(std::uint32_t v : line) pl.push_back(Point_3(mesh.points[v].x(), mesh.points[v].y(), mesh.points[v].z()));
      m_polylines.push_back(std::move(pl));
    }
    this->add_features(m_polylines.begin(), m_polylines.end());
  }

  std::shared_ptr<const Locator_> m_locator;
  std::vector<Polyline_3> m_polylines;
};

/// \ingroup PkgLabeledDualContouringRef
/// Meshes `oracle` (a model of `LabeledImageOracle_3`) with `labeled_dual_contouring_3(oracle, np)`
/// on the uniform octree and improves the mesh (`adaptive(false)` and `improve_quality(true)` are
/// applied whatever `np` says; the other improvement parameters are taken from `np`), and returns
/// the Mesh_3 domain of that mesh (see `Labeled_dual_contouring_mesh_domain_3`). Mesh_3 refines
/// against the domain's interfaces and junction curves, and it did best on these: the finest
/// interfaces (the uniform mesh: over six small images, 4 materials of the wrong topology against
/// 11 with the adaptive mesh as the domain) with junction curves that are no longer lattice
/// staircases (the improvement moves them by at most 0.4 voxel and contracts their short
/// segments: over six small polycrystals, no material of the wrong topology and 3 non-manifold
/// edges against 8 and 52 with the unimproved uniform mesh, 22 and 37 with Mesh_3 on the image;
/// bench/README.md, "The domain's mesh: improved").
/// To build a domain from another mesh, pass it to the constructor: for an image whose uniform
/// mesh (about 12 tetrahedra per voxel) is too large to improve, the improved adaptive mesh
/// (`labeled_dual_contouring_3(oracle, parameters::improve_quality(true))`), with which Mesh_3
/// lost no grain either on the 128^3 Voronoi and the IN100 crop but left 1.2-3.5 times the
/// non-manifold edges (bench/README.md, "Rerun with the improved domain").
template <class Oracle, class K = CGAL::Exact_predicates_inexact_constructions_kernel>
Labeled_dual_contouring_mesh_domain_3<K>
make_labeled_dual_contouring_mesh_domain_3(const Oracle& oracle,
                                           const parameters::Named_parameters& np = parameters::default_values())
{
  parameters::Named_parameters improved = np;
  improved.adaptive(false).improve_quality(true);
  return Labeled_dual_contouring_mesh_domain_3<K>(labeled_dual_contouring_3(oracle, improved));
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_LABELED_DUAL_CONTOURING_MESH_DOMAIN_3_H
