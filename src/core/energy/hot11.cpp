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
#include "../mesh/vertex_incidence.hpp"
#include "hot/core/geometry.hpp"
#include "hot11_transport.hpp"
#include "simplex_sum.hpp"
#include "hot/core/error.hpp"
#include "hot/core/hot11.hpp"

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
  std::array<double, D + 1> gwd{};  // direct weight adjoints of the legs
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
        f.adjoint_height(g, ghp + ghq, *gP, gc, gwd);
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
          f.adjoint_height(g, ghp + ghq, *gP, gc, gwd);
        }
      }
      if (gP) f.adjoint_face(face, bar_H, *gP, gc);
    }
  }
  if (gP) {
    for (int e = 0; e < f.E; ++e) f.adjoint_edge(e, bar_d[size_t(e)], bar_L[size_t(e)], *gP, gwd);
    f.chain_center(gc, gwd, *gP, gw);
  }
  return energy;
}

double simplex_energy11(int dim, int ambient, const double* points, const double* weights, bool dual,
                        double* grad_points, double* grad_weights, unsigned ghost_facets) {
  return detail::evaluate_flags(dim, ambient, points, weights, grad_points, grad_weights,
                                [&]<int D>(const detail::SimplexFlags<D>& f, std::array<detail::Vec<D>, D + 1>* gP,
                                           double* gw) { return flag_energy11<D>(f, dual, gP, gw, ghost_facets); });
}

void check_star(int dim, int star) {
  if (dim != 2 && dim != 3) throw Error("HOT_{1,1}: no simplices of dimension " + std::to_string(dim));
  if (star < 0 || star > dim)
    throw Error("HOT_{1,1}: no star *" + std::to_string(star) + " in dimension " + std::to_string(dim));
}

// ---- middle stars: assembled per k-simplex ------------------------------------------------------------
//
// Phase 1 (parallel over top simplices): the legs of every top simplex (SimplexFlags, the one place where
// d, h, H are computed). Phase 2 (parallel over k-simplices sigma): gather sigma's signed pieces from its
// incident top simplices, E_sigma = P V W1 / binom(d,k) and dE/d(leg), written to per-(top simplex, slot)
// adjoints (every slot belongs to exactly one sigma: no write conflicts). Phase 3 (parallel over top
// simplices): the leg adjoints chained to positions and weights by the flag adjoints (adjoint_edge,
// adjoint_height, adjoint_face, chain_center), then the deterministic per-vertex gather.
//
// Leg storage per top simplex: 2D L[3] dp[3] h[3]; 3D L[6] dp[6] h[12] H[4].
// Adjoint slots per top simplex: 2D per edge e: 3e: d_p, 3e+1: d_q, 3e+2: h (9).
//   3D: 2i: h_i, 2i+1: H of face(i) (i = 3a+s, the 12 face-edge heights); 24+2e: d_p, d_q of edge e (*1 primal);
//   36+2i: d_p, d_q of edge(i) (*2 primal); 60+a: H_a (*2 dual). 64 in all.
constexpr int kLegs2 = 9, kLegs3 = 28, kSlots2 = 9, kSlots3 = 64;

struct MiddleStar {
  const Mesh& mesh;
  int d, amb, k, m, nk, nlegs, nslots;
  double factor;  // 1 / binom(d, k)
  std::vector<double> legs, bars;
  Complex cx;
  std::vector<int> inc_off, inc_ent;

  MiddleStar(const Mesh& mesh_, int k_)
      : mesh(mesh_), d(mesh_.dim), amb(mesh_.ambient_dim), k(k_), m(mesh_.num_simplices()) {
    nk = d == 2 ? 3 : (k == 1 ? 6 : 4);
    nlegs = d == 2 ? kLegs2 : kLegs3;
    nslots = d == 2 ? kSlots2 : kSlots3;
    factor = d == 2 ? 0.5 : 1.0 / 3;
  }
};

template <class Body>
void for_chunks(bool parallel, int count, int chunk, Body&& body) {
  const int chunks = (count + chunk - 1) / chunk;
  if (parallel)
    tbb::parallel_for(0, chunks, [&](int c) { body(c, c * chunk, std::min(count, (c + 1) * chunk)); });
  else
    for (int c = 0; c < chunks; ++c) body(c, c * chunk, std::min(count, (c + 1) * chunk));
}

