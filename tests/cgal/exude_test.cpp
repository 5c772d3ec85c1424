// Sliver exudation by weights (exude_slivers, include/hot/cgal/triangulation.hpp), checked on a triangulation
// rebuilt here from the weights it returns, with the library's own dihedral angles and weighted circumcentres
// (not the exuder's code).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "hot/cgal/triangulation.hpp"
#include "hot/core/dihedral.hpp"
#include "hot/core/geometry.hpp"

namespace {

// The inner box [0.15, 0.85]^3 is "the domain": the hull's flat cells are outside it.
int box_label(const double* c) {
  for (int k = 0; k < 3; ++k)
    if (c[k] < 0.15 || c[k] > 0.85) return 0;
  return 1;
}

// The label of the tetrahedron of four vertices (indices into x): its centroid's.
std::function<int(const int*)> label_of(const std::vector<double>& x) {
  return [&x](const int* v) {
    double c[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) c[k] += x[3 * size_t(v[a]) + size_t(k)] / 4;
    return box_label(c);
  };
}

// n points uniformly at random in the unit cube.
std::vector<double> random_points(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(3 * size_t(n));
  for (double& v : x) v = u(rng);
  return x;
}

struct Census {
  double min_dihedral = 180;  // degrees, over the cells in the domain
  int outcentred = 0, below = 0, cells = 0, hidden = 0;
  std::set<std::array<int, 3>> interface;  // facets between a cell in the domain and one outside (or the hull)
};

Census census(const std::vector<double>& x, const std::vector<double>& w, double below_degrees) {
  const hot::RegularTriangulation rt = hot::regular_triangulation(3, x, w, /*spatial_sort=*/false);
  Census c;
  c.hidden = int(rt.hidden.size());
  const int m = rt.mesh.num_simplices();
  std::vector<int> label(static_cast<size_t>(m));
  for (int t = 0; t < m; ++t) {
    double pts[12], centroid[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) {
        pts[3 * a + k] = rt.mesh.point(rt.mesh.simplex(t)[a])[k];
        centroid[k] += pts[3 * a + k] / 4;
      }
    label[size_t(t)] = box_label(centroid);
    if (!label[size_t(t)]) continue;
    ++c.cells;
    const std::array<double, 6> angles = hot::tet_dihedral_angles(pts);
    const double smallest = *std::min_element(angles.begin(), angles.end()) * 180 / std::numbers::pi;
    c.min_dihedral = std::min(c.min_dihedral, smallest);
    c.below += smallest < below_degrees;
    double weights[4], bary[4];
    for (int a = 0; a < 4; ++a) weights[a] = rt.mesh.weights[size_t(rt.mesh.simplex(t)[a])];
    EXPECT_TRUE(hot::weighted_circumcenter_barycentric(3, 3, pts, weights, bary));
    c.outcentred += *std::min_element(bary, bary + 4) < -1e-12;
  }
  for (int t = 0; t < m; ++t) {
    if (!label[size_t(t)]) continue;
    for (int a = 0; a < 4; ++a) {
      const int nb = rt.neighbors[size_t(4 * t + a)];
      if (nb >= 0 && label[size_t(nb)]) continue;
      std::array<int, 3> f{};
      int k = 0;
      for (int b = 0; b < 4; ++b)
        if (b != a) f[size_t(k++)] = rt.original_index[size_t(rt.mesh.simplex(t)[b])];
      std::sort(f.begin(), f.end());
      c.interface.insert(f);
    }
  }
  return c;
}

TEST(ExudeSlivers, RaisesTheSmallestAngleWithoutMoreOutcentredOrAnotherBoundary) {
  // random points: a Delaunay triangulation full of slivers
  const int n = 400;
  std::vector<double> x = random_points(n, 7);
  const std::vector<double> w(n, 0.0);
  const Census before = census(x, w, 10);
  ASSERT_GT(before.below, 20);
  ASSERT_LT(before.min_dihedral, 2.0);

  std::vector<double> exuded = w;
  const std::vector<char> movable(n, 1);
  const hot::ExudeResult r = hot::exude_slivers(x, exuded, {movable, {}, {}, {}, {}, label_of(x), {}}, 10);
  const Census after = census(x, exuded, 10);

  EXPECT_GT(r.pumped, 0);
  EXPECT_EQ(r.slivers_before, before.below);
  EXPECT_EQ(r.slivers_after, after.below);
  EXPECT_NEAR(r.min_dihedral_before, before.min_dihedral, 1e-9);
  EXPECT_NEAR(r.min_dihedral_after, after.min_dihedral, 1e-9);
  EXPECT_GT(after.min_dihedral, 2 * before.min_dihedral);  // a real gain, not round-off
  EXPECT_LT(after.below, before.below);
  EXPECT_LE(after.outcentred, before.outcentred);
  EXPECT_EQ(after.hidden, 0);
  EXPECT_EQ(after.interface, before.interface);  // the domain's boundary facets are the same facets
  int changed = 0;
  for (int i = 0; i < n; ++i) changed += exuded[size_t(i)] != w[size_t(i)];
  EXPECT_EQ(changed, r.pumped);
}

TEST(ExudeSlivers, LeavesFixedVerticesAndAMeshWithoutSliversAlone) {
  const int n = 300;
  std::vector<double> x = random_points(n, 3);
  const std::vector<double> w(n, 0.0);
  std::vector<double> exuded = w;
  const std::vector<char> frozen(n, 0);
  const hot::ExudeResult r = hot::exude_slivers(x, exuded, {frozen, {}, {}, {}, {}, label_of(x), {}}, 10);
  EXPECT_EQ(r.pumped, 0);
  EXPECT_EQ(exuded, w);
  // a bound below every angle: nothing to do
  const Census c = census(x, w, 0);
  const std::vector<char> all(n, 1);
  const hot::ExudeResult none =
      hot::exude_slivers(x, exuded, {all, {}, {}, {}, {}, label_of(x), {}}, c.min_dihedral * 0.999);
  EXPECT_EQ(none.slivers_before, 0);
  EXPECT_EQ(none.pumped, 0);
  EXPECT_EQ(exuded, w);
}

}  // namespace

