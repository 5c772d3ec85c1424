// The meshing job's check of its own output (hot/core/domain.hpp: mesh_misfit).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"
#include "hot/core/predicates.hpp"

namespace hot {

namespace {

// A gap of the domain below this fraction of the median edge length is one the mesh cannot resolve.
constexpr double kResolvedGap = 0.25;

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[300];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

// The facets of the mesh's boundary: the faces (d vertices each, sorted; -1 pads a 2D edge) in one simplex only.
std::vector<std::array<int, 3>> boundary_facets(const Mesh& mesh) {
  const int d = mesh.dim, s = d + 1;
  std::vector<std::array<int, 3>> faces;
  faces.reserve(size_t(mesh.num_simplices()) * size_t(s));
  for (int t = 0; t < mesh.num_simplices(); ++t)
    for (int skip = 0; skip < s; ++skip) {
      std::array<int, 3> f = {-1, -1, -1};
      int k = 0;
      for (int a = 0; a < s; ++a)
        if (a != skip) f[size_t(k++)] = mesh.simplex(t)[a];
      // sorted by hand: std::sort on the array's first d entries trips GCC 12's -Warray-bounds
      if (f[0] > f[1]) std::swap(f[0], f[1]);
      if (d == 3 && f[1] > f[2]) std::swap(f[1], f[2]);
      if (d == 3 && f[0] > f[1]) std::swap(f[0], f[1]);
      faces.push_back(f);
    }
  std::sort(faces.begin(), faces.end());
  std::vector<std::array<int, 3>> once;
  for (size_t k = 0; k < faces.size();) {
    size_t e = k + 1;
    while (e < faces.size() && faces[e] == faces[k]) ++e;
    if (e - k == 1) once.push_back(faces[k]);
    k = e;
  }
  return once;
}

}  // namespace

std::string mesh_misfit(const Domain& domain, const Mesh& mesh, bool no_hidden) {
  const int d = domain.dim(), s = d + 1;
  if (mesh.dim != d || mesh.ambient_dim != d) return "the mesh is not of the domain's dimension";
  if (mesh.num_simplices() == 0) return "the mesh has no simplex";
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  const double near = std::sqrt(coincidence_bound2(lo, hi, d));
  const auto on_boundary = [&](const double* p) {
    double q[3];
    domain.project_to_boundary(p, q);
    return squared_distance(p, q, d) <= 4 * near * near;
  };
  double measure = 0;
  std::vector<char> used(size_t(mesh.num_vertices()), 0);
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    double pts[12], c[3] = {0, 0, 0};
    for (int a = 0; a < s; ++a) {
      used[size_t(mesh.simplex(t)[a])] = 1;
      std::copy_n(mesh.point(mesh.simplex(t)[a]), d, pts + a * d);
      for (int k = 0; k < d; ++k) c[k] += pts[a * d + k] / s;
    }
    const double v = std::abs(signed_volume(d, pts));
    if (!(v > 0) || !std::isfinite(v)) return "simplex " + std::to_string(t) + " has measure " + format("%g", v);
    if (!domain.contains(c) && !on_boundary(c))
      return "simplex " + std::to_string(t) + " lies outside the domain (its centroid " +
             format(d == 2 ? "(%.17g, %.17g)" : "(%.17g, %.17g, %.17g)", c[0], c[1], c[2]) + ")";
    measure += v;
  }
  if (no_hidden)
    for (int i = 0; i < mesh.num_vertices(); ++i)
      if (!used[size_t(i)]) return "vertex " + std::to_string(i) + " is in no simplex (hidden)";
  // what the boundary's facets may leave out of the domain or add to it
  double allowed = 1e-9 * domain.volume();
  for (const std::array<int, 3>& f : boundary_facets(mesh)) {
    double pts[9], c[3] = {0, 0, 0}, q[3];
    for (int a = 0; a < d; ++a) {
      std::copy_n(mesh.point(f[size_t(a)]), d, pts + a * d);
      for (int k = 0; k < d; ++k) c[k] += pts[a * d + k] / d;
    }
    domain.project_to_boundary(c, q);
    const double off = std::sqrt(squared_distance(c, q, d));
    double longest = 0;
    for (int a = 0; a < d; ++a)
      for (int b = a + 1; b < d; ++b) longest = std::max(longest, squared_distance(pts + a * d, pts + b * d, d));
    // a chord of a curved boundary, or a facet across a cut corner, is nearer the boundary than its longest edge;
    // a facet further off bounds a hole
    if (off > std::sqrt(longest) + 2 * near)
      return "the mesh's boundary has a facet " + format("%.3g", off) +
             " from the domain's boundary, more than its longest edge (a hole in the mesh), at " +
             format(d == 2 ? "(%.17g, %.17g)" : "(%.17g, %.17g, %.17g)", c[0], c[1], c[2]);
    allowed += simplex_volume(d, d - 1, pts) * 2 * off;
  }
  if (std::abs(measure - domain.volume()) > allowed)
    return format(d == 2 ? "the mesh's area %.17g is not the domain's %.17g (within %.3g)"
                         : "the mesh's volume %.17g is not the domain's %.17g (within %.3g)",
                  measure, domain.volume(), allowed);
  return {};
}

void check_mesh_fits(const Domain& domain, const Mesh& mesh, bool no_hidden) {
  const std::string why = mesh_misfit(domain, mesh, no_hidden);
  if (why.empty()) return;
  // A gap of the domain much narrower than the mesh's edges (a hole or a spike nearly touching the boundary)
  // is what the mesh could not resolve: said so, with what would resolve it.
  std::vector<double> lengths;
  for (const auto& [i, j] : mesh_edges(mesh))
    lengths.push_back(std::sqrt(squared_distance(mesh.point(i), mesh.point(j), mesh.ambient_dim)));
  std::string between;
  if (!lengths.empty()) {
    std::nth_element(lengths.begin(), lengths.begin() + long(lengths.size() / 2), lengths.end());
    const double h = lengths[lengths.size() / 2];
    const double gap = domain.narrowest_gap(kResolvedGap * h, &between);
    if (gap < kResolvedGap * h)
      throw GeometryError(
          "the mesh made of " + domain.name() + " failed its check: " + why + ". The domain narrows to " +
          format("%.3g", gap) + " between " + between + ", " + format("%.2g", gap / h) +
          " of the mesh's median edge length " + format("%.3g", h) +
          ": too narrow to mesh at this vertex count (more vertices, or a --size field finer there, would "
          "resolve it; a gap below about 1e-8 of the domain's size cannot be meshed in double precision)");
  }
  throw Error("the mesh made of " + domain.name() + " failed its check: " + why +
              " (a bug: please report it with the command)");
}

}  // namespace hot
