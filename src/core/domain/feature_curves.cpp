// Feature curves: polylines with closest-point queries, and their sampling at a spacing
// (include/hot/core/domain.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <unordered_set>

#include "hot/core/domain.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/error.hpp"

namespace hot {

namespace {
// Closest point of segment [a, b] to x: the parameter t in [0, 1] and the squared distance.
double closest_on_segment(int d, const double* a, const double* b, const double* x, double& t) {
  double ab2 = 0, axab = 0;
  for (int c = 0; c < d; ++c) {
    ab2 += (b[c] - a[c]) * (b[c] - a[c]);
    axab += (x[c] - a[c]) * (b[c] - a[c]);
  }
  t = ab2 > 0 ? std::clamp(axab / ab2, 0.0, 1.0) : 0.0;
  double s = 0;
  for (int c = 0; c < d; ++c) {
    const double q = t == 1.0 ? b[c] : a[c] + t * (b[c] - a[c]);
    s += (x[c] - q) * (x[c] - q);
  }
  return s;
}
double segment_length(int d, const double* a, const double* b) {
  double s = 0;
  for (int c = 0; c < d; ++c) s += (b[c] - a[c]) * (b[c] - a[c]);
  return std::sqrt(s);
}
}  // namespace

// The segments of the curves in a uniform grid of cubic cells (each segment in every cell its bounding box
// meets), for nearest(): the cells around a point, ring by ring, until no farther cell can hold a closer segment.
struct FeatureCurves::SegmentGrid {
  int dim = 0;
  double lo[3] = {0, 0, 0}, cell = 1;
  long n[3] = {1, 1, 1};
  std::vector<long> start;                 // per cell, into items (CSR)
  std::vector<std::pair<int, int>> items;  // (curve, first coordinate of the segment's first point)

  SegmentGrid(int d, const std::vector<std::vector<double>>& polylines) : dim(d) {
    double hi[3] = {0, 0, 0}, total = 0;
    long segments = 0;
    for (int c = 0; c < 3; ++c) lo[c] = c < d ? std::numeric_limits<double>::infinity() : 0, hi[c] = c < d ? -lo[c] : 0;
    for (const auto& p : polylines)
      for (size_t k = 0; k < p.size(); k += size_t(d)) {
        for (int c = 0; c < d; ++c)
          lo[c] = std::min(lo[c], p[k + size_t(c)]), hi[c] = std::max(hi[c], p[k + size_t(c)]);
        if (k + size_t(2 * d) <= p.size()) total += segment_length(d, &p[k], &p[k + size_t(d)]), ++segments;
      }
    double extent = 0;
    for (int c = 0; c < d; ++c) extent = std::max(extent, hi[c] - lo[c]);
    cell = std::max({total / double(std::max(1L, segments)), extent / 256, 1e-300});
    for (int c = 0; c < d; ++c) n[c] = std::max(1L, long(std::floor((hi[c] - lo[c]) / cell)) + 1);
    std::vector<std::vector<std::pair<int, int>>> buckets(size_t(n[0] * n[1] * n[2]));
    for (int curve = 0; curve < int(polylines.size()); ++curve) {
      const auto& p = polylines[size_t(curve)];
      for (size_t k = 0; k + size_t(2 * d) <= p.size(); k += size_t(d)) {
        long i0[3] = {0, 0, 0}, i1[3] = {0, 0, 0};
        for (int c = 0; c < d; ++c) {
          i0[c] = index(c, std::min(p[k + size_t(c)], p[k + size_t(d + c)]));
          i1[c] = index(c, std::max(p[k + size_t(c)], p[k + size_t(d + c)]));
        }
        for (long z = i0[2]; z <= i1[2]; ++z)
          for (long y = i0[1]; y <= i1[1]; ++y)
            for (long x = i0[0]; x <= i1[0]; ++x)
              buckets[size_t((z * n[1] + y) * n[0] + x)].emplace_back(curve, int(k));
      }
    }
    start.assign(buckets.size() + 1, 0);
    for (size_t b = 0; b < buckets.size(); ++b) start[b + 1] = start[b] + long(buckets[b].size());
    items.reserve(size_t(start.back()));
    for (const auto& b : buckets) items.insert(items.end(), b.begin(), b.end());
  }
  long index(int c, double v) const { return std::clamp(long(std::floor((v - lo[c]) / cell)), 0L, n[c] - 1); }
  bool inside(const double* x) const {
    for (int c = 0; c < dim; ++c)
      if (!(x[c] >= lo[c] && x[c] <= lo[c] + double(n[c]) * cell)) return false;
    return true;
  }
};

FeatureCurves::FeatureCurves(int dim, std::vector<std::vector<double>> polylines)
    : dim_(dim), polylines_(std::move(polylines)) {
  for (const auto& p : polylines_) {
    if (p.size() < size_t(2 * dim) || p.size() % size_t(dim) != 0)
      throw Error("feature curve: a polyline needs at least two points of " + std::to_string(dim) + " coordinates");
    double len = 0;
    for (size_t k = 0; k + size_t(2 * dim) <= p.size(); k += size_t(dim))
      len += segment_length(dim, &p[k], &p[k + size_t(dim)]);
    length_.push_back(len);
  }
  if (!polylines_.empty()) grid_ = std::make_shared<const SegmentGrid>(dim, polylines_);
}

bool FeatureCurves::closed(int curve) const {
  const auto& p = polylines_[size_t(curve)];
  return std::equal(p.begin(), p.begin() + dim_, p.end() - dim_);
}

double FeatureCurves::project(int curve, const double* x, double* out) const {
  const auto& p = polylines_[size_t(curve)];
  double best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + size_t(2 * dim_) <= p.size(); k += size_t(dim_)) {
    double t;
    const double s = closest_on_segment(dim_, &p[k], &p[k + size_t(dim_)], x, t);
    if (s < best) {
      best = s;
      for (int c = 0; c < dim_; ++c)
        out[c] =
            t == 1.0 ? p[k + size_t(dim_ + c)] : p[k + size_t(c)] + t * (p[k + size_t(dim_ + c)] - p[k + size_t(c)]);
    }
  }
  return best;
}

