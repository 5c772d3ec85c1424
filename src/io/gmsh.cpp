// Gmsh .msh, versions 4.1 and 2.2 (2.0 and 2.1 read as 2.2), ASCII and binary (little-endian, size_t of 8
// bytes), read and written.
//
// Read: the nodes, renumbered 0..n-1 in the order of the file (node tags may be any positive integers, with
// gaps); the elements: the top dimension D is the highest dimension of an element; elements of dimension D
// must be 3-node triangles (type 2) or 4-node tetrahedra (type 4), and become the mesh's simplices; elements
// of dimension D-1 must be 2-node lines (type 1, next to triangles) or triangles (next to tetrahedra), and
// become Mesh::boundary_faces; lower-dimensional elements (points, the lines of a tet mesh) are skipped. The
// reference of an element is its physical tag: in 4.1, the first physical tag of its entity in $Entities
// (0 when the entity has none); in 2.x, the element's first tag. A $NodeData named "weight" (one component)
// gives the weights (nodes it does not list get 0), one named "ref" the vertex refs. Every other section is
// skipped. Errors name the file and the line (in a binary file: the line the faulty bytes are on).
//
// Write: nodes tagged 1..n in one block of the top-dimensional entity 1; the boundary faces, then the
// simplices, tagged consecutively from 1, in the mesh's order; one entity per distinct ref and elementary entity
// read (Mesh::simplex_entities, boundary_face_entities: a physical group of several CAD faces stays several
// entities) and dimension, in order of first use, whose physical tag is the ref (no physical tag for ref 0); $NodeData
// "weight" always, "ref" when some vertex ref is not 0; $PhysicalNames for the names of the refs written
// (Mesh::ref_names), read back too. ASCII doubles are written in the shortest form that reads back as the same value
// (std::to_chars), so a write -> read -> write cycle gives the same bytes in every variant.
#include <algorithm>
#include <bit>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {

// ---- element types ---------------------------------------------------------------------------------------

struct ElementType {
  int nodes;
  int dim;
  const char* name;
};

// Gmsh's element types 1..31, 92, 93 (the node count and dimension of each), for skipping what is not read.
bool element_type(long long type, ElementType& out) {
  static const ElementType table[] = {{0, 0, ""},
                                      {2, 1, "line"},
                                      {3, 2, "triangle"},
                                      {4, 2, "quadrangle"},
                                      {4, 3, "tetrahedron"},
                                      {8, 3, "hexahedron"},
                                      {6, 3, "prism"},
                                      {5, 3, "pyramid"},
                                      {3, 1, "3-node line"},
                                      {6, 2, "6-node triangle"},
                                      {9, 2, "9-node quadrangle"},
                                      {10, 3, "10-node tetrahedron"},
                                      {27, 3, "27-node hexahedron"},
                                      {18, 3, "18-node prism"},
                                      {14, 3, "14-node pyramid"},
                                      {1, 0, "point"},
                                      {8, 2, "8-node quadrangle"},
                                      {20, 3, "20-node hexahedron"},
                                      {15, 3, "15-node prism"},
                                      {13, 3, "13-node pyramid"},
                                      {9, 2, "9-node triangle"},
                                      {10, 2, "10-node triangle"},
                                      {12, 2, "12-node triangle"},
                                      {15, 2, "15-node triangle"},
                                      {15, 2, "15-node triangle"},
                                      {21, 2, "21-node triangle"},
                                      {4, 1, "4-node line"},
                                      {5, 1, "5-node line"},
                                      {6, 1, "6-node line"},
                                      {20, 3, "20-node tetrahedron"},
                                      {35, 3, "35-node tetrahedron"},
                                      {56, 3, "56-node tetrahedron"}};
  if (type >= 1 && type <= 31) {
    out = table[type];
    return true;
  }
  if (type == 92) return out = {64, 3, "64-node hexahedron"}, true;
  if (type == 93) return out = {125, 3, "125-node hexahedron"}, true;
  return false;
}

// ---- reading ---------------------------------------------------------------------------------------------

class MshCursor {
 public:
  MshCursor(const std::string& path, std::string_view bytes) : path_(path), bytes_(bytes) {}

