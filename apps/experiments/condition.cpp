// Section 5, "Laplace & Laplace-Beltrami operators": condition numbers of the Dirichlet Laplacians of primal
// and dual 0-forms on a ~200-vertex mesh of a non-convex domain, CVT vs *1-HOT22 (weights; weights and
// positions), and the minimum dual edge length.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiments_2d.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "report/plot.hpp"
#include "report/svg.hpp"

namespace hot::experiments {

namespace {

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

const char* const kMetrics[] = {"cond_primal",    "cond_primal_mass",   "cond_dual",
                                "cond_dual_mass", "cond_dual_interior", "cond_dual_interior_mass",
                                "min_dual_edge",  "min_dual_edge_rel",  "outcentred"};

}  // namespace

namespace {

const char* const kMethods[] = {"cvt", "hot22-w", "hot22-wx"};

// The row of one mesh: its condition numbers and dual quality.
nlohmann::ordered_json row_of(const std::string& method, int seed, const Mesh& mesh) {
  const ConditionVariants c = laplacian_conditions(mesh);
  const DualQuality q = dual_quality(mesh);
  nlohmann::ordered_json row;
  row["method"] = method;
  row["seed"] = seed;
  row["vertices"] = mesh.num_vertices() - q.hidden;
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  row["cond_primal"] = num(c.primal);
  row["cond_primal_mass"] = num(c.primal_mass);
  row["cond_dual"] = num(c.dual_ghost);
  row["cond_dual_mass"] = num(c.dual_ghost_mass);
  row["cond_dual_interior"] = num(c.dual_interior);
  row["cond_dual_interior_mass"] = num(c.dual_interior_mass);
  row["min_dual_edge"] = q.min_dual_edge;
  row["min_dual_edge_rel"] = q.mean_edge > 0 ? q.min_dual_edge / q.mean_edge : 0.0;
  row["outcentred"] = q.outcentered;
  row["negative_dual_edges"] = q.negative_dual_edges;
  row["primal_indefinite"] = c.primal_indefinite;
  row["dual_indefinite"] = c.dual_indefinite;
  return row;
}

// One run of the experiment: per seed the CVT mesh and the two HOT meshes from it, then the medians.
class ConditionExperiment {
 public:
  explicit ConditionExperiment(const Options& options)
      : options_(options),
        seeds_(options.quick ? 5 : 20),
        baseline_iterations_(options.quick ? 100 : 300),
        hot_iterations_(options.quick ? 60 : 200),
        domain_(l_shape_domain()),
        dir_(output_dir(options, "condition")) {
    result_.experiment = "condition";
    result_.columns = {"method",
                       "seed",
                       "vertices",
                       "cond_primal",
                       "cond_primal_mass",
                       "cond_dual",
                       "cond_dual_mass",
                       "cond_dual_interior",
                       "cond_dual_interior_mass",
                       "min_dual_edge",
                       "min_dual_edge_rel",
                       "outcentred"};
    result_.paper = {{"vertices", 200},
                     {"domain", "non-convex 2D test domain (inset of Section 5; not reproduced exactly)"},
                     {"cond_primal_reduction_percent", 5},
                     {"cond_dual_cvt", 254},
                     {"cond_dual_hot", 90},
                     {"min_dual_edge_cvt", 2.0e-3},
                     {"min_dual_edge_hot", 1.5e-2}};
  }

  Result run() {
    for (int s = 0; s < seeds_ && !stopped(options_); ++s) run_seed(s);
    if (!per_method_[0].empty()) {
      add_median_rows();
      add_median_notes_and_chart();
    }
    add_setting_notes();
    return std::move(result_);
  }

 private:
  static constexpr int kVertices = 200;
  const Options& options_;
  const int seeds_;
  const int baseline_iterations_;
  const int hot_iterations_;
  const std::unique_ptr<Domain> domain_;
  const std::string dir_;
  Result result_;
  std::vector<std::vector<nlohmann::ordered_json>> per_method_ = std::vector<std::vector<nlohmann::ordered_json>>(3);

  // Seed options.seed + s: the three meshes' rows (the first seed's meshes and pictures written).
  void run_seed(int s) {
    const int vertices = kVertices;
    const std::uint64_t seed = options_.seed + std::uint64_t(s);
    progress(options_, "seed " + std::to_string(seed) + ": cvt");
    const MeshRun cvt =
        baseline_mesh(*domain_, initial_points(*domain_, vertices, seed), "cvt", baseline_iterations_, options_);
    if (stopped(options_)) return;
    std::vector<const Mesh*> meshes = {&cvt.mesh};
    progress(options_, "seed " + std::to_string(seed) + ": *1-HOT22 weights");
    const MeshRun w = hot_mesh(*domain_, cvt.mesh, StarMix::single(1), Variables::weights, hot_iterations_, options_);
    if (stopped(options_)) return;
    progress(options_, "seed " + std::to_string(seed) + ": *1-HOT22 weights and positions");
    const MeshRun wx = hot_mesh(*domain_, cvt.mesh, StarMix::single(1), Variables::both, hot_iterations_, options_);
    if (stopped(options_)) return;
    const MeshRun* runs[] = {&cvt, &w, &wx};
    for (int k = 0; k < 3; ++k) {
      auto row = row_of(kMethods[k], int(seed), runs[k]->mesh);
      row["seconds"] = runs[k]->seconds;
      per_method_[size_t(k)].push_back(row);
      result_.rows.push_back(row);
      if (s == 0) {
        const std::string base = std::string("mesh_") + kMethods[k];
        write_mesh(dir_ + "/" + base + ".mesh", runs[k]->mesh);
        result_.files.push_back(dir_ + "/" + base + ".mesh");
        SvgOptions so;
        so.title = std::string(kMethods[k]) + ", L-shape, " + std::to_string(vertices) + " vertices, seed " +
                   std::to_string(seed);
        result_.files.push_back(write_output(dir_, base + ".svg", mesh_svg(runs[k]->mesh, runs[k]->neighbors, so)));
      }
    }
  }