int FeatureCurves::nearest(const double* x, double* out, double* squared_distance, double within2) const {
  if (!grid_ || !grid_->inside(x)) {
    double d2 = 0;
    const int c = nearest_by_scan(x, out, &d2);
    if (squared_distance) *squared_distance = d2;
    return d2 <= within2 ? c : -1;
  }
  const SegmentGrid& g = *grid_;
  long at[3] = {0, 0, 0};
  for (int c = 0; c < dim_; ++c) at[c] = g.index(c, x[c]);
  // the closest segment, the first (curve, segment) among equally close ones, as the scan finds it
  double best = std::numeric_limits<double>::infinity();
  std::pair<int, int> best_item{-1, -1};
  const long rings = std::max({g.n[0], g.n[1], g.n[2]});
  for (long r = 0; r <= rings; ++r) {
    // every segment not seen yet is at least (r - 1) cells away from x
    const double unseen = double(r - 1) * g.cell;
    if (r >= 2 && (unseen > std::sqrt(best) * (1 + 1e-12) || unseen * unseen > within2 * (1 + 1e-12))) break;
    long lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int c = 0; c < dim_; ++c) lo[c] = std::max(0L, at[c] - r), hi[c] = std::min(g.n[c] - 1, at[c] + r);
    for (long z = lo[2]; z <= hi[2]; ++z)
      for (long y = lo[1]; y <= hi[1]; ++y)
        for (long xi = lo[0]; xi <= hi[0]; ++xi) {
          const long ring = std::max({std::abs(xi - at[0]), std::abs(y - at[1]), std::abs(z - at[2])});
          if (ring != r) continue;
          const long cell = (z * g.n[1] + y) * g.n[0] + xi;
          for (long k = g.start[size_t(cell)]; k < g.start[size_t(cell) + 1]; ++k) {
            const auto item = g.items[size_t(k)];
            const auto& p = polylines_[size_t(item.first)];
            double t;
            const double s = closest_on_segment(dim_, &p[size_t(item.second)], &p[size_t(item.second + dim_)], x, t);
            if (s < best || (s == best && item < best_item)) {
              best = s, best_item = item;
              for (int c = 0; c < dim_; ++c) {
                const size_t a = size_t(item.second + c), b = size_t(item.second + dim_ + c);
                out[c] = t == 1.0 ? p[b] : p[a] + t * (p[b] - p[a]);
              }
            }
          }
        }
  }
  if (squared_distance) *squared_distance = best;
  return best <= within2 ? best_item.first : -1;
}

