// a run's own scenario.yaml reproduces the run: the numbers of the resolved
// scenario are written so that they read back to the same doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

sim::RunResult run_into(const scenario::Scenario& s, const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  return sim::run_scenario(s, o);
}

}  // namespace

TEST(Replay, TheRunsScenarioYamlGivesTheSameLog) {
  // a tilted start and goal, whose quaternions have digits to spare
  scenario::Scenario s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                             {"duration=0.3", "video.enabled=false"});
  const std::filesystem::path base = std::filesystem::path(::testing::TempDir()) / "replay";
  ASSERT_EQ(run_into(s, base / "first").status, sim::RunStatus::ok);
  const scenario::Scenario again = scenario::load_file((base / "first" / "scenario.yaml").string());
  EXPECT_EQ(scenario::to_yaml(again), scenario::to_yaml(s));
  ASSERT_EQ(run_into(again, base / "again").status, sim::RunStatus::ok);
  const std::string a = cablesim::testing::slurp(base / "first" / "log.csv"), b = cablesim::testing::slurp(base / "again" / "log.csv");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the replay's log.csv differs";
}

TEST(Replay, NumbersReadBackExactly) {
  scenario::Scenario s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  s.load.mass = 0.1 + 0.2;  // 0.30000000000000004
  // a unit quaternion to rounding whose components need 17 digits
  const double n = std::sqrt(1.0 + 1.0 / 9.0 + 0.04);
  s.reference.waypoints[0].quaternion = {1.0 / n, 1.0 / 3.0 / n, 0.2 / n, 0.0};
  const scenario::Scenario back = scenario::load_string(scenario::to_yaml(s), "resolved.yaml");
  EXPECT_EQ(back.load.mass, s.load.mass);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(back.reference.waypoints[0].quaternion[k], s.reference.waypoints[0].quaternion[k]);
}
