// every analytic derivative of the NMPC against central finite differences,
// for 2, 4 and 10 cables at random states.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <functional>
#include <random>

#include "controller/nmpc/constraints.h"
#include "controller/nmpc/cost.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/uav_reference.h"
#include "tests/controller/nmpc/nmpc_test_utils.h"

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// central differences of f: R^nin -> R^nout around 0
MatrixXd fd_jacobian(int nin, int nout, const std::function<void(const VectorXd&, VectorXd&)>& f,
                     double h = 1e-6) {
  MatrixXd J(nout, nin);
  VectorXd d = VectorXd::Zero(nin), yp(nout), ym(nout);
  for (int k = 0; k < nin; ++k) {
    d.setZero();
    d[k] = h;
    f(d, yp);
    d[k] = -h;
    f(d, ym);
    J.col(k) = (yp - ym) / (2 * h);
  }
  return J;
}

// relative error with an absolute floor
double rel_err(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// dense ambient Jacobian [df/dx df/du] assembled from the block structure
MatrixXd dense_dynamics_jacobian(const DynamicsJacobian& J, const VectorXd& x, int n) {
  MatrixXd D = MatrixXd::Zero(nx(n), nx(n) + nu(n));
  const int ux = nx(n);
  D.block<3, 3>(kP, kV).setIdentity();
  D.block<4, 4>(kQ, kQ) = J.dq_dq;
  D.block<4, 3>(kQ, kW) = J.dq_dw;
  D.block<3, 4>(kW, kQ) = J.dw_dq;
  D.block<3, 3>(kW, kW) = J.dw_dw;
  for (int j = 0; j < n; ++j) {
    D.block<3, 3>(kV, s(j)) = J.dv_ds.middleCols<3>(3 * j);
    D.block<3, 3>(kW, s(j)) = J.dw_ds.middleCols<3>(3 * j);
    D.block<3, 1>(kV, ux + t(j)) = J.dv_dt.col(j);
    D.block<3, 1>(kW, ux + t(j)) = J.dw_dt.col(j);
    D.block<3, 3>(s(j), s(j)) = hat(x.segment<3>(r(j)));
    D.block<3, 3>(s(j), r(j)) = -hat(x.segment<3>(s(j)));
    D.block<3, 3>(r(j), rdot(j)).setIdentity();
    D.block<3, 3>(rdot(j), ux + c(j)).setIdentity();
  }
  return D;
}

MatrixXd dense_rk4_sensitivity(const Rk4Sensitivity& S, int n) {
  MatrixXd D = MatrixXd::Zero(nx(n), nx(n) + nu(n));
  D.topRows(13) = S.load;
  for (int j = 0; j < n; ++j) {
    D.block(s(j), s(j), 9, 9) = S.cable[j].leftCols<9>();
    D.block(s(j), nx(n) + c(j), 9, 3) = S.cable[j].rightCols<3>();
  }
  return D;
}

class Derivatives : public ::testing::TestWithParam<int> {};

}  // namespace

