#pragma once
// Independent helpers for the numerical-verification tests (tests/core/: geometry, energies, dual cells,
// precision, ...). Core only: Eigen and hot::Mesh, no CGAL, so that the tests of core code link only hot::core.
//
// Nothing here calls into hot's src/ internals or reuses its formulas:
//   * weighted circumcentres come from an n x n Eigen solve in ABSOLUTE ambient coordinates (equal-power rows
//     plus rows pinning c to the affine hull through an orthogonal complement from a full QR);
//   * signed distances between consecutive circumcentres are measured geometrically (projection of
//     c_up - c_low onto the unit direction of the new vertex orthogonal to the lower face);
//   * integrals use a Grundmann-Moller simplex rule (self-tested in tests/core/geometry_test.cpp);
//   * regular triangulations are built by gift wrapping on the lifted points and validated globally
//     (every other point has power >= the orthosphere's power, hull facets have all points on one side);
//     tests/cgal/reference_test.cpp checks that they are CGAL's;
//   * the HOT_{2,2} energies are re-assembled sigma by sigma from the primal simplices and the dual cells
//     built from the circumcentres, as in the definition (1/binom(d,k)) [|*s| int_s + |s| int_{*s}];
//   * meshes that are not regular (any simplicial mesh with weights is valid input for the energies): jittered
//     grids of the unit square (random diagonals) and cube (the 6 Kuhn tetrahedra of every cube), bumpy surfaces.
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot_test {

// n random points in the unit square / cube (dim x n) with weights uniform in +-weight_scale/2 times the squared
// spacing (1/n)^(2/dim) (the regularity tests, core and CGAL).
struct Points {
  std::vector<double> x, w;
};

inline Points random_points(int dim, int n, unsigned seed, double weight_scale) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Points p;
  p.x.resize(size_t(dim * n));
  for (double& v : p.x) v = u(rng);
  p.w.resize(size_t(n));
  const double h2 = std::pow(1.0 / n, 2.0 / dim);
  for (double& v : p.w) v = weight_scale * h2 * (u(rng) - 0.5);
  return p;
}

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

inline double factorial(int n) {
  double f = 1;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}
inline double binom(int n, int k) { return factorial(n) / (factorial(k) * factorial(n - k)); }

inline Vec vertex(const hot::Mesh& m, int i) {
  Vec v(m.ambient_dim);
  for (int c = 0; c < m.ambient_dim; ++c) v(c) = m.point(i)[c];
  return v;
}
inline double weight_of(const hot::Mesh& m, int i) { return m.weights.empty() ? 0.0 : m.weights[size_t(i)]; }

// ---- single simplices ----------------------------------------------------------------------------------

// Weighted circumcentre of p[0..k] (points of R^n): the point of their affine hull with equal power
// |c - p_a|^2 - w_a to all of them. Solves, in absolute coordinates,
//   2 (p_a - p_0) . c = |p_a|^2 - |p_0|^2 - w_a + w_0     (a = 1..k)
//   q_r . c = q_r . p_0                                      (q_r: orthonormal complement of the edges)
// Returns false when the simplex is degenerate.
inline bool circumcenter(const std::vector<Vec>& p, const std::vector<double>& w, Vec& c) {
  const int k = int(p.size()) - 1, n = int(p[0].size());
  if (k == 0) {
    c = p[0];
    return true;
  }
  Mat E(n, k);
  for (int a = 1; a <= k; ++a) E.col(a - 1) = p[size_t(a)] - p[0];
  Mat A(n, n);
  Vec b(n);
  for (int a = 1; a <= k; ++a) {
    A.row(a - 1) = 2.0 * E.col(a - 1).transpose();
    b(a - 1) = p[size_t(a)].squaredNorm() - p[0].squaredNorm() - w[size_t(a)] + w[0];
  }
  if (k < n) {
    Eigen::HouseholderQR<Mat> qr(E);
    const Mat Q = qr.householderQ() * Mat::Identity(n, n);
    for (int r = k; r < n; ++r) {
      A.row(r) = Q.col(r).transpose();
      b(r) = Q.col(r).dot(p[0]);
    }
  }
  Eigen::FullPivLU<Mat> lu(A);
  lu.setThreshold(1e-12);
  if (lu.rank() < n) return false;
  c = lu.solve(b);
  return c.allFinite();
}

inline Vec circumcenter(const std::vector<Vec>& p, const std::vector<double>& w) {
  Vec c;
  if (!circumcenter(p, w, c)) c = Vec::Constant(p[0].size(), std::nan(""));
  return c;
}

