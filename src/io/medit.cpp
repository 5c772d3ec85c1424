// Medit ASCII .mesh and .sol files.
//
// A .mesh file is a sequence of keywords, each followed by its count (on the same line or the next one)
// and that many entries. Vertices, Triangles and Tetrahedra are read (one entry per line, the trailing
// reference optional); every other section is skipped by skipping the numbers that follow its keyword,
// so sections unknown to this reader are skipped correctly too. Quadrilaterals, Hexahedra, Prisms and
// Pyramids are refused when they would be top-dimensional elements (quadrilaterals next to tetrahedra are
// ignored). References are kept: the vertices' (Mesh::vertex_refs), the top simplices' (simplex_refs), and
// the faces one dimension lower — Triangles next to Tetrahedra, Edges next to Triangles — are kept as
// Mesh::boundary_faces with their refs (Edges of a tet mesh are dropped). A missing reference reads as 0.
#include <cctype>
#include <climits>
#include <cmath>
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

bool is_keyword(std::string_view token) {
  return !token.empty() && std::isalpha(static_cast<unsigned char>(token[0])) && !is_number(token);
}

std::string str(std::string_view s) { return std::string(s); }

// Reads the count following a keyword.
int read_count(TextCursor& cur, const std::string& path, std::string_view keyword, const char* what) {
  std::string_view token;
  const long keyword_line = cur.line();
  if (!cur.next_token(token))
    throw InputError(path, keyword_line, "file ends after '" + str(keyword) + "' (count missing)");
  if (is_keyword(token))
    throw InputError(
        path, cur.line(),
        "expected the " + std::string(what) + " count after '" + str(keyword) + "', got '" + str(token) + "'");
  return parse_count(token, path, cur.line(), what);
}

// Skips the numbers of a section whose entries are not read.
void skip_numbers(TextCursor& cur) {
  std::string_view token;
  while (cur.peek_token(token) && !is_keyword(token)) cur.next_token(token);
}

// Entries of a section start on their own line.
void expect_line_end(TextCursor& cur, const std::string& path, const char* what) {
  if (cur.has_rest())
    throw InputError(path, cur.line(),
                     "unexpected '" + str(cur.tokens()[cur.consumed()]) + "' after the " + what + " count");
}

// Moves to the line of entry i of `count`; throws when the file or the section ends early.
void next_entry(TextCursor& cur, const std::string& path, int i, int count, const char* plural, long section_line) {
  if (!cur.next_line())
    throw InputError(path, cur.line(),
                     "file ends before the " + std::to_string(count) + " " + plural + " announced (line " +
                         std::to_string(section_line) + " announces them, " + std::to_string(i) + " found)");
  if (is_keyword(cur.tokens()[0]))
    throw InputError(path, cur.line(),
                     "section ends after " + std::to_string(i) + " of the " + std::to_string(count) + " " + plural +
                         " announced, at '" + str(cur.tokens()[0]) + "'");
}

void read_elements(TextCursor& cur, const std::string& path, int count, int per, const char* plural, long section_line,
                   PendingSimplices& out) {
  out.per = per;
  check_declared_count(path, cur.line(), count, plural, 1, cur.bytes_left());
  out.indices.reserve(size_t(count) * size_t(per));
  out.lines.reserve(size_t(count));
  for (int e = 0; e < count; ++e) {
    next_entry(cur, path, e, count, plural, section_line);
    const auto& t = cur.tokens();
    const long line = cur.line();
    if (t.size() < size_t(per))
      throw InputError(path, line,
                       "expected " + std::to_string(per) + " vertex indices, got " + std::to_string(t.size()));
    if (t.size() > size_t(per) + 1)
      throw InputError(path, line,
                       "expected " + std::to_string(per) + " vertex indices and a reference, got " +
                           std::to_string(t.size()) + " values");
    for (int a = 0; a < per; ++a) {
      const long long index = parse_integer(t[size_t(a)], path, line);
      out.add(index - 1, index, path, line, 1);
    }
    out.refs.push_back(t.size() == size_t(per) + 1 ? parse_ref(t[size_t(per)], path, line) : 0);
    out.end_simplex(line);
    cur.consume_line();
  }
}

}  // namespace

