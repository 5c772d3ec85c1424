// Domains: polygons with holes (programmatic; their files: tests/io/domain_files_test.cpp), closed triangle
// surfaces, the factory.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "hot/cgal/domain.hpp"
#include "../../src/core/domain/sampling.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "test_meshes.hpp"
#include "test_support.hpp"
#include "hot/core/mesh.hpp"

namespace fs = std::filesystem;
using hot::Domain;
using hot::GeometryError;
using hot::InputError;

namespace {

using hot_test::TempDir;

std::string fixture(const std::string& name) { return std::string(HOT_SOURCE_DIR) + "/tests/data/domains/" + name; }

using hot_test::expect_error;

bool inside(const Domain& d, double x, double y) {
  const double p[2] = {x, y};
  return d.contains(p);
}

std::array<double, 2> project2(const Domain& d, double x, double y) {
  const double p[2] = {x, y};
  std::array<double, 2> q{};
  d.project_to_boundary(p, q.data());
  return q;
}

// The square [0,4]^2 with the square hole [1,3]^2 (hole listed clockwise, orientation does not matter).
std::unique_ptr<Domain> square_with_hole() {
  return hot::make_polygon_domain({{0, 0, 4, 0, 4, 4, 0, 4}, {1, 1, 1, 3, 3, 3, 3, 1}}, "square-with-hole");
}

// ---- polygons ------------------------------------------------------------------------------------------

TEST(PolygonDomain, SquareWithHoleQueries) {
  const auto d = square_with_hole();
  EXPECT_EQ(d->dim(), 2);
  EXPECT_EQ(d->name(), "square-with-hole");
  EXPECT_DOUBLE_EQ(d->volume(), 12.0);
  EXPECT_DOUBLE_EQ(d->boundary_measure(), 24.0);
  EXPECT_FALSE(d->is_convex());
  double lo[2], hi[2];
  d->bounding_box(lo, hi);
  EXPECT_EQ(lo[0], 0);
  EXPECT_EQ(lo[1], 0);
  EXPECT_EQ(hi[0], 4);
  EXPECT_EQ(hi[1], 4);

  EXPECT_TRUE(inside(*d, 0.5, 0.5));
  EXPECT_TRUE(inside(*d, 3.5, 2.0));
  EXPECT_FALSE(inside(*d, 2.0, 2.0));         // in the hole
  EXPECT_FALSE(inside(*d, 1.5, 2.9));         // in the hole
  EXPECT_TRUE(inside(*d, 1.0, 2.0));          // on the hole's boundary (closed domain)
  EXPECT_TRUE(inside(*d, 0.0, 0.0));          // outer corner
  EXPECT_TRUE(inside(*d, 4.0, 2.0));          // outer edge
  EXPECT_TRUE(inside(*d, 4.0 + 1e-13, 2.0));  // within the tolerance
  EXPECT_FALSE(inside(*d, 4.0 + 1e-9, 2.0));
  EXPECT_FALSE(inside(*d, -1.0, 2.0));
  EXPECT_FALSE(inside(*d, 2.0, 5.0));
  EXPECT_FALSE(inside(*d, 1.0 + 1e-9, 2.0));  // just inside the hole

  auto near = [](std::array<double, 2> q, double x, double y) {
    return std::abs(q[0] - x) < 1e-12 && std::abs(q[1] - y) < 1e-12;
  };
  EXPECT_TRUE(near(project2(*d, 0.4, 2.0), 0.0, 2.0));
  EXPECT_TRUE(near(project2(*d, 1.9, 2.0), 1.0, 2.0));  // from inside the hole
  EXPECT_TRUE(near(project2(*d, 2.0, 1.2), 2.0, 1.0));
  EXPECT_TRUE(near(project2(*d, 5.0, 6.0), 4.0, 4.0));  // from outside: the corner
  EXPECT_TRUE(near(project2(*d, -3.0, 2.5), 0.0, 2.5));
  EXPECT_TRUE(near(project2(*d, 2.0, 2.0), 1.0, 2.0) || near(project2(*d, 2.0, 2.0), 3.0, 2.0) ||
              near(project2(*d, 2.0, 2.0), 2.0, 1.0) || near(project2(*d, 2.0, 2.0), 2.0, 3.0));
}

TEST(PolygonDomain, ProjectionMatchesBruteForceOnAStar) {
  // a 40-pointed star: many segments, so the grid search is exercised
  std::vector<double> star;
  const int k = 80;
  for (int i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * i / k, r = i % 2 ? 0.4 : 1.0;
    star.insert(star.end(), {r * std::cos(a), r * std::sin(a)});
  }
  const auto d = hot::make_polygon_domain({star}, "star");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int t = 0; t < 500; ++t) {
    const double p[2] = {u(rng), u(rng)};
    double best = 1e300;
    bool odd = false;
    for (int i = 0; i < k; ++i) {
      const double* a = &star[size_t(2 * i)];
      const double* b = &star[size_t(2 * ((i + 1) % k))];
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      const double s = std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      best = std::min(best, std::hypot(a[0] + s * dx - p[0], a[1] + s * dy - p[1]));
      if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])) odd = !odd;
    }
    double q[2];
    d->project_to_boundary(p, q);
    EXPECT_NEAR(std::hypot(q[0] - p[0], q[1] - p[1]), best, 1e-12);
    EXPECT_EQ(d->contains(p), odd) << p[0] << " " << p[1];
  }
}

TEST(PolygonDomain, Convexity) {
  EXPECT_TRUE(hot::make_polygon_domain({{0, 0, 1, 0, 1, 1, 0, 1}}, "square")->is_convex());
  EXPECT_TRUE(hot::make_polygon_domain({{0, 0, 0, 1, 1, 1, 1, 0}}, "clockwise square")->is_convex());
  EXPECT_TRUE(hot::make_polygon_domain({{0, 0, 0.5, 0, 1, 0, 1, 1, 0, 1}}, "collinear vertex")->is_convex());
  EXPECT_FALSE(hot::make_polygon_domain({{0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2}}, "L")->is_convex());
  EXPECT_DOUBLE_EQ(hot::make_polygon_domain({{0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2}}, "L")->volume(), 3.0);
}

