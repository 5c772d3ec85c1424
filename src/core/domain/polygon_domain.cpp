// Polygon domains: closed loops (outer boundaries and holes), inside by the even-odd rule; readers for
// Triangle .poly files and simple-polygon vertex files (.xy / .txt / .csv).
//
// Predicates are exact (orientation by a floating-point filter backed by expansion arithmetic), so the
// self-intersection test refuses every crossing or touching, however slight. Point location and
// closest-point queries go through a uniform grid of the segments (about one segment per cell).
#include "polygon_domain.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <functional>
#include <numeric>
#include <sstream>
#include <utility>

#include "hot/core/error.hpp"

namespace hot {

// ---- exact 2D predicates ------------------------------------------------------------------------------

namespace geometry2d {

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

}  // namespace geometry2d

namespace {

using geometry2d::orient;

struct P {
  double x, y;
  const double* data() const { return &x; }
};
static_assert(sizeof(P) == 2 * sizeof(double));

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string point_text(const P& p) { return "(" + number_text(p.x) + ", " + number_text(p.y) + ")"; }

// Two segments a-b and b-c meeting at b overlap beyond b (fold back onto each other).
bool folds_back(const P& a, const P& b, const P& c) {
  if (orient(a.data(), b.data(), c.data()) != 0) return false;
  if (a.x != b.x) return (a.x < b.x) == (c.x < b.x) && c.x != b.x;
  return (a.y < b.y) == (c.y < b.y) && c.y != b.y;
}

// Even-odd crossing parity of a horizontal ray from p to +x against a closed loop (exact; the result for
// a point exactly on the loop is unspecified).
bool crosses_odd(const std::vector<P>& loop, const P& p) {
  bool odd = false;
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    const P& a = loop[i];
    const P& b = loop[(i + 1) % n];
    if ((a.y > p.y) == (b.y > p.y)) continue;
    const int o = orient(a.data(), b.data(), p.data());
    if (b.y > a.y ? o > 0 : o < 0) odd = !odd;
  }
  return odd;
}

double loop_signed_area(const std::vector<P>& loop) {
  // shoelace relative to the first vertex (less cancellation far from the origin)
  double twice = 0;
  const P& o = loop[0];
  for (size_t i = 1; i + 1 < loop.size(); ++i)
    twice += (loop[i].x - o.x) * (loop[i + 1].y - o.y) - (loop[i].y - o.y) * (loop[i + 1].x - o.x);
  return 0.5 * twice;
}

// Whether a polyline turns by more than ~5 degrees at b (from a to c): a corner.
bool turns(const P& a, const P& b, const P& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
  const double cosang = (ux * vx + uy * vy) / (std::hypot(ux, uy) * std::hypot(vx, vy));
  return cosang < 0.996;
}

// The faces of a planar straight-line graph whose segments meet only at shared end vertices. They come from
// the half-edges (half-edge h = 2s + e of segment s runs from segments[h] to segments[h ^ 1]) sorted by angle
// around every vertex (exact predicates): following next(h), the half-edge leaving h's head clockwise after
// h's twin, traces the boundary cycles with their face on the left. A cycle of positive area is the outer
// boundary of a bounded face; the others (area <= 0: a component's outside, or a tree's both sides) lie in the
// face of the smallest positive cycle of another component around them.
// One index per distinct point (exact coordinates), in the order first seen: polylines meet where they share
// a point.
struct PointIndex {
  std::map<std::pair<double, double>, int> index;
  std::vector<P> points;
  int operator()(const P& p) {
    auto [it, fresh] = index.emplace(std::make_pair(p.x, p.y), int(points.size()));
    if (fresh) points.push_back(p);
    return it->second;
  }
};

// The first pair {s, t} of segments (pairs of point indices; a == b: a lone point) that meet other than at a
// shared end point — crossing, touching, overlapping, repeated, or a lone point on a segment it does not end —
// among the pairs `checked(s, t)` accepts, in the order of a sweep over their x-ranges; {-1, -1} when none.
std::pair<int, int> first_meeting(const std::vector<P>& pts, const std::vector<std::array<int, 2>>& segs,
                                  const std::function<bool(int, int)>& checked) {
  struct Box {
    double xmin, xmax, ymin, ymax;
  };
  std::vector<Box> box(segs.size());
  for (size_t k = 0; k < segs.size(); ++k) {
    const P& a = pts[size_t(segs[k][0])];
    const P& b = pts[size_t(segs[k][1])];
    box[k] = {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)};
  }
  std::vector<int> order(segs.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int u, int v) { return box[size_t(u)].xmin < box[size_t(v)].xmin; });
  for (size_t u = 0; u < order.size(); ++u)
    for (size_t v = u + 1; v < order.size() && box[size_t(order[v])].xmin <= box[size_t(order[u])].xmax; ++v) {
      const int s = order[u], t = order[v];
      const Box &A = box[size_t(s)], &B = box[size_t(t)];
      if (A.ymax < B.ymin || B.ymax < A.ymin || !checked(s, t)) continue;
      const auto [s0, s1] = segs[size_t(s)];
      const auto [t0, t1] = segs[size_t(t)];
      const bool lone_s = s0 == s1, lone_t = t0 == t1;
      bool meet;
      if (lone_s && lone_t) {
        meet = false;
      } else if (lone_s || lone_t) {  // a point against a segment
        const int p = lone_s ? s0 : t0, a = lone_s ? t0 : s0, b = lone_s ? t1 : s1;
        meet = p != a && p != b && geometry2d::segments_intersect(pts[size_t(a)].data(), pts[size_t(b)].data(), pts[size_t(p)].data(), pts[size_t(p)].data());
      } else if (std::minmax(s0, s1) == std::minmax(t0, t1)) {
        meet = true;  // the same segment twice
      } else if (s0 == t0 || s0 == t1 || s1 == t0 || s1 == t1) {
        const int shared = (s0 == t0 || s0 == t1) ? s0 : s1;
        meet = folds_back(pts[size_t(shared == s0 ? s1 : s0)], pts[size_t(shared)], pts[size_t(shared == t0 ? t1 : t0)]);
      } else {
        meet = geometry2d::segments_intersect(pts[size_t(s0)].data(), pts[size_t(s1)].data(), pts[size_t(t0)].data(), pts[size_t(t1)].data());
      }
      if (meet) return {s, t};
    }
  return {-1, -1};
}