// Unsigned k-volume of the k-simplex p[0..k] in R^n (1 for a point).
inline double measure(const std::vector<Vec>& p) {
  const int k = int(p.size()) - 1, n = int(p[0].size());
  if (k == 0) return 1.0;
  Mat E(n, k);
  for (int a = 1; a <= k; ++a) E.col(a - 1) = p[size_t(a)] - p[0];
  return std::sqrt(std::max(0.0, (E.transpose() * E).determinant())) / factorial(k);
}

// Signed d-volume of a full-dimensional simplex.
inline double signed_measure(const std::vector<Vec>& p) {
  const int d = int(p.size()) - 1;
  Mat E(d, d);
  for (int a = 1; a <= d; ++a) E.col(a - 1) = p[size_t(a)] - p[0];
  return E.determinant() / factorial(d);
}

// Unit vector along the component of (v - S_0) orthogonal to aff(S).
inline Vec away_direction(const std::vector<Vec>& S, const Vec& v) {
  Vec u = v - S[0];
  const int k = int(S.size()) - 1;
  if (k > 0) {
    Mat E(u.size(), k);
    for (int a = 1; a <= k; ++a) E.col(a - 1) = S[size_t(a)] - S[0];
    u -= E * E.colPivHouseholderQr().solve(u);
  }
  return u / u.norm();
}

// Signed distance from the circumcentre cS of face S to the circumcentre cSv of S + {v}: positive when cSv lies
// on the side of aff(S) (within aff(S + v)) where v is.
inline double signed_offset(const std::vector<Vec>& S, const Vec& v, const Vec& cS, const Vec& cSv) {
  return (cSv - cS).dot(away_direction(S, v));
}

// Barycentric coordinates of x (in the affine hull) with respect to the simplex p[0..k].
inline Vec barycentric(const std::vector<Vec>& p, const Vec& x) {
  const int k = int(p.size()) - 1;
  Mat E(x.size(), k);
  for (int a = 1; a <= k; ++a) E.col(a - 1) = p[size_t(a)] - p[0];
  const Vec mu = E.colPivHouseholderQr().solve(Vec(x - p[0]));
  Vec bary(k + 1);
  bary(0) = 1 - mu.sum();
  bary.tail(k) = mu;
  return bary;
}

// A weighted k-simplex of R^amb: (k+1) points, flat, and their weights; sub() is the face of the given local
// vertices.
struct Simplex {
  int amb = 2, k = 2;
  std::vector<double> flat;  // (k+1) * amb
  std::vector<double> w;
  std::vector<Vec> pts() const {
    std::vector<Vec> p;
    for (int a = 0; a <= k; ++a) p.push_back(Eigen::Map<const Vec>(flat.data() + a * amb, amb));
    return p;
  }
  Simplex sub(const std::vector<int>& local) const {
    Simplex s;
    s.amb = amb;
    s.k = int(local.size()) - 1;
    for (int a : local) {
      s.flat.insert(s.flat.end(), flat.begin() + a * amb, flat.begin() + (a + 1) * amb);
      s.w.push_back(w[size_t(a)]);
    }
    return s;
  }
};

// A random k-simplex in R^amb, not too flat, with weights of magnitude weight_scale (circumcentres then
// often fall outside the simplex).
inline Simplex random_simplex(std::mt19937_64& rng, int amb, int k, double weight_scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    Simplex s;
    s.amb = amb;
    s.k = k;
    for (int i = 0; i < (k + 1) * amb; ++i) s.flat.push_back(u(rng));
    for (int a = 0; a <= k; ++a) s.w.push_back(weight_scale * u(rng));
    if (measure(s.pts()) > 0.05) return s;
  }
}

// ---- quadrature ---------------------------------------------------------------------------------------

// Grundmann-Moller rule of degree 2s+1 on the n-simplex, in barycentric coordinates; weights sum to 1 (so
// int_T f ~ |T| sum_q weight_q f(x_q)).
struct Rule {
  std::vector<std::vector<double>> bary;
  std::vector<double> weight;
};

