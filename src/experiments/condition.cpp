#include "hot/error.hpp"
#include "hot/experiments.hpp"

namespace hot::experiments {

Result condition(const Options&) { throw Error("experiment condition: not implemented yet"); }

}  // namespace hot::experiments
