// Fig. 11 of the paper: *3 weight-only optimisation of a given high-quality ODT tet mesh (positions and
// connectivity kept exactly): a few (30) L-BFGS iterations and the exact *3 solve, on a CGAL Mesh_3 ODT ball
// and on CGAL's demo sphere.mesh (the paper's Bimba con Nastrino is not available).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "hot/core/dec.hpp"
#include "hot/core/error.hpp"
#include "experiments/experiments.hpp"
#include "experiments/experiments_3d.hpp"
#include "hot/core/geometry.hpp"
#include "common.hpp"
#include "hot/io/io.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/stard_weights.hpp"
#include "hot/core/stats.hpp"

namespace hot::experiments {

namespace {

// |c_T - b_T| / bbox diagonal of every tetrahedron.
std::vector<double> circumcenter_offsets(const Mesh& mesh) {
  const CellFields f = simplex_quality_fields(mesh);
  return f.at("circumcenter_offset");
}

}  // namespace

namespace {

struct Input {
  std::string name, path, missing;
};

struct Variant {
  std::string method;
  Mesh mesh;
  int iterations = 0;
  double seconds = 0;
};

constexpr int kLbfgsIterations = 30;

// One run of the experiment: per input mesh, its weight variants and their rows.
class TetweightsExperiment {
 public:
  explicit TetweightsExperiment(const Options& options) : options_(options) {
    r_.experiment = "tetweights";
    r_.columns = {"mesh",
                  "method",
                  "vertices",
                  "tetrahedra",
                  "outcentered",
                  "negative_dual_edges",
                  "far_circumcenters",
                  "above_t1",
                  "max_offset",
                  "min_dual_edge",
                  "star3_l1",
                  "star3_l2",
                  "energy_star3",
                  "iterations",
                  "seconds"};
    r_.paper = {{"figure", "11"},
                {"mesh", "Bimba con Nastrino ODT mesh, 195K tets / 36K vertices (not available to us)"},
                {"iterations", 30},
                {"outcentered_odt", 17041},
                {"outcentered_hot", 5489},
                {"outcentered_ratio", 5489.0 / 17041},
                {"star3_linear_l1_l2_reduction", 0.16},
                {"far_fraction", 0.005},
                {"above_t1_odt", 192},
                {"above_t1_hot", 1}};
    dir_ = output_dir(options, "tetweights");
  }

  Result run() {
    const std::vector<Input> inputs = input_meshes();
    for (const auto& in : inputs) {
      if (stopped(options_)) break;
      if (!in.missing.empty()) {
        r_.rows.push_back({{"mesh", in.name}, {"method", "missing"}});
        r_.notes.push_back(in.name + ": " + in.missing);
        continue;
      }
      progress(options_, "tetweights: " + in.name + ": reading");
      const Mesh input = read_tet_mesh(in.path);
      std::vector<Variant> variants;
      if (!weight_variants(in, input, variants)) break;
      measure_variants(in, variants);
    }
    add_setting_notes();
    return std::move(r_);
  }

 private:
  const Options& options_;
  Result r_;
  std::string dir_;
  const ScalarField linear_ = linear_field({0.8, -0.5, 0.3}, 0.1);

  // The CGAL Mesh_3 ODT ball (made here) and CGAL's demo sphere.mesh; `missing` says why one is not there.
  std::vector<Input> input_meshes() {
    std::vector<Input> inputs;
    const double ball_size = options_.quick ? 0.12 : 0.045;  // full: ~35K vertices, ~195K tets, as the Bimba
    try {
      const std::string tool = hot_mesh3_path(options_);
      progress(options_, "tetweights: CGAL Mesh_3 ODT ball");
      Mesh3Request req;
      req.size = ball_size;
      req.optimize = "odt";
      req.seed = options_.seed;
      char name[64];
      std::snprintf(name, sizeof name, "cgal_odt_ball_h%g", ball_size);
      req.output = dir_ + "/" + name + ".mesh";
      const Mesh3Output out = run_mesh3(tool, req);
      char note[256];
      std::snprintf(note, sizeof note,
                    "%s: CGAL Mesh_3 refinement %.2f s + odt_optimize_mesh_3 (100 iterations) %.2f s", name,
                    out.seconds_mesh, out.seconds_optimize);
      r_.notes.push_back(note);
      inputs.push_back({name, req.output, ""});
    } catch (const Error& e) {
      inputs.push_back({"cgal_odt_ball", "", std::string("no CGAL Mesh_3 ODT ball: ") + e.what()});
    }
    {
      const std::string rel = "data/external/examples/Tetrahedral_remeshing/data/sphere.mesh";
      const std::string path = find_data_file(rel);
      if (path.empty())
        inputs.push_back({"cgal_demo_sphere", "", rel + " is missing: run `make data` (scripts/fetch-test-data.sh)"});
      else
        inputs.push_back({"cgal_demo_sphere", path, ""});
    }
    return inputs;
  }

