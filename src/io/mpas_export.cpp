// The MPAS-style planar mesh (MPAS Mesh Specification 1.0) of a planar triangle mesh with its WEIGHTED dual:
// MPAS cells = our vertices (power cells), MPAS vertices = our triangles (weighted circumcentres), MPAS edges
// = our edges. Every metric is the library's: areaCell = signed |*v| (DEC-closed at the boundary), dvEdge =
// signed |*e|, dcEdge = |e|, areaTriangle = |t|, kiteAreasOnVertex = the signed area of the quadrilateral
// [c(t), c(e_j), v_j, c(e_j+1)] (the flag pieces of t in the cell of v_j), xEdge = the edge's weighted
// circumcentre (where the dual edge meets the primal edge's line). 1-based indices, 0 = none.
// Orderings (docs/dual.md): edgesOnCell counter-clockwise, verticesOnCell(j) the vertex between
// edgesOnCell(j) and edgesOnCell(j+1) (0 between the two boundary edges of a boundary cell); cellsOnEdge
// from cell 1 to cell 2 along the edge normal, verticesOnEdge along k x normal (as MPAS-Tools' converter
// orients them, swapping the cells when vertex 1 would be missing); cellsOnVertex(j) between
// edgesOnVertex(j) and edgesOnVertex(j+1), counter-clockwise; edgesOnEdge / weightsOnEdge: the TRiSK
// reconstruction weights of Thuburn et al. (2009), J. Comput. Phys. 228, from these areas.
// netCDF (libnetcdf-dev) writes the file in memory (nc_create_mem / nc_close_memio), so that write_dual can
// commit it with the other files atomically.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "dual_files.hpp"
#include "hot/core/error.hpp"

#ifdef HOT_HAVE_NETCDF
#include <netcdf.h>
#include <netcdf_mem.h>
#endif

