// the sources of the load's reference: parsing, located errors, and the
// writer's round trip (a run's scenario.yaml reloads to the same reference)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;
using cablesim::testing::error_of;

namespace {

const char* kBase = R"(name: t
duration: 1.0
load: {mass: 4.0}
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
)";

std::string with(const std::string& extra) { return std::string(kBase) + extra; }

// the scenario written and read back has the same reference
void expect_round_trip(const Scenario& s) {
  const Scenario b = load_string(to_yaml(s), "back.yaml");
  const ReferenceSpec &r = s.reference, &q = b.reference;
  ASSERT_EQ(r.waypoints.size(), q.waypoints.size());
  EXPECT_EQ(r.interpolation, q.interpolation);
  EXPECT_EQ(r.file, q.file);
  EXPECT_EQ(r.shape.kind, q.shape.kind);
  EXPECT_EQ(r.shape.center, q.shape.center);
  EXPECT_EQ(r.shape.size, q.shape.size);
  EXPECT_EQ(r.shape.radius, q.shape.radius);
  EXPECT_EQ(r.shape.period, q.shape.period);
  EXPECT_EQ(r.shape.ramp, q.shape.ramp);
  EXPECT_EQ(r.shape.tangent, q.shape.tangent);
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    EXPECT_EQ(r.waypoints[i].t, q.waypoints[i].t);
    EXPECT_EQ(r.waypoints[i].position, q.waypoints[i].position);
    EXPECT_EQ(r.waypoints[i].quaternion, q.waypoints[i].quaternion);
    EXPECT_EQ(r.waypoints[i].velocity, q.waypoints[i].velocity);
    EXPECT_EQ(r.waypoints[i].angular_velocity, q.waypoints[i].angular_velocity);
  }
  EXPECT_EQ(to_yaml(s), to_yaml(b));
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(ReferenceSources, WaypointsWithVelocitiesAndInterpolation) {
  const Scenario s = load_string(with(R"(reference:
  interpolation: hermite
  waypoints:
    - {t: 0, position: [0, 0, 0]}
    - {t: 2, position: [1, 0, 0], velocity: [0.5, 0, 0], angular_velocity: [0, 0, 0.1]}
    - {t: 4, position: [2, 0, 0]}
)"), "s.yaml");
  ASSERT_EQ(s.reference.waypoints.size(), 3u);
  EXPECT_EQ(s.reference.interpolation, Interpolation::hermite);
  EXPECT_FALSE(s.reference.waypoints[0].velocity);
  EXPECT_EQ(*s.reference.waypoints[1].velocity, (Arr3{0.5, 0, 0}));
  EXPECT_EQ(*s.reference.waypoints[1].angular_velocity, (Arr3{0, 0, 0.1}));
  expect_round_trip(s);
}

TEST(ReferenceSources, MinSnapWaypoints) {
  const Scenario s = load_string(with(R"(reference:
  waypoints:
    - {t: 0, position: [0, 0, 0]}
    - {t: 6, position: [5, 0, 2], quaternion: [0.7071, 0, 0, 0.7071]}
  interpolation: min_snap
)"), "s.yaml");
  ASSERT_EQ(s.reference.waypoints.size(), 2u);
  EXPECT_EQ(s.reference.interpolation, Interpolation::min_snap);
  EXPECT_NE(to_yaml(s).find("interpolation: min_snap"), std::string::npos);
  expect_round_trip(s);
}

TEST(ReferenceSources, Shapes) {
  const Scenario c = load_string(with("reference: {circle: {center: [1, 2, 3], radius: 2, period: 8}}\n"), "s.yaml");
  EXPECT_EQ(c.reference.shape.kind, ShapeKind::circle);
  EXPECT_EQ(c.reference.shape.ramp, 8);  // one period by default
  EXPECT_EQ(c.reference.waypoints.front().position, (Arr3{3, 2, 3}));  // where the circle starts
  expect_round_trip(c);
  const Scenario e = load_string(
      with("reference: {figure_eight: {size: [8, 4], period: 12, ramp: 6, attitude: tangent}}\n"), "s.yaml");
  EXPECT_EQ(e.reference.shape.kind, ShapeKind::figure_eight);
  EXPECT_EQ(e.reference.shape.size, (std::array<double, 2>{8, 4}));
  EXPECT_TRUE(e.reference.shape.tangent);
  expect_round_trip(e);
}

TEST(ReferenceSources, CsvFileRelativeToTheScenario) {
  write_file("cablesim_ref.csv", "t, x, y, z, qw, qx, qy, qz\n0,0,0,0,1,0,0,0\n1,1,0,0,1,0,0,0\n\n2,1,1,0,1,0,0,0\n");
  const auto yaml = write_file("cablesim_ref.yaml", with("reference: {file: cablesim_ref.csv}\n"));
  const Scenario s = load_file(yaml.string());
  ASSERT_EQ(s.reference.waypoints.size(), 3u);
  EXPECT_EQ(s.reference.interpolation, Interpolation::spline);
  EXPECT_EQ(s.reference.waypoints[2].position, (Arr3{1, 1, 0}));
  EXPECT_TRUE(std::filesystem::path(s.reference.file).is_absolute());
  expect_round_trip(s);
  // velocity columns make hermite the default
  write_file("cablesim_ref_v.csv", "t,x,y,z,qw,qx,qy,qz,vx,vy,vz\n0,0,0,0,1,0,0,0,0,0,0\n1,1,0,0,1,0,0,0,1,0,0\n");
  const auto yv = write_file("cablesim_ref_v.yaml", with("reference: {file: cablesim_ref_v.csv}\n"));
  const Scenario v = load_file(yv.string());
  EXPECT_EQ(v.reference.interpolation, Interpolation::hermite);
  EXPECT_EQ(*v.reference.waypoints[1].velocity, (Arr3{1, 0, 0}));
  // min_snap rests at every sample: velocity columns are refused
  const auto ys = write_file("cablesim_ref_s.yaml", with("reference: {file: cablesim_ref_v.csv, interpolation: min_snap}\n"));
  try {
    load_file(ys.string());
    ADD_FAILURE() << "loaded";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key, "reference.interpolation");
    EXPECT_NE(std::string(e.what()).find("min_snap rests at every waypoint"), std::string::npos) << e.what();
  }
  const auto ok = write_file("cablesim_ref_s2.yaml", with("reference: {file: cablesim_ref.csv, interpolation: min_snap}\n"));
  const Scenario m = load_file(ok.string());
  EXPECT_EQ(m.reference.interpolation, Interpolation::min_snap);
  expect_round_trip(m);
}

TEST(ReferenceSources, CsvErrorsNameTheirLineAndColumn) {
  const auto bad = [](const std::string& csv) {
    write_file("cablesim_bad.csv", csv);
    const auto y = write_file("cablesim_bad.yaml", with("reference: {file: cablesim_bad.csv}\n"));
    try {
      load_file(y.string());
    } catch (const ScenarioError& e) {
      return e;
    }
    ADD_FAILURE() << "loaded";
    return ScenarioError("", 0, 0, "", "");
  };
  auto e = bad("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,abc,0,1,0,0,0\n");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 5);
  EXPECT_EQ(e.key, "reference.file");
  EXPECT_NE(std::string(e.what()).find("cablesim_bad.csv:3:5"), std::string::npos) << e.what();
  e = bad("t,x,y,z,qw,qx,qy\n");
  EXPECT_NE(std::string(e.what()).find("required column 'qz'"), std::string::npos) << e.what();
  e = bad("t,x,y,z,qw,qx,qy,qz,vx\n");
  EXPECT_NE(std::string(e.what()).find("all three of vx vy vz"), std::string::npos) << e.what();
  e = bad("t,x,y,z,qw,qx,qy,qz\n1,0,0,0,1,0,0,0\n0.5,0,0,0,1,0,0,0\n");
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(std::string(e.what()).find("times must increase"), std::string::npos);
  e = bad("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,2,0,0,0\n");
  EXPECT_EQ(e.column, 9);
  e = bad("t,x,y,z,qw,qx,qy,qz,speed\n");
  EXPECT_NE(std::string(e.what()).find("unknown column 'speed'"), std::string::npos);
  const auto missing = error_of(with("reference: {file: no_such_file.csv}\n"));
  EXPECT_EQ(missing.key, "reference.file");
}

