#pragma once
// Is a given triangulation still THE regular triangulation of its vertices after they moved (or their
// weights changed)? A floating-point certificate with a safety margin, so that the optimiser can keep its
// connectivity instead of asking CGAL for a rebuild when nothing changed (between HOT iterations almost no
// simplex changes).
//
// The certificate (Edelsbrunner & Shah 1996: a triangulation of the convex hull of its vertices that is
// locally regular at every interior facet is the regular triangulation of those vertices):
//   1. every top simplex is positively oriented (signed volume > margin): the triangulation is valid;
//   2. the boundary (hull) is locally strictly convex at every ridge: it triangulates the convex hull;
//   3. at every interior facet the vertex opposite across it has positive power distance (> margin) to the
//      weighted circumsphere (orthosphere) of the simplex on this side: locally regular, strictly.
// Every test is strict beyond a relative margin (kRegularityMargin times the magnitude of the terms), so a
// configuration within round-off of a degeneracy (a flip is a tie, a hull facet is coplanar with its
// neighbour, a simplex is flat) is NOT certified: the caller rebuilds with exact predicates then. Hence a
// certified triangulation is the one CGAL's exact construction would return (up to the order of simplices).
// Hidden vertices (no simplex) are not certified either: the caller rebuilds when there are any.
#include <span>
#include <vector>

namespace hot {

inline constexpr double kRegularityMargin = 1e-10;

struct RegularityCheck {
  bool regular = false;
  int inverted = 0;      // top simplices not strictly positively oriented
  int non_convex = 0;    // hull ridges not strictly convex
  int non_regular = 0;   // interior facets failing the strict power test (each counted once)
  int unreferenced = 0;  // vertices in no simplex
};

// dim 2 or 3; positions n*dim, weights n (empty: zero), simplices m*(dim+1), neighbors m*(dim+1) as
// regular_triangulation returns them (-1 on the hull). Parallel (TBB); the answer does not depend on the
// thread count.
RegularityCheck check_regular_triangulation(int dim, std::span<const double> positions, std::span<const double> weights,
                                            std::span<const int> simplices, std::span<const int> neighbors);

// The same tests on a sub-complex (neighbors -1 across its boundary) without the hull test: every simplex
// strictly positively oriented, every interior facet strictly locally regular, no vertex unreferenced. This is
// NOT a certificate of regularity when the sub-complex is not convex (a vertex across a concave part of its
// boundary may lie inside an orthosphere); `regular` says that these tests passed.
RegularityCheck check_locally_regular(int dim, std::span<const double> positions, std::span<const double> weights,
                                      std::span<const int> simplices, std::span<const int> neighbors);

// Bistellar flips from a triangulation of the points (the regular one before they moved or their weights
// changed) to their regular triangulation, in place (Edelsbrunner & Shah 1996; Joe 1991): every interior facet
// that fails the power test is flipped (2-3 or 3-2 in 3D, 2-2 in 2D) where its configuration allows, a hull ridge
// gone reflex is filled with the simplex of its two hull facets, and a simplex on the hull that a vertex's move
// inverted (or flattened) is peeled off first. Each test is the floating-point one of the certificate where it is
// beyond its margin and the simplex is not nearly flat, else the exact one (`exact`; without it the flips stop
// there). They stop, leaving the arrays unspecified, on an inverted simplex inside, an exact tie (a flip between
// two regular triangulations, or coplanar hull facets: CGAL's symbolic perturbation decides those), a facet no
// flip mends (a vertex must be hidden, a 4-4 flip is due), a vertex left in no simplex, or more than max_flips
// flips. On `done` every interior facet and every hull ridge passes its test strictly, hence (Edelsbrunner &
// Shah) the simplices, removed slots dropped and neighbours renumbered, are THE regular triangulation.
// Exact signs (e.g. CGAL's filtered predicates) for the tests that the floating-point ones leave within their
// margin of zero. points: dim + 1 (orientation: 1 positive, -1 negative, 0 degenerate) or the dim + 1 of a
// positively oriented simplex with their weights (power_side of q: 1 outside the orthosphere, -1 inside, 0 on).
struct ExactTests {
  int (*orientation)(int dim, const double* const* points);
  int (*power_side)(int dim, const double* const* points, const double* weights, const double* q, double q_weight);
};
struct FlipResult {
  enum class Stop { done, inverted, degenerate, stuck, too_many, invalid } stop = Stop::invalid;
  int flips = 0;
};
FlipResult flip_to_regular(int dim, std::span<const double> positions, std::span<const double> weights,
                           std::vector<int>& simplices, std::vector<int>& neighbors, int max_flips,
                           const ExactTests* exact = nullptr);

}  // namespace hot
