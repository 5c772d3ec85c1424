#pragma once
// The two floating-point tests of the regularity certificate (regularity.cpp) and of the flips towards it
// (flips.cpp), each with the relative safety margin kRegularityMargin: a sign, or 0 when the value is within
// the margin of zero (round-off could have it either way; the callers then leave the decision to CGAL's exact
// predicates).
#include <cmath>
#include <cstddef>
#include <span>

#include "hot/core/regularity.hpp"

namespace hot::detail {

template <int D>
struct RegularityTests {
  std::span<const double> x, w;

  const double* point(int v) const { return x.data() + size_t(v) * D; }
  double weight(int v) const { return w.empty() ? 0.0 : w[size_t(v)]; }

  // The orientation of simplex v (D + 1 vertices), relative to the product of its edge lengths from v[0].
  int orientation(const int* v) const {
    const double* p0 = point(v[0]);
    double e[D][D], scale = 1;
    for (int a = 1; a <= D; ++a) {
      double l2 = 0;
      for (int c = 0; c < D; ++c) {
        e[a - 1][c] = point(v[a])[c] - p0[c];
        l2 += e[a - 1][c] * e[a - 1][c];
      }
      scale *= std::sqrt(l2);
    }
    double det;
    if constexpr (D == 2)
      det = e[0][0] * e[1][1] - e[0][1] * e[1][0];
    else
      det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
            e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    return det > kRegularityMargin * scale ? 1 : det < -kRegularityMargin * scale ? -1 : 0;
  }

  // The side of vertex p of the orthosphere (weighted circumsphere) of simplex v: its power distance, relative
  // to v[0] (no cancellation of |c|^2): 1 outside (the facet between them is locally regular), -1 inside.
  int power_side(const int* v, int p) const {
    const double* p0 = point(v[0]);
    const double w0 = weight(v[0]);
    double A[D][D], r[D];
    for (int a = 1; a <= D; ++a) {
      double l2 = 0;
      for (int c = 0; c < D; ++c) {
        A[a - 1][c] = point(v[a])[c] - p0[c];
        l2 += A[a - 1][c] * A[a - 1][c];
      }
      r[a - 1] = 0.5 * (l2 - (weight(v[a]) - w0));
    }
    // c (relative to p0) solves A c = r: Cramer's rule.
    double c[D];
    if constexpr (D == 2) {
      const double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
      if (!(std::abs(det) > 0)) return 0;
      c[0] = (r[0] * A[1][1] - A[0][1] * r[1]) / det;
      c[1] = (A[0][0] * r[1] - r[0] * A[1][0]) / det;
    } else {
      const double m00 = A[1][1] * A[2][2] - A[1][2] * A[2][1], m01 = A[1][0] * A[2][2] - A[1][2] * A[2][0],
                   m02 = A[1][0] * A[2][1] - A[1][1] * A[2][0];
      const double det = A[0][0] * m00 - A[0][1] * m01 + A[0][2] * m02;
      if (!(std::abs(det) > 0)) return 0;
      const double inv = 1.0 / det;
      c[0] = (r[0] * m00 - A[0][1] * (r[1] * A[2][2] - A[1][2] * r[2]) + A[0][2] * (r[1] * A[2][1] - A[1][1] * r[2])) *
             inv;
      c[1] = (A[0][0] * (r[1] * A[2][2] - A[1][2] * r[2]) - r[0] * m01 + A[0][2] * (A[1][0] * r[2] - r[1] * A[2][0])) *
             inv;
      c[2] = (A[0][0] * (A[1][1] * r[2] - r[1] * A[2][1]) - A[0][1] * (A[1][0] * r[2] - r[1] * A[2][0]) + r[0] * m02) *
             inv;
    }
    double q2 = 0, qc = 0, c2 = 0;
    for (int k = 0; k < D; ++k) {
      const double q = point(p)[k] - p0[k];
      q2 += q * q;
      qc += q * c[k];
      c2 += c[k] * c[k];
    }
    const double dw = weight(p) - w0;
    const double value = q2 - 2 * qc - dw;
    const double magnitude = q2 + 2 * std::sqrt(q2 * c2) + std::abs(dw);
    if (!std::isfinite(value)) return 0;
    return value > kRegularityMargin * magnitude ? 1 : value < -kRegularityMargin * magnitude ? -1 : 0;
  }

  // The side of point s of the facet of simplex v opposite its local vertex a: 1 strictly on v[a]'s side (for a
  // hull facet: inside), -1 strictly beyond.
  int facet_side(const int* v, int a, int s) const {
    int f[D], k = 0;
    for (int b = 0; b <= D; ++b)
      if (b != a) f[k++] = v[b];
    const double* f0 = point(f[0]);
    double n[D];
    if constexpr (D == 2) {
      n[0] = -(point(f[1])[1] - f0[1]);
      n[1] = point(f[1])[0] - f0[0];
    } else {
      double e1[3], e2[3];
      for (int c = 0; c < 3; ++c) {
        e1[c] = point(f[1])[c] - f0[c];
        e2[c] = point(f[2])[c] - f0[c];
      }
      n[0] = e1[1] * e2[2] - e1[2] * e2[1];
      n[1] = e1[2] * e2[0] - e1[0] * e2[2];
      n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    }
    double side_a = 0, side_s = 0, n2 = 0, ds2 = 0;
    for (int c = 0; c < D; ++c) {
      side_a += n[c] * (point(v[a])[c] - f0[c]);
      side_s += n[c] * (point(s)[c] - f0[c]);
      n2 += n[c] * n[c];
      ds2 += (point(s)[c] - f0[c]) * (point(s)[c] - f0[c]);
    }
    if (side_a < 0) side_s = -side_s;
    const double margin = kRegularityMargin * std::sqrt(n2 * ds2);
    return side_s > margin ? 1 : side_s < -margin ? -1 : 0;
  }
};

// The hull facet next to hull facet (t, a) (t's facet opposite its local vertex a, no simplex beyond) across the
// ridge that omits t's local vertex `omit` (!= a), found by rotating around the ridge through the simplices: its
// simplex, the slot of that facet there, and its vertex off the ridge; all -1 if the rotation does not close
// (not a valid triangulation).
struct HullNeighbor {
  int simplex = -1, slot = -1, far = -1;
};
template <int D>
HullNeighbor adjacent_hull_facet(std::span<const int> simplices, std::span<const int> neighbors, int t, int a,
                                 int omit) {
  constexpr int S = D + 1;
  const auto simplex = [&](int u) { return simplices.data() + size_t(u) * S; };
  int ridge[D - 1] = {}, k = 0;
  for (int b = 0; b < S; ++b)
    if (b != a && b != omit) ridge[k++] = simplex(t)[b];
  const auto on_ridge = [&](int vertex) {
    for (int r = 0; r < D - 1; ++r)
      if (ridge[r] == vertex) return true;
    return false;
  };
  int cur = t, opp = omit;
  for (int guard = 0; guard < 4096; ++guard) {
    const int* v = simplex(cur);
    // the vertex of cur on the facet opposite opp that is not on the ridge
    int other = -1;
    for (int b = 0; b < S; ++b)
      if (b != opp && !on_ridge(v[b])) other = v[b];
    const int nxt = neighbors[size_t(cur) * S + size_t(opp)];
    if (nxt < 0) return {cur, opp, other};
    opp = -1;
    for (int b = 0; b < S; ++b)
      if (simplex(nxt)[b] == other) opp = b;
    if (opp < 0) return {};
    cur = nxt;
  }
  return {};
}

}  // namespace hot::detail
