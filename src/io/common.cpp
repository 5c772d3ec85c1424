// Shared helpers of the mesh readers and writers: file access, tokenizing, number parsing and
// formatting, index checks, mesh assembly, atomic writes.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "io_internal.hpp"

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>
#define HOT_IO_HAVE_FSYNC 1
#endif

namespace hot {
namespace io_detail {

namespace fs = std::filesystem;

// ---- files ------------------------------------------------------------------------------------------

std::string read_file_contents(const std::string& path) {
  {
    std::error_code ec;
    const fs::file_status st = fs::status(fs::path(path), ec);
    if (!ec && fs::exists(st) && !fs::is_regular_file(st))
      throw InputError(path, 0,
                       fs::is_directory(st) ? "cannot read file: it is a directory"
                                            : "cannot read file: not a regular file (a device, pipe or socket)");
  }
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno ? errno : ENOENT));
  std::string data;
  char buffer[1 << 16];
  for (;;) {
    const size_t got = std::fread(buffer, 1, sizeof buffer, f);
    data.append(buffer, got);
    if (got < sizeof buffer) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path, 0, std::string("cannot read file: ") + std::strerror(err ? err : EIO));
  return data;
}

void check_declared_count(const std::string& path, long line, long long count, const char* what, size_t min_bytes,
                          size_t bytes_left) {
  if (count <= 0 || min_bytes == 0) return;
  // + a slack of 4096 records: small files (and records on the current line, which bytes_left does not count)
  // go on to the reader's own, more precise message ("file ends before the N vertices announced (K found)").
  constexpr unsigned long long kSlack = 4096;
  const unsigned long long at_most = bytes_left / min_bytes + kSlack;
  if (static_cast<unsigned long long>(count) > at_most)
    throw InputError(path, line,
                     "declares " + std::to_string(count) + " " + what + " but the rest of the file (" +
                         std::to_string(bytes_left) + " bytes) holds at most " + std::to_string(at_most));
}

bool is_regular_file(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(path), ec);
}

bool path_exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(fs::path(path), ec));
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::string with_extension(const std::string& path, const std::string& ext) {
  return fs::path(path).replace_extension(ext).string();
}

std::string sibling_path(const std::string& path, const std::string& ext) {
  const std::string lower = with_extension(path, ext);
  if (path_exists(lower)) return lower;
  std::string up = ext;
  std::transform(up.begin(), up.end(), up.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  const std::string upper = with_extension(path, up);
  if (path_exists(upper)) return upper;
  return lower;
}

bool is_blank(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

// ---- text scanning ----------------------------------------------------------------------------------

TextCursor::TextCursor(std::string_view text, char comment, long first_line, std::string_view separators)
    : text_(text), comment_(comment), separators_(separators), next_number_(first_line) {}

bool TextCursor::read_line() {
  if (pos_ >= text_.size()) return false;
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  std::string_view line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  line_ = next_number_++;
  if (comment_) {
    const size_t c = line.find(comment_);
    if (c != std::string_view::npos) line = line.substr(0, c);
  }
  tokens_.clear();
  index_ = 0;
  size_t i = 0;
  auto space = [this](char ch) {
    return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f' || ch == '\0' ||
           (!separators_.empty() && separators_.find(ch) != std::string_view::npos);
  };
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !space(line[i])) ++i;
    if (i > start) tokens_.push_back(line.substr(start, i - start));
  }
  return true;
}

bool TextCursor::next_line() {
  while (read_line())
    if (!tokens_.empty()) return true;
  tokens_.clear();
  index_ = 0;
  return false;
}

bool TextCursor::next_token(std::string_view& token) {
  while (index_ >= tokens_.size())
    if (!next_line()) return false;
  token = tokens_[index_++];
  return true;
}

bool TextCursor::peek_token(std::string_view& token) {
  while (index_ >= tokens_.size())
    if (!next_line()) return false;
  token = tokens_[index_];
  return true;
}

// ---- numbers ----------------------------------------------------------------------------------------

namespace {

std::string quoted(std::string_view token) {
  std::string t(token.substr(0, 60));
  if (token.size() > 60) t += "...";
  return "'" + t + "'";
}

// from_chars for a whole token; accepts a leading '+'. Returns false when it is not a number.
bool to_double(std::string_view token, double& value, bool& out_of_range) {
  out_of_range = false;
  if (!token.empty() && token[0] == '+') {
    token.remove_prefix(1);
    if (token.empty() || token[0] == '+' || token[0] == '-') return false;
  }
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    out_of_range = true;
    return true;
  }
  return ec == std::errc();
}

}  // namespace

