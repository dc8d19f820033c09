// the cooperative geometric controller's pieces: the load's wrench, its split
// over the cables (hand-solved cases, the tension floor, optimality), the
// attach point's acceleration against finite differences, and the UAV
// references it makes.
#include "controller/cooperative.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

namespace cablesim::controller {
namespace {

// attach points every 90 degrees on the corners of a 2 m square, from the CoM
std::vector<Vec3> square() { return {Vec3(1, 1, 0), Vec3(-1, 1, 0), Vec3(-1, -1, 0), Vec3(1, -1, 0)}; }

CooperativeParams square_team() {
  CooperativeParams p;
  p.attach = square();
  p.cable_length.assign(4, 4.0);
  p.uav_mass.assign(4, 1.0);
  return p;
}

TEST(CableForceSplit, WeightOnlyIsSharedEqually) {
  CableForceSplit split(square(), 1.0);
  std::vector<Vec3> mu(4);
  const auto r = split.split(Vec4(1, 0, 0, 0), Vec3(0, 0, 40), Vec3::Zero(), mu);
  for (const Vec3& m : mu) EXPECT_LT((m - Vec3(0, 0, 10)).norm(), 1e-12);
  EXPECT_EQ(r.active_floors, 0);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.wrench_residual, 1e-12);
}

// yaw moment M_z with the weight: mu_i = F / 4 + M_z / (4 |rho|^2) e3 x rho_i
// (the minimum-norm solution has the form lambda_F + lambda_M x rho_i)
TEST(CableForceSplit, YawMomentByHand) {
  CableForceSplit split(square(), 1.0);
  std::vector<Vec3> mu(4);
  const Vec3 F(3, -2, 40);
  const double Mz = 6;
  split.split(Vec4(1, 0, 0, 0), F, Vec3(0, 0, Mz), mu);
  const auto rho = square();
  for (int i = 0; i < 4; ++i) {
    const Vec3 expect = F / 4 + Mz / (4 * rho[i].squaredNorm()) * Vec3::UnitZ().cross(rho[i]);
    EXPECT_LT((mu[i] - expect).norm(), 1e-12) << i;
  }
}

// weight 20 N, M = (4, -4, 0) N m: the minimum-norm vertical pulls are
// 5 + x_i + y_i = (7, 5, 3, 5) N; with a floor of 4 N the third cable is lifted
// by the only internal mode of a square, (+1, -1, +1, -1), by 1 N: (8, 4, 4, 4)
TEST(CableForceSplit, TensionFloorByHand) {
  std::vector<Vec3> mu(4);
  CableForceSplit free_split(square(), 1.0);
  free_split.split(Vec4(1, 0, 0, 0), Vec3(0, 0, 20), Vec3(4, -4, 0), mu);
  const double free_z[4] = {7, 5, 3, 5};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(mu[i].z(), free_z[i], 1e-12) << i;

  CableForceSplit split(square(), 4.0);
  const auto r = split.split(Vec4(1, 0, 0, 0), Vec3(0, 0, 20), Vec3(4, -4, 0), mu);
  const double z[4] = {8, 4, 4, 4};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(mu[i].z(), z[i], 1e-12) << i;
    EXPECT_NEAR(mu[i].head<2>().norm(), 0, 1e-12) << i;
  }
  EXPECT_EQ(r.active_floors, 1);
  EXPECT_LT(r.wrench_residual, 1e-12);
}

// two cables cannot pull a moment about the line through their attach
// points: that part of the wrench is left out, the rest is made
TEST(CableForceSplit, TwoCablesMakeTheReachableWrench) {
  CableForceSplit split({Vec3(1, 0, 0), Vec3(-1, 0, 0)}, 1.0);
  std::vector<Vec3> mu(2);
  const auto r = split.split(Vec4(1, 0, 0, 0), Vec3(0, 0, 20), Vec3(3, 0, 0), mu);
  EXPECT_NEAR(r.wrench_residual, 3, 1e-9);
  EXPECT_LT((mu[0] - Vec3(0, 0, 10)).norm(), 1e-9);
  EXPECT_LT((mu[1] - Vec3(0, 0, 10)).norm(), 1e-9);
}

