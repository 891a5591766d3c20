// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_TETRAHEDRAL_MESH_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_TETRAHEDRAL_MESH_3_H

#include <CGAL/Labeled_dual_contouring/IO/internal/file_names.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_abaqus_3.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_atomically.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_gmsh_3.h>
#include <CGAL/Labeled_dual_contouring/IO/internal/write_xdmf_3.h>
#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

// Fixed, locale-independent formatting: the same mesh always gives the same bytes.
// Shortest representation that reads back to the same double (std::to_chars), locale-free.
inline void put_double(std::string& s, double x)
{
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, std::size_t(r.ptr - buf));
}
inline void put_uint(std::string& s, std::uint64_t x)
{
  char buf[24];
  int n = 0;
  do { buf[n++] = char('0' + x % 10); x /= 10; } while(x);
  while(n) s.push_back(buf[--n]);
}
// Buffers and flushes in blocks so that large meshes do not go through ostream one number at a time.
class Writer
{
public:
  explicit Writer(std::ostream& out) : out_(out) { s_.reserve(1 << 20); }
  ~Writer() { flush(); }
  Writer& d(double x) { put_double(s_, x); return maybe(); }
  Writer& u(std::uint64_t x) { put_uint(s_, x); return maybe(); }
  Writer& t(const char* x) { s_ += x; return maybe(); }
  Writer& t(const std::string& x) { s_ += x; return maybe(); }
  Writer& c(char ch) { s_.push_back(ch); return *this; }
  void flush() { out_.write(s_.data(), std::streamsize(s_.size())); s_.clear(); }

private:
  Writer& maybe() { if(s_.size() > (1u << 20)) flush(); return *this; }
  std::ostream& out_;
  std::string s_;
};

} // namespace internal

/// Ids of the (material, material) pairs of the interface triangles: 1, 2, ... in increasing
/// order of the pair (first, second). Used as the triangle reference in medit files.
inline std::map<std::array<std::uint32_t, 2>, std::uint32_t> interface_pair_ids(const Tetrahedral_mesh_3& mesh)
{
  std::vector<std::array<std::uint32_t, 2>> pairs(mesh.triangle_materials.begin(), mesh.triangle_materials.end());
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::map<std::array<std::uint32_t, 2>, std::uint32_t> ids;
  for(std::size_t i = 0; i < pairs.size(); ++i) ids[pairs[i]] = std::uint32_t(i + 1);
  return ids;
}

/// Medit .mesh: Vertices (reference 0), Triangles (the interface triangles, reference = pair id,
/// the mapping written as comment lines `# pair ID A B` just before the section; B = 4294967295
/// is the image box), Tetrahedra (reference = material label). Indices are 1-based. A non-empty
/// `generator` is written as `# generator WORDS` (`ldcmesh check` runs its lattice checks on
/// `ldcmesh lattice`; say so only for a mesh whose vertices the mesher placed).
inline void write_medit(std::ostream& os, const Tetrahedral_mesh_3& mesh, const std::string& generator = std::string())
{
  internal::Writer w(os);
  w.t("MeshVersionFormatted 2\n");
  if(!generator.empty()) w.t("# generator ").t(generator).c('\n');
  w.t("\nDimension 3\n\nVertices\n").u(mesh.points.size()).c('\n');
  for(const auto& p : mesh.points) w.d(p.x()).c(' ').d(p.y()).c(' ').d(p.z()).t(" 0\n");
  const auto ids = interface_pair_ids(mesh);
  w.t("\n# interface pair ids: # pair ID A B (A < B; B = 0 is the background, 4294967295 the image box)\n");
  for(const auto& kv : ids) w.t("# pair ").u(kv.second).c(' ').u(kv.first[0]).c(' ').u(kv.first[1]).c('\n');
  w.t("Triangles\n").u(mesh.interface_triangles.size()).c('\n');
  for(std::size_t i = 0; i < mesh.interface_triangles.size(); ++i) {
    const auto& t = mesh.interface_triangles[i];
    w.u(t[0] + 1).c(' ').u(t[1] + 1).c(' ').u(t[2] + 1).c(' ').u(ids.at(mesh.triangle_materials[i])).c('\n');
  }
  w.t("\nTetrahedra\n").u(mesh.tetrahedra.size()).c('\n');
  for(std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const auto& t = mesh.tetrahedra[i];
    w.u(t[0] + 1).c(' ').u(t[1] + 1).c(' ').u(t[2] + 1).c(' ').u(t[3] + 1).c(' ').u(mesh.tetrahedron_materials[i]).c('\n');
  }
  w.t("\nEnd\n");
}

