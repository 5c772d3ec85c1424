// Polygon domain files (include/hot/io/domain.hpp, src/io/poly.hpp): Triangle .poly files read as Triangle reads
// a planar straight-line graph (holes, constraints, regional attributes, segment markers, the sibling .node),
// simple-polygon vertex files (.xy / .txt / .csv), feature polylines; their errors with file and line.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "test_support.hpp"
#include "hot/io/domain.hpp"
#include "poly.hpp"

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

// ---- .poly files ---------------------------------------------------------------------------------------

const char* const kSquareWithHolePoly = R"(# square with a square hole, 1-based, with attributes and markers
8 2 1 1
1 0 0 0.5 1
2 4 0 0.5 1
3 4 4 0.5 1
4 0 4 0.5 1
5 1 1 0.5 2
6 3 1 0.5 2
7 3 3 0.5 2
8 1 3 0.5 2
8 1
1 1 2 1
2 2 3 1
3 3 4 1
4 4 1 1
5 5 6 2   # the hole, segments out of order
6 7 8 2
7 6 7 2
8 8 5 2
1
1 2 2
)";

TEST(PolyFile, ReadsSquareWithHole) {
  TempDir dir;
  const std::string path = dir.write("hole.poly", kSquareWithHolePoly);
  const auto d = hot::read_polygon_domain(path);
  EXPECT_EQ(d->name(), path);
  EXPECT_EQ(d->dim(), 2);
  EXPECT_DOUBLE_EQ(d->volume(), 12.0);
  EXPECT_DOUBLE_EQ(d->boundary_measure(), 24.0);
  EXPECT_TRUE(inside(*d, 0.5, 0.5));
  EXPECT_FALSE(inside(*d, 2, 2));
  const hot::PolyFile pf = hot::read_poly_file(path);
  ASSERT_EQ(pf.loops.size(), 2u);
  EXPECT_EQ(pf.loops[0].size(), 8u);
  EXPECT_EQ(pf.loop_vertices[1].size(), 4u);
  ASSERT_EQ(pf.holes.size(), 2u);
  EXPECT_EQ(pf.hole_lines[0], 21);
}

TEST(PolyFile, ZeroBasedWithoutHoleSectionAndCheckedInFixture) {
  TempDir dir;
  const std::string path = dir.write("tri.poly", "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n3 0\n0 0 1\n1 1 2\n2 2 0\n");
  const auto d = hot::read_polygon_domain(path);
  EXPECT_DOUBLE_EQ(d->volume(), 0.5);
  EXPECT_TRUE(d->is_convex());
  // the fixture in the source tree
  const auto f = hot::read_polygon_domain(fixture("annulus.poly"));
  EXPECT_DOUBLE_EQ(f->volume(), 4.0 * 4.0 - 2.0 * 2.0);
  EXPECT_FALSE(inside(*f, 0, 0));
  EXPECT_TRUE(inside(*f, 1.5, 0));
}

TEST(PolyFile, VerticesFromTheSiblingNodeFile) {
  TempDir dir;
  dir.write("sq.node", "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n");
  const std::string path = dir.write("sq.poly", "0 2 0 0\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n");
  EXPECT_DOUBLE_EQ(hot::read_polygon_domain(path)->volume(), 1.0);
}

