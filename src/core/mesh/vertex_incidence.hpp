#pragma once
// Internal: vertex -> (simplex, local slot) incidence of a mesh, in simplex order (CSR), so that per-vertex
// gathers of per-simplex quantities are deterministic and parallel over vertices.
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot::detail {

struct VertexIncidence {
  std::vector<int> offset;  // n + 1
  std::vector<int> entry;   // (d+1) * simplex + local, for the simplices of vertex i in [offset[i], offset[i+1])
  std::vector<int> fill;    // scratch of build
  VertexIncidence() = default;
  explicit VertexIncidence(const Mesh& mesh) { build(mesh); }
  // Rebuilds for mesh, reusing the storage (no allocation, hence no page faults, when the size is unchanged).
  void build(const Mesh& mesh) {
    const int n = mesh.num_vertices();
    offset.assign(size_t(n) + 1, 0);
    for (int v : mesh.simplices) ++offset[size_t(v) + 1];
    for (int i = 0; i < n; ++i) offset[size_t(i) + 1] += offset[size_t(i)];
    entry.resize(mesh.simplices.size());
    fill.assign(offset.begin(), offset.end() - 1);
    for (size_t j = 0; j < mesh.simplices.size(); ++j) entry[size_t(fill[size_t(mesh.simplices[j])]++)] = int(j);
  }
};

}  // namespace hot::detail
