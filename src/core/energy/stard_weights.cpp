#include "hot/core/stard_weights.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "../geometry/flag_geometry.hpp"
#include "../mesh/vertex_incidence.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {

// For each top simplex: |T| (signed), and the affine map w_T -> c_T(w) - b_T = r_T + J_T w_T, stored as
// r (d values) and J (d x (d+1), column a = dc/dw_a), in the simplex's own (2D local frame for surfaces)
// coordinates. The quadratic is sum_T |T| |r_T + J_T w_T|^2.
struct Affine {
  double volume;
  double r[3];
  double J[3][4];
};

template <int D>
bool affine_of(const double* pts, Affine& out) {
  detail::SimplexFlags<D> f;
  const double zero[4] = {0, 0, 0, 0};
  if (!f.compute(pts, zero)) return false;
  out.volume = D == 2 ? 0.5 * f.det : f.det / 6;
  // barycentre relative to x_0
  detail::Vec<D> b{};
  for (int a = 1; a <= D; ++a) b += (1.0 / (D + 1)) * f.P[size_t(a)];
  for (int i = 0; i < D; ++i) {
    out.r[i] = f.c[i] - b[i];
    double sum = 0;
    for (int a = 1; a <= D; ++a) {
      out.J[i][a] = -0.5 * f.Ainv[size_t(a - 1)][i];
      sum += f.Ainv[size_t(a - 1)][i];
    }
    out.J[i][0] = 0.5 * sum;
  }
  return true;
}

std::vector<Affine> affine_maps(const Mesh& mesh) {
  const int d = mesh.dim, amb = mesh.ambient_dim, s = d + 1, m = mesh.num_simplices();
  std::vector<Affine> maps(static_cast<size_t>(m));
  std::vector<char> ok(static_cast<size_t>(m), 1);
  tbb::parallel_for(0, m, [&](int t) {
    double pts[12];
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(v[a]), amb, pts + a * amb);
    Affine& A = maps[size_t(t)];
    if (d == 3) {
      ok[size_t(t)] = affine_of<3>(pts, A);
    } else if (amb == 2) {
      ok[size_t(t)] = affine_of<2>(pts, A);
    } else {
      detail::TriangleFrame frame;
      ok[size_t(t)] = frame.compute(pts) && affine_of<2>(frame.local.data(), A);
      A.volume = std::abs(A.volume);
    }
  });
  for (int t = 0; t < m; ++t)
    if (!ok[size_t(t)]) throw GeometryError("*d weights: simplex " + std::to_string(t) + " is degenerate");
  return maps;
}

double stard_energy(const Mesh& mesh) {
  EnergyOptions opt;
  opt.grad_positions = opt.grad_weights = false;
  return hot22_energy(mesh, StarMix::single(mesh.dim), opt).energy;
}

}  // namespace

namespace {

// The connected components of the mesh's vertices (comp: a representative vertex, -1 for an unreferenced
// vertex) and the vertices whose weight the solve does not change (pinned: the first vertex of every
// component, and the unreferenced ones).
struct Components {
  std::vector<int> comp;
  std::vector<char> pinned;
};

Components pin_one_vertex_per_component(const Mesh& mesh) {
  const int s = mesh.dim + 1, n = mesh.num_vertices(), m = mesh.num_simplices();
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  };
  std::vector<char> used(size_t(n), 0);
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) {
      used[size_t(v[a])] = 1;
      parent[size_t(find(v[a]))] = find(v[0]);
    }
  }
  std::vector<int> comp(size_t(n), -1);
  std::vector<char> pinned(size_t(n), 0), component_pinned(size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    if (!used[size_t(i)]) {
      pinned[size_t(i)] = 1;  // unreferenced: keeps its weight
      continue;
    }
    comp[size_t(i)] = find(i);
    if (!component_pinned[size_t(comp[size_t(i)])]) {
      component_pinned[size_t(comp[size_t(i)])] = 1;
      pinned[size_t(i)] = 1;
    }
  }
  return {std::move(comp), std::move(pinned)};
}

// The number of entries of every row of K: the distinct unpinned vertices of the row's simplices (1, the
// unit diagonal, for a pinned row).
std::vector<int> row_sizes(const Mesh& mesh, const detail::VertexIncidence& inc, const std::vector<char>& pinned) {
  const int s = mesh.dim + 1, n = mesh.num_vertices();
  std::vector<int> row_size(size_t(n), 1);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 512), [&](const tbb::blocked_range<int>& range) {
    std::vector<int> cols;
    for (int i = range.begin(); i < range.end(); ++i) {
      if (pinned[size_t(i)]) continue;
      cols.clear();
      for (int j = inc.offset[size_t(i)]; j < inc.offset[size_t(i) + 1]; ++j) {
        const int* v = mesh.simplex(inc.entry[size_t(j)] / s);
        for (int b = 0; b < s; ++b)
          if (!pinned[size_t(v[b])]) cols.push_back(v[b]);
      }
      std::sort(cols.begin(), cols.end());
      row_size[size_t(i)] = int(std::unique(cols.begin(), cols.end()) - cols.begin());
    }
  });
  return row_size;
}

