#pragma once
// The files of the weighted dual of a mesh (the cells: hot/core/dual.hpp; docs/dual.md says what every file
// holds), all written atomically, as one unit.
#include <string>
#include <vector>

#include "hot/core/dual.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

// Which files write_dual writes, from one output name OUT (the extension is dropped):
//   OUT.cells.vtu   power cells (polyhedra / polygons): vertex_id, dual_volume, star0, weight, boundary
//   OUT.edges.vtu   dual segments of the (d-1)-simplices: primal_id, primal vertices, dual_length,
//                   primal_volume, star(d-1)
//   OUT.faces.vtu   3D: dual polygons of the edges: primal_id, primal vertices, dual_area, primal_length, star1
//   OUT.primal.vtu  the primal mesh with per-simplex circumcentre, dual volume and star (cell data), weights
//   OUT.dual.json   every k-simplex: vertices, circumcentre, primal and signed dual volume, Hodge star,
//                   boundary flag (the layout in docs/dual.md)
//   OUT.starK.mtx   the diagonal Hodge stars *0..*d, OUT.dK.mtx the exterior derivatives d0..d(d-1)
//                   (Matrix Market, rows/columns in the order of the JSON's simplices)
//   OUT.v.node, OUT.v.edge (+ OUT.v.face, OUT.v.cell in 3D): the power diagram in TetGen's `-v` (Triangle's
//                   `-v` in 2D) layout, with rays on the boundary
//   OUT.mpas.nc     2D planar meshes, when built with netCDF: an MPAS mesh with the weighted dual
// The boundary of an MPAS mesh (docs/dual.md): `culled`, as MPAS-Tools' cell culler leaves a mesh, the complete
// cells of the interior vertices alone, the wall along their dual edges (edges with one cell, normal velocity 0
// in MPAS); `closed`, every vertex a cell, a boundary vertex's cell DEC-closed through the vertex along the wall
// (areaCell sums to |M|, but TRiSK's tangential reconstruction has no wall edges to close those cells with).
enum class MpasBoundary { culled, closed };
MpasBoundary parse_mpas_boundary(const std::string& name);  // "culled" | "closed", else OptionError
struct DualExportOptions {
  bool vtu = true, json = true, matrix_market = true, voronoi = true, mpas = true;
  MpasBoundary mpas_boundary = MpasBoundary::culled;
  bool binary_vtu = true;  // zlib-compressed binary VTU data (false: ASCII)
};
struct DualExportSummary {
  std::vector<std::string> files;  // every file written
  int negative_dual_volumes[4] = {0, 0, 0, 0};
  std::string mpas_skipped;  // why no MPAS file was written, when asked and none was
};
DualExportSummary write_dual(const std::string& out, const Mesh& mesh, const DualExportOptions& options = {});
// write_dual in two steps: the files' contents, computed and nothing written (make_dual_export), then all of
// them written atomically, as one unit (write_dual_export): a front end guards the second step alone against
// signals (hot dual), so that a signal during the computation stops it at once.
struct DualExport {
  DualExportSummary summary;          // summary.files: the files' paths
  std::vector<std::string> contents;  // one per file
};
DualExport make_dual_export(const std::string& out, const Mesh& mesh, const DualExportOptions& options = {});
void write_dual_export(const DualExport& e);

// The parts to write from a comma-separated list ("vtu,json,mtx,voronoi,mpas"; empty: all), as `hot dual --only`
// and Python's write_dual take them; OptionError naming an unknown part.
DualExportOptions parse_dual_parts(const std::string& only, bool ascii = false);

// The MPAS mesh file alone, at `path` (atomic): a planar triangle mesh's weighted dual (what OUT.mpas.nc holds).
// GeometryError for any other mesh; Error when hot was built without netCDF.
void write_mpas(const std::string& path, const Mesh& mesh, MpasBoundary boundary = MpasBoundary::culled);

// Whether the library was built with netCDF (the MPAS export).
bool has_mpas_export();

}  // namespace hot
