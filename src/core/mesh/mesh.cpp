#include "hot/core/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hot/core/error.hpp"
#include "hot/core/geometry.hpp"
#include "hot/core/predicates.hpp"

namespace hot {

std::string optional_fields_problem(const Mesh& mesh) {
  std::ostringstream msg;
  const int n = mesh.num_vertices(), m = mesh.num_simplices();
  if (!mesh.vertex_refs.empty() && mesh.vertex_refs.size() != size_t(n)) {
    msg << "mesh has " << n << " vertices but " << mesh.vertex_refs.size() << " vertex refs";
    return msg.str();
  }
  if (!mesh.simplex_refs.empty() && mesh.simplex_refs.size() != size_t(m)) {
    msg << "mesh has " << m << " simplices but " << mesh.simplex_refs.size() << " simplex refs";
    return msg.str();
  }
  if (!mesh.simplex_entities.empty() && mesh.simplex_entities.size() != size_t(m)) {
    msg << "mesh has " << m << " simplices but " << mesh.simplex_entities.size() << " simplex entities";
    return msg.str();
  }
  if (mesh.boundary_faces.size() % size_t(mesh.dim) != 0)
    return "boundary face array size is not a multiple of the face size";
  const int k = mesh.num_boundary_faces();
  if (!mesh.boundary_face_refs.empty() && mesh.boundary_face_refs.size() != size_t(k)) {
    msg << "mesh has " << k << " boundary faces but " << mesh.boundary_face_refs.size() << " boundary face refs";
    return msg.str();
  }
  if (!mesh.boundary_face_entities.empty() && mesh.boundary_face_entities.size() != size_t(k)) {
    msg << "mesh has " << k << " boundary faces but " << mesh.boundary_face_entities.size()
        << " boundary face entities";
    return msg.str();
  }
  for (size_t i = 0; i < mesh.boundary_faces.size(); ++i)
    if (mesh.boundary_faces[i] < 0 || mesh.boundary_faces[i] >= n) {
      msg << "boundary face " << i / size_t(mesh.dim) << " refers to vertex " << mesh.boundary_faces[i]
          << ", outside 0.." << n - 1;
      return msg.str();
    }
  return {};
}

std::string mesh_problem(const Mesh& mesh) {
  std::ostringstream msg;
  if (mesh.dim < 2 || mesh.dim > 3 || mesh.ambient_dim < 2 || mesh.ambient_dim > 3 || mesh.dim > mesh.ambient_dim) {
    msg << "unsupported dimensions: simplices of dimension " << mesh.dim << " in R^" << mesh.ambient_dim;
    return msg.str();
  }
  if (mesh.positions.size() % size_t(mesh.ambient_dim) != 0)
    return "position array size is not a multiple of the dimension";
  const int n = mesh.num_vertices();
  if (!mesh.weights.empty() && int(mesh.weights.size()) != n) {
    msg << "mesh has " << n << " vertices but " << mesh.weights.size() << " weights";
    return msg.str();
  }
  if (mesh.simplices.size() % size_t(mesh.dim + 1) != 0)
    return "simplex array size is not a multiple of the simplex size";
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < mesh.ambient_dim; ++c)
      if (!std::isfinite(mesh.point(i)[c])) {
        msg << "vertex " << i << " has a non-finite coordinate";
        return msg.str();
      }
  for (size_t i = 0; i < mesh.weights.size(); ++i)
    if (!std::isfinite(mesh.weights[i])) {
      msg << "vertex " << i << " has a non-finite weight";
      return msg.str();
    }
  const int m = mesh.num_simplices(), s = mesh.simplex_size();
  if (const std::string p = optional_fields_problem(mesh); !p.empty()) return p;
  std::vector<double> pts(size_t(s * mesh.ambient_dim));
  for (int t = 0; t < m; ++t) {
    const int* v = mesh.simplex(t);
    for (int a = 0; a < s; ++a) {
      if (v[a] < 0 || v[a] >= n) {
        msg << "simplex " << t << " refers to vertex " << v[a] << ", outside 0.." << n - 1;
        return msg.str();
      }
      for (int b = 0; b < a; ++b)
        if (v[a] == v[b]) {
          msg << "simplex " << t << " repeats vertex " << v[a];
          return msg.str();
        }
      std::copy_n(mesh.point(v[a]), mesh.ambient_dim, pts.begin() + a * mesh.ambient_dim);
    }
    // predicates.hpp's test: the one the energies, the circumcentres and the optimiser make
    if (is_degenerate_simplex(mesh.dim, mesh.ambient_dim, pts.data())) {
      msg << "simplex " << t << " is degenerate (volume " << simplex_volume(mesh.ambient_dim, mesh.dim, pts.data())
          << ")";
      return msg.str();
    }
  }
  return {};
}

