#pragma once
// Regular (weighted Delaunay) triangulations in 2D and 3D, computed with CGAL's
// Regular_triangulation_2/3 on Epick (exact predicates). CGAL stays inside src/triangulation/*.cpp;
// this interface is plain arrays.
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "hot/core/mesh.hpp"
#include "hot/core/regularity.hpp"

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

// The regular triangulation of positions / weights reached by bistellar flips (flip_to_regular, with CGAL's exact
// predicates where the floating-point tests cannot decide) from `simplices` / `neighbors`, a triangulation of the
// same points (typically the regular one before they moved or their weights changed), with no renumbering:
// exactly what regular_triangulation(dim, positions, weights, false) returns, the same simplices in the same
// order. std::nullopt when the flips stop short (a vertex must be hidden or come back, an inverted simplex
// inside, a tie, coplanar hull facets): then call regular_triangulation. result (optional): how the flips ended
// and how many there were.
std::optional<RegularTriangulation> regular_triangulation_by_flips(int dim, std::span<const double> positions,
                                                                   std::span<const double> weights,
                                                                   std::span<const int> simplices,
                                                                   std::span<const int> neighbors, int max_flips,
                                                                   FlipResult* result = nullptr);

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

// Sliver exudation by weights (Cheng, Dey, Edelsbrunner, Facello and Teng 2000; CGAL's exude_mesh_3 does it for
// Mesh_3): in the regular triangulation of `positions` (3D, n points) with `weights`, each sliver — a tetrahedron
// of the domain's mesh with a dihedral angle below sliver_degrees — from the thinnest, tries weights of each of its
// movable vertices (up to +60% and down to -15% of the sliver's longest edge squared) by CGAL's insert and remove,
// and keeps the one that lifts the smallest dihedral angle of the tetrahedra that change most (those that are not
// in both triangulations, and the vertex's own, whose weighted circumcentres move), with no more outcentred
// tetrahedra among them, no vertex hidden and the same facets between tetrahedra of different labels (the
// boundary and the interfaces conform as before) — or, for a sliver below hard_degrees, with at most 4 more
// outcentred tetrahedra when the angle there grows by half. Three passes over the slivers left; then, for the
// slivers still left, moves of their free vertices along the normal of the opposite face by 3-22% of the longest
// edge (put back onto their boundary patch by `onto`), kept by the same test,
// and the weights again. weights and positions are updated in place (label must read positions). label(4 vertex
// indices): 0 for a tetrahedron that is not part of the domain's mesh (SimplexJudge's test), else its region (any
// positive value).
struct ExudeResult {
  int slivers_before = 0, slivers_after = 0;  // tetrahedra below sliver_degrees in the domain
  int pumped = 0;                             // vertices whose weight changed
  int moved = 0;                              // free vertices moved
  bool undone = false;  // set by the optimiser when the exuded mesh lost a chain edge and it took it back
  double min_dihedral_before = 0, min_dihedral_after = 0;  // degrees (sliver_degrees when there is none)
};
// What may change and what must stay (per vertex flags: n values, or empty for none).
struct ExudeConstraints {
  std::span<const char> movable;      // the weight may change
  std::span<const char> free;         // the position may move (then onto, if given, puts it back on its constraint)
  std::span<const char> on_boundary;  // boundary vertices: the boundary's facets among them may flip; no other
                                      // facet between labels changes
  std::span<const char> on_feature;   // feature curves' vertices: no edge between two of them is lost
  std::function<void(int vertex, const double* p, double* out)> onto;  // a free vertex's position p onto its patch
  std::function<int(const int* vertices)> label;                       // see above
  // Optional: whether the edge between two points is too long; no change makes more tetrahedra with such an edge
  // (the meshing job: over its longest edge before, or the refinement's ratio, in target sizes).
  std::function<bool(const double* a, const double* b)> too_long;
};
ExudeResult exude_slivers(std::vector<double>& positions, std::vector<double>& weights, const ExudeConstraints& c,
                          double sliver_degrees, double hard_degrees = 0);

}  // namespace hot
