// Section 5, "Accuracy & Extensions": L1 and Linf errors of the diagonal Hodge stars *k and their inverses on
// a linear and a non-linear function, on a non-convex 2D domain, CVT and ODT meshes vs *k-HOT22 meshes (one
// per k, optimised for *k: weights only from the CVT mesh, and weights and positions).
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <array>
#include <limits>
#include <map>

#include "experiments_2d.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "report/plot.hpp"
#include "report/svg.hpp"

namespace hot::experiments {

namespace {

struct Field {
  const char* name;
  ScalarField f;
};

struct StarNorms {
  double star_l1 = 0, star_linf = 0, inv_l1 = 0, inv_linf = 0, ep_l1 = 0, ep_linf = 0;
};

StarNorms star_norms(const Mesh& mesh, int k, const ScalarField& f, bool include_boundary) {
  const Complex cx = build_complex(mesh);
  const PrimalDual geom = primal_dual_geometry(mesh, cx);
  HodgeStarErrorOptions o;
  o.include_boundary = include_boundary;
  const HodgeStarErrors e = hodge_star_errors(mesh, cx, geom, k, f, o);
  return {e.star_cochain.l1, e.star_cochain.linf, e.inverse_cochain.l1, e.inverse_cochain.linf, e.star.l1, e.star.linf};
}

}  // namespace

namespace {

// A mesh of one row, by method name.
struct NamedRun {
  const char* name;
  const MeshRun* run;
};

// One run of the experiment: per seed the CVT and ODT meshes and, per star k, the *k-HOT22 meshes from the
// CVT one; the first seed's rows are the table, every seed feeds the summary notes.
class StarsExperiment {
 public:
  explicit StarsExperiment(const Options& options)
      : options_(options),
        vertices_(options.quick ? 200 : 500),
        baseline_iterations_(options.quick ? 100 : 300),
        hot_iterations_(options.quick ? 60 : 200),
        domain_(l_shape_domain()),
        dir_(output_dir(options, "stars")),
        seeds_(options.quick ? 1 : 5) {
    result_.experiment = "stars";
    result_.columns = {"star",     "field",          "method",           "star_l1",       "star_linf",      "inv_l1",
                       "inv_linf", "star_l1_vs_cvt", "star_linf_vs_cvt", "inv_l1_vs_cvt", "inv_linf_vs_cvt"};
    result_.paper = {{"claim",
                      "*k-HOT: 5% to 35% lower L1 and Linf errors of *k and (*k)^-1, linear and "
                      "non-linear functions, 2D non-convex domains, even without full convergence"},
                     {"improvement_percent_min", 5},
                     {"improvement_percent_max", 35}};
  }

  Result run() {
    for (int si = 0; si < seeds_ && !stopped(options_); ++si) run_seed(si);
    if (!categories_.empty()) {
      plot::BarChartOptions bo;
      bo.title =
          "L1 error of *k and (*k)^-1 relative to CVT (1 = CVT), L-shape, " + std::to_string(vertices_) + " vertices";
      bo.y_label = "L1 error / L1 error of CVT";
      bo.width = 1000;
      result_.files.push_back(
          write_output(dir_, "stars_l1_vs_cvt.svg", plot::bar_chart_svg(categories_, {bar_odt_, bar_w_, bar_wx_}, bo)));
    }
    add_summary_notes();
    add_setting_notes();
    return std::move(result_);
  }

 private:
  const Options& options_;
  const int vertices_;
  const int baseline_iterations_;
  const int hot_iterations_;
  const std::unique_ptr<Domain> domain_;
  const std::string dir_;
  const Field fields_[2] = {{"linear", linear_field({1.0, 0.5, 0.0}, 0.25)}, {"sine", sine_field()}};
  // Changes vs CVT (percent) of the four norms, per method and star, over every seed and both fields.
  std::map<std::string, std::array<std::vector<double>, 3>> changes_;
  plot::Series bar_odt_{"odt", {}, {}}, bar_w_{"*k-hot22-w", {}, {}}, bar_wx_{"*k-hot22-wx", {}, {}};
  std::vector<std::string> categories_;
  const int seeds_;
  Result result_;

