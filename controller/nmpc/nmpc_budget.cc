// the budget of a step and of a control period (SolverParams::budget): what
// their work has spent on the budget's clock, and how many Newton systems it
// still affords.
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

// the budget bounds two windows of work on one core: a step (its
// preparation and its feedback) and a control period (a step's feedback and
// the next step's preparation). a phase's spending is counted on top of the
// other phase of its window (base): a preparation on the feedback before it,
// a feedback on its preparation
void NmpcCore::start_budget(bool feedback_phase) {
  if (feedback_phase) {
    window_spent = prepared_since_feedback ? last_prepare_cost : 0.0;
    prepared_since_feedback = false;
  } else {
    window_spent = last_feedback_cost;
  }
  in_feedback = feedback_phase;
  if (p.solver.budget > 0 && p.solver.budget_clock == SolverParams::BudgetClock::measured)
    budget_cpu0 = thread_cpu_s();
}

void NmpcCore::end_budget_phase() {
  const double own = spent() - window_spent;
  if (in_feedback) {
    last_feedback_cost = own;
  } else {
    last_prepare_cost = own;
    prepared_since_feedback = true;
  }
}

double NmpcCore::spent() const {
  const SolverParams& sp = p.solver;
  if (sp.budget_clock == SolverParams::BudgetClock::measured)
    return window_spent + sp.budget_scale * (thread_cpu_s() - budget_cpu0);
  const StepCostModel& u = unit_cost;
  const double fixed = in_feedback ? u.feedback_s : u.prepare_s;
  return window_spent + sp.budget_scale * (fixed + u.linearization_s * lin_count + u.newton_s * newton_count);
}

int NmpcCore::affordable() const {
  const SolverParams& sp = p.solver;
  if (!(sp.budget > 0)) return INT_MAX / 2;
  const StepCostModel& u = unit_cost;
  // a preparation keeps its step's feedback sweep; a feedback keeps, in
  // the period after it, the least preparation of the next step (its fixed
  // part, a linearisation and a Newton system) beyond what its own
  // preparation took
  const double least = sp.budget_scale * (u.prepare_s + u.linearization_s + u.newton_s);
  const double reserve = in_feedback ? std::max(0.0, least - window_spent) : sp.budget_scale * u.feedback_s;
  const double left = sp.budget - spent() - reserve;
  return left > 0 ? static_cast<int>(std::floor(left / (sp.budget_scale * u.newton_s))) : 0;
}

}  // namespace cablesim::nmpc::detail
