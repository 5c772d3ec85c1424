#pragma once
// HOT_{1,1} energies of the stars *0 and *d (Appendix B), in 2D, 3D and on triangle surfaces in R^3, with
// analytic gradients in every vertex position and weight.
//
// Like HOT_{2,2}, both energies are sums over the flags (i,j,k(,l)) of each top simplex of the W1 cost of
// the flag's right (2D) / bi-orthogonal (3D) piece [x_i, c_ij, c_ijk(, c_ijkl)] to one of its corners:
//   *0: W(x_i; piece), legs (d, h(, H)) from x_i;     *d: W(c_T; piece), legs ((H,) h, d) from c_T.
// Each piece counts with the product of its legs' signs and W evaluated at |legs| (signed pieces when
// circumcentres fall outside), so that *d-HOT_{1,1}(T) = int_T |x - c_T| exactly, whatever the weights.
// The 1/binom(d,k) diamond factor is 1 for k = 0 and k = d. Other stars (*1, *2 in 3D) are not provided.
#include "hot/energy.hpp"
#include "hot/mesh.hpp"

namespace hot {

// int_0^a int_0^{bx/a} sqrt(x^2+y^2) dy dx for a, b >= 0 (Appendix B), with dW/da, dW/db (may be null).
double hot11_triangle_cost(double a, double b, double* dw_da = nullptr, double* dw_db = nullptr);

// int_0^a int_0^{bx/a} int_0^{cy/b} sqrt(x^2+y^2+z^2) dz dy dx for a, b, c >= 0, with its gradient
// grad[3] = (dW/da, dW/db, dW/dc) (may be null). Closed form (l = sqrt(a^2+b^2), R = sqrt(a^2+b^2+c^2)):
//   W = [abcR + ab(3a^2+b^2) asinh(c/l)]/24 + (a^4/12) [atan(ac/(bR)) - atan(c/b)]
// (Appendix B's printed form with its 'l' inside the arctangents read as b; reading it as sqrt(a^2+b^2) is
// wrong, see tests/hot11_test.cpp).
double hot11_tet_cost(double a, double b, double c, double* grad = nullptr);

// HOT_{1,1} energy of star 0 or dim of one top simplex (points: (dim+1)*ambient coordinates), with
// gradients (may be null): grad_points (dim+1)*ambient, grad_weights dim+1. Throws hot::Error for other
// stars. Returns NaN when degenerate.
double hot11_simplex_energy(int dim, int ambient, const double* points, const double* weights, int star,
                            double* grad_points, double* grad_weights);

// Mesh-level *star-HOT_{1,1} (star 0 or mesh.dim) with gradients; parallel over top simplices with a
// deterministic gather (bitwise identical with or without TBB). Honours options.ghost_facets like
// hot22_energy (flags through a ghost facet with negative H (2D: h) contribute nothing).
// Throws GeometryError on a degenerate top simplex.
EnergyResult hot11_energy(const Mesh& mesh, int star, const EnergyOptions& options = {});

}  // namespace hot
