// VtuWriter (vtu_writer.hpp): a VTK XML UnstructuredGrid document, ASCII or binary (raw or zlib), inline.
#include "vtu_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <bit>
#include <cstring>
#include <set>
#include <unordered_map>

#include "hot/core/error.hpp"
#include "io_internal.hpp"

namespace hot::io_detail {

const char* to_string(VtuEncoding encoding) {
  switch (encoding) {
    case VtuEncoding::ascii: return "ascii";
    case VtuEncoding::base64: return "base64";
    case VtuEncoding::zlib: return "zlib";
  }
  return "?";
}

void append_base64(std::string& out, std::span<const unsigned char> bytes) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(bytes[i]) << 16 | std::uint32_t(bytes[i + 1]) << 8 | bytes[i + 2];
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const std::uint32_t v = std::uint32_t(bytes[i]) << 16 | (two ? std::uint32_t(bytes[i + 1]) << 8 : 0);
    out += kAlphabet[v >> 18];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
}

namespace {

constexpr size_t kBlockSize = 32768;  // VTK's default compression block
// zlib level 1 (Z_BEST_SPEED): measured 3x faster than level 6 for 4% more bytes on a 1.3M-tet mesh
constexpr int kLevel = 1;

const char* type_name(int type) {
  static const char* const names[] = {"Float64", "Int32", "Int64", "UInt8"};
  return names[type];
}
size_t type_size(int type) {
  static const size_t sizes[] = {8, 4, 8, 1};
  return sizes[type];
}

// The values' little-endian bytes.
std::vector<unsigned char> little_endian_bytes(const void* data, size_t count, size_t size) {
  std::vector<unsigned char> bytes(count * size);
  if (!bytes.empty()) std::memcpy(bytes.data(), data, bytes.size());
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < bytes.size(); i += size)
      std::reverse(bytes.begin() + long(i), bytes.begin() + long(i + size));
  return bytes;
}

void append_u64_le(std::vector<unsigned char>& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<unsigned char>(v >> (8 * b)));
}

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

}  // namespace

void VtuWriter::set_points(std::span<const double> coordinates, int dim) {
  if (dim < 1 || dim > 3) throw Error("vtu: points of dimension " + std::to_string(dim));
  const size_t n = coordinates.size() / size_t(dim);
  points_.assign(3 * n, 0.0);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < dim; ++c) points_[3 * i + size_t(c)] = coordinates[size_t(dim) * i + size_t(c)];
}

void VtuWriter::add_cells(std::uint8_t type, std::span<const int> ids, int per) {
  const size_t count = per > 0 ? ids.size() / size_t(per) : 0;
  connectivity_.insert(connectivity_.end(), ids.begin(), ids.begin() + long(count * size_t(per)));
  offsets_.reserve(offsets_.size() + count);
  std::int64_t end = offsets_.empty() ? 0 : offsets_.back();
  for (size_t c = 0; c < count; ++c) offsets_.push_back(end += per);
  types_.insert(types_.end(), count, type);
  if (!face_offsets_.empty()) face_offsets_.insert(face_offsets_.end(), count, -1);
}

void VtuWriter::add_cell(std::uint8_t type, std::span<const std::int64_t> ids) {
  if (type == kPolyhedron) throw Error("vtu: a polyhedron is given by its faces (add_polyhedron)");
  connectivity_.insert(connectivity_.end(), ids.begin(), ids.end());
  offsets_.push_back(std::int64_t(connectivity_.size()));
  types_.push_back(type);
  if (!face_offsets_.empty()) face_offsets_.push_back(-1);
}

void VtuWriter::add_polyhedron(std::span<const std::vector<std::int64_t>> faces) {
  if (face_offsets_.empty()) face_offsets_.assign(types_.size(), -1);
  std::set<std::int64_t> seen;
  for (const auto& face : faces)
    for (std::int64_t id : face)
      if (seen.insert(id).second) connectivity_.push_back(id);
  offsets_.push_back(std::int64_t(connectivity_.size()));
  types_.push_back(kPolyhedron);
  faces_.push_back(std::int64_t(faces.size()));
  for (const auto& face : faces) {
    faces_.push_back(std::int64_t(face.size()));
    faces_.insert(faces_.end(), face.begin(), face.end());
  }
  face_offsets_.push_back(std::int64_t(faces_.size()));
}

