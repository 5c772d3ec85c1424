// The 1-D radial transport of the middle-star HOT_{1,1} energies (include/hot/core/hot11.hpp).
//
// Both radial distributions are taken with the |density| convention: F(s) = int_0^s |g| / int |g|, g the
// signed radial density of the signed pieces. W1 = int_0^1 sqrt(F^-1(t)^2 + G^-1(t)^2) dt.
//
// segments/segments: both quantile functions are piecewise linear in t; on every interval between the
//   merged breakpoints the cost is (t_b - t_a) J(A, B), J the mean distance to the origin along the segment
//   A -> B of the (r, s) plane, in closed form. Gradient: d/dtheta int c = int (c_r dF^-1 + c_s dG^-1) dt with
//   dF^-1 = -dF/f (implicit differentiation), which is linear in t on each interval, so it is exactly
//   (t_b - t_a) (J_A . dA + J_B . dB) with the one-sided derivatives of the quantiles at the interval ends.
// triangles/segments: integrate in the variable s of the triangle side, t = F(s):
//   W1 = int c(G^-1(F(s)), s) f(s) ds,   dW1 = int [c_r dG^-1(F(s)) f(s) - c_s dF(s)] ds
//   (the second form needs no division by the density, so zeros of f are harmless). s is split at every
//   breakpoint of F (a, R of each piece), at the zeros of its signed density and at the preimages of G's
//   breakpoints. On each piece the integrand is analytic up to its ends except for sqrt(s - a) right after a
//   triangle's first breakpoint a, removed by s = a + v^2 (v linear in u); everywhere else s is linear in u.
//   Pieces are cut into Gauss-Legendre panels (10 nodes) no longer than half the distance of their start
//   to the nearest complex singularity: the cost's branch points (|(s, y)| / |d(s, y)/ds| along the path),
//   the previous breakpoint's sqrt(s - a'), and in v the points s = 0, -a. Measured: <= 1e-11 relative
//   against 32 nodes on random balls incl. boundary slivers, ~1e-12 value noise across knot-structure
//   changes (so central finite differences need steps >= 1e-5).
// Zeros of the signed density (folded dual polygons) are found by monotone bounds on sum sign * arc angle
// and regula falsi; |density| makes them kinks, knots of the integration.
#include "hot11_transport.hpp"
#include "hot/core/dec.hpp"
#include "hot/core/error.hpp"

#include <string>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <limits>
#include <stdexcept>

