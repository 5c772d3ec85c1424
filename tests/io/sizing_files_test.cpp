// Background meshes from files (include/hot/io/sizing.hpp): a mesh and the Medit .sol of sizes beside it, read
// by make_sizing_field / read_background_sizing — a linear field reproduced exactly with its gradient, the
// nearest vertex's size outside the mesh, the errors of the .sol with their file and line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "test_support.hpp"
#include "hot/io/sizing.hpp"

namespace {

namespace fs = std::filesystem;

using hot_test::error_of;

// ---- background meshes -------------------------------------------------------------------------------

class BackgroundMesh : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hot-sizing-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
  // A jittered n x n grid of [0,1]^2 (2D) or a Kuhn-subdivided n^3 grid (3D) as a Medit file, with sizes
  // size(x) at the vertices.
  std::string write_grid(const std::string& name, int dim, int n, const std::function<double(const double*)>& size) {
    std::string mesh = "MeshVersionFormatted 2\nDimension " + std::to_string(dim) + "\nVertices\n";
    std::vector<std::array<double, 3>> pts;
    const int m = n + 1;
    for (int k = 0; k < (dim == 3 ? m : 1); ++k)
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) pts.push_back({double(i) / n, double(j) / n, double(k) / n});
    mesh += std::to_string(pts.size()) + "\n";
    char buf[128];
    for (const auto& p : pts) {
      if (dim == 2)
        std::snprintf(buf, sizeof buf, "%.17g %.17g 0\n", p[0], p[1]);
      else
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g 0\n", p[0], p[1], p[2]);
      mesh += buf;
    }
    std::vector<std::array<int, 4>> cells;
    auto id = [&](int i, int j, int k) { return 1 + i + m * (j + m * k); };
    if (dim == 2) {
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          cells.push_back({id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0), 0});
          cells.push_back({id(i, j, 0), id(i + 1, j + 1, 0), id(i, j + 1, 0), 0});
        }
      mesh += "Triangles\n" + std::to_string(cells.size()) + "\n";
      for (const auto& c : cells)
        mesh += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + " 0\n";
    } else {
      const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i)
            for (const auto& pm : perms) {
              int c[3] = {i, j, k};
              std::array<int, 4> tet{};
              tet[0] = id(c[0], c[1], c[2]);
              for (int s = 0; s < 3; ++s) {
                ++c[pm[s]];
                tet[size_t(s) + 1] = id(c[0], c[1], c[2]);
              }
              cells.push_back(tet);
            }
      mesh += "Tetrahedra\n" + std::to_string(cells.size()) + "\n";
      for (const auto& c : cells)
        mesh += std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + " " +
                std::to_string(c[3]) + " 0\n";
    }
    mesh += "End\n";
    write(name + ".mesh", mesh);
    std::string sol = "MeshVersionFormatted 2\nDimension " + std::to_string(dim) + "\nSolAtVertices\n" +
                      std::to_string(pts.size()) + "\n1 1\n";
    for (const auto& p : pts) {
      std::snprintf(buf, sizeof buf, "%.17g\n", size(p.data()));
      sol += buf;
    }
    write(name + ".sol", sol + "End\n");
    return path(name + ".mesh");
  }
  fs::path dir_;
};

TEST_F(BackgroundMesh, ReproducesALinearFieldExactlyAndItsGradient) {
  for (int dim : {2, 3}) {
    auto linear = [](const double* p) { return 1 + 2 * p[0] + 3 * p[1] + (p[2] != 0 ? 0.5 * p[2] : 0.0); };
    const std::string file = write_grid("bg" + std::to_string(dim), dim, dim == 2 ? 7 : 4, linear);
    const auto f = hot::make_sizing_field(file, dim);
    EXPECT_NE(f->description().find("background mesh"), std::string::npos);
    EXPECT_NE(f->description().find(dim == 2 ? "(64 vertices)" : "(125 vertices)"), std::string::npos)
        << f->description();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 200; ++trial) {
      double p[3] = {u(rng), u(rng), dim == 3 ? u(rng) : 0.0}, g[3];
      const double h = f->size_and_gradient(p, g);
      EXPECT_NEAR(h, 1 + 2 * p[0] + 3 * p[1] + 0.5 * p[2], 1e-13);
      EXPECT_NEAR(g[0], 2, 1e-12);
      EXPECT_NEAR(g[1], 3, 1e-12);
      if (dim == 3) {
        EXPECT_NEAR(g[2], 0.5, 1e-12);
      }
    }
  }
}