// Row-wise assembly straight into compressed storage (K is symmetric, so its CSR arrays are its CSC
// arrays): every row gathers the contributions of its vertex's simplices in simplex order — parallel over
// rows and deterministic, without a triplet list to sort. rhs = -g.
Eigen::SparseMatrix<double> assemble_normal_equations(const Mesh& mesh, const std::vector<Affine>& maps,
                                                      const std::vector<char>& pinned, Eigen::VectorXd& rhs) {
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  const detail::VertexIncidence inc(mesh);
  rhs = Eigen::VectorXd::Zero(n);
  const std::vector<int> row_size = row_sizes(mesh, inc, pinned);
  Eigen::SparseMatrix<double> Kr(n, n);
  {
    long nnz = 0;
    for (int c : row_size) nnz += c;
    Kr.resizeNonZeros(Eigen::Index(nnz));
    int* outer = Kr.outerIndexPtr();
    outer[0] = 0;
    for (int i = 0; i < n; ++i) outer[i + 1] = outer[i] + row_size[size_t(i)];
  }
  int* outer = Kr.outerIndexPtr();
  int* inner = Kr.innerIndexPtr();
  double* value = Kr.valuePtr();
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 512), [&](const tbb::blocked_range<int>& range) {
    std::vector<std::pair<int, double>> entries;
    for (int i = range.begin(); i < range.end(); ++i) {
      if (pinned[size_t(i)]) {
        inner[outer[i]] = i;
        value[outer[i]] = 1.0;
        continue;
      }
      entries.clear();
      double r = 0;
      for (int j = inc.offset[size_t(i)]; j < inc.offset[size_t(i) + 1]; ++j) {
        const int t = inc.entry[size_t(j)] / s, a = inc.entry[size_t(j)] % s;
        const Affine& A = maps[size_t(t)];
        const int* v = mesh.simplex(t);
        double ra = 0;
        for (int c = 0; c < d; ++c) ra += A.J[c][a] * A.r[c];
        r -= A.volume * ra;
        for (int b = 0; b < s; ++b) {
          if (pinned[size_t(v[b])]) continue;
          double k = 0;
          for (int c = 0; c < d; ++c) k += A.J[c][a] * A.J[c][b];
          entries.emplace_back(v[b], A.volume * k);
        }
      }
      rhs(i) = r;
      std::stable_sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      int pos = outer[i] - 1;
      for (size_t e = 0; e < entries.size(); ++e) {
        if (e == 0 || entries[e].first != entries[e - 1].first) {
          ++pos;
          inner[pos] = entries[e].first;
          value[pos] = 0;
        }
        value[pos] += entries[e].second;
      }
    }
  });
  return Kr;
}

// K w = rhs by the chosen solver.
Eigen::VectorXd solve_normal_equations(const Mesh& mesh, const Eigen::SparseMatrix<double>& Kr,
                                       const Eigen::VectorXd& rhs, const std::vector<char>& pinned,
                                       SparseSolver solver) {
  const int n = mesh.num_vertices();
  Eigen::VectorXd w;
  if (solver == SparseSolver::conjugate_gradient) {
    // Warm start from the input weights (pinned entries 0), Jacobi preconditioner.
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(1e-13);
    cg.setMaxIterations(20 * n + 100);
    cg.compute(Kr);
    Eigen::VectorXd guess = Eigen::VectorXd::Zero(n);
    if (!mesh.weights.empty())
      for (int i = 0; i < n; ++i) guess(i) = pinned[size_t(i)] ? 0.0 : mesh.weights[size_t(i)];
    w = cg.solveWithGuess(rhs, guess);
    if (cg.info() != Eigen::Success)
      throw GeometryError("*d weights: conjugate gradients did not converge (relative residual " +
                          std::to_string(cg.error()) + "); try the CHOLMOD solver");
  } else if (solver == SparseSolver::cholmod) {
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> chol(Kr);
    if (chol.info() != Eigen::Success) throw GeometryError("*d weights: the system is not positive definite (CHOLMOD)");
    w = chol.solve(rhs);
  } else {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Kr);
    if (ldlt.info() != Eigen::Success) throw GeometryError("*d weights: factorisation failed (Eigen LDLT)");
    w = ldlt.solve(rhs);
  }
  return w;
}

