// Defects that make a mesh no embedding of its domain (include/hot/core/mesh.hpp): inverted, duplicated,
// folded and overlapping top simplices.
//
// inverted:    full-dimensional meshes: negative signed volume, unless every simplex is negative (a mesh that
//              is consistently reversed is oriented, not inverted).
// duplicated:  the vertex set of an earlier top simplex (any order).
// folded:      an interior facet whose two cofaces' opposite vertices lie on the same side of it (a fold, or
//              two simplices stacked on one facet) — orientation-independent, from the geometry alone; facets
//              with three or more cofaces are non-manifold (Complex::nonmanifold_facets), not counted here.
// overlapping: a top simplex that contains, strictly inside, a vertex that is not one of its own (and that some
//              simplex uses: the hidden vertices of a regular triangulation lie inside simplices legitimately) or
//              the centroid of another top simplex: a uniform grid over the points (cell ~ the mean simplex size)
//              and a barycentric test per simplex and candidate. Overlaps that cover neither a vertex nor a
//              centroid are not seen; folds and duplicates always are (above).
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

namespace {

// Barycentric coordinates of x in the full-dimensional simplex p (d+1 points, d coords); false if degenerate.
bool barycentric(int d, const double* p, const double* x, double* lambda) {
  if (d == 2) {
    const double ax = p[2] - p[0], ay = p[3] - p[1], bx = p[4] - p[0], by = p[5] - p[1];
    const double det = ax * by - ay * bx;
    if (!(std::abs(det) > 0)) return false;
    const double rx = x[0] - p[0], ry = x[1] - p[1];
    lambda[1] = (rx * by - ry * bx) / det;
    lambda[2] = (ax * ry - ay * rx) / det;
    lambda[0] = 1 - lambda[1] - lambda[2];
    return true;
  }
  double e[3][3], r[3];
  for (int c = 0; c < 3; ++c) {
    for (int a = 0; a < 3; ++a) e[c][a] = p[3 * (a + 1) + c] - p[c];
    r[c] = x[c] - p[c];
  }
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double det = det3(e);
  if (!(std::abs(det) > 0)) return false;
  double sum = 0;
  for (int a = 0; a < 3; ++a) {  // Cramer
    double m[3][3];
    for (int c = 0; c < 3; ++c)
      for (int b = 0; b < 3; ++b) m[c][b] = b == a ? r[c] : e[c][b];
    lambda[a + 1] = det3(m) / det;
    sum += lambda[a + 1];
  }
  lambda[0] = 1 - sum;
  return true;
}

}  // namespace

namespace {

// duplicated: sorted vertex sets, sorted
void count_duplicated(const Mesh& mesh, MeshDefects& out) {
  const int m = mesh.num_simplices(), s = mesh.simplex_size();
  std::vector<std::pair<std::array<int, 4>, int>> keys(static_cast<size_t>(m));
  for (int t = 0; t < m; ++t) {
    std::array<int, 4> key{-1, -1, -1, -1};
    std::copy_n(mesh.simplex(t), s, key.begin());
    for (int i = 1; i < s; ++i)  // insertion sort of <= 4 ids (std::sort here trips gcc's -Warray-bounds)
      for (int j = i; j > 0 && key[size_t(j - 1)] > key[size_t(j)]; --j) std::swap(key[size_t(j - 1)], key[size_t(j)]);
    keys[size_t(t)] = {key, t};
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) {
      ++out.duplicated;
      const int later = std::max(keys[i].second, keys[i - 1].second);
      if (out.first_duplicated < 0 || later < out.first_duplicated) out.first_duplicated = later;
    }
}

// inverted
void count_inverted(const Mesh& mesh, MeshDefects& out) {
  const int m = mesh.num_simplices(), s = mesh.simplex_size(), d = mesh.dim;
  std::vector<double> vol(static_cast<size_t>(m));
  int negative = 0, first_negative = -1;
  for (int t = 0; t < m; ++t) {
    double pts[12];
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(mesh.simplex(t)[a]), d, pts + a * d);
    vol[size_t(t)] = signed_volume(d, pts);
    if (vol[size_t(t)] < 0 && negative++ == 0) first_negative = t;
  }
  if (negative < m) {
    out.inverted = negative;
    out.first_inverted = first_negative;
  }
}

