// The 1-D radial transport behind the middle-star HOT_{1,1} energies (include/hot/core/hot11.hpp):
//   * the per-interval closed form J against quadrature, Eq. 8 and the three cases of Fig. 12 (implemented
//     here independently) as special cases of the segment/segment transport;
//   * the radial mass of a right triangle against direct integration, the triangle/segment quadrature against
//     an independent brute-force quantile integral;
//   * gradients in every leg against central finite differences (incl. signed, folded measures);
//   * the 1-D reduction itself against an exact discrete optimal-transport solve (Hungarian algorithm) on
//     low-discrepancy samples of sigma and *sigma from random regular triangulations, which also rejects the
//     anti-monotone and the independent couplings.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "hot/core/geometry.hpp"
#include "hot/core/dec.hpp"
#include "hot/core/hot11.hpp"
#include "test_meshes.hpp"

namespace {

using GaussLegendre = hot::LineQuadrature;  // hot/core/dec.hpp: n-point rule on [0, 1]

// int_a^b f by `panels` composite 20-point Gauss-Legendre panels.
template <class F>
double composite(double a, double b, int panels, F f) {
  static const GaussLegendre& g = hot::gauss_legendre(20);
  double s = 0;
  for (int p = 0; p < panels; ++p) {
    const double lo = a + (b - a) * p / panels, hi = a + (b - a) * (p + 1) / panels;
    for (size_t i = 0; i < g.x.size(); ++i) s += (hi - lo) * g.w[i] * f(lo + (hi - lo) * g.x[i]);
  }
  return s;
}

// ---- J and Eq. 8 / Fig. 12 -------------------------------------------------------------------------------

TEST(Hot11Transport, PathCostMatchesQuadratureAndFiniteDifferences) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, worst_g = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double sc = std::pow(10.0, -3 + 4 * u(rng));
    double r0 = u(rng), s0 = u(rng), dr = sc * u(rng), ds = sc * u(rng);
    if (trial % 10 == 0) r0 = 0;
    if (trial % 10 == 1) r0 = s0 = 0;
    if (trial % 10 == 2) s0 = 1e-9;
    double g[4];
    const double J = hot::hot11_path_cost(r0, r0 + dr, s0, s0 + ds, g);
    const double q = composite(0, 1, 64, [&](double t) { return std::hypot(r0 + t * dr, s0 + t * ds); });
    worst = std::max(worst, std::abs(J - q) / q);
    double p[4] = {r0, r0 + dr, s0, s0 + ds};
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      double pp[4], pm[4];
      std::copy_n(p, 4, pp), std::copy_n(p, 4, pm);
      pp[i] += h, pm[i] -= h;
      if (pm[i] < 0 || std::hypot(r0, s0) < 1e-2) continue;  // J is not smooth at A = 0 (|B|/2 there)
      const double fd =
          (hot::hot11_path_cost(pp[0], pp[1], pp[2], pp[3]) - hot::hot11_path_cost(pm[0], pm[1], pm[2], pm[3])) /
          (2 * h);
      worst_g = std::max(worst_g, std::abs(g[i] - fd));
    }
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_g, 1e-7);
  std::printf("path cost: closed form vs quadrature worst relative %.2g, gradient vs FD worst %.2g\n", worst, worst_g);
}

// Eq. 8: W(s,t,u,v) = int_s^t sqrt(x^2 + ((v-u)/(t-s)(x-s) + u)^2) dx, by the textbook antiderivative of
// sqrt(A x^2 + B x + C) (independent of hot's J).
double eq8(double s, double t, double u, double v) {
  const double al = (v - u) / (t - s), be = u - al * s;  // y = al x + be
  const double A = 1 + al * al, B = 2 * al * be, C = be * be;
  auto F = [&](double x) {
    const double Q = std::sqrt(A * x * x + B * x + C);
    const double disc = 4 * A * C - B * B;  // >= 0; 0 when the path passes through the origin
    return (2 * A * x + B) * Q / (4 * A) +
           (disc > 0 ? disc / (8 * A * std::sqrt(A)) * std::log(2 * A * x + B + 2 * std::sqrt(A) * Q) : 0.0);
  };
  return F(t) - F(s);
}

