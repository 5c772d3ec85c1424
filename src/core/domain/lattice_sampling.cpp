// Lattice-like initial vertices (include/hot/domain.hpp, lattice_sample_domain).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "sampling.hpp"

namespace hot {

namespace {

// Lattice points of spacing a (hexagonal in 2D, edge a; body-centred cubic in 3D, cube side a) inside the
// domain and at least `gap` from its boundary; each with its distance to the boundary (`distances`; else only
// the points, the distance measured only where the domain's lower bound of it does not clear the gap: the
// searches for the spacing count points).
struct LatticePoints {
  std::vector<double> points;
  std::vector<double> distance;
  size_t size() const { return points.size(); }
};

LatticePoints lattice_points(const Domain& domain, double a, const double* offset, double gap, bool distances) {
  const int d = domain.dim();
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  LatticePoints out;
  const detail::StrataClearance clearance(domain);
  auto consider = [&](const double* p) {
    if (!domain.contains(p)) return;
    if (!distances && domain.interior_curve_length() == 0 && domain.boundary_distance_lower_bound(p) >= gap) {
      out.points.push_back(p[0]);  // counted (one coordinate: the count is all the search needs)
      return;
    }
    const double dist = std::sqrt(clearance.squared(p));
    if (dist < gap) return;
    if (distances) {
      out.points.insert(out.points.end(), p, p + d);
      out.distance.push_back(dist);
    } else {
      out.points.push_back(p[0]);
    }
  };
  if (d == 2) {
    const double dy = a * std::sqrt(3.0) / 2;
    const long rows = long(std::ceil((hi[1] - lo[1]) / dy)) + 2, cols = long(std::ceil((hi[0] - lo[0]) / a)) + 2;
    for (long j = -1; j < rows; ++j)
      for (long i = -1; i < cols; ++i) {
        const double p[2] = {lo[0] + offset[0] * a + (double(i) + (j & 1 ? 0.5 : 0.0)) * a,
                             lo[1] + offset[1] * dy + double(j) * dy};
        consider(p);
      }
  } else {
    long count[3];
    for (int c = 0; c < 3; ++c) count[c] = long(std::ceil((hi[c] - lo[c]) / a)) + 2;
    for (long k = -1; k < count[2]; ++k)
      for (long j = -1; j < count[1]; ++j)
        for (long i = -1; i < count[0]; ++i)
          for (int centre = 0; centre < 2; ++centre) {
            const double h = centre ? 0.5 : 0.0;
            const double p[3] = {lo[0] + (offset[0] + double(i) + h) * a, lo[1] + (offset[1] + double(j) + h) * a,
                                 lo[2] + (offset[2] + double(k) + h) * a};
            consider(p);
          }
  }
  return out;
}

}  // namespace

double lattice_edge(const Domain& domain, double vertices) {
  const double per_vertex = domain.volume() / vertices;
  return domain.dim() == 2 ? std::sqrt(2 * per_vertex / std::sqrt(3.0))
                           : std::sqrt(3.0) / 2 * std::cbrt(2 * per_vertex);
}

std::vector<double> lattice_sample_domain(const Domain& domain, int count, std::uint64_t seed) {
  const int dim = domain.dim();
  detail::check_sample_count(domain, count);
  std::mt19937_64 rng(seed);
  const double n = count, V = domain.volume(), S = detail::sampled_boundary_measure(domain);
  // The lattice's spacing for n points in V: hexagonal, (sqrt(3)/2) a^2 per point; BCC, a^3 / 2 per point.
  const double a_total = dim == 2 ? std::sqrt(2 * V / (std::sqrt(3.0) * n)) : std::cbrt(2 * V / n);
  // Boundary points at the lattice's edge length (2D: a; 3D: the BCC nearest-neighbour distance sqrt(3)/2 a,
  // a triangulated surface of edge l having 2 / (sqrt(3) l^2) vertices per unit area); in 2D 1.15 times
  // sparser, and the lattice kept 0.9 boundary spacings away (below). Measured on the disk with 500
  // vertices, seeds 1-3 (docs/design.md): star-1 HOT density x N 0.4425 -> 0.4385, star 2 0.3322 -> 0.3297.
  constexpr double kBoundarySpacing2 = 1.15, kBoundaryGap2 = 0.9;
  const double edge = dim == 2 ? kBoundarySpacing2 * a_total : std::sqrt(3.0) / 2 * a_total;
  const int boundary = dim == 2 ? int(std::lround(S / edge)) : int(std::lround(2 * S / (std::sqrt(3.0) * edge * edge)));
  std::vector<double> pts = detail::boundary_samples(domain, count, boundary, rng);
  const long interior = long(count) - long(pts.size() / size_t(dim));
  if (interior <= 0) return pts;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double offset[3];
  for (double& o : offset) o = u(rng);
  // Lattice points keep 0.9 boundary spacings from the boundary samples (2D) or half a lattice spacing (3D).
  const double boundary_gap = kBoundaryGap2 * S / std::max(1, boundary);
  auto gap_of = [&](double spacing) { return dim == 2 ? boundary_gap : 0.5 * spacing; };
  // Spacing that gives at least `interior` lattice points: a few secant steps on the count, then shrink.
  double a = dim == 2 ? std::sqrt(2 * V / (std::sqrt(3.0) * double(interior))) : std::cbrt(2 * V / double(interior));
  size_t found = lattice_points(domain, a, offset, gap_of(a), false).size();
  // Under a quarter of the points at the spacing that would hold them all: the domain is thinner than a few
  // spacings (a plate holds no layer of lattice points until the spacing fits into its thickness, and the
  // searches below would then try ever finer lattices, each dearer), where a lattice is no start: the random
  // samples of sample_domain instead (a 1.5 mm plate at 4,286 vertices: 53 -> 0.7 s of sampling, 367 -> 324
  // outcentred tetrahedra after HOT, 95 -> 35 s CPU in all). Likewise when the searches end with too few.
  if (4 * long(found) < interior) return sample_domain(domain, count, seed);
  for (int it = 0; it < 8 && found != size_t(interior); ++it) {
    const double ratio = std::max<double>(1.0, double(found)) / double(interior);
    a *= std::pow(ratio, 1.0 / dim);
    found = lattice_points(domain, a, offset, gap_of(a), false).size();
  }
  for (int it = 0; it < 20 && long(found) < interior; ++it) {
    a *= 0.995;
    found = lattice_points(domain, a, offset, gap_of(a), false).size();
  }
  if (long(found) < interior) return sample_domain(domain, count, seed);
  const LatticePoints lp = lattice_points(domain, a, offset, gap_of(a), true);
  // Surplus: drop the lattice points nearest to the boundary (the layer the boundary samples fill anyway).
  std::vector<size_t> order(lp.distance.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) { return lp.distance[i] > lp.distance[j]; });
  order.resize(size_t(interior));
  std::sort(order.begin(), order.end());
  for (size_t i : order)
    pts.insert(pts.end(), lp.points.begin() + long(i * size_t(dim)), lp.points.begin() + long((i + 1) * size_t(dim)));
  return pts;
}

}  // namespace hot