TEST(PolygonDomain, SeveralPiecesAndNestedIsland) {
  // square with a hole holding an island, plus a separate triangle: even-odd area 16 - 4 + 1 + 0.5
  const auto d = hot::make_polygon_domain({{0, 0, 4, 0, 4, 4, 0, 4},
                                           {1, 1, 3, 1, 3, 3, 1, 3},
                                           {1.5, 1.5, 2.5, 1.5, 2.5, 2.5, 1.5, 2.5},
                                           {5, 0, 6, 0, 5, 1}},
                                          "pieces");
  EXPECT_DOUBLE_EQ(d->volume(), 13.5);
  EXPECT_TRUE(inside(*d, 2, 2));
  EXPECT_FALSE(inside(*d, 1.2, 2));
  EXPECT_TRUE(inside(*d, 5.2, 0.2));
  EXPECT_FALSE(inside(*d, 4.5, 0.2));
}

TEST(PolygonDomain, SampleBoundaryPutsVerticesFirstThenEvenSpacing) {
  const auto d = square_with_hole();
  std::mt19937_64 rng(1);
  const auto pts = d->sample_boundary(48, rng);
  ASSERT_EQ(pts.size(), 96u);
  const double corners[8][2] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {1, 3}, {3, 3}, {3, 1}};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(pts[size_t(2 * i)], corners[i][0]);
    EXPECT_EQ(pts[size_t(2 * i + 1)], corners[i][1]);
  }
  // 48 points on a perimeter of 24: spacing 0.5 everywhere, every point on the boundary
  std::vector<std::pair<double, double>> sorted;
  for (size_t i = 0; i < pts.size(); i += 2) {
    const double q[2] = {pts[i], pts[i + 1]};
    double r[2];
    d->project_to_boundary(q, r);
    EXPECT_NEAR(std::hypot(r[0] - q[0], r[1] - q[1]), 0.0, 1e-12);
    // spacing: the nearest other sample is 0.5 away
    double nearest = 1e300;
    for (size_t j = 0; j < pts.size(); j += 2)
      if (j != i) nearest = std::min(nearest, std::hypot(pts[j] - q[0], pts[j + 1] - q[1]));
    EXPECT_NEAR(nearest, 0.5, 1e-12);
  }
  // fewer samples than vertices: the vertices all the same
  EXPECT_EQ(d->sample_boundary(3, rng).size(), 16u);
}

TEST(PolygonDomain, SampleDomainStaysOutOfTheHoleAndKeepsTheCorners) {
  const auto d = square_with_hole();
  const auto pts = hot::sample_domain(*d, 400, 7);
  ASSERT_EQ(pts.size(), 800u);
  for (size_t i = 0; i < pts.size(); i += 2) {
    EXPECT_TRUE(inside(*d, pts[i], pts[i + 1])) << pts[i] << " " << pts[i + 1];
    EXPECT_FALSE(pts[i] > 1 && pts[i] < 3 && pts[i + 1] > 1 && pts[i + 1] < 3) << pts[i] << " " << pts[i + 1];
  }
  const double corners[8][2] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {1, 3}, {3, 3}, {3, 1}};
  for (const auto& c : corners) {
    bool found = false;
    for (size_t i = 0; i < pts.size(); i += 2) found = found || (pts[i] == c[0] && pts[i + 1] == c[1]);
    EXPECT_TRUE(found) << "corner " << c[0] << " " << c[1];
  }
  EXPECT_EQ(hot::sample_domain(*d, 400, 7), pts);  // deterministic
}

TEST(PolygonDomain, ProgrammaticErrors) {
  expect_error<GeometryError>([] { hot::make_polygon_domain({}, "P"); }, {"P: ", "empty polygon"});
  expect_error<GeometryError>(
      [] {
        hot::make_polygon_domain({{0, 0, 1, 0}}, "P");
      },
      {"P: ", "2 vertices", "at least 3"});
  expect_error<GeometryError>([] { hot::make_polygon_domain({{0, 0, 1, 0, 2, 0}}, "P"); }, {"zero area", "collinear"});
  expect_error<GeometryError>(
      [] {
        hot::make_polygon_domain({{0, 0, 1, 0, 1, 0, 0, 1}}, "P");
      },
      {"duplicate consecutive vertices", "vertex 2 and vertex 3", "(1, 0)"});
  expect_error<GeometryError>(
      [] {
        hot::make_polygon_domain({{0, 0, 1, 1, 1, 0, 0, 1}}, "bowtie");
      },
      {"bowtie: ", "self-intersecting"});
  // a vertex touching another edge, and an edge folding back on the previous one
  expect_error<GeometryError>(
      [] {
        hot::make_polygon_domain({{0, 0, 2, 0, 2, 2, 1, 0, 0, 2}}, "P");
      },
      {"self-intersecting"});
  expect_error<GeometryError>([] { hot::make_polygon_domain({{0, 0, 2, 0, 1, 0, 1, 1}}, "P"); }, {"self-intersecting"});
  expect_error<GeometryError>(
      [] {
        hot::make_polygon_domain({{0, 0, 2, 0, 2, 2, 0, 2}, {1, 1, 3, 1, 3, 3, 1, 3}}, "P");
      },
      {"loops 1 and 2 cross or touch"});
  expect_error<GeometryError>(
      [] {
        hot::make_polygon_domain({{0, 0, 2, 0, 2, 2, 0, 2}, {0, 0, 1, 0.5, 0.5, 1}}, "P");
      },
      {"loops 1 and 2 cross or touch"});
  expect_error<GeometryError>([] { hot::make_polygon_domain({{0, 0, 1, 0, NAN, 1}}, "P"); }, {"non-finite"});
  // a repeated closing vertex is fine
  EXPECT_DOUBLE_EQ(hot::make_polygon_domain({{0, 0, 1, 0, 1, 1, 0, 1, 0, 0}}, "P")->volume(), 1.0);
}

TEST(PolygonDomain, NearlyCollinearButValidTriangleIsAccepted) {
  // exact predicates: a thin but genuine triangle is not a self-intersection
  const auto d = hot::make_polygon_domain({{0, 0, 1, 1e-9, 2, 0, 1, 1}}, "thin");
  EXPECT_NEAR(d->volume(), 1.0 - 1e-9, 1e-15);
  // while a vertex exactly on the opposite segment is refused
  expect_error<GeometryError>([] { hot::make_polygon_domain({{0, 0, 2, 2, 1, 1, 3, 0}}, "P"); }, {"self-intersecting"});
}