// Fig. 12: primal edge split by its circumcentre into signed a1, a2 (a = a1 + a2), dual edge into b1, b2.
// Cases as printed (case 1 is the unlabelled first one, both circumcentres outside), after the symmetries
// that make the printed formulas applicable (a1 <= a2, b1 <= b2 when positive; case 3 with b1/b <= a1/a).
double fig12(double a1, double a2, double b1, double b2) {
  if (a1 > 0 && a1 > a2) std::swap(a1, a2);
  if (b1 > 0 && b1 > b2) std::swap(b1, b2);
  if (a1 < 0 && b1 > 0) {  // mirror of case 2: swap the roles
    std::swap(a1, b1);
    std::swap(a2, b2);
  }
  double a = a1 + a2, b = b1 + b2;
  if (a1 <= 0 && b1 <= 0) return a / 2 * eq8(std::abs(b1), b2, std::abs(a1), a2);  // case 1
  if (b1 < 0 && a1 > 0)                                                            // case 2
    return a / 2 *
           (eq8(std::abs(b1), 2 * a1 * b / a + std::abs(b1), 0, a1) + eq8(2 * a1 * b / a + std::abs(b1), b2, a1, a2));
  if (b1 / b > a1 / a) {  // case 3 needs b1/b <= a1/a: swap the roles
    std::swap(a1, b1);
    std::swap(a2, b2);
    std::swap(a, b);
  }
  return a / 2 *
         (2 * eq8(0, b1, 0, a * b1 / b) + eq8(b1, 2 * a1 * b / a - b1, a * b1 / b, a1) +
          eq8(2 * a1 * b / a - b1, b2, a1, a2));
}

TEST(Hot11Transport, SegmentTransportReproducesEq8AndTheThreeCasesOfFig12) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.05, 1);
  int cases[3] = {0, 0, 0};
  double worst = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int c = trial % 4;
    double a1 = u(rng), a2 = u(rng) + 1, b1 = u(rng), b2 = u(rng) + 1;
    if (c == 0) a1 = -a1, b1 = -b1;  // both outside
    if (c == 1) b1 = -b1;            // case 2
    if (c == 2) a1 = -a1;            // mirrored case 2
    ++cases[c == 0 ? 0 : c == 3 ? 2 : 1];
    const double legs_p[2] = {a1, a2}, legs_d[2] = {b1, b2};
    const double W = hot::hot11_radial_w1({false, legs_p}, {false, legs_d});
    const double E = 0.5 * (a1 + a2) * (b1 + b2) * W;
    const double ref = fig12(a1, a2, b1, b2);
    worst = std::max(worst, std::abs(E - ref) / ref);
    ASSERT_NEAR(E, ref, 1e-12 * ref) << a1 << " " << a2 << " " << b1 << " " << b2;
  }
  // Eq. 8 is the cost of one quantile interval: W(s,t,u,v) = (t - s) J((u,s) -> (v,t))
  for (int trial = 0; trial < 100; ++trial) {
    const double s = u(rng), t = s + u(rng), uu = u(rng), v = uu + u(rng);
    EXPECT_NEAR(eq8(s, t, uu, v), (t - s) * hot::hot11_path_cost(uu, v, s, t), 1e-13 * eq8(s, t, uu, v));
  }
  std::printf("Fig. 12 cases (1, 2, 3: %d %d %d): worst relative difference %.2g\n", cases[0], cases[1], cases[2],
              worst);
}

// ---- triangles --------------------------------------------------------------------------------------------

// Area of {0 <= x <= a, 0 <= y <= b x / a, x^2 + y^2 <= s^2} by direct integration in x.
double triangle_disc_area(double a, double b, double s) {
  const double xk = std::min(a, s * a / std::hypot(a, b));  // where the hypotenuse leaves the disc
  const double lo = composite(0, xk, 4, [&](double x) { return b * x / a; });
  const double xe = std::min(a, s);
  if (!(xe > xk)) return lo;
  // sqrt(s^2 - x^2) on [xk, xe]: substitute x = s sin(phi)
  const double p0 = std::asin(xk / s), p1 = std::asin(xe / s);
  return lo + composite(p0, p1, 8, [&](double p) { return s * std::cos(p) * s * std::cos(p); });
}

