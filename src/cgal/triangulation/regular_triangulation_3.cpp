// CGAL Regular_triangulation_3 (Epick, exact predicates) behind a plain-array interface.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/transform_iterator.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>

#include "regular_triangulation_internal.hpp"

namespace hot::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K, CGAL::Regular_triangulation_vertex_base_3<K>>;
// Hidden points are not needed (the caller finds them as unreferenced vertices): discard them, which
// saves a std::list per cell.
using Cb = CGAL::Triangulation_cell_base_with_info_3<
    int, K,
    CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>, CGAL::Discard_hidden_points>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using RT = CGAL::Regular_triangulation_3<K, Tds>;
using Weighted_point = K::Weighted_point_3;
using Point = K::Point_3;

}  // namespace

RawTriangulation cgal_regular_triangulation_3(std::span<const double> positions, std::span<const double> weights) {
  const std::size_t n = weights.size();
  // Range insertion with info (the input is read through an iterator, not copied first): CGAL spatially
  // sorts (BRIO + Hilbert) the points internally. Hidden points and duplicates do not become vertices;
  // the caller detects them as unreferenced. Sequential: with Parallel_tag the TDS needs tbbmalloc (not
  // linked) and, measured on the shared 2-core machine, was slower under load.
  const auto make = [&](int i) {
    const double* x = positions.data() + 3 * std::size_t(i);
    return std::make_pair(Weighted_point(Point(x[0], x[1], x[2]), weights[std::size_t(i)]), i);
  };
  RT rt;
  rt.insert(boost::make_transform_iterator(boost::counting_iterator<int>(0), make),
            boost::make_transform_iterator(boost::counting_iterator<int>(int(n)), make));

  RawTriangulation out;
  out.cgal_dimension = rt.dimension();
  if (rt.dimension() < 3) return out;

  // Number the finite cells grouped by their smallest vertex (a counting sort: the caller then only
  // orders each small group), -1 for the infinite ones; then read them into their slots.
  const std::size_t n_vertices = n;
  std::vector<int> next(n_vertices + 1, 0);
  std::size_t m = 0;
  for (auto c : rt.all_cell_handles()) {
    if (rt.is_infinite(c)) {
      c->info() = -1;
      continue;
    }
    int lo = c->vertex(0)->info();
    for (int a = 1; a < 4; ++a) lo = std::min(lo, c->vertex(a)->info());
    c->info() = lo;  // temporarily: the smallest vertex
    ++next[std::size_t(lo) + 1];
    ++m;
  }
  for (std::size_t i = 0; i < n_vertices; ++i) next[i + 1] += next[i];
  for (auto c : rt.all_cell_handles())
    if (c->info() >= 0) c->info() = next[std::size_t(c->info())]++;
  next = std::vector<int>();
  out.simplices.resize(4 * m);
  out.neighbors.resize(4 * m);

  const auto orientation = rt.geom_traits().orientation_3_object();
  for (auto c : rt.all_cell_handles()) {
    const int s = c->info();
    if (s < 0) continue;
    int* v = &out.simplices[4 * std::size_t(s)];
    int* nb = &out.neighbors[4 * std::size_t(s)];
    for (int a = 0; a < 4; ++a) {
      v[a] = c->vertex(a)->info();
      nb[a] = c->neighbor(a)->info();  // CGAL: neighbor(a) is opposite vertex(a), as in hot
    }
    // CGAL's finite cells are positively oriented; verify with the exact predicate and repair if not.
    if (orientation(c->vertex(0)->point().point(), c->vertex(1)->point().point(), c->vertex(2)->point().point(),
                    c->vertex(3)->point().point()) == CGAL::NEGATIVE) {
      std::swap(v[0], v[1]);
      std::swap(nb[0], nb[1]);
    }
  }
  return out;
}

int exact_orientation_3(const double* const* p) {
  const auto point = [&](int a) { return Point(p[a][0], p[a][1], p[a][2]); };
  return int(K().orientation_3_object()(point(0), point(1), point(2), point(3)));
}

int exact_power_side_3(const double* const* p, const double* w, const double* q, double q_weight) {
  const auto point = [&](int a) { return Weighted_point(Point(p[a][0], p[a][1], p[a][2]), w[a]); };
  const CGAL::Oriented_side side = K().power_side_of_oriented_power_sphere_3_object()(
      point(0), point(1), point(2), point(3), Weighted_point(Point(q[0], q[1], q[2]), q_weight));
  return side == CGAL::ON_NEGATIVE_SIDE ? 1 : side == CGAL::ON_POSITIVE_SIDE ? -1 : 0;
}

}  // namespace hot::detail
