// The dual's files (include/hot/core/dual.hpp, docs/dual.md): VTU of the power cells and of the dual
// segments / polygons, the primal with per-simplex dual fields, a JSON of every k-simplex, Matrix Market
// Hodge stars and exterior derivatives, TetGen/Triangle `-v` Voronoi files, and the MPAS netCDF mesh
// (mpas_export.cpp). Every number comes from PrimalDual (the flag sums) and DualCells; nothing is
// recomputed here. All files are written as one unit (write_files_atomically).
#include <array>
#include <charconv>
#include <functional>
#include <cstdio>
#include <cmath>
#include <string>
#include <vector>

#include "vtu_writer.hpp"
#include "dual_files.hpp"
#include "hot/core/dec.hpp"
#include "hot/io/dual.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"

namespace hot {

namespace {

using io_detail::VtuWriter;

void append_double(std::string& out, double x) {
  char buf[32];
  if (!std::isfinite(x)) {
    out += "null";  // JSON has no NaN (a degenerate boundary simplex's circumcentre)
    return;
  }
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}
void append_int(std::string& out, long long x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}
template <class T, class F>
void append_array(std::string& out, const std::vector<T>& v, F&& each) {
  out += '[';
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    each(out, v[i]);
  }
  out += ']';
}

std::string base_name(const std::string& out) {
  for (const char* ext : {".vtu", ".json"}) {
    const std::string e(ext);
    if (out.size() > e.size() && out.compare(out.size() - e.size(), e.size(), e) == 0)
      return out.substr(0, out.size() - e.size());
  }
  return out;
}

// Matrix Market, coordinate real general, 1-based, values in the shortest form that reads back exactly.
std::string matrix_market(const Eigen::SparseMatrix<double>& a, const std::string& comment) {
  std::string out = "%%MatrixMarket matrix coordinate real general\n% " + comment + "\n";
  append_int(out, a.rows());
  out += ' ';
  append_int(out, a.cols());
  out += ' ';
  append_int(out, a.nonZeros());
  out += '\n';
  // Row-major order of the entries (rows of the k+1-simplices / the diagonal), as readers expect to see them.
  Eigen::SparseMatrix<double, Eigen::RowMajor> r = a;
  for (int i = 0; i < r.outerSize(); ++i)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(r, i); it; ++it) {
      append_int(out, it.row() + 1);
      out += ' ';
      append_int(out, it.col() + 1);
      out += ' ';
      append_double(out, it.value());
      out += '\n';
    }
  return out;
}

std::vector<double> positions3(const std::vector<double>& p, int amb) {
  if (amb == 3) return p;
  std::vector<double> out;
  out.reserve(p.size() / size_t(amb) * 3);
  for (size_t i = 0; i < p.size(); i += size_t(amb)) {
    out.push_back(p[i]);
    out.push_back(amb > 1 ? p[i + 1] : 0.0);
    out.push_back(0.0);
  }
  return out;
}

// What every file of the dual is made of.
struct DualParts {
  const Mesh& mesh;
  const Complex& cx;
  const PrimalDual& geom;
  const DualCells& cells;
  std::array<Eigen::VectorXd, 4> star;
  io_detail::VtuEncoding encoding;
  double weight(int v) const { return mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v)]; }
  std::vector<double> star_values(int k, size_t count) const {
    return std::vector<double>(star[size_t(k)].data(), star[size_t(k)].data() + count);
  }
};

