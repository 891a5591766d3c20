// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_VALIDATE_TETRAHEDRAL_MESH_3_H
#define CGAL_LABELED_DUAL_CONTOURING_VALIDATE_TETRAHEDRAL_MESH_3_H

// An independent judge of `labeled_dual_contouring_3()`: it knows the rules of algorithm.md
// sections 1, 2 and 7 and nothing of the mesher's code. See doc/Labeled_dual_contouring/validator.md.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/huge_pages.h>
#include <CGAL/Labeled_dual_contouring/internal/reference_topology_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/internal/validator_parallel_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// The kinds of failure `validate_tetrahedral_mesh_3()` looks for.
enum class Check_3 {
  input,                ///< sizes, indices, coordinates, materials that cannot be
  orientation,          ///< a tetrahedron not positively oriented (exact predicate)
  duplicate,            ///< two tetrahedra on the same vertex set
  face,                 ///< a triangle in more than two tetrahedra
  boundary,             ///< a face of one tetrahedron neither on the box nor against the background
  manifold_vertex,      ///< a material's tetrahedra around a vertex: not one disk/ball fan
  manifold_edge,        ///< a material's tetrahedra around an edge: not connected through faces
  topology,             ///< components or Euler characteristic differ from the reference
  lost_grain,           ///< a 6-connected component of a meshed label has no tetrahedron
  interface,            ///< interface triangles differ from the faces between materials
  interface_closed,     ///< an interface is not closed
  locality,             ///< an element far from any grid point of its material
  coverage,             ///< a vertex outside the box; the tetrahedra do not fill the box (background meshed) or overfill it
  grid_point_grain,     ///< lattice: a grain has no tet of its material with a vertex exactly at one of its grid points
  number_of_checks
};

inline const char* check_name(Check_3 c)
{
  static const char* names[] = {"input", "orientation", "duplicate", "face", "boundary",
                                "manifold_vertex", "manifold_edge", "topology", "lost_grain",
                                "interface", "interface_closed", "locality", "coverage",
                                "grid_point_grain"};
  return names[int(c)];
}

/// Figures of one meshed label.
struct Material_report_3
{
  std::uint32_t label = 0;
  std::size_t tetrahedra = 0;
  std::int64_t components = 0;           ///< of the mesh region, through shared faces
  std::int64_t euler = 0;                ///< V - E + F - T of the mesh region's closed complex
  bool has_reference = false;
  std::int64_t reference_components = 0;
  std::int64_t reference_euler = 0;
  std::size_t grains = 0;                ///< 6-connected components of the label in the image
  std::size_t lost_grains = 0;
};

struct Validation_report_3
{
  std::array<std::size_t, std::size_t(Check_3::number_of_checks)> failure_counts{};
  /// The first few failures of each kind, human readable, with element ids and coordinates.
  std::vector<std::string> failures;
  std::vector<std::string> notes;

  std::size_t number_of_vertices = 0, number_of_tetrahedra = 0, number_of_interface_triangles = 0;
  std::size_t non_manifold_vertices = 0, non_manifold_edges = 0;
  std::size_t lost_grains = 0;
  std::vector<std::uint32_t> lost_labels;
  std::vector<Material_report_3> materials;
  bool reference_computed = false;
  double mesh_volume = 0, box_volume = 0;
  /// Wall time of the validator's stages (not part of text() or json(), which do not depend on
  /// the machine).
  std::vector<std::pair<std::string, double>> stage_seconds;

  bool ok() const
  {
    for(std::size_t c : failure_counts)
      if(c) return false;
    return true;
  }
  std::size_t count(Check_3 c) const { return failure_counts[std::size_t(c)]; }
  std::size_t number_of_failures() const
  {
    std::size_t s = 0;
    for(std::size_t c : failure_counts) s += c;
    return s;
  }

  static constexpr std::size_t messages_per_kind = 5;
  void fail(Check_3 c, const std::string& message)
  {
    if(failure_counts[std::size_t(c)]++ < messages_per_kind)
      failures.push_back(std::string("[") + check_name(c) + "] " + message);
  }

  std::string text() const
  {
    std::ostringstream o;
    o << (ok() ? "VALID" : "INVALID");
    if(!ok()) o << " (" << number_of_failures() << " failures)";
    o << "\nvertices " << number_of_vertices << ", tetrahedra " << number_of_tetrahedra
      << ", interface triangles " << number_of_interface_triangles << "\n";
    o << "non-manifold vertices " << non_manifold_vertices << ", non-manifold edges "
      << non_manifold_edges << ", lost grains " << lost_grains << ", lost labels " << lost_labels.size();
    for(std::size_t i = 0; i < lost_labels.size() && i < 10; ++i) o << (i ? "," : " (") << lost_labels[i];
    if(!lost_labels.empty()) o << (lost_labels.size() > 10 ? ",...)" : ")");
    o << "\nvolume " << std::setprecision(12) << mesh_volume << " of box " << box_volume << "\n";
    for(std::size_t c = 0; c < failure_counts.size(); ++c)
      if(failure_counts[c]) o << "  " << check_name(Check_3(c)) << ": " << failure_counts[c] << "\n";
    for(const std::string& f : failures) o << f << "\n";
    for(const std::string& n : notes) o << "note: " << n << "\n";
    o << "material      tets  components(mesh/ref)  euler(mesh/ref)  grains  lost\n";
    for(const Material_report_3& m : materials) {
      o << std::setw(8) << m.label << " " << std::setw(9) << m.tetrahedra << "  " << std::setw(9) << m.components << "/";
      if(m.has_reference) o << std::left << std::setw(10) << m.reference_components << std::right;
      else o << std::left << std::setw(10) << "-" << std::right;
      o << "  " << std::setw(6) << m.euler << "/";
      if(m.has_reference) o << std::left << std::setw(8) << m.reference_euler << std::right;
      else o << std::left << std::setw(8) << "-" << std::right;
      o << "  " << std::setw(6) << m.grains << "  " << m.lost_grains << "\n";
    }
    return o.str();
  }

  std::string json() const
  {
    auto quote = [](const std::string& s) {
      std::string r = "\"";
      for(char c : s) {
        if(c == '"' || c == '\\') { r += '\\'; r += c; }
        else if(c == '\n') r += "\\n";
        else if((unsigned char)(c) < 0x20) r += ' ';
        else r += c;
      }
      return r + "\"";
    };
    std::ostringstream o;
    o << std::setprecision(17);
    o << "{\"valid\": " << (ok() ? "true" : "false") << ", \"vertices\": " << number_of_vertices
      << ", \"tetrahedra\": " << number_of_tetrahedra << ", \"interface_triangles\": "
      << number_of_interface_triangles << ", \"non_manifold_vertices\": " << non_manifold_vertices
      << ", \"non_manifold_edges\": " << non_manifold_edges << ", \"lost_grains\": " << lost_grains
      << ", \"lost_labels\": [";
    for(std::size_t i = 0; i < lost_labels.size(); ++i) o << (i ? ", " : "") << lost_labels[i];
    o << "], \"mesh_volume\": " << mesh_volume << ", \"box_volume\": " << box_volume
      << ", \"reference_computed\": " << (reference_computed ? "true" : "false") << ", \"failure_counts\": {";
    bool first = true;
    for(std::size_t c = 0; c < failure_counts.size(); ++c) {
      o << (first ? "" : ", ") << quote(check_name(Check_3(c))) << ": " << failure_counts[c];
      first = false;
    }
    o << "}, \"failures\": [";
    for(std::size_t i = 0; i < failures.size(); ++i) o << (i ? ", " : "") << quote(failures[i]);
    o << "], \"notes\": [";
    for(std::size_t i = 0; i < notes.size(); ++i) o << (i ? ", " : "") << quote(notes[i]);
    o << "], \"materials\": [";
    for(std::size_t i = 0; i < materials.size(); ++i) {
      const Material_report_3& m = materials[i];
      o << (i ? ", " : "") << "{\"label\": " << m.label << ", \"tetrahedra\": " << m.tetrahedra
        << ", \"components\": " << m.components << ", \"euler\": " << m.euler;
      if(m.has_reference)
        o << ", \"reference_components\": " << m.reference_components << ", \"reference_euler\": " << m.reference_euler;
      o << ", \"grains\": " << m.grains << ", \"lost_grains\": " << m.lost_grains << "}";
    }
    o << "]}";
    return o.str();
  }
};

