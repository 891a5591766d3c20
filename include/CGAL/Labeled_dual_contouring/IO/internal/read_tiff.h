// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Multi-page TIFF stacks (.tif, .tiff) through libtiff: page k is slice z = k. Every page is
// checked first (same size and sample type, one sample per pixel, strips or tiles inside the file
// and long enough for what they claim to decode to); the volume is allocated only after that.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_TIFF_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_TIFF_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#ifdef LDC_HAS_TIFF
#include <tiffio.h>
#endif

#include <cstdarg>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

#ifdef LDC_HAS_TIFF

/// The most one compressed byte can decode to, per codec: bounds what a strip may claim before
/// it is decoded. Codecs not listed get a loose bound.
inline double tiff_max_expansion(std::uint16_t compression)
{
  switch(compression) {
  case COMPRESSION_NONE: return 1;
  case COMPRESSION_PACKBITS: return 128;
  case COMPRESSION_LZW: return 4096;  // a 12-bit code stands for at most 4096 bytes
  case COMPRESSION_DEFLATE:
  case COMPRESSION_ADOBE_DEFLATE: return 1100;  // deflate's limit is 1032:1
  default: return 1.0e6;
  }
}

struct Tiff_page
{
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 1, samples = 1, format = SAMPLEFORMAT_UINT, compression = COMPRESSION_NONE;
  std::uint16_t planar = PLANARCONFIG_CONTIG;
  bool tiled = false;
  std::uint32_t tile_width = 0, tile_height = 0, rows_per_strip = 0;
};

inline int tiff_error_handler(TIFF*, void* user_data, const char* module, const char* fmt, va_list ap)
{
  std::string& msg = *static_cast<std::string*>(user_data);
  if(msg.empty()) {
    char buf[512];
    std::vsnprintf(buf, sizeof(buf), fmt, ap);
    msg = std::string(module ? module : "libtiff") + ": " + buf;
  }
  return 1;
}

inline int tiff_warning_handler(TIFF*, void*, const char*, const char*, va_list) { return 1; }

