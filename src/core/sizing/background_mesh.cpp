// Sizing fields on a background mesh: per-vertex sizes (read from the Medit .sol beside the mesh by hot::io,
// read_background_sizing), interpolated linearly (P1) in the simplex that contains the point, and the nearest
// vertex's size outside the mesh. Point location: a uniform grid of buckets over the mesh's bounding box,
// each bucket listing the simplices whose bounding boxes meet it; the nearest vertex: a second grid of the
// vertices searched in rings of buckets. Flat arrays only (no CGAL in hot::core).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/core/sizing.hpp"

namespace hot::detail {

namespace {

// "1,234"
std::string with_commas(long long n) {
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

// A uniform grid of buckets over a box, each listing items (CSR).
struct BucketGrid {
  int dim = 2;
  double lo[3] = {0, 0, 0}, cell = 1;
  int n[3] = {1, 1, 1};
  std::vector<int> offset, entry;

  void setup(int d, const double* box_lo, const double* box_hi, long long items) {
    dim = d;
    double extent = 0, volume = 1;
    for (int c = 0; c < d; ++c) extent = std::max(extent, box_hi[c] - box_lo[c]);
    if (!(extent > 0)) extent = 1;
    for (int c = 0; c < d; ++c) volume *= std::max(box_hi[c] - box_lo[c], 1e-6 * extent);
    // about one item per bucket
    cell = std::pow(volume / double(std::max<long long>(items, 1)), 1.0 / d);
    for (int c = 0; c < d; ++c) {
      lo[c] = box_lo[c];
      n[c] = std::clamp(int(std::ceil((box_hi[c] - box_lo[c]) / cell)), 1, 4096);
    }
  }
  int coordinate(int c, double x) const { return std::clamp(int(std::floor((x - lo[c]) / cell)), 0, n[c] - 1); }
  int index(const int* k) const { return k[0] + n[0] * (k[1] + n[1] * (dim == 3 ? k[2] : 0)); }
  int count() const { return n[0] * n[1] * (dim == 3 ? n[2] : 1); }
  // Fills the buckets: ranges(item, klo, khi) gives the bucket range of each item.
  template <class Ranges>
  void fill(int items, Ranges&& ranges) {
    offset.assign(size_t(count()) + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int> cursor;
      if (pass == 1) {
        for (int b = 0; b < count(); ++b) offset[size_t(b) + 1] += offset[size_t(b)];
        entry.resize(size_t(offset.back()));
        cursor.assign(offset.begin(), offset.end() - 1);
      }
      for (int t = 0; t < items; ++t) {
        int klo[3] = {0, 0, 0}, khi[3] = {0, 0, 0}, k[3];
        ranges(t, klo, khi);
        for (k[2] = klo[2]; k[2] <= khi[2]; ++k[2])
          for (k[1] = klo[1]; k[1] <= khi[1]; ++k[1])
            for (k[0] = klo[0]; k[0] <= khi[0]; ++k[0]) {
              const int b = index(k);
              if (pass == 0)
                ++offset[size_t(b) + 1];
              else
                entry[size_t(cursor[size_t(b)]++)] = t;
            }
      }
    }
  }
};

class BackgroundMeshSizing final : public SizingField {
 public:
  BackgroundMeshSizing(const Mesh& mesh, std::vector<double> sizes, int dim, const std::string& name)
      : path_(name), dim_(dim) {
    if (mesh.dim != dim || mesh.ambient_dim != dim)
      throw InputError(path_, 0,
                       "background mesh of dimension " + std::to_string(mesh.dim) + " in R^" +
                           std::to_string(mesh.ambient_dim) + ", but the sizes are asked for a " + std::to_string(dim) +
                           "D domain (expected " + (dim == 2 ? "triangles in the plane" : "tetrahedra") + ")");
    if (mesh.num_simplices() == 0)
      throw InputError(path_, 0, "the background mesh has no " + std::string(dim == 2 ? "triangles" : "tetrahedra"));
    if (sizes.size() != size_t(mesh.num_vertices()))
      throw Error("background mesh " + path_ + ": " + std::to_string(sizes.size()) + " sizes for " +
                  std::to_string(mesh.num_vertices()) + " vertices");
    for (size_t v = 0; v < sizes.size(); ++v)
      if (!std::isfinite(sizes[v]) || !(sizes[v] > 0))
        throw Error("background mesh " + path_ + ": the size of vertex " + std::to_string(v + 1) + " is " +
                    std::to_string(sizes[v]) + ": sizes must be positive and finite");
    positions_ = mesh.positions;
    simplices_ = mesh.simplices;
    sizes_ = std::move(sizes);
    build();
  }
  int dim() const override { return dim_; }
  double size(const double* x) const override {
    double g[3];
    return size_and_gradient(x, g);
  }
  double size_and_gradient(const double* x, double* gradient) const override {
    const int d = dim_, s = d + 1;
    int k[3] = {0, 0, 0};
    for (int c = 0; c < d; ++c) k[c] = simplex_grid_.coordinate(c, x[c]);
    bool in_box = true;
    for (int c = 0; c < d; ++c) in_box = in_box && x[c] >= box_lo_[c] && x[c] <= box_hi_[c];
    if (in_box) {
      const int b = simplex_grid_.index(k);
      for (int j = simplex_grid_.offset[size_t(b)]; j < simplex_grid_.offset[size_t(b) + 1]; ++j) {
        const int t = simplex_grid_.entry[size_t(j)];
        double lambda[4];
        barycentric(t, x, lambda);
        bool inside = true;
        for (int a = 0; a < s; ++a) inside = inside && lambda[a] >= -1e-12;
        if (!inside) continue;
        double h = 0;
        for (int a = 0; a < s; ++a) h += lambda[a] * sizes_[size_t(simplices_[size_t(s * t + a)])];
        for (int c = 0; c < d; ++c) gradient[c] = gradient_[size_t(d * t + c)];
        return h;
      }
    }
    for (int c = 0; c < d; ++c) gradient[c] = 0;
    return sizes_[size_t(nearest_vertex(x))];
  }
  std::string description() const override {
    return "background mesh " + path_ + " (" + with_commas(static_cast<long long>(sizes_.size())) + " vertices)";
  }

 private:
  void barycentric(int t, const double* x, double* lambda) const {
    const int d = dim_;
    const double* p0 = &positions_[size_t(d) * size_t(simplices_[size_t((d + 1) * t)])];
    const double* M = &inverse_[size_t(d * d * t)];
    double sum = 0;
    for (int a = 0; a < d; ++a) {
      double l = 0;
      for (int c = 0; c < d; ++c) l += M[d * a + c] * (x[c] - p0[c]);
      lambda[a + 1] = l;
      sum += l;
    }
    lambda[0] = 1 - sum;
  }

  int nearest_vertex(const double* x) const {
    const int d = dim_;
    int k0[3] = {0, 0, 0};
    for (int c = 0; c < d; ++c) k0[c] = vertex_grid_.coordinate(c, x[c]);
    double best = std::numeric_limits<double>::infinity();
    int best_vertex = -1;
    const int max_ring = *std::max_element(vertex_grid_.n, vertex_grid_.n + d);
    for (int r = 0; r <= max_ring; ++r) {
      int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, k[3];
      for (int c = 0; c < d; ++c) lo[c] = k0[c] - r, hi[c] = k0[c] + r;
      for (k[2] = lo[2]; k[2] <= hi[2]; ++k[2])
        for (k[1] = lo[1]; k[1] <= hi[1]; ++k[1])
          for (k[0] = lo[0]; k[0] <= hi[0]; ++k[0]) {
            bool on_ring = false, valid = true;
            for (int c = 0; c < d; ++c) {
              on_ring = on_ring || k[c] == lo[c] || k[c] == hi[c];
              valid = valid && k[c] >= 0 && k[c] < vertex_grid_.n[c];
            }
            if (!on_ring || !valid) continue;
            const int b = vertex_grid_.index(k);
            for (int j = vertex_grid_.offset[size_t(b)]; j < vertex_grid_.offset[size_t(b) + 1]; ++j) {
              const int v = vertex_grid_.entry[size_t(j)];
              double dist = 0;
              for (int c = 0; c < d; ++c)
                dist += (x[c] - positions_[size_t(d * v + c)]) * (x[c] - positions_[size_t(d * v + c)]);
              if (dist < best || (dist == best && v < best_vertex)) best = dist, best_vertex = v;
            }
          }
      // every bucket of ring r + 1 is at least r buckets away
      if (best_vertex >= 0 && double(r) * vertex_grid_.cell > std::sqrt(best)) break;
    }
    return best_vertex;
  }

  void build() {
    const int d = dim_, s = d + 1, m = int(simplices_.size() / size_t(s)), n = int(sizes_.size());
    for (int c = 0; c < d; ++c) box_lo_[c] = std::numeric_limits<double>::infinity(), box_hi_[c] = -box_lo_[c];
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < d; ++c) {
        box_lo_[c] = std::min(box_lo_[c], positions_[size_t(d * v + c)]);
        box_hi_[c] = std::max(box_hi_[c], positions_[size_t(d * v + c)]);
      }
    // per simplex: the inverse of the edge matrix E (columns p_a - p_0), so lambda_{1..d} = E^-1 (x - p_0),
    // and the P1 gradient sum_a (h_a - h_0) grad lambda_a (the rows of E^-1)
    inverse_.resize(size_t(d * d * m));
    gradient_.resize(size_t(d * m));
    for (int t = 0; t < m; ++t) {
      const int* v = &simplices_[size_t(s * t)];
      double E[3][3] = {}, inv[3][3] = {};
      for (int a = 1; a <= d; ++a)
        for (int c = 0; c < d; ++c) E[c][a - 1] = positions_[size_t(d * v[a] + c)] - positions_[size_t(d * v[0] + c)];
      double det;
      if (d == 2) {
        det = E[0][0] * E[1][1] - E[0][1] * E[1][0];
        inv[0][0] = E[1][1] / det, inv[0][1] = -E[0][1] / det, inv[1][0] = -E[1][0] / det, inv[1][1] = E[0][0] / det;
      } else {
        det = E[0][0] * (E[1][1] * E[2][2] - E[1][2] * E[2][1]) - E[0][1] * (E[1][0] * E[2][2] - E[1][2] * E[2][0]) +
              E[0][2] * (E[1][0] * E[2][1] - E[1][1] * E[2][0]);
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            // inv = adj(E) / det, adj[r][c] = cofactor[c][r]
            const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
            inv[r][c] = (E[r1][c1] * E[r2][c2] - E[r1][c2] * E[r2][c1]) / det;
          }
      }
      if (!std::isfinite(det) || det == 0 || !std::isfinite(inv[0][0]))
        throw InputError(path_, 0, "simplex " + std::to_string(t + 1) + " of the background mesh is degenerate");
      for (int a = 0; a < d; ++a)
        for (int c = 0; c < d; ++c) inverse_[size_t(d * d * t + d * a + c)] = inv[a][c];
      for (int c = 0; c < d; ++c) {
        double g = 0;
        for (int a = 1; a <= d; ++a) g += (sizes_[size_t(v[a])] - sizes_[size_t(v[0])]) * inv[a - 1][c];
        gradient_[size_t(d * t + c)] = g;
      }
    }
    simplex_grid_.setup(d, box_lo_, box_hi_, m);
    simplex_grid_.fill(m, [&](int t, int* klo, int* khi) {
      for (int c = 0; c < d; ++c) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int a = 0; a < s; ++a) {
          const double p = positions_[size_t(d * simplices_[size_t(s * t + a)] + c)];
          lo = std::min(lo, p), hi = std::max(hi, p);
        }
        klo[c] = simplex_grid_.coordinate(c, lo), khi[c] = simplex_grid_.coordinate(c, hi);
      }
    });
    vertex_grid_.setup(d, box_lo_, box_hi_, n);
    vertex_grid_.fill(n, [&](int v, int* klo, int* khi) {
      for (int c = 0; c < d; ++c) klo[c] = khi[c] = vertex_grid_.coordinate(c, positions_[size_t(d * v + c)]);
    });
  }

  std::string path_;
  int dim_;
  std::vector<double> positions_, sizes_, inverse_, gradient_;
  std::vector<int> simplices_;
  double box_lo_[3] = {0, 0, 0}, box_hi_[3] = {0, 0, 0};
  BucketGrid simplex_grid_, vertex_grid_;
};

}  // namespace

}  // namespace hot::detail

namespace hot {

std::unique_ptr<SizingField> make_background_sizing(const Mesh& mesh, std::vector<double> sizes, int dim,
                                                    const std::string& name) {
  return std::make_unique<detail::BackgroundMeshSizing>(mesh, std::move(sizes), dim, name);
}

}  // namespace hot
