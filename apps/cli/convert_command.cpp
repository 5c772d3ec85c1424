#include <cctype>
#include <filesystem>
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
    if (const MeshDefects d = mesh_defects(mesh); d.any())
      std::cerr << "hot: warning: " << opt->input << ": " << d.describe(mesh.dim) << " (written unchanged)\n";
    // per-simplex quality only where the format carries it (.vtu): 9.6 of 13 s on 1.3M tets otherwise
    std::string ext = std::filesystem::path(opt->output).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    const bool carries_fields = ext == ".vtu";
    const auto fields = carries_fields ? simplex_quality_fields(mesh) : CellFields{};
    const OutputSection writing;
    write_mesh(opt->output, mesh, fields);
    notes() << "wrote " << opt->output << "\n";
  });
}

}  // namespace hot::cli
