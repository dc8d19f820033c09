// runs with a motor lag on some UAVs only (uavs[i].rotor_time_constant): they
// run to the end, the log keeps its columns in UAV order, and each UAV's
// logged rotor forces follow its own motor: the lagged ones the first-order
// step response to the hover command, the ideal ones the command at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

const std::string kScenarios = std::string(CABLESIM_SOURCE_DIR) + "/scenarios/";

using cablesim::testing::slurp;

using cablesim::testing::Csv;
using cablesim::testing::read_csv;

// runs s into a fresh directory under the temporary one; the run ends ok and
// writes its summary
std::filesystem::path run_ok(const scenario::Scenario& s, const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  sim::RunResult r;
  EXPECT_NO_THROW(r = sim::run_scenario(s, o));
  EXPECT_EQ(r.status, sim::RunStatus::ok) << r.reason;
  EXPECT_NE(slurp(dir / "summary.json").find("\"status\": \"ok\""), std::string::npos);
  return dir;
}

// the hover run's rotor forces: UAV i's four rotors at its hover command
// f = hover_thrusts[i] / 4, through the lag tau (s) of its scenario:
// f (1 - exp(-t / tau)), or f from t = 0 when tau = 0
void expect_step_responses(const scenario::Scenario& s, const std::filesystem::path& dir) {
  const Csv c = read_csv(dir / "log.csv");
  ASSERT_GT(c.rows.size(), 10u);
  const std::vector<double> thrust = scenario::hover_thrusts(s);
  const int t = c.col("t");
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const double tau = s.uavs[i].rotor_time_constant, f = thrust[i] / 4;
    double worst = 0;
    for (int k = 0; k < 4; ++k) {
      const int r = c.col("uav" + std::to_string(i) + "_rotor" + std::to_string(k));
      for (const auto& row : c.rows) {
        const double want = tau > 0 ? f * (1 - std::exp(-row[t] / tau)) : f;
        worst = std::max(worst, std::abs(row[r] - want));
        EXPECT_NEAR(row[r], want, 1e-6 * f) << "uav " << i << " rotor " << k << " t " << row[t];
      }
    }
    std::printf("uav %zu (tau %.3f s): largest deviation from the step response %.2e N of %.4f N\n", i, tau, worst, f);
  }
}

// the log's header of the same scenario without any lag
std::string header_of(const std::filesystem::path& dir) {
  const std::string log = slurp(dir / "log.csv");
  return log.substr(0, log.find('\n'));
}

}  // namespace

TEST(RunnerLag, LagOnTheFirstUavOnlyFollowsItsStepResponse) {
  const std::vector<std::string> base = {"duration=0.5", "controller=hover", "video.enabled=false"};
  auto set = base;
  set.push_back("uavs[0].rotor_time_constant=0.02");
  const auto s = scenario::load_file(kScenarios + "paper_4uav.yaml", set);
  const auto dir = run_ok(s, "cablesim_test_runner_lag_first");
  expect_step_responses(s, dir);
  // the columns as without the lag: by UAV and rotor
  const auto ideal = run_ok(scenario::load_file(kScenarios + "paper_4uav.yaml", base), "cablesim_test_runner_lag_none");
  EXPECT_EQ(header_of(dir), header_of(ideal));
}

TEST(RunnerLag, LagOnAllButTheLastUavFollowsItsStepResponse) {
  const auto s = scenario::load_file(kScenarios + "stress/motor_lag.yaml",
                                     {"duration=0.5", "controller=hover", "video.enabled=false",
                                      "uavs[3].rotor_time_constant=0"});
  expect_step_responses(s, run_ok(s, "cablesim_test_runner_lag_all_but_last"));
}

// the reported runs, in the closed loop
TEST(RunnerLag, TheNmpcFliesWithALagOnSomeUavsOnly) {
  run_ok(scenario::load_file(kScenarios + "paper_4uav.yaml",
                             {"duration=0.5", "video.enabled=false", "uavs[0].rotor_time_constant=0.02"}),
         "cablesim_test_runner_lag_nmpc_first");
  run_ok(scenario::load_file(kScenarios + "stress/motor_lag.yaml",
                             {"duration=0.5", "video.enabled=false", "uavs[3].rotor_time_constant=0"}),
         "cablesim_test_runner_lag_nmpc_all_but_last");
}
