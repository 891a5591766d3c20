// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// MetaImage (.mha with the data after the header, .mhd with a separate data file) and headerless
// .raw volumes, read by the project itself: "Key = Value" lines up to ElementDataFile, then binary
// voxels, optionally zlib-compressed (CompressedData = True).
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_METAIMAGE_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_METAIMAGE_H

#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#include <map>
#include <string>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

inline Voxel_type metaimage_voxel_type(const std::string& name)
{
  static const std::map<std::string, Voxel_type> types = {
    {"MET_CHAR", {'i', 1}}, {"MET_UCHAR", {'u', 1}}, {"MET_SHORT", {'i', 2}}, {"MET_USHORT", {'u', 2}},
    {"MET_INT", {'i', 4}}, {"MET_UINT", {'u', 4}},
    // MetaIO's LONG is 4 bytes on every platform.
    {"MET_LONG", {'i', 4}}, {"MET_ULONG", {'u', 4}},
    {"MET_LONG_LONG", {'i', 8}}, {"MET_ULONG_LONG", {'u', 8}},
    {"MET_FLOAT", {'f', 4}}, {"MET_DOUBLE", {'f', 8}}};
  const auto it = types.find(name);
  return it == types.end() ? Voxel_type() : it->second;
}

inline bool metaimage_bool(const std::string& path, const std::string& key, const std::string& value)
{
  const std::string v = lower(value);
  if(v == "true" || v == "1") return true;
  if(v == "false" || v == "0") return false;
  fail(path, "bad MetaImage value '" + key + " = " + value + "'");
}

inline Any_label_image_3 read_metaimage(const std::string& path, const Read_options& options, Image_file_info& info)
{
  info.format = "MetaImage";
  // Header lines up to and including ElementDataFile, which must be last.
  std::map<std::string, std::string> fields;
  std::uint64_t header_end = 0;
  {
    Byte_source src(path, 0, Byte_source::PLAIN);
    std::string line;
    bool done = false;
    char ch;
    while(!done) {
      line.clear();
      while(true) {
        if(src.read(&ch, 1) != 1) {
          if(fields.empty() && line.empty()) fail(path, "empty MetaImage file");
          fail(path, "MetaImage header has no ElementDataFile line");
        }
        ++header_end;
        if(ch == '\n') break;
        line += ch;
        if(line.size() > 65536) fail(path, "not a MetaImage file (header line longer than 64 KB)");
      }
      if(header_end > (std::uint64_t(1) << 20)) fail(path, "MetaImage header longer than 1 MB");
      const std::string t = trim(line);
      if(t.empty()) continue;
      const std::size_t eq = t.find('=');
      if(eq == std::string::npos) fail(path, "bad MetaImage header line '" + t + "'");
      const std::string key = trim(t.substr(0, eq));
      fields[key] = trim(t.substr(eq + 1));
      if(key == "ElementDataFile") done = true;
    }
  }
  auto has = [&](const char* k) { return fields.count(k) != 0; };
  auto get = [&](const char* k) -> const std::string& {
    const auto it = fields.find(k);
    if(it == fields.end()) fail(path, std::string("MetaImage header has no ") + k);
    return it->second;
  };
  if(has("ObjectType") && get("ObjectType") != "Image")
    fail(path, "MetaImage ObjectType '" + get("ObjectType") + "' is not an image");

  std::int64_t ndims = 0;
  if(!parse_int64(get("NDims"), ndims) || (ndims != 2 && ndims != 3))
    fail(path, "MetaImage NDims '" + get("NDims") + "' is not 2 or 3 (a label image is 2D or 3D)");
  std::array<std::int64_t, 3> dims{1, 1, 1};
  const std::vector<std::string> size_words = split_words(get("DimSize"));
  if(std::int64_t(size_words.size()) != ndims) fail(path, "MetaImage DimSize does not have NDims values");
  for(std::size_t d = 0; d < size_words.size(); ++d)
    if(!parse_int64(size_words[d], dims[d])) fail(path, "bad MetaImage DimSize value '" + size_words[d] + "'");

  const Voxel_type type = metaimage_voxel_type(get("ElementType"));
  if(!type.known()) fail(path, "unknown voxel type '" + get("ElementType") + "'");
  info.file_voxel_type = type_name(type);
  if(has("ElementNumberOfChannels") && trim(get("ElementNumberOfChannels")) != "1")
    fail(path, "a MetaImage of " + get("ElementNumberOfChannels") + " channels is not a label image");
  if(has("BinaryData") && !metaimage_bool(path, "BinaryData", get("BinaryData")))
    fail(path, "ASCII MetaImage data is not supported");
  bool big_endian = false;
  if(has("BinaryDataByteOrderMSB")) big_endian = metaimage_bool(path, "BinaryDataByteOrderMSB", get("BinaryDataByteOrderMSB"));
  else if(has("ElementByteOrderMSB")) big_endian = metaimage_bool(path, "ElementByteOrderMSB", get("ElementByteOrderMSB"));
  const bool compressed = has("CompressedData") && metaimage_bool(path, "CompressedData", get("CompressedData"));

  Image_geometry g;
  auto read_triple = [&](const char* key, std::array<double, 3>& v) {
    if(!has(key)) return false;
    const std::vector<std::string> w = split_words(get(key));
    if(std::int64_t(w.size()) < ndims) fail(path, std::string("MetaImage ") + key + " does not have NDims values");
    for(std::int64_t d = 0; d < ndims; ++d)
      if(!parse_double(w[std::size_t(d)], v[std::size_t(d)]))
        fail(path, std::string("bad MetaImage ") + key + " value '" + w[std::size_t(d)] + "'");
    return true;
  };
  if(!read_triple("ElementSpacing", g.spacing)) read_triple("ElementSize", g.spacing);
  if(!read_triple("Offset", g.origin))
    if(!read_triple("Origin", g.origin)) read_triple("Position", g.origin);
  for(double& s : g.spacing) s = std::fabs(s);
  check_geometry(path, g);

  const std::uint64_t n = checked_voxel_count(path, dims, options);
  refuse_float_unless_allowed(path, type, options);
  const std::uint64_t bytes = n * type.bytes;

  // Where the data is.
  const std::string df = get("ElementDataFile");
  std::string data_path = path;
  std::uint64_t offset = header_end;
  if(df == "LOCAL") {
    info.format = "MetaImage (.mha)";
  } else {
    if(df == "LIST" || split_words(df).size() != 1)
      fail(path, "MetaImage data split over several files ('ElementDataFile = " + df + "') is not supported");
    data_path = sibling_path(path, df);
    offset = 0;
    info.format = "MetaImage (.mhd + data file)";
    std::uint64_t unused;
    if(!file_size(data_path, unused)) fail(path, "MetaImage data file '" + data_path + "' not found");
  }
  if(has("HeaderSize")) {
    std::int64_t skip;
    if(!parse_int64(get("HeaderSize"), skip) || skip < -1) fail(path, "bad MetaImage HeaderSize '" + get("HeaderSize") + "'");
    if(skip == -1) {
      if(compressed) fail(path, "MetaImage HeaderSize = -1 needs uncompressed data");
      const std::uint64_t size = require_file_size(data_path);
      if(size < bytes)
        fail(path, "truncated data: " + std::to_string(size) + " of " + std::to_string(bytes) + " bytes present");
      offset = size - bytes;
    } else {
      offset += std::uint64_t(skip);
    }
  }
  const Byte_source::Compression c = compressed ? Byte_source::DEFLATE : Byte_source::PLAIN;
  if(compressed) info.format += ", zlib";
  require_data_bytes(data_path, offset, c, bytes, path);
  g.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  Byte_source src(data_path, offset, c, path);
  return read_voxels(path, src, type, big_endian, g, options);
}

