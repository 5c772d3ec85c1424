// The dual cells of a mesh as explicit polygons / polyhedra (include/hot/core/dual.hpp). Everything here is
// combinatorial walking around simplices; the only geometry is the circumcentres (PrimalDual's for the top
// simplices, weighted_circumcenter for the boundary faces). Orientation is decided by the permutation parity
// of local vertex orders, the stored top simplices being positively oriented.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hot/core/dual.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {

// Parity of the permutation p[0..n) of 0..n-1 (true: even).
bool even_permutation(const int* p, int n) {
  int inversions = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) inversions += p[i] > p[j];
  return inversions % 2 == 0;
}

// Local edge index (kEdgeVertices2/3) of the local vertex pair {i, j}.
int local_edge(int d, int i, int j) {
  if (i > j) std::swap(i, j);
  if (d == 2) return i == 0 ? j - 1 : 2;
  static constexpr int table[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
  return table[i][j];
}

std::string vertex_list(const int* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? "-" : "") + std::to_string(v[i]);
  return s;
}

// The top simplices around a sub-simplex in order, given `prev` / `next` (the neighbour across the one or the
// other facet holding the sub-simplex, -1 on the boundary) and how many there are: from t0 back to the start of
// an open fan, then forward to its end; or once around a closed fan from t0. Returns whether it is closed.
// A non-manifold star shows as a chain shorter or longer than `count` (the walk is bounded by it).
template <class Prev, class Next>
bool walk_fan(int t0, int count, const Prev& prev, const Next& next, std::vector<int>& chain) {
  int start = t0, steps = 0;
  while (prev(start) >= 0 && prev(start) != t0 && steps <= count) start = prev(start), ++steps;
  const bool closed = prev(start) == t0;
  chain.clear();
  int t = closed ? t0 : start;
  do {
    chain.push_back(t);
    t = next(t);
  } while (t >= 0 && t != chain.front() && int(chain.size()) <= count);
  return closed;
}

// Weighted circumcentre of k-simplex `id` of the complex (k = 0: the vertex itself) into out (ambient coords);
// false, out untouched, when it is degenerate.
bool cell_circumcenter(const Mesh& mesh, const Complex& cx, int k, int id, double* out) {
  const int amb = mesh.ambient_dim, per = k + 1;
  const int* v = cx.cells[size_t(k)].data() + size_t(per) * size_t(id);
  if (k == 0) {
    std::copy_n(mesh.point(v[0]), amb, out);
    return true;
  }
  double pts[12], w[4];
  for (int a = 0; a < per; ++a) {
    std::copy_n(mesh.point(v[a]), amb, pts + a * amb);
    w[a] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
  }
  return weighted_circumcenter(amb, k, pts, w, out);
}

// CSR incidence: for each key, the (top simplex, local index) pairs.
struct Incidence {
  std::vector<int> offsets, simplex, local;
  void build(int keys, int m, int per, const std::vector<int>& ids) {
    offsets.assign(size_t(keys) + 1, 0);
    for (int t = 0; t < m; ++t)
      for (int a = 0; a < per; ++a) ++offsets[size_t(ids[size_t(per * t + a)]) + 1];
    for (int k = 0; k < keys; ++k) offsets[size_t(k) + 1] += offsets[size_t(k)];
    simplex.resize(size_t(offsets.back()));
    local.resize(size_t(offsets.back()));
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int t = 0; t < m; ++t)
      for (int a = 0; a < per; ++a) {
        const int k = ids[size_t(per * t + a)];
        simplex[size_t(fill[size_t(k)])] = t;
        local[size_t(fill[size_t(k)]++)] = a;
      }
  }
  int count(int k) const { return offsets[size_t(k) + 1] - offsets[size_t(k)]; }
};

class Builder {
 public:
  Builder(const Mesh& mesh, const Complex& cx, DualCells& out) : mesh_(mesh), cx_(cx), out_(out) {
    d_ = cx.dim;
    amb_ = mesh.ambient_dim;
    s_ = d_ + 1;
    m_ = mesh.num_simplices();
  }

  void run() {
    out_.dim = d_;
    out_.ambient_dim = amb_;
    make_points();
    if (d_ == 2)
      build_2d();
    else
      build_3d();
  }

