// Accuracy of the HOT_{2,2} energies, their gradients and the weighted circumcentres in float64, against a
// high-precision reference (issue 14).
//
// The reference is written here from the paper's formulas, independently of src/: for every sub-simplex of a
// top simplex its own weighted circumcentre is solved from its equal-power system (Eq. 7: 2 (x_b - x_a).(c -
// x_a) = |x_b - x_a|^2 + w_a - w_b, plus, for a triangle in R^3, the row keeping c in its plane), the legs of
// every flag (i, j, k(, l)) are the signed distances between consecutive circumcentres measured along the unit
// direction of the new vertex orthogonal to the lower face (Appendix A), and each star is the sum over all
// (d+1)! orderings of Appendix A's monomials with the paper's coefficients. Gradients come from forward-mode
// dual numbers through the same code (the linear systems differentiated exactly: dc = A^-1 (dr - dA c)).
// It is evaluated twice:
//   * in __float128 (libquadmath, own LU with partial pivoting): the reference, ~1e-30 relative;
//   * in float64 with Eigen's PartialPivLU on every circumcentre system: the "plain backward-stable float64"
//     yardstick of issue 14.
// The library must be at least as accurate as the yardstick (within 2x its error against the reference, per
// star) on a random weighted regular triangulation with mostly outcentred simplices, in 2D and in 3D.
//
// HOT_PRECISION_REPORT=1 prints the full table (also on slivers, needles, caps and an ordinary mesh, with
// gradients and circumcentres), the one of docs/design.md.
#include <gtest/gtest.h>
#include <quadmath.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/core/geometry.hpp"
#include "test_meshes.hpp"