namespace hot {

bool has_mpas_export() {
#ifdef HOT_HAVE_NETCDF
  return true;
#else
  return false;
#endif
}

namespace dual_detail {

#ifndef HOT_HAVE_NETCDF
std::string mpas_file(const Mesh&, const Complex&, const PrimalDual&, const DualCells&, MpasBoundary) {
  throw Error("MPAS export: hot was built without netCDF (libnetcdf-dev)");
}
#else

namespace {

void check(int status, const std::string& what) {
  if (status != NC_NOERR) throw Error("MPAS export: netCDF: " + what + ": " + nc_strerror(status));
}

double polygon_area(const std::vector<const double*>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const double* u = p[i];
    const double* v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - u[1] * v[0];
  }
  return a / 2;
}

}  // namespace

namespace {

// The edge of triangle t between its local vertices a and b, and the local index of vertex v in t.
struct TriangleEdges {
  const Mesh& mesh;
  const Complex& cx;
  int edge(int t, int a, int b) const {
    const int lo = std::min(a, b), hi = std::max(a, b);
    const int le = lo == 0 ? hi - 1 : 2;
    return cx.top_cells[1][size_t(3 * t + le)];
  }
  int local(int t, int v) const {
    for (int a = 0; a < 3; ++a)
      if (mesh.simplex(t)[a] == v) return a;
    return -1;
  }
};

// The MPAS mesh: connectivity (1-based, 0 = none) and metrics, per MPAS edge, vertex (our triangles) and cell
// (our vertices); cell_of / edge_of / vertex_of: the vertex, edge and triangle of the mesh each one is (0-based).
struct MpasMesh {
  int n = 0, ne = 0, m = 0, max_edges = 0;
  bool culled = false;    // the boundary vertices' cells left out (cull_boundary_cells)
  int mesh_vertices = 0;  // the mesh's
  std::vector<int> cell_of, edge_of, vertex_of;
  std::vector<double> area_cell, area_triangle;
  std::vector<double> edge_center;
  std::vector<int> cells_on_edge, vertices_on_edge;
  std::vector<double> dc, dv, angle;
  std::vector<int> cells_on_vertex, edges_on_vertex;
  std::vector<double> kites;
  std::vector<std::vector<int> > edges_on_cell, vertices_on_cell, cells_on_cell;  // edges_on_cell 0-based
  std::vector<int> n_edges_on_edge, edges_on_edge;
  std::vector<double> weights_on_edge;
};

void mpas_edges(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, const DualCells& cells, MpasMesh& out) {
  const int ne = out.ne;
  out.cells_on_edge.resize(size_t(2) * size_t(ne)), out.vertices_on_edge.resize(size_t(2) * size_t(ne));
  out.dc.resize(size_t(ne)), out.dv.resize(size_t(ne)), out.angle.resize(size_t(ne));
  for (int e = 0; e < ne; ++e) {
    int a = cx.cells[1][2 * size_t(e)], b = cx.cells[1][2 * size_t(e) + 1];
    const auto& s0 = cells.point_simplex[size_t(cells.segments[2 * size_t(e)])];      // right of a -> b
    const auto& s1 = cells.point_simplex[size_t(cells.segments[2 * size_t(e) + 1])];  // left of a -> b
    int right = s0[0] == 2 ? s0[1] + 1 : 0, left = s1[0] == 2 ? s1[1] + 1 : 0;
    if (right == 0) std::swap(a, b), right = left, left = 0;  // vertex 1 present, as MPAS-Tools orients them
    out.cells_on_edge[2 * size_t(e)] = a + 1;
    out.cells_on_edge[2 * size_t(e) + 1] = b + 1;
    out.vertices_on_edge[2 * size_t(e)] = right;
    out.vertices_on_edge[2 * size_t(e) + 1] = left;
    out.dc[size_t(e)] = geom.primal_volume[1][size_t(e)];
    out.dv[size_t(e)] = geom.dual_volume[1][size_t(e)];
    const double* pa = mesh.point(a);
    const double* pb = mesh.point(b);
    out.angle[size_t(e)] = std::atan2(pb[1] - pa[1], pb[0] - pa[0]);
  }
}

// MPAS vertices (our triangles): their cells, edges and kite areas.
void mpas_vertices(const Mesh& mesh, const PrimalDual& geom, const TriangleEdges& te, MpasMesh& out) {
  const int m = out.m;
  out.cells_on_vertex.resize(size_t(3) * size_t(m)), out.edges_on_vertex.resize(size_t(3) * size_t(m));
  out.kites.resize(size_t(3) * size_t(m));
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    const double* ct = geom.circumcenters.data() + 2 * size_t(t);
    for (int j = 0; j < 3; ++j) {
      const int prev = (j + 2) % 3, next = (j + 1) % 3;
      const int e_in = te.edge(t, prev, j), e_out = te.edge(t, j, next);
      out.cells_on_vertex[3 * size_t(t) + size_t(j)] = v[j] + 1;
      out.edges_on_vertex[3 * size_t(t) + size_t(j)] = e_in + 1;
      out.kites[3 * size_t(t) + size_t(j)] =
          polygon_area({ct, out.edge_center.data() + 2 * size_t(e_in), mesh.point(v[j]),
                        out.edge_center.data() + 2 * size_t(e_out)});
    }
  }
}

// MPAS cell v (our vertex v): its edges counter-clockwise, from the power cell's point sequence, the vertices
// between them and the cells across them.
void mpas_cell(int v, const Complex& cx, const DualCells& cells, const TriangleEdges& te, MpasMesh& out) {
  const int64_t b = cells.cell_offsets[size_t(v)], en = cells.cell_offsets[size_t(v) + 1];
  std::vector<int> tris;
  int first_edge = -1, last_edge = -1;
  for (int64_t p = b; p < en; ++p) {
    const auto& s = cells.point_simplex[size_t(cells.cell_points[size_t(p)])];
    if (s[0] == 2)
      tris.push_back(s[1]);
    else if (s[0] == 1)
      (first_edge < 0 ? first_edge : last_edge) = s[1];
  }
  if (tris.empty()) return;            // an isolated vertex: a cell without edges
  auto shared = [&](int t0, int t1) {  // the edge at v of both triangles
    const int i0 = te.local(t0, v);
    for (int o : {(i0 + 1) % 3, (i0 + 2) % 3}) {
      const int e = te.edge(t0, i0, o);
      const int i1 = te.local(t1, v);
      for (int o1 : {(i1 + 1) % 3, (i1 + 2) % 3})
        if (te.edge(t1, i1, o1) == e) return e;
    }
    throw GeometryError("MPAS export: the triangles around vertex " + std::to_string(v) + " are not a fan");
  };
  auto& E = out.edges_on_cell[size_t(v)];
  auto& V = out.vertices_on_cell[size_t(v)];
  const int r = int(tris.size());
  if (first_edge >= 0) {  // a boundary vertex
    E.push_back(first_edge);
    for (int j = 0; j + 1 < r; ++j) E.push_back(shared(tris[size_t(j)], tris[size_t(j) + 1]));
    E.push_back(last_edge);
    for (int t : tris) V.push_back(t + 1);
    V.push_back(0);
  } else {
    for (int j = 0; j < r; ++j) E.push_back(shared(tris[size_t((j + r - 1) % r)], tris[size_t(j)]));
    for (int t : tris) V.push_back(t + 1);
  }
  for (int e : E) {
    const int a = cx.cells[1][2 * size_t(e)], c = cx.cells[1][2 * size_t(e) + 1];
    out.cells_on_cell[size_t(v)].push_back((a == v ? c : a) + 1);
  }
  out.max_edges = std::max(out.max_edges, int(E.size()));
}

// TRiSK: edgesOnEdge, weightsOnEdge, from the cells' areas (area_cell); an edge with one cell (a wall of a culled
// mesh) gets the weights of that cell's side alone, as MPAS-Tools' converter gives them.
void trisk(MpasMesh& out) {
  const int ne = out.ne, max_edges2 = 2 * out.max_edges;
  out.n_edges_on_edge.assign(size_t(ne), 0);
  out.edges_on_edge.assign(size_t(ne) * size_t(max_edges2), 0);
  out.weights_on_edge.assign(size_t(ne) * size_t(max_edges2), 0.0);
  auto kite_of = [&](int tri1, int cell) {  // 1-based triangle, 0-based cell
    for (int j = 0; j < 3; ++j)
      if (out.cells_on_vertex[3 * size_t(tri1 - 1) + size_t(j)] == cell + 1)
        return out.kites[3 * size_t(tri1 - 1) + size_t(j)];
    return 0.0;
  };
  for (int e = 0; e < ne; ++e) {
    int count = 0;
    for (int side = 0; side < 2; ++side) {
      const int c = out.cells_on_edge[2 * size_t(e) + size_t(side)] - 1;
      if (c < 0) continue;
      const auto& E = out.edges_on_cell[size_t(c)];
      const auto& V = out.vertices_on_cell[size_t(c)];
      const int q = int(E.size());
      const int i0 = int(std::find(E.begin(), E.end(), e) - E.begin());
      double R = 0;
      for (int s = 1; s < q; ++s) {
        const int idx = (i0 + s) % q, e2 = E[size_t(idx)];
        const int shared_vertex = V[size_t((idx + q - 1) % q)];
        if (shared_vertex > 0) R += kite_of(shared_vertex, c) / out.area_cell[size_t(c)];
        const bool first = out.cells_on_edge[2 * size_t(e2)] == c + 1;
        const double sign = side == 0 ? (first ? 1.0 : -1.0) : (first ? -1.0 : 1.0);
        out.edges_on_edge[size_t(e) * size_t(max_edges2) + size_t(count)] = e2 + 1;
        out.weights_on_edge[size_t(e) * size_t(max_edges2) + size_t(count)] =
            sign * (0.5 - R) * out.dv[size_t(e2)] / out.dc[size_t(e)];
        ++count;
      }
    }
    out.n_edges_on_edge[size_t(e)] = count;
  }
}

MpasMesh mpas_mesh(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, const DualCells& cells) {
  MpasMesh out;
  out.n = cx.count(0), out.ne = cx.count(1), out.m = cx.count(2);
  out.edge_center = simplex_circumcenters(mesh, cx, 1);
  const TriangleEdges te{mesh, cx};
  mpas_edges(mesh, cx, geom, cells, out);
  mpas_vertices(mesh, geom, te, out);
  out.edges_on_cell.resize(size_t(out.n)), out.vertices_on_cell.resize(size_t(out.n)),
      out.cells_on_cell.resize(size_t(out.n));
  for (int v = 0; v < out.n; ++v) mpas_cell(v, cx, cells, te, out);
  if (out.max_edges == 0) throw GeometryError("MPAS export: the mesh has no edges");
  out.mesh_vertices = out.n;
  out.cell_of.resize(size_t(out.n)), out.edge_of.resize(size_t(out.ne)), out.vertex_of.resize(size_t(out.m));
  std::iota(out.cell_of.begin(), out.cell_of.end(), 0);
  std::iota(out.edge_of.begin(), out.edge_of.end(), 0);
  std::iota(out.vertex_of.begin(), out.vertex_of.end(), 0);
  out.area_cell = geom.dual_volume[0], out.area_triangle = geom.primal_volume[2];
  trisk(out);
  return out;
}

// An edge of the culled mesh from edge e of the full one (cells and vertices renumbered, 0 where left out),
// turned so that its cell 1 is kept (its normal, and so its tangent and vertices, reversed then).
void culled_edge(const MpasMesh& f, int e, const std::vector<int>& cell_new, const std::vector<int>& vertex_new,
                 MpasMesh& out) {
  int c[2], v[2];
  for (int k = 0; k < 2; ++k) {
    c[k] = cell_new[size_t(f.cells_on_edge[2 * size_t(e) + size_t(k)] - 1)];
    v[k] = vertex_new[size_t(f.vertices_on_edge[2 * size_t(e) + size_t(k)] - 1)];
  }
  double angle = f.angle[size_t(e)];
  if (c[0] == 0) {
    std::swap(c[0], c[1]), std::swap(v[0], v[1]);
    angle = angle > 0 ? angle - M_PI : angle + M_PI;
  }
  out.cells_on_edge.insert(out.cells_on_edge.end(), {c[0], c[1]});
  out.vertices_on_edge.insert(out.vertices_on_edge.end(), {v[0], v[1]});
  out.angle.push_back(angle);
  out.dc.push_back(f.dc[size_t(e)]), out.dv.push_back(f.dv[size_t(e)]);
  out.edge_center.insert(out.edge_center.end(), f.edge_center.begin() + 2 * e, f.edge_center.begin() + 2 * e + 2);
  out.edge_of.push_back(f.edge_of[size_t(e)]);
}

// The mesh as MPAS-Tools' cell culler leaves it when the boundary vertices' cells (not closed polygons: their
// DEC closure runs through the vertex, along the wall) are culled: the complete cells alone, the wall along
// their dual edges (edges with one cell, cellsOnEdge(2) = 0, both vertices kept), 0 in cellsOnVertex for a
// culled cell, its kite 0 and areaTriangle the sum of the kites kept, TRiSK weights from the kept cells.
MpasMesh cull_boundary_cells(const MpasMesh& f) {
  MpasMesh out;
  out.culled = true;
  out.mesh_vertices = f.mesh_vertices;
  std::vector<int> cell_new(size_t(f.n), 0), vertex_new(size_t(f.m), 0);
  for (int c = 0; c < f.n; ++c) {
    const auto& V = f.vertices_on_cell[size_t(c)];
    if (V.empty() || std::find(V.begin(), V.end(), 0) != V.end()) continue;
    cell_new[size_t(c)] = ++out.n;
    out.cell_of.push_back(f.cell_of[size_t(c)]);
  }
  if (out.n == 0)
    throw GeometryError(
        "MPAS export: every vertex is on the boundary, and MPAS's culled form keeps only the complete cells of "
        "interior vertices (write the closed form: --mpas-boundary closed)");
  for (int t = 0; t < f.m; ++t) {
    bool kept = false;
    for (int j = 0; j < 3; ++j) kept = kept || cell_new[size_t(f.cells_on_vertex[3 * size_t(t) + size_t(j)] - 1)] > 0;
    if (kept) vertex_new[size_t(t)] = ++out.m, out.vertex_of.push_back(f.vertex_of[size_t(t)]);
  }
  std::vector<int> edge_new(size_t(f.ne), 0);
  for (int e = 0; e < f.ne; ++e) {
    const int c0 = f.cells_on_edge[2 * size_t(e)] - 1, c1 = f.cells_on_edge[2 * size_t(e) + 1] - 1;
    if (cell_new[size_t(c0)] == 0 && cell_new[size_t(c1)] == 0) continue;
    if (f.vertices_on_edge[2 * size_t(e)] == 0 || f.vertices_on_edge[2 * size_t(e) + 1] == 0)
      throw GeometryError("MPAS export: an edge of the complete cell of vertex " +
                          std::to_string(cell_new[size_t(c0)] > 0 ? c0 : c1) +
                          " has one triangle: the mesh is not a manifold there");
    edge_new[size_t(e)] = ++out.ne;
    culled_edge(f, e, cell_new, vertex_new, out);
  }
  for (int t = 0; t < f.m; ++t) {
    if (vertex_new[size_t(t)] == 0) continue;
    double area = 0;
    for (int j = 0; j < 3; ++j) {
      const size_t k = 3 * size_t(t) + size_t(j);
      const int c = cell_new[size_t(f.cells_on_vertex[k] - 1)];
      const double kite = c > 0 ? f.kites[k] : 0.0;
      out.cells_on_vertex.push_back(c);
      out.edges_on_vertex.push_back(edge_new[size_t(f.edges_on_vertex[k] - 1)]);
      out.kites.push_back(kite);
      area += kite;
    }
    out.area_triangle.push_back(area);
  }
  for (int c = 0; c < f.n; ++c) {
    if (cell_new[size_t(c)] == 0) continue;
    std::vector<int> E, V, C;
    for (int e : f.edges_on_cell[size_t(c)]) E.push_back(edge_new[size_t(e)] - 1);
    for (int t : f.vertices_on_cell[size_t(c)]) V.push_back(vertex_new[size_t(t - 1)]);
    for (int o : f.cells_on_cell[size_t(c)]) C.push_back(cell_new[size_t(o - 1)]);
    out.max_edges = std::max(out.max_edges, int(E.size()));
    out.edges_on_cell.push_back(std::move(E)), out.vertices_on_cell.push_back(std::move(V));
    out.cells_on_cell.push_back(std::move(C));
    out.area_cell.push_back(f.area_cell[size_t(c)]);
  }
  trisk(out);
  return out;
}

// A netCDF file written in memory: dimensions and global attributes, variables defined with their data, then
// written and closed into bytes.
class NetcdfMemoryFile {
 public:
  // a small initial buffer: nc_close_memio hands back the whole buffer, and 1 MiB left the bytes past the data
  // uninitialised (files of ~170 KB padded to 1 MiB, different bytes on every run)
  NetcdfMemoryFile() { check(nc_create_mem("hot.mpas.nc", NC_64BIT_OFFSET, 4096, &nc_), "create"); }
  ~NetcdfMemoryFile() {
    if (open_) {
      NC_memio mem{};
      if (nc_close_memio(nc_, &mem) == NC_NOERR) std::free(mem.memory);
    }
  }
  int dim(const char* name, size_t size) {
    int id = 0;
    check(nc_def_dim(nc_, name, size, &id), name);
    return id;
  }
  void text(const char* name, const std::string& value) {
    check(nc_put_att_text(nc_, NC_GLOBAL, name, value.size(), value.c_str()), name);
  }
  void real_att(const char* name, double value) {
    check(nc_put_att_double(nc_, NC_GLOBAL, name, NC_DOUBLE, 1, &value), name);
  }
  // A variable with its data, long_name and units (MPAS's mesh files carry both on every field).
  void def(const char* name, std::initializer_list<int> dims, const double* data) { define(name, dims, data, true); }
  void def(const char* name, std::initializer_list<int> dims, const int* data) { define(name, dims, data, false); }
  void describe(const char* long_name, const char* units) {
    const int id = vars_.back().id;
    check(nc_put_att_text(nc_, id, "long_name", std::strlen(long_name), long_name), long_name);
    check(nc_put_att_text(nc_, id, "units", std::strlen(units), units), units);
  }
  std::string bytes() {
    check(nc_enddef(nc_), "enddef");
    for (const Var& v : vars_)
      check(v.real ? nc_put_var_double(nc_, v.id, static_cast<const double*>(v.data))
                   : nc_put_var_int(nc_, v.id, static_cast<const int*>(v.data)),
            "write");
    NC_memio mem{};
    open_ = false;
    check(nc_close_memio(nc_, &mem), "close");
    std::string out(static_cast<const char*>(mem.memory), mem.size);
    std::free(mem.memory);
    return out;
  }

