// regular_triangulation(): input validation, spatial renumbering and the canonical, deterministic
// ordering of the simplices around the CGAL computation (regular_triangulation_2/3.cpp). No CGAL here.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "hot/core/error.hpp"
#include "hot/core/regularity.hpp"
#include "hot/cgal/triangulation.hpp"
#include "regular_triangulation_internal.hpp"

namespace hot {
namespace {

// Reorders the vertices of each simplex by an even permutation (orientation preserved) into a canonical
// form: the smallest vertex first, and in 3D the smallest of the remaining three second. Neighbour slots
// follow their opposite vertices.
void canonicalize(int dim, std::vector<int>& simplices, std::vector<int>& neighbors) {
  const int k = dim + 1;
  const std::size_t m = simplices.size() / std::size_t(k);
  for (std::size_t s = 0; s < m; ++s) {
    int* v = &simplices[std::size_t(k) * s];
    int* nb = &neighbors[std::size_t(k) * s];
    auto swap_slots = [&](int a, int b) {
      std::swap(v[a], v[b]);
      std::swap(nb[a], nb[b]);
    };
    if (dim == 2) {
      // Cyclic rotations of a triangle are even.
      const int p = int(std::min_element(v, v + 3) - v);
      if (p == 1) {
        swap_slots(0, 1);  // (v1 v0 v2)
        swap_slots(1, 2);  // (v1 v2 v0)
      } else if (p == 2) {
        swap_slots(0, 2);  // (v2 v1 v0)
        swap_slots(1, 2);  // (v2 v0 v1)
      }
    } else {
      const int p = int(std::min_element(v, v + 4) - v);
      if (p != 0) {
        // Transposition (0 p) followed by the transposition of the two other slots: even.
        swap_slots(0, p);
        int other[2], c = 0;
        for (int a = 1; a < 4; ++a)
          if (a != p) other[c++] = a;
        swap_slots(other[0], other[1]);
      }
      // A 3-cycle of slots 1,2,3 (even) bringing the smallest of them to slot 1.
      const int q = int(std::min_element(v + 1, v + 4) - v);
      if (q == 2) {
        swap_slots(1, 2);  // (a c b d) from (a b c d)
        swap_slots(2, 3);  // (a c d b)
      } else if (q == 3) {
        swap_slots(1, 3);  // (a d c b)
        swap_slots(2, 3);  // (a d b c)
      }
    }
  }
}

// Applies a permutation of the simplices (order[new] = old) out of place, renumbering neighbour references.
void permute_simplices(int k, const std::vector<int>& order, std::vector<int>& simplices, std::vector<int>& neighbors) {
  const std::size_t m = order.size();
  std::vector<int> rank(m);  // rank[old] = new
  for (std::size_t s = 0; s < m; ++s) rank[std::size_t(order[s])] = int(s);
  std::vector<int> sorted_simplices(simplices.size()), sorted_neighbors(neighbors.size());
  for (std::size_t s = 0; s < m; ++s) {
    const std::size_t from = std::size_t(k) * std::size_t(order[s]), to = std::size_t(k) * s;
    for (int a = 0; a < k; ++a) {
      sorted_simplices[to + std::size_t(a)] = simplices[from + std::size_t(a)];
      const int nb = neighbors[from + std::size_t(a)];
      sorted_neighbors[to + std::size_t(a)] = nb < 0 ? -1 : rank[std::size_t(nb)];
    }
  }
  simplices.swap(sorted_simplices);
  neighbors.swap(sorted_neighbors);
}

// Sorts the canonical simplices lexicographically (hence by their smallest vertex first: with a spatial
// vertex numbering, consecutive simplices are spatially close) and renumbers the neighbour references.
// The CGAL side already delivers the simplices grouped by smallest vertex, so normally only the small
// groups are reordered, in place.
void sort_simplices(int dim, int num_vertices, std::vector<int>& simplices, std::vector<int>& neighbors) {
  const int k = dim + 1;
  const std::size_t m = simplices.size() / std::size_t(k);
  auto first = [&](std::size_t s) { return simplices[std::size_t(k) * s]; };

  bool grouped = true;
  for (std::size_t s = 1; s < m && grouped; ++s) grouped = first(s - 1) <= first(s);
  if (!grouped) {  // general case: stable counting sort by the smallest vertex
    std::vector<int> next(std::size_t(num_vertices) + 1, 0);
    for (std::size_t s = 0; s < m; ++s) ++next[std::size_t(first(s)) + 1];
    for (int i = 0; i < num_vertices; ++i) next[std::size_t(i) + 1] += next[std::size_t(i)];
    std::vector<int> order(m);
    for (std::size_t s = 0; s < m; ++s) order[std::size_t(next[std::size_t(first(s))]++)] = int(s);
    permute_simplices(k, order, simplices, neighbors);
  }

  // Order each group [b, e) of equal smallest vertex by the remaining vertices.
  std::vector<int> rank(m);  // rank[old] = new
  std::iota(rank.begin(), rank.end(), 0);
  std::vector<int> local, buffer_v, buffer_n;
  auto less = [&](int a, int b) {
    const int* x = &simplices[std::size_t(k) * std::size_t(a)];
    const int* y = &simplices[std::size_t(k) * std::size_t(b)];
    return std::lexicographical_compare(x + 1, x + k, y + 1, y + k);
  };
  bool changed = false;
  for (std::size_t b = 0, e; b < m; b = e) {
    for (e = b + 1; e < m && first(e) == first(b);) ++e;
    if (e - b < 2) continue;
    local.resize(e - b);
    std::iota(local.begin(), local.end(), int(b));
    std::sort(local.begin(), local.end(), less);
    bool identity = true;
    for (std::size_t i = 0; i < local.size() && identity; ++i) identity = std::size_t(local[i]) == b + i;
    if (identity) continue;
    changed = true;
    const auto begin_v = simplices.begin() + std::ptrdiff_t(std::size_t(k) * b);
    const auto begin_n = neighbors.begin() + std::ptrdiff_t(std::size_t(k) * b);
    buffer_v.assign(begin_v, begin_v + std::ptrdiff_t(std::size_t(k) * (e - b)));
    buffer_n.assign(begin_n, begin_n + std::ptrdiff_t(std::size_t(k) * (e - b)));
    for (std::size_t i = 0; i < local.size(); ++i) {
      const std::size_t from = std::size_t(k) * (std::size_t(local[i]) - b), to = std::size_t(k) * (b + i);
      std::copy_n(buffer_v.begin() + std::ptrdiff_t(from), k, simplices.begin() + std::ptrdiff_t(to));
      std::copy_n(buffer_n.begin() + std::ptrdiff_t(from), k, neighbors.begin() + std::ptrdiff_t(to));
      rank[std::size_t(local[i])] = int(b + i);
    }
  }
  if (changed)
    for (int& nb : neighbors)
      if (nb >= 0) nb = rank[std::size_t(nb)];
}

}  // namespace

RegularTriangulation regular_triangulation(int dim, std::span<const double> positions, std::span<const double> weights,
                                           bool spatial_sort) {
  const std::string where = "regular_triangulation: ";
  if (dim != 2 && dim != 3) throw GeometryError(where + "dimension must be 2 or 3, got " + std::to_string(dim));
  if (positions.size() % std::size_t(dim) != 0)
    throw GeometryError(where + std::to_string(positions.size()) + " coordinates is not a multiple of the dimension " +
                        std::to_string(dim));
  const std::size_t n = positions.size() / std::size_t(dim);
  if (!weights.empty() && weights.size() != n)
    throw GeometryError(where + std::to_string(weights.size()) + " weights for " + std::to_string(n) + " points");
  if (n > std::size_t(std::numeric_limits<int>::max()))
    throw GeometryError(where + "too many points (" + std::to_string(n) + ")");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i])) {
      const std::size_t p = i / std::size_t(dim);
      throw GeometryError(where + "point " + std::to_string(p) + " has a non-finite coordinate (" +
                          std::string(1, "xyz"[i % std::size_t(dim)]) + " = " + std::to_string(positions[i]) + ")");
    }
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]))
      throw GeometryError(where + "point " + std::to_string(i) + " has a non-finite weight (" +
                          std::to_string(weights[i]) + ")");
  if (n < std::size_t(dim) + 1)
    throw GeometryError(where + "need at least " + std::to_string(dim + 1) + " points in " + std::to_string(dim) +
                        "D, got " + std::to_string(n));

  RegularTriangulation rt;
  if (spatial_sort) {
    rt.original_index = spatial_order(dim, positions);
  } else {
    rt.original_index.resize(n);
    std::iota(rt.original_index.begin(), rt.original_index.end(), 0);
  }
  rt.new_index.resize(n);
  for (std::size_t i = 0; i < n; ++i) rt.new_index[std::size_t(rt.original_index[i])] = int(i);

  Mesh& mesh = rt.mesh;
  mesh.dim = mesh.ambient_dim = dim;
  mesh.positions.resize(positions.size());
  mesh.weights.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t o = std::size_t(rt.original_index[i]);
    for (int c = 0; c < dim; ++c)
      mesh.positions[std::size_t(dim) * i + std::size_t(c)] = positions[std::size_t(dim) * o + std::size_t(c)];
    if (!weights.empty()) mesh.weights[i] = weights[o];
  }

  detail::RawTriangulation raw = dim == 2 ? detail::cgal_regular_triangulation_2(mesh.positions, mesh.weights)
                                          : detail::cgal_regular_triangulation_3(mesh.positions, mesh.weights);
  if (raw.cgal_dimension < dim || raw.simplices.empty()) {
    const char* what = raw.cgal_dimension <= 0   ? "coincide"
                       : raw.cgal_dimension == 1 ? "are collinear"
                                                 : "are coplanar";
    throw GeometryError(where + "all " + std::to_string(n) + " points " + what + " (their affine hull has dimension " +
                        std::to_string(std::max(raw.cgal_dimension, 0)) + " < " + std::to_string(dim) + "): no " +
                        (dim == 2 ? "triangle" : "tetrahedron") + " can be formed");
  }

  canonicalize(dim, raw.simplices, raw.neighbors);
  sort_simplices(dim, int(n), raw.simplices, raw.neighbors);
  mesh.simplices = std::move(raw.simplices);
  rt.neighbors = std::move(raw.neighbors);

  std::vector<char> referenced(n, 0);
  for (int v : mesh.simplices) referenced[std::size_t(v)] = 1;
  for (std::size_t i = 0; i < n; ++i)
    if (!referenced[i]) rt.hidden.push_back(int(i));
  return rt;
}

