// Single-simplex geometry: weighted circumcentres (Eq. 7), volumes.
#include <Eigen/Dense>
#include <cmath>

#include "hot/geometry.hpp"

namespace hot {

namespace {
// Solves for the barycentric coordinates of the weighted circumcentre of a k-simplex in R^ambient.
// With E = [x_a - x_0]_{a=1..k} and G = E^T E, the circumcentre c = x_0 + E mu satisfies
// 2 (x_a - x_0).(c - x_0) = |x_a - x_0|^2 + w_0 - w_a (equal power to x_0 and x_a).
bool circumcenter_coordinates(int ambient, int k, const double* p, const double* w, Eigen::VectorXd& mu) {
  Eigen::MatrixXd E(ambient, k);
  Eigen::VectorXd r(k);
  for (int a = 1; a <= k; ++a) {
    double l2 = 0;
    for (int c = 0; c < ambient; ++c) {
      const double diff = p[a * ambient + c] - p[c];
      E(c, a - 1) = diff;
      l2 += diff * diff;
    }
    r(a - 1) = 0.5 * (l2 + (w ? w[0] - w[a] : 0.0));
  }
  const Eigen::MatrixXd G = E.transpose() * E;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(G);
  // Degenerate when the Gram determinant vanishes relative to the edge lengths.
  const double scale = G.diagonal().maxCoeff();
  const double det = G.determinant();
  if (!(scale > 0) || !(std::abs(det) > 1e-28 * std::pow(scale, k))) return false;
  mu = G.fullPivLu().solve(r);
  return mu.allFinite();
}
}  // namespace

bool weighted_circumcenter(int ambient, int k, const double* points, const double* w, double* out) {
  if (k == 0) {
    for (int c = 0; c < ambient; ++c) out[c] = points[c];
    return true;
  }
  Eigen::VectorXd mu;
  if (!circumcenter_coordinates(ambient, k, points, w, mu)) return false;
  for (int c = 0; c < ambient; ++c) {
    double v = points[c];
    for (int a = 1; a <= k; ++a) v += mu(a - 1) * (points[a * ambient + c] - points[c]);
    out[c] = v;
  }
  return true;
}

bool weighted_circumcenter_barycentric(int ambient, int k, const double* points, const double* w,
                                       double* bary) {
  if (k == 0) {
    bary[0] = 1;
    return true;
  }
  Eigen::VectorXd mu;
  if (!circumcenter_coordinates(ambient, k, points, w, mu)) return false;
  double sum = 0;
  for (int a = 1; a <= k; ++a) {
    bary[a] = mu(a - 1);
    sum += mu(a - 1);
  }
  bary[0] = 1 - sum;
  return true;
}

double simplex_volume(int ambient, int k, const double* points) {
  if (k == 0) return 1.0;
  Eigen::MatrixXd E(ambient, k);
  for (int a = 1; a <= k; ++a)
    for (int c = 0; c < ambient; ++c) E(c, a - 1) = points[a * ambient + c] - points[c];
  double fact = 1;
  for (int i = 2; i <= k; ++i) fact *= i;
  const double gram = (E.transpose() * E).determinant();
  return std::sqrt(std::max(gram, 0.0)) / fact;
}

double signed_volume(int dim, const double* p) {
  if (dim == 2) {
    return 0.5 * ((p[2] - p[0]) * (p[5] - p[1]) - (p[3] - p[1]) * (p[4] - p[0]));
  }
  const double a[3] = {p[3] - p[0], p[4] - p[1], p[5] - p[2]};
  const double b[3] = {p[6] - p[0], p[7] - p[1], p[8] - p[2]};
  const double c[3] = {p[9] - p[0], p[10] - p[1], p[11] - p[2]};
  return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
}

}  // namespace hot

#include "flag_geometry.hpp"

namespace hot {

namespace {
template <int D>
void copy_distances(const detail::SimplexFlags<D>& f, SimplexDistances& out) {
  out.dim = D;
  for (int e = 0; e < f.E; ++e) {
    out.edge_length[size_t(e)] = f.L[size_t(e)];
    out.d_first[size_t(e)] = f.dp[size_t(e)];
  }
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) out.h[0][size_t(e)] = f.eh[size_t(e)].h;
  } else {
    for (int a = 0; a < 4; ++a) {
      out.H[size_t(a)] = f.fh[size_t(a)].H;
      for (int s = 0; s < 3; ++s) out.h[size_t(a)][size_t(s)] = f.eh[size_t(3 * a + s)].h;
    }
  }
}
}  // namespace

bool simplex_distances(int dim, int ambient, const double* points, const double* w, SimplexDistances& out) {
  out = SimplexDistances{};
  if (dim == 3) {
    detail::SimplexFlags<3> f;
    if (!f.compute(points, w)) return false;
    copy_distances(f, out);
    for (int i = 0; i < 3; ++i) out.center[size_t(i)] = points[i] + f.c[i];
    return true;
  }
  detail::SimplexFlags<2> f;
  if (ambient == 2) {
    if (!f.compute(points, w)) return false;
    copy_distances(f, out);
    for (int i = 0; i < 2; ++i) out.center[size_t(i)] = points[i] + f.c[i];
    return true;
  }
  detail::TriangleFrame frame;
  if (!frame.compute(points) || !f.compute(frame.local.data(), w)) return false;
  copy_distances(f, out);
  const double c2[2] = {f.c[0], f.c[1]};
  frame.to_ambient(c2, out.center.data(), true);
  return true;
}

}  // namespace hot
