// Exterior derivatives d_k of a simplicial complex as signed incidence matrices.
#include <string>
#include <vector>

#include "hot/core/dec.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {

using Triplet = Eigen::Triplet<double>;

// Parity (+1 / -1) of the permutation sorting v[0..n-1] (distinct entries).
int sort_parity(const int* v, int n) {
  int inversions = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (v[i] > v[j]) ++inversions;
  return inversions % 2 ? -1 : 1;
}

// Id of the facet of top simplex t opposite its local vertex a.
int facet_of(const Complex& cx, int t, int a) {
  if (cx.dim == 2) return cx.top_cells[1][size_t(3 * t + (2 - a))];
  return cx.top_cells[2][size_t(4 * t + a)];
}

}  // namespace

Eigen::SparseMatrix<double> exterior_derivative(const Complex& cx, int k) {
  const int d = cx.dim;
  if (d < 2 || d > 3 || k < 0 || k >= d)
    throw Error("exterior_derivative: no d_" + std::to_string(k) + " in dimension " + std::to_string(d));
  const int rows = cx.count(k + 1), cols = cx.count(k);
  std::vector<Triplet> trip;
  trip.reserve(size_t(rows) * size_t(k + 2));
  if (k == 0) {
    // Edges are never top simplices (d >= 2): sorted, [a, b] with a < b, boundary b - a.
    for (int e = 0; e < rows; ++e) {
      trip.emplace_back(e, cx.cells[1][size_t(2 * e)], -1.0);
      trip.emplace_back(e, cx.cells[1][size_t(2 * e + 1)], 1.0);
    }
  } else if (k + 1 == d) {
    // Rows are the top simplices in their stored orientation.
    const int s = d + 1;
    for (int t = 0; t < rows; ++t) {
      const int* v = cx.cells[d].data() + size_t(s) * size_t(t);
      for (int a = 0; a < s; ++a) {
        int rest[3], n = 0;
        for (int b = 0; b < s; ++b)
          if (b != a) rest[n++] = v[b];
        const double sign = (a % 2 ? -1.0 : 1.0) * sort_parity(rest, n);
        trip.emplace_back(t, facet_of(cx, t, a), sign);
      }
    }
  } else {
    // d == 3, k == 1: sorted triangles x sorted edges, reached through the tetrahedra's local tables.
    std::vector<char> done(size_t(rows), 0);
    const int m = cx.count(3);
    for (int t = 0; t < m; ++t)
      for (int a = 0; a < 4; ++a) {
        const int f = cx.top_cells[2][size_t(4 * t + a)];
        if (done[size_t(f)]) continue;
        done[size_t(f)] = 1;
        const int* fv = cx.cells[2].data() + 3 * size_t(f);
        for (int slot = 0; slot < 3; ++slot) {
          const int e = cx.top_cells[1][size_t(6 * t + kFaceEdges3[a][slot])];
          const int* ev = cx.cells[1].data() + 2 * size_t(e);
          int missing = 0;  // position in the sorted face of the vertex not on the edge
          while (fv[missing] == ev[0] || fv[missing] == ev[1]) ++missing;
          trip.emplace_back(f, e, missing % 2 ? -1.0 : 1.0);
        }
      }
  }
  Eigen::SparseMatrix<double> D(rows, cols);
  D.setFromTriplets(trip.begin(), trip.end());
  D.makeCompressed();
  return D;
}

}  // namespace hot
