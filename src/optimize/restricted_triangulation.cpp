// The connectivity stage: the regular triangulation restricted to the domain, rebuilt by CGAL only when the
// current connectivity is no longer certified regular.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "hot/core/dihedral.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/predicates.hpp"
#include "hot/optimize/optimize.hpp"
#include "hot/core/regularity.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot {

namespace {

constexpr double kCapDihedral = 10.0;  // degrees
constexpr double kCapDepth = 0.1;      // of the cap's longest edge
constexpr double kAcross = 4;          // a cap's depth beyond it: in the domain unless the cap spans a thin part

// The vertices of the full triangulation's hull facets (they depend on its connectivity only).
void mark_hull(int d, RestrictedTriangulation& out) {
  const int s = d + 1, m = int(out.full_simplices.size() / size_t(s));
  out.on_hull.assign(out.mesh.positions.size() / size_t(d), 0);
  for (int t = 0; t < m; ++t)
    for (int a = 0; a < s; ++a)
      if (out.full_neighbors[size_t(s * t + a)] < 0)
        for (int b = 0; b < s; ++b)
          if (b != a) out.on_hull[size_t(out.full_simplices[size_t(s * t + b)])] = 1;
}

// Whether each vertex is on the domain's boundary (coincide with its closest point there), asked once per vertex:
// -1 not asked yet.
struct OnBoundary {
  const Domain& domain;
  std::span<const double> positions;
  double bound2;  // coincidence_bound2 of the domain's box
  std::vector<signed char>& known;
  bool operator()(int v) {
    signed char& k = known[size_t(v)];
    if (k < 0) {
      const int d = domain.dim();
      const double* p = positions.data() + size_t(v) * size_t(d);
      const double far = domain.boundary_distance_lower_bound(p);
      double q[3], dist2 = 0;
      if (coincide(far * far, bound2)) {
        domain.project_to_boundary(p, q);
        for (int c = 0; c < d; ++c) dist2 += (p[c] - q[c]) * (p[c] - q[c]);
      }
      k = coincide(far * far, bound2) && coincide(dist2, bound2) ? 1 : 0;
    }
    return k == 1;
  }
};

constexpr double kFlat = 1e-8;  // |signed volume| below kFlat (longest edge)^d: a flat simplex

double longest_edge(int d, const double* pts) {
  double longest = 0;
  for (int a = 0; a <= d; ++a)
    for (int b = a + 1; b <= d; ++b) {
      double l2 = 0;
      for (int c = 0; c < d; ++c) l2 += (pts[a * d + c] - pts[b * d + c]) * (pts[a * d + c] - pts[b * d + c]);
      longest = std::max(longest, std::sqrt(l2));
    }
  return longest;
}

// The measures of a simplex (its d + 1 points) the restriction decides on, computed once per simplex.
struct SimplexShape {
  double longest = 0, volume = 0;  // longest edge, |signed volume|
  double longest_d = 0;            // longest^d (by products: std::pow was 2.5% of a CAD part's run)
  bool flat = false;               // volume below kFlat longest^d
};
SimplexShape shape_of(int d, const double* pts) {
  SimplexShape s;
  s.longest = longest_edge(d, pts);
  s.volume = std::abs(signed_volume(d, pts));
  s.longest_d = s.longest;
  for (int k = 1; k < d; ++k) s.longest_d *= s.longest;
  s.flat = s.volume < kFlat * s.longest_d;
  return s;
}

// Whether a simplex (its d + 1 points, pts; vertices v) is spanned by boundary points only and flat, or a cap
// against the boundary: then it is not part of the domain's mesh.
bool flat_against_boundary(const Domain& domain, const double* pts, const SimplexShape& shape, const int* v,
                           OnBoundary& on_boundary) {
  const int d = domain.dim(), s = d + 1;
  // Flat simplices spanned by boundary points only (points projected onto a planar part of the boundary are
  // exactly coplanar) are not part of the domain's mesh.
  const double longest = shape.longest;
  // Tetrahedra spanned by boundary points only that are nearly flat ("caps" of a curved boundary whose four
  // vertices went co-circular: the HOT energy does not see them, measured down to 0.0 degrees at 80K
  // vertices on the ball; and caps across the convex bends of a surface below the feature angle, where
  // points on both sides of the bend make flat tetrahedra with circumradii of 20 edge lengths) are not part
  // of the domain's mesh either: a dihedral angle below kCapDihedral. Measured on CGAL's anchor.off and
  // fandisk.off, 2,000 vertices, seeds 1-4 (docs/design.md "Sharp features"): with 1 degree 1,268-3,247 and
  // 975-1,065 outcentred tetrahedra, 10 degrees 154-404 and 214-798, volumes 0.1% smaller; the ball, the
  // box and cube.off have no cap between 1 and 10 degrees (bitwise the same meshes).
  const bool flat = shape.flat;
  bool cap = false;
  if (!flat && d == 3 && shape.volume < 1e-2 * shape.longest_d) {
    const std::array<double, 6> angles = tet_dihedral_angles(pts);
    cap = *std::min_element(angles.begin(), angles.end()) < kCapDihedral * std::numbers::pi / 180;
  }
  if (!flat && !cap) return false;
  bool all_on_boundary = true;
  for (int a = 0; a < s && all_on_boundary; ++a) all_on_boundary = on_boundary(v[a]);
  // A cap lies against the boundary: its centroid within kCapDepth of its longest edge of the boundary
  // (between its facets and the surface they cut off). A flat tetrahedron across a thin part of the domain
  // (two vertices on either side) has its centroid inside, half the thickness away: it is kept (dropping
  // it would open a crack through the part).
  if (all_on_boundary && cap) {
    double centroid[3] = {0, 0, 0}, q[3], dist2 = 0;
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < d; ++c) centroid[c] += pts[a * d + c] / s;
    if (domain.boundary_distance_lower_bound(centroid) > kCapDepth * longest) return false;
    domain.project_to_boundary(centroid, q);
    for (int c = 0; c < d; ++c) dist2 += (centroid[c] - q[c]) * (centroid[c] - q[c]);
    all_on_boundary = dist2 <= kCapDepth * kCapDepth * longest * longest;
    // Nor is a flat tetrahedron across a part thinner than its edges (a blade, a plate, a knife edge between
    // faces a few degrees apart: its vertices on both faces put its centroid at least a quarter of the
    // thickness from either, and a point kAcross times that further from the nearest face is past the other).
    // A cap has the domain behind it. (A 4.6-degree blade lost every tetrahedron at its tip, its vertices
    // left in none.)
    if (all_on_boundary && dist2 > 0) {
      double behind[3];
      for (int c = 0; c < d; ++c) behind[c] = centroid[c] + kAcross * (centroid[c] - q[c]);
      all_on_boundary = domain.contains(behind);
    }
  }
  return all_on_boundary;
}

