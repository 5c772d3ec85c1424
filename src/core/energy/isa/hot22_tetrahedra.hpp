#pragma once
// Internal: HOT_{2,2} energy and gradient of a range of tetrahedra, several at a time in SIMD lanes.
// hot22_tetrahedra.cpp is compiled once per instruction set (x86-64 baseline SSE2: 2 lanes; AVX2: 4;
// AVX-512: 8) and the widest one the CPU has is chosen at run time. Every lane performs the scalar code's
// IEEE operations (no contraction into FMA) and the energy is summed tetrahedron by tetrahedron, so all
// instruction sets give bitwise the same results. The interface is plain arrays on purpose: the kernel
// translation units include nothing whose inline functions another translation unit also emits, so no
// AVX code can be picked by the linker for a baseline caller.
#include <array>

namespace hot::detail {

struct TetrahedraChunk {
  const double* positions;             // 3 per vertex
  const double* weights;               // 1 per vertex, or null (all zero)
  const int* tetrahedra;               // 4 per tetrahedron
  const unsigned char* ghost;          // per tetrahedron, bit a = facet a is a ghost facet; or null
  std::array<double, 3> coefficients;  // the row of Appendix A (hot22_coefficients, mixed)
  int begin, end;                      // tetrahedra [begin, end), begin a multiple of the kernel's lanes
  double* gradients;                   // or null: LaneMajor{16, lanes} layout (12 position then 4 weight partials)
  double* energies = nullptr;  // or null: the energy of tetrahedron t at energies[t - begin] (NaN if degenerate)
};

// Returns the energy of the chunk; sets bad to the first degenerate tetrahedron (left alone when none).
using Hot22TetrahedraRun = double (*)(const TetrahedraChunk&, int& bad);

struct Hot22TetrahedraKernel {
  const char* isa;  // "baseline", "avx2", "avx512"
  int lanes;
  Hot22TetrahedraRun run;
};

// The widest kernel this CPU runs; the environment variable HOT_SIMD=baseline|avx2|avx512 asks for a
// narrower one (a wider one than the CPU has is refused with an error).
Hot22TetrahedraKernel hot22_tetrahedra_kernel();

// Per instruction set, defined only where compiled (hot22_tetrahedra.cpp with HOT_ISA).
double hot22_tetrahedra_baseline(const TetrahedraChunk&, int& bad);
double hot22_tetrahedra_avx2(const TetrahedraChunk&, int& bad);
double hot22_tetrahedra_avx512(const TetrahedraChunk&, int& bad);

}  // namespace hot::detail
