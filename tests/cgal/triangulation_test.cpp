// Tests of the regular-triangulation wrapper (include/hot/cgal/triangulation.hpp) and of the agreement of
// hot's closed-form weighted circumcentre with CGAL's construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/cgal/triangulation.hpp"

namespace {

using hot::RegularTriangulation;

struct PointSet {
  int dim = 2;
  std::vector<double> positions;
  std::vector<double> weights;
  int size() const { return int(weights.size()); }
};

// n points uniform in the unit square/cube, weights uniform in [0, max_weight].
PointSet random_points(int dim, int n, std::uint64_t seed, double max_weight) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointSet p;
  p.dim = dim;
  p.positions.resize(std::size_t(dim) * std::size_t(n));
  for (double& x : p.positions) x = u(rng);
  p.weights.resize(std::size_t(n));
  for (double& w : p.weights) w = max_weight * u(rng);
  return p;
}

RegularTriangulation triangulate(const PointSet& p, bool spatial_sort = true) {
  return hot::regular_triangulation(p.dim, p.positions, p.weights, spatial_sort);
}

// Orientation determinant of the points a, b, c(, d) (dim coordinates each): twice / six times the
// signed area / volume.
double orient(int dim, const double* a, const double* b, const double* c, const double* d = nullptr) {
  if (dim == 2) return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

double simplex_orient(const hot::Mesh& m, int s) {
  const int* v = m.simplex(s);
  return orient(m.dim, m.point(v[0]), m.point(v[1]), m.point(v[2]), m.dim == 3 ? m.point(v[3]) : nullptr);
}

double power(int dim, const double* x, const double* p, double w) {
  double d2 = 0;
  for (int c = 0; c < dim; ++c) d2 += (x[c] - p[c]) * (x[c] - p[c]);
  return d2 - w;
}

// The facet of simplex s opposite its local vertex a, as sorted vertex ids.
std::vector<int> facet(const hot::Mesh& m, int s, int a) {
  std::vector<int> f;
  for (int b = 0; b <= m.dim; ++b)
    if (b != a) f.push_back(m.simplex(s)[b]);
  std::sort(f.begin(), f.end());
  return f;
}

std::vector<int> unreferenced(const hot::Mesh& m) {
  std::vector<char> used(std::size_t(m.num_vertices()), 0);
  for (int v : m.simplices) used[std::size_t(v)] = 1;
  std::vector<int> out;
  for (int i = 0; i < m.num_vertices(); ++i)
    if (!used[std::size_t(i)]) out.push_back(i);
  return out;
}

// Number of distinct sub-simplices with `size` vertices (2: edges, 3: triangles).
std::size_t count_faces(const hot::Mesh& m, int size) {
  std::vector<std::uint64_t> keys;
  const std::uint64_t n = std::uint64_t(m.num_vertices());
  const int k = m.dim + 1;
  for (int s = 0; s < m.num_simplices(); ++s) {
    int v[4] = {0, 0, 0, 0};
    std::copy(m.simplex(s), m.simplex(s) + k, v);
    for (int a = 1; a < k; ++a)  // insertion sort of k <= 4 ids
      for (int b = a; b > 0 && v[b - 1] > v[b]; --b) std::swap(v[b - 1], v[b]);
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        if (size == 2) {
          keys.push_back(std::uint64_t(v[a]) * n + std::uint64_t(v[b]));
          continue;
        }
        for (int c = b + 1; c < k; ++c)
          keys.push_back((std::uint64_t(v[a]) * n + std::uint64_t(v[b])) * n + std::uint64_t(v[c]));
      }
  }
  std::sort(keys.begin(), keys.end());
  return std::size_t(std::unique(keys.begin(), keys.end()) - keys.begin());
}

// Euler characteristic of the triangulated region: V - E + F (- T).
long euler_characteristic(const RegularTriangulation& rt) {
  const hot::Mesh& m = rt.mesh;
  const long v = long(m.num_vertices()) - long(rt.hidden.size());
  const long e = long(count_faces(m, 2));
  if (m.dim == 2) return v - e + m.num_simplices();
  return v - e + long(count_faces(m, 3)) - m.num_simplices();
}

