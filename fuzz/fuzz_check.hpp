#pragma once
// What every harness checks besides "no crash, no leak, no UB, no hang, no OOM" (the sanitizers and
// libFuzzer's limits): a read that succeeds returns a structurally sound mesh (what read_mesh promises the
// rest of hot), and a read that fails throws hot::InputError naming the file and a line inside the input.
// Any other exception escapes the harness, which libFuzzer reports as a crash.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "hot/core/error.hpp"
#include "io_internal.hpp"

namespace hot_fuzz {

[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "hot fuzz invariant violated: %s\n", why.c_str());
  std::abort();
}

inline void check_mesh(const hot::Mesh& m, bool has_weights) {
  if (m.ambient_dim < 2 || m.ambient_dim > 3) fail("ambient_dim " + std::to_string(m.ambient_dim));
  if (m.dim < 2 || m.dim > m.ambient_dim) fail("dim " + std::to_string(m.dim));
  if (m.positions.size() % size_t(m.ambient_dim) != 0) fail("positions not a multiple of ambient_dim");
  if (m.simplices.size() % size_t(m.dim + 1) != 0) fail("simplices not a multiple of dim + 1");
  const int n = m.num_vertices();
  for (double x : m.positions)
    if (!std::isfinite(x)) fail("non-finite coordinate");
  for (int v : m.simplices)
    if (v < 0 || v >= n) fail("index " + std::to_string(v) + " outside 0.." + std::to_string(n - 1));
  if (const std::string p = hot::optional_fields_problem(m); !p.empty()) fail("optional fields: " + p);
  if (has_weights) {
    if (m.weights.size() != size_t(n)) fail("weights size");
    for (double w : m.weights)
      if (!std::isfinite(w)) fail("non-finite weight");
  }
}

inline void check_read(const hot::io_detail::ReadResult& r) { check_mesh(r.mesh, r.has_weights); }

// "FILE:LINE: message" or "FILE: message", the line inside the text (1 + its number of line ends).
inline void check_error(const hot::InputError& e, const std::string& file, std::string_view input) {
  const std::string what = e.what();
  if (e.file() != file || what.rfind(file, 0) != 0) fail("error does not name the file: " + what);
  if (e.line() < 0) fail("negative line: " + what);
  const long lines = long(std::count(input.begin(), input.end(), '\n')) + 1;
  if (e.line() > lines)
    fail("line " + std::to_string(e.line()) + " beyond the input's " + std::to_string(lines) + ": " + what);
  const std::string prefix = file + (e.line() > 0 ? ":" + std::to_string(e.line()) : std::string()) + ": ";
  if (what.size() <= prefix.size() || what.rfind(prefix, 0) != 0) fail("malformed message: " + what);
}

}  // namespace hot_fuzz
