// TetGen / Triangle .node + .ele pairs.
//
// X.node: "n dim [nattr [nbmarker]]", then n lines "id x y [z] [attr...] [marker]"; ids are consecutive
// and start at 0 or 1 (taken from the first vertex). The first attribute, when nattr >= 1, is the weight.
// X.ele: "m nodes_per [nattr]", then m lines "id v_1..v_nodes_per [attr...]" in the node numbering.
// In 2D an element has 3 (or 6, second order: the corners come first) nodes; in 3D 4 (or 10) nodes make
// tetrahedra and 3 nodes make a triangle surface. Reading X.node without an X.ele gives the vertices alone
// (a point set, dim == ambient_dim). '#' starts a comment. Every line holds exactly the values its header
// announces, and nothing but comments follows the last one.
// Writing writes both files, 1-based, with the weight as the single vertex attribute and no markers.
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

ReadResult read_tetgen(const std::string& path) {
  const std::string ext = lower_extension(path);
  const std::string node_path = ext == ".node" ? path : sibling_path(path, ".node");
  const std::string ele_path = ext == ".ele" ? path : sibling_path(path, ".ele");
  const std::string node_text = read_file_contents(node_path);
  if (ext == ".ele" || path_exists(ele_path)) {
    const std::string ele_text = read_file_contents(ele_path);
    return parse_tetgen(node_path, node_text, ele_path, &ele_text);
  }
  return parse_tetgen(node_path, node_text, ele_path, nullptr);
}

namespace {

// The vertices of a .node file.
struct NodeFile {
  std::vector<double> coords, weights;
  int n = 0, dim = 0, nattr = 0, base = 0;
};

// One vertex line of a .node: id, dim coordinates, the attributes (the first is the weight), the marker.
void read_node_line(const TextCursor& cur, const std::string& node_path, int i, long long nmarker, NodeFile& out) {
  const auto& t = cur.tokens();
  const long line = cur.line();
  const int dim = out.dim, nattr = out.nattr;
  const size_t per_line = 1 + size_t(dim) + size_t(nattr) + size_t(nmarker);
  if (t.size() != per_line)
    throw InputError(node_path, line,
                     "expected " + std::to_string(per_line) + " values (id, " + std::to_string(dim) + " coordinates, " +
                         std::to_string(nattr) + " attributes, " + std::to_string(nmarker) + " markers), got " +
                         std::to_string(t.size()));
  const long long id = parse_integer(t[0], node_path, line);
  if (i == 0) {
    if (id != 0 && id != 1)
      throw InputError(node_path, line, "the first vertex id must be 0 or 1, got " + std::to_string(id));
    out.base = int(id);
  } else if (id != static_cast<long long>(i) + out.base) {
    throw InputError(node_path, line,
                     "vertex id " + std::to_string(id) + " out of sequence (expected " +
                         std::to_string(static_cast<long long>(i) + out.base) + ")");
  }
  for (int c = 0; c < dim; ++c) out.coords.push_back(parse_finite(t[size_t(1 + c)], node_path, line, "coordinate"));
  for (int a = 0; a < nattr; ++a) {
    const std::string_view tok = t[size_t(1 + dim + a)];
    if (a == 0)
      out.weights.push_back(parse_finite(tok, node_path, line, "weight"));
    else
      parse_number(tok, node_path, line);
  }
  if (nmarker) parse_integer(t[size_t(1 + dim + nattr)], node_path, line);
}

NodeFile parse_node(const std::string& node_path, const std::string& node_text) {
  TextCursor cur(node_text, '#');
  if (!cur.next_line()) throw InputError(node_path, 0, "empty file");
  const auto& h = cur.tokens();
  if (h.size() > 4)
    throw InputError(node_path, cur.line(),
                     "expected 'count dimension attributes markers', got " + std::to_string(h.size()) + " values");
  if (h.size() < 2) throw InputError(node_path, cur.line(), "expected 'count dimension attributes markers'");
  NodeFile out;
  out.n = parse_count(h[0], node_path, cur.line(), "vertex");
  const long long dim = parse_integer(h[1], node_path, cur.line());
  if (dim != 2 && dim != 3)
    throw InputError(node_path, cur.line(), "unsupported dimension " + std::to_string(dim) + " (expected 2 or 3)");
  out.dim = int(dim);
  out.nattr = h.size() > 2 ? parse_count(h[2], node_path, cur.line(), "attribute") : 0;
  const long long nmarker = h.size() > 3 ? parse_integer(h[3], node_path, cur.line()) : 0;
  if (nmarker != 0 && nmarker != 1)
    throw InputError(node_path, cur.line(), "boundary marker count must be 0 or 1, got " + std::to_string(nmarker));
  check_declared_count(node_path, cur.line(), out.n, "vertices", 1, cur.bytes_left());
  out.coords.reserve(size_t(out.n) * size_t(dim));
  if (out.nattr >= 1) out.weights.reserve(size_t(out.n));
  for (int i = 0; i < out.n; ++i) {
    if (!cur.next_line())
      throw InputError(
          node_path, cur.line(),
          "file ends before the " + std::to_string(out.n) + " vertices announced (" + std::to_string(i) + " found)");
    read_node_line(cur, node_path, i, nmarker, out);
  }
  if (cur.next_line())
    throw InputError(
        node_path, cur.line(),
        "unexpected '" + std::string(cur.tokens()[0]) + "' after the " + std::to_string(out.n) + " vertices announced");
  return out;
}

// The corners of every element of an .ele (0-based), and their dimension (simplex_dim).
std::vector<int> parse_ele(const std::string& ele_path, const std::string& ele_text, const NodeFile& node,
                           int& simplex_dim) {
  TextCursor ec(ele_text, '#');
  if (!ec.next_line()) throw InputError(ele_path, 0, "empty file");
  const auto& eh = ec.tokens();
  if (eh.size() < 2 || eh.size() > 3)
    throw InputError(ele_path, ec.line(), "expected 'count nodes_per_element attributes'");
  const int m = parse_count(eh[0], ele_path, ec.line(), "element");
  const long long nodes = parse_integer(eh[1], ele_path, ec.line());
  const int eattr = eh.size() > 2 ? parse_count(eh[2], ele_path, ec.line(), "attribute") : 0;
  const int dim = node.dim;
  int corners = 0;
  if (dim == 2 && (nodes == 3 || nodes == 6)) corners = 3;
  if (dim == 3 && (nodes == 4 || nodes == 10)) corners = 4;
  if (dim == 3 && nodes == 3) corners = 3;
  if (corners == 0)
    throw InputError(ele_path, ec.line(),
                     "unsupported " + std::to_string(nodes) + " nodes per element in dimension " + std::to_string(dim) +
                         (dim == 2 ? " (expected 3 or 6)" : " (expected 4 or 10 for tetrahedra, 3 for triangles)"));
  simplex_dim = corners - 1;
  const size_t need = 1 + size_t(nodes) + size_t(eattr);
  check_declared_count(ele_path, ec.line(), m, "elements", 1, ec.bytes_left());
  std::vector<int> simplices;
  simplices.reserve(size_t(m) * size_t(corners));
  for (int e = 0; e < m; ++e) {
    if (!ec.next_line())
      throw InputError(
          ele_path, ec.line(),
          "file ends before the " + std::to_string(m) + " elements announced (" + std::to_string(e) + " found)");
    const auto& t = ec.tokens();
    const long line = ec.line();
    if (t.size() != need) {
      if (t.size() < 1 + size_t(nodes))
        throw InputError(ele_path, line,
                         "expected " + std::to_string(nodes) + " vertex indices, got " + std::to_string(t.size() - 1));
      throw InputError(ele_path, line,
                       "expected " + std::to_string(need) + " values (id, " + std::to_string(nodes) +
                           " vertex indices, " + std::to_string(eattr) + " attributes), got " +
                           std::to_string(t.size()));
    }
    parse_integer(t[0], ele_path, line);
    for (int a = 0; a < corners; ++a) {
      const long long index = parse_integer(t[size_t(1 + a)], ele_path, line);
      if (index < node.base || index - node.base >= node.n)
        throw InputError(ele_path, line, index_range_message(index, node.n, node.base));
      simplices.push_back(int(index - node.base));
    }
    for (size_t a = size_t(1 + corners); a < need; ++a) parse_number(t[a], ele_path, line);
  }
  if (ec.next_line())
    throw InputError(
        ele_path, ec.line(),
        "unexpected '" + std::string(ec.tokens()[0]) + "' after the " + std::to_string(m) + " elements announced");
  return simplices;
}

}  // namespace

