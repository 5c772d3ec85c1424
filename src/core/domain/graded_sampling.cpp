// Graded initial vertices for a sizing field (include/hot/core/domain.hpp: sample_domain with a SizingField,
// vertices_for_size).
#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/predicates.hpp"
#include "sampling.hpp"

namespace hot {

namespace {

// Integrals of the densities over the domain, by Monte Carlo: interior ∫ h^-d, boundary ∫ h^-(d-1), and the
// smallest sizes met (for the rejection / thinning probabilities).
struct DensityIntegrals {
  double interior = 0, boundary = 0;
  double h_min_inside = INFINITY, h_min_boundary = INFINITY;
};

// One set of sample points for several fields (the same points, hence the same estimate, as one field alone).
std::vector<DensityIntegrals> integrate_densities(const Domain& domain, std::span<const SizingField* const> fields,
                                                  std::mt19937_64& rng) {
  const int d = domain.dim();
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  std::vector<DensityIntegrals> out(fields.size());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kInside = 20000;
  std::vector<double> sum(fields.size(), 0.0);
  int inside = 0;
  for (long k = 0; inside < kInside && k < 100L * kInside; ++k) {
    double p[3];
    for (int c = 0; c < d; ++c) p[c] = lo[c] + (hi[c] - lo[c]) * u(rng);
    if (!domain.contains(p)) continue;
    for (size_t f = 0; f < fields.size(); ++f) {
      const double h = fields[f]->size(p);
      if (!(h > 0) || !std::isfinite(h))
        throw Error("sizing field " + fields[f]->description() + ": size " + std::to_string(h) + " inside the domain");
      sum[f] += std::pow(h, -d);
      out[f].h_min_inside = std::min(out[f].h_min_inside, h);
    }
    ++inside;
  }
  if (inside == 0) throw GeometryError("could not sample the inside of domain " + domain.name());
  const std::vector<double> b = domain.random_boundary_points(d == 2 ? 4000 : 20000, rng);
  for (size_t f = 0; f < fields.size(); ++f) {
    out[f].interior = domain.volume() * sum[f] / inside;
    double bsum = 0;
    for (size_t k = 0; k < b.size(); k += size_t(d)) {
      const double h = fields[f]->size(&b[k]);
      bsum += std::pow(h, -(d - 1));
      out[f].h_min_boundary = std::min(out[f].h_min_boundary, h);
    }
    out[f].boundary = detail::sampled_boundary_measure(domain) * bsum / double(b.size() / size_t(d));
  }
  return out;
}

DensityIntegrals integrate_densities(const Domain& domain, const SizingField& sizing, std::mt19937_64& rng) {
  const SizingField* one[] = {&sizing};
  return integrate_densities(domain, one, rng)[0];
}

// Points per lattice cell: hexagonal (2D, edge h): 2 / (sqrt(3) h^2) per unit area; body-centred cubic (3D,
// nearest neighbours at h = sqrt(3)/2 a, 2 points per a^3); on a boundary curve 1/h, on a boundary surface the
// hexagonal density.
double interior_cells(int d) { return d == 2 ? 2 / std::sqrt(3.0) : 2 * std::pow(std::sqrt(3.0) / 2, 3); }
double boundary_cells(int d) { return d == 2 ? 1.0 : 2 / std::sqrt(3.0); }

}  // namespace

double vertices_for_size(const Domain& domain, const SizingField& sizing, std::uint64_t seed) {
  const SizingField* one[] = {&sizing};
  return vertices_for_sizes(domain, one, seed)[0];
}

std::vector<double> vertices_for_sizes(const Domain& domain, std::span<const SizingField* const> fields,
                                       std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int d = domain.dim();
  std::vector<double> out;
  for (const DensityIntegrals& I : integrate_densities(domain, fields, rng))
    out.push_back(interior_cells(d) * I.interior + boundary_cells(d) * I.boundary);
  return out;
}

namespace {

// The scale t of the field (sizes t h(x)) that gives `count` points: t^-d Ai + t^-(d-1) Ab = count (bisection
// in log t).
double scale_for_count(int d, const DensityIntegrals& I, double count) {
  const double Ai = interior_cells(d) * I.interior, Ab = boundary_cells(d) * I.boundary;
  double tlo = 1e-6, thi = 1e6;
  for (int it = 0; it < 200; ++it) {
    const double t = std::sqrt(tlo * thi);
    (std::pow(t, -d) * Ai + std::pow(t, -(d - 1)) * Ab > count ? tlo : thi) = t;
  }
  return thi;
}

}  // namespace

std::vector<double> sample_domain(const Domain& domain, int count, std::uint64_t seed, const SizingField& sizing,
                                  double* scale) {
  const int d = domain.dim();
  detail::check_sample_count(domain, count);
  std::mt19937_64 rng(seed);
  const DensityIntegrals I = integrate_densities(domain, sizing, rng);
  const double Ab = boundary_cells(d) * I.boundary;
  const double t = scale_for_count(d, I, count);
  if (scale) *scale = t;
  const long boundary_target = std::clamp(std::lround(std::pow(t, -(d - 1)) * Ab), long(d + 1), long(count / 2));

  // boundary: the corners; in 3D the feature curves at the local spacing t h(x); then an even pattern at the
  // finest boundary spacing, thinned with probability (h_min / h)^(d-1). (The pattern's own points on the
  // curves, thinned as a surface's, would leave the curves (h / h_min)^(d-2) times too sparse: on a blade
  // sized down to 0.2 h, 109 curve vertices where 291 were due.)
  const std::vector<double> corners = domain.corners();
  std::vector<double> pts = corners;
  const FeatureCurves curves(d, d == 3 ? domain.feature_curves() : std::vector<std::vector<double>>{});
  double box_lo[3], box_hi[3];
  domain.bounding_box(box_lo, box_hi);
  const double on_curve2 = coincidence_bound2(box_lo, box_hi, d);  // a pattern point on a curve
  if (curves.size() > 0) {
    const std::vector<double> along = sample_feature_curves(
        curves, [&](const double* x) { return t * sizing.size(x); }, corners);
    pts.insert(pts.end(), along.begin(), along.end());
  }
  // thinning keeps a fraction mean((h_min / h)^(d-1)) = h_min^(d-1) Ib / S of the even pattern
  const double fine_factor =
      I.boundary / (detail::sampled_boundary_measure(domain) * std::pow(I.h_min_boundary, -(d - 1)));
  const long fine = std::max(long(d + 1), std::lround(double(boundary_target) / std::max(fine_factor, 1e-6)));
  std::vector<double> even = domain.sample_boundary(int(std::min<long>(fine, 50L * count)), rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (size_t k = 0; k + size_t(d) <= even.size(); k += size_t(d)) {
    bool is_corner = false;
    for (size_t c = 0; c + size_t(d) <= corners.size() && !is_corner; c += size_t(d)) {
      double s = 0;
      for (int i = 0; i < d; ++i)
        s += (even[k + size_t(i)] - corners[c + size_t(i)]) * (even[k + size_t(i)] - corners[c + size_t(i)]);
      is_corner = s <= 1e-24;
    }
    if (is_corner) continue;
    double q[3], s2;
    if (curves.size() > 0 && curves.nearest(&even[k], q, &s2, on_curve2) >= 0) continue;
    const double p = std::pow(I.h_min_boundary / sizing.size(&even[k]), d - 1);
    if (u(rng) < p) pts.insert(pts.end(), even.begin() + long(k), even.begin() + long(k) + d);
  }
  if (long(pts.size() / size_t(d)) > count / 2) pts.resize(size_t(count / 2) * size_t(d));

  // inside: rejection sampling with probability (h_min / h)^d, 0.3 local spacings from the boundary
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  long attempts = 0, since_last = 0;
  const detail::StrataClearance clearance(domain);
  // the clearance halved whenever kStalled points in a row were refused (a wall thinner than 0.6 local spacings
  // has no point that far from both sides), dropped after four halvings
  constexpr long kStalled = 2000000;
  double clear2 = 0.09;  // the clearance squared, in local spacings
  while (int(pts.size()) < count * d) {
    if (++attempts > 10000L * count + 1000000)
      throw GeometryError("could not sample the inside of domain " + domain.name());
    if (++since_last > kStalled && clear2 > 0) clear2 = clear2 > 0.09 / 256 ? clear2 / 4 : 0, since_last = 0;
    double p[3];
    for (int i = 0; i < d; ++i) p[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    if (!domain.contains(p)) continue;
    const double h = sizing.size(p);
    if (u(rng) >= std::pow(I.h_min_inside / h, d)) continue;
    if (clear2 > 0 && clearance.squared(p) < clear2 * t * t * h * h) continue;
    pts.insert(pts.end(), p, p + d);
    since_last = 0;
  }
  return pts;
}

SizingConformity measure_sizing(const Mesh& mesh, const SizingField& sizing, int bands) {
  SizingConformity out;
  const int amb = mesh.ambient_dim;
  std::vector<std::pair<double, double>> edges;  // (h at the midpoint, length / h)
  for (const auto& [i, j] : mesh_edges(mesh)) {
    double m[3], l2 = 0;
    for (int c = 0; c < amb; ++c) {
      m[c] = 0.5 * (mesh.point(i)[c] + mesh.point(j)[c]);
      l2 += (mesh.point(i)[c] - mesh.point(j)[c]) * (mesh.point(i)[c] - mesh.point(j)[c]);
    }
    const double h = sizing.size(m);
    edges.emplace_back(h, std::sqrt(l2) / h);
  }
  if (edges.empty()) return out;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<double> all;
  double hmin = INFINITY, hmax = 0;
  for (const auto& [h, r] : edges)
    all.push_back(r), hmin = std::min(hmin, h), hmax = std::max(hmax, h), out.max_ratio = std::max(out.max_ratio, r);
  out.median_ratio = median(all);
  out.edges = int(edges.size());
  // bands of equal width in log h
  for (int k = 0; k < bands; ++k) {
    const double a = std::exp(std::log(hmin) + (std::log(hmax) - std::log(hmin)) * k / bands);
    const double b = std::exp(std::log(hmin) + (std::log(hmax) - std::log(hmin)) * (k + 1) / bands);
    std::vector<double> in;
    for (const auto& [h, r] : edges)
      if (h >= a && (h < b || (k == bands - 1 && h <= b))) in.push_back(r);
    SizingConformity::Band band;
    band.h_lo = a, band.h_hi = b, band.edges = int(in.size());
    band.median_ratio = in.empty() ? 0 : median(in);
    if (!in.empty())
      out.worst_band_deviation = std::max(out.worst_band_deviation, std::abs(band.median_ratio / out.median_ratio - 1));
    out.bands.push_back(band);
  }
  return out;
}

double longest_edge_over_target(const Mesh& mesh, const SizingField* sizing, double target) {
  if (!(target > 0)) return 0;
  const int amb = mesh.ambient_dim;
  double longest = 0;
  for (const auto& [i, j] : mesh_edges(mesh)) {
    double m[3], l2 = 0;
    for (int c = 0; c < amb; ++c) {
      m[c] = 0.5 * (mesh.point(i)[c] + mesh.point(j)[c]);
      l2 += (mesh.point(i)[c] - mesh.point(j)[c]) * (mesh.point(i)[c] - mesh.point(j)[c]);
    }
    // (length / h) / target: the same number as measure_sizing's ratio over the field's scale
    longest = std::max(longest, (sizing ? std::sqrt(l2) / sizing->size(m) : std::sqrt(l2)) / target);
  }
  return longest;
}

}  // namespace hot
