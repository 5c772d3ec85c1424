#pragma once
// Pictures of planar primal-dual meshes, as in the paper's Fig. 1.
#include <string>
#include <vector>

#include "hot/core/mesh.hpp"

namespace hot {

struct SvgOptions {
  double size_px = 900;       // width of the picture
  bool power_diagram = true;  // dual edges between weighted circumcentres (closed at the boundary by c_e)
  bool circumcenters = true;  // dots at the weighted circumcentres (red for outcentred triangles)
  bool barycenters = false;   // small dots at the barycentres
  std::string title;
  // Polylines drawn over the primal edges (flat x y): the domain's constraints (Domain::feature_curves), which
  // the mesh should follow as chains of its edges.
  std::vector<std::vector<double>> curves;
};

// SVG document of a planar triangle mesh (dim 2, ambient 2): primal edges, power diagram, weighted
// circumcentres, outcentred triangles shaded. neighbors as in RegularTriangulation (empty: computed).
std::string mesh_svg(const Mesh& mesh, const std::vector<int>& neighbors, const SvgOptions& options = {});

}  // namespace hot
