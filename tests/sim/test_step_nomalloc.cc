// nothing allocates inside the simulation and control loop: every malloc of
// the process is counted (tests/alloc_counter.h: our libraries, the code
// they instantiate or link, MuJoCo), operator new is counted, and Eigen's own
// check is armed too.
#include <gtest/gtest.h>

#include <filesystem>

#include "bridge/bridge.h"
#include "bridge/metrics.h"
#include "scenarios/scenario.h"
#include "sim/closed_loop.h"
#include "sim/csv_observers.h"
#include "sim/physics.h"
#include "sim/run_loop.h"
#include "sim/run_metrics.h"
#include "sim/run_observers.h"
#include "tests/alloc_counter.h"

using cablesim::testing::g_allocations;
using cablesim::testing::g_counting;

using namespace cablesim;

namespace {

// physics, closed loop and truth metrics of scenario s over 25 physics steps
// after a warm-up of 30
void expect_steps_allocate_nothing(const scenario::Scenario& s) {
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys);
  const bridge::Bridge truth_bridge(phys.model(), phys.index(), s);
  auto meas = truth_bridge.make_measurement();
  const bridge::TruthMetrics metrics(phys.index());
  auto truth = metrics.make_truth();
  mjData* d = phys.data();
  auto step = [&] {
    ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
    if (loop.step(d)) {
      ASSERT_EQ(phys.refresh_acceleration(), sim::StepStatus::ok);
    }
    truth_bridge.measure(d, meas);
    metrics.compute(d, meas, Vec3(10, 3, 5), Vec4(1, 0, 0, 0), truth);
    ASSERT_EQ(phys.integrate(), sim::StepStatus::ok);
  };
  // warm up: the first solves initialise the NMPC's iterate
  for (int k = 0; k < 30; ++k) step();
  g_allocations = 0;
  g_counting = true;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  // 25 physics steps: three NMPC solves and a dozen inner-loop updates
  for (int k = 0; k < 25; ++k) step();
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace

TEST(StepNoMalloc, PhysicsClosedLoopAndTruthAllocateNothing) {
  // integral action on and integrating from the start (radius beyond the initial error)
  expect_steps_allocate_nothing(scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                                    {"nmpc.integral.gain=0.5", "nmpc.integral.radius=100"}));
}

TEST(StepNoMalloc, TheTimedComputationAllocatesNothing) {
  // the computation on the simulated clock: measured and modelled, as fast
  // as this computer and ten times slower (ticks skipped)
  for (const char* mode : {"timing.mode=measured", "timing.mode=modelled"}) {
    for (const char* scale : {"timing.cpu_scale=1", "timing.cpu_scale=10"}) {
      expect_steps_allocate_nothing(scenario::load_file(
          std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml", {mode, scale}));
    }
  }
}

TEST(StepNoMalloc, AMovingReferenceAllocatesNothing) {
  // the consistent reference of every node is built at every solve
  expect_steps_allocate_nothing(
      scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/track_figure_eight.yaml",
                          {"nmpc.integral.gain=0.5", "nmpc.integral.radius=100"}));
  expect_steps_allocate_nothing(
      scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/track_waypoints_6uav.yaml"));
}

TEST(StepNoMalloc, TheRunLoopAndEveryObserverAllocateNothing) {
  // a short run, so that the progress bar draws every few steps
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                     {"duration=1", "nmpc.integral.gain=0.5", "nmpc.integral.radius=100"});
  const auto dir = std::filesystem::temp_directory_path() / "cablesim_test_step_nomalloc";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  sim::Physics phys(s);
  sim::RunLoop loop(s, phys);
  sim::RunMetrics metrics(s);
  sim::LogCsv log(metrics);
  sim::QposCsv qpos;
  sim::NmpcCsv nmpc;
  sim::PredictionCsv prediction;
  sim::DisturbanceRecord disturbances;
  sim::TimingRecord timing;
  sim::ProgressBar bar;
  sim::SummaryWriter summary;
  for (sim::RunObserver* o : std::initializer_list<sim::RunObserver*>{&metrics, &log, &qpos, &nmpc, &prediction,
                                                                      &disturbances, &timing, &bar, &summary}) {
    loop.add(*o);
  }
  loop.start(dir);
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(loop.step(nullptr));
  g_allocations = 0;
  g_counting = true;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  // 25 physics steps: three NMPC solves with their predictions and log rows,
  // the progress drawn five times
  bool running = true;
  for (int k = 0; k < 25; ++k) running &= loop.step(nullptr);
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  g_counting = false;
  EXPECT_TRUE(running);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(metrics.solves(), 6);
}

TEST(StepNoMalloc, TheCounterSeesAnAllocation) {
  // the check itself can fail: a vector growing in the counted region is seen
  g_allocations = 0;
  g_counting = true;
  std::vector<double>* v = new std::vector<double>(100);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 2);
  delete v;
}
