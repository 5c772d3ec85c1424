// Run-time choice of the packed tetrahedron kernel (hot22_tetrahedra.hpp). Compiled for the baseline.
#include <cstdlib>
#include <cstring>
#include <string>

#include "hot/core/error.hpp"
#include "hot22_tetrahedra.hpp"

namespace hot::detail {

namespace {
bool cpu_has(const char* isa) {
#if defined(__x86_64__) && (defined(HOT_HAVE_AVX2) || defined(HOT_HAVE_AVX512))
  if (!std::strcmp(isa, "avx2")) return __builtin_cpu_supports("avx2");
  if (!std::strcmp(isa, "avx512"))
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
  return !std::strcmp(isa, "baseline");
}
}  // namespace

Hot22TetrahedraKernel hot22_tetrahedra_kernel() {
  static constexpr Hot22TetrahedraKernel kernels[] = {
#ifdef HOT_HAVE_AVX512
      {"avx512", 8, &hot22_tetrahedra_avx512},
#endif
#ifdef HOT_HAVE_AVX2
      {"avx2", 4, &hot22_tetrahedra_avx2},
#endif
      {"baseline", 2, &hot22_tetrahedra_baseline},
  };
  const char* asked = std::getenv("HOT_SIMD");
  if (asked && *asked) {
    for (const auto& k : kernels)
      if (!std::strcmp(k.isa, asked)) {
        if (!cpu_has(k.isa)) throw Error(std::string("HOT_SIMD=") + asked + ": this CPU does not have it");
        return k;
      }
    throw Error(std::string("HOT_SIMD=") + asked + ": unknown or not built (expected baseline, avx2 or avx512)");
  }
  for (const auto& k : kernels)
    if (cpu_has(k.isa)) return k;
  return kernels[sizeof(kernels) / sizeof(kernels[0]) - 1];
}

}  // namespace hot::detail
