// One HOT step in one block of variables (block_stepper.hpp).
#include "block_stepper.hpp"

#include <LBFGSpp/LineSearchNocedalWright.h>

#include <algorithm>
#include <cmath>
#include <exception>

namespace hot::pipeline {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The step, then half and a quarter of it. Measured (ball): a 4th and 5th halving were accepted rarely and
// cost a rebuild each when rejected (3K: 42 -> 32 rebuilds, same mesh quality); 2 attempts stop early.
constexpr int kAttempts = 3;
}  // namespace

// The line search's last point and evaluation (kept for reuse when the step ends there).
struct BlockStepper::LineSearch {
  double e0 = 0;     // the energy at the start
  Vector xp, xv;     // the block's values at the start and at the line search's end
  Evaluation trial;  // the line search's last evaluation, at (trial_x, trial_w)
  std::vector<double> trial_x, trial_w;
};

void BlockStepper::forget(int nv, int memory) {
  bfgs_.reset(nv, memory);
  corrections_ = 0;
}

// A fresh start (a HOT phase's, the refinement's after the first): no curvature pairs, and no step length or limit
// of the phase before — its last quasi-Newton step (1) doubled was a steepest-descent step 100-1,000 times too
// short after the refinement's vertices, and the line search took 8-11 evaluations to grow it.
void BlockStepper::reset(const PipelineState& s) {
  forget(size(s), s.options.memory);
  last_step_ = 0;
  limit_ = kInfinity;
}

Vector BlockStepper::gradient(PipelineState& s, const Evaluation& e, const std::vector<double>& at) {
  Vector g = Eigen::Map<const Vector>(gradient_values(e).data(), size(s));
  project_gradient(s, at, g);
  return g;
}

// The L-BFGS direction (steepest descent without curvature pairs, or when L-BFGS's is no descent direction),
// made feasible.
Vector BlockStepper::direction(PipelineState& s, const Vector& grad, bool& quasi_newton) {
  const int nv = size(s);
  Vector dir(nv);
  quasi_newton = s.options.lbfgs && corrections_ > 0;
  if (quasi_newton) {
    bfgs_.apply_Hv(grad, -1.0, dir);
    constrain_quasi_newton(s, dir);
  } else {
    dir = -grad;
  }
  if (dir.dot(grad) >= 0) {
    forget(nv, s.options.memory);
    dir = -grad;
  }
  limit_direction(s, dir);
  return dir;
}

// The strong-Wolfe line search (Nocedal & Wright, LBFGSpp) at fixed connectivity along the projected path from
// the current point; `step` becomes the step it ended at, ls its last point and evaluation. False when it failed
// or ended higher than it started. (A backtracking Armijo search, energy-only while backtracking, was measured:
// it needs more evaluations in all, as L-BFGS loses its scaling without the curvature condition.)
bool BlockStepper::line_search(PipelineState& s, const LBFGSpp::LBFGSParam<double>& param, const Vector& grad,
                               const Vector& dir, double& step, LineSearch& ls) {
  const int nv = size(s);
  ls.e0 = s.current.energy;
  ls.xp = Eigen::Map<const Vector>(values(s.vertices.x, s.vertices.w).data(), nv);
  ls.xv = ls.xp;
  Vector gv = grad;
  double fx = ls.e0;
  std::vector<double> xs = s.vertices.x, ws = s.vertices.w;
  auto f = [&](const Vector& v, Vector& gout) -> double {
    if (!v.allFinite()) {  // a trial step overflowed: not a point to evaluate (nor to project)
      gout = Vector::Zero(nv);
      return kInfinity;
    }
    std::copy(v.data(), v.data() + nv, values(xs, ws).begin());
    onto_constraints(s, xs);
    ls.trial = s.evaluate(s.mesh, xs, ws, true);
    ls.trial_x = xs;
    ls.trial_w = ws;
    if (!ls.trial.has_gradient) {
      gout = Vector::Zero(nv);
      return kInfinity;
    }
    gout = gradient(s, ls.trial, xs);
    return ls.trial.energy;
  };
  try {
    LBFGSpp::LineSearchNocedalWright<double>::LineSearch(f, fx, ls.xv, gv, step, dir, ls.xp, param);
  } catch (const std::exception&) {
    return false;
  }
  return std::isfinite(fx) && !(fx > ls.e0);
}

