#pragma once
// Weighted primal-dual geometry of a simplicial mesh with vertex weights and FIXED connectivity
// (the mesh need not be regular). Power convention: power(x, i) = |x - x_i|^2 - w_i.
//
// Every top simplex T is the signed union of its "flag" simplices [x_i, c_ij, c_ijk(, c_ijkl)], one per
// ordering (i,j,k(,l)) of its vertices, whose legs are the signed distances of Appendix A:
//   d_ij : from x_i to c_ij along the edge (positive towards x_j),
//   h_k  : from c_ij to c_ijk in the plane of the triangle ijk (positive towards x_k),
//   H_l  : from c_ijk to c_ijkl (positive towards x_l).
// The pieces of a flag below level k make the part of the primal k-simplex, the pieces above it the part
// of its dual (d-k)-cell; dual cells of boundary simplices are thereby closed by the circumcentres of the
// boundary faces, as usual in DEC.
#include <array>
#include <vector>

#include <Eigen/Sparse>

#include "hot/core/mesh.hpp"

namespace hot {

// ---- single simplices -------------------------------------------------------------------------------

// |a - b|^2 of two points of `dim` coordinates.
inline double squared_distance(const double* a, const double* b, int dim) {
  double s = 0;
  for (int c = 0; c < dim; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return s;
}

// Weighted circumcentre (Eq. 7) of the k-simplex with vertices points[0..k] (each `ambient` coordinates) and
// weights w[0..k]: the point of the simplex's affine hull with equal power to all its vertices.
// Writes `ambient` coordinates to out. Returns false (out untouched) when the simplex is degenerate.
bool weighted_circumcenter(int ambient, int k, const double* points, const double* w, double* out);

// Barycentric coordinates (k+1 values) of the weighted circumcentre of the k-simplex.
bool weighted_circumcenter_barycentric(int ambient, int k, const double* points, const double* w, double* bary);

// Unsigned k-volume of a k-simplex in R^ambient (length, area, volume).
double simplex_volume(int ambient, int k, const double* points);

// Signed d-volume of a full-dimensional simplex (ambient == k): positive when positively oriented.
double signed_volume(int dim, const double* points);

// Local sub-simplex numbering used throughout hot. For a top simplex with local vertices 0..d:
//   edges   (2D): 01 02 12            (3D): 01 02 03 12 13 23
//   faces   (3D): face a is opposite local vertex a: 123, 023, 013, 012
inline constexpr int kEdgeVertices2[3][2] = {{0, 1}, {0, 2}, {1, 2}};
inline constexpr int kEdgeVertices3[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
inline constexpr int kFaceVertices3[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
// The three edges of face a (3D), as local edge ids, and for each the face vertex opposite it.
inline constexpr int kFaceEdges3[4][3] = {{3, 4, 5}, {1, 2, 5}, {0, 2, 4}, {0, 1, 3}};
inline constexpr int kFaceEdgeOpposite3[4][3] = {{3, 2, 1}, {3, 2, 0}, {3, 1, 0}, {2, 1, 0}};

// Signed distances of Appendix A for one top simplex, grouped by the sub-simplices they belong to.
struct SimplexDistances {
  int dim = 2;
  std::array<double, 3> center{};       // weighted circumcentre of the top simplex (ambient coords)
  std::array<double, 6> edge_length{};  // |e| per local edge
  std::array<double, 6> d_first{};      // d from the edge's first local vertex (d_second = |e| - d_first)
  // h: 2D, per local edge e: signed distance from c_e to c_T towards the opposite vertex.
  //    3D, per face a and its edge slot s (kFaceEdges3[a][s]): from c_e to c_face towards the opposite vertex.
  std::array<std::array<double, 3>, 4> h{};
  std::array<double, 4> H{};  // 3D, per face a: from c_face to c_T towards local vertex a
};

// All signed distances of one top simplex (dim 2 or 3, ambient >= dim). Returns false when degenerate.
bool simplex_distances(int dim, int ambient, const double* points, const double* w, SimplexDistances& out);

// ---- whole meshes -----------------------------------------------------------------------------------

// Weighted circumcentre of every top simplex (m * ambient_dim coordinates), in parallel. NaN coordinates
// mark degenerate simplices.
std::vector<double> weighted_circumcenters(const Mesh& mesh);

// Combinatorics: every k-simplex of the mesh once, with the top simplices' references to them.
struct Complex {
  int dim = 2;
  int num_vertices = 0;
  // cells[k]: the k-simplices, (k+1) sorted vertex indices each. cells[0] = every vertex 0..n-1,
  // cells[dim] = the top simplices as given (not sorted, orientation kept).
  std::array<std::vector<int>, 4> cells;
  // top_cells[k]: for each top simplex, the ids of its k-subsimplices in local order (see above);
  // binom(d+1, k+1) per top simplex.
  std::array<std::vector<int>, 4> top_cells;
  // boundary[k][id]: 1 when the k-simplex lies on the boundary (in a (d-1)-face with one coface).
  std::array<std::vector<char>, 4> boundary;
  // neighbors[(d+1)*s + a]: the top simplex across the facet opposite local vertex a, -1 on the boundary.
  std::vector<int> neighbors;
  // Facets ((d-1)-simplices) with more than two cofaces: the mesh is not a manifold there.
  int nonmanifold_facets = 0;

  int count(int k) const { return int(cells[k].size() / size_t(k + 1)); }
};

Complex build_complex(const Mesh& mesh);

// Primal and dual volumes of every k-simplex.
//   primal_volume[k][id] : |sigma| (1 for vertices, lengths, areas; signed volume for top simplices of
//                          full-dimensional meshes, unsigned area for surface triangles)
//   dual_volume[k][id]   : signed |*sigma| (1 for top simplices, as dual vertices)
//   circumcenters        : weighted circumcentre of every top simplex, ambient coords each, and its
//                          barycentric coordinates in the simplex
struct PrimalDual {
  int dim = 2;
  int ambient_dim = 2;
  std::array<std::vector<double>, 4> primal_volume;
  std::array<std::vector<double>, 4> dual_volume;
  std::vector<double> circumcenters;
  std::vector<double> circumcenter_barycentric;  // (d+1) per top simplex
  double volume = 0;                             // |M| = sum of top primal volumes
};

// Throws GeometryError when a top simplex is degenerate.
PrimalDual primal_dual_geometry(const Mesh& mesh, const Complex& complex);

// Signed volume and centroid of the dual cell of every vertex (the union of its signed flag pieces, DEC
// closure at the boundary), for full-dimensional meshes: volume n values, centroid n*dim coordinates
// (unreferenced vertices: volume 0, centroid = the vertex). Used by Lloyd (CVT) iterations.
void dual_cell_centroids(const Mesh& mesh, std::vector<double>& volume, std::vector<double>& centroid);

// Diagonal Hodge star *k: (*k)_ii = |*sigma_i| / |sigma_i|, as a vector and as a sparse diagonal matrix.
Eigen::VectorXd hodge_star_diagonal(const PrimalDual& geometry, int k);
Eigen::SparseMatrix<double> hodge_star(const PrimalDual& geometry, int k);

// Closed-form weighted cotan *1 of a planar or surface triangle mesh (Section 5 of the paper), per edge of
// complex.cells[1]; boundary edges get their single half. Must equal hodge_star_diagonal(g, 1).
Eigen::VectorXd weighted_cotan_star1(const Mesh& mesh, const Complex& complex);

}  // namespace hot
