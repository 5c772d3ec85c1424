// hot_mesh3: CGAL Mesh_3 tetrahedral meshes of the unit ball, of the cube [-1,1]^3 or of the inside of a closed
// OFF surface, optionally with its sharp edges protected (Polyhedral_mesh_domain_with_features_3), or of a
// polyhedral complex (several subdomains: Polyhedral_complex_mesh_domain_3), optionally optimised by CGAL's
// lloyd_optimize_mesh_3, odt_optimize_mesh_3, perturb_mesh_3, exude_mesh_3.
// The baselines users have today, kept in their own target (a Mesh_3 translation unit compiles slowly).
//
//   hot_mesh3 [--domain ball|box|FILE.off|PATCHES] [--complex] [--size H] [--features] [--feature-angle DEG]
//             [--edge-size-ratio R] [--optimize none|lloyd|odt|odt+exude|lloyd+exude|exude] [--iterations N]
//             [--seed S] -o OUT.mesh
// --features (box or OFF): detect_features(DEG) (default 60, CGAL's default) on the polyhedron and protect the
// feature polylines with protecting balls, criteria edge_size = R H (R default 1; CGAL's
// mesh_polyhedral_domain_with_features.cpp uses R = 0.5): every feature edge of the surface is then a chain of
// mesh edges, every corner a mesh vertex. --iterations 0 is CGAL's default: no limit (until convergence).
// --complex: --domain is a list of patches, one line "FILE.off FIRST SECOND" each (FILE relative to the list's
// folder, '#' starts a comment): open or closed triangle surfaces, FIRST the subdomain behind the triangles'
// normals, SECOND the one in front, 0 outside (CGAL's mesh_polyhedral_complex.cpp); detect_features(DEG) then
// protects the sharp edges and the patches' borders (always on: --features is implied). Tetrahedra are written
// with their subdomain as ref.
// Writes OUT.mesh (Medit, vertices of the complex only; with --features also the feature Edges, ref = the
// polyline, and the Corners) and OUT.sol (the regular triangulation's weights: the protecting balls' squared
// radii, non-zero also after exude/perturb). Prints one JSON line: {"vertices":..,"tetrahedra":..,
// "seconds_mesh":..,"seconds_optimize":..,"features":..}, with --features also "feature_polylines",
// "feature_corners" (of the domain), "feature_edges" (of the complex), "feature_edges_lost" (complex edges that
// are no edge of the output mesh after optimisation), "protecting_balls" (weighted vertices) and
// "vertices_in_protecting_balls" (unweighted vertices strictly inside another vertex's protecting ball); always
// "subdomains" and "surface_patches" (distinct indices of the complex's tetrahedra and boundary facets).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Polyhedral_complex_mesh_domain_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Random.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using FT = K::FT;
using Point = K::Point_3;

// Counts what an output iterator receives (the domain's get_curves / get_corners).
struct Counter {
  std::size_t* n;
  using iterator_category = std::output_iterator_tag;
  using value_type = void;
  using difference_type = std::ptrdiff_t;
  using pointer = void;
  using reference = void;
  Counter& operator*() { return *this; }
  Counter& operator++() { return *this; }
  Counter operator++(int) { return *this; }
  template <class T>
  Counter& operator=(const T&) {
    ++*n;
    return *this;
  }
};

template <class Domain>
constexpr bool has_features = CGAL::Mesh_3::internal::Has_features<Domain>::value;

// CGAL's refinement with the criteria of its examples (features: protecting balls of edge_ratio * size), then
// the optimiser; the seconds of each.
template <class C3t3, class Domain>
C3t3 mesh_and_optimize(const Domain& domain, double size, double edge_ratio, const std::string& optimize,
                       int iterations, double seconds[2]) {
  using Criteria = CGAL::Mesh_criteria_3<typename C3t3::Triangulation>;
  namespace p = CGAL::parameters;
  const auto t0 = std::chrono::steady_clock::now();
  C3t3 c3t3 = [&] {
    if constexpr (has_features<Domain>) {
      const Criteria criteria(p::edge_size = edge_ratio * size, p::facet_angle = 25, p::facet_size = size,
                              p::facet_distance = size / 10, p::cell_radius_edge_ratio = 3, p::cell_size = size);
      return CGAL::make_mesh_3<C3t3>(domain, criteria, p::features(domain), p::no_perturb(), p::no_exude());
    } else {
      const Criteria criteria(p::facet_angle = 25, p::facet_size = size, p::facet_distance = size / 10,
                              p::cell_radius_edge_ratio = 3, p::cell_size = size);
      return CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(), p::no_exude());
    }
  }();
  const auto t1 = std::chrono::steady_clock::now();
  if (optimize == "lloyd" || optimize == "lloyd+exude")
    CGAL::lloyd_optimize_mesh_3(c3t3, domain, p::max_iteration_number = iterations);
  if (optimize == "odt" || optimize == "odt+exude")
    CGAL::odt_optimize_mesh_3(c3t3, domain, p::max_iteration_number = iterations);
  if (optimize == "exude" || optimize == "odt+exude" || optimize == "lloyd+exude") CGAL::exude_mesh_3(c3t3);
  const auto t2 = std::chrono::steady_clock::now();
  seconds[0] = std::chrono::duration<double>(t1 - t0).count();
  seconds[1] = std::chrono::duration<double>(t2 - t1).count();
  return c3t3;
}

