#pragma once
// Shared helpers of the mesh readers and writers (not part of the public API).
#include <cstddef>
#include <span>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/core/mesh.hpp"
#include "vtu_writer.hpp"

namespace hot::io_detail {

// ---- files ------------------------------------------------------------------------------------------

// Whole file as bytes. Throws InputError(path, 0, "cannot open file: <strerror>") when it cannot be read.
std::string read_file_contents(const std::string& path);
bool is_regular_file(const std::string& path);
// True when anything is at `path` (a file, a directory, a device, a dangling symbolic link): a sibling file
// that exists is read, and reported when it cannot be, never silently skipped.
bool path_exists(const std::string& path);
// Lower-case extension including the dot (".mesh"), or "" when there is none.
std::string lower_extension(const std::string& path);
// `path` with its extension replaced by `ext` (which includes the dot).
std::string with_extension(const std::string& path, const std::string& ext);
// The sibling file `path` with extension `ext` (lower case, with the dot); when only the upper-case
// spelling exists (path_exists), that one.
std::string sibling_path(const std::string& path, const std::string& ext);
// True when the text holds nothing but whitespace.
bool is_blank(std::string_view text);
// Refuses, before anything is allocated for them, `count` records (`what`, plural) that the rest of the file
// cannot hold: each needs at least `min_bytes`, beyond a slack of 4096 records. The readers ask one byte per
// record: what they allocate stays proportional to the file's size, and a merely truncated small file still
// gets the precise "file ends before the N vertices announced (K found)". InputError(path, line, "declares N
// vertices but the rest of the file (B bytes) holds at most M").
void check_declared_count(const std::string& path, long line, long long count, const char* what, size_t min_bytes,
                          size_t bytes_left);

// ---- text scanning ----------------------------------------------------------------------------------

// Walks a text line by line, splitting each line into whitespace-separated tokens (and at the characters of
// `separators` too: ",;" for the .xy / .csv vertex files); everything from the comment character (when
// non-zero) to the end of the line is ignored, lines without tokens are skipped. The one tokenizer of every
// text reader of hot::io.
class TextCursor {
 public:
  explicit TextCursor(std::string_view text, char comment = '#', long first_line = 1, std::string_view separators = {});

