// Combinatorics of a simplicial mesh: every k-simplex once, references from top simplices, boundary flags.
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>

#include "hot/core/geometry.hpp"

namespace hot {

namespace {

template <int K>  // K+1 vertices per sub-simplex
struct Key {
  std::array<int, K + 1> v;
  int owner;  // (number of sub-simplices per top) * top + local
  bool operator<(const Key& o) const { return v < o.v || (v == o.v && owner < o.owner); }
};

// Enumerates the K-subsimplices given by `local` (rows of K+1 local vertex ids) of every top simplex,
// assigns ids in lexicographic order of their sorted vertices, fills cells[K] and top_cells[K], and
// returns the number of top simplices sharing each one.
template <int K, size_t R>
std::vector<int> enumerate(const Mesh& mesh, const int (&local)[R][K + 1], Complex& cx) {
  const int m = mesh.num_simplices();
  std::vector<Key<K>> keys(size_t(m) * R);
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    for (size_t r = 0; r < R; ++r) {
      Key<K>& key = keys[size_t(t) * R + r];
      for (int a = 0; a <= K; ++a) key.v[size_t(a)] = v[local[r][a]];
      std::sort(key.v.begin(), key.v.end());
      key.owner = int(size_t(t) * R + r);
    }
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  cx.top_cells[K].assign(keys.size(), -1);
  std::vector<int>& cells = cx.cells[K];
  cells.clear();
  std::vector<int> cofaces;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (i == 0 || keys[i].v != keys[i - 1].v) {
      cells.insert(cells.end(), keys[i].v.begin(), keys[i].v.end());
      cofaces.push_back(0);
    }
    ++cofaces.back();
    cx.top_cells[K][size_t(keys[i].owner)] = int(cofaces.size()) - 1;
  }
  return cofaces;
}

}  // namespace

Complex build_complex(const Mesh& mesh) {
  Complex cx;
  const int d = mesh.dim, n = mesh.num_vertices(), m = mesh.num_simplices(), s = d + 1;
  cx.dim = d;
  cx.num_vertices = n;
  cx.cells[0].resize(size_t(n));
  for (int i = 0; i < n; ++i) cx.cells[0][size_t(i)] = i;
  cx.top_cells[0] = mesh.simplices;
  cx.cells[d] = mesh.simplices;
  cx.top_cells[d].resize(size_t(m));
  for (int t = 0; t < m; ++t) cx.top_cells[d][size_t(t)] = t;

  std::vector<int> facet_cofaces;
  if (d == 2) {
    facet_cofaces = enumerate<1>(mesh, kEdgeVertices2, cx);
  } else {
    enumerate<1>(mesh, kEdgeVertices3, cx);
    facet_cofaces = enumerate<2>(mesh, kFaceVertices3, cx);
  }
  // In both dimensions facet a of a top simplex is opposite local vertex a: in 2D local edge ids are
  // 01 02 12, i.e. opposite vertices 2 1 0.
  auto facet_of = [&](int t, int a) {
    if (d == 2) return cx.top_cells[1][size_t(3 * t + (2 - a))];
    return cx.top_cells[2][size_t(4 * t + a)];
  };
  const int nf = int(facet_cofaces.size());
  for (int c : facet_cofaces)
    if (c > 2) ++cx.nonmanifold_facets;
  // neighbors through facets with exactly two cofaces
  std::vector<int> first(size_t(nf), -1);
  cx.neighbors.assign(size_t(m) * size_t(s), -1);
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < s; ++a) {
      const int f = facet_of(t, a);
      if (facet_cofaces[size_t(f)] != 2) continue;
      if (first[size_t(f)] < 0) {
        first[size_t(f)] = s * t + a;
      } else {
        const int other = first[size_t(f)];
        cx.neighbors[size_t(s * t + a)] = other / s;
        cx.neighbors[size_t(other)] = t;
      }
    }
  for (int k = 0; k <= 3; ++k) cx.boundary[k].assign(size_t(k <= d ? cx.count(k) : 0), 0);
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < s; ++a) {
      const int f = facet_of(t, a);
      if (facet_cofaces[size_t(f)] != 1) continue;
      cx.boundary[d - 1][size_t(f)] = 1;
      const int* v = mesh.simplex(t);
      for (int b = 0; b < s; ++b)
        if (b != a) cx.boundary[0][size_t(v[b])] = 1;
      if (d == 3)
        for (int e = 0; e < 6; ++e)
          if (kEdgeVertices3[e][0] != a && kEdgeVertices3[e][1] != a)
            cx.boundary[1][size_t(cx.top_cells[1][size_t(6 * t + e)])] = 1;
    }
  return cx;
}

}  // namespace hot