::testing::AssertionResult neighbors_consistent(const RegularTriangulation& rt) {
  const hot::Mesh& m = rt.mesh;
  const int k = m.dim + 1;
  if (rt.neighbors.size() != m.simplices.size())
    return ::testing::AssertionFailure() << "neighbors has " << rt.neighbors.size() << " entries, expected "
                                         << m.simplices.size();
  for (int s = 0; s < m.num_simplices(); ++s)
    for (int a = 0; a < k; ++a) {
      const int t = rt.neighbors[std::size_t(k) * std::size_t(s) + std::size_t(a)];
      if (t == -1) continue;
      if (t < 0 || t >= m.num_simplices() || t == s)
        return ::testing::AssertionFailure() << "simplex " << s << " slot " << a << ": bad neighbour " << t;
      int back = -1;
      for (int b = 0; b < k; ++b)
        if (rt.neighbors[std::size_t(k) * std::size_t(t) + std::size_t(b)] == s) back = b;
      if (back < 0)
        return ::testing::AssertionFailure() << "simplex " << t << " does not list " << s << " as neighbour";
      if (facet(m, s, a) != facet(m, t, back))
        return ::testing::AssertionFailure() << "simplices " << s << " and " << t << " do not share the facet";
      if (m.simplex(s)[a] == m.simplex(t)[back])
        return ::testing::AssertionFailure() << "simplices " << s << " and " << t << " have the same apex";
    }
  return ::testing::AssertionSuccess();
}

// Every facet is shared by exactly two simplices (both referring to each other) or lies on the boundary
// (neighbour -1) and belongs to one simplex only.
::testing::AssertionResult facets_match_neighbors(const RegularTriangulation& rt) {
  const hot::Mesh& m = rt.mesh;
  const int k = m.dim + 1;
  struct Entry {
    std::vector<int> f;
    int s, a;
  };
  std::vector<Entry> all;
  for (int s = 0; s < m.num_simplices(); ++s)
    for (int a = 0; a < k; ++a) all.push_back({facet(m, s, a), s, a});
  std::sort(all.begin(), all.end(), [](const Entry& x, const Entry& y) { return x.f < y.f; });
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].f == all[i].f) ++j;
    const auto nb = [&](const Entry& e) { return rt.neighbors[std::size_t(k) * std::size_t(e.s) + std::size_t(e.a)]; };
    if (j - i == 1) {
      if (nb(all[i]) != -1)
        return ::testing::AssertionFailure()
               << "facet of simplex " << all[i].s << " used once but neighbour " << nb(all[i]);
    } else if (j - i == 2) {
      if (nb(all[i]) != all[i + 1].s || nb(all[i + 1]) != all[i].s)
        return ::testing::AssertionFailure()
               << "shared facet of " << all[i].s << ", " << all[i + 1].s << " not recorded as neighbours";
    } else {
      return ::testing::AssertionFailure() << "facet shared by " << (j - i) << " simplices";
    }
    i = j;
  }
  return ::testing::AssertionSuccess();
}

// The boundary facets are convex: every input point lies on the inner side of each of them (so the
// simplices cover the convex hull of the input).
::testing::AssertionResult boundary_is_convex(const RegularTriangulation& rt) {
  const hot::Mesh& m = rt.mesh;
  const int k = m.dim + 1;
  for (int s = 0; s < m.num_simplices(); ++s)
    for (int a = 0; a < k; ++a) {
      if (rt.neighbors[std::size_t(k) * std::size_t(s) + std::size_t(a)] != -1) continue;
      // Replace vertex a by x: the orientation must stay >= 0 for every point x.
      std::array<const double*, 4> p{};
      for (int b = 0; b < k; ++b) p[std::size_t(b)] = m.point(m.simplex(s)[b]);
      for (int x = 0; x < m.num_vertices(); ++x) {
        p[std::size_t(a)] = m.point(x);
        const double o = orient(m.dim, p[0], p[1], p[2], p[3]);
        if (o < -1e-12)
          return ::testing::AssertionFailure() << "point " << x << " outside boundary facet " << a << " of simplex "
                                               << s << " (orientation " << o << ")";
      }
    }
  return ::testing::AssertionSuccess();
}