// The step taken: reprojection (Section 4.1) on the connectivity the line search used, then one connectivity
// update; when that raises the energy (or would hide a vertex), half and a quarter of the step along the same
// direction (energy-only evaluations). Returns the attempt accepted, or -1 when every one raised the energy.
// Keeping the L-BFGS memory across a back-off saves 15% of the evaluations but ends 6-8% worse in outcentred
// tetrahedra: the caller resets it.
int BlockStepper::accept(PipelineState& s, const Vector& dir, double step, double t0, LineSearch& ls,
                         const std::vector<double>& x_old, const std::vector<double>& w_old, StepOutcome& out) {
  const int nv = size(s);
  Connectivity next;
  Evaluation after;
  const int base_rebuilds = s.mesh.rebuilds, base_kept = s.mesh.kept, base_flipped = s.mesh.flipped;
  int attempt_rebuilds = 0, attempt_kept = 0, attempt_flipped = 0;  // over every attempt (each from a copy)
  int attempt = 0;
  for (; attempt < kAttempts; ++attempt) {
    const double t = t0 * std::pow(0.5, attempt);
    const bool line_search_point = attempt == 0 && t0 == step;
    std::vector<double> xa = x_old, wa = w_old;
    std::vector<double>& target = values(xa, wa);
    for (int i = 0; i < nv; ++i) target[size_t(i)] = line_search_point ? ls.xv(i) : ls.xp(i) + t * dir(i);
    onto_constraints(s, xa);
    out.reprojected = reproject(s, xa);
    // no vertex may leave its own power cell (it could become hidden, and be lost to the mesh)
    stages::keep_vertices_in_own_cells(
        s.mesh.regular_edges(), s.dim(), xa, wa, stages::kOwnCellMargin,
        s.protect ? stages::protecting_weights(s.domain, s.strata, xa, wa) : std::vector<double>{});
    next = s.mesh;
    const bool changed = next.update(s.domain, xa, wa);
    attempt_rebuilds += next.rebuilds - base_rebuilds;
    attempt_kept += next.kept - base_kept;
    attempt_flipped += next.flipped - base_flipped;
    if (next.rt.hidden.size() > s.mesh.rt.hidden.size()) {  // a vertex would be hidden all the same: not a step
      after = Evaluation{};
      continue;
    }
    if (line_search_point && !changed && ls.trial_x == xa && ls.trial_w == wa)
      after = std::move(ls.trial);  // same connectivity, same coordinates: the line search's accepted trial
    else
      after = s.evaluate(next, xa, wa, attempt == 0);
    if (after.energy <= ls.e0) {
      s.vertices.x = std::move(xa);
      s.vertices.w = std::move(wa);
      break;
    }
  }
  const bool accepted = after.energy <= ls.e0;
  if (accepted) {
    s.mesh = std::move(next);
    s.current = std::move(after);
  }
  s.mesh.rebuilds = base_rebuilds + attempt_rebuilds;
  s.mesh.kept = base_kept + attempt_kept;
  s.mesh.flipped = base_flipped + attempt_flipped;
  return accepted ? attempt : -1;
}

// The L-BFGS memory after an accepted step: the curvature pair of the line search when the step ended where it
// did, else a fresh memory (the pair no longer describes the step taken).
void BlockStepper::learn(PipelineState& s, const Vector& grad, const Vector& xp, double step, int attempt, double t0) {
  const int nv = size(s);
  if (attempt > 0 || t0 != step) {
    forget(nv, s.options.memory);
    last_step_ = t0 * std::pow(0.5, attempt);
    return;
  }
  if (!s.current.has_gradient) s.current = s.evaluate(s.mesh, s.vertices.x, s.vertices.w, true);
  if (s.current.has_gradient) {
    const Vector xn = Eigen::Map<const Vector>(values(s.vertices.x, s.vertices.w).data(), nv);
    const Vector gn = gradient(s, s.current, s.vertices.x);
    const Vector svec = xn - xp, yvec = gn - grad;
    if (svec.dot(yvec) > 1e-16 * svec.squaredNorm() * std::max(1.0, yvec.norm())) {
      bfgs_.add_correction(svec, yvec);
      ++corrections_;
    }
  }
  last_step_ = step;
}

