#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "progress.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/io/io.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/weights.hpp"
#include "hot/core/stard_weights.hpp"
#include "hot/core/stats.hpp"

namespace hot::cli {

namespace {

struct WeightsCommandOptions {
  std::string input, output, report, dual, weights, method, stars, solver = "cg", energy = "hot22";
  int star = -1, iterations = 500;
  bool keep_regular = false;
  OutputEncodingOptions encoding;
};

// The command's options (a table: one line each).
void declare_weights_options(CLI::App* cmd, WeightsCommandOptions& opt) {
  cmd->add_option("INPUT", opt.input,
                  "Mesh: planar, tetrahedral or surface (.mesh, .msh, .vtu, .off, .obj, .ply, .stl, .node/.ele); its\n"
                  "reference tags, boundary faces and isolated vertices are written back unchanged")
      ->required();
  cmd->add_option("-o,--output", opt.output, "Output: .mesh (+ .sol), .msh, .vtu, .off (+ .sol), .node/.ele")
      ->required();
  add_output_encoding_options(cmd, opt.encoding);
  cmd->add_option("--weights", opt.weights, "Initial weights (.sol), overriding the input's sibling .sol");
  cmd->add_option("--star", opt.star, "Hodge star k to optimise (0..d; default d)")->check(CLI::Range(0, 3));
  cmd->add_option("--stars", opt.stars, "Weighted combination of stars, e.g. 1:1,2:1 (implies --method lbfgs)");
  cmd->add_option("--energy", opt.energy, "hot22 (W2, Appendix A) | hot11 (W1, Appendix B; implies --method lbfgs)")
      ->check(CLI::IsMember({"hot22", "hot11"}))
      ->capture_default_str();
  cmd->add_option("--method", opt.method,
                  "exact (*d only: one sparse solve; the default for *d) | local (*d: half-step iterations) | lbfgs")
      ->check(CLI::IsMember({"exact", "local", "lbfgs"}));
  cmd->add_option("--solver", opt.solver, "exact: cg (Eigen conjugate gradients) | cholmod | ldlt (Eigen)")
      ->check(CLI::IsMember({"cg", "cholmod", "ldlt"}))
      ->capture_default_str();
  cmd->add_option("--iterations", opt.iterations, "Iteration limit of lbfgs / local")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--keep-regular", opt.keep_regular,
                "Keep every interior signed dual edge >= 0 (where it is >= 0 on input): the mesh stays regular");
  cmd->add_option("--report", opt.report, "JSON report: hot stats before and after");
  cmd->add_option("--dual", opt.dual,
                  "Also write the weighted dual of the result (hot dual's files, OUT.*; see hot dual --help)");
}

// The library's weight options from the command line, for a mesh of dimension d.
WeightOptions weight_options(const WeightsCommandOptions& opt, int d) {
  WeightOptions wo;
  wo.mix = StarMix::single(opt.star >= 0 ? opt.star : d);
  if (!opt.stars.empty()) wo.mix = parse_stars(opt.stars, d);
  wo.mix.energy = parse_hot_energy(opt.energy);
  wo.method = parse_weight_method(opt.method);
  wo.solver = opt.solver == "cholmod" ? SparseSolver::cholmod
              : opt.solver == "ldlt"  ? SparseSolver::eigen_ldlt
                                      : SparseSolver::conjugate_gradient;
  wo.iterations = opt.iterations;
  wo.keep_regular = opt.keep_regular;
  return wo;
}

// The mesh with its new weights, its dual (--dual) and the report (--report), inside one OutputSection.
void write_weights_outputs(const WeightsCommandOptions& opt, const Mesh& out, const CellFields& fields,
                           const WeightResult& r, const StarMix& mix, double secs, int isolated,
                           const MeshStats& before, const MeshStats& after) {
  const int d = out.dim;
  // the dual computed before the section that no signal interrupts (hot dual's order)
  const std::optional<DualExport> dual =
      opt.dual.empty() ? std::nullopt : std::optional<DualExport>(make_dual_export(opt.dual, out));
  const OutputSection writing;
  write_mesh(opt.output, out, fields, opt.encoding.write_options());
  if (dual) {
    write_dual_export(*dual);
    report_dual(dual->summary, out.dim, false);
  }
  if (!opt.report.empty()) {
    nlohmann::json stars = nlohmann::json::object();
    for (int k = 0; k <= d; ++k) stars["star" + std::to_string(k)] = mix.star_weight[size_t(k)];
    const nlohmann::json rep = {{"input", opt.input},
                                {"method", r.method},
                                {"energy", opt.energy},
                                {"stars", stars},
                                {"iterations", r.iterations},
                                {"seconds", secs},
                                {"energy_before", r.energy_before},
                                {"energy_after", r.energy_after},
                                {"isolated_vertices", isolated},
                                {"before", to_json(before)},
                                {"after", to_json(after)}};
    write_file_atomically(opt.report, rep.dump(2) + "\n");
  }
}

// The before / after table on stdout.
void print_weights_table(const WeightsCommandOptions& opt, const WeightResult& r, double secs, const MeshStats& before,
                         const MeshStats& after, int d) {
  std::printf("%s -> %s: %s, %d iterations, %.3f s\n", opt.input.c_str(), opt.output.c_str(), r.method.c_str(),
              r.iterations, secs);
  std::printf("  %-26s %14s %14s\n", "", "before", "after");
  auto row = [](const char* name, double a, double b) { std::printf("  %-26s %14.6g %14.6g\n", name, a, b); };
  row("outcentred simplices", before.outcentered, after.outcentered);
  row("negative dual edges", before.negative_dual_edges, after.negative_dual_edges);
  row("min dual edge", before.min_dual_edge, after.min_dual_edge);
  row("optimised energy", r.energy_before, r.energy_after);
  for (int k = 0; k <= d; ++k) {
    const std::string name = "star" + std::to_string(k) + " HOT22";
    row(name.c_str(), before.hot22[size_t(k)], after.hot22[size_t(k)]);
  }
}

void run_weights(const WeightsCommandOptions& opt) {
  if (!opt.output.empty()) make_parent_directory(opt.output);
  if (!opt.report.empty()) make_parent_directory(opt.report);
  ReadOptions ro;
  ro.weights_file = opt.weights;
  Mesh mesh = read_mesh(opt.input, ro);
  check_mesh_for_weights(mesh, opt.input);
  const int isolated = note_isolated_vertices(mesh, opt.input);
  const int d = mesh.dim;
  if (opt.star > d)
    throw Error("--star " + std::to_string(opt.star) + ": no such star in dimension " + std::to_string(d));
  WeightOptions wo = weight_options(opt, d);
  const StarMix& mix = wo.mix;
  StatsOptions so;
  so.hot11 =
      mix.energy == HotEnergy::hot11;  // the HOT11 energies of every star in the report when they are what is optimised
  MeshGeometry geometry(mesh);         // the complex is built once, for the statistics before and after
  const MeshStats before = mesh_stats(geometry, so);
  const auto t0 = std::chrono::steady_clock::now();
  // From here a signal stops the solver and the best weights are written; before, it exits at once (nothing to write).
  const std::atomic<bool>& stop = install_interrupt_handler();
  ProgressBar bar("hot weights");
  const int cap = opt.iterations;
  wo.progress = [&](int evaluations, double energy) {
    char detail[64];
    std::snprintf(detail, sizeof detail, "energy %.6g", energy);
    bar.update(std::min(evaluations, cap), cap,
               std::string(detail) + ", " + std::to_string(evaluations) + " evaluations");
    if (verbose()) std::fprintf(stderr, "hot: evaluation %d: %s\n", evaluations, detail);
    return !stop.load();
  };
  const WeightResult r = improve_weights(mesh, wo);
  bar.finish();
  if (r.keep_regular_forced)
    std::fprintf(stderr,
                 "hot: note: stars below *%d are unbounded below on a fixed connectivity: "
                 "optimising with --keep-regular\n",
                 d);
  Mesh out = mesh;
  out.weights = r.weights;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  geometry.set_weights(out.weights);
  // stopped by a signal: the statistics after only for a report (the table is not printed), so that the best
  // weights are written at once
  const bool interrupted = r.stopped || stop.load();
  const MeshStats after = interrupted && opt.report.empty() ? MeshStats{} : mesh_stats(geometry, so);
  const auto fields = simplex_quality_fields(geometry);
  write_weights_outputs(opt, out, fields, r, mix, secs, isolated, before, after);
  if (interrupted)
    throw Interrupted(interrupt_signal(), std::string("interrupted by ") + signal_name(interrupt_signal()) +
                                              " (the best weights so far were written)");
  if (quiet()) return;
  print_weights_table(opt, r, secs, before, after, d);
}

}  // namespace

void add_weights_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("weights",
                         "Improve the dual of a given mesh by optimising its vertex weights only: vertices and\n"
                         "connectivity are kept exactly (Section 5, 'Improving Dual Structure').");
  auto opt = std::make_shared<WeightsCommandOptions>();
  declare_weights_options(cmd, *opt);
  cmd->callback([opt] { run_weights(*opt); });
}

}  // namespace hot::cli