TEST(PolygonDomain, ManyVerticesStayFast) {
  // a 4096-gon with a 1024-gon hole: the O(n log n + k) sweep and the grid keep this quick
  std::vector<double> outer, inner;
  for (int i = 0; i < 4096; ++i)
    outer.insert(outer.end(), {std::cos(2 * std::numbers::pi * i / 4096), std::sin(2 * std::numbers::pi * i / 4096)});
  for (int i = 0; i < 1024; ++i)
    inner.insert(inner.end(),
                 {0.3 * std::cos(2 * std::numbers::pi * i / 1024), 0.3 * std::sin(2 * std::numbers::pi * i / 1024)});
  const auto d = hot::make_polygon_domain({outer, inner}, "ring");
  EXPECT_NEAR(d->volume(), std::numbers::pi * (1 - 0.09), 1e-5);
  const auto pts = hot::sample_domain(*d, 20000, 2);
  for (size_t i = 0; i < pts.size(); i += 2) {
    ASSERT_TRUE(inside(*d, pts[i], pts[i + 1]));
    ASSERT_GE(std::hypot(pts[i], pts[i + 1]), 0.3 * std::cos(std::numbers::pi / 1024) - 1e-12);
  }
}

TEST(PolygonDomain, ConstraintsFromAPolylineFile) {
  // --features for a polygon domain: a square inclusion inside the L-shape, 2 coordinates per point
  TempDir dir;
  hot::FeatureOptions f;
  f.curves_file = dir.write("inclusion.txt", "# a square\n5 0.1 0.1 0.3 0.1 0.3 0.3 0.1 0.3 0.1 0.1\n\n");
  const auto d = hot::make_domain("lshape", f);
  EXPECT_EQ(d->feature_curves().size(), 4u);  // its four sides, between its corners
  ASSERT_TRUE(d->has_regions());
  const double in[2] = {0.2, 0.2}, out[2] = {0.8, 0.2};
  EXPECT_NE(d->region_of(in), d->region_of(out));
  // added to a .poly's own
  const auto p = hot::make_domain(fixture("interface.poly"), f);
  EXPECT_EQ(p->feature_curves().size(), 8u + 4u);
  // errors: a file line without enough coordinates, a domain with built-in features
  f.curves_file = dir.write("short.txt", "3 0.1 0.1 0.2 0.2 0.3\n");
  expect_error<InputError>([&] { hot::make_domain("lshape", f); },
                           {"short.txt:1:", "expected 6 finite coordinates (2 per point), got 5"});
  expect_error<hot::Error>([&] { hot::make_domain("disk", f); },
                           {"feature polylines are for surface domains", "polygon domains"});
}

TEST(PolygonDomain, ConstraintErrors) {
  const std::vector<std::vector<double>> square = {{0, 0, 4, 0, 4, 4, 0, 4}};
  hot::PolygonFeatures outside;
  outside.curves = {{1, 1, 5, 1}};
  expect_error<GeometryError>([&] { hot::make_polygon_domain(square, "P", {}, outside); },
                              {"P: ", "feature curve 1", "outside the domain"});
  hot::PolygonFeatures crossing;
  crossing.curves = {{1, 1, 3, 3}, {1, 3, 3, 1}};
  expect_error<GeometryError>([&] { hot::make_polygon_domain(square, "P", {}, crossing); },
                              {"P: ", "meets", "other than at a shared vertex"});
  hot::PolygonFeatures tee;  // ends in the middle of a side, not at a polygon vertex
  tee.curves = {{2, 2, 2, 0}};
  expect_error<GeometryError>([&] { hot::make_polygon_domain(square, "P", {}, tee); },
                              {"P: ", "meets the segment of the boundary"});
  hot::PolygonFeatures notch;  // a chord of the L-shape's notch, outside
  notch.curves = {{2, 1, 1, 2}};
  expect_error<GeometryError>(
      [&] {
        hot::make_polygon_domain({{0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2}}, "L", {}, notch);
      },
      {"L: ", "runs outside the domain"});
  hot::PolygonFeatures point;
  point.points = {9, 9};
  expect_error<GeometryError>([&] { hot::make_polygon_domain(square, "P", {}, point); },
                              {"P: ", "fixed point 1", "outside"});
  // a closed constraint without corners stays one closed curve
  hot::PolygonFeatures circle;
  for (int k = 0; k <= 100; ++k)
    circle.curves.resize(1),
        circle.curves[0].insert(circle.curves[0].end(), {2 + std::cos(2 * std::numbers::pi * (k % 100) / 100),
                                                         2 + std::sin(2 * std::numbers::pi * (k % 100) / 100)});
  const auto d = hot::make_polygon_domain(square, "P", {}, circle);
  ASSERT_EQ(d->feature_curves().size(), 1u);
  EXPECT_TRUE(hot::FeatureCurves(2, d->feature_curves()).closed(0));
  EXPECT_EQ(d->corners().size(), 8u);
}

TEST(MakeDomain, UnknownSpecsListTheOptions) {
  expect_error<hot::Error>([] { hot::make_domain("donut"); }, {"unknown domain 'donut'", "disk", ".poly", ".off"});
  expect_error<InputError>([] { hot::make_domain("shape.svg"); }, {"shape.svg", "'.svg'", ".xy", ".stl"});
  EXPECT_EQ(hot::make_domain("disk")->name(), "disk");
  const auto l = hot::make_domain("lshape");
  EXPECT_EQ(l->name(), "lshape");
  EXPECT_NEAR(l->volume(), 0.75, 1e-15);
  const double inside[2] = {0.25, 0.75}, notch[2] = {0.75, 0.75};
  EXPECT_TRUE(l->contains(inside));
  EXPECT_FALSE(l->contains(notch));
}

// ---- surfaces ------------------------------------------------------------------------------------------

struct Soup {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
};

// Cube [lo,hi]^3 as 12 triangles oriented outward (or inward).
Soup cube(double lo = -1, double hi = 1, bool outward = true) {
  Soup s;
  for (int i = 0; i < 8; ++i) s.v.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.f.push_back({q[0], q[1], q[2]});
    s.f.push_back({q[0], q[2], q[3]});
  }
  if (!outward)
    for (auto& t : s.f) std::swap(t[1], t[2]);
  return s;
}

