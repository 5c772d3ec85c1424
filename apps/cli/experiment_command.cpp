#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "hot/core/error.hpp"
#include "experiments/experiments.hpp"
#include "hot/io/io.hpp"
#include "progress.hpp"

namespace hot::cli {

void add_experiment_command(CLI::App& app) {
  std::string names;
  for (const auto& e : experiments::registry()) names += std::string("\n  ") + e.name + ": " + e.description;
  auto* cmd = app.add_subcommand("experiment", "Run one of the paper's experiments (Section 5) with its baselines:" + names +
                                                   "\nPrints a table (or one JSON object with --json), writes plots"
                                                   " and the JSON result under DIR/NAME/.");
  struct Options {
    std::string name, out = "out/experiments", hot_mesh3, markdown;
    bool quick = false, json = false;
    std::uint64_t seed = 1;
  };
  auto opt = std::make_shared<Options>();
  std::vector<std::string> valid;
  for (const auto& e : experiments::registry()) valid.push_back(e.name);
  cmd->add_option("NAME", opt->name, "Experiment name")->required()->check(CLI::IsMember(valid));
  cmd->add_flag("--quick", opt->quick, "Reduced version (under two minutes on 2 cores)");
  cmd->add_flag("--json", opt->json, "Print exactly one JSON object on stdout");
  cmd->add_option("--out", opt->out, "Directory of plots, meshes and NAME/result.json")->capture_default_str();
  cmd->add_option("--markdown", opt->markdown, "Also write the result as a Markdown section (for docs/results.md)");
  cmd->add_option("--seed", opt->seed, "Random seed (results are deterministic for a given seed)")->capture_default_str();
  cmd->add_option("--hot-mesh3", opt->hot_mesh3,
                  "CGAL Mesh_3 baseline tool (default: hot_mesh3 next to hot; build it with `make experiments`)");
  cmd->callback([opt] {
    const experiments::Entry* entry = nullptr;
    for (const auto& e : experiments::registry())
      if (opt->name == e.name) entry = &e;
    experiments::Options o;
    o.quick = opt->quick;
    o.out_dir = opt->out;
    o.seed = opt->seed;
    o.hot_mesh3 = opt->hot_mesh3;
    o.stop = &install_interrupt_handler();
    ProgressBar bar("hot experiment " + opt->name);
    int step = 0;
    o.progress = [&bar, &step](const std::string& what) { bar.update(++step, 0, what); };
    const experiments::Result result = entry->run(o);
    bar.finish();
    const auto json = experiments::to_json(result);
    const std::string path = opt->out + "/" + opt->name + "/result.json";
    make_parent_directory(path);
    {
      const OutputSection writing;
      write_file_atomically(path, json.dump(2) + "\n");
      if (!opt->markdown.empty()) {
        make_parent_directory(opt->markdown);
        const auto dir = std::filesystem::path(opt->markdown).parent_path();
        write_file_atomically(opt->markdown, experiments::to_markdown(result, dir.empty() ? "." : dir.string()));
      }
    }
    if (opt->json)
      std::cout << json.dump(2) << "\n";
    else
      std::cout << experiments::to_table(result) << "wrote " << path << "\n";
    if (o.stop->load())
      throw Interrupted(interrupt_signal(), std::string("interrupted by ") + signal_name(interrupt_signal()) +
                                                " (the rows so far were written to " + path + ")");
  });
}

}  // namespace hot::cli