bool is_number(std::string_view token) {
  double v;
  bool oor;
  return to_double(token, v, oor);
}

double parse_number(std::string_view token, const std::string& file, long line) {
  double value = 0;
  bool out_of_range = false;
  if (!to_double(token, value, out_of_range)) throw InputError(file, line, "non-numeric value " + quoted(token));
  if (out_of_range) {
    // Underflow to a denormal or zero is harmless; overflow is not.
    const double approx = std::strtod(std::string(token).c_str(), nullptr);
    if (std::isinf(approx)) throw InputError(file, line, "value " + quoted(token) + " out of range");
    value = approx;
  }
  return value;
}

double parse_finite(std::string_view token, const std::string& file, long line, const char* what) {
  const double value = parse_number(token, file, line);
  if (std::isnan(value)) throw InputError(file, line, std::string("NaN ") + what);
  if (std::isinf(value)) throw InputError(file, line, std::string("infinite ") + what);
  return value;
}

long long parse_integer(std::string_view token, const std::string& file, long line) {
  std::string_view t = token;
  if (!t.empty() && t[0] == '+') {
    t.remove_prefix(1);
    if (!t.empty() && t[0] == '-') throw InputError(file, line, "non-numeric value " + quoted(token));
  }
  long long value = 0;
  const char* last = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), last, value);
  if (!t.empty() && ptr == last && ec == std::errc()) return value;
  if (!t.empty() && ptr == last && ec == std::errc::result_out_of_range)
    throw InputError(file, line, "integer " + quoted(token) + " out of range");
  if (is_number(token)) throw InputError(file, line, "expected an integer, got " + quoted(token));
  throw InputError(file, line, "non-numeric value " + quoted(token));
}

int parse_count(std::string_view token, const std::string& file, long line, const char* what) {
  const long long value = parse_integer(token, file, line);
  if (value < 0) throw InputError(file, line, "negative " + std::string(what) + " count " + std::to_string(value));
  if (value > INT_MAX) {
    const std::string w(what);
    const std::string plural = w == "vertex" ? "vertices" : w == "tetrahedron" ? "tetrahedra" : w + "s";
    throw InputError(file, line, "too many " + plural + " (" + std::to_string(value) + ")");
  }
  return int(value);
}

void append_double(std::string& out, double value) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void append_int(std::string& out, long long value) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, ec == std::errc() ? ptr : buffer);
}

void append_point3(std::string& out, const double* p, int dim) {
  for (int c = 0; c < 3; ++c) {
    if (c) out += ' ';
    if (c < dim)
      append_double(out, p[c]);
    else
      out += '0';
  }
}

int parse_ref(std::string_view token, const std::string& file, long line) {
  const long long value = parse_integer(token, file, line);
  if (value < INT_MIN || value > INT_MAX)
    throw InputError(file, line, "reference " + std::to_string(value) + " out of range (references are ints)");
  return int(value);
}

// ---- index checks -----------------------------------------------------------------------------------

std::string index_range_message(long long index_in_file, int num_vertices, int base) {
  std::string msg = "vertex index " + std::to_string(index_in_file) + " out of range ";
  if (num_vertices <= 0) return msg + "(the file has no vertices)";
  return msg + std::to_string(base) + ".." + std::to_string(static_cast<long long>(num_vertices) - 1 + base);
}

void PendingSimplices::add(long long index_0based, long long index_in_file, const std::string& file, long line,
                           int base) {
  if (index_0based < 0 || index_0based > INT_MAX - 1) {
    // Cannot be valid whatever the vertex count; report with the vertex count unknown yet.
    throw InputError(file, line,
                     "vertex index " + std::to_string(index_in_file) + " out of range (indices start at " +
                         std::to_string(base) + ")");
  }
  indices.push_back(int(index_0based));
}

void PendingSimplices::check(int num_vertices, const std::string& file, int base) const {
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= num_vertices)
      throw InputError(file, lines[i / size_t(per)],
                       index_range_message(static_cast<long long>(indices[i]) + base, num_vertices, base));
}

// ---- assembly ---------------------------------------------------------------------------------------

Mesh assemble(std::vector<double> coords, int coord_dim, std::vector<int> simplices, int simplex_dim) {
  Mesh mesh;
  if (coord_dim == 3 && simplex_dim != 3) {
    bool planar = true;
    for (size_t i = 2; i < coords.size(); i += 3)
      if (coords[i] != 0.0) {
        planar = false;
        break;
      }
    if (planar) {
      const size_t n = coords.size() / 3;
      for (size_t i = 0; i < n; ++i) {
        coords[2 * i] = coords[3 * i];
        coords[2 * i + 1] = coords[3 * i + 1];
      }
      coords.resize(2 * n);
      coord_dim = 2;
    }
  }
  mesh.ambient_dim = coord_dim;
  mesh.dim = simplex_dim == 0 ? coord_dim : simplex_dim;
  mesh.positions = std::move(coords);
  mesh.simplices = std::move(simplices);
  return mesh;
}

