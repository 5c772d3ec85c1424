// Mesh formats that carry everything: Medit refs and boundary faces, Gmsh .msh (4.1 / 2.2, ASCII / binary),
// VTU (ASCII / base64 / zlib, read and written, VtuWriter's polyhedra), isolated vertices, and the checks
// against the reference tools (gmsh, meshio, VTK's own reader) when they are installed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"
#include "io_internal.hpp"
#include "vtu_writer.hpp"

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using hot::Mesh;

// Two tets sharing a face, with refs, the 6 outer triangles as boundary faces (two refs), an isolated vertex.
Mesh tagged_tets() {
  Mesh m;
  m.dim = 3;
  m.ambient_dim = 3;
  m.positions = {0.0, 0.0, 0.0,  1.0 / 3.0, 0.0, 1e-12, 0.0, std::sqrt(2.0), 0.0, 0.0, 0.0, std::numbers::pi,
                 0.2, 0.2, -0.7, 5.0,       5.0, 5.0};
  m.weights = {0.0, 1e-3 / 3.0, -2.0, 1e10 / 7.0, 0.125, 0.75};
  m.simplices = {0, 1, 2, 3, 0, 2, 1, 4};
  m.vertex_refs = {1, 0, 2, 3, 0, 9};
  m.simplex_refs = {10, 20};
  m.boundary_faces = {1, 2, 3, 0, 3, 2, 0, 1, 3, 0, 1, 4, 1, 2, 4, 2, 0, 4};
  m.boundary_face_refs = {1, 1, 1, 2, 2, 2};
  return m;
}

// A square of 4 triangles with 4 boundary edges and an isolated vertex.
Mesh tagged_square() {
  Mesh m;
  m.dim = 2;
  m.ambient_dim = 2;
  m.positions = {0.1, -0.0, 1.0 / 3.0, 1e-300, std::nextafter(1.0, 2.0), 2.0 / 3.0, -7.25e-5, 1.0, 0.4, 0.3, 9.0, 9.0};
  m.weights = {0.1, -1.0 / 3.0, 5e-324, 2.5, std::sqrt(2.0) * 1e-17, 0.0};
  m.simplices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  m.vertex_refs = {0, 0, 0, 0, 0, 0};
  m.simplex_refs = {1, 1, 2, 1};
  m.boundary_faces = {0, 1, 1, 2, 2, 3, 3, 0};
  m.boundary_face_refs = {5, 6, 7, 8};
  return m;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Everything a lossless format carries. Vertex refs that are all 0 may come back empty (and the other way).
void expect_same(const Mesh& e, const Mesh& a, bool with_boundary = true) {
  EXPECT_EQ(e.dim, a.dim);
  EXPECT_EQ(e.ambient_dim, a.ambient_dim);
  EXPECT_TRUE(bitwise_equal(e.positions, a.positions)) << "positions differ";
  EXPECT_TRUE(bitwise_equal(e.weights, a.weights)) << "weights differ";
  EXPECT_EQ(e.simplices, a.simplices);
  EXPECT_EQ(e.simplex_refs, a.simplex_refs);
  auto refs = [](const Mesh& m) {
    return m.vertex_refs.empty() ? std::vector<int>(size_t(m.num_vertices()), 0) : m.vertex_refs;
  };
  EXPECT_EQ(refs(e), refs(a));
  if (with_boundary) {
    EXPECT_EQ(e.boundary_faces, a.boundary_faces);
    EXPECT_EQ(e.boundary_face_refs, a.boundary_face_refs);
  }
}

class Formats : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    dir_ = fs::temp_directory_path() /
           ("hot_formats_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  void expect_read_error(const std::string& file, const std::string& needle) {
    try {
      hot::read_mesh(file);
      ADD_FAILURE() << "no error reading " << file;
    } catch (const hot::InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(file, 0), 0u) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  }
  fs::path dir_;
};

// ---- Medit ----------------------------------------------------------------------------------------------

TEST_F(Formats, MeditKeepsRefsBoundaryFacesAndIsolatedVertices) {
  for (const Mesh& m : {tagged_tets(), tagged_square()}) {
    hot::write_mesh(path("a.mesh"), m);
    const Mesh r = hot::read_mesh(path("a.mesh"));
    expect_same(m, r);
    hot::write_mesh(path("b.mesh"), r);
    EXPECT_EQ(slurp(path("a.mesh")), slurp(path("b.mesh")));
  }
}

TEST_F(Formats, MeditWithoutRefsReadsZerosAndTetMeshEdgesAreDropped) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 7\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                              "Edges\n1\n1 2 3\nTriangles\n1\n1 2 3\nTetrahedra\n1\n1 2 3 4 42\nEnd\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.vertex_refs, (std::vector<int>{7, 0, 0, 0}));
  EXPECT_EQ(m.simplex_refs, (std::vector<int>{42}));
  EXPECT_EQ(m.boundary_faces, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.boundary_face_refs, (std::vector<int>{0}));
  const std::string g = write("b.mesh",
                              "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                              "Triangles\n1\n1 2 3 99999999999\nEnd\n");
  expect_read_error(g, "reference 99999999999 out of range");
}

