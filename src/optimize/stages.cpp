// The optimiser's stages (include/hot/optimize/stages.hpp): boundary handling of Section 4.1, step caps,
// fixed-point moves of the baselines, convergence tests.
#include "hot/optimize/stages.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "hot/core/energy.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/predicates.hpp"
#include "hot/core/sizing.hpp"

namespace hot::stages {

namespace {
// Whether vertex i is frozen (`frozen` empty: none is).
bool is_frozen(std::span<const char> frozen, int i) { return !frozen.empty() && frozen[size_t(i)]; }
}  // namespace

VertexInfo vertex_info(const RestrictedTriangulation& rt) {
  const Mesh& mesh = rt.mesh;
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  VertexInfo info;
  info.ghost = boundary_facet_masks(d, rt.neighbors);
  info.boundary_vertex.assign(size_t(n), 0);
  info.spacing.assign(size_t(n), std::numeric_limits<double>::infinity());
  info.reach.assign(size_t(n), 0.0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) {
      if (rt.neighbors[size_t(s * t + a)] < 0)
        for (int b = 0; b < s; ++b)
          if (b != a) info.boundary_vertex[size_t(v[b])] = 1;
      for (int b = a + 1; b < s; ++b) {
        const double l = std::sqrt(squared_distance(mesh.point(v[a]), mesh.point(v[b]), d));
        info.spacing[size_t(v[a])] = std::min(info.spacing[size_t(v[a])], l);
        info.spacing[size_t(v[b])] = std::min(info.spacing[size_t(v[b])], l);
        info.reach[size_t(v[a])] = std::max(info.reach[size_t(v[a])], l);
        info.reach[size_t(v[b])] = std::max(info.reach[size_t(v[b])], l);
      }
    }
  }
  return info;
}

Strata::Strata(const Domain& domain, std::span<const double> x, const VertexInfo& info, std::span<const char> frozen)
    : curves_(domain.dim(), domain.feature_curves()),
      interior_curves_(domain.interior_curve_length() > 0),
      interfaces_(domain.interface_area() > 0) {
  const int d = domain.dim(), n = int(x.size() / size_t(d));
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  double diag2 = 0;
  for (int c = 0; c < d; ++c) diag2 += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  kind_.assign(size_t(n), Stratum::interior);
  index_.assign(size_t(n), -1);
  memo_.assign(size_t(n), {});
  memo_next_.assign(size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    if (frozen[size_t(i)]) {
      kind_[size_t(i)] = Stratum::corner;
      continue;
    }
    const double* p = x.data() + size_t(i) * size_t(d);
    const double h = std::isfinite(info.spacing[size_t(i)]) ? info.spacing[size_t(i)] : 1e-3 * std::sqrt(diag2);
    const double tol2 = (kOnBoundary * h) * (kOnBoundary * h);
    const double far = domain.boundary_distance_lower_bound(p);
    if (far * far > tol2) continue;  // away from the boundary and its curves: interior
    double q[3], d2 = 0;
    // on a curve first: in 2D the curves are inside the domain, off the boundary
    const int curve = curves_.size() > 0 ? curves_.nearest(p, q, &d2, tol2) : -1;
    if (curve >= 0 && d2 <= tol2) {
      kind_[size_t(i)] = Stratum::curve;
      index_[size_t(i)] = curve;
      continue;
    }
    // on an interface between two volumes (3D): a patch vertex of it
    const int interface = interfaces_ ? domain.nearest_interface(p, tol2, q) : -1;
    if (interface >= 0) {
      kind_[size_t(i)] = Stratum::patch;
      index_[size_t(i)] = interface;
      continue;
    }
    const int patch = domain.project_to_boundary_patch(p, q);
    if (squared_distance(p, q, d) > tol2) continue;
    kind_[size_t(i)] = Stratum::patch;
    index_[size_t(i)] = patch;
  }
}

int Strata::count(Stratum s) const { return int(std::count(kind_.begin(), kind_.end(), s)); }

