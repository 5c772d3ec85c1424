// Polygon domains (make_polygon_domain, include/hot/core/domain.hpp): closed loops (outer boundaries and holes),
// inside by the even-odd rule, with constraints inside (feature curves, fixed points) and the regions they cut
// the domain into. (Their files, Triangle .poly and simple-polygon vertex files: src/io/poly.cpp.)
//
// Predicates are exact (exact_predicates_2d.hpp), so the self-intersection test refuses every crossing or
// touching, however slight. Point location and closest-point queries go through a uniform grid of the segments
// (about one segment per cell).
#include <cstdio>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <utility>

#include "exact_predicates_2d.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "planar_faces.hpp"

namespace hot {

namespace {

using geometry2d::orient;
using geometry2d::point_text;
using P = geometry2d::Point2;

// Whether a polyline turns by more than ~5 degrees at b (from a to c): a corner.
bool turns(const P& a, const P& b, const P& c) {
  const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
  const double cosang = (ux * vx + uy * vy) / (std::hypot(ux, uy) * std::hypot(vx, vy));
  return cosang < 0.996;
}

// A loop segment (from vertex `index` to the next) and its bounding box, grown by a slack.
struct SegmentBox {
  int loop, index;
  double xmin, xmax, ymin, ymax;
};
// Every pair of the loops' segments whose boxes, grown by `slack`, overlap: visit(s, t) (a sweep over the sorted
// x-minima).
template <class Visit>
void for_overlapping_segments(const std::vector<std::vector<P>>& loops, double slack, const Visit& visit) {
  std::vector<SegmentBox> segs;
  for (size_t l = 0; l < loops.size(); ++l)
    for (size_t i = 0; i < loops[l].size(); ++i) {
      const P& a = loops[l][i];
      const P& b = loops[l][(i + 1) % loops[l].size()];
      segs.push_back({int(l), int(i), std::min(a.x, b.x) - slack, std::max(a.x, b.x) + slack,
                      std::min(a.y, b.y) - slack, std::max(a.y, b.y) + slack});
    }
  std::sort(segs.begin(), segs.end(), [](const SegmentBox& a, const SegmentBox& b) { return a.xmin < b.xmin; });
  for (size_t u = 0; u < segs.size(); ++u)
    for (size_t v = u + 1; v < segs.size() && segs[v].xmin <= segs[u].xmax; ++v) {
      const SegmentBox& s = segs[u];
      const SegmentBox& t = segs[v];
      if (s.ymax < t.ymin || t.ymax < s.ymin) continue;
      visit(s, t);
    }
}

class PolygonDomain final : public Domain {
 public:
  // curves: the constraints inside (split at their corners); points: corners besides the loops' own (the
  // curves' ends, junctions and kinks, their contacts with the boundary, fixed points).
  // region_points: x y ref each (a .poly's regional attributes)
  PolygonDomain(std::vector<std::vector<P>> loops, std::string name, double area, P lo, P hi,
                std::vector<std::vector<P>> curves = {}, std::vector<P> points = {},
                std::vector<double> region_points = {}, const std::vector<double>& segment_refs = {})
      : name_(std::move(name)),
        loops_(std::move(loops)),
        area_(area),
        lo_(lo),
        hi_(hi),
        curves_(std::move(curves)),
        points_(std::move(points)) {
    for (size_t k = 0; k + 4 < segment_refs.size(); k += 5)
      segment_ref_[segment_key({segment_refs[k], segment_refs[k + 1]}, {segment_refs[k + 2], segment_refs[k + 3]})] =
          int(segment_refs[k + 4]);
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
      const P pa = closest_on_segment(s, {a[0], a[1]}), pb = closest_on_segment(s, {b[0], b[1]}),
              pm = closest_on_segment(s, m);
      if (std::hypot(pa.x - a[0], pa.y - a[1]) <= tol && std::hypot(pb.x - b[0], pb.y - b[1]) <= tol &&
          std::hypot(pm.x - m.x, pm.y - m.y) <= tol) {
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
  // Each pair of the loops' segments that do not share a vertex and whose boxes grown by `below` overlap, at its
  // distance (the smallest of its ends' distances to the other segment: the loops do not cross).
  double narrowest_gap(double below, std::string* between) const override {
    const auto to_segment = [](const P& p, const P& a, const P& b) {
      const double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
      const double t = l2 > 0 ? std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
      return std::hypot(p.x - (a.x + t * ex), p.y - (a.y + t * ey));
    };
    const auto ends = [&](const SegmentBox& s) {
      const auto& loop = loops_[size_t(s.loop)];
      return std::pair<const P&, const P&>{loop[size_t(s.index)], loop[(size_t(s.index) + 1) % loop.size()]};
    };
    double best = std::numeric_limits<double>::infinity();
    P best_ends[4];
    for_overlapping_segments(loops_, below, [&](const SegmentBox& s, const SegmentBox& t) {
      const int n = int(loops_[size_t(s.loop)].size());
      if (s.loop == t.loop && ((s.index + 1) % n == t.index || (t.index + 1) % n == s.index)) return;
      const auto [sa, sb] = ends(s);
      const auto [ta, tb] = ends(t);
      const double g =
          std::min({to_segment(sa, ta, tb), to_segment(sb, ta, tb), to_segment(ta, sa, sb), to_segment(tb, sa, sb)});
      if (g < best && g < below) best = g, best_ends[0] = sa, best_ends[1] = sb, best_ends[2] = ta, best_ends[3] = tb;
    });
    if (best < below && between)
      *between = "the segment " + point_text(best_ends[0]) + "-" + point_text(best_ends[1]) + " and the segment " +
                 point_text(best_ends[2]) + "-" + point_text(best_ends[3]);
    return best;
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
    std::sort(extra_vertices.begin(), extra_vertices.end(),
              [](const P& a, const P& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    extra_vertices.erase(std::unique(extra_vertices.begin(), extra_vertices.end(),
                                     [](const P& a, const P& b) { return a.x == b.x && a.y == b.y; }),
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
      for (size_t i = 0; i < loop.size(); ++i)
        segments.insert(segments.end(), {id(loop[i]), id(loop[(i + 1) % loop.size()])});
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

using Fail = std::function<void(const std::string&)>;

// The constraints of a polygon domain, checked and split at their corners.
struct FeatureGraph {
  std::vector<std::vector<P>> curves;
  std::vector<P> points;
};

// The loops and the constraints as one graph: one id per distinct point, loop vertices first (ids below
// `on_loop`), so that a curve meets the boundary or another curve exactly where they share a vertex.
struct ConstraintGraph {
  struct Seg {
    int a, b, curve;  // curve -1: a loop segment
  };
  PointIndex id;
  std::vector<Seg> segs;
  int on_loop = 0;
  std::vector<std::vector<int>> curve_ids;
  std::vector<int> point_ids;
  const std::vector<P>& pts() const { return id.points; }
  std::string seg_text(const Seg& s) const {
    const std::string where =
        s.curve < 0 ? std::string("the boundary") : "feature curve " + std::to_string(s.curve + 1);
    return "the segment of " + where + " from " + point_text(pts()[size_t(s.a)]) + " to " +
           point_text(pts()[size_t(s.b)]);
  }
};

// Feature curve c's points, each inside the domain and distinct from the one before: their ids.
std::vector<int> curve_points(ConstraintGraph& g, const std::vector<double>& f, size_t c, const Domain& domain,
                              const Fail& fail) {
  const std::string cname = "feature curve " + std::to_string(c + 1);
  if (f.size() % 2 != 0) fail(cname + " has an odd number of coordinates");
  if (f.size() < 4) fail(cname + " has fewer than 2 points");
  std::vector<int> ids;
  for (size_t i = 0; i < f.size(); i += 2) {
    const P p{f[i], f[i + 1]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      fail(cname + ": point " + std::to_string(i / 2 + 1) + " has a non-finite coordinate");
    if (!domain.contains(p.data()))
      fail(cname + ": point " + std::to_string(i / 2 + 1) + " " + point_text(p) + " is outside the domain");
    ids.push_back(g.id(p));
    if (ids.size() > 1 && ids[ids.size() - 2] == ids.back())
      fail(cname + ": points " + std::to_string(i / 2) + " and " + std::to_string(i / 2 + 1) + " are both at " +
           point_text(p));
  }
  if (ids.size() == 3 && ids.front() == ids.back()) fail(cname + " is closed with only 2 distinct points");
  return ids;
}

ConstraintGraph constraint_graph(const std::vector<std::vector<P>>& loops, const PolygonFeatures& features,
                                 const Domain& domain, const Fail& fail) {
  ConstraintGraph g;
  for (size_t l = 0; l < loops.size(); ++l)
    for (size_t i = 0; i < loops[l].size(); ++i)
      g.segs.push_back({g.id(loops[l][i]), g.id(loops[l][(i + 1) % loops[l].size()]), -1});
  g.on_loop = int(g.pts().size());
  for (size_t c = 0; c < features.curves.size(); ++c) {
    std::vector<int> ids = curve_points(g, features.curves[c], c, domain, fail);
    for (size_t i = 0; i + 1 < ids.size(); ++i) g.segs.push_back({ids[i], ids[i + 1], int(c)});
    g.curve_ids.push_back(std::move(ids));
  }
  for (size_t k = 0; k + 1 < features.points.size(); k += 2) {
    const P p{features.points[k], features.points[k + 1]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !domain.contains(p.data()))
      fail("fixed point " + std::to_string(k / 2 + 1) + " " + point_text(p) + " is outside the domain");
    g.point_ids.push_back(g.id(p));
  }
  return g;
}

// Crossings of the curves (the loops among themselves are checked already), and curve segments between two
// boundary vertices that still run outside (across a notch): their midpoints.
void check_crossings(const ConstraintGraph& g, const Domain& domain, const Fail& fail) {
  std::vector<std::array<int, 2>> ends;
  for (const auto& s : g.segs) ends.push_back({s.a, s.b});
  const auto [s, t] = geometry2d::first_meeting(
      g.pts(), ends, [&](int u, int v) { return g.segs[size_t(u)].curve >= 0 || g.segs[size_t(v)].curve >= 0; });
  if (s >= 0) {
    const auto& a = g.segs[size_t(s)];
    const auto& b = g.segs[size_t(t)];
    fail(g.seg_text(a.curve >= 0 ? a : b) + " meets " + g.seg_text(a.curve >= 0 ? b : a) +
         " other than at a shared vertex");
  }
  const std::vector<P>& pts = g.pts();
  for (const auto& seg : g.segs) {
    if (seg.curve < 0) continue;
    const P m{0.5 * (pts[size_t(seg.a)].x + pts[size_t(seg.b)].x), 0.5 * (pts[size_t(seg.a)].y + pts[size_t(seg.b)].y)};
    if (!domain.contains(m.data())) fail(g.seg_text(seg) + " runs outside the domain");
  }
}

// Corners: curve vertices on other than two curve segments, on the boundary, or where the curve turns; and the
// fixed points.
std::vector<char> corners_of(const ConstraintGraph& g) {
  const std::vector<P>& pts = g.pts();
  std::vector<int> degree(pts.size(), 0);
  for (const auto& s : g.segs)
    if (s.curve >= 0) ++degree[size_t(s.a)], ++degree[size_t(s.b)];
  std::vector<char> corner(pts.size(), 0);
  for (size_t v = 0; v < pts.size(); ++v) corner[v] = degree[v] > 0 && (degree[v] != 2 || int(v) < g.on_loop);
  for (const auto& ids : g.curve_ids) {
    const bool closed = ids.front() == ids.back();
    const size_t n = closed ? ids.size() - 1 : ids.size();
    for (size_t i = 0; i < n; ++i) {
      if (!closed && (i == 0 || i + 1 == n)) continue;
      const int a = ids[(i + n - 1) % n], b = ids[i], c = ids[(i + 1) % n];
      if (degree[size_t(b)] == 2 && turns(pts[size_t(a)], pts[size_t(b)], pts[size_t(c)])) corner[size_t(b)] = 1;
    }
  }
  for (int p : g.point_ids) corner[size_t(p)] = 1;
  return corner;
}

// The corners, and the curves split at them (a closed curve starts at its first corner, or stays one closed
// loop).
FeatureGraph split_at_corners(const ConstraintGraph& g, const std::vector<char>& corner) {
  const std::vector<P>& pts = g.pts();
  FeatureGraph out;
  for (size_t v = 0; v < pts.size(); ++v)
    if (corner[v]) out.points.push_back(pts[v]);
  for (const auto& ids : g.curve_ids) {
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

FeatureGraph feature_graph(const std::vector<std::vector<P>>& loops, const PolygonFeatures& features,
                           const Domain& domain, const Fail& fail) {
  const ConstraintGraph g = constraint_graph(loops, features, domain, fail);
  check_crossings(g, domain, fail);
  return split_at_corners(g, corners_of(g));
}

// How messages name the loops and their vertices.
struct LoopNames {
  const VertexNamer& namer;
  bool single;
  std::string vertex(int l, int i) const {
    if (namer) return namer(l, i);
    return "vertex " + std::to_string(i + 1) + (single ? std::string() : " of loop " + std::to_string(l + 1));
  }
  std::string loop(size_t l) const { return single ? std::string("the polygon") : "loop " + std::to_string(l + 1); }
};

// The flat loops as points, a last vertex repeating the first dropped.
std::vector<std::vector<P>> loops_of(const std::vector<std::vector<double>>& flat_loops, const Fail& fail) {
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
  return loops;
}

// Every loop has 3 vertices or more, finite and without duplicate consecutive ones; lo, hi: their bounding box.
void check_vertices(const std::vector<std::vector<P>>& loops, const LoopNames& names, const Fail& fail, P& lo, P& hi) {
  lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  hi = {-lo.x, -lo.y};
  for (size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    if (loop.size() < 3)
      fail(names.loop(l) + " has " + std::to_string(loop.size()) + (loop.size() == 1 ? " vertex" : " vertices") +
           " (at least 3 are needed)");
    for (size_t i = 0; i < loop.size(); ++i) {
      if (!std::isfinite(loop[i].x) || !std::isfinite(loop[i].y))
        fail(names.vertex(int(l), int(i)) + " has a non-finite coordinate");
      lo.x = std::min(lo.x, loop[i].x), lo.y = std::min(lo.y, loop[i].y);
      hi.x = std::max(hi.x, loop[i].x), hi.y = std::max(hi.y, loop[i].y);
    }
    for (size_t i = 0; i < loop.size(); ++i) {
      const size_t j = (i + 1) % loop.size();
      if (loop[i].x == loop[j].x && loop[i].y == loop[j].y)
        fail("duplicate consecutive vertices: " + names.vertex(int(l), int(i)) + " and " +
             names.vertex(int(l), int(j)) + " are both at " + point_text(loop[i]));
    }
  }
}

// The signed areas of the loops; a loop whose vertices are all collinear is refused.
std::vector<double> loop_areas(const std::vector<std::vector<P>>& loops, const LoopNames& names, const Fail& fail) {
  std::vector<double> areas(loops.size());
  for (size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    bool collinear = true;
    for (size_t i = 2; i < loop.size() && collinear; ++i)
      collinear = orient(loop[0].data(), loop[1].data(), loop[i].data()) == 0;
    areas[l] = loop_signed_area(loop);
    if (collinear) fail(names.loop(l) + " has zero area (its vertices are collinear)");
  }
  return areas;
}

// Self-intersection: every pair of loop segments whose boxes overlap (for_overlapping_segments).
class LoopSweep {
 public:
  LoopSweep(const std::vector<std::vector<P>>& loops, const LoopNames& names, const Fail& fail)
      : loops_(loops), names_(names), fail_(fail) {}

  void run() {
    for_overlapping_segments(loops_, 0.0, [this](const S& s, const S& t) {
      if (s.loop == t.loop)
        same_loop(s, t);
      else
        other_loops(s, t);
    });
  }

 private:
  using S = SegmentBox;
  const P& vtx(int l, int i) const {
    const auto& loop = loops_[size_t(l)];
    return loop[size_t(i) % loop.size()];
  }
  std::string seg_text(const S& s) const {
    const int n = int(loops_[size_t(s.loop)].size());
    return "the segment from " + names_.vertex(s.loop, s.index) + " " + point_text(vtx(s.loop, s.index)) + " to " +
           names_.vertex(s.loop, (s.index + 1) % n) + " " + point_text(vtx(s.loop, s.index + 1));
  }
  bool intersect(const S& s, const S& t) const {
    return geometry2d::segments_intersect(vtx(s.loop, s.index).data(), vtx(s.loop, s.index + 1).data(),
                                          vtx(t.loop, t.index).data(), vtx(t.loop, t.index + 1).data());
  }
  void same_loop(const S& s, const S& t) const {
    const int n = int(loops_[size_t(s.loop)].size());
    bool meet;
    if ((s.index + 1) % n == t.index)
      meet = geometry2d::folds_back(vtx(s.loop, s.index), vtx(s.loop, s.index + 1), vtx(t.loop, t.index + 1));
    else if ((t.index + 1) % n == s.index)
      meet = geometry2d::folds_back(vtx(t.loop, t.index), vtx(t.loop, t.index + 1), vtx(s.loop, s.index + 1));
    else
      meet = intersect(s, t);
    if (!meet) return;
    const S& first = s.index < t.index ? s : t;
    const S& second = s.index < t.index ? t : s;
    fail_((names_.single ? std::string("the polygon") : names_.loop(size_t(s.loop))) +
          " is self-intersecting: " + seg_text(first) + " meets " + seg_text(second));
  }
  void other_loops(const S& s, const S& t) const {
    if (!intersect(s, t)) return;
    const S& first = s.loop < t.loop ? s : t;
    const S& second = s.loop < t.loop ? t : s;
    fail_("loops " + std::to_string(first.loop + 1) + " and " + std::to_string(second.loop + 1) +
          " cross or touch: " + seg_text(first) + " meets " + seg_text(second));
  }
  const std::vector<std::vector<P>>& loops_;
  const LoopNames& names_;
  const Fail& fail_;
};

// Even-odd area: a loop nested inside an odd number of others bounds a hole.
double even_odd_area(const std::vector<std::vector<P>>& loops, const std::vector<double>& areas) {
  double area = 0;
  for (size_t l = 0; l < loops.size(); ++l) {
    int depth = 0;
    for (size_t m = 0; m < loops.size(); ++m)
      if (m != l && geometry2d::crosses_odd(loops[m], loops[l][0])) ++depth;
    area += (depth % 2 == 0 ? 1.0 : -1.0) * std::abs(areas[l]);
  }
  return area;
}

}  // namespace

std::string domain_extent_problem(const double* lo, const double* hi, int dim) {
  double extent = 0, largest_coordinate = 0;
  for (int c = 0; c < dim; ++c) {
    extent = std::max(extent, hi[c] - lo[c]);
    largest_coordinate = std::max({largest_coordinate, std::abs(lo[c]), std::abs(hi[c])});
  }
  char text[300];
  if (extent >= kSmallestDomain && extent <= kLargestDomain) {
    if (!(largest_coordinate > kFarthestDomain * extent)) return {};
    std::snprintf(text, sizeof text,
                  "the domain spans %.3g at coordinates up to %.6g, %.3g times its size from the origin: hot "
                  "meshes domains up to %g times their size from it (beyond, a double's 16 digits keep too few "
                  "across the domain); translate it nearer the origin",
                  extent, largest_coordinate, largest_coordinate / extent, kFarthestDomain);
    return text;
  }
  std::snprintf(text, sizeof text,
                "the domain spans %.3g: hot meshes domains %g to %g across (squared lengths and "
                "the HOT energies, fifth powers of lengths, leave a double's range beyond)",
                extent, kSmallestDomain, kLargestDomain);
  return text;
}

std::unique_ptr<Domain> make_polygon_domain(std::vector<std::vector<double>> flat_loops, std::string name,
                                            const VertexNamer& namer, const PolygonFeatures& features) {
  const Fail fail = [&](const std::string& why) -> void { throw GeometryError(name + ": " + why); };
  std::vector<std::vector<P>> loops = loops_of(flat_loops, fail);
  const LoopNames names{namer, loops.size() == 1};
  P lo, hi;
  check_vertices(loops, names, fail, lo, hi);
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  const double box_lo[2] = {lo.x, lo.y}, box_hi[2] = {hi.x, hi.y};
  if (const std::string why = domain_extent_problem(box_lo, box_hi, 2); !why.empty()) fail(why);
  const std::vector<double> areas = loop_areas(loops, names, fail);
  LoopSweep(loops, names, fail).run();
  // A simple loop of (relatively) negligible area is degenerate all the same.
  for (size_t l = 0; l < loops.size(); ++l)
    if (std::abs(areas[l]) <= 1e-14 * extent * extent) fail(names.loop(l) + " has zero area");
  const double area = even_odd_area(loops, areas);
  if (features.empty()) return std::make_unique<PolygonDomain>(std::move(loops), std::move(name), area, lo, hi);
  auto domain = std::make_unique<PolygonDomain>(loops, name, area, lo, hi);  // for the inside tests
  FeatureGraph g = feature_graph(loops, features, *domain, fail);
  if (features.regions.size() % 3 != 0) fail("region points: expected x y ref triples");
  for (size_t k = 0; k + 2 < features.regions.size(); k += 3)
    if (!domain->contains(&features.regions[k]))
      fail("region point " + std::to_string(k / 3 + 1) + " " +
           point_text({features.regions[k], features.regions[k + 1]}) + " is outside the domain");
  return std::make_unique<PolygonDomain>(std::move(loops), std::move(name), area, lo, hi, std::move(g.curves),
                                         std::move(g.points), features.regions, features.segment_refs);
}

}  // namespace hot
