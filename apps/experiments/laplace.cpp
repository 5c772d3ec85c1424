// Fig. 7: the Laplace equation on the unit disk with Dirichlet data f(u,v) = (u^2+v^2) sin(u) cos(v), L2 error
// of the DEC solution vs the number of vertices, for CVT, ODT and *1-HOT22 / *1-HOT11 meshes (weights only
// from the CVT mesh, or weights and positions).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>

#include "experiments_2d.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "report/plot.hpp"
#include "report/svg.hpp"

namespace hot::experiments {

namespace {

struct HotVariant {
  const char* name;
  HotEnergy energy;
  Variables variables;
};

const HotVariant kHotVariants[] = {{"hot22-w", HotEnergy::hot22, Variables::weights},
                                   {"hot22-wx", HotEnergy::hot22, Variables::both},
                                   {"hot11-w", HotEnergy::hot11, Variables::weights},
                                   {"hot11-wx", HotEnergy::hot11, Variables::both}};

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

}  // namespace

namespace {

// One run of the experiment: the rows and notes as they are made, the error curves for the plots.
class LaplaceExperiment {
 public:
  explicit LaplaceExperiment(const Options& options)
      : options_(options),
        sizes_(options.quick ? std::vector<int>{250, 500, 1000, 2000}
                             : std::vector<int>{250, 500, 1000, 2000, 4000, 8000}),
        baseline_iterations_(options.quick ? 100 : 200),
        hot_iterations_(options.quick ? 60 : 200),
        domain_(make_domain("disk")),
        dir_(output_dir(options, "laplace")),
        exact_(fig7_boundary_data) {
    result_.experiment = "laplace";
    result_.columns = {"method",         "vertices",   "l2_error",   "linf_error", "vs_cvt", "min_dual_edge",
                       "negative_star1", "outcentred", "iterations", "seconds",    "status"};
    result_.paper = {{"figure", 7},
                     {"error_reduction_vs_cvt", "up to 65%"},
                     {"ordering",
                      "HOT11 slightly better than HOT22; both significantly better than CVT and ODT; "
                      "convergence rate unchanged"}};
    for (const auto& v : kHotVariants) method_order_.push_back(v.name);
  }

  Result run() {
    for (size_t si = 0; si < sizes_.size() && !stopped(options_); ++si) run_size(si);
    add_plots();
    add_summary_notes();
    add_fine_mesh_note();
    add_reference_note();
    add_setting_notes();
    return std::move(result_);
  }

 private:
  const Options& options_;
  const std::vector<int> sizes_;
  const int baseline_iterations_;
  const int hot_iterations_;
  const std::unique_ptr<Domain> domain_;
  const std::string dir_;
  const HarmonicDisk exact_;
  Result result_;
  std::map<std::string, std::vector<std::pair<double, double>>> curves_;  // method -> (vertices, l2)
  std::vector<std::string> method_order_ = {"cvt", "odt"};
  double smallest_error_ = std::numeric_limits<double>::infinity();

  // The row of one mesh; returns its L2 error.
  double add_row(const std::string& method, const MeshRun& run, double cvt_l2) {
    const LaplaceError e = laplace_disk_error(run.mesh, fig7_boundary_data, exact_);
    const DualQuality q = dual_quality(run.mesh);
    nlohmann::ordered_json row;
    row["method"] = method;
    row["vertices"] = run.mesh.num_vertices() - q.hidden;
    row["l2_error"] = number(e.l2);
    row["linf_error"] = number(e.linf);
    row["vs_cvt"] = number(std::isfinite(cvt_l2) ? e.l2 / cvt_l2 : 1.0);
    row["min_dual_edge"] = q.min_dual_edge;
    row["negative_star1"] = e.negative_star1;
    row["outcentred"] = q.outcentered;
    row["iterations"] = run.iterations;
    row["seconds"] = run.seconds;
    row["status"] = run.stop_reason == "interrupted" ? "interrupted" : "ok";
    row["l2_error_star0"] = number(e.l2_star0);
    row["spd"] = e.spd;
    row["residual"] = e.residual;
    row["stop_reason"] = run.stop_reason;
    result_.rows.push_back(row);
    if (std::isfinite(e.l2)) {
      curves_[method].push_back({double(run.mesh.num_vertices() - q.hidden), e.l2});
      smallest_error_ = std::min(smallest_error_, e.l2);
    }
    return e.l2;
  }

