// Mesh I/O: round trips of every writable format, real files (CGAL demo data from `make data`, when present), and the
// errors every malformed input must give (InputError naming the file and the line).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <sys/wait.h>
#include <unistd.h>
#endif

namespace {

namespace fs = std::filesystem;
using hot::Mesh;

// ---- fixtures -----------------------------------------------------------------------------------------

// A square around a centre, split into 4 triangles; coordinates and weights that do not survive a
// printf("%g") round trip (thirds, 0.1, denormals, -0, neighbours of 1).
Mesh planar_mesh() {
  Mesh m;
  m.dim = 2;
  m.ambient_dim = 2;
  m.positions = {0.1, -0.0, 1.0 / 3.0, 1e-300, std::nextafter(1.0, 2.0), 2.0 / 3.0, -7.25e-5, 1.0, 0.4, 0.3};
  m.weights = {0.1, -1.0 / 3.0, 5e-324, 2.5, std::sqrt(2.0) * 1e-17};
  m.simplices = {0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4};
  return m;
}

// Two tetrahedra sharing a face.
Mesh tet_mesh() {
  Mesh m;
  m.dim = 3;
  m.ambient_dim = 3;
  m.positions = {0.0, 0.0, 0.0, 1.0 / 3.0,        0.0, 1e-12, 0.0, std::sqrt(2.0),
                 0.0, 0.0, 0.0, std::numbers::pi, 0.2, 0.2,   -0.7};
  m.weights = {0.0, 1e-3 / 3.0, -2.0, 1e10 / 7.0, 0.125};
  m.simplices = {0, 1, 2, 3, 0, 2, 1, 4};
  return m;
}

// The boundary of a tetrahedron: a closed triangle surface in R^3.
Mesh surface_mesh() {
  Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  m.positions = {0.0, 0.0, 0.1, 1.0, 0.0, 1.0 / 3.0, 0.0, 1.0, -0.0, 0.25, 0.25, std::exp(1.0)};
  m.weights = {1.0 / 7.0, 0.0, -1e-200, 3.0};
  m.simplices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
  return m;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_same_mesh(const Mesh& expected, const Mesh& actual) {
  EXPECT_EQ(expected.dim, actual.dim);
  EXPECT_EQ(expected.ambient_dim, actual.ambient_dim);
  EXPECT_TRUE(bitwise_equal(expected.positions, actual.positions)) << "positions differ";
  std::vector<double> w = expected.weights;
  if (w.empty()) w.assign(size_t(expected.num_vertices()), 0.0);
  EXPECT_TRUE(bitwise_equal(w, actual.weights)) << "weights differ";
  EXPECT_EQ(expected.simplices, actual.simplices);
}

// Every index of every simplex is a vertex.
bool indices_in_range(const Mesh& m) {
  for (int v : m.simplices)
    if (v < 0 || v >= m.num_vertices()) return false;
  return true;
}

class IoFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
#if defined(__unix__) || defined(__APPLE__)
    const long pid = long(::getpid());
#else
    const long pid = 0;
#endif
    dir_ = fs::temp_directory_path() / ("hot_io_test_" + std::to_string(pid) + "_" + std::to_string(counter++) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = path(name);
    std::ofstream out(p, std::ios::binary);
    out << content;
    return p;
  }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

// `f` throws an InputError whose what() names `file` (with ":line:" when line > 0) and contains `message`.
void expect_input_error(const std::function<void()>& f, const std::string& file, long line,
                        const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError about '" << message << "'";
  } catch (const hot::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file, 0), 0u) << what;
    EXPECT_EQ(e.file(), file);
    if (line > 0) {
      EXPECT_NE(what.find(file + ":" + std::to_string(line) + ": "), std::string::npos) << what;
      EXPECT_EQ(e.line(), line) << what;
    }
    EXPECT_NE(what.find(message), std::string::npos) << "'" << what << "' lacks '" << message << "'";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InputError, got: " << e.what();
  }
}

void expect_read_error(const std::string& file, long line, const std::string& message,
                       const hot::ReadOptions& options = {}) {
  SCOPED_TRACE(file);
  expect_input_error([&] { hot::read_mesh(file, options); }, file, line, message);
}

const char* const kCgalData = HOT_SOURCE_DIR "/data/external";

// Binary helpers (little or big endian).
template <class T>
void put(std::string& out, T value, bool big = false) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big != (std::endian::native == std::endian::big))
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(raw), sizeof(T));
}

class MeditIo : public IoFixture {};
class SolIo : public IoFixture {};
class OffIo : public IoFixture {};
class ObjIo : public IoFixture {};
class PlyIo : public IoFixture {};
class StlIo : public IoFixture {};
class TetgenIo : public IoFixture {};
class VtuIo : public IoFixture {};
class ReadMesh : public IoFixture {};
class AtomicWrite : public IoFixture {};

// ---- Medit ----------------------------------------------------------------------------------------------

TEST_F(MeditIo, RoundTripIsBitwiseExactIn2D) {
  const Mesh m = planar_mesh();
  hot::write_mesh(path("a.mesh"), m);
  expect_same_mesh(m, hot::read_mesh(path("a.mesh")));
}

TEST_F(MeditIo, RoundTripIsBitwiseExactIn3D) {
  const Mesh m = tet_mesh();
  hot::write_mesh(path("a.mesh"), m);
  expect_same_mesh(m, hot::read_mesh(path("a.mesh")));
}

TEST_F(MeditIo, RoundTripIsBitwiseExactForSurfaces) {
  const Mesh m = surface_mesh();
  hot::write_mesh(path("a.mesh"), m);
  expect_same_mesh(m, hot::read_mesh(path("a.mesh")));
}

TEST_F(MeditIo, WritingWritesTheWeightsToTheSiblingSol) {
  const Mesh m = planar_mesh();
  hot::write_mesh(path("a.mesh"), m);
  ASSERT_TRUE(fs::exists(path("a.sol")));
  EXPECT_TRUE(bitwise_equal(m.weights, hot::read_weights(path("a.sol"), m.num_vertices())));
  EXPECT_NE(slurp(path("a.sol")).find("Dimension 2"), std::string::npos);
}

TEST_F(MeditIo, MeshWithoutWeightsWritesZeroWeightsAndReadsThemBack) {
  Mesh m = tet_mesh();
  m.weights.clear();
  hot::write_mesh(path("a.mesh"), m);
  EXPECT_EQ(hot::read_weights(path("a.sol"), 5), std::vector<double>(5, 0.0));
  expect_same_mesh(m, hot::read_mesh(path("a.mesh")));
}

TEST_F(MeditIo, WithoutSolTheWeightsAreZero) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 1\n1 0 1\n0 1 1\n"
                              "Triangles\n1\n1 2 3 0\nEnd\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.weights, std::vector<double>(3, 0.0));
}