TEST(Hot11Transport, TriangleRadialMassMatchesDirectIntegration) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.01, 2);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double a = u(rng), b = u(rng), R = std::hypot(a, b);
    for (double f : {0.1, 0.5, 0.99, 1.0, 1.01, 1.3, 2.0}) {
      const double s = f * a;
      if (s > 1.2 * R) continue;
      const double legs[2] = {a, b};
      const double m = hot::hot11_radial_mass({true, legs}, s), ref = triangle_disc_area(a, b, s);
      worst = std::max(worst, std::abs(m - ref) / (a * b));
    }
    const double neg[2] = {-a, b};
    EXPECT_DOUBLE_EQ(hot::hot11_radial_mass({true, neg}, 2 * R), -a * b / 2);
  }
  EXPECT_LT(worst, 1e-13);
}

// Brute-force quantile integral: both CDFs from hot11_radial_mass (checked above against direct integration),
// inverted by bisection, |density| convention only through monotone inputs; t on 4000 graded panels.
double brute_w1(const hot::RadialMeasure& x, const hot::RadialMeasure& y) {
  auto total_and_max = [](const hot::RadialMeasure& m, double& tot, double& smax) {
    smax = 0;
    for (size_t j = 0; j < m.legs.size(); j += m.triangles ? 2 : 1)
      smax = std::max(smax, m.triangles ? std::hypot(m.legs[j], m.legs[j + 1]) : std::abs(m.legs[j]));
    tot = hot::hot11_radial_mass(m, 2 * smax + 1);
  };
  double tx, mx, ty, my;
  total_and_max(x, tx, mx);
  total_and_max(y, ty, my);
  auto inv = [](const hot::RadialMeasure& m, double tot, double smax, double t) {
    double lo = 0, hi = smax;
    for (int it = 0; it < 200 && hi - lo > 1e-16 * smax; ++it) {
      const double mid = 0.5 * (lo + hi);
      (hot::hot11_radial_mass(m, mid) / tot < t ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  // t = 1/2 (1 - cos(pi v)) grading at both ends (sqrt-type endpoint behaviour)
  return composite(0, 1, 200, [&](double v) {
    const double t = 0.5 * (1 - std::cos(M_PI * v)), dt = 0.5 * M_PI * std::sin(M_PI * v);
    return dt * std::hypot(inv(x, tx, mx, t), inv(y, ty, my, t));
  });
}

TEST(Hot11Transport, TriangleQuadratureMatchesBruteForceAndConverges) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.1, 1);
  double worst_brute = 0, worst_conv8 = 0, worst_conv12 = 0;
  for (int trial = 0; trial < 8; ++trial) {
    // a 3D-edge-like dual: right triangles (h, H) of a positive polygon with a few negative pieces, and a
    // primal edge straddling or not its circumcentre
    std::vector<double> tri;
    const int np = 4 + trial % 5;
    for (int j = 0; j < np; ++j) tri.push_back(u(rng)), tri.push_back(u(rng));
    if (trial % 2) tri[1] = -0.1 * tri[1];  // a slightly negative piece (density stays positive)
    std::vector<double> seg = {trial % 3 ? u(rng) : -0.2 * u(rng), 1 + u(rng)};
    const hot::RadialMeasure X{true, tri}, Y{false, seg};
    const double w8 = hot::hot11_radial_w1(X, Y, nullptr, nullptr, 8);
    const double w12 = hot::hot11_radial_w1(X, Y, nullptr, nullptr, 12);
    const double w48 = hot::hot11_radial_w1(X, Y, nullptr, nullptr, 48);
    const double wb = brute_w1(X, Y);
    worst_brute = std::max(worst_brute, std::abs(w48 - wb) / wb);
    worst_conv8 = std::max(worst_conv8, std::abs(w8 - w48) / w48);
    worst_conv12 = std::max(worst_conv12, std::abs(w12 - w48) / w48);
    EXPECT_NEAR(hot::hot11_radial_w1(Y, X, nullptr, nullptr, 48), w48, 1e-15 * w48);  // symmetric
  }
  EXPECT_LT(worst_brute, 3e-8);  // the brute force is the limit: kinks of its t-integrand fall inside panels
  EXPECT_LT(worst_conv8, 1e-10);
  std::printf("triangle/segment W1: vs brute force %.2g; 8 nodes vs 48 %.2g, 12 vs 48 %.2g\n", worst_brute, worst_conv8,
              worst_conv12);
}

TEST(Hot11Transport, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.1, 1);
  double worst = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int kind = trial % 3;  // 0 seg/seg, 1 tri/seg, 2 seg/tri
    std::vector<double> x, y;
    if (kind == 0) {
      x = {u(rng), u(rng) + 0.5};
      y = {u(rng), u(rng) + 0.5};
      if (trial % 2) x[0] = -0.5 * x[0];
      if (trial % 4 == 3) y[0] = -0.5 * y[0];
      if (trial % 5 == 0) y = {-0.3 * u(rng), -u(rng) - 0.5};  // negatively oriented dual
    } else {
      for (int j = 0; j < 6; ++j) x.push_back(u(rng)), x.push_back(u(rng));
      if (trial % 2) x[3] = -0.2 * x[3];
      if (trial % 6 == 5) x[2] = -2 * x[2], x[5] = -x[5];  // a folded polygon: the density changes sign
      y = {trial % 4 ? u(rng) : -0.3 * u(rng), 1 + u(rng)};
      if (kind == 2) std::swap(x, y);
    }
    const bool tx = kind == 1, ty = kind == 2;
    std::vector<double> gx(x.size()), gy(y.size());
    hot::hot11_radial_w1({tx, x}, {ty, y}, gx.data(), gy.data());
    for (int side = 0; side < 2; ++side) {
      std::vector<double>& v = side ? y : x;
      for (size_t i = 0; i < v.size(); ++i) {
        const double save = v[i], h = 1e-6;
        v[i] = save + h;
        const double ep = hot::hot11_radial_w1({tx, x}, {ty, y});
        v[i] = save - h;
        const double em = hot::hot11_radial_w1({tx, x}, {ty, y});
        v[i] = save;
        const double fd = (ep - em) / (2 * h), an = side ? gy[i] : gx[i];
        worst = std::max(worst, std::abs(an - fd));
        EXPECT_NEAR(an, fd, 1e-7) << "trial " << trial << " side " << side << " leg " << i;
      }
    }
  }
  std::printf("radial W1 gradients vs central FD: worst absolute %.2g\n", worst);
}

}  // namespace

