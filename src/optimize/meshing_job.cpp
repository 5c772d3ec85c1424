// The meshing job (hot/optimize/meshing_job.hpp): a user's request parsed, checked and run, and its report.
#include "hot/optimize/meshing_job.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cmath>
#include <string>
#include <utility>

#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/io/sizing.hpp"
#include "stage_clock.hpp"

namespace hot {

namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void bad_choice(const char* option, const std::string& value, const char* choices) {
  throw OptionError(std::string(option) + ": expected " + choices + ", got '" + value + "'");
}

// The scalar options' ranges (the string options are checked by their parsers).
void check_ranges(const JobOptions& o) {
  if (o.vertices && (*o.vertices < 4 || *o.vertices > 100000000))
    throw OptionError("vertices: expected 4 .. 100000000, got " + std::to_string(*o.vertices));
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    throw OptionError("tolerance: must be a positive finite number");
  if (o.iterations < -1) throw OptionError("iterations: must be >= 0 (or -1: to convergence)");
  if (o.init_iterations < -1) throw OptionError("init_iterations: must be >= 0 (or -1: to convergence)");
  if (!(o.features.angle >= 0 && o.features.angle <= 180))
    throw OptionError("feature_angle: expected 0 .. 180 degrees");
  if (!(o.exude_degrees >= 0 && o.exude_degrees <= 60)) {
    char got[40];
    std::snprintf(got, sizeof got, "%g", o.exude_degrees);
    throw OptionError(std::string("exude: expected 0 (off) .. 60 degrees, got ") + got);
  }
  if (!o.init_mesh.empty() && !o.points.empty()) throw OptionError("give a start mesh or start points, not both");
  parse_method(o.method);
  if (o.init != "auto") parse_init(o.init, 3);
  parse_variables(o.variables);
  parse_hot_energy(o.energy);
  parse_descent(o.descent);
  parse_sampling(o.sampling);
}

// The options of optimize_mesh that come straight from the request (the rest depend on the domain and the
// start: mesh_domain).
OptimizeOptions parsed_options(const JobOptions& o, int dim) {
  OptimizeOptions oo;
  oo.method = parse_method(o.method);
  if (o.init != "auto") oo.init = parse_init(o.init, dim);
  oo.init_iterations = o.init_iterations;
  oo.iterations = o.iterations;
  oo.variables = parse_variables(o.variables);
  oo.mix = select_stars(o.star, o.stars, dim);
  oo.mix.energy = parse_hot_energy(o.energy);
  oo.lbfgs = parse_descent(o.descent);
  oo.relative_tolerance = o.tolerance;
  oo.fix_boundary = o.fix_boundary;
  oo.protect_features = o.protect_features;
  oo.sliver_degrees = o.exude_degrees;
  oo.stop = o.stop;
  oo.progress = o.progress;
  return oo;
}

void note(const JobOptions& o, const std::string& text) {
  if (o.note) o.note(text);
}

// The size field, and the vertex count it sets when none is given and the domain is sampled.
std::unique_ptr<SizingField> size_field(const JobOptions& o, const Domain& domain, bool sampled, int& vertices) {
  if (o.size.empty()) return nullptr;
  const int dim = domain.dim();
  std::unique_ptr<SizingField> sizing = make_sizing_field(o.size, dim);
  if (!o.vertices && sampled) {
    const double n = vertices_for_size(domain, *sizing, o.seed);
    check_memory_for_vertices(dim, n, "size " + o.size);
    if (!(n >= dim + 1))
      throw Error("size " + o.size + " gives " + std::to_string(n) + " vertices: too coarse for the domain");
    vertices = int(std::lround(n));
    note(o, "size " + o.size + ": " + std::to_string(vertices) + " vertices");
  }
  return sizing;
}

// Thin features (JobOptions::thin_features): the sizes of the domain's features thinner than the target edge of a
// uniform mesh of r.vertices vertices, spread with a bounded gradation, as the size field (the smaller of it and
// the user's); the vertex count from the field when it sets the count, else the count asked for plus what the
// thin features add (the field's count against the uniform one).
void size_thin_features(const JobOptions& o, const Domain& domain, JobResult& r) {
  const double h = lattice_edge(domain, r.vertices);
  const std::vector<double> samples = domain.thin_feature_sizes(h);
  if (samples.empty()) return;
  const int dim = domain.dim();
  std::vector<double> points, sizes;
  ThinFeatures thin{int(samples.size() / 4), h, h, 0};
  for (size_t k = 0; k + 4 <= samples.size(); k += 4) {
    points.insert(points.end(), samples.begin() + long(k), samples.begin() + long(k) + 3);
    sizes.push_back(std::max(samples[k + 3], kThinFloor * h));
    thin.smallest = std::min(thin.smallest, samples[k + 3]);
  }
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  std::unique_ptr<SizingField> field =
      make_point_size_field(dim, lo, hi, points, sizes, h, kThinGradation, kThinFloor * h / 2);
  const std::unique_ptr<SizingField> flat = make_uniform_sizing(dim, h);
  const SizingField* both[] = {flat.get(), field.get()};
  const std::vector<double> counts = vertices_for_sizes(domain, both, o.seed);
  const double uniform = counts[0], with_thin = counts[1];
  // A few thin spots are left to the lattice start and the refinement (a graded start has no lattice: on fandisk
  // and anchor at 2,000 vertices, 527 and 16 points thinner than h would add 4 and 1 vertices, and the graded
  // start gave 511 / 1,065 outcentred tetrahedra against 216 / 172 from the lattice).
  if (with_thin < (1 + kThinMinGain) * uniform) return;
  if (r.sizing) field = make_min_sizing(std::move(r.sizing), std::move(field));
  r.sizing = std::move(field);
  const int before = r.vertices;
  if (!o.vertices && !o.size.empty())
    r.vertices = int(std::lround(vertices_for_size(domain, *r.sizing, o.seed)));
  else
    r.vertices = int(std::lround(double(r.vertices) * with_thin / uniform));
  check_memory_for_vertices(dim, r.vertices, "vertices (with the thin features)");
  thin.added_vertices = r.vertices - before;
  r.thin = thin;
  char text[200];
  std::snprintf(text, sizeof text,
                "%d points on features thinner than the target edge %.4g (down to %.3g): sized to "
                "them, %d vertices in all (%+d)",
                thin.points, h, thin.smallest, r.vertices, thin.added_vertices);
  note(o, text);
}

// The start mesh of JobOptions::init_mesh, checked against the domain.
Mesh read_start_mesh(const JobOptions& o, int dim) {
  Mesh start = read_mesh(o.init_mesh);
  if (start.ambient_dim != dim || start.dim != dim)
    throw InputError(o.init_mesh, 0, "start mesh: expected a " + std::to_string(dim) + "D mesh of the domain");
  const int isolated = count_unreferenced_vertices(start);
  if (isolated > 0)
    note(o, o.init_mesh + ": " + std::to_string(isolated) +
                (isolated == 1 ? " isolated vertex" : " isolated vertices") +
                " (used by no simplex) kept in place with " + (isolated == 1 ? "its weight" : "their weights"));
  return start;
}

// Samples that the start's restriction leaves in no simplex, corners excepted, are dropped: a vertex on a blade's
// edge whose faces the sampling left too sparse there, every tetrahedron at it crossing the outside, or on the side
// of a hole 1e-14 from the outer boundary (the optimisation keeps vertices in their simplices, but cannot bring
// one back). Returns how many.
int drop_samples_in_no_simplex(const Domain& domain, std::vector<double>& x) {
  const int d = domain.dim();
  const std::vector<double> w(x.size() / size_t(d), 0.0), corners = domain.corners();
  const RestrictedTriangulation rt = restricted_regular_triangulation(domain, x, w);
  std::vector<char> drop(w.size(), 0);
  int dropped = 0;
  for (int v : rt.hidden) {
    bool corner = false;
    for (size_t c = 0; c + size_t(d) <= corners.size() && !corner; c += size_t(d))
      corner = std::equal(corners.begin() + long(c), corners.begin() + long(c) + d, x.begin() + long(v) * d);
    if (!corner) drop[size_t(v)] = 1, ++dropped;
  }
  if (dropped == 0) return 0;
  std::vector<double> kept;
  kept.reserve(x.size());
  for (size_t v = 0; v < drop.size(); ++v)
    if (!drop[v]) kept.insert(kept.end(), x.begin() + long(v) * d, x.begin() + long(v + 1) * d);
  x = std::move(kept);
  return dropped;
}

// The vertices to start from: the start mesh's, the given points, or samples of the domain (a graded field
// has no lattice: its points are sampled at the density h^-d; field_scale: the field's factor to the count).
void start_vertices(const JobOptions& o, const Domain& domain, const SizingField* graded, const Mesh* start,
                    int& vertices, std::vector<double>& x, std::vector<double>& w, double& field_scale) {
  const int dim = domain.dim();
  if (start) {
    x = start->positions, w = start->weights;
    vertices = start->num_vertices();
  } else if (!o.points.empty()) {
    if (o.points_dim != dim || o.points.size() % size_t(dim) != 0)
      throw OptionError("points: expected " + std::to_string(dim) + "D points for this domain");
    x = o.points, w = o.weights;
    vertices = int(x.size() / size_t(dim));
    if (!w.empty() && w.size() != size_t(vertices)) throw OptionError("weights: expected one per point");
  } else {
    check_memory_for_vertices(dim, vertices, "vertices");
    x = graded                       ? sample_domain(domain, vertices, o.seed, *graded, &field_scale)
        : parse_sampling(o.sampling) ? lattice_sample_domain(domain, vertices, o.seed)
                                     : sample_domain(domain, vertices, o.seed);
    // (not in a convex domain, where no blade or gap can leave a sample out and the check would only cost the
    // start's triangulation again: 0.2 s of the ball's 20,000 vertices)
    const int dropped = domain.is_convex() ? 0 : drop_samples_in_no_simplex(domain, x);
    if (dropped > 0) {
      vertices -= dropped;
      note(o, std::to_string(dropped) + (dropped == 1 ? " sample" : " samples") +
                  " in no simplex of the start left out (the domain is thinner there than the sampling "
                  "resolves: a blade's edge, a gap)");
    }
  }
  if (w.empty()) w.assign(size_t(vertices), 0.0);
}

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

// Every stage's wall and CPU seconds, the statistics last.
nlohmann::json stages_json(const JobResult& r, const JobSummary& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (const StageTime& t : r.stages) rows.push_back({{"stage", t.stage}, {"wall", t.wall}, {"cpu", t.cpu}});
  rows.push_back({{"stage", s.time.stage}, {"wall", s.time.wall}, {"cpu", s.time.cpu}});
  return rows;
}

}  // namespace

