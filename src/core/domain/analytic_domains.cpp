// The built-in analytic domains: unit disk and ball at the origin, [-1,1]^2 square and [-1,1]^3 box.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "analytic_domains.hpp"
#include "sampling.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {

class Disk final : public Domain {
 public:
  int dim() const override { return 2; }
  std::string name() const override { return "disk"; }
  bool contains(const double* x) const override { return x[0] * x[0] + x[1] * x[1] <= 1.0 + 1e-12; }
  void project_to_boundary(const double* x, double* out) const override {
    const double r = std::hypot(x[0], x[1]);
    if (r == 0) {
      out[0] = 1, out[1] = 0;
      return;
    }
    out[0] = x[0] / r, out[1] = x[1] / r;
  }
  double volume() const override { return std::numbers::pi; }
  double boundary_measure() const override { return 2 * std::numbers::pi; }
  void bounding_box(double* lo, double* hi) const override { lo[0] = lo[1] = -1, hi[0] = hi[1] = 1; }
  bool is_convex() const override { return true; }
  std::vector<double> sample_boundary(int count, std::mt19937_64&) const override {
    std::vector<double> p;
    for (int i = 0; i < count; ++i) {
      const double a = 2 * std::numbers::pi * i / count;
      p.insert(p.end(), {std::cos(a), std::sin(a)});
    }
    return p;
  }
};

class Ball final : public Domain {
 public:
  int dim() const override { return 3; }
  std::string name() const override { return "ball"; }
  bool contains(const double* x) const override { return x[0] * x[0] + x[1] * x[1] + x[2] * x[2] <= 1.0 + 1e-12; }
  void project_to_boundary(const double* x, double* out) const override {
    const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (r == 0) {
      out[0] = 1, out[1] = out[2] = 0;
      return;
    }
    for (int i = 0; i < 3; ++i) out[i] = x[i] / r;
  }
  double volume() const override { return 4.0 / 3.0 * std::numbers::pi; }
  double boundary_measure() const override { return 4 * std::numbers::pi; }
  void bounding_box(double* lo, double* hi) const override {
    for (int i = 0; i < 3; ++i) lo[i] = -1, hi[i] = 1;
  }
  bool is_convex() const override { return true; }
  std::vector<double> sample_boundary(int count, std::mt19937_64&) const override {
    // Fibonacci points: evenly spread and deterministic.
    std::vector<double> p;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < count; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - z * z), phi = golden * i;
      p.insert(p.end(), {r * std::cos(phi), r * std::sin(phi), z});
    }
    return p;
  }
};