// folded: across every interior facet with two cofaces (the complex's neighbours)
void count_folded(const Mesh& mesh, const Complex& complex, MeshDefects& out) {
  const int m = mesh.num_simplices(), s = mesh.simplex_size(), d = mesh.dim;
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) {
      const int u = complex.neighbors[size_t(s) * size_t(t) + size_t(a)];
      if (u <= t) continue;
      double pts[12];
      int c = 0;
      for (int b = 0; b < s; ++b)
        if (b != a) std::copy_n(mesh.point(v[b]), d, pts + (c++) * d);
      const int* w = mesh.simplex(u);
      int opposite = -1;
      for (int b = 0; b < s; ++b)
        if (std::find(v, v + s, w[b]) == v + s) opposite = w[b];
      if (opposite < 0) continue;  // a duplicate (counted above)
      std::copy_n(mesh.point(v[a]), d, pts + d * d);
      const double side_t = signed_volume(d, pts);
      std::copy_n(mesh.point(opposite), d, pts + d * d);
      const double side_u = signed_volume(d, pts);
      if ((side_t > 0 && side_u > 0) || (side_t < 0 && side_u < 0)) {
        const int later = std::max(t, u);
        if (out.folded_facets++ == 0 || later < out.first_folded) out.first_folded = later;
      }
    }
  }
}

// The overlap candidates, the vertices (0..n-1) and the centroids of the top simplices (n..n+m-1), bucketed
// in a uniform grid (cell ~ the mean simplex size).
struct CandidateGrid {
  const Mesh& mesh;
  int d, s, n, m, np;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, h = 0;
  int dims[3] = {1, 1, 1};
  std::vector<double> centroid;
  std::vector<char> used;  // unreferenced (hidden) vertices are no overlap
  std::vector<int> start, order;

  explicit CandidateGrid(const Mesh& mesh_)
      : mesh(mesh_),
        d(mesh_.dim),
        s(mesh_.simplex_size()),
        n(mesh_.num_vertices()),
        m(mesh_.num_simplices()),
        np(n + m) {}
  int cell_of(const double* x, int c) const { return std::clamp(int((x[c] - lo[c]) / h), 0, dims[c] - 1); }
  const double* point_of(int p) const { return p < n ? mesh.point(p) : centroid.data() + size_t(p - n) * size_t(d); }

  // false when the vertices span no extent (nothing can overlap)
  bool build() {
    for (int c = 0; c < d; ++c) lo[c] = std::numeric_limits<double>::infinity(), hi[c] = -lo[c];
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) lo[c] = std::min(lo[c], mesh.point(i)[c]), hi[c] = std::max(hi[c], mesh.point(i)[c]);
    double extent = 0;
    for (int c = 0; c < d; ++c) extent = std::max(extent, hi[c] - lo[c]);
    if (!(extent > 0)) return false;
    const double cells_per_axis = std::clamp(std::pow(double(np), 1.0 / d), 1.0, d == 2 ? 4096.0 : 256.0);
    h = extent / cells_per_axis * (1 + 1e-9);
    for (int c = 0; c < d; ++c) dims[c] = std::max(1, int((hi[c] - lo[c]) / h) + 1);
    centroid.assign(size_t(m) * size_t(d), 0.0);
    for (int t = 0; t < m; ++t)
      for (int a = 0; a < s; ++a)
        for (int c = 0; c < d; ++c)
          centroid[size_t(t) * size_t(d) + size_t(c)] += mesh.point(mesh.simplex(t)[a])[c] / s;
    used.assign(static_cast<size_t>(n), 0);
    for (const int v : mesh.simplices)
      if (v >= 0 && v < n) used[size_t(v)] = 1;
    const size_t ncells = size_t(dims[0]) * size_t(dims[1]) * size_t(dims[2]);
    start.assign(ncells + 1, 0);
    order.assign(static_cast<size_t>(np), 0);
    std::vector<size_t> cell(static_cast<size_t>(np));
    for (int p = 0; p < np; ++p) {
      const double* x = point_of(p);
      size_t id = 0;
      for (int c = d - 1; c >= 0; --c) id = id * size_t(dims[c]) + size_t(cell_of(x, c));
      cell[size_t(p)] = id;
      ++start[id + 1];
    }
    for (size_t i = 0; i < ncells; ++i) start[i + 1] += start[i];
    {
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (int p = 0; p < np; ++p) order[size_t(fill[cell[size_t(p)]]++)] = p;
    }
    return true;
  }

  // Whether top simplex t contains, strictly inside, a candidate that is not its own.
  bool overlaps(int t) const {
    const int* v = mesh.simplex(t);
    double pts[12];
    int clo[3] = {0, 0, 0}, chi[3] = {0, 0, 0};
    double blo[3] = {0, 0, 0}, bhi[3] = {0, 0, 0};
    for (int c = 0; c < d; ++c)
      clo[c] = std::numeric_limits<int>::max(), chi[c] = -1, blo[c] = std::numeric_limits<double>::infinity(),
      bhi[c] = -blo[c];
    for (int a = 0; a < s; ++a) {
      std::copy_n(mesh.point(v[a]), d, pts + a * d);
      for (int c = 0; c < d; ++c) blo[c] = std::min(blo[c], pts[a * d + c]), bhi[c] = std::max(bhi[c], pts[a * d + c]);
      for (int c = 0; c < d; ++c) {
        const int k = cell_of(pts + a * d, c);
        clo[c] = std::min(clo[c], k), chi[c] = std::max(chi[c], k);
      }
    }
    bool overlap = false;
    for (int k2 = clo[2]; k2 <= chi[2] && !overlap; ++k2)
      for (int k1 = clo[1]; k1 <= chi[1] && !overlap; ++k1)
        for (int k0 = clo[0]; k0 <= chi[0] && !overlap; ++k0) {
          const size_t id = (size_t(k2) * size_t(dims[1]) + size_t(k1)) * size_t(dims[0]) + size_t(k0);
          for (int q = start[id]; q < start[id + 1] && !overlap; ++q) {
            const int p = order[size_t(q)];
            const double* x = point_of(p);
            bool in_box = true;
            for (int c = 0; c < d; ++c) in_box = in_box && x[c] > blo[c] && x[c] < bhi[c];
            if (!in_box || p == n + t || (p < n && !used[size_t(p)]) || std::find(v, v + s, p) != v + s) continue;
            double lambda[4];
            if (!barycentric(d, pts, x, lambda)) continue;
            overlap = *std::min_element(lambda, lambda + s) > 1e-9;
          }
        }
    return overlap;
  }
};