int FeatureCurves::nearest_by_scan(const double* x, double* out, double* squared_distance) const {
  int best_curve = -1;
  double best = std::numeric_limits<double>::infinity(), q[3];
  for (int c = 0; c < size(); ++c) {
    const double s = project(c, x, q);
    if (s < best) {
      best = s, best_curve = c;
      std::copy_n(q, dim_, out);
    }
  }
  if (squared_distance) *squared_distance = best;
  return best_curve;
}

double FeatureCurves::arc_parameter(int curve, const double* x) const {
  const auto& p = polylines_[size_t(curve)];
  double best = std::numeric_limits<double>::infinity(), arc = 0, best_arc = 0;
  for (size_t k = 0; k + size_t(2 * dim_) <= p.size(); k += size_t(dim_)) {
    double t;
    const double s = closest_on_segment(dim_, &p[k], &p[k + size_t(dim_)], x, t);
    const double l = segment_length(dim_, &p[k], &p[k + size_t(dim_)]);
    if (s < best) best = s, best_arc = arc + t * l;
    arc += l;
  }
  return best_arc;
}

void FeatureCurves::point_at(int curve, double s, double* out) const {
  const auto& p = polylines_[size_t(curve)];
  s = std::clamp(s, 0.0, length_[size_t(curve)]);
  double arc = 0;
  for (size_t k = 0; k + size_t(2 * dim_) <= p.size(); k += size_t(dim_)) {
    const double l = segment_length(dim_, &p[k], &p[k + size_t(dim_)]);
    if (arc + l >= s || k + size_t(3 * dim_) > p.size()) {
      const double t = l > 0 ? std::clamp((s - arc) / l, 0.0, 1.0) : 0.0;
      for (int c = 0; c < dim_; ++c) out[c] = p[k + size_t(c)] + t * (p[k + size_t(dim_ + c)] - p[k + size_t(c)]);
      return;
    }
    arc += l;
  }
  std::copy_n(p.data(), dim_, out);
}