const char* to_string(Variables variables) {
  switch (variables) {
    case Variables::weights: return "weights";
    case Variables::positions: return "positions";
    case Variables::both: return "both";
  }
  return "?";
}

Variables parse_variables(const std::string& name) {
  if (name == "weights") return Variables::weights;
  if (name == "positions") return Variables::positions;
  if (name == "both") return Variables::both;
  bad_choice("optimize", name, "weights, positions or both");
}

Method parse_init(const std::string& name, int dim) {
  if (name == "auto") return default_init(dim);
  if (name == "cvt") return Method::cvt;
  if (name == "odt") return Method::odt;
  bad_choice("init", name, "cvt, odt or auto");
}

bool parse_descent(const std::string& name) {
  if (name == "lbfgs") return true;
  if (name == "gradient") return false;
  bad_choice("descent", name, "lbfgs or gradient");
}

bool parse_sampling(const std::string& name) {
  if (name == "lattice") return true;
  if (name == "random") return false;
  bad_choice("sampling", name, "lattice or random");
}

FeatureFit parse_feature_fit(const std::string& name) {
  if (name == "chords") return FeatureFit::chords;
  if (name == "exact") return FeatureFit::exact;
  if (name == "auto") return FeatureFit::automatic;
  bad_choice("feature_fit", name, "chords, exact or auto");
}