 private:
  const Mesh& mesh_;
  const Complex& cx_;
  DualCells& out_;
  int d_ = 2, amb_ = 2, s_ = 3, m_ = 0;

  int point(int k, int id) const {
    const int p = out_.point_of[size_t(k)][size_t(id)];
    if (p < 0) throw GeometryError("dual cells: internal: no point for a " + std::to_string(k) + "-simplex");
    return p;
  }
  int top(int t) const { return point(d_, t); }
  int local_of(int t, int v) const {
    for (int a = 0; a < s_; ++a)
      if (mesh_.simplex(t)[a] == v) return a;
    return -1;
  }

  void add_point(int k, int id, const double* x) {
    out_.point_of[size_t(k)][size_t(id)] = out_.num_points();
    out_.points.insert(out_.points.end(), x, x + amb_);
    out_.point_simplex.push_back({k, id});
  }

  void make_points() {
    const PrimalDual geom = primal_dual_geometry(mesh_, cx_);
    for (int k = 0; k <= d_; ++k) out_.point_of[size_t(k)].assign(size_t(cx_.count(k)), -1);
    for (int t = 0; t < m_; ++t) add_point(d_, t, geom.circumcenters.data() + size_t(amb_) * size_t(t));
    for (int k = d_ - 1; k >= 0; --k) {
      double c[3];
      for (int id = 0; id < cx_.count(k); ++id) {
        if (!cx_.boundary[size_t(k)][size_t(id)]) continue;
        if (!cell_circumcenter(mesh_, cx_, k, id, c))
          throw GeometryError("dual cells: boundary " + std::to_string(k) + "-simplex " +
                              vertex_list(cx_.cells[size_t(k)].data() + size_t(k + 1) * size_t(id), k + 1) +
                              " is degenerate");
        add_point(k, id, c);
      }
    }
  }

  // ---- 2D (planar and surface triangle meshes) ----
  void build_2d() {
    const int ne = cx_.count(1), n = cx_.count(0);
    // Dual segments of the edges: [c(right), c(left)] (left: the triangle on the left of a -> b).
    Incidence edges;
    edges.build(ne, m_, 3, cx_.top_cells[1]);
    out_.segments.assign(size_t(2) * size_t(ne), -1);
    for (int e = 0; e < ne; ++e) {
      const int* ab = cx_.cells[1].data() + 2 * size_t(e);
      int left = -1, right = -1;
      for (int r = edges.offsets[size_t(e)]; r < edges.offsets[size_t(e) + 1]; ++r) {
        const int t = edges.simplex[size_t(r)];
        const int ia = local_of(t, ab[0]), ib = local_of(t, ab[1]), ic = 3 - ia - ib;
        const int p[3] = {ia, ib, ic};
        (even_permutation(p, 3) ? left : right) = t;
      }
      if (edges.count(e) > 2 || (edges.count(e) == 2 && (left < 0 || right < 0)))
        throw GeometryError("dual cells: edge " + vertex_list(ab, 2) + " is not manifold (" +
                            std::to_string(edges.count(e)) + " triangles, or two on one side)");
      out_.segments[2 * size_t(e)] = right >= 0 ? top(right) : point(1, e);
      out_.segments[2 * size_t(e) + 1] = left >= 0 ? top(left) : point(1, e);
    }
    // Power cells of the vertices: the circumcentres of the triangles around v, counter-clockwise, closed
    // at a boundary vertex by its two boundary edges' circumcentres and v itself.
    Incidence around;
    around.build(n, m_, 3, mesh_.simplices);
    out_.cell_offsets.assign(1, 0);
    std::vector<int> chain;
    for (int v = 0; v < n; ++v) {
      const int count = around.count(v);
      if (count > 0) {
        const int t0 = around.simplex[size_t(around.offsets[size_t(v)])];
        // In t (v at local i): counter-clockwise from edge (v, j) to edge (v, k), j = i+1, k = i+2 (mod 3).
        auto next = [&](int t) {
          const int i = local_of(t, v);
          return cx_.neighbors[size_t(3 * t + (i + 1) % 3)];
        };
        auto prev = [&](int t) {
          const int i = local_of(t, v);
          return cx_.neighbors[size_t(3 * t + (i + 2) % 3)];
        };
        const bool closed = walk_fan(t0, count, prev, next, chain);
        if (int(chain.size()) != count)
          throw GeometryError("dual cells: the triangles around vertex " + std::to_string(v) +
                              " are not one fan (the mesh is not a manifold there)");
        if (!closed) {
          const int i = local_of(chain.front(), v);
          out_.cell_points.push_back(
              point(1, cx_.top_cells[1][size_t(3 * chain.front() + local_edge(2, i, (i + 1) % 3))]));
        }
        for (int c : chain) out_.cell_points.push_back(top(c));
        if (!closed) {
          const int i = local_of(chain.back(), v);
          out_.cell_points.push_back(
              point(1, cx_.top_cells[1][size_t(3 * chain.back() + local_edge(2, i, (i + 2) % 3))]));
          out_.cell_points.push_back(point(0, v));
        }
      }
      out_.cell_offsets.push_back(int64_t(out_.cell_points.size()));
    }
  }