// The face-edge height slots i = 3a+s of a tet whose edge is e (two of them).
inline int face_slots_of_edge(int e, int* out) {
  int c = 0;
  for (int a = 0; a < 4; ++a)
    for (int s = 0; s < 3; ++s)
      if (kFaceEdges3[a][s] == e) out[c++] = 3 * a + s;
  return c;
}

// Phase 1: the legs of every top simplex (the leg storage above); a degenerate simplex is an error.
void compute_legs(MiddleStar& ms, const EnergyOptions& options) {
  const Mesh& mesh = ms.mesh;
  const int d = ms.d, amb = ms.amb, m = ms.m;
  ms.legs.resize(size_t(m) * size_t(ms.nlegs));
  std::vector<int> bad(size_t((m + 2047) / 2048 + 1), -1);
  for_chunks(options.parallel, m, 2048, [&](int c, int begin, int end) {
    double pts[12], w[4];
    for (int t = begin; t < end; ++t) {
      detail::load_simplex(mesh, t, pts, w);
      double* out = ms.legs.data() + size_t(t) * size_t(ms.nlegs);
      const double ok = detail::evaluate_flags(
          d, amb, pts, w, nullptr, nullptr,
          [&]<int D>(const detail::SimplexFlags<D>& f, std::array<detail::Vec<D>, D + 1>*, double*) {
            constexpr int E = detail::SimplexFlags<D>::E;
            for (int e = 0; e < E; ++e) out[e] = f.L[size_t(e)], out[E + e] = f.dp[size_t(e)];
            for (int i = 0; i < f.NH; ++i) out[2 * E + i] = f.eh[size_t(i)].h;
            if constexpr (D == 3)
              for (int a = 0; a < 4; ++a) out[24 + a] = f.fh[size_t(a)].H;
            return 0.0;
          });
      if (!std::isfinite(ok) && bad[size_t(c)] < 0) bad[size_t(c)] = t;
    }
  });
  for (int b : bad)
    if (b >= 0) throw GeometryError("HOT_{1,1} energy: simplex " + std::to_string(b) + " is degenerate");
}

// The complex, and sigma -> incidences (top simplex * nk + local), in top-simplex order.
void index_incidences(MiddleStar& ms) {
  ms.cx = build_complex(ms.mesh);
  const std::vector<int>& tc = ms.cx.top_cells[size_t(ms.k)];
  const int nsig = ms.cx.count(ms.k);
  ms.inc_off.assign(size_t(nsig) + 1, 0);
  for (int id : tc) ++ms.inc_off[size_t(id) + 1];
  for (int i = 0; i < nsig; ++i) ms.inc_off[size_t(i) + 1] += ms.inc_off[size_t(i)];
  ms.inc_ent.resize(tc.size());
  {
    std::vector<int> fill(ms.inc_off.begin(), ms.inc_off.end() - 1);
    for (size_t j = 0; j < tc.size(); ++j) ms.inc_ent[size_t(fill[size_t(tc[j])]++)] = int(j);
  }
}

// The signed pieces of one k-simplex sigma: primal legs xl, dual legs yl, the adjoint slot of each leg (xs,
// ys; null: not differentiated) and, with gradients, dW1 / d(leg) (gx, gy).
struct SigmaPieces {
  std::vector<double> xl, yl, gx, gy;
  std::vector<double*> xs, ys;
  void clear() { xl.clear(), yl.clear(), xs.clear(), ys.clear(); }
};

// The legs of one top simplex, as phase 1 stored them, and its adjoint slots (null without gradients).
struct TopLegs {
  const double *L, *dp, *h, *H;
  double* bar;
  unsigned ghost;
};