std::vector<int> polyline_bends(const std::vector<double>& polyline, int dim, double tolerance) {
  const int n = int(polyline.size() / size_t(dim));
  std::vector<int> kept;
  if (n < 3) return kept;
  // iterative Douglas-Peucker over index ranges [i, j]
  std::vector<std::pair<int, int>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    double far = -1;
    int k_far = -1;
    for (int k = i + 1; k < j; ++k) {
      double t;
      const double s = closest_on_segment(dim, &polyline[size_t(i * dim)], &polyline[size_t(j * dim)],
                                          &polyline[size_t(k * dim)], t);
      if (s > far) far = s, k_far = k;
    }
    if (k_far < 0 || far <= tolerance * tolerance) continue;
    kept.push_back(k_far);
    stack.push_back({i, k_far});
    stack.push_back({k_far, j});
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

namespace {

// The points of curve c at the arc lengths `arcs` into out, those on one of `corners` (within 1e-9 of the
// local spacing, the first point of a closed loop through a corner) left out.
void emit_curve_points(const FeatureCurves& curves, int c, const std::vector<double>& arcs,
                       const std::function<double(const double*)>& spacing, const std::vector<double>& corners,
                       std::vector<double>& out) {
  double q[3];
  for (double arc : arcs) {
    curves.point_at(c, arc, q);
    const double h = spacing(q);
    bool at_corner = false;
    for (size_t k = 0; k + size_t(curves.dim()) <= corners.size() && !at_corner; k += size_t(curves.dim())) {
      double s = 0;
      for (int i = 0; i < curves.dim(); ++i) s += (q[i] - corners[k + size_t(i)]) * (q[i] - corners[k + size_t(i)]);
      at_corner = s <= 1e-18 * h * h;
    }
    if (!at_corner) out.insert(out.end(), q, q + curves.dim());
  }
}

// The arc lengths of n pieces of curve c (its inner points; a closed loop's first point too).
std::vector<double> even_arcs(const FeatureCurves& curves, int c, long pieces) {
  std::vector<double> arcs;
  for (long j = curves.closed(c) ? 0 : 1; j < pieces; ++j)
    arcs.push_back(curves.length(c) * double(j) / double(pieces));
  return arcs;
}

}  // namespace

std::vector<double> sample_feature_curves(const FeatureCurves& curves, double h, long budget,
                                          const std::vector<double>& corners) {
  std::vector<double> out;
  if (curves.size() == 0 || budget <= 0 || !(h > 0)) return out;
  double total = 0;
  for (int c = 0; c < curves.size(); ++c) total += curves.length(c);
  // every curve gets round(L / h) pieces (closed loops at least 3 points); coarser when over budget
  auto pieces_at = [&](int c, double spacing) {
    return std::max<long>(curves.closed(c) ? 3 : 1, std::lround(curves.length(c) / spacing));
  };
  auto count = [&](double spacing) {
    long n = 0;
    for (int c = 0; c < curves.size(); ++c) n += curves.closed(c) ? pieces_at(c, spacing) : pieces_at(c, spacing) - 1;
    return n;
  };
  double spacing = h;
  while (count(spacing) > budget && spacing < 4 * total) spacing *= 1.1;
  if (count(spacing) > budget) return out;
  const auto uniform = [spacing](const double*) { return spacing; };
  for (int c = 0; c < curves.size(); ++c)
    emit_curve_points(curves, c, even_arcs(curves, c, pieces_at(c, spacing)), uniform, corners, out);
  return out;
}

std::vector<double> sample_feature_curves(const FeatureCurves& curves,
                                          const std::function<double(const double*)>& spacing,
                                          const std::vector<double>& corners) {
  std::vector<double> out;
  for (int c = 0; c < curves.size(); ++c) {
    // the number of spacings along the curve, N(s) = integral of 1 / spacing, in steps of an eighth of the
    // spacing (midpoint rule): arcs[k], at[k]
    const double length = curves.length(c);
    std::vector<double> arcs{0.0}, at{0.0};
    double x[3], mid[3];
    while (arcs.back() < length) {
      curves.point_at(c, arcs.back(), x);
      const double step = std::min(length - arcs.back(), std::max(spacing(x) / 8, 1e-9 * length));
      curves.point_at(c, arcs.back() + step / 2, mid);
      at.push_back(at.back() + step / spacing(mid));
      arcs.push_back(arcs.back() + step);
      if (!(std::isfinite(at.back()) && at.back() < 1e9)) throw Error("sample_feature_curves: spacing not positive");
    }
    // pieces of one spacing each: round(N) of them (closed loops at least 3), the k-th where N = k N_total / n
    const long pieces = std::max<long>(curves.closed(c) ? 3 : 1, std::lround(at.back()));
    std::vector<double> cut;
    size_t k = 1;
    for (long j = curves.closed(c) ? 0 : 1; j < pieces; ++j) {
      const double level = at.back() * double(j) / double(pieces);
      while (k + 1 < at.size() && at[k] < level) ++k;
      const double t = at[k] > at[k - 1] ? std::clamp((level - at[k - 1]) / (at[k] - at[k - 1]), 0.0, 1.0) : 0.0;
      cut.push_back(arcs[k - 1] + t * (arcs[k] - arcs[k - 1]));
    }
    emit_curve_points(curves, c, cut, spacing, corners, out);
  }
  return out;
}

namespace {

// The mesh's edges (i * n + j, i < j), the vertices some simplex uses, and the longest edge into out.
struct MeshEdges {
  std::unordered_set<long long> edges;
  std::vector<char> used;
};

MeshEdges mesh_edges(const Mesh& mesh, FeatureFidelity& out) {
  const int s = mesh.dim + 1, n = mesh.num_vertices();
  MeshEdges me;
  std::unordered_set<long long>& edges = me.edges;
  std::vector<char>& used = me.used;
  used.assign(size_t(n), 0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) {
      used[size_t(v[a])] = 1;
      for (int b = a + 1; b < s; ++b) {
        const long long i = std::min(v[a], v[b]), j = std::max(v[a], v[b]);
        if (edges.insert(i * n + j).second)
          out.longest_edge =
              std::max(out.longest_edge, segment_length(mesh.ambient_dim, mesh.point(v[a]), mesh.point(v[b])));
      }
    }
  }
  return me;
}

// vertices on the boundary, or on a curve inside the domain (2D)
std::vector<int> boundary_vertices(const Domain& domain, const Mesh& mesh, const std::vector<char>& used,
                                   const FeatureCurves& curves, double tol2) {
  const int d = domain.dim(), n = mesh.num_vertices();
  std::vector<int> boundary;
  const bool inside_curves = domain.interior_curve_length() > 0;
  for (int i = 0; i < n; ++i) {
    if (!used[size_t(i)]) continue;
    double q[3], s2 = 0;
    domain.project_to_boundary(mesh.point(i), q);
    for (int c = 0; c < d; ++c) s2 += (q[c] - mesh.point(i)[c]) * (q[c] - mesh.point(i)[c]);
    if (inside_curves && s2 > tol2) curves.nearest(mesh.point(i), q, &s2);
    if (s2 <= tol2) boundary.push_back(i);
  }
  return boundary;
}

// corners inside the domain (2D fixed points, isolated .poly vertices): their vertices count too
void add_inner_corner_vertices(const Domain& domain, const Mesh& mesh, const std::vector<char>& used,
                               const std::vector<double>& corners, double tol2, std::vector<int>& boundary) {
  const int d = domain.dim(), n = mesh.num_vertices();
  std::vector<double> inner_corners;
  for (size_t k = 0; k + size_t(d) <= corners.size(); k += size_t(d)) {
    double q[3], s2 = 0;
    domain.project_to_boundary(&corners[k], q);
    for (int c = 0; c < d; ++c) s2 += (q[c] - corners[k + size_t(c)]) * (q[c] - corners[k + size_t(c)]);
    if (s2 > tol2) inner_corners.insert(inner_corners.end(), corners.begin() + long(k), corners.begin() + long(k) + d);
  }
  if (inner_corners.empty()) return;
  std::vector<char> listed(size_t(n), 0);
  for (int i : boundary) listed[size_t(i)] = 1;
  for (int i = 0; i < n; ++i) {
    if (!used[size_t(i)] || listed[size_t(i)]) continue;
    for (size_t k = 0; k + size_t(d) <= inner_corners.size(); k += size_t(d)) {
      double s2 = 0;
      for (int c = 0; c < d; ++c)
        s2 += (inner_corners[k + size_t(c)] - mesh.point(i)[c]) * (inner_corners[k + size_t(c)] - mesh.point(i)[c]);
      if (s2 <= tol2) {
        boundary.push_back(i);
        break;
      }
    }
  }
}

// The boundary vertices on a corner (is_corner), and the corners with a vertex on them (out.corners_kept).
std::vector<char> corner_vertices(const Mesh& mesh, int d, const std::vector<double>& corners,
                                  const std::vector<int>& boundary, double tol2, FeatureFidelity& out) {
  std::vector<char> is_corner(size_t(mesh.num_vertices()), 0);
  for (size_t k = 0; k + size_t(d) <= corners.size(); k += size_t(d)) {
    bool kept = false;
    for (int i : boundary) {
      double s2 = 0;
      for (int c = 0; c < d; ++c)
        s2 += (corners[k + size_t(c)] - mesh.point(i)[c]) * (corners[k + size_t(c)] - mesh.point(i)[c]);
      if (s2 <= tol2) kept = true, is_corner[size_t(i)] = 1;
    }
    out.corners_kept += kept ? 1 : 0;
  }
  return is_corner;
}

// The Hausdorff distance between the mesh edge pa-pb and the part of curve c between arc parameters sa, sb
// into out.hausdorff.
// edge -> curve: points along the edge; curve -> edge: the polyline's points between the two vertices
void chain_edge_hausdorff(const FeatureCurves& curves, int c, int d, const double* pa, const double* pb, double sa,
                          double sb, FeatureFidelity& out) {
  const auto& poly = curves.polyline(c);
  double q[3];
  for (int j = 1; j < 8; ++j) {
    double x[3];
    for (int i = 0; i < d; ++i) x[i] = pa[i] + (pb[i] - pa[i]) * j / 8.0;
    out.hausdorff = std::max(out.hausdorff, std::sqrt(curves.project(c, x, q)));
  }
  double arc = 0;
  for (size_t v = 0; v + size_t(d) <= poly.size(); v += size_t(d)) {
    if (v > 0) arc += segment_length(d, &poly[v - size_t(d)], &poly[v]);
    const bool inside = sb > sa ? (arc > sa && arc < sb) : (arc > sa || arc < sb);  // (wraps on a closed loop)
    if (!inside) continue;
    double t;
    out.hausdorff = std::max(out.hausdorff, std::sqrt(closest_on_segment(d, pa, pb, &poly[v], t)));
  }
}

// Curve c: the boundary vertices on it in arc order (on_curve), and every consecutive pair as a chain edge,
// missing or measured.
void measure_chain(const FeatureCurves& curves, int c, const Mesh& mesh, const std::unordered_set<long long>& edges,
                   const std::vector<int>& boundary, const std::vector<char>& is_corner, double tol2,
                   std::vector<char>& on_curve, FeatureFidelity& out) {
  const int d = curves.dim(), n = mesh.num_vertices();
  std::vector<std::pair<double, int>> chain;
  double q[3];
  for (int i : boundary)
    if (curves.project(c, mesh.point(i), q) <= tol2) {
      chain.emplace_back(curves.arc_parameter(c, mesh.point(i)), i);
      if (!is_corner[size_t(i)]) on_curve[size_t(i)] = 1;
    }
  std::sort(chain.begin(), chain.end());
  const bool closed = curves.closed(c);
  const size_t pairs = chain.size() < 2 ? 0 : (closed ? chain.size() : chain.size() - 1);
  for (size_t k = 0; k < pairs; ++k) {
    const auto [sa, a] = chain[k];
    const auto [sb, b] = chain[(k + 1) % chain.size()];
    ++out.chain_edges;
    if (!edges.count((long long)std::min(a, b) * n + std::max(a, b))) {
      ++out.missing_edges;
      out.missing.push_back({a, b, c, sa, sb});
      continue;
    }
    const double* pa = mesh.point(a);
    const double* pb = mesh.point(b);
    out.longest_chain_edge = std::max(out.longest_chain_edge, segment_length(d, pa, pb));
    chain_edge_hausdorff(curves, c, d, pa, pb, sa, sb, out);
  }
}

}  // namespace