void Strata::project(const Domain& domain, int i, const double* p, double* q, bool assign) {
  const int d = domain.dim();
  const Stratum k = kind(i);
  if (k == Stratum::corner) return void(std::copy_n(p, d, q));
  // the same stratum and point as one of the last two projections: its answer
  std::array<Projection, 2>* memo = size_t(i) < memo_.size() ? &memo_[size_t(i)] : nullptr;
  const Projection* known = nullptr;
  if (memo)
    for (const Projection& m : *memo)
      if (m.kind == k && m.index == index_[size_t(i)] && std::equal(p, p + d, m.p)) known = &m;
  int patch = -1;
  if (known) {
    std::copy_n(known->q, d, q);
    patch = known->patch;
  } else {
    switch (k) {
      case Stratum::curve: curves_.project(index_[size_t(i)], p, q); break;
      case Stratum::patch: {
        const Projection* near = nullptr;  // the latest projection onto the same patch
        if (memo)
          for (int slot : {memo_next_[size_t(i)] ^ 1, int(memo_next_[size_t(i)])}) {
            const Projection& m = (*memo)[size_t(slot)];
            if (!near && m.kind == k && m.index == index_[size_t(i)]) near = &m;
          }
        if (near)
          domain.project_to_patch_from(index_[size_t(i)], p, near->q, q);
        else
          domain.project_to_patch(index_[size_t(i)], p, q);
        break;
      }
      default: patch = domain.project_to_boundary_patch(p, q); break;
    }
    if (memo) {
      Projection& m = (*memo)[size_t(memo_next_[size_t(i)])];
      memo_next_[size_t(i)] ^= 1;
      m.kind = k, m.index = index_[size_t(i)], m.patch = patch;
      std::copy_n(p, d, m.p);
      std::copy_n(q, d, m.q);
    }
  }
  if (k == Stratum::interior && assign && !kind_.empty()) kind_[size_t(i)] = Stratum::patch, index_[size_t(i)] = patch;
}

int Strata::join_interface(const Domain& domain, int i, const double* p, double spacing) {
  if (!interfaces_ || kind(i) != Stratum::interior || kind_.empty() || !std::isfinite(spacing)) return -1;
  double q[3];
  const int patch = domain.nearest_interface(p, (kJoinCurve * spacing) * (kJoinCurve * spacing), q);
  if (patch < 0) return -1;
  kind_[size_t(i)] = Stratum::patch;
  index_[size_t(i)] = patch;
  return patch;
}

int Strata::join_curve(int i, const double* p, double spacing) {
  const bool may_join =
      kind(i) == Stratum::patch || (interior_curves_ && kind(i) == Stratum::interior && !kind_.empty());
  if (!may_join || curves_.size() == 0 || !std::isfinite(spacing)) return -1;
  double q[3], d2 = 0;
  const double join2 = (kJoinCurve * spacing) * (kJoinCurve * spacing);
  const int c = curves_.nearest(p, q, &d2, join2);
  if (c < 0 || d2 >= join2) return -1;
  kind_[size_t(i)] = Stratum::curve;
  index_[size_t(i)] = c;
  return c;
}

namespace {
// Projection of vertex i's point p onto its stratum, or onto the boundary without strata.
void project_vertex(const Domain& domain, Strata* strata, int i, const double* p, double* q, bool assign) {
  if (strata)
    strata->project(domain, i, p, q, assign);
  else
    domain.project_to_boundary(p, q);
}
}  // namespace

