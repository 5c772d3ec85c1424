#pragma once
// Internal: the steps shared by sample_domain (random inside) and lattice_sample_domain (lattice inside).
#include <random>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"

namespace hot::detail {

// Throws hot::Error when `count` is below dim + 1.
void check_sample_count(const Domain& domain, int count);

// `boundary` points of Domain::sample_boundary, clamped to [dim + 1, count / 2] and never more than `count`.
std::vector<double> boundary_samples(const Domain& domain, int count, int boundary, std::mt19937_64& rng);

}  // namespace hot::detail
