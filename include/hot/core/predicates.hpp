#pragma once
// The geometric decisions hot makes about one simplex, each made here once with a named tolerance, so that
// the statistics, the pictures, the energies and the optimiser agree on every simplex (CGAL's traits
// concepts are the model: one predicate per question).
//
//   degenerate:  a full-dimensional simplex with |det [x_1 - x_0 .. x_d - x_0]| <= kDegenerate * l^d, l^2
//                the largest squared edge from x_0 — no weighted circumcentre, no energy, no dual volume.
//                Relative to the simplex's own size (scale invariant); exactly flat and NaN simplices are
//                degenerate. The Gram form used for k-simplices of any dimension, det(E^T E) <=
//                kDegenerate^2 * l^(2k), is the same test (det(E^T E) = det(E)^2 when k = d).
//   outcentred:  the weighted circumcentre lies outside the simplex: its smallest barycentric coordinate
//                is below -kOutcentered. A circumcentre on a facet (right triangles, cospherical points)
//                is inside up to round-off: kOutcentered absorbs the round-off of the barycentric solve.
#include <algorithm>
#include <cmath>

namespace hot {

namespace tolerance {
inline constexpr double kDegenerate = 1e-14;
inline constexpr double kOutcentered = 1e-12;
}  // namespace tolerance

// det: the determinant of the edge vectors from vertex 0 (d! times the signed volume); max_edge_squared: the
// largest squared length of those edges; dim: 2 or 3. T is double, or a SIMD pack of doubles (then the
// result is a mask, one test per lane: the flag geometry's packed kernels).
template <class T>
inline auto is_degenerate_determinant(const T& det, const T& max_edge_squared, int dim) {
  using std::abs, std::sqrt;
  const T bound = dim == 2 ? tolerance::kDegenerate * max_edge_squared
                           : tolerance::kDegenerate * max_edge_squared * sqrt(max_edge_squared);
  return !(abs(det) > bound);
}

// The same test in Gram form for a k-simplex in any ambient dimension: gram_det = det(E^T E).
inline bool is_degenerate_gram(double gram_det, double max_edge_squared, int k) {
  return !(max_edge_squared > 0) ||
         !(std::abs(gram_det) > tolerance::kDegenerate * tolerance::kDegenerate * std::pow(max_edge_squared, k));
}

// barycentric: the count = d + 1 barycentric coordinates of a top simplex's weighted circumcentre.
inline bool is_outcentered(const double* barycentric, int count) {
  return *std::min_element(barycentric, barycentric + count) < -tolerance::kOutcentered;
}

}  // namespace hot
