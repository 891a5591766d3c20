// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Abaqus input file (.inp): the mesh part only (nodes, C3D4 elements, sets and surfaces); the
// user adds materials, sections and steps, referring to the sets by name.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_ABAQUS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_ABAQUS_3_H

#include <CGAL/Labeled_dual_contouring/IO/internal/mesh_groups_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

class Inp_out
{
public:
  explicit Inp_out(std::ostream& os) : os_(os) { s_.reserve(1 << 20); }
  ~Inp_out() { flush(); }
  template <class T>
  Inp_out& n(T x)
  {
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    s_.append(buf, std::size_t(r.ptr - buf));
    return maybe();
  }
  Inp_out& t(const std::string& x) { s_ += x; return maybe(); }
  /// A real with a decimal point or exponent always, as fixed-format readers of Abaqus decks expect.
  Inp_out& r(double x)
  {
    char buf[40];
    const auto e = std::to_chars(buf, buf + sizeof buf, x);
    s_.append(buf, std::size_t(e.ptr - buf));
    if(std::find_if(buf, e.ptr, [](char c) { return c == '.' || c == 'e'; }) == e.ptr) s_.push_back('.');
    return maybe();
  }
  void flush() { os_.write(s_.data(), std::streamsize(s_.size())); s_.clear(); }

  /// A list of ids, at most 16 a line (the Abaqus limit for set data lines).
  void ids(const std::vector<std::uint64_t>& v)
  {
    for(std::size_t i = 0; i < v.size(); ++i) {
      n(v[i]);
      t(i + 1 == v.size() || i % 16 == 15 ? "\n" : ", ");
    }
  }

private:
  Inp_out& maybe() { if(s_.size() > (1u << 20)) flush(); return *this; }
  std::ostream& os_;
  std::string s_;
};

/// Node id = point index + 1, element id = tetrahedron index + 1 (node order as in the mesh,
/// positive volume, as C3D4 wants). ELSET material_<id> per material; for each interface pair and
/// box face an element-face SURFACE named as in `mesh_groups_3()`, on the tetrahedra of the pair's
/// first material (whose outward face normal points to the second); NSET box_<face> per box face.
inline void write_abaqus_3(std::ostream& os, const Tetrahedral_mesh_3& mesh)
{
  const Mesh_groups_3 g = mesh_groups_3(mesh);
  const auto faces = triangle_tetrahedron_faces(mesh);
  // Abaqus C3D4 faces: S1 = (1 2 3), S2 = (1 4 2), S3 = (2 4 3), S4 = (3 4 1), named here by the
  // local index of the vertex they leave out.
  static const char* const face_of_opposite[4] = {"S3", "S4", "S2", "S1"};

  Inp_out w(os);
  w.t("*HEADING\nLabeled_dual_contouring tetrahedral mesh: ").n(mesh.points.size()).t(" nodes, ")
   .n(mesh.tetrahedra.size()).t(" C3D4 elements, ").n(g.materials.size()).t(" materials\n");
  w.t("*NODE\n");
  for(std::size_t v = 0; v < mesh.points.size(); ++v)
    w.n(v + 1).t(", ").r(mesh.points[v].x()).t(", ").r(mesh.points[v].y()).t(", ").r(mesh.points[v].z()).t("\n");
  w.t("*ELEMENT, TYPE=C3D4, ELSET=all_tetrahedra\n");
  for(std::size_t i = 0; i < mesh.tetrahedra.size(); ++i) {
    const auto& t = mesh.tetrahedra[i];
    w.n(i + 1).t(", ").n(std::uint64_t(t[0]) + 1).t(", ").n(std::uint64_t(t[1]) + 1).t(", ")
     .n(std::uint64_t(t[2]) + 1).t(", ").n(std::uint64_t(t[3]) + 1).t("\n");
  }
  std::vector<std::uint64_t> ids;
  for(std::size_t m = 0; m < g.materials.size(); ++m) {
    w.t("*ELSET, ELSET=" + material_group_name(g.materials[m]) + "\n");
    ids.clear();
    for(std::size_t t : g.material_tets[m]) ids.push_back(t + 1);
    w.ids(ids);
  }
  for(const Surface_group& s : g.surfaces) {
    w.t("*SURFACE, NAME=" + s.name + ", TYPE=ELEMENT\n");
    for(std::size_t i : s.triangles) {
      const auto& f = faces[i];
      if(f[0] == std::size_t(-1)) continue;  // no tetrahedron of its first material: a mesh made by hand
      w.n(f[0] + 1).t(", ").t(face_of_opposite[f[1]]).t("\n");
    }
  }
  for(const Surface_group& s : g.surfaces) {
    if(s.name.compare(0, 3, "box") != 0) continue;
    ids.clear();
    for(std::size_t i : s.triangles)
      for(auto v : mesh.interface_triangles[i]) ids.push_back(std::uint64_t(v) + 1);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    w.t("*NSET, NSET=" + s.name + "\n");
    w.ids(ids);
  }
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
