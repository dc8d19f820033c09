// the paper's 4-UAV manoeuvre in closed loop (NMPC, inner loops, MuJoCo
// truth), in its fast scheme (100 Hz NMPC, attitude loops) and its slow one
// (10 Hz NMPC, position loops): tracking and the truth's constraint figures of
// summary.json. integration test (about a minute of wall time).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <string>

#include "scenarios/scenario.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

using cablesim::testing::slurp;

// a scenario and what its run must show beyond the common thresholds
struct Case {
  const char* file;
  double solves;              // NMPC updates in 20 s
  double min_vertical_speed;  // m/s
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class PaperClosedLoop : public ::testing::TestWithParam<Case> {
 protected:
  // one run per scenario and process (ctest runs each test in its own process, in parallel)
  struct Run {
    sim::RunResult result;
    std::string summary;
  };
  static const Run& run() {
    static std::map<std::string, Run> runs;
    const std::string file = GetParam().file;
    auto it = runs.find(file);
    if (it != runs.end()) return it->second;
    // the whole manoeuvre: the late-time stability of the final pose is part of the test
    const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/" + file,
                                       {"video.enabled=false"});
    const auto dir = std::filesystem::temp_directory_path() /
                     ("cablesim_test_paper_closed_loop_" + std::to_string(getpid()) + "_" + file);
    std::filesystem::remove_all(dir);
    sim::RunOptions o;
    o.out_dir = dir.string();
    Run r{sim::run_scenario(s, o), ""};
    r.summary = cablesim::testing::slurp(dir / "summary.json");
    return runs.emplace(file, std::move(r)).first->second;
  }
  static double get(const std::string& section, const std::string& key) {
    return cablesim::testing::summary_number(run().summary, section, key);
  }
};

TEST_P(PaperClosedLoop, RunsToTheEnd) {
  EXPECT_EQ(run().result.status, sim::RunStatus::ok) << run().result.reason;
  EXPECT_EQ(run().result.warnings.total(), 0);
}

TEST_P(PaperClosedLoop, Tracking) {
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
  EXPECT_GT(get("tracking", "max_speed_vertical"), GetParam().min_vertical_speed);
}

TEST_P(PaperClosedLoop, TruthKeepsTheConstraintMargins) {
  EXPECT_GE(get("constraints", "tension_min_N"), 4.5);
  EXPECT_GE(get("constraints", "thrust_min_N"), 2.0);
  EXPECT_LE(get("constraints", "thrust_max_N"), 40.0);
  EXPECT_LE(get("constraints", "s_z_max"), -0.28);
  EXPECT_LE(get("constraints", "sigma_max_N"), -9.0);
  EXPECT_GE(get("constraints", "distance_min_m"), 0.95);
  EXPECT_EQ(get("constraints", "slack_events"), 0.0);
}

TEST_P(PaperClosedLoop, EverySolveSucceeds) {
  EXPECT_EQ(get("nmpc", "solves"), GetParam().solves);
  EXPECT_EQ(get("status_counts", "success"), GetParam().solves);
  EXPECT_EQ(get("nmpc", "fallbacks"), 0.0);
}

// the paper's figure of merit is a peak vertical speed above 4 m/s; the slow
// scheme keeps the limits only with larger back-offs, which cost speed (3.5 m/s:
// see the scenario file and the README), so it is held to what it shows
INSTANTIATE_TEST_SUITE_P(Schemes, PaperClosedLoop,
                         ::testing::Values(Case{"paper_4uav.yaml", 2001, 4.0},
                                           Case{"paper_4uav_slow.yaml", 201, 3.4}));

}  // namespace