int reproject(const Domain& domain, const RestrictedTriangulation& rt, const VertexInfo& info, std::vector<double>& x,
              std::span<const char> frozen, Strata* strata) {
  const Mesh& mesh = rt.mesh;
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  std::vector<char> project(size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    // curve and patch vertices are always put back onto their stratum (below)
    if (strata && (strata->kind(i) == Stratum::curve || strata->kind(i) == Stratum::patch)) project[size_t(i)] = 1;
    if (rt.on_hull[size_t(i)]) project[size_t(i)] = 1;  // (a) unbounded power cell
    // (a') on the boundary of the restricted mesh (holes, non-convex parts): boundary vertices lie on the
    // boundary of the domain
    if (info.boundary_vertex[size_t(i)]) project[size_t(i)] = 1;
    if (!project[size_t(i)] && !domain.contains(x.data() + size_t(i) * size_t(d)))
      project[size_t(i)] = 1;  // (b) outside
  }
  // (c) can move only the vertices not decided yet and near the boundary: a simplex with none of them is not
  // asked (the domain's tests have no side effect; project[] only grows)
  std::vector<char> near(size_t(n), 0);
  for (int i = 0; i < n; ++i)
    near[size_t(i)] = !project[size_t(i)] && domain.boundary_distance_lower_bound(x.data() + size_t(i) * size_t(d)) <
                                                 0.5 * info.spacing[size_t(i)];
  Mesh current = mesh;
  current.positions = x;
  const std::vector<double> centers = weighted_circumcenters(current);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    if (std::none_of(v, v + s, [&](int a) { return near[size_t(a)]; })) continue;
    double b[3] = {0, 0, 0};
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < d; ++c) b[c] += x[size_t(v[a]) * size_t(d) + size_t(c)] / s;
    const double* cc = centers.data() + size_t(t) * size_t(d);
    // (c), for the vertices of the simplex that are near the boundary (closer than half their shortest
    // edge): a vertex deep inside is not pulled across the mesh by one bad boundary simplex.
    if (!domain.contains(b) || !std::isfinite(cc[0]) || !domain.contains(cc))
      for (int a = 0; a < s; ++a) {
        const double* p = x.data() + size_t(v[a]) * size_t(d);
        const double h = info.spacing[size_t(v[a])];
        if (project[size_t(v[a])] || domain.boundary_distance_lower_bound(p) >= 0.5 * h) continue;  // decided already
        double q[3];
        domain.project_to_boundary(p, q);
        if (squared_distance(p, q, d) < 0.25 * h * h) project[size_t(v[a])] = 1;
      }
  }
  int moved = 0;
  for (int i = 0; i < n; ++i) {
    // curve and patch vertices are always on their stratum; patch vertices near a curve join it
    if (strata && (strata->kind(i) == Stratum::patch || strata->kind(i) == Stratum::interior) &&
        !is_frozen(frozen, i)) {
      strata->join_curve(i, x.data() + size_t(i) * size_t(d), info.spacing[size_t(i)]);
      strata->join_interface(domain, i, x.data() + size_t(i) * size_t(d), info.spacing[size_t(i)]);
    }
    if (strata && (strata->kind(i) == Stratum::curve || strata->kind(i) == Stratum::patch)) project[size_t(i)] = 1;
    if (!project[size_t(i)] || is_frozen(frozen, i)) continue;
    double* p = x.data() + size_t(i) * size_t(d);
    double q[3];
    project_vertex(domain, strata, i, p, q, true);
    const double h = info.spacing[size_t(i)];
    const double tol2 = std::isfinite(h) ? (kOnBoundary * h) * (kOnBoundary * h) : 0.0;
    // Already on the boundary: left exactly as it is (a re-projection would only add round-off, and force a
    // needless connectivity update).
    if (squared_distance(p, q, d) <= tol2 && domain.contains(p)) continue;
    ++moved;
    std::copy_n(q, d, p);
  }
  return moved;
}

std::vector<char> vertices_on_boundary(const Domain& domain, std::span<const double> x, const VertexInfo& info,
                                       std::span<const char> frozen, Strata* strata) {
  const int d = domain.dim(), n = int(x.size() / size_t(d));
  std::vector<char> on(size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    const double h = info.spacing[size_t(i)];
    if (!std::isfinite(h) || is_frozen(frozen, i)) continue;
    if (strata && (strata->kind(i) == Stratum::curve || strata->kind(i) == Stratum::patch)) {
      on[size_t(i)] = 1;
      continue;
    }
    const double* p = x.data() + size_t(i) * size_t(d);
    if (domain.boundary_distance_lower_bound(p) > kOnBoundary * h) continue;  // away from the boundary
    double q[3];
    domain.project_to_boundary(p, q);
    on[size_t(i)] = squared_distance(p, q, d) <= (kOnBoundary * h) * (kOnBoundary * h);
    if (on[size_t(i)] && strata) strata->project(domain, i, p, q, true);  // becomes a patch vertex
  }
  return on;
}

