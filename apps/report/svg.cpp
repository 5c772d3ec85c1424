#include "report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "hot/core/predicates.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"

namespace hot {

std::string mesh_svg(const Mesh& mesh, const std::vector<int>& neighbors_in, const SvgOptions& opt) {
  if (mesh.dim != 2 || mesh.ambient_dim != 2) throw Error("SVG pictures are for planar triangle meshes");
  std::vector<int> neighbors = neighbors_in;
  if (neighbors.empty()) neighbors = build_complex(mesh).neighbors;
  const int m = mesh.num_simplices(), n = mesh.num_vertices();
  const std::vector<double> cc = weighted_circumcenters(mesh);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  std::vector<char> used(size_t(n), 0);
  for (int v : mesh.simplices) used[size_t(v)] = 1;
  for (int i = 0; i < n; ++i)
    if (used[size_t(i)])
      for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], mesh.point(i)[c]), hi[c] = std::max(hi[c], mesh.point(i)[c]);
  const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]), margin = 0.04 * span;
  const double scale = opt.size_px / (span + 2 * margin);
  const double width = (hi[0] - lo[0] + 2 * margin) * scale, height = (hi[1] - lo[1] + 2 * margin) * scale;
  auto X = [&](double x) { return (x - lo[0] + margin) * scale; };
  auto Y = [&](double y) { return (hi[1] - y + margin) * scale; };
  std::ostringstream out;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.2f %.2f\">\n",
                width, height + (opt.title.empty() ? 0 : 28), width, height + (opt.title.empty() ? 0 : 28));
  out << buf << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const double lw = std::max(0.4, 0.0025 * opt.size_px / std::sqrt(std::max(1, m) / 100.0));
  // outcentred triangles
  const Complex cx = build_complex(mesh);
  const PrimalDual g = primal_dual_geometry(mesh, cx);
  int outcentered = 0;
  out << "<g fill=\"#f6b3b3\" stroke=\"none\">\n";
  for (int t = 0; t < m; ++t) {
    const double* b = g.circumcenter_barycentric.data() + 3 * size_t(t);
    if (!is_outcentered(b, 3)) continue;
    ++outcentered;
    const int* v = mesh.simplex(t);
    std::snprintf(buf, sizeof buf, "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f\"/>\n", X(mesh.point(v[0])[0]),
                  Y(mesh.point(v[0])[1]), X(mesh.point(v[1])[0]), Y(mesh.point(v[1])[1]), X(mesh.point(v[2])[0]),
                  Y(mesh.point(v[2])[1]));
    out << buf;
  }
  out << "</g>\n";
  // primal edges
  std::snprintf(buf, sizeof buf, "<g stroke=\"#444\" stroke-width=\"%.2f\" fill=\"none\">\n", lw);
  out << buf;
  for (int e = 0; e < cx.count(1); ++e) {
    const double* a = mesh.point(cx.cells[1][2 * size_t(e)]);
    const double* b = mesh.point(cx.cells[1][2 * size_t(e) + 1]);
    std::snprintf(buf, sizeof buf, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", X(a[0]), Y(a[1]), X(b[0]), Y(b[1]));
    out << buf;
  }
  out << "</g>\n";
  if (!opt.curves.empty()) {
    std::snprintf(buf, sizeof buf, "<g stroke=\"#e07b00\" stroke-width=\"%.2f\" fill=\"none\" stroke-linejoin=\"round\">\n", 3 * lw);
    out << buf;
    for (const auto& c : opt.curves) {
      out << "<polyline points=\"";
      for (size_t k = 0; k + 1 < c.size(); k += 2) {
        std::snprintf(buf, sizeof buf, "%s%.2f,%.2f", k ? " " : "", X(c[k]), Y(c[k + 1]));
        out << buf;
      }
      out << "\"/>\n";
    }
    out << "</g>\n";
  }
  if (opt.power_diagram) {
    std::snprintf(buf, sizeof buf, "<g stroke=\"#1f6fd1\" stroke-width=\"%.2f\" fill=\"none\">\n", 1.2 * lw);
    out << buf;
    for (int t = 0; t < m; ++t)
      for (int a = 0; a < 3; ++a) {
        const int nb = neighbors[3 * size_t(t) + size_t(a)];
        const double* c0 = cc.data() + 2 * size_t(t);
        double c1[2];
        if (nb >= 0) {
          if (nb < t) continue;
          c1[0] = cc[2 * size_t(nb)], c1[1] = cc[2 * size_t(nb) + 1];
        } else {
          // boundary: close the dual edge at the circumcentre of the facet (projection of c_T onto it)
          const int* v = mesh.simplex(t);
          const double* p = mesh.point(v[(a + 1) % 3]);
          const double* q = mesh.point(v[(a + 2) % 3]);
          const double ex = q[0] - p[0], ey = q[1] - p[1], l2 = ex * ex + ey * ey;
          const double s = ((c0[0] - p[0]) * ex + (c0[1] - p[1]) * ey) / l2;
          c1[0] = p[0] + s * ex, c1[1] = p[1] + s * ey;
        }
        std::snprintf(buf, sizeof buf, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", X(c0[0]), Y(c0[1]),
                      X(c1[0]), Y(c1[1]));
        out << buf;
      }
    out << "</g>\n";
  }
  const double r = 1.6 * lw;
  if (opt.barycenters) {
    out << "<g fill=\"#2a9d4a\">\n";
    for (int t = 0; t < m; ++t) {
      const int* v = mesh.simplex(t);
      const double bx = (mesh.point(v[0])[0] + mesh.point(v[1])[0] + mesh.point(v[2])[0]) / 3;
      const double by = (mesh.point(v[0])[1] + mesh.point(v[1])[1] + mesh.point(v[2])[1]) / 3;
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"/>\n", X(bx), Y(by), 0.8 * r);
      out << buf;
    }
    out << "</g>\n";
  }
  if (opt.circumcenters) {
    for (int t = 0; t < m; ++t) {
      const double* b = g.circumcenter_barycentric.data() + 3 * size_t(t);
      const bool bad = is_outcentered(b, 3);
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"/>\n", X(cc[2 * size_t(t)]),
                    Y(cc[2 * size_t(t) + 1]), bad ? 1.4 * r : r, bad ? "#d62828" : "#1f6fd1");
      out << buf;
    }
  }
  if (!opt.title.empty()) {
    std::snprintf(buf, sizeof buf,
                  "<text x=\"8\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"16\">%s (%d of %d triangles outcentred)</text>\n",
                  height + 20, opt.title.c_str(), outcentered, m);
    out << buf;
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace hot
