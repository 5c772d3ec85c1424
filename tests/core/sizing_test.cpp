// Sizing fields (include/hot/core/sizing.hpp) and the density-weighted energies (EnergyOptions::sizing):
//   * the expression parser: values, exact gradients against central differences, errors with columns;
//   * the background mesh (arrays): a linear field reproduced, the nearest vertex outside, its checks (the files:
//     tests/io/sizing_files_test.cpp);
//   * the weighted energies: gradients in positions and weights against central differences (2D, 3D, every
//     star, ghost facets, HOT_{2,2} and HOT_{1,1}, hot_density), against an independent quadrature of
//     int rho |x - c|^2 over the signed flag pieces (second-order convergence of the midpoint rule), a
//     uniform field = the plain energy times h^-(d+2) bitwise, the packed kernel = the one-simplex function.
// The meshes are built here (jittered grids, Kuhn-subdivided cubes), the reference integrals by a collapsed
// Gauss-Legendre rule: nothing of hot's energy code is reused for the references.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "test_support.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/hot11.hpp"
#include "hot/core/sizing.hpp"

namespace {

namespace fs = std::filesystem;

double size_at(const hot::SizingField& f, double x, double y, double z = 0) {
  const double p[3] = {x, y, z};
  return f.size(p);
}

using hot_test::error_of;

// ---- the expression parser ----------------------------------------------------------------------------

TEST(SizingExpression, EvaluatesArithmeticFunctionsAndConstants) {
  struct Case {
    const char* text;
    double x, y, expected;
  };
  const Case cases[] = {
      {"0.05", 0, 0, 0.05},
      {"1 + 2*3", 0, 0, 7},
      {"(1 + 2)*3", 0, 0, 9},
      {"2^3^2", 0, 0, 512},   // right associative
      {"10 - x^2", 3, 0, 1},  // ^ binds tighter than unary minus: -x^2 = -(x^2)
      {"2 + -x", -1, 0, 3},
      {"x^-1", 4, 0, 0.25},
      {"8/2/2", 0, 0, 2},
      {"1e-2 + 2.5E+1 + .5", 0, 0, 25.51},
      {"pi", 0, 0, M_PI},
      {"e", 0, 0, M_E},
      {"sqrt(x^2 + y^2)", 3, 4, 5},
      {"hypot(x, y)", 3, 4, 5},
      {"exp(log(3))", 0, 0, 3},
      {"ln(e^2)", 0, 0, 2},
      {"log2(8) + log10(100)", 0, 0, 5},
      {"min(x, y) + 2*max(x, y)", 1, 2, 5},
      {"pow(x, y)", 2, 3, 8},
      {"2 + sin(x) + cos(y) + tan(x)", 0.3, 0.4, 2 + std::sin(0.3) + std::cos(0.4) + std::tan(0.3)},
      {"2 + atan2(y, x)", -1, 1, 2 + std::atan2(1, -1)},
      {"2 + tanh(x) + abs(y) + cbrt(8)", 0.5, -3, 2 + std::tanh(0.5) + 3 + 2},
      {"asin(0.5) + acos(0.5) + atan(1) + sinh(1) + cosh(1)", 0, 0,
       std::asin(0.5) + std::acos(0.5) + std::atan(1.0) + std::sinh(1.0) + std::cosh(1.0)},
      {"  0.02 + 0.08 * sqrt( x^2 + y^2 )  ", 0.6, 0.8, 0.1},
  };
  for (const Case& c : cases) {
    const auto f = hot::make_analytic_sizing(c.text, 2);
    EXPECT_NEAR(size_at(*f, c.x, c.y), c.expected, 1e-13 * std::abs(c.expected)) << c.text;
  }
  EXPECT_TRUE(hot::make_analytic_sizing("0.05", 2)->is_uniform());
  EXPECT_TRUE(hot::make_analytic_sizing("2*0.05 + pi", 2)->is_uniform());
  EXPECT_FALSE(hot::make_analytic_sizing("0.05 + 0*x", 2)->is_uniform());
  EXPECT_EQ(hot::make_analytic_sizing("0.02 + 0.1*x", 2)->description(), "0.02 + 0.1*x");
  const auto f3 = hot::make_analytic_sizing("1 + x + 2*y + 3*z", 3);
  EXPECT_DOUBLE_EQ(size_at(*f3, 1, 1, 1), 7);
}

TEST(SizingExpression, GradientsAreExactAgainstCentralDifferences) {
  const char* expressions2[] = {
      "0.02 + 0.08*sqrt(x^2 + y^2)",
      "1 + 0.5*sin(3*x)*cos(2*y) + x^2*y",
      "exp(-x*y) + log(2 + x) + log2(3 + y) + log10(4 + x*y)",
      "pow(1 + x^2, 0.7) + (1 + y^2)^x",  // a variable exponent
      "2 + tanh(x - y) + atan(x*y) + atan2(y + 2, x + 3) + hypot(x, 1 + y)",
      "3 + min(x, y) + max(x*x, y) + abs(x - 0.1) + cbrt(2 + x)",
      "1/(1 + x^2 + y^2) + 4/(2 + x) - y/(3 + y)",
      "2 + asin(x/3) + acos(y/3) + sinh(x/2) + cosh(y/2) + tan(x/4)",
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  double worst = 0;
  for (const char* text : expressions2) {
    const auto f = hot::make_analytic_sizing(text, 2);
    for (int trial = 0; trial < 20; ++trial) {
      double p[2] = {u(rng), u(rng)}, g[2];
      f->size_and_gradient(p, g);
      for (int c = 0; c < 2; ++c) {
        const double eps = 1e-6;
        double q[2] = {p[0], p[1]};
        q[c] += eps;
        const double hp = f->size(q);
        q[c] -= 2 * eps;
        const double hm = f->size(q);
        const double fd = (hp - hm) / (2 * eps);
        const double err = std::abs(fd - g[c]) / std::max(1.0, std::abs(g[c]));
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-8) << text << " d/d"
                             << "xy"[c] << " at (" << p[0] << ", " << p[1] << "): " << g[c] << " vs " << fd;
      }
    }
  }
  const auto f3 = hot::make_analytic_sizing("0.1 + x^2 + sin(y*z) + exp(z)/(2 + y)", 3);
  for (int trial = 0; trial < 20; ++trial) {
    double p[3] = {u(rng), u(rng), u(rng)}, g[3];
    f3->size_and_gradient(p, g);
    for (int c = 0; c < 3; ++c) {
      double q[3] = {p[0], p[1], p[2]};
      q[c] += 1e-6;
      const double hp = f3->size(q);
      q[c] -= 2e-6;
      const double fd = (hp - f3->size(q)) / 2e-6;
      worst = std::max(worst, std::abs(fd - g[c]) / std::max(1.0, std::abs(g[c])));
      EXPECT_NEAR(g[c], fd, 1e-8 * std::max(1.0, std::abs(g[c])));
    }
  }
  std::printf("sizing expressions: worst gradient vs central difference (h = 1e-6): %.2e\n", worst);
  // exactly the analytic value, not an approximation
  const auto f = hot::make_analytic_sizing("1 + x^3*y", 2);
  double p[2] = {0.5, 3}, g[2];
  f->size_and_gradient(p, g);
  EXPECT_EQ(g[0], 3 * 0.25 * 3);
  EXPECT_EQ(g[1], 0.125);
  // a flat direction through a singular derivative: sqrt at the origin has a zero, finite gradient
  const auto cone = hot::make_analytic_sizing("0.02 + 0.08*sqrt(x^2 + y^2)", 2);
  double o[2] = {0, 0};
  EXPECT_DOUBLE_EQ(cone->size_and_gradient(o, g), 0.02);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], 0.0);
}

