#pragma once
// Quality statistics of a weighted primal-dual mesh: what `hot stats` prints.
#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "hot/core/domain.hpp"
#include "hot/core/mesh_geometry.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

struct MeshStats {
  int dim = 0, ambient_dim = 0;
  int vertices = 0, simplices = 0;
  int hidden_vertices = 0;     // vertices referenced by no simplex
  int boundary_facets = 0;     // (d-1)-faces with one coface
  int nonmanifold_facets = 0;  // (d-1)-faces with more than two cofaces
  int boundary_patches = 0;    // distinct non-zero refs of the boundary faces (Mesh::boundary_face_refs)
  int subdomains = 1;          // distinct refs of the top simplices (1 without refs)
  MeshDefects defects;         // inverted, duplicated, folded, overlapping simplices (mesh.hpp): a wrong |M| when any
  double volume = 0;           // |M|
  int outcentered = 0;         // top simplices whose weighted circumcentre has a barycentric coordinate < -1e-12
  int interior_facets = 0;
  int negative_dual_edges = 0;  // interior (d-1)-faces with signed dual length < 0
  double min_dual_edge = 0;     // smallest signed dual length of interior (d-1)-faces
  double min_weight = 0, max_weight = 0;
  std::array<double, 4> hot22{};  // plain Appendix A sums *0..*d
  std::array<double, 4> hot11{};  // HOT_{1,1} of *0..*d (include/hot/hot11.hpp); NaN when not computed
  double far_fraction = 0.005;
  int far_circumcenters = 0;                  // top simplices with |c_T - b_T| > far_fraction * bounding-box diagonal
  double min_dihedral = 0, max_dihedral = 0;  // tetrahedral meshes: dihedral angle range in degrees (else 0)

  // DEC metrics (StatsOptions::dec_metrics): Hodge-star errors of *k and (*k)^-1 on a linear and a
  // non-linear test function, condition numbers of the Dirichlet Laplacians of primal and dual 0-forms.
  bool has_dec = false;
  struct StarError {
    double l1 = 0, l2 = 0, linf = 0;                 // the paper's E_p (diamond-weighted error density)
    double star_l1 = 0, star_l2 = 0, star_linf = 0;  // *k applied to exact primal integrals vs exact dual
    double inv_l1 = 0, inv_l2 = 0, inv_linf = 0;     // (*k)^-1 applied to exact dual integrals vs primal
  };
  std::array<StarError, 4> star_error_linear{}, star_error_sine{};
  double condition_primal = 0, condition_dual = 0;
  bool primal_indefinite = false, dual_indefinite = false;
};

struct StatsOptions {
  bool dec_metrics = false;
  bool hot11 = false;           // also the HOT_{1,1} energies of every star (3D *1/*2: ~50 us per simplex)
  double far_fraction = 0.005;  // Fig. 11 of the paper uses 0.5% of the bounding-box diagonal
};

// Throws GeometryError for unusable meshes (see validate_mesh). The MeshGeometry form reuses (and keeps)
// the complex and the primal-dual quantities of the geometry.
MeshStats mesh_stats(const Mesh& mesh, const StatsOptions& options = {});
MeshStats mesh_stats(MeshGeometry& geometry, const StatsOptions& options = {});

// The JSON object of `hot stats --json` (field names are part of the interface).
nlohmann::json to_json(const MeshStats& stats);

// The report objects of hot optimize, also Python's measure_features / measure_sizing (field names are part of
// the interface). Features: curves, corners, corners_kept, curve_vertices, chain_edges, missing_chain_edges,
// missing [{curve, a, b, from, to}] (the mesh vertices and their points), hausdorff, hausdorff_relative,
// longest_chain_edge, longest_edge. Sizing: field, edges, median_length_over_size, max_length_over_size,
// worst_band_deviation, bands [{h_lo, h_hi, edges, median_ratio}].
nlohmann::json to_json(const FeatureFidelity& features, const Mesh& mesh);
nlohmann::json to_json(const SizingConformity& sizing, const SizingField& field);

// Per-simplex fields for viewers (VTU cell data): min_barycentric (smallest barycentric coordinate of the
// weighted circumcentre), outcentered (1 when that is < -1e-12), circumcenter_offset (|c_T - b_T| divided
// by the bounding-box diagonal).
CellFields simplex_quality_fields(const Mesh& mesh);
CellFields simplex_quality_fields(MeshGeometry& geometry);

// A table for people.
std::string to_table(const MeshStats& stats, const std::string& title = "");

}  // namespace hot
