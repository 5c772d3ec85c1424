// The formats through the commands: reference tags, boundary faces and isolated vertices carried by hot weights,
// convert, stats and optimize --init-mesh; the encodings of convert; the help of every command.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string out, err;
};

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hot_cli_formats_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result run_hot(const std::string& args) {
  const fs::path out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  const std::string cmd =
      std::string(HOT_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
}

fs::path write(const std::string& name, const std::string& content) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << content;
  return p;
}

void expect_clean_failure(const Result& r, std::initializer_list<std::string> needles) {
  EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << "exit " << r.exit_code << "\n" << r.err;
  for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
}

const char* kSquareOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

}  // namespace

namespace {

// ---- formats: tags, boundary faces and isolated vertices through the commands ---------------------------------

// A triangulated square (from hot triangulate) with an isolated vertex appended, vertex refs and simplex refs.
hot::Mesh square_with_isolated_vertex(const fs::path& dir) {
  const fs::path sq = dir / "sq.mesh";
  EXPECT_EQ(run_hot("triangulate --domain square --vertices 80 --seed 3 -o " + sq.string()).exit_code, 0);
  hot::Mesh m = hot::read_mesh(sq.string());
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (int i = 0; i < m.num_vertices(); ++i)
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], m.point(i)[c]), hi[c] = std::max(hi[c], m.point(i)[c]);
  // an isolated vertex: inside the domain (optimize --init-mesh takes every vertex), used by no triangle
  m.positions.push_back(lo[0] + 0.5123 * (hi[0] - lo[0]));
  m.positions.push_back(lo[1] + 0.4877 * (hi[1] - lo[1]));
  m.weights.push_back(0.0);
  m.vertex_refs.assign(size_t(m.num_vertices()), 0);
  m.vertex_refs.back() = 77;
  m.vertex_refs[0] = 5;
  m.simplex_refs.resize(size_t(m.num_simplices()));
  for (int t = 0; t < m.num_simplices(); ++t) m.simplex_refs[size_t(t)] = 1 + t % 3;
  return m;
}

TEST(CliFormats, IsolatedVerticesGoThroughWeightsConvertStatsAndOptimize) {
  const fs::path dir = scratch() / "isolated";
  fs::create_directories(dir);
  const hot::Mesh m = square_with_isolated_vertex(dir);
  const int n = m.num_vertices();
  const fs::path in = dir / "in.mesh";
  hot::write_mesh(in.string(), m);

  const Result w =
      run_hot("weights " + in.string() + " -o " + (dir / "w.mesh").string() + " --report " + (dir / "w.json").string());
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.err.find("1 isolated vertex"), std::string::npos) << w.err;
  const hot::Mesh wm = hot::read_mesh((dir / "w.mesh").string());
  EXPECT_EQ(wm.num_vertices(), n);
  EXPECT_EQ(wm.weights.back(), 0.0);  // kept with its weight
  EXPECT_EQ(wm.vertex_refs, m.vertex_refs);
  EXPECT_EQ(wm.simplex_refs, m.simplex_refs);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "w.json"))["isolated_vertices"], 1);

  for (const char* ext : {".msh", ".vtu", ".mesh", ".node"}) {
    const fs::path out = dir / (std::string("c") + ext);
    const Result c = run_hot("convert " + in.string() + " " + out.string());
    ASSERT_EQ(c.exit_code, 0) << c.err;
    EXPECT_NE(c.err.find("1 isolated vertex"), std::string::npos) << c.err;
    EXPECT_EQ(hot::read_mesh(out.string()).num_vertices(), n) << ext;
    const Result s = run_hot("stats --json " + out.string());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(nlohmann::json::parse(s.out)["vertices"], n) << ext;
    EXPECT_NE(s.err.find("1 isolated vertex"), std::string::npos) << s.err;
  }

  const fs::path opt = dir / "opt.mesh";
  const Result o = run_hot("optimize --domain square --init-mesh " + in.string() +
                           " --iterations 2 --init-iterations 0 -q -o " + opt.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const hot::Mesh om = hot::read_mesh(opt.string());
  EXPECT_EQ(om.num_vertices(), n);
  // vertex refs follow their vertices through the spatial renumbering: the same multiset, the isolated one kept
  std::vector<int> a = m.vertex_refs, b = om.vertex_refs;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  ASSERT_EQ(om.simplex_refs.size(), size_t(om.num_simplices()));
  for (int r : om.simplex_refs) EXPECT_TRUE(r >= 1 && r <= 3) << r;
}

