// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// NIfTI-1 and NIfTI-2 single files (.nii, .nii.gz) through niftilib (nifti2_io). The fixed binary
// header is decoded and checked here first (dimensions, voxel type, data offset and length), since
// nifti_image_read allocates nvox * nbyper from the header before reading.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_NIFTI_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_NIFTI_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#ifdef LDC_HAS_NIFTI
#include <nifti2_io.h>
#endif

#include <cstddef>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

inline Voxel_type nifti_voxel_type(int datatype)
{
  switch(datatype) {
  case 2: return {'u', 1};     // DT_UINT8
  case 4: return {'i', 2};     // DT_INT16
  case 8: return {'i', 4};     // DT_INT32
  case 16: return {'f', 4};    // DT_FLOAT32
  case 64: return {'f', 8};    // DT_FLOAT64
  case 256: return {'i', 1};   // DT_INT8
  case 512: return {'u', 2};   // DT_UINT16
  case 768: return {'u', 4};   // DT_UINT32
  case 1024: return {'i', 8};  // DT_INT64
  case 1280: return {'u', 8};  // DT_UINT64
  default: return {};
  }
}

#ifdef LDC_HAS_NIFTI

inline Any_label_image_3 read_nifti(const std::string& path, const Read_options& options, Image_file_info& info)
{
  const bool gz = has_gzip_magic(path);
  if(!gz && ends_with_nocase(path, ".gz")) fail(path, "not a gzip file (bad magic bytes)");
  const Byte_source::Compression c = gz ? Byte_source::DEFLATE : Byte_source::PLAIN;

  unsigned char h[sizeof(nifti_2_header)];
  static_assert(sizeof(nifti_1_header) == 348 && sizeof(nifti_2_header) == 540, "NIfTI header sizes");
  std::size_t got;
  {
    Byte_source src(path, 0, c);
    got = src.read(h, sizeof(h));
  }
  if(got < 4) fail(path, "truncated NIfTI header");
  std::int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, h, 4);
  bool swap = false;
  if(sizeof_hdr != 348 && sizeof_hdr != 540) {
    swap_bytes(&sizeof_hdr, 1, 4);
    swap = true;
  }
  if(sizeof_hdr != 348 && sizeof_hdr != 540) fail(path, "not a NIfTI file (header size is not 348 or 540)");
  const bool v2 = sizeof_hdr == 540;
  if(got < std::size_t(sizeof_hdr)) fail(path, "truncated NIfTI header");
  info.format = std::string(v2 ? "NIfTI-2" : "NIfTI-1") + (gz ? " (gzip)" : "");

  auto get = [&](std::size_t off, auto v) {
    std::memcpy(&v, h + off, sizeof(v));
    if(swap) swap_bytes(&v, 1, unsigned(sizeof(v)));
    return v;
  };
  const char* magic = reinterpret_cast<const char*>(h + (v2 ? offsetof(nifti_2_header, magic) : offsetof(nifti_1_header, magic)));
  if(magic[0] == 'n' && magic[1] == 'i' && magic[2] == (v2 ? '2' : '1'))
    fail(path, "NIfTI header of a .hdr/.img pair in a single-file name");
  if(!(magic[0] == 'n' && magic[1] == '+' && magic[2] == (v2 ? '2' : '1') && magic[3] == '\0'))
    fail(path, "bad NIfTI magic string");

  std::array<std::int64_t, 8> dim{};
  std::array<double, 8> pixdim{};
  int datatype, bitpix, qform, sform;
  double vox_offset, slope, inter;
  std::array<double, 3> qoffset, stranslation;
  if(v2) {
    for(int i = 0; i < 8; ++i) {
      dim[i] = get(offsetof(nifti_2_header, dim) + 8 * i, std::int64_t());
      pixdim[i] = get(offsetof(nifti_2_header, pixdim) + 8 * i, double());
    }
    datatype = get(offsetof(nifti_2_header, datatype), std::int16_t());
    bitpix = get(offsetof(nifti_2_header, bitpix), std::int16_t());
    vox_offset = double(get(offsetof(nifti_2_header, vox_offset), std::int64_t()));
    slope = get(offsetof(nifti_2_header, scl_slope), double());
    inter = get(offsetof(nifti_2_header, scl_inter), double());
    qform = get(offsetof(nifti_2_header, qform_code), std::int32_t());
    sform = get(offsetof(nifti_2_header, sform_code), std::int32_t());
    qoffset = {get(offsetof(nifti_2_header, qoffset_x), double()), get(offsetof(nifti_2_header, qoffset_y), double()),
               get(offsetof(nifti_2_header, qoffset_z), double())};
    stranslation = {get(offsetof(nifti_2_header, srow_x) + 24, double()),
                    get(offsetof(nifti_2_header, srow_y) + 24, double()),
                    get(offsetof(nifti_2_header, srow_z) + 24, double())};
  } else {
    for(int i = 0; i < 8; ++i) {
      dim[i] = get(offsetof(nifti_1_header, dim) + 2 * i, std::int16_t());
      pixdim[i] = get(offsetof(nifti_1_header, pixdim) + 4 * i, float());
    }
    datatype = get(offsetof(nifti_1_header, datatype), std::int16_t());
    bitpix = get(offsetof(nifti_1_header, bitpix), std::int16_t());
    vox_offset = get(offsetof(nifti_1_header, vox_offset), float());
    slope = get(offsetof(nifti_1_header, scl_slope), float());
    inter = get(offsetof(nifti_1_header, scl_inter), float());
    qform = get(offsetof(nifti_1_header, qform_code), std::int16_t());
    sform = get(offsetof(nifti_1_header, sform_code), std::int16_t());
    qoffset = {get(offsetof(nifti_1_header, qoffset_x), float()), get(offsetof(nifti_1_header, qoffset_y), float()),
               get(offsetof(nifti_1_header, qoffset_z), float())};
    stranslation = {get(offsetof(nifti_1_header, srow_x) + 12, float()),
                    get(offsetof(nifti_1_header, srow_y) + 12, float()),
                    get(offsetof(nifti_1_header, srow_z) + 12, float())};
  }

  if(dim[0] < 1 || dim[0] > 7) fail(path, "bad NIfTI dimension count dim[0] = " + std::to_string(dim[0]));
  std::array<std::int64_t, 3> dims{1, 1, 1};
  for(int i = 1; i <= 3 && i <= dim[0]; ++i) dims[i - 1] = dim[i];
  for(int i = 4; i <= dim[0]; ++i) {
    if(dim[i] <= 0) fail(path, "NIfTI dim[" + std::to_string(i) + "] is " + std::to_string(dim[i]) + " (dimensions must be positive)");
    if(dim[i] > 1)
      fail(path, "NIfTI image has " + std::to_string(dim[i]) + " values along dimension " + std::to_string(i)
                   + ": a 4D or vector image is not a label image");
  }
  const Voxel_type type = nifti_voxel_type(datatype);
  if(!type.known()) fail(path, "unknown or unsupported NIfTI voxel type (datatype " + std::to_string(datatype) + ")");
  if(bitpix != int(8 * type.bytes))
    fail(path, "NIfTI bitpix " + std::to_string(bitpix) + " does not match datatype " + std::to_string(datatype));
  info.file_voxel_type = type_name(type);
  if(std::isfinite(slope) && slope != 0 && !(slope == 1 && inter == 0)) {
    std::ostringstream s;
    s << "scaled NIfTI data (scl_slope " << slope << ", scl_inter " << inter << ") is not a label image";
    fail(path, s.str());
  }

  Image_geometry g;
  for(int d = 0; d < 3; ++d) {
    const double s = d < dim[0] ? std::fabs(pixdim[d + 1]) : 1.0;
    g.spacing[d] = s == 0 ? 1.0 : s;  // 0 is how NIfTI writers say "unknown"
  }
  if(qform > 0) g.origin = qoffset;
  else if(sform > 0) g.origin = stranslation;
  check_geometry(path, g);

  const std::uint64_t n = checked_voxel_count(path, dims, options);
  refuse_float_unless_allowed(path, type, options);
  if(!(std::isfinite(vox_offset) && vox_offset >= double(sizeof_hdr) && vox_offset == std::floor(vox_offset)
       && vox_offset < 9.0e15))
    fail(path, "bad NIfTI vox_offset " + std::to_string(vox_offset));
  require_data_bytes(path, 0, c, std::uint64_t(vox_offset) + n * type.bytes);

  struct Nifti_deleter
  {
    void operator()(nifti_image* p) const { if(p) nifti_image_free(p); }
  };
  std::unique_ptr<nifti_image, Nifti_deleter> nim(nifti_image_read(path.c_str(), 1));
  if(!nim || nim->data == nullptr) fail(path, "niftilib could not read the image");
  if(nim->nx != dims[0] || nim->ny != dims[1] || nim->nz != dims[2] || std::uint64_t(nim->nvox) != n
     || nim->datatype != datatype)
    fail(path, "niftilib read a header different from the checked one");
  g.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  return to_label_image(path, nim->data, type, g, options);
}

#else

inline Any_label_image_3 read_nifti(const std::string& path, const Read_options&, Image_file_info&)
{
  fail(path, "NIfTI support was not compiled in (niftilib not found)");
}

#endif

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
