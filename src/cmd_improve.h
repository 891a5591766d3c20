// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh improve IN.mesh -o OUT.{mesh,vtu}: quality improvement of an existing labelled mesh.
#ifndef LDCMESH_CMD_IMPROVE_H
#define LDCMESH_CMD_IMPROVE_H

#include "cli_common.h"
#include "progress.h"

#include <CGAL/Labeled_dual_contouring/IO/read_medit_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/improve_tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace ldcmesh {

inline void improve_usage(std::ostream& out)
{
  out << "usage: ldcmesh improve IN.mesh -o OUT.{mesh,vtu} [-o more] [--rounds N] [--threshold DEG]\n"
         "                      [--interface-distance D] [--quiet]\n"
         "Improves the worst tetrahedra of a labelled medit mesh (ours or another mesher's): vertex\n"
         "groups of Zhang & Qian section 6, smoothing within each group, 2-3 / 3-2 flips and edge\n"
         "removal inside one material, edge contraction (also along interfaces), tetrahedra folded\n"
         "over an interface moved across it. Every material's topology and the box planes are kept,\n"
         "interface vertices stay on the input's interfaces (some are contracted away); every\n"
         "tetrahedron stays positive under the exact orientation test.\n"
         "options:\n"
         "  -o OUT              .mesh or .vtu; repeatable\n"
         "  --rounds N          worst-first rounds (default 6), then as many needle rounds\n"
         "  --threshold DEG     work on tetrahedra whose min(min dihedral, 0.6 (180 - max dihedral))\n"
         "                      is below DEG degrees (default 20; above 18 degrees the measure is\n"
         "                      at most 18 + (20/3) Joe-Liu, so Joe-Liu under 0.3 counts as under 20,\n"
         "                      and in as many needle rounds after the others at most 18 + 12 /\n"
         "                      edge ratio, so edge ratio over 6 counts as under 20 too)\n"
         "  --interface-distance D  keep the interface faces a move changes (sampled at their\n"
         "                      centres and on a grid of about D) within D (mesh units) of the\n"
         "                      input's interfaces, and let junction curves\n"
         "                      and points move up to D (default: no bound, junctions kept; the\n"
         "                      mesher's --improve uses 0.4 voxel)\n"
         "  --quiet             no report\n";
}

inline int cmd_improve(int argc, char** argv)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  namespace IO = CGAL::Labeled_dual_contouring::IO;
  std::string input;
  std::vector<std::string> outputs;
  auto np = LDC::parameters::default_values();
  bool quiet = false;
  for(int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> const char* {
      if(a + 1 >= argc) throw Usage_error(arg + " expects a value");
      return argv[++a];
    };
    if(arg == "--help" || arg == "-h") { improve_usage(std::cout); return 0; }
    else if(arg == "-o" || arg == "--output") {
      const std::string out = value();
      if(!ends_with_nocase(out, ".mesh") && !ends_with_nocase(out, ".vtu"))
        throw Usage_error("output '" + out + "' must end in .mesh or .vtu");
      outputs.push_back(out);
    }
    else if(arg == "--rounds") np.improvement_rounds(int(parse_positive_size(arg, value())));
    else if(arg == "--threshold") np.improvement_threshold(parse_positive_double(arg, value()));
    else if(arg == "--interface-distance") np.improvement_interface_distance(parse_positive_double(arg, value()));
    else if(arg == "--quiet" || arg == "-q") quiet = true;
    else if(!arg.empty() && arg[0] == '-') throw Usage_error("unknown option '" + arg + "' (try 'ldcmesh improve --help')");
    else if(input.empty()) input = arg;
    else throw Usage_error("more than one input given ('" + input + "' and '" + arg + "')");
  }
  if(input.empty()) throw Usage_error("no input mesh given (try 'ldcmesh improve --help')");
  if(outputs.empty()) throw Usage_error("no output given (-o OUT.mesh or OUT.vtu)");
  for(const std::string& out : outputs) check_writable(out);

  // Progress on a terminal only, for stages that run longer than a second (progress.h).
  Progress_display display("ldcmesh improve", !quiet);
  attach_progress(display, np);
  display.begin("read mesh");
  IO::Medit_read_info_3 info;
  LDC::Tetrahedral_mesh_3 mesh = IO::read_medit_mesh_3(input, &info, np);
  display.end();
  if(mesh.tetrahedra.empty()) throw std::runtime_error(input + ": no tetrahedra");
  if(!info.has_pair_map) {
    // Another mesher's file: which faces are on the box is read from the bounding box.
    std::array<double, 3> lo, hi;
    for(int d = 0; d < 3; ++d) { lo[d] = std::numeric_limits<double>::infinity(); hi[d] = -lo[d]; }
    for(const auto& p : mesh.points)
      for(int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], p[d]); hi[d] = std::max(hi[d], p[d]); }
    IO::rebuild_triangle_pairs_3(mesh, lo, hi);
  }
  LDC::Improvement_statistics_3 st;
  np.improvement_statistics(&st);
  LDC::Tetrahedral_mesh_3 out;
  display.begin("improvement");
  try {
    out = LDC::improve_tetrahedral_mesh_3(mesh, np);
  } catch(const std::invalid_argument& e) {
    throw std::runtime_error(input + ": " + e.what());
  }
  display.end();
  IO::Mesh_write_options write_options;
  write_options.generator = "ldcmesh improved"; // vertices moved off the lattice
  {
    std::size_t total = 0;
    for(const std::string& o : outputs) total += estimated_output_bytes(o, out);
    display.begin("write");
    write_meshes_atomically(display, outputs, out, write_options, 0, total);
    display.end();
  }
  if(!quiet) {
    LDC::Mesh_statistics_3 before, after;
    LDC::compute_mesh_quality_3(mesh, before);
    LDC::compute_mesh_quality_3(out, after);
    std::printf("tetrahedra %zu -> %zu\n", mesh.tetrahedra.size(), out.tetrahedra.size());
    std::printf("min dihedral: worst %.3f -> %.3f, mean %.3f -> %.3f\n", before.min_dihedral.min, after.min_dihedral.min,
                before.min_dihedral.mean, after.min_dihedral.mean);
    std::printf("max dihedral: worst %.3f -> %.3f\n", before.max_dihedral.max, after.max_dihedral.max);
    std::printf("joe_liu: worst %.4f -> %.4f; edge ratio: worst %.3f -> %.3f\n", before.joe_liu.min, after.joe_liu.min,
                before.edge_ratio.max, after.edge_ratio.max);
    std::printf("%zu rounds, %zu vertex moves, %zu 2-3 flips, %zu 3-2 flips, %zu edge removals, %zu edge splits, "
                "%zu edge contractions (%zu on interfaces, %zu on the box), %zu tents removed, %zu interface flips, "
                "%zu -> %zu tetrahedra with two edges on one junction curve, %zu of %zu valence-4 vertices removed, %.2f s\n",
                st.rounds, st.vertex_moves, st.flips_2_3, st.flips_3_2, st.edge_removals, st.edge_splits, st.edge_collapses,
                st.interface_collapses, st.box_collapses, st.tent_removals, st.interface_flips, st.two_curve_edge_tetrahedra,
                st.two_curve_edge_tetrahedra_left, st.valence_4_removals, st.valence_4_vertices, st.seconds);
  }
  return 0;
}

} // namespace ldcmesh

#endif
