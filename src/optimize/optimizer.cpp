// The optimiser pipeline (Fig. 3 and its CVT / ODT baselines): initialisation phase of fixed-point moves,
// then the HOT phase alternating an L-BFGS step in the positions and one in the weights, then the refinement.
// The stages are in stages.cpp and restricted_triangulation.cpp (include/hot/optimize/stages.hpp), the HOT
// steps in block_stepper.cpp, the refinement's changes in refinement_stage.cpp; this file drives them.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <array>
#include <numeric>
#include <cmath>
#include <limits>

#include "hot/core/error.hpp"
#include "block_stepper.hpp"
#include "hot/cgal/triangulation.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/predicates.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"
#include "pipeline_state.hpp"
#include "refinement_stage.hpp"
#include "stage_clock.hpp"

namespace hot {

const char* to_string(Method method) {
  switch (method) {
    case Method::cvt: return "cvt";
    case Method::odt: return "odt";
    case Method::hot: return "hot";
  }
  return "?";
}
const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::cvt: return "cvt";
    case Phase::odt: return "odt";
    case Phase::positions: return "positions";
    case Phase::weights: return "weights";
  }
  return "?";
}
const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::converged: return "converged";
    case StopReason::iteration_limit: return "iteration limit";
    case StopReason::stalled: return "stalled";
    case StopReason::interrupted: return "interrupted";
  }
  return "?";
}
std::string describe_stop(const OptimizeResult& result) {
  const bool detailed = result.stop == StopReason::converged || result.stop == StopReason::stalled;
  return detailed && !result.stop_detail.empty() ? std::string(to_string(result.stop)) + " (" + result.stop_detail + ")"
                                                 : std::string(to_string(result.stop));
}
Method parse_method(const std::string& name) {
  if (name == "cvt") return Method::cvt;
  if (name == "odt") return Method::odt;
  if (name == "hot") return Method::hot;
  throw OptionError("method: expected cvt, odt or hot, got '" + name + "'");
}

namespace pipeline {

void Connectivity::build(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w) {
  rt = restricted_regular_triangulation(domain, x, w);
  info = stages::vertex_info(rt);
  ++rebuilds;
}

bool Connectivity::update(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w) {
  if (x == rt.mesh.positions && w == rt.mesh.weights) return false;
  const ConnectivityUpdate u = update_restricted_triangulation(domain, rt, x, w, keep_locally);
  ++(u.rebuilt ? rebuilds : kept);
  flipped += u.flipped;
  info = stages::vertex_info(rt);
  return u.changed;
}

const std::vector<std::pair<int, int>>& Connectivity::regular_edges() {
  if (edges_of != rebuilds + kept) {
    edges = stages::regular_edges(rt);
    edges_of = rebuilds + kept;
  }
  return edges;
}

Evaluation evaluate(const Connectivity& at, const std::vector<double>& x, const std::vector<double>& w,
                    const StarMix& mix, bool gradients, const SizingField* sizing) {
  Mesh mesh;
  mesh.dim = mesh.ambient_dim = at.rt.mesh.dim;
  mesh.positions = x;
  mesh.weights = w;
  mesh.simplices = at.rt.mesh.simplices;
  EnergyOptions opt;
  opt.grad_positions = opt.grad_weights = gradients;
  opt.ghost_facets = at.info.ghost;
  if (sizing && !sizing->is_uniform()) opt.sizing = sizing;
  Evaluation out;
  try {
    EnergyResult r = hot_density(mesh, mix, opt);
    if (!std::isfinite(r.energy)) return out;
    out.energy = r.energy;
    out.gx = std::move(r.grad_positions);
    out.gw = std::move(r.grad_weights);
    out.has_gradient = gradients;
  } catch (const GeometryError&) {
  }
  return out;
}

}  // namespace pipeline