// ---- the 1-D reduction against discrete optimal transport ------------------------------------------------

namespace {

// Exact min-cost perfect matching of an n x n cost matrix (Hungarian algorithm, O(n^3), potentials form).
double assignment_cost(const std::vector<double>& C, int n) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(size_t(n) + 1, 0), v(size_t(n) + 1, 0), minv(size_t(n) + 1);
  std::vector<int> p(size_t(n) + 1, 0), way(size_t(n) + 1, 0);
  std::vector<char> used(size_t(n) + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[size_t(j0)] = 1;
      const int i0 = p[size_t(j0)];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[size_t(j)]) continue;
        const double cur = C[size_t(i0 - 1) * size_t(n) + size_t(j - 1)] - u[size_t(i0)] - v[size_t(j)];
        if (cur < minv[size_t(j)]) minv[size_t(j)] = cur, way[size_t(j)] = j0;
        if (minv[size_t(j)] < delta) delta = minv[size_t(j)], j1 = j;
      }
      for (int j = 0; j <= n; ++j)
        if (used[size_t(j)])
          u[size_t(p[size_t(j)])] += delta, v[size_t(j)] -= delta;
        else
          minv[size_t(j)] -= delta;
      j0 = j1;
    } while (p[size_t(j0)] != 0);
    do {
      const int j1 = way[size_t(j0)];
      p[size_t(j0)] = p[size_t(j1)];
      j0 = j1;
    } while (j0);
  }
  double cost = 0;
  for (int j = 1; j <= n; ++j) cost += C[size_t(p[size_t(j)] - 1) * size_t(n) + size_t(j - 1)];
  return cost;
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

