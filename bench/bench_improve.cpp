// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// bench_improve [IMAGE ...]: meshes each image, improves the mesh with improve_tetrahedral_mesh_3,
// and prints before/after quality, time, validator verdict, per-material volume change, interface
// displacement and box planarity. Without arguments: the bundled example, the IN100 crop and mickey
// (test/data), and a 128^3 92-grain Voronoi polycrystal. "voronoi:N:G" makes an N^3 G-grain one.
// --adaptive: the mesher's default (adaptive) mesh instead of the uniform one. Environment:
// LDC_BENCH_WORST (list the worst tetrahedra left), LDC_BENCH_ROUNDS, LDC_BENCH_THRESHOLD.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include "interface_distance.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
typedef LDC::Tetrahedral_mesh_3 Mesh;
typedef Mesh::Kernel K;

namespace {

struct Figures
{
  double min_min = 0, mean_min = 0, max_max = 0, mean_max = 0, joe_liu = 0, edge_ratio = 0;
  double under10 = 0, under15 = 0;
  std::size_t tets = 0;
};

Figures figures(const Mesh& m)
{
  Figures f;
  f.min_min = 180;
  f.joe_liu = 1;
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    const auto q = LDC::tetrahedron_quality(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]);
    f.min_min = std::min(f.min_min, q.min_dihedral);
    f.max_max = std::max(f.max_max, q.max_dihedral);
    f.mean_min += q.min_dihedral;
    f.mean_max += q.max_dihedral;
    f.joe_liu = std::min(f.joe_liu, q.joe_liu);
    f.edge_ratio = std::max(f.edge_ratio, q.edge_ratio);
    f.under10 += q.min_dihedral < 10;
    f.under15 += q.min_dihedral < 15;
  }
  f.tets = m.tetrahedra.size();
  const double n = double(std::max<std::size_t>(1, f.tets));
  f.mean_min /= n;
  f.mean_max /= n;
  f.under10 *= 100 / n;
  f.under15 *= 100 / n;
  return f;
}

std::map<std::uint32_t, double> volumes(const Mesh& m)
{
  std::map<std::uint32_t, double> v;
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    v[m.tetrahedron_materials[t]] += CGAL::to_double(CGAL::volume(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]));
  }
  return v;
}

// Are all box-interface triangles exactly on the box planes?
bool box_planar(const Mesh& m)
{
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for(const auto& p : m.points)
    for(int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], p[d]); hi[d] = std::max(hi[d], p[d]); }
  for(std::size_t f = 0; f < m.interface_triangles.size(); ++f) {
    if(m.triangle_materials[f][1] != LDC::outside_label) continue;
    const auto& t = m.interface_triangles[f];
    bool on = false;
    for(int d = 0; d < 3 && !on; ++d)
      for(const double v : {lo[d], hi[d]})
        on |= m.points[t[0]][d] == v && m.points[t[1]][d] == v && m.points[t[2]][d] == v;
    if(!on) return false;
  }
  return true;
}

// The paper's two connectivity rules (Zhang & Qian 2012, section 6): a tetrahedron should have at
// most one edge on a junction curve (an edge around which three or more interface or box faces
// meet), and no material-interior vertex should have only four tetrahedra. Counted on the TDS of
// the mesh, whose infinite cells carry the box's label, so curves on the box faces count too.
struct Connectivity_figures
{
  std::size_t junction_edges = 0, two_junction_edge_tets = 0, two_on_one_curve = 0, valence_4 = 0;
  double worst_two_junction_edge_quality = 180;
};

Connectivity_figures connectivity_figures(const Mesh& m)
{
  using namespace LDC::internal;
  Connectivity_figures f;
  Improvement_complex_3 C;
  build_improvement_complex_3(m, C);
  std::vector<std::uint64_t> junction;
  for(auto e = C.tds.edges_begin(); e != C.tds.edges_end(); ++e) {
    const auto a = e->first->vertex(e->second), b = e->first->vertex(e->third);
    if(a == C.infinite || b == C.infinite) continue;
    int changes = 0;
    auto cc = C.tds.incident_cells(*e), done = cc;
    do {
      auto next = cc;
      ++next;
      changes += cc->info() != next->info();
      cc = next;
    } while(cc != done);
    if(changes >= 3) {
      const std::uint64_t i = a->info(), j = b->info();
      junction.push_back(std::min(i, j) << 32 | std::max(i, j));
    }
  }
  std::sort(junction.begin(), junction.end());
  f.junction_edges = junction.size();
  auto is_junction = [&](std::uint64_t i, std::uint64_t j) {
    return std::binary_search(junction.begin(), junction.end(), std::min(i, j) << 32 | std::max(i, j));
  };
  const auto strata = compute_vertex_strata_3(C, improvement_box_3(C));
  for(std::size_t t = 0; t < m.tetrahedra.size(); ++t) {
    const auto& T = m.tetrahedra[t];
    int n = 0;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j)
        n += is_junction(T[i], T[j]);
    if(n < 2) continue;
    ++f.two_junction_edge_tets;
    f.worst_two_junction_edge_quality = std::min(
        f.worst_two_junction_edge_quality, LDC::tetrahedron_quality(m.points[T[0]], m.points[T[1]], m.points[T[2]], m.points[T[3]]).min_dihedral);
  }
  // Two junction edges at a curve vertex (consecutive edges of one curve): the case the paper
  // means, a large angle between them; the other tetrahedra above hold edges of two curves
  // through a junction point, or of curves on two faces.
  f.two_on_one_curve = two_curve_edge_tetrahedra_3(C, strata).size();
  for(std::size_t v = 0; v < strata.size(); ++v)
    if(strata[v].group == 4 && C.tds.degree(C.vertices[v]) == 4) ++f.valence_4;
  return f;
}