  size_t left() const { return pos_ < bytes_.size() ? bytes_.size() - pos_ : 0; }
  // The line of byte `pos` (counted from the last position asked for: amortised linear over a file read).
  long line_at(size_t pos) const {
    // at the end of the file: the line of its last character that is not a line end
    if (pos >= bytes_.size()) {
      pos = bytes_.empty() ? 0 : bytes_.size() - 1;
      while (pos > 0 && (bytes_[pos] == '\n' || bytes_[pos] == '\r')) --pos;
    }
    if (pos < counted_pos_) counted_pos_ = 0, counted_line_ = 1;
    counted_line_ += long(std::count(bytes_.begin() + long(counted_pos_), bytes_.begin() + long(pos), '\n'));
    counted_pos_ = pos;
    return counted_line_;
  }
  long line() const { return line_at(mark_); }
  size_t mark() const { return mark_; }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, line_at(mark_), what); }
  void set_section(std::string name) { section_ = std::move(name); }

  void skip_space() {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
  }
  bool at_end() {
    skip_space();
    return pos_ >= bytes_.size();
  }
  std::string_view token(const char* what) {
    skip_space();
    mark_ = pos_;
    if (pos_ >= bytes_.size()) fail("file ends in " + section_ + " (expected " + what + ")");
    const size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    return bytes_.substr(start, pos_ - start);
  }
  long long integer(const char* what) {
    const std::string_view t = token(what);
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc() && ptr == t.data() + t.size()) return v;  // the common case, without the line number
    if (t[0] == '$') fail(section_ + " ends early: expected " + what + ", got '" + std::string(t.substr(0, 40)) + "'");
    return parse_integer(t, path_, line());
  }
  // A non-negative count, checked against the bytes left (each record takes at least min_bytes).
  long long count(const char* what, size_t min_bytes) {
    const long long c = integer(what);
    return checked_count(c, what, min_bytes);
  }
  long long checked_count(long long c, const char* what, size_t min_bytes) {
    if (c < 0) fail("negative " + std::string(what) + " count " + std::to_string(c));
    check_declared_count(path_, line(), c, what, min_bytes, left());
    return c;
  }
  double real(const char* what) {
    const std::string_view t = token(what);
    double v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc() && ptr == t.data() + t.size() && std::isfinite(v)) return v;
    if (t[0] == '$') fail(section_ + " ends early: expected " + what + ", got '" + std::string(t.substr(0, 40)) + "'");
    return parse_finite(t, path_, line(), what);
  }
  // The rest of the current line (after a section name or a count in a binary file): binary data follows.
  void end_of_line() {
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') {
      if (bytes_[pos_] != ' ' && bytes_[pos_] != '\t' && bytes_[pos_] != '\r') {
        mark_ = pos_;
        fail("unexpected '" + std::string(1, bytes_[pos_]) + "' (expected the end of the line before binary data)");
      }
      ++pos_;
    }
    if (pos_ < bytes_.size()) ++pos_;
  }
  // A quoted string (a $NodeData name): "weight"
  std::string quoted(const char* what) {
    skip_space();
    mark_ = pos_;
    if (pos_ >= bytes_.size()) fail("file ends in " + section_ + " (expected " + what + ")");
    if (bytes_[pos_] != '"') return std::string(token(what));
    const size_t end = bytes_.find('"', pos_ + 1);
    const size_t eol = bytes_.find('\n', pos_);
    if (end == std::string_view::npos || end > eol) fail(std::string("unterminated quoted ") + what);
    const std::string s(bytes_.substr(pos_ + 1, end - pos_ - 1));
    pos_ = end + 1;
    return s;
  }
  // "$EndName"
  void expect_end(const std::string& name) {
    const std::string_view t = token(("$End" + name).c_str());
    if (t != "$End" + name)
      fail("expected $End" + name + ", got '" + std::string(t.substr(0, 40)) + "' (more entries than announced?)");
  }
  // Skips to after "$EndName" (a section that is not read).
  void skip_section(const std::string& name) {
    const std::string end = "$End" + name;
    for (size_t at = bytes_.find(end, pos_); at != std::string_view::npos; at = bytes_.find(end, at + 1)) {
      const size_t after = at + end.size();
      if ((at == 0 || bytes_[at - 1] == '\n' || bytes_[at - 1] == '\r') &&
          (after == bytes_.size() || is_space(bytes_[after]))) {
        pos_ = after;
        return;
      }
    }
    fail("no $End" + name + " after $" + name);
  }

  template <typename T>
  T binary(const char* what) {
    mark_ = pos_;
    if (left() < sizeof(T)) fail("file ends in " + section_ + " (expected " + what + ", binary)");
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) v = byteswap_value(v);
    pos_ += sizeof(T);
    return v;
  }
  double binary_real(const char* what) {
    const double v = binary<double>(what);
    if (std::isnan(v)) fail(std::string("NaN ") + what);
    if (std::isinf(v)) fail(std::string("infinite ") + what);
    return v;
  }

 private:
  template <typename T>
  static T byteswap_value(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
  const std::string& path_;
  std::string_view bytes_;
  size_t pos_ = 0, mark_ = 0;
  mutable size_t counted_pos_ = 0;
  mutable long counted_line_ = 1;
  std::string section_ = "the file";
};

// Elements of one dimension as read: node tags (not yet indices), refs, and the line of each element.
struct ElementsOfDim {
  int type = 0;  // the (only) element type kept for this dimension
  std::vector<long long> tags;
  std::vector<int> refs;
  std::vector<int> entities;      // the elementary entity of each element (0: none given)
  std::vector<size_t> positions;  // byte offset of each element (its line is computed on an error)
};

struct MshReader {
  const std::string& path;
  MshCursor cur;
  bool v4 = true, binary = false;
  std::vector<double> coords;                              // 3 per node
  std::vector<long long> node_tags;                        // per node, in the file's order
  std::map<std::pair<int, long long>, int> entity_ref;     // (dim, entity tag) -> first physical tag
  std::vector<std::pair<int, long long>> volume_surfaces;  // (volume's physical tag, bounding surface entity)
  std::map<std::pair<int, int>, std::string> names;        // $PhysicalNames
  ElementsOfDim by_dim[4];
  int unsupported_type[4] = {0, 0, 0, 0};  // per dim: the first element type that is not read
  size_t unsupported_pos[4] = {0, 0, 0, 0};
  bool have_nodes = false;
  std::vector<std::pair<long long, double>> weight_data, ref_data;
  bool have_weights = false, have_refs = false;

  MshReader(const std::string& p, std::string_view bytes) : path(p), cur(p, bytes) {}

  long long tag(const char* what) { return binary ? (long long)cur.binary<std::int32_t>(what) : cur.integer(what); }
  long long size_value(const char* what) {
    if (!binary) return cur.integer(what);
    const std::uint64_t v = cur.binary<std::uint64_t>(what);
    if (v > std::uint64_t(LLONG_MAX)) cur.fail(std::string(what) + " " + std::to_string(v) + " out of range");
    return (long long)v;
  }
  long long size_count(const char* what, size_t min_bytes) {
    return cur.checked_count(size_value(what), what, min_bytes);
  }

