// make_analytic_sizing: a number or an expression; the uniform field; the energy density. (A background mesh
// file as the spec: make_sizing_field in hot::io.)
#include "hot/core/sizing.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "hot/core/error.hpp"
#include "sizing_internal.hpp"

namespace hot {

namespace {

class UniformSizing final : public SizingField {
 public:
  UniformSizing(int dim, double h) : dim_(dim), h_(h) {}
  int dim() const override { return dim_; }
  double size(const double*) const override { return h_; }
  double size_and_gradient(const double*, double* gradient) const override {
    for (int c = 0; c < dim_; ++c) gradient[c] = 0;
    return h_;
  }
  std::string description() const override {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", h_);
    return buf;
  }
  bool is_uniform() const override { return true; }

 private:
  int dim_;
  double h_;
};

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

}  // namespace

std::unique_ptr<SizingField> make_uniform_sizing(int dim, double h) {
  if (dim != 2 && dim != 3) throw Error("sizing field: dimension " + std::to_string(dim) + " (expected 2 or 3)");
  if (!std::isfinite(h) || !(h > 0))
    throw Error("size " + std::to_string(h) + ": a uniform size must be positive and finite");
  return std::make_unique<UniformSizing>(dim, h);
}

std::unique_ptr<SizingField> make_analytic_sizing(const std::string& spec, int dim) {
  if (dim != 2 && dim != 3) throw Error("sizing field: dimension " + std::to_string(dim) + " (expected 2 or 3)");
  const std::string text = trim(spec);
  double h = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), h);
  if (!text.empty() && ec == std::errc() && ptr == text.data() + text.size()) {
    if (!std::isfinite(h) || !(h > 0)) throw Error("size '" + text + "': a uniform size must be positive and finite");
    return make_uniform_sizing(dim, h);
  }
  return detail::make_expression_sizing(spec, dim);  // as given: its columns are the user's
}

double energy_density(const SizingField& field, const double* x, double* gradient) {
  const int d = field.dim();
  double gh[3] = {0, 0, 0};
  const double h = gradient ? field.size_and_gradient(x, gh) : field.size(x);
  // h^-(d+2) by products (std::pow was 3.5% of a CAD part's run: the density is taken at every tetrahedron of
  // every energy evaluation)
  const double h2 = h * h;
  const double rho = d == 3 ? 1.0 / (h2 * h2 * h) : d == 2 ? 1.0 / (h2 * h2) : std::pow(h, -double(d + 2));
  if (!std::isfinite(rho) || !(rho > 0))
    throw Error("sizing field " + field.description() + ": size " + std::to_string(h) + " at " +
                detail::format_point(x, d) + " gives no finite energy density h^-" + std::to_string(d + 2));
  if (gradient) {
    // d(h^-(d+2)) = -(d+2) h^-(d+3) dh
    const double f = -double(d + 2) * rho / h;
    for (int c = 0; c < d; ++c) gradient[c] = f * gh[c];
  }
  return rho;
}

}  // namespace hot
