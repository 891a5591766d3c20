// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_LABEL_IMAGE_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_LABEL_IMAGE_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_atomically.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <variant>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

/// Streams bytes through deflate with a gzip wrapper.
class Gzip_writer
{
public:
  explicit Gzip_writer(std::ostream& out) : out_(out), buffer_(1 << 16)
  {
    std::memset(&z_, 0, sizeof(z_));
    if(deflateInit2(&z_, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw std::runtime_error("cannot initialise zlib");
  }
  ~Gzip_writer() { deflateEnd(&z_); }
  Gzip_writer(const Gzip_writer&) = delete;
  Gzip_writer& operator=(const Gzip_writer&) = delete;

  void write(const void* data, std::size_t n)
  {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    while(n > 0) {
      const std::size_t chunk = std::min<std::size_t>(n, std::size_t(1) << 30);
      z_.next_in = const_cast<unsigned char*>(p);
      z_.avail_in = uInt(chunk);
      pump(Z_NO_FLUSH);
      p += chunk;
      n -= chunk;
    }
  }
  void finish() { pump(Z_FINISH); }

private:
  void pump(int flush)
  {
    int r;
    do {
      z_.next_out = buffer_.data();
      z_.avail_out = uInt(buffer_.size());
      r = deflate(&z_, flush);
      if(r == Z_STREAM_ERROR) throw std::runtime_error("zlib deflate error");
      out_.write(reinterpret_cast<const char*>(buffer_.data()), std::streamsize(buffer_.size() - z_.avail_out));
    } while(z_.avail_out == 0 || (flush == Z_FINISH && r != Z_STREAM_END));
  }

  std::ostream& out_;
  z_stream z_;
  std::vector<unsigned char> buffer_;
};

inline std::string exact(double x) { return shortest_decimal(x); }

template <class L>
void check_writable(const std::string& path, const Labeled_image_3<L>& image)
{
  if(image.number_of_voxels() == 0) throw std::invalid_argument(path + ": cannot write an empty image");
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Writes an INR image (gzip-compressed when `path` ends in `.gz`), readable by CGAL ImageIO.
/// INR stores the origin (TX, TY, TZ) as single-precision floats when read back by ImageIO.
template <class L>
void write_inr(const std::string& path, const Labeled_image_3<L>& image)
{
  internal::check_writable(path, image);
  const auto& d = image.dimensions();
  const auto& s = image.spacing();
  const auto& o = image.origin();
  std::string h = "#INRIMAGE-4#{\n";
  h += "XDIM=" + std::to_string(d[0]) + "\nYDIM=" + std::to_string(d[1]) + "\nZDIM=" + std::to_string(d[2])
       + "\nVDIM=1\n";
  h += "VX=" + internal::exact(s[0]) + "\nVY=" + internal::exact(s[1]) + "\nVZ=" + internal::exact(s[2]) + "\n";
  h += "TX=" + internal::exact(o[0]) + "\nTY=" + internal::exact(o[1]) + "\nTZ=" + internal::exact(o[2]) + "\n";
  h += "TYPE=unsigned fixed\nPIXSIZE=" + std::to_string(8 * sizeof(L)) + " bits\nSCALE=2**0\n";
  h += std::string("CPU=") + (internal::host_is_big_endian() ? "sun" : "decm") + "\n";
  const std::string end = "##}\n";
  const std::size_t total = (h.size() + end.size() + 255) / 256 * 256;
  h += std::string(total - h.size() - end.size(), '\n') + end;
  const bool gz = internal::ends_with_nocase(path, ".gz");
  internal::write_atomically(path, [&](std::ostream& out) {
    const char* bytes = reinterpret_cast<const char*>(image.data().data());
    const std::size_t n = image.data().size() * sizeof(L);
    if(gz) {
      internal::Gzip_writer z(out);
      z.write(h.data(), h.size());
      z.write(bytes, n);
      z.finish();
    } else {
      out.write(h.data(), std::streamsize(h.size()));
      out.write(bytes, std::streamsize(n));
    }
  });
}

/// \ingroup PkgLabeledDualContouringRef
/// Writes a NRRD image with gzip-encoded data (raw when `gzip` is false), readable by teem.
/// An image with nz == 1 is written as a 2D NRRD (its z spacing and origin are not kept).
template <class L>
void write_nrrd(const std::string& path, const Labeled_image_3<L>& image, bool gzip = true)
{
  internal::check_writable(path, image);
  const auto& d = image.dimensions();
  const auto& s = image.spacing();
  const auto& o = image.origin();
  const int dim = d[2] == 1 ? 2 : 3;
  using internal::exact;
  std::string h = "NRRD0004\n# written by CGAL Labeled_dual_contouring\n";
  h += std::string("type: ") + (sizeof(L) == 1 ? "uint8" : sizeof(L) == 2 ? "uint16" : "uint32") + "\n";
  h += "dimension: " + std::to_string(dim) + "\n";
  h += "space dimension: " + std::to_string(dim) + "\n";
  if(dim == 3) {
    h += "sizes: " + std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]) + "\n";
    h += "space directions: (" + exact(s[0]) + ",0,0) (0," + exact(s[1]) + ",0) (0,0," + exact(s[2]) + ")\n";
    h += "space origin: (" + exact(o[0]) + "," + exact(o[1]) + "," + exact(o[2]) + ")\n";
    h += "kinds: domain domain domain\n";
  } else {
    h += "sizes: " + std::to_string(d[0]) + " " + std::to_string(d[1]) + "\n";
    h += "space directions: (" + exact(s[0]) + ",0) (0," + exact(s[1]) + ")\n";
    h += "space origin: (" + exact(o[0]) + "," + exact(o[1]) + ")\n";
    h += "kinds: domain domain\n";
  }
  h += std::string("endian: ") + (internal::host_is_big_endian() ? "big" : "little") + "\n";
  h += std::string("encoding: ") + (gzip ? "gzip" : "raw") + "\n\n";
  internal::write_atomically(path, [&](std::ostream& out) {
    out.write(h.data(), std::streamsize(h.size()));
    const char* bytes = reinterpret_cast<const char*>(image.data().data());
    const std::size_t n = image.data().size() * sizeof(L);
    if(gzip) {
      internal::Gzip_writer z(out);
      z.write(bytes, n);
      z.finish();
    } else {
      out.write(bytes, std::streamsize(n));
    }
  });
}

/// The same for an image of any label width.
inline void write_inr(const std::string& path, const Any_label_image_3& image)
{
  std::visit([&](const auto& im) { write_inr(path, im); }, image);
}

inline void write_nrrd(const std::string& path, const Any_label_image_3& image, bool gzip = true)
{
  std::visit([&](const auto& im) { write_nrrd(path, im, gzip); }, image);
}

} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