// Regularity (empty power sphere): the weighted circumcentre of every simplex has equal power to its
// vertices and no smaller power to any other point (hidden ones included: their lifts lie above the
// lower hull too). Brute force.
::testing::AssertionResult is_regular(const RegularTriangulation& rt, double tol) {
  const hot::Mesh& m = rt.mesh;
  const int d = m.dim, k = d + 1;
  for (int s = 0; s < m.num_simplices(); ++s) {
    const int* v = m.simplex(s);
    double pts[12], w[4], c[3];
    for (int a = 0; a < k; ++a) {
      std::copy(m.point(v[a]), m.point(v[a]) + d, pts + d * a);
      w[a] = m.weights[std::size_t(v[a])];
    }
    hot::cgal_weighted_circumcenter(d, d, pts, w, c);
    // Rounding errors scale with the squared distances involved (far-away centres of flat simplices).
    const double p0 = power(d, c, pts, w[0]);
    const double r0 = power(d, c, pts, 0.0);
    for (int a = 1; a < k; ++a)
      if (std::abs(power(d, c, pts + d * a, w[a]) - p0) > tol * (1 + r0 + power(d, c, pts + d * a, 0.0)))
        return ::testing::AssertionFailure() << "simplex " << s << ": unequal power to its vertices";
    for (int x = 0; x < m.num_vertices(); ++x) {
      if (std::find(v, v + k, x) != v + k) continue;
      const double px = power(d, c, m.point(x), m.weights[std::size_t(x)]);
      if (px < p0 - tol * (1 + r0 + power(d, c, m.point(x), 0.0)))
        return ::testing::AssertionFailure()
               << "vertex " << x << " (hidden: " << std::binary_search(rt.hidden.begin(), rt.hidden.end(), x)
               << ") is inside the power sphere of simplex " << s << ": " << px << " < " << p0;
    }
  }
  return ::testing::AssertionSuccess();
}

double mean_consecutive_distance(int dim, const std::vector<double>& positions) {
  const std::size_t n = positions.size() / std::size_t(dim);
  double sum = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    double d2 = 0;
    for (int c = 0; c < dim; ++c) {
      const double t =
          positions[std::size_t(dim) * (i + 1) + std::size_t(c)] - positions[std::size_t(dim) * i + std::size_t(c)];
      d2 += t * t;
    }
    sum += std::sqrt(d2);
  }
  return sum / double(n - 1);
}

class RegularTriangulationDim : public ::testing::TestWithParam<int> {};

// 200 weighted points: weights up to about the squared spacing so that some points are hidden.
PointSet small_weighted_set(int dim, std::uint64_t seed) {
  return random_points(dim, 200, seed, dim == 2 ? 0.004 : 0.02);
}

}  // namespace

// ---- structure ----------------------------------------------------------------------------------------

TEST_P(RegularTriangulationDim, MeshHoldsAllInputPointsInTheNewNumbering) {
  const int dim = GetParam();
  const PointSet p = small_weighted_set(dim, 11);
  const RegularTriangulation rt = triangulate(p);
  EXPECT_EQ(rt.mesh.dim, dim);
  EXPECT_EQ(rt.mesh.ambient_dim, dim);
  ASSERT_EQ(rt.mesh.num_vertices(), p.size());
  ASSERT_EQ(rt.mesh.weights.size(), p.weights.size());
  ASSERT_EQ(rt.original_index.size(), p.weights.size());
  for (int i = 0; i < p.size(); ++i) {
    const int o = rt.original_index[std::size_t(i)];
    for (int c = 0; c < dim; ++c)
      EXPECT_EQ(rt.mesh.point(i)[c], p.positions[std::size_t(dim) * std::size_t(o) + std::size_t(c)]);
    EXPECT_EQ(rt.mesh.weights[std::size_t(i)], p.weights[std::size_t(o)]);
  }
  EXPECT_GT(rt.mesh.num_simplices(), 0);
  EXPECT_EQ(hot::mesh_problem(rt.mesh), "");
}

TEST_P(RegularTriangulationDim, EverySimplexIsPositivelyOriented) {
  const int dim = GetParam();
  for (bool sorted : {true, false}) {
    const RegularTriangulation rt = triangulate(random_points(dim, 3000, 12, 1e-4), sorted);
    for (int s = 0; s < rt.mesh.num_simplices(); ++s) ASSERT_GT(simplex_orient(rt.mesh, s), 0.0) << "simplex " << s;
  }
}

