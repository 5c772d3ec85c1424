// The HOT optimiser (Fig. 3) and its CVT / ODT baselines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/hot11.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stats.hpp"

namespace {

struct OptimizedMesh {
  hot::OptimizeResult result;
  std::unique_ptr<hot::Domain> domain;
};

OptimizedMesh run(const std::string& domain_name, int n, const std::string& method, hot::Variables vars, int star,
                  int iterations, int init_iterations = 5, hot::HotEnergy energy = hot::HotEnergy::hot22) {
  OptimizedMesh r;
  r.domain = hot::make_domain(domain_name);
  const std::vector<double> x = hot::sample_domain(*r.domain, n, 42);
  hot::OptimizeOptions o;
  o.method = hot::parse_method(method);
  o.init = hot::Method::cvt;
  o.variables = vars;
  o.iterations = iterations;
  o.init_iterations = init_iterations;
  o.mix = hot::StarMix::single(star, energy);
  o.relative_tolerance = 1e-12;
  r.result = hot::optimize_mesh(*r.domain, x, {}, o);
  return r;
}

void expect_valid_output(const OptimizedMesh& r) {
  const hot::Mesh& mesh = r.result.mesh;
  ASSERT_GT(mesh.num_simplices(), 0);
  EXPECT_EQ(hot::mesh_problem(mesh), "");  // no degenerate simplex, indices fine
  const int d = mesh.dim, s = d + 1;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    double pts[12];
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(mesh.simplex(t)[a]), d, pts + a * d);
    EXPECT_GT(hot::signed_volume(d, pts), 0) << "inverted simplex " << t;
  }
  for (int i = 0; i < mesh.num_vertices(); ++i) EXPECT_TRUE(r.domain->contains(mesh.point(i))) << "vertex " << i;
}

TEST(HotOptimizer, EnergyNeverIncreasesAcrossAcceptedSteps) {
  for (int star : {1, 2}) {
    const OptimizedMesh r = run("disk", 150, "hot", hot::Variables::both, star, 25);
    double last = r.result.history.front().energy;
    int accepted = 0;
    bool hot_phase = false;
    for (const auto& rec : r.result.history) {
      if (rec.phase != hot::Phase::positions && rec.phase != hot::Phase::weights) continue;
      if (!hot_phase) {
        hot_phase = true;
        last = rec.energy;
      }
      EXPECT_LE(rec.energy, last * (1 + 1e-14)) << "iteration " << rec.iteration << " " << hot::to_string(rec.phase);
      last = rec.energy;
      accepted += rec.accepted;
    }
    EXPECT_GT(accepted, 10) << "star " << star;
    EXPECT_LT(r.result.final_energy, r.result.initial_energy);
    expect_valid_output(r);
  }
}

TEST(HotOptimizer, Star0WithEqualWeightsAndPositionsGivesACentroidalVoronoiTessellation) {
  const OptimizedMesh r = run("square", 120, "hot", hot::Variables::positions, 0, 800, 20);
  const hot::Mesh& mesh = r.result.mesh;
  std::vector<double> vol, cen;
  hot::dual_cell_centroids(mesh, vol, cen);
  const hot::Complex cx = hot::build_complex(mesh);
  const double h = std::sqrt(4.0 / 120);
  // Vertices of simplices with a boundary facet are excluded: there the ghost dual vertices (Section 4.1)
  // change the energy, so its minimiser is not centroidal (the paper: other boundary conditions lead to
  // HOT meshes that are not CVT).
  std::vector<char> near_boundary(size_t(mesh.num_vertices()), 0);
  for (int t = 0; t < mesh.num_simplices(); ++t)
    for (int a = 0; a < 3; ++a)
      if (r.result.neighbors[3 * size_t(t) + size_t(a)] < 0)
        for (int b = 0; b < 3; ++b) near_boundary[size_t(mesh.simplex(t)[b])] = 1;
  double worst = 0;
  int interior = 0;
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    if (near_boundary[size_t(i)] || vol[size_t(i)] <= 0) continue;
    ++interior;
    const double dx = mesh.point(i)[0] - cen[2 * size_t(i)], dy = mesh.point(i)[1] - cen[2 * size_t(i) + 1];
    worst = std::max(worst, std::hypot(dx, dy));
  }
  EXPECT_GT(interior, 20);
  EXPECT_LT(worst, 1e-3 * h) << "an interior vertex is away from its cell centroid";
  for (double w : mesh.weights) EXPECT_EQ(w, 0.0);
}