void constrain_boundary_moves(const Domain& domain, std::span<const double> x, const VertexInfo& info,
                              std::span<const char> on_boundary, bool tangential, std::span<double> v, Strata* strata) {
  const int d = domain.dim(), n = int(x.size() / size_t(d));
  for (int i = 0; i < n; ++i) {
    if (!on_boundary[size_t(i)]) continue;
    const double* p = x.data() + size_t(i) * size_t(d);
    double len = 0;
    for (int c = 0; c < d; ++c) len += v[i * d + c] * v[i * d + c];
    len = std::sqrt(len);
    if (!(len > 0)) continue;
    const double tau = 1e-3 * info.spacing[size_t(i)] / len;
    double y[3], q[3];
    for (int c = 0; c < d; ++c) y[c] = p[c] + tau * v[i * d + c];
    const bool on_curve = strata && strata->kind(i) == Stratum::curve;
    if (domain.contains(y) && !tangential && !on_curve) continue;
    project_vertex(domain, strata, i, y, q, false);
    for (int c = 0; c < d; ++c) v[i * d + c] = (q[c] - p[c]) / tau;
  }
}

std::vector<double> protecting_weights(const Domain& domain, const Strata& strata, std::span<const double> x,
                                       std::span<const double> w) {
  const int d = domain.dim(), n = int(x.size() / size_t(d));
  std::vector<double> lower(size_t(n), -std::numeric_limits<double>::infinity());
  const FeatureCurves& curves = strata.curves();
  if (curves.size() == 0) return lower;
  double mean = 0;
  for (double wi : w) mean += wi / double(n);
  std::vector<std::vector<std::pair<double, int>>> chains(size_t(curves.size()));
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  const double bound2 = coincidence_bound2(lo, hi, d);
  for (int i = 0; i < n; ++i) {
    const double* p = x.data() + size_t(i) * size_t(d);
    if (strata.kind(i) == Stratum::curve) {
      chains[size_t(strata.index(i))].emplace_back(curves.arc_parameter(strata.index(i), p), i);
    } else if (strata.kind(i) == Stratum::corner) {
      double q[3];
      for (int c = 0; c < curves.size(); ++c)
        if (coincide(curves.project(c, p, q), bound2)) chains[size_t(c)].emplace_back(curves.arc_parameter(c, p), i);
    }
  }
  for (int c = 0; c < curves.size(); ++c) {
    auto& chain = chains[size_t(c)];
    std::sort(chain.begin(), chain.end());
    const size_t m = chain.size();
    if (m < 2) continue;
    const bool closed = curves.closed(c);
    for (size_t k = 0; k < m; ++k) {
      const int i = chain[k].second;
      double longest = 0;
      for (const long o : {long(k) - 1, long(k) + 1}) {
        long j = o;
        if (closed) j = (j + long(m)) % long(m);
        if (j < 0 || j >= long(m) || j == long(k)) continue;
        longest =
            std::max(longest, std::sqrt(squared_distance(x.data() + size_t(i) * size_t(d),
                                                         x.data() + size_t(chain[size_t(j)].second) * size_t(d), d)));
      }
      const double r = 0.5 * kProtect * longest;
      lower[size_t(i)] = std::max(lower[size_t(i)], mean + r * r);
    }
  }
  return lower;
}

std::vector<std::pair<int, int>> regular_edges(const RestrictedTriangulation& rt) {
  return simplex_edges(rt.full_simplices, rt.mesh.dim + 1);
}

int keep_vertices_in_own_cells(const RestrictedTriangulation& rt, std::span<const double> x, std::vector<double>& w,
                               double margin, std::span<const double> lower) {
  return keep_vertices_in_own_cells(regular_edges(rt), rt.mesh.dim, x, w, margin, lower);
}

int keep_vertices_in_own_cells(std::span<const std::pair<int, int>> edges, int d, std::span<const double> x,
                               std::vector<double>& w, double margin, std::span<const double> lower) {
  std::vector<char> raised(w.size(), 0);
  for (size_t i = 0; i < lower.size(); ++i)
    if (w[i] < lower[i]) w[i] = lower[i], raised[i] = 1;
  std::vector<double> bounds(edges.size());  // each edge's bound, for every pass
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto [i, j] = edges[e];
    bounds[e] =
        (1.0 - margin) * squared_distance(x.data() + size_t(i) * size_t(d), x.data() + size_t(j) * size_t(d), d);
  }
  for (int pass = 0; pass < 100; ++pass) {
    bool any = false;
    for (size_t e = 0; e < edges.size(); ++e) {
      const auto [i, j] = edges[e];
      const double bound = bounds[e];
      if (w[size_t(j)] - w[size_t(i)] > bound) w[size_t(i)] = w[size_t(j)] - bound, raised[size_t(i)] = 1, any = true;
      if (w[size_t(i)] - w[size_t(j)] > bound) w[size_t(j)] = w[size_t(i)] - bound, raised[size_t(j)] = 1, any = true;
    }
    if (!any) break;
  }
  return int(std::count(raised.begin(), raised.end(), 1));
}

