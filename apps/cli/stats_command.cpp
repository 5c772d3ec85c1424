#include <iostream>

#include "hot/core/mesh.hpp"

#include "commands.hpp"
#include "progress.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/stats.hpp"

namespace hot::cli {

int note_isolated_vertices(const Mesh& mesh, const std::string& file) {
  const int isolated = count_unreferenced_vertices(mesh);
  if (isolated > 0)
    std::cerr << "hot: note: " << file << ": " << isolated << " isolated vert" << (isolated == 1 ? "ex" : "ices")
              << " (used by no simplex) kept in place with " << (isolated == 1 ? "its weight" : "their weights")
              << "\n";
  return isolated;
}

void add_stats_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("stats",
                                 "Print the primal-dual quality of a weighted mesh: outcentred simplices,\n"
                                 "negative dual edges, HOT_{2,2} energies of every star.");
  struct Options {
    std::string mesh, weights;
    bool json = false, metrics = false, hot11 = false;
    double far = 0.005;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->mesh, "Mesh file (.mesh[+.sol], .msh, .vtu, .off, .obj, .ply, .stl, .node/.ele)")
      ->required();
  cmd->add_option("--weights", opt->weights, "Weights file (.sol), overriding the mesh's sibling .sol");
  cmd->add_flag("--json", opt->json, "Print exactly one JSON object on stdout");
  cmd->add_flag("--metrics", opt->metrics,
                "Also DEC metrics: Hodge-star errors of every *k and (*k)^-1 (linear and non-linear test\n"
                "functions) and condition numbers of the Dirichlet Laplacians of primal and dual 0-forms");
  cmd->add_flag("--hot11", opt->hot11,
                "Also HOT_{1,1} of every star (Appendix B; the 3D middle stars cost ~50 us per tetrahedron)");
  cmd->add_option("--far-fraction", opt->far, "Threshold of far circumcentres, relative to the bbox diagonal")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([opt] {
    ReadOptions ro;
    ro.weights_file = opt->weights;
    Mesh mesh = read_mesh(opt->mesh, ro);
    validate_mesh(mesh, opt->mesh);
    note_isolated_vertices(mesh, opt->mesh);
    StatsOptions so;
    so.dec_metrics = opt->metrics;
    so.hot11 = opt->hot11;
    so.far_fraction = opt->far;
    const MeshStats st = mesh_stats(mesh, so);
    if (st.defects.any())
      std::cerr << "hot: warning: " << opt->mesh << " is not an embedding: " << st.defects.describe(mesh.dim)
                << "; its volume and dual are not meaningful\n";
    if (opt->json)
      std::cout << to_json(st).dump(2) << "\n";
    else
      std::cout << to_table(st, opt->mesh);
  });
}

}  // namespace hot::cli
