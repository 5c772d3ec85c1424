#pragma once
// Internal: the HOT_{2,2} energy of one full-dimensional simplex from its flags (Appendix A), the one place
// where it is written. Used by hot22.cpp for one simplex at a time and by isa/hot22_tetrahedra.cpp for
// packs of tetrahedra.
//
// Per flag the energy is a row of coefficients k over the monomials d^3 h H, d h^3 H, d h H^3 (2D: d^3 h,
// d h^3). Summed over the flags of a facet a (the (d-1)-face opposite vertex a, whose top-level leg is the
// distance from its circumcentre to c_T: H_a in 3D, h_a in 2D), the monomial cubic in the top-level leg is
// k_top M_a X_a^3, with M_a = sum over the facet's flags of the lower legs' products = |A x B| (3D, twice the
// face's area) or |e| (2D), X_a = H_a or h_a. When c_T is far from the simplex (outcentred slivers, hull
// simplices) these terms are ~|c_T|^3 and cancel over the facets down to ~|c_T|^2 |T|: in float64, with each
// X_a rounded on its own, that lost up to 1e8 of the energy's accuracy. They are written relative to the
// barycentre b, X_a = eta_a + v_a with v_a = n_a.(c_T - b) and eta_a = n_a.(b - x_a') the distance from b to
// the facet (n_a the facet's unit normal towards vertex a), and with sum_a M_a n_a = 0 (a closed simplex):
//   sum_a M_a X_a^3 = sum_a M_a G_a,   G_a = 3 eta_a v_a (v_a + eta_a) + eta_a^3 - v_a |n_a x (c_T - b)|^2,
// (v^3 = v |u|^2 - v |n x u|^2 and sum_a M_a v_a |u|^2 = 0), in which nothing of size |c_T|^3 is left. A ghost
// facet switched off keeps its -M_a v_a |u|^2 (the other facets' share of the identity). Measured against a
// __float128 evaluation, tests/core/precision_test.cpp; the table is in docs/design.md.
#include <array>

#include "../geometry/flag_geometry.hpp"

