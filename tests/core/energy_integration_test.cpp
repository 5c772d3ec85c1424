// Independent verification of the HOT_{2,2} energies (include/hot/core/energy.hpp) by integration:
//   *d     : second moments of the top simplices about their own circumcentres (Grundmann-Moller);
//   *0     : Monte Carlo over power cells (stratified, with a computed standard error);
//   every k: sigma by sigma, (1/binom(d,k)) [|*s| int_s |x-c_s|^2 + |s| int_{*s} |y-c_s|^2] with the dual cells
//            built from independently computed circumcentres (tests/test_meshes.hpp: own_stars);
// plus mesh-level gradients against central finite differences, serial == parallel bitwise, and rigid-motion
// and scaling laws. On random weighted regular triangulations (gift wrapping, validated) in 2D and 3D and on
// non-regular meshes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <random>

#include "hot/core/energy.hpp"
#include "hot/core/geometry.hpp"
#include "test_meshes.hpp"

namespace {

using hot_test::Vec;

// Set to a value other than 1 to check that the tests below can fail (each multiplies its expectation).
constexpr double kSabotage = 1.0;

struct NamedMesh {
  std::string name;
  hot::Mesh mesh;
  bool regular = false;
};

// Random weighted regular triangulation of a framed square / cube (no hull slivers, see test_meshes.hpp).
hot::Mesh checked_regular(int dim, int n, unsigned seed, double weight_factor) {
  auto r = hot_test::framed_random_regular(dim, n, seed, weight_factor);
  EXPECT_EQ(r.ambiguous, 0);
  EXPECT_EQ(hot_test::regularity_problem(r.mesh), "");
  return r.mesh;
}

std::vector<NamedMesh> energy_meshes() {
  std::vector<NamedMesh> out;
  out.push_back({"regular2d", checked_regular(2, 200, 1001, 1.5), true});
  out.push_back({"regular3d", checked_regular(3, 150, 1002, 1.5), true});
  out.push_back({"grid2d", hot_test::perturbed_grid_2d(10, 9, 0.35, 0.8, 1003), false});
  out.push_back({"grid3d", hot_test::perturbed_grid_3d(4, 0.3, 0.8, 1004), false});
  out.push_back({"surface", hot_test::bumpy_surface(9, 8, 0.3, 0.8, 0.3, 1005), false});
  return out;
}

// Random points in the open unit square: the hull carries slivers (angles ~0.1 deg) whose circumcentres lie
// ~30 away, and the plain *0 with DEC closure is even negative. See KnownIssue below for the accuracy loss.
hot::Mesh raw_regular_2d() {
  auto r = hot_test::random_regular(2, 200, 1001, 1.5);
  EXPECT_EQ(r.ambiguous, 0);
  EXPECT_EQ(hot_test::regularity_problem(r.mesh), "");
  return r.mesh;
}

// ---------------------------------------------------------------------------------------------------
// 7. *d = sum over top simplices of int_T |x - c_T|^2.

TEST(StarD, TopSimplexSecondMomentsAboutOwnCircumcentresMatch) {
  for (const auto& [name, mesh, regular] : energy_meshes()) {
    const int d = mesh.dim, s = d + 1;
    double expected = 0;
    int outcentred = 0;
    for (int t = 0; t < mesh.num_simplices(); ++t) {
      std::vector<Vec> p;
      std::vector<double> w;
      for (int a = 0; a < s; ++a) {
        p.push_back(hot_test::vertex(mesh, mesh.simplex(t)[a]));
        w.push_back(hot_test::weight_of(mesh, mesh.simplex(t)[a]));
      }
      const Vec c = hot_test::circumcenter(p, w);
      expected += hot_test::second_moment(p, c);
      outcentred += hot_test::barycentric(p, c).minCoeff() < 0;
    }
    EXPECT_GT(outcentred, 0) << name;
    const double got = hot::hot22_energies(mesh)[size_t(d)];
    EXPECT_NEAR(got, kSabotage * expected, 1e-10 * expected) << name;
  }
}

// ---------------------------------------------------------------------------------------------------
// 9. Every star (*1..*(d-1) as required, *0 and *d too) by primal/dual quadrature.

TEST(AllStars, SigmaBySigmaPrimalDualQuadratureMatchesEveryStar) {
  for (const auto& [name, mesh, regular] : energy_meshes()) {
    const hot_test::OwnStars own = hot_test::own_stars(mesh);
    EXPECT_LT(own.max_orthogonality_defect, 1e-10) << name;
    if (regular) {
      EXPECT_GT(own.outcentred, 0) << name;
    }
    const auto lib = hot::hot22_energies(mesh);
    for (int k = 0; k <= mesh.dim; ++k) {
      EXPECT_GT(own.energy[size_t(k)], 0) << name;
      EXPECT_NEAR(lib[size_t(k)], kSabotage * own.energy[size_t(k)], 1e-9 * own.energy[size_t(k)]) << name << " *" << k;
    }
    // the whole diamond: sum_k binom(d,k) *k = sum over simplices of |*s| int_s + |s| int_{*s}
    (void)regular;
    for (int k = mesh.dim + 1; k < 4; ++k) EXPECT_EQ(lib[size_t(k)], 0.0);
    // a star mix is the same combination of the stars
    hot::StarMix mix;
    double combo = 0;
    for (int k = 0; k <= mesh.dim; ++k) {
      mix.star_weight[size_t(k)] = 0.5 + k;
      combo += (0.5 + k) * own.energy[size_t(k)];
    }
    hot::EnergyOptions opt;
    opt.grad_positions = opt.grad_weights = false;
    EXPECT_NEAR(hot::hot22_energy(mesh, mix, opt).energy, kSabotage * combo, 1e-9 * combo) << name;
  }
}

// The same on the raw random mesh with hull slivers (the in-plane heights h are computed from cross products, so
// slivers no longer lose accuracy; see Sliver below).
TEST(AllStars, HullSliverMeshAgreesToTheLibrarysSliverAccuracy) {
  const hot::Mesh mesh = raw_regular_2d();
  const hot_test::OwnStars own = hot_test::own_stars(mesh);
  const auto lib = hot::hot22_energies(mesh);
  EXPECT_LT(own.energy[0], 0) << "the plain *0 with DEC closure is negative on this mesh";
  for (int k = 0; k <= 2; ++k)
    EXPECT_NEAR(lib[size_t(k)], kSabotage * own.energy[size_t(k)], 1e-9 * std::abs(own.energy[size_t(k)])) << "*" << k;
}

// Formerly a known library issue (fixed: h is now computed from cross products). On a sliver triangle (angles 0.08,
// 179.77, 0.14 deg; weighted circumcentre ~31 away), hot22_simplex_energy(*2) = 0.0159582922822 but the exact value
// (rational arithmetic on these doubles) is 0.0159581861756: relative error 6.6e-6. Cause:
// src/core/geometry/flag_geometry.hpp, set_height(), takes |A x B| as M = sqrt(saa*sbb - sab*sab) (Gram determinant),
// which loses ~1/sin^2(angle) relative digits (h = 30.2334217870 vs exact 30.2334217891, 6.6e-11); the flag sum then
// cancels terms ~1e3 down to 0.016. Computing M from the cross product (2D: |a0 b1 - a1 b0|; 3D: norm of cross(A, B))
// gives h to 6e-16.
constexpr double kSliver[9] = {0.66244306797003849, 0.95234328434580573, 0.0068387314030749257,
                               0.78713714389701528, 0.94341473037276413, 0.0055374755716767581,
                               0.85783387518289134, 0.93863260802529291, 0.0017900908349960329};
constexpr double kSliverExactStar2 = 0.01595818617557786;

TEST(Sliver, IndependentReferenceIsAccurateOnTheSliver) {
  std::vector<Vec> p;
  std::vector<double> w;
  for (int a = 0; a < 3; ++a) {
    p.push_back(Eigen::Vector2d(kSliver[3 * a], kSliver[3 * a + 1]));
    w.push_back(kSliver[3 * a + 2]);
  }
  EXPECT_NEAR(hot_test::second_moment(p, hot_test::circumcenter(p, w)), kSabotage * kSliverExactStar2,
              1e-9 * kSliverExactStar2);
}

TEST(Sliver, LibrarySliverTriangleEnergyIsAccurate) {
  double pts[6], w[3];
  for (int a = 0; a < 3; ++a) {
    pts[2 * a] = kSliver[3 * a];
    pts[2 * a + 1] = kSliver[3 * a + 1];
    w[a] = kSliver[3 * a + 2];
  }
  const double lib = hot::hot22_simplex_energy(2, 2, pts, w, hot::hot22_coefficients(2, 2), nullptr, nullptr);
  EXPECT_NEAR(lib, kSabotage * kSliverExactStar2, 1e-9 * kSliverExactStar2);
}

// ---------------------------------------------------------------------------------------------------
// 8. *0 by Monte Carlo over power cells.

// Exact power-nearest queries: a regular grid over a box, each cell holding every vertex that can be
// power-nearest somewhere in it (min over the cell of its power <= the smallest max over the cell of any
// vertex's power).
struct PowerLocator {
  int dim = 2, n = 0;
  Vec lo, hi, step;
  std::array<int, 3> cells{1, 1, 1};
  std::vector<double> x, a;  // coordinates, |x|^2 - w
  std::vector<std::vector<int>> candidates;

