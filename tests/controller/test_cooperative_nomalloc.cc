// compiled with EIGEN_RUNTIME_NO_MALLOC together with the controller sources:
// the cooperative controller's steps (floors active and not) allocate nothing.
#include <gtest/gtest.h>

#include <vector>

#include "controller/cooperative.h"
#include "tests/alloc_counter.h"

using namespace cablesim;
using namespace cablesim::controller;

TEST(CooperativeNoMalloc, StepsAllocateNothing) {
  CooperativeParams p;
  p.attach = {Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0), Vec3(1, -1, 0)};
  p.cable_length.assign(4, 4.0);
  p.uav_mass.assign(4, 1.0);
  p.tension_floor = 9.0;
  CooperativeController c(p);
  CooperativeOutput out = c.make_output();
  const std::vector<double> heading(4, 0.0);
  LoadMeasurement x;
  LoadSetpoint r;
  r.p = Vec3(10, 3, 5);
  r.q = Vec4(0.6533, 0.2706, -0.2706, 0.6533).normalized();
  int floors = 0;
  cablesim::testing::g_allocations = 0;
  cablesim::testing::g_counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) {
    c.step(x, r, heading, out);
    floors += out.split.active_floors;
    x.omega = Vec3(0.05 * i, -0.04 * i, 0.01 * i);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  cablesim::testing::g_counting = false;
  EXPECT_EQ(cablesim::testing::g_allocations, 0);
  EXPECT_GT(floors, 0);  // the active set was exercised
}
