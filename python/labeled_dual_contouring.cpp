// Copyright (c) 2026 The Labeled_dual_contouring authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Python module labeled_dual_contouring (pybind11). Axis order: a label array is indexed
// labels[z, y, x] (shape (nz, ny, nx), C order), which is the package's x-fastest layout byte for
// byte; spacing, origin and mesh points are (x, y, z). That is also the order SimpleITK's
// GetArrayFromImage and meshio's points use, so arrays pass through without transposes.

#include <CGAL/Labeled_dual_contouring/IO/read_label_image.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_2.h>
#include <CGAL/Labeled_dual_contouring/Labeled_image_3.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_2.h>
#include <CGAL/Labeled_dual_contouring/Mesh_statistics_3.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_2.h>
#include <CGAL/Labeled_dual_contouring/labeled_dual_contouring_3.h>
#include <CGAL/Labeled_dual_contouring/validate_tetrahedral_mesh_3.h>
#include <CGAL/Labeled_dual_contouring/validate_triangle_mesh_2.h>
#include <CGAL/Labeled_dual_contouring/version.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace py = pybind11;
namespace LDC = CGAL::Labeled_dual_contouring;

namespace {

// A numpy array that owns `v` (moved, not copied), shaped (v.size(), N) or (v.size(),) for N == 0.
template <class T, std::size_t N>
py::array owning_array(std::vector<std::array<T, N>>&& v)
{
  auto* p = new std::vector<std::array<T, N>>(std::move(v));
  py::capsule owner(p, [](void* q) { delete static_cast<std::vector<std::array<T, N>>*>(q); });
  return py::array_t<T>({py::ssize_t(p->size()), py::ssize_t(N)}, reinterpret_cast<const T*>(p->data()), owner);
}

template <class T>
py::array owning_array(std::vector<T>&& v, std::vector<py::ssize_t> shape)
{
  auto* p = new std::vector<T>(std::move(v));
  py::capsule owner(p, [](void* q) { delete static_cast<std::vector<T>*>(q); });
  return py::array_t<T>(shape, p->data(), owner);
}

template <class T>
py::array owning_array(std::vector<T>&& v)
{
  const py::ssize_t n = py::ssize_t(v.size());
  return owning_array(std::move(v), {n});
}

py::object json_loads(const std::string& s) { return py::module_::import("json").attr("loads")(s); }

template <std::size_t D>
std::array<double, D> triple(const std::vector<double>& v, const char* what)
{
  if(v.size() != D && !(D == 2 && v.size() == 3))
    throw py::value_error(std::string(what) + " needs " + std::to_string(D) + " values (x, y" + (D == 3 ? ", z)" : ")") +
                          ", got " + std::to_string(v.size()));
  std::array<double, D> a;
  for(std::size_t d = 0; d < D; ++d) a[d] = v[d];
  return a;
}

// The labels as one of the three unsigned widths, C contiguous. Unsigned arrays of those widths
// pass unchanged; other integer (and bool) arrays are range-checked and narrowed, floats refused.
py::array label_array(const py::handle& obj, int ndim)
{
  py::array a = py::array::ensure(obj);
  if(!a) throw py::type_error("labels must be a numpy array");
  if(a.ndim() != ndim)
    throw py::value_error("labels must be a " + std::to_string(ndim) + "D array (got " + std::to_string(a.ndim()) +
                          "D)");
  const py::dtype dt = a.dtype();
  const char kind = dt.kind();
  if(kind != 'u' && kind != 'i' && kind != 'b')
    throw py::type_error("labels must be an integer array (got " + py::str(py::handle(dt)).cast<std::string>() + ")");
  for(py::ssize_t k = 0; k < a.ndim(); ++k)
    if(a.shape(k) == 0) throw py::value_error("labels: every dimension must be positive");
  if(kind == 'u' && (dt.itemsize() == 1 || dt.itemsize() == 2 || dt.itemsize() == 4))
    return py::module_::import("numpy").attr("ascontiguousarray")(a);
  const py::int_ lo(a.attr("min")()), hi(a.attr("max")());
  if(lo < py::int_(0)) throw py::value_error("labels must not be negative (found " + py::str(py::handle(lo)).cast<std::string>() + ")");
  if(hi >= py::int_(0xFFFFFFFFull))
    throw py::value_error("label " + py::str(py::handle(hi)).cast<std::string>() + " does not fit (labels below 4294967295)");
  const char* type = hi < py::int_(256) ? "uint8" : hi < py::int_(65536) ? "uint16" : "uint32";
  return py::module_::import("numpy").attr("ascontiguousarray")(a, py::arg("dtype") = type);
}

template <class F>
auto visit_labels_3(const py::array& a, const std::array<double, 3>& spacing, const std::array<double, 3>& origin,
                    const F& f)
{
  const std::size_t nz = std::size_t(a.shape(0)), ny = std::size_t(a.shape(1)), nx = std::size_t(a.shape(2));
  auto run = [&](auto tag) {
    typedef decltype(tag) T;
    LDC::Labeled_image_3<T> image(nx, ny, nz, spacing, origin);
    std::memcpy(image.data().data(), a.data(), image.data().size() * sizeof(T));
    return f(image);
  };
  switch(a.dtype().itemsize()) {
  case 1: return run(std::uint8_t());
  case 2: return run(std::uint16_t());
  default: return run(std::uint32_t());
  }
}

template <class F>
auto visit_labels_2(const py::array& a, const std::array<double, 2>& spacing, const std::array<double, 2>& origin,
                    const F& f)
{
  const std::size_t ny = std::size_t(a.shape(0)), nx = std::size_t(a.shape(1));
  auto run = [&](auto tag) {
    typedef decltype(tag) T;
    LDC::Labeled_image_2<T> image(nx, ny, spacing, origin);
    std::memcpy(image.data().data(), a.data(), image.data().size() * sizeof(T));
    return f(image);
  };
  switch(a.dtype().itemsize()) {
  case 1: return run(std::uint8_t());
  case 2: return run(std::uint16_t());
  default: return run(std::uint32_t());
  }
}

// A 2D label array: (ny, nx), or a single-slice (1, ny, nx) as read_label_image returns for 2D files.
py::array label_array_2(const py::handle& obj)
{
  py::array a = py::array::ensure(obj);
  if(a && a.ndim() == 3 && a.shape(0) == 1) a = a[py::make_tuple(0)];
  return label_array(a, 2);
}

// A mesh array as C-contiguous values of T (converted when the user replaced it by another type).
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> as_rows(const py::array& a)
{
  auto r = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if(!r) throw py::type_error("mesh arrays must be numeric");
  return r;
}

template <class V, class A>
void copy_rows(V& out, const A& in)
{
  out.resize(std::size_t(in.shape(0)));
  if(!out.empty()) std::memcpy(out.data(), in.data(), out.size() * sizeof(out[0]));
}

struct Mesh_3
{
  py::array points, tetrahedra, tetrahedron_materials, interface_triangles, triangle_materials;
  py::object statistics = py::none();
  // What the mesh was made from, for check().
  std::array<std::size_t, 3> dimensions{};
  std::array<double, 3> spacing{}, origin{};
  std::size_t cell_size = 1;
  bool mesh_background = false, adaptive = false;

