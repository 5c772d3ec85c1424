// VTK XML UnstructuredGrid (.vtu) reader: one Piece; DataArrays in ASCII, inline binary (base64) or appended
// data (raw or base64), uncompressed or zlib-compressed (compressor="vtkZLibDataCompressor"), with UInt32 or
// UInt64 headers, little- or big-endian; Float32/Float64 and (U)Int8..(U)Int64 arrays.
//
// Cells: the top dimension D is the highest dimension of a cell; cells of dimension D must be triangles (5)
// or tetrahedra (10) and become the simplices; cells of dimension D-1 must be lines (3) next to triangles or
// triangles next to tetrahedra, and become boundary faces; lower-dimensional cells (vertices, lines of a tet
// mesh) are skipped; other cell types of dimension D or D-1 are refused. Point array "weight" (1 component)
// gives the weights, point array "ref" the vertex refs, cell array "ref" the refs of simplices and faces;
// other arrays are ignored. Declared sizes are checked against the bytes present before anything is
// allocated (a zlib block inflates at most 1032 times: deflate's limit).
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <string>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {

std::string clip(std::string_view s) { return std::string(s.substr(0, 60)) + (s.size() > 60 ? "..." : ""); }

struct Tag {
  std::string name;  // "DataArray", "/DataArray", ...
  std::map<std::string, std::string> attributes;
  size_t begin = 0, end = 0;  // '<' and one past '>'
  bool self_closing = false;
};

class XmlScanner {
 public:
  XmlScanner(const std::string& path, std::string_view text) : path_(path), text_(text) {}
  long line_at(size_t pos) const {
    // at the end of the file: the line of its last character that is not a line end
    if (pos >= text_.size()) {
      pos = text_.empty() ? 0 : text_.size() - 1;
      while (pos > 0 && (text_[pos] == '\n' || text_[pos] == '\r')) --pos;
    }
    if (pos < counted_pos_) counted_pos_ = 0, counted_line_ = 1;
    counted_line_ += long(std::count(text_.begin() + long(counted_pos_), text_.begin() + long(pos), '\n'));
    counted_pos_ = pos;
    return counted_line_;
  }
  [[noreturn]] void fail(size_t pos, const std::string& what) const { throw InputError(path_, line_at(pos), what); }

  // The next tag from pos_ (comments, <?...?> and <!...> skipped). False at the end.
  bool next(Tag& tag) {
    for (;;) {
      const size_t lt = text_.find('<', pos_);
      if (lt == std::string_view::npos) return false;
      if (text_.compare(lt, 4, "<!--") == 0) {
        const size_t e = text_.find("-->", lt + 4);
        if (e == std::string_view::npos) fail(lt, "unterminated XML comment");
        pos_ = e + 3;
        continue;
      }
      if (lt + 1 < text_.size() && (text_[lt + 1] == '?' || text_[lt + 1] == '!')) {
        const size_t e = text_.find('>', lt);
        if (e == std::string_view::npos) fail(lt, "unterminated XML declaration");
        pos_ = e + 1;
        continue;
      }
      tag = Tag{};
      tag.begin = lt;
      size_t i = lt + 1;
      auto name_char = [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == ':' || c == '-';
      };
      while (i < text_.size() && name_char(text_[i])) ++i;
      tag.name = std::string(text_.substr(lt + 1, i - lt - 1));
      if (tag.name.empty()) fail(lt, "malformed XML: '<' not followed by a tag name");
      for (;;) {
        while (i < text_.size() && std::isspace(static_cast<unsigned char>(text_[i]))) ++i;
        if (i >= text_.size()) fail(lt, "unterminated XML tag <" + tag.name);
        if (text_[i] == '>') {
          ++i;
          break;
        }
        if (text_[i] == '/' && i + 1 < text_.size() && text_[i + 1] == '>') {
          tag.self_closing = true;
          i += 2;
          break;
        }
        const size_t a = i;
        while (i < text_.size() && text_[i] != '=' && text_[i] != '>' &&
               !std::isspace(static_cast<unsigned char>(text_[i])))
          ++i;
        const std::string key(text_.substr(a, i - a));
        while (i < text_.size() && std::isspace(static_cast<unsigned char>(text_[i]))) ++i;
        if (i >= text_.size() || text_[i] != '=')
          fail(a, "malformed XML attribute '" + clip(key) + "' in <" + tag.name + ">");
        ++i;
        while (i < text_.size() && std::isspace(static_cast<unsigned char>(text_[i]))) ++i;
        if (i >= text_.size() || (text_[i] != '"' && text_[i] != '\''))
          fail(a, "unquoted XML attribute '" + clip(key) + "'");
        const char q = text_[i];
        const size_t close = text_.find(q, i + 1);
        if (close == std::string_view::npos) fail(a, "unterminated XML attribute '" + clip(key) + "'");
        tag.attributes[key] = std::string(text_.substr(i + 1, close - i - 1));
        i = close + 1;
      }
      tag.end = i;
      pos_ = i;
      return true;
    }
  }
  size_t pos() const { return pos_; }
  void seek(size_t p) { pos_ = p; }
  std::string_view text() const { return text_; }

 private:
  const std::string& path_;
  std::string_view text_;
  size_t pos_ = 0;
  mutable size_t counted_pos_ = 0;
  mutable long counted_line_ = 1;
};

// A base64 text read a few bytes at a time; '=' ends a 4-character group early, so that separately encoded
// pieces (VTK's header, then its data) and one continuous encoding read the same; whitespace is skipped.
class Base64Stream {
 public:
  explicit Base64Stream(std::string_view text) : text_(text) {}
  // Appends k decoded bytes to out; false when the text ends first or holds a character outside base64.
  bool read(size_t k, std::string& out) {
    while (pending_.size() - pending_pos_ < k) {
      if (!decode_group()) return false;
    }
    out.append(pending_, pending_pos_, k);
    pending_pos_ += k;
    if (pending_pos_ > 4096) pending_.erase(0, pending_pos_), pending_pos_ = 0;
    return true;
  }
  size_t chars_left() const { return text_.size() - pos_; }

 private:
  bool decode_group() {
    int values[4], got = 0, pad = 0;
    while (got + pad < 4) {
      if (pos_ >= text_.size()) return false;
      const char c = text_[pos_++];
      if (std::isspace(static_cast<unsigned char>(c))) continue;
      int v;
      if (c >= 'A' && c <= 'Z')
        v = c - 'A';
      else if (c >= 'a' && c <= 'z')
        v = c - 'a' + 26;
      else if (c >= '0' && c <= '9')
        v = c - '0' + 52;
      else if (c == '+')
        v = 62;
      else if (c == '/')
        v = 63;
      else if (c == '=' && got >= 2) {
        ++pad;
        continue;
      } else
        return false;
      if (pad) return false;
      values[got++] = v;
    }
    const std::uint32_t bits = std::uint32_t(values[0]) << 18 | std::uint32_t(values[1]) << 12 |
                               (got > 2 ? std::uint32_t(values[2]) << 6 : 0) | (got > 3 ? std::uint32_t(values[3]) : 0);
    pending_ += char(bits >> 16);
    if (got > 2) pending_ += char((bits >> 8) & 255);
    if (got > 3) pending_ += char(bits & 255);
    return true;
  }
  std::string_view text_;
  size_t pos_ = 0;
  std::string pending_;
  size_t pending_pos_ = 0;
};

class RawStream {
 public:
  explicit RawStream(std::string_view bytes) : bytes_(bytes) {}
  bool read(size_t k, std::string& out) {
    if (bytes_.size() - pos_ < k) return false;
    out.append(bytes_.substr(pos_, k));
    pos_ += k;
    return true;
  }
  size_t chars_left() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

struct Format {
  bool big_endian = false, zlib = false;
  size_t header_size = 8;  // UInt32 or UInt64
};

std::uint64_t load_uint(const char* p, size_t size, bool big) {
  std::uint64_t v = 0;
  for (size_t b = 0; b < size; ++b) {
    const unsigned char c = static_cast<unsigned char>(p[big ? b : size - 1 - b]);
    v = v << 8 | c;
  }
  return v;
}

// The data bytes of one binary array (header, then data, possibly compressed), expected to hold `expected`
// bytes. `what` names the array in errors.
template <typename Stream>
std::string unpack(Stream& in, const Format& f, size_t expected, const std::function<void(const std::string&)>& fail) {
  std::string head;
  auto word = [&](size_t i) { return load_uint(head.data() + i * f.header_size, f.header_size, f.big_endian); };
  if (!f.zlib) {
    if (!in.read(f.header_size, head)) fail("binary data ends in its header");
    const std::uint64_t size = word(0);
    if (size != expected)
      fail("binary data of " + std::to_string(size) + " bytes, expected " + std::to_string(expected));
    if (size > in.chars_left())
      fail("binary data announces " + std::to_string(size) + " bytes but the file holds fewer");
    std::string data;
    data.reserve(size_t(size));
    if (!in.read(size_t(size), data)) fail("binary data ends before the " + std::to_string(size) + " bytes announced");
    return data;
  }
  if (!in.read(3 * f.header_size, head)) fail("compressed data ends in its header");
  const std::uint64_t blocks = word(0), block_size = word(1), last_size = word(2);
  if (blocks > in.chars_left() / f.header_size + 1)
    fail("compressed data announces " + std::to_string(blocks) + " blocks but the file holds fewer");
  const std::uint64_t total = blocks == 0 ? 0 : (blocks - 1) * block_size + (last_size == 0 ? block_size : last_size);
  if (block_size > (1u << 30) || total != expected)
    fail("compressed data of " + std::to_string(total) + " bytes, expected " + std::to_string(expected));
  if (!in.read(size_t(blocks) * f.header_size, head)) fail("compressed data ends in its header");
  std::vector<std::uint64_t> sizes(static_cast<size_t>(blocks));
  std::uint64_t compressed_total = 0;
  for (size_t b = 0; b < blocks; ++b) compressed_total += sizes[b] = word(3 + b);
  if (compressed_total > in.chars_left())
    fail("compressed data announces " + std::to_string(compressed_total) + " bytes but the file holds fewer");
  if (total > compressed_total * 1032 + 64) fail("compressed data inflates beyond deflate's limit (corrupt sizes)");
  std::string data(size_t(total), '\0'), block;
  size_t at = 0;
  for (size_t b = 0; b < blocks; ++b) {
    block.clear();
    if (!in.read(size_t(sizes[b]), block)) fail("compressed data ends in block " + std::to_string(b));
    const size_t want = b + 1 == blocks && last_size != 0 ? size_t(last_size) : size_t(block_size);
    uLongf got = uLongf(want);
    if (uncompress(reinterpret_cast<Bytef*>(data.data() + at), &got, reinterpret_cast<const Bytef*>(block.data()),
                   uLong(block.size())) != Z_OK ||
        got != want)
      fail("corrupt zlib data in block " + std::to_string(b));
    at += want;
  }
  return data;
}

struct ArrayType {
  size_t size;
  bool is_float, is_signed;
};
bool array_type(const std::string& name, ArrayType& t) {
  static const std::map<std::string, ArrayType> types = {
      {"Float32", {4, true, true}},  {"Float64", {8, true, true}},  {"Int8", {1, false, true}},
      {"UInt8", {1, false, false}},  {"Int16", {2, false, true}},   {"UInt16", {2, false, false}},
      {"Int32", {4, false, true}},   {"UInt32", {4, false, false}}, {"Int64", {8, false, true}},
      {"UInt64", {8, false, false}}, {"Float", {4, true, true}},    {"Double", {8, true, true}}};
  const auto it = types.find(name);
  if (it == types.end()) return false;
  t = it->second;
  return true;
}

// A DataArray's values as doubles (exact for every integer type up to 2^53).
struct Values {
  std::vector<double> v;
};

int cell_dim(long long type) {
  switch (type) {
    case 1:
    case 2: return 0;
    case 3:
    case 4:
    case 21:
    case 35:
    case 68: return 1;
    case 5:
    case 6:
    case 7:
    case 8:
    case 9:
    case 22:
    case 23:
    case 28:
    case 30:
    case 31:
    case 32:
    case 69:
    case 70: return 2;
    case 10:
    case 11:
    case 12:
    case 13:
    case 14:
    case 15:
    case 16:
    case 24:
    case 25:
    case 26:
    case 27:
    case 29:
    case 33:
    case 34:
    case 42:
    case 71:
    case 72:
    case 73:
    case 74: return 3;
    default: return -1;
  }
}

struct VtuReader {
  const std::string& path;
  std::string_view text;
  XmlScanner xml;
  Format format;
  size_t appended_start = std::string_view::npos;  // first byte after '_'
  bool appended_base64 = false;

  VtuReader(const std::string& p, std::string_view t) : path(p), text(t), xml(p, t) {}

  [[noreturn]] void fail(size_t pos, const std::string& what) const { xml.fail(pos, what); }

  // Decodes a DataArray (its opening tag just read) into `count` tuples of `components` values.
  std::vector<double> read_array(const Tag& tag, size_t count, int components, const std::string& what) {
    ArrayType t;
    const auto type_it = tag.attributes.find("type");
    if (type_it == tag.attributes.end()) fail(tag.begin, what + ": DataArray without a type");
    if (!array_type(type_it->second, t))
      fail(tag.begin, what + ": unsupported DataArray type '" + clip(type_it->second) + "'");
    int comps = 1;
    if (const auto c = tag.attributes.find("NumberOfComponents"); c != tag.attributes.end()) {
      const long long v = parse_integer(c->second, path, xml.line_at(tag.begin));
      if (v < 1 || v > 1000) fail(tag.begin, what + ": NumberOfComponents " + c->second);
      comps = int(v);
    }
    if (components > 0 && comps != components)
      fail(tag.begin, what + ": " + std::to_string(comps) + " components, expected " + std::to_string(components));
    const std::string fmt = tag.attributes.count("format") ? tag.attributes.at("format") : "ascii";
    const size_t total = count * size_t(comps);
    // the count is checked against the file's size before anything is allocated
    const size_t available = text.size() - std::min(text.size(), tag.end);
    check_declared_count(path, xml.line_at(tag.begin), (long long)total, "values",
                         format.zlib && fmt != "ascii" ? 0 : 1, available);
    if (fmt == "ascii") return ascii_values(tag, total, t, what);
    return binary_values(tag, fmt, total, t, what);
  }

  // The text of an inline DataArray: from its tag to the next element (VTK writes <InformationKey> elements
  // after the values); the scanner moves to its </DataArray>.
  std::string_view inline_content(const Tag& tag, const std::string& what, const char* kind) {
    if (tag.self_closing) fail(tag.begin, what + ": empty " + kind + " DataArray");
    const size_t close = text.find("</DataArray>", tag.end);
    if (close == std::string_view::npos) fail(tag.begin, what + ": no </DataArray>");
    const size_t content_end = std::min(close, text.find('<', tag.end));
    xml.seek(close);
    return text.substr(tag.end, content_end - tag.end);
  }

  std::vector<double> ascii_values(const Tag& tag, size_t total, const ArrayType& t, const std::string& what) {
    const std::string_view content = inline_content(tag, what, "ascii");
    TextCursor cur(content, '\0', xml.line_at(tag.end));
    std::vector<double> values;
    values.reserve(total);
    std::string_view token;
    while (cur.next_token(token)) {
      if (values.size() == total)
        throw InputError(path, cur.line(), what + ": more than the " + std::to_string(total) + " values expected");
      values.push_back(t.is_float ? parse_finite(token, path, cur.line(), what.c_str())
                                  : double(parse_integer(token, path, cur.line())));
    }
    if (values.size() != total)
      fail(tag.begin, what + ": " + std::to_string(values.size()) + " values, expected " + std::to_string(total));
    return values;
  }

  // The bytes of a binary (inline base64) or appended (raw or base64) DataArray.
  std::string array_bytes(const Tag& tag, const std::string& fmt, size_t size, const std::string& what) {
    auto failer = [&](const std::string& why) { fail(tag.begin, what + ": " + why); };
    if (fmt == "binary") {
      Base64Stream in(inline_content(tag, what, "binary"));
      return unpack(in, format, size, failer);
    }
    if (fmt != "appended") fail(tag.begin, what + ": unknown DataArray format '" + clip(fmt) + "'");
    if (appended_start == std::string_view::npos) fail(tag.begin, what + ": appended DataArray but no <AppendedData>");
    const auto off = tag.attributes.find("offset");
    if (off == tag.attributes.end()) fail(tag.begin, what + ": appended DataArray without an offset");
    const long long offset = parse_integer(off->second, path, xml.line_at(tag.begin));
    if (offset < 0 || size_t(offset) > text.size() - appended_start)
      fail(tag.begin, what + ": offset " + off->second + " beyond the appended data");
    const std::string_view data = text.substr(appended_start + size_t(offset));
    if (appended_base64) {
      Base64Stream in(data);
      return unpack(in, format, size, failer);
    }
    RawStream in(data);
    return unpack(in, format, size, failer);
  }

  std::vector<double> binary_values(const Tag& tag, const std::string& fmt, size_t total, const ArrayType& t,
                                    const std::string& what) {
    const std::string bytes = array_bytes(tag, fmt, total * t.size, what);
    std::vector<double> values(total);
    for (size_t i = 0; i < total; ++i) {
      const char* p = bytes.data() + i * t.size;
      const std::uint64_t u = load_uint(p, t.size, format.big_endian);
      double v;
      if (t.is_float) {
        if (t.size == 4) {
          const std::uint32_t u32 = std::uint32_t(u);
          float f;
          std::memcpy(&f, &u32, 4);
          v = f;
        } else {
          std::memcpy(&v, &u, 8);
        }
        if (!std::isfinite(v)) fail(tag.begin, what + ": non-finite value at index " + std::to_string(i));
      } else if (t.is_signed) {
        const unsigned shift = unsigned(64 - 8 * t.size);
        v = double(static_cast<std::int64_t>(u << shift) >> shift);
      } else {
        v = double(u);
      }
      values[i] = v;
    }
    return values;
  }

  // What read() collects from the file's elements.
  struct Arrays {
    bool vtk_file = false, piece = false, have_weights = false;
    long long n = -1, m = -1;
    size_t piece_pos = 0;
    std::string section;
    std::vector<double> points, connectivity, offsets, types, weights, vertex_refs, cell_refs;
  };

  void find_appended_data() {
    // <AppendedData> first: appended arrays point into it
    if (const size_t at = text.find("<AppendedData"); at != std::string_view::npos) {
      xml.seek(at);
      Tag tag;
      xml.next(tag);
      appended_base64 = tag.attributes.count("encoding") && tag.attributes.at("encoding") == "base64";
      const size_t underscore = text.find('_', tag.end);
      if (underscore == std::string_view::npos) fail(at, "<AppendedData> without the '_' that starts its data");
      appended_start = underscore + 1;
      xml.seek(0);
    }
  }

  void vtk_file_tag(const Tag& tag, Arrays& a) {
    a.vtk_file = true;
    const auto& at = tag.attributes;
    if (!at.count("type") || at.at("type") != "UnstructuredGrid")
      fail(tag.begin,
           "VTKFile of type '" + clip(at.count("type") ? at.at("type") : "") + "' (expected UnstructuredGrid)");
    format.big_endian = at.count("byte_order") && at.at("byte_order") == "BigEndian";
    if (at.count("header_type")) {
      const std::string& h = at.at("header_type");
      if (h == "UInt32")
        format.header_size = 4;
      else if (h == "UInt64")
        format.header_size = 8;
      else
        fail(tag.begin, "header_type '" + clip(h) + "' (expected UInt32 or UInt64)");
    } else {
      format.header_size = 4;  // VTK file version 0.1
    }
    if (at.count("compressor")) {
      const std::string& c = at.at("compressor");
      if (c == "vtkZLibDataCompressor")
        format.zlib = true;
      else if (!c.empty())
        fail(tag.begin, "compressor '" + clip(c) + "' is not supported (only vtkZLibDataCompressor)");
    }
  }

  void piece_tag(const Tag& tag, Arrays& a) {
    if (!a.vtk_file) fail(tag.begin, "<Piece> outside <VTKFile>");
    if (a.piece) fail(tag.begin, "more than one <Piece> (only single-piece files are read)");
    a.piece = true;
    a.piece_pos = tag.begin;
    auto count = [&](const char* key) {
      if (!tag.attributes.count(key)) fail(tag.begin, std::string("<Piece> without ") + key);
      const long long v = parse_integer(tag.attributes.at(key), path, xml.line_at(tag.begin));
      if (v < 0 || v > INT_MAX) fail(tag.begin, std::string(key) + " " + tag.attributes.at(key) + " out of range");
      return v;
    };
    a.n = count("NumberOfPoints");
    a.m = count("NumberOfCells");
  }

  // A DataArray of <Cells>: connectivity (its length is the last offset: offsets are read first), offsets, types.
  void cells_array(const Tag& tag, const std::string& name, Arrays& a) {
    if (name == "connectivity") {
      if (a.offsets.empty() && a.m > 0) {
        const size_t here = xml.pos();
        Tag other;
        bool found = false;
        while (xml.next(other))
          if (other.name == "DataArray" && other.attributes.count("Name") && other.attributes.at("Name") == "offsets") {
            a.offsets = read_array(other, size_t(a.m), 1, "offsets");
            found = true;
            break;
          } else if (other.name == "/Cells") {
            break;
          }
        if (!found) fail(tag.begin, "<Cells> without an offsets array");
        xml.seek(here);
      }
      const double total = a.offsets.empty() ? 0 : a.offsets.back();
      if (total < 0 || total > double(INT_MAX))
        fail(tag.begin, "connectivity of " + std::to_string(total) + " entries");
      a.connectivity = read_array(tag, size_t(total), 1, "connectivity");
    } else if (name == "offsets") {
      if (a.offsets.empty())
        a.offsets = read_array(tag, size_t(a.m), 1, "offsets");
      else
        skip_array(tag);
    } else if (name == "types") {
      a.types = read_array(tag, size_t(a.m), 1, "types");
    } else {
      skip_array(tag);
    }
  }

  void data_array(const Tag& tag, Arrays& a) {
    const std::string name = tag.attributes.count("Name") ? tag.attributes.at("Name") : "";
    if (a.section == "Points") {
      a.points = read_array(tag, size_t(a.n), 3, "Points");
    } else if (a.section == "Cells") {
      cells_array(tag, name, a);
    } else if (a.section == "PointData" && name == "weight") {
      a.weights = read_array(tag, size_t(a.n), 1, "point array 'weight'");
      a.have_weights = true;
    } else if (a.section == "PointData" && name == "ref") {
      a.vertex_refs = read_array(tag, size_t(a.n), 1, "point array 'ref'");
    } else if (a.section == "CellData" && name == "ref") {
      a.cell_refs = read_array(tag, size_t(a.m), 1, "cell array 'ref'");
    } else {
      skip_array(tag);
    }
  }

  ReadResult read() {
    find_appended_data();
    Tag tag;
    Arrays a;
    while (xml.next(tag)) {
      if (appended_start != std::string_view::npos && tag.begin >= appended_start) break;
      if (tag.name == "VTKFile") {
        vtk_file_tag(tag, a);
      } else if (tag.name == "Piece") {
        piece_tag(tag, a);
      } else if (tag.name == "PointData" || tag.name == "CellData" || tag.name == "Points" || tag.name == "Cells") {
        if (!a.piece) fail(tag.begin, "<" + tag.name + "> outside <Piece>");
        if (!tag.self_closing) a.section = tag.name;
      } else if (tag.name == "/PointData" || tag.name == "/CellData" || tag.name == "/Points" || tag.name == "/Cells") {
        a.section.clear();
      } else if (tag.name == "DataArray") {
        data_array(tag, a);
      }
    }
    if (!a.vtk_file) throw InputError(path, 0, "no <VTKFile> element (not a VTK XML file?)");
    {
      const size_t close = text.rfind("</VTKFile>");
      if (close == std::string_view::npos || !is_blank(text.substr(close + 10)))
        throw InputError(path, xml.line_at(text.size()), "file ends before </VTKFile> (truncated?)");
    }
    if (!a.piece) throw InputError(path, 0, "no <Piece> element");
    if (a.points.size() != size_t(a.n) * 3) fail(a.piece_pos, "no Points array");
    if (a.m > 0 && (a.types.empty() || a.offsets.empty())) fail(a.piece_pos, "<Cells> without types or offsets");
    return assemble_cells(size_t(a.n), size_t(a.m), std::move(a.points), a.connectivity, a.offsets, a.types,
                          a.have_weights, std::move(a.weights), a.vertex_refs, a.cell_refs, a.piece_pos);
  }

  void skip_array(const Tag& tag) {
    if (tag.self_closing) return;
    const size_t close = text.find("</DataArray>", tag.end);
    if (close == std::string_view::npos) fail(tag.begin, "no </DataArray>");
    xml.seek(close);
  }

  ReadResult assemble_cells(size_t n, size_t m, std::vector<double> points, const std::vector<double>& connectivity,
                            const std::vector<double>& offsets, const std::vector<double>& types, bool have_weights,
                            std::vector<double> weights, const std::vector<double>& vertex_refs,
                            const std::vector<double>& cell_refs, size_t pos) {
    int top = 0;
    for (size_t c = 0; c < m; ++c) {
      const int d = cell_dim((long long)types[c]);
      if (d < 0)
        fail(pos, "cell " + std::to_string(c) + " has unknown VTK cell type " + std::to_string((long long)types[c]));
      top = std::max(top, d);
    }
    if (m > 0 && top < 2) fail(pos, "no triangles or tetrahedra (cells of dimension " + std::to_string(top) + " only)");
    auto as_int = [&](double v, const char* what) {
      if (v != std::floor(v) || v < INT_MIN || v > INT_MAX)
        fail(pos, std::string(what) + " " + std::to_string(v) + " is not an int");
      return int(v);
    };
    std::vector<int> simplices, faces, simplex_refs, face_refs;
    double previous = 0;
    for (size_t c = 0; c < m; ++c) {
      const double end = offsets[c];
      if (end < previous || end > double(connectivity.size()))
        fail(pos, "offsets are not increasing within the connectivity (cell " + std::to_string(c) + ")");
      const size_t first = size_t(previous), count = size_t(end - previous);
      previous = end;
      const long long type = (long long)types[c];
      const int d = cell_dim(type);
      if (d < top - 1) continue;
      const bool simplex = (d == 3 && type == 10) || (d == 2 && type == 5) || (d == 1 && type == 3);
      if (!simplex)
        fail(pos, "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) +
                      ": only triangles (5) and tetrahedra (10), and their faces, are read");
      if (count != size_t(d + 1))
        fail(pos, "cell " + std::to_string(c) + " of type " + std::to_string(type) + " has " + std::to_string(count) +
                      " points");
      std::vector<int>& out = d == top ? simplices : faces;
      for (size_t a = 0; a < count; ++a) {
        const int v = as_int(connectivity[first + a], "point id");
        if (v < 0 || size_t(v) >= n)
          fail(pos, "cell " + std::to_string(c) + " refers to point " + std::to_string(v) + ", outside 0.." +
                        std::to_string(long(n) - 1));
        out.push_back(v);
      }
      if (!cell_refs.empty()) (d == top ? simplex_refs : face_refs).push_back(as_int(cell_refs[c], "cell ref"));
    }
    ReadResult result;
    result.mesh = assemble(std::move(points), 3, std::move(simplices), m > 0 ? top : 0);
    Mesh& mesh = result.mesh;
    if (mesh.dim == top) {
      mesh.boundary_faces = std::move(faces);
      mesh.boundary_face_refs = std::move(face_refs);
    }
    mesh.simplex_refs = std::move(simplex_refs);
    if (have_weights) {
      mesh.weights = std::move(weights);
      result.has_weights = true;
    }
    for (double r : vertex_refs) mesh.vertex_refs.push_back(as_int(r, "point ref"));
    return result;
  }
};

}  // namespace

ReadResult read_vtu(const std::string& path, const std::string& bytes) { return VtuReader(path, bytes).read(); }

}  // namespace io_detail
}  // namespace hot
