// compiled with EIGEN_RUNTIME_NO_MALLOC together with the controller sources:
// the cooperative controller's steps (floors active and not) allocate nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controller/cooperative.h"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
  allocations = 0;
  counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) {
    c.step(x, r, heading, out);
    floors += out.split.active_floors;
    x.omega = Vec3(0.05 * i, -0.04 * i, 0.01 * i);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  counting = false;
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(floors, 0);  // the active set was exercised
}
