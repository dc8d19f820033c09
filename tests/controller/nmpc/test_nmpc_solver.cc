// the NMPC on the paper's 4-UAV problem: full SQP convergence, RTI against it,
// UAV references along the solution, status codes, fallbacks.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>

#include "controller/nmpc/constraints.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/paper_problem.h"
#include "controller/nmpc/test_access.h"
#include "controller/qp/ocp_qp.h"

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::VectorXd;

namespace {

// the paper's set point with a 9.8 N tension reference on every cable
Reference paper_reference(const NmpcParams& p) { return nmpc::paper_reference(p, 9.8); }

// max over the nodes of the tangent inf-norm distance between two predictions
double trajectory_distance(const Nmpc& a, const Nmpc& b) {
  VectorXd d(ntx(a.num_cables()));
  double m = 0.0;
  for (int k = 0; k <= a.nodes(); ++k) {
    local_coordinates(a.state(k), b.state(k), d);
    m = std::max(m, d.cwiseAbs().maxCoeff());
  }
  for (int k = 0; k < a.nodes(); ++k)
    m = std::max(m, (a.input(k) - b.input(k)).cwiseAbs().maxCoeff());
  return m;
}

// the converged full-SQP solution of the paper's problem from rest (shared)
class PaperProblem : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    NmpcParams p = paper_params();
    p.solver.mode = SolverMode::sqp;
    p.solver.max_iterations = 400;
    sqp_ = new Nmpc(p);
    sqp_->prepare(paper_reference(p));
    stats_ = sqp_->feedback(rest_state(4));
  }
  static void TearDownTestSuite() { delete sqp_; }
  static Nmpc* sqp_;
  static SolveStats stats_;
};
Nmpc* PaperProblem::sqp_ = nullptr;
SolveStats PaperProblem::stats_;

}  // namespace

TEST_F(PaperProblem, FullSqpConvergesFromRest) {
  const SolveStats& st = stats_;
  std::printf("sqp from rest: %s, %d SQP iterations, %d QP iterations, KKT %.3g, cost %.6g, "
              "violation %.3g, %.2f s\n",
              to_string(st.status), st.sqp_iterations, st.qp_iterations, st.kkt_residual, st.cost,
              st.max_violation, st.feedback_time_s);
  ASSERT_EQ(st.status, SolveStatus::success);
  EXPECT_LT(st.kkt_residual, 1e-6);
  EXPECT_GT(st.sqp_iterations, 1);
  // with the default penalties the soft constraints hold (exact penalty)
  EXPECT_LT(st.max_violation, 1e-6);
  // the prediction starts at the measured state, the quaternion and the
  // cables stay unit, and the load heads for the reference
  const VectorXd x0 = rest_state(4);
  VectorXd d(ntx(4));
  local_coordinates(sqp_->state(0), x0, d);
  EXPECT_LT(d.norm(), 1e-9);
  for (int k = 0; k <= 20; ++k) {
    EXPECT_NEAR(sqp_->state(k).segment<4>(kQ).norm(), 1.0, 1e-12);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(sqp_->state(k).segment<3>(s(i)).norm(), 1.0, 1e-12);
  }
  const Vec3 target(10, 3, 5);
  EXPECT_LT((sqp_->state(20).segment<3>(kP) - target).norm(), 0.6 * target.norm());
  EXPECT_LT(quat_angle(sqp_->state(20).segment<4>(kQ), paper_target_attitude()),
            0.5 * quat_angle(Vec4(1, 0, 0, 0), paper_target_attitude()));
  // the shooting gaps are closed: the nodes follow the RK4 map
  const NmpcParams& p = sqp_->params();
  const LoadCableModel model(p.model);
  Rk4 rk4(model, p.solver.rk4_substeps);
  VectorXd xn(nx(4)), gap(ntx(4));
  for (int k = 0; k < 20; ++k) {
    rk4.integrate(sqp_->state(k), sqp_->input(k), sqp_->dt(), xn);
    local_coordinates(sqp_->state(k + 1), xn, gap);
    EXPECT_LT(gap.cwiseAbs().maxCoeff(), 1e-7) << k;
  }
  // a converged solver returns at once for the same state (0 iterations)
  sqp_->prepare(paper_reference(p));
  const SolveStats again = sqp_->feedback(x0);
  EXPECT_EQ(again.status, SolveStatus::success);
  EXPECT_EQ(again.sqp_iterations, 0);
}

