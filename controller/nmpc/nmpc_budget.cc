// the budget of a control period (SolverParams::budget): what its work has
// spent on the budget's clock, and how many Newton systems it still affords.
#include <time.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "controller/nmpc/nmpc_impl.h"

namespace cablesim::nmpc::detail {

namespace {
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

// the budget's window is a control period's work on one core: a step's
// feedback, from its measurement, and the preparation of the next step
// after it. at the start of a feedback the window opens; at its end its
// cost is carried into the preparation that follows
void NmpcCore::start_budget(bool feedback_phase) {
  if (feedback_phase) window_spent = 0.0;
  in_feedback = feedback_phase;
  if (p.solver.budget > 0 && p.solver.budget_clock == SolverParams::BudgetClock::measured)
    budget_cpu0 = thread_cpu_s();
}

void NmpcCore::end_budget_phase() { window_spent = spent(); }

double NmpcCore::spent() const {
  const SolverParams& sp = p.solver;
  if (sp.budget_clock == SolverParams::BudgetClock::measured)
    return window_spent + sp.budget_scale * (thread_cpu_s() - budget_cpu0);
  const StepCostModel& u = unit_cost;
  const double fixed = in_feedback ? u.feedback_s : u.prepare_s;
  return window_spent + sp.budget_scale * (fixed + u.linearization_s * lin_count + u.newton_s * newton_count);
}

int NmpcCore::affordable(int lin) const {
  const SolverParams& sp = p.solver;
  if (!(sp.budget > 0)) return INT_MAX / 2;
  const StepCostModel& u = unit_cost;
  // a feedback keeps the least preparation of the next step for it (its
  // fixed part, a linearisation and a Newton system), a preparation its
  // step's feedback (the forward sweep)
  const double reserve = sp.budget_scale * (in_feedback ? u.prepare_s + u.linearization_s + u.newton_s
                                                        : u.feedback_s);
  const double left = sp.budget - spent() - reserve - sp.budget_scale * u.linearization_s * lin;
  return left > 0 ? static_cast<int>(std::floor(left / (sp.budget_scale * u.newton_s))) : 0;
}

}  // namespace cablesim::nmpc::detail
