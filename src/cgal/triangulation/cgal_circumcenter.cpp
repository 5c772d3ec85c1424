// CGAL's weighted circumcentre constructions (Epick), for comparison with hot's closed form (Eq. 7).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <string>

#include "hot/core/error.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

[[noreturn]] void degenerate(int dim, int k) {
  throw GeometryError("cgal_weighted_circumcenter: degenerate " + std::to_string(k) + "-simplex in R^" +
                      std::to_string(dim));
}

}  // namespace

void cgal_weighted_circumcenter(int dim, int k, const double* points, const double* weights, double* out) {
  if ((dim != 2 && dim != 3) || k < 0 || k > dim)
    throw GeometryError("cgal_weighted_circumcenter: need dim in {2,3} and 0 <= k <= dim, got dim=" +
                        std::to_string(dim) + ", k=" + std::to_string(k));
  if (k == 0) {
    for (int c = 0; c < dim; ++c) out[c] = points[c];
    return;
  }
  const K kernel;
  if (dim == 3 || k == 1) {
    // Construct_weighted_circumcenter_3 has overloads for 2, 3 and 4 weighted points; each returns the
    // point of the simplex's affine hull with equal power to all vertices. The 2D functor only takes 3
    // points, so an edge in 2D is embedded in the plane z = 0 and handled by the 3D 2-point overload
    // (c = p + (1/2 + (w_p - w_q) / (2|q-p|^2)) (q - p), which stays in that plane).
    K::Weighted_point_3 wp[4];
    for (int i = 0; i <= k; ++i) {
      const double* x = points + dim * i;
      wp[i] = K::Weighted_point_3(K::Point_3(x[0], x[1], dim == 3 ? x[2] : 0.0), weights[i]);
    }
    const auto construct = kernel.construct_weighted_circumcenter_3_object();
    K::Point_3 c;
    if (k == 1) {
      if (wp[0].point() == wp[1].point()) degenerate(dim, k);
      c = construct(wp[0], wp[1]);
    } else if (k == 2) {
      if (kernel.collinear_3_object()(wp[0].point(), wp[1].point(), wp[2].point())) degenerate(dim, k);
      c = construct(wp[0], wp[1], wp[2]);
    } else {
      if (kernel.coplanar_3_object()(wp[0].point(), wp[1].point(), wp[2].point(), wp[3].point())) degenerate(dim, k);
      c = construct(wp[0], wp[1], wp[2], wp[3]);
    }
    out[0] = c.x();
    out[1] = c.y();
    if (dim == 3) out[2] = c.z();
    return;
  }
  // dim == 2, k == 2.
  K::Weighted_point_2 wp[3];
  for (int i = 0; i < 3; ++i) wp[i] = K::Weighted_point_2(K::Point_2(points[2 * i], points[2 * i + 1]), weights[i]);
  if (kernel.collinear_2_object()(wp[0].point(), wp[1].point(), wp[2].point())) degenerate(dim, k);
  const K::Point_2 c = kernel.construct_weighted_circumcenter_2_object()(wp[0], wp[1], wp[2]);
  out[0] = c.x();
  out[1] = c.y();
}

}  // namespace hot
