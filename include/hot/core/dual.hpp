#pragma once
// The weighted dual of a mesh as explicit cells — the power diagram restricted to the mesh, closed at the
// boundary the DEC way (its files: write_dual, hot/io/dual.hpp; docs/dual.md says what every file holds):
//
//   dual of a vertex      : its power cell, a polygon (2D, surfaces) or a polyhedron (3D);
//   dual of an edge       : 2D a segment, 3D a polygon (the tetrahedra's circumcentres around the edge);
//   dual of a triangle    : 3D a segment between the circumcentres of its two tetrahedra;
//   dual of a top simplex : its weighted circumcentre.
//
// Dual cells of boundary simplices are closed by the circumcentres of the boundary faces (and, for a boundary
// vertex, the vertex itself), so that every number here is the one the library uses: the geometric signed
// length / area / volume of the cell built here equals PrimalDual::dual_volume (the flag sum), a fact
// tests/core/dual_test.cpp checks independently (shoelace and divergence-theorem volumes of these cells).
// Orientation (the DEC one of dec.hpp): the dual of a k-simplex with sorted vertices is oriented so that its
// signed measure is the diagonal Hodge star's numerator:
//   segment dual to an edge ab (2D)  : along J(b - a) (J: +90 degrees);
//   segment dual to a triangle abc   : along (b - a) x (c - a);
//   polygon dual to an edge ab (3D)  : counter-clockwise about b - a;
//   cell of a vertex                 : 2D counter-clockwise, 3D faces outward.
// Full-dimensional meshes must be positively oriented (orient_positively); folded dual cells (negative
// signed measures) come out as the self-overlapping polygons / polyhedra they are.
#include <array>
#include <cstdint>
#include <vector>

#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

struct DualCells {
  int dim = 2, ambient_dim = 2;
  // The points the dual cells are made of: the weighted circumcentre of every top simplex, of every boundary
  // k-simplex (0 < k < d) and every boundary vertex (its own position). points: ambient_dim per point;
  // point_of[k][id]: the point of k-simplex id of complex.cells[k], -1 when it has none.
  std::vector<double> points;
  std::array<std::vector<int>, 4> point_of;
  // point_simplex[p] = (k, id): what point p is the circumcentre of.
  std::vector<std::array<int, 2>> point_simplex;

  // Dual segments of the (d-1)-simplices: 2 points each, oriented (see above).
  std::vector<int> segments;
  // 3D: dual polygons of the edges, polygon e = polygon_points[polygon_offsets[e] .. polygon_offsets[e+1]),
  // counter-clockwise about its edge. (Empty in 2D.)
  std::vector<int> polygon_offsets, polygon_points;
  // 3D: the triangles around each edge in the same counter-clockwise order (the triangle between
  // consecutive tetrahedra; at a boundary edge also its two boundary triangles, first and last),
  // polygon_triangles[polygon_triangle_offsets[e] .. polygon_triangle_offsets[e+1]).
  std::vector<int> polygon_triangle_offsets, polygon_triangles;
  // Dual cells of the vertices. 2D / surfaces: a polygon, cell_points[cell_offsets[v] .. cell_offsets[v+1]).
  // 3D: a polyhedron in VTK's face-stream layout, cell_points[cell_offsets[v] .. cell_offsets[v+1]) =
  //     nfaces, (npts, p_0 .. p_npts-1) per face, every face oriented outward. Unreferenced (isolated)
  //     vertices have an empty cell.
  std::vector<int64_t> cell_offsets;
  std::vector<int> cell_points;

  int num_points() const { return int(points.size() / size_t(ambient_dim)); }
};

// Builds the dual cells of a mesh (dim 2 or 3; surfaces included) from its complex. Throws GeometryError
// when the mesh is not a manifold around a simplex (a dual cell would not be a polygon), or degenerate.
DualCells dual_cells(const Mesh& mesh, const Complex& complex);

// Weighted circumcentre of every k-simplex of complex.cells[k] (Eq. 7), ambient_dim coordinates each
// (k = 0: the vertices; k = dim: PrimalDual::circumcenters). NaN for a degenerate simplex.
std::vector<double> simplex_circumcenters(const Mesh& mesh, const Complex& complex, int k);

}  // namespace hot
