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
#include "hot/core/sizing.hpp"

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

// ---- Density weighting (EnergyOptions::sizing; docs/design.md, "Sizing fields"): the one place where the
// weighted energy sum_T rho_T E_T and its gradient are formed. rho_T = rho(b_T), b_T the barycentre of the
// simplex's points, so with E_T and its gradient from the plain kernel,
//   d(rho_T E_T)/dx_a = rho_T dE_T/dx_a + E_T grad rho(b_T) / (d+1),   d(rho_T E_T)/dw_a = rho_T dE_T/dw_a.

// rho at the barycentre of the `count` points pts (amb coordinates each) and, when grad is not null, the
// gradient of that value in each one of the points (the same amb values for each: grad rho(b) / count).
inline double density_at_barycentre(const SizingField& field, int count, int amb, const double* pts, double* grad) {
  double b[3] = {0, 0, 0};
  for (int a = 0; a < count; ++a)
    for (int c = 0; c < amb; ++c) b[c] += pts[a * amb + c];
  for (int c = 0; c < amb; ++c) b[c] /= count;
  const double rho = energy_density(field, b, grad);
  if (grad)
    for (int c = 0; c < amb; ++c) grad[c] /= count;
  return rho;
}

inline void check_sizing_dimension(const Mesh& mesh, const EnergyOptions& options, const std::string& what) {
  if (options.sizing && options.sizing->dim() != mesh.ambient_dim)
    throw Error(what + ": the sizing field is " + std::to_string(options.sizing->dim()) + "D but the mesh lives in R^" +
                std::to_string(mesh.ambient_dim));
}

// The scaling pass over simplices [begin, end) whose plain energies are energies[t - begin] (non-finite:
// degenerate, skipped) and whose plain gradients are at local[index(t, k)] (local may be null): scales them
// to the density-weighted ones in place and returns sum_t rho_t E_t in simplex order.
template <class Layout>
double weight_by_density(const Mesh& mesh, const SizingField& field, Layout index, int begin, int end,
                         const double* energies, double* local) {
  const int s = mesh.dim + 1, amb = mesh.ambient_dim, stride = s * (amb + 1);
  double pts[12], w[4], grad[3];
  double sum = 0;
  for (int t = begin; t < end; ++t) {
    const double e = energies[t - begin];
    if (!std::isfinite(e)) continue;
    load_simplex(mesh, t, pts, w);
    const double rho = density_at_barycentre(field, s, amb, pts, local ? grad : nullptr);
    sum += rho * e;
    if (!local) continue;
    for (int k = 0; k < stride; ++k) local[index(t, k)] *= rho;
    for (int a = 0; a < s; ++a)
      for (int c = 0; c < amb; ++c) local[index(t, a * amb + c)] += e * grad[c];
  }
  return sum;
}

// The shared driver: a per-thread gradient workspace, the parallel loop over fixed chunks of top simplices,
// the degenerate-simplex error and the gather. chunk_body(begin, end, local_or_null, bad) returns the
// energy of simplices [begin, end), writes their gradients at local + t * stride, and sets bad to the first
// degenerate simplex it met (left -1 when none). chunk_body(begin, end, local, bad, energies): energies is
// null, or (options.sizing set) where the body writes each simplex's plain energy (energies[t - begin]), which
// weight_by_density then turns into the density-weighted sum and gradients.
template <class Layout, class ChunkBody>
EnergyResult sum_over_chunks(const Mesh& mesh, const EnergyOptions& options, const std::string& what, Layout layout,
                             ChunkBody&& chunk_body) {
  constexpr int kChunk = 2048;
  const int s = mesh.dim + 1, amb = mesh.ambient_dim, m = mesh.num_simplices();
  const bool want = options.grad_positions || options.grad_weights;
  const int stride = s * (amb + 1);
  check_sizing_dimension(mesh, options, what);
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
    if (!options.sizing) {
      chunk_energy[size_t(chunk)] = chunk_body(begin, end, local_data, bad[size_t(chunk)], nullptr);
      return;
    }
    double energies[kChunk];
    chunk_body(begin, end, local_data, bad[size_t(chunk)], energies);
    chunk_energy[size_t(chunk)] = weight_by_density(mesh, *options.sizing, layout, begin, end, energies, local_data);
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
  return sum_over_chunks(mesh, options, what, SimplexMajor{stride},
                         [&](int begin, int end, double* local, int& bad, double* energies) {
                           double pts[12], w[4];
                           double sum = 0;
                           for (int t = begin; t < end; ++t) {
                             load_simplex(mesh, t, pts, w);
                             double* g = local ? local + size_t(t) * size_t(stride) : nullptr;
                             const unsigned ghost = options.ghost_facets.empty() ? 0u : options.ghost_facets[size_t(t)];
                             const double e = simplex_energy(pts, w, g, g ? g + s * amb : nullptr, ghost);
                             if (energies) energies[t - begin] = e;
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