void validate_mesh(const Mesh& mesh, const std::string& source) {
  const std::string problem = mesh_problem(mesh);
  if (!problem.empty()) throw GeometryError(source + ": " + problem);
}

std::vector<std::pair<int, int>> mesh_edges(const Mesh& mesh) { return simplex_edges(mesh.simplices, mesh.dim + 1); }

std::vector<std::pair<int, int>> simplex_edges(std::span<const int> simplices, int vertices_per_simplex) {
  const size_t s = size_t(vertices_per_simplex);
  std::vector<std::pair<int, int>> edges;
  if (s < 2 || simplices.empty()) return edges;
  const auto [lowest, highest] = std::minmax_element(simplices.begin(), simplices.end());
  if (*lowest < 0) {  // not a mesh's indices (never from hot's own meshes): sorted the plain way
    for (size_t t = 0; t + s <= simplices.size(); t += s)
      for (size_t a = 0; a < s; ++a)
        for (size_t b = a + 1; b < s; ++b)
          edges.emplace_back(std::min(simplices[t + a], simplices[t + b]),
                             std::max(simplices[t + a], simplices[t + b]));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    return edges;
  }
  const int n = *highest + 1;
  // every edge (a < b) under a: counts, offsets, then the b's
  std::vector<size_t> start(size_t(n) + 1, 0);
  for (size_t t = 0; t + s <= simplices.size(); t += s)
    for (size_t a = 0; a < s; ++a)
      for (size_t b = a + 1; b < s; ++b) ++start[size_t(std::min(simplices[t + a], simplices[t + b])) + 1];
  for (size_t i = 0; i < size_t(n); ++i) start[i + 1] += start[i];
  std::vector<int> other(start[size_t(n)]);
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t + s <= simplices.size(); t += s)
    for (size_t a = 0; a < s; ++a)
      for (size_t b = a + 1; b < s; ++b) {
        const int u = simplices[t + a], v = simplices[t + b];
        other[fill[size_t(std::min(u, v))]++] = std::max(u, v);
      }
  edges.reserve(other.size() / 2);
  for (int a = 0; a < n; ++a) {
    const auto first = other.begin() + long(start[size_t(a)]), last = other.begin() + long(start[size_t(a) + 1]);
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) edges.emplace_back(a, *it);
  }
  return edges;
}

int count_unreferenced_vertices(const Mesh& mesh) {
  std::vector<char> used(size_t(mesh.num_vertices()), 0);
  for (int v : mesh.simplices)
    if (v >= 0 && v < mesh.num_vertices()) used[size_t(v)] = 1;
  return int(std::count(used.begin(), used.end(), 0));
}

Mesh permute_vertices(const Mesh& mesh, const std::vector<int>& order) {
  const int n = mesh.num_vertices(), d = mesh.ambient_dim;
  if (order.size() != size_t(n))
    throw Error("permute_vertices: the order has " + std::to_string(order.size()) + " entries for " +
                std::to_string(n) + " vertices");
  std::vector<int> new_index(size_t(n), -1);
  for (int i = 0; i < n; ++i) {
    const int old = order[size_t(i)];
    if (old < 0 || old >= n || new_index[size_t(old)] != -1) throw Error("permute_vertices: not a permutation");
    new_index[size_t(old)] = i;
  }
  Mesh out = mesh;
  for (int i = 0; i < n; ++i) {
    const size_t old = size_t(order[size_t(i)]);
    std::copy_n(mesh.positions.begin() + long(old * size_t(d)), d, out.positions.begin() + long(size_t(i) * size_t(d)));
    if (!mesh.weights.empty()) out.weights[size_t(i)] = mesh.weights[old];
    if (!mesh.vertex_refs.empty()) out.vertex_refs[size_t(i)] = mesh.vertex_refs[old];
  }
  for (int& v : out.simplices) v = new_index[size_t(v)];
  for (int& v : out.boundary_faces) v = new_index[size_t(v)];
  return out;
}

int orient_positively(Mesh& mesh) {
  if (mesh.ambient_dim != mesh.dim) return 0;
  const int s = mesh.simplex_size(), d = mesh.dim;
  int flipped = 0;
  std::vector<double> pts(size_t(s * d));
  for (int t = 0; t < mesh.num_simplices(); ++t) {
    int* v = mesh.simplices.data() + size_t(s) * size_t(t);
    for (int a = 0; a < s; ++a) std::copy_n(mesh.point(v[a]), d, pts.begin() + a * d);
    if (signed_volume(d, pts.data()) < 0) {
      std::swap(v[0], v[1]);
      ++flipped;
    }
  }
  return flipped;
}

}  // namespace hot