namespace {

using pipeline::PipelineState;
using pipeline::StepOutcome;

// The vertices that never move: the domain's corners, and with fix_boundary the boundary vertices.
std::vector<char> frozen_vertices(const Domain& domain, const std::vector<double>& x, const stages::VertexInfo& info,
                                  bool fix_boundary) {
  const int d = domain.dim(), n = int(x.size()) / d;
  std::vector<char> frozen(size_t(n), 0);
  if (fix_boundary) frozen = info.boundary_vertex;
  const std::vector<double> corners = domain.corners();
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  const double bound2 = coincidence_bound2(lo, hi, d);
  for (size_t k = 0; k + size_t(d) <= corners.size(); k += size_t(d))
    for (int i = 0; i < n; ++i)
      if (coincide(squared_distance(x.data() + size_t(i * d), corners.data() + k, d), bound2)) frozen[size_t(i)] = 1;
  return frozen;
}

// The stars of the run: OptimizeOptions::mix, or with every weight zero select_stars's default (*d).
StarMix run_stars(const OptimizeOptions& options, int dim) {
  for (double c : options.mix.star_weight)
    if (c != 0) return options.mix;
  StarMix mix = select_stars(-1, "", dim);
  mix.energy = options.mix.energy;
  return mix;
}

PipelineState initial_state(const Domain& domain, const OptimizeOptions& options, std::vector<double> x,
                            std::vector<double> w) {
  const int d = domain.dim();
  if (x.size() % size_t(d) != 0) throw Error("optimize_mesh: positions are not a multiple of the dimension");
  const int n = int(x.size() / size_t(d));
  if (n < d + 1) throw Error("optimize_mesh: need at least " + std::to_string(d + 1) + " vertices");
  if (w.empty()) w.assign(size_t(n), 0.0);
  if (int(w.size()) != n) throw Error("optimize_mesh: weights and positions disagree in count");
  PipelineState s{domain, options, run_stars(options, d), {d, std::move(x), std::move(w), {}}, {}, {}, {}, 0, false};
  s.mesh.build(domain, s.vertices.x, s.vertices.w);
  s.vertices.frozen = frozen_vertices(domain, s.vertices.x, s.mesh.info, options.fix_boundary);
  s.classify();
  s.reevaluate();
  return s;
}

// An iteration's record of the state after its step (the counters since the last record are the driver's).
IterationRecord iteration_record(const PipelineState& s, Phase phase, const StepOutcome& step) {
  IterationRecord r;
  r.phase = phase;
  r.energy = s.current.energy;
  r.gradient_norm = step.gradient_norm;
  r.step = step.step;
  r.accepted = step.accepted;
  r.simplices = s.mesh.rt.mesh.num_simplices();
  r.hidden = int(s.mesh.rt.hidden.size());
  r.degenerate = s.mesh.rt.degenerate;
  r.reprojected = step.reprojected;
  r.moved = step.moved;
  return r;
}

// The HOT phase's L-BFGS: a strong-Wolfe backtracking line search, at most 30 trials, memory m.
LBFGSpp::LBFGSParam<double> hot_phase_param(int memory) {
  LBFGSpp::LBFGSParam<double> param;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  param.max_linesearch = 30;
  param.ftol = 1e-4;
  param.wolfe = 0.9;
  param.m = memory;
  return param;
}

// A baseline's positions after its last two iterations (and the vertices' strata then), to see a 2-cycle: every
// vertex back, within kCycleTolerance of its spacing, on the same stratum where it was two iterations before,
// and some vertex elsewhere one iteration before (a fixed-point map then alternates between the two for good).
// Measured at 3,000 vertices: the filleted block's 16 and the two-volume part's 18 oscillating vertices
// repeat their places to 1e-14 from iteration 40 and 45 on, until the stall ends the ODT 27 and 74 iterations
// later.
class CycleWatch {
 public:
  static constexpr double kCycleTolerance = 1e-9;
  // Whether x (the positions after this iteration, s's strata and spacings) closes a 2-cycle; records x.
  bool closed(const PipelineState& s, const std::vector<double>& x) {
    const int n = s.count(), d = s.dim();
    std::vector<int> strata(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
      strata[size_t(i)] =
          s.strata.kind(i) == stages::Stratum::interior ? -1 : int(s.strata.kind(i)) + 4 * s.strata.index(i);
    bool back = x.size() == back2_.size() && strata == strata2_ && x != back1_;
    for (int i = 0; i < n && back; ++i) {
      const double h = s.mesh.info.spacing[size_t(i)], tol = std::isfinite(h) ? kCycleTolerance * h : 0.0;
      back = squared_distance(x.data() + size_t(i) * size_t(d), back2_.data() + size_t(i) * size_t(d), d) <= tol * tol;
    }
    back2_ = std::move(back1_), strata2_ = std::move(strata1_);
    back1_ = x, strata1_ = std::move(strata);
    return back;
  }
  // The positions one iteration before the last recorded.
  const std::vector<double>& previous() const { return back2_; }

 private:
  std::vector<double> back1_, back2_;
  std::vector<int> strata1_, strata2_;
};

// The driver (Fig. 3): the baseline or initialisation phase of fixed-point moves, then the HOT phase alternating a
// step in the positions and one in the weights, then the refinement rounds; it owns the iteration records, the
// stop requests and the convergence tests, the stages (stages.hpp, block_stepper.hpp, refinement_stage.hpp) do
// the rest.
class Pipeline {
 public:
  Pipeline(const Domain& domain, const OptimizeOptions& options, std::vector<double> x, std::vector<double> w)
      : s_(initial_state(domain, options, std::move(x), std::move(w))), options_(options) {
    result_.initial_energy = s_.current.energy;
    result_.initial_mesh = s_.mesh.rt.mesh;
    clock_.lap(result_.stages, "start");
  }

