// Regular triangulation of random weighted points in the unit square, and its quality statistics: the
// object `hot stats --json` prints.
//   triangulate_stats [N] [SEED]
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <hot/cgal/triangulation.hpp>
#include <hot/core/error.hpp>
#include <hot/core/stats.hpp>

int main(int argc, char** argv) try {
  const int n = argc > 1 ? std::stoi(argv[1]) : 200;
  const unsigned seed = argc > 2 ? unsigned(std::stoul(argv[2])) : 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> points(2 * size_t(n));
  std::vector<double> weights(static_cast<size_t>(n));
  for (double& x : points) x = u(rng);
  for (double& w : weights) w = 1e-3 * u(rng);  // small weights: a regular, non-Delaunay triangulation

  const hot::RegularTriangulation rt = hot::regular_triangulation(2, points, weights);
  const hot::MeshStats stats = hot::mesh_stats(rt.mesh);
  std::cout << hot::to_json(stats).dump(2) << "\n";
  std::fprintf(stderr, "%d points: %d triangles, %zu hidden\n", n, rt.mesh.num_simplices(), rt.hidden.size());
  return 0;
} catch (const hot::Error& e) {
  std::fprintf(stderr, "triangulate_stats: error: %s\n", e.what());
  return 1;
}