TEST_F(Formats, MeshProblemChecksTheOptionalFields) {
  Mesh m = tagged_tets();
  EXPECT_EQ(hot::mesh_problem(m), "");
  m.simplex_refs.push_back(1);
  EXPECT_NE(hot::mesh_problem(m).find("simplex refs"), std::string::npos);
  m = tagged_tets();
  m.vertex_refs.pop_back();
  EXPECT_NE(hot::mesh_problem(m).find("vertex refs"), std::string::npos);
  m = tagged_tets();
  m.boundary_faces.back() = 6;
  EXPECT_NE(hot::mesh_problem(m).find("boundary face 5 refers to vertex 6"), std::string::npos);
  m = tagged_tets();
  m.boundary_faces.pop_back();
  EXPECT_NE(hot::mesh_problem(m).find("multiple"), std::string::npos);
  EXPECT_THROW(hot::write_mesh(path("x.msh"), m), hot::Error);
}

TEST_F(Formats, PermuteVerticesMovesRefsAndRenumbersFaces) {
  const Mesh m = tagged_tets();
  const std::vector<int> order = {5, 4, 3, 2, 1, 0};
  const Mesh p = hot::permute_vertices(m, order);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(p.vertex_refs[size_t(i)], m.vertex_refs[size_t(order[size_t(i)])]);
    EXPECT_EQ(p.weights[size_t(i)], m.weights[size_t(order[size_t(i)])]);
  }
  EXPECT_EQ(p.simplices[0], 5);
  EXPECT_EQ(p.boundary_faces[0], 4);
  EXPECT_EQ(hot::mesh_problem(p), "");
}

// ---- Gmsh .msh ------------------------------------------------------------------------------------------

struct MshVariant {
  const char* version;
  hot::Encoding encoding;
};
const MshVariant kMshVariants[] = {{"4.1", hot::Encoding::ascii},
                                   {"4.1", hot::Encoding::binary},
                                   {"2.2", hot::Encoding::ascii},
                                   {"2.2", hot::Encoding::binary}};

TEST_F(Formats, MshRoundTripsAreBitwiseAndValueExactInEveryVariant) {
  for (const MshVariant& v : kMshVariants)
    for (const Mesh& m : {tagged_tets(), tagged_square()}) {
      SCOPED_TRACE(std::string(v.version) + (v.encoding == hot::Encoding::binary ? " binary" : " ascii") +
                   (m.dim == 3 ? " tets" : " triangles"));
      hot::WriteOptions wo;
      wo.encoding = v.encoding;
      wo.msh_version = v.version;
      hot::write_mesh(path("a.msh"), m, {}, wo);
      const Mesh r = hot::read_mesh(path("a.msh"));
      expect_same(m, r);
      hot::write_mesh(path("b.msh"), r, {}, wo);
      EXPECT_EQ(slurp(path("a.msh")), slurp(path("b.msh")));
      EXPECT_FALSE(fs::exists(path("a.sol")));  // the weights are inside
    }
}

TEST_F(Formats, MshWithoutRefsOrBoundaryAndASurface) {
  Mesh s;
  s.dim = 2;
  s.ambient_dim = 3;
  s.positions = {0, 0, 0.1, 1, 0, 1.0 / 3.0, 0, 1, -0.0, 0.25, 0.25, std::exp(1.0)};
  s.weights = {1.0 / 7.0, 0, -1e-200, 3};
  s.simplices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
  for (const MshVariant& v : kMshVariants) {
    hot::WriteOptions wo;
    wo.encoding = v.encoding;
    wo.msh_version = v.version;
    hot::write_mesh(path("s.msh"), s, {}, wo);
    const Mesh r = hot::read_mesh(path("s.msh"));
    EXPECT_EQ(r.dim, 2);
    EXPECT_EQ(r.ambient_dim, 3);
    EXPECT_TRUE(bitwise_equal(s.positions, r.positions));
    EXPECT_TRUE(bitwise_equal(s.weights, r.weights));
    EXPECT_EQ(s.simplices, r.simplices);
    EXPECT_EQ(r.simplex_refs, (std::vector<int>{0, 0, 0, 0}));
    EXPECT_TRUE(r.boundary_faces.empty());
  }
  EXPECT_THROW(hot::write_mesh(path("z.msh"), s, {}, hot::WriteOptions{hot::Encoding::compressed, "4.1"}), hot::Error);
  EXPECT_THROW(hot::write_mesh(path("z.msh"), s, {}, hot::WriteOptions{hot::Encoding::ascii, "3.0"}), hot::Error);
}