TEST_P(RegularTriangulationDim, NeighborsAreMutualAndShareTheOppositeFacet) {
  const int dim = GetParam();
  for (bool sorted : {true, false}) {
    const RegularTriangulation rt = triangulate(random_points(dim, 2000, 13, 1e-4), sorted);
    EXPECT_TRUE(neighbors_consistent(rt));
    EXPECT_TRUE(facets_match_neighbors(rt));
  }
}

TEST_P(RegularTriangulationDim, SimplicesTileTheConvexHullOfTheInput) {
  const int dim = GetParam();
  const PointSet p = small_weighted_set(dim, 14);
  const RegularTriangulation rt = triangulate(p);
  EXPECT_EQ(euler_characteristic(rt), 1);
  EXPECT_TRUE(facets_match_neighbors(rt));
  EXPECT_TRUE(boundary_is_convex(rt));
}

TEST_P(RegularTriangulationDim, HasTheEmptyPowerSphereProperty) {
  const int dim = GetParam();
  for (std::uint64_t seed : {21, 22, 23}) {
    const PointSet p = small_weighted_set(dim, seed);
    const RegularTriangulation rt = triangulate(p);
    EXPECT_FALSE(rt.hidden.empty()) << "weights too small to exercise hiding";
    EXPECT_TRUE(is_regular(rt, 1e-10)) << "seed " << seed;
  }
}

TEST_P(RegularTriangulationDim, ZeroWeightsGiveTheDelaunayTriangulation) {
  const int dim = GetParam();
  PointSet p = random_points(dim, 200, 24, 0.0);
  const RegularTriangulation rt = hot::regular_triangulation(dim, p.positions, {});  // empty span: all zero
  EXPECT_TRUE(rt.hidden.empty());
  EXPECT_EQ(rt.mesh.weights, std::vector<double>(200, 0.0));
  EXPECT_TRUE(is_regular(rt, 1e-10));
}

TEST_P(RegularTriangulationDim, DegenerateGridIsTriangulatedValidly) {
  // Co-circular / co-spherical points everywhere: a valid triangulation must still come out.
  const int dim = GetParam();
  const int side = dim == 2 ? 10 : 5;
  PointSet p;
  p.dim = dim;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int l = 0; l < (dim == 3 ? side : 1); ++l) {
        p.positions.push_back(i);
        p.positions.push_back(j);
        if (dim == 3) p.positions.push_back(l);
        p.weights.push_back(0.0);
      }
  const RegularTriangulation rt = triangulate(p);
  EXPECT_TRUE(rt.hidden.empty());
  double volume = 0;
  for (int s = 0; s < rt.mesh.num_simplices(); ++s) {
    const double o = simplex_orient(rt.mesh, s);
    ASSERT_GT(o, 0.0);
    volume += o / (dim == 2 ? 2.0 : 6.0);
  }
  EXPECT_NEAR(volume, std::pow(side - 1, dim), 1e-9);
  EXPECT_TRUE(neighbors_consistent(rt));
  EXPECT_TRUE(facets_match_neighbors(rt));
  EXPECT_EQ(euler_characteristic(rt), 1);
}

// ---- hidden vertices -----------------------------------------------------------------------------------

TEST_P(RegularTriangulationDim, HiddenVerticesAreExactlyTheUnreferencedOnes) {
  const int dim = GetParam();
  for (std::uint64_t seed : {31, 32}) {
    const RegularTriangulation rt = triangulate(small_weighted_set(dim, seed));
    EXPECT_TRUE(std::is_sorted(rt.hidden.begin(), rt.hidden.end()));
    EXPECT_EQ(rt.hidden, unreferenced(rt.mesh));
    EXPECT_EQ(int(rt.hidden.size()), hot::count_unreferenced_vertices(rt.mesh));
  }
}

TEST_P(RegularTriangulationDim, PointWithHugeNegativeWeightIsHiddenAndReported) {
  const int dim = GetParam();
  PointSet p = random_points(dim, 100, 41, 0.0);
  const int victim = 37;
  for (int c = 0; c < dim; ++c) p.positions[std::size_t(dim) * victim + std::size_t(c)] = 0.5;
  p.weights[victim] = -1e3;
  const RegularTriangulation rt = triangulate(p);
  ASSERT_EQ(rt.hidden.size(), 1u);
  EXPECT_EQ(rt.hidden[0], rt.new_index[victim]);
  EXPECT_EQ(rt.original_index[std::size_t(rt.hidden[0])], victim);
}

