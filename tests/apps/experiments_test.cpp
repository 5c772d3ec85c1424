// The 2D experiments (laplace, condition, stars), their helpers and the SVG plot writer.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "experiments/experiments_2d.hpp"
#include "hot/core/error.hpp"
#include "experiments/experiments.hpp"
#include "report/plot.hpp"

namespace fs = std::filesystem;
using namespace hot;
using namespace hot::experiments;

namespace {

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hot_experiments_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}

// Every opened element is closed, in order (a tiny XML well-formedness check: no attributes containing
// '>' are produced by the writer, comments and the declaration are skipped).
bool well_formed(const std::string& xml) {
  std::vector<std::string> stack;
  size_t p = 0;
  while ((p = xml.find('<', p)) != std::string::npos) {
    const size_t q = xml.find('>', p);
    if (q == std::string::npos) return false;
    const std::string tag = xml.substr(p + 1, q - p - 1);
    p = q + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return false;
      stack.pop_back();
      continue;
    }
    if (tag.back() == '/') continue;
    stack.push_back(tag.substr(0, tag.find_first_of(" \n")));
  }
  return stack.empty();
}

}  // namespace

// ---- the exact reference of Fig. 7 -------------------------------------------------------------------

TEST(HarmonicDisk, ReproducesAHarmonicPolynomialAndExponential) {
  // u = x^3 - 3 x y^2 + e^x cos y is harmonic: its extension from the circle is itself.
  auto u = [](double x, double y) { return x * x * x - 3 * x * y * y + std::exp(x) * std::cos(y); };
  const HarmonicDisk h(u);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> r01(0, 1), ang(0, 2 * std::numbers::pi);
  for (int i = 0; i < 200; ++i) {
    const double r = std::sqrt(r01(rng)), t = ang(rng);
    EXPECT_NEAR(h(r * std::cos(t), r * std::sin(t)), u(r * std::cos(t), r * std::sin(t)), 1e-13);
  }
}

TEST(HarmonicDisk, Fig7ReferenceHasTheBoundaryValuesAndIsHarmonic) {
  const HarmonicDisk h(fig7_boundary_data);
  for (int j = 0; j < 97; ++j) {
    const double t = 2 * std::numbers::pi * (j + 0.123) / 97;
    EXPECT_NEAR(h(std::cos(t), std::sin(t)), fig7_boundary_data(std::cos(t), std::sin(t)), 1e-14);
  }
  // 5-point Laplacian (O(d^2) truncation ~1e-7, rounding ~1e-16/d^2 = 1e-10) vanishes; f itself does not.
  const double d = 1e-3;
  auto lap = [d](auto&& g, double x, double y) {
    return (g(x + d, y) + g(x - d, y) + g(x, y + d) + g(x, y - d) - 4 * g(x, y)) / (d * d);
  };
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {0.3, -0.2}, {-0.5, 0.6}, {0.7, 0.1}}) {
    EXPECT_LT(std::abs(lap(h, x, y)), 1e-5) << x << " " << y;
  }
  EXPECT_GT(std::abs(lap(fig7_boundary_data, 0.3, -0.2)), 0.1);
  // The series converges: the last kept coefficient is tiny.
  EXPECT_LT(std::abs(h.coefficients().back()), 1e-14);
  EXPECT_LT(h.coefficients().size(), 30u);
}

TEST(LaplaceDisk, DiscreteSolutionConvergesAtSecondOrder) {
  const auto disk = make_domain("disk");
  const HarmonicDisk exact(fig7_boundary_data);
  Options o;
  std::vector<double> err;
  for (int n : {200, 800}) {
    const MeshRun cvt = baseline_mesh(*disk, initial_points(*disk, n, 1), "cvt", 40, o);
    const LaplaceError e = laplace_disk_error(cvt.mesh, fig7_boundary_data, exact);
    ASSERT_TRUE(std::isfinite(e.l2));
    EXPECT_TRUE(e.spd);
    EXPECT_GT(e.linf, e.l2 * 0.5);  // the norms are on the same scale (|disk| = pi)
    err.push_back(e.l2);
  }
  // 4x the vertices: h / 2, error / 4 for O(h^2) (loose bounds: meshes differ in detail).
  const double ratio = err[0] / err[1];
  EXPECT_GT(ratio, 2.8) << err[0] << " " << err[1];
  EXPECT_LT(ratio, 6.0) << err[0] << " " << err[1];
  EXPECT_LT(err[1], 1e-3);
}

