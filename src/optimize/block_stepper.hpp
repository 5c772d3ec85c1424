#pragma once
// One step of the HOT phase in one block of variables, positions or weights (they have different units, m and
// m^2, and are stepped in turn): an L-BFGS (or steepest-descent) direction, a strong-Wolfe line search at fixed
// connectivity, then the connectivity update and the acceptance test, backing off along the same direction
// when the update raised the energy. The algorithm is BlockStepper's; what differs between the blocks (which
// array, the boundary constraints of the positions, the protecting bounds of the weights) is its subclasses'.
// Private to hot::optimize.
#include <LBFGSpp/Param.h>
// (keep order: LBFGSpp's headers are not self-contained)
#include <LBFGSpp/BFGSMat.h>

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "pipeline_state.hpp"

namespace hot::pipeline {

using Vector = Eigen::VectorXd;

// What one step did, for the iteration record.
struct StepOutcome {
  double gradient_norm = 0;  // of the (projected) gradient at the start
  double step = 0;           // the step length taken (0: none tried)
  bool accepted = false;
  int reprojected = 0;  // positions: vertices put back onto the boundary
  int moved = 0;        // positions: vertices whose position changed
};

class BlockStepper {
 public:
  virtual ~BlockStepper() = default;
  virtual Phase phase() const = 0;
  // A new L-BFGS memory (at the start of a HOT phase; the vertex count may have changed).
  void reset(const PipelineState& s);
  StepOutcome step(PipelineState& s, const LBFGSpp::LBFGSParam<double>& param);

 protected:
  // The block's variables in (x, w), their count, and their gradient in an evaluation.
  virtual std::vector<double>& values(std::vector<double>& x, std::vector<double>& w) const = 0;
  virtual int size(const PipelineState& s) const = 0;
  virtual const std::vector<double>& gradient_values(const Evaluation& e) const = 0;
  // Called once at the start of a step (before the gradient).
  virtual void begin(PipelineState&) {}
  // The gradient that the step descends: the block's, restricted to what may move at `at`.
  virtual void project_gradient(PipelineState&, const std::vector<double>& /*at*/, Vector& /*g*/) {}
  // A quasi-Newton direction made feasible; and any direction limited by bounds (after the descent test).
  virtual void constrain_quasi_newton(PipelineState&, Vector& /*dir*/) {}
  virtual void limit_direction(PipelineState&, Vector& /*dir*/) {}
  // The longest step the block allows along dir (stages::step_cap).
  virtual double step_cap(const PipelineState& s, const Vector& dir) const = 0;
  // Every trial point put back onto the constraints; and the reprojection of a step's end (Section 4.1).
  virtual void onto_constraints(PipelineState&, std::vector<double>& /*x*/) {}
  virtual int reproject(PipelineState&, std::vector<double>& /*x*/) { return 0; }
  // Whether repeated rejections limit the next step (blk.limit).
  virtual bool limit_after_rejection(const PipelineState& s) const = 0;
  virtual int moved(const PipelineState&, const std::vector<double>& /*x_old*/) const { return 0; }

 private:
  struct LineSearch;
  Vector gradient(PipelineState& s, const Evaluation& e, const std::vector<double>& at);
  Vector direction(PipelineState& s, const Vector& grad, bool& quasi_newton);
  bool line_search(PipelineState& s, const LBFGSpp::LBFGSParam<double>& param, const Vector& grad, const Vector& dir,
                   double& step, LineSearch& ls);
  int accept(PipelineState& s, const Vector& dir, double step, double t0, LineSearch& ls,
             const std::vector<double>& x_old, const std::vector<double>& w_old, StepOutcome& out);
  void learn(PipelineState& s, const Vector& grad, const Vector& xp, double step, int attempt, double t0);

  // L-BFGS (or gradient-descent) memory of the block.
  LBFGSpp::BFGSMat<double> bfgs_;
  int corrections_ = 0;
  double last_step_ = 0;  // for gradient descent: the previous accepted step length
  // After a rejected step, the next one starts where the back-off stopped (so that repeated rejections keep
  // halving instead of retrying the same steps); an accepted step lifts the limit.
  double limit_ = std::numeric_limits<double>::infinity();
  void forget(int nv, int memory);
};

// Positions: boundary vertices slide along the boundary (their gradient is its tangential part, and every trial
// point is put back onto the boundary: a projected search path); frozen vertices do not move.
class PositionStepper final : public BlockStepper {
 public:
  Phase phase() const override { return Phase::positions; }

 private:
  std::vector<double>& values(std::vector<double>& x, std::vector<double>&) const override { return x; }
  int size(const PipelineState& s) const override { return s.count() * s.dim(); }
  const std::vector<double>& gradient_values(const Evaluation& e) const override { return e.gx; }
  void begin(PipelineState& s) override;
  void project_gradient(PipelineState& s, const std::vector<double>& at, Vector& g) override;
  void constrain_quasi_newton(PipelineState& s, Vector& dir) override;
  double step_cap(const PipelineState& s, const Vector& dir) const override;
  void onto_constraints(PipelineState& s, std::vector<double>& x) override;
  int reproject(PipelineState& s, std::vector<double>& x) override;
  bool limit_after_rejection(const PipelineState& s) const override;
  int moved(const PipelineState& s, const std::vector<double>& x_old) const override;

  std::vector<char> on_boundary_;  // of this step
};

// Weights: with protecting weights (OptimizeOptions::protect_features), weights held at their bound do not go
// lower.
class WeightStepper final : public BlockStepper {
 public:
  Phase phase() const override { return Phase::weights; }

 private:
  std::vector<double>& values(std::vector<double>&, std::vector<double>& w) const override { return w; }
  int size(const PipelineState& s) const override { return s.count(); }
  const std::vector<double>& gradient_values(const Evaluation& e) const override { return e.gw; }
  void limit_direction(PipelineState& s, Vector& dir) override;
  double step_cap(const PipelineState& s, const Vector& dir) const override;
  bool limit_after_rejection(const PipelineState&) const override { return true; }
};

}  // namespace hot::pipeline
