// The independent references of the core tests (tests/test_meshes.hpp, used by tests/core/) checked against
// CGAL: its gift-wrapped regular triangulations are CGAL's, and hot's weighted circumcentres are CGAL's
// construction on the random simplices of tests/core/geometry_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hot/cgal/triangulation.hpp"
#include "hot/core/geometry.hpp"
#include "test_meshes.hpp"

namespace {

using hot_test::Simplex;
using hot_test::Vec;

// Set to a value other than 0 to check that the tests below can fail.
constexpr int kSabotageCount = 0;
constexpr double kSabotage = 1.0;

// hot::regular_triangulation (CGAL) in the input numbering (no spatial sort), as a hot_test::RegularResult.
hot_test::RegularResult cgal_regular(int dim, const std::vector<double>& positions,
                                     const std::vector<double>& weights) {
  hot_test::RegularResult res;
  hot::RegularTriangulation rt = hot::regular_triangulation(dim, positions, weights, /*spatial_sort=*/false);
  res.mesh = std::move(rt.mesh);
  if (res.mesh.weights.empty()) res.mesh.weights.assign(positions.size() / size_t(dim), 0.0);
  res.hidden = rt.hidden;
  return res;
}

// The regular triangulations of tests/core come from gift wrapping on the lifted points
// (hot_test::gift_wrap_regular); hot::regular_triangulation (CGAL, exact predicates) gives the same simplices and
// hidden points, and both pass the global regularity check.
TEST(Generators, GiftWrappingAndCgalRegularTriangulationsAgree) {
  struct Input {
    int dim, n;
    unsigned seed;
    bool framed;
  };
  for (const auto& [dim, n, seed, framed] :
       std::vector<Input>{{2, 150, 61, false}, {3, 90, 62, false}, {2, 150, 63, true}, {3, 120, 64, true}}) {
    std::mt19937_64 rng(seed);
    std::vector<double> pos, w;
    const double h = std::pow(double(n), -1.0 / dim);
    if (framed) {
      hot_test::framed_points(rng, dim, int(std::lround(1 / h)), 0.2, n, 0.35 * h, 0.0, 1.5 * h * h, pos, w);
    } else {
      hot_test::random_points(rng, dim, n, 0, 1, 0, 1.5 * h * h, pos, w);
    }
    const auto a = hot_test::gift_wrap_regular(dim, pos, w), b = cgal_regular(dim, pos, w);
    EXPECT_EQ(a.ambiguous, 0);
    EXPECT_EQ(hot_test::regularity_problem(a.mesh), "");
    EXPECT_EQ(hot_test::regularity_problem(b.mesh), "");
    auto simplex_set = [&](const hot::Mesh& m) {
      std::set<std::vector<int>> out;
      for (int t = 0; t < m.num_simplices(); ++t) {
        std::vector<int> v(m.simplex(t), m.simplex(t) + dim + 1);
        std::sort(v.begin(), v.end());
        out.insert(v);
      }
      return out;
    };
    auto sa = simplex_set(a.mesh);
    if (kSabotageCount) sa.erase(sa.begin());
    EXPECT_EQ(sa, simplex_set(b.mesh)) << "dim " << dim << " seed " << seed;
    EXPECT_EQ(a.hidden, b.hidden) << "dim " << dim << " seed " << seed;
    std::printf("  dim %d framed %d: %d points, %d simplices, %zu hidden\n", dim, int(framed), int(pos.size()) / dim,
                b.mesh.num_simplices(), b.hidden.size());
  }
}

// hot's weighted circumcentre against CGAL's construction (dim = amb; a triangle in R^3 is a 2-simplex of the
// 3D kernel), on the random simplices (seeds, weights) of WeightedCircumcenter in tests/core/geometry_test.cpp.
struct CenterCase {
  int amb, k;
};

class CircumcenterAgainstCgal : public ::testing::TestWithParam<CenterCase> {};

TEST_P(CircumcenterAgainstCgal, HotsWeightedCircumcentreIsCgals) {
  const auto [amb, k] = GetParam();
  std::mt19937_64 rng(100 + 10 * amb + k);
  for (int trial = 0; trial < 200; ++trial) {
    const Simplex s = hot_test::random_simplex(rng, amb, k, trial % 3 == 0 ? 0.0 : 0.8);
    Vec c(amb);
    ASSERT_TRUE(hot::weighted_circumcenter(s.amb, s.k, s.flat.data(), s.w.data(), c.data()));
    const double scale = 1 + (c - s.pts()[0]).squaredNorm();
    Vec cg(amb);
    hot::cgal_weighted_circumcenter(amb, k, s.flat.data(), s.w.data(), cg.data());
    EXPECT_LT((cg - kSabotage * c).norm(), 1e-9 * std::sqrt(scale)) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(AllCases, CircumcenterAgainstCgal,
                         ::testing::Values(CenterCase{2, 1}, CenterCase{2, 2}, CenterCase{3, 1}, CenterCase{3, 2},
                                           CenterCase{3, 3}),
                         [](const auto& info) {
                           return "R" + std::to_string(info.param.amb) + "_k" + std::to_string(info.param.k);
                         });

}  // namespace
