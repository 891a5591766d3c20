// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_HTML_REPORT_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_WRITE_HTML_REPORT_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {
namespace internal {

inline std::string html_escape_3(const std::string& s)
{
  std::string r;
  for(char c : s) {
    if(c == '<') r += "&lt;";
    else if(c == '>') r += "&gt;";
    else if(c == '&') r += "&amp;";
    else if(c == '"') r += "&quot;";
    else r += c;
  }
  return r;
}

// The same colour for a label in the image and in the mesh; neighbours in id far apart in hue.
inline std::string label_colour_3(std::uint32_t label)
{
  if(label == 0) return "#d0d0d0";
  const double h = std::fmod(double(label) * 0.618033988749895, 1.0) * 360.0;
  const double l = 45 + 15 * double((label / 7) % 3) / 2.0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "hsl(%.0f,70%%,%.0f%%)", h, l);
  return buf;
}

inline std::string px_3(double x)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}

// One mid-plane: axis `a` fixed at voxel index `index`; (u, v) the other two axes in the picture.
struct Slice_view_3
{
  int a, u, v;
  std::size_t index;
  double scale;            // pixels per unit length
  double u0, v1;           // box corner shown at the top left: u minimum, v maximum
  double width, height;    // pixels
  double x(double pu) const { return (pu - u0) * scale; }
  double y(double pv) const { return (v1 - pv) * scale; }
};

template <class Oracle>
Slice_view_3 slice_view_3(const Oracle& image, int a, double size)
{
  const int u = a == 0 ? 1 : 0, v = a == 2 ? 1 : 2;
  const auto& d = image.dimensions();
  const auto& sp = image.spacing();
  const auto& o = image.origin();
  Slice_view_3 s;
  s.a = a; s.u = u; s.v = v;
  s.index = std::size_t(d[a]) / 2;
  const double lu = double(d[u]) * sp[u], lv = double(d[v]) * sp[v];
  s.scale = size / std::max(lu, lv);
  s.u0 = o[u] - 0.5 * sp[u];
  s.v1 = o[v] + (double(d[v]) - 0.5) * sp[v];
  s.width = lu * s.scale;
  s.height = lv * s.scale;
  return s;
}

// Voxels of the slice, one path per label, rows merged into runs.
template <class Oracle>
void write_image_slice_3(std::ostream& out, const Oracle& image, const Slice_view_3& s)
{
  const auto& d = image.dimensions();
  const auto& sp = image.spacing();
  const auto& o = image.origin();
  std::map<std::uint32_t, std::string> paths;
  std::size_t idx[3];
  idx[s.a] = s.index;
  for(std::size_t j = 0; j < std::size_t(d[s.v]); ++j) {
    std::size_t i = 0;
    while(i < std::size_t(d[s.u])) {
      idx[s.u] = i; idx[s.v] = j;
      const std::uint32_t l = std::uint32_t(image.label(idx[0], idx[1], idx[2]));
      std::size_t e = i + 1;
      for(; e < std::size_t(d[s.u]); ++e) {
        idx[s.u] = e;
        if(std::uint32_t(image.label(idx[0], idx[1], idx[2])) != l) break;
      }
      const double x0 = s.x(o[s.u] + (double(i) - 0.5) * sp[s.u]), x1 = s.x(o[s.u] + (double(e) - 0.5) * sp[s.u]);
      const double y0 = s.y(o[s.v] + (double(j) + 0.5) * sp[s.v]), y1 = s.y(o[s.v] + (double(j) - 0.5) * sp[s.v]);
      paths[l] += "M" + px_3(x0) + " " + px_3(y0) + "H" + px_3(x1) + "V" + px_3(y1) + "H" + px_3(x0) + "Z";
      i = e;
    }
  }
  for(const auto& p : paths)
    out << "<path fill=\"" << label_colour_3(p.first) << "\" stroke=\"" << label_colour_3(p.first)
        << "\" stroke-width=\"0.3\" d=\"" << p.second << "\"/>\n";
}

