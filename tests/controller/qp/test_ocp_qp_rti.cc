// tests of the OCP QP solver's real-time step (prepare / feedback): one
// Newton step, the stage writer, the deferred update, bad data.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "controller/qp/ocp_qp.h"
#include "tests/controller/qp/ocp_qp_test_util.h"

namespace cablesim::qp::test {
namespace {

// a QP is solved by one Newton step: prepared at one x0, fed back another, the
// step must be the exact solution at the second (the x_0 gain of stage 0)
TEST(OcpQpRealTime, OneStepSolvesUnconstrainedQpAtTheFedBackState) {
  unsigned seed = 501;
  for (bool arrow : {false, true})
    for (const Size& z : kSizes) {
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, 0, 0);
      OcpQpData qp(d);
      Rng rng(seed++);
      random_dynamics_cost(d, qp, rng, false, arrow);
      const VectorXd x0 = qp.x0;
      qp.x0 = x0 + rng.vec(d.nx[0]);  // the prediction the step is prepared at
      OcpQpSolver solver(d, tight());
      OcpQpSolution s(d);
      ASSERT_EQ(solver.prepare(qp, s), OcpQpStatus::success);
      ASSERT_EQ(solver.feedback(x0, s), OcpQpStatus::success);
      EXPECT_EQ(solver.stats().iterations, 1);
      EXPECT_EQ(solver.stats().step_length, 1.0);
      qp.x0 = x0;
      expect_matches_dense(d, s, dense_solve(d, qp, {}), 1e-6);
    }
}

// the QP of kn with x0 moved (so the active set changes), solved into s: the
// start point of the real-time tests below
OcpQpData solve_neighbour(const Known& kn, unsigned seed, OcpQpSolver& solver, OcpQpSolution& s) {
  OcpQpData pred = kn.qp;
  Rng rng(seed);
  pred.x0 = kn.qp.x0 + rng.vec(static_cast<int>(kn.qp.x0.size()), 0.1);
  EXPECT_EQ(solver.solve(pred, s), OcpQpStatus::success);
  return pred;
}

// repeated real-time steps converge to the solution of QPs with active hard
// and soft rows: started from the solution of a neighbouring QP (x0 moved,
// so the active set changes), solved only to the barrier floor, each step
// prepared at the x_0 of the iterate (as the NMPC does: its linearisation
// point) and fed back the true x0. the floor is lowered once the active set
// has settled (one step per call does not need more than 20 of each).
TEST(OcpQpRealTime, RepeatedStepsConvergeToTheKnownSolution) {
  unsigned seed = 601;
  for (bool arrow : {false, true})
    for (const Size& z : kSizes) {
      if (z.ng == 0) continue;
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
      const Known kn = make_known(d, seed++, true, true, true, arrow);
      OcpQpOptions o;
      o.rt_mu_min = o.tol_complementarity = 1e-3;
      OcpQpSolver solver(d, o);
      OcpQpSolution s(d);
      OcpQpData pred = solve_neighbour(kn, seed, solver, s);
      for (int step = 0; step < 40; ++step) {
        if (step == 20) {
          o.rt_mu_min = 1e-13;
          solver.set_options(o);
        }
        pred.x0 = s.x[0];
        ASSERT_EQ(solver.prepare(pred, s), OcpQpStatus::success) << "step " << step;
        ASSERT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success) << "step " << step;
      }
      expect_matches_known(kn, s, 1e-6);
      EXPECT_GT(solver.stats().step_length, 0.99) << "nx " << z.nx;
    }
}

