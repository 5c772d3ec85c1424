// transfer_references (mesh.hpp): the reference tags of a mesh given to a remeshing of the same domain.
//
// Point location by a uniform grid over the bounding box of `from` (about one simplex per cell): every
// simplex of `from` is listed in the cells its bounding box meets; a point is looked up in its cell. Nearest
// centroids are found by searching rings of cells around the point's cell until no closer one can exist.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

namespace {

class Grid {
 public:
  // Cells of about `per_cell` items over the box of `coords` (n points of dimension d).
  Grid(int d, const std::vector<double>& coords, size_t items) : d_(d) {
    lo_.fill(std::numeric_limits<double>::max());
    hi_.fill(-std::numeric_limits<double>::max());
    for (size_t i = 0; i + size_t(d) <= coords.size(); i += size_t(d))
      for (int c = 0; c < d; ++c)
        lo_[size_t(c)] = std::min(lo_[size_t(c)], coords[i + size_t(c)]),
        hi_[size_t(c)] = std::max(hi_[size_t(c)], coords[i + size_t(c)]);
    double volume = 1;
    for (int c = 0; c < d; ++c) volume *= std::max(hi_[size_t(c)] - lo_[size_t(c)], 1e-300);
    const double cell = std::pow(volume / double(std::max<size_t>(items, 1)), 1.0 / d);
    for (int c = 0; c < 3; ++c) {
      size_[size_t(c)] = 1;
      if (c < d && cell > 0 && std::isfinite(cell))
        size_[size_t(c)] = int(std::clamp((hi_[size_t(c)] - lo_[size_t(c)]) / cell, 1.0, 2048.0));
      step_[size_t(c)] = c < d ? std::max(hi_[size_t(c)] - lo_[size_t(c)], 1e-300) / size_[size_t(c)] : 1;
    }
    cells_.resize(size_t(size_[0]) * size_t(size_[1]) * size_t(size_[2]));
  }
  int coord(int c, double x) const {
    return std::clamp(int(std::floor((x - lo_[size_t(c)]) / step_[size_t(c)])), 0, size_[size_t(c)] - 1);
  }
  size_t index(int i, int j, int k) const {
    return (size_t(k) * size_t(size_[1]) + size_t(j)) * size_t(size_[0]) + size_t(i);
  }
  // Lists `item` in every cell of the box [lo, hi].
  void insert_box(int item, const double* lo, const double* hi) {
    int a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    for (int c = 0; c < d_; ++c) a[c] = coord(c, lo[c]), b[c] = coord(c, hi[c]);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) cells_[index(i, j, k)].push_back(item);
  }
  const std::vector<int>& at(const double* p) const {
    int q[3] = {0, 0, 0};
    for (int c = 0; c < d_; ++c) q[c] = coord(c, p[c]);
    return cells_[index(q[0], q[1], q[2])];
  }
  // Calls visit(item) for the items of the cells at Chebyshev ring r around p's cell; false when the ring is
  // wholly outside the grid.
  template <typename Visit>
  bool ring(const double* p, int r, Visit&& visit) const {
    int q[3] = {0, 0, 0};
    for (int c = 0; c < d_; ++c) q[c] = coord(c, p[c]);
    bool any = false;
    const int rk = d_ == 3 ? r : 0;
    for (int k = q[2] - rk; k <= q[2] + rk; ++k)
      for (int j = q[1] - r; j <= q[1] + r; ++j)
        for (int i = q[0] - r; i <= q[0] + r; ++i) {
          if (std::max({std::abs(i - q[0]), std::abs(j - q[1]), std::abs(k - q[2])}) != r) continue;
          if (i < 0 || j < 0 || k < 0 || i >= size_[0] || j >= size_[1] || k >= size_[2]) continue;
          any = true;
          for (int item : cells_[index(i, j, k)]) visit(item);
        }
    return any || r == 0;
  }
  double min_step() const {
    double s = step_[0];
    for (int c = 1; c < d_; ++c) s = std::min(s, step_[size_t(c)]);
    return s;
  }
  int max_rings() const { return std::max({size_[0], size_[1], size_[2]}); }

 private:
  int d_;
  std::array<double, 3> lo_{}, hi_{}, step_{};
  std::array<int, 3> size_{};
  std::vector<std::vector<int>> cells_;
};