inline Rule grundmann_moller(int n, int s) {
  Rule rule;
  if (n == 0) {
    rule.bary.push_back({1.0});
    rule.weight.push_back(1.0);
    return rule;
  }
  const int d = 2 * s + 1;
  std::vector<int> beta(size_t(n) + 1);
  for (int i = 0; i <= s; ++i) {
    const double w = ((i % 2) ? -1.0 : 1.0) * std::pow(2.0, -2 * s) * std::pow(double(d + n - 2 * i), d) /
                     (factorial(i) * factorial(d + n - i));
    const double denom = d + n - 2 * i;
    // all beta in N^{n+1} with |beta| = s - i
    std::function<void(int, int)> rec = [&](int slot, int left) {
      if (slot == n) {
        beta[size_t(n)] = left;
        std::vector<double> b(size_t(n) + 1);
        for (int j = 0; j <= n; ++j) b[size_t(j)] = (2.0 * beta[size_t(j)] + 1) / denom;
        rule.bary.push_back(b);
        rule.weight.push_back(w);
        return;
      }
      for (int v = 0; v <= left; ++v) {
        beta[size_t(slot)] = v;
        rec(slot + 1, left - v);
      }
    };
    rec(0, s - i);
  }
  const double total = std::accumulate(rule.weight.begin(), rule.weight.end(), 0.0);
  for (double& w : rule.weight) w /= total;
  return rule;
}

// int over the simplex p[0..k] (any ambient dimension) of f, with the rule of degree 2s+1.
inline double integrate(const std::vector<Vec>& p, const std::function<double(const Vec&)>& f, int s = 1) {
  const int k = int(p.size()) - 1;
  static thread_local std::map<std::pair<int, int>, Rule> cache;
  auto it = cache.find({k, s});
  if (it == cache.end()) it = cache.emplace(std::make_pair(k, s), grundmann_moller(k, s)).first;
  const Rule& rule = it->second;
  double sum = 0;
  Vec x(p[0].size());
  for (size_t q = 0; q < rule.weight.size(); ++q) {
    x.setZero();
    for (int a = 0; a <= k; ++a) x += rule.bary[q][size_t(a)] * p[size_t(a)];
    sum += rule.weight[q] * f(x);
  }
  return measure(p) * sum;
}

// int over the simplex p of |x - c|^2.
inline double second_moment(const std::vector<Vec>& p, const Vec& c) {
  return integrate(p, [&](const Vec& x) { return (x - c).squaredNorm(); });
}

// ---- combinatorics (own enumeration, independent of hot::build_complex) --------------------------------

struct Faces {
  int dim = 2;
  std::array<std::map<std::vector<int>, int>, 4> id;   // sorted vertices -> index (0-cells: vertex i -> i)
  std::array<std::vector<std::vector<int>>, 4> cells;  // index -> sorted vertices
  std::array<std::vector<int>, 4> cofaces;             // number of top simplices containing it
  std::vector<char> boundary_vertex;                   // in a facet with one coface
  std::vector<char> referenced;

  int count(int k) const { return int(cells[size_t(k)].size()); }
};

inline Faces enumerate_faces(const hot::Mesh& mesh) {
  Faces f;
  f.dim = mesh.dim;
  const int d = mesh.dim, s = d + 1;
  f.boundary_vertex.assign(size_t(mesh.num_vertices()), 0);
  f.referenced.assign(size_t(mesh.num_vertices()), 0);
  // 0-cells are numbered as the vertices (unreferenced ones included, with no coface)
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    f.id[0].emplace(std::vector<int>{i}, i);
    f.cells[0].push_back({i});
    f.cofaces[0].push_back(0);
  }
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    for (int mask = 1; mask < (1 << s); ++mask) {
      std::vector<int> sub;
      for (int a = 0; a < s; ++a)
        if (mask & (1 << a)) sub.push_back(v[a]);
      std::sort(sub.begin(), sub.end());
      const int k = int(sub.size()) - 1;
      auto [it, inserted] = f.id[size_t(k)].emplace(sub, f.count(k));
      if (inserted) {
        f.cells[size_t(k)].push_back(sub);
        f.cofaces[size_t(k)].push_back(0);
      }
      ++f.cofaces[size_t(k)][size_t(it->second)];
    }
    for (int a = 0; a < s; ++a) f.referenced[size_t(v[a])] = 1;
  }
  for (int i = 0; i < f.count(d - 1); ++i)
    if (f.cofaces[size_t(d - 1)][size_t(i)] == 1)
      for (int v : f.cells[size_t(d - 1)][size_t(i)]) f.boundary_vertex[size_t(v)] = 1;
  return f;
}

// ---- independent primal/dual assembly of the HOT_{2,2} energies --------------------------------------

