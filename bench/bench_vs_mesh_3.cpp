// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// This package against CGAL Mesh_3 on the same label image, in one run. Each mesher runs in its
// own forked child (its own peak memory, no allocator state left by the other); both meshes go
// through the same quality function and the same validator. See bench/README.md.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Image_3_oracle.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/to_image_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/make_mesh_3.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/task_arena.h>
#endif

#include "child_process.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
using ldc_bench::Report;

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Labeled_mesh_domain_3<K> Mesh_domain;
#ifdef CGAL_LINKED_WITH_TBB
const bool have_tbb = true;
#else
const bool have_tbb = false;
#endif

// Mesh_3 is built with both tags when TBB is there, so that --sequential compares like with like.
template <class Concurrency>
struct Mesh_3_types
{
  typedef typename CGAL::Mesh_triangulation_3<Mesh_domain, CGAL::Default, Concurrency>::type Tr;
  typedef CGAL::Mesh_complex_3_in_triangulation_3<Tr> C3t3;
  typedef CGAL::Mesh_criteria_3<Tr> Mesh_criteria;
};

typedef std::variant<LDC::Labeled_image_3<std::uint8_t>, LDC::Labeled_image_3<std::uint16_t>,
                     LDC::Labeled_image_3<std::uint32_t>>
  Any_image;

struct Options
{
  std::string image_path;          // empty: Voronoi polycrystal
  std::size_t voronoi_n = 128;
  std::size_t voronoi_grains = 92;
  std::uint64_t seed = 1;
  bool skip_mesh3 = false;
  bool sequential = false;         // both meshers on one thread
  std::size_t mesh3_target_tets = 0;  // 0: our count, capped by mesh3_cap
  std::size_t mesh3_cap = 2000000;
  double mesh3_cell_size = 0;      // voxels; 0: calibrate
  std::size_t ldc_cell_size = 1;
  bool ldc_uniform = false;        // our side on one cell per voxel instead of the adaptive default
  bool memory_scaling = false;
  bool verbose = false;
};

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::size_t threads_available(const Options& opt)
{
  if(opt.sequential) return 1;
#ifdef CGAL_LINKED_WITH_TBB
  return std::size_t(tbb::this_task_arena::max_concurrency());
#else
  return 1;
#endif
}

std::string input_name(const Options& opt)
{
  if(!opt.image_path.empty()) return opt.image_path;
  std::ostringstream s;
  s << "Voronoi polycrystal " << opt.voronoi_n << "^3, " << opt.voronoi_grains << " grains, seed "
    << opt.seed;
  return s.str();
}

Any_image load_input(const Options& opt)
{
  if(opt.image_path.empty())
    return LDC::voronoi_polycrystal_3({opt.voronoi_n, opt.voronoi_n, opt.voronoi_n},
                                      opt.voronoi_grains, opt.seed);
  return std::visit([](auto&& im) -> Any_image { return Any_image(std::move(im)); },
                    LDC::IO::read_label_image(opt.image_path));
}