TEST_F(BackgroundMesh, OutsideTheMeshTakesTheNearestVertexSize) {
  auto field = [](const double* p) { return 1 + p[0] + 10 * p[1]; };
  const std::string file = write_grid("bg", 2, 4, field);
  const auto f = hot::make_sizing_field(file, 2);
  double g[2];
  const double far[2] = {3.0, 0.3};  // nearest vertex (1, 0.25)
  EXPECT_DOUBLE_EQ(f->size_and_gradient(far, g), 1 + 1 + 2.5);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], 0.0);
  const double below[2] = {0.52, -0.4};  // nearest vertex (0.5, 0)
  EXPECT_DOUBLE_EQ(f->size(below), 1.5);
  const double corner[2] = {-5, 7};  // nearest vertex (0, 1)
  EXPECT_DOUBLE_EQ(f->size(corner), 11);
  // against a brute-force nearest vertex
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 3);
  for (int trial = 0; trial < 300; ++trial) {
    double p[2] = {u(rng), u(rng)};
    if (p[0] >= 0 && p[0] <= 1 && p[1] >= 0 && p[1] <= 1) continue;
    double best = 1e300, expected = 0;
    for (int j = 0; j <= 4; ++j)
      for (int i = 0; i <= 4; ++i) {
        const double q[2] = {i / 4.0, j / 4.0};
        const double d2 = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
        if (d2 < best) best = d2, expected = field(q);
      }
    EXPECT_DOUBLE_EQ(f->size(p), expected) << p[0] << ", " << p[1];
  }
}

TEST_F(BackgroundMesh, SolErrorsNameTheFileAndLine) {
  const std::string file = write_grid("bg", 2, 1, [](const double*) { return 1.0; });  // 4 vertices
  const std::string sol = path("bg.sol");
  auto message = [&](const std::string& text) {
    write("bg.sol", text);
    return error_of([&] { hot::make_sizing_field(file, 2); });
  };
  std::string m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 1\n1\n1\n1\nEnd\n");
  EXPECT_NE(m.find(sol + ":4: has 3 sizes but the background mesh has 4 vertices"), std::string::npos) << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 1\n1\n-1\n1\n1\nEnd\n");
  EXPECT_NE(m.find(sol + ":7: the size of vertex 2 is -1: sizes must be positive and finite"), std::string::npos) << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 1\n1\n1\nnan\n1\nEnd\n");
  EXPECT_NE(m.find(sol + ":8: the size of vertex 3 is nan"), std::string::npos) << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 1\n1\nabc\n1\n1\nEnd\n");
  EXPECT_NE(m.find(sol + ":7: section ends after 1 of the 4 sizes announced, at 'abc'"), std::string::npos) << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 1\n1\n1x\n1\n1\nEnd\n");
  EXPECT_NE(m.find(sol + ":7: non-numeric value '1x'"), std::string::npos) << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 2\n1 1 1 1 1 1 1 1\nEnd\n");
  EXPECT_NE(m.find(sol + ":5: solution type 2 is not a scalar (type 1); only scalar sizes are supported"),
            std::string::npos)
      << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n4\n1 1\n1\n1\n");
  EXPECT_NE(m.find(sol + ":7: file ends before the 4 sizes announced (2 found)"), std::string::npos) << m;
  m = message("MeshVersionFormatted 2\nDimension 2\nEnd\n");
  EXPECT_NE(m.find("no SolAtVertices section"), std::string::npos) << m;
  fs::remove(sol);
  m = error_of([&] { hot::make_sizing_field(file, 2); });
  EXPECT_NE(m.find(sol), std::string::npos) << m;
  EXPECT_NE(m.find("cannot open the sizes"), std::string::npos) << m;
  m = error_of([&] { hot::make_sizing_field(path("missing.mesh"), 2); });
  EXPECT_NE(m.find("missing"), std::string::npos) << m;
  write_grid("bg", 2, 1, [](const double*) { return 1.0; });
  m = error_of([&] { hot::make_sizing_field(file, 3); });
  EXPECT_NE(m.find("3D domain"), std::string::npos) << m;
}

}  // namespace
