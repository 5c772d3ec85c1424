// The packed HOT_{2,2} tetrahedron kernel, compiled once per instruction set with HOT_ISA set to its name
// (see hot22_tetrahedra.hpp). Lanes is the target's native pack of doubles.
#include "hot22_tetrahedra.hpp"

#include <algorithm>

#include "../hot22_flags.hpp"

#ifndef HOT_ISA
#error "compile with -DHOT_ISA=baseline|avx2|avx512"
#endif
#define HOT_CONCAT2(a, b) a##b
#define HOT_CONCAT(a, b) HOT_CONCAT2(a, b)

namespace hot::detail {

double HOT_CONCAT(hot22_tetrahedra_, HOT_ISA)(const TetrahedraChunk& in, int& bad) {
  namespace stdx = std::experimental;
  constexpr int W = kLanes, stride = 16;
  alignas(64) double xs[12][W], ws[4][W], gs[4][W], es[W];
  Lanes x[12], w[4], ghost[4];
  double sum = 0;
  for (int t0 = in.begin; t0 < in.end; t0 += W) {
    const int n = std::min(W, in.end - t0);
    for (int l = 0; l < W; ++l) {
      const int t = t0 + std::min(l, n - 1);  // the last group padded with its last tetrahedron
      const int* v = in.tetrahedra + 4 * t;
      const unsigned gm = in.ghost ? in.ghost[t] : 0u;
      for (int a = 0; a < 4; ++a) {
        const double* p = in.positions + 3 * v[a];
        for (int i = 0; i < 3; ++i) xs[3 * a + i][l] = p[i];
        ws[a][l] = in.weights ? in.weights[v[a]] : 0.0;
        gs[a][l] = double(gm >> a & 1u);
      }
    }
    for (int k = 0; k < 12; ++k) x[k].copy_from(xs[k], stdx::vector_aligned);
    for (int a = 0; a < 4; ++a) {
      w[a].copy_from(ws[a], stdx::vector_aligned);
      ghost[a].copy_from(gs[a], stdx::vector_aligned);
    }
    SimplexFlags<3, Lanes> f;
    const auto ok = f.compute(x, w);
    std::array<Vec<3, Lanes>, 4> gP{};
    Lanes gw[4];
    const bool want = in.gradients != nullptr;
    const Lanes e = hot22_flag_energy<3, Lanes>(f, in.coefficients, want ? &gP : nullptr, want ? gw : nullptr, ghost);
    const auto good = ok && stdx::isfinite(e);
    e.copy_to(es, stdx::vector_aligned);
    for (int l = 0; l < n; ++l) {  // in tetrahedron order, as the one-simplex loop sums
      if (good[l])
        sum += es[l];
      else if (bad < 0)
        bad = t0 + l;
    }
    if (in.energies)  // per tetrahedron, for the density weighting (simplex_sum.hpp)
      for (int l = 0; l < n; ++l) in.energies[t0 + l - in.begin] = good[l] ? es[l] : __builtin_nan("");
    if (want) {  // LaneMajor: the group's 16 values one after the other, W tetrahedra each
      double* g = in.gradients + size_t(t0 / W) * stride * W;
      for (int b = 0; b < 4; ++b)
        for (int i = 0; i < 3; ++i) gP[size_t(b)][i].copy_to(g + (3 * b + i) * W, stdx::element_aligned);
      for (int b = 0; b < 4; ++b) gw[b].copy_to(g + (12 + b) * W, stdx::element_aligned);
    }
  }
  return sum;
}

}  // namespace hot::detail
