#include "hot/sampling.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "hot/error.hpp"

namespace hot {

int domain_dimension(const std::string& domain) {
  if (domain == "disk" || domain == "square") return 2;
  if (domain == "ball" || domain == "box") return 3;
  throw Error("unknown domain '" + domain + "' (expected disk, square, ball or box)");
}

namespace {
// Fibonacci points on the unit sphere: evenly spread, deterministic.
void fibonacci_sphere(int count, std::vector<double>& out) {
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count, r = std::sqrt(1.0 - z * z), phi = golden * i;
    out.insert(out.end(), {r * std::cos(phi), r * std::sin(phi), z});
  }
}
}  // namespace

std::vector<double> sample_domain(const std::string& domain, int count, std::uint64_t seed) {
  const int dim = domain_dimension(domain);
  if (count < dim + 1) throw Error("need at least " + std::to_string(dim + 1) + " vertices, got " + std::to_string(count));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> pts;
  pts.reserve(size_t(count) * size_t(dim));
  int boundary = 0;
  // Boundary share: points at the interior spacing h. 2D: area A ~ n h^2, boundary length P ~ nb h,
  // so nb = P sqrt(n / A). 3D: nb = S (n / V)^(2/3).
  if (domain == "disk") {
    boundary = int(std::lround(2 * std::numbers::pi * std::sqrt(count / std::numbers::pi)));
  } else if (domain == "square") {
    boundary = 4 * int(std::lround(2 * std::sqrt(count / 4.0)));
  } else if (domain == "ball") {
    boundary = int(std::lround(4 * std::numbers::pi * std::pow(count / (4.0 / 3.0 * std::numbers::pi), 2.0 / 3.0)));
  } else {
    const int side = std::max(2, int(std::lround(2 * std::cbrt(count / 8.0))));
    boundary = 6 * side * side;  // approximate; points below
  }
  boundary = std::min(boundary, count / 2);
  if (domain == "disk") {
    for (int i = 0; i < boundary; ++i) {
      const double a = 2 * std::numbers::pi * i / boundary;
      pts.insert(pts.end(), {std::cos(a), std::sin(a)});
    }
  } else if (domain == "square") {
    const int side = boundary / 4;
    for (int s = 0; s < 4; ++s)
      for (int i = 0; i < side; ++i) {
        const double t = -1.0 + 2.0 * i / side;
        const double p[4][2] = {{t, -1}, {1, t}, {-t, 1}, {-1, -t}};
        pts.insert(pts.end(), {p[s][0], p[s][1]});
      }
    boundary = 4 * side;
  } else if (domain == "ball") {
    fibonacci_sphere(boundary, pts);
  } else {
    // points on the cube surface: random on each face, plus the corners so the hull is the cube
    const double corners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1},
                                  {-1, -1, 1},  {1, -1, 1},  {-1, 1, 1},  {1, 1, 1}};
    for (const auto& c : corners) pts.insert(pts.end(), {c[0], c[1], c[2]});
    for (int i = 8; i < boundary; ++i) {
      const int face = i % 6, axis = face / 2;
      double p[3] = {u(rng), u(rng), u(rng)};
      p[axis] = face % 2 ? 1.0 : -1.0;
      pts.insert(pts.end(), {p[0], p[1], p[2]});
    }
  }
  // interior: rejection sampling, strictly inside (a margin keeps interior points off the boundary)
  while (int(pts.size()) < count * dim) {
    double p[3] = {u(rng), u(rng), dim == 3 ? u(rng) : 0.0};
    double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    const bool round = domain == "disk" || domain == "ball";
    if (round && r2 >= 0.98) continue;
    if (!round && (std::abs(p[0]) > 0.99 || std::abs(p[1]) > 0.99 || std::abs(p[2]) > 0.99)) continue;
    pts.insert(pts.end(), p, p + dim);
  }
  return pts;
}

}  // namespace hot
