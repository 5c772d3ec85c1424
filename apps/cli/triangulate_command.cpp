#include <iostream>
#include <random>

#include "commands.hpp"
#include "hot/io/sizing.hpp"
#include "hot/optimize/optimize.hpp"
#include "progress.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/stats.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot::cli {

namespace {

struct TriangulateCommandOptions {
  std::string domain = "disk", output = "out/disk.mesh", report;
  int vertices = 500;
  std::uint64_t seed = 1;
  double weight_noise = 0;
  OutputEncodingOptions encoding;
  FeatureOptions features;
  std::string size;
};

// The command's options (a table: one line each); returns --vertices, whose absence lets --size choose.
CLI::Option* declare_triangulate_options(CLI::App* cmd, TriangulateCommandOptions& opt) {
  cmd->add_option("--domain", opt.domain, "disk | square (2D), ball | box (3D), or a domain file")
      ->capture_default_str();
  CLI::Option* vertices_option = cmd->add_option("--vertices", opt.vertices, "Number of vertices")
                                     ->check(CLI::PositiveNumber)
                                     ->capture_default_str();
  cmd->add_option("--seed", opt.seed, "Random seed")->capture_default_str();
  cmd->add_option("--weight-noise", opt.weight_noise,
                  "Random weights uniform in [-a, a] * h^2 (h: mean spacing), to get a non-Delaunay regular mesh")
      ->check(CLI::NonNegativeNumber & kFinite)
      ->capture_default_str();
  cmd->add_option("-o,--output", opt.output, "Output mesh (.mesh writes .sol weights; .msh, .vtu, .off, .node)")
      ->capture_default_str();
  add_output_encoding_options(cmd, opt.encoding);
  add_feature_options(cmd, opt.features);
  cmd->add_option("--size", opt.size,
                  "Sizing field h: a number, an expression of x, y (z), or bg.mesh (+ bg.sol): points sampled at\n"
                  "the density h^-d (without --vertices, the field's scale sets the count)");
  cmd->add_option("--report", opt.report, "Write the hot stats JSON of the result here");
  return vertices_option;
}

// The seeded weights: zero, or uniform in [-a, a] h^2 with --weight-noise a.
std::vector<double> noise_weights(const TriangulateCommandOptions& opt, const Domain& domain) {
  const int dim = domain.dim();
  std::vector<double> w(size_t(opt.vertices), 0.0);
  if (opt.weight_noise > 0) {
    const double h = std::pow(domain.volume() / opt.vertices, 1.0 / dim);
    std::mt19937_64 rng(opt.seed ^ 0x9e3779b97f4a7c15ULL);
    std::uniform_real_distribution<double> u(-opt.weight_noise * h * h, opt.weight_noise * h * h);
    for (double& x : w) x = u(rng);
  }
  return w;
}

// A convex domain is the hull of its samples: the regular triangulation itself. Otherwise its restriction
// to the domain (the simplices whose barycentre is inside, as hot optimize meshes): the hull's simplices
// across holes and concavities are not part of the domain (they are flat slivers of boundary points,
// which the mesh would refuse as degenerate, or cover the hole of an annulus).
Mesh triangulate_domain(const Domain& domain, const std::vector<double>& pts, const std::vector<double>& w,
                        std::vector<int>& hidden) {
  Mesh mesh;
  if (domain.is_convex()) {
    RegularTriangulation rt = regular_triangulation(domain.dim(), pts, w);
    mesh = std::move(rt.mesh);
    hidden = std::move(rt.hidden);
  } else {
    RestrictedTriangulation rt = restricted_regular_triangulation(domain, pts, w);
    mesh = std::move(rt.mesh);
    hidden = std::move(rt.hidden);
  }
  return mesh;
}

void run_triangulate(TriangulateCommandOptions& opt, const CLI::Option* vertices_option) {
  if (!opt.output.empty()) make_parent_directory(opt.output);
  if (!opt.report.empty()) make_parent_directory(opt.report);
  auto domain = make_domain(opt.domain, opt.features);
  const int dim = domain->dim();
  std::unique_ptr<SizingField> sizing;
  if (!opt.size.empty()) {
    sizing = make_sizing_field(opt.size, dim);
    if (vertices_option->count() == 0) {
      const double n = vertices_for_size(*domain, *sizing, opt.seed);
      check_memory_for_vertices(dim, n, "--size " + opt.size);
      if (!(n >= dim + 1))
        throw Error("--size " + opt.size + " gives " + std::to_string(n) + " vertices: too coarse for the domain");
      opt.vertices = int(std::lround(n));
    }
  }
  check_memory_for_vertices(dim, opt.vertices);
  domain = fit_features(std::move(domain), opt.domain, opt.features, opt.vertices);
  const std::vector<double> pts =
      sizing ? sample_domain(*domain, opt.vertices, opt.seed, *sizing) : sample_domain(*domain, opt.vertices, opt.seed);
  const std::vector<double> w = noise_weights(opt, *domain);
  std::vector<int> hidden;
  Mesh mesh = triangulate_domain(*domain, pts, w, hidden);
  // checked against the domain before it is written (hidden vertices are the power test's, and said)
  check_mesh_fits(*domain, mesh, false);
  assign_region_refs(*domain, mesh);  // the pieces between 2D constraints
  if (!hidden.empty()) notes() << "hot: " << hidden.size() << " vertices are hidden by the power test\n";
  MeshGeometry geometry(mesh);
  const MeshStats st = mesh_stats(geometry);
  {
    const auto fields = simplex_quality_fields(geometry);
    const OutputSection writing;
    write_mesh(opt.output, mesh, fields, opt.encoding.write_options());
    if (!opt.report.empty()) write_file_atomically(opt.report, to_json(st).dump(2) + "\n");
  }
  if (!quiet()) std::cout << to_table(st, opt.output);
}

}  // namespace

void add_triangulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("triangulate",
                                 "Sample a domain (seeded) and build the regular triangulation of the weighted points\n"
                                 "(restricted to the domain when it is not convex).");
  auto opt = std::make_shared<TriangulateCommandOptions>();
  CLI::Option* vertices_option = declare_triangulate_options(cmd, *opt);
  cmd->callback([opt, vertices_option] { run_triangulate(*opt, vertices_option); });
}

}  // namespace hot::cli
