// HOT_{1,1} energies of *0 and *d: the canonical W1 costs against nested Gauss-Legendre quadrature (and the
// printed 3D formula of Appendix B), per-simplex energies against quasi-Monte Carlo integrals over the
// simplex / its power cells, analytic gradients against central finite differences (2D, 3D, surfaces), and
// the Cauchy-Schwarz bound HOT_{1,1}^2 <= |M| HOT_{2,2} on meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/dec.hpp"
#include "hot/core/hot11.hpp"
#include "test_meshes.hpp"

namespace {

using hot::hot11_simplex_energy;

using GaussLegendre = hot::LineQuadrature;  // hot/core/dec.hpp: n-point rule on [0, 1]

// int_0^H f(t) dt by composite Gauss-Legendre on panels graded geometrically from 0 with first width s
// (s = distance of the integrand's complex singularities from the real axis, so every panel is resolved).
template <class F>
double graded(double H, double s, F f) {
  static const GaussLegendre& g = hot::gauss_legendre(20);
  double sum = 0, lo = 0, width = std::min(s, H);
  while (lo < H) {
    const double hi = std::min(H, lo + width);
    for (size_t i = 0; i < g.x.size(); ++i) sum += (hi - lo) * g.w[i] * f(lo + (hi - lo) * g.x[i]);
    lo = hi;
    width = std::max(width, lo);  // panels [0,s], [s,2s], [2s,4s], ...
  }
  return sum;
}

// The defining integrals, nested (graded) Gauss-Legendre in the original coordinates.
double quad_triangle(double a, double b) {
  static const GaussLegendre& g = hot::gauss_legendre(40);
  double s = 0;
  for (size_t i = 0; i < g.x.size(); ++i) {
    const double x = a * g.x[i];
    s += a * g.w[i] * graded(b * x / a, x, [&](double y) { return std::sqrt(x * x + y * y); });
  }
  return s;
}
double quad_tet(double a, double b, double c) {
  static const GaussLegendre& g = hot::gauss_legendre(40);
  double s = 0;
  for (size_t i = 0; i < g.x.size(); ++i) {
    const double x = a * g.x[i];
    s += a * g.w[i] * graded(b * x / a, x, [&](double y) {
           const double r = std::sqrt(x * x + y * y);
           return graded(c * y / b, r, [&](double z) { return std::sqrt(r * r + z * z); });
         });
  }
  return s;
}

// Appendix B's printed 3D formula, with its symbol 'l' supplied by the caller.
double printed_tet(double a, double b, double c, double l) {
  const double R = std::sqrt(a * a + b * b + c * c), a4 = a * a * a * a;
  return (a * b * c * R + a * b * (b * b + 3 * a * a) * std::asinh(c / std::sqrt(a * a + b * b)) +
          3 * a4 * (std::atan(b / c) - std::atan(l * R / (a * c))) +
          a4 * (std::atan(c / b) - std::atan(a * c / (l * R)))) /
         24;
}

const double kLegs[][3] = {{1, 1, 1},      {0.3, 1.7, 0.9}, {2, 0.2, 0.5},  {0.1, 0.2, 3},
                           {5, 0.01, 0.3}, {0.02, 4, 0.1},  {0.7, 0.05, 6}, {1e-3, 1, 1}};

TEST(Hot11Canonical, TriangleCostMatchesQuadrature) {
  for (const auto& l : kLegs)
    for (int s = 0; s < 2; ++s) {
      const double a = l[s], b = l[s + 1];
      EXPECT_NEAR(hot::hot11_triangle_cost(a, b), quad_triangle(a, b), 1e-11 * quad_triangle(a, b)) << a << " " << b;
    }
  EXPECT_EQ(hot::hot11_triangle_cost(0, 1), 0.0);
  EXPECT_EQ(hot::hot11_triangle_cost(1, 0), 0.0);
}

TEST(Hot11Canonical, TetCostMatchesQuadrature) {
  for (const auto& l : kLegs) {
    const double q = quad_tet(l[0], l[1], l[2]);
    EXPECT_NEAR(hot::hot11_tet_cost(l[0], l[1], l[2]), q, 1e-10 * q) << l[0] << " " << l[1] << " " << l[2];
  }
  EXPECT_EQ(hot::hot11_tet_cost(0, 1, 1), 0.0);
  EXPECT_NEAR(hot::hot11_tet_cost(1, 0, 1), 0.0, 1e-15);
  EXPECT_NEAR(hot::hot11_tet_cost(1, 1, 0), 0.0, 1e-15);
}

// The printed formula is right only when its 'l' is read as b; with l = sqrt(a^2+b^2) it is wrong.
TEST(Hot11Canonical, PrintedTetFormulaHoldsWithLEqualB) {
  double worst_hyp = 0;
  for (const auto& l : kLegs) {
    const double a = l[0], b = l[1], c = l[2], q = quad_tet(a, b, c);
    EXPECT_NEAR(printed_tet(a, b, c, b), q, 1e-9 * q);
    worst_hyp = std::max(worst_hyp, std::abs(printed_tet(a, b, c, std::sqrt(a * a + b * b)) - q) / q);
  }
  EXPECT_GT(worst_hyp, 1e-2);
  std::printf("printed 3D formula with l = sqrt(a^2+b^2): worst relative error %.3g\n", worst_hyp);
}

TEST(Hot11Canonical, GradientsMatchFiniteDifferencesAndIdentities) {
  for (const auto& l : kLegs) {
    double g[3];
    const double W = hot::hot11_tet_cost(l[0], l[1], l[2], g);
    for (int i = 0; i < 3; ++i) {
      double lp[3] = {l[0], l[1], l[2]}, lm[3] = {l[0], l[1], l[2]};
      const double hs = 1e-6 * l[i];
      lp[i] += hs;
      lm[i] -= hs;
      const double fd =
          (hot::hot11_tet_cost(lp[0], lp[1], lp[2]) - hot::hot11_tet_cost(lm[0], lm[1], lm[2])) / (2 * hs);
      EXPECT_NEAR(g[i], fd, 1e-6 * std::abs(fd) + 1e-12) << i;
    }
    const double a = l[0], b = l[1], c = l[2], R = std::sqrt(a * a + b * b + c * c);
    EXPECT_NEAR(g[2], a * b * (R * R + a * R + a * a) / (12 * (R + a)), 1e-12 * g[2]);
    EXPECT_NEAR(a * g[0] + b * g[1] + c * g[2], 4 * W, 1e-12 * W);
    double ga, gb;
    const double W2 = hot::hot11_triangle_cost(a, b, &ga, &gb);
    const double h = 1e-6;
    EXPECT_NEAR(ga, (hot::hot11_triangle_cost(a * (1 + h), b) - hot::hot11_triangle_cost(a * (1 - h), b)) / (2 * h * a),
                1e-6 * ga);
    EXPECT_NEAR(gb, (hot::hot11_triangle_cost(a, b * (1 + h)) - hot::hot11_triangle_cost(a, b * (1 - h))) / (2 * h * b),
                1e-6 * gb);
    EXPECT_NEAR(a * ga + b * gb, 3 * W2, 1e-12 * W2);
  }
  // one zero leg: the limits of the derivatives (d/da at a = 0 is the cost of the opposite face, etc.)
  double g[3];
  hot::hot11_tet_cost(0, 1, 2, g);
  const double h = 1e-7;
  EXPECT_NEAR(g[0], hot::hot11_tet_cost(h, 1, 2) / h, 1e-5);
  EXPECT_EQ(g[1], 0.0);
  EXPECT_EQ(g[2], 0.0);
}

// ---- per simplex --------------------------------------------------------------------------------------

void random_simplex(std::mt19937_64& rng, int dim, int amb, double* p, double* w, double weight_scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    for (int i = 0; i < (dim + 1) * amb; ++i) p[i] = u(rng);
    for (int a = 0; a <= dim; ++a) w[a] = weight_scale * u(rng);
    double c[3];
    if (hot::simplex_volume(amb, dim, p) > 0.05 && hot::weighted_circumcenter(amb, dim, p, w, c)) return;
  }
}

