// Signed primal and dual volumes of every k-simplex from the flag decomposition, and diagonal Hodge stars.
#include <tbb/parallel_for.h>

#include <cmath>
#include <sstream>

#include "flag_geometry.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"

namespace hot {

namespace {

// Per top simplex: the contributions of its flags to the dual volumes of its sub-simplices,
// in local order (vertices, edges, faces). A flag (d, h(, H)) contributes
//   to its vertex: d h / 2 (2D) or d h H / 6 (3D); to its edge: h / 2 ... see below.
struct LocalDual {
  double vertex[4]{}, edge[6]{}, face[4]{};
  double center[3]{};
  double bary[4]{};  // barycentric coordinates of the circumcentre
  double volume = 0;
};

template <int D>
void local_dual(const detail::SimplexFlags<D>& f, LocalDual& out) {
  // c - x_0 = sum_b mu_b P_b, i.e. mu = A^{-T} c: mu_b = (column b of A^{-1}) . c
  double sum = 0;
  for (int b = 1; b <= D; ++b) {
    out.bary[b] = dot(f.Ainv[size_t(b - 1)], f.c);
    sum += out.bary[b];
  }
  out.bary[0] = 1 - sum;
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) {
      const auto& g = f.eh[size_t(e)];
      const double dp = f.dp[size_t(e)], dq = f.L[size_t(e)] - dp;
      out.edge[e] += g.h;                 // dual edge piece [c_e, c_T]
      out.vertex[g.p] += 0.5 * dp * g.h;  // triangles [x_p, c_e, c_T]
      out.vertex[g.q] += 0.5 * dq * g.h;
    }
    out.volume = 0.5 * f.det;
  } else {
    for (int a = 0; a < 4; ++a) {
      const double H = f.fh[size_t(a)].H;
      out.face[a] += H;  // dual edge piece [c_F, c_T]
      for (int s = 0; s < 3; ++s) {
        const auto& g = f.eh[size_t(3 * a + s)];
        const double dp = f.dp[size_t(g.edge)], dq = f.L[size_t(g.edge)] - dp;
        out.edge[g.edge] += 0.5 * g.h * H;    // triangle [c_e, c_F, c_T]
        out.vertex[g.p] += dp * g.h * H / 6;  // tetrahedra [x_p, c_e, c_F, c_T]
        out.vertex[g.q] += dq * g.h * H / 6;
      }
    }
    out.volume = f.det / 6;
  }
}

bool simplex_local_dual(int dim, int amb, const double* pts, const double* w, LocalDual& out) {
  return detail::visit_flags(dim, amb, pts, w,
                             [&]<int D>(const detail::SimplexFlags<D>& f, const detail::TriangleFrame* frame) {
                               local_dual<D>(f, out);
                               detail::flag_center(f, frame, pts, out.center);
                             });
}

}  // namespace