TEST(HotOptimizer, HotReducesOutcenteredTrianglesAgainstCvt) {
  const OptimizedMesh cvt = run("disk", 200, "cvt", hot::Variables::both, 2, 30);
  const OptimizedMesh both = run("disk", 200, "hot", hot::Variables::both, 2, 60, 30);
  const auto a = hot::mesh_stats(cvt.result.mesh), b = hot::mesh_stats(both.result.mesh);
  EXPECT_LT(b.outcentered, a.outcentered);
  EXPECT_LT(b.hot22[2] / b.volume, a.hot22[2] / a.volume);
  expect_valid_output(cvt);
  expect_valid_output(both);
}

TEST(HotOptimizer, OutputsAreValidInEveryModeIn2DAnd3D) {
  for (auto vars : {hot::Variables::weights, hot::Variables::positions, hot::Variables::both}) {
    expect_valid_output(run("disk", 120, "hot", vars, 1, 10));
    expect_valid_output(run("ball", 150, "hot", vars, 3, 5, 3));
  }
  expect_valid_output(run("box", 150, "odt", hot::Variables::both, 3, 5));
  expect_valid_output(run("square", 150, "odt", hot::Variables::both, 2, 10));
}

TEST(HotOptimizer, Hot11OptimisesItsOwnEnergyNotHot22) {
  // The optimiser's energy is HOT_{1,1} when the mix says so: its recorded energies are HOT11 densities of
  // the meshes it produced (a HOT22 run would record different numbers), and they decrease.
  for (int star : {0, 2}) {
    const OptimizedMesh r = run("disk", 120, "hot", hot::Variables::both, star, 15, 5, hot::HotEnergy::hot11);
    const hot::Mesh& mesh = r.result.mesh;
    hot::EnergyOptions eo;
    eo.grad_positions = eo.grad_weights = false;
    const std::vector<unsigned char> ghost = hot::boundary_facet_masks(2, r.result.neighbors);
    eo.ghost_facets = ghost;
    const double hot11 = hot::hot_density(mesh, hot::StarMix::single(star, hot::HotEnergy::hot11), eo).energy;
    const double hot22 = hot::hot_density(mesh, hot::StarMix::single(star), eo).energy;
    EXPECT_NEAR(r.result.final_energy, hot11, 1e-12 * hot11) << "star " << star;
    EXPECT_GT(std::abs(r.result.final_energy - hot22), 1e-3 * hot22) << "star " << star;
    EXPECT_LT(r.result.final_energy, r.result.initial_energy) << "star " << star;
    expect_valid_output(r);
  }
}