double radical_inverse(unsigned long i, unsigned base) {
  double f = 1, r = 0;
  while (i > 0) {
    f /= base;
    r += f * double(i % base);
    i /= base;
  }
  return r;
}

// Quasi-Monte Carlo integral over the simplex of f(x). 2D (any ambient): Halton points folded into the
// triangle; 3D: Halton points of the bounding box kept when inside.
template <class F>
double qmc_simplex(int dim, int amb, const double* p, long n, F f) {
  double sum = 0, x[3];
  if (dim == 2) {
    for (long i = 1; i <= n; ++i) {
      double u = radical_inverse(ulong(i), 2), v = radical_inverse(ulong(i), 3);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      for (int c = 0; c < amb; ++c) x[c] = p[c] + u * (p[amb + c] - p[c]) + v * (p[2 * amb + c] - p[c]);
      sum += f(x);
    }
    return sum * hot::simplex_volume(amb, 2, p) / double(n);
  }
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = std::min({p[c], p[3 + c], p[6 + c], p[9 + c]});
    hi[c] = std::max({p[c], p[3 + c], p[6 + c], p[9 + c]});
  }
  const double vol = hot::signed_volume(3, p);
  for (long i = 1; i <= n; ++i) {
    for (int c = 0; c < 3; ++c)
      x[c] = lo[c] + (hi[c] - lo[c]) * radical_inverse(ulong(i), c == 0 ? 2u : c == 1 ? 3u : 5u);
    bool inside = true;
    for (int a = 0; a < 4 && inside; ++a) {  // replace vertex a by x: same orientation sign
      double q[12];
      std::copy_n(p, 12, q);
      std::copy_n(x, 3, q + 3 * a);
      inside = hot::signed_volume(3, q) * vol >= 0;
    }
    if (inside) sum += f(x);
  }
  return sum * (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) / double(n);
}

double dist(int amb, const double* x, const double* y) {
  double s = 0;
  for (int c = 0; c < amb; ++c) s += (x[c] - y[c]) * (x[c] - y[c]);
  return std::sqrt(s);
}

struct Case {
  int dim, amb;
};
class Hot11Simplex : public ::testing::TestWithParam<Case> {};

// *d-HOT_{1,1}(T) = int_T |x - c_T|, with the circumcentre inside or outside T (signed pieces).
TEST_P(Hot11Simplex, StarDEqualsIntegralOverTheSimplex) {
  const auto [dim, amb] = GetParam();
  std::mt19937_64 rng(77 + dim * 10 + amb);
  int outside = 0;
  for (int trial = 0; trial < 12; ++trial) {
    double p[12], w[4], c[3], bary[4];
    random_simplex(rng, dim, amb, p, w, trial % 3 == 0 ? 0.0 : 0.6);
    ASSERT_TRUE(hot::weighted_circumcenter(amb, dim, p, w, c));
    hot::weighted_circumcenter_barycentric(amb, dim, p, w, bary);
    if (*std::min_element(bary, bary + dim + 1) < 0) ++outside;
    const double e = hot11_simplex_energy(dim, amb, p, w, dim, nullptr, nullptr);
    const double q =
        qmc_simplex(dim, amb, p, dim == 2 ? 200000 : 600000, [&](const double* x) { return dist(amb, x, c); });
    EXPECT_NEAR(e, q, 2e-3 * q) << "trial " << trial;
  }
  EXPECT_GE(outside, 3);
}