  PowerLocator(const hot::Mesh& mesh, const Vec& lo_, const Vec& hi_, int per_axis)
      : dim(mesh.dim), n(mesh.num_vertices()), lo(lo_), hi(hi_) {
    step = (hi - lo) / per_axis;
    for (int c = 0; c < dim; ++c) cells[size_t(c)] = per_axis;
    for (int i = 0; i < n; ++i) {
      double sq = 0;
      for (int c = 0; c < dim; ++c) {
        x.push_back(mesh.point(i)[c]);
        sq += mesh.point(i)[c] * mesh.point(i)[c];
      }
      a.push_back(sq - hot_test::weight_of(mesh, i));
    }
    const int total = num_cells();
    candidates.resize(size_t(total));
    std::vector<double> dmin(static_cast<size_t>(n)), dmax(static_cast<size_t>(n));
    for (int cell = 0; cell < total; ++cell) {
      const Vec clo = cell_lo(cell), chi = clo + step;
      double bound = 1e300;
      for (int i = 0; i < n; ++i) {
        double mn = 0, mx = 0;
        for (int c = 0; c < dim; ++c) {
          const double v = x[size_t(dim * i + c)];
          const double near = std::clamp(v, clo(c), chi(c));
          const double far = std::max(std::abs(v - clo(c)), std::abs(v - chi(c)));
          mn += (v - near) * (v - near);
          mx += far * far;
        }
        const double w = hot_test::weight_of(mesh, i);
        dmin[size_t(i)] = mn - w;
        dmax[size_t(i)] = mx - w;
        bound = std::min(bound, dmax[size_t(i)]);
      }
      for (int i = 0; i < n; ++i)
        if (dmin[size_t(i)] <= bound + 1e-12) candidates[size_t(cell)].push_back(i);
    }
  }
  int num_cells() const { return cells[0] * cells[1] * (dim == 3 ? cells[2] : 1); }
  Vec cell_lo(int cell) const {
    Vec v(dim);
    for (int c = 0; c < dim; ++c) {
      v(c) = lo(c) + step(c) * (cell % cells[size_t(c)]);
      cell /= cells[size_t(c)];
    }
    return v;
  }
  // power-nearest vertex of y, which lies in `cell`
  int nearest(int cell, const double* y) const {
    int best = -1;
    double bv = 1e300;
    for (int i : candidates[size_t(cell)]) {
      double v = a[size_t(i)];
      for (int c = 0; c < dim; ++c) v -= 2 * y[c] * x[size_t(dim * i + c)];
      if (v < bv) {
        bv = v;
        best = i;
      }
    }
    return best;
  }
};

struct McResult {
  double integral = 0, se = 0;  // of |y - x_nearest|^2 over the cells of included vertices
  double volume = 0, volume_se = 0;
};

// Stratified Monte Carlo over the box: `per_cell` uniform samples in every locator cell; the standard error
// is sqrt(sum_cells |C|^2 s_C^2 / n_C) with the within-cell sample variances s_C^2.
McResult power_cell_monte_carlo(const hot::Mesh& mesh, const PowerLocator& loc, const std::vector<char>& include,
                                int per_cell, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int dim = mesh.dim;
  const double cell_volume = loc.step.prod();
  McResult r;
  double var = 0, var_v = 0;
  double y[3];
  for (int cell = 0; cell < loc.num_cells(); ++cell) {
    const Vec clo = loc.cell_lo(cell);
    double s1 = 0, s2 = 0, v1 = 0;
    for (int q = 0; q < per_cell; ++q) {
      for (int c = 0; c < dim; ++c) y[c] = clo(c) + loc.step(c) * u(rng);
      const int i = loc.nearest(cell, y);
      if (!include[size_t(i)]) continue;
      double f = 0;
      for (int c = 0; c < dim; ++c) f += (y[c] - mesh.point(i)[c]) * (y[c] - mesh.point(i)[c]);
      s1 += f;
      s2 += f * f;
      v1 += 1;
    }
    const double mean = s1 / per_cell, mean_v = v1 / per_cell;
    r.integral += cell_volume * mean;
    r.volume += cell_volume * mean_v;
    const double s2c = (s2 - per_cell * mean * mean) / (per_cell - 1);
    const double s2v = (v1 - per_cell * mean_v * mean_v) / (per_cell - 1);
    var += cell_volume * cell_volume * std::max(s2c, 0.0) / per_cell;
    var_v += cell_volume * cell_volume * std::max(s2v, 0.0) / per_cell;
  }
  r.se = std::sqrt(var);
  r.volume_se = std::sqrt(var_v);
  return r;
}

void expect_mc_match(double got, double mc, double se, double total, const std::string& what) {
  const double diff = std::abs(got - mc);
  EXPECT_LT(diff, 5 * se) << what << ": library " << got << " vs Monte Carlo " << mc << " (se " << se << ")";
  EXPECT_LT(diff, 0.01 * total) << what;
  std::printf("  %-40s library %.10g  MC %.10g  diff/se %.2f  se/total %.2e\n", what.c_str(), got, mc, diff / se,
              se / total);
}

// (a) Any weights, any boundary: the power cells of INTERIOR vertices are exactly their dual cells; Monte
// Carlo integrates |y - x_i|^2 over them (a box holding every circumcentre), and the boundary vertices' DEC
// cells (closed by boundary-face circumcentres) are added from the independent chain construction.
class InteriorPowerCells : public ::testing::TestWithParam<int> {};

TEST_P(InteriorPowerCells, MonteCarloPlusBoundaryFlagsMatchesStar0) {
  const int dim = GetParam();
  const auto start = std::chrono::steady_clock::now();
  const hot::Mesh mesh = dim == 2 ? checked_regular(2, 200, 2001, 1.5) : checked_regular(3, 150, 2002, 1.5);
  const hot_test::OwnStars own = hot_test::own_stars(mesh);
  EXPECT_GT(own.outcentred, 0);
  const int n = mesh.num_vertices();
  std::vector<char> include(size_t(n), 0);
  int interior = 0;
  for (int i = 0; i < n; ++i) {
    include[size_t(i)] = own.faces.referenced[size_t(i)] && !own.faces.boundary_vertex[size_t(i)];
    interior += include[size_t(i)];
  }
  EXPECT_GT(interior, n / 3);
  // box: the points and every circumcentre of a simplex touching an interior vertex
  Vec lo = Vec::Constant(dim, 0.0), hi = Vec::Constant(dim, 1.0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    bool touches = false;
    for (int a = 0; a <= dim; ++a) touches |= bool(include[size_t(mesh.simplex(t)[a])]);
    if (!touches) continue;
    lo = lo.cwiseMin(own.top_center[size_t(t)]);
    hi = hi.cwiseMax(own.top_center[size_t(t)]);
  }
  lo.array() -= 1e-3;
  hi.array() += 1e-3;
  const PowerLocator loc(mesh, lo, hi, dim == 2 ? 100 : 24);
  const long samples = dim == 2 ? 2000000 : 4000000;
  const McResult mc = power_cell_monte_carlo(mesh, loc, include, int(samples / loc.num_cells()), 77 + dim);

  const double star0 = hot::hot22_energies(mesh)[0];
  double boundary_part = 0;
  for (int i = 0; i < n; ++i)
    if (own.faces.referenced[size_t(i)] && !include[size_t(i)]) boundary_part += own.dual_int[0][size_t(i)];
  expect_mc_match(kSabotage * star0 - boundary_part, mc.integral, mc.se, star0,
                  "*0 over interior power cells, " + std::to_string(dim) + "D");
  // and the dual volumes of the interior vertices are their power cells' volumes
  const hot::Complex cx = hot::build_complex(mesh);
  const hot::PrimalDual g = hot::primal_dual_geometry(mesh, cx);
  double vol = 0;
  for (int i = 0; i < n; ++i)
    if (include[size_t(i)]) vol += g.dual_volume[0][size_t(i)];
  expect_mc_match(kSabotage * vol, mc.volume, mc.volume_se, vol, "interior dual volumes");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("  %ld samples, %d cells, %.2f s\n", samples, loc.num_cells(), secs);
}

INSTANTIATE_TEST_SUITE_P(Dims, InteriorPowerCells, ::testing::Values(2, 3),
                         [](const auto& info) { return "d" + std::to_string(info.param); });

// (b) Whole domain: zero-weight points on a fine jittered boundary layer of the unit square / cube and
// weighted random points inside. When (checked below) every top circumcentre lies strictly inside the domain,
// boundary-face / boundary-edge circumcentres lie in the boundary, every boundary vertex lies in its own
// power cell and (3D) the power diagram restricted to each face of the cube is that face's own, the DEC dual
// cells of ALL vertices are exactly the power cells clipped to the domain, and the library's total *0 is
// sum_i int_{V_i cap Omega} |y - x_i|^2.
hot::Mesh boundary_layer_mesh(int dim, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> pos, w;
  const int interior = dim == 2 ? 150 : 120;
  const double margin = dim == 2 ? 0.06 : 0.14;
  const double h = (1 - 2 * margin) * std::pow(double(interior), -1.0 / dim);
  hot_test::framed_points(rng, dim, dim == 2 ? 40 : 8, 0.15, interior, margin, -0.5 * h * h, 0.5 * h * h, pos, w);
  auto r = hot_test::regular(dim, pos, w);
  EXPECT_EQ(hot_test::regularity_problem(r.mesh), "");
  return r.mesh;
}

class BoundaryLayer : public ::testing::TestWithParam<int> {};

TEST_P(BoundaryLayer, WholeDomainMonteCarloMatchesStar0) {
  const int dim = GetParam();
  const auto start = std::chrono::steady_clock::now();
  const hot::Mesh mesh = boundary_layer_mesh(dim, 3000 + unsigned(dim));
  const int n = mesh.num_vertices(), s = dim + 1;
  const hot_test::OwnStars own = hot_test::own_stars(mesh);
  EXPECT_GT(own.outcentred, 0);
  // --- preconditions ---
  const double eps = 1e-9;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const Vec& c = own.top_center[size_t(t)];
    ASSERT_GT(c.minCoeff(), eps) << "circumcentre of simplex " << t << " outside the domain";
    ASSERT_LT(c.maxCoeff(), 1 - eps) << "circumcentre of simplex " << t << " outside the domain";
  }
  const auto& F = own.faces;
  for (int f = 0; f < F.count(dim - 1); ++f) {
    if (F.cofaces[size_t(dim - 1)][size_t(f)] != 1) continue;
    std::vector<Vec> p;
    std::vector<double> w;
    for (int v : F.cells[size_t(dim - 1)][size_t(f)]) {
      p.push_back(hot_test::vertex(mesh, v));
      w.push_back(hot_test::weight_of(mesh, v));
    }
    const Vec c = hot_test::circumcenter(p, w);
    if (dim == 2) {
      ASSERT_GT(hot_test::barycentric(p, c).minCoeff(), eps) << "boundary edge circumcentre outside its edge";
    } else {
      // strictly inside the face of the cube that holds F (in its two free coordinates)
      for (int c2 = 0; c2 < 3; ++c2) {
        const bool fixed = p[0](c2) == p[1](c2) && p[0](c2) == p[2](c2) && (p[0](c2) == 0 || p[0](c2) == 1);
        if (fixed) continue;
        ASSERT_GT(c(c2), eps) << "boundary face circumcentre outside the cube face";
        ASSERT_LT(c(c2), 1 - eps) << "boundary face circumcentre outside the cube face";
      }
      // boundary edges on the cube's edges: circumcentre inside the segment
      for (int a = 0; a < 3; ++a) {
        const std::vector<Vec> e{p[size_t(a)], p[size_t((a + 1) % 3)]};
        int fixed = 0;
        for (int c2 = 0; c2 < 3; ++c2)
          fixed += std::abs(e[0](c2) - e[1](c2)) < 1e-15 && (e[0](c2) == 0 || e[0](c2) == 1);
        if (fixed < 2) continue;
        const Vec ce = hot_test::circumcenter(e, {w[size_t(a)], w[size_t((a + 1) % 3)]});
        ASSERT_GT(hot_test::barycentric(e, ce).minCoeff(), eps);
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!F.boundary_vertex[size_t(i)]) continue;
    const Vec xi = hot_test::vertex(mesh, i);
    for (int j = 0; j < n; ++j)
      ASSERT_GE((xi - hot_test::vertex(mesh, j)).squaredNorm() - hot_test::weight_of(mesh, j),
                -hot_test::weight_of(mesh, i) - 1e-15)
          << "boundary vertex " << i << " outside its own power cell";
  }
  if (dim == 3) {  // the power diagram traced on each cube face involves only that face's points
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(0, 1);
    for (int q = 0; q < 60000; ++q) {
      const int axis = q % 3, side = (q / 3) % 2;
      Vec y(3);
      for (int c = 0; c < 3; ++c) y(c) = c == axis ? double(side) : u(rng);
      int best = -1;
      double bv = 1e300;
      for (int j = 0; j < n; ++j) {
        const double v = (y - hot_test::vertex(mesh, j)).squaredNorm() - hot_test::weight_of(mesh, j);
        if (v < bv) {
          bv = v;
          best = j;
        }
      }
      ASSERT_EQ(mesh.point(best)[axis], double(side)) << "a point off the face wins on the face";
    }
  }
  // --- the comparison ---
  std::vector<char> include(size_t(n), 1);
  const PowerLocator loc(mesh, Vec::Zero(dim), Vec::Ones(dim), dim == 2 ? 100 : 24);
  const long samples = dim == 2 ? 2000000 : 4000000;
  const McResult mc = power_cell_monte_carlo(mesh, loc, include, int(samples / loc.num_cells()), 55 + dim);
  EXPECT_NEAR(mc.volume, 1.0, 1e-12);
  const double star0 = hot::hot22_energies(mesh)[0];
  expect_mc_match(kSabotage * star0, mc.integral, mc.se, star0, "*0 whole domain, " + std::to_string(dim) + "D");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("  %d vertices, %d simplices, %ld samples, %.2f s\n", n, mesh.num_simplices(), samples, secs);
  (void)s;
}

INSTANTIATE_TEST_SUITE_P(Dims, BoundaryLayer, ::testing::Values(2, 3),
                         [](const auto& info) { return "d" + std::to_string(info.param); });

// ---------------------------------------------------------------------------------------------------
// 10. Mesh-level gradients against central finite differences; serial == parallel, bitwise.

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

void check_mesh_gradients(const hot::Mesh& mesh0, const std::string& name) {
  const int d = mesh0.dim, amb = mesh0.ambient_dim, n = mesh0.num_vertices();
  const hot_test::Faces faces = hot_test::enumerate_faces(mesh0);
  std::vector<hot::StarMix> mixes;
  for (int k = 0; k <= d; ++k) mixes.push_back(hot::StarMix::single(k));
  hot::StarMix combo;
  for (int k = 0; k <= d; ++k) combo.star_weight[size_t(k)] = 1.0 / (1 + k);
  mixes.push_back(combo);
  hot::EnergyOptions plain;
  plain.grad_positions = plain.grad_weights = false;
  const double step = 1e-6;
  for (size_t mi = 0; mi < mixes.size(); ++mi)
    for (int density = 0; density < 2; ++density) {
      auto eval = [&](const hot::Mesh& m, const hot::EnergyOptions& o) {
        return density ? hot::hot_density(m, mixes[mi], o) : hot::hot22_energy(m, mixes[mi], o);
      };
      const hot::EnergyResult an = eval(mesh0, {});
      ASSERT_EQ(an.grad_positions.size(), size_t(n * amb));
      ASSERT_EQ(an.grad_weights.size(), size_t(n));
      hot::Mesh m = mesh0;
      std::vector<double> fd_x(size_t(n * amb), 0.0), fd_w(size_t(n), 0.0);
      for (int i = 0; i < n; ++i) {
        if (!faces.referenced[size_t(i)]) continue;  // hidden: no influence, gradient must be exactly 0
        for (int c = 0; c <= amb; ++c) {
          double& var = c < amb ? m.positions[size_t(amb * i + c)] : m.weights[size_t(i)];
          const double save = var;
          var = save + step;
          const double ep = eval(m, plain).energy;
          var = save - step;
          const double em = eval(m, plain).energy;
          var = save;
          (c < amb ? fd_x[size_t(amb * i + c)] : fd_w[size_t(i)]) = (ep - em) / (2 * step);
        }
      }
      for (int i = 0; i < n; ++i)
        if (!faces.referenced[size_t(i)]) {
          EXPECT_EQ(an.grad_weights[size_t(i)], 0.0);
          for (int c = 0; c < amb; ++c) EXPECT_EQ(an.grad_positions[size_t(amb * i + c)], 0.0);
        }
      auto rel = [](const std::vector<double>& a, const std::vector<double>& b) {
        double num = 0;
        for (size_t i = 0; i < a.size(); ++i) num = std::max(num, std::abs(a[i] - b[i]));
        return num / max_abs(b);
      };
      std::vector<double> gx = an.grad_positions, gw = an.grad_weights;
      for (double& v : gx) v *= kSabotage;
      for (double& v : gw) v *= kSabotage;
      const double ex = rel(gx, fd_x), ew = rel(gw, fd_w);
      EXPECT_LE(ex, 1e-6) << name << " mix " << mi << (density ? " density" : " energy") << " positions";
      EXPECT_LE(ew, 1e-6) << name << " mix " << mi << (density ? " density" : " energy") << " weights";
      std::printf("  %-10s mix %zu %-7s  rel err positions %.2e  weights %.2e\n", name.c_str(), mi,
                  density ? "density" : "energy", ex, ew);
    }
}

TEST(Gradients, MeshLevelGradientsMatchCentralFiniteDifferences) {
  check_mesh_gradients(checked_regular(2, 60, 4001, 1.5), "regular2d");
  check_mesh_gradients(checked_regular(3, 40, 4002, 1.5), "regular3d");
  check_mesh_gradients(hot_test::bumpy_surface(5, 5, 0.3, 0.8, 0.3, 4003), "surface");
}

void expect_bitwise_equal(const hot::EnergyResult& a, const hot::EnergyResult& b, const std::string& what) {
  EXPECT_EQ(std::memcmp(&a.energy, &b.energy, sizeof(double)), 0) << what << ": " << a.energy << " vs " << b.energy;
  ASSERT_EQ(a.grad_positions.size(), b.grad_positions.size());
  ASSERT_EQ(a.grad_weights.size(), b.grad_weights.size());
  EXPECT_EQ(std::memcmp(a.grad_positions.data(), b.grad_positions.data(), a.grad_positions.size() * sizeof(double)), 0)
      << what;
  EXPECT_EQ(std::memcmp(a.grad_weights.data(), b.grad_weights.data(), a.grad_weights.size() * sizeof(double)), 0)
      << what;
}

TEST(Gradients, SerialAndParallelEvaluationAreBitwiseIdentical) {
  // several summation chunks (> 2048 top simplices each)
  const std::vector<NamedMesh> meshes{{"grid2d", hot_test::perturbed_grid_2d(64, 50, 0.35, 0.8, 4101), false},
                                      {"grid3d", hot_test::perturbed_grid_3d(11, 0.3, 0.8, 4102), false},
                                      {"surface", hot_test::bumpy_surface(70, 50, 0.3, 0.8, 0.3, 4103), false}};
  for (const auto& [name, mesh, regular] : meshes) {
    ASSERT_GT(mesh.num_simplices(), 3 * 2048);
    hot::StarMix mix;
    for (int k = 0; k <= mesh.dim; ++k) mix.star_weight[size_t(k)] = 1.0 + k;
    hot::EnergyOptions par, ser;
    ser.parallel = false;
    const auto e1 = hot::hot22_energy(mesh, mix, par), e2 = hot::hot22_energy(mesh, mix, ser);
    auto e3 = hot::hot22_energy(mesh, mix, par);
    if (kSabotage != 1.0) e3.grad_weights[7] = std::nextafter(e3.grad_weights[7], 1e300);  // one ulp must show
    expect_bitwise_equal(e1, e2, name + " energy parallel vs serial");
    expect_bitwise_equal(e1, e3, name + " energy parallel twice");
    expect_bitwise_equal(hot::hot_density(mesh, mix, par), hot::hot_density(mesh, mix, ser),
                         name + " density parallel vs serial");
    // the serial result itself is right (not just reproducible)
    const double own = [&] {
      const auto o = hot_test::own_stars(mesh);
      double e = 0;
      for (int k = 0; k <= mesh.dim; ++k) e += (1.0 + k) * o.energy[size_t(k)];
      return e;
    }();
    // 4e-9: one sliver of grid3d (circumcentre ~600 edge lengths away) carries a rounding error of 1.2e-8 of
    // its own energy in double whatever the formula (measured against long double), 1e-9 of the total.
    EXPECT_NEAR(e2.energy, kSabotage * own, 4e-9 * own) << name;
  }
}

// ---------------------------------------------------------------------------------------------------
// 11. Rigid motions, uniform scaling, weight shifts.

TEST(Invariance, RigidMotionsScalingAndWeightShifts) {
  std::mt19937_64 rng(5001);
  std::normal_distribution<double> g(0, 1);
  const std::vector<NamedMesh> meshes{{"regular2d", checked_regular(2, 120, 5002, 1.5), true},
                                      {"regular3d", checked_regular(3, 80, 5003, 1.5), true},
                                      {"surface", hot_test::bumpy_surface(8, 7, 0.3, 0.8, 0.3, 5004), false}};
  for (const auto& [name, mesh, regular] : meshes) {
    const int d = mesh.dim, amb = mesh.ambient_dim, n = mesh.num_vertices();
    const auto base = hot::hot22_energies(mesh);
    hot::StarMix mix;
    for (int k = 0; k <= d; ++k) mix.star_weight[size_t(k)] = 1.0;
    const double base_density = hot::hot_density(mesh, mix, {}).energy;
    // random rotation (det +1) and translation
    Eigen::MatrixXd A(amb, amb);
    for (int i = 0; i < amb * amb; ++i) A.data()[i] = g(rng);
    Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
    if (Q.determinant() < 0) Q.col(0) *= -1;
    Vec shift(amb);
    for (int c = 0; c < amb; ++c) shift(c) = 3 * g(rng);
    hot::Mesh moved = mesh, scaled = mesh, shifted = mesh, mirrored = mesh;
    const double s = 1.7, dw = 0.37 / n;
    for (int i = 0; i < n; ++i) {
      const Vec x = hot_test::vertex(mesh, i), y = Q * x + shift;
      for (int c = 0; c < amb; ++c) {
        moved.positions[size_t(amb * i + c)] = y(c);
        scaled.positions[size_t(amb * i + c)] = s * x(c);
      }
      mirrored.positions[size_t(amb * i)] = -x(0);
      scaled.weights[size_t(i)] = s * s * mesh.weights[size_t(i)];
      shifted.weights[size_t(i)] = mesh.weights[size_t(i)] + dw;
    }
    const auto rot = hot::hot22_energies(moved), sc = hot::hot22_energies(scaled), sh = hot::hot22_energies(shifted),
               mi = hot::hot22_energies(mirrored);
    for (int k = 0; k <= d; ++k) {
      const double e = base[size_t(k)];
      ASSERT_GT(e, 0) << name;
      EXPECT_NEAR(rot[size_t(k)], kSabotage * e, 1e-10 * e) << name << " rigid motion *" << k;
      EXPECT_NEAR(mi[size_t(k)], kSabotage * e, 1e-12 * e) << name << " reflection *" << k;
      EXPECT_NEAR(sc[size_t(k)], kSabotage * std::pow(s, d + 2) * e, 1e-10 * std::pow(s, d + 2) * e)
          << name << " scaling *" << k;
      EXPECT_NEAR(sh[size_t(k)], kSabotage * e, 1e-9 * e) << name << " weight shift *" << k;
    }
    EXPECT_NEAR(hot::hot_density(moved, mix, {}).energy, kSabotage * base_density, 1e-10 * base_density) << name;
    EXPECT_NEAR(hot::hot_density(scaled, mix, {}).energy, kSabotage * s * s * base_density,
                1e-10 * s * s * base_density)
        << name;
  }
}

}  // namespace
