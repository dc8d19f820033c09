// the cooperative geometric controller flying the paper's 4-UAV manoeuvre
// (scenarios/compare/paper_4uav_geometric.yaml) in MuJoCo: the pose within
// 0.2 m and 5 degrees at 10 s and still at the end, every cable taut above
// the tension the limits ask for, one controller step per period.
// integration test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"

using namespace cablesim;

namespace {

const sim::RunSummary& run() {
  static const sim::RunSummary r = [] {
    const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/compare/paper_4uav_geometric.yaml",
                                       {"video.enabled=false"});
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cablesim_test_geometric_closed_loop_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    sim::RunOptions o;
    o.out_dir = dir.string();
    return sim::run_scenario(s, o);
  }();
  return r;
}

TEST(GeometricClosedLoop, RunsToTheEnd) {
  EXPECT_EQ(run().status, sim::RunStatus::ok) << run().reason;
  EXPECT_EQ(run().warnings.total(), 0);
  EXPECT_EQ(run().controller.name, "geometric");
  EXPECT_EQ(run().controller.steps, 2001);  // 100 Hz over 20 s, the first at 0
  EXPECT_EQ(run().nmpc_solves, 0);
}

TEST(GeometricClosedLoop, FliesThePaperManoeuvre) {
  const sim::ErrorSamples& p = run().tracking.position_error_m;
  const sim::ErrorSamples& a = run().tracking.attitude_error_deg;
  EXPECT_LT(p.t10, 0.2);
  EXPECT_LT(a.t10, 5.0);
  EXPECT_LT(p.final, 0.02);
  EXPECT_LT(a.final, 0.5);
}

TEST(GeometricClosedLoop, CablesStayTaut) {
  EXPECT_EQ(run().constraints.slack_events, 0);
  EXPECT_GT(run().constraints.tension_min_N, 5.0);
}

}  // namespace
