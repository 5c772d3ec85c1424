#pragma once
// Domains to mesh: analytic (disk, square, ball, box), polygons with holes (Triangle .poly, or a file of
// vertex coordinates for a simple polygon), and the inside of closed triangle surfaces in R^3
// (OFF/OBJ/STL/PLY; inside tests and closest-point projection through CGAL's AABB tree).
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace hot {

class Domain {
 public:
  virtual ~Domain() = default;
  virtual int dim() const = 0;
  virtual std::string name() const = 0;
  // Closed domain: boundary points count as inside (up to a relative tolerance of ~1e-12).
  virtual bool contains(const double* x) const = 0;
  // Closest point of the boundary to x (x may be inside or outside).
  virtual void project_to_boundary(const double* x, double* out) const = 0;
  virtual double volume() const = 0;            // area in 2D
  virtual double boundary_measure() const = 0;  // perimeter in 2D, area in 3D
  virtual void bounding_box(double* lo, double* hi) const = 0;
  virtual bool is_convex() const { return false; }
  // Feature points the mesh must keep a vertex on (polygon corners, cube corners, surface corners):
  // dim() coordinates each. Vertices placed there are never moved by the optimiser.
  virtual std::vector<double> corners() const { return {}; }
  // `count` points on the boundary, spread evenly (corners / sharp features first where the domain has
  // them, so that the boundary is resolved). Deterministic for a given generator state.
  virtual std::vector<double> sample_boundary(int count, std::mt19937_64& rng) const = 0;
};

// spec: "disk", "square", "lshape" ([0,1]^2 minus (1/2,1]^2, the non-convex domain of Section 5), "ball",
// "box", or a file: .poly (Triangle polygon with holes), .xy / .txt / .csv
// (one "x y" vertex per line: a simple polygon), .off/.obj/.stl/.ply (a closed triangle surface: the
// volume inside). Throws hot::InputError / hot::GeometryError with a clear message for an empty or
// self-intersecting polygon, an open or non-manifold surface, or an unreadable file.
std::unique_ptr<Domain> make_domain(const std::string& spec);

// `count` points: boundary points at the interior spacing (count * boundary share), the rest uniformly
// random inside (rejection sampling in the bounding box). Deterministic for a given seed.
std::vector<double> sample_domain(const Domain& domain, int count, std::uint64_t seed);

// `count` lattice-like points: boundary points spread evenly (Domain::sample_boundary) at the lattice's edge
// length, the inside filled with a lattice at the spacing that gives the count — hexagonal in 2D, body-centred
// cubic in 3D (the optimal quantisers' lattices, whose Delaunay simplices are well-centred) — shifted by a
// seeded random offset, keeping half a spacing from the boundary; surplus lattice points nearest to the
// boundary are dropped so the count is exact. Deterministic for a given seed. A better start for the
// optimiser than random points (fewer initialisation iterations, lower final energies: docs/design.md).
std::vector<double> lattice_sample_domain(const Domain& domain, int count, std::uint64_t seed);

}  // namespace hot