class PlanarFaces {
 public:
  PlanarFaces(const std::vector<double>& xy, const std::vector<int>& segments) {
    const int n = int(xy.size() / 2), m = int(segments.size() / 2);
    auto pt = [&](int v) { return P{xy[size_t(2 * v)], xy[size_t(2 * v + 1)]}; };
    auto head = [&](int h) { return segments[size_t(h ^ 1)]; };
    std::vector<std::vector<int>> out(static_cast<size_t>(n));
    for (int h = 0; h < 2 * m; ++h) out[size_t(segments[size_t(h)])].push_back(h);
    std::vector<int> pos(size_t(2 * m));
    for (int v = 0; v < n; ++v) {
      const P o = pt(v);
      auto half = [&](const P& q) { return (q.y > o.y || (q.y == o.y && q.x > o.x)) ? 0 : 1; };
      std::sort(out[size_t(v)].begin(), out[size_t(v)].end(), [&](int a, int b) {
        const P pa = pt(head(a)), pb = pt(head(b));
        const int ha = half(pa), hb = half(pb);
        if (ha != hb) return ha < hb;
        return orient(o.data(), pa.data(), pb.data()) > 0;
      });
      for (size_t k = 0; k < out[size_t(v)].size(); ++k) pos[size_t(out[size_t(v)][k])] = int(k);
    }
    auto next = [&](int h) {
      const auto& around = out[size_t(head(h))];
      const int k = pos[size_t(h ^ 1)], deg = int(around.size());
      return around[size_t((k + deg - 1) % deg)];
    };
    // connected components (union-find over the vertices)
    std::vector<int> parent(static_cast<size_t>(n));
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int v) { return parent[size_t(v)] == v ? v : parent[size_t(v)] = find(parent[size_t(v)]); };
    for (int s = 0; s < m; ++s) parent[size_t(find(segments[size_t(2 * s)]))] = find(segments[size_t(2 * s + 1)]);
    double extent = 0;
    if (n > 0) {
      double lo[2] = {xy[0], xy[1]}, hi[2] = {xy[0], xy[1]};
      for (int v = 0; v < n; ++v)
        for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], xy[size_t(2 * v + c)]), hi[c] = std::max(hi[c], xy[size_t(2 * v + c)]);
      extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    }
    cycle_of_.assign(size_t(2 * m), -1);
    for (int h0 = 0; h0 < 2 * m; ++h0) {
      if (cycle_of_[size_t(h0)] >= 0) continue;
      std::vector<P> poly;
      int h = h0;
      do {
        cycle_of_[size_t(h)] = int(cycles_.size());
        poly.push_back(pt(segments[size_t(h)]));
        h = next(h);
      } while (h != h0);
      area_.push_back(loop_signed_area(poly));
      std::array<double, 4> box{poly[0].x, poly[0].x, poly[0].y, poly[0].y};
      for (const P& q : poly) box = {std::min(box[0], q.x), std::max(box[1], q.x), std::min(box[2], q.y), std::max(box[3], q.y)};
      box_.push_back(box);
      component_.push_back(find(segments[size_t(h0)]));
      cycles_.push_back(std::move(poly));
    }
    const double tiny = 1e-13 * extent * extent;  // a tree's two sides: zero area up to round-off
    for (size_t c = 0; c < cycles_.size(); ++c)
      if (area_[c] > tiny) bounded_.push_back(int(c));
    face_.resize(cycles_.size());
    for (size_t c = 0; c < cycles_.size(); ++c) face_[c] = area_[c] > tiny ? int(c) : face_around(cycles_[c][0], component_[c]);
  }
  int cycles() const { return int(cycles_.size()); }
  // The bounded faces: their outer cycles, in the order the half-edges find them.
  const std::vector<int>& bounded() const { return bounded_; }
  // The face (outer cycle) on the left of half-edge h; -1: the unbounded face.
  int face_left(int h) const { return face_[size_t(cycle_of_[size_t(h)])]; }
  // The bounded face around point p (not on a segment), ignoring the cycles of component `exclude`; -1: none.
  int face_around(const P& p, int exclude = -1) const {
    int best = -1;
    for (int c : bounded_) {
      const auto& b = box_[size_t(c)];
      if (p.x < b[0] || p.x > b[1] || p.y < b[2] || p.y > b[3]) continue;
      if (component_[size_t(c)] != exclude && (best < 0 || area_[size_t(c)] < area_[size_t(best)]) && crosses_odd(cycles_[size_t(c)], p))
        best = c;
    }
    return best;
  }
  // A point just inside bounded face f: off the middle of its longest side, to the left, by 1e-7 of its length.
  P inner_point(int f) const {
    const auto& poly = cycles_[size_t(f)];
    size_t best = 0;
    double longest = -1;
    for (size_t k = 0; k < poly.size(); ++k) {
      const P& a = poly[k];
      const P& b = poly[(k + 1) % poly.size()];
      const double l = std::hypot(b.x - a.x, b.y - a.y);
      if (l > longest) longest = l, best = k;
    }
    const P& a = poly[best];
    const P& b = poly[(best + 1) % poly.size()];
    const double t = 1e-7;
    return {0.5 * (a.x + b.x) - t * (b.y - a.y), 0.5 * (a.y + b.y) + t * (b.x - a.x)};
  }

 private:
  std::vector<int> cycle_of_, component_, face_, bounded_;
  std::vector<std::vector<P>> cycles_;
  std::vector<double> area_;
  std::vector<std::array<double, 4>> box_;
};

class PolygonDomain final : public Domain {
 public:
  // curves: the constraints inside (split at their corners); points: corners besides the loops' own (the
  // curves' ends, junctions and kinks, their contacts with the boundary, fixed points).
  // region_points: x y ref each (a .poly's regional attributes)
  PolygonDomain(std::vector<std::vector<P>> loops, std::string name, double area, P lo, P hi,
                std::vector<std::vector<P>> curves = {}, std::vector<P> points = {}, std::vector<double> region_points = {},
                const std::vector<double>& segment_refs = {})
      : name_(std::move(name)), loops_(std::move(loops)), area_(area), lo_(lo), hi_(hi), curves_(std::move(curves)),
        points_(std::move(points)) {
    for (size_t k = 0; k + 4 < segment_refs.size(); k += 5)
      segment_ref_[segment_key({segment_refs[k], segment_refs[k + 1]}, {segment_refs[k + 2], segment_refs[k + 3]})] = int(segment_refs[k + 4]);
    for (const auto& c : curves_)
      for (size_t i = 0; i + 1 < c.size(); ++i) {
        curve_segs_.push_back({c[i], c[i + 1]});
        curve_length_ += std::hypot(c[i + 1].x - c[i].x, c[i + 1].y - c[i].y);
      }
    for (const auto& loop : loops_)
      for (size_t i = 0; i < loop.size(); ++i) {
        const P& a = loop[i];
        const P& b = loop[(i + 1) % loop.size()];
        segs_.push_back({a, b});
        perimeter_ += std::hypot(b.x - a.x, b.y - a.y);
      }
    tol_ = 1e-12 * std::max(hi_.x - lo_.x, hi_.y - lo_.y);
    convex_ = loops_.size() == 1 && loop_is_convex(loops_[0]);
    // patches: the sides between corners (a loop without corners is one patch)
    size_t first = 0;
    for (const auto& loop : loops_) {
      const size_t n = loop.size();
      size_t start = n;
      for (size_t i = 0; i < n && start == n; ++i)
        if (is_corner(loop, i) || is_point(loop[i])) start = i;
      seg_patch_.resize(first + n);
      if (start == n) {
        for (size_t i = 0; i < n; ++i) seg_patch_[first + i] = patches_;
        ++patches_;
      } else {
        for (size_t k = 0; k < n; ++k) {
          const size_t i = (start + k) % n;
          if (k > 0 && (is_corner(loop, i) || is_point(loop[i]))) ++patches_;
          seg_patch_[first + i] = patches_;  // segment i runs from vertex i to vertex i + 1
        }
        ++patches_;
      }
      first += n;
    }
    build_grid();
    if (!curves_.empty() || !region_points.empty()) build_regions(region_points);
  }

