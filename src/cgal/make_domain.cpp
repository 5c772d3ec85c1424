// make_domain: the factory over every kind of domain. Lives in hot_cgal because surface domains use CGAL.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/io/domain.hpp"

namespace hot {

namespace {
const char* const kDomainKinds =
    "disk, square, lshape, ball, box, a polygon file (.poly, .xy, .txt, .csv) or a closed triangle surface file "
    "(.off, .obj, .stl, .ply, .mesh, .msh, .vtu)";
}  // namespace

std::unique_ptr<Domain> make_domain(const std::string& spec, const FeatureOptions& features) {
  std::string kind = std::filesystem::path(spec).extension().string();
  for (char& c : kind) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool surface = kind == ".off" || kind == ".obj" || kind == ".stl" || kind == ".ply" || kind == ".mesh" ||
                       kind == ".msh" || kind == ".vtu";
  const bool polygon = kind == ".poly" || kind == ".xy" || kind == ".txt" || kind == ".csv" || spec == "lshape";
  if (!features.curves_file.empty() && !surface && !polygon)
    throw Error("features " + features.curves_file +
                ": feature polylines are for surface domains (.off, .obj, .stl, "
                ".ply, .mesh, .msh, .vtu) and polygon domains (.poly, .xy, .txt, .csv, lshape); '" +
                spec + "' has its features built in");
  // polygon domains: the polylines (2 coordinates per point) are constraints inside
  PolygonFeatures constraints;
  if (!features.curves_file.empty() && polygon) constraints.curves = read_polylines(features.curves_file, 2);
  if (auto d = make_analytic_domain(spec)) return d;
  // The non-convex domain of the paper's Section 5 experiments: [0,1]^2 minus (1/2,1]^2.
  if (spec == "lshape")
    return make_polygon_domain({{0, 0, 1, 0, 1, 0.5, 0.5, 0.5, 0.5, 1, 0, 1}}, "lshape", {}, constraints);
  std::string ext = std::filesystem::path(spec).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".poly" || ext == ".xy" || ext == ".txt" || ext == ".csv") return read_polygon_domain(spec, constraints);
  if (surface) return make_mesh_domain(spec, features);
  if (ext.empty()) throw Error("unknown domain '" + spec + "' (expected " + kDomainKinds + ")");
  throw InputError(spec, 0, "unknown domain file type '" + ext + "' (expected " + kDomainKinds + ")");
}

bool exact_features_pay(const Domain& domain, double vertices) {
  const std::vector<std::vector<double>> curves = domain.feature_curves();
  if (curves.empty() || domain.dim() != 3 || !(vertices > 0)) return false;
  double lo[3], hi[3];
  domain.bounding_box(lo, hi);
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  // the pieces between consecutive bends: their lengths along the polylines
  std::vector<double> pieces;
  size_t bends = 0;
  for (const auto& pl : curves) {
    std::vector<int> cut = polyline_bends(pl, 3, 1e-7 * diag);
    bends += cut.size();
    const int n = int(pl.size() / 3);
    cut.insert(cut.begin(), 0);
    cut.push_back(n - 1);
    for (size_t k = 0; k + 1 < cut.size(); ++k) {
      double len = 0;
      for (int v = cut[k]; v < cut[k + 1]; ++v)
        len += std::sqrt(
            (pl[size_t(3 * v + 3)] - pl[size_t(3 * v)]) * (pl[size_t(3 * v + 3)] - pl[size_t(3 * v)]) +
            (pl[size_t(3 * v + 4)] - pl[size_t(3 * v + 1)]) * (pl[size_t(3 * v + 4)] - pl[size_t(3 * v + 1)]) +
            (pl[size_t(3 * v + 5)] - pl[size_t(3 * v + 2)]) * (pl[size_t(3 * v + 5)] - pl[size_t(3 * v + 2)]));
      pieces.push_back(len);
    }
  }
  if (bends == 0) return false;  // straight features: the chords are exact already
  const size_t tenth = pieces.size() / 10;
  std::nth_element(pieces.begin(), pieces.begin() + long(tenth), pieces.end());
  return pieces[tenth] >= kExactGap * lattice_edge(domain, vertices);
}

std::unique_ptr<Domain> fit_features(std::unique_ptr<Domain> domain, const std::string& spec,
                                     const FeatureOptions& features, double vertices, bool* exact) {
  const bool rebuild = features.fit == FeatureFit::automatic && exact_features_pay(*domain, vertices);
  if (exact) *exact = features.fit == FeatureFit::exact || rebuild;
  if (!rebuild || domain->refit_features_exactly()) return domain;
  FeatureOptions e = features;
  e.fit = FeatureFit::exact;
  return make_domain(spec, e);
}

}  // namespace hot
