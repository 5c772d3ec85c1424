// Hostile input through the `hot` binary, generated from the valid files of tests/data/io/ (one or two per
// reader): truncation at every line (and in the middle of every data line, and every few bytes of the binary
// files), huge, negative and non-integer declared counts, NaN/Inf coordinates and weights, bad indices, wrong
// element sizes, empty files, directories and /dev/zero. Every case runs `hot stats FILE` and
// `hot convert FILE OUT/out.mesh`, and each must end with
//   - exit code exactly 1 (not a signal, not an internal error),
//   - nothing on stdout and one line on stderr, "hot: error: FILE[:LINE]: message", naming the file at fault
//     (the input or its sibling .sol/.ele), with the line of the fault when the case knows it and the format is
//     textual, and a line inside that file when there is one,
//   - nothing written in OUT,
//   - within a hang guard (kHangGuardSeconds; a guard against hangs, not a performance test) and a memory bound
//     (peak RSS, plus RLIMIT_AS outside AddressSanitizer builds).
// A few truncations leave a valid, shorter file (a Medit file cut between sections, an OBJ cut at a line
// end): those must exit 0 or fail the same clean way.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

constexpr double kHangGuardSeconds = kAsan ? 60 : 20;
// Peak resident memory of one run: the binary on a tiny file needs ~10 MB (~60 MB with ASan).
constexpr long kMaxRssMb = kAsan ? 1536 : 512;
// Address-space limit of the child outside ASan (whose shadow memory reserves terabytes of address space).
constexpr unsigned long long kAddressSpaceBytes = 4ull << 30;

const fs::path kData = fs::path(HOT_SOURCE_DIR) / "tests" / "data" / "io";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hot_hostile_test_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// ---- running the binary ---------------------------------------------------------------------------------

struct Run {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  bool hung = false;
  long max_rss_kb = 0;
  std::string out, err;
};