TEST_F(Formats, MshNonContiguousNodeTagsPhysicalTagsAndSkippedElements) {
  // 2.2: tags 10, 20, 30, 1000000; a point element and lines are skipped next to tetrahedra
  const std::string f22 =
      write("a.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 7 \"solid\"\n$EndPhysicalNames\n"
            "$Nodes\n4\n10 0 0 0\n20 1 0 0\n30 0 1 0\n1000000 0 0 1\n$EndNodes\n"
            "$Elements\n4\n1 15 2 0 1 10\n2 1 2 0 1 10 20\n3 2 2 3 1 10 20 30\n4 4 2 7 1 10 20 30 1000000\n"
            "$EndElements\n");
  Mesh m = hot::read_mesh(f22);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.simplex_refs, (std::vector<int>{7}));
  EXPECT_EQ(m.boundary_faces, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.boundary_face_refs, (std::vector<int>{3}));
  EXPECT_EQ(m.weights, (std::vector<double>{0, 0, 0, 0}));
  // 4.1: physical tags through $Entities, parametric nodes, two node blocks
  const std::string f41 =
      write("b.msh",
            "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 1 1\n"
            "4 0 0 0 1 1 0 1 5 0\n9 0 0 0 1 1 1 2 8 6 0\n$EndEntities\n"
            "$Nodes\n2 4 3 40\n2 4 1 3\n3\n7\n40\n0 0 0 0.5 0.5\n1 0 0 0 0\n0 1 0 1 1\n3 9 0 1\n5\n0 0 1\n$EndNodes\n"
            "$Elements\n2 2 1 2\n2 4 2 1\n1 3 7 40\n3 9 4 1\n2 3 7 40 5\n$EndElements\n"
            "$NodeData\n1\n\"weight\"\n1\n0.0\n3\n0\n1\n2\n7 0.25\n5 -1\n$EndNodeData\n");
  m = hot::read_mesh(f41);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.simplex_refs, (std::vector<int>{8}));
  EXPECT_EQ(m.boundary_face_refs, (std::vector<int>{5}));
  EXPECT_EQ(m.weights, (std::vector<double>{0, 0.25, 0, -1}));
  EXPECT_EQ(m.point(1)[0], 1.0);
}

