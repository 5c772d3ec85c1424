// hot: Hodge-optimized triangulations from the command line.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <new>
#include <sstream>

#include "commands.hpp"
#include "progress.hpp"
#include "hot/core/error.hpp"
#include "hot/core/threads.hpp"

void hot::cli::make_parent_directory(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (parent.empty() || std::filesystem::is_directory(parent, ec)) return;
  std::filesystem::create_directories(parent, ec);
  // the reason the folder cannot be made (read-only file system, a file in the way), not the write's later
  // "No such file or directory"
  if (ec) throw hot::Error("cannot create the directory " + parent.string() + " for " + path + ": " + ec.message());
}

int main(int argc, char** argv) {
  CLI::App app{
      "hot - Hodge-optimized triangulations: regular triangulations and power diagrams whose\n"
      "diagonal Hodge stars are as accurate as possible (Mullen et al., HOT)."};
  app.require_subcommand(1);
  // -q / -v for every command, before or after its name (the subcommands fall through to these)
  app.add_flag_callback(
      "-q,--quiet", [] { hot::cli::set_verbosity(hot::cli::Verbosity::quiet); },
      "Only warnings, errors and what was asked for (no tables, no 'wrote' notes)");
  app.add_flag_callback(
      "-v,--verbose", [] { hot::cli::set_verbosity(hot::cli::Verbosity::verbose); },
      "Also timings of each phase and per-iteration lines (stderr)");
  // --threads for every command; applied before any command runs (the commands run inside parse), HOT_THREADS
  // first so that the option wins
  app.add_option("--threads", "Threads for the parallel loops (default: HOT_THREADS, else every core)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("N");
  app.fallthrough();
  app.set_version_flag("--version", "hot 0.1.0");
  hot::cli::add_stats_command(app);
  hot::cli::add_energy_command(app);
  hot::cli::add_triangulate_command(app);
  hot::cli::add_convert_command(app);
  hot::cli::add_optimize_command(app);
  hot::cli::add_weights_command(app);
  hot::cli::add_dual_command(app);
  for (CLI::App* command : app.get_subcommands({}))  // in every command's --help too
    command->add_option("--threads", "Threads for the parallel loops (default: HOT_THREADS, else every core)")
        ->check(CLI::NonNegativeNumber)
        ->type_name("N");
  hot::cli::install_signal_handlers();
  try {
    // --threads N, read before CLI11 parses (the commands run inside the parse); CLI11's check says the same
    hot::threads_from_environment();
    for (int i = 1; i + 1 < argc; ++i)
      if (std::string(argv[i]) == "--threads") hot::set_threads(hot::parse_thread_count(argv[i + 1], "--threads"));
    for (int i = 1; i < argc; ++i)
      if (std::string(argv[i]).rfind("--threads=", 0) == 0)
        hot::set_threads(hot::parse_thread_count(argv[i] + 10, "--threads"));
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every usage error exits 2 (CLI11's own codes, 105-109, mean nothing to a
    // script), as for any command-line tool.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const hot::cli::Interrupted& e) {
    std::cerr << "hot: " << e.what() << "\n";
    return 128 + e.signal;
  } catch (const std::bad_alloc&) {  // not a usage error: the machine ran out of memory
    std::cerr << "hot: error: out of memory\n";
    return 1;
  } catch (const hot::OptionError& e) {  // a bad option value: a usage error
    std::cerr << "hot: error: " << e.what() << "\n";
    return 2;
  } catch (const hot::Error& e) {
    std::cerr << "hot: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hot: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
