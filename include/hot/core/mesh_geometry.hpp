#pragma once
// The derived geometry of one mesh, built on first use and kept (geometry-central's require…() style): a
// caller asks for what it needs, and nothing is built twice. The flat-array functions of geometry.hpp stay
// the layer underneath (build_complex, primal_dual_geometry, boundary_facet_masks).
//
// What depends on what: the complex and the ghost-facet masks on the connectivity only; the primal-dual
// quantities (volumes, dual volumes, weighted circumcentres) also on the positions and weights. Changing the
// weights (set_weights) keeps the former and drops the latter.
// Not thread-safe: one MeshGeometry per thread, or require everything before sharing it read-only.
#include <memory>
#include <vector>

#include "hot/core/geometry.hpp"
#include "hot/core/mesh.hpp"

namespace hot {

class MeshGeometry {
 public:
  explicit MeshGeometry(Mesh mesh);

  const Mesh& mesh() const { return mesh_; }
  // The k-simplices and their incidences (build_complex).
  const Complex& complex();
  // Primal and dual volumes and weighted circumcentres (primal_dual_geometry); throws GeometryError when a
  // top simplex is degenerate.
  const PrimalDual& primal_dual();
  // Ghost-facet masks of the boundary (boundary_facet_masks of the complex's neighbours): the
  // EnergyOptions::ghost_facets of Section 4.1.
  const std::vector<unsigned char>& ghost_facets();

  void set_weights(std::vector<double> weights);

  // How many times each quantity was built (for tests and reports).
  int complex_builds() const { return complex_builds_; }
  int primal_dual_builds() const { return primal_dual_builds_; }

 private:
  Mesh mesh_;
  std::unique_ptr<Complex> complex_;
  std::unique_ptr<PrimalDual> primal_dual_;
  std::unique_ptr<std::vector<unsigned char>> ghost_facets_;
  int complex_builds_ = 0, primal_dual_builds_ = 0;
};

}  // namespace hot
