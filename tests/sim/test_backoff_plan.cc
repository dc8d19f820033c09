// nmpc.backoff against the bounds it stands for, written out in
// nmpc.constraints: the same NMPC parameters, and the same log bytes on a
// short closed loop (integration test, a few seconds).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "scenarios/scenario.h"
#include "sim/adapters.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

// the paper's team starting a move to [1, 0, 0.5] m; values exact in binary
const char* kBase = R"(name: t
duration: 0.4
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  inertia: [0.68, 0.68, 1.33]
uav: {rotor_max_thrust: 12.0}
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
reference: {position: [1, 0, 0.5], quaternion: [1, 0, 0, 0], tension: 9.8}
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.25, sigma_max: -10, min_distance: 1.0}
log: {rate: 200}
video: {enabled: false}
)";

const char* kBackoff = "nmpc:\n  backoff: {tension: 2, thrust: 1, s_z: 0.125, sigma: 0.5, distance: 0.25}\n";
const char* kEdited =
    "nmpc:\n  constraints: {tension: [7, 38], thrust: [3, 39], s_z_max: -0.375, sigma_max: -10.5, "
    "min_distance: 1.25}\n";

scenario::Scenario load(const std::string& yaml) {
  scenario::Scenario s = scenario::load_string(yaml, "s.yaml");
  sim::check(s);
  return s;
}

std::string log_of(const scenario::Scenario& s, const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cablesim_test_backoff_plan_" + std::to_string(getpid()) + "_" + tag);
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  EXPECT_EQ(sim::run_scenario(s, o).status, sim::RunStatus::ok);
  const std::string log = cablesim::testing::slurp(dir / "log.csv");
  std::filesystem::remove_all(dir);
  return log;
}

}  // namespace

TEST(BackoffPlan, TheNmpcGetsTheBoundsTheBackoffsStandFor) {
  const nmpc::ConstraintParams a =
      sim::nmpc_params(load(std::string(kBase) + kBackoff)).constraints;
  const nmpc::ConstraintParams b = sim::nmpc_params(load(std::string(kBase) + kEdited)).constraints;
  EXPECT_EQ(a.tension.min, b.tension.min);
  EXPECT_EQ(a.tension.max, b.tension.max);
  EXPECT_EQ(a.thrust.min, b.thrust.min);
  EXPECT_EQ(a.thrust.max, b.thrust.max);
  EXPECT_EQ(a.cable_z.s_z_max, b.cable_z.s_z_max);
  EXPECT_EQ(a.sigma.sigma_max, b.sigma.sigma_max);
  EXPECT_EQ(a.distance.min_distance, b.distance.min_distance);
  EXPECT_EQ(a.tension.min, 7);
  EXPECT_EQ(a.distance.min_distance, 1.25);
}

TEST(BackoffPlan, AShortClosedLoopWritesTheSameLog) {
  const std::string a = log_of(load(std::string(kBase) + kBackoff), "backoff");
  const std::string b = log_of(load(std::string(kBase) + kEdited), "edited");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the back-off form and the edited bounds flew differently";
  // and the back-offs matter: without them the log differs
  EXPECT_FALSE(a == log_of(load(kBase), "none"));
}
