// The regions of a closed triangle complex (surface_regions.hpp).
#include "surface_regions.hpp"

#include <CGAL/Box_intersection_d/Box_with_handle_d.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hot/core/error.hpp"

namespace hot::detail {

namespace {

using K = CGAL::Epick;
using Point = K::Point_3;
using Tri = std::array<int, 3>;

struct EdgeUse {
  int a, b;  // a < b
  int tri;
  bool forward;  // the triangle runs a -> b
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  }
  void join(int x, int y) { parent[size_t(find(x))] = find(y); }
};

// A side of a triangle: 2 t (its front, the side its normal points to) or 2 t + 1 (its back).
int front(int t) { return 2 * t; }
int back(int t) { return 2 * t + 1; }

class RegionBuilder {
 public:
  RegionBuilder(const std::vector<Point>& points, const std::vector<Tri>& tris, const std::string& name, int base)
      : points_(points), tris_(tris), name_(name), base_(base), sides_(2 * tris.size()) {}

  SurfaceRegions run() {
    glue_around_edges();
    number_regions();
    SurfaceRegions out;
    out.count = regions_;
    out.sides.resize(tris_.size());
    for (size_t t = 0; t < tris_.size(); ++t) {
      out.sides[t] = {region_of_shell_[size_t(sides_.find(front(int(t))))],
                      region_of_shell_[size_t(sides_.find(back(int(t))))]};
      if (out.sides[t][0] == out.sides[t][1])
        fail("triangle " + std::to_string(t) + " (vertices " + vid(tris_[t][0]) + ", " + vid(tris_[t][1]) + ", " +
             vid(tris_[t][2]) + ") has the same region on both sides: a face inside a volume");
    }
    out.depth = depths(out.sides);
    out.volume.assign(size_t(regions_) + 1, 0.0);
    for (size_t t = 0; t < tris_.size(); ++t) {
      const double v = oriented_volume(int(t));  // front orientation: + for the back region's side
      out.volume[size_t(out.sides[t][1])] += v;
      out.volume[size_t(out.sides[t][0])] -= v;
    }
    out.volume[0] = 0;
    return out;
  }

 private:
  const std::vector<Point>& points_;
  const std::vector<Tri>& tris_;
  const std::string& name_;
  const int base_;
  UnionFind sides_;
  std::vector<int> region_of_shell_;  // per side root
  int regions_ = 0;

  [[noreturn]] void fail(const std::string& why) const { throw GeometryError(name_ + ": " + why); }
  std::string vid(int v) const { return std::to_string(v + base_); }
  const Point& p(int v) const { return points_[size_t(v)]; }
  int third(const EdgeUse& u) const {
    const Tri& t = tris_[size_t(u.tri)];
    for (int v : t)
      if (v != u.a && v != u.b) return v;
    return t[0];
  }
  // The signed volume of the cone from the origin over triangle t as oriented (coordinates relative to its
  // first vertex's neighbourhood: the sum over a closed shell is translation invariant).
  double oriented_volume(int t) const {
    const Tri& f = tris_[size_t(t)];
    const Point& o = p(tris_[0][0]);
    const K::Vector_3 a = p(f[0]) - o, b = p(f[1]) - o, c = p(f[2]) - o;
    return CGAL::scalar_product(a, CGAL::cross_product(b, c)) / 6.0;
  }