  int dim() const override { return 2; }
  bool has_regions() const override { return has_regions_; }
  bool has_edge_refs() const override { return !curves_.empty() || !segment_ref_.empty() || has_regions_; }
  int edge_ref(const double* a, const double* b, bool boundary) const override {
    const P m{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (boundary) {
      int seg = 0;
      (void)nearest(m, -1, &seg);
      const auto it = segment_ref_.find(segment_key(segs_[size_t(seg)].a, segs_[size_t(seg)].b));
      return it != segment_ref_.end() ? it->second : 1;
    }
    // along a constraint: both ends and the midpoint on one of its segments
    const double tol = 1e-9 * std::max({hi_.x - lo_.x, hi_.y - lo_.y, len});
    for (const Seg& s : curve_segs_) {
      const P pa = closest_on_segment(s, {a[0], a[1]}), pb = closest_on_segment(s, {b[0], b[1]}), pm = closest_on_segment(s, m);
      if (std::hypot(pa.x - a[0], pa.y - a[1]) <= tol && std::hypot(pb.x - b[0], pb.y - b[1]) <= tol && std::hypot(pm.x - m.x, pm.y - m.y) <= tol) {
        const auto it = segment_ref_.find(segment_key(s.a, s.b));
        return it != segment_ref_.end() ? it->second : 2;
      }
    }
    return -1;
  }
  int region_of(const double* x) const override {
    if (!faces_) return 0;
    const int f = faces_->face_around({x[0], x[1]});
    return f >= 0 ? face_ref_[size_t(f)] : 0;
  }
  std::string name() const override { return name_; }

  bool contains(const double* x) const override {
    const P p{x[0], x[1]};
    if (!(p.x >= lo_.x - tol_ && p.x <= hi_.x + tol_ && p.y >= lo_.y - tol_ && p.y <= hi_.y + tol_)) return false;
    return crossing_parity(p) || near_boundary(p);
  }

  void project_to_boundary(const double* x, double* out) const override {
    const P q = nearest({x[0], x[1]});
    out[0] = q.x, out[1] = q.y;
  }
  int patch_count() const override { return patches_; }
  int project_to_boundary_patch(const double* x, double* out) const override {
    int seg = 0;
    const P q = nearest({x[0], x[1]}, -1, &seg);
    out[0] = q.x, out[1] = q.y;
    return seg_patch_[size_t(seg)];
  }
  void project_to_patch(int patch, const double* x, double* out) const override {
    const P q = nearest({x[0], x[1]}, patch);
    out[0] = q.x, out[1] = q.y;
  }

  double volume() const override { return area_; }
  double boundary_measure() const override { return perimeter_; }
  void bounding_box(double* lo, double* hi) const override {
    lo[0] = lo_.x, lo[1] = lo_.y, hi[0] = hi_.x, hi[1] = hi_.y;
  }
  bool is_convex() const override { return convex_; }

  // Polygon vertices where the boundary turns by more than ~5 degrees.
  static bool is_corner(const std::vector<P>& loop, size_t i) {
    return turns(loop[(i + loop.size() - 1) % loop.size()], loop[i], loop[(i + 1) % loop.size()]);
  }
  bool is_point(const P& p) const {
    for (const P& q : points_)
      if (q.x == p.x && q.y == p.y) return true;
    return false;
  }
  std::vector<double> corners() const override {
    std::vector<double> out;
    for (const auto& loop : loops_)
      for (size_t i = 0; i < loop.size(); ++i)
        if (is_corner(loop, i)) out.insert(out.end(), {loop[i].x, loop[i].y});
    for (const P& q : points_) {
      bool listed = false;  // a curve's contact with the boundary at a polygon corner
      for (size_t k = 0; k < out.size() && !listed; k += 2) listed = out[k] == q.x && out[k + 1] == q.y;
      if (!listed) out.insert(out.end(), {q.x, q.y});
    }
    return out;
  }
  std::vector<std::vector<double>> feature_curves() const override {
    std::vector<std::vector<double>> out;
    for (const auto& c : curves_) {
      std::vector<double> flat;
      for (const P& p : c) flat.insert(flat.end(), {p.x, p.y});
      out.push_back(std::move(flat));
    }
    return out;
  }
  double interior_curve_length() const override { return curve_length_; }

  // Every polygon vertex, curve vertex and fixed point first (even when that is more than `count`), then
  // count - #vertices points at a common spacing h along all loops and curves: an edge of length L gets
  // round(L/h - 1) points inside it.
  std::vector<double> sample_boundary(int count, std::mt19937_64&) const override {
    std::vector<double> pts;
    for (const auto& loop : loops_)
      for (const P& v : loop) pts.insert(pts.end(), {v.x, v.y});
    // curve vertices not on a loop (a curve's ends on the boundary are loop vertices), and the fixed points
    std::vector<P> extra_vertices;
    for (const auto& c : curves_)
      for (const P& v : c) extra_vertices.push_back(v);
    extra_vertices.insert(extra_vertices.end(), points_.begin(), points_.end());
    std::sort(extra_vertices.begin(), extra_vertices.end(), [](const P& a, const P& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    extra_vertices.erase(std::unique(extra_vertices.begin(), extra_vertices.end(), [](const P& a, const P& b) { return a.x == b.x && a.y == b.y; }),
                         extra_vertices.end());
    for (const P& v : extra_vertices) {
      double q[2];
      project_to_boundary(v.data(), q);
      if (!(q[0] == v.x && q[1] == v.y)) pts.insert(pts.end(), {v.x, v.y});
    }
    std::vector<Seg> all = segs_;
    all.insert(all.end(), curve_segs_.begin(), curve_segs_.end());
    const double perimeter = perimeter_ + curve_length_;
    const long extra = long(count) - long(pts.size() / 2);
    if (extra <= 0) return pts;
    std::vector<double> len(all.size());
    for (size_t e = 0; e < all.size(); ++e) len[e] = std::hypot(all[e].b.x - all[e].a.x, all[e].b.y - all[e].a.y);
    auto inner = [&](double h) {
      double s = 0;
      for (double l : len) s += std::max(0.0, l / h - 1.0);
      return s;
    };
    // inner(h) decreases with h; inner(P / count) >= extra, inner(P) = 0
    double hlo = perimeter / double(count), hhi = perimeter;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (hlo + hhi);
      (inner(mid) > double(extra) ? hlo : hhi) = mid;
    }
    std::vector<long> k(len.size());
    std::vector<double> frac(len.size());
    long assigned = 0;
    for (size_t e = 0; e < len.size(); ++e) {
      const double r = std::max(0.0, len[e] / hhi - 1.0);
      k[e] = long(std::floor(r));
      frac[e] = r - double(k[e]);
      assigned += k[e];
    }
    std::vector<size_t> order(len.size());
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return frac[a] > frac[b]; });
    for (size_t i = 0; assigned < extra; i = (i + 1) % order.size(), ++assigned) ++k[order[i]];
    for (size_t e = 0; e < all.size(); ++e)
      for (long j = 1; j <= k[e]; ++j) {
        const double t = double(j) / double(k[e] + 1);
        const Seg& s = all[e];
        pts.insert(pts.end(), {s.a.x + t * (s.b.x - s.a.x), s.a.y + t * (s.b.y - s.a.y)});
      }
    return pts;
  }

 private:
  struct Seg {
    P a, b;
  };

