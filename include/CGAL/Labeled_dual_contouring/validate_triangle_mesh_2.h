// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_VALIDATE_TRIANGLE_MESH_2_H
#define CGAL_LABELED_DUAL_CONTOURING_VALIDATE_TRIANGLE_MESH_2_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/internal/reference_topology_2.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/enum.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {

/// Components and Euler characteristic of one material region.
struct Material_topology_2
{
  std::uint32_t material = 0;
  std::size_t components = 0;
  long euler_characteristic = 0;
  bool operator==(const Material_topology_2& o) const
  { return material == o.material && components == o.components && euler_characteristic == o.euler_characteristic; }
};

/// What `validate_triangle_mesh_2()` found.
struct Triangle_mesh_2_report
{
  std::size_t number_of_errors = 0;
  std::vector<std::string> errors; ///< the first few, one line each
  std::vector<Material_topology_2> mesh_topology;      ///< by material
  std::vector<Material_topology_2> reference_topology; ///< by material
  double area = 0;

  bool ok() const { return number_of_errors == 0; }
  std::string summary() const
  {
    std::ostringstream s;
    s << number_of_errors << " error(s)";
    for(const std::string& e : errors) s << "\n  " << e;
    return s.str();
  }
};

namespace internal {

class Validator_2
{
public:
  Validator_2(const Triangle_mesh_2& mesh, bool mesh_background, const std::array<double, 4>& box)
    : m_(mesh), bg_(mesh_background), box_(box) {}

  // `reached(f)`: a fraction `f` of the checks is done (for a progress display).
  void run(Triangle_mesh_2_report& r, const std::function<void(double)>& reached = {})
  {
    auto reach = [&reached](double f) { if(reached) reached(f); };
    r_ = &r;
    if(!check_indices()) return;
    // Shares of the time on a 3000^2 image (35 M triangles, 52 s): orientation 1%, edges 32%,
    // stars 64%, the reference (after run()) 3%.
    check_orientation();
    reach(0.01);
    check_edges();
    reach(0.33);
    check_vertex_stars();
    reach(0.97);
  }

private:
  typedef Triangle_mesh_2::Point_2 Point_2;
  struct Half { std::uint64_t key; std::uint32_t tri; bool forward; };

  void error(const std::string& e)
  {
    if(r_->errors.size() < 20) r_->errors.push_back(e);
    ++r_->number_of_errors;
  }
  bool meshed(std::uint32_t l) const { return l != outside_label && (l != 0 || bg_); }
  static std::uint64_t key(std::uint32_t a, std::uint32_t b)
  { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

  bool check_indices()
  {
    const std::size_t n = m_.points.size();
    bool ok = m_.triangle_materials.size() == m_.triangles.size() &&
              m_.segment_materials.size() == m_.interface_segments.size();
    if(!ok) error("material arrays do not match the element arrays");
    for(std::size_t t = 0; t < m_.triangles.size() && ok; ++t) {
      const auto& v = m_.triangles[t];
      if(v[0] >= n || v[1] >= n || v[2] >= n || v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
        error("triangle " + std::to_string(t) + " has a bad vertex index");
        ok = false;
      } else if(!meshed(m_.triangle_materials[t])) {
        error("triangle " + std::to_string(t) + " has the unmeshed material " + std::to_string(m_.triangle_materials[t]));
      }
    }
    for(std::size_t s = 0; s < m_.interface_segments.size() && ok; ++s) {
      const auto& v = m_.interface_segments[s];
      if(v[0] >= n || v[1] >= n || v[0] == v[1]) {
        error("interface segment " + std::to_string(s) + " has a bad vertex index");
        ok = false;
      }
    }
    return ok;
  }

  void check_orientation()
  {
    for(std::size_t t = 0; t < m_.triangles.size(); ++t) {
      const auto& v = m_.triangles[t];
      const CGAL::Orientation o = CGAL::orientation(m_.points[v[0]], m_.points[v[1]], m_.points[v[2]]);
      if(o != CGAL::POSITIVE)
        error("triangle " + std::to_string(t) + (o == CGAL::ZERO ? " is flat" : " is inverted"));
      const Point_2 &a = m_.points[v[0]], &b = m_.points[v[1]], &c = m_.points[v[2]];
      r_->area += 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()));
    }
  }

