// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// INR (.inr, .inr.gz) through CGAL ImageIO, and Analyze 7.5 (.hdr/.img) by ImageIO's rules. ImageIO
// trusts its header (it parses "XDIM=-5" into a size_t and allocates the product), so the header is
// parsed and checked here first, with ImageIO's own rules, and ImageIO is called only on an INR file
// that passed; Analyze voxels are read here (see read_analyze()).
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_INR_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_INR_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#include <cmath>
#include <limits>
#include <sstream>

#include <CGAL/ImageIO.h>

#include <memory>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

struct Image_io_deleter
{
  void operator()(_image* im) const { if(im) ::_freeImage(im); }
};
typedef std::unique_ptr<_image, Image_io_deleter> Image_io_ptr;

/// What a checked header promises; ImageIO's result is compared against it.
struct Checked_header
{
  std::array<std::size_t, 3> dims{1, 1, 1};
  Voxel_type type;
};

/// Reads `path` with ImageIO (after the caller checked its header) and converts it.
inline Any_label_image_3 read_with_imageio(const std::string& path, const std::string& imageio_path,
                                           const Checked_header& expected, const Read_options& options)
{
  Image_io_ptr im(::_readImage(imageio_path.c_str()));
  if(!im || im->data == nullptr) fail(path, "CGAL ImageIO could not read the image");
  if(im->xdim != expected.dims[0] || im->ydim != expected.dims[1] || im->zdim != expected.dims[2]
     || im->vdim != 1 || im->wdim != expected.type.bytes)
    fail(path, "CGAL ImageIO read a header different from the checked one");
  Voxel_type t;
  t.bytes = unsigned(im->wdim);
  if(im->wordKind == WK_FLOAT) t.kind = 'f';
  else if(im->wordKind == WK_FIXED) t.kind = im->sign == SGN_SIGNED ? 'i' : 'u';
  if(!t.known() || t.kind != expected.type.kind)
    fail(path, "CGAL ImageIO read a voxel type different from the checked one");
  Image_geometry g;
  g.dims = expected.dims;
  g.spacing = {im->vx, im->vy, im->vz};
  g.origin = {double(im->tx), double(im->ty), double(im->tz)};
  return to_label_image(path, im->data, t, g, options);
}

// ---------------------------------------------------------------------------------------------
// INR: "#INRIMAGE-4#{\n", KEY=value lines, an optional blank/comment block, "##}\n", the data.
// The header is 256 bytes or a multiple of it; ImageIO actually reads up to the "##}" line.

