#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

#include "controller/geometric.h"

using namespace cablesim;
using namespace cablesim::controller;

namespace {

constexpr double kG = 9.81;

Vec4 random_quat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
}

Vec3 random_vec(std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

// the matrix form of the error: vee(R_e - R_e^T) / sqrt(1 + tr R_e)
Vec3 e_R_matrix(const Vec4& q, const Vec4& q_d) {
  const Mat3 Re = quat_to_rot(q_d).transpose() * quat_to_rot(q);
  return vee(Re - Re.transpose()) / std::sqrt(1.0 + Re.trace());
}

}  // namespace

// ---------------------------------------------------------------- SO(3) helpers

TEST(AttitudeError, ZeroOnlyAtTheGoalAndSignInvariant) {
  std::mt19937 rng(1);
  for (int t = 0; t < 200; ++t) {
    const Vec4 q = random_quat(rng), qd = random_quat(rng);
    const AttitudeError e0 = attitude_error(q, q);
    EXPECT_LT(e0.e_R.norm(), 1e-14);
    EXPECT_LT(e0.psi, 1e-14);
    // antipodal quaternions are the same rotation: the same error
    const AttitudeError e = attitude_error(q, qd);
    for (const auto& [a, b] : {std::pair<Vec4, Vec4>{q, -qd}, {-q, qd}, {-q, -qd}}) {
      const AttitudeError f = attitude_error(a, b);
      EXPECT_LT((f.e_R - e.e_R).norm(), 1e-14);
      EXPECT_NEAR(f.psi, e.psi, 1e-14);
    }
    // matches the matrix form (away from 180 deg)
    if (e.psi < 3.9) {
      EXPECT_LT((e.e_R - e_R_matrix(q, qd)).norm(), 1e-9);
    }
  }
}

TEST(AttitudeError, MagnitudeAndQuadraticBounds) {
  std::mt19937 rng(2);
  for (int t = 0; t < 200; ++t) {
    const Vec4 qd = random_quat(rng);
    const Vec3 axis = random_vec(rng).normalized();
    std::uniform_real_distribution<double> ang(0.0, M_PI);
    const double th = ang(rng);
    const Vec4 q = quat_mul(qd, quat_exp(th * axis));  // R = R_d exp(th axis)
    const AttitudeError e = attitude_error(q, qd);
    // |e_R| = 2 sin(th / 2) along the body-frame error axis, psi = 4 (1 - cos(th / 2))
    EXPECT_NEAR(e.e_R.norm(), 2 * std::sin(th / 2), 1e-12);
    EXPECT_LT((e.e_R - 2 * std::sin(th / 2) * axis).norm(), 1e-12);
    EXPECT_NEAR(e.psi, 4 * (1 - std::cos(th / 2)), 1e-12);
    // psi <= |e_R|^2 <= 2 psi, psi in [0, 4]
    EXPECT_LE(e.psi, e.e_R.squaredNorm() + 1e-12);
    EXPECT_LE(e.e_R.squaredNorm(), 2 * e.psi + 1e-12);
    EXPECT_LE(e.psi, 4.0);
  }
  // first order: e_R ~ the rotation vector, like the 2010 error vee(R_e - R_e^T) / 2
  const Vec4 qd = Vec4(0.3, -0.2, 0.5, 0.7).normalized();
  const Vec3 r(1e-3, -2e-3, 0.5e-3);
  const Vec4 q = quat_mul(qd, quat_exp(r));
  const Mat3 Re = quat_to_rot(qd).transpose() * quat_to_rot(q);
  EXPECT_LT((attitude_error(q, qd).e_R - r).norm(), 1e-8);
  EXPECT_LT((vee(Re - Re.transpose()) / 2 - r).norm(), 1e-8);
}

