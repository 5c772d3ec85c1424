// .vtu of a mesh (through VtuWriter): points with 3 components (z = 0 for planar meshes); cells VTK_TRIANGLE
// (5) or VTK_TETRA (10); point data "weight" (Float64) and, when the mesh has them, "ref" (Int32, the vertex
// refs); cell data: one Float64 array per CellFields entry (exactly one value per simplex) and "ref" (Int32,
// the simplex refs). Boundary faces are not written (a .vtu piece holds one kind of cell for hot).
#include <string>

#include "io_internal.hpp"
#include "vtu_writer.hpp"

namespace hot {
namespace io_detail {

VtuEncoding vtu_encoding(const Mesh& mesh, Encoding requested) {
  switch (requested) {
    case Encoding::ascii: return VtuEncoding::ascii;
    case Encoding::binary: return VtuEncoding::base64;
    case Encoding::compressed: return VtuEncoding::zlib;
    case Encoding::automatic: break;
  }
  return mesh.num_simplices() > kVtuAsciiUpTo ? VtuEncoding::zlib : VtuEncoding::ascii;
}

std::string format_vtu(const std::string& path, const Mesh& mesh, const CellFields& cell_fields, VtuEncoding encoding) {
  const int m = mesh.num_simplices();
  for (const auto& [name, values] : cell_fields) {
    if (name.empty()) throw Error("cannot write " + path + ": a cell field has an empty name");
    if (values.size() != size_t(m))
      throw Error("cannot write " + path + ": cell field '" + name + "' has " + std::to_string(values.size()) +
                  " values but the mesh has " + std::to_string(m) + " simplices");
    if (name == "ref" && !mesh.simplex_refs.empty())
      throw Error("cannot write " + path + ": the cell field name 'ref' is taken by the simplex refs");
  }
  VtuWriter vtu(encoding);
  vtu.set_points(mesh.positions, mesh.ambient_dim);
  vtu.add_cells(mesh.dim == 3 ? VtuWriter::kTetra : VtuWriter::kTriangle, mesh.simplices, mesh.simplex_size());
  vtu.add_point_data("weight", weights_or_zeros(mesh));
  if (!mesh.vertex_refs.empty())
    vtu.add_point_data("ref", std::vector<std::int32_t>(mesh.vertex_refs.begin(), mesh.vertex_refs.end()));
  for (const auto& [name, values] : cell_fields) vtu.add_cell_data(name, values);
  if (!mesh.simplex_refs.empty())
    vtu.add_cell_data("ref", std::vector<std::int32_t>(mesh.simplex_refs.begin(), mesh.simplex_refs.end()));
  return vtu.document("cannot write " + path);
}

}  // namespace io_detail
}  // namespace hot
