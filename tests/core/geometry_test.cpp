// Independent verification of hot's primal-dual geometry (include/hot/core/geometry.hpp) against first
// principles: equal powers, orthogonal projections, the closed forms of Appendix A, the flag
// decomposition, the diamond identity sum |s||*s| = binom(d,k)|M|, cotangents, Euler characteristics and
// power cells clipped half-plane by half-plane. Reference values come from tests/test_meshes.hpp (own Eigen
// solves, quadrature and gift-wrapped regular triangulations), never from hot's src/core/geometry internals.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "hot/core/geometry.hpp"
#include "test_meshes.hpp"

namespace {

using hot_test::binom;
using hot_test::random_simplex;
using hot_test::Simplex;
using hot_test::Vec;

// Set to a value other than 1 to check that the tests below can fail (each multiplies its expectation).
constexpr double kSabotage = 1.0;
// The same for the combinatorial tests: added to expected counts.
constexpr int kSabotageCount = 0;

Vec lib_center(const Simplex& s) {
  Vec c(s.amb);
  EXPECT_TRUE(hot::weighted_circumcenter(s.amb, s.k, s.flat.data(), s.w.data(), c.data()));
  return c;
}

// ---------------------------------------------------------------------------------------------------
// 0. The Grundmann-Moller rule used by every integral below is exact to its degree.

TEST(Quadrature, GrundmannMollerIsExactForMonomialsUpToItsDegree) {
  std::mt19937_64 rng(7);
  for (int n = 1; n <= 3; ++n)
    for (int s = 0; s <= 2; ++s) {
      const Simplex T = random_simplex(rng, 3, n, 0);
      const auto p = T.pts();
      const double vol = hot_test::measure(p);
      // int_T prod lambda_a^alpha_a = |T| n! prod alpha_a! / (n + |alpha|)!
      std::vector<int> alpha(size_t(n) + 1, 0);
      std::function<void(int, int)> rec = [&](int slot, int left) {
        if (slot == n) {
          alpha[size_t(n)] = left;
          double expected = vol * hot_test::factorial(n);
          int total = 0;
          for (int a : alpha) {
            expected *= hot_test::factorial(a);
            total += a;
          }
          expected /= hot_test::factorial(n + total);
          const double got = hot_test::integrate(
              p,
              [&](const Vec& x) {
                const Vec b = hot_test::barycentric(p, x);
                double v = 1;
                for (int a = 0; a <= n; ++a) v *= std::pow(b(a), alpha[size_t(a)]);
                return v;
              },
              s);
          EXPECT_NEAR(got, kSabotage * expected, 1e-12 * vol) << "n " << n << " s " << s << " degree " << total;
          return;
        }
        for (int v = 0; v <= left; ++v) {
          alpha[size_t(slot)] = v;
          rec(slot + 1, left - v);
        }
      };
      for (int degree = 0; degree <= 2 * s + 1; ++degree) rec(0, degree);
    }
}

// ---------------------------------------------------------------------------------------------------
// 1. Weighted circumcentres: equal power, in the affine hull, equal to an independent solve (and to CGAL's
//    construction: tests/cgal/reference_test.cpp), and projecting orthogonally onto the circumcentres of their
//    faces (Fig. 4).

struct CenterCase {
  int amb, k;
};

class WeightedCircumcenter : public ::testing::TestWithParam<CenterCase> {};

TEST_P(WeightedCircumcenter, HasEqualPowerToEveryVertexAndMatchesIndependentSolves) {
  const auto [amb, k] = GetParam();
  std::mt19937_64 rng(100 + 10 * amb + k);
  for (int trial = 0; trial < 200; ++trial) {
    const Simplex s = random_simplex(rng, amb, k, trial % 3 == 0 ? 0.0 : 0.8);
    const auto p = s.pts();
    const Vec c = lib_center(s);
    const double scale = 1 + (c - p[0]).squaredNorm();
    const double p0 = (c - p[0]).squaredNorm() - s.w[0];
    for (int a = 1; a <= k; ++a)
      EXPECT_NEAR((c - p[size_t(a)]).squaredNorm() - s.w[size_t(a)], kSabotage * p0, 1e-11 * scale)
          << "trial " << trial << " vertex " << a;
    // c lies in the affine hull of the simplex
    const Vec bary = hot_test::barycentric(p, c);
    Vec back = Vec::Zero(amb);
    for (int a = 0; a <= k; ++a) back += bary(a) * p[size_t(a)];
    EXPECT_LT((back - c).norm(), 1e-11 * std::sqrt(scale)) << "trial " << trial;
    // an independent linear solve, and the library's barycentric variant
    const Vec own = hot_test::circumcenter(p, s.w);
    EXPECT_LT((own - c).norm(), 1e-11 * std::sqrt(scale)) << "trial " << trial;
    std::vector<double> lb(size_t(k) + 1);
    ASSERT_TRUE(hot::weighted_circumcenter_barycentric(amb, k, s.flat.data(), s.w.data(), lb.data()));
    for (int a = 0; a <= k; ++a) EXPECT_NEAR(lb[size_t(a)], bary(a), 1e-10 * std::sqrt(scale));
  }
}

// (an edge has no proper faces but its vertices: k >= 2 only)
class CircumcenterProjection : public ::testing::TestWithParam<CenterCase> {};

TEST_P(CircumcenterProjection, ProjectsOrthogonallyOntoTheCircumcentresOfItsFaces) {
  const auto [amb, k] = GetParam();
  std::mt19937_64 rng(200 + 10 * amb + k);
  for (int trial = 0; trial < 200; ++trial) {
    const Simplex s = random_simplex(rng, amb, k, 0.8);
    const Vec c = lib_center(s);
    const auto p = s.pts();
    // every proper face with at least 2 vertices
    for (int mask = 1; mask < (1 << (k + 1)) - 1; ++mask) {
      std::vector<int> local;
      for (int a = 0; a <= k; ++a)
        if (mask & (1 << a)) local.push_back(a);
      if (local.size() < 2) continue;
      const Simplex f = s.sub(local);
      const Vec cf = lib_center(f);
      const Vec diff = c - cf;
      // diff is orthogonal to every edge of the face: for a tet and a triangle face, parallel to its normal;
      // for a triangle and an edge, perpendicular to the edge.
      for (size_t a = 1; a < local.size(); ++a) {
        const Vec e = p[size_t(local[a])] - p[size_t(local[0])];
        EXPECT_NEAR(diff.dot(e) * kSabotage + (kSabotage - 1) * diff.norm() * e.norm(), 0.0,
                    1e-10 * (1 + diff.norm()) * e.norm())
            << "trial " << trial << " face mask " << mask;
      }
      if (amb == 3 && k == 3 && local.size() == 3) {
        const Vec e1 = p[size_t(local[1])] - p[size_t(local[0])], e2 = p[size_t(local[2])] - p[size_t(local[0])];
        const Eigen::Vector3d n = Eigen::Vector3d(e1).cross(Eigen::Vector3d(e2)).normalized();
        EXPECT_NEAR(Eigen::Vector3d(diff).cross(n).norm() * kSabotage + (kSabotage - 1) * diff.norm(), 0.0,
                    1e-10 * (1 + diff.norm()))
            << "c_T - c_F not parallel to the face normal, trial " << trial;
      }
    }
  }
}

auto center_case_name = [](const auto& info) {
  return "R" + std::to_string(info.param.amb) + "_k" + std::to_string(info.param.k);
};
INSTANTIATE_TEST_SUITE_P(AllCases, WeightedCircumcenter,
                         ::testing::Values(CenterCase{2, 1}, CenterCase{2, 2}, CenterCase{3, 1}, CenterCase{3, 2},
                                           CenterCase{3, 3}),
                         center_case_name);
INSTANTIATE_TEST_SUITE_P(Faces, CircumcenterProjection,
                         ::testing::Values(CenterCase{2, 2}, CenterCase{3, 2}, CenterCase{3, 3}), center_case_name);

// ---------------------------------------------------------------------------------------------------
// 2. simplex_distances: the closed forms of Appendix A and the geometric signed distances; flag volumes.

double cot_at(const Vec& apex, const Vec& a, const Vec& b) {
  const Vec u = a - apex, v = b - apex;
  const double cosv = u.dot(v);
  const double sinv = std::sqrt(std::max(0.0, u.squaredNorm() * v.squaredNorm() - cosv * cosv));
  return cosv / sinv;
}

class Distances2D : public ::testing::TestWithParam<int> {};

TEST_P(Distances2D, MatchClosedFormsAndGeometricDistances) {
  const int amb = GetParam();
  std::mt19937_64 rng(300 + amb);
  int swapped_mismatch = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Simplex s = random_simplex(rng, amb, 2, trial % 4 == 0 ? 0.0 : 0.8);
    const auto p = s.pts();
    hot::SimplexDistances sd;
    ASSERT_TRUE(hot::simplex_distances(2, amb, s.flat.data(), s.w.data(), sd));
    const Vec cT = hot_test::circumcenter(p, s.w);
    for (int c = 0; c < amb; ++c) EXPECT_NEAR(sd.center[size_t(c)], cT(c), 1e-10 * (1 + cT.norm()));
    const double area = hot_test::measure(p);
    double flag_area = 0;
    for (int e = 0; e < 3; ++e) {
      const int i = hot::kEdgeVertices2[e][0], j = hot::kEdgeVertices2[e][1], k = 3 - i - j;
      const Vec &xi = p[size_t(i)], &xj = p[size_t(j)], &xk = p[size_t(k)];
      const double wi = s.w[size_t(i)], wj = s.w[size_t(j)], wk = s.w[size_t(k)];
      const double L = (xj - xi).norm();
      EXPECT_NEAR(sd.edge_length[size_t(e)], L, 1e-13);
      // d_ij = (|e|^2 + w_i - w_j) / (2|e|)
      EXPECT_NEAR(sd.d_first[size_t(e)], kSabotage * (L * L + wi - wj) / (2 * L), 1e-12 * (1 + std::abs(wi - wj) / L));
      // true signed distance from c_ij to c_ijk, towards x_k
      const Vec ce = hot_test::circumcenter({xi, xj}, {wi, wj});
      const double h_true = hot_test::signed_offset({xi, xj}, xk, ce, cT);
      const double h = sd.h[0][size_t(e)];
      const double tol = 1e-10 * (1 + std::abs(h_true));
      EXPECT_NEAR(h, kSabotage * h_true, tol) << "trial " << trial << " edge " << e;
      // Appendix A: h_k = cot(b_k)|e|/2 + (cot(b_i) w_j + cot(b_j) w_i)/(2|e|) - w_k |e| / (4|t|),
      // b_a = angle at x_a. (The pairing as printed is the right one; the swapped one is not.)
      const double bi = cot_at(xi, xj, xk), bj = cot_at(xj, xk, xi), bk = cot_at(xk, xi, xj);
      const double h_paper = bk * L / 2 + (bi * wj + bj * wi) / (2 * L) - wk * L / (4 * area);
      const double h_swapped = bk * L / 2 + (bi * wi + bj * wj) / (2 * L) - wk * L / (4 * area);
      EXPECT_NEAR(h_paper, h_true, tol) << "Appendix A cot formula, trial " << trial << " edge " << e;
      if (std::abs(h_swapped - h_true) > 1e-3) ++swapped_mismatch;
      flag_area += L * h / 2;  // flags (i,j,k) and (j,i,k): d_ij h/2 + d_ji h/2
    }
    // the 6 flags d h / 2 sum to the area
    EXPECT_NEAR(flag_area, kSabotage * area, 1e-12 * (1 + area)) << "trial " << trial;
  }
  EXPECT_GT(swapped_mismatch, 100) << "the swapped cot pairing should NOT reproduce the geometry";
}