namespace hot::detail {

namespace {

inline double sgn(double x) { return x < 0 ? -1.0 : 1.0; }

// Gauss-Legendre rules on [0, 1] (hot/core/dec.hpp).
inline const LineQuadrature& gauss(int n) { return gauss_legendre(n); }

// Angle of the arc of radius s inside the right triangle (a, b) at the centre: th (s <= a),
// th - atan(q/a) (a < s < R), 0 beyond; written without cancellation near s = R.
inline double arc_angle(double a, double b, double th, double R, double s) {
  if (s <= a) return th;
  if (s >= R) return 0;
  const double q = std::sqrt((s - a) * (s + a));
  return std::atan2((R - s) * (R + s) * a / (b + q), a * a + b * q);
}

// Mass A(s), density A'(s) and dA/da, dA/db at fixed s of one right triangle (unsigned legs).
inline double tri_eval(double a, double b, double th, double R, double s, double& dens, double* Aa, double* Ab) {
  if (s >= R) {
    dens = 0;
    if (Aa) *Aa = 0.5 * b, *Ab = 0.5 * a;
    return 0.5 * a * b;
  }
  const double R2 = R * R, s2 = s * s;
  if (s <= a) {
    dens = s * th;
    if (Aa) *Aa = -s2 * b / (2 * R2), *Ab = s2 * a / (2 * R2);
    return 0.5 * s2 * th;
  }
  const double q = std::sqrt((s - a) * (s + a));
  const double phi = std::atan2((R - s) * (R + s) * a / (b + q), a * a + b * q);
  dens = s * phi;
  if (Aa) *Aa = q - s2 * b / (2 * R2), *Ab = s2 * a / (2 * R2);
  return 0.5 * (a * q + s2 * phi);
}

}  // namespace

double radial_total(const RadialSpan& m) {
  double v = 0;
  for (int j = 0; j < m.count; ++j) v += m.triangles ? 0.5 * m.legs[2 * j] * m.legs[2 * j + 1] : m.legs[j];
  return v;
}

double radial_mass(const RadialSpan& m, double s) {
  double v = 0;
  for (int j = 0; j < m.count; ++j) {
    if (!m.triangles) {
      v += sgn(m.legs[j]) * std::min(s, std::abs(m.legs[j]));
      continue;
    }
    const double l0 = m.legs[2 * j], l1 = m.legs[2 * j + 1], a = std::abs(l0), b = std::abs(l1);
    double dens;
    v += sgn(l0) * sgn(l1) * tri_eval(a, b, std::atan2(b, a), std::hypot(a, b), s, dens, nullptr, nullptr);
  }
  return v;
}

// ---- J(A, B) ------------------------------------------------------------------------------------------

double path_cost(double r0, double r1, double s0, double s1, double* grad) {
  const double er = r1 - r0, es = s1 - s0, l = std::hypot(er, es);
  const double nA = std::hypot(r0, s0), nB = std::hypot(r1, s1);
  if (!(l > 0.05 * nA)) {  // short segment far from the origin (or A = B): analytic integrand, 8-point GL
    if (nA == 0 && nB == 0) {
      if (grad) grad[0] = grad[1] = grad[2] = grad[3] = 0;
      return 0;
    }
    const LineQuadrature& g = gauss(8);
    double J = 0, gA[2] = {0, 0}, gB[2] = {0, 0};
    for (size_t q = 0; q < g.x.size(); ++q) {
      const double u = g.x[q], pr = r0 + u * er, ps = s0 + u * es, np = std::hypot(pr, ps);
      J += g.w[q] * np;
      if (grad) {
        const double wr = g.w[q] * pr / np, ws = g.w[q] * ps / np;
        gA[0] += (1 - u) * wr, gA[1] += (1 - u) * ws;
        gB[0] += u * wr, gB[1] += u * ws;
      }
    }
    if (grad) grad[0] = gA[0], grad[1] = gB[0], grad[2] = gA[1], grad[3] = gB[1];
    return J;
  }
  // x(tau) = A + tau e, tau in [0, l]; w = x.e = tau - tau0, D = distance of the line to the origin.
  const double e0 = er / l, e1 = es / l;
  const double w0 = r0 * e0 + s0 * e1, w1 = r1 * e0 + s1 * e1;
  const double p0 = r0 - w0 * e0, p1 = s0 - w0 * e1;  // A_perp
  const double D = std::abs(r0 * e1 - s0 * e0);
  double I0 = 0;  // int dtau / |x| = asinh(w1/D) - asinh(w0/D)
  if (D > 0) {
    if (w0 >= 0)
      I0 = std::log1p((l + nB - nA) / (w0 + nA));
    else if (w1 <= 0)
      I0 = std::log1p((l + nB - nA) / (nB - w1));
    else
      I0 = std::asinh(w1 / D) + std::asinh(-w0 / D);
  }
  const double K = 0.5 * (w1 * nB - w0 * nA + D * D * I0);  // int |x| dtau
  const double J = K / l;
  if (grad) {
    const double I1 = nB - nA, I2 = K - D * D * I0, tau0 = -w0;
    // int x/|x| = e I1 + A_perp I0;  int tau x/|x| = e (I2 + tau0 I1) + A_perp (I1 + tau0 I0)
    const double v0r = e0 * I1 + p0 * I0, v0s = e1 * I1 + p1 * I0;
    const double c1 = I2 + tau0 * I1, c2 = I1 + tau0 * I0;
    const double gBr = (e0 * c1 + p0 * c2) / (l * l), gBs = (e1 * c1 + p1 * c2) / (l * l);
    grad[0] = v0r / l - gBr;
    grad[1] = gBr;
    grad[2] = v0s / l - gBs;
    grad[3] = gBs;
  }
  return J;
}

// ---- segment distributions ---------------------------------------------------------------------------

void SegmentDistribution::build(const double* legs, int count) {
  n = count;
  order.resize(size_t(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int p, int q) { return std::abs(legs[p]) < std::abs(legs[q]); });
  y.assign(size_t(n) + 1, 0.0);
  g.assign(size_t(n), 0.0);
  T.assign(size_t(n) + 1, 0.0);
  pos.assign(size_t(n), 0);
  delta.assign(size_t(n), 0.0);
  for (int i = 1; i <= n; ++i) {
    y[size_t(i)] = std::abs(legs[order[size_t(i - 1)]]);
    pos[size_t(order[size_t(i - 1)])] = i;
  }
  double acc = 0;
  for (int k = n - 1; k >= 0; --k) g[size_t(k)] = acc += sgn(legs[order[size_t(k)]]);
  for (int k = 0; k < n; ++k)
    T[size_t(k) + 1] = T[size_t(k)] + std::abs(g[size_t(k)]) * (y[size_t(k) + 1] - y[size_t(k)]);
  N = T[size_t(n)];
  for (int i = 1; i <= n; ++i) {
    const double after = i < n ? std::abs(g[size_t(i)]) : 0.0;
    delta[size_t(order[size_t(i - 1)])] = sgn(legs[order[size_t(i - 1)]]) * (std::abs(g[size_t(i - 1)]) - after);
  }
  if (N > 0) {
    for (double& t : T) t /= N;
    T[size_t(n)] = 1;
  } else {  // no mass: a Dirac at the centre
    n = 1;
    y.assign(2, 0.0);
    g.assign(1, 0.0);
    T = {0.0, 1.0};
    std::fill(delta.begin(), delta.end(), 0.0);
    std::fill(pos.begin(), pos.end(), 1);
  }
}

double SegmentDistribution::inverse(int k, double t) const {
  const double gk = std::abs(g[size_t(k)]);
  if (!(gk > 0)) return y[size_t(k)];
  return y[size_t(k)] + (t - T[size_t(k)]) * N / gk;
}

namespace {

// Next segment with positive width in level after level t (segments k with T_k <= t < T_k+1).
inline int seg_at(const SegmentDistribution& d, int k, double t) {
  while (k + 1 < d.n && !(d.T[size_t(k) + 1] > t)) ++k;
  return k;
}

// Leg adjoints of a segment distribution from per-segment accumulators: d(quantile at level t in segment k)
// /d(leg j) = -delta_j ([pos_j <= k] - t) / |g_k|; acc0[k] = sum bar/|g_k|, acc1[k] = sum bar t/|g_k|.
void scatter_segments(const SegmentDistribution& d, const double* acc0, const double* acc1, double* grad, int count) {
  // prefix over k >= pos_j of acc0, total of acc1
  double tot1 = 0;
  for (int k = 0; k < d.n; ++k) tot1 += acc1[k];
  std::vector<double> suffix(size_t(d.n) + 1, 0.0);
  for (int k = d.n - 1; k >= 0; --k) suffix[size_t(k)] = suffix[size_t(k) + 1] + acc0[k];
  for (int j = 0; j < count; ++j) {
    const int p = d.pos[size_t(j)];
    grad[j] += -d.delta[size_t(j)] * ((p < d.n ? suffix[size_t(p)] : 0.0) - tot1);
  }
}

double w1_seg_seg(const RadialSpan& xs, const RadialSpan& ys, double* gx, double* gy, TransportWork& w) {
  SegmentDistribution& X = w.seg[0];
  SegmentDistribution& Y = w.seg[1];
  X.build(xs.legs, xs.count);
  Y.build(ys.legs, ys.count);
  const bool grad = gx || gy;
  if (grad) {
    w.acc0.assign(size_t(X.n + Y.n), 0.0);
    w.acc1.assign(size_t(X.n + Y.n), 0.0);
  }
  double* ax0 = grad ? w.acc0.data() : nullptr;
  double* ax1 = grad ? w.acc1.data() : nullptr;
  double W = 0, t = 0;
  int kx = 0, ky = 0;
  while (t < 1) {
    kx = seg_at(X, kx, t);
    ky = seg_at(Y, ky, t);
    const double tn = std::min(X.T[size_t(kx) + 1], Y.T[size_t(ky) + 1]);
    if (!(tn > t)) break;
    const double dt = tn - t;
    const double r0 = X.inverse(kx, t), r1 = X.inverse(kx, tn), s0 = Y.inverse(ky, t), s1 = Y.inverse(ky, tn);
    double gJ[4];
    W += dt * path_cost(r0, r1, s0, s1, grad ? gJ : nullptr);
    if (grad) {
      const double gxk = std::abs(X.g[size_t(kx)]), gyk = std::abs(Y.g[size_t(ky)]);
      if (gxk > 0) {
        ax0[kx] += dt * (gJ[0] + gJ[1]) / gxk;
        ax1[kx] += dt * (gJ[0] * t + gJ[1] * tn) / gxk;
      }
      if (gyk > 0) {
        ax0[X.n + ky] += dt * (gJ[2] + gJ[3]) / gyk;
        ax1[X.n + ky] += dt * (gJ[2] * t + gJ[3] * tn) / gyk;
      }
    }
    t = tn;
  }
  if (gx) scatter_segments(X, ax0, ax1, gx, xs.count);
  if (gy) scatter_segments(Y, ax0 + X.n, ax1 + X.n, gy, ys.count);
  return W;
}

}  // namespace

// ---- triangle distributions ---------------------------------------------------------------------------

namespace {

// The pieces' unsigned legs, angles, hypotenuses and signs; smax: the largest hypotenuse of a piece with
// mass, ref: the sign of the first such piece, mixed: pieces with mass of both signs.
void load_pieces(TriangleDistribution& d, const double* legs, double& smax, double& ref, bool& mixed) {
  auto &a = d.a, &b = d.b, &th = d.th, &R = d.R, &sa = d.sa, &sb = d.sb, &sg = d.sg;
  for (int j = 0; j < d.n; ++j) {
    const double l0 = legs[2 * j], l1 = legs[2 * j + 1];
    a[size_t(j)] = std::abs(l0);
    b[size_t(j)] = std::abs(l1);
    th[size_t(j)] = std::atan2(b[size_t(j)], a[size_t(j)]);
    R[size_t(j)] = std::hypot(a[size_t(j)], b[size_t(j)]);
    sa[size_t(j)] = sgn(l0);
    sb[size_t(j)] = sgn(l1);
    sg[size_t(j)] = sa[size_t(j)] * sb[size_t(j)];
    if (b[size_t(j)] > 0 && a[size_t(j)] > 0) {
      smax = std::max(smax, R[size_t(j)]);
      if (ref == 0) ref = sg[size_t(j)];
      if (sg[size_t(j)] != ref) mixed = true;
    }
  }
}

// d.tmp: 0 and the breakpoints a, R of every piece with mass, sorted, those within `merge` of the previous
// one dropped.
void merged_breakpoints(TriangleDistribution& d, double merge) {
  auto& tmp = d.tmp;
  tmp.clear();
  tmp.push_back(0);
  for (int j = 0; j < d.n; ++j)
    if (d.b[size_t(j)] > 0 && d.a[size_t(j)] > 0) tmp.push_back(d.a[size_t(j)]), tmp.push_back(d.R[size_t(j)]);
  std::sort(tmp.begin(), tmp.end());
  tmp.erase(std::unique(tmp.begin(), tmp.end(), [&](double p, double q) { return q - p <= merge; }), tmp.end());
}

// The knots z and the sign of the density after each knot, appended left to right: every breakpoint (the
// density has a kink there) and every sign change of the density.
struct KnotBuilder {
  TriangleDistribution& d;
  bool internal_end = false;  // z.back() was added by the sign scan, not a breakpoint: mergeable