  LDC::Tetrahedral_mesh_3 to_cpp() const
  {
    LDC::Tetrahedral_mesh_3 m;
    auto P = as_rows<double>(points);
    auto T = as_rows<std::uint32_t>(tetrahedra);
    auto TM = as_rows<std::uint32_t>(tetrahedron_materials);
    auto F = as_rows<std::uint32_t>(interface_triangles);
    auto FM = as_rows<std::uint32_t>(triangle_materials);
    auto shaped = [](const py::array& x, py::ssize_t cols, const char* name) {
      if(x.ndim() != (cols ? 2 : 1) || (cols && x.shape(1) != cols))
        throw py::value_error(std::string("mesh.") + name + " has the wrong shape");
    };
    shaped(P, 3, "points");
    shaped(T, 4, "tetrahedra");
    shaped(TM, 0, "tetrahedron_materials");
    shaped(F, 3, "interface_triangles");
    shaped(FM, 2, "triangle_materials");
    if(TM.shape(0) != T.shape(0)) throw py::value_error("mesh.tetrahedron_materials and mesh.tetrahedra differ in length");
    if(FM.shape(0) != F.shape(0)) throw py::value_error("mesh.triangle_materials and mesh.interface_triangles differ in length");
    const double* p = P.data();
    for(py::ssize_t i = 0; i < P.shape(0); ++i) m.points.emplace_back(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    copy_rows(m.tetrahedra, T);
    copy_rows(m.tetrahedron_materials, TM);
    copy_rows(m.interface_triangles, F);
    copy_rows(m.triangle_materials, FM);
    return m;
  }

  py::object to_meshio(bool interfaces) const
  {
    py::module_ meshio = py::module_::import("meshio");
    py::list cells, material;
    cells.append(py::make_tuple("tetra", tetrahedra));
    material.append(tetrahedron_materials);
    py::dict cell_data;
    if(interfaces) {
      py::list side_b;
      side_b.append(tetrahedron_materials);
      cells.append(py::make_tuple("triangle", interface_triangles));
      material.append(triangle_materials[py::make_tuple(py::slice(py::none(), py::none(), py::none()), 0)]);
      side_b.append(triangle_materials[py::make_tuple(py::slice(py::none(), py::none(), py::none()), 1)]);
      cell_data["material_b"] = side_b;
    }
    cell_data["material"] = material;
    return meshio.attr("Mesh")(points, cells, py::arg("cell_data") = cell_data);
  }
};

struct Mesh_2
{
  py::array points, triangles, triangle_materials, interface_segments, segment_materials;
  py::object statistics = py::none();
  std::array<std::size_t, 2> dimensions{};
  std::array<double, 2> spacing{}, origin{};
  std::size_t cell_size = 1;
  bool mesh_background = false;

