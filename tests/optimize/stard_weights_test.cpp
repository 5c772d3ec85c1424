// *d-HOT22-optimal weights: the global sparse solve is a stationary point of the flag energy, no random
// perturbation lowers it, and the local half-step iteration and L-BFGS reach the same weights.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/energy.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stard_weights.hpp"
#include "hot/cgal/triangulation.hpp"

namespace {

hot::Mesh delaunay_mesh(const std::string& domain_name, int n, std::uint64_t seed) {
  const auto domain = hot::make_domain(domain_name);
  const std::vector<double> x = hot::sample_domain(*domain, n, seed);
  return hot::regular_triangulation(domain->dim(), x, {}).mesh;
}

double stard_energy(const hot::Mesh& mesh, std::vector<double>* grad = nullptr) {
  hot::EnergyOptions o;
  o.grad_positions = false;
  o.grad_weights = grad != nullptr;
  auto r = hot::hot22_energy(mesh, hot::StarMix::single(mesh.dim), o);
  if (grad) *grad = r.grad_weights;
  return r.energy;
}

double max_abs_difference_up_to_constant(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / a.size(), mb += b[i] / b.size();
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs((a[i] - ma) - (b[i] - mb)));
  return m;
}

class StarDWeights : public ::testing::TestWithParam<std::string> {};

TEST_P(StarDWeights, GlobalSolveIsAStationaryPointAndNoPerturbationLowersIt) {
  hot::Mesh mesh = delaunay_mesh(GetParam(), GetParam() == "disk" ? 300 : 400, 7);
  const hot::StarDResult res = hot::stard_weights_global(mesh);
  EXPECT_LT(res.energy_after, res.energy_before);
  mesh.weights = res.weights;
  std::vector<double> g;
  const double e = stard_energy(mesh, &g);
  EXPECT_NEAR(e, res.energy_after, 1e-12 * e);
  // gradient ~ 0 relative to the gradient at zero weights
  hot::Mesh zero = mesh;
  std::fill(zero.weights.begin(), zero.weights.end(), 0.0);
  std::vector<double> g0;
  stard_energy(zero, &g0);
  double gn = 0, g0n = 0;
  for (size_t i = 0; i < g.size(); ++i) gn += g[i] * g[i], g0n += g0[i] * g0[i];
  EXPECT_LT(std::sqrt(gn), 1e-8 * std::sqrt(g0n));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 1);
  double h2 = 0;
  for (double w : res.weights) h2 = std::max(h2, std::abs(w));
  for (int trial = 0; trial < 20; ++trial) {
    hot::Mesh p = mesh;
    for (double& w : p.weights) w += 1e-3 * h2 * noise(rng);
    EXPECT_GT(stard_energy(p), e);
  }
}

TEST_P(StarDWeights, CholmodEigenLdltAndConjugateGradientAgree) {
  const hot::Mesh mesh = delaunay_mesh(GetParam(), 200, 11);
  const auto a = hot::stard_weights_global(mesh, hot::SparseSolver::cholmod);
  const auto b = hot::stard_weights_global(mesh, hot::SparseSolver::eigen_ldlt);
  const auto c = hot::stard_weights_global(mesh, hot::SparseSolver::conjugate_gradient);
  double scale = 0;
  for (double w : a.weights) scale = std::max(scale, std::abs(w));
  EXPECT_LT(max_abs_difference_up_to_constant(a.weights, b.weights), 1e-9 * scale);
  EXPECT_LT(max_abs_difference_up_to_constant(a.weights, c.weights), 1e-9 * scale);
}

TEST_P(StarDWeights, LocalHalfStepAndLbfgsReachTheGlobalSolution) {
  const hot::Mesh mesh = delaunay_mesh(GetParam(), 150, 5);
  const auto global = hot::stard_weights_global(mesh);
  const auto local = hot::stard_weights_local(mesh, 20000, 1e-15);
  const auto lbfgs = hot::optimize_weights_fixed(mesh, hot::StarMix::single(mesh.dim), 2000, 1e-12);
  double scale = 0;
  for (double w : global.weights) scale = std::max(scale, std::abs(w));
  EXPECT_LT(max_abs_difference_up_to_constant(global.weights, local.weights), 1e-5 * scale);
  EXPECT_LT(max_abs_difference_up_to_constant(global.weights, lbfgs.weights), 1e-5 * scale);
  EXPECT_NEAR(local.energy_after, global.energy_after, 1e-9 * global.energy_after);
  EXPECT_NEAR(lbfgs.energy_after, global.energy_after, 1e-9 * global.energy_after);
}

INSTANTIATE_TEST_SUITE_P(Domains, StarDWeights, ::testing::Values("disk", "ball"));

}  // namespace