// both real-time schemes, iterated at the first state, are the SQP: the
// classic one (a QP solved per step) and the interior-point one (one Newton
// step per step) with its barrier floor below the SQP's tolerance. with the
// default floor the interior-point iteration stops at the barrier solution,
// within the floor's bias of the SQP's.
void real_time_iteration_against_sqp(const Nmpc& sqp, SolverMode mode, double barrier_min,
                                     double tol, double kkt_tol) {
  NmpcParams p = paper_params();
  p.solver.mode = mode;
  p.solver.barrier_min = barrier_min;
  const Reference ref = paper_reference(p);
  const VectorXd x0 = rest_state(4);

  // first step from rest: one Gauss-Newton QP from the hold guess
  Nmpc rti(p);
  rti.prepare(ref);
  SolveStats st = rti.feedback(x0);
  ASSERT_EQ(st.status, SolveStatus::success);
  EXPECT_EQ(st.sqp_iterations, 1);
  const double d_first = trajectory_distance(rti, sqp);
  std::printf("%s first step: distance to the sqp solution %.3g (first input %.3g)\n",
              to_string(mode), d_first, (rti.input(0) - sqp.input(0)).cwiseAbs().maxCoeff());

  // iterating the step (prepare + feedback at the same state)
  double d = d_first;
  int steps = 1, newton_steps = 0;
  while (d > tol && steps < 400) {
    rti.prepare(ref);
    st = rti.feedback(x0);
    ASSERT_EQ(st.status, SolveStatus::success);
    newton_steps += !st.restarted;
    d = trajectory_distance(rti, sqp);
    ++steps;
  }
  std::printf("%s (barrier floor %g) at the first state: distance %.3g after %d steps (%d not "
              "restarted), KKT %.3g\n",
              to_string(mode), barrier_min, d, steps, newton_steps, st.kkt_residual);
  EXPECT_LT(d, tol);

  // warm-started at the solution, one step stays there (fixed point of the
  // prepare / feedback split)
  rti.prepare(ref);
  st = rti.feedback(x0);
  EXPECT_FALSE(st.restarted);
  EXPECT_LT(trajectory_distance(rti, sqp), tol);
  EXPECT_LT(st.kkt_residual, kkt_tol);
}

TEST_F(PaperProblem, RealTimeIterationAgainstFullSqp) {
  const double floor = SolverParams{}.barrier_min;
  real_time_iteration_against_sqp(*sqp_, SolverMode::rti_qp, floor, 1e-6, 1e-5);
  real_time_iteration_against_sqp(*sqp_, SolverMode::rti, 1e-11, 1e-6, 1e-5);
  real_time_iteration_against_sqp(*sqp_, SolverMode::rti, floor, 2e-3, 0.1);
}

TEST_F(PaperProblem, UavReferencesAlongTheSolution) {
  const NmpcParams& p = sqp_->params();
  const LoadCableModel model(p.model);
  VectorXd f(nx(4));
  const double dt = sqp_->dt();
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k <= 20; ++k) {
      const UavReference& r = sqp_->uav_reference(i, k);
      const VectorXd& x = sqp_->state(k);
      const VectorXd& u = sqp_->input(std::min(k, 19));
      // kinematic constraint, thrust equation, attitude, cable force
      const Mat3 R = quat_to_rot(x.segment<4>(kQ));
      const Vec3 pi = x.segment<3>(kP) + R * p.model.attach[i] - 4.0 * x.segment<3>(s(i));
      EXPECT_LT((r.p - pi).norm(), 1e-12);
      model.dynamics(x, u, f);
      const UavKinematics kin = uav_kinematics(p.model, x, u, f.segment<3>(kV), f.segment<3>(kW), i);
      EXPECT_LT((r.thrust * r.z - kin.f).norm(), 1e-9);
      EXPECT_LT((quat_to_rot(r.q).col(2) - r.z).norm(), 1e-9);
      EXPECT_LT((r.cable_force - u[t(i)] * x.segment<3>(s(i))).norm(), 1e-12);
      // position mode consistency: p_i(k+1) - p_i(k) is the trapezoid of v
      if (k < 20) {
        const UavReference& r1 = sqp_->uav_reference(i, k + 1);
        EXPECT_LT((r1.p - r.p - 0.5 * dt * (r.v + r1.v)).norm(), 0.05) << i << " " << k;
      }
      // interpolation hits the nodes
      const UavReference ri = sqp_->uav_reference_at(i, k * dt);
      EXPECT_LT((ri.p - r.p).norm(), 1e-9);
      EXPECT_LT(quat_angle(ri.q, r.q), 1e-6);
      EXPECT_NEAR(ri.thrust, r.thrust, 1e-9);
    }
    // body rates integrate back to the attitudes: q(k+1) = q(k) (x) Exp(omega dt) + O(theta^3)
    for (int k = 0; k < 20; ++k) {
      const UavReference& a = sqp_->uav_reference(i, k);
      const UavReference& b = sqp_->uav_reference(i, k + 1);
      const double th = quat_angle(a.q, b.q);
      const Vec4 pred = quat_mul(a.q, quat_exp(a.omega * dt));
      EXPECT_LT(quat_angle(pred, b.q), th * th * th / 24 + 1e-9) << i << " " << k;
    }
    EXPECT_LT((sqp_->uav_reference(i, 20).omega - sqp_->uav_reference(i, 19).omega).norm(), 1e-15);
    // between nodes
    const UavReference mid = sqp_->uav_reference_at(i, 5.5 * dt);
    const UavReference& a = sqp_->uav_reference(i, 5);
    const UavReference& b = sqp_->uav_reference(i, 6);
    EXPECT_NEAR(mid.thrust, 0.5 * (a.thrust + b.thrust), 1e-9);
    EXPECT_LT((mid.p - 0.5 * (a.p + b.p)).norm(), 0.125 * dt * (a.v - b.v).norm() + 1e-9);
    EXPECT_NEAR(quat_angle(mid.q, a.q), 0.5 * quat_angle(a.q, b.q), 1e-6);
    EXPECT_LT((mid.omega - a.omega).norm(), 1e-15);
  }
}