// For every k-simplex sigma: |sigma|, int_sigma |x - c_sigma|^2, the signed |*sigma| and the signed
// int_{*sigma} |y - c_sigma|^2, where *sigma is the signed union over the chains
// sigma = S_k < S_{k+1} < ... < S_d = T (T a top simplex containing sigma) of the simplices
// [c(S_k), c(S_{k+1}), ..., c(S_d)], each signed by the product of the signs of its consecutive offsets.
// For k = d, |*T| = 1 and the dual integral is 0; for k = 0, |sigma| = 1 and the primal integral is 0.
struct OwnStars {
  Faces faces;
  std::array<std::vector<double>, 4> primal, primal_int, dual, dual_int;
  std::array<double, 4> energy{};
  std::vector<Vec> top_center;          // own circumcentre of every top simplex
  int outcentred = 0;                   // top simplices whose circumcentre has a barycentric coordinate < -1e-9
  double max_orthogonality_defect = 0;  // max | |prod offsets| / m! - |piece| |: the chains are orthogonal
};

inline OwnStars own_stars(const hot::Mesh& mesh) {
  OwnStars out;
  out.faces = enumerate_faces(mesh);
  const Faces& F = out.faces;
  const int d = mesh.dim, s = d + 1;
  for (int k = 0; k <= d; ++k) {
    const size_t nk = size_t(F.count(k));
    out.primal[size_t(k)].assign(nk, 0.0);
    out.primal_int[size_t(k)].assign(nk, 0.0);
    out.dual[size_t(k)].assign(nk, 0.0);
    out.dual_int[size_t(k)].assign(nk, 0.0);
  }
  // primal side, once per sigma
  std::array<std::vector<Vec>, 4> sigma_center;
  for (int k = 0; k <= d; ++k) {
    sigma_center[size_t(k)].resize(size_t(F.count(k)));
    for (int i = 0; i < F.count(k); ++i) {
      std::vector<Vec> p;
      std::vector<double> w;
      for (int v : F.cells[size_t(k)][size_t(i)]) {
        p.push_back(vertex(mesh, v));
        w.push_back(weight_of(mesh, v));
      }
      const Vec c = circumcenter(p, w);
      sigma_center[size_t(k)][size_t(i)] = c;
      out.primal[size_t(k)][size_t(i)] = measure(p);
      out.primal_int[size_t(k)][size_t(i)] = k == 0 ? 0.0 : second_moment(p, c);
    }
  }
  // dual side, per top simplex and chain
  out.top_center.resize(size_t(mesh.num_simplices()));
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    std::vector<Vec> P(static_cast<size_t>(s));
    std::vector<double> W(static_cast<size_t>(s));
    for (int a = 0; a < s; ++a) {
      P[size_t(a)] = vertex(mesh, v[a]);
      W[size_t(a)] = weight_of(mesh, v[a]);
    }
    std::vector<Vec> C(size_t(1) << s);
    std::vector<std::vector<Vec>> pts(size_t(1) << s);
    for (int mask = 1; mask < (1 << s); ++mask) {
      std::vector<double> w;
      for (int a = 0; a < s; ++a)
        if (mask & (1 << a)) {
          pts[size_t(mask)].push_back(P[size_t(a)]);
          w.push_back(W[size_t(a)]);
        }
      C[size_t(mask)] = circumcenter(pts[size_t(mask)], w);
    }
    const int full = (1 << s) - 1;
    out.top_center[size_t(t)] = C[size_t(full)];
    {
      const Vec bary = barycentric(P, C[size_t(full)]);
      if (bary.minCoeff() < -1e-9) ++out.outcentred;
    }
    out.dual[size_t(d)][size_t(t)] = 1.0;
    for (int mask = 1; mask < full; ++mask) {
      std::vector<int> sub;
      for (int a = 0; a < s; ++a)
        if (mask & (1 << a)) sub.push_back(v[a]);
      std::sort(sub.begin(), sub.end());
      const int k = int(sub.size()) - 1;
      const int id = F.id[size_t(k)].at(sub);
      const Vec& csig = sigma_center[size_t(k)][size_t(id)];
      // all chains from mask up to full
      std::vector<Vec> chain{C[size_t(mask)]};
      std::function<void(int, double)> rec = [&](int m, double product) {
        if (m == full) {
          const double piece = product / factorial(d - k);
          const double geometric = measure(chain);
          out.max_orthogonality_defect = std::max(out.max_orthogonality_defect, std::abs(std::abs(piece) - geometric));
          out.dual[size_t(k)][size_t(id)] += piece;
          const double sign = product > 0 ? 1.0 : (product < 0 ? -1.0 : 0.0);
          out.dual_int[size_t(k)][size_t(id)] += sign * second_moment(chain, csig);
          return;
        }
        for (int a = 0; a < s; ++a) {
          if (m & (1 << a)) continue;
          const int next = m | (1 << a);
          const double off = signed_offset(pts[size_t(m)], P[size_t(a)], C[size_t(m)], C[size_t(next)]);
          chain.push_back(C[size_t(next)]);
          rec(next, product * off);
          chain.pop_back();
        }
      };
      rec(mask, 1.0);
    }
  }
  for (int k = 0; k <= d; ++k) {
    double e = 0;
    for (int i = 0; i < F.count(k); ++i)
      e += out.dual[size_t(k)][size_t(i)] * out.primal_int[size_t(k)][size_t(i)] +
           out.primal[size_t(k)][size_t(i)] * out.dual_int[size_t(k)][size_t(i)];
    out.energy[size_t(k)] = e / binom(d, k);
  }
  return out;
}