  // The CVT, ODT and HOT meshes of size sizes_[si] (pictures of the first size, the last size's HOT22 wx mesh).
  void run_size(size_t si) {
    const int n = sizes_[si];
    const std::string tag = "n=" + std::to_string(n) + ": ";
    const std::vector<double> x0 = initial_points(*domain_, n, options_.seed);
    progress(options_, tag + "cvt");
    const MeshRun cvt = baseline_mesh(*domain_, x0, "cvt", baseline_iterations_, options_);
    if (stopped(options_)) return;
    const double cvt_l2 = add_row("cvt", cvt, std::numeric_limits<double>::quiet_NaN());
    progress(options_, tag + "odt");
    const MeshRun odt = baseline_mesh(*domain_, x0, "odt", baseline_iterations_, options_);
    if (stopped(options_)) return;
    add_row("odt", odt, cvt_l2);
    if (si == 0) {
      SvgOptions so;
      so.title = "CVT, unit disk, " + std::to_string(n) + " vertices";
      result_.files.push_back(
          write_output(dir_, "mesh_cvt_" + std::to_string(n) + ".svg", mesh_svg(cvt.mesh, cvt.neighbors, so)));
    }
    for (const HotVariant& v : kHotVariants) {
      if (stopped(options_)) break;
      progress(options_, tag + v.name);
      const MeshRun run =
          hot_mesh(*domain_, cvt.mesh, StarMix::single(1, v.energy), v.variables, hot_iterations_, options_);
      if (stopped(options_)) break;
      add_row(v.name, run, cvt_l2);
      if (si == 0) {
        SvgOptions so;
        so.title = std::string(v.name) + ", unit disk, " + std::to_string(n) + " vertices";
        result_.files.push_back(write_output(dir_, std::string("mesh_") + v.name + "_" + std::to_string(n) + ".svg",
                                             mesh_svg(run.mesh, run.neighbors, so)));
      }
      if (si + 1 == sizes_.size() && v.variables == Variables::both && v.energy == HotEnergy::hot22) {
        write_mesh(dir_ + "/mesh_" + v.name + "_" + std::to_string(n) + ".mesh", run.mesh);
        result_.files.push_back(dir_ + "/mesh_" + v.name + "_" + std::to_string(n) + ".mesh");
      }
    }
  }

  // Plots: L2 error vs vertices (log-log, with an O(1/n) = O(h^2) reference slope), and the ratio to CVT.
  void add_plots() {
    std::vector<plot::Series> series, ratios;
    std::map<double, double> cvt_at;
    for (const auto& [v, e] : curves_["cvt"]) cvt_at[v] = e;
    for (const std::string& m : method_order_) {
      if (!curves_.count(m)) continue;
      plot::Series s, r;
      s.label = r.label = m;
      for (const auto& [v, e] : curves_[m]) {
        s.x.push_back(v);
        s.y.push_back(e);
      }
      series.push_back(s);
      // ratio to the CVT error of the same size (the same initial sample; vertex counts agree unless hidden)
      for (const auto& row : result_.rows)
        if (row["method"] == m && row["vs_cvt"].is_number() && row["l2_error"].is_number()) {
          r.x.push_back(row["vertices"].get<double>());
          r.y.push_back(row["vs_cvt"].get<double>());
        }
      ratios.push_back(r);
    }
    if (series.empty() || curves_["cvt"].empty()) return;
    plot::Series slope;
    slope.label = "O(1/n)";
    slope.dashed = true;
    const auto& [v0, e0] = curves_["cvt"].front();
    for (const auto& [v, e] : curves_["cvt"]) {
      (void)e;
      slope.x.push_back(v);
      slope.y.push_back(1.3 * e0 * v0 / v);
    }
    series.push_back(slope);
    plot::LinePlotOptions po;
    po.title = "Fig. 7: Laplace on the unit disk, f = (u^2+v^2) sin(u) cos(v)";
    po.x_label = "vertices";
    po.y_label = "L2 error (lumped mass)";
    po.log_x = po.log_y = true;
    result_.files.push_back(write_output(dir_, "laplace_l2.svg", plot::line_plot_svg(series, po)));
    plot::LinePlotOptions ro;
    ro.title = "L2 error relative to CVT (same initial sample)";
    ro.x_label = "vertices";
    ro.y_label = "L2 error / L2 error of CVT";
    ro.log_x = true;
    result_.files.push_back(write_output(dir_, "laplace_vs_cvt.svg", plot::line_plot_svg(ratios, ro)));
  }

