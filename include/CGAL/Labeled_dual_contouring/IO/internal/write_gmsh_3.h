// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Gmsh MSH 4.1, ASCII or binary. One volume entity per material and one surface entity per
// interface pair or box face, each carrying one physical group of the same name, since solvers
// that read Gmsh files (FEniCS, MOOSE, Elmer, GetDP, ...) select regions by physical group.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_GMSH_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_WRITE_GMSH_3_H

#include <CGAL/Labeled_dual_contouring/IO/internal/mesh_groups_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

// Numbers in the section bodies: text separated by spaces, or the native binary of the type
// (MSH 4.1 binary is in the writer's byte order, which the header's integer 1 declares).
class Msh_out
{
public:
  Msh_out(std::ostream& os, bool binary) : os_(os), binary_(binary) { s_.reserve(1 << 20); }
  ~Msh_out() { flush(); }
  Msh_out& i(int x) { return binary_ ? raw(x) : num(x); }
  Msh_out& z(std::uint64_t x) { return binary_ ? raw(x) : num(x); }
  Msh_out& d(double x) { return binary_ ? raw(x) : num(x); }
  Msh_out& eol() { if(!binary_) s_.push_back('\n'); line_start_ = true; return maybe(); }
  Msh_out& text(const std::string& t) { s_ += t; return maybe(); }
  void flush() { os_.write(s_.data(), std::streamsize(s_.size())); s_.clear(); }

private:
  template <class T>
  Msh_out& raw(T x) { s_.append(reinterpret_cast<const char*>(&x), sizeof x); return maybe(); }
  template <class T>
  Msh_out& num(T x)
  {
    if(!line_start_) s_.push_back(' ');
    line_start_ = false;
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    s_.append(buf, std::size_t(r.ptr - buf));
    return maybe();
  }
  Msh_out& maybe() { if(s_.size() > (1u << 20)) flush(); return *this; }
  std::ostream& os_;
  bool binary_;
  bool line_start_ = true;
  std::string s_;
};

