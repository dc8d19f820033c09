// the disturbances and nmpc.model sections of the scenario: values, round trip,
// and every unsupported or contradictory disturbance rejected at load time.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/adapters.h"
#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;

namespace {

const char* kBase = R"(name: t
duration: 10.0
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  com_offset: [0.01, -0.02, 0]
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
)";

// every disturbance at once
const char* kAll = R"(disturbances:
  actuators:
    loss_of_effectiveness:
      - {uav: 1, rotors: [0, 2], effectiveness: 0.5, start: 2.0}
      - {uav: 3, rotors: [1], effectiveness: 0.8, start: 0}
    dropout:
      - {uav: 2, start: 4.0, duration: 0.25}
  aerodynamics:
    density: 1.2
    viscosity: 1.8e-5
    wind: [2, -1, 0]
    gusts:
      - {start: 1.0, duration: 2.0, amplitude: [0, 3, 0]}
    turbulence: {intensity: [1.0, 1.0, 0.5], length_scale: [30, 30, 5], airspeed: 5}
  sensing:
    delay: 0.004
    noise:
      load_p: {bias: [0.01, 0, 0], std: 0.005}
      load_q: {std: [0.01, 0.01, 0.02]}
      cable_s: {std: 0.01}
      uav_omega: {bias: 0.02}
  computation:
    skip_probability: 0.1
nmpc:
  model:
    load_mass_scale: 1.2
    load_inertia: [0.7, 0.7, 1.3]
    com_offset: [0, 0, 0.05]
    cable_length: [4.1, 4.0, 3.9, 4.0]
    attach: [[0.7, 0.7, 0], [-0.7, 0.7, 0], [-0.7, -0.7, 0], [0.7, -0.7, 0]]
)";

using cablesim::testing::error_of;

std::string with(const std::string& extra) { return std::string(kBase) + extra; }

// the error of one disturbances entry, with its message checked
ScenarioError rejected(const std::string& extra, const std::string& key, const std::string& message) {
  const ScenarioError e = error_of(with(extra));
  EXPECT_EQ(e.key, key) << e.what();
  EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  return e;
}

}  // namespace

