#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

using cablesim::testing::slurp;

// a run of s into a fresh directory (name, under the temporary directory)
struct Ran {
  sim::RunResult result;
  std::filesystem::path dir;
};
Ran run_in(const scenario::Scenario& s, const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  return {sim::run_scenario(s, o), dir};
}

}  // namespace

TEST(Runner, WritesEveryOutputAndIsDeterministic) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                     {"duration=0.5"});
  const auto base = std::filesystem::temp_directory_path() / "cablesim_test_runner";
  std::filesystem::remove_all(base);
  sim::RunOptions a, b;
  a.out_dir = (base / "a").string();
  b.out_dir = (base / "b").string();
  // b's memory in huge pages (as cablesim run): the same results
  b.huge_pages = true;
  const auto ra = sim::run_scenario(s, a);
  const auto rb = sim::run_scenario(s, b);
  EXPECT_EQ(ra.status, sim::RunStatus::ok);
  EXPECT_EQ(rb.status, sim::RunStatus::ok);
  for (const char* f : {"scenario.yaml", "model.xml", "log.csv", "qpos.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(base / "a" / f)) << f;
  }
  const std::string log = slurp(base / "a" / "log.csv");
  EXPECT_EQ(log, slurp(base / "b" / "log.csv"));
  EXPECT_EQ(slurp(base / "a" / "qpos.csv"), slurp(base / "b" / "qpos.csv"));
  // 0.5 s at 100 rows per second, plus the header and the row at t = 0
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 52);
  // every row of log.csv has the header's columns
  std::istringstream lines(log);
  std::string header, line;
  std::getline(lines, header);
  const long commas = std::count(header.begin(), header.end(), ',');
  EXPECT_GT(commas, 100);
  while (std::getline(lines, line)) ASSERT_EQ(std::count(line.begin(), line.end(), ','), commas) << line;
  // summary.json is the returned summary
  EXPECT_EQ(slurp(base / "a" / "summary.json"), sim::summary_json(ra));
  EXPECT_EQ(slurp(base / "b" / "summary.json"), sim::summary_json(rb));
  EXPECT_FALSE(ra.huge_pages);
  EXPECT_TRUE(rb.huge_pages);
  EXPECT_NE(sim::summary_json(ra).find("\"huge_pages\": \"off\""), std::string::npos);
  EXPECT_EQ(sim::summary_json(rb).find("\"huge_pages\": \"off\""), std::string::npos);
  EXPECT_NEAR(ra.simulated_time, 0.5, 1e-9);
  EXPECT_EQ(ra.tracking.position_error_m.final, rb.tracking.position_error_m.final);
  EXPECT_FALSE(ra.disturbances.has_value());
  // one solve per control period, at t = 0 and at the end too, all of them successful
  EXPECT_EQ(ra.nmpc_solves, 51);
  EXPECT_EQ(ra.nmpc_failures, 0);
  // the resolved scenario loads back
  EXPECT_NO_THROW(scenario::load_file((base / "a" / "scenario.yaml").string()));
}

// an NMPC that never succeeds (one interior-point iteration cannot solve
// the first QP) still flies on its fallbacks, and the result counts every
// failed solve
TEST(Runner, CountsTheSolvesTheNmpcDidNotSucceedIn) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                     {"duration=0.2", "nmpc.solver.qp_max_iterations=1", "video.enabled=false"});
  const auto [r, dir] = run_in(s, "cablesim_test_runner_failures");
  EXPECT_EQ(r.status, sim::RunStatus::ok);
  EXPECT_EQ(r.nmpc_solves, 21);
  EXPECT_EQ(r.nmpc_failures, 21);
  EXPECT_EQ(r.nmpc.status_counts[static_cast<int>(nmpc::SolveStatus::qp_failure)], 21);
  EXPECT_NE(sim::summary_json(r).find("\"qp_failure\": 21"), std::string::npos);
}

// with solver.restart_floor the restarts start warm; in this flight (the
// NMPC believes the wrong load inertia) the warm restart at 0.68 s does not
// converge in qp_max_iterations, and the same QP solved once more from a
// cold start does: no solve fails (a step of more than qp_max_iterations
// Newton systems is the trace of that second try)
TEST(Runner, AWarmRestartThatFailsIsSolvedAgainFromAColdStart) {
  const auto s = scenario::load_file(
      std::string(CABLESIM_SOURCE_DIR) + "/scenarios/stress/load_inertia_error.yaml",
      {"duration=1.5", "nmpc.solver.restart_floor=0.1", "video.enabled=false"});
  const auto [r, dir] = run_in(s, "cablesim_test_runner_warm_restart");
  ASSERT_EQ(r.status, sim::RunStatus::ok);
  EXPECT_EQ(r.nmpc_failures, 0);
  // the largest qp_iterations of nmpc.csv (its sixth column)
  std::istringstream csv(slurp(dir / "nmpc.csv"));
  std::string line;
  std::getline(csv, line);
  long most = 0;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int c = 0; c < 6; ++c) std::getline(row, cell, ',');
    most = std::max(most, std::stol(cell));
  }
  EXPECT_GT(most, s.nmpc.solver.qp_max_iterations);
}

// with an NMPC delay the UAVs hover until the first plan takes effect:
// elastic cables (pre-stretched) stay taut from t = 0 (without the hover
// hold the UAVs fall for the delay and every cable goes slack)
TEST(Runner, TeamHoversUntilTheFirstPlanTakesEffect) {
  const auto s = scenario::load_file(
      std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
      {"duration=0.3", "nmpc.delay=0.03", "cable.model=elastic", "cable.stiffness=20000",
       "video.enabled=false"});
  const auto [r, dir] = run_in(s, "cablesim_test_runner_delay");
  ASSERT_EQ(r.status, sim::RunStatus::ok);
  EXPECT_EQ(r.constraints.slack_events, 0);
  EXPECT_EQ(r.constraints.slack_time_s, 0);
}

// the summary's timing covers every step of the controller that flies, not
// only the NMPC's: the geometric controller at 100 Hz, its CPU time measured
TEST(Runner, TimingCountsEveryControllersSteps) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                     {"duration=0.5", "controller={type: geometric, rate: 100}",
                                      "timing.mode=measured", "video.enabled=false"});
  const auto [r, dir] = run_in(s, ("cablesim_test_runner_timing_" + std::to_string(getpid())).c_str());
  std::filesystem::remove_all(dir);
  ASSERT_EQ(r.status, sim::RunStatus::ok);
  ASSERT_TRUE(r.timing.has_value());
  EXPECT_EQ(r.timing->steps, 51);  // at t = 0 and every 10 ms to 0.5 s
  EXPECT_GT(r.timing->cpu_ms.median, 0.0);
  EXPECT_GT(r.timing->compute_ms.max, 0.0);
  EXPECT_EQ(r.controller.steps, r.timing->steps);
}

TEST(Runner, InterruptKeepsTheLogReadable) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "cablesim_test_interrupt";
  std::filesystem::remove_all(dir);
  std::atomic<bool> stop{true};
  sim::RunOptions o;
  o.out_dir = dir.string();
  o.stop = &stop;
  const auto r = sim::run_scenario(s, o);
  EXPECT_EQ(r.status, sim::RunStatus::interrupted);
  const std::string log = slurp(dir / "log.csv");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2);  // header and the first row, complete
  EXPECT_EQ(r.reason, "interrupted at t = 0.000000 s");
  EXPECT_EQ(slurp(dir / "summary.json"), sim::summary_json(r));
  EXPECT_NE(sim::summary_json(r).find("\"status\": \"interrupted\""), std::string::npos);
}
