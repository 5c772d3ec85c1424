// HOT_{2,2} energies of Appendix A with analytic gradients.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "../geometry/flag_geometry.hpp"
#include "simplex_sum.hpp"
#include "hot/energy.hpp"
#include "hot/error.hpp"

namespace hot {

std::array<double, 3> hot22_coefficients(int dim, int star) {
  // Rows of Appendix A. Monomial m has exponent 3 on level m (0: d, 1: h, 2: H).
  //   2D: *k = sum_flags c0 d^3 h + c1 d h^3
  //   3D: *k = sum_flags c0 d^3 h H + c1 d h^3 H + c2 d h H^3
  static constexpr double k2[3][3] = {{1.0 / 4, 1.0 / 12, 0}, {1.0 / 6, 1.0 / 6, 0}, {1.0 / 12, 1.0 / 4, 0}};
  static constexpr double k3[4][3] = {{1.0 / 10, 1.0 / 20, 1.0 / 60},
                                      {1.0 / 18, 1.0 / 12, 1.0 / 36},
                                      {1.0 / 36, 1.0 / 12, 1.0 / 18},
                                      {1.0 / 60, 1.0 / 20, 1.0 / 10}};
  if (dim == 2 && star >= 0 && star <= 2) return {k2[star][0], k2[star][1], k2[star][2]};
  if (dim == 3 && star >= 0 && star <= 3) return {k3[star][0], k3[star][1], k3[star][2]};
  throw Error("no Hodge star *" + std::to_string(star) + " in dimension " + std::to_string(dim));
}

namespace {

std::array<double, 3> mix_coefficients(int dim, const StarMix& mix) {
  std::array<double, 3> coef{};
  for (int k = 0; k <= dim; ++k) {
    if (mix.star_weight[size_t(k)] == 0) continue;
    const auto row = hot22_coefficients(dim, k);
    for (int m = 0; m < 3; ++m) coef[size_t(m)] += mix.star_weight[size_t(k)] * row[size_t(m)];
  }
  return coef;
}

// Energy of one full-dimensional simplex from its flags; adjoints into gP (positions) and gw (weights).
// T = double for one simplex, Lanes for several tetrahedra at once. ghost[a] = 1 when facet a (2D: the
// edge opposite vertex a) is a ghost facet: a dual vertex there lies on c_T's side only when the height is
// positive, and contributes nothing otherwise.
template <int D, class T>
T flag_energy(const detail::SimplexFlags<D, T>& f, const std::array<double, 3>& k,
              std::array<detail::Vec<D, T>, D + 1>* gP, T* gw, const T* ghost) {
  using V = detail::Vec<D, T>;
  T energy = 0;
  std::array<T, detail::SimplexFlags<D, T>::E> bar_d{}, bar_L{};  // per edge: d/d(d_p) - d/d(d_q), d/dL (+d/d(d_q))
  V gc{};
  // The contributions of a ghost flag are switched off by a factor 0 (every term is linear in the
  // coefficients k); one simplex at a time they are skipped.
  auto on = [&](int facet, const T& height) { return detail::select(ghost[facet] > 0 && height < 0, T(0.0), T(1.0)); };
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) {
      const auto& g = f.eh[size_t(e)];
      const T o = on(g.t, g.h);
      if constexpr (detail::kScalar<T>)
        if (o == 0) continue;
      const T k0 = o * k[0], k1 = o * k[1];
      const T h = g.h, L = f.L[size_t(e)], dp = f.dp[size_t(e)], dq = L - dp;
      const T cubes = dp * dp * dp + dq * dq * dq;
      energy += k0 * h * cubes + k1 * h * h * h * L;
      if (gP) {
        const T bar_h = k0 * cubes + 3 * k1 * h * h * L;
        const T bdp = 3 * k0 * h * dp * dp, bdq = 3 * k0 * h * dq * dq;
        bar_d[size_t(e)] += bdp - bdq;
        bar_L[size_t(e)] += k1 * h * h * h + bdq;
        f.adjoint_height(g, bar_h, *gP, gc);
      }
    }
  } else {
    typename detail::SimplexFlags<D, T>::DotAdjoints dots;
    for (int a = 0; a < 4; ++a) {
      const auto& face = f.fh[size_t(a)];
      const T o = on(a, face.H);
      if constexpr (detail::kScalar<T>)
        if (o == 0) continue;
      const T k0 = o * k[0], k1 = o * k[1], k2 = o * k[2];
      const T H = face.H;
      T bar_H = 0;
      for (int s = 0; s < 3; ++s) {
        const auto& g = f.eh[size_t(3 * a + s)];
        const int e = g.edge;
        const T h = g.h, L = f.L[size_t(e)], dp = f.dp[size_t(e)], dq = L - dp;
        const T cubes = dp * dp * dp + dq * dq * dq;
        energy += k0 * H * h * cubes + k1 * H * h * h * h * L + k2 * H * H * H * h * L;
        if (gP) {
          const T bar_h = k0 * H * cubes + 3 * k1 * H * h * h * L + k2 * H * H * H * L;
          bar_H += k0 * h * cubes + k1 * h * h * h * L + 3 * k2 * H * H * h * L;
          const T bdp = 3 * k0 * H * h * dp * dp, bdq = 3 * k0 * H * h * dq * dq;
          bar_d[size_t(e)] += bdp - bdq;
          bar_L[size_t(e)] += k1 * H * h * h * h + k2 * H * H * H * h + bdq;
          f.collect_height(g, 3 * a + s, bar_h, dots);
        }
      }
      if (gP) f.adjoint_face(face, bar_H, *gP, gc);
    }
    if (gP) {
      for (int e = 0; e < f.E; ++e) f.collect_edge(e, bar_d[size_t(e)], bar_L[size_t(e)], dots);
      f.apply(dots, *gP, gc);
      f.chain_center(gc, *gP, gw);
    }
    return energy;
  }
  if (gP) {
    for (int e = 0; e < f.E; ++e) f.adjoint_edge(e, bar_d[size_t(e)], bar_L[size_t(e)], *gP, gc);
    f.chain_center(gc, *gP, gw);
  }
  return energy;
}

}  // namespace

