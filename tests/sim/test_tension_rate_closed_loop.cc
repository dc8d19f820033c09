// nmpc.constraints.tension_rate_max on the truth: the start of the paper's
// manoeuvre on stiff elastic cables (50 kN/m), where the first plan's step of
// the commanded tension rings the cables below the tension limit; bounding the
// step keeps the limit (integration test, two runs of 0.3 s).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"

using namespace cablesim;

namespace {

// the least cable tension of the run (N)
double least_tension(const std::string& rate) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                     {"video.enabled=false", "duration=0.3", "cable.model=elastic",
                                      "cable.stiffness=50000", "cable.damping=50",
                                      "nmpc.constraints.tension_rate_max=" + rate});
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cablesim_test_tension_rate_" + std::to_string(getpid()) + "_" + rate);
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  const sim::RunSummary r = sim::run_scenario(s, o);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(r.status, sim::RunStatus::ok) << r.reason;
  return r.constraints.tension_min_N;
}

}  // namespace

TEST(TensionRateClosedLoop, BoundingTheStepKeepsTheTensionLimitOnElasticCables) {
  const double free = least_tension("false"), bounded = least_tension("200");
  // limits.tension of the scenario: [5, 40] N
  EXPECT_LT(free, 4.0);
  EXPECT_GT(bounded, 5.0);
}
