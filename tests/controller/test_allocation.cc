#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "controller/allocation.h"

using namespace cablesim;
using namespace cablesim::controller;

namespace {

constexpr double kArm = 0.2, kMax = 12.0, kYaw = 0.016;

RotorAllocator default_allocator() { return RotorAllocator(kArm, kMax, kYaw); }

}  // namespace

TEST(Allocation, MixingMatrixFollowsConventions) {
  // rotor positions and spin signs written out for the X layout
  const double d = kArm / std::sqrt(2.0);
  const double x[4] = {d, -d, -d, d}, y[4] = {d, d, -d, -d};
  const double kappa[4] = {-kYaw, kYaw, -kYaw, kYaw};
  const Mat4 m = mixing_matrix(kArm, kYaw);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(m(0, k), 1.0, 1e-15);
    EXPECT_NEAR(m(1, k), y[k], 1e-15);
    EXPECT_NEAR(m(2, k), -x[k], 1e-15);
    EXPECT_NEAR(m(3, k), kappa[k], 1e-15);
  }
  // moment rows are r_k x (0, 0, 1): a rotor on +y lifts that side (M_x > 0), one in front
  // lifts the nose (M_y < 0)
  for (int k = 0; k < 4; ++k) {
    const Vec3 r(x[k], y[k], 0.0), fz(0, 0, 1);
    const Vec3 tau = r.cross(fz);
    EXPECT_NEAR(tau.x(), m(1, k), 1e-15);
    EXPECT_NEAR(tau.y(), m(2, k), 1e-15);
  }
}

TEST(Allocation, AllocateThenMixGivesBackTheRequest) {
  const RotorAllocator alloc = default_allocator();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> rotor(0.2, kMax - 0.2);
  for (int trial = 0; trial < 1000; ++trial) {
    // a feasible request: the mix of rotor thrusts inside the limits
    const Vec4 fk(rotor(rng), rotor(rng), rotor(rng), rotor(rng));
    const Vec4 req = alloc.mix(fk);
    const Allocation a = alloc.allocate(req[0], req.tail<3>());
    EXPECT_FALSE(a.saturated()) << trial;
    EXPECT_LT((a.rotor_thrust - fk).norm(), 1e-10) << trial;
    EXPECT_NEAR(a.thrust, req[0], 1e-10);
    EXPECT_LT((a.moment - req.tail<3>()).norm(), 1e-12);
  }
}

TEST(Allocation, YawIsGivenUpFirst) {
  const RotorAllocator alloc = default_allocator();
  // hover thrust, some roll, far too much yaw
  const double f = 9.81;
  const Vec3 m(0.3, -0.2, 2.0);
  const Allocation a = alloc.allocate(f, m);
  EXPECT_TRUE(a.saturated());
  EXPECT_TRUE(a.yaw_reduced);
  EXPECT_FALSE(a.thrust_adjusted);
  EXPECT_FALSE(a.roll_pitch_reduced);
  EXPECT_NEAR(a.thrust, f, 1e-10);
  EXPECT_NEAR(a.moment.x(), m.x(), 1e-10);
  EXPECT_NEAR(a.moment.y(), m.y(), 1e-10);
  // yaw keeps its sign and is the largest feasible: a rotor sits at a limit
  EXPECT_GT(a.moment.z(), 0.0);
  EXPECT_LT(a.moment.z(), m.z());
  const double lo = a.rotor_thrust.minCoeff(), hi = a.rotor_thrust.maxCoeff();
  EXPECT_TRUE(lo < 1e-9 || hi > kMax - 1e-9);
  // a little more yaw would leave the box
  const Vec4 more = alloc.mix(a.rotor_thrust) + Vec4(0, 0, 0, 1e-3);
  const Mat4 inv = alloc.mixing().inverse();
  const Vec4 fk = inv * more;
  EXPECT_TRUE(fk.minCoeff() < 0.0 || fk.maxCoeff() > kMax);
}

TEST(Allocation, RollPitchKeptAtFullThrust) {
  const RotorAllocator alloc = default_allocator();
  // all rotors at maximum plus a roll/pitch and yaw request: keep attitude, drop thrust
  const Vec3 m(0.5, 0.4, 0.1);
  const Allocation a = alloc.allocate(4 * kMax, m);
  EXPECT_TRUE(a.thrust_adjusted);
  EXPECT_TRUE(a.yaw_reduced);
  EXPECT_FALSE(a.roll_pitch_reduced);
  EXPECT_NEAR(a.moment.x(), m.x(), 1e-10);
  EXPECT_NEAR(a.moment.y(), m.y(), 1e-10);
  EXPECT_LT(a.thrust, 4 * kMax);
  // the thrust loss is the least that makes room for the roll/pitch moment
  EXPECT_NEAR(a.rotor_thrust.maxCoeff(), kMax, 1e-9);
  const double d = kArm / std::sqrt(2.0);
  EXPECT_NEAR(a.thrust, 4 * (kMax - (m.x() + m.y()) / (4 * d)), 1e-9);
}