// The simplices t of rt's full triangulation with number[t] >= 0 (numbered by it, in the order of t; count of
// them), and their neighbours among them (-1 elsewhere).
void gather_simplices(const RestrictedTriangulation& rt, const std::vector<int>& number, int count,
                      std::vector<int>& simplices, std::vector<int>& neighbors) {
  const int s = rt.mesh.dim + 1, m = int(number.size());
  simplices.clear();
  neighbors.clear();
  simplices.reserve(size_t(count) * size_t(s));
  neighbors.reserve(size_t(count) * size_t(s));
  for (int t = 0; t < m; ++t) {
    if (number[size_t(t)] < 0) continue;
    for (int a = 0; a < s; ++a) {
      simplices.push_back(rt.full_simplices[size_t(s * t + a)]);
      const int nb = rt.full_neighbors[size_t(s * t + a)];
      neighbors.push_back(nb < 0 ? -1 : number[size_t(nb)]);
    }
  }
}

// The simplices of out.full_simplices with out.kept[t] >= 0 (numbered by it) into out.mesh, their neighbours
// (-1 across the restricted boundary) and the vertices in none of them (hidden).
void take_kept_simplices(RestrictedTriangulation& out, int kept) {
  const int n = out.mesh.num_vertices();
  gather_simplices(out, out.kept, kept, out.mesh.simplices, out.neighbors);
  std::vector<char> used(size_t(n), 0);
  for (int v : out.mesh.simplices) used[size_t(v)] = 1;
  out.hidden.clear();
  for (int i = 0; i < n; ++i)
    if (!used[size_t(i)]) out.hidden.push_back(i);
}