 private:
  struct Var {
    int id;
    const void* data;
    bool real;
  };
  void define(const char* name, std::initializer_list<int> dims, const void* data, bool real) {
    int id = 0;
    std::vector<int> d(dims);
    check(nc_def_var(nc_, name, real ? NC_DOUBLE : NC_INT, int(d.size()), d.data(), &id), name);
    vars_.push_back({id, data, real});
  }
  int nc_ = 0;
  bool open_ = true;
  std::vector<Var> vars_;
};

// The per-element arrays the file holds beside MpasMesh's: coordinates, ids, the cells' padded tables.
struct MpasArrays {
  std::vector<double> xc, yc, zc, xe, ye, ze, xv, yv, zv;
  std::vector<int> id_cell, id_edge, id_vertex, n_edges_on_cell, eoc, voc, coc;
  std::vector<double> area_cell, area_triangle, density, weight;
};

// MPAS's meshDensity: the density rho whose SCVT has spacing h ~ rho^(-1/4) (MPAS-Tools' convention), largest 1.
// h at a cell: the mean length of its primal edges (dcEdge: whole edges at the boundary too, unlike the cells'
// clipped areas).
std::vector<double> mesh_density(const MpasMesh& mp) {
  std::vector<double> sum(size_t(mp.n), 0.0), count(size_t(mp.n), 0.0), rho(size_t(mp.n), 1.0);
  for (int e = 0; e < mp.ne; ++e)
    for (int k = 0; k < 2; ++k) {
      const int c = mp.cells_on_edge[2 * size_t(e) + size_t(k)] - 1;
      if (c >= 0) sum[size_t(c)] += mp.dc[size_t(e)], count[size_t(c)] += 1;
    }
  double finest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < mp.n; ++c)
    if (count[size_t(c)] > 0) finest = std::min(finest, sum[size_t(c)] / count[size_t(c)]);
  for (int c = 0; c < mp.n; ++c)
    if (count[size_t(c)] > 0) rho[size_t(c)] = std::pow(finest / (sum[size_t(c)] / count[size_t(c)]), 4);
  return rho;
}