namespace internal {

inline void sort3(std::uint32_t* v)
{
  if(v[0] > v[1]) std::swap(v[0], v[1]);
  if(v[1] > v[2]) std::swap(v[1], v[2]);
  if(v[0] > v[1]) std::swap(v[0], v[1]);
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Checks `mesh` against the labeled image `oracle` (a `LabeledImageOracle_3`). By default only the
/// mesher-neutral checks, which hold for any conforming multi-material mesh of the image whatever
/// made it: orientation, conformity, manifoldness, topology against the reference of algorithm.md
/// section 7, every grain overlapped by its material, interface triangles on the faces between
/// materials and closed. `np.lattice_checks_` adds the checks that hold only for this package's
/// lattice meshes (locality, grains at exact grid points, the interface pair order and
/// orientation convention). `np.mesh_background_` says whether label 0 is a material. The
/// reference checks assume `np.cell_size_ == 1` and are skipped (with a note) otherwise.
template <class Oracle>
Validation_report_3 validate_tetrahedral_mesh_3(const Tetrahedral_mesh_3& mesh, const Oracle& oracle,
                                                const parameters::Named_parameters& np = parameters::default_values())
{
  using internal::Union_find;
  typedef Tetrahedral_mesh_3::Point_3 Point_3;
  const std::uint32_t NONE = std::numeric_limits<std::uint32_t>::max();

  Validation_report_3 R;
  const auto& P = mesh.points;
  const auto& T = mesh.tetrahedra;
  const auto& TM = mesh.tetrahedron_materials;
  const auto& F = mesh.interface_triangles;
  const auto& FM = mesh.triangle_materials;
  R.number_of_vertices = P.size();
  R.number_of_tetrahedra = T.size();
  R.number_of_interface_triangles = F.size();
  const bool background = np.mesh_background_;
  const bool lattice = np.lattice_checks_;
  const std::size_t cell = np.cell_size_ == 0 ? 1 : np.cell_size_;

  const std::array<std::size_t, 3> n{oracle.dimensions()[0], oracle.dimensions()[1], oracle.dimensions()[2]};
  const std::array<double, 3> sp{oracle.spacing()[0], oracle.spacing()[1], oracle.spacing()[2]};
  const std::array<double, 3> org{oracle.origin()[0], oracle.origin()[1], oracle.origin()[2]};
  std::array<double, 3> box_lo, box_hi, tol;
  for(int d = 0; d < 3; ++d) {
    box_lo[d] = org[d] - 0.5 * sp[d];
    box_hi[d] = org[d] + (double(n[d]) - 0.5) * sp[d];
    tol[d] = 1e-9 * sp[d] * double(n[d] + 1); // rounding of the box planes' coordinates only
  }
  R.box_volume = (box_hi[0] - box_lo[0]) * (box_hi[1] - box_lo[1]) * (box_hi[2] - box_lo[2]);

  auto pt = [&](std::uint32_t v) {
    std::ostringstream o;
    o << std::setprecision(12) << "(" << P[v].x() << ", " << P[v].y() << ", " << P[v].z() << ")";
    return o.str();
  };
  auto tet_str = [&](std::size_t t) {
    std::ostringstream o;
    o << std::setprecision(12) << "tet " << t << " [" << T[t][0] << " " << T[t][1] << " " << T[t][2] << " "
      << T[t][3] << "] material " << TM[t] << " at " << pt(T[t][0]) << " " << pt(T[t][1]) << " "
      << pt(T[t][2]) << " " << pt(T[t][3]);
    return o.str();
  };
  auto lab = [](std::uint32_t l) { return l == outside_label ? std::string("outside") : std::to_string(l); };

  // One progress stage, "validate", over all the passes: `done` is the fraction of the whole
  // reached when the pass `name` ends, from the passes' shares of the time measured on the IN100
  // crop and the 128^3 Voronoi polycrystal (bench/README.md).
  internal::Stage_progress_3 progress(np, "validate", 0);
  auto clock_start = std::chrono::steady_clock::now();
  auto stage = [&](const char* name, double done) {
    const auto now = std::chrono::steady_clock::now();
    R.stage_seconds.emplace_back(name, std::chrono::duration<double>(now - clock_start).count());
    clock_start = now;
    progress.reach(done);
  };
  // ---- 0. Input sanity: without it nothing below is safe.
  if(TM.size() != T.size()) R.fail(Check_3::input, "tetrahedron_materials has " + std::to_string(TM.size()) + " entries for " + std::to_string(T.size()) + " tetrahedra");
  if(FM.size() != F.size()) R.fail(Check_3::input, "triangle_materials has " + std::to_string(FM.size()) + " entries for " + std::to_string(F.size()) + " triangles");
  for(std::size_t t = 0; t < T.size(); ++t)
    for(int i = 0; i < 4; ++i)
      if(T[t][i] >= P.size()) { R.fail(Check_3::input, "tet " + std::to_string(t) + " refers to vertex " + std::to_string(T[t][i]) + " of " + std::to_string(P.size())); break; }
  for(std::size_t f = 0; f < F.size(); ++f)
    for(int i = 0; i < 3; ++i)
      if(F[f][i] >= P.size()) { R.fail(Check_3::input, "interface triangle " + std::to_string(f) + " refers to vertex " + std::to_string(F[f][i])); break; }
  if(P.size() >= NONE || T.size() >= NONE / 8) R.fail(Check_3::input, "mesh too large for 32-bit indices");
  if(!R.ok()) return R;
  for(std::size_t v = 0; v < P.size(); ++v) {
    bool inside = true;
    for(int d = 0; d < 3; ++d) {
      const double x = P[v][d];
      if(!std::isfinite(x) || x < box_lo[d] - tol[d] || x > box_hi[d] + tol[d]) inside = false;
    }
    if(!inside) R.fail(Check_3::coverage, "vertex " + std::to_string(v) + " " + pt(std::uint32_t(v)) + " is outside the image box");
  }

  // Image labels, dense.
  std::vector<std::uint32_t> labels, dense;
  internal::dense_labels_3(oracle, labels, dense);
  const std::size_t L = labels.size();
  const std::size_t N = dense.size();
  auto index_of = [&](std::uint32_t l) -> std::size_t {
    auto it = std::lower_bound(labels.begin(), labels.end(), l);
    return (it != labels.end() && *it == l) ? std::size_t(it - labels.begin()) : L;
  };
  auto meshed_label = [&](std::uint32_t l) { return l != outside_label && (l != 0 || background); };
  if(!labels.empty() && labels.back() == outside_label)
    R.fail(Check_3::input, "the image uses the reserved outside label " + std::to_string(outside_label));

  // Material of each tet as an index into `labels` (L: not an image label).
  std::vector<std::uint32_t> tmat;
  internal::reserve_huge(tmat, T.size());
  tmat.resize(T.size());
  std::uint32_t last_material = 0, last_index = std::uint32_t(index_of(0)); // runs of one material are common
  for(std::size_t t = 0; t < T.size(); ++t) {
    if(TM[t] != last_material) { last_material = TM[t]; last_index = std::uint32_t(index_of(TM[t])); }
    tmat[t] = last_index;
    if(!meshed_label(TM[t]) || tmat[t] == L)
      R.fail(Check_3::input, tet_str(t) + ": material " + lab(TM[t]) + (tmat[t] == L ? " is not in the image" : " is not meshed"));
  }

  // The passes below run on fixed chunks, in parallel when np.parallel_; failures are merged in
  // chunk order and sums are of integers (or per chunk, added in order), so the report does not
  // depend on the number of threads.
  typedef internal::Chunk_failures_3<std::size_t(Check_3::number_of_checks)> Chunk;
  const bool par = np.parallel_;
  auto merge = [&R](Chunk& c) {
    std::array<std::size_t, std::size_t(Check_3::number_of_checks)> shown{};
    for(auto& m : c.messages) {
      const std::size_t k = std::size_t(m.first);
      if(R.failure_counts[k] + shown[k]++ < Validation_report_3::messages_per_kind)
        R.failures.push_back(std::string("[") + check_name(Check_3(k)) + "] " + m.second);
    }
    for(std::size_t k = 0; k < c.counts.size(); ++k) R.failure_counts[k] += c.counts[k];
    c = Chunk();
  };
  const std::size_t NT = T.size();
  const std::size_t tet_chunk = std::size_t(1) << 15;
  const std::size_t tet_chunks = (NT + tet_chunk - 1) / tet_chunk;

  stage("input", 0.03);
  // ---- 1. Orientation and volume.
  {
    std::vector<Chunk> parts(tet_chunks);
    std::vector<double> vol(tet_chunks, 0.0);
    internal::for_chunks(NT, tet_chunk, par, [&](std::size_t b, std::size_t e, std::size_t c) {
      for(std::size_t t = b; t < e; ++t) {
        const Point_3 &p0 = P[T[t][0]], &p1 = P[T[t][1]], &p2 = P[T[t][2]], &p3 = P[T[t][3]];
        const CGAL::Orientation o = CGAL::orientation(p0, p1, p2, p3);
        if(o != CGAL::POSITIVE)
          parts[c].fail(int(Check_3::orientation), tet_str(t) + (o == CGAL::ZERO ? " is flat" : " is negative"));
        vol[c] += CGAL::volume(p0, p1, p2, p3);
      }
    }, [&](std::size_t c) { merge(parts[c]); R.mesh_volume += vol[c]; });
  }
  if(R.mesh_volume > R.box_volume * (1 + 1e-9))
    R.fail(Check_3::coverage, "the tetrahedra's volume exceeds the box's: some overlap");
  if(background && std::abs(R.mesh_volume - R.box_volume) > 1e-9 * R.box_volume)
    R.fail(Check_3::coverage, "with the background meshed, the tetrahedra should fill the box");

  auto on_box_plane = [&](const std::uint32_t* v, int cnt) {
    for(int d = 0; d < 3; ++d)
      for(double plane : {box_lo[d], box_hi[d]}) {
        bool all = true;
        for(int i = 0; i < cnt && all; ++i) all = std::abs(P[v[i]][d] - plane) <= tol[d];
        if(all) return true;
      }
    return false;
  };
  // A grid point of label index `li` within L-infinity distance `cell` (grid units) of all of
  // the points: every mesh element lies in the hybrid cells around one lattice vertex of its
  // material, and a body centre's label is carried by one of its cell's corners.
  auto near_label = [&](const std::uint32_t* v, int cnt, std::size_t li) {
    if(li >= L) return false;
    long lo[3], hi[3];
    for(int d = 0; d < 3; ++d) {
      double mn = std::numeric_limits<double>::infinity(), mx = -mn;
      for(int i = 0; i < cnt; ++i) {
        const double g = (P[v[i]][d] - org[d]) / sp[d];
        mn = std::min(mn, g);
        mx = std::max(mx, g);
      }
      // Adaptive meshes: an element of a coarse leaf spans several cells, so the radius grows by
      // the element's own extent along each axis (a weaker, size-relative locality).
      const double r = double(cell) + (np.adaptive_ ? (mx - mn) : 0.0) + 1e-7;
      lo[d] = std::max<long>(0, long(std::ceil(mx - r)));
      hi[d] = std::min<long>(long(n[d]) - 1, long(std::floor(mn + r)));
      if(lo[d] > hi[d]) return false;
    }
    for(long k = lo[2]; k <= hi[2]; ++k)
      for(long j = lo[1]; j <= hi[1]; ++j)
        for(long i = lo[0]; i <= hi[0]; ++i)
          if(dense[std::size_t(i) + n[0] * (std::size_t(j) + n[1] * std::size_t(k))] == li) return true;
    return false;
  };

  // The given interface triangles, sorted by their vertex sets; `match[g]` is filled by the face
  // pass with the face that the triangle must be (one writer per face, so no race).
  struct Given { std::uint32_t v[3]; std::uint32_t id; };
  std::vector<Given> given(F.size());
  for(std::size_t f = 0; f < F.size(); ++f) {
    given[f] = {{F[f][0], F[f][1], F[f][2]}, std::uint32_t(f)};
    internal::sort3(given[f].v);
  }
  auto less3 = [](const std::uint32_t* a, const std::uint32_t* b) {
    return a[0] != b[0] ? a[0] < b[0] : (a[1] != b[1] ? a[1] < b[1] : a[2] < b[2]);
  };
  internal::sort_values(given.begin(), given.end(), [&](const Given& a, const Given& b) {
    return less3(a.v, b.v) || (!less3(b.v, a.v) && a.id < b.id);
  }, par);
  // side_a: tet-face of the tet of material a (the lower one), b: the other side's label
  // (outside_label or 0 for a face of one tet: `single`).
  struct Expected { std::uint32_t side_a = std::numeric_limits<std::uint32_t>::max(); std::uint32_t a = 0, b = 0; bool single = false; };
  std::vector<Expected> match(given.size());

  stage("orientation", 0.08);
  // ---- 2. Vertex stars (tets around each vertex, increasing), the only big array besides the mesh.
  const std::size_t NV = P.size();
  std::vector<std::uint32_t> start(NV + 1, 0), star;
  internal::reserve_huge(star, 4 * NT);
  star.resize(4 * NT);
  for(std::size_t t = 0; t < NT; ++t)
    for(int i = 0; i < 4; ++i) ++start[T[t][i] + 1];
  for(std::size_t v = 0; v < NV; ++v) start[v + 1] += start[v];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for(std::size_t t = 0; t < NT; ++t)
      for(int i = 0; i < 4; ++i) star[fill[T[t][i]]++] = std::uint32_t(t);
  }

  // The star pass packs a tet's place in a star with its slot in 32 bits.
  for(std::size_t v = 0; v < NV; ++v)
    if(start[v + 1] - start[v] >= (std::uint32_t(1) << 30)) {
      R.fail(Check_3::input, "vertex " + std::to_string(v) + " is in " + std::to_string(start[v + 1] - start[v]) + " tetrahedra, more than 2^30");
      return R;
    }

  stage("stars", 0.18);
  // ---- 3. One pass over the vertex stars. Every face is judged at its smallest vertex: how
  // many tets share it (conformity), whether it is on the box, a hole, or an interface (matched
  // against the given triangles), and the union of the two tets when of one material
  // (components). At every vertex: duplicates of the tets whose smallest vertex it is, and per
  // material the manifold fan around the vertex and around each edge, with V and E of each
  // material's closed complex.
  std::vector<std::int64_t> Vm(L + 1, 0), Em(L + 1, 0), Fm(L + 1, 0), Tm(L + 1, 0);
  for(std::size_t t = 0; t < NT; ++t) ++Tm[tmat[t]];
  internal::Concurrent_union_find tet_uf(NT);
  {
    internal::Thread_sums<std::int64_t> sums(3 * (L + 1)); // V, E, F per material
    const std::size_t vchunk = 1024;
    const std::size_t nvch = (NV + vchunk - 1) / vchunk;
    std::vector<Chunk> parts(nvch);
    std::vector<std::size_t> bad_vertices(nvch, 0), bad_edges(nvch, 0);
    std::atomic<std::size_t> chunks_done{0};
    internal::for_chunks(NV, vchunk, par, [&](std::size_t vb, std::size_t ve, std::size_t c) {
      Chunk& out = parts[c];
      std::vector<std::int64_t>& S3 = sums.local();
      std::int64_t* SV = S3.data();
      std::int64_t* SE = S3.data() + (L + 1);
      std::int64_t* SF = S3.data() + 2 * (L + 1);
      // One sort per vertex: the star's (other vertex w, local tet, slot) as packed integers.
      // Its runs are the edges v-w; the faces at v are met in the run of their smaller other
      // vertex, in increasing (a, b) order, and every face containing v-w is paired before the
      // run of w checks the edge's fan.
      std::vector<std::uint64_t> ek, fl;
      std::vector<std::uint32_t> nbl, fan, edg, lm, lmr, wmin, mats, gcnt, groots, touched;
      // Bucketing of the star's entries by w (see below): a small open-addressing table from w
      // to its bucket, all NONE between vertices.
      std::vector<std::uint32_t> hkey(64, NONE), hbucket(64), hused, bw, bcount, border, brank, ebucket;
      std::vector<std::array<std::uint32_t, 4>> lt;
      std::vector<std::array<std::uint32_t, 8>> fo;
      std::vector<std::array<std::uint32_t, 5>> keys;
      std::vector<std::uint32_t> seen;
      struct Material_link { std::int64_t v = 0, e2 = 0, f = 0; std::uint32_t roots = 0; bool boundary = false; };
      std::vector<Material_link> acc;
      auto find = [](std::vector<std::uint32_t>& p, std::uint32_t x) {
        while(p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
        return x;
      };
      // The faces are judged in increasing (v, a, b) order within a chunk, so one cursor walks
      // the sorted given triangles once instead of a binary search per face.
      std::size_t gcur = 0;
      {
        const std::uint32_t first[3] = {std::uint32_t(vb), 0, 0};
        gcur = std::size_t(std::lower_bound(given.begin(), given.end(), first, [&](const Given& g, const std::uint32_t* k) { return less3(g.v, k); }) - given.begin());
      }
      auto find_given = [&](const std::uint32_t* key) {
        while(gcur < given.size() && less3(given[gcur].v, key)) ++gcur;
        std::size_t g1 = gcur;
        while(g1 < given.size() && !less3(key, given[g1].v)) ++g1;
        return std::make_pair(gcur, g1);
      };
      for(std::uint32_t v = std::uint32_t(vb); v < ve; ++v) {
        const std::uint32_t* S = star.data() + start[v];
        const std::uint32_t ns = start[v + 1] - start[v];
        if(ns == 0) continue;
        // Local copies of the star's tets, their materials (and ranks among the star's), and
        // their faces at v: the two other vertices (a <= b) of the face opposite each slot.
        lt.resize(ns);
        lm.resize(ns);
        wmin.resize(ns);
        fo.resize(ns);
        for(std::uint32_t l = 0; l < ns; ++l) {
          lt[l] = T[S[l]];
          lm[l] = tmat[S[l]];
          const std::array<std::uint32_t, 4>& tv = lt[l];
          std::uint32_t w = NONE;
          for(int i = 0; i < 4; ++i)
            if(tv[i] != v) w = std::min(w, tv[i]);
          wmin[l] = w;
          for(int i = 0; i < 4; ++i) {
            fo[l][2 * i] = fo[l][2 * i + 1] = NONE;
            if(tv[i] == v) continue;
            std::uint32_t o[2];
            int k = 0;
            bool skipped_v = false;
            for(int j = 0; j < 4; ++j) {
              if(j == i) continue;
              if(tv[j] == v && !skipped_v) { skipped_v = true; continue; }
              if(k < 2) o[k++] = tv[j];
            }
            if(k < 2) continue; // v absent from this face: a tet with a repeated vertex
            fo[l][2 * i] = std::min(o[0], o[1]);
            fo[l][2 * i + 1] = std::max(o[0], o[1]);
          }
        }
        bool one_material = true;
        for(std::uint32_t l = 1; l < ns; ++l) one_material &= lm[l] == lm[0];
        if(one_material) mats.assign(1, lm[0]);
        else {
          mats.assign(lm.begin(), lm.begin() + std::ptrdiff_t(ns));
          std::sort(mats.begin(), mats.end());
          mats.erase(std::unique(mats.begin(), mats.end()), mats.end());
        }
        const std::size_t nm = mats.size();
        lmr.resize(ns);
        for(std::uint32_t l = 0; l < ns; ++l)
          lmr[l] = nm == 1 ? 0u : std::uint32_t(std::lower_bound(mats.begin(), mats.end(), lm[l]) - mats.begin());
        acc.assign(nm, Material_link());
        gcnt.assign(nm, 0);
        groots.assign(nm, 0);
        // The entries (w, l, s), sorted: they are made in increasing (l, s) order, so a stable
        // counting sort by the rank of w among the star's few distinct w gives the sorted array
        // without sorting its 3 ns 64-bit keys (that sort was a tenth of `check`).
        {
          std::size_t cap = hkey.size();
          while(cap < 8 * std::size_t(ns)) cap *= 2;
          if(cap != hkey.size()) { hkey.assign(cap, NONE); hbucket.resize(cap); }
          const std::size_t mask = cap - 1;
          bw.clear();
          bcount.clear();
          hused.clear();
          ebucket.clear();
          for(std::uint32_t l = 0; l < ns; ++l)
            for(int s = 0; s < 4; ++s) {
              const std::uint32_t w = lt[l][s];
              if(w == v) continue;
              std::size_t h = (std::size_t(w) * 2654435761u) & mask;
              while(hkey[h] != NONE && hkey[h] != w) h = (h + 1) & mask;
              if(hkey[h] == NONE) {
                hkey[h] = w;
                hbucket[h] = std::uint32_t(bw.size());
                hused.push_back(std::uint32_t(h));
                bw.push_back(w);
                bcount.push_back(0);
              }
              ++bcount[hbucket[h]];
              ebucket.push_back(hbucket[h]);
            }
          for(std::uint32_t h : hused) hkey[h] = NONE;
          const std::size_t nb = bw.size();
          border.resize(nb);
          for(std::size_t b = 0; b < nb; ++b) border[b] = std::uint32_t(b);
          std::sort(border.begin(), border.end(), [&](std::uint32_t x, std::uint32_t y) { return bw[x] < bw[y]; });
          brank.resize(nb); // here: the first position of each bucket
          std::uint32_t at = 0;
          for(std::uint32_t b : border) { brank[b] = at; at += bcount[b]; }
          ek.resize(ebucket.size());
          std::size_t e = 0;
          for(std::uint32_t l = 0; l < ns; ++l)
            for(int s = 0; s < 4; ++s)
              if(lt[l][s] != v) ek[brank[ebucket[e++]]++] = (std::uint64_t(lt[l][s]) << 32) | (std::uint64_t(l) << 2) | std::uint64_t(s);
        }
        nbl.assign(4 * std::size_t(ns), NONE);
        fan.resize(ns);
        edg.resize(ns);
        for(std::uint32_t l = 0; l < ns; ++l) fan[l] = l;
        auto local_of = [](std::uint64_t k) { return std::uint32_t((k & 0xFFFFFFFFu) >> 2); };
        for(std::size_t r0 = 0; r0 < ek.size();) {
          const std::uint32_t w = std::uint32_t(ek[r0] >> 32);
          std::size_t r1 = r0 + 1;
          while(r1 < ek.size() && std::uint32_t(ek[r1] >> 32) == w) ++r1;
          // The faces at v whose smaller other vertex is w, by their third vertex x.
          fl.resize(4 * (r1 - r0));
          std::size_t nfl = 0;
          for(std::size_t e = r0; e < r1; ++e) {
            const std::uint32_t l = local_of(ek[e]);
            if(e > r0 && local_of(ek[e - 1]) == l) continue;
            for(int i = 0; i < 4; ++i)
              if(fo[l][2 * i] == w) fl[nfl++] = (std::uint64_t(fo[l][2 * i + 1]) << 32) | (std::uint64_t(l) << 2) | std::uint64_t(i);
          }
          fl.resize(nfl);
          if(nfl == 2) { if(fl[1] < fl[0]) std::swap(fl[0], fl[1]); }
          else std::sort(fl.begin(), fl.end());
          for(std::size_t g0 = 0; g0 < fl.size();) {
            const std::uint32_t fb = std::uint32_t(fl[g0] >> 32);
            std::size_t g1 = g0 + 1;
            while(g1 < fl.size() && std::uint32_t(fl[g1] >> 32) == fb) ++g1;
            const std::size_t cnt = g1 - g0;
            const std::uint32_t l0 = local_of(fl[g0]), i0 = std::uint32_t(fl[g0] & 3);
            if(cnt == 2) {
              const std::uint32_t l1 = local_of(fl[g0 + 1]), i1 = std::uint32_t(fl[g0 + 1] & 3);
              nbl[4 * l0 + i0] = l1;
              nbl[4 * l1 + i1] = l0;
              if(lm[l0] == lm[l1]) {
                const std::uint32_t a = find(fan, l0), b = find(fan, l1);
                if(a != b) fan[a] = b;
              }
            }
            if(v < w) { // the face's smallest vertex: judge the face here
              const std::uint32_t fv[3] = {v, w, fb};
              const std::uint32_t t0 = S[l0];
              const std::uint32_t tf0 = 4 * t0 + i0;
              Expected x;
              if(cnt == 1) {
                ++SF[lm[l0]];
                if(on_box_plane(fv, 3)) x = {tf0, TM[t0], outside_label, true};
                else if(background)
                  out.fail(int(Check_3::boundary), "face of " + tet_str(t0) + " opposite vertex " + std::to_string(lt[l0][i0]) + " has no tet on its other side and is not on the box (a hole)");
                else {
                  if(lattice && !near_label(fv, 3, index_of(0)))
                    out.fail(int(Check_3::boundary), "face of " + tet_str(t0) + " opposite vertex " + std::to_string(lt[l0][i0]) + " has no tet on its other side, is not on the box, and no background grid point is near");
                  x = {tf0, TM[t0], 0, true};
                }
              } else if(cnt == 2) {
                const std::uint32_t l1 = local_of(fl[g0 + 1]), i1 = std::uint32_t(fl[g0 + 1] & 3);
                const std::uint32_t t1 = S[l1];
                const std::uint32_t tf1 = 4 * t1 + i1;
                ++SF[lm[l0]];
                if(lm[l0] == lm[l1]) tet_uf.unite(t0, t1);
                if(TM[t0] != TM[t1]) {
                  ++SF[lm[l1]];
                  if(TM[t0] < TM[t1]) x = {tf0, TM[t0], TM[t1], false};
                  else x = {tf1, TM[t1], TM[t0], false};
                }
              } else {
                std::string who;
                for(std::size_t k = g0; k < g1 && k < g0 + 6; ++k) who += " " + std::to_string(S[local_of(fl[k])]);
                out.fail(int(Check_3::face), "triangle [" + std::to_string(fv[0]) + " " + std::to_string(fv[1]) + " " + std::to_string(fv[2]) + "] at " + pt(fv[0]) + " is in " + std::to_string(cnt) + " tets:" + who);
                seen.clear();
                for(std::size_t k = g0; k < g1; ++k) {
                  const std::uint32_t m = lm[local_of(fl[k])];
                  if(std::find(seen.begin(), seen.end(), m) == seen.end()) { seen.push_back(m); ++SF[m]; }
                }
              }
              if(x.side_a != NONE) {
                const auto range = find_given(fv);
                if(range.first == range.second)
                  out.fail(int(Check_3::interface), "missing interface triangle between " + lab(x.a) + " and " + lab(x.b) + " at face of " + tet_str(x.side_a / 4));
                for(std::size_t g = range.first; g < range.second; ++g) match[g] = x;
              }
            }
            g0 = g1;
          }
          // The materials around the edge v-w (each a vertex of that material's link of v), and
          // for w > v each material's tets around the edge, connected through the faces
          // containing v-w (all paired by now: they are met in the runs of w and of smaller x).
          touched.clear();
          for(std::size_t e = r0; e < r1; ++e) {
            const std::uint32_t l = local_of(ek[e]);
            if(e > r0 && local_of(ek[e - 1]) == l) continue;
            if(gcnt[lmr[l]]++ == 0) touched.push_back(lmr[l]);
            edg[l] = l;
          }
          if(w > v) {
            for(std::size_t e = r0; e < r1; ++e) {
              const std::uint32_t l = local_of(ek[e]);
              if(e > r0 && local_of(ek[e - 1]) == l) continue;
              for(int i = 0; i < 4; ++i) {
                if(lt[l][i] == v || lt[l][i] == w) continue;
                const std::uint32_t o = nbl[4 * l + std::uint32_t(i)];
                if(o == NONE || lm[o] != lm[l]) continue;
                const std::uint32_t a = find(edg, l), b = find(edg, o);
                if(a != b) edg[a] = b;
              }
            }
            for(std::size_t e = r0; e < r1; ++e) {
              const std::uint32_t l = local_of(ek[e]);
              if(e > r0 && local_of(ek[e - 1]) == l) continue;
              if(find(edg, l) == l) ++groots[lmr[l]];
            }
          }
          std::sort(touched.begin(), touched.end());
          for(std::uint32_t r : touched) {
            ++acc[r].v;
            if(w > v) {
              const std::uint32_t m = mats[r];
              ++SE[m];
              if(groots[r] != 1) {
                ++bad_edges[c];
                if(out.wants(int(Check_3::manifold_edge))) {
                  std::ostringstream o;
                  o << "edge " << v << "-" << w << " " << pt(v) << " " << pt(w) << ": the " << gcnt[r]
                    << " tets of material " << lab(m < L ? labels[m] : 0) << " around it form " << groots[r]
                    << " face-connected groups";
                  out.fail(int(Check_3::manifold_edge), o.str());
                } else out.count(int(Check_3::manifold_edge));
              }
            }
            gcnt[r] = 0;
            groots[r] = 0;
          }
          r0 = r1;
        }
        // Duplicates among the tets whose smallest vertex is v.
        keys.clear();
        for(std::uint32_t l = 0; l < ns; ++l) {
          if(wmin[l] < v) continue; // v is not the smallest vertex
          std::array<std::uint32_t, 4> s4 = lt[l];
          std::sort(s4.begin(), s4.end());
          if(s4[0] == v && (l == 0 || S[l] != S[l - 1])) keys.push_back({s4[0], s4[1], s4[2], s4[3], S[l]});
        }
        std::sort(keys.begin(), keys.end());
        for(std::size_t i = 1; i < keys.size(); ++i)
          if(std::equal(keys[i].begin(), keys[i].begin() + 4, keys[i - 1].begin()))
            out.fail(int(Check_3::duplicate), tet_str(keys[i][4]) + " has the vertices of tet " + std::to_string(keys[i - 1][4]));

        // Per material, the link of v: vertices (the edges above), edges = faces at v (each
        // counted twice when shared within the material), triangles = tets; and its fans.
        for(std::uint32_t l = 0; l < ns; ++l) {
          Material_link& a = acc[lmr[l]];
          ++a.f;
          if(find(fan, l) == l) ++a.roots;
          for(int i = 0; i < 4; ++i) {
            if(lt[l][i] == v) continue;
            const std::uint32_t o = nbl[4 * l + std::uint32_t(i)];
            const bool shared = o != NONE && lm[o] == lm[l];
            a.e2 += shared ? 1 : 2;
            if(!shared) a.boundary = true;
          }
        }
        bool vertex_bad = false;
        for(std::size_t r = 0; r < nm; ++r) {
          const std::uint32_t m = mats[r];
          const Material_link& a = acc[r];
          ++SV[m];
          const std::int64_t chi = a.v - a.e2 / 2 + a.f;
          if(a.roots != 1 || chi != (a.boundary ? 1 : 2)) {
            vertex_bad = true;
            if(out.wants(int(Check_3::manifold_vertex))) {
              std::ostringstream o;
              o << "vertex " << v << " " << pt(v) << ": the " << a.f << " tets of material "
                << lab(m < L ? labels[m] : 0) << " around it ";
              if(a.roots != 1) o << "form " << a.roots << " face-connected fans";
              else o << "have a link of Euler characteristic " << chi << " (" << (a.boundary ? "not a disk" : "not a sphere") << ")";
              out.fail(int(Check_3::manifold_vertex), o.str());
            } else out.count(int(Check_3::manifold_vertex));
          }
        }
        if(vertex_bad) ++bad_vertices[c];
      }
      progress.reach(0.18 + 0.49 * double(++chunks_done) / double(nvch));
    }, [&](std::size_t c) {
      merge(parts[c]);
      R.non_manifold_vertices += bad_vertices[c];
      R.non_manifold_edges += bad_edges[c];
    });
    const std::vector<std::int64_t> s = sums.total();
    for(std::size_t m = 0; m <= L; ++m) {
      Vm[m] = s[m];
      Em[m] = s[(L + 1) + m];
      Fm[m] = s[2 * (L + 1) + m];
    }
  }

  stage("faces_and_manifold", 0.67);
  // ---- 4. Components per material: roots of the union of same-material face neighbours.
  std::vector<std::int64_t> comps(L + 1, 0);
  for(std::size_t t = 0; t < NT; ++t)
    if(tet_uf.is_root(std::uint32_t(t))) ++comps[tmat[t]];
  const bool reference = (cell == 1);
  internal::Reference_topology_3 ref;
  if(reference) {
    ref = internal::reference_topology_3(n, labels, dense);
    stage("reference", 0.7);
    R.reference_computed = true;
    if(np.adaptive_) R.notes.push_back("adaptive mesh: locality radius is one cell plus each element's extent");
  } else {
    R.notes.push_back("cell_size " + std::to_string(cell) + " != 1: reference topology, lost grains and exact grid points not checked");
  }

  // ---- 5. Lost grains: every 6-connected component of a meshed label must be overlapped by a
  // tetrahedron of its material. Overlap is decided without knowing the mesher: a grain is found
  // when a tet of its material has its centroid in one of the grain's voxels (nearest grid
  // point), or when one of the grain's voxel centres lies in a closed tet of its material (exact
  // orientation tests; a vertex exactly at a grid point is the cheap case of it). Sound for any
  // mesh: each rule exhibits a point of the grain's voxels covered by its material.
  std::vector<std::size_t> grains(L, 0), lost(L, 0);
  if(reference) {
    Union_find gu(N);
    const std::size_t st[3] = {1, n[0], n[0] * n[1]};
    for(std::size_t k = 0, g = 0; k < n[2]; ++k)
      for(std::size_t j = 0; j < n[1]; ++j)
        for(std::size_t i = 0; i < n[0]; ++i, ++g) {
          if(i + 1 < n[0] && dense[g] == dense[g + st[0]]) gu.unite(std::uint32_t(g), std::uint32_t(g + st[0]));
          if(j + 1 < n[1] && dense[g] == dense[g + st[1]]) gu.unite(std::uint32_t(g), std::uint32_t(g + st[1]));
          if(k + 1 < n[2] && dense[g] == dense[g + st[2]]) gu.unite(std::uint32_t(g), std::uint32_t(g + st[2]));
        }
    auto grid_point = [&](std::size_t g) {
      const std::size_t i = g % n[0], j = (g / n[0]) % n[1], k = g / (n[0] * n[1]);
      return Point_3(org[0] + double(i) * sp[0], org[1] + double(j) * sp[1], org[2] + double(k) * sp[2]);
    };
    auto grain_str = [&](std::size_t g) {
      const std::size_t i = g % n[0], j = (g / n[0]) % n[1], k = g / (n[0] * n[1]);
      std::ostringstream o;
      o << std::setprecision(12) << "grain of label " << labels[dense[g]] << " containing grid point (" << i << "," << j
        << "," << k << ") at (" << org[0] + double(i) * sp[0] << ", " << org[1] + double(j) * sp[1] << ", "
        << org[2] + double(k) * sp[2] << ")";
      return o.str();
    };
    // Grid point of each mesh vertex, if it is exactly one.
    std::vector<std::uint32_t> grid_of(P.size(), NONE);
    for(std::size_t v = 0; v < P.size(); ++v) {
      std::size_t idx[3];
      bool exact = true;
      for(int d = 0; d < 3 && exact; ++d) {
        const double g = std::round((P[v][d] - org[d]) / sp[d]);
        if(!(g >= 0 && g < double(n[d])) || org[d] + g * sp[d] != P[v][d]) exact = false;
        else idx[d] = std::size_t(g);
      }
      if(exact) grid_of[v] = std::uint32_t(idx[0] + n[0] * (idx[1] + n[1] * idx[2]));
    }
    // at_grid_point: the lattice rule (a vertex exactly at a grid point of the grain); found: overlap.
    std::vector<char> at_grid_point(lattice ? N : 0, 0), found(N, 0);
    for(std::size_t t = 0; t < NT; ++t) {
      for(int i = 0; i < 4; ++i) {
        const std::uint32_t g = grid_of[T[t][i]];
        if(g != NONE && dense[g] == tmat[t]) {
          const std::uint32_t r = gu.find(g);
          found[r] = 1;
          if(lattice) at_grid_point[r] = 1;
        }
      }
      long idx[3];
      bool in = true;
      for(int d = 0; d < 3 && in; ++d) {
        const double c = (P[T[t][0]][d] + P[T[t][1]][d] + P[T[t][2]][d] + P[T[t][3]][d]) / 4;
        const double g = std::round((c - org[d]) / sp[d]);
        in = g >= 0 && g < double(n[d]);
        idx[d] = long(g);
      }
      if(in) {
        const std::size_t g = std::size_t(idx[0]) + n[0] * (std::size_t(idx[1]) + n[1] * std::size_t(idx[2]));
        if(dense[g] == tmat[t]) found[gu.find(std::uint32_t(g))] = 1;
      }
    }
    // Grains still unfound: locate their voxel centres in the tets of their material.
    std::vector<char> query;
    bool any_query = false;
    for(std::size_t g = 0; g < N; ++g) {
      if(!meshed_label(labels[dense[g]]) || found[gu.find(std::uint32_t(g))]) continue;
      if(query.empty()) query.assign(N, 0);
      query[g] = 1;
      any_query = true;
    }
    if(any_query) {
      for(std::size_t t = 0; t < NT; ++t) {
        long lo[3], hi[3];
        bool empty = false;
        for(int d = 0; d < 3; ++d) {
          double mn = std::numeric_limits<double>::infinity(), mx = -mn;
          for(int i = 0; i < 4; ++i) {
            const double g = (P[T[t][i]][d] - org[d]) / sp[d];
            mn = std::min(mn, g);
            mx = std::max(mx, g);
          }
          lo[d] = std::max<long>(0, long(std::floor(mn - 1e-7)));
          hi[d] = std::min<long>(long(n[d]) - 1, long(std::ceil(mx + 1e-7)));
          if(lo[d] > hi[d]) empty = true;
        }
        if(empty) continue;
        const Point_3 &a = P[T[t][0]], &b = P[T[t][1]], &c = P[T[t][2]], &d = P[T[t][3]];
        for(long k = lo[2]; k <= hi[2]; ++k)
          for(long j = lo[1]; j <= hi[1]; ++j)
            for(long i = lo[0]; i <= hi[0]; ++i) {
              const std::size_t g = std::size_t(i) + n[0] * (std::size_t(j) + n[1] * std::size_t(k));
              if(!query[g] || dense[g] != tmat[t]) continue;
              const std::uint32_t r = gu.find(std::uint32_t(g));
              if(found[r]) continue;
              const Point_3 p = grid_point(g);
              if(CGAL::orientation(p, b, c, d) != CGAL::NEGATIVE && CGAL::orientation(a, p, c, d) != CGAL::NEGATIVE &&
                 CGAL::orientation(a, b, p, d) != CGAL::NEGATIVE && CGAL::orientation(a, b, c, p) != CGAL::NEGATIVE)
                found[r] = 1;
            }
      }
    }
    for(std::size_t g = 0; g < N; ++g) {
      if(!gu.is_root(std::uint32_t(g))) continue;
      ++grains[dense[g]];
      if(!meshed_label(labels[dense[g]])) continue;
      if(lattice && !at_grid_point[g])
        R.fail(Check_3::grid_point_grain, grain_str(g) + " has no tet of its material with a vertex at one of its grid points");
      if(found[g]) continue;
      ++lost[dense[g]];
      ++R.lost_grains;
      R.fail(Check_3::lost_grain, grain_str(g) + " is overlapped by no tet of its material (no voxel centre in one, no centroid in its voxels)");
    }
  }

  // Per material figures and the topology comparison.
  for(std::size_t li = 0; li < L; ++li) {
    if(!meshed_label(labels[li])) continue;
    Material_report_3 m;
    m.label = labels[li];
    m.tetrahedra = std::size_t(Tm[li]);
    m.components = comps[li];
    m.euler = Vm[li] - Em[li] + Fm[li] - Tm[li];
    m.grains = grains[li];
    m.lost_grains = lost[li];
    if(reference) {
      m.has_reference = true;
      m.reference_components = ref.components[li];
      m.reference_euler = ref.euler(li);
      if(m.components != m.reference_components || m.euler != m.reference_euler) {
        std::ostringstream o;
        o << "material " << m.label << ": mesh has " << m.components << " components and Euler characteristic "
          << m.euler << ", the reference " << m.reference_components << " and " << m.reference_euler;
        R.fail(Check_3::topology, o.str());
      }
    }
    if(m.tetrahedra == 0) {
      R.lost_labels.push_back(m.label);
      if(!reference) R.fail(Check_3::lost_grain, "label " + std::to_string(m.label) + " has no tetrahedron");
    }
    R.materials.push_back(m);
  }

  stage("grains", 0.78);
  // ---- 7. Locality of the tetrahedra.
  if(reference && lattice) {
    std::vector<Chunk> parts(tet_chunks);
    internal::for_chunks(NT, tet_chunk, par, [&](std::size_t b, std::size_t e, std::size_t c) {
      for(std::size_t t = b; t < e; ++t)
        if(tmat[t] < L && !near_label(T[t].data(), 4, tmat[t]))
          parts[c].fail(int(Check_3::locality), tet_str(t) + " is more than a cell away from every grid point of its material");
    }, [&](std::size_t c) { merge(parts[c]); });
  }

  stage("locality", 0.81);
  // ---- 6. Interface triangles: exactly the faces between sides, the right pair (and, lattice,
  // the right orientation). The faces were matched to the given triangles in the face pass.
  {
    auto tri_str = [&](std::uint32_t f) {
      std::ostringstream o;
      o << "interface triangle " << f << " [" << F[f][0] << " " << F[f][1] << " " << F[f][2] << "] pair ("
        << lab(FM[f][0]) << "," << lab(FM[f][1]) << ") at " << pt(F[f][0]) << " " << pt(F[f][1]) << " " << pt(F[f][2]);
      return o.str();
    };
    // Neutral: a triangle is consistent with the tets on either side when its pair, in either
    // order, names their materials (an unmeshed side: 0 or outside_label), whatever its vertex
    // order; a face may be given twice, once in each orientation (one copy per side). Lattice:
    // the package's convention, once each, (a<b), 0 or outside_label by the box, normal a -> b.
    auto unmeshed = [&](std::uint32_t l) { return l == outside_label || (l == 0 && !background); };
    auto pair_ok = [&](std::uint32_t f, const Expected& x) {
      if(lattice) return FM[f][0] == x.a && FM[f][1] == x.b;
      for(int s = 0; s < 2; ++s) {
        const std::uint32_t p = FM[f][s], q = FM[f][1 - s];
        if(p != x.a) continue;
        if(x.single ? unmeshed(q) : q == x.b) return true;
      }
      return false;
    };
    auto same_orientation = [&](std::uint32_t f, std::uint32_t g) {
      // Cyclic rotations of one vertex order are the same orientation.
      for(int r = 0; r < 3; ++r)
        if(F[g][r] == F[f][0]) return F[g][(r + 1) % 3] == F[f][1];
      return false;
    };
    std::vector<char> second_copy(F.size(), 0);
    for(std::size_t g = 0; g < given.size(); ++g) {
      const std::uint32_t f = given[g].id;
      const std::uint32_t* v = given[g].v;
      if(v[0] == v[1] || v[1] == v[2]) { R.fail(Check_3::interface, tri_str(f) + " is degenerate"); continue; }
      const Expected& x = match[g];
      if(g > 0 && !less3(given[g - 1].v, v)) {
        const std::uint32_t f0 = given[g - 1].id;
        const bool first_repeat = g < 2 || less3(given[g - 2].v, v);
        second_copy[f] = 1;
        if(lattice || !first_repeat || same_orientation(f, f0))
          R.fail(Check_3::interface, tri_str(f) + " duplicates triangle " + std::to_string(f0)
                 + (lattice || !first_repeat ? "" : " in the same orientation"));
        else if(x.side_a != NONE && !pair_ok(f, x)) // (when no face, that is reported with the first copy)
          R.fail(Check_3::interface, tri_str(f) + " should name the materials " + lab(x.a) + " and " + lab(x.b));
        continue;
      }
      if(x.side_a != NONE) {
        if(!pair_ok(f, x)) {
          if(lattice) R.fail(Check_3::interface, tri_str(f) + " should have the pair (" + lab(x.a) + "," + lab(x.b) + ")");
          else R.fail(Check_3::interface, tri_str(f) + " should name the materials " + lab(x.a) + " and " + lab(x.b) + " of the tets on either side");
          continue;
        }
        if(!lattice) continue;
        const std::uint32_t t = x.side_a / 4;
        const std::uint32_t apex = T[t][x.side_a % 4];
        if(CGAL::orientation(P[F[f][0]], P[F[f][1]], P[F[f][2]], P[apex]) != CGAL::NEGATIVE)
          R.fail(Check_3::interface, tri_str(f) + " is oriented towards material " + lab(x.a) + " (its normal must point from the first material to the second)");
        // Its sides are where they should be: near grid points of both labels, or on the box.
        const std::size_t ib = x.b == outside_label ? L : index_of(x.b);
        if(reference && x.b != outside_label && !near_label(F[f].data(), 3, ib))
          R.fail(Check_3::locality, tri_str(f) + " is more than a cell away from every grid point of label " + lab(x.b));
        continue;
      }
      // Not an expected face: say why (the tets around its smallest vertex that have it).
      std::uint32_t having = 0, first = NONE;
      for(std::uint32_t s = start[v[0]]; s < start[v[0] + 1]; ++s) {
        const auto& tv = T[star[s]];
        const bool h1 = std::find(tv.begin(), tv.end(), v[1]) != tv.end();
        const bool h2 = std::find(tv.begin(), tv.end(), v[2]) != tv.end();
        if(h1 && h2 && (s == start[v[0]] || star[s] != star[s - 1])) {
          ++having;
          if(first == NONE) first = star[s];
        }
      }
      if(having == 0)
        R.fail(Check_3::interface, tri_str(f) + " is not a face of any tetrahedron");
      else if(having == 1)
        R.fail(Check_3::interface, tri_str(f) + " is on a hole (a face of one tet, off the box)");
      else
        R.fail(Check_3::interface, tri_str(f) + " lies inside material " + lab(TM[first]));
    }
    std::vector<std::uint32_t>().swap(star);
    std::vector<std::uint32_t>().swap(start);

    // Closure: around every edge, each side's interface triangles come in even number (the
    // boundary of a union of tetrahedra is a cycle). Unmeshed sides (background, outside) are
    // bounded by the box too, so on the box their count may be odd.
    // When every face is in at most two tets, none is a hole, and the triangles are exactly the
    // faces between sides with the right pairs (no failure of those checks above), the closure is
    // a theorem, not a check: the triangles naming a material m are the faces met an odd number of
    // times among m's tets, the boundary mod 2 of m's chain of tets, and a boundary has no
    // boundary; those naming an unmeshed side are the boundary of all tets (lattice: with the box
    // faces apart, whose edges lie on the box). The sort of six entries per triangle is then
    // skipped (a tenth of `check`); after any such failure it runs, to say where the holes are.
    auto failed = [&R](Check_3 k) { return R.failure_counts[std::size_t(k)] != 0; };
    if(!failed(Check_3::input) && !failed(Check_3::orientation) && !failed(Check_3::face) &&
       !failed(Check_3::boundary) && !failed(Check_3::interface)) {
      stage("interface", 1.0);
      return R;
    }
    struct Edge_side { std::uint32_t a, b, side, tri; };
    std::vector<Edge_side> es;
    es.reserve(6 * F.size());
    for(std::size_t f = 0; f < F.size(); ++f)
      for(int i = 0; i < 3 && !second_copy[f]; ++i) {
        std::uint32_t a = F[f][i], b = F[f][(i + 1) % 3];
        if(a > b) std::swap(a, b);
        if(a == b) continue;
        // Neutral: 0 (unmeshed) and outside_label are one side, the unmeshed space.
        const std::uint32_t s0 = !lattice && unmeshed(FM[f][0]) ? outside_label : FM[f][0];
        const std::uint32_t s1 = !lattice && unmeshed(FM[f][1]) ? outside_label : FM[f][1];
        es.push_back({a, b, s0, std::uint32_t(f)});
        if(s1 != s0) es.push_back({a, b, s1, std::uint32_t(f)});
      }
    internal::sort_values(es.begin(), es.end(), [](const Edge_side& x, const Edge_side& y) {
      return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : (x.side != y.side ? x.side < y.side : x.tri < y.tri));
    }, par);
    for(std::size_t i = 0; i < es.size();) {
      std::size_t j = i + 1;
      while(j < es.size() && es[j].a == es[i].a && es[j].b == es[i].b && es[j].side == es[i].side) ++j;
      if((j - i) % 2 == 1) {
        const std::uint32_t ends[2] = {es[i].a, es[i].b};
        if(meshed_label(es[i].side) || !on_box_plane(ends, 2)) {
          std::ostringstream o;
          o << "the interface of " << lab(es[i].side) << " is open at edge " << es[i].a << "-" << es[i].b << " "
            << pt(es[i].a) << " " << pt(es[i].b) << " (" << (j - i) << " triangles, first " << es[i].tri << ")";
          R.fail(Check_3::interface_closed, o.str());
        }
      }
      i = j;
    }
  }
  stage("interface", 1.0);
  return R;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