// The power cells: polygons (2D, surfaces) or polyhedra (3D).
std::string cells_vtu(const DualParts& p, const std::string& name) {
  const DualCells& cells = p.cells;
  const int d = p.mesh.dim, n = p.mesh.num_vertices();
  VtuWriter vtu(p.encoding);
  vtu.set_points(cells.points, p.mesh.ambient_dim);
  std::vector<std::int32_t> vertex_id, boundary, point_k, point_id;
  std::vector<double> dual_volume, star0, w;
  std::vector<std::vector<std::int64_t>> faces;
  std::vector<std::int64_t> polygon;
  for (int v = 0; v < n; ++v) {
    const int64_t b = cells.cell_offsets[size_t(v)], e = cells.cell_offsets[size_t(v) + 1];
    if (b == e) continue;  // an isolated vertex has no cell
    if (d == 2) {
      polygon.assign(cells.cell_points.begin() + b, cells.cell_points.begin() + e);
      vtu.add_polygon(polygon);
    } else {
      faces.clear();
      int64_t q = b;
      const int nf = cells.cell_points[size_t(q++)];
      for (int f = 0; f < nf; ++f) {
        const int np = cells.cell_points[size_t(q++)];
        faces.emplace_back(cells.cell_points.begin() + q, cells.cell_points.begin() + q + np);
        q += np;
      }
      vtu.add_polyhedron(faces);
    }
    vertex_id.push_back(v);
    boundary.push_back(p.cx.boundary[0][size_t(v)]);
    dual_volume.push_back(p.geom.dual_volume[0][size_t(v)]);
    star0.push_back(p.star[0][v]);
    w.push_back(p.weight(v));
  }
  for (const auto& ps : cells.point_simplex) {
    point_k.push_back(ps[0]);
    point_id.push_back(ps[1]);
  }
  vtu.add_cell_data("vertex_id", std::move(vertex_id));
  vtu.add_cell_data("dual_volume", std::move(dual_volume));
  vtu.add_cell_data("star0", std::move(star0));
  vtu.add_cell_data("weight", std::move(w));
  vtu.add_cell_data("boundary", std::move(boundary));
  vtu.add_point_data("circumcenter_of_dim", std::move(point_k));
  vtu.add_point_data("circumcenter_of_id", std::move(point_id));
  return vtu.document(name);
}

// The dual segments of the (d-1)-simplices.
std::string edges_vtu(const DualParts& p, const std::string& name) {
  const int d = p.mesh.dim, k = d - 1, count = p.cx.count(k);
  VtuWriter vtu(p.encoding);
  vtu.set_points(p.cells.points, p.mesh.ambient_dim);
  vtu.add_cells(VtuWriter::kLine, p.cells.segments, 2);
  std::vector<std::int32_t> id(static_cast<size_t>(count)), boundary(static_cast<size_t>(count));
  std::vector<std::int32_t> verts(p.cx.cells[size_t(k)].begin(), p.cx.cells[size_t(k)].end());
  for (int i = 0; i < count; ++i) id[size_t(i)] = i, boundary[size_t(i)] = p.cx.boundary[size_t(k)][size_t(i)];
  vtu.add_cell_data("primal_id", std::move(id));
  vtu.add_cell_data("primal_vertices", std::move(verts), k + 1);
  vtu.add_cell_data("dual_length", std::vector<double>(p.geom.dual_volume[size_t(k)]));
  vtu.add_cell_data(d == 2 ? "primal_length" : "primal_area", std::vector<double>(p.geom.primal_volume[size_t(k)]));
  vtu.add_cell_data("star" + std::to_string(k), p.star_values(k, size_t(count)));
  vtu.add_cell_data("boundary", std::move(boundary));
  return vtu.document(name);
}

// 3D: the dual polygons of the edges.
std::string faces_vtu(const DualParts& p, const std::string& name) {
  const int count = p.cx.count(1);
  VtuWriter vtu(p.encoding);
  vtu.set_points(p.cells.points, p.mesh.ambient_dim);
  std::vector<std::int64_t> polygon;
  for (int e = 0; e < count; ++e) {
    polygon.assign(p.cells.polygon_points.begin() + p.cells.polygon_offsets[size_t(e)],
                   p.cells.polygon_points.begin() + p.cells.polygon_offsets[size_t(e) + 1]);
    vtu.add_polygon(polygon);
  }
  std::vector<std::int32_t> id(static_cast<size_t>(count)), boundary(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) id[size_t(i)] = i, boundary[size_t(i)] = p.cx.boundary[1][size_t(i)];
  vtu.add_cell_data("primal_id", std::move(id));
  vtu.add_cell_data("primal_vertices", std::vector<std::int32_t>(p.cx.cells[1].begin(), p.cx.cells[1].end()), 2);
  vtu.add_cell_data("dual_area", std::vector<double>(p.geom.dual_volume[1]));
  vtu.add_cell_data("primal_length", std::vector<double>(p.geom.primal_volume[1]));
  vtu.add_cell_data("star1", p.star_values(1, size_t(count)));
  vtu.add_cell_data("boundary", std::move(boundary));
  return vtu.document(name);
}

