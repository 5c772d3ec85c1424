#pragma once
// VtuWriter: a VTK XML UnstructuredGrid (.vtu) document built in memory (internal to hot::core; the mesh
// writer and the dual export use it).
//
//   io_detail::VtuWriter vtu(io_detail::VtuEncoding::zlib);
//   vtu.set_points(mesh.positions, mesh.ambient_dim);          // padded to 3 components
//   vtu.add_cells(VtuWriter::kTetra, mesh.simplices, 4);       // or add_cell / add_polygon / add_polyhedron
//   vtu.add_point_data("weight", weights);                     // double, int32, int64; any component count
//   vtu.add_cell_data("ref", refs);
//   write_file_atomically(path, vtu.document());
//
// Encodings (every DataArray of a document uses the same one):
//   ascii   format="ascii"; doubles in the shortest text that reads back as the same value (std::to_chars).
//   base64  format="binary", inline: base64 of [UInt64 byte count][little-endian values] (header_type="UInt64").
//   zlib    format="binary", inline, compressor="vtkZLibDataCompressor": the values cut into 32 KiB blocks, each
//           deflated (zlib, level 1: the fastest); base64 of the UInt64 header [blocks, block size, last block size,
//           compressed size of each block], then base64 of the compressed blocks (VTK's layout).
// base64 is hand-written (RFC 4648, ~30 lines: too small to be worth a dependency); zlib is Debian's.
//
// Cells: connectivity and offsets as Int32 when every value fits (Int64 otherwise), types as UInt8. A polyhedron
// (VTK_POLYHEDRON, 42) also has its faces: the document then carries the `faces` array (per polyhedron: face count,
// then each face as its point count and point ids) and `faceoffsets` (per cell: the end of its run in `faces`, -1 for
// other cells), the layout every VTK 9 reader and ParaView read; its connectivity lists its distinct points, in first
// use order.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hot::io_detail {

enum class VtuEncoding { ascii, base64, zlib };

// "ascii" | "base64" | "zlib"
const char* to_string(VtuEncoding encoding);

// RFC 4648 base64 (with '=' padding) of `bytes`, appended to `out`.
void append_base64(std::string& out, std::span<const unsigned char> bytes);

class VtuWriter {
 public:
  // VTK cell types used by hot
  static constexpr std::uint8_t kVertex = 1, kLine = 3, kTriangle = 5, kPolygon = 7, kTetra = 10, kPolyhedron = 42;

  explicit VtuWriter(VtuEncoding encoding = VtuEncoding::ascii) : encoding_(encoding) {}

  // Points: n * dim coordinates (dim 1..3), stored with 3 components (the missing ones 0).
  void set_points(std::span<const double> coordinates, int dim);
  int num_points() const { return int(points_.size() / 3); }
  int num_cells() const { return int(types_.size()); }

  // `count` cells of one type, `per` point ids each, from a flat array (a mesh's simplices).
  void add_cells(std::uint8_t type, std::span<const int> ids, int per);
  // One cell of any type but a polyhedron.
  void add_cell(std::uint8_t type, std::span<const std::int64_t> ids);
  void add_polygon(std::span<const std::int64_t> ids) { add_cell(kPolygon, ids); }
  // A polyhedron given by its faces (each a cycle of point ids, outward by convention).
  void add_polyhedron(std::span<const std::vector<std::int64_t>> faces);

  // Data arrays: one tuple of `components` values per point (per cell). Sizes are checked by document().
  void add_point_data(std::string name, std::vector<double> values, int components = 1);
  void add_point_data(std::string name, std::vector<std::int32_t> values, int components = 1);
  void add_point_data(std::string name, std::vector<std::int64_t> values, int components = 1);
  void add_cell_data(std::string name, std::vector<double> values, int components = 1);
  void add_cell_data(std::string name, std::vector<std::int32_t> values, int components = 1);
  void add_cell_data(std::string name, std::vector<std::int64_t> values, int components = 1);

  // The whole .vtu file. Throws hot::Error("<context>: ...") when an array does not have one tuple per point
  // (per cell), a name is empty or given twice, or a cell refers to a point that does not exist.
  std::string document(const std::string& context = "vtu") const;

 private:
  enum class Type { float64, int32, int64, uint8 };
  struct Array {
    std::string name;
    Type type = Type::float64;
    int components = 1;
    std::vector<double> f64;
    std::vector<std::int32_t> i32;
    std::vector<std::int64_t> i64;
    size_t size() const { return f64.size() + i32.size() + i64.size(); }
  };
  void append_array(std::string& out, const char* indent, const std::string& name, Type type, int components,
                    const void* data, size_t count) const;
  void append_arrays(std::string& out, const std::vector<Array>& arrays, size_t tuples, const char* where,
                     const std::string& context) const;

  VtuEncoding encoding_;
  std::vector<double> points_;
  std::vector<std::int64_t> connectivity_, offsets_;
  std::vector<std::uint8_t> types_;
  std::vector<std::int64_t> faces_, face_offsets_;  // face_offsets_ empty while there is no polyhedron
  std::vector<Array> point_data_, cell_data_;
};

}  // namespace hot::io_detail
