#pragma once
// A simplicial mesh with vertex weights, stored as flat arrays (libigl style: no hidden state).
//
//   positions : n * ambient_dim doubles, vertex i at positions[ambient_dim*i + 0..ambient_dim-1]
//   weights   : n doubles (power(x) = |x - x_i|^2 - w_i); all zero for an unweighted mesh
//   simplices : m * (dim+1) vertex indices of the top-dimensional simplices
//
// Optional fields (empty = absent) that readers fill and writers carry, so that nothing is lost in a round trip:
//   vertex_refs        : n reference tags (Medit's vertex ref; Gmsh: the physical tag of a point element)
//   simplex_refs       : m reference tags of the top simplices (Medit's element ref, Gmsh's physical tag)
//   boundary_faces     : k * dim vertex indices of lower-dimensional elements listed by the file: the
//                        triangles of a tet mesh, the edges of a triangle mesh (boundary or interface faces)
//   boundary_face_refs : k reference tags of those faces (empty, or one per face)
//   ref_names          : names of refs (Gmsh $PhysicalNames), face_volumes: the volumes a surface ref bounds
// They do not enter any computation; an operation that renumbers vertices permutes vertex_refs and
// renumbers boundary_faces with them.
//
// dim is the intrinsic dimension of the top simplices (2: triangles, 3: tetrahedra); ambient_dim is the
// dimension of the space the vertices live in (2 or 3). dim == 2, ambient_dim == 3 is a triangle surface
// in R^3, whose primal-dual geometry is intrinsic (computed per triangle in its own plane).
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <span>
#include <vector>

namespace hot {

struct Mesh {
  int dim = 2;
  int ambient_dim = 2;
  std::vector<double> positions;
  std::vector<double> weights;
  std::vector<int> simplices;
  std::vector<int> vertex_refs;         // n or empty
  std::vector<int> simplex_refs;        // m or empty
  std::vector<int> boundary_faces;      // k * dim indices
  std::vector<int> boundary_face_refs;  // k or empty
  // Gmsh's elementary entities (the CAD volume or face an element meshes) of the top simplices and boundary
  // faces, where the file had them: m / k or empty (0: none). Several entities may share a physical group
  // (ref); a .msh write keeps them apart.
  std::vector<int> simplex_entities;
  std::vector<int> boundary_face_entities;
  // Names of refs, where the format has them (Gmsh's $PhysicalNames): (dimension of the elements, ref) -> name.
  std::map<std::pair<int, int>, std::string> ref_names;
  // A Gmsh surface mesh of volumes ($Entities): the physical volumes each physical surface bounds (so that the
  // volumes a surface domain's regions are can be named after them).
  std::map<int, std::vector<int>> face_volumes;