  static bool loop_is_convex(const std::vector<P>& loop) {
    // a simple loop whose turns all have one sign (collinear vertices allowed) is convex
    int sign = 0;
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      const int o = orient(loop[i].data(), loop[(i + 1) % n].data(), loop[(i + 2) % n].data());
      if (o == 0) continue;
      if (sign == 0) sign = o;
      if (o != sign) return false;
    }
    return true;
  }

  // The pieces the curves cut the domain into: the faces of the graph of loops and curves that are inside,
  // numbered 1, 2, ... in the order PlanarFaces finds them, or by the region points' refs (0 for the others).
  void build_regions(const std::vector<double>& region_points) {
    PointIndex id;
    std::vector<int> segments;
    for (const auto& loop : loops_)
      for (size_t i = 0; i < loop.size(); ++i) segments.insert(segments.end(), {id(loop[i]), id(loop[(i + 1) % loop.size()])});
    for (const auto& c : curves_)
      for (size_t i = 0; i + 1 < c.size(); ++i) segments.insert(segments.end(), {id(c[i]), id(c[i + 1])});
    std::vector<double> xy;
    for (const P& p : id.points) xy.insert(xy.end(), {p.x, p.y});
    faces_ = std::make_unique<PlanarFaces>(xy, segments);
    face_ref_.assign(size_t(faces_->cycles()), 0);
    int inside = 0;
    for (int f : faces_->bounded()) {
      const P q = faces_->inner_point(f);
      if (contains(q.data())) face_ref_[size_t(f)] = ++inside;
    }
    if (!region_points.empty()) {
      std::vector<int> given(face_ref_.size(), 0);
      for (size_t k = 0; k + 2 < region_points.size(); k += 3) {
        const int f = faces_->face_around({region_points[k], region_points[k + 1]});
        if (f >= 0 && face_ref_[size_t(f)] > 0) given[size_t(f)] = int(region_points[k + 2]);
      }
      face_ref_ = std::move(given);
    }
    has_regions_ = inside > 1 || !region_points.empty();
  }

  // grid cell of a coordinate, clamped (also for far-away or NaN coordinates)
  static int cell_of(double v, double lo, double size, int n) {
    const double t = (v - lo) / size;
    if (!(t > 0)) return 0;
    if (t >= double(n)) return n - 1;
    return int(t);
  }
  int col(double x) const { return cell_of(x, lo_.x, cw_, nx_); }
  int row(double y) const { return cell_of(y, lo_.y, ch_, ny_); }

  void build_grid() {
    const double W = hi_.x - lo_.x, H = hi_.y - lo_.y;
    const double s = std::sqrt(W * H / double(segs_.size()));
    nx_ = int(std::clamp(std::ceil(W / s), 1.0, 2048.0));
    ny_ = int(std::clamp(std::ceil(H / s), 1.0, 2048.0));
    cw_ = W / nx_, ch_ = H / ny_;
    cells_.assign(size_t(nx_) * size_t(ny_), {});
    rows_.assign(size_t(ny_), {});
    const double px = 1e-9 * cw_, py = 1e-9 * ch_;
    for (int k = 0; k < int(segs_.size()); ++k) {
      const P& a = segs_[size_t(k)].a;
      const P& b = segs_[size_t(k)].b;
      const double ymin = std::min(a.y, b.y), ymax = std::max(a.y, b.y);
      const double xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
      for (int r = row(ymin); r <= row(ymax); ++r) rows_[size_t(r)].push_back(k);
      for (int r = row(ymin - py); r <= row(ymax + py); ++r) {
        double xlo = xmin, xhi = xmax;
        if (a.y != b.y) {
          const double y0 = std::clamp(lo_.y + r * ch_ - py, ymin, ymax);
          const double y1 = std::clamp(lo_.y + (r + 1) * ch_ + py, ymin, ymax);
          const double x0 = a.x + (y0 - a.y) / (b.y - a.y) * (b.x - a.x);
          const double x1 = a.x + (y1 - a.y) / (b.y - a.y) * (b.x - a.x);
          xlo = std::clamp(std::min(x0, x1), xmin, xmax);
          xhi = std::clamp(std::max(x0, x1), xmin, xmax);
        }
        for (int c = col(xlo - px); c <= col(xhi + px); ++c) cells_[size_t(r) * size_t(nx_) + size_t(c)].push_back(k);
      }
    }
  }

  static P closest_on_segment(const Seg& s, const P& p) {
    const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
    const double t = std::clamp(((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    if (t == 0) return s.a;
    if (t == 1) return s.b;
    return {s.a.x + t * dx, s.a.y + t * dy};
  }

  bool crossing_parity(const P& p) const {
    if (p.y < lo_.y || p.y > hi_.y) return false;
    bool odd = false;
    for (int k : rows_[size_t(row(p.y))]) {
      const Seg& s = segs_[size_t(k)];
      if ((s.a.y > p.y) == (s.b.y > p.y)) continue;
      const int o = orient(s.a.data(), s.b.data(), p.data());
      if (s.b.y > s.a.y ? o > 0 : o < 0) odd = !odd;
    }
    return odd;
  }

  bool near_boundary(const P& p) const {
    const double t2 = tol_ * tol_;
    for (int r = row(p.y - tol_); r <= row(p.y + tol_); ++r)
      for (int c = col(p.x - tol_); c <= col(p.x + tol_); ++c)
        for (int k : cells_[size_t(r) * size_t(nx_) + size_t(c)]) {
          const P q = closest_on_segment(segs_[size_t(k)], p);
          if ((q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) <= t2) return true;
        }
    return false;
  }

  // The closest boundary point to p (only on segments of patch `patch` when patch >= 0), and its segment.
  P nearest(const P& p, int patch = -1, int* segment = nullptr) const {
    const int ci = col(p.x), cj = row(p.y);
    const double step = std::min(cw_, ch_);
    const int rmax = std::max({ci, nx_ - 1 - ci, cj, ny_ - 1 - cj});
    double best = std::numeric_limits<double>::infinity();
    P best_q = segs_[0].a;
    int best_seg = 0;
    auto visit = [&](int i, int j) {
      if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return;
      for (int k : cells_[size_t(j) * size_t(nx_) + size_t(i)]) {
        if (patch >= 0 && seg_patch_[size_t(k)] != patch) continue;
        const P q = closest_on_segment(segs_[size_t(k)], p);
        const double d2 = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
        if (d2 < best) best = d2, best_q = q, best_seg = k;
      }
    };
    for (int r = 0; r <= rmax; ++r) {
      if (r == 0) {
        visit(ci, cj);
      } else {
        for (int i = ci - r; i <= ci + r; ++i) visit(i, cj - r), visit(i, cj + r);
        for (int j = cj - r + 1; j <= cj + r - 1; ++j) visit(ci - r, j), visit(ci + r, j);
      }
      // cells not visited yet are at least r cell sizes away
      const double bound = r * step;
      if (best <= bound * bound) break;
    }
    if (segment) *segment = best_seg;
    return best_q;
  }

  std::string name_;
  std::vector<std::vector<P>> loops_;
  std::vector<Seg> segs_;
  std::vector<int> seg_patch_;  // patch of every segment
  int patches_ = 0;
  double area_ = 0, perimeter_ = 0, tol_ = 0;
  bool convex_ = false;
  P lo_, hi_;
  std::vector<std::vector<P>> curves_;
  std::vector<P> points_;
  std::vector<Seg> curve_segs_;
  double curve_length_ = 0;
  static std::pair<std::pair<double, double>, std::pair<double, double>> segment_key(const P& a, const P& b) {
    auto pa = std::make_pair(a.x, a.y), pb = std::make_pair(b.x, b.y);
    return pa < pb ? std::make_pair(pa, pb) : std::make_pair(pb, pa);
  }
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> segment_ref_;  // .poly markers
  std::unique_ptr<PlanarFaces> faces_;  // with curves or region points: the regions
  std::vector<int> face_ref_;           // per cycle of faces_: the region's ref (0: not a region)
  bool has_regions_ = false;
  int nx_ = 1, ny_ = 1;
  double cw_ = 1, ch_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<std::vector<int>> rows_;
};

}  // namespace

// ---- construction and validation ----------------------------------------------------------------------

namespace {

// The constraints of a polygon domain, checked and split at their corners.
struct FeatureGraph {
  std::vector<std::vector<P>> curves;
  std::vector<P> points;
};

FeatureGraph feature_graph(const std::vector<std::vector<P>>& loops, const PolygonFeatures& features, const Domain& domain,
                           const std::function<void(const std::string&)>& fail) {
  // One id per distinct point, loop vertices first (ids below `on_loop`), so that a curve meets the boundary or
  // another curve exactly where they share a vertex.
  PointIndex id;
  const std::vector<P>& pts = id.points;
  struct Seg2 {
    int a, b, curve;  // curve -1: a loop segment
  };
  std::vector<Seg2> segs;
  for (size_t l = 0; l < loops.size(); ++l)
    for (size_t i = 0; i < loops[l].size(); ++i) segs.push_back({id(loops[l][i]), id(loops[l][(i + 1) % loops[l].size()]), -1});
  const int on_loop = int(pts.size());
  std::vector<std::vector<int>> curve_ids;
  for (size_t c = 0; c < features.curves.size(); ++c) {
    const auto& f = features.curves[c];
    const std::string cname = "feature curve " + std::to_string(c + 1);
    if (f.size() % 2 != 0) fail(cname + " has an odd number of coordinates");
    if (f.size() < 4) fail(cname + " has fewer than 2 points");
    std::vector<int> ids;
    for (size_t i = 0; i < f.size(); i += 2) {
      const P p{f[i], f[i + 1]};
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) fail(cname + ": point " + std::to_string(i / 2 + 1) + " has a non-finite coordinate");
      if (!domain.contains(p.data())) fail(cname + ": point " + std::to_string(i / 2 + 1) + " " + point_text(p) + " is outside the domain");
      ids.push_back(id(p));
      if (ids.size() > 1 && ids[ids.size() - 2] == ids.back())
        fail(cname + ": points " + std::to_string(i / 2) + " and " + std::to_string(i / 2 + 1) + " are both at " + point_text(p));
    }
    if (ids.size() == 3 && ids.front() == ids.back()) fail(cname + " is closed with only 2 distinct points");
    for (size_t i = 0; i + 1 < ids.size(); ++i) segs.push_back({ids[i], ids[i + 1], int(c)});
    curve_ids.push_back(std::move(ids));
  }
  std::vector<int> point_ids;
  for (size_t k = 0; k + 1 < features.points.size(); k += 2) {
    const P p{features.points[k], features.points[k + 1]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !domain.contains(p.data()))
      fail("fixed point " + std::to_string(k / 2 + 1) + " " + point_text(p) + " is outside the domain");
    point_ids.push_back(id(p));
  }
  auto seg_text = [&](const Seg2& s) {
    const std::string where = s.curve < 0 ? std::string("the boundary") : "feature curve " + std::to_string(s.curve + 1);
    return "the segment of " + where + " from " + point_text(pts[size_t(s.a)]) + " to " + point_text(pts[size_t(s.b)]);
  };
  // Crossings (the loops among themselves are checked already).
  std::vector<std::array<int, 2>> ends;
  for (const Seg2& g : segs) ends.push_back({g.a, g.b});
  const auto [s, t] = first_meeting(pts, ends, [&](int u, int v) { return segs[size_t(u)].curve >= 0 || segs[size_t(v)].curve >= 0; });
  if (s >= 0) {
    const Seg2& a = segs[size_t(s)];
    const Seg2& b = segs[size_t(t)];
    fail(seg_text(a.curve >= 0 ? a : b) + " meets " + seg_text(a.curve >= 0 ? b : a) + " other than at a shared vertex");
  }
  // A curve segment between two boundary vertices may still run outside (across a notch): its midpoint.
  for (const Seg2& s : segs) {
    if (s.curve < 0) continue;
    const P m{0.5 * (pts[size_t(s.a)].x + pts[size_t(s.b)].x), 0.5 * (pts[size_t(s.a)].y + pts[size_t(s.b)].y)};
    if (!domain.contains(m.data())) fail(seg_text(s) + " runs outside the domain");
  }
  // Corners: curve vertices on other than two curve segments, on the boundary, or where the curve turns; and
  // the fixed points.
  std::vector<int> degree(pts.size(), 0);
  for (const Seg2& s : segs)
    if (s.curve >= 0) ++degree[size_t(s.a)], ++degree[size_t(s.b)];
  std::vector<char> corner(pts.size(), 0);
  for (size_t v = 0; v < pts.size(); ++v) corner[v] = degree[v] > 0 && (degree[v] != 2 || int(v) < on_loop);
  for (const auto& ids : curve_ids) {
    const bool closed = ids.front() == ids.back();
    const size_t n = closed ? ids.size() - 1 : ids.size();
    for (size_t i = 0; i < n; ++i) {
      if (!closed && (i == 0 || i + 1 == n)) continue;
      const int a = ids[(i + n - 1) % n], b = ids[i], c = ids[(i + 1) % n];
      if (degree[size_t(b)] == 2 && turns(pts[size_t(a)], pts[size_t(b)], pts[size_t(c)])) corner[size_t(b)] = 1;
    }
  }
  for (int p : point_ids) corner[size_t(p)] = 1;
  FeatureGraph out;
  for (size_t v = 0; v < pts.size(); ++v)
    if (corner[v]) out.points.push_back(pts[v]);
  // Curves split at their corners (a closed curve starts at its first corner, or stays one closed loop).
  for (const auto& ids : curve_ids) {
    const bool closed = ids.front() == ids.back();
    const size_t n = closed ? ids.size() - 1 : ids.size();
    size_t start = 0;
    if (closed) {
      start = n;
      for (size_t i = 0; i < n && start == n; ++i)
        if (corner[size_t(ids[i])]) start = i;
      if (start == n) {
        std::vector<P> loop;
        for (size_t i = 0; i <= n; ++i) loop.push_back(pts[size_t(ids[i % n])]);
        out.curves.push_back(std::move(loop));
        continue;
      }
    }
    const size_t steps = closed ? n : n - 1;
    std::vector<P> piece{pts[size_t(ids[start])]};
    for (size_t k = 1; k <= steps; ++k) {
      const int v = ids[(start + k) % (closed ? n : ids.size())];
      piece.push_back(pts[size_t(v)]);
      if (corner[size_t(v)] || k == steps) {
        out.curves.push_back(piece);
        piece.assign(1, pts[size_t(v)]);
      }
    }
  }
  return out;
}

}  // namespace