  // ---- 3D ----
  void build_3d() {
    std::vector<int> face_tet;  // a (the) tetrahedron of each face, for the boundary
    dual_segments_3d(face_tet);
    dual_polygons_3d();
    power_cells_3d(face_tet);
  }

  // Dual segments of the triangles: [c(back), c(front)], front: the tetrahedron on the side of
  // (b - a) x (c - a).
  void dual_segments_3d(std::vector<int>& face_tet) {
    const int nf = cx_.count(2);
    Incidence faces;
    faces.build(nf, m_, 4, cx_.top_cells[2]);
    out_.segments.assign(size_t(2) * size_t(nf), -1);
    face_tet.assign(size_t(nf), -1);  // a (the) tetrahedron of each face, for the boundary
    for (int f = 0; f < nf; ++f) {
      const int* abc = cx_.cells[2].data() + 3 * size_t(f);
      int front = -1, back = -1;
      for (int r = faces.offsets[size_t(f)]; r < faces.offsets[size_t(f) + 1]; ++r) {
        const int t = faces.simplex[size_t(r)], x = faces.local[size_t(r)];  // face opposite local x
        const int p[4] = {local_of(t, abc[0]), local_of(t, abc[1]), local_of(t, abc[2]), x};
        (even_permutation(p, 4) ? front : back) = t;
        face_tet[size_t(f)] = t;
      }
      if (faces.count(f) > 2 || (faces.count(f) == 2 && (front < 0 || back < 0)))
        throw GeometryError("dual cells: triangle " + vertex_list(abc, 3) + " is not manifold (" +
                            std::to_string(faces.count(f)) + " tetrahedra, or two on one side)");
      out_.segments[2 * size_t(f)] = back >= 0 ? top(back) : point(2, f);
      out_.segments[2 * size_t(f) + 1] = front >= 0 ? top(front) : point(2, f);
    }
  }

  // Local (k, l) of the other two vertices of t with (a, b, k, l) an even permutation of t's order:
  // counter-clockwise about b - a from face abk to face abl.
  void others(const int* ab, int t, int& k, int& l) const {
    const int ia = local_of(t, ab[0]), ib = local_of(t, ab[1]);
    int rest[2], r = 0;
    for (int a = 0; a < 4; ++a)
      if (a != ia && a != ib) rest[r++] = a;
    const int p[4] = {ia, ib, rest[0], rest[1]};
    if (even_permutation(p, 4))
      k = rest[0], l = rest[1];
    else
      k = rest[1], l = rest[0];
  }

