// rti: the real-time step, prepared before the measurement and fed it back.
#include "controller/nmpc/nmpc_impl.h"

#include <algorithm>

namespace cablesim::nmpc::detail {

using namespace layout;
using Eigen::VectorXd;

// rti: the interior-point step at the current linearisation, up to the
// measurement, from the linearisation point (x_0 = 0 predicted). a short
// predicted step (see SolverParams::restart_step) is followed by more steps
// at the predicted state, up to solver.newton_steps Newton systems in all
// (where restarts spread over steps, none), then replaced by the QP solved
// (from the start of solver.restart_floor).
// fused: the QP data are built on the way by the first Newton system's
// backward pass (the QP solver's writer), from node N to 0, each node in
// cache when the solver reads it; a failed pass leaves the nodes below it to
// be linearised after.
void NmpcCore::prepare_step(bool fused) {
  data.x0.setZero();
  zero_primal();
  if (fused) {
    cost_prepared = kkt_prepared = 0.0;
    lin_first = N + 1;
    ++lin_count;  // the fused pass linearises every node
  }
  qp = QpState::step_prepared;
  prepared.restarted = false;
  prepared.newton = 0;
  for (;;) {
    const double lin0 = stats.linearize_time_s;
    prepared.status = solver.prepare(data, sol, fused ? this : nullptr);
    ++newton_count;
    stats.factor_time_s += solver.stats().factor_time_s - (stats.linearize_time_s - lin0);
    if (fused) {
      for (int k = lin_first - 1; k >= 0; --k) write_stage(k);
      fused = false;
    }
    ++prepared.newton;
    if (prepared.status != qp::OcpQpStatus::success) break;
    if (solver.stats().step_length >= p.solver.restart_step) return;
    // at the budget (the restart after the last Newton system needs one
    // more): the short step as it is
    if (affordable() < 2) {
      stats.budget_limited = true;
      return;
    }
    // (where restarts spread over steps, the Newton systems go to the
    // restart's re-centred iterate instead)
    if (prepared.newton >= p.solver.newton_steps || restarts_spread()) break;
    // take the predicted step and prepare again from there
    if (solver.feedback(data.x0, sol) != qp::OcpQpStatus::success) break;
  }
  prepared.restarted = true;
  RestartSolve r{qp::OcpQpStatus::success};  // its time is part of the preparation's
  // the restart's QP and the step prepared from its iterate
  if (!budgeted_restart(1, r)) {
    prepared.status = qp::OcpQpStatus::max_iterations;
    return;
  }
  prepared.status = r.status;
  prepared.newton += r.failed_iterations + solver.stats().iterations;
  if (prepared.status != qp::OcpQpStatus::success) return;
  // the step from the solution: zero at x0 = 0, the feedback law otherwise
  prepared.status = solver.prepare(data, sol);
  ++newton_count;
  stats.factor_time_s += solver.stats().factor_time_s;
}

bool NmpcCore::budgeted_restart(int after, RestartSolve& r) {
  // (and, under a budget with steps of half a node or less, at
  // restart_iterations: the rest in the next steps)
  int cap = affordable() - after;
  if (restarts_spread()) cap = std::min(cap, p.solver.restart_iterations);
  if (cap < 1) {
    stats.budget_limited = true;
    return false;
  }
  const int full = p.solver.qp_max_iterations;
  const bool capped = cap < full;
  if (capped) set_qp_iterations(cap);
  r = solve_restart();
  if (capped) {
    set_qp_iterations(full);
    // an interior iterate stopped by the budget is what the step has
    if (r.status == qp::OcpQpStatus::max_iterations) {
      stats.budget_limited = true;
      r.status = qp::OcpQpStatus::success;
    }
  }
  return true;
}

// under a budget with steps of half a node interval or less (the last
// shift()): a restart's work spreads over the following steps
bool NmpcCore::restarts_spread() const { return p.solver.budget > 0 && last_shift > 0 && 2 * last_shift <= dt; }

NmpcCore::RestartSolve NmpcCore::solve_restart() {
  zero_primal();
  RestartSolve r{solver.solve(data, sol)};
  newton_count += solver.stats().iterations;
  if (r.status == qp::OcpQpStatus::success || !solver.options().warm_start) return r;
  // with a budget: an iterate at the iteration cap is taken, and the cold
  // start's retry made only if the budget leaves room for it
  if (p.solver.budget > 0 && (r.status == qp::OcpQpStatus::max_iterations || affordable() < 2)) return r;
  r.failed_iterations = solver.stats().iterations;
  r.failed_time_s = solver.stats().solve_time_s;
  r.status = solver.solve_cold(data, sol);
  newton_count += solver.stats().iterations;
  return r;
}

// the prepared step fed back the measurement (dx0); a step the measurement
// makes short (see SolverParams::restart_step) is replaced by the QP solved
// (from the start of solver.restart_floor), unless restarts spread over
// steps and the preparation restarted already
bool NmpcCore::real_time_step() {
  SolveStats& st = stats;
  qp::OcpQpStatus qs = prepared.status;
  st.restarted = prepared.restarted;
  st.qp_iterations = prepared.newton - 1;  // the last one is counted by its feedback
  if (qs == qp::OcpQpStatus::success) {
    qs = solver.feedback(dx0, sol);
    st.step_length = solver.stats().step_length;
    // (within the budget, and once per step where restarts spread over
    // steps; else the short step as it is, continued by the next step)
    const bool may_restart = affordable() >= 1 && !(prepared.restarted && restarts_spread());
    if (qs == qp::OcpQpStatus::success && st.step_length < p.solver.restart_step && may_restart) {
      st.restarted = true;
      st.qp_iterations += solver.stats().iterations;
      st.qp_time_s += solver.stats().solve_time_s;
      data.x0 = dx0;
      RestartSolve r{qp::OcpQpStatus::success};
      budgeted_restart(0, r);
      qs = r.status;
      st.qp_iterations += r.failed_iterations;
      st.qp_time_s += r.failed_time_s;
    } else if (qs == qp::OcpQpStatus::success && st.step_length < p.solver.restart_step) {
      st.budget_limited = affordable() < 1;
    }
  }
  return take_qp(qs);  // the step consumed: the QP data stale
}

}  // namespace cablesim::nmpc::detail
