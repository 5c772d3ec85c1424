// Surface domains: the volume inside a closed, manifold, consistently oriented triangle surface in R^3.
//
// Inside tests go through CGAL::Side_of_triangle_mesh (ray parity with exact predicates, retried along
// other rays at degeneracies), closest points through the same AABB tree. Boundary samples: corners and
// sharp feature lines first (dihedral angle beyond 60 degrees), then area-weighted random points spread
// by a few rounds of point repulsion, each followed by a projection back onto the surface.
#include "hot/cgal/domain.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "../core/domain/planar_faces.hpp"
#include "surface_grid.hpp"
#include "surface_regions.hpp"
#include "../core/domain/sampling.hpp"
#include "hot/core/error.hpp"
#include "hot/io/domain.hpp"
#include "hot/io/io.hpp"

namespace hot {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Vec = K::Vector_3;
using SM = CGAL::Surface_mesh<Point>;
using Side = CGAL::Side_of_triangle_mesh<SM, K>;
using Tree = Side::AABB_tree;
using Tri = std::array<int, 3>;
using Triangles = std::vector<K::Triangle_3>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;

std::string plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Builds a Surface_mesh whose vertex i is points[i] and face f is tris[f] (indices preserved).
SM build_surface_mesh(const std::vector<Point>& points, const std::vector<Tri>& tris, const std::string& name) {
  SM sm;
  sm.reserve(SM::size_type(points.size()), SM::size_type(3 * tris.size() / 2), SM::size_type(tris.size()));
  for (const Point& p : points) sm.add_vertex(p);
  for (const Tri& t : tris) {
    const SM::Face_index f = sm.add_face(SM::Vertex_index(SM::size_type(t[0])), SM::Vertex_index(SM::size_type(t[1])),
                                         SM::Vertex_index(SM::size_type(t[2])));
    if (f == SM::null_face()) throw GeometryError(name + ": the surface is not a manifold triangle mesh");
  }
  return sm;
}

// The signed volume of the cone of triangle t from apex.
double signed_volume(const std::vector<Point>& pts, const Tri& t, const Point& apex) {
  const Point &a = pts[size_t(t[0])], &b = pts[size_t(t[1])], &c = pts[size_t(t[2])];
  return CGAL::scalar_product(a - apex, CGAL::cross_product(b - apex, c - apex)) / 6.0;
}

// What validation hands to the domain: the boundary triangles oriented outward (cavities inward), the volume;
// the triangles between two volumes of the domain (interfaces, e.g. a Gmsh fragment's shared face); for every
// boundary triangle its input ref (the patch it belongs to: an STL solid, a Gmsh physical surface, a Medit ref;
// empty when the input has none) and the volume it bounds (1, 2, ...: the regions of the domain); notes for
// people (what was repaired).
struct Prepared {
  std::vector<Point> points;  // indexed like the input vertices (duplicates merged onto their first copy)
  std::vector<Tri> tris;
  std::vector<int> refs, volume_of;
  std::vector<Tri> interfaces;
  std::vector<std::array<int, 2>> interface_volumes;  // the volumes on its front and back
  std::vector<int> interface_refs;                    // their input refs (0 without)
  int volumes = 0;
  double volume = 0;
  int components = 0;
  std::vector<std::string> notes;
  std::map<std::pair<int, int>, std::string> names;  // the input's ref names (Gmsh physical groups)
  std::map<int, std::vector<int>> face_volumes;      // the physical volumes each surface ref bounds
};

struct EdgeUse {
  int a, b;  // a < b
  int tri;
  bool forward;  // the triangle runs a -> b
};

// Union-find over the triangles (path halving): the surface's connected components.
struct TriangleComponents {
  std::vector<int> parent;
  explicit TriangleComponents(size_t count) : parent(count) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  }
};

// The validation of a surface (or of the boundary of a tetrahedral mesh) step by step; every failure is a
// GeometryError naming the input and the first offending element (vertex numbers from `base`).
class SurfacePreparation {
 public:
  SurfacePreparation(const Mesh& mesh, const std::string& name, int base) : mesh_(mesh), name_(name), base_(base) {}

  Prepared run() {
    load_points();
    collect_triangles(coincident_vertices());
    drop_repeated_triangles();
    check_triangles();
    check_self_intersections();
    orient_by_regions(detail::surface_regions(out_.points, out_.tris, name_, base_));
    TriangleComponents components(out_.tris.size());
    check_edges(components);
    check_vertex_fans();
    measure_volume(components);
    return std::move(out_);
  }

 private:
  const Mesh& mesh_;
  const std::string& name_;
  const int base_;
  Prepared out_;

  [[noreturn]] void fail(const std::string& why) const { throw GeometryError(name_ + ": " + why); }
  std::string vid(int v) const { return std::to_string(v + base_); }