  bool on_rectangle(std::uint32_t a, std::uint32_t b) const
  {
    const Point_2 &p = m_.points[a], &q = m_.points[b];
    return (p.x() == box_[0] && q.x() == box_[0]) || (p.x() == box_[2] && q.x() == box_[2]) ||
           (p.y() == box_[1] && q.y() == box_[1]) || (p.y() == box_[3] && q.y() == box_[3]);
  }

  // Conformity, and the interface segments against the triangles on both sides of their edge.
  void check_edges()
  {
    std::vector<Half> half;
    half.reserve(3 * m_.triangles.size());
    for(std::uint32_t t = 0; t < m_.triangles.size(); ++t)
      for(int k = 0; k < 3; ++k) {
        const std::uint32_t a = m_.triangles[t][k], b = m_.triangles[t][(k + 1) % 3];
        half.push_back({key(a, b), t, a < b});
      }
    std::sort(half.begin(), half.end(), [](const Half& x, const Half& y) { return x.key < y.key; });
    // Segments by edge.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> seg;
    for(std::uint32_t s = 0; s < m_.interface_segments.size(); ++s)
      seg.push_back({key(m_.interface_segments[s][0], m_.interface_segments[s][1]), s});
    std::sort(seg.begin(), seg.end());
    for(std::size_t s = 1; s < seg.size(); ++s)
      if(seg[s].first == seg[s - 1].first) error("two interface segments on one edge");
    auto find_segment = [&seg](std::uint64_t k) -> long {
      auto it = std::lower_bound(seg.begin(), seg.end(), std::make_pair(k, std::uint32_t(0)));
      return it != seg.end() && it->first == k ? long(it->second) : -1;
    };
    std::size_t matched = 0;
    for(std::size_t b = 0; b < half.size();) {
      std::size_t e = b;
      while(e < half.size() && half[e].key == half[b].key) ++e;
      const std::size_t n = e - b;
      const std::uint32_t va = std::uint32_t(half[b].key >> 32), vb = std::uint32_t(half[b].key & 0xffffffffu);
      const long s = find_segment(half[b].key);
      const std::string where = "edge (" + std::to_string(va) + "," + std::to_string(vb) + ")";
      if(n > 2) error(where + " is shared by " + std::to_string(n) + " triangles");
      else if(n == 2 && half[b].forward == half[b + 1].forward) error(where + ": its two triangles overlap");
      else {
        // The material left of va -> vb, and right of it (outside_label for none).
        std::uint32_t left = outside_label, right = outside_label;
        for(std::size_t h = b; h < e; ++h)
          (half[h].forward ? left : right) = m_.triangle_materials[half[h].tri];
        const bool interface = n == 1 || left != right;
        if(n == 1) {
          const bool rect = on_rectangle(va, vb);
          bool ok = s >= 0;
          if(ok) {
            const std::uint32_t other = m_.segment_materials[std::size_t(s)][1];
            ok = rect ? other == outside_label : (other == 0 && !bg_);
          }
          if(!ok) error(where + " bounds one triangle but is " +
                        (rect ? "not an interface with the outside" : "neither on the image rectangle nor an interface with the background"));
        }
        if(interface && s < 0) error(where + " separates materials " + std::to_string(left) + " and " +
                                     std::to_string(right) + " but is no interface segment");
        if(!interface && s >= 0) error(where + " is an interface segment inside material " + std::to_string(left));
        if(interface && s >= 0) {
          ++matched;
          const auto& sv = m_.interface_segments[std::size_t(s)];
          const auto& sm = m_.segment_materials[std::size_t(s)];
          const bool fwd = sv[0] == va;
          const std::uint32_t sl = fwd ? left : right, sr = fwd ? right : left;
          const std::uint32_t expect_r = meshed(sm[1]) ? sm[1] : outside_label;
          if(sl != sm[0] || sr != expect_r)
            error("interface segment " + std::to_string(s) + " says " + std::to_string(sm[0]) + "|" +
                  std::to_string(sm[1]) + " but has " + std::to_string(sl) + "|" + std::to_string(sr));
          if(!meshed(sm[0]) || (meshed(sm[1]) && sm[0] >= sm[1]))
            error("interface segment " + std::to_string(s) + " has its materials in the wrong order");
        }
      }
      b = e;
    }
    if(matched != seg.size()) error(std::to_string(seg.size() - matched) + " interface segment(s) on no triangle edge");
  }