TEST(AttitudeError, UpsideDownHasFullError) {
  // a half turn about body x: the 2010 error vanishes, this one is maximal
  const Vec4 q(0, 1, 0, 0), qd(1, 0, 0, 0);
  const AttitudeError e = attitude_error(q, qd);
  EXPECT_NEAR(e.e_R.norm(), 2.0, 1e-14);
  EXPECT_NEAR(e.psi, 4.0, 1e-14);
  const Mat3 Re = quat_to_rot(q);
  EXPECT_LT(vee(Re - Re.transpose()).norm(), 1e-14);
  // either way round is shortest; the choice depends on the rotation only
  for (const Vec4& u : {Vec4(0, 1, 0, 0), Vec4(0, 0, -1, 0), Vec4(0, 0.6, -0.8, 0), Vec4(0, 0, 0.6, 0.8)}) {
    const AttitudeError a = attitude_error(u, qd), b = attitude_error(-u, qd);
    EXPECT_LT((a.e_R - b.e_R).norm(), 1e-15);
    EXPECT_NEAR(a.e_R.norm(), 2.0, 1e-14);
  }
}

TEST(AttitudeError, GradientOfPsiByFiniteDifferences) {
  // d/de psi(R exp(e eta), R_d) at e = 0 equals e_R . eta
  std::mt19937 rng(3);
  const double h = 1e-6;
  for (int t = 0; t < 100; ++t) {
    const Vec4 q = random_quat(rng), qd = random_quat(rng);
    const AttitudeError e = attitude_error(q, qd);
    if (e.psi > 3.99) continue;  // the sign switch at 180 deg is not differentiable
    const Vec3 eta = random_vec(rng);
    const double dp = (attitude_error(quat_mul(q, quat_exp(h * eta)), qd).psi -
                       attitude_error(quat_mul(q, quat_exp(-h * eta)), qd).psi) /
                      (2 * h);
    EXPECT_NEAR(dp, e.e_R.dot(eta), 1e-7);
  }
}

TEST(AttitudeError, ErrorDynamicsByFiniteDifferences) {
  // along q(t) = q0 exp(t w), q_d(t) = q_d0 exp(t w_d):
  // d psi/dt = e_R . e_w and d e_R/dt = (|q_e,w| I + hat(e_R) / 2) e_w
  std::mt19937 rng(4);
  const double h = 1e-6;
  for (int t = 0; t < 100; ++t) {
    const Vec4 q0 = random_quat(rng), qd0 = random_quat(rng);
    const Vec3 w = random_vec(rng, 3.0), wd = random_vec(rng, 3.0);
    const AttitudeError e = attitude_error(q0, qd0);
    if (e.psi > 3.99) continue;
    auto at = [&](double s) {
      return attitude_error(quat_mul(q0, quat_exp(s * w)), quat_mul(qd0, quat_exp(s * wd)));
    };
    const AttitudeError ep = at(h), em = at(-h);
    const Vec3 ew = angular_rate_error(q0, qd0, w, wd);
    // e_w = w - R^T R_d w_d
    EXPECT_LT((ew - (w - quat_to_rot(q0).transpose() * quat_to_rot(qd0) * wd)).norm(), 1e-12);
    const double abs_w = 1.0 - e.psi / 4.0;
    const Vec3 de = (abs_w * Mat3::Identity() + 0.5 * hat(e.e_R)) * ew;
    EXPECT_LT(((ep.e_R - em.e_R) / (2 * h) - de).norm(), 1e-7);
    EXPECT_NEAR((ep.psi - em.psi) / (2 * h), e.e_R.dot(ew), 1e-7);
  }
}

