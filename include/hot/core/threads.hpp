#pragma once
// How many threads hot's parallel loops (TBB) may use, for the rest of the process. The `hot` tool's
// `--threads N` and the Python module's `hot.set_threads(n)` call set_threads; both read HOT_THREADS from the
// environment at start-up (threads_from_environment). Results do not depend on the thread count (every
// parallel sum in hot is reduced in a fixed order).
#include <string>

namespace hot {

// n >= 1: at most n threads; 0: TBB's default (every core of the process's affinity mask). Throws OptionError
// for n < 0.
void set_threads(int n);
// The current limit (TBB's max_allowed_parallelism).
int threads();
// A thread count as text (a non-negative integer, 0: every core); OptionError "<source>: expected ..." otherwise.
int parse_thread_count(const std::string& text, const std::string& source);
// Applies HOT_THREADS when it is set (a non-negative integer, as set_threads takes; else OptionError naming the
// variable) and returns threads().
int threads_from_environment();

}  // namespace hot