TEST(CliFormats, MeditTagsAndBoundaryTrianglesSurviveHotWeights) {
  const fs::path dir = scratch() / "tags";
  fs::create_directories(dir);
  const fs::path ball = dir / "ball.mesh";
  ASSERT_EQ(run_hot("triangulate --domain ball --vertices 300 --seed 2 -o " + ball.string()).exit_code, 0);
  hot::Mesh m = hot::read_mesh(ball.string());
  m.simplex_refs.resize(size_t(m.num_simplices()));
  for (int t = 0; t < m.num_simplices(); ++t) m.simplex_refs[size_t(t)] = 10 + t % 4;
  for (int t = 0; t < 25; ++t) {
    m.boundary_faces.insert(m.boundary_faces.end(), m.simplex(t), m.simplex(t) + 3);
    m.boundary_face_refs.push_back(100 + t);
  }
  m.vertex_refs.assign(size_t(m.num_vertices()), 0);
  for (int i = 0; i < m.num_vertices(); i += 7) m.vertex_refs[size_t(i)] = i;
  const fs::path in = dir / "in.mesh";
  hot::write_mesh(in.string(), m);
  for (const char* out_name : {"out.mesh", "out.msh"}) {
    const fs::path out = dir / out_name;
    const Result w = run_hot("weights " + in.string() + " -o " + out.string());
    ASSERT_EQ(w.exit_code, 0) << w.err;
    const hot::Mesh r = hot::read_mesh(out.string());
    EXPECT_EQ(r.positions, m.positions);
    EXPECT_EQ(r.simplex_refs, m.simplex_refs);
    EXPECT_EQ(r.boundary_faces, m.boundary_faces);
    EXPECT_EQ(r.boundary_face_refs, m.boundary_face_refs);
    EXPECT_EQ(r.vertex_refs, m.vertex_refs);
    EXPECT_EQ(r.num_simplices(), m.num_simplices());
  }
}

TEST(CliFormats, ConvertEncodingsAndHelpNameTheNewFormats) {
  const fs::path dir = scratch() / "enc";
  fs::create_directories(dir);
  const auto square = write("enc_square.off", kSquareOff);
  for (const std::string opts : {"--encoding ascii", "--encoding binary", "--encoding zlib"}) {
    ASSERT_EQ(run_hot("convert " + square.string() + " " + (dir / "a.vtu").string() + " " + opts).exit_code, 0) << opts;
    const Result s = run_hot("stats --json " + (dir / "a.vtu").string());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(nlohmann::json::parse(s.out)["simplices"], 2);
  }
  EXPECT_NE(slurp(dir / "a.vtu").find("vtkZLibDataCompressor"), std::string::npos);
  for (const std::string opts : {"--msh-version 2.2", "--msh-version 4.1 --encoding binary"}) {
    ASSERT_EQ(run_hot("convert " + square.string() + " " + (dir / "a.msh").string() + " " + opts).exit_code, 0) << opts;
    EXPECT_EQ(run_hot("stats " + (dir / "a.msh").string()).exit_code, 0);
  }
  expect_clean_failure(run_hot("convert " + square.string() + " " + (dir / "b.msh").string() + " --encoding zlib"),
                       {"no compressed encoding"});
  EXPECT_EQ(run_hot("convert " + square.string() + " " + (dir / "b.msh").string() + " --msh-version 3").exit_code, 2);
  for (const char* command : {"convert", "weights", "stats", "optimize", "triangulate"}) {
    const Result h = run_hot(std::string(command) + " --help");
    EXPECT_EQ(h.exit_code, 0);
    EXPECT_NE(h.out.find(".msh"), std::string::npos) << command;
  }
}

}  // namespace

namespace {

// sfepy's unit_ball.mesh has one vertex no tetrahedron uses: the same in 3D, through weights, convert and stats.
TEST(CliFormats, TetMeshWithAnIsolatedVertexKeepsItEverywhere) {
  const fs::path dir = scratch() / "isolated3d";
  fs::create_directories(dir);
  const fs::path ball = dir / "ball.mesh";
  ASSERT_EQ(run_hot("triangulate --domain ball --vertices 150 --seed 4 -o " + ball.string()).exit_code, 0);
  hot::Mesh m = hot::read_mesh(ball.string());
  m.positions.insert(m.positions.end(), {0.01, -0.02, 0.03});
  m.weights.push_back(0.0);
  if (!m.vertex_refs.empty()) m.vertex_refs.push_back(0);
  const int n = m.num_vertices();
  const fs::path in = dir / "in.mesh";
  hot::write_mesh(in.string(), m);
  const Result w = run_hot("weights " + in.string() + " -o " + (dir / "w.msh").string());
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const hot::Mesh wm = hot::read_mesh((dir / "w.msh").string());
  EXPECT_EQ(wm.num_vertices(), n);
  EXPECT_EQ(wm.point(n - 1)[2], 0.03);
  EXPECT_EQ(wm.weights.back(), 0.0);
  for (const char* out : {"c.vtu", "c.node", "c.mesh"}) {
    ASSERT_EQ(run_hot("convert " + (dir / "w.msh").string() + " " + (dir / out).string()).exit_code, 0) << out;
    const Result s = run_hot("stats --json " + (dir / out).string());
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(nlohmann::json::parse(s.out)["vertices"], n) << out;
  }
}

}  // namespace

