// read_mesh / write_mesh: format dispatch by (case-insensitive) extension, and weights.
//
// Weights of a read mesh come from, in this order: ReadOptions::weights_file; the format itself (the
// first .node attribute); the sibling X.sol of the mesh file when it exists; otherwise they are all zero.
// A read mesh therefore always has one weight per vertex.
#include <string>

#include "io_internal.hpp"

namespace hot {

namespace {

const char* const kReadable = ".mesh, .off, .obj, .ply, .stl, .node, .ele";
const char* const kWritable = ".mesh, .off, .vtu, .node, .ele";

bool is_readable_extension(const std::string& ext) {
  return ext == ".mesh" || ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".node" ||
         ext == ".ele";
}

}  // namespace

namespace io_detail {

void require_vertices(const std::string& path, const Mesh& mesh) {
  // (an OBJ reader skips every statement it does not know: any text file would read as an empty mesh)
  if (mesh.num_vertices() == 0) throw InputError(path, 0, "no vertices in the file: nothing to read as a mesh");
}

ReadResult read_mesh_bytes(const std::string& path, const std::string& bytes) {
  const std::string ext = lower_extension(path);
  if (ext == ".node") return parse_tetgen(path, bytes, with_extension(path, ".ele"), nullptr);
  if (is_blank(bytes)) throw InputError(path, 0, "empty file");
  ReadResult result;
  if (ext == ".mesh")
    result = read_medit(path, bytes);
  else if (ext == ".off")
    result = read_off(path, bytes);
  else if (ext == ".obj")
    result = read_obj(path, bytes);
  else if (ext == ".ply")
    result = read_ply(path, bytes);
  else if (ext == ".stl")
    result = read_stl(path, bytes);
  else
    throw InputError(path, 0, "unknown mesh extension '" + ext + "' (expected .mesh, .off, .obj, .ply, .stl, .node)");
  require_vertices(path, result.mesh);
  return result;
}

}  // namespace io_detail

Mesh read_mesh(const std::string& path, const ReadOptions& options) {
  using namespace io_detail;
  const std::string ext = lower_extension(path);
  if (!is_readable_extension(ext)) {
    if (ext == ".vtu") throw InputError(path, 0, std::string("'.vtu' files are write-only (readable: ") + kReadable + ")");
    if (ext.empty()) throw InputError(path, 0, std::string("mesh file name has no extension (expected ") + kReadable + ")");
    throw InputError(path, 0, "unknown mesh extension '" + ext + "' (expected " + kReadable + ")");
  }

  ReadResult result = ext == ".node" || ext == ".ele" ? read_tetgen(path) : read_mesh_bytes(path, read_file_contents(path));

  Mesh& mesh = result.mesh;
  const int n = mesh.num_vertices();
  if (!options.weights_file.empty()) {
    mesh.weights = read_weights(options.weights_file, n);
  } else if (!result.has_weights) {
    const std::string sol = sibling_path(path, ".sol");
    if (path_exists(sol))
      mesh.weights = read_weights(sol, n);
    else
      mesh.weights.assign(size_t(n), 0.0);
  }
  return std::move(result.mesh);
}

void write_mesh(const std::string& path, const Mesh& mesh, const CellFields& cell_fields) {
  using namespace io_detail;
  const std::string ext = lower_extension(path);
  if (ext == ".obj" || ext == ".ply" || ext == ".stl")
    throw Error("cannot write " + path + ": '" + ext + "' is read-only (writable: " + kWritable + ")");
  if (ext != ".mesh" && ext != ".off" && ext != ".vtu" && ext != ".node" && ext != ".ele")
    throw Error("cannot write " + path + ": unknown mesh extension '" + ext + "' (expected " + kWritable + ")");
  check_writable(path, mesh);

  if (ext == ".mesh") {
    write_file_atomically(path, format_medit(mesh));
    write_file_atomically(sibling_path(path, ".sol"), format_sol(weights_or_zeros(mesh), mesh.ambient_dim));
  } else if (ext == ".off") {
    if (mesh.dim == 3)
      throw Error("cannot write " + path + ": OFF holds triangles only, not tetrahedra (use .mesh, .vtu or .node/.ele)");
    write_file_atomically(path, format_off(mesh));
    write_file_atomically(sibling_path(path, ".sol"), format_sol(weights_or_zeros(mesh), mesh.ambient_dim));
  } else if (ext == ".vtu") {
    write_file_atomically(path, format_vtu(path, mesh, cell_fields));
  } else {
    const std::string node = ext == ".node" ? path : sibling_path(path, ".node");
    const std::string ele = ext == ".ele" ? path : sibling_path(path, ".ele");
    write_file_atomically(node, format_node(mesh));
    write_file_atomically(ele, format_ele(mesh));
  }
}

}  // namespace hot
