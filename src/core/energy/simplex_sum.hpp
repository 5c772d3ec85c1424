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
#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"

namespace hot::detail {

// The widest pack of simplices a kernel evaluates at once (AVX-512: 8 doubles).
inline constexpr int kMaxLanes = 8;

// Where the per-simplex gradients are stored: simplex t's value k (its (d+1)*ambient position partials, then
// its d+1 weight partials: k < stride) at local[index(t, k)]. One simplex after the other, or in groups
// of `lanes` simplices, value-major inside a group (as the packed kernels write them).
struct SimplexMajor {
  int stride;
  size_t operator()(int t, int k) const { return size_t(t) * size_t(stride) + size_t(k); }
};
struct LaneMajor {
  int stride, lanes;
  size_t operator()(int t, int k) const {
    return (size_t(t / lanes) * size_t(stride) + size_t(k)) * size_t(lanes) + size_t(t % lanes);
  }
};

// Per-vertex gather of per-simplex gradients, summed in simplex order per vertex (bitwise deterministic,
// parallel over vertices).
template <class Layout>
void gather_simplex_gradients(const Mesh& mesh, const double* local, Layout index, const EnergyOptions& options,
                              EnergyResult& result, const VertexIncidence* incidence = nullptr) {
  const int amb = mesh.ambient_dim, s = mesh.dim + 1, n = mesh.num_vertices();
  const VertexIncidence own = incidence ? VertexIncidence{} : VertexIncidence(mesh);
  const VertexIncidence& inc = incidence ? *incidence : own;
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
  // The vertex incidence of the last mesh evaluated, kept with a copy of its simplices: an optimiser
  // evaluates the same connectivity many times, and building it costs 11 ns per tetrahedron at 2M
  // tetrahedra, 54 at 6.7M (random writes and first-touch page faults) against 1.5 for the comparison.
  struct IncidenceMemo {
    std::vector<int> simplices;
    int vertices = -1;
    VertexIncidence incidence;
  };
  thread_local IncidenceMemo memo;
  const size_t needed = want ? (size_t(m) + kMaxLanes) * size_t(stride) : 0;  // + a padded last group
  std::unique_ptr<double[]> own;
  double* local_data = nullptr;
  const VertexIncidence* incidence = nullptr;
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
    incidence = &memo.incidence;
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
  if (incidence && (memo.vertices != mesh.num_vertices() || memo.simplices != mesh.simplices)) {
    memo.incidence.build(mesh);
    memo.simplices = mesh.simplices;
    memo.vertices = mesh.num_vertices();
  }
  gather_simplex_gradients(mesh, local_data, layout, options, result, incidence);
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

}  // namespace hot::detail
