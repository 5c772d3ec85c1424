// Feature polylines in CGAL's polylines format (read_polylines, include/hot/io/domain.hpp), on io's tokenizer
// and number checks: one polyline per line, "n x1 y1 [z1] ... xn yn [zn]".
#include <climits>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/io/domain.hpp"
#include "io_internal.hpp"

namespace hot {

namespace {

// "6" (n * dim), or "n x dim" when that does not fit a long long.
std::string coordinate_count(long long n, int dim) {
  if (n <= LLONG_MAX / dim) return std::to_string(n * dim);
  return std::to_string(n) + " x " + std::to_string(dim);
}

// The polyline of one line: its point count, then exactly dim coordinates per point.
std::vector<double> read_polyline(const std::vector<std::string_view>& t, const std::string& path, long line, int dim) {
  using namespace io_detail;
  const long long n = parse_integer(t[0], path, line);
  if (n < 2) throw InputError(path, line, "a polyline needs at least 2 points, got " + std::to_string(n));
  const size_t rest = t.size() - 1;
  const bool fits = static_cast<unsigned long long>(n) <= rest / size_t(dim);
  const size_t need = fits ? size_t(n) * size_t(dim) : rest;
  std::vector<double> flat;
  flat.reserve(need);
  for (size_t k = 0; k < need; ++k) flat.push_back(parse_finite(t[1 + k], path, line, "coordinate"));
  if (!fits)
    throw InputError(path, line,
                     "expected " + coordinate_count(n, dim) + " finite coordinates (" + std::to_string(dim) +
                         " per point), got " + std::to_string(rest));
  if (rest > need)
    throw InputError(path, line,
                     "unexpected '" + std::string(t[1 + need].substr(0, 60)) + "' after the polyline's points");
  return flat;
}

}  // namespace

std::vector<std::vector<double>> read_polylines(const std::string& path, int dim, std::vector<long>* lines) {
  using namespace io_detail;
  const std::string text = read_file_contents(path);
  TextCursor cur(text, '#');
  std::vector<std::vector<double>> out;
  while (cur.next_line()) {
    out.push_back(read_polyline(cur.tokens(), path, cur.line(), dim));
    if (lines) lines->push_back(cur.line());
  }
  if (out.empty()) throw InputError(path, cur.line(), "no polylines in the feature file");
  return out;
}

}  // namespace hot
