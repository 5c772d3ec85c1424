#pragma once
// *d-HOT_{2,2}-optimal weights of a mesh with fixed positions and connectivity (Section 4.3, Appendix A).
//
// By the parallel-axis theorem  int_T |x - c_T|^2 = int_T |x - b_T|^2 + |T| |c_T(w) - b_T|^2,  and c_T is
// affine in the weights (Eq. 7), so the *d energy is a quadratic in w: its minimiser is the least-squares
// fit of weighted circumcentres to barycentres, one sparse symmetric positive semi-definite solve (a
// Poisson problem; the constant weight is its null space, fixed here by keeping the mean weight).
#include <functional>
#include <string>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

struct StarDSystem;

enum class SparseSolver { cholmod, eigen_ldlt, conjugate_gradient };

struct StarDResult {
  std::vector<double> weights;
  double energy_before = 0, energy_after = 0;  // *d-HOT22 (plain sums)
  int iterations = 0;                          // local method: sweeps done
  bool stopped = false;                        // local method: `progress` asked to stop (the weights so far)
};

// Global solve. The mean of the returned weights equals the mean of mesh.weights (0 when empty).
// conjugate_gradient (Eigen, Jacobi-preconditioned, relative residual 1e-13, warm-started from the input
// weights) is the default: on a 240K-tet ball it takes 0.23 s where CHOLMOD's supernodal Cholesky takes
// 1.5 s (3D fill-in), for the same energy to 12 digits; cholmod and eigen_ldlt are the direct solvers.
StarDResult stard_weights_global(const Mesh& mesh, SparseSolver solver = SparseSolver::conjugate_gradient);

// Local half-step iteration: every weight moves half-way to its optimum with the others fixed,
// w_i <- (w_i + w_i*) / 2, all in parallel (Jacobi). Stops after `iterations` sweeps or when the relative
// energy decrease of a sweep falls below `tolerance`, or when progress (called after every sweep with the sweeps done
// and the energy) returns false.
StarDResult stard_weights_local(const Mesh& mesh, int iterations, double tolerance = 1e-12,
                                const std::function<bool(int sweeps, double energy)>& progress = {});

}  // namespace hot