TEST(HotEnergyDispatch, Hot11MixIsTheWeightedSumOfItsStars) {
  const OptimizedMesh r = run("disk", 80, "cvt", hot::Variables::both, 2, 5);
  const hot::Mesh& mesh = r.result.mesh;
  hot::StarMix mix;
  mix.energy = hot::HotEnergy::hot11;
  mix.star_weight = {0.7, 0, 1.3, 0};
  const hot::EnergyResult sum = hot::hot_energy(mesh, mix);
  const hot::EnergyResult e0 = hot::hot11_energy(mesh, 0), e2 = hot::hot11_energy(mesh, 2);
  EXPECT_NEAR(sum.energy, 0.7 * e0.energy + 1.3 * e2.energy, 1e-14 * sum.energy);
  for (size_t i = 0; i < sum.grad_weights.size(); ++i)
    EXPECT_NEAR(sum.grad_weights[i], 0.7 * e0.grad_weights[i] + 1.3 * e2.grad_weights[i], 1e-14);
  for (size_t i = 0; i < sum.grad_positions.size(); ++i)
    EXPECT_NEAR(sum.grad_positions[i], 0.7 * e0.grad_positions[i] + 1.3 * e2.grad_positions[i], 1e-14);
  mix.energy = hot::HotEnergy::hot22;
  EXPECT_NEAR(hot::hot_energy(mesh, mix).energy, hot::hot22_energy(mesh, mix).energy, 0);
  EXPECT_EQ(hot::parse_hot_energy("hot11"), hot::HotEnergy::hot11);
  EXPECT_THROW(hot::parse_hot_energy("hot33"), hot::Error);
}

TEST(HotOptimizer, ResultsAreDeterministic) {
  const OptimizedMesh a = run("disk", 100, "hot", hot::Variables::both, 1, 8);
  const OptimizedMesh b = run("disk", 100, "hot", hot::Variables::both, 1, 8);
  EXPECT_EQ(a.result.mesh.positions, b.result.mesh.positions);
  EXPECT_EQ(a.result.mesh.weights, b.result.mesh.weights);
  EXPECT_EQ(a.result.mesh.simplices, b.result.mesh.simplices);
}

}  // namespace

// A CAD part whose ODT ends in a 2-cycle (bench/cad/filleted_block.geo, surface made by Gmsh as
// bench/cad/make-parts.sh makes it; 500 vertices: a few vertices on its fillets alternate between two places):
// ended at the cycle, the ODT gives the mesh it gives when the cycle runs on until the stall, in fewer iterations.
TEST(OdtBaseline, EndsAtATwoCycleOnTheMeshTheStallEndsOn) {
  if (std::system("command -v gmsh > /dev/null 2>&1") != 0) GTEST_SKIP() << "gmsh is not installed";
  const std::string stl = testing::TempDir() + "/hot_filleted_block.stl";
  const std::string gmsh = "gmsh " + std::string(HOT_SOURCE_DIR) +
                           "/bench/cad/filleted_block.geo -2 -clcurv 24 -clmax 1.94 -v 0 -format stl "
                           "-string 'Mesh.StlOneSolidPerSurface=1;' -o " +
                           stl + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(gmsh.c_str()), 0);
  const auto domain = hot::make_domain(stl);
  const std::vector<double> x = hot::lattice_sample_domain(*domain, 500, 1);
  const std::vector<double> w(x.size() / 3, 0.0);
  hot::OptimizeOptions o;
  o.method = hot::Method::odt;
  const hot::OptimizeResult cycled = hot::optimize_mesh(*domain, x, w, o);
  o.end_at_cycles = false;
  const hot::OptimizeResult stalled = hot::optimize_mesh(*domain, x, w, o);
  std::remove(stl.c_str());
  EXPECT_NE(cycled.stop_detail.find("alternated between two places"), std::string::npos) << cycled.stop_detail;
  EXPECT_EQ(stalled.stop_detail, "the largest moves stopped decreasing");
  EXPECT_LT(cycled.history.size() + 10, stalled.history.size());
  ASSERT_EQ(cycled.mesh.positions.size(), stalled.mesh.positions.size());
  const double h = hot::lattice_edge(*domain, 500);
  double farthest = 0;
  for (size_t i = 0; i < cycled.mesh.positions.size(); ++i)
    farthest = std::max(farthest, std::abs(cycled.mesh.positions[i] - stalled.mesh.positions[i]));
  EXPECT_LT(farthest, 1e-6 * h);
  EXPECT_EQ(cycled.mesh.simplices, stalled.mesh.simplices);
}