void print_connectivity(const char* what, const Connectivity_figures& f)
{
  std::printf("  %-9s junction edges %zu, tets with two or more of them %zu (%zu with two at a curve vertex; worst min dihedral %.2f), "
              "material-interior vertices of valence 4: %zu\n",
              what, f.junction_edges, f.two_junction_edge_tets, f.two_on_one_curve,
              f.two_junction_edge_tets ? f.worst_two_junction_edge_quality : 0.0, f.valence_4);
}

void print(const char* what, const Figures& f, double secs, const std::string& verdict)
{
  std::printf("  %-9s tets %8zu  min dihedral worst %6.2f mean %5.2f  max dihedral worst %6.2f mean %6.2f  Joe-Liu %.3f"
              "  edge ratio %6.2f  <10deg %.3f%%  <15deg %.3f%%  time %.2fs  %s\n",
              what, f.tets, f.min_min, f.mean_min, f.max_max, f.mean_max, f.joe_liu, f.edge_ratio, f.under10, f.under15, secs,
              verdict.c_str());
}

template <class Oracle>
void run(const std::string& name, const Oracle& oracle, bool adaptive)
{
  std::printf("%s\n", name.c_str());
  auto t0 = std::chrono::steady_clock::now();
  // The uniform mesh unless --adaptive, as in the figures of bench/README.md.
  const Mesh m = LDC::labeled_dual_contouring_3(oracle, LDC::parameters::adaptive(adaptive));
  auto t1 = std::chrono::steady_clock::now();
  LDC::Improvement_statistics_3 st;
  // LDC_BENCH_ROUNDS: another number of rounds than the default 6 (to see whether more would help).
  // LDC_BENCH_THRESHOLD: another threshold (degrees) than the default 20.
  const char* rounds = std::getenv("LDC_BENCH_ROUNDS");
  const char* threshold = std::getenv("LDC_BENCH_THRESHOLD");
  const Mesh im = LDC::improve_tetrahedral_mesh_3(
      m, LDC::parameters::improvement_statistics(&st)
             .improvement_rounds(rounds ? std::atoi(rounds) : 6)
             .improvement_threshold(threshold ? std::atof(threshold) : 20.0)
             .improvement_interface_distance(LDC::internal::mesher_interface_distance_3(oracle.spacing())));
  auto t2 = std::chrono::steady_clock::now();
  const double mesh_s = std::chrono::duration<double>(t1 - t0).count(), imp_s = std::chrono::duration<double>(t2 - t1).count();
  // The mesher-neutral validator (default set); the lattice checks only for the unimproved mesh.
  auto verdict = [&](const Mesh& x, bool lattice) {
    const auto r = LDC::validate_tetrahedral_mesh_3(x, oracle, LDC::parameters::adaptive(adaptive).lattice_checks(lattice));
    return std::string(r.ok() ? "VALID" : "INVALID (" + std::to_string(r.number_of_failures()) + " failures)") +
           (lattice ? " incl. lattice checks" : " (neutral checks)");
  };
  print("before", figures(m), mesh_s, verdict(m, true));
  print("improved", figures(im), imp_s, verdict(im, false));
  print_connectivity("before", connectivity_figures(m));
  print_connectivity("improved", connectivity_figures(im));
  const auto& sp = oracle.spacing();
  const double vox = std::min(std::min(double(sp[0]), double(sp[1])), double(sp[2]));
  const auto v0 = volumes(m), v1 = volumes(im);
  double worst = 0;
  for(const auto& e : v0) {
    const auto it = v1.find(e.first);
    const double a = it == v1.end() ? 0 : it->second;
    worst = std::max(worst, std::abs(a - e.second) / e.second);
  }
  std::printf("  improvement: %zu rounds, %zu moves, %zu 2-3, %zu 3-2, %zu edge removals, %zu edge splits, %zu collapses (%zu on interfaces, %zu on the box), %zu tents removed, %zu interface flips, tetrahedra with two edges on one curve %zu -> %zu, valence-4 vertices %zu (%zu removed); %zu waves of %zu cells (%zu worked on again); time %.2fx meshing\n",
              st.rounds, st.vertex_moves, st.flips_2_3, st.flips_3_2, st.edge_removals, st.edge_splits, st.edge_collapses, st.interface_collapses, st.box_collapses, st.tent_removals, st.interface_flips, st.two_curve_edge_tetrahedra, st.two_curve_edge_tetrahedra_left, st.valence_4_vertices, st.valence_4_removals, st.waves, st.wave_cells, st.wave_cells_redone, imp_s / mesh_s);
  std::printf("  groups (vertices/movable):");
  for(int g = 1; g <= 7; ++g) std::printf(" %d: %zu/%zu", g, st.group_vertices[g], st.group_movable[g]);
  std::printf("\n  worst material volume change %.4f%%, interface displacement %.4f voxel, box faces planar: %s\n",
              100 * worst, ldc_bench::interface_distance(im, m, 0.25 * vox) / vox, box_planar(im) ? "yes" : "NO");
  if(std::getenv("LDC_BENCH_WORST")) {
    // The worst tetrahedra left and the groups of their vertices.
    using namespace LDC::internal;
    Improvement_complex_3 C;
    build_improvement_complex_3(im, C);
    const auto S = compute_vertex_strata_3(C, improvement_box_3(C));
    std::vector<std::pair<double, std::size_t>> w;
    for(std::size_t t = 0; t < im.tetrahedra.size(); ++t) {
      const auto& T = im.tetrahedra[t];
      w.push_back({improvement_quality_3(im.points[T[0]], im.points[T[1]], im.points[T[2]], im.points[T[3]]), t});
    }
    std::sort(w.begin(), w.end());
    for(std::size_t k = 0; k < 12 && k < w.size(); ++k) {
      const auto& T = im.tetrahedra[w[k].second];
      // How many of its faces lie on an interface or the box (a tetrahedron with two or more is
      // folded onto them: no edge through one material is left to split).
      int faces = -1;
      Improvement_complex_3::Cell_handle c;
      int i0, i1, i2, i3;
      if(C.tds.is_cell(C.vertices[T[0]], C.vertices[T[1]], C.vertices[T[2]], C.vertices[T[3]], c, i0, i1, i2, i3)) {
        faces = 0;
        for(int i = 0; i < 4; ++i) faces += c->neighbor(i)->info() != c->info();
      }
      std::printf("    q %.2f groups %d %d %d %d, faces on interfaces or the box %d\n", w[k].first, S[T[0]].group, S[T[1]].group,
                  S[T[2]].group, S[T[3]].group, faces);
      if(faces >= 0) {
        // Its label, the labels beyond its faces, and its angles: a tetrahedron folded over an
        // interface shows the interface's bends as its large dihedral angles.
        std::printf("      label %u nb", (unsigned)c->info());
        for(int i = 0; i < 4; ++i) std::printf(" %u", (unsigned)c->neighbor(i)->info());
        std::printf(" | groups(c order)");
        for(int i = 0; i < 4; ++i) std::printf(" %d", S[c->vertex(i)->info()].group);
        std::printf(" | dihedrals");
        for(int i = 0; i < 4; ++i)
          for(int j = i + 1; j < 4; ++j) {
            int o[2], n = 0;
            for(int m = 0; m < 4; ++m)
              if(m != i && m != j) o[n++] = m;
            const auto &p = c->vertex(i)->point(), &q = c->vertex(j)->point();
            std::printf(" e%d%d=%.1f(len %.2f)", i, j,
                        std::abs(CGAL::approximate_dihedral_angle(p, q, c->vertex(o[0])->point(), c->vertex(o[1])->point())),
                        std::sqrt(CGAL::squared_distance(p, q)));
          }
        std::printf("\n");
      }
    }
  }
  std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv)
{
  std::vector<std::string> inputs(argv + 1, argv + argc);
  bool adaptive = false;
  if(!inputs.empty() && inputs.front() == "--adaptive") {
    adaptive = true;
    inputs.erase(inputs.begin());
  }
  if(inputs.empty()) {
    std::cerr << "usage: bench_improve [--adaptive] IMAGE|voronoi:N:GRAINS ...\n";
    return 2;
  }
  for(const std::string& in : inputs) {
    if(in.rfind("voronoi:", 0) == 0) {
      std::size_t n = 0, g = 0;
      std::sscanf(in.c_str(), "voronoi:%zu:%zu", &n, &g);
      run(in, LDC::voronoi_polycrystal_3({n, n, n}, g, 1), adaptive);
      continue;
    }
    const auto image = LDC::IO::read_label_image(in);
    std::visit([&](const auto& im) { run(in, im, adaptive); }, image);
  }
  return 0;
}