// The output mesh's vertices (numbered in the order the complex's cells meet them) and, with features, the
// complex's feature edges that are edges of the mesh (an optimiser moving vertices may flip an edge between two
// protecting balls away: the complex still lists it, the triangulation has it no more), its corners, the
// protecting balls and the unweighted vertices strictly inside one (ODT and Lloyd do not check the balls:
// CGAL's Mesh_global_optimizer has that test commented out).
template <class C3t3>
struct Output {
  using Vh = typename C3t3::Triangulation::Vertex_handle;
  std::map<Vh, int> id;
  std::vector<Vh> verts;
  std::vector<std::pair<std::pair<int, int>, int>> feature_edges;
  std::vector<int> corners;
  std::size_t in_balls = 0, balls = 0;

  explicit Output(const C3t3& c3t3) {
    for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
      for (int i = 0; i < 4; ++i)
        if (id.emplace(c->vertex(i), int(verts.size())).second) verts.push_back(c->vertex(i));
  }
  void add_features(const C3t3& c3t3) {
    std::set<std::pair<int, int>> mesh_edges;
    for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) mesh_edges.emplace(std::minmax(id[c->vertex(i)], id[c->vertex(j)]));
    for (auto e = c3t3.edges_in_complex_begin(); e != c3t3.edges_in_complex_end(); ++e) {
      const Vh a = e->first->vertex(e->second), b = e->first->vertex(e->third);
      const auto ia = id.find(a), ib = id.find(b);
      if (ia == id.end() || ib == id.end()) continue;
      const auto ab = std::minmax(ia->second, ib->second);
      if (mesh_edges.count(ab)) feature_edges.push_back({ab, int(c3t3.curve_index(*e))});
    }
    for (auto v = c3t3.vertices_in_complex_begin(); v != c3t3.vertices_in_complex_end(); ++v) {
      const auto iv = id.find(v);
      if (iv != id.end()) corners.push_back(iv->second);
    }
    const auto& tr = c3t3.triangulation();
    std::vector<typename C3t3::Triangulation::Weighted_point> wp;
    for (const Vh& v : verts)
      if (tr.point(v).weight() > 0) wp.push_back(tr.point(v));
    balls = wp.size();
    for (const Vh& v : verts) {
      const auto q = tr.point(v);
      if (q.weight() > 0) continue;
      for (const auto& b : wp)
        if (CGAL::squared_distance(q.point(), b.point()) < b.weight()) {
          ++in_balls;
          break;
        }
    }
  }
};

// Medit output with the triangulation's weights in a sibling .sol (exude_mesh_3 and perturbation change the
// weights of CGAL's regular triangulation, and the protecting balls of features are weighted vertices: without
// them the mesh would be judged as if unweighted).
template <class C3t3>
bool write_medit(const C3t3& c3t3, Output<C3t3>& o, const std::string& out) {
  std::ofstream file(out);
  const std::string sol =
      out.substr(0, out.size() - (out.size() > 5 && out.substr(out.size() - 5) == ".mesh" ? 5 : 0)) + ".sol";
  std::ofstream solf(sol);
  if (!file || !solf) {
    std::cerr << "hot_mesh3: cannot write " << out << " / " << sol << "\n";
    return false;
  }
  const auto& tr = c3t3.triangulation();
  file.precision(17);
  solf.precision(17);
  file << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << o.verts.size() << "\n";
  solf << "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n" << o.verts.size() << "\n1 1\n";
  for (const auto& v : o.verts) {
    const auto q = tr.point(v);
    file << q.x() << " " << q.y() << " " << q.z() << " 1\n";
    solf << q.weight() << "\n";
  }
  if (!o.feature_edges.empty()) {
    file << "Edges\n" << o.feature_edges.size() << "\n";
    for (const auto& [e, curve] : o.feature_edges) file << e.first + 1 << " " << e.second + 1 << " " << curve << "\n";
  }
  if (!o.corners.empty()) {
    file << "Corners\n" << o.corners.size() << "\n";
    for (int v : o.corners) file << v + 1 << "\n";
  }
  file << "Tetrahedra\n" << c3t3.number_of_cells_in_complex() << "\n";
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    file << o.id[c->vertex(0)] + 1 << " " << o.id[c->vertex(1)] + 1 << " " << o.id[c->vertex(2)] + 1 << " "
         << o.id[c->vertex(3)] + 1 << " " << c3t3.subdomain_index(c) << "\n";
  file << "End\n";
  solf << "End\n";
  return true;
}

