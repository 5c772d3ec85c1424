// The surface domain's grid of inside/outside regions and distances (surface_grid.hpp).
#include "surface_grid.hpp"

#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Bbox_3_Triangle_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace hot::detail {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
}  // namespace

SurfaceGrid::SurfaceGrid(const std::vector<double>& points, const std::vector<int>& triangles, int bounding,
                         const double* lo, const double* hi, double tolerance, long max_cells,
                         const std::function<bool(const double*)>& inside)
    : tolerance_(tolerance) {
  // cubic cells over the box grown by a few tolerances, about max_cells of them (at least one per axis)
  const double margin = 4 * tolerance;
  double ext[3], largest = 0;
  for (int c = 0; c < 3; ++c) {
    ext[c] = std::max(hi[c] - lo[c], 0.0) + 2 * margin;
    largest = std::max(largest, ext[c]);
    lo_[c] = lo[c] - margin;
  }
  if (!(largest > 0) || !std::isfinite(largest)) return;
  cell_ = std::max(std::cbrt(ext[0] * ext[1] * ext[2] / double(max_cells)), largest / 1024);
  for (int c = 0; c < 3; ++c) n_[c] = std::max(1L, long(std::ceil(ext[c] / cell_)));
  state_.assign(size_t(n_[0] * n_[1] * n_[2]), unknown);
  mark_surface(points, triangles, bounding, 2 * tolerance);
  classify_regions(inside);
  distances_to_surface();
}

long SurfaceGrid::cell_of(const double* x) const {
  if (state_.empty()) return -1;
  long idx[3];
  for (int c = 0; c < 3; ++c) {
    const double t = std::floor((x[c] - lo_[c]) / cell_);
    if (!(t >= 0 && t < double(n_[c]))) return -1;  // outside the grid, or NaN
    idx[c] = long(t);
  }
  return (idx[2] * n_[1] + idx[1]) * n_[0] + idx[0];
}

int SurfaceGrid::side(const double* x) const {
  const long k = cell_of(x);
  if (k < 0) return -1;
  const std::uint8_t s = state_[size_t(k)];
  return s == inside ? 1 : s == outside ? 0 : -1;
}

double SurfaceGrid::distance_lower_bound(const double* x) const {
  const long k = cell_of(x);
  if (k < 0) return 0;
  // a point k cells (Chebyshev) from every surface cell is at least (k - 1) cells from the surface; a little
  // less, for a point on a cell's face that rounding put in the next cell
  return std::max(0.0, (double(distance_[size_t(k)]) - 1.01) * cell_);
}

