#include "progress.hpp"

#include <iostream>

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace hot::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      enabled_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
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
std::atomic<int> g_signal{0};        // the first signal
std::atomic<int> g_count{0};         // signals received
std::atomic<bool> g_polling{false};  // the command polls g_interrupted (install_interrupt_handler)
std::atomic<int> g_writing{0};       // OutputSection depth
std::atomic<int> g_exit_after_write{0};

extern "C" void on_signal(int sig) {
  const int count = g_count.fetch_add(1) + 1;
  if (count == 1) g_signal.store(sig);
  g_interrupted.store(true);
  if (g_writing.load() > 0) {  // never between a temporary and its rename: exit once the outputs are complete
    if (!g_polling.load() || count >= 2) g_exit_after_write.store(sig);
    return;
  }
  if (g_polling.load() && count == 1) return;  // the command stops after its current step and writes
  std::_Exit(128 + sig);                       // nothing is being written: no temporary is open
}
}  // namespace

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    // a signal the parent set to be ignored stays ignored (nohup, trap '' INT, a batch system's SIG_IGN)
    struct sigaction inherited {};
    if (sigaction(sig, nullptr, &inherited) == 0 && inherited.sa_handler == SIG_IGN) continue;
    sigaction(sig, &action, nullptr);
  }
}

const std::atomic<bool>& install_interrupt_handler() {
  g_polling.store(true);
  return g_interrupted;
}

OutputSection::OutputSection() { g_writing.fetch_add(1); }

OutputSection::~OutputSection() {
  if (g_writing.fetch_sub(1) == 1 && g_exit_after_write.load() != 0) {
    const int sig = g_exit_after_write.load();
    std::fprintf(stderr, "hot: %s during the write: the outputs are complete, exiting\n", signal_name(sig));
    std::fflush(stderr);
    std::_Exit(128 + sig);
  }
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

namespace {
Verbosity g_verbosity = Verbosity::normal;
std::chrono::steady_clock::time_point g_last_timing = std::chrono::steady_clock::now();
struct NullBuffer : std::streambuf {
  int overflow(int c) override { return c; }
};
}  // namespace

Verbosity verbosity() { return g_verbosity; }
void set_verbosity(Verbosity v) { g_verbosity = v; }
std::ostream& notes() {
  static NullBuffer null_buffer;
  static std::ostream sink(&null_buffer);
  return quiet() ? sink : std::cerr;
}
void verbose_timing(const std::string& what) {
  const auto now = std::chrono::steady_clock::now();
  if (verbose())
    std::cerr << "hot: " << what << ": " << std::chrono::duration<double>(now - g_last_timing).count() << " s\n";
  g_last_timing = now;
}

}  // namespace hot::cli
