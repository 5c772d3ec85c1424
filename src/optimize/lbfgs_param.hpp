#pragma once
// Internal: the LBFGSpp settings of hot's fixed-mesh weight solvers (memory 7 as in the paper, strong Wolfe
// line search of Nocedal and Wright, stop on the gradient norm or a relative energy change below `delta`).
#include <LBFGSpp/Param.h>

#include <vector>

namespace hot::detail {

// Thrown out of a solver's objective when the progress callback asks to stop (caught by the solver).
struct StopRequested {};

// The best (lowest-energy) point an objective has evaluated, and how many evaluations it made.
struct BestPoint {
  std::vector<double> weights;
  double energy;
  int evaluations = 0;
  BestPoint(const std::vector<double>& w, double e) : weights(w), energy(e) {}
  template <class V>
  void reset(const V& w, double e) {
    weights.assign(w.data(), w.data() + w.size());
    energy = e;
  }
  void offer(const std::vector<double>& w, double e) {
    if (e < energy) weights = w, energy = e;
  }
};

inline LBFGSpp::LBFGSParam<double> weight_lbfgs_param(int max_iterations, double gradient_tolerance, double delta) {
  LBFGSpp::LBFGSParam<double> param;
  param.m = 7;
  param.epsilon = gradient_tolerance;
  param.epsilon_rel = 0;
  param.past = 1;
  param.delta = delta;
  param.max_iterations = max_iterations;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  param.max_linesearch = 40;
  return param;
}

}  // namespace hot::detail