namespace {

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// The sections of a .mesh file, keyword by keyword, then the mesh they make.
class MeditReader {
 public:
  MeditReader(const std::string& path, const std::string& text) : path_(path), cur_(text, '#') {
    edges_.per = 2;
    triangles_.per = 3;
    tetrahedra_.per = 4;
  }

  ReadResult read() {
    std::string_view keyword;
    while (cur_.next_token(keyword)) {
      const long line = cur_.line();
      if (!is_keyword(keyword)) throw InputError(path_, line, "expected a keyword, got '" + str(keyword) + "'");
      if (iequals(keyword, "End")) break;
      section(keyword, line);
    }
    if (dimension_ == 0) throw InputError(path_, 0, "no Dimension keyword (not a Medit mesh file?)");
    if (!have_vertices_) throw InputError(path_, 0, "no Vertices section");
    if (!unsupported_volume_.empty())
      throw InputError(path_, unsupported_volume_line_,
                       lower(unsupported_volume_) + " are not supported (only triangles and tetrahedra)");
    return assemble_mesh();
  }

 private:
  void section(std::string_view keyword, long line) {
    if (iequals(keyword, "MeshVersionFormatted")) {
      const long long version = keyword_value("MeshVersionFormatted", line);
      if (version < 1 || version > 4)
        throw InputError(path_, cur_.line(), "unsupported MeshVersionFormatted " + std::to_string(version));
    } else if (iequals(keyword, "Dimension")) {
      const long long d = keyword_value("Dimension", line);
      if (d != 2 && d != 3)
        throw InputError(path_, cur_.line(), "unsupported Dimension " + std::to_string(d) + " (expected 2 or 3)");
      if (dimension_ != 0 && dimension_ != d) throw InputError(path_, cur_.line(), "Dimension given twice");
      dimension_ = int(d);
    } else if (iequals(keyword, "Vertices")) {
      read_vertices(keyword, line);
    } else if (iequals(keyword, "Edges")) {
      read_edges(keyword, line);
    } else if (iequals(keyword, "Triangles")) {
      if (triangles_.count() > 0) throw InputError(path_, line, "second Triangles section");
      const int m = read_count(cur_, path_, keyword, "triangle");
      expect_line_end(cur_, path_, "triangle");
      read_elements(cur_, path_, m, 3, "triangles", line, triangles_);
    } else if (iequals(keyword, "Tetrahedra")) {
      if (tetrahedra_.count() > 0) throw InputError(path_, line, "second Tetrahedra section");
      const int m = read_count(cur_, path_, keyword, "tetrahedron");
      if (m > 0 && dimension_ == 2)
        throw InputError(path_, line, "Tetrahedra in a Dimension 2 file (tetrahedra need 3D vertices)");
      if (m > 0 && dimension_ == 0) throw InputError(path_, line, "Tetrahedra before Dimension");
      expect_line_end(cur_, path_, "tetrahedron");
      read_elements(cur_, path_, m, 4, "tetrahedra", line, tetrahedra_);
    } else if (iequals(keyword, "Identifier") || iequals(keyword, "Geometry")) {
      // A (quoted) string, on this line or the next.
      if (cur_.has_rest())
        cur_.consume_line();
      else
        cur_.next_line(), cur_.consume_line();
    } else {
      other_section(keyword, line);
    }
  }

  // The integer after MeshVersionFormatted or Dimension (`name`).
  long long keyword_value(const char* name, long line) {
    std::string_view v;
    if (!cur_.next_token(v)) throw InputError(path_, line, std::string("file ends after '") + name + "'");
    return parse_integer(v, path_, cur_.line());
  }

