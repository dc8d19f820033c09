// disturbances in the closed loop and the run loop: the controllers' nominal
// geometry, skipped updates, noise-free truth, determinism, the run's records.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bridge/bridge.h"
#include "scenarios/scenario.h"
#include "sim/closed_loop.h"
#include "sim/physics.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;

namespace {

const std::string kPaper = std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml";

// many disturbances at once, all inside a 0.3 s run
const std::vector<std::string> kHeavy = {
    "duration=0.3",
    "disturbances={actuators: {loss_of_effectiveness: [{uav: 0, rotors: [1], effectiveness: 0.7, start: 0.1}]},"
    " aerodynamics: {density: 1.2, wind: [1, 0, 0], gusts: [{start: 0.05, duration: 0.2, amplitude: [0, 2, 0]}],"
    " turbulence: {intensity: 0.5, length_scale: 2, airspeed: 5}},"
    " sensing: {delay: 0.003, noise: {load_p: {std: 0.01}, cable_s: {std: 0.01}, uav_v: {std: 0.02}}},"
    " computation: {skip_probability: 0.3}}"};

using cablesim::testing::slurp;

using cablesim::testing::Csv;
using cablesim::testing::read_csv;

sim::RunResult run(const scenario::Scenario& s, const std::filesystem::path& dir) {
  std::filesystem::remove_all(dir);
  sim::RunOptions o;
  o.out_dir = dir.string();
  return sim::run_scenario(s, o);
}

}  // namespace

TEST(DisturbedLoop, ControllersSeeTheNominalGeometry) {
  const auto s = scenario::load_file(kPaper, {"nmpc.model.com_offset=[0.02, 0, 0.05]",
                                              "nmpc.model.attach=[[0.8, 0.8, 0], [-0.707, 0.707, 0], "
                                              "[-0.707, -0.707, 0], [0.707, -0.707, 0]]"});
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys);
  const bridge::Bridge truth(phys.model(), phys.index(), s);
  auto t = truth.make_measurement();
  ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
  loop.step(phys.data());
  truth.measure(phys.data(), t);
  const auto& m = loop.measurement();
  // the load starts level: the believed CoM is off by the CoM error
  EXPECT_NEAR((m.load.p - t.load.p - Vec3(0.02, 0, 0.05)).norm(), 0.0, 1e-12);
  // cable 0 is seen towards the believed attach point, the others as they are
  const Vec3 to_nominal = Vec3(0.8, 0.8, 0) - Vec3(0.707, 0.707, 4.0);
  EXPECT_NEAR((m.cables[0].s - to_nominal.normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.cables[1].s - t.cables[1].s).norm(), 0.0, 1e-12);
  EXPECT_EQ(m.uavs[2].p, t.uavs[2].p);
}

TEST(DisturbedLoop, SkippedUpdatesKeepThePreviousPlanRunning) {
  const auto s = scenario::load_file(kPaper, {"disturbances.computation.skip_probability=0.5"});
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys);
  mjData* d = phys.data();
  int due = 0, solved = 0;
  double plan_t = -1;
  for (int k = 0; k <= 300; ++k) {
    ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
    if (loop.step(d)) {
      ASSERT_EQ(phys.refresh_acceleration(), sim::StepStatus::ok);
    }
    if (k % 10 == 0) {
      ++due;
      if (loop.new_solve()) {
        ++solved;
        plan_t = d->time;
      }
      // the plan in effect is always the last one made (no delay here)
      EXPECT_NEAR(loop.active_plan_time(), plan_t, 1e-12) << "t " << d->time;
    } else {
      EXPECT_EQ(loop.new_solve(), nullptr);
    }
    ASSERT_EQ(phys.integrate(), sim::StepStatus::ok);
  }
  EXPECT_EQ(due, 31);
  EXPECT_EQ(solved + loop.skipped_updates(), due);
  EXPECT_GT(loop.skipped_updates(), 5);
  EXPECT_LT(loop.skipped_updates(), 26);
}

