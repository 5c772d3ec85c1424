#include "report/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "hot/core/predicates.hpp"
#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"

namespace hot {

namespace {

// The picture's frame: the bounding box of the used vertices with a 4% margin, scaled to size_px; X and Y map
// mesh coordinates to SVG ones (y up).
struct Frame {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  double margin = 0, scale = 0, width = 0, height = 0;
  double X(double x) const { return (x - lo[0] + margin) * scale; }
  double Y(double y) const { return (hi[1] - y + margin) * scale; }
};

Frame frame_of(const Mesh& mesh, double size_px) {
  const int n = mesh.num_vertices();
  Frame f;
  std::vector<char> used(size_t(n), 0);
  for (int v : mesh.simplices) used[size_t(v)] = 1;
  for (int i = 0; i < n; ++i)
    if (used[size_t(i)])
      for (int c = 0; c < 2; ++c)
        f.lo[c] = std::min(f.lo[c], mesh.point(i)[c]), f.hi[c] = std::max(f.hi[c], mesh.point(i)[c]);
  const double span = std::max(f.hi[0] - f.lo[0], f.hi[1] - f.lo[1]), margin = 0.04 * span;
  f.margin = margin;
  f.scale = size_px / (span + 2 * margin);
  f.width = (f.hi[0] - f.lo[0] + 2 * margin) * f.scale, f.height = (f.hi[1] - f.lo[1] + 2 * margin) * f.scale;
  return f;
}

// outcentred triangles, shaded; returns their number
int draw_outcentred(std::ostringstream& out, const Mesh& mesh, const PrimalDual& g, const Frame& f) {
  char buf[256];
  int outcentered = 0;
  out << "<g fill=\"#f6b3b3\" stroke=\"none\">\n";
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const double* b = g.circumcenter_barycentric.data() + 3 * size_t(t);
    if (!is_outcentered(b, 3)) continue;
    ++outcentered;
    const int* v = mesh.simplex(t);
    std::snprintf(buf, sizeof buf, "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f\"/>\n", f.X(mesh.point(v[0])[0]),
                  f.Y(mesh.point(v[0])[1]), f.X(mesh.point(v[1])[0]), f.Y(mesh.point(v[1])[1]),
                  f.X(mesh.point(v[2])[0]), f.Y(mesh.point(v[2])[1]));
    out << buf;
  }
  out << "</g>\n";
  return outcentered;
}

// primal edges
void draw_edges(std::ostringstream& out, const Mesh& mesh, const Complex& cx, const Frame& f, double lw) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "<g stroke=\"#444\" stroke-width=\"%.2f\" fill=\"none\">\n", lw);
  out << buf;
  for (int e = 0; e < cx.count(1); ++e) {
    const double* a = mesh.point(cx.cells[1][2 * size_t(e)]);
    const double* b = mesh.point(cx.cells[1][2 * size_t(e) + 1]);
    std::snprintf(buf, sizeof buf, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", f.X(a[0]), f.Y(a[1]),
                  f.X(b[0]), f.Y(b[1]));
    out << buf;
  }
  out << "</g>\n";
}

// the polylines of SvgOptions::curves, over the edges
void draw_curves(std::ostringstream& out, const std::vector<std::vector<double>>& curves, const Frame& f, double lw) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<g stroke=\"#e07b00\" stroke-width=\"%.2f\" fill=\"none\" stroke-linejoin=\"round\">\n", 3 * lw);
  out << buf;
  for (const auto& c : curves) {
    out << "<polyline points=\"";
    for (size_t k = 0; k + 1 < c.size(); k += 2) {
      std::snprintf(buf, sizeof buf, "%s%.2f,%.2f", k ? " " : "", f.X(c[k]), f.Y(c[k + 1]));
      out << buf;
    }
    out << "\"/>\n";
  }
  out << "</g>\n";
}

// the dual edges between the weighted circumcentres cc of neighbouring triangles
void draw_power_diagram(std::ostringstream& out, const Mesh& mesh, const std::vector<int>& neighbors,
                        const std::vector<double>& cc, const Frame& f, double lw) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "<g stroke=\"#1f6fd1\" stroke-width=\"%.2f\" fill=\"none\">\n", 1.2 * lw);
  out << buf;
  for (int t = 0; t < mesh.num_simplices(); ++t)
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
      std::snprintf(buf, sizeof buf, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", f.X(c0[0]),
                    f.Y(c0[1]), f.X(c1[0]), f.Y(c1[1]));
      out << buf;
    }
  out << "</g>\n";
}

// dots of radius 0.8 r at the barycentres
void draw_barycenters(std::ostringstream& out, const Mesh& mesh, const Frame& f, double r) {
  char buf[256];
  out << "<g fill=\"#2a9d4a\">\n";
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const int* v = mesh.simplex(t);
    const double bx = (mesh.point(v[0])[0] + mesh.point(v[1])[0] + mesh.point(v[2])[0]) / 3;
    const double by = (mesh.point(v[0])[1] + mesh.point(v[1])[1] + mesh.point(v[2])[1]) / 3;
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"/>\n", f.X(bx), f.Y(by), 0.8 * r);
    out << buf;
  }
  out << "</g>\n";
}

// dots at the weighted circumcentres cc, larger and red for outcentred triangles
void draw_circumcenters(std::ostringstream& out, const Mesh& mesh, const PrimalDual& g, const std::vector<double>& cc,
                        const Frame& f, double r) {
  char buf[256];
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    const double* b = g.circumcenter_barycentric.data() + 3 * size_t(t);
    const bool bad = is_outcentered(b, 3);
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"/>\n", f.X(cc[2 * size_t(t)]),
                  f.Y(cc[2 * size_t(t) + 1]), bad ? 1.4 * r : r, bad ? "#d62828" : "#1f6fd1");
    out << buf;
  }
}

}  // namespace

std::string mesh_svg(const Mesh& mesh, const std::vector<int>& neighbors_in, const SvgOptions& opt) {
  if (mesh.dim != 2 || mesh.ambient_dim != 2) throw Error("SVG pictures are for planar triangle meshes");
  std::vector<int> neighbors = neighbors_in;
  if (neighbors.empty()) neighbors = build_complex(mesh).neighbors;
  const int m = mesh.num_simplices();
  const std::vector<double> cc = weighted_circumcenters(mesh);
  const Frame f = frame_of(mesh, opt.size_px);
  const double width = f.width, height = f.height;
  std::ostringstream out;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.2f %.2f\">\n",
                width, height + (opt.title.empty() ? 0 : 28), width, height + (opt.title.empty() ? 0 : 28));
  out << buf << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const double lw = std::max(0.4, 0.0025 * opt.size_px / std::sqrt(std::max(1, m) / 100.0));
  const Complex cx = build_complex(mesh);
  const PrimalDual g = primal_dual_geometry(mesh, cx);
  const int outcentered = draw_outcentred(out, mesh, g, f);
  draw_edges(out, mesh, cx, f, lw);
  if (!opt.curves.empty()) draw_curves(out, opt.curves, f, lw);
  if (opt.power_diagram) draw_power_diagram(out, mesh, neighbors, cc, f, lw);
  const double r = 1.6 * lw;
  if (opt.barycenters) draw_barycenters(out, mesh, f, r);
  if (opt.circumcenters) draw_circumcenters(out, mesh, g, cc, f, r);
  if (!opt.title.empty()) {
    std::snprintf(buf, sizeof buf,
                  "<text x=\"8\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"16\">%s (%d of %d triangles "
                  "outcentred)</text>\n",
                  height + 20, opt.title.c_str(), outcentered, m);
    out << buf;
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace hot