  void push(double end, double sgn_, bool internal) {
    if (!(end > d.z.back())) return;
    if (internal_end && d.sign.back() == sgn_) {
      d.z.back() = end;
    } else {
      d.sign.push_back(sgn_);
      d.z.push_back(end);
    }
    internal_end = internal;
  }
  // The arc angles at radius s of the positive pieces (sp) and of the negative ones (sm).
  void sums(double s, double& sp, double& sm) const {
    sp = sm = 0;
    for (int j = 0; j < d.n; ++j) {
      if (!(d.a[size_t(j)] > 0 && d.b[size_t(j)] > 0)) continue;
      const double phi = arc_angle(d.a[size_t(j)], d.b[size_t(j)], d.th[size_t(j)], d.R[size_t(j)], s);
      (d.sg[size_t(j)] > 0 ? sp : sm) += phi;
    }
  }
  double gs(double s) const {
    double sp, sm;
    sums(s, sp, sm);
    return sp - sm;
  }
  // The one root of g/s in [p, q], where it changes sign (gp, gq): Illinois (regula falsi).
  double root(double p, double q, double gp, double gq) const {
    double x0 = p, x1 = q, f0 = gp, f1 = gq;
    for (int it = 0; it < 80 && std::abs(x1 - x0) > 1e-15 * q; ++it) {
      const double x = x1 - f1 * (x1 - x0) / (f1 - f0), f = gs(x);
      if ((f > 0) == (f1 > 0)) {
        x1 = x, f1 = f;
        f0 *= 0.5;
      } else {
        x0 = x1, f0 = f1;
        x1 = x, f1 = f;
      }
      if (f == 0) {  // an exact zero is the root (not the midpoint of the last bracket)
        x0 = x1;
        break;
      }
    }
    return 0.5 * (x0 + x1);
  }
  // Signs of the density g(s) = s sum_j sg_j phi_j(s), phi_j non-increasing: on [p, q] g/s lies between
  // S+(q) - S-(p) and S+(p) - S-(q). Bisect (at most 6 levels) until a bound decides; an undecided leaf
  // with a sign change holds one root (Illinois), otherwise it takes its midpoint's sign. Exactly
  // cancelling pieces (a face seen from an outside circumcentre has no density up to its nearest point)
  // never certify: a density below 1e-12 of the pieces' own at three points counts as zero.
  void scan(double p, double q, double spp, double smp, double spq, double smq, int depth) {
    const double lo = spq - smp, hi = spp - smq;
    if (lo >= 0 && hi <= 0) return push(q, 0.0, true);
    if (lo >= 0) return push(q, 1.0, true);
    if (hi <= 0) return push(q, -1.0, true);
    const double m = 0.5 * (p + q);
    double spm, smm;
    sums(m, spm, smm);
    const double gp = spp - smp, gm = spm - smm, gq = spq - smq;
    const double scale = 1e-12 * std::max({spp + smp, spm + smm, spq + smq});
    if (std::abs(gp) <= scale && std::abs(gm) <= scale && std::abs(gq) <= scale) return push(q, 0.0, true);
    if (depth < 6) {
      scan(p, m, spp, smp, spm, smm, depth + 1);
      scan(m, q, spm, smm, spq, smq, depth + 1);
      return;
    }
    if ((gp < 0 && gq > 0) || (gp > 0 && gq < 0)) {          // one root: Illinois (regula falsi)
      push(root(p, q, gp, gq), gp > 0 ? 1.0 : -1.0, false);  // a sign change is a knot
      return push(q, gq > 0 ? 1.0 : -1.0, true);
    }
    return push(q, gm >= 0 ? 1.0 : -1.0, true);
  }
};

// d.z, d.sign from the merged breakpoints d.tmp: one sign ref when the pieces do not mix signs, else the
// sign scan of every breakpoint interval.
void signed_knots(TriangleDistribution& d, double ref, bool mixed) {
  const auto& tmp = d.tmp;
  d.z.clear();
  d.sign.clear();
  d.z.push_back(0);
  KnotBuilder knots{d};
  if (!mixed) {
    for (size_t i = 1; i < tmp.size(); ++i) knots.push(tmp[i], ref, false);
  } else {
    double spp, smp;
    knots.sums(0, spp, smp);
    for (size_t i = 1; i < tmp.size(); ++i) {
      double spq, smq;
      knots.sums(tmp[i], spq, smq);
      knots.scan(tmp[i - 1], tmp[i], spp, smp, spq, smq, 0);
      knots.internal_end = false;  // the breakpoint stays
      spp = spq, smp = smq;
    }
  }
}

// X and int |g| at the knots; kink[i]: z_i is a first breakpoint a_j (density ~ sqrt(s - a_j) after it)
void knot_masses(TriangleDistribution& d, double merge) {
  const auto &a = d.a, &b = d.b, &z = d.z;
  auto& tmp = d.tmp;
  const size_t K = z.size();
  d.kink.assign(K, 0);
  tmp.clear();
  for (int j = 0; j < d.n; ++j)
    if (b[size_t(j)] > 0 && a[size_t(j)] > 0) tmp.push_back(a[size_t(j)]);
  std::sort(tmp.begin(), tmp.end());
  for (size_t i = 0; i < K; ++i) {
    const auto it = std::lower_bound(tmp.begin(), tmp.end(), z[i] - merge);
    d.kink[i] = it != tmp.end() && *it <= z[i] + merge;
  }
  d.X.assign(K, 0.0);
  d.H.assign(K, 0.0);
  for (size_t i = 1; i < K; ++i) {
    double x = 0, dens;
    for (int j = 0; j < d.n; ++j)
      x += d.sg[size_t(j)] *
           tri_eval(a[size_t(j)], b[size_t(j)], d.th[size_t(j)], d.R[size_t(j)], z[i], dens, nullptr, nullptr);
    d.X[i] = x;
    d.H[i] = d.H[i - 1] + std::max(0.0, d.sign[i - 1] * (d.X[i] - d.X[i - 1]));
  }
  d.N = d.H[K - 1];
}

}  // namespace

void TriangleDistribution::build(const double* legs, int count) {
  n = count;
  for (auto* v : {&a, &b, &th, &R, &sa, &sb, &sg}) v->resize(size_t(n));
  double smax = 0, ref = 0;
  bool mixed = false;
  load_pieces(*this, legs, smax, ref, mixed);
  // breakpoints
  // Breakpoints closer than 1e-12 smax are one: pieces that end at the same point (the two flags of a tet
  // through one face, the two halves of an edge) give equal values up to rounding, and a separate knot 1 ulp
  // away would only cost a cascade of graded panels.
  const double merge = 1e-12 * smax;
  merged_breakpoints(*this, merge);
  signed_knots(*this, ref, mixed);
  knot_masses(*this, merge);
}

namespace {

constexpr double kGrade = 0.5;
// Panels of one transport: graded panels grow geometrically (<= ~60 per knot interval on every mesh measured).
constexpr long kMaxPanels = 200000;

// W1 between a triangle distribution X (integrated in its variable s, t = F(s)) and a segment distribution Y,
// and the leg adjoints (the file's header); one knot segment of X at a time, cut at the preimages of Y's
// breakpoints into pieces [lo, hi] on which Y's quantile is linear, each piece into graded Gauss-Legendre
// panels.
struct TriSegTransport {
  const TriangleDistribution& X;
  const SegmentDistribution& Y;
  TransportWork& w;
  double *gx, *gy;
  const bool grad;
  const int K;  // sign segments
  double N = 0;
  const LineQuadrature& gl;
  double W = 0, beta = 0;
  long panels = 0;
  int m = 0;  // segment of Y