namespace internal {

// One block of VTK's appended raw data: a UInt64 byte count, then the bytes, in the host's order
// (the header declares it).
template <class T>
void put_vtk_block(std::ostream& os, const std::vector<T>& v)
{
  const std::uint64_t n = std::uint64_t(v.size()) * sizeof(T);
  os.write(reinterpret_cast<const char*>(&n), sizeof n);
  if(n) os.write(reinterpret_cast<const char*>(v.data()), std::streamsize(n));
}

inline bool host_is_little_endian()
{
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// The same block, `count` values made by `fill(b, e, out)` for the items [b, e), `per_item`
// values each, through a buffer of 64 k items: a copy of a mesh-sized array (3.4 GB of connectivity
// for 212 M tets) was the writer's peak.
template <class T, class Fill>
void put_vtk_block_streamed(std::ostream& os, std::uint64_t items, int per_item, const Fill& fill)
{
  const std::uint64_t n = items * std::uint64_t(per_item) * sizeof(T);
  os.write(reinterpret_cast<const char*>(&n), sizeof n);
  const std::uint64_t chunk = std::uint64_t(1) << 16;
  std::vector<T> buf(std::size_t(std::min(items, chunk)) * std::size_t(per_item));
  for(std::uint64_t b = 0; b < items; b += chunk) {
    const std::uint64_t e = std::min(items, b + chunk);
    fill(std::size_t(b), std::size_t(e), buf.data());
    os.write(reinterpret_cast<const char*>(buf.data()), std::streamsize((e - b) * std::uint64_t(per_item) * sizeof(T)));
  }
}

template <class Index>
void write_vtu_cells(std::ostream& os, const Tetrahedral_mesh_3& mesh, bool offsets)
{
  const auto& T = mesh.tetrahedra;
  if(offsets)
    put_vtk_block_streamed<Index>(os, T.size(), 1, [](std::size_t b, std::size_t e, Index* out) {
      for(std::size_t i = b; i < e; ++i) *out++ = Index(4 * (i + 1));
    });
  else
    put_vtk_block_streamed<Index>(os, T.size(), 4, [&T](std::size_t b, std::size_t e, Index* out) {
      for(std::size_t i = b; i < e; ++i)
        for(int k = 0; k < 4; ++k) *out++ = Index(T[i][k]);
    });
}

} // namespace internal

/// VTK XML unstructured grid with binary appended data (raw, not base64: 40% smaller than
/// ASCII and no parsing on load). Cell data "material" and "joe_liu" (the tet quality).
/// Connectivity and offsets are Int32 when they fit, else Int64.
inline void write_vtu(std::ostream& os, const Tetrahedral_mesh_3& mesh)
{
  const std::uint64_t np = mesh.points.size(), nt = mesh.tetrahedra.size();
  const bool wide = np > 0x7fffffffull || 4 * nt > 0x7fffffffull;
  const std::uint64_t isz = wide ? 8 : 4;
  const char* itype = wide ? "Int64" : "Int32";
  // Offsets of the blocks after '_': each block is an 8-byte count followed by its data.
  const std::uint64_t o_pts = 0, o_con = o_pts + 8 + 24 * np, o_off = o_con + 8 + 4 * isz * nt,
                      o_typ = o_off + 8 + isz * nt, o_mat = o_typ + 8 + nt, o_q = o_mat + 8 + 4 * nt;
  std::string h;
  h += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
  h += internal::host_is_little_endian() ? "LittleEndian" : "BigEndian";
  h += "\" header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"";
  internal::put_uint(h, np);
  h += "\" NumberOfCells=\"";
  internal::put_uint(h, nt);
  auto array = [&](const char* type, const char* name, int components, std::uint64_t offset) {
    h += "<DataArray type=\"";
    h += type;
    h += "\"";
    if(name) { h += " Name=\""; h += name; h += "\""; }
    if(components > 1) { h += " NumberOfComponents=\""; internal::put_uint(h, std::uint64_t(components)); h += "\""; }
    h += " format=\"appended\" offset=\"";
    internal::put_uint(h, offset);
    h += "\"/>\n";
  };
  h += "\">\n<Points>\n";
  array("Float64", nullptr, 3, o_pts);
  h += "</Points>\n<Cells>\n";
  array(itype, "connectivity", 1, o_con);
  array(itype, "offsets", 1, o_off);
  array("UInt8", "types", 1, o_typ);
  h += "</Cells>\n<CellData Scalars=\"material\">\n";
  array("UInt32", "material", 1, o_mat);
  array("Float64", "joe_liu", 1, o_q);
  h += "</CellData>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  os.write(h.data(), std::streamsize(h.size()));

  const auto& P = mesh.points;
  internal::put_vtk_block_streamed<double>(os, P.size(), 3, [&P](std::size_t b, std::size_t e, double* out) {
    for(std::size_t i = b; i < e; ++i) { *out++ = P[i].x(); *out++ = P[i].y(); *out++ = P[i].z(); }
  });
  if(wide) {
    internal::write_vtu_cells<std::int64_t>(os, mesh, false);
    internal::write_vtu_cells<std::int64_t>(os, mesh, true);
  } else {
    internal::write_vtu_cells<std::int32_t>(os, mesh, false);
    internal::write_vtu_cells<std::int32_t>(os, mesh, true);
  }
  internal::put_vtk_block_streamed<std::uint8_t>(os, nt, 1, [](std::size_t b, std::size_t e, std::uint8_t* out) {
    std::fill(out, out + (e - b), std::uint8_t(10)); // VTK_TETRA
  });
  internal::put_vtk_block(os, mesh.tetrahedron_materials);
  const auto& T = mesh.tetrahedra;
  internal::put_vtk_block_streamed<double>(os, nt, 1, [&P, &T](std::size_t b, std::size_t e, double* out) {
    for(std::size_t i = b; i < e; ++i)
      *out++ = tetrahedron_joe_liu(P[T[i][0]], P[T[i][1]], P[T[i][2]], P[T[i][3]]);
  });
  const char tail[] = "\n</AppendedData>\n</VTKFile>\n";
  os.write(tail, std::streamsize(sizeof tail - 1));
}

namespace internal {
// Vertices used by the interface triangles, renumbered in increasing order.
inline std::vector<std::uint32_t> surface_vertices(const Tetrahedral_mesh_3& mesh, std::vector<std::uint32_t>& index)
{
  index.assign(mesh.points.size(), 0xffffffffu);
  std::vector<char> used(mesh.points.size(), 0);
  for(const auto& t : mesh.interface_triangles)
    for(auto v : t) used[v] = 1;
  std::vector<std::uint32_t> verts;
  for(std::size_t v = 0; v < used.size(); ++v)
    if(used[v]) { index[v] = std::uint32_t(verts.size()); verts.push_back(std::uint32_t(v)); }
  return verts;
}
} // namespace internal

/// The interface triangles as OFF. The label pair of face i is on comment line i of the trailing
/// block `# face_labels` / `# A B`, which OFF readers ignore.
inline void write_interface_off(std::ostream& os, const Tetrahedral_mesh_3& mesh)
{
  std::vector<std::uint32_t> index;
  const auto verts = internal::surface_vertices(mesh, index);
  internal::Writer w(os);
  w.t("OFF\n").u(verts.size()).c(' ').u(mesh.interface_triangles.size()).t(" 0\n");
  for(auto v : verts) w.d(mesh.points[v].x()).c(' ').d(mesh.points[v].y()).c(' ').d(mesh.points[v].z()).c('\n');
  for(const auto& t : mesh.interface_triangles) w.t("3 ").u(index[t[0]]).c(' ').u(index[t[1]]).c(' ').u(index[t[2]]).c('\n');
  w.t("# face_labels\n");
  for(const auto& m : mesh.triangle_materials) w.t("# ").u(m[0]).c(' ').u(m[1]).c('\n');
}

/// The interface triangles as ASCII PLY with face properties label_a < label_b.
inline void write_interface_ply(std::ostream& os, const Tetrahedral_mesh_3& mesh)
{
  std::vector<std::uint32_t> index;
  const auto verts = internal::surface_vertices(mesh, index);
  internal::Writer w(os);
  w.t("ply\nformat ascii 1.0\ncomment interface triangles, normal from label_a to label_b\nelement vertex ")
   .u(verts.size()).t("\nproperty double x\nproperty double y\nproperty double z\nelement face ")
   .u(mesh.interface_triangles.size())
   .t("\nproperty list uchar uint vertex_indices\nproperty uint label_a\nproperty uint label_b\nend_header\n");
  for(auto v : verts) w.d(mesh.points[v].x()).c(' ').d(mesh.points[v].y()).c(' ').d(mesh.points[v].z()).c('\n');
  for(std::size_t i = 0; i < mesh.interface_triangles.size(); ++i) {
    const auto& t = mesh.interface_triangles[i];
    w.t("3 ").u(index[t[0]]).c(' ').u(index[t[1]]).c(' ').u(index[t[2]]).c(' ')
     .u(mesh.triangle_materials[i][0]).c(' ').u(mesh.triangle_materials[i][1]).c('\n');
  }
}

/// Options of `write_tetrahedral_mesh_3()`.
struct Mesh_write_options
{
  /// Gmsh .msh files in binary (smaller, faster to load) rather than ASCII.
  bool msh_binary = true;
  /// Written as a `# generator` comment line into .mesh files (see `write_medit()`).
  std::string generator;
};

/// Whether `write_tetrahedral_mesh_3()` writes a tetrahedral mesh (not just its surface) to a file
/// of this name: .mesh, .vtu, .msh, .inp, and .xdmf when HDF5 support was compiled in.
inline bool is_tetrahedral_mesh_output(const std::string& path)
{
  using internal::ends_with_nocase;
  return ends_with_nocase(path, ".mesh") || ends_with_nocase(path, ".vtu") || ends_with_nocase(path, ".msh")
         || ends_with_nocase(path, ".inp")
#ifdef LDC_HAS_HDF5
         || ends_with_nocase(path, ".xdmf")
#endif
    ;
}

/// Writes the tetrahedral mesh (.mesh medit, .vtu VTK, .msh Gmsh 4.1, .inp Abaqus) or the
/// interface surface (.off or .ply) by extension. Throws std::invalid_argument for another
/// extension (and for .xdmf, which is two files: use the overload taking a path),
/// std::runtime_error on I/O error.
inline void write_tetrahedral_mesh_3(std::ostream& os, const std::string& path_for_format, const Tetrahedral_mesh_3& mesh,
                                     const Mesh_write_options& options = Mesh_write_options())
{
  if(internal::ends_with_nocase(path_for_format, ".mesh")) write_medit(os, mesh, options.generator);
  else if(internal::ends_with_nocase(path_for_format, ".vtu")) write_vtu(os, mesh);
  else if(internal::ends_with_nocase(path_for_format, ".msh")) internal::write_gmsh_3(os, mesh, options.msh_binary);
  else if(internal::ends_with_nocase(path_for_format, ".inp")) internal::write_abaqus_3(os, mesh);
  else if(internal::ends_with_nocase(path_for_format, ".off")) write_interface_off(os, mesh);
  else if(internal::ends_with_nocase(path_for_format, ".ply")) write_interface_ply(os, mesh);
  else if(internal::ends_with_nocase(path_for_format, ".xdmf"))
    throw std::invalid_argument("'" + path_for_format + "': XDMF is written with its HDF5 file, to a path, not to a stream");
  else throw std::invalid_argument("unknown mesh format of '" + path_for_format
                                   + "' (use .mesh, .vtu, .msh, .inp, .xdmf, .off or .ply)");
}

/// Writes through a temporary file renamed into place, so a failed write leaves nothing behind.
/// `.xdmf` also writes the HDF5 file of the same stem (`out.xdmf` and `out.h5`), both atomically.
inline void write_tetrahedral_mesh_3(const std::string& path, const Tetrahedral_mesh_3& mesh,
                                     const Mesh_write_options& options = Mesh_write_options())
{
  if(internal::ends_with_nocase(path, ".xdmf")) {
    internal::write_xdmf_3(path, mesh);
    return;
  }
  internal::write_atomically(path, [&](std::ostream& out) { write_tetrahedral_mesh_3(out, path, mesh, options); });
}

} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
