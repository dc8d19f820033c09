// the QP data: node blocks, their structure, the linearisation and the KKT
// residual at the iterate.
#include "controller/nmpc/nmpc_impl.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cablesim::nmpc::detail {

using namespace layout;
using Eigen::VectorXd;

// the QP blocks of node k into data (and g[k]): k < N the dynamics from x
// to the next node x1 with the input u, the stage cost and the path rows;
// k = N the terminal cost and rows (u: the last input, for their sizes).
// only the structural entries of the blocks are written (see
// declare_structure). returns the node's cost
double NmpcCore::node_blocks(int k, const VectorXd& x, const VectorXd& u, const VectorXd& x1,
                               const VectorXd& xref, const VectorXd& uref) {
  if (k == N) {
    con.evaluate(x, u, true, g[N], &data.C[N], nullptr);
    return cost.state_terms(x, xref, 1.0, &data.Q[N], &data.q[N]);
  }
  rk4.integrate(x, u, dt, phi, &sens);
  lin.compute(x, x1, phi, sens, data.A[k], data.B[k], data.b[k]);
  con.evaluate(x, u, false, g[k], &data.C[k], &data.D[k]);
  return cost.state_terms(x, xref, dt, &data.Q[k], &data.q[k]) +
         cost.input_terms(u, uref, dt, &data.R[k], &data.r[k]);
}

namespace {
// a deterministic generic point: no entry is zero or symmetric by accident,
// unit quaternion and cable directions, tensions > 0
void generic_point(int n, double a, VectorXd& x, VectorXd& u) {
  for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = std::sin(a + 1.6180339887 * (i + 1));
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = std::cos(a + 2.4142135624 * (i + 1));
  x.segment<4>(kQ).normalize();
  for (int i = 0; i < n; ++i) {
    x.segment<3>(s(i)).normalize();
    u[t(i)] = 5.0 + std::abs(u[t(i)]);
  }
}
}  // namespace

// the structure of the QP blocks, declared once to the QP solver: the union
// of their nonzeros at three generic points. the blocks are never cleared
// after it: node_blocks writes the same entries at every point, so the data
// stay zero outside the structure (checked by NmpcTestAccess::structure_violations)
void NmpcCore::declare_structure() {
  qp::OcpQpData pattern(dims);
  VectorXd x(nx(n)), x1(nx(n)), xref(nx(n)), u(nu(n)), uref(nu(n));
  for (int trial = 0; trial < 3; ++trial)
    for (int k = 0; k <= N; ++k) {
      const double a = 0.37 * (3 * trial + k);
      // node, next node and reference at three different points
      generic_point(n, a, x, u);
      generic_point(n, a + 0.11, x1, uref);
      generic_point(n, a + 0.23, xref, uref);
      node_blocks(k, x, u, x1, xref, uref);
      pattern.Q[k] += data.Q[k].cwiseAbs();
      pattern.R[k] += data.R[k].cwiseAbs();
      pattern.C[k] += data.C[k].cwiseAbs();
      pattern.D[k] += data.D[k].cwiseAbs();
      if (k == N) continue;
      pattern.A[k] += data.A[k].cwiseAbs();
      pattern.B[k] += data.B[k].cwiseAbs();
    }
  solver.set_structure(pattern);
  for (int k = 0; k <= N; ++k) {
    for (Eigen::MatrixXd* m : {&data.Q[k], &data.R[k], &data.C[k], &data.D[k]}) m->setZero();
    if (k < N) {
      data.A[k].setZero();
      data.B[k].setZero();
    }
  }
}

// node_blocks of node k at the iterate
double NmpcCore::node_blocks_at_iterate(int k) {
  const int kp = std::min(k + 1, N), ku = std::min(k, N - 1);
  return node_blocks(k, xs[k], us[ku], xs[kp], xr[k], ur[ku]);
}

// the QP data of node k at the iterate, its cost and KKT residual added to
// cost_prepared and kkt_prepared (the residual is taken while the node's
// blocks are still in cache)
void NmpcCore::linearize_node(int k) {
  const bool term = k == N;
  cost_prepared += node_blocks_at_iterate(k);
  data.lg[k] = (term ? lower_t : lower_s) - g[k];
  data.ug[k] = (term ? upper_t : upper_s) - g[k];
  if (k == 0) bound_tension_step();
  release_state_rows(k);
  kkt_prepared = std::max(kkt_prepared, kkt_residual(k));
}

// the QP data at the iterate, node by node
void NmpcCore::linearize() {
  solver.complete_update(sol);  // kkt_residual reads the multipliers
  cost_prepared = kkt_prepared = 0.0;
  ++lin_count;
  for (int k = 0; k <= N; ++k) linearize_node(k);
  qp = QpState::built;
}

// linearize(), timed as the preparation's linearisation
void NmpcCore::linearize_timed() {
  const auto t_lin = Clock::now();
  linearize();
  stats.linearize_time_s = seconds_since(t_lin);
}

