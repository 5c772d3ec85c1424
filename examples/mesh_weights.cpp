// Improve the dual of a given mesh by its weights only (vertices and connectivity kept exactly): the
// *d-HOT_{2,2}-optimal weights (one sparse solve), then a *1 improvement that keeps the mesh regular.
//   mesh_weights IN.mesh [OUT.mesh]
#include <cstdio>
#include <string>

#include <hot/core/energy.hpp>
#include <hot/core/error.hpp>
#include <hot/io/io.hpp>
#include <hot/core/stats.hpp>
#include <hot/optimize/weights.hpp>

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: mesh_weights IN.mesh [OUT.mesh]\n");
    return 2;
  }
  hot::Mesh mesh = hot::read_mesh(argv[1]);
  hot::check_mesh_for_weights(mesh, argv[1]);  // what `hot weights` checks (and reorients a reversed mesh)

  hot::WeightOptions stard;  // default: *d, exact
  const hot::WeightResult r = hot::improve_weights(mesh, stard);
  std::printf("*%d-HOT22: %.6g -> %.6g (%s)\n", mesh.dim, r.energy_before, r.energy_after, r.method.c_str());

  hot::WeightOptions star1;
  star1.mix = hot::StarMix::single(1);
  star1.keep_regular = true;
  const hot::WeightResult r1 = hot::improve_weights(mesh, star1);
  std::printf("*1-HOT22: %.6g -> %.6g (%s, %d iterations)\n", r1.energy_before, r1.energy_after, r1.method.c_str(),
              r1.iterations);

  mesh.weights = r.weights;
  const hot::MeshStats st = hot::mesh_stats(mesh);
  std::printf("with the *%d weights: %d outcentred simplices, %d negative dual edges\n", mesh.dim, st.outcentered,
              st.negative_dual_edges);
  if (argc > 2) hot::write_mesh(argv[2], mesh);  // .mesh + .sol
  return r.energy_after <= r.energy_before && r1.energy_after <= r1.energy_before ? 0 : 1;
} catch (const hot::Error& e) {
  std::fprintf(stderr, "mesh_weights: error: %s\n", e.what());
  return 1;
}
