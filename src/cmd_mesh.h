// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh mesh: conforming multi-material tetrahedral mesh of a 3D label image.
#ifndef LDCMESH_CMD_MESH_H
#define LDCMESH_CMD_MESH_H

#include "cli_common.h"
#include "progress.h"
#include "cli_memory.h"

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_html_report_3.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace ldcmesh {

// --uniform, --adaptive, --tolerance E, --max-cell-size N of 'ldcmesh mesh'. The adaptive octree
// is the default: the uniform mesh (12 tets per voxel) is for comparisons and lattice studies.
struct Adaptive_options_3
{
  bool on = true, tolerance_given = false, uniform_given = false, adaptive_given = false;
  double tolerance = 0.5;
  std::size_t max_cell_size = 0;
  double volume_tolerance = 0.01;
  bool volume_tolerance_given = false;
};

template <class Value>
bool parse_adaptive_option_3(const std::string& arg, const Value& value, Adaptive_options_3& o)
{
  if(arg == "--adaptive" || arg == "--uniform") {
    (arg == "--adaptive" ? o.adaptive_given : o.uniform_given) = true;
    if(o.adaptive_given && o.uniform_given) throw Usage_error("--adaptive and --uniform exclude each other");
    o.on = arg == "--adaptive";
  }
  else if(arg == "--tolerance") {
    const std::string v = value();
    char* end = nullptr;
    o.tolerance = std::strtod(v.c_str(), &end);
    if(v.empty() || *end != '\0' || !(o.tolerance > 0)) throw Usage_error("bad --tolerance '" + v + "' (a positive number of voxels)");
    o.tolerance_given = true;
  }
  else if(arg == "--max-cell-size") o.max_cell_size = parse_positive_size(arg, value());
  else if(arg == "--volume-tolerance") {
    const std::string v = value();
    char* end = nullptr;
    o.volume_tolerance = std::strtod(v.c_str(), &end);
    if(v.empty() || *end != '\0' || !(o.volume_tolerance >= 0 && o.volume_tolerance < 1))
      throw Usage_error("bad --volume-tolerance '" + v + "' (a fraction in [0, 1), 0 for no check)");
    o.volume_tolerance_given = true;
  }
  else return false;
  return true;
}

inline void apply_adaptive_options_3(const Adaptive_options_3& o,
                                     CGAL::Labeled_dual_contouring::parameters::Named_parameters& np)
{
  if(!o.on && (o.tolerance_given || o.max_cell_size || o.volume_tolerance_given))
    throw Usage_error("--tolerance, --max-cell-size and --volume-tolerance do not apply to --uniform");
  np.adaptive(o.on);
  if(!o.on) return;
  np.approximation_error(o.tolerance).max_cell_size(o.max_cell_size).volume_tolerance(o.volume_tolerance);
}

inline void mesh_3_usage(std::ostream& out)
{
  out << "usage: ldcmesh mesh IMAGE -o OUT.{mesh,vtu,msh,inp,xdmf} [-o more] [--surface OUT.{off,ply}]\n"
         "                    [--cell-size N] [--mesh-background] [--no-qef] [--smooth N]\n"
         "                    [--tolerance E] [--max-cell-size N] [--volume-tolerance F] [--uniform]\n"
         "                    [--improve | --no-improve] [--max-memory SIZE] [--json] [--quiet] [--no-check] [--keep-invalid]\n"
         "                    [--report OUT.html]\n"
         "Tetrahedral mesh of a 3D label image: one region per label, conforming across interfaces,\n"
         "filling the voxel box with planar box faces. Label 0 is background and left out unless\n"
         "--mesh-background.\n"
         "options:\n"
         "  -o, --output OUT    .mesh (medit: tetrahedron reference = label, triangle reference = id\n"
         "                      of the label pair, listed as '# pair ID A B' comments) or .vtu (VTK,\n"
         "                      cell data 'material' and 'joe_liu'); repeatable (default: none, but one of\n"
         "                      -o / --surface is required)\n"
         "                      .msh (Gmsh 4.1, binary unless --msh-ascii), .inp (Abaqus), .xdmf\n"
         "                      (XDMF 3 + OUT.h5): groups material_<id>, interface_<a>_<b>,\n"
         "                      box_{x,y,z}{min,max} (see the user manual)\n"
         "  --msh-ascii         write .msh outputs as ASCII (default: binary)\n"
         "  --array PATH        HDF5 path of the cell array of a .dream3d IMAGE (default: the\n"
         "                      first FeatureIds array of an image data container)\n"
         "  --surface OUT       the interface triangles as .off (label pairs in trailing comments)\n"
         "                      or .ply (face properties label_a, label_b); repeatable (default none)\n"
         "  --cell-size N       finest cell edge in voxels (default 1: the finest cells are the voxels';\n"
         "                      above 1, grains thinner than a cell can be lost)\n"
         "  --mesh-background   mesh label 0 too (default off: label 0 is background)\n"
         "  --no-qef            minimizers at cell centres instead of the QEF (default: QEF)\n"
         "  --smooth N          N sweeps of quality-improving smoothing (vertex moves only, kept\n"
         "                      when all tets stay positive and the worst dihedral angle does not\n"
         "                      drop; grid points, box and triple-line vertices stay; default off)\n"
         "  --tolerance E       largest RMS distance, in voxels, from a merged cell's vertex to the\n"
         "                      interface inside it (default 0.5); cells of the adaptive octree (the\n"
         "                      default) merge only where no material's topology changes\n"
         "  --max-cell-size N   largest cell edge in voxels (default: no limit)\n"
         "  --volume-tolerance F\n"
         "                      a material of 1000 voxels or more whose mesh volume is off its voxel\n"
         "                      volume by more than F of it is meshed again with its interface cells\n"
         "                      at the finest level (default 0.01; 0: no check)\n"
         "  --uniform           one cell per voxel instead of the adaptive octree (about 12 tets per\n"
         "                      voxel against 1; default off)\n"
         "  --adaptive          the adaptive octree, which is the default\n"
         "  --improve, --no-improve\n"
         "                      quality improvement (vertex groups, smoothing, flips, edge removal:\n"
         "                      improve_tetrahedral_mesh_3) on or off (default off)\n"
         "  --max-memory SIZE   refuse, before the large allocations, when the predicted peak of the\n"
         "                      process exceeds SIZE (512M, 4G, none; default: MemAvailable)\n"
         "  --json              print the statistics as one JSON object (default: text)\n"
         "  --no-check          do not validate the mesh before writing it (by default it is\n"
         "                      validated, see 'ldcmesh check', and the verdict is reported)\n"
         "  --keep-invalid      write the mesh even when it is invalid (exit status 3 all the same;\n"
         "                      without it, the default, an invalid mesh is not written)\n"
         "  -q, --quiet         no progress display and no text report (default off; progress is\n"
         "                      shown on a terminal only)\n"
         "  --report OUT.html   a self-contained visual report: mid-plane slices of the image and\n"
         "                      of the mesh, quality histograms, materials, timings (default none)\n"
         "  -h, --help          this text\n";
}

/// --report: the page, from the validation `ldcmesh mesh` ran (the per-material topology against the
/// reference), which took `validate_seconds`.
inline void write_mesh_report(const std::string& path, const std::string& image_path,
                              const CGAL::Labeled_dual_contouring::IO::Any_label_image_3& image,
                              const CGAL::Labeled_dual_contouring::Tetrahedral_mesh_3& mesh,
                              const CGAL::Labeled_dual_contouring::Mesh_statistics_3& st,
                              const CGAL::Labeled_dual_contouring::Validation_report_3& validation,
                              double validate_seconds, Progress_display& display)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  std::visit([&](const auto& im) {
    display.begin("report");
    const std::function<void(double)> progress = display.reporter("report");
    write_atomically(path, [&](std::ostream& s) {
      LDC::IO::write_html_report_3(s, im, mesh, st, validation, "ldcmesh mesh " + image_path,
                                   {{"validation", validate_seconds}}, progress);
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
  IO::Mesh_write_options write_options;
  IO::Read_options read_options;
  Adaptive_options_3 adaptive;
  bool improve = false;
  bool validate = true, keep_invalid = false;
  std::string html_report;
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
      if(!IO::is_tetrahedral_mesh_output(out)) {
        if(ends_with_nocase(out, ".xdmf"))
          throw Usage_error("output '" + out + "': XDMF output was not compiled in (libhdf5 not found)");
        throw Usage_error("output '" + out + "' must end in .mesh, .vtu, .msh, .inp or .xdmf (surfaces: --surface)");
      }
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
    else if(arg == "--msh-ascii") write_options.msh_binary = false;
    else if(arg == "--array") read_options.array_path = value();
    else if(arg == "--max-memory") { max_memory = parse_memory_size(arg, value()); max_memory_given = true; }
    else if(arg == "--mesh-background") background = true;
    else if(arg == "--no-qef") qef = false;
    else if(parse_adaptive_option_3(arg, value, adaptive)) {}
    else if(arg == "--improve") improve = true;
    else if(arg == "--no-improve") improve = false;
    else if(arg == "--json") json = true;
    else if(arg == "--quiet" || arg == "-q") quiet = true;
    else if(arg == "--no-check") validate = false;
    else if(arg == "--keep-invalid") keep_invalid = true;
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
  if(!read_options.array_path.empty() && !ends_with_nocase(image_path, ".dream3d"))
    throw Usage_error("--array applies to .dream3d images only");
  display.begin("read");
  const IO::Any_label_image_3 image = IO::read_label_image(image_path, with_progress(display, "read", read_options));
  display.end();
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto np = LDC::parameters::cell_size(cell_size).mesh_background(background).use_qef(qef);
  if(smooth > 0) np.smoothing_iterations(int(smooth));
  apply_adaptive_options_3(adaptive, np);
  if(cell_size > 1)
    std::cerr << "ldcmesh mesh: warning: --cell-size " << cell_size << " subsamples the image; grains thinner than "
              << cell_size << " voxels can be lost (at --cell-size 1 the adaptive octree coarsens without losing any)\n";
  np.improve_quality(improve);
  attach_progress(display, np);
  const std::size_t in_use = resident_memory_bytes();
  if(!max_memory_given) max_memory = available_memory_bytes();
  np.max_memory(mesher_memory_budget(image_path, max_memory, in_use));
  LDC::Mesh_statistics_3 st;
  const bool report = json || !quiet || !html_report.empty();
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

  // Tests of the refusal below need an invalid mesh, which the mesher does not make.
  if(const char* fault = std::getenv("LDCMESH_INJECT_FAULT"))
    if(std::string(fault) == "flip-tet") std::swap(mesh.tetrahedra[0][0], mesh.tetrahedra[0][1]);
  // Validate before writing: the topology promise is checked on every mesh that leaves.
  // One validation serves the verdict and the --report page.
  LDC::Validation_report_3 vr;
  double vs = 0;
  auto run_validation = [&] {
    const auto tv = std::chrono::steady_clock::now();
    display.begin("validate");
    vr = std::visit([&](const auto& im) {
      // Our own lattice mesh (smoothing keeps grid points and locality): all checks, as the
      // file's generator line promises; an improved mesh has its vertices moved off the lattice.
      auto vnp = LDC::parameters::cell_size(cell_size).mesh_background(background).lattice_checks(!improve).adaptive(adaptive.on);
      return LDC::validate_tetrahedral_mesh_3(mesh, im, attach_progress(display, vnp));
    }, image);
    display.end();
    vs = std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
  };
  bool valid = true;
  std::string verdict_text, verdict_json;
  if(validate) {
    run_validation();
    valid = vr.ok();
    verdict_text = "validation: " + std::string(valid ? "VALID" : "INVALID") + " (" + std::to_string(vs) + " s)\n";
    if(!valid) verdict_text += vr.text();
    verdict_json = "\"validation\": " + vr.json() + ", \"validation_seconds\": " + std::to_string(vs);
    if(!valid && !keep_invalid) {
      std::cerr << "ldcmesh mesh: " << image_path << ": the mesh is INVALID (" << vr.number_of_failures()
                << " failures); nothing written (--keep-invalid writes it anyway)\n";
      if(json) std::cout << "{" << verdict_json << "}\n";
      else std::cout << vr.text();
      return 3;
    }
  }

  const auto t1 = std::chrono::steady_clock::now();
  // The mesher's own lattice mesh: `ldcmesh check` runs its lattice checks on it too; an
  // improved mesh has its vertices moved off the lattice.
  write_options.generator = improve ? "ldcmesh improved" : adaptive.on ? "ldcmesh lattice adaptive" : "ldcmesh lattice";
  {
    std::size_t total = 0, done = 0;
    for(const std::string& out : outputs) total += estimated_output_bytes(out, mesh);
    for(const std::string& out : surfaces) total += estimated_output_bytes(out, mesh);
    display.begin("write");
    // XDMF is two files (.xdmf + .h5), each written atomically, first: if it fails nothing else is written.
    for(const std::string& out : outputs)
      if(ends_with_nocase(out, ".xdmf")) {
        IO::write_tetrahedral_mesh_3(out, mesh, write_options);
        done += estimated_output_bytes(out, mesh);
      }
    // The others all or none (a full disk on the last one removes the others).
    std::vector<std::string> rest;
    for(const std::string& out : outputs)
      if(!ends_with_nocase(out, ".xdmf")) rest.push_back(out);
    rest.insert(rest.end(), surfaces.begin(), surfaces.end());
    write_meshes_atomically(display, rest, mesh, write_options, done, total);
    display.end();
  }
  if(report) {
    st.stage_seconds.insert(st.stage_seconds.begin(), {"read", read_seconds});
    st.estimated_peak_bytes += in_use; // the process's peak, as --max-memory sees it
    st.stage_seconds.emplace_back("write", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    if(json) {
      std::ostringstream js;
      LDC::write_statistics_json(js, st);
      std::string j = js.str();
      const std::size_t close = j.rfind('}');
      if(validate && close != std::string::npos) j.insert(close, ", " + verdict_json);
      std::cout << j;
    } else if(!quiet) {
      LDC::write_statistics_text(std::cout, st);
      std::cout << verdict_text;
    }
  }
  if(!html_report.empty()) {
    if(!validate) run_validation(); // --no-check: the page still shows the topology per material
    write_mesh_report(html_report, image_path, image, mesh, st, vr, vs, display);
  }
  return valid ? 0 : 3;
}

} // namespace ldcmesh

#endif