  // Around every edge, each triangle's side facing the next wedge counter-clockwise (about a -> b) is glued to
  // the side of the next triangle that faces the same wedge.
  void glue_around_edges() {
    std::vector<EdgeUse> uses;
    uses.reserve(3 * tris_.size());
    for (size_t t = 0; t < tris_.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = tris_[t][size_t(k)], b = tris_[t][size_t((k + 1) % 3)];
        uses.push_back({std::min(a, b), std::max(a, b), int(t), a < b});
      }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
      return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.tri < y.tri;
    });
    size_t boundary = 0;
    const EdgeUse* first_boundary = nullptr;
    for (size_t i = 0; i < uses.size();) {
      size_t j = i;
      while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
      if (j - i == 1) {
        if (!first_boundary) first_boundary = &uses[i];
        ++boundary;
      } else {
        std::vector<EdgeUse> around(uses.begin() + long(i), uses.begin() + long(j));
        sort_around_edge(around);
        for (size_t k = 0; k < around.size(); ++k) {
          const EdgeUse& u = around[k];
          const EdgeUse& next = around[(k + 1) % around.size()];
          // the front side of a triangle that runs a -> b faces the counter-clockwise wedge (its normal is
          // (b - a) x (c - a)), the back side of one that runs b -> a
          const int u_ccw = u.forward ? front(u.tri) : back(u.tri);
          const int next_cw = next.forward ? back(next.tri) : front(next.tri);
          sides_.join(u_ccw, next_cw);
        }
      }
      i = j;
    }
    if (boundary > 0)
      fail("the surface is open: " + std::to_string(boundary) + (boundary == 1 ? " boundary edge" : " boundary edges") +
           " (e.g. between vertices " + vid(first_boundary->a) + " and " + vid(first_boundary->b) +
           "); a surface domain must be closed");
  }

  // The triangles at edge a-b in counter-clockwise order about a -> b, from the first one: by the half-space of
  // their third vertex relative to the first triangle's plane, then by orientation within it.
  void sort_around_edge(std::vector<EdgeUse>& around) const {
    const Point &a = p(around[0].a), &b = p(around[0].b), &c0 = p(third(around[0]));
    auto half = [&](const EdgeUse& u) {  // 0: c0's direction, 1: (0, pi), 2: pi, 3: (pi, 2 pi)
      if (u.tri == around[0].tri) return 0;
      const Point& c = p(third(u));
      const CGAL::Orientation o = CGAL::orientation(a, b, c0, c);
      if (o == CGAL::POSITIVE) return 1;
      if (o == CGAL::NEGATIVE) return 3;
      return CGAL::coplanar_orientation(a, b, c0, c) == CGAL::POSITIVE ? 0 : 2;
    };
    std::vector<std::pair<int, EdgeUse>> keyed;
    for (const EdgeUse& u : around) keyed.emplace_back(half(u), u);
    std::stable_sort(keyed.begin(), keyed.end(), [&](const auto& x, const auto& y) {
      if (x.first != y.first) return x.first < y.first;
      if (x.first == 0 || x.first == 2) return false;
      return CGAL::orientation(a, b, p(third(x.second)), p(third(y.second))) == CGAL::POSITIVE;
    });
    for (size_t k = 0; k < keyed.size(); ++k) {
      const size_t next = (k + 1) % keyed.size();
      const bool same_half = keyed[k].first == keyed[next].first && next != 0;
      const bool coplanar = same_half && (keyed[k].first == 0 || keyed[k].first == 2 ||
                                          CGAL::orientation(a, b, p(third(keyed[k].second)),
                                                            p(third(keyed[next].second))) == CGAL::COPLANAR);
      if (coplanar)
        fail("triangles " + std::to_string(keyed[k].second.tri) + " and " + std::to_string(keyed[next].second.tri) +
             " overlap along the edge between vertices " + vid(around[0].a) + " and " + vid(around[0].b));
      around[k] = keyed[k].second;
    }
  }

  // A negative shell bounds a new region; a positive one is an inner boundary of the innermost negative shell
  // that contains it (the unbounded region when none does).
  void number_regions() {
    const size_t nsides = 2 * tris_.size();
    std::vector<double> shell_volume(nsides, 0.0);
    for (size_t s = 0; s < nsides; ++s) {
      const double v = oriented_volume(int(s / 2));
      shell_volume[size_t(sides_.find(int(s)))] += s % 2 == 0 ? v : -v;  // oriented into the region it faces
    }
    region_of_shell_.assign(nsides, -1);
    std::vector<int> negative, positive;
    for (size_t s = 0; s < nsides; ++s) {
      const int root = sides_.find(int(s));
      if (root != int(s)) continue;
      if (shell_volume[s] < 0)
        region_of_shell_[s] = ++regions_, negative.push_back(int(s));
      else
        positive.push_back(int(s));
    }
    // the regions must be numbered by their first triangle: roots are not the smallest sides
    renumber_by_first_side(negative);
    for (int shell : positive) region_of_shell_[size_t(shell)] = containing_region(shell, negative, shell_volume);
  }

  void renumber_by_first_side(const std::vector<int>& negative) {
    std::vector<int> first(region_of_shell_.size(), -1);
    for (size_t s = 0; s < region_of_shell_.size(); ++s) {
      const int root = sides_.find(int(s));
      if (first[size_t(root)] < 0) first[size_t(root)] = int(s);
    }
    std::vector<int> order = negative;
    std::sort(order.begin(), order.end(), [&](int x, int y) { return first[size_t(x)] < first[size_t(y)]; });
    for (size_t k = 0; k < order.size(); ++k) region_of_shell_[size_t(order[k])] = int(k) + 1;
  }

  // The solid angle of triangle t (as oriented, flipped for a back side) seen from q.
  double solid_angle(int side, const double* q) const {
    const Tri& f = tris_[size_t(side / 2)];
    const int v1 = side % 2 == 0 ? f[1] : f[2], v2 = side % 2 == 0 ? f[2] : f[1];
    double r[3][3];
    const int vs[3] = {f[0], v1, v2};
    for (int k = 0; k < 3; ++k) {
      r[k][0] = p(vs[k]).x() - q[0], r[k][1] = p(vs[k]).y() - q[1], r[k][2] = p(vs[k]).z() - q[2];
    }
    auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    const double l0 = std::sqrt(dot(r[0], r[0])), l1 = std::sqrt(dot(r[1], r[1])), l2 = std::sqrt(dot(r[2], r[2]));
    const double cross[3] = {r[1][1] * r[2][2] - r[1][2] * r[2][1], r[1][2] * r[2][0] - r[1][0] * r[2][2],
                             r[1][0] * r[2][1] - r[1][1] * r[2][0]};
    const double num = dot(r[0], cross);
    const double den = l0 * l1 * l2 + dot(r[0], r[1]) * l2 + dot(r[0], r[2]) * l1 + dot(r[1], r[2]) * l0;
    return 2 * std::atan2(num, den);
  }

  // The region of a positive shell: a point just off its largest triangle, on the side the shell faces, and the
  // innermost negative shell whose winding number there is -1 (its triangles face inwards).
  int containing_region(int shell, const std::vector<int>& negative, const std::vector<double>& shell_volume) {
    int probe_side = -1;
    double largest = -1;
    for (size_t s = 0; s < region_of_shell_.size(); ++s)
      if (sides_.find(int(s)) == shell) {
        const Tri& f = tris_[s / 2];
        const double area2 = CGAL::squared_area(p(f[0]), p(f[1]), p(f[2]));
        if (area2 > largest) largest = area2, probe_side = int(s);
      }
    const Tri& f = tris_[size_t(probe_side / 2)];
    K::Vector_3 n = CGAL::cross_product(p(f[1]) - p(f[0]), p(f[2]) - p(f[0]));
    n = n / std::sqrt(n.squared_length());
    if (probe_side % 2 == 1) n = -n;
    const double offset = 1e-6 * std::sqrt(std::sqrt(largest));
    const Point g = CGAL::centroid(p(f[0]), p(f[1]), p(f[2])) + offset * n;
    const double q[3] = {g.x(), g.y(), g.z()};
    int best = 0;
    double best_volume = std::numeric_limits<double>::infinity();
    for (int other : negative) {
      if (!(std::abs(shell_volume[size_t(other)]) < best_volume)) continue;
      double w = 0;
      for (size_t s = 0; s < region_of_shell_.size(); ++s)
        if (sides_.find(int(s)) == other) w += solid_angle(int(s), q);
      if (w < -2 * std::acos(-1.0))
        best = region_of_shell_[size_t(other)], best_volume = std::abs(shell_volume[size_t(other)]);
    }
    return best;
  }

  // Breadth first over the regions, neighbours across a triangle, from the unbounded one.
  std::vector<int> depths(const std::vector<std::array<int, 2>>& sides) const {
    std::vector<std::vector<int>> adjacent(size_t(regions_) + 1);
    for (const auto& s : sides) adjacent[size_t(s[0])].push_back(s[1]), adjacent[size_t(s[1])].push_back(s[0]);
    std::vector<int> depth(size_t(regions_) + 1, -1), queue{0};
    depth[0] = 0;
    for (size_t k = 0; k < queue.size(); ++k)
      for (int r : adjacent[size_t(queue[k])])
        if (depth[size_t(r)] < 0) depth[size_t(r)] = depth[size_t(queue[k])] + 1, queue.push_back(r);
    for (int& d : depth) d = std::max(d, 0);  // a region no path reaches (cannot happen for closed shells)
    return depth;
  }
};

