// Stanford .ply (read only): ASCII, binary_little_endian and binary_big_endian.
//
// The "vertex" element must have scalar x and y properties (z optional: without it the mesh is planar),
// of any numeric type; the "face" element a list property "vertex_indices" (or "vertex_index") with an
// integer count and integer items. Every face must be a triangle. Other properties and elements are
// skipped. Indices are 0-based. Nothing may follow the last element (ASCII: but whitespace).
#include <bit>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::u8;
  Type type = Type::f32;
};

struct Element {
  std::string name;
  long long count = 0;
  long line = 0;
  std::vector<Property> props;
};

bool parse_type(std::string_view s, Type& t) {
  static const struct {
    const char* a;
    const char* b;
    Type t;
  } table[] = {{"char", "int8", Type::i8},     {"uchar", "uint8", Type::u8},     {"short", "int16", Type::i16},
               {"ushort", "uint16", Type::u16}, {"int", "int32", Type::i32},      {"uint", "uint32", Type::u32},
               {"float", "float32", Type::f32}, {"double", "float64", Type::f64}};
  for (const auto& e : table)
    if (s == e.a || s == e.b) {
      t = e.t;
      return true;
    }
  return false;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8: return 1;
    case Type::i16:
    case Type::u16: return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 0;
}

bool is_integer_type(Type t) { return t != Type::f32 && t != Type::f64; }

std::string str(std::string_view s) { return std::string(s); }

// An integral value read as a double, for messages (no cast beyond what a long long holds).
std::string integer_text(double v) {
  if (v > -9.2e18 && v < 9.2e18) return std::to_string(static_cast<long long>(v));
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.0f", v);
  return buffer;
}

std::string plural(const std::string& element) {
  if (element == "vertex") return "vertices";
  return element + (element.empty() || element.back() == 's' ? "" : "s");
}

// Binary scalar access with the file's byte order.
class BinaryReader {
 public:
  BinaryReader(const std::string& bytes, size_t pos, bool big_endian) : bytes_(bytes), pos_(pos), big_(big_endian) {}
  size_t position() const { return pos_; }
  bool read(Type t, double& value) {
    const size_t size = type_size(t);
    if (pos_ > bytes_.size() || bytes_.size() - pos_ < size) return false;
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, size);
    pos_ += size;
    if (big_ != (std::endian::native == std::endian::big))
      for (size_t i = 0; i < size / 2; ++i) std::swap(raw[i], raw[size - 1 - i]);
    switch (t) {
      case Type::i8: value = double(int8_t(raw[0])); break;
      case Type::u8: value = double(raw[0]); break;
      case Type::i16: value = double(load<int16_t>(raw)); break;
      case Type::u16: value = double(load<uint16_t>(raw)); break;
      case Type::i32: value = double(load<int32_t>(raw)); break;
      case Type::u32: value = double(load<uint32_t>(raw)); break;
      case Type::f32: value = double(load<float>(raw)); break;
      case Type::f64: value = load<double>(raw); break;
    }
    return true;
  }

 private:
  template <class T>
  static T load(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof v);
    return v;
  }
  const std::string& bytes_;
  size_t pos_;
  bool big_;
};

}  // namespace