TEST_F(MeditIo, CountsOnTheKeywordLineCommentsAndMissingReferencesAreAccepted) {
  const std::string f = write("a.mesh",
                              "# a comment\n"
                              "MeshVersionFormatted 2\n"
                              "Dimension 2\n"
                              "\n"
                              "Vertices 4   # four\n"
                              "0 0 1\n"
                              "1 0\n"
                              "# between entries\n"
                              "1 1 1\n"
                              "0 1 7\n"
                              "Triangles 2\n"
                              "1 2 3 0\n"
                              "1 3 4\n"
                              "End\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 2);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
}

TEST_F(MeditIo, EdgesCornersRidgesRequiredAndUnknownSectionsAreSkippedByTheirCounts) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted\n1\nDimension\n3\n"
                              "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                              "Edges\n2\n1 2 0\n2 3\n0\n"
                              "Corners 2 1\n4\n"
                              "Ridges\n1\n1\n"
                              "RequiredVertices\n2\n1\n2\n"
                              "Normals\n1\n0.5 0.5 0.7\n"
                              "NormalAtVertices\n1\n1 1\n"
                              "SomeFutureKeyword 3\n1 2 3\n4 5 6\n7 8 9\n"
                              "Tetrahedra\n1\n1 2 3 4 3\n"
                              "Triangles\n1\n1 2 3 1\n"
                              "End\n"
                              "this is ignored\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 3}));
}

TEST_F(MeditIo, ThreeDimensionalTrianglesWithNonZeroZAreASurface) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 1 0\n"
                              "Triangles\n1\n1 2 3 0\nEnd\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_TRUE(m.is_surface());
}

TEST_F(MeditIo, ThreeDimensionalTrianglesWithAllZZeroArePlanar) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 -0 0\n0.5 1 0 0\n"
                              "Triangles\n1\n1 2 3 0\nEnd\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 2);
  EXPECT_EQ(m.positions, (std::vector<double>{0, 0, 1, 0, 0.5, 1}));
}

TEST_F(MeditIo, TetMeshWithBoundaryTrianglesIsATetMesh) {
  // All z = 0 would make a triangle mesh planar; tetrahedra keep it 3D.
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                              "0 0 1 0\nTriangles\n2\n1 2 3 0\n1 2 4 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_simplices(), 1);
}

TEST_F(MeditIo, UppercaseExtensionIsRecognised) {
  hot::write_mesh(path("A.MESH"), tet_mesh());
  expect_same_mesh(tet_mesh(), hot::read_mesh(path("A.MESH")));
}

TEST_F(MeditIo, RealSphereMeshReadsAsATetMesh) {
  const std::string f = std::string(kCgalData) + "/examples/Tetrahedral_remeshing/data/sphere.mesh";
  if (!fs::exists(f)) GTEST_SKIP() << f << " not present";
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_vertices(), 757);
  EXPECT_GT(m.num_simplices(), 0);
  EXPECT_TRUE(indices_in_range(m));
  EXPECT_EQ(m.weights.size(), 757u);
  // And it survives our own writer bitwise.
  hot::write_mesh(path("sphere.mesh"), m);
  expect_same_mesh(m, hot::read_mesh(path("sphere.mesh")));
}

TEST_F(MeditIo, NonNumericValueIsReportedWithItsLine) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n2\n0 0 0\n1 abc 0\nEnd\n");
  expect_read_error(f, 6, "non-numeric value 'abc'");
}

TEST_F(MeditIo, TriangleWithTwoIndicesIsReported) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                              "Triangles\n1\n1 2\nEnd\n");
  expect_read_error(f, 10, "expected 3 vertex indices, got 2");
}

TEST_F(MeditIo, IndexOutOfRangeIsReportedOneBased) {
  std::string text = "MeshVersionFormatted 1\nDimension 2\nVertices\n10\n";
  for (int i = 0; i < 10; ++i) text += std::to_string(i) + " " + std::to_string(i * i) + " 0\n";
  text += "Triangles\n2\n1 2 3 0\n1 12 3 0\nEnd\n";  // the bad triangle is on line 18
  const std::string f = write("a.mesh", text);
  expect_read_error(f, 18, "vertex index 12 out of range 1..10");
}

TEST_F(MeditIo, IndexZeroIsOutOfRange) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                              "Triangles\n1\n0 1 2 0\nEnd\n");
  expect_read_error(f, 10, "vertex index 0 out of range");
}

TEST_F(MeditIo, TruncatedVerticesAreReported) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n40\n0 0 0\n1 0 0\n");
  expect_read_error(f, 6, "file ends before the 40 vertices announced");
}

TEST_F(MeditIo, VertexSectionEndingEarlyIsReported) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n0 1 0\n"
                              "Triangles\n1\n1 2 3 0\nEnd\n");
  expect_read_error(f, 8, "section ends after 3 of the 4 vertices announced");
}

TEST_F(MeditIo, TruncatedTetrahedraAreReported) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                              "0 0 1 0\nTetrahedra\n3\n1 2 3 4 0\n");
  expect_read_error(f, 11, "file ends before the 3 tetrahedra announced");
}

TEST_F(MeditIo, MissingCountIsReported) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n");
  expect_read_error(f, 3, "count missing");
}

TEST_F(MeditIo, NaNAndInfiniteCoordinatesAreRefusedWithTheirLine) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n2\n0 0 0\nnan 1 0\nEnd\n");
  expect_read_error(f, 6, "NaN coordinate");
  const std::string g = write("b.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n2\n0 -inf 0\n1 1 0\nEnd\n");
  expect_read_error(g, 5, "infinite coordinate");
  const std::string h = write("c.mesh", "MeshVersionFormatted 1\nDimension 2\nVertices\n2\n0 1e999 0\n1 1 0\nEnd\n");
  expect_read_error(h, 5, "out of range");
}

TEST_F(MeditIo, TetrahedraInDimension2AreRefused) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"
                              "Tetrahedra\n1\n1 2 3 4 0\nEnd\n");
  expect_read_error(f, 9, "Tetrahedra in a Dimension 2 file");
}

TEST_F(MeditIo, QuadrilateralsAsTopElementsAreRefused) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"
                              "Triangles\n1\n1 2 3 0\nQuadrilaterals\n1\n1 2 4 3 0\nEnd\n");
  expect_read_error(f, 12, "quadrilaterals are not supported");
}

TEST_F(MeditIo, HexahedraAreRefused) {
  const std::string f = write("a.mesh",
                              "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                              "0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nHexahedra\n1\n1 2 3 4 1 2 3 4 0\nEnd\n");
  expect_read_error(f, 12, "hexahedra are not supported");
}

TEST_F(MeditIo, MissingDimensionIsReported) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nVertices\n1\n0 0 0\nEnd\n");
  expect_read_error(f, 2, "Vertices before Dimension");
  const std::string g = write("b.mesh", "MeshVersionFormatted 1\nEnd\n");
  expect_read_error(g, 0, "no Dimension keyword");
}

TEST_F(MeditIo, UnsupportedDimensionIsReported) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nDimension 4\n");
  expect_read_error(f, 2, "unsupported Dimension 4");
}

TEST_F(MeditIo, WrongNumberOfVertexValuesIsReported) {
  const std::string f = write("a.mesh", "MeshVersionFormatted 1\nDimension 3\nVertices\n1\n0 0\nEnd\n");
  expect_read_error(f, 5, "expected 3 coordinates and a reference, got 2 values");
}

TEST_F(MeditIo, GarbageFileIsReported) {
  const std::string f = write("a.mesh", "12 13 14\n");
  expect_read_error(f, 1, "expected a keyword, got '12'");
}

// ---- .sol weights ---------------------------------------------------------------------------------------

TEST_F(SolIo, SiblingSolIsReadAsWeights) {
  write("a.mesh",
        "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n");
  write("a.sol", "MeshVersionFormatted 1\n# comment\nDimension 2\nSolAtVertices\n3\n1 1\n0.5\n-0.25\n1e-3\nEnd\n");
  const Mesh m = hot::read_mesh(path("a.mesh"));
  EXPECT_EQ(m.weights, (std::vector<double>{0.5, -0.25, 1e-3}));
}

