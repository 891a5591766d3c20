// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What every image reader shares: the public option and error types, checked size arithmetic, a
// byte source that reads plain or gzip data with a hard bound, and the conversion of a decoded
// voxel buffer into a label image. Readers validate their header with these helpers BEFORE they
// (or the library they call) allocate anything sized by the header.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_COMMON_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_COMMON_H

#include <CGAL/Labeled_dual_contouring/IO/internal/file_names.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_progress.h>
#include <CGAL/Labeled_dual_contouring/internal/huge_pages.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {

/// Options of `read_label_image()`.
struct Read_options
{
  /// Accept a floating-point image by rounding every value to the nearest integer
  /// (otherwise it is refused as "not a label image").
  bool round_float = false;
  /// Dimensions of a `.raw` file (0 = not given).
  std::array<std::size_t, 3> raw_dims{0, 0, 0};
  /// Voxel type of a `.raw` file: "uint8", "uint16" or "uint32" (little endian).
  std::string raw_type;
  /// Voxel spacing of a `.raw` file.
  std::array<double, 3> raw_spacing{1, 1, 1};
  /// Images with more voxels are refused before anything is allocated.
  std::uint64_t max_voxels = std::uint64_t(1) << 32;
  /// HDF5 path of the cell array of a `.dream3d` file (empty: the first `FeatureIds` array of an
  /// image geometry).
  std::string array_path;
  /// Called with the fraction of the image read, rising, ending with 1 when the image is complete
  /// (and not at all on an error): for a progress display. It may be called from a helper thread
  /// while a decoder runs; it must not throw.
  std::function<void(double)> progress;
};

/// A label image of any of the three label widths.
typedef std::variant<Labeled_image_3<std::uint8_t>, Labeled_image_3<std::uint16_t>,
                     Labeled_image_3<std::uint32_t>>
  Any_label_image_3;

/// A file that cannot be read as a label image. `what()` is one line: "PATH: problem".
struct Read_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// "uint8", "uint16" or "uint32": the label type the image is stored with.
inline std::string voxel_type_name(const Any_label_image_3& image)
{
  static const char* const names[] = {"uint8", "uint16", "uint32"};
  return names[image.index()];
}

/// What the reader found in the file, beyond the image itself (for `ldcmesh info`).
struct Image_file_info
{
  std::string format;          ///< "INR", "NRRD", "NIfTI-1", ...
  std::string file_voxel_type; ///< the voxel type stored in the file, e.g. "int16"
};