  // Dual polygons of the edges: the tetrahedra around ab counter-clockwise about b - a, closed at a
  // boundary edge by its two boundary triangles' circumcentres and its own.
  void dual_polygons_3d() {
    const int ne = cx_.count(1);
    Incidence edges;
    edges.build(ne, m_, 6, cx_.top_cells[1]);
    out_.polygon_offsets.assign(1, 0);
    out_.polygon_triangle_offsets.assign(1, 0);
    std::vector<int> chain;
    for (int e = 0; e < ne; ++e) {
      const int* ab = cx_.cells[1].data() + 2 * size_t(e);
      auto next = [&](int t) {
        int k, l;
        others(ab, t, k, l);
        return cx_.neighbors[size_t(4 * t + k)];
      };  // across abl
      auto prev = [&](int t) {
        int k, l;
        others(ab, t, k, l);
        return cx_.neighbors[size_t(4 * t + l)];
      };  // across abk
      const int count = edges.count(e);
      const int t0 = edges.simplex[size_t(edges.offsets[size_t(e)])];
      const bool closed = walk_fan(t0, count, prev, next, chain);
      if (int(chain.size()) != count)
        throw GeometryError("dual cells: the tetrahedra around edge " + vertex_list(ab, 2) +
                            " are not one fan (the mesh is not a manifold there)");
      add_edge_polygon(e, ab, chain, closed);
    }
  }

  // The polygon of edge e = ab from its fan of tetrahedra (chain), and the triangles between them.
  void add_edge_polygon(int e, const int* ab, const std::vector<int>& chain, bool closed) {
    if (!closed) {
      int k, l;
      others(ab, chain.front(), k, l);
      out_.polygon_points.push_back(point(2, cx_.top_cells[2][size_t(4 * chain.front() + l)]));  // face abk
      out_.polygon_triangles.push_back(cx_.top_cells[2][size_t(4 * chain.front() + l)]);
    }
    for (int c : chain) {
      out_.polygon_points.push_back(top(c));
      int k, l;
      others(ab, c, k, l);
      out_.polygon_triangles.push_back(cx_.top_cells[2][size_t(4 * c + k)]);  // face abl, towards the next
    }
    out_.polygon_triangle_offsets.push_back(int(out_.polygon_triangles.size()));
    if (!closed) {
      int k, l;
      others(ab, chain.back(), k, l);
      out_.polygon_points.push_back(point(2, cx_.top_cells[2][size_t(4 * chain.back() + k)]));  // face abl
      out_.polygon_points.push_back(point(1, e));
    }
    out_.polygon_offsets.push_back(int(out_.polygon_points.size()));
  }

  // Per vertex (CSR): its edges, and its boundary triangles.
  struct VertexStars {
    std::vector<int> edges_offsets, edges, boundary_faces_offsets, boundary_faces;
  };

  VertexStars vertex_stars() const {
    const int nf = cx_.count(2), ne = cx_.count(1), n = cx_.count(0);
    VertexStars st;
    std::vector<int>& vertex_edges_offsets = st.edges_offsets;
    std::vector<int>& boundary_faces_offsets = st.boundary_faces_offsets;
    vertex_edges_offsets.assign(size_t(n) + 1, 0);
    for (int e = 0; e < ne; ++e)
      for (int a = 0; a < 2; ++a) ++vertex_edges_offsets[size_t(cx_.cells[1][2 * size_t(e) + size_t(a)]) + 1];
    boundary_faces_offsets.assign(size_t(n) + 1, 0);
    for (int f = 0; f < nf; ++f)
      if (cx_.boundary[2][size_t(f)])
        for (int a = 0; a < 3; ++a) ++boundary_faces_offsets[size_t(cx_.cells[2][3 * size_t(f) + size_t(a)]) + 1];
    for (int v = 0; v < n; ++v) {
      vertex_edges_offsets[size_t(v) + 1] += vertex_edges_offsets[size_t(v)];
      boundary_faces_offsets[size_t(v) + 1] += boundary_faces_offsets[size_t(v)];
    }
    st.edges.resize(size_t(vertex_edges_offsets.back()));
    st.boundary_faces.resize(size_t(boundary_faces_offsets.back()));
    {
      std::vector<int> fill(vertex_edges_offsets.begin(), vertex_edges_offsets.end() - 1);
      for (int e = 0; e < ne; ++e)
        for (int a = 0; a < 2; ++a) {
          const int v = cx_.cells[1][2 * size_t(e) + size_t(a)];
          st.edges[size_t(fill[size_t(v)]++)] = e;
        }
      std::vector<int> fillf(boundary_faces_offsets.begin(), boundary_faces_offsets.end() - 1);
      for (int f = 0; f < nf; ++f)
        if (cx_.boundary[2][size_t(f)])
          for (int a = 0; a < 3; ++a) {
            const int v = cx_.cells[2][3 * size_t(f) + size_t(a)];
            st.boundary_faces[size_t(fillf[size_t(v)]++)] = f;
          }
    }
    return st;
  }