namespace hot::detail {

// The adjoints the facets accumulate before they are chained to the positions and weights.
template <int D, class T>
struct Hot22Adjoints {
  std::array<T, SimplexFlags<D, T>::E> bar_d{}, bar_L{};  // per edge: d/d(d_p) - d/d(d_q), d/dL (+d/d(d_q))
  Vec<D, T> gc{};
  std::array<T, D + 1> gwd{};  // direct weight adjoints of the legs
  Vec<D, T> bar_u{}, bar_b{};
  T bar_uu = 0;
};

// The barycentre b (relative to x_0), u = c_T - b, |u|^2 and the coefficient of the monomial cubic in the
// top-level leg.
template <int D, class T>
struct BarycentreFrame {
  Vec<D, T> b, u;
  T uu, k_top;
};

template <int D, class T>
BarycentreFrame<D, T> barycentre_frame(const SimplexFlags<D, T>& f, const std::array<double, 3>& k) {
  using V = Vec<D, T>;
  // the barycentre b (relative to x_0) and u = c_T - b
  V b = f.P[1];
  for (int v = 2; v <= D; ++v) b += f.P[size_t(v)];
  b = T(1.0 / (D + 1)) * b;
  const V u = f.c - b;
  const T uu = dot(u, u);
  const T k_top = k[D - 1];  // the coefficient of the monomial cubic in the top-level leg
  return {b, u, uu, k_top};
}

// The contributions of a ghost flag are switched off by a factor 0 (every term is linear in the
// coefficients k).
template <class T>
T ghost_factor(const T* ghost, int facet, const T& height) {
  return select(ghost[facet] > 0 && height < 0, T(0.0), T(1.0));
}

// 2D: the energy of the two flags of edge e, with the top-level leg h = eta + v relative to the barycentre;
// adjoints into gP and acc.
template <class T>
T edge_flags_energy(const SimplexFlags<2, T>& f, int e, const std::array<double, 3>& k, const BarycentreFrame<2, T>& fr,
                    const T* ghost, std::array<Vec<2, T>, 3>* gP, Hot22Adjoints<2, T>& acc) {
  using V = Vec<2, T>;
  const V &b = fr.b, &u = fr.u;
  const T &uu = fr.uu, &k_top = fr.k_top;
  const auto& g = f.eh[size_t(e)];
  const T o = ghost_factor(ghost, g.t, g.h);
  const T h = g.h, L = f.L[size_t(e)], dp = f.dp[size_t(e)], dq = L - dp;
  const T cubes = dp * dp * dp + dq * dq * dq;
  // the top-level leg h = eta + v, n the unit normal of the edge towards t, z = the tangent's part of u
  const V A = f.P[size_t(g.q)] - f.P[size_t(g.p)], B = f.P[size_t(g.t)] - f.P[size_t(g.p)];
  const T il = f.inv_L[size_t(e)];
  const T sn = select(A[0] * B[1] - A[1] * B[0] > 0, il, -il);
  const V n{{-(sn * A[1]), sn * A[0]}}, tangent = il * A, db = b - f.P[size_t(g.p)];
  const T eta = dot(n, db), v = dot(n, u), z = dot(tangent, u);
  const T G = 3 * eta * v * (v + eta) + eta * eta * eta - v * (z * z);
  const T energy = o * (k[0] * h * cubes + k_top * L * G) + (o - 1) * k_top * uu * L * v;
  if (gP) {
    const T bdp = 3 * o * k[0] * h * dp * dp, bdq = 3 * o * k[0] * h * dq * dq;
    acc.bar_d[size_t(e)] += bdp - bdq;
    acc.bar_L[size_t(e)] += bdq + o * k_top * G + (o - 1) * k_top * uu * v;
    f.adjoint_height(g, o * k[0] * cubes, *gP, acc.gc, acc.gwd);
    const T K = o * k_top * L;
    const T bar_eta = 3 * K * (v + eta) * (v + eta);
    const T bar_v = K * (3 * eta * (2 * v + eta) - z * z) + (o - 1) * k_top * uu * L;
    const T bar_z = -2 * K * v * z;
    acc.bar_uu += (o - 1) * k_top * L * v;
    // n.X and tangent.Y differentiated in A: n = sn perp(A), tangent = A / L
    const V X = bar_eta * db + bar_v * u, Y = bar_z * u;
    const V gA = V{{sn * X[1], -(sn * X[0])}} + il * Y - ((dot(n, X) + dot(tangent, Y)) * il * il) * A;
    (*gP)[size_t(g.q)] += gA;
    (*gP)[size_t(g.p)] -= gA + bar_eta * n;
    acc.bar_b += bar_eta * n;
    acc.bar_u += bar_v * n + bar_z * tangent;
  }
  return energy;
}

// 3D: the energy of the six flags of face a, with the top-level leg H = eta + v relative to the barycentre;
// adjoints into gP and acc.
template <class T>
T face_flags_energy(const SimplexFlags<3, T>& f, int a, const std::array<double, 3>& k, const BarycentreFrame<3, T>& fr,
                    const T* ghost, std::array<Vec<3, T>, 4>* gP, Hot22Adjoints<3, T>& acc) {
  const Vec<3, T>&b = fr.b, &u = fr.u;
  const T &uu = fr.uu, &k_top = fr.k_top;
  const auto& face = f.fh[size_t(a)];
  const T o = ghost_factor(ghost, a, face.H);
  const T H = face.H;
  T beta = 0, bar_H = 0;  // the flags' terms linear in H: H beta
  for (int s = 0; s < 3; ++s) {
    const auto& g = f.eh[size_t(3 * a + s)];
    const int e = g.edge;
    const T h = g.h, L = f.L[size_t(e)], dp = f.dp[size_t(e)], dq = L - dp;
    const T cubes = dp * dp * dp + dq * dq * dq;
    beta += k[0] * h * cubes + k[1] * h * h * h * L;
    if (gP) {
      const T bar_h = o * H * (k[0] * cubes + 3 * k[1] * h * h * L);
      const T bdp = 3 * o * k[0] * H * h * dp * dp, bdq = 3 * o * k[0] * H * h * dq * dq;
      acc.bar_d[size_t(e)] += bdp - bdq;
      acc.bar_L[size_t(e)] += o * k[1] * H * h * h * h + bdq;
      f.adjoint_height(g, bar_h, *gP, acc.gc, acc.gwd);
    }
  }
  // the top-level leg H = eta + v relative to the barycentre
  const Vec<3, T> n = (face.s * face.inv_M) * face.m, db = b - f.P[size_t(face.i)];
  const T eta = dot(n, db), v = dot(n, u);
  const Vec<3, T> zv = cross(n, u);
  const T w = dot(zv, zv);
  const T G = 3 * eta * v * (v + eta) + eta * eta * eta - v * w;
  const T energy = o * (H * beta + k_top * face.M * G) + (o - 1) * k_top * uu * face.M * v;
  if (gP) {
    bar_H += o * beta;
    f.adjoint_face(face, bar_H, *gP, acc.gc);
    const T K = o * k_top * face.M;
    const T bar_M = o * k_top * G + (o - 1) * k_top * uu * v;
    const T bar_eta = 3 * K * (v + eta) * (v + eta);
    const T bar_v = K * (3 * eta * (2 * v + eta) - w) + (o - 1) * k_top * uu * face.M;
    const T bar_w2 = -2 * K * v;  // 2 dF/dw
    acc.bar_uu += (o - 1) * k_top * face.M * v;
    const Vec<3, T> bar_n = bar_eta * db + bar_v * u + bar_w2 * cross(u, zv);
    acc.bar_u += bar_v * n + bar_w2 * cross(zv, n);
    acc.bar_b += bar_eta * n;
    // n = s m / M and M = |m|, m = A x B
    const Vec<3, T> bar_m = (face.s * face.inv_M) * (bar_n - dot(bar_n, n) * n) + (bar_M * face.inv_M) * face.m;
    const Vec<3, T> A = f.P[size_t(face.j)] - f.P[size_t(face.i)], B = f.P[size_t(face.k)] - f.P[size_t(face.i)];
    const Vec<3, T> gA = cross(B, bar_m), gB = cross(bar_m, A);
    (*gP)[size_t(face.j)] += gA;
    (*gP)[size_t(face.k)] += gB;
    (*gP)[size_t(face.i)] -= gA + gB + bar_eta * n;
  }
  return energy;
}

// The accumulated adjoints chained through u = c_T - b and the barycentre to the positions, and through
// the legs and the centre to the positions and weights.
template <int D, class T>
void chain_adjoints(const SimplexFlags<D, T>& f, const BarycentreFrame<D, T>& fr, Hot22Adjoints<D, T>& acc,
                    std::array<Vec<D, T>, D + 1>* gP, T* gw) {
  acc.bar_u += (2 * acc.bar_uu) * fr.u;
  acc.gc += acc.bar_u;
  acc.bar_b -= acc.bar_u;
  for (int v = 0; v <= D; ++v) (*gP)[size_t(v)] += T(1.0 / (D + 1)) * acc.bar_b;
  for (int e = 0; e < f.E; ++e) f.adjoint_edge(e, acc.bar_d[size_t(e)], acc.bar_L[size_t(e)], *gP, acc.gwd);
  f.chain_center(acc.gc, acc.gwd, *gP, gw);
}

// Energy of one full-dimensional simplex from its flags; adjoints into gP (positions) and gw (weights).
// T = double for one simplex, Lanes for several tetrahedra at once. ghost[a] = 1 when facet a (2D: the
// edge opposite vertex a) is a ghost facet: a dual vertex there lies on c_T's side only when the height is
// positive, and contributes nothing otherwise.
template <int D, class T>
T hot22_flag_energy(const SimplexFlags<D, T>& f, const std::array<double, 3>& k, std::array<Vec<D, T>, D + 1>* gP,
                    T* gw, const T* ghost) {
  T energy = 0;
  Hot22Adjoints<D, T> acc;
  const BarycentreFrame<D, T> fr = barycentre_frame(f, k);
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) energy += edge_flags_energy(f, e, k, fr, ghost, gP, acc);
  } else {
    for (int a = 0; a < 4; ++a) energy += face_flags_energy(f, a, k, fr, ghost, gP, acc);
  }
  if (gP) chain_adjoints(f, fr, acc, gP, gw);
  return energy;
}

}  // namespace hot::detail
