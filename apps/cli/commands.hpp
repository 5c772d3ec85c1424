#pragma once
// The subcommands of `hot`. Each registers its options and a callback on the application; the callbacks
// are thin: parse, call the library, print.
#include <CLI/CLI.hpp>

#include "hot/core/energy.hpp"


namespace hot::cli {

// Creates the parent directory of an output path when missing (outputs are then written atomically).
void make_parent_directory(const std::string& path);

// "0:1,2:0.5" (or "1"): a weighted combination of the stars of dimension `dim`.
StarMix parse_stars(const std::string& spec, int dim);

void add_stats_command(CLI::App& app);
void add_triangulate_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_weights_command(CLI::App& app);
void add_experiment_command(CLI::App& app);

}  // namespace hot::cli
