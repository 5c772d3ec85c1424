#pragma once
// The stages of the optimiser pipeline (optimize_mesh in hot/optimize.hpp), each usable and tested on its
// own. In the spirit of CGAL's Mesh_global_optimizer (compute moves -> update mesh -> check convergence):
//
//   sampling           sample_domain (hot/domain.hpp)
//   connectivity       restricted_regular_triangulation / update_restricted_triangulation (hot/optimize.hpp):
//                      kept when certified regular, rebuilt by CGAL otherwise
//   move strategies    lloyd_targets, odt_targets (fixed points), the HOT position and weight blocks
//                      (L-BFGS directions over hot_density gradients, in optimizer.cpp)
//   boundary moves     vertices_on_boundary + constrain_boundary_moves: boundary vertices slide
//   step control       step_cap (no vertex moves more than 0.3 of its shortest edge, no weight more than
//                      0.3 of its square), then a strong-Wolfe line search at fixed connectivity
//   reprojection       reproject: the rules (a), (b), (c) of Section 4.1
//   acceptance         a step is kept when the energy after the connectivity update and reprojection is not
//                      higher; otherwise it is halved (energy-only evaluations) and finally rejected
//   convergence        BaselineConvergence (CGAL's largest-moves criterion), HotConvergence (relative
//                      decrease over a window)
#include <array>
#include <span>
#include <vector>

#include "hot/core/domain.hpp"
#include "hot/core/sizing.hpp"
#include "hot/optimize/optimize.hpp"

namespace hot::stages {

// Per-vertex facts of the current restricted triangulation.
struct VertexInfo {
  std::vector<char> boundary_vertex;  // on a facet of the restricted boundary
  std::vector<double> spacing;        // shortest incident edge (infinity for unreferenced vertices)
  std::vector<double> reach;          // longest incident edge (0 for unreferenced vertices)
  std::vector<unsigned char> ghost;   // per simplex: boundary facet masks (ghost dual vertices)
};
VertexInfo vertex_info(const RestrictedTriangulation& rt);

// Squared distance below which a point counts as on the boundary / as not moved by a projection, relative
// to its local spacing h: (kOnBoundary * h)^2.
inline constexpr double kOnBoundary = 1e-9;

// The stratum of every vertex (Domain's strata, include/hot/core/domain.hpp): a corner never moves, a curve
// vertex slides along its feature curve, a patch vertex on its boundary patch, an interior vertex is free
// (and becomes a patch vertex when the reprojection of Section 4.1 puts it onto the boundary). Every
// projection of a vertex in the stages below goes onto its own stratum.
enum class Stratum : unsigned char { corner, curve, patch, interior };
inline constexpr double kJoinCurve = 0.3;
class Strata {
 public:
  Strata() = default;
  // Classifies the vertices x of `domain`: on a corner (frozen[i] set by the caller for those) / a feature
  // curve / the boundary, within kOnBoundary of their spacing (info.spacing; for unreferenced vertices the
  // domain's diagonal * 1e-12).
  Strata(const Domain& domain, std::span<const double> x, const VertexInfo& info, std::span<const char> frozen);
  Stratum kind(int i) const { return kind_.empty() ? Stratum::interior : kind_[size_t(i)]; }
  int index(int i) const { return index_[size_t(i)]; }
  int count(Stratum s) const;
  const FeatureCurves& curves() const { return curves_; }
  // The closest point q of vertex i's stratum to p (a corner: p itself; an interior vertex: the boundary,
  // whose patch becomes vertex i's when `assign`).
  void project(const Domain& domain, int i, const double* p, double* q, bool assign);
  // A patch vertex that came within kJoinCurve of its spacing of a feature curve joins that curve (returns it,
  // or -1): it sits in a gap of the curve's chain, inside the diametral ball of a chain edge, which it would
  // otherwise keep out of the regular triangulation. Where the curves are inside the domain (2D constraints),
  // interior vertices join them the same way.
  int join_curve(int i, const double* p, double spacing);
  // An interior vertex that came within kJoinCurve of its spacing of an interface between two volumes (3D)
  // joins it as a patch vertex (returns the patch, or -1): so the mesh conforms to the interface.
  int join_interface(const Domain& domain, int i, const double* p, double spacing);