  void read_format() {
    cur.set_section("$MeshFormat");
    const std::string_view version = cur.token("the version");
    if (version == "4.1")
      v4 = true;
    else if (version == "2.2" || version == "2.1" || version == "2" || version == "2.0")
      v4 = false;
    else if (version.substr(0, 1) == "4")
      cur.fail("MSH version " + std::string(version) +
               " is not supported (4.1 and 2.2 are; re-save with gmsh -format msh41)");
    else
      cur.fail("MSH version '" + std::string(version.substr(0, 20)) + "' is not supported (4.1 and 2.2 are)");
    const long long file_type = cur.integer("the file type (0 ASCII, 1 binary)");
    if (file_type != 0 && file_type != 1)
      cur.fail("file type " + std::to_string(file_type) + " (expected 0 ASCII or 1 binary)");
    binary = file_type == 1;
    const long long data_size = cur.integer("the data size");
    if (data_size != 8) cur.fail("data size " + std::to_string(data_size) + " (only 8, a 64-bit size_t, is supported)");
    if (binary) {
      cur.end_of_line();
      const std::int32_t one = cur.binary<std::int32_t>("the byte-order marker 1");
      if (one == 0x01000000) cur.fail("big-endian binary .msh files are not supported");
      if (one != 1) cur.fail("byte-order marker " + std::to_string(one) + " (expected the integer 1)");
    }
    cur.expect_end("MeshFormat");
  }

  void read_entities() {
    cur.set_section("$Entities");
    if (binary) cur.end_of_line();
    long long counts[4];
    for (int d = 0; d < 4; ++d) counts[d] = size_count("entity", binary ? 20 : 4);
    for (int d = 0; d < 4; ++d)
      for (long long e = 0; e < counts[d]; ++e) {
        const long long tag = this->tag("an entity tag");
        for (int c = 0; c < (d == 0 ? 3 : 6); ++c)
          binary ? cur.binary_real("a bounding box coordinate") : cur.real("a bounding box coordinate");
        const long long physicals = size_count("physical tag", binary ? 4 : 1);
        int first = 0;
        for (long long p = 0; p < physicals; ++p) {
          const long long ph = this->tag("a physical tag");
          if (ph < INT_MIN || ph > INT_MAX) cur.fail("physical tag " + std::to_string(ph) + " out of range");
          if (p == 0) first = int(ph);
        }
        entity_ref.emplace(std::make_pair(d, tag), first);
        if (d > 0) {
          const long long bounding = size_count("bounding entity", binary ? 4 : 1);
          for (long long b = 0; b < bounding; ++b) {
            const long long bound = this->tag("a bounding entity tag");
            if (d == 3 && first != 0) volume_surfaces.emplace_back(first, bound < 0 ? -bound : bound);
          }
        }
      }
    cur.expect_end("Entities");
  }

  // "$PhysicalNames": count, then per name its dimension, physical tag and quoted name (ASCII in every file).
  void read_physical_names() {
    cur.set_section("$PhysicalNames");
    const long long n = cur.count("physical name", 6);
    for (long long k = 0; k < n; ++k) {
      const long long dim = cur.integer("a physical name's dimension");
      const long long tag = cur.integer("a physical tag");
      if (dim < 0 || dim > 3) cur.fail("physical name of dimension " + std::to_string(dim) + " (expected 0 .. 3)");
      if (tag < INT_MIN || tag > INT_MAX) cur.fail("physical tag " + std::to_string(tag) + " out of range");
      names[{int(dim), int(tag)}] = cur.quoted("a physical name");
    }
    cur.expect_end("PhysicalNames");
  }

  // The physical volumes each physical surface bounds (from the volumes' bounding surface entities).
  std::map<int, std::vector<int>> face_volumes() const {
    std::map<int, std::vector<int>> out;
    for (const auto& [volume, surface] : volume_surfaces) {
      const auto it = entity_ref.find({2, surface});
      if (it == entity_ref.end() || it->second == 0) continue;
      std::vector<int>& v = out[it->second];
      if (std::find(v.begin(), v.end(), volume) == v.end()) v.push_back(volume);
    }
    return out;
  }

  void read_nodes() {
    if (have_nodes) cur.fail("second $Nodes section");
    have_nodes = true;
    cur.set_section("$Nodes");
    if (!v4) {
      const long long n = cur.count("node", binary ? 28 : 8);
      if (n > INT_MAX) cur.fail("too many nodes (" + std::to_string(n) + ")");
      if (binary) cur.end_of_line();
      node_tags.reserve(size_t(n));
      coords.reserve(size_t(n) * 3);
      for (long long i = 0; i < n; ++i) {
        node_tags.push_back(tag("a node tag"));
        for (int c = 0; c < 3; ++c) coords.push_back(binary ? cur.binary_real("coordinate") : cur.real("coordinate"));
      }
      cur.expect_end("Nodes");
      return;
    }
    if (binary) cur.end_of_line();
    const long long blocks = size_count("node block", binary ? 20 : 4);
    const long long n = size_count("node", binary ? 32 : 8);
    if (n > INT_MAX) cur.fail("too many nodes (" + std::to_string(n) + ")");
    size_value("the minimum node tag");
    size_value("the maximum node tag");
    node_tags.reserve(size_t(n));
    coords.reserve(size_t(n) * 3);
    for (long long b = 0; b < blocks; ++b) {
      const long long entity_dim = tag("the entity dimension");
      if (entity_dim < 0 || entity_dim > 3)
        cur.fail("entity dimension " + std::to_string(entity_dim) + " (expected 0..3)");
      tag("the entity tag");
      const long long parametric = tag("the parametric flag");
      if (parametric != 0 && parametric != 1)
        cur.fail("parametric flag " + std::to_string(parametric) + " (expected 0 or 1)");
      const long long count = size_count("node", binary ? 32 : 8);
      if ((long long)node_tags.size() + count > n)
        cur.fail("node blocks hold more than the " + std::to_string(n) + " nodes announced");
      for (long long i = 0; i < count; ++i)
        node_tags.push_back(binary ? size_value("a node tag") : cur.integer("a node tag"));
      const int per = 3 + (parametric ? int(entity_dim) : 0);
      for (long long i = 0; i < count; ++i)
        for (int c = 0; c < per; ++c) {
          const double x = binary ? cur.binary_real("coordinate") : cur.real("coordinate");
          if (c < 3) coords.push_back(x);
        }
    }
    if ((long long)node_tags.size() != n)
      cur.fail("node blocks hold " + std::to_string(node_tags.size()) + " nodes, " + std::to_string(n) + " announced");
    cur.expect_end("Nodes");
  }

