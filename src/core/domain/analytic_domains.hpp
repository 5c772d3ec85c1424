#pragma once
// Internal: the built-in analytic domains (used by make_domain).
#include "hot/core/domain.hpp"

// make_analytic_domain: hot/core/domain.hpp.
