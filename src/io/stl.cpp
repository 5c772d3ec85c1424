// Stereolithography .stl (read only), ASCII or binary.
//
// A file is binary when its size is exactly 84 + 50 * (the triangle count stored at byte 80); otherwise
// it must be ASCII ("solid ... facet normal ... outer loop vertex x y z (x3) endloop endfacet ... endsolid",
// possibly several solids one after the other). Corners with exactly the same coordinates (compared as
// doubles, so 0 and -0 are the same) are merged into one vertex, in order of first appearance. Triangles
// that become degenerate by the merge are kept; hot::validate_mesh reports them.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>

#include "io_internal.hpp"

namespace hot {
namespace io_detail {

namespace {

struct PointHash {
  size_t operator()(const std::array<double, 3>& p) const {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double c : p) {
      if (c == 0.0) c = 0.0;  // -0 hashes as +0 (they compare equal)
      uint64_t bits;
      std::memcpy(&bits, &c, sizeof bits);
      h ^= bits + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return size_t(h);
  }
};

class VertexMerger {
 public:
  int add(const std::array<double, 3>& p) {
    const auto [it, inserted] = index_.try_emplace(p, int(index_.size()));
    if (inserted) coords_.insert(coords_.end(), p.begin(), p.end());
    return it->second;
  }
  std::vector<double>& coords() { return coords_; }

 private:
  std::unordered_map<std::array<double, 3>, int, PointHash> index_;
  std::vector<double> coords_;
};

std::string str(std::string_view s) { return std::string(s); }

ReadResult finish(VertexMerger& merger, std::vector<int> simplices) {
  ReadResult result;
  const int simplex_dim = simplices.empty() ? 0 : 2;
  result.mesh = assemble(std::move(merger.coords()), 3, std::move(simplices), simplex_dim);
  return result;
}

ReadResult read_binary(const std::string& path, const std::string& bytes, uint32_t count) {
  VertexMerger merger;
  std::vector<int> simplices;
  simplices.reserve(size_t(count) * 3);
  for (uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + 84 + size_t(t) * 50;
    for (int corner = 0; corner < 3; ++corner) {
      std::array<double, 3> p;
      for (int c = 0; c < 3; ++c) {
        uint32_t bits;
        std::memcpy(&bits, record + 12 + 12 * corner + 4 * c, 4);
        if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
        float value;
        std::memcpy(&value, &bits, 4);
        if (!std::isfinite(value))
          throw InputError(path, 0,
                           "triangle " + std::to_string(t) + ": " +
                               (std::isnan(value) ? "NaN coordinate" : "infinite coordinate"));
        p[size_t(c)] = double(value);
      }
      simplices.push_back(merger.add(p));
    }
  }
  return finish(merger, std::move(simplices));
}

ReadResult read_ascii(const std::string& path, const std::string& text) {
  TextCursor cur(text, 0);
  VertexMerger merger;
  std::vector<int> simplices;
  std::string_view token;
  auto expect = [&](const char* word) {
    if (!cur.next_token(token)) throw InputError(path, cur.line(), std::string("file ends before '") + word + "'");
    if (token != word)
      throw InputError(path, cur.line(), std::string("expected '") + word + "', got '" + str(token) + "'");
  };
  bool any_solid = false;
  while (cur.next_token(token)) {
    if (token != "solid")
      throw InputError(path, cur.line(), "expected 'solid', got '" + str(token) + "'");
    any_solid = true;
    cur.consume_line();  // the solid's name
    for (;;) {
      if (!cur.next_token(token)) throw InputError(path, cur.line(), "file ends before 'endsolid'");
      if (token == "endsolid") {
        cur.consume_line();
        break;
      }
      if (token != "facet")
        throw InputError(path, cur.line(), "expected 'facet' or 'endsolid', got '" + str(token) + "'");
      expect("normal");
      for (int c = 0; c < 3; ++c) {
        if (!cur.next_token(token)) throw InputError(path, cur.line(), "file ends inside a facet normal");
        parse_number(token, path, cur.line());
      }
      expect("outer");
      expect("loop");
      int corners = 0;
      for (;;) {
        if (!cur.next_token(token)) throw InputError(path, cur.line(), "file ends before 'endloop'");
        if (token == "endloop") break;
        if (token != "vertex")
          throw InputError(path, cur.line(), "expected 'vertex' or 'endloop', got '" + str(token) + "'");
        if (corners == 3)
          throw InputError(path, cur.line(), "facet with more than 3 vertices: only triangles are supported");
        std::array<double, 3> p;
        for (int c = 0; c < 3; ++c) {
          if (!cur.next_token(token)) throw InputError(path, cur.line(), "file ends inside a vertex");
          p[size_t(c)] = parse_finite(token, path, cur.line(), "coordinate");
        }
        simplices.push_back(merger.add(p));
        ++corners;
      }
      if (corners != 3)
        throw InputError(path, cur.line(), "expected 3 vertices in the facet, got " + std::to_string(corners));
      expect("endfacet");
    }
  }
  if (!any_solid) throw InputError(path, 0, "empty file");
  return finish(merger, std::move(simplices));
}

}  // namespace

ReadResult read_stl(const std::string& path, const std::string& bytes) {
  if (bytes.size() >= 84) {
    uint32_t count;
    std::memcpy(&count, bytes.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
    if (bytes.size() == 84 + 50 * uint64_t(count)) return read_binary(path, bytes, count);
  }
  // ASCII files start with "solid"; anything else is a (damaged) binary file.
  size_t start = 0;
  while (start < bytes.size() && std::strchr(" \t\r\n", bytes[start]) && bytes[start] != 0) ++start;
  const bool ascii = bytes.compare(start, 5, "solid") == 0 &&
                     std::memchr(bytes.data(), 0, std::min<size_t>(bytes.size(), 84)) == nullptr;
  if (ascii) return read_ascii(path, bytes);
  if (bytes.size() < 84) throw InputError(path, 0, "file too short for a binary STL (" + std::to_string(bytes.size()) + " bytes)");
  uint32_t count;
  std::memcpy(&count, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
  const uint64_t expected = 84 + 50 * uint64_t(count);
  if (bytes.size() < expected)
    throw InputError(path, 0,
                     "file ends before the " + std::to_string(count) + " triangles announced (binary STL of " +
                         std::to_string(bytes.size()) + " bytes, " + std::to_string(expected) + " expected)");
  throw InputError(path, 0,
                   "binary STL announces " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                       " bytes) but the file has " + std::to_string(bytes.size()) + " bytes");
}

}  // namespace io_detail
}  // namespace hot
