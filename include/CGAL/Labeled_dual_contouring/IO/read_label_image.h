// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_READ_LABEL_IMAGE_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_READ_LABEL_IMAGE_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_dream3d.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_inr.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_metaimage.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_mgh.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_nifti.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_nrrd.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_tesr.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_tiff.h>

#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {

namespace internal {

inline Any_label_image_3 read_label_image_by_extension(const std::string& path, const Read_options& options,
                                                       Image_file_info& info)
{
  info = Image_file_info();
  require_file_size(path);  // a missing file is reported as such, whatever its extension
  if(ends_with_nocase(path, ".inr") || ends_with_nocase(path, ".inr.gz")) return read_inr(path, options, info);
  if(ends_with_nocase(path, ".hdr") || ends_with_nocase(path, ".img")) return read_analyze(path, options, info);
  if(ends_with_nocase(path, ".nii") || ends_with_nocase(path, ".nii.gz")) return read_nifti(path, options, info);
  if(ends_with_nocase(path, ".nrrd") || ends_with_nocase(path, ".nhdr")) return read_nrrd(path, options, info);
  if(ends_with_nocase(path, ".tif") || ends_with_nocase(path, ".tiff")) return read_tiff(path, options, info);
  if(ends_with_nocase(path, ".mha") || ends_with_nocase(path, ".mhd")) return read_metaimage(path, options, info);
  if(ends_with_nocase(path, ".raw")) return read_raw(path, options, info);
  if(ends_with_nocase(path, ".tesr")) return read_tesr(path, options, info);
  if(ends_with_nocase(path, ".mgh") || ends_with_nocase(path, ".mgz")) return read_mgh(path, options, info);
  if(ends_with_nocase(path, ".dream3d")) return read_dream3d(path, options, info);
  fail(path, "unknown image format (extensions: .inr .inr.gz .hdr .img .nii .nii.gz .nrrd .nhdr "
             ".tif .tiff .mha .mhd .raw .tesr .mgh .mgz .dream3d)");
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Reads a label image, choosing the reader by the file's extension:
/// - `.inr`, `.inr.gz`: INR, through CGAL ImageIO, and `.hdr`/`.img`: Analyze 7.5, with ImageIO's rules;
/// - `.nii`, `.nii.gz`: NIfTI-1/2 single files, through niftilib;
/// - `.nrrd`, `.nhdr`: NRRD (raw, gzip, ascii or hex encoding; detached data), through teem;
/// - `.tif`, `.tiff`: multi-page TIFF stacks (page k is slice k), through libtiff;
/// - `.mha`, `.mhd`: MetaImage, and `.raw` (dimensions and type from `options`), by this package;
/// - `.tesr`: Neper raster tessellation (ascii or binary data), by this package;
/// - `.mgh`, `.mgz`: FreeSurfer volumes (e.g. `aparc+aseg.mgz`), by this package;
/// - `.dream3d`: DREAM.3D (SIMPL) files, the `FeatureIds` cell array or `options.array_path`,
///   through libhdf5.
///
/// A 2D image has nz == 1. Unsigned 8/16/32-bit voxels keep their width; other integer voxels go
/// into the smallest unsigned type that holds the largest label; floating-point voxels are refused
/// unless `options.round_float`. Negative labels, label 0xFFFFFFFF (reserved, `outside_label`) and
/// images of more than `options.max_voxels` voxels are refused.
///
/// Every header is checked against the file's size (for gzip data: against the decompressed
/// length, which is counted without being held in memory) and against overflow before anything
/// sized by it is allocated, so a hostile file costs no more memory than its real content.
/// `Read_options`, `Read_error`, `Any_label_image_3`, `Image_file_info` and `voxel_type_name()`
/// are declared in `IO/internal/read_common.h`, which this header includes.
/// `options.progress`, when set, is told the fraction read while the file is read, the decoders'
/// part included (see `IO/internal/read_progress.h`), and 1 when the image is complete.
/// \throws Read_error with one line "PATH: problem".
inline Any_label_image_3 read_label_image(const std::string& path, const Read_options& options,
                                          Image_file_info& info)
{
  internal::Read_progress progress(options.progress);
  Any_label_image_3 image = internal::read_label_image_by_extension(path, options, info);
  progress.finish();
  return image;
}

/// \ingroup PkgLabeledDualContouringRef
/// Same, without the file information.
inline Any_label_image_3 read_label_image(const std::string& path, const Read_options& options = {})
{
  Image_file_info info;
  return read_label_image(path, options, info);
}

} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