 private:
  std::vector<Stratum> kind_;
  std::vector<int> index_;  // curve or patch
  // The last two projections of each vertex (its stratum, the point and its closest point; an interior
  // vertex's patch): a projection is a pure function of them, and most points are projected again unchanged
  // (an ODT iteration moves a few vertices; a vertex's target and its position alternate). Measured: fandisk
  // at 3,000 vertices spends 8% of its run in the projections of vertices that did not move.
  struct Projection {
    double p[3] = {0, 0, 0}, q[3] = {0, 0, 0};
    Stratum kind = Stratum::corner;  // (no projection is memoised for a corner: none yet)
    int index = -1, patch = -1;
  };
  std::vector<std::array<Projection, 2>> memo_;
  std::vector<char> memo_next_;  // the slot the next new projection of the vertex takes
  FeatureCurves curves_;
  bool interior_curves_ = false;  // the curves are inside the domain (2D), not on its boundary
  bool interfaces_ = false;       // the domain has interfaces between volumes (3D)
};

// Reprojection rules of Section 4.1 on the triangulation of the current positions x: a vertex goes onto the
// boundary when (a) its power cell is unbounded (on the convex hull) or it is on the restricted boundary,
// (b) it is outside the domain, (c) an adjacent simplex's circumcentre or barycentre is outside the domain
// and the vertex is within half its shortest edge of the boundary. Frozen vertices never move. Returns
// how many vertices moved by more than kOnBoundary of their spacing (a vertex already on the boundary
// does not count, and is not touched). With strata, patch vertices near a feature curve join it first
// (Strata::join_curve).
int reproject(const Domain& domain, const RestrictedTriangulation& rt, const VertexInfo& info, std::vector<double>& x,
              std::span<const char> frozen, Strata* strata = nullptr);

// Vertices on the domain boundary (within kOnBoundary of their spacing), frozen ones excluded.
// With strata: the curve and patch vertices on their stratum, and interior vertices on the boundary (which
// then become patch vertices).
std::vector<char> vertices_on_boundary(const Domain& domain, std::span<const double> x, const VertexInfo& info,
                                       std::span<const char> frozen, Strata* strata = nullptr);

// A move v (n*dim) of boundary vertices that would leave the domain becomes a move along the boundary:
// (P(x + tau v) - x) / tau, P the projection onto the boundary, tau a small fraction of the spacing.
// Inward moves stay free unless `tangential` (never for curve vertices). With strata, P is the projection
// onto the vertex's stratum.
void constrain_boundary_moves(const Domain& domain, std::span<const double> x, const VertexInfo& info,
                              std::span<const char> on_boundary, bool tangential, std::span<double> v,
                              Strata* strata = nullptr);

// Keeps every vertex inside its own power cell, so that none is ever hidden (a hidden vertex is lost to the
// mesh, and with it a feature or a piece of the boundary): raises the weight w_i wherever a neighbour j in
// rt's full regular triangulation has w_j - w_i > (1 - margin) |x_i - x_j|^2 (x_i is then outside its cell),
// to that bound, repeated until no neighbour pair violates it (weights only rise, so this ends). Returns the
// number of weights raised.
// `lower` (empty, or one bound per vertex, -infinity for none): weights are first raised to these bounds.
inline constexpr double kOwnCellMargin = 0.1;
int keep_vertices_in_own_cells(const RestrictedTriangulation& rt, std::span<const double> x, std::vector<double>& w,
                               double margin = kOwnCellMargin, std::span<const double> lower = {});
// The same on the edges of rt's full triangulation listed once (regular_edges): an optimiser keeps the list
// while the connectivity lasts (building and sorting it on every attempt measured 18% of the CPU time of a
// 6,000-vertex ball).
std::vector<std::pair<int, int>> regular_edges(const RestrictedTriangulation& rt);
int keep_vertices_in_own_cells(std::span<const std::pair<int, int>> edges, int dim, std::span<const double> x,
                               std::vector<double>& w, double margin = kOwnCellMargin,
                               std::span<const double> lower = {});

// Protecting weights of the feature curves (CGAL Mesh_3's protecting balls, in the weights that HOT optimises):
// the lower bound mean(w) + r_i^2 for every vertex on a feature curve and every corner, r_i = kProtect / 2 times
// the longer of its two chain edges along the curve, so that the balls of consecutive vertices overlap; with
// every other vertex kept in its own power cell (keep_vertices_in_own_cells), the chains are edges of the
// regular triangulation. -infinity for the other vertices.
inline constexpr double kProtect = 1.2;
std::vector<double> protecting_weights(const Domain& domain, const Strata& strata, std::span<const double> x,
                                       std::span<const double> w);

// Largest step t along direction dir such that no vertex moves more than 0.3 of its shortest edge
// (positions, dir n*dim) or no weight changes by more than 0.3 of its shortest edge squared (weights, dir n).
double step_cap(bool positions, int dim, const VertexInfo& info, std::span<const double> dir, int n);

// Fixed-point targets of the baselines at zero weights: Lloyd (the centroid of each vertex's dual cell)
// and ODT (Alliez et al. 2005: the volume-weighted mean of the circumcentres of the vertex's simplices).
// Vertices in no simplex keep their position.
// With a (non-uniform) sizing field, under the energy density rho = h^-(d+2) (docs/design.md, "Sizing
// fields"): Lloyd moves to the rho-centroid of the dual cell, int_V rho x / int_V rho, over its signed flag
// pieces f with a rule exact for rho linear on each (rho(g_f)|f| and |f| (rho(g_f) g_f + C_f grad rho(g_f)),
// g_f the centroid, C_f the covariance of f); ODT to sum_T rho_T |T| c_T / sum_T rho_T |T|, rho_T = rho(b_T)
// (exact for linear rho: rho(b_T)|T| = int_T rho) (Chen & Xu 2004, Alliez et al. 2005 with density).
// Null or uniform: the plain targets above, bitwise.
std::vector<double> lloyd_targets(const Mesh& mesh, const SizingField* sizing = nullptr);
std::vector<double> odt_targets(const Mesh& mesh, const SizingField* sizing = nullptr);

// Refinement (OptimizeOptions::refine): the points to insert so that no mesh edge is longer than `ratio` times
// the target size and every feature curve is a chain of mesh edges. For each missing chain edge
// (FeatureFidelity::missing) the point of its curve half way between its two vertices; for each edge longer
// than ratio h(midpoint) (h: `target` times sizing's size, else `target`), longest first, its midpoint, put onto the
// boundary when both end points are on it (onto their common feature curve when they share one) and onto the
// boundary when it falls outside. A point within half the local size of one already chosen is skipped
// (the edges of one long, thin triangle share it), and so is one within a quarter (missing chain edges) or half
// (long edges) of it of a vertex; for a missing chain edge shorter than the local size, its length is the
// unit of both (its midpoint, half its length from its ends, would otherwise never go in: a sharp zigzag of
// short constraint segments).
struct RefinementPoints {
  std::vector<double> points;             // dim coordinates each
  std::vector<std::pair<int, int>> ends;  // the edge each point splits (its weight: their mean)
  // A point skipped for a vertex v already near it (not one of the edge's ends): for a long edge (a, b), {v, a,
  // b} (the optimiser lifts w_v to the edge's mean weight: a v of lower weight is what lets the edge pass
  // by); for a missing chain edge, v and the curve's point (the optimiser moves v there, onto the curve).
  std::vector<std::array<int, 3>> lifts;
  std::vector<int> snaps;
  std::vector<double> snap_points;  // dim coordinates per snap
  int long_edges = 0;               // edges over the ratio (before the skipping)
  int missing_chain_edges = 0;
  int off_interface_faces = 0;  // faces between two volumes off their interface (FeatureFidelity::off_interface)
};
RefinementPoints refinement_points(const Domain& domain, const Mesh& mesh, const SizingField* sizing, double target,
                                   double ratio);

// Applies fixed-point targets: each vertex moves to its target (boundary vertices, and targets outside the
// domain, are projected back onto the boundary), except frozen vertices and vertices whose move is below
// freeze_ratio of their spacing; a target further than the vertex's longest edge is pulled back to it. Returns the
// moves' statistics for the convergence test.
struct FixedPointMoves {
  int moved = 0;
  int frozen = 0;            // moves below the freeze ratio
  double largest_moves = 0;  // mean of the largest max(1, n/500) relative moves (|move| / spacing)
};
FixedPointMoves apply_fixed_point_moves(const Domain& domain, const VertexInfo& info, std::span<const double> targets,
                                        std::vector<double>& x, std::span<const char> frozen, double freeze_ratio,
                                        Strata* strata = nullptr);

// HOT phase: converged when (E[i-window] - E[i]) <= window * tolerance * |E[i]|.
class HotConvergence {
 public:
  HotConvergence(double tolerance, int window) : tolerance_(tolerance), window_(window < 1 ? 1 : window) {}
  void push(double energy) { energies_.push_back(energy); }
  bool converged() const;
  // The relative decrease per iteration over the window, (E[k - window] - E[k]) / (window |E[k]|): converged()
  // is measure() <= tolerance; infinity while the window fills.
  double measure() const;

 private:
  double tolerance_;
  int window_;
  std::vector<double> energies_;
};

}  // namespace hot::stages