// The primal mesh with its per-simplex dual fields.
std::string primal_vtu(const DualParts& p, const std::string& name) {
  const Mesh& mesh = p.mesh;
  const int d = mesh.dim, amb = mesh.ambient_dim, n = mesh.num_vertices();
  VtuWriter vtu(p.encoding);
  vtu.set_points(mesh.positions, amb);
  vtu.add_cells(d == 2 ? VtuWriter::kTriangle : VtuWriter::kTetra, mesh.simplices, d + 1);
  std::vector<double> w(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) w[size_t(v)] = p.weight(v);
  vtu.add_point_data("weight", std::move(w));
  vtu.add_point_data("dual_volume", std::vector<double>(p.geom.dual_volume[0]));
  vtu.add_point_data("star0", p.star_values(0, size_t(n)));
  vtu.add_cell_data("circumcenter", positions3(p.geom.circumcenters, amb), 3);
  vtu.add_cell_data("circumcenter_barycentric", std::vector<double>(p.geom.circumcenter_barycentric), d + 1);
  vtu.add_cell_data("volume", std::vector<double>(p.geom.primal_volume[size_t(d)]));
  vtu.add_cell_data("star" + std::to_string(d), p.star_values(d, size_t(mesh.num_simplices())));
  return vtu.document(name);
}

// Every k-simplex: vertices, circumcentre, primal and signed dual volume, Hodge star, boundary flag.
std::string dual_json(const DualParts& p) {
  const int d = p.mesh.dim;
  std::string js = "{\"format\":\"hot-dual\",\"version\":1,\"dim\":";
  append_int(js, d);
  js += ",\"ambient_dim\":";
  append_int(js, p.mesh.ambient_dim);
  js += ",\"volume\":";
  append_double(js, p.geom.volume);
  js += ",\"simplices\":[";
  auto doubles = [](std::string& o, double x) { append_double(o, x); };
  for (int k = 0; k <= d; ++k) {
    if (k) js += ',';
    js += "\n{\"k\":";
    append_int(js, k);
    js += ",\"count\":";
    append_int(js, p.cx.count(k));
    js += ",\"vertices\":";
    append_array(js, p.cx.cells[size_t(k)], [](std::string& o, int x) { append_int(o, x); });
    const std::vector<double> cc = k == d ? p.geom.circumcenters : simplex_circumcenters(p.mesh, p.cx, k);
    js += ",\n\"circumcenters\":";
    append_array(js, cc, doubles);
    js += ",\n\"primal_volume\":";
    append_array(js, p.geom.primal_volume[size_t(k)], doubles);
    js += ",\n\"dual_volume\":";
    append_array(js, p.geom.dual_volume[size_t(k)], doubles);
    js += ",\n\"star\":";
    append_array(js, p.star_values(k, size_t(p.star[size_t(k)].size())), doubles);
    js += ",\n\"boundary\":";
    append_array(js, p.cx.boundary[size_t(k)], [](std::string& o, char x) { append_int(o, x); });
    js += "}";
  }
  js += "]}\n";
  return js;
}

using AddFile = std::function<void(std::string, std::string)>;

// The Hodge stars and exterior derivatives in Matrix Market.
void matrix_market_files(const DualParts& p, const std::string& base, const AddFile& add) {
  const int d = p.mesh.dim;
  for (int k = 0; k <= d; ++k)
    add(base + ".star" + std::to_string(k) + ".mtx",
        matrix_market(hodge_star(p.geom, k), "hot: diagonal Hodge star *" + std::to_string(k) + " (|*s|/|s|), " +
                                                 std::to_string(k) + "-simplices in the order of the .dual.json"));
  for (int k = 0; k < d; ++k)
    add(base + ".d" + std::to_string(k) + ".mtx",
        matrix_market(exterior_derivative(p.cx, k), "hot: exterior derivative d" + std::to_string(k) + " (" +
                                                        std::to_string(k + 1) + "-simplices x " + std::to_string(k) +
                                                        "-simplices)"));
}

}  // namespace