  void read_vertices(std::string_view keyword, long line) {
    if (dimension_ == 0) throw InputError(path_, line, "Vertices before Dimension");
    if (have_vertices_) throw InputError(path_, line, "second Vertices section");
    n_ = read_count(cur_, path_, keyword, "vertex");
    expect_line_end(cur_, path_, "vertex");
    have_vertices_ = true;
    check_declared_count(path_, cur_.line(), n_, "vertices", 1, cur_.bytes_left());
    coords_.reserve(size_t(n_) * size_t(dimension_));
    vertex_refs_.reserve(size_t(n_));
    for (int i = 0; i < n_; ++i) {
      next_entry(cur_, path_, i, n_, "vertices", line);
      const auto& t = cur_.tokens();
      if (t.size() != size_t(dimension_) && t.size() != size_t(dimension_) + 1)
        throw InputError(path_, cur_.line(),
                         "expected " + std::to_string(dimension_) + " coordinates and a reference, got " +
                             std::to_string(t.size()) + " values");
      for (int c = 0; c < dimension_; ++c)
        coords_.push_back(parse_finite(t[size_t(c)], path_, cur_.line(), "coordinate"));
      vertex_refs_.push_back(t.size() == size_t(dimension_) + 1 ? parse_ref(t[size_t(dimension_)], path_, cur_.line())
                                                                : 0);
      cur_.consume_line();
    }
  }

  // Medit's "v1 v2 ref" triples, read by their count whatever the line breaks (Edges were long skipped by their
  // numbers, and files in the wild break their lines anywhere).
  void read_edges(std::string_view keyword, long line) {
    if (edges_.count() > 0) throw InputError(path_, line, "second Edges section");
    const int m = read_count(cur_, path_, keyword, "edge");
    check_declared_count(path_, cur_.line(), m, "edges", 1, cur_.bytes_left());
    edges_.indices.reserve(size_t(m) * 2);
    for (int e = 0; e < m; ++e) {
      long long values[3];
      for (long long& v : values) {
        std::string_view token;
        if (!cur_.next_token(token))
          throw InputError(path_, cur_.line(),
                           "file ends before the " + std::to_string(m) + " edges announced (line " +
                               std::to_string(line) + " announces them, " + std::to_string(e) + " found)");
        if (is_keyword(token))
          throw InputError(path_, cur_.line(),
                           "section ends after " + std::to_string(e) + " of the " + std::to_string(m) +
                               " edges announced, at '" + str(token) + "'");
        v = parse_integer(token, path_, cur_.line());
      }
      for (int a = 0; a < 2; ++a) edges_.add(values[a] - 1, values[a], path_, cur_.line(), 1);
      if (values[2] < INT_MIN || values[2] > INT_MAX)
        throw InputError(path_, cur_.line(),
                         "reference " + std::to_string(values[2]) + " out of range (references are ints)");
      edges_.refs.push_back(int(values[2]));
      edges_.end_simplex(cur_.line());
    }
  }

  // A section this reader skips; quadrilaterals and volume elements other than tetrahedra are remembered (they
  // are refused when they would be top-dimensional).
  void other_section(std::string_view keyword, long line) {
    const bool face = iequals(keyword, "Quadrilaterals");
    const bool volume = iequals(keyword, "Hexahedra") || iequals(keyword, "Prisms") || iequals(keyword, "Pyramids");
    if (face || volume) {
      const int m = read_count(cur_, path_, keyword, "element");
      if (m > 0 && face && unsupported_face_.empty()) unsupported_face_ = str(keyword), unsupported_face_line_ = line;
      if (m > 0 && volume && unsupported_volume_.empty())
        unsupported_volume_ = str(keyword), unsupported_volume_line_ = line;
    }
    skip_numbers(cur_);
  }

