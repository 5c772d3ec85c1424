// improve_weights: the choice of weight solver (include/hot/optimize/weights.hpp).
#include <algorithm>

#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/io/io.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/weights.hpp"

namespace hot {

const char* to_string(WeightMethod method) {
  switch (method) {
    case WeightMethod::automatic: return "auto";
    case WeightMethod::exact: return "exact";
    case WeightMethod::local: return "local";
    case WeightMethod::lbfgs: return "lbfgs";
  }
  return "?";
}

WeightMethod parse_weight_method(const std::string& name) {
  if (name.empty() || name == "auto") return WeightMethod::automatic;
  if (name == "exact") return WeightMethod::exact;
  if (name == "local") return WeightMethod::local;
  if (name == "lbfgs") return WeightMethod::lbfgs;
  throw Error("unknown weight method '" + name + "' (expected auto, exact, local or lbfgs)");
}

namespace {

WeightResult improve_weights_of_used_vertices(const Mesh& mesh, const WeightOptions& options) {
  const int d = mesh.dim;
  StarMix mix = options.mix;
  const bool empty = std::all_of(mix.star_weight.begin(), mix.star_weight.end(), [](double c) { return c == 0; });
  if (empty) {
    const HotEnergy energy = mix.energy;
    mix = StarMix::single(d);
    mix.energy = energy;
  }
  for (int k = d + 1; k < int(mix.star_weight.size()); ++k)
    if (mix.star_weight[size_t(k)] != 0)
      throw Error("star " + std::to_string(k) + ": no such star in dimension " + std::to_string(d));
  bool only_stard = true;
  for (int k = 0; k < d; ++k) only_stard = only_stard && mix.star_weight[size_t(k)] == 0;
  const bool hot22 = mix.energy == HotEnergy::hot22;
  const WeightMethod method = options.method == WeightMethod::automatic
                                  ? (only_stard && hot22 ? WeightMethod::exact : WeightMethod::lbfgs)
                                  : options.method;
  const std::string name = to_string(method);
  if ((method == WeightMethod::exact || method == WeightMethod::local) && !hot22)
    throw Error("method " + name + " solves the quadratic *" + std::to_string(d) +
                "-HOT22 energy; use --method lbfgs with --energy hot11");
  if ((method == WeightMethod::exact || method == WeightMethod::local) && !only_stard)
    throw Error("method " + name + " is for *" + std::to_string(d) +
                " only (the star whose energy is quadratic in the weights); use --method lbfgs");

  WeightResult out;
  out.keep_regular_forced = !only_stard && !options.keep_regular;
  out.method = name;
  auto take = [&out](const auto& r, int iterations) {
    out.weights = r.weights;
    out.energy_before = r.energy_before;
    out.energy_after = r.energy_after;
    out.iterations = iterations;
  };
  if (options.keep_regular || out.keep_regular_forced) {
    const FixedWeightsResult r = optimize_weights_keep_regular(mesh, mix, options.iterations, options.progress);
    take(r, r.iterations);
    out.stopped = r.stopped;
    out.method += "+keep-regular";
  } else if (method == WeightMethod::exact) {
    take(stard_weights_global(mesh, options.solver), 1);
  } else if (method == WeightMethod::local) {
    const StarDResult r = stard_weights_local(mesh, options.iterations, 1e-12, options.progress);
    take(r, r.iterations);
    out.stopped = r.stopped;
  } else {
    const FixedWeightsResult r = optimize_weights_fixed(mesh, mix, options.iterations, 1e-10, options.progress);
    take(r, r.iterations);
    out.stopped = r.stopped;
  }
  return out;
}

}  // namespace

WeightResult improve_weights(const Mesh& mesh, const WeightOptions& options) {
  if (count_unreferenced_vertices(mesh) == 0) return improve_weights_of_used_vertices(mesh, options);
  // Isolated vertices take no part in the dual: the solvers run on the used vertices, renumbered, and the
  // isolated ones keep their weight.
  const int n = mesh.num_vertices(), a = mesh.ambient_dim;
  std::vector<int> compact(size_t(n), -1), used;
  for (int v : mesh.simplices)
    if (compact[size_t(v)] < 0) compact[size_t(v)] = 0;
  Mesh sub;
  sub.dim = mesh.dim;
  sub.ambient_dim = a;
  for (int v = 0; v < n; ++v)
    if (compact[size_t(v)] == 0) {
      compact[size_t(v)] = int(used.size());
      used.push_back(v);
      sub.positions.insert(sub.positions.end(), mesh.point(v), mesh.point(v) + a);
      sub.weights.push_back(mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v)]);
    }
  sub.simplices.reserve(mesh.simplices.size());
  for (int v : mesh.simplices) sub.simplices.push_back(compact[size_t(v)]);
  WeightResult r = improve_weights_of_used_vertices(sub, options);
  std::vector<double> weights = mesh.weights.empty() ? std::vector<double>(size_t(n), 0.0) : mesh.weights;
  for (size_t i = 0; i < used.size(); ++i) weights[size_t(used[i])] = r.weights[i];
  r.weights = std::move(weights);
  return r;
}

void check_mesh_for_weights(Mesh& mesh, const std::string& file) {
  validate_mesh(mesh, file);
  if (mesh.num_simplices() == 0) throw InputError(file, 0, "the mesh has no simplices");
  const MeshDefects defects = mesh_defects(mesh);
  if (defects.any()) throw InputError(file, 0, "not an embedding, no dual to optimise: " + defects.describe(mesh.dim));
  const Complex cx = build_complex(mesh);
  if (cx.nonmanifold_facets)
    throw InputError(file, 0,
                     "non-manifold mesh: " + std::to_string(cx.nonmanifold_facets) +
                         (mesh.dim == 3 ? " triangles are" : " edges are") + " shared by more than two simplices");
  // a consistently reversed mesh (every simplex negative) is only oriented the other way
  orient_positively(mesh);
}

}  // namespace hot
