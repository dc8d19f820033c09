// the controller's computation on the simulated clock: costs by mode, plans
// delayed by their feedback, ticks skipped while a step computes, overruns.
#include "sim/compute_timing.h"

#include <gtest/gtest.h>

using namespace cablesim;
using cablesim::scenario::TimingMode;

namespace {

constexpr double kPeriod = 0.01;  // s, 100 Hz

sim::ComputeTiming make(TimingMode mode, double scale = 1.0) {
  scenario::TimingSpec spec;
  spec.mode = mode;
  spec.cpu_scale = scale;
  return sim::ComputeTiming(spec, kPeriod);
}

// one step at tick t: prepared (cost p) and, if ready, fed back (cost f);
// returns the end of its feedback, or -1 if the tick was not due or not ready
double step_at(sim::ComputeTiming& c, double t, double p, double f) {
  if (!c.pending()) {
    if (!c.due(t)) return -1;
    c.prepared(t, p);
  }
  if (!c.ready(t)) return -1;
  return c.fed_back(t, f);
}

TEST(ComputeTiming, CostByMode) {
  EXPECT_EQ(make(TimingMode::ideal, 10).cost(0.003, 0.004), 0.0);
  EXPECT_DOUBLE_EQ(make(TimingMode::measured, 10).cost(0.003, 0.004), 0.03);
  EXPECT_DOUBLE_EQ(make(TimingMode::modelled, 10).cost(0.003, 0.004), 0.04);
}

TEST(ComputeTiming, IdealFeedsBackAtEveryTick) {
  sim::ComputeTiming c = make(TimingMode::ideal);
  for (int k = 0; k < 100; ++k) {
    const double t = k * kPeriod;
    EXPECT_EQ(step_at(c, t, c.cost(0.05, 0.05), c.cost(0.05, 0.05)), t);
  }
  EXPECT_EQ(c.steps(), 100);
  EXPECT_EQ(c.skipped_ticks(), 0);
  EXPECT_EQ(c.overruns(), 0);
}

TEST(ComputeTiming, StepsWithinThePeriodSkipNothing) {
  sim::ComputeTiming c = make(TimingMode::modelled);
  for (int k = 0; k < 10; ++k) {
    const double t = k * kPeriod;
    // the plan takes effect when the feedback ends
    EXPECT_DOUBLE_EQ(step_at(c, t, 0.006, 0.003), t + 0.003);
  }
  EXPECT_EQ(c.skipped_ticks(), 0);
  EXPECT_EQ(c.overruns(), 0);
}

TEST(ComputeTiming, ALongFeedbackDelaysItsPlanAndSkipsTheTicksItCovers) {
  sim::ComputeTiming c = make(TimingMode::modelled);
  EXPECT_DOUBLE_EQ(step_at(c, 0.0, 0.001, 0.025), 0.025);
  // busy until 0.025, then the next preparation (predicted 1 ms): due at 0.03
  EXPECT_EQ(step_at(c, 0.01, 0.001, 0.001), -1);
  EXPECT_EQ(step_at(c, 0.02, 0.001, 0.001), -1);
  EXPECT_DOUBLE_EQ(step_at(c, 0.03, 0.001, 0.001), 0.031);
  EXPECT_EQ(c.skipped_ticks(), 2);
  EXPECT_EQ(c.overruns(), 1);
  EXPECT_EQ(c.steps(), 2);
}

TEST(ComputeTiming, APreparationLongerThanPredictedWaitsForItsTick) {
  sim::ComputeTiming c = make(TimingMode::modelled);
  EXPECT_DOUBLE_EQ(step_at(c, 0.0, 0.001, 0.001), 0.001);
  // predicted 1 ms, takes 25 ms from 0.001: done at 0.026, fed back at 0.03
  EXPECT_EQ(step_at(c, 0.01, 0.025, 0.002), -1);
  EXPECT_TRUE(c.pending());
  EXPECT_DOUBLE_EQ(c.step_start(), 0.001);
  EXPECT_EQ(step_at(c, 0.02, 0.025, 0.002), -1);
  EXPECT_DOUBLE_EQ(step_at(c, 0.03, 0.025, 0.002), 0.032);
  EXPECT_EQ(c.skipped_ticks(), 2);
  EXPECT_EQ(c.overruns(), 1);
  // now predicted at 25 ms: busy until 0.032 + 0.025, due at 0.06
  EXPECT_EQ(step_at(c, 0.04, 0.025, 0.002), -1);
  EXPECT_EQ(step_at(c, 0.05, 0.025, 0.002), -1);
  EXPECT_DOUBLE_EQ(step_at(c, 0.06, 0.025, 0.002), 0.062);
  // its preparation ran as late as it could: from 0.035 to the tick
  EXPECT_DOUBLE_EQ(c.step_start(), 0.035);
  EXPECT_EQ(c.skipped_ticks(), 4);
  EXPECT_EQ(c.overruns(), 2);
}

TEST(ComputeTiming, AStepOfExactlyThePeriodIsNotAnOverrun) {
  sim::ComputeTiming c = make(TimingMode::modelled);
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(step_at(c, k * kPeriod, 0.007, 0.003), k * kPeriod + 0.003);
  EXPECT_EQ(c.overruns(), 0);
  EXPECT_EQ(c.skipped_ticks(), 0);
}

TEST(ComputeTiming, ABoundedPreparationIsPredictedWithinItsBound) {
  sim::ComputeTiming c = make(TimingMode::modelled);
  c.prepared(0.0, 0.008);
  ASSERT_TRUE(c.ready(0.0));
  // a 5 ms feedback: the last preparation (8 ms) would end at 0.013, but
  // the controller bounds the next one to the 4 ms left of its 9 ms
  EXPECT_DOUBLE_EQ(c.fed_back(0.0, 0.005, 0.004), 0.005);
  EXPECT_TRUE(c.due(0.01));
  sim::ComputeTiming u = make(TimingMode::modelled);
  u.prepared(0.0, 0.008);
  ASSERT_TRUE(u.ready(0.0));
  u.fed_back(0.0, 0.005);
  EXPECT_FALSE(u.due(0.01));
  EXPECT_TRUE(u.due(0.02));
}

}  // namespace