double hot22_simplex_energy(int dim, int ambient, const double* points, const double* weights,
                            const std::array<double, 3>& coefficients, double* grad_points,
                            double* grad_weights, unsigned ghost_facets) {
  return detail::evaluate_flags(dim, ambient, points, weights, grad_points, grad_weights,
                                [&]<int D>(const detail::SimplexFlags<D>& f, std::array<detail::Vec<D>, D + 1>* gP,
                                           double* gw) {
                                  const double ghost[4] = {double(ghost_facets & 1u), double(ghost_facets >> 1 & 1u),
                                                           double(ghost_facets >> 2 & 1u), double(ghost_facets >> 3 & 1u)};
                                  return flag_energy<D, double>(f, coefficients, gP, gw, ghost);
                                });
}

EnergyResult hot22_energy(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options) {
  const int d = mesh.dim, amb = mesh.ambient_dim;
  const auto coef = mix_coefficients(d, mix);
  if (d == 3 && amb == 3)
    return detail::sum_over_tetrahedra_in_lanes(
        mesh, options, "HOT energy",
        [&](const detail::SimplexFlags<3, detail::Lanes>& f, std::array<detail::Vec<3, detail::Lanes>, 4>* gP,
            detail::Lanes* gw, const detail::Lanes* ghost) { return flag_energy<3>(f, coef, gP, gw, ghost); });
  return detail::sum_over_simplices(mesh, options, "HOT energy",
                                    [&](const double* pts, const double* w, double* gp, double* gw, unsigned ghost) {
                                      return hot22_simplex_energy(d, amb, pts, w, coef, gp, gw, ghost);
                                    });
}

std::vector<unsigned char> boundary_facet_masks(int dim, std::span<const int> neighbors) {
  const int s = dim + 1;
  std::vector<unsigned char> mask(neighbors.size() / size_t(s), 0);
  for (size_t t = 0; t < mask.size(); ++t)
    for (int a = 0; a < s; ++a)
      if (neighbors[t * size_t(s) + size_t(a)] < 0) mask[t] |= static_cast<unsigned char>(1u << a);
  return mask;
}

std::array<double, 4> hot22_energies(const Mesh& mesh) {
  std::array<double, 4> out{};
  EnergyOptions opt;
  opt.grad_positions = opt.grad_weights = false;
  for (int k = 0; k <= mesh.dim; ++k) out[size_t(k)] = hot22_energy(mesh, StarMix::single(k), opt).energy;
  return out;
}

}  // namespace hot
