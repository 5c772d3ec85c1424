#pragma once
// Mesh input/output (hot::io; the module's other files: domain.hpp — .poly, .xy, feature polylines —,
// sizing.hpp — background meshes —, dual.hpp — the dual's files). Format is chosen by file extension.
//
// Read:  .mesh (Medit, 2D and 3D: Vertices, Edges, Triangles, Tetrahedra with their refs; a sibling X.sol
//         with SolAtVertices, one scalar per vertex, is read as weights when present), .msh (Gmsh 4.1 and 2.2,
//         ASCII and binary: triangles or tetrahedra, lower-dimensional elements as boundary faces, physical
//         tags as refs, NodeData "weight" as weights), .vtu (VTK XML, ASCII / binary / zlib, inline or
//         appended: triangles or tetrahedra, point array "weight", point and cell arrays "ref"), .off (planar
//         z==0 -> 2D, else surface), .obj, .ply (ASCII), .stl (ASCII and binary) surfaces, .node/.ele
//         (TetGen/Triangle; weight = first vertex attribute when present).
// Write: .mesh (+ sibling .sol holding the weights), .msh (weights as NodeData "weight"), .off (+ sibling .sol),
//         .vtu (VTK XML unstructured grid, point field "weight", cell fields from CellFields), .node/.ele.
// A file that lists top simplices and faces one dimension lower (a tet mesh's triangles, a triangle mesh's
// edges) is read as a mesh with boundary faces (Mesh::boundary_faces), written back by .mesh and .msh.
// Vertices used by no simplex (isolated) are kept, in place, by every reader and writer.
// Every write goes to a temporary file in the same directory, then is renamed over the target; a mesh and
// its sibling .sol (or .node and .ele) are one unit: the .sol (the .ele) is renamed first and names its mesh
// (its .node) by an FNV-1a checksum of that file, and reading a pair whose checksum does not match is an
// error (ReadOptions::weights_file, given explicitly, is taken as it is).
// Errors: hot::InputError naming the file and line (missing file, unknown extension, malformed or truncated
// content, non-numeric tokens, NaN/inf, index out of range, mixed element dimensions that make no mesh).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

struct ReadOptions {
  std::string weights_file;  // overrides the sibling .sol when non-empty
};

Mesh read_mesh(const std::string& path, const ReadOptions& options = {});

// Reads a Medit .sol file with SolAtVertices (one scalar per vertex); expects exactly n values.
std::vector<double> read_weights(const std::string& path, int expected_vertices);

// How write_mesh encodes the formats that have several encodings (.vtu, .msh; the others are ASCII).
//   automatic : .vtu ASCII up to 100000 simplices, zlib-compressed binary above; .msh ASCII
//   ascii     : text, doubles in the shortest form that reads back as the same value
//   binary    : .vtu raw binary (base64, inline); .msh binary
//   compressed: .vtu zlib-compressed binary (base64, inline); refused for .msh
enum class Encoding { automatic, ascii, binary, compressed };
// "auto" | "ascii" | "binary" | "zlib"; throws hot::Error otherwise.
Encoding parse_encoding(const std::string& name);

struct WriteOptions {
  Encoding encoding = Encoding::automatic;
  std::string msh_version = "4.1";  // "4.1" | "2.2"
};

void write_mesh(const std::string& path, const Mesh& mesh, const CellFields& cell_fields = {},
                const WriteOptions& options = {});
void write_weights(const std::string& path, std::span<const double> weights);

// Writes `content` to `path` atomically (temporary file in the same directory, then rename).
void write_file_atomically(const std::string& path, const std::string& content);

// Several files written as one unit: every temporary is written and fsync'd before the first rename, then
// they are renamed in the order given. write_mesh uses it for a mesh and its weights: the .sol goes first
// and records a checksum of the mesh file it belongs to, which read_mesh checks, so that a process killed
// between the two renames leaves a pair that is refused when read, never silently mismatched weights.
struct OutputFile {
  std::string path;
  std::string_view content;
};
void write_files_atomically(std::span<const OutputFile> files);

}  // namespace hot