TEST(SizingExpression, SyntaxErrorsNameTheColumnAndWhatWasExpected) {
  struct Case {
    const char* text;
    const char* expected;  // a part of the message
  };
  const Case cases[] = {
      {"0.1 + ", "column 7: expected a number, a name or '(', got the end of the expression"},
      {"0.1 + (x", "column 9: expected ')' to close the '(' at column 7"},
      {"foo(x)", "column 1: unknown function 'foo'"},
      {"0.1*q", "column 5: unknown name 'q'"},
      {"0.1 + z", "column 7: unknown name 'z': a 2D size is an expression of x and y only"},
      {"min(x)", "column 1: function 'min' takes 2 arguments, got 1"},
      {"sqrt(x, y)", "function 'sqrt' takes 1 argument, got 2"},
      {"x y", "column 3: unexpected 'y' after a complete expression"},
      {"2e", "column 2: unexpected 'e'"},
      {"0.1 * ) ", "column 7: expected a number, a name or '(', got ')'"},
      {"sqrt x", "column 1: function 'sqrt' needs its argument in parentheses"},
      {"max(x; y)", "column 6: expected ',' or ')' in the arguments of 'max'"},
      {"1 + #", "column 5: expected a number, a name or '(', got '#'"},
      {"", "empty"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of([&] { hot::make_analytic_sizing(c.text, 2); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << "'" << c.text << "': " << message;
    if (*c.text) {
      EXPECT_NE(message.find(std::string("'") + c.text + "'"), std::string::npos) << message;
    }
  }
  EXPECT_NO_THROW(hot::make_analytic_sizing("0.1 + z", 3));
  EXPECT_NE(error_of([] {
              hot::make_analytic_sizing(std::string(500, '(') + "1" + std::string(500, ')'), 2);
            }).find("nested too deeply"),
            std::string::npos);
  EXPECT_NE(error_of([] { hot::make_analytic_sizing("-0.05", 2); }).find("positive"), std::string::npos);
  EXPECT_NE(error_of([] { hot::make_analytic_sizing("0", 2); }).find("positive"), std::string::npos);
  EXPECT_NE(error_of([] { hot::make_analytic_sizing("0.1", 4); }).find("dimension 4"), std::string::npos);
}

TEST(SizingExpression, NonPositiveOrNonFiniteValuesThrowNamingThePoint) {
  const auto f = hot::make_analytic_sizing("x - 0.5", 2);
  EXPECT_DOUBLE_EQ(size_at(*f, 1, 0), 0.5);
  const std::string message = error_of([&] { size_at(*f, 0.25, -1); });
  EXPECT_NE(message.find("at (0.25, -1)"), std::string::npos) << message;
  EXPECT_NE(message.find("positive and finite"), std::string::npos) << message;
  EXPECT_NE(error_of([&] { size_at(*hot::make_analytic_sizing("1/x", 2), 0, 0); }).find("at (0, 0)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { size_at(*hot::make_analytic_sizing("log(x)", 2), -1, 0); }).find("at (-1, 0)"),
            std::string::npos);
  // a constant expression is checked when it is made
  EXPECT_NE(error_of([] { hot::make_analytic_sizing("1 - 2", 2); }).find("positive"), std::string::npos);
  // the energy density: h^-(d+2) and its gradient
  const auto g = hot::make_analytic_sizing("0.5 + x", 3);
  const double p[3] = {0.5, 0, 0};
  double grad[3];
  EXPECT_DOUBLE_EQ(hot::energy_density(*g, p, grad), 1.0);
  EXPECT_DOUBLE_EQ(grad[0], -5.0);
  EXPECT_EQ(grad[1], 0.0);
}

// ---- background meshes (arrays; the files: tests/io/sizing_files_test.cpp) -----------------------------

// A 2 x 2 grid of [0,1]^2 in triangles, sizes 1 + x + 2y at its vertices.
hot::Mesh background_grid() {
  hot::Mesh mesh;
  mesh.dim = mesh.ambient_dim = 2;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) mesh.positions.insert(mesh.positions.end(), {i / 2.0, j / 2.0});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int v = i + 3 * j;
      mesh.simplices.insert(mesh.simplices.end(), {v, v + 1, v + 4, v, v + 4, v + 3});
    }
  return mesh;
}

TEST(BackgroundSizing, InterpolatesTheSizesAtTheVerticesAndChecksThem) {
  const hot::Mesh mesh = background_grid();
  std::vector<double> sizes;
  for (size_t v = 0; v < 9; ++v) sizes.push_back(1 + mesh.positions[2 * v] + 2 * mesh.positions[2 * v + 1]);
  const auto f = hot::make_background_sizing(mesh, sizes, 2, "grid");
  EXPECT_EQ(f->description(), "background mesh grid (9 vertices)");
  double g[2];
  const double p[2] = {0.3, 0.7};
  EXPECT_NEAR(f->size_and_gradient(p, g), 1 + 0.3 + 1.4, 1e-14);
  EXPECT_NEAR(g[0], 1, 1e-14);
  EXPECT_NEAR(g[1], 2, 1e-14);
  const double far[2] = {5, 0.5};  // nearest vertex (1, 0.5)
  EXPECT_DOUBLE_EQ(f->size(far), 3);
  EXPECT_NE(error_of([&] {
              hot::make_background_sizing(mesh, {1, 2}, 2, "grid");
            }).find("2 sizes for 9 vertices"),
            std::string::npos);
  sizes[4] = 0;
  EXPECT_NE(error_of([&] { hot::make_background_sizing(mesh, sizes, 2, "grid"); }).find("the size of vertex 5"),
            std::string::npos);
  EXPECT_NE(error_of([&] { hot::make_background_sizing(mesh, sizes, 3, "grid"); }).find("3D domain"),
            std::string::npos);
  hot::Mesh flat = mesh;
  flat.simplices = {0, 1, 2};  // collinear
  sizes[4] = 1;
  EXPECT_NE(error_of([&] { hot::make_background_sizing(flat, sizes, 2, "grid"); }).find("degenerate"),
            std::string::npos);
}

// ---- meshes for the energies ----------------------------------------------------------------------------

// A grid of [0,1]^d (2D: each square in two triangles, 3D: each cube in 6 Kuhn tetrahedra), mapped by the
// affine map x -> A x (shape), interior vertices jittered by `jitter` spacings, random weights of amplitude
// `weight` spacings^2.
hot::Mesh grid_mesh(int dim, int n, double jitter, double weight, unsigned seed) {
  hot::Mesh mesh;
  mesh.dim = mesh.ambient_dim = dim;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int m = n + 1;
  const double hs = 1.0 / n;
  const double A[3][3] = {{1, 0.15, 0.05}, {-0.1, 0.9, 0.1}, {0.05, 0.12, 1.05}};
  for (int k = 0; k < (dim == 3 ? m : 1); ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        double p[3] = {i * hs, j * hs, k * hs};
        const bool interior = i > 0 && i < n && j > 0 && j < n && (dim == 2 || (k > 0 && k < n));
        if (interior)
          for (int c = 0; c < dim; ++c) p[c] += jitter * hs * u(rng);
        for (int r = 0; r < dim; ++r) {
          double y = 0;
          for (int c = 0; c < dim; ++c) y += A[r][c] * p[c];
          mesh.positions.push_back(y);
        }
      }
  const int nv = mesh.num_vertices();
  for (int v = 0; v < nv; ++v) mesh.weights.push_back(weight * hs * hs * u(rng));
  auto id = [&](int i, int j, int k) { return i + m * (j + m * k); };
  if (dim == 2) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        for (int v : {id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0)}) mesh.simplices.push_back(v);
        for (int v : {id(i, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0)}) mesh.simplices.push_back(v);
      }
  } else {
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          for (const auto& pm : perms) {
            int c[3] = {i, j, k};
            int tet[4];
            tet[0] = id(c[0], c[1], c[2]);
            for (int s = 0; s < 3; ++s) ++c[pm[s]], tet[s + 1] = id(c[0], c[1], c[2]);
            for (int v : tet) mesh.simplices.push_back(v);
          }
  }
  hot::orient_positively(mesh);
  return mesh;
}