// *0-HOT_{1,1}(T) = sum_i int_{T cap cell_i} |x - x_i| when every circumcentre of the flags lies in its
// simplex (then the signed pieces are the power cells restricted to T).
TEST_P(Hot11Simplex, StarZeroEqualsPowerCellIntegralsWhenWellCentred) {
  const auto [dim, amb] = GetParam();
  std::mt19937_64 rng(99 + dim * 10 + amb);
  std::normal_distribution<double> nrm(0, 0.08);
  // regular simplex
  const double reg2[6] = {0, 0, 1, 0, 0.5, std::sqrt(3.0) / 2};
  const double reg3[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
  int tested = 0;
  for (int trial = 0; trial < 200 && tested < 6; ++trial) {
    double p[12] = {}, w[4];
    for (int a = 0; a <= dim; ++a) {
      for (int k = 0; k < dim; ++k) p[a * amb + k] = (dim == 2 ? reg2[a * 2 + k] : reg3[a * 3 + k]) + nrm(rng);
      if (amb == 3 && dim == 2) p[a * amb + 2] = 0.3 * p[a * amb] - 0.2 * p[a * amb + 1] + nrm(rng);
      w[a] = tested % 2 ? 0.05 * nrm(rng) / 0.08 : 0.0;
    }
    hot::SimplexDistances sd;
    ASSERT_TRUE(hot::simplex_distances(dim, amb, p, w, sd));
    bool positive = true;
    const int E = dim == 2 ? 3 : 6;
    for (int e = 0; e < E; ++e)
      positive = positive && sd.d_first[size_t(e)] > 0 && sd.edge_length[size_t(e)] - sd.d_first[size_t(e)] > 0;
    for (int a = 0; a < (dim == 2 ? 1 : 4); ++a)
      for (int s = 0; s < 3; ++s) positive = positive && sd.h[size_t(a)][size_t(s)] > 0;
    for (int a = 0; a < (dim == 2 ? 0 : 4); ++a) positive = positive && sd.H[size_t(a)] > 0;
    if (!positive) continue;
    ++tested;
    const double e = hot11_simplex_energy(dim, amb, p, w, 0, nullptr, nullptr);
    const double q = qmc_simplex(dim, amb, p, dim == 2 ? 200000 : 600000, [&](const double* x) {
      int best = 0;
      double bp = 1e300;
      for (int a = 0; a <= dim; ++a) {
        const double r = dist(amb, x, p + a * amb), pw = r * r - w[a];
        if (pw < bp) bp = pw, best = a;
      }
      return dist(amb, x, p + best * amb);
    });
    EXPECT_NEAR(e, q, 2e-3 * q) << "trial " << trial;
  }
  EXPECT_GE(tested, 4);
}

// With outcentred simplices the flag pieces [x_i, c_ij, c_ijk(, c_T)] are signed: *0-HOT_{1,1}(T) is the
// sum over all (d+1)! flags of orientation(piece)/orientation([x_i, x_j, x_k(, x_l)]) * int_piece |x - x_i|,
// with the circumcentres computed independently here and each piece integrated by quasi-Monte Carlo.
TEST_P(Hot11Simplex, StarZeroEqualsSignedFlagPieceIntegrals) {
  const auto [dim, amb] = GetParam();
  if (amb != dim) GTEST_SKIP() << "orientations need a full-dimensional simplex";
  std::mt19937_64 rng(555 + dim);
  int negative = 0;
  for (int trial = 0; trial < 6; ++trial) {
    double p[12], w[4];
    random_simplex(rng, dim, amb, p, w, 0.7);
    int perm[4] = {0, 1, 2, 3};
    double total = 0;
    do {
      // chain of sub-simplices x_perm[0..m] and their weighted circumcentres
      double piece[12], flag[12];
      for (int m = 0; m <= dim; ++m) {
        double sub[12], sw[4];
        for (int r = 0; r <= m; ++r) {
          std::copy_n(p + perm[r] * amb, amb, sub + r * amb);
          sw[r] = w[perm[r]];
        }
        ASSERT_TRUE(hot::weighted_circumcenter(amb, m, sub, sw, piece + m * amb));
        std::copy_n(p + perm[m] * amb, amb, flag + m * amb);
      }
      const double vp = hot::signed_volume(dim, piece), vf = hot::signed_volume(dim, flag);
      if (vp * vf < 0) ++negative;
      // uniform points of the piece: sorted coordinates of a Halton point are barycentric increments
      const long n = dim == 2 ? 20000 : 40000;
      double sum = 0;
      for (long i = 1; i <= n; ++i) {
        double u[3] = {radical_inverse(ulong(i), 2), radical_inverse(ulong(i), 3), radical_inverse(ulong(i), 5)};
        for (int r = 1; r < 3; ++r)  // insertion sort of the first dim coordinates
          for (int q = r; q > 0 && q < dim && u[q - 1] > u[q]; --q) std::swap(u[q - 1], u[q]);
        double bary[4];
        bary[0] = u[0];
        for (int r = 1; r < dim; ++r) bary[r] = u[r] - u[r - 1];
        bary[dim] = 1 - u[dim - 1];
        double x[3] = {0, 0, 0};
        for (int r = 0; r <= dim; ++r)
          for (int c = 0; c < amb; ++c) x[c] += bary[r] * piece[r * amb + c];
        sum += dist(amb, x, piece);
      }
      total += (vp * vf < 0 ? -1.0 : 1.0) * std::abs(vp) * sum / double(n);
    } while (std::next_permutation(perm, perm + dim + 1));
    const double e = hot11_simplex_energy(dim, amb, p, w, 0, nullptr, nullptr);
    EXPECT_NEAR(e, total, 2e-3 * std::abs(total) + 1e-6) << "trial " << trial;
  }
  EXPECT_GT(negative, 0);
}

TEST_P(Hot11Simplex, GradientsMatchCentralFiniteDifferences) {
  const auto [dim, amb] = GetParam();
  std::mt19937_64 rng(4321 + dim * 10 + amb);
  const int np = (dim + 1) * amb, nw = dim + 1;
  for (int trial = 0; trial < 30; ++trial) {
    double p[12], w[4];
    random_simplex(rng, dim, amb, p, w, trial % 2 ? 0.5 : 0.0);
    for (int k : {0, dim}) {
      double gp[12], gw[4];
      const double e = hot11_simplex_energy(dim, amb, p, w, k, gp, gw);
      ASSERT_TRUE(std::isfinite(e));
      const double hstep = 1e-5;
      for (int i = 0; i < np + nw; ++i) {
        double* x = i < np ? &p[i] : &w[i - np];
        const double save = *x;
        *x = save + hstep;
        const double ep = hot11_simplex_energy(dim, amb, p, w, k, nullptr, nullptr);
        *x = save - hstep;
        const double em = hot11_simplex_energy(dim, amb, p, w, k, nullptr, nullptr);
        *x = save;
        const double fd = (ep - em) / (2 * hstep);
        const double an = i < np ? gp[i] : gw[i - np];
        EXPECT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(e))) << "star " << k << " var " << i << " trial " << trial;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllDimensions, Hot11Simplex, ::testing::Values(Case{2, 2}, Case{3, 3}, Case{2, 3}),
                         [](const auto& info) {
                           return "d" + std::to_string(info.param.dim) + "_R" + std::to_string(info.param.amb);
                         });

TEST(Hot11Simplex, StarsOutsideZeroToDimThrow) {
  double p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, w[4] = {};
  EXPECT_THROW(hot11_simplex_energy(3, 3, p, w, 4, nullptr, nullptr), hot::Error);
  EXPECT_THROW(hot11_simplex_energy(2, 2, p, w, -1, nullptr, nullptr), hot::Error);
  for (int k = 0; k <= 3; ++k) EXPECT_NO_THROW(hot11_simplex_energy(3, 3, p, w, k, nullptr, nullptr));
  EXPECT_NO_THROW(hot11_simplex_energy(2, 2, p, w, 1, nullptr, nullptr));
}

// Middle stars of one simplex (every sigma on the boundary, dual cells closed at the facet circumcentres):
// analytic gradients against central finite differences, 2D, 3D and surfaces, centred and outcentred.
TEST_P(Hot11Simplex, MiddleStarGradientsMatchCentralFiniteDifferences) {
  const auto [dim, amb] = GetParam();
  std::mt19937_64 rng(8765 + dim * 10 + amb);
  const int np = (dim + 1) * amb, nw = dim + 1;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    double p[12], w[4];
    random_simplex(rng, dim, amb, p, w, trial % 2 ? 0.5 : 0.0);
    for (int k = 1; k < dim; ++k) {
      double gp[12], gw[4];
      const double e = hot11_simplex_energy(dim, amb, p, w, k, gp, gw);
      ASSERT_TRUE(std::isfinite(e));
      // 3D: the quadrature's value is smooth only to ~1e-12 (knot structure), so a wider step
      const double hstep = dim == 2 ? 1e-6 : 1e-5;
      for (int i = 0; i < np + nw; ++i) {
        double* x = i < np ? &p[i] : &w[i - np];
        const double save = *x;
        *x = save + hstep;
        const double ep = hot11_simplex_energy(dim, amb, p, w, k, nullptr, nullptr);
        *x = save - hstep;
        const double em = hot11_simplex_energy(dim, amb, p, w, k, nullptr, nullptr);
        *x = save;
        const double fd = (ep - em) / (2 * hstep);
        const double an = i < np ? gp[i] : gw[i - np];
        worst = std::max(worst, std::abs(an - fd) / std::max(1.0, std::abs(e)));
        EXPECT_NEAR(an, fd, 1e-7 * std::max(1.0, std::abs(e))) << "star " << k << " var " << i << " trial " << trial;
      }
    }
  }
  std::printf("middle-star simplex gradients vs FD (dim %d, R^%d): worst %.2g\n", dim, amb, worst);
}

// Timing of the HOT_{1,1} kernels belongs in bench/, not in a test.

// Regression (3D regular *1, vertex 13's weight, off by 4e-3 of 0.19 against FD): the dual polygon of an
// edge folds over with c_e outside it, so its signed radial density cancels exactly up to the polygon's
// nearest point, a vertex c_T where two pieces end (s0 = 0.59846). Perturbed, the density evaluated exactly
// 0 at a regula-falsi iterate next to s0 and the root was returned as the midpoint of the last bracket,
// 5e-4 past s0: [s0, root] was taken with sign -1, dropping its mass from int |g|, so the value jumped by
// ~4e-7 between neighbouring weights. The legs (from c_e: h, H per triangle piece) and their values at
// w_13 -+ 1e-5 of that mesh; the directional derivative of W1 along them must match central differences.
TEST(Hot11Radial, FoldedPolygonWithExactlyCancellingDensityHasConsistentValueAndGradient) {
  const std::vector<double> x = {0.72945570175167807, 0.72146284903842117};
  const std::vector<double> y = {
      -0.48842363242152981, 0.59142438663096475,  0.23571216344337143,  -0.72991795827647643,
      0.11997278466078577,  2.3670092260407056,   0.2357121634433719,   2.3582972503961264,
      0.11997278466078658,  -0.65178293976491808, -0.38737809130094825, 0.53772919207338599,
      -0.38737809130094836, -0.45617222264442664, -0.4884236324215292,  -0.34582833548522451};
  const std::vector<double> yp = {
      -0.48842363242152981, 0.59142438663096475,  0.23571216344337143,  -0.72991795827647643,
      0.11996628352223553,  2.3669662866139869,   0.23571216344337187,  2.3582538216133968,
      0.11996628352223619,  -0.65177670505908658, -0.38737809130094825, 0.5377201845010573,
      -0.38737809130094836, -0.45617222264442664, -0.4884236324215292,  -0.34582833548522451};
  const std::vector<double> ym = {
      -0.48842363242152981, 0.59142438663096475,  0.23571216344337143,  -0.72991795827647643,
      0.11997928579933588,  2.3670521654674244,   0.23571216344337187,  2.3583406791788559,
      0.11997928579933669,  -0.65178917447074969, -0.38737809130094786, 0.53773819964571468,
      -0.38737809130094836, -0.45617222264442664, -0.4884236324215292,  -0.34582833548522451};
  const hot::RadialMeasure X{false, x};
  std::vector<double> gy(y.size());
  const double w = hot::hot11_radial_w1(X, {true, y}, nullptr, gy.data());
  const double wp = hot::hot11_radial_w1(X, {true, yp}), wm = hot::hot11_radial_w1(X, {true, ym});
  double an = 0;
  for (size_t j = 0; j < y.size(); ++j) an += gy[j] * (yp[j] - ym[j]) / 2e-5;
  const double fd = (wp - wm) / 2e-5;
  EXPECT_NEAR(an, fd, 1e-6 * std::abs(an));  // was -1.35942 vs -1.31929
  // the configuration: no mass below s0, positive mass just above
  for (const auto* legs : {&y, &yp, &ym}) {
    const hot::RadialMeasure Y{true, *legs};
    EXPECT_NEAR(hot::hot11_radial_mass(Y, 0.598), 0.0, 1e-14);
    EXPECT_GT(hot::hot11_radial_mass(Y, 0.5986), 0.0);
  }
  EXPECT_NEAR(w, 1.29025794292092, 1e-9);
}

// ---- meshes -------------------------------------------------------------------------------------------

hot::Mesh jittered_grid(int dim, int n, double jitter, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  hot::Mesh m;
  m.dim = m.ambient_dim = dim;
  const int nv = n + 1;
  auto id = [&](int i, int j, int k) { return i + nv * (j + nv * k); };
  for (int k = 0; k < (dim == 3 ? nv : 1); ++k)
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nv; ++i) {
        const int c[3] = {i, j, k};
        for (int a = 0; a < dim; ++a) {
          const bool interior = c[a] > 0 && c[a] < n;
          m.positions.push_back((c[a] + (interior ? u(rng) : 0.0)) / n);
        }
        m.weights.push_back(0.0);
      }
  if (dim == 2) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = id(i, j, 0), b = id(i + 1, j, 0), c = id(i + 1, j + 1, 0), d = id(i, j + 1, 0);
        m.simplices.insert(m.simplices.end(), {a, b, c, a, c, d});
      }
  } else {
    // Kuhn subdivision: 6 tets per cube along the main diagonal
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          for (const auto& pr : perms) {
            int c[3] = {i, j, k};
            int v[4];
            v[0] = id(c[0], c[1], c[2]);
            for (int s = 0; s < 3; ++s) {
              ++c[pr[s]];
              v[s + 1] = id(c[0], c[1], c[2]);
            }
            if (hot::signed_volume(
                    3, std::vector<double>{m.point(v[0])[0], m.point(v[0])[1], m.point(v[0])[2], m.point(v[1])[0],
                                           m.point(v[1])[1], m.point(v[1])[2], m.point(v[2])[0], m.point(v[2])[1],
                                           m.point(v[2])[2], m.point(v[3])[0], m.point(v[3])[1], m.point(v[3])[2]}
                           .data()) < 0)
              std::swap(v[2], v[3]);
            m.simplices.insert(m.simplices.end(), v, v + 4);
          }
  }
  return m;
}

