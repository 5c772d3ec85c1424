// The floating-point regularity certificate (include/hot/regularity.hpp), checked against CGAL's exact
// construction: whenever it certifies moved points, CGAL's rebuild is the same triangulation.
#include <gtest/gtest.h>

#include "simplex_set.hpp"

#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <vector>

#include "hot/core/regularity.hpp"
#include "hot/cgal/triangulation.hpp"

namespace {

using hot::test::simplex_set;

struct Points {
  std::vector<double> x, w;
};

Points random_points(int dim, int n, unsigned seed, double weight_scale) {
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

hot::RegularityCheck check(int dim, const std::vector<double>& x, const std::vector<double>& w,
                           const hot::RegularTriangulation& rt) {
  return hot::check_regular_triangulation(dim, x, w, rt.mesh.simplices, rt.neighbors);
}

class Regularity : public ::testing::TestWithParam<int> {};

TEST_P(Regularity, CgalTriangulationsOfRandomWeightedPointsAreCertified) {
  const int dim = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Points p = random_points(dim, 400, seed, 0.02);
    const hot::RegularTriangulation rt = hot::regular_triangulation(dim, p.x, p.w, false);
    ASSERT_TRUE(rt.hidden.empty());
    const hot::RegularityCheck c = check(dim, p.x, p.w, rt);
    EXPECT_TRUE(c.regular) << "seed " << seed << ": inverted " << c.inverted << ", non-convex " << c.non_convex
                           << ", non-regular " << c.non_regular;
  }
}

TEST_P(Regularity, CertifiedMovesGiveExactlyCgalsRebuildAndLargeMovesAreCaught) {
  const int dim = GetParam();
  const Points p = random_points(dim, 300, 7, 0.02);
  const hot::RegularTriangulation rt = hot::regular_triangulation(dim, p.x, p.w, false);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, 1);
  const double h = std::pow(1.0 / 300, 1.0 / dim);
  int certified = 0, refused = 0;
  for (double amplitude : {1e-7, 1e-5, 1e-3, 1e-2, 5e-2, 2e-1}) {
    for (int trial = 0; trial < 4; ++trial) {
      Points q = p;
      for (double& v : q.x) v += amplitude * h * g(rng);
      for (double& v : q.w) v += amplitude * h * h * g(rng);
      const hot::RegularityCheck c = check(dim, q.x, q.w, rt);
      const hot::RegularTriangulation exact = hot::regular_triangulation(dim, q.x, q.w, false);
      if (c.regular) {
        ++certified;
        // Sound: a certificate means CGAL's exact rebuild is the same triangulation.
        EXPECT_EQ(simplex_set(exact.mesh), simplex_set(rt.mesh)) << "amplitude " << amplitude;
      } else {
        ++refused;
      }
    }
  }
  EXPECT_GT(certified, 4);  // tiny moves keep the connectivity
  EXPECT_GT(refused, 4);    // large moves flip something, and it is seen
}

TEST_P(Regularity, EachFailureKindIsReported) {
  const int dim = GetParam();
  const Points p = random_points(dim, 200, 3, 0.0);
  const hot::RegularTriangulation rt = hot::regular_triangulation(dim, p.x, p.w, false);
  ASSERT_TRUE(check(dim, p.x, p.w, rt).regular);
  // An interior vertex with a huge negative weight would be hidden: the facets around it are not regular.
  {
    std::vector<double> w = p.w;
    int interior = -1;
    for (int i = 0; i < 200 && interior < 0; ++i) {
      bool inside = true;
      for (int c = 0; c < dim; ++c) inside = inside && p.x[size_t(i * dim + c)] > 0.3 && p.x[size_t(i * dim + c)] < 0.7;
      if (inside) interior = i;
    }
    ASSERT_GE(interior, 0);
    w[size_t(interior)] = -1.0;
    const hot::RegularityCheck c = check(dim, p.x, w, rt);
    EXPECT_FALSE(c.regular);
    EXPECT_GT(c.non_regular, 0);
  }
  // A vertex pushed far outside: its simplices invert or the hull is no longer convex.
  {
    std::vector<double> x = p.x;
    const int t = 0;
    const int v = rt.mesh.simplex(t)[0];
    for (int c = 0; c < dim; ++c) x[size_t(v * dim + c)] = 10.0;
    const hot::RegularityCheck c = check(dim, x, p.w, rt);
    EXPECT_FALSE(c.regular);
    EXPECT_GT(c.inverted + c.non_convex + c.non_regular, 0);
  }
  // A hull vertex pulled inwards makes a hull ridge non-convex.
  {
    std::vector<double> x = p.x;
    int hull_vertex = -1;
    for (int t = 0; t < rt.mesh.num_simplices() && hull_vertex < 0; ++t)
      for (int a = 0; a <= dim; ++a)
        if (rt.neighbors[size_t(t * (dim + 1) + a)] < 0) hull_vertex = rt.mesh.simplex(t)[(a + 1) % (dim + 1)];
    ASSERT_GE(hull_vertex, 0);
    for (int c = 0; c < dim; ++c) x[size_t(hull_vertex * dim + c)] = 0.5 + 0.9 * (x[size_t(hull_vertex * dim + c)] - 0.5);
    const hot::RegularityCheck c = check(dim, x, p.w, rt);
    EXPECT_FALSE(c.regular);
  }
}

TEST_P(Regularity, CosphericalGridIsNotCertified) {
  // A grid has co-spherical (co-circular) points: every choice of diagonal is a tie, which the strict
  // certificate refuses (the caller rebuilds with exact predicates).
  const int dim = GetParam();
  std::vector<double> x;
  const int k = 4;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      if (dim == 2) {
        x.push_back(i);
        x.push_back(j);
      } else {
        for (int l = 0; l < k; ++l) {
          x.push_back(i);
          x.push_back(j);
          x.push_back(l);
        }
      }
  const std::vector<double> w(x.size() / size_t(dim), 0.0);
  const hot::RegularTriangulation rt = hot::regular_triangulation(dim, x, w, false);
  EXPECT_FALSE(check(dim, x, w, rt).regular);
}

INSTANTIATE_TEST_SUITE_P(Dims, Regularity, ::testing::Values(2, 3));

}  // namespace
