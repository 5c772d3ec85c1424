// The meshing job (hot/optimize/meshing_job.hpp): the request checked option by option, and the run it makes
// the same as the stages composed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "hot/cgal/domain.hpp"
#include "hot/core/domain.hpp"
#include "hot/core/error.hpp"
#include "hot/io/io.hpp"
#include "hot/io/sizing.hpp"
#include "hot/optimize/meshing_job.hpp"

namespace {

// A small, fast request: the disk, 120 vertices, few iterations.
hot::JobOptions small_disk() {
  hot::JobOptions o;
  o.vertices = 120;
  o.iterations = 4;
  o.init_iterations = 3;
  return o;
}

// The message of the OptionError a request throws ("" when it throws none or another error).
std::string option_error(const std::function<void(hot::JobOptions&)>& change) {
  hot::JobOptions o = small_disk();
  change(o);
  try {
    hot::mesh_domain(o);
  } catch (const hot::OptionError& e) {
    return e.what();
  } catch (const std::exception&) {
    return "";
  }
  return "";
}

TEST(MeshingJob, EveryOptionIsCheckedAndNamedInItsError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::pair<std::function<void(hot::JobOptions&)>, const char*> cases[] = {
      {[](hot::JobOptions& o) { o.method = "lloyd"; }, "method: expected cvt, odt or hot, got 'lloyd'"},
      {[](hot::JobOptions& o) { o.init = "hot"; }, "init: expected cvt, odt or auto, got 'hot'"},
      {[](hot::JobOptions& o) { o.variables = "all"; }, "optimize: expected weights, positions or both, got 'all'"},
      {[](hot::JobOptions& o) { o.descent = "newton"; }, "descent: expected lbfgs or gradient, got 'newton'"},
      {[](hot::JobOptions& o) { o.sampling = "grid"; }, "sampling: expected lattice or random, got 'grid'"},
      {[](hot::JobOptions& o) { o.vertices = 3; }, "vertices: expected 4 .. 100000000, got 3"},
      {[nan](hot::JobOptions& o) { o.tolerance = nan; }, "tolerance: must be a positive finite number"},
      {[](hot::JobOptions& o) { o.tolerance = 0; }, "tolerance: must be a positive finite number"},
      {[](hot::JobOptions& o) { o.iterations = -2; }, "iterations: must be >= 0"},
      {[](hot::JobOptions& o) { o.init_iterations = -5; }, "init_iterations: must be >= 0"},
      {[](hot::JobOptions& o) { o.features.angle = 200; }, "feature_angle: expected 0 .. 180 degrees"},
      {[](hot::JobOptions& o) { o.exude_degrees = -1; }, "exude: expected 0 (off) .. 60 degrees"},
      {[nan](hot::JobOptions& o) { o.exude_degrees = nan; }, "exude: expected 0 (off) .. 60 degrees"},
      {[](hot::JobOptions& o) { o.points = {0, 0, 1, 0, 0, 1, 1, 1}, o.points_dim = 3; }, "points: expected 2D points"},
  };
  for (const auto& [change, message] : cases)
    EXPECT_NE(option_error(change).find(message), std::string::npos) << message << " / got: " << option_error(change);
  EXPECT_THROW(hot::parse_feature_fit("tight"), hot::OptionError);
  EXPECT_EQ(hot::parse_feature_fit("exact"), hot::FeatureFit::exact);
  // a star the domain's dimension does not have
  hot::JobOptions o = small_disk();
  o.star = 3;
  EXPECT_THROW(hot::mesh_domain(o), hot::Error);
  o.star = -1;
  o.energy = "hot33";
  EXPECT_THROW(hot::mesh_domain(o), hot::Error);
}

// The job is the composition of the stages: the same samples and optimize_mesh options give the same mesh, to
// the bit.
TEST(MeshingJob, RunsTheStagesAsComposedByHand) {
  const hot::JobResult r = hot::mesh_domain(small_disk());
  const std::unique_ptr<hot::Domain> disk = hot::make_domain("disk");
  hot::OptimizeOptions oo;
  oo.iterations = 4;
  oo.init_iterations = 3;
  oo.mix = hot::StarMix::single(2);
  oo.refine = true;
  oo.target_size = hot::lattice_edge(*disk, 120);
  const hot::OptimizeResult direct = hot::optimize_mesh(*disk, hot::lattice_sample_domain(*disk, 120, 1), {}, oo);
  EXPECT_EQ(r.run.mesh.positions, direct.mesh.positions);
  EXPECT_EQ(r.run.mesh.weights, direct.mesh.weights);
  EXPECT_EQ(r.run.mesh.simplices, direct.mesh.simplices);
  EXPECT_EQ(r.vertices, 120);
  EXPECT_EQ(r.target_size, oo.target_size);
  // the job's stages, then the run's
  std::vector<std::string> names;
  for (const hot::StageTime& t : r.stages) {
    names.push_back(t.stage);
    EXPECT_GE(t.wall, 0) << t.stage;
    EXPECT_GE(t.cpu, 0) << t.stage;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"domain", "sampling", "start", "cvt", "hot", "refinement", "check"}));
}

