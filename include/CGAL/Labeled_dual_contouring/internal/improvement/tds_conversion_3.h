// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_TDS_CONVERSION_3_H
#define CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_TDS_CONVERSION_3_H

// Tetrahedral_mesh_3 <-> CGAL::Triangulation_data_structure_3 for the quality improvement.
// Cells carry their material. Every face of the mesh on its boundary (image box or unmeshed
// background) is closed by one infinite vertex: the infinite cell over it carries the label of
// what lies beyond (outside_label on the box, 0 against the background), so that "a face between
// two cells of different labels" is the one definition of an interface, and no operation that keeps
// cell labels can cross one. Infinite cells are never modified; they are dropped on output.

#include <CGAL/Labeled_dual_contouring/Hermite_data.h>
#include <CGAL/Labeled_dual_contouring/Tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/internal/improvement/quality_3.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Labeled_dual_contouring {
namespace internal {

typedef CGAL::Exact_predicates_inexact_constructions_kernel Improvement_kernel;

// A vertex that counts the changes of its position, so that a cell can tell whether its cached
// quality was computed since the last move of its vertices: counts only rise, so the sum over a
// cell's four vertices is unchanged exactly when none of them moved (modulo 2^32: a stale value
// would need 2^32 moves of one cell's vertices between two reads, where an improvement makes at
// most thousands per vertex). No state is shared between complexes or threads.
template <class Gt, class Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Gt>>
class Improvement_vertex_base_3 : public Vb
{
public:
  typedef typename Vb::Point Point;
  template <class Tds2>
  struct Rebind_TDS
  {
    typedef typename Vb::template Rebind_TDS<Tds2>::Other Vb2;
    typedef Improvement_vertex_base_3<Gt, Vb2> Other;
  };
  using Vb::Vb;
  // Hides the base's: every move the improvement makes goes through it.
  void set_point(const Point& p)
  {
    Vb::set_point(p);
    ++moves;
  }
  std::uint32_t moves = 0;
};

// A cell with the improvement's quality of its tetrahedron cached (`Improvement_complex_3::quality`):
// valid while none of its vertices moved since and its vertices are the same (a new cell, or one
// whose vertex a flip replaced, has none).
template <class Gt, class Cb = CGAL::Triangulation_cell_base_with_info_3<std::uint32_t, Gt>>
class Improvement_cell_base_3 : public Cb
{
public:
  typedef typename Cb::Vertex_handle Vertex_handle;
  template <class Tds2>
  struct Rebind_TDS
  {
    typedef typename Cb::template Rebind_TDS<Tds2>::Other Cb2;
    typedef Improvement_cell_base_3<Gt, Cb2> Other;
  };
  using Cb::Cb;
  void set_vertex(int i, Vertex_handle v)
  {
    Cb::set_vertex(i, v);
    cached_for = 0;
  }
  void set_vertices()
  {
    Cb::set_vertices();
    cached_for = 0;
  }
  void set_vertices(Vertex_handle v0, Vertex_handle v1, Vertex_handle v2, Vertex_handle v3)
  {
    Cb::set_vertices(v0, v1, v2, v3);
    cached_for = 0;
  }
  mutable double cached_quality = 0;
  mutable std::uint32_t quality_key = 0; // its vertices' summed move counts when cached
  mutable std::uint8_t cached_for = 0;   // 0: nothing cached; else 1 + the measure's edge_ratio
};

typedef CGAL::Triangulation_data_structure_3<Improvement_vertex_base_3<Improvement_kernel>,
                                             Improvement_cell_base_3<Improvement_kernel>>
    Improvement_tds_3;

// Outward (from the cell) vertex order of the face opposite vertex i of a positive tetrahedron.
static const int improvement_face_3[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct Improvement_complex_3
{
  typedef Improvement_tds_3 Tds;
  typedef Tds::Vertex_handle Vertex_handle;
  typedef Tds::Cell_handle Cell_handle;
  static constexpr std::uint32_t infinite_id = std::numeric_limits<std::uint32_t>::max();

  Tds tds;
  Vertex_handle infinite;
  std::vector<Vertex_handle> vertices; // by mesh index
  /// Vertices whose star is not connected through faces (a pinch on the mesh boundary): the TDS
  /// cannot walk their star, so nothing touches them.
  std::vector<char> pinched;

  /// The quality measure every operation on the complex maximises.
  Improvement_measure_3 measure;

  // Scratch of `star` and of the searches over it (no allocation per walk), one per thread: the
  // improvement's waves (improve_tetrahedral_mesh_3.h) walk disjoint stars in parallel.
  static std::vector<Cell_handle>& star_stack()
  {
    static thread_local std::vector<Cell_handle> s;
    return s;
  }
  static std::vector<Cell_handle>& star_cells()
  {
    static thread_local std::vector<Cell_handle> s;
    return s;
  }

  bool is_infinite(Cell_handle c) const { return c->has_vertex(infinite); }

  /// Appends the cells around v to `out`, in the order of the TDS's `incident_cells` (the same
  /// depth-first walk over the same marks), without its allocations: a deque and a vector per
  /// call, where stars are walked millions of times (12% of the improvement of the IN100 crop).
  void star(Vertex_handle v, std::vector<Cell_handle>& out) const
  {
    const std::size_t first = out.size();
    const Cell_handle d = v->cell();
    std::vector<Cell_handle>& stack = star_stack();
    stack.clear();
    stack.push_back(d);
    d->tds_data().mark_in_conflict();
    out.push_back(d);
    do {
      const Cell_handle c = stack.back();
      stack.pop_back();
      for(int i = 0; i < 4; ++i) {
        if(c->vertex(i) == v) continue;
        const Cell_handle n = c->neighbor(i);
        if(!n->tds_data().is_clear()) continue;
        stack.push_back(n);
        n->tds_data().mark_in_conflict();
        out.push_back(n);
      }
    } while(!stack.empty());
    for(std::size_t k = first; k < out.size(); ++k) out[k]->tds_data().clear();
  }
  /// The TDS's `is_edge` and `is_cell` over `star` (the same first cell found).
  bool is_edge(Vertex_handle u, Vertex_handle v, Cell_handle& c, int& i, int& j) const
  {
    if(u == v) return false;
    std::vector<Cell_handle>& cells = star_cells();
    cells.clear();
    star(u, cells);
    for(Cell_handle x : cells)
      if(x->has_vertex(v, j)) {
        c = x;
        i = c->index(u);
        return true;
      }
    return false;
  }
  bool is_edge(Vertex_handle u, Vertex_handle v) const
  {
    Cell_handle c;
    int i, j;
    return is_edge(u, v, c, i, j);
  }
  /// Whether (u, v) is an edge, by a walk of u's star that neither reads nor sets the cells'
  /// marks (it remembers the cells it saw): safe while other threads walk stars that may share
  /// cells with u's, as an edge removal's ring chords do (their ends lie outside the wave's
  /// region of the removed edge, see improve_tetrahedral_mesh_3.h).
  bool is_edge_unmarked(Vertex_handle u, Vertex_handle v) const
  {
    if(u == v) return false;
    std::vector<Cell_handle>& seen = star_cells();
    std::vector<Cell_handle>& stack = star_stack();
    seen.clear();
    stack.clear();
    stack.push_back(u->cell());
    seen.push_back(u->cell());
    while(!stack.empty()) {
      const Cell_handle c = stack.back();
      stack.pop_back();
      if(c->has_vertex(v)) return true;
      for(int i = 0; i < 4; ++i) {
        if(c->vertex(i) == u) continue;
        const Cell_handle n = c->neighbor(i);
        if(std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
        seen.push_back(n);
        stack.push_back(n);
      }
    }
    return false;
  }
  bool is_cell(Vertex_handle u, Vertex_handle v, Vertex_handle w, Vertex_handle t, Cell_handle& c, int& i, int& j, int& k,
               int& l) const
  {
    if(u == v || u == w || u == t || v == w || v == t || w == t) return false;
    std::vector<Cell_handle>& cells = star_cells();
    cells.clear();
    star(u, cells);
    for(Cell_handle x : cells) {
      int j1, k1, l1;
      if(x->has_vertex(v, j1) && x->has_vertex(w, k1) && x->has_vertex(t, l1)) {
        c = x;
        i = c->index(u);
        j = j1;
        k = k1;
        l = l1;
        return true;
      }
    }
    return false;
  }
  /// The measure of c's tetrahedron, cached in the cell: the same bits as computing it, since
  /// the measure is a function of the four points and of `measure.edge_ratio` alone (about a
  /// third of the improvement's time went to the measure, much of it on cells unchanged since).
  /// Thread-safe for distinct cells (the parallel scans).
  double quality(Cell_handle c) const
  {
    const auto v0 = c->vertex(0), v1 = c->vertex(1), v2 = c->vertex(2), v3 = c->vertex(3);
    const std::uint32_t key = v0->moves + v1->moves + v2->moves + v3->moves;
    const std::uint8_t for_measure = measure.edge_ratio ? 2 : 1;
    if(c->cached_for == for_measure && c->quality_key == key) return c->cached_quality;
    const double q = measure(v0->point(), v1->point(), v2->point(), v3->point());
    c->cached_quality = q;
    c->quality_key = key;
    c->cached_for = for_measure;
    return q;
  }
};

// Parity of the permutation taking (0,1,2,3) to p.
inline bool improvement_odd_3(const int* p)
{
  int inv = 0;
  for(int i = 0; i < 4; ++i)
    for(int j = i + 1; j < 4; ++j) inv += p[i] > p[j];
  return (inv & 1) != 0;
}

/// Items bucketed by an integer key below `nk` (a counting sort), each bucket then sorted by
/// `less`: the order of sorting them all by (key, less) at a fraction of the cost on large
/// meshes. `for_each(emit)` calls `emit(key, item)` for every item, the same way both times it is
/// called (once to count, once to place); `bucket[k]` is where key k's items start.
template <class Item, class For_each, class Less>
std::vector<Item> improvement_bucket_sort_3(std::size_t nk, const For_each& for_each, const Less& less,
                                            std::vector<std::size_t>& bucket)
{
  bucket.assign(nk + 1, 0);
  for_each([&](std::size_t key, const Item&) { ++bucket[key + 1]; });
  for(std::size_t k = 0; k < nk; ++k) bucket[k + 1] += bucket[k];
  std::vector<Item> out(bucket[nk]);
  std::vector<std::size_t> fill(bucket.begin(), bucket.end() - 1);
  for_each([&](std::size_t key, const Item& item) { out[fill[key]++] = item; });
  for(std::size_t k = 0; k < nk; ++k) std::sort(out.begin() + bucket[k], out.begin() + bucket[k + 1], less);
  return out;
}

/// Builds the complex of `mesh`. Throws std::invalid_argument on a non-conforming mesh (a face in
/// more than two tetrahedra).
// `reached(f)`: a fraction `f` of the work is done (for a progress display; the face sort is most
// of it on large meshes).
inline void build_improvement_complex_3(const Tetrahedral_mesh_3& mesh, Improvement_complex_3& C,
                                        const std::function<void(double)>& reached = {})
{
  auto reach = [&reached](double f) { if(reached) reached(f); };
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  typedef Improvement_complex_3::Vertex_handle Vertex_handle;
  auto& tds = C.tds;
  tds.clear();
  tds.set_dimension(3);
  const std::size_t nv = mesh.points.size(), nt = mesh.tetrahedra.size();
  C.vertices.resize(nv);
  for(std::size_t v = 0; v < nv; ++v) {
    C.vertices[v] = tds.create_vertex();
    C.vertices[v]->set_point(mesh.points[v]);
    C.vertices[v]->info() = std::uint32_t(v);
  }
  C.infinite = tds.create_vertex();
  C.infinite->info() = Improvement_complex_3::infinite_id;

  bool finite_zero = false;
  std::vector<Cell_handle> cells(nt);
  for(std::size_t t = 0; t < nt; ++t) {
    const auto& T = mesh.tetrahedra[t];
    cells[t] = tds.create_cell(C.vertices[T[0]], C.vertices[T[1]], C.vertices[T[2]], C.vertices[T[3]]);
    cells[t]->info() = mesh.tetrahedron_materials[t];
    finite_zero |= (mesh.tetrahedron_materials[t] == 0);
    for(int i = 0; i < 4; ++i) C.vertices[T[i]]->set_cell(cells[t]);
  }
  reach(0.3);

  // Faces, in the lexicographic order of their sorted vertex triples (a, b, c): bucketed by a (a
  // counting sort), each bucket sorted by (b, c); equal keys are paired. Cheaper than one sort of
  // all 4 nt faces, which was most of the set-up of the improvement.
  struct Face_entry { std::uint32_t b, c, cell; std::uint8_t index; };
  // A tetrahedron's vertices sorted once: its face opposite the vertex of rank r has the other
  // three, already in order.
  auto sorted_tet = [&mesh](std::size_t t, std::uint32_t* id, int* at) {
    for(int j = 0; j < 4; ++j) { id[j] = mesh.tetrahedra[t][j]; at[j] = j; }
    for(int a = 1; a < 4; ++a)
      for(int b = a; b > 0 && id[b - 1] > id[b]; --b) { std::swap(id[b - 1], id[b]); std::swap(at[b - 1], at[b]); }
  };
  std::vector<std::size_t> bucket;
  const std::vector<Face_entry> faces = improvement_bucket_sort_3<Face_entry>(
      nv,
      [&](const auto& emit) {
        for(std::size_t t = 0; t < nt; ++t) {
          std::uint32_t id[4];
          int at[4];
          sorted_tet(t, id, at);
          for(int r = 0; r < 4; ++r) {
            std::uint32_t key[3];
            int k = 0;
            for(int j = 0; j < 4; ++j)
              if(j != r) key[k++] = id[j];
            emit(key[0], Face_entry{key[1], key[2], std::uint32_t(t), std::uint8_t(at[r])});
          }
        }
      },
      [](const Face_entry& x, const Face_entry& y) {
        return x.b != y.b ? x.b < y.b : (x.c != y.c ? x.c < y.c : (x.cell != y.cell ? x.cell < y.cell : x.index < y.index));
      },
      bucket);
  reach(0.8);

  // What lies beyond a boundary face: the second label of its interface triangle.
  struct Pair_entry { std::array<std::uint32_t, 3> key; std::uint32_t beyond; };
  std::vector<Pair_entry> given;
  given.reserve(mesh.interface_triangles.size());
  for(std::size_t f = 0; f < mesh.interface_triangles.size() && f < mesh.triangle_materials.size(); ++f) {
    Pair_entry e;
    e.key = mesh.interface_triangles[f];
    std::sort(e.key.begin(), e.key.end());
    e.beyond = mesh.triangle_materials[f][1];
    given.push_back(e);
  }
  std::sort(given.begin(), given.end(), [](const Pair_entry& a, const Pair_entry& b) { return a.key < b.key; });
  const std::uint32_t default_beyond = finite_zero ? outside_label : 0u;
  auto beyond_of = [&](const std::array<std::uint32_t, 3>& key) {
    auto it = std::lower_bound(given.begin(), given.end(), key, [](const Pair_entry& a, const std::array<std::uint32_t, 3>& k) { return a.key < k; });
    return (it != given.end() && it->key == key) ? it->beyond : default_beyond;
  };

  std::vector<std::pair<Cell_handle, int>> boundary; // (finite cell, face index)
  for(std::size_t v = 0; v < nv; ++v)
    for(std::size_t i = bucket[v], e = bucket[v + 1]; i < e;) {
      std::size_t j = i + 1;
      while(j < e && faces[j].b == faces[i].b && faces[j].c == faces[i].c) ++j;
      if(j - i > 2)
        throw std::invalid_argument("improve: a triangle is shared by " + std::to_string(j - i) + " tetrahedra");
      if(j - i == 2)
        tds.set_adjacency(cells[faces[i].cell], faces[i].index, cells[faces[i + 1].cell], faces[i + 1].index);
      else
        boundary.push_back({cells[faces[i].cell], faces[i].index});
      i = j;
    }
  if(boundary.empty()) throw std::invalid_argument("improve: the mesh has no boundary");
  reach(0.9);

  // Infinite cells: the finite cell's vertices, the opposite one replaced by the infinite vertex and
  // two others swapped (consistent orientation).
  struct Edge_entry { std::uint32_t a, b; Cell_handle inf; int index; };
  std::vector<Edge_entry> edges;
  edges.reserve(3 * boundary.size());
  for(const auto& bf : boundary) {
    const Cell_handle c = bf.first;
    const int i = bf.second;
    Vertex_handle w[4];
    for(int k = 0; k < 4; ++k) w[k] = c->vertex(k);
    w[i] = C.infinite;
    std::swap(w[(i + 1) & 3], w[(i + 2) & 3]);
    const Cell_handle ic = tds.create_cell(w[0], w[1], w[2], w[3]);
    std::array<std::uint32_t, 3> key;
    int k = 0;
    for(int j = 0; j < 4; ++j)
      if(j != i) key[k++] = c->vertex(j)->info();
    std::sort(key.begin(), key.end());
    ic->info() = beyond_of(key);
    // A boundary face must separate two labels (a file's triangle references may not be pairs).
    if(ic->info() == c->info()) ic->info() = default_beyond;
    tds.set_adjacency(c, i, ic, i);
    C.infinite->set_cell(ic);
    for(int j = 0; j < 4; ++j) {
      if(j == i) continue;
      std::uint32_t e[2];
      int m = 0;
      for(int l = 0; l < 4; ++l)
        if(l != i && l != j) e[m++] = ic->vertex(l)->info();
      if(e[0] > e[1]) std::swap(e[0], e[1]);
      edges.push_back({e[0], e[1], ic, j});
    }
  }
  // Stable: equal edges keep their creation order (determinism).
  std::stable_sort(edges.begin(), edges.end(), [](const Edge_entry& x, const Edge_entry& y) {
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  for(std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while(j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if(j - i == 2) {
      tds.set_adjacency(edges[i].inf, edges[i].index, edges[i + 1].inf, edges[i + 1].index);
    } else {
      // A non-manifold boundary edge (2k boundary faces): walk each fan of finite cells around the
      // edge from its start face to its end face, then close the fans in a cycle through the
      // infinite cells: end of fan f next to the start of fan f+1.
      const Vertex_handle va = C.vertices[edges[i].a], vb = C.vertices[edges[i].b];
      std::vector<std::pair<std::size_t, std::size_t>> fans; // (start entry, end entry)
      std::vector<char> used(j - i, 0);
      auto entry_of = [&](Cell_handle inf) {
        for(std::size_t k = i; k < j; ++k)
          if(edges[k].inf == inf) return k;
        return j;
      };
      for(std::size_t k = i; k < j; ++k) {
        if(used[k - i]) continue;
        // The finite cell behind the infinite cell, and the walk through it around (a, b).
        Cell_handle ic = edges[k].inf;
        const int ii = ic->index(C.infinite);
        Cell_handle c = ic->neighbor(ii);
        Vertex_handle x; // third vertex of the boundary face
        for(int l = 0; l < 4; ++l) {
          Vertex_handle u = ic->vertex(l);
          if(u != C.infinite && u != va && u != vb) x = u;
        }
        std::size_t end = j;
        for(std::size_t guard = 0; guard < 10000; ++guard) {
          // Leave c through the face containing a, b and not x.
          const int ix = c->index(x);
          Cell_handle n = c->neighbor(ix);
          if(n->has_vertex(C.infinite)) { end = entry_of(n); break; }
          Vertex_handle y;
          for(int l = 0; l < 4; ++l) {
            Vertex_handle u = c->vertex(l);
            if(u != va && u != vb && u != x) y = u;
          }
          // Into n, the next x is c's fourth vertex.
          x = y;
          c = n;
        }
        if(end == j || used[end - i]) throw std::invalid_argument("improve: cannot close a non-manifold boundary edge");
        used[k - i] = used[end - i] = 1;
        fans.push_back({k, end});
      }
      for(std::size_t f = 0; f < fans.size(); ++f) {
        const Edge_entry& e1 = edges[fans[f].second];
        const Edge_entry& e2 = edges[fans[(f + 1) % fans.size()].first];
        tds.set_adjacency(e1.inf, e1.index, e2.inf, e2.index);
      }
    }
    i = j;
  }

  // Stars the TDS can walk: compare with the mesh's vertex degrees.
  std::vector<std::uint32_t> degree(nv, 0);
  for(const auto& T : mesh.tetrahedra)
    for(int i = 0; i < 4; ++i) ++degree[T[i]];
  C.pinched.assign(nv, 0);
  std::vector<Cell_handle> star;
  for(std::size_t v = 0; v < nv; ++v) {
    if(degree[v] == 0) { C.pinched[v] = 1; continue; }
    star.clear();
    C.star(C.vertices[v], star);
    std::uint32_t finite = 0;
    for(Cell_handle c : star) finite += !c->has_vertex(C.infinite);
    if(finite != degree[v]) C.pinched[v] = 1;
  }
}

/// Output index of each vertex of the complex: the vertices left (a contraction removes some, see
/// collapse_3.h), numbered in the order of their indices.
inline std::vector<std::uint32_t> improvement_output_indices_3(const Improvement_complex_3& C)
{
  std::vector<std::uint32_t> at(C.vertices.size(), Improvement_complex_3::infinite_id);
  std::uint32_t n = 0;
  for(std::size_t v = 0; v < C.vertices.size(); ++v)
    if(C.vertices[v] != Improvement_complex_3::Vertex_handle()) at[v] = n++;
  return at;
}

/// The points of the complex and one interface triangle per face between cells of different
/// labels (the pair rule of algorithm.md section 5: A meshed, A < B between two meshed materials;
/// normal from A to B), in a canonical order; no tetrahedra. Vertex indices are those of
/// `improvement_output_indices_3`.
inline Tetrahedral_mesh_3 improvement_complex_interfaces_3(const Improvement_complex_3& C,
                                                          const std::vector<std::uint32_t>& at)
{
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  Tetrahedral_mesh_3 mesh;
  for(std::size_t v = 0; v < C.vertices.size(); ++v)
    if(at[v] != Improvement_complex_3::infinite_id) mesh.points.push_back(C.vertices[v]->point());
  struct Tri { std::array<std::uint32_t, 3> v; std::array<std::uint32_t, 2> m; };
  std::vector<Tri> tris;
  for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) {
    Cell_handle c = it;
    if(c->has_vertex(C.infinite)) continue;
    for(int i = 0; i < 4; ++i) {
      Cell_handle n = c->neighbor(i);
      const std::uint32_t a = c->info(), b = n->info();
      if(a == b) continue;
      if(!n->has_vertex(C.infinite) && !(a < b)) continue;
      Tri t;
      for(int k = 0; k < 3; ++k) t.v[k] = at[c->vertex(improvement_face_3[i][k])->info()];
      // Rotate the smallest index first (orientation kept) for a canonical order.
      while(t.v[0] > t.v[1] || t.v[0] > t.v[2]) std::rotate(t.v.begin(), t.v.begin() + 1, t.v.end());
      t.m = {a, b};
      tris.push_back(t);
    }
  }
  std::sort(tris.begin(), tris.end(), [](const Tri& x, const Tri& y) { return x.v != y.v ? x.v < y.v : x.m < y.m; });
  for(const Tri& t : tris) {
    mesh.interface_triangles.push_back(t.v);
    mesh.triangle_materials.push_back(t.m);
  }
  return mesh;
}

inline Tetrahedral_mesh_3 improvement_complex_interfaces_3(const Improvement_complex_3& C)
{
  return improvement_complex_interfaces_3(C, improvement_output_indices_3(C));
}

/// The mesh of the complex: its interfaces (`improvement_complex_interfaces_3`) and its finite
/// cells, in a canonical order.
inline Tetrahedral_mesh_3 improvement_complex_to_mesh_3(const Improvement_complex_3& C)
{
  typedef Improvement_complex_3::Cell_handle Cell_handle;
  const std::vector<std::uint32_t> at = improvement_output_indices_3(C);
  Tetrahedral_mesh_3 mesh = improvement_complex_interfaces_3(C, at);
  for(auto it = C.tds.cells_begin(); it != C.tds.cells_end(); ++it) {
    Cell_handle c = it;
    if(c->has_vertex(C.infinite)) continue;
    mesh.tetrahedra.push_back({at[c->vertex(0)->info()], at[c->vertex(1)->info()], at[c->vertex(2)->info()], at[c->vertex(3)->info()]});
    mesh.tetrahedron_materials.push_back(c->info());
  }
  // Canonical order (by sorted vertices), so that the output depends only on the final complex:
  // bucketed by the smallest vertex, each bucket sorted by the rest.
  const std::size_t nt = mesh.tetrahedra.size(), nv = mesh.points.size();
  std::vector<std::array<std::uint32_t, 4>> keys(nt);
  for(std::size_t t = 0; t < nt; ++t) {
    keys[t] = mesh.tetrahedra[t];
    std::sort(keys[t].begin(), keys[t].end());
  }
  std::vector<std::size_t> bucket;
  const std::vector<std::size_t> order = improvement_bucket_sort_3<std::size_t>(
      nv,
      [&](const auto& emit) {
        for(std::size_t t = 0; t < nt; ++t) emit(keys[t][0], t);
      },
      [&](std::size_t a, std::size_t b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; }, bucket);
  {
    std::vector<std::array<std::uint32_t, 4>> T(order.size());
    std::vector<std::uint32_t> M(order.size());
    for(std::size_t t = 0; t < order.size(); ++t) { T[t] = mesh.tetrahedra[order[t]]; M[t] = mesh.tetrahedron_materials[order[t]]; }
    mesh.tetrahedra.swap(T);
    mesh.tetrahedron_materials.swap(M);
  }
  return mesh;
}

} // namespace internal
} // namespace Labeled_dual_contouring
} // namespace CGAL

#endif // CGAL_LABELED_DUAL_CONTOURING_INTERNAL_IMPROVEMENT_TDS_CONVERSION_3_H