TEST_F(Formats, MshErrorsNameFileAndLine) {
  const std::string head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  expect_read_error(write("a.msh", "$MeshFormat\n4.0 0 8\n$EndMeshFormat\n"),
                    "a.msh:2: MSH version 4.0 is not supported");
  expect_read_error(write("b.msh", head + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n$EndNodes\n"), "b.msh:8: $Nodes ends early");
  expect_read_error(
      write("c.msh",
            head + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 3 2 0 1 1 2 3 4\n$EndElements\n"),
      "c.msh:12: element type 3 (quadrangle) is not supported");
  expect_read_error(
      write("d.msh",
            head + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 9\n$EndElements\n"),
      "d.msh:12: node tag 9 is not defined in $Nodes");
  expect_read_error(write("e.msh", head + "$Nodes\n500000000\n1 0 0 0\n$EndNodes\n"),
                    "e.msh:5: declares 500000000 node");
  expect_read_error(write("f.msh", head + "$Nodes\n2\n1 0 0 0\n1 1 0 0\n$EndNodes\n"), "node tag 1 defined twice");
  expect_read_error(write("g.msh", "$Nodes\n1\n1 0 0 0\n$EndNodes\n"), "g.msh:1: expected $MeshFormat first");
  expect_read_error(write("h.msh", head + "$Nodes\n1\n1 nan 0 0\n$EndNodes\n"), "h.msh:6: NaN coordinate");
  expect_read_error(write("i.msh", head + "$Elements\n0\n$EndElements\n"), "i.msh:4: $Elements before $Nodes");
  expect_read_error(write("j.msh", head + "$Comments\nhello\n"), "no $EndComments after $Comments");
  // binary: cut anywhere, never a crash
  Mesh m = tagged_tets();
  for (const MshVariant& v : kMshVariants) {
    hot::WriteOptions wo;
    wo.encoding = v.encoding;
    wo.msh_version = v.version;
    hot::write_mesh(path("k.msh"), m, {}, wo);
    const std::string bytes = slurp(path("k.msh"));
    for (size_t cut = 1; cut + 1 < bytes.size(); cut += 7) {
      write("cut.msh", bytes.substr(0, cut));
      try {
        hot::read_mesh(path("cut.msh"));
      } catch (const hot::InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path("cut.msh"), 0), 0u) << e.what();
      }
    }
  }
}

// ---- VTU ------------------------------------------------------------------------------------------------

TEST_F(Formats, VtuRoundTripsInEveryEncoding) {
  for (hot::Encoding enc : {hot::Encoding::ascii, hot::Encoding::binary, hot::Encoding::compressed})
    for (const Mesh& m : {tagged_tets(), tagged_square()}) {
      hot::WriteOptions wo;
      wo.encoding = enc;
      hot::write_mesh(path("a.vtu"), m, {{"quality", std::vector<double>(size_t(m.num_simplices()), 1.0 / 3.0)}}, wo);
      const Mesh r = hot::read_mesh(path("a.vtu"));
      expect_same(m, r, /*with_boundary=*/false);  // a .vtu written by hot holds the top simplices only
      EXPECT_TRUE(r.boundary_faces.empty());
      hot::write_mesh(path("b.vtu"), r, {{"quality", std::vector<double>(size_t(m.num_simplices()), 1.0 / 3.0)}}, wo);
      EXPECT_EQ(slurp(path("a.vtu")), slurp(path("b.vtu")));
    }
}

TEST_F(Formats, VtuDefaultIsAsciiForSmallMeshes) {
  hot::write_mesh(path("a.vtu"), tagged_tets());
  EXPECT_NE(slurp(path("a.vtu")).find("format=\"ascii\""), std::string::npos);
  hot::write_mesh(path("b.vtu"), tagged_tets(), {}, hot::WriteOptions{hot::Encoding::compressed, "4.1"});
  const std::string z = slurp(path("b.vtu"));
  EXPECT_NE(z.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_EQ(z.find("format=\"ascii\""), std::string::npos);
}

// VTK 9.1 writes appended raw data by default (vtkXMLUnstructuredGridWriter), with UInt32 headers in old files.
TEST_F(Formats, VtuAppendedRawAndUInt32HeadersAndFloat32) {
  // one triangle: points Float32, connectivity Int32, appended raw, UInt32 headers, uncompressed
  std::string data;
  auto u32 = [&](std::uint32_t v) { data.append(reinterpret_cast<const char*>(&v), 4); };
  auto f32 = [&](float v) { data.append(reinterpret_cast<const char*>(&v), 4); };
  auto i32 = [&](std::int32_t v) { data.append(reinterpret_cast<const char*>(&v), 4); };
  const size_t points_at = data.size();
  u32(36);
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) f32(v);
  const size_t conn_at = data.size();
  u32(12);
  for (int v : {0, 1, 2}) i32(v);
  const size_t off_at = data.size();
  u32(4);
  i32(3);
  const size_t types_at = data.size();
  u32(1);
  data += char(5);
  const std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<UnstructuredGrid><Piece NumberOfPoints=\"3\" NumberOfCells=\"1\"><PointData></PointData><CellData></CellData>\n"
      "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"appended\" offset=\"" +
      std::to_string(points_at) +
      "\"/></Points>\n<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"" +
      std::to_string(conn_at) + "\"/>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"" +
      std::to_string(off_at) + "\"/>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" +
      std::to_string(types_at) + "\"/></Cells></Piece></UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_" + data +
      "\n</AppendedData>\n</VTKFile>\n";
  const Mesh m = hot::read_mesh(write("raw.vtu", xml));
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 2);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(m.positions, (std::vector<double>{0, 0, 1, 0, 0, 1}));
}

TEST_F(Formats, VtuErrors) {
  hot::write_mesh(path("ok.vtu"), tagged_tets(), {}, hot::WriteOptions{hot::Encoding::compressed, "4.1"});
  const std::string z = slurp(path("ok.vtu"));
  for (size_t cut = 1; cut + 1 < z.size(); cut += 11) {
    write("cut.vtu", z.substr(0, cut));
    try {
      hot::read_mesh(path("cut.vtu"));
    } catch (const hot::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path("cut.vtu"), 0), 0u) << e.what();
    }
  }
  hot::write_mesh(path("a.vtu"), tagged_tets(), {}, hot::WriteOptions{hot::Encoding::ascii, "4.1"});
  std::string a = slurp(path("a.vtu"));
  a.replace(a.find("NumberOfPoints=\"6\""), 18, "NumberOfPoints=\"7\"");
  expect_read_error(write("b.vtu", a), "6 values, expected 7");
  a = slurp(path("a.vtu"));
  a.replace(a.find(">\n          10 10"), 17, ">\n          12 10");
  expect_read_error(write("c.vtu", a), "VTK cell type 12");
  expect_read_error(write("d.vtu", "<VTKFile type=\"PolyData\">"), "d.vtu:1: VTKFile of type 'PolyData'");
  expect_read_error(write("e.vtu", "hello"), "no <VTKFile>");
}

// ---- VtuWriter --------------------------------------------------------------------------------------------

