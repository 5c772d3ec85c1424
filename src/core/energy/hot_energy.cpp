// The dispatch between HOT_{2,2} and HOT_{1,1} star combinations, and the energy density HOT/|M|.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "../geometry/flag_geometry.hpp"
#include "simplex_sum.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/core/hot11.hpp"
#include "hot/core/sizing.hpp"

namespace hot {

const char* to_string(HotEnergy energy) { return energy == HotEnergy::hot11 ? "hot11" : "hot22"; }

HotEnergy parse_hot_energy(const std::string& name) {
  if (name == "hot22") return HotEnergy::hot22;
  if (name == "hot11") return HotEnergy::hot11;
  throw Error("unknown HOT energy '" + name + "' (expected hot22 or hot11)");
}

StarMix parse_stars(const std::string& spec, int dim) {
  StarMix mix;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    int k;
    double weight = 1.0;
    try {
      size_t used = 0;
      k = std::stoi(item.substr(0, colon), &used);
      if (colon != std::string::npos) weight = std::stod(item.substr(colon + 1));
    } catch (const std::exception&) {
      throw Error("stars: cannot read '" + item + "' (expected K or K:WEIGHT, e.g. 0:1,2:0.5)");
    }
    if (k < 0 || k > dim)
      throw Error("stars: there is no star *" + std::to_string(k) + " in dimension " + std::to_string(dim));
    if (!std::isfinite(weight) || weight < 0)
      throw Error("stars: the weight of *" + std::to_string(k) + " must be finite and >= 0, got '" +
                  item.substr(colon + 1) + "'");
    mix.star_weight[size_t(k)] += weight;
  }
  bool any = false;
  for (double c : mix.star_weight) any = any || c > 0;
  if (!any) throw Error("stars: no star has a positive weight in '" + spec + "'");
  return mix;
}

StarMix select_stars(int star, const std::string& stars, int dim) {
  if (!stars.empty()) return parse_stars(stars, dim);
  if (star > dim || star < -1)
    throw Error("star " + std::to_string(star) + ": no such star in dimension " + std::to_string(dim));
  return StarMix::single(star >= 0 ? star : dim);
}

EnergyResult hot_energy(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options) {
  if (mix.energy == HotEnergy::hot22) return hot22_energy(mesh, mix, options);
  // HOT_{1,1}: one pass per star (its stars are not one row of coefficients over shared monomials).
  EnergyResult total;
  if (options.grad_positions) total.grad_positions.assign(mesh.positions.size(), 0.0);
  if (options.grad_weights) total.grad_weights.assign(size_t(mesh.num_vertices()), 0.0);
  for (int k = 0; k <= mesh.dim; ++k) {
    const double c = mix.star_weight[size_t(k)];
    if (c == 0) continue;
    const EnergyResult r = hot11_energy(mesh, k, options);
    total.energy += c * r.energy;
    for (size_t i = 0; i < r.grad_positions.size(); ++i) total.grad_positions[i] += c * r.grad_positions[i];
    for (size_t i = 0; i < r.grad_weights.size(); ++i) total.grad_weights[i] += c * r.grad_weights[i];
  }
  return total;
}

namespace {
// Volume of one top simplex (signed for full-dimensional meshes, area for surface triangles) and its
// gradient in the vertex positions.
double volume_with_gradient(int dim, int amb, const double* p, double* g) {
  using detail::Vec3;
  if (dim == 3) {
    const Vec3 x0{{p[0], p[1], p[2]}}, x1{{p[3], p[4], p[5]}}, x2{{p[6], p[7], p[8]}}, x3{{p[9], p[10], p[11]}};
    const Vec3 g1 = (1.0 / 6) * detail::cross(x2 - x0, x3 - x0), g2 = (1.0 / 6) * detail::cross(x3 - x0, x1 - x0),
               g3 = (1.0 / 6) * detail::cross(x1 - x0, x2 - x0);
    const Vec3 g0 = -1.0 * (g1 + g2 + g3);
    const Vec3* gs[4] = {&g0, &g1, &g2, &g3};
    for (int b = 0; b < 4; ++b)
      for (int i = 0; i < 3; ++i) g[3 * b + i] = (*gs[b])[i];
    return dot(x1 - x0, g1);
  }
  if (amb == 2) {
    // A = ((x1-x0) x (x2-x0)) / 2
    g[0] = 0.5 * (p[3] - p[5]);
    g[1] = 0.5 * (p[4] - p[2]);
    g[2] = 0.5 * (p[5] - p[1]);
    g[3] = 0.5 * (p[0] - p[4]);
    g[4] = 0.5 * (p[1] - p[3]);
    g[5] = 0.5 * (p[2] - p[0]);
    return 0.5 * ((p[2] - p[0]) * (p[5] - p[1]) - (p[3] - p[1]) * (p[4] - p[0]));
  }
  const Vec3 x0{{p[0], p[1], p[2]}}, x1{{p[3], p[4], p[5]}}, x2{{p[6], p[7], p[8]}};
  const Vec3 nrm = detail::cross(x1 - x0, x2 - x0);
  const double len = std::sqrt(dot(nrm, nrm));
  const Vec3 u = (1.0 / len) * nrm;
  // dA/dx_a = (1/2) u x (x_c - x_b) for (a, b, c) cyclic
  const Vec3 ga[3] = {0.5 * detail::cross(u, x2 - x1), 0.5 * detail::cross(u, x0 - x2),
                      0.5 * detail::cross(u, x1 - x0)};
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < 3; ++i) g[3 * b + i] = ga[b][i];
  return 0.5 * len;
}
}  // namespace

EnergyResult hot_density(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options) {
  EnergyResult r = hot_energy(mesh, mix, options);
  const int d = mesh.dim, amb = mesh.ambient_dim, s = d + 1, m = mesh.num_simplices();
  std::vector<double> vol_grad(options.grad_positions ? mesh.positions.size() : 0, 0.0);
  double volume = 0;
  double pts[12], g[12];
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(v[a]), amb, pts + a * amb);
    const double vol = volume_with_gradient(d, amb, pts, g);
    if (!options.sizing) {
      volume += vol;
    } else {
      // M_rho = sum_T rho_T |T|, the same midpoint rule as the energy (simplex_sum.hpp):
      // dM_rho/dx_a = rho_T d|T|/dx_a + |T| grad rho(b_T) / (d+1)
      double grad_rho[3];
      const double rho =
          detail::density_at_barycentre(*options.sizing, s, amb, pts, options.grad_positions ? grad_rho : nullptr);
      volume += rho * vol;
      if (options.grad_positions)
        for (int a = 0; a < s; ++a)
          for (int c = 0; c < amb; ++c) g[a * amb + c] = rho * g[a * amb + c] + vol * grad_rho[c];
    }
    if (options.grad_positions)
      for (int a = 0; a < s; ++a)
        for (int c = 0; c < amb; ++c) vol_grad[size_t(v[a]) * size_t(amb) + size_t(c)] += g[a * amb + c];
  }
  if (!(volume > 0))
    throw GeometryError(options.sizing ? "HOT density: the mesh has no positive density-weighted volume"
                                       : "HOT density: the mesh has no positive volume");
  const double e = r.energy;
  r.energy = e / volume;
  for (size_t i = 0; i < r.grad_positions.size(); ++i)
    r.grad_positions[i] = (r.grad_positions[i] - r.energy * vol_grad[i]) / volume;
  for (double& gw : r.grad_weights) gw /= volume;
  return r;
}

}  // namespace hot
