// A .poly domain on arbitrary bytes: the planar straight-line graph read as Triangle reads it (faces, holes,
// constraints, regional attributes), the polygon domain made of it, and its strata queried. A failure must be
// hot::InputError naming the file and a line inside it (or the sibling .node, which does not exist here), or
// hot::GeometryError naming the domain; a domain must answer its queries with finite points.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>

#include "fuzz_check.hpp"
#include "hot/core/domain.hpp"
#include "poly.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = "fuzz.poly";
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  hot::PolyFile pf;
  try {
    pf = hot::parse_poly_file(file, bytes);
  } catch (const hot::InputError& e) {
    if (e.file() != "fuzz.node") hot_fuzz::check_error(e, file, bytes);
    return 0;
  }
  try {
    const auto d = hot::make_polygon_domain(pf.loops, file, {}, pf.features);
    double lo[2], hi[2];
    d->bounding_box(lo, hi);
    const double centre[2] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])};
    if (d->contains(centre)) (void)d->region_of(centre);
    (void)d->corners();
    const hot::FeatureCurves curves(2, d->feature_curves());
    std::mt19937_64 rng(1);
    const std::vector<double> b = d->sample_boundary(64, rng);
    for (double v : b)
      if (!std::isfinite(v)) hot_fuzz::fail("non-finite boundary sample");
    double q[2];
    d->project_to_boundary(centre, q);
    if (!std::isfinite(q[0]) || !std::isfinite(q[1])) hot_fuzz::fail("non-finite projection");
  } catch (const hot::GeometryError& e) {
    if (std::string(e.what()).rfind(file + ": ", 0) != 0)
      hot_fuzz::fail("geometry error does not name the domain: " + std::string(e.what()));
  }
  return 0;
}