template <class Label>
std::size_t count_labels(const LDC::Labeled_image_3<Label>& image, bool& has_zero)
{
  std::vector<char> seen;
  std::size_t n = 0;
  has_zero = false;
  for(Label l : image.data()) {
    if(l == 0) { has_zero = true; continue; }
    if(seen.size() <= l) seen.resize(std::size_t(l) + 1, 0);
    if(!seen[l]) { seen[l] = 1; ++n; }
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Figures common to both sides.

// The package's own quality function, applied to both meshes.
void put_quality(Report& r, const LDC::Tetrahedral_mesh_3& mesh)
{
  LDC::Mesh_statistics_3 q;
  LDC::compute_mesh_quality_3(mesh, q);
  r.put("q.min_dihedral", q.min_dihedral.min);
  r.put("q.max_dihedral", q.max_dihedral.max);
  r.put("q.mean_min_dihedral", q.min_dihedral.mean);
  r.put("q.edge_ratio", q.edge_ratio.max);
  r.put("q.joe_liu", q.joe_liu.min);
  r.put("q.mean_joe_liu", q.joe_liu.mean);
  r.put("q.min_volume", q.volume.min);
  // First bin of the [0, 90] histogram in 10-degree bins: the slivers.
  r.put("q.below_10deg", q.min_dihedral.histogram.empty() ? 0 : q.min_dihedral.histogram[0]);
  r.put("q.triangle_aspect", q.triangle_aspect.min);
}

void put_sizes(Report& r, const LDC::Tetrahedral_mesh_3& mesh)
{
  r.put("vertices", mesh.points.size());
  r.put("tets", mesh.tetrahedra.size());
  r.put("triangles", mesh.interface_triangles.size());
  std::set<std::uint32_t> mats(mesh.tetrahedron_materials.begin(), mesh.tetrahedron_materials.end());
  r.put("materials", mats.size());
}

// Kinds that only the lattice set fails (they say nothing of a Mesh_3 mesh: its vertices are no
// grid points and its tets span several voxels). Mesh_3 is judged by the validator's default,
// mesher-neutral set; ours by the lattice set, a superset of it.
bool is_lattice_check(LDC::Check_3 c)
{
  return c == LDC::Check_3::locality || c == LDC::Check_3::grid_point_grain;
}

template <class Oracle>
void put_validation(Report& r, const LDC::Tetrahedral_mesh_3& mesh, const Oracle& oracle,
                    bool mesh_background, bool lattice)
{
  const double t0 = now();
  const auto v = LDC::validate_tetrahedral_mesh_3(mesh, oracle,
                                                  LDC::parameters::mesh_background(mesh_background).lattice_checks(lattice));
  r.put("time.validation", now() - t0);
  const std::string verdict = v.ok() ? "VALID" : "INVALID (" + std::to_string(v.number_of_failures()) + ")";
  r.put("v.verdict", lattice ? verdict : std::string("not run"));
  std::size_t wrong = 0;
  for(const LDC::Material_report_3& m : v.materials) {
    if(m.has_reference && (m.components != m.reference_components || m.euler != m.reference_euler)) ++wrong;
    // "components euler ref_components ref_euler"; no reference: the mesh's own figures.
    r.put("topo." + std::to_string(m.label),
          std::to_string(m.components) + " " + std::to_string(m.euler) + " "
            + std::to_string(m.has_reference ? m.reference_components : m.components) + " "
            + std::to_string(m.has_reference ? m.reference_euler : m.euler));
  }
  r.put("v.wrong_topology", wrong);
  r.put("v.nonmanifold_vertices", v.non_manifold_vertices);
  r.put("v.nonmanifold_edges", v.non_manifold_edges);
  r.put("v.lost_labels", v.lost_labels.size());
  r.put("v.lost_grains", v.lost_grains);
  r.put("v.volume_fraction", v.box_volume > 0 ? v.mesh_volume / v.box_volume : 0.0);
  std::size_t core = 0;
  for(std::size_t c = 0; c < std::size_t(LDC::Check_3::number_of_checks); ++c) {
    if(!v.failure_counts[c]) continue;
    r.put(std::string("check.") + LDC::check_name(LDC::Check_3(c)), v.failure_counts[c]);
    if(!is_lattice_check(LDC::Check_3(c))) core += v.failure_counts[c];
  }
  // The lattice set's verdict implies the neutral one when valid; otherwise only the neutral run says.
  if(!lattice) r.put("v.verdict_core", verdict);
  else r.put("v.verdict_core", v.ok() ? std::string("VALID") : (core == 0 ? std::string("VALID (lattice failures only)") : std::string("see lattice verdict")));
  for(std::size_t i = 0; i < v.failures.size() && i < 3; ++i) r.put("failure." + std::to_string(i), v.failures[i]);
  for(std::size_t i = 0; i < v.notes.size() && i < 3; ++i) r.put("note." + std::to_string(i), v.notes[i]);
}

// ---------------------------------------------------------------------------------------------
// Our side.

template <class Label>
void run_ours(Report& r, LDC::Labeled_image_3<Label>& image, const Options& opt)
{
  r.put("input_kb", ldc_bench::proc_status_kb("VmRSS"));
  LDC::Mesh_statistics_3 stats;
  const double t0 = now();
  LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(
    image, LDC::parameters::statistics(&stats).parallel(!opt.sequential).cell_size(opt.ldc_cell_size)
               .adaptive(!opt.ldc_uniform));
  const double t1 = now();
  r.put("peak_kb", ldc_bench::proc_status_kb("VmHWM"));
  // The mesher's "statistics" stage computes quality figures for us: not meshing time.
  double meshing = 0;
  for(const auto& st : stats.stage_seconds) {
    r.put("stage." + st.first, st.second);
    if(st.first != "statistics") meshing += st.second;
  }
  r.put("time.total", meshing);
  r.put("time.wall_with_statistics", t1 - t0);
  r.put("extraction_tets_per_second", stats.extraction_tets_per_second);
  r.put("split_cells", stats.split_cells);
  r.put("minimizers_reset", stats.minimizers_reset);
  put_sizes(r, mesh);
  put_quality(r, mesh);
  put_validation(r, mesh, image, false, true);
}

// ---------------------------------------------------------------------------------------------
// CGAL Mesh_3 side.

struct Mesh_3_sizing
{
  double cell_size;      // world units
  double facet_distance; // world units
};

// Both the facet and the cell sizes follow one length, so that a single number steers the tet
// count and a calibration on it extrapolates.
template <class Mesh_criteria>
Mesh_criteria mesh_3_criteria(const Mesh_3_sizing& s)
{
  namespace p = CGAL::parameters;
  return Mesh_criteria(p::facet_angle = 30, p::facet_size = s.cell_size,
                       p::facet_distance = s.facet_distance, p::cell_radius_edge_ratio = 3,
                       p::cell_size = s.cell_size);
}

Mesh_3_sizing mesh_3_sizing(double cell_voxels, double min_spacing)
{
  return Mesh_3_sizing{cell_voxels * min_spacing, 0.25 * cell_voxels * min_spacing};
}

// Points, positively oriented tets with their subdomain index, and the facets of the complex as
// interface triangles, oriented from the lower material to the higher one.
template <class C3t3>
LDC::Tetrahedral_mesh_3 c3t3_to_mesh(const C3t3& c3t3, bool image_has_zero)
{
  typedef typename C3t3::Triangulation Tr;
  typedef typename Tr::Vertex_handle Vh;
  typedef typename Tr::Cell_handle Ch;
  const Tr& tr = c3t3.triangulation();
  auto cp = tr.geom_traits().construct_point_3_object();
  LDC::Tetrahedral_mesh_3 m;
  std::unordered_map<Vh, std::uint32_t> index;
  index.reserve(tr.number_of_vertices());
  auto id = [&](Vh v) {
    auto it = index.find(v);
    if(it != index.end()) return it->second;
    const std::uint32_t i = std::uint32_t(m.points.size());
    m.points.push_back(cp(tr.point(v)));
    index.emplace(v, i);
    return i;
  };
  // When the image has no background, all of Mesh_3's outside is the image box: name it so.
  auto material = [&](Ch c) -> std::uint32_t {
    if(c3t3.is_in_complex(c)) return std::uint32_t(c3t3.subdomain_index(c));
    return image_has_zero ? 0u : LDC::outside_label;
  };
  m.tetrahedra.reserve(c3t3.number_of_cells_in_complex());
  m.tetrahedron_materials.reserve(c3t3.number_of_cells_in_complex());
  for(auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<std::uint32_t, 4> t{id(c->vertex(0)), id(c->vertex(1)), id(c->vertex(2)), id(c->vertex(3))};
    if(CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) == CGAL::NEGATIVE)
      std::swap(t[2], t[3]);
    m.tetrahedra.push_back(t);
    m.tetrahedron_materials.push_back(std::uint32_t(c3t3.subdomain_index(c)));
  }
  for(auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    Ch c = f->first;
    int i = f->second;
    if(!c3t3.is_in_complex(c)) {
      const Ch n = c->neighbor(i);
      i = n->index(c);
      c = n;
    }
    const std::uint32_t mc = material(c), mn = material(c->neighbor(i));
    if(mc == mn) continue; // not an interface (cannot happen with a labeled domain)
    std::array<std::uint32_t, 3> t{id(c->vertex((i + 1) & 3)), id(c->vertex((i + 2) & 3)),
                                   id(c->vertex((i + 3) & 3))};
    // The normal must point from the lower material to the higher; c's own vertex i is on the
    // side of material mc.
    const auto o = CGAL::orientation(m.points[t[0]], m.points[t[1]], m.points[t[2]], cp(tr.point(c->vertex(i))));
    const bool c_is_low = mc < mn;
    if((c_is_low && o == CGAL::POSITIVE) || (!c_is_low && o == CGAL::NEGATIVE)) std::swap(t[1], t[2]);
    m.interface_triangles.push_back(t);
    m.triangle_materials.push_back({std::min(mc, mn), std::max(mc, mn)});
  }
  return m;
}

template <class Concurrency, class Label>
void run_mesh_3(Report& r, LDC::Labeled_image_3<Label>& labeled, const Options& opt,
                double cell_voxels, bool measure_only)
{
  bool has_zero = false;
  count_labels(labeled, has_zero);
  const auto& sp = labeled.spacing();
  const double min_spacing = std::min({sp[0], sp[1], sp[2]});
  double t = now();
  const CGAL::Image_3 image = LDC::to_image_3(labeled);
  r.put("time.to_image_3", now() - t);
  // The validator reads the Image_3 through the adaptor, so the copy is not needed beside it.
  labeled = LDC::Labeled_image_3<Label>();
  r.put("input_kb", ldc_bench::proc_status_kb("VmRSS"));

  CGAL::Random rng(opt.seed);
  const double t0 = now();
  Mesh_domain domain = Mesh_domain::create_labeled_image_mesh_domain(
    image, CGAL::parameters::p_rng = &rng);
  const double t1 = now();
  typedef Mesh_3_types<Concurrency> T;
  typedef typename T::C3t3 C3t3;
  const auto criteria = mesh_3_criteria<typename T::Mesh_criteria>(mesh_3_sizing(cell_voxels, min_spacing));
  // Optimisers off: the comparison is of tet generation, and ours has no optimiser either.
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, CGAL::parameters::no_perturb(),
                                      CGAL::parameters::no_exude());
  const double t2 = now();
  r.put("peak_kb", ldc_bench::proc_status_kb("VmHWM"));
  r.put("stage.domain_creation", t1 - t0);
  r.put("stage.make_mesh_3_refinement", t2 - t1);
  r.put("time.total", t2 - t0);
  r.put("tets", c3t3.number_of_cells_in_complex());
  r.put("mesh3.cell_size_voxels", cell_voxels);
  if(measure_only) return;

  t = now();
  const LDC::Tetrahedral_mesh_3 mesh = c3t3_to_mesh(c3t3, has_zero);
  r.put("time.conversion", now() - t);
  put_sizes(r, mesh);
  put_quality(r, mesh);
  put_validation(r, mesh, LDC::Image_3_oracle<Label>(image), false, false);
}

