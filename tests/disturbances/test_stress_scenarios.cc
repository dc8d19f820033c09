// the shipped stress scenarios: each loads, is named after its file, and is
// the paper's manoeuvre with something changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "scenarios/scenario.h"

using namespace cablesim;

TEST(StressScenarios, EveryFileLoadsAndDiffersFromThePaper) {
  const std::filesystem::path dir = std::filesystem::path(CABLESIM_SOURCE_DIR) / "scenarios" / "stress";
  scenario::Scenario paper = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  std::set<std::string> names;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".yaml") continue;
    SCOPED_TRACE(f.path().filename().string());
    scenario::Scenario s;
    ASSERT_NO_THROW(s = scenario::load_file(f.path().string()));
    const std::string stem = f.path().stem().string();
    EXPECT_EQ(s.name, "stress_" + stem);
    names.insert(stem);
    paper.name = s.name;
    EXPECT_NE(scenario::to_yaml(s), scenario::to_yaml(paper));
    EXPECT_EQ(s.reference.waypoints.back().position, paper.reference.waypoints.back().position);
  }
  // one per effect of the catalogue (docs/scenario.md, "Disturbances")
  for (const char* n : {"elastic_cable", "rope_cable", "cable_length_error", "motor_lag", "rotor_saturation",
                        "rotor_loss", "thrust_dropout", "fluid_drag", "wind", "gust", "turbulence",
                        "load_mass_error", "load_inertia_error", "com_error", "attach_error", "sensor_noise",
                        "sensor_bias", "measurement_delay", "nmpc_delay", "skipped_updates"}) {
    EXPECT_TRUE(names.count(n)) << n;
  }
}