TEST(MeshingJob, SizeSetsTheVertexCountAndSaysSo) {
  hot::JobOptions o;
  o.size = "0.2";
  o.iterations = 2;
  o.init_iterations = 2;
  std::string note;
  o.note = [&](const std::string& text) { note = text; };
  const hot::JobResult r = hot::mesh_domain(o);
  const double expected = hot::vertices_for_size(*hot::make_domain("disk"), *hot::make_sizing_field("0.2", 2), 1);
  EXPECT_EQ(r.vertices, int(std::lround(expected)));
  EXPECT_EQ(note, "size 0.2: " + std::to_string(r.vertices) + " vertices");
  o.size = "40";
  EXPECT_THROW(hot::mesh_domain(o), hot::Error);  // too coarse for the disk
}

TEST(MeshingJob, ChecksTheDomainBeforeSampling) {
  hot::JobOptions o = small_disk();
  o.domain_spec = "ball";
  int calls = 0;
  o.check_domain = [&](const hot::Domain& d) {
    ++calls;
    if (d.dim() != 2) throw hot::Error("2D only");
  };
  EXPECT_THROW(hot::mesh_domain(o), hot::Error);
  EXPECT_EQ(calls, 1);
}

TEST(MeshingJob, AStartMeshKeepsItsVerticesAndMustFitTheDomain) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hot_meshing_job_test";
  std::filesystem::create_directories(dir);
  const hot::JobResult first = hot::mesh_domain(small_disk());
  const std::string start = (dir / "start.mesh").string();
  hot::write_mesh(start, first.run.mesh);
  hot::JobOptions o = small_disk();
  o.init_mesh = start;
  o.init_iterations = 0;
  const hot::JobResult again = hot::mesh_domain(o);
  EXPECT_EQ(again.run.mesh.num_vertices(), first.run.mesh.num_vertices());
  EXPECT_EQ(again.run.refined_vertices, 0);  // a given start is not refined
  o.domain_spec = "ball";
  try {
    hot::mesh_domain(o);
    ADD_FAILURE() << "a 2D start mesh for the ball";
  } catch (const hot::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a 3D mesh of the domain"), std::string::npos) << e.what();
  }
  o.points = {0, 0, 0.5, 0, 0, 0.5, 0.2, 0.2};
  EXPECT_THROW(hot::mesh_domain(o), hot::OptionError);  // a start mesh and start points
}

TEST(MeshingJob, TheReportNamesWhatRan) {
  hot::JobOptions o = small_disk();
  o.stars = "1:1,2:0.5";
  const hot::JobResult r = hot::mesh_domain(o);
  const hot::JobSummary s = hot::summarize(r);
  const nlohmann::json rep = hot::job_report(o, r, s, 1.5);
  EXPECT_EQ(rep["domain"], r.domain->name());
  EXPECT_EQ(rep["vertices"], 120);
  EXPECT_EQ(rep["method"], "hot");
  EXPECT_EQ(rep["optimize"], "both");
  EXPECT_EQ(rep["energy"], "hot22");
  EXPECT_EQ(rep["stars"]["star1"], 1.0);
  EXPECT_EQ(rep["stars"]["star2"], 0.5);
  EXPECT_EQ(rep["seconds"], 1.5);
  EXPECT_EQ(rep["final"]["vertices"], r.run.mesh.num_vertices());
  EXPECT_EQ(rep["iterations"].size(), r.run.history.size());
  EXPECT_EQ(rep["stop"], hot::to_string(r.run.stop));
}

}  // namespace

