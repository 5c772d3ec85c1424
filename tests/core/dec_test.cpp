// Weighted DEC (include/hot/core/dec.hpp): exterior derivatives, Laplacians, Poisson solves and their
// convergence, condition numbers, Hodge-star error metrics and circumcentre counts. Meshes are built here
// by hand (structured and perturbed), independent of the regular-triangulation code.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "hot/core/dec.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/mesh_geometry.hpp"

namespace {

using SpMat = Eigen::SparseMatrix<double>;

struct Bundle {
  hot::Mesh mesh;
  hot::Complex cx;
  hot::PrimalDual geom;
  explicit Bundle(hot::Mesh m)
      : mesh(std::move(m)), cx(hot::build_complex(mesh)), geom(hot::primal_dual_geometry(mesh, cx)) {}
};

// ---- meshes ---------------------------------------------------------------------------------------------

// The unit square with N rows of nearly equilateral triangles (base 1/N, height 1/N; rows alternately shifted
// by half a base, closed by right triangles at x = 0 and x = 1). Every circumcentre is inside or on its
// triangle and every dual edge has positive length.
hot::Mesh acute_square(int N) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  const double h = 1.0 / N;
  std::vector<std::vector<int>> rows(size_t(N + 1));
  auto add = [&](double x, double y) {
    m.positions.push_back(x);
    m.positions.push_back(y);
    return int(m.positions.size() / 2) - 1;
  };
  for (int j = 0; j <= N; ++j) {
    const double y = j * h;
    if (j % 2 == 0) {
      for (int i = 0; i <= N; ++i) rows[size_t(j)].push_back(add(i * h, y));
    } else {
      rows[size_t(j)].push_back(add(0, y));
      for (int i = 0; i < N; ++i) rows[size_t(j)].push_back(add((i + 0.5) * h, y));
      rows[size_t(j)].push_back(add(1, y));
    }
  }
  auto dist = [&](int a, int b) { return std::hypot(m.point(a)[0] - m.point(b)[0], m.point(a)[1] - m.point(b)[1]); };
  for (int j = 0; j < N; ++j) {  // zipper between row j (bottom) and j+1 (top), shortest diagonal first
    const auto &A = rows[size_t(j)], &B = rows[size_t(j + 1)];
    size_t ia = 0, ib = 0;
    while (ia + 1 < A.size() || ib + 1 < B.size()) {
      bool take_a;
      if (ia + 1 >= A.size())
        take_a = false;
      else if (ib + 1 >= B.size())
        take_a = true;
      else
        take_a = dist(A[ia + 1], B[ib]) <= dist(A[ia], B[ib + 1]);
      if (take_a) {
        m.simplices.insert(m.simplices.end(), {A[ia], A[ia + 1], B[ib]});
        ++ia;
      } else {
        m.simplices.insert(m.simplices.end(), {A[ia], B[ib + 1], B[ib]});
        ++ib;
      }
    }
  }
  m.weights.assign(size_t(m.num_vertices()), 0.0);
  return m;
}

// Equilateral triangles of side h on the parallelogram spanned by (N h, 0) and (N h/2, N h sqrt(3)/2).
hot::Mesh equilateral_lattice(int N, double h = 1.0) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= N; ++i) {
      m.positions.push_back((i + 0.5 * j) * h);
      m.positions.push_back(j * h * std::sqrt(3.0) / 2);
    }
  auto id = [&](int i, int j) { return j * (N + 1) + i; };
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) {
      m.simplices.insert(m.simplices.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
      m.simplices.insert(m.simplices.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  m.weights.assign(size_t(m.num_vertices()), 0.0);
  return m;
}

// The unit cube, N^3 cubes of 6 Kuhn (Freudenthal) tetrahedra each, positively oriented.
hot::Mesh kuhn_cube(int N) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  auto id = [&](int i, int j, int k) { return (k * (N + 1) + j) * (N + 1) + i; };
  for (int k = 0; k <= N; ++k)
    for (int j = 0; j <= N; ++j)
      for (int i = 0; i <= N; ++i) m.positions.insert(m.positions.end(), {double(i) / N, double(j) / N, double(k) / N});
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        std::array<int, 3> perm = {0, 1, 2};
        do {
          std::array<int, 3> c = {i, j, k};
          int tet[4];
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[size_t(perm[size_t(s)])];
            tet[s + 1] = id(c[0], c[1], c[2]);
          }
          m.simplices.insert(m.simplices.end(), tet, tet + 4);
        } while (std::next_permutation(perm.begin(), perm.end()));
      }
  m.weights.assign(size_t(m.num_vertices()), 0.0);
  hot::orient_positively(m);
  return m;
}

// Body-centred cubic Delaunay tetrahedra (congruent tetragonal disphenoids, circumcentre = barycentre) of
// the n^3 block of unit cubes: for every pair of face-adjacent cube centres, the 4 tetrahedra joining them to
// the edges of the shared square. Voronoi cells of interior vertices are truncated octahedra of volume 1/2.
hot::Mesh bcc_block(int n) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  std::map<std::array<int, 3>, int> index;  // doubled integer coordinates
  auto vertex = [&](std::array<int, 3> p2) {
    auto it = index.find(p2);
    if (it != index.end()) return it->second;
    const int id = int(index.size());
    index[p2] = id;
    for (int c = 0; c < 3; ++c) m.positions.push_back(0.5 * p2[size_t(c)]);
    return id;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int ax = 0; ax < 3; ++ax) {
          std::array<int, 3> c = {i, j, k};
          if (c[size_t(ax)] + 1 >= n) continue;
          std::array<int, 3> c1 = {2 * i + 1, 2 * j + 1, 2 * k + 1}, c2 = c1;
          c2[size_t(ax)] += 2;
          const int u = (ax + 1) % 3, v = (ax + 2) % 3;
          const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
          for (int e = 0; e < 4; ++e) {
            std::array<int, 3> p = {}, q = {};
            p[size_t(ax)] = q[size_t(ax)] = 2 * (c[size_t(ax)] + 1);
            p[size_t(u)] = 2 * (c[size_t(u)] + corner[e][0]);
            p[size_t(v)] = 2 * (c[size_t(v)] + corner[e][1]);
            q[size_t(u)] = 2 * (c[size_t(u)] + corner[(e + 1) % 4][0]);
            q[size_t(v)] = 2 * (c[size_t(v)] + corner[(e + 1) % 4][1]);
            m.simplices.insert(m.simplices.end(), {vertex(c1), vertex(c2), vertex(p), vertex(q)});
          }
        }
  m.weights.assign(size_t(m.num_vertices()), 0.0);
  hot::orient_positively(m);
  return m;
}

// z = 0.3 sin(pi x) sin(pi y) over acute_square(N): a surface in R^3 with boundary.
hot::Mesh bump_surface(int N) {
  const hot::Mesh flat = acute_square(N);
  hot::Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  m.simplices = flat.simplices;
  for (int i = 0; i < flat.num_vertices(); ++i) {
    const double x = flat.point(i)[0], y = flat.point(i)[1];
    m.positions.insert(m.positions.end(), {x, y, 0.3 * std::sin(M_PI * x) * std::sin(M_PI * y)});
  }
  m.weights.assign(size_t(m.num_vertices()), 0.0);
  return m;
}

