#pragma once
// HOT mesh optimisation (Section 4.1, Fig. 3 of the paper) and its CVT / ODT baselines.
//
// The mesh is the regular triangulation of (positions, weights) restricted to the domain (simplices whose
// barycentre is inside). Each HOT iteration takes a quasi-Newton (L-BFGS, memory 7) or gradient step in the
// positions, with a line search satisfying the strong Wolfe conditions at fixed connectivity, updates the
// regular triangulation, then does the same in the weights (they have different units: m vs m^2). The
// energy is HOT/|M| with ghost dual vertices at the boundary. After a position step a vertex is reprojected
// onto the boundary when (a) its power cell is unbounded (it is on the convex hull), (b) it left the
// domain, or (c) an adjacent simplex's circumcentre or barycentre is outside the domain. A step whose
// energy after the update is higher than before is rejected (the L-BFGS memory is then reset), so the
// energy never increases across accepted steps.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "hot/domain.hpp"
#include "hot/energy.hpp"
#include "hot/mesh.hpp"

#include <Eigen/Sparse>

namespace hot {

enum class Variables { weights, positions, both };

struct OptimizeOptions {
  std::string method = "hot";   // "cvt" (Lloyd), "odt" (Alliez et al. 2005), or "hot"
  std::string init = "cvt";     // for "hot": the baseline run first, init_iterations times
  int init_iterations = 10;
  int iterations = 100;         // outer iterations (one position step + one weight step each for "hot")
  Variables variables = Variables::both;
  StarMix mix;                  // energy: sum_k mix.star_weight[k] * (*k-HOT22) / |M|
  bool lbfgs = true;            // false: plain gradient descent (with the same Wolfe line search)
  int memory = 7;               // L-BFGS memory (the paper's M = 7)
  double relative_tolerance = 1e-7;  // stop when an iteration lowers the energy by less than this, relatively
  double gradient_tolerance = 1e-10; // stop when the gradient norm (both blocks) falls below this
  bool fix_boundary = false;    // never move vertices that start on the boundary (for "weights" mode this is moot)
  const std::atomic<bool>* stop = nullptr;   // set asynchronously (Ctrl-C): stop after the current step
  std::function<void(int iteration, int total, double energy)> progress;  // called after each iteration
};

struct IterationRecord {
  int iteration = 0;
  std::string phase;       // "cvt", "odt", "positions", "weights"
  double energy = 0;       // HOT density after the step (for cvt/odt: the same HOT energy, for comparison)
  double gradient_norm = 0;
  double step = 0;
  bool accepted = true;
  int simplices = 0;
  int hidden = 0;
  int reprojected = 0;
};

struct OptimizeResult {
  Mesh mesh;                // final restricted regular triangulation (all points; hidden ones unreferenced)
  std::vector<int> neighbors;
  std::vector<IterationRecord> history;
  double initial_energy = 0, final_energy = 0;
  std::string stop_reason;  // "converged (relative decrease)", "converged (gradient)", "iteration limit", "interrupted", ...
};

// The regular triangulation of the points restricted to the domain, with its neighbour array (-1 across
// the restricted boundary) and the vertices whose power cell is unbounded (on the convex hull).
struct RestrictedTriangulation {
  Mesh mesh;
  std::vector<int> neighbors;
  std::vector<int> hidden;
  std::vector<char> on_hull;
};
RestrictedTriangulation restricted_regular_triangulation(const Domain& domain, const std::vector<double>& positions,
                                                         const std::vector<double>& weights);

// Weights only, on a FIXED mesh (positions and connectivity kept exactly): minimises the star
// combination's HOT_{2,2} energy (plain sums) over the weights with LBFGSpp's L-BFGS (memory 7, strong Wolfe
// line search). The gauge (a constant added to every weight changes nothing) is fixed by keeping the mean.
struct FixedWeightsResult {
  std::vector<double> weights;
  double energy_before = 0, energy_after = 0;
  int iterations = 0;
  double gradient_norm = 0;
};
FixedWeightsResult optimize_weights_fixed(const Mesh& mesh, const StarMix& mix, int max_iterations = 500,
                                          double gradient_tolerance = 1e-10);

// Signed dual lengths of the interior facets ((d-1)-faces with two cofaces) of a fixed mesh, with their
// (exact: the lengths are affine in the weights) Jacobian in the weights.
struct DualFacetLengths {
  std::vector<int> facet;                // facet id in build_complex(mesh).cells[d-1]
  std::vector<double> length;            // at the mesh's weights
  Eigen::SparseMatrix<double> jacobian;  // facets x vertices
};
DualFacetLengths interior_dual_lengths(const Mesh& mesh);

// Like optimize_weights_fixed, with the weights also keeping every interior signed dual length >= 0 where it
// is >= 0 at the input weights, and no lower than on input where it is negative (so a regular input stays
// regular with a valid power dual, the count of negative dual edges of a non-regular input cannot grow, and
// the energy of every star stays bounded below). Quadratic penalties of increasing stiffness, then
// a step back along the segment from the (feasible) input weights to the first feasible point, so the
// constraints hold exactly.
FixedWeightsResult optimize_weights_keep_regular(const Mesh& mesh, const StarMix& mix, int max_iterations = 500);

// Runs options.method from the given vertices (dim(domain) coordinates each) and weights.
OptimizeResult optimize_mesh(const Domain& domain, std::vector<double> positions, std::vector<double> weights,
                             const OptimizeOptions& options);

}  // namespace hot
