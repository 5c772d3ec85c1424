// Stereolithography .stl (read only), ASCII or binary.
//
// A file is binary when its size is exactly 84 + 50 * (the triangle count stored at byte 80), or when it is
// several such blocks one after the other (Gmsh's binary STL with one solid per surface); otherwise it must be
// ASCII ("solid ... facet normal ... outer loop vertex x y z (x3) endloop endfacet ... endsolid", possibly
// several solids one after the other). With several solids (or blocks), each triangle's ref (Mesh::simplex_refs)
// is the number of its solid, from 1: the patches of a surface domain. Corners with exactly the same coordinates
// (compared as doubles, so 0 and -0 are the same) are merged into one vertex, in order of first appearance. Triangles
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

// The mesh of the merged corners; with several solids, each triangle's ref is its solid's number (from 1).
ReadResult finish(VertexMerger& merger, std::vector<int> simplices, std::vector<int> solid_of) {
  ReadResult result;
  const int simplex_dim = simplices.empty() ? 0 : 2;
  result.mesh = assemble(std::move(merger.coords()), 3, std::move(simplices), simplex_dim);
  if (!solid_of.empty() && solid_of.back() > 1) result.mesh.simplex_refs = std::move(solid_of);
  return result;
}

// The triangle counts of binary STL blocks filling the file exactly: one block, or (Gmsh's binary STL with one
// solid per surface) several complete blocks one after the other, each with its own header; empty otherwise.
std::vector<uint32_t> binary_blocks(const std::string& bytes) {
  std::vector<uint32_t> counts;
  uint64_t at = 0;
  while (at + 84 <= bytes.size()) {
    uint32_t count;
    std::memcpy(&count, bytes.data() + at + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = __builtin_bswap32(count);
    at += 84 + 50 * uint64_t(count);
    counts.push_back(count);
  }
  if (at != bytes.size()) counts.clear();
  return counts;
}

ReadResult read_binary(const std::string& path, const std::string& bytes, const std::vector<uint32_t>& blocks) {
  VertexMerger merger;
  std::vector<int> simplices, solid_of;
  uint64_t total = 0;
  for (uint32_t c : blocks) total += c;
  simplices.reserve(size_t(total) * 3);
  uint64_t block_start = 0;
  uint32_t t = 0;  // the triangle's number in the file
  for (size_t b = 0; b < blocks.size(); ++b, block_start += 84 + 50 * uint64_t(blocks[b - 1]))
    for (uint32_t k = 0; k < blocks[b]; ++k, ++t) {
      const char* record = bytes.data() + block_start + 84 + size_t(k) * 50;
      solid_of.push_back(int(b) + 1);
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
  return finish(merger, std::move(simplices), std::move(solid_of));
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
  int solids = 0;
  std::vector<int> solid_of;
  while (cur.next_token(token)) {
    if (token != "solid") throw InputError(path, cur.line(), "expected 'solid', got '" + str(token) + "'");
    ++solids;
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
      solid_of.push_back(solids);
    }
  }
  if (solids == 0) throw InputError(path, 0, "empty file");
  return finish(merger, std::move(simplices), std::move(solid_of));
}

}  // namespace

ReadResult read_stl(const std::string& path, const std::string& bytes) {
  if (const std::vector<uint32_t> blocks = binary_blocks(bytes); !blocks.empty())
    return read_binary(path, bytes, blocks);
  // ASCII files start with "solid"; anything else is a (damaged) binary file.
  size_t start = 0;
  while (start < bytes.size() && std::strchr(" \t\r\n", bytes[start]) && bytes[start] != 0) ++start;
  const bool ascii = bytes.compare(start, 5, "solid") == 0 &&
                     std::memchr(bytes.data(), 0, std::min<size_t>(bytes.size(), 84)) == nullptr;
  if (ascii) return read_ascii(path, bytes);
  if (bytes.size() < 84)
    throw InputError(path, 0, "file too short for a binary STL (" + std::to_string(bytes.size()) + " bytes)");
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
