#pragma once
// A uniform grid over a closed triangle surface that answers, in constant time, what the surface domain's
// exact queries (ray shooting, closest points: CGAL's AABB tree) would answer for points away from the surface:
// inside or outside, and a lower bound of the distance to the surface. Cells that the surface, grown by a
// tolerance, touches are "surface cells" (CGAL's exact triangle-box test); the other cells fall into connected
// regions (face-adjacent cells) that no surface crosses, each inside or outside as a whole, decided by one exact
// query at one of its cells. A point in a surface cell is answered from the triangles listed in the cells
// between it and the nearest other cell along an axis (exact predicates: crossings of that segment, and a
// tolerance box), and gets no answer where that is degenerate (the segment through an edge): the caller asks
// the exact query then. So the answers are the exact queries' own, only cheaper (measured in docs/design.md,
// "Surface domains").
// Plain arrays in; private to hot::cgal.
#include <cstdint>
#include <functional>
#include <vector>

namespace hot::detail {

class SurfaceGrid {
 public:
  SurfaceGrid() = default;
  // points: 3 coordinates each; triangles: 3 indices each, the first `bounding` of them the closed surface that
  // bounds the volume (the others, interfaces inside it, only make surface cells); [lo, hi] the surface's
  // bounding box; tolerance: how far from the surface a point still counts as on it (the surface is grown by
  // it); max_cells: the grid's size (cubic cells); inside: the exact inside test of a point (called once per
  // region), which counts a point within `tolerance` (a box) of a bounding triangle as inside.
  SurfaceGrid(const std::vector<double>& points, const std::vector<int>& triangles, int bounding, const double* lo,
              const double* hi, double tolerance, long max_cells, const std::function<bool(const double*)>& inside);

  // 1: inside, 0: outside, -1: in a surface cell (or outside the grid): ask the exact query.
  int side(const double* x) const;
  // side(), and in a surface cell the answer from the triangles near x; -1 only where that is degenerate or x is
  // outside the grid.
  int side_near(const double* x) const;
  // A lower bound of the distance from x to the surface (0 in and next to surface cells, and outside the grid).
  double distance_lower_bound(const double* x) const;
  long cells() const { return long(state_.size()); }
  long surface_cells() const { return surface_cells_; }

 private:
  enum State : std::uint8_t { unknown, surface, inside, outside };
  long cell_of(const double* x) const;  // -1 outside the grid
  void mark_surface(const std::vector<double>& points, const std::vector<int>& triangles, int bounding,
                    double tolerance);
  int crossings_parity(const double* x, long cell) const;
  void classify_regions(const std::function<bool(const double*)>& inside);
  void distances_to_surface();

  double lo_[3] = {0, 0, 0}, cell_ = 1;
  long n_[3] = {0, 0, 0};
  std::vector<std::uint8_t> state_;     // per cell
  std::vector<std::uint8_t> distance_;  // Chebyshev cell distance to the nearest surface cell, capped at 255
  long surface_cells_ = 0;
  double tolerance_ = 0;
  std::vector<double> points_;    // the bounding triangles' corners, 9 coordinates per triangle
  std::vector<long> list_start_;  // per cell + 1 (CSR): the bounding triangles touching the grown cell
  std::vector<int> list_;
};

}  // namespace hot::detail
