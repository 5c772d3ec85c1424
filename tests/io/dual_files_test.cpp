// The dual's files (include/hot/io/dual.hpp, write_dual) read back: the Matrix Market stars and exterior
// derivatives bitwise, the TetGen `-v` Voronoi files consistent with the mesh's complex. (The cells themselves
// against independent geometry, and the VTU/netCDF files through VTK and scipy: tests/core/dual_test.cpp,
// tests/scripts/dual_readers.py.)
#include <gtest/gtest.h>

#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "hot/core/dec.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"
#include "hot/io/dual.hpp"
#include "test_meshes.hpp"

namespace {

using hot::Complex;
using hot::Mesh;
using hot::PrimalDual;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Matrix Market back to (row, col, value) triplets.
std::vector<std::tuple<int, int, double>> read_mtx(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::vector<std::tuple<int, int, double>> out;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream ls(line);
    if (!header) {
      header = true;
      continue;
    }
    int r, c;
    double v;
    ls >> r >> c >> v;
    out.emplace_back(r - 1, c - 1, v);
  }
  return out;
}

TEST(DualExport, MatrixMarketStarsAndDerivativesReadBackExactly) {
  Mesh m = hot_test::perturbed_grid_3d(4, 0.25, 0.05, 3);  // the 6 Kuhn tetrahedra of every cube, jittered
  hot::orient_positively(m);
  const auto dir = std::filesystem::temp_directory_path() / ("hot_dual_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string base = (dir / "m").string();
  hot::DualExportOptions o;
  o.vtu = o.json = o.voronoi = o.mpas = false;
  const auto summary = hot::write_dual(base, m, o);
  EXPECT_EQ(summary.files.size(), 4u + 3u);
  const Complex cx = hot::build_complex(m);
  const PrimalDual g = hot::primal_dual_geometry(m, cx);
  for (int k = 0; k <= 3; ++k) {
    const auto star = hot::hodge_star_diagonal(g, k);
    const auto t = read_mtx(base + ".star" + std::to_string(k) + ".mtx");
    ASSERT_EQ(int(t.size()), star.size());
    for (const auto& [r, c, v] : t) {
      ASSERT_EQ(r, c);
      EXPECT_EQ(v, star[r]) << "*" << k << " row " << r;  // 17 digits: bitwise
    }
  }
  // d1 d0 = 0 and d2 d1 = 0 from the files
  for (int k = 0; k + 1 < 3; ++k) {
    Eigen::SparseMatrix<double> a(cx.count(k + 1), cx.count(k)), b(cx.count(k + 2), cx.count(k + 1));
    std::vector<Eigen::Triplet<double>> ta, tb;
    for (const auto& [r, c, v] : read_mtx(base + ".d" + std::to_string(k) + ".mtx")) ta.emplace_back(r, c, v);
    for (const auto& [r, c, v] : read_mtx(base + ".d" + std::to_string(k + 1) + ".mtx")) tb.emplace_back(r, c, v);
    a.setFromTriplets(ta.begin(), ta.end());
    b.setFromTriplets(tb.begin(), tb.end());
    EXPECT_EQ(Eigen::SparseMatrix<double>(b * a).norm(), 0.0) << "d" << k + 1 << " d" << k;
  }
  std::filesystem::remove_all(dir);
}

TEST(DualExport, TetGenVoronoiFilesAreConsistent) {
  Mesh m = hot_test::perturbed_grid_3d(3, 0.25, 0.05, 4);
  hot::orient_positively(m);
  const auto dir = std::filesystem::temp_directory_path() / ("hot_dual_tetgen_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string base = (dir / "m").string();
  hot::DualExportOptions o;
  o.vtu = o.json = o.matrix_market = o.mpas = false;
  hot::write_dual(base, m, o);
  const Complex cx = hot::build_complex(m);
  // .v.edge: interior faces join the two tetrahedra sharing the face; boundary faces are rays with unit normals
  std::vector<std::array<int, 2>> face_tets(size_t(cx.count(2)), {-1, -1});
  for (int t = 0; t < m.num_simplices(); ++t)
    for (int a = 0; a < 4; ++a) {
      auto& ft = face_tets[size_t(cx.top_cells[2][size_t(4 * t + a)])];
      (ft[0] < 0 ? ft[0] : ft[1]) = t;
    }
  std::istringstream edges(slurp(base + ".v.edge"));
  int count = 0, zero = 0;
  edges >> count >> zero;
  ASSERT_EQ(count, cx.count(2));
  for (int f = 0; f < count; ++f) {
    int id, a, b;
    edges >> id >> a >> b;
    ASSERT_EQ(id, f);
    if (b == -1) {
      double nx, ny, nz;
      edges >> nx >> ny >> nz;
      EXPECT_NEAR(nx * nx + ny * ny + nz * nz, 1.0, 1e-12);
      EXPECT_EQ(face_tets[size_t(f)][1], -1);
      EXPECT_EQ(a, face_tets[size_t(f)][0]);
    } else {
      EXPECT_EQ(std::min(a, b), std::min(face_tets[size_t(f)][0], face_tets[size_t(f)][1]));
      EXPECT_EQ(std::max(a, b), std::max(face_tets[size_t(f)][0], face_tets[size_t(f)][1]));
    }
  }
  // .v.face: every v-edge listed around an edge is a face holding that edge
  std::istringstream faces(slurp(base + ".v.face"));
  faces >> count >> zero;
  ASSERT_EQ(count, cx.count(1));
  for (int e = 0; e < count; ++e) {
    int id, a, b, k;
    faces >> id >> a >> b >> k;
    EXPECT_EQ(a, cx.cells[1][2 * size_t(e)]);
    EXPECT_EQ(b, cx.cells[1][2 * size_t(e) + 1]);
    for (int i = 0; i < k; ++i) {
      int f;
      faces >> f;
      if (f < 0) {
        EXPECT_EQ(i, k - 1) << "the hull marker comes last";
        EXPECT_TRUE(cx.boundary[1][size_t(e)]);
        continue;
      }
      const int* fv = cx.cells[2].data() + 3 * size_t(f);
      EXPECT_TRUE((fv[0] == a || fv[1] == a || fv[2] == a) && (fv[0] == b || fv[1] == b || fv[2] == b)) << "edge " << e;
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