// Surface cells: those that a triangle, grown by `grow`, touches (CGAL's exact triangle-box test on the cell grown
// by `grow`). Per triangle, only the cells of its bounding box near its plane are tested: along the axis of the
// plane's largest normal component, the range of the plane over each column of cells. The bounding triangles
// are listed in every cell they touch.
void SurfaceGrid::mark_surface(const std::vector<double>& points, const std::vector<int>& triangles, int bounding,
                               double grow) {
  std::vector<std::pair<long, int>> touches;  // (cell, bounding triangle)
  for (size_t t = 0; t + 3 <= triangles.size(); t += 3) {
    const bool listed = long(t / 3) < long(bounding);
    std::array<std::array<double, 3>, 3> v;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) v[size_t(a)][size_t(c)] = points[size_t(triangles[t + size_t(a)]) * 3 + size_t(c)];
    if (listed)
      for (int a = 0; a < 3; ++a) points_.insert(points_.end(), v[size_t(a)].begin(), v[size_t(a)].end());
    const K::Triangle_3 tri(K::Point_3(v[0][0], v[0][1], v[0][2]), K::Point_3(v[1][0], v[1][1], v[1][2]),
                            K::Point_3(v[2][0], v[2][1], v[2][2]));
    long i0[3], i1[3];
    for (int c = 0; c < 3; ++c) {
      const double mn = std::min({v[0][size_t(c)], v[1][size_t(c)], v[2][size_t(c)]}) - grow;
      const double mx = std::max({v[0][size_t(c)], v[1][size_t(c)], v[2][size_t(c)]}) + grow;
      i0[c] = std::clamp(long(std::floor((mn - lo_[c]) / cell_)) - 1, 0L, n_[c] - 1);
      i1[c] = std::clamp(long(std::floor((mx - lo_[c]) / cell_)) + 1, 0L, n_[c] - 1);
    }
    // the plane's normal and its dominant axis k (columns along the other two axes u, w)
    double e1[3], e2[3], nrm[3];
    for (int c = 0; c < 3; ++c) e1[c] = v[1][size_t(c)] - v[0][size_t(c)], e2[c] = v[2][size_t(c)] - v[0][size_t(c)];
    nrm[0] = e1[1] * e2[2] - e1[2] * e2[1], nrm[1] = e1[2] * e2[0] - e1[0] * e2[2],
    nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
    int k = 0;
    for (int c = 1; c < 3; ++c)
      if (std::abs(nrm[c]) > std::abs(nrm[k])) k = c;
    const int u = (k + 1) % 3, w = (k + 2) % 3;
    const bool steep = !(std::abs(nrm[k]) > 1e-3 * (std::abs(nrm[u]) + std::abs(nrm[w])));  // no useful slab
    for (long iu = i0[u]; iu <= i1[u]; ++iu)
      for (long iw = i0[w]; iw <= i1[w]; ++iw) {
        long k0 = i0[k], k1 = i1[k];
        if (!steep) {  // the plane's k over the column's rectangle (grown), as a range of cells
          double kmin = std::numeric_limits<double>::infinity(), kmax = -kmin;
          for (int corner = 0; corner < 4; ++corner) {
            const double pu = lo_[u] + double(iu + (corner & 1)) * cell_,
                         pw = lo_[w] + double(iw + (corner >> 1)) * cell_;
            const double pk =
                v[0][size_t(k)] - (nrm[u] * (pu - v[0][size_t(u)]) + nrm[w] * (pw - v[0][size_t(w)])) / nrm[k];
            kmin = std::min(kmin, pk), kmax = std::max(kmax, pk);
          }
          const double slack = grow + 1e-9 * cell_;
          k0 = std::max(k0, long(std::floor((kmin - slack - lo_[k]) / cell_)) - 1);
          k1 = std::min(k1, long(std::floor((kmax + slack - lo_[k]) / cell_)) + 1);
        }
        for (long ik = k0; ik <= k1; ++ik) {
          long idx[3];
          idx[u] = iu, idx[w] = iw, idx[k] = ik;
          const size_t cell = size_t((idx[2] * n_[1] + idx[1]) * n_[0] + idx[0]);
          if (state_[cell] == surface && !listed) continue;
          const CGAL::Bbox_3 box(lo_[0] + double(idx[0]) * cell_ - grow, lo_[1] + double(idx[1]) * cell_ - grow,
                                 lo_[2] + double(idx[2]) * cell_ - grow, lo_[0] + double(idx[0] + 1) * cell_ + grow,
                                 lo_[1] + double(idx[1] + 1) * cell_ + grow,
                                 lo_[2] + double(idx[2] + 1) * cell_ + grow);
          if (!CGAL::do_intersect(tri, box)) continue;
          if (state_[cell] != surface) state_[cell] = surface, ++surface_cells_;
          if (listed) touches.emplace_back(long(cell), int(t / 3));
        }
      }
  }
  std::sort(touches.begin(), touches.end());
  list_start_.assign(state_.size() + 1, 0);
  for (const auto& [cell, tri] : touches) ++list_start_[size_t(cell) + 1];
  for (size_t c = 0; c < state_.size(); ++c) list_start_[c + 1] += list_start_[c];
  list_.resize(touches.size());
  for (size_t i = 0; i < touches.size(); ++i) list_[i] = touches[i].second;
}