double step_cap(bool positions, int dim, const VertexInfo& info, std::span<const double> dir, int n) {
  double cap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double h = info.spacing[size_t(i)];
    if (!std::isfinite(h)) continue;
    if (positions) {
      double len = 0;
      for (int c = 0; c < dim; ++c) len += dir[i * dim + c] * dir[i * dim + c];
      len = std::sqrt(len);
      if (len > 0) cap = std::min(cap, 0.3 * h / len);
    } else if (std::abs(dir[i]) > 0) {
      cap = std::min(cap, 0.3 * h * h / std::abs(dir[i]));
    }
  }
  return cap;
}

namespace {
// The unweighted circumcentres of the top simplices (the fixed points of CVT and ODT are taken at zero weights).
std::vector<double> unweighted_circumcenters(const Mesh& mesh) {
  Mesh unweighted = mesh;
  std::fill(unweighted.weights.begin(), unweighted.weights.end(), 0.0);
  return weighted_circumcenters(unweighted);
}

// target_i = acc_i / total_i where total_i > 0, the vertex's own position elsewhere.
std::vector<double> weighted_means(const Mesh& mesh, const std::vector<double>& acc, const std::vector<double>& total) {
  const int d = mesh.dim;
  std::vector<double> target = mesh.positions;
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (total[size_t(i)] > 0)
      for (int c = 0; c < d; ++c)
        target[size_t(i) * size_t(d) + size_t(c)] = acc[size_t(i) * size_t(d) + size_t(c)] / total[size_t(i)];
  return target;
}

// rho(b_T) for a simplex of s points (d coordinates each)
double simplex_density(const SizingField& sizing, int d, const double* pts) {
  double b[3] = {0, 0, 0};
  for (int a = 0; a <= d; ++a)
    for (int c = 0; c < d; ++c) b[c] += pts[a * d + c] / (d + 1);
  return energy_density(sizing, b);
}

// The density-weighted Lloyd targets: the dual cell of x_i is the signed union of the flag simplices
// [x_i, c_ij(, c_ijk), c_T] of its simplices (c_ij the edge midpoint, c_ijk the face circumcentre, c_T the
// circumcentre: zero weights); a flag's signed volume is its determinant times the sign of its vertex
// ordering and of T's orientation (positive when c_T is inside T; the flags of T sum to |T|). rho is taken
// exact to first order on each flag: rho(b_T) for all the pieces of T would shift every centroid by
// O(l |grad rho| / rho) relative to the cell — the order of the grading itself (measured: CVT edge lengths
// went as h^1.4 instead of h).
std::vector<double> weighted_lloyd_targets(const Mesh& mesh, const SizingField& sizing) {
  const std::vector<double> centers = unweighted_circumcenters(mesh);
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  std::vector<double> acc(size_t(n) * size_t(d), 0.0), total(size_t(n), 0.0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    const double* cT = centers.data() + size_t(t) * size_t(d);
    if (!std::isfinite(cT[0])) continue;  // degenerate: no circumcentre (as odt_targets)
    double pts[12];
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(v[a]), d, pts + a * d);
    const double orientation = signed_volume(d, pts) > 0 ? 1.0 : -1.0;
    int perm[4] = {0, 1, 2, 3};
    do {
      const double* xi = pts + perm[0] * d;
      const double* xj = pts + perm[1] * d;
      double flag[12];
      std::copy_n(xi, d, flag);
      for (int c = 0; c < d; ++c) flag[d + c] = 0.5 * (xi[c] + xj[c]);
      if (d == 3) {  // the circumcentre of the face (i, j, k)
        double face[9];
        const double zero[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a) std::copy_n(pts + perm[a] * d, 3, face + 3 * a);
        if (!weighted_circumcenter(3, 2, face, zero, flag + 6)) continue;  // a flat face: no flag
      }
      std::copy_n(cT, d, flag + d * d);
      // sign of the permutation: the number of inversions
      int inversions = 0;
      for (int a = 0; a < s; ++a)
        for (int b = a + 1; b < s; ++b) inversions += perm[a] > perm[b];
      const double vol = signed_volume(d, flag) * orientation * (inversions % 2 ? -1.0 : 1.0);
      const int i = v[perm[0]];
      // exact for rho linear on the flag: int_f rho = rho(g) |f|, int_f rho x = |f| (rho(g) g + C grad rho(g)),
      // g the flag's centroid, C its covariance sum_a (v_a - g)(v_a - g)^T / ((d+1)(d+2))
      double g[3] = {0, 0, 0}, grad_rho[3] = {0, 0, 0};
      for (int a = 0; a <= d; ++a)
        for (int c = 0; c < d; ++c) g[c] += flag[a * d + c] / (d + 1);
      const double rho = energy_density(sizing, g, grad_rho);
      total[size_t(i)] += rho * vol;
      for (int c = 0; c < d; ++c) {
        double cov_grad = 0;
        for (int r = 0; r < d; ++r) {
          double cov = 0;
          for (int a = 0; a <= d; ++a) cov += (flag[a * d + c] - g[c]) * (flag[a * d + r] - g[r]);
          cov_grad += cov / ((d + 1) * (d + 2)) * grad_rho[r];
        }
        acc[size_t(i) * size_t(d) + size_t(c)] += vol * (rho * g[c] + cov_grad);
      }
    } while (std::next_permutation(perm, perm + s));
  }
  return weighted_means(mesh, acc, total);
}
}  // namespace

