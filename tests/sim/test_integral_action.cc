// integral action (nmpc.integral) against a steady wind on the paper's
// manoeuvre: the steady position offset the NMPC leaves is removed.
// integration test (two 20 s closed-loop runs).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

// final position error (m) of the wind stress scenario with the given integral gain
double final_position_error(const std::string& gain) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/stress/wind.yaml",
                                     {"video.enabled=false", "nmpc.integral.gain=" + gain});
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cablesim_test_integral_" + gain + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  const sim::RunSummary r = sim::run_scenario(s, o);
  EXPECT_EQ(r.status, sim::RunStatus::ok);
  return r.tracking.position_error_m.final;
}

TEST(IntegralAction, RemovesTheSteadyOffsetOfAWind) {
  // 3 m/s of wind: without integral action the load settles about 0.24 m downwind
  const double without = final_position_error("0");
  const double with = final_position_error("0.5");
  EXPECT_GT(without, 0.15);
  EXPECT_LT(with, 0.03);
}

TEST(IntegralAction, KeysAreRangeChecked) {
  const std::string base = cablesim::testing::slurp(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  const auto e = cablesim::testing::error_of(base, {"nmpc.integral.gain=-1"});
  EXPECT_NE(std::string(e.what()).find("nmpc.integral.gain"), std::string::npos) << e.what();
  const auto f = cablesim::testing::error_of(base, {"nmpc.integral.bogus=1"});
  EXPECT_NE(std::string(f.what()).find("nmpc.integral.bogus"), std::string::npos) << f.what();
}

}  // namespace
