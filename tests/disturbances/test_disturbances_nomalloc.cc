// nothing allocates in a disturbed step: every malloc of the process is
// counted (tests/alloc_counter.h), and operator new.
#include <gtest/gtest.h>

#include "bridge/bridge.h"
#include "disturbances/actuators.h"
#include "disturbances/wind.h"
#include "scenarios/scenario.h"
#include "sim/closed_loop.h"
#include "sim/physics.h"
#include "tests/alloc_counter.h"

using cablesim::testing::g_allocations;
using cablesim::testing::g_counting;

using namespace cablesim;

TEST(DisturbancesNoMalloc, DisturbedStepsAllocateNothing) {
  const auto s = scenario::load_file(
      std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml",
      {"disturbances={actuators: {loss_of_effectiveness: [{uav: 0, rotors: [1, 3], effectiveness: 0.6, start: 0.035}],"
       " dropout: [{uav: 2, start: 0.04, duration: 0.005}]},"
       " aerodynamics: {density: 1.2, wind: [1, 0, 0], gusts: [{start: 0.03, duration: 0.5, amplitude: [0, 2, 0]}],"
       " turbulence: {intensity: 0.5, length_scale: 2, airspeed: 5}},"
       " sensing: {delay: 0.004, noise: {load_p: {std: 0.01}, load_q: {std: 0.01}, cable_s: {std: 0.01},"
       " cable_r: {std: 0.01}, uav_q: {std: 0.01}, uav_omega: {std: 0.01}}},"
       " computation: {skip_probability: 0.5}}",
       "nmpc.model.load_mass_scale=1.1"});
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys);
  disturbances::Wind wind(s.disturbances.aerodynamics, s.seed, s.physics.timestep);
  disturbances::ActuatorFaults faults(s.disturbances.actuators, phys.index());
  mjData* d = phys.data();
  auto step = [&] {
    const Vec3& w = wind.step(d->time);
    phys.set_wind(w[0], w[1], w[2]);
    ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
    const bool fresh = loop.step(d);
    if (faults.apply(d->time, fresh, d) || fresh) {
      ASSERT_EQ(phys.refresh_acceleration(), sim::StepStatus::ok);
    }
    ASSERT_EQ(phys.integrate(), sim::StepStatus::ok);
  };
  // warm up: the first solves initialise the NMPC's iterate
  for (int k = 0; k < 30; ++k) step();
  g_allocations = 0;
  g_counting = true;
  // 30 steps: NMPC ticks (some skipped), inner loops, a rotor loss starting,
  // a dropout starting and ending, the gust and turbulence
  for (int k = 0; k < 30; ++k) step();
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(loop.skipped_updates(), 0);
}

TEST(DisturbancesNoMalloc, TheCounterSeesAnAllocation) {
  g_allocations = 0;
  g_counting = true;
  std::vector<double>* v = new std::vector<double>(100);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 2);
  delete v;
}
