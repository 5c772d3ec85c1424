// A TetGen/Triangle .node + .ele pair: the input up to its first NUL byte is the .node, the rest the .ele
// (no NUL: the .node alone, a point set).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const size_t split = bytes.find('\0');
  const std::string node = bytes.substr(0, split);
  const std::string ele = split == std::string::npos ? std::string() : bytes.substr(split + 1);
  try {
    hot_fuzz::check_read(
        hot::io_detail::parse_tetgen("fuzz.node", node, "fuzz.ele", split == std::string::npos ? nullptr : &ele));
  } catch (const hot::InputError& e) {
    hot_fuzz::check_error(e, e.file(), e.file() == "fuzz.node" ? node : ele);
    if (e.file() != "fuzz.node" && e.file() != "fuzz.ele") hot_fuzz::fail("error names " + e.file());
  }
  return 0;
}
