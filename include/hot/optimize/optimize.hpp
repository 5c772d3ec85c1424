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
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"
#include "hot/core/energy.hpp"
#include "hot/cgal/triangulation.hpp"
#include "hot/core/mesh.hpp"

#include <Eigen/Sparse>

namespace hot {

enum class Variables { weights, positions, both };

// The optimiser's methods: the two fixed-point baselines and HOT (Fig. 3).
enum class Method { cvt, odt, hot };
// What one iteration record is about.
enum class Phase { cvt, odt, positions, weights };
// Why a run ended. `converged`: the criterion of the last phase held (baselines: CGAL's average of the
// largest relative moves; HOT: relative decrease over a window, or a vanishing gradient, or no descent
// direction left); `iteration_limit`: the safety cap (or an explicit --iterations) was reached first.
// `stalled`: a baseline's convergence measure stopped improving for kStallIterations iterations (its vertices
// oscillate) before reaching the convergence ratio.
enum class StopReason { converged, iteration_limit, interrupted, stalled };

// What OptimizeOptions::progress is told after every step: the step (numbered through the whole run, as the
// history's records are), its phase and its number within that phase's run, the energy, and the phase's
// convergence measure with the threshold that ends it (baselines: CGAL's largest moves, below the convergence
// ratio; HOT: the relative decrease per iteration over the window, below the tolerance; infinity while the
// window fills).
struct Progress {
  Phase phase = Phase::odt;
  int iteration = 0;
  int phase_iteration = 0;
  double energy = 0;
  const char* measure_name = "";
  double measure = 0, threshold = 0;
};

const char* to_string(Variables variables);
const char* to_string(Method method);
const char* to_string(Phase phase);
const char* to_string(StopReason reason);
Method parse_method(const std::string& name);  // "cvt" | "odt" | "hot"; throws hot::Error otherwise

// The initialisation that works best before HOT, measured (docs/design.md, "Optimiser pipeline"): CVT in 2D
// (disk, 500 vertices: *2 density x N 0.350 vs 0.361 after ODT), ODT in 3D (ball, 3K vertices: 286 vs 452
// outcentred tetrahedra, in 60% of the time).
inline Method default_init(int dim) { return dim == 2 ? Method::cvt : Method::odt; }

struct OptimizeOptions {
  Method method = Method::hot;
  std::optional<Method> init;  // for hot: the baseline run first (cvt or odt); empty: default_init(dim)
  // Iteration counts. A negative value means "to convergence" (with a safety cap that the bundled domains
  // never reach: kSafetyCap). For the baselines (and the initialisation of hot), convergence is CGAL Mesh_3's
  // criterion: the mean of the largest 1/500 of the vertex moves, relative to the local size, is below
  // convergence_ratio; moves below freeze_ratio of the local size are not made (the vertex is frozen).
  int init_iterations = -1;
  int iterations = -1;  // outer iterations (one position step + one weight step each for "hot")
  Variables variables = Variables::both;
  StarMix mix;  // energy: sum_k mix.star_weight[k] * (*k-HOT22) / |M| (all zero: select_stars's *d)
  // Graded meshes: the energies weighted by rho = h^-(d+2) (EnergyOptions::sizing; hot_density divides by
  // M_rho) and the Lloyd / ODT targets under the same density. Null or uniform: the plain energies. Not owned.
  const SizingField* sizing = nullptr;
  bool lbfgs = true;  // false: plain gradient descent (with the same Wolfe line search)
  int memory = 7;     // L-BFGS memory (the paper's M = 7)
  // HOT phase: converged when the energy decreased by less than relative_tolerance per iteration, on
  // average over the last `window` iterations, or when the gradient norm falls below gradient_tolerance.
  double relative_tolerance = 1e-5;
  int window = 3;
  double gradient_tolerance = 1e-10;
  double convergence_ratio = 0.02;  // baselines (CGAL's odt_convergence_ratio)
  double freeze_ratio = 0.01;       // baselines (CGAL's odt_freeze_ratio)
  // Baselines to convergence: a 2-cycle (every vertex back within 1e-9 of its spacing where it was two
  // iterations before) ends them on the mesh the stall would end on; false: they alternate until the stall.
  bool end_at_cycles = true;
  // Feature curves' vertices and corners keep protecting weights through the HOT phase (stages::protecting_weights:
  // CGAL Mesh_3's protecting balls), so that the chains of mesh edges along the curves cannot break, at a
  // cost in outcentred simplices (docs/design.md, "Sharp features"). Every vertex stays in its own power cell
  // either way (no vertex is ever hidden).
  bool protect_features = false;
  // Refinement (method hot, sampled domains; stages::refinement_points): after the HOT phase a vertex goes
  // in at the middle of every missing feature chain edge and of every edge longer than refine_ratio times the
  // target size (target_size, or with a sizing field target_size times its h: the factor that scales the field
  // to the vertex count; lattice_edge gives the uniform target, sample_domain's scale output the graded one),
  // and the HOT phase runs again; at most refine_rounds rounds; only when the HOT phase runs to convergence
  // (iterations < 0). The vertex count grows by the vertices inserted (result.refined_vertices). A round
  // after which the mesh is worse (more hidden vertices or missing chain edges, an edge longer than both the
  // longest before, give or take 0.1%, and refine_ratio) is undone and ends the refinement (result.refine_rejected).
  // Off by default (the vertices given are the vertices wanted); hot optimize turns it on when it samples the
  // domain itself. Measured in docs/design.md "Sharp features".
  bool refine = false;
  double target_size = 0;
  double refine_ratio = 1.9;
  int refine_rounds = 3;
  // Sliver exudation (method hot, 3D; exude_slivers in include/hot/cgal/triangulation.hpp): after the HOT phase
  // and the refinement, the tetrahedra with a dihedral angle below sliver_degrees are exuded by weights where
  // that raises the smallest angle around them without more outcentred tetrahedra, or below half the bound with
  // at most 4 more where the angles end above it (result.exude). 0: off.
  double sliver_degrees = 0;
  bool fix_boundary = false;  // never move vertices that start on the boundary (for "weights" mode this is moot)
  // Renumber the vertices in spatial (Hilbert) order first (result.original_index maps back): every
  // per-simplex loop then reads nearby memory (measured: half the cost of a per-tet loop).
  bool spatial_sort = true;
  const std::atomic<bool>* stop = nullptr;  // set asynchronously (Ctrl-C): stop after the current step
  // Called after every step (Progress); returning false stops the run (as an interrupt: the best mesh so far is
  // returned).
  std::function<bool(const Progress& progress)> progress;
};

inline constexpr int kSafetyCap = 2000;
inline constexpr int kStallIterations = 50;

struct IterationRecord {
  int iteration = 0;
  Phase phase = Phase::positions;
  double energy = 0;  // HOT density after the step (for cvt/odt: the same HOT energy, for comparison)
  double gradient_norm = 0;
  double step = 0;
  bool accepted = true;
  int simplices = 0;
  int hidden = 0;
  int degenerate = 0;  // degenerate simplices dropped from the restricted triangulation (normally 0)
  int reprojected = 0;
  int moved = 0;          // baselines: vertices moved (not frozen); hot: vertices whose position changed
  double move_ratio = 0;  // baselines: the convergence measure (mean of the largest relative moves)
  int rebuilds = 0;       // CGAL rebuilds of the regular triangulation during this step
  int kept = 0;           // connectivity updates certified without a rebuild during this step
  int evaluations = 0;    // energy (+ gradient) evaluations during this step
};

// The time a stage took: wall and CPU seconds (CPU: every thread of the process, std::clock).
struct StageTime {
  std::string stage;
  double wall = 0, cpu = 0;
};

struct OptimizeResult {
  Mesh mesh;          // final restricted regular triangulation (all points; hidden ones unreferenced)
  Mesh initial_mesh;  // the restricted regular triangulation of the start, in the same numbering
  // original_index[i] = the index, in the positions given to optimize_mesh, of vertex i of mesh and
  // initial_mesh (vertices are renumbered in spatial order when options.spatial_sort); -1 for the vertices
  // the refinement inserted (after all the others, and not in initial_mesh).
  std::vector<int> original_index;
  std::vector<int> neighbors;
  std::vector<IterationRecord> history;
  double initial_energy = 0, final_energy = 0;
  StopReason stop = StopReason::converged;
  std::string stop_detail;  // e.g. "relative decrease", "gradient", "no descent direction", "moves below 0.02"
  int rebuilds = 0, kept = 0, evaluations = 0;  // totals over the run
  int rebuilds_by_flips = 0;                    // of the rebuilds, those done by flips (the rest by CGAL)
  int refined_vertices = 0;  // vertices inserted by the refinement (the last ones of mesh; original_index -1)
  int refine_rounds = 0;     // refinement rounds that inserted vertices and were kept
  int refine_rejected = 0;   // a round that made the mesh worse (hidden vertices, missing chain edges, a longer
                             // longest edge) and was undone: 0 or 1 (the refinement stops there)
  int exact_fallbacks = 0;   // times an exact rebuild left a vertex in no simplex that a kept (locally regular)
                             // restriction before it had, and the run went back to its last exact state
  ExudeResult exude;         // the sliver exudation (OptimizeOptions::sliver_degrees; zeros when off)
  // The run's stages and their times: "start" (the triangulation of the given vertices), the baseline or
  // initialisation ("cvt" / "odt"), "hot" (the HOT phase), "refinement" (its rounds, their HOT phases included).
  std::vector<StageTime> stages;
};

// The stop reason for people and reports: "converged (relative decrease)", "stalled (...)", "iteration limit",
// "interrupted" (the detail where it says which criterion held).
std::string describe_stop(const OptimizeResult& result);

// Memory a run with `vertices` vertices needs, from peak RSS measured by /usr/bin/time on `hot optimize`
// (ball 20,000 vertices: 91 MB; disk 50,000: 76 MB): ~5 KB per vertex in 3D, ~2 KB in 2D, rounded up.
double estimated_optimize_bytes(int dim, double vertices);
// Throws hot::Error with the estimate when it exceeds the machine's physical memory (so that a
// `--vertices 1e9` is refused in a moment instead of running until the kernel kills it).
void check_memory_for_vertices(int dim, double vertices, const std::string& option = "--vertices");

// The regular triangulation of the points restricted to the domain, with its neighbour array (-1 across
// the restricted boundary) and the vertices whose power cell is unbounded (on the convex hull). `full` is
// the whole regular triangulation (the convex hull's) that the restriction was taken from; `kept[t]` is the
// index in `mesh` of full simplex t, or -1.
struct RestrictedTriangulation {
  Mesh mesh;
  std::vector<int> neighbors;
  std::vector<int> hidden;
  std::vector<char> on_hull;
  std::vector<int> full_simplices, full_neighbors, kept;
  // Per simplex of the full triangulation: its centroid in the domain and not flat (the restriction and the caps
  // against the boundary).
  std::vector<char> inside;
  // What the restriction found, kept for the next update at the positions that did not change (the answers
  // depend on the positions alone; -1: not asked): per vertex whether it is on the boundary, per simplex of the
  // full triangulation its verdict (in the domain, kept, degenerate: restricted_triangulation.cpp).
  std::vector<signed char> on_boundary, verdicts;
  // Simplices of the restriction dropped because they are degenerate (predicates.hpp's test; not flat caps of
  // the boundary, which are never part of the domain's mesh). Their vertices may become unreferenced.
  int degenerate = 0;
  // Whether the restriction is exactly that of the regular triangulation of mesh's vertices (CGAL's, or kept
  // under the certificate). False after update_restricted_triangulation kept only the restricted simplices as
  // locally regular (a non-convex domain): full_simplices outside the restriction are then stale.
  bool exact = true;
};
RestrictedTriangulation restricted_regular_triangulation(const Domain& domain, std::span<const double> positions,
                                                         std::span<const double> weights);

// The restriction's test of one simplex (restricted_regular_triangulation applies it to every simplex of the full
// triangulation): whether the simplex of these vertices (indices into positions) is part of the domain's mesh —
// its centroid in the domain, not flat or a cap against the boundary, not degenerate. The vertices' boundary
// statuses are kept between calls (positions must not change).
class SimplexJudge {
 public:
  SimplexJudge(const Domain& domain, std::span<const double> positions);
  bool kept(const int* vertices);