int SurfaceGrid::side_near(const double* x) const {
  const long k = cell_of(x);
  if (k < 0) return -1;
  const std::uint8_t s = state_[size_t(k)];
  if (s == inside || s == outside) return s == inside ? 1 : 0;
  // within the tolerance (a box) of a bounding triangle: inside, as the exact query counts it; such a triangle
  // touches this cell grown by twice the tolerance, so it is listed here
  const K::Iso_cuboid_3 box(x[0] - tolerance_, x[1] - tolerance_, x[2] - tolerance_, x[0] + tolerance_,
                            x[1] + tolerance_, x[2] + tolerance_);
  for (long i = list_start_[size_t(k)]; i < list_start_[size_t(k) + 1]; ++i) {
    const double* v = points_.data() + size_t(list_[size_t(i)]) * 9;
    // the box misses the triangle's plane (with room for round-off): no exact test needed
    const double e1[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, e2[3] = {v[6] - v[0], v[7] - v[1], v[8] - v[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double r[3] = {x[0] - v[0], x[1] - v[1], x[2] - v[2]};
    const double n1 = std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2]);
    const double r1 = std::abs(r[0]) + std::abs(r[1]) + std::abs(r[2]);
    if (std::abs(n[0] * r[0] + n[1] * r[1] + n[2] * r[2]) > 2 * tolerance_ * n1 + 1e-9 * n1 * (r1 + tolerance_))
      continue;
    if (CGAL::do_intersect(
            K::Triangle_3(K::Point_3(v[0], v[1], v[2]), K::Point_3(v[3], v[4], v[5]), K::Point_3(v[6], v[7], v[8])),
            box))
      return 1;
  }
  return crossings_parity(x, k);
}

// Along the axis direction (of the six) that meets the fewest listed triangles, from x to the centre of the first
// cell that is not a surface cell: that cell's side, flipped by every bounding triangle the segment crosses (all
// listed in the cells it runs through); -1 when a crossing is degenerate (the segment through a triangle's edge or
// vertex, or in its plane) or no such cell is in the row. (Along +x alone, a point in a wall parallel to x ran
// through the wall's length: crossings were 11% of a bracket's run.)
int SurfaceGrid::crossings_parity(const double* x, long cell) const {
  const long at[3] = {cell % n_[0], (cell / n_[0]) % n_[1], cell / (n_[0] * n_[1])};
  const long stride[3] = {1, n_[0], n_[0] * n_[1]};
  const auto listed = [this](long c) { return list_start_[size_t(c) + 1] - list_start_[size_t(c)]; };
  int axis = -1;
  long sign = 0, far = -1, far_at = -1, fewest = std::numeric_limits<long>::max();
  for (int a = 0; a < 3; ++a)
    for (const long dir : {1L, -1L}) {
      long i = at[a] + dir, c = cell + dir * stride[a], count = listed(cell);
      while (i >= 0 && i < n_[a] && state_[size_t(c)] == surface && count < fewest)
        count += listed(c), i += dir, c += dir * stride[a];
      if (i < 0 || i >= n_[a] || state_[size_t(c)] == surface || count >= fewest) continue;
      axis = a, sign = dir, far = c, far_at = i, fewest = count;
    }
  if (axis < 0) return -1;
  double y[3] = {x[0], x[1], x[2]};
  y[axis] = lo_[axis] + (double(far_at) + 0.5) * cell_;
  const K::Point_3 p(x[0], x[1], x[2]), q(y[0], y[1], y[2]);
  if (cell_of(y) != far) return -1;
  thread_local std::vector<int> seen;  // (one allocation per thread, not per query)
  seen.clear();
  for (long c = cell; c != far; c += sign * stride[axis])
    seen.insert(seen.end(), list_.begin() + list_start_[size_t(c)], list_.begin() + list_start_[size_t(c) + 1]);
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  bool flip = false;
  for (const int t : seen) {
    const double* v = points_.data() + size_t(t) * 9;
    const K::Point_3 a(v[0], v[1], v[2]), b(v[3], v[4], v[5]), c(v[6], v[7], v[8]);
    const CGAL::Orientation op = CGAL::orientation(a, b, c, p), oq = CGAL::orientation(a, b, c, q);
    if (op == CGAL::COPLANAR || oq == CGAL::COPLANAR) return -1;  // an end point in the triangle's plane
    if (op == oq) continue;                                       // both on one side
    const CGAL::Orientation e0 = CGAL::orientation(p, q, a, b), e1 = CGAL::orientation(p, q, b, c),
                            e2 = CGAL::orientation(p, q, c, a);
    if (e0 == CGAL::COPLANAR || e1 == CGAL::COPLANAR || e2 == CGAL::COPLANAR) {
      // through an edge or a vertex, unless the line clearly misses the triangle
      if ((e0 == CGAL::POSITIVE || e1 == CGAL::POSITIVE || e2 == CGAL::POSITIVE) &&
          (e0 == CGAL::NEGATIVE || e1 == CGAL::NEGATIVE || e2 == CGAL::NEGATIVE))
        continue;
      return -1;
    }
    if (e0 == e1 && e1 == e2) flip = !flip;
  }
  const int far_side = state_[size_t(far)] == inside ? 1 : 0;
  return flip ? 1 - far_side : far_side;
}

// The connected regions of the other cells (face-adjacent cells that the surface does not touch: no surface
// between them), each inside or outside as a whole: one exact test at a cell centre.
void SurfaceGrid::classify_regions(const std::function<bool(const double*)>& inside_test) {
  std::vector<long> region;
  for (long start = 0; start < long(state_.size()); ++start) {
    if (state_[size_t(start)] != unknown) continue;
    const long ix = start % n_[0], iy = (start / n_[0]) % n_[1], iz = start / (n_[0] * n_[1]);
    const double centre[3] = {lo_[0] + (double(ix) + 0.5) * cell_, lo_[1] + (double(iy) + 0.5) * cell_,
                              lo_[2] + (double(iz) + 0.5) * cell_};
    const std::uint8_t label = inside_test(centre) ? inside : outside;
    region.assign(1, start);
    state_[size_t(start)] = label;
    while (!region.empty()) {
      const long cell = region.back();
      region.pop_back();
      const long x = cell % n_[0], y = (cell / n_[0]) % n_[1], z = cell / (n_[0] * n_[1]);
      const long nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z}, {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n_[0] || q[1] >= n_[1] || q[2] >= n_[2]) continue;
        const long next = (q[2] * n_[1] + q[1]) * n_[0] + q[0];
        if (state_[size_t(next)] != unknown) continue;
        state_[size_t(next)] = label;
        region.push_back(next);
      }
    }
  }
}

// Chebyshev cell distance to the nearest surface cell (breadth first from every surface cell, 26 neighbours).
void SurfaceGrid::distances_to_surface() {
  distance_.assign(state_.size(), 255);
  std::vector<long> front, next;
  for (long c = 0; c < long(state_.size()); ++c)
    if (state_[size_t(c)] == surface) distance_[size_t(c)] = 0, front.push_back(c);
  for (int step = 1; step < 255 && !front.empty(); ++step) {
    next.clear();
    for (const long cell : front) {
      const long x = cell % n_[0], y = (cell / n_[0]) % n_[1], z = cell / (n_[0] * n_[1]);
      for (long dz = -1; dz <= 1; ++dz)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dx = -1; dx <= 1; ++dx) {
            const long qx = x + dx, qy = y + dy, qz = z + dz;
            if (qx < 0 || qy < 0 || qz < 0 || qx >= n_[0] || qy >= n_[1] || qz >= n_[2]) continue;
            const long q = (qz * n_[1] + qy) * n_[0] + qx;
            if (distance_[size_t(q)] <= step) continue;
            distance_[size_t(q)] = std::uint8_t(step);
            next.push_back(q);
          }
    }
    front.swap(next);
  }
}

}  // namespace hot::detail
