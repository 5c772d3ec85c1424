// Sliver exudation by weights (include/hot/cgal/triangulation.hpp, exude_slivers): CGAL's dynamic
// Regular_triangulation_3 (remove / insert of one weighted vertex) behind the plain-array interface.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hot/cgal/triangulation.hpp"
#include "hot/core/dihedral.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/predicates.hpp"

namespace hot {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K, CGAL::Regular_triangulation_vertex_base_3<K>>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>, CGAL::Discard_hidden_points>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using RT = CGAL::Regular_triangulation_3<K, Tds>;
using Vertex = RT::Vertex_handle;
using Cell = RT::Cell_handle;
using Weighted_point = K::Weighted_point_3;
using Point = K::Point_3;
using Key = std::array<int, 4>;

struct KeyHash {
  size_t operator()(const Key& k) const {
    size_t h = 0;
    for (int v : k) h = h * 0x9E3779B97F4A7C15ULL + size_t(unsigned(v));
    return h;
  }
};

// The cells around a set of vertices as the restriction will see them: each counted cell (in the domain, not a
// cap) with its smallest dihedral angle (degrees) and whether it is outcentred, and the facets between cells of
// different labels (3 vertices, 2 labels).
struct CellQuality {
  double min_dihedral = 0;
  bool outcentred = false;
  bool long_edge = false;  // an edge too long (ExudeConstraints::too_long)
};
// (sorted vectors: the sets and maps these were cost 40% of the exudation)
struct LocalQuality {
  std::vector<std::pair<Key, CellQuality>> cells;  // by key
  std::vector<std::array<int, 5>> interfaces;      // sorted
  std::vector<std::pair<int, int>> feature_edges;  // sorted: edges of counted cells between feature vertices
  std::vector<int> referenced;                     // sorted: vertices of counted cells
  bool has(const Key& key) const {
    const auto it = std::lower_bound(cells.begin(), cells.end(), key,
                                     [](const std::pair<Key, CellQuality>& c, const Key& k) { return c.first < k; });
    return it != cells.end() && it->first == key;
  }
};

// Sorts a vector and drops its repeats.
template <class T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

class Exuder {
 public:
  Exuder(std::vector<double>& x, std::vector<double>& w, std::span<const char> on_boundary,
         std::span<const char> on_feature, const std::function<int(const int*)>& label,
         const std::function<bool(const double*, const double*)>& too_long)
      : x_(x),
        w_(w),
        on_boundary_(on_boundary),
        on_feature_(on_feature),
        label_(label),
        too_long_(too_long),
        handle_(w.size()) {
    rebuild();
  }

  Weighted_point weighted(int i, double weight) const {
    const double* p = x_.data() + 3 * size_t(i);
    return Weighted_point(Point(p[0], p[1], p[2]), weight);
  }
  bool ready() const { return rt_.dimension() == 3; }

  // The label of a cell (0: not part of the domain's mesh, infinite cells included; positions never change:
  // cached by its vertices).
  int label(Cell c) {
    if (rt_.is_infinite(c)) return 0;
    const Key key = key_of(c);
    const auto it = labels_.find(key);
    if (it != labels_.end()) return it->second;
    const int l = label_(key.data());
    labels_.emplace(key, l);
    return l;
  }