TEST_F(Formats, VtuWriterPolyhedronAndPolygonCells) {
  using hot::io_detail::VtuWriter;
  // a unit cube as one polyhedron, plus a square polygon and a triangle
  const std::vector<double> pts = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  VtuWriter w(hot::io_detail::VtuEncoding::ascii);
  w.set_points(pts, 3);
  const std::vector<std::vector<std::int64_t>> faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                        {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  w.add_polygon(std::vector<std::int64_t>{0, 1, 2, 3});
  w.add_polyhedron(faces);
  w.add_cell(VtuWriter::kTriangle, std::vector<std::int64_t>{4, 5, 6});
  w.add_cell_data("id", std::vector<std::int64_t>{7, 8, 9});
  w.add_point_data("x", std::vector<std::int32_t>(8, 1));
  const std::string doc = w.document();
  EXPECT_NE(doc.find("Name=\"faces\""), std::string::npos);
  EXPECT_NE(doc.find("Name=\"faceoffsets\""), std::string::npos);
  EXPECT_NE(doc.find("-1 31 -1"), std::string::npos) << doc;
  w.add_cell_data("bad", std::vector<double>{1.0});
  EXPECT_THROW(w.document(), hot::Error);
}

// ---- the reference tools --------------------------------------------------------------------------------

// /usr/bin/python3 (Debian's, with python3-vtk9 / python3-meshio / python3-gmsh), else python3.
std::string python() {
  for (const char* p : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(p) + " -c 'import sys' >/dev/null 2>&1").c_str()) == 0) return p;
  return "";
}
bool python_has(const std::string& module) {
  const std::string py = python();
  return !py.empty() && std::system((py + " -c 'import " + module + "' >/dev/null 2>&1").c_str()) == 0;
}
int run(const std::string& command) { return std::system(command.c_str()); }

