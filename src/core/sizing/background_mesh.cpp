// Sizing fields on a background mesh: per-vertex sizes (a Medit .sol beside the mesh, SolAtVertices, one
// scalar per vertex), interpolated linearly (P1) in the simplex that contains the point, and the nearest
// vertex's size outside the mesh. Point location: a uniform grid of buckets over the mesh's bounding box,
// each bucket listing the simplices whose bounding boxes meet it; the nearest vertex: a second grid of the
// vertices searched in rings of buckets. Flat arrays only (no CGAL in hot::core).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/core/io.hpp"
#include "../io/io_internal.hpp"
#include "sizing_internal.hpp"

namespace hot::detail {

namespace {

std::string sibling_sol(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + ".sol";
  return path.substr(0, dot) + ".sol";
}

bool iequals(const std::string& a, const char* b) {
  const std::string bs(b);
  if (a.size() != bs.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(bs[i]))) return false;
  return true;
}

// The sizes of a Medit .sol file: MeshVersionFormatted / Dimension / SolAtVertices N, "1 1" (one scalar
// field), N values, End; '#' starts a comment. Every size must be finite and > 0.
std::vector<double> read_sizes(const std::string& path, int expected_vertices) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the sizes of the background mesh (a .sol file beside it is needed)");
  struct Token {
    std::string text;
    long line;
  };
  std::vector<Token> tokens;
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string w;
    while (words >> w) tokens.push_back({w, number});
  }
  size_t i = 0;
  auto next = [&](const char* what) -> const Token& {
    if (i >= tokens.size())
      throw InputError(path, tokens.empty() ? 0 : tokens.back().line, std::string("file ends before ") + what);
    return tokens[i++];
  };
  auto integer = [&](const Token& t, const char* what) {
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (ec != std::errc() || ptr != t.text.data() + t.text.size())
      throw InputError(path, t.line, std::string("expected ") + what + ", got '" + t.text + "'");
    return v;
  };
  while (i < tokens.size()) {
    const Token& key = tokens[i++];
    if (iequals(key.text, "End")) break;
    if (iequals(key.text, "MeshVersionFormatted") || iequals(key.text, "Dimension")) {
      integer(next("the value of the keyword"), "an integer after the keyword");
      continue;
    }
    if (!iequals(key.text, "SolAtVertices"))
      throw InputError(path, key.line, "expected MeshVersionFormatted, Dimension, SolAtVertices or End, got '" + key.text + "'");
    const Token& count = next("the number of sizes");
    const long long n = integer(count, "the number of sizes");
    const long long fields = integer(next("the number of fields"), "the number of fields per vertex");
    const Token& type_token = next("the field type");
    const long long type = integer(type_token, "the field type");
    if (fields != 1 || type != 1)
      throw InputError(path, type_token.line, "expected one scalar per vertex (\"1 1\"), got " + std::to_string(fields) +
                                                  " field(s) of type " + std::to_string(type));
    if (n != expected_vertices)
      throw InputError(path, count.line, "has " + std::to_string(n) + " sizes but the background mesh has " +
                                             std::to_string(expected_vertices) + " vertices");
    std::vector<double> sizes(static_cast<size_t>(n));
    for (long long k = 0; k < n; ++k) {
      const Token& t = next("all the sizes announced");
      double v = 0;
      const auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
      if (ec != std::errc() || ptr != t.text.data() + t.text.size())
        throw InputError(path, t.line, "expected the size of vertex " + std::to_string(k + 1) + ", got '" + t.text + "'");
      if (!std::isfinite(v) || !(v > 0))
        throw InputError(path, t.line, "the size of vertex " + std::to_string(k + 1) + " is " + t.text +
                                           ": sizes must be positive and finite");
      sizes[size_t(k)] = v;
    }
    return sizes;
  }
  throw InputError(path, 0, "no SolAtVertices section (the sizes of the background mesh)");
}