TEST(LaplaceDisk, ExactForAHarmonicLinearFunction) {
  // d0^T *1 d0 annihilates linear functions at interior vertices (sum_j (*1)_ij (x_j - x_i) is the sum of the
  // outward normals of the closed, orthogonal dual cell: zero), so the error is rounding only.
  const auto disk = make_domain("disk");
  auto g = [](double x, double y) { return 0.3 * x - 0.7 * y + 0.1; };
  const HarmonicDisk exact(g);
  Options o;
  const MeshRun cvt = baseline_mesh(*disk, initial_points(*disk, 300, 2), "cvt", 10, o);
  const LaplaceError e = laplace_disk_error(cvt.mesh, g, exact);
  EXPECT_LT(e.linf, 1e-11);
}

// ---- condition numbers -------------------------------------------------------------------------------

TEST(ConditionVariants, AgreeWithTheLibraryAndImproveWithHot) {
  const auto l = l_shape_domain();
  EXPECT_NEAR(l->volume(), 0.75, 1e-12);
  Options o;
  const MeshRun cvt = baseline_mesh(*l, initial_points(*l, 200, 1), "cvt", 100, o);
  const MeshRun wx = hot_mesh(*l, cvt.mesh, StarMix::single(1), Variables::both, 60, o);
  const ConditionVariants a = laplacian_conditions(cvt.mesh), b = laplacian_conditions(wx.mesh);
  const Complex cx = build_complex(cvt.mesh);
  const PrimalDual g = primal_dual_geometry(cvt.mesh, cx);
  EXPECT_NEAR(a.primal, primal_laplacian_condition(cvt.mesh, cx, g).kappa, 1e-6 * a.primal);
  EXPECT_NEAR(a.dual_ghost, dual_laplacian_condition(cvt.mesh, cx, g).kappa, 1e-6 * a.dual_ghost);
  for (double k : {a.primal, a.primal_mass, a.dual_ghost, a.dual_ghost_mass, a.dual_interior, a.dual_interior_mass})
    EXPECT_GT(k, 1.0);
  EXPECT_LT(b.primal, a.primal);
  EXPECT_LT(b.dual_interior, a.dual_interior);
  EXPECT_GT(dual_quality(wx.mesh).min_dual_edge, dual_quality(cvt.mesh).min_dual_edge);
}

// ---- plots -------------------------------------------------------------------------------------------

TEST(Plot, LogLogLinePlotIsWellFormedWithLegendAndDecadeTicks) {
  plot::Series a{"cvt <ref>", {250, 500, 1000, 2000}, {2e-4, 1e-4, 5e-5, 2.5e-5}};
  plot::Series b{"hot & co", {250, 500, 1000, 2000}, {1e-4, -1, 2.5e-5, 1.2e-5}};  // -1: skipped on a log axis
  plot::Series c{"slope", {250, 2000}, {3e-4, 3e-4 / 8}, true};
  plot::LinePlotOptions o;
  o.title = "errors";
  o.x_label = "vertices";
  o.log_x = o.log_y = true;
  const std::string svg = plot::line_plot_svg({a, b, c}, o);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_TRUE(well_formed(svg));
  EXPECT_NE(svg.find("cvt &lt;ref&gt;"), std::string::npos);
  EXPECT_NE(svg.find("hot &amp; co"), std::string::npos);
  EXPECT_EQ(svg.find("cvt <ref>"), std::string::npos);
  EXPECT_NE(svg.find(">1000<"), std::string::npos);  // x ticks: 1-2-5 within 250..2000
  EXPECT_NE(svg.find(">500<"), std::string::npos);
  EXPECT_NE(svg.find(">1e-4<"), std::string::npos);  // y decade tick
  EXPECT_NE(svg.find("stroke-dasharray=\"6,4\""), std::string::npos);
  // The skipped point breaks b's line into two pieces: 2 moves in its path.
  const size_t path_b = svg.find("stroke=\"#d62728\" stroke-width=\"2\"");
  ASSERT_NE(path_b, std::string::npos);
  const size_t start = svg.rfind("<path d=\"", path_b);
  EXPECT_EQ(count(svg.substr(start, path_b - start), "M"), 2);
  EXPECT_THROW(plot::line_plot_svg({plot::Series{"x", {1}, {-1}}}, o), Error);
}

TEST(Plot, LinearAxesAndBarChart) {
  const std::string line = plot::line_plot_svg({plot::Series{"s", {0, 1, 2}, {-1, 0.5, 3}}});
  EXPECT_TRUE(well_formed(line));
  EXPECT_NE(line.find(">0<"), std::string::npos);
  const std::string bars = plot::bar_chart_svg(
      {"a", "b", "c"}, {plot::Series{"one", {}, {1, 2, NAN}}, plot::Series{"two", {}, {3, 0.5, 4}}});
  EXPECT_TRUE(well_formed(bars));
  EXPECT_EQ(count(bars, "<title>"), 5);  // one per finite value
  EXPECT_THROW(plot::bar_chart_svg({}, {}), Error);
}