TEST(NmpcShift, MovesThePredictionByOneNode) {
  NmpcParams p = paper_params();
  p.horizon = 1.0;
  p.nodes = 10;
  p.solver.mode = SolverMode::sqp;
  p.solver.max_iterations = 400;
  Nmpc nmpc(p);
  Reference ref(p);
  ref.set_constant(Vec3(1, 0.5, 0.5), Vec4(1, 0, 0, 0), 9.8);
  nmpc.prepare(ref);
  ASSERT_EQ(nmpc.feedback(rest_state(4)).status, SolveStatus::success);
  std::vector<VectorXd> before;
  for (int k = 0; k <= 10; ++k) before.push_back(nmpc.state(k));
  const UavReference u3 = nmpc.uav_reference(1, 3);
  nmpc.shift();
  VectorXd d(ntx(4));
  for (int k = 0; k < 10; ++k) {
    local_coordinates(before[k + 1], nmpc.state(k), d);
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-7) << k;
  }
  EXPECT_LT((nmpc.uav_reference(1, 2).p - u3.p).norm(), 1e-6);
  // half a node: the state between the nodes, from the model
  nmpc.shift(0.5 * nmpc.dt());
  const LoadCableModel model(p.model);
  Rk4 rk4(model, 1);
  VectorXd mid(nx(4));
  rk4.integrate(before[1], nmpc.input(0), 0.5 * nmpc.dt(), mid);
  local_coordinates(mid, nmpc.state(0), d);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-7);
}

// rti: a shift by whole nodes moves the multipliers and slacks along with
// the states (node k takes node k + 1's; the terminal node keeps its own
// rows), those of the update the last feedback left pending included: a
// controller whose update was completed before the shift ends with the same
// iterate as one that shifts with it pending
TEST(NmpcShift, MovesTheMultipliersByOneNode) {
  const NmpcParams p = ring_params(4);
  Nmpc a(p), b(p);
  Reference ref(p);
  ref.set_constant(Vec3(2, -1, 1.5), Vec4(0.9, 0.2, -0.1, 0.4).normalized(), 9.81);
  const LoadCableModel model(p.model);
  Rk4 plant(model, 4);
  VectorXd x = rest_state(4), xn(x.size());
  for (int step = 0; step < 6; ++step) {
    a.prepare(ref);
    b.prepare(ref);
    ASSERT_EQ(a.feedback(x).status, SolveStatus::success) << step;
    ASSERT_EQ(b.feedback(x).status, SolveStatus::success) << step;
    plant.integrate(x, a.input(0), a.dt() / 4, xn);
    x = xn;
    a.shift(a.dt() / 4);  // the multipliers stay: the update stays pending
    b.shift(b.dt() / 4);
  }
  const qp::OcpQpSolution before = NmpcTestAccess::qp_iterate(a);  // completes a's update
  a.shift();
  b.shift();
  const qp::OcpQpSolution& sa = NmpcTestAccess::qp_iterate(a);
  const qp::OcpQpSolution& sb = NmpcTestAccess::qp_iterate(b);
  const int N = p.nodes;
  for (int k = 0; k < N; ++k) {
    EXPECT_TRUE(sa.pi[k] == sb.pi[k]) << k;
    EXPECT_TRUE(sa.pi[k] == before.pi[std::min(k + 1, N - 1)]) << k;
  }
  for (int k = 0; k <= N; ++k) {
    const int j = k < N - 1 ? k + 1 : k;  // the terminal node has its own rows
    for (auto m : {&qp::OcpQpSolution::lam_lg, &qp::OcpQpSolution::lam_ug, &qp::OcpQpSolution::tl,
                   &qp::OcpQpSolution::tu, &qp::OcpQpSolution::sl, &qp::OcpQpSolution::su,
                   &qp::OcpQpSolution::lam_sl, &qp::OcpQpSolution::lam_su}) {
      EXPECT_TRUE((sa.*m)[k] == (sb.*m)[k]) << k;
      EXPECT_TRUE((sa.*m)[k] == (before.*m)[j]) << k;
    }
  }
  // the multipliers are not all zero (the test compares something)
  EXPECT_GT(before.lam_ug[0].cwiseAbs().maxCoeff() + before.lam_lg[0].cwiseAbs().maxCoeff(), 1e-6);
}

// --- status codes and fallbacks -------------------------------------------------

namespace {

NmpcParams small_problem() {
  NmpcParams p = paper_params();
  p.horizon = 1.0;
  p.nodes = 10;
  return p;
}

// a point near the rest state, on the way to the reference
VectorXd moved_state(double dz) {
  VectorXd x = rest_state(4);
  x[kP + 2] = dz;
  x[kV + 2] = 0.2;
  return x;
}

}  // namespace

