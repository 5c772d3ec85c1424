// Sharp features: the strata of the boundary (corners, feature curves, patches), the optimiser keeping
// every vertex on its stratum through every step, and no vertex hidden (include/hot/core/domain.hpp,
// include/hot/optimize/stages.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>

#include "hot/cgal/domain.hpp"
#include "hot/cgal/triangulation.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/mesh.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"

namespace {

using namespace hot;

double distance(const double* a, const double* b, int d) {
  double s = 0;
  for (int c = 0; c < d; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return std::sqrt(s);
}

// A refined run from the points x (hot optimize's refinement, the uniform target of their count).
OptimizeResult refined_run(const Domain& domain, const std::vector<double>& x) {
  OptimizeOptions o;
  o.refine = true;
  o.target_size = lattice_edge(domain, double(x.size() / size_t(domain.dim())));
  return optimize_mesh(domain, x, {}, o);
}

TEST(FeatureCurves, ProjectionArcParameterAndSamplingAlongAPolyline) {
  // an L-shaped polyline (0,0,0) -> (1,0,0) -> (1,2,0): length 3
  const FeatureCurves curves(3, {{0, 0, 0, 1, 0, 0, 1, 2, 0}});
  EXPECT_DOUBLE_EQ(curves.length(0), 3.0);
  EXPECT_FALSE(curves.closed(0));
  double q[3];
  const double x[3] = {2, 1, 5};
  EXPECT_DOUBLE_EQ(curves.project(0, x, q), 1.0 + 25.0);  // closest: (1, 1, 0)
  EXPECT_DOUBLE_EQ(q[0], 1.0);
  EXPECT_DOUBLE_EQ(q[1], 1.0);
  EXPECT_DOUBLE_EQ(curves.arc_parameter(0, x), 2.0);
  curves.point_at(0, 2.5, q);
  EXPECT_DOUBLE_EQ(q[1], 1.5);
  // spacing 0.5: 6 pieces, 5 inner points; the end points (corners) are not sampled
  const std::vector<double> pts = sample_feature_curves(curves, 0.5, 100, {});
  ASSERT_EQ(pts.size(), 15u);
  for (size_t k = 0; k < pts.size(); k += 3) EXPECT_LT(curves.project(0, &pts[k], q), 1e-30);
  // over budget: coarser, never more than the budget
  EXPECT_LE(sample_feature_curves(curves, 0.5, 3, {}).size(), 9u);
}

// Graded: a straight curve of length 10 (a polyline of 7 uneven segments) at the spacing 0.1 + 0.1 x has
// integral dx / spacing = 10 ln 11 = 23.98 spacings: 24 pieces, 23 inner points, each gap within 10% of the
// local spacing at its middle (it fails with the uniform pattern's gaps, or with the segments' own lengths).
TEST(FeatureCurves, GradedSamplingFollowsTheLocalSpacing) {
  const FeatureCurves curves(3, {{0, 0, 0, 0.5, 0, 0, 1.7, 0, 0, 2, 0, 0, 4.5, 0, 0, 6, 0, 0, 9.9, 0, 0, 10, 0, 0}});
  const auto spacing = [](const double* x) { return 0.1 + 0.1 * x[0]; };
  const std::vector<double> pts = sample_feature_curves(curves, spacing, {});
  ASSERT_EQ(pts.size(), 3u * 23u);
  double previous = 0;
  for (size_t k = 0; k <= pts.size(); k += 3) {
    const double x = k < pts.size() ? pts[k] : 10.0;
    if (k < pts.size()) EXPECT_EQ(pts[k + 1], 0.0);
    const double mid[3] = {(x + previous) / 2, 0, 0};
    EXPECT_NEAR((x - previous) / spacing(mid), 23.98 / 24, 0.1) << "gap ending at x = " << x;
    previous = x;
  }
  // a point on a corner is left out (the first point of a closed loop through it)
  const FeatureCurves loop(2, {{0, 0, 1, 0, 1, 1, 0, 1, 0, 0}});
  const std::vector<double> around = sample_feature_curves(loop, [](const double*) { return 0.5; }, {0, 0});
  EXPECT_EQ(around.size(), 2u * 7u);
}

TEST(FeatureCurves, PolylineBendsAreWhereDouglasPeuckerKeepsVertices) {
  // an L (one bend), a straight line with collinear inner points (none), a half circle (all of them)
  EXPECT_EQ(polyline_bends({0, 0, 0, 1, 0, 0, 1, 2, 0}, 3, 1e-9), (std::vector<int>{1}));
  EXPECT_TRUE(polyline_bends({0, 0, 1, 0, 2, 0, 3, 0}, 2, 1e-9).empty());
  std::vector<double> arc;
  for (int k = 0; k <= 12; ++k) arc.insert(arc.end(), {std::cos(M_PI * k / 12), std::sin(M_PI * k / 12)});
  EXPECT_EQ(polyline_bends(arc, 2, 1e-9).size(), 11u);
  // a coarse tolerance keeps fewer: the arc's middle first
  const std::vector<int> coarse = polyline_bends(arc, 2, 0.1);
  ASSERT_FALSE(coarse.empty());
  EXPECT_LT(coarse.size(), 11u);
  EXPECT_NE(std::find(coarse.begin(), coarse.end(), 6), coarse.end());
}

// A closed cylinder of radius 1 and height 2 from k facets around: its two rims are sharp (90 degrees) and
// curved, polygons of k vertices.
Mesh cylinder(int k) {
  Mesh m;
  m.dim = 2, m.ambient_dim = 3;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < k; ++i)
      m.positions.insert(m.positions.end(),
                         {std::cos(2 * M_PI * i / k), std::sin(2 * M_PI * i / k), double(2 * z - 1)});
  m.positions.insert(m.positions.end(), {0, 0, -1, 0, 0, 1});
  const int bottom = 2 * k, top = 2 * k + 1;
  for (int i = 0; i < k; ++i) {
    const int j = (i + 1) % k;
    m.simplices.insert(m.simplices.end(), {i, j, k + j, i, k + j, k + i, bottom, j, i, top, k + i, k + j});
  }
  return m;
}

TEST(ExactFeatures, EveryBendIsACornerAndTheChainsAreThePolylines) {
  const Mesh cyl = cylinder(24);
  FeatureOptions chords, exact;
  chords.fit = FeatureFit::chords;
  exact.fit = FeatureFit::exact;
  const auto c = make_surface_domain(cyl, "cylinder", 0, chords);
  EXPECT_EQ(c->feature_curves().size(), 2u);  // two closed rims, no corner (they turn by 15 degrees)
  EXPECT_TRUE(c->corners().empty());
  const auto e = make_surface_domain(cyl, "cylinder", 0, exact);
  EXPECT_EQ(e->corners().size(), 3u * 48);     // every rim vertex
  EXPECT_EQ(e->feature_curves().size(), 48u);  // the rims' 48 segments
  // auto: exact once the rim's segments (0.26) are a third of the target size or more
  EXPECT_TRUE(exact_features_pay(*c, 600));
  EXPECT_FALSE(exact_features_pay(*c, 10));
  // optimised, the chains are the rims exactly; with chords, within the sagitta
  const OptimizeResult r = refined_run(*e, sample_domain(*e, 500, 1));
  const FeatureFidelity f = measure_features(*e, r.mesh);
  EXPECT_EQ(f.corners_kept, 48);
  EXPECT_EQ(f.missing_edges, 0);
  EXPECT_LE(f.hausdorff, 1e-6 * f.diagonal);
  EXPECT_EQ(r.history.back().hidden, 0);
  const OptimizeResult rc = refined_run(*c, sample_domain(*c, 500, 1));
  const FeatureFidelity fc = measure_features(*c, rc.mesh);
  EXPECT_GT(fc.hausdorff, 1e-4 * fc.diagonal) << "chords along a 24-gon: the test would not see the difference";
}

TEST(BoxStrata, TwelveEdgesSixFacesAndTheirProjections) {
  const auto box = make_domain("box");
  EXPECT_EQ(box->feature_curves().size(), 12u);
  EXPECT_EQ(box->patch_count(), 6);
  double q[3];
  const double inside[3] = {0.2, 0.9, -0.1};
  EXPECT_EQ(box->project_to_boundary_patch(inside, q), 3);  // y = +1
  EXPECT_DOUBLE_EQ(q[1], 1.0);
  // projection onto a given face stays on that face even when another face is nearer
  box->project_to_patch(0, inside, q);  // x = -1
  EXPECT_DOUBLE_EQ(q[0], -1.0);
  EXPECT_DOUBLE_EQ(q[1], 0.9);
  // the samples: 8 corners, points on the 12 edges, points inside the faces; each on exactly one stratum kind
  std::mt19937_64 rng(1);
  const std::vector<double> pts = box->sample_boundary(600, rng);
  const FeatureCurves edges(3, box->feature_curves());
  int on_edges = 0;
  for (size_t k = 0; k < pts.size(); k += 3) {
    double d2;
    edges.nearest(&pts[k], q, &d2);
    on_edges += d2 < 1e-24 ? 1 : 0;
  }
  EXPECT_NEAR(double(pts.size() / 3), 600.0, 60.0);
  EXPECT_GE(on_edges, 8 + 12 * 4);  // corners and several points per edge
}

TEST(PolygonStrata, SidesBetweenCornersArePatches) {
  const auto l = make_domain("lshape");
  EXPECT_EQ(l->patch_count(), 6);  // six sides, six corners
  double q[3];
  const double x[2] = {0.45, 0.55};  // nearest side: x = 0.5 (above y = 0.5)... or y = 0.5
  const int patch = l->project_to_boundary_patch(x, q);
  EXPECT_GE(patch, 0);
  // onto each side: the closest point of that side
  for (int p = 0; p < 6; ++p) {
    l->project_to_patch(p, x, q);
    EXPECT_TRUE(l->contains(q));
  }
}

// Runs the optimiser for a few iterations and checks every vertex stayed on its stratum: corners bitwise,
// curve vertices on their curve, patch vertices on their patch.
void expect_strata_kept(const std::string& name, int n, Method method, int iterations) {
  SCOPED_TRACE(name);
  const auto domain = make_domain(name);
  const int d = domain->dim();
  const std::vector<double> x0 = lattice_sample_domain(*domain, n, 3);
  OptimizeOptions o;
  o.method = method;
  o.init_iterations = method == Method::hot ? 3 : 0;
  o.iterations = iterations;
  o.spatial_sort = false;
  const OptimizeResult r = optimize_mesh(*domain, x0, {}, o);
  ASSERT_GT(r.history.size(), 0u);
  const RestrictedTriangulation rt = restricted_regular_triangulation(*domain, x0, std::vector<double>(size_t(n), 0.0));
  const stages::VertexInfo info = stages::vertex_info(rt);
  std::vector<char> frozen(size_t(n), 0);
  const std::vector<double> corners = domain->corners();
  for (int i = 0; i < n; ++i)
    for (size_t k = 0; k < corners.size(); k += size_t(d))
      if (distance(&x0[size_t(i * d)], &corners[k], d) < 1e-12) frozen[size_t(i)] = 1;
  const stages::Strata strata(*domain, x0, info, frozen);
  const FeatureCurves curves(d, domain->feature_curves());
  int counted[4] = {0, 0, 0, 0}, moved_on_curve = 0;
  for (int i = 0; i < n; ++i) {
    const double* before = &x0[size_t(i * d)];
    const double* after = r.mesh.point(i);
    double q[3];
    switch (strata.kind(i)) {
      case stages::Stratum::corner:
        EXPECT_TRUE(std::equal(before, before + d, after)) << "corner " << i << " moved";
        ++counted[0];
        break;
      case stages::Stratum::curve:
        EXPECT_LT(std::sqrt(curves.project(strata.index(i), after, q)), 1e-12) << "vertex " << i << " left its curve";
        moved_on_curve += distance(before, after, d) > 1e-6 ? 1 : 0;
        ++counted[1];
        break;
      case stages::Stratum::patch:
        domain->project_to_patch(strata.index(i), after, q);
        EXPECT_LT(distance(after, q, d), 1e-12) << "vertex " << i << " left its patch";
        ++counted[2];
        break;
      case stages::Stratum::interior: ++counted[3]; break;
    }
  }
  EXPECT_EQ(counted[0], int(corners.size() / size_t(d)));
  if (curves.size() > 0) {
    EXPECT_GT(counted[1], 0);
    EXPECT_GT(moved_on_curve, 0) << "curve vertices did not slide at all: the test would not see them leave";
  }
  EXPECT_GT(counted[2], 0);
  EXPECT_GT(counted[3], 0);
  // and the features are chains of mesh edges, no vertex hidden
  const FeatureFidelity f = measure_features(*domain, r.mesh);
  EXPECT_EQ(f.corners_kept, f.corners);
  EXPECT_EQ(f.missing_edges, 0);
  EXPECT_LE(f.hausdorff, 1e-6 * f.diagonal);
  EXPECT_EQ(r.history.back().hidden, 0);
}

TEST(Strata, VerticesStayOnTheirStratumThroughOdtSteps) { expect_strata_kept("box", 400, Method::odt, 5); }
// 2D constraints inside the domain (.poly segments with the domain on both sides): their vertices slide along
// them, their ends, kinks and junctions never move
const std::string kInterface = std::string(HOT_SOURCE_DIR) + "/tests/data/domains/interface.poly";
TEST(Strata, ConstraintVerticesInsideSlideAlongTheirCurvesThroughHotSteps) {
  expect_strata_kept(kInterface, 400, Method::hot, 8);
}
TEST(Strata, ConstraintVerticesInsideSlideAlongTheirCurvesThroughCvtSteps) {
  expect_strata_kept(kInterface, 400, Method::cvt, 5);
}

TEST(Regions, TrianglesTakeTheirRegionAndNoneStraddlesAConstraint) {
  const auto d = make_domain(kInterface);
  const OptimizeResult r = optimize_mesh(*d, sample_domain(*d, 600, 1), {}, OptimizeOptions{});
  const Mesh& m = r.mesh;
  ASSERT_EQ(m.simplex_refs.size(), size_t(m.num_simplices()));
  // points near each corner of a triangle (towards its centroid) are in the triangle's region
  int straddling = 0, counts[4] = {0, 0, 0, 0};
  for (int t = 0; t < m.num_simplices(); ++t) {
    const int* v = m.simplex(t);
    const int ref = m.simplex_refs[size_t(t)];
    ASSERT_TRUE(ref >= 1 && ref <= 3) << ref;
    ++counts[ref];
    double c[2] = {0, 0};
    for (int a = 0; a < 3; ++a) c[0] += m.point(v[a])[0] / 3, c[1] += m.point(v[a])[1] / 3;
    for (int a = 0; a < 3; ++a) {
      const double q[2] = {0.99 * m.point(v[a])[0] + 0.01 * c[0], 0.99 * m.point(v[a])[1] + 0.01 * c[1]};
      if (d->region_of(q) != ref) ++straddling;
    }
  }
  EXPECT_EQ(straddling, 0);
  for (int k = 1; k <= 3; ++k) EXPECT_GT(counts[k], 0);
  // the regions' areas: the diamond 0.24, below the interface 8 + 1 (up to its kink) - 0.24, above 7
  double area[4] = {0, 0, 0, 0};
  for (int t = 0; t < m.num_simplices(); ++t) {
    const int* v = m.simplex(t);
    const double *a = m.point(v[0]), *b = m.point(v[1]), *c = m.point(v[2]);
    area[m.simplex_refs[size_t(t)]] += 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  }
  std::vector<double> sorted(area + 1, area + 4);
  std::sort(sorted.begin(), sorted.end());
  EXPECT_NEAR(sorted[0], 0.24, 1e-9);
  EXPECT_NEAR(sorted[1], 7.0, 1e-9);
  EXPECT_NEAR(sorted[2], 8.76, 1e-9);
  // the edges: every boundary edge (ref 1, total length the perimeter 16) and every chain edge along the
  // constraints (ref 2, total length theirs)
  ASSERT_EQ(m.boundary_face_refs.size(), size_t(m.num_boundary_faces()));
  double length[3] = {0, 0, 0};
  for (int e = 0; e < m.num_boundary_faces(); ++e) {
    const int ref = m.boundary_face_refs[size_t(e)];
    ASSERT_TRUE(ref == 1 || ref == 2) << ref;
    length[ref] += distance(m.point(m.boundary_face(e)[0]), m.point(m.boundary_face(e)[1]), 2);
  }
  EXPECT_NEAR(length[1], 16.0, 1e-9);
  EXPECT_NEAR(length[2], d->interior_curve_length(), 1e-9);
}
TEST(Strata, VerticesStayOnTheirStratumThroughHotSteps) { expect_strata_kept("box", 400, Method::hot, 8); }
TEST(Strata, PolygonVerticesSlideAlongTheirSides) { expect_strata_kept("lshape", 300, Method::hot, 8); }

TEST(Strata, BoxToConvergenceKeepsItsFeaturesAndHidesNoVertex) {
  const auto box = make_domain("box");
  OptimizeOptions o;  // the defaults: ODT, then HOT to convergence
  const OptimizeResult r = optimize_mesh(*box, lattice_sample_domain(*box, 1000, 1), {}, o);
  EXPECT_EQ(r.stop, StopReason::converged);
  EXPECT_TRUE(r.mesh.num_simplices() > 0);
  int used = 0;
  std::vector<char> u(size_t(r.mesh.num_vertices()), 0);
  for (int v : r.mesh.simplices) u[size_t(v)] = 1;
  used = int(std::count(u.begin(), u.end(), 1));
  EXPECT_EQ(used, 1000) << "hidden vertices";
  const FeatureFidelity f = measure_features(*box, r.mesh);
  EXPECT_EQ(f.missing_edges, 0);
  EXPECT_EQ(f.corners_kept, 8);
  // longest edge within 2x the target size (BCC nearest-neighbour distance for 1000 vertices in 8)
  const double target = std::sqrt(3.0) / 2 * std::cbrt(2 * 8.0 / 1000);
  EXPECT_LE(f.longest_edge, 2 * target);
}

TEST(Refinement, PointsGoOnTheirStratumAndKeepApart) {
  // a coarse box mesh measured against half its size: every long edge gets a point, on the box edge when both
  // ends are on one, on the boundary when both are on it, inside otherwise; no two points, and no point and a
  // vertex, closer than half the target
  const auto box = make_domain("box");
  const std::vector<double> x = lattice_sample_domain(*box, 300, 1);
  const RestrictedTriangulation rt = restricted_regular_triangulation(*box, x, std::vector<double>(x.size() / 3, 0.0));
  const double target = 0.5 * lattice_edge(*box, 300);
  const stages::RefinementPoints r = stages::refinement_points(*box, rt.mesh, nullptr, target, 1.9);
  ASSERT_GT(r.long_edges, 0);
  ASSERT_FALSE(r.points.empty());
  ASSERT_EQ(r.ends.size() * 3, r.points.size());
  const FeatureCurves curves(3, box->feature_curves());
  auto on_box = [&](const double* p) {
    return std::abs(std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])}) - 1) < 1e-12;
  };
  auto on_curve = [&](const double* p) {
    double q[3], d2 = 0;
    curves.nearest(p, q, &d2);
    return d2 < 1e-24;
  };
  for (size_t k = 0; k < r.ends.size(); ++k) {
    const double* p = r.points.data() + 3 * k;
    const double *a = rt.mesh.point(r.ends[k].first), *b = rt.mesh.point(r.ends[k].second);
    EXPECT_TRUE(box->contains(p));
    if (on_curve(a) && on_curve(b)) {
      double qa[3], qb[3], da = 0, db = 0;
      if (curves.nearest(a, qa, &da) == curves.nearest(b, qb, &db)) {
        EXPECT_TRUE(on_curve(p)) << k;
      }
    }
    if (on_box(a) && on_box(b)) {
      EXPECT_TRUE(on_box(p)) << k;
    }
    for (size_t j = 0; j < k; ++j) {
      const double* q = r.points.data() + 3 * j;
      EXPECT_GE(std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]), 0.5 * target);
    }
    for (int v = 0; v < rt.mesh.num_vertices(); ++v) {
      const double* q = rt.mesh.point(v);
      EXPECT_GE(std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]), 0.5 * target);
    }
  }
  EXPECT_TRUE(stages::refinement_points(*box, rt.mesh, nullptr, 0.0, 1.9).points.empty()) << "no target: off";
}

