// The floating-point regularity certificate (include/hot/core/regularity.hpp) on meshes made without CGAL:
// it certifies a regular triangulation (gift wrapping, tests/test_meshes.hpp), reports each kind of failure, and
// refuses the ties of a grid. (That a certificate means CGAL's exact rebuild is the same triangulation:
// tests/cgal/regularity_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hot/core/geometry.hpp"
#include "hot/core/regularity.hpp"
#include "test_meshes.hpp"

namespace {

using hot_test::Points;
using hot_test::random_points;

// A triangulation and the neighbours of its simplices (-1 on the hull), as hot::regular_triangulation returns
// them.
struct Triangulation {
  hot::Mesh mesh;
  std::vector<int> neighbors;
};

Triangulation with_neighbors(hot::Mesh mesh) {
  std::vector<int> neighbors = hot::build_complex(mesh).neighbors;
  return {std::move(mesh), std::move(neighbors)};
}

hot::RegularityCheck check(int dim, const std::vector<double>& x, const std::vector<double>& w,
                           const Triangulation& rt) {
  return hot::check_regular_triangulation(dim, x, w, rt.mesh.simplices, rt.neighbors);
}

class Regularity : public ::testing::TestWithParam<int> {};

TEST_P(Regularity, EachFailureKindIsReported) {
  const int dim = GetParam();
  const Points p = random_points(dim, 200, 3, 0.0);
  const Triangulation rt = with_neighbors(hot_test::regular(dim, p.x, p.w).mesh);  // gift wrapping (checked)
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
    for (int c = 0; c < dim; ++c)
      x[size_t(hull_vertex * dim + c)] = 0.5 + 0.9 * (x[size_t(hull_vertex * dim + c)] - 0.5);
    const hot::RegularityCheck c = check(dim, x, p.w, rt);
    EXPECT_FALSE(c.regular);
  }
}

TEST_P(Regularity, CosphericalGridIsNotCertified) {
  // A grid has co-spherical (co-circular) points: every choice of diagonal is a tie, which the strict
  // certificate refuses (the caller rebuilds with exact predicates). Its Delaunay triangulations: the squares
  // cut along random diagonals, the cubes into their 6 Kuhn tetrahedra (no jitter, zero weights).
  const int dim = GetParam();
  const int k = 4;  // points per side
  const hot::Mesh grid = dim == 2 ? hot_test::perturbed_grid_2d(k - 1, k - 1, 0.0, 0.0, 5)
                                  : hot_test::perturbed_grid_3d(k - 1, 0.0, 0.0, 5);
  const std::vector<double>& x = grid.positions;
  const std::vector<double> w(x.size() / size_t(dim), 0.0);
  const Triangulation rt = with_neighbors(grid);
  const hot::RegularityCheck c = check(dim, x, w, rt);
  EXPECT_FALSE(c.regular);
  EXPECT_EQ(c.inverted, 0);
  EXPECT_GT(c.non_regular, 0) << "the ties at the interior facets are refused";
}

INSTANTIATE_TEST_SUITE_P(Dims, Regularity, ::testing::Values(2, 3));

}  // namespace