TEST(DisturbanceScenario, OffByDefault) {
  const Scenario s = load_string(kBase, "s.yaml");
  EXPECT_FALSE(s.disturbances.any());
  EXPECT_FALSE(s.nmpc.model.any());
  // the NMPC's model is the truth
  EXPECT_DOUBLE_EQ(cablesim::sim::nmpc_params(s).model.load_mass, 4.0);
  EXPECT_NEAR(cablesim::sim::nmpc_params(s).model.attach[0].x(), 0.707 - 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(cablesim::sim::nmpc_params(s).model.cable_length[2], 4.0);
}

TEST(DisturbanceScenario, EveryDisturbanceLoadsAndRoundTrips) {
  const Scenario s = load_string(with(kAll), "s.yaml");
  const auto& d = s.disturbances;
  EXPECT_TRUE(d.any());
  ASSERT_EQ(d.actuators.loss_of_effectiveness.size(), 2u);
  EXPECT_EQ(d.actuators.loss_of_effectiveness[0].rotors, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(d.actuators.dropout[0].duration, 0.25);
  EXPECT_DOUBLE_EQ(d.aerodynamics.gusts[0].amplitude[1], 3);
  EXPECT_TRUE(d.aerodynamics.turbulence.enabled);
  EXPECT_DOUBLE_EQ(d.aerodynamics.turbulence.length_scale[2], 5);
  const auto& pnoise = d.sensing.noise[static_cast<int>(MeasuredState::load_p)];
  EXPECT_DOUBLE_EQ(pnoise.sigma[1], 0.005);  // a number is every component
  EXPECT_DOUBLE_EQ(pnoise.bias[0], 0.01);
  EXPECT_DOUBLE_EQ(d.sensing.noise[static_cast<int>(MeasuredState::uav_omega)].bias[2], 0.02);
  EXPECT_FALSE(d.sensing.noise[static_cast<int>(MeasuredState::uav_p)].any());
  EXPECT_DOUBLE_EQ(d.computation.skip_probability, 0.1);
  // the NMPC's nominal model: overrides and scale factors over the truth
  const auto m = cablesim::sim::nmpc_params(s).model;
  EXPECT_DOUBLE_EQ(m.load_mass, 4.8);
  EXPECT_DOUBLE_EQ(m.load_inertia(2, 2), 1.3);
  EXPECT_DOUBLE_EQ(m.cable_length[0], 4.1);
  EXPECT_DOUBLE_EQ(m.cable_length[2], 3.9);
  // rho_i = nominal attach - nominal CoM
  EXPECT_NEAR(m.attach[1].x(), -0.7, 1e-15);
  EXPECT_NEAR(m.attach[1].z(), -0.05, 1e-15);
  EXPECT_DOUBLE_EQ(cablesim::sim::nominal_geometry(s).com_offset[2], 0.05);
  EXPECT_DOUBLE_EQ(cablesim::sim::nominal_geometry(s).attach[3][0], 0.7);
  // the truth is untouched
  EXPECT_DOUBLE_EQ(s.load.mass, 4.0);
  EXPECT_DOUBLE_EQ(s.load.com_offset[1], -0.02);
  // the resolved scenario loads again to the same scenario
  const std::string y = to_yaml(s);
  const Scenario again = load_string(y, "resolved.yaml");
  EXPECT_EQ(to_yaml(again), y);
  EXPECT_DOUBLE_EQ(cablesim::sim::nmpc_params(again).model.load_mass, 4.8);
  EXPECT_EQ(again.disturbances.actuators.loss_of_effectiveness[1].uav, 3);
  // and the defaults round-trip too
  const Scenario plain = load_string(kBase, "s.yaml");
  EXPECT_EQ(to_yaml(load_string(to_yaml(plain), "r.yaml")), to_yaml(plain));
}

TEST(DisturbanceScenario, ScaleFactorsFollowTheTruth) {
  const Scenario s = load_string(with("nmpc: {model: {cable_length_scale: 1.05, load_inertia_scale: 2}}\n"), "s.yaml",
                                 {"uavs[1].cable_length=3"});
  EXPECT_NEAR(cablesim::sim::nmpc_params(s).model.cable_length[1], 3.15, 1e-12);
  EXPECT_NEAR(cablesim::sim::nmpc_params(s).model.cable_length[0], 4.2, 1e-12);
  EXPECT_NEAR(cablesim::sim::nmpc_params(s).model.load_inertia(0, 0), 2 * s.load.inertia[0], 1e-12);
  // the resolved file keeps the factor, not the value
  EXPECT_NE(to_yaml(s).find("cable_length_scale: 1.05"), std::string::npos);
}

TEST(DisturbanceScenarioErrors, Indices) {
  rejected("disturbances: {actuators: {dropout: [{uav: 4, start: 1, duration: 1}]}}\n",
           "disturbances.actuators.dropout[0].uav", "UAV 4 does not exist (0 to 3)");
  rejected("disturbances: {actuators: {loss_of_effectiveness: [{uav: 0, rotors: [1, 4], effectiveness: 0.5, start: 1}]}}\n",
           "disturbances.actuators.loss_of_effectiveness[0].rotors[1]", "rotor 4 does not exist (0 to 3)");
  rejected("disturbances: {actuators: {loss_of_effectiveness: [{uav: 0, rotors: [1, 1], effectiveness: 0.5, start: 1}]}}\n",
           "disturbances.actuators.loss_of_effectiveness[0].rotors[1]", "listed twice");
  rejected("disturbances: {actuators: {loss_of_effectiveness: [{uav: 0, rotors: [2], effectiveness: 0.5, start: 1},"
           " {uav: 0, rotors: [2], effectiveness: 0.5, start: 3}]}}\n",
           "disturbances.actuators.loss_of_effectiveness[1].rotors[0]", "already has a loss of effectiveness");
  rejected("disturbances: {actuators: {loss_of_effectiveness: [{uav: 0, rotors: [], effectiveness: 0.5, start: 1}]}}\n",
           "disturbances.actuators.loss_of_effectiveness[0].rotors", "non-empty list");
  rejected("disturbances: {actuators: {loss_of_effectiveness: [{uav: -1, rotors: [0], effectiveness: 0.5, start: 1}]}}\n",
           "disturbances.actuators.loss_of_effectiveness[0].uav", "does not exist");
  rejected("disturbances: {actuators: {loss_of_effectiveness: [{uav: 0, rotors: [0], effectiveness: 1.5, start: 1}]}}\n",
           "disturbances.actuators.loss_of_effectiveness[0].effectiveness", "out of range");
  rejected("disturbances: {actuators: {dropout: [{uav: 1, duration: 1}]}}\n",
           "disturbances.actuators.dropout[0].start", "required key is missing");
}

TEST(DisturbanceScenarioErrors, Times) {
  rejected("disturbances: {actuators: {dropout: [{uav: 1, start: 1, duration: -0.5}]}}\n",
           "disturbances.actuators.dropout[0].duration", "out of range");
  rejected("disturbances: {actuators: {dropout: [{uav: 1, start: 1, duration: 0.0001}]}}\n",
           "disturbances.actuators.dropout[0].duration", "shorter than one physics timestep");
  rejected("disturbances: {actuators: {dropout: [{uav: 1, start: -1, duration: 1}]}}\n",
           "disturbances.actuators.dropout[0].start", "out of range");
  rejected("disturbances: {actuators: {dropout: [{uav: 1, start: 12, duration: 1}]}}\n",
           "disturbances.actuators.dropout[0].start", "not before the end of the run");
  // a gust longer than allowed: beyond the run, or beyond 60 s
  rejected("disturbances: {aerodynamics: {density: 1.2, gusts: [{start: 9, duration: 2, amplitude: [1, 0, 0]}]}}\n",
           "disturbances.aerodynamics.gusts[0].duration", "after the end of the run");
  rejected("disturbances: {aerodynamics: {density: 1.2, gusts: [{start: 1, duration: 61, amplitude: [1, 0, 0]}]}}\n",
           "disturbances.aerodynamics.gusts[0].duration", "out of range");
  rejected("disturbances: {aerodynamics: {density: 1.2, gusts: [{start: 1, duration: 0.001, amplitude: [1, 0, 0]}]}}\n",
           "disturbances.aerodynamics.gusts[0].duration", "two physics timesteps");
  rejected("disturbances: {sensing: {delay: -0.01}}\n", "disturbances.sensing.delay", "out of range");
  rejected("disturbances: {sensing: {delay: 0.0004}}\n", "disturbances.sensing.delay", "round to no delay");
}

TEST(DisturbanceScenarioErrors, WindNeedsAMedium) {
  const auto e = rejected("disturbances:\n  aerodynamics: {wind: [3, 0, 0]}\n", "disturbances.aerodynamics.wind",
                          "wind acts only through the fluid forces");
  EXPECT_EQ(e.line, 13);
  rejected("disturbances: {aerodynamics: {gusts: [{start: 1, duration: 1, amplitude: [1, 0, 0]}]}}\n",
           "disturbances.aerodynamics.gusts", "set density");
  rejected("disturbances: {aerodynamics: {turbulence: {intensity: 1, length_scale: 10, airspeed: 5}}}\n",
           "disturbances.aerodynamics.turbulence", "set density");
  // viscosity alone carries the wind too
  EXPECT_NO_THROW(load_string(with("disturbances: {aerodynamics: {viscosity: 1e-5, wind: [3, 0, 0]}}\n"), "s.yaml"));
}

TEST(DisturbanceScenarioErrors, GustsAndTurbulence) {
  rejected("disturbances: {aerodynamics: {density: 1.2, gusts: [{start: 1, duration: 1, amplitude: [0, 0, 0]}]}}\n",
           "disturbances.aerodynamics.gusts[0].amplitude", "zero amplitude");
  rejected("disturbances: {aerodynamics: {density: 1.2, gusts: [{start: 1, duration: 1}]}}\n",
           "disturbances.aerodynamics.gusts[0].amplitude", "required key is missing");
  rejected("disturbances: {aerodynamics: {density: 1.2, turbulence: {intensity: 1, length_scale: 10}}}\n",
           "disturbances.aerodynamics.turbulence.airspeed", "required key is missing");
  rejected("disturbances: {aerodynamics: {density: 1.2, turbulence: {intensity: 0, length_scale: 10, airspeed: 5}}}\n",
           "disturbances.aerodynamics.turbulence.intensity", "all zero");
  rejected("disturbances: {aerodynamics: {density: 1.2, turbulence: {intensity: 1, length_scale: 0.1, airspeed: 200}}}\n",
           "disturbances.aerodynamics.turbulence.length_scale", "shorter than the physics timestep");
  rejected("disturbances: {aerodynamics: {density: 1.2, turbulence: {intensity: 1, length_scale: 1, airspeed: 5, "
           "seed: 3}}}\n",
           "disturbances.aerodynamics.turbulence.seed", "unknown key");
}

TEST(DisturbanceScenarioErrors, Sensing) {
  rejected("disturbances: {sensing: {noise: {load_a: {std: 0.1}}}}\n", "disturbances.sensing.noise.load_a",
           "no such measured state (load_p, load_v");
  rejected("disturbances: {sensing: {noise: {load_p: {std: -0.1}}}}\n", "disturbances.sensing.noise.load_p.std",
           "out of range");
  rejected("disturbances: {sensing: {noise: {load_q: {std: 4}}}}\n", "disturbances.sensing.noise.load_q.std",
           "out of range");
  rejected("disturbances: {sensing: {noise: {cable_s: {bias: [0, 0.6, 0]}}}}\n",
           "disturbances.sensing.noise.cable_s.bias[1]", "out of range [-0.5, 0.5]");
  rejected("disturbances: {sensing: {noise: {uav_v: {std: [0.1, 0.1]}}}}\n", "disturbances.sensing.noise.uav_v.std",
           "expected a list of 3 numbers");
  rejected("disturbances: {sensing: {noise: {uav_v: {sigma: 0.1}}}}\n", "disturbances.sensing.noise.uav_v.sigma",
           "unknown key");
  rejected("disturbances: {sensors: {}}\n", "disturbances.sensors", "unknown key");
}

TEST(DisturbanceScenarioErrors, NothingForTheHoverController) {
  rejected("controller: hover\ndisturbances: {sensing: {delay: 0.01}}\n", "disturbances.sensing",
           "hover controller measures nothing");
  rejected("controller: hover\ndisturbances: {computation: {skip_probability: 0.2}}\n",
           "disturbances.computation.skip_probability", "no NMPC updates");
  rejected("controller: hover\nnmpc: {model: {load_mass: 3}}\n", "nmpc.model", "no NMPC model");
  // actuators and aerodynamics act on the truth: fine with hover
  EXPECT_NO_THROW(load_string(with("controller: hover\ndisturbances: {actuators: {dropout: [{uav: 0, start: 1, "
                                   "duration: 1}]}, aerodynamics: {density: 1.2}}\n"),
                              "s.yaml"));
}

TEST(DisturbanceScenarioErrors, Computation) {
  rejected("disturbances: {computation: {skip_probability: 1}}\n", "disturbances.computation.skip_probability",
           "out of range [0, 1)");
  rejected("disturbances: {computation: {skip_probability: -0.1}}\n", "disturbances.computation.skip_probability",
           "out of range");
}

TEST(DisturbanceScenarioErrors, ModelMismatch) {
  rejected("nmpc: {model: {load_mass: 3, load_mass_scale: 1.1}}\n", "nmpc.model.load_mass_scale", "not both");
  rejected("nmpc: {model: {cable_length: [4, 4, 4]}}\n", "nmpc.model.cable_length", "expected a list of 4 numbers");
  rejected("nmpc: {model: {attach: [[0, 0, 0]]}}\n", "nmpc.model.attach", "one entry per UAV (4)");
  rejected("nmpc: {model: {load_inertia: [1, 1, 3]}}\n", "nmpc.model.load_inertia", "triangle inequality");
  rejected("nmpc: {model: {cable_length_scale: 3}}\n", "nmpc.model.cable_length_scale", "out of range");
  rejected("nmpc: {model: {uav_mass: 3}}\n", "nmpc.model.uav_mass", "unknown key");
  // the same through --set
  const auto e = error_of(kBase, {"nmpc.model.load_mass=-1"});
  EXPECT_EQ(e.key, "nmpc.model.load_mass");
  EXPECT_NE(e.file.find("--set nmpc.model.load_mass=-1"), std::string::npos);
}
