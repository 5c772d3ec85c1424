#pragma once
// The regions of space that a closed triangle complex cuts out: the cells of a surface that may be a soup of
// inconsistently oriented triangles, and may have edges shared by more than two triangles where volumes touch
// (a Gmsh fragment of two solids sharing a face: one triangle between the two, three or four triangles at an
// edge of the shared face). Around every edge the triangles are sorted by angle (exact orientation predicates),
// each side of a triangle is glued to the side of the next triangle around the edge that faces the same wedge,
// and the glued sides form closed shells; a shell whose oriented volume is negative bounds the region inside it,
// a positive one lies inside the innermost negative shell that contains it (by winding number) or in the
// unbounded region. So the orientation of the input triangles does not matter: each triangle learns the region
// on either side. The depth of a region is the number of triangles a path from the unbounded region crosses at
// the least; the domain is the regions of odd depth (a cavity inside a solid has depth 2, a solid touching
// another depth 1 like it). Private to hot::cgal.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace hot::detail {

struct SurfaceRegions {
  // Region 0 is the unbounded one; 1 .. count the bounded ones, numbered in the order of their first triangle.
  int count = 0;
  // Per triangle: the region on the side its normal points to (front, counter-clockwise vertices) and on the other.
  std::vector<std::array<int, 2>> sides;
  std::vector<int> depth;      // per region, 0 for the unbounded one
  std::vector<double> volume;  // per region (the unbounded one: 0)
  bool in_domain(int region) const { return depth[size_t(region)] % 2 == 1; }
};

// Throws GeometryError("NAME: ...") for an edge of one triangle only (an open surface), triangles that overlap
// along an edge (coplanar, on the same side of it) and a triangle with the same region on both sides (a face
// inside a volume); vertex numbers from `base` in the messages.
SurfaceRegions surface_regions(const std::vector<CGAL::Epick::Point_3>& points,
                               const std::vector<std::array<int, 3>>& tris, const std::string& name, int base);

// The first pair of triangles (smallest first index, then second) of a soup that meet other than in the vertices
// and edges they share (exact predicates; CGAL's box intersection for the candidates), or (-1, -1). Triangles
// sharing an edge are not tested (surface_regions refuses those that overlap).
std::pair<int, int> first_self_intersection(const std::vector<CGAL::Epick::Point_3>& points,
                                            const std::vector<std::array<int, 3>>& tris);

}  // namespace hot::detail
