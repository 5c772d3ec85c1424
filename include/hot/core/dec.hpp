#pragma once
// Weighted discrete exterior calculus (DEC) on a primal-dual mesh, and the Hodge-star error metrics of
// Section 3 of the paper. Free functions over (Mesh, Complex, PrimalDual) (see geometry.hpp); nothing is
// cached. Orientation conventions:
//   * a k-simplex of cx.cells[k] with k < d is oriented by its sorted vertex list;
//   * a top simplex (cx.cells[d]) keeps the orientation of its stored vertex order;
//   * the dual cell of a k-simplex is oriented so that the diagonal Hodge star (*k)_ii = |*s_i| / |s_i|
//     of hodge_star_diagonal() (signed dual volumes, DEC boundary closure) is the metric.
// Full-dimensional meshes are assumed positively oriented (orient_positively) wherever a top simplex
// volume enters (the dual mass |T| = (*d)^{-1}); surfaces (dim 2 in R^3) work everywhere except where
// noted.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <span>
#include <vector>

#include <Eigen/Sparse>

#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

// ---- exterior derivatives ---------------------------------------------------------------------------

// d_k: the coboundary from k-cochains to (k+1)-cochains, a cx.count(k+1) x cx.count(k) matrix with entries
// +-1 (d_k = (boundary_{k+1})^T). Row sigma = [v_0..v_{k+1}] (in its orientation, see above) has
// (-1)^i * (orientation of the face without v_i relative to its sorted order) in the column of that face.
// Inputs:  cx  the complex of a mesh (dim 2 or 3), 0 <= k < cx.dim
// Output:  sparse matrix, column-major, compressed.  d_{k+1} * d_k == 0.
Eigen::SparseMatrix<double> exterior_derivative(const Complex& cx, int k);

// ---- Laplacians -------------------------------------------------------------------------------------

// Primal 0-form Laplacian (stiffness matrix) L = d_0^T *1 d_0, n x n, symmetric, zero row sums: the weighted
// cotan Laplacian (Laplace-Beltrami on surfaces), positive semi-definite when every *1 entry is >= 0.
// L u approximates -Laplace(u) integrated over the dual cells; its mass matrix is *0 (hodge_star(geom, 0)).
Eigen::SparseMatrix<double> primal_laplacian(const Complex& cx, const PrimalDual& geom);

// Dual 0-form Laplacian S = d_{d-1} (*_{d-1})^{-1} d_{d-1}^T, m x m over the dual vertices (top simplices),
// INCLUDING the boundary terms: a boundary facet F of T links the dual vertex c_T to a ghost dual vertex at
// the facet's circumcentre c_F (the DEC closure, dual length |*F| = signed |c_F c_T|), which stays on the
// diagonal as |F| / |*F|. S u approximates -Laplace(u) integrated over the top simplices; its mass is
// (*d)^{-1} = |T|. Throws GeometryError when a facet has a (numerically) zero dual length, since its
// (*_{d-1})^{-1} entry is infinite.
Eigen::SparseMatrix<double> dual_laplacian(const Complex& cx, const PrimalDual& geom);

// ---- Dirichlet problems -----------------------------------------------------------------------------

// A Dirichlet-restricted symmetric system A x = rhs and how its unknowns map back.
struct DirichletSystem {
  Eigen::SparseMatrix<double> A;  // symmetric (full storage)
  Eigen::VectorXd rhs;
  std::vector<int> unknowns;  // global index (vertex or top simplex) of every unknown
  int negative_stars = 0;     // entries of the star used (*1 primal, *_{d-1} dual) that are < 0
};

