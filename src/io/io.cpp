// read_mesh / write_mesh: format dispatch by (case-insensitive) extension, and weights.
//
// Weights of a read mesh come from, in this order: ReadOptions::weights_file; the format itself (the
// first .node attribute, msh $NodeData, vtu point data); the sibling X.sol of the mesh file when it exists and
// is not one that hot wrote with another file of the same stem (X.mesh's, beside the X.stl it was made from);
// otherwise they are all zero.
// A read mesh therefore always has one weight per vertex.
#include <cstdint>
#include <filesystem>
#include <string>

#include "io_internal.hpp"

namespace hot {

namespace {

const char* const kReadable = ".mesh, .msh, .vtu, .off, .obj, .ply, .stl, .node, .ele";
const char* const kWritable = ".mesh, .msh, .vtu, .off, .node, .ele";

bool is_readable_extension(const std::string& ext) {
  return ext == ".mesh" || ext == ".msh" || ext == ".vtu" || ext == ".off" || ext == ".obj" || ext == ".ply" ||
         ext == ".stl" || ext == ".node" || ext == ".ele";
}

}  // namespace

namespace io_detail {

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// A .sol (an .ele) that names another mesh file (.node) than the one beside it: why, and how to recover.
std::string pair_mismatch_message(const std::string& mesh_path, const std::string& partner_path,
                                  std::uint64_t recorded) {
  namespace fs = std::filesystem;
  std::string msg = "was written with another " + file_name(mesh_path) +
                    " than the one beside it (checksum mismatch): the two files come from different runs (an "
                    "interrupted write?) or the mesh was edited since";
  // an interrupted write's complete temporary of the mesh (kill -9 between the two renames)
  std::error_code ec;
  const fs::path target(mesh_path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".tmp-";
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0 || !it->is_regular_file()) continue;
    if (content_checksum(read_file_contents(it->path().string())) == recorded)
      return msg + "; " + it->path().string() + " is the mesh it was written with: rename it to " + mesh_path +
             " to complete that write";
  }
  if (lower_extension(partner_path) == ".sol") return msg + "; give it explicitly as the weights file to use it anyway";
  return msg + "; write the pair again from the mesh you mean";
}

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
  else if (ext == ".msh")
    result = read_msh(path, bytes);
  else if (ext == ".vtu")
    result = read_vtu(path, bytes);
  else if (ext == ".off")
    result = read_off(path, bytes);
  else if (ext == ".obj")
    result = read_obj(path, bytes);
  else if (ext == ".ply")
    result = read_ply(path, bytes);
  else if (ext == ".stl")
    result = read_stl(path, bytes);
  else
    throw InputError(
        path, 0, "unknown mesh extension '" + ext + "' (expected .mesh, .msh, .vtu, .off, .obj, .ply, .stl, .node)");
  require_vertices(path, result.mesh);
  return result;
}

}  // namespace io_detail

namespace io_detail {

ReadResult read_mesh_file(const std::string& path, std::string* content) {
  const std::string ext = lower_extension(path);
  if (!is_readable_extension(ext)) {
    if (ext.empty())
      throw InputError(path, 0, std::string("mesh file name has no extension (expected ") + kReadable + ")");
    throw InputError(path, 0, "unknown mesh extension '" + ext + "' (expected " + kReadable + ")");
  }
  if (ext == ".node" || ext == ".ele") return read_tetgen(path);
  std::string bytes = read_file_contents(path);
  ReadResult result = read_mesh_bytes(path, bytes);
  if (content) *content = std::move(bytes);
  return result;
}

}  // namespace io_detail

