// Floating-point certificate that a triangulation is the regular triangulation of its vertices
// (see include/hot/core/regularity.hpp).
#include "hot/core/regularity.hpp"

#include "regularity_tests.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <array>
#include <cmath>
#include <vector>

namespace hot {

namespace {

struct Counts {
  int inverted = 0, non_convex = 0, non_regular = 0;
  Counts operator+(const Counts& o) const {
    return {inverted + o.inverted, non_convex + o.non_convex, non_regular + o.non_regular};
  }
};

template <int D>
struct Checker {
  std::span<const double> x, w;
  std::span<const int> simplices, neighbors;
  bool hull_test = true;  // false: a sub-complex, its boundary facets not tested
  static constexpr int S = D + 1;
  detail::RegularityTests<D> tests{x, w};

  const double* point(int v) const { return x.data() + size_t(v) * D; }
  const int* simplex(int t) const { return simplices.data() + size_t(t) * S; }
  int neighbor(int t, int a) const { return neighbors[size_t(t) * S + size_t(a)]; }
  static int local_index(const int* v, int vertex) {
    for (int a = 0; a < S; ++a)
      if (v[a] == vertex) return a;
    return -1;
  }
  bool oriented(const int* v) const { return tests.orientation(v) > 0; }
  bool outside_orthosphere(const int* v, int p) const { return tests.power_side(v, p) > 0; }

  Counts simplex_counts(int t) const {
    Counts out;
    const int* v = simplex(t);
    if (!oriented(v)) ++out.inverted;
    for (int a = 0; a < S; ++a) {
      const int nb = neighbor(t, a);
      if (nb >= 0) {
        if (nb < t) continue;  // each interior facet once
        const int* u = simplex(nb);
        int opposite = -1;
        for (int b = 0; b < S; ++b)
          if (local_index(v, u[b]) < 0) opposite = u[b];
        if (opposite < 0 || !outside_orthosphere(v, opposite)) ++out.non_regular;
      } else if (hull_test) {
        for (int omit = 0; omit < S; ++omit) {
          if (omit == a) continue;
          const int s = detail::adjacent_hull_facet<D>(simplices, neighbors, t, a, omit).far;
          if (s < 0 || tests.facet_side(v, a, s) <= 0) ++out.non_convex;
        }
      }
    }
    return out;
  }
};

template <int D>
RegularityCheck run(std::span<const double> x, std::span<const double> w, std::span<const int> simplices,
                    std::span<const int> neighbors, bool hull_test) {
  const Checker<D> checker{x, w, simplices, neighbors, hull_test};
  const int m = int(simplices.size() / size_t(D + 1)), n = int(x.size() / size_t(D));
  const Counts c = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, m, 1024), Counts{},
      [&](const tbb::blocked_range<int>& r, Counts acc) {
        for (int t = r.begin(); t < r.end(); ++t) acc = acc + checker.simplex_counts(t);
        return acc;
      },
      [](const Counts& a, const Counts& b) { return a + b; });
  RegularityCheck out;
  out.inverted = c.inverted;
  out.non_convex = c.non_convex;
  out.non_regular = c.non_regular;
  std::vector<char> used(size_t(n), 0);
  for (int v : simplices) used[size_t(v)] = 1;
  for (char u : used) out.unreferenced += !u;
  out.regular = m > 0 && out.inverted == 0 && out.non_convex == 0 && out.non_regular == 0 && out.unreferenced == 0;
  return out;
}

}  // namespace

RegularityCheck check_regular_triangulation(int dim, std::span<const double> positions, std::span<const double> weights,
                                            std::span<const int> simplices, std::span<const int> neighbors) {
  if (neighbors.size() != simplices.size()) return {};
  if (dim == 2) return run<2>(positions, weights, simplices, neighbors, true);
  if (dim == 3) return run<3>(positions, weights, simplices, neighbors, true);
  return {};
}

RegularityCheck check_locally_regular(int dim, std::span<const double> positions, std::span<const double> weights,
                                      std::span<const int> simplices, std::span<const int> neighbors) {
  if (neighbors.size() != simplices.size()) return {};
  if (dim == 2) return run<2>(positions, weights, simplices, neighbors, false);
  if (dim == 3) return run<3>(positions, weights, simplices, neighbors, false);
  return {};
}

}  // namespace hot