PrimalDual primal_dual_geometry(const Mesh& mesh, const Complex& cx) {
  const int d = mesh.dim, amb = mesh.ambient_dim, s = d + 1, m = mesh.num_simplices();
  PrimalDual g;
  g.dim = d;
  g.ambient_dim = amb;
  std::vector<LocalDual> local(static_cast<size_t>(m));
  std::vector<char> ok(static_cast<size_t>(m), 1);
  tbb::parallel_for(0, m, [&](int t) {
    double pts[12], w[4];
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) {
      std::copy_n(mesh.point(v[a]), amb, pts + a * amb);
      w[a] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
    }
    ok[size_t(t)] = simplex_local_dual(d, amb, pts, w, local[size_t(t)]);
  });
  for (int t = 0; t < m; ++t)
    if (!ok[size_t(t)]) {
      std::ostringstream msg;
      msg << "simplex " << t << " is degenerate: its weighted circumcentre is undefined";
      throw GeometryError(msg.str());
    }
  for (int k = 0; k <= d; ++k) {
    g.primal_volume[k].assign(size_t(cx.count(k)), 0.0);
    g.dual_volume[k].assign(size_t(cx.count(k)), 0.0);
  }
  g.circumcenters.resize(size_t(m) * size_t(amb));
  g.circumcenter_barycentric.resize(size_t(m) * size_t(s));
  const int ne = d == 2 ? 3 : 6;
  // Sequential accumulation in simplex order: deterministic.
  for (int t = 0; t < m; ++t) {
    const LocalDual& L = local[size_t(t)];
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) g.dual_volume[0][size_t(v[a])] += L.vertex[a];
    for (int e = 0; e < ne; ++e) g.dual_volume[1][size_t(cx.top_cells[1][size_t(ne * t + e)])] += L.edge[e];
    if (d == 3)
      for (int a = 0; a < 4; ++a) g.dual_volume[2][size_t(cx.top_cells[2][size_t(4 * t + a)])] += L.face[a];
    g.dual_volume[d][size_t(t)] = 1.0;
    std::copy_n(L.center, amb, g.circumcenters.begin() + size_t(t) * size_t(amb));
    std::copy_n(L.bary, s, g.circumcenter_barycentric.begin() + size_t(t) * size_t(s));
  }
  // primal volumes
  for (int k = 0; k <= d; ++k) {
    const int nk = cx.count(k);
    double pts[12];
    for (int id = 0; id < nk; ++id) {
      if (k == 0) {
        g.primal_volume[0][size_t(id)] = 1.0;
        continue;
      }
      const int* v = cx.cells[k].data() + size_t(k + 1) * size_t(id);
      for (int a = 0; a <= k; ++a) std::copy_n(mesh.point(v[a]), amb, pts + a * amb);
      g.primal_volume[k][size_t(id)] = (k == d && amb == d) ? signed_volume(d, pts) : simplex_volume(amb, k, pts);
    }
  }
  for (double v : g.primal_volume[d]) g.volume += v;
  return g;
}

Eigen::VectorXd hodge_star_diagonal(const PrimalDual& g, int k) {
  if (k < 0 || k > g.dim) throw Error("no Hodge star *" + std::to_string(k) + " in dimension " + std::to_string(g.dim));
  const auto& p = g.primal_volume[k];
  const auto& q = g.dual_volume[k];
  Eigen::VectorXd star(Eigen::Index(p.size()));
  for (size_t i = 0; i < p.size(); ++i) star(Eigen::Index(i)) = q[i] / p[i];
  return star;
}

Eigen::SparseMatrix<double> hodge_star(const PrimalDual& g, int k) {
  const Eigen::VectorXd diag = hodge_star_diagonal(g, k);
  Eigen::SparseMatrix<double> S(diag.size(), diag.size());
  S.reserve(Eigen::VectorXi::Ones(diag.size()));
  for (Eigen::Index i = 0; i < diag.size(); ++i) S.insert(i, i) = diag(i);
  S.makeCompressed();
  return S;
}

Eigen::VectorXd weighted_cotan_star1(const Mesh& mesh, const Complex& cx) {
  if (mesh.dim != 2) throw Error("the weighted cotan formula is for triangle meshes");
  const int amb = mesh.ambient_dim;
  Eigen::VectorXd star = Eigen::VectorXd::Zero(cx.count(1));
  auto vec = [&](int from, int to, double* out) {
    for (int c = 0; c < 3; ++c) out[c] = c < amb ? mesh.point(to)[c] - mesh.point(from)[c] : 0.0;
  };
  auto cot_at = [&](int apex, int a, int b) {  // cotangent of the angle at `apex` in triangle (apex, a, b)
    double u[3], v[3];
    vec(apex, a, u);
    vec(apex, b, v);
    const double dotp = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    const double cx_ = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2], cz = u[0] * v[1] - u[1] * v[0];
    return dotp / std::sqrt(cx_ * cx_ + cy * cy + cz * cz);
  };
  auto weight = [&](int i) { return mesh.weights.empty() ? 0.0 : mesh.weights[size_t(i)]; };
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    for (int e = 0; e < 3; ++e) {
      const int i = v[kEdgeVertices2[e][0]], j = v[kEdgeVertices2[e][1]],
                k = v[3 - kEdgeVertices2[e][0] - kEdgeVertices2[e][1]];
      double eij[3];
      vec(i, j, eij);
      const double l2 = eij[0] * eij[0] + eij[1] * eij[1] + eij[2] * eij[2];
      // (1/2) [cot a_k + (w_i - w_k) cot a_j / |e|^2 + (w_j - w_k) cot a_i / |e|^2]
      star(cx.top_cells[1][size_t(3 * t + e)]) +=
          0.5 * (cot_at(k, i, j) +
                 ((weight(i) - weight(k)) * cot_at(j, k, i) + (weight(j) - weight(k)) * cot_at(i, j, k)) / l2);
    }
  }
  return star;
}

}  // namespace hot

