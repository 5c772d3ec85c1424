// HOT optimisation (Fig. 3), CVT (Lloyd) and ODT iterations, boundary handling of Section 4.1.
// LBFGSpp's headers are not self-contained: Param.h first.
#include <LBFGSpp/Param.h>
// (keep order)
#include <LBFGSpp/BFGSMat.h>
#include <LBFGSpp/LineSearchNocedalWright.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hot/error.hpp"
#include "hot/geometry.hpp"
#include "hot/optimize.hpp"
#include "hot/triangulation.hpp"

namespace hot {

RestrictedTriangulation restricted_regular_triangulation(const Domain& domain, const std::vector<double>& positions,
                                                         const std::vector<double>& weights) {
  const int d = domain.dim(), s = d + 1;
  RegularTriangulation rt = regular_triangulation(d, positions, weights, /*spatial_sort=*/false);
  RestrictedTriangulation out;
  const int n = rt.mesh.num_vertices(), m = rt.mesh.num_simplices();
  out.on_hull.assign(size_t(n), 0);
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < s; ++a)
      if (rt.neighbors[size_t(s * t + a)] < 0)
        for (int b = 0; b < s; ++b)
          if (b != a) out.on_hull[size_t(rt.mesh.simplex(t)[b])] = 1;
  std::vector<int> new_id(size_t(m), -1);
  int kept = 0;
  const bool convex = domain.is_convex();
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  double diag2 = 0;
  for (int c = 0; c < d; ++c) diag2 += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  auto on_boundary = [&](const double* p) {
    double q[3], dist2 = 0;
    domain.project_to_boundary(p, q);
    for (int c = 0; c < d; ++c) dist2 += (p[c] - q[c]) * (p[c] - q[c]);
    return dist2 <= 1e-24 * diag2;
  };
  for (int t = 0; t < m; ++t) {
    bool keep = true;
    const int* v = rt.mesh.simplex(t);
    if (!convex) {
      double b[3] = {0, 0, 0};
      for (int a = 0; a < s; ++a)
        for (int c = 0; c < d; ++c) b[c] += rt.mesh.point(v[a])[c] / s;
      keep = domain.contains(b);
    }
    if (keep) {
      // Flat simplices spanned by boundary points only (points projected onto a planar part of the boundary
      // are exactly coplanar) are not part of the domain's mesh.
      double pts[12], longest = 0;
      for (int a = 0; a < s; ++a) std::copy_n(rt.mesh.point(v[a]), d, pts + a * d);
      for (int a = 0; a < s; ++a)
        for (int b = a + 1; b < s; ++b) {
          double l2 = 0;
          for (int c = 0; c < d; ++c) l2 += (pts[a * d + c] - pts[b * d + c]) * (pts[a * d + c] - pts[b * d + c]);
          longest = std::max(longest, std::sqrt(l2));
        }
      if (std::abs(signed_volume(d, pts)) < 1e-8 * std::pow(longest, d)) {
        bool all_on_boundary = true;
        for (int a = 0; a < s && all_on_boundary; ++a) all_on_boundary = on_boundary(pts + a * d);
        if (all_on_boundary) keep = false;
      }
    }
    if (keep) new_id[size_t(t)] = kept++;
  }
  out.mesh.dim = out.mesh.ambient_dim = d;
  out.mesh.positions = std::move(rt.mesh.positions);
  out.mesh.weights = std::move(rt.mesh.weights);
  out.mesh.simplices.reserve(size_t(kept) * size_t(s));
  out.neighbors.reserve(size_t(kept) * size_t(s));
  for (int t = 0; t < m; ++t) {
    if (new_id[size_t(t)] < 0) continue;
    for (int a = 0; a < s; ++a) {
      out.mesh.simplices.push_back(rt.mesh.simplex(t)[a]);
      const int nb = rt.neighbors[size_t(s * t + a)];
      out.neighbors.push_back(nb < 0 ? -1 : new_id[size_t(nb)]);
    }
  }
  std::vector<char> used(size_t(n), 0);
  for (int v : out.mesh.simplices) used[size_t(v)] = 1;
  for (int i = 0; i < n; ++i)
    if (!used[size_t(i)]) out.hidden.push_back(i);
  return out;
}