// ---- regular triangulations by gift wrapping ----------------------------------------------------------

struct RegularResult {
  hot::Mesh mesh;           // positively oriented; all input points kept (hidden ones unreferenced)
  int ambiguous = 0;        // near-cospherical ties met while wrapping (must be 0 for a trustworthy mesh)
  std::vector<int> hidden;  // unreferenced input points
};

// Power of x with respect to point i.
inline double power(const std::vector<Vec>& P, const std::vector<double>& W, int i, const Vec& x) {
  return (x - P[size_t(i)]).squaredNorm() - W[size_t(i)];
}

// Checks a full-dimensional mesh against the definition of a regular triangulation of its points:
// (a) every top simplex is non-degenerate and positively oriented;
// (b) for every top simplex T and EVERY point l (hidden ones included) not in T, power_l(c_T) >= power_T(c_T);
// (c) every facet has one or two cofaces, and the facets with one lie on the convex hull (all points on
//     one side of their hyperplane).
// Returns an empty string when the mesh passes, else the first problem.
inline std::string regularity_problem(const hot::Mesh& mesh, double rel_tol = 1e-9) {
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  if (mesh.ambient_dim != d) return "not full-dimensional";
  std::vector<Vec> P(static_cast<size_t>(n));
  std::vector<double> W(static_cast<size_t>(n));
  Vec lo = Vec::Constant(d, 1e300), hi = Vec::Constant(d, -1e300);
  for (int i = 0; i < n; ++i) {
    P[size_t(i)] = vertex(mesh, i);
    W[size_t(i)] = weight_of(mesh, i);
    lo = lo.cwiseMin(P[size_t(i)]);
    hi = hi.cwiseMax(P[size_t(i)]);
  }
  const double L = (hi - lo).maxCoeff();
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    std::vector<Vec> p;
    std::vector<double> w;
    for (int a = 0; a < s; ++a) {
      p.push_back(P[size_t(mesh.simplex(t)[a])]);
      w.push_back(W[size_t(mesh.simplex(t)[a])]);
    }
    if (!(signed_measure(p) > 1e-14 * std::pow(L, d))) return "simplex " + std::to_string(t) + " not positive";
    Vec c;
    if (!circumcenter(p, w, c)) return "simplex " + std::to_string(t) + " degenerate";
    const double pt = power(P, W, mesh.simplex(t)[0], c);
    const double scale = (c - p[0]).squaredNorm() + L * L;
    for (int l = 0; l < n; ++l) {
      if (std::find(mesh.simplex(t), mesh.simplex(t) + s, l) != mesh.simplex(t) + s) continue;
      if (power(P, W, l, c) < pt - rel_tol * scale)
        return "simplex " + std::to_string(t) + " is not regular: point " + std::to_string(l) +
               " has smaller power at its orthocentre";
    }
  }
  const Faces F = enumerate_faces(mesh);
  for (int f = 0; f < F.count(d - 1); ++f) {
    const int c = F.cofaces[size_t(d - 1)][size_t(f)];
    if (c > 2) return "non-manifold facet";
    if (c == 2) continue;
    const auto& fv = F.cells[size_t(d - 1)][size_t(f)];
    Mat E(d, d - 1);
    for (int a = 1; a < d; ++a) E.col(a - 1) = P[size_t(fv[size_t(a)])] - P[size_t(fv[0])];
    Eigen::HouseholderQR<Mat> qr(E);
    const Vec nrm = (qr.householderQ() * Mat::Identity(d, d)).col(d - 1);
    int pos = 0, neg = 0;
    for (int l = 0; l < n; ++l) {
      const double side = nrm.dot(P[size_t(l)] - P[size_t(fv[0])]);
      if (side > rel_tol * L) ++pos;
      if (side < -rel_tol * L) ++neg;
    }
    if (pos && neg) return "boundary facet " + std::to_string(f) + " is not on the convex hull";
  }
  return {};
}