// "1,234"
std::string with_commas(long long n) {
  std::string s = std::to_string(n), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

// A uniform grid of buckets over a box, each listing items (CSR).
struct BucketGrid {
  int dim = 2;
  double lo[3] = {0, 0, 0}, cell = 1;
  int n[3] = {1, 1, 1};
  std::vector<int> offset, entry;

  void setup(int d, const double* box_lo, const double* box_hi, long long items) {
    dim = d;
    double extent = 0, volume = 1;
    for (int c = 0; c < d; ++c) extent = std::max(extent, box_hi[c] - box_lo[c]);
    if (!(extent > 0)) extent = 1;
    for (int c = 0; c < d; ++c) volume *= std::max(box_hi[c] - box_lo[c], 1e-6 * extent);
    // about one item per bucket
    cell = std::pow(volume / double(std::max<long long>(items, 1)), 1.0 / d);
    for (int c = 0; c < d; ++c) {
      lo[c] = box_lo[c];
      n[c] = std::clamp(int(std::ceil((box_hi[c] - box_lo[c]) / cell)), 1, 4096);
    }
  }
  int coordinate(int c, double x) const { return std::clamp(int(std::floor((x - lo[c]) / cell)), 0, n[c] - 1); }
  int index(const int* k) const { return k[0] + n[0] * (k[1] + n[1] * (dim == 3 ? k[2] : 0)); }
  int count() const { return n[0] * n[1] * (dim == 3 ? n[2] : 1); }
  // Fills the buckets: ranges(item, klo, khi) gives the bucket range of each item.
  template <class Ranges>
  void fill(int items, Ranges&& ranges) {
    offset.assign(size_t(count()) + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int> cursor;
      if (pass == 1) {
        for (int b = 0; b < count(); ++b) offset[size_t(b) + 1] += offset[size_t(b)];
        entry.resize(size_t(offset.back()));
        cursor.assign(offset.begin(), offset.end() - 1);
      }
      for (int t = 0; t < items; ++t) {
        int klo[3] = {0, 0, 0}, khi[3] = {0, 0, 0}, k[3];
        ranges(t, klo, khi);
        for (k[2] = klo[2]; k[2] <= khi[2]; ++k[2])
          for (k[1] = klo[1]; k[1] <= khi[1]; ++k[1])
            for (k[0] = klo[0]; k[0] <= khi[0]; ++k[0]) {
              const int b = index(k);
              if (pass == 0) ++offset[size_t(b) + 1];
              else entry[size_t(cursor[size_t(b)]++)] = t;
            }
      }
    }
  }
};

class BackgroundMeshSizing final : public SizingField {
 public:
  BackgroundMeshSizing(const std::string& path, int dim) : path_(path), dim_(dim) {
    const std::string sol = sibling_sol(path);
    // the mesh first (read_mesh also reads the .sol, as weights: it is given the .sol explicitly so that no
    // checksum of the pair is asked for; its values are read again below, as sizes, with their own messages)
    Mesh mesh;
    if (!std::ifstream(path)) mesh = read_mesh(path);  // throws the reader's own "cannot open" error
    {
      std::ifstream probe(sol);
      if (!probe)
        throw InputError(sol, 0, "cannot open the sizes of the background mesh " + path +
                                     " (expected a Medit .sol, SolAtVertices, one size per vertex, beside it)");
    }
    try {
      ReadOptions options;
      options.weights_file = sol;
      mesh = read_mesh(path, options);
    } catch (const InputError& e) {
      if (e.file() != sol) throw;
      mesh = read_mesh_without_sol(path);
    }
    if (mesh.dim != dim || mesh.ambient_dim != dim)
      throw InputError(path, 0, "background mesh of dimension " + std::to_string(mesh.dim) + " in R^" +
                                    std::to_string(mesh.ambient_dim) + ", but the sizes are asked for a " +
                                    std::to_string(dim) + "D domain (expected " + (dim == 2 ? "triangles in the plane" : "tetrahedra") + ")");
    if (mesh.num_simplices() == 0) throw InputError(path, 0, "the background mesh has no " + std::string(dim == 2 ? "triangles" : "tetrahedra"));
    positions_ = mesh.positions;
    simplices_ = mesh.simplices;
    sizes_ = read_sizes(sol, mesh.num_vertices());
    build();
  }
  int dim() const override { return dim_; }
  double size(const double* x) const override {
    double g[3];
    return size_and_gradient(x, g);
  }
  double size_and_gradient(const double* x, double* gradient) const override {
    const int d = dim_, s = d + 1;
    int k[3] = {0, 0, 0};
    for (int c = 0; c < d; ++c) k[c] = simplex_grid_.coordinate(c, x[c]);
    bool in_box = true;
    for (int c = 0; c < d; ++c) in_box = in_box && x[c] >= box_lo_[c] && x[c] <= box_hi_[c];
    if (in_box) {
      const int b = simplex_grid_.index(k);
      for (int j = simplex_grid_.offset[size_t(b)]; j < simplex_grid_.offset[size_t(b) + 1]; ++j) {
        const int t = simplex_grid_.entry[size_t(j)];
        double lambda[4];
        barycentric(t, x, lambda);
        bool inside = true;
        for (int a = 0; a < s; ++a) inside = inside && lambda[a] >= -1e-12;
        if (!inside) continue;
        double h = 0;
        for (int a = 0; a < s; ++a) h += lambda[a] * sizes_[size_t(simplices_[size_t(s * t + a)])];
        for (int c = 0; c < d; ++c) gradient[c] = gradient_[size_t(d * t + c)];
        return h;
      }
    }
    for (int c = 0; c < d; ++c) gradient[c] = 0;
    return sizes_[size_t(nearest_vertex(x))];
  }
  std::string description() const override {
    return "background mesh " + path_ + " (" + with_commas(static_cast<long long>(sizes_.size())) + " vertices)";
  }

 private:
  // The mesh alone, its .sol not read (when read_mesh refused the .sol, whose problem read_sizes then reports
  // in terms of sizes).
  static Mesh read_mesh_without_sol(const std::string& path) {
    const std::string ext = path.size() >= 5 ? path.substr(path.size() - 5) : "";
    if (iequals(ext, ".node") || (path.size() >= 4 && iequals(path.substr(path.size() - 4), ".ele")))
      return io_detail::read_tetgen(path).mesh;
    return io_detail::read_mesh_bytes(path, io_detail::read_file_contents(path)).mesh;
  }

  void barycentric(int t, const double* x, double* lambda) const {
    const int d = dim_;
    const double* p0 = &positions_[size_t(d) * size_t(simplices_[size_t((d + 1) * t)])];
    const double* M = &inverse_[size_t(d * d * t)];
    double sum = 0;
    for (int a = 0; a < d; ++a) {
      double l = 0;
      for (int c = 0; c < d; ++c) l += M[d * a + c] * (x[c] - p0[c]);
      lambda[a + 1] = l;
      sum += l;
    }
    lambda[0] = 1 - sum;
  }

  int nearest_vertex(const double* x) const {
    const int d = dim_;
    int k0[3] = {0, 0, 0};
    for (int c = 0; c < d; ++c) k0[c] = vertex_grid_.coordinate(c, x[c]);
    double best = std::numeric_limits<double>::infinity();
    int best_vertex = -1;
    const int max_ring = *std::max_element(vertex_grid_.n, vertex_grid_.n + d);
    for (int r = 0; r <= max_ring; ++r) {
      int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, k[3];
      for (int c = 0; c < d; ++c) lo[c] = k0[c] - r, hi[c] = k0[c] + r;
      for (k[2] = lo[2]; k[2] <= hi[2]; ++k[2])
        for (k[1] = lo[1]; k[1] <= hi[1]; ++k[1])
          for (k[0] = lo[0]; k[0] <= hi[0]; ++k[0]) {
            bool on_ring = false, valid = true;
            for (int c = 0; c < d; ++c) {
              on_ring = on_ring || k[c] == lo[c] || k[c] == hi[c];
              valid = valid && k[c] >= 0 && k[c] < vertex_grid_.n[c];
            }
            if (!on_ring || !valid) continue;
            const int b = vertex_grid_.index(k);
            for (int j = vertex_grid_.offset[size_t(b)]; j < vertex_grid_.offset[size_t(b) + 1]; ++j) {
              const int v = vertex_grid_.entry[size_t(j)];
              double dist = 0;
              for (int c = 0; c < d; ++c) dist += (x[c] - positions_[size_t(d * v + c)]) * (x[c] - positions_[size_t(d * v + c)]);
              if (dist < best || (dist == best && v < best_vertex)) best = dist, best_vertex = v;
            }
          }
      // every bucket of ring r + 1 is at least r buckets away
      if (best_vertex >= 0 && double(r) * vertex_grid_.cell > std::sqrt(best)) break;
    }
    return best_vertex;
  }

  void build() {
    const int d = dim_, s = d + 1, m = int(simplices_.size() / size_t(s)), n = int(sizes_.size());
    for (int c = 0; c < d; ++c) box_lo_[c] = std::numeric_limits<double>::infinity(), box_hi_[c] = -box_lo_[c];
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < d; ++c) {
        box_lo_[c] = std::min(box_lo_[c], positions_[size_t(d * v + c)]);
        box_hi_[c] = std::max(box_hi_[c], positions_[size_t(d * v + c)]);
      }
    // per simplex: the inverse of the edge matrix E (columns p_a - p_0), so lambda_{1..d} = E^-1 (x - p_0),
    // and the P1 gradient sum_a (h_a - h_0) grad lambda_a (the rows of E^-1)
    inverse_.resize(size_t(d * d * m));
    gradient_.resize(size_t(d * m));
    for (int t = 0; t < m; ++t) {
      const int* v = &simplices_[size_t(s * t)];
      double E[3][3] = {}, inv[3][3] = {};
      for (int a = 1; a <= d; ++a)
        for (int c = 0; c < d; ++c) E[c][a - 1] = positions_[size_t(d * v[a] + c)] - positions_[size_t(d * v[0] + c)];
      double det;
      if (d == 2) {
        det = E[0][0] * E[1][1] - E[0][1] * E[1][0];
        inv[0][0] = E[1][1] / det, inv[0][1] = -E[0][1] / det, inv[1][0] = -E[1][0] / det, inv[1][1] = E[0][0] / det;
      } else {
        det = E[0][0] * (E[1][1] * E[2][2] - E[1][2] * E[2][1]) - E[0][1] * (E[1][0] * E[2][2] - E[1][2] * E[2][0]) +
              E[0][2] * (E[1][0] * E[2][1] - E[1][1] * E[2][0]);
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            // inv = adj(E) / det, adj[r][c] = cofactor[c][r]
            const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
            inv[r][c] = (E[r1][c1] * E[r2][c2] - E[r1][c2] * E[r2][c1]) / det;
          }
      }
      if (!std::isfinite(det) || det == 0 || !std::isfinite(inv[0][0]))
        throw InputError(path_, 0, "simplex " + std::to_string(t + 1) + " of the background mesh is degenerate");
      for (int a = 0; a < d; ++a)
        for (int c = 0; c < d; ++c) inverse_[size_t(d * d * t + d * a + c)] = inv[a][c];
      for (int c = 0; c < d; ++c) {
        double g = 0;
        for (int a = 1; a <= d; ++a) g += (sizes_[size_t(v[a])] - sizes_[size_t(v[0])]) * inv[a - 1][c];
        gradient_[size_t(d * t + c)] = g;
      }
    }
    simplex_grid_.setup(d, box_lo_, box_hi_, m);
    simplex_grid_.fill(m, [&](int t, int* klo, int* khi) {
      for (int c = 0; c < d; ++c) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int a = 0; a < s; ++a) {
          const double p = positions_[size_t(d * simplices_[size_t(s * t + a)] + c)];
          lo = std::min(lo, p), hi = std::max(hi, p);
        }
        klo[c] = simplex_grid_.coordinate(c, lo), khi[c] = simplex_grid_.coordinate(c, hi);
      }
    });
    vertex_grid_.setup(d, box_lo_, box_hi_, n);
    vertex_grid_.fill(n, [&](int v, int* klo, int* khi) {
      for (int c = 0; c < d; ++c) klo[c] = khi[c] = vertex_grid_.coordinate(c, positions_[size_t(d * v + c)]);
    });
  }

  std::string path_;
  int dim_;
  std::vector<double> positions_, sizes_, inverse_, gradient_;
  std::vector<int> simplices_;
  double box_lo_[3] = {0, 0, 0}, box_hi_[3] = {0, 0, 0};
  BucketGrid simplex_grid_, vertex_grid_;
};

}  // namespace

std::unique_ptr<SizingField> make_background_sizing(const std::string& path, int dim) {
  return std::make_unique<BackgroundMeshSizing>(path, dim);
}

}  // namespace hot::detail