inline Any_label_image_3 read_inr(const std::string& path, const Read_options& options, Image_file_info& info)
{
  const bool gz = has_gzip_magic(path);
  if(!gz && ends_with_nocase(path, ".gz")) fail(path, "not a gzip file (bad magic bytes)");
  const Byte_source::Compression c = gz ? Byte_source::DEFLATE : Byte_source::PLAIN;
  info.format = gz ? "INR (gzip)" : "INR";

  // The header, in 256-byte blocks until its end marker, at most 64 blocks.
  std::string header;
  std::size_t end = std::string::npos;
  {
    Byte_source src(path, 0, c);
    char block[256];
    while(end == std::string::npos) {
      const std::size_t got = src.read(block, sizeof(block));
      header.append(block, got);
      if(header.size() == got && header.compare(0, 14, "#INRIMAGE-4#{\n") != 0)
        fail(path, "not an INR file (missing '#INRIMAGE-4#{' magic)");
      const std::size_t m = header.find("\n##}\n");
      if(m != std::string::npos) end = m + 5;
      else if(got < sizeof(block)) fail(path, "truncated INR header (no end marker '##}')");
      else if(header.size() >= 64 * 256) fail(path, "INR header longer than 16 KB or without end marker '##}'");
    }
  }
  header.resize(end);

  std::array<std::int64_t, 3> dims{1, 1, 1};
  std::int64_t vdim = 1;
  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  Voxel_type type;
  std::string type_text;
  std::int64_t pixsize = 0;
  int big_endian = -1;
  std::istringstream lines(header.substr(14));
  std::string line;
  auto field = [&](const char* key) -> bool { return line.compare(0, std::strlen(key), key) == 0; };
  auto value = [&](const char* key) { return line.substr(std::strlen(key)); };
  auto int_field = [&](const char* key, std::int64_t& v) {
    if(!parse_int64(value(key), v)) fail(path, std::string("bad INR header field '") + trim(line) + "'");
  };
  auto real_field = [&](const char* key, double& v) {
    if(!parse_double(value(key), v)) fail(path, std::string("bad INR header field '") + trim(line) + "'");
  };
  // Like ImageIO: fields until the first empty or '#' line; the rest is comments and padding.
  while(std::getline(lines, line) && !line.empty() && line[0] != '#') {
    std::int64_t dummy;
    if(field("XDIM=")) int_field("XDIM=", dims[0]);
    else if(field("YDIM=")) int_field("YDIM=", dims[1]);
    else if(field("ZDIM=")) int_field("ZDIM=", dims[2]);
    else if(field("VDIM=")) int_field("VDIM=", vdim);
    else if(field("VX=")) real_field("VX=", spacing[0]);
    else if(field("VY=")) real_field("VY=", spacing[1]);
    else if(field("VZ=")) real_field("VZ=", spacing[2]);
    else if(field("TX=")) real_field("TX=", origin[0]);
    else if(field("TY=")) real_field("TY=", origin[1]);
    else if(field("TZ=")) real_field("TZ=", origin[2]);
    else if(field("XO=")) int_field("XO=", dummy);
    else if(field("YO=")) int_field("YO=", dummy);
    else if(field("ZO=")) int_field("ZO=", dummy);
    else if(field("TYPE=")) {
      type_text = trim(value("TYPE="));
      if(type_text.compare(0, 5, "float") == 0) type.kind = 'f';
      else if(type_text.compare(0, 12, "signed fixed") == 0) type.kind = 'i';
      else if(type_text.compare(0, 14, "unsigned fixed") == 0) type.kind = 'u';
      else fail(path, "unknown voxel type 'TYPE=" + type_text + "'");
    } else if(field("PIXSIZE=")) {
      const std::vector<std::string> w = split_words(value("PIXSIZE="));
      if(w.size() != 2 || w[1] != "bits" || !parse_int64(w[0], pixsize)
         || (pixsize != 8 && pixsize != 16 && pixsize != 32 && pixsize != 64))
        fail(path, "unknown voxel size '" + trim(line) + "' (8, 16, 32 or 64 bits)");
    } else if(field("CPU=")) {
      const std::string cpu = value("CPU=");
      if(cpu.compare(0, 4, "decm") == 0 || cpu.compare(0, 5, "alpha") == 0 || cpu.compare(0, 2, "pc") == 0)
        big_endian = 0;
      else if(cpu.compare(0, 3, "sun") == 0 || cpu.compare(0, 3, "sgi") == 0)
        big_endian = 1;
      else fail(path, "unknown byte order 'CPU=" + trim(cpu) + "'");
    }
  }

  if(!type.known()) fail(path, "INR header has no TYPE= (voxel type)");
  if(pixsize == 0) fail(path, "INR header has no PIXSIZE= (voxel size)");
  type.bytes = unsigned(pixsize / 8);
  if(type.kind == 'f' && type.bytes < 4)
    fail(path, "unknown voxel type 'float' of " + std::to_string(pixsize) + " bits");
  if(big_endian < 0) fail(path, "INR header has no CPU= (byte order)");
  if(vdim != 1) fail(path, "VDIM=" + std::to_string(vdim) + ": a vector image is not a label image");
  check_geometry(path, Image_geometry{{1, 1, 1}, spacing, origin});
  // ImageIO reads TX, TY, TZ into floats and fails beyond their range, printing its own lines.
  for(int d = 0; d < 3; ++d)
    if(!(std::fabs(origin[d]) <= double(std::numeric_limits<float>::max()))) {
      std::ostringstream m;
      m << "INR origin T" << "XYZ"[d] << "=" << origin[d] << " is beyond the 32-bit float range CGAL ImageIO reads it into";
      fail(path, m.str());
    }

  const std::uint64_t n = checked_voxel_count(path, dims, options);
  info.file_voxel_type = type_name(type);
  refuse_float_unless_allowed(path, type, options);
  require_data_bytes(path, 0, c, std::uint64_t(end) + n * type.bytes);

  Checked_header expected;
  expected.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  expected.type = type;
  return read_with_imageio(path, path, expected, options);
}

// ---------------------------------------------------------------------------------------------
// Analyze 7.5: a 348-byte binary .hdr and the voxels in .img (or .img.gz, which ImageIO prefers).

