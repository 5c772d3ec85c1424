#include "hot/core/predicates.hpp"
#include "hot/core/dihedral.hpp"
#include "hot/core/hot11.hpp"
#include "hot/core/stats.hpp"

#include <algorithm>
#include <set>
#include <cstdio>
#include <limits>
#include <cmath>
#include <sstream>

#include "hot/core/error.hpp"

#include "hot/core/dec.hpp"
#include "hot/core/energy.hpp"
#include "hot/core/geometry.hpp"

namespace hot {

MeshStats mesh_stats(const Mesh& mesh, const StatsOptions& options) {
  MeshGeometry geometry(mesh);  // validated there
  return mesh_stats(geometry, options);
}

// The DEC metrics of StatsOptions::dec_metrics: the Hodge stars' errors on a linear and a sine field, the
// condition numbers of the primal and dual Laplacians.
static void add_dec_metrics(MeshStats& st, const Mesh& mesh, const Complex& cx, const PrimalDual& g) {
  st.has_dec = true;
  const ScalarField linear = linear_field({0.8, -0.5, 0.3}, 0.1), sine = sine_field();
  for (int k = 0; k <= mesh.dim; ++k)
    for (int which = 0; which < 2; ++which) {
      const HodgeStarErrors e = hodge_star_errors(mesh, cx, g, k, which == 0 ? linear : sine);
      MeshStats::StarError& out = (which == 0 ? st.star_error_linear : st.star_error_sine)[size_t(k)];
      out = {e.star.l1,
             e.star.l2,
             e.star.linf,
             e.star_cochain.l1,
             e.star_cochain.l2,
             e.star_cochain.linf,
             e.inverse_cochain.l1,
             e.inverse_cochain.l2,
             e.inverse_cochain.linf};
    }
  const ConditionNumber cp = primal_laplacian_condition(mesh, cx, g);
  st.condition_primal = cp.kappa;
  st.primal_indefinite = cp.indefinite;
  try {
    const ConditionNumber cd = dual_laplacian_condition(mesh, cx, g);
    st.condition_dual = cd.kappa;
    st.dual_indefinite = cd.indefinite;
  } catch (const GeometryError&) {  // a zero-length dual edge: the inverse star is infinite
    st.condition_dual = std::numeric_limits<double>::infinity();
  }
}

MeshStats mesh_stats(MeshGeometry& geometry, const StatsOptions& options) {
  const Mesh& mesh = geometry.mesh();
  validate_mesh(mesh);
  MeshStats st;
  st.dim = mesh.dim;
  st.ambient_dim = mesh.ambient_dim;
  st.vertices = mesh.num_vertices();
  st.simplices = mesh.num_simplices();
  st.hidden_vertices = count_unreferenced_vertices(mesh);
  {  // the boundary patches and subdomains the refs name (a mesh without refs: one subdomain, no patch)
    std::set<int> patches(mesh.boundary_face_refs.begin(), mesh.boundary_face_refs.end()),
        volumes(mesh.simplex_refs.begin(), mesh.simplex_refs.end());
    patches.erase(0);
    st.boundary_patches = int(patches.size());
    st.subdomains = std::max(1, int(volumes.size()));
  }
  const Complex& cx = geometry.complex();
  const PrimalDual& g = geometry.primal_dual();
  st.volume = g.volume;
  st.nonmanifold_facets = cx.nonmanifold_facets;
  st.defects = mesh_defects(mesh, cx);
  const int s = mesh.dim + 1;
  for (int t = 0; t < st.simplices; ++t) {
    const double* b = g.circumcenter_barycentric.data() + size_t(s) * size_t(t);
    if (is_outcentered(b, s)) ++st.outcentered;
  }
  const int f = mesh.dim - 1;
  st.min_dual_edge = std::numeric_limits<double>::infinity();
  for (int id = 0; id < cx.count(f); ++id) {
    if (cx.boundary[f][size_t(id)]) {
      ++st.boundary_facets;
      continue;
    }
    ++st.interior_facets;
    const double len = g.dual_volume[f][size_t(id)];
    if (len < 0) ++st.negative_dual_edges;
    st.min_dual_edge = std::min(st.min_dual_edge, len);
  }
  if (st.interior_facets == 0) st.min_dual_edge = 0;
  if (!mesh.weights.empty()) {
    st.min_weight = *std::min_element(mesh.weights.begin(), mesh.weights.end());
    st.max_weight = *std::max_element(mesh.weights.begin(), mesh.weights.end());
  }
  st.hot22 = hot22_energies(mesh);
  st.hot11.fill(std::numeric_limits<double>::quiet_NaN());
  if (options.hot11) {
    EnergyOptions eo;
    eo.grad_positions = eo.grad_weights = false;
    for (int k = 0; k <= mesh.dim; ++k) st.hot11[size_t(k)] = hot11_energy(mesh, k, eo).energy;
  }
  st.far_fraction = options.far_fraction;
  st.far_circumcenters = count_far_circumcenters(mesh, g, options.far_fraction);
  if (mesh.dim == 3 && mesh.ambient_dim == 3) {
    const DihedralRange range = dihedral_range(mesh);
    st.min_dihedral = range.min_degrees;
    st.max_dihedral = range.max_degrees;
  }
  if (options.dec_metrics) add_dec_metrics(st, mesh, cx, g);
  return st;
}

namespace {
// JSON numbers cannot be infinite: write null for an infinite condition number.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json dec_json(const MeshStats& st) {
  if (!st.has_dec) return nullptr;
  auto norms = [](const MeshStats::StarError& e) {
    return nlohmann::json{{"l1", e.l1},
                          {"l2", e.l2},
                          {"linf", e.linf},
                          {"star_l1", e.star_l1},
                          {"star_l2", e.star_l2},
                          {"star_linf", e.star_linf},
                          {"inverse_l1", e.inv_l1},
                          {"inverse_l2", e.inv_l2},
                          {"inverse_linf", e.inv_linf}};
  };
  nlohmann::json errors = nlohmann::json::object();
  for (int k = 0; k <= st.dim; ++k)
    errors["star" + std::to_string(k)] = {{"linear", norms(st.star_error_linear[size_t(k)])},
                                          {"sine", norms(st.star_error_sine[size_t(k)])}};
  return {{"condition_primal_laplacian", number(st.condition_primal)},
          {"primal_laplacian_indefinite", st.primal_indefinite},
          {"condition_dual_laplacian", number(st.condition_dual)},
          {"dual_laplacian_indefinite", st.dual_indefinite},
          {"star_errors", errors}};
}
}  // namespace

