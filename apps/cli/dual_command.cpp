#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "progress.hpp"
#include "hot/io/dual.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"

namespace hot::cli {

DualExportOptions parse_dual_only(const std::string& only, bool ascii) {
  try {
    return parse_dual_parts(only, ascii);
  } catch (const OptionError& e) {
    throw CLI::ValidationError("--only", e.what());
  }
}

void report_dual(const DualExportSummary& s, int dim, bool mpas_asked) {
  for (const auto& f : s.files) notes() << "wrote " << f << "\n";
  static const char* names[] = {"power cells", "dual edges/faces", "dual faces"};
  for (int k = 0; k < dim; ++k)
    if (s.negative_dual_volumes[k] > 0)
      notes() << "hot: note: " << s.negative_dual_volumes[k] << " "
              << (k == 0 ? names[0] : (k == dim - 1 ? "dual segments" : names[2]))
              << " have a negative signed measure (*" << k << " < 0)\n";
  if (mpas_asked && !s.mpas_skipped.empty()) std::cerr << "hot: note: no MPAS mesh: " << s.mpas_skipped << "\n";
}

void add_dual_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "dual",
      "Write the weighted dual (power diagram, DEC-closed at the boundary) of a mesh: power cells and dual\n"
      "edges/faces as VTU, per-simplex circumcentres and signed dual volumes (JSON), the Hodge stars and\n"
      "exterior derivatives (Matrix Market), TetGen/Triangle -v Voronoi files, an MPAS mesh (planar, netCDF).\n"
      "Files: OUT.cells.vtu OUT.edges.vtu [OUT.faces.vtu] OUT.primal.vtu OUT.dual.json OUT.starK.mtx\n"
      "OUT.dK.mtx OUT.v.node OUT.v.edge [OUT.v.face OUT.v.cell] [OUT.mpas.nc] (docs/dual.md).");
  struct Options {
    std::string input, output, weights, only, mpas_boundary = "culled";
    bool ascii = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("MESH", opt->input, "Mesh file (any format hot reads; weights from its .sol or --weights)")
      ->required();
  cmd->add_option("-o,--output", opt->output, "Output name OUT (an extension .vtu/.json is dropped)")->required();
  cmd->add_option("--weights", opt->weights, "Weights file (.sol), overriding the mesh's sibling .sol");
  cmd->add_option("--only", opt->only, "Comma-separated parts to write: vtu,json,mtx,voronoi,mpas (default: all)");
  cmd->add_flag("--ascii", opt->ascii, "ASCII VTU data (default: zlib-compressed binary)");
  cmd->add_option("--mpas-boundary", opt->mpas_boundary,
                  "The MPAS mesh's boundary: culled (MPAS-Tools' convention: the complete cells of the interior\n"
                  "vertices, the wall along their dual edges) | closed (every vertex a cell, a boundary vertex's cell\n"
                  "DEC-closed through it: areaCell sums to |M|; TRiSK's tangential reconstruction is not consistent\n"
                  "there, docs/dual.md)")
      ->capture_default_str();
  cmd->callback([opt] {
    DualExportOptions o = parse_dual_only(opt->only, opt->ascii);
    o.mpas_boundary = parse_mpas_boundary(opt->mpas_boundary);
    make_parent_directory(opt->output);
    ReadOptions ro;
    ro.weights_file = opt->weights;
    Mesh mesh = read_mesh(opt->input, ro);
    validate_mesh(mesh, opt->input);
    verbose_timing("read " + opt->input);
    if (const int flipped = orient_positively(mesh); flipped > 0)
      notes() << "hot: note: " << flipped << " simplices reoriented to positive volume\n";
    // computed first (a signal stops it at once), then written as one unit that no signal interrupts
    const DualExport e = make_dual_export(opt->output, mesh, o);
    verbose_timing("dual cells");
    {
      const OutputSection writing;
      write_dual_export(e);
    }
    report_dual(e.summary, mesh.dim, o.mpas && opt->only.find("mpas") != std::string::npos);
    verbose_timing("files");
  });
}

}  // namespace hot::cli
