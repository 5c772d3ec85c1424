#pragma once
// Weights on a given mesh: the one front door to every weight solver (Section 5, "Improving Dual
// Structure"). Vertices and connectivity are kept exactly; only the weights change.
#include <string>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/stard_weights.hpp"
#include "hot/optimize/optimize.hpp"

namespace hot {

enum class WeightMethod {
  automatic,  // exact for the *d-HOT_{2,2} energy alone (its energy is quadratic in the weights), else lbfgs
  exact,      // *d-HOT_{2,2} only: one sparse solve (stard_weights_global)
  local,      // *d-HOT_{2,2} only: half-step iterations (stard_weights_local)
  lbfgs,      // any star combination, HOT_{2,2} or HOT_{1,1} (optimize_weights_fixed)
};
const char* to_string(WeightMethod method);
WeightMethod parse_weight_method(const std::string& name);  // "auto" | "exact" | "local" | "lbfgs"

struct WeightOptions {
  StarMix mix;  // empty (all star weights 0): *d of the mesh's dimension
  WeightMethod method = WeightMethod::automatic;
  SparseSolver solver = SparseSolver::conjugate_gradient;  // exact
  int iterations = 500;                                    // lbfgs, local
  // Keep every interior signed dual edge >= 0 where it is >= 0 on input (optimize_weights_keep_regular).
  // Forced on when a star below *d is optimised: on a fixed connectivity, with signed dual cells, their
  // energies are unbounded below.
  bool keep_regular = false;
  // lbfgs and keep_regular: called after every energy evaluation, local after every sweep; false stops with the
  // best weights so far (exact: one solve, not called).
  WeightProgress progress;
};

struct WeightResult {
  std::vector<double> weights;
  double energy_before = 0, energy_after = 0;  // of the energy optimised
  int iterations = 0;
  std::string method;                // what ran: "exact", "local", "lbfgs", "lbfgs+keep-regular"
  bool keep_regular_forced = false;  // keep_regular was switched on because a star below *d is optimised
  bool stopped = false;              // options.progress asked to stop: the best weights so far
};

// Throws hot::Error for a method that cannot minimise the energy asked (exact/local with stars below *d
// or with HOT_{1,1}) and for a star the mesh does not have.
// Isolated vertices (used by no simplex) keep their weight: the solvers see the used vertices only.
WeightResult improve_weights(const Mesh& mesh, const WeightOptions& options);

// The checks of a mesh whose dual is to be improved (file names the input in the errors): manifold, at least one
// simplex, not inverted. A mesh whose simplices are ALL negatively oriented is consistently oriented the other way: it
// is reoriented in place. Throws hot::InputError otherwise.
void check_mesh_for_weights(Mesh& mesh, const std::string& file);

}  // namespace hot
