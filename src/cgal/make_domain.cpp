// make_domain: the factory over every kind of domain. Lives in hot_cgal because surface domains use CGAL.
#include <filesystem>

#include "hot/core/domain.hpp"
#include "../core/domain/polygon_domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/cgal/domain.hpp"

namespace hot {

namespace {
const char* const kDomainKinds =
    "disk, square, lshape, ball, box, a polygon file (.poly, .xy, .txt, .csv) or a closed triangle surface file "
    "(.off, .obj, .stl, .ply, .mesh)";
}  // namespace

std::unique_ptr<Domain> make_domain(const std::string& spec, const FeatureOptions& features) {
  std::string kind = std::filesystem::path(spec).extension().string();
  for (char& c : kind) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool surface = kind == ".off" || kind == ".obj" || kind == ".stl" || kind == ".ply" || kind == ".mesh";
  if (!features.curves_file.empty() && !surface)
    throw Error("--features " + features.curves_file + ": feature polylines are for surface domains (.off, .obj, .stl, "
                ".ply, .mesh); '" + spec + "' has its features built in");
  if (auto d = make_analytic_domain(spec)) return d;
  // The non-convex domain of the paper's Section 5 experiments: [0,1]^2 minus (1/2,1]^2.
  if (spec == "lshape") return make_polygon_domain({{0, 0, 1, 0, 1, 0.5, 0.5, 0.5, 0.5, 1, 0, 1}}, "lshape");
  std::string ext = std::filesystem::path(spec).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".poly" || ext == ".xy" || ext == ".txt" || ext == ".csv") return read_polygon_domain(spec);
  if (ext == ".off" || ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".mesh") return make_mesh_domain(spec, features);
  if (ext.empty()) throw Error("unknown domain '" + spec + "' (expected " + kDomainKinds + ")");
  throw InputError(spec, 0, "unknown domain file type '" + ext + "' (expected " + kDomainKinds + ")");
}

}  // namespace hot