  // One piece [lo, hi] of knot segment i, inside segment m of Y (levels lvl_lo .. lvl_hi).
  struct Piece {
    int i;
    double si, za, Xa, Ha;
    double lo, hi, lvl_lo, lvl_hi;
    double prev_kink;  // the last first-breakpoint a_j below the knot segment (-1: none)
    double gym, yslope;
    double dy0 = 0;  // dy/ds at the panel start
    bool sqrt_start;
  };

  TriSegTransport(TransportWork& work, double* gx_, double* gy_, int nodes)
      : X(work.tri),
        Y(work.seg[1]),
        w(work),
        gx(gx_),
        gy(gy_),
        grad(gx_ || gy_),
        K(int(work.tri.z.size()) - 1),
        gl(gauss(nodes)) {}

  // X(s) and its density at s; partials: dA/da, dA/db of every piece into w.pa, w.pb.
  double evalX(double s, double& dens, bool partials) {
    double x = 0;
    dens = 0;
    for (int j = 0; j < X.n; ++j) {
      double dj, Aa = 0, Ab = 0;
      const double A = tri_eval(X.a[size_t(j)], X.b[size_t(j)], X.th[size_t(j)], X.R[size_t(j)], s, dj,
                                partials ? &Aa : nullptr, &Ab);
      x += X.sg[size_t(j)] * A;
      dens += X.sg[size_t(j)] * dj;
      if (partials) w.pa[size_t(j)] = Aa, w.pb[size_t(j)] = Ab;
    }
    return x;
  }

