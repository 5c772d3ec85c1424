#pragma once
// Domains to mesh: analytic (disk, square, ball, box) and polygons with holes, from arrays. Their files
// (Triangle .poly, a file of vertex coordinates for a simple polygon, feature polylines): hot/io/domain.hpp.
// The inside of closed triangle surfaces in R^3 needs CGAL: hot/cgal/domain.hpp (make_mesh_domain, and
// make_domain over every kind).
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <span>
#include <vector>

#include "hot/core/mesh.hpp"
#include "hot/core/sizing.hpp"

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
  // A lower bound of the distance from x to the boundary (and so to every feature curve on it), for the
  // queries that only ask whether a point is near the boundary: 0 when the domain does not know one (and for
  // the 2D constraints inside polygon domains, which it does not bound). Surface domains answer from a grid.
  virtual double boundary_distance_lower_bound(const double* x) const {
    (void)x;
    return 0;
  }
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
  // `count` independent random points on what sample_boundary samples, uniform in its measure (the Monte Carlo
  // sample of boundary integrals, vertices_for_size). By default sample_boundary's points.
  virtual std::vector<double> random_boundary_points(int count, std::mt19937_64& rng) const {
    return sample_boundary(count, rng);
  }

  // ---- Strata of the boundary (sharp features) ----
  // The boundary is split into corners (corners(): never moved), feature curves (3D only: polylines between
  // corners, or closed loops, along sharp edges) and patches (the pieces between them: in 2D the polygon
  // sides between corners, in 3D the faces between feature curves). The optimiser keeps every vertex on its
  // stratum (Section 4.1's reprojection applied per stratum): a vertex on a curve slides along that curve, a
  // vertex on a patch slides on that patch. A domain without features has one patch, its whole boundary.
  //
  // Feature curves as polylines, dim() coordinates per point; a closed loop repeats its first point last.
  // In 3D they lie on the boundary (sharp edges). In 2D they are constraints inside the domain (the .poly
  // segments with the domain on both sides: material interfaces, cracks), whose vertices slide along them
  // like boundary vertices along the boundary, and whose ends and junctions are corners.
  virtual std::vector<std::vector<double>> feature_curves() const { return {}; }
  // Total length of the feature curves inside the domain (2D; 0 in 3D, where curves lie on the boundary).
  // sample_boundary spreads its points over the boundary and these curves at one spacing.
  virtual double interior_curve_length() const { return 0; }
  // Regions, for the mesh's simplex refs (Mesh::simplex_refs; assign_region_refs): in 2D the pieces the
  // constraints cut the domain into, numbered 1, 2, ..., or a .poly's regional attributes (0 where none is
  // given). has_regions: whether there is more than one region or any attribute (else no refs are written).
  virtual bool has_regions() const { return false; }
  // Refs of the mesh edges along the boundary and the constraints (2D; Mesh::boundary_faces): a .poly's
  // segment markers, else 1 on the boundary and 2 on a constraint. edge_ref: the ref of mesh edge ab (a
  // boundary edge of the mesh when `boundary`), -1 when it lies along no constraint. has_edge_refs: whether
  // the domain gives them (constraints, regions or markers), else no edges are written.
  virtual bool has_edge_refs() const { return false; }
  virtual int edge_ref(const double* a, const double* b, bool boundary) const {
    (void)a, (void)b;
    return boundary ? 1 : -1;
  }
  virtual int region_of(const double* x) const {
    (void)x;
    return 0;
  }
  // Refs of the boundary faces (3D; Mesh::boundary_faces): the ref of the boundary patch closest to x (a surface
  // domain's patch: its input ref, an STL solid's number, a Gmsh physical surface's tag, a Medit ref, else the
  // patch's number from 1). has_face_refs: whether the domain gives them (else no boundary faces are written).
  virtual bool has_face_refs() const { return false; }
  virtual int face_ref(const double* x) const {
    (void)x;
    return 1;
  }
  // The ref of a triangle between two regions at x (the interface's input ref).
  virtual int interface_ref(const double* x) const { return face_ref(x); }
  // Interfaces (3D surface domains of several volumes: the surfaces between two of them, inside the domain). They
  // are patches too, numbered after the boundary's (patch_count() counts both, project_to_patch projects onto
  // either): the optimiser keeps vertices on them as on the boundary, and the mesh conforms to them.
  // interface_area: their total area (sampled with the boundary); nearest_interface: the patch of the interface
  // point closest to x and that point (q), or -1 when there is none within sqrt(within2).
  virtual double interface_area() const { return 0; }
  virtual int nearest_interface(const double* x, double within2, double* q) const {
    (void)x, (void)within2, (void)q;
    return -1;
  }
  // The names of the refs it gives (Mesh::ref_names: (2, face ref) and (3, region) -> name), where the input named
  // them (Gmsh physical groups).
  virtual std::map<std::pair<int, int>, std::string> ref_names() const { return {}; }
  // FeatureFit::exact after the fact (fit_features): a domain that can make every bend of its feature curves a
  // corner in place does (true), as if built with it; else false and the caller builds it again.
  virtual bool refit_features_exactly() { return false; }
  // What making the domain repaired or decided, for people (e.g. "oriented 12 triangles the other way round").
  virtual std::vector<std::string> notes() const { return {}; }
  // The features thinner than h (surface domains; the local feature size where it is below h), as (x, y, z,
  // size) per sample point: the thickness of a wall or plate at its surface (the distance to the opposite surface
  // along a direction within 30 degrees of both inward normals). Empty when there are none. (Not the width of a
  // strip between two feature curves, a chamfer or fillet narrower than h: sized as a wall, it made the meshes
  // worse on every part measured, docs/design.md; the feature curves and the refinement keep such strips.)
  virtual std::vector<double> thin_feature_sizes(double h) const {
    (void)h;
    return {};
  }
  // The narrowest gap of the domain below `below`: the distance between two pieces of its boundary that do not
  // meet (2D polygon domains: non-adjacent segments, a hole near the outer loop, a spike near an edge), and which
  // pieces (for people) in `between`; +infinity when there is none that narrow, or the domain does not know.
  virtual double narrowest_gap(double below, std::string* between) const {
    (void)below, (void)between;
    return std::numeric_limits<double>::infinity();
  }
  virtual int patch_count() const { return 1; }
  // The closest point of the boundary to x, and the patch it is on.
  virtual int project_to_boundary_patch(const double* x, double* out) const {
    project_to_boundary(x, out);
    return 0;
  }
  // The closest point to x of (the closure of) patch `patch`.
  virtual void project_to_patch(int patch, const double* x, double* out) const {
    (void)patch;
    project_to_boundary(x, out);
  }
  // The same point, given `near`, a point of the patch close to the answer (an earlier projection of a vertex that
  // moved a little): surface domains start their search from it.
  virtual void project_to_patch_from(int patch, const double* x, const double* near, double* out) const {
    (void)near;
    project_to_patch(patch, x, out);
  }
};

