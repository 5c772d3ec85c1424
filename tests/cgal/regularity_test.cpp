// The floating-point regularity certificate (include/hot/core/regularity.hpp), checked against CGAL's exact
// construction: CGAL's triangulations are certified, and whenever it certifies moved points, CGAL's rebuild is
// the same triangulation. (Its failure reports and the ties of a grid, on meshes made without CGAL:
// tests/core/regularity_test.cpp.)
#include <gtest/gtest.h>

#include "simplex_set.hpp"
#include "test_meshes.hpp"

#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <vector>

#include "hot/core/regularity.hpp"
#include "hot/cgal/triangulation.hpp"

namespace {

using hot::test::simplex_set;

using hot_test::Points;
using hot_test::random_points;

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

INSTANTIATE_TEST_SUITE_P(Dims, Regularity, ::testing::Values(2, 3));

}  // namespace