TEST(Refinement, AVertexInTheWayIsLiftedOrMovedOntoTheCurve) {
  // a long edge a-b (length 1, target 0.3) with vertex v 0.11 from its midpoint, in no triangle of its own:
  // no point is inserted there, v is listed to be lifted to the edge's weight
  const auto square = make_domain("square");
  Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {-0.5, 0, 0.5, 0, 0, 0.5, 0, -0.5, 0.05, 0.1};
  m.simplices = {0, 1, 2, 1, 0, 3};
  stages::RefinementPoints r = stages::refinement_points(*square, m, nullptr, 0.3, 1.9);
  ASSERT_EQ(r.lifts.size(), 1u);
  EXPECT_EQ(r.lifts[0], (std::array<int, 3>{4, 0, 1}));
  EXPECT_TRUE(r.snaps.empty());
  for (size_t k = 0; k < r.points.size(); k += 2) EXPECT_GT(std::hypot(r.points[k], r.points[k + 1]), 0.15);
  // a constraint (1,2)-(3,2) inside [0,4]^2 whose two ends are not joined: v, 0.05 from the curve's middle,
  // is moved there rather than a vertex inserted next to it
  PolygonFeatures features;
  features.curves = {{1, 2, 3, 2}};
  const auto d = make_polygon_domain({{0, 0, 4, 0, 4, 4, 0, 4}}, "P", {}, features);
  Mesh c;
  c.dim = c.ambient_dim = 2;
  c.positions = {1, 2, 3, 2, 2, 2.05, 2, 3, 2, 1};
  c.simplices = {0, 2, 3, 2, 1, 3, 0, 4, 2, 2, 4, 1};
  r = stages::refinement_points(*d, c, nullptr, 1.0, 1.9);
  EXPECT_EQ(r.missing_chain_edges, 1);
  EXPECT_TRUE(r.points.empty());
  ASSERT_EQ(r.snaps.size(), 1u);
  EXPECT_EQ(r.snaps[0], 2);
  ASSERT_EQ(r.snap_points.size(), 2u);
  EXPECT_DOUBLE_EQ(r.snap_points[0], 2.0);
  EXPECT_DOUBLE_EQ(r.snap_points[1], 2.0);
}

