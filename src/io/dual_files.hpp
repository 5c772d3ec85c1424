#pragma once
// Internal to src/io: the writers of the dual's files that write_dual (dual_export.cpp) assembles.
#include <string>
#include <utility>
#include <vector>

#include "hot/core/dual.hpp"
#include "hot/core/geometry.hpp"
#include "hot/io/dual.hpp"

namespace hot::dual_detail {

// The power diagram in TetGen's `-v` layout (3D: .v.node, .v.edge, .v.face, .v.cell) or Triangle's (2D:
// .v.node, .v.edge), 0-based, rays (-1 and the outward unit normal) across boundary facets. Returns
// (suffix, content) pairs.
std::vector<std::pair<std::string, std::string>> voronoi_files(const Mesh& mesh, const Complex& cx,
                                                               const PrimalDual& geom, const DualCells& cells);

// The MPAS-style netCDF mesh of a planar triangle mesh (mpas_export.cpp), as the bytes of the file.
std::string mpas_file(const Mesh& mesh, const Complex& cx, const PrimalDual& geom, const DualCells& cells,
                      MpasBoundary boundary);

}  // namespace hot::dual_detail