  // preimage of Y's breakpoint level: safeguarded Newton on H(s) = level N in [lo, zb]
  double level_preimage(const Piece& p, double zb, double lvl_end) {
    const double target = p.lvl_hi * N;
    double L = p.lo, U = zb, s = p.lo + (zb - p.lo) * (p.lvl_hi - p.lvl_lo) / (lvl_end - p.lvl_lo);
    for (int it = 0; it < 100; ++it) {
      double dens;
      const double f = p.Ha + p.si * (evalX(s, dens, false) - p.Xa) - target;
      if (f > 0)
        U = s;
      else
        L = s;
      const double fp = p.si * dens;
      double sn = fp > 0 ? s - f / fp : 0.5 * (L + U);
      if (!(sn > L && sn < U)) sn = 0.5 * (L + U);
      if (std::abs(sn - s) <= 1e-16 * zb || U - L <= 1e-16 * zb) {
        s = sn;
        break;
      }
      s = sn;
    }
    return s;
  }

  double y_at(Piece& p, double sp) {  // the quantile of Y matched to s, and dy/ds there
    double dens;
    const double tt = std::clamp((p.Ha + p.si * (evalX(sp, dens, false) - p.Xa)) / N, p.lvl_lo, p.lvl_hi);
    p.dy0 = p.yslope * p.si * dens / N;
    return Y.inverse(m, tt);
  }

