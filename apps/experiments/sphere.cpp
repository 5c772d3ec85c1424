// Fig. 9 of the paper: an ODT tetrahedral mesh of the unit ball, then *3-HOT_{2,2} optimisation of the
// weights only (hot-w), the positions only (hot-x) and both (hot-wx); with the baselines users have today in
// the same run: CGAL Mesh_3's refinement alone, lloyd_optimize_mesh_3, odt_optimize_mesh_3, exude_mesh_3,
// odt+exude, and hot's own ODT. Every row gets the same quality columns (add_tet_quality).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "hot/core/dihedral.hpp"
#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "experiments/experiments.hpp"
#include "experiments/experiments_3d.hpp"
#include "common.hpp"
#include "hot/io/io.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stats.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot::experiments {

namespace {

std::string size_tag(double h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "h%g", h);
  return buf;
}

}  // namespace

namespace {

// A start of the HOT rows: the vertices of an ODT mesh.
struct Start {
  std::string name;
  std::vector<double> positions;
};

const std::pair<const char*, Variables> kVariants[] = {
    {"hot-w", Variables::weights}, {"hot-x", Variables::positions}, {"hot-wx", Variables::both}};

// One run of the experiment: the rows and notes as they are made, the dihedral angles of the main size.
class SphereExperiment {
 public:
  explicit SphereExperiment(const Options& options)
      : options_(options),
        sweep_(options.quick ? std::vector<double>{} : std::vector<double>{0.3, 0.25, 0.22, 0.15, 0.12, 0.1}),
        hot_iterations_(options.quick ? 200 : 500),
        odt_iterations_(options.quick ? 50 : 100) {
    r_.experiment = "sphere";
    r_.columns = {"part",
                  "size",
                  "method",
                  "start",
                  "star",
                  "vertices",
                  "tetrahedra",
                  "outcentered",
                  "outcentered_interior",
                  "negative_dual_edges",
                  "min_dual_edge",
                  "far_circumcenters",
                  "min_dihedral",
                  "max_dihedral",
                  "slivers",
                  "iterations",
                  "seconds"};
    r_.paper = {{"figure", "9"},
                {"odt_outcentered", 206},
                {"hot_w_outcentered", 52},
                {"hot_x_outcentered", 118},
                {"hot_wx_outcentered", 30},
                {"relative", {{"w", 52.0 / 206}, {"x", 118.0 / 206}, {"wx", 30.0 / 206}}},
                {"mesh_size", "not stated (the figure suggests a few hundred vertices)"}};
    dir_ = output_dir(options, "sphere");
    try {
      tool_ = hot_mesh3_path(options);
    } catch (const Error& e) {
      r_.notes.push_back(std::string("no CGAL Mesh_3 baselines: ") + e.what() +
                         "; the HOT rows start from hot's own ODT mesh instead");
    }
    domain_ = make_domain("ball");
  }

  Result run() {
    for (size_t run = 0; run < 1 + sweep_.size() && !stopped(options_); ++run) run_size(run);
    if (!histogram_.empty()) {
      const std::string file = dir_ + "/dihedral_histogram.svg";
      write_file_atomically(file, dihedral_histogram_svg(histogram_, "Dihedral angles, unit ball, h = " +
                                                                         std::to_string(kMainSize).substr(0, 4)));
      r_.files.push_back(file);
    }
    add_ratio_notes();
    add_setting_notes();
    return std::move(r_);
  }

 private:
  // The main size (all rows), then (full run) a sweep of sizes with the ODT start and the three HOT variants.
  static constexpr double kMainSize = 0.2;  // 485 vertices, ~2100 tets: about the paper's mesh (206 outcentred at ~12%)
  static constexpr int kCgalIterations =
      100;  // CGAL's default max_iteration_number is 0 (= until converged); fixed here
  const Options& options_;
  const std::vector<double> sweep_;
  const int hot_iterations_;
  const int odt_iterations_;
  Result r_;
  std::string dir_, tool_;
  std::unique_ptr<Domain> domain_;
  std::vector<HistogramSeries> histogram_;
  std::string part_ = "main";

  void add_row(double size, const std::string& method, const std::string& start, int star, const Mesh& mesh,
               int iterations, double seconds, bool histogram_series) {
    nlohmann::ordered_json row;
    row["part"] = part_;
    row["size"] = size;
    row["method"] = method;
    row["start"] = start;
    row["star"] = star >= 0 ? nlohmann::ordered_json(star) : nlohmann::ordered_json();
    add_tet_quality(row, mesh);
    row["iterations"] = iterations;
    row["seconds"] = seconds;
    r_.rows.push_back(row);
    if (histogram_series) histogram_.push_back({method, dihedral_angles_degrees(mesh)});
  }

