#pragma once
// HOT_{1,1} energies of every star (*0 and *d: Appendix B; the middle stars *1 (2D, surfaces), *1 and *2 (3D):
// below), in 2D, 3D and on triangle surfaces in R^3, with analytic gradients in every vertex position and
// weight.
//
// Like HOT_{2,2}, both energies are sums over the flags (i,j,k(,l)) of each top simplex of the W1 cost of
// the flag's right (2D) / bi-orthogonal (3D) piece [x_i, c_ij, c_ijk(, c_ijkl)] to one of its corners:
//   *0: W(x_i; piece), legs (d, h(, H)) from x_i;     *d: W(c_T; piece), legs ((H,) h, d) from c_T.
// Each piece counts with the product of its legs' signs and W evaluated at |legs| (signed pieces when
// circumcentres fall outside), so that *d-HOT_{1,1}(T) = int_T |x - c_T| exactly, whatever the weights.
// The 1/binom(d,k) diamond factor is 1 for k = 0 and k = d.
//
// Middle stars 0 < k < d: *k-HOT_{1,1} = sum_sigma (1/binom(d,k)) |sigma| |*sigma| W1(sigma^, *sigma^), with
// sigma^, *sigma^ the normalised uniform measures on the primal k-simplex and its (signed) dual cell. Both lie
// in orthogonal affine spaces through c = c(sigma), so |x - y|^2 = |x - c|^2 + |y - c|^2 and W1 is the 1-D
// transport between the radial distributions F (of r = |x - c| on sigma) and G (of s = |y - c| on *sigma)
// under the submodular cost sqrt(r^2 + s^2): the monotone coupling is optimal,
//   W1 = int_0^1 sqrt(F^-1(t)^2 + G^-1(t)^2) dt.
// F and G are signed sums over the flag pieces seen from c (signs = products of the leg signs, as HOT_{2,2}):
//   2D edge:  primal segments d_p, d_q;            dual segments h (one per adjacent triangle)
//   3D edge:  primal segments d_p, d_q;            dual right triangles [c_e, c_f, c_T], legs (h, H)
//   3D face:  primal right triangles [c_f, c_e, x], legs (h, d);   dual segments H (one per adjacent tet)
// A segment of length L contributes mass min(s, L); a right triangle with leg a from c and b at its far end
// A(s) = s^2 th/2 (s <= a), a sqrt(s^2-a^2)/2 + s^2 (th - acos(a/s))/2 (a < s < R), ab/2 (s >= R).
// Evaluation: 2D *1 in closed form (both quantiles are piecewise linear in t; per interval the cost is the
// mean distance to the origin along a segment of the (r, s) plane, i.e. Eq. 8 of Appendix B); 3D *1/*2 by
// Gauss-Legendre per smooth piece (split at every breakpoint, smoothstep change of variable), ~1e-12
// relative. Gradients by implicit differentiation of the quantiles (dF^-1 = -dF/f), scattered back into the
// legs of every incident top simplex and chained through the flag adjoints.
//
// Signed densities (non-regular meshes, outcentred simplices whose dual cells fold over; in practice only the
// dual polygons of 3D edges): W1 is undefined for signed measures. Convention: the normalised distributions
// are those of |density|, F(s) = int_0^s |f| / int |f|, while |sigma| |*sigma| keeps the signed volumes.
// This equals the true value whenever a density has one sign (positively or negatively oriented cells,
// including every regular mesh and every 2D / 3D-face dual of a manifold mesh); it is continuous in the
// positions and weights (int_0^s |f| is continuous in the pieces, and as the signed |*sigma| -> 0 the energy
// -> 0 because W1 stays bounded by the diameter); it keeps W1 a genuine transport cost (a true metric value
// between probability measures); and its gradient has no boundary terms (|f| vanishes where f changes sign).
// Rejected: the Cambanis-Simons-Stout form E[R] + E[S] - int int rs/(r^2+s^2)^{3/2} min(1-F, 1-G) is defined
// for signed F, G but, normalised by a signed total, jumps when |*sigma| crosses 0 with a folded cell, and
// costs a 2-D integral; the running maximum of F needs plateau boundary terms in the gradient.
// Empty dual (ghost facets, zero legs): the measure is a Dirac at c. Non-manifold faces/edges (3+ cofaces)
// whose segment densities change sign: the value follows the convention, the gradient misses the plateau
// boundary term of the quantile jump.
#include <span>
#include <vector>

