// The optimiser's stages on their own (include/hot/optimize_stages.hpp), and the pipeline's defaults.
#include <gtest/gtest.h>

#include "simplex_set.hpp"
#include "test_meshes.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "hot/core/dihedral.hpp"
#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/predicates.hpp"
#include "hot/core/regularity.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"
#include "hot/core/stats.hpp"

namespace {

using namespace hot;

using hot::test::simplex_set;

struct Fixture {
  std::unique_ptr<Domain> domain;
  std::vector<double> x, w;
  RestrictedTriangulation rt;
  stages::VertexInfo info;
  explicit Fixture(const std::string& name, int n = 200) {
    domain = make_domain(name);
    x = sample_domain(*domain, n, 5);
    w.assign(size_t(n), 0.0);
    rt = restricted_regular_triangulation(*domain, x, w);
    info = stages::vertex_info(rt);
  }
  int dim() const { return domain->dim(); }
  double radius(int i) const {
    double r = 0;
    for (int c = 0; c < dim(); ++c) r += x[size_t(i * dim() + c)] * x[size_t(i * dim() + c)];
    return std::sqrt(r);
  }
};

TEST(ConnectivityStage, KeptWhenCertifiedAndEqualToAFreshBuild) {
  for (const char* name : {"disk", "ball"}) {
    Fixture f(name);
    // A tiny move keeps the connectivity; the kept triangulation is the one CGAL builds.
    std::vector<double> x = f.x;
    const double h = *std::min_element(f.info.spacing.begin(), f.info.spacing.end());
    for (size_t i = 0; i < x.size(); ++i) x[i] += 1e-6 * h * std::sin(double(i));
    RestrictedTriangulation rt = f.rt;
    EXPECT_FALSE(update_restricted_triangulation(*f.domain, rt, x, f.w).rebuilt) << name << ": rebuilt for a tiny move";
    const RestrictedTriangulation fresh = restricted_regular_triangulation(*f.domain, x, f.w);
    EXPECT_EQ(simplex_set(rt.mesh), simplex_set(fresh.mesh)) << name;
    EXPECT_EQ(rt.mesh.positions, x);
    // A large move rebuilds, and gives the fresh build.
    for (size_t i = 0; i < x.size(); ++i) x[i] = f.x[i] + 0.3 * h * std::sin(3.0 * double(i));
    EXPECT_TRUE(update_restricted_triangulation(*f.domain, rt, x, f.w).rebuilt) << name;
    EXPECT_EQ(simplex_set(rt.mesh), simplex_set(restricted_regular_triangulation(*f.domain, x, f.w).mesh)) << name;
  }
}

// A cube [-2, 2]^3 with a cubic cavity [-1, 1]^3, turned obliquely: a non-convex surface domain with planar faces
// (whose coplanar boundary points make flat simplices outside the domain: the full triangulation is never
// certified there).
std::unique_ptr<Domain> shell_domain() {
  Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const double a = 0.37, b = 0.91;
  for (const double r : {2.0, 1.0}) {
    const int base = int(m.positions.size() / 3);
    for (int i = 0; i < 8; ++i) {
      const double p[3] = {i & 1 ? r : -r, i & 2 ? r : -r, i & 4 ? r : -r};
      const double q[3] = {std::cos(a) * p[0] - std::sin(a) * p[1], std::sin(a) * p[0] + std::cos(a) * p[1], p[2]};
      m.positions.insert(m.positions.end(),
                         {q[0], std::cos(b) * q[1] - std::sin(b) * q[2], std::sin(b) * q[1] + std::cos(b) * q[2]});
    }
    for (const auto& f : quads)
      m.simplices.insert(m.simplices.end(),
                         {base + f[0], base + f[1], base + f[2], base + f[0], base + f[2], base + f[3]});
  }
  m.weights.assign(16, 0.0);
  return make_surface_domain(m, "shell");
}

// On a non-convex domain a small move keeps the restricted simplices (locally regular among themselves), and
// they are those of a fresh build; a large move rebuilds; and what optimize_mesh hands out is the restriction
// of the regular triangulation of its final vertices.
TEST(ConnectivityStage, KeptLocallyOnANonConvexDomainAndEqualToAFreshBuild) {
  const auto domain = shell_domain();
  ASSERT_FALSE(domain->is_convex());
  const std::vector<double> x0 = sample_domain(*domain, 600, 3);
  const std::vector<double> w(x0.size() / 3, 0.0);
  RestrictedTriangulation rt = restricted_regular_triangulation(*domain, x0, w);
  EXPECT_FALSE(check_regular_triangulation(3, x0, w, rt.full_simplices, rt.full_neighbors).regular);
  // tiny changes of the weights, and of the interior vertices' positions (boundary vertices stay on their
  // planes, as the optimiser's reprojection keeps them)
  std::vector<double> x = x0, w1 = w;
  for (size_t i = 0; i < w1.size(); ++i) {
    w1[i] = 1e-9 * std::sin(double(i));
    if (domain->boundary_distance_lower_bound(&x[3 * i]) > 0.01)
      for (int c = 0; c < 3; ++c) x[3 * i + size_t(c)] += 1e-7 * std::cos(double(3 * i + size_t(c)));
  }
  EXPECT_FALSE(update_restricted_triangulation(*domain, rt, x, w1).rebuilt);
  EXPECT_FALSE(rt.exact);
  EXPECT_EQ(simplex_set(rt.mesh), simplex_set(restricted_regular_triangulation(*domain, x, w1).mesh));
  EXPECT_EQ(rt.mesh.positions, x);
  for (size_t i = 0; i < x.size(); ++i) x[i] = x0[i] + 0.1 * std::sin(3.0 * double(i));
  EXPECT_TRUE(update_restricted_triangulation(*domain, rt, x, w).rebuilt);
  EXPECT_TRUE(rt.exact);
  EXPECT_EQ(simplex_set(rt.mesh), simplex_set(restricted_regular_triangulation(*domain, x, w).mesh));

  OptimizeOptions o;
  o.iterations = 6;
  o.init_iterations = 4;
  o.refine = false;
  const OptimizeResult r = optimize_mesh(*domain, x0, {}, o);
  EXPECT_GT(r.kept, 0);
  EXPECT_EQ(simplex_set(r.mesh),
            simplex_set(restricted_regular_triangulation(*domain, r.mesh.positions, r.mesh.weights).mesh));
}

TEST(ReprojectionStage, MovesOutsideVerticesOntoTheBoundaryAndLeavesBoundaryVerticesAlone) {
  Fixture f("disk");
  std::vector<double> x = f.x;
  // Vertex 0 is a boundary sample (sample_domain puts boundary points first): exactly on the circle.
  ASSERT_NEAR(f.radius(0), 1.0, 1e-15);
  int interior = -1;
  for (int i = 0; i < int(x.size() / 2); ++i)
    if (f.radius(i) < 0.5) interior = i;
  ASSERT_GE(interior, 0);
  // Push the interior vertex outside the disk: rule (b).
  x[size_t(2 * interior)] = 1.5;
  x[size_t(2 * interior + 1)] = 0.0;
  const std::vector<double> before = x;
  const int moved = stages::reproject(*f.domain, f.rt, f.info, x, {});
  EXPECT_EQ(moved, 1);  // only the vertex outside: boundary vertices already on the circle are not "moved"
  EXPECT_NEAR(std::hypot(x[size_t(2 * interior)], x[size_t(2 * interior + 1)]), 1.0, 1e-14);
  for (size_t i = 0; i < x.size(); ++i)
    if (i / 2 != size_t(interior)) {
      EXPECT_EQ(x[i], before[i]) << "coordinate " << i;
    }
  // Frozen vertices never move.
  std::vector<char> frozen(x.size() / 2, 0);
  frozen[size_t(interior)] = 1;
  std::vector<double> y = before;
  EXPECT_EQ(stages::reproject(*f.domain, f.rt, f.info, y, frozen), 0);
  EXPECT_EQ(y, before);
}

TEST(BoundaryMoveStage, OutwardMovesBecomeTangentialInwardMovesStayFree) {
  Fixture f("disk");
  const std::vector<char> on = stages::vertices_on_boundary(*f.domain, f.x, f.info, {});
  ASSERT_TRUE(on[0]);
  const int n = int(f.x.size() / 2);
  const double px = f.x[0], py = f.x[1];  // on the unit circle: the outward normal is (px, py)
  std::vector<double> v(size_t(2 * n), 0.0);
  // Outward + tangential: only the tangential part survives.
  v[0] = px - py;
  v[1] = py + px;
  stages::constrain_boundary_moves(*f.domain, f.x, f.info, on, false, v);
  EXPECT_NEAR(v[0] * px + v[1] * py, 0.0, 1e-3 * std::hypot(v[0], v[1]));
  EXPECT_NEAR(-v[0] * py + v[1] * px, 1.0, 1e-3);
  // Inward: unchanged unless tangential.
  v[0] = -px;
  v[1] = -py;
  stages::constrain_boundary_moves(*f.domain, f.x, f.info, on, false, v);
  EXPECT_DOUBLE_EQ(v[0], -px);
  stages::constrain_boundary_moves(*f.domain, f.x, f.info, on, true, v);
  EXPECT_NEAR(std::hypot(v[0], v[1]), 0.0, 1e-3);
}

TEST(StepControlStage, NoVertexMovesMoreThanAThirdOfItsShortestEdge) {
  Fixture f("ball");
  const int n = int(f.x.size() / 3);
  std::vector<double> dir(size_t(3 * n));
  for (int i = 0; i < 3 * n; ++i) dir[size_t(i)] = std::cos(0.7 * i);
  const double cap = stages::step_cap(true, 3, f.info, dir, n);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double len =
        cap * std::sqrt(dir[size_t(3 * i)] * dir[size_t(3 * i)] + dir[size_t(3 * i + 1)] * dir[size_t(3 * i + 1)] +
                        dir[size_t(3 * i + 2)] * dir[size_t(3 * i + 2)]);
    worst = std::max(worst, len / f.info.spacing[size_t(i)]);
  }
  EXPECT_NEAR(worst, 0.3, 1e-12);
  std::vector<double> wdir(size_t(n), 1.0);
  const double wcap = stages::step_cap(false, 3, f.info, wdir, n);
  const double hmin = *std::min_element(f.info.spacing.begin(), f.info.spacing.end());
  EXPECT_NEAR(wcap, 0.3 * hmin * hmin, 1e-15);
}