// The JSON line on standard output.
template <class C3t3, class Domain>
void print_report(const C3t3& c3t3, const Domain& domain, const Output<C3t3>& o, const double seconds[2]) {
  constexpr bool features = has_features<Domain>;
  std::set<int> subdomains;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    subdomains.insert(int(c3t3.subdomain_index(c)));
  std::set<typename C3t3::Surface_patch_index> patches;
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f)
    patches.insert(c3t3.surface_patch_index(*f));
  std::printf(
      "{\"vertices\": %zu, \"tetrahedra\": %zu, \"seconds_mesh\": %.3f, \"seconds_optimize\": %.3f, "
      "\"features\": %s, \"subdomains\": %zu, \"surface_patches\": %zu",
      o.verts.size(), size_t(c3t3.number_of_cells_in_complex()), seconds[0], seconds[1], features ? "true" : "false",
      subdomains.size(), patches.size());
  if constexpr (features) {
    std::size_t polylines = 0, domain_corners = 0;
    domain.get_curves(Counter{&polylines});
    domain.get_corners(Counter{&domain_corners});
    std::printf(
        ", \"feature_polylines\": %zu, \"feature_corners\": %zu, \"feature_edges\": %zu, "
        "\"feature_edges_lost\": %zu, \"protecting_balls\": %zu, \"vertices_in_protecting_balls\": %zu",
        polylines, domain_corners, size_t(c3t3.number_of_edges_in_complex()),
        size_t(c3t3.number_of_edges_in_complex()) - o.feature_edges.size(), o.balls, o.in_balls);
  }
  std::printf("}\n");
}

template <class Domain>
int run(const Domain& domain, double size, double edge_ratio, const std::string& optimize, int iterations,
        const std::string& out) {
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  double seconds[2];
  const C3t3 c3t3 = mesh_and_optimize<C3t3>(domain, size, edge_ratio, optimize, iterations, seconds);
  Output<C3t3> o(c3t3);
  if constexpr (has_features<Domain>) o.add_features(c3t3);
  if (!write_medit(c3t3, o, out)) return 1;
  print_report(c3t3, domain, o, seconds);
  return 0;
}

FT unit_sphere(const Point& p) { return CGAL::squared_distance(p, Point(CGAL::ORIGIN)) - 1; }

// The cube [-1,1]^3: 8 vertices (vertex i at (+-1, +-1, +-1), bit 0 = x, bit 1 = y, bit 2 = z), 12 triangles
// oriented outwards (two per face, split along a diagonal: flat, so no feature at 60 degrees).
void box_soup(std::vector<Point>& points, std::vector<std::vector<std::size_t>>& polygons) {
  for (int i = 0; i < 8; ++i) points.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  const std::size_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    polygons.push_back({q[0], q[1], q[2]});
    polygons.push_back({q[0], q[2], q[3]});
  }
}

template <class Polyhedron>
bool make_polyhedron(const std::string& domain, Polyhedron& poly) {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (domain == "box")
    box_soup(points, polygons);
  else if (!CGAL::IO::read_polygon_soup(domain, points, polygons)) {
    std::cerr << "hot_mesh3: cannot read " << domain << "\n";
    return false;
  }
  CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons);
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, poly);
  return true;
}