// ---- the experiments ---------------------------------------------------------------------------------

TEST(Experiments, LaplaceQuickHotBeatsCvtAndWritesPlots) {
  Options o;
  o.quick = true;
  o.out_dir = (scratch() / "lib").string();
  const Result r = laplace(o);
  ASSERT_FALSE(r.rows.empty());
  std::map<std::string, std::map<int, double>> err;
  for (const auto& row : r.rows)
    if (row["l2_error"].is_number())
      err[row["method"].get<std::string>()][row["vertices"].get<int>()] = row["l2_error"];
  ASSERT_EQ(err["cvt"].size(), err["hot22-wx"].size());
  for (const auto& [n, e] : err["cvt"]) {
    ASSERT_TRUE(err["hot22-wx"].count(n)) << n;
    EXPECT_LT(err["hot22-wx"][n], 0.8 * e) << n;
  }
  bool plot = false;
  for (const auto& f : r.files)
    if (f.ends_with("laplace_l2.svg")) plot = fs::exists(f);
  EXPECT_TRUE(plot);
}

TEST(Experiments, StarsQuickStar2HotBeatsCvt) {
  Options o;
  o.quick = true;
  o.out_dir = (scratch() / "lib").string();
  const Result r = stars(o);
  int checked = 0;
  for (const auto& row : r.rows)
    if (row["star"] == 2 && row["method"] == "hot22-wx") {
      EXPECT_LT(row["star_l1_vs_cvt"].get<double>(), -5.0);
      EXPECT_LT(row["inv_l1_vs_cvt"].get<double>(), -5.0);
      ++checked;
    }
  EXPECT_EQ(checked, 2);  // linear and sine
}

TEST(Experiments, ConditionQuickCliJson) {
  const fs::path out = scratch() / "cli", json = scratch() / "condition.json";
  const std::string cmd = std::string(HOT_EXPERIMENTS_BINARY) + " condition --quick --json --out " + out.string() +
                          " >" + json.string() + " 2>/dev/null </dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["experiment"], "condition");
  EXPECT_EQ(j["paper"]["cond_dual_cvt"], 254);
  std::map<std::string, nlohmann::json> medians;
  for (const auto& row : j["rows"])
    if (row["seed"] == "all") medians[row["method"].get<std::string>()] = row;
  ASSERT_EQ(medians.size(), 3u);
  const auto& cvt = medians["cvt (median)"];
  const auto& wx = medians["hot22-wx (median)"];
  EXPECT_LT(wx["cond_dual_interior"].get<double>(), cvt["cond_dual_interior"].get<double>());
  EXPECT_GT(wx["min_dual_edge"].get<double>(), cvt["min_dual_edge"].get<double>());
  EXPECT_TRUE(fs::exists(out / "condition" / "result.json"));
  EXPECT_TRUE(fs::exists(out / "condition" / "condition.svg"));
}

// ---- the executable ---------------------------------------------------------------------------------------

// hot_experiments --help names every experiment, one per line ("  NAME: ..."; make-results.sh reads them); an
// unknown name is a usage error.
TEST(ExperimentsCli, HelpListsEveryExperiment) {
  const fs::path out = scratch() / "help.txt";
  const std::string bin = HOT_EXPERIMENTS_BINARY;
  int status = std::system((bin + " --help >" + out.string() + " 2>&1 </dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream in(out);
  std::stringstream help;
  help << in.rdbuf();
  EXPECT_NE(help.str().find("Usage"), std::string::npos) << help.str();
  for (const auto& e : registry())
    EXPECT_NE(help.str().find(std::string("\n  ") + e.name + ": "), std::string::npos) << e.name << "\n" << help.str();
  status = std::system((bin + " nosuch >/dev/null 2>&1 </dev/null").c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
}

// A signal stops a run after its current step, as for hot optimize: the rows so far are written to
// NAME/result.json, and the exit code is 128 + the signal.
TEST(ExperimentsCli, SigtermWritesTheRowsSoFarAndExitsWith128PlusTheSignal) {
  const fs::path out = scratch() / "signal";
  fs::remove_all(out);
  std::vector<std::string> argv = {HOT_EXPERIMENTS_BINARY, "laplace", "--quick", "--json", "--out", out.string()};
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  std::ifstream in(out / "laplace" / "result.json");
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["experiment"], "laplace");
}