// Regular triangulation of weighted points (dim 2 or 3) by gift wrapping over the lifted lower hull.
// For a facet f of a known simplex, the orthocentre of a simplex f + {l} lies on the line c_f + t n
// (n: unit normal of f pointing away from the known simplex) at t_l = (power_l(c_f) - power_f(c_f)) /
// (2 n.(x_l - c_f)); the neighbour across f is the point on the far side with the smallest t_l.
// Assumes general position (no near-cospherical ties, counted in `ambiguous`).
inline RegularResult gift_wrap_regular(int dim, const std::vector<double>& positions,
                                       const std::vector<double>& weights) {
  RegularResult res;
  const int d = dim, s = d + 1, n = int(positions.size()) / d;
  std::vector<Vec> P(static_cast<size_t>(n));
  std::vector<double> W(weights.empty() ? std::vector<double>(size_t(n), 0.0) : weights);
  Vec lo = Vec::Constant(d, 1e300), hi = Vec::Constant(d, -1e300);
  for (int i = 0; i < n; ++i) {
    P[size_t(i)] = Eigen::Map<const Vec>(positions.data() + size_t(d) * size_t(i), d);
    lo = lo.cwiseMin(P[size_t(i)]);
    hi = hi.cwiseMax(P[size_t(i)]);
  }
  const double L = (hi - lo).maxCoeff();
  auto center_of = [&](const std::vector<int>& idx, Vec& c) {
    std::vector<Vec> p;
    std::vector<double> w;
    for (int i : idx) {
      p.push_back(P[size_t(i)]);
      w.push_back(W[size_t(i)]);
    }
    return circumcenter(p, w, c);
  };
  auto is_regular = [&](const std::vector<int>& idx) {
    std::vector<Vec> p;
    for (int i : idx) p.push_back(P[size_t(i)]);
    if (measure(p) < 1e-10 * std::pow(L, d)) return false;
    Vec c;
    if (!center_of(idx, c)) return false;
    const double pt = power(P, W, idx[0], c);
    for (int l = 0; l < n; ++l) {
      if (std::find(idx.begin(), idx.end(), l) != idx.end()) continue;
      if (power(P, W, l, c) < pt + 1e-12 * L * L) return false;
    }
    return true;
  };
  // Seed: the lowest lifted point is a vertex; search simplices among its nearest neighbours.
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (P[size_t(i)].squaredNorm() - W[size_t(i)] < P[size_t(i0)].squaredNorm() - W[size_t(i0)]) i0 = i;
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return (P[size_t(a)] - P[size_t(i0)]).squaredNorm() < (P[size_t(b)] - P[size_t(i0)]).squaredNorm();
  });
  std::vector<int> seed;
  for (int K : {8, 16, 32, n - 1}) {
    K = std::min(K, n - 1);
    std::vector<int> pick(static_cast<size_t>(d));
    std::function<bool(int, int)> rec = [&](int slot, int from) {
      if (slot == d) {
        std::vector<int> idx{i0};
        idx.insert(idx.end(), pick.begin(), pick.end());
        if (is_regular(idx)) {
          seed = idx;
          return true;
        }
        return false;
      }
      for (int j = from; j <= K; ++j) {
        pick[size_t(slot)] = order[size_t(j)];
        if (rec(slot + 1, j + 1)) return true;
      }
      return false;
    };
    if (rec(0, 1)) break;
  }
  if (seed.empty()) return res;

  std::set<std::vector<int>> seen;
  std::vector<std::vector<int>> simplices;
  std::queue<std::vector<int>> todo;
  auto add = [&](std::vector<int> idx) {
    std::vector<int> key = idx;
    std::sort(key.begin(), key.end());
    if (seen.insert(key).second) {
      simplices.push_back(idx);
      todo.push(idx);
    }
  };
  add(seed);
  while (!todo.empty()) {
    const std::vector<int> T = todo.front();
    todo.pop();
    for (int a = 0; a < s; ++a) {
      std::vector<int> f;
      for (int b = 0; b < s; ++b)
        if (b != a) f.push_back(T[size_t(b)]);
      Vec cf;
      if (!center_of(f, cf)) continue;
      std::vector<Vec> fp;
      for (int i : f) fp.push_back(P[size_t(i)]);
      const Vec nrm = -away_direction(fp, P[size_t(T[size_t(a)])]);
      const double pf = power(P, W, f[0], cf);
      double best = 1e300, second = 1e300;
      int arg = -1;
      for (int l = 0; l < n; ++l) {
        if (std::find(T.begin(), T.end(), l) != T.end()) continue;
        const double side = nrm.dot(P[size_t(l)] - cf);
        if (side <= 1e-10 * L) continue;
        const double tl = (power(P, W, l, cf) - pf) / (2 * side);
        if (tl < best) {
          second = best;
          best = tl;
          arg = l;
        } else if (tl < second) {
          second = tl;
        }
      }
      if (arg < 0) continue;  // hull facet
      if (second - best < 1e-9 * L) ++res.ambiguous;
      std::vector<int> next = f;
      next.push_back(arg);
      add(next);
    }
  }
  hot::Mesh& mesh = res.mesh;
  mesh.dim = mesh.ambient_dim = d;
  mesh.positions = positions;
  mesh.weights = W;
  for (auto& idx : simplices) {
    std::vector<Vec> p;
    for (int i : idx) p.push_back(P[size_t(i)]);
    if (signed_measure(p) < 0) std::swap(idx[0], idx[1]);
    mesh.simplices.insert(mesh.simplices.end(), idx.begin(), idx.end());
  }
  std::vector<char> ref(size_t(n), 0);
  for (int v : mesh.simplices) ref[size_t(v)] = 1;
  for (int i = 0; i < n; ++i)
    if (!ref[size_t(i)]) res.hidden.push_back(i);
  return res;
}