// the lagrangian gradient is linear in the primal and dual variables, so a
// Newton step of length alpha leaves (1 - alpha) of it: checks the step of
// every multiplier, the dynamics' ones included (taken from the next stage's
// stationarity). started from the solution of a neighbouring QP (active hard
// and soft rows), one step at the prepared x0; the residual of the new point
// is that of the next prepare()
TEST(OcpQpRealTime, StepScalesTheStationarityResidual) {
  unsigned seed = 701;
  for (bool arrow : {false, true})
    for (const Size& z : kSizes) {
      if (z.ng == 0) continue;
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
      const Known kn = make_known(d, seed++, false, true, true, arrow);
      OcpQpOptions o;
      o.tol_complementarity = 1e-3;
      OcpQpSolver solver(d, o);
      OcpQpSolution s(d);
      solve_neighbour(kn, seed, solver, s);
      ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
      const double r0 = solver.stats().res_stationarity;
      ASSERT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success);
      const double alpha = solver.stats().step_length;
      ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
      const double r1 = solver.stats().res_stationarity;
      EXPECT_GT(r0, 1e-6) << "nx " << z.nx;  // the step has something to do
      EXPECT_LE(r1, (1 - alpha) * r0 + 1e-9 * (1 + r0)) << "nx " << z.nx << " alpha " << alpha;
    }
}

// the duals of stage k of a and b (pi_k, and pi_{k-1} with prev) are equal
bool same_duals(const OcpQpSolution& a, const OcpQpSolution& b, int k, bool prev) {
  bool same = a.lam_lg[k] == b.lam_lg[k] && a.lam_ug[k] == b.lam_ug[k] && a.sl[k] == b.sl[k] &&
              a.su[k] == b.su[k] && a.tl[k] == b.tl[k] && a.tu[k] == b.tu[k] &&
              a.lam_sl[k] == b.lam_sl[k] && a.lam_su[k] == b.lam_su[k];
  if (k < static_cast<int>(a.pi.size())) same = same && a.pi[k] == b.pi[k];
  if (prev && k > 0) same = same && a.pi[k - 1] == b.pi[k - 1];
  return same;
}

// a writer that copies the stages of src into dst when asked (dst starts as
// NaN everywhere but x0, so a stage read before it is written fails the
// step) and records the order
struct CopyWriter final : OcpQpStageWriter {
  CopyWriter(const OcpQpData& s, OcpQpData& d) : src(s), dst(d) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto* blocks : {&dst.A, &dst.B, &dst.Q, &dst.S, &dst.R, &dst.C, &dst.D})
      for (MatrixXd& m : *blocks) m.setConstant(nan);
    for (auto* vecs : {&dst.b, &dst.q, &dst.r, &dst.lg, &dst.ug, &dst.zl, &dst.zu, &dst.Zl, &dst.Zu})
      for (VectorXd& v : *vecs) v.setConstant(nan);
    dst.x0 = src.x0;
  }
  void write_stage(int k) override {
    order.push_back(k);
    const size_t i = static_cast<size_t>(k);
    if (i < src.A.size()) {
      dst.A[i] = src.A[i];
      dst.B[i] = src.B[i];
      dst.b[i] = src.b[i];
    }
    for (auto blocks : {&OcpQpData::Q, &OcpQpData::S, &OcpQpData::R, &OcpQpData::C, &OcpQpData::D})
      (dst.*blocks)[i] = (src.*blocks)[i];
    for (auto vecs : {&OcpQpData::q, &OcpQpData::r, &OcpQpData::lg, &OcpQpData::ug, &OcpQpData::zl,
                       &OcpQpData::zu, &OcpQpData::Zl, &OcpQpData::Zu})
      (dst.*vecs)[i] = (src.*vecs)[i];
    dst.hard[i] = src.hard[i];
  }
  const OcpQpData& src;
  OcpQpData& dst;
  std::vector<int> order;
};

