// the iterate and its multipliers: steps, shifts, clearing.
#include "controller/nmpc/nmpc_impl.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cablesim::nmpc::detail {

using namespace layout;
using Eigen::VectorXd;

// the QP's primal iterate at the linearisation point (zero steps)
void NmpcCore::zero_primal() {
  for (int k = 0; k <= N; ++k) sol.x[k].setZero();
  for (int k = 0; k < N; ++k) sol.u[k].setZero();
}

void NmpcCore::step(const qp::OcpQpSolution& s) {
  for (int k = 0; k <= N; ++k) {
    retract(xs[k], s.x[k], xtmp);
    xs[k] = xtmp;
    if (k < N) us[k] += s.u[k];
  }
}

void NmpcCore::shift_trajectory(std::vector<VectorXd>& X, std::vector<VectorXd>& U, double d) {
  for (int k = 0; k <= N; ++k) {
    const double tau = k * dt + d;
    int j = std::min(static_cast<int>(std::floor(tau / dt + 1e-9)), N);
    j = std::max(j, 0);
    const double rest = tau - j * dt;
    const VectorXd& uj = U[std::min(j, N - 1)];
    if (rest > 1e-9 * dt)
      rk4.integrate(X[j], uj, rest, xs_tmp[k]);
    else
      xs_tmp[k] = X[j];
    if (k < N) us_tmp[k] = uj;
  }
  std::swap(X, xs_tmp);
  std::swap(U, us_tmp);
}

void NmpcCore::shift_multipliers(int m) {
  if (m <= 0) return;
  solver.complete_update(sol);
  for (int k = 0; k <= N; ++k) {
    const int j = std::min(k + m, N);
    if (k < N) sol.pi[k] = sol.pi[std::min(j, N - 1)];
    // the terminal node has other rows: keep its own multipliers
    if (k < N && j < N) {
      sol.lam_lg[k] = sol.lam_lg[j];
      sol.lam_ug[k] = sol.lam_ug[j];
      sol.sl[k] = sol.sl[j];
      sol.su[k] = sol.su[j];
      sol.tl[k] = sol.tl[j];
      sol.tu[k] = sol.tu[j];
      sol.lam_sl[k] = sol.lam_sl[j];
      sol.lam_su[k] = sol.lam_su[j];
    }
  }
}

void NmpcCore::clear_multipliers() {
  solver.complete_update(sol);  // nothing of the step left to land on the cleared values
  warmth = Warmth::cold;
  for (int k = 0; k <= N; ++k) {
    if (k < N) sol.pi[k].setZero();
    sol.lam_lg[k].setZero();
    sol.lam_ug[k].setZero();
  }
  sol.lam_x0.setZero();
}

// bookkeeping of one QP (or real-time step) just solved: its stats, and the
// step applied to the iterate; false: the step failed (see fail())
bool NmpcCore::take_qp(qp::OcpQpStatus qs) {
  SolveStats& st = stats;
  const qp::OcpQpStats& qst = solver.stats();
  st.qp_status = static_cast<int>(qs);
  st.qp_iterations += qst.iterations;
  st.qp_time_s += qst.solve_time_s;
  st.sqp_iterations += 1;
  qp = QpState::stale;
  bool finite = true;
  for (int k = 0; finite && k <= N; ++k)
    finite = sol.x[k].allFinite() && (k == N || sol.u[k].allFinite());
  if (qs == qp::OcpQpStatus::nan_detected || !finite) {
    fail(SolveStatus::nan_detected);
    return false;
  }
  if (qs != qp::OcpQpStatus::success) {
    fail(SolveStatus::qp_failure);
    return false;
  }
  step(sol);
  warmth = Warmth::warm;
  return true;
}

void NmpcCore::set_qp_iterations(int k) {
  qp::OcpQpOptions o = solver.options();
  o.max_iterations = k;
  solver.set_options(o);
}

// one QP at the current linearisation with the measured state (dx0)
bool NmpcCore::solve_qp() {
  data.x0 = dx0;
  if (solver.options().warm_start) {  // qp_warm_start, or rti's restart_floor
    zero_primal();
    sol.x[0] = dx0;
  }
  // rti with a budget (the first step, after a failure): the QP's iterations
  // capped at what the budget affords, at least one; an iterate stopped at
  // the cap is taken
  const int full = solver.options().max_iterations;
  const int cap = p.solver.mode == SolverMode::rti ? std::max(1, affordable()) : full;
  if (cap < full) set_qp_iterations(cap);
  qp::OcpQpStatus qs = solver.solve(data, sol);
  newton_count += solver.stats().iterations;
  if (cap < full) {
    set_qp_iterations(full);
    if (qs == qp::OcpQpStatus::max_iterations) {
      stats.budget_limited = true;
      qs = qp::OcpQpStatus::success;
    }
  }
  return take_qp(qs);
}

}  // namespace cablesim::nmpc::detail