inline Any_label_image_3 read_analyze(const std::string& path, const Read_options& options, Image_file_info& info)
{
  info.format = "Analyze 7.5";
  std::string hdr = path;
  if(ends_with_nocase(path, ".img")) hdr = path.substr(0, path.size() - 4) + ".hdr";
  if(!ends_with_nocase(hdr, ".hdr")) fail(path, "an Analyze header must end in .hdr");
  if(hdr.compare(hdr.size() - 4, 4, ".hdr") != 0) fail(path, "ImageIO needs the Analyze header extension in lower case (.hdr)");

  std::uint64_t unused;
  if(!file_size(hdr, unused)) fail(path, "Analyze header '" + hdr + "' not found");
  unsigned char h[348];
  {
    Byte_source src(hdr, 0, has_gzip_magic(hdr) ? Byte_source::DEFLATE : Byte_source::PLAIN, path);
    if(src.read(h, sizeof(h)) != sizeof(h)) src.fail_here("truncated Analyze header (less than 348 bytes)");
  }
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h, 4);
  bool swap = false;
  if(sizeof_hdr != 348) {
    swap_bytes(&sizeof_hdr, 1, 4);
    if(sizeof_hdr != 348) fail(path, "not an Analyze header (first field is not 348)");
    swap = true;
  }
  auto i16 = [&](std::size_t off) {
    std::int16_t v;
    std::memcpy(&v, h + off, 2);
    if(swap) swap_bytes(&v, 1, 2);
    return v;
  };
  auto f32 = [&](std::size_t off) {
    float v;
    std::memcpy(&v, h + off, 4);
    if(swap) swap_bytes(&v, 1, 4);
    return double(v);
  };
  const int ndim = i16(40);
  if(ndim < 1 || ndim > 4) fail(path, "unsupported Analyze dimension count " + std::to_string(ndim));
  // ImageIO reads dim[1..3] whatever dim[0] says, and accepts dim[4] of 0 or 1.
  const std::array<std::int64_t, 3> dims{i16(42), i16(44), i16(46)};
  const int nt = i16(48);
  if(nt != 0 && nt != 1) fail(path, "a 4D Analyze image (" + std::to_string(nt) + " volumes) is not a label image");
  const int datatype = i16(70), bitpix = i16(72);
  Voxel_type type;
  switch(datatype) {
  case 2: type = Voxel_type{'u', 1}; break;
  case 4: type = Voxel_type{'i', 2}; break;
  case 8: type = Voxel_type{'i', 4}; break;
  case 16: type = Voxel_type{'f', 4}; break;
  case 64: type = Voxel_type{'f', 8}; break;
  default: fail(path, "unknown or unsupported Analyze voxel type (datatype " + std::to_string(datatype) + ")");
  }
  if(bitpix != int(8 * type.bytes))
    fail(path, "Analyze bitpix " + std::to_string(bitpix) + " does not match datatype " + std::to_string(datatype));
  std::array<double, 3> spacing{f32(80), f32(84), f32(88)};
  // ImageIO's rule for unset pixdims.
  if(spacing[0] == 0) spacing[0] = 1;
  if(spacing[1] == 0) spacing[1] = spacing[0];
  if(spacing[2] == 0) spacing[2] = spacing[1];
  check_geometry(path, Image_geometry{{1, 1, 1}, spacing, {0, 0, 0}});

  const std::uint64_t n = checked_voxel_count(path, dims, options);
  const std::string stem = hdr.substr(0, hdr.size() - 4);
  const std::string img = file_size(stem + ".img.gz", unused) ? stem + ".img.gz" : stem + ".img";
  if(!file_size(img, unused)) fail(path, "Analyze data file '" + img + "' not found");
  info.file_voxel_type = type_name(type);
  refuse_float_unless_allowed(path, type, options);
  require_data_bytes(img, 0, has_gzip_magic(img) ? Byte_source::DEFLATE : Byte_source::PLAIN, n * type.bytes, path);

  // The voxels are read here, not by ImageIO: CGAL 5.5's Analyze reader runs strlen over the
  // header's fixed-width text fields (descrip, originator, ...) and so reads past the header when
  // one has no NUL (found by fuzzing). What ImageIO would read: from byte 0 of the .img, in the
  // header's byte order, spacing by the rule above, origin 0.
  Image_geometry g;
  g.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  g.spacing = spacing;
  Byte_source src(img, 0, has_gzip_magic(img) ? Byte_source::DEFLATE : Byte_source::PLAIN, path);
  return read_voxels(path, src, type, host_is_big_endian() != swap, g, options);
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
