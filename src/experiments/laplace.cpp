#include "hot/error.hpp"
#include "hot/experiments.hpp"

namespace hot::experiments {

Result laplace(const Options&) { throw Error("experiment laplace: not implemented yet"); }

}  // namespace hot::experiments
