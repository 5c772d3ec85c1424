// The refinement stage's actions (refinement_stage.hpp).
#include "refinement_stage.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace hot::pipeline {

std::vector<RefineAction> refine_actions(const stages::RefinementPoints& r, const VertexState& s) {
  const int d = s.dim;
  std::vector<RefineAction> actions;
  for (const auto& [v, a, b] : r.lifts)
    actions.push_back({RefineAction::lift, v, a, b, 0.5 * (s.w[size_t(a)] + s.w[size_t(b)]), {}});
  for (size_t j = 0; j < r.snaps.size(); ++j) {
    RefineAction act{RefineAction::snap, r.snaps[j], -1, -1, 0, {}};
    std::copy_n(r.snap_points.data() + j * size_t(d), d, act.p.data());
    actions.push_back(act);
  }
  for (size_t j = 0; j < r.ends.size(); ++j) {
    RefineAction act{RefineAction::insert, -1, r.ends[j].first, r.ends[j].second, 0, {}};
    std::copy_n(r.points.data() + j * size_t(d), d, act.p.data());
    actions.push_back(act);
  }
  return actions;
}

namespace {

// The own-cell margin times the squared distance of vertex i from p.
double cell_margin(const VertexState& s, int i, const std::array<double, 3>& p) {
  const int d = s.dim;
  double s2 = 0;
  for (int c = 0; c < d; ++c) s2 += (s.x[size_t(i * d + c)] - p[size_t(c)]) * (s.x[size_t(i * d + c)] - p[size_t(c)]);
  return (1 - stages::kOwnCellMargin) * s2;
}

// Inserts p with the weight of edge a-b, clamped to the own-cell interval [lo, hi] (refinement_stage.hpp).
bool insert(const RefineAction& act, VertexState& s) {
  const int n = s.count();
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double m = cell_margin(s, i, act.p);
    lo = std::max(lo, s.w[size_t(i)] - m);
    hi = std::min(hi, s.w[size_t(i)] + m);
  }
  if (!(lo <= hi)) {
    // The interval is empty when a light vertex near p and a heavy one farther away disagree (fandisk, seed 2: a
    // long edge of 2.24 target sizes, w -0.34 h^2 at 0.53 h against 1.23 h^2 at 1.12 h). The light ones are
    // lifted to lo's bound, as a vertex in the way of a long edge is; frozen ones cannot be.
    std::vector<std::pair<int, double>> lifts;
    for (int i = 0; i < n; ++i) {
      const double m = cell_margin(s, i, act.p);
      if (s.w[size_t(i)] + m < lo) {
        if (s.frozen[size_t(i)]) return false;
        lifts.emplace_back(i, lo - m);
      }
    }
    for (const auto& [i, wi] : lifts) s.w[size_t(i)] = wi;
    hi = lo;
  }
  s.x.insert(s.x.end(), act.p.begin(), act.p.begin() + s.dim);
  s.w.push_back(std::clamp(0.5 * (s.w[size_t(act.a)] + s.w[size_t(act.b)]), lo, hi));
  s.frozen.push_back(0);
  return true;
}

}  // namespace

bool apply(const RefineAction& act, VertexState& s) {
  switch (act.kind) {
    case RefineAction::lift:
      if (s.frozen[size_t(act.v)] || !(s.w[size_t(act.v)] < act.w)) return false;
      s.w[size_t(act.v)] = act.w;
      return true;
    case RefineAction::snap:
      if (s.frozen[size_t(act.v)]) return false;
      std::copy_n(act.p.data(), s.dim, s.x.data() + size_t(act.v) * size_t(s.dim));
      return true;
    case RefineAction::insert: return insert(act, s);
  }
  return false;
}

}  // namespace hot::pipeline