std::vector<unsigned char> ghost_masks(const hot::Mesh& mesh) {
  return hot::boundary_facet_masks(mesh.dim, hot::build_complex(mesh).neighbors);
}

// Every partial of f's gradient against a central difference; returns the worst error relative to the
// largest partial.
double check_gradients(hot::Mesh mesh, const std::function<hot::EnergyResult(const hot::Mesh&, bool)>& f, double step,
                       const std::string& what, double tolerance) {
  const hot::EnergyResult r = f(mesh, true);
  double scale = 0;
  for (double g : r.grad_positions) scale = std::max(scale, std::abs(g));
  for (double g : r.grad_weights) scale = std::max(scale, std::abs(g));
  double worst = 0;
  auto probe = [&](double& x, double analytic, const std::string& name) {
    const double x0 = x;
    x = x0 + step;
    const double ep = f(mesh, false).energy;
    x = x0 - step;
    const double em = f(mesh, false).energy;
    x = x0;
    const double fd = (ep - em) / (2 * step);
    const double err = std::abs(fd - analytic) / scale;
    worst = std::max(worst, err);
    EXPECT_LT(err, tolerance) << what << " " << name << ": analytic " << analytic << " fd " << fd;
  };
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    probe(mesh.positions[i], r.grad_positions[i], "x" + std::to_string(i));
  for (size_t i = 0; i < mesh.weights.size(); ++i) probe(mesh.weights[i], r.grad_weights[i], "w" + std::to_string(i));
  return worst;
}

