// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What validation costs next to meshing, as a user sees it: `ldcmesh mesh --no-check`, `ldcmesh
// check` on its output, and `ldcmesh mesh` (which validates before it writes), each its own
// process, timed by the wall clock and measured by the kernel's peak resident set (wait4's
// ru_maxrss, the same figure as VmHWM). Inputs: image files, or Voronoi polycrystals generated
// here and written as .nrrd.

#include <CGAL/Labeled_dual_contouring/IO/write_label_image.h>
#include <CGAL/Labeled_dual_contouring/Voronoi_polycrystal_3.h>

#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;

namespace {

struct Run
{
  int status = -1;
  double seconds = 0;
  double cpu_seconds = 0; // user + system, of the child: what a loaded machine does not inflate
  double peak_mb = 0;
};

// Runs argv with stdout and stderr to /dev/null (or to `log`), returns exit status, time, peak.
Run run(const std::vector<std::string>& args, const std::string& log)
{
  std::vector<char*> argv;
  for(const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if(pid < 0) throw std::runtime_error("fork failed");
  if(pid == 0) {
    if(!std::freopen(log.c_str(), "w", stdout)) _exit(127);
    if(!std::freopen(log.c_str(), "a", stderr)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru;
  if(wait4(pid, &status, 0, &ru) != pid) throw std::runtime_error("wait4 failed");
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.peak_mb = double(ru.ru_maxrss) / 1024.0; // kB on Linux
  r.cpu_seconds = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return r;
}

void usage()
{
  std::printf("usage: bench_check [IMAGE...] [--voronoi N GRAINS] [--seed S] [--ldcmesh PATH] [--tmp DIR]\n"
              "Default: a 128^3 Voronoi polycrystal of 92 grains.\n");
}

} // namespace

int main(int argc, char** argv)
{
#ifdef LDC_LDCMESH
  std::string ldcmesh = LDC_LDCMESH;
#else
  std::string ldcmesh = "build/src/ldcmesh";
#endif
  std::string tmp = "/tmp";
  std::vector<std::string> images;
  std::vector<std::pair<std::size_t, std::size_t>> voronoi;
  unsigned long seed = 1;
  for(int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto need = [&](int k) { if(i + k >= argc) { usage(); std::exit(2); } };
    if(a == "--help" || a == "-h") { usage(); return 0; }
    else if(a == "--voronoi") { need(2); voronoi.emplace_back(std::stoul(argv[i + 1]), std::stoul(argv[i + 2])); i += 2; }
    else if(a == "--seed") { need(1); seed = std::stoul(argv[++i]); }
    else if(a == "--ldcmesh") { need(1); ldcmesh = argv[++i]; }
    else if(a == "--tmp") { need(1); tmp = argv[++i]; }
    else if(!a.empty() && a[0] == '-') { usage(); return 2; }
    else images.push_back(a);
  }
  if(images.empty() && voronoi.empty()) voronoi.emplace_back(128, 92);
  const std::string base = tmp + "/bench_check." + std::to_string(getpid());
  for(const auto& v : voronoi) {
    const std::size_t n = v.first;
    const auto img = LDC::voronoi_polycrystal_3({n, n, n}, v.second, seed);
    const std::string path = base + ".voronoi" + std::to_string(n) + "_" + std::to_string(v.second) + ".nrrd";
    LDC::IO::write_nrrd(path, img, false);
    images.push_back(path);
  }
  std::printf("ldcmesh: %s\n", ldcmesh.c_str());
  std::printf("%-58s %9s %8s | %9s %8s %7s | %9s %8s %7s | %s\n", "input", "mesh[s]", "peak[MB]", "check[s]",
              "peak[MB]", "ratio", "mesh+chk", "peak[MB]", "ratio", "verdict");
  int worst = 0;
  for(const std::string& image : images) {
    const std::string out = base + ".mesh", log = base + ".log";
    const Run m = run({ldcmesh, "mesh", image, "-o", out, "--quiet", "--no-check"}, log);
    if(m.status != 0) { std::printf("%s: ldcmesh mesh failed (exit %d, see %s)\n", image.c_str(), m.status, log.c_str()); worst = 1; continue; }
    const Run c = run({ldcmesh, "check", out, image}, log);
    const Run mc = run({ldcmesh, "mesh", image, "-o", out, "--quiet"}, log);
    const std::string name = image.size() > 58 ? "..." + image.substr(image.size() - 55) : image;
    std::printf("%-58s %9.2f %8.1f | %9.2f %8.1f %6.2fx | %9.2f %8.1f %6.2fx | %s\n", name.c_str(), m.seconds, m.peak_mb,
                c.seconds, c.peak_mb, c.seconds / m.seconds, mc.seconds, mc.peak_mb, mc.seconds / m.seconds,
                c.status == 0 && mc.status == 0 ? "valid" : ("check exit " + std::to_string(c.status) + ", mesh exit " + std::to_string(mc.status)).c_str());
    std::printf("%-58s %9s %8s | %9s %8s %6.2fx | %9s %8s %6.2fx |\n", "  (peak ratios)", "", "", "", "", c.peak_mb / m.peak_mb, "", "",
                mc.peak_mb / m.peak_mb);
    std::printf("%-58s %9.2f %8s | %9.2f %8s %6.2fx | %9.2f %8s %6.2fx |\n", "  (cpu user+sys [s] and ratios)", m.cpu_seconds, "",
                c.cpu_seconds, "", c.cpu_seconds / m.cpu_seconds, mc.cpu_seconds, "", mc.cpu_seconds / m.cpu_seconds);
    std::remove(out.c_str());
    std::remove(log.c_str());
  }
  for(const auto& v : voronoi)
    std::remove((base + ".voronoi" + std::to_string(v.first) + "_" + std::to_string(v.second) + ".nrrd").c_str());
  return worst;
}
