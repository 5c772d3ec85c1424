#pragma once
// Dihedral angles of tetrahedra: the usual element-quality measure of tet meshes (slivers have dihedral
// angles near 0 and 180 degrees), used to compare HOT meshes with ODT / CGAL Mesh_3 meshes.
#include <array>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

// The six interior dihedral angles (radians, in [0, pi]) of the tetrahedron points[0..11] (4 vertices,
// 3 coordinates each), at its local edges in the order of kEdgeVertices3 (01 02 03 12 13 23): the angle at
// edge ab between the two faces containing it. Independent of orientation. NaN for a degenerate edge.
std::array<double, 6> tet_dihedral_angles(const double* points);

struct DihedralRange {
  double min_degrees = 0, max_degrees = 0;  // over every tetrahedron; 0 / 0 for a mesh without tets
  int below_10 = 0;                         // tetrahedra with a dihedral angle < 10 degrees (slivers)
};

// Range of the dihedral angles of a tetrahedral mesh (dim 3, ambient 3). Throws hot::Error otherwise.
DihedralRange dihedral_range(const Mesh& mesh);

// Every dihedral angle of the mesh in degrees, six per tetrahedron (for histograms).
std::vector<double> dihedral_angles_degrees(const Mesh& mesh);

}  // namespace hot
