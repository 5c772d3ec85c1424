// The Medit .sol weights reader on arbitrary bytes (any vertex count accepted).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = "fuzz.sol";
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    for (double w : hot::io_detail::parse_sol(file, bytes, -1))
      if (!std::isfinite(w)) hot_fuzz::fail("non-finite weight");
  } catch (const hot::InputError& e) {
    hot_fuzz::check_error(e, file, bytes);
  }
  return 0;
}