// Centroids of `count` cells of `per` vertex ids each.
std::vector<double> centroids(const Mesh& mesh, const int* ids, int per, int count) {
  const int a = mesh.ambient_dim;
  std::vector<double> out(size_t(count) * size_t(a), 0.0);
  for (int t = 0; t < count; ++t)
    for (int v = 0; v < per; ++v)
      for (int c = 0; c < a; ++c)
        out[size_t(t) * size_t(a) + size_t(c)] += mesh.point(ids[size_t(t) * size_t(per) + size_t(v)])[c] / per;
  return out;
}

// The item whose point (in `points`, dimension d) is nearest p.
int nearest(const Grid& grid, int d, const std::vector<double>& points, const double* p) {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::max();
  for (int r = 0; r <= grid.max_rings(); ++r) {
    grid.ring(p, r, [&](int item) {
      double d2 = 0;
      for (int c = 0; c < d; ++c) {
        const double x = points[size_t(item) * size_t(d) + size_t(c)] - p[c];
        d2 += x * x;
      }
      if (d2 < best_d2 || (d2 == best_d2 && item < best)) best_d2 = d2, best = item;
    });
    // every item not yet seen is at least r cells away
    if (best >= 0 && std::sqrt(best_d2) <= r * grid.min_step()) break;
  }
  return best;
}

// Barycentric containment of p in the simplex (full-dimensional meshes), with a relative tolerance.
bool contains(const Mesh& mesh, const int* v, const double* p) {
  const int d = mesh.ambient_dim;
  const double* x0 = mesh.point(v[0]);
  double m[3][3], rhs[3];
  for (int c = 0; c < d; ++c) {
    for (int k = 0; k < d; ++k) m[c][k] = mesh.point(v[k + 1])[c] - x0[c];
    rhs[c] = p[c] - x0[c];
  }
  double lambda[3];
  if (d == 2) {
    const double det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if (det == 0) return false;
    lambda[0] = (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det;
    lambda[1] = (m[0][0] * rhs[1] - rhs[0] * m[1][0]) / det;
  } else {
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (det == 0) return false;
    for (int k = 0; k < 3; ++k) {
      double mk[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) mk[r][c] = c == k ? rhs[r] : m[r][c];
      lambda[k] = (mk[0][0] * (mk[1][1] * mk[2][2] - mk[1][2] * mk[2][1]) -
                   mk[0][1] * (mk[1][0] * mk[2][2] - mk[1][2] * mk[2][0]) +
                   mk[0][2] * (mk[1][0] * mk[2][1] - mk[1][1] * mk[2][0])) /
                  det;
    }
  }
  double sum = 0;
  const double eps = 1e-12;
  for (int k = 0; k < d; ++k) {
    if (lambda[k] < -eps) return false;
    sum += lambda[k];
  }
  return sum <= 1 + eps;
}

// Facets with one coface, oriented outward for a positively oriented simplex (the face opposite vertex i).
std::vector<int> boundary_facets(const Mesh& mesh) {
  const int d = mesh.dim, m = mesh.num_simplices();
  static const int tet_faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  static const int tri_edges[3][2] = {{1, 2}, {2, 0}, {0, 1}};
  struct Facet {
    std::array<int, 3> key;
    int simplex, face;
  };
  std::vector<Facet> facets;
  facets.reserve(size_t(m) * size_t(d + 1));
  for (int t = 0; t < m; ++t)
    for (int f = 0; f <= d; ++f) {
      std::array<int, 3> key{-1, -1, -1};
      for (int a = 0; a < d; ++a) key[size_t(a)] = mesh.simplex(t)[d == 3 ? tet_faces[f][a] : tri_edges[f][a]];
      // (a swap network, not std::sort: GCC 12's -Warray-bounds misfires on std::sort of a short array)
      if (key[0] > key[1]) std::swap(key[0], key[1]);
      if (d == 3) {
        if (key[1] > key[2]) std::swap(key[1], key[2]);
        if (key[0] > key[1]) std::swap(key[0], key[1]);
      }
      facets.push_back({key, t, f});
    }
  std::sort(facets.begin(), facets.end(),
            [](const Facet& x, const Facet& y) { return x.key != y.key ? x.key < y.key : x.simplex < y.simplex; });
  std::vector<int> out;
  for (size_t i = 0; i < facets.size();) {
    size_t j = i;
    while (j < facets.size() && facets[j].key == facets[i].key) ++j;
    if (j - i == 1)
      for (int a = 0; a < d; ++a)
        out.push_back(
            mesh.simplex(facets[i].simplex)[d == 3 ? tet_faces[facets[i].face][a] : tri_edges[facets[i].face][a]]);
    i = j;
  }
  return out;
}

}  // namespace