std::vector<double> lloyd_targets(const Mesh& mesh, const SizingField* sizing) {
  if (sizing && !sizing->is_uniform()) return weighted_lloyd_targets(mesh, *sizing);
  Mesh unweighted = mesh;
  std::fill(unweighted.weights.begin(), unweighted.weights.end(), 0.0);
  std::vector<double> vol, cen;
  dual_cell_centroids(unweighted, vol, cen);
  const int d = mesh.dim, n = mesh.num_vertices();
  std::vector<double> target = mesh.positions;
  for (int i = 0; i < n; ++i)
    if (vol[size_t(i)] > 0) std::copy_n(cen.data() + size_t(i) * size_t(d), d, target.data() + size_t(i) * size_t(d));
  return target;
}

std::vector<double> odt_targets(const Mesh& mesh, const SizingField* sizing) {
  if (sizing && sizing->is_uniform()) sizing = nullptr;  // the same targets: the plain ones, bitwise
  const std::vector<double> centers = unweighted_circumcenters(mesh);
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  std::vector<double> acc(size_t(n) * size_t(d), 0.0), total(size_t(n), 0.0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    if (!std::isfinite(centers[size_t(t) * size_t(d)])) continue;  // degenerate (predicates.hpp): no circumcentre
    double pts[12];
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(v[a]), d, pts + a * d);
    // with a sizing field the weight is rho_T |T|, rho_T = rho(b_T)
    const double vol = std::abs(signed_volume(d, pts)) * (sizing ? simplex_density(*sizing, d, pts) : 1.0);
    for (int a = 0; a < s; ++a) {
      total[size_t(v[a])] += vol;
      for (int c = 0; c < d; ++c)
        acc[size_t(v[a]) * size_t(d) + size_t(c)] += vol * centers[size_t(t) * size_t(d) + size_t(c)];
    }
  }
  return weighted_means(mesh, acc, total);
}

