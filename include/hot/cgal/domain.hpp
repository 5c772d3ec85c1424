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
struct FeatureOptions {
  double angle = 60.0;
  std::string curves_file;
};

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
