// Helpers of the 3D experiments (apps/experiments/experiments_3d.hpp).
#include <cstring>
#include <cerrno>
#include <sys/wait.h>
#include <spawn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "hot/core/predicates.hpp"
#include "hot/core/dihedral.hpp"
#include "hot/core/error.hpp"
#include "experiments/experiments_3d.hpp"
#include "hot/core/geometry.hpp"
#include "hot/io/io.hpp"
#include "report/plot.hpp"
#include "hot/core/stats.hpp"

namespace hot::experiments {

Mesh3Output parse_mesh3_output(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    const size_t p = line.find_first_not_of(" \t\r");
    if (p != std::string::npos && line[p] == '{') last = line.substr(p);
  }
  if (last.empty()) throw Error("hot_mesh3 printed no JSON line; its output was:\n" + text);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(last);
  } catch (const nlohmann::json::exception& e) {
    throw Error("hot_mesh3 printed malformed JSON (" + std::string(e.what()) + "): " + last);
  }
  Mesh3Output out;
  auto number = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key) || !j[key].is_number())
      throw Error(std::string("hot_mesh3 output lacks a numeric \"") + key + "\": " + last);
    return j[key];
  };
  out.vertices = number("vertices").get<int>();
  out.tetrahedra = number("tetrahedra").get<int>();
  out.seconds_mesh = number("seconds_mesh").get<double>();
  out.seconds_optimize = number("seconds_optimize").get<double>();
  if (out.vertices < 0 || out.tetrahedra < 0) throw Error("hot_mesh3 output has negative counts: " + last);
  return out;
}

