// The experiment registry and the table / JSON renderings of a result.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "hot/core/error.hpp"
#include "experiments/experiments.hpp"

namespace hot::experiments {

std::span<const Entry> registry() {
  static const Entry entries[] = {
      {"laplace", "Fig. 7: Laplace equation on the unit disk, L2 error vs mesh size (CVT, ODT, HOT22/HOT11 w, wx)",
       &laplace},
      {"sphere", "Fig. 9: ODT ball -> HOT weights / positions / both, with CGAL Mesh_3 lloyd/odt/exude baselines",
       &sphere},
      {"tetweights", "Fig. 11: *3 weight-only optimisation of a given ODT tet mesh (30 iterations and exact)",
       &tetweights},
      {"condition", "Section 5: condition numbers of primal/dual Dirichlet Laplacians, CVT vs *1-HOT22", &condition},
      {"stars", "Section 5: L1/Linf errors of *k and (*k)^-1, CVT/ODT vs *k-HOT", &stars},
      {"hot11", "Section 5: HOT11 vs HOT22 on the disk, iterations and time to convergence of every star",
       &convergence},
  };
  return entries;
}

nlohmann::ordered_json to_json(const Result& r) {
  nlohmann::ordered_json j;
  j["experiment"] = r.experiment;
  j["rows"] = r.rows;
  j["files"] = r.files;
  j["paper"] = r.paper;
  j["notes"] = r.notes;
  return j;
}

namespace {
std::string cell(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return std::to_string(v.get<long long>());
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
  }
  return v.dump();
}
// The table's columns: the result's own, else the keys of its first row.
std::vector<std::string> columns_of(const Result& r) {
  std::vector<std::string> cols = r.columns;
  if (cols.empty() && !r.rows.empty())
    for (const auto& [k, v] : r.rows.front().items()) cols.push_back(k);
  return cols;
}
}  // namespace

std::string to_table(const Result& r) {
  const std::vector<std::string> cols = columns_of(r);
  std::vector<std::vector<std::string>> cells;
  std::vector<size_t> width(cols.size());
  for (size_t c = 0; c < cols.size(); ++c) width[c] = cols[c].size();
  for (const auto& row : r.rows) {
    std::vector<std::string> line;
    for (size_t c = 0; c < cols.size(); ++c) {
      line.push_back(row.contains(cols[c]) ? cell(row[cols[c]]) : "-");
      width[c] = std::max(width[c], line.back().size());
    }
    cells.push_back(std::move(line));
  }
  std::ostringstream out;
  out << "experiment " << r.experiment << "\n";
  auto emit = [&](const std::vector<std::string>& line) {
    for (size_t c = 0; c < cols.size(); ++c) {
      const std::string& s = line[c];
      if (c) out << "  ";
      if (c == 0)
        out << s << std::string(width[c] - s.size(), ' ');
      else
        out << std::string(width[c] - s.size(), ' ') << s;
    }
    out << "\n";
  };
  emit(cols);
  for (const auto& line : cells) emit(line);
  for (const auto& n : r.notes) out << "note: " << n << "\n";
  for (const auto& f : r.files) out << "wrote " << f << "\n";
  return out.str();
}

std::string to_markdown(const Result& r, const std::string& relative_to) {
  namespace fs = std::filesystem;
  const std::vector<std::string> cols = columns_of(r);
  std::ostringstream out;
  std::string title = r.experiment;
  for (const auto& e : registry())
    if (r.experiment == e.name) title += " — " + std::string(e.description);
  out << "## " << title << "\n\n";
  out << "`hot_experiments " << r.experiment << "`\n\n";
  out << "|";
  for (const auto& c : cols) out << " " << c << " |";
  out << "\n|";
  for (size_t c = 0; c < cols.size(); ++c) out << (c ? " ---: |" : " --- |");
  out << "\n";
  for (const auto& row : r.rows) {
    out << "|";
    for (const auto& c : cols) {
      std::string s = row.contains(c) ? cell(row[c]) : "-";
      for (char& ch : s)
        if (ch == '|') ch = '/';
      out << " " << s << " |";
    }
    out << "\n";
  }
  out << "\n";
  if (!r.paper.empty()) {
    out << "**Paper:**\n\n";
    for (const auto& [k, v] : r.paper.items())
      out << "- " << k << ": " << (v.is_string() ? v.get<std::string>() : v.dump()) << "\n";
    out << "\n";
  }
  if (!r.notes.empty()) {
    out << "**Settings and notes:**\n\n";
    for (const auto& n : r.notes) out << "- " << n << "\n";
    out << "\n";
  }
  for (const auto& f : r.files) {
    if (fs::path(f).extension() != ".svg") continue;
    std::error_code ec;
    const fs::path rel = fs::relative(fs::absolute(f), fs::absolute(relative_to), ec);
    out << "![" << fs::path(f).stem().string() << "](" << (ec ? f : rel.string()) << ")\n";
  }
  out << "\n";
  return out.str();
}

std::string hot_mesh3_path(const Options& options) {
  namespace fs = std::filesystem;
  fs::path p = options.hot_mesh3;
  if (p.empty()) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    p = (ec ? fs::path(".") : self.parent_path()) / "hot_mesh3";
  }
  if (!fs::exists(p))
    throw Error("the CGAL Mesh_3 baseline tool " + p.string() +
                " is missing: build it with `cmake --build build --target hot_mesh3` (or `make experiments`)");
  return p.string();
}

}  // namespace hot::experiments
