#pragma once
// Internal: the analytic sizing fields behind make_analytic_sizing (include/hot/core/sizing.hpp).
#include <memory>
#include <string>

#include "hot/core/sizing.hpp"

namespace hot::detail {

// An analytic expression of x, y (z in 3D), parsed once (expression.cpp). Throws hot::Error naming the
// column of a syntax error, an unknown name or a wrong argument count.
std::unique_ptr<SizingField> make_expression_sizing(const std::string& text, int dim);

// "(0.25, -1, 3)": a point for error messages.
std::string format_point(const double* x, int dim);

}  // namespace hot::detail