JobResult mesh_domain(const JobOptions& o) {
  detail::StageClock clock;
  check_ranges(o);
  JobResult r;
  std::unique_ptr<Domain> made = o.domain ? nullptr : make_domain(o.domain_spec, o.features);
  const Domain& given = o.domain ? *o.domain : *made;
  const int dim = given.dim();
  for (const std::string& text : given.notes()) note(o, given.name() + ": " + text);
  if (o.check_domain) o.check_domain(given);
  r.options = parsed_options(o, dim);
  const bool sampled = o.init_mesh.empty() && o.points.empty();
  r.vertices = o.vertices.value_or(500);
  r.sizing = size_field(o, given, sampled, r.vertices);
  // FeatureFit::automatic: exact feature curves when they pay at this vertex count (a given start keeps its own)
  r.exact_fit = o.features.fit == FeatureFit::exact;
  if (made && sampled) made = fit_features(std::move(made), o.domain_spec, o.features, r.vertices, &r.exact_fit);
  r.domain = made ? std::shared_ptr<const Domain>(std::move(made)) : o.domain;
  clock.lap(r.stages, "domain");
  const Domain& domain = *r.domain;
  if (o.thin_features && sampled) size_thin_features(o, domain, r);
  r.graded = r.sizing && !r.sizing->is_uniform();
  Mesh start;  // the start mesh, whose refs the result takes
  if (!o.init_mesh.empty()) start = read_start_mesh(o, dim);
  std::vector<double> x, w;
  double field_scale = 1;
  start_vertices(o, domain, r.graded ? r.sizing.get() : nullptr, o.init_mesh.empty() ? nullptr : &start, r.vertices, x,
                 w, field_scale);
  r.target_size = r.graded ? field_scale : lattice_edge(domain, r.vertices);
  // sampled domains are refined (missing chain edges, edges over 1.9 target sizes); a given start keeps its
  // vertices
  r.options.refine = o.refine && sampled;
  r.options.target_size = r.target_size;
  r.options.sizing = r.graded ? r.sizing.get() : nullptr;  // a uniform field weighs every simplex alike
  clock.lap(r.stages, o.init_mesh.empty() && o.points.empty() ? "sampling" : "start mesh");
  r.run = optimize_mesh(domain, std::move(x), std::move(w), r.options);
  if (!o.init_mesh.empty()) transfer_references(start, r.run.mesh, r.run.original_index);
  clock.lap("optimisation");  // its stages are the run's
  r.stages.insert(r.stages.end(), r.run.stages.begin(), r.run.stages.end());
  // The output checked against the domain (no hidden vertex where the job placed the vertices); an interrupted
  // run's best mesh is written as it is.
  if (r.run.stop != StopReason::interrupted) {
    check_mesh_fits(domain, r.run.mesh, sampled);
    clock.lap(r.stages, "check");
  }
  return r;
}