// The box [x0, x1] x [y0, y1] x [z0, z1], as cube() orders it.
Soup box(double x0, double x1, double y0, double y1, double z0, double z1) {
  Soup s = cube(0, 1);
  for (auto& v : s.v) v = {v[0] == 0 ? x0 : x1, v[1] == 0 ? y0 : y1, v[2] == 0 ? z0 : z1};
  return s;
}

Soup merge(Soup a, const Soup& b) {
  const int off = int(a.v.size());
  a.v.insert(a.v.end(), b.v.begin(), b.v.end());
  for (auto t : b.f) a.f.push_back({t[0] + off, t[1] + off, t[2] + off});
  return a;
}

std::string off_text(const Soup& s) {
  std::string out = "OFF\n" + std::to_string(s.v.size()) + " " + std::to_string(s.f.size()) + " 0\n";
  for (const auto& p : s.v)
    out += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  for (const auto& t : s.f)
    out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return out;
}

hot::Mesh to_mesh(const Soup& s) {
  hot::Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  for (const auto& p : s.v) m.positions.insert(m.positions.end(), p.begin(), p.end());
  for (const auto& t : s.f) m.simplices.insert(m.simplices.end(), t.begin(), t.end());
  m.weights.assign(s.v.size(), 0.0);
  return m;
}

bool inside3(const Domain& d, double x, double y, double z) {
  const double p[3] = {x, y, z};
  return d.contains(p);
}

// Domains too large or too small for doubles are refused by their size, not by a consequence of it (an area that
// overflowed to "no region", an energy that overflowed to "simplex 0 is degenerate"): squares of side 1e300,
// 1e150 and 1e-300 (.poly and arrays) and a cube of side 1e80; sides 1e-12 and 1e12 are meshed.
TEST(PolygonDomain, DomainsBeyondDoublesAreRefusedBySize) {
  for (const double s : {1e300, 1e150, 1e-300, 1e-60}) {
    expect_error<GeometryError>(
        [s] {
          hot::make_polygon_domain({{0, 0, s, 0, s, s, 0, s}}, "P");
        },
        {"P: ", "the domain spans", "1e-50 to 1e+50 across"});
    TempDir dir;
    std::ostringstream poly;
    poly.precision(17);
    poly << "4 2 0 0\n1 0 0\n2 " << s << " 0\n3 " << s << " " << s << "\n4 0 " << s
         << "\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n";
    const std::string path = dir.write("big.poly", poly.str());
    expect_error<InputError>([&] { hot::make_domain(path); }, {"big.poly:1", "the domain spans"});
  }
  for (const double s : {1e-12, 1e12}) EXPECT_NO_THROW(hot::make_polygon_domain({{0, 0, s, 0, s, s, 0, s}}, "P")) << s;
  expect_error<GeometryError>([] { hot::make_surface_domain(to_mesh(cube(0, 1e80)), "C"); },
                              {"C: ", "the domain spans"});
}

TEST(SurfaceDomain, ClosedCubeFromOff) {
  TempDir dir;
  const std::string path = dir.write("cube.off", off_text(cube()));
  const auto d = hot::make_domain(path);
  EXPECT_EQ(d->dim(), 3);
  EXPECT_EQ(d->name(), path);
  EXPECT_NEAR(d->volume(), 8.0, 1e-12);
  EXPECT_NEAR(d->boundary_measure(), 24.0, 1e-12);
  EXPECT_TRUE(d->is_convex());
  double lo[3], hi[3];
  d->bounding_box(lo, hi);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(lo[i], -1);
    EXPECT_EQ(hi[i], 1);
  }

  EXPECT_TRUE(inside3(*d, 0, 0, 0));
  EXPECT_TRUE(inside3(*d, 0.99, -0.5, 0.3));
  EXPECT_TRUE(inside3(*d, 1, 0.2, 0.1));  // on a face
  EXPECT_TRUE(inside3(*d, 1, 1, 1));      // a corner
  EXPECT_TRUE(inside3(*d, 0, 0, 0.0));    // the ray from the centre runs through edges / vertices
  EXPECT_TRUE(inside3(*d, 1 + 1e-13, 0, 0));
  EXPECT_FALSE(inside3(*d, 1.01, 0, 0));
  EXPECT_FALSE(inside3(*d, 0, 0, -1.5));
  EXPECT_FALSE(inside3(*d, 3, 3, 3));

  auto proj = [&](double x, double y, double z) {
    const double p[3] = {x, y, z};
    std::array<double, 3> q{};
    d->project_to_boundary(p, q.data());
    return q;
  };
  auto near = [](std::array<double, 3> a, double x, double y, double z) {
    return std::abs(a[0] - x) < 1e-12 && std::abs(a[1] - y) < 1e-12 && std::abs(a[2] - z) < 1e-12;
  };
  EXPECT_TRUE(near(proj(0.5, 0.1, 0.2), 1, 0.1, 0.2));
  EXPECT_TRUE(near(proj(3, 0.1, 0.2), 1, 0.1, 0.2));
  EXPECT_TRUE(near(proj(0.1, -0.2, -0.9), 0.1, -0.2, -1));
  EXPECT_TRUE(near(proj(5, 5, 5), 1, 1, 1));
}

// Thin features: a 10 x 10 x 0.5 slab is a wall 0.5 thick wherever h is above that (on its two large faces;
// across its width, 10, it is not thin), the samples' sizes the thickness (the opposite sample is at most 30
// degrees off the normal: up to 0.5 / cos 30); a 2-cube is thin only for h > 2, and never across its convex
// edges (a sample's neighbour on the adjacent face is not "opposite").
TEST(SurfaceDomain, ThinFeatureSizesAreTheWallThickness) {
  const auto slab = hot::make_surface_domain(to_mesh(box(0, 10, 0, 10, 0, 0.5)), "slab");
  const std::vector<double> thin = slab->thin_feature_sizes(2.0);
  ASSERT_FALSE(thin.empty());
  ASSERT_EQ(thin.size() % 4, 0u);
  int on_large_faces = 0;
  for (size_t k = 0; k < thin.size(); k += 4) {
    EXPECT_GE(thin[k + 3], 0.5 - 1e-12);
    EXPECT_LE(thin[k + 3], 0.5 / std::cos(M_PI / 6) + 1e-12);
    on_large_faces += thin[k + 2] == 0 || thin[k + 2] == 0.5;
  }
  EXPECT_GT(on_large_faces, int(thin.size() / 4) * 9 / 10);
  EXPECT_TRUE(slab->thin_feature_sizes(0.4).empty());  // thicker than h everywhere
  const auto cube2 = hot::make_surface_domain(to_mesh(cube()), "cube");
  EXPECT_TRUE(cube2->thin_feature_sizes(1.5).empty());
  const std::vector<double> across = cube2->thin_feature_sizes(3.0);
  ASSERT_FALSE(across.empty());
  for (size_t k = 0; k < across.size(); k += 4) EXPECT_GE(across[k + 3], 2.0 - 1e-12);
}