nlohmann::json to_json(const MeshStats& st) {
  nlohmann::json hot11 = nlohmann::json::object();
  for (int k = 0; k <= st.dim; ++k)
    hot11["star" + std::to_string(k)] =
        std::isfinite(st.hot11[size_t(k)]) ? nlohmann::json(st.hot11[size_t(k)]) : nlohmann::json();
  nlohmann::json hot22 = nlohmann::json::object();
  for (int k = 0; k <= st.dim; ++k) hot22["star" + std::to_string(k)] = st.hot22[size_t(k)];
  nlohmann::json density = nlohmann::json::object();
  for (int k = 0; k <= st.dim; ++k)
    density["star" + std::to_string(k)] = st.volume != 0 ? st.hot22[size_t(k)] / st.volume : 0.0;
  return {{"dim", st.dim},
          {"ambient_dim", st.ambient_dim},
          {"vertices", st.vertices},
          {"simplices", st.simplices},
          {"hidden_vertices", st.hidden_vertices},
          {"boundary_facets", st.boundary_facets},
          {"boundary_patches", st.boundary_patches},
          {"subdomains", st.subdomains},
          {"nonmanifold_facets", st.nonmanifold_facets},
          {"inverted", st.defects.inverted},
          {"duplicated", st.defects.duplicated},
          {"folded_facets", st.defects.folded_facets},
          {"overlapping", st.defects.overlapping},
          {"volume", st.volume},
          {"outcentered", st.outcentered},
          {"interior_facets", st.interior_facets},
          {"negative_dual_edges", st.negative_dual_edges},
          {"min_dual_edge", st.min_dual_edge},
          {"min_weight", st.min_weight},
          {"max_weight", st.max_weight},
          {"hot22", hot22},
          {"hot11", hot11},
          {"hot22_density", density},
          {"far_fraction", st.far_fraction},
          {"far_circumcenters", st.far_circumcenters},
          {"min_dihedral", st.min_dihedral},
          {"max_dihedral", st.max_dihedral},
          {"dec", dec_json(st)}};
}

