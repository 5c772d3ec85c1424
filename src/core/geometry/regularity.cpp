// Floating-point certificate that a triangulation is the regular triangulation of its vertices
// (see include/hot/core/regularity.hpp).
#include "hot/core/regularity.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <array>
#include <cmath>
#include <vector>

namespace hot {

namespace {

struct Counts {
  int inverted = 0, non_convex = 0, non_regular = 0;
  Counts operator+(const Counts& o) const {
    return {inverted + o.inverted, non_convex + o.non_convex, non_regular + o.non_regular};
  }
};

template <int D>
struct Checker {
  std::span<const double> x, w;
  std::span<const int> simplices, neighbors;
  bool hull_test = true;  // false: a sub-complex, its boundary facets not tested
  static constexpr int S = D + 1;

  const double* point(int v) const { return x.data() + size_t(v) * D; }
  double weight(int v) const { return w.empty() ? 0.0 : w[size_t(v)]; }
  const int* simplex(int t) const { return simplices.data() + size_t(t) * S; }
  int neighbor(int t, int a) const { return neighbors[size_t(t) * S + size_t(a)]; }
  static int local_index(const int* v, int vertex) {
    for (int a = 0; a < S; ++a)
      if (v[a] == vertex) return a;
    return -1;
  }

  // Strictly positively oriented, beyond the margin relative to the edge lengths.
  bool oriented(const int* v) const {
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
    return det > kRegularityMargin * scale;
  }

  // Power distance of vertex p to the orthosphere of simplex v, relative to v[0] (no cancellation of |c|^2),
  // strictly positive beyond the margin.
  bool outside_orthosphere(const int* v, int p) const {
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
      if (!(std::abs(det) > 0)) return false;
      c[0] = (r[0] * A[1][1] - A[0][1] * r[1]) / det;
      c[1] = (A[0][0] * r[1] - r[0] * A[1][0]) / det;
    } else {
      const double m00 = A[1][1] * A[2][2] - A[1][2] * A[2][1], m01 = A[1][0] * A[2][2] - A[1][2] * A[2][0],
                   m02 = A[1][0] * A[2][1] - A[1][1] * A[2][0];
      const double det = A[0][0] * m00 - A[0][1] * m01 + A[0][2] * m02;
      if (!(std::abs(det) > 0)) return false;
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
    return std::isfinite(value) && value > kRegularityMargin * magnitude;
  }

  // Signed side of point s relative to the hull facet of simplex v opposite local vertex a: positive when s is
  // strictly on the same side as v[a] (inside), beyond the margin.
  bool strictly_inside(const int* v, int a, int s) const {
    int f[D], k = 0;
    for (int b = 0; b < S; ++b)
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
    return side_s > kRegularityMargin * std::sqrt(n2 * ds2);
  }

  // The far vertex of the hull facet adjacent to hull facet (t, a) across the ridge that omits facet vertex
  // `omit` (a local index of t, != a), found by rotating around the ridge through the simplices; -1 if the
  // rotation does not close (not a valid triangulation).
  int adjacent_hull_vertex(int t, int a, int omit) const {
    int cur = t, opp = omit;
    // the ridge vertices (global ids)
    int ridge[D - 1] = {}, k = 0;
    for (int b = 0; b < S; ++b)
      if (b != a && b != omit) ridge[k++] = simplex(t)[b];
    auto on_ridge = [&](int vertex) {
      for (int r = 0; r < D - 1; ++r)
        if (ridge[r] == vertex) return true;
      return false;
    };
    for (int guard = 0; guard < 4096; ++guard) {
      const int* v = simplex(cur);
      // the vertex of cur on the facet opposite opp that is not on the ridge
      int other = -1;
      for (int b = 0; b < S; ++b)
        if (b != opp && !on_ridge(v[b])) other = v[b];
      const int nxt = neighbor(cur, opp);
      if (nxt < 0) return other;
      opp = local_index(simplex(nxt), other);
      if (opp < 0) return -1;
      cur = nxt;
    }
    return -1;
  }

  Counts simplex_counts(int t) const {
    Counts out;
    const int* v = simplex(t);
    if (!oriented(v)) ++out.inverted;
    for (int a = 0; a < S; ++a) {
      const int nb = neighbor(t, a);
      if (nb >= 0) {
        if (nb < t) continue;  // each interior facet once
        const int* u = simplex(nb);
        int opposite = -1;
        for (int b = 0; b < S; ++b)
          if (local_index(v, u[b]) < 0) opposite = u[b];
        if (opposite < 0 || !outside_orthosphere(v, opposite)) ++out.non_regular;
      } else if (hull_test) {
        for (int omit = 0; omit < S; ++omit) {
          if (omit == a) continue;
          const int s = adjacent_hull_vertex(t, a, omit);
          if (s < 0 || !strictly_inside(v, a, s)) ++out.non_convex;
        }
      }
    }
    return out;
  }
};

template <int D>
RegularityCheck run(std::span<const double> x, std::span<const double> w, std::span<const int> simplices,
                    std::span<const int> neighbors, bool hull_test) {
  const Checker<D> checker{x, w, simplices, neighbors, hull_test};
  const int m = int(simplices.size() / size_t(D + 1)), n = int(x.size() / size_t(D));
  const Counts c = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, m, 1024), Counts{},
      [&](const tbb::blocked_range<int>& r, Counts acc) {
        for (int t = r.begin(); t < r.end(); ++t) acc = acc + checker.simplex_counts(t);
        return acc;
      },
      [](const Counts& a, const Counts& b) { return a + b; });
  RegularityCheck out;
  out.inverted = c.inverted;
  out.non_convex = c.non_convex;
  out.non_regular = c.non_regular;
  std::vector<char> used(size_t(n), 0);
  for (int v : simplices) used[size_t(v)] = 1;
  for (char u : used) out.unreferenced += !u;
  out.regular = m > 0 && out.inverted == 0 && out.non_convex == 0 && out.non_regular == 0 && out.unreferenced == 0;
  return out;
}

}  // namespace

RegularityCheck check_regular_triangulation(int dim, std::span<const double> positions, std::span<const double> weights,
                                            std::span<const int> simplices, std::span<const int> neighbors) {
  if (neighbors.size() != simplices.size()) return {};
  if (dim == 2) return run<2>(positions, weights, simplices, neighbors, true);
  if (dim == 3) return run<3>(positions, weights, simplices, neighbors, true);
  return {};
}

RegularityCheck check_locally_regular(int dim, std::span<const double> positions, std::span<const double> weights,
                                      std::span<const int> simplices, std::span<const int> neighbors) {
  if (neighbors.size() != simplices.size()) return {};
  if (dim == 2) return run<2>(positions, weights, simplices, neighbors, false);
  if (dim == 3) return run<3>(positions, weights, simplices, neighbors, false);
  return {};
}

}  // namespace hot