Run run_hot(const std::vector<std::string>& args, const fs::path& dir, const std::string& tag) {
  const fs::path out = dir / (tag + ".stdout"), err = dir / (tag + ".stderr");
  std::vector<std::string> argv = {HOT_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::string asan_options;
  if (kAsan) {
    const char* old = std::getenv("ASAN_OPTIONS");
    asan_options =
        std::string(old ? old : "") + (old && *old ? ":" : "") + "hard_rss_limit_mb=" + std::to_string(kMaxRssMb);
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) _exit(126);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    if (kAsan) {
      ::setenv("ASAN_OPTIONS", asan_options.c_str(), 1);
    } else {
      const rlimit as{kAddressSpaceBytes, kAddressSpaceBytes};
      ::setrlimit(RLIMIT_AS, &as);
    }
    ::execv(cargv[0], cargv.data());
    _exit(127);
  }
  Run r;
  if (pid < 0) {
    r.err = "fork failed";
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  rusage usage{};
  for (;;) {
    const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > kHangGuardSeconds) {
      r.hung = true;
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.max_rss_kb = usage.ru_maxrss;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// ---- cases ----------------------------------------------------------------------------------------------

constexpr long kNoLine = 0;    // the fault has no line (binary files, whole-file problems)
constexpr long kAnyLine = -1;  // a line inside the faulty file if the message gives one (truncations)

struct Case {
  std::string label;
  std::map<std::string, std::string> files;  // written into the case's directory
  std::string input;                         // the file passed to hot
  std::string faulty;                        // the file the message must name (default: input)
  long line = kAnyLine;                      // > 0: the message must give exactly this line
  bool may_succeed = false;                  // a valid shorter file: exit 0 is fine too
  std::vector<std::string> dirs;             // directories to create (named like files)
  std::map<std::string, std::string> links;  // symbolic links: name -> target
};

long count_lines(const std::string& text) {
  if (text.empty()) return 0;
  return long(std::count(text.begin(), text.end(), '\n')) + (text.back() == '\n' ? 0 : 1);
}

// Checks one run of a must-fail (or may-succeed) case; returns what is wrong, or "".
std::string check(const Case& c, const Run& r, const fs::path& dir, const std::string& command) {
  std::ostringstream why;
  const std::string where = c.label + " [hot " + command + "]: ";
  if (r.hung) return where + "still running after the hang guard of " + std::to_string(int(kHangGuardSeconds)) + " s";
  if (r.signal) return where + "killed by signal " + std::to_string(r.signal) + "\n" + r.err;
  if (r.max_rss_kb > kMaxRssMb * 1024)
    return where + "peak RSS " + std::to_string(r.max_rss_kb / 1024) + " MB > " + std::to_string(kMaxRssMb) + " MB";
  if (c.may_succeed && r.exit_code == 0) return "";
  if (r.exit_code != 1) return where + "exit code " + std::to_string(r.exit_code) + " (expected 1)\n" + r.err;
  if (!r.out.empty()) return where + "wrote on stdout: " + r.out.substr(0, 200);
  const std::string faulty = (dir / (c.faulty.empty() ? c.input : c.faulty)).string();
  const std::string prefix = "hot: error: " + faulty;
  if (r.err.empty() || r.err.back() != '\n' || std::count(r.err.begin(), r.err.end(), '\n') != 1)
    return where + "expected one line on stderr, got: " + r.err;
  if (r.err.rfind(prefix, 0) != 0) return where + "the message does not start with '" + prefix + "': " + r.err;
  std::string rest = r.err.substr(prefix.size());
  long line = 0;
  if (!rest.empty() && rest[0] == ':' && rest.size() > 1 && std::isdigit(static_cast<unsigned char>(rest[1]))) {
    size_t i = 1;
    while (i < rest.size() && std::isdigit(static_cast<unsigned char>(rest[i]))) line = line * 10 + (rest[i++] - '0');
    rest = rest.substr(i);
  }
  if (rest.size() < 4 || rest.rfind(": ", 0) != 0) return where + "malformed message: " + r.err;
  if (c.line > 0 && line != c.line)
    return where + "expected line " + std::to_string(c.line) + ", got " + std::to_string(line) + ": " + r.err;
  if (c.line == kNoLine && line != 0) return where + "expected no line: " + r.err;
  if (line > 0) {
    const std::string name = c.faulty.empty() ? c.input : c.faulty;
    const auto it = c.files.find(name);
    const long lines = it == c.files.end() ? 0 : count_lines(it->second);
    if (line > std::max(lines, 1L))
      return where + "line " + std::to_string(line) + " beyond the file's " + std::to_string(lines) +
             " lines: " + r.err;
  }
  std::error_code ec;
  if (command == "convert" && !fs::is_empty(dir / "out", ec))
    return where + "an output was written: " + fs::directory_iterator(dir / "out")->path().string();
  return "";
}

// Runs every case (a few at a time: the runs mostly wait for the binary to start), both commands.
void run_cases(const std::string& suite, const std::vector<Case>& cases) {
  ASSERT_FALSE(cases.empty());
  std::vector<std::string> problems;
  std::mutex mutex;
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < cases.size();) {
      const Case& c = cases[i];
      const fs::path dir = scratch() / (suite + "_" + std::to_string(i));
      fs::remove_all(dir);
      fs::create_directories(dir / "out");
      for (const auto& [name, content] : c.files) std::ofstream(dir / name, std::ios::binary) << content;
      for (const auto& d : c.dirs) fs::create_directories(dir / d);
      for (const auto& [name, target] : c.links) fs::create_symlink(target, dir / name);
      const std::string input = (dir / c.input).string();
      for (const char* command : {"stats", "convert"}) {
        std::vector<std::string> args = {command, input};
        if (std::string(command) == "convert") args.push_back((dir / "out" / "out.mesh").string());
        const std::string problem = check(c, run_hot(args, dir, command), dir, command);
        if (!problem.empty()) {
          std::lock_guard<std::mutex> lock(mutex);
          problems.push_back(problem);
        }
      }
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  std::printf("[ hostile  ] %s: %zu cases, %zu runs of hot\n", suite.c_str(), cases.size(), 2 * cases.size());
  std::sort(problems.begin(), problems.end());
  for (size_t i = 0; i < problems.size() && i < 25; ++i) ADD_FAILURE() << problems[i];
  EXPECT_TRUE(problems.empty()) << problems.size() << " of " << 2 * cases.size() << " runs (" << cases.size()
                                << " cases) failed";
}

// ---- text mutations ---------------------------------------------------------------------------------------

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join(const std::vector<std::string>& lines, size_t count) {
  std::string out;
  for (size_t i = 0; i < count && i < lines.size(); ++i) out += lines[i] + "\n";
  return out;
}
std::string join(const std::vector<std::string>& lines) { return join(lines, lines.size()); }

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> t;
  std::istringstream in(line);
  for (std::string s; in >> s;) t.push_back(s);
  return t;
}

std::string untokens(const std::vector<std::string>& t) {
  std::string out;
  for (size_t i = 0; i < t.size(); ++i) out += (i ? " " : "") + t[i];
  return out;
}

// The text with token `token` of line `line` (0-based both) replaced.
std::string replace_token(const std::string& text, size_t line, size_t token, const std::string& value) {
  std::vector<std::string> lines = split_lines(text);
  std::vector<std::string> t = tokens(lines.at(line));
  t.at(token) = value;
  lines[line] = untokens(t);
  return join(lines);
}

std::string replace_line(const std::string& text, size_t line, const std::string& value) {
  std::vector<std::string> lines = split_lines(text);
  lines.at(line) = value;
  return join(lines);
}

std::string remove_line(const std::string& text, size_t line) {
  std::vector<std::string> lines = split_lines(text);
  lines.erase(lines.begin() + long(line));
  return join(lines);
}

std::string insert_line(const std::string& text, size_t before, const std::string& value) {
  std::vector<std::string> lines = split_lines(text);
  lines.insert(lines.begin() + long(before), value);
  return join(lines);
}

const std::vector<std::string> kHugeCounts = {"2147483647",           "2147483648", "500000000", "-1",
                                              "99999999999999999999", "1.5",        "1e3",       "x"};
const std::vector<std::string> kBadNumbers = {"nan",   "NaN",    "-nan",      "inf", "-inf", "Infinity",
                                              "1e999", "-1e400", "0x1p99999", "1,5", "z"};
const std::vector<std::string> kBadIndicesCommon = {"-1", "2147483648", "9223372036854775808", "x", "1.5", "1e1"};

// A base: one valid input (and its siblings) read from tests/data/io/.
struct Base {
  std::string input;
  std::map<std::string, std::string> files;
};

Base base(const std::string& input, std::initializer_list<std::string> siblings = {}) {
  Base b{input, {}};
  b.files[input] = slurp(kData / input);
  for (const auto& s : siblings) b.files[s] = slurp(kData / s);
  EXPECT_FALSE(b.files[input].empty()) << "missing " << (kData / input);
  return b;
}

Case variant(const Base& b, const std::string& label, const std::string& file, const std::string& content,
             long line = kAnyLine, bool may_succeed = false) {
  Case c;
  c.label = b.input + " (" + file + "): " + label;
  c.files = b.files;
  c.files[file] = content;
  c.input = b.input;
  c.faulty = file;
  c.line = line;
  c.may_succeed = may_succeed;
  return c;
}

// Cuts after every line (and, for data lines, in the middle of the line). `may_succeed(k)`: the first k lines
// form a valid file.
void add_truncations(std::vector<Case>& cases, const Base& b, const std::string& file,
                     const std::function<bool(size_t)>& may_succeed, const std::function<bool(size_t)>& data_line) {
  const std::vector<std::string> lines = split_lines(b.files.at(file));
  for (size_t k = 0; k < lines.size(); ++k) {
    cases.push_back(variant(b, "cut after line " + std::to_string(k), file, join(lines, k), kAnyLine, may_succeed(k)));
    const std::string& l = lines[k];
    if (data_line(k) && l.size() >= 2) {
      // in the middle of the line, at a token boundary or inside one
      cases.push_back(variant(b, "cut inside line " + std::to_string(k + 1), file,
                              join(lines, k) + l.substr(0, l.size() / 2), kAnyLine));
    }
  }
}

// Lines (0-based) of a Medit section's entries: {count line, first entry, number of entries}.
struct Section {
  size_t keyword = 0, count_line = 0, first = 0, entries = 0;
};
std::map<std::string, Section> medit_sections(const std::string& text) {
  const std::vector<std::string> lines = split_lines(text);
  std::map<std::string, Section> out;
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    const std::string k = tokens(lines[i]).empty() ? "" : tokens(lines[i])[0];
    if (k == "Vertices" || k == "Triangles" || k == "Tetrahedra" || k == "Edges" || k == "SolAtVertices") {
      Section s;
      s.keyword = i;
      s.count_line = i + 1;
      s.entries = size_t(std::stoul(tokens(lines[i + 1]).at(0)));
      s.first = i + 2 + (k == "SolAtVertices" ? 1 : 0);  // the "1 1" type line
      out[k] = s;
    }
  }
  return out;
}

// ---- Medit .mesh + .sol -----------------------------------------------------------------------------------

void add_medit_cases(std::vector<Case>& cases, const std::string& mesh, const std::string& sol, int dim) {
  const Base b = base(mesh, {sol});
  const std::string text = b.files.at(mesh);
  const std::vector<std::string> lines = split_lines(text);
  const auto sections = medit_sections(text);
  ASSERT_TRUE(sections.count("Vertices"));
  const int n = int(sections.at("Vertices").entries);
  const std::string elements = dim == 2 ? "Triangles" : "Tetrahedra";
  ASSERT_TRUE(sections.count(elements));

  // Truncation: a cut at a section end (or before End) leaves a valid file: a point set, a mesh without End,
  // the boundary triangles of a tet mesh.
  auto last_kept = [&](size_t k) {
    size_t i = k;
    while (i > 0 && tokens(lines[i - 1]).empty()) --i;
    return i;  // lines [0, i) hold the last token at i - 1
  };
  // Sections the reader does not read (Edges) are skipped by their numbers, whatever their count: a cut inside
  // one leaves a valid file too. (End is optional, so only the sections read can tell a cut file from a
  // shorter one.)
  auto section_end = [&](size_t k) {
    const size_t i = last_kept(k);
    for (const auto& [name, s] : sections) {
      if (s.entries > 0 && i == s.first + s.entries) return true;
      if (name == "Edges" && i > s.keyword && i <= s.first + s.entries) return true;
    }
    return false;
  };
  auto in_read_section = [&](size_t k) {
    for (const char* name : {"Vertices", "Triangles", "Tetrahedra"})
      if (sections.count(name)) {
        const Section& s = sections.at(name);
        if (k >= s.first && k < s.first + s.entries) return true;
      }
    return false;
  };
  add_truncations(cases, b, mesh, section_end, in_read_section);

  // Declared counts of the sections read.
  for (const char* name : {"Vertices", "Triangles", "Tetrahedra"}) {
    if (!sections.count(name)) continue;
    const Section& s = sections.at(name);
    for (const auto& v : kHugeCounts)
      cases.push_back(variant(b, std::string(name) + " count " + v, mesh, replace_token(text, s.count_line, 0, v),
                              long(s.count_line + 1)));
    for (int delta : {-1, 1})
      cases.push_back(variant(b, std::string(name) + " count off by " + std::to_string(delta), mesh,
                              replace_token(text, s.count_line, 0, std::to_string(long(s.entries) + delta))));
  }

  // NaN / Inf / unreadable coordinates: every vertex's last coordinate, every bad value on the first vertex.
  const Section& vs = sections.at("Vertices");
  for (size_t i = 0; i < vs.entries; ++i)
    cases.push_back(variant(b, "nan coordinate", mesh, replace_token(text, vs.first + i, size_t(dim - 1), "nan"),
                            long(vs.first + i + 1)));
  for (const auto& v : kBadNumbers)
    cases.push_back(variant(b, "coordinate " + v, mesh, replace_token(text, vs.first, 0, v), long(vs.first + 1)));
  // Wrong vertex sizes.
  {
    std::vector<std::string> t = tokens(lines[vs.first]);
    cases.push_back(variant(b, "vertex with one value", mesh, replace_line(text, vs.first, t[0]), long(vs.first + 1)));
    cases.push_back(variant(b, "vertex with too many values", mesh,
                            replace_line(text, vs.first, lines[vs.first] + " 0 0"), long(vs.first + 1)));
  }

  // Bad indices, on every element and every corner of the first one.
  const Section& es = sections.at(elements);
  const int per = dim + 1;
  std::vector<std::string> bad = kBadIndicesCommon;
  bad.push_back("0");
  bad.push_back(std::to_string(n + 1));
  for (size_t e = 0; e < es.entries; ++e)
    for (const auto& v : bad)
      if (e == 0 || v == "0" || v == std::to_string(n + 1))
        cases.push_back(variant(b, elements + " index " + v, mesh,
                                replace_token(text, es.first + e, size_t(per - 1), v), long(es.first + e + 1)));
  for (int a = 0; a < per; ++a)
    cases.push_back(variant(b, elements + " corner " + std::to_string(a) + " = n + 1", mesh,
                            replace_token(text, es.first, size_t(a), std::to_string(n + 1)), long(es.first + 1)));
  // Wrong element sizes.
  {
    std::vector<std::string> t = tokens(lines[es.first]);
    cases.push_back(variant(b, "element with a corner missing", mesh,
                            replace_line(text, es.first, untokens({t.begin(), t.begin() + per - 1})),
                            long(es.first + 1)));
    cases.push_back(variant(b, "element with extra values", mesh,
                            replace_line(text, es.first, lines[es.first] + " 1 1"), long(es.first + 1)));
  }
  // Other headers.
  for (size_t k = 0; k < lines.size(); ++k)
    if (lines[k].rfind("Dimension", 0) == 0)
      for (const char* d : {"Dimension 4", "Dimension -1", "Dimension x"})
        cases.push_back(variant(b, d, mesh, replace_line(text, k, d), long(k + 1)));
  if (dim == 2)
    cases.push_back(
        variant(b, "tetrahedra in 2D", mesh, insert_line(text, lines.size() - 1, "Tetrahedra\n1\n1 2 3 4 0")));

  // The sibling .sol: every truncation, counts, NaN / Inf weights, types.
  const std::string sol_text = b.files.at(sol);
  const std::vector<std::string> sol_lines = split_lines(sol_text);
  const auto sol_sections = medit_sections(sol_text);
  ASSERT_TRUE(sol_sections.count("SolAtVertices"));
  const Section& ss = sol_sections.at("SolAtVertices");
  // (a cut inside the last weight, one number on its line, leaves a valid file with another last weight: End
  // being optional, that cut cannot be told from a shorter number)
  add_truncations(
      cases, b, sol, [&](size_t k) { return k >= ss.first + ss.entries; },
      [&](size_t k) { return k >= ss.first && k + 1 < ss.first + ss.entries; });
  for (const auto& v : kHugeCounts)
    cases.push_back(variant(b, "SolAtVertices count " + v, sol, replace_token(sol_text, ss.count_line, 0, v),
                            long(ss.count_line + 1)));
  for (int delta : {-1, 1})
    cases.push_back(variant(b, "SolAtVertices count off by " + std::to_string(delta), sol,
                            replace_token(sol_text, ss.count_line, 0, std::to_string(long(ss.entries) + delta)),
                            long(ss.count_line + 1)));
  for (size_t i = 0; i < ss.entries; ++i)
    cases.push_back(variant(b, "nan weight", sol, replace_token(sol_text, ss.first + i, 0, i % 2 ? "-inf" : "nan"),
                            long(ss.first + i + 1)));
  for (const auto& v : kBadNumbers)
    cases.push_back(variant(b, "weight " + v, sol, replace_token(sol_text, ss.first, 0, v), long(ss.first + 1)));
  for (const char* types : {"1 2", "2 1 1", "0 1", "-1 1"})
    cases.push_back(variant(b, std::string("solution types ") + types, sol, replace_line(sol_text, ss.first - 1, types),
                            long(ss.first)));
}

TEST(HostileInput, MeditMeshAndSol) {
  std::vector<Case> cases;
  add_medit_cases(cases, "square.mesh", "square.sol", 2);
  add_medit_cases(cases, "tets.mesh", "tets.sol", 3);
  run_cases("medit", cases);
}

// ---- OFF ----------------------------------------------------------------------------------------------------

TEST(HostileInput, Off) {
  const Base b = base("surface.off");
  const std::string f = b.input, text = b.files.at(f);
  const std::vector<std::string> lines = split_lines(text);
  const int n = std::stoi(tokens(lines[1])[0]), m = std::stoi(tokens(lines[1])[1]);
  std::vector<Case> cases;
  add_truncations(
      cases, b, f, [](size_t) { return false; }, [](size_t k) { return k >= 1; });
  for (int which = 0; which < 2; ++which) {
    for (const auto& v : kHugeCounts)
      cases.push_back(variant(b, "count " + v, f, replace_token(text, 1, size_t(which), v), 2));
    for (int delta : {-1, 1})
      cases.push_back(variant(b, "count off by " + std::to_string(delta), f,
                              replace_token(text, 1, size_t(which), std::to_string((which ? m : n) + delta))));
  }
  for (int i = 0; i < n; ++i)
    cases.push_back(variant(b, "nan coordinate", f, replace_token(text, size_t(2 + i), 2, "nan"), 3 + i));
  for (const auto& v : kBadNumbers) cases.push_back(variant(b, "coordinate " + v, f, replace_token(text, 2, 0, v), 3));
  cases.push_back(variant(b, "vertex with 2 coordinates", f, replace_line(text, 2, "0 0"), 3));
  std::vector<std::string> bad = kBadIndicesCommon;
  bad.push_back(std::to_string(n));
  for (int e = 0; e < m; ++e)
    for (const auto& v : bad)
      if (e == 0 || v == std::to_string(n))
        cases.push_back(variant(b, "index " + v, f, replace_token(text, size_t(2 + n + e), 3, v), 3 + n + e));
  for (const char* k : {"4", "2", "0", "-1", "x"})
    cases.push_back(variant(b, std::string("face size ") + k, f, replace_token(text, size_t(2 + n), 0, k), 3 + n));
  cases.push_back(variant(b, "face with a corner missing", f, replace_line(text, size_t(2 + n), "3 0 2"), 3 + n));
  cases.push_back(variant(b, "trailing face", f, text + "3 0 1 2\n", 3 + n + m));
  cases.push_back(variant(b, "no vertices", f, "OFF\n0 0 0\n", kNoLine));
  cases.push_back(variant(b, "bad header", f, replace_line(text, 0, "OFFF"), 1));
  cases.push_back(variant(b, "4D header", f, replace_line(text, 0, "4OFF"), 1));
  run_cases("off", cases);
}

// ---- OBJ ------------------------------------------------------------------------------------------------------

TEST(HostileInput, Obj) {
  const Base b = base("surface.obj");
  const std::string f = b.input, text = b.files.at(f);
  const std::vector<std::string> lines = split_lines(text);
  auto kind = [&](size_t k) { return tokens(lines[k]).empty() ? std::string() : tokens(lines[k])[0]; };
  std::vector<size_t> v_lines, f_lines;
  for (size_t k = 0; k < lines.size(); ++k) {
    if (kind(k) == "v") v_lines.push_back(k);
    if (kind(k) == "f") f_lines.push_back(k);
  }
  const int n = int(v_lines.size());
  std::vector<Case> cases;
  // No counts: every cut at a line end is a valid, smaller OBJ; a cut inside a v or f line is not.
  add_truncations(
      cases, b, f, [](size_t) { return true; }, [&](size_t k) { return kind(k) == "v" || kind(k) == "f"; });
  for (size_t k : v_lines)
    cases.push_back(variant(b, "nan coordinate", f, replace_token(text, k, 3, "nan"), long(k + 1)));
  for (const auto& v : kBadNumbers)
    cases.push_back(variant(b, "coordinate " + v, f, replace_token(text, v_lines[0], 1, v), long(v_lines[0] + 1)));
  cases.push_back(
      variant(b, "vertex with 2 coordinates", f, replace_line(text, v_lines[0], "v 0 0"), long(v_lines[0] + 1)));
  // (-1 is the last vertex defined so far: a valid OBJ index)
  std::vector<std::string> bad = {
      "2147483648",           "9223372036854775808", "x", "1.5", "1e1", "0", std::to_string(n + 1),
      std::to_string(-n - 1), "-9223372036854775808"};
  for (size_t k : f_lines)
    for (const auto& v : bad) {
      std::vector<std::string> t = tokens(lines[k]);
      const size_t slash = t[1].find('/');
      t[1] = v + (slash == std::string::npos ? "" : t[1].substr(slash));
      cases.push_back(variant(b, "index '" + t[1] + "'", f, replace_line(text, k, untokens(t)), long(k + 1)));
    }
  cases.push_back(variant(b, "no v line", f, "a text file, not an OBJ\nvt 0 0\n", kNoLine));
  cases.push_back(variant(b, "binary garbage", f,
                          std::string("\x7f\x45\x4c\x46\x02\x01\x01\0\0\0", 10) + std::string(200, '\x90'), kNoLine));
  cases.push_back(variant(b, "face with 2 corners", f, replace_line(text, f_lines[0], "f 1 2"), long(f_lines[0] + 1)));
  cases.push_back(
      variant(b, "face with 4 corners", f, replace_line(text, f_lines[0], "f 1 2 3 4"), long(f_lines[0] + 1)));
  run_cases("obj", cases);
}

// ---- PLY ------------------------------------------------------------------------------------------------------

TEST(HostileInput, PlyAscii) {
  const Base b = base("ascii.ply");
  const std::string f = b.input, text = b.files.at(f);
  const std::vector<std::string> lines = split_lines(text);
  size_t end_header = 0, vertex_line = 0, face_line = 0;
  for (size_t k = 0; k < lines.size(); ++k) {
    if (lines[k] == "end_header") end_header = k;
    if (lines[k].rfind("element vertex", 0) == 0) vertex_line = k;
    if (lines[k].rfind("element face", 0) == 0) face_line = k;
  }
  ASSERT_GT(end_header, 0u);
  const int n = std::stoi(tokens(lines[vertex_line])[2]), m = std::stoi(tokens(lines[face_line])[2]);
  const size_t first_vertex = end_header + 1, first_face = first_vertex + size_t(n);
  std::vector<Case> cases;
  add_truncations(
      cases, b, f, [](size_t) { return false; }, [&](size_t k) { return k > end_header; });
  for (size_t line : {vertex_line, face_line}) {
    for (const auto& v : kHugeCounts)
      cases.push_back(variant(b, "count " + v, f, replace_token(text, line, 2, v), long(line + 1)));
    for (int delta : {-1, 1})
      cases.push_back(variant(b, "count off by " + std::to_string(delta), f,
                              replace_token(text, line, 2, std::to_string((line == vertex_line ? n : m) + delta))));
  }
  for (int i = 0; i < n; ++i)
    cases.push_back(variant(b, "nan coordinate", f, replace_token(text, first_vertex + size_t(i), 2, "nan"),
                            long(first_vertex + size_t(i) + 1)));
  for (const auto& v : kBadNumbers)
    cases.push_back(variant(b, "coordinate " + v, f, replace_token(text, first_vertex, 0, v), long(first_vertex + 1)));
  std::vector<std::string> bad = kBadIndicesCommon;
  bad.push_back(std::to_string(n));
  for (int e = 0; e < m; ++e)
    for (const auto& v : bad)
      if (e == 0 || v == std::to_string(n))
        cases.push_back(variant(b, "index " + v, f, replace_token(text, first_face + size_t(e), 3, v),
                                long(first_face + size_t(e) + 1)));
  for (const char* k : {"4", "2", "0", "-1", "99999999999999999999", "9223372036854775807"})
    cases.push_back(
        variant(b, std::string("face size ") + k, f, replace_token(text, first_face, 0, k), long(first_face + 1)));
  cases.push_back(variant(b, "trailing values", f, text + "0 1\n", long(lines.size() + 1)));
  cases.push_back(
      variant(b, "no x", f, replace_line(text, vertex_line + 1, "property float w"), long(vertex_line + 1)));
  cases.push_back(variant(b, "float indices", f,
                          replace_line(text, face_line + 1, "property list uchar float vertex_indices"),
                          long(face_line + 1)));
  cases.push_back(variant(b, "bad format", f, replace_line(text, 1, "format ascii 2.0"), 2));
  cases.push_back(variant(b, "middle endian", f, replace_line(text, 1, "format binary_middle_endian 1.0"), 2));
  cases.push_back(variant(b, "not ply", f, replace_line(text, 0, "plx"), 1));
  run_cases("ply_ascii", cases);
}

// Binary files: the text header, then records.
struct BinaryPly {
  std::string header, body;
  bool big = false;
};
BinaryPly split_ply(const std::string& bytes) {
  const size_t at = bytes.find("end_header\n");
  EXPECT_NE(at, std::string::npos);
  BinaryPly p{bytes.substr(0, at + 11), bytes.substr(at + 11)};
  p.big = bytes.find("binary_big_endian") != std::string::npos;
  return p;
}

template <class T>
std::string encode(T value, bool big) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &value, sizeof(T));
  if (big) std::reverse(s.begin(), s.end());
  return s;
}