  // The cells incident to the vertices `around`, measured (finite cells of a label other than 0).
  // around: sorted.
  LocalQuality measure(const std::vector<int>& around) {
    LocalQuality q;
    const auto near = [&around](int v) { return std::binary_search(around.begin(), around.end(), v); };
    std::vector<Cell> cells;
    for (int i : around) {
      if (handle_[size_t(i)] == Vertex()) continue;
      rt_.incident_cells(handle_[size_t(i)], std::back_inserter(cells));
    }
    sort_unique(cells);
    std::vector<std::array<int, 5>> facets;
    for (Cell c : cells) {
      const int l = label(c);
      for (int a = 0; a < 4; ++a) {
        const int m = label(c->neighbor(a));
        if (m == l) continue;
        std::array<int, 5> f{};
        int k = 0;
        bool inside = true;
        for (int b = 0; b < 4; ++b)
          if (b != a) {
            if (rt_.is_infinite(c->vertex(b)))
              inside = false;
            else
              f[size_t(k++)] = c->vertex(b)->info();
          }
        if (!inside) continue;
        bool all_around = true;
        for (int j = 0; j < 3; ++j) all_around = all_around && near(f[size_t(j)]);
        if (!all_around) continue;
        std::sort(f.begin(), f.begin() + 3);
        f[3] = std::min(l, m), f[4] = std::max(l, m);
        facets.push_back(f);
      }
      if (l == 0) continue;
      double pts[12], weights[4];
      for (int a = 0; a < 4; ++a) {
        const int v = c->vertex(a)->info();
        std::copy_n(x_.data() + 3 * size_t(v), 3, pts + 3 * a);
        weights[a] = w_[size_t(v)];
      }
      const Key key = key_of(c);
      q.cells.emplace_back(key, quality(key, pts, weights));
      q.referenced.insert(q.referenced.end(), key.begin(), key.end());
      if (!on_feature_.empty())
        for (int a = 0; a < 4; ++a)
          for (int b = a + 1; b < 4; ++b)
            if (on_feature_[size_t(key[size_t(a)])] && on_feature_[size_t(key[size_t(b)])] && near(key[size_t(a)]) &&
                near(key[size_t(b)]))
              q.feature_edges.emplace_back(key[size_t(a)], key[size_t(b)]);
    }
    std::sort(
        q.cells.begin(), q.cells.end(),
        [](const std::pair<Key, CellQuality>& a, const std::pair<Key, CellQuality>& b) { return a.first < b.first; });
    sort_unique(facets);
    q.interfaces = std::move(facets);
    sort_unique(q.feature_edges);
    sort_unique(q.referenced);
    return q;
  }

  // The vertex and its neighbours, added to `out` (sorted).
  void ring(int i, std::vector<int>& out) {
    out.push_back(i);
    std::vector<Vertex> adjacent;
    rt_.finite_adjacent_vertices(handle_[size_t(i)], std::back_inserter(adjacent));
    for (Vertex v : adjacent) out.push_back(v->info());
    sort_unique(out);
  }

  // Vertex i at weight `weight`; false (and the triangulation as it was) when that would hide a vertex. A heavier
  // weight: the weighted point's conflict zone is checked first (a vertex all of whose cells are in it would be
  // hidden), then it is inserted (it hides the vertex at its old weight); a lighter one: the vertex is removed and
  // inserted again (only it can be hidden: its neighbours' cells grow).
  bool set_weight(int i, double weight) {
    const size_t before = rt_.number_of_vertices();
    const Vertex old = handle_[size_t(i)];
    const Weighted_point p = weighted(i, weight);
    Vertex v;
    if (weight > w_[size_t(i)]) {
      if (would_hide_a_neighbour(old, p)) return false;
      v = rt_.insert(p, old->cell());
    } else {
      rt_.remove(old);
      v = rt_.insert(p);
      if (v == Vertex()) {  // hidden itself: back as it was
        const Vertex back = rt_.insert(weighted(i, w_[size_t(i)]));
        back->info() = i;
        handle_[size_t(i)] = back;
        if (rt_.number_of_vertices() != before) rebuild();
        return false;
      }
    }
    if (v == Vertex() || rt_.number_of_vertices() != before) {  // (not expected: a safeguard)
      rebuild();
      return false;
    }
    v->info() = i;
    handle_[size_t(i)] = v;
    w_[size_t(i)] = weight;
    return true;
  }

  // Vertex i moved to p (its weight kept); false (and the triangulation as it was) when it would be hidden there or
  // hide another. The labels of the cells around it are forgotten before and after (they depend on its position).
  bool move_to(int i, const double* p) {
    const size_t before = rt_.number_of_vertices();
    forget_labels_around(i);
    const double old[3] = {x_[3 * size_t(i)], x_[3 * size_t(i) + 1], x_[3 * size_t(i) + 2]};
    rt_.remove(handle_[size_t(i)]);
    std::copy_n(p, 3, x_.begin() + 3 * long(i));
    const Weighted_point q = weighted(i, w_[size_t(i)]);
    Vertex v;
    if (!would_hide_a_neighbour_at(q)) v = rt_.insert(q);
    if (v == Vertex() || rt_.number_of_vertices() != before) {
      std::copy_n(old, 3, x_.begin() + 3 * long(i));
      if (v == Vertex() && rt_.number_of_vertices() == before - 1) {
        v = rt_.insert(weighted(i, w_[size_t(i)]));
        v->info() = i;
        handle_[size_t(i)] = v;
      } else {
        rebuild();
      }
      return false;
    }
    v->info() = i;
    handle_[size_t(i)] = v;
    forget_labels_around(i);
    return true;
  }