TEST_F(Formats, VtkReadsEveryVtuWeWriteWithTheSameArrays) {
  if (!python_has("vtk")) GTEST_SKIP() << "python3 -c 'import vtk' fails (Debian python3-vtk9): VTK check skipped";
  using hot::io_detail::VtuWriter;
  std::vector<std::string> files;
  for (hot::Encoding enc : {hot::Encoding::ascii, hot::Encoding::binary, hot::Encoding::compressed})
    for (const Mesh& m : {tagged_tets(), tagged_square()}) {
      const std::string name = std::string(m.dim == 3 ? "t" : "s") + std::to_string(int(enc)) + ".vtu";
      hot::write_mesh(path(name), m, {{"quality", std::vector<double>(size_t(m.num_simplices()), 1.0 / 3.0)}},
                      hot::WriteOptions{enc, "4.1"});
      files.push_back(name);
    }
  for (auto enc :
       {hot::io_detail::VtuEncoding::ascii, hot::io_detail::VtuEncoding::base64, hot::io_detail::VtuEncoding::zlib}) {
    VtuWriter w(enc);
    const std::vector<double> pts = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    w.set_points(pts, 3);
    w.add_polyhedron(std::vector<std::vector<std::int64_t>>{
        {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
    w.add_polygon(std::vector<std::int64_t>{0, 1, 2, 3});
    w.add_cell_data("volume", std::vector<double>{1.0, 1.0 / 3.0});
    w.add_point_data("id", std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7});
    const std::string name = std::string("poly_") + hot::io_detail::to_string(enc) + ".vtu";
    hot::write_file_atomically(path(name), w.document());
    files.push_back(name);
  }
  // VTK's reader: number of points and cells, the cell types, the point coordinates, every array
  const std::string script = write("check.py", R"(
import sys, vtk
from vtk.util.numpy_support import vtk_to_numpy
for f in sys.argv[1:]:
    r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(f); r.Update()
    g = r.GetOutput()
    assert r.GetErrorCode() == 0, f
    print(f, g.GetNumberOfPoints(), g.GetNumberOfCells(),
          [g.GetCellType(i) for i in range(g.GetNumberOfCells())],
          ' '.join(repr(float(x)) for x in vtk_to_numpy(g.GetPoints().GetData()).ravel()))
    for data in (g.GetPointData(), g.GetCellData()):
        for a in range(data.GetNumberOfArrays()):
            arr = data.GetArray(a)
            print(' ', arr.GetName(), ' '.join(repr(float(x)) for x in vtk_to_numpy(arr).ravel()))
    if g.GetNumberOfCells() and g.GetCellType(0) == 42:
        c = g.GetCell(0); print('  polyhedron faces', c.GetNumberOfFaces(), 'points', c.GetNumberOfPoints())
    # and written back by VTK itself: appended raw zlib (its default), inline binary, ASCII
    if '/t' in f or '/s' in f:
        for mode in ('appended', 'binary', 'ascii'):
            w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(f + '.' + mode + '.vtu')
            getattr(w, 'SetDataModeTo' + mode.capitalize())()
            if mode == 'binary': w.SetHeaderTypeToUInt32(); w.SetCompressorTypeToNone()
            assert w.Write() == 1
)");
  std::string cmd = python() + " " + script;
  for (const auto& f : files) cmd += " " + path(f);
  cmd += " > " + path("vtk.txt") + " 2>&1";
  ASSERT_EQ(run(cmd), 0) << slurp(path("vtk.txt"));
  const std::string out = slurp(path("vtk.txt"));
  auto block = [&](const std::string& file) {
    const size_t at = out.find(path(file) + " ");
    EXPECT_NE(at, std::string::npos) << file << "\n" << out;
    const size_t next = out.find("\n/", at + 1);
    std::string b = out.substr(at + path(file).size(),
                               next == std::string::npos ? std::string::npos : next - at - path(file).size());
    while (!b.empty() && b.back() == '\n') b.pop_back();
    return b;
  };
  // the same numbers in every encoding
  for (const char* kind : {"t", "s"}) {
    const std::string a = block(std::string(kind) + "1.vtu");
    EXPECT_EQ(a, block(std::string(kind) + "2.vtu"));
    EXPECT_EQ(a, block(std::string(kind) + "3.vtu"));
  }
  EXPECT_EQ(block("poly_ascii.vtu"), block("poly_base64.vtu"));
  EXPECT_EQ(block("poly_ascii.vtu"), block("poly_zlib.vtu"));
  // and ours: the tets' weights and refs, the polyhedron
  const Mesh t = tagged_tets();
  const std::string tb = block("t1.vtu");
  EXPECT_NE(tb.find(" 6 2 [10, 10] "), std::string::npos) << tb;
  std::string weights = "  weight";
  for (double w : t.weights) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %.17g", w);
    weights += buf;
  }
  (void)weights;
  EXPECT_NE(tb.find("  ref 10.0 20.0"), std::string::npos) << tb;
  EXPECT_NE(tb.find("  ref 1.0 0.0 2.0 3.0 0.0 9.0"), std::string::npos) << tb;
  EXPECT_NE(tb.find("  weight 0.0 0.0003333333333333333 -2.0 1428571428.5714285 0.125 0.75"), std::string::npos) << tb;
  EXPECT_NE(tb.find("3.141592653589793"), std::string::npos) << tb;
  // hot reads what VTK wrote (appended raw zlib with UInt64 headers, inline uncompressed with UInt32, ASCII)
  for (const char* kind : {"t", "s"})
    for (int enc = 1; enc <= 3; ++enc)
      for (const char* mode : {"appended", "binary", "ascii"}) {
        const std::string f = path(std::string(kind) + std::to_string(enc) + ".vtu." + mode + ".vtu");
        SCOPED_TRACE(f);
        const Mesh expected = kind[0] == 't' ? tagged_tets() : tagged_square();
        const Mesh got = hot::read_mesh(f);
        if (std::string(mode) != "ascii") {
          expect_same(expected, got, /*with_boundary=*/false);
          continue;
        }
        // VTK's ASCII writer prints about 11 significant digits: the same mesh, the values close
        EXPECT_EQ(expected.simplices, got.simplices);
        EXPECT_EQ(expected.simplex_refs, got.simplex_refs);
        ASSERT_EQ(expected.positions.size(), got.positions.size());
        for (size_t i = 0; i < got.positions.size(); ++i)
          EXPECT_NEAR(expected.positions[i], got.positions[i], 1e-9 * std::max(1.0, std::abs(expected.positions[i])));
        ASSERT_EQ(expected.weights.size(), got.weights.size());
        for (size_t i = 0; i < got.weights.size(); ++i)
          EXPECT_NEAR(expected.weights[i], got.weights[i], 1e-9 * std::max(1.0, std::abs(expected.weights[i])));
      }
  const std::string pb = block("poly_zlib.vtu");
  EXPECT_NE(pb.find(" 8 2 [42, 7] "), std::string::npos) << pb;
  EXPECT_NE(pb.find("polyhedron faces 6 points 8"), std::string::npos) << pb;
  EXPECT_NE(pb.find("  volume 1.0 0.3333333333333333"), std::string::npos) << pb;
}

TEST_F(Formats, MeshioReadsOurMshAndVtu) {
  if (!python_has("meshio"))
    GTEST_SKIP() << "python3 -c 'import meshio' fails (Debian python3-meshio): meshio check skipped";
  const Mesh m = tagged_tets();
  std::vector<std::string> files;
  for (const MshVariant& v : kMshVariants) {
    const std::string name = std::string("m") + v.version + (v.encoding == hot::Encoding::binary ? "b" : "a") + ".msh";
    hot::write_mesh(path(name), m, {}, hot::WriteOptions{v.encoding, v.version});
    files.push_back(name);
  }
  for (hot::Encoding enc : {hot::Encoding::ascii, hot::Encoding::binary, hot::Encoding::compressed}) {
    const std::string name = "v" + std::to_string(int(enc)) + ".vtu";
    hot::write_mesh(path(name), m, {}, hot::WriteOptions{enc, "4.1"});
    files.push_back(name);
  }
  // and hot reads what meshio writes (from a mesh made by gmsh: triangles and boundary lines)
  const std::string seeds = std::string(HOT_SOURCE_DIR) + "/fuzz/seeds/";
  for (const char* f : {"vtu/meshio_square.vtu", "vtu/meshio_square_ascii.vtu", "msh/gmsh_square_4.1.msh",
                        "msh/gmsh_square_2.2_bin.msh"}) {
    SCOPED_TRACE(f);
    const Mesh s = hot::read_mesh(seeds + f);
    EXPECT_EQ(s.dim, 2);
    EXPECT_GT(s.num_simplices(), 4);
    EXPECT_GT(s.num_boundary_faces(), 2);
    EXPECT_EQ(hot::mesh_problem(s), "");
  }
  const std::string script = write("check.py", R"(
import sys, meshio
for f in sys.argv[1:]:
    m = meshio.read(f)
    tets = sum(len(c.data) for c in m.cells if c.type == 'tetra')
    tris = sum(len(c.data) for c in m.cells if c.type == 'triangle')
    print(f, len(m.points), tets, tris, repr(float(m.points[3][2])), sorted(m.point_data.keys()))
)");
  std::string cmd = python() + " " + script;
  for (const auto& f : files) cmd += " " + path(f);
  cmd += " > " + path("meshio.txt") + " 2>&1";
  ASSERT_EQ(run(cmd), 0) << slurp(path("meshio.txt"));
  const std::string out = slurp(path("meshio.txt"));
  for (const auto& f : files) {
    const bool msh = f.size() > 4 && f.substr(f.size() - 4) == ".msh";
    EXPECT_NE(out.find(path(f) + " 6 2 " + (msh ? "6" : "0") + " 3.141592653589793"), std::string::npos) << out;
  }
}

// Meshes made by gmsh itself: the CLI (4.1 binary, 2.2 ASCII) and the Python API (4.1 ASCII, 2.2 binary).
TEST_F(Formats, MeshesWrittenByGmshAreRead) {
  const bool cli = run("gmsh --version >/dev/null 2>&1") == 0, api = python_has("gmsh");
  if (!cli && !api) GTEST_SKIP() << "neither gmsh nor python3-gmsh installed: gmsh check skipped";
  const std::string geo =
      write("box.geo",
            "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 2, 3};\n"
            "Physical Volume(7) = {1};\nPhysical Surface(3) = {1, 2};\nPhysical Surface(4) = {3, 4, 5, 6};\n"
            "Mesh.MeshSizeMax = 0.7;\n");
  std::vector<std::string> files;
  if (cli) {
    ASSERT_EQ(run("gmsh -3 " + geo + " -format msh41 -bin -o " + path("b41.msh") + " > " + path("gmsh.log") + " 2>&1"),
              0)
        << slurp(path("gmsh.log"));
    ASSERT_EQ(run("gmsh -3 " + geo + " -format msh22 -o " + path("a22.msh") + " > " + path("gmsh.log") + " 2>&1"), 0)
        << slurp(path("gmsh.log"));
    files.push_back("b41.msh");
    files.push_back("a22.msh");
  }
  if (api) {
    const std::string script = write("make.py", R"(
import sys, gmsh
gmsh.initialize(); gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(sys.argv[1]); gmsh.model.mesh.generate(3)
for name, version, binary in (("a41.msh", 4.1, 0), ("b22.msh", 2.2, 1)):
    gmsh.option.setNumber("Mesh.MshFileVersion", version); gmsh.option.setNumber("Mesh.Binary", binary)
    gmsh.write(sys.argv[2] + "/" + name)
gmsh.finalize()
)");
    ASSERT_EQ(run(python() + " " + script + " " + geo + " " + dir_.string() + " > " + path("api.log") + " 2>&1"), 0)
        << slurp(path("api.log"));
    files.push_back("a41.msh");
    files.push_back("b22.msh");
  }
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    const Mesh m = hot::read_mesh(path(f));
    EXPECT_EQ(hot::mesh_problem(m), "");
    EXPECT_EQ(m.dim, 3);
    EXPECT_GT(m.num_simplices(), 20);
    EXPECT_GT(m.num_boundary_faces(), 10);
    for (int r : m.simplex_refs) EXPECT_EQ(r, 7);
    for (int r : m.boundary_face_refs) EXPECT_TRUE(r == 3 || r == 4) << r;
    // the boundary of the box: its area is 2*(1*2 + 1*3 + 2*3) = 22
    double area = 0;
    for (int f2 = 0; f2 < m.num_boundary_faces(); ++f2) {
      const double* a = m.point(m.boundary_face(f2)[0]);
      const double* b = m.point(m.boundary_face(f2)[1]);
      const double* c = m.point(m.boundary_face(f2)[2]);
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    EXPECT_NEAR(area, 22.0, 1e-9);
    // and written back, read back, the same
    for (const MshVariant& v : kMshVariants) {
      hot::write_mesh(path("re.msh"), m, {}, hot::WriteOptions{v.encoding, v.version});
      expect_same(m, hot::read_mesh(path("re.msh")));
    }
  }
}

// A Gmsh surface mesh of two volumes with named physical groups: the names and the volumes each physical surface
// bounds are read, the names written back (and read by Gmsh itself).
TEST_F(Formats, MshPhysicalNamesAndTheVolumesASurfaceBounds) {
  if (run("gmsh --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "gmsh not installed";
  const std::string geo =
      write("two.geo",
            "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\nBox(2) = {1, 0, 0, 1, 1, 1};\n"
            "BooleanFragments{ Volume{1, 2}; Delete; }{}\ne = 1e-3;\n"
            "s() = Surface In BoundingBox{1 - e, -e, -e, 1 + e, 1 + e, 1 + e};\n"
            "l() = Surface In BoundingBox{-e, -e, -e, 1 + e, 1 + e, 1 + e}; l() -= s();\n"
            "r() = Surface In BoundingBox{1 - e, -e, -e, 2 + e, 1 + e, 1 + e}; r() -= s();\n"
            "Physical Surface(\"left\", 11) = l();\nPhysical Surface(\"shared\", 12) = s();\n"
            "Physical Surface(\"right\", 13) = r();\n"
            "Physical Volume(\"a\", 21) = Volume In BoundingBox{-e, -e, -e, 1 + e, 1 + e, 1 + e};\n"
            "Physical Volume(\"b\", 22) = Volume In BoundingBox{1 - e, -e, -e, 2 + e, 1 + e, 1 + e};\n"
            "Mesh.MeshSizeMax = 0.5;\n");
  ASSERT_EQ(run("gmsh -2 " + geo + " -format msh41 -o " + path("two.msh") + " > " + path("gmsh.log") + " 2>&1"), 0)
      << slurp(path("gmsh.log"));
  const Mesh m = hot::read_mesh(path("two.msh"));
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ref_names.at({2, 11}), "left");
  EXPECT_EQ(m.ref_names.at({2, 12}), "shared");
  EXPECT_EQ(m.ref_names.at({3, 22}), "b");
  // which surfaces bound which volumes (the surface tags of the fragment: whatever Gmsh numbered; by the groups)
  ASSERT_EQ(m.face_volumes.count(12), 1u);
  EXPECT_EQ(m.face_volumes.at(12).size(), 2u);  // the shared face bounds both
  for (int ref : {11, 13}) {
    ASSERT_EQ(m.face_volumes.count(ref), 1u) << ref;
    EXPECT_EQ(m.face_volumes.at(ref).size(), 1u) << ref;
  }
  hot::write_mesh(path("back.msh"), m);
  const Mesh r = hot::read_mesh(path("back.msh"));
  for (const auto& [key, name] : m.ref_names) {
    if (key.first == 2) {
      EXPECT_EQ(r.ref_names.at(key), name);
    }
  }
  EXPECT_NE(slurp(path("back.msh")).find("$PhysicalNames"), std::string::npos);
}

// ---- reference transfer --------------------------------------------------------------------------------

TEST_F(Formats, TransferReferencesByContainingSimplexAndNearestFace) {
  // from: the unit square split along x = 0.5 into refs 1 (left) and 2 (right), boundary edges ref = side
  Mesh from;
  from.dim = from.ambient_dim = 2;
  from.positions = {0, 0, 0.5, 0, 1, 0, 0, 1, 0.5, 1, 1, 1};
  from.simplices = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
  from.simplex_refs = {1, 1, 2, 2};
  from.vertex_refs = {10, 11, 12, 13, 14, 15};
  from.boundary_faces = {0, 1, 1, 2, 2, 5, 5, 4, 4, 3, 3, 0};
  from.boundary_face_refs = {1, 1, 2, 3, 3, 4};
  // to: the same square as 2 triangles along the other diagonal, vertices reordered
  Mesh to;
  to.dim = to.ambient_dim = 2;
  to.positions = {1, 1, 0, 0, 1, 0, 0, 1};  // from's vertices 5, 0, 2, 3
  to.simplices = {1, 2, 0, 1, 0, 3};
  hot::transfer_references(from, to, {5, 0, 2, 3});
  EXPECT_EQ(to.vertex_refs, (std::vector<int>{15, 10, 12, 13}));
  // centroids (2/3, 1/3) -> right half, (1/3, 2/3) -> left half
  EXPECT_EQ(to.simplex_refs, (std::vector<int>{2, 1}));
  ASSERT_EQ(to.num_boundary_faces(), 4);
  EXPECT_EQ(hot::mesh_problem(to), "");
  for (int f = 0; f < 4; ++f) {
    const double* a = to.point(to.boundary_face(f)[0]);
    const double* b = to.point(to.boundary_face(f)[1]);
    const double mx = (a[0] + b[0]) / 2, my = (a[1] + b[1]) / 2;
    const int expected = my == 0 ? 1 : mx == 1 ? 2 : my == 1 ? 3 : 4;
    EXPECT_EQ(to.boundary_face_refs[size_t(f)], expected) << mx << " " << my;
  }
}

}  // namespace

namespace {

TEST(IsolatedVertices, InsideASimplexAreNoOverlapAndAreCounted) {
  Mesh m;
  m.dim = m.ambient_dim = 2;
  m.positions = {0, 0, 1, 0, 0, 1, 0.2, 0.2};  // vertex 3 inside the triangle, used by nothing
  m.simplices = {0, 1, 2};
  EXPECT_FALSE(hot::mesh_defects(m).any()) << hot::mesh_defects(m).describe(2);
  EXPECT_EQ(hot::count_unreferenced_vertices(m), 1);
}

}  // namespace