// 2D, edge loc: primal d_p, d_q (from its first top simplex); dual h.
void gather_edge_pieces_2d(const TopLegs& t, int loc, bool first, SigmaPieces& p) {
  const double *L = t.L, *dp = t.dp, *h = t.h;
  double* bar = t.bar;
  if (first) {
    p.xl.push_back(dp[loc]), p.xs.push_back(bar ? bar + 3 * loc : nullptr);
    p.xl.push_back(L[loc] - dp[loc]), p.xs.push_back(bar ? bar + 3 * loc + 1 : nullptr);
  }
  if ((t.ghost >> (2 - loc) & 1u) && h[loc] < 0) return;
  p.yl.push_back(h[loc]), p.ys.push_back(bar ? bar + 3 * loc + 2 : nullptr);
}

// 3D, edge loc: primal d_p, d_q; dual right triangles (h, H) in its two faces.
void gather_edge_pieces_3d(const TopLegs& t, int loc, bool first, SigmaPieces& p) {
  const double *L = t.L, *dp = t.dp, *h = t.h, *H = t.H;
  double* bar = t.bar;
  if (first) {
    p.xl.push_back(dp[loc]), p.xs.push_back(bar ? bar + 24 + 2 * loc : nullptr);
    p.xl.push_back(L[loc] - dp[loc]), p.xs.push_back(bar ? bar + 25 + 2 * loc : nullptr);
  }
  int slots[2];
  face_slots_of_edge(loc, slots);
  for (int i : slots) {
    const int a = i / 3;
    if ((t.ghost >> a & 1u) && H[a] < 0) continue;
    p.yl.push_back(h[i]), p.ys.push_back(bar ? bar + 2 * i : nullptr);
    p.yl.push_back(H[a]), p.ys.push_back(bar ? bar + 2 * i + 1 : nullptr);
  }
}

// 3D, face loc: primal right triangles (h, d) per edge half; dual H.
void gather_face_pieces_3d(const TopLegs& t, int loc, bool first, SigmaPieces& p) {
  const double *L = t.L, *dp = t.dp, *h = t.h, *H = t.H;
  double* bar = t.bar;
  if (first)
    for (int s = 0; s < 3; ++s) {
      const int i = 3 * loc + s, e = kFaceEdges3[loc][s];
      p.xl.push_back(h[i]), p.xs.push_back(bar ? bar + 2 * i : nullptr);
      p.xl.push_back(dp[e]), p.xs.push_back(bar ? bar + 36 + 2 * i : nullptr);
      p.xl.push_back(h[i]), p.xs.push_back(bar ? bar + 2 * i : nullptr);
      p.xl.push_back(L[e] - dp[e]), p.xs.push_back(bar ? bar + 37 + 2 * i : nullptr);
    }
  if ((t.ghost >> loc & 1u) && H[loc] < 0) return;
  p.yl.push_back(H[loc]), p.ys.push_back(bar ? bar + 60 + loc : nullptr);
}

// sigma's signed pieces from its incident top simplices.
void gather_pieces(MiddleStar& ms, const EnergyOptions& options, bool want, int sig, SigmaPieces& p) {
  const int d = ms.d, k = ms.k, nk = ms.nk;
  const int E = d == 2 ? 3 : 6;
  p.clear();
  for (int j = ms.inc_off[size_t(sig)]; j < ms.inc_off[size_t(sig) + 1]; ++j) {
    const int t = ms.inc_ent[size_t(j)] / nk, loc = ms.inc_ent[size_t(j)] % nk;
    const bool first = j == ms.inc_off[size_t(sig)];
    const double* L = ms.legs.data() + size_t(t) * size_t(ms.nlegs);
    const TopLegs legs{L,
                       L + E,
                       L + 2 * E,
                       L + 24,
                       want ? ms.bars.data() + size_t(t) * size_t(ms.nslots) : nullptr,
                       options.ghost_facets.empty() ? 0u : options.ghost_facets[size_t(t)]};
    if (d == 2)
      gather_edge_pieces_2d(legs, loc, first, p);
    else if (k == 1)
      gather_edge_pieces_3d(legs, loc, first, p);
    else
      gather_face_pieces_3d(legs, loc, first, p);
  }
}

