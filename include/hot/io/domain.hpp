#pragma once
// Domain files: polygon domains (Triangle .poly, simple-polygon vertex files) and feature polylines. (Every kind
// of domain from a spec, closed surfaces included: make_domain, hot/cgal/domain.hpp.)
#include <memory>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"

namespace hot {

// Reads a polygon domain file: Triangle .poly (a planar straight-line graph, read as Triangle reads it: the
// regions its segments enclose, minus those holding a hole point; segments with the domain on both sides are
// kept as constraints, PolygonFeatures), or .xy / .txt / .csv (one "x y" or "x,y" vertex per line: a simple
// polygon), and makes it with make_polygon_domain (hot/core/domain.hpp). Syntax errors: InputError(path,
// line, ...); geometry errors: GeometryError("PATH: ...").
// extra: constraints added to the file's own (hot optimize --features for a polygon domain).
std::unique_ptr<Domain> read_polygon_domain(const std::string& path, const PolygonFeatures& extra = {});

// Feature polylines in CGAL's polylines format: one per line, "n x1 y1 [z1] ... xn yn [zn]" (dim coordinates
// per point), '#' comments, blank lines skipped. Throws InputError(path, line, ...) for a bad count, a
// missing or non-finite coordinate, or trailing values; and when the file holds no polyline.
// lines (non-null): the line of every polyline.
std::vector<std::vector<double>> read_polylines(const std::string& path, int dim, std::vector<long>* lines = nullptr);

}  // namespace hot
