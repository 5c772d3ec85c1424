// The Python module `hot._hot` (re-exported by the package `hot`, python/hot/__init__.py): thin bindings
// over the same library calls as the command line (apps/cli/*_command.cpp). No second implementation: every
// function here converts arrays, calls hot::…, converts back. The GIL is released around every call that
// does real work; hot::Error and its subclasses become hot.Error (a ValueError) and its subclasses, with the
// message the CLI prints after "hot: error: ".
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Sparse>

#include "hot/cgal/domain.hpp"
#include "hot/io/sizing.hpp"
#include "hot/cgal/triangulation.hpp"
#include "hot/core/dec.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/core/threads.hpp"
#include "hot/io/dual.hpp"
#include "hot/core/geometry.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/dual.hpp"
#include "hot/core/mesh_geometry.hpp"
#include "hot/core/stats.hpp"
#include "hot/optimize/meshing_job.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/weights.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A vector moved into a numpy array without a copy (the capsule owns it).
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), owner);
}

// A view of a mesh member: no copy, the Python Mesh object is the array's base (kept alive by it).
template <class T>
py::array_t<T> view(std::vector<T>& v, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(shape, v.data(), owner);
}

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::vector<double> points_from(const py::handle& obj, const char* name, int* columns) {
  DoubleArray a = DoubleArray::ensure(obj);
  if (!a) throw py::value_error(std::string(name) + ": expected an array of floats");
  if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
    throw py::value_error(std::string(name) + ": expected shape (n, 2) or (n, 3), got " + shape_string(a));
  *columns = int(a.shape(1));
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::vector<double> vector_from(const py::handle& obj, const char* name, py::ssize_t n) {
  DoubleArray a = DoubleArray::ensure(obj);
  if (!a) throw py::value_error(std::string(name) + ": expected an array of floats");
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",), got " + shape_string(a));
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::vector<int> simplices_from(const py::handle& obj, int* columns) {
  py::array raw = py::array::ensure(obj);
  if (!raw) throw py::value_error("simplices: expected an array of integers");
  if (raw.size() > 0 && !(raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u'))
    throw py::value_error("simplices: expected an integer array, got dtype " + std::string(py::str(raw.dtype())));
  auto a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (a.ndim() != 2 || (a.shape(1) != 3 && a.shape(1) != 4))
    throw py::value_error("simplices: expected shape (m, 3) (triangles) or (m, 4) (tetrahedra), got " +
                          shape_string(a));
  *columns = int(a.shape(1));
  std::vector<int> out(size_t(a.size()));
  const long long* p = a.data();
  for (size_t i = 0; i < out.size(); ++i) {
    if (p[i] < std::numeric_limits<int>::min() || p[i] > std::numeric_limits<int>::max())  // the rest: validate_mesh
      throw py::value_error("simplices: vertex index " + std::to_string(p[i]) + " out of range");
    out[i] = int(p[i]);
  }
  return out;
}

// Integers of an array of `columns` columns (0: one dimension), any number of rows; an empty array or None: none.
std::vector<int> ints_from(const py::handle& obj, const char* name, int columns) {
  if (obj.is_none()) return {};
  py::array raw = py::array::ensure(obj);
  if (!raw) throw py::value_error(std::string(name) + ": expected an array of integers");
  if (raw.size() == 0) return {};
  if (!(raw.dtype().kind() == 'i' || raw.dtype().kind() == 'u'))
    throw py::value_error(std::string(name) + ": expected an integer array, got dtype " +
                          std::string(py::str(raw.dtype())));
  auto a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (columns == 0 ? a.ndim() != 1 : a.ndim() != 2 || a.shape(1) != columns)
    throw py::value_error(std::string(name) + ": expected shape " +
                          (columns == 0 ? std::string("(k,)") : "(k, " + std::to_string(columns) + ")") + ", got " +
                          shape_string(a));
  std::vector<int> out(size_t(a.size()));
  for (size_t i = 0; i < out.size(); ++i) {
    const long long v = a.data()[i];
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      throw py::value_error(std::string(name) + ": " + std::to_string(v) + " out of range");
    out[i] = int(v);
  }
  return out;
}

// A property of one of the mesh's optional integer arrays (refs, boundary faces): a view, (0,) when absent; set
// from an array of the right size (checked with the mesh's own rules) or None / an empty array to remove it.
template <class Class>
void int_array_property(Class& cls, const char* name, std::vector<int> hot::Mesh::*field,
                        py::ssize_t (*rows)(const hot::Mesh&), int (*columns)(const hot::Mesh&), const char* doc) {
  cls.def_property(
      name,
      [field, rows, columns](py::object self) {
        auto& mesh = self.cast<hot::Mesh&>();
        std::vector<int>& v = mesh.*field;
        const int c = columns(mesh);
        const py::ssize_t r = v.empty() ? 0 : rows(mesh);
        if (c == 0) return view(v, {r}, self);
        return view(v, {r, c}, self);
      },
      [field, columns, name](hot::Mesh& mesh, const py::object& value) {
        hot::Mesh trial = mesh;
        trial.*field = ints_from(value, name, columns(mesh));
        const std::string problem = hot::optional_fields_problem(trial);
        if (!problem.empty()) throw py::value_error(std::string(name) + ": " + problem);
        mesh = std::move(trial);
      },
      doc);
}

hot::Mesh make_mesh(const py::handle& points, const py::handle& simplices, const py::object& weights, bool validate) {
  hot::Mesh mesh;
  int a = 0, s = 0;
  mesh.positions = points_from(points, "points", &a);
  mesh.simplices = simplices_from(simplices, &s);
  mesh.ambient_dim = a;
  mesh.dim = s - 1;
  const py::ssize_t n = py::ssize_t(mesh.positions.size()) / a;
  mesh.weights = weights.is_none() ? std::vector<double>(size_t(n), 0.0) : vector_from(weights, "weights", n);
  if (mesh.dim > mesh.ambient_dim)
    throw py::value_error("simplices: tetrahedra need 3D points, got points of shape (" + std::to_string(n) + ", 2)");
  if (validate) hot::validate_mesh(mesh, "mesh");
  return mesh;
}

// Meshes read from files or returned by the library may carry no weights: all zero.
hot::Mesh with_weights(hot::Mesh mesh) {
  if (mesh.weights.empty()) mesh.weights.assign(size_t(mesh.num_vertices()), 0.0);
  return mesh;
}

// stars={K: weight, ...} as parse_stars's spec "K:W,..." ("" for None).
std::string stars_spec(const std::optional<int>& star, const std::optional<std::map<int, double>>& stars) {
  if (star && stars) throw py::value_error("give star=K or stars={K: weight, ...}, not both");
  std::string spec;
  if (stars) {
    if (stars->empty()) throw hot::Error("--stars: no star has a positive weight in ''");
    for (const auto& [k, w] : *stars) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%d:%.17g", spec.empty() ? "" : ",", k, w);
      spec += buf;
    }
  }
  return spec;
}

hot::StarMix star_mix(const std::optional<int>& star, const std::optional<std::map<int, double>>& stars,
                      const std::string& energy, int dim) {
  hot::StarMix mix = hot::select_stars(star.value_or(-1), stars_spec(star, stars), dim);
  mix.energy = hot::parse_hot_energy(energy);
  return mix;
}

void check_k(const hot::Mesh& mesh, int k, int lo, int hi, const char* what) {
  if (k < lo || k > hi)
    throw py::value_error(std::string(what) + ": k = " + std::to_string(k) + " outside " + std::to_string(lo) + ".." +
                          std::to_string(hi) + " for a mesh of dimension " + std::to_string(mesh.dim));
}

// Eigen (column-major) -> scipy.sparse.csr_matrix.
py::object to_csr(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> r = A;
  r.makeCompressed();
  const auto nnz = r.nonZeros();
  std::vector<double> data(r.valuePtr(), r.valuePtr() + nnz);
  std::vector<int> indices(r.innerIndexPtr(), r.innerIndexPtr() + nnz);
  std::vector<int> indptr(r.outerIndexPtr(), r.outerIndexPtr() + r.rows() + 1);
  py::object csr = py::module_::import("scipy.sparse").attr("csr_matrix");
  return csr(py::make_tuple(to_numpy(std::move(data), {nnz}), to_numpy(std::move(indices), {nnz}),
                            to_numpy(std::move(indptr), {py::ssize_t(r.rows()) + 1})),
             "shape"_a = py::make_tuple(r.rows(), r.cols()));
}

struct Geometry {  // complex + primal-dual quantities of one mesh, for the DEC functions
  hot::Complex cx;
  hot::PrimalDual pd;
};
Geometry geometry(const hot::Mesh& mesh, bool primal_dual = true) {
  hot::validate_mesh(mesh, "mesh");
  Geometry g;
  g.cx = hot::build_complex(mesh);
  if (primal_dual) g.pd = hot::primal_dual_geometry(mesh, g.cx);
  return g;
}

std::unique_ptr<hot::Domain> domain_from(const py::object& domain, const hot::FeatureOptions& features = {}) {
  if (py::isinstance<py::str>(domain)) {
    const std::string spec = domain.cast<std::string>();
    py::gil_scoped_release release;
    return hot::make_domain(spec, features);
  }
  if (py::isinstance<hot::Mesh>(domain)) {
    const hot::Mesh& mesh = domain.cast<const hot::Mesh&>();
    if (mesh.ambient_dim != 3)
      throw py::value_error(
          "domain: a Mesh domain must be a closed triangle surface in R^3 or a tetrahedral mesh "
          "(for a planar region pass its boundary polygon as an (n, 2) array)");
    py::gil_scoped_release release;
    hot::validate_mesh(mesh, "mesh");
    return hot::make_surface_domain(mesh, "mesh", 0, features);
  }
  // A polygon: one (n, 2) array, or a list of them (the outer boundary and holes, even-odd rule).
  std::vector<py::object> loops;
  if (py::isinstance<py::list>(domain) || py::isinstance<py::tuple>(domain)) {
    for (auto item : domain) loops.push_back(py::reinterpret_borrow<py::object>(item));
    if (!loops.empty() && !py::isinstance<py::array>(loops.front()) && !py::isinstance<py::list>(loops.front()))
      throw py::value_error(
          "domain: expected \"disk\" | \"square\" | \"lshape\" | \"ball\" | \"box\" | a file name, "
          "an (n, 2) polygon array (or a list of loops), or a surface Mesh");
    // A list of coordinate pairs is one loop, a list of arrays several.
    if (!loops.empty() && py::array::ensure(loops.front()).ndim() == 1) loops = {domain};
  } else {
    loops = {domain};
  }
  std::vector<std::vector<double>> flat;
  for (const auto& loop : loops) {
    int columns = 0;
    std::vector<double> xy = points_from(loop, "domain polygon", &columns);
    if (columns != 2) throw py::value_error("domain polygon: expected shape (n, 2)");
    flat.push_back(std::move(xy));
  }
  // one loop: its vertices named by their row, from 0 as numpy and hot.Mesh's messages count (several loops keep
  // the library's "vertex K of loop L", both from 1, as the loop messages count them)
  hot::VertexNamer rows;
  if (flat.size() == 1) rows = [](int, int index) { return "vertex " + std::to_string(index); };
  py::gil_scoped_release release;
  return hot::make_polygon_domain(std::move(flat), "polygon", rows);
}

py::dict iteration_dict(const hot::IterationRecord& r) {
  return py::dict("iteration"_a = r.iteration, "phase"_a = hot::to_string(r.phase), "energy"_a = r.energy,
                  "gradient_norm"_a = r.gradient_norm, "step"_a = r.step, "accepted"_a = r.accepted,
                  "simplices"_a = r.simplices, "hidden"_a = r.hidden, "reprojected"_a = r.reprojected,
                  "moved"_a = r.moved, "move_ratio"_a = r.move_ratio, "rebuilds"_a = r.rebuilds, "kept"_a = r.kept,
                  "evaluations"_a = r.evaluations);
}

std::string mesh_repr(const hot::Mesh& m) {
  const char* kind = m.dim == 3 ? "tetrahedra" : m.is_surface() ? "surface triangles" : "triangles";
  return "<hot.Mesh: " + std::to_string(m.num_vertices()) + " vertices, " + std::to_string(m.num_simplices()) + " " +
         kind + " in R^" + std::to_string(m.ambient_dim) + ">";
}

// A size given as a number, a field spec, or None: make_sizing_field's spec ("%.17g": the same double).
std::string size_spec(const py::object& size) {
  if (size.is_none()) return "";
  if (py::isinstance<py::str>(size)) return size.cast<std::string>();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", size.cast<double>());
  return buf;
}

// The job's progress callback: with the GIL, Python's pending signals (Ctrl-C) and the user's callback; either
// stops the run (false), the exception kept in `pending`, a callback's False in `stopped_by_callback`.
std::function<bool(const hot::Progress&)> python_progress(const py::object& callback,
                                                          std::optional<py::error_already_set>& pending,
                                                          bool& stopped_by_callback) {
  return [&callback, &pending, &stopped_by_callback](const hot::Progress& p) {
    py::gil_scoped_acquire acquire;
    if (pending) return false;
    if (PyErr_CheckSignals() != 0) {
      pending.emplace();  // fetches the KeyboardInterrupt (or whatever the signal handler raised)
      return false;
    }
    if (callback.is_none()) return true;
    try {
      py::object r = callback(py::dict(
          "phase"_a = hot::to_string(p.phase), "iteration"_a = p.iteration, "phase_iteration"_a = p.phase_iteration,
          "energy"_a = p.energy, "measure"_a = p.measure_name, "value"_a = p.measure, "threshold"_a = p.threshold));
      stopped_by_callback = !r.is_none() && !r.cast<bool>();
    } catch (py::error_already_set& err) {
      pending.emplace(std::move(err));
    }
    return !stopped_by_callback && !pending;
  };
}

// hot.optimize: the meshing job (hot/optimize/meshing_job.hpp) with Python's arguments, run without the GIL;
// per iteration, with the GIL, Python's pending signals (Ctrl-C) and the user's callback, either of which stops
// the run with the best mesh so far (an exception, KeyboardInterrupt included, is re-raised with that result
// as its `result` attribute).
hot::OptimizeResult optimize(const py::object& domain, std::optional<int> vertices, const std::string& method,
                             std::optional<int> star, std::optional<std::map<int, double>> stars,
                             const std::string& energy, const std::string& variables, std::uint64_t seed,
                             std::optional<int> iterations, const std::string& init, std::optional<int> init_iterations,
                             double tolerance, const std::string& descent, const std::string& sampling,
                             bool fix_boundary, const py::object& points, const py::object& weights,
                             const py::object& callback, const py::object& size, double feature_angle,
                             const std::string& features, bool protect_features, bool refine,
                             const std::string& feature_fit, double exude) {
  hot::JobOptions job;
  job.features = {feature_angle, features, hot::parse_feature_fit(feature_fit)};
  if (py::isinstance<py::str>(domain))
    job.domain_spec = domain.cast<std::string>();
  else
    job.domain = domain_from(domain, job.features);
  job.size = size_spec(size);
  job.vertices = vertices;
  job.seed = seed;
  job.method = method, job.init = init, job.variables = variables, job.energy = energy;
  job.descent = descent, job.sampling = sampling;
  job.star = star.value_or(-1);
  job.stars = stars_spec(star, stars);
  job.iterations = iterations.value_or(-1), job.init_iterations = init_iterations.value_or(-1);
  job.tolerance = tolerance;
  job.fix_boundary = fix_boundary, job.protect_features = protect_features, job.refine = refine;
  job.exude_degrees = exude;
  if (!points.is_none()) {  // like --init-mesh: start from these vertices
    job.points = points_from(points, "points", &job.points_dim);
    if (!weights.is_none())
      job.weights = vector_from(weights, "weights", py::ssize_t(job.points.size()) / job.points_dim);
  }
  std::optional<py::error_already_set> pending;
  bool stopped_by_callback = false;
  job.progress = python_progress(callback, pending, stopped_by_callback);
  hot::OptimizeResult res;
  {
    py::gil_scoped_release release;
    res = std::move(hot::mesh_domain(job).run);
  }
  res.mesh = with_weights(std::move(res.mesh));
  res.initial_mesh = with_weights(std::move(res.initial_mesh));
  if (stopped_by_callback && res.stop == hot::StopReason::interrupted) res.stop_detail = "callback returned False";
  if (pending) {
    pending->value().attr("result") = py::cast(std::move(res));
    throw std::move(*pending);
  }
  return res;
}

// ---- errors ----
void register_errors(py::module_& m) {
  static py::exception<hot::Error> error(m, "Error", PyExc_ValueError);
  static py::exception<hot::InputError> input_error(m, "InputError", error.ptr());
  static py::exception<hot::GeometryError> geometry_error(m, "GeometryError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hot::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const hot::GeometryError& e) {
      PyErr_SetString(geometry_error.ptr(), e.what());
    } catch (const hot::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  error.doc() = "Bad input or a failed computation; a ValueError. str(e) is what `hot` prints after 'hot: error: '.";
  input_error.doc() = "Malformed or unreadable input file: 'FILE:LINE: what was expected'.";
  geometry_error.doc() = "Geometry the algorithms refuse (degenerate or inverted simplices, NaN coordinates, ...).";
}

// Pickling: (points, simplices, weights, vertex refs, simplex refs, boundary faces, boundary refs), copies; a
// 3-tuple (before the refs) is read too.
py::tuple mesh_state(const hot::Mesh& mesh) {
  const auto ints = [](const std::vector<int>& v) { return to_numpy(std::vector<int>(v), {py::ssize_t(v.size())}); };
  return py::make_tuple(to_numpy(std::vector<double>(mesh.positions), {mesh.num_vertices(), mesh.ambient_dim}),
                        to_numpy(std::vector<int>(mesh.simplices), {mesh.num_simplices(), mesh.simplex_size()}),
                        to_numpy(std::vector<double>(mesh.weights), {py::ssize_t(mesh.weights.size())}),
                        ints(mesh.vertex_refs), ints(mesh.simplex_refs), ints(mesh.boundary_faces),
                        ints(mesh.boundary_face_refs));
}

hot::Mesh mesh_from_state(const py::tuple& state) {
  if (state.size() != 3 && state.size() != 7) throw py::value_error("Mesh: bad pickle state");
  hot::Mesh mesh = make_mesh(state[0], state[1], state[2], false);
  if (state.size() == 7) {
    mesh.vertex_refs = ints_from(state[3], "vertex_refs", 0);
    mesh.simplex_refs = ints_from(state[4], "simplex_refs", 0);
    mesh.boundary_faces = ints_from(state[5], "boundary_faces", 0);
    mesh.boundary_face_refs = ints_from(state[6], "boundary_refs", 0);
  }
  return mesh;
}

// The mesh's refs and boundary faces as properties (int_array_property).
template <class Class>
void register_mesh_refs(Class& mesh_class) {
  int_array_property(
      mesh_class, "vertex_refs", &hot::Mesh::vertex_refs,
      [](const hot::Mesh& x) { return py::ssize_t(x.num_vertices()); }, [](const hot::Mesh&) { return 0; },
      "Vertex refs (Medit), (n,) int32 view; (0,) when the mesh has none.");
  int_array_property(
      mesh_class, "simplex_refs", &hot::Mesh::simplex_refs,
      [](const hot::Mesh& x) { return py::ssize_t(x.num_simplices()); }, [](const hot::Mesh&) { return 0; },
      "Refs of the top simplices (subdomains: Medit refs, Gmsh physical volumes / surfaces), (m,) int32 view; (0,) "
      "when the mesh has none.");
  int_array_property(
      mesh_class, "boundary_faces", &hot::Mesh::boundary_faces,
      [](const hot::Mesh& x) { return py::ssize_t(x.num_boundary_faces()); }, [](const hot::Mesh& x) { return x.dim; },
      "Faces one dimension lower (a tet mesh's boundary and interface triangles, a triangle mesh's boundary "
      "edges), (k, dim) int32 view of vertex indices; (0, dim) when the mesh lists none.");
  int_array_property(
      mesh_class, "boundary_refs", &hot::Mesh::boundary_face_refs,
      [](const hot::Mesh& x) { return py::ssize_t(x.num_boundary_faces()); }, [](const hot::Mesh&) { return 0; },
      "Refs of the boundary faces (boundary patches: Gmsh physical surfaces, the patch between feature curves), "
      "(k,) int32 view; (0,) when absent.");
}

// ---- Mesh ----
void register_mesh(py::module_& m) {
  auto mesh_class =
      py::class_<hot::Mesh>(m, "Mesh", R"doc(
A simplicial mesh with vertex weights (power(x) = |x - x_i|^2 - w_i).

Mesh(points, simplices, weights=None, validate=True)
  points     float array (n, 2) or (n, 3)
  simplices  int array (m, 3) (triangles: planar, or a surface in R^3) or (m, 4) (tetrahedra)
  weights    float array (n,), default zero
The arrays are copied in; the properties points, simplices and weights are numpy views of the mesh's
own memory (no copy; writing to them changes the mesh). validate=True checks the mesh as `hot` checks
a file (finite values, indices in range, no degenerate simplex) and raises hot.GeometryError otherwise.)doc")
          .def(py::init([](const py::object& points, const py::object& simplices, const py::object& weights,
                           bool validate) { return make_mesh(points, simplices, weights, validate); }),
               "points"_a, "simplices"_a, "weights"_a = py::none(), "validate"_a = true)
          .def_property(
              "points",
              [](py::object self) {
                auto& mesh = self.cast<hot::Mesh&>();
                return view(mesh.positions, {mesh.num_vertices(), mesh.ambient_dim}, self);
              },
              [](hot::Mesh& mesh, const py::object& value) {
                int a = 0;
                std::vector<double> p = points_from(value, "points", &a);
                if (a != mesh.ambient_dim || p.size() != mesh.positions.size())
                  throw py::value_error("points: expected shape (" + std::to_string(mesh.num_vertices()) + ", " +
                                        std::to_string(mesh.ambient_dim) + ")");
                mesh.positions = std::move(p);
              },
              "Vertex coordinates, (n, ambient_dim) float64 view.")
          .def_property(
              "weights",
              [](py::object self) {
                auto& mesh = self.cast<hot::Mesh&>();
                if (mesh.weights.empty()) mesh.weights.assign(size_t(mesh.num_vertices()), 0.0);
                return view(mesh.weights, {mesh.num_vertices()}, self);
              },
              [](hot::Mesh& mesh, const py::object& value) {
                mesh.weights = vector_from(value, "weights", mesh.num_vertices());
              },
              "Vertex weights, (n,) float64 view.")
          .def_property_readonly(
              "simplices",
              [](py::object self) {
                auto& mesh = self.cast<hot::Mesh&>();
                return view(mesh.simplices, {mesh.num_simplices(), mesh.simplex_size()}, self);
              },
              "Top simplices, (m, dim+1) int32 view (vertex indices).")
          .def_readonly("dim", &hot::Mesh::dim, "Intrinsic dimension of the top simplices (2 or 3).")
          .def_readonly("ambient_dim", &hot::Mesh::ambient_dim, "Dimension of the space of the vertices (2 or 3).")
          .def_property_readonly("num_vertices", &hot::Mesh::num_vertices)
          .def_property_readonly("num_simplices", &hot::Mesh::num_simplices)
          .def_property_readonly("is_surface", &hot::Mesh::is_surface, "A triangle surface in R^3.")
          .def(
              "copy", [](const hot::Mesh& mesh) { return hot::Mesh(mesh); }, "A deep copy.")
          .def("__copy__", [](const hot::Mesh& mesh) { return hot::Mesh(mesh); })
          .def(
              "__deepcopy__", [](const hot::Mesh& mesh, py::dict) { return hot::Mesh(mesh); }, "memo"_a)
          .def("problem", &hot::mesh_problem, "What is wrong with the mesh, or '' when it is usable.")
          .def("orient_positively", &hot::orient_positively,
               "Reorients the top simplices of a full-dimensional mesh so that every signed volume is positive; "
               "returns how many were flipped (surfaces: 0).")
          .def(py::pickle(&mesh_state, &mesh_from_state))
          .def("__repr__", &mesh_repr);
  register_mesh_refs(mesh_class);
}

// ---- triangulation ----
void register_triangulation(py::module_& m) {
  py::class_<hot::RegularTriangulation>(m, "RegularTriangulation",
                                        "The result of regular_triangulation: mesh (all input points, hidden ones "
                                        "referenced by no simplex), neighbors, hidden, original_index, new_index.")
      .def_readonly("mesh", &hot::RegularTriangulation::mesh)
      .def_property_readonly(
          "neighbors",
          [](const hot::RegularTriangulation& t) {
            std::vector<int> v = t.neighbors;
            return to_numpy(std::move(v), {t.mesh.num_simplices(), t.mesh.simplex_size()});
          },
          "neighbors[s, a]: the simplex across the facet of s opposite its local vertex a, -1 on the convex hull.")
      .def_property_readonly(
          "hidden",
          [](const hot::RegularTriangulation& t) {
            std::vector<int> v = t.hidden;
            return to_numpy(std::move(v), {py::ssize_t(t.hidden.size())});
          },
          "Vertices (new numbering) in no simplex: hidden by the power test, or duplicates.")
      .def_property_readonly(
          "original_index",
          [](const hot::RegularTriangulation& t) {
            std::vector<int> v = t.original_index;
            return to_numpy(std::move(v), {py::ssize_t(v.size())});
          },
          "original_index[new] = index of that vertex in the input arrays.")
      .def_property_readonly(
          "new_index",
          [](const hot::RegularTriangulation& t) {
            std::vector<int> v = t.new_index;
            return to_numpy(std::move(v), {py::ssize_t(v.size())});
          },
          "new_index[original] = its index in mesh.");

  m.def(
      "regular_triangulation",
      [](const py::object& points, const py::object& weights, bool spatial_sort) {
        int a = 0;
        std::vector<double> x = points_from(points, "points", &a);
        std::vector<double> w =
            weights.is_none() ? std::vector<double>() : vector_from(weights, "weights", py::ssize_t(x.size()) / a);
        py::gil_scoped_release release;
        hot::RegularTriangulation rt = hot::regular_triangulation(a, x, w, spatial_sort);
        rt.mesh = with_weights(std::move(rt.mesh));
        return rt;
      },
      "points"_a, "weights"_a = py::none(), "spatial_sort"_a = true,
      R"doc(The regular (weighted Delaunay) triangulation of weighted points in 2D or 3D (CGAL, exact predicates),
as `hot triangulate` builds it. points (n, 2|3), weights (n,) (default zero). With spatial_sort the
vertices are renumbered in Hilbert order (original_index maps back). Top simplices positively oriented.)doc");
}

// ---- statistics, energies ----
void register_statistics_and_energies(py::module_& m) {
  m.def(
      "_stats_json",
      [](const hot::Mesh& mesh, bool hot11, bool metrics, double far_fraction) {
        std::string json, warning;
        {
          py::gil_scoped_release release;
          hot::validate_mesh(mesh, "mesh");
          hot::StatsOptions so;
          so.hot11 = hot11;
          so.dec_metrics = metrics;
          so.far_fraction = far_fraction;
          const hot::MeshStats st = hot::mesh_stats(mesh, so);
          if (st.defects.any())
            warning = "mesh is not an embedding: " + st.defects.describe(mesh.dim) +
                      "; its volume and dual are not meaningful";
          json = hot::to_json(st).dump();
        }
        return py::make_tuple(json, warning);
      },
      "mesh"_a, "hot11"_a = false, "metrics"_a = false, "far_fraction"_a = 0.005,
      "The `hot stats --json` object as JSON text and a warning ('' when none); hot.stats parses it.");

  m.def(
      "energy",
      [](const hot::Mesh& mesh, std::optional<int> star, std::optional<std::map<int, double>> stars,
         const std::string& energy, bool grad, bool density) -> py::tuple {
        const hot::StarMix mix = star_mix(star, stars, energy, mesh.dim);
        hot::EnergyResult r;
        {
          py::gil_scoped_release release;
          hot::validate_mesh(mesh, "mesh");
          hot::EnergyOptions eo;
          eo.grad_positions = eo.grad_weights = grad;
          r = density ? hot::hot_density(mesh, mix, eo) : hot::hot_energy(mesh, mix, eo);
        }
        if (!grad) return py::make_tuple(r.energy, py::none(), py::none());
        const py::ssize_t n = mesh.num_vertices();
        return py::make_tuple(r.energy, to_numpy(std::move(r.grad_positions), {n, mesh.ambient_dim}),
                              to_numpy(std::move(r.grad_weights), {n}));
      },
      "mesh"_a, "star"_a = py::none(), "stars"_a = py::none(), "energy"_a = "hot22", "grad"_a = true,
      "density"_a = false,
      R"doc(The HOT energy of a star (star=k, default d) or a weighted combination (stars={k: w, ...}) on the mesh's
fixed connectivity: energy="hot22" (W2, Appendix A, plain sums) or "hot11" (W1, Appendix B); density=True
divides by |M| (with the gradient of the quotient). Returns (value, dE/dpoints (n, ambient_dim),
dE/dweights (n,)); the gradients are None when grad=False. The same call as `hot energy MESH --json --grad`.)doc");
}

// ---- primal-dual geometry: circumcentres, volumes, dual measures ----
void register_primal_dual_geometry(py::module_& m) {
  m.def(
      "cells",
      [](const hot::Mesh& mesh, int k) {
        check_k(mesh, k, 0, mesh.dim, "cells");
        Geometry g;
        {
          py::gil_scoped_release release;
          g = geometry(mesh, false);
        }
        return to_numpy(std::move(g.cx.cells[size_t(k)]), {g.cx.count(k), k + 1});
      },
      "mesh"_a, "k"_a,
      "The k-simplices of the mesh, (count, k+1) vertex indices (sorted for k < d; the top simplices as given): "
      "the order of every per-k-simplex array (dual_volumes, hodge_star, d, weighted_circumcenters).");
  m.def(
      "weighted_circumcenters",
      [](const hot::Mesh& mesh, std::optional<int> k_opt) {
        const int k = k_opt.value_or(mesh.dim);
        check_k(mesh, k, 0, mesh.dim, "weighted_circumcenters");
        std::vector<double> c;
        py::ssize_t count = 0;
        {
          py::gil_scoped_release release;
          hot::validate_mesh(mesh, "mesh");
          if (k == mesh.dim) {
            c = hot::weighted_circumcenters(mesh);
            count = mesh.num_simplices();
          } else {
            const hot::Complex cx = hot::build_complex(mesh);
            c = hot::subsimplex_circumcenters(mesh, cx, k);
            count = cx.count(k);
          }
        }
        return to_numpy(std::move(c), {count, mesh.ambient_dim});
      },
      "mesh"_a, "k"_a = py::none(),
      "Weighted circumcentre (Eq. 7) of every k-simplex (default: the top simplices), (count, ambient_dim), in "
      "cells(mesh, k) order.");
  m.def(
      "primal_volumes",
      [](const hot::Mesh& mesh, int k) {
        check_k(mesh, k, 0, mesh.dim, "primal_volumes");
        Geometry g;
        {
          py::gil_scoped_release release;
          g = geometry(mesh);
        }
        const py::ssize_t n = py::ssize_t(g.pd.primal_volume[size_t(k)].size());
        return to_numpy(std::move(g.pd.primal_volume[size_t(k)]), {n});
      },
      "mesh"_a, "k"_a, "|sigma| of every k-simplex (1 for vertices; signed for full-dimensional top simplices).");
  m.def(
      "dual_volumes",
      [](const hot::Mesh& mesh, int k) {
        check_k(mesh, k, 0, mesh.dim, "dual_volumes");
        Geometry g;
        {
          py::gil_scoped_release release;
          g = geometry(mesh);
        }
        const py::ssize_t n = py::ssize_t(g.pd.dual_volume[size_t(k)].size());
        return to_numpy(std::move(g.pd.dual_volume[size_t(k)]), {n});
      },
      "mesh"_a, "k"_a,
      "Signed |*sigma| of the dual cell of every k-simplex (power diagram; boundary cells closed by the "
      "circumcentres of boundary faces, the DEC convention; 1 for top simplices).");
}

// ---- DEC: exterior derivatives, Hodge stars, Laplacians ----
void register_dec(py::module_& m) {
  m.def(
      "hodge_star",
      [](const hot::Mesh& mesh, int k) {
        check_k(mesh, k, 0, mesh.dim, "hodge_star");
        Eigen::SparseMatrix<double> s;
        {
          py::gil_scoped_release release;
          s = hot::hodge_star(geometry(mesh).pd, k);
        }
        return to_csr(s);
      },
      "mesh"_a, "k"_a, "The diagonal Hodge star *k, (*k)_ii = |*sigma_i| / |sigma_i|, as a scipy.sparse.csr_matrix.");
  m.def(
      "d",
      [](const hot::Mesh& mesh, int k) {
        check_k(mesh, k, 0, mesh.dim - 1, "d");
        Eigen::SparseMatrix<double> s;
        {
          py::gil_scoped_release release;
          s = hot::exterior_derivative(geometry(mesh, false).cx, k);
        }
        return to_csr(s);
      },
      "mesh"_a, "k"_a,
      "The exterior derivative d_k (coboundary, entries +-1) from k- to (k+1)-cochains, (count(k+1), count(k)) "
      "scipy.sparse.csr_matrix; d(mesh, k+1) @ d(mesh, k) == 0.");
  m.def(
      "primal_laplacian",
      [](const hot::Mesh& mesh) {
        Eigen::SparseMatrix<double> s;
        {
          py::gil_scoped_release release;
          const Geometry g = geometry(mesh);
          s = hot::primal_laplacian(g.cx, g.pd);
        }
        return to_csr(s);
      },
      "mesh"_a,
      "Primal 0-form Laplacian d0^T *1 d0 (the weighted cotan Laplacian), n x n csr_matrix, zero row sums; its "
      "mass matrix is hodge_star(mesh, 0).");
  m.def(
      "dual_laplacian",
      [](const hot::Mesh& mesh) {
        Eigen::SparseMatrix<double> s;
        {
          py::gil_scoped_release release;
          const Geometry g = geometry(mesh);
          s = hot::dual_laplacian(g.cx, g.pd);
        }
        return to_csr(s);
      },
      "mesh"_a,
      "Dual 0-form Laplacian d_{d-1} (*_{d-1})^-1 d_{d-1}^T over the top simplices, with the ghost-vertex "
      "boundary terms on the diagonal, m x m csr_matrix.");
}

// ---- hot.dual: the dual cells as arrays (hot/core/dual.hpp) ----
void register_dual_cells(py::module_& m) {
  m.def(
      "dual",
      [](const hot::Mesh& input) {
        hot::DualCells c;
        {
          py::gil_scoped_release release;
          hot::validate_mesh(input, "mesh");
          hot::Mesh mesh = input;
          hot::orient_positively(mesh);  // the cells' orientation is read off positively oriented simplices
          c = hot::dual_cells(mesh, hot::build_complex(mesh));
        }
        const py::ssize_t np_ = c.num_points();
        std::vector<int> point_simplex;
        for (const auto& [k, id] : c.point_simplex) point_simplex.insert(point_simplex.end(), {k, id});
        const py::ssize_t ns = py::ssize_t(c.segments.size() / 2);
        return py::dict(
            "points"_a = to_numpy(std::move(c.points), {np_, c.ambient_dim}),
            "point_simplex"_a = to_numpy(std::move(point_simplex), {np_, 2}),
            "segments"_a = to_numpy(std::move(c.segments), {ns, 2}),
            "polygon_offsets"_a =
                to_numpy(std::vector<int>(c.polygon_offsets), {py::ssize_t(c.polygon_offsets.size())}),
            "polygon_points"_a = to_numpy(std::vector<int>(c.polygon_points), {py::ssize_t(c.polygon_points.size())}),
            "cell_offsets"_a = to_numpy(std::vector<int64_t>(c.cell_offsets), {py::ssize_t(c.cell_offsets.size())}),
            "cell_points"_a = to_numpy(std::vector<int>(c.cell_points), {py::ssize_t(c.cell_points.size())}));
      },
      "mesh"_a, R"doc(The weighted dual of the mesh as explicit cells (docs/dual.md; the files: write_dual), a dict of
arrays: points (P, ambient_dim: the weighted circumcentres of the top simplices, of the boundary k-simplices,
and the boundary vertices themselves), point_simplex (P, 2: (k, id) of the simplex each point is the centre of,
id in cells(mesh, k) order), segments (one per (d-1)-simplex, 2 point indices, oriented as the Hodge star),
polygon_offsets / polygon_points (3D: the polygon dual to each edge, counter-clockwise about it), cell_offsets /
cell_points (the cell of each vertex: 2D a polygon, counter-clockwise; 3D a polyhedron in VTK's face-stream
layout, faces outward). Their signed measures are dual_volumes(mesh, k).)doc");
}

// ---- hot.Geometry: the DEC quantities of one mesh, built once (hot::MeshGeometry) ----
void register_geometry_class(py::module_& m) {
  using hot::MeshGeometry;
  const auto k_of = [](MeshGeometry& g, int k, int hi, const char* what) {
    check_k(g.mesh(), k, 0, hi < 0 ? g.mesh().dim : hi, what);
  };
  py::class_<MeshGeometry>(m, "Geometry", R"doc(
Geometry(mesh): the complex and the primal-dual quantities of a mesh, built on first use and kept, so that
repeated DEC calls (hodge_star, d, the Laplacians, volumes) do not rebuild them as the module functions do.
The mesh is copied in (a later change to the original is not seen).)doc")
      .def(py::init([](const hot::Mesh& mesh) {
             hot::validate_mesh(mesh, "mesh");
             return std::make_unique<MeshGeometry>(mesh);
           }),
           "mesh"_a)
      .def_property_readonly(
          "mesh", [](MeshGeometry& g) { return g.mesh(); }, "A copy of the mesh.")
      .def(
          "cells",
          [k_of](MeshGeometry& g, int k) {
            k_of(g, k, -1, "cells");
            const hot::Complex& cx = g.complex();
            return to_numpy(std::vector<int>(cx.cells[size_t(k)]), {cx.count(k), k + 1});
          },
          "k"_a, "As hot.cells(mesh, k).")
      .def(
          "primal_volumes",
          [k_of](MeshGeometry& g, int k) {
            k_of(g, k, -1, "primal_volumes");
            const std::vector<double>& v = g.primal_dual().primal_volume[size_t(k)];
            return to_numpy(std::vector<double>(v), {py::ssize_t(v.size())});
          },
          "k"_a, "As hot.primal_volumes(mesh, k).")
      .def(
          "dual_volumes",
          [k_of](MeshGeometry& g, int k) {
            k_of(g, k, -1, "dual_volumes");
            const std::vector<double>& v = g.primal_dual().dual_volume[size_t(k)];
            return to_numpy(std::vector<double>(v), {py::ssize_t(v.size())});
          },
          "k"_a, "As hot.dual_volumes(mesh, k).")
      .def(
          "hodge_star",
          [k_of](MeshGeometry& g, int k) {
            k_of(g, k, -1, "hodge_star");
            return to_csr(hot::hodge_star(g.primal_dual(), k));
          },
          "k"_a, "As hot.hodge_star(mesh, k).")
      .def(
          "d",
          [k_of](MeshGeometry& g, int k) {
            k_of(g, k, g.mesh().dim - 1, "d");
            return to_csr(hot::exterior_derivative(g.complex(), k));
          },
          "k"_a, "As hot.d(mesh, k).")
      .def(
          "primal_laplacian",
          [](MeshGeometry& g) { return to_csr(hot::primal_laplacian(g.complex(), g.primal_dual())); },
          "As hot.primal_laplacian(mesh).")
      .def(
          "dual_laplacian", [](MeshGeometry& g) { return to_csr(hot::dual_laplacian(g.complex(), g.primal_dual())); },
          "As hot.dual_laplacian(mesh).")
      .def_property_readonly(
          "builds", [](const MeshGeometry& g) { return py::make_tuple(g.complex_builds(), g.primal_dual_builds()); },
          "(complex builds, primal-dual builds) so far: 1 each after any number of calls.");
}

// ---- weights ----
void register_weights(py::module_& m) {
  py::class_<hot::WeightResult>(m, "WeightResult", py::dynamic_attr(),
                                "The result of improve_weights: mesh (the input mesh with the new weights), weights, "
                                "energy_before, energy_after (of the energy optimised), iterations, method.")
      .def_property_readonly("weights",
                             [](const hot::WeightResult& r) {
                               std::vector<double> w = r.weights;
                               return to_numpy(std::move(w), {py::ssize_t(w.size())});
                             })
      .def_readonly("energy_before", &hot::WeightResult::energy_before)
      .def_readonly("energy_after", &hot::WeightResult::energy_after)
      .def_readonly("iterations", &hot::WeightResult::iterations)
      .def_readonly("method", &hot::WeightResult::method, "What ran: exact, local, lbfgs or lbfgs+keep-regular.")
      .def_readonly("keep_regular_forced", &hot::WeightResult::keep_regular_forced)
      .def_readonly("stopped", &hot::WeightResult::stopped, "Stopped early (Ctrl-C): the best weights so far.");
  m.def(
      "improve_weights",
      [](const hot::Mesh& input, std::optional<int> star, std::optional<std::map<int, double>> stars,
         const std::string& energy, const std::string& method, bool keep_regular, int iterations,
         const std::string& solver) {
        hot::Mesh mesh = with_weights(input);
        hot::WeightOptions wo;
        wo.mix = star_mix(star, stars, energy, mesh.dim);
        wo.method = hot::parse_weight_method(method);
        if (solver != "cg" && solver != "cholmod" && solver != "ldlt")
          throw py::value_error("solver: expected cg, cholmod or ldlt, got '" + solver + "'");
        wo.solver = solver == "cholmod" ? hot::SparseSolver::cholmod
                    : solver == "ldlt"  ? hot::SparseSolver::eigen_ldlt
                                        : hot::SparseSolver::conjugate_gradient;
        if (iterations <= 0) throw py::value_error("iterations: must be positive");
        wo.iterations = iterations;
        wo.keep_regular = keep_regular;
        // Ctrl-C stops the L-BFGS / keep-regular solvers (checked after every energy evaluation, with the
        // GIL): KeyboardInterrupt is raised with the best result so far as its `result` attribute.
        std::optional<py::error_already_set> pending;
        wo.progress = [&pending](int, double) {
          py::gil_scoped_acquire acquire;
          if (pending) return false;
          if (PyErr_CheckSignals() != 0) {
            pending.emplace();
            return false;
          }
          return true;
        };
        hot::WeightResult r;
        {
          py::gil_scoped_release release;
          hot::validate_mesh(mesh, "mesh");
          hot::check_mesh_for_weights(mesh, "mesh");
          r = hot::improve_weights(mesh, wo);
        }
        if (pending) {
          mesh.weights = r.weights;
          py::object partial = py::cast(std::move(r));
          partial.attr("mesh") = py::cast(std::move(mesh));
          pending->value().attr("result") = partial;
          throw std::move(*pending);
        }
        if (r.keep_regular_forced) {
          const std::string note = "stars below *" + std::to_string(mesh.dim) +
                                   " are unbounded below on a fixed connectivity: optimising with keep_regular=True";
          if (PyErr_WarnEx(PyExc_UserWarning, note.c_str(), 1) != 0) throw py::error_already_set();
        }
        mesh.weights = r.weights;
        py::object result = py::cast(std::move(r));
        result.attr("mesh") = py::cast(std::move(mesh));
        return result;
      },
      "mesh"_a, "star"_a = py::none(), "stars"_a = py::none(), "energy"_a = "hot22", "method"_a = "auto",
      "keep_regular"_a = false, "iterations"_a = 500, "solver"_a = "cg",
      R"doc(Improves the dual of a given mesh by optimising its vertex weights only (vertices and connectivity kept
exactly), as `hot weights` does: method "auto" (exact for *d-HOT_{2,2}, else lbfgs) | "exact" | "local" |
"lbfgs"; keep_regular keeps every interior signed dual edge >= 0 (forced, with a warning, for stars below
*d); solver (exact) "cg" | "cholmod" | "ldlt". Returns a WeightResult whose .mesh carries the new weights.
Ctrl-C stops lbfgs / keep_regular after the current evaluation: KeyboardInterrupt is raised with the best
weights so far as its `result` attribute.)doc");
}

// ---- optimisation ----
void register_optimize_result(py::module_& m) {
  py::class_<hot::OptimizeResult>(m, "OptimizeResult",
                                  "The result of optimize: mesh (the best mesh of the run), initial_mesh, history, "
                                  "stop, stop_reason, energies and counters.")
      .def_readonly("mesh", &hot::OptimizeResult::mesh, "The final (best) restricted regular triangulation.")
      .def_readonly("initial_mesh", &hot::OptimizeResult::initial_mesh)
      .def_property_readonly("original_index",
                             [](const hot::OptimizeResult& r) {
                               std::vector<int> v = r.original_index;
                               return to_numpy(std::move(v), {py::ssize_t(v.size())});
                             })
      .def_property_readonly("neighbors",
                             [](const hot::OptimizeResult& r) {
                               std::vector<int> v = r.neighbors;
                               return to_numpy(std::move(v), {r.mesh.num_simplices(), r.mesh.simplex_size()});
                             })
      .def_property_readonly(
          "history",
          [](const hot::OptimizeResult& r) {
            py::list rows;
            for (const auto& rec : r.history) rows.append(iteration_dict(rec));
            return rows;
          },
          "One dict per iteration (the rows of the report's \"iterations\").")
      .def_readonly("refined_vertices", &hot::OptimizeResult::refined_vertices,
                    "Vertices the refinement inserted (the last ones of mesh; original_index -1).")
      .def_readonly("refine_rounds", &hot::OptimizeResult::refine_rounds, "Refinement rounds kept.")
      .def_readonly("refine_rejected", &hot::OptimizeResult::refine_rejected,
                    "1 when a refinement round left the mesh worse and was undone (the refinement stopped there).")
      .def_readonly("initial_energy", &hot::OptimizeResult::initial_energy)
      .def_readonly("final_energy", &hot::OptimizeResult::final_energy)
      .def_property_readonly(
          "stop", [](const hot::OptimizeResult& r) { return std::string(hot::to_string(r.stop)); },
          "converged | iteration limit | interrupted | stalled")
      .def_property_readonly("stop_reason", &hot::describe_stop)
      .def_readonly("rebuilds", &hot::OptimizeResult::rebuilds)
      .def_readonly("kept", &hot::OptimizeResult::kept)
      .def_readonly("evaluations", &hot::OptimizeResult::evaluations)
      .def_property_readonly(
          "exudation",
          [](const hot::OptimizeResult& r) {
            py::dict d;
            d["slivers_before"] = r.exude.slivers_before, d["slivers_after"] = r.exude.slivers_after;
            d["vertices_reweighted"] = r.exude.pumped, d["vertices_moved"] = r.exude.moved;
            d["min_dihedral_before"] = r.exude.min_dihedral_before;
            d["min_dihedral_after"] = r.exude.min_dihedral_after, d["undone"] = r.exude.undone;
            return d;
          },
          "the sliver exudation (3D): slivers below the bound before / after, vertices reweighted / moved, the "
          "smallest dihedral angle before / after (degrees; the bound when there is none)")
      .def("__repr__", [](const hot::OptimizeResult& r) {
        return "<hot.OptimizeResult: " + mesh_repr(r.mesh) + ", " + std::to_string(r.history.size()) + " iterations, " +
               hot::describe_stop(r) + ">";
      });
}

void register_optimisation(py::module_& m) {
  register_optimize_result(m);

  m.def("optimize", &optimize, "domain"_a = "disk", "vertices"_a = py::none(), "method"_a = "hot",
        "star"_a = py::none(), "stars"_a = py::none(), "energy"_a = "hot22", "optimize"_a = "both", "seed"_a = 1,
        "iterations"_a = py::none(), "init"_a = "auto", "init_iterations"_a = py::none(),
        "tolerance"_a = hot::OptimizeOptions{}.relative_tolerance, "descent"_a = "lbfgs", "sampling"_a = "lattice",
        "fix_boundary"_a = false, "points"_a = py::none(), "weights"_a = py::none(), "callback"_a = py::none(),
        "size"_a = py::none(), "feature_angle"_a = 60.0, "features"_a = "", "protect_features"_a = false,
        "refine"_a = true, "feature_fit"_a = "auto", "exude"_a = hot::JobOptions{}.exude_degrees,
        R"doc(HOT mesh generation of a domain, as `hot optimize` runs it (Fig. 3): seeded samples, CVT (2D) / ODT (3D)
initialisation, then alternating L-BFGS steps in positions and weights minimising HOT/|M| of the star(s).

domain    "disk" | "square" | "lshape" | "ball" | "box" | a domain file (.poly, .xy, .off, .obj, .stl, .ply,
          .mesh), an (n, 2) polygon array (or a list of loops: outer boundary and holes), or a closed surface
          Mesh in R^3 (or a tetrahedral Mesh: the volume it fills)
vertices  number of vertices (sampled from the domain with `seed`; `sampling` lattice | random), unless
          `points` (and `weights`) give the start
method    "hot" | "cvt" | "odt";  init "auto" | "cvt" | "odt";  optimize "both" | "positions" | "weights"
star / stars / energy   as for energy();  iterations, init_iterations: caps (None: to convergence)
size      sizing field h: a number, an expression of x, y (z) ("0.02 + 0.04*min(1, sqrt((x-0.5)^2+y^2))"), or a
          background "bg.mesh" with sizes in "bg.sol"; without `vertices` (default 500) the field sets the count
feature_angle, features, protect_features   sharp features of surface domains, as hot optimize's
          --feature-angle (default 60), --features POLYLINES_FILE, --protect-features; features are always kept
feature_fit  "auto" | "chords" | "exact": curved feature polylines followed by chords, or exactly (a fixed
          vertex at every bend); auto: exact when that costs at most 1.5x the curve vertices (--feature-fit)
refine    (sampled domains) insert vertices at the middle of missing feature chain edges and of edges longer
          than 1.9 x the target size after the HOT phase, and optimise again (hot optimize's default; False:
          --no-refine, exactly `vertices` vertices); result.refined_vertices counts them
exude     (3D) exude the tetrahedra with a dihedral angle below this many degrees after the optimisation, by
          weights and small moves, where no tetrahedron around them becomes outcentred (hot optimize's --exude,
          default 10; 0: off); result.exudation says what it did
callback  called after every step (weight steps included) with {"phase", "iteration" (numbered through the
          whole run, as result.history), "phase_iteration", "energy", "measure" (the phase's convergence
          measure: "largest moves" or "relative decrease"), "value", "threshold" (the phase ends when value
          falls below it)}; returning False stops the run, which returns the best mesh so far
          (result.stop == "interrupted").
Ctrl-C stops the run after the current step: KeyboardInterrupt is raised with the best result so far as its
`result` attribute. Returns an OptimizeResult.)doc");
}

// ---- files ----
// The dual's files (hot/io/dual.hpp), as `hot dual` writes them.
void register_dual_files(py::module_& m) {
  m.def(
      "write_dual",
      [](const hot::Mesh& mesh, const std::string& out, const std::optional<std::vector<std::string>>& only, bool ascii,
         const std::string& mpas_boundary) {
        std::string parts;
        for (const std::string& p : only.value_or(std::vector<std::string>{})) parts += (parts.empty() ? "" : ",") + p;
        hot::DualExportOptions o = hot::parse_dual_parts(parts, ascii);
        o.mpas_boundary = hot::parse_mpas_boundary(mpas_boundary);
        hot::DualExportSummary s;
        {
          py::gil_scoped_release release;
          s = hot::write_dual(out, mesh, o);
        }
        py::list negative;
        for (int k = 0; k < mesh.dim; ++k) negative.append(s.negative_dual_volumes[k]);
        return py::dict("files"_a = s.files, "negative_dual_volumes"_a = negative, "mpas_skipped"_a = s.mpas_skipped);
      },
      "mesh"_a, "out"_a, "only"_a = py::none(), "ascii"_a = false, "mpas_boundary"_a = "culled",
      "Writes the weighted dual's files as `hot dual MESH -o OUT` does (OUT.cells.vtu, OUT.edges.vtu, OUT.faces.vtu, "
      "OUT.primal.vtu, OUT.dual.json, OUT.starK.mtx / OUT.dK.mtx, the power diagram OUT.v.*, OUT.mpas.nc; `only`: "
      "a list of 'vtu', 'json', 'mtx', 'voronoi', 'mpas'; `mpas_boundary`: 'culled' (MPAS-Tools' convention) or "
      "'closed', as hot dual --mpas-boundary), atomically as one unit. Returns {'files', "
      "'negative_dual_volumes' (per k < dim), 'mpas_skipped' (why no MPAS file, or '')}.");
  m.def(
      "write_mpas",
      [](const hot::Mesh& mesh, const std::string& path, const std::string& boundary) {
        const hot::MpasBoundary b = hot::parse_mpas_boundary(boundary);
        py::gil_scoped_release release;
        hot::write_mpas(path, mesh, b);
      },
      "mesh"_a, "path"_a, "boundary"_a = "culled",
      "Writes the MPAS mesh file (netCDF) of a planar triangle mesh's weighted dual at `path` (docs/dual.md); "
      "`boundary`: 'culled' (the complete cells of the interior vertices, the wall along their dual edges, as "
      "MPAS-Tools' cell culler leaves a mesh) or 'closed' (every vertex a cell, DEC-closed at the boundary).");
}

void register_files(py::module_& m) {
  m.def(
      "read",
      [](const std::string& path, const std::string& weights) {
        hot::ReadOptions ro;
        ro.weights_file = weights;
        py::gil_scoped_release release;
        return with_weights(hot::read_mesh(path, ro));
      },
      "path"_a, "weights"_a = "",
      "Reads a mesh by extension: .mesh (Medit, weights from a sibling .sol), .msh (Gmsh 4.1 / 2.2, ASCII or binary: "
      "physical tags as refs, NodeData 'weight'), .vtu (VTK XML: point data 'weight', cell data 'ref'), .off, .obj, "
      ".ply, .stl (ASCII, several solids, or binary), .node/.ele (`weights`: a .sol file overriding the sibling one). "
      "Refs and boundary faces come with the mesh (Mesh.simplex_refs, Mesh.boundary_faces). Raises hot.InputError "
      "'FILE:LINE: ...'.");
  m.def(
      "write",
      [](const hot::Mesh& mesh, const std::string& path,
         const std::optional<std::map<std::string, py::object>>& fields) {
        hot::CellFields cf;
        const bool given = fields.has_value();
        if (given)
          for (const auto& [name, values] : *fields)
            cf[name] = vector_from(values, ("field " + name).c_str(), mesh.num_simplices());
        py::gil_scoped_release release;
        hot::validate_mesh(mesh, "mesh");
        std::string ext = std::filesystem::path(path).extension().string();
        for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        // as `hot convert`: the per-simplex quality fields where the format carries them (.vtu)
        if (!given && ext == ".vtu") cf = hot::simplex_quality_fields(mesh);
        hot::write_mesh(path, mesh, cf);
      },
      "mesh"_a, "path"_a, "fields"_a = py::none(),
      "Writes a mesh by extension: .mesh (+ sibling .sol weights), .msh (NodeData 'weight', refs as physical "
      "groups with their names), .off (+ .sol), .vtu (point field 'weight', cell fields: `fields` {name: (m,) "
      "array}, default the quality fields of `hot convert`), .node/.ele. Atomic (temporary file, then rename).");

  register_dual_files(m);
  m.def(
      "_measure_features_json",
      [](const py::object& domain_spec, const hot::Mesh& mesh, double feature_angle, const std::string& features) {
        hot::FeatureOptions fo;
        fo.angle = feature_angle;
        fo.curves_file = features;
        const std::unique_ptr<hot::Domain> domain = domain_from(domain_spec, fo);
        py::gil_scoped_release release;
        hot::validate_mesh(mesh, "mesh");
        return hot::to_json(hot::measure_features(*domain, mesh), mesh).dump();
      },
      "domain"_a, "mesh"_a, "feature_angle"_a = 60.0, "features"_a = "",
      "The report's \"features\" object as JSON text; hot.measure_features parses it.");
  m.def(
      "_measure_sizing_json",
      [](const hot::Mesh& mesh, const py::object& size, int bands) {
        if (bands < 1) throw py::value_error("bands: at least 1");
        std::unique_ptr<hot::SizingField> sizing =
            py::isinstance<py::str>(size) ? hot::make_sizing_field(size.cast<std::string>(), mesh.ambient_dim)
                                          : hot::make_uniform_sizing(mesh.ambient_dim, size.cast<double>());
        py::gil_scoped_release release;
        hot::validate_mesh(mesh, "mesh");
        return hot::to_json(hot::measure_sizing(mesh, *sizing, bands), *sizing).dump();
      },
      "mesh"_a, "size"_a, "bands"_a = 5, "The report's \"sizing\" object as JSON text; hot.measure_sizing parses it.");
}

}  // namespace

PYBIND11_MODULE(_hot, m) {
  m.doc() = "Hodge-optimized triangulations (bindings of the hot C++ library; see the package hot).";

  register_errors(m);
  register_mesh(m);
  register_triangulation(m);
  register_statistics_and_energies(m);
  register_primal_dual_geometry(m);
  register_dec(m);
  register_geometry_class(m);
  register_dual_cells(m);
  register_weights(m);
  register_optimisation(m);
  register_files(m);
  m.def("simd_kernel", &hot::hot22_simd_kernel, "The instruction set of the packed HOT_{2,2} kernel on this machine.");
  m.def("set_threads", &hot::set_threads, py::arg("n"),
        "At most n threads for hot's parallel loops from now on (0: every core). HOT_THREADS in the environment "
        "sets it when the module is imported. Results do not depend on it.");
  m.def("threads", &hot::threads, "The current limit of threads for hot's parallel loops.");
  hot::threads_from_environment();
  m.attr("__version__") = HOT_VERSION;
  // The public names live in the package hot (python/hot/__init__.py re-exports them): tracebacks, reprs and
  // pickles say hot.Mesh, hot.InputError.
  for (const char* name : {"Error", "InputError", "GeometryError", "Mesh", "Geometry", "RegularTriangulation",
                           "WeightResult", "OptimizeResult"})
    m.attr(name).attr("__module__") = "hot";
}
