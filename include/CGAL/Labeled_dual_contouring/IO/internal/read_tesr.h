// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Neper raster tessellation (.tesr), formats 2.0 to 2.2: "***tesr", "**format" (version, and in
// 2.0 the data encoding), "**general" (dimension, sizes, voxel sizes, optional "*origin"), any
// "**cell" block (ids, orientations, ... not needed here), then "**data" with its encoding
// (ascii, binary8/16/32, binary16big/32big) and the cell id of every voxel, x fastest.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_TESR_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_TESR_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

class Tesr_lines
{
public:
  explicit Tesr_lines(const std::string& path) : path_(path), file_(open_file(path)) {}
  /// The next line without its end, or false at the end of the file. Only the first 4 KB of a
  /// line are kept: header keywords and values are short, and a hostile line without end must not
  /// be held whole (the cell ids and orientations that can make long lines are not read).
  bool next(std::string& line)
  {
    line.clear();
    int ch;
    bool any = false;
    while((ch = getc_unlocked(file_.get())) != EOF && ch != '\n') {
      any = true;
      if(line.size() < 4096) line.push_back(char(ch));
    }
    return ch != EOF || any;
  }
  /// The next non-blank line, trimmed; fails with `what` at the end of the file.
  std::string expect(const char* what)
  {
    std::string line;
    while(next(line)) {
      const std::string t = trim(line);
      if(!t.empty()) return t;
    }
    fail(path_, std::string("truncated Neper tesr header (no ") + what + ")");
  }
  std::uint64_t offset() const { return std::uint64_t(::ftello(file_.get())); }
  std::FILE* file() const { return file_.get(); }

private:
  std::string path_;
  File_ptr file_;
};