void perturb_positions(hot::Mesh& m, double amount, std::mt19937_64& rng, const std::vector<char>* keep = nullptr) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < m.num_vertices(); ++i) {
    if (keep && (*keep)[size_t(i)]) continue;
    for (int c = 0; c < m.ambient_dim; ++c) m.point(i)[c] += amount * u(rng);
  }
}

void random_weights(hot::Mesh& m, double amount, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  m.weights.resize(size_t(m.num_vertices()));
  for (double& w : m.weights) w = amount * u(rng);
}

Eigen::MatrixXd dense(const SpMat& A) { return Eigen::MatrixXd(A); }

// Least-squares slope of log(error) against log(h).
double fitted_order(const std::vector<double>& h, const std::vector<double>& err) {
  const int n = int(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = std::log(h[size_t(i)]), y = std::log(err[size_t(i)]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// ---- exterior derivatives --------------------------------------------------------------------------------

void expect_dd_zero(const hot::Complex& cx) {
  for (int k = 0; k + 1 < cx.dim; ++k) {
    const SpMat dk = hot::exterior_derivative(cx, k), dk1 = hot::exterior_derivative(cx, k + 1);
    EXPECT_EQ(dk.rows(), cx.count(k + 1));
    EXPECT_EQ(dk.cols(), cx.count(k));
    EXPECT_EQ(dk.nonZeros(), Eigen::Index(cx.count(k + 1)) * (k + 2));
    for (int j = 0; j < dk.outerSize(); ++j)
      for (SpMat::InnerIterator it(dk, j); it; ++it) EXPECT_EQ(std::abs(it.value()), 1.0);
    const SpMat dd = dk1 * dk;
    double maxabs = 0;
    for (int j = 0; j < dd.outerSize(); ++j)
      for (SpMat::InnerIterator it(dd, j); it; ++it) maxabs = std::max(maxabs, std::abs(it.value()));
    EXPECT_EQ(maxabs, 0.0) << "d" << k + 1 << " d" << k << " in dimension " << cx.dim;
  }
}

TEST(ExteriorDerivative, DdIsZeroIn2D3DAndOnSurfaces) {
  std::mt19937_64 rng(7);
  hot::Mesh m2 = acute_square(6);
  perturb_positions(m2, 0.02, rng);
  expect_dd_zero(hot::build_complex(m2));
  expect_dd_zero(hot::build_complex(kuhn_cube(3)));
  expect_dd_zero(hot::build_complex(bcc_block(3)));
  expect_dd_zero(hot::build_complex(bump_surface(5)));
}

TEST(ExteriorDerivative, OrientationConventions) {
  // d0: -1 at the smaller vertex of every (sorted) edge.
  const hot::Complex cx2 = hot::build_complex(acute_square(4));
  const SpMat d0 = hot::exterior_derivative(cx2, 0);
  for (int e = 0; e < cx2.count(1); ++e) {
    EXPECT_EQ(d0.coeff(e, cx2.cells[1][size_t(2 * e)]), -1.0);
    EXPECT_EQ(d0.coeff(e, cx2.cells[1][size_t(2 * e + 1)]), 1.0);
  }
  // Top rows follow the stored order: on a consistently oriented mesh, every interior facet column of d_{d-1}
  // holds +1 and -1 (opposite induced orientations), and flipping a triangle flips its row.
  for (const hot::Mesh& mesh : {acute_square(4), kuhn_cube(2)}) {
    const hot::Complex cx = hot::build_complex(mesh);
    const int d = cx.dim;
    const SpMat D = hot::exterior_derivative(cx, d - 1);
    const Eigen::RowVectorXd colsum = Eigen::RowVectorXd::Ones(D.rows()) * D;
    for (int f = 0; f < cx.count(d - 1); ++f) {
      const double expected = cx.boundary[size_t(d - 1)][size_t(f)] ? 1.0 : 0.0;
      EXPECT_EQ(std::abs(colsum(f)), expected);
    }
  }
  hot::Mesh flipped = acute_square(4);
  std::swap(flipped.simplices[0], flipped.simplices[1]);
  const SpMat a = hot::exterior_derivative(hot::build_complex(acute_square(4)), 1);
  const SpMat b = hot::exterior_derivative(hot::build_complex(flipped), 1);
  EXPECT_TRUE(dense(a).row(0) == -dense(b).row(0));
  EXPECT_TRUE(dense(a).bottomRows(a.rows() - 1) == dense(b).bottomRows(b.rows() - 1));
}

// ---- Laplacians --------------------------------------------------------------------------------------

// max over interior vertices of |(L u)_i| for linear u, relative to max |L| |u|.
double linear_residual(const Bundle& b, const std::array<double, 3>& a) {
  const SpMat L = hot::primal_laplacian(b.cx, b.geom);
  Eigen::VectorXd u(b.mesh.num_vertices());
  for (int i = 0; i < b.mesh.num_vertices(); ++i) {
    u(i) = 0.3;
    for (int c = 0; c < b.mesh.ambient_dim; ++c) u(i) += a[size_t(c)] * b.mesh.point(i)[c];
  }
  const Eigen::VectorXd Lu = L * u;
  double scale = 0, res = 0;
  for (int j = 0; j < L.outerSize(); ++j)
    for (SpMat::InnerIterator it(L, j); it; ++it) scale = std::max(scale, std::abs(it.value()));
  scale *= u.cwiseAbs().maxCoeff();
  for (int i = 0; i < b.mesh.num_vertices(); ++i)
    if (!b.cx.boundary[0][size_t(i)]) res = std::max(res, std::abs(Lu(i)));
  return res / scale;
}

TEST(Laplacian, AnnihilatesLinearFunctionsAtInteriorVerticesForAnyWeights2D) {
  std::mt19937_64 rng(11);
  const hot::Mesh base = acute_square(8);
  const double h = 1.0 / 8;
  for (double weight_scale : {0.0, 0.05, 0.3, 1.5}) {  // up to weights >> h^2: negative dual edges
    hot::Mesh m = base;
    perturb_positions(m, 0.15 * h, rng);
    random_weights(m, weight_scale * h * h, rng);
    const Bundle b(m);
    int negative = 0;
    for (double q : b.geom.dual_volume[1]) negative += q < 0;
    if (weight_scale >= 1.5) {
      EXPECT_GT(negative, 0) << "the largest weights should make some *1 negative";
    }
    EXPECT_LT(linear_residual(b, {1.3, -0.7, 0}), 1e-12) << "weights " << weight_scale;
    EXPECT_LT(linear_residual(b, {0, 1, 0}), 1e-12) << "weights " << weight_scale;
  }
}

// A point set (what a .node without .ele reads as) has no edges: its Laplacian is the zero matrix. The empty
// Hodge-star diagonal read past the end of Eigen's arrays (heap-buffer-overflow under make sanitize; found by
// fuzz_stats, hot stats --metrics on a point set).
TEST(Laplacian, OfAPointSetIsZero) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {0, 0, 1, 0, 0, 1};
  m.weights = {0, 0, 0};
  const Bundle b(m);
  const SpMat L = hot::primal_laplacian(b.cx, b.geom);
  EXPECT_EQ(L.rows(), 3);
  EXPECT_EQ(L.cols(), 3);
  EXPECT_EQ(L.nonZeros(), 0);
  const hot::DirichletSystem sys = hot::primal_dirichlet_system(m, b.cx, b.geom, {}, {}, {});
  EXPECT_EQ(sys.A.rows(), 0);
}

TEST(Laplacian, AnnihilatesLinearFunctionsAtInteriorVerticesForAnyWeights3D) {
  std::mt19937_64 rng(12);
  const double h = 1.0 / 4;
  for (double weight_scale : {0.0, 0.05, 0.5}) {
    hot::Mesh m = kuhn_cube(4);
    perturb_positions(m, 0.12 * h, rng);
    random_weights(m, weight_scale * h * h, rng);
    const Bundle b(m);
    EXPECT_LT(linear_residual(b, {0.4, -1.1, 0.8}), 1e-12) << "weights " << weight_scale;
  }
}

TEST(Laplacian, SymmetricWithZeroRowSumsAndCotanEntries) {
  std::mt19937_64 rng(13);
  for (hot::Mesh m : {acute_square(6), bump_surface(6)}) {
    perturb_positions(m, 0.01, rng);
    random_weights(m, 0.002, rng);
    const Bundle b(m);
    const SpMat L = hot::primal_laplacian(b.cx, b.geom);
    const Eigen::MatrixXd Ld = dense(L);
    EXPECT_LT((Ld - Ld.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((Ld * Eigen::VectorXd::Ones(Ld.cols())).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::VectorXd cot = hot::weighted_cotan_star1(b.mesh, b.cx);  // Section 5 closed form
    for (int e = 0; e < b.cx.count(1); ++e)
      EXPECT_NEAR(Ld(b.cx.cells[1][size_t(2 * e)], b.cx.cells[1][size_t(2 * e + 1)]), -cot(e), 1e-10);
  }
  // Dual Laplacian: symmetric; row sums vanish except for the ghost terms |F|/|*F| of boundary facets.
  const Bundle b(acute_square(5));
  const Eigen::MatrixXd S = dense(hot::dual_laplacian(b.cx, b.geom));
  EXPECT_LT((S - S.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  Eigen::VectorXd ghost = Eigen::VectorXd::Zero(S.rows());
  for (int t = 0; t < b.cx.count(2); ++t)
    for (int a = 0; a < 3; ++a)
      if (b.cx.neighbors[size_t(3 * t + a)] < 0) {
        const int f = b.cx.top_cells[1][size_t(3 * t + 2 - a)];
        ghost(t) += b.geom.primal_volume[1][size_t(f)] / b.geom.dual_volume[1][size_t(f)];
      }
  EXPECT_LT((S * Eigen::VectorXd::Ones(S.cols()) - ghost).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT(ghost.maxCoeff(), 0);
  // Zero-length dual edges (Kuhn cubes, right-triangle diagonals) make the dual Laplacian undefined.
  const Bundle k(kuhn_cube(2));
  EXPECT_THROW(hot::dual_laplacian(k.cx, k.geom), hot::GeometryError);
}

// ---- Poisson convergence ----------------------------------------------------------------------------

struct Problem {
  double (*u)(double, double);
  double (*f)(double, double);  // -Laplace u
};
const Problem kHarmonic{[](double x, double y) { return x * x - y * y + std::exp(x) * std::sin(y); },
                        [](double, double) { return 0.0; }};
const Problem kPoisson{[](double x, double y) { return std::sin(2 * x) * std::cos(y) + x * y * y; },
                       [](double x, double y) { return 5 * std::sin(2 * x) * std::cos(y) - 2 * x; }};

enum class Variant { plain, smooth_weights, mapped };

hot::Mesh square_variant(int N, Variant v) {
  hot::Mesh m = acute_square(N);
  const double h = 1.0 / N;
  for (int i = 0; i < m.num_vertices(); ++i) {
    double* p = m.point(i);
    const double x = p[0], y = p[1];
    if (v == Variant::smooth_weights) m.weights[size_t(i)] = 0.1 * h * h * std::sin(3 * x) * std::cos(2 * y);
    if (v == Variant::mapped) {  // smooth map of the square onto itself
      p[0] = x + 0.03 * std::sin(M_PI * x) * std::sin(2 * M_PI * y);
      p[1] = y + 0.03 * std::sin(2 * M_PI * x) * std::sin(M_PI * y);
    }
  }
  return m;
}

struct Convergence {
  std::vector<double> h, primal, dual;
};

Convergence run_convergence(const Problem& pb, Variant v, bool dual) {
  Convergence c;
  for (int N = 8; N <= 128; N *= 2) {
    const Bundle b(square_variant(N, v));
    const int n = b.mesh.num_vertices();
    std::vector<double> f(static_cast<size_t>(n)), g(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double x = b.mesh.point(i)[0], y = b.mesh.point(i)[1];
      f[size_t(i)] = pb.f(x, y);
      g[size_t(i)] = pb.u(x, y);
    }
    const hot::PoissonSolution sol = hot::solve_poisson_primal(b.mesh, b.cx, b.geom, f, g);
    EXPECT_TRUE(sol.info.success);
    EXPECT_TRUE(sol.info.spd);
    EXPECT_EQ(sol.info.solver, "cholmod-llt");
    double e2 = 0;
    for (int i = 0; i < n; ++i) {
      const double err = sol.u(i) - g[size_t(i)];
      e2 += b.geom.dual_volume[0][size_t(i)] * err * err;
    }
    c.h.push_back(1.0 / N);
    c.primal.push_back(std::sqrt(e2));
    if (!dual) continue;
    const int m = b.mesh.num_simplices(), nf = b.cx.count(1);
    const std::vector<double> cf = hot::subsimplex_circumcenters(b.mesh, b.cx, 1);
    std::vector<double> fd(static_cast<size_t>(m)), gd(static_cast<size_t>(nf));
    for (int t = 0; t < m; ++t)
      fd[size_t(t)] = pb.f(b.geom.circumcenters[size_t(2 * t)], b.geom.circumcenters[size_t(2 * t + 1)]);
    for (int e = 0; e < nf; ++e) gd[size_t(e)] = pb.u(cf[size_t(2 * e)], cf[size_t(2 * e + 1)]);
    const hot::PoissonSolution ds = hot::solve_poisson_dual(b.mesh, b.cx, b.geom, fd, gd);
    EXPECT_TRUE(ds.info.success);
    EXPECT_TRUE(ds.info.spd);
    double d2 = 0;
    for (int t = 0; t < m; ++t) {
      const double err = ds.u(t) - pb.u(b.geom.circumcenters[size_t(2 * t)], b.geom.circumcenters[size_t(2 * t + 1)]);
      d2 += b.geom.primal_volume[2][size_t(t)] * err * err;
    }
    c.dual.push_back(std::sqrt(d2));
  }
  return c;
}

TEST(Poisson, PrimalAndDualDirichletSolvesConvergeAtSecondOrder) {
  const struct {
    const char* name;
    const Problem* pb;
    Variant v;
  } cases[] = {{"harmonic", &kHarmonic, Variant::plain},
               {"poisson", &kPoisson, Variant::plain},
               {"poisson, smooth weights", &kPoisson, Variant::smooth_weights},
               {"poisson, mapped mesh", &kPoisson, Variant::mapped}};
  for (const auto& cs : cases) {
    const Convergence c = run_convergence(*cs.pb, cs.v, cs.v != Variant::mapped);
    const double p = fitted_order(c.h, c.primal);
    std::printf("  %-24s primal L2 errors", cs.name);
    for (double e : c.primal) std::printf(" %.3e", e);
    std::printf("  order %.3f\n", p);
    EXPECT_GT(p, 1.8) << cs.name;
    EXPECT_LT(c.primal.back(), 1e-4) << cs.name;
    if (!c.dual.empty()) {
      const double q = fitted_order(c.h, c.dual);
      std::printf("  %-24s dual   L2 errors", cs.name);
      for (double e : c.dual) std::printf(" %.3e", e);
      std::printf("  order %.3f\n", q);
      EXPECT_GT(q, 1.8) << cs.name;
    }
  }
}

TEST(Poisson, PrimalConvergesAtSecondOrderIn3D) {
  std::vector<double> hs, errs;
  auto u = [](const double* p) { return std::sin(p[0]) * std::exp(p[1]) * std::cos(0.5 * p[2]) + p[2] * p[2]; };
  auto f = [](const double* p) {  // -Laplace u = u_trig (1 - 1 + 1/4)... : -(-1 + 1 - 1/4) trig - 2
    return 0.25 * std::sin(p[0]) * std::exp(p[1]) * std::cos(0.5 * p[2]) - 2.0;
  };
  for (int N = 4; N <= 16; N *= 2) {
    const Bundle b(kuhn_cube(N));
    const int n = b.mesh.num_vertices();
    std::vector<double> fv(static_cast<size_t>(n)), gv(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      fv[size_t(i)] = f(b.mesh.point(i));
      gv[size_t(i)] = u(b.mesh.point(i));
    }
    const hot::PoissonSolution sol = hot::solve_poisson_primal(b.mesh, b.cx, b.geom, fv, gv);
    ASSERT_TRUE(sol.info.success);
    double e2 = 0;
    for (int i = 0; i < n; ++i) e2 += b.geom.dual_volume[0][size_t(i)] * std::pow(sol.u(i) - gv[size_t(i)], 2);
    hs.push_back(1.0 / N);
    errs.push_back(std::sqrt(e2));
  }
  const double p = fitted_order(hs, errs);
  std::printf("  3D Kuhn cube primal L2 errors %.3e %.3e %.3e  order %.3f\n", errs[0], errs[1], errs[2], p);
  EXPECT_GT(p, 1.8);
}

TEST(Poisson, IndefiniteOperatorIsFlaggedAndStillSolved) {
  std::mt19937_64 rng(21);
  hot::Mesh m = acute_square(8);
  random_weights(m, 4.0 / 64, rng);  // weights 4 h^2: many negative *1 entries
  const Bundle b(m);
  const int n = m.num_vertices();
  std::vector<double> f(static_cast<size_t>(n), 1.0), g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) g[size_t(i)] = m.point(i)[0];
  const hot::DirichletSystem sys = hot::primal_dirichlet_system(b.mesh, b.cx, b.geom, f, g);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense(sys.A)).eigenvalues();
  ASSERT_LT(ev.minCoeff(), 0) << "test setup: the weights should make L_II indefinite";
  const hot::PoissonSolution sol = hot::solve_poisson_primal(b.mesh, b.cx, b.geom, f, g);
  EXPECT_GT(sol.info.negative_stars, 0);
  EXPECT_FALSE(sol.info.spd);
  EXPECT_TRUE(sol.info.indefinite);
  EXPECT_TRUE(sol.info.success);
  EXPECT_NE(sol.info.solver, "cholmod-llt");
  if (sol.info.solver == "cholmod-ldlt") {
    EXPECT_EQ(sol.info.negative_pivots, int((ev.array() < 0).count()));
  }
  Eigen::VectorXd x(Eigen::Index(sys.unknowns.size()));
  for (size_t i = 0; i < sys.unknowns.size(); ++i) x(Eigen::Index(i)) = sol.u(sys.unknowns[i]);
  EXPECT_LT((sys.A * x - sys.rhs).norm() / sys.rhs.norm(), 1e-9);
  for (int i = 0; i < n; ++i)
    if (b.cx.boundary[0][size_t(i)]) {
      EXPECT_EQ(sol.u(i), g[size_t(i)]);
    }
}

// Unit sphere: an octahedron subdivided `levels` times, vertices projected (a closed surface in R^3).
hot::Mesh octa_sphere(int levels) {
  hot::Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  m.positions = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  m.simplices = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const int id = m.num_vertices();
      double p[3], len = 0;
      for (int c = 0; c < 3; ++c) {
        p[c] = 0.5 * (m.point(a)[c] + m.point(b)[c]);
        len += p[c] * p[c];
      }
      for (int c = 0; c < 3; ++c) m.positions.push_back(p[c] / std::sqrt(len));
      mid[key] = id;
      return id;
    };
    std::vector<int> tris;
    for (int t = 0; t < m.num_simplices(); ++t) {
      const int a = m.simplex(t)[0], b = m.simplex(t)[1], c = m.simplex(t)[2];
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      tris.insert(tris.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    m.simplices = tris;
  }
  m.weights.assign(size_t(m.num_vertices()), 0.0);
  return m;
}

TEST(Poisson, LaplaceBeltramiOnAClosedSphereWithOnePinnedVertex) {
  // -Laplace_S u = 2 u for u = z + 0.5 x (first spherical harmonics); pin vertex 0 (closed: no boundary).
  std::vector<double> hs, errs;
  for (int levels = 2; levels <= 5; ++levels) {
    const Bundle b(octa_sphere(levels));
    const int n = b.mesh.num_vertices();
    std::vector<double> f(static_cast<size_t>(n)), g(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      g[size_t(i)] = b.mesh.point(i)[2] + 0.5 * b.mesh.point(i)[0];
      f[size_t(i)] = 2 * g[size_t(i)];
    }
    EXPECT_EQ(b.cx.count(1) - n - b.cx.count(2), -2);  // Euler characteristic of the sphere
    std::vector<char> fixed(static_cast<size_t>(n), 0);
    fixed[0] = 1;
    const hot::PoissonSolution sol = hot::solve_poisson_primal(b.mesh, b.cx, b.geom, f, g, fixed);
    ASSERT_TRUE(sol.info.success);
    EXPECT_TRUE(sol.info.spd);
    EXPECT_EQ(sol.info.unknowns, n - 1);
    double e2 = 0;
    for (int i = 0; i < n; ++i) e2 += b.geom.dual_volume[0][size_t(i)] * std::pow(sol.u(i) - g[size_t(i)], 2);
    hs.push_back(std::pow(0.5, levels));
    errs.push_back(std::sqrt(e2));
    if (levels == 2) {  // nothing fixed: L is singular (constants), kappa = inf or enormous
      const hot::ConditionNumber c = hot::condition_number(hot::primal_laplacian(b.cx, b.geom));
      EXPECT_TRUE(!(c.kappa < 1e10)) << c.kappa;
    }
  }
  const double p = fitted_order(hs, errs);
  std::printf("  sphere Laplace-Beltrami L2 errors %.3e %.3e %.3e %.3e  order %.3f\n", errs[0], errs[1], errs[2],
              errs[3], p);
  EXPECT_GT(p, 1.8);
}

// ---- condition numbers ------------------------------------------------------------------------------

void expect_condition_matches_dense(const SpMat& A, const char* what) {
  hot::ConditionOptions opt;
  opt.dense_below = 0;  // force Spectra
  const hot::ConditionNumber c = hot::condition_number(A, opt);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense(A)).eigenvalues();
  const double big = ev.cwiseAbs().maxCoeff(), small = ev.cwiseAbs().minCoeff();
  const bool indefinite = ev.minCoeff() < 0;
  EXPECT_EQ(c.method, "spectra");
  EXPECT_TRUE(c.converged) << what;
  EXPECT_EQ(c.indefinite, indefinite) << what;
  EXPECT_EQ(c.negative_eigenvalues, int((ev.array() < 0).count())) << what;
  EXPECT_NEAR(std::abs(c.lambda_max), big, 1e-8 * big) << what;
  EXPECT_NEAR(std::abs(c.lambda_min), small, 1e-8 * small) << what;
  EXPECT_NEAR(c.kappa, big / small, 1e-7 * big / small) << what;
  std::printf("  %-34s n=%4d kappa %.4f (dense %.4f)%s\n", what, int(A.rows()), c.kappa, big / small,
              indefinite ? " indefinite" : "");
}

TEST(ConditionNumber, SpectraMatchesDenseEigenSolver) {
  std::mt19937_64 rng(31);
  const double h = 1.0 / 9;
  hot::Mesh m = acute_square(9);  // ~110 vertices, ~180 triangles
  const Bundle plain(m);
  expect_condition_matches_dense(hot::primal_dirichlet_system(plain.mesh, plain.cx, plain.geom, {}, {}).A,
                                 "primal L_II");
  expect_condition_matches_dense(hot::dual_dirichlet_system(plain.mesh, plain.cx, plain.geom, {}, {}).A, "dual S");
  perturb_positions(m, 0.1 * h, rng);
  random_weights(m, 0.1 * h * h, rng);
  const Bundle weighted(m);
  expect_condition_matches_dense(hot::primal_dirichlet_system(weighted.mesh, weighted.cx, weighted.geom, {}, {}).A,
                                 "primal L_II, perturbed + weights");
  expect_condition_matches_dense(hot::dual_dirichlet_system(weighted.mesh, weighted.cx, weighted.geom, {}, {}).A,
                                 "dual S, perturbed + weights");
  hot::Mesh mild = acute_square(9);
  perturb_positions(mild, 0.02 * h, rng);
  random_weights(mild, 0.02 * h * h, rng);
  const Bundle mb(mild);
  expect_condition_matches_dense(hot::dual_dirichlet_system(mb.mesh, mb.cx, mb.geom, {}, {}).A,
                                 "dual S, mildly perturbed + weights");
  random_weights(m, 4 * h * h, rng);
  const Bundle wild(m);
  expect_condition_matches_dense(hot::primal_dirichlet_system(wild.mesh, wild.cx, wild.geom, {}, {}).A,
                                 "primal L_II, large weights");
  // 3D, and the convenience wrappers (dense path for tiny matrices agrees as well)
  const Bundle cube(kuhn_cube(5));
  expect_condition_matches_dense(hot::primal_dirichlet_system(cube.mesh, cube.cx, cube.geom, {}, {}).A,
                                 "primal L_II 3D");
  const hot::ConditionNumber w = hot::primal_laplacian_condition(cube.mesh, cube.cx, cube.geom);
  EXPECT_EQ(w.size, 64);
  // Kuhn grid interior = 7-point stencil: kappa = (1 + cos(pi/N)) / (1 - cos(pi/N)), N = 5
  EXPECT_NEAR(w.kappa, (1 + std::cos(M_PI / 5)) / (1 - std::cos(M_PI / 5)), 1e-8);
  const Bundle tiny(acute_square(3));
  const hot::ConditionNumber dn = hot::dual_laplacian_condition(tiny.mesh, tiny.cx, tiny.geom);
  EXPECT_EQ(dn.method, "dense");
  const Eigen::VectorXd ev =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense(hot::dual_laplacian(tiny.cx, tiny.geom))).eigenvalues();
  EXPECT_NEAR(dn.kappa, ev.maxCoeff() / ev.minCoeff(), 1e-9 * dn.kappa);
}

// ---- quadrature ----------------------------------------------------------------------------------------

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

TEST(Quadrature, GrundmannMollerIsExactUpToItsDegree) {
  for (int n = 1; n <= 3; ++n)
    for (int degree : {5, 7}) {
      const hot::SimplexQuadrature q = hot::grundmann_moller(n, degree);
      // mean over the unit simplex of x^a y^b z^c = n! a! b! c! / (n + a + b + c)!
      for (int a = 0; a <= degree; ++a)
        for (int b = 0; a + b <= degree; ++b)
          for (int c = 0; a + b + c <= degree; ++c) {
            if ((n < 2 && b > 0) || (n < 3 && c > 0)) continue;
            double mean = 0;
            for (int p = 0; p < q.size(); ++p) {
              const double* l = q.barycentric.data() + p * (n + 1);
              mean += q.weights[size_t(p)] * std::pow(l[1], a) * (n >= 2 ? std::pow(l[2], b) : 1.0) *
                      (n >= 3 ? std::pow(l[3], c) : 1.0);
            }
            const double exact = factorial(n) * factorial(a) * factorial(b) * factorial(c) / factorial(n + a + b + c);
            EXPECT_NEAR(mean, exact, 1e-13) << "n " << n << " degree " << degree << " monomial " << a << b << c;
          }
      // and not exact one degree higher (x^(degree+1))
      double mean = 0;
      for (int p = 0; p < q.size(); ++p)
        mean += q.weights[size_t(p)] * std::pow(q.barycentric[size_t(p * (n + 1) + 1)], degree + 1);
      EXPECT_GT(std::abs(mean - factorial(n) * factorial(degree + 1) / factorial(n + degree + 1)), 1e-8);
    }
}

TEST(Quadrature, GaussLegendreIsExactToDegree2nMinus1AndNotBeyond) {
  for (int n : {1, 2, 5, 10, 20, 40, 64}) {
    const hot::LineQuadrature& q = hot::gauss_legendre(n);
    ASSERT_EQ(q.x.size(), size_t(n));
    for (int i = 0; i + 1 < n; ++i) EXPECT_LT(q.x[size_t(i)], q.x[size_t(i) + 1]);
    // int_0^1 x^p = 1/(p+1) for p <= 2n-1 (checked up to degree 40, beyond which pow loses the digits)
    for (int p = 0; p <= std::min(2 * n - 1, 40); ++p) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += q.w[size_t(i)] * std::pow(q.x[size_t(i)], p);
      EXPECT_NEAR(sum, 1.0 / (p + 1), 1e-14) << "n " << n << " degree " << p;
    }
    if (n <= 10) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += q.w[size_t(i)] * std::pow(q.x[size_t(i)], 2 * n);
      EXPECT_GT(std::abs(sum - 1.0 / (2 * n + 1)), 1e-12) << "n " << n;
    }
  }
}

// ---- Hodge-star errors ----------------------------------------------------------------------------------

TEST(HodgeStarErrors, FlagPiecesReproduceTheDualVolumes) {
  std::mt19937_64 rng(41);
  hot::Mesh m2 = acute_square(6), m3 = kuhn_cube(3), ms = bump_surface(6);
  perturb_positions(m2, 0.03, rng);
  random_weights(m2, 0.05, rng);  // large: some negative dual volumes
  perturb_positions(m3, 0.05, rng);
  random_weights(m3, 0.03, rng);
  random_weights(ms, 0.003, rng);
  for (const hot::Mesh* m : {&m2, &m3, &ms}) {
    const Bundle b(*m);
    for (int k = 0; k <= m->dim; ++k) {
      const hot::HodgeStarErrors e = hot::hodge_star_errors(b.mesh, b.cx, b.geom, k, hot::sine_field());
      double maxdiff = 0, scale = 0;
      for (int id = 0; id < b.cx.count(k); ++id) {
        maxdiff = std::max(maxdiff, std::abs(e.dual_volume[size_t(id)] - b.geom.dual_volume[size_t(k)][size_t(id)]));
        scale = std::max(scale, std::abs(b.geom.dual_volume[size_t(k)][size_t(id)]));
      }
      EXPECT_LT(maxdiff, 1e-12 * scale) << "dim " << m->dim << " amb " << m->ambient_dim << " k " << k;
      // constants are reproduced exactly by the diagonal star
      const hot::HodgeStarErrors c = hot::hodge_star_errors(b.mesh, b.cx, b.geom, k, [](const double*) { return 2.5; });
      EXPECT_LT(c.star.linf, 1e-12);
      EXPECT_LT(c.star_cochain.linf, 1e-12);
    }
  }
}

TEST(HodgeStarErrors, LinearFieldsAreExactWhereCircumcentersAreBarycenters) {
  const auto lin = hot::linear_field({0.7, -1.3, 0.4}, 0.2);
  // 2D equilateral lattice: every c_T = b_T, interior dual cells are centred on their vertex / edge.
  const Bundle b(equilateral_lattice(6, 0.3));
  EXPECT_LT(hot::hodge_star_errors(b.mesh, b.cx, b.geom, 2, lin).star.linf, 1e-14);
  for (int k = 0; k <= 1; ++k) {
    const hot::HodgeStarErrors e = hot::hodge_star_errors(b.mesh, b.cx, b.geom, k, lin);
    double interior = 0, boundary = 0;
    for (int id = 0; id < b.cx.count(k); ++id)
      (b.cx.boundary[size_t(k)][size_t(id)] ? boundary : interior) =
          std::max(b.cx.boundary[size_t(k)][size_t(id)] ? boundary : interior, e.density[size_t(id)]);
    EXPECT_LT(interior, 1e-13) << "*" << k;
    EXPECT_GT(boundary, 1e-3) << "*" << k << ": DEC-closed boundary cells are not centred";
    hot::HodgeStarErrorOptions opt;
    opt.include_boundary = false;
    const hot::HodgeStarErrors inner = hot::hodge_star_errors(b.mesh, b.cx, b.geom, k, lin, opt);
    EXPECT_LT(inner.star.l1 + inner.star.linf + inner.star_cochain.l2 + inner.inverse_cochain.linf, 1e-12);
    EXPECT_LT(inner.evaluated, e.evaluated);
  }
  // 3D body-centred cubic tetrahedra (disphenoids): c_T = b_T for every tetrahedron.
  const Bundle c(bcc_block(3));
  EXPECT_LT(hot::hodge_star_errors(c.mesh, c.cx, c.geom, 3, lin).star.linf, 1e-13);
  // Anywhere else the *d error of a linear field is |a . (b_T - c_T)| > 0.
  std::mt19937_64 rng(42);
  for (hot::Mesh m : {equilateral_lattice(5, 0.3), kuhn_cube(2)}) {
    perturb_positions(m, 0.03, rng);
    random_weights(m, 0.01, rng);
    const Bundle p(m);
    const int d = m.dim, s = d + 1;
    const hot::HodgeStarErrors e = hot::hodge_star_errors(p.mesh, p.cx, p.geom, d, lin);
    const double a[3] = {0.7, -1.3, 0.4};
    double maxe = 0;
    for (int t = 0; t < m.num_simplices(); ++t) {
      double proj = 0;
      for (int cc = 0; cc < d; ++cc) {
        double bc = 0;
        for (int v = 0; v < s; ++v) bc += m.point(m.simplex(t)[v])[cc] / s;
        proj += a[cc] * (bc - p.geom.circumcenters[size_t(d * t + cc)]);
      }
      EXPECT_NEAR(e.density[size_t(t)], std::abs(proj), 1e-12);
      maxe = std::max(maxe, e.density[size_t(t)]);
    }
    EXPECT_GT(maxe, 1e-4);
    EXPECT_GT(hot::hodge_star_errors(p.mesh, p.cx, p.geom, 0, lin).star.l2, 0);
  }
}

TEST(HodgeStarErrors, NormsFollowTheirDefinitions) {
  std::mt19937_64 rng(43);
  hot::Mesh m = acute_square(5);
  perturb_positions(m, 0.02, rng);
  random_weights(m, 0.004, rng);
  const Bundle b(m);
  for (int k = 0; k <= 2; ++k) {
    const hot::HodgeStarErrors e = hot::hodge_star_errors(b.mesh, b.cx, b.geom, k, hot::sine_field());
    const double bin = k == 1 ? 2.0 : 1.0;
    double l1 = 0, l2 = 0, linf = 0, a1 = 0, b1 = 0, a2 = 0, binf = 0;
    for (int id = 0; id < b.cx.count(k); ++id) {
      const double vp = b.geom.primal_volume[size_t(k)][size_t(id)], vd = b.geom.dual_volume[size_t(k)][size_t(id)];
      const double ip = e.primal_integral[size_t(id)], idl = e.dual_integral[size_t(id)];
      const double dens = std::abs(ip / vp - idl / vd);
      EXPECT_NEAR(e.density[size_t(id)], dens, 1e-12);
      EXPECT_NEAR(e.diamond[size_t(id)], std::abs(vp * vd) / bin, 1e-15);
      l1 += std::abs(vp * vd) / bin * dens;
      l2 += std::abs(vp * vd) / bin * dens * dens;
      linf = std::max(linf, dens);
      a1 += std::abs(vd / vp * ip - idl);
      a2 += std::pow(vd / vp * ip - idl, 2);
      b1 += std::abs(vp / vd * idl - ip);
      binf = std::max(binf, std::abs(vp / vd * idl - ip));
    }
    EXPECT_NEAR(e.star.l1, l1, 1e-12 * l1);
    EXPECT_NEAR(e.star.l2, std::sqrt(l2), 1e-12 * std::sqrt(l2));
    EXPECT_NEAR(e.star.linf, linf, 1e-14);
    EXPECT_NEAR(e.star_cochain.l1, a1, 1e-12 * a1);
    EXPECT_NEAR(e.star_cochain.l2, std::sqrt(a2), 1e-12 * std::sqrt(a2));
    EXPECT_NEAR(e.inverse_cochain.l1, b1, 1e-12 * b1);
    EXPECT_NEAR(e.inverse_cochain.linf, binf, 1e-12 * binf);
    EXPECT_EQ(e.evaluated, b.cx.count(k));
    EXPECT_EQ(e.degenerate, 0);
    EXPECT_GT(e.star.l1, 0);
  }
  // Zero-length duals (Kuhn diagonals) carry no density but are counted.
  const Bundle kc(kuhn_cube(2));
  const hot::HodgeStarErrors e = hot::hodge_star_errors(kc.mesh, kc.cx, kc.geom, 1, hot::sine_field());
  EXPECT_GT(e.degenerate, 0);
  EXPECT_TRUE(std::isfinite(e.star.l2));
}

TEST(HodgeStarErrors, NonLinearErrorsShrinkUnderRefinement) {
  double previous[3] = {INFINITY, INFINITY, INFINITY};
  for (int N : {4, 8, 16}) {
    const Bundle b(equilateral_lattice(N, 1.0 / N));
    for (int k = 0; k <= 2; ++k) {
      const hot::HodgeStarErrors e = hot::hodge_star_errors(b.mesh, b.cx, b.geom, k, hot::sine_field());
      EXPECT_GT(e.star.l2, 0);
      EXPECT_LT(e.star.l2, 0.6 * previous[k]) << "*" << k << " N " << N;
      previous[k] = e.star.l2;
    }
  }
}

// Monte Carlo: uniform samples of the domain, assigned to the vertex of least power (the power cells of a
// well-centred regular triangulation of a convex domain are the DEC dual cells), and uniform samples of
// every top simplex.
struct CellStats {
  double sum = 0, sum2 = 0;
  long count = 0;
  double mean() const { return sum / double(count); }
  double stderr_() const {
    const double mu = mean();
    return std::sqrt(std::max(sum2 / double(count) - mu * mu, 0.0) / double(count));
  }
};

void uniform_in_simplex(std::mt19937_64& rng, int d, double* lambda) {
  std::exponential_distribution<double> ex(1.0);
  double total = 0;
  for (int a = 0; a <= d; ++a) total += (lambda[a] = ex(rng));
  for (int a = 0; a <= d; ++a) lambda[a] /= total;
}

void monte_carlo_check(const Bundle& b, const hot::ScalarField& f, long samples, bool interior_only_k0,
                       std::mt19937_64& rng) {
  const hot::Mesh& m = b.mesh;
  const int d = m.dim, s = d + 1, n = m.num_vertices(), nt = m.num_simplices();
  const hot::HodgeStarErrors e0 = hot::hodge_star_errors(b.mesh, b.cx, b.geom, 0, f);
  const hot::HodgeStarErrors ed = hot::hodge_star_errors(b.mesh, b.cx, b.geom, d, f);
  std::vector<double> cdf(static_cast<size_t>(nt));
  double total = 0;
  for (int t = 0; t < nt; ++t) cdf[size_t(t)] = (total += std::abs(b.geom.primal_volume[size_t(d)][size_t(t)]));
  std::uniform_real_distribution<double> u(0, total);
  std::vector<CellStats> cells(static_cast<size_t>(n)), tets(static_cast<size_t>(nt));
  for (long i = 0; i < samples; ++i) {
    const int t = int(std::lower_bound(cdf.begin(), cdf.end(), u(rng)) - cdf.begin());
    double lam[4], x[3] = {0, 0, 0};
    uniform_in_simplex(rng, d, lam);
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < d; ++c) x[c] += lam[a] * m.point(m.simplex(t)[a])[c];
    int best = -1;
    double best_power = INFINITY;
    for (int v = 0; v < n; ++v) {
      double p = -m.weights[size_t(v)];
      for (int c = 0; c < d; ++c) p += (x[c] - m.point(v)[c]) * (x[c] - m.point(v)[c]);
      if (p < best_power) best_power = p, best = v;
    }
    const double fx = f(x);
    for (CellStats* st : {&cells[size_t(best)], &tets[size_t(t)]}) {
      st->sum += fx;
      st->sum2 += fx * fx;
      ++st->count;
    }
  }
  int checked = 0;
  for (int v = 0; v < n; ++v) {
    if (interior_only_k0 && b.cx.boundary[0][size_t(v)]) continue;
    const CellStats& st = cells[size_t(v)];
    ASSERT_GT(st.count, 1000);
    const double vol = total * double(st.count) / double(samples);
    const double p = double(st.count) / double(samples);
    EXPECT_NEAR(e0.dual_volume[size_t(v)], vol, 6 * total * std::sqrt(p * (1 - p) / double(samples))) << "vertex " << v;
    const double dual_mean = e0.dual_integral[size_t(v)] / e0.dual_volume[size_t(v)];
    EXPECT_NEAR(dual_mean, st.mean(), 6 * st.stderr_() + 1e-12) << "vertex " << v;
    double xv[3] = {0, 0, 0};
    std::copy_n(m.point(v), d, xv);
    EXPECT_NEAR(e0.density[size_t(v)], std::abs(f(xv) - st.mean()), 6 * st.stderr_() + 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 5);
  for (int t = 0; t < nt; ++t) {
    const CellStats& st = tets[size_t(t)];
    const double primal_mean = ed.primal_integral[size_t(t)] / b.geom.primal_volume[size_t(d)][size_t(t)];
    EXPECT_NEAR(primal_mean, st.mean(), 6 * st.stderr_() + 1e-12) << "simplex " << t;
    const double* c = b.geom.circumcenters.data() + size_t(d) * size_t(t);
    double cx3[3] = {0, 0, 0};
    std::copy_n(c, d, cx3);
    EXPECT_NEAR(ed.density[size_t(t)], std::abs(st.mean() - f(cx3)), 6 * st.stderr_() + 1e-12);
  }
}

TEST(HodgeStarErrors, AgreeWithMonteCarloOnAWeightedWellCentredMesh2D) {
  std::mt19937_64 rng(51);
  const double h = 0.25;
  hot::Mesh m = equilateral_lattice(5, h);
  const std::vector<char> boundary = hot::build_complex(m).boundary[0];
  perturb_positions(m, 0.06 * h, rng, &boundary);  // boundary stays on the parallelogram: convex domain
  random_weights(m, 0.03 * h * h, rng);
  const Bundle b(m);
  // the setup must be well-centred and locally regular
  for (double l : b.geom.circumcenter_barycentric) ASSERT_GT(l, 0.05);
  for (int e = 0; e < b.cx.count(1); ++e) ASSERT_GT(b.geom.dual_volume[1][size_t(e)], 0);
  const std::vector<double> ce = hot::subsimplex_circumcenters(b.mesh, b.cx, 1);
  for (int e = 0; e < b.cx.count(1); ++e) {
    const double* p = b.mesh.point(b.cx.cells[1][size_t(2 * e)]);
    const double* q = b.mesh.point(b.cx.cells[1][size_t(2 * e + 1)]);
    const double t = ((ce[size_t(2 * e)] - p[0]) * (q[0] - p[0]) + (ce[size_t(2 * e + 1)] - p[1]) * (q[1] - p[1])) /
                     ((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]));
    ASSERT_GT(t, 0.05);
    ASSERT_LT(t, 0.95);
  }
  monte_carlo_check(b, hot::sine_field(), 1500000, false, rng);
}

TEST(HodgeStarErrors, AgreeWithMonteCarloOnBodyCentredCubicTetrahedra3D) {
  std::mt19937_64 rng(52);
  const Bundle b(bcc_block(3));
  for (int v = 0; v < b.mesh.num_vertices(); ++v)
    if (!b.cx.boundary[0][size_t(v)]) {
      EXPECT_NEAR(b.geom.dual_volume[0][size_t(v)], 0.5, 1e-12);  // truncated octahedra
    }
  const hot::ScalarField f = [](const double* x) {
    return std::sin(0.9 * x[0]) * std::cos(0.7 * x[1]) + 0.3 * x[2] * x[2];
  };
  monte_carlo_check(b, f, 1500000, true, rng);
}

// ---- circumcentre placement -----------------------------------------------------------------------------

TEST(CircumcenterPlacement, CountsFarCircumcentersOnAHandMadeMesh) {
  // Three separate triangles: equilateral (c = b), right isosceles (|c - b| = sqrt(2)/6), flat obtuse
  // (0,0),(2,0),(1,0.2): c = (1,-2.4), b = (1, 0.2/3), |c - b| = 2.4 + 0.2/3.
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {0, 0, 1, 0, 0.5, std::sqrt(3.0) / 2,  // equilateral
                 3, 0, 4, 0, 3,   1,                   // right isosceles
                 5, 0, 7, 0, 6,   0.2};                // obtuse
  m.simplices = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  m.weights.assign(9, 0.0);
  const double diag = std::hypot(7.0, 1.0);
  const Bundle b(m);
  EXPECT_EQ(hot::count_far_circumcenters(b.mesh, b.geom, 1e-12), 2);       // equilateral: distance 0
  EXPECT_EQ(hot::count_far_circumcenters(b.mesh, b.geom, 0.2 / diag), 2);  // sqrt(2)/6 = 0.2357
  EXPECT_EQ(hot::count_far_circumcenters(b.mesh, b.geom, 0.25 / diag), 1);
  EXPECT_EQ(hot::count_far_circumcenters(b.mesh, b.geom, 2.4 / diag), 1);  // 2.4667
  EXPECT_EQ(hot::count_far_circumcenters(b.mesh, b.geom, 2.5 / diag), 0);
  EXPECT_EQ(hot::count_far_circumcenters(b.mesh, b.geom), 2);  // Fig. 11 threshold 0.5%
  // Weights w_i = |b - x_i|^2 put the weighted circumcentre of the right triangle on its barycentre.
  for (int i = 3; i < 6; ++i)
    m.weights[size_t(i)] = std::pow(m.point(i)[0] - 10.0 / 3, 2) + std::pow(m.point(i)[1] - 1.0 / 3, 2);
  const Bundle w(m);
  EXPECT_EQ(hot::count_far_circumcenters(w.mesh, w.geom, 1e-9), 1);
  // 3D: BCC disphenoids are all centred, perturbed Kuhn cubes are not.
  const Bundle c(bcc_block(2));
  EXPECT_EQ(hot::count_far_circumcenters(c.mesh, c.geom, 1e-9), 0);
  const Bundle k(kuhn_cube(2));
  EXPECT_EQ(hot::count_far_circumcenters(k.mesh, k.geom, 0.005), k.mesh.num_simplices());
}

}  // namespace

