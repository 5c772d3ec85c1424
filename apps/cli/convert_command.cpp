#include <iostream>

#include "commands.hpp"
#include "progress.hpp"
#include "hot/core/stats.hpp"
#include "hot/core/io.hpp"
#include "hot/core/mesh.hpp"

namespace hot::cli {

void add_convert_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert", "Convert a mesh between formats (by extension); VTU output carries the\n"
                                            "weights and per-simplex quality fields for ParaView.");
  struct Options {
    std::string input, output, weights;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("INPUT", opt->input, "Input mesh")->required();
  cmd->add_option("OUTPUT", opt->output, "Output mesh (.mesh+.sol, .off+.sol, .vtu, .node/.ele)")->required();
  cmd->add_option("--weights", opt->weights, "Weights file (.sol), overriding the input's sibling .sol");
  cmd->callback([opt] {
    if (!opt->output.empty()) make_parent_directory(opt->output);
    ReadOptions ro;
    ro.weights_file = opt->weights;
    Mesh mesh = read_mesh(opt->input, ro);
    validate_mesh(mesh, opt->input);
    const auto fields = simplex_quality_fields(mesh);
    const OutputSection writing;
    write_mesh(opt->output, mesh, fields);
    std::cerr << "wrote " << opt->output << "\n";
  });
}

}  // namespace hot::cli