// What the restriction makes of one simplex of the full triangulation (vertices v, positions pos): in the domain
// (its centroid; every simplex of a convex domain) and not flat (`inside`), and part of the domain's mesh
// (`kept`): inside the domain, not flat or a cap against the boundary (flat_against_boundary), and not degenerate
// by predicates.hpp's test (`degenerate`: dropped and counted). A function of the vertices' positions alone
// (RestrictedTriangulation::verdicts keeps it, as encode() makes it).
struct SimplexVerdict {
  bool inside = false, kept = false, degenerate = false;
  signed char encode() const { return static_cast<signed char>(inside | kept << 1 | degenerate << 2); }
  static SimplexVerdict decode(signed char c) { return {(c & 1) != 0, (c & 2) != 0, (c & 4) != 0}; }
};
SimplexVerdict judge_simplex(const Domain& domain, std::span<const double> pos, const int* v, bool convex,
                             OnBoundary& on_boundary) {
  const int d = domain.dim(), s = d + 1;
  SimplexVerdict out;
  if (!convex) {
    double b[3] = {0, 0, 0};
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < d; ++c) b[c] += pos[size_t(v[a]) * size_t(d) + size_t(c)] / s;
    if (!domain.contains(b)) return out;
  }
  double pts[12];
  for (int a = 0; a < s; ++a) std::copy_n(pos.data() + size_t(v[a]) * size_t(d), d, pts + a * d);
  const SimplexShape shape = shape_of(d, pts);
  out.inside = !shape.flat;
  if (flat_against_boundary(domain, pts, shape, v, on_boundary)) return out;
  // Any other simplex that is degenerate by the one test of predicates.hpp (|det| <= 1e-14 l^d: no
  // circumcentre, no energy, no dual volume) is dropped too, and counted: near-coplanar points that the
  // exact CGAL triangulation joined (round-off of projected or nearly touching boundary points). Its
  // zero volume leaves the domain's measure unchanged; keeping it would make every energy evaluation
  // fail ("simplex N is degenerate") and stop the run.
  // (A simplex far above the threshold, 1e-6 of its longest edge^d against 1e-14, is not degenerate by it:
  // the test is skipped there, its pivoted circumcentre solve a sixth of the restriction's time.)
  const bool well_above = std::isfinite(shape.volume) && shape.volume > 1e-6 * shape.longest_d;
  out.degenerate = !well_above && is_degenerate_simplex(d, d, pts);
  out.kept = !out.degenerate;
  return out;
}

// Takes the restriction of rt.full_simplices / rt.full_neighbors (positions and weights already in rt.mesh).
void restrict_to_domain(const Domain& domain, RestrictedTriangulation& out) {
  const int d = domain.dim(), s = d + 1;
  out.mesh.dim = out.mesh.ambient_dim = d;  // before num_vertices(), which divides by ambient_dim
  const int n = out.mesh.num_vertices(), m = int(out.full_simplices.size() / size_t(s));
  const std::vector<double>& pos = out.mesh.positions;
  out.kept.assign(size_t(m), -1);
  out.inside.assign(size_t(m), 0);
  const bool convex = domain.is_convex();
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  if (out.on_boundary.size() != size_t(n)) out.on_boundary.assign(size_t(n), -1);
  if (out.verdicts.size() != size_t(m)) out.verdicts.assign(size_t(m), -1);
  OnBoundary on_boundary{domain, pos, coincidence_bound2(lo, hi, d), out.on_boundary};
  int kept = 0;
  out.degenerate = 0;
  for (int t = 0; t < m; ++t) {
    const int* v = out.full_simplices.data() + size_t(s * t);
    signed char& known = out.verdicts[size_t(t)];
    const SimplexVerdict verdict =
        known >= 0 ? SimplexVerdict::decode(known) : judge_simplex(domain, pos, v, convex, on_boundary);
    known = verdict.encode();
    out.inside[size_t(t)] = verdict.inside;
    out.degenerate += verdict.degenerate;
    if (verdict.kept) out.kept[size_t(t)] = kept++;
  }
  take_kept_simplices(out, kept);
}

