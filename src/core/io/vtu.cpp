// VTK XML UnstructuredGrid (.vtu), ASCII, write only. Points always have 3 components (z = 0 for planar
// meshes); cells are VTK_TRIANGLE (5) or VTK_TETRA (10); point field "weight"; one Float64 cell field per
// CellFields entry, which must hold exactly one value per simplex.
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

void append_values(std::string& out, const std::vector<double>& values) {
  for (size_t i = 0; i < values.size(); ++i) {
    out += (i % 8 == 0) ? "\n          " : " ";
    append_double(out, values[i]);
  }
  out += "\n        ";
}

}  // namespace

std::string format_vtu(const std::string& path, const Mesh& mesh, const CellFields& cell_fields) {
  const int n = mesh.num_vertices(), m = mesh.num_simplices(), d = mesh.ambient_dim, s = mesh.simplex_size();
  for (const auto& [name, values] : cell_fields) {
    if (name.empty()) throw Error("cannot write " + path + ": a cell field has an empty name");
    if (values.size() != size_t(m))
      throw Error("cannot write " + path + ": cell field '" + name + "' has " + std::to_string(values.size()) +
                  " values but the mesh has " + std::to_string(m) + " simplices");
  }
  std::string out;
  out.reserve(size_t(n) * 80 + size_t(m) * (size_t(s) * 10 + 24 * (cell_fields.size() + 1)) + 1024);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"";
  append_int(out, n);
  out += "\" NumberOfCells=\"";
  append_int(out, m);
  out += "\">\n";

  out += "      <PointData Scalars=\"weight\">\n";
  out += "        <DataArray type=\"Float64\" Name=\"weight\" format=\"ascii\">";
  append_values(out, weights_or_zeros(mesh));
  out += "</DataArray>\n      </PointData>\n";

  out += "      <CellData>\n";
  for (const auto& [name, values] : cell_fields) {
    out += "        <DataArray type=\"Float64\" Name=\"" + xml_escape(name) + "\" format=\"ascii\">";
    append_values(out, values);
    out += "</DataArray>\n";
  }
  out += "      </CellData>\n";

  out += "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">";
  for (int i = 0; i < n; ++i) {
    out += "\n          ";
    append_point3(out, mesh.point(i), d);
  }
  out += "\n        </DataArray>\n      </Points>\n";

  out += "      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">";
  for (int t = 0; t < m; ++t) {
    out += "\n          ";
    for (int a = 0; a < s; ++a) {
      if (a) out += ' ';
      append_int(out, mesh.simplex(t)[a]);
    }
  }
  out += "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">";
  for (int t = 0; t < m; ++t) {
    out += (t % 16 == 0) ? "\n          " : " ";
    append_int(out, static_cast<long long>(t + 1) * s);
  }
  out += "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">";
  const char* type = mesh.dim == 3 ? "10" : "5";
  for (int t = 0; t < m; ++t) {
    out += (t % 32 == 0) ? "\n          " : " ";
    out += type;
  }
  out += "\n        </DataArray>\n      </Cells>\n";
  out += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

}  // namespace io_detail
}  // namespace hot