  // Per material: every vertex star is one fan (2-manifold with boundary, no pinch), then
  // components (vertex-connected) and V - E + F.
  void check_vertex_stars()
  {
    struct Star { std::uint32_t v, mat, tri; };
    std::vector<Star> st;
    st.reserve(3 * m_.triangles.size());
    for(std::uint32_t t = 0; t < m_.triangles.size(); ++t)
      for(std::uint32_t v : m_.triangles[t]) st.push_back({v, m_.triangle_materials[t], t});
    std::sort(st.begin(), st.end(), [](const Star& a, const Star& b) {
      return a.mat != b.mat ? a.mat < b.mat : (a.v != b.v ? a.v < b.v : a.tri < b.tri);
    });
    std::vector<std::uint32_t> up(m_.triangles.size());
    std::iota(up.begin(), up.end(), 0u);
    auto root = [&up](std::uint32_t a) {
      while(up[a] != a) a = up[a] = up[up[a]];
      return a;
    };
    std::map<std::uint32_t, Material_topology_2> topo;
    std::vector<std::array<std::uint32_t, 2>> link;
    std::vector<std::uint32_t> lv, lup;
    for(std::size_t b = 0; b < st.size();) {
      std::size_t e = b;
      while(e < st.size() && st[e].v == st[b].v && st[e].mat == st[b].mat) ++e;
      Material_topology_2& mt = topo[st[b].mat];
      mt.material = st[b].mat;
      ++mt.euler_characteristic; // one vertex
      link.clear();
      lv.clear();
      for(std::size_t h = b; h < e; ++h) {
        up[root(st[h].tri)] = root(st[b].tri);
        const auto& t = m_.triangles[st[h].tri];
        const int k = t[0] == st[h].v ? 0 : (t[1] == st[h].v ? 1 : 2);
        link.push_back({t[(k + 1) % 3], t[(k + 2) % 3]});
        lv.push_back(t[(k + 1) % 3]);
        lv.push_back(t[(k + 2) % 3]);
      }
      std::sort(lv.begin(), lv.end());
      lv.erase(std::unique(lv.begin(), lv.end()), lv.end());
      lup.resize(lv.size());
      std::iota(lup.begin(), lup.end(), 0u);
      auto idx = [&lv](std::uint32_t v) { return std::uint32_t(std::lower_bound(lv.begin(), lv.end(), v) - lv.begin()); };
      auto lroot = [&lup](std::uint32_t a) {
        while(lup[a] != a) a = lup[a];
        return a;
      };
      std::size_t parts = lv.size();
      for(const auto& l : link) {
        const std::uint32_t x = lroot(idx(l[0])), y = lroot(idx(l[1]));
        if(x != y) { lup[x] = y; --parts; }
      }
      if(parts != 1)
        error("material " + std::to_string(st[b].mat) + " is pinched at vertex " + std::to_string(st[b].v));
      b = e;
    }
    // Edges per material: distinct (edge, material) pairs.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> em;
    em.reserve(3 * m_.triangles.size());
    for(std::uint32_t t = 0; t < m_.triangles.size(); ++t)
      for(int k = 0; k < 3; ++k)
        em.push_back({key(m_.triangles[t][k], m_.triangles[t][(k + 1) % 3]), m_.triangle_materials[t]});
    std::sort(em.begin(), em.end());
    em.erase(std::unique(em.begin(), em.end()), em.end());
    for(const auto& x : em) --topo[x.second].euler_characteristic;
    for(std::uint32_t t = 0; t < m_.triangles.size(); ++t) {
      ++topo[m_.triangle_materials[t]].euler_characteristic;
      if(root(t) == t) ++topo[m_.triangle_materials[t]].components;
    }
    for(const auto& x : topo) r_->mesh_topology.push_back(x.second);
  }

