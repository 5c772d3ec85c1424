// HOT_{1,1} versus HOT_{2,2} (Section 5, "HOT11 vs. HOT22"): the paper says HOT11 meshes are visually
// similar to HOT22 ones and slower to converge. From one CVT mesh of the unit disk, each star k is optimised
// (weights and positions) once with each energy, to the same relative tolerance; rows give iterations, time,
// the reason it stopped, and both energies of the result (so each mesh is judged by the other's yardstick),
// and a picture of every mesh.
#include <chrono>
#include <cmath>

#include "common.hpp"
#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "experiments/experiments.hpp"
#include "hot/io/io.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stats.hpp"
#include "report/svg.hpp"

namespace hot::experiments {

namespace {

// Iterations to 99% of the total decrease: a convergence speed that does not depend on the tolerance.
int iterations_to_99_percent(const OptimizeResult& r) {
  int it99 = 0;
  const double target = r.final_energy + 0.01 * (r.initial_energy - r.final_energy);
  for (const auto& h : r.history)
    if (h.accepted && h.energy <= target) {
      it99 = h.iteration;
      break;
    }
  return it99;
}

// One run of the experiment: from one CVT mesh, each star optimised with each energy.
class ConvergenceExperiment {
 public:
  explicit ConvergenceExperiment(const Options& options)
      : options_(options),
        n_(options.quick ? 200 : 1000),
        max_iterations_(options.quick ? 60 : 300),
        domain_(make_domain("disk")),
        dir_(output_dir(options, "hot11")),
        spacing_(std::sqrt(domain_->volume() / n_)) {
    result_.experiment = "hot11";
    result_.columns = {"star",
                       "energy",
                       "vertices",
                       "iterations",
                       "iterations_99",
                       "seconds",
                       "ms_per_iteration",
                       "stop",
                       "hot22_density",
                       "hot11_density",
                       "outcentered",
                       "min_dual_edge",
                       "rms_shift_vs_hot22"};
  }

  Result run() {
    // The common start: a CVT mesh (20 Lloyd iterations), zero weights.
    progress(options_, "CVT start, " + std::to_string(n_) + " vertices");
    OptimizeOptions cvt;
    cvt.method = Method::cvt;
    cvt.iterations = 20;
    const OptimizeResult start = optimize_mesh(*domain_, sample_domain(*domain_, n_, options_.seed), {}, cvt);
    for (int star = 0; star <= 2; ++star)
      for (HotEnergy energy : {HotEnergy::hot22, HotEnergy::hot11}) {
        if (stopped(options_)) return std::move(result_);
        result_.rows.push_back(optimize_star(star, energy, start.mesh));
      }
    add_notes();
    return std::move(result_);
  }

 private:
  static constexpr double kTolerance = 1e-7;
  const Options& options_;
  const int n_;
  const int max_iterations_;
  const std::unique_ptr<Domain> domain_;
  const std::string dir_;
  // "Visually similar", measured: the RMS distance between the same vertex in the HOT11 and the HOT22 mesh of
  // a star (both start from the same CVT mesh and keep its numbering), in units of the mean spacing.
  const double spacing_;
  std::vector<double> hot22_positions_;
  Result result_;

  // The row of star `star` optimised with `energy` from the common start (and the picture of its mesh).
  nlohmann::ordered_json optimize_star(int star, HotEnergy energy, const Mesh& start) {
    const int n = n_;
    const std::string label = std::string(to_string(energy)) + " star " + std::to_string(star);
    progress(options_, label);
    OptimizeOptions o;
    o.method = Method::hot;
    o.init_iterations = 0;
    o.window = 1;
    o.iterations = max_iterations_;
    o.variables = Variables::both;
    o.mix = StarMix::single(star, energy);
    o.relative_tolerance = kTolerance;
    o.stop = options_.stop;
    nlohmann::ordered_json row;
    row["star"] = star;
    row["energy"] = to_string(energy);
    row["vertices"] = n;
    const auto t0 = std::chrono::steady_clock::now();
    const OptimizeResult r = optimize_mesh(*domain_, start.positions, start.weights, o);
    const double secs = seconds_since(t0);
    int iterations = 0;
    for (const auto& h : r.history) iterations = std::max(iterations, h.iteration);
    EnergyOptions eo;
    eo.grad_positions = eo.grad_weights = false;
    const std::vector<unsigned char> ghost = boundary_facet_masks(2, r.neighbors);
    eo.ghost_facets = ghost;
    const MeshStats st = mesh_stats(r.mesh);
    row["iterations"] = iterations;
    row["iterations_99"] = iterations_to_99_percent(r);
    row["seconds"] = secs;
    row["ms_per_iteration"] = iterations ? 1e3 * secs / iterations : 0.0;
    row["stop"] = describe_stop(r);
    row["hot22_density"] = hot_density(r.mesh, StarMix::single(star, HotEnergy::hot22), eo).energy;
    row["hot11_density"] = hot_density(r.mesh, StarMix::single(star, HotEnergy::hot11), eo).energy;
    row["outcentered"] = st.outcentered;
    row["min_dual_edge"] = st.min_dual_edge;
    if (energy == HotEnergy::hot22) {
      hot22_positions_ = r.mesh.positions;
    } else if (hot22_positions_.size() == r.mesh.positions.size()) {
      double sum = 0;
      for (size_t i = 0; i < hot22_positions_.size(); ++i)
        sum += (hot22_positions_[i] - r.mesh.positions[i]) * (hot22_positions_[i] - r.mesh.positions[i]);
      row["rms_shift_vs_hot22"] = std::sqrt(sum / n) / spacing_;
    }
    SvgOptions so;
    so.title = label + ": " + std::to_string(iterations) + " iterations";
    result_.files.push_back(write_output(dir_, "star" + std::to_string(star) + "_" + to_string(energy) + ".svg",
                                         mesh_svg(r.mesh, r.neighbors, so)));
    return row;
  }

  void add_notes() {
    const int n = n_;
    result_.paper["claim"] = "HOT11 and HOT22 meshes are visually quite similar; HOT11 is slower to converge";
    result_.notes.push_back("unit disk, " + std::to_string(n) +
                            " vertices, common start: 20 Lloyd iterations; "
                            "weights and positions (one L-BFGS step each per iteration), stop at relative energy "
                            "decrease < 1e-7 or " +
                            std::to_string(max_iterations_) + " iterations");
    result_.notes.push_back("iterations_99: first iteration that achieved 99% of the run's total energy decrease");
    result_.notes.push_back(
        "rms_shift_vs_hot22: RMS distance between each vertex of the HOT11 mesh and the same vertex "
        "of the HOT22 mesh of that star, divided by the mean spacing sqrt(|M|/n)");
    result_.notes.push_back(
        "hot22_density / hot11_density: both energies (ghost boundary dual vertices) of the final "
        "mesh of the row, divided by |M|");
  }
};

}  // namespace

Result convergence(const Options& options) { return ConvergenceExperiment(options).run(); }

}  // namespace hot::experiments