namespace {

using Vector = Eigen::VectorXd;

double squared_distance(const double* a, const double* b, int d) {
  double s = 0;
  for (int i = 0; i < d; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

// Current mesh and everything derived from its connectivity.
struct State {
  RestrictedTriangulation rt;
  std::vector<unsigned char> ghost;
  std::vector<char> boundary_vertex;  // on a facet of the restricted boundary
  std::vector<double> spacing;        // per vertex: shortest incident edge (for step caps)

  void rebuild(const Domain& domain, const std::vector<double>& x, const std::vector<double>& w) {
    rt = restricted_regular_triangulation(domain, x, w);
    const Mesh& mesh = rt.mesh;
    const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
    ghost = boundary_facet_masks(d, rt.neighbors);
    boundary_vertex.assign(size_t(n), 0);
    spacing.assign(size_t(n), std::numeric_limits<double>::infinity());
    for (int t = 0; t < mesh.num_simplices(); ++t) {
      const int* v = mesh.simplex(t);
      for (int a = 0; a < s; ++a) {
        if (rt.neighbors[size_t(s * t + a)] < 0)
          for (int b = 0; b < s; ++b)
            if (b != a) boundary_vertex[size_t(v[b])] = 1;
        for (int b = a + 1; b < s; ++b) {
          const double l = std::sqrt(squared_distance(mesh.point(v[a]), mesh.point(v[b]), d));
          spacing[size_t(v[a])] = std::min(spacing[size_t(v[a])], l);
          spacing[size_t(v[b])] = std::min(spacing[size_t(v[b])], l);
        }
      }
    }
  }
};

// HOT density of the state's connectivity with the given positions and weights.
double density(const State& st, const std::vector<double>& x, const std::vector<double>& w, const StarMix& mix,
               bool grad_x, bool grad_w, std::vector<double>* gx, std::vector<double>* gw) {
  Mesh mesh;
  mesh.dim = mesh.ambient_dim = st.rt.mesh.dim;
  mesh.positions = x;
  mesh.weights = w;
  mesh.simplices = st.rt.mesh.simplices;
  EnergyOptions opt;
  opt.grad_positions = grad_x;
  opt.grad_weights = grad_w;
  opt.ghost_facets = st.ghost;
  EnergyResult r = hot_density(mesh, mix, opt);
  if (gx) *gx = std::move(r.grad_positions);
  if (gw) *gw = std::move(r.grad_weights);
  return r.energy;
}

double density_or_inf(const State& st, const std::vector<double>& x, const std::vector<double>& w,
                      const StarMix& mix) {
  try {
    const double e = density(st, x, w, mix, false, false, nullptr, nullptr);
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  } catch (const GeometryError&) {
    return std::numeric_limits<double>::infinity();
  }
}

// Reprojection rules (a), (b), (c) of Section 4.1 on the current state; returns how many moved.
int reproject(const Domain& domain, const State& st, std::vector<double>& x, const std::vector<char>* frozen) {
  const Mesh& mesh = st.rt.mesh;
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  std::vector<char> project(size_t(n), 0);
  for (int i = 0; i < n; ++i) {
    if (st.rt.on_hull[size_t(i)]) project[size_t(i)] = 1;                // (a) unbounded power cell
    // (a') on the boundary of the restricted mesh (holes, non-convex parts): boundary vertices lie on the
    // boundary of the domain
    if (st.boundary_vertex[size_t(i)]) project[size_t(i)] = 1;
    if (!domain.contains(x.data() + size_t(i) * size_t(d))) project[size_t(i)] = 1;  // (b) outside
  }
  const std::vector<double> centers = weighted_circumcenters(mesh);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    double b[3] = {0, 0, 0};
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < d; ++c) b[c] += x[size_t(v[a]) * size_t(d) + size_t(c)] / s;
    const double* cc = centers.data() + size_t(t) * size_t(d);
    // (c), for the vertices of the simplex that are near the boundary (closer than half their shortest
    // edge): a vertex deep inside is not pulled across the mesh by one bad boundary simplex.
    if (!domain.contains(b) || !std::isfinite(cc[0]) || !domain.contains(cc))
      for (int a = 0; a < s; ++a) {
        const double* p = x.data() + size_t(v[a]) * size_t(d);
        double q[3];
        domain.project_to_boundary(p, q);
        const double h = st.spacing[size_t(v[a])];
        if (squared_distance(p, q, d) < 0.25 * h * h) project[size_t(v[a])] = 1;
      }
  }
  int moved = 0;
  for (int i = 0; i < n; ++i) {
    if (!project[size_t(i)] || (frozen && (*frozen)[size_t(i)])) continue;
    double* p = x.data() + size_t(i) * size_t(d);
    double q[3];
    domain.project_to_boundary(p, q);
    if (squared_distance(p, q, d) > 0) ++moved;
    std::copy_n(q, d, p);
  }
  return moved;
}

// One Lloyd step: every vertex to the centroid of its dual cell; boundary vertices projected back.
void lloyd_step(const Domain& domain, const State& st, std::vector<double>& x, const std::vector<char>* frozen) {
  Mesh mesh = st.rt.mesh;
  std::fill(mesh.weights.begin(), mesh.weights.end(), 0.0);
  std::vector<double> vol, cen;
  dual_cell_centroids(mesh, vol, cen);
  const int d = mesh.dim, n = mesh.num_vertices();
  for (int i = 0; i < n; ++i) {
    if (vol[size_t(i)] <= 0 || (frozen && (*frozen)[size_t(i)])) continue;
    double* p = x.data() + size_t(i) * size_t(d);
    std::copy_n(cen.data() + size_t(i) * size_t(d), d, p);
    if (st.boundary_vertex[size_t(i)] || !domain.contains(p)) {
      double q[3];
      domain.project_to_boundary(p, q);
      std::copy_n(q, d, p);
    }
  }
}

// One ODT step (Alliez et al. 2005): every vertex to the volume-weighted mean of the circumcentres of its
// simplices; boundary vertices projected back onto the boundary.
void odt_step(const Domain& domain, const State& st, std::vector<double>& x, const std::vector<char>* frozen) {
  Mesh mesh = st.rt.mesh;
  std::fill(mesh.weights.begin(), mesh.weights.end(), 0.0);
  const std::vector<double> centers = weighted_circumcenters(mesh);
  const int d = mesh.dim, s = d + 1, n = mesh.num_vertices();
  std::vector<double> acc(size_t(n) * size_t(d), 0.0), total(size_t(n), 0.0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    double pts[12];
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(v[a]), d, pts + a * d);
    const double vol = std::abs(signed_volume(d, pts));
    for (int a = 0; a < s; ++a) {
      total[size_t(v[a])] += vol;
      for (int c = 0; c < d; ++c) acc[size_t(v[a]) * size_t(d) + size_t(c)] += vol * centers[size_t(t) * size_t(d) + size_t(c)];
    }
  }
  for (int i = 0; i < n; ++i) {
    if (total[size_t(i)] <= 0 || (frozen && (*frozen)[size_t(i)])) continue;
    double* p = x.data() + size_t(i) * size_t(d);
    for (int c = 0; c < d; ++c) p[c] = acc[size_t(i) * size_t(d) + size_t(c)] / total[size_t(i)];
    if (st.boundary_vertex[size_t(i)] || !domain.contains(p)) {
      double q[3];
      domain.project_to_boundary(p, q);
      std::copy_n(q, d, p);
    }
  }
}

