// Weight optimisation of a fixed mesh that keeps every interior dual edge non-negative.
#include <LBFGSpp/Param.h>
// (keep order: LBFGSpp's headers are not self-contained)
#include <LBFGS.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "../core/geometry/flag_geometry.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/optimize/optimize.hpp"
#include "lbfgs_param.hpp"

namespace hot {

namespace {
// For top simplex t: the signed distance from the circumcentre of its facet opposite local vertex a to c_T,
// and its gradient in the d+1 weights (only through c_T: the facet's circumcentre is the projection).
template <int D>
void facet_heights(const detail::SimplexFlags<D>& f, double(*value), double (*grad)[4]) {
  for (int a = 0; a <= D; ++a) {
    std::array<detail::Vec<D>, D + 1> gP{};
    detail::Vec<D> gc{};
    std::array<double, D + 1> gwd{};  // direct weight adjoints
    if constexpr (D == 2) {
      for (const auto& g : f.eh)
        if (g.t == a) {
          value[a] = g.h;
          f.adjoint_height(g, 1.0, gP, gc, gwd);
        }
    } else {
      value[a] = f.fh[size_t(a)].H;
      f.adjoint_face(f.fh[size_t(a)], 1.0, gP, gc);
    }
    f.chain_center(gc, gwd, gP, grad[a]);
  }
}
}  // namespace

DualFacetLengths interior_dual_lengths(const Mesh& mesh) {
  validate_mesh(mesh);
  const Complex cx = build_complex(mesh);
  const int d = mesh.dim, amb = mesh.ambient_dim, s = d + 1, m = mesh.num_simplices(), n = mesh.num_vertices();
  const int fd = d - 1, nf = cx.count(fd);
  std::vector<double> length(size_t(nf), 0.0);
  std::vector<Eigen::Triplet<double>> trip;
  auto facet_of = [&](int t, int a) {
    return d == 2 ? cx.top_cells[1][size_t(3 * t + (2 - a))] : cx.top_cells[2][size_t(4 * t + a)];
  };
  for (int t = 0; t < m; ++t) {
    double pts[12], w[4], value[4], grad[4][4];
    const int* v = mesh.simplex(t);
    detail::load_simplex(mesh, t, pts, w);
    const bool ok =
        detail::visit_flags(d, amb, pts, w, [&]<int D>(const detail::SimplexFlags<D>& f, const detail::TriangleFrame*) {
          facet_heights<D>(f, value, grad);
        });
    if (!ok) throw GeometryError("simplex " + std::to_string(t) + " is degenerate");
    for (int a = 0; a < s; ++a) {
      const int fid = facet_of(t, a);
      length[size_t(fid)] += value[a];
      for (int b = 0; b < s; ++b) trip.emplace_back(fid, v[b], grad[a][b]);
    }
  }
  Eigen::SparseMatrix<double> all(nf, n);
  all.setFromTriplets(trip.begin(), trip.end());
  DualFacetLengths out;
  std::vector<Eigen::Triplet<double>> rows;
  Eigen::SparseMatrix<double, Eigen::RowMajor> rm = all;
  for (int f = 0; f < nf; ++f) {
    if (cx.boundary[fd][size_t(f)]) continue;
    const int r = int(out.facet.size());
    out.facet.push_back(f);
    out.length.push_back(length[size_t(f)]);
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rm, f); it; ++it)
      rows.emplace_back(r, int(it.col()), it.value());
  }
  out.jacobian.resize(int(out.facet.size()), n);
  out.jacobian.setFromTriplets(rows.begin(), rows.end());
  return out;
}

namespace {

// The mean edge length of a mesh (the unit of the dual lengths' violations).
double mean_edge_length(const Mesh& mesh) {
  double mean_edge = 0;
  const Complex cx = build_complex(mesh);
  for (int e = 0; e < cx.count(1); ++e) {
    double l2 = 0;
    for (int c = 0; c < mesh.ambient_dim; ++c) {
      const double diff = mesh.point(cx.cells[1][2 * size_t(e) + 1])[c] - mesh.point(cx.cells[1][2 * size_t(e)])[c];
      l2 += diff * diff;
    }
    mean_edge += std::sqrt(l2) / cx.count(1);
  }
  return mean_edge;
}

// The step back to feasibility from w0 (feasible) towards w: t = max in [0,1] with l(w0 + t (w - w0)) >= min(l0,
// margin) on every row, the margin keeping rounding from producing lengths like -1e-17; then a check on the
// lengths recomputed from scratch, shrinking t while any constrained row is still negative. Returns the point
// (w0 when none is found in 60 shrinkings); work's weights are changed.
Eigen::VectorXd step_back_to_feasibility(Mesh& work, const DualFacetLengths& dl, const Eigen::VectorXd& w0,
                                         Eigen::VectorXd w, double mean_edge) {
  const int n = work.num_vertices();
  const Eigen::Map<const Eigen::VectorXd> l0(dl.length.data(), Eigen::Index(dl.length.size()));
  const double margin = 1e-9 * mean_edge;
  const Eigen::VectorXd l1 = l0 + dl.jacobian * (w - w0);
  double t = 1.0;
  // Targets: margin above 0 for rows well inside (l0 >= margin), 0 for rows within the margin of it; rows that
  // were negative may end within a relative 1e-6 below where they were (they are negative already, so the
  // count of negative dual edges cannot grow), which absorbs the penalty's residual violation there.
  for (int row = 0; row < int(l0.size()); ++row) {
    const double target = l0(row) >= margin ? margin : (l0(row) >= 0 ? 0.0 : l0(row) - 1e-6 * mean_edge);
    if (l1(row) < target) t = std::min(t, l0(row) > target ? (l0(row) - target) / (l0(row) - l1(row)) : 0.0);
  }
  const Eigen::VectorXd dw = w - w0;
  for (int attempt = 0; attempt < 60; ++attempt, t *= 0.7) {
    w = w0 + t * dw;
    work.weights.assign(w.data(), w.data() + n);
    const DualFacetLengths check = interior_dual_lengths(work);
    bool ok = true;
    for (int row = 0; row < int(l0.size()); ++row)
      ok = ok && check.length[size_t(row)] >= (l0(row) >= 0 ? 0.0 : l0(row) - 1e-6 * mean_edge);
    if (ok) break;
    if (attempt == 59) w = w0;
  }
  return w;
}

}  // namespace

