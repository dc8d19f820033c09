// closed-loop tracking of moving references (MuJoCo truth): the shipped
// track_figure_eight and track_waypoints_6uav scenarios at the targets of
// the trajectory feature, with no fallback and every limit kept
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"

using namespace cablesim;

namespace {

const sim::RunSummary& run(const std::string& file) {
  static std::map<std::string, sim::RunSummary> runs;
  auto it = runs.find(file);
  if (it != runs.end()) return it->second;
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/" + file, {"video.enabled=false"});
  const auto dir = std::filesystem::temp_directory_path() / ("cablesim_test_tracking_" + std::to_string(getpid()) + "_" + file);
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  return runs.emplace(file, sim::run_scenario(s, o)).first->second;
}

void expect_clean(const sim::RunSummary& r) {
  EXPECT_EQ(r.status, sim::RunStatus::ok) << r.reason;
  EXPECT_EQ(r.nmpc.fallbacks, 0);
  EXPECT_EQ(r.constraints.violation_fraction, 0.0);
}

}  // namespace

TEST(Tracking, WaypointTransferWithSixUavs) {
  const sim::RunSummary& r = run("track_waypoints_6uav.yaml");
  expect_clean(r);
  ASSERT_TRUE(r.tracking.moving);
  const sim::MovingTracking& m = *r.tracking.moving;
  // targets: 0.05 m and 1 deg while moving, started at t = 0 (a pose-only
  // reference: 0.51 m, 2 deg; min_jerk blends from t = 0: 0.13 m)
  EXPECT_LT(m.position_max_m, 0.05);
  EXPECT_LT(m.attitude_max_deg, 1.0);
  EXPECT_LT(m.lag_s, 0.05);
  EXPECT_LT(m.after_stop_position_max_m, 0.02);
}

TEST(Tracking, FigureEightWithThePapersTeam) {
  const sim::RunSummary& r = run("track_figure_eight.yaml");
  expect_clean(r);
  ASSERT_TRUE(r.tracking.moving);
  const sim::MovingTracking& m = *r.tracking.moving;
  // targets: RMS 0.03 m, max 0.08 m, attitude RMS 1 deg (here over the whole
  // run, the ramp from rest included)
  EXPECT_LT(m.position_rms_m, 0.03);
  EXPECT_LT(m.position_max_m, 0.08);
  EXPECT_LT(m.attitude_rms_deg, 1.0);
  EXPECT_LT(m.lag_s, 0.05);
}