  // The vertices (finite, -0 made 0) and the simplices' vertex indices (in range).
  void load_points() {
    const Mesh& mesh = mesh_;
    if (mesh.ambient_dim != 3 || (mesh.dim != 2 && mesh.dim != 3))
      fail("expected a triangle surface or a tetrahedral mesh in R^3, got simplices of dimension " +
           std::to_string(mesh.dim) + " in R^" + std::to_string(mesh.ambient_dim));
    const int n = mesh.num_vertices();
    out_.points.reserve(size_t(n));
    for (int i = 0; i < n; ++i) {
      const double* p = mesh.point(i);
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        fail("vertex " + vid(i) + " has a non-finite coordinate");
      out_.points.emplace_back(p[0] + 0.0, p[1] + 0.0, p[2] + 0.0);  // + 0.0: -0 becomes 0
    }
    const int m = mesh.num_simplices();
    for (int s = 0; s < m; ++s)
      for (int k = 0; k <= mesh.dim; ++k)
        if (mesh.simplex(s)[k] < 0 || mesh.simplex(s)[k] >= n)
          fail("simplex " + std::to_string(s) + " has a vertex index out of range");
    // a domain too large, too small or too far from the origin for doubles (the box of the simplices' vertices,
    // the surface's), refused before anything is measured
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const int v : mesh.simplices)
      for (int c = 0; c < 3; ++c)
        lo[c] = std::min(lo[c], out_.points[size_t(v)][c]), hi[c] = std::max(hi[c], out_.points[size_t(v)][c]);
    if (const std::string why = domain_extent_problem(lo, hi, 3); m > 0 && !why.empty()) fail(why);
  }

  // exactly coincident vertices are one vertex (triangle soups, STL): rep[i], the first copy of vertex i
  std::vector<int> coincident_vertices() const {
    const int n = mesh_.num_vertices();
    std::vector<int> rep(static_cast<size_t>(n));
    std::map<std::array<double, 3>, int> first;
    for (int i = 0; i < n; ++i) {
      const Point& p = out_.points[size_t(i)];
      rep[size_t(i)] = first.try_emplace({p.x(), p.y(), p.z()}, i).first->second;
    }
    return rep;
  }

  // The triangles of a surface, or the boundary faces of a tet mesh oriented by the tetrahedra.
  void collect_triangles(const std::vector<int>& rep) {
    const Mesh& mesh = mesh_;
    const int m = mesh.num_simplices();
    std::vector<Tri>& tris = out_.tris;
    if (mesh.dim == 2) {
      for (int s = 0; s < m; ++s)
        tris.push_back(
            {rep[size_t(mesh.simplex(s)[0])], rep[size_t(mesh.simplex(s)[1])], rep[size_t(mesh.simplex(s)[2])]});
      if (mesh.simplex_refs.size() == size_t(m)) out_.refs = mesh.simplex_refs;
      out_.names = mesh.ref_names;
      out_.face_volumes = mesh.face_volumes;
    } else {
      // boundary faces of a tet mesh, oriented by the tetrahedra
      std::map<std::array<int, 3>, std::pair<int, Tri>> faces;
      for (int s = 0; s < m; ++s) {
        std::array<int, 4> v;
        for (int k = 0; k < 4; ++k) v[size_t(k)] = rep[size_t(mesh.simplex(s)[k])];
        const auto o = CGAL::orientation(out_.points[size_t(v[0])], out_.points[size_t(v[1])],
                                         out_.points[size_t(v[2])], out_.points[size_t(v[3])]);
        if (o == CGAL::COPLANAR) fail("tetrahedron " + std::to_string(s) + " is degenerate (zero volume)");
        if (o == CGAL::NEGATIVE) std::swap(v[0], v[1]);
        const Tri fs[4] = {{v[1], v[2], v[3]}, {v[0], v[3], v[2]}, {v[0], v[1], v[3]}, {v[0], v[2], v[1]}};
        for (const Tri& f : fs) {
          Tri key = f;
          std::sort(key.begin(), key.end());
          auto [it, fresh] = faces.try_emplace(key, 1, f);
          if (!fresh) ++it->second.first;
        }
      }
      for (const auto& [key, value] : faces)
        if (value.first == 1) tris.push_back(value.second);
    }
    if (tris.empty()) fail("no triangles");
  }

  // Triangles that welding left with a repeated vertex (zero-length edges: nothing to bound), and second copies
  // of a triangle, are dropped, as CGAL's repair_polygon_soup does; said in a note.
  void drop_repeated_triangles() {
    std::vector<Tri>& tris = out_.tris;
    std::map<Tri, size_t> seen;
    std::vector<Tri> kept;
    std::vector<int> kept_refs;
    size_t needles = 0, copies = 0;
    for (size_t t = 0; t < tris.size(); ++t) {
      const Tri& f = tris[t];
      if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
        ++needles;
        continue;
      }
      Tri key = f;
      std::sort(key.begin(), key.end());
      if (!seen.try_emplace(key, t).second) {
        ++copies;
        continue;
      }
      kept.push_back(f);
      if (!out_.refs.empty()) kept_refs.push_back(out_.refs[t]);
    }
    if (needles + copies == 0) return;
    tris = std::move(kept);
    if (!out_.refs.empty()) out_.refs = std::move(kept_refs);
    out_.notes.push_back("dropped " + plural(needles, "triangle", "triangles") + " with a repeated vertex and " +
                         plural(copies, "repeated triangle", "repeated triangles"));
  }

  // Every triangle has three distinct, non-collinear vertices.
  void check_triangles() const {
    const std::vector<Tri>& tris = out_.tris;
    for (size_t t = 0; t < tris.size(); ++t) {
      const Tri& f = tris[t];
      if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
        fail("triangle " + std::to_string(t) + " is degenerate (vertices " + vid(f[0]) + ", " + vid(f[1]) + ", " +
             vid(f[2]) + " are not distinct, after merging coincident vertices)");
      if (CGAL::collinear(out_.points[size_t(f[0])], out_.points[size_t(f[1])], out_.points[size_t(f[2])]))
        fail("triangle " + std::to_string(t) + " (vertices " + vid(f[0]) + ", " + vid(f[1]) + ", " + vid(f[2]) +
             ") is degenerate: zero area");
    }
  }

  // ---- edges: manifold, closed, consistently oriented; the triangles across each edge joined in components
  void check_edges(TriangleComponents& components) const {
    const std::vector<Tri>& tris = out_.tris;
    std::vector<EdgeUse> uses;
    uses.reserve(3 * tris.size());
    for (size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t][size_t(k)], b = tris[t][size_t((k + 1) % 3)];
        uses.push_back({std::min(a, b), std::max(a, b), int(t), a < b});
      }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
      return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.tri < y.tri;
    });
    size_t boundary = 0;
    const EdgeUse* first_boundary = nullptr;
    const EdgeUse* first_inconsistent = nullptr;
    for (size_t i = 0; i < uses.size();) {
      size_t j = i;
      while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
      const size_t count = j - i;
      if (count > 2)
        fail("non-manifold edge between vertices " + vid(uses[i].a) + " and " + vid(uses[i].b) + ": it is in " +
             plural(count, "triangle", "triangles") + " (at most 2 allowed)");
      if (count == 1) {
        if (!first_boundary) first_boundary = &uses[i];
        ++boundary;
      } else {
        if (uses[i].forward == uses[i + 1].forward && !first_inconsistent) first_inconsistent = &uses[i];
        components.parent[size_t(components.find(uses[i].tri))] = components.find(uses[i + 1].tri);
      }
      i = j;
    }
    if (boundary > 0)
      fail("the surface is open: " + plural(boundary, "boundary edge", "boundary edges") + " (e.g. between vertices " +
           vid(first_boundary->a) + " and " + vid(first_boundary->b) + "); a surface domain must be closed");
    if (first_inconsistent)
      fail("the surface is inconsistently oriented: both triangles at the edge between vertices " +
           vid(first_inconsistent->a) + " and " + vid(first_inconsistent->b) +
           " run through it in the same direction (reorient the triangles consistently)");
  }

  // ---- vertices: the triangles around each one form a single fan (link: b -> c for a triangle a b c)
  void check_vertex_fans() const {
    const int n = mesh_.num_vertices();
    std::vector<int> start(size_t(n) + 1, 0);
    for (const Tri& f : out_.tris)
      for (int v : f) ++start[size_t(v) + 1];
    for (int v = 0; v < n; ++v) start[size_t(v) + 1] += start[size_t(v)];
    std::vector<std::pair<int, int>> link(start.back());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const Tri& f : out_.tris)
      for (int k = 0; k < 3; ++k)
        link[size_t(fill[size_t(f[size_t(k)])]++)] = {f[size_t((k + 1) % 3)], f[size_t((k + 2) % 3)]};
    for (int v = 0; v < n; ++v) {
      auto b = link.begin() + start[size_t(v)], e = link.begin() + start[size_t(v) + 1];
      if (b == e) continue;
      std::sort(b, e);
      // follow b -> c from the first link edge; a single fan visits every incident triangle
      const int first = b->first;
      int cur = first;
      size_t steps = 0;
      do {
        const auto it = std::lower_bound(b, e, std::make_pair(cur, std::numeric_limits<int>::min()));
        if (it == e || it->first != cur) break;  // cannot happen for a closed, oriented surface
        cur = it->second;
        ++steps;
      } while (cur != first && steps <= size_t(e - b));
      if (steps != size_t(e - b))
        fail("non-manifold vertex " + vid(v) +
             ": the triangles around it form several separate fans (the surface pinches there)");
    }
  }

  // ---- self-intersections, of the whole soup (before the regions, which assume none)
  void check_self_intersections() const {
    const std::pair<int, int> pair = detail::first_self_intersection(out_.points, out_.tris);
    if (pair.first >= 0)
      fail("the surface intersects itself (e.g. triangles " + std::to_string(pair.first) + " and " +
           std::to_string(pair.second) + ")");
  }

  // ---- orientation from the regions the triangles bound: each boundary triangle's front faces out of the domain
  // (regions of odd depth: surface_regions.hpp), so cavities face inwards; triangles between two volumes of the
  // domain are interfaces. A note says how many triangles were turned.
  void orient_by_regions(const detail::SurfaceRegions& regions) {
    std::vector<Tri> boundary;
    std::vector<int> refs, volume_of;
    std::vector<int> volume_index(size_t(regions.count) + 1, 0);
    for (int r = 1; r <= regions.count; ++r)
      if (regions.in_domain(r)) volume_index[size_t(r)] = ++out_.volumes;
    size_t turned = 0;
    for (size_t t = 0; t < out_.tris.size(); ++t) {
      Tri f = out_.tris[t];
      const auto [front_region, back_region] = regions.sides[t];
      const bool front_in = regions.in_domain(front_region), back_in = regions.in_domain(back_region);
      if (front_in && back_in) {
        out_.interfaces.push_back(f);
        out_.interface_volumes.push_back({volume_index[size_t(front_region)], volume_index[size_t(back_region)]});
        out_.interface_refs.push_back(out_.refs.empty() ? 0 : out_.refs[t]);
        continue;
      }
      if (!front_in && !back_in) continue;  // between two cavities, or a cavity and the outside
      if (front_in) std::swap(f[1], f[2]), ++turned;
      boundary.push_back(f);
      volume_of.push_back(volume_index[size_t(front_in ? front_region : back_region)]);
      if (!out_.refs.empty()) refs.push_back(out_.refs[t]);
    }
    if (boundary.empty()) fail("the surface encloses no volume");
    out_.tris = std::move(boundary);
    out_.refs = std::move(refs);
    out_.volume_of = std::move(volume_of);
    if (turned > 0)
      out_.notes.push_back("oriented " + plural(turned, "triangle", "triangles") +
                           " the other way round, so that every boundary triangle faces out of the volume");
    if (out_.volumes > 1)
      out_.notes.push_back(std::to_string(out_.volumes) + " volumes, " +
                           plural(out_.interfaces.size(), "triangle", "triangles") + " between them");
  }

  // The volume inside: per connected component of the boundary, the signed volume of its cones from the centre of
  // the bounding box (outer components positive, cavities negative). (Cones from the origin lost digits far from
  // it: a cube of side 1e-3 at (10, 10, 10) measured 9.9988e-10.)
  void measure_volume(TriangleComponents& components) {
    const std::vector<Tri>& tris = out_.tris;
    std::vector<int> comp(tris.size());
    std::map<int, int> comp_index;
    for (size_t t = 0; t < tris.size(); ++t)
      comp[t] = comp_index.try_emplace(components.find(int(t)), int(comp_index.size())).first->second;
    const int nc = int(comp_index.size());
    out_.components = nc;
    CGAL::Bbox_3 box;
    for (const Tri& t : tris)
      for (int v : t) box += out_.points[size_t(v)].bbox();
    const Point apex((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
    std::vector<double> vol(size_t(nc), 0.0);
    for (size_t t = 0; t < tris.size(); ++t) vol[size_t(comp[t])] += signed_volume(out_.points, tris[t], apex);
    for (int c = 0; c < nc; ++c) out_.volume += vol[size_t(c)];
    if (!(out_.volume > 0)) fail("the surface encloses no volume");
  }
};

Prepared prepare(const Mesh& mesh, const std::string& name, int base) {
  return SurfacePreparation(mesh, name, base).run();
}

inline double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

class SurfaceDomain final : public Domain {
 public:
  SurfaceDomain(Prepared prep, std::string name, const FeatureOptions& features)
      : name_(std::move(name)),
        points_(std::move(prep.points)),
        tris_(std::move(prep.tris)),
        refs_(std::move(prep.refs)),
        volume_of_(std::move(prep.volume_of)),
        interfaces_(std::move(prep.interfaces)),
        interface_volumes_(std::move(prep.interface_volumes)),
        interface_refs_(std::move(prep.interface_refs)),
        notes_(std::move(prep.notes)),
        names_(std::move(prep.names)),
        volumes_(prep.volumes),
        volume_(prep.volume),
        sm_(build_surface_mesh(points_, tris_, name_)),
        tree_(faces(sm_).first, faces(sm_).second, sm_, get(CGAL::vertex_point, sm_)),
        side_((tree_.build(), tree_), K()) {
    tree_.accelerate_distance_queries();
    lo_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
    hi_ = {-lo_[0], -lo_[1], -lo_[2]};
    for (const Tri& t : tris_) {
      const Point& a = points_[size_t(t[0])];
      const Point& b = points_[size_t(t[1])];
      const Point& c = points_[size_t(t[2])];
      area_ += std::sqrt(CGAL::squared_area(a, b, c));
      for (int v : t)
        for (int i = 0; i < 3; ++i) {
          lo_[size_t(i)] = std::min(lo_[size_t(i)], points_[size_t(v)][i]);
          hi_[size_t(i)] = std::max(hi_[size_t(i)], points_[size_t(v)][i]);
        }
    }
    // (the box's extent and distance from the origin were checked when the points were loaded)
    tol_ = 1e-12 * std::max({hi_[0] - lo_[0], hi_[1] - lo_[1], hi_[2] - lo_[2]});
    (void)tree_.closest_point(points_[size_t(tris_[0][0])]);  // builds the distance-query search tree now
    build_grid();
    if (!features.curves_file.empty())
      read_features(features.curves_file);
    else
      find_features(features.angle);
    if (features.fit == FeatureFit::exact) corners_at_bends();
    find_patches();
    convex_ = prep.components == 1 && locally_convex();
    if (volumes_ > 1) build_volume_tests();
    if (!interfaces_.empty()) {
      boundary_and_interfaces_ = tris_;
      boundary_and_interfaces_.insert(boundary_and_interfaces_.end(), interfaces_.begin(), interfaces_.end());
    }
    name_volumes(prep.face_volumes);
  }

  int dim() const override { return 3; }
  std::string name() const override { return name_; }

  // A closest-point query point. CGAL's exact fallback of the filtered predicates converts it to a GMP
  // rational, which raises SIGFPE on NaN or infinity: a non-finite point is refused with an exception.
  Point query(const double* x) const {
    if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2])))
      throw GeometryError(name_ + ": projection of a non-finite point onto the boundary");
    return Point(x[0], x[1], x[2]);
  }

  bool contains(const double* x) const override {
    for (int i = 0; i < 3; ++i)
      if (!(x[i] >= lo_[size_t(i)] - tol_ && x[i] <= hi_[size_t(i)] + tol_)) return false;
    const int side = grid_.side_near(x);  // the region's answer, or the nearby triangles'
    if (side >= 0) return side == 1;
    return exactly_contains(x);
  }
  double boundary_distance_lower_bound(const double* x) const override { return grid_.distance_lower_bound(x); }
  // contains() by ray shooting alone (the grid's regions are classified by it).
  bool exactly_contains(const double* x) const {
    const Point p(x[0], x[1], x[2]);
    if (side_(p) != CGAL::ON_UNBOUNDED_SIDE) return true;
    // within the tolerance of the surface (a box query: much cheaper than a closest-point query)
    return tree_.do_intersect(
        K::Iso_cuboid_3(x[0] - tol_, x[1] - tol_, x[2] - tol_, x[0] + tol_, x[1] + tol_, x[2] + tol_));
  }

  void project_to_boundary(const double* x, double* out) const override {
    const Point q = tree_.closest_point(query(x));
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z();
  }
  int patch_count() const override { return int(patch_trees_.size() + interface_patches_.size()); }
  int project_to_boundary_patch(const double* x, double* out) const override {
    const auto [q, face] = tree_.closest_point_and_primitive(query(x));
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z();
    return patch_of_tri_[size_t(face)];
  }
  void project_to_patch(int patch, const double* x, double* out) const override {
    const size_t boundary = patch_trees_.size();
    const Point q = size_t(patch) < boundary
                        ? patch_trees_[size_t(patch)]->closest_point(query(x))
                        : interface_patches_[size_t(patch) - boundary].tree->closest_point(query(x));
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z();
  }
  void project_to_patch_from(int patch, const double* x, const double* near, double* out) const override {
    const size_t boundary = patch_trees_.size();
    const Point hint(near[0], near[1], near[2]);
    const Point q = size_t(patch) < boundary
                        ? patch_trees_[size_t(patch)]->closest_point(query(x), hint)
                        : interface_patches_[size_t(patch) - boundary].tree->closest_point(query(x), hint);
    out[0] = q.x(), out[1] = q.y(), out[2] = q.z();
  }
  double interface_area() const override { return interface_area_; }
  int nearest_interface(const double* x, double within2, double* q) const override {
    if (!interface_tree_) return -1;
    const auto [p, it] = interface_tree_->closest_point_and_primitive(query(x));
    const double d2 = CGAL::squared_distance(p, Point(x[0], x[1], x[2]));
    if (d2 > within2) return -1;
    q[0] = p.x(), q[1] = p.y(), q[2] = p.z();
    return interface_patch_of_[size_t(it - interface_triangles_.begin())];
  }
  std::vector<std::vector<double>> feature_curves() const override { return curve_points_; }
  // The volumes (regions of the domain) as refs of the tetrahedra, and the patches' refs for the boundary faces.
  bool has_regions() const override { return true; }
  int region_of(const double* x) const override {
    if (volumes_ <= 1) return volume_ref_[1];
    const Point p = query(x);
    for (size_t v = 0; v < volume_sides_.size(); ++v)
      if ((*volume_sides_[v])(p) != CGAL::ON_UNBOUNDED_SIDE) return volume_ref_[v + 1];
    return 0;
  }
  std::map<std::pair<int, int>, std::string> ref_names() const override {
    std::map<std::pair<int, int>, std::string> out;
    for (const auto& [key, name] : names_) {
      const bool face =
          key.first == 2 &&
          (std::find(patch_ref_.begin(), patch_ref_.end(), key.second) != patch_ref_.end() ||
           std::find(interface_refs_.begin(), interface_refs_.end(), key.second) != interface_refs_.end());
      const bool volume =
          key.first == 3 && std::find(volume_ref_.begin() + 1, volume_ref_.end(), key.second) != volume_ref_.end();
      if (face || volume) out[key] = name;
    }
    return out;
  }
  bool has_face_refs() const override { return true; }
  // The input ref of the nearest triangle between two volumes (0 without refs: a ref of its own, after the patches).
  int interface_ref(const double* x) const override {
    double q[3];
    const int patch = nearest_interface(x, std::numeric_limits<double>::infinity(), q);
    return patch >= 0 ? patch_ref_[size_t(patch)] : face_ref(x);
  }
  int face_ref(const double* x) const override {
    double q[3];
    return patch_ref_[size_t(project_to_boundary_patch(x, q))];
  }
  std::vector<std::string> notes() const override { return notes_; }
  // as the constructor does with FeatureFit::exact (the patches come from the feature edges, which it keeps)
  bool refit_features_exactly() override {
    corners_at_bends();
    return true;
  }
  std::vector<double> thin_feature_sizes(double h) const override {
    std::vector<double> out;
    if (!(h > 0)) return out;
    wall_thicknesses(h, out);
    acute_edges(h, out);
    return out;
  }

  double volume() const override { return volume_; }
  double boundary_measure() const override { return area_; }
  void bounding_box(double* lo, double* hi) const override {
    for (int i = 0; i < 3; ++i) lo[i] = lo_[size_t(i)], hi[i] = hi_[size_t(i)];
  }
  bool is_convex() const override { return convex_; }
  std::vector<double> corners() const override { return corner_points_; }

  // Independent points, uniform in area over the boundary and the interfaces (sample_boundary's surface): the
  // Monte Carlo sample of the sizing integrals, without sample_boundary's elimination and relaxation (0.6 s of
  // fandisk's 1.1 s sampling at 3,000 vertices, for points no integral needs even).
  std::vector<double> random_boundary_points(int count, std::mt19937_64& rng) const override {
    return area_weighted_points(size_t(std::max(count, 0)), rng, nullptr);
  }

  std::vector<double> sample_boundary(int count, std::mt19937_64& rng) const override {
    std::vector<double> result;
    if (count <= 0) return result;
    // spacing of `count` points in a hexagonal pattern over the area (the interfaces' included)
    const double h = std::sqrt(2.0 * (area_ + interface_area_) / (std::sqrt(3.0) * count));
    std::vector<Point> fixed = feature_samples(count, h);
    const size_t nfree = size_t(count) - std::min(size_t(count), fixed.size());

    // kCandidates random candidates per point, thinned by sample elimination to nfree around the fixed feature
    // samples: random points alone leave gaps of several spacings that the relaxation below does not close
    // (measured on fandisk, 2,000 vertices: boundary edges of 6.4 target sizes along its fillets).
    constexpr size_t kCandidates = 6;
    std::vector<char> candidate_on_interface;
    const std::vector<double> candidates = area_weighted_points(kCandidates * nfree, rng, &candidate_on_interface);
    std::vector<double> fixed_flat;
    for (const Point& p : fixed) fixed_flat.insert(fixed_flat.end(), {p.x(), p.y(), p.z()});
    const double r_max = std::sqrt((area_ + interface_area_) / (2 * std::sqrt(3.0) * count));
    std::vector<Point> pts = fixed, inside;  // inside: the points on interfaces
    pts.reserve(fixed.size() + nfree);
    for (int i : detail::eliminate_samples(candidates, fixed_flat, 3, int(nfree), r_max)) {
      const Point p(candidates[size_t(3 * i)], candidates[size_t(3 * i + 1)], candidates[size_t(3 * i + 2)]);
      (size_t(i) < candidate_on_interface.size() && candidate_on_interface[size_t(i)] ? inside : pts).push_back(p);
    }
    relax(pts, fixed.size(), h, [&](const Point& p) { return tree_.closest_point(p); });
    if (!inside.empty()) relax(inside, 0, h, [&](const Point& p) { return interface_tree_->closest_point(p); });
    pts.insert(pts.end(), inside.begin(), inside.end());
    result.reserve(3 * pts.size());
    for (const Point& p : pts) result.insert(result.end(), {p.x(), p.y(), p.z()});
    return result;
  }

 private:
  // `count` area-weighted random points (3 coordinates each) on the boundary's triangles, then the interfaces';
  // on_interface (when given): whether each is on an interface.
  std::vector<double> area_weighted_points(size_t count, std::mt19937_64& rng, std::vector<char>* on_interface) const {
    const std::vector<Tri>& sampled = interfaces_.empty() ? tris_ : boundary_and_interfaces_;
    std::vector<double> cumulative(sampled.size());
    double acc = 0;
    for (size_t t = 0; t < sampled.size(); ++t) {
      const Tri& f = sampled[t];
      acc += std::sqrt(CGAL::squared_area(points_[size_t(f[0])], points_[size_t(f[1])], points_[size_t(f[2])]));
      cumulative[t] = acc;
    }
    std::vector<double> out;
    out.reserve(3 * count);
    for (size_t i = 0; i < count; ++i) {
      const double u = uniform01(rng) * acc;
      const size_t t = std::min(size_t(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin()),
                                sampled.size() - 1);
      const double s = std::sqrt(uniform01(rng)), r = uniform01(rng);
      const Point& a = points_[size_t(sampled[t][0])];
      const Point& b = points_[size_t(sampled[t][1])];
      const Point& c = points_[size_t(sampled[t][2])];
      const Point p =
          CGAL::ORIGIN + ((1 - s) * (a - CGAL::ORIGIN) + s * (1 - r) * (b - CGAL::ORIGIN) + s * r * (c - CGAL::ORIGIN));
      out.insert(out.end(), {p.x(), p.y(), p.z()});
      if (on_interface && !interfaces_.empty()) on_interface->push_back(t >= tris_.size());
    }
    return out;
  }

  // Sharp edges (normals more than `angle` degrees apart: CGAL's detect_features criterion, 60 by default),
  // chained into polylines between corners (vertices on other than two sharp edges, or where a chain turns
  // by more than 60 degrees).
  void find_features(double angle) {
    const double cos_bound = std::cos(angle * std::acos(-1.0) / 180.0);
    std::map<std::pair<int, int>, std::vector<int>> edge_tris;
    for (size_t t = 0; t < tris_.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = tris_[t][size_t(k)], b = tris_[t][size_t((k + 1) % 3)];
        edge_tris[std::minmax(a, b)].push_back(int(t));
      }
    std::map<int, std::vector<int>> adj;  // feature graph
    // sharp edges, the edges between patches of different input refs (CAD faces, physical surfaces), and those
    // where an interface between two volumes meets the boundary
    auto different_refs = [&](int t0, int t1) { return !refs_.empty() && refs_[size_t(t0)] != refs_[size_t(t1)]; };
    std::set<std::pair<int, int>> interface_edges;
    for (const Tri& f : interfaces_)
      for (int k = 0; k < 3; ++k) interface_edges.insert(std::minmax(f[size_t(k)], f[size_t((k + 1) % 3)]));
    for (const auto& [e, ts] : edge_tris) {
      if (ts.size() != 2) continue;
      if (different_refs(ts[0], ts[1]) || interface_edges.count(e) ||
          unit_normal(ts[0]) * unit_normal(ts[1]) < cos_bound) {
        feature_edges_.insert(e);
        adj[e.first].push_back(e.second);
        adj[e.second].push_back(e.first);
      }
    }
    std::set<int> corner_set;
    for (const auto& [v, nb] : adj) {
      if (nb.size() != 2) {
        corner_set.insert(v);
        continue;
      }
      const Vec d0 = points_[size_t(v)] - points_[size_t(nb[0])], d1 = points_[size_t(nb[1])] - points_[size_t(v)];
      if (d0 * d1 < 0.5 * std::sqrt(d0.squared_length() * d1.squared_length())) corner_set.insert(v);
    }
    corners_.assign(corner_set.begin(), corner_set.end());
    // chains: from every corner along each of its feature edges; then the closed loops left
    std::set<std::pair<int, int>> used;
    auto walk = [&](int start, int next) {
      std::vector<int> chain{start};
      int prev = start, cur = next;
      used.insert(std::minmax(prev, cur));
      while (true) {
        chain.push_back(cur);
        if (corner_set.count(cur) || cur == start) break;
        const auto& nb = adj[cur];
        const int nxt = nb[0] == prev ? nb[1] : nb[0];
        if (used.count(std::minmax(cur, nxt))) break;
        used.insert(std::minmax(cur, nxt));
        prev = cur, cur = nxt;
      }
      chains_.push_back(std::move(chain));
    };
    for (int c : corners_)
      for (int nb : adj[c])
        if (!used.count(std::minmax(c, nb))) walk(c, nb);
    for (const auto& [v, nb] : adj)
      for (int w : nb)
        if (!used.count(std::minmax(v, w))) walk(v, w);
    for (int c : corners_)
      corner_points_.insert(corner_points_.end(),
                            {points_[size_t(c)].x(), points_[size_t(c)].y(), points_[size_t(c)].z()});
    for (const auto& chain : chains_) {
      std::vector<double> flat;
      for (int v : chain)
        flat.insert(flat.end(), {points_[size_t(v)].x(), points_[size_t(v)].y(), points_[size_t(v)].z()});
      curve_points_.push_back(std::move(flat));
    }
    curves_ = FeatureCurves(3, curve_points_);
  }

  // Feature polylines given in a file (CGAL's polylines format: one polyline per line, "n x1 y1 z1 ... xn yn
  // zn"; '#' comments). Corners: the end points of open polylines and the points where polylines meet; the
  // mesh edges along a polyline separate the patches.
  void read_features(const std::string& path) {
    std::vector<long> lines;
    const std::vector<std::vector<double>> polylines = read_polylines(path, 3, &lines);
    const double diag = std::sqrt((hi_[0] - lo_[0]) * (hi_[0] - lo_[0]) + (hi_[1] - lo_[1]) * (hi_[1] - lo_[1]) +
                                  (hi_[2] - lo_[2]) * (hi_[2] - lo_[2]));
    const double on_tol = 1e-9 * diag;
    for (size_t p = 0; p < polylines.size(); ++p) {
      const std::vector<double>& flat = polylines[p];
      const long lineno = lines[p];
      for (size_t k = 0; k < flat.size(); k += 3) {
        double q[3];
        project_to_boundary(&flat[k], q);
        const double d = std::sqrt((q[0] - flat[k]) * (q[0] - flat[k]) + (q[1] - flat[k + 1]) * (q[1] - flat[k + 1]) +
                                   (q[2] - flat[k + 2]) * (q[2] - flat[k + 2]));
        if (d > 1e-6 * diag)
          throw InputError(path, lineno,
                           "point " + std::to_string(k / 3 + 1) + " is " + std::to_string(d) +
                               " away from the surface: feature polylines must lie on it");
      }
      curve_points_.push_back(flat);
    }
    curves_ = FeatureCurves(3, curve_points_);
    // corners: end points of open polylines, and points of one polyline that are points of another
    auto add_corner = [&](const double* p) {
      for (size_t k = 0; k < corner_points_.size(); k += 3)
        if (std::abs(corner_points_[k] - p[0]) + std::abs(corner_points_[k + 1] - p[1]) +
                std::abs(corner_points_[k + 2] - p[2]) <=
            on_tol)
          return;
      corner_points_.insert(corner_points_.end(), p, p + 3);
    };
    for (int c = 0; c < curves_.size(); ++c) {
      const auto& pl = curve_points_[size_t(c)];
      if (!curves_.closed(c)) add_corner(pl.data()), add_corner(pl.data() + pl.size() - 3);
      for (int o = 0; o < curves_.size(); ++o) {
        if (o == c) continue;
        for (size_t k = 0; k < pl.size(); k += 3) {
          double q[3];
          if (curves_.project(o, &pl[k], q) <= on_tol * on_tol) add_corner(&pl[k]);
        }
      }
    }
    // the mesh edges along the polylines
    for (const Tri& t : tris_)
      for (int k = 0; k < 3; ++k) {
        const int a = t[size_t(k)], b = t[size_t((k + 1) % 3)];
        const Point& pa = points_[size_t(a)];
        const Point& pb = points_[size_t(b)];
        const double xa[3] = {pa.x(), pa.y(), pa.z()}, xb[3] = {pb.x(), pb.y(), pb.z()},
                     xm[3] = {(xa[0] + xb[0]) / 2, (xa[1] + xb[1]) / 2, (xa[2] + xb[2]) / 2};
        for (int c = 0; c < curves_.size(); ++c) {
          double q[3];
          if (curves_.project(c, xa, q) <= on_tol * on_tol && curves_.project(c, xb, q) <= on_tol * on_tol &&
              curves_.project(c, xm, q) <= on_tol * on_tol) {
            feature_edges_.insert(std::minmax(a, b));
            break;
          }
        }
      }
  }

  // FeatureFit::exact: the curves' bends become corners, the curves split there.
  void corners_at_bends() {
    const double diag = std::sqrt((hi_[0] - lo_[0]) * (hi_[0] - lo_[0]) + (hi_[1] - lo_[1]) * (hi_[1] - lo_[1]) +
                                  (hi_[2] - lo_[2]) * (hi_[2] - lo_[2]));
    std::vector<std::vector<double>> pieces;
    for (int c = 0; c < curves_.size(); ++c) {
      const std::vector<double>& pl = curve_points_[size_t(c)];
      std::vector<int> cut = polyline_bends(pl, 3, 1e-7 * diag);
      const int n = int(pl.size() / 3);
      if (curves_.closed(c)) cut.insert(cut.begin(), 0);  // a closed loop's start becomes a corner too
      for (int k : cut) {
        bool listed = false;
        for (size_t q = 0; q < corner_points_.size() && !listed; q += 3)
          listed = corner_points_[q] == pl[size_t(3 * k)] && corner_points_[q + 1] == pl[size_t(3 * k + 1)] &&
                   corner_points_[q + 2] == pl[size_t(3 * k + 2)];
        if (!listed) corner_points_.insert(corner_points_.end(), pl.begin() + 3 * k, pl.begin() + 3 * k + 3);
      }
      cut.push_back(n - 1);
      int from = 0;
      for (int k : cut) {
        if (k <= from) continue;
        pieces.emplace_back(pl.begin() + 3 * from, pl.begin() + 3 * (k + 1));
        from = k;
      }
    }
    curve_points_ = std::move(pieces);
    curves_ = FeatureCurves(3, curve_points_);
  }

  // Patches: the triangles connected across edges that are not feature edges (flood fill), one AABB tree
  // each for the projection onto a patch.
  // The inside/outside regions and distances of the grid (surface_grid.hpp): about 2M cells, 4 MB.
  static constexpr long kGridCells = 1L << 21;
  void build_grid() {
    std::vector<double> pts;
    pts.reserve(points_.size() * 3);
    for (const Point& p : points_) pts.insert(pts.end(), {p.x(), p.y(), p.z()});
    std::vector<int> tris;
    tris.reserve((tris_.size() + interfaces_.size()) * 3);
    for (const Tri& t : tris_) tris.insert(tris.end(), t.begin(), t.end());
    for (const Tri& t : interfaces_) tris.insert(tris.end(), t.begin(), t.end());  // their distances too
    grid_ = detail::SurfaceGrid(pts, tris, int(tris_.size()), lo_.data(), hi_.data(), tol_, kGridCells,
                                [this](const double* x) { return exactly_contains(x); });
  }

  void find_patches() {
    std::map<std::pair<int, int>, std::vector<int>> edge_tris;
    for (size_t t = 0; t < tris_.size(); ++t)
      for (int k = 0; k < 3; ++k)
        edge_tris[std::minmax(tris_[t][size_t(k)], tris_[t][size_t((k + 1) % 3)])].push_back(int(t));
    patch_of_tri_.assign(tris_.size(), -1);
    int patches = 0;
    std::vector<int> stack;
    for (size_t seed = 0; seed < tris_.size(); ++seed) {
      if (patch_of_tri_[seed] >= 0) continue;
      patch_of_tri_[seed] = patches;
      stack.assign(1, int(seed));
      while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const auto e = std::minmax(tris_[size_t(t)][size_t(k)], tris_[size_t(t)][size_t((k + 1) % 3)]);
          if (feature_edges_.count(e)) continue;
          for (int o : edge_tris[e])
            if (patch_of_tri_[size_t(o)] < 0) patch_of_tri_[size_t(o)] = patches, stack.push_back(o);
        }
      }
      ++patches;
    }
    patch_ref_.assign(size_t(patches), 0);
    for (int p = 0; p < patches; ++p) patch_ref_[size_t(p)] = p + 1;
    if (!refs_.empty())  // a patch's input ref: that of its first triangle (a patch spans one ref but for --features)
      for (size_t t = tris_.size(); t-- > 0;) patch_ref_[size_t(patch_of_tri_[t])] = refs_[t];
    std::vector<std::vector<SM::Face_index>> faces_of(static_cast<size_t>(patches));
    for (size_t t = 0; t < tris_.size(); ++t)
      faces_of[size_t(patch_of_tri_[t])].push_back(SM::Face_index(SM::size_type(t)));
    for (const auto& f : faces_of) {
      auto tree = std::make_unique<Tree>(f.begin(), f.end(), sm_, get(CGAL::vertex_point, sm_));
      tree->accelerate_distance_queries();
      patch_trees_.push_back(std::move(tree));
    }
    find_interface_patches();
  }

  // The interfaces' patches (numbered after the boundary's): the interface triangles connected across edges
  // that no other triangle shares, of one input ref; an AABB tree each, and one over them all.
  struct InterfacePatch {
    Triangles triangles;
    std::unique_ptr<TriangleTree> tree;
  };
  void find_interface_patches() {
    if (interfaces_.empty()) return;
    std::map<std::pair<int, int>, std::vector<int>> edge_tris;
    for (size_t t = 0; t < interfaces_.size(); ++t)
      for (int k = 0; k < 3; ++k)
        edge_tris[std::minmax(interfaces_[t][size_t(k)], interfaces_[t][size_t((k + 1) % 3)])].push_back(int(t));
    std::vector<int> local(interfaces_.size(), -1);
    int count = 0;
    for (size_t seed = 0; seed < interfaces_.size(); ++seed) {
      if (local[seed] >= 0) continue;
      local[seed] = count;
      std::vector<int> stack{int(seed)};
      while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const auto& across =
              edge_tris[std::minmax(interfaces_[size_t(t)][size_t(k)], interfaces_[size_t(t)][size_t((k + 1) % 3)])];
          if (across.size() != 2) continue;
          for (int o : across)
            if (local[size_t(o)] < 0 && interface_refs_[size_t(o)] == interface_refs_[size_t(t)])
              local[size_t(o)] = count, stack.push_back(o);
        }
      }
      ++count;
    }
    interface_patches_.resize(size_t(count));
    const int first = int(patch_trees_.size());
    for (size_t t = 0; t < interfaces_.size(); ++t) {
      const Tri& f = interfaces_[t];
      const K::Triangle_3 tri(points_[size_t(f[0])], points_[size_t(f[1])], points_[size_t(f[2])]);
      interface_patches_[size_t(local[t])].triangles.push_back(tri);
      interface_triangles_.push_back(tri);
      interface_patch_of_.push_back(first + local[t]);
      interface_area_ += std::sqrt(tri.squared_area());
    }
    for (int k = 0; k < count; ++k) {
      InterfacePatch& ip = interface_patches_[size_t(k)];
      ip.tree = std::make_unique<TriangleTree>(ip.triangles.begin(), ip.triangles.end());
      ip.tree->accelerate_distance_queries();
      int ref = 0;
      for (size_t t = 0; t < interfaces_.size(); ++t)
        if (local[t] == k) ref = interface_refs_[t];
      patch_ref_.push_back(ref != 0 ? ref : first + k + 1);
    }
    interface_tree_ = std::make_unique<TriangleTree>(interface_triangles_.begin(), interface_triangles_.end());
    interface_tree_->accelerate_distance_queries();
  }

  // Corners (all of them, up to `count`: a corner without a vertex is a feature lost), then points along the
  // feature curves at spacing ~h, within count / 2 points in all (coarser spacing along the curves, or no
  // curve points at all, when there is not room).
  std::vector<Point> feature_samples(int count, double h) const {
    std::vector<Point> out;
    const size_t budget = size_t(count) / 2, ncorners = corner_points_.size() / 3;
    for (size_t k = 0; k < corner_points_.size() && out.size() < size_t(count); k += 3)
      out.emplace_back(corner_points_[k], corner_points_[k + 1], corner_points_[k + 2]);
    if (ncorners >= budget) return out;
    const std::vector<double> along = sample_feature_curves(curves_, h, long(budget - ncorners), corner_points_);
    for (size_t k = 0; k < along.size(); k += 3) out.emplace_back(along[k], along[k + 1], along[k + 2]);
    return out;
  }

  // Repulsion among the points (the first `nfixed` stay), each move projected back onto the surface.
  template <class Onto>
  void relax(std::vector<Point>& pts, size_t nfixed, double h, const Onto& onto) const {
    if (pts.size() <= nfixed || !(h > 0)) return;
    const double R = 1.6 * h;
    auto cell = [&](const Point& p, int i) { return static_cast<long long>(std::floor((p[i] - lo_[size_t(i)]) / R)); };
    auto key = [](long long x, long long y, long long z) {
      return ((x & 0x1FFFFF) << 42) | ((y & 0x1FFFFF) << 21) | (z & 0x1FFFFF);
    };
    std::vector<Point> next(pts.size());
    for (int it = 0; it < 6; ++it) {
      std::unordered_map<long long, std::vector<int>> grid;
      grid.reserve(pts.size());
      for (size_t i = 0; i < pts.size(); ++i)
        grid[key(cell(pts[i], 0), cell(pts[i], 1), cell(pts[i], 2))].push_back(int(i));
      for (size_t i = 0; i < pts.size(); ++i) {
        if (i < nfixed) {
          next[i] = pts[i];
          continue;
        }
        const Point& p = pts[i];
        const long long cx = cell(p, 0), cy = cell(p, 1), cz = cell(p, 2);
        Vec d(0, 0, 0);
        for (long long x = cx - 1; x <= cx + 1; ++x)
          for (long long y = cy - 1; y <= cy + 1; ++y)
            for (long long z = cz - 1; z <= cz + 1; ++z) {
              const auto found = grid.find(key(x, y, z));
              if (found == grid.end()) continue;
              for (int j : found->second) {
                if (size_t(j) == i) continue;
                const Vec v = p - pts[size_t(j)];
                const double dist = std::sqrt(v.squared_length());
                if (dist >= R || dist == 0) continue;
                const double w = 1.0 - dist / R;
                d = d + (w * w / dist) * v;
              }
            }
        // the feature curves repel like a row of fixed points: without it, a free point between two curve
        // samples settles on the curve itself (the two repulsions cancel along it), inside the chain edge's
        // diametral ball, and the chain edge is no Delaunay edge (measured on fandisk: 3 missing chain edges
        // of the initial sampling, with a free point 0.0008 from a chord's midpoint)
        if (curves_.size() > 0) {
          double q[3], d2 = 0;
          const double x[3] = {p.x(), p.y(), p.z()};
          const int near = curves_.nearest(x, q, &d2, R * R);
          const double dist = std::sqrt(d2);
          if (near >= 0 && dist < R && dist > 0) {
            const double w = 1.0 - dist / R;
            d = d + (2 * w * w / dist) * Vec(x[0] - q[0], x[1] - q[1], x[2] - q[2]);
          }
        }
        Vec step = 0.5 * h * d;
        const double len = std::sqrt(step.squared_length());
        if (len > 0.5 * h) step = (0.5 * h / len) * step;
        next[i] = onto(p + step);
      }
      std::swap(pts, next);
    }
  }

  bool locally_convex() const {
    // every edge convex: the far vertex of the neighbouring triangle is not above the triangle's plane
    std::map<std::pair<int, int>, int> directed;  // (a, b) -> the third vertex of the triangle running a -> b
    for (const Tri& t : tris_)
      for (int k = 0; k < 3; ++k) directed[{t[size_t(k)], t[size_t((k + 1) % 3)]}] = t[size_t((k + 2) % 3)];
    for (const auto& [e, c] : directed) {
      const auto other = directed.find({e.second, e.first});
      if (other == directed.end()) return false;
      if (CGAL::orientation(points_[size_t(e.first)], points_[size_t(e.second)], points_[size_t(c)],
                            points_[size_t(other->second)]) == CGAL::POSITIVE)
        return false;
    }
    return true;
  }

  std::string name_;
  std::vector<Point> points_;
  std::vector<Tri> tris_;
  std::vector<int> refs_, volume_of_;         // per triangle: its input ref (or none), the volume it bounds
  std::vector<Tri> interfaces_;               // triangles between two volumes
  std::vector<Tri> boundary_and_interfaces_;  // (sampled together; empty without interfaces)
  std::vector<std::array<int, 2>> interface_volumes_;
  std::vector<int> interface_refs_;
  std::vector<std::string> notes_;
  std::map<std::pair<int, int>, std::string> names_;
  int volumes_ = 1;
  std::vector<int> volume_ref_;  // per volume (from 1): its ref, the physical volume's tag where the input has them
  // ---- thin features (thin_feature_sizes) ----
  // Points in the cells of a uniform hash grid of cell `h`, to find the samples within h of a point.
  struct SampleGrid {
    double lo[3], h;
    std::unordered_map<long long, std::vector<int>> cells;
    long long key(const double* p) const {
      long long k = 0;
      for (int c = 0; c < 3; ++c) k = k * 2097152 + (long long)std::floor((p[c] - lo[c]) / h) + 1048576;
      return k;
    }
    template <class Visit>
    void around(const double* p, const Visit& visit) const {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const double q[3] = {p[0] + dx * h, p[1] + dy * h, p[2] + dz * h};
            const auto it = cells.find(key(q));
            if (it != cells.end())
              for (int i : it->second) visit(i);
          }
    }
  };
  // Per boundary triangle: whether another boundary triangle faces it within h — its unit normals at more than
  // 120 degrees (n . m < -1/2) and their bounding boxes, the first grown by h, overlapping. A wall sample's
  // partner lies on such a triangle: the direction between them is within 30 degrees of both the inward normal
  // of the one and the outward normal of the other, so the normals are more than 120 degrees apart, and it is
  // closer than h. (Candidates by a hash grid of cell h over the triangles' boxes.)
  std::vector<char> facing_within(double h, const std::vector<Vec>& normals) const {
    const size_t count = tris_.size();
    std::vector<std::array<double, 6>> box(count);
    for (size_t t = 0; t < count; ++t) {
      const CGAL::Bbox_3 b = points_[size_t(tris_[t][0])].bbox() + points_[size_t(tris_[t][1])].bbox() +
                             points_[size_t(tris_[t][2])].bbox();
      box[t] = {b.xmin(), b.ymin(), b.zmin(), b.xmax(), b.ymax(), b.zmax()};
    }
    auto cell = [&](double v, int c) { return long(std::floor((v - lo_[size_t(c)]) / h)); };
    std::unordered_map<long long, std::vector<int>> grid;
    auto key = [](long x, long y, long z) { return (x * 2097152LL + y) * 2097152LL + z; };
    auto for_cells = [&](const std::array<double, 6>& b, double grow, const auto& visit) {
      for (long x = cell(b[0] - grow, 0); x <= cell(b[3] + grow, 0); ++x)
        for (long y = cell(b[1] - grow, 1); y <= cell(b[4] + grow, 1); ++y)
          for (long z = cell(b[2] - grow, 2); z <= cell(b[5] + grow, 2); ++z) visit(key(x, y, z));
    };
    for (size_t t = 0; t < count; ++t) for_cells(box[t], 0, [&](long long k) { grid[k].push_back(int(t)); });
    std::vector<char> facing(count, 0);
    std::vector<size_t> seen(count, size_t(-1));
    const double reach = h * (1 + 1e-6);
    for (size_t t = 0; t < count; ++t)
      for_cells(box[t], reach, [&](long long k) {
        const auto it = grid.find(k);
        if (it == grid.end()) return;
        for (int u : it->second) {
          if (seen[size_t(u)] == t) continue;
          seen[size_t(u)] = t;
          const auto& a = box[t];
          const auto& b = box[size_t(u)];
          bool near = true;  // (margins for the rounding of the samples and of the angle tests)
          for (int c = 0; c < 3; ++c)
            near = near && a[size_t(c)] - reach <= b[size_t(c) + 3] && b[size_t(c)] <= a[size_t(c) + 3] + reach;
          if (near && normals[t] * normals[size_t(u)] < -0.49) facing[t] = facing[size_t(u)] = 1;
        }
      });
    return facing;
  }
  // Points on every boundary triangle that another faces within h (facing_within: no other triangle's samples
  // can be a wall sample's partner) at spacing about h / 3 (a barycentric lattice), each with the triangle's
  // outward unit normal.
  void surface_samples(double h, std::vector<std::array<double, 6>>& samples) const {
    const double s = h / 3;
    std::vector<Vec> normals;
    normals.reserve(tris_.size());
    for (size_t t = 0; t < tris_.size(); ++t) normals.push_back(unit_normal(int(t)));
    const std::vector<char> facing = facing_within(h, normals);
    for (size_t k = 0; k < tris_.size(); ++k) {
      if (!facing[k]) continue;
      const Tri& t = tris_[k];
      const Point &a = points_[size_t(t[0])], &b = points_[size_t(t[1])], &c = points_[size_t(t[2])];
      const Vec& n = normals[k];
      const double longest = std::sqrt(
          std::max({CGAL::squared_distance(a, b), CGAL::squared_distance(b, c), CGAL::squared_distance(c, a)}));
      const int m = std::max(1, int(std::ceil(longest / s)));
      for (int i = 0; i <= m; ++i)
        for (int j = 0; i + j <= m; ++j) {
          const Point p = a + (b - a) * (double(i) / m) + (c - a) * (double(j) / m);
          samples.push_back({p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
        }
    }
  }
  // Convex feature edges whose faces meet at under 60 degrees (a blade, a knife edge: outward normals more than
  // 120 degrees apart), where the wall samples find no partner within h / 3 of the edge (their 30-degree cones hold
  // no sample of the other face there): points along them every h / 10, each with the thickness h / 10 inside.
  // (A 4.6-degree blade was sized to its thickness only in patches, its edge left at the full size in between.)
  void acute_edges(double h, std::vector<double>& out) const {
    std::map<std::pair<int, int>, std::vector<int>> edge_tris;
    for (size_t t = 0; t < tris_.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::pair<int, int> e = std::minmax(tris_[t][size_t(k)], tris_[t][size_t((k + 1) % 3)]);
        if (feature_edges_.count(e)) edge_tris[e].push_back(int(t));
      }
    const double step = h / 10;
    for (const auto& [e, ts] : edge_tris) {
      if (ts.size() != 2) continue;
      const Vec n0 = unit_normal(ts[0]), n1 = unit_normal(ts[1]);
      const double cos_normals = n0 * n1;
      if (cos_normals > -0.5) continue;
      // convex: the third vertex of the second triangle behind the first's plane
      int third = -1;
      for (int v : tris_[size_t(ts[1])])
        if (v != e.first && v != e.second) third = v;
      if (!((points_[size_t(third)] - points_[size_t(e.first)]) * n0 < 0)) continue;
      const double material = std::acos(-std::clamp(cos_normals, -1.0, 1.0));  // the angle between the faces
      const double thickness = 2 * step * std::tan(material / 2);
      const Point &a = points_[size_t(e.first)], &b = points_[size_t(e.second)];
      const int pieces = std::max(1, int(std::ceil(std::sqrt(CGAL::squared_distance(a, b)) / step)));
      for (int i = 0; i <= pieces; ++i) {
        const Point p = a + (b - a) * (double(i) / pieces);
        out.insert(out.end(), {p.x(), p.y(), p.z(), thickness});
      }
    }
  }
  // The unit normal of boundary triangle t (outward: the surface is oriented so).
  Vec unit_normal(int t) const {
    const Tri& f = tris_[size_t(t)];
    const Vec n = CGAL::cross_product(points_[size_t(f[1])] - points_[size_t(f[0])],
                                      points_[size_t(f[2])] - points_[size_t(f[0])]);
    return n / std::sqrt(n.squared_length());
  }
  // Walls and plates thinner than h: at each surface sample, the nearest other sample whose direction from it is
  // within 30 degrees of its inward normal and of the other's outward normal (the opposite face; never a face
  // across a convex edge, nor across the outside).
  void wall_thicknesses(double h, std::vector<double>& out) const {
    std::vector<std::array<double, 6>> samples;
    surface_samples(h, samples);
    SampleGrid grid{{lo_[0], lo_[1], lo_[2]}, h, {}};
    for (size_t i = 0; i < samples.size(); ++i) grid.cells[grid.key(samples[i].data())].push_back(int(i));
    const double cos30 = std::sqrt(3.0) / 2;
    for (const auto& x : samples) {
      double best = h;
      grid.around(x.data(), [&](int j) {
        const auto& q = samples[size_t(j)];
        const double d[3] = {q[0] - x[0], q[1] - x[1], q[2] - x[2]};
        // cheap refusals first (a sample not behind this one's surface, or certainly farther than the best)
        if (d[0] * x[3] + d[1] * x[4] + d[2] * x[5] >= 0) return;
        const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (d2 > best * best * (1 + 1e-12)) return;
        const double len = std::sqrt(d2);
        if (!(len > 1e-9 * h) || len >= best) return;
        const double into = -(d[0] * x[3] + d[1] * x[4] + d[2] * x[5]) / len,
                     out_of = (d[0] * q[3] + d[1] * q[4] + d[2] * q[5]) / len;
        if (into > cos30 && out_of > cos30) best = len;
      });
      if (best < h) out.insert(out.end(), {x[0], x[1], x[2], best});
    }
  }

  // Each volume's ref: the physical volume of a Gmsh surface mesh that its triangles' physical surface bounds alone
  // (face_volumes), else its number; numbers throughout when two volumes would get one ref.
  void name_volumes(const std::map<int, std::vector<int>>& face_volumes) {
    volume_ref_.assign(size_t(volumes_) + 1, 0);
    for (int v = 1; v <= volumes_; ++v) volume_ref_[size_t(v)] = v;
    if (face_volumes.empty() || refs_.empty()) return;
    std::vector<int> tag(size_t(volumes_) + 1, 0);
    for (size_t t = 0; t < tris_.size(); ++t) {
      const auto it = face_volumes.find(refs_[t]);
      if (it != face_volumes.end() && it->second.size() == 1 && tag[size_t(volume_of_[t])] == 0)
        tag[size_t(volume_of_[t])] = it->second[0];
    }
    std::set<int> distinct(tag.begin() + 1, tag.end());
    if (distinct.count(0) || int(distinct.size()) != volumes_) return;
    volume_ref_ = tag;
  }

  // One inside test per volume when there are several (its boundary triangles and interfaces, facing out).
  void build_volume_tests() {
    for (int v = 1; v <= volumes_; ++v) {
      std::vector<Tri> faces;
      for (size_t t = 0; t < tris_.size(); ++t)
        if (volume_of_[t] == v) faces.push_back(tris_[t]);
      for (size_t t = 0; t < interfaces_.size(); ++t) {
        Tri f = interfaces_[t];
        if (interface_volumes_[t][0] == v) std::swap(f[1], f[2]);  // its front faced v: turned to face out of it
        if (interface_volumes_[t][0] == v || interface_volumes_[t][1] == v) faces.push_back(f);
      }
      volume_meshes_.push_back(
          std::make_unique<SM>(build_surface_mesh(points_, faces, name_ + " (volume " + std::to_string(v) + ")")));
      volume_sides_.push_back(std::make_unique<Side>(*volume_meshes_.back(), K()));
    }
  }

  detail::SurfaceGrid grid_;
  std::vector<int> patch_ref_;
  std::vector<std::unique_ptr<SM>> volume_meshes_;
  std::vector<std::unique_ptr<Side>> volume_sides_;
  double volume_ = 0, area_ = 0, tol_ = 0;
  bool convex_ = false;
  std::array<double, 3> lo_{}, hi_{};
  SM sm_;
  Tree tree_;
  Side side_;
  std::vector<int> corners_;                       // sorted vertex indices (detected features)
  std::vector<std::vector<int>> chains_;           // feature polylines (vertex indices; detected features)
  std::vector<double> corner_points_;              // flat x y z
  std::vector<std::vector<double>> curve_points_;  // feature polylines, flat x y z
  FeatureCurves curves_;
  std::set<std::pair<int, int>> feature_edges_;  // mesh edges (a < b) along the features
  std::vector<int> patch_of_tri_;
  std::vector<std::unique_ptr<Tree>> patch_trees_;
  std::vector<InterfacePatch> interface_patches_;
  Triangles interface_triangles_;
  std::vector<int> interface_patch_of_;  // per interface triangle: its patch
  std::unique_ptr<TriangleTree> interface_tree_;
  double interface_area_ = 0;
};

}  // namespace