// ---- writers ----------------------------------------------------------------------------------------

void check_writable(const std::string& path, const Mesh& mesh) {
  auto fail = [&](const std::string& why) { throw Error("cannot write " + path + ": " + why); };
  if (mesh.dim < 2 || mesh.dim > 3 || mesh.ambient_dim < 2 || mesh.ambient_dim > 3 || mesh.dim > mesh.ambient_dim)
    fail("unsupported dimensions: simplices of dimension " + std::to_string(mesh.dim) + " in R^" +
         std::to_string(mesh.ambient_dim));
  if (mesh.positions.size() % size_t(mesh.ambient_dim) != 0)
    fail("position array size is not a multiple of the dimension");
  const int n = mesh.num_vertices();
  if (!mesh.weights.empty() && mesh.weights.size() != size_t(n))
    fail("mesh has " + std::to_string(n) + " vertices but " + std::to_string(mesh.weights.size()) + " weights");
  if (mesh.simplices.size() % size_t(mesh.dim + 1) != 0)
    fail("simplex array size is not a multiple of the simplex size");
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    if (!std::isfinite(mesh.positions[i]))
      fail("vertex " + std::to_string(i / size_t(mesh.ambient_dim)) + " has a non-finite coordinate");
  for (size_t i = 0; i < mesh.weights.size(); ++i)
    if (!std::isfinite(mesh.weights[i])) fail("vertex " + std::to_string(i) + " has a non-finite weight");
  for (size_t i = 0; i < mesh.simplices.size(); ++i)
    if (mesh.simplices[i] < 0 || mesh.simplices[i] >= n)
      fail("simplex " + std::to_string(i / size_t(mesh.dim + 1)) + " refers to vertex " +
           std::to_string(mesh.simplices[i]) + ", outside 0.." + std::to_string(n - 1));
  if (const std::string problem = optional_fields_problem(mesh); !problem.empty()) fail(problem);
}

std::vector<double> weights_or_zeros(const Mesh& mesh) {
  if (!mesh.weights.empty()) return mesh.weights;
  return std::vector<double>(size_t(mesh.num_vertices()), 0.0);
}

// ---- pair checksums -----------------------------------------------------------------------------------

std::uint64_t content_checksum(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string checksum_comment(const std::string& partner_name, std::uint64_t checksum) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(checksum));
  return "# hot: written with " + partner_name + " fnv1a64=" + hex + "\n";
}

bool find_checksum_comment(std::string_view text, std::uint64_t& checksum, std::string* partner) {
  // only the file's leading comment lines are searched (where checksum_comment puts it)
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t eol = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) continue;
    if (line[first] != '#') return false;
    if (line.find("# hot: written with ", first) != first) continue;
    const size_t at = line.find(" fnv1a64=", first);
    if (at == std::string_view::npos || at + 9 + 16 > line.size()) continue;
    unsigned long long v = 0;
    const auto r = std::from_chars(line.data() + at + 9, line.data() + at + 9 + 16, v, 16);
    if (r.ec != std::errc()) continue;
    checksum = v;
    const size_t name = first + 20;  // after "# hot: written with "
    if (partner) *partner = std::string(line.substr(name, at > name ? at - name : 0));
    return true;
  }
  return false;
}

}  // namespace io_detail

// ---- atomic writes ----------------------------------------------------------------------------------
//
// A file is written to a temporary NAME.tmp-HOST-PID-N in the target's directory (created exclusively,
// fsync'd), then renamed over the target. A group of files (a mesh and its weights) is one unit: every
// temporary is complete before the first rename, and the renames go in the order given, so that a process
// killed between two renames leaves a pair whose first file names the second by checksum (io.hpp: the
// .sol names its mesh) and the mismatch is detected when the pair is read. Temporaries of dead writers on
// this host (kill -9, power loss) are removed by the next write of the same target.

namespace {

std::string host_name() {
#if defined(HOT_IO_HAVE_FSYNC)
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) == 0 && buf[0]) {
    std::string h(buf);
    for (char& c : h)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return h;
  }
#endif
  return "host";
}

long process_id() {
#if defined(HOT_IO_HAVE_FSYNC)
  return long(::getpid());
#else
  return 0;
#endif
}