  // The end of the panel that starts at p0 (y0 = y(p0)).
  double panel_end(Piece& p, double p0, double y0) {
    const double hi = p.hi, za = p.za, prev_kink = p.prev_kink;
    // The cost sqrt(s^2 + y^2) has branch points near s = +-i y: panels no longer than half the distance of
    // their start p = (p0, y(p0)) from the origin, divided by the path's speed. A path starting at the origin (y ~ k
    // s^2) is analytic out to |s| ~ 1/k: its first panel ends where the chord slope y/s reaches 1/2. (along a steep
    // path the branch points come closer: |p| / |dp/ds|)
    double rho = std::hypot(p0, y0) / std::hypot(1.0, p.dy0), p1;
    if (prev_kink >= 0) rho = std::min(rho, p0 - prev_kink);
    rho = std::max(rho, 1e-12 * hi);  // closer singularities carry no mass worth resolving; ensures progress
    if (p0 == 0 && y0 == 0 && prev_kink < 0) {
      double w = hi;
      for (int it = 0; it < 40 && y_at(p, w) > 0.5 * w; ++it) w *= 0.5;
      p1 = w;
      rho = w / kGrade;
    } else {
      p1 = std::min(hi, p0 + kGrade * rho);
    }
    if (hi - p1 < 0.25 * kGrade * rho) p1 = hi;
    // the path may steepen inside the panel (y ~ (s - a)^{3/2} after a kink, then fast): check at its end
    for (int it = 0; it < 40 && p1 > p0; ++it) {
      const double y1 = y_at(p, p1), r1 = std::hypot(p1, y1) / std::hypot(1.0, p.dy0);
      if (p1 - p0 <= 2 * kGrade * std::max(r1, 1e-12 * hi)) break;
      p1 = p0 + 0.5 * (p1 - p0);
    }
    // after a first breakpoint a = z_i: s = a + v^2, v linear in u (sqrt(s - a) = v is analytic); the other
    // singularities s = 0 (the cost near t = 0, atan(q/a)) and s = -a sit at v = +-i sqrt(a), +-i sqrt(2a):
    // v-panels no longer than kGrade |v0 + i sqrt(a)|
    // (a first breakpoint merged into s = 0, za = 0, has no separate singularity: plain s-panels graded from 0)
    if (p.sqrt_start) {
      const double vv = std::sqrt(p0 - za), vmax = vv + kGrade * std::sqrt(vv * vv + za);
      p1 = std::min(p1, za + vmax * vmax);
    }
    // every panel advances by at least 1e-12 of the piece (closer singularities carry no resolvable mass),
    // and a call that would need more than kMaxPanels panels is an error, never a hang
    p1 = std::min(hi, std::max(p1, p0 + 1e-12 * hi));
    if (!(p1 > p0) || ++panels > kMaxPanels)
      throw GeometryError("HOT_{1,1}: the radial transport quadrature did not converge (" + std::to_string(panels) +
                          " panels on [" + std::to_string(p.lo) + ", " + std::to_string(hi) + "])");
    return p1;
  }