  const Triangle_mesh_2& m_;
  bool bg_;
  std::array<double, 4> box_; // xmin, ymin, xmax, ymax
  Triangle_mesh_2_report* r_ = nullptr;
};

} // namespace internal

/// \ingroup PkgLabeledDualContouringRef
/// Checks a mesh made by `labeled_dual_contouring_2(oracle, np)`: every triangle positive under
/// exact `CGAL::orientation`; conformity (an edge bounds one or two triangles, two with opposite
/// orientations; an edge of one triangle lies on the image rectangle or faces the background);
/// interface segments exactly on the edges between different materials (or a material and the
/// background / the outside), with their materials on the right sides; every material region a
/// 2-manifold with boundary; and per material, components and Euler characteristic equal to those
/// of the reference complex (algorithm.md section 7), computed from the oracle's labels at
/// `cell_size` with code independent of the mesher. `np`: `cell_size`, `mesh_background`.
template <class LabeledImageOracle_2>
Triangle_mesh_2_report validate_triangle_mesh_2(const Triangle_mesh_2& mesh, const LabeledImageOracle_2& oracle,
                                                const parameters::Named_parameters& np = parameters::default_values())
{
  Triangle_mesh_2_report report;
  const auto& d = oracle.dimensions();
  const auto& o = oracle.origin();
  const auto& sp = oracle.spacing();
  const std::array<double, 4> box{o[0] - 0.5 * sp[0], o[1] - 0.5 * sp[1],
                                  o[0] + (double(d[0]) - 0.5) * sp[0], o[1] + (double(d[1]) - 0.5) * sp[1]};
  // One progress stage, "validate"; the reference topology is the last tenth.
  internal::Stage_progress_3 progress(np, "validate", 0);
  internal::Validator_2(mesh, np.mesh_background_, box).run(report, [&progress](double f) { progress.reach(f); });

  const long step = long(np.cell_size_);
  const long nx = (long(d[0]) - 1) / step + 1, ny = (long(d[1]) - 1) / step + 1;
  const auto ref = internal::reference_topology_2(
    [&](long i, long j) { return std::uint32_t(oracle.label(std::size_t(i * step), std::size_t(j * step))); },
    nx, ny, np.mesh_background_);
  for(const auto& x : ref) {
    Material_topology_2 t;
    t.material = x.first;
    t.components = x.second.components;
    t.euler_characteristic = x.second.vertices - x.second.edges + x.second.triangles;
    report.reference_topology.push_back(t);
  }
  if(report.mesh_topology != report.reference_topology) {
    std::ostringstream s;
    s << "topology differs from the reference (material: components/euler):";
    auto list = [&s](const char* what, const std::vector<Material_topology_2>& v) {
      s << " " << what;
      for(const auto& t : v) s << " " << t.material << ":" << t.components << "/" << t.euler_characteristic;
    };
    list("mesh", report.mesh_topology);
    list("reference", report.reference_topology);
    if(report.errors.size() < 20) report.errors.push_back(s.str());
    ++report.number_of_errors;
  }
  return report;
}

} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
