// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// XDMF 3 (.xdmf) over HDF5 (.h5 of the same stem): binary heavy data that ParaView, VisIt,
// meshio and FEniCS read without parsing text, for meshes too large for ASCII formats.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_XDMF_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_XDMF_3_H

#include <CGAL/Labeled_dual_contouring/IO/internal/hdf5_handles.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_atomically.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <cstdint>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

/// The HDF5 file that goes with `xdmf_path`: the same name with .h5 for .xdmf.
inline std::string xdmf_heavy_data_path(const std::string& xdmf_path)
{
  return xdmf_path.substr(0, xdmf_path.size() - 5) + ".h5";
}

#ifdef LDC_HAS_HDF5

template <class T>
void h5_write_dataset(const std::string& path, hid_t file, const char* name, hid_t type,
                      const std::vector<T>& data, std::size_t columns)
{
  const hsize_t dims[2] = {hsize_t(columns ? data.size() / columns : data.size()), hsize_t(columns)};
  H5_handle space(H5Screate_simple(columns ? 2 : 1, dims, nullptr), H5Sclose);
  H5_handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  if(!space.valid() || !lcpl.valid() || H5Pset_create_intermediate_group(lcpl.get(), 1) < 0)
    throw std::runtime_error(path + ": HDF5 error creating " + name);
  H5_handle set(H5Dcreate2(file, name, type, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if(!set.valid() || (!data.empty() && H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0))
    throw std::runtime_error(path + ": write error (HDF5 dataset " + name + ")");
}

template <class Index>
void h5_write_connectivity(const std::string& path, hid_t file, const Tetrahedral_mesh_3& mesh, hid_t type)
{
  std::vector<Index> v;
  v.reserve(4 * mesh.tetrahedra.size());
  for(const auto& t : mesh.tetrahedra)
    for(auto x : t) v.push_back(Index(x));
  h5_write_dataset(path, file, "/mesh/tetrahedra", type, v, 4);
  v.clear();
  for(const auto& t : mesh.interface_triangles)
    for(auto x : t) v.push_back(Index(x));
  h5_write_dataset(path, file, "/interfaces/triangles", type, v, 3);
}

/// Heavy data: /mesh/points (N x 3 float64), /mesh/tetrahedra (M x 4, int32 when it fits, else
/// int64, 0-based), /mesh/material (M uint32), /interfaces/triangles (T x 3, same type) and
/// /interfaces/pairs (T x 2 uint32, the two materials, outside_label on the box).
inline void write_mesh_hdf5(const std::string& h5_path, const std::string& report, const Tetrahedral_mesh_3& mesh,
                            bool wide)
{
  H5_quiet quiet;
  H5_handle file(H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if(!file.valid()) throw std::runtime_error(report + ": cannot write (HDF5 could not create '" + h5_path + "')");
  std::vector<double> xyz;
  xyz.reserve(3 * mesh.points.size());
  for(const auto& p : mesh.points) { xyz.push_back(p.x()); xyz.push_back(p.y()); xyz.push_back(p.z()); }
  h5_write_dataset(report, file.get(), "/mesh/points", H5T_IEEE_F64LE, xyz, 3);
  xyz = std::vector<double>();
  if(wide) h5_write_connectivity<std::int64_t>(report, file.get(), mesh, H5T_STD_I64LE);
  else h5_write_connectivity<std::int32_t>(report, file.get(), mesh, H5T_STD_I32LE);
  h5_write_dataset(report, file.get(), "/mesh/material", H5T_STD_U32LE, mesh.tetrahedron_materials, 0);
  std::vector<std::uint32_t> pairs;
  pairs.reserve(2 * mesh.triangle_materials.size());
  for(const auto& ab : mesh.triangle_materials) { pairs.push_back(ab[0]); pairs.push_back(ab[1]); }
  h5_write_dataset(report, file.get(), "/interfaces/pairs", H5T_STD_U32LE, pairs, 2);
  if(H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error(report + ": write error (HDF5 flush)");
  file.reset();
}

inline std::string xml_escaped(const std::string& s)
{
  std::string out;
  for(char c : s) {
    if(c == '&') out += "&amp;";
    else if(c == '<') out += "&lt;";
    else if(c == '>') out += "&gt;";
    else if(c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

/// The light data: one uniform grid of tetrahedra with cell data "material". The interface
/// triangles are in the HDF5 file only: XDMF readers (meshio's among them) take one grid.
inline void write_xdmf_text(std::ostream& os, const std::string& h5_name, const Tetrahedral_mesh_3& mesh, bool wide)
{
  const std::string np = std::to_string(mesh.points.size()), nt = std::to_string(mesh.tetrahedra.size());
  const std::string h5 = xml_escaped(h5_name);
  os << "<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n<Domain>\n<Grid Name=\"mesh\" GridType=\"Uniform\">\n"
     << "<Topology TopologyType=\"Tetrahedron\" NumberOfElements=\"" << nt << "\" NodesPerElement=\"4\">\n"
     << "<DataItem DataType=\"Int\" Precision=\"" << (wide ? 8 : 4) << "\" Format=\"HDF\" Dimensions=\"" << nt
     << " 4\">" << h5 << ":/mesh/tetrahedra</DataItem>\n</Topology>\n"
     << "<Geometry GeometryType=\"XYZ\">\n<DataItem DataType=\"Float\" Precision=\"8\" Format=\"HDF\" Dimensions=\""
     << np << " 3\">" << h5 << ":/mesh/points</DataItem>\n</Geometry>\n"
     << "<Attribute Name=\"material\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
     << "<DataItem DataType=\"UInt\" Precision=\"4\" Format=\"HDF\" Dimensions=\"" << nt << "\">" << h5
     << ":/mesh/material</DataItem>\n</Attribute>\n</Grid>\n</Domain>\n</Xdmf>\n";
}

/// Both files through temporaries renamed into place only when both were written.
inline void write_xdmf_3(const std::string& xdmf_path, const Tetrahedral_mesh_3& mesh)
{
  const std::string h5_path = xdmf_heavy_data_path(xdmf_path);
  const std::string h5_name = h5_path.substr(h5_path.find_last_of('/') == std::string::npos ? 0 : h5_path.find_last_of('/') + 1);
  if(h5_name.find(':') != std::string::npos)
    throw std::runtime_error(xdmf_path + ": the HDF5 file name '" + h5_name + "' contains ':', which XDMF cannot refer to");
  const bool wide = mesh.points.size() > 0x7fffffffull;
  const std::string h5_tmp = h5_path + ".tmp." + std::to_string(::getpid());
  try {
    write_mesh_hdf5(h5_tmp, xdmf_path, mesh, wide);
    write_atomically(xdmf_path + ".staged", [&](std::ostream& os) { write_xdmf_text(os, h5_name, mesh, wide); });
  } catch(...) {
    std::remove(h5_tmp.c_str());
    std::remove((xdmf_path + ".staged").c_str());
    throw;
  }
  if(std::rename(h5_tmp.c_str(), h5_path.c_str()) != 0) {
    std::remove(h5_tmp.c_str());
    std::remove((xdmf_path + ".staged").c_str());
    throw std::runtime_error(h5_path + ": cannot rename the temporary file into place");
  }
  if(std::rename((xdmf_path + ".staged").c_str(), xdmf_path.c_str()) != 0) {
    std::remove((xdmf_path + ".staged").c_str());
    throw std::runtime_error(xdmf_path + ": cannot rename the temporary file into place");
  }
}

#else

inline void write_xdmf_3(const std::string& xdmf_path, const Tetrahedral_mesh_3&)
{
  throw std::runtime_error(xdmf_path + ": XDMF output was not compiled in (libhdf5 not found)");
}

#endif

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