TEST(SurfaceDomain, InwardCubeIsFlipped) {
  const auto d = hot::make_surface_domain(to_mesh(cube(-1, 1, false)), "inward");
  EXPECT_NEAR(d->volume(), 8.0, 1e-12);
  EXPECT_TRUE(d->is_convex());
}

TEST(SurfaceDomain, NonFiniteProjectionIsRefusedNotASignal) {
  // CGAL's exact fallback converts the query to a GMP rational, which raises SIGFPE on NaN (seen in an
  // optimiser line search): the domain refuses a non-finite point with GeometryError instead.
  const auto d = hot::make_surface_domain(to_mesh(cube()), "cube");
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const double bad[2][3] = {{nan, 0, 0}, {0, inf, 0}};
  double out[3];
  for (const auto& x : bad) {
    EXPECT_THROW(d->project_to_boundary(x, out), hot::GeometryError);
    EXPECT_THROW(d->project_to_boundary_patch(x, out), hot::GeometryError);
    EXPECT_THROW(d->project_to_patch(0, x, out), hot::GeometryError);
  }
  const double good[3] = {0.5, 0.1, 0.2};
  EXPECT_NO_THROW(d->project_to_patch(0, good, out));
}

// Sample elimination (detail::eliminate_samples): exactly the count asked, evenly spread (no two points close,
// its largest empty disk well below that of the same number of random points), clear of fixed points.
TEST(SampleElimination, ExactCountNoGapsAndRoomForTheFixedPoints) {
  const int keep = 400, m = 6 * keep;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> candidates;
  for (int i = 0; i < 2 * m; ++i) candidates.push_back(u(rng));
  const double r_max = std::sqrt(1.0 / (2 * std::sqrt(3.0) * keep));
  auto largest_gap = [](const std::vector<double>& pts) {  // over a 60 x 60 grid of the square's inside
    double worst = 0;
    for (int a = 1; a < 60; ++a)
      for (int b = 1; b < 60; ++b) {
        double best = 1e300;
        for (size_t k = 0; k < pts.size(); k += 2)
          best = std::min(best, std::hypot(pts[k] - a / 60.0, pts[k + 1] - b / 60.0));
        worst = std::max(worst, best);
      }
    return worst;
  };
  const std::vector<int> kept = hot::detail::eliminate_samples(candidates, {}, 2, keep, r_max);
  ASSERT_EQ(int(kept.size()), keep);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  std::vector<double> pts, random(candidates.begin(), candidates.begin() + 2 * keep);
  for (int i : kept) pts.insert(pts.end(), {candidates[size_t(2 * i)], candidates[size_t(2 * i + 1)]});
  double closest = 1e300;
  for (size_t i = 0; i < pts.size(); i += 2)
    for (size_t j = i + 2; j < pts.size(); j += 2)
      closest = std::min(closest, std::hypot(pts[i] - pts[j], pts[i + 1] - pts[j + 1]));
  const double gap = largest_gap(pts), random_gap = largest_gap(random);
  // (measured: closest pair 1.45 r_max, largest gap 1.8 r_max against 2.8 r_max for random points; a Python
  // re-implementation of Yuksel's algorithm gives the same)
  EXPECT_GT(closest, 1.2 * r_max) << "closest pair";
  EXPECT_LT(gap, 2.0 * r_max);
  EXPECT_LT(gap, 0.7 * random_gap) << "random points leave larger holes";
  // fixed points along y = 0.5 (spaced 2 r_max): the kept candidates keep clear of them
  std::vector<double> fixed;
  for (double x = 0; x <= 1; x += 2 * r_max) fixed.insert(fixed.end(), {x, 0.5});
  const std::vector<int> around =
      hot::detail::eliminate_samples(candidates, fixed, 2, keep - int(fixed.size() / 2), r_max);
  ASSERT_EQ(around.size(), size_t(keep) - fixed.size() / 2);
  double to_fixed = 1e300;
  for (int i : around)
    for (size_t k = 0; k < fixed.size(); k += 2)
      to_fixed = std::min(
          to_fixed, std::hypot(candidates[size_t(2 * i)] - fixed[k], candidates[size_t(2 * i + 1)] - fixed[k + 1]));
  EXPECT_GT(to_fixed, 0.5 * r_max);
  // degenerate asks
  EXPECT_EQ(hot::detail::eliminate_samples(candidates, {}, 2, m + 5, r_max).size(), size_t(m));
  EXPECT_TRUE(hot::detail::eliminate_samples(candidates, {}, 2, 0, r_max).empty());
}

// A blade's edge is a thin feature along its whole length: the prism over the triangle (0, 0), (10, 0), (0, 0.8),
// 4 high, its faces meeting at 4.6 degrees along x = 10. At h = 1 every point of that edge has a thin-feature
// sample within h / 10 whose size is the blade's thickness there (below 0.02); the walls' samples alone, whose
// 30-degree cones find no partner that near the edge, leave it at the full size.
TEST(SurfaceDomain, ABladesEdgeIsAThinFeature) {
  const auto blade = hot::make_surface_domain(hot_test::blade_prism(), "blade");
  const std::vector<double> thin = blade->thin_feature_sizes(1.0);
  for (double z = 0.25; z < 4; z += 0.5) {
    double nearest = 1e300, size = 0;
    for (size_t k = 0; k + 4 <= thin.size(); k += 4) {
      const double d = std::hypot(thin[k] - 10, thin[k + 1], thin[k + 2] - z);
      if (d < nearest) nearest = d, size = thin[k + 3];
    }
    EXPECT_LT(nearest, 0.1) << "z = " << z;
    EXPECT_LT(size, 0.02) << "z = " << z;
  }
}