// ---- the weighted energies: gradients ---------------------------------------------------------------------

TEST(DensityWeightedEnergy, GradientsMatchCentralDifferencesForEveryStarWithGhostFacets) {
  for (int dim : {2, 3}) {
    const hot::Mesh mesh = grid_mesh(dim, dim == 2 ? 4 : 2, 0.2, 0.05, 7 + dim);
    const auto ghost = ghost_masks(mesh);
    const auto field =
        hot::make_analytic_sizing(dim == 2 ? "0.3 + 0.5*x + 0.2*y^2" : "0.3 + 0.5*x + 0.2*y^2 + 0.3*z*x", dim);
    for (hot::HotEnergy energy : {hot::HotEnergy::hot22, hot::HotEnergy::hot11}) {
      for (int k = 0; k <= dim; ++k) {
        for (bool density : {false, true}) {
          const hot::StarMix mix = hot::StarMix::single(k, energy);
          auto f = [&](const hot::Mesh& m, bool grad) {
            hot::EnergyOptions o;
            o.grad_positions = o.grad_weights = grad;
            o.ghost_facets = ghost;
            o.sizing = field.get();
            return density ? hot::hot_density(m, mix, o) : hot::hot_energy(m, mix, o);
          };
          const std::string what = std::to_string(dim) + "D *" + std::to_string(k) + " " + hot::to_string(energy) +
                                   (density ? " density" : " energy");
          const double worst = check_gradients(mesh, f, 1e-6 / (dim == 2 ? 4 : 2), what, 2e-6);
          std::printf("%-22s weighted: worst |fd - analytic| / max|grad| = %.2e\n", what.c_str(), worst);
        }
      }
    }
  }
}

