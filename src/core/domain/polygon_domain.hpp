#pragma once
// Internal: polygon domains (2D, with holes), their file readers, and the robust 2D predicates they use.
//
// A polygon domain is a set of closed loops (an outer boundary and holes, or several disjoint pieces);
// a point is inside by the even-odd rule. The loops must be simple and pairwise disjoint: no loop may cross
// or touch itself or another loop.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"

namespace hot {

// make_polygon_domain, read_polygon_domain and VertexNamer: hot/core/domain.hpp.

// What a .poly file holds, read as Triangle reads a planar straight-line graph: the domain is the union of
// the regions its segments enclose, minus those holding a hole point; the segments bounding it form the
// loops.
struct PolyFile {
  std::vector<std::vector<double>> loops;  // flat x y per vertex, in loop order
  std::vector<std::vector<int>> loop_vertices;  // file vertex numbers of the loop vertices
  std::vector<std::vector<long>> loop_lines;    // lines of the loop vertices, in vertex_file
  std::string vertex_file;                      // the .poly, or its sibling .node when the .poly lists none
  std::vector<double> holes;               // flat x y per hole point
  std::vector<long> hole_lines;
  // Segments with the domain on both sides (maximal chains between vertices on other than two of them, or
  // closed), and vertices on no segment inside the domain: the domain's constraints.
  PolygonFeatures features;
  int dropped_segments = 0;  // segments with the domain on neither side (outside, or in a hole): ignored
};
PolyFile read_poly_file(const std::string& path);
// The same on the file's text (errors name `path`; a .poly listing no vertices still reads its sibling .node).
PolyFile parse_poly_file(const std::string& path, const std::string& text);

// Vertices of a simple polygon file (.xy / .txt / .csv), flat x y, and the line of every vertex.
std::vector<double> read_polygon_vertices(const std::string& path, std::vector<long>* lines = nullptr);

// Assembles segments (pairs of point indices 0..num_points-1) into closed loops of point indices. Every
// point must be on exactly two segments (points on none are skipped when `skip_isolated`). On failure the
// loops are empty and bad_point / bad_degree name the first offending point.
struct LoopAssembly {
  std::vector<std::vector<int>> loops;
  int bad_point = -1;
  int bad_degree = 0;
  bool ok() const { return bad_point < 0; }
};
LoopAssembly assemble_loops(int num_points, const std::vector<int>& segments, bool skip_isolated);

namespace geometry2d {
// Exact sign of the orientation of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear
// (floating-point filter, then exact expansion arithmetic; exact barring underflow).
int orient(const double* a, const double* b, const double* c);
// True when the closed segments [p1,p2] and [q1,q2] share at least one point (exact).
bool segments_intersect(const double* p1, const double* p2, const double* q1, const double* q2);
}  // namespace geometry2d

}  // namespace hot
