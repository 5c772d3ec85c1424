#pragma once
// The paper's experiments (Section 5) as runnable functions, side by side with the baselines users have today
// (CVT, ODT, CGAL Mesh_3's lloyd/odt/exude). `hot_experiments NAME` (main.cpp) is a thin layer over these.
//
// Each experiment returns rows (one JSON object per method and size, columns in a fixed order), writes its
// plots (SVG) and meshes under options.out_dir, and records the paper's numbers it is compared with.
#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hot::experiments {

struct Options {
  bool quick = false;                       // reduced run: under two minutes on 2 cores
  std::string out_dir = "out/experiments";  // plots and meshes go to out_dir/<experiment>/
  std::uint64_t seed = 1;                   // every random choice derives from it (deterministic results)
  std::string hot_mesh3;                    // CGAL Mesh_3 baseline tool; empty: next to the running executable
  const std::atomic<bool>* stop = nullptr;  // Ctrl-C: finish the current step, return the rows so far
  std::function<void(const std::string& what)> progress;  // called as steps start (may be empty)
};

struct Result {
  std::string experiment;
  std::vector<std::string> columns;  // table column order (keys of the rows)
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::vector<std::string> files;                                   // plots / meshes written
  nlohmann::ordered_json paper = nlohmann::ordered_json::object();  // the paper's numbers compared with
  std::vector<std::string> notes;  // one line each: settings, deviations from the paper
};

Result laplace(const Options& options);      // Fig. 7
Result sphere(const Options& options);       // Fig. 9 (+ CGAL Mesh_3 baselines)
Result tetweights(const Options& options);   // Fig. 11
Result condition(const Options& options);    // Section 5, condition numbers
Result stars(const Options& options);        // Section 5, Hodge-star errors
Result convergence(const Options& options);  // Section 5, HOT11 vs HOT22 (experiment name "hot11")

struct Entry {
  const char* name;
  const char* description;
  Result (*run)(const Options&);
};
std::span<const Entry> registry();

// {"experiment": ..., "rows": [...], "files": [...], "paper": {...}, "notes": [...]}
nlohmann::ordered_json to_json(const Result& result);
// A table for people: the columns, numbers in %.4g, then the notes.
std::string to_table(const Result& result);
// A Markdown section for docs/results.md: the table, the paper's numbers, the notes, the plots (SVG files
// linked relative to `relative_to`, the directory of the Markdown file).
std::string to_markdown(const Result& result, const std::string& relative_to);

// Path of the hot_mesh3 tool (options.hot_mesh3, else next to the running executable); throws hot::Error
// naming the build command when it is missing.
std::string hot_mesh3_path(const Options& options);

}  // namespace hot::experiments