// The weighted energy changes with the field (a test that can fail): rho_T is really applied per simplex.
TEST(DensityWeightedEnergy, DependsOnTheFieldAndEqualsTheSumOfWeightedSimplexEnergies) {
  for (int dim : {2, 3}) {
    const hot::Mesh mesh = grid_mesh(dim, dim == 2 ? 6 : 3, 0.2, 0.05, 3);
    const auto field = hot::make_analytic_sizing("0.3 + 0.5*x + 0.2*y^2", dim);
    for (int k = 0; k <= dim; ++k) {
      hot::EnergyOptions o;
      o.sizing = field.get();
      const hot::EnergyResult r = hot::hot22_energy(mesh, hot::StarMix::single(k), o);
      // the one-simplex function times rho(barycentre), summed (the packed kernel's layout in 3D included)
      const auto coef = hot::hot22_coefficients(dim, k);
      const int s = dim + 1;
      double e = 0, abs_e = 0;
      std::vector<double> gx(mesh.positions.size(), 0.0), gw(mesh.weights.size(), 0.0);
      for (int t = 0; t < mesh.num_simplices(); ++t) {
        double p[12], w[4], g[12], h[4], b[3] = {0, 0, 0}, grho[3];
        for (int a = 0; a < s; ++a) {
          for (int c = 0; c < dim; ++c) p[a * dim + c] = mesh.point(mesh.simplex(t)[a])[c], b[c] += p[a * dim + c] / s;
          w[a] = mesh.weights[size_t(mesh.simplex(t)[a])];
        }
        const double et = hot::hot22_simplex_energy(dim, dim, p, w, coef, g, h);
        const double rho = hot::energy_density(*field, b, grho);
        e += rho * et, abs_e += std::abs(rho * et);
        for (int a = 0; a < s; ++a) {
          for (int c = 0; c < dim; ++c)
            gx[size_t(mesh.simplex(t)[a] * dim + c)] += rho * g[a * dim + c] + et * grho[c] / s;
          gw[size_t(mesh.simplex(t)[a])] += rho * h[a];
        }
      }
      EXPECT_NEAR(r.energy, e, 1e-13 * abs_e) << dim << "D *" << k;
      double scale = 0;
      for (double g : gx) scale = std::max(scale, std::abs(g));
      for (size_t i = 0; i < gx.size(); ++i) EXPECT_NEAR(r.grad_positions[i], gx[i], 1e-12 * scale) << i;
      for (size_t i = 0; i < gw.size(); ++i) EXPECT_NEAR(r.grad_weights[i], gw[i], 1e-12 * scale) << i;
      const double plain = hot::hot22_energy(mesh, hot::StarMix::single(k)).energy;
      EXPECT_GT(std::abs(r.energy / plain - 1), 0.5) << "the density made no difference";
    }
  }
}

// (c) A uniform field h: exactly h^-(d+2) times the plain energy and gradients (h = 0.5: the factor is a
// power of two, so exactly means bitwise), and hot_density unchanged.
TEST(DensityWeightedEnergy, UniformFieldGivesThePlainEnergyTimesHToTheMinusDPlusTwo) {
  for (int dim : {2, 3}) {
    const hot::Mesh mesh = grid_mesh(dim, dim == 2 ? 8 : 3, 0.2, 0.05, 4);
    const auto ghost = ghost_masks(mesh);
    const double factor = dim == 2 ? 16 : 32;
    for (const std::string spec : {"0.5", "0.25 + 0.25 + 0*x"}) {
      const auto field = hot::make_analytic_sizing(spec, dim);
      for (hot::HotEnergy energy : {hot::HotEnergy::hot22, hot::HotEnergy::hot11}) {
        hot::StarMix mix;
        mix.energy = energy;
        mix.star_weight = {1, 0.5, 0.25, 2};
        if (dim == 2) mix.star_weight[3] = 0;
        hot::EnergyOptions plain_options, weighted_options;
        plain_options.ghost_facets = weighted_options.ghost_facets = ghost;
        weighted_options.sizing = field.get();
        const hot::EnergyResult plain = hot::hot_energy(mesh, mix, plain_options);
        const hot::EnergyResult weighted = hot::hot_energy(mesh, mix, weighted_options);
        const std::string what = std::to_string(dim) + "D " + spec + " " + hot::to_string(energy);
        EXPECT_EQ(weighted.energy, factor * plain.energy) << what;
        ASSERT_EQ(weighted.grad_positions.size(), plain.grad_positions.size());
        for (size_t i = 0; i < plain.grad_positions.size(); ++i)
          ASSERT_EQ(weighted.grad_positions[i], factor * plain.grad_positions[i]) << what << " x" << i;
        for (size_t i = 0; i < plain.grad_weights.size(); ++i)
          ASSERT_EQ(weighted.grad_weights[i], factor * plain.grad_weights[i]) << what << " w" << i;
        const hot::EnergyResult d_plain = hot::hot_density(mesh, mix, plain_options);
        const hot::EnergyResult d_weighted = hot::hot_density(mesh, mix, weighted_options);
        EXPECT_EQ(d_weighted.energy, d_plain.energy) << what;
        for (size_t i = 0; i < d_plain.grad_positions.size(); ++i)
          ASSERT_NEAR(d_weighted.grad_positions[i], d_plain.grad_positions[i], 1e-15 * std::abs(d_plain.energy))
              << what;
      }
    }
  }
}