// L-BFGS (or gradient-descent) memory of one block of variables.
struct Block {
  LBFGSpp::BFGSMat<double> bfgs;
  int corrections = 0;
  double last_step = 0;  // for gradient descent: the previous accepted step length
  void reset(int n, int m) {
    bfgs.reset(n, m);
    corrections = 0;
  }
};

}  // namespace

OptimizeResult optimize_mesh(const Domain& domain, std::vector<double> x, std::vector<double> w,
                             const OptimizeOptions& options) {
  const int d = domain.dim();
  if (x.size() % size_t(d) != 0) throw Error("optimize_mesh: positions are not a multiple of the dimension");
  const int n = int(x.size() / size_t(d));
  if (n < d + 1) throw Error("optimize_mesh: need at least " + std::to_string(d + 1) + " vertices");
  if (w.empty()) w.assign(size_t(n), 0.0);
  if (int(w.size()) != n) throw Error("optimize_mesh: weights and positions disagree in count");
  StarMix mix = options.mix;
  bool any = false;
  for (int k = 0; k <= d; ++k) any = any || mix.star_weight[size_t(k)] != 0;
  if (!any) mix = StarMix::single(d, options.mix.energy);

  OptimizeResult result;
  State st;
  st.rebuild(domain, x, w);
  // Frozen vertices: those on the domain's corners (always), every boundary vertex with fix_boundary.
  std::vector<char> frozen(size_t(n), 0);
  if (options.fix_boundary) frozen = st.boundary_vertex;
  {
    const std::vector<double> corners = domain.corners();
    double lo[3], hi[3];
    domain.bounding_box(lo, hi);
    double diag2 = 0;
    for (int c = 0; c < d; ++c) diag2 += (hi[c] - lo[c]) * (hi[c] - lo[c]);
    for (size_t k = 0; k + size_t(d) <= corners.size(); k += size_t(d))
      for (int i = 0; i < n; ++i)
        if (squared_distance(x.data() + size_t(i) * size_t(d), corners.data() + k, d) <= 1e-24 * diag2) frozen[size_t(i)] = 1;
  }
  const std::vector<char>* frz = &frozen;
  auto stopped = [&] { return options.stop && options.stop->load(); };
  double energy = density(st, x, w, mix, false, false, nullptr, nullptr);
  result.initial_energy = energy;
  auto record = [&](int it, const char* phase, double gnorm, double step, bool accepted, int reproj) {
    IterationRecord r;
    r.iteration = it;
    r.phase = phase;
    r.energy = energy;
    r.gradient_norm = gnorm;
    r.step = step;
    r.accepted = accepted;
    r.simplices = st.rt.mesh.num_simplices();
    r.hidden = int(st.rt.hidden.size());
    r.reprojected = reproj;
    result.history.push_back(r);
  };

  // ---- baselines: Lloyd (CVT) and ODT fixed-point iterations, at zero weights ----
  auto run_baseline = [&](const std::string& kind, int count, int offset) {
    std::fill(w.begin(), w.end(), 0.0);
    for (int it = 0; it < count && !stopped(); ++it) {
      if (kind == "cvt")
        lloyd_step(domain, st, x, frz);
      else
        odt_step(domain, st, x, frz);
      st.rebuild(domain, x, w);
      const int moved = reproject(domain, st, x, frz);
      if (moved) st.rebuild(domain, x, w);
      energy = density(st, x, w, mix, false, false, nullptr, nullptr);
      record(offset + it + 1, kind.c_str(), 0, 0, true, moved);
      if (options.progress) options.progress(offset + it + 1, offset + count, energy);
    }
  };

  if (options.method == "cvt" || options.method == "odt") {
    run_baseline(options.method, options.iterations, 0);
    result.stop_reason = stopped() ? "interrupted" : "iteration limit";
  } else if (options.method == "hot") {
    int offset = 0;
    if (options.init_iterations > 0) {  // in weights mode too: the positions are the baseline's
      if (options.init != "cvt" && options.init != "odt") throw Error("unknown initialisation '" + options.init + "'");
      run_baseline(options.init, options.init_iterations, 0);
      offset = options.init_iterations;
    }
    energy = density(st, x, w, mix, false, false, nullptr, nullptr);
    const bool do_x = options.variables != Variables::weights, do_w = options.variables != Variables::positions;
    Block bx, bw;
    bx.reset(n * d, options.memory);
    bw.reset(n, options.memory);
    LBFGSpp::LBFGSParam<double> param;
    param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
    param.max_linesearch = 30;
    param.ftol = 1e-4;
    param.wolfe = 0.9;
    param.m = options.memory;
    result.stop_reason = "iteration limit";

    // One step in one block. Returns the gradient norm at the start; sets accepted.
    auto block_step = [&](bool positions, Block& blk, int iteration, bool& progress_made, bool tangential) -> double {
      std::vector<double> g;
      const double e0 = positions ? density(st, x, w, mix, true, false, &g, nullptr)
                                  : density(st, x, w, mix, false, true, nullptr, &g);
      const int nv = int(g.size());
      // Frozen vertices (--fix-boundary) are not variables: zero gradient.
      auto freeze = [&](double* gv_) {
        if (positions && frz)
          for (int i = 0; i < n; ++i)
            if ((*frz)[size_t(i)])
              for (int c = 0; c < d; ++c) gv_[i * d + c] = 0;
      };
      freeze(g.data());
      Vector grad = Eigen::Map<Vector>(g.data(), nv);
      const double gnorm = grad.norm();
      progress_made = false;
      if (!(gnorm > 0) || !std::isfinite(gnorm)) {
        record(iteration, positions ? "positions" : "weights", gnorm, 0, false, 0);
        return gnorm;
      }
      // Vertices on the domain boundary whose move would leave the domain move along the boundary instead:
      // a move v becomes (P(x + tau v) - x) / tau, P the projection onto the boundary. Inward moves are left
      // free (vertices move between the boundary and the interior) unless `tangential`.
      std::vector<char> on_boundary(size_t(n), 0);
      if (positions)
        for (int i = 0; i < n; ++i) {
          const double h = st.spacing[size_t(i)];
          if (!std::isfinite(h) || (frz && (*frz)[size_t(i)])) continue;
          const double* p = x.data() + size_t(i) * size_t(d);
          double q[3];
          domain.project_to_boundary(p, q);
          on_boundary[size_t(i)] = squared_distance(p, q, d) <= 1e-18 * h * h;
        }
      auto boundary_moves = [&](Vector& v) {
        if (!positions) return;
        for (int i = 0; i < n; ++i) {
          if (!on_boundary[size_t(i)]) continue;
          const double* p = x.data() + size_t(i) * size_t(d);
          double len = 0;
          for (int c = 0; c < d; ++c) len += v(i * d + c) * v(i * d + c);
          len = std::sqrt(len);
          if (!(len > 0)) continue;
          const double tau = 1e-3 * st.spacing[size_t(i)] / len;
          double y[3], q[3];
          for (int c = 0; c < d; ++c) y[c] = p[c] + tau * v(i * d + c);
          if (domain.contains(y) && !tangential) continue;
          domain.project_to_boundary(y, q);
          for (int c = 0; c < d; ++c) v(i * d + c) = (q[c] - p[c]) / tau;
        }
      };
      // Projected gradient: minus the steepest feasible move.
      Vector steepest = -grad;
      boundary_moves(steepest);
      const Vector pgrad = -steepest;
      const double pnorm = pgrad.norm();
      Vector dir(nv);
      const bool quasi_newton = options.lbfgs && blk.corrections > 0 && !tangential;
      if (quasi_newton) {
        blk.bfgs.apply_Hv(pgrad, -1.0, dir);
        boundary_moves(dir);
      } else {
        dir = steepest;
      }
      if (dir.dot(grad) >= 0) {
        blk.reset(nv, options.memory);
        dir = steepest;
      }
      if (!(dir.dot(grad) < 0)) {  // no feasible descent direction: stationary for this block
        record(iteration, positions ? "positions" : "weights", pnorm, 0, false, 0);
        return pnorm;
      }
      // Step cap: no vertex moves more than 0.3 of its shortest edge, no weight more than 0.3 of its square.
      double cap = std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i) {
        const double h = st.spacing[size_t(i)];
        if (!std::isfinite(h)) continue;
        double len = 0;
        if (positions) {
          for (int c = 0; c < d; ++c) len += dir(i * d + c) * dir(i * d + c);
          len = std::sqrt(len);
          if (len > 0) cap = std::min(cap, 0.3 * h / len);
        } else if (std::abs(dir(i)) > 0) {
          cap = std::min(cap, 0.3 * h * h / std::abs(dir(i)));
        }
      }
      double step = quasi_newton ? 1.0 : (blk.last_step > 0 ? 2 * blk.last_step : cap);
      step = std::min(step, cap);
      if (!(step > 0) || !std::isfinite(step)) step = 1e-3;
      Vector xp = positions ? Eigen::Map<Vector>(x.data(), nv) : Eigen::Map<Vector>(w.data(), nv);
      Vector xv = xp, gv = grad;
      double fx = e0;
      std::vector<double> xs = x, ws = w;
      auto f = [&](const Vector& v, Vector& gout) -> double {
        std::vector<double>& target = positions ? xs : ws;
        std::copy(v.data(), v.data() + nv, target.begin());
        std::vector<double> gg;
        double e;
        try {
          e = positions ? density(st, xs, ws, mix, true, false, &gg, nullptr)
                        : density(st, xs, ws, mix, false, true, nullptr, &gg);
        } catch (const GeometryError&) {
          e = std::numeric_limits<double>::infinity();
        }
        if (!std::isfinite(e)) {
          gout = Vector::Zero(nv);
          return std::numeric_limits<double>::infinity();
        }
        freeze(gg.data());
        gout = Eigen::Map<Vector>(gg.data(), nv);
        return e;
      };
      bool ok = true;
      try {
        LBFGSpp::LineSearchNocedalWright<double>::LineSearch(f, fx, xv, gv, step, dir, xp, param);
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok || !std::isfinite(fx) || fx > e0) {
        blk.reset(nv, options.memory);
        blk.last_step = 0;
        record(iteration, positions ? "positions" : "weights", pnorm, 0, false, 0);
        return pnorm;
      }
      // Apply the step, update the triangulation, reproject, update again. When the update or the
      // reprojection raises the energy, back off along the same direction (halving) a few times.
      const std::vector<double> x_old = x, w_old = w;
      State next;
      double e_new = std::numeric_limits<double>::infinity();
      int moved = 0, attempt = 0;
      for (; attempt < 5; ++attempt) {
        const double t = step * std::pow(0.5, attempt);
        x = x_old;
        w = w_old;
        std::vector<double>& target = positions ? x : w;
        for (int i = 0; i < nv; ++i) target[size_t(i)] = attempt == 0 ? xv(i) : xp(i) + t * dir(i);
        next.rebuild(domain, x, w);
        moved = 0;
        if (positions) {
          moved = reproject(domain, next, x, frz);
          if (moved) next.rebuild(domain, x, w);
        }
        e_new = density_or_inf(next, x, w, mix);
        if (e_new <= energy) break;
      }
      if (!(e_new <= energy)) {  // rejected: every update raised the energy
        x = x_old;
        w = w_old;
        blk.reset(nv, options.memory);
        blk.last_step = 0;
        record(iteration, positions ? "positions" : "weights", pnorm, step, false, moved);
        return pnorm;
      }
      if (attempt > 0) {  // the curvature pair of the line search no longer describes the step taken
        blk.reset(nv, options.memory);
        blk.last_step = step * std::pow(0.5, attempt);
        st = std::move(next);
        energy = e_new;
        progress_made = true;
        record(iteration, positions ? "positions" : "weights", pnorm, blk.last_step, true, moved);
        return pnorm;
      }
      const Vector svec = xv - xp, yvec = gv - grad;
      if (svec.dot(yvec) > 1e-16 * svec.squaredNorm() * std::max(1.0, yvec.norm())) {
        blk.bfgs.add_correction(svec, yvec);
        ++blk.corrections;
      }
      blk.last_step = step;
      st = std::move(next);
      energy = e_new;
      progress_made = true;
      record(iteration, positions ? "positions" : "weights", pnorm, step, true, moved);
      return pnorm;
    };

    int stalls = 0, tangential_until = 0;
    for (int it = 1; it <= options.iterations; ++it) {
      if (stopped()) {
        result.stop_reason = "interrupted";
        break;
      }
      const double before = energy;
      double g2 = 0;
      bool moved_x = false, moved_w = false;
      if (do_x) {
        // Free moves first; when they are rejected (an inward move of a boundary vertex undone by the
        // reprojection), boundary vertices move tangentially for the next 10 iterations.
        const bool tangential = it < tangential_until;
        double g = block_step(true, bx, offset + it, moved_x, tangential);
        if (!moved_x && !tangential && !stopped()) {
          tangential_until = it + 10;
          g = block_step(true, bx, offset + it, moved_x, true);
        }
        g2 += g * g;
      }
      if (do_w && !stopped()) {
        const double g = block_step(false, bw, offset + it, moved_w, false);
        g2 += g * g;
      }
      if (options.progress) options.progress(offset + it, offset + options.iterations, energy);
      if (std::sqrt(g2) < options.gradient_tolerance) {
        result.stop_reason = "converged (gradient)";
        break;
      }
      if (!moved_x && !moved_w) {
        if (++stalls >= 3) {
          result.stop_reason = "converged (no acceptable step)";
          break;
        }
        continue;
      }
      stalls = 0;
      if (before - energy <= options.relative_tolerance * std::abs(before)) {
        result.stop_reason = "converged (relative decrease)";
        break;
      }
    }
  } else {
    throw Error("unknown method '" + options.method + "' (expected cvt, odt or hot)");
  }
  result.final_energy = energy;
  result.mesh = std::move(st.rt.mesh);
  result.neighbors = std::move(st.rt.neighbors);
  return result;
}

}  // namespace hot
