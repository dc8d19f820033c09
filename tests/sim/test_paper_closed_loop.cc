// the paper's 4-UAV manoeuvre in closed loop (NMPC, inner loops, MuJoCo
// truth), in its fast scheme (100 Hz NMPC, attitude loops) and its slow one
// (10 Hz NMPC, position loops): tracking and the truth's constraint figures of
// the run's summary; each also with its computation charged to the simulated
// clock (timing: modelled, the NMPC's budget binding). integration test
// (about two minutes of wall time).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"

using namespace cablesim;

namespace {

// a scenario and what its run must show beyond the common thresholds
struct Case {
  const char* file;
  long solves;                // NMPC ticks in 20 s (each a solve, or skipped while one computes)
  double min_vertical_speed;  // m/s
  const char* timing = "ideal";  // timing.mode: modelled charges the computation to the clock
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file << " " << c.timing; }

class PaperClosedLoop : public ::testing::TestWithParam<Case> {
 protected:
  // one run per scenario and process (ctest runs each test in its own process, in parallel)
  static const sim::RunSummary& run() {
    static std::map<std::string, sim::RunSummary> runs;
    const std::string file = GetParam().file, timing = GetParam().timing;
    auto it = runs.find(file + timing);
    if (it != runs.end()) return it->second;
    // the whole manoeuvre: the late-time stability of the final pose is part of the test
    const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/" + file,
                                       {"video.enabled=false", "timing.mode=" + timing});
    const auto dir = std::filesystem::temp_directory_path() / ("cablesim_test_paper_closed_loop_" +
                                                               std::to_string(getpid()) + "_" + timing + "_" + file);
    std::filesystem::remove_all(dir);
    sim::RunOptions o;
    o.out_dir = dir.string();
    return runs.emplace(file + timing, sim::run_scenario(s, o)).first->second;
  }
};

TEST_P(PaperClosedLoop, RunsToTheEnd) {
  EXPECT_EQ(run().status, sim::RunStatus::ok) << run().reason;
  EXPECT_EQ(run().warnings.total(), 0);
}

TEST_P(PaperClosedLoop, Tracking) {
  const sim::ErrorSamples& p = run().tracking.position_error_m;
  const sim::ErrorSamples& a = run().tracking.attitude_error_deg;
  // pose error down by more than 80 % within 5 s
  EXPECT_LT(p.t5, 0.2 * p.initial);
  EXPECT_LT(a.t5, 0.2 * a.initial);
  // and within 0.2 m and 5 deg at 10 s, still at the end (no late oscillation)
  EXPECT_LT(p.t10, 0.2);
  EXPECT_LT(a.t10, 5.0);
  EXPECT_LT(p.final, 0.2);
  EXPECT_LT(a.final, 5.0);
  // an aggressive manoeuvre
  EXPECT_GT(run().tracking.max_speed_vertical, GetParam().min_vertical_speed);
}

TEST_P(PaperClosedLoop, TruthKeepsTheConstraintMargins) {
  const sim::ConstraintSummary& c = run().constraints;
  EXPECT_GE(c.tension_min_N, 4.5);
  EXPECT_GE(c.thrust_min_N, 2.0);
  EXPECT_LE(c.thrust_max_N, 40.0);
  EXPECT_LE(c.s_z_max, -0.28);
  EXPECT_LE(c.sigma_max_N, -9.0);
  EXPECT_GE(c.distance_min_m, 0.95);
  EXPECT_EQ(c.slack_events, 0);
}

// with the back-offs cablesim calibrate found (nmpc.backoff), the truth keeps
// every one of the paper's limits, not only the margins above
TEST_P(PaperClosedLoop, TruthKeepsThePapersLimitsWithTheCalibratedBackoffs) {
  const sim::ConstraintSummary& c = run().constraints;
  EXPECT_GE(c.margin_min, 0.0);
  EXPECT_GE(c.tension_min_N, 5.0);
  EXPECT_LE(c.s_z_max, -0.3);
  EXPECT_LE(c.sigma_max_N, -10.0);
  EXPECT_GE(c.distance_min_m, 1.0);
}

TEST_P(PaperClosedLoop, EverySolveSucceeds) {
  ASSERT_TRUE(run().timing.has_value());
  const long skipped = run().timing->skipped_ticks;
  EXPECT_EQ(run().nmpc_solves + skipped, GetParam().solves);
  EXPECT_EQ(run().nmpc.status_counts[static_cast<int>(nmpc::SolveStatus::success)], run().nmpc_solves);
  EXPECT_EQ(run().nmpc.fallbacks, 0);
  // the computation keeps the rate: at most 1 % of the ticks skipped
  EXPECT_LE(skipped, GetParam().solves / 100);
}

// the paper's figure of merit is a peak vertical speed above 4 m/s; the slow
// scheme keeps the limits only with larger back-offs, which cost speed (3.57 m/s:
// see the scenario file and the README), so it is held to what it shows
INSTANTIATE_TEST_SUITE_P(Schemes, PaperClosedLoop,
                         ::testing::Values(Case{"paper_4uav.yaml", 2001, 4.0},
                                           Case{"paper_4uav_slow.yaml", 201, 3.4},
                                           Case{"paper_4uav.yaml", 2001, 4.0, "modelled"},
                                           Case{"paper_4uav_slow.yaml", 201, 3.4, "modelled"}));

}  // namespace
