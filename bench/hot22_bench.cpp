// HOT_{2,2} energy + full gradient per tetrahedron, for every star, against two baselines measured in the
// same run on the same points: the weighted circumcentre loop alone, and one CGAL Regular_triangulation_3
// build. Prints a table of ns per tet and ratios (machines are shared and noisy: compare ratios).
// --hot11 adds the HOT_{1,1} energy + gradient of every star (the middle stars are per k-simplex 1-D
// transports, ~100x the cost of HOT_{2,2}: use it with ~2e4 points).
//
//   hot22_bench [--points N] [--repeat R] [--seed S] [--hot11]
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/io/sizing.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/hot11.hpp"
#include "hot/cgal/triangulation.hpp"

namespace {
double seconds_of(auto&& f, int repeat) {
  double best = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}
volatile double sink;
}  // namespace

int main(int argc, char** argv) {
  int points = 1000000, repeat = 3;
  unsigned long seed = 1;
  bool hot11 = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--points") && i + 1 < argc)
      points = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc)
      seed = std::strtoul(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "--hot11"))
      hot11 = true;
    else {
      std::printf("usage: %s [--points N] [--repeat R] [--seed S] [--hot11]\n", argv[0]);
      return std::strcmp(argv[i], "--help") ? 1 : 0;
    }
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> pos(static_cast<size_t>(points) * 3), w(static_cast<size_t>(points));
  const double h2 = std::pow(1.0 / points, 2.0 / 3.0);
  for (double& x : pos) x = u(rng);
  for (double& x : w) x = 0.2 * h2 * (u(rng) - 0.5);

  hot::RegularTriangulation rt;
  const double t_rt = seconds_of([&] { rt = hot::regular_triangulation(3, pos, w); }, 1);
  const hot::Mesh& mesh = rt.mesh;
  const int m = mesh.num_simplices();
  std::printf("points %d, tetrahedra %d, hidden %zu; CGAL RT3 build (1 thread): %.3f s = %.1f ns/tet\n\n", points, m,
              rt.hidden.size(), t_rt, 1e9 * t_rt / m);
  std::printf("tetrahedron kernel: %s lanes (HOT_SIMD=baseline|avx2|avx512 chooses a narrower one)\n\n",
              hot::hot22_simd_kernel().c_str());
  const auto sizing = hot::make_sizing_field("0.02 + 0.05*x + 0.03*y*z", 3);
  std::printf("%-30s %8s %12s %14s %14s\n", "kernel", "threads", "ns/tet", "x circumctr", "x RT3 build");
  for (int threads : {1, 2}) {
    tbb::global_control ctl(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const double t_cc = seconds_of([&] { sink = hot::weighted_circumcenters(mesh)[0]; }, repeat);
    auto row = [&](const char* name, double t) {
      std::printf("%-30s %8d %12.1f %14.2f %14.3f\n", name, threads, 1e9 * t / m, t / t_cc, t / t_rt);
    };
    row("weighted circumcentres", t_cc);
    for (int k = 0; k <= 3; ++k) {
      hot::EnergyOptions opt;
      const double t = seconds_of([&] { sink = hot::hot22_energy(mesh, hot::StarMix::single(k), opt).energy; }, repeat);
      const std::string name = "star" + std::to_string(k) + " energy + gradient";
      row(name.c_str(), t);
    }
    hot::EnergyOptions eonly;
    eonly.grad_positions = eonly.grad_weights = false;
    row("star3 energy only",
        seconds_of([&] { sink = hot::hot22_energy(mesh, hot::StarMix::single(3), eonly).energy; }, repeat));
    // the density-weighted path (EnergyOptions::sizing): an expression field, rho at every barycentre
    hot::EnergyOptions weighted;
    weighted.sizing = sizing.get();
    row("star3 weighted (expression)",
        seconds_of([&] { sink = hot::hot22_energy(mesh, hot::StarMix::single(3), weighted).energy; }, repeat));
    if (hot11)
      for (int k = 0; k <= 3; ++k) {
        const double t = seconds_of([&] { sink = hot::hot11_energy(mesh, k, {}).energy; }, repeat);
        const std::string name = "hot11 star" + std::to_string(k) + " energy + grad";
        row(name.c_str(), t);
      }
  }
  return 0;
}