TEST(Hot11Mesh, CauchySchwarzAgainstHot22AndDeterministicGradients) {
  for (int dim : {2, 3}) {
    hot::Mesh m = jittered_grid(dim, dim == 2 ? 12 : 5, 0.03, 11u + unsigned(dim));
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (double& w : m.weights) w = 1e-4 * u(rng);
    const double volume = 1.0;  // unit square / cube
    for (int k : {0, dim}) {
      const auto r11 = hot::hot11_energy(m, k);
      hot::EnergyOptions serial;
      serial.parallel = false;
      const auto s11 = hot::hot11_energy(m, k, serial);
      EXPECT_EQ(r11.energy, s11.energy);
      EXPECT_EQ(r11.grad_positions, s11.grad_positions);
      EXPECT_EQ(r11.grad_weights, s11.grad_weights);
      hot::EnergyOptions none;
      none.grad_positions = none.grad_weights = false;
      const double e22 = hot::hot22_energy(m, hot::StarMix::single(k), none).energy;
      EXPECT_GT(r11.energy, 0);
      EXPECT_LE(r11.energy * r11.energy, volume * e22) << "dim " << dim << " star " << k;
      // but not by much for these near-uniform meshes
      EXPECT_GT(r11.energy * r11.energy, 0.8 * volume * e22) << "dim " << dim << " star " << k;
      // mesh gradient = sum of per-simplex gradients (vertex 'probe' in the interior)
      const int s = dim + 1, probe = m.num_vertices() / 2;
      std::vector<double> g(size_t(dim), 0.0);
      double gwp = 0;
      for (int t = 0; t < m.num_simplices(); ++t) {
        const int* v = m.simplex(t);
        double p[12], w[4], gp[12], gw[4];
        int slot = -1;
        for (int a = 0; a < s; ++a) {
          std::copy_n(m.point(v[a]), dim, p + a * dim);
          w[a] = m.weights[size_t(v[a])];
          if (v[a] == probe) slot = a;
        }
        const double e = hot11_simplex_energy(dim, dim, p, w, k, gp, gw);
        if (k == dim) {  // per simplex: (int_T |x-c|)^2 <= |T| int_T |x-c|^2
          const double e22t =
              hot::hot22_simplex_energy(dim, dim, p, w, hot::hot22_coefficients(dim, k), nullptr, nullptr);
          EXPECT_LE(e * e, std::abs(hot::signed_volume(dim, p)) * e22t * (1 + 1e-12));
        }
        if (slot < 0) continue;
        for (int c = 0; c < dim; ++c) g[size_t(c)] += gp[slot * dim + c];
        gwp += gw[slot];
      }
      for (int c = 0; c < dim; ++c)
        EXPECT_NEAR(r11.grad_positions[size_t(probe * dim + c)], g[size_t(c)], 1e-13 * (1 + std::abs(g[size_t(c)])));
      EXPECT_NEAR(r11.grad_weights[size_t(probe)], gwp, 1e-13 * (1 + std::abs(gwp)));
    }
  }
}