TEST(FixedPointStage, OdtAndLloydTargetsOfASymmetricStarAreItsCentre) {
  // A regular hexagon around a centre vertex: by symmetry both targets of the centre are the centre; moving
  // it off-centre, both targets pull it back towards the centre.
  for (double offset : {0.0, 0.1}) {
    Mesh m;
    m.dim = m.ambient_dim = 2;
    m.positions = {offset, 0.0};
    for (int k = 0; k < 6; ++k) {
      m.positions.push_back(std::cos(k * M_PI / 3));
      m.positions.push_back(std::sin(k * M_PI / 3));
    }
    m.weights.assign(7, 0.0);
    for (int k = 0; k < 6; ++k) m.simplices.insert(m.simplices.end(), {0, 1 + k, 1 + (k + 1) % 6});
    for (const auto& targets : {stages::odt_targets(m), stages::lloyd_targets(m)}) {
      if (offset == 0) {
        EXPECT_NEAR(targets[0], 0.0, 1e-15);
        EXPECT_NEAR(targets[1], 0.0, 1e-15);
      }
      if (offset != 0) {
        EXPECT_LT(std::abs(targets[0]), offset);
        EXPECT_NEAR(targets[1], 0.0, 1e-15);
      }
    }
  }
}

TEST(FixedPointStage, FreezeRatioAndCgalsConvergenceMeasure) {
  Fixture f("disk", 1000);
  const int n = 1000;
  std::vector<double> targets = f.x, x = f.x;
  // Interior vertex i moves by ratio r_i = 0.003 (i % 7) + 0.0015 of its spacing (some below the freeze ratio 0.01).
  std::vector<double> ratios;
  for (int i = 0; i < n; ++i) {
    if (f.info.boundary_vertex[size_t(i)]) continue;
    const double r = (0.003 * (i % 7) + 0.0015);
    targets[size_t(2 * i)] += r * f.info.spacing[size_t(i)];
    if (r >= 0.01) ratios.push_back(r);
  }
  const stages::FixedPointMoves m = stages::apply_fixed_point_moves(*f.domain, f.info, targets, x, {}, 0.01);
  EXPECT_EQ(m.moved, int(ratios.size()));
  std::sort(ratios.rbegin(), ratios.rend());
  const size_t big = size_t(n) / 500;
  double sum = 0;
  for (size_t k = 0; k < big; ++k) sum += ratios[k];
  EXPECT_NEAR(m.largest_moves, sum / double(big), 1e-12);
  for (int i = 0; i < n; ++i)
    if (!f.info.boundary_vertex[size_t(i)] && (0.003 * (i % 7) + 0.0015) < 0.01) {
      EXPECT_EQ(x[size_t(2 * i)], f.x[size_t(2 * i)]);
    }
}