TEST(ReferenceSources, YamlErrorsNameTheKey) {
  auto e = error_of(with("reference: {waypoints: [{t: 0, position: [0, 0, 0]}], circle: {radius: 1}}\n"));
  EXPECT_EQ(e.key, "reference.circle");
  EXPECT_NE(std::string(e.what()).find("not waypoints and circle"), std::string::npos) << e.what();
  e = error_of(with("reference: {position: [0, 0, 1], interpolation: spline}\n"));
  EXPECT_EQ(e.key, "reference.interpolation");
  e = error_of(with("reference:\n  interpolation: spline\n  waypoints:\n    - {t: 0, position: [0, 0, 0], velocity: [1, 0, 0]}\n"));
  EXPECT_EQ(e.key, "reference.waypoints[0].velocity");
  EXPECT_EQ(e.line, 12);
  e = error_of(with("reference:\n  interpolation: min_snap\n  waypoints:\n    - {t: 0, position: [0, 0, 0]}\n"
                    "    - {t: 1, position: [1, 0, 0], angular_velocity: [0, 0, 1]}\n"));
  EXPECT_EQ(e.key, "reference.waypoints[1].angular_velocity");
  EXPECT_EQ(e.line, 13);
  EXPECT_NE(std::string(e.what()).find("min_snap rests at every waypoint"), std::string::npos) << e.what();
  e = error_of(with("reference: {circle: {radius: 0}}\n"));
  EXPECT_EQ(e.key, "reference.circle.radius");
  e = error_of(with("reference: {figure_eight: {size: [8]}}\n"));
  EXPECT_EQ(e.key, "reference.figure_eight.size");
  e = error_of(with("reference: {figure_eight: {attitude: sideways}}\n"));
  EXPECT_EQ(e.key, "reference.figure_eight.attitude");
  e = error_of(with("reference: {circle: {radius: 1, colour: red}}\n"));
  EXPECT_EQ(e.key, "reference.circle.colour");
  e = error_of(with("reference: {interpolation: cubic, waypoints: [{t: 0, position: [0, 0, 0]}]}\n"));
  EXPECT_EQ(e.key, "reference.interpolation");
}