// Primal Poisson problem -Laplace(u) = f with u = g on the fixed vertices:
//   L_FF u_F = (*0 f)_F - L_FB g_B  over the free vertices F.
// Inputs:  f      per-vertex source values (n; empty = 0), integrated with the diagonal mass *0
//          g      per-vertex Dirichlet values (n; empty = 0), read at fixed vertices only
//          fixed  per-vertex mask (n) of Dirichlet vertices; empty = the boundary vertices cx.boundary[0]
// Vertices referenced by no top simplex are never unknowns (their solution value is g, or 0).
DirichletSystem primal_dirichlet_system(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                        std::span<const double> f, std::span<const double> g,
                                        std::span<const char> fixed = {});

// Dual Poisson problem on the dual vertices (every top simplex is an unknown):
//   S u = |T| f_T + sum over boundary facets F of T of (|F| / |*F|) g_F
// Inputs:  f  per-top-simplex source values (m; empty = 0), integrated with (*d)^{-1} = |T|
//          g  per-facet Dirichlet values (cx.count(d-1); empty = 0), the value at the ghost dual vertex of
//             each boundary facet, i.e. at the facet's weighted circumcentre (see subsimplex_circumcenters);
//             interior entries are ignored.
DirichletSystem dual_dirichlet_system(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                      std::span<const double> f, std::span<const double> g);

// What a sparse solve did.
struct LinearSolveInfo {
  std::string solver;        // "cholmod-llt", "cholmod-ldlt" or "sparse-lu"
  bool spd = false;          // the supernodal Cholesky factorisation succeeded: the matrix is SPD
  bool indefinite = false;   // !spd: negative (or zero) pivots; typically from negative star entries
  int negative_pivots = -1;  // 0 for LL^T; negative entries of D for LDL^T (the inertia); -1 for LU
  int negative_stars = 0;    // copied from DirichletSystem
  int unknowns = 0;
  double relative_residual = 0;  // |A x - b| / |b| (absolute when b = 0)
  bool success = false;          // a factorisation succeeded and the residual is < 1e-8
};

// One factorisation of a symmetric sparse matrix (full storage; the lower triangle is read), chosen by what
// succeeds: CHOLMOD supernodal LL^T ("cholmod-llt": SPD), else CHOLMOD simplicial LDL^T without pivoting
// ("cholmod-ldlt": symmetric indefinite; its D gives the inertia by Sylvester's law), else Eigen's SparseLU
// ("sparse-lu", when allow_lu; no inertia).
class SymmetricFactorization {
 public:
  explicit SymmetricFactorization(const Eigen::SparseMatrix<double>& A, bool allow_lu = true);
  ~SymmetricFactorization();
  SymmetricFactorization(const SymmetricFactorization&) = delete;
  SymmetricFactorization& operator=(const SymmetricFactorization&) = delete;