// Whether the inside simplices of `moved` (rt's full connectivity at new positions / weights) may stand for
// the regular triangulation there: no simplex entered the inside (the outside simplices are stale), and they
// are locally regular among themselves.
bool locally_regular_inside(const RestrictedTriangulation& rt, const RestrictedTriangulation& moved) {
  std::vector<int> number(moved.inside.size(), -1);
  int count = 0;
  for (size_t t = 0; t < rt.inside.size(); ++t) {
    if (moved.inside[t] && !rt.inside[t]) return false;
    if (moved.inside[t]) number[t] = count++;
  }
  std::vector<int> simplices, neighbors;
  gather_simplices(moved, number, count, simplices, neighbors);
  return check_locally_regular(moved.mesh.dim, moved.mesh.positions, moved.mesh.weights, simplices, neighbors).regular;
}

}  // namespace

namespace {

// The verdicts of `from` (a restriction at the same positions), given to the same simplices of `to` (the same
// vertices): most simplices of a rebuild were there before it, and their tests were a third of a non-convex
// restriction's time (the centroids in the domain; the caps' projections on curved parts).
void transfer_verdicts(int d, const RestrictedTriangulation& from, RestrictedTriangulation& to) {
  const int s = d + 1, n = int(from.mesh.positions.size() / size_t(d));
  const size_t m_from = from.verdicts.size(), m_to = to.full_simplices.size() / size_t(s);
  to.verdicts.assign(m_to, -1);
  if (m_from * size_t(s) != from.full_simplices.size()) return;
  const auto sorted = [s](const int* v) {
    std::array<int, 4> k;  // (a triangle's padded by a vertex past every other)
    k.fill(std::numeric_limits<int>::max());
    std::copy_n(v, s, k.begin());
    std::sort(k.begin(), k.end());
    return k;
  };
  // the answered simplices of `from` (their sorted vertices, each sorted once) by their smallest vertex (CSR)
  std::vector<std::array<int, 4>> keys;
  std::vector<signed char> answers;
  for (size_t t = 0; t < m_from; ++t)
    if (from.verdicts[t] >= 0) {
      keys.push_back(sorted(from.full_simplices.data() + t * size_t(s)));
      answers.push_back(from.verdicts[t]);
    }
  std::vector<int> start(size_t(n) + 1, 0), order(keys.size());
  for (const std::array<int, 4>& k : keys) ++start[size_t(k[0]) + 1];
  for (int i = 0; i < n; ++i) start[size_t(i) + 1] += start[size_t(i)];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t j = 0; j < keys.size(); ++j) order[size_t(fill[size_t(keys[j][0])]++)] = int(j);
  for (size_t t = 0; t < m_to; ++t) {
    const std::array<int, 4> key = sorted(to.full_simplices.data() + t * size_t(s));
    if (key[0] < 0 || key[0] >= n) continue;
    for (int j = start[size_t(key[0])]; j < start[size_t(key[0]) + 1]; ++j)
      if (keys[size_t(order[size_t(j)])] == key) {
        to.verdicts[t] = answers[size_t(order[size_t(j)])];
        break;
      }
  }
}

// Flips tried before CGAL rebuilds: as many as a tenth of the simplices (a rebuild then costs less).
int max_flips_for(size_t simplex_entries) { return int(simplex_entries / 40) + 64; }

// The full regular triangulation and its restriction; on_boundary: the vertices' boundary statuses when known;
// answers: a restriction at the same positions whose verdicts hold (or null), whose full triangulation (of the
// same vertices before they moved) the flips start from -- CGAL computes it when they stop short.
RestrictedTriangulation rebuild(const Domain& domain, std::span<const double> positions,
                                std::span<const double> weights, std::vector<signed char> on_boundary,
                                const RestrictedTriangulation* answers = nullptr, bool* flipped = nullptr) {
  std::optional<RegularTriangulation> by_flips;
  if (answers && !answers->full_simplices.empty())
    by_flips = regular_triangulation_by_flips(domain.dim(), positions, weights, answers->full_simplices,
                                              answers->full_neighbors, max_flips_for(answers->full_simplices.size()));
  if (flipped) *flipped = by_flips.has_value();
  RegularTriangulation rt =
      by_flips ? std::move(*by_flips) : regular_triangulation(domain.dim(), positions, weights, /*spatial_sort=*/false);
  RestrictedTriangulation out;
  out.on_boundary = std::move(on_boundary);
  out.mesh.positions = std::move(rt.mesh.positions);
  out.mesh.weights = std::move(rt.mesh.weights);
  out.full_simplices = std::move(rt.mesh.simplices);
  out.full_neighbors = std::move(rt.neighbors);
  mark_hull(domain.dim(), out);
  if (answers) transfer_verdicts(domain.dim(), *answers, out);
  restrict_to_domain(domain, out);
  return out;
}

