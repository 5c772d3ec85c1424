#pragma once
// Internal interface between the CGAL translation units (regular_triangulation_2/3.cpp) and the
// CGAL-free driver (regular_triangulation.cpp). Not installed; include only from src/cgal/triangulation/.
#include <span>
#include <vector>

namespace hot::detail {

// The finite top simplices of a regular triangulation, as computed by CGAL.
struct RawTriangulation {
  int cgal_dimension = 0;  // CGAL's dimension() after insertion (< dim: degenerate input)
  // (dim+1) per simplex, vertex = index of the input point; positive orientation. Grouped by ascending
  // smallest vertex (the caller relies on it only for speed).
  std::vector<int> simplices;
  std::vector<int> neighbors;  // (dim+1) per simplex, opposite-vertex convention, -1 on the convex hull
};

// positions: n*2 (n*3) finite coordinates; weights: n finite values. Vertex i is input point i.
// When cgal_dimension < dim on return, simplices/neighbors are empty.
RawTriangulation cgal_regular_triangulation_2(std::span<const double> positions, std::span<const double> weights);
RawTriangulation cgal_regular_triangulation_3(std::span<const double> positions, std::span<const double> weights);

// CGAL's exact (filtered) predicates on Epick: orientation of dim + 1 points (1, -1, 0) and the side of q of the
// power sphere (circle) of a positively oriented simplex with weights w (1 outside, -1 inside, 0 on it).
int exact_orientation_2(const double* const* p);
int exact_orientation_3(const double* const* p);
int exact_power_side_2(const double* const* p, const double* w, const double* q, double q_weight);
int exact_power_side_3(const double* const* p, const double* w, const double* q, double q_weight);

}  // namespace hot::detail