namespace {

// The triangles between tetrahedra of different volumes: their area, and those off the domain's interfaces.
void measure_interfaces(const Domain& domain, const Mesh& mesh, double tol2, FeatureFidelity& out) {
  const int m = mesh.num_simplices();
  out.interface_area = domain.interface_area();
  std::vector<int> region(static_cast<size_t>(m));
  for (int t = 0; t < m; ++t) {
    double c[3] = {0, 0, 0};
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) c[k] += mesh.point(mesh.simplex(t)[a])[k] / 4;
    region[size_t(t)] = domain.region_of(c);
  }
  std::map<std::array<int, 3>, int> first;
  std::vector<signed char> on(size_t(mesh.num_vertices()), -1);
  auto on_interface = [&](int v) {
    if (on[size_t(v)] < 0) {
      double q[3];
      on[size_t(v)] = domain.nearest_interface(mesh.point(v), tol2, q) >= 0 ? 1 : 0;
    }
    return on[size_t(v)] == 1;
  };
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f;
      for (int a = 0, k = 0; a < 4; ++a)
        if (a != skip) f[size_t(k++)] = v[a];
      std::sort(f.begin(), f.end());
      const auto [it, fresh] = first.try_emplace(f, t);
      if (fresh || region[size_t(it->second)] == region[size_t(t)]) continue;
      const double *a = mesh.point(f[0]), *b = mesh.point(f[1]), *c = mesh.point(f[2]);
      const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      out.interface_mesh_area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (!on_interface(f[0]) || !on_interface(f[1]) || !on_interface(f[2]))
        out.off_interface.push_back({f, it->second, t});
    }
  }
}

}  // namespace