TEST(DisturbedRuns, DeterministicFromTheSeedWithEveryDisturbance) {
  const auto base = std::filesystem::temp_directory_path() / "cablesim_test_disturbed";
  const auto s = scenario::load_file(kPaper, kHeavy);
  const auto ra = run(s, base / "a");
  const auto rb = run(s, base / "b");
  ASSERT_EQ(ra.status, sim::RunStatus::ok) << ra.reason;
  ASSERT_EQ(rb.status, sim::RunStatus::ok) << rb.reason;
  const std::string log = slurp(base / "a" / "log.csv");
  EXPECT_EQ(log, slurp(base / "b" / "log.csv"));
  EXPECT_EQ(slurp(base / "a" / "qpos.csv"), slurp(base / "b" / "qpos.csv"));
  // another seed: other turbulence, noise and skips
  auto s2 = scenario::load_file(kPaper, kHeavy);
  s2.seed = 2;
  ASSERT_EQ(run(s2, base / "c").status, sim::RunStatus::ok);
  EXPECT_NE(log, slurp(base / "c" / "log.csv"));
  // what the disturbances did
  const std::string summary = slurp(base / "a" / "summary.json");
  EXPECT_NE(summary.find("\"disturbances\""), std::string::npos);
  EXPECT_NE(summary.find("\"skipped_updates\""), std::string::npos);
  EXPECT_NE(summary.find("\"measurement_delay\": 0.003"), std::string::npos) << summary;
  const Csv c = read_csv(base / "a" / "log.csv");
  const int wx = c.col("wind_x"), wy = c.col("wind_y");
  double wy_max = 0, wx_min = 1e9, wx_max = -1e9;
  for (const auto& r : c.rows) {
    wy_max = std::max(wy_max, r[wy]);
    wx_min = std::min(wx_min, r[wx]);
    wx_max = std::max(wx_max, r[wx]);
  }
  EXPECT_GT(wy_max, 1.5);        // the gust (plus turbulence)
  EXPECT_LT(wx_min, wx_max);     // turbulence about the constant wind
  // the resolved scenario holds every disturbance
  const auto replay = scenario::load_file((base / "a" / "scenario.yaml").string());
  EXPECT_EQ(scenario::to_yaml(replay), scenario::to_yaml(s));
}

TEST(DisturbedRuns, TruthMetricsIgnoreTheSensorNoise) {
  const auto base = std::filesystem::temp_directory_path() / "cablesim_test_truth_noise";
  const auto clean = scenario::load_file(kPaper, {"duration=0.02"});
  const auto noisy = scenario::load_file(
      kPaper, {"duration=0.02", "disturbances.sensing.noise={load_p: {bias: 0.5, std: 0.2}, load_q: {std: 0.3}}"});
  ASSERT_EQ(run(clean, base / "clean").status, sim::RunStatus::ok);
  ASSERT_EQ(run(noisy, base / "noisy").status, sim::RunStatus::ok);
  const Csv a = read_csv(base / "clean" / "log.csv"), b = read_csv(base / "noisy" / "log.csv");
  // the first row is the same instant of the same physical state: the truth
  // metrics agree exactly though the controllers saw a 0.5 m bias
  ASSERT_FALSE(a.rows.empty());
  ASSERT_FALSE(b.rows.empty());
  for (const char* col : {"pos_err", "att_err_deg", "dist_min", "cable0_sz"}) {
    EXPECT_EQ(a.rows[0][a.col(col)], b.rows[0][b.col(col)]) << col;
  }
  // and the noise did reach the controllers: the rotor commands differ
  EXPECT_NE(a.rows[1][a.col("uav0_rotor0")], b.rows[1][b.col("uav0_rotor0")]);
}

TEST(DisturbedRuns, DropoutShowsInTheLoggedRotorForces) {
  const auto base = std::filesystem::temp_directory_path() / "cablesim_test_dropout";
  const auto s = scenario::load_file(
      kPaper, {"duration=0.5", "controller=hover", "video.enabled=false",
               "disturbances.actuators.dropout=[{uav: 1, start: 0.2, duration: 0.1}]"});
  ASSERT_EQ(run(s, base).status, sim::RunStatus::ok);
  const Csv c = read_csv(base / "log.csv");
  const int t = c.col("t"), r1 = c.col("uav1_rotor2"), r0 = c.col("uav0_rotor2");
  int zero = 0;
  for (const auto& row : c.rows) {
    const bool inside = row[t] >= 0.2 - 1e-9 && row[t] < 0.3 - 1e-9;
    if (inside) {
      EXPECT_EQ(row[r1], 0.0) << row[t];
      ++zero;
    } else {
      EXPECT_NEAR(row[r1], row[r0], 1e-12) << row[t];
    }
  }
  EXPECT_EQ(zero, 10);  // 100 rows per second
  EXPECT_NE(slurp(base / "summary.json").find("\"actuator_fault_time\": 0.1"), std::string::npos);
}
