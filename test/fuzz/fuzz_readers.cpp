// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// One fuzz driver for every file reader; the target is chosen at run time, so that all readers
// cost one compile unit. Built two ways:
// - with clang's libFuzzer (scripts/fuzz): `fuzz_readers -target=nrrd [libFuzzer flags] CORPUS...`;
// - with any compiler and LDC_FUZZ_REPLAY_MAIN (CTest `fuzz_readers_replay`): a main() that feeds
//   every file of CORPUS_ROOT/<target>/ and REGRESSIONS_ROOT/<target>/ through its target once.
// A reader may refuse an input with its error type (std::runtime_error and derived, Read_error);
// anything else (a crash, a sanitizer report, std::bad_alloc, std::length_error, a hang) is a bug.
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/read_medit_mesh_3.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace {

namespace LDC = CGAL::Labeled_dual_contouring;

struct Input
{
  const std::uint8_t* data;
  std::size_t size;
};

// One scratch folder per process: libFuzzer's -fork/-jobs children must not share files.
const std::string& scratch_dir()
{
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/ldc_fuzz_XXXXXX";
    if(!::mkdtemp(&pattern[0])) { std::perror("mkdtemp"); std::abort(); }
    return pattern;
  }();
  return dir;
}

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  if(!out) { std::fprintf(stderr, "cannot write %s\n", path.c_str()); std::abort(); }
}

// Reads the file like `ldcmesh info` does and touches every voxel, so that a short buffer shows.
void read_image_file(const std::string& path, const LDC::IO::Read_options& options = {})
{
  LDC::IO::Image_file_info info;
  const LDC::IO::Any_label_image_3 image = LDC::IO::read_label_image(path, options, info);
  std::visit([](const auto& im) {
    std::uint64_t sum = 0;
    const auto& d = im.dimensions();
    for(std::size_t k = 0; k < d[2]; ++k)
      for(std::size_t j = 0; j < d[1]; ++j)
        for(std::size_t i = 0; i < d[0]; ++i) sum += im.label(i, j, k);
    volatile std::uint64_t keep = sum;
    (void)keep;
  }, image);
}

// A single-file format: the input is the file, named with `extension`.
void image(const Input& in, const char* extension, const LDC::IO::Read_options& options = {})
{
  const std::string path = scratch_dir() + "/input" + extension;
  write_file(path, in.data, in.size);
  read_image_file(path, options);
}

// Analyze 7.5: the first 348 bytes are the .hdr, the rest is the .img.
void analyze(const Input& in)
{
  const std::size_t h = std::min<std::size_t>(in.size, 348);
  write_file(scratch_dir() + "/input.img", in.data + h, in.size - h);
  write_file(scratch_dir() + "/input.hdr", in.data, h);
  read_image_file(scratch_dir() + "/input.hdr");
}

// .raw needs its geometry from the command line: 4x3x2 uint16, as `--dims 4 3 2 --type uint16`.
LDC::IO::Read_options raw_options()
{
  LDC::IO::Read_options o;
  o.raw_dims = {4, 3, 2};
  o.raw_type = "uint16";
  return o;
}

// The medit reader as `ldcmesh check` uses it, with the pair rebuild for files without a pair map.
void medit(const Input& in)
{
  std::istringstream s(std::string(reinterpret_cast<const char*>(in.data), in.size));
  LDC::IO::Medit_read_info_3 info;
  LDC::Tetrahedral_mesh_3 mesh = LDC::IO::read_medit_mesh_3(s, &info);
  if(!info.has_pair_map) LDC::IO::rebuild_triangle_pairs_3(mesh, {0, 0, 0}, {4, 4, 4});
}

struct Target
{
  const char* name;
  void (*run)(const Input&);
};