inline Any_label_image_3 read_tiff(const std::string& path, const Read_options& options, Image_file_info& info)
{
  info.format = "TIFF stack";
  const std::uint64_t file_bytes = require_file_size(path);
  std::string error;
  struct Options_deleter
  {
    void operator()(TIFFOpenOptions* o) const { TIFFOpenOptionsFree(o); }
  };
  std::unique_ptr<TIFFOpenOptions, Options_deleter> opts(TIFFOpenOptionsAlloc());
  TIFFOpenOptionsSetErrorHandlerExtR(opts.get(), &tiff_error_handler, &error);
  TIFFOpenOptionsSetWarningHandlerExtR(opts.get(), &tiff_warning_handler, nullptr);
  struct Tiff_closer
  {
    void operator()(TIFF* t) const { if(t) TIFFClose(t); }
  };
  std::unique_ptr<TIFF, Tiff_closer> tif(TIFFOpenExt(path.c_str(), "r", opts.get()));
  auto libtiff_fail = [&](const std::string& what) {
    fail(path, what + (error.empty() ? std::string() : " (" + error + ")"));
  };
  if(!tif) libtiff_fail("not a readable TIFF file");

  // Pass 1: every page's layout, without decoding anything.
  Tiff_page first;
  std::uint64_t pages = 0;
  do {
    Tiff_page p;
    TIFF* t = tif.get();
    if(!TIFFGetField(t, TIFFTAG_IMAGEWIDTH, &p.width) || !TIFFGetField(t, TIFFTAG_IMAGELENGTH, &p.height))
      libtiff_fail("TIFF page " + std::to_string(pages) + " has no image size");
    TIFFGetFieldDefaulted(t, TIFFTAG_BITSPERSAMPLE, &p.bits);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLESPERPIXEL, &p.samples);
    TIFFGetFieldDefaulted(t, TIFFTAG_SAMPLEFORMAT, &p.format);
    TIFFGetFieldDefaulted(t, TIFFTAG_COMPRESSION, &p.compression);
    TIFFGetFieldDefaulted(t, TIFFTAG_PLANARCONFIG, &p.planar);
    p.tiled = TIFFIsTiled(t) != 0;
    if(p.tiled) {
      TIFFGetField(t, TIFFTAG_TILEWIDTH, &p.tile_width);
      TIFFGetField(t, TIFFTAG_TILELENGTH, &p.tile_height);
      if(p.tile_width == 0 || p.tile_height == 0) libtiff_fail("TIFF tiles of size 0");
    } else {
      TIFFGetFieldDefaulted(t, TIFFTAG_ROWSPERSTRIP, &p.rows_per_strip);
      if(p.rows_per_strip == 0 || p.rows_per_strip > p.height) p.rows_per_strip = p.height;
    }
    const std::string page = "TIFF page " + std::to_string(pages);
    // The voxel count so far, before the strips of a page that claims too much are looked at.
    checked_voxel_count(path, {std::int64_t(p.width), std::int64_t(p.height), std::int64_t(pages + 1)}, options);
    if(p.samples != 1)
      fail(path, page + " has " + std::to_string(p.samples) + " samples per pixel: a colour image is not a label image");
    if(p.bits != 8 && p.bits != 16 && p.bits != 32 && p.bits != 64)
      fail(path, page + ": unknown voxel type of " + std::to_string(p.bits) + " bits per sample");
    if(p.format != SAMPLEFORMAT_UINT && p.format != SAMPLEFORMAT_INT && p.format != SAMPLEFORMAT_IEEEFP)
      fail(path, page + ": unknown voxel type (sample format " + std::to_string(p.format) + ")");
    if(p.format == SAMPLEFORMAT_IEEEFP && p.bits < 32) fail(path, page + ": unknown voxel type (16-bit float)");
    if(p.compression == COMPRESSION_JPEG || p.compression == COMPRESSION_OJPEG)
      fail(path, page + " is JPEG-compressed: lossy data cannot hold labels");
    if(pages == 0) {
      first = p;
    } else if(p.width != first.width || p.height != first.height || p.bits != first.bits || p.format != first.format) {
      fail(path, page + " differs in size or voxel type from page 0");
    }
    // Every strip or tile must lie in the file and be long enough for what it decodes to.
    const std::uint32_t strips = p.tiled ? TIFFNumberOfTiles(t) : TIFFNumberOfStrips(t);
    const std::uint64_t decoded = p.tiled ? TIFFTileSize64(t) : TIFFStripSize64(t);
    if(strips == 0) libtiff_fail(page + " has no data");
    for(std::uint32_t s = 0; s < strips; ++s) {
      int err = 0;
      const std::uint64_t off = TIFFGetStrileOffsetWithErr(t, s, &err);
      const std::uint64_t count = err ? 0 : TIFFGetStrileByteCountWithErr(t, s, &err);
      if(err) libtiff_fail(page + ": unreadable strip table");
      if(off > file_bytes || count > file_bytes - off)
        fail(path, "truncated data: " + page + " strip " + std::to_string(s) + " lies beyond the end of the file");
      std::uint64_t expect = decoded;
      if(!p.tiled) {
        const std::uint64_t row0 = std::uint64_t(s) * p.rows_per_strip;
        expect = row0 >= p.height ? 0 : TIFFVStripSize64(t, std::uint32_t(std::min<std::uint64_t>(p.rows_per_strip, p.height - row0)));
      }
      if(expect > 0 && double(expect) > double(count) * tiff_max_expansion(p.compression))
        fail(path, "truncated data: " + page + " strip " + std::to_string(s) + " has " + std::to_string(count)
                     + " bytes for " + std::to_string(expect) + " decoded bytes");
    }
    ++pages;
    if(pages > (std::uint64_t(1) << 31)) fail(path, "too many TIFF pages");
  } while(TIFFReadDirectory(tif.get()));
  if(!error.empty()) libtiff_fail("truncated or corrupt TIFF directory after page " + std::to_string(pages - 1));

  Voxel_type type;
  type.kind = first.format == SAMPLEFORMAT_UINT ? 'u' : first.format == SAMPLEFORMAT_INT ? 'i' : 'f';
  type.bytes = first.bits / 8u;
  info.file_voxel_type = type_name(type);
  if(pages > 1) info.format += " (" + std::to_string(pages) + " pages)";
  const std::array<std::int64_t, 3> dims{std::int64_t(first.width), std::int64_t(first.height), std::int64_t(pages)};
  const std::uint64_t n = checked_voxel_count(path, dims, options);
  refuse_float_unless_allowed(path, type, options);

  // Pass 2: decode into the volume.
  Image_geometry g;
  g.dims = {first.width, first.height, std::size_t(pages)};
  const std::size_t bpv = type.bytes;
  const std::size_t row_bytes = std::size_t(first.width) * bpv;
  std::vector<unsigned char> volume = voxel_buffer<unsigned char>(std::size_t(n) * bpv);
  if(!TIFFSetDirectory(tif.get(), 0)) libtiff_fail("cannot rewind to TIFF page 0");
  for(std::uint64_t z = 0; z < pages; ++z) {
    if(z > 0 && !TIFFReadDirectory(tif.get())) libtiff_fail("cannot read TIFF page " + std::to_string(z));
    TIFF* t = tif.get();
    unsigned char* slice = volume.data() + z * std::size_t(first.height) * row_bytes;
    const std::string page = "TIFF page " + std::to_string(z);
    if(!TIFFIsTiled(t)) {
      std::uint32_t rps = 0;
      TIFFGetFieldDefaulted(t, TIFFTAG_ROWSPERSTRIP, &rps);
      if(rps == 0 || rps > first.height) rps = first.height;
      const std::uint32_t strips = TIFFNumberOfStrips(t);
      for(std::uint32_t s = 0; s < strips; ++s) {
        const std::uint64_t row0 = std::uint64_t(s) * rps;
        if(row0 >= first.height) break;
        const std::uint64_t rows = std::min<std::uint64_t>(rps, first.height - row0);
        const tmsize_t want = tmsize_t(rows * row_bytes);
        if(TIFFReadEncodedStrip(t, s, slice + row0 * row_bytes, want) != want)
          libtiff_fail("corrupt or truncated data in " + page + " strip " + std::to_string(s));
      }
    } else {
      std::uint32_t tw = 0, th = 0;
      TIFFGetField(t, TIFFTAG_TILEWIDTH, &tw);
      TIFFGetField(t, TIFFTAG_TILELENGTH, &th);
      const tmsize_t tile_bytes = TIFFTileSize(t);
      if(tile_bytes != tmsize_t(std::uint64_t(tw) * th * bpv)) libtiff_fail(page + ": unexpected tile layout");
      std::vector<unsigned char> tile(static_cast<std::size_t>(tile_bytes));
      for(std::uint32_t y0 = 0; y0 < first.height; y0 += th)
        for(std::uint32_t x0 = 0; x0 < first.width; x0 += tw) {
          const std::uint32_t index = TIFFComputeTile(t, x0, y0, 0, 0);
          if(TIFFReadEncodedTile(t, index, tile.data(), tile_bytes) != tile_bytes)
            libtiff_fail("corrupt or truncated data in " + page + " tile " + std::to_string(index));
          const std::uint32_t w = std::min(tw, first.width - x0), hgt = std::min(th, first.height - y0);
          for(std::uint32_t r = 0; r < hgt; ++r)
            std::memcpy(slice + (std::size_t(y0) + r) * row_bytes + std::size_t(x0) * bpv,
                        tile.data() + std::size_t(r) * tw * bpv, std::size_t(w) * bpv);
        }
    }
    report_read(double(z + 1) / double(pages));
  }
  return to_label_image(path, volume.data(), type, g, options);
}

#else

inline Any_label_image_3 read_tiff(const std::string& path, const Read_options&, Image_file_info&)
{
  fail(path, "TIFF support was not compiled in (libtiff not found)");
}

#endif

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
