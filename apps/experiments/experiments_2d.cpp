// Helpers of the 2D experiments (see experiments_2d.hpp).
#include "experiments_2d.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/io/io.hpp"
#include "hot/core/stats.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot::experiments {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MeshRun finish_run(OptimizeResult&& r, std::chrono::steady_clock::time_point t0) {
  MeshRun run;
  run.mesh = std::move(r.mesh);
  orient_positively(run.mesh);
  run.neighbors = std::move(r.neighbors);
  run.iterations = r.history.empty() ? 0 : r.history.back().iteration;  // outer iterations
  run.stop_reason = describe_stop(r);
  run.seconds = seconds_since(t0);
  return run;
}
}  // namespace

std::unique_ptr<Domain> l_shape_domain() { return make_domain("lshape"); }

MeshRun baseline_mesh(const Domain& domain, const std::vector<double>& points, const std::string& method,
                      int iterations, const Options& options) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizeOptions o;
  o.method = parse_method(method);
  o.iterations = iterations;
  o.mix = StarMix::single(1);
  o.stop = options.stop;
  return finish_run(optimize_mesh(domain, points, std::vector<double>(points.size() / size_t(domain.dim()), 0.0), o),
                    t0);
}

MeshRun hot_mesh(const Domain& domain, const Mesh& start, const StarMix& mix, Variables variables, int iterations,
                 const Options& options) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizeOptions o;
  o.method = Method::hot;
  o.init_iterations = 0;
  o.relative_tolerance = 1e-7;  // the experiments' rule: per-iteration relative decrease
  o.window = 1;
  o.iterations = iterations;
  o.variables = variables;
  o.mix = mix;
  o.stop = options.stop;
  std::vector<double> w = start.weights;
  if (w.empty()) w.assign(size_t(start.num_vertices()), 0.0);
  return finish_run(optimize_mesh(domain, start.positions, w, o), t0);
}

DualQuality dual_quality(const Mesh& mesh) {
  const MeshStats st = mesh_stats(mesh);
  DualQuality q;
  q.min_dual_edge = st.min_dual_edge;
  q.negative_dual_edges = st.negative_dual_edges;
  q.outcentered = st.outcentered;
  q.hidden = st.hidden_vertices;
  const Complex cx = build_complex(mesh);
  double total = 0;
  for (int e = 0; e < cx.count(1); ++e) {
    const int* v = cx.cells[1].data() + 2 * size_t(e);
    double l2 = 0;
    for (int c = 0; c < mesh.ambient_dim; ++c) l2 += std::pow(mesh.point(v[1])[c] - mesh.point(v[0])[c], 2);
    total += std::sqrt(l2);
  }
  q.mean_edge = cx.count(1) ? total / cx.count(1) : 0;
  return q;
}

// ---- Laplace -----------------------------------------------------------------------------------------

double fig7_boundary_data(double u, double v) { return (u * u + v * v) * std::sin(u) * std::cos(v); }

HarmonicDisk::HarmonicDisk(const std::function<double(double, double)>& g, int samples) {
  const int N = std::max(samples, 8);
  std::vector<double> values(static_cast<size_t>(N));
  for (int j = 0; j < N; ++j) {
    const double t = 2 * std::numbers::pi * j / N;
    values[size_t(j)] = g(std::cos(t), std::sin(t));
  }
  const int terms = N / 2;  // beyond N/2 the trapezoidal rule aliases
  c_.assign(size_t(terms), {0, 0});
  for (int n = 0; n < terms; ++n) {
    std::complex<double> acc = 0;
    for (int j = 0; j < N; ++j) {
      const double t = 2 * std::numbers::pi * double((long(n) * j) % N) / N;
      acc += values[size_t(j)] * std::complex<double>(std::cos(t), -std::sin(t));
    }
    c_[size_t(n)] = acc * ((n == 0 ? 1.0 : 2.0) / N);
  }
  // Drop the tail below rounding (keeps the Horner evaluation short).
  double largest = 0;
  for (const auto& c : c_) largest = std::max(largest, std::abs(c));
  while (c_.size() > 1 && std::abs(c_.back()) < 1e-16 * largest) c_.pop_back();
}

double HarmonicDisk::operator()(double x, double y) const {
  const std::complex<double> z(x, y);
  std::complex<double> acc = 0;
  for (size_t n = c_.size(); n-- > 0;) acc = acc * z + c_[n];
  return acc.real();
}

