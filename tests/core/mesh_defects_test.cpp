// Issue 14: meshes that are no embedding are flagged, each defect by its own count: the unit square as two
// triangles, with one inverted, one duplicated, a third one stacked inside, two folded over an edge; a
// tetrahedral pair likewise; clean grids at any scale report nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "hot/core/mesh.hpp"
#include "hot/core/stats.hpp"

namespace {

hot::Mesh planar(std::vector<double> x, std::vector<int> t) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = std::move(x);
  m.simplices = std::move(t);
  m.weights.assign(m.positions.size() / 2, 0.0);
  return m;
}

const std::vector<double> kSquare = {0, 0, 1, 0, 1, 1, 0, 1};

TEST(MeshDefects, TheUnitSquareAndItsBrokenVariants) {
  {
    const auto d = hot::mesh_defects(planar(kSquare, {0, 1, 2, 0, 2, 3}));
    EXPECT_FALSE(d.any()) << d.describe(2);
    EXPECT_EQ(hot::mesh_stats(planar(kSquare, {0, 1, 2, 0, 2, 3})).volume, 1.0);
  }
  {  // one triangle listed clockwise: |M| 0.5 before, now flagged
    const auto d = hot::mesh_defects(planar(kSquare, {0, 1, 2, 0, 3, 2}));
    EXPECT_EQ(d.inverted, 1);
    EXPECT_EQ(d.first_inverted, 1);
    EXPECT_EQ(d.folded_facets, 0) << "the geometry is fine: only the vertex order";
    EXPECT_EQ(d.duplicated, 0);
    EXPECT_EQ(d.overlapping, 0);
  }
  {  // every triangle clockwise: a reversed mesh, not an inverted one
    EXPECT_FALSE(hot::mesh_defects(planar(kSquare, {0, 2, 1, 0, 3, 2})).any());
  }
  {  // a triangle listed twice (in another order)
    const auto d = hot::mesh_defects(planar(kSquare, {0, 1, 2, 0, 2, 3, 2, 0, 1}));
    EXPECT_EQ(d.duplicated, 1);
    EXPECT_EQ(d.first_duplicated, 2);
    EXPECT_GE(d.overlapping, 1);
  }
  {  // a separate small triangle inside the first: shares nothing, covers its centroid
    std::vector<double> x = kSquare;
    x.insert(x.end(), {0.6, 0.1, 0.9, 0.1, 0.9, 0.4});
    const auto d = hot::mesh_defects(planar(x, {0, 1, 2, 0, 2, 3, 4, 5, 6}));
    EXPECT_EQ(d.overlapping, 1);
    EXPECT_EQ(d.first_overlapping, 0);
    EXPECT_EQ(d.folded_facets, 0);
    EXPECT_EQ(d.inverted, 0);
  }
  {  // a vertex that no triangle uses, inside one (a hidden vertex of a regular triangulation): no overlap
    std::vector<double> x = kSquare;
    x.insert(x.end(), {0.7, 0.2});
    const auto d = hot::mesh_defects(planar(x, {0, 1, 2, 0, 2, 3}));
    EXPECT_FALSE(d.any()) << d.describe(2);
  }
  {  // two positive triangles on the same side of their common edge
    const auto d = hot::mesh_defects(planar({0, 0, 1, 0, 0.5, 1, 0.5, 0.5}, {0, 1, 2, 0, 1, 3}));
    EXPECT_EQ(d.folded_facets, 1);
    EXPECT_EQ(d.first_folded, 1);
    EXPECT_EQ(d.overlapping, 2) << "each holds the other's centroid";
    EXPECT_EQ(d.inverted, 0);
  }
}

TEST(MeshDefects, TetrahedraFoldedInvertedAndClean) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  // two tets on either side of the triangle 0 1 2
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.2, 0.2, -1};
  m.simplices = {0, 1, 2, 3, 0, 2, 1, 4};
  m.weights.assign(5, 0.0);
  EXPECT_FALSE(hot::mesh_defects(m).any()) << hot::mesh_defects(m).describe(3);
  hot::Mesh inv = m;
  std::swap(inv.simplices[4], inv.simplices[5]);
  EXPECT_EQ(hot::mesh_defects(inv).inverted, 1);
  EXPECT_EQ(hot::mesh_defects(inv).folded_facets, 0);
  hot::Mesh fold = m;
  fold.positions[14] = 0.5;  // vertex 4 moves above the triangle too: the second tet folds onto the first
  fold.simplices = {0, 1, 2, 3, 0, 1, 2, 4};
  const auto d = hot::mesh_defects(fold);
  EXPECT_EQ(d.folded_facets, 1);
  EXPECT_EQ(d.overlapping, 2);
}

TEST(MeshDefects, CleanGridsAtEveryScaleHaveNone) {
  for (double scale : {1e-6, 1.0, 1e9}) {
    hot::Mesh m;
    m.dim = m.ambient_dim = 2;
    const int n = 30;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.positions.insert(m.positions.end(), {scale * i / n, scale * j / n});
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, e = a + n + 1;
        m.simplices.insert(m.simplices.end(), {a, b, c, a, c, e});
      }
    m.weights.assign(size_t((n + 1) * (n + 1)), 0.0);
    EXPECT_FALSE(hot::mesh_defects(m).any()) << scale << ": " << hot::mesh_defects(m).describe(2);
  }
}

// simplex_edges (mesh_edges, the optimiser's regular_edges) against a std::set of every simplex's pairs: sorted,
// each once, for triangles and tetrahedra over random indices with repeats, unused vertices and a negative index.
using EdgeList = std::vector<std::pair<int, int>>;

TEST(MeshEdges, SortedAndEachOnceAsASetOfThePairsHasThem) {
  std::mt19937 rng(11);
  for (int s : {3, 4}) {
    for (int n : {1, 7, 200}) {
      std::vector<int> simplices;
      std::uniform_int_distribution<int> pick(0, n + 5);  // vertices above n - 1 and below n + 6: some unused
      for (int t = 0; t < 300; ++t)
        for (int a = 0; a < s; ++a) simplices.push_back(pick(rng));
      std::set<std::pair<int, int>> reference;
      for (size_t t = 0; t < simplices.size(); t += size_t(s))
        for (int a = 0; a < s; ++a)
          for (int b = a + 1; b < s; ++b) {
            const int u = simplices[t + size_t(a)], v = simplices[t + size_t(b)];
            reference.insert({std::min(u, v), std::max(u, v)});
          }
      const EdgeList edges = hot::simplex_edges(simplices, s);
      EXPECT_EQ(edges, EdgeList(reference.begin(), reference.end())) << s << " " << n;
      simplices[1] = -1;  // not a mesh's index: still every pair, sorted
      reference.clear();
      for (size_t t = 0; t < simplices.size(); t += size_t(s))
        for (int a = 0; a < s; ++a)
          for (int b = a + 1; b < s; ++b) {
            const int u = simplices[t + size_t(a)], v = simplices[t + size_t(b)];
            reference.insert({std::min(u, v), std::max(u, v)});
          }
      EXPECT_EQ(hot::simplex_edges(simplices, s), EdgeList(reference.begin(), reference.end()));
    }
  }
  EXPECT_TRUE(hot::simplex_edges({}, 4).empty());
}

}  // namespace