  // The Gauss-Legendre nodes of the panel [p0, p1]: W, and with gradients the adjoints.
  void integrate_panel(const Piece& p, double p0, double p1) {
    const double si = p.si, za = p.za;
    const bool sqrt_start = p.sqrt_start;
    const double ds = p1 - p0;
    const double v0 = sqrt_start ? std::sqrt(p0 - za) : 0, v1 = sqrt_start ? std::sqrt(p1 - za) : 0;
    for (size_t q = 0; q < gl.x.size(); ++q) {
      const double u = gl.x[q];
      const double v = v0 + (v1 - v0) * u;
      const double s = sqrt_start ? za + v * v : p0 + ds * u;
      const double wq = sqrt_start ? gl.w[q] * (v1 - v0) * 2 * v : gl.w[q] * ds;
      double dens;
      const double x = evalX(s, dens, grad);
      const double t = std::clamp((p.Ha + si * (x - p.Xa)) / N, p.lvl_lo, p.lvl_hi), xhat = si * dens / N;
      const double y = Y.inverse(m, t), c = std::hypot(y, s);
      W += wq * c * xhat;
      if (grad && c > 0) {
        const double kappa = -wq * (s / c) / N;
        for (int j = 0; gx && j < X.n; ++j) {
          gx[2 * j] += kappa * si * X.sb[size_t(j)] * w.pa[size_t(j)];
          gx[2 * j + 1] += kappa * si * X.sa[size_t(j)] * w.pb[size_t(j)];
        }
        w.acc2[size_t(p.i)] += kappa;
        beta += kappa * t;
        if (p.gym > 0) {
          const double coef = wq * xhat * (y / c) / p.gym;
          w.acc0[size_t(m)] += coef;
          w.acc1[size_t(m)] += coef * t;
        }
      }
    }
  }

  // Gauss-Legendre panels on [lo, hi], graded so that every panel is no longer than the distance of its
  // start to the nearest complex singularity of the integrand: the branch points s = +-i y of the cost
  // sqrt(y^2 + s^2) and s = -a of the triangles' sqrt(s^2 - a^2) (a <= s), i.e. |(p, y(lo))| >= p.
  void integrate_piece(Piece& p) {
    double y0 = y_at(p, p.lo);
    for (double p0 = p.lo; p0 < p.hi;) {
      const double p1 = panel_end(p, p0, y0);
      integrate_panel(p, p0, p1);
      p0 = p1;
      if (p0 < p.hi) y0 = y_at(p, p0);
    }
  }

  // Knot segment i of X (sign si), cut at the preimages of Y's breakpoint levels.
  void integrate_knot_segment(int i, double prev_kink) {
    const double si = X.sign[size_t(i)];
    const double za = X.z[size_t(i)], zb = X.z[size_t(i) + 1], Xa = X.X[size_t(i)], Ha = X.H[size_t(i)];
    double lo = za, lvl_lo = Ha / N;
    const double lvl_end = X.H[size_t(i) + 1] / N;
    while (lvl_lo < lvl_end) {
      m = seg_at(Y, m, lvl_lo);
      Piece p{i, si, za, Xa, Ha, lo, zb, lvl_lo, lvl_end, prev_kink, 0.0, 0.0, 0.0, false};
      if (Y.T[size_t(m) + 1] < lvl_end && m + 1 < Y.n) {
        p.lvl_hi = Y.T[size_t(m) + 1];
        p.hi = level_preimage(p, zb, lvl_end);
      }
      p.gym = std::abs(Y.g[size_t(m)]);
      const double gym_ = std::abs(Y.g[size_t(m)]);
      p.yslope = gym_ > 0 ? Y.N / gym_ : 0.0;  // dy/dt
      p.sqrt_start = X.kink[size_t(i)] && za > 0;
      integrate_piece(p);
      lo = p.hi;
      lvl_lo = p.lvl_hi;
    }
  }