INSTANTIATE_TEST_SUITE_P(PlanarAndSurface, Distances2D, ::testing::Values(2, 3),
                         [](const auto& info) { return "R" + std::to_string(info.param); });

TEST(Distances3D, MatchGeometricDistancesAndFlagVolumesSumToTheTet) {
  std::mt19937_64 rng(400);
  for (int trial = 0; trial < 300; ++trial) {
    const Simplex s = random_simplex(rng, 3, 3, trial % 4 == 0 ? 0.0 : 0.8);
    const auto p = s.pts();
    hot::SimplexDistances sd;
    ASSERT_TRUE(hot::simplex_distances(3, 3, s.flat.data(), s.w.data(), sd));
    const Vec cT = hot_test::circumcenter(p, s.w);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sd.center[size_t(c)], cT(c), 1e-10 * (1 + cT.norm()));
    for (int e = 0; e < 6; ++e) {
      const int i = hot::kEdgeVertices3[e][0], j = hot::kEdgeVertices3[e][1];
      const double L = (p[size_t(j)] - p[size_t(i)]).norm();
      EXPECT_NEAR(sd.edge_length[size_t(e)], L, 1e-13);
      EXPECT_NEAR(sd.d_first[size_t(e)], kSabotage * (L * L + s.w[size_t(i)] - s.w[size_t(j)]) / (2 * L),
                  1e-12 * (1 + 1 / L));
    }
    double flag_volume = 0;
    for (int a = 0; a < 4; ++a) {
      const int* fv = hot::kFaceVertices3[a];
      const std::vector<Vec> fp{p[size_t(fv[0])], p[size_t(fv[1])], p[size_t(fv[2])]};
      const std::vector<double> fw{s.w[size_t(fv[0])], s.w[size_t(fv[1])], s.w[size_t(fv[2])]};
      const Vec cF = hot_test::circumcenter(fp, fw);
      // H: from the face circumcentre to c_T, positive towards local vertex a
      const double H_true = hot_test::signed_offset(fp, p[size_t(a)], cF, cT);
      EXPECT_NEAR(sd.H[size_t(a)], kSabotage * H_true, 1e-10 * (1 + std::abs(H_true))) << "trial " << trial;
      for (int slot = 0; slot < 3; ++slot) {
        const int e = hot::kFaceEdges3[a][slot], opp = hot::kFaceEdgeOpposite3[a][slot];
        const int i = hot::kEdgeVertices3[e][0], j = hot::kEdgeVertices3[e][1];
        ASSERT_TRUE(opp != i && opp != j && opp != a);
        const Vec ce = hot_test::circumcenter({p[size_t(i)], p[size_t(j)]}, {s.w[size_t(i)], s.w[size_t(j)]});
        const double h_true = hot_test::signed_offset({p[size_t(i)], p[size_t(j)]}, p[size_t(opp)], ce, cF);
        EXPECT_NEAR(sd.h[size_t(a)][size_t(slot)], kSabotage * h_true, 1e-10 * (1 + std::abs(h_true)))
            << "trial " << trial << " face " << a << " slot " << slot;
        // flags (i,j,opp,a) and (j,i,opp,a): (d_ij + d_ji) h H / 6
        flag_volume += sd.edge_length[size_t(e)] * sd.h[size_t(a)][size_t(slot)] * sd.H[size_t(a)] / 6;
      }
    }
    const double vol = hot_test::measure(p);
    EXPECT_NEAR(flag_volume, kSabotage * vol, 1e-12 * (1 + vol)) << "24 flags d h H / 6, trial " << trial;
  }
}

