// The faces of a planar straight-line graph and the loops of a set of segments (planar_faces.hpp).
#include "planar_faces.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

namespace hot {

using geometry2d::orient;
using P = geometry2d::Point2;

double loop_signed_area(const std::vector<P>& loop) {
  double twice = 0;
  const P& o = loop[0];
  for (size_t i = 1; i + 1 < loop.size(); ++i)
    twice += (loop[i].x - o.x) * (loop[i + 1].y - o.y) - (loop[i].y - o.y) * (loop[i + 1].x - o.x);
  return 0.5 * twice;
}

namespace {

// The half-edges leaving every vertex, sorted counter-clockwise by angle from +x (exact); pos[h]: the place of
// half-edge h around its tail.
std::vector<std::vector<int>> half_edges_around(const std::vector<double>& xy, const std::vector<int>& segments,
                                                std::vector<int>& pos) {
  const int n = int(xy.size() / 2), m = int(segments.size() / 2);
  auto pt = [&](int v) { return P{xy[size_t(2 * v)], xy[size_t(2 * v + 1)]}; };
  auto head = [&](int h) { return segments[size_t(h ^ 1)]; };
  std::vector<std::vector<int>> out(static_cast<size_t>(n));
  for (int h = 0; h < 2 * m; ++h) out[size_t(segments[size_t(h)])].push_back(h);
  pos.assign(size_t(2 * m), 0);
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
  return out;
}

// The connected component (a representative vertex) of every vertex: union-find over the segments.
std::vector<int> components(int n, const std::vector<int>& segments) {
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int v) {
    return parent[size_t(v)] == v ? v : parent[size_t(v)] = find(parent[size_t(v)]);
  };
  for (size_t s = 0; 2 * s + 1 < segments.size(); ++s)
    parent[size_t(find(segments[2 * s]))] = find(segments[2 * s + 1]);
  for (int v = 0; v < n; ++v) parent[size_t(v)] = find(v);
  return parent;
}

// The larger side of the points' bounding box.
double extent_of(const std::vector<double>& xy) {
  if (xy.size() < 2) return 0;
  double lo[2] = {xy[0], xy[1]}, hi[2] = {xy[0], xy[1]};
  for (size_t v = 0; 2 * v + 1 < xy.size(); ++v)
    for (size_t c = 0; c < 2; ++c) lo[c] = std::min(lo[c], xy[2 * v + c]), hi[c] = std::max(hi[c], xy[2 * v + c]);
  return std::max(hi[0] - lo[0], hi[1] - lo[1]);
}

}  // namespace

PlanarFaces::PlanarFaces(const std::vector<double>& xy, const std::vector<int>& segments) {
  trace_cycles(xy, segments);
  const double extent = extent_of(xy);
  const double tiny = 1e-13 * extent * extent;  // a tree's two sides: zero area up to round-off
  for (size_t c = 0; c < cycles_.size(); ++c)
    if (area_[c] > tiny) bounded_.push_back(int(c));
  face_.resize(cycles_.size());
  for (size_t c = 0; c < cycles_.size(); ++c)
    face_[c] = area_[c] > tiny ? int(c) : face_around(cycles_[c][0], component_[c]);
}

void PlanarFaces::trace_cycles(const std::vector<double>& xy, const std::vector<int>& segments) {
  const int n = int(xy.size() / 2), m = int(segments.size() / 2);
  std::vector<int> pos;
  const std::vector<std::vector<int>> out = half_edges_around(xy, segments, pos);
  auto next = [&](int h) {
    const auto& around = out[size_t(segments[size_t(h ^ 1)])];
    const int k = pos[size_t(h ^ 1)], deg = int(around.size());
    return around[size_t((k + deg - 1) % deg)];
  };
  const std::vector<int> component = components(n, segments);
  cycle_of_.assign(size_t(2 * m), -1);
  for (int h0 = 0; h0 < 2 * m; ++h0) {
    if (cycle_of_[size_t(h0)] >= 0) continue;
    std::vector<P> poly;
    int h = h0;
    do {
      cycle_of_[size_t(h)] = int(cycles_.size());
      poly.push_back({xy[size_t(2 * segments[size_t(h)])], xy[size_t(2 * segments[size_t(h)] + 1)]});
      h = next(h);
    } while (h != h0);
    area_.push_back(loop_signed_area(poly));
    std::array<double, 4> box{poly[0].x, poly[0].x, poly[0].y, poly[0].y};
    for (const P& q : poly)
      box = {std::min(box[0], q.x), std::max(box[1], q.x), std::min(box[2], q.y), std::max(box[3], q.y)};
    box_.push_back(box);
    component_.push_back(component[size_t(segments[size_t(h0)])]);
    cycles_.push_back(std::move(poly));
  }
}

int PlanarFaces::face_around(const P& p, int exclude) const {
  int best = -1;
  for (int c : bounded_) {
    const auto& b = box_[size_t(c)];
    if (p.x < b[0] || p.x > b[1] || p.y < b[2] || p.y > b[3]) continue;
    if (component_[size_t(c)] != exclude && (best < 0 || area_[size_t(c)] < area_[size_t(best)]) &&
        geometry2d::crosses_odd(cycles_[size_t(c)], p))
      best = c;
  }
  return best;
}

PlanarFaces::P PlanarFaces::inner_point(int f) const {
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
  auto other = [&](int s, int p) {
    return segments[size_t(2 * s)] == p ? segments[size_t(2 * s + 1)] : segments[size_t(2 * s)];
  };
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

}  // namespace hot