  LDC::Triangle_mesh_2 to_cpp() const
  {
    LDC::Triangle_mesh_2 m;
    auto P = as_rows<double>(points);
    auto T = as_rows<std::uint32_t>(triangles);
    auto TM = as_rows<std::uint32_t>(triangle_materials);
    auto S = as_rows<std::uint32_t>(interface_segments);
    auto SM = as_rows<std::uint32_t>(segment_materials);
    if(P.ndim() != 2 || P.shape(1) != 2 || T.ndim() != 2 || T.shape(1) != 3 || TM.ndim() != 1 ||
       TM.shape(0) != T.shape(0) || S.ndim() != 2 || S.shape(1) != 2 || SM.ndim() != 2 || SM.shape(1) != 2 ||
       SM.shape(0) != S.shape(0))
      throw py::value_error("the mesh's arrays have inconsistent shapes");
    const double* p = P.data();
    for(py::ssize_t i = 0; i < P.shape(0); ++i) m.points.emplace_back(p[2 * i], p[2 * i + 1]);
    copy_rows(m.triangles, T);
    copy_rows(m.triangle_materials, TM);
    copy_rows(m.interface_segments, S);
    copy_rows(m.segment_materials, SM);
    return m;
  }
};

Mesh_3 wrap(LDC::Tetrahedral_mesh_3&& m)
{
  Mesh_3 out;
  std::vector<double> xyz;
  xyz.reserve(3 * m.points.size());
  for(const auto& p : m.points) {
    xyz.push_back(p.x());
    xyz.push_back(p.y());
    xyz.push_back(p.z());
  }
  const py::ssize_t nv = py::ssize_t(m.points.size());
  m.points = {};
  out.points = owning_array(std::move(xyz), {nv, 3});
  out.tetrahedra = owning_array(std::move(m.tetrahedra));
  out.tetrahedron_materials = owning_array(std::move(m.tetrahedron_materials));
  out.interface_triangles = owning_array(std::move(m.interface_triangles));
  out.triangle_materials = owning_array(std::move(m.triangle_materials));
  return out;
}

Mesh_2 wrap(LDC::Triangle_mesh_2&& m)
{
  Mesh_2 out;
  std::vector<double> xy;
  xy.reserve(2 * m.points.size());
  for(const auto& p : m.points) {
    xy.push_back(p.x());
    xy.push_back(p.y());
  }
  const py::ssize_t nv = py::ssize_t(m.points.size());
  out.points = owning_array(std::move(xy), {nv, 2});
  out.triangles = owning_array(std::move(m.triangles));
  out.triangle_materials = owning_array(std::move(m.triangle_materials));
  out.interface_segments = owning_array(std::move(m.interface_segments));
  out.segment_materials = owning_array(std::move(m.segment_materials));
  return out;
}

py::dict statistics_2_dict(const LDC::Mesh_statistics_2& st)
{
  py::dict d;
  d["vertices"] = st.vertices;
  d["triangles"] = st.triangles;
  d["interface_segments"] = st.interface_segments;
  d["materials"] = st.materials;
  d["leaf_quads"] = st.leaf_quads;
  d["finest_leaf_quads"] = st.finest_leaf_quads;
  d["largest_leaf"] = st.coarsest_leaf_size;
  d["coarse_interface_leaves"] = st.coarse_interface_leaves;
  d["pad_cells"] = st.pad_cells;
  d["split_quads"] = st.split_quads;
  d["ambiguous_cells"] = st.ambiguous_cells();
  py::dict cases;
  for(std::size_t c = 0; c < LDC::number_of_quad_cases_2; ++c)
    cases[LDC::quad_case_name(LDC::Quad_case_2(c))] = st.cells_by_case[c];
  d["cells_by_case"] = cases;
  py::dict aspect;
  aspect["worst"] = st.worst_aspect_ratio;
  aspect["mean"] = st.mean_aspect_ratio;
  aspect["best"] = st.best_aspect_ratio;
  aspect["histogram"] = std::vector<std::size_t>(st.aspect_histogram.begin(), st.aspect_histogram.end());
  d["aspect_ratio"] = aspect;
  py::dict angle;
  angle["worst"] = st.worst_min_angle;
  angle["mean"] = st.mean_min_angle;
  d["min_angle_deg"] = angle;
  d["minimizers_reset"] = st.minimizers_reset;
  d["seconds"] = st.seconds;
  return d;
}

py::dict report_2_dict(const LDC::Triangle_mesh_2_report& r)
{
  auto topo = [](const std::vector<LDC::Material_topology_2>& v) {
    py::list l;
    for(const auto& t : v) {
      py::dict d;
      d["label"] = t.material;
      d["components"] = t.components;
      d["euler"] = t.euler_characteristic;
      l.append(d);
    }
    return l;
  };
  py::dict d;
  d["valid"] = r.ok();
  d["number_of_errors"] = r.number_of_errors;
  d["errors"] = r.errors;
  d["area"] = r.area;
  d["mesh_topology"] = topo(r.mesh_topology);
  d["reference_topology"] = topo(r.reference_topology);
  return d;
}

Mesh_3 mesh_3(const py::object& labels, const std::vector<double>& spacing, const std::vector<double>& origin,
              std::size_t cell_size, bool mesh_background, bool use_qef, double svd_threshold, bool parallel,
              int smoothing_iterations, bool adaptive, double tolerance, std::size_t max_cell_size, bool improve,
              double volume_tolerance)
{
  const py::array a = label_array(labels, 3);
  const auto sp = triple<3>(spacing, "spacing");
  const auto org = triple<3>(origin, "origin");
  if(cell_size == 0) throw py::value_error("cell_size must be positive");
  if(smoothing_iterations < 0) throw py::value_error("smoothing_iterations must not be negative");
  if(!(tolerance > 0)) throw py::value_error("tolerance must be positive (voxels)");
  if(!adaptive && max_cell_size != 0) throw py::value_error("max_cell_size does not apply to adaptive=False");
  if(!(volume_tolerance >= 0 && volume_tolerance < 1)) throw py::value_error("volume_tolerance must be in [0, 1)");
  auto np = LDC::parameters::cell_size(cell_size).mesh_background(mesh_background).use_qef(use_qef)
              .svd_threshold(svd_threshold).parallel(parallel).smoothing_iterations(smoothing_iterations)
              .improve_quality(improve).adaptive(adaptive);
  if(adaptive) np.approximation_error(tolerance).max_cell_size(max_cell_size).volume_tolerance(volume_tolerance);
  LDC::Mesh_statistics_3 st;
  np.statistics(&st);
  LDC::Tetrahedral_mesh_3 m = visit_labels_3(a, sp, org, [&](const auto& image) {
    py::gil_scoped_release release;
    return LDC::labeled_dual_contouring_3(image, np);
  });
  if(m.tetrahedra.empty()) throw py::value_error("nothing to mesh (only background)");
  std::ostringstream js;
  LDC::write_statistics_json(js, st);
  Mesh_3 out = wrap(std::move(m));
  out.statistics = json_loads(js.str());
  out.dimensions = {std::size_t(a.shape(2)), std::size_t(a.shape(1)), std::size_t(a.shape(0))};
  out.spacing = sp;
  out.origin = org;
  out.cell_size = cell_size;
  out.mesh_background = mesh_background;
  out.adaptive = adaptive;
  return out;
}

Mesh_2 mesh_2(const py::object& labels, const std::vector<double>& spacing, const std::vector<double>& origin,
              std::size_t cell_size, std::size_t max_cell_size, bool mesh_background, bool use_qef,
              double svd_threshold, bool parallel, double tolerance, bool improve)
{
  const py::array a = label_array_2(labels);
  const auto sp = triple<2>(spacing, "spacing");
  const auto org = triple<2>(origin, "origin");
  if(cell_size == 0) throw py::value_error("cell_size must be positive");
  if(!(tolerance > 0)) throw py::value_error("tolerance must be positive (pixels)");
  auto np = LDC::parameters::cell_size(cell_size).mesh_background(mesh_background).use_qef(use_qef)
              .svd_threshold(svd_threshold).parallel(parallel).approximation_error(tolerance).improve_quality(improve);
  if(max_cell_size != 0) {
    if(max_cell_size < cell_size)
      throw py::value_error("max_cell_size " + std::to_string(max_cell_size) + " is below cell_size " +
                            std::to_string(cell_size));
    np.max_cell_size(max_cell_size);
  }
  LDC::Mesh_statistics_2 st;
  np.statistics(&st);
  LDC::Triangle_mesh_2 m = visit_labels_2(a, sp, org, [&](const auto& image) {
    py::gil_scoped_release release;
    return LDC::labeled_dual_contouring_2(image, np);
  });
  if(m.triangles.empty()) throw py::value_error("nothing to mesh (only background)");
  Mesh_2 out = wrap(std::move(m));
  out.statistics = statistics_2_dict(st);
  out.dimensions = {std::size_t(a.shape(1)), std::size_t(a.shape(0))};
  out.spacing = sp;
  out.origin = org;
  out.cell_size = cell_size;
  out.mesh_background = mesh_background;
  return out;
}

py::object check_3(const Mesh_3& mesh, const py::object& labels)
{
  const py::array a = label_array(labels, 3);
  const std::array<std::size_t, 3> dims{std::size_t(a.shape(2)), std::size_t(a.shape(1)), std::size_t(a.shape(0))};
  if(dims != mesh.dimensions)
    throw py::value_error("labels of shape (" + std::to_string(dims[2]) + ", " + std::to_string(dims[1]) + ", " +
                          std::to_string(dims[0]) + ") but the mesh was made from (" +
                          std::to_string(mesh.dimensions[2]) + ", " + std::to_string(mesh.dimensions[1]) + ", " +
                          std::to_string(mesh.dimensions[0]) + ")");
  const LDC::Tetrahedral_mesh_3 m = mesh.to_cpp();
  const auto np = LDC::parameters::mesh_background(mesh.mesh_background).cell_size(mesh.cell_size).adaptive(mesh.adaptive);
  const std::string js = visit_labels_3(a, mesh.spacing, mesh.origin, [&](const auto& image) {
    py::gil_scoped_release release;
    return LDC::validate_tetrahedral_mesh_3(m, image, np).json();
  });
  return json_loads(js);
}

py::object check_2(const Mesh_2& mesh, const py::object& labels)
{
  const py::array a = label_array_2(labels);
  const std::array<std::size_t, 2> dims{std::size_t(a.shape(1)), std::size_t(a.shape(0))};
  if(dims != mesh.dimensions)
    throw py::value_error("labels of shape (" + std::to_string(dims[1]) + ", " + std::to_string(dims[0]) +
                          ") but the mesh was made from (" + std::to_string(mesh.dimensions[1]) + ", " +
                          std::to_string(mesh.dimensions[0]) + ")");
  const LDC::Triangle_mesh_2 m = mesh.to_cpp();
  const auto np = LDC::parameters::mesh_background(mesh.mesh_background).cell_size(mesh.cell_size);
  LDC::Triangle_mesh_2_report r = visit_labels_2(a, mesh.spacing, mesh.origin, [&](const auto& image) {
    py::gil_scoped_release release;
    return LDC::validate_triangle_mesh_2(m, image, np);
  });
  return report_2_dict(r);
}

py::object read_label_image(const std::string& path, py::object image_type)
{
  LDC::IO::Any_label_image_3 image;
  {
    py::gil_scoped_release release;
    image = LDC::IO::read_label_image(path);
  }
  return std::visit([&](auto& im) -> py::object {
    const auto d = im.dimensions();
    const auto sp = im.spacing(), org = im.origin();
    py::array labels =
      owning_array(std::move(im.data()), {py::ssize_t(d[2]), py::ssize_t(d[1]), py::ssize_t(d[0])});
    return image_type(labels, py::make_tuple(sp[0], sp[1], sp[2]), py::make_tuple(org[0], org[1], org[2]));
  }, image);
}

} // namespace

PYBIND11_MODULE(labeled_dual_contouring, m)
{
  m.doc() =
    "Topology-correct multi-material tetrahedral (3D) and triangle (2D) meshes of label images\n"
    "(labeled dual contouring, Zhang & Qian 2012).\n\n"
    "Axis order: label arrays are indexed labels[z, y, x] (shape (nz, ny, nx), C order, x fastest);\n"
    "spacing, origin and mesh points are (x, y, z). Voxel (i, j, k) = labels[k, j, i] has its centre\n"
    "at origin + (i, j, k) * spacing.";
  m.attr("__version__") = CGAL_LABELED_DUAL_CONTOURING_VERSION_STRING;
  m.attr("outside_label") = LDC::outside_label;

  py::register_exception<LDC::IO::Read_error>(m, "ReadError", PyExc_OSError);

  py::object image_type = py::module_::import("collections").attr("namedtuple")("Image", "labels spacing origin");
  image_type.attr("__module__") = "labeled_dual_contouring";
  image_type.attr("__doc__") = "A label image: labels[z, y, x] (numpy, uint8/16/32), spacing and origin (x, y, z).";
  m.attr("Image") = image_type;

  py::class_<Mesh_3>(m, "Mesh", "A conforming multi-material tetrahedral mesh (every tetrahedron positively oriented).")
    .def_readwrite("points", &Mesh_3::points, "(n, 3) float64 x, y, z")
    .def_readwrite("tetrahedra", &Mesh_3::tetrahedra, "(t, 4) uint32 vertex indices")
    .def_readwrite("tetrahedron_materials", &Mesh_3::tetrahedron_materials, "(t,) uint32 label of each tetrahedron")
    .def_readwrite("interface_triangles", &Mesh_3::interface_triangles, "(f, 3) uint32, normal from pair[0] to pair[1]")
    .def_readwrite("triangle_materials", &Mesh_3::triangle_materials,
                   "(f, 2) uint32 label pair (a, b): a < b, b = 0 against the background, outside_label on the box")
    .def_readonly("statistics", &Mesh_3::statistics, "the statistics of 'ldcmesh mesh --json', as a dict")
    .def_property_readonly("spacing", [](const Mesh_3& s) { return py::make_tuple(s.spacing[0], s.spacing[1], s.spacing[2]); })
    .def_property_readonly("origin", [](const Mesh_3& s) { return py::make_tuple(s.origin[0], s.origin[1], s.origin[2]); })
    .def("to_meshio", &Mesh_3::to_meshio, py::kw_only(), py::arg("interfaces") = false,
         "A meshio.Mesh: a 'tetra' block with cell data 'material'; with interfaces=True also a 'triangle'\n"
         "block, whose 'material' and 'material_b' are its label pair (for tetrahedra both are the label).")
    .def("__repr__", [](const Mesh_3& s) {
      return "<labeled_dual_contouring.Mesh: " + std::to_string(py::len(s.points)) + " points, " +
             std::to_string(py::len(s.tetrahedra)) + " tetrahedra, " + std::to_string(py::len(s.interface_triangles)) +
             " interface triangles>";
    });

  py::class_<Mesh_2>(m, "Mesh2D", "A conforming multi-material triangle mesh (every triangle counterclockwise).")
    .def_readwrite("points", &Mesh_2::points, "(n, 2) float64 x, y")
    .def_readwrite("triangles", &Mesh_2::triangles, "(t, 3) uint32")
    .def_readwrite("triangle_materials", &Mesh_2::triangle_materials, "(t,) uint32")
    .def_readwrite("interface_segments", &Mesh_2::interface_segments, "(s, 2) uint32")
    .def_readwrite("segment_materials", &Mesh_2::segment_materials, "(s, 2) uint32 label pair, pair[0] on the left")
    .def_readonly("statistics", &Mesh_2::statistics)
    .def("__repr__", [](const Mesh_2& s) {
      return "<labeled_dual_contouring.Mesh2D: " + std::to_string(py::len(s.points)) + " points, " +
             std::to_string(py::len(s.triangles)) + " triangles>";
    });

  m.def("read_label_image", [image_type](const std::string& path) { return read_label_image(path, image_type); },
        py::arg("path"),
        "Reads a label image (.nrrd .nhdr .nii .nii.gz .mha .mhd .inr .inr.gz .hdr .img .tif .tiff) into\n"
        "Image(labels, spacing, origin): labels[z, y, x] as uint8/16/32 (shape (nz, ny, nx); (1, ny, nx)\n"
        "for a 2D file), spacing and origin as (x, y, z). Raises ReadError (an OSError) with one line.");

  m.def("mesh", &mesh_3, py::arg("labels"), py::arg("spacing") = std::vector<double>{1, 1, 1},
        py::arg("origin") = std::vector<double>{0, 0, 0}, py::kw_only(), py::arg("cell_size") = 1,
        py::arg("mesh_background") = false, py::arg("use_qef") = true, py::arg("svd_threshold") = 0.1,
        py::arg("parallel") = true, py::arg("smoothing_iterations") = 0, py::arg("adaptive") = true,
        py::arg("tolerance") = 0.5, py::arg("max_cell_size") = 0, py::arg("improve") = false,
        py::arg("volume_tolerance") = 0.01,
        "Tetrahedral mesh of labels[z, y, x] (any non-negative integer array; label 0 is background unless\n"
        "mesh_background). spacing and origin are (x, y, z). adaptive (default True): the topology-safe\n"
        "adaptive octree (tolerance in voxels, max_cell_size 0 = no limit; a material of 1000 voxels or\n"
        "more off its voxel volume by more than volume_tolerance of it is meshed again with its\n"
        "interface cells at the finest level, 0 = no check); False: one cell per voxel,\n"
        "about 12 tetrahedra per voxel; improve: quality improvement\n"
        "(improve_tetrahedral_mesh_3). The GIL is released while meshing.");

  m.def("mesh_2d", &mesh_2, py::arg("labels"), py::arg("spacing") = std::vector<double>{1, 1},
        py::arg("origin") = std::vector<double>{0, 0}, py::kw_only(), py::arg("cell_size") = 1,
        py::arg("max_cell_size") = 0, py::arg("mesh_background") = false, py::arg("use_qef") = true,
        py::arg("svd_threshold") = 0.1, py::arg("parallel") = true, py::arg("tolerance") = 0.5,
        py::arg("improve") = false,
        "Triangle mesh of labels[y, x] (or a (1, ny, nx) slice). max_cell_size > cell_size coarsens\n"
        "the adaptive quadtree where no label's topology changes and the interface stays within\n"
        "tolerance pixels (RMS, default 0.5); 0 keeps the uniform grid. improve: quality improvement\n"
        "(improve_triangle_mesh_2: flips and smoothing; statistics['min_angle_deg'] says how far).");

  m.def("check", &check_3, py::arg("mesh"), py::arg("labels"),
        "Validates a Mesh against the labels it was made from (with its spacing, origin, cell_size and\n"
        "mesh_background): the report of 'ldcmesh check --json' as a dict; report['valid'] says it all.");
  m.def("check", &check_2, py::arg("mesh"), py::arg("labels"),
        "Validates a Mesh2D against its labels: dict with 'valid', 'errors', 'mesh_topology', 'reference_topology'.");
}
