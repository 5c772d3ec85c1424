// Graded meshes: the Lloyd / ODT targets under the energy density rho = h^-(d+2) (stages.hpp), and the
// optimiser with OptimizeOptions::sizing: the measured edge lengths follow h (the reason for the exponent
// d+2, docs/design.md "Sizing fields": with h^-d they would follow h^(d/(d+2))).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

#include "hot/core/domain.hpp"
#include "hot/io/sizing.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"

namespace {

// A regular grid of [0,1]^d (2D: two triangles per square, 3D: six Kuhn tetrahedra per cube).
hot::Mesh grid(int dim, int n) {
  hot::Mesh mesh;
  mesh.dim = mesh.ambient_dim = dim;
  const int m = n + 1;
  for (int k = 0; k < (dim == 3 ? m : 1); ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        mesh.positions.push_back(double(i) / n);
        mesh.positions.push_back(double(j) / n);
        if (dim == 3) mesh.positions.push_back(double(k) / n);
      }
  mesh.weights.assign(size_t(mesh.num_vertices()), 0.0);
  auto id = [&](int i, int j, int k) { return i + m * (j + m * k); };
  if (dim == 2) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (int v :
             {id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0), id(i, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0)})
          mesh.simplices.push_back(v);
  } else {
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          for (const auto& pm : perms) {
            int c[3] = {i, j, k};
            mesh.simplices.push_back(id(c[0], c[1], c[2]));
            for (int s = 0; s < 3; ++s) ++c[pm[s]], mesh.simplices.push_back(id(c[0], c[1], c[2]));
          }
  }
  hot::orient_positively(mesh);
  return mesh;
}

// (d) On a regular grid the plain targets leave interior vertices (nearly) in place; with h smaller at
// x = 0 every interior vertex's target moves towards x = 0, the dense side.
TEST(DensityTargets, LloydAndOdtMoveVerticesTowardTheDenseRegion) {
  for (int dim : {2, 3}) {
    const int n = dim == 2 ? 10 : 5;
    const hot::Mesh mesh = grid(dim, n);
    const auto field = hot::make_sizing_field("0.05 + 0.3*x", dim);
    const auto uniform = hot::make_sizing_field("0.05", dim);
    for (bool lloyd : {true, false}) {
      const std::vector<double> plain = lloyd ? hot::stages::lloyd_targets(mesh) : hot::stages::odt_targets(mesh);
      const std::vector<double> graded =
          lloyd ? hot::stages::lloyd_targets(mesh, field.get()) : hot::stages::odt_targets(mesh, field.get());
      // a uniform field: the plain targets, bitwise
      EXPECT_EQ(lloyd ? hot::stages::lloyd_targets(mesh, uniform.get()) : hot::stages::odt_targets(mesh, uniform.get()),
                plain);
      int interior = 0, toward = 0;
      double mean_move = 0;
      for (int i = 0; i < mesh.num_vertices(); ++i) {
        const double* p = mesh.point(i);
        bool inside = true;
        for (int c = 0; c < dim; ++c) inside = inside && p[c] > 1e-9 && p[c] < 1 - 1e-9;
        if (!inside) continue;
        ++interior;
        const double plain_move = plain[size_t(i * dim)] - p[0], move = graded[size_t(i * dim)] - p[0];
        EXPECT_LT(std::abs(plain_move), 1e-12) << "plain target of a regular grid vertex";
        toward += move < -1e-6 / n;
        mean_move += move * n / interior;
      }
      EXPECT_EQ(toward, interior) << dim << "D " << (lloyd ? "Lloyd" : "ODT")
                                  << ": not every vertex moved toward x = 0";
      std::printf("%dD %s targets with h = 0.05 + 0.3x: mean move in x %.3f spacings\n", dim, lloyd ? "Lloyd" : "ODT",
                  mean_move);
    }
  }
}

// Slope of log(edge length) against log(h at the edge's midpoint), over the edges away from the boundary.
double edge_length_slope(const hot::Mesh& mesh, const hot::SizingField& field, const hot::Domain& domain) {
  std::set<std::pair<int, int>> edges;
  const int d = mesh.dim, s = d + 1;
  for (int t = 0; t < mesh.num_simplices(); ++t)
    for (int a = 0; a < s; ++a)
      for (int b = a + 1; b < s; ++b) edges.insert(std::minmax(mesh.simplex(t)[a], mesh.simplex(t)[b]));
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (const auto& [i, j] : edges) {
    double mid[3], q[3], len = 0;
    for (int c = 0; c < d; ++c) {
      mid[c] = 0.5 * (mesh.point(i)[c] + mesh.point(j)[c]);
      len += (mesh.point(i)[c] - mesh.point(j)[c]) * (mesh.point(i)[c] - mesh.point(j)[c]);
    }
    domain.project_to_boundary(mid, q);
    double to_boundary = 0;
    for (int c = 0; c < d; ++c) to_boundary += (q[c] - mid[c]) * (q[c] - mid[c]);
    const double h = field.size(mid);
    if (std::sqrt(to_boundary) < 0.15) continue;  // the boundary rows (~2 spacings): their own spacing rule
    const double x = std::log(h), y = 0.5 * std::log(len);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++count;
  }
  return (count * sxy - sx * sy) / (count * sxx - sx * sx);
}

// The must-show of the exponent: CVT and HOT runs under h = 2 + x on the disk (sizes 1..3, 600 vertices from
// a uniform random start) end with edge lengths proportional to h: slope 1 of log(edge length) against
// log(h). The energy density h'^-(d+2) of h' = h^(d/(d+2)) is h^-d — the weight the exponent d would give —
// and its runs end at slope d/(d+2) = 0.5 against h.
TEST(DensityOptimizer, EdgeLengthsFollowTheSizingField) {
  const std::unique_ptr<hot::Domain> domain = hot::make_analytic_domain("disk");
  const auto field = hot::make_sizing_field("2 + x", 2);
  const auto point_density_weight = hot::make_sizing_field("(2 + x)^0.5", 2);
  struct Run {
    hot::Method method;
    const hot::SizingField* sizing;
    double expected;
  };
  for (const Run& run : {Run{hot::Method::cvt, field.get(), 1.0}, Run{hot::Method::hot, field.get(), 1.0},
                         Run{hot::Method::hot, point_density_weight.get(), 0.5}, Run{hot::Method::cvt, nullptr, 0.0}}) {
    hot::OptimizeOptions o;
    o.method = run.method;
    o.init = hot::Method::cvt;
    o.sizing = run.sizing;
    o.mix = hot::StarMix::single(2);
    // Lloyd grades slowly (a diffusion from the uniform start); HOT's L-BFGS converges in ~100 iterations
    if (run.method == hot::Method::cvt)
      o.iterations = run.sizing ? 1500 : 100;
    else
      o.init_iterations = 300, o.iterations = 300;
    const hot::OptimizeResult r = hot::optimize_mesh(*domain, hot::sample_domain(*domain, 600, 3), {}, o);
    const double before = edge_length_slope(r.initial_mesh, *field, *domain);
    const double after = edge_length_slope(r.mesh, *field, *domain);
    const std::string what =
        std::string(hot::to_string(run.method)) + ", " + (run.sizing ? run.sizing->description() : "no field");
    std::printf("%-24s disk, 600 vertices: slope of log(edge length) vs log(2 + x): start %.3f, end %.3f (%s)\n",
                what.c_str(), before, after, hot::describe_stop(r).c_str());
    EXPECT_NEAR(after, run.expected, 0.06) << what;
    EXPECT_LT(std::abs(before), 0.1);
  }
}

}  // namespace