std::unique_ptr<Domain> make_polygon_domain(std::vector<std::vector<double>> flat_loops, std::string name,
                                            const VertexNamer& namer, const PolygonFeatures& features) {
  auto fail = [&](const std::string& why) -> void { throw GeometryError(name + ": " + why); };
  std::vector<std::vector<P>> loops;
  size_t total = 0;
  for (size_t l = 0; l < flat_loops.size(); ++l) {
    const auto& f = flat_loops[l];
    if (f.size() % 2 != 0) fail("loop " + std::to_string(l + 1) + " has an odd number of coordinates");
    std::vector<P> loop(f.size() / 2);
    for (size_t i = 0; i < loop.size(); ++i) loop[i] = {f[2 * i], f[2 * i + 1]};
    if (loop.size() > 1 && loop.back().x == loop.front().x && loop.back().y == loop.front().y) loop.pop_back();
    total += loop.size();
    loops.push_back(std::move(loop));
  }
  if (total == 0) fail("empty polygon (no vertices)");
  const bool single = loops.size() == 1;
  auto vname = [&](int l, int i) {
    if (namer) return namer(l, i);
    return "vertex " + std::to_string(i + 1) + (single ? std::string() : " of loop " + std::to_string(l + 1));
  };
  auto loop_name = [&](size_t l) { return single ? std::string("the polygon") : "loop " + std::to_string(l + 1); };

  P lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  P hi{-lo.x, -lo.y};
  for (size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    if (loop.size() < 3)
      fail(loop_name(l) + " has " + std::to_string(loop.size()) + (loop.size() == 1 ? " vertex" : " vertices") +
           " (at least 3 are needed)");
    for (size_t i = 0; i < loop.size(); ++i) {
      if (!std::isfinite(loop[i].x) || !std::isfinite(loop[i].y))
        fail(vname(int(l), int(i)) + " has a non-finite coordinate");
      lo.x = std::min(lo.x, loop[i].x), lo.y = std::min(lo.y, loop[i].y);
      hi.x = std::max(hi.x, loop[i].x), hi.y = std::max(hi.y, loop[i].y);
    }
    for (size_t i = 0; i < loop.size(); ++i) {
      const size_t j = (i + 1) % loop.size();
      if (loop[i].x == loop[j].x && loop[i].y == loop[j].y)
        fail("duplicate consecutive vertices: " + vname(int(l), int(i)) + " and " + vname(int(l), int(j)) +
             " are both at " + point_text(loop[i]));
    }
  }
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  std::vector<double> areas(loops.size());
  for (size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    bool collinear = true;
    for (size_t i = 2; i < loop.size() && collinear; ++i)
      collinear = orient(loop[0].data(), loop[1].data(), loop[i].data()) == 0;
    areas[l] = loop_signed_area(loop);
    if (collinear) fail(loop_name(l) + " has zero area (its vertices are collinear)");
  }

  // Self-intersection: every pair of segments whose x-ranges overlap (sweep over sorted x-minima).
  struct S {
    int loop, index;
    double xmin, xmax, ymin, ymax;
  };
  std::vector<S> segs;
  for (size_t l = 0; l < loops.size(); ++l)
    for (size_t i = 0; i < loops[l].size(); ++i) {
      const P& a = loops[l][i];
      const P& b = loops[l][(i + 1) % loops[l].size()];
      segs.push_back({int(l), int(i), std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)});
    }
  std::sort(segs.begin(), segs.end(), [](const S& a, const S& b) { return a.xmin < b.xmin; });
  auto vtx = [&](int l, int i) -> const P& {
    const auto& loop = loops[size_t(l)];
    return loop[size_t(i) % loop.size()];
  };
  auto seg_text = [&](const S& s) {
    const int n = int(loops[size_t(s.loop)].size());
    return "the segment from " + vname(s.loop, s.index) + " " + point_text(vtx(s.loop, s.index)) + " to " +
           vname(s.loop, (s.index + 1) % n) + " " + point_text(vtx(s.loop, s.index + 1));
  };
  for (size_t u = 0; u < segs.size(); ++u)
    for (size_t v = u + 1; v < segs.size() && segs[v].xmin <= segs[u].xmax; ++v) {
      const S& s = segs[u];
      const S& t = segs[v];
      if (s.ymax < t.ymin || t.ymax < s.ymin) continue;
      bool meet;
      if (s.loop == t.loop) {
        const int n = int(loops[size_t(s.loop)].size());
        if ((s.index + 1) % n == t.index) {
          meet = folds_back(vtx(s.loop, s.index), vtx(s.loop, s.index + 1), vtx(t.loop, t.index + 1));
        } else if ((t.index + 1) % n == s.index) {
          meet = folds_back(vtx(t.loop, t.index), vtx(t.loop, t.index + 1), vtx(s.loop, s.index + 1));
        } else {
          meet = geometry2d::segments_intersect(vtx(s.loop, s.index).data(), vtx(s.loop, s.index + 1).data(),
                                                vtx(t.loop, t.index).data(), vtx(t.loop, t.index + 1).data());
        }
        if (meet) {
          const S& first = s.index < t.index ? s : t;
          const S& second = s.index < t.index ? t : s;
          fail((single ? std::string("the polygon") : loop_name(size_t(s.loop))) +
               " is self-intersecting: " + seg_text(first) + " meets " + seg_text(second));
        }
      } else {
        meet = geometry2d::segments_intersect(vtx(s.loop, s.index).data(), vtx(s.loop, s.index + 1).data(),
                                              vtx(t.loop, t.index).data(), vtx(t.loop, t.index + 1).data());
        if (meet) {
          const S& first = s.loop < t.loop ? s : t;
          const S& second = s.loop < t.loop ? t : s;
          fail("loops " + std::to_string(first.loop + 1) + " and " + std::to_string(second.loop + 1) +
               " cross or touch: " + seg_text(first) + " meets " + seg_text(second));
        }
      }
    }

  // A simple loop of (relatively) negligible area is degenerate all the same.
  for (size_t l = 0; l < loops.size(); ++l)
    if (std::abs(areas[l]) <= 1e-14 * extent * extent) fail(loop_name(l) + " has zero area");

  // Even-odd area: a loop nested inside an odd number of others bounds a hole.
  double area = 0;
  for (size_t l = 0; l < loops.size(); ++l) {
    int depth = 0;
    for (size_t m = 0; m < loops.size(); ++m)
      if (m != l && crosses_odd(loops[m], loops[l][0])) ++depth;
    area += (depth % 2 == 0 ? 1.0 : -1.0) * std::abs(areas[l]);
  }
  if (features.empty()) return std::make_unique<PolygonDomain>(std::move(loops), std::move(name), area, lo, hi);
  auto domain = std::make_unique<PolygonDomain>(loops, name, area, lo, hi);  // for the inside tests
  FeatureGraph g = feature_graph(loops, features, *domain, fail);
  if (features.regions.size() % 3 != 0) fail("region points: expected x y ref triples");
  for (size_t k = 0; k + 2 < features.regions.size(); k += 3)
    if (!domain->contains(&features.regions[k]))
      fail("region point " + std::to_string(k / 3 + 1) + " " + point_text({features.regions[k], features.regions[k + 1]}) + " is outside the domain");
  return std::make_unique<PolygonDomain>(std::move(loops), std::move(name), area, lo, hi, std::move(g.curves),
                                         std::move(g.points), features.regions, features.segment_refs);
}

