// The power diagram in TetGen's / Triangle's `-v` file layout (dual_files.hpp). Indices are 0-based (as
// `tetgen -z`); values in the shortest text that reads back exactly. The weighted circumcentres are the library's;
// across a boundary facet TetGen writes a ray (-1 and the facet's outward unit normal), and so do we: these files
// describe the power diagram of the vertices, not the DEC-closed cells (those are in the VTU files).
#include <cmath>
#include <charconv>
#include <initializer_list>
#include <string>

#include "dual_files.hpp"

namespace hot::dual_detail {

namespace {

// "  x": two spaces and the shortest text that reads back as x.
void put_real(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out += "  ";
  out.append(buf, r.ptr);
}
void put(std::string& out, long long x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}
void put_ints(std::string& out, std::initializer_list<long long> xs) {
  for (long long x : xs) {
    out += "  ";
    put(out, x);
  }
}

// Outward unit normal of boundary facet `f` (vertices fv, dim of them) of top simplex t.
void outward_normal(const Mesh& mesh, int t, const int* fv, double* nrm) {
  const int d = mesh.dim;
  int other = -1;
  for (int a = 0; a <= d; ++a) {
    const int v = mesh.simplex(t)[a];
    bool in = false;
    for (int b = 0; b < d; ++b) in |= fv[b] == v;
    if (!in) other = v;
  }
  const double* a = mesh.point(fv[0]);
  const double* x = mesh.point(other);
  if (d == 2) {
    const double* b = mesh.point(fv[1]);
    nrm[0] = b[1] - a[1];
    nrm[1] = a[0] - b[0];
  } else {
    const double* b = mesh.point(fv[1]);
    const double* c = mesh.point(fv[2]);
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    nrm[0] = u[1] * w[2] - u[2] * w[1];
    nrm[1] = u[2] * w[0] - u[0] * w[2];
    nrm[2] = u[0] * w[1] - u[1] * w[0];
  }
  double dot = 0, len = 0;
  for (int c = 0; c < d; ++c) dot += nrm[c] * (x[c] - a[c]), len += nrm[c] * nrm[c];
  len = std::sqrt(len);
  const double s = (dot > 0 ? -1.0 : 1.0) / (len > 0 ? len : 1.0);
  for (int c = 0; c < d; ++c) nrm[c] *= s;
}

// .v.node: the weighted circumcentres of the top simplices.
std::string v_node(const Mesh& mesh, const PrimalDual& geom) {
  const int d = mesh.dim, m = mesh.num_simplices();
  std::string node;
  put(node, m);
  node += "  " + std::to_string(d) + "  0  0\n";
  for (int t = 0; t < m; ++t) {
    put(node, t);
    for (int c = 0; c < d; ++c) put_real(node, geom.circumcenters[size_t(d) * size_t(t) + size_t(c)]);
    node += '\n';
  }
  node += "# hot: weighted circumcentres (power-diagram vertices), one per top simplex\n";
  return node;
}

// .v.edge: one per facet, the two top simplices, or the one and a ray.
std::string v_edge(const Mesh& mesh, const Complex& cx, const DualCells& cells) {
  const int d = mesh.dim, nf = cx.count(d - 1);
  std::string edge;
  put(edge, nf);
  edge += "  0\n";
  for (int f = 0; f < nf; ++f) {
    const int p0 = cells.segments[2 * size_t(f)], p1 = cells.segments[2 * size_t(f) + 1];
    const auto& s0 = cells.point_simplex[size_t(p0)];
    const auto& s1 = cells.point_simplex[size_t(p1)];
    put(edge, f);
    if (s0[0] == d && s1[0] == d) {
      put_ints(edge, {s0[1], s1[1]});
      edge += '\n';
    } else {
      const int t = s0[0] == d ? s0[1] : s1[1];
      double nrm[3];
      outward_normal(mesh, t, cx.cells[size_t(d - 1)].data() + size_t(d) * size_t(f), nrm);
      put_ints(edge, {t, -1});
      for (int c = 0; c < d; ++c) put_real(edge, nrm[c] + 0.0);  // + 0.0: no "-0"
      edge += '\n';
    }
  }
  edge += "# hot: one power-diagram edge per " + std::string(d == 2 ? "edge" : "triangle") +
          " of the mesh; -1 and the outward unit normal: a ray across the boundary\n";
  return edge;
}

// .v.face (3D): one per mesh edge: its two vertices, then the v-edges around it counter-clockwise (a boundary
// edge: ... and -1 for the hull, as TetGen writes it).
std::string v_face(const Complex& cx, const DualCells& cells) {
  const int ne = cx.count(1);
  std::string face;
  put(face, ne);
  face += "  0\n";
  for (int e = 0; e < ne; ++e) {
    const int b = cells.polygon_triangle_offsets[size_t(e)], en = cells.polygon_triangle_offsets[size_t(e) + 1];
    const bool boundary = cx.boundary[1][size_t(e)];
    put(face, e);
    put_ints(face, {cx.cells[1][2 * size_t(e)], cx.cells[1][2 * size_t(e) + 1], en - b + (boundary ? 1 : 0)});
    for (int r = b; r < en; ++r) put_ints(face, {cells.polygon_triangles[size_t(r)]});
    if (boundary) face += "  -1";
    face += '\n';
  }
  face += "# hot: one power-diagram face per edge of the mesh: the cells (vertices) it separates, then its edges\n";
  return face;
}

// .v.cell (3D): one per vertex: the v-faces (mesh edges) around it, -1 for the hull at a boundary vertex.
std::string v_cell(const Complex& cx) {
  const int n = cx.count(0), ne = cx.count(1);
  std::vector<std::vector<int>> around(static_cast<size_t>(n));
  for (int e = 0; e < ne; ++e)
    for (int a = 0; a < 2; ++a) around[size_t(cx.cells[1][2 * size_t(e) + size_t(a)])].push_back(e);
  std::string cell;
  put(cell, n);
  cell += '\n';
  for (int v = 0; v < n; ++v) {
    const bool boundary = cx.boundary[0][size_t(v)];
    put(cell, v);
    put_ints(cell, {(long long)around[size_t(v)].size() + (boundary ? 1 : 0)});
    for (int e : around[size_t(v)]) put_ints(cell, {e});
    if (boundary) cell += "  -1";
    cell += '\n';
  }
  cell += "# hot: one power cell per vertex: its faces (edges of the mesh); -1: unbounded (a boundary vertex)\n";
  return cell;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> voronoi_files(const Mesh& mesh, const Complex& cx,
                                                               const PrimalDual& geom, const DualCells& cells) {
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back(".v.node", v_node(mesh, geom));
  files.emplace_back(".v.edge", v_edge(mesh, cx, cells));
  if (mesh.dim == 3) {
    files.emplace_back(".v.face", v_face(cx, cells));
    files.emplace_back(".v.cell", v_cell(cx));
  }
  return files;
}

}  // namespace hot::dual_detail
