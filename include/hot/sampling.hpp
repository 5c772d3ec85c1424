#pragma once
// Seeded point sets on simple domains, the starting point of mesh generation.
#include <cstdint>
#include <string>
#include <vector>

namespace hot {

// Built-in analytic domains: "disk" (unit disk at the origin), "square" ([-1,1]^2), "ball" (unit ball at
// the origin), "box" ([-1,1]^3).
int domain_dimension(const std::string& domain);  // 2 or 3; throws hot::Error for an unknown name

// `count` points: roughly (surface/volume)-proportional boundary points evenly spread on the boundary
// (so that the boundary is resolved at the same spacing as the interior), the rest uniformly random inside.
// Deterministic for a given seed. Returns count * dim coordinates.
std::vector<double> sample_domain(const std::string& domain, int count, std::uint64_t seed);

}  // namespace hot
