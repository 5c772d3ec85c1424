#include "progress.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace hot::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(int done, int total, const std::string& detail) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const int width = 30;
  const int filled = total > 0 ? int(double(width) * done / total) : 0;
  std::string bar(size_t(filled), '#');
  bar.resize(size_t(width), '.');
  const double secs = std::chrono::duration<double>(now - start_).count();
  if (total > 0)
    std::fprintf(stderr, "\r%s [%s] %d/%d %s %.1fs   ", label_.c_str(), bar.c_str(), done, total, detail.c_str(), secs);
  else  // open-ended: a step counter
    std::fprintf(stderr, "\r\033[K%s step %d: %s %.1fs", label_.c_str(), done, detail.c_str(), secs);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\n");
    drawn_ = false;
  }
}

namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_interrupt(int sig) {
  if (g_interrupted.exchange(true)) std::_Exit(128 + sig);
  g_signal.store(sig);
}
}  // namespace

const std::atomic<bool>& install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &action, nullptr);
  return g_interrupted;
}

int interrupt_signal() { return g_signal.load(); }

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

}  // namespace hot::cli
