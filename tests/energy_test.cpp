// HOT_{2,2} energies: analytic gradients against central finite differences, for every star, in 2D, 3D
// and on triangle surfaces in R^3.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hot/energy.hpp"
#include "hot/geometry.hpp"

namespace {

using hot::hot22_coefficients;
using hot::hot22_simplex_energy;

// Random simplex with random (possibly large) weights so that circumcentres fall outside.
void random_simplex(std::mt19937_64& rng, int dim, int amb, double* p, double* w, double weight_scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    for (int i = 0; i < (dim + 1) * amb; ++i) p[i] = u(rng);
    for (int a = 0; a <= dim; ++a) w[a] = weight_scale * u(rng);
    double c[3];
    if (hot::simplex_volume(amb, dim, p) > 0.05 && hot::weighted_circumcenter(amb, dim, p, w, c)) return;
  }
}

struct Case {
  int dim, amb;
};

class SimplexGradient : public ::testing::TestWithParam<Case> {};

TEST_P(SimplexGradient, MatchesCentralFiniteDifferencesForEveryStar) {
  const auto [dim, amb] = GetParam();
  std::mt19937_64 rng(1234 + dim * 10 + amb);
  const int np = (dim + 1) * amb, nw = dim + 1;
  for (int trial = 0; trial < 40; ++trial) {
    double p[12], w[4];
    random_simplex(rng, dim, amb, p, w, trial % 2 ? 0.5 : 0.0);
    for (int k = 0; k <= dim; ++k) {
      const auto coef = hot22_coefficients(dim, k);
      double gp[12], gw[4];
      const double e = hot22_simplex_energy(dim, amb, p, w, coef, gp, gw);
      ASSERT_TRUE(std::isfinite(e));
      const double hstep = 1e-5;
      for (int i = 0; i < np + nw; ++i) {
        double* x = i < np ? &p[i] : &w[i - np];
        const double save = *x;
        *x = save + hstep;
        const double ep = hot22_simplex_energy(dim, amb, p, w, coef, nullptr, nullptr);
        *x = save - hstep;
        const double em = hot22_simplex_energy(dim, amb, p, w, coef, nullptr, nullptr);
        *x = save;
        const double fd = (ep - em) / (2 * hstep);
        const double an = i < np ? gp[i] : gw[i - np];
        const double scale = std::max(1.0, std::abs(e));
        EXPECT_NEAR(an, fd, 1e-6 * scale) << "dim " << dim << " amb " << amb << " star " << k << " var " << i
                                          << " trial " << trial;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllDimensions, SimplexGradient,
                         ::testing::Values(Case{2, 2}, Case{3, 3}, Case{2, 3}),
                         [](const auto& info) {
                           return "d" + std::to_string(info.param.dim) + "_R" + std::to_string(info.param.amb);
                         });

}  // namespace
