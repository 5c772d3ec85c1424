#pragma once
// Internal helpers of the 2D experiments (laplace, condition, stars): the test domains, mesh generation with
// the library's optimiser (CVT / ODT baselines, HOT from a baseline mesh), the exact harmonic extension on
// the unit disk, the Laplace error, condition-number variants (plumbing: common.hpp).
#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "hot/core/dec.hpp"
#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "experiments/experiments.hpp"
#include "hot/core/mesh.hpp"
#include "hot/optimize/optimize.hpp"

namespace hot::experiments {

// ---- domains and meshes -----------------------------------------------------------------------------

// The non-convex test domain of the condition and stars experiments: make_domain("lshape"), the L-shape
// [0,1]^2 minus (1/2,1]^2 (area 3/4, one reflex corner at (1/2,1/2)).
std::unique_ptr<Domain> l_shape_domain();

struct MeshRun {
  Mesh mesh;  // restricted regular triangulation, positively oriented
  std::vector<int> neighbors;
  double seconds = 0;  // this optimisation only
  int iterations = 0;  // outer iterations done (one position and one weight step each for HOT wx)
  std::string stop_reason;
};

// CVT (Lloyd) or ODT iterations from the given points (zero weights).
MeshRun baseline_mesh(const Domain& domain, const std::vector<double>& points, const std::string& method,
                      int iterations, const Options& options);

// HOT from a given mesh's vertices and weights (no baseline iterations first): `variables` of the star
// mix's energy (HOT22 or HOT11 as mix.energy says), at most `iterations` outer iterations. Throws what
// optimize_mesh throws.
MeshRun hot_mesh(const Domain& domain, const Mesh& start, const StarMix& mix, Variables variables, int iterations,
                 const Options& options);

// Primal-dual quality figures of a planar mesh.
struct DualQuality {
  double min_dual_edge = 0;  // smallest signed dual length over interior edges (from mesh_stats)
  double mean_edge = 0;      // mean primal edge length (for a scale-free min dual edge)
  int negative_dual_edges = 0;
  int outcentered = 0;  // triangles whose weighted circumcentre is outside
  int hidden = 0;       // vertices referenced by no triangle
};
DualQuality dual_quality(const Mesh& mesh);

// ---- Laplace on the unit disk -----------------------------------------------------------------------

// The Dirichlet data of Fig. 7: f(u, v) = (u^2 + v^2) sin(u) cos(v).
double fig7_boundary_data(double u, double v);

// The harmonic function on the unit disk with boundary values g(cos t, sin t): the Poisson integral, as
// u(z) = Re sum_{n>=0} c_n z^n with the Fourier coefficients c_0 = mean g, c_n = 2 * mean(g e^{-int}) from
// the trapezoidal rule on `samples` equispaced boundary points (spectrally accurate for smooth g; for the
// entire data of Fig. 7 the coefficients drop below 1e-17 before n = 30). Evaluated by Horner's rule
// (|z| <= 1: no cancellation beyond the series' own).
class HarmonicDisk {
 public:
  explicit HarmonicDisk(const std::function<double(double, double)>& g, int samples = 256);
  double operator()(double x, double y) const;
  const std::vector<std::complex<double>>& coefficients() const { return c_; }

 private:
  std::vector<std::complex<double>> c_;
};

// Error of the DEC solution of the Dirichlet Laplace problem (weighted cotan Laplacian d0^T *1 d0 of the
// mesh's weighted dual, boundary vertices fixed to g) against the exact harmonic extension, at the mesh's
// referenced vertices:
//   l2       = sqrt( sum_i m_i (phi_i - u(x_i))^2 ),  m_i = sum_{T ∋ i} |T| / 3   (lumped P1 mass: the same
//              for every dual, so methods are compared in one norm)
//   l2_star0 = the same with m_i = |*0_i| (the weighted dual cell areas)
//   linf     = max_i |phi_i - u(x_i)|
struct LaplaceError {
  double l2 = 0, l2_star0 = 0, linf = 0;
  int unknowns = 0;
  int negative_star1 = 0;  // edges with a negative weighted cotan weight
  bool spd = false;
  double residual = 0;
};
LaplaceError laplace_disk_error(const Mesh& mesh, const std::function<double(double, double)>& g,
                                const HarmonicDisk& exact);

// ---- condition numbers ------------------------------------------------------------------------------

// Condition numbers of the Dirichlet Laplacians of a planar mesh, in several readings of "the Laplacian":
//   primal            L_II = (d0^T *1 d0) on the interior vertices (boundary vertices eliminated)
//   primal_mass       the same, mass-scaled: the generalised problem L_II x = lambda *0 x, i.e.
//                     kappa(*0^{-1/2} L_II *0^{-1/2})  (*0: weighted dual cell areas)
//   dual_ghost        S = d1 (*1)^{-1} d1^T over all triangles with the DEC ghost dual vertices of the
//                     boundary edges as Dirichlet nodes (dual_dirichlet_system)
//   dual_ghost_mass   kappa(|T|^{-1/2} S |T|^{-1/2})
//   dual_interior     S over the interior dual edges only, with the dual vertices of the triangles touching
//                     the boundary (an edge on it) as the Dirichlet nodes: unknowns = the other triangles
//   dual_interior_mass the same, mass-scaled by |T|
// NaN when the matrix is not available (a zero dual length, a non-positive mass).
struct ConditionVariants {
  double primal = 0, primal_mass = 0, dual_ghost = 0, dual_ghost_mass = 0, dual_interior = 0, dual_interior_mass = 0;
  bool primal_indefinite = false, dual_indefinite = false;
};
ConditionVariants laplacian_conditions(const Mesh& mesh);

}  // namespace hot::experiments