  // Size h (run 0: the main size): the CGAL baselines, hot's own ODT, the HOT rows from each start.
  void run_size(size_t run) {
    const bool main_run = run == 0;
    const double h = main_run ? kMainSize : sweep_[run - 1];
    const std::string tag = size_tag(h);
    part_ = main_run ? "main" : "size";
    std::vector<double> cgal_odt_positions;
    int target_vertices = 0;
    if (!tool_.empty()) cgal_baselines(h, tag, main_run, cgal_odt_positions, target_vertices);
    if (stopped(options_)) return;
    // ---- hot's own ODT from seeded random vertices, as many as CGAL's mesh has (or ~ h^-3 without CGAL) ----
    if (target_vertices == 0) target_vertices = std::max(50, int(485.0 * std::pow(0.2 / h, 3)));
    std::vector<double> own_odt_positions;
    if (main_run || tool_.empty()) own_odt_positions = own_odt(h, tag, main_run, target_vertices);
    if (stopped(options_)) return;
    // ---- HOT: *3-HOT22 in the weights, the positions, both ----
    std::vector<Start> starts;
    if (!cgal_odt_positions.empty()) starts.push_back({"cgal-odt", cgal_odt_positions});
    if (main_run || cgal_odt_positions.empty()) starts.push_back({"hot-odt", own_odt_positions});
    for (auto& s : starts) hot_rows(h, tag, s, main_run, s.name == starts.front().name);
  }

  // ---- CGAL Mesh_3 baselines ---- (the ODT mesh's vertices: the cgal-odt start)
  void cgal_baselines(double h, const std::string& tag, bool main_run, std::vector<double>& cgal_odt_positions,
                      int& target_vertices) {
    const std::vector<std::string> cgal_methods =
        main_run ? std::vector<std::string>{"none", "lloyd", "odt", "exude", "odt+exude"}
                 : std::vector<std::string>{"odt"};
    for (const auto& m : cgal_methods) {
      if (stopped(options_)) break;
      progress(options_, "sphere " + tag + ": CGAL Mesh_3 " + m);
      Mesh3Request req;
      req.size = h;
      req.optimize = m;
      req.iterations = kCgalIterations;
      req.seed = options_.seed;
      std::string file_tag = m;
      if (file_tag == "odt+exude") file_tag = "odt_exude";
      req.output = dir_ + "/" + tag + "_cgal_" + file_tag + ".mesh";
      const Mesh3Output out = run_mesh3(tool_, req);
      const Mesh mesh = read_tet_mesh(req.output);
      const bool optimised = m != "none";
      add_row(h, "cgal-" + m, m == "none" ? "-" : "cgal-none", -1, mesh,
              optimised && m != "exude" ? kCgalIterations : 0, optimised ? out.seconds_optimize : out.seconds_mesh,
              main_run);
      if (main_run) r_.files.push_back(req.output);
      if (m == "odt") {
        cgal_odt_positions = mesh.positions;
        target_vertices = mesh.num_vertices();
      }
    }
  }

  // hot's own ODT of target_vertices seeded random vertices; returns its vertices (the hot-odt start).
  std::vector<double> own_odt(double h, const std::string& tag, bool main_run, int target_vertices) {
    progress(options_, "sphere " + tag + ": hot ODT");
    OptimizeOptions o;
    o.method = Method::odt;
    o.iterations = odt_iterations_;
    o.mix = StarMix::single(3);
    o.stop = options_.stop;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<double> x = initial_points(*domain_, target_vertices, options_.seed);
    const OptimizeResult res = optimize_mesh(*domain_, x, {}, o);
    const double secs = seconds_since(t0);
    add_row(h, "hot-odt", "random", -1, res.mesh, int(res.history.size()), secs, main_run);
    if (main_run) {
      const std::string file = dir_ + "/" + tag + "_hot_odt.mesh";
      write_mesh(file, res.mesh);
      r_.files.push_back(file);
    }
    return res.mesh.positions;
  }

  // The three HOT variants from start s (and, in the full run's main size from the first start, the other
  // stars and fixed iteration counts).
  void hot_rows(double h, const std::string& tag, Start& s, bool main_run, bool first_start) {
    snap_to_unit_sphere(s.positions);
    s.positions = spatially_sorted(3, s.positions);
    // The start as the optimiser sees it: the Delaunay triangulation of the vertices restricted to the
    // ball (CGAL's mesh keeps only the tetrahedra whose circumcentre is inside the ball).
    if (s.name == "cgal-odt") {
      const RestrictedTriangulation rt =
          restricted_regular_triangulation(*domain_, s.positions, std::vector<double>(s.positions.size() / 3, 0.0));
      add_row(h, "delaunay", s.name, -1, rt.mesh, 0, 0.0, false);
    }
    for (const auto& [label, vars] : kVariants)
      if (!stopped(options_)) run_hot(h, tag, s, label, vars, 3, hot_iterations_, main_run && first_start);
    if (main_run && first_start && !options_.quick) {
      // Which star: the paper's caption says only HOT_{2,2}.
      part_ = "star";
      for (int star : {0, 1, 2})
        for (const auto& [label, vars] : kVariants)
          if (!stopped(options_)) run_hot(h, tag, s, label, vars, star, hot_iterations_, false);
      // Iteration counts: the paper does not give them.
      part_ = "iterations";
      for (int limit : {10, 30, 100})
        for (const auto& [label, vars] : kVariants)
          if (!stopped(options_)) run_hot(h, tag, s, label, vars, 3, limit, false);
      part_ = "main";
    }
  }