Mesh read_mesh(const std::string& path, const ReadOptions& options) {
  using namespace io_detail;
  std::string content;  // the mesh file's bytes: a sibling .sol names them by checksum
  ReadResult result = read_mesh_file(path, &content);

  Mesh& mesh = result.mesh;
  const int n = mesh.num_vertices();
  if (!options.weights_file.empty()) {
    mesh.weights = read_weights(options.weights_file, n);
  } else if (!result.has_weights) {
    // A sibling .sol that hot wrote with another file of the same stem (the part.sol of part.mesh beside the
    // part.stl it was meshed from) is not this file's: zero weights. One written with this file's name but
    // another content is the other half of an interrupted write (or an edited file), one naming a file of another
    // stem was renamed or copied: both refused.
    const std::string sol = sibling_path(path, ".sol");
    std::string sol_text, partner;
    std::uint64_t recorded = 0;
    bool ours = path_exists(sol);
    if (ours) {
      sol_text = read_file_contents(sol);
      // another file of the same stem: its .sol; any other name (a renamed or copied .sol): checked, and refused
      const bool named = find_checksum_comment(sol_text, recorded, &partner);
      ours = !named || std::filesystem::path(partner).stem() != std::filesystem::path(path).stem() ||
             partner == file_name(path);
    }
    if (ours) {
      if (!partner.empty() && recorded != content_checksum(content))
        throw InputError(sol, 0, pair_mismatch_message(path, sol, recorded));
      mesh.weights = parse_sol(sol, sol_text, n);
    } else {
      mesh.weights.assign(size_t(n), 0.0);
    }
  }
  return std::move(result.mesh);
}

Encoding parse_encoding(const std::string& name) {
  if (name.empty() || name == "auto") return Encoding::automatic;
  if (name == "ascii") return Encoding::ascii;
  if (name == "binary") return Encoding::binary;
  if (name == "zlib") return Encoding::compressed;
  throw Error("unknown encoding '" + name + "' (expected auto, ascii, binary or zlib)");
}

void write_mesh(const std::string& path, const Mesh& mesh, const CellFields& cell_fields, const WriteOptions& options) {
  using namespace io_detail;
  const std::string ext = lower_extension(path);
  if (ext == ".obj" || ext == ".ply" || ext == ".stl")
    throw Error("cannot write " + path + ": '" + ext + "' is read-only (writable: " + kWritable + ")");
  if (ext != ".mesh" && ext != ".msh" && ext != ".off" && ext != ".vtu" && ext != ".node" && ext != ".ele")
    throw Error("cannot write " + path + ": unknown mesh extension '" + ext + "' (expected " + kWritable + ")");
  check_writable(path, mesh);

  // A mesh and its weights are one unit (io.hpp): the .sol, which names the mesh file by checksum, first.
  auto write_with_sol = [&](const std::string& mesh_text) {
    const std::string sol = sibling_path(path, ".sol");
    const std::string sol_text = checksum_comment(file_name(path), content_checksum(mesh_text)) +
                                 format_sol(weights_or_zeros(mesh), mesh.ambient_dim);
    const OutputFile files[] = {{sol, sol_text}, {path, mesh_text}};
    write_files_atomically(files);
  };
  if (ext == ".mesh") {
    write_with_sol(format_medit(mesh));
  } else if (ext == ".off") {
    if (mesh.dim == 3)
      throw Error("cannot write " + path +
                  ": OFF holds triangles only, not tetrahedra (use .mesh, .vtu or .node/.ele)");
    write_with_sol(format_off(mesh));
  } else if (ext == ".vtu") {
    write_file_atomically(path, format_vtu(path, mesh, cell_fields, vtu_encoding(mesh, options.encoding)));
  } else if (ext == ".msh") {
    if (options.encoding == Encoding::compressed)
      throw Error("cannot write " + path + ": .msh has no compressed encoding (use ascii or binary)");
    write_file_atomically(path, format_msh(path, mesh, options.msh_version, options.encoding == Encoding::binary));
  } else {
    // the weights are the .node's attribute; the .ele names its .node and goes first
    const std::string node = ext == ".node" ? path : sibling_path(path, ".node");
    const std::string ele = ext == ".ele" ? path : sibling_path(path, ".ele");
    const std::string node_text = format_node(mesh);
    const std::string ele_text = checksum_comment(file_name(node), content_checksum(node_text)) + format_ele(mesh);
    const OutputFile files[] = {{ele, ele_text}, {node, node_text}};
    write_files_atomically(files);
  }
}

}  // namespace hot