TEST(NmpcStatus, NanStateIsReportedAndTheControllerRecovers) {
  const NmpcParams p = small_problem();
  Nmpc nmpc(p);
  const Reference ref = paper_reference(p);
  VectorXd bad = rest_state(4);
  bad[kV] = std::numeric_limits<double>::quiet_NaN();
  // nothing known yet: no fallback possible
  nmpc.prepare(ref);
  SolveStats st = nmpc.feedback(bad);
  EXPECT_EQ(st.status, SolveStatus::nan_detected);
  EXPECT_EQ(st.fallback, Fallback::none);
  EXPECT_EQ(st.sqp_iterations, 0);
  // first good measurement
  st = nmpc.feedback(rest_state(4));
  EXPECT_EQ(st.status, SolveStatus::success);
  EXPECT_EQ(st.fallback, Fallback::none);
  EXPECT_EQ(st.consecutive_failures, 0);
  // NaN in flight, then good again
  nmpc.shift();
  nmpc.prepare(ref);
  st = nmpc.feedback(bad);
  EXPECT_EQ(st.status, SolveStatus::nan_detected);
  EXPECT_EQ(st.fallback, Fallback::shifted_previous);
  EXPECT_TRUE(nmpc.state(3).allFinite());
  nmpc.shift();
  nmpc.prepare(ref);
  st = nmpc.feedback(moved_state(0.05));
  EXPECT_EQ(st.status, SolveStatus::success);
  EXPECT_EQ(st.fallback, Fallback::none);
  EXPECT_NEAR(nmpc.state(0)[kP + 2], 0.05, 1e-12);
  // a degenerate quaternion is invalid as well
  VectorXd zero_q = rest_state(4);
  zero_q.segment<4>(kQ).setZero();
  EXPECT_EQ(nmpc.feedback(zero_q).status, SolveStatus::nan_detected);
  EXPECT_EQ(nmpc.reset(zero_q), SolveStatus::nan_detected);
}

// reset() forgets the flight so far: from it the controller flies as one
// constructed at that moment, bit for bit (shifts of a quarter node keep
// the multipliers at their nodes, so the update of the last feedback is
// still pending at the reset, see qp::OcpQpOptions::rt_defer_update)
TEST(NmpcStatus, ResetFliesAsANewController) {
  const NmpcParams p = ring_params(4);
  Nmpc flown(p);
  Reference ref(p);
  ref.set_constant(Vec3(2, -1, 1.5), Vec4(0.9, 0.2, -0.1, 0.4).normalized(), 9.81);
  const LoadCableModel model(p.model);
  Rk4 plant(model, 4);
  VectorXd x = rest_state(4), xn(x.size());
  const auto fly = [&](Nmpc& nmpc) {
    plant.integrate(x, nmpc.input(0), nmpc.dt() / 4, xn);
    x = xn;
    nmpc.shift(nmpc.dt() / 4);
  };
  for (int step = 0; step < 8; ++step) {
    flown.prepare(ref);
    ASSERT_EQ(flown.feedback(x).status, SolveStatus::success) << step;
    fly(flown);
  }
  Nmpc fresh(p);
  ASSERT_EQ(flown.reset(x), SolveStatus::success);
  ASSERT_EQ(fresh.reset(x), SolveStatus::success);
  const VectorXd x_reset = x;
  for (int step = 0; step < 4; ++step) {
    flown.prepare(ref);
    fresh.prepare(ref);
    const SolveStats a = flown.feedback(x), b = fresh.feedback(x);
    ASSERT_EQ(a.status, SolveStatus::success) << step;
    EXPECT_EQ(a.qp_iterations, b.qp_iterations) << step;
    EXPECT_EQ(a.kkt_residual, b.kkt_residual) << step;
    for (int k = 0; k < p.nodes; ++k)
      EXPECT_TRUE(flown.state(k) == fresh.state(k) && flown.input(k) == fresh.input(k)) << step << " " << k;
    fly(flown);
    fresh.shift(fresh.dt() / 4);
  }
  EXPECT_GT((x - x_reset).norm(), 1e-3);  // the steps after the reset flew somewhere
}

TEST(NmpcStatus, NanReferenceIsReported) {
  const NmpcParams p = small_problem();
  Nmpc nmpc(p);
  Reference ref = paper_reference(p);
  ASSERT_EQ(nmpc.prepare(ref), SolveStatus::success);
  ASSERT_EQ(nmpc.feedback(rest_state(4)).status, SolveStatus::success);
  ref.u[4][t(2)] = std::numeric_limits<double>::infinity();
  nmpc.shift();
  EXPECT_EQ(nmpc.prepare(ref), SolveStatus::nan_detected);
  EXPECT_EQ(nmpc.feedback(moved_state(0.01)).status, SolveStatus::nan_detected);
  nmpc.shift();
  EXPECT_EQ(nmpc.prepare(paper_reference(p)), SolveStatus::success);
  EXPECT_EQ(nmpc.feedback(moved_state(0.02)).status, SolveStatus::success);
}

