// HOT_{2,2} energies: analytic gradients against central finite differences, for every star, in 2D, 3D
// and on triangle surfaces in R^3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <random>

#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "test_meshes.hpp"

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
        EXPECT_NEAR(an, fd, 1e-6 * scale)
            << "dim " << dim << " amb " << amb << " star " << k << " var " << i << " trial " << trial;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllDimensions, SimplexGradient, ::testing::Values(Case{2, 2}, Case{3, 3}, Case{2, 3}),
                         [](const auto& info) {
                           return "d" + std::to_string(info.param.dim) + "_R" + std::to_string(info.param.amb);
                         });

}  // namespace

namespace {

// The regular triangulation of random weighted points (gift wrapping, checked: tests/test_meshes.hpp) and the
// neighbours of its simplices (-1 on the hull).
struct Triangulation {
  hot::Mesh mesh;
  std::vector<int> neighbors;
};

Triangulation regular_triangulation(int dim, const std::vector<double>& pos, const std::vector<double>& w) {
  hot::Mesh mesh = hot_test::regular(dim, pos, w).mesh;
  std::vector<int> neighbors = hot::build_complex(mesh).neighbors;
  return {std::move(mesh), std::move(neighbors)};
}

// The mesh-level HOT_{2,2} of a tetrahedral mesh runs kLanes tetrahedra at a time; it must give, tetrahedron
// by tetrahedron, the value of the one-simplex function: per-vertex gradients assembled from
// hot22_simplex_energy in simplex order are bitwise the mesh gradients, and the energies agree to
// rounding — with ghost facets, degenerate-free random weights, and a tetrahedron count that leaves a
// partial last group.
TEST(Hot22Lanes, MeshEnergyEqualsTheOneSimplexFunctionTetrahedronByTetrahedron) {
  std::mt19937_64 rng(77);
  std::printf("packed kernel on this machine: %s\n", hot::hot22_simd_kernel().c_str());
  std::uniform_real_distribution<double> u(0, 1);
  int partial_groups = 0;
  for (int npts : {40, 41, 42, 43, 300}) {
    std::vector<double> pos(size_t(npts) * 3), w(static_cast<size_t>(npts));
    for (double& x : pos) x = u(rng);
    for (double& x : w) x = 0.02 * (u(rng) - 0.5);
    const Triangulation rt = regular_triangulation(3, pos, w);
    const hot::Mesh& mesh = rt.mesh;
    const std::vector<unsigned char> ghost = hot::boundary_facet_masks(3, rt.neighbors);
    hot::EnergyOptions opt;
    opt.ghost_facets = ghost;
    const hot::StarMix mix = hot::StarMix::single(1);
    const auto coef = hot22_coefficients(3, 1);
    const hot::EnergyResult r = hot::hot22_energy(mesh, mix, opt);
    std::vector<double> gx(mesh.positions.size(), 0.0), gw(size_t(mesh.num_vertices()), 0.0);
    double e = 0, abs_e = 0;
    for (int t = 0; t < mesh.num_simplices(); ++t) {
      double p[12], wt[4], g[12], h[4];
      const int* v = mesh.simplex(t);
      for (int a = 0; a < 4; ++a) {
        for (int i = 0; i < 3; ++i) p[3 * a + i] = mesh.point(v[a])[i];
        wt[a] = mesh.weights[size_t(v[a])];
      }
      const double et = hot22_simplex_energy(3, 3, p, wt, coef, g, h, ghost[size_t(t)]);
      e += et;
      abs_e += std::abs(et);
      for (int a = 0; a < 4; ++a) {
        for (int i = 0; i < 3; ++i) gx[size_t(v[a]) * 3 + size_t(i)] += g[3 * a + i];
        gw[size_t(v[a])] += h[a];
      }
    }
    partial_groups += mesh.num_simplices() % 4 > 0;
    EXPECT_NEAR(r.energy, e, 1e-14 * abs_e);
    ASSERT_EQ(r.grad_positions.size(), gx.size());
    for (size_t i = 0; i < gx.size(); ++i) ASSERT_EQ(r.grad_positions[i], gx[i]) << "position partial " << i;
    for (size_t i = 0; i < gw.size(); ++i) ASSERT_EQ(r.grad_weights[i], gw[i]) << "weight partial " << i;
  }
  EXPECT_GE(partial_groups, 2) << "too few meshes whose tetrahedra leave a partial last group";
}

// Every instruction set this machine runs gives bitwise the same energy and gradients (HOT_SIMD chooses).
TEST(Hot22Lanes, EveryInstructionSetGivesBitwiseTheSameResult) {
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> pos(3 * 2000), w(static_cast<size_t>(2000));
  for (double& x : pos) x = u(rng);
  for (double& x : w) x = 0.004 * (u(rng) - 0.5);
  const Triangulation rt = regular_triangulation(3, pos, w);
  const std::vector<unsigned char> ghost = hot::boundary_facet_masks(3, rt.neighbors);
  hot::EnergyOptions opt;
  opt.ghost_facets = ghost;
  hot::StarMix mix;
  mix.star_weight = {1, 0.5, 0.25, 2};
  const std::string best = hot::hot22_simd_kernel();
  const hot::EnergyResult reference = hot::hot22_energy(rt.mesh, mix, opt);
  int compared = 0;
  for (const char* isa : {"baseline", "avx2", "avx512"}) {
    setenv("HOT_SIMD", isa, 1);
    hot::EnergyResult r;
    try {
      r = hot::hot22_energy(rt.mesh, mix, opt);
    } catch (const hot::Error&) {  // not built here, or not on this CPU
      continue;
    }
    ++compared;
    EXPECT_EQ(r.energy, reference.energy) << isa;
    EXPECT_EQ(r.grad_positions, reference.grad_positions) << isa;
    EXPECT_EQ(r.grad_weights, reference.grad_weights) << isa;
  }
  unsetenv("HOT_SIMD");
  EXPECT_GE(compared, 1);
  setenv("HOT_SIMD", "no-such-isa", 1);
  EXPECT_THROW(hot::hot22_energy(rt.mesh, mix, opt), hot::Error);
  unsetenv("HOT_SIMD");
  EXPECT_EQ(hot::hot22_simd_kernel(), best);
}

}  // namespace