MpasArrays mpas_arrays(const Mesh& mesh, const PrimalDual& geom, const MpasMesh& mp) {
  const int n = mp.n, ne = mp.ne, m = mp.m;
  MpasArrays a;
  a.xc.resize(size_t(n)), a.yc.resize(size_t(n)), a.zc.assign(size_t(n), 0.0);
  a.xe.resize(size_t(ne)), a.ye.resize(size_t(ne)), a.ze.assign(size_t(ne), 0.0);
  a.xv.resize(size_t(m)), a.yv.resize(size_t(m)), a.zv.assign(size_t(m), 0.0);
  for (int v = 0; v < n; ++v) {
    const double* p = mesh.point(mp.cell_of[size_t(v)]);
    a.xc[size_t(v)] = p[0], a.yc[size_t(v)] = p[1];
  }
  for (int e = 0; e < ne; ++e)
    a.xe[size_t(e)] = mp.edge_center[2 * size_t(e)], a.ye[size_t(e)] = mp.edge_center[2 * size_t(e) + 1];
  for (int t = 0; t < m; ++t) {
    const size_t o = 2 * size_t(mp.vertex_of[size_t(t)]);
    a.xv[size_t(t)] = geom.circumcenters[o], a.yv[size_t(t)] = geom.circumcenters[o + 1];
  }
  a.id_cell.resize(size_t(n)), a.id_edge.resize(size_t(ne)), a.id_vertex.resize(size_t(m));
  for (int i = 0; i < n; ++i) a.id_cell[size_t(i)] = i + 1;
  for (int i = 0; i < ne; ++i) a.id_edge[size_t(i)] = i + 1;
  for (int i = 0; i < m; ++i) a.id_vertex[size_t(i)] = i + 1;
  const size_t me = size_t(mp.max_edges);
  a.n_edges_on_cell.resize(size_t(n)), a.eoc.assign(size_t(n) * me, 0), a.voc.assign(a.eoc.size(), 0),
      a.coc.assign(a.eoc.size(), 0);
  for (int v = 0; v < n; ++v) {
    a.n_edges_on_cell[size_t(v)] = int(mp.edges_on_cell[size_t(v)].size());
    for (size_t j = 0; j < mp.edges_on_cell[size_t(v)].size(); ++j) {
      a.eoc[size_t(v) * me + j] = mp.edges_on_cell[size_t(v)][j] + 1;
      a.voc[size_t(v) * me + j] = mp.vertices_on_cell[size_t(v)][j];
      a.coc[size_t(v) * me + j] = mp.cells_on_cell[size_t(v)][j];
    }
  }
  a.area_cell = mp.area_cell, a.area_triangle = mp.area_triangle;
  a.density = mesh_density(mp), a.weight.assign(size_t(n), 0.0);
  if (!mesh.weights.empty())
    for (int v = 0; v < n; ++v) a.weight[size_t(v)] = mesh.weights[size_t(mp.cell_of[size_t(v)])];
  return a;
}