  OptimizeResult run() {
    switch (options_.method) {
      case Method::cvt:
      case Method::odt:
        baseline(options_.method, options_.iterations, true);
        clock_.lap(result_.stages, to_string(options_.method));
        break;
      case Method::hot:
        if (options_.init_iterations != 0) {
          const Method init = options_.init.value_or(default_init(s_.dim()));
          if (init == Method::hot) throw Error("the initialisation of hot is cvt or odt");
          baseline(init, options_.init_iterations, false);
          clock_.lap(result_.stages, to_string(init));
        }
        if (!interrupted_) hot_phase();
        clock_.lap(result_.stages, "hot");
        refinement();
        clock_.lap(result_.stages, "refinement");
        if (options_.sliver_degrees > 0 && s_.dim() == 3 && !interrupted_) {
          exude();
          clock_.lap(result_.stages, "exudation");
        }
        break;
    }
    if (interrupted_) result_.stop = StopReason::interrupted;
    // The mesh handed out is the exact restriction of the regular triangulation of the final vertices.
    if (!s_.mesh.rt.exact) {
      s_.mesh.build(s_.domain, s_.vertices.x, s_.vertices.w);
      s_.reevaluate();
    }
    back_to_last_exact_if_hidden();
    result_.final_energy = s_.current.energy;
    result_.rebuilds = s_.mesh.rebuilds;
    result_.rebuilds_by_flips = s_.mesh.flipped;
    result_.kept = s_.mesh.kept;
    result_.evaluations = s_.evaluations;
    result_.mesh = std::move(s_.mesh.rt.mesh);
    result_.neighbors = std::move(s_.mesh.rt.neighbors);
    return std::move(result_);
  }

 private:
  bool stop_requested() {
    if (options_.stop && options_.stop->load()) interrupted_ = true;
    return interrupted_;
  }
  // After every step: the progress callback, told the step's phase, its number within the phase, and the phase's
  // convergence measure against its threshold.
  void report(Phase phase, int phase_iteration, const char* measure_name, double measure, double threshold) {
    if (!options_.progress) return;
    Progress p;
    p.phase = phase;
    p.iteration = iteration_;
    p.phase_iteration = phase_iteration;
    p.energy = s_.current.energy;
    p.measure_name = measure_name;
    p.measure = measure;
    p.threshold = threshold;
    if (!options_.progress(p)) interrupted_ = true;
  }
  IterationRecord& record(Phase phase, const StepOutcome& step) {
    if (s_.mesh.rt.exact && (!last_exact_.valid || s_.mesh.rt.hidden.size() <= last_exact_.hidden))
      last_exact_ = {s_.vertices.snapshot(), result_.refined_vertices, s_.mesh.rt.hidden.size(), true};
    IterationRecord r = iteration_record(s_, phase, step);
    r.iteration = ++iteration_;
    r.rebuilds = s_.mesh.rebuilds - rebuilds_mark_;
    r.kept = s_.mesh.kept - kept_mark_;
    r.evaluations = s_.evaluations - evaluations_mark_;
    rebuilds_mark_ = s_.mesh.rebuilds;
    kept_mark_ = s_.mesh.kept;
    evaluations_mark_ = s_.evaluations;
    result_.history.push_back(r);
    return result_.history.back();
  }
  // The last state after a step whose mesh was an exact rebuild (CGAL's or the flips') with no more vertices in
  // no simplex than the one before. On a non-convex domain a step may keep a restriction that is locally regular
  // but not the regular one (docs/design.md), and a later exact rebuild can then leave a vertex in no simplex
  // that the kept one had, which no undo of the step after it mends (the hinge at 735 vertices: from ODT
  // iteration 36 on, and the mesh refused by its check at the end): the ODT and CVT phases go back to that state
  // and update without local keeps for the rest of the phase (undo_moves_that_hide), and the end of the run
  // goes back to it (back_to_last_exact_if_hidden).
  struct ExactState {
    pipeline::VertexState::Snapshot vertices;
    int refined = 0;
    size_t hidden = 0;
    bool valid = false;
  };
  ExactState last_exact_;
  void back_to_last_exact_if_hidden() {
    if (!last_exact_.valid || s_.mesh.rt.hidden.size() <= last_exact_.hidden) return;
    last_exact_.valid = false;
    ++result_.exact_fallbacks;
    restore_state(std::move(last_exact_.vertices), last_exact_.refined);
  }
  // The vertices of an earlier state (with the count of refined vertices then), and all that follows from them:
  // triangulation, strata, energy.
  void restore_state(pipeline::VertexState::Snapshot vertices, int refined) {
    s_.vertices.restore(std::move(vertices));
    result_.refined_vertices = refined;
    s_.mesh.build(s_.domain, s_.vertices.x, s_.vertices.w);
    s_.mesh.edges_of = -1;
    s_.classify();
    s_.reevaluate();
  }
  void stop(StopReason reason, const char* detail) {
    result_.stop = reason;
    result_.stop_detail = detail;
  }

