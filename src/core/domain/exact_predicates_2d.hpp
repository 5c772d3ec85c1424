#pragma once
// Internal: exact 2D predicates (orientation by a floating-point filter backed by expansion arithmetic, exact
// barring underflow) and the segment tests built on them — what the polygon domains (polygon_domain.cpp), the
// planar faces of a segment graph (planar_faces.hpp) and the .poly reader (src/io/poly.cpp) decide with.
#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hot::geometry2d {

// A point of the plane; data() gives the x y pair the predicates take.
struct Point2 {
  double x, y;
  const double* data() const { return &x; }
};
static_assert(sizeof(Point2) == 2 * sizeof(double));

// Exact sign of the orientation of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear.
int orient(const double* a, const double* b, const double* c);
// True when the closed segments [p1,p2] and [q1,q2] share at least one point (exact).
bool segments_intersect(const double* p1, const double* p2, const double* q1, const double* q2);
// Two segments a-b and b-c meeting at b overlap beyond b (fold back onto each other; exact).
bool folds_back(const Point2& a, const Point2& b, const Point2& c);
// Even-odd crossing parity of a horizontal ray from p to +x against a closed loop (exact; the result for a
// point exactly on the loop is unspecified).
bool crosses_odd(const std::vector<Point2>& loop, const Point2& p);

// The first pair {s, t} of segments (pairs of point indices; a == b: a lone point) that meet other than at a
// shared end point — crossing, touching, overlapping, repeated, or a lone point on a segment it does not end —
// among the pairs `checked(s, t)` accepts, in the order of a sweep over their x-ranges; {-1, -1} when none.
std::pair<int, int> first_meeting(const std::vector<Point2>& pts, const std::vector<std::array<int, 2>>& segs,
                                  const std::function<bool(int, int)>& checked);

// "(x, y)" in the shortest text that reads back as the same doubles: how messages name a point.
std::string point_text(const Point2& p);

}  // namespace hot::geometry2d
