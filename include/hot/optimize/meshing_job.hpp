#pragma once
// The meshing job: the one place that turns a user's request — a domain, a size or a vertex count, the
// features, the stars, the method, a seed — into a validated run of optimize_mesh and its report. `hot
// optimize` and Python's hot.optimize only fill in JobOptions and print or convert the JobResult (as every
// front end of CGAL's Mesh_3 calls make_mesh_3 with named parameters).
//
//   JobOptions --mesh_domain--> JobResult --summarize--> JobSummary --job_report--> the JSON report
//
// Every string option is parsed here (parse_job_options: names of methods, stars, energies, ...) and every
// range is checked here, so that the command line and Python give the same errors for the same request.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/mesh_geometry.hpp"
#include "hot/core/sizing.hpp"
#include "hot/core/stats.hpp"
#include "hot/optimize/optimize.hpp"

namespace hot {

// A user's request. Strings hold what a user types (the command line's option values, Python's keywords);
// mesh_domain parses and checks them.
struct JobOptions {
  // The domain: make_domain's spec ("disk", "square", "lshape", "ball", "box" or a file), or, when `domain` is
  // set, that domain (built by the caller: Python's polygon arrays and surface meshes).
  std::string domain_spec = "disk";
  std::shared_ptr<const Domain> domain;
  FeatureOptions features;
  // Sizing field: "" (none), a number, an expression of x, y (z), or a background mesh bg.mesh (make_sizing_field).
  std::string size;
  // The vertex count; empty: 500, or the size field's own count when `size` is given.
  std::optional<int> vertices;
  std::uint64_t seed = 1;
  std::string method = "hot";        // cvt | odt | hot
  std::string init = "auto";         // cvt | odt | auto (default_init)
  std::string variables = "both";    // weights | positions | both
  int star = -1;                     // -1: *d
  std::string stars;                 // "0:1,2:0.5" (parse_stars); overrides star
  std::string energy = "hot22";      // hot22 | hot11
  std::string descent = "lbfgs";     // lbfgs | gradient
  std::string sampling = "lattice";  // lattice | random
  int iterations = -1;               // the last phase's limit; -1: to convergence
  int init_iterations = -1;          // the initialisation's; -1: to convergence
  double tolerance = OptimizeOptions{}.relative_tolerance;
  bool fix_boundary = false;
  bool protect_features = false;
  bool refine = true;  // sampled domains only: a given start keeps its vertices
  // 3D, method hot: tetrahedra with a dihedral angle below this many degrees are exuded by weights after the
  // optimisation (OptimizeOptions::sliver_degrees); 0: off.
  double exude_degrees = 16;
  // Sampled surface domains: walls and plates thinner than the target edge get their local thickness as
  // the size there (Domain::thin_feature_sizes; down to a fifth of the target, growing away from them by
  // kThinGradation), on top of `size`, when they need at least kThinMinGain more vertices; the vertex count grows by
  // what they need (JobResult::thin).
  bool thin_features = true;
  // A start instead of sampling the domain: the vertices (and weights) of the mesh in this file, whose refs the
  // result then takes (transfer_references) ...
  std::string init_mesh;
  // ... or these points (points_dim coordinates each, which must be the domain's dimension) and weights
  // (empty: zero).
  std::vector<double> points, weights;
  int points_dim = 0;
  const std::atomic<bool>* stop = nullptr;  // OptimizeOptions::stop
  // OptimizeOptions::progress, and a note for people ("size 0.05: 1234 vertices").
  std::function<bool(const Progress& progress)> progress;
  std::function<void(const std::string& note)> note;
  // Called with the domain as soon as it is made, before anything is sampled: a front end's own checks (a
  // picture that only 2D meshes have).
  std::function<void(const Domain& domain)> check_domain;
};

// The automatic sizing of thin features (JobOptions::thin_features).
inline constexpr double kThinGradation = 0.3;  // h grows by 0.3 of the distance from a thin feature
inline constexpr double kThinFloor = 0.2;      // and is never below 0.2 of the target edge
inline constexpr double kThinMinGain = 0.02;   // applied when it needs 2% more vertices than a uniform mesh
struct ThinFeatures {
  int points = 0;          // sample points thinner than the target edge
  double smallest = 0;     // their smallest size (before the floor)
  double target = 0;       // the target edge they were measured against
  int added_vertices = 0;  // the vertices the sizing added to the count asked for
};

// What ran and what came out.
struct JobResult {
  std::shared_ptr<const Domain> domain;  // as meshed (feature curves fitted for the vertex count)
  std::unique_ptr<SizingField> sizing;   // the size field, null without one
  OptimizeOptions options;               // the options optimize_mesh ran with (options.sizing: sizing, when graded)
  OptimizeResult run;                    // its result; run.mesh carries the start mesh's refs when there was one
  int vertices = 0;                      // the vertex count asked for (run.mesh adds the refinement's)
  bool graded = false;                   // a non-uniform size field
  bool exact_fit = false;                // the feature curves are exact (FeatureFit)
  double target_size = 0;                // the target edge length (graded: the field's factor)
  std::optional<ThinFeatures> thin;      // when the domain has features thinner than the target edge
  // domain, sampling, then optimize_mesh's stages (OptimizeResult::stages)
  std::vector<StageTime> stages;
};

// The measurements of a result for people and reports: the statistics of the start and of the result, how
// well the features were kept and how well the size field was followed.
struct JobSummary {
  std::unique_ptr<MeshGeometry> geometry;  // of the result (for its quality fields: simplex_quality_fields)
  MeshStats initial, final;
  FeatureFidelity features;
  double longest_over_target = 0;          // longest_edge_over_target, with the field when graded
  std::optional<SizingConformity> sizing;  // with a size field
  StageTime time;                          // of the measurements ("statistics")
};

// Parses, checks and runs the request. Throws hot::Error (with the option's name) for a bad value, and
// whatever the domain, the files and optimize_mesh throw.
JobResult mesh_domain(const JobOptions& options);

JobSummary summarize(const JobResult& result);

// The JSON report of `hot optimize --report` (field names are part of the interface); `seconds`: the run's
// time as the caller measured it; "signal" is "" (a caller that caught one names it).
nlohmann::json job_report(const JobOptions& options, const JobResult& result, const JobSummary& summary,
                          double seconds);

// The option names of JobOptions, parsed (each throws hot::Error "NAME: expected a, b or c, got 'x'").
Variables parse_variables(const std::string& name);
Method parse_init(const std::string& name, int dim);  // "auto": default_init(dim); "hot" is refused
bool parse_descent(const std::string& name);          // true: lbfgs
bool parse_sampling(const std::string& name);         // true: lattice
FeatureFit parse_feature_fit(const std::string& name);

}  // namespace hot
