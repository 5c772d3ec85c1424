// Hodge-star error metrics (Section 3): means of a field over every k-simplex and over its dual cell, the
// latter assembled from the flag pieces of the top simplices; Grundmann-Moller quadrature; circumcentre
// placement counts.
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "hot/core/dec.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {

double factorial(int n) {
  double f = 1;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

double binomial(int n, int k) { return factorial(n) / (factorial(k) * factorial(n - k)); }

// Every beta in N^parts with |beta| = total, appended to out (parts entries each).
void compositions(int parts, int total, std::vector<int>& current, std::vector<int>& out) {
  if (int(current.size()) == parts - 1) {
    current.push_back(total);
    out.insert(out.end(), current.begin(), current.end());
    current.pop_back();
    return;
  }
  for (int v = 0; v <= total; ++v) {
    current.push_back(v);
    compositions(parts, total - v, current, out);
    current.pop_back();
  }
}

double bounding_box_diagonal(const Mesh& mesh) {
  const int amb = mesh.ambient_dim;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int c = 0; c < amb; ++c) {
      lo[c] = std::min(lo[c], mesh.point(i)[c]);
      hi[c] = std::max(hi[c], mesh.point(i)[c]);
    }
  double diag = 0;
  for (int c = 0; c < amb; ++c)
    if (hi[c] >= lo[c]) diag += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  return std::sqrt(diag);
}

// Mean of f over the n-simplex with vertices v[0..n] (each `amb` coordinates, padded to 3 for f).
double simplex_mean(const SimplexQuadrature& q, int amb, const double* const* v, const ScalarField& f) {
  const int n = q.dim;
  double sum = 0;
  for (int p = 0; p < q.size(); ++p) {
    double x[3] = {0, 0, 0};
    const double* lam = q.barycentric.data() + size_t(p) * size_t(n + 1);
    for (int a = 0; a <= n; ++a)
      for (int c = 0; c < amb; ++c) x[c] += lam[a] * v[a][c];
    sum += q.weights[size_t(p)] * f(x);
  }
  return sum;
}

// The weighted circumcentre of the n-simplex pts[0..n] (each `amb` coordinates): hot::weighted_circumcenter.
bool circumcenter_small(int amb, int n, const double* pts, const double* w, double* out) {
  return weighted_circumcenter(amb, n, pts, w, out);
}

}  // namespace