ReadResult read_ply(const std::string& path, const std::string& bytes) {
  // ---- header
  size_t pos = 0;
  long line_number = 0;
  bool ended = false;
  enum class Format { ascii, little, big } format = Format::ascii;
  bool have_format = false;
  std::vector<Element> elements;
  while (pos < bytes.size()) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string_view raw(bytes.data() + pos, end - pos);
    pos = end + 1;
    ++line_number;
    TextCursor line_cursor(raw, 0, line_number);
    line_cursor.next_line();
    const auto& t = line_cursor.tokens();
    if (line_number == 1) {
      if (t.size() != 1 || t[0] != "ply") throw InputError(path, 1, "expected the 'ply' header");
      continue;
    }
    if (t.empty()) continue;
    if (t[0] == "end_header") {
      ended = true;
      break;
    }
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() < 3) throw InputError(path, line_number, "incomplete format line");
      if (t[1] == "ascii")
        format = Format::ascii;
      else if (t[1] == "binary_little_endian")
        format = Format::little;
      else if (t[1] == "binary_big_endian")
        format = Format::big;
      else
        throw InputError(path, line_number, "unknown PLY format '" + str(t[1]) + "'");
      if (t[2] != "1.0") throw InputError(path, line_number, "unsupported PLY version '" + str(t[2]) + "'");
      have_format = true;
    } else if (t[0] == "element") {
      if (t.size() != 3) throw InputError(path, line_number, "expected 'element NAME COUNT'");
      Element e;
      e.name = str(t[1]);
      e.count = parse_count(t[2], path, line_number, "element");
      e.line = line_number;
      elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (elements.empty()) throw InputError(path, line_number, "property before any element");
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        p.list = true;
        if (!parse_type(t[2], p.count_type) || !is_integer_type(p.count_type))
          throw InputError(path, line_number, "invalid list count type '" + str(t[2]) + "'");
        if (!parse_type(t[3], p.type)) throw InputError(path, line_number, "unknown property type '" + str(t[3]) + "'");
        p.name = str(t[4]);
      } else if (t.size() == 3 && t[1] != "list") {
        if (!parse_type(t[1], p.type)) throw InputError(path, line_number, "unknown property type '" + str(t[1]) + "'");
        p.name = str(t[2]);
      } else {
        throw InputError(path, line_number, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      elements.back().props.push_back(std::move(p));
    } else {
      throw InputError(path, line_number, "unknown PLY header line '" + str(t[0]) + "'");
    }
  }
  if (!ended) throw InputError(path, line_number, "file ends before 'end_header'");
  if (!have_format) throw InputError(path, 0, "no format line in the PLY header");

  // ---- which properties matter
  int vertex_element = -1, face_element = -1;
  int px = -1, py = -1, pz = -1, pf = -1;
  for (size_t e = 0; e < elements.size(); ++e) {
    const Element& el = elements[e];
    if (el.name == "vertex" && vertex_element < 0) {
      vertex_element = int(e);
      for (size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        int* slot = pr.name == "x" ? &px : pr.name == "y" ? &py : pr.name == "z" ? &pz : nullptr;
        if (!slot) continue;
        if (pr.list) throw InputError(path, el.line, "vertex property '" + pr.name + "' is a list");
        *slot = int(p);
      }
      if (px < 0 || py < 0) throw InputError(path, el.line, "the vertex element has no x and y properties");
    } else if (el.name == "face" && face_element < 0) {
      face_element = int(e);
      for (size_t p = 0; p < el.props.size(); ++p)
        if (el.props[p].list && (el.props[p].name == "vertex_indices" || el.props[p].name == "vertex_index")) {
          pf = int(p);
          break;
        }
      if (pf < 0 && el.count > 0)
        throw InputError(path, el.line, "the face element has no vertex_indices list property");
      if (pf >= 0 && !is_integer_type(el.props[size_t(pf)].type))
        throw InputError(path, el.line, "face vertex indices must have an integer type");
    }
  }
  if (vertex_element < 0) throw InputError(path, 0, "no vertex element in the PLY header");
  // Every record needs at least a byte per property (binary) or a value and a separator (ASCII): declared
  // counts beyond what the rest of the file holds are refused before anything is allocated.
  {
    const size_t left = bytes.size() > pos ? bytes.size() - pos : 0;
    size_t used = 0;
    for (const Element& el : elements) {
      const size_t min_bytes = 1;  // a record takes at least one byte (bounds memory by the file's size)
      check_declared_count(path, el.line, el.count, (el.name + "s").c_str(), min_bytes, left - std::min(left, used));
      used += size_t(el.count) * min_bytes;
    }
  }
  const int n = int(elements[size_t(vertex_element)].count);
  const int coord_dim = pz >= 0 ? 3 : 2;
  std::vector<double> coords(size_t(n) * size_t(coord_dim));
  std::vector<int> simplices;

  // ---- body
  const bool ascii = format == Format::ascii;
  TextCursor cur(std::string_view(bytes).substr(std::min(pos, bytes.size())), 0, line_number + 1);
  BinaryReader bin(bytes, std::min(pos, bytes.size()), format == Format::big);
  for (size_t e = 0; e < elements.size(); ++e) {
    const Element& el = elements[e];
    const bool is_vertex = int(e) == vertex_element, is_face = int(e) == face_element;
    auto truncated = [&](long long found) {
      return InputError(path, ascii ? cur.line() : 0,
                        "file ends before the " + std::to_string(el.count) + " " + plural(el.name) + " announced (" +
                            std::to_string(found) + " found)");
    };
    for (long long k = 0; k < el.count; ++k) {
      for (size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        // Binary files have no lines: name the element instead.
        auto where = [&]() { return ascii ? std::string() : el.name + " " + std::to_string(k) + ": "; };
        long line = 0;
        // Reads one value of type t; integers are checked to be integers.
        auto value = [&](Type t, bool finite_coordinate) -> double {
          if (ascii) {
            std::string_view token;
            if (!cur.next_token(token)) throw truncated(k);
            line = cur.line();
            if (is_integer_type(t)) return double(parse_integer(token, path, line));
            return finite_coordinate ? parse_finite(token, path, line, "coordinate") : parse_number(token, path, line);
          }
          double v = 0;
          if (!bin.read(t, v)) throw truncated(k);
          if (finite_coordinate && !std::isfinite(v))
            throw InputError(path, 0, where() + (std::isnan(v) ? "NaN coordinate" : "infinite coordinate"));
          return v;
        };
        if (!pr.list) {
          const bool coordinate = is_vertex && (int(p) == px || int(p) == py || int(p) == pz);
          const double v = value(pr.type, coordinate);
          if (coordinate) {
            const int c = int(p) == px ? 0 : int(p) == py ? 1 : 2;
            coords[size_t(k) * size_t(coord_dim) + size_t(c)] = v;
          }
          continue;
        }
        const double count_value = value(pr.count_type, false);
        const long count_line = line;
        if (count_value < 0)
          throw InputError(path, count_line, where() + "negative list length " + integer_text(count_value));
        // (the values are read one by one: a long list runs into the end of the file, but the count must be
        // an integer first)
        if (count_value > double(INT_MAX))
          throw InputError(path, count_line, where() + "list length " + integer_text(count_value) + " too large");
        const long long count = static_cast<long long>(count_value);
        const bool indices = is_face && int(p) == pf;
        if (indices && count != 3) {
          if (count > 3)
            throw InputError(path, count_line,
                             where() + "face with " + std::to_string(count) +
                                 " vertices: only triangles are supported (triangulate the mesh first)");
          throw InputError(path, count_line, where() + "face with " + std::to_string(count) + " vertices (expected 3)");
        }
        for (long long a = 0; a < count; ++a) {
          const double v = value(pr.type, false);
          if (!indices) continue;
          if (v < 0 || v >= n) {
            // (v is an integer of the file's type, or an ASCII long long rounded to a double: 2^63 is the one
            // value a long long cannot hold)
            throw InputError(path, line, where() + index_range_message(v < 9.2e18 ? static_cast<long long>(v) : LLONG_MAX, n, 0));
          }
          simplices.push_back(int(v));
        }
      }
    }
  }
  // Elements beyond the header's counts would be lost: nothing may follow the last one (ASCII: but blanks).
  std::string_view rest;
  if (ascii && cur.next_token(rest))
    throw InputError(path, cur.line(), "unexpected '" + str(rest.substr(0, 60)) + "' after the last element announced");
  if (!ascii && bin.position() < bytes.size())
    throw InputError(path, 0, std::to_string(bytes.size() - bin.position()) +
                                  " bytes after the last element announced (the header's counts do not match the file)");
  ReadResult result;
  const bool has_faces = face_element >= 0 && elements[size_t(face_element)].count > 0;
  result.mesh = assemble(std::move(coords), coord_dim, std::move(simplices), has_faces ? 2 : 0);
  return result;
}

}  // namespace io_detail
}  // namespace hot