// ---- middle stars on meshes -----------------------------------------------------------------------------

hot::Mesh lifted_surface(int n, double jitter, unsigned seed) {  // a jittered grid on the paraboloid z = 0.4(x^2+y^2)
  hot::Mesh m = jittered_grid(2, n, jitter, seed);
  hot::Mesh s;
  s.dim = 2;
  s.ambient_dim = 3;
  s.simplices = m.simplices;
  s.weights = m.weights;
  for (int i = 0; i < m.num_vertices(); ++i) {
    const double x = m.point(i)[0] - 0.5, y = m.point(i)[1] - 0.5;
    s.positions.insert(s.positions.end(), {x, y, 0.4 * (x * x + y * y)});
  }
  return s;
}

// Mesh-level gradients of the middle stars (positions and weights, interior and boundary vertices, with and
// without ghost facets) against central finite differences; parallel == serial bitwise.
TEST(Hot11Mesh, MiddleStarGradientsMatchFiniteDifferencesAndAreDeterministic) {
  struct Case {
    hot::Mesh mesh;
    int star;
    const char* name;
  };
  std::vector<Case> cases;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  {
    hot::Mesh m = jittered_grid(2, 5, 0.25, 3);
    for (double& w : m.weights) w = 2e-3 * u(rng);
    cases.push_back({m, 1, "2D *1"});
    hot::Mesh mw = jittered_grid(2, 5, 0.25, 3);  // large weights: boundary circumcentres outside (ghosts act)
    for (double& w : mw.weights) w = 1.5e-2 * u(rng);
    mw.positions[2 * 7] = 0.1, mw.positions[2 * 7 + 1] = 0.03;  // obtuse boundary triangle: c_T outside
    cases.push_back({mw, 1, "2D *1 heavy weights"});
    hot::Mesh s = lifted_surface(4, 0.2, 4);
    for (double& w : s.weights) w = 2e-3 * u(rng);
    cases.push_back({s, 1, "surface *1"});
    hot::Mesh t = jittered_grid(3, 2, 0.12, 5);
    for (double& w : t.weights) w = 5e-3 * u(rng);
    // generic boundary too (the grid's boundary tets are right-angled: legs exactly 0, where the |density|
    // convention is only one-sided differentiable)
    for (double& x : t.positions) x += 0.02 * u(rng);
    cases.push_back({t, 1, "3D *1"});
    cases.push_back({t, 2, "3D *2"});
    // a regular triangulation of random weighted points: outcentred hull tets (ghost facets act)
    std::vector<double> pos, wts;
    for (int i = 0; i < 3 * 24; ++i) pos.push_back(u(rng));
    for (int i = 0; i < 24; ++i) wts.push_back(0.01 * u(rng));
    const hot::Mesh rt = hot_test::regular(3, pos, wts).mesh;  // gift wrapping (checked)
    cases.push_back({rt, 1, "3D regular *1"});
    cases.push_back({rt, 2, "3D regular *2"});
  }
  int ghosts_acted = 0;
  for (auto& cs : cases) {
    hot::Mesh& m = cs.mesh;
    const int amb = m.ambient_dim, n = m.num_vertices();
    const hot::Complex cx = hot::build_complex(m);
    const std::vector<unsigned char> ghosts = hot::boundary_facet_masks(m.dim, cx.neighbors);
    for (int g = 0; g < 2; ++g) {
      hot::EnergyOptions o;
      if (g) o.ghost_facets = ghosts;
      const auto r = hot::hot11_energy(m, cs.star, o);
      hot::EnergyOptions serial = o;
      serial.parallel = false;
      const auto rs = hot::hot11_energy(m, cs.star, serial);
      EXPECT_EQ(r.energy, rs.energy);
      EXPECT_EQ(r.grad_positions, rs.grad_positions);
      EXPECT_EQ(r.grad_weights, rs.grad_weights);
      hot::EnergyOptions e_only = o;
      e_only.grad_positions = e_only.grad_weights = false;
      const double h = m.dim == 2 ? 1e-6 : 1e-5;
      double worst = 0, worst_rel = 0;
      for (int v : {0, 1, n / 2, n / 2 + 1, n - 1}) {  // corners / boundary and interior vertices
        for (int c = 0; c <= amb; ++c) {
          double& x = c < amb ? m.positions[size_t(v * amb + c)] : m.weights[size_t(v)];
          const double save = x;
          x = save + h;
          const double ep = hot::hot11_energy(m, cs.star, e_only).energy;
          x = save - h;
          const double em = hot::hot11_energy(m, cs.star, e_only).energy;
          x = save;
          const double fd = (ep - em) / (2 * h);
          const double an = c < amb ? r.grad_positions[size_t(v * amb + c)] : r.grad_weights[size_t(v)];
          worst = std::max(worst, std::abs(an - fd));
          worst_rel = std::max(worst_rel, std::abs(an - fd) / std::max(1.0, std::abs(an)));
          // 3D: FD limited by the quadrature's ~1e-12 value noise and, on the hull slivers of the regular
          // triangulation (folded dual polygons, circumcentres ~100 edge lengths away, gradients up to ~3e4 with
          // ghost facets), by curvature: relative to the gradient. Measured: <= 3.3e-6 relative on the
          // regular triangulation (*1 and *2, with and without ghosts).
          const bool sliver_case = std::string(cs.name).find("regular") != std::string::npos;
          EXPECT_NEAR(an, fd,
                      m.dim == 2 ? 1e-7 * std::max(1.0, std::abs(r.energy))
                                 : (sliver_case ? 3e-5 : 5e-6) * std::max(1.0, std::abs(an)))
              << cs.name << " ghost " << g << " vertex " << v << " coord " << c;
        }
      }
      std::printf("%s%s: E %.8g, gradient vs FD worst %.2g (relative %.2g)\n", cs.name, g ? " (ghost facets)" : "",
                  r.energy, worst, worst_rel);
    }
    hot::EnergyOptions og, on;
    og.grad_positions = og.grad_weights = on.grad_positions = on.grad_weights = false;
    og.ghost_facets = ghosts;
    if (hot::hot11_energy(m, cs.star, og).energy != hot::hot11_energy(m, cs.star, on).energy) ++ghosts_acted;
  }
  EXPECT_GE(ghosts_acted, 1);  // the ghost-facet rule was exercised
}