  void add_element(long long type, const ElementType& et, long long first_tag_or_ref, bool from_entity,
                   long long entity, size_t pos, const long long* nodes) {
    const int dim = et.dim;
    ElementsOfDim& e = by_dim[dim];
    const bool simplex =
        (dim == 0 && type == 15) || (dim == 1 && type == 1) || (dim == 2 && type == 2) || (dim == 3 && type == 4);
    if (!simplex) {
      if (unsupported_type[dim] == 0) unsupported_type[dim] = int(type), unsupported_pos[dim] = pos;
      return;
    }
    e.type = int(type);
    e.tags.insert(e.tags.end(), nodes, nodes + et.nodes);
    int ref = 0;
    if (from_entity) {
      const auto it = entity_ref.find({dim, entity});
      ref = it == entity_ref.end() ? 0 : it->second;
    } else {
      if (first_tag_or_ref < INT_MIN || first_tag_or_ref > INT_MAX)
        cur.fail("physical tag " + std::to_string(first_tag_or_ref) + " out of range");
      ref = int(first_tag_or_ref);
    }
    if (entity < INT_MIN || entity > INT_MAX) cur.fail("entity tag " + std::to_string(entity) + " out of range");
    e.refs.push_back(ref);
    e.entities.push_back(int(entity));
    e.positions.push_back(pos);
  }

  void read_elements() {
    cur.set_section("$Elements");
    if (!v4) return read_elements_v2();
    long long nodes[125];
    if (binary) cur.end_of_line();
    const long long blocks = size_count("element block", binary ? 20 : 4);
    const long long m = size_count("element", binary ? 16 : 4);
    size_value("the minimum element tag");
    size_value("the maximum element tag");
    long long done = 0;
    for (long long b = 0; b < blocks; ++b) {
      const long long entity_dim = tag("the entity dimension");
      if (entity_dim < 0 || entity_dim > 3)
        cur.fail("entity dimension " + std::to_string(entity_dim) + " (expected 0..3)");
      const long long entity = tag("the entity tag");
      const long long type = tag("the element type");
      ElementType et;
      if (!element_type(type, et)) cur.fail("unknown element type " + std::to_string(type));
      if (et.dim != entity_dim)
        cur.fail("element type " + std::to_string(type) + " (" + et.name + ") in a block of dimension " +
                 std::to_string(entity_dim));
      const long long count = size_count("element", binary ? size_t(8 * (1 + et.nodes)) : size_t(2 * (1 + et.nodes)));
      if (done + count > m) cur.fail("element blocks hold more than the " + std::to_string(m) + " elements announced");
      for (long long i = 0; i < count; ++i) {
        size_value("an element tag");
        const size_t pos = cur.mark();
        for (int a = 0; a < et.nodes; ++a) nodes[a] = size_value("a node tag");
        add_element(type, et, 0, true, entity, pos, nodes);
      }
      done += count;
    }
    if (done != m)
      cur.fail("element blocks hold " + std::to_string(done) + " elements, " + std::to_string(m) + " announced");
    cur.expect_end("Elements");
  }

  // MSH 2: the elements one by one (ASCII) or in blocks of one type (binary), the first tag physical.
  void read_elements_v2() {
    long long nodes[125];
    const long long m = cur.count("element", binary ? 12 : 8);
    if (binary) {
      cur.end_of_line();
      long long done = 0;
      while (done < m) {
        const long long type = cur.binary<std::int32_t>("an element type");
        ElementType et;
        if (!element_type(type, et)) cur.fail("unknown element type " + std::to_string(type));
        const long long count = cur.checked_count(cur.binary<std::int32_t>("an element count"), "element", 4);
        const long long ntags = cur.binary<std::int32_t>("a tag count");
        if (ntags < 0 || ntags > 1000) cur.fail("tag count " + std::to_string(ntags) + " (expected 0..1000)");
        if (done + count > m)
          cur.fail("element blocks hold more than the " + std::to_string(m) + " elements announced");
        cur.checked_count(count, "element", size_t(4 * (1 + ntags + et.nodes)));
        for (long long i = 0; i < count; ++i) {
          cur.binary<std::int32_t>("an element tag");
          const size_t pos = cur.mark();
          long long physical = 0, elementary = 0;
          for (long long t = 0; t < ntags; ++t) {
            const long long v = cur.binary<std::int32_t>("an element tag");
            if (t == 0) physical = v;
            if (t == 1) elementary = v;
          }
          for (int a = 0; a < et.nodes; ++a) nodes[a] = cur.binary<std::int32_t>("a node tag");
          add_element(type, et, physical, false, elementary, pos, nodes);
        }
        done += count;
      }
    } else {
      for (long long i = 0; i < m; ++i) {
        cur.integer("an element tag");
        const size_t pos = cur.mark();
        const long long type = cur.integer("an element type");
        ElementType et;
        if (!element_type(type, et)) cur.fail("unknown element type " + std::to_string(type));
        const long long ntags = cur.integer("the tag count");
        if (ntags < 0 || ntags > 1000) cur.fail("tag count " + std::to_string(ntags) + " (expected 0..1000)");
        long long physical = 0, elementary = 0;
        for (long long t = 0; t < ntags; ++t) {
          const long long v = cur.integer("an element tag");
          if (t == 0) physical = v;
          if (t == 1) elementary = v;
        }
        for (int a = 0; a < et.nodes; ++a) nodes[a] = cur.integer("a node tag");
        add_element(type, et, physical, false, elementary, pos, nodes);
      }
    }
    cur.expect_end("Elements");
  }