// The regular triangulation of weighted points (dim 2 or 3) in the input numbering, by gift wrapping, checked:
// it throws unless the wrapping met no near-tie and the mesh passes regularity_problem() (the definition, every
// simplex against every point). The same simplices as CGAL's (tests/cgal/reference_test.cpp).
inline RegularResult regular(int dim, const std::vector<double>& positions, const std::vector<double>& weights) {
  RegularResult res = gift_wrap_regular(dim, positions, weights);
  if (res.mesh.num_simplices() == 0) throw std::runtime_error("gift wrapping found no first simplex");
  if (res.ambiguous > 0)
    throw std::runtime_error("gift wrapping met " + std::to_string(res.ambiguous) + " near-cospherical ties");
  const std::string problem = regularity_problem(res.mesh);
  if (!problem.empty()) throw std::runtime_error("gift wrapping gave a mesh that is not regular: " + problem);
  return res;
}

// Uniform random points in [lo, hi]^dim and weights uniform in [wlo, whi].
inline void random_points(std::mt19937_64& rng, int dim, int n, double lo, double hi, double wlo, double whi,
                          std::vector<double>& pos, std::vector<double>& w) {
  std::uniform_real_distribution<double> u(lo, hi), uw(wlo, whi);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < dim; ++c) pos.push_back(u(rng));
    w.push_back(uw(rng));
  }
}

// A random weighted regular triangulation (checked, see regular()) of n points in the unit square/cube, weights uniform
// in [0, weight_factor * h^2] (h = n^(-1/dim) the mean spacing): with weight_factor ~ 1 many simplices are outcentred
// and a few points may be hidden.
inline RegularResult random_regular(int dim, int n, unsigned seed, double weight_factor) {
  std::mt19937_64 rng(seed);
  std::vector<double> pos, w;
  const double h = std::pow(double(n), -1.0 / dim);
  random_points(rng, dim, n, 0.0, 1.0, 0.0, weight_factor * h * h, pos, w);
  return regular(dim, pos, w);
}

// Points of a "framed" domain: zero-weight points on the boundary of the unit square / cube (a lattice of
// per_side intervals per edge, jittered within the boundary by up to jitter * spacing; corners and cube edges
// stay on their edges), plus n_interior uniform points in [margin, 1 - margin]^dim with weights uniform in
// [wlo, whi]. The convex hull is the unit square / cube, so no hull slivers.
inline void framed_points(std::mt19937_64& rng, int dim, int per_side, double jitter, int n_interior, double margin,
                          double wlo, double whi, std::vector<double>& pos, std::vector<double>& w) {
  std::uniform_real_distribution<double> u(-1, 1);
  const int m = per_side;
  const double spacing = 1.0 / m;
  const int nz = dim == 3 ? m : 0;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= m; ++i) {
        const int idx[3] = {i, j, k};
        bool on_boundary = false;
        for (int c = 0; c < dim; ++c) on_boundary |= idx[c] == 0 || idx[c] == m;
        if (!on_boundary) continue;
        for (int c = 0; c < dim; ++c)
          pos.push_back(double(idx[c]) / m + (idx[c] != 0 && idx[c] != m ? jitter * spacing * u(rng) : 0.0));
        w.push_back(0.0);
      }
  random_points(rng, dim, n_interior, margin, 1 - margin, wlo, whi, pos, w);
}