// HOT_{1,1} of *k scales as length^(d+1) (|sigma| ~ L^k, |*sigma| ~ L^(d-k), W1 ~ L; weights ~ L^2) and is
// invariant under rigid motions.
TEST(Hot11Mesh, MiddleStarsScaleAsLengthToTheDPlusOneAndAreRigidInvariant) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int dim : {2, 3}) {
    hot::Mesh m = jittered_grid(dim, dim == 2 ? 5 : 2, 0.2, 7);
    for (double& w : m.weights) w = 3e-3 * u(rng);
    for (int k = 1; k < dim; ++k) {
      hot::EnergyOptions o;
      o.grad_positions = o.grad_weights = false;
      const double e = hot::hot11_energy(m, k, o).energy;
      const double lam = 1.7;
      hot::Mesh s = m;
      for (double& x : s.positions) x *= lam;
      for (double& w : s.weights) w *= lam * lam;
      EXPECT_NEAR(hot::hot11_energy(s, k, o).energy, std::pow(lam, dim + 1) * e, 1e-10 * std::pow(lam, dim + 1) * e);
      // rotation about a random axis + translation
      hot::Mesh r = m;
      const double ang = 0.7, ca = std::cos(ang), sa = std::sin(ang);
      for (int i = 0; i < m.num_vertices(); ++i) {
        double* x = r.point(i);
        const double x0 = x[0], x1 = x[1];
        x[0] = ca * x0 - sa * x1 + 0.3;
        x[1] = sa * x0 + ca * x1 - 1.1;
        if (dim == 3) {
          const double y1 = x[1], z = x[2];
          x[1] = ca * y1 - sa * z;
          x[2] = sa * y1 + ca * z + 2.0;
        }
      }
      EXPECT_NEAR(hot::hot11_energy(r, k, o).energy, e, 1e-10 * e);
      // Cauchy-Schwarz and W1 <= W2 (positive dual cells): HOT11^2 <= |M| HOT22, and close on a good mesh
      const double e22 = hot::hot22_energy(m, hot::StarMix::single(k), o).energy;
      EXPECT_LE(e * e, 1.0 * e22) << "dim " << dim << " star " << k;
      EXPECT_GT(e * e, 0.6 * e22) << "dim " << dim << " star " << k;
      std::printf("dim %d *%d: HOT11 %.8g, HOT11^2 / (|M| HOT22) = %.4f\n", dim, k, e, e * e / e22);
    }
  }
}