// random attitudes and wrenches, 3-D attach points: the result satisfies the
// optimality conditions of the convex QP (wrench made, floors kept, nu a
// combination of the wrench rows and the floors at the limit with
// non-negative weights), found here by an independent least-squares fit
TEST(CableForceSplit, KarushKuhnTuckerOnRandomCases) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<Vec3> rho = {Vec3(1, 0.2, -0.3), Vec3(-0.4, 1, 0.1), Vec3(-1, -0.5, 0.2), Vec3(0.3, -1, -0.1),
                                 Vec3(0.1, 0.1, 0.4)};
  const double floor = 10;
  CableForceSplit split(rho, floor);
  std::vector<Vec3> mu(5);
  int floors_seen = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec4 q = Vec4(1 + u(rng), 0.3 * u(rng), 0.3 * u(rng), u(rng)).normalized();
    const Vec3 F(8 * u(rng), 8 * u(rng), 60 + 10 * u(rng));
    const Vec3 M(30 * u(rng), 30 * u(rng), 5 * u(rng));
    const auto r = split.split(q, F, M, mu);
    ASSERT_TRUE(r.converged) << trial;
    floors_seen += r.active_floors;
    const Mat3 R = quat_to_rot(q);
    Vec3 f = Vec3::Zero(), m = Vec3::Zero();
    for (int i = 0; i < 5; ++i) {
      f += mu[i];
      m += rho[i].cross(R.transpose() * mu[i]);
      EXPECT_GE(mu[i].z(), floor - 1e-9) << trial;
    }
    ASSERT_LT((f - F).norm() + (m - M).norm(), 1e-8) << trial;
    // nu (load frame) = P^T l + sum over floors at the limit of k_i (up at cable i), k_i >= 0
    const Vec3 up = R.transpose() * Vec3::UnitZ();
    std::vector<int> at;
    for (int i = 0; i < 5; ++i) {
      if (mu[i].z() < floor + 1e-7) at.push_back(i);
    }
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(15, 6 + at.size());
    Eigen::VectorXd nu(15);
    for (int i = 0; i < 5; ++i) {
      B.block<3, 3>(3 * i, 0).setIdentity();
      B.block<3, 3>(3 * i, 3) = hat(rho[i]).transpose();
      nu.segment<3>(3 * i) = R.transpose() * mu[i];
    }
    for (size_t k = 0; k < at.size(); ++k) B.block<3, 1>(3 * at[k], 6 + k) = up;
    const Eigen::VectorXd c = B.colPivHouseholderQr().solve(nu);
    EXPECT_LT((B * c - nu).norm(), 1e-7) << trial;
    for (size_t k = 0; k < at.size(); ++k) EXPECT_GT(c[6 + k], -1e-7) << trial;
  }
  EXPECT_GT(floors_seen, 20);  // the floor was exercised
}

TEST(LoadWrench, AtTheReferenceItIsTheFeedforward) {
  const CooperativeParams p = square_team();
  LoadSetpoint r;
  r.a = Vec3(0.5, -0.2, 1.0);
  r.q = Vec4(0.9, 0.1, -0.3, 0.2).normalized();
  r.omega = Vec3(0.2, -0.1, 0.4);
  r.omega_dot = Vec3(0.3, 0.1, -0.2);
  LoadMeasurement x;
  x.q = r.q;
  x.omega = r.omega;
  const LoadWrench w = load_wrench(p, x, r);
  EXPECT_LT((w.force - p.load_mass * (r.a + Vec3(0, 0, 9.81))).norm(), 1e-12);
  // Euler's equation: J W_dot + W x J W
  const Vec3 J = p.load_inertia;
  const Vec3 euler = J.cwiseProduct(r.omega_dot) + r.omega.cross(J.cwiseProduct(r.omega));
  EXPECT_LT((w.moment - euler).norm(), 1e-12);
}

