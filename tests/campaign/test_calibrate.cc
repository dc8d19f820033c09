// cablesim calibrate: the margins it reads, the runs it asks for, and the
// loop itself on a 2 s stand-in through the cablesim binary (converges, and
// its back-offs keep the limits when run again), and an infeasible target
// reported as such.
#include "campaign/calibrate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "campaign/json_value.h"
#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim;
using namespace cablesim::campaign;

namespace {

const std::string kStandin = std::string(CABLESIM_SOURCE_DIR) + "/tests/campaign/calibrate_standin.yaml";

std::filesystem::path fresh_dir(const std::string& tag) {
  return cablesim::testing::fresh_dir("cablesim_test_calibrate_" + tag);
}

CalibrateOptions options(const std::filesystem::path& dir) {
  CalibrateOptions o;
  o.exec.out_dir = dir.string();
  o.exec.exe = CABLESIM_BINARY;
  o.exec.jobs = 1;
  return o;
}

}  // namespace

TEST(Calibrate, MarginsAreInTheBackoffsUnitsFromTheNearerEnd) {
  RunRecord r;
  r.metrics = {{"constraints.tension_min_N", 4.0}, {"constraints.tension_max_N", 39.5},
               {"constraints.thrust_min_N", 10},   {"constraints.thrust_max_N", 40.5},
               {"constraints.s_z_max", -0.25},     {"constraints.sigma_max_N", -11},
               {"constraints.distance_min_m", 0.9}};
  scenario::ConstraintsSpec l;  // the paper's limits
  const FamilyValues m = family_margins(r, l);
  EXPECT_DOUBLE_EQ(m[0], -1.0);   // 4 N against 5 N
  EXPECT_DOUBLE_EQ(m[1], -0.5);   // 40.5 N against 40 N
  EXPECT_NEAR(m[2], -0.05, 1e-12);
  EXPECT_DOUBLE_EQ(m[3], 1.0);
  EXPECT_NEAR(m[4], -0.1, 1e-12);
  l.min_distance.enabled = false;
  EXPECT_TRUE(std::isnan(family_margins(r, l)[4]));
}

TEST(Calibrate, RunsNeededFollowTheWilsonBound) {
  EXPECT_EQ(runs_needed(1, 0.95), 1);
  // 20 runs cannot show 95 %: even 20 of 20 have a lower bound of 0.84
  EXPECT_EQ(runs_needed(20, 0.95), -1);
  const int k = runs_needed(200, 0.9);
  ASSERT_GT(k, 180);
  EXPECT_GE(wilson95(k, 200).low, 0.9);
  EXPECT_LT(wilson95(k - 1, 200).low, 0.9);
}

TEST(Calibrate, TheStandInConvergesAndItsBackoffsKeepTheLimits) {
  const auto dir = fresh_dir("converges");
  const Calibration cal = calibrate(scenario_campaign(kStandin, {}), options(dir));
  ASSERT_EQ(cal.end, CalibrationEnd::reached) << cal.why;
  ASSERT_GE(cal.iterations.size(), 2u) << "the stand-in kept its limits without back-offs";
  // the first iteration crossed a limit, the last kept every one
  EXPECT_EQ(cal.iterations.front().kept, 0);
  EXPECT_EQ(cal.iterations.back().kept, 1);
  // the fragment loads as part of the scenario and gives the last back-offs
  const std::string fragment = backoff_fragment(cal, options(dir));
  std::vector<std::string> sets;
  const FamilyValues& b = cal.iterations.back().backoff;
  for (int f = 0; f < kFamilies; ++f) sets.push_back(std::string("nmpc.backoff.") + kFamilyNames[f] + "=" +
                                                     format_number(b[f]));
  EXPECT_NE(fragment.find("backoff: {"), std::string::npos) << fragment;
  // rerun with them: a new campaign folder, the limits kept
  const auto again = fresh_dir("again");
  const Calibration rerun = calibrate(scenario_campaign(kStandin, sets), options(again));
  ASSERT_EQ(rerun.end, CalibrationEnd::reached) << rerun.why;
  EXPECT_EQ(rerun.iterations.size(), 1u);
  // the same command over the same folder resumes: every run already recorded
  const Calibration resumed = calibrate(scenario_campaign(kStandin, {}), options(dir));
  EXPECT_EQ(resumed.iterations.size(), cal.iterations.size());
  EXPECT_EQ(calibration_csv(resumed), calibration_csv(cal));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(again);
}

TEST(Calibrate, ACampaignIsCalibratedOnEveryRun) {
  // 4 runs at target 0.5: the Wilson bound asks for all 4 (3 of 4 give 0.30)
  const auto dir = fresh_dir("campaign");
  CalibrateOptions o = options(dir);
  o.target = 0.5;
  o.exec.jobs = 2;
  const Calibration cal =
      calibrate(load_campaign(std::string(CABLESIM_SOURCE_DIR) + "/tests/campaign/calibrate_campaign.yaml"), o);
  ASSERT_EQ(cal.end, CalibrationEnd::reached) << cal.why;
  const Iteration& last = cal.iterations.back();
  EXPECT_EQ(last.runs, 4);
  EXPECT_EQ(last.needed, 4);
  EXPECT_EQ(last.kept, 4);
  for (int f = 0; f < kFamilies; ++f) EXPECT_GE(last.worst[f], 0) << kFamilyNames[f];
  // the table has a row per iteration and the fragment the last back-offs
  const std::string csv = calibration_csv(cal);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(cal.iterations.size()) + 1);
  EXPECT_NE(backoff_fragment(cal, o).find("4 of 4 runs keep every limit"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Calibrate, AnInfeasibleTargetIsReportedNotLoopedOver) {
  // a tension of at most 8 N cannot carry the load (9.8 N per cable): the
  // tension back-off grows until its range is empty
  const auto dir = fresh_dir("infeasible");
  const Calibration cal = calibrate(scenario_campaign(kStandin, {"limits.tension=[5, 8]"}), options(dir));
  EXPECT_EQ(cal.end, CalibrationEnd::infeasible) << cal.why;
  EXPECT_LT(cal.iterations.size(), 8u);
  EXPECT_NE(cal.why.find("nmpc.backoff.tension"), std::string::npos) << cal.why;
  std::filesystem::remove_all(dir);
}

TEST(Calibrate, TooFewRunsForTheTargetAreReportedBeforeRunning) {
  Campaign c = scenario_campaign(kStandin, {});
  c.runs = 20;
  c.seed_per_run = true;
  const auto dir = fresh_dir("unreachable");
  const Calibration cal = calibrate(c, options(dir));
  EXPECT_EQ(cal.end, CalibrationEnd::unreachable);
  EXPECT_TRUE(cal.iterations.empty());
  EXPECT_FALSE(std::filesystem::exists(dir / "iter-0"));
}
