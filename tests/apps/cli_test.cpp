// The command-line tool as a user meets it: bad input gives a clear message naming the file (and line) and a
// non-zero exit, never a crash; the main commands work end to end.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>
#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string out, err;
};

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hot_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result hot(const std::string& args) {
  const fs::path out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  const std::string cmd =
      std::string(HOT_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
}

// hot ARGS under `ulimit -v KB`.
Result hot_with_limit(const std::string& args, long kb) {
  const fs::path out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  const std::string cmd = "ulimit -v " + std::to_string(kb) + "; " + std::string(HOT_BINARY) + " " + args + " >" +
                          out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(("sh -c '" + cmd + "'").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out), slurp(err)};
}

fs::path write(const std::string& name, const std::string& content) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << content;
  return p;
}

// A clean failure: exit code 1 or 2 (not a signal), an error message containing every `needle`.
void expect_clean_failure(const Result& r, std::initializer_list<std::string> needles) {
  EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << "exit " << r.exit_code << "\n" << r.err;
  for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "missing '" << n << "' in: " << r.err;
}

const char* kSquareOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

TEST(CliBadInput, MissingFileNamesTheFile) {
  expect_clean_failure(hot("stats " + (scratch() / "nope.mesh").string()), {"nope.mesh"});
}

// An output folder that cannot be made is named with the reason (a file in the way here; a read-only file system
// likewise), before anything is computed.
TEST(CliBadInput, AnOutputFolderThatCannotBeMadeIsNamedWithTheReason) {
  const fs::path blocker = write("blocker", "a file, not a folder\n");
  const Result r = hot("optimize --domain disk --vertices 100 -q -o " + (blocker / "sub" / "x.mesh").string());
  expect_clean_failure(r, {"cannot create the directory", "blocker", "Not a directory"});
}

