#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal; and Ctrl-C handling that asks long runs to
// stop cleanly (they then write the best result so far). Shared by `hot` and hot_experiments (the library
// hot_cli_progress).
#include <atomic>
#include <chrono>
#include <ostream>
#include <stdexcept>
#include <string>

namespace hot::cli {

// -q / -v, given to any command (`hot optimize -q`, `hot -v stats M`): quiet prints only warnings, errors
// and what a command was asked to print (--json); verbose adds timings and per-iteration lines on stderr.
enum class Verbosity { quiet, normal, verbose };
Verbosity verbosity();
void set_verbosity(Verbosity v);
inline bool quiet() { return verbosity() == Verbosity::quiet; }
inline bool verbose() { return verbosity() == Verbosity::verbose; }
// stderr for notes ("wrote X", "hot: note: ..."), or a sink under -q.
std::ostream& notes();
// Under -v: "hot: <what>: <seconds> s" on stderr, the seconds since the previous call (or start-up).
void verbose_timing(const std::string& what);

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

// Signals (SIGINT, SIGTERM, SIGHUP; a batch scheduler sends SIGTERM before it kills, a closed terminal
// SIGHUP). main() installs the handlers once, for every command, except for a signal the process inherited as
// ignored (nohup's SIGHUP, a shell's trap '' INT), which stays ignored:
//  - a command that polls (install_interrupt_handler: optimize, weights, hot_experiments) stops after its
//    current step on the first signal and writes the best result so far; a second signal exits at once;
//  - any other command exits at once with 128 + the signal;
//  - while an OutputSection is alive (the outputs are being written) no signal interrupts: the write is
//    completed, then the process exits with 128 + the signal (or, for a polling command's first signal,
//    returns normally so that the command reports it).
void install_signal_handlers();
// Marks the command as polling and returns the flag the first signal sets.
const std::atomic<bool>& install_interrupt_handler();

struct OutputSection {
  OutputSection();
  ~OutputSection();
  OutputSection(const OutputSection&) = delete;
  OutputSection& operator=(const OutputSection&) = delete;
};

// The signal that set the flag (SIGINT, SIGTERM, SIGHUP), 0 when none; and its name ("SIGTERM").
int interrupt_signal();
const char* signal_name(int signal);

// Thrown by a command that stopped on a signal after writing its result: `hot` prints the message and exits
// with 128 + signal (130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP), the shells' convention.
struct Interrupted : std::runtime_error {
  int signal;
  Interrupted(int sig, const std::string& message) : std::runtime_error(message), signal(sig) {}
};

}  // namespace hot::cli