// MeshGeometry builds each quantity once, keeps the complex across weight changes, and gives the values of
// the flat-array functions.
TEST(MeshGeometryCache, BuildsOnceAndKeepsTheConnectivityAcrossWeightChanges) {
  hot::Mesh mesh;
  mesh.dim = mesh.ambient_dim = 2;
  mesh.positions = {0, 0, 1, 0, 0, 1, 1, 1, 0.5, 0.4};
  mesh.simplices = {0, 1, 4, 1, 3, 4, 3, 2, 4, 2, 0, 4};
  mesh.weights = {0, 0, 0, 0, 0.01};
  hot::MeshGeometry geometry(mesh);
  const hot::PrimalDual& a = geometry.primal_dual();
  const hot::Complex& cx = geometry.complex();
  EXPECT_EQ(geometry.complex_builds(), 1);
  EXPECT_EQ(geometry.primal_dual_builds(), 1);
  const hot::PrimalDual direct = hot::primal_dual_geometry(mesh, hot::build_complex(mesh));
  EXPECT_EQ(a.dual_volume[1], direct.dual_volume[1]);
  EXPECT_EQ(cx.cells[1], hot::build_complex(mesh).cells[1]);
  geometry.primal_dual();
  geometry.ghost_facets();
  EXPECT_EQ(geometry.complex_builds(), 1);
  EXPECT_EQ(geometry.primal_dual_builds(), 1);
  std::vector<double> w = {0, 0.02, 0, 0, 0};
  geometry.set_weights(w);
  hot::Mesh changed = mesh;
  changed.weights = w;
  const hot::PrimalDual& b = geometry.primal_dual();
  EXPECT_EQ(geometry.complex_builds(), 1);
  EXPECT_EQ(geometry.primal_dual_builds(), 2);
  EXPECT_EQ(b.dual_volume[1], hot::primal_dual_geometry(changed, hot::build_complex(changed)).dual_volume[1]);
  EXPECT_NE(b.dual_volume[1], direct.dual_volume[1]);
  EXPECT_THROW(geometry.set_weights({1, 2}), hot::Error);
}