TEST(Manifold, RetractAndLocalCoordinatesAreInverse) {
  std::mt19937 rng(1);
  for (int n : {2, 4, 10}) {
    VectorXd x, u, y(nx(n)), dx(ntx(n)), back(ntx(n)), y2(nx(n));
    test::random_point(n, rng, x, u);
    dx = 0.3 * VectorXd::Random(ntx(n));
    retract(x, dx, y);
    EXPECT_NEAR(y.segment<4>(kQ).norm(), 1.0, 1e-14);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(y.segment<3>(s(i)).norm(), 1.0, 1e-14);
    local_coordinates(x, y, back);
    EXPECT_LT((back - dx).cwiseAbs().maxCoeff(), 1e-12);
    // and the other way round: y = x (+) (y (-) x), q up to sign
    test::random_point(n, rng, y, u);
    local_coordinates(x, y, back);
    retract(x, back, y2);
    if (y2.segment<4>(kQ).dot(y.segment<4>(kQ)) < 0) y2.segment<4>(kQ) *= -1;
    EXPECT_LT((y2 - y).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Manifold, RightJacobianInverseMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3 phi = 2.5 * test::random_unit(rng) * (0.1 + 0.1 * trial);
    const MatrixXd fd = fd_jacobian(3, 3, [&](const VectorXd& d, VectorXd& y) {
      y.head<3>() = quat_log(quat_mul(quat_exp(phi), quat_exp(Vec3(d))));
    });
    EXPECT_LT(rel_err(so3_right_jacobian_inv(phi), fd), 1e-8) << trial;
  }
  // small-angle branch
  const Vec3 tiny(1e-7, -2e-7, 3e-7);
  const MatrixXd fd = fd_jacobian(3, 3, [&](const VectorXd& d, VectorXd& y) {
    y.head<3>() = quat_log(quat_mul(quat_exp(tiny), quat_exp(Vec3(d))));
  }, 1e-5);
  EXPECT_LT(rel_err(so3_right_jacobian_inv(tiny), fd), 1e-8);
}

TEST_P(Derivatives, ContinuousDynamics) {
  const int n = GetParam();
  std::mt19937 rng(10 + n);
  const LoadCableModel model(test::random_model(n, rng));
  for (int trial = 0; trial < 3; ++trial) {
    VectorXd x, u;
    test::random_point(n, rng, x, u);
    x.segment<4>(kQ) *= 1.02;  // RK4 stage points are off the unit sphere
    DynamicsJacobian J(n);
    VectorXd f(nx(n));
    model.dynamics(x, u, f, &J);
    const MatrixXd fd = fd_jacobian(nx(n) + nu(n), nx(n), [&](const VectorXd& d, VectorXd& y) {
      y.resize(nx(n));
      model.dynamics(x + d.head(nx(n)), u + d.tail(nu(n)), y);
    });
    // the full matrix, so the structural zeros are checked too
    EXPECT_LT(rel_err(dense_dynamics_jacobian(J, x, n), fd), 1e-7) << "n " << n;
  }
}

TEST_P(Derivatives, DynamicsMatchNewtonEuler) {
  // load acceleration from the cable forces, written out independently
  const int n = GetParam();
  std::mt19937 rng(20 + n);
  const ModelParams mp = test::random_model(n, rng);
  const LoadCableModel model(mp);
  VectorXd x, u, f(nx(n));
  test::random_point(n, rng, x, u);
  model.dynamics(x, u, f);
  const Mat3 R = quat_to_rot(x.segment<4>(kQ));
  Vec3 force = mp.load_mass * mp.gravity, torque_world = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 fi = -u[t(i)] * x.segment<3>(s(i));  // cable pulls the load towards UAV i
    force += fi;
    torque_world += (R * mp.attach[i]).cross(fi);
  }
  EXPECT_LT((f.segment<3>(kV) - force / mp.load_mass).norm(), 1e-12);
  const Vec3 w = x.segment<3>(kW);
  const Vec3 wdot = mp.load_inertia.inverse() *
                    (R.transpose() * torque_world - w.cross(mp.load_inertia * w));
  EXPECT_LT((f.segment<3>(kW) - wdot).norm(), 1e-12);
}

TEST_P(Derivatives, Rk4MapSensitivities) {
  const int n = GetParam();
  std::mt19937 rng(30 + n);
  const LoadCableModel model(test::random_model(n, rng));
  for (int substeps : {1, 3}) {
    Rk4 rk4(model, substeps);
    VectorXd x, u, xn(nx(n));
    test::random_point(n, rng, x, u);
    Rk4Sensitivity S(n);
    rk4.integrate(x, u, 0.1, xn, &S);
    EXPECT_NEAR(xn.segment<4>(kQ).norm(), 1.0, 1e-14);
    const MatrixXd fd = fd_jacobian(nx(n) + nu(n), nx(n), [&](const VectorXd& d, VectorXd& y) {
      y.resize(nx(n));
      rk4.integrate(x + d.head(nx(n)), u + d.tail(nu(n)), 0.1, y);
    });
    EXPECT_LT(rel_err(dense_rk4_sensitivity(S, n), fd), 1e-7) << "n " << n << " substeps " << substeps;
  }
}

TEST(Rk4, ConvergesAtFourthOrder) {
  std::mt19937 rng(40);
  const LoadCableModel model(test::random_model(3, rng));
  VectorXd x, u;
  test::random_point(3, rng, x, u);
  VectorXd ref(nx(3)), coarse(nx(3)), fine(nx(3));
  // random states have fast rotations: steps of 12.5 ms and 6.25 ms are asymptotic
  Rk4(model, 512).integrate(x, u, 0.1, ref);
  Rk4(model, 8).integrate(x, u, 0.1, coarse);
  Rk4(model, 16).integrate(x, u, 0.1, fine);
  const double ratio = (coarse - ref).norm() / (fine - ref).norm();
  EXPECT_GT(ratio, 12.0);  // 16 for a fourth-order method
  EXPECT_LT(ratio, 20.0);
}