namespace {

// /usr/bin/python3 (Debian's, with python3-gmsh), else python3; empty without gmsh.
std::string python_with_gmsh() {
  for (const char* p : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(p) + " -c 'import gmsh' >/dev/null 2>&1").c_str()) == 0) return p;
  return "";
}

// Gmsh's own reading of a .msh: "dim tag: physical tags" per entity of dimension 2 and 3, and the physical
// names, one per line, sorted.
std::string gmsh_entities(const std::string& py, const fs::path& msh) {
  const fs::path script = write("entities.py", R"(
import sys, gmsh
gmsh.initialize(); gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(sys.argv[1])
lines = []
for dim in (2, 3):
    for _, tag in gmsh.model.getEntities(dim):
        lines.append("entity %d: %s" % (dim, sorted(gmsh.model.getPhysicalGroupsForEntity(dim, tag))))
for dim, tag in gmsh.model.getPhysicalGroups():
    lines.append("group %d %d %s %d" % (dim, tag, gmsh.model.getPhysicalName(dim, tag),
                                        len(gmsh.model.getEntitiesForPhysicalGroup(dim, tag))))
print("\n".join(sorted(lines)))
gmsh.finalize()
)");
  const fs::path out = scratch() / "entities.txt";
  EXPECT_EQ(std::system((py + " " + script.string() + " " + msh.string() + " > " + out.string() + " 2>&1").c_str()), 0)
      << slurp(out);
  return slurp(out);
}

// A box meshed by Gmsh: its six faces (six entities) in two named physical groups. Through hot convert, hot
// weights and hot optimize --init-mesh (4.1 and 2.2), Gmsh reads back the same entities in the same groups
// with the same names: a group of several CAD faces is not merged into one entity.
TEST(CliFormats, GmshEntitiesAndPhysicalNamesSurviveConvertWeightsAndOptimize) {
  const std::string py = python_with_gmsh();
  if (py.empty() || std::system("gmsh --version >/dev/null 2>&1") != 0) GTEST_SKIP() << "gmsh not installed";
  const fs::path geo = write("ent.geo",
                             "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n"
                             "Physical Volume(\"solid\", 7) = {1};\n"
                             "Physical Surface(\"bottom_top\", 3) = {5, 6};\n"
                             "Physical Surface(\"sides\", 4) = {1, 2, 3, 4};\nMesh.MeshSizeMax = 0.4;\n");
  const fs::path msh = scratch() / "ent.msh";
  ASSERT_EQ(std::system(("gmsh -3 " + geo.string() + " -format msh41 -o " + msh.string() + " >/dev/null 2>&1").c_str()),
            0);
  const std::string original = gmsh_entities(py, msh);
  ASSERT_NE(original.find("group 2 4 sides 4"), std::string::npos) << original;
  const std::string s = scratch().string() + "/";
  for (const std::string version : {"4.1", "2.2"}) {
    SCOPED_TRACE(version);
    const std::string v = " --msh-version " + version;
    ASSERT_EQ(run_hot("convert " + msh.string() + " " + s + "c.msh" + v).exit_code, 0);
    EXPECT_EQ(gmsh_entities(py, s + "c.msh"), original);
    const Result w = run_hot("weights " + msh.string() + " -o " + s + "w.msh" + v);
    ASSERT_EQ(w.exit_code, 0) << w.err;
    EXPECT_EQ(gmsh_entities(py, s + "w.msh"), original);
    const Result o = run_hot("optimize --domain box --init-mesh " + msh.string() + " -o " + s + "o.msh" + v);
    ASSERT_EQ(o.exit_code, 0) << o.err;
    EXPECT_EQ(gmsh_entities(py, s + "o.msh"), original);
  }
}

}  // namespace
