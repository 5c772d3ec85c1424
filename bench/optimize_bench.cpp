// One HOT optimisation iteration (a position step and a weight step, each: gradient, L-BFGS direction,
// Wolfe line search, connectivity update, reprojection) against one CGAL rebuild of the same points
// (restricted regular triangulation), in 2D (unit disk) and 3D (unit ball). Ratios, measured in the same run
// (machines are shared and noisy). Two starts per domain:
//   random     seeded random points, no initialisation (every update changes the connectivity);
//   converged  what `hot optimize` runs from: the lattice start after the default initialisation (CVT in 2D,
//              ODT in 3D) to convergence.
// CPU time of the process is printed beside wall time for each measured block.
//
//   optimize_bench [--vertices N] [--iterations K]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>

#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/optimize/optimize.hpp"

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double cpu() { return double(std::clock()) / CLOCKS_PER_SEC; }
}  // namespace

int main(int argc, char** argv) {
  int vertices = 100000, iterations = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--vertices") && i + 1 < argc)
      vertices = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc)
      iterations = std::atoi(argv[++i]);
    else {
      std::printf("usage: %s [--vertices N] [--iterations K]\n", argv[0]);
      return std::strcmp(argv[i], "--help") ? 1 : 0;
    }
  }
  std::printf("%-6s %-9s %9s %11s %12s %12s %14s %14s %8s %8s\n", "domain", "start", "vertices", "simplices",
              "rebuild [s]", "rebuild cpu", "iteration [s]", "iteration cpu", "ratio", "cpu ratio");
  for (const char* name : {"disk", "ball"}) {
    const auto domain = hot::make_domain(name);
    for (const char* start : {"random", "converged"}) {
      std::vector<double> x;
      if (!std::strcmp(start, "random")) {
        x = hot::sample_domain(*domain, vertices, 1);
      } else {
        hot::OptimizeOptions init;
        init.iterations = 0;  // the initialisation phase only
        x = hot::optimize_mesh(*domain, hot::lattice_sample_domain(*domain, vertices, 1), {}, init).mesh.positions;
      }
      const std::vector<double> w(size_t(vertices), 0.0);
      double t0 = now(), c0 = cpu();
      const auto rt = hot::restricted_regular_triangulation(*domain, x, w);
      const double rebuild = now() - t0, rebuild_cpu = cpu() - c0;
      hot::OptimizeOptions o;
      o.method = hot::Method::hot;
      o.init_iterations = 0;
      o.iterations = iterations;
      o.relative_tolerance = 0;
      t0 = now();
      c0 = cpu();
      const auto res = hot::optimize_mesh(*domain, x, w, o);
      const double per_iteration = (now() - t0) / iterations, per_iteration_cpu = (cpu() - c0) / iterations;
      std::printf("%-6s %-9s %9d %11d %12.3f %12.3f %14.3f %14.3f %8.1f %8.1f\n", name, start, vertices,
                  rt.mesh.num_simplices(), rebuild, rebuild_cpu, per_iteration, per_iteration_cpu,
                  per_iteration / rebuild, per_iteration_cpu / rebuild_cpu);
      (void)res;
    }
  }
  return 0;
}