FixedWeightsResult optimize_weights_keep_regular(const Mesh& mesh, const StarMix& mix, int max_iterations,
                                                 const WeightProgress& progress) {
  const int n = mesh.num_vertices();
  Mesh work = mesh;
  if (work.weights.empty()) work.weights.assign(size_t(n), 0.0);
  const Eigen::VectorXd w0 = Eigen::Map<const Eigen::VectorXd>(work.weights.data(), n);
  const DualFacetLengths dl = interior_dual_lengths(work);
  // constraints: rows whose length is >= 0 at w0 keep it >= 0. l(w) = l0 + J (w - w0).
  // Every interior dual length is constrained: l >= 0 where l0 >= 0, and l >= l0 (no more negative than on
  // input) where l0 < 0 — so the count of negative dual edges cannot grow, and the energy stays bounded
  // below (with signed dual cells, HOT energies of stars k < d are unbounded on a fixed connectivity).
  std::vector<int> rows;
  for (int r = 0; r < int(dl.facet.size()); ++r) rows.push_back(r);
  const Eigen::Map<const Eigen::VectorXd> l0(dl.length.data(), Eigen::Index(dl.length.size()));
  Eigen::VectorXd floor(l0.size());
  for (int r = 0; r < int(l0.size()); ++r) floor(r) = std::min(0.0, l0(r));
  const double mean_edge = mean_edge_length(work);
  EnergyOptions eo;
  eo.grad_positions = false;
  const double e0 = hot_energy(work, mix, eo).energy;
  const double scale = std::abs(e0) > 0 ? 1.0 / std::abs(e0) : 1.0;
  double mu = 1.0;
  // the best point of the current penalty stage (for a stop: the feasibility step below then applies to it)
  detail::BestPoint best(work.weights, std::numeric_limits<double>::infinity());
  auto f = [&](const Eigen::VectorXd& w, Eigen::VectorXd& grad) -> double {
    std::copy(w.data(), w.data() + n, work.weights.begin());
    const EnergyResult r = hot_energy(work, mix, eo);
    grad = scale * Eigen::Map<const Eigen::VectorXd>(r.grad_weights.data(), n);
    double e = scale * r.energy;
    const Eigen::VectorXd l = l0 + dl.jacobian * (w - w0);
    Eigen::VectorXd viol = Eigen::VectorXd::Zero(l.size());
    for (int row : rows)
      if (l(row) < floor(row)) viol(row) = (l(row) - floor(row)) / mean_edge;
    const double penalty = mu * viol.squaredNorm() / double(std::max<size_t>(1, rows.size()));
    e += penalty;
    grad += (2 * mu / double(std::max<size_t>(1, rows.size())) / mean_edge) * (dl.jacobian.transpose() * viol);
    best.offer(work.weights, e);
    if (progress && !progress(++best.evaluations, r.energy)) throw detail::StopRequested{};
    return e;
  };
  const LBFGSpp::LBFGSParam<double> param = detail::weight_lbfgs_param(max_iterations, 1e-10, 1e-14);
  Eigen::VectorXd w = w0;
  FixedWeightsResult res;
  for (mu = 1e2; mu <= 1e10 && !res.stopped; mu *= 100) {
    LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchNocedalWright> solver(param);
    double fx;
    Eigen::VectorXd start = w;
    best.reset(w, std::numeric_limits<double>::infinity());
    try {
      res.iterations += solver.minimize(f, w, fx);
    } catch (const detail::StopRequested&) {
      res.stopped = true;
      if (std::isfinite(best.energy)) w = Eigen::Map<const Eigen::VectorXd>(best.weights.data(), n);
    } catch (const std::exception&) {  // LBFGSpp throws when the line search cannot improve at double precision
      w = Eigen::Map<const Eigen::VectorXd>(work.weights.data(), n);
    }
    if (!w.allFinite()) w = start;
  }
  w = step_back_to_feasibility(work, dl, w0, w, mean_edge);
  w.array() += w0.mean() - w.mean();
  res.weights.assign(w.data(), w.data() + n);
  work.weights = res.weights;
  eo.grad_weights = true;
  const EnergyResult r = hot_energy(work, mix, eo);
  res.energy_before = e0;
  res.energy_after = r.energy;
  res.gradient_norm = Eigen::Map<const Eigen::VectorXd>(r.grad_weights.data(), n).norm();
  return res;
}

}  // namespace hot
