#pragma once
// Regular (weighted Delaunay) triangulations in 2D and 3D, computed with CGAL's
// Regular_triangulation_2/3 on Epick (exact predicates). CGAL stays inside src/triangulation/*.cpp;
// this interface is plain arrays.
#include <span>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

struct RegularTriangulation {
  // The triangulation as a mesh. Vertices are renumbered in spatial (Hilbert) order when requested;
  // mesh.positions / mesh.weights hold ALL input points (hidden ones included, referenced by no simplex),
  // in the new numbering. Top simplices are positively oriented (signed volume > 0).
  Mesh mesh;
  // neighbors[(dim+1)*s + a] = the top simplex across the facet of s opposite its local vertex a,
  // or -1 when that facet is on the convex hull.
  std::vector<int> neighbors;
  // Vertices (new numbering) that do not appear in the triangulation: hidden by the power test, or
  // duplicates of another point. Sorted ascending. Never silently dropped: callers report them.
  std::vector<int> hidden;
  // original_index[new] = index of that vertex in the input arrays; new_index[original] = its new index.
  std::vector<int> original_index;
  std::vector<int> new_index;
};

// dim is 2 or 3. positions holds n*dim coordinates, weights n values (empty span: all zero).
// Throws hot::GeometryError for NaN/inf input, fewer than dim+1 points, or points that are all
// collinear (2D) / coplanar (3D) so that no top simplex exists.
RegularTriangulation regular_triangulation(int dim, std::span<const double> positions, std::span<const double> weights,
                                           bool spatial_sort = true);

// A permutation of 0..n-1 that sorts the points along a Hilbert curve (CGAL::hilbert_sort);
// order[new] = old. dim is 2 or 3.
std::vector<int> spatial_order(int dim, std::span<const double> positions);

// Permutes positions (and weights, when not empty) into spatial_order; returns it (order[new] = old).
// For points with distinct coordinates a second call is the identity (the order depends on the set only).
std::vector<int> sort_spatially(int dim, std::vector<double>& positions, std::vector<double>& weights);

// CGAL's own weighted circumcentre (Epick construct_weighted_circumcenter_2/3 of the regular-triangulation
// traits) of a k-simplex, 1 <= k <= dim, given k+1 points (dim coordinates each) and weights.
// Provided so that tests and users can compare hot's closed-form Eq. 7 against CGAL.
void cgal_weighted_circumcenter(int dim, int k, const double* points, const double* weights, double* out);

}  // namespace hot