// MPAS's file_id: a short identifier of the mesh (its cells' coordinates and connectivity, FNV-1a), the same
// for the same mesh, so that the file is reproducible.
std::string file_id(const MpasMesh& mp, const MpasArrays& a) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&h](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  };
  mix(a.xc.data(), a.xc.size() * sizeof(double)), mix(a.yc.data(), a.yc.size() * sizeof(double));
  mix(mp.cells_on_edge.data(), mp.cells_on_edge.size() * sizeof(int));
  static const char* digits = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string id;
  for (int i = 0; i < 10; ++i, h /= 36) id += digits[h % 36];
  return id;
}

void global_attributes(NetcdfMemoryFile& nc, const MpasMesh& mp, const MpasArrays& a) {
  nc.text("on_a_sphere", "NO");
  nc.real_att("sphere_radius", 0.0);
  nc.text("is_periodic", "NO");
  nc.real_att("x_period", 0.0);
  nc.real_att("y_period", 0.0);
  nc.text("mesh_spec", "1.0");
  nc.text("Conventions", "MPAS");
  nc.text("source", mp.culled ? "hot: the weighted dual (power diagram of the vertex weights), the boundary "
                                "vertices' cells culled: the wall runs along the dual edges of the first row"
                              : "hot: the weighted dual (power diagram of the vertex weights), DEC-closed at the "
                                "boundary");
  nc.text("file_id", file_id(mp, a));
  nc.text(
      "history",
      "hot " HOT_VERSION " dual: the weighted dual of a " + std::to_string(mp.mesh_vertices) + "-vertex triangulation" +
          (mp.culled ? ", its " + std::to_string(mp.mesh_vertices - mp.n) + " boundary cells culled" : std::string()));
}