JobSummary summarize(const JobResult& r) {
  detail::StageClock clock;
  JobSummary s;
  StatsOptions so;
  so.hot11 = r.options.mix.energy == HotEnergy::hot11;  // HOT11 of every star when it is what was optimised
  s.geometry = std::make_unique<MeshGeometry>(r.run.mesh);
  s.features = measure_features(*r.domain, r.run.mesh);
  s.longest_over_target = longest_edge_over_target(r.run.mesh, r.graded ? r.sizing.get() : nullptr, r.target_size);
  s.initial = mesh_stats(r.run.initial_mesh, so);
  s.final = mesh_stats(*s.geometry, so);
  if (r.sizing) s.sizing = measure_sizing(r.run.mesh, *r.sizing);
  s.time = clock.lap("statistics");
  return s;
}

nlohmann::json job_report(const JobOptions& o, const JobResult& r, const JobSummary& s, double seconds) {
  const int dim = r.domain->dim();
  nlohmann::json stars = nlohmann::json::object();
  for (int k = 0; k <= dim; ++k) stars["star" + std::to_string(k)] = r.options.mix.star_weight[size_t(k)];
  // the features, with the target size and the longest edge over it (graded: over the local target)
  nlohmann::json features = to_json(s.features, r.run.mesh);
  features["target_size"] = r.target_size;
  features["longest_edge_over_target"] = s.longest_over_target;
  const OptimizeResult& run = r.run;
  return {{"domain", r.domain->name()},
          {"vertices", r.vertices},
          {"seed", o.seed},
          {"method", to_string(r.options.method)},
          {"optimize", to_string(r.options.variables)},
          {"stars", stars},
          {"energy", to_string(r.options.mix.energy)},
          {"initial", to_json(s.initial)},
          {"final", to_json(s.final)},
          {"features", features},
          {"feature_fit", s.features.curves == 0 ? "none"
                          : r.exact_fit          ? "exact"
                                                 : "chords"},
          {"sizing", s.sizing ? to_json(*s.sizing, *r.sizing) : nlohmann::json()},
          {"thin_features", r.thin ? nlohmann::json{{"points", r.thin->points},
                                                    {"smallest", r.thin->smallest},
                                                    {"target", r.thin->target},
                                                    {"floor", kThinFloor * r.thin->target},
                                                    {"added_vertices", r.thin->added_vertices}}
                                   : nlohmann::json()},
          {"initial_energy", run.initial_energy},
          {"final_energy", run.final_energy},
          {"stop_reason", describe_stop(run)},
          {"stop", to_string(run.stop)},
          {"signal", ""},
          {"rebuilds", run.rebuilds},
          {"rebuilds_by_flips", run.rebuilds_by_flips},
          {"kept_connectivity", run.kept},
          {"evaluations", run.evaluations},
          {"refined_vertices", run.refined_vertices},
          {"refine_rounds", run.refine_rounds},
          {"refine_rejected", run.refine_rejected},
          {"exact_fallbacks", run.exact_fallbacks},
          {"exudation",
           {{"below_degrees", r.options.sliver_degrees},
            {"slivers_before", run.exude.slivers_before},
            {"slivers_after", run.exude.slivers_after},
            {"vertices_reweighted", run.exude.pumped},
            {"vertices_moved", run.exude.moved},
            {"undone", run.exude.undone},
            {"min_dihedral_before", run.exude.min_dihedral_before},
            {"min_dihedral_after", run.exude.min_dihedral_after}}},
          {"seconds", seconds},
          {"stages", stages_json(r, s)},
          {"iterations", history_json(run.history)}};
}

}  // namespace hot
