// The floating-point regularity certificate (include/hot/core/regularity.hpp), checked against CGAL's exact
// construction: CGAL's triangulations are certified, and whenever it certifies moved points, CGAL's rebuild is
// the same triangulation. (Its failure reports and the ties of a grid, on meshes made without CGAL:
// tests/core/regularity_test.cpp.)
#include <gtest/gtest.h>

#include "simplex_set.hpp"
#include "test_meshes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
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

// Bistellar flips (regular_triangulation_by_flips) from the triangulation before a change: whenever they finish,
// the result is CGAL's rebuild, array for array (the same simplices in the same order, the same neighbours), and
// they do finish for the changes an optimiser makes -- weights, small moves of well-spaced points, points sliding
// on a sphere (the hull's edges flip).
struct FlipTally {
  int finished = 0, refused = 0, with_flips = 0;
};
void expect_flips_give_cgals_rebuild(int dim, const std::vector<double>& x, const std::vector<double>& w,
                                     const std::vector<double>& y, const std::vector<double>& v, FlipTally& tally) {
  const hot::RegularTriangulation before = hot::regular_triangulation(dim, x, w, false);
  hot::FlipResult result;
  const std::optional<hot::RegularTriangulation> flipped =
      hot::regular_triangulation_by_flips(dim, y, v, before.mesh.simplices, before.neighbors, 1 << 20, &result);
  if (!flipped) {
    ++tally.refused;
    return;
  }
  ++tally.finished;
  tally.with_flips += result.flips > 0;
  const hot::RegularTriangulation exact = hot::regular_triangulation(dim, y, v, false);
  EXPECT_TRUE(exact.hidden.empty());
  EXPECT_EQ(flipped->mesh.simplices, exact.mesh.simplices) << result.flips << " flips";
  EXPECT_EQ(flipped->neighbors, exact.neighbors) << result.flips << " flips";
}

// n points on a jittered grid of the unit square / cube (well-spaced, as an optimiser's are), spacing 1 / k
Points jittered_grid(int dim, int k, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Points p;
  const int n = dim == 2 ? k * k : k * k * k;
  for (int i = 0; i < n; ++i) {
    int idx = i;
    for (int c = 0; c < dim; ++c, idx /= k) p.x.push_back((idx % k + 0.5 + u(rng)) / k);
    p.w.push_back(0.0);
  }
  return p;
}

TEST_P(Regularity, FlipsAfterWeightChangesGiveExactlyCgalsRebuild) {
  const int dim = GetParam();
  FlipTally tally;
  const int k = dim == 2 ? 20 : 8;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Points p = jittered_grid(dim, k, seed);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, 1);
    const double h2 = 1.0 / (k * k);
    for (double amplitude : {0.02, 0.05, 0.1}) {
      std::vector<double> v = p.w;
      for (double& wi : v) wi += amplitude * h2 * g(rng);
      expect_flips_give_cgals_rebuild(dim, p.x, p.w, p.x, v, tally);
    }
  }
  EXPECT_GE(tally.finished, 8) << tally.refused << " refused";  // (9 of 9 in 2D and 3D when written)
  EXPECT_GE(tally.with_flips, 8);
}

TEST_P(Regularity, FlipsAfterSmallMovesGiveExactlyCgalsRebuild) {
  const int dim = GetParam();
  FlipTally tally;
  const int k = dim == 2 ? 20 : 8;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Points p = jittered_grid(dim, k, seed);
    std::mt19937_64 rng(seed + 10);
    std::normal_distribution<double> g(0, 1);
    for (double amplitude : {1e-4, 1e-3, 1e-2}) {
      std::vector<double> y = p.x;
      for (double& c : y) c += amplitude / k * g(rng);
      expect_flips_give_cgals_rebuild(dim, p.x, p.w, y, p.w, tally);
    }
  }
  EXPECT_GE(tally.finished, 4) << tally.refused << " refused";  // (2D 9 of 9, 3D 5: inverted slivers refused)
  EXPECT_GE(tally.with_flips, 3);
}