// Gauge: per component, shift so that the mean equals the input's mean on that component.
std::vector<double> restore_component_means(const Mesh& mesh, const std::vector<int>& comp, const Eigen::VectorXd& w) {
  const int n = mesh.num_vertices();
  std::vector<double> in_sum(size_t(n), 0.0), out_sum(size_t(n), 0.0), count(size_t(n), 0.0);
  for (int i = 0; i < n; ++i) {
    const int c = comp[size_t(i)];
    if (c < 0) continue;
    in_sum[size_t(c)] += mesh.weights.empty() ? 0.0 : mesh.weights[size_t(i)];
    out_sum[size_t(c)] += w(i);
    count[size_t(c)] += 1;
  }
  std::vector<double> weights(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int c = comp[size_t(i)];
    weights[size_t(i)] = c < 0 ? (mesh.weights.empty() ? 0.0 : mesh.weights[size_t(i)])
                               : w(i) + (in_sum[size_t(c)] - out_sum[size_t(c)]) / count[size_t(c)];
  }
  return weights;
}

}  // namespace

StarDResult stard_weights_global(const Mesh& mesh, SparseSolver solver) {
  StarDResult res;
  res.energy_before = stard_energy(mesh);
  const std::vector<Affine> maps = affine_maps(mesh);
  // Normal equations  K w = -g,  K = sum_T |T| J^T J,  g = sum_T |T| J^T r.  K 1 = 0 on every connected
  // component (a constant added to all weights does not move any circumcentre): pin the first vertex of
  // each component to 0 (drop its row and column, unit diagonal), solve, then restore the mean below.
  const Components components = pin_one_vertex_per_component(mesh);
  Eigen::VectorXd rhs;
  const Eigen::SparseMatrix<double> Kr = assemble_normal_equations(mesh, maps, components.pinned, rhs);
  const Eigen::VectorXd w = solve_normal_equations(mesh, Kr, rhs, components.pinned, solver);
  res.weights = restore_component_means(mesh, components.comp, w);
  Mesh out = mesh;
  out.weights = res.weights;
  res.energy_after = stard_energy(out);
  return res;
}

StarDResult stard_weights_local(const Mesh& mesh, int iterations, double tolerance,
                                const std::function<bool(int sweeps, double energy)>& progress) {
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices(), m = mesh.num_simplices();
  StarDResult res;
  res.energy_before = stard_energy(mesh);
  const std::vector<Affine> maps = affine_maps(mesh);
  std::vector<double> w = mesh.weights.empty() ? std::vector<double>(size_t(n), 0.0) : mesh.weights;
  // diagonal a_i = sum_T |T| |J_T[:, i]|^2: E(w_i) = a_i w_i^2 + ..., so w_i* = w_i - g_i / (2 a_i)
  std::vector<double> diag(size_t(n), 0.0);
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < s; ++a) {
      double k = 0;
      for (int i = 0; i < d; ++i) k += maps[size_t(t)].J[i][a] * maps[size_t(t)].J[i][a];
      diag[size_t(mesh.simplex(t)[a])] += maps[size_t(t)].volume * k;
    }
  double prev = res.energy_before;
  Mesh cur = mesh;
  for (int it = 0; it < iterations; ++it) {
    std::vector<double> g(size_t(n), 0.0);
    double energy = 0;
    for (int t = 0; t < m; ++t) {
      const Affine& A = maps[size_t(t)];
      const int* v = mesh.simplex(t);
      double e[3];
      for (int i = 0; i < d; ++i) {
        e[i] = A.r[i];
        for (int a = 0; a < s; ++a) e[i] += A.J[i][a] * w[size_t(v[a])];
      }
      for (int i = 0; i < d; ++i) energy += A.volume * e[i] * e[i];
      for (int a = 0; a < s; ++a) {
        double ga = 0;
        for (int i = 0; i < d; ++i) ga += A.J[i][a] * e[i];
        g[size_t(v[a])] += 2 * A.volume * ga;
      }
    }
    (void)energy;
    for (int i = 0; i < n; ++i)
      if (diag[size_t(i)] > 0) w[size_t(i)] -= g[size_t(i)] / (4 * diag[size_t(i)]);  // half-way to w_i*
    res.iterations = it + 1;
    cur.weights = w;
    const double now = stard_energy(cur);
    if (std::abs(prev - now) <= tolerance * std::abs(prev)) {
      prev = now;
      break;
    }
    prev = now;
    if (progress && !progress(res.iterations, now)) {
      res.stopped = true;
      break;
    }
  }
  res.weights = std::move(w);
  res.energy_after = prev;
  return res;
}

}  // namespace hot
