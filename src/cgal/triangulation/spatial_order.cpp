// Hilbert ordering of point sets (CGAL::hilbert_sort on indices through a property map).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/hilbert_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "hot/core/error.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Readable property maps: point index -> CGAL point, read from the flat coordinate array.
struct PointMap2 {
  using key_type = int;
  using value_type = K::Point_2;
  using reference = K::Point_2;
  using category = boost::readable_property_map_tag;
  const double* xy;
  friend K::Point_2 get(const PointMap2& m, int i) { return K::Point_2(m.xy[2 * i], m.xy[2 * i + 1]); }
};

struct PointMap3 {
  using key_type = int;
  using value_type = K::Point_3;
  using reference = K::Point_3;
  using category = boost::readable_property_map_tag;
  const double* xyz;
  friend K::Point_3 get(const PointMap3& m, int i) {
    return K::Point_3(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]);
  }
};

}  // namespace

std::vector<int> spatial_order(int dim, std::span<const double> positions) {
  if (dim != 2 && dim != 3) throw GeometryError("spatial_order: dimension must be 2 or 3, got " + std::to_string(dim));
  if (positions.size() % std::size_t(dim) != 0)
    throw GeometryError("spatial_order: " + std::to_string(positions.size()) +
                        " coordinates is not a multiple of the dimension " + std::to_string(dim));
  const std::size_t n = positions.size() / std::size_t(dim);
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i]))
      throw GeometryError("spatial_order: point " + std::to_string(i / std::size_t(dim)) +
                          " has a non-finite coordinate");

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  // hilbert_sort (median policy) shuffles with a locally seeded generator first: the result is
  // deterministic for a given input.
  if (dim == 2) {
    CGAL::Spatial_sort_traits_adapter_2<K, PointMap2> traits(PointMap2{positions.data()});
    CGAL::hilbert_sort(order.begin(), order.end(), traits, CGAL::Hilbert_sort_median_policy());
  } else {
    CGAL::Spatial_sort_traits_adapter_3<K, PointMap3> traits(PointMap3{positions.data()});
    CGAL::hilbert_sort(order.begin(), order.end(), traits, CGAL::Hilbert_sort_median_policy());
  }
  return order;
}

}  // namespace hot

namespace hot {

std::vector<int> sort_spatially(int dim, std::vector<double>& positions, std::vector<double>& weights) {
  const std::vector<int> order = spatial_order(dim, positions);
  if (!weights.empty() && weights.size() * size_t(dim) != positions.size())
    throw GeometryError("sort_spatially: " + std::to_string(weights.size()) + " weights for " +
                        std::to_string(positions.size() / size_t(dim)) + " points");
  std::vector<double> x(positions.size()), w(weights.size());
  for (size_t i = 0; i < order.size(); ++i) {
    std::copy_n(positions.begin() + long(order[i]) * dim, dim, x.begin() + long(i) * dim);
    if (!weights.empty()) w[i] = weights[size_t(order[i])];
  }
  positions.swap(x);
  weights.swap(w);
  return order;
}

}  // namespace hot