LaplaceError laplace_disk_error(const Mesh& mesh, const std::function<double(double, double)>& g,
                                const HarmonicDisk& exact) {
  const Complex cx = build_complex(mesh);
  const PrimalDual geom = primal_dual_geometry(mesh, cx);
  const int n = mesh.num_vertices();
  std::vector<double> gv(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) gv[size_t(i)] = g(mesh.point(i)[0], mesh.point(i)[1]);
  const PoissonSolution sol = solve_poisson_primal(mesh, cx, geom, {}, gv);
  std::vector<double> mass(size_t(n), 0.0);
  for (int t = 0; t < mesh.num_simplices(); ++t)
    for (int a = 0; a < 3; ++a) mass[size_t(mesh.simplex(t)[a])] += std::abs(geom.primal_volume[2][size_t(t)]) / 3;
  LaplaceError e;
  double s2 = 0, s2_star = 0;
  for (int i = 0; i < n; ++i) {
    if (mass[size_t(i)] <= 0) continue;  // hidden vertex
    const double err = sol.u(i) - exact(mesh.point(i)[0], mesh.point(i)[1]);
    s2 += mass[size_t(i)] * err * err;
    s2_star += std::abs(geom.dual_volume[0][size_t(i)]) * err * err;
    e.linf = std::max(e.linf, std::abs(err));
  }
  e.l2 = std::sqrt(s2);
  e.l2_star0 = std::sqrt(s2_star);
  e.unknowns = sol.info.unknowns;
  e.negative_star1 = sol.info.negative_stars;
  e.spd = sol.info.spd;
  e.residual = sol.info.relative_residual;
  if (!sol.info.success) e.l2 = e.l2_star0 = e.linf = kNaN;
  return e;
}

// ---- condition numbers -------------------------------------------------------------------------------

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// kappa(D^{-1/2} A D^{-1/2}); NaN when some mass is not positive.
double scaled_condition(const SpMat& A, const std::vector<double>& mass) {
  Eigen::VectorXd s(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    if (!(mass[size_t(i)] > 0)) return kNaN;
    s(i) = 1 / std::sqrt(mass[size_t(i)]);
  }
  const SpMat B = s.asDiagonal() * A * s.asDiagonal();
  return condition_number(B).kappa;
}

}  // namespace

ConditionVariants laplacian_conditions(const Mesh& mesh) {
  ConditionVariants out;
  const Complex cx = build_complex(mesh);
  const PrimalDual geom = primal_dual_geometry(mesh, cx);
  {
    const DirichletSystem sys = primal_dirichlet_system(mesh, cx, geom, {}, {});
    const ConditionNumber c = condition_number(sys.A);
    out.primal = c.kappa;
    out.primal_indefinite = c.indefinite;
    std::vector<double> mass;
    for (int v : sys.unknowns) mass.push_back(geom.dual_volume[0][size_t(v)]);
    out.primal_mass = scaled_condition(sys.A, mass);
  }
  const int m = mesh.num_simplices();
  std::vector<double> area(static_cast<size_t>(m));
  for (int t = 0; t < m; ++t) area[size_t(t)] = std::abs(geom.primal_volume[2][size_t(t)]);
  try {
    const DirichletSystem sys = dual_dirichlet_system(mesh, cx, geom, {}, {});
    const ConditionNumber c = condition_number(sys.A);
    out.dual_ghost = c.kappa;
    out.dual_indefinite = c.indefinite;
    std::vector<double> mass;
    for (int t : sys.unknowns) mass.push_back(area[size_t(t)]);
    out.dual_ghost_mass = scaled_condition(sys.A, mass);
  } catch (const GeometryError&) {
    out.dual_ghost = out.dual_ghost_mass = kNaN;
  }
  // Interior dual edges only; triangles with an edge on the boundary are the Dirichlet nodes.
  std::vector<char> fixed(size_t(m), 0);
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < 3; ++a)
      if (cx.neighbors[size_t(3 * t + a)] < 0) fixed[size_t(t)] = 1;
  std::vector<int> index(size_t(m), -1), unknowns;
  for (int t = 0; t < m; ++t)
    if (!fixed[size_t(t)]) {
      index[size_t(t)] = int(unknowns.size());
      unknowns.push_back(t);
    }
  // For each triangle edge slot: the global edge id (top_cells[1]) and the neighbour across it.
  // Local edge e of kEdgeVertices2 is opposite local vertex 2 - e (edges 01, 02, 12 are opposite 2, 1, 0).
  std::vector<Eigen::Triplet<double>> trip;
  bool zero_length = false;
  for (int t = 0; t < m; ++t) {
    if (fixed[size_t(t)]) continue;
    for (int e = 0; e < 3; ++e) {
      const int edge = cx.top_cells[1][size_t(3 * t + e)];
      const int nb = cx.neighbors[size_t(3 * t + (2 - e))];
      const double dual = geom.dual_volume[1][size_t(edge)];
      if (std::abs(dual) < 1e-14) {
        zero_length = true;
        continue;
      }
      const double c = geom.primal_volume[1][size_t(edge)] / dual;
      trip.emplace_back(index[size_t(t)], index[size_t(t)], c);
      if (nb >= 0 && index[size_t(nb)] >= 0) trip.emplace_back(index[size_t(t)], index[size_t(nb)], -c);
    }
  }
  if (zero_length || unknowns.empty()) {
    out.dual_interior = out.dual_interior_mass = kNaN;
  } else {
    SpMat A(long(unknowns.size()), long(unknowns.size()));
    A.setFromTriplets(trip.begin(), trip.end());
    out.dual_interior = condition_number(A).kappa;
    std::vector<double> mass;
    for (int t : unknowns) mass.push_back(area[size_t(t)]);
    out.dual_interior_mass = scaled_condition(A, mass);
  }
  return out;
}

}  // namespace hot::experiments