  ReadResult assemble_mesh() {
    ReadResult result;
    if (tetrahedra_.count() > 0) {
      tetrahedra_.check(n_, path_, 1);
      triangles_.check(n_, path_, 1);
      result.mesh = assemble(std::move(coords_), dimension_, std::move(tetrahedra_.indices), 3);
      result.mesh.simplex_refs = std::move(tetrahedra_.refs);
      result.mesh.boundary_faces = std::move(triangles_.indices);
      result.mesh.boundary_face_refs = std::move(triangles_.refs);
    } else {
      if (!unsupported_face_.empty())
        throw InputError(path_, unsupported_face_line_,
                         lower(unsupported_face_) + " are not supported (only triangles and tetrahedra)");
      triangles_.check(n_, path_, 1);
      const int simplex_dim = triangles_.count() > 0 ? 2 : 0;
      result.mesh = assemble(std::move(coords_), dimension_, std::move(triangles_.indices), simplex_dim);
      result.mesh.simplex_refs = std::move(triangles_.refs);
      if (result.mesh.dim == 2) {
        edges_.check(n_, path_, 1);
        result.mesh.boundary_faces = std::move(edges_.indices);
        result.mesh.boundary_face_refs = std::move(edges_.refs);
      }
    }
    result.mesh.vertex_refs = std::move(vertex_refs_);
    return result;
  }

  const std::string& path_;
  TextCursor cur_;
  int dimension_ = 0;
  bool have_vertices_ = false;
  int n_ = 0;
  std::vector<double> coords_;
  std::vector<int> vertex_refs_;
  PendingSimplices edges_, triangles_, tetrahedra_;
  std::string unsupported_volume_, unsupported_face_;  // first such element kind found, with its line
  long unsupported_volume_line_ = 0, unsupported_face_line_ = 0;
};

}  // namespace

ReadResult read_medit(const std::string& path, const std::string& text) { return MeditReader(path, text).read(); }

std::string format_medit(const Mesh& mesh) {
  std::string out;
  const int n = mesh.num_vertices(), m = mesh.num_simplices(), d = mesh.ambient_dim, s = mesh.simplex_size();
  out.reserve(size_t(n) * size_t(d) * 24 + size_t(m) * size_t(s) * 8 + 128);
  out += "MeshVersionFormatted 2\n\nDimension ";
  append_int(out, d);
  out += "\n\nVertices\n";
  append_int(out, n);
  out += '\n';
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < d; ++c) {
      append_double(out, mesh.point(i)[c]);
      out += ' ';
    }
    append_int(out, mesh.vertex_refs.empty() ? 0 : mesh.vertex_refs[size_t(i)]);
    out += '\n';
  }
  auto section = [&out](const char* keyword, int count, int per, const int* indices, const std::vector<int>& refs) {
    out += keyword;
    append_int(out, count);
    out += '\n';
    for (int t = 0; t < count; ++t) {
      for (int a = 0; a < per; ++a) {
        append_int(out, static_cast<long long>(indices[size_t(t) * size_t(per) + size_t(a)]) + 1);
        out += ' ';
      }
      append_int(out, refs.empty() ? 0 : refs[size_t(t)]);
      out += '\n';
    }
  };
  // lower-dimensional elements first, as Medit orders its sections
  if (!mesh.boundary_faces.empty())
    section(mesh.dim == 3 ? "\nTriangles\n" : "\nEdges\n", mesh.num_boundary_faces(), mesh.dim,
            mesh.boundary_faces.data(), mesh.boundary_face_refs);
  section(mesh.dim == 3 ? "\nTetrahedra\n" : "\nTriangles\n", m, s, mesh.simplices.data(), mesh.simplex_refs);
  out += "\nEnd\n";
  return out;
}

std::string format_sol(std::span<const double> weights, int dimension) {
  std::string out;
  out.reserve(weights.size() * 24 + 96);
  out += "MeshVersionFormatted 2\n\nDimension ";
  append_int(out, dimension);
  out += "\n\nSolAtVertices\n";
  append_int(out, static_cast<long long>(weights.size()));
  out += "\n1 1\n";
  for (double w : weights) {
    append_double(out, w);
    out += '\n';
  }
  out += "\nEnd\n";
  return out;
}