  void forget_labels_around(int i) {
    std::vector<Cell> incident;
    rt_.incident_cells(handle_[size_t(i)], std::back_inserter(incident));
    for (Cell c : incident) {
      if (!rt_.is_infinite(c)) labels_.erase(key_of(c));
    }
  }

  // Whether inserting p would hide a vertex (all of whose cells are in p's conflict zone).
  bool would_hide_a_neighbour_at(const Weighted_point& p) {
    const Cell c = rt_.locate(p);
    std::vector<Cell> conflicts;
    rt_.find_conflicts(p, c, CGAL::Emptyset_iterator(), std::back_inserter(conflicts));
    return hides(conflicts, Vertex());
  }

  bool hides(const std::vector<Cell>& conflicts, Vertex except) {
    const std::set<Cell> zone(conflicts.begin(), conflicts.end());
    std::set<Vertex> seen;
    for (Cell c : conflicts)
      for (int a = 0; a < 4; ++a) {
        const Vertex u = c->vertex(a);
        if (u == except || rt_.is_infinite(u) || !seen.insert(u).second) continue;
        std::vector<Cell> incident;
        rt_.incident_cells(u, std::back_inserter(incident));
        if (std::all_of(incident.begin(), incident.end(), [&](Cell d) { return zone.count(d) > 0; })) return true;
      }
    return false;
  }

  const double* position(int i) const { return x_.data() + 3 * size_t(i); }
  std::span<const double> positions() const { return x_; }
  std::span<const char> on_boundary() const { return on_boundary_; }

  bool would_hide_a_neighbour(Vertex v, const Weighted_point& p) {
    std::vector<Cell> conflicts;
    rt_.find_conflicts(p, v->cell(), CGAL::Emptyset_iterator(), std::back_inserter(conflicts));
    return hides(conflicts, v);
  }

  void rebuild() {
    rt_.clear();
    std::vector<std::pair<Weighted_point, int>> points;
    for (size_t j = 0; j < w_.size(); ++j) points.push_back({weighted(int(j), w_[j]), int(j)});
    rt_.insert(points.begin(), points.end());
    std::fill(handle_.begin(), handle_.end(), Vertex());
    for (auto v : rt_.finite_vertex_handles()) handle_[size_t(v->info())] = v;
  }