// --threads on every command, before or after its name, and HOT_THREADS: the same mesh on 1 and 2 threads;
// malformed counts are usage errors.
TEST(CliThreads, EveryCommandTakesThreadsAndTheMeshDoesNotDependOnThem) {
  const fs::path one = scratch() / "threads1.mesh", two = scratch() / "threads2.mesh";
  ASSERT_EQ(hot("--threads 1 optimize --domain disk --vertices 200 -q -o " + one.string()).exit_code, 0);
  ASSERT_EQ(hot("optimize --domain disk --vertices 200 -q --threads=2 -o " + two.string()).exit_code, 0);
  EXPECT_EQ(slurp(one), slurp(two));
  for (const char* command : {"stats", "energy", "triangulate", "convert", "optimize", "weights", "dual"})
    EXPECT_NE(hot(std::string(command) + " --help").out.find("--threads"), std::string::npos) << command;
  expect_clean_failure(hot("stats " + one.string() + " --threads x"), {"--threads"});
  expect_clean_failure(hot("--threads -3 stats " + one.string()), {"--threads"});
  const int status = std::system(("HOT_THREADS=zero " + std::string(HOT_BINARY) + " stats " + one.string() +
                                  " >/dev/null 2>" + (scratch() / "env.err").string())
                                     .c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(slurp(scratch() / "env.err").find("HOT_THREADS"), std::string::npos);
}

TEST(CliBadInput, MalformedAndTruncatedFilesNameFileAndLine) {
  const auto bad = write("bad.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n");
  expect_clean_failure(hot("stats " + bad.string()), {"bad.off:4"});
  const auto truncated = write("trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  expect_clean_failure(hot("stats " + truncated.string()), {"trunc.off"});
}

TEST(CliBadInput, NanCoordinatesAreRefused) {
  const auto nan = write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  expect_clean_failure(hot("stats " + nan.string()), {"nan.off"});
}

TEST(CliBadInput, DegenerateSimplexAndIndexOutOfRangeAreRefused) {
  const auto degenerate = write("degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  expect_clean_failure(hot("stats " + degenerate.string()), {"degenerate.off", "degenerate"});
  const auto range = write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expect_clean_failure(hot("stats " + range.string()), {"range.off"});
}

TEST(CliBadInput, OptimizeRefusesBadDomainsAndOptions) {
  expect_clean_failure(hot("optimize --vertices abc"), {"vertices"});
  expect_clean_failure(hot("optimize --vertices 2"), {"vertices"});
  const auto empty = write("empty.xy", "# nothing\n");
  expect_clean_failure(hot("optimize --domain " + empty.string() + " -o " + (scratch() / "o.mesh").string()),
                       {"empty.xy"});
  const auto bowtie = write("bowtie.xy", "0 0\n1 1\n1 0\n0 1\n");
  expect_clean_failure(hot("optimize --domain " + bowtie.string() + " -o " + (scratch() / "o.mesh").string()),
                       {"bowtie.xy"});
  // an open surface: a tetrahedron with one face missing
  const auto open = write("open.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n");
  expect_clean_failure(hot("optimize --domain " + open.string() + " -o " + (scratch() / "o.mesh").string()),
                       {"open.off", "open"});
  expect_clean_failure(hot("optimize --domain nowhere"), {"nowhere"});
}

// Option values are range-checked (NaN passed CLI11's PositiveNumber, a negative star weight made a garbage
// mesh and exit 0), and usage errors exit 2.
TEST(CliBadInput, OptionValuesAreRangeCheckedAndUsageErrorsExit2) {
  const std::string out = (scratch() / "o.mesh").string();
  expect_clean_failure(hot("optimize --stars 2:-1 -q -o " + out), {"stars:", "finite and >= 0"});
  expect_clean_failure(hot("optimize --stars 0:nan -q -o " + out), {"stars:", "finite and >= 0"});
  expect_clean_failure(hot("optimize --stars 0:0 -q -o " + out), {"no star has a positive weight"});
  expect_clean_failure(hot("optimize --tolerance nan -q -o " + out), {"tolerance"});
  expect_clean_failure(hot("triangulate --weight-noise nan -o " + out), {"--weight-noise"});
  EXPECT_EQ(hot("optimize --no-such-option").exit_code, 2);
  EXPECT_EQ(hot("optimize --vertices many").exit_code, 2);
  EXPECT_EQ(hot("optimize --help").exit_code, 0);
}

TEST(CliBadInput, WeightsRefusesNonManifoldInvertedAndMixed) {
  // three triangles on one edge
  const auto nonmanifold =
      write("nonmanifold.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0.5\n0 0.3 1\n3 0 1 2\n3 0 1 3\n3 0 1 4\n");
  expect_clean_failure(hot("weights " + nonmanifold.string() + " -o " + (scratch() / "w.mesh").string()),
                       {"nonmanifold.off", "non-manifold"});
  const auto inverted =
      write("inverted.mesh",
            "MeshVersionFormatted 1\nDimension 3\nVertices\n5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 1 1 0\n"
            "Tetrahedra\n2\n1 2 3 4 0\n2 4 3 5 0\nEnd\n");
  expect_clean_failure(hot("weights " + inverted.string() + " -o " + (scratch() / "w.mesh").string()),
                       {"inverted.mesh", "inverted"});
  const auto mixed = write("mixed.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n");
  expect_clean_failure(hot("weights " + mixed.string() + " -o " + (scratch() / "w.mesh").string()), {"mixed.off"});
}

TEST(Cli, StatsJsonIsExactlyOneObjectWithTheDocumentedFields) {
  const auto square = write("square.off", kSquareOff);
  const Result r = hot("stats --json --hot11 " + square.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* f : {"dim", "ambient_dim", "vertices", "simplices", "hidden_vertices", "volume", "outcentered",
                        "negative_dual_edges", "min_dual_edge", "hot22"})
    EXPECT_TRUE(j.contains(f)) << f;
  EXPECT_EQ(j["dim"], 2);
  EXPECT_EQ(j["simplices"], 2);
  EXPECT_TRUE(j["hot22"].contains("star0") && j["hot22"].contains("star2"));
  ASSERT_TRUE(j.contains("hot11"));
  for (const char* k : {"star0", "star1", "star2"}) EXPECT_TRUE(j["hot11"][k].is_number()) << k;
  // *2-HOT11 = sum_T int_T |x - c_T| and *2-HOT22 = sum_T int_T |x - c_T|^2, so by Cauchy-Schwarz
  // (W1 <= W2) HOT11 <= sqrt(|M| HOT22).
  const double e11 = j["hot11"]["star2"].get<double>(), e22 = j["hot22"]["star2"].get<double>();
  EXPECT_GT(e11, 0);
  EXPECT_LE(e11, std::sqrt(j["volume"].get<double>() * e22) * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(j["volume"].get<double>(), 1.0);
}

TEST(Cli, OptimizeDefaultWritesMeshWeightsPictureAndReport) {
  const fs::path mesh = scratch() / "disk.mesh", svg = scratch() / "disk.svg", rep = scratch() / "disk.json";
  const Result r = hot("optimize -q -o " + mesh.string() + " --svg " + svg.string() + " --report " + rep.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(mesh));
  EXPECT_TRUE(fs::exists(scratch() / "disk.sol"));
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(rep));
  EXPECT_EQ(j["initial"]["vertices"], 500);
  EXPECT_LT(j["final"]["outcentered"].get<int>(), j["initial"]["outcentered"].get<int>());
  EXPECT_GT(j["iterations"].size(), 5u);
  for (const auto& it : j["iterations"]) EXPECT_TRUE(it.contains("energy") && it.contains("gradient_norm"));
}

TEST(Cli, WeightsKeepRegularLeavesNoNegativeDualEdgeOnADelaunayInput) {
  const fs::path in = scratch() / "delaunay.mesh", out = scratch() / "kr.mesh", rep = scratch() / "kr.json";
  ASSERT_EQ(hot("triangulate --domain square --vertices 300 -o " + in.string()).exit_code, 0);
  for (const char* method : {"--method exact", "--star 1"}) {
    const Result r = hot("weights " + in.string() + " -o " + out.string() + " --keep-regular --report " + rep.string() +
                         " " + method);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(slurp(rep));
    EXPECT_EQ(j["before"]["negative_dual_edges"], 0);
    EXPECT_EQ(j["after"]["negative_dual_edges"], 0) << method;
    EXPECT_LE(j["energy_after"].get<double>(), j["energy_before"].get<double>());
  }
}

TEST(Cli, Hot11EnergyOptionRunsAndIsReported) {
  const fs::path mesh = scratch() / "h11.mesh", rep = scratch() / "h11.json", out = scratch() / "h11w.mesh";
  Result r =
      hot("optimize -q --vertices 80 --iterations 5 --energy hot11 -o " + mesh.string() + " --report " + rep.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(rep))["energy"], "hot11");
  r = hot("weights " + mesh.string() + " -o " + out.string() + " --energy hot11 --report " + rep.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(rep));
  EXPECT_EQ(j["energy"], "hot11");
  EXPECT_EQ(j["method"], "lbfgs");
  EXPECT_LE(j["energy_after"].get<double>(), j["energy_before"].get<double>());
  expect_clean_failure(hot("weights " + mesh.string() + " -o " + out.string() + " --energy hot11 --method exact"),
                       {"hot11"});
  expect_clean_failure(hot("optimize --energy hot33 -o " + mesh.string()), {"hot33"});
}

TEST(Cli, EveryCommandHasHelp) {
  for (const char* c : {"", "stats ", "optimize ", "weights ", "triangulate ", "convert ", "energy ", "dual "}) {
    const Result r = hot(std::string(c) + "--help");
    EXPECT_EQ(r.exit_code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c;
  }
}

// The paper's experiments are their own executable (hot_experiments, tests/apps/experiments_test.cpp), not
// a command of the installed tool.
TEST(Cli, HasNoExperimentCommand) {
  const Result r = hot("experiment condition --quick");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(hot("--help").out.find("experiment"), std::string::npos);
}

// -q and -v are accepted by every command, before or after its name: -q drops the notes ("wrote X") and
// tables, -v adds timings.
TEST(Cli, EveryCommandTakesQuietAndVerbose) {
  const fs::path mesh = scratch() / "qv.mesh";
  ASSERT_EQ(hot("triangulate --domain disk --vertices 40 --seed 1 -o " + mesh.string()).exit_code, 0);
  const std::string m = mesh.string(), o = (scratch() / "qv_out").string();
  for (const std::string& args :
       {"triangulate --domain disk --vertices 40 --seed 1 -o " + o + ".mesh", "convert " + m + " " + o + ".vtu",
        "weights " + m + " -o " + o + "_w.mesh", "dual " + m + " -o " + o + " --only json",
        "optimize --vertices 40 --iterations 2 -o " + o + "_o.mesh", "stats " + m}) {
    const Result q = hot(args + " -q");
    EXPECT_EQ(q.exit_code, 0) << args << ": " << q.err;
    EXPECT_EQ(q.err.find("wrote"), std::string::npos) << args << ": " << q.err;
    const Result v = hot("-v " + args);
    EXPECT_EQ(v.exit_code, 0) << args << ": " << v.err;
  }
  const Result v = hot("dual " + m + " -o " + o + " --only json -v");
  EXPECT_NE(v.err.find(" s\n"), std::string::npos) << v.err;  // "hot: read ...: 0.01 s"
}

}  // namespace

namespace {
// Starts `hot ARGS...` (no shell) with `env` set: standard output to /dev/null, standard error to `stderr_fd`
// (-1: /dev/null); `ignored`: the child starts with that signal ignored (as nohup and trap '' leave it).
pid_t spawn_hot(const std::vector<std::string>& args, const std::vector<std::pair<std::string, std::string>>& env = {},
                int stderr_fd = -1, int ignored = 0) {
  std::vector<std::string> argv = {HOT_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(stderr_fd >= 0 ? stderr_fd : devnull, 2);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    if (ignored != 0) ::signal(ignored, SIG_IGN);
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  return pid;
}

// The exit code of a spawned hot (1000 + the signal when a signal ended it).
int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

// Starts `hot ARGS...`, sends `sig` after `delay_ms`, and returns the exit code; `ignored`: as spawn_hot's;
// seconds_after: the time from the signal to the exit.
int run_and_signal(const std::vector<std::string>& args, int sig, int delay_ms, int ignored = 0,
                   double* seconds_after = nullptr) {
  const pid_t pid = spawn_hot(args, {}, -1, ignored);
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  kill(pid, sig);
  const auto sent = std::chrono::steady_clock::now();
  const int code = wait_for(pid);
  if (seconds_after) *seconds_after = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  return code;
}

// Starts `hot ARGS...`, waits until its standard error has printed `marker`, sends `sig`, and returns the exit
// code (-1 when the child ended without printing it).
int run_and_signal_after(const std::vector<std::string>& args, const std::string& marker, int sig) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return -2;
  const pid_t pid = spawn_hot(args, {}, fds[1]);
  ::close(fds[1]);
  std::string seen;
  char buf[4096];
  bool found = false;
  for (ssize_t got; !found && (got = ::read(fds[0], buf, sizeof buf)) > 0;) {
    seen.append(buf, size_t(got));
    found = seen.find(marker) != std::string::npos;
  }
  if (found) kill(pid, sig);
  // drain, so that the child never blocks on a full pipe
  while (::read(fds[0], buf, sizeof buf) > 0) {
  }
  ::close(fds[0]);
  const int code = wait_for(pid);
  return found ? code : -1;
}
}  // namespace

// SIGTERM (what a batch scheduler sends before it kills) and SIGHUP are handled like Ctrl-C: the run stops
// after its current step, writes the best mesh, its weights and the report (which names the signal), and exits
// with 128 + the signal's number.
TEST(CliSignals, TermAndHupWriteTheBestMeshAndExitWith128PlusTheSignal) {
  for (const auto& [sig, name] :
       {std::pair{SIGTERM, "SIGTERM"}, std::pair{SIGHUP, "SIGHUP"}, std::pair{SIGINT, "SIGINT"}}) {
    const fs::path mesh = scratch() / (std::string("signal_") + name + ".mesh");
    const fs::path report = scratch() / (std::string("signal_") + name + ".json");
    fs::remove(mesh);
    fs::remove(report);
    const int code = run_and_signal(
        {"optimize", "--domain", "ball", "--vertices", "20000", "-q", "-o", mesh.string(), "--report", report.string()},
        sig, 1500);
    EXPECT_EQ(code, 128 + sig) << name;
    ASSERT_TRUE(fs::exists(mesh)) << name;
    EXPECT_TRUE(fs::exists(fs::path(mesh).replace_extension(".sol"))) << name;
    ASSERT_TRUE(fs::exists(report)) << name;
    const auto rep = nlohmann::json::parse(slurp(report));
    EXPECT_EQ(rep["stop"], "interrupted") << name;
    EXPECT_EQ(rep["signal"], name);
  }
}

// A signal the process inherits as ignored (nohup's SIGHUP, trap '' INT) stays ignored: the run completes.
TEST(CliSignals, AnInheritedIgnoredSignalStaysIgnored) {
  for (const int sig : {SIGHUP, SIGINT}) {
    const fs::path mesh = scratch() / ("ignored_" + std::to_string(sig) + ".mesh");
    fs::remove(mesh);
    const int code = run_and_signal({"optimize", "--domain", "disk", "--vertices", "3000", "-q", "-o", mesh.string()},
                                    sig, 300, sig);
    EXPECT_EQ(code, 0) << sig;
    EXPECT_TRUE(fs::exists(mesh)) << sig;
  }
}

// More vertices than the address-space limit allows (ulimit -v) are refused up front, with the estimate and the
// limit, exit 1.
TEST(CliMemory, TheAddressSpaceLimitIsPartOfTheEstimate) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of shadow memory at start-up: under ulimit -v the binary cannot start
  GTEST_SKIP() << "not under AddressSanitizer (make sanitize): its shadow memory exceeds any ulimit -v";
#endif
  const fs::path mesh = scratch() / "too_many.mesh";
  const Result r = hot_with_limit("triangulate --domain ball --vertices 1000000 --seed 1 -o " + mesh.string(), 1500000);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("ulimit -v"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(mesh));
}

// hot weights polls too: a signal stops the L-BFGS / keep-regular solver, the best weights so far are written
// as a complete pair, and the exit code is 128 + the signal. (Sent once the solver has started, -v's evaluation
// lines: before it starts, a signal exits at once with nothing written.)
TEST(CliSignals, WeightsStopsWithTheBestWeightsSoFar) {
  const fs::path in = scratch() / "weights_signal_in.mesh", out = scratch() / "weights_signal_out.mesh";
  ASSERT_EQ(hot("triangulate --domain ball --vertices 30000 --seed 5 -o " + in.string()).exit_code, 0);
  fs::remove(out);
  const int code =
      run_and_signal_after({"weights", in.string(), "-o", out.string(), "--star", "1", "--keep-regular", "-v"},
                           "hot: evaluation 3:", SIGTERM);
  EXPECT_EQ(code, 128 + SIGTERM);
  ASSERT_TRUE(fs::exists(out));
  const Result stats = hot("stats " + out.string() + " --json");
  EXPECT_EQ(stats.exit_code, 0) << stats.err;  // the pair reads back (the .sol's checksum names the mesh)
}

// Issue 28, item 4: hot dual computed its whole dual inside the section that no signal interrupts (a 6 s run
// ignored SIGTERM to its end), and hot weights --method local ran its sweeps to the end: both stop within a
// second now, in every phase (reading, statistics, solver, dual cells).
TEST(CliSignals, DualAndLocalWeightsStopWithinASecond) {
  const fs::path in = scratch() / "signal_big.mesh", out = scratch() / "signal_big_out.mesh";
  ASSERT_EQ(hot("triangulate --domain ball --vertices 60000 --seed 3 -o " + in.string()).exit_code, 0);
  for (const int delay : {300, 1500, 3000}) {
    double after = 0;
    int code =
        run_and_signal({"dual", in.string(), "-o", (scratch() / "signal_dual").string()}, SIGTERM, delay, 0, &after);
    EXPECT_EQ(code, 128 + SIGTERM) << "dual, signal at " << delay << " ms";
    EXPECT_LT(after, 1.0) << "dual, signal at " << delay << " ms";
    code = run_and_signal({"weights", in.string(), "--method", "local", "--iterations", "100000", "-o", out.string()},
                          SIGTERM, delay, 0, &after);
    EXPECT_EQ(code, 128 + SIGTERM) << "weights --method local, signal at " << delay << " ms";
    EXPECT_LT(after, 1.0) << "weights --method local, signal at " << delay << " ms";
  }
}

// hot dual: every part written, bad parts refused as usage errors, and an isolated vertex is no obstacle.
TEST(CliDual, WritesEveryPartAndRefusesUnknownParts) {
  const fs::path mesh = scratch() / "dual_in.mesh";
  ASSERT_EQ(hot("triangulate --domain disk --vertices 80 --seed 2 --weight-noise 0.2 -o " + mesh.string()).exit_code,
            0);
  const fs::path out = scratch() / "dual_out" / "d";
  const Result r = hot("dual " + mesh.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* suffix : {".cells.vtu", ".edges.vtu", ".primal.vtu", ".dual.json", ".star0.mtx", ".star1.mtx",
                             ".star2.mtx", ".d0.mtx", ".d1.mtx", ".v.node", ".v.edge"})
    EXPECT_TRUE(fs::exists(out.string() + suffix)) << suffix;
  const Result bad = hot("dual " + mesh.string() + " -o " + out.string() + " --only vtu,nonsense");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("nonsense"), std::string::npos) << bad.err;
  // a vertex no triangle uses: no power cell, everything else written
  const fs::path lonely = write(
      "dual_isolated.mesh",
      "MeshVersionFormatted 2\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n0 1 0\n5 5 0\nTriangles\n1\n1 2 3 0\nEnd\n");
  const Result iso =
      hot("dual " + lonely.string() + " -o " + (scratch() / "dual_isolated").string() + " --only json,vtu");
  EXPECT_EQ(iso.exit_code, 0) << iso.err;
  const auto js = nlohmann::json::parse(slurp(scratch() / "dual_isolated.dual.json"));
  EXPECT_EQ(js["simplices"][0]["count"], 4);
}

