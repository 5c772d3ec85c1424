#pragma once
// HOT_{2,2} energies of every diagonal Hodge star, exactly as Appendix A writes them (its constants include
// the 1/binom(d,k) diamond factor), with analytic gradients in every vertex position and weight.
//
// Every star's energy is one sum over the flags (i,j,k(,l)) of each top simplex of a cubic monomial in the
// flag's signed distances (d, h(, H)) with one exponent 3 and the others 1; a star is a row of coefficients
// over those monomials (hot22_coefficients). Linear combinations of stars are combinations of rows.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

class SizingField;  // hot/core/sizing.hpp

// Coefficients of star k in dimension d over the monomials m = 0..d-1, where monomial m has exponent 3 on
// the flag's level-m distance (level 0: d, 1: h, 2: H) and exponent 1 on the others.
std::array<double, 3> hot22_coefficients(int dim, int star);

// Which transport cost the HOT energy uses: HOT_{2,2} (W2, Appendix A) or HOT_{1,1} (W1, Appendix B and
// include/hot/core/hot11.hpp).
enum class HotEnergy { hot22, hot11 };

// A weighted combination of stars: energy = sum_k star_weight[k] * (*k-HOT_{p,p}), p by `energy`.
struct StarMix {
  std::array<double, 4> star_weight{};
  HotEnergy energy = HotEnergy::hot22;
  static StarMix single(int k, HotEnergy energy = HotEnergy::hot22) {
    StarMix m;
    m.star_weight[size_t(k)] = 1.0;
    m.energy = energy;
    return m;
  }
};

// "hot22" / "hot11" (for reports and command lines); parse_hot_energy throws hot::Error on anything else.
const char* to_string(HotEnergy energy);
HotEnergy parse_hot_energy(const std::string& name);

// "0:1,2:0.5" (or "1"): a weighted combination of the stars of dimension `dim` (the --stars option of the
// command line; the stars={k: w} argument of the Python module). Every weight must be finite and >= 0, and
// one > 0; throws hot::Error naming the offending item otherwise.
StarMix parse_stars(const std::string& spec, int dim);

// The stars to optimise or evaluate: `stars` (parse_stars) when not empty, else star `star` alone (-1: *dim).
// Throws hot::Error "star K: no such star in dimension D" for a star outside 0..dim.
StarMix select_stars(int star, const std::string& stars, int dim);

struct EnergyResult {
  double energy = 0;                   // sum over top simplices
  std::vector<double> grad_positions;  // n * ambient_dim (empty unless requested)
  std::vector<double> grad_weights;    // n (empty unless requested)
};

struct EnergyOptions {
  bool grad_positions = true;
  bool grad_weights = true;
  bool parallel = true;  // TBB over top simplices; results are bitwise identical either way
  // Boundary handling of Section 4.1 ("ghost" dual vertices): ghost_facets[s] has bit a set when the facet
  // of top simplex s opposite its local vertex a lies on the domain boundary. The ghost dual vertex of such a
  // facet sits at the projection of c_T onto it when c_T is on the inner side (signed distance >= 0), and on
  // top of c_T otherwise, so the boundary dual edge has length max(H, 0) and the flags through that facet
  // contribute nothing when H < 0. Empty: plain Appendix A sums.
  std::span<const unsigned char> ghost_facets;
  // Density weighting (graded meshes, docs/design.md "Sizing fields"): when set, every energy is
  // sum_T rho_T E_T with rho_T = rho(barycentre of T), rho = h^-(d+2) the energy density of the field
  // (energy_density in hot/core/sizing.hpp; the field's dim() must be the ambient dimension), with exact
  // gradients (rho_T's dependence on the positions included); the middle stars of HOT_{1,1}, assembled per
  // k-simplex sigma, use rho at the barycentre of sigma. hot_density divides by M_rho = sum_T rho_T |T|.
  // Null: the plain energies (bitwise as without the option).
  const SizingField* sizing = nullptr;
};

// ghost_facets masks (see EnergyOptions) from the neighbour array of a triangulation / complex:
// bit a of mask[s] set when neighbors[(d+1)s + a] < 0.
std::vector<unsigned char> boundary_facet_masks(int dim, std::span<const int> neighbors);

// HOT_{2,2} energy of a star combination with gradients, over all top simplices of the mesh (plain
// Appendix A sums, no boundary modification; mix.energy is ignored). Throws GeometryError on a degenerate
// top simplex.
EnergyResult hot22_energy(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options = {});

// The star combination's energy, HOT_{2,2} or HOT_{1,1} as mix.energy says, with gradients.
EnergyResult hot_energy(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options = {});

// The d+1 plain energies *0..*d (entries above d are zero).
std::array<double, 4> hot22_energies(const Mesh& mesh);

// The instruction set of the packed tetrahedron kernel that hot22_energy uses on this machine: "avx512",
// "avx2" or "baseline" (the widest the CPU has; the environment variable HOT_SIMD chooses a narrower one).
// Every choice gives bitwise the same results.
std::string hot22_simd_kernel();

// Energy density HOT / |M| (HOT_{2,2} or HOT_{1,1} as mix.energy says) with its gradient (|M| = sum of
// top-simplex volumes; with options.sizing, HOT_rho / M_rho, M_rho = sum_T rho_T |T|).
EnergyResult hot_density(const Mesh& mesh, const StarMix& mix, const EnergyOptions& options = {});

// Energy of one top simplex (points: (dim+1)*ambient coordinates), with gradients (may be null):
// grad_points (dim+1)*ambient, grad_weights dim+1. ghost_facets: bit a set when the facet opposite local
// vertex a is a boundary facet with a ghost dual vertex (see EnergyOptions). Returns NaN when degenerate.
double hot22_simplex_energy(int dim, int ambient, const double* points, const double* weights,
                            const std::array<double, 3>& coefficients, double* grad_points, double* grad_weights,
                            unsigned ghost_facets = 0);

}  // namespace hot