// The per-sigma energies add up to the mesh energy and every sigma's energy is (1/binom) |s| |*s| W1, with W1
// from a brute-force quantile integral of the radial masses (bisection, no shared quadrature).
void expect_cells_match_brute_force(const hot::Mesh& m, int dim, int k, int min_compared) {
  {
    const auto cells = hot::hot11_cell_energies(m, k);
    hot::EnergyOptions o;
    o.grad_positions = o.grad_weights = false;
    double sum = 0;
    for (double c : cells) sum += c;
    EXPECT_NEAR(sum, hot::hot11_energy(m, k, o).energy, 1e-13 * std::abs(sum));
    // gather sigma's pieces independently from simplex_distances
    const hot::Complex cx = hot::build_complex(m);
    double cx_scale = 0;  // the mesh's size: the brute force brackets radii up to 10x it
    for (double x : m.positions) cx_scale = std::max(cx_scale, std::abs(x));
    const int nk = dim == 2 ? 3 : (k == 1 ? 6 : 4);
    std::vector<std::vector<double>> X(size_t(cx.count(k))), Y(size_t(cx.count(k)));
    for (int t = 0; t < m.num_simplices(); ++t) {
      double p[12], w[4];
      for (int a = 0; a <= dim; ++a) {
        std::copy_n(m.point(m.simplex(t)[a]), dim, p + a * dim);
        w[a] = m.weights[size_t(m.simplex(t)[a])];
      }
      hot::SimplexDistances sd;
      ASSERT_TRUE(hot::simplex_distances(dim, dim, p, w, sd));
      for (int l = 0; l < nk; ++l) {
        const int sig = cx.top_cells[size_t(k)][size_t(t * nk + l)];
        auto& x = X[size_t(sig)];
        auto& y = Y[size_t(sig)];
        if (dim == 2) {
          if (x.empty()) x = {sd.d_first[size_t(l)], sd.edge_length[size_t(l)] - sd.d_first[size_t(l)]};
          y.push_back(sd.h[0][size_t(l)]);
        } else if (k == 1) {
          if (x.empty()) x = {sd.d_first[size_t(l)], sd.edge_length[size_t(l)] - sd.d_first[size_t(l)]};
          for (int a = 0; a < 4; ++a)
            for (int s = 0; s < 3; ++s)
              if (hot::kFaceEdges3[a][s] == l) y.insert(y.end(), {sd.h[size_t(a)][size_t(s)], sd.H[size_t(a)]});
        } else {
          if (x.empty())
            for (int s = 0; s < 3; ++s) {
              const int e = hot::kFaceEdges3[l][s];
              const double hh = sd.h[size_t(l)][size_t(s)];
              x.insert(x.end(), {hh, sd.d_first[size_t(e)], hh, sd.edge_length[size_t(e)] - sd.d_first[size_t(e)]});
            }
          y.push_back(sd.H[size_t(l)]);
        }
      }
    }
    double worst = 0;
    int folded = 0, compared = 0;
    for (int sig = 0; sig < cx.count(k); sig += (dim == 2 ? 1 : 3)) {
      const bool tx = dim == 3 && k == 2, ty = dim == 3 && k == 1;
      const hot::RadialMeasure xm{tx, X[size_t(sig)]}, ym{ty, Y[size_t(sig)]};
      auto total = [&](const hot::RadialMeasure& r) { return hot::hot11_radial_mass(r, 1e3 * cx_scale); };
      // the brute force inverts the signed mass: only where it is monotone (a folded dual cell follows the
      // |density| convention instead, checked through the transport tests)
      bool monotone = true;
      for (const auto* r : {&xm, &ym}) {
        double prev = 0;
        for (int i = 1; i <= 400 && monotone; ++i) {
          const double mm = hot::hot11_radial_mass(*r, 3.0 * cx_scale * i / 400) / total(*r);
          monotone = mm >= prev - 1e-14;
          prev = mm;
        }
      }
      if (!monotone) {
        ++folded;
        continue;
      }
      ++compared;
      auto inv = [&](const hot::RadialMeasure& r, double t) {
        double lo = 0, hi = 10 * cx_scale;
        for (int it = 0; it < 80; ++it) {
          const double mid = 0.5 * (lo + hi);
          (hot::hot11_radial_mass(r, mid) / total(r) < t ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
      };
      double W = 0;
      const int nt = 2000;
      for (int i = 0; i < nt; ++i) {  // t = (1 - cos(pi v))/2 grading
        const double v = (i + 0.5) / nt, t = 0.5 * (1 - std::cos(M_PI * v)), dt = 0.5 * M_PI * std::sin(M_PI * v) / nt;
        W += dt * std::hypot(inv(xm, t), inv(ym, t));
      }
      const double ref = total(xm) * total(ym) * W / (dim == 2 ? 2.0 : 3.0);
      worst = std::max(worst, std::abs(cells[size_t(sig)] - ref) / std::abs(ref));
      EXPECT_NEAR(cells[size_t(sig)], ref, 1e-6 * std::abs(ref)) << "dim " << dim << " star " << k << " sigma " << sig;
    }
    EXPECT_GE(compared, min_compared);
    std::printf(
        "dim %d *%d: per-sigma energies vs brute-force quantiles worst relative %.2g (%d sigma, %d folded skipped)\n",
        dim, k, worst, compared, folded);
  }
}

TEST(Hot11Mesh, MiddleStarCellEnergiesMatchBruteForceQuantiles) {
  for (int dim : {2, 3})
    for (int k = 1; k < dim; ++k) {
      hot::Mesh m = jittered_grid(dim, dim == 2 ? 4 : 2, 0.2, 9);
      std::mt19937_64 rng(5);
      std::uniform_real_distribution<double> u(-1, 1);
      for (double& w : m.weights) w = 3e-3 * u(rng);
      expect_cells_match_brute_force(m, dim, k, 10);
    }
}

// Issue 14: the 3D middle-star quadrature never ended on one right-angle tetrahedron (a first breakpoint of
// a sliver flag piece merged into s = 0 gave zero-length panels). Every star now finishes, matches the brute
// force, and scales as L^(d+1) from 1e-6 to 1e9 with the same panel work (the run time is the test's).
TEST(Hot11Mesh, RightAngleTetTerminatesMatchesBruteForceAndIsScaleInvariant) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  m.positions = {0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1};
  m.simplices = {0, 1, 2, 3};
  m.weights.assign(4, 0.0);
  for (int k = 1; k < 3; ++k) expect_cells_match_brute_force(m, 3, k, 1);
  SCOPED_TRACE("unit");
  hot::EnergyOptions o;
  std::array<double, 4> e1{};
  for (int k = 0; k <= 3; ++k) e1[size_t(k)] = hot::hot11_energy(m, k, o).energy;
  for (double lam : {1e-6, 1e-3, 10.0, 1e3, 1e6, 1e9}) {
    SCOPED_TRACE("scale " + std::to_string(lam));
    hot::Mesh s = m;
    for (double& x : s.positions) x *= lam;
    for (int k = 0; k <= 3; ++k) {
      const auto r = hot::hot11_energy(s, k, o);
      const double expect = std::pow(lam, 4) * e1[size_t(k)];
      EXPECT_NEAR(r.energy, expect, 1e-10 * expect) << "scale " << lam << " star " << k;
      for (double g : r.grad_positions) EXPECT_TRUE(std::isfinite(g));
    }
  }
}

// Appendix B's *0 / *d closed forms against the radial route: int_T |x - c| = int s dG(s) with G the radial
// mass of the flag pieces seen from c (right triangles with legs (h, d) from c_T for *d, (d, h) from x_i
// for *0), integrated by parts, int s dG = s_max G(s_max) - int_0^s_max G(s) ds.
TEST(Hot11Simplex, RadialRouteReproducesAppendixBClosedFormsIn2D) {
  std::mt19937_64 rng(31);
  double worst = 0;
  for (int trial = 0; trial < 10; ++trial) {
    double p[6], w[3];
    random_simplex(rng, 2, 2, p, w, trial % 2 ? 0.5 : 0.0);
    hot::SimplexDistances sd;
    ASSERT_TRUE(hot::simplex_distances(2, 2, p, w, sd));
    auto radial_moment = [](const std::vector<double>& legs) {
      const hot::RadialMeasure m{true, legs};
      std::vector<double> br = {0};
      double smax = 0;
      for (size_t j = 0; j < legs.size(); j += 2) {
        br.push_back(std::abs(legs[j]));
        br.push_back(std::hypot(legs[j], legs[j + 1]));
        smax = std::max(smax, br.back());
      }
      std::sort(br.begin(), br.end());
      static const GaussLegendre& g = hot::gauss_legendre(30);
      double integral = 0;
      for (size_t i = 0; i + 1 < br.size(); ++i) {
        const double a = br[i], b = br[i + 1];
        if (!(b > a)) continue;
        for (size_t q = 0; q < g.x.size(); ++q) {  // s = a + (b-a) v^2 (sqrt behaviour after a)
          const double v = g.x[q], s = a + (b - a) * v * v;
          integral += g.w[q] * (b - a) * 2 * v * hot::hot11_radial_mass(m, s);
        }
      }
      return smax * hot::hot11_radial_mass(m, smax) - integral;
    };
    std::vector<double> star2, star0[3];
    for (int e = 0; e < 3; ++e) {
      const double h = sd.h[0][size_t(e)], dp = sd.d_first[size_t(e)], dq = sd.edge_length[size_t(e)] - dp;
      star2.insert(star2.end(), {h, dp, h, dq});
      star0[hot::kEdgeVertices2[e][0]].insert(star0[hot::kEdgeVertices2[e][0]].end(), {dp, h});
      star0[hot::kEdgeVertices2[e][1]].insert(star0[hot::kEdgeVertices2[e][1]].end(), {dq, h});
    }
    const double e2 = hot11_simplex_energy(2, 2, p, w, 2, nullptr, nullptr), r2 = radial_moment(star2);
    double r0 = 0;
    for (auto& legs : star0) r0 += radial_moment(legs);
    const double e0 = hot11_simplex_energy(2, 2, p, w, 0, nullptr, nullptr);
    worst = std::max({worst, std::abs(e2 - r2) / std::abs(e2), std::abs(e0 - r0) / std::abs(e0)});
    EXPECT_NEAR(r2, e2, 1e-10 * std::abs(e2));
    EXPECT_NEAR(r0, e0, 1e-10 * std::abs(e0));
  }
  std::printf("Appendix B *0/*2 closed forms vs radial route: worst relative %.2g\n", worst);
}

}  // namespace