// A random weighted regular triangulation (checked) of a framed unit square / cube: n interior points (spacing h =
// n^(-1/dim)) with weights uniform in [0, weight_factor * h^2], boundary lattice of spacing ~h.
inline RegularResult framed_random_regular(int dim, int n, unsigned seed, double weight_factor) {
  std::mt19937_64 rng(seed);
  std::vector<double> pos, w;
  const double h = std::pow(double(n), -1.0 / dim);
  framed_points(rng, dim, std::max(2, int(std::lround(1 / h))), 0.2, n, 0.35 * h, 0.0, weight_factor * h * h, pos, w);
  return regular(dim, pos, w);
}

// ---- hand-made (generally non-regular) meshes -------------------------------------------------------

inline void orient(hot::Mesh& mesh) {
  if (mesh.ambient_dim != mesh.dim) return;
  const int s = mesh.dim + 1;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    std::vector<Vec> p;
    for (int a = 0; a < s; ++a) p.push_back(vertex(mesh, mesh.simplex(t)[a]));
    if (signed_measure(p) < 0) std::swap(mesh.simplices[size_t(s * t)], mesh.simplices[size_t(s * t + 1)]);
  }
}

// nx x ny grid of the unit square, interior vertices jittered by up to jitter * spacing, each cell cut along a
// random diagonal; weights uniform in [-weight_amp, weight_amp] * spacing^2.
inline hot::Mesh perturbed_grid_2d(int nx, int ny, double jitter, double weight_amp, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  const double hx = 1.0 / nx, hy = 1.0 / ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool inner = i > 0 && i < nx && j > 0 && j < ny;
      m.positions.push_back(i * hx + (inner ? jitter * hx * u(rng) : 0.0));
      m.positions.push_back(j * hy + (inner ? jitter * hy * u(rng) : 0.0));
      m.weights.push_back(weight_amp * hx * hy * u(rng));
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), e = id(i, j + 1);
      if (u(rng) > 0) {
        m.simplices.insert(m.simplices.end(), {a, b, c, a, c, e});
      } else {
        m.simplices.insert(m.simplices.end(), {a, b, e, b, c, e});
      }
    }
  orient(m);
  return m;
}

// n^3 grid of the unit cube, interior vertices jittered by up to jitter * spacing, each cube cut into the 6 Kuhn
// (Freudenthal) tetrahedra around its main diagonal, positively oriented; weights uniform in
// [-weight_amp, weight_amp] * spacing^2.
inline hot::Mesh perturbed_grid_3d(int n, double jitter, double weight_amp, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  const double h = 1.0 / n;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const bool inner = i > 0 && i < n && j > 0 && j < n && k > 0 && k < n;
        m.positions.push_back(i * h + (inner ? jitter * h * u(rng) : 0.0));
        m.positions.push_back(j * h + (inner ? jitter * h * u(rng) : 0.0));
        m.positions.push_back(k * h + (inner ? jitter * h * u(rng) : 0.0));
        m.weights.push_back(weight_amp * h * h * u(rng));
      }
  auto id = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          std::vector<int> tet{id(c[0], c[1], c[2])};
          for (int step = 0; step < 3; ++step) {
            ++c[p[step]];
            tet.push_back(id(c[0], c[1], c[2]));
          }
          m.simplices.insert(m.simplices.end(), tet.begin(), tet.end());
        }
  orient(m);
  return m;
}

// A bumpy triangle surface in R^3 over a perturbed nx x ny grid: z = amp sin(3x) cos(2y).
inline hot::Mesh bumpy_surface(int nx, int ny, double jitter, double weight_amp, double amp, unsigned seed) {
  hot::Mesh flat = perturbed_grid_2d(nx, ny, jitter, weight_amp, seed);
  hot::Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  for (int i = 0; i < flat.num_vertices(); ++i) {
    const double x = flat.point(i)[0], y = flat.point(i)[1];
    m.positions.insert(m.positions.end(), {x, y, amp * std::sin(3 * x) * std::cos(2 * y)});
  }
  m.weights = flat.weights;
  m.simplices = flat.simplices;
  return m;
}

// A blade: the closed surface of the prism over the triangle (0, 0), (10, 0), (0, 0.8), 4 high (z from 0 to 4),
// outward; its faces y = 0 and y = 0.08 (10 - x) meet at 4.6 degrees along the knife edge x = 10, y = 0.
inline hot::Mesh blade_prism() {
  hot::Mesh m;
  m.dim = 2, m.ambient_dim = 3;
  for (int z = 0; z < 2; ++z) m.positions.insert(m.positions.end(), {0, 0, 4.0 * z, 10, 0, 4.0 * z, 0, 0.8, 4.0 * z});
  m.simplices = {0, 2, 1, 3, 4, 5, 0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4, 2, 0, 3, 2, 3, 5};
  return m;
}

}  // namespace hot_test