// prepare() with a writer reads every stage only after the writer wrote it,
// in the order N to 0, and takes the same step as with the data written
// before; a failure stops the pass at the failed stage
TEST(OcpQpRealTime, WriterBuildsTheDataStageByStage) {
  unsigned seed = 801;
  for (const Size& z : kSizes) {
    if (z.ng == 0) continue;
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    const Known kn = make_known(d, seed++, false, true, true);
    OcpQpSolver solver(d);
    OcpQpSolution start(d);
    solve_neighbour(kn, seed, solver, start);
    OcpQpSolution s = start, w = start;
    ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
    ASSERT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success);
    OcpQpData built(d);
    CopyWriter writer(kn.qp, built);
    ASSERT_EQ(solver.prepare(built, w, &writer), OcpQpStatus::success);
    ASSERT_EQ(solver.feedback(kn.qp.x0, w), OcpQpStatus::success);
    ASSERT_EQ(writer.order.size(), static_cast<size_t>(d.N + 1));
    for (int k = 0; k <= d.N; ++k) {
      EXPECT_EQ(writer.order[k], d.N - k);
      EXPECT_TRUE(s.x[k] == w.x[k] && s.u[k] == w.u[k] && same_duals(s, w, k, false))
          << "nx " << z.nx << " stage " << k;
    }
    // a NaN in stage 2: the pass stops there, stages 1 and 0 stay unwritten
    OcpQpData bad = kn.qp;
    bad.Q[2](0, 0) = std::numeric_limits<double>::quiet_NaN();
    CopyWriter stop(bad, built);
    OcpQpSolution f = start;
    EXPECT_EQ(solver.prepare(built, f, &stop), OcpQpStatus::nan_detected);
    ASSERT_FALSE(stop.order.empty());
    EXPECT_EQ(stop.order.back(), 2) << "nx " << z.nx;
  }
}

// a writer that writes the stages as CopyWriter does and sets the matrices
// of a stage back to NaN once the next stage is asked for (and at done()):
// what OcpQpStageWriter allows when the solver does not read the matrices
// after loading them
struct PoisonWriter final : OcpQpStageWriter {
  PoisonWriter(const OcpQpData& s, OcpQpData& d) : copy(s, d) {}
  void done() {
    if (at < 0) return;
    const size_t i = static_cast<size_t>(at);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (i < copy.dst.A.size()) {
      copy.dst.A[i].setConstant(nan);
      copy.dst.B[i].setConstant(nan);
    }
    for (auto blocks : {&OcpQpData::Q, &OcpQpData::S, &OcpQpData::R, &OcpQpData::C, &OcpQpData::D})
      (copy.dst.*blocks)[i].setConstant(nan);
    at = -1;
  }
  void write_stage(int k) override {
    done();
    copy.write_stage(k);
    at = k;
  }
  CopyWriter copy;
  int at = -1;
};

// with a declared structure whose stages are packed, prepare() and
// feedback() read the data's matrices of a stage only until the next stage
// is written: a writer that sets them to NaN then takes the same step.
// without a declared structure they are read later too
TEST(OcpQpRealTime, PackedStagesReadTheMatricesOnlyWhileLoading) {
  const Size z{6, 31, 12, 10, 3};
  const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
  Known kn = make_known(d, 870, false, true, true, true, true);
  OcpQpSolver solver(d);
  EXPECT_TRUE(solver.matrices_read_after_load());
  solver.set_structure(kn.qp);
  ASSERT_FALSE(solver.matrices_read_after_load());
  OcpQpSolution start(d);
  solve_neighbour(kn, 871, solver, start);
  OcpQpSolution s = start, w = start;
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  const double predicted = solver.stats().step_length;
  const VectorXd x0 = kn.qp.x0 + Rng(872).vec(d.nx[0], 0.05);
  ASSERT_EQ(solver.feedback(x0, s), OcpQpStatus::success);
  OcpQpData built(d);
  PoisonWriter writer(kn.qp, built);
  ASSERT_EQ(solver.prepare(built, w, &writer), OcpQpStatus::success);
  writer.done();
  EXPECT_TRUE(std::isnan(built.A[1](0, 0)) && std::isnan(built.C[3](0, 0)));
  EXPECT_EQ(solver.stats().step_length, predicted);
  ASSERT_EQ(solver.feedback(x0, w), OcpQpStatus::success);
  for (int k = 0; k <= d.N; ++k) {
    EXPECT_TRUE(s.x[k] == w.x[k] && s.u[k] == w.u[k] && same_duals(s, w, k, false)) << "stage " << k;
  }
  solver.clear_structure();
  EXPECT_TRUE(solver.matrices_read_after_load());
}

