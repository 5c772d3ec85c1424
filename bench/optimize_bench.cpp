// One HOT optimisation iteration (a position step and a weight step, each: gradient, L-BFGS direction,
// Wolfe line search, regular-triangulation update, reprojection) against one CGAL rebuild of the same
// points (restricted regular triangulation), in 2D (unit disk) and 3D (unit ball). Ratios, measured in the
// same run (machines are shared and noisy).
//
//   optimize_bench [--vertices N] [--iterations K]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "hot/domain.hpp"
#include "hot/optimize.hpp"

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

int main(int argc, char** argv) {
  int vertices = 100000, iterations = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--vertices") && i + 1 < argc) vertices = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) iterations = std::atoi(argv[++i]);
    else {
      std::printf("usage: %s [--vertices N] [--iterations K]\n", argv[0]);
      return std::strcmp(argv[i], "--help") ? 1 : 0;
    }
  }
  std::printf("%-6s %9s %11s %14s %16s %8s\n", "domain", "vertices", "simplices", "rebuild [s]", "iteration [s]", "ratio");
  for (const char* name : {"disk", "ball"}) {
    const auto domain = hot::make_domain(name);
    const std::vector<double> x = hot::sample_domain(*domain, vertices, 1);
    const std::vector<double> w(size_t(vertices), 0.0);
    double t0 = now();
    const auto rt = hot::restricted_regular_triangulation(*domain, x, w);
    const double rebuild = now() - t0;
    hot::OptimizeOptions o;
    o.method = hot::Method::hot;
    o.init_iterations = 0;
    o.iterations = iterations;
    o.relative_tolerance = 0;
    t0 = now();
    const auto res = hot::optimize_mesh(*domain, x, w, o);
    const double per_iteration = (now() - t0) / iterations;
    std::printf("%-6s %9d %11d %14.3f %16.3f %8.1f\n", name, vertices, rt.mesh.num_simplices(), rebuild, per_iteration,
                per_iteration / rebuild);
    (void)res;
  }
  return 0;
}
