// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Uniform against adaptive meshing (algorithm.md section 8) on the same images, side by side:
// tets, tets per voxel, interface triangles, time, peak memory, worst/mean quality and the
// validator's verdict against the finest reference. Each run is a forked child (its own peak).
// usage: bench_adaptive_3 [--tolerances a,b,...] [--voronoi-n N] [--grains G] [--no-validate]
//                         [--no-uniform] [--hausdorff] [--write DIR] [IMAGE|voronoi:N:G...]
// --hausdorff: also the symmetric Hausdorff distance [voxels] between each adaptive mesh's
// interfaces and the uniform mesh's (sampled at triangle vertices and centroids; the child builds
// the uniform mesh after its peak and time are taken);
// --no-uniform: adaptive only (the scale runs: a 512^3 uniform mesh does not fit in 24 GB);
// --write DIR: also time writing each mesh as DIR/bench_adaptive_PID.vtu (then removed).
// Without images: the bundled 64^3 example, a 128^3 Voronoi of 92 grains, the IN100 crop and
// mickey (repository copies), each present one. See bench/README.md.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include "child_process.h"
#include "interface_distance.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <unistd.h>

namespace LDC = CGAL::Labeled_dual_contouring;
using ldc_bench::Report;

namespace {

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Input
{
  std::string name, path; // path empty: the Voronoi polycrystal
  std::size_t n = 0, grains = 0; // Voronoi size and grains (0: --voronoi-n / --grains)
};

struct Setting
{
  std::string name;
  bool adaptive = false;
  double tolerance = 0.5;
};

template <class Image>
void mesh_one(const Image& image, const Setting& s, bool validate, bool hausdorff, const std::string& write_dir,
              Report& r)
{
  const auto& d = image.dimensions();
  const double voxels = double(d[0]) * double(d[1]) * double(d[2]);
  LDC::Mesh_statistics_3 st;
  auto np = LDC::parameters::statistics(&st);
  np.adaptive(s.adaptive);
  if(s.adaptive) np.approximation_error(s.tolerance);
  const double t0 = now();
  const LDC::Tetrahedral_mesh_3 mesh = LDC::labeled_dual_contouring_3(image, np);
  double stats = 0;
  for(const auto& x : st.stage_seconds)
    if(x.first == "statistics") stats = x.second;
  r.put("time", now() - t0 - stats);
  r.put("statistics", stats);
  r.put("peak_kb", ldc_bench::proc_status_kb("VmHWM"));
  if(!write_dir.empty()) {
    const std::string out = write_dir + "/bench_adaptive_" + std::to_string(::getpid()) + ".vtu";
    const double t1 = now();
    LDC::IO::write_tetrahedral_mesh_3(out, mesh);
    r.put("write", now() - t1);
    std::ifstream f(out, std::ios::binary | std::ios::ate);
    r.put("write_mb", double(f.tellg()) / (1 << 20));
    std::remove(out.c_str());
    r.put("peak_write_kb", ldc_bench::proc_status_kb("VmHWM"));
  }
  r.put("tets", mesh.tetrahedra.size());
  r.put("tets_per_voxel", double(mesh.tetrahedra.size()) / voxels);
  r.put("triangles", mesh.interface_triangles.size());
  r.put("min_dihedral", st.min_dihedral.min);
  r.put("mean_min_dihedral", st.min_dihedral.mean);
  r.put("joe_liu_min", st.joe_liu.min);
  r.put("joe_liu_mean", st.joe_liu.mean);
  double worst_volume_error = 0;
  for(const auto& m : st.materials)
    if(m.voxel_volume >= 1000 * image.spacing()[0] * image.spacing()[1] * image.spacing()[2])
      worst_volume_error = std::max(worst_volume_error, std::fabs(m.mesh_volume - m.voxel_volume) / m.voxel_volume);
  r.put("volume_error", worst_volume_error);
  // Why the adaptive octree stopped where it did (refused merges, balance and clipped splits).
  std::string why;
  for(const auto& c : st.adaptive_counts)
    if(c.first.rfind("level_", 0) != 0 && c.first.rfind("cells_", 0) != 0) why += " " + c.first + " " + std::to_string(c.second);
  why += " volume_passes " + std::to_string(st.volume_passes) + " volume_refined_materials " +
         std::to_string(st.volume_refined_labels.size());
  r.put("why", why);
  // Where the meshing time goes, stage by stage (as `ldcmesh mesh --json` reports it).
  std::string stages;
  for(const auto& x : st.stage_seconds) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.2f", x.first.c_str(), x.second);
    stages += buf;
  }
  r.put("stages", stages);
  if(hausdorff && s.adaptive) {
    const LDC::Tetrahedral_mesh_3 uni = LDC::labeled_dual_contouring_3(image, LDC::parameters::adaptive(false));
    const auto& sp = image.spacing();
    const double vox = std::min(std::min(double(sp[0]), double(sp[1])), double(sp[2]));
    r.put("hausdorff_to_uniform", ldc_bench::interface_distance(mesh, uni, 0.25 * vox) / vox);
    r.put("hausdorff_from_uniform", ldc_bench::interface_distance(uni, mesh, 0.25 * vox) / vox);
  }
  if(validate) {
    auto vp = LDC::parameters::adaptive(s.adaptive);
    const LDC::Validation_report_3 v = LDC::validate_tetrahedral_mesh_3(mesh, image, vp);
    std::size_t bad_topology = 0;
    for(const auto& m : v.materials) bad_topology += (m.components != m.reference_components || m.euler != m.reference_euler);
    r.put("valid", v.ok() ? "valid" : "INVALID");
    r.put("bad_topology", bad_topology);
    r.put("lost_grains", v.lost_grains);
  }
}

} // namespace