std::string netcdf_bytes(const MpasMesh& mp, const MpasArrays& a) {
  NetcdfMemoryFile nc;
  const int dCells = nc.dim("nCells", size_t(mp.n)), dEdges = nc.dim("nEdges", size_t(mp.ne)),
            dVertices = nc.dim("nVertices", size_t(mp.m)), dMax = nc.dim("maxEdges", size_t(mp.max_edges)),
            dMax2 = nc.dim("maxEdges2", size_t(2 * mp.max_edges)), dTwo = nc.dim("TWO", 2),
            dDeg = nc.dim("vertexDegree", 3);
  global_attributes(nc, mp, a);
  // lengths in the mesh's own unit, taken as metres (MPAS's planar convention)
  const auto cell = [&](const char* name, const double* data, const char* long_name, const char* units) {
    nc.def(name, {dCells}, data), nc.describe(long_name, units);
  };
  const auto edge = [&](const char* name, const double* data, const char* long_name, const char* units) {
    nc.def(name, {dEdges}, data), nc.describe(long_name, units);
  };
  const auto vertex = [&](const char* name, const double* data, const char* long_name, const char* units) {
    nc.def(name, {dVertices}, data), nc.describe(long_name, units);
  };
  cell("xCell", a.xc.data(), "x coordinate of the cell's generator (hot's vertex)", "m");
  cell("yCell", a.yc.data(), "y coordinate of the cell's generator", "m");
  cell("zCell", a.zc.data(), "z coordinate of the cell's generator (0: planar)", "m");
  cell("latCell", a.zc.data(), "latitude of the cell (0: planar)", "radians");
  cell("lonCell", a.zc.data(), "longitude of the cell (0: planar)", "radians");
  edge("xEdge", a.xe.data(), "x coordinate of the edge's point (its primal and dual edges' crossing)", "m");
  edge("yEdge", a.ye.data(), "y coordinate of the edge's point", "m");
  edge("zEdge", a.ze.data(), "z coordinate of the edge's point (0: planar)", "m");
  edge("latEdge", a.ze.data(), "latitude of the edge (0: planar)", "radians");
  edge("lonEdge", a.ze.data(), "longitude of the edge (0: planar)", "radians");
  vertex("xVertex", a.xv.data(), "x coordinate of the dual vertex (the triangle's weighted circumcentre)", "m");
  vertex("yVertex", a.yv.data(), "y coordinate of the dual vertex", "m");
  vertex("zVertex", a.zv.data(), "z coordinate of the dual vertex (0: planar)", "m");
  vertex("latVertex", a.zv.data(), "latitude of the dual vertex (0: planar)", "radians");
  vertex("lonVertex", a.zv.data(), "longitude of the dual vertex (0: planar)", "radians");
  nc.def("indexToCellID", {dCells}, a.id_cell.data()), nc.describe("global id of each cell", "unitless");
  nc.def("indexToEdgeID", {dEdges}, a.id_edge.data()), nc.describe("global id of each edge", "unitless");
  nc.def("indexToVertexID", {dVertices}, a.id_vertex.data()), nc.describe("global id of each vertex", "unitless");
  nc.def("nEdgesOnCell", {dCells}, a.n_edges_on_cell.data()), nc.describe("number of edges of each cell", "unitless");
  nc.def("edgesOnCell", {dCells, dMax}, a.eoc.data()),
      nc.describe("edges of each cell, counterclockwise (0: none)", "unitless");
  nc.def("verticesOnCell", {dCells, dMax}, a.voc.data()),
      nc.describe("dual vertices of each cell, counterclockwise (0: none)", "unitless");
  nc.def("cellsOnCell", {dCells, dMax}, a.coc.data()),
      nc.describe("cells across each cell's edges (0: the boundary)", "unitless");
  nc.def("cellsOnEdge", {dEdges, dTwo}, mp.cells_on_edge.data()), nc.describe("the edge's two cells", "unitless");
  nc.def("verticesOnEdge", {dEdges, dTwo}, mp.vertices_on_edge.data()),
      nc.describe("the edge's two dual vertices (0: the boundary)", "unitless");
  nc.def("nEdgesOnEdge", {dEdges}, mp.n_edges_on_edge.data()),
      nc.describe("number of edges in the edge's TRiSK stencil", "unitless");
  nc.def("edgesOnEdge", {dEdges, dMax2}, mp.edges_on_edge.data()),
      nc.describe("edges of the edge's TRiSK stencil", "unitless");
  nc.def("weightsOnEdge", {dEdges, dMax2}, mp.weights_on_edge.data()),
      nc.describe("TRiSK weights of the edge's stencil (tangential from normal velocities)", "unitless");
  nc.def("cellsOnVertex", {dVertices, dDeg}, mp.cells_on_vertex.data()),
      nc.describe("the triangle's three cells", "unitless");
  nc.def("edgesOnVertex", {dVertices, dDeg}, mp.edges_on_vertex.data()),
      nc.describe("the triangle's three edges", "unitless");
  nc.def("kiteAreasOnVertex", {dVertices, dDeg}, mp.kites.data()),
      nc.describe("area of the triangle's part in each of its cells", "m^2");
  edge("dcEdge", mp.dc.data(), "distance between the edge's two cell generators (primal edge length)", "m");
  edge("dvEdge", mp.dv.data(), "signed length of the dual edge (power diagram)", "m");
  edge("angleEdge", mp.angle.data(), "angle of the edge's normal (cell 1 to 2) from the x axis", "radians");
  cell("areaCell", a.area_cell.data(), "area of the cell (power cell clipped to the domain)", "m^2");
  vertex("areaTriangle", a.area_triangle.data(), "area of the primal triangle", "m^2");
  cell("meshDensity", a.density.data(),
       "relative density: local spacing ~ meshDensity^(-1/4) (mean dcEdge of the cell), largest 1", "unitless");
  cell("weightCell", a.weight.data(), "hot's vertex weight: power(x) = |x - x_i|^2 - w_i", "m^2");
  return nc.bytes();
}

}  // namespace

std::string mpas_file(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, const DualCells& cells,
                      MpasBoundary boundary) {
  MpasMesh mp = mpas_mesh(mesh, cx, geom, cells);
  if (boundary == MpasBoundary::culled) mp = cull_boundary_cells(mp);
  return netcdf_bytes(mp, mpas_arrays(mesh, geom, mp));
}
#endif

}  // namespace dual_detail
}  // namespace hot
