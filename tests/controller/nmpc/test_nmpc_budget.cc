// the budget of a control step (solver.budget on the modelled clock) on the
// paper's manoeuvre flown on the NMPC's own model, as bench_nmpc flies it:
// every step within it, and the restarts it stops short of convergence
// continued by the following steps until the real-time iteration has
// converged again (restarts begun anew from a cold start at every step,
// the scheme before restart_iterations, fail both tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/paper_problem.h"
#include "controller/nmpc/step_cost.h"

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::VectorXd;

namespace {

constexpr double kPeriod = 0.01;  // s, 100 Hz

struct Flight {
  std::vector<SolveStats> steps;
  std::vector<VectorXd> load;  // the plant's state after each step
};

// n UAVs from rest to the paper's set point for `steps` periods, the plant
// the NMPC's model; budget in s (0: none), on the modelled clock
Flight fly(int n, int steps, double budget, int restart_iterations = 2) {
  NmpcParams p = ring_params(n);
  p.solver.budget = budget;
  p.solver.budget_clock = SolverParams::BudgetClock::modelled;
  p.solver.restart_iterations = restart_iterations;
  Nmpc nmpc(p);
  const Reference ref = paper_reference(p, p.model.load_mass * 9.81 / n);
  const LoadCableModel model(p.model);
  Rk4 plant(model, 4);
  VectorXd x = rest_state(n), xn(x.size());
  Flight f;
  for (int k = 0; k < steps; ++k) {
    nmpc.prepare(ref);
    f.steps.push_back(nmpc.feedback(x));
    plant.integrate(x, nmpc.input(0), kPeriod, xn);
    x = xn;
    f.load.push_back(x);
    nmpc.shift(kPeriod);
  }
  return f;
}

// the longest run of consecutive steps that stopped at the budget
int longest_limited_run(const Flight& f) {
  int run = 0, longest = 0;
  for (const SolveStats& st : f.steps) {
    run = st.budget_limited ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

// the paper's manoeuvre at 4 UAVs under a budget of `share` of the period:
// every step within it; restarts stopped short of convergence (a converged
// one needs more Newton systems than a step may take) that the next steps
// finish: at most max_run steps in a row stop at the budget, and the load
// reaches the set point as the unbounded controller's does (the paths differ
// in the start, where the unbounded steps solve their QPs and the bounded
// ones do not)
void expect_continued(double share, int max_run) {
  const int n = 4, steps = 500;
  const double budget = share * kPeriod;
  static const Flight free = fly(n, steps, 0.0);
  const Flight bounded = fly(n, steps, budget);
  const StepCostModel unit = StepCostModel::calibrated(n, 20);
  int stopped_restarts = 0, free_long = 0;
  double free_cost = 0;  // the unbounded's longest step, in the model's units
  for (int k = 0; k < steps; ++k) {
    const SolveStats& st = bounded.steps[k];
    EXPECT_EQ(st.status, SolveStatus::success) << "step " << k;
    EXPECT_LE(unit.prepare_cost(st) + unit.feedback_cost(st), budget + 1e-12) << "step " << k;
    stopped_restarts += st.restarted && st.budget_limited;
    free_long = std::max(free_long, free.steps[k].qp_iterations);
    free_cost = std::max(free_cost, unit.prepare_cost(free.steps[k]) + unit.feedback_cost(free.steps[k]));
  }
  std::printf("budget %.1f ms: stopped restarts %d, longest run at the budget %d steps; unbounded: longest step %d "
              "Newton systems\n",
              1e3 * budget, stopped_restarts, longest_limited_run(bounded), free_long);
  ASSERT_GT(stopped_restarts, 0);
  ASSERT_GT(free_cost, budget);
  EXPECT_LE(longest_limited_run(bounded), max_run);
  const auto error = [](const Flight& f, int k) {
    return std::make_pair((f.load[k].segment<3>(kP) - paper_target_position()).norm(),
                          quat_angle(f.load[k].segment<4>(kQ), paper_target_attitude()) * 180 / M_PI);
  };
  for (int k : {199, 299, steps - 1}) {
    const auto [pb, ab] = error(bounded, k);
    const auto [pf, af] = error(free, k);
    std::printf("at %.0f s: bounded %.4f m, %.3f deg; unbounded %.4f m, %.3f deg\n", (k + 1) * kPeriod, pb, ab, pf, af);
  }
  const auto [pb, ab] = error(bounded, steps - 1);
  const auto [pf, af] = error(free, steps - 1);
  EXPECT_LT(pb, 1.2 * pf + 0.01);
  EXPECT_LT(ab, 1.2 * af + 0.5);
  EXPECT_LT(pb, 0.2 * paper_target_position().norm());
}

// the default budget (0.9 of the period): a restart stopped there is
// finished within a few steps (7 in a row at most here: a preparation
// restarts after its first short Newton step; restarts begun anew from a
// cold start stop at the budget for about 100 steps in a row)
TEST(NmpcBudget, EveryStepWithinItAndStoppedRestartsFinishedByTheNextSteps) { expect_continued(0.9, 8); }

// a third of the period, where even the restart of a step at rest cannot
// converge in one step (as at 10 UAVs with the default): the restarts
// continued from their iterates still converge
TEST(NmpcBudget, RestartsThatNeverFitInOneStepStillConverge) { expect_continued(0.3, 40); }

}  // namespace

namespace {

// a restart reuses its step's linearisation: every step linearises the
// horizon once (in its preparation; the first step, which has nothing
// prepared, in its feedback), however many Newton systems its restarts
// take, in the preparation or in the feedback (the data the fused
// preparation wrote stay current)
TEST(NmpcBudget, RestartsReuseTheStepsLinearisation) {
  const Flight f = fly(4, 200, 0.9 * kPeriod);
  int prepare_restarts = 0, feedback_restarts = 0;
  for (size_t k = 0; k < f.steps.size(); ++k) {
    const SolveStats& st = f.steps[k];
    EXPECT_EQ(st.prepare_linearizations + st.feedback_linearizations, 1) << "step " << k;
    prepare_restarts += st.prepare_newton > 2;
    feedback_restarts += st.feedback_newton > 0;
  }
  std::printf("restarts with more than 2 Newton systems in the preparation: %d; in the feedback: %d\n",
              prepare_restarts, feedback_restarts);
  EXPECT_GT(prepare_restarts, 0);
  EXPECT_GT(feedback_restarts, 0);
}

}  // namespace

namespace {

// where restarts spread over steps (a budget at 100 Hz), a step restarts at
// most once, so its work is bounded by one restart: a preparation that
// restarted (more than one Newton system) is followed by a feedback that
// takes its step as it is (no Newton system), and the preparation restarts
// after its first short Newton step (1 + restart_iterations + 1 in all)
TEST(NmpcBudget, AStepRestartsAtMostOnce) {
  const Flight f = fly(4, 300, 0.9 * kPeriod);
  int restarted = 0;
  for (size_t k = 1; k < f.steps.size(); ++k) {
    const SolveStats& st = f.steps[k];
    if (st.prepare_newton > 1) {
      ++restarted;
      EXPECT_EQ(st.feedback_newton, 0) << "step " << k;
      EXPECT_LE(st.prepare_newton, 4) << "step " << k;
    }
  }
  EXPECT_GT(restarted, 10);
}

}  // namespace
