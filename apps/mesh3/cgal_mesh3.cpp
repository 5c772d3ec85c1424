// hot_mesh3: CGAL Mesh_3 tetrahedral meshes of the unit ball or of the inside of a closed OFF surface,
// optionally optimised by CGAL's lloyd_optimize_mesh_3, odt_optimize_mesh_3, perturb_mesh_3, exude_mesh_3.
// The baselines users have today, kept in their own target (a Mesh_3 translation unit compiles slowly).
//
//   hot_mesh3 [--domain ball|FILE.off] [--size H] [--optimize none|lloyd|odt|odt+exude|lloyd+exude|exude]
//             [--iterations N] [--seed S] -o OUT.mesh
// Writes OUT.mesh (Medit, vertices of the complex only) and OUT.sol (the regular triangulation's weights:
// non-zero after exude/perturb). Prints one JSON line: {"vertices":..,"tetrahedra":..,"seconds_mesh":..,"seconds_optimize":..}.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Random.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>
#include <iostream>
#include <string>

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using FT = K::FT;
using Point = K::Point_3;

template <class Domain>
int run(const Domain& domain, double size, const std::string& optimize, int iterations, const std::string& out) {
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  namespace p = CGAL::parameters;
  Criteria criteria(p::facet_angle = 25, p::facet_size = size, p::facet_distance = size / 10,
                    p::cell_radius_edge_ratio = 3, p::cell_size = size);
  const auto t0 = std::chrono::steady_clock::now();
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(), p::no_exude());
  const auto t1 = std::chrono::steady_clock::now();
  if (optimize == "lloyd" || optimize == "lloyd+exude")
    CGAL::lloyd_optimize_mesh_3(c3t3, domain, p::max_iteration_number = iterations);
  if (optimize == "odt" || optimize == "odt+exude")
    CGAL::odt_optimize_mesh_3(c3t3, domain, p::max_iteration_number = iterations);
  if (optimize == "exude" || optimize == "odt+exude" || optimize == "lloyd+exude") CGAL::exude_mesh_3(c3t3);
  const auto t2 = std::chrono::steady_clock::now();
  // Medit output with the triangulation's weights in a sibling .sol (exude_mesh_3 and perturbation change the
  // weights of CGAL's regular triangulation: without them the mesh would be judged as if unweighted).
  const auto& tr = c3t3.triangulation();
  using Vh = typename Tr::Vertex_handle;
  std::map<Vh, int> id;
  std::vector<Vh> verts;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    for (int i = 0; i < 4; ++i)
      if (id.emplace(c->vertex(i), int(verts.size())).second) verts.push_back(c->vertex(i));
  std::ofstream file(out);
  const std::string sol = out.substr(0, out.size() - (out.size() > 5 && out.substr(out.size() - 5) == ".mesh" ? 5 : 0)) + ".sol";
  std::ofstream solf(sol);
  if (!file || !solf) {
    std::cerr << "hot_mesh3: cannot write " << out << " / " << sol << "\n";
    return 1;
  }
  file.precision(17);
  solf.precision(17);
  file << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << verts.size() << "\n";
  solf << "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n" << verts.size() << "\n1 1\n";
  bool weighted = false;
  for (const Vh& v : verts) {
    const auto p = tr.point(v);
    file << p.x() << " " << p.y() << " " << p.z() << " 1\n";
    solf << p.weight() << "\n";
    weighted = weighted || p.weight() != 0;
  }
  file << "Tetrahedra\n" << c3t3.number_of_cells_in_complex() << "\n";
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    file << id[c->vertex(0)] + 1 << " " << id[c->vertex(1)] + 1 << " " << id[c->vertex(2)] + 1 << " "
         << id[c->vertex(3)] + 1 << " " << c3t3.subdomain_index(c) << "\n";
  file << "End\n";
  solf << "End\n";
  (void)weighted;
  std::printf("{\"vertices\": %zu, \"tetrahedra\": %zu, \"seconds_mesh\": %.3f, \"seconds_optimize\": %.3f}\n",
              verts.size(), size_t(c3t3.number_of_cells_in_complex()),
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
  return 0;
}

FT unit_sphere(const Point& p) { return CGAL::squared_distance(p, Point(CGAL::ORIGIN)) - 1; }
}  // namespace

int main(int argc, char** argv) {
  std::string domain = "ball", optimize = "none", out = "out.mesh";
  double size = 0.1;
  int iterations = 100;
  unsigned seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "hot_mesh3: " << a << " needs a value\n";
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--domain") domain = next();
    else if (a == "--size") size = std::stod(next());
    else if (a == "--optimize") optimize = next();
    else if (a == "--iterations") iterations = std::stoi(next());
    else if (a == "--seed") seed = unsigned(std::stoul(next()));
    else if (a == "-o") out = next();
    else {
      std::printf("usage: hot_mesh3 [--domain ball|FILE.off] [--size H] [--optimize none|lloyd|odt|exude|odt+exude|lloyd+exude]\n"
                  "                 [--iterations N] [--seed S] -o OUT.mesh\n");
      return a == "--help" ? 0 : 1;
    }
  }
  CGAL::get_default_random() = CGAL::Random(seed);
  if (domain == "ball") {
    using Domain = CGAL::Labeled_mesh_domain_3<K>;
    const Domain d = Domain::create_implicit_mesh_domain(unit_sphere, K::Sphere_3(CGAL::ORIGIN, 4.0),
                                                         CGAL::parameters::relative_error_bound = 1e-6);
    return run(d, size, optimize, iterations, out);
  }
  using Polyhedron = CGAL::Polyhedron_3<K>;
  using Domain = CGAL::Polyhedral_mesh_domain_3<Polyhedron, K>;
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(domain, points, polygons)) {
    std::cerr << "hot_mesh3: cannot read " << domain << "\n";
    return 1;
  }
  CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons);
  Polyhedron poly;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, poly);
  const Domain d(poly);
  return run(d, size, optimize, iterations, out);
}
