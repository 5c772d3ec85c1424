#pragma once
// Sizing fields from a specification that may name a file (the --size option of hot optimize / triangulate): the
// analytic fields and the background mesh of hot/core/sizing.hpp, the files read here.
#include <memory>
#include <string>

#include "hot/core/sizing.hpp"

namespace hot {

// spec: a number ("0.05": uniform) or an expression of x, y (and z in 3D) (make_analytic_sizing, whose
// expressions hot/core/sizing.hpp lists), or a background mesh file "bg.mesh" — any mesh file name read_mesh
// reads: .mesh .meshb .msh .vtu .node .ele — read by read_background_sizing. Throws hot::Error /
// hot::InputError with what is wrong (unknown variable, syntax error with its column, a non-positive size, a
// missing .sol).
std::unique_ptr<SizingField> make_sizing_field(const std::string& spec, int dim);

// A background mesh `path` (read_mesh's formats; triangles in the plane for dim 2, tetrahedra for dim 3) with
// per-vertex sizes in the Medit .sol beside it (SolAtVertices, one scalar per vertex, every size positive and
// finite): make_background_sizing (P1 interpolation, the nearest vertex's size outside the mesh). Errors:
// InputError naming the file (and the line in the .sol).
std::unique_ptr<SizingField> read_background_sizing(const std::string& path, int dim);

}  // namespace hot