TEST(HostileInput, PlyBinary) {
  std::vector<Case> cases;
  for (const char* name : {"binary_le.ply", "binary_be.ply"}) {
    const Base b = base(name);
    const std::string f = b.input, bytes = b.files.at(f);
    const BinaryPly p = split_ply(bytes);
    // The test files' layout: vertex = x y z (double) + confidence (float); face = uchar 3 + 3 int + uchar flags.
    const size_t vertex_size = 28, face_size = 14, n = 4, m = 4;
    ASSERT_EQ(p.body.size(), n * vertex_size + m * face_size) << name;
    const std::vector<std::string> header_lines = split_lines(p.header);
    for (size_t k = 0; k < header_lines.size(); ++k)
      cases.push_back(variant(b, "cut after header line " + std::to_string(k), f, join(header_lines, k)));
    for (size_t cut = 0; cut < p.body.size(); cut += 5)
      cases.push_back(
          variant(b, "cut at body byte " + std::to_string(cut), f, p.header + p.body.substr(0, cut), kNoLine));
    cases.push_back(variant(b, "one byte too many", f, bytes + "\n", kNoLine));
    size_t vertex_line = 0;
    for (size_t k = 0; k < header_lines.size(); ++k)
      if (header_lines[k].rfind("element vertex", 0) == 0) vertex_line = k;
    for (const auto& v : kHugeCounts)
      cases.push_back(variant(b, "vertex count " + v, f, replace_token(p.header, vertex_line, 2, v) + p.body));
    for (const std::string v : {"3", "5"})
      cases.push_back(variant(b, "vertex count " + v, f, replace_token(p.header, vertex_line, 2, v) + p.body));
    const double bad_doubles[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                  -std::numeric_limits<double>::infinity()};
    for (size_t i = 0; i < n; ++i)
      for (double v : bad_doubles) {
        std::string body = p.body;
        body.replace(i * vertex_size + 8 * (i % 3), 8, encode(v, p.big));
        cases.push_back(
            variant(b, "non-finite coordinate of vertex " + std::to_string(i), f, p.header + body, kNoLine));
      }
    for (size_t e = 0; e < m; ++e)
      for (int32_t v : {-1, int32_t(n), INT32_MAX, INT32_MIN}) {
        std::string body = p.body;
        body.replace(n * vertex_size + e * face_size + 1 + 4 * (e % 3), 4, encode(v, p.big));
        cases.push_back(
            variant(b, "index " + std::to_string(v) + " in face " + std::to_string(e), f, p.header + body, kNoLine));
      }
    for (unsigned char k : {0, 2, 4, 255}) {
      std::string body = p.body;
      body[n * vertex_size] = char(k);
      cases.push_back(variant(b, "face size " + std::to_string(k), f, p.header + body, kNoLine));
    }
  }
  run_cases("ply_binary", cases);
}

