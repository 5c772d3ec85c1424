#pragma once
// The refinement stage's changes (OptimizeOptions::refine): what stages::refinement_points asks for, as actions on
// the vertices that a round applies together, or one at a time, and that a VertexState snapshot undoes.
// Private to hot::optimize.
#include <array>
#include <vector>

#include "hot/optimize/stages.hpp"
#include "pipeline_state.hpp"

namespace hot::pipeline {

// One change of a refinement round: lift vertex v's weight to w, move vertex v to p, or insert p (splitting edge
// a-b).
struct RefineAction {
  enum Kind { lift, snap, insert } kind;
  int v = -1, a = -1, b = -1;
  double w = 0;
  std::array<double, 3> p{};
};

// The actions for the points of refinement_points: a vertex that already sits where a point would go, but lets
// the edge pass by, is lifted (a long edge's: to the weight the new vertex would get, its power cell then cuts
// the edge) or moved onto the curve (a missing chain edge's, where it closes the chain); the other points are
// inserted.
std::vector<RefineAction> refine_actions(const stages::RefinementPoints& points, const VertexState& vertices);

// Applies an action; false when it changes nothing (a frozen vertex, a weight already as high). An inserted
// vertex's weight: the mean of its edge's, clamped so that the new vertex and every other stay inside their own
// power cells by the own-cell margin (w_i - w_new <= (1 - margin) |x_i - x_new|^2 and w_new - w_i <= the same):
// max_i (w_i - m d_i^2) <= w_new <= min_i (w_i + m d_i^2). Where that interval is empty, the vertices that make
// it so from below are lifted; a point that a frozen vertex blocks is not inserted (it would hide a vertex or be
// hidden).
bool apply(const RefineAction& action, VertexState& vertices);

}  // namespace hot::pipeline