DualExport make_dual_export(const std::string& out_name, const Mesh& input, const DualExportOptions& options) {
  validate_mesh(input, "dual");
  Mesh mesh = input;
  orient_positively(mesh);  // the cells' orientation is read off positively oriented simplices
  const int d = mesh.dim, amb = mesh.ambient_dim;
  const Complex cx = build_complex(mesh);
  const PrimalDual geom = primal_dual_geometry(mesh, cx);
  const DualCells cells = dual_cells(mesh, cx);
  const std::string base = base_name(out_name);
  DualParts parts{mesh,  cx, geom,
                  cells, {}, options.binary_vtu ? io_detail::VtuEncoding::zlib : io_detail::VtuEncoding::ascii};
  for (int k = 0; k <= d; ++k) parts.star[size_t(k)] = hodge_star_diagonal(geom, k);

  DualExportSummary summary;
  for (int k = 0; k < d; ++k)
    for (double x : geom.dual_volume[size_t(k)]) summary.negative_dual_volumes[k] += x < 0;

  std::vector<std::string> names;
  std::vector<std::string> contents;
  const AddFile add = [&](std::string name, std::string content) {
    names.push_back(std::move(name));
    contents.push_back(std::move(content));
  };
  if (options.vtu) {
    add(base + ".cells.vtu", cells_vtu(parts, base + ".cells.vtu"));
    add(base + ".edges.vtu", edges_vtu(parts, base + ".edges.vtu"));
    if (d == 3) add(base + ".faces.vtu", faces_vtu(parts, base + ".faces.vtu"));
    add(base + ".primal.vtu", primal_vtu(parts, base + ".primal.vtu"));
  }
  if (options.json) add(base + ".dual.json", dual_json(parts));
  if (options.matrix_market) matrix_market_files(parts, base, add);
  if (options.voronoi && amb == d) {
    for (auto& [name, content] : dual_detail::voronoi_files(mesh, cx, geom, cells))
      add(base + name, std::move(content));
  }
  if (options.mpas) {
    if (d != 2 || amb != 2)
      summary.mpas_skipped = "the MPAS mesh is for planar triangle meshes";
    else if (!has_mpas_export())
      summary.mpas_skipped = "hot was built without netCDF (libnetcdf-dev)";
    else {
      try {
        add(base + ".mpas.nc", dual_detail::mpas_file(mesh, cx, geom, cells, options.mpas_boundary));
      } catch (const GeometryError& e) {  // e.g. no interior vertex to make a culled mesh of: the other files
        summary.mpas_skipped = e.what();
      }
    }
  }

  summary.files = std::move(names);
  return {std::move(summary), std::move(contents)};
}

void write_dual_export(const DualExport& e) {
  std::vector<OutputFile> files;
  for (size_t i = 0; i < e.contents.size(); ++i) files.push_back({e.summary.files[i], e.contents[i]});
  write_files_atomically(files);
}

DualExportSummary write_dual(const std::string& out_name, const Mesh& mesh, const DualExportOptions& options) {
  const DualExport e = make_dual_export(out_name, mesh, options);
  write_dual_export(e);
  return e.summary;
}

DualExportOptions parse_dual_parts(const std::string& only, bool ascii) {
  DualExportOptions o;
  o.binary_vtu = !ascii;
  if (only.empty()) return o;
  o.vtu = o.json = o.matrix_market = o.voronoi = o.mpas = false;
  size_t start = 0;
  while (start <= only.size()) {
    const size_t comma = std::min(only.find(',', start), only.size());
    const std::string item = only.substr(start, comma - start);
    if (item == "vtu")
      o.vtu = true;
    else if (item == "json")
      o.json = true;
    else if (item == "mtx")
      o.matrix_market = true;
    else if (item == "voronoi")
      o.voronoi = true;
    else if (item == "mpas")
      o.mpas = true;
    else
      throw OptionError("unknown part '" + item + "' (expected vtu, json, mtx, voronoi, mpas)");
    start = comma + 1;
  }
  return o;
}

MpasBoundary parse_mpas_boundary(const std::string& name) {
  if (name == "culled") return MpasBoundary::culled;
  if (name == "closed") return MpasBoundary::closed;
  throw OptionError("unknown MPAS boundary '" + name + "' (expected culled or closed)");
}

void write_mpas(const std::string& path, const Mesh& input, MpasBoundary boundary) {
  validate_mesh(input, "mpas");
  if (input.dim != 2 || input.ambient_dim != 2) throw GeometryError("the MPAS mesh is for planar triangle meshes");
  if (!has_mpas_export()) throw Error("hot was built without netCDF (libnetcdf-dev): no MPAS export");
  Mesh mesh = input;
  orient_positively(mesh);
  const Complex cx = build_complex(mesh);
  const PrimalDual geom = primal_dual_geometry(mesh, cx);
  const DualCells cells = dual_cells(mesh, cx);
  write_file_atomically(path, dual_detail::mpas_file(mesh, cx, geom, cells, boundary));
}

}  // namespace hot