// The packed tetrahedron kernel with the density weighting: every instruction set gives bitwise the same.
TEST(DensityWeightedEnergy, EveryInstructionSetGivesBitwiseTheSameWeightedResult) {
  const hot::Mesh mesh = grid_mesh(3, 5, 0.25, 0.05, 9);  // 750 tetrahedra: a partial last group
  const auto ghost = ghost_masks(mesh);
  const auto field = hot::make_analytic_sizing("0.3 + 0.5*x + 0.2*y^2 + 0.1*sin(3*z)", 3);
  hot::EnergyOptions opt;
  opt.ghost_facets = ghost;
  opt.sizing = field.get();
  hot::StarMix mix;
  mix.star_weight = {1, 0.5, 0.25, 2};
  const hot::EnergyResult reference = hot::hot22_energy(mesh, mix, opt);
  int compared = 0;
  for (const char* isa : {"baseline", "avx2", "avx512"}) {
    setenv("HOT_SIMD", isa, 1);
    hot::EnergyResult r;
    try {
      r = hot::hot22_energy(mesh, mix, opt);
    } catch (const hot::Error&) {
      continue;
    }
    ++compared;
    EXPECT_EQ(r.energy, reference.energy) << isa;
    EXPECT_EQ(r.grad_positions, reference.grad_positions) << isa;
    EXPECT_EQ(r.grad_weights, reference.grad_weights) << isa;
  }
  unsetenv("HOT_SIMD");
  EXPECT_GE(compared, 1);
  // parallel or not: bitwise the same
  opt.parallel = false;
  const hot::EnergyResult serial = hot::hot22_energy(mesh, mix, opt);
  EXPECT_EQ(serial.energy, reference.energy);
  EXPECT_EQ(serial.grad_positions, reference.grad_positions);
}

TEST(DensityWeightedEnergy, ErrorsOfTheFieldReachTheCaller) {
  const hot::Mesh mesh = grid_mesh(2, 3, 0.1, 0, 1);
  const auto wrong_dim = hot::make_analytic_sizing("0.1 + x", 3);
  hot::EnergyOptions o;
  o.sizing = wrong_dim.get();
  EXPECT_NE(error_of([&] { hot::hot22_energy(mesh, hot::StarMix::single(1), o); }).find("sizing field is 3D"),
            std::string::npos);
  const auto negative = hot::make_analytic_sizing("x - 0.5", 2);
  o.sizing = negative.get();
  EXPECT_NE(error_of([&] { hot::hot22_energy(mesh, hot::StarMix::single(1), o); }).find("positive and finite"),
            std::string::npos);
}

// ---- (b) against an independent quadrature --------------------------------------------------------------

// Gauss-Legendre nodes and weights on [0, 1].
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(size_t(n), 0), w.assign(size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = 0;
      for (int j = 0; j < n; ++j) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2 * j + 1) * z * p1 - j * p2) / (j + 1);
      }
      dp = n * (z * p0 - p1) / (z * z - 1);
      const double dz = p0 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[size_t(i)] = 0.5 * (1 - z);
    w[size_t(i)] = 1 / ((1 - z * z) * dp * dp);
  }
}

// int over the simplex v[0..d] (signed: times the sign of its orientation) of f, by the collapsed (Duffy)
// tensor Gauss-Legendre rule with q points per direction.
double simplex_integral(int d, const std::vector<Eigen::Vector3d>& v,
                        const std::function<double(const Eigen::Vector3d&)>& f, int q) {
  static std::vector<double> gx, gw;
  static int cached = 0;
  if (cached != q) gauss_legendre(q, gx, gw), cached = q;
  double sum = 0;
  if (d == 2) {
    const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[2] - v[0];
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    for (int i = 0; i < q; ++i)
      for (int j = 0; j < q; ++j) {
        const double s = gx[size_t(i)], t = gx[size_t(j)] * (1 - s);
        sum += gw[size_t(i)] * gw[size_t(j)] * (1 - s) * f(v[0] + s * e1 + t * e2);
      }
    return sum * det;
  }
  const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[2] - v[0], e3 = v[3] - v[0];
  const double det = e1.dot(e2.cross(e3));
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < q; ++j)
      for (int k = 0; k < q; ++k) {
        const double s = gx[size_t(i)], t = gx[size_t(j)] * (1 - s), r = gx[size_t(k)] * (1 - s - t);
        sum +=
            gw[size_t(i)] * gw[size_t(j)] * gw[size_t(k)] * (1 - s) * (1 - s - t) * f(v[0] + s * e1 + t * e2 + r * e3);
      }
  return sum * det;
}

// Circumcentre of points p (in their affine hull), by a least-norm solve of the equal-distance rows.
Eigen::Vector3d circumcentre(const std::vector<Eigen::Vector3d>& p) {
  const int k = int(p.size()) - 1;
  Eigen::MatrixXd A(k, 3);
  Eigen::VectorXd b(k);
  for (int a = 1; a <= k; ++a) {
    A.row(a - 1) = (p[size_t(a)] - p[0]).transpose();
    b(a - 1) = 0.5 * (p[size_t(a)] - p[0]).squaredNorm();
  }
  // c - p0 in the span of the edges: c - p0 = A^T y, A A^T y = b
  const Eigen::VectorXd y = (A * A.transpose()).ldlt().solve(b);
  return p[0] + A.transpose() * y;
}

