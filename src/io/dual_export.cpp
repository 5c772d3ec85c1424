// The dual's files (include/hot/core/dual.hpp, docs/dual.md): VTU of the power cells and of the dual
// segments / polygons, the primal with per-simplex dual fields, a JSON of every k-simplex, Matrix Market
// Hodge stars and exterior derivatives, TetGen/Triangle `-v` Voronoi files, and the MPAS netCDF mesh
// (mpas_export.cpp). Every number comes from PrimalDual (the flag sums) and DualCells; nothing is
// recomputed here. All files are written as one unit (write_files_atomically).
#include <charconv>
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

}  // namespace

DualExportSummary write_dual(const std::string& out_name, const Mesh& input, const DualExportOptions& options) {
  validate_mesh(input, "dual");
  Mesh mesh = input;
  orient_positively(mesh);  // the cells' orientation is read off positively oriented simplices
  const int d = mesh.dim, amb = mesh.ambient_dim, n = mesh.num_vertices();
  const Complex cx = build_complex(mesh);
  const PrimalDual geom = primal_dual_geometry(mesh, cx);
  const DualCells cells = dual_cells(mesh, cx);
  const std::string base = base_name(out_name);
  const auto encoding = options.binary_vtu ? io_detail::VtuEncoding::zlib : io_detail::VtuEncoding::ascii;

  DualExportSummary summary;
  for (int k = 0; k < d; ++k)
    for (double x : geom.dual_volume[size_t(k)]) summary.negative_dual_volumes[k] += x < 0;

  std::vector<std::string> names;
  std::vector<std::string> contents;
  auto add = [&](std::string name, std::string content) {
    names.push_back(std::move(name));
    contents.push_back(std::move(content));
  };
  auto weight = [&](int v) { return mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v)]; };
  std::array<Eigen::VectorXd, 4> star;
  for (int k = 0; k <= d; ++k) star[size_t(k)] = hodge_star_diagonal(geom, k);

  if (options.vtu) {
    // Power cells.
    {
      VtuWriter vtu(encoding);
      vtu.set_points(cells.points, amb);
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
          int64_t p = b;
          const int nf = cells.cell_points[size_t(p++)];
          for (int f = 0; f < nf; ++f) {
            const int np = cells.cell_points[size_t(p++)];
            faces.emplace_back(cells.cell_points.begin() + p, cells.cell_points.begin() + p + np);
            p += np;
          }
          vtu.add_polyhedron(faces);
        }
        vertex_id.push_back(v);
        boundary.push_back(cx.boundary[0][size_t(v)]);
        dual_volume.push_back(geom.dual_volume[0][size_t(v)]);
        star0.push_back(star[0][v]);
        w.push_back(weight(v));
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
      add(base + ".cells.vtu", vtu.document(base + ".cells.vtu"));
    }
    // Dual segments of the (d-1)-simplices.
    {
      const int k = d - 1, count = cx.count(k);
      VtuWriter vtu(encoding);
      vtu.set_points(cells.points, amb);
      vtu.add_cells(VtuWriter::kLine, cells.segments, 2);
      std::vector<std::int32_t> id(static_cast<size_t>(count)), boundary(static_cast<size_t>(count));
      std::vector<std::int32_t> verts(cx.cells[size_t(k)].begin(), cx.cells[size_t(k)].end());
      for (int i = 0; i < count; ++i) id[size_t(i)] = i, boundary[size_t(i)] = cx.boundary[size_t(k)][size_t(i)];
      vtu.add_cell_data("primal_id", std::move(id));
      vtu.add_cell_data("primal_vertices", std::move(verts), k + 1);
      vtu.add_cell_data("dual_length", std::vector<double>(geom.dual_volume[size_t(k)]));
      vtu.add_cell_data(d == 2 ? "primal_length" : "primal_area", std::vector<double>(geom.primal_volume[size_t(k)]));
      vtu.add_cell_data("star" + std::to_string(k), std::vector<double>(star[size_t(k)].data(), star[size_t(k)].data() + count));
      vtu.add_cell_data("boundary", std::move(boundary));
      add(base + ".edges.vtu", vtu.document(base + ".edges.vtu"));
    }
    // 3D: dual polygons of the edges.
    if (d == 3) {
      const int count = cx.count(1);
      VtuWriter vtu(encoding);
      vtu.set_points(cells.points, amb);
      std::vector<std::int64_t> polygon;
      for (int e = 0; e < count; ++e) {
        polygon.assign(cells.polygon_points.begin() + cells.polygon_offsets[size_t(e)],
                       cells.polygon_points.begin() + cells.polygon_offsets[size_t(e) + 1]);
        vtu.add_polygon(polygon);
      }
      std::vector<std::int32_t> id(static_cast<size_t>(count)), boundary(static_cast<size_t>(count));
      for (int i = 0; i < count; ++i) id[size_t(i)] = i, boundary[size_t(i)] = cx.boundary[1][size_t(i)];
      vtu.add_cell_data("primal_id", std::move(id));
      vtu.add_cell_data("primal_vertices", std::vector<std::int32_t>(cx.cells[1].begin(), cx.cells[1].end()), 2);
      vtu.add_cell_data("dual_area", std::vector<double>(geom.dual_volume[1]));
      vtu.add_cell_data("primal_length", std::vector<double>(geom.primal_volume[1]));
      vtu.add_cell_data("star1", std::vector<double>(star[1].data(), star[1].data() + count));
      vtu.add_cell_data("boundary", std::move(boundary));
      add(base + ".faces.vtu", vtu.document(base + ".faces.vtu"));
    }
    // The primal with its per-simplex dual fields.
    {
      VtuWriter vtu(encoding);
      vtu.set_points(mesh.positions, amb);
      vtu.add_cells(d == 2 ? VtuWriter::kTriangle : VtuWriter::kTetra, mesh.simplices, d + 1);
      std::vector<double> w(static_cast<size_t>(n));
      for (int v = 0; v < n; ++v) w[size_t(v)] = weight(v);
      vtu.add_point_data("weight", std::move(w));
      vtu.add_point_data("dual_volume", std::vector<double>(geom.dual_volume[0]));
      vtu.add_point_data("star0", std::vector<double>(star[0].data(), star[0].data() + n));
      vtu.add_cell_data("circumcenter", positions3(geom.circumcenters, amb), 3);
      vtu.add_cell_data("circumcenter_barycentric", std::vector<double>(geom.circumcenter_barycentric), d + 1);
      vtu.add_cell_data("volume", std::vector<double>(geom.primal_volume[size_t(d)]));
      vtu.add_cell_data("star" + std::to_string(d),
                        std::vector<double>(star[size_t(d)].data(), star[size_t(d)].data() + mesh.num_simplices()));
      add(base + ".primal.vtu", vtu.document(base + ".primal.vtu"));
    }
  }

  if (options.json) {
    std::string js = "{\"format\":\"hot-dual\",\"version\":1,\"dim\":";
    append_int(js, d);
    js += ",\"ambient_dim\":";
    append_int(js, amb);
    js += ",\"volume\":";
    append_double(js, geom.volume);
    js += ",\"simplices\":[";
    for (int k = 0; k <= d; ++k) {
      if (k) js += ',';
      js += "\n{\"k\":";
      append_int(js, k);
      js += ",\"count\":";
      append_int(js, cx.count(k));
      js += ",\"vertices\":";
      append_array(js, cx.cells[size_t(k)], [](std::string& o, int x) { append_int(o, x); });
      const std::vector<double> cc = k == d ? geom.circumcenters : simplex_circumcenters(mesh, cx, k);
      js += ",\n\"circumcenters\":";
      append_array(js, cc, [](std::string& o, double x) { append_double(o, x); });
      js += ",\n\"primal_volume\":";
      append_array(js, geom.primal_volume[size_t(k)], [](std::string& o, double x) { append_double(o, x); });
      js += ",\n\"dual_volume\":";
      append_array(js, geom.dual_volume[size_t(k)], [](std::string& o, double x) { append_double(o, x); });
      js += ",\n\"star\":";
      const std::vector<double> s(star[size_t(k)].data(), star[size_t(k)].data() + star[size_t(k)].size());
      append_array(js, s, [](std::string& o, double x) { append_double(o, x); });
      js += ",\n\"boundary\":";
      append_array(js, cx.boundary[size_t(k)], [](std::string& o, char x) { append_int(o, x); });
      js += "}";
    }
    js += "]}\n";
    add(base + ".dual.json", std::move(js));
  }

  if (options.matrix_market) {
    for (int k = 0; k <= d; ++k)
      add(base + ".star" + std::to_string(k) + ".mtx",
          matrix_market(hodge_star(geom, k), "hot: diagonal Hodge star *" + std::to_string(k) +
                                                 " (|*s|/|s|), " + std::to_string(k) +
                                                 "-simplices in the order of the .dual.json"));
    for (int k = 0; k < d; ++k)
      add(base + ".d" + std::to_string(k) + ".mtx",
          matrix_market(exterior_derivative(cx, k), "hot: exterior derivative d" + std::to_string(k) + " (" +
                                                        std::to_string(k + 1) + "-simplices x " +
                                                        std::to_string(k) + "-simplices)"));
  }

  if (options.voronoi && amb == d) {
    for (auto& [name, content] : dual_detail::voronoi_files(mesh, cx, geom, cells)) add(base + name, std::move(content));
  }

  if (options.mpas) {
    if (d != 2 || amb != 2)
      summary.mpas_skipped = "the MPAS mesh is for planar triangle meshes";
    else if (!has_mpas_export())
      summary.mpas_skipped = "hot was built without netCDF (libnetcdf-dev)";
    else
      add(base + ".mpas.nc", dual_detail::mpas_file(mesh, cx, geom, cells));
  }

  std::vector<OutputFile> files;
  for (size_t i = 0; i < names.size(); ++i) files.push_back({names[i], contents[i]});
  write_files_atomically(files);
  summary.files = names;
  return summary;
}

}  // namespace hot