  void run_seed(int si) {
    const std::uint64_t seed = options_.seed + std::uint64_t(si);
    const bool table = si == 0;  // the first seed's rows are the table; the others feed the summary
    const std::string tag = "seed " + std::to_string(seed) + ": ";
    const std::vector<double> x0 = initial_points(*domain_, vertices_, seed);
    progress(options_, tag + "cvt");
    const MeshRun cvt = baseline_mesh(*domain_, x0, "cvt", baseline_iterations_, options_);
    if (stopped(options_)) return;
    progress(options_, tag + "odt");
    const MeshRun odt = baseline_mesh(*domain_, x0, "odt", baseline_iterations_, options_);
    if (stopped(options_)) return;
    for (int k = 0; k <= 2 && !stopped(options_); ++k) run_star(k, seed, table, tag, cvt, odt);
  }

  // The *k-HOT22 meshes of one seed (weights; weights and positions) and the rows of every field.
  void run_star(int k, std::uint64_t seed, bool table, const std::string& tag, const MeshRun& cvt, const MeshRun& odt) {
    progress(options_, tag + "*" + std::to_string(k) + "-HOT22 weights");
    const MeshRun w = hot_mesh(*domain_, cvt.mesh, StarMix::single(k), Variables::weights, hot_iterations_, options_);
    if (stopped(options_)) return;
    progress(options_, tag + "*" + std::to_string(k) + "-HOT22 weights and positions");
    const MeshRun wx = hot_mesh(*domain_, cvt.mesh, StarMix::single(k), Variables::both, hot_iterations_, options_);
    if (stopped(options_)) return;
    if (table) {
      SvgOptions so;
      so.title = "*" + std::to_string(k) + "-HOT22 (weights and positions), L-shape, " + std::to_string(vertices_) +
                 " vertices";
      result_.files.push_back(
          write_output(dir_, "mesh_star" + std::to_string(k) + "_hot22-wx.svg", mesh_svg(wx.mesh, wx.neighbors, so)));
    }
    const NamedRun meshes[] = {{"cvt", &cvt}, {"odt", &odt}, {"hot22-w", &w}, {"hot22-wx", &wx}};
    for (const Field& field : fields_) {
      const StarNorms base = star_norms(cvt.mesh, k, field.f, true);
      for (const auto& m : meshes) {
        const StarNorms e = star_norms(m.run->mesh, k, field.f, true);
        const StarNorms ei = star_norms(m.run->mesh, k, field.f, false);
        const StarNorms bi = star_norms(cvt.mesh, k, field.f, false);
        double ch[4];
        nlohmann::ordered_json row = norms_row(k, field, m, base, e, bi, ei, ch);
        row["seed"] = seed;
        if (table) result_.rows.push_back(row);
        if (std::string(m.name) != "cvt")
          for (double c : ch) changes_[m.name][size_t(k)].push_back(c);
      }
      if (table) add_bars(k, field);
    }
  }

  // The row of one mesh: its norms, their changes vs CVT (ch: the four of the table), the interior ones.
  static nlohmann::ordered_json norms_row(int k, const Field& field, const NamedRun& m, const StarNorms& base,
                                          const StarNorms& e, const StarNorms& bi, const StarNorms& ei, double* ch) {
    nlohmann::ordered_json row;
    row["star"] = k;
    row["field"] = field.name;
    row["method"] = m.name;
    row["star_l1"] = e.star_l1;
    row["star_linf"] = e.star_linf;
    row["inv_l1"] = e.inv_l1;
    row["inv_linf"] = e.inv_linf;
    ch[0] = percent_change(base.star_l1, e.star_l1), ch[1] = percent_change(base.star_linf, e.star_linf);
    ch[2] = percent_change(base.inv_l1, e.inv_l1), ch[3] = percent_change(base.inv_linf, e.inv_linf);
    const char* keys[4] = {"star_l1_vs_cvt", "star_linf_vs_cvt", "inv_l1_vs_cvt", "inv_linf_vs_cvt"};
    for (int c = 0; c < 4; ++c)
      row[keys[c]] = std::isfinite(ch[c]) ? nlohmann::ordered_json(ch[c]) : nlohmann::ordered_json();
    // the paper's E_p (diamond-weighted error density) and the interior-only errors (JSON only)
    row["ep_l1"] = e.ep_l1;
    row["ep_linf"] = e.ep_linf;
    row["interior_star_l1"] = ei.star_l1;
    row["interior_star_linf"] = ei.star_linf;
    row["interior_inv_l1"] = ei.inv_l1;
    row["interior_inv_linf"] = ei.inv_linf;
    row["interior_star_l1_vs_cvt"] = percent_change(bi.star_l1, ei.star_l1);
    row["interior_star_linf_vs_cvt"] = percent_change(bi.star_linf, ei.star_linf);
    row["interior_inv_l1_vs_cvt"] = percent_change(bi.inv_l1, ei.inv_l1);
    row["interior_inv_linf_vs_cvt"] = percent_change(bi.inv_linf, ei.inv_linf);
    row["seconds"] = m.run->seconds;
    return row;
  }

  // bars: L1 of *k and of its inverse relative to CVT (from the last four table rows)
  void add_bars(int k, const Field& field) {
    for (int inv = 0; inv < 2; ++inv) {
      categories_.push_back(std::string(inv ? "inv *" : "*") + std::to_string(k) + " " + field.name);
      const std::string key = inv ? "inv_l1" : "star_l1";
      const size_t first = result_.rows.size() - 4;
      const double c0 = result_.rows[first][key].get<double>();
      bar_odt_.y.push_back(result_.rows[first + 1][key].get<double>() / c0);
      bar_w_.y.push_back(result_.rows[first + 2][key].get<double>() / c0);
      bar_wx_.y.push_back(result_.rows[first + 3][key].get<double>() / c0);
    }
  }

  void add_summary_notes() {
    for (const char* method : {"hot22-wx", "hot22-w", "odt"}) {
      if (!changes_.count(method)) continue;
      std::string line =
          std::string(method) + " vs CVT over " + std::to_string(seeds_) + " seed(s), 2 fields, 4 norms:";
      for (int k = 0; k <= 2; ++k) {
        std::vector<double> c = changes_[method][size_t(k)];
        if (c.empty()) continue;
        std::sort(c.begin(), c.end());
        int better = 0;
        for (double v : c) better += v < 0;
        char buf[200];
        std::snprintf(buf, sizeof buf, " *%d: %d of %zu lower, median %+.1f%%, range %+.1f%% .. %+.1f%%;", k, better,
                      c.size(), c[c.size() / 2], c.front(), c.back());
        line += buf;
      }
      result_.notes.push_back(line + " (negative = improvement)");
    }
  }

  void add_setting_notes() {
    char buf[500];
    std::snprintf(buf, sizeof buf,
                  "domain: %s ([0,1]^2 \\ (1/2,1]^2, `--domain lshape`); %d vertices (samples of --seed: the table; "
                  "the summary notes: %d seeds from it); CVT / ODT: %d iterations; *k-HOT22/|M| from the CVT "
                  "mesh, at most %d iterations, a separate mesh per k (w: weights only, wx: weights and positions)",
                  domain_->name().c_str(), vertices_, seeds_, baseline_iterations_, hot_iterations_);
    result_.notes.push_back(buf);
    result_.notes.push_back(
        "star_*: error of the diagonal *k applied to the exact primal cochain, a_s = |(|*s|/|s|) int_s f - "
        "int_*s f| (an error of integrals over dual cells); inv_*: error of (*k)^-1 applied to the exact dual "
        "cochain, b_s = |(|s|/|*s|) int_*s f - int_s f|; l1 = sum over all k-simplices (boundary included, DEC "
        "closure of boundary dual cells), linf = max (hodge_star_errors: star_cochain, inverse_cochain)");
    result_.notes.push_back(
        "fields: linear f = x + y/2 + 1/4 and non-linear f = sin(2x) cos(3y), taken as the component of the "
        "k-form along each simplex (Eq. 4); *_vs_cvt: percent change vs the CVT mesh; the JSON rows also carry "
        "the paper's diamond-weighted E_p (ep_l1, ep_linf, identical for *k and its inverse) and the "
        "interior-only (boundary simplices skipped) errors");
  }
};

}  // namespace

Result stars(const Options& options) { return StarsExperiment(options).run(); }

}  // namespace hot::experiments
