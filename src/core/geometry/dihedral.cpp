// Dihedral angles of tetrahedra (include/hot/core/dihedral.hpp).
#include "hot/core/dihedral.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"

namespace hot {

std::array<double, 6> tet_dihedral_angles(const double* p) {
  std::array<double, 6> out{};
  for (int e = 0; e < 6; ++e) {
    const int a = kEdgeVertices3[e][0], b = kEdgeVertices3[e][1];
    // The other two vertices, c and d.
    int other[2], k = 0;
    for (int v = 0; v < 4; ++v)
      if (v != a && v != b) other[k++] = v;
    double u[3], len2 = 0;
    for (int c = 0; c < 3; ++c) u[c] = p[3 * b + c] - p[3 * a + c], len2 += u[c] * u[c];
    if (!(len2 > 0)) {
      out[size_t(e)] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    // Project c - a and d - a onto the plane orthogonal to the edge: the angle between the projections is
    // the dihedral angle at the edge.
    double q[2][3];
    for (int s = 0; s < 2; ++s) {
      double r[3], dot = 0;
      for (int c = 0; c < 3; ++c) r[c] = p[3 * other[s] + c] - p[3 * a + c], dot += r[c] * u[c];
      for (int c = 0; c < 3; ++c) q[s][c] = r[c] - dot / len2 * u[c];
    }
    const double cross[3] = {q[0][1] * q[1][2] - q[0][2] * q[1][1], q[0][2] * q[1][0] - q[0][0] * q[1][2],
                             q[0][0] * q[1][1] - q[0][1] * q[1][0]};
    const double sin_part = std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
    const double cos_part = q[0][0] * q[1][0] + q[0][1] * q[1][1] + q[0][2] * q[1][2];
    out[size_t(e)] = std::atan2(sin_part, cos_part);
  }
  return out;
}

namespace {
void check_tet_mesh(const Mesh& mesh) {
  if (mesh.dim != 3 || mesh.ambient_dim != 3) throw Error("dihedral angles: expected a tetrahedral mesh in R^3");
}
}  // namespace

std::vector<double> dihedral_angles_degrees(const Mesh& mesh) {
  check_tet_mesh(mesh);
  std::vector<double> out;
  out.reserve(size_t(mesh.num_simplices()) * 6);
  double pts[12];
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    for (int a = 0; a < 4; ++a) std::copy_n(mesh.point(mesh.simplex(t)[a]), 3, pts + 3 * a);
    for (double angle : tet_dihedral_angles(pts)) out.push_back(angle * 180.0 / std::numbers::pi);
  }
  return out;
}

DihedralRange dihedral_range(const Mesh& mesh) {
  check_tet_mesh(mesh);
  DihedralRange r;
  if (mesh.num_simplices() == 0) return r;
  r.min_degrees = std::numeric_limits<double>::infinity();
  r.max_degrees = -std::numeric_limits<double>::infinity();
  double pts[12];
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    for (int a = 0; a < 4; ++a) std::copy_n(mesh.point(mesh.simplex(t)[a]), 3, pts + 3 * a);
    double lo = std::numeric_limits<double>::infinity();
    for (double angle : tet_dihedral_angles(pts)) {
      const double deg = angle * 180.0 / std::numbers::pi;
      lo = std::min(lo, deg);
      r.max_degrees = std::max(r.max_degrees, deg);
    }
    r.min_degrees = std::min(r.min_degrees, lo);
    if (lo < 10) ++r.below_10;
  }
  return r;
}

}  // namespace hot