TEST(PolyFile, Errors) {
  TempDir dir;
  // an open chain encloses nothing
  const std::string open = dir.write("open.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n2 0\n1 1 2\n2 2 3\n0\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(open); }, {open + ":5:", "the segments enclose no region"});
  // every region holds a hole point
  const std::string all_holes =
      dir.write("allholes.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n1\n1 0.2 0.2\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(all_holes); },
                           {all_holes + ":5:", "every region", "holds a hole point"});
  // a hole point on a segment
  const std::string on_seg =
      dir.write("onseg.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n1\n1 0.5 0\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(on_seg); },
                           {on_seg + ":10:", "hole 1", "lies on segment 1 (line 6)"});
  // crossing segments: the square's diagonals
  const std::string cross =
      dir.write("cross.poly", "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n6 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 1 3\n6 2 4\n");
  expect_error<InputError>(
      [&] { hot::read_polygon_domain(cross); },
      {cross + ":12:", "segment 6 (line 12", "meets segment 5 (line 11", "other than at a shared end vertex"});
  // a vertex on a segment it does not end
  const std::string tee = dir.write("tee.poly", "4 2 0 0\n1 0 0\n2 2 0\n3 0 2\n4 1 0\n3 0\n1 1 2\n2 2 3\n3 3 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(tee); },
                           {tee + ":5:", "vertex 4 (1, 0) lies on segment 1 (line 7"});
  // two triangles touching at a vertex
  const std::string touch = dir.write(
      "touch.poly", "5 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 2 1\n5 2 2\n6 0\n1 1 2\n2 2 3\n3 3 1\n4 3 4\n5 4 5\n6 5 3\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(touch); },
                           {touch + ":4:", "vertex 3 (1, 1) is on 4 boundary segments", "touch"});
  // syntax errors, with lines
  const std::string nonnum = dir.write("nonnum.poly", "3 2 0 0\n1 0 0\n2 1 x\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(nonnum); }, {nonnum + ":3:", "non-numeric value 'x'"});
  const std::string range = dir.write("range.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 4\n3 3 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(range); },
                           {range + ":7:", "vertex index 4 out of range 1..3"});
  const std::string trunc = dir.write("trunc.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(trunc); },
                           {trunc + ":6:", "file ends before the 3 segments"});
  // a count far beyond the file (found by fuzz_poly: it used to reserve 4.7 GB before reading a line): refused
  // before anything is allocated, as every reader of hot::io refuses one (check_declared_count)
  const std::string huge = dir.write("huge.poly", "292879288 2 0 0\n1 0 0\n");
  expect_error<InputError>(
      [&] { hot::read_polygon_domain(huge); },
      {huge + ":1:", "declares 292879288 vertices but the rest of the file (6 bytes) holds at most 4102"});
  const std::string many = dir.write("many.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n2000000000 0\n1 1 2\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(many); }, {many + ":5:", "declares 2000000000 segments"});
  // a directory is refused as such
  fs::create_directories(dir.file("folder.poly"));
  expect_error<InputError>([&] { hot::read_polygon_domain(dir.file("folder.poly")); },
                           {"folder.poly", "it is a directory"});
  fs::create_directories(dir.file("folder.xy"));
  expect_error<InputError>([&] { hot::read_polygon_domain(dir.file("folder.xy")); },
                           {"folder.xy", "it is a directory"});
  const std::string dim3 = dir.write("dim3.poly", "3 3 0 0\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(dim3); }, {dim3 + ":1:", "expected dimension 2"});
  const std::string base = dir.write("base.poly", "3 2 0 0\n5 0 0\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(base); },
                           {base + ":2:", "first vertex number must be 0 or 1"});
  const std::string self = dir.write("self.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 1\n2 2 3\n3 3 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(self); }, {self + ":6:", "joins vertex 1 to itself"});
  const std::string empty = dir.write("empty.poly", "# nothing\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(empty); }, {empty + ": ", "empty file"});
  // a bow tie: crossing segments, named with their lines and vertices
  const std::string bow =
      dir.write("bow.poly", "4 2 0 0\n1 0 0\n2 1 1\n3 1 0\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(bow); },
                           {bow + ":9:", "segment 3 (line 9, from vertex 3 (1, 0)", "meets segment 1 (line 7",
                            "other than at a shared end vertex"});
  expect_error<InputError>([&] { hot::read_polygon_domain(dir.file("missing.poly")); },
                           {"missing.poly", "cannot open file"});
}

TEST(PolyFile, ReadAsTriangleReadsAGraph) {
  TempDir dir;
  // the hole point in the ring between the squares: the inner square is the domain
  std::string ring_hole = kSquareWithHolePoly;
  ring_hole.replace(ring_hole.rfind("1 2 2"), 5, "1 0.5 0.5");
  const auto inner = hot::read_polygon_domain(dir.write("ringhole.poly", ring_hole));
  EXPECT_DOUBLE_EQ(inner->volume(), 4.0);
  EXPECT_TRUE(inside(*inner, 2, 2));
  EXPECT_FALSE(inside(*inner, 0.5, 0.5));
  // no hole point: the inner square is a constraint inside the whole square, and so is a segment into it;
  // vertex 7, on three segments, is a corner
  const std::string three = dir.write("three.poly",
                                      "9 2 0 0\n1 0 0\n2 4 0\n3 4 4\n4 0 4\n5 1 1\n6 3 1\n7 3 3\n8 1 3\n9 2 2\n"
                                      "9 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n9 7 9\n0\n");
  const auto whole = hot::read_polygon_domain(three);
  EXPECT_DOUBLE_EQ(whole->volume(), 16.0);
  EXPECT_DOUBLE_EQ(whole->boundary_measure(), 16.0);
  EXPECT_NEAR(whole->interior_curve_length(), 8.0 + std::sqrt(2.0), 1e-12);
  EXPECT_EQ(whole->feature_curves().size(), 5u);         // the inner square's 4 sides (its corners turn), the segment
  EXPECT_EQ(whole->corners().size(), 2u * (4 + 4 + 1));  // outer corners, inner corners, the segment's free end
  EXPECT_TRUE(inside(*whole, 2, 2));
  // segments in a hole or outside every region are ignored (Triangle eats them), isolated vertices outside too
  const hot::PolyFile pf = hot::read_poly_file(dir.write(
      "dropped.poly", "6 2 0 0\n1 0 0\n2 1 0\n3 0 1\n4 5 5\n5 6 6\n6 9 9\n4 0\n1 1 2\n2 2 3\n3 3 1\n4 4 5\n0\n"));
  EXPECT_EQ(pf.dropped_segments, 1);
  EXPECT_TRUE(pf.features.empty());
  ASSERT_EQ(pf.loops.size(), 1u);
}

TEST(PolyFile, ConstraintsInsideTheDomain) {
  const auto d = hot::read_polygon_domain(fixture("interface.poly"));
  EXPECT_DOUBLE_EQ(d->volume(), 16.0);
  EXPECT_DOUBLE_EQ(d->boundary_measure(), 16.0);
  // the interface (2 pieces: it turns at (2, 2.5)), the crack, the diamond's 4 sides, the segment inside it
  const auto curves = d->feature_curves();
  EXPECT_EQ(curves.size(), 8u);
  const double interface = 2 * std::hypot(2.0, 0.5), crack = std::hypot(0.8, 0.4), diamond = 4 * 0.5, inner = 0.4;
  EXPECT_NEAR(d->interior_curve_length(), interface + crack + diamond + inner, 1e-12);
  // corners: the square's 4, the interface's two ends on the boundary and its kink, the crack's and the inner
  // segment's ends, the diamond's 4 vertices, the fixed point (3, 1)
  EXPECT_EQ(d->corners().size(), 2u * 16);
  // the interface's ends on the boundary split its sides: 6 patches
  EXPECT_EQ(d->patch_count(), 6);
  // projections onto a constraint stay on it
  const hot::FeatureCurves fc(2, curves);
  double q[2], d2;
  const double x[2] = {1.0, 2.6};
  const int c = fc.nearest(x, q, &d2);
  ASSERT_GE(c, 0);
  EXPECT_NEAR(q[1], 2.0 + 0.25 * q[0], 1e-12);  // on the interface's first piece, y = 2 + x/4
  // every sample of the strata is on the boundary, on a curve or a corner; every curve gets samples
  std::mt19937_64 rng(1);
  const std::vector<double> b = d->sample_boundary(200, rng);
  std::vector<int> per_curve(curves.size(), 0);
  for (size_t k = 0; k < b.size(); k += 2) {
    d->project_to_boundary(&b[k], q);
    const double db = std::hypot(q[0] - b[k], q[1] - b[k + 1]);
    const int near = fc.nearest(&b[k], q, &d2);
    EXPECT_TRUE(db < 1e-12 || d2 < 1e-24 || (b[k] == 3 && b[k + 1] == 1)) << b[k] << " " << b[k + 1];
    if (d2 < 1e-24) ++per_curve[size_t(near)];
  }
  for (size_t k = 0; k < curves.size(); ++k) EXPECT_GE(per_curve[k], 2) << "curve " << k;
  // interior samples keep clear of the curves
  const std::vector<double> pts = hot::sample_domain(*d, 400, 1);
  int close = 0;
  for (size_t k = 0; k < pts.size(); k += 2) {
    fc.nearest(&pts[k], q, &d2);
    d->project_to_boundary(&pts[k], q);
    const double db = std::hypot(q[0] - pts[k], q[1] - pts[k + 1]);
    if (d2 > 1e-24 && db > 1e-12 && d2 < 0.01 * 0.2 * 0.2) ++close;
  }
  EXPECT_EQ(close, 0);
}

TEST(PolyFile, RegionsBetweenTheConstraintsAndRegionalAttributes) {
  // interface.poly: the interface cuts the square in two, the diamond is a third region (the segment inside it
  // cuts nothing)
  const auto d = hot::read_polygon_domain(fixture("interface.poly"));
  ASSERT_TRUE(d->has_regions());
  const double below[2] = {2, 1}, above[2] = {2, 3.5}, diamond[2] = {1, 0.75}, below_kink[2] = {2, 2.4};
  const int a = d->region_of(below), b = d->region_of(above), c = d->region_of(diamond);
  EXPECT_GT(a, 0);
  EXPECT_GT(b, 0);
  EXPECT_GT(c, 0);
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(b, c);
  EXPECT_EQ(d->region_of(below_kink), a);
  // no constraints: one region, no refs
  EXPECT_FALSE(hot::read_polygon_domain(fixture("annulus.poly"))->has_regions());
  // regional attributes give the refs: a square split by a diagonal, attribute 7 below it, 9 above
  TempDir dir;
  const std::string path = dir.write("attr.poly",
                                     "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 1 3\n0\n"
                                     "2\n1 0.8 0.2 7 0.01\n2 0.2 0.8 9\n");
  const auto r = hot::read_polygon_domain(path);
  const double lower[2] = {0.7, 0.1}, upper[2] = {0.1, 0.7};
  EXPECT_EQ(r->region_of(lower), 7);
  EXPECT_EQ(r->region_of(upper), 9);
  const std::string bad =
      dir.write("badattr.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n1\n1 0.2 0.2 1.5\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(bad); }, {bad + ":11:", "regional attribute 1.5", "integer"});
}

TEST(PolyFile, SegmentMarkersAreTheRefsOfTheEdgesAlongThem) {
  // the square with a hole: outer segments marked 1, the hole's 2
  TempDir dir;
  const auto d = hot::read_polygon_domain(dir.write("hole.poly", kSquareWithHolePoly));
  ASSERT_TRUE(d->has_edge_refs());
  const double a[2] = {1, 0}, b[2] = {2, 0}, c[2] = {1.5, 1}, e[2] = {2.5, 1};
  EXPECT_EQ(d->edge_ref(a, b, true), 1);
  EXPECT_EQ(d->edge_ref(c, e, true), 2);
  // interface.poly has no markers: boundary 1, constraints 2, any other edge none
  const auto f = hot::read_polygon_domain(fixture("interface.poly"));
  const double p[2] = {0.5, 2.125}, q[2] = {1.5, 2.375}, r[2] = {1.0, 1.5}, t[2] = {1.2, 1.6};
  EXPECT_EQ(f->edge_ref(p, q, false), 2);  // along the interface y = 2 + x/4
  EXPECT_EQ(f->edge_ref(r, t, false), -1);
  // no constraints, no markers: no edges
  EXPECT_FALSE(hot::make_polygon_domain({{0, 0, 1, 0, 1, 0.5, 0.5, 0.5, 0.5, 1, 0, 1}}, "lshape")->has_edge_refs());
  // a header announcing markers needs them on every segment line
  const std::string bad = dir.write("nomarker.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 1\n1 1 2 5\n2 2 3\n3 3 1 5\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(bad); }, {bad + ":7:", "marker"});
}

// ---- simple polygon files ------------------------------------------------------------------------------

TEST(VertexFile, ReadsXyTxtCsv) {
  TempDir dir;
  const auto xy = hot::read_polygon_domain(dir.write("sq.xy", "# unit square\n0 0\n1 0\n\n1 1   # top right\n0 1\n"));
  EXPECT_DOUBLE_EQ(xy->volume(), 1.0);
  EXPECT_DOUBLE_EQ(xy->boundary_measure(), 4.0);
  EXPECT_TRUE(xy->is_convex());
  const auto txt =
      hot::read_polygon_domain(dir.write("closed.txt", "0 0\n2 0\n2 2\n0 2\n0 0\n"));  // first vertex repeated
  EXPECT_DOUBLE_EQ(txt->volume(), 4.0);
  const auto csv = hot::read_polygon_domain(dir.write("l.csv", "x,y\n0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n"));
  EXPECT_DOUBLE_EQ(csv->volume(), 3.0);
  EXPECT_FALSE(csv->is_convex());
  EXPECT_FALSE(inside(*csv, 1.5, 1.5));
  const auto fix = hot::read_polygon_domain(fixture("l_shape.xy"));
  EXPECT_DOUBLE_EQ(fix->volume(), 3.0);
}

TEST(VertexFile, Errors) {
  TempDir dir;
  const std::string empty = dir.write("empty.xy", "# no vertices\n\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(empty); }, {empty + ": ", "empty polygon"});
  const std::string two = dir.write("two.xy", "0 0\n1 0\n");
  expect_error<GeometryError>([&] { hot::read_polygon_domain(two); }, {two + ": ", "2 vertices"});
  const std::string flat = dir.write("flat.xy", "0 0\n1 0\n2 0\n");
  expect_error<GeometryError>([&] { hot::read_polygon_domain(flat); }, {flat + ": ", "zero area"});
  const std::string dup = dir.write("dup.xy", "0 0\n1 0\n1 0\n1 1\n");
  expect_error<GeometryError>([&] { hot::read_polygon_domain(dup); }, {dup + ": ", "duplicate consecutive vertices",
                                                                       "vertex 2 (line 2) and vertex 3 (line 3)"});
  const std::string bow = dir.write("bow.xy", "0 0\n1 1\n1 0\n0 1\n");
  expect_error<GeometryError>([&] { hot::read_polygon_domain(bow); }, {bow + ": ", "self-intersecting"});
  const std::string nonnum = dir.write("nonnum.txt", "0 0\n1 0\n1 abc\n0 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(nonnum); }, {nonnum + ":3:", "non-numeric value 'abc'"});
  const std::string three = dir.write("three.csv", "0,0\n1,0,5\n1,1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(three); }, {three + ":2:", "expected 2 coordinates"});
  const std::string nan = dir.write("nan.xy", "0 0\n1 0\nnan 1\n");
  expect_error<InputError>([&] { hot::read_polygon_domain(nan); }, {nan + ":3:", "NaN"});
  expect_error<InputError>([&] { hot::read_polygon_domain(dir.file("missing.xy")); },
                           {"missing.xy", "cannot open file"});
}

TEST(Polylines, ReadsOnePolylinePerLineWithTheirLines) {
  TempDir dir;
  std::vector<long> lines;
  const auto p = hot::read_polylines(dir.write("p.txt", "# two\n2 0 0 1 1\n\n3 0 0 1 0 1 1  # comment\n"), 2, &lines);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1], (std::vector<double>{0, 0, 1, 0, 1, 1}));
  EXPECT_EQ(lines, (std::vector<long>{2, 4}));
  EXPECT_EQ(hot::read_polylines(dir.write("q.txt", "2 0 0 0 1 1 1\n"), 3)[0].size(), 6u);
}

TEST(Polylines, Errors) {
  TempDir dir;
  auto error = [&](const std::string& name, const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = dir.write(name, text);
    expect_error<InputError>([&] { hot::read_polylines(path, 2); }, parts);
  };
  error("short.txt", "3 0.1 0.1 0.2 0.2 0.3\n", {"short.txt:1:", "expected 6 finite coordinates (2 per point), got 5"});
  error("long.txt", "\n2 0 0 1 1 7\n", {"long.txt:2:", "unexpected '7' after the polyline's points"});
  error("one.txt", "1 0 0\n", {"one.txt:1:", "a polyline needs at least 2 points, got 1"});
  error("count.txt", "x 0 0 1 1\n", {"count.txt:1:", "non-numeric value 'x'"});
  error("real.txt", "2.5 0 0 1 1\n", {"real.txt:1:", "expected an integer, got '2.5'"});
  error("nan.txt", "2 0 0 nan 1\n", {"nan.txt:1:", "NaN coordinate"});
  error("huge.txt", "9223372036854775807 0 0\n",
        {"huge.txt:1:", "expected 9223372036854775807 x 2 finite coordinates"});
  error("empty.txt", "# nothing\n\n", {"empty.txt:2:", "no polylines in the feature file"});
  expect_error<InputError>([&] { hot::read_polylines(dir.file("missing.txt"), 2); },
                           {"missing.txt", "cannot open file"});
  fs::create_directories(dir.file("folder.txt"));
  expect_error<InputError>([&] { hot::read_polylines(dir.file("folder.txt"), 2); },
                           {"folder.txt", "it is a directory"});
}

}  // namespace