// Feature curves (polylines in R^dim) with closest-point queries: the curve stratum of the optimiser.
class FeatureCurves {
 public:
  FeatureCurves() = default;
  FeatureCurves(int dim, std::vector<std::vector<double>> polylines);
  int size() const { return int(polylines_.size()); }
  int dim() const { return dim_; }
  const std::vector<double>& polyline(int curve) const { return polylines_[size_t(curve)]; }
  double length(int curve) const { return length_[size_t(curve)]; }
  bool closed(int curve) const;
  // Closest point of curve `curve` to x (out: dim values); returns the squared distance.
  double project(int curve, const double* x, double* out) const;
  // The curve closest to x (-1 when there are none), its closest point and the squared distance; the first
  // curve, and its first segment, among equally close ones (a uniform grid of the segments finds them). With
  // within2: -1 as well when no curve is within that squared distance (a query that only asks for a near curve
  // stops there).
  int nearest(const double* x, double* out, double* squared_distance,
              double within2 = std::numeric_limits<double>::infinity()) const;
  // The arc-length parameter of the closest point of curve `curve` to x (0 at its first point).
  double arc_parameter(int curve, const double* x) const;
  // The point at arc length s along curve `curve` (clamped to [0, length]).
  void point_at(int curve, double s, double* out) const;

