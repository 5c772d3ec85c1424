// The 3D experiments' helpers (sphere, tetweights): dihedral angles of known tetrahedra, parsing of the
// hot_mesh3 output line, the quality-row builder on tiny meshes, reading meshes with unreferenced vertices.
// Nothing here needs the hot_mesh3 tool (it is not in the default build).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>

#include "hot/core/dihedral.hpp"
#include "hot/core/error.hpp"
#include "experiments/experiments_3d.hpp"
#include "hot/io/io.hpp"
#include "hot/cgal/triangulation.hpp"

namespace {

constexpr double kPi = std::numbers::pi;
double deg(double radians) { return radians * 180.0 / kPi; }

hot::Mesh single_tet(const std::array<double, 12>& p) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  m.positions.assign(p.begin(), p.end());
  m.weights.assign(4, 0.0);
  m.simplices = {0, 1, 2, 3};
  return m;
}

TEST(Dihedral, RegularTetrahedronHasArccosOneThird) {
  const std::array<double, 12> p = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
  const auto a = hot::tet_dihedral_angles(p.data());
  for (double x : a) EXPECT_NEAR(x, std::acos(1.0 / 3.0), 1e-12);  // 70.528779 degrees
  EXPECT_NEAR(deg(a[0]), 70.528779365509308, 1e-9);
}

TEST(Dihedral, CornerTetrahedron) {
  // Vertices 0, e1, e2, e3: right angles at the three edges through the origin, arccos(1/sqrt 3) at the others.
  const std::array<double, 12> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const auto a = hot::tet_dihedral_angles(p.data());
  // local edges 01 02 03 12 13 23
  for (int e = 0; e < 3; ++e) EXPECT_NEAR(a[size_t(e)], kPi / 2, 1e-12) << "edge " << e;
  for (int e = 3; e < 6; ++e) EXPECT_NEAR(a[size_t(e)], std::acos(1 / std::sqrt(3.0)), 1e-12) << "edge " << e;
}

TEST(Dihedral, SliverAndOrientation) {
  // A sliver: the corners of the unit square lifted alternately by +-eps. The dihedral angles at the two
  // diagonals are near 180 degrees, the four at the sides near 0.
  const double eps = 1e-3;
  const std::array<double, 12> p = {0, 0, eps, 1, 0, -eps, 1, 1, eps, 0, 1, -eps};
  std::array<double, 12> q = p;  // swap vertices 0 and 1: negative orientation
  std::swap_ranges(q.begin(), q.begin() + 3, q.begin() + 3);
  const hot::DihedralRange rp = hot::dihedral_range(single_tet(p)), rq = hot::dihedral_range(single_tet(q));
  EXPECT_NEAR(rp.min_degrees, rq.min_degrees, 1e-9);
  EXPECT_NEAR(rp.max_degrees, rq.max_degrees, 1e-9);
  EXPECT_LT(rp.min_degrees, 1.0);
  EXPECT_GT(rp.max_degrees, 179.0);
  EXPECT_EQ(rp.below_10, 1);
  const auto all = hot::dihedral_angles_degrees(single_tet(p));
  ASSERT_EQ(all.size(), 6u);
  int near_180 = 0;
  for (double x : all) near_180 += x > 170;
  EXPECT_EQ(near_180, 2);
}

TEST(Dihedral, RejectsTriangleMeshes) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {0, 0, 1, 0, 0, 1};
  m.simplices = {0, 1, 2};
  EXPECT_THROW(hot::dihedral_range(m), hot::Error);
}

TEST(Mesh3Output, ParsesTheLastJsonLine) {
  const std::string text =
      "CGAL warning: something\n"
      "{\"vertices\": 1, \"tetrahedra\": 2, \"seconds_mesh\": 0, \"seconds_optimize\": 0}\n"
      "  {\"vertices\": 485, \"tetrahedra\": 2113, \"seconds_mesh\": 0.012, \"seconds_optimize\": 0.098}\n";
  const auto o = hot::experiments::parse_mesh3_output(text);
  EXPECT_EQ(o.vertices, 485);
  EXPECT_EQ(o.tetrahedra, 2113);
  EXPECT_DOUBLE_EQ(o.seconds_mesh, 0.012);
  EXPECT_DOUBLE_EQ(o.seconds_optimize, 0.098);
}

TEST(Mesh3Output, RejectsMissingOrMalformedOutput) {
  using hot::experiments::parse_mesh3_output;
  EXPECT_THROW(parse_mesh3_output(""), hot::Error);
  EXPECT_THROW(parse_mesh3_output("usage: hot_mesh3 ...\n"), hot::Error);
  EXPECT_THROW(parse_mesh3_output("{\"vertices\": 485, \"tetrahedra\": \n"), hot::Error);
  EXPECT_THROW(parse_mesh3_output("{\"vertices\": 485, \"tetrahedra\": 2113, \"seconds_mesh\": 0.1}\n"), hot::Error);
  EXPECT_THROW(
      parse_mesh3_output("{\"vertices\": \"many\", \"tetrahedra\": 1, \"seconds_mesh\": 0, \"seconds_optimize\": 0}"),
      hot::Error);
}