  // The finite cells of a label other than 0 with a dihedral angle below `degrees`, as their vertex keys, the
  // thinnest first.
  std::vector<std::pair<double, Key>> slivers(double degrees) {
    std::vector<std::pair<double, Key>> out;
    for (Cell c : rt_.finite_cell_handles()) {
      double pts[12];
      for (int a = 0; a < 4; ++a) std::copy_n(x_.data() + 3 * size_t(c->vertex(a)->info()), 3, pts + 3 * a);
      const double smallest = smallest_angle(pts);
      if (smallest >= degrees || label(c) == 0) continue;
      out.push_back({smallest, key_of(c)});
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // Whether the cell of these four vertices is still in the triangulation.
  bool has_cell(const Key& key) {
    Cell c;
    int i0, i1, i2, i3;
    for (int v : key)
      if (handle_[size_t(v)] == Vertex()) return false;
    return rt_.is_cell(handle_[size_t(key[0])], handle_[size_t(key[1])], handle_[size_t(key[2])],
                       handle_[size_t(key[3])], c, i0, i1, i2, i3);
  }

 private:
  // The quality of the cell `key` at its points and weights (cached: most cells are measured before and after
  // every change tried, and unchanged).
  CellQuality quality(const Key& key, const double* pts, const double* weights) {
    CachedQuality& cached = qualities_[key];
    if (!(cached.known && std::equal(pts, pts + 12, cached.pts) && std::equal(weights, weights + 4, cached.weights))) {
      std::copy_n(pts, 12, cached.pts);
      std::copy_n(weights, 4, cached.weights);
      bool long_edge = false;
      for (int a = 0; a < 4 && too_long_ && !long_edge; ++a)
        for (int b = a + 1; b < 4 && !long_edge; ++b) long_edge = too_long_(pts + 3 * a, pts + 3 * b);
      cached.quality = CellQuality{smallest_angle(pts), outcentred(pts, weights), long_edge};
      cached.known = true;
    }
    return cached.quality;
  }

  // A cell's vertices in increasing order (the key of the caches and of the qualities).
  static Key key_of(Cell c) {
    Key key;
    for (int a = 0; a < 4; ++a) key[size_t(a)] = c->vertex(a)->info();
    std::sort(key.begin(), key.end());
    return key;
  }
  // The smallest dihedral angle of a tetrahedron (4 points), in degrees.
  static double smallest_angle(const double* pts) {
    const std::array<double, 6> angles = tet_dihedral_angles(pts);
    return *std::min_element(angles.begin(), angles.end()) * 180 / std::numbers::pi;
  }
  // Whether the weighted circumcentre of a tetrahedron is outside it: the statistics' own test (Eq. 7's
  // barycentric coordinates and is_outcentered), so that "no more outcentred" is what hot stats counts.
  static bool outcentred(const double* pts, const double* weights) {
    double bary[4];
    return !weighted_circumcenter_barycentric(3, 3, pts, weights, bary) || is_outcentered(bary, 4);
  }

  std::vector<double>& x_;
  std::vector<double>& w_;
  std::span<const char> on_boundary_, on_feature_;
  const std::function<int(const int*)>& label_;
  const std::function<bool(const double*, const double*)>& too_long_;
  RT rt_;
  std::vector<Vertex> handle_;
  std::unordered_map<Key, int, KeyHash> labels_;
  struct CachedQuality {
    double pts[12], weights[4];
    CellQuality quality;
    bool known = false;
  };
  std::unordered_map<Key, CachedQuality, KeyHash> qualities_;
};

// The smallest dihedral angle and the outcentred count of the counted cells of `in` that changed with the weight
// of vertex v: those `other` does not have, and v's (their weighted circumcentres moved).
// (and how many of them have an edge too long)
struct ChangedCells {
  double smallest = std::numeric_limits<double>::infinity();
  int outcentred = 0, long_edges = 0;
};
ChangedCells only_in(const LocalQuality& in, const LocalQuality& other, int v) {
  ChangedCells out;
  for (const auto& [key, q] : in.cells)
    if (std::find(key.begin(), key.end(), v) != key.end() || !other.has(key)) {
      out.smallest = std::min(out.smallest, q.min_dihedral);
      out.outcentred += q.outcentred;
      out.long_edges += q.long_edge;
    }
  return out;
}

// The change from `before` to `after` of vertex v's weight (the cells they do not share and v's): its
// smallest angle gained, or -1 when it is no better (an angle lost, more outcentred, another boundary or
// interface).
// A sliver below hard_degrees may cost up to kHardCost more outcentred tetrahedra when the change lifts the
// angles there above hard_degrees (a FEM user takes a few outcentred tetrahedra before a sliver).
constexpr int kHardCost = 4;
// Whether the facets between tetrahedra of different labels changed only where the boundary may: facets of the
// domain's boundary (labels 0 and another) spanned by boundary vertices alone (a cap or a flat tetrahedron of them
// flipped: the surface is retriangulated on the same vertices); interfaces (two other labels) never.
bool boundary_kept(const LocalQuality& after, const LocalQuality& before, std::span<const char> on_boundary) {
  if (after.interfaces == before.interfaces) return true;
  if (on_boundary.empty()) return false;
  std::vector<std::array<int, 5>> changed;
  std::set_symmetric_difference(after.interfaces.begin(), after.interfaces.end(), before.interfaces.begin(),
                                before.interfaces.end(), std::back_inserter(changed));
  for (const auto& f : changed)
    if (f[3] != 0 || !on_boundary[size_t(f[0])] || !on_boundary[size_t(f[1])] || !on_boundary[size_t(f[2])])
      return false;
  return true;
}

double gain(const LocalQuality& after, const LocalQuality& before, int v, double hard_degrees,
            std::span<const char> on_boundary) {
  if (!boundary_kept(after, before, on_boundary)) return -1;
  // (no edge between feature vertices lost: the feature curves' chains of edges stay; no vertex left out of the
  // domain's mesh: a boundary vertex all of whose tetrahedra became caps would be hidden in it)
  if (!std::includes(after.feature_edges.begin(), after.feature_edges.end(), before.feature_edges.begin(),
                     before.feature_edges.end()) ||
      !std::includes(after.referenced.begin(), after.referenced.end(), before.referenced.begin(),
                     before.referenced.end()))
    return -1;
  const auto [added, added_outcentred, added_long] = only_in(after, before, v);
  const auto [removed, removed_outcentred, removed_long] = only_in(before, after, v);
  if (added_long > removed_long) return -1;  // (no more cells with an edge too long)
  if (!std::isfinite(removed) || !(added > removed + 1e-9)) return -1;
  const int cost = added_outcentred - removed_outcentred;
  if (cost > 0 && !(removed < hard_degrees && added >= 1.5 * removed && cost <= kHardCost)) return -1;
  // (among the changes that pass, the one that lifts the angle most, then the one with fewer outcentred)
  return std::min(added, 90.0) - removed - 1e-3 * cost;
}

// The sliver's longest edge squared (the unit of the weights and moves tried).
double longest_edge2(std::span<const double> x, const Key& key) {
  double longest2 = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double e = x[3 * size_t(key[size_t(a)]) + size_t(k)] - x[3 * size_t(key[size_t(b)]) + size_t(k)];
        d2 += e * e;
      }
      longest2 = std::max(longest2, d2);
    }
  return longest2;
}

// One change of a sliver's vertex v tried: `apply` makes it (false: it could not), `undo` takes it back; its gain
// (gain(); for a weight, -1 when the sliver is still there: its angles are the same; a move changes them).
template <class Apply, class Undo>
double try_change(Exuder& ex, const Key& key, int v, double hard_degrees, bool moves, const Apply& apply,
                  const Undo& undo) {
  const std::span<const char> on_boundary = ex.on_boundary();
  std::vector<int> around;
  ex.ring(v, around);
  if (!apply()) return -1;
  if (!moves && ex.has_cell(key)) {  // the sliver is still there (a weight leaves its angles as they were)
    undo();
    return -1;
  }
  ex.ring(v, around);
  const LocalQuality after = ex.measure(around);
  undo();
  return gain(after, ex.measure(around), v, hard_degrees, on_boundary);
}

// Relative weight changes tried per vertex, times the sliver's longest edge squared (pumping first, as CGAL's
// exuder); and moves of its free vertices along the normal of the opposite face, times the longest edge (CGAL's
// perturber moves vertices too where weights cannot help: the 20,000-vertex parts' worst slivers).
constexpr double kWeightTrials[] = {0.01, 0.02, 0.035, 0.05,  0.075,  0.1,   0.15,   0.2,  0.3,
                                    0.45, 0.6,  -0.01, -0.02, -0.035, -0.05, -0.075, -0.1, -0.15};
constexpr double kMoveTrials[] = {0.03, 0.06, 0.1, 0.15, 0.22, -0.03, -0.06, -0.1};

// The best weight for one of the sliver's movable vertices, applied; whether one was.
bool reweigh(Exuder& ex, const Key& key, std::vector<double>& w, std::span<const char> movable, double hard_degrees,
             std::set<int>& changed) {
  int best_vertex = -1;
  double best_weight = 0, best_gain = 0;
  const double l2 = longest_edge2(ex.positions(), key);
  for (int v : key) {
    if (!movable[size_t(v)]) continue;
    const double w0 = w[size_t(v)];
    for (double t : kWeightTrials) {
      const double g = try_change(
          ex, key, v, hard_degrees, false, [&] { return ex.set_weight(v, w0 + t * l2); },
          [&] { ex.set_weight(v, w0); });
      if (g > best_gain) best_vertex = v, best_weight = w0 + t * l2, best_gain = g;
    }
  }
  if (best_vertex < 0 || !ex.set_weight(best_vertex, best_weight)) return false;
  changed.insert(best_vertex);
  return true;
}

// The best move of one of the sliver's free vertices, applied; whether one was.
bool perturb(Exuder& ex, const Key& key, std::span<const char> free,
             const std::function<void(int, const double*, double*)>& onto, double hard_degrees,
             std::set<int>& changed) {
  int best_vertex = -1;
  double best_gain = 0, best_to[3] = {0, 0, 0};
  const double l = std::sqrt(longest_edge2(ex.positions(), key));
  for (int a = 0; a < 4; ++a) {
    const int v = key[size_t(a)];
    if (!free[size_t(v)]) continue;
    // the unit normal of the opposite face, towards v
    const double* p = ex.position(v);
    const double *f0 = ex.position(key[size_t((a + 1) % 4)]), *f1 = ex.position(key[size_t((a + 2) % 4)]),
                 *f2 = ex.position(key[size_t((a + 3) % 4)]);
    const double e1[3] = {f1[0] - f0[0], f1[1] - f0[1], f1[2] - f0[2]},
                 e2[3] = {f2[0] - f0[0], f2[1] - f0[1], f2[2] - f0[2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0)) continue;
    const double side = (p[0] - f0[0]) * n[0] + (p[1] - f0[1]) * n[1] + (p[2] - f0[2]) * n[2];
    for (double& c : n) c *= (side < 0 ? -1 : 1) / len;
    const double from[3] = {p[0], p[1], p[2]};
    for (double t : kMoveTrials) {
      double to[3] = {from[0] + t * l * n[0], from[1] + t * l * n[1], from[2] + t * l * n[2]};
      if (onto) {
        double q[3];
        onto(v, to, q);
        std::copy_n(q, 3, to);
      }
      const double g = try_change(
          ex, key, v, hard_degrees, true, [&] { return ex.move_to(v, to); }, [&] { ex.move_to(v, from); });
      if (g > best_gain) best_vertex = v, best_gain = g, std::copy_n(to, 3, best_to);
    }
  }
  if (best_vertex < 0 || !ex.move_to(best_vertex, best_to)) return false;
  changed.insert(best_vertex);
  return true;
}

}  // namespace

