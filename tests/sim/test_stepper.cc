// the lockstep loop: the caller's commands at the controller's ticks, the
// same run loop as cablesim run's (a lockstep run that sets the geometric
// controller's commands writes the log of a run with the geometric
// controller), bad commands ending the run, nothing allocated between ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "scenarios/scenario.h"
#include "sim/adapters.h"
#include "sim/geometric_flight.h"
#include "sim/runner.h"
#include "sim/stepper.h"
#include "tests/alloc_counter.h"
#include "tests/test_util.h"

using namespace cablesim;
using cablesim::testing::g_allocations;
using cablesim::testing::g_counting;

namespace {

const std::string kPaper = std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml";

using cablesim::testing::fresh_dir;

// every UAV's command: hold its measured position
void hold(sim::Stepper& st) {
  for (int i = 0; i < 4; ++i) st.controller().command()[i].p = st.input().meas->uavs[i].p;
}

}  // namespace

TEST(Stepper, TicksAtTheControllersRate) {
  const auto s = scenario::load_file(kPaper, {"duration=0.5", "controller={type: python, module: m, class: C, rate: 50}"});
  sim::RunOptions o;
  o.out_dir = fresh_dir("cablesim_test_stepper_rate").string();
  sim::Stepper st(s, o);
  int ticks = 0;
  for (bool at = st.advance(); at; at = st.step()) {
    EXPECT_NEAR(st.input().t, ticks / 50.0, 1e-9);
    EXPECT_EQ(st.input().first, ticks == 0);
    EXPECT_EQ(st.input().meas->uavs.size(), 4u);
    hold(st);
    ++ticks;
  }
  EXPECT_EQ(ticks, 26);  // t = 0, 0.02, ..., 0.5
  const sim::RunResult r = st.close();
  EXPECT_EQ(r.status, sim::RunStatus::ok);
  EXPECT_NEAR(r.simulated_time, 0.5, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(o.out_dir) / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(o.out_dir) / "log.csv"));
}

TEST(Stepper, LockstepWithTheGeometricControllersCommandsIsItsRun) {
  // no delay for either: the geometric controller's is nmpc.delay
  const std::vector<std::string> common = {"duration=0.6", "nmpc.delay=0"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return scenario::load_file(kPaper, extra);
  };
  const auto geometric = with({"controller=geometric"});
  sim::RunOptions a;
  a.out_dir = fresh_dir("cablesim_test_stepper_geometric").string();
  ASSERT_EQ(sim::run_scenario(geometric, a).status, sim::RunStatus::ok);

  // the same controller, stepped by the caller
  const auto lockstep = with({"controller={type: python, module: m, class: C, rate: 100}"});
  sim::GeometricFlight g(geometric);
  sim::Plan plan;
  plan.uav.assign(4, std::vector<sim::CommandNode>(1));
  sim::RunOptions b;
  b.out_dir = fresh_dir("cablesim_test_stepper_lockstep").string();
  sim::Stepper st(lockstep, b);
  for (bool at = st.advance(); at; at = st.step()) {
    g.step(st.input(), plan);
    for (int i = 0; i < 4; ++i) st.controller().command()[i] = plan.uav[i][0];
  }
  EXPECT_EQ(st.close().status, sim::RunStatus::ok);
  EXPECT_EQ(cablesim::testing::slurp(std::filesystem::path(a.out_dir) / "log.csv"),
            cablesim::testing::slurp(std::filesystem::path(b.out_dir) / "log.csv"));
}

TEST(Stepper, AFailureEndsTheRunAndKeepsTheLogs) {
  const auto s = scenario::load_file(kPaper, {"duration=1", "controller={type: python, module: m, class: C}"});
  sim::RunOptions o;
  o.out_dir = fresh_dir("cablesim_test_stepper_fail").string();
  sim::Stepper st(s, o);
  ASSERT_TRUE(st.advance());
  for (int k = 0; k < 10; ++k) {
    hold(st);
    ASSERT_TRUE(st.step());
  }
  st.fail("bad command");
  EXPECT_TRUE(st.ended());
  EXPECT_FALSE(st.step());
  const sim::RunResult r = st.close();
  EXPECT_EQ(r.status, sim::RunStatus::crashed);
  EXPECT_NE(r.reason.find("bad command at t = 0.1"), std::string::npos) << r.reason;
  const auto log = cablesim::testing::read_csv(std::filesystem::path(o.out_dir) / "log.csv");
  EXPECT_EQ(log.rows.size(), 10u);  // 0 to 0.09 s at 100 Hz
}

TEST(Stepper, ClosedBeforeTheEndIsInterrupted) {
  const auto s = scenario::load_file(kPaper, {"controller={type: python, module: m, class: C}"});
  sim::RunOptions o;
  o.out_dir = fresh_dir("cablesim_test_stepper_close").string();
  sim::Stepper st(s, o);
  ASSERT_TRUE(st.advance());
  const sim::RunResult r = st.close();
  EXPECT_EQ(r.status, sim::RunStatus::interrupted);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(o.out_dir) / "summary.json"));
}

TEST(Stepper, NothingAllocatesBetweenTicks) {
  const auto s = scenario::load_file(kPaper, {"duration=1", "controller={type: python, module: m, class: C}"});
  sim::RunOptions o;
  o.out_dir = fresh_dir("cablesim_test_stepper_nomalloc").string();
  sim::Stepper st(s, o);
  ASSERT_TRUE(st.advance());
  auto tick = [&] {
    hold(st);
    return st.step();
  };
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(tick());
  g_allocations = 0;
  g_counting = true;
  bool running = true;
  for (int k = 0; k < 5; ++k) running &= tick();
  g_counting = false;
  EXPECT_TRUE(running);
  EXPECT_EQ(g_allocations.load(), 0);
}
