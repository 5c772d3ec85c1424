#pragma once
// The geometric decisions hot makes about one simplex, each made here once with a named tolerance, so that
// the statistics, the pictures, the energies and the optimiser agree on every simplex (CGAL's traits
// concepts are the model: one predicate per question).
//
//   degenerate:  a full-dimensional simplex with |det [x_1 - x_0 .. x_d - x_0]| <= kDegenerate * l^d, l^2
//                the largest squared edge from x_0 — no weighted circumcentre, no energy, no dual volume.
//                Relative to the simplex's own size (scale invariant); exactly flat and NaN simplices are
//                degenerate. A triangle in R^3 is tested in its own plane, an edge is degenerate when it
//                has zero length (is_degenerate_simplex).
//   outcentred:  the weighted circumcentre lies outside the simplex: its smallest barycentric coordinate
//                is below -kOutcentered. A circumcentre on a facet (right triangles, cospherical points)
//                is inside up to round-off: kOutcentered absorbs the round-off of the barycentric solve.
#include <algorithm>
#include <cmath>
#include <limits>

namespace hot {

namespace tolerance {
inline constexpr double kDegenerate = 1e-14;
inline constexpr double kOutcentered = 1e-12;
// Two points of a domain coincide (a vertex on a corner, a point on the boundary, a corner on a feature curve)
// when their squared distance is at most kCoincident2 times the squared diagonal of the domain's bounding box:
// 1e-12 of the diagonal, relative to the domain's size.
inline constexpr double kCoincident2 = 1e-24;
// ... and within the round-off of the coordinates: this many units in the last place of the largest.
inline constexpr double kRoundoffUlps = 64;
}  // namespace tolerance

// The squared diagonal of the box [lo, hi] in `dim` dimensions (Domain::bounding_box's).
inline double squared_diagonal(const double* lo, const double* hi, int dim) {
  double diag2 = 0;
  for (int c = 0; c < dim; ++c) diag2 += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  return diag2;
}
// The squared distance within which two points of a domain whose bounding box is [lo, hi] coincide:
// kCoincident2 of its squared diagonal, and never less than the round-off of its coordinates (kRoundoffUlps units
// in the last place of the largest, squared). A part far from the origin against its size is in the second case:
// a cube of side 1e-3 at (10, 10, 10), whose diagonal's 1e-12 is one unit in the last place of 10, saw the
// round-off of its boundary points' projections as distances off the boundary, and kept 160 flat tetrahedra on
// its faces (1,879 outcentred against 77 at the origin).
inline double coincidence_bound2(const double* lo, const double* hi, int dim) {
  double largest = 0;
  for (int c = 0; c < dim; ++c) largest = std::max({largest, std::abs(lo[c]), std::abs(hi[c])});
  const double roundoff = tolerance::kRoundoffUlps * std::numeric_limits<double>::epsilon() * largest;
  return std::max(tolerance::kCoincident2 * squared_diagonal(lo, hi, dim), roundoff * roundoff);
}
// Whether a squared distance makes two points coincide, against a coincidence_bound2.
inline bool coincide(double distance2, double bound2) { return distance2 <= bound2; }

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

// The degeneracy of a k-simplex given by its k + 1 vertices (`ambient` coordinates each; 1 <= k <= ambient <= 3),
// decided exactly as the flag geometry decides it (src/core/geometry/flag_geometry.hpp, which evaluates
// is_degenerate_determinant above on the same numbers): a full-dimensional simplex by its determinant; a
// triangle in R^3 by the same test in its own plane (the 2D determinant of its frame coordinates); an edge when
// its length is zero. Every place that refuses a degenerate simplex — the energies, the circumcentres, mesh
// validation, the statistics, the *d weights, the optimiser's stages — uses this test or the flags, so they
// agree on every simplex (tests/optimize/degeneracy_test.cpp checks them at the threshold). NaN and infinite
// coordinates are degenerate. Defined in src/core/geometry/simplex.cpp.
bool is_degenerate_simplex(int k, int ambient, const double* points);

// barycentric: the count = d + 1 barycentric coordinates of a top simplex's weighted circumcentre.
inline bool is_outcentered(const double* barycentric, int count) {
  return *std::min_element(barycentric, barycentric + count) < -tolerance::kOutcentered;
}

}  // namespace hot
