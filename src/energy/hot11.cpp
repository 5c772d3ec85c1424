// HOT_{1,1} energies of *0 and *d (Appendix B) with analytic gradients.
//
// Canonical costs. 2D (Appendix B): W(a,b) = [ab sqrt(a^2+b^2) + a^3 asinh(b/a)]/6 with
//   dW/da = [b sqrt(a^2+b^2) + 3a^2 asinh(b/a)]/6, dW/db = a sqrt(a^2+b^2)/3.
// 3D: scaling x = a u, y = b u v, z = c u v w reduces the triple integral exactly to
//   W = (ab/12) int_0^c [(a^2+b^2+z^2)^{3/2} - a^3] / (b^2+z^2) dz,
// whose antiderivative (split (l^2+z^2)^{3/2}/(b^2+z^2) = sqrt(l^2+z^2) (1 + a^2/(b^2+z^2)), l^2 = a^2+b^2,
// and int dz/((b^2+z^2) sqrt(l^2+z^2)) = atan(az/(b sqrt(l^2+z^2)))/(ab)) gives
//   W = [abcR + ab(3a^2+b^2) asinh(c/l)]/24 + (a^4/12)[atan(ac/(bR)) - atan(c/b)],  R^2 = l^2 + c^2,
// evaluated with the arctangent difference folded into one arctangent (no 0/0 at b = 0):
//   atan(ac/(bR)) - atan(c/b) = -atan(bc(b^2+c^2) / ((a+R)(b^2 R + a c^2))).
// Its gradient is the exact derivative of that expression (forward-mode dual numbers); in particular
//   dW/dc = ab (R^2 + aR + a^2) / (12 (R + a)),  and a W_a + b W_b + c W_c = 4 W (degree-4 homogeneity).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "../geometry/flag_geometry.hpp"
#include "simplex_sum.hpp"
#include "hot/error.hpp"
#include "hot/hot11.hpp"