TEST(DesiredAttitude, FrameAndRateByFiniteDifferences) {
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int t = 0; t < 100; ++t) {
    // smooth force and heading histories
    const Vec3 b0 = Vec3(0, 0, 10) + random_vec(rng, 6.0), b1 = random_vec(rng, 5.0),
               b2 = random_vec(rng, 5.0);
    const Vec3 h0 = Vec3(1, 0, 0) + random_vec(rng, 0.5), h1 = random_vec(rng, 1.0);
    auto b = [&](double s) { return Vec3(b0 + b1 * s + b2 * s * s); };
    auto hh = [&](double s) { return Vec3(h0 + h1 * s); };
    Mat3 R, Rp, Rm;
    Vec3 w, dummy;
    ASSERT_TRUE(desired_attitude(b(0), b1, hh(0), h1, R, w));
    ASSERT_TRUE(desired_attitude(b(h), b1 + 2 * b2 * h, hh(h), h1, Rp, dummy));
    ASSERT_TRUE(desired_attitude(b(-h), b1 - 2 * b2 * h, hh(-h), h1, Rm, dummy));
    // a rotation with b3 along b and b1 in the plane of h and b3, toward h
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((R.col(2) - b0.normalized()).norm(), 1e-12);
    EXPECT_NEAR(R.col(1).dot(hh(0)), 0.0, 1e-12);
    EXPECT_GT(R.col(0).dot(hh(0)), 0.0);
    // omega_d = vee(R^T dR/dt)
    const Mat3 W = R.transpose() * (Rp - Rm) / (2 * h);
    EXPECT_LT((vee(W) - w).norm(), 1e-6) << t;
    EXPECT_LT((W + W.transpose()).norm(), 1e-6);
  }
  // degenerate inputs are refused
  Mat3 R;
  Vec3 w;
  EXPECT_FALSE(desired_attitude(Vec3::Zero(), Vec3::Zero(), Vec3::UnitX(), Vec3::Zero(), R, w));
  EXPECT_FALSE(desired_attitude(Vec3::UnitX(), Vec3::Zero(), Vec3(2, 0, 0), Vec3::Zero(), R, w));
}

TEST(LimitTilt, ConeKeepsVerticalAndRateByFiniteDifferences) {
  const double max_tilt = 1.0, h = 1e-6;
  Vec3 bl, bl_dot;
  // inside: unchanged
  EXPECT_EQ(limit_tilt(Vec3(1, 2, 10), Vec3(3, 4, 5), max_tilt, bl, bl_dot), Tilt::inside);
  EXPECT_LT((bl - Vec3(1, 2, 10)).norm(), 1e-15);
  EXPECT_LT((bl_dot - Vec3(3, 4, 5)).norm(), 1e-15);
  // pointing down: nothing to follow
  EXPECT_EQ(limit_tilt(Vec3(1, 0, -2), Vec3(1, 1, 1), max_tilt, bl, bl_dot), Tilt::downward);
  EXPECT_EQ(bl.norm() + bl_dot.norm(), 0.0);
  // outside: on the cone, vertical part kept, horizontal direction kept
  std::mt19937 rng(6);
  for (int t = 0; t < 100; ++t) {
    const Vec3 b0 = Vec3(0, 0, 5) + random_vec(rng, 3.0), b1 = random_vec(rng, 4.0);
    const Vec3 b = b0 + Vec3(20 * std::cos(t), 20 * std::sin(t), 0);
    ASSERT_EQ(limit_tilt(b, b1, max_tilt, bl, bl_dot), Tilt::limited);
    EXPECT_NEAR(std::acos(bl.normalized().z()), max_tilt, 1e-12);
    EXPECT_NEAR(bl.z(), b.z(), 1e-15);
    EXPECT_NEAR(bl.x() * b.y() - bl.y() * b.x(), 0.0, 1e-12);
    EXPECT_GT(bl.x() * b.x() + bl.y() * b.y(), 0.0);
    Vec3 bp, bm, dummy;
    limit_tilt(b + h * b1, b1, max_tilt, bp, dummy);
    limit_tilt(b - h * b1, b1, max_tilt, bm, dummy);
    EXPECT_LT(((bp - bm) / (2 * h) - bl_dot).norm(), 1e-7);
  }
}

// ---------------------------------------------------------------- parameters

