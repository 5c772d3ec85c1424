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

Result convergence(const Options& options) {
  Result result;
  result.experiment = "hot11";
  result.columns = {"star", "energy", "vertices", "iterations", "iterations_99", "seconds", "ms_per_iteration", "stop", "hot22_density", "hot11_density",
                    "outcentered", "min_dual_edge", "rms_shift_vs_hot22"};
  const int n = options.quick ? 200 : 1000;
  const int max_iterations = options.quick ? 60 : 300;
  const double tolerance = 1e-7;
  const auto domain = make_domain("disk");
  const std::string dir = output_dir(options, "hot11");

  // The common start: a CVT mesh (20 Lloyd iterations), zero weights.
  progress(options, "CVT start, " + std::to_string(n) + " vertices");
  OptimizeOptions cvt;
  cvt.method = Method::cvt;
  cvt.iterations = 20;
  const OptimizeResult start = optimize_mesh(*domain, sample_domain(*domain, n, options.seed), {}, cvt);

  // "Visually similar", measured: the RMS distance between the same vertex in the HOT11 and the HOT22 mesh of
  // a star (both start from the same CVT mesh and keep its numbering), in units of the mean spacing.
  const double spacing = std::sqrt(domain->volume() / n);
  std::vector<double> hot22_positions;
  for (int star = 0; star <= 2; ++star)
    for (HotEnergy energy : {HotEnergy::hot22, HotEnergy::hot11}) {
      if (stopped(options)) return result;
      const std::string label = std::string(to_string(energy)) + " star " + std::to_string(star);
      progress(options, label);
      OptimizeOptions o;
      o.method = Method::hot;
      o.init_iterations = 0;
      o.window = 1;
      o.iterations = max_iterations;
      o.variables = Variables::both;
      o.mix = StarMix::single(star, energy);
      o.relative_tolerance = tolerance;
      o.stop = options.stop;
      nlohmann::ordered_json row;
      row["star"] = star;
      row["energy"] = to_string(energy);
      row["vertices"] = n;
      const auto t0 = std::chrono::steady_clock::now();
      const OptimizeResult r = optimize_mesh(*domain, start.mesh.positions, start.mesh.weights, o);
      const double secs = seconds_since(t0);
      int iterations = 0;
      for (const auto& h : r.history) iterations = std::max(iterations, h.iteration);
      EnergyOptions eo;
      eo.grad_positions = eo.grad_weights = false;
      const std::vector<unsigned char> ghost = boundary_facet_masks(2, r.neighbors);
      eo.ghost_facets = ghost;
      const MeshStats st = mesh_stats(r.mesh);
      // Iterations to 99% of the total decrease: a convergence speed that does not depend on the tolerance.
      int it99 = 0;
      const double target = r.final_energy + 0.01 * (r.initial_energy - r.final_energy);
      for (const auto& h : r.history)
        if (h.accepted && h.energy <= target) {
          it99 = h.iteration;
          break;
        }
      row["iterations"] = iterations;
      row["iterations_99"] = it99;
      row["seconds"] = secs;
      row["ms_per_iteration"] = iterations ? 1e3 * secs / iterations : 0.0;
      row["stop"] = describe_stop(r);
      row["hot22_density"] = hot_density(r.mesh, StarMix::single(star, HotEnergy::hot22), eo).energy;
      row["hot11_density"] = hot_density(r.mesh, StarMix::single(star, HotEnergy::hot11), eo).energy;
      row["outcentered"] = st.outcentered;
      row["min_dual_edge"] = st.min_dual_edge;
      if (energy == HotEnergy::hot22) {
        hot22_positions = r.mesh.positions;
      } else if (hot22_positions.size() == r.mesh.positions.size()) {
        double sum = 0;
        for (size_t i = 0; i < hot22_positions.size(); ++i)
          sum += (hot22_positions[i] - r.mesh.positions[i]) * (hot22_positions[i] - r.mesh.positions[i]);
        row["rms_shift_vs_hot22"] = std::sqrt(sum / n) / spacing;
      }
      SvgOptions so;
      so.title = label + ": " + std::to_string(iterations) + " iterations";
      result.files.push_back(write_output(dir, "star" + std::to_string(star) + "_" + to_string(energy) + ".svg",
                                          mesh_svg(r.mesh, r.neighbors, so)));
      result.rows.push_back(row);
    }
  result.paper["claim"] = "HOT11 and HOT22 meshes are visually quite similar; HOT11 is slower to converge";
  result.notes.push_back("unit disk, " + std::to_string(n) + " vertices, common start: 20 Lloyd iterations; "
                         "weights and positions (one L-BFGS step each per iteration), stop at relative energy "
                         "decrease < 1e-7 or " + std::to_string(max_iterations) + " iterations");
  result.notes.push_back("iterations_99: first iteration that achieved 99% of the run's total energy decrease");
  result.notes.push_back("rms_shift_vs_hot22: RMS distance between each vertex of the HOT11 mesh and the same vertex "
                         "of the HOT22 mesh of that star, divided by the mean spacing sqrt(|M|/n)");
  result.notes.push_back("hot22_density / hot11_density: both energies (ghost boundary dual vertices) of the final "
                         "mesh of the row, divided by |M|");
  return result;
}

}  // namespace hot::experiments
