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

}  // namespace hot
