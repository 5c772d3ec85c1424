// The optimiser pipeline (Fig. 3 and its CVT / ODT baselines): initialisation phase of fixed-point moves,
// then the HOT phase alternating an L-BFGS step in the positions and one in the weights. The stages are in
// stages.cpp and restricted_triangulation.cpp (include/hot/optimize_stages.hpp); this file drives them.
// LBFGSpp's headers are not self-contained: Param.h first.
#include <unistd.h>

#include <cstdio>
#include <LBFGSpp/Param.h>
// (keep order)
#include <LBFGSpp/BFGSMat.h>
#include <LBFGSpp/LineSearchNocedalWright.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <numeric>
#include <cmath>
#include <limits>

#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/cgal/triangulation.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/optimize/stages.hpp"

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
  throw Error("unknown method '" + name + "' (expected cvt, odt or hot)");
}

namespace {

using Vector = Eigen::VectorXd;
using stages::VertexInfo;

// The current mesh: connectivity and the per-vertex facts derived from it.
struct State {
  RestrictedTriangulation rt;
  VertexInfo info;
  int rebuilds = 0, kept = 0;
  // The edges of rt's full triangulation (stages::regular_edges), for the own-cell bound: valid while
  // edges_of == rebuilds + kept (every update counts as one of the two).
  std::vector<std::pair<int, int>> edges;
  int edges_of = -1;