FixedPointMoves apply_fixed_point_moves(const Domain& domain, const VertexInfo& info, std::span<const double> targets,
                                        std::vector<double>& x, std::span<const char> frozen, double freeze_ratio,
                                        Strata* strata) {
  const int d = domain.dim(), n = int(x.size() / size_t(d));
  FixedPointMoves out;
  std::vector<double> ratios;
  ratios.reserve(size_t(n));
  for (int i = 0; i < n; ++i) {
    const double h = info.spacing[size_t(i)];
    if (is_frozen(frozen, i) || !std::isfinite(h)) continue;
    double* p = x.data() + size_t(i) * size_t(d);
    double q[3];
    std::copy_n(targets.data() + size_t(i) * size_t(d), d, q);
    // A target beyond the vertex's longest edge (the circumcentres of nearly flat simplices, which the planar
    // faces of a box produce, are far away and their volume weights do not vanish fast enough) is pulled back
    // to that distance: a fixed-point move never jumps across the mesh. (The shortest edge would be too tight
    // a bound for random starts, whose shortest edges are arbitrarily short.)
    const double far = std::sqrt(squared_distance(p, q, d)), reach = info.reach[size_t(i)];
    if (far > reach && reach > 0)
      for (int c = 0; c < d; ++c) q[c] = p[c] + (q[c] - p[c]) * (reach / far);
    const bool on_stratum = strata && (strata->kind(i) == Stratum::curve || strata->kind(i) == Stratum::patch);
    if (on_stratum || info.boundary_vertex[size_t(i)] || !domain.contains(q)) {
      double r[3];
      project_vertex(domain, strata, i, q, r, true);
      std::copy_n(r, d, q);
    }
    const double ratio = std::sqrt(squared_distance(p, q, d)) / h;
    if (!(ratio >= freeze_ratio)) {
      ++out.frozen;
      continue;
    }
    ratios.push_back(ratio);
    std::copy_n(q, d, p);
    ++out.moved;
  }
  // CGAL Mesh_3's convergence measure: the mean of the largest max(1, n/500) relative moves, divided by that
  // count even when fewer vertices moved (a single moving vertex does not block convergence).
  const size_t big = std::max<size_t>(1, size_t(n) / 500);
  const size_t take = std::min(big, ratios.size());
  std::partial_sort(ratios.begin(), ratios.begin() + long(take), ratios.end(), std::greater<>());
  double sum = 0;
  for (size_t k = 0; k < take; ++k) sum += ratios[k];
  out.largest_moves = sum / double(big);
  return out;
}

double HotConvergence::measure() const {
  const int k = int(energies_.size()) - 1;
  if (k < window_) return std::numeric_limits<double>::infinity();
  const double now = energies_[size_t(k)], before = energies_[size_t(k - window_)];
  return (before - now) / (double(window_) * std::abs(now));
}

bool HotConvergence::converged() const {
  const int k = int(energies_.size()) - 1;
  if (k < window_) return false;
  const double now = energies_[size_t(k)], before = energies_[size_t(k - window_)];
  return before - now <= double(window_) * tolerance_ * std::abs(now);
}