/// A headerless volume: dimensions and type come from the options.
inline Any_label_image_3 read_raw(const std::string& path, const Read_options& options, Image_file_info& info)
{
  info.format = "raw";
  if(options.raw_dims[0] == 0 && options.raw_dims[1] == 0 && options.raw_dims[2] == 0)
    fail(path, "a .raw file needs its dimensions (--dims X Y Z) and voxel type (--type uint8|uint16|uint32)");
  Voxel_type type;
  if(options.raw_type == "uint8") type = {'u', 1};
  else if(options.raw_type == "uint16") type = {'u', 2};
  else if(options.raw_type == "uint32") type = {'u', 4};
  else if(options.raw_type.empty()) fail(path, "a .raw file needs its voxel type (--type uint8|uint16|uint32)");
  else fail(path, "unknown raw voxel type '" + options.raw_type + "' (uint8, uint16 or uint32)");
  info.file_voxel_type = type_name(type);
  std::array<std::int64_t, 3> dims;
  for(int d = 0; d < 3; ++d) {
    if(options.raw_dims[d] > std::size_t(std::numeric_limits<std::int64_t>::max()))
      fail(path, "raw dimensions overflow");
    dims[d] = std::int64_t(options.raw_dims[d]);
  }
  const std::uint64_t n = checked_voxel_count(path, dims, options);
  Image_geometry g;
  g.spacing = options.raw_spacing;
  check_geometry(path, g);
  const std::uint64_t size = require_file_size(path);
  if(size != n * type.bytes)
    fail(path, "raw file has " + std::to_string(size) + " bytes, but " + std::to_string(dims[0]) + " x "
                 + std::to_string(dims[1]) + " x " + std::to_string(dims[2]) + " " + options.raw_type + " voxels are "
                 + std::to_string(n * type.bytes) + " bytes");
  g.dims = {std::size_t(dims[0]), std::size_t(dims[1]), std::size_t(dims[2])};
  expect_file_bytes(path, 0);
  Byte_source src(path, 0, Byte_source::PLAIN);
  return read_voxels(path, src, type, false, g, options);
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
