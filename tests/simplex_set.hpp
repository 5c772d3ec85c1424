#pragma once
// Test helper: the top simplices of a mesh as a set of sorted vertex tuples (independent of simplex order and
// of the order of vertices within a simplex), to compare two triangulations of the same points.
#include <algorithm>
#include <set>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot::test {

inline std::set<std::vector<int>> simplex_set(const Mesh& mesh) {
  std::set<std::vector<int>> out;
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    std::vector<int> v(mesh.simplex(t), mesh.simplex(t) + mesh.dim + 1);
    std::sort(v.begin(), v.end());
    out.insert(v);
  }
  return out;
}

}  // namespace hot::test