TEST_P(RegularTriangulationDim, PositiveWeightEnlargesThePowerCell) {
  // Weight convention check (power = |x - p|^2 - w; CGAL's weight is the squared radius, same sign): a
  // central point with a large positive weight hides most other points (hull vertices never are hidden).
  const int dim = GetParam();
  PointSet p = random_points(dim, 100, 42, 0.0);
  const int big = 5;
  for (int c = 0; c < dim; ++c) p.positions[std::size_t(dim) * big + std::size_t(c)] = 0.5;
  p.weights[big] = 1.0;
  const RegularTriangulation rt = triangulate(p);
  EXPECT_FALSE(std::binary_search(rt.hidden.begin(), rt.hidden.end(), rt.new_index[big]));
  EXPECT_GT(rt.hidden.size(), 50u);
  EXPECT_TRUE(is_regular(rt, 1e-10));
}

TEST_P(RegularTriangulationDim, ExactDuplicatesAreReportedAsHidden) {
  const int dim = GetParam();
  PointSet p = random_points(dim, 100, 43, 0.0);
  const PointSet original = p;
  // Append exact copies of points 3 and 60 (equal weight: one of each pair survives), of point 10 with a
  // smaller weight (the copy must be the hidden one) and of point 20 with a larger weight (the original
  // must be hidden). The weight differences are far below the squared point spacing.
  auto copy_point = [&](int i, double w) {
    for (int c = 0; c < dim; ++c)
      p.positions.push_back(original.positions[std::size_t(dim) * std::size_t(i) + std::size_t(c)]);
    p.weights.push_back(w);
  };
  copy_point(3, 0.0);
  copy_point(60, 0.0);
  copy_point(10, -1e-6);
  copy_point(20, +1e-6);
  for (bool sorted : {true, false}) {
    const RegularTriangulation rt = triangulate(p, sorted);
    ASSERT_EQ(rt.hidden.size(), 4u);
    std::vector<int> hidden_original;
    for (int h : rt.hidden) hidden_original.push_back(rt.original_index[std::size_t(h)]);
    std::sort(hidden_original.begin(), hidden_original.end());
    auto hidden = [&](int i) { return std::binary_search(hidden_original.begin(), hidden_original.end(), i); };
    EXPECT_NE(hidden(3), hidden(100));
    EXPECT_NE(hidden(60), hidden(101));
    EXPECT_TRUE(hidden(102));
    EXPECT_FALSE(hidden(10));
    EXPECT_TRUE(hidden(20));
    EXPECT_FALSE(hidden(103));
    EXPECT_EQ(rt.hidden, unreferenced(rt.mesh));
    EXPECT_TRUE(neighbors_consistent(rt));
  }
}

// ---- numbering -----------------------------------------------------------------------------------------

TEST_P(RegularTriangulationDim, PermutationsRoundTrip) {
  const int dim = GetParam();
  const PointSet p = small_weighted_set(dim, 51);
  for (bool sorted : {true, false}) {
    const RegularTriangulation rt = triangulate(p, sorted);
    ASSERT_EQ(rt.new_index.size(), std::size_t(p.size()));
    for (int i = 0; i < p.size(); ++i) {
      EXPECT_EQ(rt.original_index[std::size_t(rt.new_index[std::size_t(i)])], i);
      EXPECT_EQ(rt.new_index[std::size_t(rt.original_index[std::size_t(i)])], i);
    }
    if (!sorted) {
      for (int i = 0; i < p.size(); ++i) EXPECT_EQ(rt.original_index[std::size_t(i)], i);
    }
  }
}

