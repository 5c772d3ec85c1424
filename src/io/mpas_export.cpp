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
#include <cstdlib>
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
std::string mpas_file(const Mesh&, const Complex&, const PrimalDual&, const DualCells&) {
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

std::string mpas_file(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, const DualCells& cells) {
  const int n = cx.count(0), ne = cx.count(1), m = cx.count(2);
  const std::vector<double> edge_center = simplex_circumcenters(mesh, cx, 1);
  // Edge of each triangle at each local edge, and the edge joining two vertices (through the triangles).
  auto tri_edge = [&](int t, int a, int b) {  // local vertices a, b of t
    const int lo = std::min(a, b), hi = std::max(a, b);
    const int le = lo == 0 ? hi - 1 : 2;
    return cx.top_cells[1][size_t(3 * t + le)];
  };
  auto local_of = [&](int t, int v) {
    for (int a = 0; a < 3; ++a)
      if (mesh.simplex(t)[a] == v) return a;
    return -1;
  };

  // ---- edges ----
  std::vector<int> cells_on_edge(size_t(2) * size_t(ne)), vertices_on_edge(size_t(2) * size_t(ne));
  std::vector<double> dc(static_cast<size_t>(ne)), dv(static_cast<size_t>(ne)), angle(static_cast<size_t>(ne));
  for (int e = 0; e < ne; ++e) {
    int a = cx.cells[1][2 * size_t(e)], b = cx.cells[1][2 * size_t(e) + 1];
    const auto& s0 = cells.point_simplex[size_t(cells.segments[2 * size_t(e)])];      // right of a -> b
    const auto& s1 = cells.point_simplex[size_t(cells.segments[2 * size_t(e) + 1])];  // left of a -> b
    int right = s0[0] == 2 ? s0[1] + 1 : 0, left = s1[0] == 2 ? s1[1] + 1 : 0;
    if (right == 0) std::swap(a, b), right = left, left = 0;  // vertex 1 present, as MPAS-Tools orients them
    cells_on_edge[2 * size_t(e)] = a + 1;
    cells_on_edge[2 * size_t(e) + 1] = b + 1;
    vertices_on_edge[2 * size_t(e)] = right;
    vertices_on_edge[2 * size_t(e) + 1] = left;
    dc[size_t(e)] = geom.primal_volume[1][size_t(e)];
    dv[size_t(e)] = geom.dual_volume[1][size_t(e)];
    const double* pa = mesh.point(a);
    const double* pb = mesh.point(b);
    angle[size_t(e)] = std::atan2(pb[1] - pa[1], pb[0] - pa[0]);
  }

  // ---- MPAS vertices (our triangles) ----
  std::vector<int> cells_on_vertex(size_t(3) * size_t(m)), edges_on_vertex(size_t(3) * size_t(m));
  std::vector<double> kites(size_t(3) * size_t(m));
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    const double* ct = geom.circumcenters.data() + 2 * size_t(t);
    for (int j = 0; j < 3; ++j) {
      const int prev = (j + 2) % 3, next = (j + 1) % 3;
      const int e_in = tri_edge(t, prev, j), e_out = tri_edge(t, j, next);
      cells_on_vertex[3 * size_t(t) + size_t(j)] = v[j] + 1;
      edges_on_vertex[3 * size_t(t) + size_t(j)] = e_in + 1;
      kites[3 * size_t(t) + size_t(j)] =
          polygon_area({ct, edge_center.data() + 2 * size_t(e_in), mesh.point(v[j]), edge_center.data() + 2 * size_t(e_out)});
    }
  }

  // ---- MPAS cells (our vertices): edges counter-clockwise, from the power cell's point sequence ----
  std::vector<std::vector<int>> edges_on_cell(static_cast<size_t>(n)), vertices_on_cell(static_cast<size_t>(n)), cells_on_cell(static_cast<size_t>(n));
  int max_edges = 0;
  for (int v = 0; v < n; ++v) {
    const int64_t b = cells.cell_offsets[size_t(v)], en = cells.cell_offsets[size_t(v) + 1];
    std::vector<int> tris;
    int first_edge = -1, last_edge = -1;
    for (int64_t p = b; p < en; ++p) {
      const auto& s = cells.point_simplex[size_t(cells.cell_points[size_t(p)])];
      if (s[0] == 2) tris.push_back(s[1]);
      else if (s[0] == 1) (first_edge < 0 ? first_edge : last_edge) = s[1];
    }
    if (tris.empty()) continue;  // an isolated vertex: a cell without edges
    const bool boundary = first_edge >= 0;
    auto shared = [&](int t0, int t1) {  // the edge at v of both triangles
      const int i0 = local_of(t0, v);
      for (int o : {(i0 + 1) % 3, (i0 + 2) % 3}) {
        const int e = tri_edge(t0, i0, o);
        const int i1 = local_of(t1, v);
        for (int o1 : {(i1 + 1) % 3, (i1 + 2) % 3})
          if (tri_edge(t1, i1, o1) == e) return e;
      }
      throw GeometryError("MPAS export: the triangles around vertex " + std::to_string(v) + " are not a fan");
    };
    auto& E = edges_on_cell[size_t(v)];
    auto& V = vertices_on_cell[size_t(v)];
    const int r = int(tris.size());
    if (boundary) {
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
      cells_on_cell[size_t(v)].push_back((a == v ? c : a) + 1);
    }
    max_edges = std::max(max_edges, int(E.size()));
  }
  if (max_edges == 0) throw GeometryError("MPAS export: the mesh has no edges");

  // ---- TRiSK: edgesOnEdge, weightsOnEdge ----
  const int max_edges2 = 2 * max_edges;
  std::vector<int> n_edges_on_edge(size_t(ne), 0), edges_on_edge(size_t(ne) * size_t(max_edges2), 0);
  std::vector<double> weights_on_edge(size_t(ne) * size_t(max_edges2), 0.0);
  auto kite_of = [&](int tri1, int cell) {  // 1-based triangle, 0-based cell
    for (int j = 0; j < 3; ++j)
      if (cells_on_vertex[3 * size_t(tri1 - 1) + size_t(j)] == cell + 1) return kites[3 * size_t(tri1 - 1) + size_t(j)];
    return 0.0;
  };
  for (int e = 0; e < ne; ++e) {
    int count = 0;
    for (int side = 0; side < 2; ++side) {
      const int c = cells_on_edge[2 * size_t(e) + size_t(side)] - 1;
      const auto& E = edges_on_cell[size_t(c)];
      const auto& V = vertices_on_cell[size_t(c)];
      const int q = int(E.size());
      const int i0 = int(std::find(E.begin(), E.end(), e) - E.begin());
      double R = 0;
      for (int s = 1; s < q; ++s) {
        const int idx = (i0 + s) % q, e2 = E[size_t(idx)];
        const int shared_vertex = V[size_t((idx + q - 1) % q)];
        if (shared_vertex > 0) R += kite_of(shared_vertex, c) / geom.dual_volume[0][size_t(c)];
        const bool first = cells_on_edge[2 * size_t(e2)] == c + 1;
        const double sign = side == 0 ? (first ? 1.0 : -1.0) : (first ? -1.0 : 1.0);
        edges_on_edge[size_t(e) * size_t(max_edges2) + size_t(count)] = e2 + 1;
        weights_on_edge[size_t(e) * size_t(max_edges2) + size_t(count)] = sign * (0.5 - R) * dv[size_t(e2)] / dc[size_t(e)];
        ++count;
      }
    }
    n_edges_on_edge[size_t(e)] = count;
  }

  // ---- write ----
  int nc = 0;
  check(nc_create_mem("hot.mpas.nc", NC_64BIT_OFFSET, 1 << 20, &nc), "create");
  struct Closer {
    int id;
    bool open = true;
    ~Closer() {
      if (open) {
        NC_memio mem{};
        if (nc_close_memio(id, &mem) == NC_NOERR) std::free(mem.memory);
      }
    }
  } closer{nc};
  int dCells, dEdges, dVertices, dMax, dMax2, dTwo, dDeg;
  check(nc_def_dim(nc, "nCells", size_t(n), &dCells), "nCells");
  check(nc_def_dim(nc, "nEdges", size_t(ne), &dEdges), "nEdges");
  check(nc_def_dim(nc, "nVertices", size_t(m), &dVertices), "nVertices");
  check(nc_def_dim(nc, "maxEdges", size_t(max_edges), &dMax), "maxEdges");
  check(nc_def_dim(nc, "maxEdges2", size_t(max_edges2), &dMax2), "maxEdges2");
  check(nc_def_dim(nc, "TWO", 2, &dTwo), "TWO");
  check(nc_def_dim(nc, "vertexDegree", 3, &dDeg), "vertexDegree");
  auto text = [&](const char* name, const std::string& value) {
    check(nc_put_att_text(nc, NC_GLOBAL, name, value.size(), value.c_str()), name);
  };
  auto real_att = [&](const char* name, double value) { check(nc_put_att_double(nc, NC_GLOBAL, name, NC_DOUBLE, 1, &value), name); };
  text("on_a_sphere", "NO");
  real_att("sphere_radius", 0.0);
  text("is_periodic", "NO");
  real_att("x_period", 0.0);
  real_att("y_period", 0.0);
  text("mesh_spec", "1.0");
  text("Conventions", "MPAS");
  text("source", "hot: the weighted dual (power diagram of the vertex weights), DEC-closed at the boundary");
  struct Var {
    int id;
    const void* data;
    bool real;
  };
  std::vector<Var> vars;
  auto def = [&](const char* name, std::initializer_list<int> dims, const void* data, bool real) {
    int id = 0;
    std::vector<int> d(dims);
    check(nc_def_var(nc, name, real ? NC_DOUBLE : NC_INT, int(d.size()), d.data(), &id), name);
    vars.push_back({id, data, real});
  };
  // cell, edge, vertex coordinates
  std::vector<double> xc(static_cast<size_t>(n)), yc(static_cast<size_t>(n)), zc(size_t(n), 0.0), xe(static_cast<size_t>(ne)), ye(static_cast<size_t>(ne)), ze(size_t(ne), 0.0);
  std::vector<double> xv(static_cast<size_t>(m)), yv(static_cast<size_t>(m)), zv(size_t(m), 0.0);
  for (int v = 0; v < n; ++v) xc[size_t(v)] = mesh.point(v)[0], yc[size_t(v)] = mesh.point(v)[1];
  for (int e = 0; e < ne; ++e) xe[size_t(e)] = edge_center[2 * size_t(e)], ye[size_t(e)] = edge_center[2 * size_t(e) + 1];
  for (int t = 0; t < m; ++t) xv[size_t(t)] = geom.circumcenters[2 * size_t(t)], yv[size_t(t)] = geom.circumcenters[2 * size_t(t) + 1];
  std::vector<int> id_cell(static_cast<size_t>(n)), id_edge(static_cast<size_t>(ne)), id_vertex(static_cast<size_t>(m));
  for (int i = 0; i < n; ++i) id_cell[size_t(i)] = i + 1;
  for (int i = 0; i < ne; ++i) id_edge[size_t(i)] = i + 1;
  for (int i = 0; i < m; ++i) id_vertex[size_t(i)] = i + 1;
  std::vector<int> n_edges_on_cell(static_cast<size_t>(n)), eoc(size_t(n) * size_t(max_edges), 0), voc(eoc.size(), 0), coc(eoc.size(), 0);
  for (int v = 0; v < n; ++v) {
    n_edges_on_cell[size_t(v)] = int(edges_on_cell[size_t(v)].size());
    for (size_t j = 0; j < edges_on_cell[size_t(v)].size(); ++j) {
      eoc[size_t(v) * size_t(max_edges) + j] = edges_on_cell[size_t(v)][j] + 1;
      voc[size_t(v) * size_t(max_edges) + j] = vertices_on_cell[size_t(v)][j];
      coc[size_t(v) * size_t(max_edges) + j] = cells_on_cell[size_t(v)][j];
    }
  }
  std::vector<double> area_cell(geom.dual_volume[0]), area_triangle(geom.primal_volume[2]);
  std::vector<double> density(size_t(n), 1.0), weight(size_t(n), 0.0);
  if (!mesh.weights.empty()) weight = mesh.weights;
  def("xCell", {dCells}, xc.data(), true);
  def("yCell", {dCells}, yc.data(), true);
  def("zCell", {dCells}, zc.data(), true);
  def("latCell", {dCells}, zc.data(), true);
  def("lonCell", {dCells}, zc.data(), true);
  def("xEdge", {dEdges}, xe.data(), true);
  def("yEdge", {dEdges}, ye.data(), true);
  def("zEdge", {dEdges}, ze.data(), true);
  def("latEdge", {dEdges}, ze.data(), true);
  def("lonEdge", {dEdges}, ze.data(), true);
  def("xVertex", {dVertices}, xv.data(), true);
  def("yVertex", {dVertices}, yv.data(), true);
  def("zVertex", {dVertices}, zv.data(), true);
  def("latVertex", {dVertices}, zv.data(), true);
  def("lonVertex", {dVertices}, zv.data(), true);
  def("indexToCellID", {dCells}, id_cell.data(), false);
  def("indexToEdgeID", {dEdges}, id_edge.data(), false);
  def("indexToVertexID", {dVertices}, id_vertex.data(), false);
  def("nEdgesOnCell", {dCells}, n_edges_on_cell.data(), false);
  def("edgesOnCell", {dCells, dMax}, eoc.data(), false);
  def("verticesOnCell", {dCells, dMax}, voc.data(), false);
  def("cellsOnCell", {dCells, dMax}, coc.data(), false);
  def("cellsOnEdge", {dEdges, dTwo}, cells_on_edge.data(), false);
  def("verticesOnEdge", {dEdges, dTwo}, vertices_on_edge.data(), false);
  def("nEdgesOnEdge", {dEdges}, n_edges_on_edge.data(), false);
  def("edgesOnEdge", {dEdges, dMax2}, edges_on_edge.data(), false);
  def("weightsOnEdge", {dEdges, dMax2}, weights_on_edge.data(), true);
  def("cellsOnVertex", {dVertices, dDeg}, cells_on_vertex.data(), false);
  def("edgesOnVertex", {dVertices, dDeg}, edges_on_vertex.data(), false);
  def("kiteAreasOnVertex", {dVertices, dDeg}, kites.data(), true);
  def("dcEdge", {dEdges}, dc.data(), true);
  def("dvEdge", {dEdges}, dv.data(), true);
  def("angleEdge", {dEdges}, angle.data(), true);
  def("areaCell", {dCells}, area_cell.data(), true);
  def("areaTriangle", {dVertices}, area_triangle.data(), true);
  def("meshDensity", {dCells}, density.data(), true);
  def("weightCell", {dCells}, weight.data(), true);  // hot's vertex weights (power(x) = |x - x_i|^2 - w_i)
  check(nc_enddef(nc), "enddef");
  for (const Var& v : vars)
    check(v.real ? nc_put_var_double(nc, v.id, static_cast<const double*>(v.data))
                 : nc_put_var_int(nc, v.id, static_cast<const int*>(v.data)),
          "write");
  NC_memio mem{};
  closer.open = false;
  check(nc_close_memio(nc, &mem), "close");
  std::string bytes(static_cast<const char*>(mem.memory), mem.size);
  std::free(mem.memory);
  return bytes;
}
#endif

}  // namespace dual_detail
}  // namespace hot
