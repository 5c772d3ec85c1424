// Single-simplex geometry: weighted circumcentres (Eq. 7), volumes.
#include <Eigen/Dense>
#include <cmath>

#include "hot/core/predicates.hpp"
#include "hot/core/geometry.hpp"

namespace hot {

namespace {
// Solves for the barycentric coordinates of the weighted circumcentre of a k-simplex in R^ambient.
// With E = [x_a - x_0]_{a=1..k} and G = E^T E, the circumcentre c = x_0 + E mu satisfies
// 2 (x_a - x_0).(c - x_0) = |x_a - x_0|^2 + w_0 - w_a (equal power to x_0 and x_a). Fixed sizes (no
// allocation): K = k, 1..3, ambient <= 3.
template <int K>
bool circumcenter_coordinates_fixed(int ambient, const double* p, const double* w, double* mu) {
  Eigen::Matrix<double, 3, K> E = Eigen::Matrix<double, 3, K>::Zero();  // rows >= ambient stay zero
  Eigen::Matrix<double, K, 1> r;
  for (int a = 1; a <= K; ++a) {
    double l2 = 0;
    for (int c = 0; c < ambient; ++c) {
      const double diff = p[a * ambient + c] - p[c];
      E(c, a - 1) = diff;
      l2 += diff * diff;
    }
    r(a - 1) = 0.5 * (l2 + (w ? w[0] - w[a] : 0.0));
  }
  if (is_degenerate_simplex(K, ambient, p)) return false;
  const Eigen::Matrix<double, K, K> G = E.transpose() * E;
  const Eigen::Matrix<double, K, 1> m = G.fullPivLu().solve(r);
  if (!m.allFinite()) return false;
  for (int a = 0; a < K; ++a) mu[a] = m(a);
  return true;
}

bool circumcenter_coordinates(int ambient, int k, const double* p, const double* w, double* mu) {
  switch (k) {
    case 1: return circumcenter_coordinates_fixed<1>(ambient, p, w, mu);
    case 2: return circumcenter_coordinates_fixed<2>(ambient, p, w, mu);
    case 3: return circumcenter_coordinates_fixed<3>(ambient, p, w, mu);
    default: return false;
  }
}
}  // namespace

bool weighted_circumcenter(int ambient, int k, const double* points, const double* w, double* out) {
  if (k == 0) {
    for (int c = 0; c < ambient; ++c) out[c] = points[c];
    return true;
  }
  double mu[3];
  if (!circumcenter_coordinates(ambient, k, points, w, mu)) return false;
  for (int c = 0; c < ambient; ++c) {
    double v = points[c];
    for (int a = 1; a <= k; ++a) v += mu[a - 1] * (points[a * ambient + c] - points[c]);
    out[c] = v;
  }
  return true;
}

bool weighted_circumcenter_barycentric(int ambient, int k, const double* points, const double* w, double* bary) {
  if (k == 0) {
    bary[0] = 1;
    return true;
  }
  double mu[3];
  if (!circumcenter_coordinates(ambient, k, points, w, mu)) return false;
  double sum = 0;
  for (int a = 1; a <= k; ++a) {
    bary[a] = mu[a - 1];
    sum += mu[a - 1];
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
          a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6.0;
}

}  // namespace hot

#include "flag_geometry.hpp"

namespace hot {

bool is_degenerate_simplex(int k, int ambient, const double* points) {
  if (k < 1 || k > ambient || ambient > 3) return true;
  if (k == 1) {
    double l2 = 0;
    for (int c = 0; c < ambient; ++c) l2 += (points[ambient + c] - points[c]) * (points[ambient + c] - points[c]);
    return !(l2 > 0 && std::isfinite(l2));
  }
  // the flags' own test (their circumcentre part, without weights: the determinant does not depend on them)
  return !detail::visit_flags</*kHeights=*/false>(k, ambient, points, nullptr,
                                                  [](const auto&, const detail::TriangleFrame*) {});
}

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
  return detail::visit_flags(dim, ambient, points, w,
                             [&]<int D>(const detail::SimplexFlags<D>& f, const detail::TriangleFrame* frame) {
                               copy_distances(f, out);
                               detail::flag_center(f, frame, points, out.center.data());
                             });
}

}  // namespace hot

#include <tbb/parallel_for.h>

#include <limits>

namespace hot {

std::vector<double> weighted_circumcenters(const Mesh& mesh) {
  const int d = mesh.dim, amb = mesh.ambient_dim, m = mesh.num_simplices();
  std::vector<double> out(size_t(m) * size_t(amb));
  tbb::parallel_for(tbb::blocked_range<int>(0, m, 2048), [&](const tbb::blocked_range<int>& r) {
    double pts[12], w[4];
    for (int t = r.begin(); t < r.end(); ++t) {
      detail::load_simplex(mesh, t, pts, w);
      double* c = out.data() + size_t(t) * size_t(amb);
      // The flags' circumcentre: the same numbers, and the same degeneracy test, as the energies and the
      // dual volumes.
      const bool ok = detail::visit_flags</*kHeights=*/false>(
          d, amb, pts, w, [&]<int D>(const detail::SimplexFlags<D>& f, const detail::TriangleFrame* frame) {
            detail::flag_center(f, frame, pts, c);
          });
      if (!ok)
        for (int i = 0; i < amb; ++i) c[i] = std::numeric_limits<double>::quiet_NaN();
    }
  });
  return out;
}

}  // namespace hot