  // The input and its weight-only variants; false when a signal stopped the run.
  bool weight_variants(const Input& in, const Mesh& input, std::vector<Variant>& variants) {
    const int lbfgs_iterations = kLbfgsIterations;
    variants.push_back({"input", input, 0, 0.0});
    {
      progress(options_, "tetweights: " + in.name + ": 30 L-BFGS iterations");
      const auto t0 = std::chrono::steady_clock::now();
      const FixedWeightsResult res = optimize_weights_fixed(input, StarMix::single(3), lbfgs_iterations);
      Variant v{"30-iterations", input, res.iterations, seconds_since(t0)};
      v.mesh.weights = res.weights;
      variants.push_back(std::move(v));
    }
    if (stopped(options_)) return false;
    {
      progress(options_, "tetweights: " + in.name + ": 30 half-step sweeps");
      const auto t0 = std::chrono::steady_clock::now();
      const StarDResult res = stard_weights_local(input, lbfgs_iterations, 0.0);
      Variant v{"30-local", input, res.iterations, seconds_since(t0)};
      v.mesh.weights = res.weights;
      variants.push_back(std::move(v));
    }
    if (stopped(options_)) return false;
    {
      progress(options_, "tetweights: " + in.name + ": 30 iterations keeping the mesh regular");
      const auto t0 = std::chrono::steady_clock::now();
      const FixedWeightsResult res = optimize_weights_keep_regular(input, StarMix::single(3), lbfgs_iterations);
      Variant v{"30-keep-regular", input, res.iterations, seconds_since(t0)};
      v.mesh.weights = res.weights;
      variants.push_back(std::move(v));
    }
    if (stopped(options_)) return false;
    {
      progress(options_, "tetweights: " + in.name + ": exact solve");
      const auto t0 = std::chrono::steady_clock::now();
      const StarDResult res = stard_weights_global(input);
      Variant v{"exact", input, 1, seconds_since(t0)};
      v.mesh.weights = res.weights;
      variants.push_back(std::move(v));
    }
    return true;
  }

  // A row per variant (its mesh written, the input's excepted), then the ratios to the input as notes.
  void measure_variants(const Input& in, const std::vector<Variant>& variants) {
    // Fig. 11's second threshold: raised until the 30-iteration HOT mesh has a single far tetrahedron.
    double t1 = 0;
    {
      std::vector<double> off = circumcenter_offsets(variants[1].mesh);
      std::sort(off.begin(), off.end(), std::greater<>());
      t1 = off.size() >= 2 ? off[1] : 0.0;
    }
    const size_t first_row = r_.rows.size();
    for (const auto& v : variants) {
      if (stopped(options_)) break;
      progress(options_, "tetweights: " + in.name + ": measuring " + v.method);
      r_.rows.push_back(variant_row(in, v, t1));
      if (v.method != "input") {
        const std::string file = dir_ + "/" + in.name + "_" + v.method + ".vtu";
        write_mesh(file, v.mesh, simplex_quality_fields(v.mesh));
        r_.files.push_back(file);
      }
    }
    if (r_.rows.size() == first_row + variants.size()) add_ratio_notes(in, first_row, t1);
  }

