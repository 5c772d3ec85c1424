// make_domain: the factory over every kind of domain. Lives in hot_cgal because surface domains use CGAL.
#include <filesystem>

#include "../domain/analytic_domains.hpp"
#include "hot/domain.hpp"
#include "hot/error.hpp"

namespace hot {

std::unique_ptr<Domain> make_domain(const std::string& spec) {
  if (auto d = make_analytic_domain(spec)) return d;
  std::string ext = std::filesystem::path(spec).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext.empty())
    throw Error("unknown domain '" + spec + "' (expected disk, square, ball, box, or a .poly/.xy/.off/.obj/.stl file)");
  throw InputError(spec, 0, "domain files of type '" + ext + "' are not supported yet");
}

}  // namespace hot
