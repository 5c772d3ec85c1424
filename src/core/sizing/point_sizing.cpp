// Sizes given at scattered points, spread with a bounded gradation (make_point_size_field), and the smaller of
// two fields (make_min_sizing): the automatic sizing of thin features (include/hot/core/sizing.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/core/sizing.hpp"

namespace hot {

namespace {

// h on the nodes of a regular grid (cubic cells of side `cell` from lo), trilinear in each cell.
class GridSizing final : public SizingField {
 public:
  GridSizing(int dim, const double* lo, long* n, double cell, std::vector<double> h, std::string what)
      : dim_(dim), cell_(cell), h_(std::move(h)), what_(std::move(what)) {
    for (int c = 0; c < 3; ++c) lo_[c] = c < dim ? lo[c] : 0, n_[c] = c < dim ? n[c] : 1;
  }
  int dim() const override { return dim_; }
  double size(const double* x) const override {
    double g[3];
    return dim_ == 3 ? trilinear(x, nullptr) : size_and_gradient(x, g);
  }
  double size_and_gradient(const double* x, double* gradient) const override {
    if (dim_ == 3) return trilinear(x, gradient);
    long i[3] = {0, 0, 0};
    double t[3] = {0, 0, 0};
    for (int c = 0; c < dim_; ++c) {
      // nodes 0 .. n - 1; outside the grid: the nearest cell, extrapolated
      const double u = (x[c] - lo_[c]) / cell_;
      i[c] = std::clamp(long(std::floor(u)), 0L, std::max(0L, n_[c] - 2));
      t[c] = n_[c] > 1 ? std::clamp(u - double(i[c]), 0.0, 1.0) : 0.0;
    }
    double value = 0, grad[3] = {0, 0, 0};
    const int corners = 1 << dim_;
    for (int k = 0; k < corners; ++k) {
      long idx[3];
      double w = 1, dw[3] = {1, 1, 1};
      for (int c = 0; c < dim_; ++c) {
        const int bit = (k >> c) & 1;
        idx[c] = std::min(i[c] + bit, n_[c] - 1);
        const double f = bit ? t[c] : 1 - t[c];
        for (int e = 0; e < dim_; ++e) dw[e] *= e == c ? (bit ? 1.0 : -1.0) / cell_ : f;
        w *= f;
      }
      for (int c = dim_; c < 3; ++c) idx[c] = 0;
      const double hv = h_[size_t((idx[2] * n_[1] + idx[1]) * n_[0] + idx[0])];
      value += w * hv;
      for (int e = 0; e < dim_; ++e) grad[e] += dw[e] * hv;
    }
    for (int e = 0; e < dim_; ++e) gradient[e] = grad[e];
    return value;
  }
  std::string description() const override { return what_; }

 private:
  // size_and_gradient in 3D, the same products in the same order (the same values), without its loops over
  // the dimension: the size field is evaluated at every tetrahedron of every energy evaluation (12% of the pillow
  // block's run). gradient: nullptr for the size alone.
  double trilinear(const double* x, double* gradient) const {
    long i[3];
    double f[3][2];
    for (int c = 0; c < 3; ++c) {
      const double u = (x[c] - lo_[c]) / cell_;
      i[c] = std::clamp(long(std::floor(u)), 0L, std::max(0L, n_[c] - 2));
      const double t = n_[c] > 1 ? std::clamp(u - double(i[c]), 0.0, 1.0) : 0.0;
      f[c][0] = 1 - t, f[c][1] = t;
    }
    const double g[2] = {-1.0 / cell_, 1.0 / cell_};
    double value = 0, grad[3] = {0, 0, 0};
    for (int k = 0; k < 8; ++k) {
      const int b0 = k & 1, b1 = (k >> 1) & 1, b2 = (k >> 2) & 1;
      const long i0 = std::min(i[0] + b0, n_[0] - 1), i1 = std::min(i[1] + b1, n_[1] - 1),
                 i2 = std::min(i[2] + b2, n_[2] - 1);
      const double hv = h_[size_t((i2 * n_[1] + i1) * n_[0] + i0)];
      value += f[0][b0] * f[1][b1] * f[2][b2] * hv;
      if (gradient) {
        grad[0] += g[b0] * f[1][b1] * f[2][b2] * hv;
        grad[1] += f[0][b0] * g[b1] * f[2][b2] * hv;
        grad[2] += f[0][b0] * f[1][b1] * g[b2] * hv;
      }
    }
    if (gradient) std::copy_n(grad, 3, gradient);
    return value;
  }

  int dim_;
  double lo_[3] = {0, 0, 0}, cell_;
  long n_[3] = {1, 1, 1};
  std::vector<double> h_;
  std::string what_;
};

// The smaller of two fields (ties: the first's gradient).
class MinSizing final : public SizingField {
 public:
  MinSizing(std::unique_ptr<SizingField> a, std::unique_ptr<SizingField> b) : a_(std::move(a)), b_(std::move(b)) {}
  int dim() const override { return a_->dim(); }
  double size(const double* x) const override { return std::min(a_->size(x), b_->size(x)); }
  double size_and_gradient(const double* x, double* gradient) const override {
    double ga[3], gb[3];
    const double ha = a_->size_and_gradient(x, ga), hb = b_->size_and_gradient(x, gb);
    const double* g = ha <= hb ? ga : gb;
    for (int c = 0; c < dim(); ++c) gradient[c] = g[c];
    return std::min(ha, hb);
  }
  std::string description() const override { return "min(" + a_->description() + ", " + b_->description() + ")"; }

