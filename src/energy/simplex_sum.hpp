#pragma once
// Internal: the mesh-level driver of every per-simplex energy (HOT_{2,2}, HOT_{1,1}): a parallel sum over
// the top simplices in fixed chunks (the total does not depend on the thread count) and a per-vertex gather
// of the per-simplex gradients in simplex order (bitwise deterministic).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "../geometry/flag_geometry.hpp"
#include "../mesh/vertex_incidence.hpp"
#include "hot/energy.hpp"
#include "hot/error.hpp"

namespace hot::detail {

// The vertex coordinates ((dim+1) * ambient) and weights (dim+1; 0 without weights) of top simplex t.
inline void load_simplex(const Mesh& mesh, int t, double* pts, double* w) {
  const int* v = mesh.simplex(t);
  for (int a = 0; a <= mesh.dim; ++a) {
    std::copy_n(mesh.point(v[a]), mesh.ambient_dim, pts + a * mesh.ambient_dim);
    w[a] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
  }
}

// Where the per-simplex gradients are stored: simplex t's value k (its (d+1)*ambient position partials, then
// its d+1 weight partials: k < stride) at local[index(t, k)]. One simplex after the other, or in groups
// of kLanes simplices, value-major inside a group (as the packed kernels write them).
struct SimplexMajor {
  int stride;
  size_t operator()(int t, int k) const { return size_t(t) * size_t(stride) + size_t(k); }
};
struct LaneMajor {
  int stride;
  size_t operator()(int t, int k) const {
    return (size_t(t / kLanes) * size_t(stride) + size_t(k)) * kLanes + size_t(t % kLanes);
  }
};

// Per-vertex gather of per-simplex gradients, summed in simplex order per vertex (bitwise deterministic,
// parallel over vertices).
template <class Layout>
void gather_simplex_gradients(const Mesh& mesh, const double* local, Layout index, const EnergyOptions& options,
                              EnergyResult& result) {
  const int amb = mesh.ambient_dim, s = mesh.dim + 1, n = mesh.num_vertices();
  const VertexIncidence inc(mesh);
  if (options.grad_positions) result.grad_positions.assign(size_t(n) * size_t(amb), 0.0);
  if (options.grad_weights) result.grad_weights.assign(size_t(n), 0.0);
  auto gather = [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i < range.end(); ++i)
      for (int j = inc.offset[size_t(i)]; j < inc.offset[size_t(i) + 1]; ++j) {
        const int t = inc.entry[size_t(j)] / s, a = inc.entry[size_t(j)] % s;
        if (options.grad_positions)
          for (int c = 0; c < amb; ++c)
            result.grad_positions[size_t(i) * size_t(amb) + size_t(c)] += local[index(t, a * amb + c)];
        if (options.grad_weights) result.grad_weights[size_t(i)] += local[index(t, s * amb + a)];
      }
  };
  if (options.parallel)
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 4096), gather);
  else
    gather(tbb::blocked_range<int>(0, n));
}

// The shared driver: a per-thread gradient workspace, the parallel loop over fixed chunks of top simplices,
// the degenerate-simplex error and the gather. chunk_body(begin, end, local_or_null, bad) returns the
// energy of simplices [begin, end), writes their gradients at local + t * stride, and sets bad to the first
// degenerate simplex it met (left -1 when none).
template <class Layout, class ChunkBody>
EnergyResult sum_over_chunks(const Mesh& mesh, const EnergyOptions& options, const std::string& what,
                             Layout layout, ChunkBody&& chunk_body) {
  constexpr int kChunk = 2048;
  const int s = mesh.dim + 1, amb = mesh.ambient_dim, m = mesh.num_simplices();
  const bool want = options.grad_positions || options.grad_weights;
  const int stride = s * (amb + 1);
  // Per-simplex gradients, gathered per vertex below: a workspace of the calling thread, kept between calls
  // (an optimiser evaluates the same mesh size hundreds of times; a fresh allocation costs a page fault per
  // 4 KiB on first touch — measured 17% of the time of hot22_bench). Not value-initialised: every entry is
  // written by the worker that owns its simplex.
  // A thread waiting in the parallel loop below may run a task of an outer parallel loop that calls this
  // function again: the workspace is then in use, and that call allocates its own.
  thread_local std::unique_ptr<double[]> workspace;
  thread_local size_t workspace_size = 0;
  thread_local bool workspace_in_use = false;
  const size_t needed = want ? (size_t(m) + kLanes) * size_t(stride) : 0;
  std::unique_ptr<double[]> own;
  double* local_data = nullptr;
  struct Release {
    bool* flag;
    ~Release() {
      if (flag) *flag = false;
    }
  } release{nullptr};
  if (want && !workspace_in_use) {
    if (needed > workspace_size) {
      workspace = std::make_unique_for_overwrite<double[]>(needed);
      workspace_size = needed;
    }
    workspace_in_use = true;
    release.flag = &workspace_in_use;
    local_data = workspace.get();
  } else if (want) {
    own = std::make_unique_for_overwrite<double[]>(needed);
    local_data = own.get();
  }
  const int chunks = (m + kChunk - 1) / kChunk;
  std::vector<double> chunk_energy(size_t(chunks), 0.0);
  std::vector<int> bad(size_t(chunks), -1);
  auto body = [&](int chunk) {
    const int begin = chunk * kChunk, end = std::min(m, begin + kChunk);
    chunk_energy[size_t(chunk)] = chunk_body(begin, end, local_data, bad[size_t(chunk)]);
  };
  if (options.parallel)
    tbb::parallel_for(0, chunks, body);
  else
    for (int c = 0; c < chunks; ++c) body(c);
  for (int b : bad)
    if (b >= 0) throw GeometryError(what + ": simplex " + std::to_string(b) + " is degenerate");

  EnergyResult result;
  for (double e : chunk_energy) result.energy += e;
  if (!want) return result;
  gather_simplex_gradients(mesh, local_data, layout, options, result);
  return result;
}

