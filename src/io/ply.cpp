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
  } table[] = {{"char", "int8", Type::i8},      {"uchar", "uint8", Type::u8},    {"short", "int16", Type::i16},
               {"ushort", "uint16", Type::u16}, {"int", "int32", Type::i32},     {"uint", "uint32", Type::u32},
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

enum class Format { ascii, little, big };

// The header of a .ply: its format, elements and properties, up to end_header.
struct PlyHeader {
  Format format = Format::ascii;
  bool have_format = false;
  std::vector<Element> elements;
  size_t body = 0;     // the first byte after end_header's line
  long last_line = 0;  // end_header's line
};

void format_line(const std::string& path, const std::vector<std::string_view>& t, long line_number, PlyHeader& h) {
  if (t.size() < 3) throw InputError(path, line_number, "incomplete format line");
  if (t[1] == "ascii")
    h.format = Format::ascii;
  else if (t[1] == "binary_little_endian")
    h.format = Format::little;
  else if (t[1] == "binary_big_endian")
    h.format = Format::big;
  else
    throw InputError(path, line_number, "unknown PLY format '" + str(t[1]) + "'");
  if (t[2] != "1.0") throw InputError(path, line_number, "unsupported PLY version '" + str(t[2]) + "'");
  h.have_format = true;
}

void property_line(const std::string& path, const std::vector<std::string_view>& t, long line_number, PlyHeader& h) {
  if (h.elements.empty()) throw InputError(path, line_number, "property before any element");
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
  h.elements.back().props.push_back(std::move(p));
}

// One header line (tokens t); true at end_header.
bool header_line(const std::string& path, const std::vector<std::string_view>& t, long line_number, PlyHeader& h) {
  if (line_number == 1) {
    if (t.size() != 1 || t[0] != "ply") throw InputError(path, 1, "expected the 'ply' header");
    return false;
  }
  if (t.empty() || t[0] == "comment" || t[0] == "obj_info") return false;
  if (t[0] == "end_header") return true;
  if (t[0] == "format") {
    format_line(path, t, line_number, h);
  } else if (t[0] == "element") {
    if (t.size() != 3) throw InputError(path, line_number, "expected 'element NAME COUNT'");
    Element e;
    e.name = str(t[1]);
    e.count = parse_count(t[2], path, line_number, "element");
    e.line = line_number;
    h.elements.push_back(std::move(e));
  } else if (t[0] == "property") {
    property_line(path, t, line_number, h);
  } else {
    throw InputError(path, line_number, "unknown PLY header line '" + str(t[0]) + "'");
  }
  return false;
}

PlyHeader read_header(const std::string& path, const std::string& bytes) {
  PlyHeader h;
  size_t pos = 0;
  long line_number = 0;
  bool ended = false;
  while (pos < bytes.size() && !ended) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string_view raw(bytes.data() + pos, end - pos);
    pos = end + 1;
    ++line_number;
    TextCursor line_cursor(raw, 0, line_number);
    line_cursor.next_line();
    ended = header_line(path, line_cursor.tokens(), line_number, h);
  }
  if (!ended) throw InputError(path, line_number, "file ends before 'end_header'");
  if (!h.have_format) throw InputError(path, 0, "no format line in the PLY header");
  h.body = pos;
  h.last_line = line_number;
  return h;
}

// Which elements and properties matter: the vertex element's x, y (z), the face element's index list.
struct PlyLayout {
  int vertex_element = -1, face_element = -1;
  int px = -1, py = -1, pz = -1, pf = -1;
};

PlyLayout layout(const std::string& path, const std::vector<Element>& elements) {
  PlyLayout l;
  for (size_t e = 0; e < elements.size(); ++e) {
    const Element& el = elements[e];
    if (el.name == "vertex" && l.vertex_element < 0) {
      l.vertex_element = int(e);
      for (size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        int* slot = pr.name == "x" ? &l.px : pr.name == "y" ? &l.py : pr.name == "z" ? &l.pz : nullptr;
        if (!slot) continue;
        if (pr.list) throw InputError(path, el.line, "vertex property '" + pr.name + "' is a list");
        *slot = int(p);
      }
      if (l.px < 0 || l.py < 0) throw InputError(path, el.line, "the vertex element has no x and y properties");
    } else if (el.name == "face" && l.face_element < 0) {
      l.face_element = int(e);
      for (size_t p = 0; p < el.props.size(); ++p)
        if (el.props[p].list && (el.props[p].name == "vertex_indices" || el.props[p].name == "vertex_index")) {
          l.pf = int(p);
          break;
        }
      if (l.pf < 0 && el.count > 0)
        throw InputError(path, el.line, "the face element has no vertex_indices list property");
      if (l.pf >= 0 && !is_integer_type(el.props[size_t(l.pf)].type))
        throw InputError(path, el.line, "face vertex indices must have an integer type");
    }
  }
  if (l.vertex_element < 0) throw InputError(path, 0, "no vertex element in the PLY header");
  return l;
}