  // ---- initialisation / baselines: Lloyd (CVT) and ODT fixed-point iterations, at zero weights ----
  void baseline(Method kind, int count, bool final_phase) {
    std::vector<double>& x = s_.vertices.x;
    std::fill(s_.vertices.w.begin(), s_.vertices.w.end(), 0.0);
    s_.mesh.update(s_.domain, x, s_.vertices.w);
    const Phase phase = kind == Method::cvt ? Phase::cvt : Phase::odt;
    const int cap = count >= 0 ? count : kSafetyCap;
    bool converged = false, stalled = false, cycled = false;
    double best_moves = std::numeric_limits<double>::infinity();
    int since_best = 0;
    CycleWatch cycle;
    for (int it = 1; it <= cap; ++it) {
      if (stop_requested()) return;
      const Mesh& mesh = s_.mesh.rt.mesh;
      const std::vector<double> targets = kind == Method::cvt ? stages::lloyd_targets(mesh, options_.sizing)
                                                              : stages::odt_targets(mesh, options_.sizing);
      const std::vector<double> x_before = x;
      const std::vector<int> hidden_before = s_.mesh.rt.hidden, simplices_before = mesh.simplices;
      const stages::FixedPointMoves moves =
          stages::apply_fixed_point_moves(s_.domain, s_.mesh.info, targets, x, s_.vertices.frozen,
                                          count >= 0 ? 0.0 : options_.freeze_ratio, &s_.strata);
      // Reprojection on the moved positions with the connectivity they moved in, then one update.
      StepOutcome step;
      step.accepted = true;
      step.reprojected = stages::reproject(s_.domain, s_.mesh.rt, s_.mesh.info, x, s_.vertices.frozen, &s_.strata);
      step.moved = moves.moved;
      s_.mesh.update(s_.domain, x, s_.vertices.w);
      undo_moves_that_hide(x_before, hidden_before, simplices_before);
      s_.reevaluate();
      record(phase, step).move_ratio = moves.largest_moves;
      report(phase, it, "largest moves", moves.largest_moves, options_.convergence_ratio);
      if (count < 0 && (moves.largest_moves < options_.convergence_ratio || moves.moved == 0)) {
        converged = true;
        break;
      }
      // Stalled: the convergence measure has not improved for kStallIterations iterations (vertices oscillate,
      // e.g. between the planar faces of a box, whose sharp features are not protected yet).
      if (moves.largest_moves < best_moves) {
        best_moves = moves.largest_moves;
        since_best = 0;
      } else if (count < 0 && ++since_best >= kStallIterations) {
        stalled = true;
        break;
      }
      // In a 2-cycle the iterations would only alternate between two meshes until the stall: they end now, on
      // the one the stall would have ended on.
      if (count < 0 && options_.end_at_cycles && cycle.closed(s_, x)) {
        if ((kStallIterations - since_best) % 2 == 1) {
          x = cycle.previous();
          s_.mesh.update(s_.domain, x, s_.vertices.w);
          s_.reevaluate();
        }
        stalled = cycled = true;
        break;
      }
    }
    s_.mesh.keep_locally = true;
    if (!final_phase) return;
    if (converged)
      stop(StopReason::converged, "largest moves below the convergence ratio");
    else if (cycled)
      stop(StopReason::stalled, "the vertices that still moved alternated between two places");
    else if (stalled)
      stop(StopReason::stalled, "the largest moves stopped decreasing");
    else
      stop(StopReason::iteration_limit, count >= 0 ? "iteration count" : "iteration cap");
  }