// ---------------------------------------------------------------------------------------------------
// Meshes used below: regular triangulations of random weighted points (gift wrapping, tests/test_meshes.hpp,
// checked against the definition here and against CGAL in tests/cgal/reference_test.cpp) and non-regular ones.

struct NamedMesh {
  std::string name;
  hot::Mesh mesh;
  bool regular = false;
};

std::vector<NamedMesh> test_meshes() {
  std::vector<NamedMesh> out;
  auto r2 = hot_test::random_regular(2, 150, 11, 1.5);
  EXPECT_EQ(r2.ambiguous, 0);
  out.push_back({"regular2d", r2.mesh, true});
  auto r3 = hot_test::random_regular(3, 90, 12, 1.5);
  EXPECT_EQ(r3.ambiguous, 0);
  out.push_back({"regular3d", r3.mesh, true});
  out.push_back({"grid2d", hot_test::perturbed_grid_2d(9, 7, 0.35, 0.8, 13), false});
  out.push_back({"grid3d", hot_test::perturbed_grid_3d(4, 0.3, 0.8, 14), false});
  out.push_back({"surface", hot_test::bumpy_surface(8, 8, 0.3, 0.8, 0.3, 15), false});
  for (const auto& m : out)
    if (m.regular) {
      EXPECT_EQ(hot_test::regularity_problem(m.mesh), "") << m.name;
    }
  return out;
}