// prepare_step(true): node k linearised right before the QP solver's backward
// pass reads it (timed as linearisation)
void NmpcCore::write_stage(int k) {
  const auto t0 = Clock::now();
  linearize_node(k);
  lin_first = k;
  stats.linearize_time_s += seconds_since(t0);
}

// before constraints.state_free_time the state-only rows are left free
void NmpcCore::release_state_rows(int k) {
  if (k >= state_free_nodes) return;
  const int b = con.state_rows_begin(k == N), m = con.state_rows();
  data.lg[k].segment(b, m).setConstant(-std::numeric_limits<double>::infinity());
  data.ug[k].segment(b, m).setConstant(std::numeric_limits<double>::infinity());
}

void NmpcCore::hold_tension_step(const std::vector<VectorXd>& U, double d) {
  if (!p.constraints.tension_rate.enabled) return;
  for (int i = 0; i < n; ++i) step_tension[i] = U[0][t(i)];
  step_delta = p.constraints.tension_rate.max * d;
  step_held = true;
}

// node 0's tension rows (the first input rows) tightened to the step's
// window, where it meets their range (else the range alone)
void NmpcCore::bound_tension_step() {
  if (!step_held) return;
  const int b = con.rows(false) - con.rows_input();
  for (int i = 0; i < n; ++i) {
    const int r = b + i;
    const double lo = std::max(lower_s[r], step_tension[i] - step_delta);
    const double hi = std::min(upper_s[r], step_tension[i] + step_delta);
    if (!(lo < hi)) continue;
    data.lg[0][r] = lo - g[0][r];
    data.ug[0][r] = hi - g[0][r];
  }
}

// inf-norm of the first-order optimality conditions of the soft-constrained
// NLP at the current iterate, with the multipliers lam of the last QP and the
// optimal slacks sl = max(0, lower - g), su = max(0, g - upper): stationarity,
// shooting gaps, lam (g - lower + sl) = 0, (cap - lam) sl = 0 and
// 0 <= lam <= cap = l1 + quadratic sl (same for the upper side). the
// stationarity w.r.t. x_0 is excluded (its multiplier is free), and so is
// the initial-state residual (the caller adds it). the terms of node k, from
// its QP data.
double NmpcCore::kkt_residual(int k) {
  double res = 0.0;
  const VectorXd& ll = sol.lam_lg[k];
  const VectorXd& lu = sol.lam_ug[k];
  VectorXd& dl = k == N ? dlam_t : dlam_s;
  dl = lu - ll;
  // stationarity (by the declared structure of the blocks)
  VectorXd& gu_k = k < N ? gu : gu_t;
  solver.stage_gradient(data, k, dl, k > 0 ? &sol.pi[k - 1] : nullptr, k < N ? &sol.pi[k] : nullptr,
                        gu_k, gx);
  if (k > 0) res = std::max(res, gx.cwiseAbs().maxCoeff());
  if (k < N) {
    res = std::max(res, gu.cwiseAbs().maxCoeff());
    res = std::max(res, data.b[k].cwiseAbs().maxCoeff());
  }
  // complementarity and the bounds of the soft-row multipliers
  for (int i = 0; i < data.lg[k].size(); ++i) {
    const double lg = data.lg[k][i], ug = data.ug[k][i];
    if (std::isfinite(lg)) {
      const double sl = std::max(0.0, lg);
      const double cap = data.zl[k][i] + data.Zl[k][i] * sl;
      res = std::max({res, ll[i] * std::max(0.0, -lg), std::abs((cap - ll[i]) * sl),
                      ll[i] - cap, -ll[i]});
    }
    if (std::isfinite(ug)) {
      const double su = std::max(0.0, -ug);
      const double cap = data.zu[k][i] + data.Zu[k][i] * su;
      res = std::max({res, lu[i] * std::max(0.0, ug), std::abs((cap - lu[i]) * su),
                      lu[i] - cap, -lu[i]});
    }
  }
  return res;
}

// largest violation of the enforced path constraints at the current iterate
double NmpcCore::path_violation() {
  double v = 0.0;
  for (int k = 0; k <= N; ++k) {
    const bool term = k == N;
    con.evaluate(xs[k], us[std::min(k, N - 1)], term, g[k], nullptr, nullptr);
    const VectorXd& lo = term ? lower_t : lower_s;
    const VectorXd& hi = term ? upper_t : upper_s;
    const int b = con.state_rows_begin(term);
    const int e = k < state_free_nodes ? b + con.state_rows() : b;
    for (int i = 0; i < g[k].size(); ++i) {
      if (i >= b && i < e) continue;
      v = std::max({v, lo[i] - g[k][i], g[k][i] - hi[i]});
    }
  }
  return v;
}

// the measurement's gap to the iterate (dx0) and the NLP's KKT residual and
// cost at the linearisation point
void NmpcCore::measure_point(SolvePoint& at) {
  local_coordinates(xs[0], xmeas, dx0);
  at.kkt = std::max(kkt_prepared, dx0.cwiseAbs().maxCoeff());
  at.cost = cost_prepared;
}

}  // namespace cablesim::nmpc::detail
