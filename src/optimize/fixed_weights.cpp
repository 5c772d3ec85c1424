// Weight-only HOT optimisation of a fixed mesh with LBFGSpp's L-BFGS solver.
#include <LBFGSpp/Param.h>
// (keep order: LBFGSpp's headers are not self-contained)
#include <LBFGS.h>

#include <cmath>
#include <numeric>

#include "hot/core/error.hpp"
#include "hot/optimize/optimize.hpp"
#include "lbfgs_param.hpp"

namespace hot {

FixedWeightsResult optimize_weights_fixed(const Mesh& mesh, const StarMix& mix, int max_iterations,
                                          double gradient_tolerance, const WeightProgress& progress) {
  const int n = mesh.num_vertices();
  Mesh work = mesh;
  if (work.weights.empty()) work.weights.assign(size_t(n), 0.0);
  EnergyOptions eo;
  eo.grad_positions = false;
  eo.grad_weights = true;
  // Scale: energies are ~ h^(d+2) |M|; normalise by the initial energy so tolerances are relative.
  const double e0 = hot_energy(work, mix, eo).energy;
  const double scale = std::abs(e0) > 0 ? 1.0 / std::abs(e0) : 1.0;
  detail::BestPoint best(work.weights, e0);
  auto f = [&](const Eigen::VectorXd& w, Eigen::VectorXd& grad) -> double {
    std::copy(w.data(), w.data() + n, work.weights.begin());
    const EnergyResult r = hot_energy(work, mix, eo);
    grad = scale * Eigen::Map<const Eigen::VectorXd>(r.grad_weights.data(), n);
    best.offer(work.weights, r.energy);
    if (progress && !progress(++best.evaluations, r.energy)) throw detail::StopRequested{};
    return scale * r.energy;
  };
  const LBFGSpp::LBFGSParam<double> param = detail::weight_lbfgs_param(max_iterations, gradient_tolerance, 1e-15);
  LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchNocedalWright> solver(param);
  Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(work.weights.data(), n);
  const double mean0 = w.mean();
  double fx = 0;
  FixedWeightsResult res;
  try {
    res.iterations = solver.minimize(f, w, fx);
  } catch (const detail::StopRequested&) {
    res.stopped = true;
    w = Eigen::Map<const Eigen::VectorXd>(best.weights.data(), n);
  } catch (const std::exception&) {  // LBFGSpp throws when the line search cannot improve at double precision
    // the line search cannot improve further at double precision: keep the last accepted point
    res.iterations = max_iterations;
    w = Eigen::Map<const Eigen::VectorXd>(work.weights.data(), n);
  }
  w.array() += mean0 - w.mean();
  res.weights.assign(w.data(), w.data() + n);
  work.weights = res.weights;
  EnergyResult r = hot_energy(work, mix, eo);
  res.energy_before = e0;
  res.energy_after = r.energy;
  res.gradient_norm = Eigen::Map<const Eigen::VectorXd>(r.grad_weights.data(), n).norm();
  return res;
}

}  // namespace hot