  void read_node_data() {
    cur.set_section("$NodeData");
    const long long strings = cur.count("string tag", 1);
    std::string name;
    for (long long i = 0; i < strings; ++i) {
      std::string s = cur.quoted("a string tag");
      if (i == 0) name = std::move(s);
    }
    const long long reals = cur.count("real tag", 1);
    for (long long i = 0; i < reals; ++i) cur.real("a real tag");
    const long long ints = cur.count("integer tag", 1);
    long long values[4] = {0, 1, 0, 0};
    for (long long i = 0; i < ints; ++i) {
      const long long v = cur.integer("an integer tag");
      if (i < 4) values[i] = v;
    }
    const long long components = values[1], count = values[2];
    const bool wanted = (name == "weight" && !have_weights) || (name == "ref" && !have_refs);
    if (!wanted || components != 1) {
      cur.skip_section("NodeData");
      return;
    }
    cur.checked_count(count, "node value", binary ? 12 : 4);
    auto& out = name == "weight" ? weight_data : ref_data;
    (name == "weight" ? have_weights : have_refs) = true;
    out.reserve(size_t(count));
    if (binary) cur.end_of_line();
    for (long long i = 0; i < count; ++i) {
      const long long node = binary ? (long long)cur.binary<std::int32_t>("a node tag") : cur.integer("a node tag");
      const double v = binary ? cur.binary_real(name.c_str()) : cur.real(name.c_str());
      out.emplace_back(node, v);
    }
    cur.expect_end("NodeData");
  }

  ReadResult read() {
    bool have_format = false;
    while (!cur.at_end()) {
      cur.set_section("the file");
      const std::string_view t = cur.token("a section");
      if (t.empty() || t[0] != '$') cur.fail("expected a section ($Name), got '" + std::string(t.substr(0, 40)) + "'");
      const std::string name(t.substr(1));
      if (!have_format && name != "MeshFormat") cur.fail("expected $MeshFormat first (not a Gmsh .msh file?)");
      if (name == "MeshFormat") {
        if (have_format) cur.fail("second $MeshFormat section");
        have_format = true;
        read_format();
      } else if (name == "Entities" && v4) {
        read_entities();
      } else if (name == "PhysicalNames") {
        read_physical_names();
      } else if (name == "Nodes") {
        read_nodes();
      } else if (name == "Elements") {
        if (!have_nodes) cur.fail("$Elements before $Nodes");
        read_elements();
      } else if (name == "NodeData") {
        read_node_data();
      } else if (name.rfind("End", 0) == 0) {
        cur.fail("unexpected $" + name + " (no section is open)");
      } else {
        cur.skip_section(name);
      }
    }
    if (!have_format) throw InputError(path, 0, "no $MeshFormat section (not a Gmsh .msh file?)");
    if (!have_nodes) throw InputError(path, 0, "no $Nodes section");
    return assemble_mesh();
  }

  // Node tag -> index: a dense table when the tags are compact, a hash map otherwise.
  struct NodeIndex {
    bool dense = true;
    long long max_tag = 0;
    std::vector<int> table;
    std::unordered_map<long long, int> map;
    int operator()(long long t) const {
      if (dense) return t >= 0 && t <= max_tag ? table[size_t(t)] : -1;
      const auto it = map.find(t);
      return it == map.end() ? -1 : it->second;
    }
  };

  NodeIndex node_index() const {
    const int n = int(node_tags.size());
    NodeIndex index;
    for (long long t : node_tags) {
      if (t < 1) throw InputError(path, 0, "node tag " + std::to_string(t) + " (node tags are positive)");
      index.max_tag = std::max(index.max_tag, t);
    }
    index.dense = index.max_tag <= 4LL * n + 1024;
    auto duplicate = [&](long long t) {
      throw InputError(path, 0, "node tag " + std::to_string(t) + " defined twice");
    };
    if (index.dense) {
      index.table.assign(size_t(index.max_tag + 1), -1);
      for (int i = 0; i < n; ++i) {
        int& slot = index.table[size_t(node_tags[size_t(i)])];
        if (slot != -1) duplicate(node_tags[size_t(i)]);
        slot = i;
      }
    } else {
      index.map.reserve(size_t(n));
      for (int i = 0; i < n; ++i)
        if (!index.map.emplace(node_tags[size_t(i)], i).second) duplicate(node_tags[size_t(i)]);
    }
    return index;
  }

  // The top dimension of the elements; unsupported element types of it (or of its faces) are refused.
  int top_dimension() const {
    int top = 0;
    for (int d = 1; d <= 3; ++d)
      if (!by_dim[d].refs.empty() || unsupported_type[d]) top = d;
    ElementType et;
    if (unsupported_type[top] && element_type(unsupported_type[top], et))
      throw InputError(
          path, cur.line_at(unsupported_pos[top]),
          "element type " + std::to_string(unsupported_type[top]) + " (" + et.name +
              ") is not supported: only 3-node triangles and 4-node tetrahedra (and their faces) are read");
    if (top >= 2 && unsupported_type[top - 1] && element_type(unsupported_type[top - 1], et))
      throw InputError(path, cur.line_at(unsupported_pos[top - 1]),
                       "element type " + std::to_string(unsupported_type[top - 1]) + " (" + et.name +
                           ") is not supported as a face of " + (top == 3 ? "tetrahedra" : "triangles"));
    if (top == 1)
      throw InputError(path, cur.line_at(by_dim[1].positions.empty() ? 0 : by_dim[1].positions[0]),
                       "only lines: no triangles or tetrahedra");
    return top;
  }

