#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal; and Ctrl-C handling that asks long runs to
// stop cleanly (they then write the best result so far).
#include <atomic>
#include <chrono>
#include <string>

namespace hot::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void update(int done, int total, const std::string& detail);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// Installs a SIGINT handler that sets the returned flag (a second Ctrl-C exits at once).
const std::atomic<bool>& install_interrupt_handler();

}  // namespace hot::cli
