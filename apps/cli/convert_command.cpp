#include <cctype>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "progress.hpp"
#include "hot/core/stats.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"

namespace hot::cli {

void add_convert_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("convert",
                                 "Convert a mesh between formats (by extension): weights, reference tags,\n"
                                 "boundary faces and isolated vertices are carried where the format can\n"
                                 "hold them (README: formats); VTU output also carries per-simplex quality\n"
                                 "fields for ParaView.");
  struct Options {
    std::string input, output, weights;
    OutputEncodingOptions encoding;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("INPUT", opt->input, "Input mesh (.mesh[+.sol], .msh, .vtu, .off, .obj, .ply, .stl, .node/.ele)")
      ->required();
  cmd->add_option("OUTPUT", opt->output, "Output mesh (.mesh+.sol, .msh, .vtu, .off+.sol, .node/.ele)")->required();
  add_output_encoding_options(cmd, opt->encoding);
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
    note_isolated_vertices(mesh, opt->input);
    const OutputSection writing;
    write_mesh(opt->output, mesh, fields, opt->encoding.write_options());
    notes() << "wrote " << opt->output << "\n";
  });
}

}  // namespace hot::cli