namespace {
bool has_temporary(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}
}  // namespace

// Issue 14: a mesh and its weights are one unit. SIGTERM, SIGHUP and SIGINT at start-up, mid-iteration and
// mid-write (once, and twice: a second signal while writing waits for the write) each leave the old pair or a
// complete new pair that reads back (the .sol names its mesh by checksum), never a mix and no temporary, and
// exit with 128 + the signal (at start-up the process may also die of the signal before main() runs).
TEST(CliSignals, EveryMomentLeavesTheOldPairOrACompleteNewPair) {
  enum Moment { startup, mid_iteration, mid_write, mid_write_twice };
  const char* names[] = {"start-up", "mid-iteration", "mid-write", "mid-write, twice"};
  int new_pairs = 0, old_pairs = 0;
  for (int sig : {SIGTERM, SIGHUP, SIGINT})
    for (Moment moment : {startup, mid_iteration, mid_write, mid_write_twice}) {
      SCOPED_TRACE(std::string(strsignal(sig)) + ", " + names[moment]);
      const fs::path dir = scratch() / ("pair_" + std::to_string(sig) + "_" + std::to_string(int(moment)));
      fs::remove_all(dir);
      fs::create_directories(dir);
      const fs::path mesh = dir / "pair.mesh", sol = dir / "pair.sol";
      ASSERT_EQ(hot("optimize --domain disk --vertices 300 --seed 1 -q -o " + mesh.string()).exit_code, 0);
      const std::string old_mesh = slurp(mesh), old_sol = slurp(sol);
      int code = 0;
      if (moment == startup || moment == mid_iteration) {
        const pid_t pid = spawn_hot({"optimize", "--domain", "ball", "--vertices", "20000", "-q", "-o", mesh.string()});
        std::this_thread::sleep_for(std::chrono::milliseconds(moment == startup ? 0 : 1500));
        kill(pid, sig);
        code = wait_for(pid);
      } else {
        const pid_t pid =
            spawn_hot({"optimize", "--domain", "disk", "--vertices", "300", "--seed", "2", "-q", "-o", mesh.string()},
                      {{"HOT_TEST_COMMIT_PAUSE_MS", "300"}});
        const auto t0 = std::chrono::steady_clock::now();
        while (!has_temporary(dir) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        ASSERT_TRUE(has_temporary(dir));
        kill(pid, sig);
        if (moment == mid_write_twice) {
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
          kill(pid, sig);
        }
        code = wait_for(pid);
      }
      if (moment == startup)
        EXPECT_TRUE(code == 128 + sig || code == 1000 + sig) << code;
      else
        EXPECT_EQ(code, 128 + sig);
      const std::string new_mesh = slurp(mesh), new_sol = slurp(sol);
      EXPECT_FALSE(has_temporary(dir));
      if (new_mesh == old_mesh) {
        EXPECT_EQ(new_sol, old_sol) << "the old mesh with new weights";
        ++old_pairs;
      } else {
        EXPECT_NE(new_sol, old_sol) << "a new mesh with the old weights";
        EXPECT_EQ(hot("stats " + mesh.string() + " --json").exit_code, 0) << "the new pair does not read back";
        ++new_pairs;
      }
      if (moment == mid_iteration || moment == mid_write || moment == mid_write_twice) {
        EXPECT_NE(new_mesh, old_mesh) << "the run was past its start: the best mesh so far is written";
      }
    }
  std::printf("signals: %d old pairs kept, %d complete new pairs\n", old_pairs, new_pairs);
}

// kill -9 between the two renames (nothing can be handled) leaves the new .sol beside the old mesh: reading
// the pair is refused with a message naming the complete temporary of the mesh; the next write of the same
// target removes the dead process's temporaries.
TEST(CliSignals, KillNineBetweenTheRenamesIsDetectedAndCleanedUp) {
  const fs::path dir = scratch() / "kill9";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path mesh = dir / "pair.mesh";
  ASSERT_EQ(hot("optimize --domain disk --vertices 300 --seed 1 -q -o " + mesh.string()).exit_code, 0);
  const std::string old_mesh = slurp(mesh);
  const pid_t pid =
      spawn_hot({"optimize", "--domain", "disk", "--vertices", "300", "--seed", "2", "-q", "-o", mesh.string()},
                {{"HOT_TEST_COMMIT_PAUSE_MS", "400"}});
  // the .sol is renamed first, after one pause; the mesh after a second one: kill between them
  const auto t0 = std::chrono::steady_clock::now();
  while (!has_temporary(dir) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), 1000 + SIGKILL);
  ASSERT_EQ(slurp(mesh), old_mesh) << "the kill came too late to test the mix";
  ASSERT_TRUE(has_temporary(dir));
  const Result r = hot("stats " + mesh.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("pair.sol"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("checksum mismatch"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(".tmp-"), std::string::npos) << "names the complete temporary: " << r.err;
  ASSERT_EQ(hot("optimize --domain disk --vertices 300 --seed 3 -q -o " + mesh.string()).exit_code, 0);
  EXPECT_FALSE(has_temporary(dir)) << "the dead writer's temporaries are removed by the next write";
  EXPECT_EQ(hot("stats " + mesh.string()).exit_code, 0);
}

// Issue 14: a mesh that is no embedding (inverted, duplicated, folded, overlapping simplices) is flagged by
// `stats` (a warning and the counts in the JSON), `convert` (a warning, written unchanged) and refused by
// `weights` (exit 1, the defect named).
TEST(CliInvalidMeshes, InvertedDuplicatedAndFoldedSimplicesAreFlaggedOrRefused) {
  const std::string head = "MeshVersionFormatted 2\nDimension 2\nVertices\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  struct Case {
    const char* name;
    std::string triangles;
    const char* field;
    const char* words;
  };
  const std::vector<Case> cases = {
      {"inverted", "Triangles\n2\n1 2 3 0\n1 4 3 0\nEnd\n", "inverted", "inverted triangles"},
      {"duplicated", "Triangles\n3\n1 2 3 0\n1 3 4 0\n3 1 2 0\nEnd\n", "duplicated", "duplicated triangles"},
      {"folded", "Triangles\n2\n1 2 3 0\n1 2 4 0\nEnd\n", "folded_facets", "folded interior edges"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path in = write(std::string("bad_") + c.name + ".mesh", head + c.triangles);
    const Result st = hot("stats " + in.string() + " --json");
    EXPECT_EQ(st.exit_code, 0);
    EXPECT_NE(st.err.find("not an embedding"), std::string::npos) << st.err;
    EXPECT_GE(nlohmann::json::parse(st.out)[c.field].get<int>(), 1);
    const fs::path out = scratch() / (std::string("bad_") + c.name + "_out.mesh");
    const Result cv = hot("convert " + in.string() + " " + out.string());
    EXPECT_EQ(cv.exit_code, 0);
    EXPECT_NE(cv.err.find(c.words), std::string::npos) << cv.err;
    const fs::path wout = scratch() / (std::string("bad_") + c.name + "_w.mesh");
    const Result w = hot("weights " + in.string() + " -o " + wout.string());
    EXPECT_EQ(w.exit_code, 1);
    EXPECT_NE(w.err.find(in.string()), std::string::npos) << w.err;
    EXPECT_NE(w.err.find(c.words), std::string::npos) << w.err;
    EXPECT_FALSE(fs::exists(wout));
  }
}

// Issue 14: a vertex count that cannot fit in memory is refused at once with the estimate, not run until the
// kernel kills it.
TEST(CliHostileSizes, VertexCountsBeyondTheMachinesMemoryAreRefusedWithTheEstimate) {
  for (const char* cmd :
       {"optimize --domain ball --vertices 100000000 -q -o ", "triangulate --domain ball --vertices 2000000000 -o "}) {
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = hot(std::string(cmd) + (scratch() / "huge.mesh").string());
    EXPECT_EQ(r.exit_code, 1) << cmd;
    EXPECT_NE(r.err.find("would need about"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("GB of memory"), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << "hang guard";
    EXPECT_FALSE(fs::exists(scratch() / "huge.mesh"));
  }
}

namespace {

// The closed surface of the cube [-1,1]^3: 8 vertices, 12 outward triangles.
const char* kCubeOff =
    "OFF\n8 12 0\n-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 2 3 7\n3 2 7 6\n3 1 2 6\n3 1 6 5\n3 0 4 7\n3 0 7 3\n";

nlohmann::json optimize_report(const std::string& args, const std::string& name) {
  const fs::path mesh = scratch() / (name + ".mesh"), rep = scratch() / (name + ".json");
  const Result r = hot("optimize -q " + args + " -o " + mesh.string() + " --report " + rep.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(slurp(rep)) : nlohmann::json::object();
}

}  // namespace

TEST(CliTriangulate, NonConvexDomainIsMeshedInsideOnly) {
  // the annulus [-2,2]^2 minus [-1,1]^2: area 12 (the hull's triangulation covered the hole: 16)
  const fs::path mesh = scratch() / "annulus_tri.mesh", rep = scratch() / "annulus_tri.json";
  const std::string domain = std::string(HOT_SOURCE_DIR) + "/tests/data/domains/annulus.poly";
  ASSERT_EQ(
      hot("triangulate -q --domain " + domain + " --vertices 300 -o " + mesh.string() + " --report " + rep.string())
          .exit_code,
      0);
  const nlohmann::json j = nlohmann::json::parse(slurp(rep));
  EXPECT_NEAR(j["volume"].get<double>(), 12.0, 1e-9);
  EXPECT_EQ(j["inverted"], 0);
}

TEST(CliFeatures, BoxKeepsEveryEdgeAsAChainAndHidesNoVertex) {
  const nlohmann::json j = optimize_report("--domain box --vertices 600", "box_features");
  ASSERT_TRUE(j.contains("features"));
  const auto& f = j["features"];
  EXPECT_EQ(f["curves"], 12);
  EXPECT_EQ(f["corners_kept"], 8);
  EXPECT_GT(f["chain_edges"].get<int>(), 12);
  EXPECT_EQ(f["missing_chain_edges"], 0);
  EXPECT_TRUE(f["missing"].is_array());
  EXPECT_EQ(f["missing"].size(), f["missing_chain_edges"].get<size_t>());
  EXPECT_TRUE(j.contains("refine_rejected"));
  EXPECT_LE(f["hausdorff_relative"].get<double>(), 1e-6);
  EXPECT_LE(f["longest_edge_over_target"].get<double>(), 2.0);
  EXPECT_EQ(j["final"]["hidden_vertices"], 0);
  EXPECT_EQ(j["stop"], "converged");
}

TEST(CliFeatures, PolyConstraintsInsideAreChainsOfMeshEdges) {
  // a material interface across the square, a crack, an inclusion with a segment inside, a fixed point
  const std::string domain = std::string(HOT_SOURCE_DIR) + "/tests/data/domains/interface.poly";
  const nlohmann::json j = optimize_report("--domain " + domain + " --vertices 800", "interface");
  ASSERT_TRUE(j.contains("features"));
  const auto& f = j["features"];
  EXPECT_EQ(f["curves"], 8);
  EXPECT_EQ(f["corners"], 16);
  EXPECT_EQ(f["corners_kept"], 16);
  EXPECT_GT(f["curve_vertices"].get<int>(), 20);
  EXPECT_EQ(f["missing_chain_edges"], 0);
  EXPECT_LE(f["hausdorff_relative"].get<double>(), 1e-6);
  EXPECT_LE(f["longest_edge_over_target"].get<double>(), 2.0);
  EXPECT_EQ(j["final"]["hidden_vertices"], 0);
  EXPECT_EQ(j["stop"], "converged");
  // the triangles carry their region as ref (Medit: the 4th number of a Triangles line): 3 regions
  std::istringstream mesh(slurp(scratch() / "interface.mesh"));
  std::string word;
  while (mesh >> word && word != "Triangles") {
  }
  long count = 0;
  mesh >> count;
  std::set<int> refs;
  for (long t = 0; t < count; ++t) {
    long a, b, c;
    int ref;
    mesh >> a >> b >> c >> ref;
    refs.insert(ref);
  }
  EXPECT_GT(count, 0);
  EXPECT_EQ(refs, (std::set<int>{1, 2, 3}));
}

TEST(CliFeatures, SurfaceFeaturesByAngleOrByPolylineFile) {
  const fs::path cube = write("cube.off", kCubeOff);
  // detected at the default 60 degrees: the 12 edges
  nlohmann::json j = optimize_report("--domain " + cube.string() + " --vertices 500", "cube_default");
  EXPECT_EQ(j["features"]["curves"], 12);
  EXPECT_EQ(j["features"]["missing_chain_edges"], 0);
  EXPECT_EQ(j["final"]["hidden_vertices"], 0);
  // a threshold above the cube's 90 degrees: no features at all
  j = optimize_report("--domain " + cube.string() + " --vertices 500 --feature-angle 100", "cube_none");
  EXPECT_EQ(j["features"]["curves"], 0);
  EXPECT_EQ(j["features"]["corners"], 0);
  // one polyline given: one curve, its two end points corners
  const fs::path lines = write("edge.polylines.txt", "# one edge of the cube\n2 -1 -1 -1 1 -1 -1\n");
  j = optimize_report("--domain " + cube.string() + " --vertices 500 --features " + lines.string(), "cube_file");
  EXPECT_EQ(j["features"]["curves"], 1);
  EXPECT_EQ(j["features"]["corners"], 2);
  EXPECT_EQ(j["features"]["missing_chain_edges"], 0);
  // a point off the surface, a bad count: the file and line named
  const fs::path off = write("off.polylines.txt", "2 -1 -1 -1 1 -1 -1\n2 0 0 0 1 -1 -1\n");
  expect_clean_failure(hot("optimize --domain " + cube.string() + " --features " + off.string() + " -o " +
                           (scratch() / "x.mesh").string()),
                       {"off.polylines.txt", "2", "away from the surface"});
  expect_clean_failure(
      hot("optimize --domain box --features " + lines.string() + " -o " + (scratch() / "x.mesh").string()),
      {"features", "surface domains"});
  const fs::path bad = write("bad.polylines.txt", "3 -1 -1 -1 1 -1 -1\n");
  expect_clean_failure(hot("optimize --domain " + cube.string() + " --features " + bad.string() + " -o " +
                           (scratch() / "x.mesh").string()),
                       {"bad.polylines.txt", "1", "coordinates"});
}

TEST(CliSizing, GradedDiskFollowsTheFieldAndTheFieldSetsTheCount) {
  const std::string field = "'0.04 + 0.08*min(1, sqrt((x-0.5)^2+y^2))'";
  const nlohmann::json j = optimize_report("--domain disk --size " + field, "graded_disk");
  ASSERT_TRUE(j.contains("sizing"));
  EXPECT_GT(j["vertices"].get<int>(), 300);  // from the field's own scale
  EXPECT_LT(j["vertices"].get<int>(), 1500);
  EXPECT_LT(j["sizing"]["worst_band_deviation"].get<double>(), 0.15);
  EXPECT_NEAR(j["sizing"]["median_length_over_size"].get<double>(), 1.0, 0.2);
  // --vertices overrides the count, keeps the shape
  const nlohmann::json k = optimize_report("--domain disk --vertices 400 --size " + field, "graded_disk_400");
  EXPECT_EQ(k["vertices"], 400);
  EXPECT_LT(k["sizing"]["worst_band_deviation"].get<double>(), 0.15);
  // a uniform field: the count from the size
  const nlohmann::json u = optimize_report("--domain square --size 0.1", "uniform_square");
  EXPECT_NEAR(u["vertices"].get<double>(), 4 / (std::sqrt(3.0) / 2 * 0.01) + 8 / 0.1, 60.0);
  // triangulate samples at the density too
  EXPECT_EQ(
      hot("triangulate -q --domain disk --size " + field + " -o " + (scratch() / "graded_tri.mesh").string()).exit_code,
      0);
  // errors: a syntax error with its column, a non-positive size
  expect_clean_failure(hot("optimize --domain disk --size '0.1 +* x' -o " + (scratch() / "x.mesh").string()),
                       {"column"});
  expect_clean_failure(hot("optimize --domain disk --size -1 -o " + (scratch() / "x.mesh").string()), {"size"});
}

// The hinge bracket (bench/cad/hinge.geo, its surface made as bench/cad/make-parts.sh makes it) at 300 requested
// vertices (735 with the thin-feature sizing): the ODT kept a locally regular restriction at iteration 35 that
// was not the regular one, the rebuild after it left a vertex in no simplex that no undo of a later move could
// bring back, and the output check refused the mesh ("vertex 511 is in no simplex (hidden)", exit 1). The phase
// now goes back to its last exact state.
TEST(CliFeatures, ABladeThinnerThanTheSamplingKeepsEveryVertexInASimplex) {
  if (std::system("command -v gmsh > /dev/null 2>&1") != 0) GTEST_SKIP() << "gmsh is not installed";
  const fs::path stl = scratch() / "hinge.stl", mesh = scratch() / "hinge.mesh", report = scratch() / "hinge.json";
  const std::string gmsh = "gmsh " + std::string(HOT_SOURCE_DIR) +
                           "/bench/cad/hinge.geo -2 -clcurv 24 -clmax 2.86 -v 0 -format stl "
                           "-string 'Mesh.StlOneSolidPerSurface=1;' -o " +
                           stl.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(gmsh.c_str()), 0);
  const Result r =
      hot("optimize --domain " + stl.string() + " --vertices 300 --iterations 0 --no-refine --exude 0 -o " +
          mesh.string() + " --report " + report.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(report));
  EXPECT_GE(j["exact_fallbacks"].get<int>(), 1) << "the run no longer needs the fallback: the test tests nothing";
  EXPECT_EQ(j["final"]["hidden_vertices"].get<int>(), 0);
}