// A soup with triangles facing either way is oriented by the regions it bounds, and says so.
TEST(SurfaceDomain, MixedOrientationsAreTurnedOutward) {
  Soup flipped = cube();
  std::swap(flipped.f[3][1], flipped.f[3][2]);
  std::swap(flipped.f[8][1], flipped.f[8][2]);
  const auto d = hot::make_surface_domain(to_mesh(flipped), "flipped");
  EXPECT_NEAR(d->volume(), 8.0, 1e-12);
  EXPECT_TRUE(inside3(*d, 0.5, 0.5, 0.5));
  EXPECT_FALSE(inside3(*d, 1.5, 0, 0));
  ASSERT_EQ(d->notes().size(), 1u);
  EXPECT_NE(d->notes()[0].find("oriented 2 triangles the other way round"), std::string::npos) << d->notes()[0];
  // all inward: the same domain
  const auto inward = hot::make_surface_domain(to_mesh(cube(-1, 1, false)), "inward");
  EXPECT_NEAR(inward->volume(), 8.0, 1e-12);
}

// Two boxes sharing a face (a Gmsh fragment; here the face twice, once from each box: one copy is dropped) are
// two volumes: the tetrahedra's refs, one inside test each.
TEST(SurfaceDomain, TouchingVolumesAreRegions) {
  const Soup two = merge(box(0, 1, 0, 1, 0, 1), box(1, 3, 0, 1, 0, 1));
  const auto d = hot::make_surface_domain(to_mesh(two), "two");
  EXPECT_NEAR(d->volume(), 3.0, 1e-12);
  EXPECT_NEAR(d->boundary_measure(), 2 * 3.0 + 2 * 3.0 + 2 * 1.0, 1e-12);  // the shared face is inside
  EXPECT_TRUE(d->has_regions());
  const double a[3] = {0.5, 0.5, 0.5}, b[3] = {2.5, 0.5, 0.5}, out[3] = {4, 0.5, 0.5};
  EXPECT_EQ(d->region_of(a), 1);
  EXPECT_EQ(d->region_of(b), 2);
  EXPECT_EQ(d->region_of(out), 0);
  EXPECT_TRUE(inside3(*d, 1.0, 0.5, 0.5));  // on the shared face: inside the domain
  bool said = false;
  for (const std::string& note : d->notes()) said = said || note.find("2 volumes") != std::string::npos;
  EXPECT_TRUE(said);
  // a single volume: every tetrahedron in volume 1
  const auto one = hot::make_surface_domain(to_mesh(cube()), "one");
  EXPECT_EQ(one->region_of(a), 1);
}

TEST(SurfaceDomain, CavityByEvenOdd) {
  const auto d = hot::make_surface_domain(to_mesh(merge(cube(-2, 2), cube(-1, 1))), "shell");
  EXPECT_NEAR(d->volume(), 64.0 - 8.0, 1e-12);
  EXPECT_NEAR(d->boundary_measure(), 96.0 + 24.0, 1e-12);
  EXPECT_FALSE(d->is_convex());
  EXPECT_FALSE(inside3(*d, 0, 0, 0));
  EXPECT_TRUE(inside3(*d, 1.5, 0, 0));
  EXPECT_TRUE(inside3(*d, 1, 0.5, 0.5));
  // two separate cubes
  const auto two = hot::make_surface_domain(to_mesh(merge(cube(0, 1), cube(2, 3))), "two");
  EXPECT_NEAR(two->volume(), 2.0, 1e-12);
  EXPECT_FALSE(inside3(*two, 1.5, 0.5, 0.5));
}