int main(int argc, char** argv)
{
  std::vector<double> tolerances = {0.5, 0.25, 1.0};
  std::size_t voronoi_n = 128, grains = 92;
  bool validate = true, uniform = true, hausdorff = false;
  std::string write_dir;
  std::vector<Input> inputs;
  for(int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if(arg == "--tolerances" && a + 1 < argc) {
      tolerances.clear();
      std::string v = argv[++a];
      for(std::size_t p = 0; p <= v.size();) {
        const std::size_t q = std::min(v.find(',', p), v.size());
        tolerances.push_back(std::strtod(v.substr(p, q - p).c_str(), nullptr));
        p = q + 1;
      }
    } else if(arg == "--voronoi-n" && a + 1 < argc) voronoi_n = std::size_t(std::atol(argv[++a]));
    else if(arg == "--grains" && a + 1 < argc) grains = std::size_t(std::atol(argv[++a]));
    else if(arg == "--no-validate") validate = false;
    else if(arg == "--no-uniform") uniform = false;
    else if(arg == "--hausdorff") hausdorff = true;
    else if(arg == "--write" && a + 1 < argc) write_dir = argv[++a];
    else if(arg.rfind("voronoi:", 0) == 0) { // voronoi:N:G, an N^3 Voronoi of G grains
      const std::size_t n = std::size_t(std::atol(arg.c_str() + 8));
      const std::size_t c = arg.find(':', 8);
      const std::size_t g = c == std::string::npos ? grains : std::size_t(std::atol(arg.c_str() + c + 1));
      inputs.push_back({"Voronoi " + std::to_string(n) + "^3 " + std::to_string(g) + " grains", "", n, g});
    }
    else if(arg == "--help") {
      std::printf("usage: bench_adaptive_3 [--tolerances a,b] [--voronoi-n N] [--grains G] [--no-validate]\n"
                  "                        [--no-uniform] [--hausdorff] [--write DIR] [IMAGE|voronoi:N:G...]\n");
      return 0;
    } else inputs.push_back({arg, arg});
  }
  if(inputs.empty()) {
    const std::string src = LDC_SOURCE_DIR;
    inputs = {{"n27 64^3 (examples)", src + "/examples/data/n27_grains.nrrd"},
              {"Voronoi " + std::to_string(voronoi_n) + "^3 " + std::to_string(grains) + " grains", ""},
              {"IN100 crop 60x80x100", src + "/test/data/in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd"},
              {"mickey 63^3", src + "/test/data/cleaver_mickey/mickey.nrrd"},
              {"quadDomainCube 32^3", src + "/test/data/cgal_quad_domain_cube/quadDomainCube.inr"}};
  }
  std::vector<Setting> settings;
  if(uniform) settings.push_back({"uniform", false, 0});
  for(double t : tolerances) {
    char b[64];
    std::snprintf(b, sizeof b, "adaptive %g", t);
    settings.push_back({b, true, t});
  }
  std::printf("%-28s %-13s %10s %8s %9s %8s %9s %8s %8s %8s %7s %s\n", "input", "mesher", "tets", "tets/vox",
              "triangles", "time[s]", "peak[MB]", "minDih", "meanDih", "volErr%", "badTop", "verdict");
  for(const Input& in : inputs) {
    if(!in.path.empty() && !std::ifstream(in.path)) {
      std::printf("%-28s skipped: %s absent\n", in.name.c_str(), in.path.c_str());
      continue;
    }
    for(const Setting& s : settings) {
      const Report r = ldc_bench::run_in_child([&](Report& rep) {
        if(in.path.empty()) {
          const std::size_t n = in.n ? in.n : voronoi_n, g = in.grains ? in.grains : grains;
          const auto image = LDC::voronoi_polycrystal_3({n, n, n}, g, 2026);
          mesh_one(image, s, validate, hausdorff, write_dir, rep);
        } else {
          const auto image = LDC::IO::read_label_image(in.path);
          std::visit([&](const auto& im) { mesh_one(im, s, validate, hausdorff, write_dir, rep); }, image);
        }
      });
      if(r.has("error")) {
        std::printf("%-28s %-13s error: %s\n", in.name.c_str(), s.name.c_str(), r.str("error").c_str());
        continue;
      }
      std::printf("%-28s %-13s %10.0f %8.3f %9.0f %8.2f %9.1f %8.2f %8.2f %8.3f %7s %s\n", in.name.c_str(),
                  s.name.c_str(), r.num("tets"), r.num("tets_per_voxel"), r.num("triangles"), r.num("time"),
                  r.num("peak_kb") / 1024, r.num("min_dihedral"), r.num("mean_min_dihedral"),
                  100 * r.num("volume_error"), r.str("bad_topology").c_str(), r.str("valid", "not run").c_str());
      if(s.adaptive) std::printf("%-28s %-13s  %s\n", "", "", r.str("why").c_str());
      std::printf("%-28s %-13s  stages [s]:%s\n", "", "", r.str("stages").c_str());
      std::printf("%-28s %-13s  statistics %.2f s", "", "", r.num("statistics"));
      if(r.has("hausdorff_to_uniform"))
        std::printf(", interfaces to / from uniform %.2f / %.2f voxels (Hausdorff %.2f)", r.num("hausdorff_to_uniform"),
                    r.num("hausdorff_from_uniform"), std::max(r.num("hausdorff_to_uniform"), r.num("hausdorff_from_uniform")));
      if(r.has("write"))
        std::printf(", write .vtu %.2f s (%.0f MB, peak with writing %.1f MB)", r.num("write"), r.num("write_mb"),
                    r.num("peak_write_kb") / 1024);
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  std::printf("time: meshing without the statistics pass; peak: VmHWM of the child after meshing (before\n"
              "the validator runs); minDih/meanDih: worst and mean minimum dihedral angle [deg]; volErr: worst\n"
              "|mesh - voxel| / voxel volume over materials of at least 1000 voxels; badTop: materials whose\n"
              "components or Euler characteristic differ from the finest reference.\n");
  return 0;
}
