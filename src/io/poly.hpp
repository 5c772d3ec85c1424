#pragma once
// Internal to hot::io: the polygon domain files (poly.cpp) — Triangle .poly and simple-polygon vertex files
// (.xy / .txt / .csv) — read on io's one tokenizer and number checks (io_internal.hpp). read_polygon_domain
// (include/hot/io/domain.hpp) makes the domain of either.
#include <string>
#include <vector>

#include "hot/core/domain.hpp"

namespace hot {

// What a .poly file holds, read as Triangle reads a planar straight-line graph: the domain is the union of
// the regions its segments enclose, minus those holding a hole point; the segments bounding it form the
// loops.
struct PolyFile {
  std::vector<std::vector<double>> loops;       // flat x y per vertex, in loop order
  std::vector<std::vector<int>> loop_vertices;  // file vertex numbers of the loop vertices
  std::vector<std::vector<long>> loop_lines;    // lines of the loop vertices, in vertex_file
  std::string vertex_file;                      // the .poly, or its sibling .node when the .poly lists none
  std::vector<double> holes;                    // flat x y per hole point
  std::vector<long> hole_lines;
  // Segments with the domain on both sides (maximal chains between vertices on other than two of them, or
  // closed), and vertices on no segment inside the domain: the domain's constraints.
  PolygonFeatures features;
  int dropped_segments = 0;  // segments with the domain on neither side (outside, or in a hole): ignored
};
PolyFile read_poly_file(const std::string& path);
// The same on the file's text (errors name `path`; a .poly listing no vertices still reads its sibling .node).
PolyFile parse_poly_file(const std::string& path, const std::string& text);

// Vertices of a simple polygon file (.xy / .txt / .csv), flat x y, and the line of every vertex.
std::vector<double> read_polygon_vertices(const std::string& path, std::vector<long>* lines = nullptr);
// The same on the file's text (`path` names the file in messages and gives its extension: a .csv may start
// with a header line of column names).
std::vector<double> parse_polygon_vertices(const std::string& path, const std::string& text,
                                           std::vector<long>* lines = nullptr);

}  // namespace hot
