#pragma once
// Internal: the flag decomposition of one top simplex, shared by the dual volumes (src/core/geometry) and the
// HOT energies (src/core/energy). This is the one place where the signed distances d, h, H of Appendix A are
// computed and differentiated.
//
// Notation for a full-dimensional simplex with vertices x_0..x_D (D = 2 or 3), all coordinates taken
// relative to x_0 (P_b = x_b - x_0, c = c_T - x_0):
//   A c = r,  A = [P_1 .. P_D]^T,  r_b = (|P_b|^2 + w_0 - w_b) / 2        (equal power, Eq. 7)
//   d of edge (p,q) from p:  d_p = (c - P_p).(P_q - P_p) / |P_q - P_p| = (|P_q - P_p|^2 + w_p - w_q) / (2 |P_q - P_p|)
//   h of edge (p,q) towards t, in the plane of (p,q,t):
//        h = ((A.A)(B.Q) - (A.Q)(A.B)) / (|A| |A x B|),  A = P_q-P_p, B = P_t-P_p, Q = c-P_p
//        (3D: A.Q = (A.A + w_p - w_q) / 2, B.Q = (B.B + w_p - w_t) / 2; 2D: = s (A x Q) / |A|, s the
//        orientation of (A, B))
//   H of face (i,j,k) towards l:  H = s (Q.(A x B)) / |A x B|, A = P_j-P_i, B = P_k-P_i, Q = c-P_i,
//        s = sign((P_l - P_i).(A x B))
// Because c_T projects orthogonally onto the circumcentres of all its faces, these are exactly the signed
// distances between consecutive circumcentres of a flag. The legs below the top level are functions of the
// positions and weights only (the equal-power identities: projecting a far c_T cancels |c_T| |e| down to
// |e|^2); the top-level legs (H in 3D, h in 2D) are functions of (positions, c), differentiated at fixed c, and
// c's dependence on positions and weights is chained in through
//   dc/dx_b = A^{-1} e_b (x_b - c)^T,  dc/dx_0 = A^{-1} 1 (c - x_0)^T,
//   dc/dw_b = -A^{-1} e_b / 2,         dc/dw_0 = A^{-1} 1 / 2.
#include <algorithm>
#include <array>
#include <experimental/simd>
#include <cmath>
#include <limits>
#include <type_traits>

#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/predicates.hpp"