namespace {
std::string number_string(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::vector<std::string> mesh3_arguments(const std::string& tool, const Mesh3Request& r) {
  return {tool,
          "--domain",
          r.domain,
          "--size",
          number_string(r.size),
          "--optimize",
          r.optimize,
          "--iterations",
          std::to_string(r.iterations),
          "--seed",
          std::to_string(r.seed),
          "-o",
          r.output};
}

// Runs argv[0] with its arguments (no shell: nothing in them is interpreted), standard output and error
// captured together; returns the exit status (-1 when it could not start or died of a signal).
int run_program(const std::vector<std::string>& argv, std::string& output) {
  int fd[2];
  if (pipe(fd) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  posix_spawn_file_actions_adddup2(&actions, fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fd[1], 2);
  posix_spawn_file_actions_addclose(&actions, fd[1]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fd[1]);
  if (spawned != 0) {
    close(fd[0]);
    output = std::string("cannot start ") + argv[0] + ": " + std::strerror(spawned);
    return -1;
  }
  char buf[4096];
  ssize_t got;
  while ((got = read(fd[0], buf, sizeof buf)) > 0 || (got < 0 && errno == EINTR))
    if (got > 0) output.append(buf, size_t(got));
  close(fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Mesh3Output run_mesh3(const std::string& tool, const Mesh3Request& r) {
  if (r.output.empty()) throw Error("run_mesh3: no output file");
  const std::vector<std::string> argv = mesh3_arguments(tool, r);
  std::string text;
  const int status = run_program(argv, text);
  if (status != 0) {
    std::string cmd;
    for (const std::string& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    throw Error("`" + cmd + "` failed (status " + std::to_string(status) + "):\n" + text);
  }
  return parse_mesh3_output(text);
}

Mesh read_tet_mesh(const std::string& path) {
  Mesh mesh = read_mesh(path);
  if (mesh.dim != 3 || mesh.ambient_dim != 3) throw InputError(path, 0, "expected a tetrahedral mesh");
  const int n = mesh.num_vertices();
  std::vector<int> id(size_t(n), -1);
  for (int v : mesh.simplices) id[size_t(v)] = 0;
  int kept = 0;
  for (int i = 0; i < n; ++i)
    if (id[size_t(i)] == 0) id[size_t(i)] = kept++;
  if (kept != n) {
    Mesh out;
    out.dim = out.ambient_dim = 3;
    out.positions.resize(size_t(kept) * 3);
    out.weights.assign(size_t(kept), 0.0);
    for (int i = 0; i < n; ++i)
      if (id[size_t(i)] >= 0) {
        std::copy_n(mesh.point(i), 3, out.point(id[size_t(i)]));
        if (!mesh.weights.empty()) out.weights[size_t(id[size_t(i)])] = mesh.weights[size_t(i)];
      }
    out.simplices = mesh.simplices;
    for (int& v : out.simplices) v = id[size_t(v)];
    mesh = std::move(out);
  }
  if (mesh.weights.empty()) mesh.weights.assign(size_t(mesh.num_vertices()), 0.0);
  validate_mesh(mesh, path);
  orient_positively(mesh);
  return mesh;
}

int snap_to_unit_sphere(std::vector<double>& x, double tolerance) {
  int moved = 0;
  for (size_t i = 0; i + 3 <= x.size(); i += 3) {
    const double r = std::sqrt(x[i] * x[i] + x[i + 1] * x[i + 1] + x[i + 2] * x[i + 2]);
    if (r > 0 && std::abs(r - 1) <= tolerance) {
      if (r != 1) ++moved;
      for (int c = 0; c < 3; ++c) x[i + size_t(c)] /= r;
    }
  }
  return moved;
}

void add_tet_quality(nlohmann::ordered_json& row, const Mesh& mesh) {
  StatsOptions so;
  so.hot11 = false;
  const MeshStats st = mesh_stats(mesh, so);
  const Complex cx = build_complex(mesh);
  const PrimalDual g = primal_dual_geometry(mesh, cx);
  int interior = 0;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const double* b = g.circumcenter_barycentric.data() + size_t(4) * size_t(t);
    if (!is_outcentered(b, 4)) continue;
    bool touches = false;
    for (int a = 0; a < 4; ++a) touches = touches || cx.boundary[0][size_t(mesh.simplex(t)[a])];
    if (!touches) ++interior;
  }
  const DihedralRange dr = dihedral_range(mesh);
  row["vertices"] = st.vertices - st.hidden_vertices;
  row["tetrahedra"] = st.simplices;
  row["outcentered"] = st.outcentered;
  row["outcentered_interior"] = interior;
  row["negative_dual_edges"] = st.negative_dual_edges;
  row["min_dual_edge"] = st.min_dual_edge;
  row["far_circumcenters"] = st.far_circumcenters;
  row["min_dihedral"] = dr.min_degrees;
  row["max_dihedral"] = dr.max_degrees;
  row["slivers"] = dr.below_10;
}

std::string dihedral_histogram_svg(const std::vector<HistogramSeries>& series, const std::string& title, int bins) {
  bins = std::max(bins, 1);
  std::vector<plot::Series> curves;
  for (const auto& s : series) {
    plot::Series c{s.name, std::vector<double>(size_t(bins)), std::vector<double>(size_t(bins), 0.0)};
    for (int b = 0; b < bins; ++b) c.x[size_t(b)] = 180.0 * (b + 0.5) / bins;  // bin centres
    for (double v : s.values)
      if (std::isfinite(v)) c.y[size_t(std::clamp(int(v / 180.0 * bins), 0, bins - 1))] += 1;
    for (double& f : c.y) f /= double(std::max<size_t>(s.values.size(), 1));
    curves.push_back(std::move(c));
  }
  plot::LinePlotOptions o;
  o.title = title;
  o.x_label = "dihedral angle (degrees)";
  o.y_label = "fraction of angles";
  o.markers = false;
  return plot::line_plot_svg(curves, o);
}

std::string find_data_file(const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(fs::path(relative), ec)) return relative;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path candidate = self.parent_path().parent_path() / relative;
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return "";
}

}  // namespace hot::experiments