 private:
  struct SegmentGrid;
  int nearest_by_scan(const double* x, double* out, double* squared_distance) const;
  int dim_ = 0;
  std::vector<std::vector<double>> polylines_;
  std::vector<double> length_;
  std::shared_ptr<const SegmentGrid> grid_;  // shared by copies (it only depends on the polylines)
};

// The inner vertices of a polyline (dim coordinates per point) that Douglas-Peucker simplification at
// `tolerance` keeps: the polyline through them and its two ends stays within `tolerance` of the original, so
// these are where it bends. Increasing indices (of points; a closed polyline's repeated last point excluded).
std::vector<int> polyline_bends(const std::vector<double>& polyline, int dim, double tolerance);

// How well a mesh of the domain keeps its features: every feature curve should be a chain of mesh edges
// between the mesh vertices on it (hot optimize's report; the issue's "Hausdorff distance of the mesh's
// feature edges to the domain's").
struct FeatureFidelity {
  int curves = 0;                     // feature curves of the domain
  int corners = 0, corners_kept = 0;  // the domain's corners / those with a mesh vertex on them
  int curve_vertices = 0;             // mesh vertices on a feature curve, corners excluded
  int chain_edges = 0;                // consecutive pairs of mesh vertices along the curves
  int missing_edges = 0;              // of those, the pairs that are not mesh edges
  // Two-sided Hausdorff distance between the chains' mesh edges and the curves (over the pairs that are mesh
  // edges; the chords of curved features are as far as their sagitta).
  double hausdorff = 0;
  double diagonal = 0;  // of the domain's bounding box
  double longest_chain_edge = 0;
  double longest_edge = 0;  // of the whole mesh
  // The missing pairs: mesh vertices a, b consecutive along curve `curve` (arc parameters arc_a, arc_b; on a
  // closed curve the pair may wrap past its first point, arc_b < arc_a) with no mesh edge between them.
  struct MissingChainEdge {
    int a, b, curve;
    double arc_a, arc_b;
  };
  std::vector<MissingChainEdge> missing;
  // Interfaces between volumes (3D, Domain::interface_area): their area, the area of the mesh's triangles between
  // tetrahedra of different volumes (region_of at their centroids), and those of these triangles that are off the
  // interface (a vertex farther than 1e-9 of the diagonal from it: the mesh does not conform there), each with a
  // tetrahedron on either side.
  double interface_area = 0, interface_mesh_area = 0;
  struct OffInterfaceFace {
    std::array<int, 3> v;
    int tet_a, tet_b;
  };
  std::vector<OffInterfaceFace> off_interface;
};
FeatureFidelity measure_features(const Domain& domain, const Mesh& mesh);

// Whether a mesh of the domain is one (the meshing job's check of its own output): every simplex of positive
// measure with its centroid inside (or within round-off of the boundary), its measure the domain's within what the
// boundary's facets leave out or add (each facet's measure times twice its centroid's distance to the boundary:
// the chords of a curved boundary, a cut corner; plus 1e-9 of the domain's measure), no facet of its boundary
// further from the domain's boundary than its longest edge (a hole), and, when no_hidden, every vertex in a
// simplex. Returns what is wrong ("" when nothing is), naming the first simplex or vertex at fault.
std::string mesh_misfit(const Domain& domain, const Mesh& mesh, bool no_hidden);
// The same as a check before a mesh is written: throws hot::Error ("the mesh made of D failed its check: ...").
void check_mesh_fits(const Domain& domain, const Mesh& mesh, bool no_hidden);

// Points along the feature curves at spacing ~h (the curves' end points, and any point on one of `corners`,
// excluded: corners are sampled on their own; a closed loop gets at least 3 points), at most `budget` points
// in all (coarser spacing when there is no room; none when even that does not fit). Flat, dim coordinates
// per point.
std::vector<double> sample_feature_curves(const FeatureCurves& curves, double h, long budget,
                                          const std::vector<double>& corners);