TEST(ConvergenceStage, RelativeDecreaseOverAWindow) {
  stages::HotConvergence c(1e-3, 3);
  c.push(1.0);
  c.push(0.9);
  c.push(0.89);
  EXPECT_FALSE(c.converged());  // fewer than window iterations
  c.push(0.8899);
  EXPECT_FALSE(c.converged());  // 1.0 -> 0.8899 over the last 3: 12% > 3 * 0.1%
  c.push(0.8898);
  EXPECT_FALSE(c.converged());  // 0.9 -> 0.8898: 1.1%
  c.push(0.8897);
  EXPECT_TRUE(c.converged());  // 0.89 -> 0.8897: 0.034% <= 3 * 0.1%
}

TEST(Pipeline, DefaultsRunEveryPhaseToConvergence) {
  for (const char* name : {"disk", "ball"}) {
    const auto domain = make_domain(name);
    const int n = domain->dim() == 2 ? 300 : 600;
    OptimizeOptions o;  // defaults: CVT (2D) / ODT (3D) to convergence, then HOT to convergence
    const OptimizeResult r = optimize_mesh(*domain, sample_domain(*domain, n, 3), {}, o);
    EXPECT_EQ(r.stop, StopReason::converged) << name << ": " << r.stop_detail;
    bool saw_init = false, saw_hot = false;
    const Phase init = default_init(domain->dim()) == Method::cvt ? Phase::cvt : Phase::odt;
    for (const auto& rec : r.history) {
      saw_init = saw_init || rec.phase == init;
      saw_hot = saw_hot || rec.phase == Phase::positions;
    }
    EXPECT_TRUE(saw_init && saw_hot) << name;
    EXPECT_LT(int(r.history.size()), 2 * kSafetyCap) << name;
    EXPECT_GT(r.kept, 0) << name << ": the connectivity was never kept";
    const MeshStats st = mesh_stats(r.mesh);
    EXPECT_EQ(st.hidden_vertices, 0) << name;
    EXPECT_LT(r.final_energy, r.initial_energy) << name;
  }
}