// Reference for *0 (sum over the dual cells of int rho |x - x_i|^2) and *d (sum over T of int_T rho |x - c_T|^2)
// of an unweighted mesh, over the signed flag simplices [x_i, c_ij (, c_ijk), c_T].
double reference_energy(const hot::Mesh& mesh, int star, const std::function<double(const Eigen::Vector3d&)>& rho,
                        int q) {
  const int d = mesh.dim, s = d + 1;
  double total = 0;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    std::vector<Eigen::Vector3d> x(size_t(s), Eigen::Vector3d::Zero());
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < d; ++c) x[size_t(a)][c] = mesh.point(mesh.simplex(t)[a])[c];
    const Eigen::Vector3d cT = circumcentre(x);
    if (star == d) {
      total += simplex_integral(
          d, x, [&](const Eigen::Vector3d& y) { return rho(y) * (y - cT).squaredNorm(); }, q);
      continue;
    }
    int perm[4] = {0, 1, 2, 3};
    do {
      // the flag simplex in the order of the permutation is positively oriented exactly when it lies on
      // the same side as T (c_T inside): its signed integral times the permutation's sign
      int inversions = 0;
      for (int a = 0; a < s; ++a)
        for (int b = a + 1; b < s; ++b) inversions += perm[a] > perm[b];
      std::vector<Eigen::Vector3d> flag{x[size_t(perm[0])], 0.5 * (x[size_t(perm[0])] + x[size_t(perm[1])])};
      if (d == 3) flag.push_back(circumcentre({x[size_t(perm[0])], x[size_t(perm[1])], x[size_t(perm[2])]}));
      flag.push_back(cT);
      const Eigen::Vector3d xi = x[size_t(perm[0])];
      total += (inversions % 2 ? -1.0 : 1.0) *
               simplex_integral(
                   d, flag, [&](const Eigen::Vector3d& y) { return rho(y) * (y - xi).squaredNorm(); }, q);
    } while (std::next_permutation(perm, perm + s));
  }
  return total;
}

// A fixed coarse mesh refined by splitting every triangle into four (its children are translates and point
// reflections of the parent at half the size).
hot::Mesh red_refine(const hot::Mesh& in) {
  hot::Mesh out = in;
  out.simplices.clear();
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const int id = out.num_vertices();
    for (int c = 0; c < 2; ++c) out.positions.push_back(0.5 * (in.point(a)[c] + in.point(b)[c]));
    out.weights.push_back(0);
    mid[key] = id;
    return id;
  };
  for (int t = 0; t < in.num_simplices(); ++t) {
    const int* v = in.simplex(t);
    const int m01 = midpoint(v[0], v[1]), m12 = midpoint(v[1], v[2]), m20 = midpoint(v[2], v[0]);
    for (int x : {v[0], m01, m20, m01, v[1], m12, m20, m12, v[2], m01, m12, m20}) out.simplices.push_back(x);
  }
  return out;
}

TEST(DensityWeightedEnergy, MidpointRuleConvergesAtSecondOrderToTheIntegral) {
  const auto field2 = hot::make_analytic_sizing("0.3 + 0.5*x + 0.2*y^2", 2);
  const auto field3 = hot::make_analytic_sizing("0.3 + 0.5*x + 0.2*y^2 + 0.2*z", 3);
  for (int dim : {2, 3}) {
    const hot::SizingField& field = dim == 2 ? *field2 : *field3;
    auto rho = [&](const Eigen::Vector3d& y) { return hot::energy_density(field, y.data()); };
    for (int star : {0, dim}) {
      std::vector<double> errors;
      hot::Mesh mesh = grid_mesh(dim, 2, dim == 2 ? 0.25 : 0.0, 0, 21);
      std::string line;
      for (int level = 0; level < 3; ++level) {
        if (level > 0) mesh = dim == 2 ? red_refine(mesh) : grid_mesh(3, 2 << level, 0, 0, 21);
        std::fill(mesh.weights.begin(), mesh.weights.end(), 0.0);
        hot::EnergyOptions o;
        o.grad_positions = o.grad_weights = false;
        const double plain = hot::hot22_energy(mesh, hot::StarMix::single(star), o).energy;
        o.sizing = &field;
        const double weighted = hot::hot22_energy(mesh, hot::StarMix::single(star), o).energy;
        // the reference itself, with rho = 1, is the plain energy
        if (level == 0) {
          EXPECT_NEAR(reference_energy(
                          mesh, star, [](const Eigen::Vector3d&) { return 1.0; }, 4),
                      plain, 1e-12 * plain);
        }
        const double exact = reference_energy(mesh, star, rho, dim == 2 ? 10 : 6);
        errors.push_back(std::abs(weighted - exact) / exact);
        char buf[96];
        std::snprintf(buf, sizeof buf, "  %d simplices: %.3e", mesh.num_simplices(), errors.back());
        line += buf;
      }
      const double rate1 = std::log2(errors[0] / errors[1]), rate2 = std::log2(errors[1] / errors[2]);
      std::printf("%dD *%d midpoint rule, relative error:%s; rates %.2f %.2f\n", dim, star, line.c_str(), rate1, rate2);
      EXPECT_NEAR(rate2, 2.0, 0.25) << dim << "D *" << star;
      EXPECT_NEAR(rate1, 2.0, 0.4) << dim << "D *" << star;
      EXPECT_LT(errors[2], 0.03);  // rho varies by 100x over the unit square: coarse meshes are far off
    }
  }
  // For the record (docs/design.md): irregular meshes, jittered grids with fresh jitter at every level (no
  // point-reflection pairs): the rate is printed, not asserted.
  for (int star : {0, 2}) {
    std::string line;
    std::vector<double> errors;
    for (int n : {4, 8, 16, 32}) {
      const hot::Mesh mesh = grid_mesh(2, n, 0.3, 0, 100 + unsigned(n));
      hot::EnergyOptions o;
      o.grad_positions = o.grad_weights = false;
      o.sizing = field2.get();
      const double weighted = hot::hot22_energy(mesh, hot::StarMix::single(star), o).energy;
      const double exact = reference_energy(
          mesh, star, [&](const Eigen::Vector3d& y) { return hot::energy_density(*field2, y.data()); }, 10);
      errors.push_back(std::abs(weighted - exact) / exact);
      char buf[96];
      std::snprintf(buf, sizeof buf, "  %d: %.3e", mesh.num_simplices(), errors.back());
      line += buf;
    }
    std::printf("2D *%d jittered grids (irregular), relative error:%s; rates", star, line.c_str());
    for (size_t i = 1; i < errors.size(); ++i) std::printf(" %.2f", std::log2(errors[i - 1] / errors[i]));
    std::printf("\n");
  }
}

