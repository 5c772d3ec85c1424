// The dual cells (include/hot/core/dual.hpp) against hand-computed cells and against
// independent geometry: the shoelace / divergence-theorem measure of every cell built from its points must
// equal the flag sums of primal_dual_geometry (which never build a cell). (Their files: tests/io/dual_files_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>

#include "test_meshes.hpp"

#include "hot/core/dec.hpp"
#include "hot/core/dual.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"

namespace {

using hot::Complex;
using hot::DualCells;
using hot::Mesh;
using hot::PrimalDual;

const double* P(const DualCells& c, int p) { return c.points.data() + size_t(c.ambient_dim) * size_t(p); }

std::array<double, 3> sub(const double* a, const double* b, int n) {
  std::array<double, 3> r{0, 0, 0};
  for (int i = 0; i < n; ++i) r[size_t(i)] = a[i] - b[i];
  return r;
}
std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Vector area of a polygon (3D points; 2D points padded with 0).
std::array<double, 3> vector_area(const DualCells& c, const int* ids, int count) {
  std::array<double, 3> a{0, 0, 0};
  const double* o = P(c, ids[0]);
  for (int i = 1; i + 1 < count; ++i) {
    const auto x = cross(sub(P(c, ids[i]), o, c.ambient_dim), sub(P(c, ids[i + 1]), o, c.ambient_dim));
    for (int k = 0; k < 3; ++k) a[size_t(k)] += x[size_t(k)] / 2;
  }
  return a;
}

// Every dual cell's own measure equals the library's signed dual volume (relative to the mesh's scale, and
// to the measure itself: hull slivers have circumcentres hundreds of diameters away).
void expect_cells_match_flag_sums(const Mesh& mesh, const std::string& what) {
  const Complex cx = hot::build_complex(mesh);
  const PrimalDual g = hot::primal_dual_geometry(mesh, cx);
  const DualCells cells = hot::dual_cells(mesh, cx);
  const int d = mesh.dim, amb = mesh.ambient_dim;
  double scale = 0;
  for (double x : g.primal_volume[size_t(d)]) scale = std::max(scale, std::abs(x));
  const double tol_len = 1e-11 * std::pow(scale, 1.0 / d), tol_area = 1e-11 * std::pow(scale, 2.0 / d),
               tol_vol = 1e-11 * scale;
  // dual segments of (d-1)-simplices: signed length along the DEC orientation
  for (int f = 0; f < cx.count(d - 1); ++f) {
    const int* v = cx.cells[size_t(d - 1)].data() + size_t(d) * size_t(f);
    const auto seg = sub(P(cells, cells.segments[2 * size_t(f) + 1]), P(cells, cells.segments[2 * size_t(f)]), amb);
    std::array<double, 3> dir{};
    if (d == 2 && amb == 2) {
      const auto e = sub(mesh.point(v[1]), mesh.point(v[0]), 2);
      dir = {-e[1], e[0], 0};
    } else if (d == 3) {
      dir = cross(sub(mesh.point(v[1]), mesh.point(v[0]), 3), sub(mesh.point(v[2]), mesh.point(v[0]), 3));
    } else {
      continue;  // surfaces: the segment bends at the edge (two triangle planes); checked through the cells
    }
    const double len = dot(seg, dir) / std::sqrt(dot(dir, dir));
    ASSERT_NEAR(len, g.dual_volume[size_t(d - 1)][size_t(f)], tol_len + 1e-12 * std::abs(len))
        << what << ": dual segment " << f;
    // and it is a segment along that direction (orthogonal to the primal simplex)
    EXPECT_NEAR(std::sqrt(dot(seg, seg)), std::abs(len), tol_len + 1e-12 * std::abs(len))
        << what << ": segment " << f << " not orthogonal";
  }
  // 3D: dual polygons of the edges, signed area about the edge
  if (d == 3)
    for (int e = 0; e < cx.count(1); ++e) {
      const int* v = cx.cells[1].data() + 2 * size_t(e);
      const auto axis = sub(mesh.point(v[1]), mesh.point(v[0]), 3);
      const int b = cells.polygon_offsets[size_t(e)], n = cells.polygon_offsets[size_t(e) + 1] - b;
      const double area =
          dot(vector_area(cells, cells.polygon_points.data() + b, n), axis) / std::sqrt(dot(axis, axis));
      ASSERT_NEAR(area, g.dual_volume[1][size_t(e)], tol_area + 1e-12 * std::abs(area))
          << what << ": dual polygon " << e;
    }
  // power cells
  double total = 0;
  for (int v = 0; v < cx.count(0); ++v) {
    const int64_t b = cells.cell_offsets[size_t(v)], en = cells.cell_offsets[size_t(v) + 1];
    double measure = 0;
    if (b == en) {
      measure = 0;
    } else if (d == 2) {
      const int n = int(en - b);
      if (amb == 2) {
        measure = vector_area(cells, cells.cell_points.data() + b, n)[2];
      } else {
        // a surface cell bends over the triangles: its area is the sum of its flag pieces, fanned from v
        continue;
      }
    } else {
      int64_t p = b;
      const int nf = cells.cell_points[size_t(p++)];
      for (int f = 0; f < nf; ++f) {
        const int np = cells.cell_points[size_t(p++)];
        const int* ids = cells.cell_points.data() + p;
        const double* o = P(cells, ids[0]);
        for (int i = 1; i + 1 < np; ++i) {
          const double* q = P(cells, ids[i]);
          const double* r = P(cells, ids[i + 1]);
          measure += (o[0] * (q[1] * r[2] - q[2] * r[1]) - o[1] * (q[0] * r[2] - q[2] * r[0]) +
                      o[2] * (q[0] * r[1] - q[1] * r[0])) /
                     6;
        }
        p += np;
      }
    }
    ASSERT_NEAR(measure, g.dual_volume[0][size_t(v)], tol_vol + 1e-12 * std::abs(measure))
        << what << ": power cell " << v;
    total += measure;
  }
  if (amb == d) {
    EXPECT_NEAR(total, g.volume, 1e-10 * g.volume) << what << ": sum of *0 volumes = |M|";
  }
}

Mesh unit_square() {
  Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {0, 0, 1, 0, 1, 1, 0, 1};
  m.weights = {0, 0, 0, 0};
  m.simplices = {0, 1, 2, 0, 2, 3};
  return m;
}

TEST(DualCells, TwoTrianglesByHand) {
  const Mesh m = unit_square();
  const Complex cx = hot::build_complex(m);
  const DualCells c = hot::dual_cells(m, cx);
  const PrimalDual g = hot::primal_dual_geometry(m, cx);
  // The power cell of the corner (0,0): c(e01) = (0.5,0), the two circumcentres (0.5,0.5), c(e03) = (0,0.5), v.
  std::vector<std::array<double, 2>> cell;
  for (int64_t p = c.cell_offsets[0]; p < c.cell_offsets[1]; ++p)
    cell.push_back({P(c, c.cell_points[size_t(p)])[0], P(c, c.cell_points[size_t(p)])[1]});
  const std::vector<std::array<double, 2>> expected = {{0.5, 0}, {0.5, 0.5}, {0.5, 0.5}, {0, 0.5}, {0, 0}};
  EXPECT_EQ(cell, expected);
  for (int v = 0; v < 4; ++v) EXPECT_DOUBLE_EQ(g.dual_volume[0][size_t(v)], 0.25);
  // Edges (sorted): 01 02 03 12 23; the diagonal 02 has a zero dual length (both circumcentres at the centre).
  const std::vector<double> star1 = {0.5, 0, 0.5, 0.5, 0.5};
  for (int e = 0; e < 5; ++e) EXPECT_DOUBLE_EQ(hot::hodge_star_diagonal(g, 1)[e], star1[size_t(e)]) << e;
  // The boundary edge 01's dual segment runs from its midpoint into the square (J(b - a) = +y).
  EXPECT_EQ(P(c, c.segments[0])[0], 0.5);
  EXPECT_EQ(P(c, c.segments[0])[1], 0.0);
  EXPECT_EQ(P(c, c.segments[1])[1], 0.5);
  expect_cells_match_flag_sums(m, "unit square");
}

TEST(DualCells, TwoTetrahedraByHand) {
  // Both circumcentres at (1/2,1/2,1/2): the shared face's dual segment has length 0, |M| = 1/6 + 1/3.
  Mesh m;
  m.dim = m.ambient_dim = 3;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  m.weights.assign(5, 0.0);
  m.simplices = {0, 1, 2, 3, 1, 2, 3, 4};
  hot::orient_positively(m);
  const Complex cx = hot::build_complex(m);
  const PrimalDual g = hot::primal_dual_geometry(m, cx);
  const DualCells c = hot::dual_cells(m, cx);
  for (int t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(P(c, c.point_of[3][size_t(t)])[k], 0.5, 1e-15);
  // the shared face 1-2-3
  int shared = -1;
  for (int f = 0; f < cx.count(2); ++f)
    if (cx.cells[2][3 * size_t(f)] == 1 && cx.cells[2][3 * size_t(f) + 1] == 2 && cx.cells[2][3 * size_t(f) + 2] == 3)
      shared = f;
  ASSERT_GE(shared, 0);
  EXPECT_NEAR(g.dual_volume[2][size_t(shared)], 0.0, 1e-15);
  EXPECT_EQ(cx.boundary[2][size_t(shared)], 0);
  // Vertex 0 (the right-angle corner) is only in tet 0, whose circumcentre is the cube corner (1/2,1/2,1/2),
  // and its three faces are boundary faces closed at (1/2,1/2,0)...: its cell is the cube [0,1/2]^3.
  EXPECT_NEAR(g.dual_volume[0][0], 0.125, 1e-15);
  double sum = 0;
  for (double x : g.dual_volume[0]) sum += x;
  EXPECT_NEAR(sum, 0.5, 1e-15);
  expect_cells_match_flag_sums(m, "two tetrahedra");
}

TEST(DualCells, RandomWeightedRegularTriangulationsIn2DAnd3D) {
  for (int dim : {2, 3})
    for (unsigned seed : {1u, 2u}) {
      // weight factor 1: many outcentred simplices, negative dual edges, folded cells, a few hidden vertices
      // (gift wrapping, checked: tests/test_meshes.hpp)
      Mesh m = hot_test::random_regular(dim, dim == 2 ? 300 : 200, seed, 1.0).mesh;
      hot::orient_positively(m);
      expect_cells_match_flag_sums(m, "random regular dim " + std::to_string(dim) + " seed " + std::to_string(seed));
    }
}

TEST(DualCells, NonManifoldMeshIsRefused) {
  // two triangles touching at a vertex only (a bow tie): the cell of vertex 0 is not one fan
  Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {0, 0, 1, 0, 1, 1, -1, 0, -1, -1};
  m.simplices = {0, 1, 2, 0, 3, 4};
  m.weights.assign(5, 0.0);
  hot::orient_positively(m);
  try {
    hot::dual_cells(m, hot::build_complex(m));
    ADD_FAILURE() << "expected a GeometryError";
  } catch (const hot::GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 0"), std::string::npos) << e.what();
  }
}

}  // namespace
