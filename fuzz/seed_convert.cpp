// fuzz_seed_convert IN OUT_STEM: reads a mesh (read_mesh) and writes OUT_STEM.mesh/.sol and .node/.ele
// (and .off for triangle meshes), the seeds of the readers that the CGAL demo data lacks.
#include <cstdio>
#include <exception>
#include <string>

#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seed_convert IN OUT_STEM\n");
    return 2;
  }
  try {
    const hot::Mesh mesh = hot::read_mesh(argv[1]);
    const std::string stem = argv[2];
    hot::write_mesh(stem + ".mesh", mesh);
    hot::write_mesh(stem + ".node", mesh);
    if (mesh.dim == 2) hot::write_mesh(stem + ".off", mesh);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_seed_convert: %s\n", e.what());
    return 1;
  }
  return 0;
}