TEST(NmpcStatus, ContradictoryBoundsAreInfeasibleUntilCorrected) {
  const NmpcParams p = small_problem();
  Nmpc nmpc(p);
  const Reference ref = paper_reference(p);
  nmpc.prepare(ref);
  ASSERT_EQ(nmpc.feedback(rest_state(4)).status, SolveStatus::success);
  ConstraintParams bad = p.constraints;
  bad.tension.min = 30.0;
  bad.tension.max = 20.0;
  nmpc.set_constraint_bounds(bad);
  nmpc.shift();
  nmpc.prepare(ref);
  SolveStats st = nmpc.feedback(moved_state(0.01));
  EXPECT_EQ(st.status, SolveStatus::infeasible);
  EXPECT_EQ(st.fallback, Fallback::shifted_previous);
  // NaN bounds are contradictory too
  bad = p.constraints;
  bad.thrust.max = std::numeric_limits<double>::quiet_NaN();
  nmpc.set_constraint_bounds(bad);
  EXPECT_EQ(nmpc.feedback(moved_state(0.01)).status, SolveStatus::infeasible);
  // corrected: back to normal (the bounds apply at the next QP build)
  nmpc.set_constraint_bounds(p.constraints);
  nmpc.shift();
  nmpc.prepare(ref);
  st = nmpc.feedback(moved_state(0.02));
  EXPECT_EQ(st.status, SolveStatus::success);
  EXPECT_EQ(st.fallback, Fallback::none);
  // a tighter valid bound is honoured by the solution (soft, exact penalty)
  ConstraintParams tight = p.constraints;
  tight.tension.max = 12.0;
  nmpc.set_constraint_bounds(tight);
  for (int it = 0; it < 3; ++it) {
    nmpc.prepare(ref);
    st = nmpc.feedback(moved_state(0.02));
  }
  ASSERT_EQ(st.status, SolveStatus::success);
  for (int k = 0; k < nmpc.nodes(); ++k)
    for (int i = 0; i < 4; ++i) EXPECT_LT(nmpc.input(k)[t(i)], 12.0 + 1e-3) << k;
}

TEST(NmpcStatus, IterationCapIsReported) {
  NmpcParams p = small_problem();
  p.solver.mode = SolverMode::sqp;
  p.solver.max_iterations = 1;
  Nmpc nmpc(p);
  const Reference ref = paper_reference(p);
  nmpc.prepare(ref);
  SolveStats st = nmpc.feedback(rest_state(4));
  EXPECT_EQ(st.status, SolveStatus::max_iterations);
  EXPECT_EQ(st.sqp_iterations, 1);
  // the capped iterate is still used, and the next steps keep improving it
  EXPECT_EQ(st.fallback, Fallback::none);
  const double kkt1 = st.kkt_residual;
  for (int it = 0; it < 40; ++it) {
    nmpc.prepare(ref);
    st = nmpc.feedback(rest_state(4));
    EXPECT_EQ(st.status, SolveStatus::max_iterations);
  }
  EXPECT_LT(st.kkt_residual, kkt1);
}

TEST(NmpcStatus, QpFailureIsReported) {
  NmpcParams p = small_problem();
  p.solver.qp_max_iterations = 1;
  Nmpc nmpc(p);
  nmpc.prepare(paper_reference(p));
  const SolveStats st = nmpc.feedback(rest_state(4));
  EXPECT_EQ(st.status, SolveStatus::qp_failure);
  EXPECT_EQ(st.qp_status, 1);  // qp::OcpQpStatus::max_iterations
  // the measurement is known: the load is held at its pose
  EXPECT_EQ(st.fallback, Fallback::hold_pose);
}