// The domain's cells (regular triangulation of x, w) with an edge longer than `length`.
int cells_with_an_edge_over(const std::vector<double>& x, const std::vector<double>& w, double length) {
  const hot::RegularTriangulation rt = hot::regular_triangulation(3, x, w, /*spatial_sort=*/false);
  int count = 0;
  for (int t = 0; t < rt.mesh.num_simplices(); ++t) {
    const int* v = rt.mesh.simplex(t);
    double centroid[3] = {0, 0, 0}, longest2 = 0;
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) centroid[k] += rt.mesh.point(v[a])[k] / 4;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        longest2 = std::max(longest2, hot::squared_distance(rt.mesh.point(v[a]), rt.mesh.point(v[b]), 3));
    count += box_label(centroid) && longest2 > length * length;
  }
  return count;
}

// With too_long, no change makes more of the domain's cells with a too long edge; without it, the same
// exudation does (so the bound is what holds them back).
TEST(ExudeSlivers, MakesNoMoreCellsWithAnEdgeTooLong) {
  const int n = 400;
  std::vector<double> x = random_points(n, 7);
  const std::vector<double> w(n, 0.0);
  const std::vector<char> movable(n, 1);
  std::vector<double> free_weights = w;
  hot::exude_slivers(x, free_weights, {movable, {}, {}, {}, {}, label_of(x), {}}, 10);
  // an edge length over which the unbounded exudation makes more cells than there were
  double length = 0;
  int before = 0;
  for (double l = 0.1; l < 0.6 && length == 0; l += 0.02)
    if (cells_with_an_edge_over(x, free_weights, l) > (before = cells_with_an_edge_over(x, w, l))) length = l;
  ASSERT_GT(length, 0);
  std::vector<double> bounded_weights = w;
  const auto too_long = [length](const double* a, const double* b) {
    return hot::squared_distance(a, b, 3) > length * length;
  };
  const hot::ExudeResult r =
      hot::exude_slivers(x, bounded_weights, {movable, {}, {}, {}, {}, label_of(x), too_long}, 10);
  EXPECT_GT(r.pumped, 0);
  EXPECT_GT(cells_with_an_edge_over(x, free_weights, length), before);
  EXPECT_LE(cells_with_an_edge_over(x, bounded_weights, length), before);
}
