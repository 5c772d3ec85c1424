// Polygon domain files (poly.hpp): Triangle .poly files and simple-polygon vertex files (.xy / .txt / .csv), on
// io's tokenizer (TextCursor), count checks (check_declared_count: a count the rest of the file cannot hold is
// refused before anything is allocated) and number parsers. A .poly is read as Triangle reads a planar
// straight-line graph: its segments must meet only at shared end vertices (exact predicates), the domain is
// the union of the faces they enclose (PlanarFaces) minus those holding a hole point, the segments with the
// domain on one side are its boundary loops and those with the domain on both sides its constraints.
#include "poly.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "../core/domain/exact_predicates_2d.hpp"
#include "../core/domain/planar_faces.hpp"
#include "hot/core/error.hpp"
#include "hot/io/domain.hpp"
#include "io_internal.hpp"

namespace hot {

namespace {

using namespace io_detail;
using geometry2d::point_text;
using P = geometry2d::Point2;
using Tokens = std::vector<std::string_view>;

std::string plural(long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
std::string str(std::string_view s) { return std::string(s); }

// The lines of a Triangle file that hold tokens, one at a time. At the end of the file, "file ends before ..."
// names the last line that held tokens.
class Lines {
 public:
  Lines(std::string_view text, std::string file) : cur_(text, '#'), file_(std::move(file)) {}
  bool done() { return !advance(); }
  // The tokens of the next line (a copy: views into the text, valid while it is).
  Tokens next(const std::string& what) {
    if (!advance()) throw InputError(file_, last_, "file ends before " + what);
    peeked_ = false;
    last_ = cur_.line();
    return cur_.tokens();
  }
  long line() const { return last_; }                      // of the line next() returned
  size_t bytes_left() const { return cur_.bytes_left(); }  // after that line
  const std::string& file() const { return file_; }

 private:
  bool advance() {
    if (!peeked_) have_ = cur_.next_line(), peeked_ = true;
    return have_;
  }
  TextCursor cur_;
  std::string file_;
  long last_ = 0;
  bool peeked_ = false, have_ = false;
};

// The vertices of a .poly (or of its sibling .node).
struct VertexSection {
  std::vector<double> coords;
  std::vector<long> lines;
  long long base = 0;
  std::string file;
  int count() const { return int(coords.size() / 2); }
  P point(int v) const { return {coords[size_t(2 * v)], coords[size_t(2 * v + 1)]}; }
  std::string text(int v) const { return "vertex " + std::to_string(base + v) + " " + point_text(point(v)); }
};

// One vertex line "id x y [attributes] [marker]" (vertex i; ids consecutive from 0 or 1).
void read_vertex(const Tokens& t, long line, int i, VertexSection& out) {
  const std::string& file = out.file;
  if (t.size() < 3)
    throw InputError(file, line,
                     "expected a vertex line 'number x y', got " + plural(long(t.size()), "value", "values"));
  const long long id = parse_integer(t[0], file, line);
  if (i == 0) {
    if (id != 0 && id != 1) throw InputError(file, line, "the first vertex number must be 0 or 1, got " + str(t[0]));
    out.base = id;
  } else if (id != out.base + i) {
    throw InputError(file, line,
                     "vertex number " + str(t[0]) + " out of sequence (expected " + std::to_string(out.base + i) + ")");
  }
  out.coords.push_back(parse_finite(t[1], file, line, "coordinate"));
  out.coords.push_back(parse_finite(t[2], file, line, "coordinate"));
  for (size_t k = 3; k < t.size(); ++k) parse_number(t[k], file, line);
  out.lines.push_back(line);
}

// "n 2 nattr nbmarker" (the header h, the line in.next() returned) then n vertex lines.
VertexSection read_vertices(Lines& in, const Tokens& h) {
  VertexSection out;
  out.file = in.file();
  const std::string& file = out.file;
  const long hl = in.line();
  const int n = parse_count(h[0], file, hl, "vertex");
  if (h.size() > 1 && parse_integer(h[1], file, hl) != 2)
    throw InputError(file, hl, "expected dimension 2, got " + str(h[1]) + " (polygon domains are planar)");
  for (size_t i = 2; i < std::min<size_t>(h.size(), 4); ++i)
    parse_count(h[i], file, hl, i == 2 ? "attribute" : "boundary marker");
  check_declared_count(file, hl, n, "vertices", 1, in.bytes_left());
  out.coords.reserve(size_t(n) * 2);
  for (int i = 0; i < n; ++i) {
    const Tokens t = in.next("the " + plural(n, "vertex", "vertices") + " announced (" + std::to_string(i) + " found)");
    read_vertex(t, in.line(), i, out);
  }
  return out;
}

// The vertices of a .poly that lists none (a vertex count of 0): its sibling .node (Triangle's convention). The
// .poly header's other fields still must say dimension 2.
VertexSection sibling_node_vertices(const std::string& path, const Tokens& header, long header_line) {
  const std::string node = with_extension(path, ".node");
  const std::string text = read_file_contents(node);
  Lines node_in(text, node);
  if (node_in.done()) throw InputError(node, 0, "empty file");
  const Tokens nh = node_in.next("the vertex count");
  VertexSection vs = read_vertices(node_in, nh);
  if (header.size() > 1 && parse_integer(header[1], path, header_line) != 2)
    throw InputError(path, header_line,
                     "expected dimension 2, got " + str(header[1]) + " (polygon domains are planar)");
  return vs;
}

// The segments: pairs of 0-based vertex indices, the line of every segment and, when the header announces
// them, the boundary markers (the refs of the mesh edges along them).
struct SegmentSection {
  std::vector<int> ends;
  std::vector<long> lines;
  std::vector<int> markers;
  bool has_markers = false;
  long header_line = 0;
  int count() const { return int(lines.size()); }
};

// One segment line "id a b [marker]".
void read_segment(const Tokens& t, long line, const VertexSection& vs, const std::string& path, SegmentSection& out,
                  std::map<std::pair<int, int>, long>& seen) {
  if (out.has_markers) {
    if (t.size() < 4)
      throw InputError(path, line, "expected a segment line 'number a b marker' (the header announces markers)");
    const long long mk = parse_integer(t[3], path, line);
    if (mk < -1000000000LL || mk > 1000000000LL)
      throw InputError(path, line, "boundary marker " + str(t[3]) + " out of range");
    out.markers.push_back(int(mk));
  }
  if (t.size() < 3)
    throw InputError(path, line,
                     "expected a segment line 'number a b', got " + plural(long(t.size()), "value", "values"));
  parse_integer(t[0], path, line);
  const int n = vs.count();
  int ends[2];
  for (int e = 0; e < 2; ++e) {
    const long long v = parse_integer(t[size_t(1 + e)], path, line);
    if (v < vs.base || v >= vs.base + n) throw InputError(path, line, index_range_message(v, n, int(vs.base)));
    ends[e] = int(v - vs.base);
  }
  if (ends[0] == ends[1]) throw InputError(path, line, "the segment joins vertex " + str(t[1]) + " to itself");
  if (auto [it, fresh] = seen.emplace(std::minmax(ends[0], ends[1]), line); !fresh)
    throw InputError(path, line,
                     "the segment between vertices " + str(t[1]) + " and " + str(t[2]) +
                         " repeats the segment of line " + std::to_string(it->second));
  out.ends.insert(out.ends.end(), {ends[0], ends[1]});
  out.lines.push_back(line);
}

SegmentSection read_segments(Lines& in, const VertexSection& vs) {
  const std::string& path = in.file();
  SegmentSection out;
  const Tokens sh = in.next("the segment count");
  out.header_line = in.line();
  const int m = parse_count(sh[0], path, out.header_line, "segment");
  if (m == 0)
    throw InputError(path, out.header_line, "no segments: a .poly domain needs its boundary loops as segments");
  // "m 1": every segment line ends with its boundary marker (the ref of the mesh edges along it)
  out.has_markers = sh.size() > 1 && parse_count(sh[1], path, out.header_line, "boundary marker") > 0;
  check_declared_count(path, out.header_line, m, "segments", 1, in.bytes_left());
  out.ends.reserve(size_t(m) * 2);
  std::map<std::pair<int, int>, long> seen;
  for (int s = 0; s < m; ++s) {
    const Tokens t =
        in.next("the " + plural(m, "segment", "segments") + " announced (" + std::to_string(s) + " found)");
    read_segment(t, in.line(), vs, path, out, seen);
  }
  return out;
}

// "nh" then nh lines "id x y".
void read_holes(Lines& in, PolyFile& out) {
  const std::string& path = in.file();
  const Tokens hh = in.next("the hole count");
  const int nh = parse_count(hh[0], path, in.line(), "hole");
  check_declared_count(path, in.line(), nh, "holes", 1, in.bytes_left());
  for (int i = 0; i < nh; ++i) {
    const Tokens t = in.next("the " + plural(nh, "hole", "holes") + " announced (" + std::to_string(i) + " found)");
    const long line = in.line();
    if (t.size() < 3)
      throw InputError(path, line,
                       "expected a hole line 'number x y', got " + plural(long(t.size()), "value", "values"));
    parse_integer(t[0], path, line);
    out.holes.push_back(parse_finite(t[1], path, line, "coordinate"));
    out.holes.push_back(parse_finite(t[2], path, line, "coordinate"));
    out.hole_lines.push_back(line);
  }
}

// Regional attributes, "nr" then nr lines "id x y attribute [maximum area]": the refs of the regions' triangles
// (maximum areas are not used).
void read_regions(Lines& in, PolyFile& out) {
  const std::string& path = in.file();
  const Tokens rh = in.next("the regional attribute count");
  const int nr = parse_count(rh[0], path, in.line(), "region");
  check_declared_count(path, in.line(), nr, "regions", 1, in.bytes_left());
  for (int i = 0; i < nr; ++i) {
    const Tokens t = in.next("the " + plural(nr, "region", "regions") + " announced (" + std::to_string(i) + " found)");
    const long line = in.line();
    if (t.size() < 4)
      throw InputError(path, line,
                       "expected a region line 'number x y attribute [maximum area]', got " +
                           plural(long(t.size()), "value", "values"));
    parse_integer(t[0], path, line);
    const double x = parse_finite(t[1], path, line, "coordinate"), y = parse_finite(t[2], path, line, "coordinate");
    const double a = parse_finite(t[3], path, line, "coordinate");
    if (a != std::round(a) || std::abs(a) > 1e9)
      throw InputError(path, line,
                       "regional attribute " + str(t[3]) + ": expected an integer (it becomes the triangles' ref)");
    out.features.regions.insert(out.features.regions.end(), {x, y, a});
  }
}

// No two segments may meet but at a shared vertex, no vertex may lie on a segment it does not end, and no hole
// point on a segment.
void check_graph(const VertexSection& vs, const SegmentSection& ss, const PolyFile& pf, const std::string& path) {
  const int n = vs.count(), m = ss.count();
  auto seg_text = [&](int s) {
    return "segment " + std::to_string(s + 1) + " (line " + std::to_string(ss.lines[size_t(s)]) + ", from " +
           vs.text(ss.ends[size_t(2 * s)]) + " to " + vs.text(ss.ends[size_t(2 * s + 1)]) + ")";
  };
  // the segments, then every vertex as a lone point (one lying on a segment it does not end is refused)
  std::vector<P> points(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) points[size_t(v)] = vs.point(v);
  std::vector<std::array<int, 2>> ends;
  for (int s = 0; s < m; ++s) ends.push_back({ss.ends[size_t(2 * s)], ss.ends[size_t(2 * s + 1)]});
  for (int v = 0; v < n; ++v) ends.push_back({v, v});
  const auto [a, b] = geometry2d::first_meeting(points, ends, [](int, int) { return true; });
  if (a >= m || b >= m) {  // a vertex against a segment
    const int v = (a >= m ? a : b) - m, s = a >= m ? b : a;
    throw InputError(vs.file, vs.lines[size_t(v)],
                     vs.text(v) + " lies on " + seg_text(s) + " (segments may meet only at their end vertices)");
  }
  if (a >= 0) {
    const int s = std::min(a, b), t = std::max(a, b);
    throw InputError(path, ss.lines[size_t(t)],
                     seg_text(t) + " meets " + seg_text(s) + " other than at a shared end vertex");
  }
  for (size_t h = 0; h < pf.hole_lines.size(); ++h) {
    const P p{pf.holes[2 * h], pf.holes[2 * h + 1]};
    for (int s = 0; s < m; ++s)
      if (geometry2d::segments_intersect(vs.point(ss.ends[size_t(2 * s)]).data(),
                                         vs.point(ss.ends[size_t(2 * s + 1)]).data(), p.data(), p.data()))
        throw InputError(path, pf.hole_lines[h],
                         "hole " + std::to_string(h + 1) + " at " + point_text(p) + " lies on segment " +
                             std::to_string(s + 1) + " (line " + std::to_string(ss.lines[size_t(s)]) + ")");
  }
}

// Triangle's reading of a planar straight-line graph whose segments meet only at shared end vertices: the
// domain is the union of the bounded faces (PlanarFaces), minus the faces holding a hole point.
struct PslgRegions {
  std::vector<char> left_in, right_in;  // per segment: the face on its left / right is in the domain
  std::vector<char> point_in;           // per vertex: in the domain (meaningful for vertices on no segment)
  bool any_face = false;                // the segments enclose at least one region
};

PslgRegions pslg_regions(const std::vector<double>& xy, const std::vector<int>& segments,
                         const std::vector<double>& holes) {
  const int n = int(xy.size() / 2), m = int(segments.size() / 2);
  const PlanarFaces faces(xy, segments);
  std::vector<char> in(size_t(faces.cycles()), 0);
  for (int f : faces.bounded()) in[size_t(f)] = 1;
  for (size_t k = 0; k + 1 < holes.size(); k += 2) {
    const int f = faces.face_around({holes[k], holes[k + 1]});
    if (f >= 0) in[size_t(f)] = 0;
  }
  PslgRegions r;
  r.any_face = !faces.bounded().empty();
  r.left_in.resize(size_t(m));
  r.right_in.resize(size_t(m));
  auto face_in = [&](int f) { return f >= 0 && in[size_t(f)]; };
  for (int s = 0; s < m; ++s) {
    r.left_in[size_t(s)] = face_in(faces.face_left(2 * s));
    r.right_in[size_t(s)] = face_in(faces.face_left(2 * s + 1));
  }
  std::vector<char> on_segment(size_t(n), 0);
  for (int v : segments) on_segment[size_t(v)] = 1;
  r.point_in.resize(size_t(n));
  for (int v = 0; v < n; ++v)
    r.point_in[size_t(v)] =
        !on_segment[size_t(v)] && face_in(faces.face_around({xy[size_t(2 * v)], xy[size_t(2 * v + 1)]}));
  return r;
}

// The constraints: chains of interior segments between vertices on other than two of them (or on the
// boundary), then the closed chains left; and the vertices on no segment inside the domain.
void constraint_chains(const VertexSection& vs, const std::vector<int>& boundary, const std::vector<int>& interior,
                       const std::vector<int>& all_segments, const PslgRegions& regions, PolyFile& out) {
  const int n = vs.count();
  std::vector<std::vector<std::pair<int, int>>> inc(static_cast<size_t>(n));  // (other end, segment)
  const int mi = int(interior.size() / 2);
  for (int s = 0; s < mi; ++s) {
    inc[size_t(interior[size_t(2 * s)])].push_back({interior[size_t(2 * s + 1)], s});
    inc[size_t(interior[size_t(2 * s + 1)])].push_back({interior[size_t(2 * s)], s});
  }
  std::vector<char> on_boundary(size_t(n), 0), used(size_t(mi), 0);
  for (int v : boundary) on_boundary[size_t(v)] = 1;
  auto stop = [&](int v) { return inc[size_t(v)].size() != 2 || on_boundary[size_t(v)]; };
  auto walk = [&](int start, int s0) {
    std::vector<double> flat{vs.point(start).x, vs.point(start).y};
    int v = start, s = s0;
    while (true) {
      used[size_t(s)] = 1;
      const int a = interior[size_t(2 * s)], b = interior[size_t(2 * s + 1)];
      v = a == v ? b : a;
      flat.insert(flat.end(), {vs.point(v).x, vs.point(v).y});
      if (v == start || stop(v)) break;
      const auto& e = inc[size_t(v)];
      s = e[0].second == s ? e[1].second : e[0].second;
    }
    out.features.curves.push_back(std::move(flat));
  };
  for (int v = 0; v < n; ++v)
    if (!inc[size_t(v)].empty() && stop(v))
      for (const auto& [other, s] : inc[size_t(v)])
        if (!used[size_t(s)]) walk(v, s);
  for (int s = 0; s < mi; ++s)
    if (!used[size_t(s)]) walk(interior[size_t(2 * s)], s);
  std::vector<char> touched(size_t(n), 0);
  for (int v : all_segments) touched[size_t(v)] = 1;
  for (int v = 0; v < n; ++v)
    if (!touched[size_t(v)] && regions.point_in[size_t(v)])
      out.features.points.insert(out.features.points.end(), {vs.point(v).x, vs.point(v).y});
}

// The segments split by the sides the domain is on: the boundary (one side), the constraints (both), and the
// count of those with the domain on neither side (dropped); then the boundary loops and the constraints.
void interpret_graph(const VertexSection& vs, const SegmentSection& ss, const std::string& path, PolyFile& out) {
  const int m = ss.count();
  const PslgRegions regions = pslg_regions(vs.coords, ss.ends, out.holes);
  std::vector<int> boundary, interior;
  for (int s = 0; s < m; ++s) {
    const bool l = regions.left_in[size_t(s)], r = regions.right_in[size_t(s)];
    const std::array<int, 2> e{ss.ends[size_t(2 * s)], ss.ends[size_t(2 * s + 1)]};
    if (l && r)
      interior.insert(interior.end(), e.begin(), e.end());
    else if (l || r)
      boundary.insert(boundary.end(), e.begin(), e.end());
    else
      ++out.dropped_segments;
  }
  if (boundary.empty())
    throw InputError(
        path, ss.header_line,
        out.hole_lines.empty() || !regions.any_face
            ? "the segments enclose no region (a .poly domain is the area its segments enclose, minus its holes)"
            : "every region the segments enclose holds a hole point: the domain is empty");
  const LoopAssembly la = assemble_loops(vs.count(), boundary, true);
  if (!la.ok())
    throw InputError(vs.file, vs.lines[size_t(la.bad_point)],
                     vs.text(la.bad_point) + " is on " +
                         plural(la.bad_degree, "boundary segment", "boundary segments") +
                         ": boundary loops that touch at a vertex are not supported");
  constraint_chains(vs, boundary, interior, ss.ends, regions, out);
  for (const auto& loop : la.loops) {
    std::vector<double> flat;
    std::vector<int> ids;
    std::vector<long> lines;
    for (int p : loop) {
      flat.push_back(vs.coords[size_t(2 * p)]);
      flat.push_back(vs.coords[size_t(2 * p + 1)]);
      ids.push_back(int(vs.base + p));
      lines.push_back(vs.lines[size_t(p)]);
    }
    out.loops.push_back(std::move(flat));
    out.loop_vertices.push_back(std::move(ids));
    out.loop_lines.push_back(std::move(lines));
  }
}

}  // namespace

PolyFile read_poly_file(const std::string& path) { return parse_poly_file(path, read_file_contents(path)); }

PolyFile parse_poly_file(const std::string& path, const std::string& text) {
  Lines in(text, path);
  if (in.done()) throw InputError(path, 0, "empty file");
  const Tokens header = in.next("the vertex count");
  const long header_line = in.line();
  const VertexSection vs = parse_count(header[0], path, header_line, "vertex") == 0
                               ? sibling_node_vertices(path, header, header_line)
                               : read_vertices(in, header);
  if (vs.count() == 0) throw InputError(vs.file, header_line, "no vertices");
  {  // a domain too large or too small for doubles, refused before any area is computed
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int v = 0; v < vs.count(); ++v)
      for (int c = 0; c < 2; ++c)
        lo[c] = std::min(lo[c], vs.coords[size_t(2 * v + c)]), hi[c] = std::max(hi[c], vs.coords[size_t(2 * v + c)]);
    const std::string why = domain_extent_problem(lo, hi, 2);
    if (!why.empty()) throw InputError(vs.file, header_line, why);
  }
  const SegmentSection ss = read_segments(in, vs);
  PolyFile out;
  if (!in.done()) {
    read_holes(in, out);
    if (!in.done()) read_regions(in, out);
  }
  check_graph(vs, ss, out, path);
  interpret_graph(vs, ss, path, out);
  out.vertex_file = vs.file;
  if (ss.has_markers)
    for (int s = 0; s < ss.count(); ++s) {
      const P a = vs.point(ss.ends[size_t(2 * s)]), b = vs.point(ss.ends[size_t(2 * s + 1)]);
      out.features.segment_refs.insert(out.features.segment_refs.end(),
                                       {a.x, a.y, b.x, b.y, double(ss.markers[size_t(s)])});
    }
  return out;
}

std::vector<double> parse_polygon_vertices(const std::string& path, const std::string& text,
                                           std::vector<long>* lines_out) {
  TextCursor cur(text, '#', 1, ",;");
  bool any = cur.next_line();
  if (any && lower_extension(path) == ".csv" &&
      std::none_of(cur.tokens().begin(), cur.tokens().end(), [](std::string_view t) { return is_number(t); }))
    any = cur.next_line();  // a header line of column names ("x,y")
  if (!any) throw InputError(path, 0, "empty polygon: the file lists no vertices");
  std::vector<double> coords;
  do {
    const Tokens& t = cur.tokens();
    const long line = cur.line();
    if (t.size() != 2) {
      for (std::string_view token : t) parse_number(token, path, line);
      throw InputError(path, line,
                       "expected 2 coordinates 'x y' per line, got " + plural(long(t.size()), "value", "values"));
    }
    coords.push_back(parse_finite(t[0], path, line, "coordinate"));
    coords.push_back(parse_finite(t[1], path, line, "coordinate"));
    if (lines_out) lines_out->push_back(line);
  } while (cur.next_line());
  return coords;
}

std::vector<double> read_polygon_vertices(const std::string& path, std::vector<long>* lines) {
  return parse_polygon_vertices(path, read_file_contents(path), lines);
}

std::unique_ptr<Domain> read_polygon_domain(const std::string& path, const PolygonFeatures& extra) {
  const std::string ext = lower_extension(path);
  if (ext == ".poly") {
    PolyFile pf = read_poly_file(path);
    pf.features.add(extra);
    VertexNamer namer = [&](int loop, int index) {
      // vertices come from the sibling .node file when the .poly lists none
      const std::string where = pf.vertex_file != path ? pf.vertex_file + " line " : "line ";
      return "vertex " + std::to_string(pf.loop_vertices[size_t(loop)][size_t(index)]) + " (" + where +
             std::to_string(pf.loop_lines[size_t(loop)][size_t(index)]) + ")";
    };
    return make_polygon_domain(pf.loops, path, namer, pf.features);
  }
  if (ext == ".xy" || ext == ".txt" || ext == ".csv") {
    std::vector<long> lines;
    std::vector<double> coords = read_polygon_vertices(path, &lines);
    VertexNamer namer = [&](int, int index) {
      return "vertex " + std::to_string(index + 1) + " (line " + std::to_string(lines[size_t(index)]) + ")";
    };
    return make_polygon_domain({std::move(coords)}, path, namer, extra);
  }
  throw InputError(path, 0, "not a polygon file (expected .poly, .xy, .txt or .csv)");
}

}  // namespace hot