using P3 = std::array<double, 3>;
P3 lerp(const P3& a, const P3& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
P3 sub(const P3& a, const P3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot3(const P3& a, const P3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
P3 cross3(const P3& a, const P3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm3(const P3& a) { return std::sqrt(dot3(a, a)); }

// n equal-mass points: midpoints of a segment
std::vector<P3> sample_segment(const P3& a, const P3& b, int n) {
  std::vector<P3> s;
  for (int i = 0; i < n; ++i) s.push_back(lerp(a, b, (i + 0.5) / n));
  return s;
}
// n equal-mass points of a triangle: Halton (2, 3) folded into it
std::vector<P3> sample_triangle(const P3& a, const P3& b, const P3& c, int n) {
  std::vector<P3> s;
  for (int i = 1; i <= n; ++i) {
    double u = radical_inverse(ulong(i), 2), v = radical_inverse(ulong(i), 3);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    P3 x;
    for (int k = 0; k < 3; ++k)
      x[size_t(k)] = a[size_t(k)] + u * (b[size_t(k)] - a[size_t(k)]) + v * (c[size_t(k)] - a[size_t(k)]);
    s.push_back(x);
  }
  return s;
}
// n equal-mass points of a convex polygon (vertices in order): Halton points of its bounding box in its
// plane, kept when inside
std::vector<P3> sample_polygon(const std::vector<P3>& poly, int n) {
  const P3 o = poly[0];
  P3 e1 = sub(poly[1], o);
  const double l1 = norm3(e1);
  for (double& x : e1) x /= l1;
  P3 nrm{0, 0, 0};
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    const P3 c = cross3(sub(poly[i], o), sub(poly[i + 1], o));
    for (int k = 0; k < 3; ++k) nrm[size_t(k)] += c[size_t(k)];
  }
  const double ln = norm3(nrm);
  for (double& x : nrm) x /= ln;
  const P3 e2 = cross3(nrm, e1);
  std::vector<std::array<double, 2>> q;
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const P3& p : poly) {
    const std::array<double, 2> c{dot3(sub(p, o), e1), dot3(sub(p, o), e2)};
    q.push_back(c);
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], c[size_t(k)]), hi[k] = std::max(hi[k], c[size_t(k)]);
  }
  std::vector<P3> s;
  for (unsigned long i = 1; int(s.size()) < n && i < 1000000ul; ++i) {
    const double x = lo[0] + (hi[0] - lo[0]) * radical_inverse(i, 2),
                 y = lo[1] + (hi[1] - lo[1]) * radical_inverse(i, 3);
    int pos = 0, neg = 0;  // inside a convex polygon of either orientation: all edge tests of one sign
    for (size_t k = 0; k < q.size(); ++k) {
      const auto& a = q[k];
      const auto& b = q[(k + 1) % q.size()];
      ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= 0 ? pos : neg)++;
    }
    const bool inside = pos == 0 || neg == 0;
    if (inside) s.push_back({o[0] + x * e1[0] + y * e2[0], o[1] + x * e1[1] + y * e2[1], o[2] + x * e1[2] + y * e2[2]});
  }
  return s;
}

struct Couplings {
  double optimal, sorted_radii, anti, independent;
};
Couplings couplings(const std::vector<P3>& X, const std::vector<P3>& Y, const P3& c) {
  const int n = int(X.size());
  std::vector<double> C(size_t(n) * size_t(n));
  double indep = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) indep += C[size_t(i) * size_t(n) + size_t(j)] = norm3(sub(X[size_t(i)], Y[size_t(j)]));
  std::vector<double> r, s;
  for (const P3& x : X) r.push_back(norm3(sub(x, c)));
  for (const P3& y : Y) s.push_back(norm3(sub(y, c)));
  std::sort(r.begin(), r.end());
  std::sort(s.begin(), s.end());
  double mono = 0, anti = 0;
  for (int i = 0; i < n; ++i)
    mono += std::hypot(r[size_t(i)], s[size_t(i)]), anti += std::hypot(r[size_t(i)], s[size_t(n - 1 - i)]);
  return {assignment_cost(C, n) / n, mono / n, anti / n, indep / (double(n) * n)};
}

