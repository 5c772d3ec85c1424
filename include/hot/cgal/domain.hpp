#pragma once
// Domains that need CGAL: the inside of closed triangle surfaces in R^3 (inside tests and closest-point
// projection through CGAL's AABB tree), and make_domain, the factory over every kind of domain.
#include <memory>
#include <string>

#include "hot/core/domain.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

// How the sharp features of a surface domain are found: edges whose triangles' normals are more than `angle`
// degrees apart (CGAL's detect_features criterion; 60 by default), or the polylines of `curves_file`
// (CGAL's polylines format: one per line, "n x1 y1 z1 ... xn yn zn") when it is not empty. The analytic box
// has its 12 edges and 8 corners whatever the options.
// fit: how the mesh's chains follow curved feature polylines.
//   chords     vertices slide along the polylines at the target spacing; the chains are chords, within the
//              sagitta h^2/8R of a curve of radius R.
//   exact      every vertex where a polyline bends (kept by Douglas-Peucker at 1e-7 of the bounding box's
//              diagonal: polyline_bends) is a corner: the chains follow the polylines exactly (Hausdorff distance
//              0 up to round-off), at the price of a vertex at every bend, finer than the target size where the
//              polylines are finely sampled.
//   automatic  make_domain builds chords; exact_features_pay then says whether exact is worth it for a vertex
//              count (the callers that know the count rebuild the domain with exact; fit_features).
enum class FeatureFit { chords, exact, automatic };
struct FeatureOptions {
  double angle = 60.0;
  std::string curves_file;
  FeatureFit fit = FeatureFit::automatic;
};

// FeatureFit::automatic's rule: exact when the pieces of the feature curves between consecutive bends (and
// ends) are, but for a tenth of them, at least kExactGap times the target size h of a uniform mesh of
// `vertices` vertices (lattice_edge). Chains that fine cost little: measured at seed 1, fandisk at 8,000
// vertices (pieces >= 0.53 h) 913 -> 952 outcentred tetrahedra, anchor (0.37 h) 1,213 -> 1,452; anchor at 2,000
// (0.23 h) 172 -> 1,253, which the rule refuses. A dense scan's polylines never pass.
inline constexpr double kExactGap = 1.0 / 3.0;
bool exact_features_pay(const Domain& domain, double vertices);
// FeatureFit::automatic resolved for a mesh of `vertices` vertices: `domain` (built by make_domain(spec,
// features)) itself, or rebuilt with exact curves when they pay. exact (non-null): whether the curves are exact.
std::unique_ptr<Domain> fit_features(std::unique_ptr<Domain> domain, const std::string& spec,
                                     const FeatureOptions& features, double vertices, bool* exact = nullptr);

// The volume inside a closed triangle surface in R^3 (mesh.dim == 2, ambient_dim == 3), or the volume a
// tetrahedral mesh fills (its boundary triangles are used). Exactly coincident vertices are merged. The
// surface must be closed (every edge in two triangles), manifold (no edge in more than two triangles, the
// triangles around every vertex one fan), consistently oriented, free of degenerate triangles and of
// self-intersections; an inward orientation is flipped. Several closed components are allowed (inside by
// the even-odd rule: a component inside another bounds a cavity). `name` prefixes error messages
// (GeometryError "NAME: ..."); vertices are numbered from `index_base` in them (1 for .obj / .mesh files).
std::unique_ptr<Domain> make_surface_domain(const Mesh& mesh, const std::string& name, int index_base = 0,
                                            const FeatureOptions& features = {});

// Reads `path` with hot::read_mesh: a surface or tet mesh in R^3 gives make_surface_domain; a planar
// triangle mesh gives the polygon domain bounded by its boundary edges.
std::unique_ptr<Domain> make_mesh_domain(const std::string& path, const FeatureOptions& features = {});

// spec: "disk", "square", "lshape" ([0,1]^2 minus (1/2,1]^2, the non-convex domain of Section 5), "ball",
// "box", or a file: .poly (Triangle polygon with holes), .xy / .txt / .csv
// (one "x y" vertex per line: a simple polygon), .off/.obj/.stl/.ply/.mesh (a closed triangle surface: the
// volume inside). Throws hot::InputError / hot::GeometryError with a clear message for an empty or
// self-intersecting polygon, an open or non-manifold surface, or an unreadable file.
std::unique_ptr<Domain> make_domain(const std::string& spec, const FeatureOptions& features = {});

}  // namespace hot