const LineQuadrature& gauss_legendre(int n) {
  static const std::vector<LineQuadrature> rules = [] {
    std::vector<LineQuadrature> r(65);
    for (int m = 1; m <= 64; ++m) {
      LineQuadrature& q = r[size_t(m)];
      q.x.resize(size_t(m));
      q.w.resize(size_t(m));
      for (int i = 0; i < m; ++i) {
        double z = std::cos(M_PI * (i + 0.75) / (m + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it) {
          double p0 = 1, p1 = z;
          for (int k = 2; k <= m; ++k) {
            const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
            p0 = p1;
            p1 = p2;
          }
          dp = m * (z * p1 - p0) / (z * z - 1);
          const double dz = p1 / dp;
          z -= dz;
          if (std::abs(dz) < 1e-16) break;
        }
        // z descends with i, so x = (1 - z)/2 ascends; weights 2/((1-z^2)P'^2) halved for [0, 1].
        q.x[size_t(i)] = 0.5 * (1 - z);
        q.w[size_t(i)] = 1.0 / ((1 - z * z) * dp * dp);
      }
    }
    return r;
  }();
  return rules[size_t(std::clamp(n, 1, 64))];
}

SimplexQuadrature grundmann_moller(int n, int degree) {
  if (n < 0 || n > 3) throw Error("grundmann_moller: simplex dimension " + std::to_string(n) + " not in 0..3");
  SimplexQuadrature q;
  q.dim = n;
  if (n == 0) {
    q.barycentric = {1.0};
    q.weights = {1.0};
    return q;
  }
  const int s = std::max(0, (degree - 1 + 1) / 2);  // 2s+1 >= degree
  const int D = n + 2 * s + 1;
  for (int i = 0; i <= s; ++i) {
    // Grundmann & Moeller (1978): weight (-1)^i 2^{-2s} (D-2i)^{2s+1} / (i! (D-i)!) over the unit simplex of
    // volume 1/n!, points (2 beta_j + 1) / (D - 2i), |beta| = s - i; times n! to normalise to the mean.
    const double w = (i % 2 ? -1.0 : 1.0) * std::pow(2.0, -2 * s) * std::pow(double(D - 2 * i), 2 * s + 1) /
                     (factorial(i) * factorial(D - i)) * factorial(n);
    std::vector<int> betas, current;
    compositions(n + 1, s - i, current, betas);
    const int count = int(betas.size()) / (n + 1);
    for (int b = 0; b < count; ++b) {
      for (int j = 0; j <= n; ++j) q.barycentric.push_back((2.0 * betas[size_t(b * (n + 1) + j)] + 1) / (D - 2 * i));
      q.weights.push_back(w);
    }
  }
  return q;
}

ScalarField linear_field(const std::array<double, 3>& a, double b) {
  return [a, b](const double* x) { return a[0] * x[0] + a[1] * x[1] + a[2] * x[2] + b; };
}

ScalarField sine_field() {
  return [](const double* x) { return std::sin(2 * x[0]) * std::cos(3 * x[1]) + x[2]; };
}

namespace {

// ---- primal means: quadrature over sigma itself
void primal_integrals(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, int k, const SimplexQuadrature& qp,
                      const ScalarField& f, HodgeStarErrors& out) {
  const int amb = mesh.ambient_dim, nk = cx.count(k);
  tbb::parallel_for(0, nk, [&](int id) {
    const int* v = cx.cells[size_t(k)].data() + size_t(k + 1) * size_t(id);
    const double* pts[4];
    for (int a = 0; a <= k; ++a) pts[a] = mesh.point(v[a]);
    out.primal_integral[size_t(id)] = geom.primal_volume[size_t(k)][size_t(id)] * simplex_mean(qp, amb, pts, f);
  });
}

// Local k-subsimplices of a top simplex as vertex masks, in the local order of cx.top_cells[k].
std::vector<unsigned> local_masks_of(int d, int k) {
  const int s = d + 1;
  std::vector<unsigned> local_masks;
  if (k == 0) {
    for (int a = 0; a < s; ++a) local_masks.push_back(1u << a);
  } else if (k == d) {
    local_masks.push_back((1u << s) - 1);
  } else if (k == 1) {
    for (int e = 0; e < (d == 2 ? 3 : 6); ++e) {
      const int* ev = d == 2 ? kEdgeVertices2[e] : kEdgeVertices3[e];
      local_masks.push_back((1u << ev[0]) | (1u << ev[1]));
    }
  } else {  // d == 3, k == 2: face a is opposite local vertex a
    for (int a = 0; a < 4; ++a) local_masks.push_back(15u & ~(1u << a));
  }
  return local_masks;
}

// One top simplex: its vertices P, weights w and the circumcentre C[mask] of every vertex subset.
struct TopSimplexCentres {
  double P[4][3] = {}, w[4];
  double C[16][3] = {};
};

// Loads top simplex t; false when a circumcentre is not defined (a degenerate subset).
bool load_centres(const Mesh& mesh, int t, TopSimplexCentres& T) {
  const int s = mesh.dim + 1, amb = mesh.ambient_dim;
  const int* v = mesh.simplex(t);
  for (int a = 0; a < s; ++a) {
    std::copy_n(mesh.point(v[a]), amb, T.P[a]);
    T.w[a] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
  }
  // circumcentre of every vertex subset (mask) of T
  for (unsigned mask = 1; mask < (1u << s); ++mask) {
    double pts[12], ws[4];
    int n = 0;
    for (int a = 0; a < 4; ++a)
      if (a < s && (mask & (1u << a))) {
        for (int c = 0; c < amb; ++c) pts[n * amb + c] = T.P[a][c];
        ws[n++] = T.w[a];
      }
    if (!circumcenter_small(amb, n - 1, pts, ws, T.C[mask])) return false;
  }
  return true;
}

// The integral of f and the signed volume of the part of sigma's dual cell inside T: its flag pieces
// [c_sigma, .., c_T], one per ordering of the vertices of T not in sigma.
void dual_piece_integral(const TopSimplexCentres& T, int s, int amb, unsigned sigma, double inv_fact,
                         const SimplexQuadrature& qd, const ScalarField& f, double& integral, double& volume) {
  const auto& C = T.C;
  const auto& P = T.P;
  int rest[4], nr = 0, anchor = 0;
  for (int a = 0; a < s; ++a) {
    if (!(sigma & (1u << a)))
      rest[nr++] = a;
    else
      anchor = a;
  }
  integral = 0, volume = 0;
  do {
    unsigned mask = sigma;
    const double* corners[4] = {C[mask]};
    double vol = inv_fact;
    for (int j = 0; j < nr; ++j) {
      const unsigned next = mask | (1u << rest[j]);
      double diff[3] = {0, 0, 0}, len2 = 0, dir = 0;
      for (int c = 0; c < amb; ++c) {
        diff[c] = C[next][c] - C[mask][c];
        len2 += diff[c] * diff[c];
        dir += diff[c] * (P[rest[j]][c] - P[anchor][c]);
      }
      vol *= (dir < 0 ? -1.0 : 1.0) * std::sqrt(len2);
      mask = next;
      corners[j + 1] = C[mask];
    }
    volume += vol;
    if (vol != 0) integral += vol * simplex_mean(qd, amb, corners, f);
  } while (std::next_permutation(rest, rest + nr));
}

// ---- dual integrals: flag pieces [c_{M_0}, c_{M_1}, .., c_{M_{d-k}} = c_T], M_0 = sigma, one per ordering
// of the vertices of T not in sigma; legs are the signed distances between consecutive circumcentres.
void dual_integrals(const Mesh& mesh, const Complex& cx, int k, const SimplexQuadrature& qd, const ScalarField& f,
                    HodgeStarErrors& out) {
  const int d = mesh.dim, amb = mesh.ambient_dim, s = d + 1, m = mesh.num_simplices(), piece_dim = d - k;
  const std::vector<unsigned> local_masks = local_masks_of(d, k);
  const int nloc = int(local_masks.size());
  std::vector<double> local_integral(size_t(m) * size_t(nloc), 0.0), local_volume(size_t(m) * size_t(nloc), 0.0);
  std::vector<char> ok(size_t(m), 1);
  const double inv_fact = 1.0 / factorial(piece_dim);
  tbb::parallel_for(0, m, [&](int t) {
    TopSimplexCentres T;
    if (!load_centres(mesh, t, T)) {
      ok[size_t(t)] = 0;
      return;
    }
    for (int l = 0; l < nloc; ++l)
      dual_piece_integral(T, s, amb, local_masks[size_t(l)], inv_fact, qd, f,
                          local_integral[size_t(t) * size_t(nloc) + size_t(l)],
                          local_volume[size_t(t) * size_t(nloc) + size_t(l)]);
  });
  for (int t = 0; t < m; ++t)
    if (!ok[size_t(t)]) throw GeometryError("simplex " + std::to_string(t) + " is degenerate");
  // sequential scatter: deterministic
  for (int t = 0; t < m; ++t)
    for (int l = 0; l < nloc; ++l) {
      const int id = k == d ? t : cx.top_cells[size_t(k)][size_t(t) * size_t(nloc) + size_t(l)];
      out.dual_integral[size_t(id)] += local_integral[size_t(t) * size_t(nloc) + size_t(l)];
      out.dual_volume[size_t(id)] += local_volume[size_t(t) * size_t(nloc) + size_t(l)];
    }
}

// ---- densities and norms
void densities_and_norms(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, int k,
                         const HodgeStarErrorOptions& options, HodgeStarErrors& out) {
  const int d = mesh.dim, nk = cx.count(k), piece_dim = d - k;
  const double tiny = 1e-12 * std::pow(bounding_box_diagonal(mesh), piece_dim);
  const double bin = binomial(d, k);
  double star_l2 = 0, a_l2 = 0, b_l2 = 0;
  for (int id = 0; id < nk; ++id) {
    if (!options.include_boundary && cx.boundary[size_t(k)][size_t(id)]) continue;
    const double vp = geom.primal_volume[size_t(k)][size_t(id)], vd = out.dual_volume[size_t(id)];
    const double ip = out.primal_integral[size_t(id)], id_ = out.dual_integral[size_t(id)];
    ++out.evaluated;
    const double a = std::abs(vd / vp * ip - id_);
    out.star_cochain.l1 += a;
    a_l2 += a * a;
    out.star_cochain.linf = std::max(out.star_cochain.linf, a);
    if (!(std::abs(vd) > tiny)) {
      ++out.degenerate;
      continue;
    }
    const double e = std::abs(ip / vp - id_ / vd), w = std::abs(vp * vd) / bin;
    out.density[size_t(id)] = e;
    out.diamond[size_t(id)] = w;
    out.star.l1 += w * e;
    star_l2 += w * e * e;
    out.star.linf = std::max(out.star.linf, e);
    const double b = std::abs(vp) * e;
    out.inverse_cochain.l1 += b;
    b_l2 += b * b;
    out.inverse_cochain.linf = std::max(out.inverse_cochain.linf, b);
  }
  out.star.l2 = std::sqrt(star_l2);
  out.star_cochain.l2 = std::sqrt(a_l2);
  out.inverse_cochain.l2 = std::sqrt(b_l2);
}

}  // namespace

HodgeStarErrors hodge_star_errors(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, int k,
                                  const ScalarField& f, const HodgeStarErrorOptions& options) {
  const int d = std::clamp(mesh.dim, 2, 3), amb = std::clamp(mesh.ambient_dim, 2, 3);
  if (d != mesh.dim || amb != mesh.ambient_dim) throw Error("hodge_star_errors: meshes of dimension 2 or 3 only");
  if (k < 0 || k > d)
    throw Error("hodge_star_errors: no star *" + std::to_string(k) + " in dimension " + std::to_string(d));
  if (!f) throw Error("hodge_star_errors: empty field");
  const int nk = cx.count(k), piece_dim = d - k;
  const SimplexQuadrature qp = grundmann_moller(k, options.quadrature_degree);
  const SimplexQuadrature qd = grundmann_moller(piece_dim, options.quadrature_degree);

  HodgeStarErrors out;
  out.k = k;
  out.primal_integral.assign(size_t(nk), 0.0);
  out.dual_integral.assign(size_t(nk), 0.0);
  out.dual_volume.assign(size_t(nk), 0.0);
  out.density.assign(size_t(nk), 0.0);
  out.diamond.assign(size_t(nk), 0.0);
  primal_integrals(mesh, cx, geom, k, qp, f, out);
  dual_integrals(mesh, cx, k, qd, f, out);
  densities_and_norms(mesh, cx, geom, k, options, out);
  return out;
}

int count_far_circumcenters(const Mesh& mesh, const PrimalDual& geom, double fraction) {
  const int d = mesh.dim, amb = mesh.ambient_dim, s = d + 1, m = mesh.num_simplices();
  if (geom.circumcenters.size() != size_t(m) * size_t(amb))
    throw Error("count_far_circumcenters: the geometry does not belong to this mesh");
  const double limit = fraction * bounding_box_diagonal(mesh);
  int count = 0;
  for (int t = 0; t < m; ++t) {
    double dist2 = 0;
    for (int c = 0; c < amb; ++c) {
      double b = 0;
      for (int a = 0; a < s; ++a) b += mesh.point(mesh.simplex(t)[a])[c];
      const double diff = geom.circumcenters[size_t(t) * size_t(amb) + size_t(c)] - b / s;
      dist2 += diff * diff;
    }
    if (std::sqrt(dist2) > limit) ++count;
  }
  return count;
}

}  // namespace hot