namespace {

using Quad = __float128;

// ---- scalars: double, __float128, and dual numbers over them --------------------------------------------

template <class S, int N>
struct Dual {
  S v{};
  std::array<S, N> d{};
  Dual() = default;
  Dual(double x) : v(x) {}  // NOLINT: constants and inputs
  Dual(Quad x) requires(std::is_same_v<S, Quad>) : v(x) {}
  friend Dual operator+(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v + b.v;
    for (int i = 0; i < N; ++i) r.d[size_t(i)] = a.d[size_t(i)] + b.d[size_t(i)];
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v - b.v;
    for (int i = 0; i < N; ++i) r.d[size_t(i)] = a.d[size_t(i)] - b.d[size_t(i)];
    return r;
  }
  friend Dual operator-(const Dual& a) {
    Dual r;
    r.v = -a.v;
    for (int i = 0; i < N; ++i) r.d[size_t(i)] = -a.d[size_t(i)];
    return r;
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v * b.v;
    for (int i = 0; i < N; ++i) r.d[size_t(i)] = a.d[size_t(i)] * b.v + a.v * b.d[size_t(i)];
    return r;
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v / b.v;
    for (int i = 0; i < N; ++i) r.d[size_t(i)] = (a.d[size_t(i)] - r.v * b.d[size_t(i)]) / b.v;
    return r;
  }
  Dual& operator+=(const Dual& b) { return *this = *this + b; }
  Dual& operator-=(const Dual& b) { return *this = *this - b; }
};

inline double sq_root(double x) { return std::sqrt(x); }
inline Quad sq_root(Quad x) { return sqrtq(x); }
template <class S, int N>
Dual<S, N> sq_root(const Dual<S, N>& a) {
  Dual<S, N> r;
  r.v = sq_root(a.v);
  for (int i = 0; i < N; ++i) r.d[size_t(i)] = a.d[size_t(i)] / (2 * r.v);
  return r;
}

template <class T>
struct ScalarOf {
  using type = T;
};
template <class S, int N>
struct ScalarOf<Dual<S, N>> {
  using type = S;
};
template <class T>
using Scalar = typename ScalarOf<T>::type;

template <class T>
Scalar<T> value(const T& x) {
  if constexpr (std::is_same_v<T, Scalar<T>>)
    return x;
  else
    return x.v;
}
template <class S>
S abs_of(S x) {
  return x < 0 ? -x : x;
}
template <class S>
bool finite(S x) {
  return abs_of(x) < S(1e300);  // false for NaN and infinities
}

// ---- the circumcentre systems: n x n solves with partial pivoting ----------------------------------------

// Factors a value matrix once and solves for several right-hand sides: Eigen's PartialPivLU in float64, an
// own LU with partial pivoting in __float128.
template <class S, int n>
struct Lu;
template <int n>
struct Lu<double, n> {
  Eigen::PartialPivLU<Eigen::Matrix<double, n, n>> lu;
  bool factor(const std::array<std::array<double, n>, n>& a) {
    Eigen::Matrix<double, n, n> m;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = a[size_t(i)][size_t(j)];
    lu.compute(m);
    return std::isfinite(lu.determinant()) && lu.determinant() != 0;
  }
  std::array<double, n> solve(const std::array<double, n>& b) const {
    Eigen::Matrix<double, n, 1> r;
    for (int i = 0; i < n; ++i) r(i) = b[size_t(i)];
    const Eigen::Matrix<double, n, 1> x = lu.solve(r);
    std::array<double, n> out;
    for (int i = 0; i < n; ++i) out[size_t(i)] = x(i);
    return out;
  }
};
template <int n>
struct Lu<Quad, n> {
  std::array<std::array<Quad, n>, n> a;
  std::array<int, n> perm;
  bool factor(const std::array<std::array<Quad, n>, n>& m) {
    a = m;
    for (int i = 0; i < n; ++i) perm[size_t(i)] = i;
    for (int k = 0; k < n; ++k) {
      int p = k;
      for (int i = k + 1; i < n; ++i)
        if (abs_of(a[size_t(i)][size_t(k)]) > abs_of(a[size_t(p)][size_t(k)])) p = i;
      if (!(abs_of(a[size_t(p)][size_t(k)]) > 0)) return false;
      std::swap(a[size_t(k)], a[size_t(p)]);
      std::swap(perm[size_t(k)], perm[size_t(p)]);
      for (int i = k + 1; i < n; ++i) {
        a[size_t(i)][size_t(k)] /= a[size_t(k)][size_t(k)];
        for (int j = k + 1; j < n; ++j) a[size_t(i)][size_t(j)] -= a[size_t(i)][size_t(k)] * a[size_t(k)][size_t(j)];
      }
    }
    return true;
  }
  std::array<Quad, n> solve(const std::array<Quad, n>& b) const {
    std::array<Quad, n> y;
    for (int i = 0; i < n; ++i) {
      y[size_t(i)] = b[size_t(perm[size_t(i)])];
      for (int j = 0; j < i; ++j) y[size_t(i)] -= a[size_t(i)][size_t(j)] * y[size_t(j)];
    }
    for (int i = n - 1; i >= 0; --i) {
      for (int j = i + 1; j < n; ++j) y[size_t(i)] -= a[size_t(i)][size_t(j)] * y[size_t(j)];
      y[size_t(i)] /= a[size_t(i)][size_t(i)];
    }
    return y;
  }
};

// Solves a x = b for T = a scalar or a dual number (the tangents by the same factorisation).
template <int n, class T>
bool solve(const std::array<std::array<T, n>, n>& a, const std::array<T, n>& b, std::array<T, n>& x) {
  using S = Scalar<T>;
  std::array<std::array<S, n>, n> av;
  std::array<S, n> bv;
  for (int i = 0; i < n; ++i) {
    bv[size_t(i)] = value(b[size_t(i)]);
    for (int j = 0; j < n; ++j) av[size_t(i)][size_t(j)] = value(a[size_t(i)][size_t(j)]);
  }
  Lu<S, n> lu;
  if (!lu.factor(av)) return false;
  const std::array<S, n> xv = lu.solve(bv);
  for (int i = 0; i < n; ++i)
    if (!finite(xv[size_t(i)])) return false;
  if constexpr (std::is_same_v<T, S>) {
    x = xv;
  } else {
    for (int i = 0; i < n; ++i) x[size_t(i)].v = xv[size_t(i)];
    constexpr int N = int(std::tuple_size_v<decltype(T{}.d)>);
    for (int t = 0; t < N; ++t) {
      std::array<S, n> r;
      for (int i = 0; i < n; ++i) {
        r[size_t(i)] = b[size_t(i)].d[size_t(t)];
        for (int j = 0; j < n; ++j) r[size_t(i)] -= a[size_t(i)][size_t(j)].d[size_t(t)] * xv[size_t(j)];
      }
      const std::array<S, n> dx = lu.solve(r);
      for (int i = 0; i < n; ++i) x[size_t(i)].d[size_t(t)] = dx[size_t(i)];
    }
  }
  return true;
}

// ---- the reference flags of one top simplex -----------------------------------------------------------

template <int D, class T>
using Pt = std::array<T, D>;
template <int D, class T>
Pt<D, T> sub(const Pt<D, T>& a, const Pt<D, T>& b) {
  Pt<D, T> r;
  for (int i = 0; i < D; ++i) r[size_t(i)] = a[size_t(i)] - b[size_t(i)];
  return r;
}
template <int D, class T>
Pt<D, T> axpy(const T& s, const Pt<D, T>& a, const Pt<D, T>& b) {  // s a + b
  Pt<D, T> r;
  for (int i = 0; i < D; ++i) r[size_t(i)] = s * a[size_t(i)] + b[size_t(i)];
  return r;
}
template <int D, class T>
T dotp(const Pt<D, T>& a, const Pt<D, T>& b) {
  T s = a[0] * b[0];
  for (int i = 1; i < D; ++i) s += a[size_t(i)] * b[size_t(i)];
  return s;
}
template <class T>
Pt<3, T> crossp(const Pt<3, T>& a, const Pt<3, T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <int D, class T>
Pt<D, T> unit(const Pt<D, T>& a) {
  const T inv = T(1.0) / sq_root(dotp<D>(a, a));
  Pt<D, T> r;
  for (int i = 0; i < D; ++i) r[size_t(i)] = inv * a[size_t(i)];
  return r;
}

// Appendix A's coefficients, written from the paper as denominators: 2D *k = sum over the flags (i,j,k) of
// d^3 h / a + d h^3 / b; 3D *k = sum over the flags (i,j,k,l) of (1/f) (H^3 h d / p + H h^3 d / q + H h d^3 / r).
constexpr int kPaper2[3][2] = {{4, 12}, {6, 6}, {12, 4}};
constexpr int kPaper3[4][4] = {{5, 12, 4, 2}, {3, 12, 4, 6}, {3, 6, 4, 12}, {5, 2, 4, 12}};
template <class T>
T inverse(int den) {  // exact to the precision of T (1/5 is not a double)
  return T(1.0) / T(double(den));
}

// All results of one top simplex with vertices x (D+1 points of R^D) and weights w.
template <int D, class T>
struct Reference {
  std::array<T, D + 1> star{};  // HOT_{2,2} of every star
  Pt<D, T> center{};            // weighted circumcentre, absolute coordinates
  std::array<Scalar<T>, D + 1> barycentric{};
  bool ok = false;
};

template <int D, class T>
Reference<D, T> reference(const std::array<Pt<D, T>, D + 1>& x, const std::array<T, D + 1>& w) {
  Reference<D, T> out;
  // coordinates relative to x_0 (the same translation every evaluation makes)
  std::array<Pt<D, T>, D + 1> X;
  for (int a = 0; a <= D; ++a) X[size_t(a)] = sub<D>(x[size_t(a)], x[0]);
  // equal-power row of (a, b): 2 (X_b - X_a).(c - X_a) = |X_b - X_a|^2 + w_a - w_b
  auto row = [&](int a, int b, std::array<T, D>& r, T& rhs) {
    const Pt<D, T> e = sub<D>(X[size_t(b)], X[size_t(a)]);
    for (int i = 0; i < D; ++i) r[size_t(i)] = T(2.0) * e[size_t(i)];
    rhs = dotp<D>(e, e) + w[size_t(a)] - w[size_t(b)];
  };
  // circumcentres of the edges (a < b), the triangles (3D: the face opposite l), the top simplex
  Pt<D, T> ce[4][4], cf[4], ct;
  for (int a = 0; a <= D; ++a)
    for (int b = a + 1; b <= D; ++b) {
      const Pt<D, T> e = sub<D>(X[size_t(b)], X[size_t(a)]);
      const T mu = (dotp<D>(e, e) + w[size_t(a)] - w[size_t(b)]) / (T(2.0) * dotp<D>(e, e));
      ce[a][b] = ce[b][a] = axpy<D>(mu, e, X[size_t(a)]);
    }
  {
    std::array<std::array<T, D>, D> A;
    std::array<T, D> r;
    for (int b = 1; b <= D; ++b) row(0, b, A[size_t(b - 1)], r[size_t(b - 1)]);
    std::array<T, D> c;
    if (!solve<D>(A, r, c)) return out;
    for (int i = 0; i < D; ++i) ct[size_t(i)] = c[size_t(i)];
  }
  if constexpr (D == 3) {
    for (int l = 0; l < 4; ++l) {
      int v[3], m = 0;
      for (int a = 0; a < 4; ++a)
        if (a != l) v[m++] = a;
      std::array<std::array<T, 3>, 3> A;
      std::array<T, 3> r;
      row(v[0], v[1], A[0], r[0]);
      row(v[0], v[2], A[1], r[1]);
      const Pt<3, T> n = crossp(sub<3>(X[size_t(v[1])], X[size_t(v[0])]), sub<3>(X[size_t(v[2])], X[size_t(v[0])]));
      A[2] = n;
      r[2] = T(0.0);
      std::array<T, 3> c;
      if (!solve<3>(A, r, c)) return out;
      cf[l] = axpy<3>(T(1.0), c, X[size_t(v[0])]);
    }
  }
  // the flags: every ordering of the vertices
  std::array<int, D + 1> p;
  for (int a = 0; a <= D; ++a) p[size_t(a)] = a;
  do {
    const int i = p[0], j = p[1], k = p[2];
    const Pt<D, T> e = unit<D>(sub<D>(X[size_t(j)], X[size_t(i)]));
    const T d = dotp<D>(sub<D>(ce[i][j], X[size_t(i)]), e);
    const Pt<D, T> bk = sub<D>(X[size_t(k)], X[size_t(i)]);
    const Pt<D, T> u = unit<D>(axpy<D>(-dotp<D>(bk, e), e, bk));
    if constexpr (D == 2) {
      const T h = dotp<2>(sub<2>(ct, ce[i][j]), u);
      for (int s = 0; s < 3; ++s)
        out.star[size_t(s)] += inverse<T>(kPaper2[s][0]) * d * d * d * h + inverse<T>(kPaper2[s][1]) * d * h * h * h;
    } else {
      const int l = p[3];
      const T h = dotp<3>(sub<3>(cf[l], ce[i][j]), u);
      Pt<3, T> n = unit<3>(crossp(sub<3>(X[size_t(j)], X[size_t(i)]), bk));
      if (value(dotp<3>(n, sub<3>(X[size_t(l)], X[size_t(i)]))) < 0)
        for (auto& c : n) c = -c;
      const T H = dotp<3>(sub<3>(ct, cf[l]), n);
      for (int s = 0; s < 4; ++s)
        out.star[size_t(s)] += inverse<T>(kPaper3[s][0]) * (inverse<T>(kPaper3[s][1]) * H * H * H * h * d +
                                                            inverse<T>(kPaper3[s][2]) * H * h * h * h * d +
                                                            inverse<T>(kPaper3[s][3]) * H * h * d * d * d);
    }
  } while (std::next_permutation(p.begin(), p.end()));
  out.center = axpy<D>(T(1.0), ct, x[0]);
  // barycentric coordinates of the circumcentre: sum_b lambda_b X_b = c_T
  {
    std::array<std::array<Scalar<T>, D>, D> A;
    std::array<Scalar<T>, D> r;
    for (int i = 0; i < D; ++i) {
      r[size_t(i)] = value(ct[size_t(i)]);
      for (int b = 1; b <= D; ++b) A[size_t(i)][size_t(b - 1)] = value(X[size_t(b)][size_t(i)]);
    }
    std::array<Scalar<T>, D> lambda;
    if (!solve<D>(A, r, lambda)) return out;
    Scalar<T> sum = 0;
    for (int b = 1; b <= D; ++b) sum += out.barycentric[size_t(b)] = lambda[size_t(b - 1)];
    out.barycentric[0] = Scalar<T>(1.0) - sum;
  }
  out.ok = true;
  return out;
}

// ---- a whole mesh: per simplex energies, mesh gradients and circumcentres, in one precision --------------

struct Evaluation {
  std::array<std::vector<double>, 4> simplex_energy;  // per star, per top simplex
  std::array<double, 4> energy{};                     // per star, the total
  std::array<std::vector<double>, 4> grad_x, grad_w;  // per star, gathered per vertex
  std::vector<double> centers;                        // per top simplex
  int outcentred = 0, bad = 0;
};

// S: double (the PartialPivLU yardstick) or Quad (the reference). Sums in S.
template <class S>
Evaluation evaluate_reference(const hot::Mesh& mesh, bool gradients) {
  const int d = mesh.dim, n = mesh.num_vertices(), m = mesh.num_simplices();
  Evaluation ev;
  std::array<std::vector<S>, 4> gx, gw;
  std::array<S, 4> total{};
  for (int k = 0; k <= d; ++k) {
    ev.simplex_energy[size_t(k)].assign(size_t(m), 0.0);
    gx[size_t(k)].assign(size_t(n) * size_t(d), S(0.0));
    gw[size_t(k)].assign(size_t(n), S(0.0));
  }
  ev.centers.assign(size_t(m) * size_t(d), 0.0);
  auto run = [&]<int D>() {
    constexpr int NV = (D + 1) * (D + 1);  // D+1 points of D coordinates, D+1 weights
    for (int t = 0; t < m; ++t) {
      const int* v = mesh.simplex(t);
      auto load = [&]<class T>(std::array<Pt<D, T>, D + 1>& x, std::array<T, D + 1>& w) {
        for (int a = 0; a <= D; ++a) {
          for (int i = 0; i < D; ++i) x[size_t(a)][size_t(i)] = T(mesh.point(v[a])[i]);
          w[size_t(a)] = T(hot_test::weight_of(mesh, v[a]));
        }
      };
      auto record = [&](const auto& r) {
        for (int i = 0; i < D; ++i) ev.centers[size_t(t) * D + size_t(i)] = double(value(r.center[size_t(i)]));
        ev.outcentred += *std::min_element(r.barycentric.begin(), r.barycentric.end()) < 0;
        for (int k = 0; k <= D; ++k) {
          const S e = value(r.star[size_t(k)]);
          ev.simplex_energy[size_t(k)][size_t(t)] = double(e);
          total[size_t(k)] += e;
        }
      };
      if (!gradients) {
        std::array<Pt<D, S>, D + 1> x;
        std::array<S, D + 1> w;
        load(x, w);
        const auto r = reference<D, S>(x, w);
        if (!r.ok) {
          ++ev.bad;
          continue;
        }
        record(r);
        continue;
      }
      using T = Dual<S, NV>;
      std::array<Pt<D, T>, D + 1> x;
      std::array<T, D + 1> w;
      load(x, w);
      for (int a = 0; a <= D; ++a) {
        for (int i = 0; i < D; ++i) x[size_t(a)][size_t(i)].d[size_t(a * D + i)] = 1;
        w[size_t(a)].d[size_t((D + 1) * D + a)] = 1;
      }
      const auto r = reference<D, T>(x, w);
      if (!r.ok) {
        ++ev.bad;
        continue;
      }
      record(r);
      for (int k = 0; k <= D; ++k)
        for (int a = 0; a <= D; ++a) {
          for (int i = 0; i < D; ++i)
            gx[size_t(k)][size_t(v[a]) * D + size_t(i)] += r.star[size_t(k)].d[size_t(a * D + i)];
          gw[size_t(k)][size_t(v[a])] += r.star[size_t(k)].d[size_t((D + 1) * D + a)];
        }
    }
  };
  if (d == 2)
    run.template operator()<2>();
  else
    run.template operator()<3>();
  for (int k = 0; k <= d; ++k) {
    ev.energy[size_t(k)] = double(total[size_t(k)]);
    if (!gradients) continue;
    for (const S& g : gx[size_t(k)]) ev.grad_x[size_t(k)].push_back(double(g));
    for (const S& g : gw[size_t(k)]) ev.grad_w[size_t(k)].push_back(double(g));
  }
  return ev;
}

// The library: mesh energies and gradients (the packed kernels in 3D), per simplex energies (the one-simplex
// function), the weighted circumcentres.
Evaluation evaluate_library(const hot::Mesh& mesh, bool gradients) {
  const int d = mesh.dim, m = mesh.num_simplices();
  Evaluation ev;
  for (int k = 0; k <= d; ++k) {
    hot::EnergyOptions opt;
    opt.grad_positions = opt.grad_weights = gradients;
    const hot::EnergyResult r = hot::hot22_energy(mesh, hot::StarMix::single(k), opt);
    ev.energy[size_t(k)] = r.energy;
    ev.grad_x[size_t(k)] = r.grad_positions;
    ev.grad_w[size_t(k)] = r.grad_weights;
    const auto coef = hot::hot22_coefficients(d, k);
    for (int t = 0; t < m; ++t) {
      double pts[12], w[4];
      for (int a = 0; a <= d; ++a) {
        std::copy_n(mesh.point(mesh.simplex(t)[a]), d, pts + a * d);
        w[a] = hot_test::weight_of(mesh, mesh.simplex(t)[a]);
      }
      ev.simplex_energy[size_t(k)].push_back(hot::hot22_simplex_energy(d, d, pts, w, coef, nullptr, nullptr));
    }
  }
  ev.centers = hot::weighted_circumcenters(mesh);
  return ev;
}

// ---- errors against the reference ---------------------------------------------------------------------

struct Errors {
  std::array<double, 4> total{};             // |E - E_ref| / |E_ref| per star
  std::array<double, 4> simplex{};           // sum_T |E_T - E_ref,T| / sum_T |E_ref,T| per star
  std::array<double, 4> grad_x{}, grad_w{};  // |g - g_ref|_2 / |g_ref|_2 per star
  double center_mean = 0, center_max = 0;    // |c - c_ref| / |c_ref - x_0| over the top simplices
};

double norm_error(const std::vector<double>& a, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    num += (a[i] - ref[i]) * (a[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return std::sqrt(num / den);
}

Errors errors(const hot::Mesh& mesh, const Evaluation& ev, const Evaluation& ref, bool gradients) {
  const int d = mesh.dim, m = mesh.num_simplices();
  Errors e;
  for (int k = 0; k <= d; ++k) {
    e.total[size_t(k)] = std::abs(ev.energy[size_t(k)] - ref.energy[size_t(k)]) / std::abs(ref.energy[size_t(k)]);
    double num = 0, den = 0;
    for (int t = 0; t < m; ++t) {
      num += std::abs(ev.simplex_energy[size_t(k)][size_t(t)] - ref.simplex_energy[size_t(k)][size_t(t)]);
      den += std::abs(ref.simplex_energy[size_t(k)][size_t(t)]);
    }
    e.simplex[size_t(k)] = num / den;
    if (gradients) {
      e.grad_x[size_t(k)] = norm_error(ev.grad_x[size_t(k)], ref.grad_x[size_t(k)]);
      e.grad_w[size_t(k)] = norm_error(ev.grad_w[size_t(k)], ref.grad_w[size_t(k)]);
    }
  }
  for (int t = 0; t < m; ++t) {
    double num = 0, den = 0;
    for (int i = 0; i < d; ++i) {
      const double c = ev.centers[size_t(t * d + i)], r = ref.centers[size_t(t * d + i)];
      num += (c - r) * (c - r);
      den += (r - mesh.point(mesh.simplex(t)[0])[i]) * (r - mesh.point(mesh.simplex(t)[0])[i]);
    }
    const double rel = std::sqrt(num / den);
    e.center_mean += rel / m;
    e.center_max = std::max(e.center_max, rel);
  }
  return e;
}

struct Comparison {
  std::string name;
  int simplices = 0, outcentred = 0;
  Errors ours, lu;
};

Comparison compare(const std::string& name, const hot::Mesh& mesh, bool gradients) {
  const Evaluation ref = evaluate_reference<Quad>(mesh, gradients);
  const Evaluation lu = evaluate_reference<double>(mesh, gradients);
  const Evaluation ours = evaluate_library(mesh, gradients);
  EXPECT_EQ(ref.bad, 0) << name;
  EXPECT_EQ(lu.bad, 0) << name;
  return {name, mesh.num_simplices(), ref.outcentred, errors(mesh, ours, ref, gradients),
          errors(mesh, lu, ref, gradients)};
}

void print(const Comparison& c, int dim, bool gradients) {
  std::printf("%s: %d simplices, %.0f%% outcentred\n", c.name.c_str(), c.simplices, 100.0 * c.outcentred / c.simplices);
  std::printf("  %-5s %-22s %-22s %-22s %-22s\n", "star", "energy (ours / LU)", "per simplex", "grad x", "grad w");
  for (int k = 0; k <= dim; ++k) {
    std::printf("  *%-4d %9.2e / %9.2e  %9.2e / %9.2e", k, c.ours.total[size_t(k)], c.lu.total[size_t(k)],
                c.ours.simplex[size_t(k)], c.lu.simplex[size_t(k)]);
    if (gradients)
      std::printf("  %9.2e / %9.2e  %9.2e / %9.2e", c.ours.grad_x[size_t(k)], c.lu.grad_x[size_t(k)],
                  c.ours.grad_w[size_t(k)], c.lu.grad_w[size_t(k)]);
    std::printf("\n");
  }
  std::printf("  circumcentres: mean %9.2e / %9.2e, max %9.2e / %9.2e\n", c.ours.center_mean, c.lu.center_mean,
              c.ours.center_max, c.lu.center_max);
}

bool report() {
  const char* r = std::getenv("HOT_PRECISION_REPORT");
  return r && *r && std::string(r) != "0";
}

// ---- the meshes ---------------------------------------------------------------------------------------

// Random points in the unit square / cube with weights uniform in [-amp h^2, amp h^2] (h the mean spacing),
// their regular triangulation (gift wrapping, checked: tests/test_meshes.hpp); hidden points are in no simplex.
hot::Mesh random_weighted_regular(int dim, int n, double amp, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), uw(-1, 1);
  const double h = std::pow(double(n), -1.0 / dim);
  std::vector<double> pos(size_t(n) * size_t(dim)), w(static_cast<size_t>(n));
  for (double& x : pos) x = u(rng);
  for (double& x : w) x = amp * h * h * uw(rng);
  return hot_test::regular(dim, pos, w).mesh;
}

// copies of each shape (dim+1 points of R^dim, unit size), each rotated at random, scaled to `size`, placed at a
// random point of the unit square / cube with weights uniform in [-amp size^2, amp size^2]: a mesh of
// separate simplices.
hot::Mesh shape_set(int dim, const std::vector<std::vector<double>>& shapes, int copies, double size, double amp,
                    unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), uw(-1, 1);
  std::normal_distribution<double> g(0, 1);
  hot::Mesh m;
  m.dim = m.ambient_dim = dim;
  for (const auto& shape : shapes)
    for (int c = 0; c < copies; ++c) {
      Eigen::MatrixXd A(dim, dim);
      for (int i = 0; i < dim * dim; ++i) A.data()[i] = g(rng);
      const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
      Eigen::VectorXd shift(dim);
      for (int i = 0; i < dim; ++i) shift(i) = u(rng);
      const int base = m.num_vertices();
      for (int a = 0; a <= dim; ++a) {
        const Eigen::VectorXd y = size * (Q * Eigen::Map<const Eigen::VectorXd>(shape.data() + a * dim, dim)) + shift;
        for (int i = 0; i < dim; ++i) m.positions.push_back(y(i));
        m.weights.push_back(amp * size * size * uw(rng));
        m.simplices.push_back(base + a);
      }
    }
  hot_test::orient(m);
  return m;
}

// Slivers (four nearly cocircular points), needles (three points close together) and caps (a vertex close to
// the opposite facet), with relative thickness eps.
hot::Mesh bad_tetrahedra(double eps, unsigned seed) {
  const std::vector<std::vector<double>> shapes{
      {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, eps},                 // sliver
      {0, 0, 0, 1, 0, 0, 1, eps, 0, 1, 0, eps},               // needle
      {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, eps},             // cap
      {0, 0, 0, 1, 0, 0, 0.5, eps, 0, 0.5, 0.2 * eps, eps}};  // wedge: needle and cap at once
  return shape_set(3, shapes, 100, 0.05, 0.3, seed);
}
hot::Mesh bad_triangles(double eps, unsigned seed) {
  const std::vector<std::vector<double>> shapes{{0, 0, 1, 0, 1, eps},     // needle (one short edge)
                                                {0, 0, 1, 0, 0.5, eps}};  // cap (an angle near 180 degrees)
  return shape_set(2, shapes, 200, 0.05, 0.3, seed);
}

}  // namespace

// The must-show tests of issue 14: the library's energies (mesh totals, and simplex by simplex) are within 2x
// the error of the pivoted-LU float64 evaluation against the __float128 reference, for every star (plus a floor
// of 64 ulps for errors at the level of rounding, where the comparison is noise).
constexpr double kFloor = 64 * 2.220446049250313e-16;

void expect_as_accurate(const Comparison& c, int dim, bool gradients) {
  for (int k = 0; k <= dim; ++k) {
    EXPECT_LE(c.ours.total[size_t(k)], 2 * c.lu.total[size_t(k)] + kFloor) << c.name << " energy *" << k;
    EXPECT_LE(c.ours.simplex[size_t(k)], 2 * c.lu.simplex[size_t(k)] + kFloor) << c.name << " per simplex *" << k;
    if (!gradients) continue;
    EXPECT_LE(c.ours.grad_x[size_t(k)], 2 * c.lu.grad_x[size_t(k)] + kFloor) << c.name << " position gradient *" << k;
    EXPECT_LE(c.ours.grad_w[size_t(k)], 2 * c.lu.grad_w[size_t(k)] + kFloor) << c.name << " weight gradient *" << k;
  }
  EXPECT_LE(c.ours.center_mean, 2 * c.lu.center_mean + kFloor) << c.name << " circumcentres";
}

TEST(Precision, Regular3dMostlyOutcentredIsAsAccurateAsPivotedLu) {
  const Comparison c = compare("regular3d", random_weighted_regular(3, 300, 1.0, 14), false);
  print(c, 3, false);
  EXPECT_GE(c.outcentred, 0.6 * c.simplices);
  expect_as_accurate(c, 3, false);
}

TEST(Precision, Regular2dMostlyOutcentredIsAsAccurateAsPivotedLu) {
  const Comparison c = compare("regular2d", random_weighted_regular(2, 2000, 10.0, 15), false);
  print(c, 2, false);
  EXPECT_GE(c.outcentred, 0.6 * c.simplices);
  expect_as_accurate(c, 2, false);
}

// The same with the gradients in every position and weight (dual numbers through the reference), on smaller
// meshes.
TEST(Precision, GradientsOnAMostlyOutcentred3dMeshAreAsAccurateAsPivotedLu) {
  const Comparison c = compare("regular3d", random_weighted_regular(3, 70, 1.0, 24), true);
  print(c, 3, true);
  EXPECT_GE(c.outcentred, 0.6 * c.simplices);
  expect_as_accurate(c, 3, true);
}

TEST(Precision, GradientsOnAMostlyOutcentred2dMeshAreAsAccurateAsPivotedLu) {
  const Comparison c = compare("regular2d", random_weighted_regular(2, 1000, 10.0, 25), true);
  print(c, 2, true);
  EXPECT_GE(c.outcentred, 0.6 * c.simplices);
  expect_as_accurate(c, 2, true);
}

// Slivers, needles and caps: as accurate as the pivoted solve down to a relative thickness of 1e-6.
TEST(Precision, SliversNeedlesAndCapsAreAsAccurateAsPivotedLu) {
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    const Comparison c3 = compare("tetrahedra eps " + std::to_string(eps), bad_tetrahedra(eps, 16), false);
    print(c3, 3, false);
    expect_as_accurate(c3, 3, false);
    const Comparison c2 = compare("triangles eps " + std::to_string(eps), bad_triangles(eps, 17), false);
    print(c2, 2, false);
    expect_as_accurate(c2, 2, false);
  }
}

