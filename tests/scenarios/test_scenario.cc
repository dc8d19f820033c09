#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;

namespace {

const char* kBase = cablesim::testing::kFourUavScenario;

// the error of loading yaml (with overrides); fails the test if it loads
using cablesim::testing::error_of;

std::string with(const std::string& extra) { return std::string(kBase) + extra; }

}  // namespace

TEST(Scenario, LoadsDefaultsAndResolves) {
  const Scenario s = load_string(kBase, "s.yaml");
  EXPECT_EQ(s.uavs.size(), 4u);
  EXPECT_DOUBLE_EQ(s.physics.timestep, 0.001);
  EXPECT_EQ(s.physics.integrator, Integrator::rk4);
  EXPECT_FALSE(s.ground_height.has_value());
  // box inertia from the shape: m (y^2 + z^2) / 12
  EXPECT_NEAR(s.load.inertia[0], 4.0 * (1.414 * 1.414 + 0.04) / 12, 1e-12);
  const auto p = initial_uav_positions(s);
  EXPECT_NEAR(p[2][0], -0.707, 1e-12);
  EXPECT_NEAR(p[2][2], 4.0, 1e-12);
  // the resolved scenario loads again to the same values
  const Scenario again = load_string(to_yaml(s), "resolved.yaml");
  EXPECT_EQ(to_yaml(again), to_yaml(s));
}

TEST(Scenario, ElasticCablesStartStretchedByTheirStaticTension) {
  const Scenario s = load_string(with("cable: {model: elastic, stiffness: 2000, damping: 20}\n"), "s.yaml");
  const auto t = static_cable_tensions(s);
  const auto p = initial_uav_positions(s);
  const auto a = initial_attach_positions(s);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(t[i], 4.0 * 9.81 / 4, 1e-9);
    EXPECT_NEAR(p[i][2] - a[i][2], 4.0 + t[i] / 2000, 1e-12);
  }
  // rigid cables: exactly the cable length
  EXPECT_NEAR(initial_uav_positions(load_string(kBase, "s.yaml"))[0][2] - a[0][2], 4.0, 1e-12);
}

TEST(Scenario, RingShorthandAndOverrides) {
  const std::string y = R"(name: ring
load: {mass: 2, shape: {type: cylinder, size: [1, 1, 0.2]}}
uavs: {ring: {count: 6, radius: 0.5, cable_length: 3}}
)";
  const Scenario s = load_string(y, "ring.yaml", {"load.mass=3.5", "uav.mass=1.2"});
  ASSERT_EQ(s.uavs.size(), 6u);
  EXPECT_DOUBLE_EQ(s.load.mass, 3.5);
  EXPECT_DOUBLE_EQ(s.uavs[5].mass, 1.2);
  EXPECT_NEAR(std::hypot(s.uavs[3].attach[0], s.uavs[3].attach[1]), 0.5, 1e-12);
  const Scenario t = load_string(kBase, "s.yaml", {"uavs[2].cable_length=3.5"});
  EXPECT_DOUBLE_EQ(t.uavs[2].cable_length, 3.5);
  EXPECT_DOUBLE_EQ(t.uavs[1].cable_length, 4.0);
}

TEST(ScenarioErrors, UnknownKeyNamesLineColumnAndPath) {
  const auto e = error_of(with("cable: {model: rigid, stifness: 3}\n"));
  EXPECT_EQ(e.key, "cable.stifness");
  EXPECT_EQ(e.line, 11);
  EXPECT_EQ(e.column, 23);
  EXPECT_NE(std::string(e.what()).find("s.yaml:11:23: cable.stifness: unknown key"), std::string::npos) << e.what();
}

TEST(ScenarioErrors, WrongType) {
  const auto e = error_of(with("seed: soon\n"));
  EXPECT_EQ(e.key, "seed");
  EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos);
  const auto f = error_of(with("physics: 3\n"));
  EXPECT_EQ(f.key, "physics");
}

TEST(ScenarioErrors, OutOfRangeNamesTheListElement) {
  const auto e = error_of(kBase, {"uavs[2].cable_length=-1"});
  EXPECT_EQ(e.key, "uavs[2].cable_length");
  EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos);
  EXPECT_NE(e.file.find("--set uavs[2].cable_length=-1"), std::string::npos);
  std::string y = kBase;
  y.replace(y.find("cable_length: 4.0}\n  - {attach: [-0.707, -0.707"), 17, "cable_length: 0.0");
  const auto f = error_of(y);
  EXPECT_EQ(f.key, "uavs[1].cable_length");
  EXPECT_EQ(f.line, 8);
}