  void build(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w) {
    rt = restricted_regular_triangulation(domain, x, w);
    info = stages::vertex_info(rt);
    ++rebuilds;
  }
  // Connectivity update (kept when certified, else rebuilt); returns whether the restricted connectivity
  // changed.
  bool update(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w) {
    if (x == rt.mesh.positions && w == rt.mesh.weights) return false;
    const ConnectivityUpdate u = update_restricted_triangulation(domain, rt, x, w);
    ++(u.rebuilt ? rebuilds : kept);
    info = stages::vertex_info(rt);
    return u.changed;
  }
};

// Energy density (and gradients in both blocks) of the state's connectivity at (x, w).
struct Evaluation {
  double energy = std::numeric_limits<double>::infinity();
  std::vector<double> gx, gw;
  bool has_gradient = false;
};

// sizing: the density weighting of OptimizeOptions::sizing (null or uniform: the plain energy).
Evaluation evaluate(const State& st, const std::vector<double>& x, const std::vector<double>& w, const StarMix& mix,
                    bool gradients, const SizingField* sizing) {
  Mesh mesh;
  mesh.dim = mesh.ambient_dim = st.rt.mesh.dim;
  mesh.positions = x;
  mesh.weights = w;
  mesh.simplices = st.rt.mesh.simplices;
  EnergyOptions opt;
  opt.grad_positions = opt.grad_weights = gradients;
  opt.ghost_facets = st.info.ghost;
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

// L-BFGS (or gradient-descent) memory of one block of variables.
struct Block {
  LBFGSpp::BFGSMat<double> bfgs;
  int corrections = 0;
  double last_step = 0;  // for gradient descent: the previous accepted step length
  // After a rejected step, the next one starts where the back-off stopped (so that repeated rejections keep
  // halving instead of retrying the same steps); an accepted step lifts the limit.
  double limit = std::numeric_limits<double>::infinity();
  void reset(int n, int m) {
    bfgs.reset(n, m);
    corrections = 0;
  }
};

class Pipeline {
 public:
  Pipeline(const Domain& domain, const OptimizeOptions& options, std::vector<double> x, std::vector<double> w)
      : domain_(domain), options_(options), d_(domain.dim()), x_(std::move(x)), w_(std::move(w)) {
    if (x_.size() % size_t(d_) != 0) throw Error("optimize_mesh: positions are not a multiple of the dimension");
    n_ = int(x_.size() / size_t(d_));
    if (n_ < d_ + 1) throw Error("optimize_mesh: need at least " + std::to_string(d_ + 1) + " vertices");
    if (w_.empty()) w_.assign(size_t(n_), 0.0);
    if (int(w_.size()) != n_) throw Error("optimize_mesh: weights and positions disagree in count");
    mix_ = options.mix;
    bool any = false;
    for (int k = 0; k <= d_; ++k) any = any || mix_.star_weight[size_t(k)] != 0;
    if (!any) mix_ = StarMix::single(d_, options.mix.energy);
    st_.build(domain_, x_, w_);
    frozen_.assign(size_t(n_), 0);
    if (options.fix_boundary) frozen_ = st_.info.boundary_vertex;
    const std::vector<double> corners = domain.corners();
    double lo[3], hi[3];
    domain.bounding_box(lo, hi);
    double diag2 = 0;
    for (int c = 0; c < d_; ++c) diag2 += (hi[c] - lo[c]) * (hi[c] - lo[c]);
    for (size_t k = 0; k + size_t(d_) <= corners.size(); k += size_t(d_))
      for (int i = 0; i < n_; ++i) {
        double s = 0;
        for (int c = 0; c < d_; ++c) s += (x_[size_t(i * d_ + c)] - corners[k + size_t(c)]) * (x_[size_t(i * d_ + c)] - corners[k + size_t(c)]);
        if (s <= 1e-24 * diag2) frozen_[size_t(i)] = 1;
      }
    strata_ = stages::Strata(domain_, x_, st_.info, frozen_);
    current_ = evaluate(st_, x_, w_, mix_, false);
    ++evaluations_;
    result_.initial_energy = current_.energy;
    result_.initial_mesh = st_.rt.mesh;
  }

  OptimizeResult run() {
    switch (options_.method) {
      case Method::cvt:
      case Method::odt: baseline(options_.method, options_.iterations, true); break;
      case Method::hot:
        if (options_.init_iterations != 0) {
          const Method init = options_.init.value_or(default_init(d_));
          if (init == Method::hot) throw Error("the initialisation of hot is cvt or odt");
          baseline(init, options_.init_iterations, false);
        }
        if (!interrupted_) hot_phase();
        // (a run with an iteration cap asked for that many iterations, not for more vertices and more runs)
        // A round is kept only if it does not make the mesh worse than before it: no more hidden vertices or
        // missing chain edges, and no edge longer than both the longest before and the refinement's ratio (a
        // safeguard: before refine() took a round's changes one at a time when together they made the energy
        // jump, anchor.off at 2,000 vertices, seed 3, went from 3.05 to 8.8 target sizes and 370 to 1,471
        // outcentred). A worse round is undone, and the refinement stops.
        for (int round = 0; options_.refine && options_.iterations < 0 && round < options_.refine_rounds && !interrupted_;
             ++round) {
          if (!refine()) break;
          hot_phase();
          const RefineQuality after = refine_quality();
          const RefineQuality& before = round_start_.quality;
          if (!interrupted_ && (after.hidden > before.hidden || after.missing > before.missing ||
                                after.longest > std::max(before.longest, options_.refine_ratio))) {
            x_ = std::move(round_start_.x), w_ = std::move(round_start_.w), frozen_ = std::move(round_start_.frozen);
            n_ = round_start_.n;
            result_.refined_vertices = round_start_.refined;
            ++result_.refine_rejected;
            st_.build(domain_, x_, w_);
            st_.edges_of = -1;
            strata_ = stages::Strata(domain_, x_, st_.info, frozen_);
            current_ = evaluate(st_, x_, w_, mix_, false);
            ++evaluations_;
            break;
          }
          ++result_.refine_rounds;
        }
        break;
    }
    if (interrupted_) result_.stop = StopReason::interrupted;
    result_.final_energy = current_.energy;
    result_.rebuilds = st_.rebuilds;
    result_.kept = st_.kept;
    result_.evaluations = evaluations_;
    result_.mesh = std::move(st_.rt.mesh);
    result_.neighbors = std::move(st_.rt.neighbors);
    return std::move(result_);
  }

 private:
  bool stop_requested() {
    if (options_.stop && options_.stop->load()) interrupted_ = true;
    return interrupted_;
  }
  void report(Phase phase, int it, int cap) {
    if (options_.progress && !options_.progress(phase, it, cap, current_.energy)) interrupted_ = true;
  }
  IterationRecord& record(Phase phase, int iteration, double gnorm, double step, bool accepted, int reprojected) {
    IterationRecord r;
    r.iteration = iteration;
    r.phase = phase;
    r.energy = current_.energy;
    r.gradient_norm = gnorm;
    r.step = step;
    r.accepted = accepted;
    r.simplices = st_.rt.mesh.num_simplices();
    r.hidden = int(st_.rt.hidden.size());
    r.degenerate = st_.rt.degenerate;
    r.reprojected = reprojected;
    r.rebuilds = st_.rebuilds - rebuilds_mark_;
    r.kept = st_.kept - kept_mark_;
    r.evaluations = evaluations_ - evaluations_mark_;
    rebuilds_mark_ = st_.rebuilds;
    kept_mark_ = st_.kept;
    evaluations_mark_ = evaluations_;
    result_.history.push_back(r);
    return result_.history.back();
  }

  // ---- initialisation / baselines: Lloyd (CVT) and ODT fixed-point iterations, at zero weights ----
  void baseline(Method kind, int count, bool final_phase) {
    std::fill(w_.begin(), w_.end(), 0.0);
    st_.update(domain_, x_, w_);
    const Phase phase = kind == Method::cvt ? Phase::cvt : Phase::odt;
    const int cap = count >= 0 ? count : kSafetyCap;
    bool converged = false, stalled = false;
    double best_moves = std::numeric_limits<double>::infinity();
    int since_best = 0;
    for (int it = 1; it <= cap; ++it) {
      if (stop_requested()) return;
      const std::vector<double> targets =
          kind == Method::cvt ? stages::lloyd_targets(st_.rt.mesh, options_.sizing) : stages::odt_targets(st_.rt.mesh, options_.sizing);
      const stages::FixedPointMoves moves =
          stages::apply_fixed_point_moves(domain_, st_.info, targets, x_, &frozen_, count >= 0 ? 0.0 : options_.freeze_ratio,
                                          &strata_);
      // Reprojection on the moved positions with the connectivity they moved in, then one update.
      const int reprojected = stages::reproject(domain_, st_.rt, st_.info, x_, &frozen_, &strata_);
      st_.update(domain_, x_, w_);
      current_ = evaluate(st_, x_, w_, mix_, false);
      ++evaluations_;
      IterationRecord& r = record(phase, ++iteration_, 0, 0, true, reprojected);
      r.moved = moves.moved;
      r.move_ratio = moves.largest_moves;
      report(phase, it, cap);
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
    }
    if (final_phase) {
      result_.stop = converged ? StopReason::converged : stalled ? StopReason::stalled : StopReason::iteration_limit;
      result_.stop_detail = converged ? "largest moves below the convergence ratio"
                            : stalled ? "the largest moves stopped decreasing"
                                      : (count >= 0 ? "iteration count" : "iteration cap");
    }
  }

  // ---- refinement: vertices inserted at the middle of missing chain edges and of too long edges ----
  struct RefineQuality {
    int hidden = 0, missing = 0;
    double longest = 0;  // the longest edge over its target size
  };
  // missing: the mesh's missing chain edges when known (refinement_points measured them), else measured
  RefineQuality refine_quality(int missing = -1) const {
    RefineQuality q;
    const Mesh& mesh = st_.rt.mesh;
    q.hidden = int(st_.rt.hidden.size());
    q.missing = missing >= 0 ? missing : measure_features(domain_, mesh).missing_edges;
    q.longest = longest_edge_over_target(mesh, options_.sizing, options_.target_size);
    return q;
  }
  // The state a refinement round starts from (refine() records it when it has changes to make), to undo it.
  struct RoundStart {
    std::vector<double> x, w;
    std::vector<char> frozen;
    int n = 0, refined = 0;
    RefineQuality quality;
  };
  RoundStart round_start_;
  // One change of a refinement round: lift vertex v's weight to w, move vertex v to p, or insert p (splitting
  // edge a-b).
  struct RefineAction {
    enum Kind { lift, snap, insert } kind;
    int v = -1, a = -1, b = -1;
    double w = 0;
    std::array<double, 3> p{};
  };
  // Applies an action to x_, w_, frozen_; false when it changes nothing. An inserted vertex's weight: the mean
  // of its edge's, clamped so that the new vertex and every other stay inside their own power cells by the
  // own-cell margin (w_i - w_new <= (1 - margin) |x_i - x_new|^2 and w_new - w_i <= the same): max_i (w_i - m
  // d_i^2) <= w_new <= min_i (w_i + m d_i^2). Where that interval is empty, the vertices that make it so from
  // below are lifted (below); a point that a frozen vertex blocks is not inserted (it would hide a vertex or be
  // hidden).
  bool apply(const RefineAction& act) {
    if (act.kind == RefineAction::lift) {
      if (frozen_[size_t(act.v)] || !(w_[size_t(act.v)] < act.w)) return false;
      w_[size_t(act.v)] = act.w;
      return true;
    }
    if (act.kind == RefineAction::snap) {
      if (frozen_[size_t(act.v)]) return false;
      std::copy_n(act.p.data(), d_, x_.data() + size_t(act.v) * size_t(d_));
      return true;
    }
    const int n = int(x_.size()) / d_;
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      double s2 = 0;
      for (int c = 0; c < d_; ++c) s2 += (x_[size_t(i * d_ + c)] - act.p[size_t(c)]) * (x_[size_t(i * d_ + c)] - act.p[size_t(c)]);
      const double m = (1 - stages::kOwnCellMargin) * s2;
      lo = std::max(lo, w_[size_t(i)] - m);
      hi = std::min(hi, w_[size_t(i)] + m);
    }
    if (!(lo <= hi)) {
      // The interval is empty when a light vertex near p and a heavy one farther away disagree (fandisk, seed 2: a
      // long edge of 2.24 target sizes, w -0.34 h^2 at 0.53 h against 1.23 h^2 at 1.12 h). The light ones are
      // lifted to lo's bound, as a vertex in the way of a long edge is; frozen ones cannot be.
      std::vector<std::pair<int, double>> lifts;
      for (int i = 0; i < n; ++i) {
        double s2 = 0;
        for (int c = 0; c < d_; ++c) s2 += (x_[size_t(i * d_ + c)] - act.p[size_t(c)]) * (x_[size_t(i * d_ + c)] - act.p[size_t(c)]);
        const double m = (1 - stages::kOwnCellMargin) * s2;
        if (w_[size_t(i)] + m < lo) {
          if (frozen_[size_t(i)]) return false;
          lifts.emplace_back(i, lo - m);
        }
      }
      for (const auto& [i, wi] : lifts) w_[size_t(i)] = wi;
      hi = lo;
    }
    x_.insert(x_.end(), act.p.begin(), act.p.begin() + d_);
    w_.push_back(std::clamp(0.5 * (w_[size_t(act.a)] + w_[size_t(act.b)]), lo, hi));
    frozen_.push_back(0);
    return true;
  }
  // The state after a round's changes: triangulation, own cells, strata, energy (new vertices from n0 on).
  void rebuild_after(int n0) {
    n_ = int(x_.size()) / d_;
    st_.build(domain_, x_, w_);
    st_.edges_of = -1;
    if (options_.fix_boundary)  // the new boundary vertices stay where they were put, as the others
      for (int i = n0; i < n_; ++i) frozen_[size_t(i)] = st_.info.boundary_vertex[size_t(i)];
    // every vertex inside its own cell (a new vertex may lift a neighbour's cell over it)
    if (stages::keep_vertices_in_own_cells(st_.rt, x_, w_, stages::kOwnCellMargin) > 0) st_.update(domain_, x_, w_);
    strata_ = stages::Strata(domain_, x_, st_.info, frozen_);
    current_ = evaluate(st_, x_, w_, mix_, false);
    ++evaluations_;
  }
  // A round's changes that raise the energy more than this factor are taken one at a time instead, each kept
  // only if the energy stays under it: one inserted point can make a simplex whose weighted circumcentre is far
  // away (anchor.off, 2,000 vertices, seed 3: 2.6e-4 -> 1.76 at once), from which the HOT phase does not
  // recover.
  static constexpr double kRefineEnergyJump = 2.0;
  bool refine() {
    const stages::RefinementPoints r =
        stages::refinement_points(domain_, st_.rt.mesh, options_.sizing, options_.target_size, options_.refine_ratio);
    // A vertex that already sits where a point would go, but lets the edge pass by: a long edge's, lifted to
    // the weight the new vertex would get (its power cell then cuts the edge); a missing chain edge's (within a
    // quarter of the local size of the curve), moved onto the curve there, where it closes the chain.
    std::vector<RefineAction> actions;
    for (const auto& [v, a, b] : r.lifts) actions.push_back({RefineAction::lift, v, a, b, 0.5 * (w_[size_t(a)] + w_[size_t(b)]), {}});
    for (size_t j = 0; j < r.snaps.size(); ++j) {
      RefineAction act{RefineAction::snap, r.snaps[j], -1, -1, 0, {}};
      std::copy_n(r.snap_points.data() + j * size_t(d_), d_, act.p.data());
      actions.push_back(act);
    }
    for (size_t j = 0; j < r.ends.size(); ++j) {
      RefineAction act{RefineAction::insert, -1, r.ends[j].first, r.ends[j].second, 0, {}};
      std::copy_n(r.points.data() + j * size_t(d_), d_, act.p.data());
      actions.push_back(act);
    }
    if (actions.empty()) return false;
    round_start_ = {x_, w_, frozen_, n_, result_.refined_vertices, refine_quality(r.missing_chain_edges)};
    const int n0 = n_;
    const double e0 = current_.energy;
    bool changed = false;
    for (const RefineAction& act : actions) changed = apply(act) || changed;
    if (!changed) return false;
    rebuild_after(n0);
    if (!(current_.energy <= kRefineEnergyJump * e0)) {
      x_ = round_start_.x, w_ = round_start_.w, frozen_ = round_start_.frozen;
      changed = false;
      for (const RefineAction& act : actions) {
        const std::vector<double> xs = x_, ws = w_;
        const std::vector<char> fs = frozen_;
        if (!apply(act)) continue;
        rebuild_after(n0);
        if (current_.energy <= kRefineEnergyJump * e0) {
          changed = true;
          continue;
        }
        x_ = xs, w_ = ws, frozen_ = fs;
      }
      rebuild_after(n0);
      if (!changed) return false;
    }
    result_.refined_vertices += n_ - n0;
    return true;
  }

  // ---- the HOT phase ----
  void hot_phase() {
    const bool do_x = options_.variables != Variables::weights, do_w = options_.variables != Variables::positions;
    bx_.reset(n_ * d_, options_.memory);
    bw_.reset(n_, options_.memory);
    param_.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
    param_.max_linesearch = 30;
    param_.ftol = 1e-4;
    param_.wolfe = 0.9;
    param_.m = options_.memory;
    // Protecting weights on the feature curves from the start of the HOT phase (their chains stay edges of the
    // regular triangulation): the weights raised to them, and kept there by every step. Off by default:
    // measured (2,000 vertices): fandisk's missing chain edges 3 -> 1 but outcentred tetrahedra 1,558 -> 2,465,
    // the box's 209 -> 349 (its chains are complete either way).
    protect_ = options_.protect_features && do_w && strata_.curves().size() > 0;
    if (protect_) {
      stages::keep_vertices_in_own_cells(st_.rt, x_, w_, stages::kOwnCellMargin, stages::protecting_weights(domain_, strata_, x_, w_));
      st_.update(domain_, x_, w_);
      current_ = evaluate(st_, x_, w_, mix_, false);
      ++evaluations_;
    }
    const int cap = options_.iterations >= 0 ? options_.iterations : kSafetyCap;
    stages::HotConvergence convergence(options_.relative_tolerance, options_.window);
    convergence.push(current_.energy);
    result_.stop = StopReason::iteration_limit;
    result_.stop_detail = "iteration cap";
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
        const double g = block_step(true, bx_, moved_x);
        g2 += g * g;
        position_rejections = moved_x ? 0 : position_rejections + 1;
        if (position_rejections >= 2 && do_w) positions_settled = true;
      }
      if (do_w && !stop_requested()) {
        const double g = block_step(false, bw_, moved_w);
        g2 += g * g;
      }
      report(Phase::positions, it, cap);
      if (interrupted_) return;
      convergence.push(current_.energy);
      if (std::sqrt(g2) < options_.gradient_tolerance) {
        result_.stop = StopReason::converged;
        result_.stop_detail = "gradient";
        return;
      }
      if (!moved_x && !moved_w) {
        if (++stalls >= 3) {
          result_.stop = StopReason::converged;
          result_.stop_detail = "no descent step";
          return;
        }
        continue;
      }
      stalls = 0;
      if (convergence.converged()) {
        result_.stop = StopReason::converged;
        result_.stop_detail = "relative decrease";
        return;
      }
    }
  }

  // One step in one block. Returns the (projected) gradient norm at the start; sets accepted.
  double block_step(bool positions, Block& blk, bool& accepted) {
    const Phase phase = positions ? Phase::positions : Phase::weights;
    accepted = false;
    if (!current_.has_gradient) {
      current_ = evaluate(st_, x_, w_, mix_, true);
      ++evaluations_;
    }
    const int nv = positions ? n_ * d_ : n_;
    if (!current_.has_gradient) {  // degenerate: no gradient at all
      record(phase, ++iteration_, 0, 0, false, 0);
      return 0;
    }
    // Boundary vertices move along the boundary: their gradient is its tangential part, and every trial
    // point puts them back onto the boundary (a projected search path), so that the reprojection after the
    // step has nothing to undo.
    std::vector<char> on_boundary;
    if (positions) on_boundary = stages::vertices_on_boundary(domain_, x_, st_.info, &frozen_, &strata_);
    auto block_gradient = [&](const Evaluation& e, const std::vector<double>& at) {
      Vector g = Eigen::Map<const Vector>(positions ? e.gx.data() : e.gw.data(), nv);
      freeze(positions, g.data());
      if (positions) {
        Vector move = -g;
        stages::constrain_boundary_moves(domain_, at, st_.info, on_boundary, true, move.data(), &strata_);
        g = -move;
      }
      return g;
    };
    auto onto_boundary = [&](std::vector<double>& xa) {
      if (!positions) return;
      for (int i = 0; i < n_; ++i) {
        if (!on_boundary[size_t(i)]) continue;
        double q[3];
        strata_.project(domain_, i, xa.data() + size_t(i) * size_t(d_), q, false);
        std::copy_n(q, d_, xa.data() + size_t(i) * size_t(d_));
      }
    };
    const Vector grad = block_gradient(current_, x_);
    const double e0 = current_.energy;
    const double pnorm = grad.norm();
    if (!(pnorm > 0) || !std::isfinite(pnorm)) {
      record(phase, ++iteration_, pnorm, 0, false, 0);
      return pnorm;
    }
    Vector dir(nv);
    const bool quasi_newton = options_.lbfgs && blk.corrections > 0;
    if (quasi_newton) {
      blk.bfgs.apply_Hv(grad, -1.0, dir);
      if (positions) stages::constrain_boundary_moves(domain_, x_, st_.info, on_boundary, true, dir.data(), &strata_);
    } else {
      dir = -grad;
    }
    if (dir.dot(grad) >= 0) {
      blk.reset(nv, options_.memory);
      dir = -grad;
    }
    if (!positions && protect_) {  // weights held at their protecting bound do not go lower
      const std::vector<double> lower = stages::protecting_weights(domain_, strata_, x_, w_);
      for (int i = 0; i < n_; ++i)
        if (dir(i) < 0 && w_[size_t(i)] <= lower[size_t(i)] + 1e-12 * std::abs(lower[size_t(i)])) dir(i) = 0;
    }
    if (!(dir.dot(grad) < 0)) {  // no feasible descent direction: stationary for this block
      record(phase, ++iteration_, pnorm, 0, false, 0);
      return pnorm;
    }
    double step = quasi_newton ? 1.0 : (blk.last_step > 0 ? 2 * blk.last_step : std::numeric_limits<double>::infinity());
    step = std::min(step, stages::step_cap(positions, d_, st_.info, dir.data(), n_));
    if (!(step > 0) || !std::isfinite(step)) step = 1e-3;

    // Strong-Wolfe line search (Nocedal & Wright, LBFGSpp) at fixed connectivity along the projected path;
    // it returns at its last evaluation, which is kept for reuse. (A backtracking Armijo search, energy-only
    // while backtracking, was measured: it needs more evaluations in all, as L-BFGS loses its scaling
    // without the curvature condition.)
    const Vector xp = Eigen::Map<const Vector>(positions ? x_.data() : w_.data(), nv);
    Vector xv = xp, gv = grad;
    double fx = e0;
    std::vector<double> xs = x_, ws = w_;
    Evaluation trial;
    std::vector<double> trial_x, trial_w;
    auto f = [&](const Vector& v, Vector& gout) -> double {
      if (!v.allFinite()) {  // a trial step overflowed: not a point to evaluate (nor to project)
        gout = Vector::Zero(nv);
        return std::numeric_limits<double>::infinity();
      }
      std::copy(v.data(), v.data() + nv, (positions ? xs : ws).begin());
      onto_boundary(xs);
      trial = evaluate(st_, xs, ws, mix_, true);
      trial_x = xs;
      trial_w = ws;
      ++evaluations_;
      if (!trial.has_gradient) {
        gout = Vector::Zero(nv);
        return std::numeric_limits<double>::infinity();
      }
      gout = block_gradient(trial, xs);
      return trial.energy;
    };
    bool ok = true;
    try {
      LBFGSpp::LineSearchNocedalWright<double>::LineSearch(f, fx, xv, gv, step, dir, xp, param_);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok || !std::isfinite(fx) || fx > e0) {
      blk.reset(nv, options_.memory);
      blk.last_step = 0;
      record(phase, ++iteration_, pnorm, 0, false, 0);
      return pnorm;
    }

    // Apply the step: reprojection (Section 4.1) on the connectivity the line search used, then one
    // connectivity update. When that raises the energy, back off along the same direction (halving,
    // energy-only evaluations) a few times, then reject.
    const std::vector<double> x_old = x_, w_old = w_;
    State next;
    Evaluation after;
    int reprojected = 0, attempt = 0;
    // The step, then half and a quarter of it. Measured (ball): a 4th and 5th halving were accepted rarely and
    // cost a rebuild each when rejected (3K: 42 -> 32 rebuilds, same mesh quality); 2 attempts stop early.
    // Keeping the L-BFGS memory across a back-off saves 15% of the evaluations but ends 6-8% worse in
    // outcentred tetrahedra: the memory is reset.
    constexpr int kAttempts = 3;
    const double t0 = std::min(step, blk.limit);
    const int base_rebuilds = st_.rebuilds, base_kept = st_.kept;
    int attempt_rebuilds = 0, attempt_kept = 0;  // over every attempt (each starts from a copy of st_)
    for (; attempt < kAttempts; ++attempt) {
      const double t = t0 * std::pow(0.5, attempt);
      const bool line_search_point = attempt == 0 && t0 == step;
      std::vector<double> xa = x_old, wa = w_old;
      std::vector<double>& target = positions ? xa : wa;
      for (int i = 0; i < nv; ++i) target[size_t(i)] = line_search_point ? xv(i) : xp(i) + t * dir(i);
      onto_boundary(xa);
      reprojected = positions ? stages::reproject(domain_, st_.rt, st_.info, xa, &frozen_, &strata_) : 0;
      // no vertex may leave its own power cell (it could become hidden, and be lost to the mesh)
      if (st_.edges_of != st_.rebuilds + st_.kept) {  // the edge list of the current connectivity, once
        st_.edges = stages::regular_edges(st_.rt);
        st_.edges_of = st_.rebuilds + st_.kept;
      }
      stages::keep_vertices_in_own_cells(st_.edges, d_, xa, wa, stages::kOwnCellMargin,
                                         protect_ ? stages::protecting_weights(domain_, strata_, xa, wa) : std::vector<double>{});
      next = st_;
      const bool changed = next.update(domain_, xa, wa);
      attempt_rebuilds += next.rebuilds - base_rebuilds;
      attempt_kept += next.kept - base_kept;
      if (next.rt.hidden.size() > st_.rt.hidden.size()) {  // a vertex would be hidden all the same: not a step
        after = Evaluation{};
        continue;
      }
      if (line_search_point && !changed && trial_x == xa && trial_w == wa) {
        after = std::move(trial);  // same connectivity, same coordinates: the line search's accepted trial
      } else {
        after = evaluate(next, xa, wa, mix_, attempt == 0);
        ++evaluations_;
      }
      if (after.energy <= e0) {
        x_ = std::move(xa);
        w_ = std::move(wa);
        break;
      }
    }
    if (!(after.energy <= e0)) {  // rejected: every update raised the energy
      st_.rebuilds = base_rebuilds + attempt_rebuilds;
      st_.kept = base_kept + attempt_kept;
      blk.reset(nv, options_.memory);
      blk.last_step = 0;
      // Weights, and positions when they are the only variables: repeated rejections mean the step is too
      // long for the connectivity (measured: weights-only HOT from CGAL's ODT ball stalled at its first step
      // without this). With both blocks, positions settle instead (hot_phase), which measured cheaper at the
      // same quality.
      if (!positions || options_.variables == Variables::positions) blk.limit = t0 * std::pow(0.5, kAttempts);
      record(phase, ++iteration_, pnorm, step, false, reprojected);
      return pnorm;
    }
    st_ = std::move(next);
    st_.rebuilds = base_rebuilds + attempt_rebuilds;
    st_.kept = base_kept + attempt_kept;
    current_ = std::move(after);
    accepted = true;
    blk.limit = std::numeric_limits<double>::infinity();
    if (attempt > 0 || t0 != step) {  // the curvature pair of the line search no longer describes the step taken
      blk.reset(nv, options_.memory);
      blk.last_step = t0 * std::pow(0.5, attempt);
    } else {
      if (!current_.has_gradient) {
        current_ = evaluate(st_, x_, w_, mix_, true);
        ++evaluations_;
      }
      if (current_.has_gradient) {
        const Vector xn = Eigen::Map<const Vector>(positions ? x_.data() : w_.data(), nv);
        const Vector gn = block_gradient(current_, x_);
        const Vector svec = xn - xp, yvec = gn - grad;
        if (svec.dot(yvec) > 1e-16 * svec.squaredNorm() * std::max(1.0, yvec.norm())) {
          blk.bfgs.add_correction(svec, yvec);
          ++blk.corrections;
        }
      }
      blk.last_step = step;
    }
    IterationRecord& r = record(phase, ++iteration_, pnorm, blk.last_step, true, reprojected);
    if (positions) {
      int moved = 0;
      for (int i = 0; i < n_; ++i)
        for (int c = 0; c < d_; ++c)
          if (x_[size_t(i * d_ + c)] != x_old[size_t(i * d_ + c)]) {
            ++moved;
            break;
          }
      r.moved = moved;
    }
    return pnorm;
  }

  // Frozen vertices (corners, --fix-boundary) are not variables: zero gradient.
  void freeze(bool positions, double* g) const {
    if (!positions) return;
    for (int i = 0; i < n_; ++i)
      if (frozen_[size_t(i)])
        for (int c = 0; c < d_; ++c) g[i * d_ + c] = 0;
  }

  // The pipeline's evaluations, with the run's sizing field.
  Evaluation evaluate(const State& st, const std::vector<double>& x, const std::vector<double>& w, const StarMix& mix,
                      bool gradients) const {
    return hot::evaluate(st, x, w, mix, gradients, options_.sizing);
  }

  const Domain& domain_;
  const OptimizeOptions& options_;
  const int d_;
  int n_ = 0;
  std::vector<double> x_, w_;
  StarMix mix_;
  State st_;
  std::vector<char> frozen_;
  stages::Strata strata_;
  bool protect_ = false;
  Evaluation current_;
  OptimizeResult result_;
  Block bx_, bw_;
  LBFGSpp::LBFGSParam<double> param_;
  bool interrupted_ = false;
  int iteration_ = 0, evaluations_ = 0;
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

double estimated_optimize_bytes(int dim, double vertices) {
  return (dim == 3 ? 5e3 : 2e3) * vertices + 32e6;
}

void check_memory_for_vertices(int dim, double vertices, const std::string& option) {
  const double need = estimated_optimize_bytes(dim, vertices);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return;
  const double have = double(pages) * double(page);
  if (need <= have) return;
  char msg[256];
  std::snprintf(msg, sizeof msg, "%s %.0f would need about %.1f GB of memory (~%.0f KB per vertex in %dD); this machine has %.1f GB",
                option.c_str(), vertices, need / 1e9, (dim == 3 ? 5.0 : 2.0), dim, have / 1e9);
  throw Error(msg);
}

}  // namespace hot
