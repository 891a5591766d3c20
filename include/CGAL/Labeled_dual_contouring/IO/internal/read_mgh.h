// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// FreeSurfer MGH (.mgh) and its gzip form (.mgz): a 284-byte big-endian header, then the voxels,
// x fastest. Label volumes (aseg, aparc+aseg, wmparc) are int32 or uchar.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_MGH_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_MGH_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#include <cstdint>
#include <cstring>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

inline Voxel_type mgh_voxel_type(std::int32_t type)
{
  switch(type) {
  case 0: return {'u', 1};  // MRI_UCHAR
  case 1: return {'i', 4};  // MRI_INT
  case 3: return {'f', 4};  // MRI_FLOAT
  case 4: return {'i', 2};  // MRI_SHORT
  default: return {};
  }
}

/// The image's origin is the world (RAS) position of voxel (0, 0, 0), the translation of
/// FreeSurfer's vox2ras (P0 = c_ras - Mdc * diag(size) * dims / 2); the direction cosines are not
/// kept (the image is axis-aligned), as for NIfTI's quaternion.
inline Any_label_image_3 read_mgh(const std::string& path, const Read_options& options, Image_file_info& info)
{
  const bool gz = has_gzip_magic(path);
  if(!gz && ends_with_nocase(path, ".mgz")) fail(path, "not a gzip file (bad magic bytes; .mgz is gzip-compressed MGH)");
  const Byte_source::Compression c = gz ? Byte_source::DEFLATE : Byte_source::PLAIN;
  info.format = gz ? "FreeSurfer MGZ (gzip)" : "FreeSurfer MGH";

  const std::size_t header_size = 284;
  unsigned char h[90];
  {
    Byte_source src(path, 0, c);
    if(src.read(h, sizeof h) != sizeof h) fail(path, "truncated MGH header");
  }
  auto i32 = [&](std::size_t off) {
    std::int32_t v;
    std::memcpy(&v, h + off, 4);
    if(!host_is_big_endian()) swap_bytes(&v, 1, 4);
    return v;
  };
  auto f32 = [&](std::size_t off) {
    float v;
    std::memcpy(&v, h + off, 4);
    if(!host_is_big_endian()) swap_bytes(&v, 1, 4);
    return double(v);
  };
  auto i16 = [&](std::size_t off) {
    std::int16_t v;
    std::memcpy(&v, h + off, 2);
    if(!host_is_big_endian()) swap_bytes(&v, 1, 2);
    return v;
  };
  const std::int32_t version = i32(0);
  if(version != 1) fail(path, "not an MGH file (version " + std::to_string(version) + ", expected 1)");
  const std::array<std::int64_t, 3> dims{i32(4), i32(8), i32(12)};
  const std::int32_t frames = i32(16), type_code = i32(20);
  if(frames <= 0) fail(path, "MGH frame count is " + std::to_string(frames) + " (must be positive)");
  if(frames > 1) fail(path, "MGH image has " + std::to_string(frames) + " frames: a 4D image is not a label image");
  const Voxel_type type = mgh_voxel_type(type_code);
  if(!type.known()) fail(path, "unknown or unsupported MGH voxel type " + std::to_string(type_code));
  info.file_voxel_type = type_name(type);

  Image_geometry g;
  const bool ras_good = i16(28) > 0;
  for(int d = 0; d < 3; ++d) g.spacing[std::size_t(d)] = f32(30 + 4 * std::size_t(d));
  check_geometry(path, g);
  const std::uint64_t n = checked_voxel_count(path, dims, options);
  if(ras_good) {
    for(int i = 0; i < 3; ++i) {
      double p = f32(78 + 4 * std::size_t(i));
      for(int j = 0; j < 3; ++j)
        p -= f32(42 + 4 * std::size_t(3 * j + i)) * g.spacing[std::size_t(j)] * double(dims[std::size_t(j)]) / 2;
      g.origin[std::size_t(i)] = p;
    }
  }
  check_geometry(path, g);
  refuse_float_unless_allowed(path, type, options);
  require_data_bytes(path, 0, c, header_size + n * type.bytes);

  g.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  Byte_source src(path, 0, c);
  unsigned char skip[header_size];
  src.read_exactly(skip, header_size, "MGH header");
  return read_voxels(path, src, type, true, g, options);
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
