#pragma once
// Internal: the steps shared by sample_domain (random inside) and lattice_sample_domain (lattice inside).
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"

namespace hot::detail {

// The measure Domain::sample_boundary spreads its points over: the boundary, and the curves inside the domain
// (2D constraints) or the interfaces between its volumes (3D).
inline double sampled_boundary_measure(const Domain& domain) {
  return domain.boundary_measure() + domain.interior_curve_length() + domain.interface_area();
}

// Squared distance from a point to the boundary or, when nearer, to a curve inside the domain (2D) or an
// interface (3D): the clearance interior samples keep from the strata that have samples of their own.
class StrataClearance {
 public:
  explicit StrataClearance(const Domain& domain)
      : domain_(domain),
        inner_(domain.dim(),
               domain.interior_curve_length() > 0 ? domain.feature_curves() : std::vector<std::vector<double>>{}) {}
  double squared(const double* p) const {
    const int d = domain_.dim();
    double q[3], s = 0;
    domain_.project_to_boundary(p, q);
    for (int c = 0; c < d; ++c) s += (p[c] - q[c]) * (p[c] - q[c]);
    if (inner_.size() > 0) {
      double t = 0;
      inner_.nearest(p, q, &t);
      s = std::min(s, t);
    }
    if (interfaces_ && domain_.nearest_interface(p, s, q) >= 0) {
      double t = 0;
      for (int c = 0; c < d; ++c) t += (p[c] - q[c]) * (p[c] - q[c]);
      s = std::min(s, t);
    }
    return s;
  }

 private:
  const Domain& domain_;
  FeatureCurves inner_;
  bool interfaces_ = domain_.interface_area() > 0;
};

// Throws hot::Error when `count` is below dim + 1.
void check_sample_count(const Domain& domain, int count);

// `boundary` points of Domain::sample_boundary, clamped to [dim + 1, count / 2] and never more than `count`.
std::vector<double> boundary_samples(const Domain& domain, int count, int boundary, std::mt19937_64& rng);

// Sample elimination (Yuksel 2015, "Sample Elimination for Generating Poisson Disk Sample Sets"): of the
// candidate points (flat, dim coordinates each), the indices of the `keep` that stay after removing, one at a
// time, the candidate most crowded by its neighbours within 2 r_max (candidates still in and the fixed points,
// which are never removed), crowding sum_j (1 - d_ij / (2 r_max))^8 with d_ij clamped below at 2 r_min. Unlike
// dart throwing it returns exactly `keep` points, and unlike random points relaxed afterwards it leaves no
// gaps: every region keeps points in proportion to its measure. r_max: the Poisson-disk radius of the
// candidates' support for the final count (surface of area A, n points in all: sqrt(A / (2 sqrt(3) n))).
// Deterministic (ties by index); returned in increasing order.
std::vector<int> eliminate_samples(const std::vector<double>& candidates, const std::vector<double>& fixed, int dim,
                                   int keep, double r_max);

}  // namespace hot::detail