// The winding number of a closed triangle soup about p (Van Oosterom & Strackee's solid angles): 1 inside a
// closed outward surface, 0 outside (2 inside two nested ones); an independent inside test, without rays or a
// grid.
double winding_number(const Soup& s, const double* p) {
  double sum = 0;
  for (const auto& t : s.f) {
    double a[3], b[3], c[3];
    for (int k = 0; k < 3; ++k)
      a[k] = s.v[size_t(t[0])][size_t(k)] - p[k], b[k] = s.v[size_t(t[1])][size_t(k)] - p[k],
      c[k] = s.v[size_t(t[2])][size_t(k)] - p[k];
    const auto dot = [](const double* u, const double* v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
    const double la = std::sqrt(dot(a, a)), lb = std::sqrt(dot(b, b)), lc = std::sqrt(dot(c, c));
    const double det =
        a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    sum += 2 * std::atan2(det, la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb);
  }
  return sum / (4 * std::numbers::pi);
}

// An oblique rotation, so that no face of a box is parallel to the domain's grid.
Soup rotated(Soup s) {
  const double a = 0.37, b = 0.91, c = 1.23;
  const double R[3][3] = {
      {std::cos(a) * std::cos(b), std::cos(a) * std::sin(b) * std::sin(c) - std::sin(a) * std::cos(c),
       std::cos(a) * std::sin(b) * std::cos(c) + std::sin(a) * std::sin(c)},
      {std::sin(a) * std::cos(b), std::sin(a) * std::sin(b) * std::sin(c) + std::cos(a) * std::cos(c),
       std::sin(a) * std::sin(b) * std::cos(c) - std::cos(a) * std::sin(c)},
      {-std::sin(b), std::cos(b) * std::sin(c), std::cos(b) * std::cos(c)}};
  for (auto& v : s.v) {
    const std::array<double, 3> p = v;
    for (int i = 0; i < 3; ++i) v[size_t(i)] = R[i][0] * p[0] + R[i][1] * p[1] + R[i][2] * p[2];
  }
  return s;
}

// contains() near the surface (where the grid's surface cells answer from the triangles near the point, or the
// exact ray query) agrees with the winding number: points on random triangles, pushed off by 1e-7 to 3e-2 of
// the diagonal, in and out. The soups: a rotated shell (cube with a cubic cavity), two rotated touching boxes
// (the shared face an interface inside the domain), and CGAL's elephant when the demo data is there.
TEST(SurfaceDomain, ContainsAgreesWithTheWindingNumberNearTheSurface) {
  std::vector<std::pair<std::string, Soup>> soups = {
      {"shell", rotated(merge(cube(-2, 2), cube(-1, 1)))},
      {"touching", rotated(merge(box(0, 1, 0, 1, 0, 1), box(1, 3, 0, 1, 0, 1)))}};
  const std::string elephant = HOT_SOURCE_DIR "/data/external/data/meshes/elephant.off";
  if (fs::exists(elephant)) {  // a plain triangle OFF
    std::ifstream in(elephant);
    std::string magic;
    size_t nv = 0, nf = 0, ne = 0;
    in >> magic >> nv >> nf >> ne;
    Soup s;
    s.v.resize(nv);
    for (auto& p : s.v) in >> p[0] >> p[1] >> p[2];
    for (size_t i = 0, k = 0; i < nf && in >> k; ++i)
      s.f.push_back({}), in >> s.f.back()[0] >> s.f.back()[1] >> s.f.back()[2];
    if (in) soups.emplace_back("elephant", s);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (const auto& [name, soup] : soups) {
    const auto d = hot::make_surface_domain(to_mesh(soup), name);
    double lo[3], hi[3];
    d->bounding_box(lo, hi);
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    int wrong = 0, in = 0;
    const int count = 20000;
    for (int k = 0; k < count; ++k) {
      const auto& t = soup.f[size_t(rng() % soup.f.size())];
      double r = u(rng), q = u(rng);
      if (r + q > 1) r = 1 - r, q = 1 - q;
      double dir[3] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      const double off = diag * std::pow(10.0, -7 + 5.5 * u(rng));
      double p[3];
      for (int c = 0; c < 3; ++c)
        p[c] = soup.v[size_t(t[0])][size_t(c)] +
               r * (soup.v[size_t(t[1])][size_t(c)] - soup.v[size_t(t[0])][size_t(c)]) +
               q * (soup.v[size_t(t[2])][size_t(c)] - soup.v[size_t(t[0])][size_t(c)]) + off * dir[c] / len;
      const bool expected = std::lround(winding_number(soup, p)) % 2 != 0;  // even-odd, as the domain nests
      in += expected;
      if (d->contains(p) != expected) ++wrong;
    }
    EXPECT_EQ(wrong, 0) << name << ": " << wrong << " of " << count << " points";
    EXPECT_GT(in, count / 5) << name;  // both sides are tested
    EXPECT_LT(in, count * 4 / 5) << name;
  }
}

TEST(SurfaceDomain, Errors) {
  TempDir dir;
  Soup open = cube();
  open.f.pop_back();
  const std::string open_path = dir.write("open.off", off_text(open));
  expect_error<GeometryError>([&] { hot::make_domain(open_path); },
                              {open_path + ": the surface is open: 3 boundary edges (e.g. between vertices"});

  Soup fin = cube();
  fin.v.push_back({0, -3, -3});
  fin.f.push_back({0, 1, 8});  // a third triangle at the edge 0-1: a flap, open at its other two edges
  const std::string fin_path = dir.write("fin.off", off_text(fin));
  expect_error<GeometryError>([&] { hot::make_domain(fin_path); },
                              {fin_path + ": the surface is open: 2 boundary edges"});

  // two boxes touching along an edge only: the volume's boundary has four triangles at it
  Soup edge = merge(box(0, 1, 0, 1, 0, 1), box(1, 2, 1, 2, 0, 1));
  expect_error<GeometryError>([&] { hot::make_surface_domain(to_mesh(edge), "edge"); },
                              {"edge: non-manifold edge between vertices", "4 triangles"});

  // two cubes sharing one corner vertex: every edge fine, the vertex pinches
  Soup pinch = cube(0, 1);
  const Soup other = cube(1, 2);
  const int off = int(pinch.v.size());
  pinch.v.insert(pinch.v.end(), other.v.begin(), other.v.end());
  for (auto t : other.f) {
    for (int& i : t) i = i == 0 ? 7 : i + off;  // the second cube's corner (1,1,1) is the first's vertex 7
    pinch.f.push_back(t);
  }
  expect_error<GeometryError>([&] { hot::make_surface_domain(to_mesh(pinch), "pinch"); },
                              {"pinch: non-manifold vertex 7"});

  expect_error<GeometryError>([&] { hot::make_surface_domain(to_mesh(merge(cube(0, 2), cube(1, 3))), "overlap"); },
                              {"overlap: the surface intersects itself"});

  Soup degenerate = cube();
  degenerate.v.push_back({0, 0, 0});
  degenerate.v.push_back({0.5, 0, 0});
  degenerate.v.push_back({1, 0, 0});
  degenerate.f.push_back({8, 9, 10});
  expect_error<GeometryError>([&] { hot::make_surface_domain(to_mesh(degenerate), "deg"); },
                              {"deg: triangle 12", "zero area"});

  expect_error<InputError>([&] { hot::make_domain(dir.file("missing.off")); }, {"missing.off"});
}

TEST(SurfaceDomain, StlSoupIsWelded) {
  TempDir dir;
  const Soup c = cube(0, 2);
  std::string stl = "solid cube\n";
  for (const auto& t : c.f) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int i : t)
      stl += "   vertex " + std::to_string(c.v[size_t(i)][0]) + " " + std::to_string(c.v[size_t(i)][1]) + " " +
             std::to_string(c.v[size_t(i)][2]) + "\n";
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid cube\n";
  const auto d = hot::make_domain(dir.write("cube.stl", stl));
  EXPECT_NEAR(d->volume(), 8.0, 1e-12);
  EXPECT_TRUE(inside3(*d, 1, 1, 1));
}

TEST(SurfaceDomain, PlyMeditAndBinaryStlCubes) {
  TempDir dir;
  const Soup c = cube(0, 2);
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : c.v)
    ply += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  for (const auto& t : c.f)
    ply += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  EXPECT_NEAR(hot::make_domain(dir.write("cube.ply", ply))->volume(), 8.0, 1e-12);

  std::string medit = "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n";
  for (const auto& p : c.v)
    medit += std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " 0\n";
  medit += "Triangles\n12\n";
  for (const auto& t : c.f)
    medit += std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + " 0\n";
  medit += "End\n";
  EXPECT_NEAR(hot::make_domain(dir.write("cube.mesh", medit))->volume(), 8.0, 1e-12);

  std::string stl(80, ' ');
  auto put = [&](const void* data, size_t n) { stl.append(static_cast<const char*>(data), n); };
  const std::uint32_t count = 12;
  put(&count, 4);
  for (const auto& t : c.f) {
    const float normal[3] = {0, 0, 0};
    put(normal, sizeof normal);
    for (int i : t) {
      const float v[3] = {float(c.v[size_t(i)][0]), float(c.v[size_t(i)][1]), float(c.v[size_t(i)][2])};
      put(v, sizeof v);
    }
    const std::uint16_t attr = 0;
    put(&attr, 2);
  }
  EXPECT_NEAR(hot::make_domain(dir.write("binary.stl", stl))->volume(), 8.0, 1e-12);
}