// Mesh_3's tet count as a function of its size s is close to a power law N = a s^-p, with p
// between 2 (surface-dominated) and 3 (volume-dominated). Two cheap runs at coarse sizes fit a
// and p; the size for the target is then read off the fit.
template <class Concurrency>
double calibrate_mesh_3(const Options& opt, std::size_t target, double voxels, Report& log)
{
  // Volume-dominated first guess: a Mesh_3 tet with circumradius bound s has about s^3/4.
  double s_guess = std::cbrt(4.0 * voxels / double(target));
  const double s1 = 2.0 * s_guess, s2 = 1.4 * s_guess;
  double ts = now();
  auto measure = [&](double s) {
    Report c = ldc_bench::run_in_child([&](Report& rr) {
      Any_image input = load_input(opt);
      std::visit([&](auto& im) { run_mesh_3<Concurrency>(rr, im, opt, s, true); }, input);
    });
    if(c.has("error")) throw std::runtime_error("Mesh_3 calibration: " + c.str("error"));
    return c.num("tets");
  };
  const double n1 = measure(s1), n2 = measure(s2);
  double p = std::log(n2 / n1) / std::log(s1 / s2);
  p = std::max(1.5, std::min(3.5, p));
  const double s = s2 * std::pow(n2 / double(target), 1.0 / p);
  log.put("calibration", "sizes " + std::to_string(s1) + " -> " + std::to_string(std::size_t(n1))
                           + " tets, " + std::to_string(s2) + " -> " + std::to_string(std::size_t(n2))
                           + " tets, exponent " + std::to_string(p) + ", " + std::to_string(now() - ts)
                           + " s");
  return s;
}