#define HOT_VTU_ADD(where, ctype, member, tag)                                                      \
  void VtuWriter::add_##where##_data(std::string name, std::vector<ctype> values, int components) { \
    Array a;                                                                                        \
    a.name = std::move(name);                                                                       \
    a.type = Type::tag;                                                                             \
    a.components = components;                                                                      \
    a.member = std::move(values);                                                                   \
    where##_data_.push_back(std::move(a));                                                          \
  }
HOT_VTU_ADD(point, double, f64, float64)
HOT_VTU_ADD(point, std::int32_t, i32, int32)
HOT_VTU_ADD(point, std::int64_t, i64, int64)
HOT_VTU_ADD(cell, double, f64, float64)
HOT_VTU_ADD(cell, std::int32_t, i32, int32)
HOT_VTU_ADD(cell, std::int64_t, i64, int64)
#undef HOT_VTU_ADD

void VtuWriter::append_array(std::string& out, const char* indent, const std::string& name, Type type, int components,
                             const void* data, size_t count) const {
  const int t = int(type);
  out += indent;
  out += "<DataArray type=\"";
  out += type_name(t);
  out += '"';
  if (!name.empty()) out += " Name=\"" + xml_escape(name) + "\"";
  if (components != 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += encoding_ == VtuEncoding::ascii ? " format=\"ascii\">" : " format=\"binary\">";
  if (encoding_ == VtuEncoding::ascii) {
    const size_t per_line = type == Type::float64 ? size_t(components == 3 ? 3 : 6) : 12;
    for (size_t i = 0; i < count; ++i) {
      if (i % per_line == 0) {
        out += '\n';
        out += indent;
        out += "  ";
      } else {
        out += ' ';
      }
      switch (type) {
        case Type::float64: append_double(out, static_cast<const double*>(data)[i]); break;
        case Type::int32: append_int(out, static_cast<const std::int32_t*>(data)[i]); break;
        case Type::int64: append_int(out, static_cast<const std::int64_t*>(data)[i]); break;
        case Type::uint8: append_int(out, static_cast<const std::uint8_t*>(data)[i]); break;
      }
    }
    out += '\n';
    out += indent;
  } else {
    const std::vector<unsigned char> bytes = little_endian_bytes(data, count, type_size(t));
    out += '\n';
    out += indent;
    out += "  ";
    if (encoding_ == VtuEncoding::base64) {
      std::vector<unsigned char> block;
      block.reserve(8 + bytes.size());
      append_u64_le(block, bytes.size());
      block.insert(block.end(), bytes.begin(), bytes.end());
      append_base64(out, block);
    } else {
      const size_t blocks = bytes.empty() ? 0 : (bytes.size() + kBlockSize - 1) / kBlockSize;
      std::vector<unsigned char> header, compressed;
      append_u64_le(header, blocks);
      append_u64_le(header, kBlockSize);
      append_u64_le(header, blocks == 0 ? 0 : bytes.size() - (blocks - 1) * kBlockSize);
      std::vector<unsigned char> buffer(compressBound(kBlockSize));
      for (size_t b = 0; b < blocks; ++b) {
        const size_t begin = b * kBlockSize, size = std::min(kBlockSize, bytes.size() - begin);
        uLongf got = uLongf(buffer.size());
        if (compress2(buffer.data(), &got, bytes.data() + begin, uLong(size), kLevel) != Z_OK)
          throw Error("vtu: zlib compression failed");
        append_u64_le(header, got);
        compressed.insert(compressed.end(), buffer.begin(), buffer.begin() + long(got));
      }
      append_base64(out, header);
      append_base64(out, compressed);
    }
    out += '\n';
    out += indent;
  }
  out += "</DataArray>\n";
}

void VtuWriter::append_arrays(std::string& out, const std::vector<Array>& arrays, size_t tuples, const char* where,
                              const std::string& context) const {
  std::set<std::string> names;
  for (const Array& a : arrays) {
    if (a.name.empty()) throw Error(context + ": a " + std::string(where) + " data array has an empty name");
    if (!names.insert(a.name).second)
      throw Error(context + ": two " + std::string(where) + " data arrays are named '" + a.name + "'");
    if (a.components < 1 || a.size() != tuples * size_t(a.components))
      throw Error(context + ": " + where + " field '" + a.name + "' has " + std::to_string(a.size()) +
                  " values but the mesh has " + std::to_string(tuples) + (where[0] == 'p' ? " points" : " cells") +
                  (a.components != 1 ? " (" + std::to_string(a.components) + " components each)" : std::string()));
    const void* data = a.type == Type::float64 ? static_cast<const void*>(a.f64.data())
                       : a.type == Type::int32 ? static_cast<const void*>(a.i32.data())
                                               : static_cast<const void*>(a.i64.data());
    append_array(out, "        ", a.name, a.type, a.components, data, a.size());
  }
}

std::string VtuWriter::document(const std::string& context) const {
  const size_t n = points_.size() / 3, m = types_.size();
  for (std::int64_t id : connectivity_)
    if (id < 0 || std::uint64_t(id) >= n)
      throw Error(context + ": a cell refers to point " + std::to_string(id) + ", outside 0.." +
                  std::to_string(std::int64_t(n) - 1));
  std::string out;
  const size_t per_value = encoding_ == VtuEncoding::ascii ? 20 : 12;
  size_t values = points_.size() + connectivity_.size() + offsets_.size() + faces_.size() + face_offsets_.size();
  for (const Array& a : point_data_) values += a.size();
  for (const Array& a : cell_data_) values += a.size();
  out.reserve(values * per_value + m + 2048);
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\"";
  out += " header_type=\"UInt64\"";
  if (encoding_ == VtuEncoding::zlib) out += " compressor=\"vtkZLibDataCompressor\"";
  out += ">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"";
  append_int(out, static_cast<long long>(n));
  out += "\" NumberOfCells=\"";
  append_int(out, static_cast<long long>(m));
  out += "\">\n      <PointData>\n";
  append_arrays(out, point_data_, n, "point", context);
  out += "      </PointData>\n      <CellData>\n";
  append_arrays(out, cell_data_, m, "cell", context);
  out += "      </CellData>\n      <Points>\n";
  append_array(out, "        ", "Points", Type::float64, 3, points_.data(), points_.size());
  out += "      </Points>\n      <Cells>\n";
  // Int32 when every value fits (half the bytes; every VTK reader takes either), Int64 otherwise
  const bool fits32 =
      (connectivity_.empty() || *std::max_element(connectivity_.begin(), connectivity_.end()) <= INT32_MAX) &&
      (offsets_.empty() || offsets_.back() <= INT32_MAX);
  if (fits32) {
    const std::vector<std::int32_t> connectivity(connectivity_.begin(), connectivity_.end()),
        offsets(offsets_.begin(), offsets_.end());
    append_array(out, "        ", "connectivity", Type::int32, 1, connectivity.data(), connectivity.size());
    append_array(out, "        ", "offsets", Type::int32, 1, offsets.data(), offsets.size());
  } else {
    append_array(out, "        ", "connectivity", Type::int64, 1, connectivity_.data(), connectivity_.size());
    append_array(out, "        ", "offsets", Type::int64, 1, offsets_.data(), offsets_.size());
  }
  append_array(out, "        ", "types", Type::uint8, 1, types_.data(), types_.size());
  if (!face_offsets_.empty()) {
    for (std::int64_t id : faces_)
      if (id < 0) throw Error(context + ": a polyhedron face refers to a negative point id");
    append_array(out, "        ", "faces", Type::int64, 1, faces_.data(), faces_.size());
    append_array(out, "        ", "faceoffsets", Type::int64, 1, face_offsets_.data(), face_offsets_.size());
  }
  out += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

}  // namespace hot::io_detail