  // A fixed-point move that leaves a vertex in no simplex of the restriction (a vertex at the tip of a blade a few
  // degrees thin, whose neighbours moved off: every tetrahedron left at it crosses the outside) is undone: that
  // vertex and its neighbours before the move go back (up to three times, for the vertices hidden next), and
  // failing that the whole iteration. (The HOT phase refuses such steps, BlockStepper::accept; ODT on a
  // 4.6-degree blade lost the corner at its tip, and the mesh failed its check.)
  void undo_moves_that_hide(const std::vector<double>& x_before, const std::vector<int>& hidden_before,
                            const std::vector<int>& simplices_before) {
    std::vector<double>& x = s_.vertices.x;
    const int d = s_.dim(), s = d + 1;
    for (int round = 0; round < 4 && s_.mesh.rt.hidden.size() > hidden_before.size(); ++round) {
      if (round == 3) {
        x = x_before;
      } else {
        std::vector<char> back(x.size() / size_t(d), 0);
        for (int v : s_.mesh.rt.hidden)
          if (!std::binary_search(hidden_before.begin(), hidden_before.end(), v)) back[size_t(v)] = 1;
        for (size_t t = 0; t + size_t(s) <= simplices_before.size(); t += size_t(s)) {
          bool at = false;
          for (int a = 0; a < s; ++a) at = at || (back[size_t(simplices_before[t + size_t(a)])] & 1) != 0;
          if (at)
            for (int a = 0; a < s; ++a) back[size_t(simplices_before[t + size_t(a)])] |= 2;
        }
        for (size_t v = 0; v < back.size(); ++v)
          if (back[v]) std::copy_n(x_before.begin() + long(v) * d, d, x.begin() + long(v) * d);
      }
      s_.mesh.update(s_.domain, x, s_.vertices.w);
    }
    if (s_.mesh.rt.hidden.size() <= hidden_before.size() || !s_.mesh.rt.exact || !last_exact_.valid ||
        last_exact_.hidden > hidden_before.size())
      return;
    s_.vertices.restore(pipeline::VertexState::Snapshot(last_exact_.vertices));
    s_.mesh.keep_locally = false;
    s_.mesh.build(s_.domain, x, s_.vertices.w);
    ++result_.exact_fallbacks;
  }

  // ---- the HOT phase ----
  void hot_phase() {
    const bool do_x = options_.variables != Variables::weights, do_w = options_.variables != Variables::positions;
    positions_.reset(s_);
    weights_.reset(s_);
    param_ = hot_phase_param(options_.memory);
    protect_features(do_w);
    const int cap = options_.iterations >= 0 ? options_.iterations : kSafetyCap;
    stages::HotConvergence convergence(options_.relative_tolerance, options_.window);
    convergence.push(s_.current.energy);
    stop(StopReason::iteration_limit, "iteration cap");
    int stalls = 0, position_rejections = 0;
    // Positions settle when two position steps in a row are rejected: every descent step then flips the
    // connectivity to a higher energy (a kink of the energy of the regular triangulation), and retrying costs a
    // rebuild per back-off. The weights then go on alone (one evaluation per step) to convergence.
    bool positions_settled = false;
    for (int it = 1; it <= cap; ++it) {
      if (stop_requested()) return;
      double g2 = 0;
      bool moved_x = false, moved_w = false;
      if (do_x && !positions_settled) {
        const StepOutcome step = positions_.step(s_, param_);
        record(Phase::positions, step);
        report(Phase::positions, it, "relative decrease", convergence.measure(), options_.relative_tolerance);
        if (interrupted_) return;
        g2 += step.gradient_norm * step.gradient_norm;
        moved_x = step.accepted;
        position_rejections = moved_x ? 0 : position_rejections + 1;
        if (position_rejections >= 2 && do_w) positions_settled = true;
      }
      if (do_w && !stop_requested()) {
        const StepOutcome step = weights_.step(s_, param_);
        record(Phase::weights, step);
        g2 += step.gradient_norm * step.gradient_norm;
        moved_w = step.accepted;
      }
      convergence.push(s_.current.energy);
      if (do_w) report(Phase::weights, it, "relative decrease", convergence.measure(), options_.relative_tolerance);
      if (interrupted_) return;
      if (std::sqrt(g2) < options_.gradient_tolerance) return stop(StopReason::converged, "gradient");
      if (!moved_x && !moved_w) {
        if (++stalls >= 3) return stop(StopReason::converged, "no descent step");
        continue;
      }
      stalls = 0;
      if (convergence.converged()) return stop(StopReason::converged, "relative decrease");
    }
  }

  // Protecting weights on the feature curves from the start of the HOT phase (their chains stay edges of the
  // regular triangulation): the weights raised to them, and kept there by every step. Off by default: measured
  // (2,000 vertices): fandisk's missing chain edges 3 -> 1 but outcentred tetrahedra 1,558 -> 2,465, the box's 209
  // -> 349 (its chains are complete either way).
  void protect_features(bool weights_move) {
    s_.protect = options_.protect_features && weights_move && s_.strata.curves().size() > 0;
    if (!s_.protect) return;
    stages::keep_vertices_in_own_cells(s_.mesh.rt, s_.vertices.x, s_.vertices.w, stages::kOwnCellMargin,
                                       stages::protecting_weights(s_.domain, s_.strata, s_.vertices.x, s_.vertices.w));
    s_.mesh.update(s_.domain, s_.vertices.x, s_.vertices.w);
    s_.reevaluate();
  }