LoopAssembly assemble_loops(int num_points, const std::vector<int>& segments, bool skip_isolated) {
  LoopAssembly out;
  const int m = int(segments.size() / 2);
  std::vector<int> degree(size_t(num_points), 0);
  std::vector<std::array<int, 2>> incident(size_t(num_points), {-1, -1});
  for (int s = 0; s < m; ++s)
    for (int e = 0; e < 2; ++e) {
      const int p = segments[size_t(2 * s + e)];
      if (degree[size_t(p)] < 2) incident[size_t(p)][size_t(degree[size_t(p)])] = s;
      ++degree[size_t(p)];
    }
  for (int p = 0; p < num_points; ++p)
    if (degree[size_t(p)] != 2 && !(skip_isolated && degree[size_t(p)] == 0)) {
      out.bad_point = p;
      out.bad_degree = degree[size_t(p)];
      return out;
    }
  std::vector<char> used(size_t(m), 0);
  auto other = [&](int s, int p) { return segments[size_t(2 * s)] == p ? segments[size_t(2 * s + 1)] : segments[size_t(2 * s)]; };
  for (int start = 0; start < num_points; ++start) {
    if (degree[size_t(start)] == 0 || used[size_t(incident[size_t(start)][0])]) continue;
    std::vector<int> loop{start};
    int s = incident[size_t(start)][0];
    int p = other(s, start);
    used[size_t(s)] = 1;
    while (p != start) {
      loop.push_back(p);
      const auto& inc = incident[size_t(p)];
      s = inc[0] == s ? inc[1] : inc[0];
      used[size_t(s)] = 1;
      p = other(s, p);
    }
    out.loops.push_back(std::move(loop));
  }
  return out;
}

// ---- file readers -------------------------------------------------------------------------------------

namespace {

struct Line {
  long number;
  std::vector<std::string> tokens;
};

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "cannot open file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "cannot read file");
  return ss.str();
}

// Lines holding tokens, split at whitespace (and at commas when `commas`), '#' comments dropped.
std::vector<Line> tokenize(const std::string& text, bool commas) {
  std::vector<Line> lines;
  long number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++number;
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    Line out{number, {}};
    size_t i = 0;
    auto sep = [&](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || (commas && (c == ',' || c == ';')); };
    while (i < line.size()) {
      while (i < line.size() && sep(line[i])) ++i;
      size_t j = i;
      while (j < line.size() && !sep(line[j])) ++j;
      if (j > i) out.tokens.emplace_back(line.substr(i, j - i));
      i = j;
    }
    if (!out.tokens.empty()) lines.push_back(std::move(out));
  }
  return lines;
}

bool parse_double_token(const std::string& token, double& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  const auto r = std::from_chars(b, e, value);
  return r.ec == std::errc() && r.ptr == e;
}

double parse_coordinate(const std::string& token, const std::string& file, long line) {
  double v;
  if (!parse_double_token(token, v)) throw InputError(file, line, "non-numeric value '" + token + "'");
  if (std::isnan(v)) throw InputError(file, line, "NaN coordinate");
  if (std::isinf(v)) throw InputError(file, line, "infinite coordinate");
  return v;
}

long long parse_integer(const std::string& token, const std::string& file, long line) {
  long long v;
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  if (b != e && r.ec == std::errc() && r.ptr == e) return v;
  double d;
  if (parse_double_token(token, d)) throw InputError(file, line, "expected an integer, got '" + token + "'");
  throw InputError(file, line, "non-numeric value '" + token + "'");
}

int parse_count(const std::string& token, const std::string& file, long line, const char* what) {
  const long long v = parse_integer(token, file, line);
  if (v < 0) throw InputError(file, line, "negative " + std::string(what) + " count " + token);
  if (v > std::numeric_limits<int>::max() / 4) throw InputError(file, line, std::string(what) + " count too large: " + token);
  return int(v);
}

class LineCursor {
 public:
  LineCursor(std::vector<Line> lines, std::string file) : lines_(std::move(lines)), file_(std::move(file)) {}
  bool done() const { return index_ >= lines_.size(); }
  const Line& next(const std::string& what) {
    if (done()) throw InputError(file_, lines_.empty() ? 0 : lines_.back().number, "file ends before " + what);
    return lines_[index_++];
  }
  const std::string& file() const { return file_; }
  // Lines not read yet: a bound on what a count announced by the file can hold (reserve no more than that).
  size_t remaining() const { return lines_.size() - std::min(index_, lines_.size()); }

 private:
  std::vector<Line> lines_;
  std::string file_;
  size_t index_ = 0;
};

