#pragma once
// The subcommands of `hot`. Each registers its options and a callback on the application; the callbacks
// are thin: parse, call the library, print.
#include <CLI/CLI.hpp>

#include <cmath>
#include <map>
#include <string>

#include "hot/cgal/domain.hpp"
#include "hot/io/dual.hpp"
#include "hot/core/energy.hpp"
#include "hot/io/io.hpp"

namespace hot::cli {

// Creates the parent directory of an output path when missing (outputs are then written atomically).
void make_parent_directory(const std::string& path);

// "0:1,2:0.5" (or "1"): a weighted combination of stars; the library's (hot/core/energy.hpp), shared with the
// Python module.
using hot::parse_stars;

// CLI11 validator: the value is a finite number (CLI11's PositiveNumber / NonNegativeNumber let NaN through).
inline const CLI::Validator kFinite(
    [](std::string& s) {
      double v = 0;
      try {
        size_t used = 0;
        v = std::stod(s, &used);
        if (used != s.size()) return std::string("not a number: ") + s;
      } catch (const std::exception&) {
        return std::string("not a number: ") + s;
      }
      return std::isfinite(v) ? std::string() : std::string("not a finite number: ") + s;
    },
    "FINITE");

// --encoding and --msh-version of the commands that write a mesh (the library's WriteOptions).
struct OutputEncodingOptions {
  std::string encoding = "auto", msh_version = "4.1";
  WriteOptions write_options() const { return WriteOptions{parse_encoding(encoding), msh_version}; }
};
inline void add_output_encoding_options(CLI::App* cmd, OutputEncodingOptions& o) {
  cmd->add_option("--encoding", o.encoding,
                  "Output encoding: auto (.vtu: ASCII up to 100000 simplices, zlib above; .msh: ASCII) | ascii |\n"
                  "binary (.vtu raw base64, .msh binary) | zlib (.vtu compressed)")
      ->check(CLI::IsMember({"auto", "ascii", "binary", "zlib"}))
      ->capture_default_str();
  cmd->add_option("--msh-version", o.msh_version, "Gmsh .msh output version: 4.1 | 2.2")
      ->check(CLI::IsMember({"4.1", "2.2"}))
      ->capture_default_str();
}

// --feature-angle and --features of the commands that take a --domain (make_domain's FeatureOptions).
inline void add_feature_options(CLI::App* cmd, FeatureOptions& f) {
  cmd->add_option("--feature-angle", f.angle,
                  "Surface domains: sharp feature edges where the normals of the two triangles differ by more than\n"
                  "this many degrees (CGAL's detect_features default); kept as chains of mesh edges, their vertices\n"
                  "sliding along them, corners fixed")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cmd->add_option(
         "--features", f.curves_file,
         "Surface domains: the feature polylines, instead of detecting them (CGAL's polylines format:\n"
         "one per line, \"n x1 y1 z1 ... xn yn zn\"). Polygon domains: constraints inside, \"n x1 y1 ... xn yn\"\n"
         "(kept as chains of mesh edges, the regions between them numbered in the triangles' refs)")
      ->check(CLI::ExistingFile);
  static const std::map<std::string, FeatureFit> fits = {
      {"chords", FeatureFit::chords}, {"exact", FeatureFit::exact}, {"auto", FeatureFit::automatic}};
  cmd->add_option("--feature-fit", f.fit,
                  "Surface domains: chords (vertices slide along curved features; the chains within the sagitta\n"
                  "h^2/8R of them) | exact (a fixed vertex at every bend of the polylines: the chains are the\n"
                  "polylines) | auto (exact when that costs at most 1.5x the curve vertices of the target size)")
      ->transform(CLI::CheckedTransformer(fits, CLI::ignore_case))
      ->default_str("auto");
}

// "hot: note: FILE: N isolated vertices (used by no simplex) kept in place with their weights" on stderr
// when there are any; returns their number.
int note_isolated_vertices(const Mesh& mesh, const std::string& file);

void add_stats_command(CLI::App& app);
void add_energy_command(CLI::App& app);
void add_triangulate_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_weights_command(CLI::App& app);
void add_dual_command(CLI::App& app);

// hot dual's --only (and --ascii) as export options; `--dual OUT` of optimize and weights writes everything.
DualExportOptions parse_dual_only(const std::string& only, bool ascii);
// "wrote ..." per file and notes (negative dual measures, no MPAS mesh) on stderr.
void report_dual(const DualExportSummary& summary, int dim, bool mpas_asked);

}  // namespace hot::cli