/// Physical tags: volumes 1..M in increasing material order, surfaces 1..S in the order of
/// `mesh_groups_3()` (interfaces by pair, then box faces); the names say which is which. Entity
/// tags equal the physical tags. Node tag = point index + 1; element tags: tetrahedron i is i + 1,
/// interface triangle j is #tetrahedra + j + 1. Each node is stored in the block of the first
/// material whose tetrahedron uses it.
inline void write_gmsh_3(std::ostream& os, const Tetrahedral_mesh_3& mesh, bool binary)
{
  if(mesh.tetrahedra.size() + mesh.interface_triangles.size() > std::size_t(0x7fffffff)
     || mesh.points.size() > std::size_t(0x7fffffff))
    throw std::runtime_error("mesh too large for Gmsh's 32-bit entity counts");
  const Mesh_groups_3 g = mesh_groups_3(mesh);
  const int nv = int(g.materials.size()), ns = int(g.surfaces.size());

  os << "$MeshFormat\n4.1 " << (binary ? 1 : 0) << " 8\n";
  if(binary) {
    const int one = 1;
    os.write(reinterpret_cast<const char*>(&one), sizeof one);
    os << "\n";
  }
  os << "$EndMeshFormat\n$PhysicalNames\n" << (nv + ns) << "\n";
  for(int m = 0; m < nv; ++m) os << "3 " << (m + 1) << " \"" << material_group_name(g.materials[std::size_t(m)]) << "\"\n";
  for(int s = 0; s < ns; ++s) os << "2 " << (s + 1) << " \"" << g.surfaces[std::size_t(s)].name << "\"\n";
  os << "$EndPhysicalNames\n";

  // Bounding boxes of the entities, which Gmsh requires in the Entities section.
  auto bbox = [&](auto&& each_vertex) {
    std::array<double, 6> b{0, 0, 0, 0, 0, 0};
    bool first = true;
    each_vertex([&](std::uint32_t v) {
      for(int d = 0; d < 3; ++d) {
        const double x = mesh.points[v][d];
        if(first || x < b[std::size_t(d)]) b[std::size_t(d)] = x;
        if(first || x > b[std::size_t(d) + 3]) b[std::size_t(d) + 3] = x;
      }
      first = false;
    });
    return b;
  };

  os << "$Entities\n";
  {
    Msh_out w(os, binary);
    w.z(0).z(0).z(std::uint64_t(ns)).z(std::uint64_t(nv)).eol();
    for(int s = 0; s < ns; ++s) {
      const auto b = bbox([&](auto&& f) {
        for(std::size_t i : g.surfaces[std::size_t(s)].triangles)
          for(auto v : mesh.interface_triangles[i]) f(v);
      });
      w.i(s + 1);
      for(double x : b) w.d(x);
      w.z(1).i(s + 1).z(0).eol();
    }
    for(int m = 0; m < nv; ++m) {
      const auto b = bbox([&](auto&& f) {
        for(std::size_t t : g.material_tets[std::size_t(m)])
          for(auto v : mesh.tetrahedra[t]) f(v);
      });
      w.i(m + 1);
      for(double x : b) w.d(x);
      w.z(1).i(m + 1).z(0).eol();
    }
  }
  os << (binary ? "\n" : "") << "$EndEntities\n";

  // Nodes, by owning volume.
  std::vector<int> owner(mesh.points.size(), -1);
  for(int m = 0; m < nv; ++m)
    for(std::size_t t : g.material_tets[std::size_t(m)])
      for(auto v : mesh.tetrahedra[t])
        if(owner[v] < 0) owner[v] = m;
  for(int& o : owner)
    if(o < 0) o = 0;  // a point no tetrahedron uses: kept, so that the node tags stay point index + 1
  std::vector<std::vector<std::uint32_t>> block(std::size_t(std::max(nv, 1)));
  for(std::size_t v = 0; v < mesh.points.size(); ++v) block[std::size_t(owner[v])].push_back(std::uint32_t(v));
  std::size_t nonempty = 0;
  for(const auto& b : block) nonempty += !b.empty();

  os << "$Nodes\n";
  {
    Msh_out w(os, binary);
    const std::uint64_t np = mesh.points.size();
    w.z(nonempty).z(np).z(np ? 1 : 0).z(np).eol();
    for(std::size_t m = 0; m < block.size(); ++m) {
      if(block[m].empty()) continue;
      w.i(3).i(int(m) + 1).i(0).z(block[m].size()).eol();
      for(auto v : block[m]) w.z(std::uint64_t(v) + 1).eol();
      for(auto v : block[m]) w.d(mesh.points[v].x()).d(mesh.points[v].y()).d(mesh.points[v].z()).eol();
    }
  }
  os << (binary ? "\n" : "") << "$EndNodes\n";

  os << "$Elements\n";
  {
    Msh_out w(os, binary);
    const std::uint64_t nt = mesh.tetrahedra.size(), ntri = mesh.interface_triangles.size();
    w.z(std::uint64_t(ns + nv)).z(nt + ntri).z(nt + ntri ? 1 : 0).z(nt + ntri).eol();
    for(int s = 0; s < ns; ++s) {
      const auto& tris = g.surfaces[std::size_t(s)].triangles;
      w.i(2).i(s + 1).i(2).z(tris.size()).eol();  // element type 2: 3-node triangle
      for(std::size_t i : tris) {
        const auto& t = mesh.interface_triangles[i];
        w.z(nt + i + 1).z(std::uint64_t(t[0]) + 1).z(std::uint64_t(t[1]) + 1).z(std::uint64_t(t[2]) + 1).eol();
      }
    }
    for(int m = 0; m < nv; ++m) {
      const auto& tets = g.material_tets[std::size_t(m)];
      w.i(3).i(m + 1).i(4).z(tets.size()).eol();  // element type 4: 4-node tetrahedron
      for(std::size_t i : tets) {
        const auto& t = mesh.tetrahedra[i];
        w.z(i + 1);
        for(auto v : t) w.z(std::uint64_t(v) + 1);
        w.eol();
      }
    }
  }
  os << (binary ? "\n" : "") << "$EndElements\n";
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