  // The terms of the gradient outside the panels: the sign changes of the density and N.
  void add_knot_gradients(const RadialSpan& ys) {
    // sign changes of the density at knot q: dH(s)/dtheta += (sign_q-1 - sign_q) dX(z_q)/dtheta for s past z_q
    std::vector<double>& suffix = w.acc2;
    for (int i = K - 1; i >= 0; --i) suffix[size_t(i)] += suffix[size_t(i) + 1];
    double dens;
    for (int q = 1; q < K; ++q) {
      const double jump = X.sign[size_t(q) - 1] - X.sign[size_t(q)];
      if (jump == 0 || !gx) continue;
      evalX(X.z[size_t(q)], dens, true);
      const double coef = jump * (suffix[size_t(q)] - beta);  // beta: the N term, dN carries all jumps
      for (int j = 0; j < X.n; ++j) {
        gx[2 * j] += coef * X.sb[size_t(j)] * w.pa[size_t(j)];
        gx[2 * j + 1] += coef * X.sa[size_t(j)] * w.pb[size_t(j)];
      }
    }
    // N term, last segment: dN/dtheta = sign_K-1 dX(smax)/dtheta + jumps (done above)
    const double slast = X.sign[size_t(K) - 1];
    for (int j = 0; gx && j < X.n; ++j) {
      gx[2 * j] += -beta * slast * X.sb[size_t(j)] * 0.5 * X.b[size_t(j)];
      gx[2 * j + 1] += -beta * slast * X.sa[size_t(j)] * 0.5 * X.a[size_t(j)];
    }
    if (gy) scatter_segments(Y, w.acc0.data(), w.acc1.data(), gy, ys.count);
  }

  double run(const RadialSpan& ys) {
    N = X.N;
    if (grad) {
      w.acc0.assign(size_t(Y.n), 0.0);
      w.acc1.assign(size_t(Y.n), 0.0);
      w.acc2.assign(size_t(K) + 1, 0.0);  // sum of kappa per sign segment
      w.pa.resize(size_t(X.n));
      w.pb.resize(size_t(X.n));
    }
    double prev_kink = -1;  // the last first-breakpoint a_j below the current knot segment (-1: none)
    for (int i = 0; i < K; ++i) {
      if (i > 0 && X.kink[size_t(i) - 1]) prev_kink = X.z[size_t(i) - 1];
      const double si = X.sign[size_t(i)];
      if (si == 0 || !(X.H[size_t(i) + 1] > X.H[size_t(i)])) continue;
      integrate_knot_segment(i, prev_kink);
    }
    if (grad) add_knot_gradients(ys);
    return W;
  }
};

double w1_tri_seg(const RadialSpan& xs, const RadialSpan& ys, double* gx, double* gy, TransportWork& w, int nodes) {
  TriangleDistribution& X = w.tri;
  SegmentDistribution& Y = w.seg[1];
  X.build(xs.legs, xs.count);
  Y.build(ys.legs, ys.count);
  if (!(X.N > 0)) {  // the triangle side has no mass: a Dirac at the centre, W1 = mean of G^-1
    double W = 0;
    for (int k = 0; k < Y.n; ++k)
      W += (Y.T[size_t(k) + 1] - Y.T[size_t(k)]) * 0.5 * (Y.y[size_t(k)] + Y.y[size_t(k) + 1]);
    return W;
  }
  return TriSegTransport(w, gx, gy, nodes).run(ys);
}

}  // namespace

double radial_w1(const RadialSpan& x, const RadialSpan& y, double* grad_x, double* grad_y, TransportWork& work,
                 int nodes) {
  if (!x.triangles && !y.triangles) return w1_seg_seg(x, y, grad_x, grad_y, work);
  if (x.triangles && !y.triangles) return w1_tri_seg(x, y, grad_x, grad_y, work, nodes);
  if (!x.triangles && y.triangles) return w1_tri_seg(y, x, grad_y, grad_x, work, nodes);
  throw std::logic_error("radial_w1: triangles/triangles is not needed by any star");
}

}  // namespace hot::detail