std::string plural(long n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

struct VertexSection {
  std::vector<double> coords;
  std::vector<long> lines;
  long long base = 0;
  std::string file;
};

// "n 2 nattr nbmarker" then n lines "id x y [attributes] [marker]"; the header must be the next line.
VertexSection read_vertices(LineCursor& cur, const Line& header) {
  const std::string& file = cur.file();
  VertexSection out;
  out.file = file;
  const auto& h = header.tokens;
  const int n = parse_count(h[0], file, header.number, "vertex");
  if (h.size() > 1) {
    const long long dim = parse_integer(h[1], file, header.number);
    if (dim != 2)
      throw InputError(file, header.number, "expected dimension 2, got " + h[1] + " (polygon domains are planar)");
  }
  for (size_t i = 2; i < std::min<size_t>(h.size(), 4); ++i) parse_count(h[i], file, header.number, i == 2 ? "attribute" : "boundary marker");
  out.coords.reserve(std::min(size_t(n), cur.remaining()) * 2);
  for (int i = 0; i < n; ++i) {
    const Line& l = cur.next("the " + plural(n, "vertex", "vertices") + " announced (" + std::to_string(i) + " found)");
    if (l.tokens.size() < 3)
      throw InputError(file, l.number, "expected a vertex line 'number x y', got " + plural(long(l.tokens.size()), "value", "values"));
    const long long id = parse_integer(l.tokens[0], file, l.number);
    if (i == 0) {
      if (id != 0 && id != 1)
        throw InputError(file, l.number, "the first vertex number must be 0 or 1, got " + l.tokens[0]);
      out.base = id;
    } else if (id != out.base + i) {
      throw InputError(file, l.number, "vertex number " + l.tokens[0] + " out of sequence (expected " +
                                           std::to_string(out.base + i) + ")");
    }
    out.coords.push_back(parse_coordinate(l.tokens[1], file, l.number));
    out.coords.push_back(parse_coordinate(l.tokens[2], file, l.number));
    for (size_t t = 3; t < l.tokens.size(); ++t) {
      double v;
      if (!parse_double_token(l.tokens[t], v)) throw InputError(file, l.number, "non-numeric value '" + l.tokens[t] + "'");
    }
    out.lines.push_back(l.number);
  }
  return out;
}

// Triangle's reading of a planar straight-line graph whose segments meet only at shared end vertices: the
// domain is the union of the bounded faces (PlanarFaces), minus the faces holding a hole point.
struct PslgRegions {
  std::vector<char> left_in, right_in;  // per segment: the face on its left / right is in the domain
  std::vector<char> point_in;           // per vertex: in the domain (meaningful for vertices on no segment)
  bool any_face = false;                // the segments enclose at least one region
};

PslgRegions pslg_regions(const std::vector<double>& xy, const std::vector<int>& segments, const std::vector<double>& holes) {
  const int n = int(xy.size() / 2), m = int(segments.size() / 2);
  const PlanarFaces faces(xy, segments);
  std::vector<char> in(size_t(faces.cycles()), 0);
  for (int f : faces.bounded()) in[size_t(f)] = 1;
  for (size_t k = 0; k + 1 < holes.size(); k += 2) {
    const int f = faces.face_around({holes[k], holes[k + 1]});
    if (f >= 0) in[size_t(f)] = 0;
  }
  PslgRegions r;
  r.any_face = !faces.bounded().empty();
  r.left_in.resize(size_t(m));
  r.right_in.resize(size_t(m));
  auto face_in = [&](int f) { return f >= 0 && in[size_t(f)]; };
  for (int s = 0; s < m; ++s) {
    r.left_in[size_t(s)] = face_in(faces.face_left(2 * s));
    r.right_in[size_t(s)] = face_in(faces.face_left(2 * s + 1));
  }
  std::vector<char> on_segment(size_t(n), 0);
  for (int v : segments) on_segment[size_t(v)] = 1;
  r.point_in.resize(size_t(n));
  for (int v = 0; v < n; ++v) r.point_in[size_t(v)] = !on_segment[size_t(v)] && face_in(faces.face_around({xy[size_t(2 * v)], xy[size_t(2 * v + 1)]}));
  return r;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

PolyFile read_poly_file(const std::string& path) { return parse_poly_file(path, read_text(path)); }

PolyFile parse_poly_file(const std::string& path, const std::string& text) {
  LineCursor cur(tokenize(text, false), path);
  if (cur.done()) throw InputError(path, 0, "empty file");
  const Line& header = cur.next("the vertex count");
  VertexSection vs;
  if (parse_count(header.tokens[0], path, header.number, "vertex") == 0) {
    // vertices in the sibling .node file (Triangle's convention)
    const std::string node = std::filesystem::path(path).replace_extension(".node").string();
    LineCursor node_cur(tokenize(read_text(node), false), node);
    if (node_cur.done()) throw InputError(node, 0, "empty file");
    const Line& nh = node_cur.next("the vertex count");
    vs = read_vertices(node_cur, nh);
    // the .poly header's other fields still must say dimension 2
    if (header.tokens.size() > 1 && parse_integer(header.tokens[1], path, header.number) != 2)
      throw InputError(path, header.number, "expected dimension 2, got " + header.tokens[1] + " (polygon domains are planar)");
  } else {
    vs = read_vertices(cur, header);
  }
  const int n = int(vs.coords.size() / 2);
  if (n == 0) throw InputError(vs.file, header.number, "no vertices");

  const Line& sh = cur.next("the segment count");
  const int m = parse_count(sh.tokens[0], path, sh.number, "segment");
  if (m == 0) throw InputError(path, sh.number, "no segments: a .poly domain needs its boundary loops as segments");
  std::vector<int> segments;
  segments.reserve(std::min(size_t(m), cur.remaining()) * 2);
  std::map<std::pair<int, int>, long> seen;
  // "m 1": every segment line ends with its boundary marker (the ref of the mesh edges along it)
  const bool markers = sh.tokens.size() > 1 && parse_count(sh.tokens[1], path, sh.number, "boundary marker") > 0;
  std::vector<int> marker_of;
  for (int s = 0; s < m; ++s) {
    const Line& l = cur.next("the " + plural(m, "segment", "segments") + " announced (" + std::to_string(s) + " found)");
    if (markers) {
      if (l.tokens.size() < 4) throw InputError(path, l.number, "expected a segment line 'number a b marker' (the header announces markers)");
      const long long mk = parse_integer(l.tokens[3], path, l.number);
      if (mk < -1000000000LL || mk > 1000000000LL) throw InputError(path, l.number, "boundary marker " + l.tokens[3] + " out of range");
      marker_of.push_back(int(mk));
    }
    if (l.tokens.size() < 3)
      throw InputError(path, l.number, "expected a segment line 'number a b', got " + plural(long(l.tokens.size()), "value", "values"));
    parse_integer(l.tokens[0], path, l.number);
    int ends[2];
    for (int e = 0; e < 2; ++e) {
      const long long v = parse_integer(l.tokens[size_t(1 + e)], path, l.number);
      if (v < vs.base || v >= vs.base + n)
        throw InputError(path, l.number, "vertex index " + l.tokens[size_t(1 + e)] + " out of range " +
                                             std::to_string(vs.base) + ".." + std::to_string(vs.base + n - 1));
      ends[e] = int(v - vs.base);
    }
    if (ends[0] == ends[1]) throw InputError(path, l.number, "the segment joins vertex " + l.tokens[1] + " to itself");
    const auto key = std::minmax(ends[0], ends[1]);
    if (auto [it, fresh] = seen.emplace(key, l.number); !fresh)
      throw InputError(path, l.number, "the segment between vertices " + l.tokens[1] + " and " + l.tokens[2] +
                                           " repeats the segment of line " + std::to_string(it->second));
    segments.push_back(ends[0]);
    segments.push_back(ends[1]);
  }

  PolyFile out;
  if (!cur.done()) {
    const Line& hh = cur.next("the hole count");
    const int nh = parse_count(hh.tokens[0], path, hh.number, "hole");
    for (int i = 0; i < nh; ++i) {
      const Line& l = cur.next("the " + plural(nh, "hole", "holes") + " announced (" + std::to_string(i) + " found)");
      if (l.tokens.size() < 3)
        throw InputError(path, l.number, "expected a hole line 'number x y', got " + plural(long(l.tokens.size()), "value", "values"));
      parse_integer(l.tokens[0], path, l.number);
      out.holes.push_back(parse_coordinate(l.tokens[1], path, l.number));
      out.holes.push_back(parse_coordinate(l.tokens[2], path, l.number));
      out.hole_lines.push_back(l.number);
    }
    // regional attributes: the refs of the regions' triangles (maximum areas are not used)
    if (!cur.done()) {
      const Line& rh = cur.next("the regional attribute count");
      const int nr = parse_count(rh.tokens[0], path, rh.number, "region");
      for (int i = 0; i < nr; ++i) {
        const Line& l = cur.next("the " + plural(nr, "region", "regions") + " announced (" + std::to_string(i) + " found)");
        if (l.tokens.size() < 4)
          throw InputError(path, l.number, "expected a region line 'number x y attribute [maximum area]', got " +
                                               plural(long(l.tokens.size()), "value", "values"));
        parse_integer(l.tokens[0], path, l.number);
        const double x = parse_coordinate(l.tokens[1], path, l.number), y = parse_coordinate(l.tokens[2], path, l.number);
        const double a = parse_coordinate(l.tokens[3], path, l.number);
        if (a != std::round(a) || std::abs(a) > 1e9)
          throw InputError(path, l.number, "regional attribute " + l.tokens[3] + ": expected an integer (it becomes the triangles' ref)");
        out.features.regions.insert(out.features.regions.end(), {x, y, a});
      }
    }
  }

  // No two segments may meet but at a shared vertex, and no vertex may lie on a segment it does not end.
  std::vector<long> seg_lines;
  {
    seg_lines.assign(size_t(m), 0);
    std::map<std::pair<int, int>, int> index;
    for (int s = 0; s < m; ++s) index[std::minmax(segments[size_t(2 * s)], segments[size_t(2 * s + 1)])] = s;
    for (const auto& [key, line] : seen) seg_lines[size_t(index[key])] = line;
  }
  auto pt = [&](int v) { return P{vs.coords[size_t(2 * v)], vs.coords[size_t(2 * v + 1)]}; };
  auto vtext = [&](int v) { return "vertex " + std::to_string(vs.base + v) + " " + point_text(pt(v)); };
  {
    // the segments, then every vertex as a lone point (one lying on a segment it does not end is refused)
    std::vector<P> points(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) points[size_t(v)] = pt(v);
    std::vector<std::array<int, 2>> ends;
    for (int s = 0; s < m; ++s) ends.push_back({segments[size_t(2 * s)], segments[size_t(2 * s + 1)]});
    for (int v = 0; v < n; ++v) ends.push_back({v, v});
    auto seg_text = [&](int s) {
      return "segment " + std::to_string(s + 1) + " (line " + std::to_string(seg_lines[size_t(s)]) + ", from " +
             vtext(segments[size_t(2 * s)]) + " to " + vtext(segments[size_t(2 * s + 1)]) + ")";
    };
    const auto [a, b] = first_meeting(points, ends, [](int, int) { return true; });
    if (a >= m || b >= m) {  // a vertex against a segment
      const int v = (a >= m ? a : b) - m, s = a >= m ? b : a;
      throw InputError(vs.file, vs.lines[size_t(v)], vtext(v) + " lies on " + seg_text(s) + " (segments may meet only at their end vertices)");
    }
    if (a >= 0) {
      const int s = std::min(a, b), t = std::max(a, b);
      throw InputError(path, seg_lines[size_t(t)], seg_text(t) + " meets " + seg_text(s) + " other than at a shared end vertex");
    }
  }
  for (size_t h = 0; h < out.hole_lines.size(); ++h) {
    const P p{out.holes[2 * h], out.holes[2 * h + 1]};
    for (int s = 0; s < m; ++s)
      if (geometry2d::segments_intersect(pt(segments[size_t(2 * s)]).data(), pt(segments[size_t(2 * s + 1)]).data(), p.data(), p.data()))
        throw InputError(path, out.hole_lines[h], "hole " + std::to_string(h + 1) + " at " + point_text(p) + " lies on segment " +
                                                      std::to_string(s + 1) + " (line " + std::to_string(seg_lines[size_t(s)]) + ")");
  }
  const PslgRegions regions = pslg_regions(vs.coords, segments, out.holes);
  std::vector<int> boundary, interior;
  for (int s = 0; s < m; ++s) {
    const bool l = regions.left_in[size_t(s)], r = regions.right_in[size_t(s)];
    if (l && r) {
      interior.insert(interior.end(), {segments[size_t(2 * s)], segments[size_t(2 * s + 1)]});
    } else if (l || r) {
      boundary.insert(boundary.end(), {segments[size_t(2 * s)], segments[size_t(2 * s + 1)]});
    } else {
      ++out.dropped_segments;
    }
  }
  if (boundary.empty())
    throw InputError(path, sh.number, out.hole_lines.empty() || !regions.any_face
                                          ? "the segments enclose no region (a .poly domain is the area its segments enclose, minus its holes)"
                                          : "every region the segments enclose holds a hole point: the domain is empty");
  const LoopAssembly la = assemble_loops(n, boundary, true);
  if (!la.ok())
    throw InputError(vs.file, vs.lines[size_t(la.bad_point)],
                     vtext(la.bad_point) + " is on " + plural(la.bad_degree, "boundary segment", "boundary segments") +
                         ": boundary loops that touch at a vertex are not supported");
  // The constraints: chains of interior segments between vertices on other than two of them (or on the
  // boundary), then the closed chains left.
  {
    std::vector<std::vector<std::pair<int, int>>> inc(static_cast<size_t>(n));  // (other end, segment)
    const int mi = int(interior.size() / 2);
    for (int s = 0; s < mi; ++s) {
      inc[size_t(interior[size_t(2 * s)])].push_back({interior[size_t(2 * s + 1)], s});
      inc[size_t(interior[size_t(2 * s + 1)])].push_back({interior[size_t(2 * s)], s});
    }
    std::vector<char> on_boundary(size_t(n), 0), used(size_t(mi), 0);
    for (int v : boundary) on_boundary[size_t(v)] = 1;
    auto stop = [&](int v) { return inc[size_t(v)].size() != 2 || on_boundary[size_t(v)]; };
    auto walk = [&](int start, int s0) {
      std::vector<double> flat{pt(start).x, pt(start).y};
      int v = start, s = s0;
      while (true) {
        used[size_t(s)] = 1;
        const int a = interior[size_t(2 * s)], b = interior[size_t(2 * s + 1)];
        v = a == v ? b : a;
        flat.insert(flat.end(), {pt(v).x, pt(v).y});
        if (v == start || stop(v)) break;
        const auto& e = inc[size_t(v)];
        s = e[0].second == s ? e[1].second : e[0].second;
      }
      out.features.curves.push_back(std::move(flat));
    };
    for (int v = 0; v < n; ++v)
      if (!inc[size_t(v)].empty() && stop(v))
        for (const auto& [other, s] : inc[size_t(v)])
          if (!used[size_t(s)]) walk(v, s);
    for (int s = 0; s < mi; ++s)
      if (!used[size_t(s)]) walk(interior[size_t(2 * s)], s);
    std::vector<char> touched(size_t(n), 0);
    for (int v : segments) touched[size_t(v)] = 1;
    for (int v = 0; v < n; ++v)
      if (!touched[size_t(v)] && regions.point_in[size_t(v)]) out.features.points.insert(out.features.points.end(), {pt(v).x, pt(v).y});
  }
  for (const auto& loop : la.loops) {
    std::vector<double> flat;
    std::vector<int> ids;
    std::vector<long> lines;
    for (int p : loop) {
      flat.push_back(vs.coords[size_t(2 * p)]);
      flat.push_back(vs.coords[size_t(2 * p + 1)]);
      ids.push_back(int(vs.base + p));
      lines.push_back(vs.lines[size_t(p)]);
    }
    out.loops.push_back(std::move(flat));
    out.loop_vertices.push_back(std::move(ids));
    out.loop_lines.push_back(std::move(lines));
  }
  out.vertex_file = vs.file;
  if (markers)
    for (int s = 0; s < m; ++s) {
      const P a = pt(segments[size_t(2 * s)]), b = pt(segments[size_t(2 * s + 1)]);
      out.features.segment_refs.insert(out.features.segment_refs.end(), {a.x, a.y, b.x, b.y, double(marker_of[size_t(s)])});
    }
  return out;
}

std::vector<double> read_polygon_vertices(const std::string& path, std::vector<long>* lines_out) {
  const std::string text = read_text(path);
  std::vector<Line> lines = tokenize(text, true);
  size_t first = 0;
  if (lower_extension(path) == ".csv" && !lines.empty()) {
    // a header line of column names ("x,y")
    double v;
    bool any_number = false;
    for (const auto& t : lines[0].tokens) any_number = any_number || parse_double_token(t, v);
    if (!any_number) first = 1;
  }
  if (lines.size() <= first) throw InputError(path, 0, "empty polygon: the file lists no vertices");
  std::vector<double> coords;
  for (size_t i = first; i < lines.size(); ++i) {
    const Line& l = lines[i];
    if (l.tokens.size() != 2) {
      for (const auto& t : l.tokens) {
        double v;
        if (!parse_double_token(t, v)) throw InputError(path, l.number, "non-numeric value '" + t + "'");
      }
      throw InputError(path, l.number, "expected 2 coordinates 'x y' per line, got " + plural(long(l.tokens.size()), "value", "values"));
    }
    coords.push_back(parse_coordinate(l.tokens[0], path, l.number));
    coords.push_back(parse_coordinate(l.tokens[1], path, l.number));
    if (lines_out) lines_out->push_back(l.number);
  }
  return coords;
}

std::unique_ptr<Domain> read_polygon_domain(const std::string& path, const PolygonFeatures& extra) {
  const std::string ext = lower_extension(path);
  if (ext == ".poly") {
    PolyFile pf = read_poly_file(path);
    pf.features.add(extra);
    VertexNamer namer = [&](int loop, int index) {
      // vertices come from the sibling .node file when the .poly lists none
      const std::string where = pf.vertex_file != path ? pf.vertex_file + " line " : "line ";
      return "vertex " + std::to_string(pf.loop_vertices[size_t(loop)][size_t(index)]) + " (" + where +
             std::to_string(pf.loop_lines[size_t(loop)][size_t(index)]) + ")";
    };
    return make_polygon_domain(pf.loops, path, namer, pf.features);
  }
  if (ext == ".xy" || ext == ".txt" || ext == ".csv") {
    std::vector<long> lines;
    std::vector<double> coords = read_polygon_vertices(path, &lines);
    VertexNamer namer = [&](int, int index) {
      return "vertex " + std::to_string(index + 1) + " (line " + std::to_string(lines[size_t(index)]) + ")";
    };
    return make_polygon_domain({std::move(coords)}, path, namer, extra);
  }
  throw InputError(path, 0, "not a polygon file (expected .poly, .xy, .txt or .csv)");
}

}  // namespace hot