  // Moves to the next line holding tokens (dropping what is left of the current one). False at the end.
  bool next_line();
  // Tokens of the current line and how many of them have been consumed.
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  size_t consumed() const { return index_; }
  bool has_rest() const { return index_ < tokens_.size(); }
  void consume_line() { index_ = tokens_.size(); }
  // Next token, moving over line ends. False at the end of the text.
  bool next_token(std::string_view& token);
  bool peek_token(std::string_view& token);
  // Line number (1-based) of the current line; at the end of the text, of the last line.
  long line() const { return line_; }
  // Bytes of the text after the current line.
  size_t bytes_left() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  bool read_line();
  std::string_view text_;
  size_t pos_ = 0;
  char comment_;
  std::string_view separators_;
  long next_number_;
  long line_ = 0;
  std::vector<std::string_view> tokens_;
  size_t index_ = 0;
};

// ---- numbers ----------------------------------------------------------------------------------------

// Parses a whole token as a double; throws "non-numeric value 'tok'" otherwise. Does not check finiteness.
double parse_number(std::string_view token, const std::string& file, long line);
// Parses a finite double; NaN and infinities are refused as "NaN <what>" / "infinite <what>".
double parse_finite(std::string_view token, const std::string& file, long line, const char* what);
// Parses a whole token as an integer ("expected an integer, got '1.5'", "non-numeric value 'x'").
long long parse_integer(std::string_view token, const std::string& file, long line);
// A non-negative element count fitting an int ("negative vertex count -3", "too many vertices (3000000000)").
int parse_count(std::string_view token, const std::string& file, long line, const char* what);
// True when the token can be parsed as a number (including nan/inf).
bool is_number(std::string_view token);

// Shortest text that reads back as exactly the same double.
void append_double(std::string& out, double value);
void append_int(std::string& out, long long value);
// "x y z" of a point with `dim` coordinates, padded with 0 to three (OFF and VTU always store three).
void append_point3(std::string& out, const double* p, int dim);

// ---- index checks -----------------------------------------------------------------------------------

// "vertex index 12 out of range 1..10" (indices shown in the file's numbering, first index `base`).
std::string index_range_message(long long index_in_file, int num_vertices, int base);

// Simplex vertex indices (0-based, as int) plus the line of every simplex, checked once the vertex count
// is known. Indices that do not fit an int are refused at once.
struct PendingSimplices {
  int per = 3;
  std::vector<int> indices;
  std::vector<long> lines;
  std::vector<int> refs;  // one per simplex when the reader keeps reference tags
  void add(long long index_0based, long long index_in_file, const std::string& file, long line, int base);
  void end_simplex(long line) { lines.push_back(line); }
  int count() const { return int(lines.size()); }
  // Throws InputError at the first index outside 0..n-1.
  void check(int num_vertices, const std::string& file, int base) const;
};

// A reference tag: an integer that fits an int ("reference 1e12 out of range").
int parse_ref(std::string_view token, const std::string& file, long line);

// ---- assembly ---------------------------------------------------------------------------------------

// Builds a Mesh from coordinates with `coord_dim` (2 or 3) components per vertex and simplices of
// dimension `simplex_dim` (2 triangles, 3 tetrahedra, 0 when there are none). Unless there are
// tetrahedra, 3D coordinates whose z are all exactly zero are read as a planar (ambient 2) mesh.
// A mesh without simplices gets dim == ambient_dim. Weights are left empty.
Mesh assemble(std::vector<double> coords, int coord_dim, std::vector<int> simplices, int simplex_dim);

// ---- readers (return weights only when the format carries them natively) ------------------------------

struct ReadResult {
  Mesh mesh;
  bool has_weights = false;
};

ReadResult read_medit(const std::string& path, const std::string& text);
ReadResult read_off(const std::string& path, const std::string& text);
ReadResult read_obj(const std::string& path, const std::string& text);
ReadResult read_ply(const std::string& path, const std::string& bytes);
ReadResult read_stl(const std::string& path, const std::string& bytes);
// `path` is either the .node or the .ele file; both are read (.ele optional when reading a .node).
ReadResult read_tetgen(const std::string& path);
// The same from memory: `ele_text` null reads the .node alone (a point set). Paths only name the files in
// messages.
ReadResult parse_tetgen(const std::string& node_path, const std::string& node_text, const std::string& ele_path,
                        const std::string* ele_text);
// Refuses a mesh without vertices ("no vertices in the file"): a file that defines none is not a mesh (the
// readers that skip what they do not know would read any text as one).
void require_vertices(const std::string& path, const Mesh& mesh);
// read_mesh's parsing without the file system: `bytes` in the format of `path`'s extension (.mesh, .off,
// .obj, .ply, .stl, .node; not .ele, which needs its .node), no sibling files (weights only when the format
// carries them). `path` only names the file in messages. Blank content is "empty file".
ReadResult read_mesh_bytes(const std::string& path, const std::string& bytes);
// What the values of a .sol are, for its messages: the weights of a mesh (read_weights: any finite value), or
// the sizes of a background mesh (read_background_sizing: positive and finite).
struct SolValues {
  const char* plural;    // "weights"
  const char* singular;  // "weight"
  const char* mesh;      // "the mesh"
  bool positive;         // every value > 0 (and finite)
};
inline constexpr SolValues kSolWeights{"weights", "weight", "the mesh", false};
inline constexpr SolValues kSolSizes{"sizes", "size", "the background mesh", true};
// read_mesh without the weights of a sibling .sol: the mesh file's format dispatch (read_mesh's extension
// checks and messages), weights only when the format carries them. content (non-null): the file's bytes
// (left empty for .node / .ele).
ReadResult read_mesh_file(const std::string& path, std::string* content = nullptr);
// read_weights from memory; expected_vertices < 0 accepts any count.
std::vector<double> parse_sol(const std::string& path, const std::string& text, int expected_vertices,
                              const SolValues& values = kSolWeights);

// ---- writers ----------------------------------------------------------------------------------------

// Throws hot::Error("cannot write PATH: ...") unless the mesh is structurally consistent (dimensions,
// array sizes, finite coordinates and weights, indices in range).
void check_writable(const std::string& path, const Mesh& mesh);
// The weights to write: mesh.weights, or zeros when empty.
std::vector<double> weights_or_zeros(const Mesh& mesh);

std::string format_medit(const Mesh& mesh);
// FNV-1a (64 bit) of a file's bytes: how a .sol (an .ele) names the mesh file (.node) it was written with.
std::uint64_t content_checksum(std::string_view bytes);
// The comment line that records it ("# hot: written with NAME fnv1a64=0123456789abcdef\n"), and the value
// read back from a file's text (false when the file has none: written by another tool).
std::string checksum_comment(const std::string& partner_name, std::uint64_t checksum);
// partner (non-null): the file name the comment records (the mesh file the .sol was written with).
bool find_checksum_comment(std::string_view text, std::uint64_t& checksum, std::string* partner = nullptr);
std::string file_name(const std::string& path);
std::string pair_mismatch_message(const std::string& mesh_path, const std::string& partner_path,
                                  std::uint64_t recorded);
std::string format_sol(std::span<const double> weights, int dimension);
// write_weights recording `dimension` in the .sol header.
void write_sol(const std::string& path, std::span<const double> weights, int dimension);
std::string format_off(const Mesh& mesh);
std::string format_node(const Mesh& mesh);
std::string format_ele(const Mesh& mesh);
// .vtu: Encoding::automatic is ASCII up to kVtuAsciiUpTo simplices, zlib-compressed binary above.
inline constexpr int kVtuAsciiUpTo = 100000;
VtuEncoding vtu_encoding(const Mesh& mesh, Encoding requested);
std::string format_vtu(const std::string& path, const Mesh& mesh, const CellFields& cell_fields, VtuEncoding encoding);

// Gmsh .msh (gmsh.cpp): version 4.1 or 2.2, ASCII or binary.
std::string format_msh(const std::string& path, const Mesh& mesh, const std::string& version, bool binary);
ReadResult read_msh(const std::string& path, const std::string& bytes);
// VTK XML .vtu (vtu_reader.cpp): ASCII, base64 and zlib-compressed inline or appended data.
ReadResult read_vtu(const std::string& path, const std::string& bytes);

}  // namespace hot::io_detail