TEST(Pipeline, ProgressCallbackCanStopTheRunAndTheBestMeshIsReturned) {
  const auto domain = make_domain("disk");
  OptimizeOptions o;
  int calls = 0;
  o.progress = [&](const Progress&) { return ++calls < 5; };
  const OptimizeResult r = optimize_mesh(*domain, sample_domain(*domain, 200, 1), {}, o);
  EXPECT_EQ(r.stop, StopReason::interrupted);
  EXPECT_EQ(calls, 5);
  EXPECT_GT(r.mesh.num_simplices(), 0);
}

// The callback is told every step, numbered as the history numbers them, with each phase's measure and
// threshold; the last HOT report's measure is below the tolerance when the run converged by relative decrease.
TEST(Pipeline, ProgressSeesEveryStepWithItsMeasure) {
  const auto domain = make_domain("disk");
  OptimizeOptions o;
  o.refine = false;
  std::vector<Progress> seen;
  o.progress = [&](const Progress& p) {
    seen.push_back(p);
    return true;
  };
  const OptimizeResult r = optimize_mesh(*domain, sample_domain(*domain, 300, 1), {}, o);
  ASSERT_EQ(seen.size(), r.history.size());
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].iteration, r.history[i].iteration);
    EXPECT_EQ(seen[i].phase, r.history[i].phase);
    EXPECT_TRUE(std::isfinite(seen[i].energy));
  }
  EXPECT_EQ(seen.front().phase, Phase::cvt);
  EXPECT_STREQ(seen.front().measure_name, "largest moves");
  EXPECT_EQ(seen.front().threshold, o.convergence_ratio);
  EXPECT_EQ(seen.back().phase, Phase::weights);
  EXPECT_STREQ(seen.back().measure_name, "relative decrease");
  EXPECT_EQ(seen.back().threshold, o.relative_tolerance);
  if (r.stop_detail == "relative decrease") {
    EXPECT_LE(seen.back().measure, o.relative_tolerance);
  }
}

}  // namespace