TEST_P(Derivatives, TangentShootingLinearization) {
  const int n = GetParam();
  std::mt19937 rng(50 + n);
  const LoadCableModel model(test::random_model(n, rng));
  Rk4 rk4(model, 1);
  TangentLinearization lin(n);
  VectorXd x, u, phi(nx(n)), gap(ntx(n));
  test::random_point(n, rng, x, u);
  Rk4Sensitivity S(n);
  rk4.integrate(x, u, 0.1, phi, &S);
  MatrixXd A = MatrixXd::Zero(ntx(n), ntx(n)), B = MatrixXd::Zero(ntx(n), nu(n));
  const auto fd_of = [&](const VectorXd& xnext) {
    return fd_jacobian(ntx(n) + nu(n), ntx(n), [&](const VectorXd& d, VectorXd& y) {
      VectorXd xp(nx(n)), yp(nx(n));
      y.resize(ntx(n));
      retract(x, d.head(ntx(n)), xp);
      rk4.integrate(xp, u + d.tail(nu(n)), 0.1, yp);
      local_coordinates(xnext, yp, y);
    });
  };
  // closed gap: every row is exact
  lin.compute(x, phi, phi, S, A, B, gap);
  EXPECT_LT(gap.cwiseAbs().maxCoeff(), 1e-14);
  MatrixXd fd = fd_of(phi);
  EXPECT_LT(rel_err(A, fd.leftCols(ntx(n))), 1e-7) << "n " << n;
  EXPECT_LT(rel_err(B, fd.rightCols(nu(n))), 1e-7) << "n " << n;
  // open gap: the load rows (incl. the quaternion log) stay exact
  VectorXd node(nx(n));
  retract(phi, 0.2 * VectorXd::Random(ntx(n)), node);
  lin.compute(x, node, phi, S, A, B, gap);
  VectorXd expect_gap(ntx(n));
  local_coordinates(node, phi, expect_gap);
  EXPECT_LT((gap - expect_gap).norm(), 1e-14);
  fd = fd_of(node);
  EXPECT_LT(rel_err(A.topRows(12), fd.topLeftCorner(12, ntx(n))), 1e-7);
  EXPECT_LT(rel_err(B.topRows(12), fd.topRightCorner(12, nu(n))), 1e-7);
}