  // Summary against the paper's "up to 65% error reduction compared to CVT".
  void add_summary_notes() {
    for (const std::string& m : method_order_) {
      if (m == "cvt" || !curves_.count(m)) continue;
      double lo = std::numeric_limits<double>::infinity(), hi = 0, mean = 0;
      int count = 0;
      for (const auto& row : result_.rows)
        if (row["method"] == m && row["vs_cvt"].is_number()) {
          const double r = row["vs_cvt"].get<double>();
          lo = std::min(lo, r);
          hi = std::max(hi, r);
          mean += r;
          ++count;
        }
      if (!count) continue;
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "%s: L2 error %.2f .. %.2f x CVT over %d sizes (mean %.2f: %+.0f%%; paper: up to -65%%)", m.c_str(),
                    lo, hi, count, mean / count, 100 * (mean / count - 1));
      result_.notes.push_back(buf);
    }
  }

  // The paper's reference is a very fine mesh: how far such a solution is from the exact one.
  void add_fine_mesh_note() {
    if (stopped(options_)) return;
    const int fine = 4 * sizes_.back();
    progress(options_, "fine CVT mesh, n=" + std::to_string(fine));
    const MeshRun f = baseline_mesh(*domain_, initial_points(*domain_, fine, options_.seed), "cvt",
                                    options_.quick ? 20 : 40, options_);
    if (stopped(options_)) return;
    const LaplaceError e = laplace_disk_error(f.mesh, fig7_boundary_data, exact_);
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "fine-mesh check: a %d-vertex CVT mesh (%d Lloyd iterations) solves with L2 error %.3g against "
                  "the exact solution, %.1f%% of the smallest error in the table: a fine-mesh reference as in the "
                  "paper would be accurate to that level",
                  fine, options_.quick ? 20 : 40, e.l2, 100 * e.l2 / smallest_error_);
    result_.notes.push_back(buf);
  }

  void add_reference_note() {
    double worst = 0;
    for (int j = 0; j < 1000; ++j) {
      const double t = 2 * std::numbers::pi * (j + 0.37) / 1000;
      worst =
          std::max(worst, std::abs(exact_(std::cos(t), std::sin(t)) - fig7_boundary_data(std::cos(t), std::sin(t))));
    }
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "reference: the exact harmonic extension u(z) = Re sum c_n z^n of f on the unit circle (Poisson "
                  "integral; %zu Fourier coefficients from 256 trapezoidal samples; max |u - f| on the circle %.1e)",
                  exact_.coefficients().size(), worst);
    result_.notes.push_back(buf);
  }

  void add_setting_notes() {
    result_.notes.push_back(
        "l2_error = sqrt(sum_i m_i (phi_i - u(x_i))^2) over the mesh vertices, m_i = sum of |T|/3 over the "
        "triangles at vertex i (lumped P1 mass, the same for every dual); the rows' l2_error_star0 uses the "
        "weighted dual cell areas |*0_i| instead; linf_error = max_i |phi_i - u(x_i)|; vs_cvt = l2_error / "
        "l2_error of the CVT mesh of the same size");
    result_.notes.push_back(
        "phi: DEC solution of the Dirichlet problem L_II phi_I = -L_IB f_B with L = d0^T *1 d0, *1 the weighted "
        "cotan star of the mesh's power dual (primal_dirichlet_system), boundary vertices on the circle fixed to f");
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "meshes: %s seeded samples (--seed), CVT / ODT: %d Lloyd / ODT iterations each; HOT: *1-HOT/|M| "
                  "from the CVT mesh, at most %d iterations, w = weights only, wx = weights and positions; seconds = "
                  "that optimisation only",
                  domain_->name().c_str(), baseline_iterations_, hot_iterations_);
    result_.notes.push_back(buf);
  }
};

}  // namespace

Result laplace(const Options& options) { return LaplaceExperiment(options).run(); }

}  // namespace hot::experiments