std::optional<RegularTriangulation> regular_triangulation_by_flips(int dim, std::span<const double> positions,
                                                                   std::span<const double> weights,
                                                                   std::span<const int> simplices,
                                                                   std::span<const int> neighbors, int max_flips,
                                                                   FlipResult* result) {
  FlipResult ignored;
  FlipResult& flips = result ? *result : ignored;
  flips = FlipResult{};
  if ((dim != 2 && dim != 3) || positions.size() % std::size_t(dim) != 0) return std::nullopt;
  const std::size_t n = positions.size() / std::size_t(dim);
  if (!weights.empty() && weights.size() != n) return std::nullopt;
  RegularTriangulation rt;
  rt.mesh.simplices.assign(simplices.begin(), simplices.end());
  rt.neighbors.assign(neighbors.begin(), neighbors.end());
  static constexpr ExactTests exact{[](int d, const double* const* p) {
                                      return d == 2 ? detail::exact_orientation_2(p) : detail::exact_orientation_3(p);
                                    },
                                    [](int d, const double* const* p, const double* w, const double* q, double wq) {
                                      return d == 2 ? detail::exact_power_side_2(p, w, q, wq)
                                                    : detail::exact_power_side_3(p, w, q, wq);
                                    }};
  flips = flip_to_regular(dim, positions, weights, rt.mesh.simplices, rt.neighbors, max_flips, &exact);
  if (flips.stop != FlipResult::Stop::done) return std::nullopt;
  canonicalize(dim, rt.mesh.simplices, rt.neighbors);
  sort_simplices(dim, int(n), rt.mesh.simplices, rt.neighbors);
  rt.mesh.dim = rt.mesh.ambient_dim = dim;
  rt.mesh.positions.assign(positions.begin(), positions.end());
  if (weights.empty())
    rt.mesh.weights.assign(n, 0.0);
  else
    rt.mesh.weights.assign(weights.begin(), weights.end());
  rt.original_index.resize(n);
  std::iota(rt.original_index.begin(), rt.original_index.end(), 0);
  rt.new_index = rt.original_index;
  return rt;
}

}  // namespace hot