FeatureFidelity measure_features(const Domain& domain, const Mesh& mesh) {
  FeatureFidelity out;
  const int d = domain.dim(), n = mesh.num_vertices();
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  for (int c = 0; c < d; ++c) out.diagonal += (hi[c] - lo[c]) * (hi[c] - lo[c]);
  out.diagonal = std::sqrt(out.diagonal);
  const double tol = 1e-9 * out.diagonal, tol2 = tol * tol;
  const MeshEdges me = mesh_edges(mesh, out);
  if (mesh.ambient_dim != d) return out;
  const std::vector<double> corners = domain.corners();
  out.corners = int(corners.size() / size_t(d));
  const FeatureCurves curves(d, domain.feature_curves());
  std::vector<int> boundary = boundary_vertices(domain, mesh, me.used, curves, tol2);
  add_inner_corner_vertices(domain, mesh, me.used, corners, tol2, boundary);
  const std::vector<char> is_corner = corner_vertices(mesh, d, corners, boundary, tol2, out);
  out.curves = curves.size();
  std::vector<char> on_curve(size_t(n), 0);
  for (int c = 0; c < curves.size(); ++c)
    measure_chain(curves, c, mesh, me.edges, boundary, is_corner, tol2, on_curve, out);
  out.curve_vertices = int(std::accumulate(on_curve.begin(), on_curve.end(), 0));
  if (d == 3 && mesh.dim == 3 && domain.interface_area() > 0) measure_interfaces(domain, mesh, tol2, out);
  return out;
}