// a writer (as CopyWriter) that checks, when stage k is asked for, that the
// duals the solver holds for it are those of a reference (the update a
// feedback deferred must be done before the writer and the start read them)
struct DualsCheckWriter final : OcpQpStageWriter {
  DualsCheckWriter(const OcpQpData& s, OcpQpData& d, const OcpQpSolution& held, const OcpQpSolution& ref)
      : copy(s, d), held(held), ref(ref) {}
  void write_stage(int k) override {
    if (!same_duals(held, ref, k, true)) wrong.push_back(k);
    copy.write_stage(k);
  }
  CopyWriter copy;
  const OcpQpSolution& held;
  const OcpQpSolution& ref;
  std::vector<int> wrong;
};

// rt_defer_update: feedback() moves only x and u; the rest of the update
// is done by the next prepare() stage by stage before the writer is asked
// for the stage, by solve() or by complete_update(), and gives the duals
// of the update done at once, bit for bit (lam_x0 to rounding). only with
// packed stages: else the update is done at once
TEST(OcpQpRealTime, DeferredUpdateTakesTheSameSteps) {
  const Size z{6, 31, 12, 10, 3};
  const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
  Known kn = make_known(d, 880, false, true, true, true, true);
  OcpQpOptions o;
  OcpQpSolver now(d, o);
  o.rt_defer_update = true;
  OcpQpSolver later(d, o);
  // without packed stages the option does nothing
  OcpQpSolution start(d);
  solve_neighbour(kn, 881, now, start);
  OcpQpSolution a = start, b = start;
  ASSERT_EQ(later.prepare(kn.qp, b), OcpQpStatus::success);
  ASSERT_EQ(later.feedback(kn.qp.x0, b), OcpQpStatus::success);
  EXPECT_FALSE(later.update_pending());
  now.set_structure(kn.qp);
  later.set_structure(kn.qp);
  a = start, b = start;
  const VectorXd x0 = kn.qp.x0 + Rng(882).vec(d.nx[0], 0.05);
  OcpQpData pred = kn.qp;
  OcpQpData built(d);
  OcpQpSolution held(d);  // a after its last feedback, its update done at once
  for (int step = 0; step < 4; ++step) {
    pred.x0 = a.x[0];
    held = a;
    // the first step starts from one point; later b's duals are those of
    // a only once the deferred update is done
    EXPECT_EQ(later.update_pending(), step > 0);
    if (step > 0) {
      EXPECT_FALSE(same_duals(b, held, 0, true)) << step;
    }
    DualsCheckWriter writer(pred, built, b, held);
    ASSERT_EQ(now.prepare(pred, a), OcpQpStatus::success) << step;
    ASSERT_EQ(later.prepare(built, b, &writer), OcpQpStatus::success) << step;
    EXPECT_TRUE(writer.wrong.empty()) << "step " << step << ", stage " << writer.wrong.front();
    EXPECT_FALSE(later.update_pending());
    EXPECT_EQ(later.stats().step_length, now.stats().step_length) << step;
    ASSERT_EQ(now.feedback(x0, a), OcpQpStatus::success) << step;
    ASSERT_EQ(later.feedback(x0, b), OcpQpStatus::success) << step;
    EXPECT_EQ(later.stats().step_length, now.stats().step_length) << step;
    for (int k = 0; k <= d.N; ++k) EXPECT_TRUE(a.x[k] == b.x[k] && a.u[k] == b.u[k]) << step << " " << k;
  }
  // done by complete_update(): the same duals, lam_x0 to rounding
  EXPECT_TRUE(later.update_pending());
  EXPECT_THROW(later.set_structure(kn.qp), std::invalid_argument);
  later.complete_update(b);
  EXPECT_FALSE(later.update_pending());
  for (int k = 0; k <= d.N; ++k) EXPECT_TRUE(same_duals(a, b, k, false)) << "stage " << k;
  EXPECT_LT((a.lam_x0 - b.lam_x0).cwiseAbs().maxCoeff(), 1e-9 * (1 + a.lam_x0.cwiseAbs().maxCoeff()));
  // and by solve(): the same solution in the same iterations
  ASSERT_EQ(now.prepare(pred, a), OcpQpStatus::success);
  ASSERT_EQ(later.prepare(pred, b), OcpQpStatus::success);
  ASSERT_EQ(now.feedback(x0, a), OcpQpStatus::success);
  ASSERT_EQ(later.feedback(x0, b), OcpQpStatus::success);
  o.warm_start = true;
  now.set_options(o);
  later.set_options(o);
  ASSERT_EQ(now.solve(kn.qp, a), OcpQpStatus::success);
  ASSERT_EQ(later.solve(kn.qp, b), OcpQpStatus::success);
  EXPECT_EQ(later.stats().iterations, now.stats().iterations);
  for (int k = 0; k <= d.N; ++k)
    EXPECT_TRUE(a.x[k] == b.x[k] && a.u[k] == b.u[k] && same_duals(a, b, k, false)) << "stage " << k;
}