  std::vector<int> indices(const ElementsOfDim& e, int per, const NodeIndex& index_of) const {
    std::vector<int> out(e.tags.size());
    for (size_t i = 0; i < e.tags.size(); ++i) {
      const int v = index_of(e.tags[i]);
      if (v < 0)
        throw InputError(path, cur.line_at(e.positions[i / size_t(per)]),
                         "node tag " + std::to_string(e.tags[i]) + " is not defined in $Nodes");
      out[i] = v;
    }
    return out;
  }

  // The $NodeData "weight" and "ref" values, at their nodes.
  void node_data_values(Mesh& mesh, const NodeIndex& index_of, ReadResult& result) const {
    const int n = int(node_tags.size());
    auto scatter = [&](const std::vector<std::pair<long long, double>>& data, const char* what, auto&& store) {
      for (const auto& [node, value] : data) {
        const int v = index_of(node);
        if (v < 0)
          throw InputError(
              path, 0,
              std::string("$NodeData \"") + what + "\" names node tag " + std::to_string(node) + ", not in $Nodes");
        store(v, value);
      }
    };
    if (have_weights) {
      mesh.weights.assign(size_t(n), 0.0);
      scatter(weight_data, "weight", [&](int v, double w) { mesh.weights[size_t(v)] = w; });
      result.has_weights = true;
    }
    if (have_refs) {
      mesh.vertex_refs.assign(size_t(n), 0);
      scatter(ref_data, "ref", [&](int v, double r) {
        if (r != std::floor(r) || r < INT_MIN || r > INT_MAX)
          throw InputError(path, 0, "$NodeData \"ref\": value " + std::to_string(r) + " is not an int");
        mesh.vertex_refs[size_t(v)] = int(r);
      });
    }
  }

  ReadResult assemble_mesh() {
    const NodeIndex index_of = node_index();
    const int top = top_dimension();
    ReadResult result;
    std::vector<int> simplices, faces;
    if (top >= 2) {
      simplices = indices(by_dim[top], top + 1, index_of);
      faces = indices(by_dim[top - 1], top, index_of);
    }
    result.mesh = assemble(std::move(coords), 3, std::move(simplices), top >= 2 ? top : 0);
    Mesh& mesh = result.mesh;
    if (top >= 2) {
      mesh.simplex_refs = std::move(by_dim[top].refs);
      mesh.simplex_entities = std::move(by_dim[top].entities);
      if (mesh.dim == top) {
        mesh.boundary_faces = std::move(faces);
        mesh.boundary_face_refs = std::move(by_dim[top - 1].refs);
        mesh.boundary_face_entities = std::move(by_dim[top - 1].entities);
      }
    }
    node_data_values(mesh, index_of, result);
    mesh.ref_names = names;
    mesh.face_volumes = face_volumes();
    return result;
  }
};

// ---- writing ---------------------------------------------------------------------------------------------

class MshOut {
 public:
  explicit MshOut(bool binary) : binary_(binary) {}
  std::string text;
  // An ASCII field (followed by a space, or a line end when `last`), or its binary value.
  void tag(long long v, bool last = false) {  // int
    if (binary_) return put(std::int32_t(v));
    append_int(text, v);
    text += last ? '\n' : ' ';
  }
  void size(long long v, bool last = false) {  // size_t
    if (binary_) return put(std::uint64_t(v));
    append_int(text, v);
    text += last ? '\n' : ' ';
  }
  void real(double v, bool last = false) {
    if (binary_) return put(v);
    append_double(text, v);
    text += last ? '\n' : ' ';
  }
  void line(const char* s) {
    text += s;
    text += '\n';
  }
  template <typename T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    text.append(b, sizeof(T));
  }
  bool binary() const { return binary_; }
  // binary blocks end with a line end before $EndX
  void end_binary() {
    if (binary_) text += '\n';
  }

 private:
  bool binary_;
};

// The entities written: one per distinct (elementary entity read, ref) in order of first use, tagged from 1;
// entity_of[element] = its tag, refs[tag - 1] = the ref (physical tag) of that entity.
struct Entities {
  std::vector<int> entity_of;  // per element
  std::vector<int> refs;       // per entity
};
Entities group_by_entity_and_ref(const std::vector<int>& refs, const std::vector<int>& entities, int count) {
  Entities e;
  e.entity_of.resize(size_t(count));
  std::map<std::pair<int, int>, int> index;
  for (int i = 0; i < count; ++i) {
    const int r = refs.empty() ? 0 : refs[size_t(i)];
    const int entity = entities.empty() ? 0 : entities[size_t(i)];
    auto [it, inserted] = index.emplace(std::make_pair(entity, r), int(e.refs.size()) + 1);
    if (inserted) e.refs.push_back(r);
    e.entity_of[size_t(i)] = it->second;
  }
  return e;
}

void node_data(MshOut& out, const char* name, int n, const std::vector<double>& values) {
  out.line("$NodeData");
  out.line("1");
  out.text += '"';
  out.text += name;
  out.text += "\"\n";
  out.line("1");
  out.line("0");
  out.line("3");
  out.line("0");
  out.line("1");
  append_int(out.text, n);
  out.text += '\n';
  for (int i = 0; i < n; ++i) {
    if (out.binary()) {
      out.put(std::int32_t(i + 1));
      out.put(values[size_t(i)]);
    } else {
      append_int(out.text, i + 1);
      out.text += ' ';
      append_double(out.text, values[size_t(i)]);
      out.text += '\n';
    }
  }
  out.end_binary();
  out.line("$EndNodeData");
}

}  // namespace