// Whether direction a - v lies in the wedge at v between rays v -> c and v -> d (a, v, c, d coplanar, rays not
// collinear), its two boundary rays included.
bool in_wedge(const Point& v, const Point& c, const Point& d, const Point& a) {
  const CGAL::Orientation o1 = CGAL::coplanar_orientation(v, c, d, a), o2 = CGAL::coplanar_orientation(v, d, c, a);
  if (o1 == CGAL::NEGATIVE || o2 == CGAL::NEGATIVE) return false;
  if (o1 == CGAL::COLLINEAR) return CGAL::angle(a, v, c) == CGAL::ACUTE;
  if (o2 == CGAL::COLLINEAR) return CGAL::angle(a, v, d) == CGAL::ACUTE;
  return true;
}

// Whether the segment from v (a vertex of t) to a meets triangle t = (v, c, d) beyond v: only when a is in t's
// plane, in the wedge of t at v.
bool edge_enters(const Point& v, const Point& a, const Point& c, const Point& d) {
  return CGAL::orientation(v, c, d, a) == CGAL::COPLANAR && in_wedge(v, c, d, a);
}

// Two triangles sharing exactly vertex v meet beyond it when an edge of one reaches into the other: its edge
// opposite v, or one of its edges at v (then in the other's plane, inside its wedge at v).
bool meet_beyond_vertex(const Point& v, const Point& a, const Point& b, const Point& c, const Point& d) {
  const K::Triangle_3 t1(v, a, b), t2(v, c, d);
  return CGAL::do_intersect(K::Segment_3(a, b), t2) || CGAL::do_intersect(K::Segment_3(c, d), t1) ||
         edge_enters(v, a, c, d) || edge_enters(v, b, c, d) || edge_enters(v, c, a, b) || edge_enters(v, d, a, b);
}

