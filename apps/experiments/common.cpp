// Plumbing shared by every experiment (see common.hpp).
#include "common.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "hot/io/io.hpp"
#include "hot/cgal/triangulation.hpp"

namespace hot::experiments {

bool stopped(const Options& options) { return options.stop && options.stop->load(); }

void progress(const Options& options, const std::string& what) {
  if (options.progress) options.progress(what);
}

std::string output_dir(const Options& options, const std::string& name) {
  const std::string dir = options.out_dir + "/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write_output(const std::string& dir, const std::string& file, const std::string& content) {
  const std::string path = dir + "/" + file;
  write_file_atomically(path, content);
  return path;
}

double percent_change(double a, double b) {
  return a != 0 ? 100.0 * (b - a) / a : std::numeric_limits<double>::quiet_NaN();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<double> spatially_sorted(int dim, const std::vector<double>& x) {
  std::vector<double> sorted = x, no_weights;
  sort_spatially(dim, sorted, no_weights);
  return sorted;
}

std::vector<double> initial_points(const Domain& domain, int count, std::uint64_t seed) {
  return spatially_sorted(domain.dim(), sample_domain(domain, count, seed));
}

}  // namespace hot::experiments
