// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_IO_READ_MEDIT_MESH_3_H
#define CGAL_LABELED_DUAL_CONTOURING_IO_READ_MEDIT_MESH_3_H

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/huge_pages.h>
#include <CGAL/Labeled_dual_contouring/internal/stage_progress_3.h>
#include <CGAL/Labeled_dual_contouring/parameters.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <charconv>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace IO {

/// What `read_medit_mesh_3()` found besides the mesh.
struct Medit_read_info_3
{
  /// The file had `# pair ID A B` lines: triangle references were mapped to material pairs.
  bool has_pair_map = false;
  /// Without a pair map: the triangle references as read (the caller may rebuild the pairs with
  /// `rebuild_triangle_pairs_3()`); `triangle_materials` is then {ref, ref}.
  std::vector<std::uint32_t> triangle_references;
  /// The words after `# generator` (the package's writer: `ldcmesh lattice` for the mesher's own
  /// lattice meshes), empty without such a line.
  std::string generator;
};

namespace internal {

// std::isspace of the "C" locale, inlined: the tokenizer calls it for every byte of the file.
inline bool medit_is_space(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

// Streams the input through a fixed buffer, so that reading a file of several GB costs the mesh's
// arrays and not a copy of the text. A token is a view into the buffer, valid until the next call.
class Medit_tokenizer
{
public:
  // `on_read(bytes)`: called with the number of bytes read so far after every refill of the
  // buffer (every MB), for a progress display.
  explicit Medit_tokenizer(std::istream& in, std::function<void(std::uint64_t)> on_read = {})
    : in_(in), buf_(std::size_t(1) << 20), on_read_(std::move(on_read)) {}

  // Next token, or empty at the end. Comment lines go through `on_comment`.
  template <class OnComment>
  std::string_view next(const OnComment& on_comment)
  {
    for(;;) {
      for(;;) {
        if(pos_ == end_ && !refill(pos_)) return std::string_view();
        const char c = buf_[pos_];
        if(!medit_is_space(c)) break;
        if(c == '\n') ++line_;
        ++pos_;
      }
      if(buf_[pos_] == '#') {
        std::string comment;
        ++pos_;
        for(;;) {
          if(pos_ == end_ && !refill(pos_)) break;
          if(buf_[pos_] == '\n') break;
          comment.push_back(buf_[pos_++]);
        }
        on_comment(comment, line_);
        continue;
      }
      // A token: keep it whole in the buffer (move it to the front when it reaches the end).
      std::size_t b = pos_;
      for(;;) {
        if(pos_ == end_) {
          const std::size_t len = pos_ - b;
          if(!refill(b)) { b = 0; pos_ = len; break; }
          b = 0;
          pos_ = len;
          continue;
        }
        const char c = buf_[pos_];
        if(medit_is_space(c) || c == '#') break;
        ++pos_;
      }
      return std::string_view(buf_.data() + b, pos_ - b);
    }
  }
  std::size_t line() const { return line_; }
  // The common case of `next()` followed by a non-negative integer: up to 19 digits followed by a
  // space, all inside the buffer. False, with nothing consumed, for anything else (the caller
  // then takes the general path, which refills, reads comments and reports errors).
  bool next_uint_fast(std::uint64_t& x)
  {
    std::size_t p = pos_, lines = 0;
    while(p < end_ && medit_is_space(buf_[p])) lines += (buf_[p++] == '\n');
    const std::size_t b = p;
    std::uint64_t r = 0;
    while(p < end_ && p - b < 19 && buf_[p] >= '0' && buf_[p] <= '9') r = 10 * r + std::uint64_t(buf_[p++] - '0');
    if(p == b || p == end_ || !medit_is_space(buf_[p])) return false;
    x = r;
    pos_ = p;
    line_ += lines;
    return true;
  }
  bool bad() const { return in_.bad(); }

private:
  // Drops what is before `keep`, moves [keep, end) to the front and reads more after it.
  bool refill(std::size_t keep)
  {
    const std::size_t len = end_ - keep;
    if(len > 0 && keep > 0) std::memmove(buf_.data(), buf_.data() + keep, len);
    if(len == buf_.size()) buf_.resize(2 * buf_.size()); // a token longer than the buffer
    in_.read(buf_.data() + len, std::streamsize(buf_.size() - len));
    const std::size_t got = std::size_t(in_.gcount());
    pos_ = len;
    end_ = len + got;
    read_ += got;
    if(on_read_) on_read_(read_);
    return got > 0;
  }
  std::istream& in_;
  std::vector<char> buf_;
  std::function<void(std::uint64_t)> on_read_;
  std::uint64_t read_ = 0;
  std::size_t pos_ = 0, end_ = 0;
  std::size_t line_ = 1;
};

inline double medit_parse_double(std::string_view t, std::size_t line)
{
  double x = 0;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if(!t.empty() && *b == '+') ++b; // strtod took it; from_chars does not
  const auto r = std::from_chars(b, e, x);
  if(t.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(x)) {
    // from_chars refuses what strtod accepts in corner cases (hex floats, "inf"): ask strtod.
    const std::string s(t);
    char* end = nullptr;
    errno = 0;
    x = s.empty() ? 0 : std::strtod(s.c_str(), &end);
    if(s.empty() || end != s.c_str() + s.size() || !std::isfinite(x))
      throw std::runtime_error("medit line " + std::to_string(line) + ": expected a number, got '" + s + "'");
  }
  return x;
}

inline std::uint64_t medit_parse_uint(std::string_view t, std::size_t line)
{
  std::uint64_t x = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  if(t.empty() || t[0] == '-' || r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw std::runtime_error("medit line " + std::to_string(line) + ": expected a non-negative integer, got '" + std::string(t) + "'");
  return x;
}

inline std::string medit_lower(std::string_view v)
{
  std::string s(v);
  for(char& c : s) c = char(std::tolower((unsigned char)c));
  return s;
}

// `bytes`: the size of the input when known (0: unknown), which bounds what a count can claim so
// that the arrays are reserved once instead of growing by copies (a copy of the tetrahedra at
// the last doubling was the reader's peak), and gives the fraction read for `np.progress_`.
inline Tetrahedral_mesh_3 read_medit_mesh_3(std::istream& in, Medit_read_info_3* info, std::uint64_t bytes,
                                            const parameters::Named_parameters& np = parameters::default_values())
{
  CGAL::Labeled_dual_contouring::internal::Stage_progress_3 progress(np, "read mesh", 0);
  std::function<void(std::uint64_t)> on_read;
  if(bytes > 0 && np.progress_)
    on_read = [&progress, bytes](std::uint64_t r) { progress.reach(double(r) / double(bytes)); };
  internal::Medit_tokenizer tok(in, std::move(on_read));
  std::map<std::uint64_t, std::array<std::uint32_t, 2>> pairs;
  std::string generator;
  auto on_comment = [&pairs, &generator](const std::string& c, std::size_t line) {
    std::istringstream s(c);
    std::string w, a, b;
    std::uint64_t id;
    if(!(s >> w)) return;
    if(w == "generator") {
      std::string word;
      generator.clear();
      while(s >> word) generator += (generator.empty() ? "" : " ") + word;
      return;
    }
    if(w != "pair") return;
    if(!(s >> id >> a >> b))
      throw std::runtime_error("medit line " + std::to_string(line) + ": malformed '# pair ID A B' line");
    auto label = [line](const std::string& t) -> std::uint32_t {
      if(t == "outside") return outside_label;
      const std::uint64_t v = internal::medit_parse_uint(t, line);
      if(v > 0xFFFFFFFFull) throw std::runtime_error("medit line " + std::to_string(line) + ": label out of range");
      return std::uint32_t(v);
    };
    pairs[id] = {label(a), label(b)};
  };
  auto next = [&]() { return tok.next(on_comment); };
  auto need = [&](const char* what) {
    std::string_view t = next();
    if(tok.bad()) throw std::runtime_error("medit: read error");
    if(t.empty()) throw std::runtime_error(std::string("medit: unexpected end of file, expected ") + what);
    return t;
  };
  auto uint_ = [&](const char* what) {
    std::uint64_t x;
    if(tok.next_uint_fast(x)) return x;
    return internal::medit_parse_uint(need(what), tok.line());
  };
  auto dbl = [&](const char* what) { return internal::medit_parse_double(need(what), tok.line()); };
  // A count is only a claim, and the streamed input's size is unknown: reserve at most what 16 MB
  // of text could hold (each entry takes at least `tokens` tokens of two bytes) and let the vectors
  // grow with what is really read, so that "Vertices 4000000000" costs nothing before it fails.
  auto plausible = [&](std::uint64_t count, std::uint64_t tokens) {
    const std::uint64_t text = std::max<std::uint64_t>(std::uint64_t(16) << 20, bytes);
    return std::size_t(std::min<std::uint64_t>(count, text / (2 * tokens)));
  };

  Tetrahedral_mesh_3 mesh;
  std::vector<std::uint32_t> tri_refs;
  std::string_view t = next();
  if(internal::medit_lower(t) != "meshversionformatted") throw std::runtime_error("medit: not a .mesh file (no MeshVersionFormatted)");
  uint_("a version");
  bool seen_dimension = false;
  // Sections skipped: entries per line (indices and reference).
  const std::map<std::string, int> skipped = {
    {"edges", 3}, {"corners", 1}, {"requiredvertices", 1}, {"ridges", 1}, {"requirededges", 1},
    {"quadrilaterals", 5}, {"hexahedra", 9}, {"normals", 3}, {"normalatvertices", 2},
    {"tangents", 3}, {"tangentatedges", 3}, {"requiredtriangles", 1}};
  auto index = [&](std::size_t nv) {
    const std::uint64_t i = uint_("a vertex index");
    if(i < 1 || i > nv)
      throw std::runtime_error("medit line " + std::to_string(tok.line()) + ": vertex index " + std::to_string(i) + " out of range 1.." + std::to_string(nv));
    return std::uint32_t(i - 1);
  };
  while(!(t = next()).empty() || tok.bad()) {
    if(tok.bad()) throw std::runtime_error("medit: read error");
    const std::string key = internal::medit_lower(t);
    if(key == "end") break;
    if(key == "dimension") {
      if(uint_("the dimension") != 3) throw std::runtime_error("medit: only 3D meshes are read");
      seen_dimension = true;
    } else if(key == "vertices") {
      const std::uint64_t nv = uint_("the number of vertices");
      if(nv >= 0xFFFFFFFFull) throw std::runtime_error("medit: too many vertices");
      CGAL::Labeled_dual_contouring::internal::reserve_huge(mesh.points, plausible(nv, 4));
      for(std::uint64_t i = 0; i < nv; ++i) {
        const double x = dbl("x"), y = dbl("y"), z = dbl("z");
        internal::medit_parse_double(need("a vertex reference"), tok.line());
        mesh.points.emplace_back(x, y, z);
      }
    } else if(key == "triangles") {
      const std::uint64_t nt = uint_("the number of triangles");
      mesh.interface_triangles.reserve(plausible(nt, 4));
      tri_refs.reserve(plausible(nt, 4));
      for(std::uint64_t i = 0; i < nt; ++i) {
        const std::uint32_t a = index(mesh.points.size()), b = index(mesh.points.size()), c = index(mesh.points.size());
        const std::uint64_t ref = uint_("a triangle reference");
        if(ref > 0xFFFFFFFFull) throw std::runtime_error("medit: triangle reference out of range");
        mesh.interface_triangles.push_back({a, b, c});
        tri_refs.push_back(std::uint32_t(ref));
      }
    } else if(key == "tetrahedra") {
      const std::uint64_t nt = uint_("the number of tetrahedra");
      CGAL::Labeled_dual_contouring::internal::reserve_huge(mesh.tetrahedra, plausible(nt, 5));
      CGAL::Labeled_dual_contouring::internal::reserve_huge(mesh.tetrahedron_materials, plausible(nt, 5));
      for(std::uint64_t i = 0; i < nt; ++i) {
        std::array<std::uint32_t, 4> v;
        for(auto& x : v) x = index(mesh.points.size());
        const std::uint64_t ref = uint_("a tetrahedron reference");
        if(ref > 0xFFFFFFFFull) throw std::runtime_error("medit: tetrahedron reference out of range");
        mesh.tetrahedra.push_back(v);
        mesh.tetrahedron_materials.push_back(std::uint32_t(ref));
      }
    } else {
      auto it = skipped.find(key);
      if(it == skipped.end()) throw std::runtime_error("medit line " + std::to_string(tok.line()) + ": unknown section '" + std::string(t) + "'");
      const std::uint64_t ne = uint_("a section size");
      for(std::uint64_t i = 0; i < ne * std::uint64_t(it->second); ++i) need("section data");
    }
  }
  if(!seen_dimension) throw std::runtime_error("medit: no Dimension");

  const bool mapped = !pairs.empty();
  mesh.triangle_materials.resize(tri_refs.size());
  for(std::size_t f = 0; f < tri_refs.size(); ++f) {
    if(mapped) {
      auto it = pairs.find(tri_refs[f]);
      if(it == pairs.end()) throw std::runtime_error("medit: triangle reference " + std::to_string(tri_refs[f]) + " has no '# pair' line");
      mesh.triangle_materials[f] = it->second;
    } else {
      mesh.triangle_materials[f] = {tri_refs[f], tri_refs[f]};
    }
  }
  if(info) {
    info->has_pair_map = mapped;
    info->triangle_references = std::move(tri_refs);
    info->generator = generator;
  }
  return mesh;
}

} // namespace internal

/// Reads a medit `.mesh` file with `Vertices`, `Triangles` and `Tetrahedra` (other known
/// sections are skipped). The tetrahedron reference is its material. A triangle reference is a
/// pair id, mapped to its two materials by the comment lines `# pair ID A B` (`A`, `B` numbers, or
/// `outside`) that the package's writer puts before `Triangles`; see `Medit_read_info_3`.
/// Throws `std::runtime_error` on malformed input.
inline Tetrahedral_mesh_3 read_medit_mesh_3(std::istream& in, Medit_read_info_3* info = nullptr)
{
  return internal::read_medit_mesh_3(in, info, 0);
}

/// The same from a file. `np.progress_` (see `parameters::progress()`) hears of the stage
/// "read mesh" with the fraction of the file read, once it has run for a second.
inline Tetrahedral_mesh_3 read_medit_mesh_3(const std::string& path, Medit_read_info_3* info = nullptr,
                                            const parameters::Named_parameters& np = parameters::default_values())
{
  std::ifstream in(path, std::ios::binary);
  if(!in) throw std::runtime_error("cannot open '" + path + "'");
  std::uint64_t bytes = 0;
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  if(end > 0) bytes = std::uint64_t(end);
  in.clear();
  in.seekg(0, std::ios::beg);
  return internal::read_medit_mesh_3(in, info, bytes, np);
}

/// For files without a pair map: each interface triangle gets the pair of the tetrahedra it bounds,
/// (a, b) with a < b for two materials, (m, outside_label) for a face of one tetrahedron lying on
/// a plane of the box [box_lo, box_hi], (m, 0) for any other face of one tetrahedron (background).
/// A triangle that bounds no tetrahedron keeps {outside_label, outside_label}. Returns how many
/// triangles bound no tetrahedron.
inline std::size_t rebuild_triangle_pairs_3(Tetrahedral_mesh_3& mesh, const std::array<double, 3>& box_lo,
                                            const std::array<double, 3>& box_hi)
{
  typedef std::array<std::uint32_t, 3> Key;
  std::vector<std::pair<Key, std::uint32_t>> faces;
  faces.reserve(4 * mesh.tetrahedra.size());
  for(std::size_t t = 0; t < mesh.tetrahedra.size(); ++t)
    for(int i = 0; i < 4; ++i) {
      Key k;
      int c = 0;
      for(int j = 0; j < 4; ++j)
        if(j != i) k[c++] = mesh.tetrahedra[t][j];
      std::sort(k.begin(), k.end());
      faces.push_back({k, std::uint32_t(t)});
    }
  std::sort(faces.begin(), faces.end());
  auto on_box = [&](const std::array<std::uint32_t, 3>& f) {
    for(int d = 0; d < 3; ++d)
      for(double plane : {box_lo[d], box_hi[d]}) {
        const double tol = 1e-9 * (box_hi[d] - box_lo[d]);
        bool all = true;
        for(std::uint32_t v : f) all = all && std::abs(mesh.points[v][d] - plane) <= tol;
        if(all) return true;
      }
    return false;
  };
  std::size_t orphans = 0;
  mesh.triangle_materials.assign(mesh.interface_triangles.size(), {outside_label, outside_label});
  for(std::size_t f = 0; f < mesh.interface_triangles.size(); ++f) {
    Key k = mesh.interface_triangles[f];
    std::sort(k.begin(), k.end());
    auto lo = std::lower_bound(faces.begin(), faces.end(), std::make_pair(k, std::uint32_t(0)));
    std::vector<std::uint32_t> mats;
    for(auto it = lo; it != faces.end() && it->first == k; ++it) mats.push_back(mesh.tetrahedron_materials[it->second]);
    if(mats.empty()) { ++orphans; continue; }
    if(mats.size() == 1)
      mesh.triangle_materials[f] = {mats[0], on_box(mesh.interface_triangles[f]) ? outside_label : 0u};
    else
      mesh.triangle_materials[f] = {std::min(mats[0], mats[1]), std::max(mats[0], mats[1])};
  }
  return orphans;
}

} // namespace IO
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif
