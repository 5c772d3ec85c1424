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

Result stars(const Options& options) {
  Result result;
  result.experiment = "stars";
  result.columns = {"star",          "field",          "method",       "star_l1",     "star_linf",
                    "inv_l1",        "inv_linf",       "star_l1_vs_cvt", "star_linf_vs_cvt", "inv_l1_vs_cvt",
                    "inv_linf_vs_cvt"};
  result.paper = {{"claim", "*k-HOT: 5% to 35% lower L1 and Linf errors of *k and (*k)^-1, linear and "
                            "non-linear functions, 2D non-convex domains, even without full convergence"},
                  {"improvement_percent_min", 5},
                  {"improvement_percent_max", 35}};
  const int vertices = options.quick ? 200 : 500;
  const int baseline_iterations = options.quick ? 100 : 300;
  const int hot_iterations = options.quick ? 60 : 200;
  const auto domain = l_shape_domain();
  const std::string dir = output_dir(options, "stars");
  const Field fields[] = {{"linear", linear_field({1.0, 0.5, 0.0}, 0.25)}, {"sine", sine_field()}};

  // Changes vs CVT (percent) of the four norms, per method and star, over every seed and both fields.
  std::map<std::string, std::array<std::vector<double>, 3>> changes;
  plot::Series bar_odt{"odt", {}, {}}, bar_w{"*k-hot22-w", {}, {}}, bar_wx{"*k-hot22-wx", {}, {}};
  std::vector<std::string> categories;
  const int seeds = options.quick ? 1 : 5;

  for (int si = 0; si < seeds && !stopped(options); ++si) {
  const std::uint64_t seed = options.seed + std::uint64_t(si);
  const bool table = si == 0;  // the first seed's rows are the table; the others feed the summary
  const std::string tag = "seed " + std::to_string(seed) + ": ";
  const std::vector<double> x0 = initial_points(*domain, vertices, seed);
  progress(options, tag + "cvt");
  const MeshRun cvt = baseline_mesh(*domain, x0, "cvt", baseline_iterations, options);
  if (stopped(options)) break;
  progress(options, tag + "odt");
  const MeshRun odt = baseline_mesh(*domain, x0, "odt", baseline_iterations, options);
  if (stopped(options)) break;

  for (int k = 0; k <= 2 && !stopped(options); ++k) {
    progress(options, tag + "*" + std::to_string(k) + "-HOT22 weights");
    const MeshRun w = hot_mesh(*domain, cvt.mesh, StarMix::single(k), Variables::weights, hot_iterations, options);
    if (stopped(options)) break;
    progress(options, tag + "*" + std::to_string(k) + "-HOT22 weights and positions");
    const MeshRun wx = hot_mesh(*domain, cvt.mesh, StarMix::single(k), Variables::both, hot_iterations, options);
    if (stopped(options)) break;
    if (table) {
      SvgOptions so;
      so.title = "*" + std::to_string(k) + "-HOT22 (weights and positions), L-shape, " + std::to_string(vertices) + " vertices";
      result.files.push_back(write_output(dir, "mesh_star" + std::to_string(k) + "_hot22-wx.svg", mesh_svg(wx.mesh, wx.neighbors, so)));
    }
    for (const Field& field : fields) {
      const StarNorms base = star_norms(cvt.mesh, k, field.f, true);
      const struct {
        const char* name;
        const MeshRun* run;
      } meshes[] = {{"cvt", &cvt}, {"odt", &odt}, {"hot22-w", &w}, {"hot22-wx", &wx}};
      for (const auto& m : meshes) {
        const StarNorms e = star_norms(m.run->mesh, k, field.f, true);
        const StarNorms ei = star_norms(m.run->mesh, k, field.f, false);
        const StarNorms bi = star_norms(cvt.mesh, k, field.f, false);
        nlohmann::ordered_json row;
        row["star"] = k;
        row["field"] = field.name;
        row["method"] = m.name;
        row["star_l1"] = e.star_l1;
        row["star_linf"] = e.star_linf;
        row["inv_l1"] = e.inv_l1;
        row["inv_linf"] = e.inv_linf;
        const double ch[4] = {percent_change(base.star_l1, e.star_l1), percent_change(base.star_linf, e.star_linf),
                              percent_change(base.inv_l1, e.inv_l1), percent_change(base.inv_linf, e.inv_linf)};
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
        row["seed"] = seed;
        if (table) result.rows.push_back(row);
        if (std::string(m.name) != "cvt")
          for (double c : ch) changes[m.name][size_t(k)].push_back(c);
      }
      if (!table) continue;
      // bars: L1 of *k and of its inverse relative to CVT
      for (int inv = 0; inv < 2; ++inv) {
        categories.push_back(std::string(inv ? "inv *" : "*") + std::to_string(k) + " " + field.name);
        const std::string key = inv ? "inv_l1" : "star_l1";
        const size_t first = result.rows.size() - 4;
        const double c0 = result.rows[first][key].get<double>();
        bar_odt.y.push_back(result.rows[first + 1][key].get<double>() / c0);
        bar_w.y.push_back(result.rows[first + 2][key].get<double>() / c0);
        bar_wx.y.push_back(result.rows[first + 3][key].get<double>() / c0);
      }
    }
  }
  }

  if (!categories.empty()) {
    plot::BarChartOptions bo;
    bo.title = "L1 error of *k and (*k)^-1 relative to CVT (1 = CVT), L-shape, " + std::to_string(vertices) + " vertices";
    bo.y_label = "L1 error / L1 error of CVT";
    bo.width = 1000;
    result.files.push_back(write_output(dir, "stars_l1_vs_cvt.svg", plot::bar_chart_svg(categories, {bar_odt, bar_w, bar_wx}, bo)));
  }
  for (const char* method : {"hot22-wx", "hot22-w", "odt"}) {
    if (!changes.count(method)) continue;
    std::string line = std::string(method) + " vs CVT over " + std::to_string(seeds) + " seed(s), 2 fields, 4 norms:";
    for (int k = 0; k <= 2; ++k) {
      std::vector<double> c = changes[method][size_t(k)];
      if (c.empty()) continue;
      std::sort(c.begin(), c.end());
      int better = 0;
      for (double v : c) better += v < 0;
      char buf[200];
      std::snprintf(buf, sizeof buf, " *%d: %d of %zu lower, median %+.1f%%, range %+.1f%% .. %+.1f%%;", k, better,
                    c.size(), c[c.size() / 2], c.front(), c.back());
      line += buf;
    }
    result.notes.push_back(line + " (negative = improvement)");
  }

  char buf[500];
  std::snprintf(buf, sizeof buf,
                "domain: %s ([0,1]^2 \\ (1/2,1]^2, `--domain lshape`); %d vertices (samples of --seed: the table; the summary notes: %d seeds from it); CVT / ODT: %d iterations; *k-HOT22/|M| from the CVT "
                "mesh, at most %d iterations, a separate mesh per k (w: weights only, wx: weights and positions)",
                domain->name().c_str(), vertices, seeds, baseline_iterations, hot_iterations);
  result.notes.push_back(buf);
  result.notes.push_back(
      "star_*: error of the diagonal *k applied to the exact primal cochain, a_s = |(|*s|/|s|) int_s f - "
      "int_*s f| (an error of integrals over dual cells); inv_*: error of (*k)^-1 applied to the exact dual "
      "cochain, b_s = |(|s|/|*s|) int_*s f - int_s f|; l1 = sum over all k-simplices (boundary included, DEC "
      "closure of boundary dual cells), linf = max (hodge_star_errors: star_cochain, inverse_cochain)");
  result.notes.push_back(
      "fields: linear f = x + y/2 + 1/4 and non-linear f = sin(2x) cos(3y), taken as the component of the "
      "k-form along each simplex (Eq. 4); *_vs_cvt: percent change vs the CVT mesh; the JSON rows also carry "
      "the paper's diamond-weighted E_p (ep_l1, ep_linf, identical for *k and its inverse) and the "
      "interior-only (boundary simplices skipped) errors");
  return result;
}

}  // namespace hot::experiments
