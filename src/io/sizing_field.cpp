// make_sizing_field (include/hot/io/sizing.hpp): a number or an expression (hot::core's make_analytic_sizing),
// or a background mesh file, read here: the mesh by read_mesh's readers, its sizes from the .sol beside it by
// the one .sol reader (parse_sol, as sizes), the field itself built by hot::core (make_background_sizing).
#include "hot/io/sizing.hpp"

#include <cctype>
#include <string>

#include "hot/core/error.hpp"
#include "io_internal.hpp"

namespace hot {

namespace {

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

bool ends_with_nocase(const std::string& s, const char* tail) {
  const std::string t(tail);
  if (s.size() < t.size()) return false;
  for (size_t i = 0; i < t.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - t.size() + i])) != t[i]) return false;
  return true;
}

}  // namespace

std::unique_ptr<SizingField> read_background_sizing(const std::string& path, int dim) {
  using namespace io_detail;
  // the mesh must be there (its reader's own "cannot open" error), then its sizes beside it, then both are read
  if (!is_regular_file(path)) (void)read_mesh_file(path);
  const std::string sol = with_extension(path, ".sol");
  if (!is_regular_file(sol))
    throw InputError(sol, 0,
                     "cannot open the sizes of the background mesh " + path +
                         " (expected a Medit .sol, SolAtVertices, one size per vertex, beside it)");
  Mesh mesh = read_mesh_file(path).mesh;
  std::vector<double> sizes = parse_sol(sol, read_file_contents(sol), mesh.num_vertices(), kSolSizes);
  return make_background_sizing(mesh, std::move(sizes), dim, path);
}

std::unique_ptr<SizingField> make_sizing_field(const std::string& spec, int dim) {
  if (dim != 2 && dim != 3) throw Error("sizing field: dimension " + std::to_string(dim) + " (expected 2 or 3)");
  const std::string text = trim(spec);
  for (const char* ext : {".mesh", ".meshb", ".msh", ".vtu", ".node", ".ele"})
    if (ends_with_nocase(text, ext)) return read_background_sizing(text, dim);
  return make_analytic_sizing(spec, dim);
}

}  // namespace hot
