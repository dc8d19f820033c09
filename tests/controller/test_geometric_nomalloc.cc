// compiled with EIGEN_RUNTIME_NO_MALLOC together with the controller sources:
// Eigen asserts on any heap allocation while it is disallowed, and the global
// operator new below counts every other allocation during the steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "controller/geometric.h"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

// gcc cannot see that these replace the global pair and warns about malloc/free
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

namespace {

// runs steps of every kind (nominal, saturated, degenerate, invalid) with allocation off
long allocations_in_steps(Mode mode) {
  Params p;
  p.mode = mode;
  GeometricController c(p);
  State x;
  x.q = Vec4(0.0, 1.0, 0.0, 0.0);  // upside down
  x.omega = Vec3(0.5, -0.2, 0.1);
  Reference r;
  r.p = Vec3(1, 0, 0);
  r.j = Vec3(0.1, 0.2, 0.3);
  r.heading = Vec3(1, 1, 0);
  r.cable_force = Vec3(0, 0, -9.81);
  r.thrust = 70.0;
  r.q_d = Vec4(0.5, 0.5, 0.5, 0.5);
  r.omega_dot_d = Vec3(1, 2, 3);
  Output out;
  allocations = 0;
  counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) {
    c.step(x, r, out);
    x.p.x() += 0.01;
  }
  r.a = Vec3(0, 0, -9.81);  // free fall with the cable removed: degenerate
  r.cable_force.setZero();
  x.p = r.p;
  x.v.setZero();
  c.step(x, r, out);
  x.v.x() = NAN;
  c.step(x, r, out);
  Eigen::internal::set_is_malloc_allowed(true);
  counting = false;
  EXPECT_EQ(c.counters().steps, 102u);
  EXPECT_EQ(c.counters().invalid_input, 1u);
  EXPECT_GT(c.counters().saturated, 0u);
  return allocations;
}

}  // namespace

TEST(GeometricNoMalloc, PositionModeStepDoesNotAllocate) {
  EXPECT_EQ(allocations_in_steps(Mode::position), 0);
}

TEST(GeometricNoMalloc, AttitudeModeStepDoesNotAllocate) {
  EXPECT_EQ(allocations_in_steps(Mode::attitude), 0);
}

TEST(GeometricNoMalloc, CounterSeesAllocations) {
  // the operator new counter works, so a zero above means something
  counting = true;
  allocations = 0;
  auto* v = new std::vector<double>(10);
  counting = false;
  delete v;
  EXPECT_GE(allocations, 1);
}
