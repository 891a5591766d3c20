// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IMPROVE_TETRAHEDRAL_MESH_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IMPROVE_TETRAHEDRAL_MESH_3_H

#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/collapse_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/flips_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/insertion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/smoothing_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/tds_conversion_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/valence_4_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/relabel_cells_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/separate_curve_edges_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/vertex_strata_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/waves_3.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/internal/validator_parallel_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#endif

namespace CGAL {
namespace Labeled_dual_contouring {

/// \ingroup PkgLabeledDualContouringRef
/// What `improve_tetrahedral_mesh_3()` did.
struct Improvement_statistics_3
{
  std::size_t rounds = 0;
  std::size_t vertex_moves = 0;
  std::size_t flips_2_3 = 0, flips_3_2 = 0, edge_removals = 0;
  std::size_t edge_splits = 0; ///< vertices inserted
  std::size_t interface_splits = 0; ///< of them, on an interface sheet (cutting two of its triangles in two)
  std::size_t edge_collapses = 0; ///< vertices contracted onto a neighbour
  std::size_t interface_collapses = 0; ///< of them, on an interface sheet or junction curve
  std::size_t box_collapses = 0;       ///< of them, on a box face (in its plane)
  std::size_t tent_removals = 0;   ///< valence-3 interface vertices taken off their interface
  std::size_t interface_flips = 0; ///< interface edges flipped (2-2 on the interface)
  /// The rounds' waves (internal/improvement/waves_3.h), the cells worked on in them, and of those
  /// the ones worked on again at their turn (the volume budget no longer allowed their plan).
  std::size_t waves = 0, wave_cells = 0, wave_cells_redone = 0;
  /// Tetrahedra with two edges on one junction curve after the rounds, and after the pass that
  /// removes them where no quality is lost (the paper's rule of one such edge per tetrahedron).
  std::size_t two_curve_edge_tetrahedra = 0, two_curve_edge_tetrahedra_left = 0;
  /// Material-interior vertices with four tetrahedra after the rounds, and how many of them were
  /// removed (the 4-1 flip) where no quality is lost.
  std::size_t valence_4_vertices = 0, valence_4_removals = 0;
  /// Vertices per group of Zhang & Qian section 6 (index 1..7), and how many of them may move.
  std::array<std::size_t, 8> group_vertices{}, group_movable{};
  /// The improvement's measure (of its first rounds): min(min dihedral, 0.6 (180 - max dihedral))
  /// in degrees, or where that is at least 18, the smaller of it and 18 + (20/3) Joe-Liu.
  double worst_quality_before = 0, worst_quality_after = 0;
  double seconds = 0;
};

namespace internal {
/// The interface distance the mesher gives the improvement of its own mesh (the improver alone
/// cannot know a voxel): 0.4 of the smallest spacing `h`.
template <class Spacing>
double mesher_interface_distance_3(const Spacing& h)
{
  return 0.4 * std::min(h[0], std::min(h[1], h[2]));
}
} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Improves the worst elements of a labelled tetrahedral mesh (ours, or one read from a medit file)
/// after Zhang & Qian 2012, section 6: vertices are classified into the paper's seven groups, then
/// the worst tetrahedra (and needles, of edge ratio above 6) are treated first, round after round:
/// the best 2-3 flip, 3-2 flip or edge removal (Shewchuk's optimal ring triangulation) inside one
/// material, else the contraction of one of their edges onto one end (the other a
/// material-interior vertex, a box-face vertex contracted in its plane, or a sheet or curve vertex
/// contracted along its sheet or curve under the link condition), else
/// optimization-based smoothing of their vertices within their group, else the move of a tetrahedron folded over an
/// interface across it (the paper's removal of valence-3 interface vertices, or a 2-2 flip of an
/// interface edge), else, when none of its vertices may move freely, the split of an edge through
/// its material (a new material-interior vertex). Every accepted operation keeps all touched
/// tetrahedra positive under the exact `CGAL::orientation` and strictly raises the worst quality
/// it touches (min(min dihedral, 0.6 (180 - max dihedral)) in degrees; where that is at least 18,
/// the smaller of it and 18 + (20/3) Joe-Liu, so that needles of good angles are improved without
/// taking a tetrahedron under 18 degrees; in as many needle rounds after the first ones also at
/// most 18 + 12 (shortest / longest edge), so that edge ratio 6 scores 20 too); sheet vertices stay on the unimproved interfaces, curve vertices on the unimproved
/// junction curves and junction points where they are (with an interface distance D: curve
/// vertices and junction points within D of them), box vertices exactly on their planes; a
/// tetrahedron changes material only across an interface it is folded over, where each of the two
/// materials meets it in one disc; an interface vertex is contracted only where the new interface
/// faces lie within a quarter of the contracted edge of the input's interfaces (with D:
/// at least D/2, at most D). After the rounds, a pass removes, where no quality is lost, the
/// tetrahedra with two edges on one junction curve (the paper's rule of at most one), by a flip,
/// the contraction of the curve vertex along the curve, or the split of the chord between its two
/// curve neighbours (which may add a vertex on an interface sheet, in the plane of its faces).
/// Then material-interior vertices of four tetrahedra are removed (the 4-1 flip) where the
/// tetrahedron left is of no lower quality. So the returned mesh has the materials and the topology of the input, and its
/// interfaces (the input's interface vertices but contracted ones, and those sheet splits) near the input's. Points are
/// renumbered without the contracted vertices, in the order of the rest (vertices inserted by
/// splits come last).
///
/// Named parameters: `improvement_rounds` (default 6, then as many needle rounds), `improvement_threshold` (tetrahedra of a
/// lower quality are worked on; default 20 degrees), `improvement_volume_tolerance` (no material's
/// volume changes by more than this fraction of it; default 0.004), `improvement_interface_distance`
/// (an interface face a move changes, sampled at its centre and on a grid of about this size, stays this close to the input's interfaces,
/// or no farther than it was, and curve vertices and junction points may move this far from the
/// input's junction curves and points; default 0: no bound on the faces, curves and junction
/// points as in the input), `improvement_target_volumes` with `volume_tolerance` (the volumes the
/// listed materials should have: no move takes one farther than that fraction of it from it, and
/// farther than it was; labeled_dual_contouring_3() passes the voxel volumes), `improvement_statistics`.
/// The result depends neither on `parallel` nor on the number of threads: a round treats its cells
/// in waves of cells whose regions (the stars of their vertices) are disjoint, taken in the
/// worst-first order; a wave's flips, contractions and smoothing are worked out in parallel
/// (when `parallel`, the default) and carried out in that order (internal/improvement/waves_3.h),
/// and the scans of every cell's quality run in parallel chunks.
/// `progress` hears of the stage "improvement" once it has run for a second.
inline Tetrahedral_mesh_3 improve_tetrahedral_mesh_3(const Tetrahedral_mesh_3& mesh,
                                                    const parameters::Named_parameters& np = parameters::default_values())
{
  using namespace internal;
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  const auto t0 = std::chrono::steady_clock::now();
  Improvement_statistics_3 stats;
  // Fractions of the whole reached after each part. The rounds shrink (a round only revisits the
  // cells around what the previous one changed), so round r is given half the share of round r-1.
  Stage_progress_3 progress(np, "improvement", 0);
  // Shares measured on the IN100 crop (6.7 M tets, 61 s): building the TDS 20%, the rounds 62%.
  const double set_up = 0.28, rounds_end = 0.9;
  auto round_start = [&](int r) { return set_up + (rounds_end - set_up) * (1 - std::ldexp(1.0, -r)); };

  Improvement_complex_3 C;
  build_improvement_complex_3(mesh, C, [&progress](double f) { progress.reach(0.2 * f); });
  progress.reach(0.2);
  Improvement_reference_3 reference;
  reference.build(improvement_complex_interfaces_3(C));
  progress.reach(0.25);
  std::vector<Vertex_stratum_3> strata = compute_vertex_strata_3(C, improvement_box_3(C));
  progress.reach(set_up);
  for(std::size_t v = 0; v < strata.size(); ++v) {
    ++stats.group_vertices[strata[v].group];
    stats.group_movable[strata[v].group] +=
        strata[v].kind != Move_kind_3::fixed && (strata[v].kind != Move_kind_3::point || np.improvement_interface_distance_ > 0);
  }

  Cell_flipper_3 flipper(C);
  Material_volume_budget_3 volume_budget(C, np.improvement_volume_tolerance_);
  if(np.improvement_target_volumes_) volume_budget.set_targets(*np.improvement_target_volumes_, np.volume_tolerance_);
  Vertex_smoother_3 smoother(C, strata, reference, &volume_budget, np.improvement_interface_distance_);
  Edge_splitter_3 splitter(C, strata, reference);
  Edge_collapser_3 collapser(C, strata, &volume_budget, &reference, np.improvement_interface_distance_);
  Cell_relabeler_3 relabeler(C, strata, &volume_budget, &reference, np.improvement_interface_distance_);
  // Tetrahedra below this quality are worked on (the target is 15), and needles: tetrahedra whose
  // longest edge is more than 6 times their shortest (issue 9's edge ratio), whatever their angles,
  // which the quality alone never brings to the schedule (box-corner and box-face tetrahedra of
  // 20 degrees or more had the worst edge ratios; bench/README, "Where the worst edge ratios are").
  // An operation on a needle is still taken only if it raises the worst quality it touches.
  const double threshold = np.improvement_threshold_;
  auto scheduled = [threshold](Cell_handle c, double q) {
    return q < threshold ||
           improvement_needle_3(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(), c->vertex(3)->point());
  };
  struct Bad { double q; std::array<std::uint32_t, 4> v; };
  std::vector<Bad> bad;
  // The qualities of whole-mesh scans are computed in parallel chunks over a list of the cells,
  // merged in chunk order (a minimum, or a list sorted afterwards by a total order), so nothing
  // depends on the number of threads; the scans were 8% of the IN100 crop's improvement.
  const std::size_t scan_chunk = 8192;
  std::vector<Cell_handle> scan;
  auto finite_cells = [&] {
    scan.clear();
    for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it)
      if(!C.is_infinite(it)) scan.push_back(it);
  };
  auto worst_quality = [&] {
    finite_cells();
    std::vector<double> w((scan.size() + scan_chunk - 1) / scan_chunk, 180.0);
    for_chunks(
        scan.size(), scan_chunk, np.parallel_,
        [&](std::size_t b, std::size_t e, std::size_t chunk) {
          for(std::size_t i = b; i < e; ++i) w[chunk] = std::min(w[chunk], C.quality(scan[i]));
        },
        [](std::size_t) {});
    double worst = 180;
    for(double x : w) worst = std::min(worst, x);
    return worst;
  };
  stats.worst_quality_before = worst_quality();
  // Round of the last change around each vertex: a cell whose vertices saw no change since the
  // previous round failed everything then and would fail again.
  std::vector<int> changed(C.vertices.size(), 0);
  auto mark_cell = [&](Cell_handle c, int round) {
    for(int i = 0; i < 4; ++i)
      if(c->vertex(i) != C.infinite) changed[c->vertex(i)->info()] = round + 1;
  };
  std::vector<Cell_handle> star;
  int round = 0;
  // What an operation changed, marked (the flips' and contractions' new cells, b's vertices,
  // the star of a moved vertex, whose other vertices see a new neighbour's position).
  auto flip_done = [&](const Bad& b) {
    for(std::uint32_t v : b.v) changed[v] = round + 1;
    for(Cell_handle n : flipper.last_cells()) mark_cell(n, round);
  };
  auto contraction_done = [&] {
    for(Cell_handle n : collapser.last_cells()) mark_cell(n, round);
  };
  auto move_done = [&](std::uint32_t v) {
    ++stats.vertex_moves;
    star.clear();
    C.star(C.vertices[v], star);
    for(Cell_handle n : star) mark_cell(n, round);
  };
  // The best flip of c; contraction of a vertex of c onto a neighbour; smoothing of b's vertices.
  auto flipped = [&](Cell_handle c, const Bad& b) {
    if(!flipper.improve(c)) return false;
    flip_done(b);
    return true;
  };
  auto collapsed = [&](Cell_handle c) {
    if(!collapser.improve(c)) return false;
    contraction_done();
    return true;
  };
  auto smoothed = [&](const Bad& b) {
    bool moved = false;
    for(std::uint32_t v : b.v)
      if(smoother.smooth(v)) {
        moved = true;
        move_done(v);
      }
    return moved;
  };
  // The cell of a scheduled entry: 0 a vertex was contracted, 1 no such cell or not scheduled
  // any more, 2 the cell (in c) to work on.
  auto resolve = [&](const Bad& b, Cell_handle& c) {
    int i0, i1, i2, i3;
    const Vertex_handle* V = &C.vertices[0];
    if(V[b.v[0]] == Vertex_handle() || V[b.v[1]] == Vertex_handle() || V[b.v[2]] == Vertex_handle() ||
       V[b.v[3]] == Vertex_handle())
      return 0;
    if(!C.is_cell(V[b.v[0]], V[b.v[1]], V[b.v[2]], V[b.v[3]], c, i0, i1, i2, i3)) return 1;
    return scheduled(c, C.quality(c)) ? 2 : 1;
  };
  // After the flips, contractions and smoothing: a cell still folded over an interface goes
  // across it if a flip or a move then helps; one whose four vertices may not move freely has an
  // edge split through its material instead. The number of changes made.
  auto across_or_split = [&](Cell_handle c, const Bad& b) -> std::size_t {
    std::size_t changes = 0;
    Cell_relabeler_3::Change across;
    if(C.quality(c) < threshold && relabeler.relabel(c, across)) {
      if(flipped(c, b)) return 1;
      if(smoothed(b)) ++changes;
      else relabeler.undo(across);
    }
    bool pinned = true;
    for(std::uint32_t v : b.v) pinned &= strata[v].kind != Move_kind_3::free;
    if(pinned && C.quality(c) < threshold && splitter.improve(c)) {
      ++changes;
      const std::uint32_t nv = std::uint32_t(C.vertices.size() - 1);
      changed.push_back(round + 1);
      star.clear();
      C.star(C.vertices[nv], star);
      for(Cell_handle n : star) mark_cell(n, round);
    }
    return changes;
  };
  // A cell whose plan the budget no longer allows, worked on at its turn from the contraction
  // (`contraction` true) or from the smoothing of its vertices on; the number of changes made.
  auto treat_again = [&](Cell_handle c, const Bad& b, bool contraction) -> std::size_t {
    if(contraction && collapsed(c)) return 1;
    return std::size_t(smoothed(b)) + across_or_split(c, b);
  };

