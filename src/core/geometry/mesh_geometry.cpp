// MeshGeometry: derived quantities built on first use (include/hot/core/mesh_geometry.hpp).
#include "hot/core/mesh_geometry.hpp"

#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"

namespace hot {

MeshGeometry::MeshGeometry(Mesh mesh) : mesh_(std::move(mesh)) {}

const Complex& MeshGeometry::complex() {
  if (!complex_) {
    complex_ = std::make_unique<Complex>(build_complex(mesh_));
    ++complex_builds_;
  }
  return *complex_;
}

const PrimalDual& MeshGeometry::primal_dual() {
  if (!primal_dual_) {
    primal_dual_ = std::make_unique<PrimalDual>(primal_dual_geometry(mesh_, complex()));
    ++primal_dual_builds_;
  }
  return *primal_dual_;
}

const std::vector<unsigned char>& MeshGeometry::ghost_facets() {
  if (!ghost_facets_)
    ghost_facets_ = std::make_unique<std::vector<unsigned char>>(boundary_facet_masks(mesh_.dim, complex().neighbors));
  return *ghost_facets_;
}

void MeshGeometry::set_weights(std::vector<double> weights) {
  if (!weights.empty() && int(weights.size()) != mesh_.num_vertices())
    throw Error("MeshGeometry::set_weights: " + std::to_string(weights.size()) + " weights for " +
                std::to_string(mesh_.num_vertices()) + " vertices");
  mesh_.weights = std::move(weights);
  primal_dual_.reset();
}

}  // namespace hot