// Removes TARGET.tmp-HOST-PID-N files of this host whose process is gone.
void remove_stale_temporaries(const std::filesystem::path& target, const std::string& host) {
#if defined(HOT_IO_HAVE_FSYNC)
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".tmp-" + host + "-";
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // PID-N
    const size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 >= rest.size()) continue;
    if (!std::all_of(rest.begin(), rest.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '-'; }))
      continue;
    long pid = 0;
    const auto r = std::from_chars(rest.data(), rest.data() + dash, pid);
    if (r.ec != std::errc() || pid <= 0 || pid == process_id()) continue;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
#else
  (void)target, (void)host;
#endif
}

// Test hook (tests/apps: signals during a write): HOT_TEST_COMMIT_PAUSE_MS=N sleeps N ms after the
// temporaries are written and between renames, so that a test can deliver a signal mid-write.
void commit_pause() {
  static const long ms = [] {
    const char* v = std::getenv("HOT_TEST_COMMIT_PAUSE_MS");
    return v ? std::strtol(v, nullptr, 10) : 0L;
  }();
  if (ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

void sync_directory(const std::filesystem::path& target) {
#if defined(HOT_IO_HAVE_FSYNC)
  const std::filesystem::path dir = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);  // best effort: the renames survive a power loss once the directory is on disk
    ::close(fd);
  }
#else
  (void)target;
#endif
}

}  // namespace

void write_files_atomically(std::span<const OutputFile> files) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned long> counter{0};
  static const std::string host = host_name();
  const long pid = process_id();
  std::vector<fs::path> temps;
  temps.reserve(files.size());
  auto remove_temps = [&] {
    for (const fs::path& t : temps) {
      std::error_code ec;
      fs::remove(t, ec);
    }
  };

  // Every target checked before anything is written: a directory in the way of one file (-o dir.mesh onto an
  // existing directory) must not leave the others of the unit written.
  for (const OutputFile& file : files) {
    std::error_code ec;
    if (fs::is_directory(fs::path(file.path), ec)) throw Error("cannot write " + file.path + ": it is a directory");
  }
  for (const OutputFile& file : files) {
    const fs::path target(file.path);
    if (target.filename().empty()) {
      remove_temps();
      throw Error("cannot write " + file.path + ": not a file name");
    }
    remove_stale_temporaries(target, host);
    // Exclusive creation: a name left over by a crashed writer is skipped, never reused.
    std::FILE* f = nullptr;
    fs::path temp;
    for (int attempt = 0; attempt < 100 && !f; ++attempt) {
      temp = target;
      temp += ".tmp-" + host + "-" + std::to_string(pid) + "-" + std::to_string(counter.fetch_add(1));
      errno = 0;
      f = std::fopen(temp.string().c_str(), "wbx");
      if (!f && errno != EEXIST) break;
    }
    if (!f) {
      const int err = errno ? errno : EIO;
      remove_temps();  // nothing of this file was created; earlier temporaries go
      throw Error("cannot write " + file.path + ": " + std::strerror(err));
    }
    temps.push_back(temp);
    bool ok = std::fwrite(file.content.data(), 1, file.content.size(), f) == file.content.size();
    int err = ok ? 0 : errno;
    if (ok && std::fflush(f) != 0) ok = false, err = errno;
#if defined(HOT_IO_HAVE_FSYNC)
    if (ok && ::fsync(::fileno(f)) != 0) ok = false, err = errno;
#endif
    if (std::fclose(f) != 0 && ok) ok = false, err = errno;
    if (!ok) {
      remove_temps();
      throw Error("cannot write " + file.path + ": " + std::strerror(err ? err : EIO));
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    commit_pause();
    std::error_code ec;
    fs::rename(temps[i], fs::path(files[i].path), ec);
    if (ec) {
      // files[0..i) are in place: a later file's rename failed (its directory vanished, ...). The checksum
      // the earlier files carry makes the half-written unit detectable; say which files did land.
      std::string landed;
      for (size_t j = 0; j < i; ++j) landed += (j ? ", " : "") + files[j].path;
      temps.erase(temps.begin(), temps.begin() + long(i));
      remove_temps();
      throw Error("cannot write " + files[i].path + ": " + ec.message() +
                  (landed.empty() ? std::string() : " (already written: " + landed + ")"));
    }
  }
  if (!files.empty()) sync_directory(fs::path(files.front().path));
}

void write_file_atomically(const std::string& path, const std::string& content) {
  const OutputFile file{path, content};
  write_files_atomically(std::span<const OutputFile>(&file, 1));
}

}  // namespace hot
