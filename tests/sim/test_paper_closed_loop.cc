// the paper's 4-UAV manoeuvre in closed loop (NMPC, inner loops, MuJoCo
// truth): tracking and the truth's constraint figures of summary.json.
// integration test (about a minute of wall time).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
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

class PaperClosedLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // the whole manoeuvre: the late-time stability of the final pose is part of the test
    const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                       {"video.enabled=false"});
    // one folder per process: ctest runs every test of this suite in its own process, in parallel
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cablesim_test_paper_closed_loop_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    sim::RunOptions o;
    o.out_dir = dir.string();
    result_ = new sim::RunResult(sim::run_scenario(s, o));
    summary_ = new std::string(slurp(dir / "summary.json"));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete summary_;
  }
  static double get(const std::string& section, const std::string& key) {
    return cablesim::testing::summary_number(*summary_, section, key);
  }
  static sim::RunResult* result_;
  static std::string* summary_;
};

sim::RunResult* PaperClosedLoop::result_ = nullptr;
std::string* PaperClosedLoop::summary_ = nullptr;

TEST_F(PaperClosedLoop, RunsToTheEnd) {
  EXPECT_EQ(result_->status, sim::RunStatus::ok) << result_->reason;
  EXPECT_EQ(result_->warnings.total(), 0);
}

TEST_F(PaperClosedLoop, Tracking) {
  const double p0 = get("position_error_m", "initial"), p5 = get("position_error_m", "t5");
  const double p10 = get("position_error_m", "t10"), pf = get("position_error_m", "final");
  const double a0 = get("attitude_error_deg", "initial"), a5 = get("attitude_error_deg", "t5");
  const double a10 = get("attitude_error_deg", "t10"), af = get("attitude_error_deg", "final");
  // pose error down by more than 80 % within 5 s
  EXPECT_LT(p5, 0.2 * p0);
  EXPECT_LT(a5, 0.2 * a0);
  // and within 0.2 m and 5 deg at 10 s, still at the end (no late oscillation)
  EXPECT_LT(p10, 0.2);
  EXPECT_LT(a10, 5.0);
  EXPECT_LT(pf, 0.2);
  EXPECT_LT(af, 5.0);
  // an aggressive manoeuvre
  EXPECT_GT(get("tracking", "max_speed_vertical"), 4.0);
}

TEST_F(PaperClosedLoop, TruthKeepsTheConstraintMargins) {
  EXPECT_GE(get("constraints", "tension_min_N"), 4.5);
  EXPECT_GE(get("constraints", "thrust_min_N"), 2.0);
  EXPECT_LE(get("constraints", "thrust_max_N"), 40.0);
  EXPECT_LE(get("constraints", "s_z_max"), -0.28);
  EXPECT_LE(get("constraints", "sigma_max_N"), -9.0);
  EXPECT_GE(get("constraints", "distance_min_m"), 0.95);
  EXPECT_EQ(get("constraints", "slack_events"), 0.0);
}

TEST_F(PaperClosedLoop, EverySolveSucceeds) {
  EXPECT_EQ(get("nmpc", "solves"), 2001.0);
  EXPECT_EQ(get("status_counts", "success"), 2001.0);
  EXPECT_EQ(get("nmpc", "fallbacks"), 0.0);
}

}  // namespace
