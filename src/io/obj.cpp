// Wavefront .obj (read only): "v x y z [...]" vertices and "f a b c" faces, where each corner may be
// written v, v/vt, v//vn or v/vt/vn; indices are 1-based, negative ones count back from the last vertex
// defined so far. Only triangles are supported (a face with more corners is refused). Every other
// statement (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) is ignored.
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

ReadResult read_obj(const std::string& path, const std::string& text) {
  TextCursor cur(text, '#');
  std::vector<double> coords;
  PendingSimplices faces;
  faces.per = 3;
  int n = 0;
  while (cur.next_line()) {
    const auto& t = cur.tokens();
    const long line = cur.line();
    if (t[0] == "v") {
      if (t.size() < 4) throw InputError(path, line, "expected 3 coordinates, got " + std::to_string(t.size() - 1));
      for (int c = 1; c <= 3; ++c) coords.push_back(parse_finite(t[size_t(c)], path, line, "coordinate"));
      ++n;
    } else if (t[0] == "f") {
      const size_t corners = t.size() - 1;
      if (corners > 3)
        throw InputError(path, line,
                         "face with " + std::to_string(corners) +
                             " vertices: only triangles are supported (triangulate the mesh first)");
      if (corners < 3) throw InputError(path, line, "expected 3 vertex indices, got " + std::to_string(corners));
      for (size_t a = 1; a <= 3; ++a) {
        std::string_view corner = t[a];
        corner = corner.substr(0, corner.find('/'));
        const long long index = parse_integer(corner, path, line);
        if (index == 0) throw InputError(path, line, "vertex index 0 out of range (indices start at 1)");
        if (index < 0) {
          if (index < -static_cast<long long>(n))  // (not -index > n: -(-2^63) is not representable)
            throw InputError(path, line,
                             "relative vertex index " + std::to_string(index) + " out of range -" + std::to_string(n) +
                                 "..-1 (" + std::to_string(n) + " vertices defined so far)");
          faces.add(n + index, index, path, line, 1);
        } else {
          faces.add(index - 1, index, path, line, 1);
        }
      }
      faces.end_simplex(line);
    }
  }
  faces.check(n, path, 1);
  ReadResult result;
  const int simplex_dim = faces.count() > 0 ? 2 : 0;
  result.mesh = assemble(std::move(coords), 3, std::move(faces.indices), simplex_dim);
  return result;
}

}  // namespace io_detail
}  // namespace hot