void transfer_references(const Mesh& from, Mesh& to, const std::vector<int>& vertex_origin) {
  if (from.ambient_dim != to.ambient_dim || from.dim != to.dim)
    throw Error("transfer_references: meshes of different dimensions");
  const int a = to.ambient_dim;
  if (!from.vertex_refs.empty()) {
    if (vertex_origin.size() != size_t(to.num_vertices()))
      throw Error("transfer_references: vertex_origin has the wrong size");
    to.vertex_refs.resize(size_t(to.num_vertices()));
    for (size_t i = 0; i < vertex_origin.size(); ++i) {
      const int o = vertex_origin[i];
      to.vertex_refs[i] = o >= 0 && o < from.num_vertices() ? from.vertex_refs[size_t(o)] : 0;
    }
  }
  const int m0 = from.num_simplices();
  if (!from.simplex_refs.empty() && m0 > 0) {
    const std::vector<double> c0 = centroids(from, from.simplices.data(), from.simplex_size(), m0);
    Grid grid(a, from.positions, size_t(m0));
    std::vector<double> lo(static_cast<size_t>(a)), hi(static_cast<size_t>(a));
    for (int t = 0; t < m0; ++t) {
      for (int c = 0; c < a; ++c) lo[size_t(c)] = std::numeric_limits<double>::max(), hi[size_t(c)] = -lo[size_t(c)];
      for (int v = 0; v < from.simplex_size(); ++v)
        for (int c = 0; c < a; ++c) {
          const double x = from.point(from.simplex(t)[v])[c];
          lo[size_t(c)] = std::min(lo[size_t(c)], x), hi[size_t(c)] = std::max(hi[size_t(c)], x);
        }
      grid.insert_box(t, lo.data(), hi.data());
    }
    Grid centroid_grid(a, c0, size_t(m0));
    for (int t = 0; t < m0; ++t) centroid_grid.insert_box(t, &c0[size_t(t) * size_t(a)], &c0[size_t(t) * size_t(a)]);
    const int m = to.num_simplices();
    const std::vector<double> c1 = centroids(to, to.simplices.data(), to.simplex_size(), m);
    to.simplex_refs.assign(size_t(m), 0);
    if (!from.simplex_entities.empty()) to.simplex_entities.assign(size_t(m), 0);
    const bool full = from.dim == from.ambient_dim;
    for (int t = 0; t < m; ++t) {
      const double* p = &c1[size_t(t) * size_t(a)];
      int found = -1;
      if (full)
        for (int s : grid.at(p))
          if (contains(from, from.simplex(s), p) && (found < 0 || s < found)) found = s;
      if (found < 0) found = nearest(centroid_grid, a, c0, p);
      to.simplex_refs[size_t(t)] = found >= 0 ? from.simplex_refs[size_t(found)] : 0;
      if (found >= 0 && !from.simplex_entities.empty())
        to.simplex_entities[size_t(t)] = from.simplex_entities[size_t(found)];
    }
  }
  const int k0 = from.num_boundary_faces();
  if (k0 > 0 && to.num_simplices() > 0) {
    const std::vector<double> c0 = centroids(from, from.boundary_faces.data(), from.dim, k0);
    Grid grid(a, c0, size_t(k0));
    for (int f = 0; f < k0; ++f) grid.insert_box(f, &c0[size_t(f) * size_t(a)], &c0[size_t(f) * size_t(a)]);
    to.boundary_faces = boundary_facets(to);
    const int k = to.num_boundary_faces();
    const std::vector<double> c1 = centroids(to, to.boundary_faces.data(), to.dim, k);
    to.boundary_face_refs.assign(size_t(k), 0);
    to.boundary_face_entities.assign(from.boundary_face_entities.empty() ? 0 : size_t(k), 0);
    for (int f = 0; f < k; ++f) {
      const int near = nearest(grid, a, c0, &c1[size_t(f) * size_t(a)]);
      if (near >= 0 && !from.boundary_face_refs.empty())
        to.boundary_face_refs[size_t(f)] = from.boundary_face_refs[size_t(near)];
      if (near >= 0 && !from.boundary_face_entities.empty())
        to.boundary_face_entities[size_t(f)] = from.boundary_face_entities[size_t(near)];
    }
    if (from.boundary_face_refs.empty()) to.boundary_face_refs.clear();
  }
  to.ref_names.insert(from.ref_names.begin(), from.ref_names.end());  // the names of the refs handed over
}

}  // namespace hot