// simplex_energy(pts, w, grad_points or null, grad_weights or null, ghost_mask) -> energy, NaN if degenerate.
template <class SimplexEnergy>
EnergyResult sum_over_simplices(const Mesh& mesh, const EnergyOptions& options, const std::string& what,
                                SimplexEnergy&& simplex_energy) {
  const int s = mesh.dim + 1, amb = mesh.ambient_dim, stride = s * (amb + 1);
  return sum_over_chunks(mesh, options, what, SimplexMajor{stride}, [&](int begin, int end, double* local, int& bad) {
    double pts[12], w[4];
    double sum = 0;
    for (int t = begin; t < end; ++t) {
      load_simplex(mesh, t, pts, w);
      double* g = local ? local + size_t(t) * size_t(stride) : nullptr;
      const unsigned ghost = options.ghost_facets.empty() ? 0u : options.ghost_facets[size_t(t)];
      const double e = simplex_energy(pts, w, g, g ? g + s * amb : nullptr, ghost);
      if (!std::isfinite(e)) {
        if (bad < 0) bad = t;
        continue;
      }
      sum += e;
    }
    return sum;
  });
}

// The same sum over the tetrahedra of a 3D mesh, kLanes tetrahedra at a time (the last group padded with
// copies of its last tetrahedron, whose results are dropped). tet_energy(flags, grad_points or null,
// grad_weights or null, ghost) -> per-lane energies, where flags are the computed SimplexFlags<3, Lanes>
// and ghost[a] is 1 in the lanes whose facet a is a ghost facet.
template <class TetEnergy>
EnergyResult sum_over_tetrahedra_in_lanes(const Mesh& mesh, const EnergyOptions& options, const std::string& what,
                                          TetEnergy&& tet_energy) {
  constexpr int W = kLanes, stride = 16;
  return sum_over_chunks(mesh, options, what, LaneMajor{stride}, [&](int begin, int end, double* local, int& bad) {
    alignas(64) double xs[12][W], ws[4][W], gs[4][W];
    Lanes x[12], w[4], ghost[4], sum = 0;
    for (int t0 = begin; t0 < end; t0 += W) {
      const int n = std::min(W, end - t0);
      for (int l = 0; l < W; ++l) {
        const int t = t0 + std::min(l, n - 1);
        const int* v = mesh.simplex(t);
        const unsigned gm = options.ghost_facets.empty() ? 0u : options.ghost_facets[size_t(t)];
        for (int a = 0; a < 4; ++a) {
          const double* p = mesh.point(v[a]);
          for (int i = 0; i < 3; ++i) xs[3 * a + i][l] = p[i];
          ws[a][l] = mesh.weights.empty() ? 0.0 : mesh.weights[size_t(v[a])];
          gs[a][l] = double(gm >> a & 1u);
        }
      }
      for (int k = 0; k < 12; ++k) x[k].copy_from(xs[k], std::experimental::vector_aligned);
      for (int a = 0; a < 4; ++a) {
        w[a].copy_from(ws[a], std::experimental::vector_aligned);
        ghost[a].copy_from(gs[a], std::experimental::vector_aligned);
      }
      SimplexFlags<3, Lanes> f;
      const auto ok = f.compute(x, w);
      std::array<Vec<3, Lanes>, 4> gP{};
      Lanes gw[4];
      const Lanes e = tet_energy(f, local ? &gP : nullptr, local ? gw : nullptr, ghost);
      const auto good = ok && std::experimental::isfinite(e);
      for (int l = 0; l < n; ++l)
        if (!good[l] && bad < 0) bad = t0 + l;
      sum += select(good, e, Lanes(0.0)) * (n == W ? Lanes(1.0) : Lanes([n](int l) { return l < n ? 1.0 : 0.0; }));
      if (local) {  // LaneMajor: the group's values one after the other, kLanes tetrahedra each
        double* g = local + size_t(t0 / W) * stride * W;
        for (int b = 0; b < 4; ++b)
          for (int i = 0; i < 3; ++i) gP[size_t(b)][i].copy_to(g + (3 * b + i) * W, std::experimental::element_aligned);
        for (int b = 0; b < 4; ++b) gw[b].copy_to(g + (12 + b) * W, std::experimental::element_aligned);
      }
    }
    return std::experimental::reduce(sum);
  });
}

}  // namespace hot::detail
