// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh mesh: conforming multi-material tetrahedral mesh of a 3D label image.
#ifndef LDCMESH_CMD_MESH_H
#define LDCMESH_CMD_MESH_H

#include "cli_common.h"
#include "progress.h"

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_html_report_3.h>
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
         "                    [--json] [--quiet] [--report OUT.html]\n"
         "Tetrahedral mesh of a 3D label image: one region per label, conforming across interfaces,\n"
         "filling the voxel box with planar box faces. Label 0 is background and left out unless\n"
         "--mesh-background.\n"
         "options:\n"
         "  -o, --output OUT    .mesh (medit: tetrahedron reference = label, triangle reference = id\n"
         "                      of the label pair, listed as '# pair ID A B' comments) or .vtu (VTK,\n"
         "                      cell data 'material' and 'joe_liu'); repeatable (default: none, but one of\n"
         "                      -o / --surface is required)\n"
         "  --surface OUT       the interface triangles as .off (label pairs in trailing comments)\n"
         "                      or .ply (face properties label_a, label_b); repeatable (default none)\n"
         "  --cell-size N       leaf cell edge in voxels (default 1: every voxel centre is a vertex;\n"
         "                      above 1, grains thinner than a cell can be lost)\n"
         "  --mesh-background   mesh label 0 too (default off: label 0 is background)\n"
         "  --no-qef            minimizers at cell centres instead of the QEF (default: QEF)\n"
         "  --smooth N          N sweeps of quality-improving smoothing (vertex moves only, kept\n"
         "                      when all tets stay positive and the worst dihedral angle does not\n"
         "                      drop; grid points, box and triple-line vertices stay; default off)\n"
         "  --json              print the statistics as one JSON object (default: text)\n"
         "  -q, --quiet         no progress display and no text report (default off; progress is\n"
         "                      shown on a terminal only)\n"
         "  --report OUT.html   a self-contained visual report: mid-plane slices of the image and\n"
         "                      of the mesh, quality histograms, materials, timings (default none)\n"
         "  -h, --help          this text\n";
}

/// A rough size of `path` for the write stage's progress (ASCII figures; binary formats are smaller,
/// which only makes the estimate of the time left pessimistic).
inline std::size_t estimated_output_bytes(const std::string& path, const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& m)
{
  if(ends_with_nocase(path, ".off") || ends_with_nocase(path, ".ply"))
    return 40 * m.points.size() + 30 * m.interface_triangles.size();
  if(ends_with_nocase(path, ".vtu")) return 24 * m.points.size() + 33 * m.tetrahedra.size();
  return 45 * m.points.size() + 38 * m.tetrahedra.size() + 32 * m.interface_triangles.size();
}

/// --report: validates the mesh (the per-material topology against the reference) and writes the page.
inline void write_mesh_report(const std::string& path, const std::string& image_path,
                              const CGAL::Labeled_dual_contouring::IO::Any_label_image_3& image,
                              const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& mesh,
                              const CGAL::Labeled_dual_contouring::Mesh_statistics_3& st,
                              const CGAL::Labeled_dual_contouring::parameters::Named_parameters& np,
                              Progress_display& display)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  std::visit([&](const auto& im) {
    const auto t0 = std::chrono::steady_clock::now();
    display.begin("validate");
    const LDC::Validation_report_3 validation = LDC::validate_tetrahedral_mesh_3(mesh, im, np);
    const double validate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    display.begin("report");
    write_atomically(path, [&](std::ostream& s) {
      LDC::IO::write_html_report_3(s, im, mesh, st, validation, "ldcmesh mesh " + image_path,
                                   {{"validation (for this report)", validate_seconds}});
    });
    display.end();
  }, image);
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
  std::string html_report;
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
    else if(arg == "--mesh-background") background = true;
    else if(arg == "--no-qef") qef = false;
    else if(arg == "--json") json = true;
    else if(arg == "--quiet" || arg == "-q") quiet = true;
    else if(arg == "--report") {
      html_report = value();
      if(!ends_with_nocase(html_report, ".html")) throw Usage_error("report '" + html_report + "' must end in .html");
    }
    else if(!arg.empty() && arg[0] == '-') throw Usage_error("unknown option '" + arg + "' (try 'ldcmesh mesh --help')");
    else if(image_path.empty()) image_path = arg;
    else throw Usage_error("more than one image given ('" + image_path + "' and '" + arg + "')");
  }
  if(image_path.empty()) throw Usage_error("no image given (try 'ldcmesh mesh --help')");
  if(outputs.empty() && surfaces.empty()) throw Usage_error("no output given (-o OUT.mesh or OUT.vtu, --surface OUT.off or OUT.ply)");
  for(const std::string& out : outputs) check_writable(out);
  for(const std::string& out : surfaces) check_writable(out);
  if(!html_report.empty()) check_writable(html_report);

  // Progress on a terminal only, for stages that run longer than a second (progress.h).
  Progress_display display("ldcmesh mesh", !quiet);
  const auto t0 = std::chrono::steady_clock::now();
  display.begin("read");
  const IO::Any_label_image_3 image = IO::read_label_image(image_path);
  display.end();
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto np = LDC::parameters::cell_size(cell_size).mesh_background(background).use_qef(qef);
  if(smooth > 0) np.smoothing_iterations(int(smooth));
  if(display.enabled()) np.progress(display.callback());
  LDC::Mesh_statistics_3 st;
  const bool report = json || !quiet || !html_report.empty();
  if(report) np.statistics(&st);
  LDC::Tetrahedral_mesh_3 mesh = std::visit([&](const auto& im) {
    try {
      return LDC::labeled_dual_contouring_3(im, np);
    } catch(const std::invalid_argument& e) {
      throw std::runtime_error(image_path + ": " + e.what());
    }
  }, image);
  if(mesh.tetrahedra.empty()) throw std::runtime_error(image_path + ": nothing to mesh (only background)");

  const auto t1 = std::chrono::steady_clock::now();
  {
    std::size_t total = 0, done = 0;
    for(const std::string& out : outputs) total += estimated_output_bytes(out, mesh);
    for(const std::string& out : surfaces) total += estimated_output_bytes(out, mesh);
    auto write = [&](const std::string& out) {
      write_atomically(out, [&](std::ostream& s) {
        write_with_progress(s, display, "write", done, total, [&](std::ostream& o) { IO::write_tetrahedral_mesh_3(o, out, mesh); });
      });
      done += estimated_output_bytes(out, mesh);
    };
    display.begin("write");
    for(const std::string& out : outputs) write(out);
    for(const std::string& out : surfaces) write(out);
    display.end();
  }
  if(report) {
    st.stage_seconds.insert(st.stage_seconds.begin(), {"read", read_seconds});
    st.stage_seconds.emplace_back("write", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    if(json) LDC::write_statistics_json(std::cout, st);
    else if(!quiet) LDC::write_statistics_text(std::cout, st);
  }
  if(!html_report.empty()) write_mesh_report(html_report, image_path, image, mesh, st, np, display);
  return 0;
}

} // namespace ldcmesh

#endif
