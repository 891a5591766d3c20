// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh mesh2d: triangle mesh of a 2D label image (hybrid quadtree dual contouring).
#ifndef LDCMESH_CMD_MESH_2_H
#define LDCMESH_CMD_MESH_2_H

#include "cli_common.h"
#include "progress.h"
#include "cli_memory.h"

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/validate_triangle_mesh_2.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace ldcmesh {

inline void mesh_2_usage(std::ostream& out)
{
  out << "usage: ldcmesh mesh2d IMAGE -o OUT.{mesh,vtu,svg} [-o more] [--cell-size N]\n"
         "                      [--adaptive [--max-cell-size N] [--tolerance E]] [--mesh-background]\n"
         "                      [--no-qef] [--improve] [--validate] [--max-memory SIZE] [--json]\n"
         "Triangle mesh of a 2D label image (nz = 1): one region per label, conforming across\n"
         "interfaces, filling the pixel rectangle. Label 0 is background and left out unless\n"
         "--mesh-background.\n"
         "options:\n"
         "  -o, --output OUT    output file, by extension: .mesh (medit, Dimension 2; triangle\n"
         "                      reference = label, edge reference = id of the label pair), .vtu\n"
         "                      (VTK, label as cell data 'material'), .svg (picture); repeatable;\n"
         "                      required (no default)\n"
         "  --cell-size N       leaf cell edge in pixels (default 1: every pixel centre is a vertex)\n"
         "  --adaptive          coarsen a 2:1 balanced quadtree where no label's topology changes\n"
         "                      (default off)\n"
         "  --max-cell-size N   largest adaptive cell, in pixels (default 16 x cell size; rounded\n"
         "                      down to cell size times a power of two)\n"
         "  --tolerance E       largest RMS distance, in pixels, from a merged cell's vertex to the\n"
         "                      interface inside it (default 0.5)\n"
         "  --mesh-background   mesh label 0 too (default off: label 0 is background)\n"
         "  --no-qef            minimizers at cell centres instead of the QEF (default: QEF)\n"
         "  --improve, --no-improve\n"
         "                      quality improvement (edge flips inside a material, smoothing along\n"
         "                      interfaces and sides, then where those leave a triangle under 20\n"
         "                      degrees contractions, edge splits and moves onto interface or side\n"
         "                      segments: improve_triangle_mesh_2) on or off (default off)\n"
         "  --validate          check the mesh (orientation, conformity, interfaces, topology per\n"
         "                      label against the image); exit 1 if it fails (default off)\n"
         "  --max-memory SIZE   refuse, before the large allocations, when the predicted peak of the\n"
         "                      process exceeds SIZE (512M, 4G, none; default: MemAvailable)\n"
         "  --json              print the statistics as one JSON object (default: text)\n"
         "  -h, --help          this text\n";
}

namespace mesh_2_internal {

inline std::string num(double x)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

} // namespace mesh_2_internal

inline int cmd_mesh_2(int argc, char** argv)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  namespace IO = CGAL::Labeled_dual_contouring::IO;
  using namespace mesh_2_internal;
  std::string image_path;
  std::vector<std::string> outputs;
  std::size_t cell_size = 1, max_cell_size = 0;
  bool adaptive = false, background = false, json = false, qef = true, validate = false, improve = false;
  bool max_memory_given = false, tolerance_given = false;
  double tolerance = 0.5;
  std::size_t max_memory = 0;
  for(int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> const char* {
      if(a + 1 >= argc) throw Usage_error(arg + " expects a value");
      return argv[++a];
    };
    if(arg == "--help" || arg == "-h") { mesh_2_usage(std::cout); return 0; }
    else if(arg == "-o" || arg == "--output") {
      const std::string out = value();
      if(!ends_with_nocase(out, ".mesh") && !ends_with_nocase(out, ".vtu") && !ends_with_nocase(out, ".svg"))
        throw Usage_error("output '" + out + "' must end in .mesh, .vtu or .svg");
      outputs.push_back(out);
    }
    else if(arg == "--cell-size") cell_size = parse_positive_size(arg, value());
    else if(arg == "--max-cell-size") max_cell_size = parse_positive_size(arg, value());
    else if(arg == "--tolerance") { tolerance = parse_positive_double(arg, value()); tolerance_given = true; }
    else if(arg == "--max-memory") { max_memory = parse_memory_size(arg, value()); max_memory_given = true; }
    else if(arg == "--adaptive") adaptive = true;
    else if(arg == "--mesh-background") background = true;
    else if(arg == "--no-qef") qef = false;
    else if(arg == "--validate") validate = true;
    else if(arg == "--improve") improve = true;
    else if(arg == "--no-improve") improve = false;
    else if(arg == "--json") json = true;
    else if(!arg.empty() && arg[0] == '-') throw Usage_error("unknown option '" + arg + "' (try 'ldcmesh mesh2d --help')");
    else if(image_path.empty()) image_path = arg;
    else throw Usage_error("more than one image given ('" + image_path + "' and '" + arg + "')");
  }
  if(image_path.empty()) throw Usage_error("no image given (try 'ldcmesh mesh2d --help')");
  if(outputs.empty()) throw Usage_error("no output given (-o OUT.mesh, OUT.vtu or OUT.svg)");
  if(max_cell_size != 0 && !adaptive) throw Usage_error("--max-cell-size needs --adaptive");
  if(tolerance_given && !adaptive) throw Usage_error("--tolerance needs --adaptive");
  for(const std::string& out : outputs) check_writable(out);
  if(adaptive && max_cell_size == 0) max_cell_size = 16 * cell_size;
  if(adaptive && max_cell_size < cell_size)
    throw Usage_error("--max-cell-size " + std::to_string(max_cell_size) + " is below --cell-size " + std::to_string(cell_size));

  Progress_display display("ldcmesh mesh2d", true);
  display.begin("read");
  const IO::Any_label_image_3 image = IO::read_label_image(image_path, with_progress(display, "read", IO::Read_options()));
  display.begin("mesh");
  auto np = LDC::parameters::cell_size(cell_size).mesh_background(background).use_qef(qef).improve_quality(improve);
  if(adaptive) np.max_cell_size(max_cell_size).approximation_error(tolerance);
  const std::size_t in_use = resident_memory_bytes();
  if(!max_memory_given) max_memory = available_memory_bytes();
  np.max_memory(mesher_memory_budget(image_path, max_memory, in_use));
  LDC::Mesh_statistics_2 st;
  np.statistics(&st);
  attach_progress(display, np);
  LDC::Triangle_mesh_2 mesh;
  LDC::Triangle_mesh_2_report report;
  std::array<std::size_t, 2> dims{0, 0};
  std::array<double, 2> spacing{1, 1};
  std::visit([&](const auto& im) {
    const auto& d = im.dimensions();
    if(d[2] != 1)
      throw std::runtime_error(image_path + ": a 3D image (" + std::to_string(d[0]) + " x " + std::to_string(d[1]) +
                               " x " + std::to_string(d[2]) + "); mesh2d needs nz = 1 (use 'ldcmesh mesh')");
    const auto img = LDC::to_labeled_image_2(im);
    dims = {d[0], d[1]};
    spacing = img.spacing();
    try {
      mesh = LDC::labeled_dual_contouring_2(img, np);
    } catch(const std::invalid_argument& e) {
      throw std::runtime_error(image_path + ": " + e.what());
    } catch(const LDC::Memory_limit_error& e) {
      throw memory_refusal(image_path, e, in_use);
    }
    if(validate) {
      display.begin("validate");
      report = LDC::validate_triangle_mesh_2(mesh, img, np);
    }
  }, image);
  if(mesh.triangles.empty()) throw std::runtime_error(image_path + ": nothing to mesh (only background)");

  display.end();
  {
    // All outputs or none (a full disk on the last one removes the others).
    const std::size_t out_bytes = 40 * mesh.points.size() + 30 * mesh.triangles.size() + 20 * mesh.interface_segments.size();
    std::size_t written = 0;
    std::vector<std::pair<std::string, std::function<void(std::ostream&)>>> writes;
    for(const std::string& out : outputs)
      writes.emplace_back(out, [&, out](std::ostream& s0) {
        write_with_progress(s0, display, "write", written, out_bytes * outputs.size(), [&](std::ostream& s) {
          if(ends_with_nocase(out, ".mesh")) IO::write_medit_2(s, mesh);
          else if(ends_with_nocase(out, ".vtu")) IO::write_vtu_2(s, mesh);
          else IO::write_svg_2(s, mesh);
        });
        written += out_bytes;
      });
    display.begin("write");
    IO::internal::write_all_atomically(writes);
    display.end();
  }

  static const char* const bins[] = {"0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9"};
  std::ostringstream o;
  if(json) {
    o << "{\"file\": " << json_string(image_path) << ", \"dimensions\": [" << dims[0] << ", " << dims[1] << "]"
      << ", \"cell_size\": " << cell_size << ", \"adaptive\": " << (adaptive ? "true" : "false")
      << ", \"max_cell_size\": " << (adaptive ? max_cell_size : cell_size)
      << ", \"tolerance\": " << (adaptive ? num(tolerance) : std::string("null"))
      << ", \"mesh_background\": " << (background ? "true" : "false") << ", \"improved\": " << (improve ? "true" : "false")
      << ", \"vertices\": " << st.vertices << ", \"triangles\": " << st.triangles
      << ", \"interface_segments\": " << st.interface_segments << ", \"materials\": " << st.materials
      << ", \"leaf_quads\": " << st.leaf_quads << ", \"finest_leaf_quads\": " << st.finest_leaf_quads
      << ", \"largest_leaf\": " << st.coarsest_leaf_size << ", \"coarse_interface_leaves\": " << st.coarse_interface_leaves
      << ", \"pad_cells\": " << st.pad_cells
      << ", \"split_quads\": " << st.split_quads << ", \"ambiguous_cells\": " << st.ambiguous_cells()
      << ", \"cells_by_case\": {";
    for(std::size_t c = 0; c < LDC::number_of_quad_cases_2; ++c)
      o << (c ? ", " : "") << "\"" << LDC::quad_case_name(LDC::Quad_case_2(c)) << "\": " << st.cells_by_case[c];
    o << "}, \"aspect_ratio\": {\"worst\": " << num(st.worst_aspect_ratio) << ", \"mean\": " << num(st.mean_aspect_ratio)
      << ", \"best\": " << num(st.best_aspect_ratio) << ", \"histogram\": [";
    for(std::size_t b = 0; b < 10; ++b) o << (b ? ", " : "") << st.aspect_histogram[b];
    o << "]}, \"min_angle_deg\": {\"worst\": " << num(st.worst_min_angle) << ", \"mean\": " << num(st.mean_min_angle)
      << "}, \"minimizers_reset\": " << st.minimizers_reset << ", \"seconds\": " << num(st.seconds);
    if(validate) o << ", \"valid\": " << (report.ok() ? "true" : "false") << ", \"errors\": " << report.number_of_errors;
    o << ", \"outputs\": [";
    for(std::size_t k = 0; k < outputs.size(); ++k) o << (k ? ", " : "") << json_string(outputs[k]);
    o << "]}\n";
  } else {
    o << "image:        " << image_path << " (" << dims[0] << " x " << dims[1] << " pixels, spacing "
      << num(spacing[0]) << " " << num(spacing[1]) << ")\n"
      << "quadtree:     " << st.leaf_quads << " leaves (" << st.finest_leaf_quads << " at cell size " << cell_size
      << ", largest " << st.coarsest_leaf_size << " px, " << st.coarse_interface_leaves << " coarse with a label change), "
      << st.pad_cells << " pad cells\n"
      << "cases:       ";
    for(std::size_t c = 0; c < LDC::number_of_quad_cases_2; ++c)
      o << " " << LDC::quad_case_name(LDC::Quad_case_2(c)) << ": " << st.cells_by_case[c];
    o << "\nambiguous:    " << st.ambiguous_cells() << " cells, split into " << 2 * st.split_quads << " triangles\n"
      << "mesh:         " << st.vertices << " vertices, " << st.triangles << " triangles, " << st.interface_segments
      << " interface segments, " << st.materials << " materials\n"
      << "aspect ratio: worst " << num(st.worst_aspect_ratio) << ", mean " << num(st.mean_aspect_ratio) << ", best "
      << num(st.best_aspect_ratio) << " (2 r_in / r_out)\n"
      << "min angle:    worst " << num(st.worst_min_angle) << ", mean " << num(st.mean_min_angle) << " degrees"
      << (improve ? " (improved)" : "") << "\n"
      << "histogram:   ";
    for(std::size_t b = 0; b < 10; ++b) o << " [" << bins[b] << ",): " << st.aspect_histogram[b];
    o << "\ntime:         " << num(st.seconds) << " s\n";
    if(validate) o << "validation:   " << (report.ok() ? "ok" : report.summary()) << "\n";
    for(const std::string& out : outputs) o << "wrote:        " << out << "\n";
  }
  std::cout << o.str() << std::flush;
  if(validate && !report.ok()) {
    std::cerr << "ldcmesh mesh2d: the mesh failed validation (" << report.number_of_errors << " errors)\n";
    return 1;
  }
  return 0;
}

} // namespace ldcmesh

#endif