namespace {

// The unit cube's surface scaled by `side` and moved by `offset` (each coordinate), as a triangle mesh.
hot::Mesh cube_surface(double side, double offset) {
  hot::Mesh m;
  m.dim = 2;
  m.ambient_dim = 3;
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        m.positions.insert(m.positions.end(), {offset + side * x, offset + side * y, offset + side * z});
  m.simplices = {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                 2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
  return m;
}

struct Outcome {
  int vertices = 0, outcentered = 0, corners_kept = 0, missing = 0, hidden = 0;
};
// The domain meshed with 400 vertices by the job's defaults, and what came out.
Outcome mesh_outcome(std::shared_ptr<const hot::Domain> domain) {
  hot::JobOptions o;
  o.domain = std::move(domain);
  o.vertices = 400;
  const hot::JobResult r = hot::mesh_domain(o);
  const hot::JobSummary s = hot::summarize(r);
  return {r.run.mesh.num_vertices(), s.final.outcentered, s.features.corners_kept, s.features.missing_edges,
          s.final.hidden_vertices};
}
Outcome mesh_cube(double side, double offset) {
  return mesh_outcome(hot::make_surface_domain(cube_surface(side, offset), "cube"));
}
Outcome mesh_square(double side, double offset) {
  return mesh_outcome(hot::make_polygon_domain(
      {{offset, offset, offset + side, offset, offset + side, offset + side, offset, offset + side}}, "square"));
}

// A scaled or moved copy's outcome against the unit one's: the same vertex count and corners, no hidden vertex,
// outcentred within 2% (or 2).
void expect_like_unit(const Outcome& o, const Outcome& unit, int corners, const std::string& what) {
  EXPECT_EQ(o.vertices, unit.vertices) << what;
  EXPECT_EQ(o.corners_kept, corners) << what;
  EXPECT_EQ(o.hidden, 0) << what;
  EXPECT_LE(std::abs(o.outcentered - unit.outcentered), std::max(2.0, 0.02 * unit.outcentered)) << what;
}

}  // namespace

// The same in 2D: a square from 1e-12 to 1e12 across, up to 1e4 of its size from the origin.
TEST(MeshingJob, TheSameSquareAtEveryScaleAndFarFromTheOrigin) {
  const Outcome unit = mesh_square(1, 0);
  EXPECT_EQ(unit.corners_kept, 4);
  const std::pair<double, double> cases[] = {{1e-12, 0}, {1e12, 0}, {1e-3, 10.0}, {1, 9876.54321}};
  for (const auto& [side, offset] : cases) {
    expect_like_unit(mesh_square(side, offset), unit, 4,
                     "side " + std::to_string(side) + " at " + std::to_string(offset));
  }
  EXPECT_THROW(mesh_square(1e-3, 1000), hot::Error);
}

// The same cube from 1e-12 to 1e12 across, at the origin and up to 1e4 of its size from it (at coordinates that
// are not exact in binary): the same vertex count, corners and chains, no hidden vertex, outcentred tetrahedra
// within 2% (or 2) of the unit cube's. A cube of side 1e-3 at (10, 10, 10) had 1,879 outcentred for 77, and flat
// tetrahedra on its faces: its diagonal's 1e-12, the coincidence tolerance, was one unit in the last place of 10.
// Beyond kFarthestDomain of its size from the origin it is refused, saying so.
TEST(MeshingJob, TheSameCubeAtEveryScaleAndFarFromTheOrigin) {
  const Outcome unit = mesh_cube(1, 0);
  EXPECT_EQ(unit.corners_kept, 8);
  EXPECT_EQ(unit.missing, 0);
  EXPECT_EQ(unit.hidden, 0);
  const std::pair<double, double> cases[] = {{1e-12, 0}, {1e12, 0}, {1e-3, 10.0}, {1, 9876.54321}, {1e-6, 1.23456e-2}};
  for (const auto& [side, offset] : cases) {
    const Outcome o = mesh_cube(side, offset);
    const std::string what = "side " + std::to_string(side) + " at " + std::to_string(offset);
    expect_like_unit(o, unit, 8, what);
    EXPECT_EQ(o.missing, 0) << what;
  }
  try {
    mesh_cube(1e-3, 1000);
    ADD_FAILURE() << "a cube 1e6 of its size from the origin was meshed";
  } catch (const hot::Error& e) {
    EXPECT_NE(std::string(e.what()).find("from the origin"), std::string::npos) << e.what();
  }
}

// The job's check of its own output passes on its meshes and fails, naming what is wrong, on a mesh with a
// hole, a simplex outside the domain, a hidden vertex, overlapping simplices.
TEST(MeshingJob, TheOutputCheckFindsWhatIsWrong) {
  for (const char* name : {"square", "ball"}) {
    hot::JobOptions o;
    o.domain_spec = name;
    o.vertices = 300;
    const hot::JobResult r = hot::mesh_domain(o);
    const hot::Domain& domain = *r.domain;
    const hot::Mesh& good = r.run.mesh;
    EXPECT_EQ(hot::mesh_misfit(domain, good, true), "") << name;
    const int d = good.dim, s = d + 1;
    // the simplex nearest the centre removed: a hole
    int centre = 0;
    double best = INFINITY;
    for (int t = 0; t < good.num_simplices(); ++t) {
      double r2 = 0;
      for (int k = 0; k < d; ++k) {
        double c = 0;
        for (int a = 0; a < s; ++a) c += good.point(good.simplex(t)[a])[k] / s;
        r2 += c * c;
      }
      if (r2 < best) best = r2, centre = t;
    }
    hot::Mesh holed = good;
    holed.simplices.erase(holed.simplices.begin() + long(s * centre), holed.simplices.begin() + long(s * centre + s));
    EXPECT_NE(hot::mesh_misfit(domain, holed, false).find("hole"), std::string::npos) << name;
    // every vertex moved out by 10%: simplices outside
    hot::Mesh grown = good;
    for (double& x : grown.positions) x *= 1.1;
    EXPECT_NE(hot::mesh_misfit(domain, grown, true).find("outside"), std::string::npos) << name;
    // a vertex in no simplex
    hot::Mesh extra = good;
    for (int k = 0; k < d; ++k) extra.positions.push_back(0.0);
    extra.weights.push_back(0.0);
    EXPECT_NE(hot::mesh_misfit(domain, extra, true).find("hidden"), std::string::npos) << name;
    EXPECT_EQ(hot::mesh_misfit(domain, extra, false), "") << name;
    // a simplex twice (overlapping simplices, the boundary unchanged): more than the domain's measure, where the
    // boundary is polyhedral (the ball's chords allow more than one simplex's measure)
    hot::Mesh twice = good;
    twice.simplices.insert(twice.simplices.end(), good.simplices.begin(), good.simplices.begin() + s);
    if (std::string(name) == "square") {
      EXPECT_NE(hot::mesh_misfit(domain, twice, true).find("is not the domain's"), std::string::npos);
    }
  }
}

// A domain narrower somewhere than the mesh can resolve (a hole 1e-8 from the outer boundary at 30 vertices, issue
// 28: the mesh leaves out more of the domain than its boundary's chords could) fails the output check naming the
// gap and what would resolve it, not as "a bug". A hole 1e-14 from it at 1,000 vertices is meshed since the start
// leaves out the samples in no simplex (the strip under the hole is 5e-15 of the area); a spike 1e-3 or 1e-14
// from an edge at 30 vertices since the CVT undoes the moves that would leave its tip in no triangle (both failed
// the check before), as a notch 0.1 wide.
TEST(MeshingJob, AGapTooNarrowToMeshIsNamed) {
  auto hole = [](double gap) {
    return std::vector<std::vector<double>>{{0, 0, 1, 0, 1, 1, 0, 1}, {0.25, gap, 0.75, gap, 0.75, 0.5, 0.25, 0.5}};
  };
  hot::JobOptions o;
  o.domain = hot::make_polygon_domain(hole(1e-8), "narrow");
  o.vertices = 30;
  try {
    (void)hot::mesh_domain(o);
    ADD_FAILURE() << "meshed";
  } catch (const hot::GeometryError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("The domain narrows to"), std::string::npos) << what;
    EXPECT_EQ(what.find("a bug"), std::string::npos) << what;
  }
  o.domain = hot::make_polygon_domain(hole(1e-14), "narrow");
  o.vertices = 1000;
  EXPECT_NO_THROW((void)hot::mesh_domain(o));
  for (const double gap : {0.1, 1e-3, 1e-14}) {
    o.domain = hot::make_polygon_domain({{0, 0, 1, 0, 1, 1, 0.5, gap, 0, 1}}, "spike");
    o.vertices = 30;
    EXPECT_NO_THROW((void)hot::mesh_domain(o)) << gap;
  }
  o.domain = hot::make_polygon_domain({{0, 0, 1, 0, 1, 1, 0.5, 0.1, 0, 1}}, "notch");
  o.vertices = 300;
  EXPECT_NO_THROW((void)hot::mesh_domain(o));
}
