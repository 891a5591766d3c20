// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh mesh: conforming multi-material tetrahedral mesh of a 3D label image.
#ifndef LDCMESH_CMD_MESH_H
#define LDCMESH_CMD_MESH_H

#include "cli_common.h"
#include "cli_memory.h"

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <variant>
#include <vector>

namespace ldcmesh {

inline void mesh_3_usage(std::ostream& out)
{
  out << "usage: ldcmesh mesh IMAGE -o OUT.{mesh,vtu} [-o more] [--surface OUT.{off,ply}]\n"
         "                    [--cell-size N] [--mesh-background] [--no-qef] [--smooth N]\n"
         "                    [--max-memory SIZE] [--json] [--quiet]\n"
         "Tetrahedral mesh of a 3D label image: one region per label, conforming across interfaces,\n"
         "filling the voxel box with planar box faces. Label 0 is background and left out unless\n"
         "--mesh-background.\n"
         "options:\n"
         "  -o OUT              .mesh (medit: tetrahedron reference = label, triangle reference = id\n"
         "                      of the label pair, listed as '# pair ID A B' comments) or .vtu (VTK,\n"
         "                      cell data 'material' and 'joe_liu'); repeatable\n"
         "  --surface OUT       the interface triangles as .off (label pairs in trailing comments)\n"
         "                      or .ply (face properties label_a, label_b); repeatable\n"
         "  --cell-size N       leaf cell edge in voxels (default 1: every voxel centre is a vertex;\n"
         "                      above 1, grains thinner than a cell can be lost)\n"
         "  --mesh-background   mesh label 0 too\n"
         "  --no-qef            minimizers at cell centres instead of the QEF\n"
         "  --smooth N          N sweeps of quality-improving smoothing (vertex moves only, kept\n"
         "                      when all tets stay positive and the worst dihedral angle does not\n"
         "                      drop; grid points, box and triple-line vertices stay; default off)\n"
         "  --max-memory SIZE   refuse, before the large allocations, when the predicted peak of the\n"
         "                      process exceeds SIZE (512M, 4G, none; default: MemAvailable)\n"
         "  --json              print the statistics as one JSON object\n"
         "  --quiet             no progress display and no text report\n";
}

inline int cmd_mesh(int argc, char** argv)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  namespace IO = CGAL::Labeled_dual_contouring::IO;
  std::string image_path;
  std::vector<std::string> outputs, surfaces;
  std::size_t cell_size = 1;
  std::size_t smooth = 0;
  bool background = false, json = false, qef = true, quiet = false;
  bool max_memory_given = false;
  std::size_t max_memory = 0;
  for(int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> const char* {
      if(a + 1 >= argc) throw Usage_error(arg + " expects a value");
      return argv[++a];
    };
    if(arg == "--help" || arg == "-h") { mesh_3_usage(std::cout); return 0; }
    else if(arg == "-o" || arg == "--output") {
      const std::string out = value();
      if(!ends_with_nocase(out, ".mesh") && !ends_with_nocase(out, ".vtu"))
        throw Usage_error("output '" + out + "' must end in .mesh or .vtu (surfaces: --surface)");
      outputs.push_back(out);
    }
    else if(arg == "--surface") {
      const std::string out = value();
      if(!ends_with_nocase(out, ".off") && !ends_with_nocase(out, ".ply"))
        throw Usage_error("surface output '" + out + "' must end in .off or .ply");
      surfaces.push_back(out);
    }
    else if(arg == "--cell-size") cell_size = parse_positive_size(arg, value());
    else if(arg == "--smooth") smooth = parse_positive_size(arg, value());
    else if(arg == "--max-memory") { max_memory = parse_memory_size(arg, value()); max_memory_given = true; }
    else if(arg == "--mesh-background") background = true;
    else if(arg == "--no-qef") qef = false;
    else if(arg == "--json") json = true;
    else if(arg == "--quiet" || arg == "-q") quiet = true;
    else if(!arg.empty() && arg[0] == '-') throw Usage_error("unknown option '" + arg + "' (try 'ldcmesh mesh --help')");
    else if(image_path.empty()) image_path = arg;
    else throw Usage_error("more than one image given ('" + image_path + "' and '" + arg + "')");
  }
  if(image_path.empty()) throw Usage_error("no image given (try 'ldcmesh mesh --help')");
  if(outputs.empty() && surfaces.empty()) throw Usage_error("no output given (-o OUT.mesh or OUT.vtu, --surface OUT.off or OUT.ply)");
  for(const std::string& out : outputs) check_writable(out);
  for(const std::string& out : surfaces) check_writable(out);

  // Progress on stderr, one line rewritten in place, for stages that run longer than a second.
  std::string shown;
  auto progress = [&](const std::string& stage, double f) {
    std::fprintf(stderr, "\rldcmesh mesh: %-12s %3d%%", stage.c_str(), int(f * 100 + 0.5));
    if(f >= 1) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    shown = stage;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const IO::Any_label_image_3 image = IO::read_label_image(image_path);
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto np = LDC::parameters::cell_size(cell_size).mesh_background(background).use_qef(qef);
  if(smooth > 0) np.smoothing_iterations(int(smooth));
  if(!quiet) np.progress(progress);
  const std::size_t in_use = resident_memory_bytes();
  if(!max_memory_given) max_memory = available_memory_bytes();
  np.max_memory(mesher_memory_budget(image_path, max_memory, in_use));
  LDC::Mesh_statistics_3 st;
  const bool report = json || !quiet;
  if(report) np.statistics(&st);
  LDC::Tetrahedral_mesh_3 mesh = std::visit([&](const auto& im) {
    try {
      return LDC::labeled_dual_contouring_3(im, np);
    } catch(const std::invalid_argument& e) {
      throw std::runtime_error(image_path + ": " + e.what());
    } catch(const LDC::Memory_limit_error& e) {
      throw memory_refusal(image_path, e, in_use);
    }
  }, image);
  if(mesh.tetrahedra.empty()) throw std::runtime_error(image_path + ": nothing to mesh (only background)");

  const auto t1 = std::chrono::steady_clock::now();
  {
    // All outputs or none (a full disk on the last one removes the others).
    std::vector<std::pair<std::string, std::function<void(std::ostream&)>>> writes;
    for(const std::string& out : outputs) writes.emplace_back(out, [&mesh, out](std::ostream& s) { IO::write_tetrahedral_mesh_3(s, out, mesh); });
    for(const std::string& out : surfaces) writes.emplace_back(out, [&mesh, out](std::ostream& s) { IO::write_tetrahedral_mesh_3(s, out, mesh); });
    IO::internal::write_all_atomically(writes);
  }
  if(report) {
    st.stage_seconds.insert(st.stage_seconds.begin(), {"read", read_seconds});
    st.estimated_peak_bytes += in_use; // the process's peak, as --max-memory sees it
    st.stage_seconds.emplace_back("write", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    if(json) LDC::write_statistics_json(std::cout, st);
    else LDC::write_statistics_text(std::cout, st);
  }
  return 0;
}

} // namespace ldcmesh

#endif