 private:
  std::unique_ptr<SizingField> a_, b_;
};

// h(node) = min(h(node), h(neighbour) + gradation * |node - neighbour|) over the 3^d - 1 neighbours, until nothing
// changes: the cone bound propagated through the grid, the smallest sum along a path of grid edges and diagonals
// from a node its point set. By Dijkstra's order from the nodes the points lowered (a node below h_max is reached
// only through nodes below h_max, so the nodes never lowered are never visited); the sums along a path are
// rounded the same whatever the order, and rounding is monotone, so the values are those of any order of
// relaxations (the chamfer sweeps over the whole grid before: 0.4 s on a part's 4,000,000 nodes).
void spread(std::vector<double>& h, const long* n, int dim, double step, double h_max) {
  struct Offset {
    long dx, dy, dz;
    double cost;
  };
  std::vector<Offset> offsets;
  for (long dz = dim == 3 ? -1 : 0; dz <= (dim == 3 ? 1 : 0); ++dz)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) offsets.push_back({dx, dy, dz, step * std::sqrt(double(dx * dx + dy * dy + dz * dz))});
  using Entry = std::pair<double, long>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const long total = n[0] * n[1] * n[2];
  for (long cell = 0; cell < total; ++cell)
    if (h[size_t(cell)] < h_max) queue.push({h[size_t(cell)], cell});
  while (!queue.empty()) {
    const auto [value, cell] = queue.top();
    queue.pop();
    if (value > h[size_t(cell)]) continue;  // lowered again since it was queued
    const long x = cell % n[0], y = (cell / n[0]) % n[1], z = cell / (n[0] * n[1]);
    for (const Offset& o : offsets) {
      const long qx = x + o.dx, qy = y + o.dy, qz = z + o.dz;
      if (qx < 0 || qy < 0 || qz < 0 || qx >= n[0] || qy >= n[1] || qz >= n[2]) continue;
      const long q = (qz * n[1] + qy) * n[0] + qx;
      const double lowered = value + o.cost;
      if (lowered < h[size_t(q)]) {
        h[size_t(q)] = lowered;
        queue.push({lowered, q});
      }
    }
  }
}

}  // namespace

std::unique_ptr<SizingField> make_point_size_field(int dim, const double* lo, const double* hi,
                                                   std::span<const double> points, std::span<const double> sizes,
                                                   double h_max, double gradation, double cell, long max_nodes) {
  if (dim != 2 && dim != 3) throw Error("point size field: dimension " + std::to_string(dim));
  if (!(h_max > 0) || !(gradation > 0) || !(cell > 0)) throw Error("point size field: sizes and cell must be positive");
  double extent[3] = {0, 0, 0}, volume = 1;
  for (int c = 0; c < dim; ++c) extent[c] = std::max(hi[c] - lo[c], cell), volume *= extent[c] / cell + 1;
  if (volume > double(max_nodes)) cell *= std::pow(volume / double(max_nodes), 1.0 / dim);
  long n[3] = {1, 1, 1};
  for (int c = 0; c < dim; ++c) n[c] = long(std::ceil(extent[c] / cell)) + 1;
  std::vector<double> h(size_t(n[0] * n[1] * n[2]), h_max);
  // each point bounds the nodes of its cell exactly (cone h_i + g |node - p_i|); the sweeps spread it
  const size_t count = sizes.size();
  for (size_t i = 0; i < count; ++i) {
    const double* p = points.data() + i * size_t(dim);
    long base[3] = {0, 0, 0};
    for (int c = 0; c < dim; ++c)
      base[c] = std::clamp(long(std::floor((p[c] - lo[c]) / cell)), 0L, std::max(0L, n[c] - 2));
    for (int k = 0; k < (1 << dim); ++k) {
      long idx[3] = {0, 0, 0};
      double d2 = 0;
      for (int c = 0; c < dim; ++c) {
        idx[c] = std::min(base[c] + ((k >> c) & 1), n[c] - 1);
        const double dx = lo[c] + double(idx[c]) * cell - p[c];
        d2 += dx * dx;
      }
      double& node = h[size_t((idx[2] * n[1] + idx[1]) * n[0] + idx[0])];
      node = std::min(node, std::max(sizes[i], 0.0) + gradation * std::sqrt(d2));
    }
  }
  spread(h, n, dim, gradation * cell, h_max);
  double smallest = h_max;
  for (double v : h) smallest = std::min(smallest, v);
  char what[160];
  std::snprintf(what, sizeof what, "thin features (%zu points, %.3g .. %.3g, gradation %.2g)", count, smallest, h_max,
                gradation);
  return std::make_unique<GridSizing>(dim, lo, n, cell, std::move(h), what);
}

std::unique_ptr<SizingField> make_min_sizing(std::unique_ptr<SizingField> a, std::unique_ptr<SizingField> b) {
  return std::make_unique<MinSizing>(std::move(a), std::move(b));
}

}  // namespace hot