namespace {

// The edges longer than `ratio` times the size at their midpoints (size_at), longest relative to it first.
template <class SizeAt>
std::vector<std::pair<double, std::pair<int, int>>> edges_over(const Mesh& mesh, const SizeAt& size_at, double ratio) {
  const int d = mesh.ambient_dim;
  std::vector<std::pair<double, std::pair<int, int>>> long_edges;
  for (const auto& [a, b] : mesh_edges(mesh)) {
    double m[3];
    for (int c = 0; c < d; ++c) m[c] = 0.5 * (mesh.point(a)[c] + mesh.point(b)[c]);
    const double rel = std::sqrt(squared_distance(mesh.point(a), mesh.point(b), d)) / size_at(m);
    if (rel > ratio) long_edges.push_back({rel, {a, b}});
  }
  std::sort(long_edges.begin(), long_edges.end(), std::greater<>());
  return long_edges;
}

// Collects the refinement's points: skips a point within half the local size of one already chosen (the edges
// of one long, thin triangle share it), or within `near` h of a vertex (a chain edge's point may come closer:
// the vertex next to it is what keeps the chain edge out), which is snapped there (chain) or lifted instead.
// unit: the length the distances are measured in (the local size; a missing chain edge shorter than it: its
// own length, or its midpoint, at half its length from both ends, would always be skipped)
struct PointCollector {
  const Mesh& mesh;
  int d;
  RefinementPoints& out;
  void add(const double* p, int a, int b, double near, bool chain, double unit) {
    const double h = unit;
    for (size_t k = 0; k < out.points.size(); k += size_t(d))
      if (squared_distance(p, out.points.data() + k, d) < 0.25 * h * h) return;
    for (int i = 0; i < mesh.num_vertices(); ++i)
      if (squared_distance(p, mesh.point(i), d) < near * near * h * h) {
        if (i != a && i != b) {
          if (chain) {
            out.snaps.push_back(i);
            out.snap_points.insert(out.snap_points.end(), p, p + d);
          } else {
            out.lifts.push_back({i, a, b});
          }
        }
        return;
      }
    out.points.insert(out.points.end(), p, p + d);
    out.ends.emplace_back(a, b);
  }
};

// The long edges' points: the midpoint, on the curve both ends are on, or on the boundary when both ends are
// on it or the midpoint is outside.
template <class SizeAt>
void add_long_edge_points(const Domain& domain, const Mesh& mesh, const FeatureCurves& curves, double tol2,
                          const std::vector<std::pair<double, std::pair<int, int>>>& long_edges, const SizeAt& size_at,
                          PointCollector& collect) {
  const int d = domain.dim();
  auto on_boundary = [&](const double* x) {
    double q[3];
    domain.project_to_boundary(x, q);
    return squared_distance(x, q, d) <= tol2;
  };
  auto curve_of = [&](const double* x) {
    double q[3], d2 = 0;
    const int c = curves.nearest(x, q, &d2, tol2);
    return c >= 0 && d2 <= tol2 ? c : -1;
  };
  for (const auto& [rel, e] : long_edges) {
    const double *pa = mesh.point(e.first), *pb = mesh.point(e.second);
    double m[3], q[3];
    for (int c = 0; c < d; ++c) m[c] = 0.5 * (pa[c] + pb[c]);
    const bool ba = on_boundary(pa), bb = on_boundary(pb);
    const int ca = curve_of(pa), cb = curve_of(pb);
    if (ca >= 0 && ca == cb) {
      curves.project(ca, m, q);
      std::copy_n(q, d, m);
    } else if ((ba && bb) || !domain.contains(m)) {
      domain.project_to_boundary(m, q);
      std::copy_n(q, d, m);
    }
    collect.add(m, e.first, e.second, 0.5, false, size_at(m));
  }
}

}  // namespace

RefinementPoints refinement_points(const Domain& domain, const Mesh& mesh, const SizingField* sizing, double target,
                                   double ratio) {
  RefinementPoints out;
  const int d = domain.dim();
  if (mesh.ambient_dim != d || !(target > 0)) return out;
  auto size_at = [&](const double* x) { return sizing ? target * sizing->size(x) : target; };
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  double diag = 0;
  for (int c = 0; c < d; ++c) diag += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  const double tol2 = 1e-18 * diag;  // on the boundary / a curve: as measure_features
  const FeatureCurves curves(d, domain.feature_curves());
  PointCollector collect{mesh, d, out};
  // missing chain edges: their curve's point half way (in arc length) between the two vertices
  const FeatureFidelity features = measure_features(domain, mesh);
  out.missing_chain_edges = features.missing_edges;
  for (const auto& m : features.missing) {
    double arc = 0.5 * (m.arc_a + m.arc_b);
    if (m.arc_b < m.arc_a) arc = std::fmod(0.5 * (m.arc_a + m.arc_b + curves.length(m.curve)), curves.length(m.curve));
    double p[3];
    curves.point_at(m.curve, arc, p);
    collect.add(p, m.a, m.b, 0.25, true,
                std::min(size_at(p), std::sqrt(squared_distance(mesh.point(m.a), mesh.point(m.b), d))));
  }
  // faces between two volumes off their interface: the interface's point nearest the face's centroid (a vertex
  // near it is moved there instead, as for a chain edge)
  for (const auto& f : features.off_interface) {
    double c[3] = {0, 0, 0}, q[3];
    for (int v : f.v)
      for (int k = 0; k < d; ++k) c[k] += mesh.point(v)[k] / 3;
    if (domain.nearest_interface(c, std::numeric_limits<double>::infinity(), q) < 0) continue;
    collect.add(q, f.v[0], f.v[1], 0.25, true, size_at(q));
  }
  out.off_interface_faces = int(features.off_interface.size());
  const std::vector<std::pair<double, std::pair<int, int>>> long_edges = edges_over(mesh, size_at, ratio);
  out.long_edges = int(long_edges.size());
  add_long_edge_points(domain, mesh, curves, tol2, long_edges, size_at, collect);
  return out;
}

}  // namespace hot::stages