std::unique_ptr<Domain> make_surface_domain(const Mesh& mesh, const std::string& name, int index_base,
                                            const FeatureOptions& features) {
  return std::make_unique<SurfaceDomain>(prepare(mesh, name, index_base), name, features);
}

std::unique_ptr<Domain> make_mesh_domain(const std::string& path, const FeatureOptions& features) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const int base = ext == ".obj" || ext == ".mesh" ? 1 : 0;
  const Mesh mesh = read_mesh(path);
  if (mesh.num_simplices() == 0) throw GeometryError(path + ": no triangles: a domain needs a closed surface");
  if (mesh.ambient_dim == 3) return make_surface_domain(mesh, path, base, features);
  if (mesh.dim != 2) throw GeometryError(path + ": unsupported mesh for a domain");
  // a planar triangle mesh: the polygon bounded by its boundary edges
  std::map<std::pair<int, int>, int> edges;
  for (int t = 0; t < mesh.num_simplices(); ++t)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(mesh.simplex(t)[k], mesh.simplex(t)[(k + 1) % 3])];
  std::vector<int> segments;
  for (const auto& [e, count] : edges) {
    if (count > 2)
      throw GeometryError(path + ": non-manifold edge between vertices " + std::to_string(e.first + base) + " and " +
                          std::to_string(e.second + base) + ": it is in " + std::to_string(count) + " triangles");
    if (count == 1) segments.insert(segments.end(), {e.first, e.second});
  }
  const LoopAssembly la = assemble_loops(mesh.num_vertices(), segments, true);
  if (!la.ok())
    throw GeometryError(path + ": boundary vertex " + std::to_string(la.bad_point + base) + " is on " +
                        std::to_string(la.bad_degree) + " boundary edges: the boundary does not form simple loops");
  std::vector<std::vector<double>> loops;
  for (const auto& loop : la.loops) {
    std::vector<double> flat;
    for (int v : loop) flat.insert(flat.end(), {mesh.point(v)[0], mesh.point(v)[1]});
    loops.push_back(std::move(flat));
  }
  return make_polygon_domain(std::move(loops), path);
}

}  // namespace hot