TEST(GeometricParams, DefaultsValidAndBadFieldsNamed) {
  Params p;
  EXPECT_NO_THROW(p.validate());
  auto message = [](const Params& q) {
    try {
      q.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::pair<std::string, void (*)(Params&)> cases[] = {
      {"inner_loop.rate", [](Params& q) { q.rate = 0; }},
      {"inner_loop.gains.kx", [](Params& q) { q.gains.kx = -1; }},
      {"inner_loop.gains.kv", [](Params& q) { q.gains.kv = NAN; }},
      {"inner_loop.gains.kR", [](Params& q) { q.gains.kR = 0; }},
      {"inner_loop.gains.kw", [](Params& q) { q.gains.kw = -0.1; }},
      {"inner_loop.max_tilt", [](Params& q) { q.max_tilt = M_PI / 2; }},
      {"uav.mass", [](Params& q) { q.vehicle.mass = 0; }},
      {"uav.inertia[2]", [](Params& q) { q.vehicle.inertia.z() = 0; }},
      {"uav.arm_length", [](Params& q) { q.vehicle.arm_length = INFINITY; }},
      {"uav.rotor_max_thrust", [](Params& q) { q.vehicle.rotor_max_thrust = 0; }},
      {"uav.rotor_max_thrust", [](Params& q) { q.vehicle.mass = 5.0; }},  // cannot hover
      {"uav.yaw_moment_coefficient", [](Params& q) { q.vehicle.yaw_moment_coefficient = 0; }},
  };
  for (const auto& [field, spoil] : cases) {
    Params q;
    spoil(q);
    EXPECT_NE(message(q).find(field), std::string::npos) << field << ": " << message(q);
    EXPECT_THROW(GeometricController c(q), std::invalid_argument);
  }
  EXPECT_EQ(parse_mode("attitude"), Mode::attitude);
  EXPECT_EQ(parse_mode(to_string(Mode::position)), Mode::position);
  try {
    parse_mode("velocity");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inner_loop.mode"), std::string::npos);
  }
}

// ---------------------------------------------------------------- controller

TEST(GeometricController, HoverEquilibrium) {
  GeometricController c{Params()};
  State x;
  x.p = Vec3(1, 2, 3);
  x.q = quat_exp(Vec3(0, 0, 0.7));
  Reference r;
  r.p = x.p;
  r.yaw = 0.7;
  Output out;
  EXPECT_EQ(c.step(x, r, out), Status::ok);
  EXPECT_NEAR(out.thrust_cmd, kG, 1e-12);
  EXPECT_LT(out.moment_cmd.norm(), 1e-12);
  EXPECT_LT((out.allocation.rotor_thrust - Vec4::Constant(kG / 4)).norm(), 1e-12);
  EXPECT_LT(quat_angle(out.q_d, x.q), 1e-7);
  EXPECT_LT(out.omega_d.norm(), 1e-12);
}

TEST(GeometricController, CableForceFeedforwardBalancesTheCable) {
  Params p;
  GeometricController c(p);
  // a slanted cable pulling the UAV down and sideways
  Reference r;
  r.p = Vec3(0.5, 0, 2);
  r.cable_force = 9.0 * Vec3(0.3, -0.2, -1.0).normalized();
  State x;
  x.p = r.p;
  Output out;
  c.step(x, r, out);
  // fly the desired attitude: thrust plus cable plus weight is then zero
  x.q = out.q_d;
  c.step(x, r, out);
  const Vec3 net = out.thrust_cmd * quat_to_rot(x.q).col(2) + r.cable_force +
                   p.vehicle.mass * Vec3(0, 0, -kG);
  EXPECT_LT(net.norm(), 1e-9);
  EXPECT_LT(out.e_R.norm(), 1e-9);
  EXPECT_LT(out.omega_d.norm(), 1e-9);  // a static request needs no rate
}

TEST(GeometricController, PositionModeForceLaw) {
  Params p;
  GeometricController c(p);
  State x;
  x.p = Vec3(0.1, -0.2, 1.0);
  x.v = Vec3(0.3, 0.1, -0.2);
  Reference r;
  r.p = Vec3(0, 0, 1.2);
  r.v = Vec3(0.1, 0, 0);
  r.a = Vec3(0.5, -0.3, 0.2);
  r.cable_force = Vec3(0.1, 0.2, -3.0);
  r.yaw = 0.4;
  Output out;
  c.step(x, r, out);
  x.q = out.q_d;  // thrust axis on the desired force
  c.step(x, r, out);
  const Gains& k = p.gains;
  const Vec3 b = -k.kx * (x.p - r.p) - k.kv * (x.v - r.v) + p.vehicle.mass * (r.a + Vec3(0, 0, kG)) -
                 r.cable_force;
  EXPECT_LT((out.thrust_cmd * quat_to_rot(x.q).col(2) - b).norm(), 1e-9);
  // heading: body x in the plane of the yaw direction and the thrust axis, toward it
  const Mat3 Rd = quat_to_rot(out.q_d);
  const Vec3 h(std::cos(0.4), std::sin(0.4), 0.0);
  EXPECT_NEAR(Rd.col(0).dot(Rd.col(2).cross(h)), 0.0, 1e-9);
  EXPECT_GT(Rd.col(0).dot(h), 0.9);
}

TEST(GeometricController, PositionModeRateFeedforwardByFiniteDifferences) {
  // closed-loop consistent history: the position error obeys m e'' = -kx e - kv e',
  // the attitude is the desired one, so the model acceleration is the true one;
  // omega_d must then be the rate of the desired attitude.
  Params p;
  const Gains& k = p.gains;
  const double m = p.vehicle.mass;
  const double sigma = -k.kv / (2 * m), nu = std::sqrt(k.kx / m - sigma * sigma);
  const Vec3 A(0.3, -0.2, 0.1), B(0.1, 0.25, -0.15);
  auto err = [&](double t, int d) {  // d-th derivative of e^{sigma t}(A cos nu t + B sin nu t)
    std::complex<double> lam(sigma, nu);
    const std::complex<double> z = std::pow(lam, d) * std::exp(lam * t);
    return Vec3(A * z.real() + B * z.imag());
  };
  auto ref_at = [&](double t) {
    Reference r;
    r.p = Vec3(std::sin(t), std::cos(2 * t), 0.3 * t * t);
    r.v = Vec3(std::cos(t), -2 * std::sin(2 * t), 0.6 * t);
    r.a = Vec3(-std::sin(t), -4 * std::cos(2 * t), 0.6);
    r.j = Vec3(-std::cos(t), 8 * std::sin(2 * t), 0.0);
    r.yaw = 0.2 + 0.5 * t;
    r.yaw_rate = 0.5;
    r.cable_force = Vec3(0.2, -0.1, -4.0);
    return r;
  };
  auto step_at = [&](double t, Output& out) {
    GeometricController c(p);
    const Reference r = ref_at(t);
    State x;
    x.p = r.p + err(t, 0);
    x.v = r.v + err(t, 1);
    c.step(x, r, out);
    x.q = out.q_d;
    c.step(x, r, out);
  };
  const double h = 1e-5;
  for (double t : {0.0, 0.4, 1.1}) {
    Output o, op, om;
    step_at(t, o);
    step_at(t + h, op);
    step_at(t - h, om);
    const Mat3 R = quat_to_rot(o.q_d);
    const Mat3 W = R.transpose() * (quat_to_rot(op.q_d) - quat_to_rot(om.q_d)) / (2 * h);
    EXPECT_LT((vee(W) - o.omega_d).norm(), 1e-6) << t;
    EXPECT_GT(o.omega_d.norm(), 0.1);  // a real rate, not a trivial zero
  }
}

TEST(GeometricController, AttitudeModeTracksAndFeedsForward) {
  Params p;
  p.mode = Mode::attitude;
  GeometricController c(p);
  const Mat3 J = p.vehicle.inertia.asDiagonal();
  Reference r;
  r.thrust = 11.0;
  r.q_d = Vec4(0.9, 0.1, -0.2, 0.3).normalized();
  r.omega_d = Vec3(0.4, -0.3, 0.8);
  r.omega_dot_d = Vec3(1.0, 2.0, -0.5);
  State x;
  x.q = r.q_d;
  x.omega = r.omega_d;
  Output out;
  c.step(x, r, out);
  // on the reference: pure feedforward J w_dot_d + w x J w
  EXPECT_NEAR(out.thrust_cmd, 11.0, 1e-15);
  EXPECT_LT(out.e_R.norm(), 1e-12);
  EXPECT_LT(out.e_w.norm(), 1e-12);
  EXPECT_LT((out.moment_cmd - (J * *r.omega_dot_d + x.omega.cross(J * x.omega))).norm(), 1e-12);
  // off the reference: the PD part pushes back
  x.q = quat_mul(r.q_d, quat_exp(Vec3(0.1, 0, 0)));
  x.omega = r.omega_d;
  Output off;
  c.step(x, r, off);
  EXPECT_LT(off.moment_cmd.x() - out.moment_cmd.x(), -0.1);
}

TEST(GeometricController, AntipodalQuaternionsGiveTheSameMoment) {
  Params p;
  p.mode = Mode::attitude;
  GeometricController c(p);
  std::mt19937 rng(9);
  for (int t = 0; t < 50; ++t) {
    Reference r;
    r.thrust = 10;
    r.q_d = random_quat(rng);
    r.omega_d = random_vec(rng);
    State x;
    x.q = random_quat(rng);
    x.omega = random_vec(rng, 2.0);
    Output a, b;
    c.step(x, r, a);
    r.q_d = -r.q_d;
    x.q = -x.q;
    c.step(x, r, b);
    EXPECT_LT((a.moment_cmd - b.moment_cmd).norm(), 1e-12);
    r.q_d = -r.q_d;
    c.step(x, r, b);
    EXPECT_LT((a.moment_cmd - b.moment_cmd).norm(), 1e-12);
  }
}

TEST(GeometricController, SaturatedStepsAreCounted) {
  Params p;
  p.mode = Mode::attitude;
  GeometricController c(p);
  State x;
  Reference r;
  r.thrust = 9.81;
  Output out;
  EXPECT_EQ(c.step(x, r, out), Status::ok);
  // thrust beyond four rotors and a big yaw error: clipped and counted every step
  r.thrust = 60.0;
  r.q_d = quat_exp(Vec3(0, 0, 1.5));
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c.step(x, r, out), Status::saturated);
  EXPECT_TRUE(out.allocation.thrust_adjusted);
  EXPECT_TRUE(out.allocation.yaw_reduced);
  EXPECT_NEAR(out.allocation.thrust, 48.0, 1e-9);
  EXPECT_EQ(c.counters().steps, 6u);
  EXPECT_EQ(c.counters().saturated, 5u);
  EXPECT_EQ(c.counters().thrust_adjusted, 5u);
  EXPECT_EQ(c.counters().yaw_reduced, 5u);
  c.reset();
  EXPECT_EQ(c.counters().saturated, 0u);
}

TEST(GeometricController, InvalidAndDegenerateInputs) {
  GeometricController c{Params()};
  State x;
  Reference r;
  Output out;
  // free-fall request: no force direction, the last thrust axis is held
  r.a = Vec3(0, 0, -kG);
  EXPECT_EQ(c.step(x, r, out), Status::degenerate);
  EXPECT_LT(quat_angle(out.q_d, Vec4(1, 0, 0, 0)), 1e-7);
  EXPECT_TRUE(out.allocation.rotor_thrust.allFinite());
  // heading along the thrust axis: the last heading is held
  r.a.setZero();
  r.heading = Vec3(0, 0, 1);
  EXPECT_EQ(c.step(x, r, out), Status::degenerate);
  EXPECT_LT(quat_angle(out.q_d, Vec4(1, 0, 0, 0)), 1e-7);
  // non-finite state: rotors off
  x.v.x() = NAN;
  EXPECT_EQ(c.step(x, r, out), Status::invalid_input);
  EXPECT_EQ(out.allocation.rotor_thrust.norm(), 0.0);
  EXPECT_EQ(c.counters().invalid_input, 1u);
  EXPECT_EQ(c.counters().degenerate, 2u);
}

TEST(GeometricController, TiltLimitedWithoutTurningOver) {
  Params p;
  GeometricController c(p);
  State x;
  Reference r;
  Output out;
  // far to the side: the desired attitude stops at max_tilt, the climb force is kept
  r.p = Vec3(-20, 0, 0);
  c.step(x, r, out);
  const Mat3 Rd = quat_to_rot(out.q_d);
  EXPECT_NEAR(std::acos(Rd(2, 2)), p.max_tilt, 1e-9);
  EXPECT_LT(Rd(0, 2), 0.0);
  EXPECT_EQ(c.counters().tilt_limited, 1u);
  // far below: no upside-down attitude (the last thrust axis is held), no thrust
  c.reset();
  r.p = Vec3(0, 0, -5);
  EXPECT_EQ(c.step(x, r, out), Status::degenerate);
  EXPECT_LT(quat_angle(out.q_d, x.q), 1e-7);
  EXPECT_NEAR(out.thrust_cmd, 0.0, 1e-15);
}