  nlohmann::ordered_json variant_row(const Input& in, const Variant& v, double t1) const {
    nlohmann::ordered_json row;
    row["mesh"] = in.name;
    row["method"] = v.method;
    StatsOptions so;
    so.hot11 = false;
    const MeshStats st = mesh_stats(v.mesh, so);
    const Complex cx = build_complex(v.mesh);
    const PrimalDual g = primal_dual_geometry(v.mesh, cx);
    const HodgeStarErrors e = hodge_star_errors(v.mesh, cx, g, 3, linear_);
    const std::vector<double> off = circumcenter_offsets(v.mesh);
    row["vertices"] = st.vertices;
    row["tetrahedra"] = st.simplices;
    row["outcentered"] = st.outcentered;
    row["negative_dual_edges"] = st.negative_dual_edges;
    row["far_circumcenters"] = st.far_circumcenters;
    row["above_t1"] = int(std::count_if(off.begin(), off.end(), [&](double o) { return o > t1; }));
    row["max_offset"] = off.empty() ? 0.0 : *std::max_element(off.begin(), off.end());
    row["min_dual_edge"] = st.min_dual_edge;
    row["star3_l1"] = e.star.l1;
    row["star3_l2"] = e.star.l2;
    row["energy_star3"] = st.hot22[3];
    row["iterations"] = v.iterations;
    row["seconds"] = v.seconds;
    return row;
  }

  // Relative changes against the input, as notes (the paper's claims are ratios).
  void add_ratio_notes(const Input& in, size_t first_row, double t1) {
    const auto& base = r_.rows[first_row];
    for (size_t i = first_row + 1; i < r_.rows.size(); ++i) {
      const auto& row = r_.rows[i];
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "%s %s: outcentred x%.3f (paper x%.3f), far x%.3f, star3 L1 %+.1f%%, L2 %+.1f%% (paper -16%%), "
                    "above t1 = %.3g%% of the diagonal: %d -> %d (paper 192 -> 1)",
                    in.name.c_str(), row["method"].get<std::string>().c_str(),
                    double(row["outcentered"].get<int>()) / std::max(1, base["outcentered"].get<int>()), 5489.0 / 17041,
                    double(row["far_circumcenters"].get<int>()) / std::max(1, base["far_circumcenters"].get<int>()),
                    100 * (row["star3_l1"].get<double>() / base["star3_l1"].get<double>() - 1),
                    100 * (row["star3_l2"].get<double>() / base["star3_l2"].get<double>() - 1), 100 * t1,
                    base["above_t1"].get<int>(), row["above_t1"].get<int>());
      r_.notes.push_back(buf);
    }
  }

  void add_setting_notes() {
    r_.notes.push_back(
        "paper: 17041 -> 5489 is the number of OUTCENTRED tets (dual vertex outside the tet) of the Bimba mesh; the "
        "0.5%-of-the-bbox far tets of Fig. 11 are shown, not counted; raising the threshold until the HOT mesh has "
        "one far tet leaves 192 on the ODT mesh (our column above_t1, t1 from the 30-iterations mesh)");
    r_.notes.push_back(
        "methods: 30-iterations = optimize_weights_fixed (*3-HOT22, L-BFGS M = 7, 30 iterations); 30-local = 30 "
        "half-step sweeps w_i <- (w_i + w_i*)/2 (Section 4.3); 30-keep-regular = optimize_weights_keep_regular (every "
        "interior dual edge kept >= 0: the weighted mesh stays a regular triangulation; 30 iterations per penalty "
        "stage); exact = the global sparse *3 solve; positions and "
        "connectivity never change");
    r_.notes.push_back(
        "star3_l1 / star3_l2: the paper's E_1, E_2 (diamond-weighted) errors of *3 on f(x) = 0.8x - 0.5y + 0.3z + 0.1; "
        "far_circumcenters: |c - b| > 0.5% of the bbox diagonal; max_offset: the largest |c - b| / bbox diagonal");
  }
};

}  // namespace

Result tetweights(const Options& options) { return TetweightsExperiment(options).run(); }

}  // namespace hot::experiments