// ---------------------------------------------------------------------------------------------
// Printing.

std::string fmt(double v, int prec = 3)
{
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
std::string fmt_g(double v)
{
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
std::string fmt_int(double v)
{
  char b[64];
  std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}

void row(const std::string& name, const std::string& a, const std::string& b)
{
  std::printf("  %-34s %20s %20s\n", name.c_str(), a.c_str(), b.c_str());
}

std::vector<std::string> stage_keys(const Report& r)
{
  std::vector<std::string> s;
  for(const auto& k : r.keys())
    if(k.compare(0, 6, "stage.") == 0) s.push_back(k);
  return s;
}

void print_comparison(const Options& opt, const Report& ours, const Report& m3)
{
  const bool have3 = !opt.skip_mesh3 && !m3.has("error");
  auto get = [&](const Report& r, const std::string& k, int kind) -> std::string {
    if(&r == &m3 && !have3) return "-";
    if(!r.has(k)) return "-";
    switch(kind) {
    case 0: return fmt_int(r.num(k));
    case 1: return fmt(r.num(k), 3);
    case 2: return fmt_g(r.num(k));
    case 3: return fmt(r.num(k) / 1024.0, 1);
    default: return r.str(k);
    }
  };
  std::printf("\n== Side by side ==\n");
  row("", "this package", "CGAL Mesh_3");
  std::printf("  time per stage [s]\n");
  for(const auto& k : stage_keys(ours))
    row("    ours: " + k.substr(6) + (k == "stage.statistics" ? " (not counted)" : ""), get(ours, k, 1), "");
  if(have3)
    for(const auto& k : stage_keys(m3)) row("    Mesh_3: " + k.substr(6), "", get(m3, k, 1));
  row("total meshing time [s]", get(ours, "time.total", 1), get(m3, "time.total", 1));
  row("  (not counted) to Image_3 [s]", "", get(m3, "time.to_image_3", 1));
  row("  (not counted) C3t3 -> mesh [s]", "", get(m3, "time.conversion", 1));
  row("peak memory (VmHWM) [MB]", get(ours, "peak_kb", 3), get(m3, "peak_kb", 3));
  row("  of which input before meshing [MB]", get(ours, "input_kb", 3), get(m3, "input_kb", 3));
  row("vertices", get(ours, "vertices", 0), get(m3, "vertices", 0));
  row("tetrahedra", get(ours, "tets", 0), get(m3, "tets", 0));
  row("interface triangles", get(ours, "triangles", 0), get(m3, "triangles", 0));
  row("materials meshed", get(ours, "materials", 0), get(m3, "materials", 0));
  std::printf("  quality (compute_mesh_quality_3 on both meshes)\n");
  row("    min dihedral angle [deg]", get(ours, "q.min_dihedral", 2), get(m3, "q.min_dihedral", 2));
  row("    max dihedral angle [deg]", get(ours, "q.max_dihedral", 2), get(m3, "q.max_dihedral", 2));
  row("    mean of min dihedral [deg]", get(ours, "q.mean_min_dihedral", 2), get(m3, "q.mean_min_dihedral", 2));
  row("    tets with min dihedral < 10 deg", get(ours, "q.below_10deg", 0), get(m3, "q.below_10deg", 0));
  row("    worst edge ratio (max/min)", get(ours, "q.edge_ratio", 2), get(m3, "q.edge_ratio", 2));
  row("    worst Joe-Liu (1 = regular)", get(ours, "q.joe_liu", 2), get(m3, "q.joe_liu", 2));
  row("    mean Joe-Liu", get(ours, "q.mean_joe_liu", 2), get(m3, "q.mean_joe_liu", 2));
  row("    min volume [world units^3]", get(ours, "q.min_volume", 2), get(m3, "q.min_volume", 2));
  row("    worst triangle aspect (2r/R)", get(ours, "q.triangle_aspect", 2), get(m3, "q.triangle_aspect", 2));
  std::printf("  validator\n");
  row("    verdict, lattice checks (ours only)", get(ours, "v.verdict", 4), get(m3, "v.verdict", 4));
  row("    verdict, mesher-neutral checks", get(ours, "v.verdict_core", 4), get(m3, "v.verdict_core", 4));
  row("    materials with wrong topology", get(ours, "v.wrong_topology", 0), get(m3, "v.wrong_topology", 0));
  row("    non-manifold vertices", get(ours, "v.nonmanifold_vertices", 0), get(m3, "v.nonmanifold_vertices", 0));
  row("    non-manifold edges", get(ours, "v.nonmanifold_edges", 0), get(m3, "v.nonmanifold_edges", 0));
  row("    lost labels", get(ours, "v.lost_labels", 0), get(m3, "v.lost_labels", 0));
  row("    lost grains (6-connected)", get(ours, "v.lost_grains", 0), get(m3, "v.lost_grains", 0));
  row("    mesh volume / box volume", get(ours, "v.volume_fraction", 1), get(m3, "v.volume_fraction", 1));
  for(std::size_t c = 0; c < std::size_t(LDC::Check_3::number_of_checks); ++c) {
    const std::string k = std::string("check.") + LDC::check_name(LDC::Check_3(c));
    if(ours.has(k) || m3.has(k))
      row("    failed: " + k.substr(6) + (is_lattice_check(LDC::Check_3(c)) ? " (lattice)" : ""),
          ours.has(k) ? get(ours, k, 0) : "0", m3.has(k) ? get(m3, k, 0) : "0");
  }
  row("    validation time [s]", get(ours, "time.validation", 2), get(m3, "time.validation", 2));

  std::printf("\n== Ratios ==\n");
  const double threads = ours.num("threads", 1);
  if(ours.has("stage.extraction") && ours.num("stage.extraction") > 0)
    std::printf("  ours: tets per second per core in extraction: %.3g (%.0f tets / %.3f s / %.0f cores)\n",
                ours.num("tets") / ours.num("stage.extraction") / threads, ours.num("tets"),
                ours.num("stage.extraction"), threads);
  std::printf("  ours: tets per second overall: %.3g\n", ours.num("tets") / ours.num("time.total"));
  if(have3) {
    const double r_ours = ours.num("tets") / ours.num("time.total");
    const double r_m3 = m3.num("tets") / m3.num("time.total");
    std::printf("  Mesh_3: tets per second overall: %.3g\n", r_m3);
    std::printf("  speed-up in tet generation (tets/s ours / tets/s Mesh_3): %.1fx\n", r_ours / r_m3);
    std::printf("  wall-time ratio (Mesh_3 / ours): %.2fx for %.2fx the tets\n",
                m3.num("time.total") / ours.num("time.total"), m3.num("tets") / ours.num("tets"));
    std::printf("  peak memory per tet: ours %.0f B, Mesh_3 %.0f B\n",
                ours.num("peak_kb") * 1024 / ours.num("tets"), m3.num("peak_kb") * 1024 / m3.num("tets"));
  }
}

void print_failures(const Report& ours, const Report& m3)
{
  for(const Report* r : {&ours, &m3})
    for(const auto& k : r->keys())
      if(k.compare(0, 8, "failure.") == 0 || k.compare(0, 5, "note.") == 0)
        std::printf("  %s %s: %s\n", r == &ours ? "ours" : "Mesh_3", k.c_str(), r->str(k).c_str());
}

void print_topology(const Options& opt, const Report& ours, const Report& m3)
{
  // topo.<label> = "components euler ref_components ref_euler"
  std::map<std::uint64_t, std::pair<std::string, std::string>> rows;
  for(const auto& k : ours.keys())
    if(k.compare(0, 5, "topo.") == 0) rows[std::stoull(k.substr(5))].first = ours.str(k);
  for(const auto& k : m3.keys())
    if(k.compare(0, 5, "topo.") == 0) rows[std::stoull(k.substr(5))].second = m3.str(k);
  if(rows.empty()) return;
  std::printf("\n== Topology per material: components / Euler characteristic (reference from the image) ==\n");
  std::printf("  %8s %10s %14s %14s\n", "material", "reference", "ours", "Mesh_3");
  std::size_t shown = 0, hidden = 0;
  for(const auto& [label, v] : rows) {
    auto parse = [](const std::string& s, long x[4]) {
      x[0] = x[1] = x[2] = x[3] = -999999;
      if(!s.empty()) std::sscanf(s.c_str(), "%ld %ld %ld %ld", &x[0], &x[1], &x[2], &x[3]);
    };
    long a[4], b[4];
    parse(v.first, a);
    parse(v.second, b);
    const bool bad_a = !v.first.empty() && (a[0] != a[2] || a[1] != a[3]);
    const bool bad_b = !v.second.empty() && (b[0] != b[2] || b[1] != b[3]);
    if(!opt.verbose && !bad_a && !bad_b && shown >= 8) { ++hidden; continue; }
    if(!opt.verbose && (bad_a || bad_b) && shown >= 40) { ++hidden; continue; }
    ++shown;
    const long* ref = v.first.empty() ? b : a;
    auto cell = [](bool present, const long x[4], bool bad) {
      if(!present) return std::string("-");
      return std::to_string(x[0]) + " / " + std::to_string(x[1]) + (bad ? " !" : "");
    };
    std::printf("  %8llu %10s %14s %14s\n", (unsigned long long)label,
                (std::to_string(ref[2]) + " / " + std::to_string(ref[3])).c_str(),
                cell(!v.first.empty(), a, bad_a).c_str(), cell(!v.second.empty(), b, bad_b).c_str());
  }
  if(hidden) std::printf("  ... %zu more rows (--verbose prints all; '!' marks a mismatch)\n", hidden);
}

// ---------------------------------------------------------------------------------------------
// --memory-scaling

// Bytes held by the returned mesh's arrays: the part of the peak that is output, not work space.
double mesh_bytes(const LDC::Tetrahedral_mesh_3& m)
{
  return double(m.points.capacity() * sizeof(m.points[0]) + m.tetrahedra.capacity() * sizeof(m.tetrahedra[0])
                + m.tetrahedron_materials.capacity() * sizeof(std::uint32_t)
                + m.interface_triangles.capacity() * sizeof(m.interface_triangles[0])
                + m.triangle_materials.capacity() * sizeof(m.triangle_materials[0]));
}

int memory_scaling(const Options& opt)
{
  const std::size_t n = opt.voronoi_n;
  const std::size_t grains[2] = {10, 10000};
  Report rep[2];
  for(int i = 0; i < 2; ++i) {
    rep[i] = ldc_bench::run_in_child([&](Report& r) {
      LDC::Labeled_image_3<std::uint16_t> image = LDC::voronoi_polycrystal_3({n, n, n}, grains[i], opt.seed);
      r.put("voxels", image.number_of_voxels());
      r.put("input_kb", ldc_bench::proc_status_kb("VmRSS"));
      const double t0 = now();
      LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(
        image, LDC::parameters::parallel(!opt.sequential).cell_size(opt.ldc_cell_size).adaptive(!opt.ldc_uniform));
      r.put("time.total", now() - t0);
      r.put("peak_kb", ldc_bench::proc_status_kb("VmHWM"));
      r.put("tets", mesh.tetrahedra.size());
      r.put("triangles", mesh.interface_triangles.size());
      r.put("output_bytes", mesh_bytes(mesh));
    });
    if(rep[i].has("error")) {
      std::printf("%zu grains: error: %s\n", grains[i], rep[i].str("error").c_str());
      return 1;
    }
  }
  std::printf("== Memory scaling: this package, %zu^3 Voronoi polycrystal, seed %llu, %s ==\n", n,
              (unsigned long long)opt.seed, opt.sequential ? "sequential" : "parallel");
  std::printf("  %7s %8s %11s %10s %9s %9s | %11s %11s %11s | %9s\n", "grains", "time[s]", "tets",
              "triangles", "peak[MB]", "out[MB]", "peak B/vox", "work B/vox", "out B/vox", "peak B/el");
  double per[2], work[2], per_el[2];
  for(int i = 0; i < 2; ++i) {
    const double vox = rep[i].num("voxels");
    const double peak = rep[i].num("peak_kb") * 1024, in = rep[i].num("input_kb") * 1024;
    const double out = rep[i].num("output_bytes");
    const double elements = rep[i].num("tets") + rep[i].num("triangles");
    per[i] = peak / vox;
    work[i] = (peak - in - out) / vox;
    per_el[i] = peak / elements;
    std::printf("  %7zu %8.2f %11.0f %10.0f %9.1f %9.1f | %11.1f %11.1f %11.1f | %9.1f\n", grains[i],
                rep[i].num("time.total"), rep[i].num("tets"), rep[i].num("triangles"), peak / 1048576,
                out / 1048576, per[i], work[i], out / vox, per_el[i]);
  }
  std::printf("  (peak: VmHWM of the child; out: the returned mesh's arrays; work = peak - input image - out;\n"
              "   el = tetrahedra + interface triangles)\n");
  std::printf("  ratio 10000 / 10 grains: peak per voxel %.3f, work space per voxel %.3f, peak per element %.3f"
              "  (target: within 10%%)\n", per[1] / per[0], work[1] / work[0], per_el[1] / per_el[0]);
  return 0;
}

template <class Concurrency>
Report run_mesh_3_side(const Options& opt, const Report& ours)
{
  std::size_t target = opt.mesh3_target_tets;
  if(target == 0) target = std::min<std::size_t>(std::size_t(ours.num("tets")), opt.mesh3_cap);
  Report log;
  double s = opt.mesh3_cell_size;
  try {
    if(s <= 0) s = calibrate_mesh_3<Concurrency>(opt, target, ours.num("voxels"), log);
  } catch(const std::exception& e) {
    Report r;
    r.put("error", e.what());
    return r;
  }
  std::printf("  Mesh_3 target: %zu tets (ours: %.0f%s); %s\n", target, ours.num("tets"),
              target < std::size_t(ours.num("tets")) ? ", capped by --mesh3-cap" : "",
              log.has("calibration") ? ("calibration: " + log.str("calibration")).c_str() : "size given");
  std::printf("  Mesh_3 criteria: facet_angle 30, facet_size = cell_size = %.3f voxels, "
              "facet_distance %.3f voxels, cell_radius_edge_ratio 3\n", s, 0.25 * s);
  return ldc_bench::run_in_child([&](Report& r) {
    Any_image input = load_input(opt);
    std::visit([&](auto& im) { run_mesh_3<Concurrency>(r, im, opt, s, false); }, input);
  });
}

void usage()
{
  std::printf(
    "usage: bench_vs_mesh_3 [IMAGE | --voronoi N GRAINS] [--seed S] [--mesh3-target-tets N]\n"
    "                       [--mesh3-cap N] [--mesh3-cell-size S] [--ldc-cell-size K] [--ldc-uniform]\n"
    "                       [--skip-mesh3] [--sequential] [--verbose]\n"
    "       bench_vs_mesh_3 --memory-scaling [--voronoi N GRAINS_IGNORED] [--sequential]\n"
    "Default input: a 128^3 Voronoi polycrystal of 92 grains. Mesh_3 is sized for the target tet\n"
    "count (default: ours, capped at --mesh3-cap, 2000000) by two calibration runs, unless\n"
    "--mesh3-cell-size (in voxels) is given.\n");
}

} // namespace

int main(int argc, char** argv)
{
  Options opt;
  for(int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto need = [&](int k) {
      if(i + k >= argc) { usage(); std::exit(2); }
    };
    if(a == "--voronoi") { need(2); opt.voronoi_n = std::stoul(argv[++i]); opt.voronoi_grains = std::stoul(argv[++i]); }
    else if(a == "--seed") { need(1); opt.seed = std::stoull(argv[++i]); }
    else if(a == "--mesh3-target-tets") { need(1); opt.mesh3_target_tets = std::stoul(argv[++i]); }
    else if(a == "--mesh3-cap") { need(1); opt.mesh3_cap = std::stoul(argv[++i]); }
    else if(a == "--mesh3-cell-size") { need(1); opt.mesh3_cell_size = std::stod(argv[++i]); }
    else if(a == "--ldc-cell-size") { need(1); opt.ldc_cell_size = std::stoul(argv[++i]); }
    else if(a == "--skip-mesh3") opt.skip_mesh3 = true;
    else if(a == "--sequential") opt.sequential = true;
    else if(a == "--ldc-uniform") opt.ldc_uniform = true;
    else if(a == "--memory-scaling") opt.memory_scaling = true;
    else if(a == "--verbose") opt.verbose = true;
    else if(a == "-h" || a == "--help") { usage(); return 0; }
    else if(!a.empty() && a[0] == '-') { usage(); return 2; }
    else opt.image_path = a;
  }

  if(opt.memory_scaling) return memory_scaling(opt);

  std::printf("== bench_vs_mesh_3 ==\n  input: %s\n", input_name(opt).c_str());
  std::printf("  this package: %s; Mesh_3: %s; Mesh_3 optimisers off (no_perturb, no_exude)\n",
              opt.sequential || !have_tbb ? "sequential" : "parallel (TBB)",
              opt.sequential || !have_tbb ? "Sequential_tag" : "Parallel_tag (TBB)");

  Report ours = ldc_bench::run_in_child([&](Report& r) {
    Any_image input = load_input(opt);
    std::visit([&](auto& im) {
      bool has_zero = false;
      r.put("labels", count_labels(im, has_zero));
      const auto& d = im.dimensions();
      r.put("dims", std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]));
      r.put("voxels", im.number_of_voxels());
      r.put("threads", threads_available(opt));
      run_ours(r, im, opt);
    }, input);
  });
  if(ours.has("error")) {
    std::printf("this package failed: %s\n", ours.str("error").c_str());
    return 1;
  }
  std::printf("  image: %s, %s voxels, %s non-zero labels; threads available: %s\n",
              ours.str("dims").c_str(), ours.str("voxels").c_str(), ours.str("labels").c_str(),
              ours.str("threads").c_str());

  Report m3;
  if(!opt.skip_mesh3) {
#ifdef CGAL_LINKED_WITH_TBB
    if(!opt.sequential) m3 = run_mesh_3_side<CGAL::Parallel_tag>(opt, ours);
    else
#endif
      m3 = run_mesh_3_side<CGAL::Sequential_tag>(opt, ours);
    if(m3.has("error")) std::printf("Mesh_3 failed: %s\n", m3.str("error").c_str());
  }
  print_comparison(opt, ours, m3);
  print_topology(opt, ours, m3);
  if(opt.verbose) {
    std::printf("\n== First validator messages ==\n");
    print_failures(ours, m3);
  }
  return 0;
}