// E_sigma = factor P V W1 of sigma's gathered pieces (factor: 1 / binom(d,k), times the density at sigma's
// barycentre with a sizing field, whose gradient goes to density_grad); with gradients, dE/d(leg) added to
// the legs' adjoint slots.
double sigma_energy(const MiddleStar& ms, const EnergyOptions& options, bool want, int sig, SigmaPieces& p,
                    detail::TransportWork& work, std::vector<double>& density_grad) {
  const Mesh& mesh = ms.mesh;
  const int d = ms.d, amb = ms.amb, k = ms.k;
  const bool tri_x = d == 3 && k == 2, tri_y = d == 3 && k == 1;
  const detail::RadialSpan X{tri_x, p.xl.data(), tri_x ? int(p.xl.size()) / 2 : int(p.xl.size())};
  const detail::RadialSpan Y{tri_y, p.yl.data(), tri_y ? int(p.yl.size()) / 2 : int(p.yl.size())};
  if (want) p.gx.assign(p.xl.size(), 0.0), p.gy.assign(p.yl.size(), 0.0);
  const double W = detail::radial_w1(X, Y, want ? p.gx.data() : nullptr, want ? p.gy.data() : nullptr, work);
  const double P = detail::radial_total(X), V = detail::radial_total(Y);
  double factor = ms.factor;
  if (options.sizing) {
    double pts[12], grad_rho[3];
    const int* cv = ms.cx.cells[size_t(k)].data() + size_t(k + 1) * size_t(sig);
    for (int a = 0; a <= k; ++a) std::copy_n(mesh.point(cv[a]), amb, pts + a * amb);
    const bool g = !density_grad.empty();
    const double rho = detail::density_at_barycentre(*options.sizing, k + 1, amb, pts, g ? grad_rho : nullptr);
    if (g)
      for (int c = 0; c < amb; ++c)
        density_grad[size_t(sig) * size_t(amb) + size_t(c)] = factor * P * V * W * grad_rho[c];
    factor *= rho;
  }
  const double e_sig = factor * P * V * W;
  if (!want) return e_sig;
  // dE = factor (V W dP + P W dV + P V dW); the total of triangles is sum l0 l1 / 2
  const double fPV = factor * P * V, fVW = factor * V * W, fPW = factor * P * W;
  for (size_t j = 0; j < p.xl.size(); ++j) {
    const double dP = !tri_x ? 1.0 : 0.5 * p.xl[j ^ 1u];
    *p.xs[j] += fPV * p.gx[j] + fVW * dP;
  }
  for (size_t j = 0; j < p.yl.size(); ++j) {
    const double dV = !tri_y ? 1.0 : 0.5 * p.yl[j ^ 1u];
    *p.ys[j] += fPV * p.gy[j] + fPW * dV;
  }
  return e_sig;
}

// Phase 2: the energy of every sigma (into per_cell when given), summed per chunk of sigmas in order, then
// over the chunks in order; with gradients, the leg adjoints of every top simplex (ms.bars).
double sum_sigma_energies(MiddleStar& ms, const EnergyOptions& options, bool want, std::vector<double>* per_cell,
                          std::vector<double>& density_grad) {
  const int nsig = ms.cx.count(ms.k);
  constexpr int kChunk = 1024;
  std::vector<double> chunk_energy(size_t((nsig + kChunk - 1) / kChunk), 0.0);
  for_chunks(options.parallel, nsig, kChunk, [&](int c, int begin, int end) {
    detail::TransportWork work;
    SigmaPieces pieces;
    double sum = 0;
    for (int sig = begin; sig < end; ++sig) {
      gather_pieces(ms, options, want, sig, pieces);
      const double e_sig = sigma_energy(ms, options, want, sig, pieces, work, density_grad);
      sum += e_sig;
      if (per_cell) (*per_cell)[size_t(sig)] = e_sig;
    }
    chunk_energy[size_t(c)] = sum;
  });
  double energy = 0;
  for (double e : chunk_energy) energy += e;
  return energy;
}