ReadResult parse_tetgen(const std::string& node_path, const std::string& node_text, const std::string& ele_path,
                        const std::string* ele_text) {
  NodeFile node = parse_node(node_path, node_text);
  std::vector<int> simplices;
  int simplex_dim = 0;
  if (ele_text) {
    std::uint64_t recorded = 0;  // an .ele written by hot names its .node (io.hpp)
    if (find_checksum_comment(*ele_text, recorded) && recorded != content_checksum(node_text))
      throw InputError(ele_path, 0, pair_mismatch_message(node_path, ele_path, recorded));
    simplices = parse_ele(ele_path, *ele_text, node, simplex_dim);
  }
  ReadResult result;
  result.mesh = assemble(std::move(node.coords), node.dim, std::move(simplices), simplex_dim);
  require_vertices(node_path, result.mesh);
  if (node.nattr >= 1) {
    result.mesh.weights = std::move(node.weights);
    result.has_weights = true;
  }
  return result;
}

std::string format_node(const Mesh& mesh) {
  const std::vector<double> w = weights_or_zeros(mesh);
  const int n = mesh.num_vertices(), d = mesh.ambient_dim;
  std::string out;
  out.reserve(size_t(n) * size_t(d + 2) * 24 + 64);
  out += "# vertices: id, coordinates, weight\n";
  append_int(out, n);
  out += ' ';
  append_int(out, d);
  out += " 1 0\n";
  for (int i = 0; i < n; ++i) {
    append_int(out, static_cast<long long>(i) + 1);
    for (int c = 0; c < d; ++c) {
      out += ' ';
      append_double(out, mesh.point(i)[c]);
    }
    out += ' ';
    append_double(out, w[size_t(i)]);
    out += '\n';
  }
  return out;
}

std::string format_ele(const Mesh& mesh) {
  const int m = mesh.num_simplices(), s = mesh.simplex_size();
  std::string out;
  out.reserve(size_t(m) * size_t(s + 1) * 10 + 64);
  out += mesh.dim == 3 ? "# tetrahedra" : "# triangles";
  out += ": id, vertex ids\n";
  append_int(out, m);
  out += ' ';
  append_int(out, s);
  out += " 0\n";
  for (int t = 0; t < m; ++t) {
    append_int(out, static_cast<long long>(t) + 1);
    for (int a = 0; a < s; ++a) {
      out += ' ';
      append_int(out, static_cast<long long>(mesh.simplex(t)[a]) + 1);
    }
    out += '\n';
  }
  return out;
}

}  // namespace io_detail
}  // namespace hot
