// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// ldcmesh info: what is in a label image (geometry, voxel type, label histogram, components).
#ifndef LDCMESH_CMD_INFO_H
#define LDCMESH_CMD_INFO_H

#include "cli_common.h"
#include "progress.h"

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/label_image_statistics.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <variant>

namespace ldcmesh {

inline void info_usage(std::ostream& out)
{
  out << "usage: ldcmesh info IMAGE [--json] [--round-float] [--dims X Y Z --type T [--spacing SX SY SZ]]\n"
         "                    [--array PATH]\n"
         "Prints the dimensions, spacing, origin and voxel type of a label image, its label\n"
         "histogram and the number of 6-connected components of every label.\n"
         "IMAGE: .inr .inr.gz .hdr/.img (Analyze) .nii .nii.gz .nrrd .nhdr .tif/.tiff (stack)\n"
         "       .mha .mhd .raw .tesr (Neper) .mgh .mgz (FreeSurfer) .dream3d (DREAM.3D)\n"
         "options:\n"
         "  --json             print one JSON object instead of text (default: text)\n"
         "  --round-float      accept a floating-point image by rounding its values (default: refuse it)\n"
         "  --dims X Y Z       dimensions of a .raw file (x fastest; no default, required for .raw)\n"
         "  --type T           voxel type of a .raw file: uint8, uint16 or uint32 (little endian; no\n"
         "                     default, required for .raw)\n"
         "  --spacing SX SY SZ voxel spacing of a .raw file (default 1 1 1)\n"
         "  --array PATH       HDF5 path of the cell array of a .dream3d file (default: the first\n"
         "                     FeatureIds array of an image data container)\n"
         "JSON keys:\n"
         "  file             the IMAGE argument\n"
         "  format           file format as read, e.g. \"NRRD (gzip)\"\n"
         "  dimensions       [nx, ny, nz]; a 2D image has nz = 1\n"
         "  spacing, origin  [x, y, z] in world units (origin = centre of voxel (0,0,0))\n"
         "  voxel_type       label type in memory: \"uint8\", \"uint16\" or \"uint32\"\n"
         "  file_voxel_type  voxel type stored in the file, e.g. \"int16\"\n"
         "  number_of_voxels nx * ny * nz\n"
         "  number_of_labels distinct labels present\n"
         "  labels           [{\"label\": L, \"voxels\": N, \"components\": C}, ...] by increasing L;\n"
         "                   C counts 6-connected (face-adjacent) pieces of label L\n";
}

namespace info_internal {

inline std::string number(double x) { return CGAL::Labeled_dual_contouring::IO::internal::shortest_decimal(x); }

} // namespace info_internal

inline int cmd_info(int argc, char** argv)
{
  namespace IO = CGAL::Labeled_dual_contouring::IO;
  using namespace info_internal;
  IO::Read_options options;
  std::string image_path;
  bool json = false, raw_options = false;
  for(int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto need = [&](int count) {
      if(a + count >= argc)
        throw Usage_error(arg + " expects " + std::to_string(count) + " value" + (count > 1 ? "s" : ""));
    };
    if(arg == "--help" || arg == "-h") {
      info_usage(std::cout);
      return 0;
    } else if(arg == "--json") {
      json = true;
    } else if(arg == "--round-float") {
      options.round_float = true;
    } else if(arg == "--dims") {
      need(3);
      for(int d = 0; d < 3; ++d) options.raw_dims[d] = parse_positive_size(arg, argv[++a]);
      raw_options = true;
    } else if(arg == "--type") {
      need(1);
      options.raw_type = argv[++a];
      if(options.raw_type != "uint8" && options.raw_type != "uint16" && options.raw_type != "uint32")
        throw Usage_error("--type must be uint8, uint16 or uint32, not '" + options.raw_type + "'");
      raw_options = true;
    } else if(arg == "--spacing") {
      need(3);
      for(int d = 0; d < 3; ++d) options.raw_spacing[d] = parse_positive_double(arg, argv[++a]);
      raw_options = true;
    } else if(arg == "--array") {
      need(1);
      options.array_path = argv[++a];
    } else if(!arg.empty() && arg[0] == '-') {
      throw Usage_error("unknown option '" + arg + "' (try 'ldcmesh info --help')");
    } else if(image_path.empty()) {
      image_path = arg;
    } else {
      throw Usage_error("more than one image given ('" + image_path + "' and '" + arg + "')");
    }
  }
  if(image_path.empty()) throw Usage_error("no image given (try 'ldcmesh info --help')");
  const bool raw = IO::internal::ends_with_nocase(image_path, ".raw");
  if(raw_options && !raw) throw Usage_error("--dims, --type and --spacing apply to .raw files only");
  if(!options.array_path.empty() && !IO::internal::ends_with_nocase(image_path, ".dream3d"))
    throw Usage_error("--array applies to .dream3d files only");
  if(raw && (options.raw_dims[0] == 0 || options.raw_type.empty()))
    throw Usage_error("a .raw file needs --dims X Y Z and --type uint8|uint16|uint32");

  IO::Image_file_info file_info;
  Progress_display display("ldcmesh info", true);
  display.begin("read");
  const IO::Any_label_image_3 image = IO::read_label_image(image_path, with_progress(display, "read", options), file_info);
  display.begin("statistics");
  const std::function<void(double)> statistics_progress = display.reporter("statistics");
  const auto stats = std::visit(
    [&](const auto& im) { return CGAL::Labeled_dual_contouring::label_image_statistics(im, statistics_progress); }, image);
  display.end();
  std::array<std::size_t, 3> dims;
  std::array<double, 3> spacing, origin;
  std::visit([&](const auto& im) {
    dims = im.dimensions();
    spacing = im.spacing();
    origin = im.origin();
  }, image);
  const std::string type = IO::voxel_type_name(image);

  std::ostringstream out;
  if(json) {
    out << "{\"file\": " << json_string(image_path) << ", \"format\": " << json_string(file_info.format)
        << ", \"dimensions\": [" << dims[0] << ", " << dims[1] << ", " << dims[2] << "]"
        << ", \"spacing\": [" << number(spacing[0]) << ", " << number(spacing[1]) << ", " << number(spacing[2]) << "]"
        << ", \"origin\": [" << number(origin[0]) << ", " << number(origin[1]) << ", " << number(origin[2]) << "]"
        << ", \"voxel_type\": " << json_string(type) << ", \"file_voxel_type\": " << json_string(file_info.file_voxel_type)
        << ", \"number_of_voxels\": " << stats.number_of_voxels << ", \"number_of_labels\": " << stats.labels.size()
        << ", \"labels\": [";
    for(std::size_t i = 0; i < stats.labels.size(); ++i)
      out << (i ? ", " : "") << "{\"label\": " << stats.labels[i].label << ", \"voxels\": " << stats.labels[i].voxels
          << ", \"components\": " << stats.labels[i].components << "}";
    out << "]}\n";
  } else {
    out << "file:        " << image_path << "\n"
        << "format:      " << file_info.format << "\n"
        << "dimensions:  " << dims[0] << " x " << dims[1] << " x " << dims[2] << (dims[2] == 1 ? " (2D)" : "") << "\n"
        << "spacing:     " << number(spacing[0]) << " " << number(spacing[1]) << " " << number(spacing[2]) << "\n"
        << "origin:      " << number(origin[0]) << " " << number(origin[1]) << " " << number(origin[2]) << "\n"
        << "voxel type:  " << type;
    if(file_info.file_voxel_type != type) out << " (stored in the file as " << file_info.file_voxel_type << ")";
    out << "\n"
        << "voxels:      " << stats.number_of_voxels << "\n"
        << "labels:      " << stats.labels.size() << "\n"
        << "label: voxels, 6-connected components\n";
    for(const auto& l : stats.labels)
      out << "  " << l.label << ": " << l.voxels << ", " << l.components << (l.components == 1 ? " component" : " components") << "\n";
  }
  std::cout << out.str() << std::flush;
  return 0;
}

} // namespace ldcmesh

#endif