TEST(Refinement, ShortChainEdgesOfASharpZigzagAreSplit) {
  // crack.poly's zigzag: constraint segments of 0.02-0.03 (a tenth of the target size at 3,000 vertices) whose
  // four corners are nearly cocircular, so one chain edge between two corners is not Delaunay; its midpoint
  // is only 0.016 from them, which a quarter of the target size (0.02) used to skip for ever
  const auto d = make_domain(std::string(HOT_SOURCE_DIR) + "/tests/data/domains/crack.poly");
  const OptimizeResult r = refined_run(*d, sample_domain(*d, 3000, 1));
  const FeatureFidelity f = measure_features(*d, r.mesh);
  EXPECT_EQ(f.corners_kept, f.corners);
  EXPECT_EQ(f.missing_edges, 0);
  EXPECT_GT(r.refined_vertices, 0);
  EXPECT_EQ(r.history.back().hidden, 0);
}

// anchor.off (make data) refined from `vertices` lattice points (seed): no hidden vertex, no missing chain edge,
// the longest edge at most `longest` target sizes, and some vertices inserted.
void expect_refined_anchor(int vertices, std::uint64_t seed, double longest) {
  const std::string path = std::string(HOT_SOURCE_DIR) + "/data/external/data/meshes/anchor.off";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " not available (make data)";
  const auto d = make_domain(path);
  const OptimizeResult r = refined_run(*d, lattice_sample_domain(*d, vertices, seed));
  const FeatureFidelity f = measure_features(*d, r.mesh);
  EXPECT_GT(r.refined_vertices, 0);
  EXPECT_EQ(r.history.back().hidden, 0);
  EXPECT_EQ(f.missing_edges, 0);
  EXPECT_LE(f.longest_edge, longest * lattice_edge(*d, vertices));
}

