// HOT_{2,2} energies of Appendix A with analytic gradients.
#include <string>

#include "../geometry/flag_geometry.hpp"
#include "hot22_flags.hpp"
#include "isa/hot22_tetrahedra.hpp"
#include "simplex_sum.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"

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

}  // namespace

double hot22_simplex_energy(int dim, int ambient, const double* points, const double* weights,
                            const std::array<double, 3>& coefficients, double* grad_points, double* grad_weights,
                            unsigned ghost_facets) {
  return detail::evaluate_flags(
      dim, ambient, points, weights, grad_points, grad_weights,
      [&]<int D>(const detail::SimplexFlags<D>& f, std::array<detail::Vec<D>, D + 1>* gP, double* gw) {
        const double ghost[4] = {double(ghost_facets & 1u), double(ghost_facets >> 1 & 1u),
                                 double(ghost_facets >> 2 & 1u), double(ghost_facets >> 3 & 1u)};
        return detail::hot22_flag_energy<D, double>(f, coefficients, gP, gw, ghost);
      });
}

EnergyResult hot22_energy(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options) {
  const int d = mesh.dim, amb = mesh.ambient_dim;
  const auto coef = mix_coefficients(d, mix);
  if (d == 3 && amb == 3) {
    const detail::Hot22TetrahedraKernel kernel = detail::hot22_tetrahedra_kernel();
    return detail::sum_over_chunks(mesh, options, "HOT energy", detail::LaneMajor{16, kernel.lanes},
                                   [&](int begin, int end, double* local, int& bad, double* energies) {
                                     detail::TetrahedraChunk chunk{
                                         mesh.positions.data(),
                                         mesh.weights.empty() ? nullptr : mesh.weights.data(),
                                         mesh.simplices.data(),
                                         options.ghost_facets.empty() ? nullptr : options.ghost_facets.data(),
                                         coef,
                                         begin,
                                         end,
                                         local};
                                     chunk.energies = energies;
                                     return kernel.run(chunk, bad);
                                   });
  }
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

std::string hot22_simd_kernel() { return detail::hot22_tetrahedra_kernel().isa; }

std::array<double, 4> hot22_energies(const Mesh& mesh) {
  std::array<double, 4> out{};
  EnergyOptions opt;
  opt.grad_positions = opt.grad_weights = false;
  for (int k = 0; k <= mesh.dim; ++k) out[size_t(k)] = hot22_energy(mesh, StarMix::single(k), opt).energy;
  return out;
}

}  // namespace hot