TEST(OcpQpRealTime, FeedbackNeedsAPreparedStep) {
  const auto d = OcpQpDims::uniform(4, 3, 2, 2, 1);
  const Known kn = make_known(d, 9, false, true, true);
  OcpQpSolver solver(d);
  OcpQpSolution s(d);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::invalid_input);
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  EXPECT_EQ(solver.feedback(VectorXd::Zero(5), s), OcpQpStatus::invalid_input);  // wrong size
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  VectorXd bad = kn.qp.x0;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.feedback(bad, s), OcpQpStatus::nan_detected);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::invalid_input);  // consumed
  // a solve consumes a pending prepare too; from its solution the step succeeds
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::invalid_input);
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success);
}

// prepare() checks the data stage by stage inside its one pass over the
// horizon: every bad datum is reported as solve() reports it, whichever
// stage holds it, and leaves no step to feed back
TEST(OcpQpRealTime, PrepareReportsBadDataAsSolveDoes) {
  const auto d = OcpQpDims::uniform(5, 4, 2, 3, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 7; ++which) {
    Known kn = make_known(d, 61, false, true, true);
    switch (which) {
      case 0: kn.qp.Q[2](1, 1) = nan; break;
      case 1: kn.qp.A[3](0, 2) = nan; break;
      case 2: kn.qp.lg[1][0] = nan; break;
      case 3: kn.qp.C[4](1, 0) = nan; break;
      case 4: kn.qp.lg[3][1] = 2.0, kn.qp.ug[3][1] = 1.0; break;  // lg > ug
      case 5: kn.qp.hard[0][2] = false, kn.qp.Zu[0][2] = -1.0; break;  // negative penalty
      default: kn.qp.R[1] = -10.0 * Eigen::MatrixXd::Identity(2, 2); break;  // concave in u
    }
    OcpQpSolver solver(d);
    OcpQpSolution s(d);
    const OcpQpStatus solved = solver.solve(kn.qp, s);
    ASSERT_NE(solved, OcpQpStatus::success) << which;
    OcpQpSolution r(d);
    EXPECT_EQ(solver.prepare(kn.qp, r), solved) << which;
    EXPECT_EQ(solver.stats().status, solved) << which;
    EXPECT_EQ(solver.feedback(kn.qp.x0, r), OcpQpStatus::invalid_input) << which;
  }
}

}  // namespace
}  // namespace cablesim::qp::test