// The leg adjoints bar of one top simplex (the slots above) chained to its positions and weights by the flag
// adjoints.
template <int D>
void chain_leg_adjoints(const detail::SimplexFlags<D>& f, const double* bar, std::array<detail::Vec<D>, D + 1>* gP,
                        double* gw) {
  detail::Vec<D> gc{};
  std::array<double, D + 1> gwd{};  // direct weight adjoints of the legs
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) {
      f.adjoint_edge(e, bar[3 * e] - bar[3 * e + 1], bar[3 * e + 1], *gP, gwd);
      f.adjoint_height(f.eh[size_t(e)], bar[3 * e + 2], *gP, gc, gwd);
    }
  } else {
    std::array<double, 6> bd{}, bL{};
    for (int e = 0; e < 6; ++e) bd[size_t(e)] = bar[24 + 2 * e] - bar[25 + 2 * e], bL[size_t(e)] = bar[25 + 2 * e];
    for (int a = 0; a < 4; ++a) {
      double bH = bar[60 + a];
      for (int s = 0; s < 3; ++s) {
        const int i = 3 * a + s, e = kFaceEdges3[a][s];
        bH += bar[2 * i + 1];
        bd[size_t(e)] += bar[36 + 2 * i] - bar[37 + 2 * i];
        bL[size_t(e)] += bar[37 + 2 * i];
        f.adjoint_height(f.eh[size_t(i)], bar[2 * i], *gP, gc, gwd);
      }
      f.adjoint_face(f.fh[size_t(a)], bH, *gP, gc);
    }
    for (int e = 0; e < 6; ++e) f.adjoint_edge(e, bd[size_t(e)], bL[size_t(e)], *gP, gwd);
  }
  f.chain_center(gc, gwd, *gP, gw);
}

// Phase 3: leg adjoints -> positions, weights per top simplex, then the deterministic per-vertex gather.
void gather_gradients(const MiddleStar& ms, const EnergyOptions& options, EnergyResult& result) {
  const Mesh& mesh = ms.mesh;
  const int d = ms.d, amb = ms.amb, m = ms.m, s1 = d + 1;
  const int stride = s1 * (amb + 1);
  std::unique_ptr<double[]> local = std::make_unique_for_overwrite<double[]>(size_t(m) * size_t(stride));
  for_chunks(options.parallel, m, 2048, [&](int, int begin, int end) {
    double pts[12], w[4];
    for (int t = begin; t < end; ++t) {
      detail::load_simplex(mesh, t, pts, w);
      const double* bar = ms.bars.data() + size_t(t) * size_t(ms.nslots);
      double* g = local.get() + size_t(t) * size_t(stride);
      detail::evaluate_flags(
          d, amb, pts, w, g, g + s1 * amb,
          [&]<int D>(const detail::SimplexFlags<D>& f, std::array<detail::Vec<D>, D + 1>* gP, double* gw) {
            chain_leg_adjoints<D>(f, bar, gP, gw);
            return 0.0;
          });
    }
  });
  detail::gather_simplex_gradients(mesh, local.get(), detail::SimplexMajor{(mesh.dim + 1) * (mesh.ambient_dim + 1)},
                                   options, result);
}

// The position gradient of the density factor, E_sigma grad rho(b_sigma) / (k+1) per vertex of sigma
// (density_grad), added in sigma order: deterministic.
void add_density_gradient(const MiddleStar& ms, const std::vector<double>& density_grad, EnergyResult& result) {
  const int k = ms.k, amb = ms.amb;
  for (int sig = 0; sig < int(density_grad.size() / size_t(amb)); ++sig) {  // in sigma order: deterministic
    const int* cv = ms.cx.cells[size_t(k)].data() + size_t(k + 1) * size_t(sig);
    for (int a = 0; a <= k; ++a)
      for (int c = 0; c < amb; ++c)
        result.grad_positions[size_t(cv[a]) * size_t(amb) + size_t(c)] +=
            density_grad[size_t(sig) * size_t(amb) + size_t(c)];
  }
}

EnergyResult middle_star_energy(const Mesh& mesh, int k, const EnergyOptions& options, std::vector<double>* per_cell) {
  MiddleStar ms(mesh, k);
  const bool want = options.grad_positions || options.grad_weights;
  detail::check_sizing_dimension(mesh, options, "HOT_{1,1} energy");
  compute_legs(ms, options);
  index_incidences(ms);
  const int nsig = ms.cx.count(k);
  if (want) ms.bars.assign(size_t(ms.m) * size_t(ms.nslots), 0.0);
  if (per_cell) per_cell->assign(size_t(nsig), 0.0);
  // density weighting (EnergyOptions::sizing): sigma's energy times rho at sigma's barycentre; the position
  // gradient of that factor, E_sigma grad rho(b_sigma) / (k+1) per vertex of sigma, is added after the gather
  std::vector<double> density_grad(options.sizing && options.grad_positions ? size_t(nsig) * size_t(ms.amb) : 0);
  EnergyResult result;
  result.energy = sum_sigma_energies(ms, options, want, per_cell, density_grad);
  if (!want) return result;
  gather_gradients(ms, options, result);
  add_density_gradient(ms, density_grad, result);
  return result;
}

