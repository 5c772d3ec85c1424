// hot optimize: the command line of the meshing job (hot/optimize/meshing_job.hpp). It parses the options
// into JobOptions, runs mesh_domain and prints and writes what came out; every check is the job's.
#include <cmath>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/io/sizing.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stats.hpp"
#include "hot/optimize/meshing_job.hpp"
#include "progress.hpp"
#include "report/svg.hpp"

namespace hot::cli {

namespace {

// What the command line adds to the job: where the results go.
struct Outputs {
  std::string mesh = "out/hot.mesh", report, svg, dual;
  OutputEncodingOptions encoding;
};

// The options, as a table: each writes one field of the job or of the outputs.
void add_options(CLI::App* cmd, JobOptions& job, Outputs& out, int& vertices) {
  cmd->add_option(
         "--domain", job.domain_spec,
         "disk | square | lshape | ball | box, or a file: .poly / .xy (2D polygon), .off / .obj / .stl / .ply / "
         ".mesh / .msh / .vtu (closed surfaces: one or several volumes, patches from STL solids or physical groups)")
      ->capture_default_str();
  add_feature_options(cmd, job.features);
  cmd->add_option("--size", job.size,
                  "Sizing field h (target edge length): a number, an expression of x, y (z), e.g.\n"
                  "'0.02 + 0.1*sqrt(x^2+y^2)', or a background mesh bg.mesh with per-vertex sizes in bg.sol.\n"
                  "Sampling, CVT/ODT and the HOT energy use the densities h^-d (points) and h^-(d+2) (energy).\n"
                  "Without --vertices the field's scale sets the vertex count; with it, the field's shape only");
  cmd->add_option("--vertices,-n", vertices, "Number of vertices (default 500, or the --size field's)");
  cmd->add_option("--seed", job.seed, "Random seed (results are deterministic for a seed)")->capture_default_str();
  cmd->add_option(
      "--iterations", job.iterations,
      "Iteration limit of the last phase (default: run to convergence, safety cap " + std::to_string(kSafetyCap) + ")");
  cmd->add_option("--method", job.method, "cvt | odt (baselines) | hot")->capture_default_str();
  cmd->add_option("--init", job.init, "Initialisation of hot: cvt | odt | auto (cvt in 2D, odt in 3D: measured best)")
      ->capture_default_str();
  cmd->add_option("--init-iterations", job.init_iterations,
                  "CVT/ODT iterations before hot (default: to convergence, CGAL Mesh_3's criterion)");
  cmd->add_option("--optimize", job.variables, "weights | positions | both")->capture_default_str();
  cmd->add_option("--star", job.star, "Hodge star k to optimise (0..d; default d)");
  cmd->add_option("--stars", job.stars, "Weighted combination of stars, e.g. 0:1,2:0.5 (overrides --star)");
  cmd->add_option("--energy", job.energy, "hot22 (W2, Appendix A) | hot11 (W1, Appendix B)")->capture_default_str();
  cmd->add_option("--descent", job.descent, "lbfgs (memory 7) | gradient")->capture_default_str();
  cmd->add_option("--tolerance", job.tolerance,
                  "HOT phase: converged when the energy decreases by less than this per iteration, relatively, over 3 "
                  "iterations")
      ->capture_default_str();
  cmd->add_flag("--fix-boundary", job.fix_boundary, "Never move boundary vertices");
  cmd->add_flag("--protect-features", job.protect_features,
                "Give the feature curves' vertices protecting weights (CGAL's protecting balls) through the HOT\n"
                "phase: their chains of mesh edges cannot break, at a cost in outcentred tetrahedra");
  cmd->add_flag("!--no-thin-features", job.thin_features,
                "Surface domains: no automatic sizing of walls and plates thinner than the target edge, nor of\n"
                "blades (convex edges whose faces meet at under 60 degrees). By default they get their thickness as\n"
                "the size there, down to 0.2 x the target, and the vertex count grows by what they need (the\n"
                "report's thin_features)");
  cmd->add_flag(
      "!--no-refine", job.refine,
      "Keep exactly --vertices vertices. By default (method hot, sampled domains) a vertex is inserted at the\n"
      "middle of every missing feature chain edge and of every edge longer than 1.9 x the target size after\n"
      "the HOT phase, and the mesh is optimised again (3 rounds at most; the report's refined_vertices)");
  cmd->add_option("--exude", job.exude_degrees,
                  "3D: after the optimisation, exude the tetrahedra with a dihedral angle below this many degrees by\n"
                  "weights and small moves (sliver exudation and perturbation, as CGAL's exude_mesh_3 and\n"
                  "perturb_mesh_3; surface vertices move along their surface), where that raises the smallest angle\n"
                  "around them without more outcentred tetrahedra; 0 .. 60, 0: off (the report's exudation)")
      ->capture_default_str();
  cmd->add_option("--sampling", job.sampling,
                  "Initial vertices: lattice (hexagonal / body-centred cubic inside, even boundary samples) | random")
      ->capture_default_str();
  cmd->add_option("--init-mesh", job.init_mesh,
                  "Start from the vertices (and weights) of this mesh instead of sampling the domain\n"
                  "(e.g. a CGAL Mesh_3 ODT mesh; combine with --init-iterations 0). The result has the same\n"
                  "vertices (isolated ones included) and their refs; the connectivity is rebuilt, each simplex\n"
                  "takes the ref of the input simplex containing its centroid, boundary faces that of the\n"
                  "nearest input boundary face");
  cmd->add_option("-o,--output", out.mesh, "Output mesh: .mesh (+ .sol weights), .msh, .vtu, .node/.ele, .off")
      ->capture_default_str();
  add_output_encoding_options(cmd, out.encoding);
  cmd->add_option("--report", out.report, "JSON report: hot stats of the initial and final mesh, every iteration");
  cmd->add_option("--svg", out.svg, "2D: picture of the mesh, power diagram and outcentred triangles");
  cmd->add_option("--dual", out.dual,
                  "Also write the weighted dual of the result (hot dual's files, OUT.*; see hot dual --help)");
}

// The table for people: the run, the refinement, the quality before and after, sizing and features.
void print_summary(const JobOptions& job, const JobResult& r, const JobSummary& s, const std::string& output,
                   double secs) {
  const OptimizeResult& res = r.run;
  std::printf("%s: %s on %s, %d vertices, %zu iterations, %.2f s (%s)\n", output.c_str(), job.method.c_str(),
              r.domain->name().c_str(), r.vertices, res.history.size(), secs, describe_stop(res).c_str());
  if (res.refined_vertices > 0)
    std::printf(
        "  refinement: %d vertices inserted in %d rounds (missing chain edges, edges over %.2g x the target "
        "size); %d vertices in all\n",
        res.refined_vertices, res.refine_rounds, r.options.refine_ratio, res.mesh.num_vertices());
  std::printf("  %-24s %14s %14s\n", "", "initial", "final");
  auto row = [](const char* name, double a, double b) { std::printf("  %-24s %14.6g %14.6g\n", name, a, b); };
  const MeshStats &before = s.initial, &after = s.final;
  row("outcentred simplices", before.outcentered, after.outcentered);
  row("negative dual edges", before.negative_dual_edges, after.negative_dual_edges);
  row("min dual edge", before.min_dual_edge, after.min_dual_edge);
  row("hidden vertices", before.hidden_vertices, after.hidden_vertices);
  for (int k = 0; k <= r.domain->dim(); ++k) {
    const std::string name = "star" + std::to_string(k) + " HOT22 / |M|";
    row(name.c_str(), before.hot22[size_t(k)] / before.volume, after.hot22[size_t(k)] / after.volume);
  }
  row("energy (optimised)", res.initial_energy, res.final_energy);
  if (s.sizing) {
    std::printf("  sizing %s: median edge length / h %.3f; in 5 bands of h:", r.sizing->description().c_str(),
                s.sizing->median_ratio);
    for (const auto& b : s.sizing->bands) std::printf(" %.3f", b.median_ratio);
    std::printf(" (worst band %.1f%% off)\n", 100 * s.sizing->worst_band_deviation);
  }
  const FeatureFidelity& f = s.features;
  if (f.curves > 0 || f.corners > 0)
    std::printf(
        "  features: %d/%d corners kept, %d curves, %d curve vertices, %d of %d chain edges missing, Hausdorff %.3g "
        "(%.2g of the diagonal); longest edge %.4g; longest / target size %.2f\n",
        f.corners_kept, f.corners, f.curves, f.curve_vertices, f.missing_edges, f.chain_edges, f.hausdorff,
        f.diagonal > 0 ? f.hausdorff / f.diagonal : 0.0, f.longest_edge, s.longest_over_target);
}

// The mesh, its dual, the picture and the report, atomically; a signal waits until they are on disk.
void write_outputs(const JobOptions& job, const Outputs& out, const JobResult& r, const JobSummary& s, double secs,
                   int sig) {
  const OutputSection writing;
  write_mesh(out.mesh, r.run.mesh, simplex_quality_fields(*s.geometry), out.encoding.write_options());
  if (!out.dual.empty()) report_dual(write_dual(out.dual, r.run.mesh), r.domain->dim(), false);
  if (!out.svg.empty()) {
    SvgOptions so;
    so.title = r.domain->name() + ", " + job.method + ", " + std::to_string(r.vertices) + " vertices";
    so.curves = r.domain->feature_curves();
    write_file_atomically(out.svg, mesh_svg(r.run.mesh, r.run.neighbors, so));
  }
  if (out.report.empty()) return;
  nlohmann::json rep = job_report(job, r, s, secs);
  if (sig != 0) rep["signal"] = signal_name(sig);
  write_file_atomically(out.report, rep.dump(2) + "\n");
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("optimize",
                         "Generate a HOT mesh of a domain: seeded random vertices, a few CVT/ODT iterations, then\n"
                         "alternating L-BFGS steps in positions and weights minimising HOT_{2,2}/|M| (Fig. 3).\n"
                         "With no options: the unit disk with 500 vertices.");
  struct Options {
    JobOptions job;
    Outputs out;
    int vertices = 0;
  };
  auto opt = std::make_shared<Options>();
  add_options(cmd, opt->job, opt->out, opt->vertices);
  cmd->callback([opt, cmd] {
    const std::atomic<bool>& stop = install_interrupt_handler();  // before the set-up: a signal then stops cleanly
    for (const std::string* path : {&opt->out.mesh, &opt->out.svg, &opt->out.report})
      if (!path->empty()) make_parent_directory(*path);
    const auto t0 = std::chrono::steady_clock::now();
    JobOptions& job = opt->job;
    if (cmd->count("--vertices") > 0) job.vertices = opt->vertices;
    job.stop = &stop;
    job.note = [](const std::string& text) { notes() << "hot: note: " << text << "\n"; };
    job.check_domain = [&](const Domain& domain) {
      if (!opt->out.svg.empty() && domain.dim() != 2) throw Error("--svg is for 2D domains");
    };
    ProgressBar bar("hot optimize");
    job.progress = [&bar](const Progress& p) {
      // no total (the runs end on convergence): the phase, and its measure against the threshold that ends it
      char detail[160];
      if (std::isfinite(p.measure))
        std::snprintf(detail, sizeof detail, "%s %d, %s %.3g (stops below %.3g), E/|M| %.6g", to_string(p.phase),
                      p.phase_iteration, p.measure_name, p.measure, p.threshold, p.energy);
      else
        std::snprintf(detail, sizeof detail, "%s %d, E/|M| %.6g", to_string(p.phase), p.phase_iteration, p.energy);
      bar.update(p.iteration, 0, detail);
      if (verbose()) std::fprintf(stderr, "hot: step %d: %s\n", p.iteration, detail);
      return true;
    };
    const JobResult r = mesh_domain(job);
    bar.finish();
    const bool interrupted = r.run.stop == StopReason::interrupted;
    const int sig = interrupted ? interrupt_signal() : 0;
    if (interrupted) std::cerr << "hot: " << signal_name(sig) << ": writing the best mesh so far\n";
    const JobSummary s = summarize(r);
    if (verbose())
      for (const StageTime& t : r.stages)
        std::fprintf(stderr, "hot: %s: %.3f s (CPU %.3f s)\n", t.stage.c_str(), t.wall, t.cpu);
    if (verbose()) std::fprintf(stderr, "hot: statistics: %.3f s (CPU %.3f s)\n", s.time.wall, s.time.cpu);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_outputs(job, opt->out, r, s, secs, sig);
    if (verbose())
      std::fprintf(stderr, "hot: output: %.3f s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - secs);
    if (!quiet()) print_summary(job, r, s, opt->out.mesh, secs);
    if (interrupted)
      throw Interrupted(sig, std::string("interrupted by ") + signal_name(sig) + " (the best mesh so far was written)");
    if (stop.load())  // the signal came after the run had finished: the finished mesh is on disk
      throw Interrupted(interrupt_signal(), std::string("interrupted by ") + signal_name(interrupt_signal()) +
                                                " (after the run had finished: its mesh was written)");
  });
}

}  // namespace hot::cli