// overlapping: candidates = vertices and centroids, bucketed in a uniform grid
void count_overlapping(const Mesh& mesh, MeshDefects& out) {
  CandidateGrid grid(mesh);
  if (!grid.build()) return;
  tbb::combinable<std::pair<int, int>> found([] { return std::pair<int, int>{0, std::numeric_limits<int>::max()}; });
  tbb::parallel_for(tbb::blocked_range<int>(0, mesh.num_simplices(), 1024), [&](const tbb::blocked_range<int>& range) {
    auto& [count, first] = found.local();
    for (int t = range.begin(); t != range.end(); ++t)
      if (grid.overlaps(t)) {
        ++count;
        first = std::min(first, t);
      }
  });
  found.combine_each([&](const std::pair<int, int>& f) {
    out.overlapping += f.first;
    if (f.first > 0 && (out.first_overlapping < 0 || f.second < out.first_overlapping))
      out.first_overlapping = f.second;
  });
}

}  // namespace

MeshDefects mesh_defects(const Mesh& mesh) { return mesh_defects(mesh, build_complex(mesh)); }

MeshDefects mesh_defects(const Mesh& mesh, const Complex& complex) {
  MeshDefects out;
  const bool full = mesh.dim == mesh.ambient_dim;
  if (mesh.num_simplices() == 0) return out;
  count_duplicated(mesh, out);
  if (!full) return out;
  count_inverted(mesh, out);
  count_folded(mesh, complex, out);
  count_overlapping(mesh, out);
  return out;
}

std::string MeshDefects::describe(int dim) const {
  std::ostringstream o;
  const char* simplices = dim == 3 ? "tetrahedra" : "triangles";
  const char* facets = dim == 3 ? "triangles" : "edges";
  auto item = [&](int count, const std::string& what, int first) {
    if (!count) return;
    if (o.tellp() > 0) o << "; ";
    o << count << " " << what << " (the first is simplex " << first << ")";
  };
  item(inverted, std::string("inverted ") + simplices + " (negative signed volume)", first_inverted);
  item(duplicated, std::string("duplicated ") + simplices + " (the vertices of an earlier one)", first_duplicated);
  item(folded_facets, std::string("folded interior ") + facets + " (both neighbours on the same side)", first_folded);
  item(overlapping, std::string("overlapping ") + simplices + " (containing another's vertex or centroid)",
       first_overlapping);
  return o.str();
}

}  // namespace hot