namespace {

// The values of a SolAtVertices section, its count already read (on line count_line).
std::vector<double> read_sol_values(TextCursor& cur, const std::string& path, int n, long count_line,
                                    int expected_vertices, const SolValues& what) {
  std::string_view token;
  if (!cur.next_token(token)) throw InputError(path, cur.line(), "file ends before the solution types");
  const long long types = parse_integer(token, path, cur.line());
  if (types != 1)
    throw InputError(path, cur.line(),
                     "expected one solution per vertex, got " + std::to_string(types) + " (only scalar " + what.plural +
                         " are supported)");
  if (!cur.next_token(token)) throw InputError(path, cur.line(), "file ends before the solution type");
  const long long type = parse_integer(token, path, cur.line());
  if (type != 1)
    throw InputError(path, cur.line(),
                     "solution type " + std::to_string(type) + " is not a scalar (type 1); only scalar " + what.plural +
                         " are supported");
  if (expected_vertices >= 0 && n != expected_vertices)
    throw InputError(path, count_line,
                     "has " + std::to_string(n) + " " + what.plural + " but " + what.mesh + " has " +
                         std::to_string(expected_vertices) + " vertices");
  check_declared_count(path, count_line, n, what.plural, 1, cur.bytes_left());
  std::vector<double> values;
  values.reserve(size_t(n));
  for (int i = 0; i < n; ++i) {
    if (!cur.next_token(token))
      throw InputError(path, cur.line(),
                       "file ends before the " + std::to_string(n) + " " + what.plural + " announced (" +
                           std::to_string(i) + " found)");
    if (is_keyword(token))
      throw InputError(path, cur.line(),
                       "section ends after " + std::to_string(i) + " of the " + std::to_string(n) + " " + what.plural +
                           " announced, at '" + str(token) + "'");
    if (!what.positive) {
      values.push_back(parse_finite(token, path, cur.line(), what.singular));
      continue;
    }
    const double v = parse_number(token, path, cur.line());
    if (!std::isfinite(v) || !(v > 0))
      throw InputError(path, cur.line(),
                       std::string("the ") + what.singular + " of vertex " + std::to_string(i + 1) + " is " +
                           str(token) + ": " + what.plural + " must be positive and finite");
    values.push_back(v);
  }
  return values;
}

}  // namespace

std::vector<double> parse_sol(const std::string& path, const std::string& text, int expected_vertices,
                              const SolValues& what) {
  if (is_blank(text)) throw InputError(path, 0, "empty file");
  TextCursor cur(text, '#');
  std::string_view keyword;
  while (cur.next_token(keyword)) {
    const long line = cur.line();
    if (!is_keyword(keyword)) throw InputError(path, line, "expected a keyword, got '" + str(keyword) + "'");
    if (iequals(keyword, "End")) break;
    if (iequals(keyword, "MeshVersionFormatted") || iequals(keyword, "Dimension")) {
      std::string_view v;
      if (!cur.next_token(v)) throw InputError(path, line, "file ends after '" + str(keyword) + "'");
      parse_integer(v, path, cur.line());
      continue;
    }
    if (!iequals(keyword, "SolAtVertices")) {
      skip_numbers(cur);
      continue;
    }
    const int n = read_count(cur, path, keyword, "value");
    return read_sol_values(cur, path, n, cur.line(), expected_vertices, what);
  }
  throw InputError(path, 0,
                   std::string("no SolAtVertices section") +
                       (what.positive ? std::string(" (the ") + what.plural + " of " + what.mesh + ")" : ""));
}

void write_sol(const std::string& path, std::span<const double> weights, int dimension) {
  for (size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]))
      throw Error("cannot write " + path + ": weight " + std::to_string(i) + " is not finite");
  write_file_atomically(path, format_sol(weights, dimension));
}

}  // namespace io_detail

std::vector<double> read_weights(const std::string& path, int expected_vertices) {
  return io_detail::parse_sol(path, io_detail::read_file_contents(path), expected_vertices);
}

// The .sol records Dimension 3 (the mesh's dimension is unknown here); write_mesh records the mesh's own.
void write_weights(const std::string& path, std::span<const double> weights) { io_detail::write_sol(path, weights, 3); }

}  // namespace hot