TEST_F(SolIo, WeightsFileOptionOverridesTheSibling) {
  write("a.mesh",
        "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n");
  write("a.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n3\n1 1\n1\n2\n3\nEnd\n");
  write("other.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices 3 1 1 7 8 9 End\n");
  hot::ReadOptions options;
  options.weights_file = path("other.sol");
  EXPECT_EQ(hot::read_mesh(path("a.mesh"), options).weights, (std::vector<double>{7, 8, 9}));
  // Also for formats without a native weight: .off, and over the .node attribute.
  hot::write_mesh(path("b.off"), surface_mesh());
  write("four.sol", "MeshVersionFormatted 1\nDimension 3\nSolAtVertices\n4\n1 1\n1 2 3 4\nEnd\n");
  options.weights_file = path("four.sol");
  EXPECT_EQ(hot::read_mesh(path("b.off"), options).weights, (std::vector<double>{1, 2, 3, 4}));
  hot::write_mesh(path("c.node"), surface_mesh());
  EXPECT_EQ(hot::read_mesh(path("c.node"), options).weights, (std::vector<double>{1, 2, 3, 4}));
}

TEST_F(SolIo, WeightCountDifferentFromVertexCountIsRefused) {
  write("a.mesh",
        "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n");
  const std::string sol = write("a.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n2\n1 1\n1\n2\nEnd\n");
  SCOPED_TRACE("sibling");
  expect_input_error([&] { hot::read_mesh(path("a.mesh")); }, sol, 4, "has 2 weights but the mesh has 3 vertices");
  expect_input_error([&] { hot::read_weights(sol, 3); }, sol, 4, "has 2 weights but the mesh has 3 vertices");
}

TEST_F(SolIo, MissingWeightsFileIsReported) {
  hot::write_mesh(path("a.mesh"), planar_mesh());
  hot::ReadOptions options;
  options.weights_file = path("nope.sol");
  expect_input_error([&] { hot::read_mesh(path("a.mesh"), options); }, options.weights_file, 0,
                     "cannot open file: No such file or directory");
}

TEST_F(SolIo, TruncatedSolIsReported) {
  const std::string sol = write("a.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n3\n1 1\n1\n2\n");
  expect_input_error([&] { hot::read_weights(sol, 3); }, sol, 7, "file ends before the 3 weights announced");
}

TEST_F(SolIo, NonScalarSolutionsAreRefused) {
  const std::string sol = write("a.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n1\n1 2\n1 2\nEnd\n");
  expect_input_error([&] { hot::read_weights(sol, 1); }, sol, 5, "only scalar weights are supported");
  const std::string two = write("b.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n1\n2 1 1\n1 2\nEnd\n");
  expect_input_error([&] { hot::read_weights(two, 1); }, two, 5, "expected one solution per vertex, got 2");
}

TEST_F(SolIo, NaNWeightIsRefused) {
  const std::string sol = write("a.sol", "MeshVersionFormatted 1\nDimension 2\nSolAtVertices\n2\n1 1\n1\nNaN\nEnd\n");
  expect_input_error([&] { hot::read_weights(sol, 2); }, sol, 7, "NaN weight");
}

TEST_F(SolIo, SolWithoutSolAtVerticesIsRefused) {
  const std::string sol = write("a.sol", "MeshVersionFormatted 1\nDimension 2\nEnd\n");
  expect_input_error([&] { hot::read_weights(sol, 2); }, sol, 0, "no SolAtVertices section");
}

TEST_F(SolIo, WriteWeightsRoundTripsBitwise) {
  const std::vector<double> w = planar_mesh().weights;
  hot::write_weights(path("w.sol"), w);
  EXPECT_TRUE(bitwise_equal(w, hot::read_weights(path("w.sol"), int(w.size()))));
}

// ---- OFF ------------------------------------------------------------------------------------------------

TEST_F(OffIo, RoundTripIsBitwiseExactForPlanarMeshes) {
  const Mesh m = planar_mesh();
  hot::write_mesh(path("a.off"), m);
  ASSERT_TRUE(fs::exists(path("a.sol")));
  expect_same_mesh(m, hot::read_mesh(path("a.off")));
}

TEST_F(OffIo, RoundTripIsBitwiseExactForSurfaces) {
  const Mesh m = surface_mesh();
  hot::write_mesh(path("a.off"), m);
  expect_same_mesh(m, hot::read_mesh(path("a.off")));
}

TEST_F(OffIo, TetrahedraCannotBeWritten) {
  EXPECT_THROW(hot::write_mesh(path("a.off"), tet_mesh()), hot::Error);
  EXPECT_TRUE(listing().empty());
}

