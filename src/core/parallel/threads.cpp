// The process-wide thread limit (include/hot/core/threads.hpp): one tbb::global_control, replaced on each call.
#include "hot/core/threads.hpp"

#include <tbb/global_control.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>

#include "hot/core/error.hpp"

namespace hot {

namespace {
std::mutex g_mutex;
std::unique_ptr<tbb::global_control> g_limit;
}  // namespace

void set_threads(int n) {
  if (n < 0) throw OptionError("threads: expected a non-negative count (0: every core), got " + std::to_string(n));
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_limit.reset();
  if (n > 0) g_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(n));
}

int threads() { return int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)); }

int parse_thread_count(const std::string& text, const std::string& source) {
  char* end = nullptr;
  const long n = text.empty() ? -1 : std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || n < 0 || n > 1 << 20)
    throw OptionError(source + ": expected a non-negative integer (0: every core), got '" + text + "'");
  return int(n);
}

int threads_from_environment() {
  const char* value = std::getenv("HOT_THREADS");
  if (value && *value) set_threads(parse_thread_count(value, "HOT_THREADS"));
  return threads();
}

}  // namespace hot
