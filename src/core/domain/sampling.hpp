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

// Sample elimination (Yuksel 2015, "Sample Elimination for Generating Poisson Disk Sample Sets"): of the
// candidate points (flat, dim coordinates each), the indices of the `keep` that stay after removing, one at a
// time, the candidate most crowded by its neighbours within 2 r_max (candidates still in and the fixed points,
// which are never removed), crowding sum_j (1 - d_ij / (2 r_max))^8 with d_ij clamped below at 2 r_min. Unlike
// dart throwing it returns exactly `keep` points, and unlike random points relaxed afterwards it leaves no
// gaps: every region keeps points in proportion to its measure. r_max: the Poisson-disk radius of the
// candidates' support for the final count (surface of area A, n points in all: sqrt(A / (2 sqrt(3) n))).
// Deterministic (ties by index); returned in increasing order.
std::vector<int> eliminate_samples(const std::vector<double>& candidates, const std::vector<double>& fixed, int dim,
                                   int keep, double r_max);

}  // namespace hot::detail