#include "hot/core/energy.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

// int_0^a int_0^{bx/a} sqrt(x^2+y^2) dy dx for a, b >= 0 (Appendix B), with dW/da, dW/db (may be null).
double hot11_triangle_cost(double a, double b, double* dw_da = nullptr, double* dw_db = nullptr);

// int_0^a int_0^{bx/a} int_0^{cy/b} sqrt(x^2+y^2+z^2) dz dy dx for a, b, c >= 0, with its gradient
// grad[3] = (dW/da, dW/db, dW/dc) (may be null). Closed form (l = sqrt(a^2+b^2), R = sqrt(a^2+b^2+c^2)):
//   W = [abcR + ab(3a^2+b^2) asinh(c/l)]/24 + (a^4/12) [atan(ac/(bR)) - atan(c/b)]
// (Appendix B's printed form with its 'l' inside the arctangents read as b; reading it as sqrt(a^2+b^2) is
// wrong, see tests/core/hot11_test.cpp).
double hot11_tet_cost(double a, double b, double c, double* grad = nullptr);

// HOT_{1,1} energy of one top simplex (points: (dim+1)*ambient coordinates), with gradients (may be null):
// grad_points (dim+1)*ambient, grad_weights dim+1. For the middle stars: the energy of the one-simplex mesh
// (every sigma of it on the boundary). Throws hot::Error for a star outside 0..dim. NaN when degenerate.
double hot11_simplex_energy(int dim, int ambient, const double* points, const double* weights, int star,
                            double* grad_points, double* grad_weights);

// Mesh-level *star-HOT_{1,1} (any star 0..mesh.dim) with gradients; parallel with a deterministic gather
// (bitwise identical with or without TBB). Honours options.ghost_facets like hot22_energy (flags through a
// ghost facet with negative H (2D: h) contribute nothing; for the middle stars: those dual pieces are dropped).
// The middle stars build the mesh's complex (build_complex) on every call.
// Throws GeometryError on a degenerate top simplex.
EnergyResult hot11_energy(const Mesh& mesh, int star, const EnergyOptions& options = {});

// Middle stars: the energy of every k-simplex, in build_complex(mesh).cells[star] order.
std::vector<double> hot11_cell_energies(const Mesh& mesh, int star, const EnergyOptions& options = {});

// ---- the 1-D radial transport (exposed for tests) ----
// A radial measure seen from its centre: signed segment legs, or (triangles) pairs (a, b) of signed legs of
// right triangles (leg a from the centre, b perpendicular at its far end); see above.
struct RadialMeasure {
  bool triangles = false;
  std::span<const double> legs;
};
// W1 of the |density|-normalised distributions under sqrt(r^2 + s^2) (segments/segments, triangles/segments,
// segments/triangles), with dW1/d(leg) (may be null; sized like the legs). nodes: Gauss-Legendre nodes per
// smooth piece (triangles only).
double hot11_radial_w1(const RadialMeasure& x, const RadialMeasure& y, double* grad_x = nullptr,
                       double* grad_y = nullptr, int nodes = 10);
// Signed mass within distance s of the centre.
double hot11_radial_mass(const RadialMeasure& x, double s);
// int_0^1 sqrt((r0 + u (r1 - r0))^2 + (s0 + u (s1 - s0))^2) du (closed form), grad = d/d(r0, r1, s0, s1).
double hot11_path_cost(double r0, double r1, double s0, double s1, double* grad = nullptr);

}  // namespace hot
