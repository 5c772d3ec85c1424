// The surface domain's grid of inside/outside regions and distances (surface_grid.hpp).
#include "surface_grid.hpp"

#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Bbox_3_Triangle_3.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace hot::detail {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
}  // namespace

SurfaceGrid::SurfaceGrid(const std::vector<double>& points, const std::vector<int>& triangles, const double* lo,
                         const double* hi, double tolerance, long max_cells,
                         const std::function<bool(const double*)>& inside) {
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
  mark_surface(points, triangles, 2 * tolerance);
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
// plane's largest normal component, the range of the plane over each column of cells.
void SurfaceGrid::mark_surface(const std::vector<double>& points, const std::vector<int>& triangles, double grow) {
  for (size_t t = 0; t + 3 <= triangles.size(); t += 3) {
    std::array<std::array<double, 3>, 3> v;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) v[size_t(a)][size_t(c)] = points[size_t(triangles[t + size_t(a)]) * 3 + size_t(c)];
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
          if (state_[cell] == surface) continue;
          const CGAL::Bbox_3 box(lo_[0] + double(idx[0]) * cell_ - grow, lo_[1] + double(idx[1]) * cell_ - grow,
                                 lo_[2] + double(idx[2]) * cell_ - grow, lo_[0] + double(idx[0] + 1) * cell_ + grow,
                                 lo_[1] + double(idx[1] + 1) * cell_ + grow,
                                 lo_[2] + double(idx[2] + 1) * cell_ + grow);
          if (CGAL::do_intersect(tri, box)) state_[cell] = surface, ++surface_cells_;
        }
      }
  }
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