ReadResult read_msh(const std::string& path, const std::string& bytes) { return MshReader(path, bytes).read(); }

namespace {

// What the sections of a .msh are written from: the mesh, its elements grouped into entities by ref.
struct MshContent {
  const Mesh& mesh;
  int n, m, k, d, s;
  int top_type, face_type;
  Entities top, face;
  std::vector<int> top_refs;  // entity 1 of the top dimension holds the nodes: at least one
  void point3(int i, double* p) const {
    for (int c = 0; c < 3; ++c) p[c] = c < mesh.ambient_dim ? mesh.point(i)[c] : 0.0;
  }
};

// Bounding boxes of the entities (of their elements' nodes; of every node for an entity without any).
std::vector<double> entity_boxes(const MshContent& w, const Entities& e, size_t count_entities, const int* indices,
                                 int per, int count) {
  std::vector<double> box(count_entities * 6);
  std::vector<char> seen(count_entities, 0);
  double p[3];
  auto include = [&](size_t ent) {
    for (int c = 0; c < 3; ++c) {
      if (!seen[ent] || p[c] < box[ent * 6 + size_t(c)]) box[ent * 6 + size_t(c)] = p[c];
      if (!seen[ent] || p[c] > box[ent * 6 + 3 + size_t(c)]) box[ent * 6 + 3 + size_t(c)] = p[c];
    }
    seen[ent] = 1;
  };
  for (int t = 0; t < count; ++t) {
    const size_t ent = size_t(e.entity_of[size_t(t)] - 1);
    for (int a = 0; a < per; ++a) {
      w.point3(indices[size_t(t) * size_t(per) + size_t(a)], p);
      include(ent);
    }
  }
  for (size_t ent = 0; ent < count_entities; ++ent)
    if (!seen[ent])
      for (int i = 0; i < w.n; ++i) {
        w.point3(i, p);
        include(ent);
      }
  return box;
}

void v4_entities(MshOut& out, const MshContent& w) {
  const std::vector<double> top_box = entity_boxes(w, w.top, w.top_refs.size(), w.mesh.simplices.data(), w.s, w.m);
  const std::vector<double> face_box =
      entity_boxes(w, w.face, w.face.refs.size(), w.mesh.boundary_faces.data(), w.d, w.k);
  out.line("$Entities");
  long long counts[4] = {0, 0, 0, 0};
  counts[w.d] = (long long)w.top_refs.size();
  counts[w.d - 1] = (long long)w.face.refs.size();
  for (int c = 0; c < 4; ++c) out.size(counts[c], c == 3);
  auto entity = [&](int tag, const double* box, int ref) {
    out.tag(tag);
    for (int c = 0; c < 6; ++c) out.real(box[c]);
    out.size(ref != 0 ? 1 : 0);
    if (ref != 0) out.tag(ref);
    out.size(0, true);
  };
  for (size_t e = 0; e < w.face.refs.size(); ++e) entity(int(e) + 1, &face_box[6 * e], w.face.refs[e]);
  for (size_t e = 0; e < w.top_refs.size(); ++e) entity(int(e) + 1, &top_box[6 * e], w.top_refs[e]);
  out.end_binary();
  out.line("$EndEntities");
}

void v4_nodes(MshOut& out, const MshContent& w) {
  const int n = w.n;
  out.line("$Nodes");
  out.size(n > 0 ? 1 : 0);
  out.size(n);
  out.size(n > 0 ? 1 : 0);
  out.size(n, true);
  if (n > 0) {
    out.tag(w.d);
    out.tag(1);
    out.tag(0);
    out.size(n, true);
    for (int i = 0; i < n; ++i) out.size(i + 1, true);
    double p[3];
    for (int i = 0; i < n; ++i) {
      w.point3(i, p);
      out.real(p[0]), out.real(p[1]), out.real(p[2], true);
    }
  }
  out.end_binary();
  out.line("$EndNodes");
}

// Blocks: runs of consecutive elements of one entity, faces first.
void v4_elements(MshOut& out, const MshContent& w) {
  struct Block {
    int dim, entity, type, per;
    const int* indices;
    int first, count;
  };
  std::vector<Block> blocks;
  auto runs = [&](const Entities& e, int dim, int type, int per, const int* indices, int count) {
    for (int t = 0; t < count;) {
      int u = t;
      while (u < count && e.entity_of[size_t(u)] == e.entity_of[size_t(t)]) ++u;
      blocks.push_back({dim, e.entity_of[size_t(t)], type, per, indices, t, u - t});
      t = u;
    }
  };
  runs(w.face, w.d - 1, w.face_type, w.d, w.mesh.boundary_faces.data(), w.k);
  runs(w.top, w.d, w.top_type, w.s, w.mesh.simplices.data(), w.m);
  out.line("$Elements");
  out.size((long long)blocks.size());
  out.size((long long)w.m + w.k);
  out.size(w.m + w.k > 0 ? 1 : 0);
  out.size((long long)w.m + w.k, true);
  long long element = 1;
  for (const Block& b : blocks) {
    out.tag(b.dim);
    out.tag(b.entity);
    out.tag(b.type);
    out.size(b.count, true);
    for (int t = b.first; t < b.first + b.count; ++t) {
      out.size(element++);
      for (int a = 0; a < b.per; ++a) out.size(b.indices[size_t(t) * size_t(b.per) + size_t(a)] + 1, a + 1 == b.per);
    }
  }
  out.end_binary();
  out.line("$EndElements");
}

void v2_nodes(MshOut& out, const MshContent& w) {
  out.line("$Nodes");
  append_int(out.text, w.n);
  out.text += '\n';
  double p[3];
  for (int i = 0; i < w.n; ++i) {
    w.point3(i, p);
    out.tag(i + 1);
    out.real(p[0]), out.real(p[1]), out.real(p[2], true);
  }
  out.end_binary();
  out.line("$EndNodes");
}

// Elements of one kind (faces or top simplices), numbered from `element` on.
void v2_element_group(MshOut& out, const Entities& e, const std::vector<int>& refs, int type, int per,
                      const int* indices, int count, long long& element) {
  const bool binary = out.binary();
  if (binary && count > 0) {
    out.put(std::int32_t(type));
    out.put(std::int32_t(count));
    out.put(std::int32_t(2));
  }
  for (int t = 0; t < count; ++t) {
    if (binary) {
      out.put(std::int32_t(element++));
      out.put(std::int32_t(refs.empty() ? 0 : refs[size_t(t)]));
      out.put(std::int32_t(e.entity_of[size_t(t)]));
      for (int a = 0; a < per; ++a) out.put(std::int32_t(indices[size_t(t) * size_t(per) + size_t(a)] + 1));
      continue;
    }
    append_int(out.text, element++);
    out.text += ' ';
    append_int(out.text, type);
    out.text += " 2 ";
    append_int(out.text, refs.empty() ? 0 : refs[size_t(t)]);
    out.text += ' ';
    append_int(out.text, e.entity_of[size_t(t)]);
    for (int a = 0; a < per; ++a) {
      out.text += ' ';
      append_int(out.text, indices[size_t(t) * size_t(per) + size_t(a)] + 1);
    }
    out.text += '\n';
  }
}

void v2_elements(MshOut& out, const MshContent& w) {
  out.line("$Elements");
  append_int(out.text, (long long)w.m + w.k);
  out.text += '\n';
  long long element = 1;
  v2_element_group(out, w.face, w.mesh.boundary_face_refs, w.face_type, w.d, w.mesh.boundary_faces.data(), w.k,
                   element);
  v2_element_group(out, w.top, w.mesh.simplex_refs, w.top_type, w.s, w.mesh.simplices.data(), w.m, element);
  out.end_binary();
  out.line("$EndElements");
}

// "$PhysicalNames": the names (Mesh::ref_names) of the refs the elements carry, in the order of (dimension, ref);
// ASCII in every file, as Gmsh writes it.
void physical_names(MshOut& out, const MshContent& w) {
  std::vector<std::pair<std::pair<int, int>, std::string>> used;
  for (const auto& [key, name] : w.mesh.ref_names) {
    const std::vector<int>& refs = key.first == w.d       ? w.top.refs
                                   : key.first == w.d - 1 ? w.face.refs
                                                          : std::vector<int>{};
    if (key.second != 0 && std::find(refs.begin(), refs.end(), key.second) != refs.end()) used.push_back({key, name});
  }
  if (used.empty()) return;
  std::string text = "$PhysicalNames\n" + std::to_string(used.size()) + "\n";
  for (const auto& [key, name] : used) {
    std::string quoted;
    for (char c : name) quoted += c == '"' ? '\'' : c;  // a quote would end the name
    text += std::to_string(key.first) + " " + std::to_string(key.second) + " \"" + quoted + "\"\n";
  }
  out.text += text + "$EndPhysicalNames\n";
}

}  // namespace