TEST_P(Derivatives, UavKinematicsAreDerivativesAlongTheFlow) {
  // v_i and a_i are the time derivatives of p_i and v_i along the dynamics
  const int n = GetParam();
  std::mt19937 rng(60 + n);
  const ModelParams mp = test::random_model(n, rng);
  const LoadCableModel model(mp);
  VectorXd x, u, f(nx(n));
  test::random_point(n, rng, x, u);
  model.dynamics(x, u, f);
  const Vec3 vdot = f.segment<3>(kV), wdot = f.segment<3>(kW);
  const double h = 1e-6;
  VectorXd xp = x + h * f, xm = x - h * f, fp(nx(n)), fm(nx(n));
  model.dynamics(xp, u, fp);
  model.dynamics(xm, u, fm);
  for (int i = 0; i < n; ++i) {
    const UavKinematics k = uav_kinematics(mp, x, u, vdot, wdot, i);
    const UavKinematics kp = uav_kinematics(mp, xp, u, fp.segment<3>(kV), fp.segment<3>(kW), i);
    const UavKinematics km = uav_kinematics(mp, xm, u, fm.segment<3>(kV), fm.segment<3>(kW), i);
    EXPECT_LT((k.v - (kp.p - km.p) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((k.a - (kp.v - km.v) / (2 * h)).norm(), 1e-6);
    // Newton on the UAV: m_i a_i = f_i + t_i s_i + m_i g
    EXPECT_LT((mp.uav_mass[i] * k.a - (k.f + u[t(i)] * x.segment<3>(s(i)) +
                                       mp.uav_mass[i] * mp.gravity)).norm(), 1e-12);
  }
}

TEST_P(Derivatives, ConstraintJacobians) {
  const int n = GetParam();
  std::mt19937 rng(70 + n);
  const ModelParams mp = test::random_model(n, rng);
  const LoadCableModel model(mp);
  Constraints con(model, ConstraintParams{});
  for (bool terminal : {false, true}) {
    const int ng = con.rows(terminal);
    EXPECT_EQ(ng, terminal ? n + n * (n - 1) : 7 * n + n * (n - 1));
    VectorXd x, u, g(ng);
    test::random_point(n, rng, x, u);
    MatrixXd C = MatrixXd::Zero(ng, ntx(n)), D = MatrixXd::Zero(ng, nu(n));
    con.evaluate(x, u, terminal, g, &C, terminal ? nullptr : &D);
    // values without Jacobians agree
    VectorXd g2(ng);
    con.evaluate(x, u, terminal, g2, nullptr, nullptr);
    EXPECT_LT((g - g2).norm(), 1e-14);
    const int nin = ntx(n) + (terminal ? 0 : nu(n));
    const MatrixXd fd = fd_jacobian(nin, ng, [&](const VectorXd& d, VectorXd& y) {
      VectorXd xp(nx(n));
      y.resize(ng);
      retract(x, d.head(ntx(n)), xp);
      con.evaluate(xp, terminal ? u : VectorXd(u + d.tail(nu(n))), terminal, y, nullptr, nullptr);
    });
    EXPECT_LT(rel_err(C, fd.leftCols(ntx(n))), 1e-7) << "n " << n << " terminal " << terminal;
    if (!terminal) {
      EXPECT_LT(rel_err(D, fd.rightCols(nu(n))), 1e-7) << "n " << n;
    }

    // values written out independently from the UAV positions
    VectorXd f(nx(n));
    model.dynamics(x, u, f);
    const Mat3 R = quat_to_rot(x.segment<4>(kQ));
    int row = 0;
    for (int i = 0; i < n && !terminal; ++i) {
      const UavKinematics k = uav_kinematics(mp, x, u, f.segment<3>(kV), f.segment<3>(kW), i);
      EXPECT_NEAR(g[row + i], k.f.norm(), 1e-12);                        // thrust
      EXPECT_NEAR(g[row + n + i], k.f.dot(x.segment<3>(s(i))), 1e-12);   // sigma
    }
    if (!terminal) row += 2 * n;
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(g[row + i], (R.transpose() * x.segment<3>(s(i))).z(), 1e-14);
    row += n;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const Vec3 pi = x.segment<3>(kP) + R * mp.attach[i] - mp.cable_length[i] * x.segment<3>(s(i));
        const Vec3 pj = x.segment<3>(kP) + R * mp.attach[j] - mp.cable_length[j] * x.segment<3>(s(j));
        EXPECT_NEAR(g[row++], (pi - pj).cross(x.segment<3>(s(j))).norm(), 1e-12);
      }
    }
  }
}

