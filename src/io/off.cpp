// Object File Format (.off), ASCII.
//
// Header "OFF" (or a variant with C/N/ST prefixes: extra per-vertex values are ignored), counts
// "nv nf [ne]" on the same line or the next, nv lines "x y z ...", nf lines "k i_1..i_k ..." with 0-based
// indices. Only triangles are supported: a face with more than 3 vertices is refused (triangulate first).
// Nothing but comments may follow the faces.
// When every z is 0 the mesh is planar (ambient 2), else a surface in R^3. Writing a 2D mesh writes z = 0.
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {
std::string str(std::string_view s) { return std::string(s); }
}  // namespace

ReadResult read_off(const std::string& path, const std::string& text) {
  TextCursor cur(text, '#');
  if (!cur.next_line()) throw InputError(path, 0, "empty file");
  const std::string_view header = cur.tokens()[0];
  size_t first_count = 0;
  if (!is_number(header)) {
    // [ST][C][N][4][n]OFF
    if (header.size() < 3 || header.substr(header.size() - 3) != "OFF")
      throw InputError(path, cur.line(), "expected the OFF header, got '" + str(header) + "'");
    const std::string_view prefix = header.substr(0, header.size() - 3);
    if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
      throw InputError(path, cur.line(), "unsupported OFF variant '" + str(header) + "' (only 3D vertices)");
    for (char ch : prefix)
      if (ch != 'S' && ch != 'T' && ch != 'C' && ch != 'N')
        throw InputError(path, cur.line(), "expected the OFF header, got '" + str(header) + "'");
    if (cur.tokens().size() > 1 && cur.tokens()[1] == "BINARY")
      throw InputError(path, cur.line(), "binary OFF files are not supported");
    first_count = 1;
  }
  if (first_count >= cur.tokens().size()) {
    if (!cur.next_line()) throw InputError(path, cur.line(), "file ends before the vertex and face counts");
    first_count = 0;
  }
  const auto& counts = cur.tokens();
  if (counts.size() - first_count < 2)
    throw InputError(
        path, cur.line(),
        "expected the vertex and face counts, got " + std::to_string(counts.size() - first_count) + " values");
  const int n = parse_count(counts[first_count], path, cur.line(), "vertex");
  const int m = parse_count(counts[first_count + 1], path, cur.line(), "face");
  if (counts.size() - first_count > 2) parse_count(counts[first_count + 2], path, cur.line(), "edge");
  if (counts.size() - first_count > 3)
    throw InputError(path, cur.line(), "unexpected '" + str(counts[first_count + 3]) + "' after the counts");

  check_declared_count(path, cur.line(), n, "vertices", 1, cur.bytes_left());
  check_declared_count(path, cur.line(), m, "faces", 1, cur.bytes_left());
  std::vector<double> coords;
  coords.reserve(size_t(n) * 3);
  for (int i = 0; i < n; ++i) {
    if (!cur.next_line())
      throw InputError(
          path, cur.line(),
          "file ends before the " + std::to_string(n) + " vertices announced (" + std::to_string(i) + " found)");
    const auto& t = cur.tokens();
    if (t.size() < 3) throw InputError(path, cur.line(), "expected 3 coordinates, got " + std::to_string(t.size()));
    for (int c = 0; c < 3; ++c) coords.push_back(parse_finite(t[size_t(c)], path, cur.line(), "coordinate"));
  }
  std::vector<int> simplices;
  simplices.reserve(size_t(m) * 3);
  for (int f = 0; f < m; ++f) {
    if (!cur.next_line())
      throw InputError(
          path, cur.line(),
          "file ends before the " + std::to_string(m) + " faces announced (" + std::to_string(f) + " found)");
    const auto& t = cur.tokens();
    const long long k = parse_integer(t[0], path, cur.line());
    if (k > 3)
      throw InputError(
          path, cur.line(),
          "face with " + std::to_string(k) + " vertices: only triangles are supported (triangulate the mesh first)");
    if (k < 3) throw InputError(path, cur.line(), "face with " + std::to_string(k) + " vertices (expected 3)");
    if (t.size() < 4)
      throw InputError(path, cur.line(), "expected 3 vertex indices, got " + std::to_string(t.size() - 1));
    for (int a = 1; a <= 3; ++a) {
      const long long index = parse_integer(t[size_t(a)], path, cur.line());
      if (index < 0 || index >= n) throw InputError(path, cur.line(), index_range_message(index, n, 0));
      simplices.push_back(int(index));
    }
  }
  // Faces beyond the count would be lost: the counts must be those of the file.
  if (cur.next_line())
    throw InputError(path, cur.line(),
                     "unexpected '" + str(cur.tokens()[0]) + "' after the " + std::to_string(n) + " vertices and " +
                         std::to_string(m) + " faces announced");
  ReadResult result;
  result.mesh = assemble(std::move(coords), 3, std::move(simplices), m > 0 ? 2 : 0);
  return result;
}

std::string format_off(const Mesh& mesh) {
  std::string out;
  const int n = mesh.num_vertices(), m = mesh.num_simplices(), d = mesh.ambient_dim;
  out.reserve(size_t(n) * 72 + size_t(m) * 24 + 32);
  out += "OFF\n";
  append_int(out, n);
  out += ' ';
  append_int(out, m);
  out += " 0\n";
  for (int i = 0; i < n; ++i) {
    append_point3(out, mesh.point(i), d);
    out += '\n';
  }
  for (int t = 0; t < m; ++t) {
    out += '3';
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      append_int(out, mesh.simplex(t)[a]);
    }
    out += '\n';
  }
  return out;
}

}  // namespace io_detail
}  // namespace hot
