#pragma once
// Internal: the built-in analytic domains (used by make_domain).
#include "hot/domain.hpp"

namespace hot {
// "disk", "square", "ball", "box"; nullptr for any other name.
std::unique_ptr<Domain> make_analytic_domain(const std::string& name);
}  // namespace hot