 private:
  const Domain& domain_;
  std::span<const double> positions_;
  std::vector<signed char> on_boundary_;
  double bound2_ = 0;  // the boundary test's coincidence_bound2
};

// The same triangulation after the vertices moved / the weights changed: when the connectivity of the full
// triangulation is certified to be still the regular triangulation (include/hot/regularity.hpp) it is kept
// and only the restriction is re-taken; otherwise CGAL rebuilds it. On a non-convex domain the full
// triangulation is almost never certified (flat simplices of coplanar boundary points outside the domain
// flip at any move), so there the restricted simplices alone are kept while they are locally regular
// (check_locally_regular), those that stopped being part of the domain's mesh dropped, and rt.exact is false:
// the caller rebuilds (restricted_regular_triangulation) before it hands the mesh out.
struct ConnectivityUpdate {
  bool rebuilt = false;  // rebuilt, by CGAL or by flips (else: kept, or nothing to do for unchanged points)
  bool flipped = false;  // rebuilt by flips from the connectivity before (regular_triangulation_by_flips)
  bool changed = false;  // the restricted simplices or their neighbours differ from before
};
// keep_locally = false: no local keep on a non-convex domain (certified, or rebuilt).
ConnectivityUpdate update_restricted_triangulation(const Domain& domain, RestrictedTriangulation& rt,
                                                   std::span<const double> positions, std::span<const double> weights,
                                                   bool keep_locally = true);

// Weights only, on a FIXED mesh (positions and connectivity kept exactly): minimises the star
// combination's HOT_{2,2} energy (plain sums) over the weights with LBFGSpp's L-BFGS (memory 7, strong Wolfe
// line search). The gauge (a constant added to every weight changes nothing) is fixed by keeping the mean.
struct FixedWeightsResult {
  std::vector<double> weights;
  double energy_before = 0, energy_after = 0;
  int iterations = 0;
  double gradient_norm = 0;
  bool stopped = false;  // the progress callback asked to stop: `weights` are the best seen so far
};
// Called after every energy evaluation with their count and the energy; returning false stops the solver,
// which then returns the best weights evaluated so far (for progress bars and Ctrl-C).
using WeightProgress = std::function<bool(int evaluations, double energy)>;
FixedWeightsResult optimize_weights_fixed(const Mesh& mesh, const StarMix& mix, int max_iterations = 500,
                                          double gradient_tolerance = 1e-10, const WeightProgress& progress = {});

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
FixedWeightsResult optimize_weights_keep_regular(const Mesh& mesh, const StarMix& mix, int max_iterations = 500,
                                                 const WeightProgress& progress = {});

// Runs options.method from the given vertices (dim(domain) coordinates each) and weights (empty: zero).
OptimizeResult optimize_mesh(const Domain& domain, std::vector<double> positions, std::vector<double> weights,
                             const OptimizeOptions& options);

}  // namespace hot
