#pragma once
// Sizing fields: the target edge length h(x) of a graded mesh, and the densities derived from it.
//
//   point density      lambda(x) ∝ h(x)^-d      (vertices per unit volume: sampling, --vertices N as a total)
//   energy density     rho(x)    =  h(x)^-(d+2) (the weight of the CVT / ODT / HOT energies: a quadratic
//                                               transport energy at point density lambda costs ~ lambda^(-2/d)
//                                               per unit volume, so minimising  ∫ rho lambda^(-2/d)  at fixed
//                                               ∫ lambda = N gives lambda ∝ rho^(d/(d+2)) = h^-d;
//                                               docs/design.md, "Sizing fields")
//
// Only ratios of h matter to the optimiser (the vertex count is given separately); the absolute scale of h
// sets the count where the caller asks for it (vertices_for_size).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

class SizingField {
 public:
  virtual ~SizingField() = default;
  virtual int dim() const = 0;
  // h(x) > 0 at every point of the domain's bounding box (x: dim() coordinates).
  virtual double size(const double* x) const = 0;
  // h(x) and its gradient (dim() values) at x.
  virtual double size_and_gradient(const double* x, double* gradient) const = 0;
  // For reports: "0.05", "0.02 + 0.1*sqrt(x^2+y^2)", "background mesh bg.mesh (1,234 vertices)".
  virtual std::string description() const = 0;
  // true when h is the same everywhere (the optimiser then uses the plain, unweighted energies).
  virtual bool is_uniform() const { return false; }
};

// spec: a number ("0.05": uniform) or an expression of x, y (and z in 3D) (e.g. "0.02 + 0.08*sqrt(x^2+y^2)").
// Expressions: + - * / ^ (right associative), unary minus, parentheses, numbers, x y (z), pi, e, and sqrt cbrt
// exp log (ln) log2 log10 sin cos tan asin acos atan sinh cosh tanh abs min max pow atan2 hypot; their
// gradients are exact (forward-mode differentiation). An expression is evaluated where it is asked: a value
// <= 0 or not finite there throws hot::Error naming the point (check the domain's bounding-box corners and
// centre up front). Throws hot::Error with what is wrong (unknown variable, syntax error with its column, a
// non-positive size). (A background mesh file as the spec: make_sizing_field, hot/io/sizing.hpp.)
std::unique_ptr<SizingField> make_analytic_sizing(const std::string& spec, int dim);

// Sizes given at the vertices of a background mesh (triangles in the plane for dim 2, tetrahedra for dim 3),
// one per vertex, interpolated linearly (P1) in the simplex that contains the point; the nearest vertex's size
// outside the mesh. `name` names the mesh in the description ("background mesh NAME (1,234 vertices)") and
// in errors: InputError(name, 0, ...) for a mesh of another dimension, without simplices, or with a degenerate
// simplex; hot::Error when the sizes are not one positive finite value per vertex. (Read from files: a mesh
// and the .sol beside it, read_background_sizing, hot/io/sizing.hpp.)
std::unique_ptr<SizingField> make_background_sizing(const Mesh& mesh, std::vector<double> sizes, int dim,
                                                    const std::string& name);

// A uniform field of size h.
std::unique_ptr<SizingField> make_uniform_sizing(int dim, double h);

// Sizes given at points (dim coordinates each; sizes[i] at point i), spread with a bounded gradation:
// h(x) = min(h_max, min_i (sizes[i] + gradation |x - p_i|)) on the nodes of a grid of cubic cells of side
// `cell` over [lo, hi] (coarsened to at most max_nodes nodes; the propagation between nodes follows the grid's
// edges and diagonals), trilinear in each cell. The automatic sizing of thin features (Domain::thin_feature_sizes).
std::unique_ptr<SizingField> make_point_size_field(int dim, const double* lo, const double* hi,
                                                   std::span<const double> points, std::span<const double> sizes,
                                                   double h_max, double gradation, double cell,
                                                   long max_nodes = 4000000);

// min(a(x), b(x)), with the gradient of the smaller.
std::unique_ptr<SizingField> make_min_sizing(std::unique_ptr<SizingField> a, std::unique_ptr<SizingField> b);

// The energy density rho(x) = h(x)^-(d+2), d = field.dim(), and (gradient non-null: d values) its gradient
// -(d+2) rho(x) grad h(x) / h(x). The weight of the density-weighted energies (EnergyOptions::sizing) and of
// the Lloyd / ODT targets. Throws hot::Error where h is not positive and finite (naming the point).
double energy_density(const SizingField& field, const double* x, double* gradient = nullptr);

}  // namespace hot
