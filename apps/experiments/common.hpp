#pragma once
// Internal plumbing shared by every experiment: Ctrl-C and progress, output files, timing, start points.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "hot/core/domain.hpp"
#include "experiments/experiments.hpp"

namespace hot::experiments {

bool stopped(const Options& options);
void progress(const Options& options, const std::string& what);
// options.out_dir/name/ (created).
std::string output_dir(const Options& options, const std::string& name);
// Writes content to dir/file atomically and returns the path.
std::string write_output(const std::string& dir, const std::string& file, const std::string& content);
// Relative change (b - a) / a in percent (NaN when a = 0).
double percent_change(double a, double b);
double seconds_since(std::chrono::steady_clock::time_point t0);

// Points (dim coordinates each) in spatial (Hilbert) order, as `hot optimize` starts: the optimiser keeps
// this numbering.
std::vector<double> spatially_sorted(int dim, const std::vector<double>& points);
// `count` seeded sample points of the domain (boundary at the interior spacing, the rest uniform), sorted.
std::vector<double> initial_points(const Domain& domain, int count, std::uint64_t seed);

}  // namespace hot::experiments