TEST_P(Regularity, FlipsFollowAHullThatChangesAsPointsSlideOnASphere) {
  const int dim = GetParam();
  // evenly spread points on the unit sphere (circle): a Fibonacci sphere; inside, a jittered grid within 0.7
  std::vector<double> x, w;
  const int m = dim == 2 ? 60 : 300;
  for (int i = 0; i < m; ++i) {
    if (dim == 2) {
      x.insert(x.end(), {std::cos(2 * M_PI * (i + 0.3) / m), std::sin(2 * M_PI * (i + 0.3) / m)});
    } else {
      const double z = 1 - (2 * i + 1.0) / m, r = std::sqrt(1 - z * z), phi = i * M_PI * (3 - std::sqrt(5.0));
      x.insert(x.end(), {r * std::cos(phi), r * std::sin(phi), z});
    }
    w.push_back(0.0);
  }
  const Points inner = jittered_grid(dim, dim == 2 ? 8 : 5, 4);
  for (size_t i = 0; i < inner.w.size(); ++i) {
    for (int c = 0; c < dim; ++c) x.push_back(1.4 * (inner.x[i * size_t(dim) + size_t(c)] - 0.5));
    w.push_back(0.0);
  }
  FlipTally tally;
  const double h = dim == 2 ? 2 * M_PI / m : std::sqrt(4 * M_PI / m);
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, 0.05 * h);
    std::vector<double> y = x;
    for (int i = 0; i < m; ++i) {  // along the sphere, then back onto it
      double r2 = 0;
      for (int c = 0; c < dim; ++c) r2 += (y[size_t(i * dim + c)] += g(rng)) * y[size_t(i * dim + c)];
      for (int c = 0; c < dim; ++c) y[size_t(i * dim + c)] /= std::sqrt(r2);
    }
    expect_flips_give_cgals_rebuild(dim, x, w, y, w, tally);
  }
  EXPECT_GE(tally.finished, 3) << tally.refused << " refused";  // (2D 6 of 6, 3D 3)
  EXPECT_GE(tally.with_flips, 3);
}

// Points on the faces of the unit square / cube exactly (coplanar hull facets, collinear hull points, as on an
// axis-aligned part) sliding within their faces and onto its edges: whatever finishes is CGAL's rebuild. (In 3D
// the flips refuse coplanar hull facets, whose triangulation CGAL's symbolic perturbation decides; a version
// that took them as flat left a vertex on a hull edge of the anchor, once in 150 rebuilds.)
TEST_P(Regularity, FlipsOnCoplanarHullFacesFinishOnlyOnCgalsRebuild) {
  const int dim = GetParam();
  const int k = dim == 2 ? 16 : 7;
  FlipTally tally;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    Points p = jittered_grid(dim, k, seed);
    for (double& c : p.x) c = std::clamp((c - 0.5 / k) * k / (k - 1.0), 0.0, 1.0);  // the outer layer onto the faces
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, (0.01 + 0.01 * (seed % 6)) / k);
    std::vector<double> y = p.x;
    for (double& c : y)
      if (c > 0 && c < 1) c = std::clamp(c + g(rng), 0.0, 1.0);  // within the faces, and some onto the edges
    expect_flips_give_cgals_rebuild(dim, p.x, p.w, y, p.w, tally);
  }
  EXPECT_EQ(tally.finished + tally.refused, 24);
}

TEST_P(Regularity, FlipsRefuseWhatOnlyARebuildCanDo) {
  const int dim = GetParam();
  const Points p = random_points(dim, 200, 3, 0.0);
  const hot::RegularTriangulation rt = hot::regular_triangulation(dim, p.x, p.w, false);
  hot::FlipResult result;
  const auto flips = [&](const Points& q, int max_flips) {
    return hot::regular_triangulation_by_flips(dim, q.x, q.w, rt.mesh.simplices, rt.neighbors, max_flips, &result);
  };
  // a neighbour's weight grows until a vertex is hidden: a rebuild drops it, flips cannot
  Points q = p;
  q.w[size_t(rt.mesh.simplices[1])] = 4.0;
  ASSERT_FALSE(hot::regular_triangulation(dim, q.x, q.w, false).hidden.empty());
  EXPECT_FALSE(flips(q, 1 << 20));
  // a vertex moved across the cloud: simplices inside invert
  q = p;
  const int v = rt.mesh.simplices[0];
  for (int c = 0; c < dim; ++c) q.x[size_t(v * dim + c)] = 1.0 - q.x[size_t(v * dim + c)];
  EXPECT_FALSE(flips(q, 1 << 20));
  EXPECT_EQ(result.stop, hot::FlipResult::Stop::inverted);
  // weights that need flips, and none allowed (on well-spaced points, where no vertex gets hidden)
  const Points grid = jittered_grid(dim, dim == 2 ? 14 : 6, 1);
  const hot::RegularTriangulation grid_rt = hot::regular_triangulation(dim, grid.x, grid.w, false);
  q = grid;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0, 0.1 / (dim == 2 ? 14 * 14 : 36));
  for (double& wi : q.w) wi += g(rng);
  const auto grid_flips = [&](int max_flips) {
    return hot::regular_triangulation_by_flips(dim, q.x, q.w, grid_rt.mesh.simplices, grid_rt.neighbors, max_flips,
                                               &result);
  };
  EXPECT_FALSE(grid_flips(0));
  EXPECT_EQ(result.stop, hot::FlipResult::Stop::too_many);
  EXPECT_TRUE(grid_flips(1 << 20));
  EXPECT_GT(result.flips, 0);
}

INSTANTIATE_TEST_SUITE_P(Dims, Regularity, ::testing::Values(2, 3));

}  // namespace