TEST_P(RegularTriangulationDim, SpatialSortAndInputOrderGiveTheSameTriangulation) {
  const int dim = GetParam();
  const PointSet p = small_weighted_set(dim, 52);
  const RegularTriangulation a = triangulate(p, true), b = triangulate(p, false);
  auto canonical = [](const RegularTriangulation& rt) {
    std::vector<std::vector<int>> out;
    for (int s = 0; s < rt.mesh.num_simplices(); ++s) {
      std::vector<int> v;
      for (int c = 0; c <= rt.mesh.dim; ++c) v.push_back(rt.original_index[std::size_t(rt.mesh.simplex(s)[c])]);
      std::sort(v.begin(), v.end());
      out.push_back(v);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(canonical(a), canonical(b));
}

TEST_P(RegularTriangulationDim, HilbertOrderPutsConsecutiveVerticesClose) {
  const int dim = GetParam();
  const PointSet p = random_points(dim, 20000, 53, 0.0);
  const RegularTriangulation rt = triangulate(p);
  const double random_order = mean_consecutive_distance(dim, p.positions);
  const double hilbert = mean_consecutive_distance(dim, rt.mesh.positions);
  EXPECT_LT(hilbert, 0.1 * random_order) << "hilbert " << hilbert << " vs input order " << random_order;

  const std::vector<int> order = hot::spatial_order(dim, p.positions);
  EXPECT_EQ(order, rt.original_index);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> identity(std::size_t(p.size()));
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(sorted, identity);
}

TEST_P(RegularTriangulationDim, SimplicesAreOrderedByTheirSmallestVertex) {
  const int dim = GetParam();
  const RegularTriangulation rt = triangulate(random_points(dim, 5000, 54, 1e-5));
  int previous = -1;
  for (int s = 0; s < rt.mesh.num_simplices(); ++s) {
    const int* v = rt.mesh.simplex(s);
    const int lo = *std::min_element(v, v + dim + 1);
    EXPECT_EQ(lo, v[0]) << "smallest vertex first";
    ASSERT_GE(lo, previous) << "simplex " << s;
    previous = lo;
  }
}

TEST_P(RegularTriangulationDim, OutputIsDeterministic) {
  const int dim = GetParam();
  const PointSet p = random_points(dim, 3000, 55, 1e-4);
  const RegularTriangulation a = triangulate(p), b = triangulate(p);
  EXPECT_EQ(a.mesh.simplices, b.mesh.simplices);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.hidden, b.hidden);
  EXPECT_EQ(a.original_index, b.original_index);
}

// ---- errors --------------------------------------------------------------------------------------------

namespace {
std::string error_message(int dim, const std::vector<double>& positions, const std::vector<double>& weights) {
  try {
    hot::regular_triangulation(dim, positions, weights);
  } catch (const hot::GeometryError& e) {
    return e.what();
  }
  return "<no GeometryError thrown>";
}
}  // namespace

TEST_P(RegularTriangulationDim, NonFiniteCoordinateThrowsNamingThePoint) {
  const int dim = GetParam();
  PointSet p = random_points(dim, 50, 61, 0.0);
  p.positions[std::size_t(dim) * 17 + 1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_message(dim, p.positions, p.weights).find("point 17"), std::string::npos)
      << error_message(dim, p.positions, p.weights);
  p = random_points(dim, 50, 61, 0.0);
  p.positions[std::size_t(dim) * 4] = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_message(dim, p.positions, p.weights).find("point 4"), std::string::npos);
}

TEST_P(RegularTriangulationDim, NonFiniteWeightThrowsNamingThePoint) {
  const int dim = GetParam();
  PointSet p = random_points(dim, 50, 62, 0.0);
  p.weights[23] = std::numeric_limits<double>::quiet_NaN();
  const std::string m = error_message(dim, p.positions, p.weights);
  EXPECT_NE(m.find("point 23"), std::string::npos) << m;
  EXPECT_NE(m.find("weight"), std::string::npos) << m;
  p.weights[23] = -std::numeric_limits<double>::infinity();
  EXPECT_NE(error_message(dim, p.positions, p.weights).find("point 23"), std::string::npos);
}

TEST_P(RegularTriangulationDim, TooFewPointsThrow) {
  const int dim = GetParam();
  const PointSet p = random_points(dim, dim, 63, 0.0);
  const std::string m = error_message(dim, p.positions, p.weights);
  EXPECT_NE(m.find("at least " + std::to_string(dim + 1)), std::string::npos) << m;
  EXPECT_THROW(hot::regular_triangulation(dim, {}, {}), hot::GeometryError);
}

TEST_P(RegularTriangulationDim, MismatchedWeightCountThrows) {
  const int dim = GetParam();
  PointSet p = random_points(dim, 20, 64, 0.0);
  p.weights.pop_back();
  const std::string m = error_message(dim, p.positions, p.weights);
  EXPECT_NE(m.find("19 weights for 20 points"), std::string::npos) << m;
  p = random_points(dim, 20, 64, 0.0);
  p.positions.pop_back();
  EXPECT_THROW(hot::regular_triangulation(dim, p.positions, p.weights), hot::GeometryError);
}