TEST(NmpcFallback, ShiftedPreviousThenHoldThenRecovery) {
  NmpcParams p = small_problem();
  p.solver.fallback_steps = 2;
  Nmpc nmpc(p);
  const Reference ref = paper_reference(p);
  nmpc.prepare(ref);
  const VectorXd x_good = moved_state(0.0);
  ASSERT_EQ(nmpc.feedback(x_good).status, SolveStatus::success);
  std::vector<VectorXd> sol;
  for (int k = 0; k <= nmpc.nodes(); ++k) sol.push_back(nmpc.state(k));

  VectorXd bad = x_good;
  bad[kP] = std::numeric_limits<double>::quiet_NaN();
  VectorXd d(ntx(4));
  // steps 1, 2: the previous solution, one node further each time
  for (int f = 1; f <= 2; ++f) {
    nmpc.shift();
    nmpc.prepare(ref);
    const SolveStats st = nmpc.feedback(bad);
    EXPECT_EQ(st.status, SolveStatus::nan_detected);
    EXPECT_EQ(st.fallback, Fallback::shifted_previous) << f;
    EXPECT_EQ(st.consecutive_failures, f);
    local_coordinates(sol[f], nmpc.state(0), d);
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-6) << f;
  }
  // steps 3, 4: hold the load at rest at the last measured pose
  for (int f = 3; f <= 4; ++f) {
    nmpc.shift();
    nmpc.prepare(ref);
    const SolveStats st = nmpc.feedback(bad);
    EXPECT_EQ(st.fallback, Fallback::hold_pose) << f;
    EXPECT_EQ(st.consecutive_failures, f);
    for (int k = 0; k <= nmpc.nodes(); ++k) {
      EXPECT_LT((nmpc.state(k).segment<3>(kP) - x_good.segment<3>(kP)).norm(), 1e-12);
      EXPECT_LT(nmpc.state(k).segment<3>(kV).norm(), 1e-12);
      EXPECT_LT(quat_angle(nmpc.state(k).segment<4>(kQ), x_good.segment<4>(kQ)), 1e-9);
    }
    // static tensions carry the load: sum t_i = m g for vertical cables
    double sum_t = 0;
    for (int i = 0; i < 4; ++i) sum_t += nmpc.input(0)[t(i)];
    EXPECT_NEAR(sum_t, 4.0 * 9.81, 1e-3);
    // the UAVs hover above the attach points
    for (int i = 0; i < 4; ++i) {
      const UavReference& r = nmpc.uav_reference(i, 5);
      EXPECT_LT(r.v.norm(), 1e-12);
      EXPECT_NEAR(r.thrust, 1.0 * 9.81 + 9.81, 1e-3);
      EXPECT_LT((r.z - Vec3::UnitZ()).norm(), 1e-9);
    }
  }
  // a good measurement again: normal operation from the measured state
  nmpc.shift();
  nmpc.prepare(ref);
  const VectorXd x_new = moved_state(0.3);
  const SolveStats st = nmpc.feedback(x_new);
  EXPECT_EQ(st.status, SolveStatus::success);
  EXPECT_EQ(st.fallback, Fallback::none);
  EXPECT_EQ(st.consecutive_failures, 0);
  local_coordinates(x_new, nmpc.state(0), d);
  EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(NmpcFallback, ZeroFallbackStepsHoldsAtOnce) {
  NmpcParams p = small_problem();
  p.solver.fallback_steps = 0;
  Nmpc nmpc(p);
  nmpc.prepare(paper_reference(p));
  ASSERT_EQ(nmpc.feedback(moved_state(0.0)).status, SolveStatus::success);
  VectorXd bad = moved_state(0.0);
  bad[kW] = std::numeric_limits<double>::infinity();
  nmpc.shift();
  nmpc.prepare(paper_reference(p));
  EXPECT_EQ(nmpc.feedback(bad).fallback, Fallback::hold_pose);
}