namespace {

using namespace hot;

TEST(SamplingStage, LatticeSamplesHaveTheExactCountInsideTheDomainAndAreDeterministic) {
  for (const char* name : {"disk", "square", "lshape", "ball", "box"}) {
    const auto domain = make_domain(name);
    const int d = domain->dim();
    for (int n : {50, 500, 3000}) {
      const std::vector<double> x = lattice_sample_domain(*domain, n, 7);
      ASSERT_EQ(int(x.size()), n * d) << name << " " << n;
      for (int i = 0; i < n; ++i) EXPECT_TRUE(domain->contains(x.data() + size_t(i * d))) << name << " vertex " << i;
      EXPECT_EQ(x, lattice_sample_domain(*domain, n, 7)) << name;
      EXPECT_NE(x, lattice_sample_domain(*domain, n, 8)) << name << ": the seed shifts the lattice";
      // no two points closer than a third of the lattice spacing (a random sample has much closer pairs)
      const double h = std::pow(domain->volume() / n, 1.0 / d);
      const RestrictedTriangulation rt =
          restricted_regular_triangulation(*domain, x, std::vector<double>(size_t(n), 0.0));
      const stages::VertexInfo info = stages::vertex_info(rt);
      EXPECT_GT(*std::min_element(info.spacing.begin(), info.spacing.end()), h / 3) << name << " " << n;
    }
  }
}

// A domain thinner than the lattice's spacing (a plate 0.4 thick at 2,000 vertices, spacing about 1.4) holds
// almost no lattice point 0.5 spacings from both faces: the lattice sampler gives the random samples instead,
// the exact count inside, at once (it used to search ever finer lattices).
TEST(SamplingStage, ADomainThinnerThanTheLatticeGetsTheRandomSamples) {
  Mesh plate;  // [0, 40] x [0, 30] x [0, 0.4], 12 triangles oriented outward
  plate.dim = 2, plate.ambient_dim = 3;
  for (int i = 0; i < 8; ++i)
    plate.positions.insert(plate.positions.end(), {i & 1 ? 40.0 : 0.0, i & 2 ? 30.0 : 0.0, i & 4 ? 0.4 : 0.0});
  plate.simplices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                     2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  plate.weights.assign(8, 0.0);
  const auto domain = make_surface_domain(plate, "plate");
  const int n = 2000;
  const std::vector<double> x = lattice_sample_domain(*domain, n, 3);
  ASSERT_EQ(int(x.size()), 3 * n);
  for (int i = 0; i < n; ++i) EXPECT_TRUE(domain->contains(x.data() + size_t(3 * i))) << i;
  EXPECT_EQ(x, sample_domain(*domain, n, 3));
  // a fat box is still a lattice
  const auto box = make_domain("box");
  EXPECT_NE(lattice_sample_domain(*box, n, 3), sample_domain(*box, n, 3));
}

TEST(SamplingStage, LatticeStartGivesLowerEnergyThanRandomOnTheDisk) {
  // The measured reason lattice sampling is the CLI's default: same optimiser, same vertex count.
  const auto disk = make_domain("disk");
  OptimizeOptions o;
  o.mix = StarMix::single(2);
  const OptimizeResult lattice = optimize_mesh(*disk, lattice_sample_domain(*disk, 300, 1), {}, o);
  const OptimizeResult random = optimize_mesh(*disk, sample_domain(*disk, 300, 1), {}, o);
  EXPECT_LT(lattice.final_energy, 0.98 * random.final_energy);
}

}  // namespace

namespace {

using namespace hot;

TEST(Pipeline, WeightsOnlyFromAnOdtBallKeepsImproving) {
  // Weights-only HOT (Fig. 11's setting) from hot's own ODT ball: steps are accepted and the outcentred count
  // drops. (The stall this guards against was seen from CGAL Mesh_3's ODT ball, whose boundary vertices are
  // not exactly on the sphere; that mesh needs hot_mesh3, outside the test suite: bench/peer_bench.sh and the
  // closing note measure it.)
  const auto ball = make_domain("ball");
  OptimizeOptions odt;
  odt.method = Method::odt;
  odt.iterations = 100;  // as the sphere experiment's own ODT baseline
  const OptimizeResult start = optimize_mesh(*ball, sample_domain(*ball, 1500, 1), {}, odt);
  OptimizeOptions w;
  w.init_iterations = 0;
  w.variables = Variables::weights;
  const OptimizeResult r = optimize_mesh(*ball, start.mesh.positions, {}, w);
  EXPECT_EQ(r.stop, StopReason::converged);
  int accepted = 0;
  for (const auto& rec : r.history) accepted += rec.accepted;
  EXPECT_GT(accepted, 5);
  const MeshStats before = mesh_stats(start.mesh), after = mesh_stats(r.mesh);
  EXPECT_LT(after.outcentered, 0.7 * before.outcentered) << before.outcentered << " -> " << after.outcentered;
  EXPECT_EQ(after.hidden_vertices, 0);
}

}  // namespace