  // Medians over the seeds, one row per method.
  void add_median_rows() {
    for (int k = 0; k < 3; ++k) {
      nlohmann::ordered_json row;
      row["method"] = std::string(kMethods[k]) + " (median)";
      row["seed"] = "all";
      std::vector<double> verts;
      for (const auto& r : per_method_[size_t(k)]) verts.push_back(r["vertices"].get<double>());
      row["vertices"] = median(verts);
      for (const char* key : kMetrics) {
        std::vector<double> v;
        for (const auto& r : per_method_[size_t(k)]) v.push_back(r[key].is_number() ? r[key].get<double>() : NAN);
        const double med = median(v);
        row[key] = std::isfinite(med) ? nlohmann::ordered_json(med) : nlohmann::ordered_json();
      }
      result_.rows.push_back(row);
    }
  }

  // The medians against the paper's numbers as notes, and a bar chart of the median condition numbers.
  void add_median_notes_and_chart() {
    // A bar chart of the median condition numbers.
    std::vector<std::string> cats = {"primal",          "primal *0-scaled", "dual",
                                     "dual |T|-scaled", "dual interior",    "dual int. |T|-scaled"};
    const char* keys[] = {"cond_primal",    "cond_primal_mass",   "cond_dual",
                          "cond_dual_mass", "cond_dual_interior", "cond_dual_interior_mass"};
    std::vector<plot::Series> series;
    const size_t first_median = result_.rows.size() - 3;
    for (int k = 0; k < 3; ++k) {
      plot::Series s;
      s.label = kMethods[k];
      for (const char* key : keys) {
        const auto& v = result_.rows[first_median + size_t(k)][key];
        s.y.push_back(v.is_number() ? v.get<double>() : NAN);
      }
      series.push_back(s);
    }
    auto med = [&](int k, const char* key) {
      const auto& v = result_.rows[first_median + size_t(k)][key];
      return v.is_number() ? v.get<double>() : NAN;
    };
    for (int k = 1; k < 3; ++k) {
      char buf[600];
      std::snprintf(buf, sizeof buf,
                    "medians, cvt -> %s: primal %.3g -> %.3g (%+.1f%%; paper -5%%), dual interior %.3g -> %.3g, "
                    "dual with ghosts %.3g -> %.3g (paper 254 -> 90), min dual edge %.2e -> %.2e (paper 2.0e-3 -> "
                    "1.5e-2)",
                    kMethods[k], med(0, "cond_primal"), med(k, "cond_primal"),
                    percent_change(med(0, "cond_primal"), med(k, "cond_primal")), med(0, "cond_dual_interior"),
                    med(k, "cond_dual_interior"), med(0, "cond_dual"), med(k, "cond_dual"), med(0, "min_dual_edge"),
                    med(k, "min_dual_edge"));
      result_.notes.push_back(buf);
    }
    plot::BarChartOptions bo;
    bo.title = "Dirichlet Laplacian condition numbers (median over seeds), L-shape, 200 vertices";
    bo.y_label = "condition number";
    bo.log_y = true;
    bo.width = 900;
    result_.files.push_back(write_output(dir_, "condition.svg", plot::bar_chart_svg(cats, series, bo)));
  }

  void add_setting_notes() {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "domain: %s ([0,1]^2 \\ (1/2,1]^2, `--domain lshape`); %d vertices (seeded uniform samples, boundary "
                  "at the interior spacing); %d seeds "
                  "from --seed; CVT: %d Lloyd iterations; HOT: *1-HOT22/|M| from the CVT mesh, at most %d "
                  "iterations, weights only (w) or weights and positions (wx)",
                  domain_->name().c_str(), kVertices, seeds_, baseline_iterations_, hot_iterations_);
    result_.notes.push_back(buf);
    result_.notes.push_back(
        "cond_primal: kappa = lambda_max/lambda_min of L_II = (d0^T *1 d0) restricted to the interior vertices "
        "(boundary vertices eliminated), weighted cotan *1; cond_primal_mass: the same for the generalised "
        "problem L_II x = lambda *0 x (kappa of *0^-1/2 L_II *0^-1/2)");
    result_.notes.push_back(
        "cond_dual: S = d1 (*1)^-1 d1^T on all dual vertices with the DEC ghost dual vertices (boundary-edge "
        "circumcentres) as Dirichlet nodes, dual_dirichlet_system; cond_dual_interior: S over interior dual edges "
        "only, dual vertices of triangles with a boundary edge fixed; *_mass: scaled by the triangle areas |T| "
        "= (*2)^-1");
    result_.notes.push_back(
        "min_dual_edge: smallest signed dual length over interior edges (domain of diameter ~1.4, like the "
        "paper's scale); min_dual_edge_rel: divided by the mean primal edge length");
    result_.notes.push_back("eigenvalues: Spectra Lanczos (largest) and shift-invert at 0 (smallest), see dec.hpp");
  }
};

}  // namespace

Result condition(const Options& options) { return ConditionExperiment(options).run(); }

}  // namespace hot::experiments