// Axis-aligned cube [-1,1]^D.
template <int D>
class Cube final : public Domain {
 public:
  int dim() const override { return D; }
  std::string name() const override { return D == 2 ? "square" : "box"; }
  bool contains(const double* x) const override {
    for (int i = 0; i < D; ++i)
      if (std::abs(x[i]) > 1.0 + 1e-12) return false;
    return true;
  }
  void project_to_boundary(const double* x, double* out) const override { (void)project_to_boundary_patch(x, out); }
  // Patch f is the face (side in 2D) x[f / 2] = (f % 2 ? 1 : -1).
  int patch_count() const override { return 2 * D; }
  int project_to_boundary_patch(const double* x, double* out) const override {
    // outside: clamp (the patch: the axis that is furthest out); inside: push the coordinate closest to a
    // face onto it
    int best = -1;
    double excess = 0;
    for (int i = 0; i < D; ++i) {
      out[i] = std::clamp(x[i], -1.0, 1.0);
      if (std::abs(x[i]) - 1.0 > excess) excess = std::abs(x[i]) - 1.0, best = i;
    }
    if (best < 0) {
      best = 0;
      for (int i = 1; i < D; ++i)
        if (std::abs(x[i]) > std::abs(x[best])) best = i;
      out[best] = x[best] >= 0 ? 1.0 : -1.0;
    }
    return 2 * best + (out[best] > 0 ? 1 : 0);
  }
  void project_to_patch(int patch, const double* x, double* out) const override {
    for (int i = 0; i < D; ++i) out[i] = std::clamp(x[i], -1.0, 1.0);
    out[patch / 2] = patch % 2 ? 1.0 : -1.0;
  }
  std::vector<std::vector<double>> feature_curves() const override {
    std::vector<std::vector<double>> edges;
    if constexpr (D == 3)
      for (int axis = 0; axis < 3; ++axis)
        for (int signs = 0; signs < 4; ++signs) {
          std::vector<double> e(6);
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (int end = 0; end < 2; ++end) {
            e[size_t(3 * end + axis)] = end ? 1.0 : -1.0;
            e[size_t(3 * end + u)] = signs & 1 ? 1.0 : -1.0;
            e[size_t(3 * end + v)] = signs & 2 ? 1.0 : -1.0;
          }
          edges.push_back(std::move(e));
        }
    return edges;
  }
  double volume() const override { return D == 2 ? 4.0 : 8.0; }
  double boundary_measure() const override { return D == 2 ? 8.0 : 24.0; }
  void bounding_box(double* lo, double* hi) const override {
    for (int i = 0; i < D; ++i) lo[i] = -1, hi[i] = 1;
  }
  bool is_convex() const override { return true; }
  std::vector<double> corners() const override {
    std::vector<double> p;
    for (int c = 0; c < (1 << D); ++c)
      for (int i = 0; i < D; ++i) p.push_back(c >> i & 1 ? 1.0 : -1.0);
    return p;
  }
  std::vector<double> sample_boundary(int count, std::mt19937_64& rng) const override {
    (void)rng;
    std::vector<double> p;
    if constexpr (D == 2) {
      const int side = std::max(1, count / 4);
      for (int s = 0; s < 4; ++s)
        for (int i = 0; i < side; ++i) {
          const double t = -1.0 + 2.0 * i / side;
          const double q[4][2] = {{t, -1}, {1, t}, {-t, 1}, {-1, -t}};
          p.insert(p.end(), {q[s][0], q[s][1]});
        }
    } else {
      // The 8 corners, the 12 edges at spacing h, and a hexagonal pattern of spacing h on each face, kept
      // 0.75 h from the edges; h chosen so that the total is `count` (as near as the patterns allow).
      auto sample = [&](double h, std::vector<double>* out) {
        long n = 8;
        if (out) *out = corners();
        const long pieces = std::max(1L, std::lround(2.0 / h));
        for (const auto& e : feature_curves())
          for (long j = 1; j < pieces; ++j) {
            ++n;
            if (!out) continue;
            const double t = double(j) / double(pieces);
            for (int c = 0; c < 3; ++c) out->push_back(e[size_t(c)] + t * (e[size_t(3 + c)] - e[size_t(c)]));
          }
        const double dy = std::sqrt(3.0) / 2 * h, m = 0.75 * h;
        const long rows = long(std::floor((1.0 - m) / dy));
        for (int f = 0; f < 6; ++f) {
          const int axis = f / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
          for (long j = -rows; j <= rows; ++j) {
            const double shift = (j & 1) ? 0.5 * h : 0.0;
            const long lo = long(std::ceil((-(1.0 - m) - shift) / h)), hi = long(std::floor(((1.0 - m) - shift) / h));
            for (long i = lo; i <= hi; ++i) {
              ++n;
              if (!out) continue;
              double q[3];
              q[axis] = f % 2 ? 1.0 : -1.0;
              q[u] = double(i) * h + shift;
              q[v] = double(j) * dy;
              out->insert(out->end(), q, q + 3);
            }
          }
        }
        return n;
      };
      double lo = 1e-4, hi = 2.0;  // sample(h) decreases (roughly) as h grows
      for (int it = 0; it < 60; ++it) {
        const double mid = std::sqrt(lo * hi);
        (sample(mid, nullptr) > count ? lo : hi) = mid;
      }
      sample(hi, &p);
    }
    return p;
  }
};

}  // namespace

std::unique_ptr<Domain> make_analytic_domain(const std::string& name) {
  if (name == "disk") return std::make_unique<Disk>();
  if (name == "ball") return std::make_unique<Ball>();
  if (name == "square") return std::make_unique<Cube<2>>();
  if (name == "box") return std::make_unique<Cube<3>>();
  return nullptr;
}

namespace detail {

void check_sample_count(const Domain& domain, int count) {
  if (count < domain.dim() + 1)
    throw Error("need at least " + std::to_string(domain.dim() + 1) + " vertices, got " + std::to_string(count));
}

std::vector<double> boundary_samples(const Domain& domain, int count, int boundary, std::mt19937_64& rng) {
  const int dim = domain.dim();
  boundary = std::clamp(boundary, dim + 1, count / 2);
  std::vector<double> pts = domain.sample_boundary(boundary, rng);
  if (int(pts.size()) > count * dim) pts.resize(size_t(count) * size_t(dim));
  return pts;
}

}  // namespace detail

std::vector<double> sample_domain(const Domain& domain, int count, std::uint64_t seed) {
  const int dim = domain.dim();
  detail::check_sample_count(domain, count);
  std::mt19937_64 rng(seed);
  // Boundary share at the interior spacing h: 2D: n h^2 ~ A, nb h ~ P; 3D: n h^3 ~ V, nb h^2 ~ S.
  const double n = count, V = domain.volume(), S = detail::sampled_boundary_measure(domain);
  const int boundary =
      dim == 2 ? int(std::lround(S * std::sqrt(n / V))) : int(std::lround(S * std::pow(n / V, 2.0 / 3.0)));
  std::vector<double> pts = detail::boundary_samples(domain, count, boundary, rng);
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  const double h = dim == 2 ? std::sqrt(V / n) : std::cbrt(V / n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const detail::StrataClearance clearance(domain);
  long attempts = 0;
  while (int(pts.size()) < count * dim) {
    if (++attempts > 1000L * count + 100000)
      throw GeometryError("could not sample the inside of domain " + domain.name());
    double p[3];
    for (int i = 0; i < dim; ++i) p[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    if (!domain.contains(p)) continue;
    // keep interior samples a fraction of the spacing away from the boundary (and the curves inside)
    if (clearance.squared(p) < 0.09 * h * h) continue;
    pts.insert(pts.end(), p, p + dim);
  }
  return pts;
}

}  // namespace hot