  int num_vertices() const { return ambient_dim > 0 ? int(positions.size() / size_t(ambient_dim)) : 0; }
  int num_simplices() const { return int(simplices.size() / size_t(dim + 1)); }
  int simplex_size() const { return dim + 1; }
  const double* point(int i) const { return positions.data() + size_t(ambient_dim) * size_t(i); }
  double* point(int i) { return positions.data() + size_t(ambient_dim) * size_t(i); }
  const int* simplex(int s) const { return simplices.data() + size_t(dim + 1) * size_t(s); }
  bool is_surface() const { return ambient_dim > dim; }
  int num_boundary_faces() const { return dim > 0 ? int(boundary_faces.size() / size_t(dim)) : 0; }
  const int* boundary_face(int f) const { return boundary_faces.data() + size_t(dim) * size_t(f); }
};

// Per-simplex (cell) scalar fields, by name: what the formats that carry them write (.vtu; write_mesh,
// hot/io/io.hpp), e.g. the quality fields of simplex_quality_fields (hot/core/stats.hpp).
using CellFields = std::map<std::string, std::vector<double>>;

// What is wrong with a mesh, or an empty string when it is usable: dimensions in {2,3} with
// dim <= ambient_dim, array sizes consistent, finite coordinates and weights, indices in range, no repeated
// vertex within a simplex, no degenerate (zero-volume, relative to the edge lengths) simplex; the optional
// fields empty or of their size (n vertex refs, m simplex refs, a multiple of dim boundary-face indices in
// range, one ref per boundary face).
// `source` prefixes the message (typically the file name).
std::string mesh_problem(const Mesh& mesh);

// The part of mesh_problem about the optional fields (refs and boundary faces), empty when they are fine.
std::string optional_fields_problem(const Mesh& mesh);

// Throws GeometryError with `source: ` + mesh_problem(mesh) when the mesh is not usable.
void validate_mesh(const Mesh& mesh, const std::string& source = "mesh");

// Number of vertices referenced by no simplex (for a regular triangulation: the hidden vertices; for a file
// read: isolated vertices, which every command keeps in place with their weight).
int count_unreferenced_vertices(const Mesh& mesh);

// The edges of the top simplices, each once as (i, j) with i < j, sorted.
std::vector<std::pair<int, int>> mesh_edges(const Mesh& mesh);
// The same of any simplices (`vertices_per_simplex` indices each, all >= 0): the edges as (a < b), sorted, each
// once. A counting sort by the first vertex, then each vertex's few neighbours sorted.
std::vector<std::pair<int, int>> simplex_edges(std::span<const int> simplices, int vertices_per_simplex);

// The mesh with its vertices renumbered: vertex i of the result is vertex order[i] of `mesh` (order a
// permutation of 0..n-1). Positions, weights, vertex refs move with their vertex; simplices and boundary
// faces are renumbered.
Mesh permute_vertices(const Mesh& mesh, const std::vector<int>& order);

// Gives `to`, a remeshing of the domain of `from` (same dimensions), the reference tags of `from`:
//   vertex refs       : vertex i of `to` takes the ref of vertex vertex_origin[i] of `from` (-1: ref 0);
//   simplex refs      : a simplex takes the ref of the simplex of `from` containing its centroid (full-
//                       dimensional meshes; the nearest centroid of `from` when none contains it, or on surfaces);
//   boundary faces    : when `from` has any, `to` gets its own boundary facets (facets of one simplex,
//                       oriented outward for positive simplices), each with the ref of the nearest (by centroid)
//                       boundary face of `from`;
//   entities          : Gmsh's elementary entities, from the same simplex / face as the ref;
//   ref_names         : the names of `from`'s refs, added to `to`'s.
// A field `from` lacks is left as it is in `to`.
void transfer_references(const Mesh& from, Mesh& to, const std::vector<int>& vertex_origin);

// Defects that make a mesh no embedding of its domain (src/core/mesh/mesh_defects.cpp says how each is
// found). inverted, folded and overlapping are measured on full-dimensional meshes only (dim ==
// ambient_dim); duplicated on every mesh. first_*: the smallest simplex id showing it, -1 when none.
struct MeshDefects {
  int inverted = 0;       // negative signed volume (0 when every simplex is negative: a reversed mesh)
  int duplicated = 0;     // the vertex set of an earlier top simplex
  int folded_facets = 0;  // interior facets with both cofaces on the same side
  int overlapping = 0;    // top simplices holding another's vertex or centroid strictly inside
  int first_inverted = -1, first_duplicated = -1, first_folded = -1, first_overlapping = -1;
  bool any() const { return inverted || duplicated || folded_facets || overlapping; }
  // "2 inverted triangles (negative signed volume) (the first is simplex 3); ...", empty when none
  std::string describe(int dim) const;
};
MeshDefects mesh_defects(const Mesh& mesh);
struct Complex;
// The same with the mesh's complex already built (its neighbours give the folds).
MeshDefects mesh_defects(const Mesh& mesh, const Complex& complex);

// Reorients the top simplices of a full-dimensional mesh (dim == ambient_dim) so that every signed volume
// is positive; returns how many were flipped. Surfaces are left untouched (returns 0).
int orient_positively(Mesh& mesh);

}  // namespace hot
