// Issue 14: every computation is scale invariant. The same weighted regular triangulation scaled by
// 1e-6 ... 1e9 (positions x lam, weights x lam^2) has the same counts (outcentred, negative dual edges,
// far circumcentres, hidden vertices), HOT_{2,2} energies scaled by lam^(d+2) and HOT_{1,1} by lam^(d+1),
// in 2D and 3D, every star. Before the fix the 3D HOT_{1,1} quadrature ran for minutes at 1e6.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "hot/core/stats.hpp"
#include "test_meshes.hpp"

namespace {

hot::Mesh random_regular(int dim, int n, double weight_scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x(size_t(n) * size_t(dim)), w(static_cast<size_t>(n));
  for (double& v : x) v = u(rng);
  for (double& v : w) v = weight_scale * u(rng);
  return hot_test::regular(dim, x, w).mesh;  // gift wrapping (checked: tests/test_meshes.hpp)
}

TEST(ScaleInvariance, CountsAndEnergiesFromOneMillionthToOneBillion) {
  for (int dim : {2, 3}) {
    // weights up to ~ the squared spacing: a good share of the simplices outcentred, some vertices hidden
    const int n = dim == 2 ? 200 : 60;
    const hot::Mesh m = random_regular(dim, n, dim == 2 ? 4e-3 : 2e-2, 7u + unsigned(dim));
    hot::StatsOptions o;
    o.hot11 = true;
    const hot::MeshStats ref = hot::mesh_stats(m, o);
    ASSERT_GT(ref.outcentered, 0);
    // Powers of two scale every floating-point operation exactly: the results must scale bit for bit (any
    // absolute tolerance or constant would show). Decimal scales round the input (1 ulp), which the
    // outcentred simplices amplify: there the energies agree to 1e-8.
    for (double lam : {0x1p-20, 0x1p-10, 0x1p10, 0x1p20, 0x1p30, 1e-6, 1e-3, 1e3, 1e6, 1e9}) {
      const bool exact = std::ilogb(lam) == std::log2(lam);
      const double tol = exact ? 0.0 : 1e-8;
      SCOPED_TRACE("dim " + std::to_string(dim) + " scale " + std::to_string(lam));
      hot::Mesh s = m;
      for (double& v : s.positions) v *= lam;
      for (double& v : s.weights) v *= lam * lam;
      const hot::MeshStats st = hot::mesh_stats(s, o);
      EXPECT_EQ(st.outcentered, ref.outcentered);
      EXPECT_EQ(st.negative_dual_edges, ref.negative_dual_edges);
      EXPECT_EQ(st.far_circumcenters, ref.far_circumcenters);
      EXPECT_EQ(st.hidden_vertices, ref.hidden_vertices);
      EXPECT_NEAR(st.volume, std::pow(lam, dim) * ref.volume, std::max(tol, 1e-15) * std::pow(lam, dim) * ref.volume);
      EXPECT_NEAR(st.min_dual_edge, lam * ref.min_dual_edge, std::max(tol, 1e-15) * lam * std::abs(ref.min_dual_edge));
      for (int k = 0; k <= dim; ++k) {
        const double e22 = std::pow(lam, dim + 2) * ref.hot22[size_t(k)];
        const double e11 = std::pow(lam, dim + 1) * ref.hot11[size_t(k)];
        EXPECT_NEAR(st.hot22[size_t(k)], e22, tol * std::abs(e22)) << "HOT22 star " << k;
        EXPECT_NEAR(st.hot11[size_t(k)], e11, tol * std::abs(e11)) << "HOT11 star " << k;
      }
    }
  }
}

}  // namespace