TEST(NmpcParams, ValidationNamesTheField) {
  const auto message = [](const NmpcParams& p) {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  NmpcParams p = paper_params();
  EXPECT_EQ(message(p), "");
  NmpcParams q = p;
  q.model.cable_length.pop_back();
  EXPECT_NE(message(q).find("model.cable_length"), std::string::npos);
  q = p;
  q.constraints.tension.max = 1.0;
  EXPECT_NE(message(q).find("constraints.tension.max"), std::string::npos);
  q = p;
  q.constraints.cable_z.s_z_max = 0.1;
  EXPECT_NE(message(q).find("constraints.cable_z.s_z_max"), std::string::npos);
  q = p;
  q.weights.t = 0.0;
  EXPECT_NE(message(q).find("weights.t"), std::string::npos);
  q = p;
  q.model.load_inertia(0, 0) = -1.0;
  EXPECT_NE(message(q).find("model.load_inertia"), std::string::npos);
  q = p;
  q.nodes = 0;
  EXPECT_NE(message(q).find("nodes"), std::string::npos);
  q = p;
  q.constraints.distance.slack.quadratic = 0.0;
  EXPECT_NE(message(q).find("constraints.distance.slack.quadratic"), std::string::npos);
  q = p;
  q.solver.restart_floor = -0.1;
  EXPECT_NE(message(q).find("solver.restart_floor"), std::string::npos);
  EXPECT_THROW(Nmpc{q}, std::invalid_argument);
}

// a measured UAV-cable distance below its bound (UAV 0 moved 0.5 m towards
// cable 1: 0.91 m from its line) is not forced back within the first interval
// when the state-only rows start at 0.2 s, node 2 (state_free_time).
TEST(NmpcConstraints, StateRowsStartAtStateFreeTime) {
  const auto solve = [](double free_time, double* distance_at_1) {
    NmpcParams p = small_problem();
    p.constraints.state_free_time = free_time;
    Nmpc nmpc(p);
    Reference ref(p);
    ref.set_constant(Vec3::Zero(), Vec4(1, 0, 0, 0), 9.81);
    VectorXd x = rest_state(4);
    x.segment<3>(s(0)) = Vec3(0.5, 0.0, -4.0).normalized();
    nmpc.prepare(ref);
    const SolveStats st = nmpc.feedback(x);
    EXPECT_EQ(st.status, SolveStatus::success);
    // distance of UAV 0 from the line of cable 1 at node 1
    const VectorXd& x1 = nmpc.state(1);
    const Vec3 s0 = x1.segment<3>(s(0)), s1 = x1.segment<3>(s(1));
    const Vec3 rd = p.model.attach[0] - p.model.attach[1];  // attitude stays ~identity
    *distance_at_1 = (rd.cross(s1) - 4.0 * s0.cross(s1)).norm();
  };
  double d1_strict = 0, d1_spread = 0;
  solve(0.1, &d1_strict);
  solve(0.2, &d1_spread);
  // enforced at node 1: the first interval pushes the distance further up
  EXPECT_GT(d1_strict, d1_spread + 1e-4);
  // the measurement itself is never counted as a violation of the plan
  NmpcParams p = small_problem();
  p.constraints.state_free_time = p.horizon + 1.0;
  Nmpc free_rows(p);
  Reference ref(p);
  ref.set_constant(Vec3::Zero(), Vec4(1, 0, 0, 0), 9.81);
  VectorXd x = rest_state(4);
  x.segment<3>(s(0)) = Vec3(0.5, 0.0, -4.0).normalized();
  free_rows.prepare(ref);
  const SolveStats st = free_rows.feedback(x);
  EXPECT_EQ(st.status, SolveStatus::success);
  EXPECT_LT(st.max_violation, 1e-3);
}

// the state-only rows are free for the same time whatever the grid: 2 nodes
// at dt = 0.1 s, 4 at 0.05 s, none at 0, all of them beyond the horizon
TEST(NmpcConstraints, StateFreeTimeIsATimeNotACountOfNodes) {
  NmpcParams p = small_problem();  // h = 1 s
  const auto free_nodes = [&](int nodes, double t) {
    p.nodes = nodes;
    p.constraints.state_free_time = t;
    return Nmpc(p).state_free_nodes();
  };
  EXPECT_EQ(free_nodes(10, 0.2), 2);
  EXPECT_EQ(free_nodes(20, 0.2), 4);
  EXPECT_EQ(free_nodes(40, 0.2), 8);
  EXPECT_EQ(free_nodes(10, 0.25), 3);
  EXPECT_EQ(free_nodes(10, 0.0), 0);
  EXPECT_EQ(free_nodes(10, 5.0), 11);
  p.constraints.state_free_time = -0.1;
  EXPECT_THROW(Nmpc{p}, std::invalid_argument);
}

// the QP blocks are written entry by entry and never cleared: they must stay
// inside the structure the NMPC declared to the QP solver at construction.
// checked at every step of a closed loop on the nominal model (the plant
// moved by RK4 with the first input) that flies from rest to a tilted,
// turned pose, for several team sizes and the rti and sqp modes
TEST(NmpcStructure, QpDataStayInTheDeclaredStructure) {
  for (const int n : {2, 4, 7})
    for (const SolverMode mode : {SolverMode::rti, SolverMode::sqp}) {
      NmpcParams p = ring_params(n);
      p.solver.mode = mode;
      p.solver.max_iterations = 3;
      Nmpc nmpc(p);
      EXPECT_EQ(NmpcTestAccess::structure_violations(nmpc), 0);
      Reference ref(p);
      ref.set_constant(Vec3(2, -1, 1.5), Vec4(0.9, 0.2, -0.1, 0.4).normalized(), 9.81);
      const LoadCableModel model(p.model);
      Rk4 rk4(model, p.solver.rk4_substeps);
      VectorXd x = rest_state(n), xn(nx(n));
      for (int step = 0; step < 80; ++step) {
        nmpc.prepare(ref);
        const SolveStats st = nmpc.feedback(x);
        ASSERT_NE(st.status, SolveStatus::qp_failure) << "n " << n << " step " << step;
        ASSERT_NE(st.status, SolveStatus::nan_detected) << "n " << n << " step " << step;
        ASSERT_EQ(NmpcTestAccess::structure_violations(nmpc), 0) << "n " << n << " step " << step;
        rk4.integrate(x, nmpc.input(0), nmpc.dt(), xn);
        x = xn;
        nmpc.shift();
      }
      // the flight went somewhere: the load moved and turned
      EXPECT_GT(x.segment<3>(kP).norm(), 0.5) << "n " << n;
      EXPECT_GT(quat_angle(x.segment<4>(kQ), Vec4(1, 0, 0, 0)), 0.1) << "n " << n;
    }
}

// rti: prepare() builds the QP data inside the backward pass of its Newton
// system (node by node, from N to 0; nodes 0..N-1 in one set of blocks
// swapped into the data, which are rebuilt when a later solve needs them),
// after the update of each node's multipliers the last feedback deferred; a
// feedback() without prepare() completes that update, builds the data, then
// prepares. both take the same steps, also after a kick to the load that
// needs preparations with more Newton systems and restarts
TEST(NmpcRealTime, LinearisationInThePreparationTakesTheSameSteps) {
  NmpcParams p = ring_params(4);
  Nmpc fused(p), apart(p);
  Reference ref(p);
  ref.set_constant(Vec3(2, -1, 1.5), Vec4(0.9, 0.2, -0.1, 0.4).normalized(), 9.81);
  fused.prepare(ref);
  apart.prepare(ref);
  VectorXd x = rest_state(4), xn(x.size());
  const LoadCableModel model(p.model);
  Rk4 plant(model, 4);
  int restarts = 0, more_newton = 0;
  for (int step = 0; step < 30; ++step) {
    if (step == 12) x.segment<3>(kV) += Vec3(1.5, -1.0, 0.5);  // a kick
    if (step > 0) fused.prepare(ref);  // apart: its feedback linearises
    const SolveStats a = fused.feedback(x), b = apart.feedback(x);
    restarts += a.restarted;
    more_newton += step > 0 && !a.restarted && a.qp_iterations > 1;
    ASSERT_EQ(a.status, SolveStatus::success) << "step " << step;
    EXPECT_EQ(a.qp_iterations, b.qp_iterations) << "step " << step;
    EXPECT_EQ(a.kkt_residual, b.kkt_residual) << "step " << step;
    EXPECT_NEAR(a.cost, b.cost, 1e-12 * b.cost) << "step " << step;  // summed in another order
    for (int k = 0; k < fused.nodes(); ++k) {
      EXPECT_TRUE(fused.state(k) == apart.state(k)) << "step " << step << " node " << k;
      EXPECT_TRUE(fused.input(k) == apart.input(k)) << "step " << step << " node " << k;
    }
    // a quarter node: the multipliers stay at their nodes, so the update
    // the feedback left pending is still to be done when apart linearises
    plant.integrate(x, fused.input(0), fused.dt() / 4, xn);
    x = xn;
    fused.shift(fused.dt() / 4);
    apart.shift(apart.dt() / 4);
  }
  EXPECT_GT(restarts, 0);
  EXPECT_GT(more_newton, 0);
}

// rti: the QPs that replace a short step start from the multipliers of the
// iterate, each raised to solver.restart_floor (0: a cold start). on the
// bench's flight (the paper's manoeuvre on the nominal model, 4 UAVs) the
// re-centred warm start needs fewer interior-point iterations per restart
// and flies the same
TEST(NmpcRealTime, RestartsFromTheLiftedMultipliersTakeFewerIterations) {
  struct Flight {
    int restarts = 0, restart_iterations = 0;
    VectorXd x;
  };
  const auto fly = [](double floor) {
    NmpcParams p = ring_params(4);
    p.solver.restart_floor = floor;
    Nmpc nmpc(p);
    Reference ref(p);
    ref.set_constant(paper_target_position(), paper_target_attitude(), p.model.load_mass * 9.81 / 4);
    const LoadCableModel model(p.model);
    Rk4 plant(model, 4);
    Flight f;
    f.x = rest_state(4);
    VectorXd xn(f.x.size());
    for (int step = 0; step < 300; ++step) {
      nmpc.prepare(ref);
      const SolveStats st = nmpc.feedback(f.x);
      EXPECT_EQ(st.status, SolveStatus::success) << "floor " << floor << " step " << step;
      if (st.restarted) {
        ++f.restarts;
        f.restart_iterations += st.qp_iterations;
      }
      plant.integrate(f.x, nmpc.input(0), 0.01, xn);
      f.x = xn;
      nmpc.shift(0.01);
    }
    return f;
  };
  const Flight cold = fly(0.0), warm = fly(0.1);
  ASSERT_GT(cold.restarts, 10);
  ASSERT_GT(warm.restarts, 10);
  const double per_cold = double(cold.restart_iterations) / cold.restarts;
  const double per_warm = double(warm.restart_iterations) / warm.restarts;
  std::printf("restarts: cold %d, %.1f iterations each; warm %d, %.1f each\n", cold.restarts, per_cold,
              warm.restarts, per_warm);
  EXPECT_LT(per_warm, 0.95 * per_cold);
  // the same flight: the load within 1 cm and 1 degree of each other after 3 s
  EXPECT_LT((warm.x.segment<3>(kP) - cold.x.segment<3>(kP)).norm(), 0.01);
  EXPECT_LT(quat_angle(warm.x.segment<4>(kQ), cold.x.segment<4>(kQ)), 1.0 * M_PI / 180);
}

// the phases reported by prepare() are parts of it: the linearisation in
// every mode, the backward passes of the Newton systems in rti only
TEST(NmpcStats, PreparationPhasesArePartsOfIt) {
  for (const SolverMode mode : {SolverMode::rti, SolverMode::sqp}) {
    NmpcParams p = ring_params(4);
    p.solver.mode = mode;
    p.solver.max_iterations = 3;
    Nmpc nmpc(p);
    Reference ref(p);
    ref.set_constant(Vec3(2, -1, 1.5), Vec4(0.9, 0.2, -0.1, 0.4).normalized(), 9.81);
    const VectorXd x = rest_state(4);
    for (int step = 0; step < 5; ++step) {
      nmpc.prepare(ref);
      const SolveStats st = nmpc.stats();
      if (step > 0) {  // the first prepare() has no iterate to linearise at
        EXPECT_GT(st.linearize_time_s, 0.0) << to_string(mode) << " step " << step;
        EXPECT_LE(st.linearize_time_s + st.factor_time_s, st.prepare_time_s) << "step " << step;
        if (mode == SolverMode::rti)
          EXPECT_GT(st.factor_time_s, 0.0) << "step " << step;
        else
          EXPECT_EQ(st.factor_time_s, 0.0) << "step " << step;
      }
      nmpc.feedback(x);
      nmpc.shift();
    }
  }
}
