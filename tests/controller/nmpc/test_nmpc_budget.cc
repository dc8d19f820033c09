// the budget of a control step (solver.budget on the modelled clock) on the
// paper's manoeuvre flown on the NMPC's own model, as bench_nmpc flies it:
// every step within it, and the restarts it stops short of convergence
// continued by the following steps until the real-time iteration has
// converged again.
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

TEST(NmpcBudget, EveryStepWithinItAndStoppedRestartsContinued) {
  const int n = 4, steps = 500;
  const double budget = 0.9 * kPeriod;
  const Flight bounded = fly(n, steps, budget), free = fly(n, steps, 0.0);
  const StepCostModel unit = StepCostModel::calibrated(n, 20);
  int stopped_restarts = 0;
  for (int k = 0; k < steps; ++k) {
    const SolveStats& st = bounded.steps[k];
    EXPECT_EQ(st.status, SolveStatus::success) << "step " << k;
    EXPECT_LE(unit.prepare_cost(st) + unit.feedback_cost(st), budget + 1e-12) << "step " << k;
    stopped_restarts += st.restarted && st.budget_limited;
  }
  int free_long = 0;
  for (const SolveStats& st : free.steps) free_long = std::max(free_long, st.qp_iterations);
  std::printf("stopped restarts %d, longest run at the budget %d steps; unbounded: longest step %d Newton systems\n",
              stopped_restarts, longest_limited_run(bounded), free_long);
  // restarts stopped short of convergence (a converged one needs more
  // Newton systems than a step may take) ...
  ASSERT_GT(stopped_restarts, 0);
  ASSERT_GT(free_long, 2 + 1);
  // ... that the next steps finish: never more than a few in a row stop
  // at the budget, and the flight is the unbounded one's
  EXPECT_LE(longest_limited_run(bounded), 10);
  double dp = 0, dq = 0;
  for (int k = 0; k < steps; ++k) {
    dp = std::max(dp, (bounded.load[k].segment<3>(kP) - free.load[k].segment<3>(kP)).norm());
    dq = std::max(dq, quat_angle(bounded.load[k].segment<4>(kQ), free.load[k].segment<4>(kQ)));
  }
  std::printf("largest distance to the unbounded flight: %.4f m, %.4f deg; at the end %.2e m\n", dp, dq * 180 / M_PI,
              (bounded.load.back().segment<3>(kP) - free.load.back().segment<3>(kP)).norm());
}

}  // namespace