// The table of docs/design.md (HOT_PRECISION_REPORT=1; ~1 min): every mesh, with gradients and circumcentres.
TEST(Precision, Report) {
  if (!report()) GTEST_SKIP() << "set HOT_PRECISION_REPORT=1 to print the accuracy table";
  struct Case {
    std::string name;
    hot::Mesh mesh;
  };
  std::vector<Case> cases;
  cases.push_back({"(a) regular3d, 300 points, weights +-1.0 h^2", random_weighted_regular(3, 300, 1.0, 14)});
  cases.push_back({"(b) regular2d, 2000 points, weights +-10 h^2", random_weighted_regular(2, 2000, 10.0, 15)});
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    cases.push_back({"(c) slivers/needles/caps/wedges eps " + std::to_string(eps), bad_tetrahedra(eps, 16)});
    cases.push_back({"(c) needle/cap triangles eps " + std::to_string(eps), bad_triangles(eps, 17)});
  }
  cases.push_back({"(d) perturbed grid 3d", hot_test::perturbed_grid_3d(6, 0.3, 0.1, 18)});
  cases.push_back({"(d) perturbed grid 2d", hot_test::perturbed_grid_2d(30, 30, 0.3, 0.1, 19)});
  for (const auto& c : cases) print(compare(c.name, c.mesh, true), c.mesh.dim, true);
}