namespace {

// The boundary triangles of a tetrahedral mesh (facets of one tetrahedron, oriented outward) and the triangles
// between tetrahedra of different refs (interfaces, once each), as mesh.boundary_faces with the domain's face
// refs (face_ref at their centroids), in the order of their sorted vertices.
void assign_face_refs(const Domain& domain, Mesh& mesh) {
  const int m = mesh.num_simplices();
  std::map<std::array<int, 3>, std::pair<std::array<int, 3>, int>> facets;  // sorted -> (outward, tets seen)
  std::map<std::array<int, 3>, int> first_tet;
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    double pts[12];
    for (int a = 0; a < 4; ++a) std::copy_n(mesh.point(v[a]), 3, pts + 3 * a);
    const bool positive = signed_volume(3, pts) > 0;
    const std::array<std::array<int, 3>, 4> faces = {
        {{v[1], v[2], v[3]}, {v[0], v[3], v[2]}, {v[0], v[1], v[3]}, {v[0], v[2], v[1]}}};
    for (std::array<int, 3> f : faces) {
      if (!positive) std::swap(f[1], f[2]);
      std::array<int, 3> key = f;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = facets.try_emplace(key, f, 0);
      ++it->second.second;
      if (fresh)
        first_tet[key] = t;
      else if (!mesh.simplex_refs.empty() && mesh.simplex_refs[size_t(first_tet[key])] != mesh.simplex_refs[size_t(t)])
        it->second.second = -1;  // an interface: kept whatever else is seen
    }
  }
  mesh.boundary_faces.clear();
  mesh.boundary_face_refs.clear();
  for (const auto& [key, value] : facets) {
    if (value.second != 1 && value.second != -1) continue;
    double c[3] = {0, 0, 0};
    for (int v : value.first)
      for (int k = 0; k < 3; ++k) c[k] += mesh.point(v)[k] / 3;
    mesh.boundary_faces.insert(mesh.boundary_faces.end(), value.first.begin(), value.first.end());
    mesh.boundary_face_refs.push_back(value.second == -1 ? domain.interface_ref(c) : domain.face_ref(c));
  }
}

}  // namespace

void assign_region_refs(const Domain& domain, Mesh& mesh) {
  if (mesh.ambient_dim != domain.dim()) return;
  const int d = mesh.ambient_dim, s = mesh.dim + 1, m = mesh.num_simplices();
  if (domain.has_regions()) {
    mesh.simplex_refs.assign(size_t(m), 0);
    for (int t = 0; t < m; ++t) {
      double c[3] = {0, 0, 0};
      for (int a = 0; a < s; ++a)
        for (int k = 0; k < d; ++k) c[k] += mesh.point(mesh.simplex(t)[a])[k] / s;
      mesh.simplex_refs[size_t(t)] = domain.region_of(c);
    }
  }
  if (d == 3 && mesh.dim == 3 && domain.has_face_refs()) {
    mesh.ref_names = domain.ref_names();
    return assign_face_refs(domain, mesh);
  }
  if (d != 2 || mesh.dim != 2 || !domain.has_edge_refs()) return;
  // boundary edges: in one triangle; constraint edges: along a constraint
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < 3; ++a) ++uses[std::minmax(mesh.simplex(t)[a], mesh.simplex(t)[(a + 1) % 3])];
  mesh.boundary_faces.clear();
  mesh.boundary_face_refs.clear();
  for (const auto& [e, count] : uses) {
    const int ref = domain.edge_ref(mesh.point(e.first), mesh.point(e.second), count == 1);
    if (ref < 0) continue;
    mesh.boundary_faces.insert(mesh.boundary_faces.end(), {e.first, e.second});
    mesh.boundary_face_refs.push_back(ref);
  }
}

}  // namespace hot