std::string format_msh(const std::string& path, const Mesh& mesh, const std::string& version, bool binary) {
  if (version != "4.1" && version != "2.2")
    throw Error("cannot write " + path + ": MSH version '" + version + "' (expected 4.1 or 2.2)");
  const bool v4 = version == "4.1";
  const int n = mesh.num_vertices(), m = mesh.num_simplices(), k = mesh.num_boundary_faces();
  const int d = mesh.dim;
  if (n > INT_MAX - 1 || (long long)m + k > INT_MAX - 1)
    throw Error("cannot write " + path + ": too many elements for .msh");
  MshContent w{mesh,
               n,
               m,
               k,
               d,
               mesh.simplex_size(),
               d == 3 ? 4 : 2,
               d == 3 ? 2 : 1,
               group_by_entity_and_ref(mesh.simplex_refs, mesh.simplex_entities, m),
               group_by_entity_and_ref(mesh.boundary_face_refs, mesh.boundary_face_entities, k),
               {}};
  w.top_refs = w.top.refs;
  if (w.top_refs.empty()) w.top_refs.push_back(0);  // entity 1 of the top dimension holds the nodes

  MshOut out(binary);
  out.text.reserve(size_t(n) * (binary ? 36 : 64) + size_t(m + k) * (binary ? 40 : 40) + 1024);
  out.line("$MeshFormat");
  out.line(v4 ? (binary ? "4.1 1 8" : "4.1 0 8") : (binary ? "2.2 1 8" : "2.2 0 8"));
  if (binary) {
    out.put(std::int32_t(1));
    out.text += '\n';
  }
  out.line("$EndMeshFormat");
  physical_names(out, w);
  if (v4) {
    v4_entities(out, w);
    v4_nodes(out, w);
    v4_elements(out, w);
  } else {
    v2_nodes(out, w);
    v2_elements(out, w);
  }
  node_data(out, "weight", n, weights_or_zeros(mesh));
  if (std::any_of(mesh.vertex_refs.begin(), mesh.vertex_refs.end(), [](int r) { return r != 0; }))
    node_data(out, "ref", n, std::vector<double>(mesh.vertex_refs.begin(), mesh.vertex_refs.end()));
  return out.text;
}

}  // namespace io_detail
}  // namespace hot