TEST_P(RegularTriangulationDim, CoincidentPointsThrow) {
  const int dim = GetParam();
  const std::vector<double> positions(std::size_t(dim) * 10, 0.25);
  const std::string m = error_message(dim, positions, std::vector<double>(10, 0.0));
  EXPECT_NE(m.find("coincide"), std::string::npos) << m;
}

TEST(RegularTriangulation, CollinearPointsIn2DThrow) {
  // Exactly collinear in binary floating point (dyadic coordinates): the predicates are exact, so merely
  // nearly collinear points would give a valid (if flat) triangulation.
  std::vector<double> positions;
  for (int i = 0; i < 20; ++i) {
    positions.push_back(0.125 * i);
    positions.push_back(0.375 * i + 1.0);
  }
  const std::string m = error_message(2, positions, std::vector<double>(20, 0.01));
  EXPECT_NE(m.find("collinear"), std::string::npos) << m;
}

TEST(RegularTriangulation, CollinearPointsIn3DThrow) {
  std::vector<double> positions;
  for (int i = 0; i < 20; ++i)
    for (double c : {0.125 * i, 0.375 * i + 1.0, -0.5 * i}) positions.push_back(c);
  const std::string m = error_message(3, positions, {});
  EXPECT_NE(m.find("collinear"), std::string::npos) << m;
}

TEST(RegularTriangulation, CoplanarPointsIn3DThrow) {
  std::mt19937_64 rng(65);
  std::uniform_int_distribution<int> u(-64, 64);
  std::vector<double> positions;
  for (int i = 0; i < 50; ++i) {
    const double s = u(rng) / 64.0, t = u(rng) / 64.0;  // dyadic: the plane equation holds exactly
    // The plane through the origin spanned by (1, 2, 0) and (0, 1, 4) (exact in binary).
    positions.push_back(s);
    positions.push_back(2 * s + t);
    positions.push_back(4 * t);
  }
  const std::string m = error_message(3, positions, std::vector<double>(50, 0.0));
  EXPECT_NE(m.find("coplanar"), std::string::npos) << m;
}

TEST(RegularTriangulation, UnsupportedDimensionThrows) {
  const std::vector<double> positions(40, 0.5);
  EXPECT_THROW(hot::regular_triangulation(4, positions, {}), hot::GeometryError);
  EXPECT_THROW(hot::spatial_order(1, positions), hot::GeometryError);
}

INSTANTIATE_TEST_SUITE_P(RegularTriangulation, RegularTriangulationDim, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& info) { return std::to_string(info.param) + "D"; });

// ---- weighted circumcentres ----------------------------------------------------------------------------

namespace {
// Shape quality: k-volume / (longest edge)^k, used to skip near-degenerate random simplices.
double quality(int dim, int k, const double* pts) {
  double longest = 0;
  for (int a = 0; a <= k; ++a)
    for (int b = a + 1; b <= k; ++b) {
      double d2 = 0;
      for (int c = 0; c < dim; ++c) d2 += (pts[dim * a + c] - pts[dim * b + c]) * (pts[dim * a + c] - pts[dim * b + c]);
      longest = std::max(longest, std::sqrt(d2));
    }
  return hot::simplex_volume(dim, k, pts) / std::pow(longest, k);
}
}  // namespace

TEST(WeightedCircumcenter, HotClosedFormMatchesCgal) {
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {2, 3})
    for (int k = 1; k <= dim; ++k) {
      int tested = 0;
      for (int trial = 0; trial < 500; ++trial) {
        double pts[12], w[4], hot_c[3], cgal_c[3];
        for (int i = 0; i < (k + 1) * dim; ++i) pts[i] = u(rng);
        for (int i = 0; i <= k; ++i) w[i] = 0.3 * u(rng);  // non-zero weights of both signs
        if (quality(dim, k, pts) < 0.01) continue;
        ++tested;
        ASSERT_TRUE(hot::weighted_circumcenter(dim, k, pts, w, hot_c));
        hot::cgal_weighted_circumcenter(dim, k, pts, w, cgal_c);
        double scale = 1;
        for (int c = 0; c < dim; ++c) scale = std::max(scale, std::abs(cgal_c[c]));
        for (int c = 0; c < dim; ++c)
          ASSERT_NEAR(hot_c[c], cgal_c[c], 1e-9 * scale) << "dim " << dim << " k " << k << " trial " << trial;
      }
      EXPECT_GT(tested, 200) << "dim " << dim << " k " << k;
    }
}

