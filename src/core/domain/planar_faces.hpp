#pragma once
// Internal: the faces of a planar straight-line graph (PlanarFaces), the loops of a set of segments
// (assemble_loops) and one index per distinct point (PointIndex) — shared by the polygon domains
// (polygon_domain.cpp: their regions), the .poly reader (src/io/poly.cpp: Triangle's reading of a graph) and
// the planar mesh domains (src/cgal/surface_domain.cpp: the loops of a mesh's boundary edges).
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "exact_predicates_2d.hpp"

namespace hot {

// Signed area of a closed loop (shoelace relative to its first vertex: less cancellation far from the origin).
double loop_signed_area(const std::vector<geometry2d::Point2>& loop);

// One index per distinct point (exact coordinates), in the order first seen: polylines meet where they share
// a point.
struct PointIndex {
  std::map<std::pair<double, double>, int> index;
  std::vector<geometry2d::Point2> points;
  int operator()(const geometry2d::Point2& p) {
    auto [it, fresh] = index.emplace(std::make_pair(p.x, p.y), int(points.size()));
    if (fresh) points.push_back(p);
    return it->second;
  }
};

// The faces of a planar straight-line graph whose segments meet only at shared end vertices. They come from
// the half-edges (half-edge h = 2s + e of segment s runs from segments[h] to segments[h ^ 1]) sorted by angle
// around every vertex (exact predicates): following next(h), the half-edge leaving h's head clockwise after
// h's twin, traces the boundary cycles with their face on the left. A cycle of positive area is the outer
// boundary of a bounded face; the others (area <= 0: a component's outside, or a tree's both sides) lie in the
// face of the smallest positive cycle of another component around them.
class PlanarFaces {
 public:
  using P = geometry2d::Point2;
  // xy: x y per point; segments: pairs of point indices.
  PlanarFaces(const std::vector<double>& xy, const std::vector<int>& segments);
  int cycles() const { return int(cycles_.size()); }
  // The bounded faces: their outer cycles, in the order the half-edges find them.
  const std::vector<int>& bounded() const { return bounded_; }
  // The face (outer cycle) on the left of half-edge h; -1: the unbounded face.
  int face_left(int h) const { return face_[size_t(cycle_of_[size_t(h)])]; }
  // The bounded face around point p (not on a segment), ignoring the cycles of component `exclude`; -1: none.
  int face_around(const P& p, int exclude = -1) const;
  // A point just inside bounded face f: off the middle of its longest side, to the left, by 1e-7 of its length.
  P inner_point(int f) const;

 private:
  void trace_cycles(const std::vector<double>& xy, const std::vector<int>& segments);
  std::vector<int> cycle_of_, component_, face_, bounded_;
  std::vector<std::vector<P>> cycles_;
  std::vector<double> area_;
  std::vector<std::array<double, 4>> box_;
};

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

}  // namespace hot