// The tetrahedra cut by the slice's plane: one polygon (triangle or quad) per tetrahedron, one path
// per material; interface triangles cut into segments, drawn over them.
inline void write_mesh_slice_3(std::ostream& out, const Tetrahedral_mesh_3& mesh, const Slice_view_3& s, double plane,
                               std::size_t* polygons, std::size_t* segments,
                               const std::function<void(double)>& progress = {})
{
  const auto& P = mesh.points;
  std::vector<double> dist(P.size());
  for(std::size_t i = 0; i < P.size(); ++i) dist[i] = P[i][s.a] - plane;
  std::map<std::uint32_t, std::string> paths;
  *polygons = 0;
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    if(progress && t % (std::size_t(1) << 20) == 0) progress(double(t) / double(mesh.tetrahedra.size()));
    const auto& T = mesh.tetrahedra[t];
    int neg = 0;
    for(int k = 0; k < 4; ++k) neg += dist[T[k]] < 0;
    if(neg == 0 || neg == 4) continue;
    std::array<double, 2> q[4];
    int n = 0;
    for(int i = 0; i < 4; ++i)
      for(int j = i + 1; j < 4; ++j) {
        const double di = dist[T[i]], dj = dist[T[j]];
        if((di < 0) == (dj < 0)) continue;
        const double f = di / (di - dj);
        const auto &a = P[T[i]], &b = P[T[j]];
        q[n++] = {s.x(a[s.u] + f * (b[s.u] - a[s.u])), s.y(a[s.v] + f * (b[s.v] - a[s.v]))};
      }
    if(n == 4) {
      // The four points are a convex quad: order them around their centre.
      const double cx = (q[0][0] + q[1][0] + q[2][0] + q[3][0]) / 4, cy = (q[0][1] + q[1][1] + q[2][1] + q[3][1]) / 4;
      std::sort(q, q + 4, [&](const std::array<double, 2>& p1, const std::array<double, 2>& p2) {
        return std::atan2(p1[1] - cy, p1[0] - cx) < std::atan2(p2[1] - cy, p2[0] - cx);
      });
    }
    std::string& d = paths[mesh.tetrahedron_materials[t]];
    d += "M" + px_3(q[0][0]) + " " + px_3(q[0][1]);
    for(int k = 1; k < n; ++k) d += "L" + px_3(q[k][0]) + " " + px_3(q[k][1]);
    d += "Z";
    ++*polygons;
  }
  for(const auto& p : paths)
    out << "<path fill=\"" << label_colour_3(p.first) << "\" stroke=\"" << label_colour_3(p.first)
        << "\" stroke-width=\"0.3\" d=\"" << p.second << "\"/>\n";
  std::string lines;
  *segments = 0;
  for(std::size_t f = 0; f < mesh.interface_triangles.size(); ++f) {
    if(mesh.triangle_materials[f][1] == outside_label) continue;
    const auto& F = mesh.interface_triangles[f];
    std::array<double, 2> q[3];
    int n = 0;
    for(int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      const double di = dist[F[i]], dj = dist[F[j]];
      if((di < 0) == (dj < 0)) continue;
      const double t = di / (di - dj);
      const auto &a = P[F[i]], &b = P[F[j]];
      q[n++] = {s.x(a[s.u] + t * (b[s.u] - a[s.u])), s.y(a[s.v] + t * (b[s.v] - a[s.v]))};
    }
    if(n != 2) continue;
    lines += "M" + px_3(q[0][0]) + " " + px_3(q[0][1]) + "L" + px_3(q[1][0]) + " " + px_3(q[1][1]);
    ++*segments;
  }
  out << "<path fill=\"none\" stroke=\"#000\" stroke-width=\"0.8\" d=\"" << lines << "\"/>\n";
}

