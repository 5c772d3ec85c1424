// hot: Hodge-optimized triangulations from the command line.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "progress.hpp"
#include "hot/core/error.hpp"

void hot::cli::make_parent_directory(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
}

// "--star 1" or "--stars 0:1,2:0.5": a weighted combination of stars.
hot::StarMix hot::cli::parse_stars(const std::string& spec, int dim) {
  hot::StarMix mix;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    int k;
    double weight = 1.0;
    try {
      size_t used = 0;
      k = std::stoi(item.substr(0, colon), &used);
      if (colon != std::string::npos) weight = std::stod(item.substr(colon + 1));
    } catch (const std::exception&) {
      throw hot::Error("--stars: cannot read '" + item + "' (expected K or K:WEIGHT, e.g. 0:1,2:0.5)");
    }
    if (k < 0 || k > dim) throw hot::Error("--stars: there is no star *" + std::to_string(k) + " in dimension " + std::to_string(dim));
    if (!std::isfinite(weight) || weight < 0)
      throw hot::Error("--stars: the weight of *" + std::to_string(k) + " must be finite and >= 0, got '" +
                       item.substr(colon + 1) + "'");
    mix.star_weight[size_t(k)] += weight;
  }
  bool any = false;
  for (double c : mix.star_weight) any = any || c > 0;
  if (!any) throw hot::Error("--stars: no star has a positive weight in '" + spec + "'");
  return mix;
}

int main(int argc, char** argv) {
  CLI::App app{"hot - Hodge-optimized triangulations: regular triangulations and power diagrams whose\n"
               "diagonal Hodge stars are as accurate as possible (Mullen et al., HOT)."};
  app.require_subcommand(1);
  // -q / -v for every command, before or after its name (the subcommands fall through to these)
  app.add_flag_callback("-q,--quiet", [] { hot::cli::set_verbosity(hot::cli::Verbosity::quiet); },
                        "Only warnings, errors and what was asked for (no tables, no 'wrote' notes)");
  app.add_flag_callback("-v,--verbose", [] { hot::cli::set_verbosity(hot::cli::Verbosity::verbose); },
                        "Also timings of each phase and per-iteration lines (stderr)");
  app.fallthrough();
  app.set_version_flag("--version", "hot 0.1.0");
  hot::cli::add_stats_command(app);
  hot::cli::add_triangulate_command(app);
  hot::cli::add_convert_command(app);
  hot::cli::add_optimize_command(app);
  hot::cli::add_weights_command(app);
  hot::cli::add_experiment_command(app);
  hot::cli::add_dual_command(app);
  hot::cli::install_signal_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every usage error exits 2 (CLI11's own codes, 105-109, mean nothing to a
    // script), as for any command-line tool.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const hot::cli::Interrupted& e) {
    std::cerr << "hot: " << e.what() << "\n";
    return 128 + e.signal;
  } catch (const hot::Error& e) {
    std::cerr << "hot: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hot: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