  bool ok() const { return ok_; }                           // a factorisation succeeded
  bool spd() const { return spd_; }                         // the Cholesky one
  int negative_pivots() const { return negative_pivots_; }  // 0 when SPD, -1 unknown (LU or failure)
  const std::string& method() const { return method_; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;  // NaN when !ok()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Eigen::Index size_ = 0;
  bool ok_ = false, spd_ = false;
  int negative_pivots_ = -1;
  std::string method_;
};

// Solves a symmetric sparse system with SymmetricFactorization; when the LDL^T solution leaves a relative
// residual >= 1e-8, SparseLU is tried as well.
Eigen::VectorXd solve_symmetric(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b, LinearSolveInfo& info);

struct PoissonSolution {
  Eigen::VectorXd u;  // per vertex (primal) or per top simplex (dual)
  LinearSolveInfo info;
};

// Solves the primal Poisson problem of primal_dirichlet_system (Laplace: f empty). u has n entries: the
// solution at free vertices, g at fixed and unreferenced vertices.
// Example: u_exact sampled on all vertices as g, f = -Laplace(u_exact) sampled per vertex.
PoissonSolution solve_poisson_primal(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                     std::span<const double> f, std::span<const double> g,
                                     std::span<const char> fixed = {});

// Solves the dual Poisson problem of dual_dirichlet_system. u has m entries: the values at the weighted
// circumcentres c_T (geom.circumcenters).
PoissonSolution solve_poisson_dual(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                   std::span<const double> f, std::span<const double> g);

// Weighted circumcentre of every k-simplex of cx.cells[k] (count(k) * ambient_dim coordinates), e.g. the
// ghost dual vertices of the boundary facets (k = d-1). Throws GeometryError on a degenerate simplex.
std::vector<double> subsimplex_circumcenters(const Mesh& mesh, const Complex& cx, int k);

// ---- condition numbers ------------------------------------------------------------------------------

struct ConditionNumber {
  double kappa = 0;              // |lambda|max / |lambda|min (= lambda_max / lambda_min when SPD); inf if singular
  double lambda_max = 0;         // eigenvalue of largest magnitude (signed)
  double lambda_min = 0;         // eigenvalue of smallest magnitude (signed)
  bool indefinite = false;       // some eigenvalue < 0 (from the LDL^T inertia and the two eigenvalues' signs)
  int negative_eigenvalues = 0;  // inertia of the LDL^T factorisation (Sylvester), -1 when it failed
  bool converged = true;         // both eigenvalue iterations converged
  int size = 0;
  std::string method;  // "spectra" or "dense" (small matrices)
};

struct ConditionOptions {
  int dense_below = 32;  // matrices smaller than this use Eigen::SelfAdjointEigenSolver
  int max_iterations = 5000;
  double tolerance = 1e-10;
  int ncv = 40;  // Lanczos basis size (clamped to the matrix size)
};

// Condition number of a symmetric sparse matrix: the largest-magnitude eigenvalue from
// Spectra::SymEigsSolver (SortRule::LargestMagn; = largest algebraic for SPD matrices) and the
// smallest-magnitude one from Spectra::SymEigsShiftSolver with sigma = 0. The shift-invert operator reuses
// one SymmetricFactorization, which also gives the inertia (negative_eigenvalues: 0 for LL^T, the negative
// pivots of LDL^T); when neither CHOLMOD factorisation works, Spectra's own SparseSymShiftSolve (SparseLU;
// negative_eigenvalues = -1). Singular (or numerically singular) A: lambda_min = 0, kappa = inf.
ConditionNumber condition_number(const Eigen::SparseMatrix<double>& A, const ConditionOptions& options = {});

// kappa of the Dirichlet-restricted primal Laplacian L_II (interior vertices unknown, boundary fixed; on a
// closed surface nothing is fixed and L is singular: kappa = inf).
ConditionNumber primal_laplacian_condition(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                           const ConditionOptions& options = {});
// kappa of the dual Laplacian S with its ghost-vertex Dirichlet terms.
ConditionNumber dual_laplacian_condition(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                         const ConditionOptions& options = {});

// ---- quadrature -------------------------------------------------------------------------------------

// A quadrature rule on the n-simplex in barycentric coordinates, weights normalised to sum 1 (so that
// sum_q weight_q f(x_q) is the MEAN of f over the simplex).
struct SimplexQuadrature {
  int dim = 0;
  std::vector<double> barycentric;  // (dim+1) per point
  std::vector<double> weights;      // one per point (some negative for Grundmann-Moller)
  int size() const { return int(weights.size()); }
};

// Grundmann-Moller rule of odd degree 2s+1 >= `degree` on the n-simplex (n = 0..3; n = 0: one point).
// Exact for polynomials up to that degree.
SimplexQuadrature grundmann_moller(int n, int degree);

// Gauss-Legendre rule with n points on [0, 1]: nodes ascending, weights summing to 1; exact for polynomials
// of degree 2n-1. n is clamped to 1..64; the rules are computed once (Newton on P_n) and shared.
struct LineQuadrature {
  std::vector<double> x, w;
};
const LineQuadrature& gauss_legendre(int n);

// ---- Hodge-star errors (Section 3) ------------------------------------------------------------------

// The component f of a k-form along sigma (and of *form along *sigma, Eq. 4), as a function of a point
// x[0..2] (always 3 coordinates, zero beyond ambient_dim). Called concurrently from several threads: must be
// thread-safe.
using ScalarField = std::function<double(const double* x)>;

// f(x) = a . x + b
ScalarField linear_field(const std::array<double, 3>& a, double b);
// f(x) = sin(2 x) cos(3 y) + z   (z = 0 in the plane)
ScalarField sine_field();

struct ErrorNorms {
  double l1 = 0, l2 = 0, linf = 0;
};

struct HodgeStarErrorOptions {
  int quadrature_degree = 5;     // Grundmann-Moller degree on sigma and on every flag piece of *sigma
  bool include_boundary = true;  // false: skip k-simplices flagged in cx.boundary[k]
};

// For every k-simplex sigma (Eq. 4, with signed volumes):
//   primal_integral   I_s  = int_sigma f        = |sigma| * (quadrature mean over sigma)
//   dual_integral     I_*s = int_{*sigma} f     = sum over the flag pieces [c_sigma, c_.., .., c_T] of every
//                                                 top simplex T > sigma (the pieces above level k, one per
//                                                 ordering of T's other vertices) of signed volume * mean
//   dual_volume       |*s| = sum of the pieces' signed volumes (= geom.dual_volume[k] up to rounding)
//   density           e    = | I_s / |sigma| - I_*s / |*sigma| |          (mean over sigma - mean over *sigma)
//   diamond           w    = | |sigma| |*sigma| | / binom(d, k)
// and the norms
//   star            : E_p of Section 3.2, the diamond-weighted norms of e:
//                     l1 = sum w e, l2 = sqrt(sum w e^2), linf = max e.
//                     This is the paper's error measure of *k AND of (*k)^{-1}: e and w are symmetric in
//                     sigma <-> *sigma, so "exchanging the roles" gives the same numbers.
//   star_cochain    : plain vector norms (l1 = sum, l2 = sqrt of sum of squares, linf = max) of the error of
//                     the dual cochain *k applied to the exact primal cochain:
//                     a = | (|*s|/|s|) I_s - I_*s | = |*s| e   (an error of an integral over *sigma)
//   inverse_cochain : the same for (*k)^{-1} applied to the exact dual cochain:
//                     b = | (|s|/|*s|) I_*s - I_s | = |s| e    (an error of an integral over sigma)
//                     The two cochain errors weight e by the dual resp. primal volume, so unlike E_p they
//                     distinguish *k from its inverse (e.g. for *0: a_i = |V_i| e_i, b_i = e_i).
// k-simplices whose |*sigma| is numerically zero (below 1e-12 diag^(d-k), diag = bounding-box diagonal)
// have no dual mean: they get e = 0 and w = 0 and are counted in `degenerate`; their a is still counted.
// Skipped (boundary) simplices have e = 0, w = 0 and appear in no norm.
// Throws GeometryError on a degenerate top simplex.
struct HodgeStarErrors {
  int k = 0;
  std::vector<double> primal_integral, dual_integral, dual_volume;
  std::vector<double> density, diamond;
  ErrorNorms star, star_cochain, inverse_cochain;
  int evaluated = 0;   // k-simplices entering the norms
  int degenerate = 0;  // of which with a zero dual volume (no density)
};

HodgeStarErrors hodge_star_errors(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, int k,
                                  const ScalarField& f, const HodgeStarErrorOptions& options = {});

// ---- circumcentre placement -------------------------------------------------------------------------

// Number of top simplices whose weighted circumcentre (geom.circumcenters) lies farther than
// fraction * (bounding-box diagonal of all mesh vertices) from their barycentre (Fig. 11 uses 0.005).
int count_far_circumcenters(const Mesh& mesh, const PrimalDual& geom, double fraction = 0.005);

}  // namespace hot
