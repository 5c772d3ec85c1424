// One reader (HOT_FUZZ_FILE's extension chooses it) on arbitrary bytes, as read_mesh parses a file.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file = HOT_FUZZ_FILE;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    hot_fuzz::check_read(hot::io_detail::read_mesh_bytes(file, bytes));
  } catch (const hot::InputError& e) {
    hot_fuzz::check_error(e, file, bytes);
  }
  return 0;
}