Mesh single_simplex_mesh(int dim, int ambient, const double* points, const double* weights) {
  Mesh mesh;
  mesh.dim = dim;
  mesh.ambient_dim = ambient;
  mesh.positions.assign(points, points + (dim + 1) * ambient);
  mesh.weights.assign(weights, weights + dim + 1);
  for (int a = 0; a <= dim; ++a) mesh.simplices.push_back(a);
  return mesh;
}

}  // namespace

double hot11_simplex_energy(int dim, int ambient, const double* points, const double* weights, int star,
                            double* grad_points, double* grad_weights) {
  check_star(dim, star);
  if (star == 0 || star == dim)
    return simplex_energy11(dim, ambient, points, weights, star == dim, grad_points, grad_weights, 0u);
  const Mesh mesh = single_simplex_mesh(dim, ambient, points, weights);
  EnergyOptions options;
  options.parallel = false;
  options.grad_positions = grad_points != nullptr;
  options.grad_weights = grad_weights != nullptr;
  EnergyResult r;
  try {
    r = middle_star_energy(mesh, star, options, nullptr);
  } catch (const GeometryError&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (grad_points) std::copy(r.grad_positions.begin(), r.grad_positions.end(), grad_points);
  if (grad_weights) std::copy(r.grad_weights.begin(), r.grad_weights.end(), grad_weights);
  return r.energy;
}

EnergyResult hot11_energy(const Mesh& mesh, int star, const EnergyOptions& options) {
  const int d = mesh.dim, amb = mesh.ambient_dim;
  check_star(d, star);
  if (star != 0 && star != d) return middle_star_energy(mesh, star, options, nullptr);
  const bool dual = star == d;
  return detail::sum_over_simplices(mesh, options, "HOT_{1,1} energy",
                                    [&](const double* pts, const double* w, double* gp, double* gw, unsigned ghost) {
                                      return simplex_energy11(d, amb, pts, w, dual, gp, gw, ghost);
                                    });
}

std::vector<double> hot11_cell_energies(const Mesh& mesh, int star, const EnergyOptions& options) {
  check_star(mesh.dim, star);
  EnergyOptions o = options;
  o.grad_positions = o.grad_weights = false;
  std::vector<double> cells;
  if (star != 0 && star != mesh.dim) {
    middle_star_energy(mesh, star, o, &cells);
    return cells;
  }
  throw Error("hot11_cell_energies: only the middle stars (0 < k < d) are assembled per k-simplex");
}

double hot11_radial_w1(const RadialMeasure& x, const RadialMeasure& y, double* grad_x, double* grad_y, int nodes) {
  detail::TransportWork work;
  const detail::RadialSpan X{x.triangles, x.legs.data(), x.triangles ? int(x.legs.size()) / 2 : int(x.legs.size())};
  const detail::RadialSpan Y{y.triangles, y.legs.data(), y.triangles ? int(y.legs.size()) / 2 : int(y.legs.size())};
  if (grad_x) std::fill_n(grad_x, x.legs.size(), 0.0);
  if (grad_y) std::fill_n(grad_y, y.legs.size(), 0.0);
  return detail::radial_w1(X, Y, grad_x, grad_y, work, nodes);
}

double hot11_radial_mass(const RadialMeasure& x, double s) {
  const detail::RadialSpan X{x.triangles, x.legs.data(), x.triangles ? int(x.legs.size()) / 2 : int(x.legs.size())};
  return detail::radial_mass(X, s);
}

double hot11_path_cost(double r0, double r1, double s0, double s1, double* grad) {
  return detail::path_cost(r0, r1, s0, s1, grad);
}

}  // namespace hot