StepOutcome BlockStepper::step(PipelineState& s, const LBFGSpp::LBFGSParam<double>& param) {
  StepOutcome out;
  if (!s.current.has_gradient) s.current = s.evaluate(s.mesh, s.vertices.x, s.vertices.w, true);
  if (!s.current.has_gradient) return out;  // degenerate: no gradient at all
  begin(s);
  const Vector grad = gradient(s, s.current, s.vertices.x);
  out.gradient_norm = grad.norm();
  if (!(out.gradient_norm > 0) || !std::isfinite(out.gradient_norm)) return out;
  bool quasi_newton = false;
  const Vector dir = direction(s, grad, quasi_newton);
  if (!(dir.dot(grad) < 0)) return out;  // no feasible descent direction: stationary for this block
  double step = quasi_newton ? 1.0 : (last_step_ > 0 ? 2 * last_step_ : kInfinity);
  step = std::min(step, step_cap(s, dir));
  if (!(step > 0) || !std::isfinite(step)) step = 1e-3;
  LineSearch ls;
  if (!line_search(s, param, grad, dir, step, ls)) {
    forget(size(s), s.options.memory);
    last_step_ = 0;
    return out;
  }
  const std::vector<double> x_old = s.vertices.x, w_old = s.vertices.w;
  const double t0 = std::min(step, limit_);
  const int attempt = accept(s, dir, step, t0, ls, x_old, w_old, out);
  if (attempt < 0) {
    forget(size(s), s.options.memory);
    last_step_ = 0;
    // Weights, and positions when they are the only variables: repeated rejections mean the step is too long
    // for the connectivity (measured: weights-only HOT from CGAL's ODT ball stalled at its first step without
    // this). With both blocks, positions settle instead (hot_phase), which measured cheaper at the same quality.
    if (limit_after_rejection(s)) limit_ = t0 * std::pow(0.5, kAttempts);
    out.step = step;
    return out;
  }
  out.accepted = true;
  limit_ = kInfinity;
  learn(s, grad, ls.xp, step, attempt, t0);
  out.step = last_step_;
  out.moved = moved(s, x_old);
  return out;
}

// ---- positions ----

void PositionStepper::begin(PipelineState& s) {
  on_boundary_ = stages::vertices_on_boundary(s.domain, s.vertices.x, s.mesh.info, s.vertices.frozen, &s.strata);
}

// Frozen vertices (corners, --fix-boundary) are not variables: zero gradient; boundary vertices: its part along
// the boundary.
void PositionStepper::project_gradient(PipelineState& s, const std::vector<double>& at, Vector& g) {
  const int n = s.count(), d = s.dim();
  for (int i = 0; i < n; ++i)
    if (s.vertices.frozen[size_t(i)])
      for (int c = 0; c < d; ++c) g[i * d + c] = 0;
  Vector move = -g;
  stages::constrain_boundary_moves(s.domain, at, s.mesh.info, on_boundary_, true, {move.data(), size_t(move.size())},
                                   &s.strata);
  g = -move;
}

void PositionStepper::constrain_quasi_newton(PipelineState& s, Vector& dir) {
  stages::constrain_boundary_moves(s.domain, s.vertices.x, s.mesh.info, on_boundary_, true,
                                   {dir.data(), size_t(dir.size())}, &s.strata);
}

double PositionStepper::step_cap(const PipelineState& s, const Vector& dir) const {
  return stages::step_cap(true, s.dim(), s.mesh.info, {dir.data(), size_t(dir.size())}, s.count());
}

void PositionStepper::onto_constraints(PipelineState& s, std::vector<double>& x) {
  const int n = s.count(), d = s.dim();
  for (int i = 0; i < n; ++i) {
    if (!on_boundary_[size_t(i)]) continue;
    double q[3];
    s.strata.project(s.domain, i, x.data() + size_t(i) * size_t(d), q, false);
    std::copy_n(q, d, x.data() + size_t(i) * size_t(d));
  }
}

int PositionStepper::reproject(PipelineState& s, std::vector<double>& x) {
  return stages::reproject(s.domain, s.mesh.rt, s.mesh.info, x, s.vertices.frozen, &s.strata);
}

bool PositionStepper::limit_after_rejection(const PipelineState& s) const {
  return s.options.variables == Variables::positions;
}

int PositionStepper::moved(const PipelineState& s, const std::vector<double>& x_old) const {
  const int n = s.count(), d = s.dim();
  int moved = 0;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c)
      if (s.vertices.x[size_t(i * d + c)] != x_old[size_t(i * d + c)]) {
        ++moved;
        break;
      }
  return moved;
}

// ---- weights ----

void WeightStepper::limit_direction(PipelineState& s, Vector& dir) {
  if (!s.protect) return;
  const std::vector<double> lower = stages::protecting_weights(s.domain, s.strata, s.vertices.x, s.vertices.w);
  for (int i = 0; i < s.count(); ++i)
    if (dir(i) < 0 && s.vertices.w[size_t(i)] <= lower[size_t(i)] + 1e-12 * std::abs(lower[size_t(i)])) dir(i) = 0;
}

double WeightStepper::step_cap(const PipelineState& s, const Vector& dir) const {
  return stages::step_cap(false, s.dim(), s.mesh.info, {dir.data(), size_t(dir.size())}, s.count());
}

}  // namespace hot::pipeline
