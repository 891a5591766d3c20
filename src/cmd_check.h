// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef LDCMESH_CMD_CHECK_H
#define LDCMESH_CMD_CHECK_H

// ldcmesh check MESH IMAGE: validates a tetrahedral mesh against the label image it came from.

#include "cli_common.h"
#include "progress.h"

#include <CGAL/Labeled_dual_contouring/IO/read_medit_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#if __has_include(<CGAL/Labeled_dual_contouring/IO/read_label_image.h>)
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#define LDCMESH_CHECK_HAS_READ_LABEL_IMAGE 1
#else
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_dual_contouring/Image_3_oracle.h>
#endif

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <variant>
#include <vector>

namespace ldcmesh {

inline void check_usage(std::ostream& out)
{
  out << "usage: ldcmesh check MESH.mesh IMAGE [options]\n"
         "Validates a medit tetrahedral mesh against its label image: orientation, conformity,\n"
         "manifoldness, topology per material against the reference, lost grains, interfaces.\n"
         "Exit status 0 if the mesh is valid, 1 if not.\n"
         "options:\n"
         "  --json                   print the report as JSON (default: text)\n"
         "  --mesh-background        label 0 is a material (default: when the mesh has tets of label 0)\n"
         "  --no-mesh-background     label 0 is background (default: from the mesh, as above)\n"
         "  --cell-size N            the cell size the mesh was made with (default 1)\n"
         "  --lattice                also the checks that hold for ldcmesh's own lattice meshes only\n"
         "                           (locality, grains at grid points, interface convention); default:\n"
         "                           when the file has the line '# generator ldcmesh lattice'\n"
         "  --no-lattice             the mesher-neutral checks only, whatever the file says (default off)\n"
         "  --adaptive               the mesh was made with --adaptive (locality grows with element size);\n"
         "                           default: when the file's generator line says adaptive\n"
         "  --timings                the time of reading and of each validation stage, on stderr (default off)\n"
         "  -h, --help               this text\n";
}

inline int cmd_check(int argc, char** argv)
{
  namespace LDC = CGAL::Labeled_dual_contouring;
  std::vector<std::string> files;
  bool json = false;
  int background = -1; // -1: from the mesh
  std::size_t cell_size = 1;
  int lattice = -1; // -1: from the file's '# generator' line
  bool adaptive = false;
  bool timings = false;
  for(int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if(a == "--help" || a == "-h") {
      check_usage(std::cout);
      return 0;
    } else if(a == "--json") json = true;
    else if(a == "--mesh-background") background = 1;
    else if(a == "--no-mesh-background") background = 0;
    else if(a == "--lattice") lattice = 1;
    else if(a == "--timings") timings = true;
    else if(a == "--no-lattice") lattice = 0;
    else if(a == "--adaptive") adaptive = true;
    else if(a == "--cell-size") {
      if(i + 1 >= argc) throw Usage_error("--cell-size needs a value");
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if(*end != '\0' || v < 1) throw Usage_error(std::string("bad --cell-size '") + argv[i] + "'");
      cell_size = std::size_t(v);
    } else if(!a.empty() && a[0] == '-') throw Usage_error("unknown option '" + a + "'");
    else files.push_back(a);
  }
  if(files.size() != 2) throw Usage_error("expected MESH and IMAGE (see 'ldcmesh check --help')");

  const auto t0 = std::chrono::steady_clock::now();
  Progress_display display("ldcmesh check", true);
  display.begin("read mesh");
  LDC::IO::Medit_read_info_3 info;
  auto reading = LDC::parameters::default_values();
  LDC::Tetrahedral_mesh_3 mesh = LDC::IO::read_medit_mesh_3(files[0], &info, attach_progress(display, reading));
  display.end();
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bool mesh_background = background == 1;
  if(background < 0)
    for(std::uint32_t m : mesh.tetrahedron_materials)
      if(m == 0) { mesh_background = true; break; }
  const bool from_ldcmesh = info.generator.rfind("ldcmesh", 0) == 0 && info.generator.find("lattice") != std::string::npos;
  const bool lattice_checks = lattice < 0 ? from_ldcmesh : lattice == 1;
  adaptive = adaptive || (from_ldcmesh && info.generator.find("adaptive") != std::string::npos);
  auto np = LDC::parameters::mesh_background(mesh_background).cell_size(cell_size).lattice_checks(lattice_checks).adaptive(adaptive);
  attach_progress(display, np);

  auto run = [&](const auto& oracle) {
    std::vector<std::string> notes;
    if(!info.has_pair_map) {
      std::array<double, 3> lo, hi;
      for(int d = 0; d < 3; ++d) {
        lo[d] = oracle.origin()[d] - 0.5 * oracle.spacing()[d];
        hi[d] = oracle.origin()[d] + (double(oracle.dimensions()[d]) - 0.5) * oracle.spacing()[d];
      }
      const std::size_t orphans = LDC::IO::rebuild_triangle_pairs_3(mesh, lo, hi);
      notes.push_back("the mesh has no '# pair ID A B' lines: interface pairs rebuilt from the adjacent tetrahedra"
                      + (orphans ? " (" + std::to_string(orphans) + " triangles bound no tetrahedron)" : std::string()));
    }
    display.begin("validate");
    LDC::Validation_report_3 report = LDC::validate_tetrahedral_mesh_3(mesh, oracle, np);
    display.end();
    if(timings) {
      std::cerr << "read_mesh " << read_seconds << " s\n";
      for(const auto& st : report.stage_seconds) std::cerr << st.first << " " << st.second << " s\n";
    }
    report.notes.insert(report.notes.begin(), notes.begin(), notes.end());
    report.notes.push_back(std::string(lattice_checks ? "mesher-neutral and lattice checks" : "mesher-neutral checks only")
                           + (lattice < 0 ? (from_ldcmesh ? " (the file says '# generator " + info.generator + "')" : std::string(" (no '# generator ldcmesh lattice' line)")) : std::string()));
    if(background < 0)
      report.notes.push_back(std::string("background ") + (mesh_background ? "meshed" : "not meshed") + " (from the mesh's materials)");
    if(json) std::cout << report.json() << "\n";
    else std::cout << report.text();
    return report.ok() ? 0 : 1;
  };

#ifdef LDCMESH_CHECK_HAS_READ_LABEL_IMAGE
  display.begin("read image");
  auto image = LDC::IO::read_label_image(files[1], with_progress(display, "read image", LDC::IO::Read_options()));
  display.end();
  return std::visit([&](const auto& img) { return run(img); }, image);
#else
  CGAL::Image_3 image;
  if(!image.read(files[1].c_str())) throw std::runtime_error("cannot read image '" + files[1] + "'");
  return LDC::visit_image_3(image, [&](const auto& oracle) { return run(oracle); });
#endif
}

} // namespace ldcmesh

#endif
