#pragma once
// The state of the optimiser pipeline (optimizer.cpp), shared by its stages: the vertices (positions, weights,
// frozen flags), the connectivity of their restricted regular triangulation, and the energy evaluated on it.
// Private to hot::optimize.
#include <limits>
#include <utility>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"

namespace hot::pipeline {

// The variables: positions x (n x dim), weights w (n) and the frozen flags (corners, --fix-boundary: never
// moved). A snapshot is what a refinement round restores when it is undone.
struct VertexState {
  int dim = 0;
  std::vector<double> x, w;
  std::vector<char> frozen;

  int count() const { return int(w.size()); }
  struct Snapshot {
    std::vector<double> x, w;
    std::vector<char> frozen;
  };
  Snapshot snapshot() const { return {x, w, frozen}; }
  void restore(Snapshot s) { x = std::move(s.x), w = std::move(s.w), frozen = std::move(s.frozen); }
};

// The current mesh: connectivity and the per-vertex facts derived from it, with the counts of rebuilds (by CGAL
// or by flips; `flipped` of them by flips) and of connectivities certified still regular (kept).
struct Connectivity {
  RestrictedTriangulation rt;
  stages::VertexInfo info;
  int rebuilds = 0, kept = 0, flipped = 0;
  // The edges of rt's full triangulation (stages::regular_edges), for the own-cell bound: valid while
  // edges_of == rebuilds + kept (every update counts as one of the two).
  std::vector<std::pair<int, int>> edges;
  int edges_of = -1;
  bool keep_locally = true;  // false: every update certified or rebuilt (update_restricted_triangulation)

  void build(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w);
  // Connectivity update (kept when certified, else rebuilt); returns whether the restricted connectivity changed.
  bool update(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w);
  // The edge list of the current connectivity (built once per connectivity).
  const std::vector<std::pair<int, int>>& regular_edges();
};

// Energy density (and gradients in both blocks) of a connectivity at (x, w).
struct Evaluation {
  double energy = std::numeric_limits<double>::infinity();
  std::vector<double> gx, gw;
  bool has_gradient = false;
};
// sizing: the density weighting of OptimizeOptions::sizing (null or uniform: the plain energy).
Evaluation evaluate(const Connectivity& mesh, const std::vector<double>& x, const std::vector<double>& w,
                    const StarMix& mix, bool gradients, const SizingField* sizing);

// What a stage reads (the domain, the options, the stars) and changes (the vertices, the connectivity, the
// strata, the current evaluation and the count of evaluations).
struct PipelineState {
  const Domain& domain;
  const OptimizeOptions& options;
  StarMix mix;
  VertexState vertices;
  Connectivity mesh;
  stages::Strata strata;
  Evaluation current;
  int evaluations = 0;
  bool protect = false;  // protecting weights on the feature curves (OptimizeOptions::protect_features)

  int dim() const { return vertices.dim; }
  int count() const { return vertices.count(); }
  // One evaluation of the run's energy (counted).
  Evaluation evaluate(const Connectivity& at, const std::vector<double>& x, const std::vector<double>& w,
                      bool gradients) {
    ++evaluations;
    return pipeline::evaluate(at, x, w, mix, gradients, options.sizing);
  }
  // The current evaluation after the vertices or the connectivity changed (energy only).
  void reevaluate() { current = evaluate(mesh, vertices.x, vertices.w, false); }
  // The strata of the current vertices (after a rebuild).
  void classify() { strata = stages::Strata(domain, vertices.x, mesh.info, vertices.frozen); }
};

}  // namespace hot::pipeline
