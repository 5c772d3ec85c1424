// DEC Laplacians of primal and dual 0-forms, their Dirichlet problems and the sparse solves.
#include <tbb/parallel_for.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <string>
#include <vector>

#include "hot/core/dec.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

SpMat diagonal_matrix(const Eigen::VectorXd& diag) {
  SpMat D(diag.size(), diag.size());
  // (Eigen 3.4's makeCompressed after a reserve reads past the end of an empty matrix's arrays: a point set
  // has no edges, a mesh no interior facets)
  if (diag.size() == 0) return D;
  D.reserve(Eigen::VectorXi::Ones(diag.size()));
  for (Eigen::Index i = 0; i < diag.size(); ++i) D.insert(i, i) = diag(i);
  D.makeCompressed();
  return D;
}

// (*_{d-1})^{-1} = |F| / |*F| per facet; throws on a zero dual length.
Eigen::VectorXd inverse_facet_star(const Complex& cx, const PrimalDual& geom) {
  const int d = cx.dim, nf = cx.count(d - 1);
  Eigen::VectorXd inv(nf);
  for (int f = 0; f < nf; ++f) {
    const double p = geom.primal_volume[size_t(d - 1)][size_t(f)], q = geom.dual_volume[size_t(d - 1)][size_t(f)];
    const double length = d == 2 ? p : std::sqrt(p);  // characteristic length of the facet
    if (!(std::abs(q) > 1e-12 * length))
      throw GeometryError("dual Laplacian: facet " + std::to_string(f) + " has a zero-length dual edge (" +
                          std::to_string(q) + "), its inverse Hodge star is infinite");
    inv(f) = p / q;
  }
  return inv;
}

double relative_residual(const SpMat& A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  const double r = (A * x - b).norm(), nb = b.norm();
  return nb > 0 ? r / nb : r;
}

}  // namespace

SpMat primal_laplacian(const Complex& cx, const PrimalDual& geom) {
  const SpMat d0 = exterior_derivative(cx, 0);
  const SpMat star1 = diagonal_matrix(hodge_star_diagonal(geom, 1));
  SpMat L = SpMat(d0.transpose()) * star1 * d0;
  L.makeCompressed();
  return L;
}

SpMat dual_laplacian(const Complex& cx, const PrimalDual& geom) {
  const int d = cx.dim;
  const SpMat D = exterior_derivative(cx, d - 1);  // m x facets
  const SpMat inv = diagonal_matrix(inverse_facet_star(cx, geom));
  SpMat S = D * inv * SpMat(D.transpose());
  S.makeCompressed();
  return S;
}

DirichletSystem primal_dirichlet_system(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                        std::span<const double> f, std::span<const double> g,
                                        std::span<const char> fixed) {
  const int n = cx.num_vertices, d = cx.dim;
  if ((!f.empty() && int(f.size()) != n) || (!g.empty() && int(g.size()) != n) ||
      (!fixed.empty() && int(fixed.size()) != n))
    throw Error("primal_dirichlet_system: f, g and fixed need one value per vertex");
  (void)mesh;
  std::vector<char> referenced(size_t(n), 0);
  for (int v : cx.cells[size_t(d)]) referenced[size_t(v)] = 1;
  const std::span<const char> fix = fixed.empty() ? std::span<const char>(cx.boundary[0]) : fixed;
  DirichletSystem sys;
  std::vector<int> index(size_t(n), -1);
  for (int i = 0; i < n; ++i)
    if (referenced[size_t(i)] && !fix[size_t(i)]) {
      index[size_t(i)] = int(sys.unknowns.size());
      sys.unknowns.push_back(i);
    }
  const Eigen::VectorXd star1 = hodge_star_diagonal(geom, 1);
  for (Eigen::Index e = 0; e < star1.size(); ++e)
    if (star1(e) < 0) ++sys.negative_stars;
  const SpMat L = primal_laplacian(cx, geom);
  const Eigen::VectorXd star0 = hodge_star_diagonal(geom, 0);
  const int nu = int(sys.unknowns.size());
  sys.rhs = Eigen::VectorXd::Zero(nu);
  std::vector<Triplet> trip;
  trip.reserve(size_t(L.nonZeros()));
  for (int j = 0; j < L.outerSize(); ++j)
    for (SpMat::InnerIterator it(L, j); it; ++it) {
      const int i = int(it.row()), ii = index[size_t(i)];
      if (ii < 0) continue;
      const int jj = index[size_t(j)];
      if (jj >= 0)
        trip.emplace_back(ii, jj, it.value());
      else if (!g.empty())
        sys.rhs(ii) -= it.value() * g[size_t(j)];
    }
  if (!f.empty())
    for (int ii = 0; ii < nu; ++ii)
      sys.rhs(ii) += star0(sys.unknowns[size_t(ii)]) * f[size_t(sys.unknowns[size_t(ii)])];
  sys.A.resize(nu, nu);
  sys.A.setFromTriplets(trip.begin(), trip.end());
  sys.A.makeCompressed();
  return sys;
}