// ---- STL ------------------------------------------------------------------------------------------------------

TEST(HostileInput, StlAscii) {
  const Base b = base("ascii.stl");
  const std::string f = b.input, text = b.files.at(f);
  const std::vector<std::string> lines = split_lines(text);
  std::vector<size_t> vertex_lines;
  for (size_t k = 0; k < lines.size(); ++k)
    if (lines[k].rfind("vertex", 0) == 0) vertex_lines.push_back(k);
  std::vector<Case> cases;
  // (a cut inside the last line, "endsolid NAME", may only shorten the name)
  add_truncations(
      cases, b, f, [](size_t) { return false; }, [&](size_t k) { return k > 0 && k + 1 < lines.size(); });
  for (size_t k : vertex_lines)
    cases.push_back(variant(b, "nan coordinate", f, replace_token(text, k, 3, "nan"), long(k + 1)));
  for (const auto& v : kBadNumbers)
    cases.push_back(
        variant(b, "coordinate " + v, f, replace_token(text, vertex_lines[0], 1, v), long(vertex_lines[0] + 1)));
  cases.push_back(variant(b, "vertex with 2 coordinates", f, replace_line(text, vertex_lines[0], "vertex 0 0")));
  cases.push_back(variant(b, "facet with 2 vertices", f, remove_line(text, vertex_lines[0])));
  cases.push_back(variant(b, "facet with 4 vertices", f, insert_line(text, vertex_lines[0], lines[vertex_lines[0]]),
                          long(vertex_lines[0] + 4)));
  cases.push_back(variant(b, "no endsolid", f, join(lines, lines.size() - 1)));
  cases.push_back(variant(b, "trailing garbage", f, text + "garbage\n", long(lines.size() + 1)));
  run_cases("stl_ascii", cases);
}