namespace internal {

[[noreturn]] inline void fail(const std::string& path, const std::string& problem)
{
  throw Read_error(path + ": " + problem);
}

// ---------------------------------------------------------------------------------------------
// Voxel types as files store them.

struct Voxel_type
{
  char kind = 0;       // 'u' unsigned, 'i' signed, 'f' floating point; 0 = unknown
  unsigned bytes = 0;  // 1, 2, 4 or 8
  bool known() const { return kind != 0; }
};

inline std::string type_name(const Voxel_type& t)
{
  if(!t.known()) return "unknown";
  const std::string base = t.kind == 'u' ? "uint" : t.kind == 'i' ? "int" : "float";
  return base + std::to_string(8 * t.bytes);
}

/// Calls `f(T())` with T the C++ type of `t`.
template <class F>
decltype(auto) visit_voxel_type(const Voxel_type& t, F&& f)
{
  switch(t.kind) {
  case 'u':
    switch(t.bytes) {
    case 1: return f(std::uint8_t());
    case 2: return f(std::uint16_t());
    case 4: return f(std::uint32_t());
    case 8: return f(std::uint64_t());
    }
    break;
  case 'i':
    switch(t.bytes) {
    case 1: return f(std::int8_t());
    case 2: return f(std::int16_t());
    case 4: return f(std::int32_t());
    case 8: return f(std::int64_t());
    }
    break;
  case 'f':
    switch(t.bytes) {
    case 4: return f(float());
    case 8: return f(double());
    }
    break;
  }
  throw std::logic_error("visit_voxel_type: unsupported type " + type_name(t));
}

/// The shortest decimal text that reads back as exactly `x`.
inline std::string shortest_decimal(double x)
{
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

inline bool host_is_big_endian()
{
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

inline void swap_bytes(void* data, std::size_t count, unsigned bytes)
{
  unsigned char* p = static_cast<unsigned char*>(data);
  if(bytes <= 1) return;
  for(std::size_t v = 0; v < count; ++v, p += bytes) std::reverse(p, p + bytes);
}

// ---------------------------------------------------------------------------------------------
// Text parsing that refuses what it does not understand (no silent wrap of "-5" to 2^64 - 5).

inline std::string trim(const std::string& s)
{
  const char* ws = " \t\r\n\f\v";
  const std::size_t b = s.find_first_not_of(ws);
  if(b == std::string::npos) return std::string();
  const std::size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

inline std::vector<std::string> split_words(const std::string& s)
{
  std::vector<std::string> words;
  std::istringstream in(s);
  std::string w;
  while(in >> w) words.push_back(w);
  return words;
}

/// A whole decimal integer (optional sign), or false.
inline bool parse_int64(const std::string& text, std::int64_t& value)
{
  const std::string s = trim(text);
  if(s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if(errno != 0 || end == s.c_str() || *end != '\0') return false;
  value = v;
  return true;
}

/// A whole floating-point number, or false ("nan" and "inf" parse; callers decide).
inline bool parse_double(const std::string& text, double& value)
{
  const std::string s = trim(text);
  if(s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if(end == s.c_str() || *end != '\0') return false;
  if(errno == ERANGE && std::isinf(v)) return false;
  value = v;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Sizes. Every count that comes from a header goes through here before it sizes anything.

/// Checks the dimensions one by one (each positive) and their product (no overflow, at most
/// `max_voxels`); returns the number of voxels.
inline std::uint64_t checked_voxel_count(const std::string& path, const std::array<std::int64_t, 3>& dims,
                                         const Read_options& options)
{
  static const char* const axis[] = {"x", "y", "z"};
  for(int d = 0; d < 3; ++d)
    if(dims[d] <= 0)
      fail(path, std::string("dimension ") + axis[d] + " is " + std::to_string(dims[d])
                   + " (dimensions must be positive)");
  std::uint64_t n = 1;
  bool overflow = false;
  for(int d = 0; d < 3; ++d) {
    const std::uint64_t v = std::uint64_t(dims[d]);
    if(n > std::numeric_limits<std::uint64_t>::max() / v) overflow = true;
    else n *= v;
  }
  const std::string dims_text = std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x "
                                + std::to_string(dims[2]);
  if(overflow)
    fail(path, "dimensions " + dims_text + " overflow the voxel count (more than 2^64 voxels claimed)");
  if(n > options.max_voxels)
    fail(path, "dimensions " + dims_text + " claim " + std::to_string(n) + " voxels, more than the limit of "
                 + std::to_string(options.max_voxels));
  if(n > std::numeric_limits<std::size_t>::max() / 8)
    fail(path, "dimensions " + dims_text + " are too large for this machine");
  return n;
}

inline bool file_size(const std::string& path, std::uint64_t& size)
{
  struct stat st;
  if(::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  size = std::uint64_t(st.st_size);
  return true;
}

inline std::uint64_t require_file_size(const std::string& path)
{
  std::uint64_t size = 0;
  struct stat st;
  if(::stat(path.c_str(), &st) != 0)
    fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  if(!S_ISREG(st.st_mode)) fail(path, "not a regular file");
  size = std::uint64_t(st.st_size);
  return size;
}

/// For readers, once the header is checked: the data of `path` from `offset` on will be read
/// `passes` times (a gzip stream counted before it is decoded is read twice).
inline void expect_file_bytes(const std::string& path, std::uint64_t offset, unsigned passes = 1)
{
  Read_progress* p = Read_progress::active();
  std::uint64_t size = 0;
  if(p && file_size(path, size)) p->expect((size - std::min(size, offset)) * passes);
}

inline std::string directory_of(const std::string& path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

/// A file name from a header, relative to the header's directory unless absolute.
inline std::string sibling_path(const std::string& header_path, const std::string& name)
{
  if(!name.empty() && name[0] == '/') return name;
  return directory_of(header_path) + name;
}

// ---------------------------------------------------------------------------------------------
// Byte source: a file from an offset, plain or gzip/zlib-compressed, read in bounded chunks.

struct File_closer
{
  void operator()(std::FILE* f) const { if(f) std::fclose(f); }
};
typedef std::unique_ptr<std::FILE, File_closer> File_ptr;

inline File_ptr open_file(const std::string& path)
{
  File_ptr f(std::fopen(path.c_str(), "rb"));
  if(!f) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  return f;
}

inline bool has_gzip_magic(const std::string& path, std::uint64_t offset = 0)
{
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if(!f) return false;
  unsigned char m[2] = {0, 0};
  const bool ok = ::fseeko(f, off_t(offset), SEEK_SET) == 0 && std::fread(m, 1, 2, f) == 2;
  std::fclose(f);
  return ok && m[0] == 0x1f && m[1] == 0x8b;
}

class Byte_source
{
public:
  enum Compression { PLAIN, DEFLATE };  // DEFLATE: gzip or zlib wrapper, detected by zlib

  /// Errors name `report` (the file the user gave, by default `path`) and, when it differs, the
  /// data file `path` the bytes come from.
  Byte_source(const std::string& path, std::uint64_t offset, Compression c, const std::string& report = std::string())
    : path_(path), report_(report.empty() ? path : report), file_(open_file(path)), compression_(c)
  {
    const std::uint64_t size = require_file_size(path);
    if(offset > size)
      fail_here("data offset " + std::to_string(offset) + " is beyond the end of the file (" + std::to_string(size)
                + " bytes)");
    plain_left_ = size - offset;
    if(::fseeko(file_.get(), off_t(offset), SEEK_SET) != 0) fail_here("cannot seek to the data");
    if(c == DEFLATE) {
      std::memset(&z_, 0, sizeof(z_));
      if(inflateInit2(&z_, 15 + 32) != Z_OK) fail_here("cannot initialise zlib");
      z_open_ = true;
      in_.resize(1 << 16);
    }
  }
  ~Byte_source()
  {
    if(z_open_) inflateEnd(&z_);
  }
  Byte_source(const Byte_source&) = delete;
  Byte_source& operator=(const Byte_source&) = delete;

  /// Reads up to n bytes; fewer only at the end of the data. Throws on corrupt compressed data.
  std::size_t read(void* dst, std::size_t n)
  {
    if(compression_ == PLAIN) {
      // In 16 MB calls: the bytes read (Read_progress) rise while a large file is read.
      unsigned char* out = static_cast<unsigned char*>(dst);
      std::size_t got = 0;
      while(got < n) {
        const std::size_t want = std::min<std::size_t>(n - got, std::size_t(1) << 24);
        const std::size_t r = std::fread(out + got, 1, want, file_.get());
        got += r;
        if(r < want) break;
      }
      if(got < n && std::ferror(file_.get())) fail_here("read error");
      plain_left_ -= std::min<std::uint64_t>(plain_left_, got);
      return got;
    }
    unsigned char* out = static_cast<unsigned char*>(dst);
    std::size_t done = 0;
    while(done < n && !ended_) {
      if(z_.avail_in == 0) {
        const std::size_t got = std::fread(in_.data(), 1, in_.size(), file_.get());
        if(got == 0) {
          if(std::ferror(file_.get())) fail_here("read error");
          fail_here("truncated compressed data (the gzip stream ends early, after "
                        + std::to_string(total_out_ + done) + " decompressed bytes)");
        }
        z_.next_in = in_.data();
        z_.avail_in = uInt(got);
      }
      const std::size_t chunk = std::min<std::size_t>(n - done, std::size_t(1) << 30);
      z_.next_out = out + done;
      z_.avail_out = uInt(chunk);
      const int r = inflate(&z_, Z_NO_FLUSH);
      done += chunk - z_.avail_out;
      if(r == Z_STREAM_END) {
        // Concatenated gzip members are one stream; anything else after the end is ignored.
        if(next_member_follows()) {
          inflateReset(&z_);
          continue;
        }
        ended_ = true;
      } else if(r == Z_NEED_DICT || r == Z_DATA_ERROR || r == Z_STREAM_ERROR) {
        fail_here(std::string("corrupt compressed data (zlib: ") + (z_.msg ? z_.msg : "data error") + ")");
      } else if(r == Z_MEM_ERROR) {
        fail_here("out of memory while decompressing");
      } else if(r == Z_BUF_ERROR && z_.avail_in != 0 && z_.avail_out != 0) {
        fail_here("corrupt compressed data (zlib: no progress)");
      }
    }
    total_out_ += done;
    return done;
  }

  /// Reads exactly n bytes or throws "truncated".
  void read_exactly(void* dst, std::size_t n, const char* what)
  {
    const std::size_t got = read(dst, n);
    if(got != n)
      fail_here(std::string("truncated ") + what + ": " + std::to_string(got) + " of "
                    + std::to_string(n) + " bytes present");
  }

  /// Counts the bytes left, reading (and discarding) at most limit + 1 of them: whether the data
  /// holds `limit` bytes is known without holding them in memory.
  std::uint64_t count_remaining(std::uint64_t limit)
  {
    if(compression_ == PLAIN) return plain_left_;
    std::vector<unsigned char> sink(1 << 16);
    std::uint64_t count = 0;
    while(count <= limit) {
      const std::size_t got = read(sink.data(), sink.size());
      count += got;
      if(got < sink.size()) break;
    }
    return count;
  }

  [[noreturn]] void fail_here(const std::string& problem) const
  {
    fail(report_, problem + (path_ != report_ ? " (in data file '" + path_ + "')" : std::string()));
  }

private:
  bool next_member_follows()
  {
    if(z_.avail_in < 2) {
      // Pull more input so that a member boundary at a buffer edge is seen.
      std::memmove(in_.data(), z_.next_in, z_.avail_in);
      const std::size_t got = std::fread(in_.data() + z_.avail_in, 1, in_.size() - z_.avail_in, file_.get());
      z_.next_in = in_.data();
      z_.avail_in += uInt(got);
    }
    return z_.avail_in >= 2 && z_.next_in[0] == 0x1f && z_.next_in[1] == 0x8b;
  }

  std::string path_, report_;
  File_ptr file_;
  Compression compression_;
  std::uint64_t plain_left_ = 0;
  z_stream z_;
  bool z_open_ = false;
  bool ended_ = false;
  std::uint64_t total_out_ = 0;
  std::vector<unsigned char> in_;
};

/// Throws unless the data from `offset` holds at least `expected` bytes (decompressed for
/// DEFLATE). No buffer of the expected size is allocated.
inline void require_data_bytes(const std::string& path, std::uint64_t offset, Byte_source::Compression c,
                               std::uint64_t expected, const std::string& report = std::string())
{
  // The count reads a compressed stream once; the reader's decode reads it again.
  expect_file_bytes(path, offset, c == Byte_source::DEFLATE ? 2 : 1);
  Byte_source src(path, offset, c, report);
  const std::uint64_t present = src.count_remaining(expected);
  if(present < expected)
    src.fail_here(std::string("truncated data: ") + std::to_string(present) + " of " + std::to_string(expected)
                  + (c == Byte_source::DEFLATE ? " decompressed" : "") + " bytes present");
}

// ---------------------------------------------------------------------------------------------
// From decoded voxels to a label image.

struct Image_geometry
{
  std::array<std::size_t, 3> dims{1, 1, 1};
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
};

inline void check_geometry(const std::string& path, const Image_geometry& g)
{
  static const char* const axis[] = {"x", "y", "z"};
  for(int d = 0; d < 3; ++d) {
    if(!(std::isfinite(g.spacing[d]) && g.spacing[d] > 0)) {
      std::ostringstream s;
      s << "invalid voxel spacing " << g.spacing[d] << " along " << axis[d] << " (must be positive)";
      fail(path, s.str());
    }
    if(!std::isfinite(g.origin[d])) fail(path, std::string("invalid origin along ") + axis[d]);
  }
}

inline std::string voxel_position(const Image_geometry& g, std::size_t v)
{
  const std::size_t i = v % g.dims[0], j = (v / g.dims[0]) % g.dims[1], k = v / (g.dims[0] * g.dims[1]);
  return "(" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")";
}

template <class L>
Labeled_image_3<L> make_image(const Image_geometry& g)
{
  return Labeled_image_3<L>(g.dims[0], g.dims[1], g.dims[2], g.spacing, g.origin);
}

/// The label image of `convert(data[v])`, reporting the conversion block by block.
template <class L, class T, class Convert>
Any_label_image_3 convert_as(const T* data, const Image_geometry& g, Convert convert)
{
  Labeled_image_3<L> image = make_image<L>(g);
  L* out = image.data().data();
  const std::size_t n = image.data().size(), block = std::size_t(1) << 22;
  for(std::size_t b = 0; b < n; b += block) {
    const std::size_t e = std::min(n, b + block);
    for(std::size_t v = b; v < e; ++v) out[v] = L(convert(data[v]));
    report_converted(e, n);
  }
  return Any_label_image_3(std::move(image));
}

template <class L, class T>
Any_label_image_3 copy_as(const T* data, const Image_geometry& g)
{
  return convert_as<L>(data, g, [](T x) { return x; });
}

template <class L, class T>
Any_label_image_3 round_as(const T* data, const Image_geometry& g)
{
  return convert_as<L>(data, g, [](T x) { return std::round(x); });
}

/// A buffer for `n` decoded voxels, on huge pages where the kernel grants them.
template <class T>
std::vector<T> voxel_buffer(std::size_t n)
{
  std::vector<T> buffer;
  CGAL::Labeled_dual_contouring::internal::reserve_huge(buffer, n);
  buffer.resize(n);
  return buffer;
}

template <class F>
Any_label_image_3 smallest_label_type(std::uint64_t max_label, F&& make)
{
  if(max_label <= 0xFF) return make(std::uint8_t());
  if(max_label <= 0xFFFF) return make(std::uint16_t());
  return make(std::uint32_t());
}

/// Floating-point voxels are refused unless rounding was asked for; readers call this before
/// anything is allocated.
inline void refuse_float_unless_allowed(const std::string& path, const Voxel_type& type, const Read_options& options)
{
  if(type.kind == 'f' && !options.round_float)
    fail(path, "voxel type " + type_name(type)
                 + " is not a label image (labels are unsigned 8, 16 or 32 bit integers; "
                   "use --round-float to round floating-point values)");
}

inline std::string reserved_label_message()
{
  return "uses label 4294967295 (0xFFFFFFFF), which is reserved for the outside of the image";
}

/// Converts `n = dims product` decoded voxels of type T (host byte order) into a label image.
/// Unsigned 8/16/32-bit data keeps its width; other integer data goes into the smallest unsigned
/// type that holds its largest value; negative labels and the reserved label are refused; floating
/// data is refused unless `options.round_float`.
template <class T>
Any_label_image_3 to_label_image(const std::string& path, const T* data, const Image_geometry& g,
                                 const Read_options& options)
{
  check_geometry(path, g);
  const std::size_t n = g.dims[0] * g.dims[1] * g.dims[2];
  if constexpr(std::is_floating_point<T>::value) {
    refuse_float_unless_allowed(path, Voxel_type{'f', unsigned(sizeof(T))}, options);
    double max_label = 0;
    for(std::size_t v = 0; v < n; ++v) {
      const double x = double(data[v]);
      if(!std::isfinite(x)) fail(path, "non-finite value at voxel " + voxel_position(g, v));
      const double r = std::round(x);
      if(r < 0) {
        std::ostringstream s;
        s << "negative label " << x << " at voxel " << voxel_position(g, v) << " (labels are >= 0)";
        fail(path, s.str());
      }
      if(r > max_label) max_label = r;
    }
    if(max_label >= 4294967295.0) {
      if(max_label == 4294967295.0) fail(path, reserved_label_message());
      fail(path, "label values above 2^32 - 2 do not fit in 32 bits");
    }
    return smallest_label_type(std::uint64_t(max_label), [&](auto l) { return round_as<decltype(l)>(data, g); });
  } else {
    if constexpr(std::is_signed<T>::value) {
      for(std::size_t v = 0; v < n; ++v)
        if(data[v] < 0)
          fail(path, "negative label " + std::to_string(std::int64_t(data[v])) + " at voxel "
                       + voxel_position(g, v) + " (labels are >= 0)");
    }
    std::uint64_t max_label = 0;
    for(std::size_t v = 0; v < n; ++v)
      if(std::uint64_t(data[v]) > max_label) max_label = std::uint64_t(data[v]);
    if(max_label >= 0xFFFFFFFFull) {
      if(max_label == 0xFFFFFFFFull) fail(path, reserved_label_message());
      fail(path, "label " + std::to_string(max_label) + " does not fit in 32 bits");
    }
    if constexpr(std::is_unsigned<T>::value && sizeof(T) <= 4)
      return copy_as<T>(data, g);
    else
      return smallest_label_type(max_label, [&](auto l) { return copy_as<decltype(l)>(data, g); });
  }
}

/// Same, for a buffer of `type` voxels.
inline Any_label_image_3 to_label_image(const std::string& path, const void* data, const Voxel_type& type,
                                        const Image_geometry& g, const Read_options& options)
{
  return visit_voxel_type(type, [&](auto t) {
    return to_label_image(path, static_cast<const decltype(t)*>(data), g, options);
  });
}

/// Reads `n` voxels of T from `src` into `out` and swaps them to host order.
template <class T>
void read_voxel_blocks(Byte_source& src, T* out, std::size_t n, bool big_endian)
{
  src.read_exactly(out, n * sizeof(T), "voxel data");
  if(sizeof(T) > 1 && big_endian != host_is_big_endian()) swap_bytes(out, n, unsigned(sizeof(T)));
}

/// Reads `n` voxels of `type` from `src` (after the caller has verified that the data is that
/// long), swaps them to host order and converts them.
inline Any_label_image_3 read_voxels(const std::string& path, Byte_source& src, const Voxel_type& type,
                                     bool big_endian, const Image_geometry& g, const Read_options& options)
{
  const std::size_t n = g.dims[0] * g.dims[1] * g.dims[2];
  return visit_voxel_type(type, [&](auto t) -> Any_label_image_3 {
    typedef decltype(t) T;
    if constexpr(std::is_unsigned<T>::value && sizeof(T) <= 4) {
      // Label types as they are stored: straight into the image, no buffer and no copy.
      check_geometry(path, g);
      Labeled_image_3<T> image = make_image<T>(g);
      read_voxel_blocks(src, image.data().data(), n, big_endian);
      if constexpr(sizeof(T) == 4)
        if(std::find(image.data().begin(), image.data().end(), T(0xFFFFFFFFu)) != image.data().end())
          fail(path, reserved_label_message());
      report_converted(n, n);
      return Any_label_image_3(std::move(image));
    } else {
      std::vector<T> buffer = voxel_buffer<T>(n);
      read_voxel_blocks(src, buffer.data(), n, big_endian);
      return to_label_image(path, buffer.data(), g, options);
    }
  });
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