TEST(Mesh3Output, ArgumentsPassedAsTheyAre) {
  hot::experiments::Mesh3Request r;
  r.size = 0.25;
  r.optimize = "odt+exude";
  r.output = "/tmp/it's here; rm -rf x.mesh";  // no shell: nothing in an argument is interpreted
  const std::vector<std::string> argv = hot::experiments::mesh3_arguments("/opt/hot_mesh3", r);
  ASSERT_GE(argv.size(), 3u);
  EXPECT_EQ(argv.front(), "/opt/hot_mesh3");
  EXPECT_EQ(argv.back(), r.output);
  const auto at = [&](const std::string& flag) {
    for (size_t i = 0; i + 1 < argv.size(); ++i)
      if (argv[i] == flag) return argv[i + 1];
    return std::string();
  };
  EXPECT_EQ(at("--size"), "0.25");
  EXPECT_EQ(at("--optimize"), "odt+exude");
}

TEST(TetQuality, CornerAndRegularTetrahedra) {
  // The corner tet 0, e1, e2, e3 has its circumcentre (.5, .5, .5) outside (barycentric coordinate -0.5 at the
  // origin); a regular tet is in-centred.
  hot::Mesh corner = single_tet({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1});
  nlohmann::ordered_json row;
  hot::experiments::add_tet_quality(row, corner);
  EXPECT_EQ(row["vertices"], 4);
  EXPECT_EQ(row["tetrahedra"], 1);
  EXPECT_EQ(row["outcentered"], 1);
  EXPECT_EQ(row["outcentered_interior"], 0);  // every vertex is on the boundary
  EXPECT_EQ(row["negative_dual_edges"], 0);
  EXPECT_NEAR(row["min_dihedral"].get<double>(), deg(std::acos(1 / std::sqrt(3.0))), 1e-9);
  EXPECT_NEAR(row["max_dihedral"].get<double>(), 90.0, 1e-9);
  EXPECT_EQ(row["slivers"], 0);
  // Column order is the documented one.
  std::vector<std::string> keys;
  for (const auto& [k, v] : row.items()) keys.push_back(k);
  const std::vector<std::string> expected = {
      "vertices",      "tetrahedra",        "outcentered",  "outcentered_interior", "negative_dual_edges",
      "min_dual_edge", "far_circumcenters", "min_dihedral", "max_dihedral",         "slivers"};
  EXPECT_EQ(keys, expected);

  nlohmann::ordered_json reg;
  hot::experiments::add_tet_quality(reg, single_tet({1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1}));
  EXPECT_EQ(reg["outcentered"], 0);
  EXPECT_EQ(reg["far_circumcenters"], 0);
  EXPECT_NEAR(reg["min_dihedral"].get<double>(), 70.528779365509308, 1e-9);
}

