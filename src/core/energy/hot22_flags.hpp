#pragma once
// Internal: the HOT_{2,2} energy of one full-dimensional simplex from its flags (Appendix A), the one place
// where it is written. Used by hot22.cpp for one simplex at a time and by isa/hot22_tetrahedra.cpp for
// packs of tetrahedra.
#include <array>

#include "../geometry/flag_geometry.hpp"

namespace hot::detail {

// Energy of one full-dimensional simplex from its flags; adjoints into gP (positions) and gw (weights).
// T = double for one simplex, Lanes for several tetrahedra at once. ghost[a] = 1 when facet a (2D: the
// edge opposite vertex a) is a ghost facet: a dual vertex there lies on c_T's side only when the height is
// positive, and contributes nothing otherwise.
template <int D, class T>
T hot22_flag_energy(const SimplexFlags<D, T>& f, const std::array<double, 3>& k,
              std::array<Vec<D, T>, D + 1>* gP, T* gw, const T* ghost) {
  using V = Vec<D, T>;
  T energy = 0;
  std::array<T, SimplexFlags<D, T>::E> bar_d{}, bar_L{};  // per edge: d/d(d_p) - d/d(d_q), d/dL (+d/d(d_q))
  V gc{};
  // The contributions of a ghost flag are switched off by a factor 0 (every term is linear in the
  // coefficients k); one simplex at a time they are skipped.
  auto on = [&](int facet, const T& height) { return select(ghost[facet] > 0 && height < 0, T(0.0), T(1.0)); };
  if constexpr (D == 2) {
    for (int e = 0; e < 3; ++e) {
      const auto& g = f.eh[size_t(e)];
      const T o = on(g.t, g.h);
      if constexpr (kScalar<T>)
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
    for (int a = 0; a < 4; ++a) {
      const auto& face = f.fh[size_t(a)];
      const T o = on(a, face.H);
      if constexpr (kScalar<T>)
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
          f.adjoint_height(g, bar_h, *gP, gc);
        }
      }
      if (gP) f.adjoint_face(face, bar_H, *gP, gc);
    }
  }
  if (gP) {
    for (int e = 0; e < f.E; ++e) f.adjoint_edge(e, bar_d[size_t(e)], bar_L[size_t(e)], *gP, gc);
    f.chain_center(gc, *gP, gw);
  }
  return energy;
}

}  // namespace hot::detail