std::string to_table(const MeshStats& st, const std::string& title) {
  std::ostringstream out;
  char buf[160];
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(buf, sizeof buf, "  %-28s %s\n", name, value.c_str());
    out << buf;
  };
  auto num = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  if (!title.empty()) out << title << "\n";
  const char* kind =
      st.dim == 3 ? "tetrahedral mesh" : (st.ambient_dim == 3 ? "triangle surface in R^3" : "planar triangle mesh");
  row("kind", kind);
  row("vertices", std::to_string(st.vertices) + " (" + std::to_string(st.hidden_vertices) + " hidden/unreferenced)");
  row(st.dim == 3 ? "tetrahedra" : "triangles", std::to_string(st.simplices));
  row(st.dim == 3 ? "volume |M|" : "area |M|", num(st.volume));
  row("boundary facets", std::to_string(st.boundary_facets));
  row("boundary patches / subdomains", std::to_string(st.boundary_patches) + " / " + std::to_string(st.subdomains));
  if (st.nonmanifold_facets) row("NON-MANIFOLD facets", std::to_string(st.nonmanifold_facets));
  if (st.defects.any()) row("NOT AN EMBEDDING", st.defects.describe(st.dim) + ": |M| and the dual are not meaningful");
  row("weights", "[" + num(st.min_weight) + ", " + num(st.max_weight) + "]");
  std::snprintf(buf, sizeof buf, "%d of %d (%.2f%%)", st.outcentered, st.simplices,
                st.simplices ? 100.0 * st.outcentered / st.simplices : 0.0);
  row("outcentered simplices", buf);
  std::snprintf(buf, sizeof buf, "%d of %d interior", st.negative_dual_edges, st.interior_facets);
  row("negative dual edges", buf);
  row("min dual edge", num(st.min_dual_edge));
  std::snprintf(buf, sizeof buf, "%d (|c - b| > %.2g%% of the bbox diagonal)", st.far_circumcenters,
                100 * st.far_fraction);
  row("far circumcentres", buf);
  if (st.has_dec) {
    row("cond. primal Laplacian", num(st.condition_primal) + (st.primal_indefinite ? " (indefinite)" : ""));
    row("cond. dual Laplacian", num(st.condition_dual) + (st.dual_indefinite ? " (indefinite)" : ""));
  }
  out << "  HOT energy                  HOT_{2,2}     density (/|M|) HOT_{1,1}     density (/|M|)\n";
  for (int k = 0; k <= st.dim; ++k) {
    const double v = st.volume != 0 ? st.volume : 1.0;
    std::snprintf(buf, sizeof buf, "    star %d                    %-13.6g %-14.6g %-13.6g %-13.6g\n", k,
                  st.hot22[size_t(k)], st.hot22[size_t(k)] / v, st.hot11[size_t(k)], st.hot11[size_t(k)] / v);
    out << buf;
  }
  if (st.has_dec) {
    out << "  Hodge-star error (E_1, E_inf)  linear f          sin(2x)cos(3y)+z\n";
    for (int k = 0; k <= st.dim; ++k) {
      std::snprintf(buf, sizeof buf, "    star %d                    %-9.3g %-9.3g %-9.3g %-9.3g\n", k,
                    st.star_error_linear[size_t(k)].l1, st.star_error_linear[size_t(k)].linf,
                    st.star_error_sine[size_t(k)].l1, st.star_error_sine[size_t(k)].linf);
      out << buf;
    }
  }
  return out.str();
}

nlohmann::json to_json(const FeatureFidelity& f, const Mesh& mesh) {
  nlohmann::json missing = nlohmann::json::array();  // where: the two vertices of each missing chain edge
  for (const auto& m : f.missing)
    missing.push_back({{"curve", m.curve},
                       {"a", m.a},
                       {"b", m.b},
                       {"from", std::vector<double>(mesh.point(m.a), mesh.point(m.a) + mesh.ambient_dim)},
                       {"to", std::vector<double>(mesh.point(m.b), mesh.point(m.b) + mesh.ambient_dim)}});
  nlohmann::json j = {{"curves", f.curves},
                      {"corners", f.corners},
                      {"corners_kept", f.corners_kept},
                      {"curve_vertices", f.curve_vertices},
                      {"chain_edges", f.chain_edges},
                      {"missing_chain_edges", f.missing_edges},
                      {"missing", missing},
                      {"hausdorff", f.hausdorff},
                      {"hausdorff_relative", f.diagonal > 0 ? f.hausdorff / f.diagonal : 0.0},
                      {"longest_chain_edge", f.longest_chain_edge},
                      {"longest_edge", f.longest_edge}};
  if (f.interface_area > 0)  // a domain of several volumes: how well the mesh conforms to their interfaces
    j["interfaces"] = {
        {"area", f.interface_area}, {"mesh_area", f.interface_mesh_area}, {"faces_off", int(f.off_interface.size())}};
  return j;
}

nlohmann::json to_json(const SizingConformity& c, const SizingField& field) {
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& b : c.bands)
    bands.push_back({{"h_lo", b.h_lo}, {"h_hi", b.h_hi}, {"edges", b.edges}, {"median_ratio", b.median_ratio}});
  return {{"field", field.description()},
          {"edges", c.edges},
          {"median_length_over_size", c.median_ratio},
          {"max_length_over_size", c.max_ratio},
          {"worst_band_deviation", c.worst_band_deviation},
          {"bands", bands}};
}

}  // namespace hot