namespace {

using namespace hot;

TEST(ConnectivityStage, NearlyFlatBoundaryCapsAreNotPartOfTheMesh) {
  // Ball samples with the north polar region replaced by four boundary points that are nearly co-circular
  // (on the circle of latitude 0.2, one of them a little off it): the regular triangulation has a cap
  // (a tetrahedron of the four) flatter than 1 degree but not flat, against the sphere (its centroid 0.3% of
  // its longest edge inside): the restricted mesh does not keep it.
  const auto ball = make_domain("ball");
  std::vector<double> x;
  {
    const std::vector<double> all = sample_domain(*ball, 3000, 3);
    for (size_t i = 0; i < all.size(); i += 3)
      if (all[i + 2] < std::cos(0.35)) x.insert(x.end(), all.begin() + long(i), all.begin() + long(i + 3));
    for (int k = 0; k < 4; ++k) {
      const double theta = 0.2 + (k == 3 ? 0.003 : 0.0), phi = k * M_PI / 2 + 0.1;
      x.insert(x.end(), {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  const int n = int(x.size() / 3);
  // Four boundary points on one sphere only make a tetrahedron of the triangulation when their weights lift
  // it (as HOT's weights do): zero weights elsewhere, a common positive weight on the four.
  std::vector<double> w(size_t(n), 0.0);
  for (int k = 1; k <= 4; ++k) w[size_t(n - k)] = 0.005;
  const RestrictedTriangulation rt = restricted_regular_triangulation(*ball, x, w);
  auto on_sphere = [&](int v) {
    const double* p = x.data() + 3 * size_t(v);
    return std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1.0) < 1e-12;
  };
  auto flat_cap = [&](const int* v) {
    for (int a = 0; a < 4; ++a)
      if (!on_sphere(v[a])) return false;
    double pts[12];
    for (int a = 0; a < 4; ++a) std::copy_n(x.data() + 3 * size_t(v[a]), 3, pts + 3 * a);
    const auto angles = tet_dihedral_angles(pts);
    return *std::min_element(angles.begin(), angles.end()) < M_PI / 180;
  };
  int full_caps = 0, kept_caps = 0;
  for (size_t t = 0; t < rt.full_simplices.size() / 4; ++t) full_caps += flat_cap(rt.full_simplices.data() + 4 * t);
  for (int t = 0; t < rt.mesh.num_simplices(); ++t) kept_caps += flat_cap(rt.mesh.simplex(t));
  EXPECT_GT(full_caps, 0) << "the sample has no flat cap: the test would not test anything";
  EXPECT_EQ(kept_caps, 0);
  EXPECT_EQ(rt.hidden.size(), 0u);
}

// Four boundary points (the first four of x) lifted by a common weight make one flat tetrahedron of the regular
// triangulation (dihedral angles below the caps' 10 degrees), and the restriction keeps it.
void expect_lifted_flat_tetrahedron_kept(const Domain& domain, const std::vector<double>& x) {
  std::vector<double> w(x.size() / 3, 0.0);
  for (int k = 0; k < 4; ++k) w[size_t(k)] = 2.5;
  const RestrictedTriangulation rt = restricted_regular_triangulation(domain, x, w);
  auto is_sliver = [](const int* v) {
    int mine = 0;
    for (int a = 0; a < 4; ++a) mine += v[a] < 4;
    return mine == 4;
  };
  int full = 0, kept = 0;
  for (size_t t = 0; t < rt.full_simplices.size() / 4; ++t) full += is_sliver(rt.full_simplices.data() + 4 * t);
  for (int t = 0; t < rt.mesh.num_simplices(); ++t) kept += is_sliver(rt.mesh.simplex(t));
  ASSERT_EQ(full, 1) << "the four points make no simplex: the test would not test anything";
  double pts[12];
  std::copy_n(x.data(), 12, pts);
  const auto angles = tet_dihedral_angles(pts);
  ASSERT_LT(*std::min_element(angles.begin(), angles.end()), 10 * M_PI / 180) << "not flat enough to be a cap";
  EXPECT_EQ(kept, 1);
}

TEST(ConnectivityStage, FlatTetrahedronAcrossThePartIsKept) {
  // Four boundary points of the box [-1,1]^3 on two opposite faces, nearly in the plane y = 0: a flat
  // tetrahedron (dihedral angles below the caps' 10 degrees) whose centroid is the box's centre, deep inside.
  // Lifted by a common weight it is a simplex of the regular triangulation. It is not a cap against the
  // boundary but a sliver across the part: the restriction keeps it (dropping it would open a crack).
  const auto box = make_domain("box");
  std::vector<double> x = {-1, -0.05, -0.6, -1, 0.05, 0.6, 1, 0.05, -0.6, 1, -0.05, 0.6};
  for (int c = 0; c < 8; ++c) x.insert(x.end(), {c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, c & 4 ? 1.0 : -1.0});
  expect_lifted_flat_tetrahedron_kept(*box, x);
}

TEST(ConnectivityStage, FlatTetrahedronAcrossABladeIsKept) {
  // A blade: the prism over the triangle (0, 0), (10, 0), (0, 0.8) (its faces y = 0 and y = 0.08 (10 - x) meet
  // at 4.6 degrees along x = 10), 4 high. Three boundary points on y = 0 and one on the slanted face near the
  // edge make a flat tetrahedron whose centroid is a quarter of the blade's thickness (0.027) from the face,
  // well within the caps' depth (0.1 of its longest edge): the old rule dropped it as a cap, and the vertices
  // at a blade's tip ended in no tetrahedron. It spans the blade (past 4 times that depth is the outside): kept.
  const Mesh prism = hot_test::blade_prism();
  const auto blade = make_surface_domain(prism, "blade");
  std::vector<double> x = {8.0, 0, 0.5, 9.9, 0, 2.0, 8.0, 0, 3.5, 26.0 / 3, 0.08 * (10 - 26.0 / 3), 2.0};
  x.insert(x.end(), prism.positions.begin(), prism.positions.end());
  expect_lifted_flat_tetrahedron_kept(*blade, x);
}

}  // namespace

namespace {
// A degenerate simplex of the exact regular triangulation (issue 14: "HOT energy: simplex N is degenerate"
// stopped a run): A, B, C nearly collinear (C 1e-16 above AB), C's weight -1/4 makes the circle on AB
// orthogonal to all three, so CGAL's regular triangulation holds the flat triangle ABC. The restriction drops
// it (and counts it), and the energy of what is left is finite.
TEST(ConnectivityStage, DegenerateSimplicesOfTheRegularTriangulationAreDroppedAndCounted) {
  const auto domain = make_domain("square");
  const std::vector<double> x = {-0.5, 0,    0.5,  0,   0,    1e-16, 0,   0.8,  0,
                                 -0.8, -0.9, -0.9, 0.9, -0.9, 0.9,   0.9, -0.9, 0.9};
  const std::vector<double> w = {0, 0, -0.25, 0, 0, 0, 0, 0, 0};
  RestrictedTriangulation rt = restricted_regular_triangulation(*domain, x, w);
  int degenerate_in_full = 0;
  for (size_t t = 0; t < rt.full_simplices.size() / 3; ++t) {
    double p[6];
    for (int a = 0; a < 3; ++a) std::copy_n(x.data() + 2 * rt.full_simplices[3 * t + size_t(a)], 2, p + 2 * a);
    degenerate_in_full += is_degenerate_simplex(2, 2, p);
  }
  ASSERT_EQ(degenerate_in_full, 1) << "the configuration no longer makes CGAL build the flat triangle";
  EXPECT_EQ(rt.degenerate, 1);
  EXPECT_TRUE(rt.hidden.empty());
  EXPECT_EQ(rt.mesh.num_simplices(), int(rt.full_simplices.size() / 3) - 1);
  EXPECT_EQ(mesh_problem(rt.mesh), "");
  EXPECT_TRUE(std::isfinite(hot22_energies(rt.mesh)[0]));
}
}  // namespace