DirichletSystem dual_dirichlet_system(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                      std::span<const double> f, std::span<const double> g) {
  (void)mesh;
  const int d = cx.dim, m = cx.count(d), nf = cx.count(d - 1);
  if ((!f.empty() && int(f.size()) != m) || (!g.empty() && int(g.size()) != nf))
    throw Error("dual_dirichlet_system: f needs one value per top simplex, g one per facet");
  DirichletSystem sys;
  sys.unknowns.resize(size_t(m));
  for (int t = 0; t < m; ++t) sys.unknowns[size_t(t)] = t;
  for (double q : geom.dual_volume[size_t(d - 1)])
    if (q < 0) ++sys.negative_stars;
  sys.A = dual_laplacian(cx, geom);
  sys.rhs = Eigen::VectorXd::Zero(m);
  if (!f.empty())
    for (int t = 0; t < m; ++t) sys.rhs(t) = geom.primal_volume[size_t(d)][size_t(t)] * f[size_t(t)];
  if (!g.empty()) {
    const Eigen::VectorXd inv = inverse_facet_star(cx, geom);
    const int s = d + 1;
    for (int t = 0; t < m; ++t)
      for (int a = 0; a < s; ++a) {
        if (cx.neighbors[size_t(s * t + a)] >= 0) continue;
        const int facet = d == 2 ? cx.top_cells[1][size_t(3 * t + (2 - a))] : cx.top_cells[2][size_t(4 * t + a)];
        if (!cx.boundary[size_t(d - 1)][size_t(facet)]) continue;  // non-manifold facet: not a ghost
        sys.rhs(t) += inv(facet) * g[size_t(facet)];
      }
  }
  return sys;
}

Eigen::VectorXd solve_symmetric(const SpMat& A, const Eigen::VectorXd& b, LinearSolveInfo& info) {
  info = LinearSolveInfo{};
  info.unknowns = int(A.rows());
  Eigen::VectorXd x;
  {
    const SymmetricFactorization fac(A);
    info.solver = fac.method();
    info.spd = fac.spd();
    info.indefinite = !fac.spd();
    info.negative_pivots = fac.negative_pivots();
    if (fac.ok()) {
      x = fac.solve(b);
      info.relative_residual = x.allFinite() ? relative_residual(A, x, b) : INFINITY;
      info.success = info.relative_residual < 1e-8;
      if (info.success || fac.method() == "sparse-lu") return x;
    }
  }
  Eigen::SparseLU<SpMat> lu;
  lu.analyzePattern(A);
  lu.factorize(A);
  info.solver = "sparse-lu";
  if (lu.info() != Eigen::Success) {
    info.success = false;
    info.relative_residual = INFINITY;
    return Eigen::VectorXd::Constant(A.rows(), NAN);
  }
  x = lu.solve(b);
  info.relative_residual = x.allFinite() ? relative_residual(A, x, b) : INFINITY;
  info.success = info.relative_residual < 1e-8;
  return x;
}

PoissonSolution solve_poisson_primal(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                     std::span<const double> f, std::span<const double> g,
                                     std::span<const char> fixed) {
  const DirichletSystem sys = primal_dirichlet_system(mesh, cx, geom, f, g, fixed);
  PoissonSolution sol;
  const Eigen::VectorXd x = solve_symmetric(sys.A, sys.rhs, sol.info);
  sol.info.negative_stars = sys.negative_stars;
  const int n = cx.num_vertices;
  sol.u = g.empty() ? Eigen::VectorXd::Zero(n) : Eigen::Map<const Eigen::VectorXd>(g.data(), n).eval();
  for (size_t ii = 0; ii < sys.unknowns.size(); ++ii) sol.u(sys.unknowns[ii]) = x(Eigen::Index(ii));
  return sol;
}

PoissonSolution solve_poisson_dual(const Mesh& mesh, const Complex& cx, const PrimalDual& geom,
                                   std::span<const double> f, std::span<const double> g) {
  const DirichletSystem sys = dual_dirichlet_system(mesh, cx, geom, f, g);
  PoissonSolution sol;
  sol.u = solve_symmetric(sys.A, sys.rhs, sol.info);
  sol.info.negative_stars = sys.negative_stars;
  return sol;
}

std::vector<double> subsimplex_circumcenters(const Mesh& mesh, const Complex& cx, int k) {
  if (k < 0 || k > cx.dim) throw Error("subsimplex_circumcenters: no " + std::to_string(k) + "-simplices");
  const int amb = mesh.ambient_dim, nk = cx.count(k);
  std::vector<double> out(size_t(nk) * size_t(amb));
  std::vector<char> ok(size_t(nk), 1);
  tbb::parallel_for(0, nk, [&](int id) {
    double pts[12], w[4];
    const int* v = cx.cells[size_t(k)].data() + size_t(k + 1) * size_t(id);
    for (int a = 0; a <= k; ++a) {
      std::copy_n(mesh.point(v[a]), amb, pts + a * amb);
      w[a] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
    }
    ok[size_t(id)] = weighted_circumcenter(amb, k, pts, w, out.data() + size_t(id) * size_t(amb));
  });
  for (int id = 0; id < nk; ++id)
    if (!ok[size_t(id)]) throw GeometryError(std::to_string(k) + "-simplex " + std::to_string(id) + " is degenerate");
  return out;
}

}  // namespace hot