P3 point3(const hot::Mesh& m, int v) {
  P3 p{0, 0, 0};
  for (int k = 0; k < m.ambient_dim; ++k) p[size_t(k)] = m.point(v)[k];
  return p;
}
P3 circumcenter3(const hot::Mesh& m, const int* v, int k) {
  double pts[12], w[4], c[3] = {0, 0, 0};
  for (int a = 0; a <= k; ++a) {
    for (int q = 0; q < m.ambient_dim; ++q) pts[a * m.ambient_dim + q] = m.point(v[a])[q];
    w[a] = m.weights[size_t(v[a])];
  }
  EXPECT_TRUE(hot::weighted_circumcenter(m.ambient_dim, k, pts, w, c));
  return {c[0], c[1], m.ambient_dim == 3 ? c[2] : 0.0};
}

hot::Mesh random_regular(int dim, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> pos, w;
  for (int i = 0; i < n * dim; ++i) pos.push_back(u(rng));
  for (int i = 0; i < n; ++i) w.push_back(0.02 * u(rng));
  return hot_test::regular(dim, pos, w).mesh;  // gift wrapping (checked)
}

}  // namespace

// For interior sigma of random regular triangulations with random weights (positive dual cells, outcentred
// simplices included): sample sigma and *sigma with N equal-mass low-discrepancy points from the geometry
// (circumcentres from hot::weighted_circumcenter, not from the flag legs), solve the assignment problem in R^d
// exactly, and compare: with the matching of sorted radii from c(sigma) (equal: the 1-D reduction of the
// discrete problem), with the continuous W1 = binom(d,k) E_sigma / (|sigma| |*sigma|) from hot11_cell_energies
// (within the sampling error), and with the anti-monotone and independent couplings (clearly worse).
TEST(Hot11Transport, ReductionMatchesDiscreteOptimalTransport) {
  const int N = 300;
  struct Case {
    int dim, k;
  };
  double worst_reduction = 0, worst_cont = 0, min_gap = 1e300;
  for (const Case cs : {Case{2, 1}, Case{3, 2}, Case{3, 1}}) {
    const hot::Mesh m = random_regular(cs.dim, cs.dim == 2 ? 30 : 40, 100u + unsigned(cs.dim * 10 + cs.k));
    const hot::Complex cx = hot::build_complex(m);
    const std::vector<double> E = hot::hot11_cell_energies(m, cs.k);
    const int nk = cs.dim == 2 ? 3 : (cs.k == 1 ? 6 : 4);
    int tested = 0;
    for (int sig = 0; sig < cx.count(cs.k) && tested < 3; ++sig) {
      if (cx.boundary[size_t(cs.k)][size_t(sig)]) continue;
      const int* sv = cx.cells[size_t(cs.k)].data() + size_t(sig) * size_t(cs.k + 1);
      const P3 c = circumcenter3(m, sv, cs.k);
      std::vector<int> tops;
      for (int t = 0; t < m.num_simplices(); ++t)
        for (int l = 0; l < nk; ++l)
          if (cx.top_cells[size_t(cs.k)][size_t(t) * size_t(nk) + size_t(l)] == sig) tops.push_back(t);
      // primal samples and volume
      std::vector<P3> X, Y;
      double vol_p, vol_d;
      if (cs.k == 1) {
        X = sample_segment(point3(m, sv[0]), point3(m, sv[1]), N);
        vol_p = norm3(sub(point3(m, sv[1]), point3(m, sv[0])));
      } else {
        X = sample_triangle(point3(m, sv[0]), point3(m, sv[1]), point3(m, sv[2]), N);
        vol_p = 0.5 * norm3(cross3(sub(point3(m, sv[1]), point3(m, sv[0])), sub(point3(m, sv[2]), point3(m, sv[0]))));
      }
      // dual: the circumcentres of the incident top simplices
      std::vector<P3> cts;
      for (int t : tops) cts.push_back(circumcenter3(m, m.simplex(t), cs.dim));
      if (cs.dim - cs.k == 1) {
        ASSERT_EQ(cts.size(), 2u);
        Y = sample_segment(cts[0], cts[1], N);
        vol_d = norm3(sub(cts[1], cts[0]));
      } else {  // order the (convex) dual polygon by angle around its vertex centroid
        const P3 axis = sub(point3(m, sv[1]), point3(m, sv[0]));
        P3 g{0, 0, 0};
        for (const P3& q : cts)
          for (int k = 0; k < 3; ++k) g[size_t(k)] += q[size_t(k)] / double(cts.size());
        P3 e1 = sub(cts[0], g);
        const P3 e2 = cross3(axis, e1);
        std::sort(cts.begin(), cts.end(), [&](const P3& a, const P3& b) {
          return std::atan2(dot3(sub(a, g), e2), dot3(sub(a, g), e1)) <
                 std::atan2(dot3(sub(b, g), e2), dot3(sub(b, g), e1));
        });
        vol_d = 0;  // signed fan from c (which may lie outside the polygon)
        for (size_t i = 0; i < cts.size(); ++i)
          vol_d += 0.5 * dot3(cross3(sub(cts[i], c), sub(cts[(i + 1) % cts.size()], c)), axis) / norm3(axis);
        vol_d = std::abs(vol_d);
        Y = sample_polygon(cts, N);
        ASSERT_EQ(int(Y.size()), N);
      }
      // keep sigma whose dual is not much larger than sigma (else every coupling costs about the same)
      double rmax = 0, smax = 0;
      for (const P3& x : X) rmax = std::max(rmax, norm3(sub(x, c)));
      for (const P3& y : Y) smax = std::max(smax, norm3(sub(y, c)));
      if (smax > 2 * rmax || rmax > 2 * smax) continue;
      const Couplings cp = couplings(X, Y, c);
      const double W_cont = (cs.dim == 2 ? 2.0 : 3.0) * E[size_t(sig)] / (vol_p * vol_d);
      worst_reduction = std::max(worst_reduction, std::abs(cp.optimal - cp.sorted_radii) / cp.optimal);
      worst_cont = std::max(worst_cont, std::abs(cp.optimal - W_cont) / W_cont);
      min_gap = std::min({min_gap, (cp.anti - cp.optimal) / cp.optimal, (cp.independent - cp.optimal) / cp.optimal});
      EXPECT_NEAR(cp.optimal, cp.sorted_radii, 1e-9 * cp.optimal) << "dim " << cs.dim << " star " << cs.k;
      // sampling error: ~1e-5 for segment/segment (midpoints), ~0.3% for the Halton samples of 2-D sets
      const double tol = cs.dim == 2 ? 1e-4 : 5e-3;
      EXPECT_NEAR(cp.optimal, W_cont, tol * W_cont) << "dim " << cs.dim << " star " << cs.k << " sigma " << sig;
      EXPECT_GT(cp.anti, cp.optimal * (1 + 2.4 * tol));  // beyond twice the sampling tolerance
      EXPECT_GT(cp.independent, cp.optimal * (1 + 2.4 * tol));
      std::printf(
          "dim %d star %d sigma %d: discrete OT %.6f sorted radii %.6f continuous %.6f anti %.6f independent %.6f\n",
          cs.dim, cs.k, sig, cp.optimal, cp.sorted_radii, W_cont, cp.anti, cp.independent);
      ++tested;
    }
    EXPECT_EQ(tested, 3);
  }
  std::printf("reduction: discrete OT vs sorted radii %.2g, vs continuous %.2g; worst other coupling +%.1f%%\n",
              worst_reduction, worst_cont, 100 * min_gap);
}