inline Any_label_image_3 read_tesr(const std::string& path, const Read_options& options, Image_file_info& info)
{
  const std::uint64_t file_bytes = require_file_size(path);
  Tesr_lines in(path);
  if(in.expect("'***tesr'") != "***tesr") fail(path, "not a Neper tesr file (missing '***tesr')");
  if(in.expect("'**format'") != "**format") fail(path, "Neper tesr file without '**format' after '***tesr'");
  const std::vector<std::string> format = split_words(in.expect("format version"));
  const std::string version = format[0];
  if(version != "2.0" && version != "2.1" && version != "2.2")
    fail(path, "unsupported Neper tesr format version '" + version + "' (2.0, 2.1 or 2.2)");
  std::string encoding = format.size() > 1 ? format[1] : std::string();

  if(in.expect("'**general'") != "**general") fail(path, "Neper tesr file without '**general' after '**format'");
  std::int64_t dimension = 0;
  if(!parse_int64(in.expect("dimension"), dimension) || (dimension != 2 && dimension != 3))
    fail(path, "Neper tesr dimension must be 2 or 3");
  const std::vector<std::string> sizes = split_words(in.expect("sizes")), voxsizes = split_words(in.expect("voxel sizes"));
  if(sizes.size() != std::size_t(dimension) || voxsizes.size() != std::size_t(dimension))
    fail(path, "Neper tesr sizes and voxel sizes must have " + std::to_string(dimension) + " values each");
  std::array<std::int64_t, 3> dims{1, 1, 1};
  Image_geometry g;
  std::array<double, 3> corner{0, 0, 0};
  for(std::size_t d = 0; d < std::size_t(dimension); ++d) {
    if(!parse_int64(sizes[d], dims[d])) fail(path, "bad Neper tesr size '" + sizes[d] + "'");
    if(!parse_double(voxsizes[d], g.spacing[d])) fail(path, "bad Neper tesr voxel size '" + voxsizes[d] + "'");
  }
  // Optional lines of **general, then optional sections, up to **data.
  std::string line;
  for(;;) {
    line = in.expect("'**data'");
    if(line == "**data") break;
    const std::vector<std::string> w = split_words(line);
    if(w[0] == "*origin") {
      const std::vector<std::string> o = w.size() > 1 ? std::vector<std::string>(w.begin() + 1, w.end())
                                                      : split_words(in.expect("origin"));
      if(o.size() != std::size_t(dimension)) fail(path, "Neper tesr origin must have " + std::to_string(dimension) + " values");
      for(std::size_t d = 0; d < o.size(); ++d)
        if(!parse_double(o[d], corner[d])) fail(path, "bad Neper tesr origin '" + o[d] + "'");
    } else if(w[0] == "***end") {
      fail(path, "Neper tesr file without '**data'");
    }
  }
  if(encoding.empty() || version != "2.0") {
    const std::vector<std::string> w = split_words(in.expect("data encoding"));
    encoding = w[0];
    if(w.size() > 1) fail(path, "unsupported Neper tesr data line '" + line + "' (external data files are not read)");
  }
  // Neper's origin is the domain's corner; this package's origin is the centre of voxel (0,0,0).
  for(std::size_t d = 0; d < 3; ++d) g.origin[d] = corner[d] + (d < std::size_t(dimension) ? g.spacing[d] / 2 : 0.0);
  check_geometry(path, g);
  const std::uint64_t n = checked_voxel_count(path, dims, options);
  g.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  const std::uint64_t data_at = in.offset();

  if(encoding == "ascii") {
    info.format = "Neper tesr " + version + " (ascii)";
    info.file_voxel_type = "ascii";
    // Each id takes a digit and a separator: a file too short for that is refused before the
    // buffer is allocated.
    if(file_bytes - data_at < 2 * n - 1)
      fail(path, "truncated data: " + std::to_string(file_bytes - data_at) + " bytes of text cannot hold "
                   + std::to_string(n) + " voxel ids");
    std::vector<std::uint32_t> ids(n);
    std::uint64_t max_id = 0;
    std::FILE* f = in.file();
    for(std::uint64_t v = 0; v < n; ++v) {
      int ch;
      while((ch = getc_unlocked(f)) == ' ' || ch == '\n' || ch == '\r' || ch == '\t') {}
      if(ch == EOF) fail(path, "truncated data: " + std::to_string(v) + " of " + std::to_string(n) + " voxel ids present");
      if(ch < '0' || ch > '9') fail(path, "bad voxel id at voxel " + voxel_position(g, std::size_t(v)) + " (not a non-negative integer)");
      std::uint64_t x = 0;
      for(; ch >= '0' && ch <= '9'; ch = getc_unlocked(f)) {
        x = 10 * x + std::uint64_t(ch - '0');
        if(x > 0xFFFFFFFFull) fail(path, "voxel id at voxel " + voxel_position(g, std::size_t(v)) + " does not fit in 32 bits");
      }
      if(x == 0xFFFFFFFFull) fail(path, reserved_label_message());
      if(ch != EOF && ch != ' ' && ch != '\n' && ch != '\r' && ch != '\t')
        fail(path, "bad voxel id at voxel " + voxel_position(g, std::size_t(v)) + " (not a non-negative integer)");
      ids[v] = std::uint32_t(x);
      if(x > max_id) max_id = x;
    }
    return smallest_label_type(max_id, [&](auto l) { return copy_as<decltype(l)>(ids.data(), g); });
  }
  Voxel_type type;
  bool big = false;
  if(encoding == "binary8") type = {'u', 1};
  else if(encoding == "binary16" || encoding == "binary16big") type = {'u', 2};
  else if(encoding == "binary32" || encoding == "binary32big") type = {'u', 4};
  else fail(path, "unknown Neper tesr data encoding '" + encoding + "' (ascii, binary8, binary16, binary32, binary16big, binary32big)");
  big = encoding.size() > 3 && encoding.compare(encoding.size() - 3, 3, "big") == 0;
  info.format = "Neper tesr " + version + " (" + encoding + ")";
  info.file_voxel_type = type_name(type);
  require_data_bytes(path, data_at, Byte_source::PLAIN, n * type.bytes);
  Byte_source src(path, data_at, Byte_source::PLAIN);
  return read_voxels(path, src, type, big, g, options);
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
