// `hot stats` and `hot convert` on whatever parsed: the first byte chooses the reader (.mesh, .off, .obj,
// .ply, .stl, .node + .ele split at the first NUL) and the options, the rest is the file. A mesh that
// validate_mesh accepts goes through mesh_stats (HOT_{2,2}, optionally HOT_{1,1} and the DEC metrics), its
// JSON and table, the VTU quality fields and every writer; what .mesh and .node/.ele write must read back
// bitwise the same. hot::Error (GeometryError, a refused write) is an answer; anything else is a finding.
#include <tbb/global_control.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_check.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/stats.hpp"

namespace {

void expect_same(const hot::Mesh& a, const hot::Mesh& b, const char* format) {
  if (a.dim != b.dim || a.ambient_dim != b.ambient_dim || a.simplices != b.simplices ||
      a.positions.size() != b.positions.size() ||
      std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(double)) != 0)
    hot_fuzz::fail(std::string("round trip through ") + format + " changed the mesh");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One thread: the same input always runs the same way (and TBB's workers do not outlive an input).
  static tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  if (size < 1) return 0;
  static const char* const kFiles[] = {"fuzz.mesh", "fuzz.off", "fuzz.obj", "fuzz.ply", "fuzz.stl", "fuzz.node"};
  const unsigned selector = data[0];
  const std::string file = kFiles[selector % 6];
  const bool hot11 = (selector / 6) % 2 != 0, dec = (selector / 12) % 2 != 0;
  const std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);

  hot::Mesh mesh;
  try {
    if (selector % 6 == 5) {
      const size_t split = bytes.find('\0');
      const std::string node = bytes.substr(0, split);
      const std::string ele = split == std::string::npos ? std::string() : bytes.substr(split + 1);
      mesh =
          hot::io_detail::parse_tetgen("fuzz.node", node, "fuzz.ele", split == std::string::npos ? nullptr : &ele).mesh;
    } else {
      mesh = hot::io_detail::read_mesh_bytes(file, bytes).mesh;
    }
  } catch (const hot::InputError&) {
    return 0;  // the reader harnesses check the errors
  }
  if (mesh.weights.empty()) mesh.weights.assign(size_t(mesh.num_vertices()), 0.0);
  if (!hot::mesh_problem(mesh).empty()) return 0;  // hot stats stops at validate_mesh
  // Keep an input's run short: the sizes hot stats takes in milliseconds, not the big meshes.
  // (HOT_{1,1} in 3D and the DEC metrics' condition numbers cost ~100x more per simplex than HOT_{2,2})
  if (mesh.num_simplices() > 2000 || (hot11 && mesh.num_simplices() > 100) || (dec && mesh.num_simplices() > 64))
    return 0;

  try {
    hot::StatsOptions so;
    so.hot11 = hot11;
    so.dec_metrics = dec;
    const hot::MeshStats st = hot::mesh_stats(mesh, so);
    (void)hot::to_json(st).dump(2);
    (void)hot::to_table(st, file);
    const hot::CellFields fields = hot::simplex_quality_fields(mesh);
    for (const auto& [name, values] : fields)
      if (values.size() != size_t(mesh.num_simplices())) hot_fuzz::fail("cell field " + name + " has the wrong size");
    hot::io_detail::check_writable("out.vtu", mesh);
    for (const auto enc :
         {hot::io_detail::VtuEncoding::ascii, hot::io_detail::VtuEncoding::base64, hot::io_detail::VtuEncoding::zlib})
      (void)hot::io_detail::format_vtu("out.vtu", mesh, fields, enc);
    expect_same(mesh, hot::io_detail::read_medit("out.mesh", hot::io_detail::format_medit(mesh)).mesh, ".mesh");
    const std::string node = hot::io_detail::format_node(mesh), ele = hot::io_detail::format_ele(mesh);
    const hot::io_detail::ReadResult tetgen = hot::io_detail::parse_tetgen("out.node", node, "out.ele", &ele);
    expect_same(mesh, tetgen.mesh, ".node/.ele");
    if (tetgen.mesh.weights != mesh.weights) hot_fuzz::fail("round trip through .node changed the weights");
    if (mesh.dim == 2)
      expect_same(mesh, hot::io_detail::read_off("out.off", hot::io_detail::format_off(mesh)).mesh, ".off");
  } catch (const hot::Error&) {
  }
  return 0;
}