  // Waves (waves_3.h): each wave takes, in the schedule's order, the cells whose regions overlap
  // no earlier cell's still to be treated; their flips, contractions and smoothing are worked out
  // from the wave's start (in parallel with `parallel` and TBB), then carried out in the
  // schedule's order, each cell as `treat` would at its turn.
  struct Plan
  {
    const Bad* b = nullptr;
    Cell_handle c;
    int state = 0; // 0 nothing to do, 1 flip, 2 contraction, 3 smoothed (maybe not moved)
    Cell_flipper_3::Candidate flip;
    int bv = -1, bu = -1;
    std::vector<std::pair<std::uint32_t, Improvement_kernel::Point_3>> moved; // vertex, position before
    Material_budget::Speculation budget;
  };
  std::vector<Plan> plans;
  std::vector<std::size_t> pending, deferred; // entries of `bad` still to be treated, in order
  Improvement_waves_3 waves(C);
  std::uint64_t wave_charges = 0;
  struct Wave_operators
  {
    Edge_collapser_3 collapser;
    Vertex_smoother_3 smoother;
  };
#ifdef CGAL_LINKED_WITH_TBB
  // Each thread's copies of the two operators with scratch of their own (the flipper has none).
  tbb::enumerable_thread_specific<Wave_operators> wave_operators([&] {
    return Wave_operators{Edge_collapser_3(C, strata, &volume_budget, &reference, np.improvement_interface_distance_),
                          Vertex_smoother_3(C, strata, reference, &volume_budget, np.improvement_interface_distance_)};
  });
#endif
  // At most this many cells per wave, from at most `wave_window` entries looked at.
  const std::size_t max_wave = 1024, wave_window = 96;
  // The next wave from `pending`; the entries left for later stay in `pending`, in order.
  auto form_wave = [&] {
    plans.clear();
    deferred.clear();
    waves.start();
    wave_charges = volume_budget.charge_count();
    std::size_t k = 0;
    for(; k < pending.size() && plans.size() < max_wave && k < wave_window; ++k) {
      const Bad& b = bad[pending[k]];
      Plan p;
      p.b = &b;
      const int r = resolve(b, p.c);
      bool taken;
      if(r == 0) taken = true; // a contracted vertex never comes back
      else if(r == 1) taken = waves.claim_vertices(b.v); // stays gone or good while no earlier cell touches it
      else taken = waves.claim_region(p.c);
      // Left for a later wave, its region stays claimed, so that no later cell overlapping it
      // is treated before it.
      if(!taken) {
        deferred.push_back(pending[k]);
        continue;
      }
      p.state = r == 2 ? 3 : 0;
      plans.push_back(std::move(p));
    }
    deferred.insert(deferred.end(), pending.begin() + std::ptrdiff_t(k), pending.end());
    pending.swap(deferred);
    ++stats.waves;
  };
  // What the flip, contraction and smoothing steps would do, for every cell of the wave.
  auto plan_one = [&](Plan& p, Edge_collapser_3& contractions, Vertex_smoother_3& smoothing) {
    if(p.state == 0) return;
    p.budget.clear();
    const Material_budget::Speculating speculating(p.budget);
    if(flipper.best_operation(p.c, true, [](double, double) { return true; }, p.flip))
      p.state = 1;
    else if(contractions.best_contraction(p.c, p.bv, p.bu))
      p.state = 2;
    else
      for(std::uint32_t v : p.b->v) {
        const Improvement_kernel::Point_3 before = C.vertices[v]->point();
        if(smoothing.smooth(v)) p.moved.emplace_back(v, before);
      }
  };
  auto plan_wave = [&] {
#ifdef CGAL_LINKED_WITH_TBB
    if(np.parallel_ && plans.size() > 1) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, plans.size(), 1), [&](const tbb::blocked_range<std::size_t>& range) {
        Wave_operators& ops = wave_operators.local();
        for(std::size_t k = range.begin(); k != range.end(); ++k) plan_one(plans[k], ops.collapser, ops.smoother);
      });
      return;
    }
