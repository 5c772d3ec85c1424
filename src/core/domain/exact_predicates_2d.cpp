// Exact 2D predicates (exact_predicates_2d.hpp): Shewchuk's expansion arithmetic behind a floating-point
// filter, so that the tests built on them refuse every crossing or touching of segments, however slight.
#include "exact_predicates_2d.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

namespace hot::geometry2d {

namespace {

inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a, av = s - bv;
  e = (a - av) + (b - bv);
}

inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// Sign of the exact sum of n doubles (Shewchuk's grow-expansion with zero elimination: the components stay
// non-overlapping and increasing in magnitude, so the largest one carries the sign).
int exact_sign_of_sum(const double* terms, int n) {
  double h[32];
  int m = 0;
  for (int i = 0; i < n; ++i) {
    double q = terms[i];
    int k = 0;
    for (int j = 0; j < m; ++j) {
      double s, e;
      two_sum(q, h[j], s, e);
      q = s;
      if (e != 0) h[k++] = e;
    }
    if (q != 0) h[k++] = q;
    m = k;
  }
  if (m == 0) return 0;
  return h[m - 1] > 0 ? 1 : -1;
}

inline bool in_box(const double* a, const double* b, const double* c) {
  return std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
         c[1] <= std::max(a[1], b[1]);
}

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Whether the segments s and t (pairs of point indices; a == b: a lone point) meet other than at a shared end.
bool segments_meet(const std::vector<Point2>& pts, const std::array<int, 2>& s, const std::array<int, 2>& t) {
  const auto [s0, s1] = s;
  const auto [t0, t1] = t;
  const bool lone_s = s0 == s1, lone_t = t0 == t1;
  if (lone_s && lone_t) return false;
  if (lone_s || lone_t) {  // a point against a segment
    const int p = lone_s ? s0 : t0, a = lone_s ? t0 : s0, b = lone_s ? t1 : s1;
    return p != a && p != b &&
           segments_intersect(pts[size_t(a)].data(), pts[size_t(b)].data(), pts[size_t(p)].data(),
                              pts[size_t(p)].data());
  }
  if (std::minmax(s0, s1) == std::minmax(t0, t1)) return true;  // the same segment twice
  if (s0 == t0 || s0 == t1 || s1 == t0 || s1 == t1) {
    const int shared = (s0 == t0 || s0 == t1) ? s0 : s1;
    return folds_back(pts[size_t(shared == s0 ? s1 : s0)], pts[size_t(shared)], pts[size_t(shared == t0 ? t1 : t0)]);
  }
  return segments_intersect(pts[size_t(s0)].data(), pts[size_t(s1)].data(), pts[size_t(t0)].data(),
                            pts[size_t(t1)].data());
}

}  // namespace

int orient(const double* a, const double* b, const double* c) {
  const double l = (b[0] - a[0]) * (c[1] - a[1]), r = (b[1] - a[1]) * (c[0] - a[0]);
  const double det = l - r;
  const double bound = 3.3306690738754716e-16 * (std::abs(l) + std::abs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  // a.x b.y - a.x c.y - a.y b.x + a.y c.x + b.x c.y - b.y c.x, every product split exactly into two doubles
  double t[12];
  two_product(a[0], b[1], t[0], t[1]);
  two_product(-a[0], c[1], t[2], t[3]);
  two_product(-a[1], b[0], t[4], t[5]);
  two_product(a[1], c[0], t[6], t[7]);
  two_product(b[0], c[1], t[8], t[9]);
  two_product(-b[1], c[0], t[10], t[11]);
  return exact_sign_of_sum(t, 12);
}

bool segments_intersect(const double* p1, const double* p2, const double* q1, const double* q2) {
  const int o1 = orient(p1, p2, q1), o2 = orient(p1, p2, q2);
  if (o1 * o2 > 0) return false;
  const int o3 = orient(q1, q2, p1), o4 = orient(q1, q2, p2);
  if (o3 * o4 > 0) return false;
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && in_box(p1, p2, q1)) || (o2 == 0 && in_box(p1, p2, q2)) || (o3 == 0 && in_box(q1, q2, p1)) ||
         (o4 == 0 && in_box(q1, q2, p2));
}

bool folds_back(const Point2& a, const Point2& b, const Point2& c) {
  if (orient(a.data(), b.data(), c.data()) != 0) return false;
  if (a.x != b.x) return (a.x < b.x) == (c.x < b.x) && c.x != b.x;
  return (a.y < b.y) == (c.y < b.y) && c.y != b.y;
}

bool crosses_odd(const std::vector<Point2>& loop, const Point2& p) {
  bool odd = false;
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    const Point2& a = loop[i];
    const Point2& b = loop[(i + 1) % n];
    if ((a.y > p.y) == (b.y > p.y)) continue;
    const int o = orient(a.data(), b.data(), p.data());
    if (b.y > a.y ? o > 0 : o < 0) odd = !odd;
  }
  return odd;
}

std::pair<int, int> first_meeting(const std::vector<Point2>& pts, const std::vector<std::array<int, 2>>& segs,
                                  const std::function<bool(int, int)>& checked) {
  struct Box {
    double xmin, xmax, ymin, ymax;
  };
  std::vector<Box> box(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) {
    const Point2& a = pts[size_t(segs[k][0])];
    const Point2& b = pts[size_t(segs[k][1])];
    box[k] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)};
  }
  std::vector<int> order(segs.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int u, int v) { return box[size_t(u)].xmin < box[size_t(v)].xmin; });
  // Two lone points never meet: from a lone point the sweep jumps to the next segment (next_segment[i]: the first
  // position >= i holding one), so that many points at one x (copies of a point) cost no pairs among themselves.
  const auto lone = [&](int k) { return segs[size_t(k)][0] == segs[size_t(k)][1]; };
  std::vector<size_t> next_segment(order.size() + 1, order.size());
  for (size_t i = order.size(); i-- > 0;) next_segment[i] = lone(order[i]) ? next_segment[i + 1] : i;
  for (size_t u = 0; u < order.size(); ++u) {
    const bool u_lone = lone(order[u]);
    for (size_t v = u_lone ? next_segment[u + 1] : u + 1;
         v < order.size() && box[size_t(order[v])].xmin <= box[size_t(order[u])].xmax;
         v = u_lone ? next_segment[v + 1] : v + 1) {
      const int s = order[u], t = order[v];
      const Box &A = box[size_t(s)], &B = box[size_t(t)];
      if (A.ymax < B.ymin || B.ymax < A.ymin || !checked(s, t)) continue;
      if (segments_meet(pts, segs[size_t(s)], segs[size_t(t)])) return {s, t};
    }
  }
  return {-1, -1};
}

std::string point_text(const Point2& p) { return "(" + number_text(p.x) + ", " + number_text(p.y) + ")"; }

}  // namespace hot::geometry2d