double own_volume(const hot::Mesh& mesh) {
  double v = 0;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    std::vector<Vec> p;
    for (int a = 0; a <= mesh.dim; ++a) p.push_back(hot_test::vertex(mesh, mesh.simplex(t)[a]));
    v += hot_test::measure(p);
  }
  return v;
}

std::map<std::vector<int>, int> cell_index(const hot::Complex& cx, int k) {
  std::map<std::vector<int>, int> idx;
  for (int i = 0; i < cx.count(k); ++i) {
    std::vector<int> v(cx.cells[size_t(k)].begin() + (k + 1) * i, cx.cells[size_t(k)].begin() + (k + 1) * (i + 1));
    std::sort(v.begin(), v.end());
    idx[v] = i;
  }
  return idx;
}

// ---------------------------------------------------------------------------------------------------
// 3. The diamond identity: sum over k-simplices of |s| |*s| = binom(d,k) |M|, for every k.

TEST(PrimalDual, PrimalTimesDualSumsToBinomTimesVolumeForEveryStar) {
  for (const auto& [name, mesh, regular] : test_meshes()) {
    const hot_test::OwnStars own = hot_test::own_stars(mesh);
    if (regular) {
      EXPECT_GT(own.outcentred, 0) << name << ": want outcentred simplices";
    }
    const hot::Complex cx = hot::build_complex(mesh);
    const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
    const double M = own_volume(mesh);
    EXPECT_NEAR(g.volume, M, 1e-12 * M) << name;
    for (int k = 0; k <= mesh.dim; ++k) {
      double sum = 0;
      for (size_t i = 0; i < g.primal_volume[size_t(k)].size(); ++i)
        sum += g.primal_volume[size_t(k)][i] * g.dual_volume[size_t(k)][i];
      EXPECT_NEAR(sum, kSabotage * binom(mesh.dim, k) * M, 1e-10 * binom(mesh.dim, k) * M) << name << " k " << k;
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// 4. Cotangent formulas for *1.

TEST(Cotan, UnweightedStar1IsHalfTheSumOfOppositeCotangents) {
  std::vector<NamedMesh> meshes;
  {
    std::mt19937_64 rng(21);
    std::vector<double> pos, w;
    hot_test::random_points(rng, 2, 120, 0, 1, 0, 0, pos, w);
    auto r = hot_test::gift_wrap_regular(2, pos, {});
    ASSERT_EQ(r.ambiguous, 0);
    meshes.push_back({"delaunay", r.mesh, true});
  }
  meshes.push_back({"grid", hot_test::perturbed_grid_2d(8, 8, 0.4, 0.0, 22), false});
  {
    hot::Mesh s = hot_test::bumpy_surface(7, 6, 0.3, 0.0, 0.4, 23);
    meshes.push_back({"surface", s, false});
  }
  for (auto& [name, mesh, regular] : meshes) {
    mesh.weights.assign(size_t(mesh.num_vertices()), 0.0);
    const hot::Complex cx = hot::build_complex(mesh);
    const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
    const Eigen::VectorXd star = hot::hodge_star_diagonal(g, 1);
    const auto idx = cell_index(cx, 1);
    std::vector<double> expected(size_t(cx.count(1)), 0.0);
    for (int t = 0; t < mesh.num_simplices(); ++t) {
      const int* v = mesh.simplex(t);
      for (int a = 0; a < 3; ++a) {
        const int i = v[a], j = v[(a + 1) % 3], k = v[(a + 2) % 3];
        std::vector<int> key{std::min(i, j), std::max(i, j)};
        expected[size_t(idx.at(key))] +=
            0.5 * cot_at(hot_test::vertex(mesh, k), hot_test::vertex(mesh, i), hot_test::vertex(mesh, j));
      }
    }
    int negative = 0;
    for (int e = 0; e < cx.count(1); ++e) {
      EXPECT_NEAR(star(e), kSabotage * expected[size_t(e)], 1e-10 * (1 + std::abs(expected[size_t(e)])))
          << name << " edge " << e;
      negative += expected[size_t(e)] < 0;
    }
    if (name == "grid") {
      EXPECT_GT(negative, 0) << "the jittered grid should have non-Delaunay edges";
    }
  }
}

TEST(Cotan, WeightedCotanFormulaEqualsTheDualOverPrimalRatio) {
  std::vector<NamedMesh> meshes;
  meshes.push_back({"regular", hot_test::random_regular(2, 120, 31, 1.5).mesh, true});
  meshes.push_back({"grid", hot_test::perturbed_grid_2d(8, 8, 0.4, 1.0, 32), false});
  meshes.push_back({"surface", hot_test::bumpy_surface(7, 6, 0.3, 1.0, 0.4, 33), false});
  for (const auto& [name, mesh, regular] : meshes) {
    const hot::Complex cx = hot::build_complex(mesh);
    const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
    const Eigen::VectorXd star = hot::hodge_star_diagonal(g, 1);
    const Eigen::VectorXd cot = hot::weighted_cotan_star1(mesh, cx);
    ASSERT_EQ(star.size(), cot.size());
    // and the per-triangle h_k / |e| from Appendix A's cot formula with own cotangents
    const auto idx = cell_index(cx, 1);
    std::vector<double> paper(size_t(cx.count(1)), 0.0);
    // conditioning of the three routes (cot formula, dual/primal ratio, Appendix A h_k): slivers on the hull
    // of a random point set have |*1| ~ 1e4, where they agree to ~1e-13 cond^2 only
    std::vector<double> cond(size_t(cx.count(1)), 1.0);
    for (int t = 0; t < mesh.num_simplices(); ++t) {
      const int* v = mesh.simplex(t);
      std::vector<Vec> p;
      for (int a = 0; a < 3; ++a) p.push_back(hot_test::vertex(mesh, v[a]));
      const double area = hot_test::measure(p);
      double longest = 0;
      for (int a = 0; a < 3; ++a) longest = std::max(longest, (p[size_t(a)] - p[size_t((a + 1) % 3)]).squaredNorm());
      for (int a = 0; a < 3; ++a) {
        double& c = cond[size_t(idx.at({std::min(v[a], v[(a + 1) % 3]), std::max(v[a], v[(a + 1) % 3])}))];
        c = std::max(c, longest / area);
      }
      for (int a = 0; a < 3; ++a) {
        const int i = v[a], j = v[(a + 1) % 3], k = v[(a + 2) % 3];
        const Vec xi = hot_test::vertex(mesh, i), xj = hot_test::vertex(mesh, j), xk = hot_test::vertex(mesh, k);
        const double wi = hot_test::weight_of(mesh, i), wj = hot_test::weight_of(mesh, j),
                     wk = hot_test::weight_of(mesh, k);
        const double L = (xj - xi).norm();
        const double h = cot_at(xk, xi, xj) * L / 2 + (cot_at(xi, xj, xk) * wj + cot_at(xj, xk, xi) * wi) / (2 * L) -
                         wk * L / (4 * area);
        paper[size_t(idx.at({std::min(i, j), std::max(i, j)}))] += h / L;
      }
    }
    for (Eigen::Index e = 0; e < star.size(); ++e) {
      const double tol = 1e-11 * (1 + std::abs(star(e))) + 1e-13 * cond[size_t(e)] * cond[size_t(e)];
      EXPECT_NEAR(cot(e), kSabotage * star(e), tol) << name << " edge " << e << " cond " << cond[size_t(e)];
      EXPECT_NEAR(paper[size_t(e)], star(e), tol) << name << " edge " << e << " cond " << cond[size_t(e)];
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// 5. build_complex: counts, Euler characteristic, boundary flags, neighbours.

void check_complex_against_own_enumeration(const hot::Mesh& mesh, const std::string& name) {
  const hot::Complex cx = hot::build_complex(mesh);
  const hot_test::Faces own = hot_test::enumerate_faces(mesh);
  const int d = mesh.dim, s = d + 1;
  EXPECT_EQ(cx.nonmanifold_facets, 0) << name;
  EXPECT_EQ(cx.count(0), mesh.num_vertices()) << name;
  EXPECT_EQ(cx.count(d), mesh.num_simplices()) << name;
  for (int k = 1; k < d; ++k) {
    ASSERT_EQ(cx.count(k), own.count(k)) << name << " k " << k;
    std::set<std::vector<int>> a(own.cells[size_t(k)].begin(), own.cells[size_t(k)].end()), b;
    for (int i = 0; i < cx.count(k); ++i) {
      std::vector<int> v(cx.cells[size_t(k)].begin() + (k + 1) * i, cx.cells[size_t(k)].begin() + (k + 1) * (i + 1));
      EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
      b.insert(v);
    }
    EXPECT_EQ(a, b) << name << " k " << k;
  }
  // Euler characteristic of a disk / ball (referenced vertices only: hidden ones are not in the complex)
  int V = 0;
  for (char r : own.referenced) V += r;
  long chi = V;
  for (int k = 1; k <= d; ++k) chi += (k % 2 ? -1 : 1) * long(cx.count(k));
  EXPECT_EQ(chi, 1 + kSabotageCount) << name;
  // boundary flags: facets with one coface, and every face of such a facet
  std::array<std::set<std::vector<int>>, 4> bd;
  for (int f = 0; f < own.count(d - 1); ++f)
    if (own.cofaces[size_t(d - 1)][size_t(f)] == 1) {
      const auto& fv = own.cells[size_t(d - 1)][size_t(f)];
      for (int mask = 1; mask < (1 << d); ++mask) {
        std::vector<int> sub;
        for (int a = 0; a < d; ++a)
          if (mask & (1 << a)) sub.push_back(fv[size_t(a)]);
        bd[sub.size() - 1].insert(sub);
      }
    }
  for (int k = 0; k < d; ++k) {
    ASSERT_EQ(int(cx.boundary[size_t(k)].size()), cx.count(k));
    for (int i = 0; i < cx.count(k); ++i) {
      std::vector<int> v(cx.cells[size_t(k)].begin() + (k + 1) * i, cx.cells[size_t(k)].begin() + (k + 1) * (i + 1));
      EXPECT_EQ(bool(cx.boundary[size_t(k)][size_t(i)]), bd[size_t(k)].count(v) > 0)
          << name << " k " << k << " id " << i;
    }
  }
  // the boundary of a disk is a cycle (V_b = E_b); of a ball, a sphere (V_b - E_b + F_b = 2)
  if (d == 2) {
    EXPECT_EQ(bd[0].size(), bd[1].size()) << name;
  }
  if (d == 3) {
    EXPECT_EQ(long(bd[0].size()) - long(bd[1].size()) + long(bd[2].size()), 2) << name;
  }
  // top_cells: the local sub-simplex order of geometry.hpp
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    const int ne = d == 2 ? 3 : 6;
    for (int e = 0; e < ne; ++e) {
      const int* le = d == 2 ? hot::kEdgeVertices2[e] : hot::kEdgeVertices3[e];
      const int id = cx.top_cells[1][size_t(ne * t + e)];
      std::vector<int> want{std::min(v[le[0]], v[le[1]]), std::max(v[le[0]], v[le[1]])};
      EXPECT_EQ(std::vector<int>(cx.cells[1].begin() + 2 * id, cx.cells[1].begin() + 2 * id + 2), want);
    }
    if (d == 3)
      for (int a = 0; a < 4; ++a) {
        std::vector<int> want{v[hot::kFaceVertices3[a][0]], v[hot::kFaceVertices3[a][1]], v[hot::kFaceVertices3[a][2]]};
        std::sort(want.begin(), want.end());
        const int id = cx.top_cells[2][size_t(4 * t + a)];
        EXPECT_EQ(std::vector<int>(cx.cells[2].begin() + 3 * id, cx.cells[2].begin() + 3 * id + 3), want);
      }
  }
  // neighbours: mutual, across the facet opposite local vertex a, -1 exactly on the boundary
  ASSERT_EQ(cx.neighbors.size(), size_t(mesh.num_simplices()) * size_t(s));
  for (int t = 0; t < mesh.num_simplices(); ++t)
    for (int a = 0; a < s; ++a) {
      std::vector<int> facet;
      for (int b = 0; b < s; ++b)
        if (b != a) facet.push_back(mesh.simplex(t)[b]);
      std::sort(facet.begin(), facet.end());
      const int u = cx.neighbors[size_t(s * t + a)];
      if (u < 0) {
        EXPECT_EQ(bd[size_t(d - 1)].count(facet), 1u) << name;
        continue;
      }
      EXPECT_EQ(bd[size_t(d - 1)].count(facet), 0u) << name;
      int back = 0;
      for (int b = 0; b < s; ++b)
        if (cx.neighbors[size_t(s * u + b)] == t) {
          ++back;
          std::vector<int> other;
          for (int c = 0; c < s; ++c)
            if (c != b) other.push_back(mesh.simplex(u)[c]);
          std::sort(other.begin(), other.end());
          EXPECT_EQ(other, facet) << name << ": neighbour " << u << " of " << t << " shares a different facet";
        }
      EXPECT_EQ(back, 1) << name << ": neighbours not mutual, " << t << " -> " << u;
    }
}

TEST(Complex, EulerCharacteristicBoundaryAndNeighboursOnRandomMeshes) {
  check_complex_against_own_enumeration(hot_test::random_regular(2, 150, 41, 1.5).mesh, "regular2d");
  check_complex_against_own_enumeration(hot_test::perturbed_grid_2d(9, 5, 0.3, 0.5, 42), "grid2d");
  check_complex_against_own_enumeration(hot_test::random_regular(3, 80, 43, 1.5).mesh, "regular3d");
  check_complex_against_own_enumeration(hot_test::perturbed_grid_3d(3, 0.3, 0.5, 44), "grid3d");
  check_complex_against_own_enumeration(hot_test::bumpy_surface(6, 5, 0.3, 0.5, 0.3, 45), "surface");
}

TEST(Complex, HandMadeMeshesHaveTheExpectedCellsBoundaryAndNeighbours) {
  {  // unit square with a centre vertex 4: four triangles around it
    hot::Mesh m;
    m.dim = m.ambient_dim = 2;
    m.positions = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};
    m.simplices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
    const hot::Complex cx = hot::build_complex(m);
    EXPECT_EQ(cx.count(0), 5);
    EXPECT_EQ(cx.count(1), 8 + kSabotageCount);
    EXPECT_EQ(cx.count(2), 4);
    EXPECT_EQ(std::vector<char>(cx.boundary[0].begin(), cx.boundary[0].end()), (std::vector<char>{1, 1, 1, 1, 0}));
    const auto idx = cell_index(cx, 1);
    for (auto [e, bdry] : std::vector<std::pair<std::vector<int>, int>>{
             {{0, 1}, 1}, {{1, 2}, 1}, {{2, 3}, 1}, {{0, 3}, 1}, {{0, 4}, 0}, {{1, 4}, 0}, {{2, 4}, 0}, {{3, 4}, 0}})
      EXPECT_EQ(int(cx.boundary[1][size_t(idx.at(e))]), bdry) << e[0] << "-" << e[1];
    // triangle 0 = (0,1,4): opposite 0 -> facet 14 -> triangle 1; opposite 1 -> facet 04 -> triangle 3;
    // opposite 4 -> facet 01 -> boundary
    EXPECT_EQ(std::vector<int>(cx.neighbors.begin(), cx.neighbors.begin() + 3), (std::vector<int>{1, 3, -1}));
    EXPECT_EQ(std::vector<int>(cx.neighbors.begin() + 3, cx.neighbors.begin() + 6), (std::vector<int>{2, 0, -1}));
    EXPECT_EQ(cx.nonmanifold_facets, 0);
  }
  {  // a tetrahedron split at its centroid 4 into four tets
    hot::Mesh m;
    m.dim = m.ambient_dim = 3;
    m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.25, 0.25, 0.25};
    m.simplices = {4, 1, 2, 3, 0, 4, 2, 3, 0, 1, 4, 3, 0, 1, 2, 4};
    hot_test::orient(m);
    const hot::Complex cx = hot::build_complex(m);
    EXPECT_EQ(cx.count(1), 10 + kSabotageCount);
    EXPECT_EQ(cx.count(2), 10);
    EXPECT_EQ(std::vector<char>(cx.boundary[0].begin(), cx.boundary[0].end()), (std::vector<char>{1, 1, 1, 1, 0}));
    int boundary_edges = 0, boundary_faces = 0;
    for (char b : cx.boundary[1]) boundary_edges += b;
    for (char b : cx.boundary[2]) boundary_faces += b;
    EXPECT_EQ(boundary_edges, 6);
    EXPECT_EQ(boundary_faces, 4);
    const auto fidx = cell_index(cx, 2);
    EXPECT_EQ(int(cx.boundary[2][size_t(fidx.at({1, 2, 3}))]), 1);
    EXPECT_EQ(int(cx.boundary[2][size_t(fidx.at({1, 2, 4}))]), 0);
    // each tet has exactly one boundary facet: the one opposite the centroid
    for (int t = 0; t < 4; ++t)
      for (int a = 0; a < 4; ++a)
        EXPECT_EQ(cx.neighbors[size_t(4 * t + a)] < 0, m.simplex(t)[a] == 4) << "tet " << t << " slot " << a;
  }
  {  // three triangles sharing edge 0-1: non-manifold
    hot::Mesh m;
    m.dim = 2;
    m.ambient_dim = 3;
    m.positions = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1};
    m.simplices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    EXPECT_EQ(hot::build_complex(m).nonmanifold_facets, 1 + kSabotageCount);
  }
}

// ---------------------------------------------------------------------------------------------------
// 6. Dual volumes: (d-1)-faces as sums of signed circumcentre distances, every k against the independent
//    chain construction, and 2D interior vertices against clipped power cells.

TEST(DualVolume, FacetDualsAreSignedCircumcentreDistanceSums) {
  for (const auto& [name, mesh, regular] : test_meshes()) {
    const int d = mesh.dim, s = d + 1;
    const hot::Complex cx = hot::build_complex(mesh);
    const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
    const auto idx = cell_index(cx, d - 1);
    std::vector<double> expected(size_t(cx.count(d - 1)), 0.0);
    for (int t = 0; t < mesh.num_simplices(); ++t) {
      std::vector<Vec> P;
      std::vector<double> W;
      for (int a = 0; a < s; ++a) {
        P.push_back(hot_test::vertex(mesh, mesh.simplex(t)[a]));
        W.push_back(hot_test::weight_of(mesh, mesh.simplex(t)[a]));
      }
      const Vec cT = hot_test::circumcenter(P, W);
      for (int a = 0; a < s; ++a) {
        std::vector<Vec> fp;
        std::vector<double> fw;
        std::vector<int> key;
        for (int b = 0; b < s; ++b)
          if (b != a) {
            fp.push_back(P[size_t(b)]);
            fw.push_back(W[size_t(b)]);
            key.push_back(mesh.simplex(t)[b]);
          }
        std::sort(key.begin(), key.end());
        const Vec cf = hot_test::circumcenter(fp, fw);
        expected[size_t(idx.at(key))] += hot_test::signed_offset(fp, P[size_t(a)], cf, cT);
      }
    }
    int interior = 0, negative = 0;
    for (int f = 0; f < cx.count(d - 1); ++f) {
      EXPECT_NEAR(g.dual_volume[size_t(d - 1)][size_t(f)], kSabotage * expected[size_t(f)],
                  1e-10 * (1 + std::abs(expected[size_t(f)])))
          << name << " facet " << f;
      if (!cx.boundary[size_t(d - 1)][size_t(f)]) {
        ++interior;
        negative += expected[size_t(f)] < 0;
      }
    }
    EXPECT_GT(interior, 0);
    // a regular triangulation has no negative interior dual edge (local regularity); the jittered grids with
    // random weights are far from regular and do
    if (regular) {
      EXPECT_EQ(negative, 0) << name;
    } else {
      EXPECT_GT(negative, 0) << name;
    }
  }
}

TEST(DualVolume, EveryDualVolumeMatchesTheIndependentChainConstruction) {
  for (const auto& [name, mesh, regular] : test_meshes()) {
    const hot_test::OwnStars own = hot_test::own_stars(mesh);
    EXPECT_LT(own.max_orthogonality_defect, 1e-10) << name;
    const hot::Complex cx = hot::build_complex(mesh);
    const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
    for (int k = 0; k <= mesh.dim; ++k) {
      const auto idx = cell_index(cx, k);
      for (int i = 0; i < own.faces.count(k); ++i) {
        const int id = k == 0 ? own.faces.cells[0][size_t(i)][0] : idx.at(own.faces.cells[size_t(k)][size_t(i)]);
        EXPECT_NEAR(g.dual_volume[size_t(k)][size_t(id)], kSabotage * own.dual[size_t(k)][size_t(i)],
                    1e-10 * (1 + std::abs(own.dual[size_t(k)][size_t(i)])))
            << name << " k " << k << " id " << id;
        EXPECT_NEAR(std::abs(g.primal_volume[size_t(k)][size_t(id)]), own.primal[size_t(k)][size_t(i)],
                    1e-12 * (1 + own.primal[size_t(k)][size_t(i)]));
      }
    }
  }
}

// Convex polygon clipped to {y : a . y <= b}.
std::vector<Eigen::Vector2d> clip(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& a, double b) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d &p = poly[i], &q = poly[(i + 1) % poly.size()];
    const double fp = a.dot(p) - b, fq = a.dot(q) - b;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) out.push_back(p + (fp / (fp - fq)) * (q - p));
  }
  return out;
}

