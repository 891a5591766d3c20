// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Image readers and writers, label statistics and `ldcmesh info`: round trips per format and label
// width (files of other formats are produced here with their own library or byte by byte), real
// files written by others, and a corpus of malformed files that must be refused cleanly, in one
// line, with a non-zero exit and without allocating more than 64 MB.
#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_label_image.h>
#include <CGAL/Labeled_dual_contouring/IO/write_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/label_image_statistics.h>

#ifdef LDC_HAS_NIFTI
#include <nifti2_io.h>
#endif
#ifdef LDC_HAS_TIFF
#include <tiffio.h>
#endif

#ifdef LDC_HAS_TEEM
#include <teem/nrrd.h>
#endif

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace LDC = CGAL::Labeled_dual_contouring;
namespace IO = LDC::IO;

namespace {

// ------------------------------------------------------------------------------------------------
// Files and bytes.

// One directory per process, since CTest may run the tests of this file in parallel processes;
// removed when every test passed, kept for inspection otherwise.
const std::string& tmp_dir()
{
  static const std::string dir = [] {
    const std::string top = std::string(LDC_BINARY_DIR) + "/test_io_files";
    ::mkdir(top.c_str(), 0755);
    const std::string d = top + "/p" + std::to_string(::getpid());
    ::mkdir(d.c_str(), 0755);
    return d;
  }();
  return dir;
}

std::string tmp(const std::string& name) { return tmp_dir() + "/" + name; }

struct Remove_files_if_passed : ::testing::Environment
{
  void TearDown() override
  {
    if(::testing::UnitTest::GetInstance()->Passed()) std::filesystem::remove_all(tmp_dir());
  }
};
const auto* const remove_files_if_passed = ::testing::AddGlobalTestEnvironment(new Remove_files_if_passed);

void write_bytes(const std::string& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(bool(out)) << path;
}

std::string read_bytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string deflate_bytes(const std::string& in, bool gzip_wrapper)
{
  z_stream z;
  std::memset(&z, 0, sizeof(z));
  deflateInit2(&z, 9, Z_DEFLATED, gzip_wrapper ? 31 : 15, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, uLong(in.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = uInt(in.size());
  z.next_out = reinterpret_cast<Bytef*>(&out[0]);
  z.avail_out = uInt(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}
std::string gzip_bytes(const std::string& in) { return deflate_bytes(in, true); }

template <class T>
std::string bytes_of(const std::vector<T>& v, bool big_endian = false)
{
  std::string s(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  if(big_endian)
    for(std::size_t i = 0; i < v.size(); ++i) std::reverse(&s[i * sizeof(T)], &s[i * sizeof(T)] + sizeof(T));
  return s;
}

template <class T>
std::string pod(const T& x) { return std::string(reinterpret_cast<const char*>(&x), sizeof(T)); }

// ------------------------------------------------------------------------------------------------
// Test images.

/// Labels that use the whole width: 0, 1, 2, top/2, top-1, top, in a pattern without symmetry.
template <class L>
LDC::Labeled_image_3<L> pattern_image(std::size_t nx, std::size_t ny, std::size_t nz, std::uint64_t top,
                                      std::array<double, 3> spacing = {0.5, 1.25, 2},
                                      std::array<double, 3> origin = {-3, 4.5, 10.25})
{
  const std::uint64_t table[6] = {0, 1, 2, top / 2, top - 1, top};
  LDC::Labeled_image_3<L> im(nx, ny, nz, spacing, origin);
  for(std::size_t k = 0; k < nz; ++k)
    for(std::size_t j = 0; j < ny; ++j)
      for(std::size_t i = 0; i < nx; ++i) im.set_label(i, j, k, L(table[(i + 2 * j + 3 * k + (i * j * k) % 3) % 6]));
  return im;
}

template <class L>
std::uint64_t top_label() { return sizeof(L) == 4 ? 0xFFFFFFFEull : std::uint64_t(std::numeric_limits<L>::max()); }

template <class L>
void expect_image(const IO::Any_label_image_3& got, const LDC::Labeled_image_3<L>& want, bool geometry = true)
{
  ASSERT_TRUE(std::holds_alternative<LDC::Labeled_image_3<L>>(got))
    << "read as " << IO::voxel_type_name(got) << ", expected " << 8 * sizeof(L) << " bits";
  const auto& im = std::get<LDC::Labeled_image_3<L>>(got);
  ASSERT_EQ(im.dimensions(), want.dimensions());
  if(geometry)
    for(int d = 0; d < 3; ++d) {
      EXPECT_DOUBLE_EQ(im.spacing()[d], want.spacing()[d]) << "axis " << d;
      EXPECT_DOUBLE_EQ(im.origin()[d], want.origin()[d]) << "axis " << d;
    }
  std::size_t first_diff = im.data().size();
  for(std::size_t v = 0; v < im.data().size() && first_diff == im.data().size(); ++v)
    if(im.data()[v] != want.data()[v]) first_diff = v;
  EXPECT_EQ(first_diff, im.data().size()) << "first differing voxel " << first_diff;
}

/// Label histogram and 6-connected components by breadth-first search: the plain algorithm the
/// run-based union-find of label_image_statistics() is checked against.
template <class L>
std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> reference_statistics(const LDC::Labeled_image_3<L>& im)
{
  std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> result;
  const auto d = im.dimensions();
  const std::size_t n = im.number_of_voxels();
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> stack;
  for(std::size_t v = 0; v < n; ++v) {
    const L l = im.data()[v];
    ++result[l].first;
    if(seen[v]) continue;
    ++result[l].second;
    seen[v] = 1;
    stack.assign(1, v);
    while(!stack.empty()) {
      const std::size_t w = stack.back();
      stack.pop_back();
      const std::size_t i = w % d[0], j = (w / d[0]) % d[1], k = w / (d[0] * d[1]);
      const std::size_t nb[6] = {i > 0 ? w - 1 : n, i + 1 < d[0] ? w + 1 : n,
                                 j > 0 ? w - d[0] : n, j + 1 < d[1] ? w + d[0] : n,
                                 k > 0 ? w - d[0] * d[1] : n, k + 1 < d[2] ? w + d[0] * d[1] : n};
      for(std::size_t u : nb)
        if(u < n && !seen[u] && im.data()[u] == l) {
          seen[u] = 1;
          stack.push_back(u);
        }
    }
  }
  return result;
}

template <class L>
void expect_statistics_match_reference(const LDC::Labeled_image_3<L>& im)
{
  const auto ref = reference_statistics(im);
  const auto st = LDC::label_image_statistics(im);
  EXPECT_EQ(st.number_of_voxels, im.number_of_voxels());
  ASSERT_EQ(st.labels.size(), ref.size());
  auto it = ref.begin();
  for(const auto& l : st.labels) {
    EXPECT_EQ(l.label, it->first);
    EXPECT_EQ(l.voxels, it->second.first) << "label " << l.label;
    EXPECT_EQ(l.components, it->second.second) << "label " << l.label;
    ++it;
  }
}

std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> as_map(const LDC::Label_image_statistics& st)
{
  std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> m;
  for(const auto& l : st.labels) m[l.label] = {l.voxels, l.components};
  return m;
}

// ------------------------------------------------------------------------------------------------
// Running ldcmesh in a child whose address space is limited (setrlimit(RLIMIT_AS) after fork):
// any allocation beyond the limit fails, so an expected error message proves none was needed.

struct Child_run
{
  int exit_code = -1;  // -1 when killed by a signal
  std::string out, err;
};

const rlim_t limit_64mb = rlim_t(64) << 20;

// AddressSanitizer reserves terabytes of address space for its shadow memory, so RLIMIT_AS cannot
// bound an instrumented child (scripts/test --sanitize); ASan's own limit on one allocation stands
// in for it there (an allocation above it throws std::bad_alloc, reported as "out of memory").
#if defined(__SANITIZE_ADDRESS__)
constexpr bool under_asan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool under_asan = true;
#else
constexpr bool under_asan = false;
#endif
#else
constexpr bool under_asan = false;
#endif

Child_run run_ldcmesh(const std::vector<std::string>& args, rlim_t address_space = limit_64mb,
                      rlim_t file_size = RLIM_INFINITY)
{
  const std::string out_path = tmp("ldcmesh.stdout"), err_path = tmp("ldcmesh.stderr");
  std::vector<std::string> full{LDC_LDCMESH};
  full.insert(full.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for(auto& a : full) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if(pid == 0) {
    const int o = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(e, 2);
    if(under_asan) {
      if(address_space != RLIM_INFINITY) {
        const char* given = std::getenv("ASAN_OPTIONS");
        const std::string options = std::string(given ? given : "") + ":allocator_may_return_null=1:max_allocation_size_mb="
                                    + std::to_string(address_space >> 20);
        ::setenv("ASAN_OPTIONS", options.c_str(), 1);
      }
    } else {
      struct rlimit rl = {address_space, address_space};
      ::setrlimit(RLIMIT_AS, &rl);
    }
    if(file_size != RLIM_INFINITY) {
      struct rlimit fl = {file_size, file_size};  // ulimit -f: a full disk without a small tmpfs
      ::setrlimit(RLIMIT_FSIZE, &fl);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  Child_run r;
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_bytes(out_path);
  r.err = read_bytes(err_path);
  return r;
}

// ------------------------------------------------------------------------------------------------
// Headers of the formats written here byte by byte.

std::string inr_header(const std::string& fields)
{
  std::string h = "#INRIMAGE-4#{\n" + fields;
  const std::size_t total = (h.size() + 4 + 255) / 256 * 256;
  return h + std::string(total - h.size() - 4, '\n') + "##}\n";
}

std::string nrrd_header(const std::string& fields) { return "NRRD0004\n" + fields + "\n"; }

/// A 348-byte Analyze 7.5 header.
std::string analyze_header(std::array<std::int16_t, 3> dims, std::int16_t datatype, std::int16_t bitpix,
                           std::array<float, 3> spacing)
{
  std::string h(348, '\0');
  const std::int32_t size = 348;
  std::memcpy(&h[0], &size, 4);
  h[38] = 'r';
  const std::int16_t dim[8] = {4, dims[0], dims[1], dims[2], 1, 0, 0, 0};
  std::memcpy(&h[40], dim, sizeof(dim));
  std::memcpy(&h[70], &datatype, 2);
  std::memcpy(&h[72], &bitpix, 2);
  const float pixdim[8] = {0, spacing[0], spacing[1], spacing[2], 0, 0, 0, 0};
  std::memcpy(&h[76], pixdim, sizeof(pixdim));
  return h;
}

#ifdef LDC_HAS_NIFTI
/// A NIfTI-1 single-file header followed by the 4-byte extension flag.
std::string nifti1_header(std::array<std::int16_t, 4> dim, std::int16_t datatype, std::int16_t bitpix)
{
  nifti_1_header h;
  std::memset(&h, 0, sizeof(h));
  h.sizeof_hdr = 348;
  h.dim[0] = dim[0];
  for(int i = 1; i <= 3; ++i) h.dim[i] = dim[i];
  for(int i = 4; i < 8; ++i) h.dim[i] = 1;
  h.datatype = datatype;
  h.bitpix = bitpix;
  for(int i = 0; i < 8; ++i) h.pixdim[i] = 1;
  h.vox_offset = 352;
  std::memcpy(h.magic, "n+1", 4);
  return pod(h) + std::string(4, '\0');
}
#endif

std::string mha_header(const std::string& fields, const std::string& data_file = "LOCAL")
{
  return "ObjectType = Image\n" + fields + "ElementDataFile = " + data_file + "\n";
}

// ------------------------------------------------------------------------------------------------
// Neper tesr, FreeSurfer MGH and DREAM3D files, written here as their own programs write them.

/// A Neper raster tessellation of `im`: format 2.0 puts the encoding on the format line, 2.1 and
/// 2.2 under **data. Neper's origin is the domain corner, half a voxel before voxel (0,0,0)'s centre.
template <class L>
std::string tesr_bytes(const LDC::Labeled_image_3<L>& im, const std::string& version, const std::string& encoding,
                       bool with_cells = true)
{
  const auto d = im.dimensions();
  const auto s = im.spacing(), o = im.origin();
  const bool two_d = d[2] == 1;
  auto num = [](double x) { return IO::internal::shortest_decimal(x); };
  std::string t = "***tesr\n **format\n   " + version + (version == "2.0" ? " " + encoding : std::string()) + "\n **general\n";
  if(two_d) {
    t += "   2\n   " + std::to_string(d[0]) + " " + std::to_string(d[1]) + "\n   " + num(s[0]) + " " + num(s[1]) + "\n";
    t += "  *origin\n   " + num(o[0] - s[0] / 2) + " " + num(o[1] - s[1] / 2) + "\n";
  } else {
    t += "   3\n   " + std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]) + "\n   " + num(s[0])
         + " " + num(s[1]) + " " + num(s[2]) + "\n";
    t += "  *origin\n   " + num(o[0] - s[0] / 2) + " " + num(o[1] - s[1] / 2) + " " + num(o[2] - s[2] / 2) + "\n";
  }
  t += "  *hasvoid 1\n";
  if(with_cells)  // orientation lines full of numbers, which the reader must skip
    t += " **cell\n   3\n  *id\n   1 2 3\n  *ori\n   rodrigues:active\n   0.1 0.2 0.3\n   -0.5 1e-3 2\n   0 0 0\n"
         "  *crysym\n   cubic\n";
  t += " **data\n";
  if(version != "2.0") t += "   " + encoding + "\n";
  const auto& v = im.data();
  if(encoding == "ascii") {
    for(std::size_t i = 0; i < v.size(); ++i) t += std::to_string(std::uint64_t(v[i])) + (i % 11 == 10 ? "\n" : " ");
    t += "\n";
  } else {
    const bool big = encoding.size() > 3 && encoding.substr(encoding.size() - 3) == "big";
    const unsigned bytes = encoding.find("32") != std::string::npos ? 4 : encoding.find("16") != std::string::npos ? 2 : 1;
    for(const L x : v)
      for(unsigned b = 0; b < bytes; ++b) {
        const unsigned k = big ? bytes - 1 - b : b;
        t.push_back(char((std::uint64_t(x) >> (8 * k)) & 0xFF));
      }
    t += "\n";
  }
  return t + "***end\n";
}

template <class T>
std::string be_bytes(T x)
{
  std::string s = pod(x);
  if(!IO::internal::host_is_big_endian()) std::reverse(s.begin(), s.end());
  return s;
}

/// A FreeSurfer MGH file: 284-byte big-endian header (version, dims, frames, type, dof,
/// ras_good, voxel sizes, direction cosines by column, centre), then the voxels.
std::string mgh_header(std::array<std::int32_t, 3> dims, std::int32_t type, std::array<float, 3> size,
                       std::array<float, 9> mdc, std::array<float, 3> c_ras, std::int32_t frames = 1,
                       std::int32_t version = 1)
{
  std::string h = be_bytes(version);
  for(auto x : dims) h += be_bytes(x);
  h += be_bytes(frames) + be_bytes(type) + be_bytes(std::int32_t(0)) + be_bytes(std::int16_t(1));
  for(auto x : size) h += be_bytes(x);
  for(auto x : mdc) h += be_bytes(x);
  for(auto x : c_ras) h += be_bytes(x);
  h.resize(284, '\0');
  return h;
}

template <class T, class L>
std::string mgh_voxels(const LDC::Labeled_image_3<L>& im)
{
  std::string s;
  for(const L x : im.data()) s += be_bytes(T(x));
  return s;
}

#ifdef LDC_HAS_HDF5
/// A DREAM3D 6 file as its DataContainerWriter lays it out: an ImageDataContainer with its
/// _SIMPL_GEOMETRY and a CellData attribute matrix holding int32 FeatureIds (z, y, x, 1) and a
/// second array, Phases (uint8). `chunked` stores FeatureIds gzip-compressed in chunks.
void write_dream3d(const std::string& path, const LDC::Labeled_image_3<std::uint32_t>& im, bool chunked = false,
                   std::array<std::uint64_t, 3> declared = {0, 0, 0}, int components = 1)
{
  using IO::internal::H5_handle;
  const auto d = im.dimensions();
  if(declared[0] == 0) declared = {d[0], d[1], d[2]};
  H5_handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(f.valid());
  H5_handle dcs(H5Gcreate2(f.get(), "/DataContainers", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  H5_handle dc(H5Gcreate2(f.get(), "/DataContainers/ImageDataContainer", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  H5_handle geom(H5Gcreate2(dc.get(), "_SIMPL_GEOMETRY", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  {
    H5_handle st(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(st.get(), 14);
    H5_handle sp(H5Screate(H5S_SCALAR), H5Sclose);
    H5_handle a(H5Acreate2(geom.get(), "GeometryTypeName", st.get(), sp.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(a.get(), st.get(), "ImageGeometry");
  }
  auto triple = [&](const char* name, hid_t file_type, hid_t mem_type, const void* v) {
    const hsize_t three = 3;
    H5_handle sp(H5Screate_simple(1, &three, nullptr), H5Sclose);
    H5_handle ds(H5Dcreate2(geom.get(), name, file_type, sp.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  };
  const auto s = im.spacing(), o = im.origin();
  const float spacing[3] = {float(s[0]), float(s[1]), float(s[2])};
  const float corner[3] = {float(o[0] - s[0] / 2), float(o[1] - s[1] / 2), float(o[2] - s[2] / 2)};
  triple("DIMENSIONS", H5T_STD_U64LE, H5T_NATIVE_UINT64, declared.data());
  triple("SPACING", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, spacing);
  triple("ORIGIN", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, corner);
  H5_handle cell(H5Gcreate2(dc.get(), "CellData", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  const hsize_t shape[4] = {d[2], d[1], d[0], hsize_t(components)};
  H5_handle sp(H5Screate_simple(4, shape, nullptr), H5Sclose);
  H5_handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if(chunked) {
    const hsize_t chunk[4] = {1, d[1], d[0], hsize_t(components)};
    H5Pset_chunk(dcpl.get(), 4, chunk);
    H5Pset_deflate(dcpl.get(), 6);
  }
  std::vector<std::int32_t> ids;
  for(auto x : im.data())
    for(int c = 0; c < components; ++c) ids.push_back(std::int32_t(x));
  H5_handle ds(H5Dcreate2(cell.get(), "FeatureIds", H5T_STD_I32LE, sp.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  H5Dwrite(ds.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data());
  const hsize_t shape1[4] = {d[2], d[1], d[0], 1};
  H5_handle sp1(H5Screate_simple(4, shape1, nullptr), H5Sclose);
  std::vector<std::uint8_t> phases;
  for(auto x : im.data()) phases.push_back(std::uint8_t(x % 3 + 1));
  H5_handle ph(H5Dcreate2(cell.get(), "Phases", H5T_STD_U8LE, sp1.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  H5Dwrite(ph.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, phases.data());
}
#endif

} // namespace

// ================================================================================================
// Statistics.

TEST(Label_image_statistics, HandmadeComponents)
{
  // Label 1: a U whose two arms (x = 0 and x = 4, slices z = 0, 1) meet only through a row of the
  // top slice, so that union-find merges them late; plus voxel (1,2,2), which touches an arm only
  // along an edge and so is a second component. Label 7: two voxels touching along an edge.
  LDC::Labeled_image_3<std::uint8_t> im(5, 4, 3);
  for(std::size_t k = 0; k < 2; ++k)
    for(std::size_t j = 0; j < 4; ++j) {
      im.set_label(0, j, k, 1);
      im.set_label(4, j, k, 1);
    }
  for(std::size_t i = 0; i < 5; ++i) im.set_label(i, 0, 2, 1);
  im.set_label(1, 2, 2, 1);
  im.set_label(2, 3, 2, 7);
  im.set_label(3, 2, 2, 7);
  const auto st = as_map(LDC::label_image_statistics(im));
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st.at(1), std::make_pair(std::uint64_t(22), std::uint64_t(2)));
  EXPECT_EQ(st.at(7), std::make_pair(std::uint64_t(2), std::uint64_t(2)));
  // Label 0: the inside of the U (x = 1..3, slices 0-1) joins the top slice around the row, one piece.
  EXPECT_EQ(st.at(0), std::make_pair(std::uint64_t(60 - 22 - 2), std::uint64_t(1)));
  expect_statistics_match_reference(im);
}

TEST(Label_image_statistics, RandomImagesMatchBreadthFirstSearch)
{
  std::mt19937 rng(12345);
  for(int trial = 0; trial < 6; ++trial) {
    const std::size_t nx = 3 + rng() % 20, ny = 1 + rng() % 15, nz = 1 + rng() % 12;
    const unsigned labels = 2 + rng() % 4;
    LDC::Labeled_image_3<std::uint32_t> im32(nx, ny, nz);
    for(auto& v : im32.data()) v = (rng() % labels) * 1000003u;  // sparse 32-bit labels: the hash path
    expect_statistics_match_reference(im32);
    LDC::Labeled_image_3<std::uint16_t> im16(nx, ny, nz);
    for(auto& v : im16.data()) v = std::uint16_t(rng() % labels + 60000);
    expect_statistics_match_reference(im16);
    LDC::Labeled_image_3<std::uint8_t> im8(nx, ny, nz);
    // Mostly one label with holes: long runs and many merges.
    for(auto& v : im8.data()) v = rng() % 10 == 0 ? 2 : 9;
    expect_statistics_match_reference(im8);
  }
}

TEST(Label_image_statistics, TwoDimensionalImageIsFourConnected)
{
  LDC::Labeled_image_2<std::uint8_t> im(4, 4);
  im.set_label(0, 0, 1);
  im.set_label(1, 1, 1);  // diagonal: separate
  im.set_label(2, 1, 1);  // joins (1,1)
  const auto st = as_map(LDC::label_image_statistics(im));
  EXPECT_EQ(st.at(1), std::make_pair(std::uint64_t(3), std::uint64_t(2)));
  EXPECT_EQ(st.at(0), std::make_pair(std::uint64_t(13), std::uint64_t(1)));
}

TEST(Label_image_statistics, TwentyFiveMillionVoxelsInSeconds)
{
  // 300 x 300 x 280 voxels in 10^3 blocks; face-adjacent blocks always differ in label
  // ((bx + 2 by + 4 bz) mod 8 changes by 1, 2 or 4), so every block is one component.
  const std::size_t b = 10, nbx = 30, nby = 30, nbz = 28;
  LDC::Labeled_image_3<std::uint8_t> im(b * nbx, b * nby, b * nbz);
  auto& data = im.data();
  std::size_t v = 0;
  for(std::size_t k = 0; k < b * nbz; ++k)
    for(std::size_t j = 0; j < b * nby; ++j)
      for(std::size_t i = 0; i < b * nbx; ++i) data[v++] = std::uint8_t((i / b + 2 * (j / b) + 4 * (k / b)) % 8 + 1);
  std::map<std::uint32_t, std::uint64_t> blocks;
  for(std::size_t bz = 0; bz < nbz; ++bz)
    for(std::size_t by = 0; by < nby; ++by)
      for(std::size_t bx = 0; bx < nbx; ++bx) ++blocks[(bx + 2 * by + 4 * bz) % 8 + 1];
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> seen;
  const auto st = LDC::label_image_statistics(im, [&](double f) { seen.push_back(f); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 10.0);
  // 84,000 rows: a report every 4096 rows, rising, then 1 (for `ldcmesh info`'s progress).
  ASSERT_EQ(seen.size(), 84000u / 4096 + 1);
  for(std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
  EXPECT_LT(seen[seen.size() - 2], 1.0);
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_EQ(as_map(st), as_map(LDC::label_image_statistics(im))) << "the same result without a progress callback";
  ASSERT_EQ(st.labels.size(), 8u);
  for(const auto& l : st.labels) {
    EXPECT_EQ(l.components, blocks.at(l.label)) << "label " << l.label;
    EXPECT_EQ(l.voxels, blocks.at(l.label) * b * b * b) << "label " << l.label;
  }
}

// ================================================================================================
// Round trips, per format and label width.

template <class L>
void inr_round_trip(const std::string& name)
{
  const auto im = pattern_image<L>(7, 5, 4, top_label<L>());
  IO::write_inr(tmp(name), im);
  IO::Image_file_info info;
  expect_image(IO::read_label_image(tmp(name), {}, info), im);
  EXPECT_EQ(info.file_voxel_type, "uint" + std::to_string(8 * sizeof(L)));
}

TEST(Round_trip, InrEveryWidthThroughImageIO)
{
  inr_round_trip<std::uint8_t>("rt8.inr");
  inr_round_trip<std::uint16_t>("rt16.inr");
  inr_round_trip<std::uint32_t>("rt32.inr");
  inr_round_trip<std::uint16_t>("rt16.inr.gz");
  EXPECT_EQ(read_bytes(tmp("rt16.inr.gz")).substr(0, 2), "\x1f\x8b");
  EXPECT_EQ(read_bytes(tmp("rt8.inr")).size(), 256u + 7 * 5 * 4);
}

TEST(Round_trip, InrSignedAndBigEndianHeaders)
{
  // Big-endian signed 16-bit with non-negative labels: read into the smallest type (uint16 here).
  std::vector<std::int16_t> v(3 * 2 * 2);
  for(std::size_t i = 0; i < v.size(); ++i) v[i] = std::int16_t(i * 1000);
  write_bytes(tmp("be16.inr"), inr_header("XDIM=3\nYDIM=2\nZDIM=2\nVDIM=1\nTYPE=signed fixed\nPIXSIZE=16 bits\n"
                                          "CPU=sun\nVX=1\nVY=1\nVZ=1\n") + bytes_of(v, true));
  LDC::Labeled_image_3<std::uint16_t> want(3, 2, 2);
  for(std::size_t i = 0; i < v.size(); ++i) want.data()[i] = std::uint16_t(v[i]);
  expect_image(IO::read_label_image(tmp("be16.inr")), want);
  // int32 labels below 256 come back as uint8.
  std::vector<std::int32_t> w(8, 200);
  write_bytes(tmp("i32small.inr"), inr_header("XDIM=2\nYDIM=2\nZDIM=2\nTYPE=signed fixed\nPIXSIZE=32 bits\nCPU=decm\n")
                                     + bytes_of(w));
  EXPECT_EQ(IO::voxel_type_name(IO::read_label_image(tmp("i32small.inr"))), "uint8");
}

template <class L>
void nrrd_round_trip(const std::string& name, bool gzip, std::size_t nz)
{
  const auto im = pattern_image<L>(9, 6, nz, top_label<L>());
  IO::write_nrrd(tmp(name), im, gzip);
  const auto got = IO::read_label_image(tmp(name));
  if(nz > 1) {
    expect_image(got, im);
  } else {
    // A single slice is written as a 2D NRRD: x and y geometry kept, z reset.
    LDC::Labeled_image_3<L> want = im;
    want.set_spacing({im.spacing()[0], im.spacing()[1], 1});
    want.set_origin({im.origin()[0], im.origin()[1], 0});
    expect_image(got, want);
    EXPECT_NE(read_bytes(tmp(name)).find("dimension: 2\n"), std::string::npos);
  }
}

TEST(Round_trip, NrrdEveryWidth)
{
  nrrd_round_trip<std::uint8_t>("rt8.nrrd", true, 5);
  nrrd_round_trip<std::uint16_t>("rt16.nrrd", true, 5);
  nrrd_round_trip<std::uint32_t>("rt32.nrrd", true, 5);
  nrrd_round_trip<std::uint32_t>("rt32raw.nrrd", false, 5);
  nrrd_round_trip<std::uint16_t>("rt16_2d.nrrd", true, 1);
}

// NRRD files written by hand, with the voxels each must read as: big-endian int16, raw, spacings;
// a detached header with a relative data file and a line skip; gzip with a byte skip; ascii; label
// types read straight into the image (big-endian uint16 and uint32), byte skips -1 and 5.
std::vector<std::pair<std::string, IO::Any_label_image_3>> write_hand_made_nrrds()
{
  std::vector<std::pair<std::string, IO::Any_label_image_3>> files;
  std::vector<std::int16_t> v(4 * 3 * 2);
  for(std::size_t i = 0; i < v.size(); ++i) v[i] = std::int16_t(300 + 7 * i);
  LDC::Labeled_image_3<std::uint16_t> want(4, 3, 2, {0.5, 0.25, 3}, {0, 0, 0});
  for(std::size_t i = 0; i < v.size(); ++i) want.data()[i] = std::uint16_t(v[i]);
  write_bytes(tmp("be16.nrrd"), nrrd_header("type: short\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.25 3\n"
                                            "endian: big\nencoding: raw\n") + bytes_of(v, true));
  files.emplace_back("be16.nrrd", want);

  write_bytes(tmp("detached_data.bin"), "first line to skip\n" + bytes_of(v));
  write_bytes(tmp("detached.nhdr"), "NRRD0004\ntype: int16\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.25 3\n"
                                    "endian: little\nencoding: raw\nline skip: 1\ndata file: detached_data.bin\n");
  files.emplace_back("detached.nhdr", want);

  // The byte skip of gzip data applies to the decompressed bytes.
  write_bytes(tmp("skip_gzip.nrrd"), nrrd_header("type: int16\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.25 3\n"
                                                 "endian: little\nencoding: gzip\nbyte skip: 6\n")
                                       + gzip_bytes("skipme" + bytes_of(v)));
  files.emplace_back("skip_gzip.nrrd", want);

  std::string text;
  for(auto x : v) text += std::to_string(x) + "\n";
  write_bytes(tmp("ascii.nrrd"), nrrd_header("type: ushort\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 0.25 3\n"
                                             "encoding: ascii\n") + text);
  files.emplace_back("ascii.nrrd", want);

  const auto im16 = pattern_image<std::uint16_t>(5, 4, 3, top_label<std::uint16_t>(), {1, 1, 1}, {0, 0, 0});
  write_bytes(tmp("be_u16.nrrd"), nrrd_header("type: uint16\ndimension: 3\nsizes: 5 4 3\nendian: big\nencoding: raw\n")
                                    + bytes_of(im16.data(), true));
  files.emplace_back("be_u16.nrrd", im16);
  const auto im32 = pattern_image<std::uint32_t>(5, 4, 3, top_label<std::uint32_t>(), {1, 1, 1}, {0, 0, 0});
  // "byte skip: -1": the data are the last bytes of the file, whatever precedes them.
  write_bytes(tmp("skip_end.nrrd"), nrrd_header("type: uint32\ndimension: 3\nsizes: 5 4 3\nendian: big\nencoding: raw\n"
                                                "byte skip: -1\n")
                                      + "17 bytes of stuff" + bytes_of(im32.data(), true));
  files.emplace_back("skip_end.nrrd", im32);
  write_bytes(tmp("skip5.nrrd"), nrrd_header("type: uint16\ndimension: 3\nsizes: 5 4 3\nendian: little\nencoding: raw\n"
                                             "byte skip: 5\n")
                                   + "12345" + bytes_of(im16.data()) + "trailing bytes are ignored");
  files.emplace_back("skip5.nrrd", im16);
  return files;
}

TEST(Round_trip, NrrdWrittenByHand)
{
  for(const auto& [name, want] : write_hand_made_nrrds()) {
    SCOPED_TRACE(name);
    std::visit([&](const auto& w) { expect_image(IO::read_label_image(tmp(name)), w); }, want);
  }
  // The reserved label is refused when the labels go straight into the image, too.
  std::vector<std::uint32_t> reserved(8, 3);
  reserved[5] = 0xFFFFFFFFu;
  write_bytes(tmp("reserved.nrrd"), nrrd_header("type: uint32\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n")
                                      + bytes_of(reserved));
  EXPECT_THROW(
    {
      try {
        IO::read_label_image(tmp("reserved.nrrd"));
      } catch(const IO::Read_error& e) {
        EXPECT_NE(std::string(e.what()).find("reserved"), std::string::npos) << e.what();
        throw;
      }
    },
    IO::Read_error);
}

#ifdef LDC_HAS_TEEM
// Raw and gzip NRRD data are decoded by the package, not by teem: teem, still linked for the text
// encodings, reads the same files to the same voxels.
TEST(Round_trip, NrrdRawAndGzipDecodedAsTeemDecodesThem)
{
  nrrd_round_trip<std::uint16_t>("teem16.nrrd", true, 4);
  nrrd_round_trip<std::uint32_t>("teem32raw.nrrd", false, 4);
  std::vector<std::string> files = {"teem16.nrrd", "teem32raw.nrrd"};
  for(const auto& f : write_hand_made_nrrds())
    if(f.first != "ascii.nrrd") files.push_back(f.first);
  for(const std::string& f : files) {
    SCOPED_TRACE(f);
    const std::string path = tmp(f);
    Nrrd* nrrd = nrrdNew();
    ASSERT_EQ(nrrdLoad(nrrd, path.c_str(), nullptr), 0) << "teem refuses " << path;
    const std::size_t n = nrrdElementNumber(nrrd);
    std::vector<double> teem(n);
    for(std::size_t v = 0; v < n; ++v) teem[v] = nrrdDLookup[nrrd->type](nrrd->data, v);
    nrrdNuke(nrrd);
    std::visit([&](const auto& im) {
      ASSERT_EQ(im.number_of_voxels(), n);
      std::size_t differ = 0;
      for(std::size_t v = 0; v < n; ++v) differ += double(im.data()[v]) != teem[v];
      EXPECT_EQ(differ, 0u);
    }, IO::read_label_image(path));
  }
}
#endif

// ------------------------------------------------------------------------------------------------
// The fraction read, for progress displays.

TEST(Read_progress, CountsTheBytesThisProcessReads)
{
  if(IO::internal::bytes_read_by_process() < 0) GTEST_SKIP() << "skipped: /proc/self/io absent";
  const std::size_t size = std::size_t(8) << 20;
  write_bytes(tmp("eight_mb.bin"), std::string(size, 'x'));
  std::vector<double> seen;
  // The poller sleeps an hour: only the explicit poll() below samples.
  IO::internal::Read_progress p([&](double f) { seen.push_back(f); }, std::chrono::hours(1));
  p.expect(size);
  const int fd = ::open(tmp("eight_mb.bin").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  std::vector<char> buf(size / 2);
  ASSERT_EQ(::read(fd, buf.data(), buf.size()), ssize_t(buf.size()));
  ::close(fd);
  p.poll();
  ASSERT_EQ(seen.size(), 1u);
  const double share = IO::internal::Read_progress::read_share;
  EXPECT_GE(seen[0], 0.5 * share);
  EXPECT_LT(seen[0], 0.55 * share) << "only half the file and /proc reads were read";
  p.converted(1, 2);
  p.finish();
  EXPECT_EQ(seen, (std::vector<double>{seen[0], share + (1 - share) / 2, 1.0}));
}

TEST(Read_progress, EveryFormatReportsRisingFractionsEndingWithOne)
{
  // A signed image of 2^23 voxels goes through the conversion, which reports block by block.
  const std::size_t nx = 256, ny = 256, nz = 128;
  std::vector<std::int16_t> v(nx * ny * nz);
  for(std::size_t i = 0; i < v.size(); ++i) v[i] = std::int16_t(i % 1000);
  write_bytes(tmp("big_i16.nrrd"), nrrd_header("type: int16\ndimension: 3\nsizes: 256 256 128\nendian: little\n"
                                               "encoding: raw\n") + bytes_of(v));
  IO::write_nrrd(tmp("progress.nrrd"), pattern_image<std::uint16_t>(30, 20, 10, 5000), true);
  IO::write_inr(tmp("progress.inr.gz"), pattern_image<std::uint8_t>(30, 20, 10, 200));
  write_bytes(tmp("progress.mha"), "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_USHORT\n"
                                   "ElementDataFile = LOCAL\n" + bytes_of(std::vector<std::uint16_t>(24, 7)));
  write_hand_made_nrrds();
  for(const char* f : {"big_i16.nrrd", "progress.nrrd", "progress.inr.gz", "progress.mha", "be16.nrrd", "ascii.nrrd"}) {
    SCOPED_TRACE(f);
    std::vector<double> seen;
    IO::Read_options options;
    options.progress = [&](double x) { seen.push_back(x); };
    IO::read_label_image(tmp(f), options);
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.back(), 1.0);
    for(std::size_t i = 0; i < seen.size(); ++i) {
      EXPECT_GT(seen[i], i == 0 ? 0.0 : seen[i - 1]) << "report " << i;
      EXPECT_LE(seen[i], 1.0);
    }
    if(std::string(f) == "big_i16.nrrd") {
      const double share = IO::internal::Read_progress::read_share;
      EXPECT_TRUE(std::any_of(seen.begin(), seen.end(), [&](double x) { return x > share && x < 1; }))
        << "the conversion of 2 blocks reports before the end";
    }
  }
  // A read that fails never reports the end.
  std::string truncated = read_bytes(tmp("big_i16.nrrd"));
  truncated.resize(truncated.size() / 2);
  write_bytes(tmp("half_i16.nrrd"), truncated);
  std::vector<double> seen;
  IO::Read_options options;
  options.progress = [&](double x) { seen.push_back(x); };
  EXPECT_THROW(IO::read_label_image(tmp("half_i16.nrrd"), options), IO::Read_error);
  EXPECT_TRUE(std::none_of(seen.begin(), seen.end(), [](double x) { return x >= 1; }));
}

#ifdef LDC_HAS_NIFTI
template <class L>
void nifti_round_trip(const std::string& name, int datatype)
{
  const auto im = pattern_image<L>(6, 5, 4, top_label<L>());
  const std::int64_t dims[8] = {3, 6, 5, 4, 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, datatype, 1);
  ASSERT_NE(nim, nullptr);
  std::memcpy(nim->data, im.data().data(), im.data().size() * sizeof(L));
  nim->dx = nim->pixdim[1] = im.spacing()[0];
  nim->dy = nim->pixdim[2] = im.spacing()[1];
  nim->dz = nim->pixdim[3] = im.spacing()[2];
  nim->qform_code = 1;
  nim->quatern_b = nim->quatern_c = nim->quatern_d = 0;
  nim->qfac = 1;
  nim->qoffset_x = im.origin()[0];
  nim->qoffset_y = im.origin()[1];
  nim->qoffset_z = im.origin()[2];
  ASSERT_EQ(nifti_set_filenames(nim, tmp(name).c_str(), 0, 1), 0);
  nifti_image_write(nim);
  nifti_image_free(nim);
  expect_image(IO::read_label_image(tmp(name)), im);
}

TEST(Round_trip, NiftiEveryWidthWrittenByNiftilib)
{
  nifti_round_trip<std::uint8_t>("rt8.nii", DT_UINT8);
  nifti_round_trip<std::uint16_t>("rt16.nii", DT_UINT16);
  nifti_round_trip<std::uint32_t>("rt32.nii", DT_UINT32);
  nifti_round_trip<std::uint16_t>("rt16.nii.gz", DT_UINT16);
  EXPECT_EQ(read_bytes(tmp("rt16.nii.gz")).substr(0, 2), "\x1f\x8b");

  // A 2D NIfTI (dim[0] = 2) is an image with nz = 1.
  const std::vector<std::uint8_t> px = {1, 2, 3, 4, 5, 6};
  write_bytes(tmp("flat.nii"), nifti1_header({2, 3, 2, 9}, DT_UINT8, 8) + bytes_of(px));
  const auto flat = std::get<LDC::Labeled_image_3<std::uint8_t>>(IO::read_label_image(tmp("flat.nii")));
  EXPECT_EQ(flat.dimensions(), (std::array<std::size_t, 3>{3, 2, 1}));
  EXPECT_EQ(flat.data(), px);
}
#endif

#ifdef LDC_HAS_TIFF
template <class L>
void write_tiff_stack(const std::string& path, const LDC::Labeled_image_3<L>& im, std::uint16_t compression,
                      std::uint32_t tile = 0)
{
  TIFF* t = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(t, nullptr);
  const auto d = im.dimensions();
  for(std::size_t k = 0; k < d[2]; ++k) {
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, std::uint32_t(d[0]));
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, std::uint32_t(d[1]));
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, std::uint16_t(8 * sizeof(L)));
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, std::uint16_t(1));
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, std::uint16_t(SAMPLEFORMAT_UINT));
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, std::uint16_t(PHOTOMETRIC_MINISBLACK));
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, std::uint16_t(PLANARCONFIG_CONTIG));
    TIFFSetField(t, TIFFTAG_COMPRESSION, compression);
    TIFFSetField(t, TIFFTAG_SUBFILETYPE, std::uint32_t(FILETYPE_PAGE));
    TIFFSetField(t, TIFFTAG_PAGENUMBER, std::uint16_t(k), std::uint16_t(d[2]));
    const L* slice = im.data().data() + k * d[0] * d[1];
    if(tile) {
      TIFFSetField(t, TIFFTAG_TILEWIDTH, tile);
      TIFFSetField(t, TIFFTAG_TILELENGTH, tile);
      std::vector<L> buf(tile * tile);
      for(std::uint32_t y0 = 0; y0 < d[1]; y0 += tile)
        for(std::uint32_t x0 = 0; x0 < d[0]; x0 += tile) {
          std::fill(buf.begin(), buf.end(), L(0));
          for(std::uint32_t y = y0; y < std::min<std::size_t>(y0 + tile, d[1]); ++y)
            for(std::uint32_t x = x0; x < std::min<std::size_t>(x0 + tile, d[0]); ++x)
              buf[(y - y0) * tile + (x - x0)] = slice[y * d[0] + x];
          ASSERT_GT(TIFFWriteTile(t, buf.data(), x0, y0, 0, 0), 0);
        }
    } else {
      TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, std::uint32_t(2));
      for(std::size_t j = 0; j < d[1]; ++j)
        ASSERT_EQ(TIFFWriteScanline(t, const_cast<L*>(slice + j * d[0]), std::uint32_t(j), 0), 1);
    }
    ASSERT_TRUE(TIFFWriteDirectory(t));
  }
  TIFFClose(t);
}

TEST(Round_trip, TiffStacksWrittenByLibtiff)
{
  const auto im8 = pattern_image<std::uint8_t>(11, 7, 3, 255, {1, 1, 1}, {0, 0, 0});
  write_tiff_stack(tmp("rt8.tif"), im8, COMPRESSION_NONE);
  expect_image(IO::read_label_image(tmp("rt8.tif")), im8);
  const auto im16 = pattern_image<std::uint16_t>(40, 24, 2, 65535, {1, 1, 1}, {0, 0, 0});
  write_tiff_stack(tmp("rt16_lzw.tiff"), im16, COMPRESSION_LZW);
  expect_image(IO::read_label_image(tmp("rt16_lzw.tiff")), im16);
  write_tiff_stack(tmp("rt16_tiled.tif"), im16, COMPRESSION_ADOBE_DEFLATE, 16);
  expect_image(IO::read_label_image(tmp("rt16_tiled.tif")), im16);
  const auto im32 = pattern_image<std::uint32_t>(9, 8, 4, 0xFFFFFFFEull, {1, 1, 1}, {0, 0, 0});
  write_tiff_stack(tmp("rt32.tif"), im32, COMPRESSION_ADOBE_DEFLATE);
  IO::Image_file_info info;
  expect_image(IO::read_label_image(tmp("rt32.tif"), {}, info), im32);
  EXPECT_EQ(info.format, "TIFF stack (4 pages)");
}
#endif

template <class L>
void metaimage_round_trip(const std::string& type, bool compressed, bool msb)
{
  const auto im = pattern_image<L>(5, 4, 3, top_label<L>());
  const std::string fields = "NDims = 3\nDimSize = 5 4 3\nElementSpacing = 0.5 1.25 2\nOffset = -3 4.5 10.25\n"
                             "ElementType = " + type + "\nBinaryData = True\nBinaryDataByteOrderMSB = "
                             + (msb ? "True" : "False") + "\nCompressedData = " + (compressed ? "True" : "False") + "\n";
  std::string data = bytes_of(im.data(), msb);
  if(compressed) data = deflate_bytes(data, false);
  const std::string name = "rt_" + type + (compressed ? "_z" : "") + (msb ? "_msb" : "");
  write_bytes(tmp(name + ".mha"), mha_header(fields) + data);
  expect_image(IO::read_label_image(tmp(name + ".mha")), im);
  write_bytes(tmp(name + ".zraw"), data);
  write_bytes(tmp(name + ".mhd"), mha_header(fields, name + ".zraw"));
  expect_image(IO::read_label_image(tmp(name + ".mhd")), im);
}

TEST(Round_trip, MetaImageEveryWidthWrittenByHand)
{
  metaimage_round_trip<std::uint8_t>("MET_UCHAR", false, false);
  metaimage_round_trip<std::uint16_t>("MET_USHORT", true, false);
  metaimage_round_trip<std::uint32_t>("MET_UINT", false, true);
  metaimage_round_trip<std::uint32_t>("MET_UINT", true, false);
}

TEST(Round_trip, AnalyzeEveryWidthWrittenByHand)
{
  // Analyze has no unsigned 16/32-bit types: 16 and 32-bit labels travel as signed integers.
  const auto im8 = pattern_image<std::uint8_t>(6, 5, 4, 255, {0.5, 1.25, 2}, {0, 0, 0});
  write_bytes(tmp("rt8.hdr"), analyze_header({6, 5, 4}, 2, 8, {0.5f, 1.25f, 2.f}));
  write_bytes(tmp("rt8.img"), bytes_of(im8.data()));
  expect_image(IO::read_label_image(tmp("rt8.hdr")), im8, false);
  expect_image(IO::read_label_image(tmp("rt8.img")), im8, false);
  const auto s = std::get<LDC::Labeled_image_3<std::uint8_t>>(IO::read_label_image(tmp("rt8.hdr"))).spacing();
  EXPECT_EQ(s, (std::array<double, 3>{0.5, 1.25, 2}));

  const auto im16 = pattern_image<std::uint16_t>(6, 5, 4, 32767, {1, 1, 1}, {0, 0, 0});
  std::vector<std::int16_t> v16(im16.data().begin(), im16.data().end());
  write_bytes(tmp("rt16.hdr"), analyze_header({6, 5, 4}, 4, 16, {1, 1, 1}));
  write_bytes(tmp("rt16.img"), bytes_of(v16));
  expect_image(IO::read_label_image(tmp("rt16.hdr")), im16, false);

  const auto im32 = pattern_image<std::uint32_t>(6, 5, 4, 2147483647u, {1, 1, 1}, {0, 0, 0});
  std::vector<std::int32_t> v32(im32.data().begin(), im32.data().end());
  write_bytes(tmp("rt32.hdr"), analyze_header({6, 5, 4}, 8, 32, {1, 1, 1}));
  write_bytes(tmp("rt32.img"), bytes_of(v32));
  expect_image(IO::read_label_image(tmp("rt32.hdr")), im32, false);

  // Every text field full, no NUL anywhere (ImageIO ran strlen past the header on this; found by
  // fuzzing, see test/fuzz/regressions/analyze/).
  std::string full = analyze_header({6, 5, 4}, 2, 8, {0.5f, 1.25f, 2.f});
  full.replace(4, 28, 28, 'x');      // data_type, db_name
  full.replace(56, 12, 12, 'x');     // vox_units, cal_units
  full.replace(148, 168, 168, 'y');  // descrip .. exp_time, hist_un0
  write_bytes(tmp("full_text.hdr"), full);
  write_bytes(tmp("full_text.img"), bytes_of(im8.data()));
  expect_image(IO::read_label_image(tmp("full_text.hdr")), im8, false);
}

TEST(Round_trip, RawEveryWidth)
{
  auto check = [](auto tag, const char* type) {
    typedef decltype(tag) L;
    const auto im = pattern_image<L>(7, 3, 2, top_label<L>(), {2, 3, 4}, {0, 0, 0});
    const std::string path = tmp(std::string("rt_") + type + ".raw");
    write_bytes(path, bytes_of(im.data()));
    IO::Read_options o;
    o.raw_dims = {7, 3, 2};
    o.raw_type = type;
    o.raw_spacing = {2, 3, 4};
    expect_image(IO::read_label_image(path, o), im);
    o.raw_dims = {7, 3, 3};
    EXPECT_THROW(IO::read_label_image(path, o), IO::Read_error);
  };
  check(std::uint8_t(), "uint8");
  check(std::uint16_t(), "uint16");
  check(std::uint32_t(), "uint32");
}

// ------------------------------------------------------------------------------------------------
// Neper tesr, FreeSurfer MGH/MGZ and DREAM3D.

TEST(Round_trip, NeperTesrAsciiAndBinaryEncodings)
{
  auto check = [](const auto& im, const std::string& version, const std::string& encoding, bool cells = true) {
    SCOPED_TRACE(version + " " + encoding);
    const std::string path = tmp("rt_" + version + "_" + encoding + ".tesr");
    write_bytes(path, tesr_bytes(im, version, encoding, cells));
    IO::Image_file_info info;
    expect_image(IO::read_label_image(path, {}, info), im);
    EXPECT_EQ(info.format, "Neper tesr " + version + " (" + encoding + ")");
  };
  const auto im8 = pattern_image<std::uint8_t>(7, 5, 4, 255);
  const auto im16 = pattern_image<std::uint16_t>(7, 5, 4, 65535);
  const auto im32 = pattern_image<std::uint32_t>(7, 5, 4, top_label<std::uint32_t>());
  check(im8, "2.0", "ascii");
  check(im16, "2.1", "ascii", false);
  check(im32, "2.2", "ascii");
  check(im8, "2.2", "binary8");
  check(im16, "2.2", "binary16");
  check(im16, "2.1", "binary16big");
  check(im32, "2.2", "binary32");
  check(im32, "2.0", "binary32big");
  check(pattern_image<std::uint16_t>(9, 4, 1, 65535, {0.5, 1.25, 1}, {-3, 4.5, 0}), "2.2", "binary16");  // 2D
}

TEST(Round_trip, NeperTesrOfTheN100Polycrystal)
{
  // The 100-grain polycrystal of test/data came from a Neper tesr: written back as Neper writes it,
  // it reads as the same grains with the same histogram and components.
  const auto im = std::get<LDC::Labeled_image_3<std::uint8_t>>(
    IO::read_label_image(std::string(LDC_TEST_DATA_DIR) + "/neper_polycrystals/n100_grains.nrrd"));
  write_bytes(tmp("n100.tesr"), tesr_bytes(im, "2.0", "ascii"));
  const auto back = IO::read_label_image(tmp("n100.tesr"));
  expect_image(back, im);
  EXPECT_EQ(as_map(LDC::label_image_statistics(std::get<LDC::Labeled_image_3<std::uint8_t>>(back))),
            reference_statistics(im));
  const Child_run r = run_ldcmesh({"info", tmp("n100.tesr"), "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for(const char* s : {"\"format\": \"Neper tesr 2.0 (ascii)\"", "\"dimensions\": [54, 65, 75]", "\"number_of_labels\": 100"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(Round_trip, FreeSurferMghAndMgzTypes)
{
  // aparc+aseg-like labels (cortical parcels 1000+/2000+), 1 mm voxels.
  const std::uint32_t table[] = {0, 2, 41, 17, 1035, 2035, 77};
  LDC::Labeled_image_3<std::uint16_t> im(6, 5, 4, {1, 1, 1.5}, {0, 0, 0});
  for(std::size_t v = 0; v < im.data().size(); ++v) im.data()[v] = std::uint16_t(table[(v * 7 + v / 5) % 7]);
  // Identity directions: P0 = c - size * dims / 2.
  const std::array<float, 9> identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::string h_int = mgh_header({6, 5, 4}, 1, {1, 1, 1.5f}, identity, {10, -20, 33});
  write_bytes(tmp("aparc.mgh"), h_int + mgh_voxels<std::int32_t>(im));
  LDC::Labeled_image_3<std::uint16_t> want(6, 5, 4, {1, 1, 1.5}, {10 - 3, -20 - 2.5, 33 - 3});
  want.data() = im.data();
  IO::Image_file_info info;
  expect_image(IO::read_label_image(tmp("aparc.mgh"), {}, info), want);
  EXPECT_EQ(info.format, "FreeSurfer MGH");
  EXPECT_EQ(info.file_voxel_type, "int32");
  write_bytes(tmp("aparc.mgz"), gzip_bytes(h_int + mgh_voxels<std::int32_t>(im)));
  expect_image(IO::read_label_image(tmp("aparc.mgz"), {}, info), want);
  EXPECT_EQ(info.format, "FreeSurfer MGZ (gzip)");
  write_bytes(tmp("short.mgz"), gzip_bytes(mgh_header({6, 5, 4}, 4, {1, 1, 1.5f}, identity, {10, -20, 33})
                                           + mgh_voxels<std::int16_t>(im)));
  expect_image(IO::read_label_image(tmp("short.mgz")), want);

  // Conformed (LIA) directions, as FreeSurfer's recon-all writes: x -> -R, y -> -S, z -> +A.
  LDC::Labeled_image_3<std::uint8_t> small(4, 3, 2, {1, 1, 1}, {0, 0, 0});
  for(std::size_t v = 0; v < small.data().size(); ++v) small.data()[v] = std::uint8_t(v % 5 * 10);
  const std::array<float, 9> lia{-1, 0, 0, 0, 0, -1, 0, 1, 0};
  write_bytes(tmp("aseg.mgh"), mgh_header({4, 3, 2}, 0, {1, 1, 1}, lia, {1.5f, 2, -4}) + mgh_voxels<std::uint8_t>(small));
  // P0 = c - (x_dir * 4/2 + y_dir * 3/2 + z_dir * 2/2) = (1.5 + 2, 2 - 1, -4 + 1.5).
  LDC::Labeled_image_3<std::uint8_t> want8(4, 3, 2, {1, 1, 1}, {3.5, 1, -2.5});
  want8.data() = small.data();
  expect_image(IO::read_label_image(tmp("aseg.mgh"), {}, info), want8);
  EXPECT_EQ(info.file_voxel_type, "uint8");

  // Float volumes need rounding, as everywhere.
  write_bytes(tmp("float.mgh"), mgh_header({4, 3, 2}, 3, {1, 1, 1}, identity, {0, 0, 0}) + mgh_voxels<float>(small));
  EXPECT_THROW(IO::read_label_image(tmp("float.mgh")), IO::Read_error);
  IO::Read_options round;
  round.round_float = true;
  expect_image(IO::read_label_image(tmp("float.mgh"), round), small, false);

  const Child_run r = run_ldcmesh({"info", tmp("aparc.mgz"), "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for(const char* s : {"\"dimensions\": [6, 5, 4]", "\"spacing\": [1, 1, 1.5]", "\"origin\": [7, -22.5, 30]",
                       "\"voxel_type\": \"uint16\"", "\"number_of_labels\": 7", "{\"label\": 2035, "})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(Real_files, FormatSeedsAreOneGrainMap)
{
  // test/data/format_seeds: one grain map written by h5py, Python's gzip and as text; every reader
  // must find the same voxels.
  const std::string d = std::string(LDC_TEST_DATA_DIR) + "/format_seeds/";
  const auto ref = IO::read_label_image(d + "grains_binary16.tesr");
  ASSERT_TRUE(std::holds_alternative<LDC::Labeled_image_3<std::uint16_t>>(ref));
  const auto& im = std::get<LDC::Labeled_image_3<std::uint16_t>>(ref);
  EXPECT_EQ(im.dimensions(), (std::array<std::size_t, 3>{9, 7, 5}));
  EXPECT_EQ(im.label(4, 3, 2), 1035u);
  std::vector<std::string> seeds{"grains_ascii.tesr", "grains.mgz"};
#ifdef LDC_HAS_HDF5
  seeds.push_back("grains.dream3d");
#endif
  for(const std::string& s : seeds) {
    SCOPED_TRACE(s);
    expect_image(IO::read_label_image(d + s), im, false);
  }
}

#ifdef LDC_HAS_HDF5
TEST(Round_trip, Dream3dFeatureIdsAndNamedArrays)
{
  const auto im = pattern_image<std::uint32_t>(7, 5, 4, 2147483647u, {0.5, 1.25, 2}, {-3, 4.5, 10.25});
  for(bool chunked : {false, true}) {
    SCOPED_TRACE(chunked ? "chunked, gzip" : "contiguous");
    const std::string path = tmp(chunked ? "chunked.dream3d" : "plain.dream3d");
    write_dream3d(path, im, chunked);
    IO::Image_file_info info;
    expect_image(IO::read_label_image(path, {}, info), im);
    EXPECT_EQ(info.format, "DREAM3D (/DataContainers/ImageDataContainer/CellData/FeatureIds)");
    EXPECT_EQ(info.file_voxel_type, "int32");
  }
  IO::Read_options o;
  o.array_path = "DataContainers/ImageDataContainer/CellData/Phases";
  const auto phases = std::get<LDC::Labeled_image_3<std::uint8_t>>(IO::read_label_image(tmp("plain.dream3d"), o));
  for(std::size_t v = 0; v < phases.data().size(); ++v) ASSERT_EQ(phases.data()[v], im.data()[v] % 3 + 1) << v;

  const Child_run r = run_ldcmesh({"info", tmp("plain.dream3d"), "--json", "--array",
                                   "/DataContainers/ImageDataContainer/CellData/Phases"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for(const char* s : {"\"dimensions\": [7, 5, 4]", "\"spacing\": [0.5, 1.25, 2]", "\"origin\": [-3, 4.5, 10.25]",
                       "\"number_of_labels\": 3", "\"file_voxel_type\": \"uint8\""})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  // A DREAM3D grain map meshes like any other image.
  const auto grains = std::get<LDC::Labeled_image_3<std::uint16_t>>(
    IO::read_label_image(std::string(LDC_TEST_DATA_DIR) + "/in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd"));
  LDC::Labeled_image_3<std::uint32_t> g32(60, 80, 100, grains.spacing(), grains.origin());
  std::copy(grains.data().begin(), grains.data().end(), g32.data().begin());
  write_dream3d(tmp("in100.dream3d"), g32, true);
  const auto back = IO::read_label_image(tmp("in100.dream3d"));
  expect_image(back, grains, false);
  const Child_run bad = run_ldcmesh({"info", tmp("in100.dream3d"), "--array", "/nowhere"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("no dataset '/nowhere'"), std::string::npos) << bad.err;
}

TEST(Hostile_headers, CorruptHdf5GetsOneLine)
{
  // Found by scripts/fuzz (dream3d): an object header claiming 200 GB of metadata. HDF5 fails to
  // allocate it, cannot close the file afterwards and used to print "HDF5: infinite loop closing
  // library" at exit, below ldcmesh's own error line.
  const std::string path = std::string(LDC_SOURCE_DIR) + "/test/fuzz/regressions/dream3d/h5-huge-metadata.dream3d";
  Child_run r = run_ldcmesh({"info", path});
  EXPECT_EQ(r.exit_code, 1);
  if(under_asan) {
    // ASan says that HDF5's 200 GB malloc got NULL (allocator_may_return_null, scripts/test):
    // its line, not ldcmesh's, is dropped.
    const std::string warning = "WARNING: AddressSanitizer failed to allocate";
    std::string kept;
    std::istringstream lines(r.err);
    for(std::string line; std::getline(lines, line);)
      if(!(line.rfind("==", 0) == 0 && line.find(warning) != std::string::npos)) kept += line + "\n";
    r.err = kept;
  }
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("ldcmesh info: " + path + ": ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Real_files, Dream3dSampleWhenPresent)
{
  // DREAM3D's own example output (Small IN100), when the shared data beside the clone has it.
  const std::string sample = std::string(LDC_SOURCE_DIR) + "/../shared/data/dream3d/SmallIN100.dream3d";
  if(!std::ifstream(sample)) GTEST_SKIP() << "skipped: " << sample << " absent";
  IO::Image_file_info info;
  const auto any = IO::read_label_image(sample, {}, info);
  std::visit([](const auto& im) {
    EXPECT_GT(im.number_of_voxels(), 0u);
    EXPECT_GT(LDC::label_image_statistics(im).labels.size(), 100u);
  }, any);
}
#endif

TEST(Conversion, FloatNeedsRoundingAndLabelsAreNonNegative)
{
  std::vector<float> f = {0.f, 1.f, 2.4f, 2.6f, 299.5f, 7.f, 0.2f, 1.f};
  write_bytes(tmp("float.nrrd"), nrrd_header("type: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n")
                                   + bytes_of(f));
  try {
    IO::read_label_image(tmp("float.nrrd"));
    ADD_FAILURE() << "float image accepted without round_float";
  } catch(const IO::Read_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(tmp("float.nrrd") + ": voxel type float32 is not a label image", 0), 0u) << e.what();
  }
  IO::Read_options o;
  o.round_float = true;
  const auto im = std::get<LDC::Labeled_image_3<std::uint16_t>>(IO::read_label_image(tmp("float.nrrd"), o));
  EXPECT_EQ(im.data(), (std::vector<std::uint16_t>{0, 1, 2, 3, 300, 7, 0, 1}));

  std::vector<std::int16_t> neg = {0, 3, -2, 5};
  write_bytes(tmp("negative.nrrd"), nrrd_header("type: int16\ndimension: 2\nsizes: 2 2\nendian: little\nencoding: raw\n")
                                      + bytes_of(neg));
  try {
    IO::read_label_image(tmp("negative.nrrd"));
    ADD_FAILURE() << "negative label accepted";
  } catch(const IO::Read_error& e) {
    EXPECT_NE(std::string(e.what()).find("negative label -2 at voxel (0, 1, 0)"), std::string::npos) << e.what();
  }

  std::vector<std::uint32_t> reserved = {1, 0xFFFFFFFFu};
  write_bytes(tmp("reserved.nrrd"), nrrd_header("type: uint32\ndimension: 2\nsizes: 2 1\nendian: little\nencoding: raw\n")
                                      + bytes_of(reserved));
  EXPECT_THROW(IO::read_label_image(tmp("reserved.nrrd")), IO::Read_error);
  // The largest allowed label survives (it is in every 32-bit round trip too).
  reserved[1] = 0xFFFFFFFEu;
  write_bytes(tmp("largest.nrrd"), nrrd_header("type: uint32\ndimension: 2\nsizes: 2 1\nendian: little\nencoding: raw\n")
                                     + bytes_of(reserved));
  EXPECT_EQ(std::get<LDC::Labeled_image_3<std::uint32_t>>(IO::read_label_image(tmp("largest.nrrd"))).data()[1],
            0xFFFFFFFEu);
}

// ================================================================================================
// Real files written by others.

namespace {
/// CGAL's liver image, from the data archive of Debian's libcgal-demo (0.4 s to extract).
const char* const liver_archive = "/usr/share/doc/libcgal-dev/data.tar.gz";

std::string extract_liver()
{
  const std::string cmd = "tar -xzf /usr/share/doc/libcgal-dev/data.tar.gz -C '" + tmp_dir() + "' data/images/liver.inr.gz";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return tmp("data/images/liver.inr.gz");
}
} // namespace

TEST(Real_files, CgalLiverHistogram)
{
  if(!std::ifstream(liver_archive)) GTEST_SKIP() << "skipped: " << liver_archive << " absent (package libcgal-demo)";
  const std::string liver = extract_liver();
  IO::Image_file_info info;
  const auto any = IO::read_label_image(liver, {}, info);
  ASSERT_TRUE(std::holds_alternative<LDC::Labeled_image_3<std::uint8_t>>(any));
  const auto& im = std::get<LDC::Labeled_image_3<std::uint8_t>>(any);
  EXPECT_EQ(im.dimensions(), (std::array<std::size_t, 3>{438, 353, 165}));
  EXPECT_EQ(info.format, "INR (gzip)");
  const auto st = as_map(LDC::label_image_statistics(im));
  ASSERT_EQ(st.size(), 5u);
  EXPECT_EQ(st.at(0).first, 22019024u);
  EXPECT_EQ(st.at(84).first, 2u);
  EXPECT_EQ(st.at(85).first, 17702u);
  EXPECT_EQ(st.at(127).first, 314086u);
  EXPECT_EQ(st.at(255).first, 3160496u);

  // The same through the command line, in JSON.
  const Child_run r = run_ldcmesh({"info", liver, "--json"}, rlim_t(1) << 32);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for(const char* s : {"\"dimensions\": [438, 353, 165]", "\"voxel_type\": \"uint8\"", "\"number_of_labels\": 5",
                       "{\"label\": 0, \"voxels\": 22019024, ", "{\"label\": 84, \"voxels\": 2, \"components\": 1}",
                       "{\"label\": 85, \"voxels\": 17702, ", "{\"label\": 127, \"voxels\": 314086, ",
                       "{\"label\": 255, \"voxels\": 3160496, "})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(Real_files, SharedNrrdVolumesMatchTheirReadme)
{
  const std::string d = LDC_TEST_DATA_DIR;
  struct Expect
  {
    const char* file;
    std::array<std::size_t, 3> dims;
    std::size_t labels;
    const char* type;
  };
  const Expect expected[] = {
    {"/neper_polycrystals/n27-id1_grain_map.nrrd", {64, 64, 64}, 27, "uint8"},
    {"/neper_polycrystals/n100_grains.nrrd", {54, 65, 75}, 100, "uint8"},
    {"/labdct_al1050/al1050_grainid.nrrd", {109, 103, 64}, 106, "uint8"},
    {"/in100_ebsd_crop/smallin100_crop60x80x100_origids.nrrd", {60, 80, 100}, 373, "uint16"},
    {"/in100_ebsd_crop/smallin100_crop60x80x100_connected406.nrrd", {60, 80, 100}, 406, "uint16"},
    {"/cleaver_mickey/mickey.nrrd", {63, 63, 63}, 5, "uint16"},
  };
  for(const auto& e : expected) {
    SCOPED_TRACE(e.file);
    const auto any = IO::read_label_image(d + e.file);
    EXPECT_EQ(IO::voxel_type_name(any), e.type);
    std::visit([&](const auto& im) {
      EXPECT_EQ(im.dimensions(), e.dims);
      EXPECT_EQ(LDC::label_image_statistics(im).labels.size(), e.labels);
    }, any);
  }
  // README: al1050 has 105 grains and label 0 on 542 voxels, spacing 2.5 um (in mm).
  const auto al = std::get<LDC::Labeled_image_3<std::uint8_t>>(IO::read_label_image(d + "/labdct_al1050/al1050_grainid.nrrd"));
  const auto st = as_map(LDC::label_image_statistics(al));
  EXPECT_EQ(st.at(0).first, 542u);
  EXPECT_DOUBLE_EQ(al.spacing()[0], 0.0025);
  // mickey: no label 0, labels 1..5.
  const auto mickey = std::get<LDC::Labeled_image_3<std::uint16_t>>(IO::read_label_image(d + "/cleaver_mickey/mickey.nrrd"));
  const auto ms = as_map(LDC::label_image_statistics(mickey));
  EXPECT_EQ(ms.begin()->first, 1u);
  EXPECT_EQ(ms.rbegin()->first, 5u);
}

TEST(Real_files, In100ComponentsAgreeWithDream3dConnectedFeatures)
{
  // DREAM3D split the crop's features into face-connected pieces (the *_connected406 file). Each
  // original id must have as many 6-connected components as there are connected-feature ids on its
  // voxels; and every connected feature is a single component.
  const std::string d = std::string(LDC_TEST_DATA_DIR) + "/in100_ebsd_crop/";
  const auto orig = std::get<LDC::Labeled_image_3<std::uint16_t>>(IO::read_label_image(d + "smallin100_crop60x80x100_origids.nrrd"));
  const auto conn = std::get<LDC::Labeled_image_3<std::uint16_t>>(IO::read_label_image(d + "smallin100_crop60x80x100_connected406.nrrd"));
  std::map<std::uint32_t, std::set<std::uint32_t>> pieces;
  for(std::size_t v = 0; v < orig.number_of_voxels(); ++v) pieces[orig.data()[v]].insert(conn.data()[v]);
  std::size_t multi = 0;
  for(const auto& l : LDC::label_image_statistics(orig).labels) {
    EXPECT_EQ(l.components, pieces.at(l.label).size()) << "original id " << l.label;
    multi += l.components > 1;
  }
  EXPECT_GT(multi, 10u);  // README: some ids have several disconnected pieces
  for(const auto& l : LDC::label_image_statistics(conn).labels) EXPECT_EQ(l.components, 1u) << "feature " << l.label;
  expect_statistics_match_reference(orig);
}

// ================================================================================================
// Hostile input: generated here, one file per failure kind.

namespace {

struct Malformed
{
  std::string name;     // file name in the temporary directory
  std::string bytes;    // its content
  std::string message;  // what the one-line error must say
  std::vector<std::string> extra_args = {};
  int exit_code = 1;
};

std::vector<Malformed> malformed_corpus()
{
  std::vector<Malformed> c;
  const std::string inr_u8 = "TYPE=unsigned fixed\nPIXSIZE=8 bits\nCPU=decm\n";
  const std::string gzip_garbage = std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", 10) + "\xff\xff\xff garbage";
  // 10^12 voxels claimed.
  c.push_back({"huge.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 10000 10000 10000\nencoding: raw\n") + "x",
               "claim 1000000000000 voxels, more than the limit"});
  c.push_back({"huge.inr", inr_header("XDIM=10000\nYDIM=10000\nZDIM=10000\n" + inr_u8) + "x",
               "claim 1000000000000 voxels, more than the limit"});
  c.push_back({"huge.mha", mha_header("NDims = 3\nDimSize = 10000 10000 10000\nElementType = MET_UCHAR\n") + "x",
               "claim 1000000000000 voxels, more than the limit"});
  c.push_back({"overflow.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\nencoding: raw\n"),
               "overflow the voxel count"});
#ifdef LDC_HAS_NIFTI
  c.push_back({"huge.nii", nifti1_header({3, 10000, 10000, 10000}, 2, 8) + "x",
               "claim 1000000000000 voxels, more than the limit"});
#endif
#ifdef LDC_HAS_TIFF
  {
    // Hand-made one-page TIFFs: W x H pixels in one strip of `count` bytes at `offset` (0: right
    // after the directory), followed by 16 bytes of data.
    auto tiff = [](std::uint32_t w, std::uint32_t h, std::uint32_t offset, std::uint32_t count,
                   std::uint32_t compression = 1) {
      std::string t = "II";
      t += pod(std::uint16_t(42)) + pod(std::uint32_t(8));
      struct E { std::uint16_t tag, type; std::uint32_t count, value; };
      const std::uint32_t data_at = offset ? offset : 8 + 2 + 8 * 12 + 4;
      const E e[8] = {{256, 4, 1, w}, {257, 4, 1, h}, {258, 3, 1, 8}, {259, 3, 1, compression},
                      {262, 3, 1, 1}, {273, 4, 1, data_at}, {278, 4, 1, h}, {279, 4, 1, count}};
      t += pod(std::uint16_t(8));
      for(const E& x : e) t += pod(x.tag) + pod(x.type) + pod(x.count) + pod(x.value);
      return t + pod(std::uint32_t(0)) + std::string(16, '\0');
    };
    c.push_back({"huge.tif", tiff(1000000, 1000000, 0, 16), "claim 1000000000000 voxels, more than the limit"});
    c.push_back({"short_strip.tif", tiff(1000, 1000, 0, 16, COMPRESSION_ADOBE_DEFLATE),
                 "truncated data: TIFF page 0 strip 0 has 16 bytes for 1000000 decoded bytes"});
    c.push_back({"far_strip.tif", tiff(100, 100, 100000, 10000), "truncated data: TIFF page 0 strip 0 lies beyond the end of the file"});
  }
#endif
#ifdef LDC_HAS_TIFF
  {
    // A real stack cut in half: the later pages' strips and directories are gone.
    const auto im = pattern_image<std::uint16_t>(64, 64, 8, 65535, {1, 1, 1}, {0, 0, 0});
    write_tiff_stack(tmp("whole.tif"), im, COMPRESSION_NONE);
    const std::string whole = read_bytes(tmp("whole.tif"));
    c.push_back({"truncated.tif", whole.substr(0, whole.size() / 2), "truncated"});
    c.push_back({"garbage.tif", std::string("II*\0\x10\0\0\0", 8) + std::string(40, '\x7f'), "not a readable TIFF file"});
  }
#endif
  // Negative and zero dimensions.
  c.push_back({"negative.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: -5 64 64\nencoding: raw\n"),
               "dimension x is -5 (dimensions must be positive)"});
  c.push_back({"negative.inr", inr_header("XDIM=64\nYDIM=-5\nZDIM=64\n" + inr_u8), "dimension y is -5"});
  c.push_back({"zero.mha", mha_header("NDims = 3\nDimSize = 4 4 0\nElementType = MET_UCHAR\n"), "dimension z is 0"});
#ifdef LDC_HAS_NIFTI
  c.push_back({"negative.nii", nifti1_header({3, 4, -7, 4}, 2, 8), "dimension y is -7"});
#endif
  {
    std::string h = analyze_header({4, 4, 0}, 2, 8, {1, 1, 1});
    c.push_back({"zero.hdr", h, "dimension z is 0"});
  }
  // Unknown voxel types.
  c.push_back({"type.nrrd", nrrd_header("type: complex\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"), "unknown voxel type 'complex'"});
  c.push_back({"type.inr", inr_header("XDIM=2\nYDIM=2\nZDIM=2\nTYPE=packed bits\nPIXSIZE=8 bits\nCPU=decm\n"),
               "unknown voxel type 'TYPE=packed bits'"});
  c.push_back({"type.mha", mha_header("NDims = 3\nDimSize = 2 2 2\nElementType = MET_STRING\n"), "unknown voxel type 'MET_STRING'"});
#ifdef LDC_HAS_NIFTI
  c.push_back({"type.nii", nifti1_header({3, 2, 2, 2}, 32, 64) + std::string(64, '\0'), "unknown or unsupported NIfTI voxel type (datatype 32)"});
#endif
  // Truncated data: plausible headers (10^9 voxels, under the limit) over almost no data.
  c.push_back({"truncated.nrrd", nrrd_header("type: uint16\ndimension: 3\nsizes: 1000 1000 1000\nendian: little\nencoding: raw\n")
                                   + std::string(100, '\0'), "truncated data: 100 of 2000000000 bytes present"});
  c.push_back({"truncated.inr", inr_header("XDIM=1000\nYDIM=1000\nZDIM=1000\n" + inr_u8) + std::string(10, '\0'),
               "truncated data"});
  c.push_back({"truncated.mha", mha_header("NDims = 3\nDimSize = 1000 1000 1000\nElementType = MET_UINT\n") + "abc",
               "truncated data: 3 of 4000000000 bytes present"});
  {
    std::string full = inr_header("XDIM=100\nYDIM=100\nZDIM=100\n" + inr_u8) + std::string(1000000, '\7');
    const std::string gz = gzip_bytes(full);
    c.push_back({"truncated.inr.gz", gz.substr(0, gz.size() / 2), "truncated compressed data"});
    c.push_back({"truncated_gzip.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 1000 1000 1000\nencoding: gzip\n")
                                          + gzip_bytes(std::string(100000, '\1')),
                 "truncated data: 100000 of 1000000000 decompressed bytes present"});
  }
#ifdef LDC_HAS_NIFTI
  c.push_back({"truncated.nii", nifti1_header({3, 1000, 1000, 1000}, 512, 16) + std::string(64, '\0'), "truncated data"});
#endif
  c.push_back({"truncated.hdr", analyze_header({1000, 1000, 1000}, 2, 8, {1, 1, 1}), "truncated data"});
  // Garbage gzip.
  c.push_back({"garbage.inr.gz", gzip_garbage, "corrupt compressed data"});
  c.push_back({"garbage_gzip.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 10 10 10\nencoding: gzip\n") + gzip_garbage,
               "corrupt compressed data"});
  c.push_back({"nogzip.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 10 10 10\nencoding: gzip\n") + std::string(2000, 'z'),
               "does not start with the gzip magic bytes"});
  c.push_back({"garbage.mha", mha_header("NDims = 3\nDimSize = 10 10 10\nElementType = MET_UCHAR\nCompressedData = True\n")
                                + "\x78\x9c\xff\xff\xff\xff garbage", "corrupt compressed data"});
#ifdef LDC_HAS_NIFTI
  c.push_back({"garbage.nii.gz", gzip_garbage, "corrupt compressed data"});
  c.push_back({"notgzip.nii.gz", nifti1_header({3, 2, 2, 2}, 2, 8) + std::string(8, '\0'), "not a gzip file"});
#endif
  // Float data without round_float.
  c.push_back({"float.nrrd", nrrd_header("type: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n") + std::string(32, '\0'),
               "voxel type float32 is not a label image"});
  c.push_back({"float.inr", inr_header("XDIM=2\nYDIM=2\nZDIM=2\nTYPE=float\nPIXSIZE=64 bits\nCPU=decm\n") + std::string(64, '\0'),
               "voxel type float64 is not a label image"});
#ifdef LDC_HAS_NIFTI
  c.push_back({"float.nii", nifti1_header({3, 2, 2, 2}, 16, 32) + std::string(32, '\0'), "voxel type float32 is not a label image"});
#endif
  // Labels the meshers cannot take.
  c.push_back({"reserved.nrrd", nrrd_header("type: uint32\ndimension: 2\nsizes: 1 1\nendian: little\nencoding: raw\n")
                                  + std::string(4, '\xff'), "uses label 4294967295 (0xFFFFFFFF), which is reserved"});
  c.push_back({"negative_label.mha", mha_header("NDims = 2\nDimSize = 2 1\nElementType = MET_CHAR\n") + "\x01\xfe",
               "negative label -2 at voxel (1, 0, 0)"});
  // Not what the extension says, or no known extension.
  c.push_back({"notnrrd.nrrd", "P5 this is a PGM\n", "not a NRRD file"});
  c.push_back({"notinr.inr", std::string(300, 'a'), "not an INR file"});
  c.push_back({"unknown.xyz", "data", "unknown image format"});
  // Wrong options: exit 2.
  c.push_back({"options.nrrd", nrrd_header("type: uint8\ndimension: 2\nsizes: 1 1\nencoding: raw\n") + "\1", "unknown option '--bogus'",
               {"--bogus"}, 2});
  c.push_back({"options2.nrrd", nrrd_header("type: uint8\ndimension: 2\nsizes: 1 1\nencoding: raw\n") + "\1",
               "--dims, --type and --spacing apply to .raw files only", {"--dims", "1", "1", "1"}, 2});
  c.push_back({"options.raw", std::string(8, '\0'), "--type must be uint8, uint16 or uint32, not 'float32'",
               {"--dims", "2", "2", "2", "--type", "float32"}, 2});
  c.push_back({"options2.raw", std::string(8, '\0'), "--dims expects positive integers, got '-2'",
               {"--dims", "2", "-2", "2", "--type", "uint8"}, 2});
  c.push_back({"missing.raw", std::string(8, '\0'), "a .raw file needs --dims X Y Z and --type", {}, 2});
  c.push_back({"size.raw", std::string(7, '\0'), "raw file has 7 bytes, but 2 x 2 x 2 uint8 voxels are 8 bytes",
               {"--dims", "2", "2", "2", "--type", "uint8"}});
  // Found by fuzzing (test/fuzz): teem leaks memory on these, so the checked header refuses them first.
  const std::string nrrd_tail = "type: uint8\ndimension: 2\nsizes: 1 1\nencoding: raw\n";
  c.push_back({"kinds_first.nrrd", nrrd_header("kinds: domain domain\n" + nrrd_tail) + "\1",
               "NRRD field 'kinds:' comes before 'dimension:'"});
  c.push_back({"labels.nrrd", nrrd_header(nrrd_tail + "labels: \"x\" \"y\n") + "\1", "bad NRRD labels '\"x\" \"y'"});
  c.push_back({"nul.nrrd", nrrd_header(nrrd_tail + std::string("content: a\0b\n", 13)) + "\1", "NUL byte in the NRRD header"});
  c.push_back({"magic.nrrd", "NRRD0004nanseed\n" + nrrd_tail + "\n\1", "unsupported NRRD version 'NRRD0004nanseed'"});
  c.push_back({"long_field.nrrd", nrrd_header(nrrd_tail + std::string(3000, 'f') + ": 1\n") + "\1",
               "unknown NRRD field '" + std::string(64, 'f') + "'"});
  c.push_back({"long_space.nrrd", nrrd_header(nrrd_tail + "space: " + std::string(3000, 's') + "\n") + "\1",
               "unknown NRRD space '" + std::string(64, 's') + "'"});
  c.push_back({"block_size.nrrd", nrrd_header(nrrd_tail + "blocksize: 3s\n") + "\1", "bad NRRD block size '3s'"});
  c.push_back({"twice.nrrd", nrrd_header(nrrd_tail + "sizes: 1 1\n") + "\1", "NRRD field 'sizes:' appears twice"});
  // Neper tesr.
  {
    const std::string head = "***tesr\n **format\n   2.2\n **general\n   3\n";
    c.push_back({"huge.tesr", head + "   10000 10000 10000\n   1 1 1\n **data\n   binary8\nx", "claim 1000000000000 voxels, more than the limit"});
    c.push_back({"negative.tesr", head + "   4 -5 4\n   1 1 1\n **data\n   ascii\n1", "dimension y is -5"});
    c.push_back({"truncated.tesr", head + "   1000 1000 1000\n   1 1 1\n **data\n   binary16\n" + std::string(100, '\1'),
                 "truncated data: 100 of 2000000000 bytes present"});
    c.push_back({"truncated_ascii.tesr", head + "   1000 1000 100\n   1 1 1\n **data\n   ascii\n1 2 3 4\n",
                 "truncated data: 8 bytes of text cannot hold 100000000 voxel ids"});
    c.push_back({"short_ascii.tesr", head + "   2 2 2\n   1 1 1\n **data\n   ascii\n1 2 3 4 5 6 7\n\n\n\n\n\n\n\n",
                 "truncated data: 7 of 8 voxel ids present"});
    c.push_back({"badid.tesr", head + "   2 2 1\n   1 1 1\n **data\n   ascii\n1 2 x 4\n", "bad voxel id at voxel (0, 1, 0)"});
    c.push_back({"encoding.tesr", head + "   2 2 1\n   1 1 1\n **data\n   binary64\n" + std::string(32, '\0'),
                 "unknown Neper tesr data encoding 'binary64'"});
    c.push_back({"spacing.tesr", head + "   2 2 1\n   1 0 1\n **data\n   binary8\n" + std::string(4, '\0'),
                 "invalid voxel spacing 0 along y"});
    c.push_back({"nodata.tesr", head + "   2 2 1\n   1 1 1\n***end\n", "Neper tesr file without '**data'"});
    c.push_back({"nottesr.tesr", "***tess\n **format\n   3.4\n", "not a Neper tesr file"});
    c.push_back({"version.tesr", "***tesr\n **format\n   1.9\n", "unsupported Neper tesr format version '1.9'"});
  }
  // FreeSurfer MGH / MGZ.
  {
    const std::array<float, 9> id{1, 0, 0, 0, 1, 0, 0, 0, 1};
    c.push_back({"huge.mgh", mgh_header({10000, 10000, 10000}, 0, {1, 1, 1}, id, {0, 0, 0}) + "x",
                 "claim 1000000000000 voxels, more than the limit"});
    c.push_back({"negative.mgh", mgh_header({4, -3, 4}, 0, {1, 1, 1}, id, {0, 0, 0}), "dimension y is -3"});
    c.push_back({"truncated.mgh", mgh_header({1000, 1000, 1000}, 1, {1, 1, 1}, id, {0, 0, 0}) + std::string(100, '\0'),
                 "truncated data: 384 of 4000000284 bytes present"});
    c.push_back({"truncated.mgz", gzip_bytes(mgh_header({1000, 1000, 100}, 4, {1, 1, 1}, id, {0, 0, 0}) + std::string(100000, '\0')),
                 "truncated data: 100284 of 200000284 decompressed bytes present"});
    c.push_back({"type.mgh", mgh_header({2, 2, 2}, 7, {1, 1, 1}, id, {0, 0, 0}) + std::string(64, '\0'),
                 "unknown or unsupported MGH voxel type 7"});
    c.push_back({"frames.mgh", mgh_header({2, 2, 2}, 0, {1, 1, 1}, id, {0, 0, 0}, 5) + std::string(40, '\0'),
                 "MGH image has 5 frames: a 4D image is not a label image"});
    c.push_back({"version.mgh", mgh_header({2, 2, 2}, 0, {1, 1, 1}, id, {0, 0, 0}, 1, 2) + std::string(8, '\0'),
                 "not an MGH file (version 2, expected 1)"});
    c.push_back({"float.mgh", mgh_header({2, 2, 2}, 3, {1, 1, 1}, id, {0, 0, 0}) + std::string(32, '\0'),
                 "voxel type float32 is not a label image"});
    c.push_back({"negative_label.mgh", mgh_header({2, 1, 1}, 4, {1, 1, 1}, id, {0, 0, 0}) + be_bytes(std::int16_t(3))
                                         + be_bytes(std::int16_t(-7)), "negative label -7 at voxel (1, 0, 0)"});
    c.push_back({"spacing.mgh", mgh_header({2, 2, 2}, 0, {1, -1, 1}, id, {0, 0, 0}) + std::string(8, '\0'),
                 "invalid voxel spacing -1 along y"});
    c.push_back({"short.mgh", std::string(40, '\0'), "truncated MGH header"});
    c.push_back({"notgzip.mgz", mgh_header({2, 2, 2}, 0, {1, 1, 1}, id, {0, 0, 0}) + std::string(8, '\0'), "not a gzip file"});
    c.push_back({"garbage.mgz", gzip_garbage, "corrupt compressed data"});
  }
#ifdef LDC_HAS_HDF5
  // DREAM3D: HDF5 files made by libhdf5, then damaged.
  {
    const auto im = pattern_image<std::uint32_t>(6, 5, 4, 1000, {1, 1, 1}, {0, 0, 0});
    write_dream3d(tmp("m_huge.dream3d"), im, false, {10000, 10000, 10000});
    c.push_back({"huge.dream3d", read_bytes(tmp("m_huge.dream3d")), "claim 1000000000000 voxels, more than the limit"});
    write_dream3d(tmp("m_shape.dream3d"), im, false, {6, 5, 5});
    c.push_back({"shape.dream3d", read_bytes(tmp("m_shape.dream3d")), "array '/DataContainers/ImageDataContainer/CellData/FeatureIds' is 6 x 5 x 4, the geometry 6 x 5 x 5"});
    write_dream3d(tmp("m_zero.dream3d"), im, false, {6, 0, 4});
    c.push_back({"zero.dream3d", read_bytes(tmp("m_zero.dream3d")), "dimension y is 0"});
    write_dream3d(tmp("m_vector.dream3d"), im, false, {0, 0, 0}, 3);
    c.push_back({"vector.dream3d", read_bytes(tmp("m_vector.dream3d")), "has 3 components per voxel: not a label array"});
    write_dream3d(tmp("m_whole.dream3d"), im, false);
    const std::string whole = read_bytes(tmp("m_whole.dream3d"));
    c.push_back({"truncated.dream3d", whole.substr(0, whole.size() / 2), "HDF5 cannot open the file"});
    c.push_back({"garbage.dream3d", std::string(4096, 'x'), "not an HDF5 file"});
    // An HDF5 file that is not DREAM3D's.
    {
      IO::internal::H5_handle f(H5Fcreate(tmp("m_plain.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    }
    c.push_back({"plain.dream3d", read_bytes(tmp("m_plain.h5")), "no /DataContainers group: not a DREAM3D file"});
  }
#endif
  c.push_back({"array.nrrd", nrrd_header("type: uint8\ndimension: 2\nsizes: 1 1\nencoding: raw\n") + "\1",
               "--array applies to .dream3d files only", {"--array", "/x"}, 2});
  return c;
}

} // namespace

TEST(Malformed_input, RefusedInOneLineWithinSixtyFourMegabytes)
{
  for(const Malformed& m : malformed_corpus()) {
    SCOPED_TRACE(m.name);
    const std::string path = tmp("bad_" + m.name);
    write_bytes(path, m.bytes);
    if(m.name == "truncated.hdr") write_bytes(tmp("bad_truncated.img"), std::string(1000, '\0'));
    std::vector<std::string> args{"info", path};
    args.insert(args.end(), m.extra_args.begin(), m.extra_args.end());
    const Child_run r = run_ldcmesh(args);
    EXPECT_EQ(r.exit_code, m.exit_code) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    // One line: "ldcmesh info: PATH: problem" for bad input, "ldcmesh info: problem" for bad options.
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    const std::string prefix = m.exit_code == 1 ? "ldcmesh info: " + path + ": " : "ldcmesh info: ";
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
    EXPECT_NE(r.err.find(m.message), std::string::npos) << "expected '" << m.message << "' in: " << r.err;
    EXPECT_EQ(r.err.find("out of memory"), std::string::npos) << r.err;
  }
}

TEST(Malformed_input, TheMemoryLimitIsReal)
{
  if(under_asan) GTEST_SKIP() << "skipped: RLIMIT_AS does not apply under AddressSanitizer";
  // A valid image that needs more than 64 MB (8 M voxels of uint32: 32 MB stored, copied once)
  // must fail under the limit the corpus runs with, and pass without it.
  const std::size_t n = 200;
  LDC::Labeled_image_3<std::uint32_t> im(n, n, n);
  im.data()[12345] = 7;
  IO::write_nrrd(tmp("big_valid.nrrd"), im);
  const Child_run limited = run_ldcmesh({"info", tmp("big_valid.nrrd")});
  EXPECT_NE(limited.exit_code, 0);
  const Child_run unlimited = run_ldcmesh({"info", tmp("big_valid.nrrd"), "--json"}, RLIM_INFINITY);
  EXPECT_EQ(unlimited.exit_code, 0) << unlimited.err;
  EXPECT_NE(unlimited.out.find("{\"label\": 7, \"voxels\": 1, \"components\": 1}"), std::string::npos) << unlimited.out;
}

TEST(Malformed_input, LibraryThrowsReadErrorNamingTheFile)
{
  for(const Malformed& m : malformed_corpus()) {
    if(m.exit_code != 1) continue;
    SCOPED_TRACE(m.name);
    const std::string path = tmp("lib_" + m.name);
    write_bytes(path, m.bytes);
    if(m.name == "truncated.hdr") write_bytes(tmp("lib_truncated.img"), std::string(1000, '\0'));
    IO::Read_options o;
    if(m.name == "size.raw") {
      o.raw_dims = {2, 2, 2};
      o.raw_type = "uint8";
    }
    try {
      IO::read_label_image(path, o);
      ADD_FAILURE() << "accepted";
    } catch(const IO::Read_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(m.message), std::string::npos) << e.what();
    }
  }
}

TEST(Ldcmesh_info, TextOutputAndHelp)
{
  const auto im = pattern_image<std::uint16_t>(4, 3, 1, 65535, {0.5, 2, 1}, {1, 2, 0});
  IO::write_nrrd(tmp("info2d.nrrd"), im);
  const Child_run r = run_ldcmesh({"info", tmp("info2d.nrrd")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for(const char* s : {"dimensions:  4 x 3 x 1 (2D)\n", "spacing:     0.5 2 1\n", "origin:      1 2 0\n",
                       "voxel type:  uint16\n", "voxels:      12\n", "labels:      6\n"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  const auto ref = reference_statistics(im);
  for(const auto& [label, counts] : ref) {
    const std::string line = "  " + std::to_string(label) + ": " + std::to_string(counts.first) + ", "
                             + std::to_string(counts.second) + (counts.second == 1 ? " component\n" : " components\n");
    EXPECT_NE(r.out.find(line), std::string::npos) << line << r.out;
  }
  const Child_run h = run_ldcmesh({"info", "--help"});
  EXPECT_EQ(h.exit_code, 0);
  for(const char* key : {"file", "format", "dimensions", "spacing", "voxel_type", "file_voxel_type", "number_of_voxels",
                         "number_of_labels", "labels", "components"})
    EXPECT_NE(h.out.find(key), std::string::npos) << key;
  // The example data shipped with the package.
  const Child_run ex = run_ldcmesh({"info", std::string(LDC_SOURCE_DIR) + "/examples/data/grains_2d.nrrd", "--json"});
  EXPECT_EQ(ex.exit_code, 0) << ex.err;
  EXPECT_NE(ex.out.find("\"dimensions\": [54, 65, 1]"), std::string::npos) << ex.out;
  EXPECT_NE(ex.out.find("\"number_of_labels\": 24"), std::string::npos) << ex.out;
  const Child_run ex3 = run_ldcmesh({"info", std::string(LDC_SOURCE_DIR) + "/examples/data/n27_grains.nrrd", "--json"});
  EXPECT_EQ(ex3.exit_code, 0) << ex3.err;
  EXPECT_NE(ex3.out.find("\"number_of_labels\": 27"), std::string::npos) << ex3.out;
}

TEST(Example_data, IsWhatItsReadmeSays)
{
  // grains_2d.nrrd is slice z = 37 of the 100-grain polycrystal of test/data; n27_grains.nrrd a copy.
  const std::string ex = std::string(LDC_SOURCE_DIR) + "/examples/data/";
  const std::string data = std::string(LDC_TEST_DATA_DIR) + "/neper_polycrystals/";
  const auto slice = std::get<LDC::Labeled_image_3<std::uint8_t>>(IO::read_label_image(ex + "grains_2d.nrrd"));
  const auto volume = std::get<LDC::Labeled_image_3<std::uint8_t>>(IO::read_label_image(data + "n100_grains.nrrd"));
  ASSERT_EQ(slice.dimensions(), (std::array<std::size_t, 3>{54, 65, 1}));
  std::size_t differ = 0;
  for(std::size_t j = 0; j < 65; ++j)
    for(std::size_t i = 0; i < 54; ++i) differ += slice.label(i, j, 0) != volume.label(i, j, 37);
  EXPECT_EQ(differ, 0u);
  EXPECT_DOUBLE_EQ(slice.spacing()[0], volume.spacing()[0]);
  EXPECT_DOUBLE_EQ(slice.spacing()[1], volume.spacing()[1]);
  const auto st = LDC::label_image_statistics(slice);
  EXPECT_EQ(st.labels.size(), 24u);
  for(const auto& l : st.labels) EXPECT_EQ(l.components, 1u) << "grain " << l.label;
  EXPECT_EQ(read_bytes(ex + "n27_grains.nrrd"), read_bytes(data + "n27-id1_grain_map.nrrd"));
  EXPECT_LT(read_bytes(ex + "n27_grains.nrrd").size(), 200u * 1024);
}

namespace {

// Reads back the blocks of a VTU with raw appended data: the i-th DataArray's offset attribute,
// then an 8-byte count and the bytes after the '_' marker.
std::vector<std::string> vtu_blocks(const std::string& vtu, std::vector<std::string>& types)
{
  std::vector<std::string> blocks;
  const std::size_t data = vtu.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(data, std::string::npos);
  const std::size_t base = vtu.find('_', data) + 1;
  std::size_t pos = 0;
  while((pos = vtu.find("<DataArray type=\"", pos)) != std::string::npos && pos < data) {
    pos += 17;
    types.push_back(vtu.substr(pos, vtu.find('"', pos) - pos));
    const std::size_t o = vtu.find("offset=\"", pos) + 8;
    const std::uint64_t offset = std::stoull(vtu.substr(o, vtu.find('"', o) - o));
    std::uint64_t n = 0;
    std::memcpy(&n, vtu.data() + base + offset, 8);
    blocks.push_back(vtu.substr(base + offset + 8, n));
  }
  return blocks;
}

template <class T>
std::vector<T> as(const std::string& bytes)
{
  std::vector<T> v(bytes.size() / sizeof(T));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
  return v;
}

} // namespace

TEST(Write_vtu_3, BinaryAppendedDataRoundTrips)
{
  // Two tets sharing a face, materials 3 and 7, with non-dyadic coordinates.
  LDC::Tetrahedral_mesh_3 m;
  typedef LDC::Tetrahedral_mesh_3::Point_3 P;
  m.points = {P(0, 0, 0), P(1.1, 0, 0), P(0, 1.3, 0), P(0, 0, 0.7), P(1, 1, 1.0 / 3.0)};
  m.tetrahedra = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tetrahedron_materials = {3, 7};
  std::ostringstream out;
  LDC::IO::write_vtu(out, m);
  const std::string vtu = out.str();
  EXPECT_NE(vtu.find("NumberOfPoints=\"5\" NumberOfCells=\"2\""), std::string::npos);
  std::vector<std::string> types;
  const auto blocks = vtu_blocks(vtu, types);
  ASSERT_EQ(blocks.size(), 6u);
  EXPECT_EQ(types, (std::vector<std::string>{"Float64", "Int32", "Int32", "UInt8", "UInt32", "Float64"}));
  const auto xyz = as<double>(blocks[0]);
  ASSERT_EQ(xyz.size(), 15u);
  for(std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(xyz[3 * i], m.points[i].x());
    EXPECT_EQ(xyz[3 * i + 1], m.points[i].y());
    EXPECT_EQ(xyz[3 * i + 2], m.points[i].z());
  }
  EXPECT_EQ(as<std::int32_t>(blocks[1]), (std::vector<std::int32_t>{0, 1, 2, 3, 1, 2, 3, 4}));
  EXPECT_EQ(as<std::int32_t>(blocks[2]), (std::vector<std::int32_t>{4, 8}));
  EXPECT_EQ(as<std::uint8_t>(blocks[3]), (std::vector<std::uint8_t>{10, 10}));
  EXPECT_EQ(as<std::uint32_t>(blocks[4]), (std::vector<std::uint32_t>{3, 7}));
  const auto q = as<double>(blocks[5]);
  ASSERT_EQ(q.size(), 2u);
  for(double x : q) {
    EXPECT_GT(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  ASSERT_GE(vtu.size(), tail.size());
  EXPECT_EQ(vtu.substr(vtu.size() - tail.size()), tail);
}

// ================================================================================================
// Hostile and degenerate meshing inputs through `ldcmesh mesh` and `ldcmesh mesh2d` (issue 7,
// item 4): one line on stderr, a non-zero exit, and no output (nor temporary) file left.

namespace {

std::string inr_image(const std::string& geometry, std::array<int, 3> dims, const std::string& voxels,
                      int bits = 8)
{
  return inr_header("XDIM=" + std::to_string(dims[0]) + "\nYDIM=" + std::to_string(dims[1]) + "\nZDIM="
                    + std::to_string(dims[2]) + "\nTYPE=unsigned fixed\nPIXSIZE=" + std::to_string(bits)
                    + " bits\nCPU=decm\n" + geometry) + voxels;
}

// A 3x3x3 (or 3x3x1) image with one voxel of label 1 in the middle.
std::string one_voxel(bool flat) { std::string v(flat ? 9 : 27, '\0'); v[flat ? 4 : 13] = 1; return v; }

std::vector<std::string> files_in(const std::string& dir)
{
  std::vector<std::string> names;
  for(const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

struct Hostile_mesh
{
  std::string name, command, image_bytes, message;
  std::vector<std::string> extra = {};
  rlim_t file_size = RLIM_INFINITY;
  int exit_code = 1;
  std::string extension = ".inr";
};

} // namespace

TEST(Ldcmesh_mesh, HostileInputsRefusedInOneLineWithNoOutputLeft)
{
  // A 30^3 image of blocks of three labels: its .mesh (11 MB) is far above 64 kB, its meshing
  // needs about 26 MB (the predicted 25.8 MB of the memory case below).
  std::string layers(30 * 30 * 30, '\0');
  for(std::size_t v = 0; v < layers.size(); ++v) layers[v] = char(1 + ((v % 30) / 8 + (v / 900) / 10) % 3);
  const std::string geom1 = "VX=1\nVY=1\nVZ=1\n";
  std::vector<Hostile_mesh> cases;
  for(const char* cmd : {"mesh", "mesh2d"}) {
    const bool flat = std::string(cmd) == "mesh2d";
    const std::array<int, 3> d = {3, 3, flat ? 1 : 3};
    const std::string c = cmd;
    cases.push_back({c + "_background", c, inr_image(geom1, d, std::string(flat ? 9 : 27, '\0')), "nothing to mesh (only background)"});
    cases.push_back({c + "_nan", c, inr_image("VX=nan\n", d, one_voxel(flat)), "invalid voxel spacing nan along x"});
    cases.push_back({c + "_zero", c, inr_image("VY=0\n", d, one_voxel(flat)), "invalid voxel spacing 0 along y"});
    cases.push_back({c + "_negative", c, inr_image("VX=-1\n", d, one_voxel(flat)), "invalid voxel spacing -1 along x"});
    cases.push_back({c + "_huge_spacing", c, inr_image("VY=1e300\n", d, one_voxel(flat)),
                     "voxel spacing 1e+300 along y is not a number in [1e-30, 1e30]"});
    cases.push_back({c + "_tiny_spacing", c, inr_image("VX=1e-300\n", d, one_voxel(flat)),
                     "voxel spacing 1e-300 along x is not a number in [1e-30, 1e30]"});
    // INR cannot hold it (ImageIO reads the origin as float); NRRD can, and the mesher refuses it.
    cases.push_back({c + "_far_origin_inr", c, inr_image("TX=1e300\n", d, one_voxel(flat)),
                     "INR origin TX=1e+300 is beyond the 32-bit float range"});
    cases.push_back({c + "_far_origin", c, nrrd_header(std::string("type: uint8\nencoding: raw\n") + (flat ? "dimension: 2\nsizes: 3 3\nspace dimension: 2\nspace origin: (1e300,0)\n" : "dimension: 3\nsizes: 3 3 3\nspace dimension: 3\nspace origin: (1e300,0,0)\n")) + one_voxel(flat),
                     "the voxel box reaches 1e+300 along x", {}, RLIM_INFINITY, 1, ".nrrd"});
    cases.push_back({c + "_inexact_origin", c, inr_image("VY=0.001\nTY=1e7\n", d, one_voxel(flat)),
                     "at most 2^32 spacings keep the grid exact"});
    cases.push_back({c + "_reserved", c, inr_image(geom1, d, std::string(4 * (flat ? 9 : 27), '\xff'), 32),
                     "uses label 4294967295 (0xFFFFFFFF), which is reserved"});
    cases.push_back({c + "_missing_folder", c, inr_image(geom1, d, one_voxel(flat)), "cannot write (No such file or directory)",
                     {"-o", tmp("no_such_folder") + "/out.vtu"}});
    cases.push_back({c + "_full_disk", c, inr_image(geom1, {30, 30, flat ? 1 : 30}, layers.substr(0, flat ? 900 : layers.size())),
                     "write error (File too large)", {}, rlim_t(flat ? 8 : 64) << 10});
  }
  // 4 MB is less than the process holds before meshing, 24 MB more but less than the uniform
  // mesher's prediction (35 MB; the adaptive default predicts 23 MB, too close to what the process
  // holds under the sanitizers for a margin).
  cases.push_back({"mesh_memory_before", "mesh", inr_image(geom1, {30, 30, 30}, layers), "before meshing, limit 4 MB (--max-memory)",
                   {"--max-memory", "4M"}});
  cases.push_back({"mesh_memory", "mesh", inr_image(geom1, {30, 30, 30}, layers), "needs about ", {"--max-memory", "24M", "--uniform"}});
  cases.push_back({"mesh2d_memory_before", "mesh2d", inr_image(geom1, {30, 30, 1}, layers.substr(0, 900)),
                   "before meshing, limit 4 MB (--max-memory)", {"--max-memory", "4M"}});
  cases.push_back({"mesh_memory_option", "mesh", inr_image(geom1, {3, 3, 3}, one_voxel(false)),
                   "--max-memory expects a size such as 512M, 4G or none, got '12X'", {"--max-memory", "12X"}, RLIM_INFINITY, 2});
  for(const Hostile_mesh& h : cases) {
    SCOPED_TRACE(h.name);
    const std::string image = tmp("hostile_" + h.name + h.extension), dir = tmp("hostile_out_" + h.name);
    write_bytes(image, h.image_bytes);
    std::filesystem::create_directory(dir);
    std::vector<std::string> args{h.command, image, "-o", dir + "/out.mesh", "-o", dir + "/out.vtu", "--json"};
    if(h.command == "mesh") args.push_back("--quiet"); // no progress lines on stderr
    args.insert(args.end(), h.extra.begin(), h.extra.end());
    const Child_run r = run_ldcmesh(args, RLIM_INFINITY, h.file_size);
    EXPECT_EQ(r.exit_code, h.exit_code) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(r.err.rfind("ldcmesh " + h.command + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(h.message), std::string::npos) << "expected '" << h.message << "' in: " << r.err;
    EXPECT_TRUE(files_in(dir).empty()) << files_in(dir).size() << " files left, first " << files_in(dir)[0];
  }
  // The memory refusal gives both figures, and the same image meshes under a sufficient limit.
  const std::string big = tmp("hostile_mesh_memory.inr"), dir = tmp("hostile_out_mesh_memory");
  // 24M: above what ldcmesh holds before meshing (about 12 MB), below the 35 MB this image needs
  // on the uniform mesh.
  const Child_run refused =
    run_ldcmesh({"mesh", big, "-o", dir + "/out.mesh", "--max-memory", "24M", "--uniform", "--quiet"}, RLIM_INFINITY);
  EXPECT_NE(refused.exit_code, 0);
  if(under_asan) {
    // An instrumented ldcmesh holds about 40 MB before meshing (shadow memory and the sanitizer's
    // allocator), so the 24M limit is refused already before meshing: the same one line, an earlier stage.
    EXPECT_NE(refused.err.find(" MB before meshing, limit 24 MB (--max-memory)"), std::string::npos) << refused.err;
  } else {
    EXPECT_NE(refused.err.find(" MB, limit 24 MB (--max-memory)"), std::string::npos) << refused.err;
    EXPECT_EQ(refused.err.find("before meshing"), std::string::npos) << refused.err;
  }
  const Child_run fine = run_ldcmesh({"mesh", big, "-o", dir + "/out.mesh", "--max-memory", "4G", "--quiet"}, RLIM_INFINITY);
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.mesh"});
}

TEST(Ldcmesh_mesh, DegenerateButValidImagesMeshAndPassTheValidator)
{
  // Thin images, single voxels, and labels near 2^32 (2^32 - 2 is the largest meshable label),
  // written as 32-bit INR: `ldcmesh mesh` and then `ldcmesh check` on the result.
  auto u32 = [](const std::vector<std::uint32_t>& v) { return std::string(reinterpret_cast<const char*>(v.data()), 4 * v.size()); };
  const std::uint32_t top = 0xFFFFFFFEu;
  struct Valid { std::string name; std::array<int, 3> dims; std::vector<std::uint32_t> labels; };
  std::vector<Valid> cases = {
    {"single", {1, 1, 1}, {top}},
    {"one_in_background", {3, 3, 3}, std::vector<std::uint32_t>(27, 0)},
    {"top_next_to_zero", {2, 1, 1}, {top, 0}},
    {"thin_1x5x6", {1, 5, 6}, {}},
    {"thin_1x1x9", {1, 1, 9}, {}},
  };
  cases[1].labels[13] = top;
  for(int k = 0; k < 30; ++k) cases[3].labels.push_back(k % 7 < 3 ? top : std::uint32_t(k % 3));
  for(int k = 0; k < 9; ++k) cases[4].labels.push_back(k % 3 == 2 ? 0u : top - std::uint32_t(k % 3));
  for(const Valid& v : cases) {
    SCOPED_TRACE(v.name);
    const std::string image = tmp("valid_" + v.name + ".inr"), mesh = tmp("valid_" + v.name + ".mesh");
    write_bytes(image, inr_image("VX=0.5\nVY=1\nVZ=2\n", v.dims, u32(v.labels), 32));
    const Child_run m = run_ldcmesh({"mesh", image, "-o", mesh, "-o", tmp("valid_" + v.name + ".vtu"), "--quiet"}, RLIM_INFINITY);
    ASSERT_EQ(m.exit_code, 0) << m.err;
    const Child_run c = run_ldcmesh({"check", mesh, image}, RLIM_INFINITY);
    EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
  }
  // The 2D mesher on a single row and a single pixel, validated.
  for(const std::array<int, 3>& d : {std::array<int, 3>{1, 1, 1}, std::array<int, 3>{7, 1, 1}, std::array<int, 3>{1, 6, 1}}) {
    std::vector<std::uint32_t> l;
    for(int k = 0; k < d[0] * d[1]; ++k) l.push_back(k % 2 ? top : 5u);
    const std::string image = tmp("valid2d.inr");
    write_bytes(image, inr_image("", d, u32(l), 32));
    const Child_run m = run_ldcmesh({"mesh2d", image, "-o", tmp("valid2d.mesh"), "--validate"}, RLIM_INFINITY);
    EXPECT_EQ(m.exit_code, 0) << d[0] << "x" << d[1] << ": " << m.out << m.err;
    EXPECT_NE(m.out.find("validation:   ok"), std::string::npos) << m.out;
  }
}
