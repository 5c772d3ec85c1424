#pragma once
// Domains to mesh: analytic (disk, square, ball, box) and polygons with holes (Triangle .poly, or a file of
// vertex coordinates for a simple polygon). The inside of closed triangle surfaces in R^3 needs CGAL:
// hot/cgal/domain.hpp (make_mesh_domain, and make_domain over every kind).
#include <cstdint>
#include <functional>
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

// The analytic domains "disk", "square", "ball", "box"; nullptr for any other name. (Every kind of domain,
// surfaces included, through make_domain in hot/cgal/domain.hpp.)
std::unique_ptr<Domain> make_analytic_domain(const std::string& name);

// Names a vertex in error messages: (loop index, vertex index in the loop) -> e.g. "vertex 7 (line 12)".
// When empty, vertices are named "vertex K" (single loop) or "vertex K of loop L", 1-based.
using VertexNamer = std::function<std::string(int loop, int index)>;

// A polygon domain (2D, with holes) from loops, each a flat list x0 y0 x1 y1 ... of its vertices in order
// (the closing segment is implicit; a last vertex repeating the first is dropped); a point is inside by the
// even-odd rule. `name` is the domain's name and the prefix of error messages. Throws GeometryError("NAME:
// ...") for: no vertices, a loop of fewer than 3 vertices, non-finite coordinates, duplicate consecutive
// vertices, a loop of zero area, a loop crossing or touching itself or another loop.
std::unique_ptr<Domain> make_polygon_domain(std::vector<std::vector<double>> loops, std::string name,
                                            const VertexNamer& namer = {});

// Reads a polygon domain file: Triangle .poly (loops from segments, hole points checked), or .xy / .txt /
// .csv (one "x y" or "x,y" vertex per line: a simple polygon). Syntax errors: InputError(path, line, ...);
// geometry errors: GeometryError("PATH: ...").
std::unique_ptr<Domain> read_polygon_domain(const std::string& path);

// `count` points: boundary points at the interior spacing (count * boundary share), the rest uniformly
// random inside (rejection sampling in the bounding box). Deterministic for a given seed.
std::vector<double> sample_domain(const Domain& domain, int count, std::uint64_t seed);

// `count` lattice-like points: boundary points spread evenly (Domain::sample_boundary) at the lattice's edge
// length, the inside filled with a lattice at the spacing that gives the count — hexagonal in 2D, body-centred
// cubic in 3D (the optimal quantisers' lattices, whose Delaunay simplices are well-centred) — shifted by a
// seeded random offset, kept away from the boundary (0.9 boundary spacings in 2D, where the boundary samples are
// 1.15 lattice edges apart; half a spacing in 3D); surplus lattice points nearest to the
// boundary are dropped so the count is exact. Deterministic for a given seed. A better start for the
// optimiser than random points (fewer initialisation iterations, lower final energies: docs/design.md).
std::vector<double> lattice_sample_domain(const Domain& domain, int count, std::uint64_t seed);

}  // namespace hot
