// CGAL Regular_triangulation_2 (Epick, exact predicates) behind a plain-array interface.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/transform_iterator.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>

#include "regular_triangulation_internal.hpp"

namespace hot::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K, CGAL::Regular_triangulation_vertex_base_2<K>>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K, CGAL::Regular_triangulation_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using RT = CGAL::Regular_triangulation_2<K, Tds>;
using Weighted_point = K::Weighted_point_2;
using Point = K::Point_2;

}  // namespace

RawTriangulation cgal_regular_triangulation_2(std::span<const double> positions, std::span<const double> weights) {
  const std::size_t n = weights.size();
  // Range insertion with info (the input is read through an iterator, not copied first): CGAL spatially
  // sorts (BRIO + Hilbert) the points internally. Hidden points and duplicates do not become (non-hidden)
  // vertices; the caller detects them as unreferenced.
  const auto make = [&](int i) {
    return std::make_pair(Weighted_point(Point(positions[2 * std::size_t(i)], positions[2 * std::size_t(i) + 1]),
                                         weights[std::size_t(i)]),
                          i);
  };
  RT rt;
  rt.insert(boost::make_transform_iterator(boost::counting_iterator<int>(0), make),
            boost::make_transform_iterator(boost::counting_iterator<int>(int(n)), make));

  RawTriangulation out;
  out.cgal_dimension = rt.dimension();
  if (rt.dimension() < 2) return out;

  // Number the finite faces grouped by their smallest vertex (a counting sort: the caller then only
  // orders each small group), -1 for the infinite ones; then read them into their slots.
  const std::size_t n_vertices = n;
  std::vector<int> next(n_vertices + 1, 0);
  std::size_t m = 0;
  for (auto f : rt.all_face_handles()) {
    if (rt.is_infinite(f)) {
      f->info() = -1;
      continue;
    }
    int lo = f->vertex(0)->info();
    for (int a = 1; a < 3; ++a) lo = std::min(lo, f->vertex(a)->info());
    f->info() = lo;  // temporarily: the smallest vertex
    ++next[std::size_t(lo) + 1];
    ++m;
  }
  for (std::size_t i = 0; i < n_vertices; ++i) next[i + 1] += next[i];
  for (auto f : rt.all_face_handles())
    if (f->info() >= 0) f->info() = next[std::size_t(f->info())]++;
  next = std::vector<int>();
  out.simplices.resize(3 * m);
  out.neighbors.resize(3 * m);

  const auto orientation = rt.geom_traits().orientation_2_object();
  for (auto f : rt.all_face_handles()) {
    const int s = f->info();
    if (s < 0) continue;
    int* v = &out.simplices[3 * std::size_t(s)];
    int* nb = &out.neighbors[3 * std::size_t(s)];
    for (int a = 0; a < 3; ++a) {
      v[a] = f->vertex(a)->info();
      nb[a] = f->neighbor(a)->info();  // CGAL: neighbor(a) is opposite vertex(a), as in hot
    }
    // CGAL's finite faces are counterclockwise; verify with the exact predicate and repair if not.
    if (orientation(f->vertex(0)->point().point(), f->vertex(1)->point().point(), f->vertex(2)->point().point()) ==
        CGAL::NEGATIVE) {
      std::swap(v[0], v[1]);
      std::swap(nb[0], nb[1]);
    }
  }
  return out;
}

int exact_orientation_2(const double* const* p) {
  const auto point = [&](int a) { return Point(p[a][0], p[a][1]); };
  return int(K().orientation_2_object()(point(0), point(1), point(2)));
}

int exact_power_side_2(const double* const* p, const double* w, const double* q, double q_weight) {
  const auto point = [&](int a) { return Weighted_point(Point(p[a][0], p[a][1]), w[a]); };
  const CGAL::Oriented_side side = K().power_side_of_oriented_power_circle_2_object()(
      point(0), point(1), point(2), Weighted_point(Point(q[0], q[1]), q_weight));
  return side == CGAL::ON_NEGATIVE_SIDE ? 1 : side == CGAL::ON_POSITIVE_SIDE ? -1 : 0;
}

}  // namespace hot::detail