// The patches of a polyhedral complex: "FILE.off FIRST SECOND" per line. A patch's orientation is what tells
// FIRST from SECOND: it is read as it is (no orient_polygon_soup, which may flip a whole patch).
template <class Polyhedron>
bool read_complex(const std::string& list, std::vector<Polyhedron>& patches, std::vector<std::pair<int, int>>& sides) {
  std::ifstream in(list);
  if (!in) {
    std::cerr << "hot_mesh3: cannot read " << list << "\n";
    return false;
  }
  const std::filesystem::path dir = std::filesystem::path(list).parent_path();
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string file;
    int first = 0, second = 0;
    if (!(words >> file)) continue;
    if (!(words >> first >> second) || first < 0 || second < 0 || first == second) {
      std::cerr << "hot_mesh3: " << list << ":" << lineno
                << ": expected FILE.off FIRST SECOND (two different subdomain indices >= 0)\n";
      return false;
    }
    const std::string path = std::filesystem::path(file).is_absolute() ? file : (dir / file).string();
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    Polyhedron poly;
    if (!CGAL::IO::read_polygon_soup(path, points, polygons) ||
        !CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons)) {
      std::cerr << "hot_mesh3: " << list << ":" << lineno << ": cannot read " << path
                << " as an oriented triangle surface\n";
      return false;
    }
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, poly);
    patches.push_back(std::move(poly));
    sides.emplace_back(first, second);
  }
  if (patches.empty()) {
    std::cerr << "hot_mesh3: " << list << ": no patches\n";
    return false;
  }
  return true;
}
}  // namespace

struct Args {
  std::string domain = "ball", optimize = "none", out = "out.mesh";
  double size = 0.1, feature_angle = 60, edge_ratio = 1;
  int iterations = 100;
  unsigned seed = 1;
  bool features = false, complex = false;
};

// The command line; -1: go on, else the exit code (usage printed).
int parse_args(int argc, char** argv, Args& r) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "hot_mesh3: " << a << " needs a value\n";
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--domain")
      r.domain = next();
    else if (a == "--size")
      r.size = std::stod(next());
    else if (a == "--features")
      r.features = true;
    else if (a == "--complex")
      r.complex = true;
    else if (a == "--edge-size-ratio")
      r.edge_ratio = std::stod(next());
    else if (a == "--feature-angle")
      r.feature_angle = std::stod(next());
    else if (a == "--optimize")
      r.optimize = next();
    else if (a == "--iterations")
      r.iterations = std::stoi(next());
    else if (a == "--seed")
      r.seed = unsigned(std::stoul(next()));
    else if (a == "-o")
      r.out = next();
    else {
      std::printf(
          "usage: hot_mesh3 [--domain ball|box|FILE.off|PATCHES] [--complex] [--size H] [--features]\n"
          "                 [--feature-angle DEG] [--edge-size-ratio R]\n"
          "                 [--optimize none|lloyd|odt|exude|odt+exude|lloyd+exude]\n"
          "                 [--iterations N (0: no limit)] [--seed S] -o OUT.mesh\n");
      return a == "--help" ? 0 : 1;
    }
  }
  return -1;
}

int main(int argc, char** argv) {
  Args args;
  if (const int code = parse_args(argc, argv, args); code >= 0) return code;
  const auto& [domain, optimize, out, size, feature_angle, edge_ratio, iterations, seed, features, complex] = args;
  CGAL::get_default_random() = CGAL::Random(seed);
  if (domain == "ball") {
    if (features) {
      std::cerr << "hot_mesh3: the ball has no features (--features needs box or FILE.off)\n";
      return 1;
    }
    using Domain = CGAL::Labeled_mesh_domain_3<K>;
    const Domain d = Domain::create_implicit_mesh_domain(unit_sphere, K::Sphere_3(CGAL::ORIGIN, 4.0),
                                                         CGAL::parameters::relative_error_bound = 1e-6);
    return run(d, size, edge_ratio, optimize, iterations, out);
  }
  if (complex) {
    using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
    using Domain = CGAL::Polyhedral_complex_mesh_domain_3<K, Polyhedron>;
    std::vector<Polyhedron> patches;
    std::vector<std::pair<int, int>> sides;
    if (!read_complex(domain, patches, sides)) return 1;
    Domain d(patches.begin(), patches.end(), sides.begin(), sides.end());
    d.detect_features(feature_angle);  // the patches' borders too
    return run(d, size, edge_ratio, optimize, iterations, out);
  }
  if (features) {
    using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
    using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<K, Polyhedron>;
    Polyhedron poly;
    if (!make_polyhedron(domain, poly)) return 1;
    Domain d(poly);
    d.detect_features(feature_angle);
    return run(d, size, edge_ratio, optimize, iterations, out);
  }
  using Polyhedron = CGAL::Polyhedron_3<K>;
  using Domain = CGAL::Polyhedral_mesh_domain_3<Polyhedron, K>;
  Polyhedron poly;
  if (!make_polyhedron(domain, poly)) return 1;
  const Domain d(poly);
  return run(d, size, edge_ratio, optimize, iterations, out);
}