namespace hot {

namespace {
// First moments of the flag pieces of one simplex, added to its vertices' dual cells.
template <int D>
void flag_moments(const detail::SimplexFlags<D>& f, const double* x0, double* vol, double (*moment)[3]) {
  using V = detail::Vec<D>;
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) {
      const auto& g = f.eh[size_t(e)];
      const double L = f.L[size_t(e)], dp = f.dp[size_t(e)];
      const V ce = f.P[size_t(g.p)] + (dp / L) * (f.P[size_t(g.q)] - f.P[size_t(g.p)]);
      // triangles [x_p, c_e, c_T] (area dp h / 2) and [x_q, c_e, c_T] (area dq h / 2)
      const int ends[2] = {g.p, g.q};
      const double areas[2] = {0.5 * dp * g.h, 0.5 * (L - dp) * g.h};
      for (int side = 0; side < 2; ++side) {
        const int v = ends[side];
        const V cen = (1.0 / 3) * (f.P[size_t(v)] + ce + f.c);
        vol[v] += areas[side];
        for (int i = 0; i < D; ++i) moment[v][i] += areas[side] * (cen[i] + x0[i]);
      }
    }
  } else {
    for (int a = 0; a < 4; ++a) {
      const auto& face = f.fh[size_t(a)];
      const V cf = f.c - (face.s * face.H / face.M) * face.m;
      for (int s = 0; s < 3; ++s) {
        const auto& g = f.eh[size_t(3 * a + s)];
        const double L = f.L[size_t(g.edge)], dp = f.dp[size_t(g.edge)];
        const V ce = f.P[size_t(g.p)] + (dp / L) * (f.P[size_t(g.q)] - f.P[size_t(g.p)]);
        const int ends[2] = {g.p, g.q};
        const double vols[2] = {dp * g.h * face.H / 6, (L - dp) * g.h * face.H / 6};
        for (int side = 0; side < 2; ++side) {
          const int v = ends[side];
          const V cen = 0.25 * (f.P[size_t(v)] + ce + cf + f.c);
          vol[v] += vols[side];
          for (int i = 0; i < D; ++i) moment[v][i] += vols[side] * (cen[i] + x0[i]);
        }
      }
    }
  }
}
}  // namespace

void dual_cell_centroids(const Mesh& mesh, std::vector<double>& volume, std::vector<double>& centroid) {
  if (mesh.dim != mesh.ambient_dim) throw Error("dual_cell_centroids: only for planar and tetrahedral meshes");
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices(), m = mesh.num_simplices();
  volume.assign(size_t(n), 0.0);
  std::vector<double> moment(size_t(n) * size_t(d), 0.0);
  for (int t = 0; t < m; ++t) {
    double pts[12], w[4], vol[4] = {0, 0, 0, 0}, mom[4][3] = {};
    const int* v = mesh.simplex(t);
    detail::load_simplex(mesh, t, pts, w);
    const bool ok =
        detail::visit_flags(d, d, pts, w, [&]<int D>(const detail::SimplexFlags<D>& f, const detail::TriangleFrame*) {
          flag_moments<D>(f, pts, vol, mom);
        });
    if (!ok) throw GeometryError("simplex " + std::to_string(t) + " is degenerate");
    for (int a = 0; a < s; ++a) {
      volume[size_t(v[a])] += vol[a];
      for (int i = 0; i < d; ++i) moment[size_t(v[a]) * size_t(d) + size_t(i)] += mom[a][i];
    }
  }
  centroid.assign(size_t(n) * size_t(d), 0.0);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c)
      centroid[size_t(i) * size_t(d) + size_t(c)] =
          volume[size_t(i)] != 0 ? moment[size_t(i) * size_t(d) + size_t(c)] / volume[size_t(i)] : mesh.point(i)[c];
}

}  // namespace hot
