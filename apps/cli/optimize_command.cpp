#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/io/sizing.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stats.hpp"
#include "report/svg.hpp"
#include "hot/cgal/triangulation.hpp"
#include "progress.hpp"

namespace hot::cli {

namespace {

nlohmann::json history_json(const std::vector<IterationRecord>& history) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : history)
    rows.push_back({{"iteration", r.iteration},
                    {"phase", to_string(r.phase)},
                    {"energy", r.energy},
                    {"gradient_norm", r.gradient_norm},
                    {"step", r.step},
                    {"accepted", r.accepted},
                    {"simplices", r.simplices},
                    {"hidden", r.hidden},
                    {"degenerate_dropped", r.degenerate},
                    {"reprojected", r.reprojected},
                    {"moved", r.moved},
                    {"move_ratio", r.move_ratio},
                    {"rebuilds", r.rebuilds},
                    {"kept", r.kept},
                    {"evaluations", r.evaluations}});
  return rows;
}

// The report's "features" (to_json), with the target size and longest_over_target: the longest edge over the
// target size, or for a graded mesh the largest edge length over the local target (the field's scale times h
// at the edge's midpoint).
nlohmann::json features_json(const FeatureFidelity& f, double target_size, double longest_over_target, const Mesh& mesh) {
  nlohmann::json j = to_json(f, mesh);
  j["target_size"] = target_size;
  j["longest_edge_over_target"] = longest_over_target;
  return j;
}

}  // namespace