TEST(Refinement, ARoundThatWouldRunAwayIsTakenOneChangeAtATime) {
  // anchor.off at 2,000 vertices, seed 3 (hot optimize's defaults): the first round's 11 changes together made
  // the energy jump 2.6e-4 -> 1.76 and the HOT phase ended at 8.8 target sizes, 1,471 outcentred, 3 hidden
  expect_refined_anchor(2000, 3, 2.1);
}

TEST(Refinement, AnInsertionThatJumpsIsTriedAThirdOfTheWayAlongItsEdge) {
  // anchor.off at 2,918 vertices (hot optimize's defaults, seed 1): the midpoint of its longest edge (2.36 target
  // sizes) made the energy jump x6,750 at any weight, both rounds refused it, and the edge stayed
  expect_refined_anchor(2918, 1, 2.0);
}

TEST(Refinement, RefinedRunKeepsChainsAndSizeAndHidesNoVertex) {
  // 300 vertices in the box: coarse enough that the converged HOT mesh has edges over 1.9 target sizes
  const auto box = make_domain("box");
  OptimizeOptions o;
  o.refine = true;
  o.target_size = lattice_edge(*box, 300);
  const OptimizeResult r = optimize_mesh(*box, lattice_sample_domain(*box, 300, 1), {}, o);
  ASSERT_GT(r.refined_vertices, 0) << "nothing to refine: the test would not test anything";
  EXPECT_EQ(r.mesh.num_vertices(), 300 + r.refined_vertices);
  EXPECT_EQ(int(r.original_index.size()), r.mesh.num_vertices());
  EXPECT_EQ(r.original_index.back(), -1);
  std::vector<char> u(size_t(r.mesh.num_vertices()), 0);
  for (int v : r.mesh.simplices) u[size_t(v)] = 1;
  EXPECT_EQ(int(std::count(u.begin(), u.end(), 1)), r.mesh.num_vertices()) << "hidden vertices";
  const FeatureFidelity f = measure_features(*box, r.mesh);
  EXPECT_EQ(f.missing_edges, 0);
  EXPECT_EQ(f.corners_kept, 8);
  EXPECT_LE(f.longest_edge, 2 * o.target_size);
  // without the refinement: the same run keeps exactly its vertices
  o.refine = false;
  const OptimizeResult plain = optimize_mesh(*box, lattice_sample_domain(*box, 300, 1), {}, o);
  EXPECT_EQ(plain.refined_vertices, 0);
  EXPECT_EQ(plain.mesh.num_vertices(), 300);
}

