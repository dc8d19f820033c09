// nothing allocates inside the simulation and control loop: every malloc of
// the code linked statically into this test (our libraries, the Eigen code
// they instantiate, the standard containers) is counted through the linker's
// --wrap, operator new is counted, and Eigen's own check is armed too.
#include <gtest/gtest.h>

#include "bridge/bridge.h"
#include "bridge/metrics.h"
#include "scenarios/scenario.h"
#include "sim/closed_loop.h"
#include "sim/physics.h"
#include "tests/alloc_counter.h"

using cablesim::testing::g_allocations;
using cablesim::testing::g_counting;

using namespace cablesim;

TEST(StepNoMalloc, PhysicsClosedLoopAndTruthAllocateNothing) {
  // integral action on and integrating from the start (radius beyond the initial error)
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
                                     {"nmpc.integral.gain=0.5", "nmpc.integral.radius=100"});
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

TEST(StepNoMalloc, TheCounterSeesAnAllocation) {
  // the check itself can fail: a vector growing in the counted region is seen
  g_allocations = 0;
  g_counting = true;
  std::vector<double>* v = new std::vector<double>(100);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 2);
  delete v;
}
