#include "hot/error.hpp"
#include "hot/experiments.hpp"

namespace hot::experiments {

Result stars(const Options&) { throw Error("experiment stars: not implemented yet"); }

}  // namespace hot::experiments
