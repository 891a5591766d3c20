// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// DREAM.3D (.dream3d, HDF5; SIMPL file version 7): a cell array of an image geometry,
//   /DataContainers/<container>/_SIMPL_GEOMETRY/{DIMENSIONS, SPACING, ORIGIN}   (x, y, z order)
//   /DataContainers/<container>/<cell attribute matrix>/<array>   (shape z, y, x[, 1])
// by default the first "FeatureIds" array found, else the one `Read_options::array_path` names.
// Every size the file declares is checked against the geometry, the voxel limit and the file's
// size before the voxels are allocated and read.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_DREAM3D_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_READ_DREAM3D_H

#include <CGAL/Labeled_dual_contouring/IO/internal/hdf5_handles.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/read_common.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

#ifdef LDC_HAS_HDF5

inline bool h5_exists(hid_t file, const std::string& path)
{
  // Each link on the way must exist: H5Lexists on "a/b" fails when "a" is missing.
  std::size_t pos = 0;
  while((pos = path.find('/', pos + 1)) != std::string::npos)
    if(H5Lexists(file, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

enum class H5_object { none, group, dataset };

// By opening it: portable across HDF5 1.10 to 1.14, whose H5Oget_info signatures differ.
inline H5_object h5_object_type(hid_t file, const std::string& path)
{
  if(!h5_exists(file, path)) return H5_object::none;
  if(H5_handle(H5Gopen2(file, path.c_str(), H5P_DEFAULT), H5Gclose).valid()) return H5_object::group;
  if(H5_handle(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose).valid()) return H5_object::dataset;
  return H5_object::none;
}

inline std::vector<std::string> h5_children(hid_t file, const std::string& group)
{
  std::vector<std::string> names;
  H5_handle g(H5Gopen2(file, group.c_str(), H5P_DEFAULT), H5Gclose);
  if(!g.valid()) return names;
  H5G_info_t gi;
  if(H5Gget_info(g.get(), &gi) < 0) return names;
  for(hsize_t i = 0; i < gi.nlinks && i < 100000; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if(len <= 0 || len > 4096) continue;
    std::string name(std::size_t(len) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, &name[0], name.size(), H5P_DEFAULT);
    name.resize(std::size_t(len));
    names.push_back(name);
  }
  return names;
}

/// A small numeric dataset of exactly 3 values (DIMENSIONS, SPACING, ORIGIN), converted by HDF5.
template <class T>
std::array<T, 3> h5_read_triple(const std::string& path, hid_t file, const std::string& name, hid_t mem_type)
{
  H5_handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if(!set.valid()) fail(path, "DREAM3D geometry has no " + name);
  H5_handle space(H5Dget_space(set.get()), H5Sclose);
  H5_handle type(H5Dget_type(set.get()), H5Tclose);
  const H5T_class_t cls = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if(!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 3 || (cls != H5T_INTEGER && cls != H5T_FLOAT))
    fail(path, "DREAM3D " + name + " is not 3 numbers");
  std::array<T, 3> v{};
  if(H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail(path, "cannot read DREAM3D " + name);
  return v;
}

inline std::string h5_string_attribute(hid_t file, const std::string& object, const char* name)
{
  if(H5Aexists_by_name(file, object.c_str(), name, H5P_DEFAULT) <= 0) return std::string();
  H5_handle a(H5Aopen_by_name(file, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5_handle t(a.valid() ? H5Aget_type(a.get()) : -1, H5Tclose);
  if(!t.valid() || H5Tget_class(t.get()) != H5T_STRING) return std::string();
  H5_handle space(H5Aget_space(a.get()), H5Sclose);
  if(!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) return std::string();
  if(H5Tis_variable_str(t.get()) > 0) {
    char* s = nullptr;
    H5_handle mt(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mt.get(), H5T_VARIABLE);
    if(H5Aread(a.get(), mt.get(), &s) < 0 || !s) return std::string();
    std::string r(s);
    H5free_memory(s);
    return r;
  }
  const std::size_t size = H5Tget_size(t.get());
  if(size == 0 || size > 4096) return std::string();
  std::string r(size, '\0');
  if(H5Aread(a.get(), t.get(), &r[0]) < 0) return std::string();
  return std::string(r.c_str());  // up to the first NUL of fixed-size strings
}

inline std::string parent_path(const std::string& p)
{
  const std::size_t slash = p.find_last_of('/');
  return slash == std::string::npos || slash == 0 ? std::string() : p.substr(0, slash);
}

inline Any_label_image_3 read_dream3d(const std::string& path, const Read_options& options, Image_file_info& info)
{
  const std::uint64_t file_bytes = require_file_size(path);
  H5_quiet quiet;
  if(H5Fis_hdf5(path.c_str()) <= 0) fail(path, "not an HDF5 file (a .dream3d file is HDF5)");
  H5_handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if(!file.valid()) fail(path, "HDF5 cannot open the file");
  const hid_t f = file.get();
  info.format = "DREAM3D";

  // The array, and the data container it belongs to.
  std::string array = options.array_path;
  if(!array.empty() && array[0] != '/') array = "/" + array;
  if(array.empty()) {
    if(h5_object_type(f, "/DataContainers") != H5_object::group) {
      if(h5_exists(f, "/DataStructure"))
        fail(path, "DREAM3D-NX file (/DataStructure) not supported; save it as a DREAM3D 6 (SIMPL) file");
      fail(path, "no /DataContainers group: not a DREAM3D file");
    }
    for(const std::string& dc : h5_children(f, "/DataContainers")) {
      const std::string base = "/DataContainers/" + dc;
      if(h5_object_type(f, base + "/_SIMPL_GEOMETRY") != H5_object::group) continue;
      for(const std::string& am : h5_children(f, base))
        if(h5_object_type(f, base + "/" + am + "/FeatureIds") == H5_object::dataset) {
          array = base + "/" + am + "/FeatureIds";
          break;
        }
      if(!array.empty()) break;
    }
    if(array.empty()) fail(path, "no FeatureIds cell array in any image data container (name one with --array PATH)");
  } else if(h5_object_type(f, array) != H5_object::dataset) {
    fail(path, "no dataset '" + array + "' (--array names an HDF5 path such as /DataContainers/ImageDataContainer/CellData/FeatureIds)");
  }
  info.format = "DREAM3D (" + array + ")";
  const std::string geometry = parent_path(parent_path(array)) + "/_SIMPL_GEOMETRY";
  if(h5_object_type(f, geometry) != H5_object::group) fail(path, "no image geometry '" + geometry + "' for the array");
  const std::string geometry_type = h5_string_attribute(f, geometry, "GeometryTypeName");
  if(!geometry_type.empty() && geometry_type != "ImageGeometry")
    fail(path, "the data container's geometry is a " + geometry_type + ", not an ImageGeometry");

  const auto d = h5_read_triple<std::int64_t>(path, f, geometry + "/DIMENSIONS", H5T_NATIVE_INT64);
  const auto spacing = h5_read_triple<double>(path, f, geometry + "/SPACING", H5T_NATIVE_DOUBLE);
  const auto origin = h5_read_triple<double>(path, f, geometry + "/ORIGIN", H5T_NATIVE_DOUBLE);
  Image_geometry g;
  g.spacing = spacing;
  // DREAM3D's origin is the image's corner; this package's is the centre of voxel (0, 0, 0).
  for(int k = 0; k < 3; ++k) g.origin[std::size_t(k)] = origin[std::size_t(k)] + spacing[std::size_t(k)] / 2;
  check_geometry(path, g);
  const std::uint64_t n = checked_voxel_count(path, {d[0], d[1], d[2]}, options);

  H5_handle set(H5Dopen2(f, array.c_str(), H5P_DEFAULT), H5Dclose);
  H5_handle space(set.valid() ? H5Dget_space(set.get()) : -1, H5Sclose);
  H5_handle type(set.valid() ? H5Dget_type(set.get()) : -1, H5Tclose);
  if(!space.valid() || !type.valid()) fail(path, "cannot open the array '" + array + "'");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t shape[4] = {0, 0, 0, 0};
  if(rank != 3 && rank != 4) fail(path, "array '" + array + "' has rank " + std::to_string(rank) + " (expected z, y, x[, 1])");
  H5Sget_simple_extent_dims(space.get(), shape, nullptr);
  if(rank == 4 && shape[3] != 1)
    fail(path, "array '" + array + "' has " + std::to_string(shape[3]) + " components per voxel: not a label array");
  if(shape[0] != hsize_t(d[2]) || shape[1] != hsize_t(d[1]) || shape[2] != hsize_t(d[0]))
    fail(path, "array '" + array + "' is " + std::to_string(shape[2]) + " x " + std::to_string(shape[1]) + " x "
                 + std::to_string(shape[0]) + ", the geometry " + std::to_string(d[0]) + " x " + std::to_string(d[1])
                 + " x " + std::to_string(d[2]));

  Voxel_type vt;
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t bytes = H5Tget_size(type.get());
  if(cls == H5T_INTEGER && (bytes == 1 || bytes == 2 || bytes == 4 || bytes == 8))
    vt = Voxel_type{H5Tget_sign(type.get()) == H5T_SGN_2 ? 'i' : 'u', unsigned(bytes)};
  else if(cls == H5T_FLOAT && (bytes == 4 || bytes == 8))
    vt = Voxel_type{'f', unsigned(bytes)};
  else
    fail(path, "array '" + array + "' is not of an integer or floating-point type");
  info.file_voxel_type = type_name(vt);
  refuse_float_unless_allowed(path, vt, options);

  // Contiguous data must lie inside the file; chunked (compressed) data is bounded by the voxel
  // limit, which HDF5 decompresses into the buffer allocated below and no further.
  H5_handle plist(H5Dget_create_plist(set.get()), H5Pclose);
  const H5D_layout_t layout = plist.valid() ? H5Pget_layout(plist.get()) : H5D_LAYOUT_ERROR;
  const std::uint64_t need = n * vt.bytes;
  if(layout == H5D_CONTIGUOUS) {
    const haddr_t at = H5Dget_offset(set.get());
    if(at == HADDR_UNDEF) fail(path, "truncated data: array '" + array + "' has no data in the file");
    if(std::uint64_t(at) > file_bytes || file_bytes - std::uint64_t(at) < need)
      fail(path, "truncated data: array '" + array + "' needs " + std::to_string(need) + " bytes from offset "
                   + std::to_string(at) + ", the file has " + std::to_string(file_bytes));
  } else if(layout != H5D_CHUNKED && layout != H5D_COMPACT) {
    fail(path, "array '" + array + "' has an unsupported HDF5 storage layout");
  }

  g.dims = {std::size_t(d[0]), std::size_t(d[1]), std::size_t(d[2])};
  return visit_voxel_type(vt, [&](auto t) {
    typedef decltype(t) T;
    hid_t mem;
    if constexpr(std::is_same<T, float>::value) mem = H5T_NATIVE_FLOAT;
    else if constexpr(std::is_same<T, double>::value) mem = H5T_NATIVE_DOUBLE;
    else if constexpr(std::is_same<T, std::int8_t>::value) mem = H5T_NATIVE_INT8;
    else if constexpr(std::is_same<T, std::uint8_t>::value) mem = H5T_NATIVE_UINT8;
    else if constexpr(std::is_same<T, std::int16_t>::value) mem = H5T_NATIVE_INT16;
    else if constexpr(std::is_same<T, std::uint16_t>::value) mem = H5T_NATIVE_UINT16;
    else if constexpr(std::is_same<T, std::int32_t>::value) mem = H5T_NATIVE_INT32;
    else if constexpr(std::is_same<T, std::uint32_t>::value) mem = H5T_NATIVE_UINT32;
    else if constexpr(std::is_same<T, std::int64_t>::value) mem = H5T_NATIVE_INT64;
    else mem = H5T_NATIVE_UINT64;
    std::vector<T> buffer = voxel_buffer<T>(n);
    expect_bytes(std::uint64_t(H5Dget_storage_size(set.get())));
    if(H5Dread(set.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
      fail(path, "HDF5 cannot read the array '" + array + "' (corrupt or truncated data)");
    return to_label_image(path, buffer.data(), g, options);
  });
}

#else

inline Any_label_image_3 read_dream3d(const std::string& path, const Read_options&, Image_file_info&)
{
  fail(path, "DREAM3D support was not compiled in (libhdf5 not found)");
}

#endif

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
