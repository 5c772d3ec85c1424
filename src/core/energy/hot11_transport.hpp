#pragma once
// Internal: the 1-D radial transport behind the middle-star HOT_{1,1} energies (see include/hot/core/hot11.hpp for
// the definitions and the signed-measure convention).
//
// A radial measure is a signed sum of pieces seen from one centre c:
//   segments:  legs[j]                 a segment of signed length l from c, mass within distance s:
//                                      sgn(l) min(s, |l|)
//   triangles: legs[2j], legs[2j+1]    a right triangle with leg a from c and leg b perpendicular at its far
//                                      end, mass sgn(a) sgn(b) A(s; |a|, |b|) with
//                                      A = s^2 th/2 (s <= a), (a q + s^2 (th - atan(q/a)))/2 (a < s < R),
//                                      ab/2 (s >= R); th = atan(b/a), q = sqrt(s^2 - a^2), R^2 = a^2 + b^2.
#include <vector>

namespace hot::detail {

struct RadialSpan {
  bool triangles = false;
  const double* legs = nullptr;
  int count = 0;  // number of pieces
  int num_legs() const { return triangles ? 2 * count : count; }
};

// Signed total mass (sum of legs, or sum of l0 l1 / 2) and the signed mass within distance s of the centre.
double radial_total(const RadialSpan& m);
double radial_mass(const RadialSpan& m, double s);

// J(A, B) = int_0^1 |A + u (B - A)| du for A = (r0, s0), B = (r1, s1): the mean distance to the origin
// along a segment (closed form, Gauss-Legendre when the segment is short against its distance to the origin).
// grad (may be null): dJ/d(r0, r1, s0, s1).
double path_cost(double r0, double r1, double s0, double s1, double* grad);

// Reusable scratch (one per thread): no allocation per call once warm.
struct SegmentDistribution {
  int n = 0;
  std::vector<double> y, g, T;  // knots y_0 = 0 <= y_1 <= ... <= y_n, density g_k on [y_k, y_k+1], levels T_k
  std::vector<int> pos;         // pos[j]: knot index of leg j's end (1..n)
  std::vector<double> delta;    // d(int |g|)/d(leg j) across its end: sgn(l_j)(|g_pos-1| - |g_pos|)
  std::vector<int> order;
  double N = 0;  // int |g|
  void build(const double* legs, int count);
  double inverse(int k, double t) const;
};
struct TriangleDistribution {
  int n = 0;
  std::vector<double> a, b, th, R, sa, sb, sg;  // |legs|, angle, hypotenuse, leg signs, piece sign
  std::vector<double> z, sign, X, H;            // knots, sign of the density after each knot, X and int|g| at knots
  std::vector<double> tmp;
  std::vector<char> kink;
  double N = 0;
  void build(const double* legs, int count);
};
struct TransportWork {
  SegmentDistribution seg[2];
  TriangleDistribution tri;
  std::vector<double> acc0, acc1, acc2, pa, pb;
};

// W1 between the normalised radial distributions of x and y under the cost sqrt(r^2 + s^2), by the monotone
// (quantile) coupling. Supported: segments/segments (closed form per quantile interval), triangles/segments
// and segments/triangles (Gauss-Legendre per smooth piece). grad_x / grad_y (may be null): dW1/d(leg).
// `nodes`: Gauss-Legendre nodes per smooth piece (triangles only).
double radial_w1(const RadialSpan& x, const RadialSpan& y, double* grad_x, double* grad_y, TransportWork& work,
                 int nodes = 10);

}  // namespace hot::detail