ExudeResult exude_slivers(std::vector<double>& positions, std::vector<double>& weights, const ExudeConstraints& c,
                          double sliver_degrees, double hard_degrees) {
  ExudeResult out;
  const size_t n = weights.size();
  auto fits = [n](std::span<const char> flags) { return flags.empty() || flags.size() == n; };
  if (positions.size() != 3 * n || c.movable.size() != n || !fits(c.free) || !fits(c.on_boundary) ||
      !fits(c.on_feature) || !c.label)
    throw Error(
        "exude_slivers: expected 3 coordinates, a movable flag (free, on-boundary, on-feature flags: none or "
        "one) per weight and a label");
  const std::span<const char> movable = c.movable, free = c.free;
  Exuder ex(positions, weights, c.on_boundary, c.on_feature, c.label, c.too_long);
  if (!ex.ready()) return out;
  std::vector<std::pair<double, Key>> left = ex.slivers(sliver_degrees);
  out.slivers_before = int(left.size());
  out.min_dihedral_before = left.empty() ? sliver_degrees : left.front().first;
  std::set<int> reweighted, moved;
  // passes over the slivers left, while some vertex changed: weights, then (with free vertices) moves and weights.
  // A sliver is tried again only near what the pass before changed (a vertex of it within two rings of a changed
  // vertex): elsewhere nothing around it moved, and it would fail again (the hinge bracket's 100 slivers in its
  // 4.6-degree blade, none of which any weight or move lifts, were tried in every pass).
  constexpr int kPasses = 3;
  std::vector<int> near;  // sorted; `everywhere` before the first pass of each kind
  bool everywhere = true;
  auto tried = [&](const Key& key) {
    if (!ex.has_cell(key)) return false;
    if (everywhere) return true;
    for (int v : key)
      if (std::binary_search(near.begin(), near.end(), v)) return true;
    return false;
  };
  auto near_to = [&](const std::set<int>& changed) {
    std::vector<int> one, two;
    for (int v : changed) ex.ring(v, one);
    for (int v : one) ex.ring(v, two);
    near = std::move(two);
    everywhere = false;
  };
  // At most the thinnest max(32, n / 100) slivers are tried in a pass: each try is a few dozen insertions and
  // removals in CGAL's triangulation (~18 ms), and past the first few dozen the slivers left are the ones that
  // resist (fandisk at 2,918 vertices, below 16 degrees: 213 slivers, 100 left after 3.9 s).
  const size_t per_pass = std::max<size_t>(32, n / 100);
  const auto thinnest = [&] { return std::span(left).first(std::min(left.size(), per_pass)); };
  auto weight_passes = [&] {
    for (int pass = 0; pass < kPasses && !left.empty(); ++pass) {
      std::set<int> changed;
      for (const auto& [angle, key] : thinnest())
        if (tried(key)) reweigh(ex, key, weights, movable, hard_degrees, changed);
      left = ex.slivers(sliver_degrees);
      reweighted.insert(changed.begin(), changed.end());
      if (changed.empty()) break;
      near_to(changed);
    }
  };
  weight_passes();
  if (!free.empty() && !left.empty()) {
    std::set<int> changed;
    for (const auto& [angle, key] : thinnest())
      if (ex.has_cell(key)) perturb(ex, key, free, c.onto, hard_degrees, changed);
    left = ex.slivers(sliver_degrees);
    moved.insert(changed.begin(), changed.end());
    if (!changed.empty()) {
      near_to(changed);
      weight_passes();
    }
  }
  out.pumped = int(reweighted.size());
  out.moved = int(moved.size());
  out.slivers_after = int(left.size());
  out.min_dihedral_after = left.empty() ? sliver_degrees : left.front().first;
  return out;
}

}  // namespace hot
