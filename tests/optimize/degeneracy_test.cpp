// One degeneracy test everywhere (issue 14): a simplex right at predicates.hpp's threshold is refused, and one
// an ulp above it accepted, by every part of hot that decides "degenerate simplex" — the energies (one simplex,
// the packed kernels of every instruction set, HOT_{1,1}), the circumcentres, the mesh validation, the
// primal-dual geometry and the statistics, the *d weights, the dual lengths of the weight solver, and the
// optimiser's stages (its energy evaluation, the reprojection, the ODT targets).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/hot11.hpp"
#include "hot/core/predicates.hpp"
#include "hot/core/stard_weights.hpp"
#include "hot/core/stats.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"

namespace {

// A tetrahedron whose vertex 3 is z above the plane of the others, near the face x = 1 of the box [-1, 1]^3,
// with the weight that puts its circumcentre inside the box whatever z (c = (0.625, 0.25, z/2)). Every
// coordinate is a binary fraction, so the edge vectors and det = 0.25 z are exact: det <= kDegenerate l^3
// (l^2 = 0.25, the largest squared edge from vertex 0) exactly when z <= kDegenerate / 2.
hot::Mesh thin_tetrahedron(double z) {
  hot::Mesh m;
  m.dim = m.ambient_dim = 3;
  m.positions = {0.875, 0, 0, 0.875, 0.5, 0, 0.375, 0, 0, 0.75, 0.25, z};
  m.weights = {0, 0, 0, -0.109375};
  m.simplices = {0, 1, 2, 3};
  return m;
}
// The same in 2D (det = z, l = 1; the weight puts the circumcentre at (0.5, 0)) and as a triangle in R^3.
hot::Mesh thin_triangle(double z, int ambient) {
  hot::Mesh m;
  m.dim = 2;
  m.ambient_dim = ambient;
  m.positions =
      ambient == 2 ? std::vector<double>{0, 0, 1, 0, 0.375, z} : std::vector<double>{0, 0, 0, 1, 0, 0, 0.375, z, 0};
  m.weights = {0, 0, -0.234375};
  m.simplices = {0, 1, 2};
  return m;
}

bool throws(const std::function<void()>& f) {
  try {
    f();
  } catch (const hot::GeometryError&) {
    return true;
  }
  return false;
}

// Every decision on one mesh of one simplex, and the predicate's; all must be `degenerate`.
void expect_all_agree(const hot::Mesh& mesh, bool degenerate, const std::string& what) {
  SCOPED_TRACE(what);
  const int d = mesh.dim, amb = mesh.ambient_dim;
  const double* p = mesh.positions.data();
  const double* w = mesh.weights.data();
  ASSERT_EQ(hot::is_degenerate_simplex(d, amb, p), degenerate);
  double c[3], bary[4];
  EXPECT_EQ(!hot::weighted_circumcenter(amb, d, p, w, c), degenerate) << "weighted_circumcenter";
  EXPECT_EQ(!hot::weighted_circumcenter_barycentric(amb, d, p, w, bary), degenerate) << "barycentric";
  EXPECT_EQ(!std::isfinite(hot::weighted_circumcenters(mesh)[0]), degenerate) << "weighted_circumcenters";
  hot::SimplexDistances dist;
  EXPECT_EQ(!hot::simplex_distances(d, amb, p, w, dist), degenerate) << "simplex_distances";
  EXPECT_EQ(!hot::mesh_problem(mesh).empty(), degenerate) << "mesh_problem: " << hot::mesh_problem(mesh);
  EXPECT_EQ(throws([&] { hot::primal_dual_geometry(mesh, hot::build_complex(mesh)); }), degenerate) << "primal_dual";
  EXPECT_EQ(throws([&] { hot::mesh_stats(mesh); }), degenerate) << "mesh_stats";
  for (int k = 0; k <= d; ++k) {
    const auto coef = hot::hot22_coefficients(d, k);
    EXPECT_EQ(!std::isfinite(hot::hot22_simplex_energy(d, amb, p, w, coef, nullptr, nullptr)), degenerate) << "*" << k;
    EXPECT_EQ(!std::isfinite(hot::hot11_simplex_energy(d, amb, p, w, k, nullptr, nullptr)), degenerate)
        << "HOT11 *" << k;
    EXPECT_EQ(throws([&] { hot::hot11_energy(mesh, k); }), degenerate) << "hot11_energy *" << k;
  }
  // the mesh sums (the packed kernels in 3D: every instruction set this machine runs)
  for (const char* isa : {"baseline", "avx2", "avx512", ""}) {
    if (*isa)
      setenv("HOT_SIMD", isa, 1);
    else
      unsetenv("HOT_SIMD");
    bool ran = true, threw = false;
    try {
      hot::hot22_energy(mesh, hot::StarMix::single(d), {});
    } catch (const hot::GeometryError&) {
      threw = true;
    } catch (const hot::Error&) {  // not built or not on this CPU
      ran = false;
    }
    if (ran) {
      EXPECT_EQ(threw, degenerate) << "hot22_energy HOT_SIMD=" << isa;
    }
  }
  unsetenv("HOT_SIMD");
  hot::StarMix mix;
  mix.star_weight = {1, 1, 1, 1};
  // the optimiser's evaluation (hot_density; an energy that throws is an infinite one there)
  EXPECT_EQ(throws([&] { hot::hot_density(mesh, mix, {}); }), degenerate) << "hot_density";
  if (amb != d) return;
  EXPECT_EQ(throws([&] { hot::stard_weights_global(mesh); }), degenerate) << "stard_weights_global";
  EXPECT_EQ(throws([&] { hot::interior_dual_lengths(mesh); }), degenerate) << "interior_dual_lengths";
  std::vector<double> volume, centroid;
  EXPECT_EQ(throws([&] { hot::dual_cell_centroids(mesh, volume, centroid); }), degenerate) << "dual_cell_centroids";
  // ODT targets: a degenerate simplex has no circumcentre and moves no vertex
  const std::vector<double> odt = hot::stages::odt_targets(mesh);
  for (double x : odt) EXPECT_TRUE(std::isfinite(x)) << "odt_targets";
  EXPECT_EQ(odt == mesh.positions, degenerate) << "odt_targets";
}

TEST(Degeneracy, EveryDecisionAgreesAtTheThreshold) {
  const double z3 = hot::tolerance::kDegenerate / 2, z2 = hot::tolerance::kDegenerate;
  for (bool degenerate : {true, false}) {
    const std::string tag = degenerate ? " at the threshold" : " one ulp above";
    const double up3 = degenerate ? z3 : std::nextafter(z3, 1.0), up2 = degenerate ? z2 : std::nextafter(z2, 1.0);
    expect_all_agree(thin_tetrahedron(up3), degenerate, "tetrahedron" + tag);
    expect_all_agree(thin_triangle(up2, 2), degenerate, "triangle" + tag);
    expect_all_agree(thin_triangle(up2, 3), degenerate, "triangle in R^3" + tag);
  }
  // and around it, where the decisions depend on the rounding of the edge vectors: shifted copies
  for (int i = -20; i <= 20; ++i) {
    hot::Mesh m = thin_tetrahedron(z3 * (1 + 1e-3 * i));
    for (size_t c = 0; c < m.positions.size(); ++c) m.positions[c] = m.positions[c] * 0.7 - 0.1;
    for (double& w : m.weights) w *= 0.49;
    expect_all_agree(m, hot::is_degenerate_simplex(3, 3, m.positions.data()),
                     "shifted tetrahedron " + std::to_string(i));
  }
}

// The reprojection (Section 4.1, rule (c)): a vertex near the boundary goes onto it when an adjacent simplex
// has no circumcentre, and stays when the circumcentre is inside the domain.
TEST(Degeneracy, ReprojectionAgreesAtTheThreshold) {
  const auto box = hot::make_analytic_domain("box");
  for (bool degenerate : {true, false}) {
    const double z =
        degenerate ? hot::tolerance::kDegenerate / 2 : std::nextafter(hot::tolerance::kDegenerate / 2, 1.0);
    hot::RestrictedTriangulation rt;
    rt.mesh = thin_tetrahedron(z);
    rt.neighbors.assign(4, -1);
    rt.on_hull.assign(4, 0);
    hot::stages::VertexInfo info = hot::stages::vertex_info(rt);
    info.boundary_vertex.assign(4, 0);  // as if the tetrahedron were inside a mesh: only rule (c) is left
    std::vector<double> x = rt.mesh.positions;
    EXPECT_EQ(hot::stages::reproject(*box, rt, info, x, {}) > 0, degenerate);
  }
}

}  // namespace
