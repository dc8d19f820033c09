// the controller key: a word or {type: WORD, ...} with the geometric
// controller's settings, strictly read, written so that it loads again.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;
using cablesim::testing::error_of;

namespace {

const char* kBase = R"(name: t
duration: 1.0
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
)";

std::string with(const std::string& extra) { return std::string(kBase) + extra; }

}  // namespace

TEST(ControllerKey, WordsKeepTheirMeaning) {
  EXPECT_EQ(load_string(kBase, "s.yaml").controller, ControllerKind::nmpc);
  EXPECT_EQ(load_string(with("controller: nmpc\n"), "s.yaml").controller, ControllerKind::nmpc);
  EXPECT_EQ(load_string(with("controller: hover\n"), "s.yaml").controller, ControllerKind::hover);
  const Scenario g = load_string(with("controller: geometric\n"), "s.yaml");
  EXPECT_EQ(g.controller, ControllerKind::geometric);
  EXPECT_EQ(g.geometric.rate, GeometricSpec{}.rate);
}

TEST(ControllerKey, MapCarriesTheSettings) {
  const Scenario s = load_string(
      with("controller: {type: geometric, rate: 250, tension_floor: 3, gains: {position_frequency: 2}}\n"), "s.yaml");
  EXPECT_EQ(s.controller, ControllerKind::geometric);
  EXPECT_EQ(s.geometric.rate, 250);
  EXPECT_EQ(s.geometric.tension_floor, 3);
  EXPECT_EQ(s.geometric.gains.position_frequency, 2);
  EXPECT_EQ(s.geometric.gains.attitude_frequency, GeometricGainsSpec{}.attitude_frequency);
  EXPECT_EQ(load_string(with("controller: {type: hover}\n"), "s.yaml").controller, ControllerKind::hover);
}

TEST(ControllerKey, RefusalsNameTheKeyPath) {
  auto e = error_of(with("controller: pid\n"));
  EXPECT_EQ(e.key, "controller");
  EXPECT_EQ(e.line, 7);
  e = error_of(with("controller: {rate: 100}\n"));
  EXPECT_EQ(e.key, "controller.type");
  e = error_of(with("controller: {type: nmpc, rate: 100}\n"));
  EXPECT_EQ(e.key, "controller.rate");
  e = error_of(with("controller:\n  type: geometric\n  tension_floor: 0\n"));
  EXPECT_EQ(e.key, "controller.tension_floor");
  EXPECT_EQ(e.line, 9);
  e = error_of(with("controller: {type: geometric, gains: {kp: 3}}\n"));
  EXPECT_EQ(e.key, "controller.gains.kp");
  e = error_of(kBase, {"controller.rate=5"});
  EXPECT_NE(std::string(e.what()).find("controller"), std::string::npos);
}

TEST(ControllerKey, WrittenScenarioLoadsAgain) {
  for (const char* c : {"controller: hover\n", "controller: {type: geometric, rate: 80, gains: {attitude_damping: 0.7}}\n"}) {
    const Scenario s = load_string(with(c), "s.yaml");
    const std::string yaml = to_yaml(s);
    const Scenario again = load_string(yaml, "again.yaml");
    EXPECT_EQ(again.controller, s.controller) << c;
    EXPECT_EQ(again.geometric.rate, s.geometric.rate) << c;
    EXPECT_EQ(again.geometric.gains.attitude_damping, s.geometric.gains.attitude_damping) << c;
    EXPECT_EQ(to_yaml(again), yaml) << c;
  }
}

TEST(ControllerKey, PythonControllerTakesItsModuleClassAndSettings) {
  const Scenario s = load_string(
      with("controller: {type: python, module: pkg.pd, class: Pd, path: ctl, rate: 50, mode: attitude, delay: 0.01, "
           "preview: 5, preview_dt: 0.2}\n"),
      "/some/where/s.yaml");
  EXPECT_EQ(s.controller, ControllerKind::python);
  EXPECT_EQ(s.python.module, "pkg.pd");
  EXPECT_EQ(s.python.class_name, "Pd");
  EXPECT_EQ(s.python.path, "/some/where/ctl");  // relative to the scenario file
  EXPECT_EQ(s.python.rate, 50);
  EXPECT_EQ(s.python.mode, CommandKind::attitude);
  EXPECT_EQ(s.python.delay, 0.01);
  EXPECT_EQ(s.python.preview, 5);
  EXPECT_EQ(s.python.preview_dt, 0.2);
  // the default folder is the scenario file's
  EXPECT_EQ(load_string(with("controller: {type: python, module: m, class: C}\n"), "/a/b/s.yaml").python.path, "/a/b");
  // written with its absolute folder, it loads again as it was
  const std::string yaml = to_yaml(s);
  const Scenario again = load_string(yaml, "/elsewhere/again.yaml");
  EXPECT_EQ(again.python.path, "/some/where/ctl");
  EXPECT_EQ(to_yaml(again), yaml);
}

TEST(ControllerKey, PythonControllerRefusals) {
  // a word alone names no class
  EXPECT_EQ(error_of(with("controller: python\n")).key, "controller");
  EXPECT_EQ(error_of(with("controller: {type: python, class: C}\n")).key, "controller.module");
  EXPECT_EQ(error_of(with("controller: {type: python, module: m}\n")).key, "controller.class");
  EXPECT_EQ(error_of(with("controller: {type: python, module: a..b, class: C}\n")).key, "controller.module");
  EXPECT_EQ(error_of(with("controller: {type: python, module: m, class: 1C}\n")).key, "controller.class");
  EXPECT_EQ(error_of(with("controller: {type: python, module: m, class: C, mode: rates}\n")).key, "controller.mode");
  EXPECT_EQ(error_of(with("controller: {type: python, module: m, class: C, preview: 0}\n")).key,
            "controller.preview");
  EXPECT_EQ(error_of(with("controller: {type: python, module: m, class: C, tension_floor: 3}\n")).key,
            "controller.tension_floor");
}