TEST(Allocation, CollectiveClippedToRotorRange) {
  const RotorAllocator alloc = default_allocator();
  Allocation a = alloc.allocate(100.0, Vec3::Zero());
  EXPECT_TRUE(a.thrust_adjusted);
  EXPECT_NEAR(a.thrust, 4 * kMax, 1e-10);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(a.rotor_saturated[k]);
  a = alloc.allocate(-3.0, Vec3::Zero());
  EXPECT_TRUE(a.thrust_adjusted);
  EXPECT_NEAR(a.rotor_thrust.norm(), 0.0, 1e-15);
}

TEST(Allocation, ZeroThrustRaisedForRollPitch) {
  const RotorAllocator alloc = default_allocator();
  // a moment with no thrust: the least thrust that gives the roll/pitch moment
  const Vec3 m(0.2, 0.0, 0.05);
  const Allocation a = alloc.allocate(0.0, m);
  EXPECT_TRUE(a.thrust_adjusted);
  EXPECT_FALSE(a.roll_pitch_reduced);
  EXPECT_NEAR(a.moment.x(), m.x(), 1e-10);
  EXPECT_NEAR(a.moment.y(), 0.0, 1e-10);
  EXPECT_NEAR(a.rotor_thrust.minCoeff(), 0.0, 1e-10);
  // the smallest thrust with that roll moment: two rotors at 0, two carrying M_x / d
  const double d = kArm / std::sqrt(2.0);
  EXPECT_NEAR(a.thrust, m.x() / d, 1e-9);
}

TEST(Allocation, HugeRollPitchScaledAlongItsDirection) {
  const RotorAllocator alloc = default_allocator();
  const Vec3 m(6.0, -3.0, 0.0);
  const Allocation a = alloc.allocate(20.0, m);
  EXPECT_TRUE(a.roll_pitch_reduced);
  // direction of the roll/pitch moment kept
  EXPECT_NEAR(a.moment.x() / a.moment.y(), m.x() / m.y(), 1e-9);
  EXPECT_GT(a.moment.x(), 0.0);
  // the rotor range is fully used
  EXPECT_NEAR(a.rotor_thrust.maxCoeff() - a.rotor_thrust.minCoeff(), kMax, 1e-9);
}

TEST(Allocation, AnyRequestStaysInsideTheLimits) {
  const RotorAllocator alloc = default_allocator();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> f(-10.0, 70.0), mm(-5.0, 5.0);
  int saturated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Allocation a = alloc.allocate(f(rng), Vec3(mm(rng), mm(rng), mm(rng) * 0.3));
    EXPECT_GE(a.rotor_thrust.minCoeff(), 0.0);
    EXPECT_LE(a.rotor_thrust.maxCoeff(), kMax);
    const Vec4 mixed = alloc.mix(a.rotor_thrust);
    EXPECT_NEAR(mixed[0], a.thrust, 1e-12);
    EXPECT_LT((mixed.tail<3>() - a.moment).norm(), 1e-12);
    saturated += a.saturated();
  }
  EXPECT_GT(saturated, 1000);  // the sample really exercises saturation
}

TEST(Allocation, NonFiniteRequestFlagged) {
  const RotorAllocator alloc = default_allocator();
  const Allocation a = alloc.allocate(9.81, Vec3(NAN, 0.0, INFINITY));
  EXPECT_TRUE(a.roll_pitch_reduced);
  EXPECT_TRUE(a.yaw_reduced);
  EXPECT_TRUE(a.rotor_thrust.allFinite());
  EXPECT_NEAR(a.thrust, 9.81, 1e-12);
}

TEST(Allocation, ConstructorNamesTheBadField) {
  auto message = [](double a, double fmax, double c) {
    try {
      RotorAllocator r(a, fmax, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(0.0, kMax, kYaw).find("uav.arm_length"), std::string::npos);
  EXPECT_NE(message(kArm, -1.0, kYaw).find("uav.rotor_max_thrust"), std::string::npos);
  EXPECT_NE(message(kArm, kMax, NAN).find("uav.yaw_moment_coefficient"), std::string::npos);
  EXPECT_EQ(message(kArm, kMax, kYaw), "");
}
