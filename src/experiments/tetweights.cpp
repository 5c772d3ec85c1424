#include "hot/error.hpp"
#include "hot/experiments.hpp"

namespace hot::experiments {

Result tetweights(const Options&) { throw Error("experiment tetweights: not implemented yet"); }

}  // namespace hot::experiments
