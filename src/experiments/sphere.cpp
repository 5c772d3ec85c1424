#include "hot/error.hpp"
#include "hot/experiments.hpp"

namespace hot::experiments {

Result sphere(const Options&) { throw Error("experiment sphere: not implemented yet"); }

}  // namespace hot::experiments