// The answers of rt's restriction that hold at the new positions: those of the vertices that did not move, and
// of the full simplices none of whose vertices moved.
void keep_answers_at_unmoved(int d, RestrictedTriangulation& rt, std::span<const double> positions) {
  const int s = d + 1, n = int(positions.size() / size_t(d));
  std::vector<char> moved(size_t(n), 1);
  if (rt.mesh.positions.size() == positions.size())
    for (int i = 0; i < n; ++i)
      moved[size_t(i)] = !std::equal(positions.begin() + long(i) * d, positions.begin() + long(i + 1) * d,
                                     rt.mesh.positions.begin() + long(i) * d);
  rt.on_boundary.resize(size_t(n), -1);
  for (int i = 0; i < n; ++i)
    if (moved[size_t(i)]) rt.on_boundary[size_t(i)] = -1;
  const size_t m = rt.full_simplices.size() / size_t(s);
  rt.verdicts.resize(m, -1);
  for (size_t t = 0; t < m; ++t)
    for (int a = 0; a < s; ++a)
      if (moved[size_t(rt.full_simplices[t * size_t(s) + size_t(a)])]) {
        rt.verdicts[t] = -1;
        break;
      }
}

}  // namespace

SimplexJudge::SimplexJudge(const Domain& domain, std::span<const double> positions)
    : domain_(domain), positions_(positions), on_boundary_(positions.size() / size_t(domain.dim()), -1) {
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  bound2_ = coincidence_bound2(lo, hi, domain.dim());
}

bool SimplexJudge::kept(const int* vertices) {
  OnBoundary on_boundary{domain_, positions_, bound2_, on_boundary_};
  return judge_simplex(domain_, positions_, vertices, domain_.is_convex(), on_boundary).kept;
}

RestrictedTriangulation restricted_regular_triangulation(const Domain& domain, std::span<const double> positions,
                                                         std::span<const double> weights) {
  return rebuild(domain, positions, weights, {});
}

ConnectivityUpdate update_restricted_triangulation(const Domain& domain, RestrictedTriangulation& rt,
                                                   std::span<const double> positions, std::span<const double> weights,
                                                   bool keep_locally) {
  ConnectivityUpdate out;
  if (std::ranges::equal(positions, rt.mesh.positions) && std::ranges::equal(weights, rt.mesh.weights)) return out;
  keep_answers_at_unmoved(domain.dim(), rt, positions);
  const bool exact =
      rt.exact &&
      check_regular_triangulation(domain.dim(), positions, weights, rt.full_simplices, rt.full_neighbors).regular;
  if (exact) {  // the same full connectivity: the restriction changed exactly when the set of kept simplices did
    const std::vector<int> kept = rt.kept;
    rt.mesh.positions.assign(positions.begin(), positions.end());
    rt.mesh.weights.assign(weights.begin(), weights.end());
    restrict_to_domain(domain, rt);
    out.changed = rt.kept != kept;
    return out;
  }
  std::vector<signed char> on_boundary = rt.on_boundary;
  RestrictedTriangulation moved;  // (non-convex) rt's connectivity restricted at the new positions
  if (!domain.is_convex()) {      // the simplices inside the domain alone, while they are locally regular
    moved = rt;
    moved.mesh.positions.assign(positions.begin(), positions.end());
    moved.mesh.weights.assign(weights.begin(), weights.end());
    restrict_to_domain(domain, moved);
    if (keep_locally && locally_regular_inside(rt, moved)) {
      out.changed = moved.kept != rt.kept;
      rt = std::move(moved);
      rt.exact = false;
      return out;
    }
    on_boundary = moved.on_boundary;
  }
  const RestrictedTriangulation old = std::move(rt);
  rt = rebuild(domain, positions, weights, std::move(on_boundary), domain.is_convex() ? &old : &moved, &out.flipped);
  out.rebuilt = true;
  out.changed = rt.mesh.simplices != old.mesh.simplices || rt.neighbors != old.neighbors;
  return out;
}

}  // namespace hot
