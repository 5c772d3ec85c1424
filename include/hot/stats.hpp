#pragma once
// Quality statistics of a weighted primal-dual mesh: what `hot stats` prints.
#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "hot/io.hpp"
#include "hot/mesh.hpp"

namespace hot {

struct MeshStats {
  int dim = 0, ambient_dim = 0;
  int vertices = 0, simplices = 0;
  int hidden_vertices = 0;      // vertices referenced by no simplex
  int boundary_facets = 0;      // (d-1)-faces with one coface
  int nonmanifold_facets = 0;   // (d-1)-faces with more than two cofaces
  double volume = 0;            // |M|
  int outcentered = 0;          // top simplices whose weighted circumcentre has a barycentric coordinate < -1e-12
  int interior_facets = 0;
  int negative_dual_edges = 0;  // interior (d-1)-faces with signed dual length < 0
  double min_dual_edge = 0;     // smallest signed dual length of interior (d-1)-faces
  double min_weight = 0, max_weight = 0;
  std::array<double, 4> hot22{};  // plain Appendix A sums *0..*d
};

// Throws GeometryError for unusable meshes (see validate_mesh).
MeshStats mesh_stats(const Mesh& mesh);

// The JSON object of `hot stats --json` (field names are part of the interface).
nlohmann::json to_json(const MeshStats& stats);

// Per-simplex fields for viewers (VTU cell data): min_barycentric (smallest barycentric coordinate of the
// weighted circumcentre), outcentered (1 when that is < -1e-12), circumcenter_offset (|c_T - b_T| divided
// by the bounding-box diagonal).
CellFields simplex_quality_fields(const Mesh& mesh);

// A table for people.
std::string to_table(const MeshStats& stats, const std::string& title = "");

}  // namespace hot
