#include <algorithm>
#include <cmath>

#include "hot/core/predicates.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/stats.hpp"

namespace hot {

// Per-simplex quality fields for viewers (VTU cell data).
CellFields simplex_quality_fields(const Mesh& mesh) {
  MeshGeometry geometry(mesh);
  return simplex_quality_fields(geometry);
}

CellFields simplex_quality_fields(MeshGeometry& geometry) {
  const Mesh& mesh = geometry.mesh();
  const PrimalDual& g = geometry.primal_dual();
  const int m = mesh.num_simplices(), s = mesh.dim + 1, amb = mesh.ambient_dim;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int c = 0; c < amb; ++c) {
      lo[c] = std::min(lo[c], mesh.point(i)[c]);
      hi[c] = std::max(hi[c], mesh.point(i)[c]);
    }
  double diag = 0;
  for (int c = 0; c < amb; ++c) diag += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  diag = std::sqrt(diag);
  CellFields f;
  auto& minbary = f["min_barycentric"];
  auto& out = f["outcentered"];
  auto& offset = f["circumcenter_offset"];
  for (int t = 0; t < m; ++t) {
    const double* b = g.circumcenter_barycentric.data() + size_t(s) * size_t(t);
    const double mb = *std::min_element(b, b + s);
    minbary.push_back(mb);
    out.push_back(mb < -tolerance::kOutcentered ? 1.0 : 0.0);
    double dist2 = 0;
    for (int c = 0; c < amb; ++c) {
      double bc = 0;
      for (int a = 0; a < s; ++a) bc += mesh.point(mesh.simplex(t)[a])[c] / s;
      const double diff = g.circumcenters[size_t(t) * size_t(amb) + size_t(c)] - bc;
      dist2 += diff * diff;
    }
    offset.push_back(std::sqrt(dist2) / diag);  // |c_T - b_T| / bounding-box diagonal
  }
  return f;
}

}  // namespace hot