// Circumcentre of a tet by Cramer's rule on 2 (p_a - p_0) . c = |p_a|^2 - |p_0|^2, then its smallest barycentric
// coordinate (sub-volume ratios): written here, not taken from the library.
double min_barycentric_of_circumcenter(const double* p) {
  double A[3][3], b[3];
  for (int a = 1; a < 4; ++a) {
    double n0 = 0, na = 0;
    for (int c = 0; c < 3; ++c)
      A[a - 1][c] = 2 * (p[3 * a + c] - p[c]), n0 += p[c] * p[c], na += p[3 * a + c] * p[3 * a + c];
    b[a - 1] = na - n0;
  }
  auto det3 = [](const double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const double D = det3(A);
  double cc[3];
  for (int k = 0; k < 3; ++k) {
    double M[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M[r][c] = c == k ? b[r] : A[r][c];
    cc[k] = det3(M) / D;
  }
  auto vol = [&](const double* q0, const double* q1, const double* q2, const double* q3) {
    double M[3][3];
    for (int c = 0; c < 3; ++c) M[0][c] = q1[c] - q0[c], M[1][c] = q2[c] - q0[c], M[2][c] = q3[c] - q0[c];
    return det3(M);
  };
  const double total = vol(p, p + 3, p + 6, p + 9);
  const double* q[4] = {p, p + 3, p + 6, p + 9};
  double lo = 1e300;
  for (int a = 0; a < 4; ++a) {
    const double* r[4] = {q[0], q[1], q[2], q[3]};
    r[a] = cc;
    lo = std::min(lo, vol(r[0], r[1], r[2], r[3]) / total);
  }
  return lo;
}

TEST(TetQuality, CountsMatchAnIndependentCountOnADelaunayMesh) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x;
  for (int i = 0; i < 300; ++i)
    for (int c = 0; c < 3; ++c) x.push_back(u(rng));
  hot::Mesh m = hot::regular_triangulation(3, x, {}).mesh;
  hot::orient_positively(m);
  // Boundary vertices: those of faces with one tetrahedron.
  std::map<std::array<int, 3>, int> faces;
  for (int t = 0; t < m.num_simplices(); ++t)
    for (int a = 0; a < 4; ++a) {
      std::array<int, 3> f;
      int k = 0;
      for (int b = 0; b < 4; ++b)
        if (b != a) f[size_t(k++)] = m.simplex(t)[b];
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  std::vector<char> on_boundary(size_t(m.num_vertices()), 0);
  for (const auto& [f, count] : faces)
    if (count == 1)
      for (int v : f) on_boundary[size_t(v)] = 1;
  int outcentred = 0, interior = 0;
  for (int t = 0; t < m.num_simplices(); ++t) {
    double p[12];
    for (int a = 0; a < 4; ++a)
      for (int c = 0; c < 3; ++c) p[3 * a + c] = m.point(m.simplex(t)[a])[c];
    if (min_barycentric_of_circumcenter(p) < -1e-12) {
      ++outcentred;
      bool touches = false;
      for (int a = 0; a < 4; ++a) touches = touches || on_boundary[size_t(m.simplex(t)[a])];
      interior += !touches;
    }
  }
  ASSERT_GT(interior, 0);  // the test means something
  nlohmann::ordered_json row;
  hot::experiments::add_tet_quality(row, m);
  EXPECT_EQ(row["tetrahedra"], m.num_simplices());
  EXPECT_EQ(row["outcentered"], outcentred);
  EXPECT_EQ(row["outcentered_interior"], interior);
  EXPECT_EQ(row["negative_dual_edges"], 0);  // Delaunay: every interior Voronoi edge has a non-negative length
  EXPECT_GE(row["min_dual_edge"].get<double>(), 0.0);
  const auto all = hot::dihedral_angles_degrees(m);
  EXPECT_DOUBLE_EQ(row["min_dihedral"].get<double>(), *std::min_element(all.begin(), all.end()));
  EXPECT_DOUBLE_EQ(row["max_dihedral"].get<double>(), *std::max_element(all.begin(), all.end()));
}

TEST(ReadTetMesh, DropsUnreferencedVerticesAndOrients) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hot_experiments3d_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "two.mesh").string();
  {
    std::ofstream f(path);
    // vertex 2 (10,10,10) is unreferenced; the tet is negatively oriented (0 1 3 4 with e2 and e1 swapped).
    f << "MeshVersionFormatted 1\nDimension 3\nVertices\n5\n0 0 0 1\n0 1 0 1\n10 10 10 1\n1 0 0 1\n0 0 1 1\n"
         "Tetrahedra\n1\n1 2 4 5 1\nEnd\n";
  }
  std::filesystem::remove(dir / "two.sol");
  const hot::Mesh m = hot::experiments::read_tet_mesh(path);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_simplices(), 1);
  ASSERT_EQ(m.weights.size(), 4u);
  double pts[12];
  for (int a = 0; a < 4; ++a)
    for (int c = 0; c < 3; ++c) pts[3 * a + c] = m.point(m.simplex(0)[a])[c];
  const double ux = pts[3] - pts[0], uy = pts[4] - pts[1], uz = pts[5] - pts[2];
  const double vx = pts[6] - pts[0], vy = pts[7] - pts[1], vz = pts[8] - pts[2];
  const double wx = pts[9] - pts[0], wy = pts[10] - pts[1], wz = pts[11] - pts[2];
  const double det = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
  EXPECT_GT(det, 0);
  for (int i = 0; i < 4; ++i) EXPECT_LT(m.point(i)[0], 5.0);  // the far vertex is gone
}

TEST(SnapToSphere, MovesOnlyNearVertices) {
  std::vector<double> x = {0, 0, 1 + 1e-7, 0.5, 0, 0, 0, 2, 0};
  EXPECT_EQ(hot::experiments::snap_to_unit_sphere(x), 1);
  EXPECT_DOUBLE_EQ(x[2], 1.0);
  EXPECT_DOUBLE_EQ(x[3], 0.5);
  EXPECT_DOUBLE_EQ(x[7], 2.0);
}

TEST(Histogram, OneLinePerSeries) {
  const std::string svg = hot::experiments::dihedral_histogram_svg({{"a<b", {10, 20, 70}}, {"c", {90}}}, "t & u");
  // a standalone SVG document: the XML declaration, then the <svg> root element on the next line
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(svg.find("<svg"), svg.find('\n') + 1);
  size_t lines = 0;  // one curve (path) per series: markers are off
  for (size_t p = svg.find("<path d=\"M"); p != std::string::npos; p = svg.find("<path d=\"M", p + 1)) ++lines;
  EXPECT_EQ(lines, 2u);
  EXPECT_NE(svg.find("a&lt;b"), std::string::npos);
  EXPECT_NE(svg.find("t &amp; u"), std::string::npos);
}

}  // namespace
