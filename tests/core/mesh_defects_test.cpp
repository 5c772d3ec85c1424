// Issue 14: meshes that are no embedding are flagged, each defect by its own count: the unit square as two
// triangles, with one inverted, one duplicated, a third one stacked inside, two folded over an edge; a
// tetrahedral pair likewise; clean grids at any scale report nothing.
#include <gtest/gtest.h>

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

}  // namespace