  // One HOT row: *star-HOT22 in `vars` from start s; the primary rows' meshes are written.
  void run_hot(double h, const std::string& tag, const Start& s, const std::string& label, Variables vars, int star,
               int iteration_limit, bool primary) {
    progress(options_, "sphere " + tag + ": " + label + " *" + std::to_string(star) + " from " + s.name);
    OptimizeOptions o;
    o.method = Method::hot;
    o.init_iterations = 0;
    o.relative_tolerance = 1e-7;  // the experiments' rule: per-iteration relative decrease
    o.window = 1;
    o.iterations = iteration_limit;
    o.variables = vars;
    o.mix = StarMix::single(star);
    o.stop = options_.stop;
    const auto t0 = std::chrono::steady_clock::now();
    const OptimizeResult res = optimize_mesh(*domain_, s.positions, {}, o);
    const double secs = seconds_since(t0);
    int iterations = 0;
    for (const auto& rec : res.history) iterations = std::max(iterations, rec.iteration);
    add_row(h, label, s.name, star, res.mesh, iterations, secs, primary);
    if (primary) {
      const std::string file = dir_ + "/" + tag + "_" + label + ".mesh";
      write_mesh(file, res.mesh);
      r_.files.push_back(file);
      write_mesh(dir_ + "/" + tag + "_" + label + ".vtu", res.mesh, simplex_quality_fields(res.mesh));
      r_.files.push_back(dir_ + "/" + tag + "_" + label + ".vtu");
    }
  }

  // The paper's claims are relative to the ODT start: outcentred ratios per size and start.
  void add_ratio_notes() {
    char buf[512];
    for (const auto& base : r_.rows) {
      const std::string bm = base["method"].get<std::string>();
      if (base["part"] == "star" || base["part"] == "iterations") continue;
      if (!(bm == "delaunay" || (bm == "hot-odt" && base["start"] == "random"))) continue;
      const std::string start = bm == "delaunay" ? base["start"].get<std::string>() : "hot-odt";
      double ratio[3] = {-1, -1, -1};
      for (const auto& row : r_.rows) {
        if (row["part"] != base["part"] || row["size"] != base["size"] || row["start"] != start) continue;
        const std::string m = row["method"].get<std::string>();
        const int k = m == "hot-w" ? 0 : m == "hot-x" ? 1 : m == "hot-wx" ? 2 : -1;
        if (k >= 0) ratio[k] = double(row["outcentered"].get<int>()) / std::max(1, base["outcentered"].get<int>());
      }
      if (ratio[0] < 0) continue;
      std::snprintf(buf, sizeof buf,
                    "h = %g, start %s: %d of %d tets outcentred (%.1f%%); w x%.3f, x x%.3f, wx x%.3f of it (paper "
                    "x%.3f, x%.3f, x%.3f)",
                    base["size"].get<double>(), start.c_str(), base["outcentered"].get<int>(),
                    base["tetrahedra"].get<int>(),
                    100.0 * base["outcentered"].get<int>() / std::max(1, base["tetrahedra"].get<int>()), ratio[0],
                    ratio[1], ratio[2], 52.0 / 206, 118.0 / 206, 30.0 / 206);
      r_.notes.push_back(buf);
    }
  }

  void add_setting_notes() {
    char buf[512];
    if (!tool_.empty()) {
      std::snprintf(buf, sizeof buf,
                    "CGAL Mesh_3 ball: facet_angle 25, facet_size = cell_size = h, facet_distance h/10, radius-edge 3, "
                    "no perturb/exude during refinement; lloyd/odt iteration limit %d (column iterations); seed %llu",
                    kCgalIterations, static_cast<unsigned long long>(options_.seed));
      r_.notes.push_back(buf);
    }
    std::snprintf(
        buf, sizeof buf,
        "HOT rows: *3-HOT22/|M| (the star whose dual vertex is the tet circumcentre: it targets outcentredness), "
        "ghost dual vertices at the boundary, L-BFGS (M = 7), at most %d outer iterations, tolerance 1e-7, "
        "from zero weights, no CVT/ODT initialisation",
        hot_iterations_);
    r_.notes.push_back(buf);
    r_.notes.push_back(
        "start: the HOT rows start from CGAL's ODT mesh (its vertices, re-triangulated: Delaunay restricted to the "
        "ball, row `delaunay`) because CGAL's odt_optimize_mesh_3 is the ODT of Tournois et al. 2009 the paper cites; "
        "rows with start hot-odt start from hot's own ODT of as many random vertices instead");
    r_.notes.push_back(
        "seconds: the optimisation only (cgal-none: the Delaunay refinement); CGAL's exuded meshes are regular "
        "triangulations of weighted points (sliver exudation changes the weights): hot_mesh3 writes those weights "
        "beside the mesh (.sol) and they are measured with them");
    r_.notes.push_back(
        "outcentered_interior: outcentred tets none of whose vertices is on the boundary; slivers: tets with a "
        "dihedral angle < 10 degrees");
  }
};

}  // namespace

Result sphere(const Options& options) { return SphereExperiment(options).run(); }

}  // namespace hot::experiments