// Graded: points along the curves at the local spacing spacing(x) > 0 (each curve cut into round(N) pieces of
// equal N, N = the integral of 1 / spacing along it; closed loops at least 3), corners and curve ends excluded
// as above.
std::vector<double> sample_feature_curves(const FeatureCurves& curves,
                                          const std::function<double(const double*)>& spacing,
                                          const std::vector<double>& corners);

// The analytic domains "disk", "square", "ball", "box"; nullptr for any other name. (Every kind of domain,
// surfaces included, through make_domain in hot/cgal/domain.hpp.)
std::unique_ptr<Domain> make_analytic_domain(const std::string& name);

// The sizes of domain hot meshes: its bounding box's largest side between kSmallestDomain and kLargestDomain
// (the HOT energies grow as the fifth power of lengths: beyond these, squares and energies leave a double's
// range), and no further from the origin than kFarthestDomain times that side (its largest coordinate, in
// absolute value: beyond, its coordinates keep too few digits across it — a cube of side 1e-3 at 1,000 lost its
// volume to round-off, at 10,000 its mesh ran away). domain_extent_problem: why a domain whose bounding box is
// [lo, hi] (dim coordinates each) is refused, or "" when it is within them.
inline constexpr double kSmallestDomain = 1e-50, kLargestDomain = 1e50, kFarthestDomain = 1e5;
std::string domain_extent_problem(const double* lo, const double* hi, int dim);

// Names a vertex in error messages: (loop index, vertex index in the loop) -> e.g. "vertex 7 (line 12)".
// When empty, vertices are named "vertex K" (single loop) or "vertex K of loop L", 1-based.
using VertexNamer = std::function<std::string(int loop, int index)>;

// A polygon domain (2D, with holes) from loops, each a flat list x0 y0 x1 y1 ... of its vertices in order
// (the closing segment is implicit; a last vertex repeating the first is dropped); a point is inside by the
// even-odd rule. `name` is the domain's name and the prefix of error messages. Throws GeometryError("NAME:
// ...") for: no vertices, a loop of fewer than 3 vertices, non-finite coordinates, duplicate consecutive
// vertices, a loop of zero area, a loop crossing or touching itself or another loop.
//
// `features`: constraints inside the domain (Domain::feature_curves in 2D). Each curve a polyline (flat x y;
// closed when its last point repeats its first) inside the domain, meeting the boundary and the other curves
// only at shared vertices; `points` are fixed points inside (isolated .poly vertices). The curves' ends,
// their junctions, their vertices where they turn by more than ~5 degrees (as polygon corners) and their
// contacts with the boundary become corners. Throws GeometryError for a curve outside the domain or crossing
// the boundary or another curve.
// `regions`: x y ref per point: the region (piece of the domain between the curves) holding the point gets that
// ref, the others 0 (Triangle's regional attributes); without them, the pieces are numbered 1, 2, ...
struct PolygonFeatures {
  std::vector<std::vector<double>> curves;
  std::vector<double> points;
  std::vector<double> regions;
  std::vector<double> segment_refs;  // x1 y1 x2 y2 ref per segment: the ref of the mesh edges along it (.poly markers)
  bool empty() const { return curves.empty() && points.empty() && regions.empty() && segment_refs.empty(); }
  void add(const PolygonFeatures& other) {
    curves.insert(curves.end(), other.curves.begin(), other.curves.end());
    points.insert(points.end(), other.points.begin(), other.points.end());
    regions.insert(regions.end(), other.regions.begin(), other.regions.end());
    segment_refs.insert(segment_refs.end(), other.segment_refs.begin(), other.segment_refs.end());
  }
};

// Sets mesh.simplex_refs to the domain's region (Domain::region_of) at every simplex's centroid, when the domain
// has regions; in 2D, when the domain has edge refs, mesh.boundary_faces to the mesh's boundary edges and its
// edges along constraints, with their Domain::edge_ref; in 3D, when the domain has face refs, to the mesh's
// boundary triangles (oriented outward) and the triangles between tetrahedra of different refs, with their
// Domain::face_ref (else leaves the mesh as it is).
void assign_region_refs(const Domain& domain, Mesh& mesh);
std::unique_ptr<Domain> make_polygon_domain(std::vector<std::vector<double>> loops, std::string name,
                                            const VertexNamer& namer = {}, const PolygonFeatures& features = {});

