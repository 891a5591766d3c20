// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The named groups that solver formats (Gmsh, Abaqus) carry: one per material, one per interface
// pair, one per box face. Every writer names them the same way, so a boundary condition written
// for one format finds its group in the others.
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_MESH_GROUPS_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_INTERNAL_MESH_GROUPS_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

struct Surface_group
{
  std::string name;                     // "interface_A_B" or "box_xmin", ...
  std::vector<std::size_t> triangles;   // indices into mesh.interface_triangles, increasing
};

struct Mesh_groups_3
{
  std::vector<std::uint32_t> materials;               // distinct tetrahedron materials, increasing
  std::vector<std::uint32_t> tetrahedron_group;       // per tet: index into materials
  std::vector<std::vector<std::size_t>> material_tets;  // per material: its tets, increasing
  std::vector<Surface_group> surfaces;  // interfaces by increasing pair, then the non-empty box faces
};

inline std::string material_group_name(std::uint32_t m) { return "material_" + std::to_string(m); }

/// Box triangles go to the face of the bounding box whose plane holds their three vertices: the
/// mesher puts box vertices exactly on the box planes. A triangle on none (only in meshes made by
/// hand) goes to the group "box".
inline Mesh_groups_3 mesh_groups_3(const Tetrahedral_mesh_3& mesh)
{
  Mesh_groups_3 g;
  g.materials.assign(mesh.tetrahedron_materials.begin(), mesh.tetrahedron_materials.end());
  std::sort(g.materials.begin(), g.materials.end());
  g.materials.erase(std::unique(g.materials.begin(), g.materials.end()), g.materials.end());
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  for(std::size_t i = 0; i < g.materials.size(); ++i) index[g.materials[i]] = std::uint32_t(i);
  g.tetrahedron_group.resize(mesh.tetrahedra.size());
  g.material_tets.resize(g.materials.size());
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    g.tetrahedron_group[t] = index[mesh.tetrahedron_materials[t]];
    g.material_tets[g.tetrahedron_group[t]].push_back(t);
  }

  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for(std::size_t v = 0; v < mesh.points.size(); ++v)
    for(int d = 0; d < 3; ++d) {
      const double x = mesh.points[v][d];
      if(v == 0 || x < lo[d]) lo[d] = x;
      if(v == 0 || x > hi[d]) hi[d] = x;
    }
  static const char* const face_names[7] = {"box_xmin", "box_xmax", "box_ymin", "box_ymax", "box_zmin", "box_zmax", "box"};
  std::map<std::array<std::uint32_t, 2>, std::vector<std::size_t>> pairs;
  std::array<std::vector<std::size_t>, 7> faces;
  for(std::size_t i = 0; i < mesh.interface_triangles.size(); ++i) {
    const auto& ab = mesh.triangle_materials[i];
    if(ab[1] != outside_label) {
      pairs[ab].push_back(i);
      continue;
    }
    const auto& t = mesh.interface_triangles[i];
    int face = 6;
    for(int d = 0; d < 3 && face == 6; ++d) {
      const double x0 = mesh.points[t[0]][d], x1 = mesh.points[t[1]][d], x2 = mesh.points[t[2]][d];
      if(x0 == x1 && x1 == x2) {
        if(x0 == lo[d]) face = 2 * d;
        else if(x0 == hi[d]) face = 2 * d + 1;
      }
    }
    faces[face].push_back(i);
  }
  for(auto& kv : pairs)
    g.surfaces.push_back({"interface_" + std::to_string(kv.first[0]) + "_" + std::to_string(kv.first[1]), std::move(kv.second)});
  for(int f = 0; f < 7; ++f)
    if(!faces[f].empty()) g.surfaces.push_back({face_names[f], std::move(faces[f])});
  return g;
}

/// For each interface triangle, the tetrahedron of its first material that has it as a face and
/// the local index of the opposite vertex (so the face is "the one without vertex k"); the triangle
/// normal points from the first material to the second, out of that tetrahedron.
inline std::vector<std::array<std::size_t, 2>> triangle_tetrahedron_faces(const Tetrahedral_mesh_3& mesh)
{
  auto key = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::array<std::uint32_t, 3> k{a, b, c};
    std::sort(k.begin(), k.end());
    return k;
  };
  struct Hash
  {
    std::size_t operator()(const std::array<std::uint32_t, 3>& k) const
    {
      std::uint64_t h = k[0];
      h = h * 0x9E3779B97F4A7C15ull ^ k[1];
      h = h * 0x9E3779B97F4A7C15ull ^ k[2];
      return std::size_t(h ^ (h >> 29));
    }
  };
  std::unordered_map<std::array<std::uint32_t, 3>, std::size_t, Hash> triangle_of;
  triangle_of.reserve(mesh.interface_triangles.size());
  for(std::size_t i = 0; i < mesh.interface_triangles.size(); ++i) {
    const auto& t = mesh.interface_triangles[i];
    triangle_of.emplace(key(t[0], t[1], t[2]), i);
  }
  const std::size_t none = std::size_t(-1);
  std::vector<std::array<std::size_t, 2>> result(mesh.interface_triangles.size(), {none, 0});
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& v = mesh.tetrahedra[t];
    for(std::size_t k = 0; k < 4; ++k) {
      const auto it = triangle_of.find(key(v[(k + 1) % 4], v[(k + 2) % 4], v[(k + 3) % 4]));
      if(it != triangle_of.end() && mesh.triangle_materials[it->second][0] == mesh.tetrahedron_materials[t])
        result[it->second] = {t, k};
    }
  }
  return result;
}

} // namespace internal
} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