TEST_F(OffIo, CountsOnTheHeaderLineCommentsAndColoursAreAccepted) {
  const std::string f = write("a.off",
                              "# leading comment\nOFF 4 2 0\n\n0 0 0\n1 0 0 # c\n1 1 0 255 0 0\n0 1 0\n"
                              "3 0 1 2\n3 0 2 3 255 255 0\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.ambient_dim, 2);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
  const std::string g = write("b.off", "COFF\n3 1 3\n0 0 1 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n");
  const Mesh s = hot::read_mesh(g);
  EXPECT_EQ(s.ambient_dim, 3);
  EXPECT_TRUE(s.is_surface());
}

TEST_F(OffIo, QuadsAreRefused) {
  const std::string f = write("a.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  expect_read_error(f, 7, "face with 4 vertices: only triangles are supported");
}

TEST_F(OffIo, MixedTrianglesAndQuadsAreRefused) {
  const std::string f = write("a.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 0\n3 0 1 2\n4 0 1 2 3\n");
  expect_read_error(f, 9, "only triangles are supported");
}

TEST_F(OffIo, FaceWithMissingIndexIsReported) {
  const std::string f = write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1\n");
  expect_read_error(f, 6, "expected 3 vertex indices, got 2");
}

TEST_F(OffIo, IndexOutOfRangeIsReportedZeroBased) {
  std::string text = "OFF\n10 1 0\n";
  for (int i = 0; i < 10; ++i) text += std::to_string(i) + " " + std::to_string(i * i) + " 0\n";
  text += "3 0 1 10\n";  // line 13
  const std::string f = write("a.off", text);
  expect_read_error(f, 13, "vertex index 10 out of range 0..9");
}

TEST_F(OffIo, TruncatedFilesAreReported) {
  const std::string f = write("a.off", "OFF\n40 1 0\n0 0 0\n1 0 0\n");
  expect_read_error(f, 4, "file ends before the 40 vertices announced");
  const std::string g = write("b.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n");
  expect_read_error(g, 6, "file ends before the 2 faces announced");
  const std::string h = write("c.off", "OFF\n");
  expect_read_error(h, 1, "file ends before the vertex and face counts");
}

TEST_F(OffIo, NaNCoordinateIsReportedWithItsLine) {
  const std::string f = write("a.off", "OFF\n3 1 0\n0 0 0\n1 NaN 0\n1 1 0\n3 0 1 2\n");
  expect_read_error(f, 4, "NaN coordinate");
}

TEST_F(OffIo, NonNumericValueIsReported) {
  const std::string f = write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 x 2\n");
  expect_read_error(f, 6, "non-numeric value 'x'");
  const std::string g = write("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1.5 2\n");
  expect_read_error(g, 6, "expected an integer, got '1.5'");
}

TEST_F(OffIo, BadHeaderIsReported) {
  const std::string f = write("a.off", "PFF\n3 1 0\n");
  expect_read_error(f, 1, "expected the OFF header");
}

TEST_F(OffIo, RealHandIsASurface) {
  const std::string f = std::string(kCgalData) + "/data/meshes/hand.off";
  if (!fs::exists(f)) GTEST_SKIP() << f << " not present";
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_vertices(), 1197);
  EXPECT_EQ(m.num_simplices(), 2390);
  EXPECT_TRUE(indices_in_range(m));
  hot::write_mesh(path("hand.off"), m);
  expect_same_mesh(m, hot::read_mesh(path("hand.off")));
}

// ---- OBJ ------------------------------------------------------------------------------------------------

TEST_F(ObjIo, SlashFormsAndNegativeIndicesAreAccepted) {
  const std::string f = write("a.obj",
                              "# obj\nmtllib x.mtl\no thing\nv 0 0 1\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                              "f 1/1/1 2/1/1 3/1/1\nv 1 1 0.5 1.0\nf -3//1 -1//1 -2\ns off\nf 2/1 4/1 3/1\nl 1 2\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 1, 3, 2, 1, 3, 2}));
}

TEST_F(ObjIo, AllZeroZIsPlanar) {
  const std::string f = write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.ambient_dim, 2);
}

TEST_F(ObjIo, QuadsAreRefused) {
  const std::string f = write("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  expect_read_error(f, 5, "face with 4 vertices: only triangles are supported");
}

TEST_F(ObjIo, IndexOutOfRangeIsReported) {
  std::string text;
  for (int i = 0; i < 10; ++i) text += "v " + std::to_string(i) + " " + std::to_string(i * i) + " 1\n";
  text += "f 1 2 12\n";  // line 11
  const std::string f = write("a.obj", text);
  expect_read_error(f, 11, "vertex index 12 out of range 1..10");
  const std::string g = write("b.obj", "v 0 0 0\nv 1 0 0\nf 1 2 -3\n");
  expect_read_error(g, 3, "relative vertex index -3 out of range");
  const std::string h = write("c.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n");
  expect_read_error(h, 4, "vertex index 0 out of range");
  // the most negative 64-bit index (its negation overflowed: undefined behaviour that UBSan reported)
  const std::string k = write("d.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 -9223372036854775808\n");
  expect_read_error(k, 4, "relative vertex index -9223372036854775808 out of range");
}

TEST_F(ObjIo, ShortLinesAreReported) {
  const std::string f = write("a.obj", "v 0 0 0\nv 1 0\n");
  expect_read_error(f, 2, "expected 3 coordinates, got 2");
  const std::string g = write("b.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2\n");
  expect_read_error(g, 4, "expected 3 vertex indices, got 2");
}

TEST_F(ObjIo, InfiniteCoordinateIsReported) {
  const std::string f = write("a.obj", "v 0 0 0\nv 1 inf 0\n");
  expect_read_error(f, 2, "infinite coordinate");
}

TEST_F(ObjIo, CannotBeWritten) {
  EXPECT_THROW(hot::write_mesh(path("a.obj"), surface_mesh()), hot::Error);
  EXPECT_TRUE(listing().empty());
}

// ---- PLY ------------------------------------------------------------------------------------------------

TEST_F(PlyIo, AsciiWithExtraPropertiesAndElementsIsRead) {
  const std::string f = write("a.ply",
                              "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\n"
                              "property float y\nproperty float z\nproperty uchar red\nelement face 2\n"
                              "property list uchar int vertex_indices\nproperty float quality\nelement edge 1\n"
                              "property int vertex1\nproperty int vertex2\nend_header\n"
                              "0 0 0.5 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n3 0 1 2 0.5\n3 0 2 3 1.5\n0 1\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.dim, 2);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.positions, (std::vector<double>{0, 0, 0.5, 1, 0, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
}

std::string binary_ply(bool big, int faces_announced, bool truncate) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                  "property int flags\nelement face " +
                  std::to_string(faces_announced) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const double xyz[4][3] = {{0, 0, 1.0 / 3.0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& p : xyz) {
    for (double c : p) put(s, c, big);
    put(s, int32_t(7), big);
  }
  const int32_t faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& f : faces) {
    put(s, uint8_t(3), big);
    for (int32_t v : f) put(s, v, big);
  }
  if (truncate) s.resize(s.size() - 5);
  return s;
}

TEST_F(PlyIo, BinaryLittleAndBigEndianAreRead) {
  for (bool big : {false, true}) {
    const std::string f = write(big ? "big.ply" : "little.ply", binary_ply(big, 2, false));
    const Mesh m = hot::read_mesh(f);
    EXPECT_EQ(m.ambient_dim, 3);
    EXPECT_EQ(m.num_vertices(), 4);
    EXPECT_EQ(m.point(0)[2], 1.0 / 3.0);
    EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
  }
}

TEST_F(PlyIo, TruncatedBinaryIsReported) {
  const std::string f = write("a.ply", binary_ply(false, 2, true));
  expect_read_error(f, 0, "file ends before the 2 faces announced");
  const std::string g = write("b.ply", binary_ply(false, 3, false));
  expect_read_error(g, 0, "file ends before the 3 faces announced");
}

TEST_F(PlyIo, TruncatedHeaderIsReported) {
  const std::string f = write("a.ply", "ply\nformat ascii 1.0\nelement vertex 4\n");
  expect_read_error(f, 0, "file ends before 'end_header'");
}

TEST_F(PlyIo, QuadIsRefusedWithItsLine) {
  const std::string f = write("a.ply",
                              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                              "element face 1\nproperty list uchar int vertex_index\nend_header\n"
                              "0 0\n1 0\n1 1\n0 1\n4 0 1 2 3\n");
  expect_read_error(f, 13, "face with 4 vertices: only triangles are supported");
}

TEST_F(PlyIo, AsciiErrorsGiveTheLine) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_read_error(write("a.ply", head + "0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n"), 11, "non-numeric value 'zz'");
  expect_read_error(write("b.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), 13, "vertex index 3 out of range 0..2");
  expect_read_error(write("c.ply", head + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n"), 12, "NaN coordinate");
  expect_read_error(write("d.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"), 13,
                    "file ends before the 1 faces announced");
  expect_read_error(write("e.ply", "plyx\n"), 1, "expected the 'ply' header");
}

TEST_F(PlyIo, WithoutZIsPlanar) {
  const std::string f = write("a.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0\n1 0\n0 1\n3 0 1 2\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.ambient_dim, 2);
  EXPECT_EQ(m.positions, (std::vector<double>{0, 0, 1, 0, 0, 1}));
}

// ---- STL ------------------------------------------------------------------------------------------------

TEST_F(StlIo, AsciiIsReadAndIdenticalCornersAreMerged) {
  const std::string f = write("a.stl",
                              "solid square\n"
                              "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0.5\n      vertex 1 0 0\n"
                              "      vertex 1 1 0\n    endloop\n  endfacet\n"
                              "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0.5\n      vertex 1 1 -0\n"
                              "      vertex 0 1 0\n    endloop\n  endfacet\n"
                              "endsolid square\n");
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
}

std::string binary_stl(int announced, int written) {
  std::string s(80, ' ');
  s.replace(0, 5, "solid");  // binary files may start with "solid" too
  put(s, uint32_t(announced));
  const float tris[2][3][3] = {{{0, 0, 0}, {1, 0, 0.25f}, {1, 1, 0}}, {{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  for (int t = 0; t < written; ++t) {
    for (int c = 0; c < 3; ++c) put(s, 0.0f);
    for (const auto& p : tris[t])
      for (float c : p) put(s, c);
    put(s, uint16_t(0));
  }
  return s;
}

TEST_F(StlIo, BinaryIsReadAndIdenticalCornersAreMerged) {
  const std::string f = write("a.stl", binary_stl(2, 2));
  const Mesh m = hot::read_mesh(f);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.point(1)[2], 0.25);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
}

// Several solids (Gmsh: one per CAD face) number the triangles' refs; a single solid gives none.
TEST_F(StlIo, SolidsNumberTheTrianglesRefs) {
  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n";
  const std::string other =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n";
  const Mesh two =
      hot::read_mesh(write("two.stl", "solid a\n" + facet + "endsolid a\nsolid b\n" + other + other + "endsolid b\n"));
  EXPECT_EQ(two.simplex_refs, (std::vector<int>{1, 2, 2}));
  const Mesh one = hot::read_mesh(write("one.stl", "solid a\n" + facet + other + "endsolid a\n"));
  EXPECT_TRUE(one.simplex_refs.empty());
  // binary: complete blocks one after the other (Gmsh's binary STL with one solid per surface), a block a solid
  const Mesh blocks = hot::read_mesh(write("blocks.stl", binary_stl(2, 2) + binary_stl(1, 1) + binary_stl(2, 2)));
  EXPECT_EQ(blocks.num_simplices(), 5);
  EXPECT_EQ(blocks.num_vertices(), 4);
  EXPECT_EQ(blocks.simplex_refs, (std::vector<int>{1, 1, 2, 3, 3}));
  EXPECT_TRUE(hot::read_mesh(write("single.stl", binary_stl(2, 2))).simplex_refs.empty());
  // a truncated second block is no block
  expect_read_error(write("cut.stl", binary_stl(2, 2) + binary_stl(2, 1)), 0, "binary STL announces 2 triangles");
}

// part.sol is part.mesh's (hot wrote it with that name): not the weights of the part.stl or part.off beside it.
TEST_F(StlIo, ASiblingSolOfAnotherFileIsNotItsWeights) {
  Mesh weighted = hot::read_mesh(write("part.stl",
                                       "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                       "vertex 1 1 0\nendloop\nendfacet\nendsolid a\n"));
  weighted.weights = {0.5, -0.25, 1};
  hot::write_mesh(path("part.mesh"), weighted);  // and part.sol, naming part.mesh
  ASSERT_TRUE(fs::exists(path("part.sol")));
  const Mesh again = hot::read_mesh(path("part.stl"));
  EXPECT_EQ(again.weights, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(hot::read_mesh(path("part.mesh")).weights, weighted.weights);
  hot::write_mesh(path("part.off"), weighted);  // part.sol now names part.off
  EXPECT_EQ(hot::read_mesh(path("part.off")).weights, weighted.weights);
  EXPECT_EQ(hot::read_mesh(path("part.stl")).weights, (std::vector<double>{0, 0, 0}));
}

TEST_F(StlIo, TruncatedBinaryIsReported) {
  const std::string f = write("a.stl", binary_stl(2, 1));
  expect_read_error(f, 0, "file ends before the 2 triangles announced");
}

TEST_F(StlIo, TruncatedAsciiIsReported) {
  const std::string f = write("a.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n");
  expect_read_error(f, 5, "file ends before 'endloop'");
  const std::string g = write("b.stl",
                              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
                              "endfacet\nendsolid\n");
  expect_read_error(g, 6, "expected 3 vertices in the facet, got 2");
}

TEST_F(StlIo, NaNCoordinateIsReported) {
  const std::string f = write("a.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\n");
  expect_read_error(f, 5, "NaN coordinate");
}

// ---- TetGen / Triangle .node/.ele -----------------------------------------------------------------------

TEST_F(TetgenIo, RoundTripIsBitwiseExactIn2DWithWeightsAsAttributes) {
  const Mesh m = planar_mesh();
  hot::write_mesh(path("a.node"), m);
  EXPECT_TRUE(fs::exists(path("a.ele")));
  EXPECT_FALSE(fs::exists(path("a.sol")));
  expect_same_mesh(m, hot::read_mesh(path("a.node")));
  expect_same_mesh(m, hot::read_mesh(path("a.ele")));
}

TEST_F(TetgenIo, RoundTripIsBitwiseExactIn3D) {
  const Mesh m = tet_mesh();
  hot::write_mesh(path("a.ele"), m);
  EXPECT_TRUE(fs::exists(path("a.node")));
  expect_same_mesh(m, hot::read_mesh(path("a.ele")));
}

TEST_F(TetgenIo, RoundTripIsBitwiseExactForSurfaces) {
  const Mesh m = surface_mesh();
  hot::write_mesh(path("a.node"), m);
  expect_same_mesh(m, hot::read_mesh(path("a.node")));
}

TEST_F(TetgenIo, ZeroAndOneBasedNumberingAreDetected) {
  write("zero.node", "4 2 0 1\n0 0 0 1\n1 1 0 1\n2 1 1 0\n3 0 1 1\n");
  write("zero.ele", "2 3 0\n0 0 1 2\n1 0 2 3\n");
  write("one.node", "# Triangle\n4 2 2 0\n1 0 0 0.5 9\n2 1 0 0.25 9\n3 1 1 0 9\n4 0 1 -1 9\n");
  write("one.ele", "2 3 1\n1 1 2 3 5\n2 1 3 4 5\n");
  const Mesh zero = hot::read_mesh(path("zero.ele"));
  const Mesh one = hot::read_mesh(path("one.node"));
  EXPECT_EQ(zero.simplices, (std::vector<int>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(one.simplices, zero.simplices);
  EXPECT_EQ(zero.positions, one.positions);
  EXPECT_EQ(zero.weights, std::vector<double>(4, 0.0));
  EXPECT_EQ(one.weights, (std::vector<double>{0.5, 0.25, 0, -1}));
}

TEST_F(TetgenIo, SecondOrderElementsKeepTheirCorners) {
  write("a.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  write("a.ele", "1 10 0\n1 1 2 3 4 1 1 1 1 1 1\n");
  const Mesh m = hot::read_mesh(path("a.ele"));
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.simplices, (std::vector<int>{0, 1, 2, 3}));
}

TEST_F(TetgenIo, NodeWithoutEleIsAPointSet) {
  write("a.node", "3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 1\n");
  const Mesh m = hot::read_mesh(path("a.node"));
  EXPECT_EQ(m.dim, 3);
  EXPECT_EQ(m.ambient_dim, 3);
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.num_simplices(), 0);
}

TEST_F(TetgenIo, EleWithoutNodeIsReported) {
  const std::string ele = write("a.ele", "1 3 0\n1 1 2 3\n");
  expect_input_error([&] { hot::read_mesh(ele); }, path("a.node"), 0, "cannot open file: No such file or directory");
}

TEST_F(TetgenIo, IndexOutOfRangeIsReportedInTheNodeNumbering) {
  std::string node = "10 2 0 0\n";
  for (int i = 1; i <= 10; ++i)
    node += std::to_string(i) + " " + std::to_string(i) + " " + std::to_string(i * i) + "\n";
  write("a.node", node);
  const std::string ele = write("a.ele", "2 3 0\n1 1 2 3\n2 1 12 3\n");
  expect_read_error(ele, 3, "vertex index 12 out of range 1..10");
}

TEST_F(TetgenIo, MalformedNodeFilesAreReported) {
  expect_read_error(write("a.node", "3 2 0 0\n1 0 0\n2 1 0\n4 0 1\n"), 4, "vertex id 4 out of sequence (expected 3)");
  expect_read_error(write("b.node", "3 2 0 0\n5 0 0\n"), 2, "the first vertex id must be 0 or 1, got 5");
  expect_read_error(write("c.node", "3 2 1 0\n1 0 0 1\n2 1 0\n"), 3, "expected 4 values");
  expect_read_error(write("d.node", "3 2 0 0\n1 0 0\n2 1 0\n"), 3, "file ends before the 3 vertices announced");
  expect_read_error(write("e.node", "3 4 0 0\n"), 1, "unsupported dimension 4");
  expect_read_error(write("f.node", "2 2 0 0\n1 0 0\n2 inf 0\n"), 3, "infinite coordinate");
}

TEST_F(TetgenIo, MalformedEleFilesAreReported) {
  write("a.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  expect_read_error(write("a.ele", "1 5 0\n1 1 2 3 4 1\n"), 1, "unsupported 5 nodes per element in dimension 3");
  expect_read_error(write("a.ele", "1 4 0\n1 1 2 3\n"), 2, "expected 4 vertex indices, got 3");
  expect_read_error(write("a.ele", "2 4 0\n1 1 2 3 4\n"), 2, "file ends before the 2 elements announced");
  expect_read_error(write("a.ele", "1 4 0\n1 1 2 3 q\n"), 2, "non-numeric value 'q'");
}

// ---- VTU ------------------------------------------------------------------------------------------------

// The whitespace-separated values of the DataArray named `name`.
std::vector<std::string> data_array(const std::string& xml, const std::string& name) {
  const size_t at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const size_t start = xml.find('>', at) + 1;
  const size_t end = xml.find("</DataArray>", start);
  std::istringstream in(xml.substr(start, end - start));
  std::vector<std::string> values;
  for (std::string v; in >> v;) values.push_back(v);
  return values;
}

TEST_F(VtuIo, PointsCellsTypesWeightsAndCellFieldsAreWritten) {
  const Mesh m = tet_mesh();
  hot::write_mesh(path("a.vtu"), m, {{"quality", {0.5, 1.0 / 3.0}}, {"id", {1, 2}}});
  const std::string xml = slurp(path("a.vtu"));
  EXPECT_NE(xml.find("type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfPoints=\"5\" NumberOfCells=\"2\""), std::string::npos);
  EXPECT_EQ(data_array(xml, "connectivity"), (std::vector<std::string>{"0", "1", "2", "3", "0", "2", "1", "4"}));
  EXPECT_EQ(data_array(xml, "offsets"), (std::vector<std::string>{"4", "8"}));
  EXPECT_EQ(data_array(xml, "types"), (std::vector<std::string>{"10", "10"}));
  const auto w = data_array(xml, "weight");
  ASSERT_EQ(w.size(), 5u);
  for (size_t i = 0; i < w.size(); ++i) EXPECT_EQ(std::stod(w[i]), m.weights[i]);
  const auto q = data_array(xml, "quality");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(std::stod(q[1]), 1.0 / 3.0);
  EXPECT_EQ(data_array(xml, "id").size(), 2u);
}

TEST_F(VtuIo, PlanarPointsGetZeroZ) {
  const Mesh m = planar_mesh();
  hot::write_mesh(path("a.vtu"), m);
  const std::string xml = slurp(path("a.vtu"));
  const size_t at = xml.find("NumberOfComponents=\"3\"");
  ASSERT_NE(at, std::string::npos);
  std::istringstream in(xml.substr(xml.find('>', at) + 1, xml.find("</DataArray>", at) - xml.find('>', at) - 1));
  std::vector<double> p;
  for (double v; in >> v;) p.push_back(v);
  ASSERT_EQ(p.size(), 15u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(p[size_t(3 * i)], m.point(i)[0]);
    EXPECT_EQ(p[size_t(3 * i + 1)], m.point(i)[1]);
    EXPECT_EQ(p[size_t(3 * i + 2)], 0.0);
  }
  EXPECT_EQ(data_array(xml, "types"), (std::vector<std::string>{"5", "5", "5", "5"}));
}

TEST_F(VtuIo, CellFieldWithWrongSizeThrowsAndWritesNothing) {
  try {
    hot::write_mesh(path("a.vtu"), tet_mesh(), {{"quality", {1.0, 2.0, 3.0}}});
    ADD_FAILURE() << "no error";
  } catch (const hot::Error& e) {
    EXPECT_NE(std::string(e.what()).find("quality"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path("a.vtu")), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(VtuIo, IsReadBack) {
  hot::write_mesh(path("a.vtu"), tet_mesh());
  expect_same_mesh(tet_mesh(), hot::read_mesh(path("a.vtu")));
}

// ---- read_mesh in general ---------------------------------------------------------------------------------

TEST_F(ReadMesh, UnknownExtensionIsReported) {
  const std::string f = write("a.xyz", "1 2 3\n");
  expect_read_error(f, 0,
                    "unknown mesh extension '.xyz' (expected .mesh, .msh, .vtu, .off, .obj, .ply, .stl, .node, .ele)");
}

TEST_F(ReadMesh, MissingFileIsReported) {
  for (const char* name : {"missing.mesh", "missing.off", "missing.obj", "missing.ply", "missing.stl", "missing.node"})
    expect_read_error(path(name), 0, "cannot open file: No such file or directory");
}

TEST_F(ReadMesh, EmptyFileIsReportedForEveryFormat) {
  for (const char* name : {"e.mesh", "e.off", "e.obj", "e.ply", "e.stl", "e.node", "e.ele"}) {
    const std::string f = write(name, "");
    if (std::string(name) == "e.ele") {
      write("e.node", "1 2 0 0\n1 0 0\n");
      expect_read_error(f, 0, "empty file");
    } else {
      expect_read_error(f, 0, "empty file");
    }
  }
  expect_read_error(write("blank.mesh", "\n  \n\t\n"), 0, "empty file");
}

TEST_F(ReadMesh, DirectoryIsNotAMesh) {
  fs::create_directories(path("d.mesh"));
  expect_read_error(path("d.mesh"), 0, "cannot read file");
}

// Hostile sizes: a tiny file declaring a huge count is refused before anything is allocated for it (the
// readers would otherwise reserve gigabytes or zero-fill them), in every reader that reads counts.
TEST_F(ReadMesh, HugeDeclaredCountsAreRefusedBeforeAllocating) {
  expect_read_error(write("h.off", "OFF\n2147483647 1 0\n0 0 0\n"), 2, "declares 2147483647 vertices");
  expect_read_error(write("h2.off", "OFF\n3 500000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), 2,
                    "declares 500000000 faces");
  expect_read_error(write("h.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n500000000\n0 0 0 0\n"), 4,
                    "declares 500000000 vertices");
  expect_read_error(write("h2.mesh",
                          "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                          "Triangles\n2000000000\n1 2 3 0\n"),
                    9, "declares 2000000000 triangles");
  expect_read_error(write("h.node", "100000000 2 0 0\n1 0 0\n"), 1, "declares 100000000 vertices");
  expect_read_error(write("h.ply",
                          "ply\nformat ascii 1.0\nelement vertex 100000000\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 0\n"
                          "property list uchar int vertex_indices\nend_header\n0 0 0\n"),
                    3, "declares 100000000 vertexs");
  expect_read_error(write("hb.ply",
                          "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\n"
                          "property float x\nproperty float y\nproperty float z\nend_header\n"),
                    3, "declares 100000000 vertexs");
  // weights: the .sol beside a small valid mesh
  const std::string m = write("s.mesh",
                              "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                              "Triangles\n1\n1 2 3 0\nEnd\n");
  write("s.sol", "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 1\n0\n");
  hot::ReadOptions ro;
  ro.weights_file = write("huge.sol", "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n2000000000\n1 1\n0\n");
  EXPECT_THROW(hot::read_mesh(m, ro), hot::InputError);
}

// A character device behind a mesh file name (read for ever before) is refused, not read.
TEST_F(ReadMesh, CharacterDevicesAreRefused) {
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    const std::string link = path(std::string("device") + (device[5] == 'z' ? "0" : "1") + ".mesh");
    fs::create_symlink(device, link);
    expect_read_error(link, 0, "not a regular file");
  }
}

// ---- writing ----------------------------------------------------------------------------------------------

TEST_F(AtomicWrite, SuccessfulWritesLeaveNoTemporaryFileBehind) {
  hot::write_mesh(path("a.mesh"), planar_mesh());
  hot::write_mesh(path("a.vtu"), planar_mesh());
  hot::write_mesh(path("a.node"), planar_mesh());
  hot::write_mesh(path("a.off"), planar_mesh());
  hot::write_file_atomically(path("x.txt"), "hello");
  hot::write_file_atomically(path("x.txt"), "again");  // replaces
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.ele", "a.mesh", "a.node", "a.off", "a.sol", "a.vtu", "x.txt"}));
  EXPECT_EQ(slurp(path("x.txt")), "again");
}

TEST_F(AtomicWrite, WritingIntoAMissingDirectoryThrowsNamingThePath) {
  const std::string target = path("no/such/dir/a.mesh");
  try {
    hot::write_mesh(target, planar_mesh());
    ADD_FAILURE() << "no error";
  } catch (const hot::Error& e) {
    // the pair's first file (the .sol, written first: io.hpp) is the one that cannot be created
    EXPECT_NE(std::string(e.what()).find(path("no/such/dir/a.")), std::string::npos) << e.what();
  }
  EXPECT_THROW(hot::write_file_atomically(target, "x"), hot::Error);
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicWrite, FailedRenameKeepsTheTargetAndRemovesTheTemporary) {
  // The target is a non-empty directory: rename must fail, and nothing may be left behind.
  fs::create_directories(path("target.mesh"));
  write("target.mesh/keep", "precious");
  try {
    hot::write_file_atomically(path("target.mesh"), "new content");
    ADD_FAILURE() << "no error";
  } catch (const hot::Error& e) {
    EXPECT_NE(std::string(e.what()).find(path("target.mesh")), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(), (std::vector<std::string>{"target.mesh"}));
  EXPECT_EQ(slurp(path("target.mesh/keep")), "precious");
}

TEST_F(AtomicWrite, RefusedWriteDoesNotClobberTheTarget) {
  hot::write_mesh(path("a.vtu"), tet_mesh());
  const std::string before = slurp(path("a.vtu"));
  EXPECT_THROW(hot::write_mesh(path("a.vtu"), tet_mesh(), {{"bad", {1.0}}}), hot::Error);
  EXPECT_EQ(slurp(path("a.vtu")), before);
  Mesh broken = tet_mesh();
  broken.simplices[3] = 99;
  EXPECT_THROW(hot::write_mesh(path("a.vtu"), broken), hot::Error);
  EXPECT_EQ(slurp(path("a.vtu")), before);
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.vtu"}));
}

TEST_F(AtomicWrite, ReadOnlyAndUnknownFormatsAreRefused) {
  for (const char* name : {"a.obj", "a.ply", "a.stl", "a.xyz", "noext"})
    EXPECT_THROW(hot::write_mesh(path(name), surface_mesh()), hot::Error) << name;
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicWrite, NonFiniteCoordinatesAreRefused) {
  Mesh m = planar_mesh();
  m.positions[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hot::write_mesh(path("a.mesh"), m), hot::Error);
  EXPECT_TRUE(listing().empty());
}

// ---- hostile input (issue 14: nothing lost, nothing silent) ---------------------------------------------

// Counts smaller than the file: the elements beyond them were dropped without a word.
TEST_F(ReadMesh, ContentBeyondTheDeclaredCountsIsRefused) {
  expect_read_error(write("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"), 7,
                    "unexpected '3' after the 3 vertices and 1 faces announced");
  hot::read_mesh(write("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 # colour\n\n# end\n"));  // comments are fine
  expect_read_error(write("a.node", "2 2 0 0\n1 0 0\n2 1 0\n3 0 1\n"), 4,
                    "unexpected '3' after the 2 vertices announced");
  write("b.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  expect_read_error(write("b.ele", "1 3 0\n1 1 2 3\n2 1 3 2\n"), 3, "unexpected '2' after the 1 elements announced");
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_read_error(write("a.ply", head + "0 0\n1 0\n0 1\n3 0 1 2\n3 0 2 1\n"), 13,
                    "unexpected '3' after the last element announced");
  hot::read_mesh(write("b.ply", head + "0 0\n1 0\n0 1\n3 0 1 2\n\n \n"));  // trailing blanks are fine
  expect_read_error(write("c.ply", binary_ply(false, 1, false)), 0, "13 bytes after the last element announced");
}

// TetGen lines hold exactly the values their header announces: a 4-node header over 5-index lines read
// triangles out of tetrahedra, an extra value was ignored.
TEST_F(TetgenIo, LinesWithMoreValuesThanAnnouncedAreRefused) {
  expect_read_error(write("a.node", "2 2 0 0\n1 0 0 5\n2 1 0\n"), 2,
                    "expected 3 values (id, 2 coordinates, 0 attributes, 0 markers), got 4");
  write("b.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  expect_read_error(write("b.ele", "1 3 0\n1 1 2 3 4\n"), 2,
                    "expected 4 values (id, 3 vertex indices, 0 attributes), got 5");
}

// A list length or index beyond what a long long holds (ASCII PLY reads integers as long long, kept as
// doubles) was converted back to an integer: undefined behaviour (UBSan's float-cast-overflow).
TEST_F(PlyIo, HugeListLengthsAndIndicesAreRefusedWithoutOverflow) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0\n1 0\n0 1\n";
  expect_read_error(write("a.ply", head + "9223372036854775807 0 1 2\n"), 12,
                    "list length 9223372036854775808 too large");
  expect_read_error(write("b.ply", head + "3 0 1 9223372036854775807\n"), 12,
                    "vertex index 9223372036854775807 out of range 0..2");
  expect_read_error(write("c.ply", head + "3 0 1 -9223372036854775808\n"), 12,
                    "vertex index -9223372036854775808 out of range 0..2");
}

// A sibling .sol or .ele that exists but cannot be read (a directory, a device, a dangling link) is reported;
// it was skipped (zero weights, a point set instead of the mesh).
TEST_F(ReadMesh, SiblingsThatExistButCannotBeReadAreReported) {
  const std::string mesh = write("a.mesh",
                                 "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                                 "Triangles\n1\n1 2 3 0\nEnd\n");
  fs::create_directories(path("a.sol"));
  expect_input_error([&] { hot::read_mesh(mesh); }, path("a.sol"), 0, "it is a directory");
  const std::string node = write("b.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  fs::create_symlink("/dev/zero", path("b.ele"));
  expect_input_error([&] { hot::read_mesh(node); }, path("b.ele"), 0, "not a regular file");
  const std::string other = write("c.mesh",
                                  "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\n"
                                  "Triangles\n1\n1 2 3 0\nEnd\n");
  fs::create_symlink("nowhere", path("c.sol"));
  expect_input_error([&] { hot::read_mesh(other); }, path("c.sol"), 0, "cannot open file: No such file or directory");
}

// A file that defines no vertex is not a mesh: an OBJ reader skips the statements it does not know, so any text
// file named .obj read as an empty mesh (and hot convert wrote one).
TEST_F(ReadMesh, FilesWithoutVerticesAreRefused) {
  const std::string message = "no vertices in the file";
  expect_read_error(write("a.obj", "this is not an OBJ file\nvt 0 0\n"), 0, message);
  expect_read_error(write("a.off", "OFF\n0 0 0\n"), 0, message);
  expect_read_error(write("a.mesh", "MeshVersionFormatted 2\nDimension 2\nVertices\n0\nEnd\n"), 0, message);
  expect_read_error(
      write("a.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nend_header\n"), 0,
      message);
  expect_read_error(write("a.stl", "solid empty\nendsolid empty\n"), 0, message);
  expect_read_error(write("a.node", "0 2 0 0\n"), 0, message);
}

}  // namespace

// ---- a mesh and its weights are one unit (issue 14) -------------------------------------------------------

namespace {
std::string sanitized_host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  std::string h(buf);
  for (char& c : h)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return h.empty() ? "host" : h;
}
}  // namespace

// Every reader with a foreign X.sol beside it (written for X.mesh, another mesh with the same vertex count, as
// `hot convert X.msh X.mesh` leaves it): the .sol belongs to the .mesh of its stem only, so X.msh, X.vtu,
// X.node, X.obj, X.ply, X.stl and X.off read as they would without it, and reading them again after the
// convert works.
// -o onto an existing directory: refused before anything of the unit is written (no stray .sol beside it).
TEST_F(AtomicWrite, ADirectoryInTheWayWritesNothing) {
  fs::create_directories(path("d.mesh"));
  try {
    hot::write_mesh(path("d.mesh"), planar_mesh());
    ADD_FAILURE() << "wrote onto a directory";
  } catch (const hot::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path("d.sol")));
  EXPECT_TRUE(fs::is_directory(path("d.mesh")));
}

TEST_F(AtomicWrite, EveryOtherFormatIgnoresAForeignSolBesideIt) {
  Mesh own = planar_mesh(), other = planar_mesh();
  for (double& w : own.weights) w = 0.25;
  other.positions[0] += 0.125;
  for (double& w : other.weights) w = -1;
  const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> texts = {
      {"obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           tri + "3 0 1 2\n"},
      {"stl",
       "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
       "endfacet\nendsolid a\n"},
      {"off", "OFF\n3 1 0\n0 0 1\n1 0 1\n0 1 1\n3 0 1 2\n"}};
  for (const char* ext : {"msh", "vtu", "node"}) {
    SCOPED_TRACE(ext);
    const std::string stem = std::string("w_") + ext, file = path(stem + "." + ext);
    hot::write_mesh(file, own);
    const Mesh before = hot::read_mesh(file);
    hot::write_mesh(path(stem + ".mesh"), other);  // stem.sol: other's weights, naming stem.mesh
    ASSERT_TRUE(fs::exists(path(stem + ".sol")));
    const Mesh after = hot::read_mesh(file);
    EXPECT_EQ(after.weights, before.weights);
    EXPECT_EQ(after.positions, before.positions);
  }
  for (const auto& [ext, text] : texts) {
    SCOPED_TRACE(ext);
    const std::string stem = "t_" + ext, file = write(stem + "." + ext, text);
    const Mesh before = hot::read_mesh(file);
    Mesh three = hot::read_mesh(file);
    three.positions[0] += 0.5;
    three.weights.assign(3, 7.0);
    hot::write_mesh(path(stem + ".mesh"), three);
    const Mesh after = hot::read_mesh(file);
    EXPECT_EQ(after.weights, before.weights);
    EXPECT_EQ(after.positions, before.positions);
  }
}

// The .sol names its mesh by checksum: the .sol of another mesh with the same vertex count beside it (a
// re-run killed between the renames, a hand copy) is refused instead of read as silently wrong weights; the
// same .sol given explicitly is taken; a .sol written by another tool (no checksum) is read as before. The
// TetGen pair likewise: the .ele names its .node.
TEST_F(AtomicWrite, MismatchedPairsAreRefusedAndExplicitOrForeignWeightsAreRead) {
  Mesh a = planar_mesh(), b = planar_mesh();
  b.positions[0] += 0.125;  // same vertex count, another mesh
  for (double& w : b.weights) w += 0.01;
  for (const char* ext : {".mesh", ".off", ".node"}) {
    SCOPED_TRACE(ext);
    const std::string pa = path(std::string("a") + ext), pb = path(std::string("b") + ext);
    hot::write_mesh(pa, a);
    hot::write_mesh(pb, b);
    EXPECT_EQ(hot::read_mesh(pa).weights, a.weights);
    const std::string partner = std::string(ext) == ".node" ? ".ele" : ".sol";
    const std::string qa = path(std::string("a") + partner), qb = path(std::string("b") + partner);
    fs::copy_file(qb, qa, fs::copy_options::overwrite_existing);
    try {
      hot::read_mesh(pa);
      ADD_FAILURE() << "a mismatched pair was read";
    } catch (const hot::InputError& e) {
      EXPECT_EQ(e.file(), qa);
      EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
    }
    if (partner == ".sol") {
      hot::ReadOptions ro;
      ro.weights_file = qa;  // explicit: the user says these are the weights
      EXPECT_EQ(hot::read_mesh(pa, ro).weights, b.weights);
      hot::write_weights(qa, b.weights);  // as another tool would write it: no checksum line
      EXPECT_EQ(hot::read_mesh(pa).weights, b.weights);
    }
  }
}

// Temporaries of dead writers on this host (kill -9) are removed by the next write of the same target; a
// live process's temporary, another host's and unrelated names are left alone.
TEST_F(AtomicWrite, StaleTemporariesOfDeadWritersAreRemoved) {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // a pid that no process has now
  const std::string host = sanitized_host();
  const std::string dead = path("a.mesh.tmp-" + host + "-" + std::to_string(child) + "-0");
  const std::string dead_sol = path("a.sol.tmp-" + host + "-" + std::to_string(child) + "-1");
  const std::string live = path("a.mesh.tmp-" + host + "-" + std::to_string(::getppid()) + "-0");
  const std::string other_host = path("a.mesh.tmp-elsewhere_" + host + "-" + std::to_string(child) + "-0");
  const std::string unrelated = path("a.mesh.tmp-notes.txt");
  for (const auto& p : {dead, dead_sol, live, other_host, unrelated}) std::ofstream(p) << "partial";
  hot::write_mesh(path("a.mesh"), planar_mesh());
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_sol));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other_host));
  EXPECT_TRUE(fs::exists(unrelated));
  EXPECT_EQ(hot::read_mesh(path("a.mesh")).positions, planar_mesh().positions);
}