#endif
    for(Plan& p : plans) plan_one(p, collapser, smoother);
  };
  // Carries out p at its turn; the number of changes made.
  auto carry_out = [&](Plan& p) -> std::size_t {
    if(p.state == 0) return 0;
    const Bad& b = *p.b;
    stats.wave_cells += 1;
    if(p.state == 1) {
      flipper.apply(p.c, p.flip);
      flip_done(b);
      return 1;
    }
    // A contraction whose budget answers an earlier cell of the wave may have changed is
    // evaluated again, and the held charges of moves must still be allowed; if not, the cell is
    // worked on again from that step.
    if(p.state == 2) {
      double q;
      if(volume_budget.charged_since(p.budget.consulted, wave_charges) &&
         !collapser.evaluate(p.c->vertex(p.bv), p.c->vertex(p.bu), q)) {
        ++stats.wave_cells_redone;
        return treat_again(p.c, b, true);
      }
      collapser.contract(p.c->vertex(p.bv), p.c->vertex(p.bu));
      contraction_done();
      return 1;
    }
    if(!volume_budget.commit(p.budget)) {
      ++stats.wave_cells_redone;
      for(auto it = p.moved.rbegin(); it != p.moved.rend(); ++it) C.vertices[it->first]->set_point(it->second);
      return treat_again(p.c, b, false);
    }
    for(const auto& m : p.moved) move_done(m.first);
    return (p.moved.empty() ? 0 : 1) + across_or_split(p.c, b);
  };
  // Rounds [first, last): the first looks at every cell, the others at those around a change.
  auto run_rounds = [&](int first, int last) {
    for(round = first; round < last; ++round) {
      bad.clear();
      scan.clear();
      for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) {
        if(C.is_infinite(it)) continue;
        if(round > first && changed[it->vertex(0)->info()] < round && changed[it->vertex(1)->info()] < round &&
           changed[it->vertex(2)->info()] < round && changed[it->vertex(3)->info()] < round)
          continue;
        scan.push_back(it);
      }
      std::vector<std::vector<Bad>> found((scan.size() + scan_chunk - 1) / scan_chunk);
      for_chunks(
          scan.size(), scan_chunk, np.parallel_,
          [&](std::size_t b, std::size_t e, std::size_t chunk) {
            for(std::size_t i = b; i < e; ++i) {
              const Cell_handle c = scan[i];
              const double q = C.quality(c);
              if(!scheduled(c, q)) continue;
              Bad x{q, {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()}};
              std::sort(x.v.begin(), x.v.end());
              found[chunk].push_back(x);
            }
          },
          [&](std::size_t chunk) { bad.insert(bad.end(), found[chunk].begin(), found[chunk].end()); });
      if(bad.empty()) break;
      std::sort(bad.begin(), bad.end(), [](const Bad& a, const Bad& b) { return a.q != b.q ? a.q < b.q : a.v < b.v; });
      ++stats.rounds;
      std::size_t changes = 0;
      const double r0 = round_start(round), r1 = round_start(round + 1);
      std::size_t treated = 0;
      auto report = [&] {
        if((++treated & 1023) == 0) progress.reach(r0 + (r1 - r0) * double(treated) / double(bad.size()));
      };
      pending.resize(bad.size());
      for(std::size_t k = 0; k < bad.size(); ++k) pending[k] = k;
      while(!pending.empty()) {
        form_wave();
        plan_wave();
        for(Plan& p : plans) {
          report();
          changes += carry_out(p);
        }
      }
      if(changes == 0) break;
    }
  };
  const int rounds = np.improvement_rounds_;
  run_rounds(0, rounds);
  // Needle rounds: as many again with the edge ratio in the measure (quality_3.h), which counts
  // only where the dihedral measure is 18 or more, so they cannot bring the worst angles under
  // what the first rounds left or 18 degrees. In the first rounds the same measure had cost up
  // to 2.4 degrees of worst angle; after them it took the worst edge ratio to 6 on most inputs
  // (bench/README, "Edge ratio in needle rounds").
  C.measure.edge_ratio = true;
  std::fill(changed.begin(), changed.end(), 0);
  run_rounds(rounds, 2 * rounds);
  // At most one edge per junction curve in a tetrahedron, where that costs no quality.
  const Curve_edge_separation_3 separation = separate_curve_edges_3(C, strata, flipper, collapser, splitter, threshold);
  stats.two_curve_edge_tetrahedra = separation.found;
  stats.two_curve_edge_tetrahedra_left = separation.left;
  // Material-interior vertices of four tetrahedra (the paper removes them first).
  const Valence_4_removal_3 valence_4 = remove_valence_4_vertices_3(C, strata, collapser, threshold);
  stats.valence_4_vertices = valence_4.found;
  stats.valence_4_removals = valence_4.removed;
  C.measure.edge_ratio = false;

  stats.flips_2_3 = flipper.counts.flips_2_3;
  stats.flips_3_2 = flipper.counts.flips_3_2;
  stats.edge_removals = flipper.counts.edge_removals;
  stats.edge_splits = splitter.splits;
  stats.interface_splits = splitter.sheet_splits;
  stats.edge_collapses = collapser.collapses;
  stats.interface_collapses = collapser.interface_collapses;
  stats.box_collapses = collapser.box_collapses;
  stats.tent_removals = relabeler.tents;
  stats.interface_flips = relabeler.edge_flips;
  progress.reach(rounds_end);
  stats.worst_quality_after = worst_quality();
  Tetrahedral_mesh_3 out = improvement_complex_to_mesh_3(C);
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if(np.improvement_statistics_) *np.improvement_statistics_ = stats;
  return out;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_IMPROVE_TETRAHEDRAL_MESH_3_H