TEST_P(Derivatives, TrackingCostGaussNewtonTerms) {
  const int n = GetParam();
  std::mt19937 rng(80 + n);
  const LoadCableModel model(test::random_model(n, rng));
  WeightParams w;
  w.p = 2, w.v = 3, w.q = 5, w.w = 7, w.s = 11, w.r = 13, w.rdot = 17, w.c = 19, w.t = 23;
  const TrackingCost cost(model, w);
  VectorXd x, u, xr, ur;
  test::random_point(n, rng, x, u);
  test::random_point(n, rng, xr, ur);
  const double scale = 0.1;
  // the residual as documented in cost.h, and its weights
  const int ny = 12 + 9 * n;
  VectorXd W(ny);
  W << Vec3::Constant(w.p), Vec3::Constant(w.v), Vec3::Constant(w.q), Vec3::Constant(w.w);
  for (int i = 0; i < n; ++i) W.segment<9>(12 + 9 * i) << Vec3::Constant(w.s), Vec3::Constant(w.r), Vec3::Constant(w.rdot);
  const auto residual = [&](const VectorXd& xx) {
    VectorXd y(ny);
    y.segment<3>(0) = xx.segment<3>(kP) - xr.segment<3>(kP);
    y.segment<3>(3) = xx.segment<3>(kV) - xr.segment<3>(kV);
    y.segment<3>(6) = quat_log(quat_mul(quat_conj(xr.segment<4>(kQ)), xx.segment<4>(kQ)));
    y.segment<3>(9) = xx.segment<3>(kW) - xr.segment<3>(kW);
    for (int i = 0; i < n; ++i) y.segment<9>(12 + 9 * i) = xx.segment<9>(s(i)) - xr.segment<9>(s(i));
    return y;
  };
  MatrixXd Q = MatrixXd::Zero(ntx(n), ntx(n)), R = MatrixXd::Zero(nu(n), nu(n));
  VectorXd q(ntx(n)), r(nu(n));
  const double vx = cost.state_terms(x, xr, scale, &Q, &q);
  const VectorXd y = residual(x);
  EXPECT_NEAR(vx, scale * y.dot(W.asDiagonal() * y), 1e-10 * std::abs(vx));
  EXPECT_NEAR(cost.state_terms(x, xr, scale, nullptr, nullptr), vx, 0.0);
  const MatrixXd J = fd_jacobian(ntx(n), ny, [&](const VectorXd& d, VectorXd& out) {
    VectorXd xp(nx(n));
    retract(x, d, xp);
    out = residual(xp);
  });
  EXPECT_LT(rel_err(Q, 2 * scale * J.transpose() * W.asDiagonal() * J), 1e-7);
  EXPECT_LT(rel_err(q, 2 * scale * J.transpose() * W.asDiagonal() * y), 1e-7);
  // gradient of the cost itself
  const MatrixXd grad = fd_jacobian(ntx(n), 1, [&](const VectorXd& d, VectorXd& out) {
    VectorXd xp(nx(n));
    retract(x, d, xp);
    out.resize(1);
    out[0] = cost.state_terms(xp, xr, scale, nullptr, nullptr);
  });
  EXPECT_LT(rel_err(q.transpose(), grad), 1e-7);
  // input terms
  const double vu = cost.input_terms(u, ur, scale, &R, &r);
  const MatrixXd gu = fd_jacobian(nu(n), 1, [&](const VectorXd& d, VectorXd& out) {
    out.resize(1);
    out[0] = cost.input_terms(u + d, ur, scale, nullptr, nullptr);
  });
  EXPECT_LT(rel_err(r.transpose(), gu), 1e-7);
  EXPECT_GT(vu, 0.0);
  for (int i = 0; i < n; ++i) {
    EXPECT_DOUBLE_EQ(R(c(i), c(i)), 2 * scale * w.c);
    EXPECT_DOUBLE_EQ(R(t(i), t(i)), 2 * scale * w.t);
  }
  EXPECT_DOUBLE_EQ((R - MatrixXd(R.diagonal().asDiagonal())).norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Cables, Derivatives, ::testing::Values(2, 4, 10));

TEST(UavReference, TrapezoidalBodyRate) {
  // constant body rate: q1 = q0 (x) Exp(omega dt); the trapezoidal estimate is 4 tan(theta/4)/dt
  std::mt19937 rng(90);
  const Vec4 q0 = Vec4(0.3, -0.2, 0.8, 0.1).normalized();
  const Vec3 omega(0.7, -1.1, 0.4);
  const double dt = 0.1, th = omega.norm() * dt;
  const Vec4 q1 = quat_mul(q0, quat_exp(omega * dt));
  const Vec3 est = trapezoid_body_rate(q0, q1, dt);
  EXPECT_LT((est - omega.normalized() * 4 * std::tan(th / 4) / dt).norm(), 1e-12);
  EXPECT_LT((est - omega).norm(), 1e-3 * omega.norm());
  // the double cover does not matter
  EXPECT_LT((trapezoid_body_rate(q0, -q1, dt) - est).norm(), 1e-12);
}

TEST(UavReference, AttitudeFromThrustAndHeading) {
  std::mt19937 rng(91);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 z = (test::random_unit(rng) + Vec3(0, 0, 1.2)).normalized();
    const double psi = -3.0 + 0.3 * trial;
    const Mat3 R = quat_to_rot(attitude_from_thrust(z, psi));
    EXPECT_LT((R.col(2) - z).norm(), 1e-12);
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-12);
    // body y is along z x e: body x lies in the plane of z and the heading, forward
    const Vec3 e(std::cos(psi), std::sin(psi), 0);
    EXPECT_LT((R.col(1) - z.cross(e).normalized()).norm(), 1e-12);
    EXPECT_GT(R.col(0).dot(e), 0.0);
  }
  // level thrust: attitude is the pure yaw psi
  const Vec4 q = attitude_from_thrust(Vec3::UnitZ(), 0.5);
  EXPECT_NEAR(quat_angle(q, Vec4(std::cos(0.25), 0, 0, std::sin(0.25))), 0.0, 1e-7);
}