TEST(ScenarioErrors, NanAndInfinity) {
  EXPECT_NE(std::string(error_of(with("seed: 2\nphysics: {timestep: .nan}\n")).what()).find("finite"), std::string::npos);
  EXPECT_EQ(error_of(with("seed: .inf\n")).key, "seed");
}

TEST(ScenarioErrors, DuplicateKey) {
  const auto e = error_of(with("duration: 2.0\n"));
  EXPECT_EQ(e.key, "duration");
  EXPECT_EQ(e.line, 11);
  EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos);
}

TEST(ScenarioErrors, NonUnitQuaternion) {
  std::string y = kBase;
  y.replace(y.find("  shape"), 0, "  quaternion: [1, 0.5, 0, 0]\n");
  const auto e = error_of(y);
  EXPECT_EQ(e.key, "load.quaternion");
  EXPECT_NE(std::string(e.what()).find("unit norm"), std::string::npos);
}

TEST(ScenarioErrors, TooFewAndTooManyUavs) {
  const auto e = error_of("load: {mass: 1}\nuavs:\n  - {attach: [0, 0, 0]}\n");
  EXPECT_EQ(e.key, "uavs");
  EXPECT_NE(std::string(e.what()).find("2 to 10"), std::string::npos);
  std::string many = "load: {mass: 1}\nuavs:\n";
  for (int i = 0; i < 11; ++i) many += "  - {attach: [" + std::to_string(i) + ", 0, 0]}\n";
  EXPECT_EQ(error_of(many).key, "uavs");
  EXPECT_EQ(error_of("load: {mass: 1}\nuavs: {ring: {count: 11, radius: 1}}\n").key, "uavs.ring.count");
}

TEST(ScenarioErrors, CableThroughTheLoad) {
  // the cable of UAV 0 reaches its corner across the load's diagonal
  const auto e = error_of(with("initial_cable_directions: [[0.7071068, 0.7071068, 0], [0, 0, -1], [0, 0, -1], [0, 0, -1]]\n"));
  EXPECT_EQ(e.key, "uavs[0].attach");
  EXPECT_NE(std::string(e.what()).find("passes through the load"), std::string::npos);
}

TEST(ScenarioErrors, UavsTooClose) {
  const auto e = error_of("load: {mass: 1, shape: {type: sphere, size: [0.2, 0.2, 0.2]}}\n"
                          "uavs:\n  - {attach: [0.1, 0, 0]}\n  - {attach: [-0.1, 0, 0]}\n");
  EXPECT_EQ(e.key, "uavs[1]");
  EXPECT_NE(std::string(e.what()).find("closer than their arms allow"), std::string::npos);
}