// The body of a .ply: every element's records, ASCII (tokens, with lines) or binary (no lines: messages name
// the element and record instead).
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& bytes, const PlyHeader& h, const PlyLayout& l)
      : path_(path),
        bytes_(bytes),
        h_(h),
        l_(l),
        ascii_(h.format == Format::ascii),
        cur_(std::string_view(bytes).substr(std::min(h.body, bytes.size())), 0, h.last_line + 1),
        bin_(bytes, std::min(h.body, bytes.size()), h.format == Format::big) {
    n_ = int(h.elements[size_t(l.vertex_element)].count);
    coord_dim_ = l.pz >= 0 ? 3 : 2;
    coords_.assign(size_t(n_) * size_t(coord_dim_), 0.0);
  }

  ReadResult read() {
    for (size_t e = 0; e < h_.elements.size(); ++e)
      for (long long k = 0; k < h_.elements[e].count; ++k) record(int(e), k);
    // Elements beyond the header's counts would be lost: nothing may follow the last one (ASCII: but blanks).
    std::string_view rest;
    if (ascii_ && cur_.next_token(rest))
      throw InputError(path_, cur_.line(),
                       "unexpected '" + str(rest.substr(0, 60)) + "' after the last element announced");
    if (!ascii_ && bin_.position() < bytes_.size())
      throw InputError(path_, 0,
                       std::to_string(bytes_.size() - bin_.position()) +
                           " bytes after the last element announced (the header's counts do not match the file)");
    ReadResult result;
    const bool has_faces = l_.face_element >= 0 && h_.elements[size_t(l_.face_element)].count > 0;
    result.mesh = assemble(std::move(coords_), coord_dim_, std::move(simplices_), has_faces ? 2 : 0);
    return result;
  }

 private:
  // Record k of element e.
  void record(int e, long long k) {
    const Element& el = h_.elements[size_t(e)];
    const bool is_vertex = e == l_.vertex_element;
    for (size_t p = 0; p < el.props.size(); ++p) {
      const Property& pr = el.props[p];
      if (pr.list) {
        list(el, k, pr, e == l_.face_element && int(p) == l_.pf);
        continue;
      }
      const bool coordinate = is_vertex && (int(p) == l_.px || int(p) == l_.py || int(p) == l_.pz);
      const double v = value(el, k, pr.type, coordinate);
      if (coordinate) {
        const int c = int(p) == l_.px ? 0 : int(p) == l_.py ? 1 : 2;
        coords_[size_t(k) * size_t(coord_dim_) + size_t(c)] = v;
      }
    }
  }

  // Binary files have no lines: name the element instead.
  std::string where(const Element& el, long long k) const {
    return ascii_ ? std::string() : el.name + " " + std::to_string(k) + ": ";
  }

  InputError truncated(const Element& el, long long found) const {
    return InputError(path_, ascii_ ? cur_.line() : 0,
                      "file ends before the " + std::to_string(el.count) + " " + plural(el.name) + " announced (" +
                          std::to_string(found) + " found)");
  }

  // Reads one value of type t; integers are checked to be integers.
  double value(const Element& el, long long k, Type t, bool finite_coordinate) {
    if (ascii_) {
      std::string_view token;
      if (!cur_.next_token(token)) throw truncated(el, k);
      line_ = cur_.line();
      if (is_integer_type(t)) return double(parse_integer(token, path_, line_));
      return finite_coordinate ? parse_finite(token, path_, line_, "coordinate") : parse_number(token, path_, line_);
    }
    double v = 0;
    if (!bin_.read(t, v)) throw truncated(el, k);
    if (finite_coordinate && !std::isfinite(v))
      throw InputError(path_, 0, where(el, k) + (std::isnan(v) ? "NaN coordinate" : "infinite coordinate"));
    return v;
  }

  // A list property of record k; `indices`: the face's vertex indices.
  void list(const Element& el, long long k, const Property& pr, bool indices) {
    const double count_value = value(el, k, pr.count_type, false);
    const long count_line = line_;
    if (count_value < 0)
      throw InputError(path_, count_line, where(el, k) + "negative list length " + integer_text(count_value));
    // (the values are read one by one: a long list runs into the end of the file, but the count must be an
    // integer first)
    if (count_value > double(INT_MAX))
      throw InputError(path_, count_line, where(el, k) + "list length " + integer_text(count_value) + " too large");
    const long long count = static_cast<long long>(count_value);
    if (indices && count != 3) {
      if (count > 3)
        throw InputError(path_, count_line,
                         where(el, k) + "face with " + std::to_string(count) +
                             " vertices: only triangles are supported (triangulate the mesh first)");
      throw InputError(path_, count_line,
                       where(el, k) + "face with " + std::to_string(count) + " vertices (expected 3)");
    }
    for (long long a = 0; a < count; ++a) {
      const double v = value(el, k, pr.type, false);
      if (!indices) continue;
      if (v < 0 || v >= n_) {
        // (v is an integer of the file's type, or an ASCII long long rounded to a double: 2^63 is the one value
        // a long long cannot hold)
        throw InputError(path_, line_,
                         where(el, k) + index_range_message(v < 9.2e18 ? static_cast<long long>(v) : LLONG_MAX, n_, 0));
      }
      simplices_.push_back(int(v));
    }
  }

  const std::string& path_;
  const std::string& bytes_;
  const PlyHeader& h_;
  const PlyLayout& l_;
  bool ascii_;
  TextCursor cur_;
  BinaryReader bin_;
  int n_ = 0, coord_dim_ = 2;
  long line_ = 0;  // of the last ASCII value read
  std::vector<double> coords_;
  std::vector<int> simplices_;
};

}  // namespace

ReadResult read_ply(const std::string& path, const std::string& bytes) {
  const PlyHeader header = read_header(path, bytes);
  const PlyLayout l = layout(path, header.elements);
  // Every record needs at least a byte per property (binary) or a value and a separator (ASCII): declared
  // counts beyond what the rest of the file holds are refused before anything is allocated.
  const size_t left = bytes.size() > header.body ? bytes.size() - header.body : 0;
  size_t used = 0;
  for (const Element& el : header.elements) {
    const size_t min_bytes = 1;  // a record takes at least one byte (bounds memory by the file's size)
    check_declared_count(path, el.line, el.count, (el.name + "s").c_str(), min_bytes, left - std::min(left, used));
    used += size_t(el.count) * min_bytes;
  }
  return PlyBody(path, bytes, header, l).read();
}

}  // namespace io_detail
}  // namespace hot
