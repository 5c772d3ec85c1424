// hot_experiments: the paper's experiments (Section 5) with their baselines, one per run. What was
// `hot experiment NAME`; its own executable so that the installed `hot` carries none of them:
//   hot_experiments NAME [--quick] [--json] [--out DIR] [--markdown FILE] [--seed S] [--hot-mesh3 PATH]
// Prints a table (or one JSON object with --json) and writes DIR/NAME/result.json and the plots. Signals
// as for `hot optimize` (apps/cli/progress.hpp): the first stops the run after its current step, the rows
// so far are written, the exit code is 128 + the signal.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/progress.hpp"
#include "experiments/experiments.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"

namespace hot::experiments {

namespace {

struct CommandOptions {
  std::string name, out = "out/experiments", hot_mesh3, markdown;
  bool quick = false, json = false;
  std::uint64_t seed = 1;
};

// The description, with one line per experiment ("  NAME: what it is"; make-results.sh reads them).
std::string description() {
  std::string names;
  for (const auto& e : registry()) names += std::string("\n  ") + e.name + ": " + e.description;
  return "hot_experiments - the paper's experiments (Section 5) with their baselines:" + names +
         "\nPrints a table (or one JSON object with --json), writes plots and the JSON result under DIR/NAME/.";
}

// The options (a table: one line each).
void declare_options(CLI::App& app, CommandOptions& opt) {
  std::vector<std::string> valid;
  for (const auto& e : registry()) valid.push_back(e.name);
  app.add_option("NAME", opt.name, "Experiment name")->required()->check(CLI::IsMember(valid));
  app.add_flag("--quick", opt.quick, "Reduced version (under two minutes on 2 cores)");
  app.add_flag("--json", opt.json, "Print exactly one JSON object on stdout");
  app.add_option("--out", opt.out, "Directory of plots, meshes and NAME/result.json")->capture_default_str();
  app.add_option("--markdown", opt.markdown, "Also write the result as a Markdown section (for docs/results.md)");
  app.add_option("--seed", opt.seed, "Random seed (results are deterministic for a given seed)")->capture_default_str();
  app.add_option(
      "--hot-mesh3", opt.hot_mesh3,
      "CGAL Mesh_3 baseline tool (default: hot_mesh3 next to hot_experiments; build it with `make experiments`)");
  // -q / -v as for every `hot` command
  app.add_flag_callback(
      "-q,--quiet", [] { cli::set_verbosity(cli::Verbosity::quiet); }, "Only warnings, errors and what was asked for");
  app.add_flag_callback(
      "-v,--verbose", [] { cli::set_verbosity(cli::Verbosity::verbose); }, "Also timings (stderr)");
  app.set_version_flag("--version", "hot_experiments 0.1.0");
}

void make_parent_directory(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
}

// DIR/NAME/result.json and, with --markdown, the Markdown section, both written atomically and without a
// signal between a temporary and its rename; returns the JSON result's path.
std::string write_result(const CommandOptions& opt, const Result& result, const nlohmann::ordered_json& json) {
  const std::string path = opt.out + "/" + opt.name + "/result.json";
  make_parent_directory(path);
  const cli::OutputSection writing;
  write_file_atomically(path, json.dump(2) + "\n");
  if (!opt.markdown.empty()) {
    make_parent_directory(opt.markdown);
    const auto dir = std::filesystem::path(opt.markdown).parent_path();
    write_file_atomically(opt.markdown, to_markdown(result, dir.empty() ? "." : dir.string()));
  }
  return path;
}

void run(const CommandOptions& opt) {
  const Entry* entry = nullptr;
  for (const auto& e : registry())
    if (opt.name == e.name) entry = &e;
  Options o;
  o.quick = opt.quick;
  o.out_dir = opt.out;
  o.seed = opt.seed;
  o.hot_mesh3 = opt.hot_mesh3;
  o.stop = &cli::install_interrupt_handler();
  cli::ProgressBar bar("hot_experiments " + opt.name);
  int step = 0;
  o.progress = [&bar, &step](const std::string& what) { bar.update(++step, 0, what); };
  const Result result = entry->run(o);
  bar.finish();
  const auto json = to_json(result);
  const std::string path = write_result(opt, result, json);
  if (opt.json)
    std::cout << json.dump(2) << "\n";
  else
    std::cout << to_table(result) << "wrote " << path << "\n";
  if (o.stop->load())
    throw cli::Interrupted(cli::interrupt_signal(), std::string("interrupted by ") +
                                                        cli::signal_name(cli::interrupt_signal()) +
                                                        " (the rows so far were written to " + path + ")");
}

}  // namespace

}  // namespace hot::experiments

int main(int argc, char** argv) {
  CLI::App app{hot::experiments::description()};
  auto opt = std::make_shared<hot::experiments::CommandOptions>();
  hot::experiments::declare_options(app, *opt);
  app.callback([opt] { hot::experiments::run(*opt); });
  hot::cli::install_signal_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every usage error exits 2, as `hot` does
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const hot::cli::Interrupted& e) {
    std::cerr << "hot_experiments: " << e.what() << "\n";
    return 128 + e.signal;
  } catch (const hot::Error& e) {
    std::cerr << "hot_experiments: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hot_experiments: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