TEST(ScenarioErrors, MissingFileAndSyntax) {
  try {
    load_file("/nonexistent/dir/none.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  const auto e = error_of("load: {mass: 1\nuavs: [\n");
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
  EXPECT_GE(e.line, 1);
}

TEST(ScenarioErrors, ContradictoryCableKeys) {
  EXPECT_EQ(error_of(with("cable: {model: rigid, stiffness: 100}\n")).key, "cable.stiffness");
  EXPECT_EQ(error_of(with("cable: {model: rope}\n")).key, "cable.mass");
  EXPECT_EQ(error_of(with("cable: {model: pulley}\n")).key, "cable.model");
  const auto e = error_of(with("cable: {model: rope, mass: 0.1, segments: 10, stiffness: 20000}\n"));
  EXPECT_EQ(e.key, "cable.stiffness");
  EXPECT_NE(std::string(e.what()).find("rope too stiff for the timestep"), std::string::npos);
}

TEST(ScenarioErrors, BadOverride) {
  EXPECT_EQ(error_of(kBase, {"uavs[7].mass=2"}).key, "uavs[7]");
  EXPECT_EQ(error_of(kBase, {"load.colour=2"}).key, "load.colour");
}

// the time the state-only rows are left free: read, kept by the resolved
// scenario, range-checked; a key of the NMPC's constraints, not of the limits
TEST(Scenario, NmpcStateFreeTime) {
  EXPECT_DOUBLE_EQ(load_string(kBase, "s.yaml").nmpc.constraints.state_free_time, 0.2);
  const Scenario s = load_string(with("nmpc:\n  constraints: {state_free_time: 0.35}\n"), "s.yaml");
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.state_free_time, 0.35);
  EXPECT_EQ(to_yaml(load_string(to_yaml(s), "resolved.yaml")), to_yaml(s));
  EXPECT_EQ(error_of(with("nmpc: {constraints: {state_free_time: -0.1}}\n")).key,
            "nmpc.constraints.state_free_time");
  EXPECT_EQ(error_of(with("limits: {state_free_time: 0.2}\n")).key, "limits.state_free_time");
}

// the bound on the step of the planned tension: off by default, read, kept by
// the resolved scenario, range-checked, planning only, and only with the
// tension constraint it bounds
TEST(Scenario, NmpcTensionRate) {
  EXPECT_FALSE(load_string(kBase, "s.yaml").nmpc.constraints.tension_rate_max.enabled);
  const Scenario s = load_string(with("nmpc:\n  constraints: {tension_rate_max: 250}\n"), "s.yaml");
  EXPECT_TRUE(s.nmpc.constraints.tension_rate_max.enabled);
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.tension_rate_max.value, 250);
  EXPECT_EQ(to_yaml(load_string(to_yaml(s), "resolved.yaml")), to_yaml(s));
  EXPECT_EQ(error_of(with("nmpc: {constraints: {tension_rate_max: 0}}\n")).key, "nmpc.constraints.tension_rate_max");
  EXPECT_EQ(error_of(with("limits: {tension_rate_max: 100}\n")).key, "limits.tension_rate_max");
  const ScenarioError e = error_of(with("nmpc: {constraints: {tension: false, tension_rate_max: 100}}\n"));
  EXPECT_EQ(e.key, "nmpc.constraints.tension_rate_max");
  EXPECT_NE(std::string(e.what()).find("needs the tension constraint"), std::string::npos) << e.what();
}

TEST(Scenario, NmpcReferenceInput) {
  EXPECT_EQ(load_string(with(""), "s.yaml").nmpc.reference_input, cablesim::scenario::ReferenceInput::node);
  const Scenario s = load_string(with("nmpc: {reference_input: interval}\n"), "s.yaml");
  EXPECT_EQ(s.nmpc.reference_input, cablesim::scenario::ReferenceInput::interval);
  // the resolved scenario keeps it
  EXPECT_EQ(load_string(to_yaml(s), "resolved.yaml").nmpc.reference_input, cablesim::scenario::ReferenceInput::interval);
  EXPECT_EQ(error_of(with("nmpc: {reference_input: nodes}\n")).key, "nmpc.reference_input");
  EXPECT_EQ(error_of(with("nmpc: {reference_input: 1}\n")).key, "nmpc.reference_input");
}

TEST(Scenario, NmpcSolverModesAndRealTimeSettings) {
  const Scenario s = load_string(with("nmpc:\n  solver: {mode: rti_qp, barrier_min: 1e-6, restart_step: 0.5, "
                                      "newton_steps: 2, restart_floor: 0.5}\n"),
                                 "s.yaml");
  const auto& o = s.nmpc.solver;
  EXPECT_EQ(o.mode, cablesim::scenario::SolverMode::rti_qp);
  EXPECT_DOUBLE_EQ(o.barrier_min, 1e-6);
  EXPECT_DOUBLE_EQ(o.restart_step, 0.5);
  EXPECT_EQ(o.newton_steps, 2);
  EXPECT_DOUBLE_EQ(o.restart_floor, 0.5);
  // the resolved scenario keeps them
  EXPECT_EQ(to_yaml(load_string(to_yaml(s), "resolved.yaml")), to_yaml(s));
  EXPECT_EQ(error_of(with("nmpc: {solver: {mode: qp}}\n")).key, "nmpc.solver.mode");
  EXPECT_EQ(error_of(with("nmpc: {solver: {barrier_min: 0}}\n")).key, "nmpc.solver.barrier_min");
  EXPECT_EQ(error_of(with("nmpc: {solver: {restart_step: 1.5}}\n")).key, "nmpc.solver.restart_step");
  EXPECT_EQ(error_of(with("nmpc: {solver: {newton_steps: 0}}\n")).key, "nmpc.solver.newton_steps");
  EXPECT_EQ(error_of(with("nmpc: {solver: {restart_floor: -1}}\n")).key, "nmpc.solver.restart_floor");
}
