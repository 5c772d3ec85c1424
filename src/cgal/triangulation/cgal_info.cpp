// Which CGAL hot was built with (kept in the CGAL library so the version is CGAL's own).
#include <CGAL/version.h>

namespace hot {
const char* cgal_version() { return CGAL_VERSION_STR; }
}  // namespace hot