TEST(HostileInput, StlBinary) {
  const Base b = base("binary.stl");
  const std::string f = b.input, bytes = b.files.at(f);
  ASSERT_EQ(bytes.size(), 84u + 4 * 50);
  std::vector<Case> cases;
  for (size_t cut = 0; cut < bytes.size(); cut += 5)
    if (cut > 0) cases.push_back(variant(b, "cut at byte " + std::to_string(cut), f, bytes.substr(0, cut), kNoLine));
  for (size_t extra : {1, 49, 51})
    cases.push_back(variant(b, "extra bytes " + std::to_string(extra), f, bytes + std::string(extra, '\0'), kNoLine));
  for (uint32_t count : {0u, 3u, 5u, 500000000u, 0x7fffffffu, 0xffffffffu}) {
    std::string s = bytes;
    s.replace(80, 4, encode(count, false));
    cases.push_back(variant(b, "count " + std::to_string(count), f, s, kNoLine));
  }
  const float bad_floats[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  for (size_t t = 0; t < 4; ++t)
    for (float v : bad_floats) {
      std::string s = bytes;
      s.replace(84 + t * 50 + 12 + 4 * (t % 9), 4, encode(v, false));
      cases.push_back(variant(b, "non-finite coordinate in triangle " + std::to_string(t), f, s, kNoLine));
    }
  run_cases("stl_binary", cases);
}

// ---- Gmsh .msh ------------------------------------------------------------------------------------------------

// Line (0-based) of the first line equal to `what`, or npos.
size_t find_line(const std::vector<std::string>& lines, const std::string& what, size_t from = 0) {
  for (size_t i = from; i < lines.size(); ++i)
    if (lines[i] == what) return i;
  return std::string::npos;
}

void add_msh_ascii_cases(std::vector<Case>& cases, const std::string& name) {
  const Base b = base(name);
  const std::string f = b.input, text = b.files.at(f);
  const std::vector<std::string> lines = split_lines(text);
  const bool v4 = lines[1].rfind("4.1", 0) == 0;
  const size_t nodes = find_line(lines, "$Nodes"), elements = find_line(lines, "$Elements");
  const size_t end_nodes = find_line(lines, "$EndNodes");
  ASSERT_NE(nodes, std::string::npos);
  ASSERT_NE(end_nodes, std::string::npos);
  // a cut right after a section's end (from $EndNodes on: a point set, then a mesh) leaves a valid file
  add_truncations(
      cases, b, f, [&](size_t k) { return k > end_nodes && lines[k - 1].rfind("$End", 0) == 0; },
      [&](size_t k) { return k > nodes; });
  // the node and element counts (2.2: the line after the section; 4.1: its first two tokens)
  for (size_t section : {nodes, elements})
    for (size_t token : v4 ? std::vector<size_t>{0, 1} : std::vector<size_t>{0})
      for (const auto& v : kHugeCounts)
        cases.push_back(variant(b, "count " + v, f, replace_token(text, section + 1, token, v), long(section + 2)));
  // a coordinate and a node tag of an element
  const size_t first_coordinate = v4 ? nodes + 3 + size_t(std::stoi(tokens(lines[nodes + 2])[3])) : nodes + 2;
  const size_t coordinate_token = v4 ? 0 : 1;
  for (const auto& v : kBadNumbers)
    cases.push_back(variant(b, "coordinate " + v, f, replace_token(text, first_coordinate, coordinate_token, v),
                            long(first_coordinate + 1)));
  const size_t first_element = v4 ? elements + 3 : elements + 2;
  const size_t node_token = tokens(lines[first_element]).size() - 1;
  for (const char* v : {"-1", "0", "999999", "9223372036854775808", "x", "1.5"})
    cases.push_back(
        variant(b, std::string("element node tag ") + v, f, replace_token(text, first_element, node_token, v)));
  if (!v4) {
    cases.push_back(
        variant(b, "element type 99", f, replace_token(text, first_element, 1, "99"), long(first_element + 1)));
    cases.push_back(variant(b, "element type 3 (quadrangle)", f, replace_token(text, first_element, 1, "3")));
    cases.push_back(
        variant(b, "tag count -1", f, replace_token(text, first_element, 2, "-1"), long(first_element + 1)));
    cases.push_back(variant(b, "tag count 2147483647", f, replace_token(text, first_element, 2, "2147483647"),
                            long(first_element + 1)));
  } else {
    cases.push_back(
        variant(b, "block element type 99", f, replace_token(text, elements + 2, 2, "99"), long(elements + 3)));
    cases.push_back(variant(b, "block dimension 7", f, replace_token(text, elements + 2, 0, "7"), long(elements + 3)));
    cases.push_back(
        variant(b, "block count huge", f, replace_token(text, elements + 2, 3, "500000000"), long(elements + 3)));
  }
  cases.push_back(variant(b, "duplicate node tag", f,
                          replace_token(text, v4 ? nodes + 4 : nodes + 3, 0, v4 ? tokens(lines[nodes + 3])[0] : "1")));
  cases.push_back(variant(b, "version 4.0", f, replace_line(text, 1, "4.0 0 8"), 2));
  cases.push_back(variant(b, "version x", f, replace_line(text, 1, "x 0 8"), 2));
  cases.push_back(variant(b, "data size 4", f, replace_line(text, 1, v4 ? "4.1 0 4" : "2.2 0 4"), 2));
  cases.push_back(variant(b, "no $EndNodes", f, remove_line(text, find_line(lines, "$EndNodes"))));
  cases.push_back(variant(b, "no $MeshFormat", f, join(std::vector<std::string>(lines.begin() + 3, lines.end())), 1));
  cases.push_back(variant(b, "unterminated section", f, text + "$Comments\nhello\n"));
  cases.push_back(variant(b, "garbage after", f, text + "garbage\n", long(lines.size() + 1)));
}

TEST(HostileInput, MshAscii) {
  std::vector<Case> cases;
  add_msh_ascii_cases(cases, "tets.msh");
  add_msh_ascii_cases(cases, "square22.msh");
  run_cases("msh_ascii", cases);
}

TEST(HostileInput, MshBinary) {
  std::vector<Case> cases;
  for (const char* name : {"tets_bin.msh", "square22_bin.msh"}) {
    const Base b = base(name);
    const std::string f = b.input, bytes = b.files.at(f);
    // a cut right after a section's end (from $EndNodes on) leaves a valid file
    auto ends_a_section = [&](size_t cut) {
      std::string head = bytes.substr(0, cut);
      if (!head.empty() && head.back() == '\n') head.pop_back();
      for (const std::string end : {"$EndNodes", "$EndElements", "$EndNodeData"})
        if (head.size() >= end.size() && head.compare(head.size() - end.size(), end.size(), end) == 0) return true;
      return false;
    };
    for (size_t cut = 1; cut < bytes.size(); cut += 3)
      cases.push_back(
          variant(b, "cut at byte " + std::to_string(cut), f, bytes.substr(0, cut), kAnyLine, ends_a_section(cut)));
    // every 8-byte (4.1) or 4-byte (2.2) word after $Nodes / $Elements replaced by a huge value or -1
    const bool v4 = bytes.find("4.1 1 8") != std::string::npos;
    for (const char* section : {"$Nodes\n", "$Elements\n", "$Entities\n"}) {
      const size_t at = bytes.find(section);
      if (at == std::string::npos) continue;
      const size_t start = at + std::strlen(section) +
                           (v4 ? 0 : bytes.find('\n', at + std::strlen(section)) + 1 - (at + std::strlen(section)));
      const size_t word = v4 ? 8 : 4;
      for (size_t w = 0; w < 10; ++w)
        for (unsigned long long v : {0x7fffffffull, 0xffffffffull, 0xffffffffffffffffull, 500000000ull}) {
          std::string s = bytes;
          if (start + (w + 1) * word > s.size()) continue;
          s.replace(start + w * word, word,
                    word == 8 ? encode<unsigned long long>(v, false) : encode<uint32_t>(uint32_t(v), false));
          cases.push_back(variant(
              b,
              std::string(section, std::strlen(section) - 1) + " word " + std::to_string(w) + " = " + std::to_string(v),
              f, s, kAnyLine, true));
        }
    }
    cases.push_back(variant(b, "big-endian marker", f,
                            std::string(bytes).replace(bytes.find("8\n") + 2, 4, encode<int32_t>(1, true))));
  }
  run_cases("msh_binary", cases);
}

// ---- VTU --------------------------------------------------------------------------------------------------------

TEST(HostileInput, Vtu) {
  std::vector<Case> cases;
  for (const char* name : {"tets.vtu", "tets_zlib.vtu"}) {
    const Base b = base(name);
    const std::string f = b.input, text = b.files.at(f);
    const std::vector<std::string> lines = split_lines(text);
    add_truncations(
        cases, b, f, [](size_t) { return false; }, [](size_t) { return true; });
    for (const auto& v : kHugeCounts) {
      std::string s = text;
      const size_t at = s.find("NumberOfPoints=\"") + 16;
      s.replace(at, s.find('"', at) - at, v);
      cases.push_back(variant(b, "NumberOfPoints " + v, f, s));
      s = text;
      const size_t at2 = s.find("NumberOfCells=\"") + 15;
      s.replace(at2, s.find('"', at2) - at2, v);
      cases.push_back(variant(b, "NumberOfCells " + v, f, s));
    }
    // every character of the binary payloads flipped, one at a time (a few hundred)
    const size_t body = text.find("<Points>");
    for (size_t i = body; i < text.size(); i += 7) {
      std::string s = text;
      s[i] = s[i] == 'A' ? 'B' : 'A';
      cases.push_back(variant(b, "byte " + std::to_string(i) + " changed", f, s, kAnyLine, true));
    }
    for (const char* attr :
         {"header_type=\"UInt64\"", "byte_order=\"LittleEndian\"", "format=\"binary\"", "format=\"ascii\""}) {
      std::string s = text;
      const size_t at = s.find(attr);
      if (at == std::string::npos) continue;
      s.replace(at, std::strlen(attr), "header_type=\"Int7\"");
      cases.push_back(variant(b, std::string("attribute ") + attr + " replaced", f, s, kAnyLine, true));
    }
  }
  run_cases("vtu", cases);
}

// ---- TetGen / Triangle .node + .ele -----------------------------------------------------------------------------

void add_tetgen_cases(std::vector<Case>& cases, const std::string& node, const std::string& ele, bool attribute) {
  for (const std::string& input : {node, ele}) {
    const Base b = base(input, {input == node ? ele : node});
    for (const std::string& file : {node, ele}) {
      const std::string text = b.files.at(file);
      const std::vector<std::string> lines = split_lines(text);
      size_t header = 0;
      while (lines[header].rfind('#', 0) == 0) ++header;
      const std::vector<std::string> h = tokens(lines[header]);
      const int count = std::stoi(h[0]);
      const int base_index = std::stoi(tokens(lines[header + 1])[0]);
      add_truncations(
          cases, b, file, [](size_t) { return false; }, [&](size_t k) { return k >= header; });
      // (through the .ele as input, the truncations are enough to show that the faulty file is named; the value
      // mutations are the same code as through the .node)
      if (input == ele) continue;
      for (size_t token = 0; token < h.size(); ++token)
        for (const auto& v : kHugeCounts)
          if (token == 0 || v == "-1" || v == "2147483647" || v == "x")
            cases.push_back(variant(b, "header value " + std::to_string(token) + " = " + v, file,
                                    replace_token(text, header, token, v),
                                    v == "2147483647" && token > 0 ? kAnyLine : long(header + 1)));
      for (int delta : {-1, 1})
        cases.push_back(variant(b, "count off by " + std::to_string(delta), file,
                                replace_token(text, header, 0, std::to_string(count + delta))));
      cases.push_back(
          variant(b, "header dimension/nodes 5", file, replace_token(text, header, 1, "5"), long(header + 1)));
      cases.push_back(variant(b, "first line with an extra value", file,
                              replace_line(text, header + 1, lines[header + 1] + " 7"), long(header + 2)));
      const std::vector<std::string> first = tokens(lines[header + 1]);
      cases.push_back(variant(b, "first line with a value missing", file,
                              replace_line(text, header + 1, untokens({first.begin(), first.end() - 1})),
                              long(header + 2)));
      cases.push_back(variant(b, "id out of sequence", file, replace_token(text, header + 2, 0, "7"),
                              file == node ? long(header + 3) : kAnyLine, file == ele));
      if (file == node) {
        const int dim = std::stoi(h[1]);
        for (int i = 0; i < count; ++i)
          cases.push_back(variant(b, "nan coordinate", file,
                                  replace_token(text, header + 1 + size_t(i), size_t(dim), "nan"),
                                  long(header + 2 + size_t(i))));
        for (const auto& v : kBadNumbers)
          cases.push_back(variant(b, "coordinate " + v, file, replace_token(text, header + 1, 1, v), long(header + 2)));
        if (attribute)
          for (const auto& v : kBadNumbers)
            cases.push_back(
                variant(b, "weight " + v, file, replace_token(text, header + 1, size_t(dim + 1), v), long(header + 2)));
      } else {
        std::vector<std::string> bad = kBadIndicesCommon;
        bad.push_back(std::to_string(base_index - 1));
        bad.push_back(std::to_string(5 + base_index));  // both test meshes have 5 vertices
        for (int e = 0; e < count; ++e)
          for (const auto& v : bad)
            if (e == 0 || v == std::to_string(5 + base_index))
              cases.push_back(variant(b, "index " + v, file, replace_token(text, header + 1 + size_t(e), 1, v),
                                      long(header + 2 + size_t(e))));
      }
    }
  }
}

TEST(HostileInput, TetgenNodeAndEle) {
  std::vector<Case> cases;
  add_tetgen_cases(cases, "tets.node", "tets.ele", true);
  add_tetgen_cases(cases, "square.node", "square.ele", false);
  run_cases("tetgen", cases);
}

// ---- not files: empty, blank, directories, devices, missing -------------------------------------------------

TEST(HostileInput, EmptyFilesDirectoriesAndDevices) {
  std::vector<Case> cases;
  auto add = [&](const std::string& label, const std::string& input, const std::string& faulty,
                 std::function<void(Case&)> setup) {
    Case c;
    c.label = label;
    c.input = input;
    c.faulty = faulty;
    c.line = kNoLine;
    setup(c);
    cases.push_back(c);
  };
  for (const std::string ext : {"mesh", "off", "obj", "ply", "stl", "node", "ele"}) {
    const std::string f = "x." + ext;
    const std::string faulty = ext == "ele" ? "x.node" : f;  // an .ele is read with its .node
    add("empty " + f, f, f, [&](Case& c) {
      c.files[f] = "";
      if (ext == "ele") c.files["x.node"] = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n";
    });
    add("blank " + f, f, f, [&](Case& c) {
      c.files[f] = "\n \t\n\r\n";
      if (ext == "ele") c.files["x.node"] = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n";
    });
    add("directory " + f, f, f, [&](Case& c) {
      c.dirs.push_back(f);
      if (ext == "ele") c.files["x.node"] = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n";
    });
    add("/dev/zero as " + f, f, f, [&](Case& c) {
      c.links[f] = "/dev/zero";
      if (ext == "ele") c.files["x.node"] = "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n";
    });
    add("missing " + f, f, faulty, [&](Case&) {});
    add("dangling link " + f, f, faulty, [&](Case& c) { c.links[f] = "nowhere/at/all"; });
  }
  add("/dev/zero", "/dev/zero", "", [](Case& c) { c.label = "/dev/zero itself"; });
  cases.back().input = "zero";  // a name without extension
  cases.back().links["zero"] = "/dev/zero";
  // The siblings of a valid mesh: a .sol or an .ele that exists but cannot be read is reported, not skipped.
  const std::string square = slurp(kData / "square.mesh"), node = slurp(kData / "square.node");
  for (const char* kind : {"empty", "directory", "/dev/zero", "dangling link"}) {
    add(std::string(kind) + " sibling .sol", "square.mesh", "square.sol", [&](Case& c) {
      c.files["square.mesh"] = square;
      if (std::string(kind) == "empty") c.files["square.sol"] = "";
      if (std::string(kind) == "directory") c.dirs.push_back("square.sol");
      if (std::string(kind) == "/dev/zero") c.links["square.sol"] = "/dev/zero";
      if (std::string(kind) == "dangling link") c.links["square.sol"] = "nowhere";
    });
    add(std::string(kind) + " sibling .ele", "square.node", "square.ele", [&](Case& c) {
      c.files["square.node"] = node;
      if (std::string(kind) == "empty") c.files["square.ele"] = "";
      if (std::string(kind) == "directory") c.dirs.push_back("square.ele");
      if (std::string(kind) == "/dev/zero") c.links["square.ele"] = "/dev/zero";
      if (std::string(kind) == "dangling link") c.links["square.ele"] = "nowhere";
    });
  }
  run_cases("files", cases);
}

}  // namespace

namespace {

// A square plus 10^6 copies of one interior point (issue 28: the graph check's sweep paired every copy with every
// other, 14.7 s at 10^5): read and meshed well inside the hang guard, every copy one vertex of the domain.
TEST(HostileInput, PolyWithAMillionCopiesOfOnePointIsNotQuadratic) {
  const fs::path poly = scratch() / "copies.poly", mesh = scratch() / "copies.mesh";
  {
    std::ofstream out(poly);
    const int copies = 1000000;
    out << 4 + copies << " 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n";
    for (int i = 0; i < copies; ++i) out << 5 + i << " 0.5 0.5\n";
    out << "4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n";
  }
  const auto r = run_hot({"optimize", "--domain", poly.string(), "--vertices", "200", "-q", "-o", mesh.string()},
                         scratch(), "copies");
  EXPECT_FALSE(r.hung) << "killed after " << kHangGuardSeconds << " s";
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(mesh));
}

}  // namespace