inline void write_histogram_3(std::ostream& out, const Mesh_statistics_3::Measure& m, const std::string& title)
{
  const double W = 340, H = 150, left = 58, bottom = 22, top = 8;
  std::size_t peak = 1;
  for(std::size_t c : m.histogram) peak = std::max(peak, c);
  const std::size_t n = m.histogram.size();
  const double bw = (W - left - 8) / double(n ? n : 1);
  out << "<figure><svg width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
      << "\" role=\"img\" aria-label=\"" << html_escape_3(title) << "\">\n";
  out << "<line x1=\"" << left << "\" y1=\"" << H - bottom << "\" x2=\"" << W - 8 << "\" y2=\"" << H - bottom
      << "\" stroke=\"#444\"/>\n";
  for(std::size_t b = 0; b < n; ++b) {
    const double h = (H - bottom - top) * double(m.histogram[b]) / double(peak);
    const double lo = m.lo + (m.hi - m.lo) * double(b) / double(n), hi = m.lo + (m.hi - m.lo) * double(b + 1) / double(n);
    out << "<rect class=\"bar\" data-key=\"quality." << m.name << ".histogram." << b << "\" data-value=\"" << m.histogram[b]
        << "\" x=\"" << px_3(left + double(b) * bw + 1) << "\" y=\"" << px_3(H - bottom - h) << "\" width=\""
        << px_3(bw - 2) << "\" height=\"" << px_3(h) << "\"><title>[" << Labeled_dual_contouring::internal::fmt_double_3(lo) << ", "
        << Labeled_dual_contouring::internal::fmt_double_3(hi) << "): " << m.histogram[b] << "</title></rect>\n";
  }
  for(std::size_t b = 0; b <= n; b += (n > 5 ? 2 : 1)) {
    const double x = left + double(b) * bw;
    out << "<text x=\"" << px_3(x) << "\" y=\"" << H - 6 << "\" font-size=\"10\" text-anchor=\"middle\">"
        << Labeled_dual_contouring::internal::fmt_double_3(m.lo + (m.hi - m.lo) * double(b) / double(n)) << "</text>\n";
  }
  out << "<text x=\"" << left - 4 << "\" y=\"" << top + 8 << "\" font-size=\"10\" text-anchor=\"end\">" << peak
      << "</text>\n</svg><figcaption>" << html_escape_3(title) << ": min <span data-key=\"quality." << m.name
      << ".min\">" << Labeled_dual_contouring::internal::fmt_double_3(m.min) << "</span>, mean <span data-key=\"quality." << m.name << ".mean\">"
      << Labeled_dual_contouring::internal::fmt_double_3(m.mean) << "</span>, max <span data-key=\"quality." << m.name << ".max\">"
      << Labeled_dual_contouring::internal::fmt_double_3(m.max) << "</span></figcaption></figure>\n";
}

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Writes one self-contained HTML page (inline SVG and CSS, no script, nothing fetched) about a mesh
/// made from `image`: the three mid-plane slices of the image beside the same planes cut through
/// the tetrahedra (materials in the same colours, interfaces in black), histograms of the dihedral
/// angles, Joe-Liu parameter and edge ratio from `stats`, a table per material (tetrahedra, mesh
/// volume against voxel volume, components and Euler characteristic against the reference from
/// `validation`) and the stage timings. Every figure from `stats` carries `data-key` = its path in
/// `write_statistics_json()`'s object, so that a page can be checked against the JSON.
/// `extra_seconds`: further timed steps not in `stats` (e.g. the validation), shown with the timings.
/// `progress`, when set, hears rising fractions below 1 while the slices are cut (nearly all the
/// time: three passes over the tetrahedra), then 1 when the page is written.
template <class Oracle>
void write_html_report_3(std::ostream& out, const Oracle& image, const Tetrahedral_mesh_3& mesh,
                         const Mesh_statistics_3& stats, const Validation_report_3& validation,
                         const std::string& title,
                         const std::vector<std::pair<std::string, double>>& extra_seconds = {},
                         const std::function<void(double)>& progress = {})
{
  using Labeled_dual_contouring::internal::fmt_double_3;
  using internal::html_escape_3;
  auto cell = [](const std::string& key, const std::string& value) {
    return "<td data-key=\"" + key + "\">" + value + "</td>";
  };
  auto num = [](std::size_t v) { return std::to_string(v); };
  const auto& d = image.dimensions();
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" << html_escape_3(title)
      << "</title>\n<style>\nbody{font:14px/1.4 sans-serif;margin:1.5em;color:#222}h1{font-size:1.4em}"
         "h2{font-size:1.15em;margin-top:1.5em}table{border-collapse:collapse}td,th{border:1px solid #bbb;"
         "padding:2px 8px;text-align:right}th{background:#eee}.row{display:flex;flex-wrap:wrap;gap:18px}"
         "figure{margin:0}figcaption{font-size:12px;color:#444;max-width:380px}.bar{fill:#4a7fb5}"
         ".ok{color:#176b17;font-weight:bold}.bad{color:#b00;font-weight:bold}svg{background:#fff}\n"
         "</style></head><body>\n";
  out << "<h1>" << html_escape_3(title) << "</h1>\n<p>Mesh "
      << (validation.ok() ? "<span class=\"ok\" data-key=\"valid\">valid</span>"
                          : "<span class=\"bad\" data-key=\"valid\">INVALID</span>")
      << " (validator: " << validation.number_of_failures() << " failures).</p>\n<table>\n"
      << "<tr><th>image dimensions</th>" << cell("image_dimensions", num(stats.image_dimensions[0]) + " x " +
         num(stats.image_dimensions[1]) + " x " + num(stats.image_dimensions[2])) << "</tr>\n"
      << "<tr><th>cell size</th>" << cell("cell_size", num(stats.cell_size)) << "</tr>\n"
      << "<tr><th>vertices</th>" << cell("vertices", num(stats.vertices)) << "</tr>\n"
      << "<tr><th>tetrahedra</th>" << cell("tetrahedra", num(stats.tetrahedra)) << "</tr>\n"
      << "<tr><th>interface triangles</th>" << cell("interface_triangles", num(stats.interface_triangles)) << "</tr>\n"
      << "<tr><th>of which on the box</th>" << cell("boundary_triangles", num(stats.boundary_triangles)) << "</tr>\n"
      << "<tr><th>split (ambiguous) cells</th>" << cell("split_cells", num(stats.split_cells)) << "</tr>\n"
      << "<tr><th>minimizers reset</th>" << cell("minimizers_reset", num(stats.minimizers_reset)) << "</tr>\n"
      << "</table>\n";

  // Slices.
  out << "<h2>Mid-plane slices: image (left) and mesh cut by the same plane (right)</h2>\n";
  static const char* const axis_name[] = {"x", "y", "z"};
  for(int a = 2; a >= 0; --a) {
    const internal::Slice_view_3 s = internal::slice_view_3(image, a, 360);
    // A hair off the voxel centres, so that no grid vertex lies in the plane.
    const double plane = image.origin()[a] + (double(s.index) + 1e-3) * image.spacing()[a];
    std::ostringstream mesh_svg;
    std::size_t polygons = 0, segments = 0;
    std::function<void(double)> slice_progress;
    if(progress) slice_progress = [&progress, a](double f) { progress(0.95 * (2 - a + f) / 3); };
    internal::write_mesh_slice_3(mesh_svg, mesh, s, plane, &polygons, &segments, slice_progress);
    const std::string dims = "width=\"" + internal::px_3(s.width) + "\" height=\"" + internal::px_3(s.height) +
                             "\" viewBox=\"0 0 " + internal::px_3(s.width) + " " + internal::px_3(s.height) + "\"";
    out << "<div class=\"row\">\n<figure><svg " << dims << " role=\"img\" aria-label=\"image slice\">\n";
    internal::write_image_slice_3(out, image, s);
    out << "</svg><figcaption>image, " << axis_name[a] << " index " << s.index << " of " << d[a]
        << " (horizontal " << axis_name[s.u] << ", vertical " << axis_name[s.v] << " upwards)</figcaption></figure>\n"
        << "<figure><svg " << dims << " role=\"img\" aria-label=\"mesh slice\">\n"
        << mesh_svg.str() << "</svg><figcaption>mesh cut at " << axis_name[a] << " = " << fmt_double_3(plane)
        << ": " << polygons << " tetrahedra cut, " << segments
        << " interface segments</figcaption></figure>\n</div>\n";
  }

  // Quality.
  out << "<h2>Element quality</h2>\n<div class=\"row\">\n";
  internal::write_histogram_3(out, stats.min_dihedral, "minimum dihedral angle (degrees)");
  internal::write_histogram_3(out, stats.max_dihedral, "maximum dihedral angle (degrees)");
  internal::write_histogram_3(out, stats.joe_liu, "Joe-Liu parameter (1: regular)");
  internal::write_histogram_3(out, stats.edge_ratio, "edge ratio (longest / shortest)");
  out << "</div>\n";

  // Materials.
  std::map<std::uint32_t, const Material_report_3*> topo;
  for(const auto& m : validation.materials) topo[m.label] = &m;
  out << "<h2>Materials</h2>\n<table>\n<tr><th>label</th><th>tetrahedra</th><th>mesh volume</th>"
         "<th>voxel volume</th><th>ratio</th><th>components mesh / reference</th>"
         "<th>Euler characteristic mesh / reference</th><th>grains</th><th>lost grains</th></tr>\n";
  for(std::size_t i = 0; i < stats.materials.size(); ++i) {
    const auto& m = stats.materials[i];
    const std::string k = "materials." + std::to_string(i) + ".";
    out << "<tr>" << cell(k + "label", std::to_string(m.label)) << cell(k + "tetrahedra", num(m.tetrahedra))
        << cell(k + "mesh_volume", fmt_double_3(m.mesh_volume)) << cell(k + "voxel_volume", fmt_double_3(m.voxel_volume))
        << "<td>" << (m.voxel_volume > 0 ? fmt_double_3(m.mesh_volume / m.voxel_volume) : std::string("-")) << "</td>";
    const auto it = topo.find(m.label);
    if(it == topo.end()) {
      out << "<td>-</td><td>-</td><td>-</td><td>-</td></tr>\n";
      continue;
    }
    const Material_report_3& r = *it->second;
    const std::string ref_c = r.has_reference ? std::to_string(r.reference_components) : "-";
    const std::string ref_e = r.has_reference ? std::to_string(r.reference_euler) : "-";
    const bool same = !r.has_reference || (r.components == r.reference_components && r.euler == r.reference_euler);
    out << "<td" << (same ? "" : " class=\"bad\"") << " data-check=\"components\">" << r.components << " / " << ref_c
        << "</td><td" << (same ? "" : " class=\"bad\"") << " data-check=\"euler\">" << r.euler << " / " << ref_e
        << "</td><td>" << r.grains << "</td><td>" << r.lost_grains << "</td></tr>\n";
  }
  out << "</table>\n";

  // Timings.
  out << "<h2>Timings (wall clock)</h2>\n<table>\n<tr><th>stage</th><th>seconds</th></tr>\n";
  for(const auto& st : stats.stage_seconds)
    out << "<tr><th>" << html_escape_3(st.first) << "</th>" << cell("stage_seconds." + st.first, fmt_double_3(st.second))
        << "</tr>\n";
  for(const auto& st : extra_seconds)
    out << "<tr><th>" << html_escape_3(st.first) << "</th><td>" << fmt_double_3(st.second) << "</td></tr>\n";
  out << "</table>\n<p>Extraction: <span data-key=\"extraction_tets_per_second\">"
      << fmt_double_3(stats.extraction_tets_per_second) << "</span> tetrahedra per second.</p>\n";
  for(const std::string& n : validation.notes) out << "<p>Note: " << html_escape_3(n) << "</p>\n";
  for(const std::string& f : validation.failures) out << "<p class=\"bad\">" << html_escape_3(f) << "</p>\n";
  out << "</body></html>\n";
  if(progress) progress(1.0);
}

} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