bool triangles_meet(const std::vector<Point>& pts, const Tri& f, const Tri& g) {
  int shared = 0, fv = -1, gv = -1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (f[size_t(i)] == g[size_t(j)]) ++shared, fv = i, gv = j;
  if (shared >= 2) return false;
  auto P = [&](int v) -> const Point& { return pts[size_t(v)]; };
  if (shared == 0)
    return CGAL::do_intersect(K::Triangle_3(P(f[0]), P(f[1]), P(f[2])), K::Triangle_3(P(g[0]), P(g[1]), P(g[2])));
  return meet_beyond_vertex(P(f[size_t(fv)]), P(f[size_t((fv + 1) % 3)]), P(f[size_t((fv + 2) % 3)]),
                            P(g[size_t((gv + 1) % 3)]), P(g[size_t((gv + 2) % 3)]));
}

}  // namespace

std::pair<int, int> first_self_intersection(const std::vector<Point>& points, const std::vector<Tri>& tris) {
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 3, const Tri*>;
  std::vector<Box> boxes;
  boxes.reserve(tris.size());
  for (const Tri& t : tris)
    boxes.emplace_back(points[size_t(t[0])].bbox() + points[size_t(t[1])].bbox() + points[size_t(t[2])].bbox(), &t);
  std::pair<int, int> first{-1, -1};
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    const int i = int(x.handle() - tris.data()), j = int(y.handle() - tris.data());
    const std::pair<int, int> pair = std::minmax(i, j);
    if (first.first >= 0 && !(pair < first)) return;
    if (triangles_meet(points, *x.handle(), *y.handle())) first = pair;
  });
  return first;
}

SurfaceRegions surface_regions(const std::vector<Point>& points, const std::vector<Tri>& tris, const std::string& name,
                               int base) {
  return RegionBuilder(points, tris, name, base).run();
}

}  // namespace hot::detail