void add_optimize_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("optimize",
                                 "Generate a HOT mesh of a domain: seeded random vertices, a few CVT/ODT iterations, then\n"
                                 "alternating L-BFGS steps in positions and weights minimising HOT_{2,2}/|M| (Fig. 3).\n"
                                 "With no options: the unit disk with 500 vertices.");
  struct Options {
    std::string domain = "disk", output = "out/hot.mesh", report, svg, dual, method = "hot", init = "auto", variables = "both";
    std::string stars, descent = "lbfgs", init_mesh, energy = "hot22", sampling = "lattice";
    int vertices = 500, iterations = -1, init_iterations = -1, star = -1;
    std::uint64_t seed = 1;
    double tolerance = OptimizeOptions{}.relative_tolerance;
    bool fix_boundary = false, protect_features = false, no_refine = false;
    OutputEncodingOptions encoding;
    FeatureOptions features;
    std::string size;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--domain", opt->domain,
                  "disk | square | lshape | ball | box, or a file: .poly / .xy (2D polygon), .off / .obj / .stl (closed surface)")
      ->capture_default_str();
  add_feature_options(cmd, opt->features);
  cmd->add_option("--size", opt->size,
                  "Sizing field h (target edge length): a number, an expression of x, y (z), e.g.\n"
                  "'0.02 + 0.1*sqrt(x^2+y^2)', or a background mesh bg.mesh with per-vertex sizes in bg.sol.\n"
                  "Sampling, CVT/ODT and the HOT energy use the densities h^-d (points) and h^-(d+2) (energy).\n"
                  "Without --vertices the field's scale sets the vertex count; with it, the field's shape only");
  CLI::Option* vertices_option = cmd->add_option("--vertices,-n", opt->vertices, "Number of vertices")->check(CLI::Range(4, 100000000))->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Random seed (results are deterministic for a seed)")->capture_default_str();
  cmd->add_option("--iterations", opt->iterations,
                  "Iteration limit of the last phase (default: run to convergence, safety cap " + std::to_string(kSafetyCap) + ")")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--method", opt->method, "cvt | odt (baselines) | hot")
      ->check(CLI::IsMember({"cvt", "odt", "hot"}))
      ->capture_default_str();
  cmd->add_option("--init", opt->init, "Initialisation of hot: cvt | odt | auto (cvt in 2D, odt in 3D: measured best)")
      ->check(CLI::IsMember({"cvt", "odt", "auto"}))
      ->capture_default_str();
  cmd->add_option("--init-iterations", opt->init_iterations,
                  "CVT/ODT iterations before hot (default: to convergence, CGAL Mesh_3's criterion)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--optimize", opt->variables, "weights | positions | both")
      ->check(CLI::IsMember({"weights", "positions", "both"}))
      ->capture_default_str();
  cmd->add_option("--star", opt->star, "Hodge star k to optimise (0..d; default d)")->check(CLI::Range(0, 3));
  cmd->add_option("--stars", opt->stars, "Weighted combination of stars, e.g. 0:1,2:0.5 (overrides --star)");
  cmd->add_option("--energy", opt->energy, "hot22 (W2, Appendix A) | hot11 (W1, Appendix B)")
      ->check(CLI::IsMember({"hot22", "hot11"}))
      ->capture_default_str();
  cmd->add_option("--descent", opt->descent, "lbfgs (memory 7) | gradient")
      ->check(CLI::IsMember({"lbfgs", "gradient"}))
      ->capture_default_str();
  cmd->add_option("--tolerance", opt->tolerance,
                  "HOT phase: converged when the energy decreases by less than this per iteration, relatively, over 3 iterations")
      ->check(CLI::PositiveNumber & kFinite)
      ->capture_default_str();
  cmd->add_flag("--fix-boundary", opt->fix_boundary, "Never move boundary vertices");
  cmd->add_flag("--protect-features", opt->protect_features,
                "Give the feature curves' vertices protecting weights (CGAL's protecting balls) through the HOT\n"
                "phase: their chains of mesh edges cannot break, at a cost in outcentred tetrahedra");
  cmd->add_flag("--no-refine", opt->no_refine,
                "Keep exactly --vertices vertices. By default (method hot, sampled domains) a vertex is inserted at the\n"
                "middle of every missing feature chain edge and of every edge longer than 1.9 x the target size after\n"
                "the HOT phase, and the mesh is optimised again (3 rounds at most; the report's refined_vertices)");
  cmd->add_option("--sampling", opt->sampling,
                  "Initial vertices: lattice (hexagonal / body-centred cubic inside, even boundary samples) | random")
      ->check(CLI::IsMember({"lattice", "random"}))
      ->capture_default_str();
  cmd->add_option("--init-mesh", opt->init_mesh,
                  "Start from the vertices (and weights) of this mesh instead of sampling the domain\n"
                  "(e.g. a CGAL Mesh_3 ODT mesh; combine with --init-iterations 0). The result has the same\n"
                  "vertices (isolated ones included) and their refs; the connectivity is rebuilt, each simplex\n"
                  "takes the ref of the input simplex containing its centroid, boundary faces that of the\n"
                  "nearest input boundary face");
  cmd->add_option("-o,--output", opt->output, "Output mesh: .mesh (+ .sol weights), .msh, .vtu, .node/.ele, .off")->capture_default_str();
  add_output_encoding_options(cmd, opt->encoding);
  cmd->add_option("--report", opt->report, "JSON report: hot stats of the initial and final mesh, every iteration");
  cmd->add_option("--svg", opt->svg, "2D: picture of the mesh, power diagram and outcentred triangles");
  cmd->add_option("--dual", opt->dual, "Also write the weighted dual of the result (hot dual's files, OUT.*; see hot dual --help)");
  cmd->callback([opt, vertices_option] {
    const std::atomic<bool>& stop = install_interrupt_handler();  // before the set-up: a signal then stops cleanly
    if (!opt->output.empty()) make_parent_directory(opt->output);
    if (!opt->svg.empty()) make_parent_directory(opt->svg);
    if (!opt->report.empty()) make_parent_directory(opt->report);
    const auto t0 = std::chrono::steady_clock::now();
    auto domain = make_domain(opt->domain, opt->features);
    const int dim = domain->dim();
    if (opt->star > dim) throw Error("--star " + std::to_string(opt->star) + ": no such star in dimension " + std::to_string(dim));
    if (!opt->svg.empty() && dim != 2) throw Error("--svg is for 2D domains");
    std::unique_ptr<SizingField> sizing;
    if (!opt->size.empty()) {
      sizing = make_sizing_field(opt->size, dim);
      if (vertices_option->count() == 0 && opt->init_mesh.empty()) {
        const double n = vertices_for_size(*domain, *sizing, opt->seed);
        check_memory_for_vertices(dim, n, "--size " + opt->size);
        if (!(n >= dim + 1)) throw Error("--size " + opt->size + " gives " + std::to_string(n) + " vertices: too coarse for the domain");
        opt->vertices = int(std::lround(n));
        notes() << "hot: note: --size " << opt->size << ": " << opt->vertices << " vertices\n";
      }
    }
    // --feature-fit auto: exact feature curves when they pay at this vertex count (an --init-mesh keeps its own)
    bool exact_fit = opt->features.fit == FeatureFit::exact;
    if (opt->init_mesh.empty()) domain = fit_features(std::move(domain), opt->domain, opt->features, opt->vertices, &exact_fit);
    const bool graded = sizing && !sizing->is_uniform();
    if (opt->init_mesh.empty()) check_memory_for_vertices(dim, opt->vertices);
    std::vector<double> x, w;
    double field_scale = 1;  // the graded field's scale to the vertex count (the refinement's target)
    Mesh start;  // the --init-mesh, whose refs the result takes
    if (!opt->init_mesh.empty()) {
      start = read_mesh(opt->init_mesh);
      if (start.ambient_dim != dim || start.dim != dim)
        throw InputError(opt->init_mesh, 0, "--init-mesh: expected a " + std::to_string(dim) + "D mesh of the domain");
      note_isolated_vertices(start, opt->init_mesh);
      x = start.positions;
      w = start.weights;
      opt->vertices = start.num_vertices();
    } else {
      // (a graded field has no lattice: its points are sampled at the density h^-d)
      x = graded                        ? sample_domain(*domain, opt->vertices, opt->seed, *sizing, &field_scale)
          : opt->sampling == "lattice" ? lattice_sample_domain(*domain, opt->vertices, opt->seed)
                                       : sample_domain(*domain, opt->vertices, opt->seed);
    }
    if (w.empty()) w.assign(size_t(opt->vertices), 0.0);
    const double target_size = lattice_edge(*domain, opt->vertices);
    OptimizeOptions o;
    // sampled domains are refined (missing chain edges, edges over 1.9 target sizes); an --init-mesh keeps its
    // vertices
    o.refine = !opt->no_refine && opt->init_mesh.empty();
    o.target_size = graded ? field_scale : target_size;  // uniform, or the factor on the graded field
    o.method = parse_method(opt->method);
    if (opt->init != "auto") o.init = parse_method(opt->init);
    o.init_iterations = opt->init_iterations;
    o.iterations = opt->iterations;
    o.variables = opt->variables == "weights" ? Variables::weights
                  : opt->variables == "positions" ? Variables::positions : Variables::both;
    o.mix = opt->stars.empty() ? StarMix::single(opt->star >= 0 ? opt->star : dim) : parse_stars(opt->stars, dim);
    o.mix.energy = parse_hot_energy(opt->energy);
    o.lbfgs = opt->descent == "lbfgs";
    o.relative_tolerance = opt->tolerance;
    o.fix_boundary = opt->fix_boundary;
    o.protect_features = opt->protect_features;
    o.stop = &stop;
    o.sizing = graded ? sizing.get() : nullptr;  // a uniform field weighs every simplex alike: the plain energies
    ProgressBar bar("hot optimize");
    o.progress = [&bar](Phase phase, int it, int cap, double energy) {
      char detail[64];
      std::snprintf(detail, sizeof detail, "%s E/|M| %.6g", to_string(phase), energy);
      bar.update(it, cap, detail);
      if (verbose()) std::fprintf(stderr, "hot: iteration %d/%d %s\n", it, cap, detail);
      return true;
    };
    verbose_timing("set-up (domain, sampling)");
    const OptimizeResult res = optimize_mesh(*domain, x, w, o);
    bar.finish();
    verbose_timing("optimisation");
    const bool interrupted = res.stop == StopReason::interrupted;
    const std::string stop_reason = describe_stop(res);
    const int sig = interrupted ? interrupt_signal() : 0;
    if (interrupted) std::cerr << "hot: " << signal_name(sig) << ": writing the best mesh so far\n";

    StatsOptions so;
    so.hot11 = o.mix.energy == HotEnergy::hot11;  // HOT11 of every star in the report when it is optimised
    MeshGeometry final_geometry(res.mesh);
    const FeatureFidelity features = measure_features(*domain, res.mesh);
    const double longest_over_target =
        longest_edge_over_target(res.mesh, graded ? sizing.get() : nullptr, graded ? field_scale : target_size);
    const MeshStats before = mesh_stats(res.initial_mesh, so), after = mesh_stats(final_geometry, so);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
    const OutputSection writing;  // a signal now waits until the mesh, weights, picture and report are on disk
    Mesh out = res.mesh;
    if (!opt->init_mesh.empty()) transfer_references(start, out, res.original_index);
    write_mesh(opt->output, out, simplex_quality_fields(final_geometry), opt->encoding.write_options());
    if (!opt->dual.empty()) report_dual(write_dual(opt->dual, out), dim, false);
    if (!opt->svg.empty()) {
      SvgOptions so;
      so.title = domain->name() + ", " + opt->method + ", " + std::to_string(opt->vertices) + " vertices";
      so.curves = domain->feature_curves();
      write_file_atomically(opt->svg, mesh_svg(res.mesh, res.neighbors, so));
    }
    if (!opt->report.empty()) {
      nlohmann::json stars = nlohmann::json::object();
      for (int k = 0; k <= dim; ++k) stars["star" + std::to_string(k)] = o.mix.star_weight[size_t(k)];
      nlohmann::json rep = {{"domain", domain->name()},
                            {"vertices", opt->vertices},
                            {"seed", opt->seed},
                            {"method", opt->method},
                            {"optimize", opt->variables},
                            {"stars", stars},
                            {"energy", opt->energy},
                            {"initial", to_json(before)},
                            {"final", to_json(after)},
                            {"features", features_json(features, graded ? field_scale : target_size, longest_over_target, res.mesh)},
                            {"feature_fit", features.curves == 0 ? "none" : exact_fit ? "exact" : "chords"},
                            {"sizing", sizing ? to_json(measure_sizing(res.mesh, *sizing), *sizing) : nlohmann::json()},
                            {"initial_energy", res.initial_energy},
                            {"final_energy", res.final_energy},
                            {"stop_reason", stop_reason},
                            {"stop", to_string(res.stop)},
                            {"signal", interrupted ? signal_name(sig) : ""},
                            {"rebuilds", res.rebuilds},
                            {"kept_connectivity", res.kept},
                            {"evaluations", res.evaluations},
                            {"refined_vertices", res.refined_vertices},
                            {"refine_rounds", res.refine_rounds},
                            {"refine_rejected", res.refine_rejected},
                            {"seconds", secs},
                            {"iterations", history_json(res.history)}};
      write_file_atomically(opt->report, rep.dump(2) + "\n");
    }
    }
    if (!quiet()) {
      std::printf("%s: %s on %s, %d vertices, %zu iterations, %.2f s (%s)\n", opt->output.c_str(), opt->method.c_str(),
                  domain->name().c_str(), opt->vertices, res.history.size(), secs, stop_reason.c_str());
      if (res.refined_vertices > 0)
        std::printf("  refinement: %d vertices inserted in %d rounds (missing chain edges, edges over %.2g x the target "
                    "size); %d vertices in all\n", res.refined_vertices, res.refine_rounds, o.refine_ratio,
                    res.mesh.num_vertices());
      std::printf("  %-24s %14s %14s\n", "", "initial", "final");
      auto row = [](const char* name, double a, double b) { std::printf("  %-24s %14.6g %14.6g\n", name, a, b); };
      row("outcentred simplices", before.outcentered, after.outcentered);
      row("negative dual edges", before.negative_dual_edges, after.negative_dual_edges);
      row("min dual edge", before.min_dual_edge, after.min_dual_edge);
      row("hidden vertices", before.hidden_vertices, after.hidden_vertices);
      for (int k = 0; k <= dim; ++k) {
        const std::string name = "star" + std::to_string(k) + " HOT22 / |M|";
        row(name.c_str(), before.hot22[size_t(k)] / before.volume, after.hot22[size_t(k)] / after.volume);
      }
      row("energy (optimised)", res.initial_energy, res.final_energy);
      if (sizing) {
        const SizingConformity c = measure_sizing(res.mesh, *sizing);
        std::printf("  sizing %s: median edge length / h %.3f; in 5 bands of h:", sizing->description().c_str(), c.median_ratio);
        for (const auto& b : c.bands) std::printf(" %.3f", b.median_ratio);
        std::printf(" (worst band %.1f%% off)\n", 100 * c.worst_band_deviation);
      }
      if (features.curves > 0 || features.corners > 0)
        std::printf("  features: %d/%d corners kept, %d curves, %d curve vertices, %d of %d chain edges missing, Hausdorff %.3g "
                    "(%.2g of the diagonal); longest edge %.4g; longest / target size %.2f\n",
                    features.corners_kept, features.corners, features.curves, features.curve_vertices, features.missing_edges,
                    features.chain_edges, features.hausdorff, features.diagonal > 0 ? features.hausdorff / features.diagonal : 0.0,
                    features.longest_edge, longest_over_target);
    }
    if (interrupted)
      throw Interrupted(sig, std::string("interrupted by ") + signal_name(sig) + " (the best mesh so far was written)");
    if (stop.load())  // the signal came after the run had finished: the finished mesh is on disk
      throw Interrupted(interrupt_signal(), std::string("interrupted by ") + signal_name(interrupt_signal()) +
                                                " (after the run had finished: its mesh was written)");
  });
}

}  // namespace hot::cli