// The thin features' field (make_point_size_field) against the cone bound it spreads, computed here directly:
// h(x) = min(h_max, min_i (s_i + g |x - p_i|)). The grid's propagation along edges and diagonals may only
// overestimate the Euclidean cones (by at most ~8% of the distance for 26 neighbours) and the trilinear cells
// blur it by a cell's slope; it never goes below the bound by more than that, and its gradient is the cell's.
TEST(PointSizeField, FollowsTheGradedConesOfItsPointsAndCapsAtHMax) {
  const double lo[3] = {0, 0, 0}, hi[3] = {10, 6, 4};
  const std::vector<double> points = {2, 3, 2, 7.5, 1, 3.2, 9, 5, 0.5};
  const std::vector<double> sizes = {0.1, 0.4, 0.25};
  const double h_max = 1.5, g = 0.3, cell = 0.1;
  const auto field = hot::make_point_size_field(3, lo, hi, points, sizes, h_max, g, cell);
  // stretch: the grid paths' length over the straight one (26 neighbours: at most 1.128), slack: the way from
  // a point to its cell's nodes
  auto bound = [&](const double* x, double stretch, double slack) {
    double b = h_max;
    for (size_t i = 0; i < sizes.size(); ++i) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) d2 += (x[c] - points[3 * i + size_t(c)]) * (x[c] - points[3 * i + size_t(c)]);
      b = std::min(b, sizes[i] + g * (stretch * std::sqrt(d2) + slack));
    }
    return b;
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double blur = g * cell * std::sqrt(3.0);
  int graded = 0;
  for (int k = 0; k < 4000; ++k) {
    const double x[3] = {hi[0] * u(rng), hi[1] * u(rng), hi[2] * u(rng)};
    const double h = field->size(x), b = bound(x, 1, 0);
    EXPECT_GE(h, b - blur) << x[0] << " " << x[1] << " " << x[2];
    EXPECT_LE(h, bound(x, 1.13, 2 * std::sqrt(3.0) * cell) + blur) << x[0] << " " << x[1] << " " << x[2];
    EXPECT_LE(h, h_max + 1e-12);
    graded += b < h_max;
  }
  EXPECT_GT(graded, 400);                    // the cones cover a good part of the box
  for (size_t i = 0; i < sizes.size(); ++i)  // at a point: its size, within a cell's slope
    EXPECT_NEAR(field->size(&points[3 * i]), sizes[i], blur) << i;
  // the gradient: central differences inside a cell, and no steeper than the gradation (plus rounding)
  const double x[3] = {3.03, 3.04, 2.05}, e = 1e-6;
  double grad[3];
  field->size_and_gradient(x, grad);
  double norm = 0;
  for (int c = 0; c < 3; ++c) {
    double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
    xp[c] += e, xm[c] -= e;
    EXPECT_NEAR(grad[c], (field->size(xp) - field->size(xm)) / (2 * e), 1e-6) << c;
    norm += grad[c] * grad[c];
  }
  EXPECT_LE(std::sqrt(norm), g * std::sqrt(3.0) + 1e-9);
  EXPECT_GT(std::sqrt(norm), 0.5 * g);  // on the first point's cone, 1.4 away from it
}

}  // namespace