// Adding a reader is one line here plus a folder of seeds in test/fuzz/corpus/<name>/.
const Target targets[] = {
  {"inr", [](const Input& in) { image(in, ".inr"); }},
  {"analyze", analyze},
  {"nifti", [](const Input& in) { image(in, ".nii"); }},
  {"nrrd", [](const Input& in) { image(in, ".nrrd"); }},
  {"tiff", [](const Input& in) { image(in, ".tif"); }},
  {"metaimage", [](const Input& in) { image(in, ".mha"); }},
  {"raw", [](const Input& in) { image(in, ".raw", raw_options()); }},
  {"medit", medit},
  {"tesr", [](const Input& in) { image(in, ".tesr"); }},
  {"mgz", [](const Input& in) { image(in, ".mgz"); }},
#ifdef LDC_HAS_HDF5
  {"dream3d", [](const Input& in) { image(in, ".dream3d"); }},
#endif
};

const Target* find_target(const std::string& name)
{
  for(const Target& t : targets)
    if(name == t.name) return &t;
  return nullptr;
}

// Returns false when the reader refused the input (expected), true when it read it.
bool run_one(const Target& t, const std::uint8_t* data, std::size_t size)
{
  try {
    t.run(Input{data, size});
    return true;
  } catch(const std::runtime_error&) {
    return false;  // Read_error and the medit reader's errors: a clean refusal
  }
}

} // namespace

#ifndef LDC_FUZZ_REPLAY_MAIN

namespace {
const Target* chosen = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv)
{
  std::string name;
  for(int i = 1; i < *argc; ++i)
    if(std::strncmp((*argv)[i], "-target=", 8) == 0) name = (*argv)[i] + 8;
  if(name.empty())
    if(const char* e = std::getenv("LDC_FUZZ_TARGET")) name = e;
  chosen = find_target(name);
  if(!chosen) {
    std::fprintf(stderr, "fuzz_readers: give -target=NAME (or LDC_FUZZ_TARGET); targets:");
    for(const Target& t : targets) std::fprintf(stderr, " %s", t.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  run_one(*chosen, data, size);
  return 0;
}

#else

#include <algorithm>
#include <filesystem>
#include <vector>

namespace {

// (std::filesystem, not dirent.h: niftilib's DT_UNKNOWN macro breaks dirent.h's enum.)
std::vector<std::string> files_in(const std::string& dir)
{
  std::vector<std::string> files;
  std::error_code ec;
  for(const auto& e : std::filesystem::directory_iterator(dir, ec))
    if(e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

// fuzz_readers_replay CORPUS_ROOT REGRESSIONS_ROOT [TARGET...]
// Every seed must read (seeds are valid files, so the replay reaches past the header checks);
// a regression file only has to be refused or read without a crash.
int main(int argc, char** argv)
{
  if(argc < 3) {
    std::fprintf(stderr, "usage: %s CORPUS_ROOT REGRESSIONS_ROOT [TARGET...]\n", argv[0]);
    return 2;
  }
  std::vector<const Target*> chosen;
  for(int i = 3; i < argc; ++i) {
    const Target* t = find_target(argv[i]);
    if(!t) { std::fprintf(stderr, "unknown target '%s'\n", argv[i]); return 2; }
    chosen.push_back(t);
  }
  if(chosen.empty())
    for(const Target& t : targets) chosen.push_back(&t);
  int failures = 0;
  for(const Target* t : chosen) {
    const std::vector<std::string> seeds = files_in(std::string(argv[1]) + "/" + t->name);
    const std::vector<std::string> regressions = files_in(std::string(argv[2]) + "/" + t->name);
    if(seeds.empty()) {
      std::fprintf(stderr, "%s: no seed files in %s/%s\n", t->name, argv[1], t->name);
      ++failures;
    }
    for(const std::string& f : seeds) {
      const std::string bytes = slurp(f);
      try {
        t->run(Input{reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
      } catch(const std::runtime_error& e) {
        std::fprintf(stderr, "%s: seed %s was refused: %s\n", t->name, f.c_str(), e.what());
        ++failures;
      }
    }
    std::size_t refused = 0;
    for(const std::string& f : regressions) {
      const std::string bytes = slurp(f);
      std::fprintf(stderr, "%s: %s\n", t->name, f.c_str());  // names the culprit if it crashes
      if(!run_one(*t, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size())) ++refused;
    }
    std::printf("%s: %zu seeds read, %zu regression files replayed (%zu refused)\n", t->name, seeds.size(),
                regressions.size(), refused);
  }
  return failures == 0 ? 0 : 1;
}

#endif