namespace hot::detail {

// Scalar helpers shared by T = double and T = Lanes (a pack of tetrahedra, below): the same expression
// evaluates one simplex or several side by side, lane by lane with the same IEEE operations.
// The per-component operators must inline for the packs to stay in registers (GCC's inliner otherwise gives
// up inside the large adjoint functions: measured, 19% of the kernel spent in out-of-line operator*).
#define HOT_INLINE [[gnu::always_inline]] inline
template <class T>
using MaskOf = decltype(T{} > T{});
template <class T>
inline constexpr bool kScalar = std::is_same_v<T, double>;
HOT_INLINE double select(bool m, double a, double b) { return m ? a : b; }

// A pack of doubles as wide as the target's vectors (libstdc++'s <experimental/simd>, native ABI: 2 with
// SSE2, 4 with AVX; a fixed 4 on SSE2 measured 11% slower than the native 2). Arithmetic is element-wise
// and IEEE, so every lane gets the value the scalar code computes for its simplex.
using Lanes = std::experimental::native_simd<double>;
inline constexpr int kLanes = int(Lanes::size());
HOT_INLINE Lanes select(const Lanes::mask_type& m, const Lanes& a, const Lanes& b) {
  Lanes r = b;
  std::experimental::where(m, r) = a;
  return r;
}

template <int D, class T = double>
struct Vec {
  std::array<T, D> v{};
  HOT_INLINE T& operator[](int i) { return v[size_t(i)]; }
  HOT_INLINE const T& operator[](int i) const { return v[size_t(i)]; }
  HOT_INLINE Vec& operator+=(const Vec& o) {
    for (int i = 0; i < D; ++i) v[size_t(i)] += o[i];
    return *this;
  }
  HOT_INLINE Vec& operator-=(const Vec& o) {
    for (int i = 0; i < D; ++i) v[size_t(i)] -= o[i];
    return *this;
  }
  HOT_INLINE friend Vec operator+(Vec a, const Vec& b) { return a += b; }
  HOT_INLINE friend Vec operator-(Vec a, const Vec& b) { return a -= b; }
  HOT_INLINE friend Vec operator*(const T& s, Vec a) {
    for (int i = 0; i < D; ++i) a[i] *= s;
    return a;
  }
  HOT_INLINE friend T dot(const Vec& a, const Vec& b) {
    T s = a[0] * b[0];
    for (int i = 1; i < D; ++i) s += a[i] * b[i];
    return s;
  }
};
using Vec2 = Vec<2>;
using Vec3 = Vec<3>;
template <class T>
HOT_INLINE Vec<3, T> cross(const Vec<3, T>& a, const Vec<3, T>& b) {
  return Vec<3, T>{{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

inline constexpr int num_edges(int D) { return D == 2 ? 3 : 6; }
template <int D>
constexpr const int (&edge_vertices(int e))[2] {
  if constexpr (D == 2)
    return kEdgeVertices2[e];
  else
    return kEdgeVertices3[e];
}

// One in-plane distance h of edge (p,q) towards t, with the partials needed for its adjoint.
template <int D, class T = double>
struct EdgeHeight {
  int p, q, t, edge, face;  // face: (3D) the face (p, q, t)
  double face_sign;         // (3D) +1 when A x B is the face's normal fh[face].m, -1 when it is -m
  T h;
  // (3D) cached dot products, and reciprocals for the adjoint (no division there)
  T saa, sbb, sab, saq, sbq;
  T inv_LM, inv_M2, inv_saa;
};

// Signed distance from a face's circumcentre to c_T (3D only).
template <class T = double>
struct FaceHeight {
  int i, j, k;
  T s;  // orientation sign
  T H, M, inv_M;
  Vec<3, T> m;  // A x B
};

// Local edge id (kEdgeVertices2 / kEdgeVertices3) of the edge between local vertices a != b of a triangle or a
// tetrahedron.
inline constexpr int kLocalEdge2[3][3] = {{-1, 0, 1}, {0, -1, 2}, {1, 2, -1}};
inline constexpr int kLocalEdge3[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};

// Solves the D x D system with rows R and right-hand side r by Gaussian elimination with partial pivoting
// (Eigen's PartialPivLU, written with selects so that every lane of a pack pivots on its own).
template <int D, class T>
HOT_INLINE Vec<D, T> solve_partial_pivoting(std::array<Vec<D, T>, D> R, std::array<T, D> r) {
  using std::abs;
  auto swap_where = [](const auto& m, Vec<D, T>& a, T& ra, Vec<D, T>& b, T& rb) {
    for (int i = 0; i < D; ++i) {
      const T x = a[i];
      a[i] = select(m, b[i], a[i]);
      b[i] = select(m, x, b[i]);
    }
    const T y = ra;
    ra = select(m, rb, ra);
    rb = select(m, y, rb);
  };
  for (int k = 0; k < D - 1; ++k) {
    for (int i = k + 1; i < D; ++i)
      swap_where(abs(R[size_t(i)][k]) > abs(R[size_t(k)][k]), R[size_t(k)], r[size_t(k)], R[size_t(i)], r[size_t(i)]);
    for (int i = k + 1; i < D; ++i) {
      const T l = R[size_t(i)][k] / R[size_t(k)][k];
      for (int j = k + 1; j < D; ++j) R[size_t(i)][j] -= l * R[size_t(k)][j];
      r[size_t(i)] -= l * r[size_t(k)];
    }
  }
  Vec<D, T> x;
  for (int i = D - 1; i >= 0; --i) {
    T s = r[size_t(i)];
    for (int j = i + 1; j < D; ++j) s -= R[size_t(i)][j] * x[j];
    x[i] = s / R[size_t(i)][i];
  }
  return x;
}

// T = double: one simplex. T = Lanes: several tetrahedra at once, one per lane (compute returns a mask).
template <int D, class T = double>
struct SimplexFlags {
  using V = Vec<D, T>;
  using Mask = MaskOf<T>;
  static constexpr int E = num_edges(D);
  static constexpr int NH = D == 2 ? 3 : 12;  // number of (face, edge) heights
  std::array<V, D + 1> P;                     // vertices relative to x_0
  std::array<T, D + 1> wt{};                  // weights (0 without)
  V c;                                        // circumcentre relative to x_0
  std::array<V, D> Ainv;                      // columns of A^{-1}
  T det = 0;                                  // det A = D! * signed volume
  std::array<T, E> L{}, dp{}, inv_L{};
  // Per edge (p, q), p < q: |P_q - P_p|^2, (c - P_p).(P_q - P_p) and (c - P_q).(P_p - P_q): every dot product
  // of the heights h is one of these or an edge-edge product, so they are computed once. The last two are
  // (|P_q - P_p|^2 + w_p - w_q) / 2 and (|P_q - P_p|^2 + w_q - w_p) / 2 for every point of equal power to p
  // and q, c_T included: computed so, the legs d (and the in-face heights h in 3D) are functions of the edge
  // vectors and weights only. Projecting c_T instead cancels terms of size |c_T| |e| down to |e|^2: on
  // outcentred simplices, whose c_T is far away, that lost up to 1e3 times the accuracy of a pivoted float64
  // evaluation (tests/core/precision_test.cpp, docs/design.md).
  std::array<T, E> sq{}, qa{}, qb{};
  std::array<EdgeHeight<D, T>, NH> eh{};
  std::array<FaceHeight<T>, 4> fh{};  // 3D only

  // False (per lane) when the simplex is degenerate. x holds (D+1)*D coordinates, w D+1 weights or null.
  Mask compute(const T* x, const T* w) {
    const Mask ok = compute_center(x, w);
    if constexpr (kScalar<T>)
      if (!ok) return false;
    compute_heights();
    return ok;
  }

  // The first part of compute: P, A^{-1}, det and the circumcentre c only (what weighted_circumcenters needs).
  Mask compute_center(const T* x, const T* w) {
    using std::abs, std::max, std::sqrt, std::isfinite;
    for (int b = 0; b <= D; ++b)
      for (int i = 0; i < D; ++i) P[size_t(b)][i] = x[b * D + i] - x[i];
    for (int b = 0; b <= D; ++b) wt[size_t(b)] = w ? w[b] : T(0.0);
    std::array<T, D> r{};
    for (int b = 1; b <= D; ++b)
      r[size_t(b - 1)] = 0.5 * (dot(P[size_t(b)], P[size_t(b)]) + (w ? w[0] - w[b] : T(0.0)));
    T scale = dot(P[1], P[1]);
    for (int b = 2; b <= D; ++b) scale = max(scale, dot(P[size_t(b)], P[size_t(b)]));
    Mask ok;
    if constexpr (D == 2) {
      const V &a1 = P[1], &a2 = P[2];
      det = a1[0] * a2[1] - a1[1] * a2[0];
      ok = !is_degenerate_determinant(det, scale, 2);
      if constexpr (kScalar<T>)
        if (!ok) return false;
      Ainv[0] = V{{a2[1] / det, -a2[0] / det}};
      Ainv[1] = V{{-a1[1] / det, a1[0] / det}};
    } else {
      const V &a1 = P[1], &a2 = P[2], &a3 = P[3];
      const V c23 = cross(a2, a3);
      det = dot(a1, c23);
      ok = !is_degenerate_determinant(det, scale, 3);
      if constexpr (kScalar<T>)
        if (!ok) return false;
      const T inv_det = 1.0 / det;
      Ainv[0] = inv_det * c23;
      Ainv[1] = inv_det * cross(a3, a1);
      Ainv[2] = inv_det * cross(a1, a2);
    }
    // c by Gaussian elimination with partial pivoting, not by Cramer's rule c = A^{-1} r from the columns
    // above: on slivers Cramer's rule loses ~1/(relative thickness) more than a pivoted solve (measured 1e3x
    // at thickness 1e-4, tests/core/precision_test.cpp). A^{-1} stays for the adjoint and the barycentric
    // coordinates, whose accuracy matched a pivoted float64 evaluation.
    std::array<V, D> rows;
    for (int b = 0; b < D; ++b) rows[size_t(b)] = P[size_t(b + 1)];
    c = solve_partial_pivoting<D, T>(rows, r);
    return ok && isfinite(c[0]);
  }

  // The second part of compute: the per-edge values and the heights h, H, from P and c.
  void compute_heights() {
    using std::sqrt;
    for (int e = 0; e < E; ++e) {
      const int p = edge_vertices<D>(e)[0], q = edge_vertices<D>(e)[1];
      const V A = P[size_t(q)] - P[size_t(p)];
      sq[size_t(e)] = dot(A, A);
      // (c - P_p).(P_q - P_p) by the equal-power identity, not by projecting c (see the comment of sq)
      qa[size_t(e)] = 0.5 * (sq[size_t(e)] + (wt[size_t(p)] - wt[size_t(q)]));
      qb[size_t(e)] = 0.5 * (sq[size_t(e)] + (wt[size_t(q)] - wt[size_t(p)]));
      L[size_t(e)] = sqrt(sq[size_t(e)]);
      inv_L[size_t(e)] = 1.0 / L[size_t(e)];
      dp[size_t(e)] = qa[size_t(e)] * inv_L[size_t(e)];
    }
    if constexpr (D == 2) {
      for (int e = 0; e < 3; ++e) set_height(eh[size_t(e)], e, 3 - kEdgeVertices2[e][0] - kEdgeVertices2[e][1]);
    } else {
      for (int a = 0; a < 4; ++a) {
        FaceHeight<T>& f = fh[size_t(a)];
        f.i = kFaceVertices3[a][0];
        f.j = kFaceVertices3[a][1];
        f.k = kFaceVertices3[a][2];
        const V A = P[size_t(f.j)] - P[size_t(f.i)], B = P[size_t(f.k)] - P[size_t(f.i)];
        f.m = cross(A, B);
        f.M = sqrt(dot(f.m, f.m));
        f.inv_M = 1.0 / f.M;
        f.s = select(dot(P[size_t(a)] - P[size_t(f.i)], f.m) > 0, T(1.0), T(-1.0));
        f.H = f.s * dot(c - P[size_t(f.i)], f.m) * f.inv_M;
        // (p, q, t) is (i, j, k), (i, k, j), (j, k, i): A x B is m, -m, m
        for (int s = 0; s < 3; ++s) {
          set_height(eh[size_t(3 * a + s)], kFaceEdges3[a][s], kFaceEdgeOpposite3[a][s], a);
          eh[size_t(3 * a + s)].face_sign = s == 1 ? -1.0 : 1.0;
        }
      }
    }
  }

  // face: (3D) the face (p, q, t) of the height, whose normal norm fh[face].M is already computed.
  void set_height(EdgeHeight<D, T>& g, int edge, int t, int face = 0) const {
    g.edge = edge;
    g.face = face;
    g.p = edge_vertices<D>(edge)[0];
    g.q = edge_vertices<D>(edge)[1];
    g.t = t;
    const V A = P[size_t(g.q)] - P[size_t(g.p)], B = P[size_t(t)] - P[size_t(g.p)];
    if constexpr (D == 2) {
      // the top level: the signed distance of c from the edge's line, (A x Q) / |A| from the cross product
      // (not from the Gram determinant S_aa S_bb - S_ab^2, which loses 1/sin^2(angle) on slivers)
      const V Q = c - P[size_t(g.p)];
      const T ab = A[0] * B[1] - A[1] * B[0], aq = A[0] * Q[1] - A[1] * Q[0];
      g.h = select(ab > 0, aq, -aq) / L[size_t(edge)];
    } else {
      // In the face's plane, from the edges and weights only: the dot products with Q = c - P_p are the
      // per-edge equal-power values; |A x B| is the norm of the face's normal (computed once per face, not
      // once per height in the Gram form S_aa S_bb - S_ab^2).
      const int pt = kLocalEdge3[g.p][t];  // the edge (p, t) of the face
      g.sab = dot(A, B);
      g.saa = sq[size_t(edge)];
      g.sbb = sq[size_t(pt)];
      g.saq = qa[size_t(edge)];
      g.sbq = g.p < t ? qa[size_t(pt)] : qb[size_t(pt)];
      const T inv_M = fh[size_t(face)].inv_M;
      g.inv_LM = inv_L[size_t(edge)] * inv_M;
      g.inv_M2 = inv_M * inv_M;
      g.h = (g.saa * g.sbq - g.saq * g.sab) * g.inv_LM;
    }
    g.inv_saa = inv_L[size_t(edge)] * inv_L[size_t(edge)];
  }

  // ---- adjoints: accumulate dF/dP_b (gP) and dF/dc (gc) at fixed c, and dF/dw_b through the legs that
  // depend on the weights directly (gw: d, and the in-face heights h in 3D), for an adjoint value `bar` ----
  void adjoint_edge(int e, const T& bar_d, const T& bar_L, std::array<V, D + 1>& gP, std::array<T, D + 1>& gw) const {
    // F = bar_d * d_p + bar_L * L, d_p = S_aq / L, L = sqrt(S_aa), S_aq = (S_aa + w_p - w_q) / 2.
    const int p = edge_vertices<D>(e)[0], q = edge_vertices<D>(e)[1];
    const V A = P[size_t(q)] - P[size_t(p)];
    const T il = inv_L[size_t(e)], d = dp[size_t(e)];
    const T s_aq = bar_d * il;
    const T s_aa = 0.5 * il * (bar_L - bar_d * d * il) + 0.5 * s_aq;
    const V gA = (2 * s_aa) * A;
    gP[size_t(q)] += gA;
    gP[size_t(p)] -= gA;
    gw[size_t(p)] += 0.5 * s_aq;
    gw[size_t(q)] -= 0.5 * s_aq;
  }

  // 2D: h = s (A x Q) / |A| (the top level). 3D: the in-face height h = N / (L M), N = S_aa S_bq - S_aq S_ab,
  // L = |A|, M = |A x B|, differentiated in A and B (the dot products with Q are functions of the weights:
  // S_aq = (S_aa + w_p - w_q) / 2, S_bq = (S_bb + w_p - w_t) / 2). M's partials are (B x m) / M and (m x A) / M
  // with m = A x B, from cross products: through the dot products (S_bb A - S_ab B, ...) they cancel ~1/sin of
  // the angle at p.
  void adjoint_height(const EdgeHeight<D, T>& g, const T& bar, std::array<V, D + 1>& gP, V& gc,
                      std::array<T, D + 1>& gw) const {
    const V A = P[size_t(g.q)] - P[size_t(g.p)], B = P[size_t(g.t)] - P[size_t(g.p)];
    if constexpr (D == 2) {
      // 2D: h is the top level, s (A x Q) / L with Q = c - P_p and s the orientation of (A, B)
      const V Q = c - P[size_t(g.p)];
      const T ab = A[0] * B[1] - A[1] * B[0];
      const T k = select(ab > 0, bar, -bar) * inv_L[size_t(g.edge)];
      const V gA = V{{k * Q[1], -(k * Q[0])}} - (bar * g.h * g.inv_saa) * A;
      const V gQ = V{{-(k * A[1]), k * A[0]}};
      gP[size_t(g.q)] += gA;
      gc += gQ;
      gP[size_t(g.p)] -= gA + gQ;
      (void)gw;
    } else {
      const T s_aa = bar * (g.sbq * g.inv_LM - 0.5 * g.h * g.inv_saa), s_ab = -bar * g.saq * g.inv_LM;
      const T s_aq = -bar * g.sab * g.inv_LM, s_bq = bar * g.saa * g.inv_LM;
      // M times dM/dA, dM/dB, up to the sign of the face's normal
      const T s_m = g.face_sign * (-bar * g.h * g.inv_M2);
      const V& m = fh[size_t(g.face)].m;
      const V mA = cross(B, m), mB = cross(m, A);
      const V gA = (2 * s_aa + s_aq) * A + s_ab * B + s_m * mA;
      const V gB = s_bq * B + s_ab * A + s_m * mB;
      gP[size_t(g.q)] += gA;
      gP[size_t(g.t)] += gB;
      gP[size_t(g.p)] -= gA + gB;
      gw[size_t(g.p)] += 0.5 * (s_aq + s_bq);
      gw[size_t(g.q)] -= 0.5 * s_aq;
      gw[size_t(g.t)] -= 0.5 * s_bq;
      (void)gc;
    }
  }

  void adjoint_face(const FaceHeight<T>& f, const T& bar, std::array<V, D + 1>& gP, V& gc) const requires(D == 3) {
    // H = s (Q.m) / M; M's partials from cross products as in adjoint_height
    const V A = P[size_t(f.j)] - P[size_t(f.i)], B = P[size_t(f.k)] - P[size_t(f.i)], Q = c - P[size_t(f.i)];
    const T inv_M = f.inv_M;
    const T a = bar * f.s * inv_M, b = bar * f.H * inv_M * inv_M;
    const V gA = a * cross(B, Q) - b * cross(B, f.m);
    const V gB = a * cross(Q, A) - b * cross(f.m, A);
    const V gQ = a * f.m;
    gP[size_t(f.j)] += gA;
    gP[size_t(f.k)] += gB;
    gc += gQ;
    gP[size_t(f.i)] -= gA + gB + gQ;
  }

  // Chains dF/dc into positions and weights: gP (D+1 points) and gw (D+1 weights, or null), adding the direct
  // weight adjoints gw_direct of adjoint_edge and adjoint_height.
  void chain_center(const V& gc, const std::array<T, D + 1>& gw_direct, std::array<V, D + 1>& gP, T* gw) const {
    T sum = 0;
    for (int b = 1; b <= D; ++b) {
      const T lambda = dot(Ainv[size_t(b - 1)], gc);
      sum += lambda;
      gP[size_t(b)] += lambda * (P[size_t(b)] - c);
      if (gw) gw[b] = gw_direct[size_t(b)] - 0.5 * lambda;
    }
    gP[0] += sum * c;  // (c - P_0), P_0 = 0
    if (gw) gw[0] = gw_direct[0] + 0.5 * sum;
  }
};

// Orthonormal frame of a triangle embedded in R^3: local 2D coordinates of its vertices.
struct TriangleFrame {
  Vec3 origin, e1, e2;
  std::array<double, 6> local{};
  bool compute(const double* x) {
    origin = Vec3{{x[0], x[1], x[2]}};
    const Vec3 a{{x[3] - x[0], x[4] - x[1], x[5] - x[2]}}, b{{x[6] - x[0], x[7] - x[1], x[8] - x[2]}};
    const double la = std::sqrt(dot(a, a));
    if (!(la > 0)) return false;
    e1 = (1.0 / la) * a;
    const Vec3 bp = b - dot(b, e1) * e1;
    const double lb = std::sqrt(dot(bp, bp));
    // (only against a division by zero: the degeneracy test is the 2D one of SimplexFlags on `local`)
    if (!(lb > 0)) return false;
    e2 = (1.0 / lb) * bp;
    local = {0, 0, la, 0, dot(b, e1), lb};
    return true;
  }
  // Maps a local 2D vector (or point, with add_origin) back to R^3.
  void to_ambient(const double* v2, double* v3, bool add_origin) const {
    for (int i = 0; i < 3; ++i) v3[i] = v2[0] * e1[i] + v2[1] * e2[i] + (add_origin ? origin[i] : 0.0);
  }
};

// The vertex coordinates ((dim+1) * ambient) and weights (dim+1; 0 without weights) of top simplex t.
inline void load_simplex(const Mesh& mesh, int t, double* pts, double* w) {
  const int* v = mesh.simplex(t);
  for (int a = 0; a <= mesh.dim; ++a) {
    std::copy_n(mesh.point(v[a]), mesh.ambient_dim, pts + a * mesh.ambient_dim);
    w[a] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
  }
}

// The one dimension dispatch around SimplexFlags: builds the flags of one top simplex of any kind
// (tetrahedron, planar triangle, triangle in R^3 in its own plane) and calls
// kernel(const SimplexFlags<D>&, const TriangleFrame* frame_or_null) with D = dim; frame is the triangle's
// frame for a triangle in R^3 (its flags are in the frame's 2D coordinates), null otherwise. Returns false
// (kernel not called) when the simplex is degenerate. With kHeights = false only the circumcentre part of the
// flags is computed (compute_center).
template <bool kHeights = true, class Kernel>
bool visit_flags(int dim, int ambient, const double* points, const double* weights, Kernel&& kernel) {
  auto build = [&](auto& f, const double* x) {
    return kHeights ? f.compute(x, weights) : f.compute_center(x, weights);
  };
  if (dim == 3) {
    SimplexFlags<3> f;
    if (!build(f, points)) return false;
    kernel(f, static_cast<const TriangleFrame*>(nullptr));
    return true;
  }
  SimplexFlags<2> f;
  if (ambient == 2) {
    if (!build(f, points)) return false;
    kernel(f, static_cast<const TriangleFrame*>(nullptr));
    return true;
  }
  TriangleFrame frame;
  if (!frame.compute(points) || !build(f, frame.local.data())) return false;
  kernel(f, static_cast<const TriangleFrame*>(&frame));
  return true;
}

// The weighted circumcentre of the flags, in ambient coordinates (points: the simplex's vertices).
template <int D>
void flag_center(const SimplexFlags<D>& f, const TriangleFrame* frame, const double* points, double* out) {
  if (frame) {
    const double c2[2] = {f.c[0], f.c[1]};
    frame->to_ambient(c2, out, true);
  } else {
    for (int i = 0; i < D; ++i) out[i] = points[i] + f.c[i];
  }
}

// Evaluates a flag kernel on one top simplex of any kind and writes its gradients back in ambient
// coordinates. The kernel is called as
// kernel(const SimplexFlags<D>&, std::array<Vec<D>, D+1>* grad_points_or_null, double* grad_weights_or_null)
// and returns the energy. For a triangle in R^3 the energy depends on edge lengths and weights only, so the
// ambient gradient is the in-plane gradient mapped back by the frame (no normal component).
// Returns NaN when the simplex is degenerate.
template <class Kernel>
double evaluate_flags(int dim, int ambient, const double* points, const double* weights, double* grad_points,
                      double* grad_weights, Kernel&& kernel) {
  const bool want = grad_points || grad_weights;
  double gw_local[4];
  double* gw = grad_weights ? grad_weights : (want ? gw_local : nullptr);
  double e = std::numeric_limits<double>::quiet_NaN();
  visit_flags(dim, ambient, points, weights, [&]<int D>(const SimplexFlags<D>& f, const TriangleFrame* frame) {
    std::array<Vec<D>, D + 1> gP{};
    e = kernel(f, want ? &gP : nullptr, gw);
    if (!grad_points) return;
    for (int b = 0; b <= D; ++b) {
      if (frame) {
        const double g2[2] = {gP[size_t(b)][0], gP[size_t(b)][1]};
        frame->to_ambient(g2, grad_points + 3 * b, false);
      } else {
        for (int i = 0; i < D; ++i) grad_points[D * b + i] = gP[size_t(b)][i];
      }
    }
  });
  return e;
}

}  // namespace hot::detail
