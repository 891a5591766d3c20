// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_TRIANGLE_MESH_2_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_TRIANGLE_MESH_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Triangle_mesh_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {

/// The distinct (material, material) pairs of the interface segments, sorted; the medit edge
/// reference of a segment is 1 + its pair's position here.
inline std::vector<std::array<std::uint32_t, 2>> interface_pairs_2(const Triangle_mesh_2& mesh)
{
  std::vector<std::array<std::uint32_t, 2>> pairs = mesh.segment_materials;
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

inline std::uint32_t interface_pair_id_2(const std::vector<std::array<std::uint32_t, 2>>& pairs,
                                         const std::array<std::uint32_t, 2>& p)
{
  return std::uint32_t(std::lower_bound(pairs.begin(), pairs.end(), p) - pairs.begin()) + 1;
}

/// Medit .mesh, `Dimension 2`: triangles with reference = material, edges (the interface segments)
/// with reference = the id of their (material, material) pair, listed in a comment ("outside" is
/// the image rectangle). Coordinates are written with 17 significant digits (exact round trip).
inline void write_medit_2(std::ostream& out, const Triangle_mesh_2& mesh)
{
  const auto pairs = interface_pairs_2(mesh);
  out << "MeshVersionFormatted 2\nDimension 2\n";
  out << "# edge references: id = materials\n";
  for(std::size_t k = 0; k < pairs.size(); ++k) {
    out << "#   " << k + 1 << " = " << pairs[k][0] << " ";
    if(pairs[k][1] == outside_label) out << "outside"; else out << pairs[k][1];
    out << "\n";
  }
  out << std::setprecision(17);
  out << "Vertices\n" << mesh.points.size() << "\n";
  for(const auto& p : mesh.points) out << p.x() << " " << p.y() << " 0\n";
  out << "Triangles\n" << mesh.triangles.size() << "\n";
  for(std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& v = mesh.triangles[t];
    out << v[0] + 1 << " " << v[1] + 1 << " " << v[2] + 1 << " " << mesh.triangle_materials[t] << "\n";
  }
  out << "Edges\n" << mesh.interface_segments.size() << "\n";
  for(std::size_t s = 0; s < mesh.interface_segments.size(); ++s) {
    const auto& v = mesh.interface_segments[s];
    out << v[0] + 1 << " " << v[1] + 1 << " " << interface_pair_id_2(pairs, mesh.segment_materials[s]) << "\n";
  }
  out << "End\n";
}

/// VTK XML unstructured grid (ASCII): the triangles, with the material as cell data.
inline void write_vtu_2(std::ostream& out, const Triangle_mesh_2& mesh)
{
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << mesh.points.size()
      << "\" NumberOfCells=\"" << mesh.triangles.size() << "\">\n";
  out << std::setprecision(17);
  out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for(const auto& p : mesh.points) out << p.x() << " " << p.y() << " 0\n";
  out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for(const auto& t : mesh.triangles) out << t[0] << " " << t[1] << " " << t[2] << "\n";
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for(std::size_t t = 0; t < mesh.triangles.size(); ++t) out << 3 * (t + 1) << "\n";
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for(std::size_t t = 0; t < mesh.triangles.size(); ++t) out << "5\n";
  out << "</DataArray>\n</Cells>\n<CellData Scalars=\"material\">\n"
         "<DataArray type=\"UInt32\" Name=\"material\" format=\"ascii\">\n";
  for(std::uint32_t m : mesh.triangle_materials) out << m << "\n";
  out << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

struct Svg_options_2
{
  double width = 900;              ///< picture width in pixels; the height keeps the aspect
  bool draw_triangle_edges = true; ///< thin lines of the triangulation
  bool flip_y = true;              ///< image row 0 at the top, as image viewers show it
};

/// SVG picture: triangles filled with a colour per material, the triangulation in thin lines,
/// the interface segments in black (those on the image rectangle in grey).
inline void write_svg_2(std::ostream& out, const Triangle_mesh_2& mesh, const Svg_options_2& opt = Svg_options_2())
{
  double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  double hi[2] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
  for(const auto& p : mesh.points) {
    lo[0] = std::min(lo[0], p.x()); hi[0] = std::max(hi[0], p.x());
    lo[1] = std::min(lo[1], p.y()); hi[1] = std::max(hi[1], p.y());
  }
  if(mesh.points.empty()) { lo[0] = lo[1] = 0; hi[0] = hi[1] = 1; }
  const double ex = std::max(hi[0] - lo[0], 1e-300), ey = std::max(hi[1] - lo[1], 1e-300);
  const double pad = 4, scale = (opt.width - 2 * pad) / ex;
  const double height = ey * scale + 2 * pad;
  auto X = [&](double x) { return pad + (x - lo[0]) * scale; };
  auto Y = [&](double y) { return opt.flip_y ? pad + (y - lo[1]) * scale : height - pad - (y - lo[1]) * scale; };
  // Golden-angle hues: neighbouring labels get far-apart colours.
  auto colour = [](std::uint32_t m) {
    const double h = std::fmod(double(m) * 137.50776405, 360.0);
    const double s = 0.55 + 0.25 * double((m / 7) % 2), l = 0.55 + 0.15 * double((m / 3) % 2) - 0.1 * double(m % 2);
    const double c = (1 - std::abs(2 * l - 1)) * s, x = c * (1 - std::abs(std::fmod(h / 60, 2) - 1)), mm = l - c / 2;
    double r = 0, g = 0, b = 0;
    if(h < 60) { r = c; g = x; } else if(h < 120) { r = x; g = c; } else if(h < 180) { g = c; b = x; }
    else if(h < 240) { g = x; b = c; } else if(h < 300) { r = x; b = c; } else { r = c; b = x; }
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int((r + mm) * 255 + 0.5), int((g + mm) * 255 + 0.5), int((b + mm) * 255 + 0.5));
    return std::string(buf);
  };
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << opt.width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << opt.width << " " << height << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << std::fixed << std::setprecision(2);
  const double lw = std::max(0.15, std::min(0.6, 0.02 * scale));
  out << "<g stroke-width=\"" << lw << "\" stroke-linejoin=\"round\">\n";
  for(std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& v = mesh.triangles[t];
    const std::string c = colour(mesh.triangle_materials[t]);
    out << "<polygon points=\"";
    for(int k = 0; k < 3; ++k) out << X(mesh.points[v[k]].x()) << "," << Y(mesh.points[v[k]].y()) << (k < 2 ? " " : "");
    out << "\" fill=\"" << c << "\" stroke=\"" << (opt.draw_triangle_edges ? std::string("#ffffff") : c)
        << "\"" << (opt.draw_triangle_edges ? " stroke-opacity=\"0.45\"" : "") << "/>\n";
  }
  out << "</g>\n<g stroke-linecap=\"round\" fill=\"none\">\n";
  const double iw = std::max(0.8, std::min(2.5, 0.12 * scale));
  for(std::size_t s = 0; s < mesh.interface_segments.size(); ++s) {
    const auto& v = mesh.interface_segments[s];
    const bool border = mesh.segment_materials[s][1] == outside_label;
    out << "<line x1=\"" << X(mesh.points[v[0]].x()) << "\" y1=\"" << Y(mesh.points[v[0]].y()) << "\" x2=\""
        << X(mesh.points[v[1]].x()) << "\" y2=\"" << Y(mesh.points[v[1]].y()) << "\" stroke=\""
        << (border ? "#555555" : "#000000") << "\" stroke-width=\"" << iw << "\"/>\n";
  }
  out << "</g>\n</svg>\n";
}

} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
