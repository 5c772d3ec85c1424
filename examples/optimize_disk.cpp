// HOT mesh generation of the unit disk (Fig. 3 of the paper), as `hot optimize` runs it: lattice samples,
// CVT initialisation, then alternating L-BFGS steps in positions and weights minimising *2-HOT_{2,2}/|M|.
//   optimize_disk [VERTICES] [OUT.mesh]
#include <cstdio>
#include <string>

#include <hot/cgal/domain.hpp>
#include <hot/core/domain.hpp>
#include <hot/core/error.hpp>
#include <hot/io/io.hpp>
#include <hot/core/stats.hpp>
#include <hot/optimize/optimize.hpp>

int main(int argc, char** argv) try {
  const int n = argc > 1 ? std::stoi(argv[1]) : 300;
  const auto domain = hot::make_domain("disk");
  std::vector<double> points = hot::lattice_sample_domain(*domain, n, /*seed=*/1);

  hot::OptimizeOptions options;  // method hot, both positions and weights, *d
  options.mix = hot::StarMix::single(domain->dim());
  options.progress = [](const hot::Progress& p) {  // after every step
    if (p.iteration % 10 == 0)
      std::fprintf(stderr, "  %3d %s %3d  E/|M| = %.6g  %s %.3g (stops below %.3g)\n", p.iteration,
                   hot::to_string(p.phase), p.phase_iteration, p.energy, p.measure_name, p.measure, p.threshold);
    return true;  // false would stop the run (the best mesh so far is returned)
  };
  const hot::OptimizeResult r = hot::optimize_mesh(*domain, points, {}, options);

  const hot::MeshStats st = hot::mesh_stats(r.mesh);
  std::printf("disk, %d vertices: E/|M| %.6g -> %.6g after %zu iterations (%s); %d outcentred triangles\n", n,
              r.initial_energy, r.final_energy, r.history.size(), hot::describe_stop(r).c_str(), st.outcentered);
  if (argc > 2) hot::write_mesh(argv[2], r.mesh);
  return r.mesh.num_simplices() > 0 ? 0 : 1;
} catch (const hot::Error& e) {
  std::fprintf(stderr, "optimize_disk: error: %s\n", e.what());
  return 1;
}