TEST(SurfaceDomain, ObjMessagesUseOneBasedVertices) {
  TempDir dir;
  Soup open = cube();
  open.f.pop_back();
  std::string obj;
  for (const auto& p : open.v)
    obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
  for (const auto& t : open.f)
    obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  const std::string path = dir.write("open.obj", obj);
  const std::string msg =
      expect_error<GeometryError>([&] { hot::make_domain(path); }, {path + ": the surface is open"});
  // the missing triangle of the cube is (1, 7, 5) 0-based: its edges are reported 1-based
  EXPECT_TRUE(msg.find("vertices 2 and 6") != std::string::npos || msg.find("vertices 2 and 8") != std::string::npos ||
              msg.find("vertices 6 and 8") != std::string::npos)
      << msg;
}

TEST(SurfaceDomain, TetMeshAndPlanarMesh) {
  hot::Mesh tet;
  tet.dim = 3;
  tet.ambient_dim = 3;
  tet.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  tet.simplices = {0, 2, 1, 3};  // negatively oriented: fine
  const auto d = hot::make_surface_domain(tet, "tet");
  EXPECT_NEAR(d->volume(), 1.0 / 6.0, 1e-15);
  EXPECT_TRUE(d->is_convex());
  EXPECT_TRUE(inside3(*d, 0.1, 0.1, 0.1));
  EXPECT_FALSE(inside3(*d, 0.5, 0.5, 0.5));

  // a planar OFF (z == 0): the polygon bounded by the mesh
  TempDir dir;
  const std::string path = dir.write("flat.off", "OFF\n4 2 0\n0 0 0\n2 0 0\n2 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  const auto p = hot::make_domain(path);
  EXPECT_EQ(p->dim(), 2);
  EXPECT_DOUBLE_EQ(p->volume(), 2.0);
}

TEST(SurfaceDomain, SamplesOnTheSurfaceWithCornersAndEdges) {
  const auto d = hot::make_surface_domain(to_mesh(cube()), "cube");
  std::mt19937_64 rng(5);
  const auto pts = d->sample_boundary(600, rng);
  ASSERT_EQ(pts.size(), 1800u);
  // the 8 corners first
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(std::abs(pts[size_t(3 * i + c)]), 1.0);
  int on_edges = 0;
  double min_gap = 1e300;
  for (size_t i = 0; i < pts.size(); i += 3) {
    double q[3];
    d->project_to_boundary(&pts[i], q);
    EXPECT_NEAR(std::hypot(q[0] - pts[i], q[1] - pts[i + 1], q[2] - pts[i + 2]), 0.0, 1e-12);
    int ones = 0;
    for (int c = 0; c < 3; ++c) ones += std::abs(std::abs(pts[i + size_t(c)]) - 1.0) < 1e-12;
    on_edges += ones >= 2;
    for (size_t j = i + 3; j < pts.size(); j += 3)
      min_gap = std::min(min_gap, std::hypot(pts[j] - pts[i], pts[j + 1] - pts[i + 1], pts[j + 2] - pts[i + 2]));
  }
  EXPECT_GE(on_edges, 8 + 12 * 3);  // the feature lines are sampled
  // hexagonal spacing for 600 points on area 24 is ~0.215; relaxed samples keep clear of each other
  EXPECT_GT(min_gap, 0.05);
  std::mt19937_64 rng2(5);
  EXPECT_EQ(d->sample_boundary(600, rng2), pts);  // deterministic
  // sample_domain: all inside
  const auto all = hot::sample_domain(*d, 1000, 11);
  ASSERT_EQ(all.size(), 3000u);
  for (size_t i = 0; i < all.size(); i += 3) EXPECT_TRUE(d->contains(&all[i]));
}

TEST(SurfaceDomain, Elephant) {
  const std::string path = HOT_SOURCE_DIR "/data/external/data/meshes/elephant.off";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not available";
  const auto d = hot::make_domain(path);
  EXPECT_GT(d->volume(), 0);
  EXPECT_GT(d->boundary_measure(), 0);
  double lo[3], hi[3];
  d->bounding_box(lo, hi);
  const auto pts = hot::sample_domain(*d, 3000, 1);
  ASSERT_EQ(pts.size(), 9000u);
  for (size_t i = 0; i < pts.size(); i += 3) {
    EXPECT_TRUE(d->contains(&pts[i])) << i / 3;
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(pts[i + size_t(c)] >= lo[c] && pts[i + size_t(c)] <= hi[c]);
  }
}

}  // namespace

namespace {

// project_to_patch_from: the point project_to_patch gives, whatever the hint (a nearby earlier projection, as the
// optimiser passes, or a far point of the patch), on a part with many curved patches.
TEST(SurfaceDomain, ProjectionFromAHintIsTheProjection) {
  const std::string path = HOT_SOURCE_DIR "/data/external/data/meshes/anchor.off";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not available";
  const auto d = hot::make_domain(path);
  ASSERT_GT(d->patch_count(), 4);
  double lo[3], hi[3];
  d->bounding_box(lo, hi);
  const double diag = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto pts = hot::sample_domain(*d, 400, 5);
  int compared = 0;
  for (size_t i = 0; i < pts.size(); i += 3) {
    const int patch = int(i / 3) % d->patch_count();
    double x[3], moved[3], near[3], far[3], want[3], got[3];
    for (int c = 0; c < 3; ++c) x[c] = pts[i + size_t(c)], moved[c] = x[c] + 0.01 * diag * u(rng);
    d->project_to_patch(patch, moved, near);  // an earlier projection of a vertex that moved
    d->project_to_patch(patch, lo, far);      // a point of the patch far away
    d->project_to_patch(patch, x, want);
    for (const double* hint : std::array<const double*, 3>{near, far, want}) {
      d->project_to_patch_from(patch, x, hint, got);
      const double dw = std::hypot(x[0] - want[0], x[1] - want[1], x[2] - want[2]);
      const double dg = std::hypot(x[0] - got[0], x[1] - got[1], x[2] - got[2]);
      EXPECT_NEAR(dg, dw, 1e-12 * diag) << "patch " << patch;
      EXPECT_NEAR(std::hypot(got[0] - want[0], got[1] - want[1], got[2] - want[2]), 0, 1e-9 * diag);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 1200);
}

}  // namespace