TEST(WeightedCircumcenter, CgalCenterHasEqualPowerAndLiesInTheAffineHull) {
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim : {2, 3})
    for (int k = 1; k <= dim; ++k)
      for (int trial = 0; trial < 300; ++trial) {
        double pts[12], w[4], c[3];
        for (int i = 0; i < (k + 1) * dim; ++i) pts[i] = u(rng);
        for (int i = 0; i <= k; ++i) w[i] = 0.3 * u(rng);
        if (quality(dim, k, pts) < 0.01) continue;
        hot::cgal_weighted_circumcenter(dim, k, pts, w, c);
        double scale2 = 1;
        for (int cc = 0; cc < dim; ++cc) scale2 = std::max(scale2, c[cc] * c[cc]);
        const double p0 = power(dim, c, pts, w[0]);
        for (int i = 1; i <= k; ++i) ASSERT_NEAR(power(dim, c, pts + dim * i, w[i]), p0, 1e-9 * scale2);
        // In the affine hull: (p0, .., pk, c) spans no extra dimension.
        if (k < dim) {
          double off;
          if (dim == 2) {
            off = orient(2, pts, pts + 2, c);
          } else if (k == 2) {
            off = orient(3, pts, pts + 3, pts + 6, c);
          } else {
            const double e[3] = {pts[3] - pts[0], pts[4] - pts[1], pts[5] - pts[2]};
            const double f[3] = {c[0] - pts[0], c[1] - pts[1], c[2] - pts[2]};
            off = std::hypot(e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]);
          }
          EXPECT_LT(std::abs(off), 1e-13 * scale2 * scale2) << "dim " << dim << " k " << k << " trial " << trial;
        }
      }
}

TEST(WeightedCircumcenter, EdgeCenterFollowsTheWeightConvention) {
  // power(x) = |x - p|^2 - w: the heavier end pushes the centre away from itself.
  const double pts[4] = {0, 0, 2, 0};
  const double w[2] = {1.0, 0.0};
  double c[2];
  hot::cgal_weighted_circumcenter(2, 1, pts, w, c);
  EXPECT_NEAR(c[0], 1.25, 1e-15);  // |c|^2 - 1 = (2 - c)^2  =>  c = 5/4
  EXPECT_NEAR(c[1], 0.0, 1e-15);
  const double pts3[6] = {0, 0, 0, 0, 0, 2};
  double c3[3];
  hot::cgal_weighted_circumcenter(3, 1, pts3, w, c3);
  EXPECT_NEAR(c3[2], 1.25, 1e-15);
}

TEST(WeightedCircumcenter, DegenerateSimplexThrows) {
  const double collinear[9] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  const double w[4] = {0, 0, 0, 0};
  double c[3];
  EXPECT_THROW(hot::cgal_weighted_circumcenter(3, 2, collinear, w, c), hot::GeometryError);
  const double collinear2[6] = {0, 0, 1, 1, 2, 2};
  EXPECT_THROW(hot::cgal_weighted_circumcenter(2, 2, collinear2, w, c), hot::GeometryError);
  const double same[4] = {1, 1, 1, 1};
  EXPECT_THROW(hot::cgal_weighted_circumcenter(2, 1, same, w, c), hot::GeometryError);
  EXPECT_THROW(hot::cgal_weighted_circumcenter(2, 3, collinear, w, c), hot::GeometryError);
}

// ---- scale ---------------------------------------------------------------------------------------------

// Timing lives in bench/ (hot22_bench prints the RT3 build time); this only checks a large input is right.
TEST(RegularTriangulation, HundredThousandPointsIn3DAreConsistent) {
  const PointSet p = random_points(3, 100000, 81, 1e-6);
  const RegularTriangulation rt = triangulate(p);
  EXPECT_GT(rt.mesh.num_simplices(), 6 * 100000 - 100000);
  EXPECT_TRUE(neighbors_consistent(rt));
  EXPECT_EQ(rt.hidden, unreferenced(rt.mesh));
}