namespace hot {

namespace {

// Forward-mode dual number with three partials.
struct Dual {
  double v;
  std::array<double, 3> g{};
};
Dual var(double v, int i) {
  Dual d{v};
  d.g[size_t(i)] = 1;
  return d;
}
Dual operator+(const Dual& a, const Dual& b) {
  Dual r{a.v + b.v};
  for (int i = 0; i < 3; ++i) r.g[size_t(i)] = a.g[size_t(i)] + b.g[size_t(i)];
  return r;
}
Dual operator-(const Dual& a, const Dual& b) {
  Dual r{a.v - b.v};
  for (int i = 0; i < 3; ++i) r.g[size_t(i)] = a.g[size_t(i)] - b.g[size_t(i)];
  return r;
}
Dual operator*(const Dual& a, const Dual& b) {
  Dual r{a.v * b.v};
  for (int i = 0; i < 3; ++i) r.g[size_t(i)] = a.g[size_t(i)] * b.v + a.v * b.g[size_t(i)];
  return r;
}
Dual operator*(double s, const Dual& a) {
  Dual r{s * a.v};
  for (int i = 0; i < 3; ++i) r.g[size_t(i)] = s * a.g[size_t(i)];
  return r;
}
Dual operator/(const Dual& a, const Dual& b) {
  Dual r{a.v / b.v};
  for (int i = 0; i < 3; ++i) r.g[size_t(i)] = (a.g[size_t(i)] - r.v * b.g[size_t(i)]) / b.v;
  return r;
}
Dual chain(double v, double dv, const Dual& a) {
  Dual r{v};
  for (int i = 0; i < 3; ++i) r.g[size_t(i)] = dv * a.g[size_t(i)];
  return r;
}
Dual sqrt(const Dual& a) {
  const double s = std::sqrt(a.v);
  return chain(s, 0.5 / s, a);
}
Dual asinh(const Dual& a) { return chain(std::asinh(a.v), 1 / std::sqrt(1 + a.v * a.v), a); }
Dual atan(const Dual& a) { return chain(std::atan(a.v), 1 / (1 + a.v * a.v), a); }

}  // namespace

double hot11_triangle_cost(double a, double b, double* dw_da, double* dw_db) {
  const double R = std::sqrt(a * a + b * b);
  if (!(a > 0) || !(b > 0)) {  // a zero leg: W = 0, the limits of the derivatives
    if (dw_da) *dw_da = b * b / 6;
    if (dw_db) *dw_db = a * a / 3;
    return 0;
  }
  const double as = std::asinh(b / a);
  if (dw_da) *dw_da = (b * R + 3 * a * a * as) / 6;
  if (dw_db) *dw_db = a * R / 3;
  return (a * b * R + a * a * a * as) / 6;
}

double hot11_tet_cost(double a, double b, double c, double* grad) {
  const int zeros = int(!(a > 0)) + int(!(b > 0)) + int(!(c > 0));
  if (zeros >= 2) {  // W and its gradient vanish (W_x is O(product of the two other legs))
    if (grad) grad[0] = grad[1] = grad[2] = 0;
    return 0;
  }
  const Dual A = var(a, 0), B = var(b, 1), C = var(c, 2);
  const Dual aa = A * A, bb = B * B, cc = C * C;
  const Dual l = sqrt(aa + bb), R = sqrt(aa + bb + cc);
  const Dual t = atan((B * C * (bb + cc)) / ((A + R) * (bb * R + A * cc)));
  const Dual W = (1.0 / 24) * (A * B * C * R + A * B * (3.0 * aa + bb) * asinh(C / l)) - (1.0 / 12) * (aa * aa * t);
  if (grad)
    for (int i = 0; i < 3; ++i) grad[i] = W.g[size_t(i)];
  return W.v;
}

namespace {

inline double sgn(double x) { return x < 0 ? -1.0 : 1.0; }

// Signed piece cost with its legs in order from the corner p, and the derivatives in the signed legs.
inline double piece2(double l0, double l1, double& g0, double& g1) {
  const double s0 = sgn(l0), s1 = sgn(l1);
  double w0, w1;
  const double W = hot11_triangle_cost(std::abs(l0), std::abs(l1), &w0, &w1);
  g0 = s1 * w0;  // d/dl0 [s0 s1 W(|l0|, |l1|)] = s1 W_0
  g1 = s0 * w1;
  return s0 * s1 * W;
}
inline double piece3(double l0, double l1, double l2, double& g0, double& g1, double& g2) {
  const double s0 = sgn(l0), s1 = sgn(l1), s2 = sgn(l2);
  double w[3];
  const double W = hot11_tet_cost(std::abs(l0), std::abs(l1), std::abs(l2), w);
  g0 = s1 * s2 * w[0];
  g1 = s0 * s2 * w[1];
  g2 = s0 * s1 * w[2];
  return s0 * s1 * s2 * W;
}

// Energy of one full-dimensional simplex from its flags; adjoints into gP (positions) and gw (weights).
// dual = false: *0 (corner x_i, legs d, h, H); dual = true: *d (corner c_T, legs H, h, d).
template <int D>
double flag_energy11(const detail::SimplexFlags<D>& f, bool dual, std::array<detail::Vec<D>, D + 1>* gP, double* gw,
                     unsigned ghost) {
  using V = detail::Vec<D>;
  double energy = 0;
  std::array<double, detail::SimplexFlags<D>::E> bar_d{}, bar_L{};  // per edge: d/d(d_p) - d/d(d_q), d/dL (+d/d(d_q))
  V gc{};
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) {
      const auto& g = f.eh[size_t(e)];
      if ((ghost >> g.t & 1u) && g.h < 0) continue;  // ghost dual vertex on top of c_T: no contribution
      const double h = g.h, L = f.L[size_t(e)], dp = f.dp[size_t(e)], dq = L - dp;
      double gdp, gdq, ghp, ghq;
      if (!dual)
        energy += piece2(dp, h, gdp, ghp) + piece2(dq, h, gdq, ghq);
      else
        energy += piece2(h, dp, ghp, gdp) + piece2(h, dq, ghq, gdq);
      if (gP) {
        bar_d[size_t(e)] += gdp - gdq;
        bar_L[size_t(e)] += gdq;
        f.adjoint_height(g, ghp + ghq, *gP, gc);
      }
    }
  } else {
    for (int a = 0; a < 4; ++a) {
      const auto& face = f.fh[size_t(a)];
      if ((ghost >> a & 1u) && face.H < 0) continue;  // ghost dual vertex on top of c_T: no contribution
      const double H = face.H;
      double bar_H = 0;
      for (int s = 0; s < 3; ++s) {
        const auto& g = f.eh[size_t(3 * a + s)];
        const int e = g.edge;
        const double h = g.h, L = f.L[size_t(e)], dp = f.dp[size_t(e)], dq = L - dp;
        double gdp, gdq, ghp, ghq, gHp, gHq;
        if (!dual)
          energy += piece3(dp, h, H, gdp, ghp, gHp) + piece3(dq, h, H, gdq, ghq, gHq);
        else
          energy += piece3(H, h, dp, gHp, ghp, gdp) + piece3(H, h, dq, gHq, ghq, gdq);
        if (gP) {
          bar_H += gHp + gHq;
          bar_d[size_t(e)] += gdp - gdq;
          bar_L[size_t(e)] += gdq;
          f.adjoint_height(g, ghp + ghq, *gP, gc);
        }
      }
      if (gP) f.adjoint_face(face, bar_H, *gP, gc);
    }
  }
  if (gP) {
    for (int e = 0; e < f.E; ++e) f.adjoint_edge(e, bar_d[size_t(e)], bar_L[size_t(e)], *gP, gc);
    f.chain_center(gc, *gP, gw);
  }
  return energy;
}

double simplex_energy11(int dim, int ambient, const double* points, const double* weights, bool dual,
                        double* grad_points, double* grad_weights, unsigned ghost_facets) {
  return detail::evaluate_flags(dim, ambient, points, weights, grad_points, grad_weights,
                                [&]<int D>(const detail::SimplexFlags<D>& f, std::array<detail::Vec<D>, D + 1>* gP,
                                           double* gw) { return flag_energy11<D>(f, dual, gP, gw, ghost_facets); });
}

bool star_is_dual(int dim, int star) {
  if (dim != 2 && dim != 3) throw Error("HOT_{1,1}: no simplices of dimension " + std::to_string(dim));
  if (star == 0) return false;
  if (star == dim) return true;
  throw Error("HOT_{1,1}: star *" + std::to_string(star) + " in dimension " + std::to_string(dim) +
              " is not available (only *0 and *" + std::to_string(dim) + ")");
}



}  // namespace

double hot11_simplex_energy(int dim, int ambient, const double* points, const double* weights, int star,
                            double* grad_points, double* grad_weights) {
  const bool dual = star_is_dual(dim, star);
  return simplex_energy11(dim, ambient, points, weights, dual, grad_points, grad_weights, 0u);
}

EnergyResult hot11_energy(const Mesh& mesh, int star, const EnergyOptions& options) {
  const int d = mesh.dim, amb = mesh.ambient_dim;
  const bool dual = star_is_dual(d, star);
  return detail::sum_over_simplices(mesh, options, "HOT_{1,1} energy",
                                    [&](const double* pts, const double* w, double* gp, double* gw, unsigned ghost) {
                                      return simplex_energy11(d, amb, pts, w, dual, gp, gw, ghost);
                                    });
}

}  // namespace hot