  // Power cells: the polygons of the edges at v, outward (reversed when v is the edge's second vertex),
  // and at a boundary vertex the quadrilaterals [v, c(vp), c(f), c(vq)] of its boundary triangles f.
  void power_cells_3d(const std::vector<int>& face_tet) {
    const int n = cx_.count(0);
    const VertexStars st = vertex_stars();
    out_.cell_offsets.assign(1, 0);
    for (int v = 0; v < n; ++v) {
      const int e0 = st.edges_offsets[size_t(v)], e1 = st.edges_offsets[size_t(v) + 1];
      const int f0 = st.boundary_faces_offsets[size_t(v)], f1 = st.boundary_faces_offsets[size_t(v) + 1];
      if (e1 > e0) {
        out_.cell_points.push_back(e1 - e0 + f1 - f0);
        for (int r = e0; r < e1; ++r) {
          const int e = st.edges[size_t(r)];
          const int p0 = out_.polygon_offsets[size_t(e)], p1 = out_.polygon_offsets[size_t(e) + 1];
          out_.cell_points.push_back(p1 - p0);
          if (cx_.cells[1][2 * size_t(e)] == v)
            for (int p = p0; p < p1; ++p) out_.cell_points.push_back(out_.polygon_points[size_t(p)]);
          else
            for (int p = p1 - 1; p >= p0; --p) out_.cell_points.push_back(out_.polygon_points[size_t(p)]);
        }
        for (int r = f0; r < f1; ++r) add_boundary_quadrilateral(v, st.boundary_faces[size_t(r)], face_tet);
      }
      out_.cell_offsets.push_back(int64_t(out_.cell_points.size()));
    }
  }

  // The quadrilateral [v, c(vp), c(f), c(vq)] of boundary triangle f at v, facing out of its tetrahedron.
  void add_boundary_quadrilateral(int v, int f, const std::vector<int>& face_tet) {
    const int t = face_tet[size_t(f)];
    const int* fv = cx_.cells[2].data() + 3 * size_t(f);
    int p = -1, q = -1;
    for (int a = 0; a < 3; ++a)
      if (fv[a] != v) (p < 0 ? p : q) = fv[a];
    const int iv = local_of(t, v), ip = local_of(t, p), iq = local_of(t, q), ix = 6 - iv - ip - iq;
    const int perm[4] = {iv, ip, iq, ix};
    if (even_permutation(perm, 4)) std::swap(p, q);  // (p - v) x (q - v) must point away from x
    const int lp = local_edge(3, iv, local_of(t, p)), lq = local_edge(3, iv, local_of(t, q));
    out_.cell_points.push_back(4);
    out_.cell_points.push_back(point(0, v));
    out_.cell_points.push_back(point(1, cx_.top_cells[1][size_t(6 * t + lp)]));
    out_.cell_points.push_back(point(2, f));
    out_.cell_points.push_back(point(1, cx_.top_cells[1][size_t(6 * t + lq)]));
  }
};

}  // namespace

DualCells dual_cells(const Mesh& mesh, const Complex& complex) {
  if (complex.dim != 2 && complex.dim != 3) throw GeometryError("dual cells: the mesh must be of dimension 2 or 3");
  if (complex.nonmanifold_facets > 0)
    throw GeometryError("dual cells: " + std::to_string(complex.nonmanifold_facets) +
                        " facets have more than two cofaces (the mesh is not a manifold)");
  DualCells out;
  Builder(mesh, complex, out).run();
  return out;
}

std::vector<double> simplex_circumcenters(const Mesh& mesh, const Complex& complex, int k) {
  const int amb = mesh.ambient_dim, count = complex.count(k);
  std::vector<double> out(size_t(count) * size_t(amb), std::numeric_limits<double>::quiet_NaN());
  for (int id = 0; id < count; ++id) cell_circumcenter(mesh, complex, k, id, out.data() + size_t(amb) * size_t(id));
  return out;
}

}  // namespace hot
