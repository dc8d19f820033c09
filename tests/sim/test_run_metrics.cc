// the run summary's slack figures from a hand-made sequence of truth samples.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/scenario.h"
#include "sim/run_metrics.h"

namespace cablesim {
namespace {

bridge::Truth taut_truth(const scenario::Scenario& s) {
  const size_t n = s.uavs.size();
  bridge::Truth t;
  t.tension.assign(n, 9.81);
  t.thrust.assign(n, 19.6);
  t.s_z.assign(n, -1.0);
  t.sigma.assign(n, -19.6);
  t.distance.assign(n * n, 2.0);
  t.span.resize(n);
  for (size_t i = 0; i < n; ++i) t.span[i] = s.uavs[i].cable_length;
  t.slack.assign(n, false);
  t.distance_min = 2.0;
  return t;
}

TEST(RunMetrics, SlackIntervalsAndDepth) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  const double dt = s.physics.timestep;
  sim::RunMetrics m(s);
  bridge::Truth t = taut_truth(s);
  long k = 0;
  auto add = [&](int steps) {
    for (int j = 0; j < steps; ++j, ++k) m.add(k * dt, t, Vec3::Zero());
  };
  add(10);
  // cable 1: a one-step tension dropout at its full length
  t.tension[1] = 0;
  t.slack[1] = true;
  add(1);
  t = taut_truth(s);
  add(5);
  // cable 2: loose for 7 steps, its span 3 cm short at the worst
  t.tension[2] = 0;
  t.slack[2] = true;
  for (int j = 0; j < 7; ++j) {
    t.span[2] = s.uavs[2].cable_length - 0.01 * (j < 3 ? j : 3);
    add(1);
  }
  t = taut_truth(s);
  add(5);
  const sim::ConstraintSummary c = m.constraints();
  EXPECT_EQ(c.slack_events, 2);
  EXPECT_NEAR(c.slack_time_s, 8 * dt, 1e-12);
  EXPECT_NEAR(c.slack_longest_s, 7 * dt, 1e-12);
  EXPECT_NEAR(c.slack_depth_max_m, 0.03, 1e-12);
}

TEST(RunMetrics, NoSlackGivesZeroDepthAndLength) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  sim::RunMetrics m(s);
  const bridge::Truth t = taut_truth(s);
  for (int k = 0; k < 20; ++k) m.add(k * s.physics.timestep, t, Vec3::Zero());
  const sim::ConstraintSummary c = m.constraints();
  EXPECT_EQ(c.slack_events, 0);
  EXPECT_EQ(c.slack_longest_s, 0);
  EXPECT_EQ(c.slack_depth_max_m, 0);
}

}  // namespace
}  // namespace cablesim