double polygon_area(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto &p = poly[i], &q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return a / 2;
}

TEST(DualVolume, InteriorVertexDualAreaIsItsPowerCellArea) {
  for (unsigned seed : {51u, 52u}) {
    const auto r = hot_test::random_regular(2, 150, seed, 2.0);
    ASSERT_EQ(r.ambiguous, 0);
    const hot::Mesh& mesh = r.mesh;
    ASSERT_EQ(hot_test::regularity_problem(mesh), "");
    const hot_test::OwnStars own = hot_test::own_stars(mesh);
    EXPECT_GT(own.outcentred, 0);
    const hot::Complex cx = hot::build_complex(mesh);
    const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
    const int n = mesh.num_vertices();
    int checked = 0, outside = 0;
    for (int i = 0; i < n; ++i) {
      if (!own.faces.referenced[size_t(i)] || own.faces.boundary_vertex[size_t(i)]) continue;
      const Eigen::Vector2d xi(mesh.point(i)[0], mesh.point(i)[1]);
      const double wi = mesh.weights[size_t(i)];
      std::vector<Eigen::Vector2d> cell{{-20, -20}, {21, -20}, {21, 21}, {-20, 21}};
      for (int j = 0; j < n && !cell.empty(); ++j) {  // hidden points included: they never cut a live cell
        if (j == i) continue;
        const Eigen::Vector2d xj(mesh.point(j)[0], mesh.point(j)[1]);
        const double wj = mesh.weights[size_t(j)];
        // |y - xi|^2 - wi <= |y - xj|^2 - wj  <=>  2 (xj - xi) . y <= |xj|^2 - |xi|^2 - wj + wi
        cell = clip(cell, 2 * (xj - xi), xj.squaredNorm() - xi.squaredNorm() - wj + wi);
      }
      for (const auto& p : cell) ASSERT_LT(p.cwiseAbs().maxCoeff(), 19.0) << "interior cell must be bounded";
      const double area = polygon_area(cell);
      EXPECT_NEAR(g.dual_volume[0][size_t(i)], kSabotage * area, 1e-10 * (1 + area)) << "vertex " << i;
      // is x_i outside its own power cell, or the cell outside the star? (the signed pieces matter then)
      bool inside = true;
      for (size_t a = 0; a < cell.size(); ++a) {
        const Eigen::Vector2d e = cell[(a + 1) % cell.size()] - cell[a], r2 = xi - cell[a];
        if (e.x() * r2.y() - e.y() * r2.x() < 0) inside = false;
      }
      outside += !inside;
      ++checked;
    }
    EXPECT_GT(checked, 80);
    EXPECT_GT(outside, 0) << "want some vertices outside their own power cells (seed " << seed << ")";
  }
}

}  // namespace