TEST(LoadWrench, PositionErrorIsClipped) {
  const CooperativeParams p = square_team();
  LoadSetpoint r;
  r.p = Vec3(10, 3, 5);
  LoadMeasurement x;
  const LoadWrench w = load_wrench(p, x, r);
  const double kp = p.load_mass * std::pow(p.gains.position_frequency, 2);
  const Vec3 pull = w.force - Vec3(0, 0, p.load_mass * 9.81);
  EXPECT_NEAR(pull.norm(), kp * p.gains.max_position_error, 1e-9);
  EXPECT_LT((pull.normalized() - r.p.normalized()).norm(), 1e-12);
}

// a rotation about a fixed axis with constant angular acceleration (body
// rate and acceleration parallel): the second difference of the attach
// point's path
TEST(AttachAcceleration, MatchesFiniteDifferences) {
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  const double w0 = 0.7, wd = -0.4;
  const Vec3 a(0.2, 0.1, -0.3), rho(0.7, -0.2, 0.1);
  const Vec4 q0 = Vec4(0.8, 0.2, 0.5, -0.1).normalized();
  auto attach = [&](double t) {
    const Vec3 p = 0.5 * a * t * t;
    const Vec4 q = quat_mul(q0, quat_exp(axis * (w0 * t + 0.5 * wd * t * t)));
    return Vec3(p + quat_to_rot(q) * rho);
  };
  LoadSetpoint r;
  r.a = a;
  r.q = q0;
  r.omega = w0 * axis;
  r.omega_dot = wd * axis;
  const double h = 1e-4;
  const Vec3 fd = (attach(h) - 2 * attach(0) + attach(-h)) / (h * h);
  EXPECT_LT((attach_acceleration(r, rho) - fd).norm(), 1e-5);
}

// at rest under the weight: vertical cables, each UAV a cable length straight
// above its attach point, holding the load's share and its cable
TEST(CooperativeController, HoverReferences) {
  const CooperativeParams p = square_team();
  CooperativeController c(p);
  CooperativeOutput out = c.make_output();
  LoadMeasurement x;
  x.p = Vec3(1, 2, 3);
  LoadSetpoint r;
  r.p = x.p;
  c.step(x, r, {0, 0, 0, 0}, out);
  const double share = p.load_mass * 9.81 / 4;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.tension[i], share, 1e-9);
    EXPECT_LT((out.cable_direction[i] - Vec3(0, 0, -1)).norm(), 1e-12);
    EXPECT_LT((out.uav[i].p - (x.p + p.attach[i] + Vec3(0, 0, 4))).norm(), 1e-12);
    EXPECT_LT((out.uav[i].cable_force - Vec3(0, 0, -share)).norm(), 1e-9);
  }
}

// the UAV's position error in its reference is the cable-direction error
// times the cable length: a UAV displaced along its cable's sphere sees it
TEST(CooperativeController, DirectionErrorIsThePositionError) {
  const CooperativeParams p = square_team();
  CooperativeController c(p);
  CooperativeOutput out = c.make_output();
  LoadMeasurement x;
  x.q = Vec4(0.95, 0.1, 0.2, 0.2).normalized();
  LoadSetpoint r;
  r.q = x.q;
  r.a = Vec3(1, 0, 0);
  c.step(x, r, {0, 0, 0, 0}, out);
  const Mat3 R = quat_to_rot(x.q);
  for (int i = 0; i < 4; ++i) {
    const Vec3 attach = x.p + R * p.attach[i];
    EXPECT_NEAR((out.uav[i].p - attach).norm(), 4.0, 1e-12);
    const Vec3 s = (attach - out.uav[i].p) / 4.0;
    EXPECT_LT((s - out.cable_direction[i]).norm(), 1e-12);
    EXPECT_LT((s + out.cable_force[i].normalized()).norm(), 1e-12);
  }
}

TEST(CooperativeParams, RefusesBadSettings) {
  CooperativeParams p = square_team();
  p.tension_floor = 0;
  EXPECT_THROW(CooperativeController{p}, std::invalid_argument);
  p = square_team();
  p.cable_length.pop_back();
  EXPECT_THROW(CooperativeController{p}, std::invalid_argument);
  p = square_team();
  p.gains.position_frequency = -1;
  EXPECT_THROW(CooperativeController{p}, std::invalid_argument);
}

}  // namespace
}  // namespace cablesim::controller