TEST(OwnCells, RaisedWeightsLeaveNoVertexHidden) {
  // random weights large enough to hide many vertices; after keep_vertices_in_own_cells on the
  // triangulation of the unweighted points, the regular triangulation of the raised weights hides none
  const auto ball = make_domain("ball");
  const int n = 400;
  const std::vector<double> x = sample_domain(*ball, n, 2);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<double> w(static_cast<size_t>(n));
  for (double& wi : w) wi = u(rng);
  const RestrictedTriangulation hidden_rt = restricted_regular_triangulation(*ball, x, w);
  ASSERT_GT(hidden_rt.hidden.size(), 10u) << "the test needs hidden vertices to begin with";
  const RestrictedTriangulation rt = restricted_regular_triangulation(*ball, x, std::vector<double>(size_t(n), 0.0));
  std::vector<double> raised = w;
  // the own-cell test is only as good as the neighbours it knows: iterate with the triangulation of the result
  RestrictedTriangulation cur = rt;
  for (int round = 0; round < 10; ++round) {
    if (stages::keep_vertices_in_own_cells(cur, x, raised) == 0) break;
    cur = restricted_regular_triangulation(*ball, x, raised);
  }
  EXPECT_TRUE(cur.hidden.empty()) << cur.hidden.size() << " hidden";
  for (int i = 0; i < n; ++i) EXPECT_GE(raised[size_t(i)], w[size_t(i)]);  // weights only rise
  // every vertex inside its own power cell: power(x_i, i) <= power(x_i, j) for every j
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d2 = std::pow(distance(&x[size_t(3 * i)], &x[size_t(3 * j)], 3), 2);
      EXPECT_LE(-raised[size_t(i)], d2 - raised[size_t(j)] + 1e-15) << i << " " << j;
    }
}

}  // namespace