  // ---- sliver exudation by weights (exude_slivers), then the restriction of the result ----
  void exude() {
    const int n = s_.count();
    std::vector<char> movable(static_cast<size_t>(n)), free(static_cast<size_t>(n)),
        on_boundary(static_cast<size_t>(n)), on_feature(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const stages::Stratum kind = s_.strata.kind(i);
      movable[size_t(i)] = !s_.vertices.frozen[size_t(i)];
      on_boundary[size_t(i)] = s_.mesh.info.boundary_vertex[size_t(i)];
      on_feature[size_t(i)] = kind == stages::Stratum::curve || kind == stages::Stratum::corner;
      // interior vertices, and vertices on a boundary patch, curve or interface (put back onto it by `onto`)
      free[size_t(i)] = movable[size_t(i)] && options_.variables != Variables::weights &&
                        (kind == stages::Stratum::patch || kind == stages::Stratum::curve ||
                         (kind == stages::Stratum::interior && !s_.mesh.info.boundary_vertex[size_t(i)]));
    }
    const Domain& domain = s_.domain;
    SimplexJudge judge(domain, s_.vertices.x);
    const std::vector<double>& x = s_.vertices.x;
    const auto label = [&](const int* v) {
      if (!judge.kept(v)) return 0;
      double c[3] = {0, 0, 0};
      for (int a = 0; a < 4; ++a)
        for (int k = 0; k < 3; ++k) c[k] += x[3 * size_t(v[a]) + size_t(k)] / 4;
      return std::max(1, domain.region_of(c));
    };
    const RefineQuality before = refine_quality();
    const std::vector<double> x0 = s_.vertices.x, w0 = s_.vertices.w;
    const auto onto = [this](int i, const double* p, double* q) {
      if (s_.strata.kind(i) == stages::Stratum::patch || s_.strata.kind(i) == stages::Stratum::curve)
        s_.strata.project(s_.domain, i, p, q, false);
      else
        std::copy_n(p, 3, q);
    };
    // no edge longer than the longest before or the refinement's ratio (in target sizes: a flip or a move made
    // edges of 2.01 target sizes on the ribbed bracket and the bent pipe at 20,000 vertices)
    const double bound = std::max(before.longest, options_.refine_ratio) * options_.target_size;
    const SizingField* sizing = options_.sizing;
    const auto too_long = [bound, sizing](const double* a, const double* b) {
      const double m[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
      const double length = std::sqrt(squared_distance(a, b, 3));
      return (sizing ? length / sizing->size(m) : length) > bound;
    };
    result_.exude = exude_slivers(
        s_.vertices.x, s_.vertices.w,
        {movable, free, on_boundary, on_feature, onto, label,
         options_.target_size > 0 ? std::function<bool(const double*, const double*)>(too_long) : nullptr},
        options_.sliver_degrees, options_.sliver_degrees / 2);
    if (result_.exude.pumped == 0 && result_.exude.moved == 0) return;
    s_.mesh.build(s_.domain, s_.vertices.x, s_.vertices.w);
    s_.reevaluate();
    // (a safeguard: the boundary's facets may flip among boundary vertices; a chain edge lost with them, or a
    // vertex hidden, undoes the exudation)
    const RefineQuality after = refine_quality();
    if (after.missing > before.missing || after.hidden > before.hidden) {
      s_.vertices.x = x0, s_.vertices.w = w0;
      s_.mesh.build(s_.domain, s_.vertices.x, s_.vertices.w);
      s_.reevaluate();
      result_.exude.undone = true;
    }
  }

  // ---- refinement: vertices inserted at the middle of missing chain edges and of too long edges ----
  // (a run with an iteration cap asked for that many iterations, not for more vertices and more runs)
  // A round is kept only if it does not make the mesh worse than before it: no more hidden vertices or missing
  // chain edges, and no edge longer than both the longest before and the refinement's ratio (a safeguard: before
  // refine() took a round's changes one at a time when together they made the energy jump, anchor.off at 2,000
  // vertices, seed 3, went from 3.05 to 8.8 target sizes and 370 to 1,471 outcentred). A worse round is undone,
  // and the refinement stops. The longest edge is compared give or take kRefineLongestSlack (thin_plate at 20,000
  // vertices: the round that mended its last 2 missing chain edges took the longest edge from 1.915 to 1.9151
  // target sizes and was undone). (Going on from a worse round instead, to the best state of the rounds, was
  // measured on thin_plate at 3,000 vertices: each round lost as many chain edges as it mended, 0 -> 3 -> 2 -> 3,
  // three times the refinement's time for the same mesh.)
  static constexpr double kRefineLongestSlack = 1e-3;
  void refinement() {
    for (int round = 0; options_.refine && options_.iterations < 0 && round < options_.refine_rounds && !interrupted_;
         ++round) {
      if (!refine()) break;
      hot_phase();
      const RefineQuality after = refine_quality();
      const RefineQuality& before = round_start_.quality;
      if (!interrupted_ &&
          (after.hidden > before.hidden || after.missing > before.missing ||
           after.longest > std::max(before.longest * (1 + kRefineLongestSlack), options_.refine_ratio))) {
        undo_round();
        break;
      }
      ++result_.refine_rounds;
    }
  }
  struct RefineQuality {
    int hidden = 0, missing = 0;  // missing: chain edges, and faces between two volumes off their interface
    double longest = 0;           // the longest edge over its target size
  };
  // missing: the mesh's missing chain edges and faces off an interface when known (refinement_points measured
  // them), else measured
  RefineQuality refine_quality(int missing = -1) const {
    RefineQuality q;
    const Mesh& mesh = s_.mesh.rt.mesh;
    q.hidden = int(s_.mesh.rt.hidden.size());
    if (missing < 0) {
      const FeatureFidelity f = measure_features(s_.domain, mesh);
      missing = f.missing_edges + int(f.off_interface.size());
    }
    q.missing = missing;
    q.longest = longest_edge_over_target(mesh, options_.sizing, options_.target_size);
    return q;
  }
  // The state a refinement round starts from (refine() records it when it has changes to make), to undo it.
  struct RoundStart {
    pipeline::VertexState::Snapshot vertices;
    int refined = 0;
    RefineQuality quality;
  };
  RoundStart round_start_;
  void undo_round() {
    ++result_.refine_rejected;
    restore_state(std::move(round_start_.vertices), round_start_.refined);
  }
  // The state after a round's changes: triangulation, own cells, strata, energy (new vertices from n0 on).
  void rebuild_after(int n0) {
    s_.mesh.build(s_.domain, s_.vertices.x, s_.vertices.w);
    s_.mesh.edges_of = -1;
    if (options_.fix_boundary)  // the new boundary vertices stay where they were put, as the others
      for (int i = n0; i < s_.count(); ++i) s_.vertices.frozen[size_t(i)] = s_.mesh.info.boundary_vertex[size_t(i)];
    // every vertex inside its own cell (a new vertex may lift a neighbour's cell over it)
    if (stages::keep_vertices_in_own_cells(s_.mesh.rt, s_.vertices.x, s_.vertices.w, stages::kOwnCellMargin) > 0)
      s_.mesh.update(s_.domain, s_.vertices.x, s_.vertices.w);
    s_.classify();
    s_.reevaluate();
  }
  // A round's changes that raise the energy more than this factor are taken one at a time instead, each kept
  // only if the energy stays under it: one inserted point can make a simplex whose weighted circumcentre is far
  // away (anchor.off, 2,000 vertices, seed 3: 2.6e-4 -> 1.76 at once), from which the HOT phase does not
  // recover.
  static constexpr double kRefineEnergyJump = 2.0;
  bool refine() {
    const stages::RefinementPoints r = stages::refinement_points(s_.domain, s_.mesh.rt.mesh, options_.sizing,
                                                                 options_.target_size, options_.refine_ratio);
    const std::vector<pipeline::RefineAction> actions = pipeline::refine_actions(r, s_.vertices);
    if (actions.empty()) return false;
    round_start_ = {s_.vertices.snapshot(), result_.refined_vertices,
                    refine_quality(r.missing_chain_edges + r.off_interface_faces)};
    const int n0 = s_.count();
    const double e0 = s_.current.energy;
    bool changed = false;
    for (const pipeline::RefineAction& act : actions) changed = pipeline::apply(act, s_.vertices) || changed;
    if (!changed) return false;
    rebuild_after(n0);
    const int hidden0 = round_start_.quality.hidden;
    if (!acceptable_change(e0, hidden0) && !refine_one_at_a_time(actions, n0, e0, hidden0)) return false;
    result_.refined_vertices += s_.count() - n0;
    return true;
  }
  // An insertion's point moved to t of the way along its edge, onto what the midpoint was on: the curve of both
  // ends, else the boundary when the midpoint was put on it (anchor.off at 2,918 vertices: the midpoint of its
  // longest edge, 2.36 target sizes, made the energy jump x6,750 at any weight; a third of the way did not).
  pipeline::RefineAction along_edge(const pipeline::RefineAction& act, double t) {
    const int d = s_.dim();
    const double *pa = s_.vertices.x.data() + size_t(act.a) * size_t(d),
                 *pb = s_.vertices.x.data() + size_t(act.b) * size_t(d);
    pipeline::RefineAction out = act;
    double straight[3], q[3];
    bool projected = false;
    for (int c = 0; c < d; ++c) {
      straight[c] = 0.5 * (pa[c] + pb[c]);
      projected = projected || straight[c] != act.p[size_t(c)];
      out.p[size_t(c)] = pa[c] + t * (pb[c] - pa[c]);
    }
    const stages::Stratum ka = s_.strata.kind(act.a), kb = s_.strata.kind(act.b);
    if (ka == stages::Stratum::curve && kb == stages::Stratum::curve &&
        s_.strata.index(act.a) == s_.strata.index(act.b))
      s_.strata.curves().project(s_.strata.index(act.a), out.p.data(), q);
    else if (projected)
      s_.domain.project_to_boundary(out.p.data(), q);
    else
      return out;
    std::copy_n(q, d, out.p.data());
    return out;
  }
  // A round's state after its changes is taken as it is when the energy stays under the jump bound and no vertex
  // more is hidden (the HOT phase does not bring a hidden vertex back: the hinge at 4,293 vertices, 3 vertices
  // hidden by the round's 140 insertions, ran 500 HOT iterations, 2/3 of its time, before the round was undone).
  bool acceptable_change(double e0, int hidden0) const {
    return s_.current.energy <= kRefineEnergyJump * e0 && int(s_.mesh.rt.hidden.size()) <= hidden0;
  }
  // The round's actions from its start, each kept only while the change is acceptable (an insertion tried a third
  // of the way along its edge too); false when none was.
  bool refine_one_at_a_time(const std::vector<pipeline::RefineAction>& actions, int n0, double e0, int hidden0) {
    s_.vertices.restore(pipeline::VertexState::Snapshot(round_start_.vertices));
    bool changed = false;
    for (const pipeline::RefineAction& given : actions)
      for (const double t : {0.5, 1.0 / 3, 2.0 / 3}) {  // an insertion that jumps: a third of the way instead
        if (t != 0.5 && given.kind != pipeline::RefineAction::insert) break;
        const pipeline::RefineAction act = t == 0.5 ? given : along_edge(given, t);
        pipeline::VertexState::Snapshot before = s_.vertices.snapshot();
        if (!pipeline::apply(act, s_.vertices)) break;
        rebuild_after(n0);
        if (acceptable_change(e0, hidden0)) {
          changed = true;
          break;
        }
        s_.vertices.restore(std::move(before));
      }
    rebuild_after(n0);
    return changed;
  }

  detail::StageClock clock_;  // first: it times the start
  PipelineState s_;
  const OptimizeOptions& options_;
  OptimizeResult result_;
  pipeline::PositionStepper positions_;
  pipeline::WeightStepper weights_;
  LBFGSpp::LBFGSParam<double> param_;
  bool interrupted_ = false;
  int iteration_ = 0;
  int rebuilds_mark_ = 0, kept_mark_ = 0, evaluations_mark_ = 0;
};

}  // namespace

OptimizeResult optimize_mesh(const Domain& domain, std::vector<double> positions, std::vector<double> weights,
                             const OptimizeOptions& options) {
  const int d = domain.dim();
  std::vector<int> order;
  if (options.spatial_sort && positions.size() % size_t(d) == 0 && !positions.empty() &&
      (weights.empty() || weights.size() * size_t(d) == positions.size())) {
    order = sort_spatially(d, positions, weights);
  } else {
    order.resize(positions.size() / size_t(d));
    std::iota(order.begin(), order.end(), 0);
  }
  Pipeline pipeline(domain, options, std::move(positions), std::move(weights));
  OptimizeResult result = pipeline.run();
  assign_region_refs(domain, result.mesh);
  order.resize(size_t(result.mesh.num_vertices()), -1);  // the refinement's vertices: -1
  result.original_index = std::move(order);
  return result;
}

double estimated_optimize_bytes(int dim, double vertices) { return (dim == 3 ? 5e3 : 2e3) * vertices + 32e6; }

void check_memory_for_vertices(int dim, double vertices, const std::string& option) {
  const double need = estimated_optimize_bytes(dim, vertices);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return;
  double have = double(pages) * double(page);
  // the address-space limit (ulimit -v, a batch system's memory limit) when it is lower
  struct rlimit limit {};
  const bool limited =
      ::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && double(limit.rlim_cur) < have;
  if (limited) have = double(limit.rlim_cur);
  if (need <= have) return;
  char msg[256];
  std::snprintf(msg, sizeof msg, "%s %.0f would need about %.1f GB of memory (~%.0f KB per vertex in %dD); %s %.1f GB",
                option.c_str(), vertices, need / 1e9, (dim == 3 ? 5.0 : 2.0), dim,
                limited ? "the process may use (ulimit -v)" : "this machine has", have / 1e9);
  throw Error(msg);
}

}  // namespace hot
