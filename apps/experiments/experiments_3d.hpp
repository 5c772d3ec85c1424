#pragma once
// Helpers of the 3D experiments (sphere, Fig. 9; tetweights, Fig. 11): running the CGAL Mesh_3 baseline tool
// hot_mesh3 as a subprocess, reading its meshes, and the quality columns shared by every tet-mesh row.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hot/core/mesh.hpp"

namespace hot::experiments {

// What hot_mesh3 prints: one JSON line {"vertices":..,"tetrahedra":..,"seconds_mesh":..,"seconds_optimize":..}.
struct Mesh3Output {
  int vertices = 0, tetrahedra = 0;
  double seconds_mesh = 0, seconds_optimize = 0;
};

// Parses the LAST line of `text` that starts with '{' (other output, e.g. CGAL warnings, is skipped).
// Throws hot::Error quoting the text when there is no such line or a field is missing / of the wrong type.
Mesh3Output parse_mesh3_output(const std::string& text);

struct Mesh3Request {
  std::string domain = "ball";    // ball | FILE.off
  double size = 0.2;              // facet/cell size bound of the Mesh_3 criteria
  std::string optimize = "none";  // none | lloyd | odt | exude | odt+exude | lloyd+exude
  int iterations = 100;           // lloyd / odt iteration limit
  std::uint64_t seed = 1;
  std::string output;  // the .mesh written
};

// The argument vector of a request (argv[0] = tool); run without a shell.
std::vector<std::string> mesh3_arguments(const std::string& tool, const Mesh3Request& request);

// Runs hot_mesh3 and parses its output; throws hot::Error with the tool's output when it fails.
Mesh3Output run_mesh3(const std::string& tool, const Mesh3Request& request);

// Reads a tetrahedral mesh for measuring: drops vertices referenced by no tetrahedron (renumbering the
// rest), orients every tetrahedron positively. Throws hot::InputError / hot::Error for anything but a tet mesh.
Mesh read_tet_mesh(const std::string& path);

// Moves the vertices within `tolerance` of the unit sphere exactly onto it (CGAL's implicit-surface
// vertices are on it only up to its error bound; the optimiser's boundary test is tighter). Returns how
// many moved.
int snap_to_unit_sphere(std::vector<double>& positions, double tolerance = 1e-5);

// Tet-mesh quality columns appended to `row`, in this order: vertices, tetrahedra, outcentered,
// outcentered_interior (outcentred tetrahedra none of whose vertices is on the boundary), negative_dual_edges,
// min_dual_edge, far_circumcenters (|c - b| > 0.5% of the bbox diagonal), min_dihedral, max_dihedral
// (degrees), slivers (tetrahedra with a dihedral angle < 10 degrees). Throws hot::GeometryError for a
// degenerate mesh.
void add_tet_quality(nlohmann::ordered_json& row, const Mesh& mesh);

// Histogram of dihedral angles (degrees, 0..180 in `bins` bins) per named series, as an SVG line plot
// (report/plot.hpp; fraction of angles per bin, one curve per series).
struct HistogramSeries {
  std::string name;
  std::vector<double> values;
};
std::string dihedral_histogram_svg(const std::vector<HistogramSeries>& series, const std::string& title, int bins = 36);

// A directory holding data/external (the CGAL demo data fetched by `make data`): the current directory when
// it has one, else the parent of the running executable's directory (the source tree of a build dir).
// Returns the path of `relative` under it, or an empty string when it is found nowhere.
std::string find_data_file(const std::string& relative);

}  // namespace hot::experiments