// `count` points: boundary points at the interior spacing (count * boundary share), the rest uniformly
// random inside (rejection sampling in the bounding box). Deterministic for a given seed.
std::vector<double> sample_domain(const Domain& domain, int count, std::uint64_t seed);

// Graded sampling for a sizing field h(x) (hot/core/sizing.hpp): point density proportional to h^-d inside,
// h^-(d-1) on the boundary (corners always kept, boundary points thinned from Domain::sample_boundary's even
// pattern), scaled so that the total is `count`; interior points kept 0.3 local spacings from the boundary.
// Deterministic for a given seed.
// scale (non-null): the factor t the field was scaled by (sizes t h(x); 1 when count = vertices_for_size), the
// refinement's target (OptimizeOptions::target_size) of a graded run.
std::vector<double> sample_domain(const Domain& domain, int count, std::uint64_t seed, const SizingField& sizing,
                                  double* scale = nullptr);
// The target edge length of a uniform mesh of `vertices` vertices in the domain: the nearest-neighbour
// distance of the lattice that puts them in its volume (hexagonal: edge a, sqrt(3)/2 a^2 per point;
// body-centred cubic: sqrt(3)/2 a, a^3/2 per point).
double lattice_edge(const Domain& domain, double vertices);
// The number of vertices a mesh of the domain at the sizing field's own scale has (the --size option without
// --vertices): interior ∫ h^-d dx plus boundary ∫ h^-(d-1) dS, each point standing for a lattice cell (hexagonal /
// body-centred cubic of nearest-neighbour distance h). Monte Carlo estimate, deterministic for a given seed.
double vertices_for_size(const Domain& domain, const SizingField& sizing, std::uint64_t seed = 1);
// vertices_for_size of several fields on one set of sample points (each the same number as alone, at the cost of
// one).
std::vector<double> vertices_for_sizes(const Domain& domain, std::span<const SizingField* const> fields,
                                       std::uint64_t seed = 1);

// How closely a mesh's edge lengths follow a sizing field: the ratio length / h(midpoint) of every edge, its
// median over the mesh and in `bands` bands of equal width in log h (h ranging over the edges' midpoints), and
// the largest relative deviation of a band's median from the overall median (0: the mesh is graded exactly
// as the field, at whatever overall scale the vertex count gives).
struct SizingConformity {
  struct Band {
    double h_lo = 0, h_hi = 0, median_ratio = 0;
    int edges = 0;
  };
  int edges = 0;
  double median_ratio = 0;
  double max_ratio = 0;  // the largest length / h(midpoint)
  double worst_band_deviation = 0;
  std::vector<Band> bands;
};
SizingConformity measure_sizing(const Mesh& mesh, const SizingField& sizing, int bands = 5);
// The longest edge of the mesh over its target size: target (uniform; sizing null), or target times the field's
// h at the edge's midpoint (graded: target is the field's scale, sample_domain's scale output).
double longest_edge_over_target(const Mesh& mesh, const SizingField* sizing, double target);

// `count` lattice-like points: boundary points spread evenly (Domain::sample_boundary) at the lattice's edge
// length, the inside filled with a lattice at the spacing that gives the count — hexagonal in 2D, body-centred
// cubic in 3D (the optimal quantisers' lattices, whose Delaunay simplices are well-centred) — shifted by a
// seeded random offset, kept away from the boundary (0.9 boundary spacings in 2D, where the boundary samples are
// 1.15 lattice edges apart; half a spacing in 3D); surplus lattice points nearest to the
// boundary are dropped so the count is exact. Deterministic for a given seed. A better start for the
// optimiser than random points (fewer initialisation iterations, lower final energies: docs/design.md).
std::vector<double> lattice_sample_domain(const Domain& domain, int count, std::uint64_t seed);

}  // namespace hot
