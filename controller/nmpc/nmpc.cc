#include "controller/nmpc/nmpc.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "controller/nmpc/constraints.h"
#include "controller/nmpc/cost.h"
#include "controller/nmpc/model.h"
#include "controller/qp/ocp_qp.h"

namespace cablesim::nmpc {

using namespace layout;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::success: return "success";
    case SolveStatus::max_iterations: return "max_iterations";
    case SolveStatus::qp_failure: return "qp_failure";
    case SolveStatus::nan_detected: return "nan_detected";
    case SolveStatus::infeasible: return "infeasible";
  }
  return "unknown";
}

const char* to_string(Fallback f) {
  switch (f) {
    case Fallback::none: return "none";
    case Fallback::shifted_previous: return "shifted_previous";
    case Fallback::hold_pose: return "hold_pose";
  }
  return "unknown";
}

Reference::Reference(const NmpcParams& params)
    : x(params.nodes + 1, VectorXd::Zero(nx(params.model.num_cables()))),
      u(params.nodes, VectorXd::Zero(nu(params.model.num_cables()))),
      heading(params.model.num_cables(), 0.0) {
  for (auto& xk : x) xk[kQ] = 1.0;
}

void Reference::set_constant(const Vec3& p, const Vec4& q, double tension) {
  const int n = static_cast<int>(heading.size());
  for (auto& xk : x) {
    xk.setZero();
    xk.segment<3>(kP) = p;
    xk.segment<4>(kQ) = q;
  }
  for (auto& uk : u) {
    uk.setZero();
    for (int i = 0; i < n; ++i) uk[t(i)] = tension;
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

qp::OcpQpOptions qp_options(const SolverParams& s) {
  qp::OcpQpOptions o;
  o.max_iterations = s.qp_max_iterations;
  o.tol_stationarity = o.tol_equality = o.tol_inequality = o.tol_complementarity = s.qp_tol;
  o.regularization = s.qp_regularization;
  o.warm_start = s.qp_warm_start;
  if (s.mode == SolverMode::rti && s.restart_floor > 0) {
    o.warm_start = true;
    o.warm_start_min = s.restart_floor;
  }
  // rti: the QPs of (re)starts stop at the barrier floor of the real-time
  // steps that follow them, a well-centred start for those
  if (s.mode == SolverMode::rti) o.tol_complementarity = std::max(s.qp_tol, s.barrier_min);
  // rti: the dual part of a step's update done by the next preparation's
  // backward pass, node by node (the feedback moves only x and u); whatever
  // reads the multipliers before it completes the update first
  o.rt_defer_update = s.mode == SolverMode::rti;
  o.rt_mu_min = s.barrier_min;
  return o;
}

const NmpcParams& validated(const NmpcParams& p) {
  p.validate();
  return p;
}

// the nodes k = 0..N with k dt < t (a node on t itself, to rounding, is not)
int free_nodes(double t, double dt, int N) {
  return static_cast<int>(std::min<double>(N + 1, std::ceil(t / dt - 1e-9)));
}

}  // namespace

struct Nmpc::Impl final : qp::OcpQpStageWriter {
  explicit Impl(const NmpcParams& params);

  // --- helpers (all allocation-free) ---
  bool normalize_state(const Eigen::Ref<const VectorXd>& in, VectorXd& out) const;
  void hold_trajectory(const VectorXd& x, std::vector<VectorXd>& X, std::vector<VectorXd>& U);
  double node_blocks(int k, const VectorXd& x, const VectorXd& u, const VectorXd& x1,
                     const VectorXd& xref, const VectorXd& uref);
  double node_blocks_at_iterate(int k);
  void swap_hot(int k);
  void release_hot();
  void write_data();
  void declare_structure();
  void linearize_node(int k);
  void linearize();
  void write_stage(int k) override;
  void prepare_step(bool fused);
  // rti: the QP of a restart at the current data (data.x0 set by the caller)
  // from the start of solver.restart_floor; a warm start that fails is
  // solved once more from a cold start. the solver's stats are those of the
  // last solve; a failed first try is counted in the result
  struct RestartSolve {
    qp::OcpQpStatus status;
    int failed_iterations = 0;   // of a failed first try
    double failed_time_s = 0.0;  // its wall time
  };
  RestartSolve solve_restart();
  void zero_primal();
  void release_state_rows(int k);
  double kkt_residual(int k);
  double path_violation();
  void step(const qp::OcpQpSolution& sol);
  void shift_trajectory(std::vector<VectorXd>& X, std::vector<VectorXd>& U, double dt);
  void shift_multipliers(int nodes);
  void clear_multipliers();
  void fill_penalties();
  void set_output_from_iterate();
  void build_uav_references();
  SolveStats& fail(SolveStatus status);

  NmpcParams p;
  int n, N;
  double dt;
  int state_free_nodes;  // nodes 0.. below it leave the state-only rows free
  LoadCableModel model;
  Rk4 rk4;
  TangentLinearization lin;
  Constraints con;
  TrackingCost cost;
  UavReferenceBuilder uav_builder;
  qp::OcpQpDims dims;
  qp::OcpQpData data;
  qp::OcpQpSolution sol;
  qp::OcpQpSolver solver;

  // iterate and reference
  std::vector<VectorXd> xs, us, xs_tmp, us_tmp;
  std::vector<VectorXd> xr, ur;
  std::vector<double> heading;
  // linearisation workspace
  VectorXd phi, xtmp, dx0, gx, gu, gu_t, xmeas, xlast;  // gu_t: empty (no terminal input)
  Rk4Sensitivity sens;
  std::vector<VectorXd> g;              // constraint values per node
  VectorXd lower_s, upper_s, l1_s, quad_s, lower_t, upper_t, l1_t, quad_t;
  VectorXd dlam_s, dlam_t;              // lam_ug - lam_lg of a node
  // output
  std::vector<VectorXd> out_x, out_u;
  std::vector<std::vector<UavReference>> uav_refs;
  // static tensions of the hold trajectory
  Eigen::Matrix<double, 6, Eigen::Dynamic> eq_A;
  MatrixXd eq_M;
  VectorXd eq_rhs, eq_t;
  Eigen::LLT<MatrixXd> eq_llt;

  bool initialized = false;      // iterate valid
  bool linearized = false;       // QP data built at the current iterate
  bool reference_ok = true;      // last prepare() had a valid reference
  bool reinit_pending = false;   // re-initialise from the next good measurement
  bool have_measurement = false; // xlast holds a valid measurement
  bool output_valid = false, output_hold = false;
  // rti: the multipliers are those of a solved QP or a real-time step (else
  // the next feedback solves its QP to convergence), and whether the QP
  // solver holds a prepared step for the current linearisation
  bool rt_warm = false;
  bool rt_prepared = false;
  bool rt_restarted = false;  // the prepared step comes from a cold QP solve
  int rt_newton = 0;          // Newton systems of the preparation
  qp::OcpQpStatus rt_prepare_status = qp::OcpQpStatus::success;
  // KKT residual and cost at the linearisation point (by linearize())
  double kkt_prepared = 0.0, cost_prepared = 0.0;
  int lin_first = 0;  // prepare_step(true): the lowest node linearised so far
  // prepare_step(true) writes the matrices of nodes 0..N-1 into one set of
  // blocks that stays in cache: swapped into the data's stage k while the QP
  // solver loads and factorises it (see qp::OcpQpStageWriter), then swapped
  // out, so the data's matrices of those nodes are out of date (data_stale)
  // until write_data(). used when the nodes share one declared structure and
  // the solver does not read the matrices after loading them
  struct Blocks {
    MatrixXd A, B, Q, R, S, C, D;
  } hot;
  bool hot_ok = false;
  int hot_at = -1;  // the stage holding the hot blocks, -1: none
  bool data_stale = false;
  SolveStats stats;
};

Nmpc::Impl::Impl(const NmpcParams& params)
    : p(validated(params)),
      n(params.model.num_cables()),
      N(params.nodes),
      dt(params.horizon / params.nodes),
      state_free_nodes(free_nodes(params.constraints.state_free_time, dt, params.nodes)),
      model(params.model),
      rk4(model, params.solver.rk4_substeps),
      lin(n),
      con(model, params.constraints),
      cost(model, params.weights),
      uav_builder(model, params.nodes, dt),
      dims(qp::OcpQpDims::uniform(N, ntx(n), nu(n), con.rows(false), con.rows(true))),
      data(dims),
      sol(dims),
      solver(dims, qp_options(params.solver)),
      xs(N + 1, VectorXd(nx(n))),
      us(N, VectorXd(nu(n))),
      xs_tmp(N + 1, VectorXd(nx(n))),
      us_tmp(N, VectorXd(nu(n))),
      xr(N + 1, VectorXd(nx(n))),
      ur(N, VectorXd(nu(n))),
      heading(n, 0.0),
      phi(nx(n)),
      xtmp(nx(n)),
      dx0(ntx(n)),
      gx(ntx(n)),
      gu(nu(n)),
      gu_t(0),
      xmeas(nx(n)),
      xlast(nx(n)),
      sens(n),
      lower_s(con.rows(false)),
      upper_s(con.rows(false)),
      l1_s(con.rows(false)),
      quad_s(con.rows(false)),
      lower_t(con.rows(true)),
      upper_t(con.rows(true)),
      l1_t(con.rows(true)),
      quad_t(con.rows(true)),
      dlam_s(con.rows(false)),
      dlam_t(con.rows(true)),
      out_x(N + 1, VectorXd::Zero(nx(n))),
      out_u(N, VectorXd::Zero(nu(n))),
      uav_refs(n, std::vector<UavReference>(N + 1)),
      eq_A(6, n),
      eq_M(n, n),
      eq_rhs(n),
      eq_t(n),
      eq_llt(n) {
  for (int k = 0; k <= N; ++k) g.emplace_back(con.rows(k == N));
  const Reference ref(p);
  for (int k = 0; k <= N; ++k) xr[k] = ref.x[k];
  for (int k = 0; k < N; ++k) ur[k] = ref.u[k];
  fill_penalties();
  clear_multipliers();
  declare_structure();
}

// the constraint bounds enter the QP as lg = lower - g, ug = upper - g
void Nmpc::Impl::fill_penalties() {
  con.bounds(false, lower_s, upper_s, l1_s, quad_s);
  con.bounds(true, lower_t, upper_t, l1_t, quad_t);
  for (int k = 0; k <= N; ++k) {
    const bool term = k == N;
    data.zl[k] = data.zu[k] = term ? l1_t : l1_s;
    data.Zl[k] = data.Zu[k] = term ? quad_t : quad_s;
  }
}

bool Nmpc::Impl::normalize_state(const Eigen::Ref<const VectorXd>& in, VectorXd& out) const {
  if (in.size() != nx(n) || !in.allFinite()) return false;
  out = in;
  const double nq = out.segment<4>(kQ).norm();
  if (nq < 1e-6) return false;
  out.segment<4>(kQ) /= nq;
  for (int i = 0; i < n; ++i) {
    const double ns = out.segment<3>(s(i)).norm();
    if (ns < 1e-6) return false;
    out.segment<3>(s(i)) /= ns;
  }
  return true;
}

// load at rest at the pose of x with the cables as measured and the tensions
// of static equilibrium: min |A t - b|^2 + eps |t - t_mean|^2 with
// A t = [sum t_j s_j; sum t_j (R^T s_j x rho_j)], b = [m g; 0]
void Nmpc::Impl::hold_trajectory(const VectorXd& x, std::vector<VectorXd>& X,
                                 std::vector<VectorXd>& U) {
  const ModelParams& mp = p.model;
  const Mat3 R = quat_to_rot(x.segment<4>(kQ));
  for (int j = 0; j < n; ++j) {
    const Vec3 sj = x.segment<3>(s(j));
    eq_A.block<3, 1>(0, j) = sj;
    eq_A.block<3, 1>(3, j) = (R.transpose() * sj).cross(mp.attach[j]);
  }
  Eigen::Matrix<double, 6, 1> b;
  b << mp.load_mass * mp.gravity, Vec3::Zero();
  const double t_mean = mp.load_mass * mp.gravity.norm() / n;
  const double eps = 1e-6;
  eq_M.noalias() = eq_A.transpose() * eq_A;
  eq_M.diagonal().array() += eps;
  eq_rhs.noalias() = eq_A.transpose() * b;
  eq_rhs.array() += eps * t_mean;
  eq_llt.compute(eq_M);
  eq_t = eq_llt.solve(eq_rhs);
  for (int k = 0; k <= N; ++k) {
    X[k] = x;
    X[k].segment<3>(kV).setZero();
    X[k].segment<3>(kW).setZero();
    for (int j = 0; j < n; ++j) X[k].segment<6>(r(j)).setZero();
  }
  for (int k = 0; k < N; ++k) {
    U[k].setZero();
    for (int j = 0; j < n; ++j) U[k][t(j)] = std::max(eq_t[j], 0.0);
  }
}

// the QP blocks of node k into data (and g[k]): k < N the dynamics from x
// to the next node x1 with the input u, the stage cost and the path rows;
// k = N the terminal cost and rows (u: the last input, for their sizes).
// only the structural entries of the blocks are written (see
// declare_structure). returns the node's cost
double Nmpc::Impl::node_blocks(int k, const VectorXd& x, const VectorXd& u, const VectorXd& x1,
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
// stay zero outside the structure (checked by structure_violations())
void Nmpc::Impl::declare_structure() {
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
  // one set of blocks serves nodes 0..N-1 if they share the pattern (each
  // node then overwrites every entry the one before wrote)
  const auto same = [](const MatrixXd& a, const MatrixXd& b) {
    return ((a.array() != 0.0) == (b.array() != 0.0)).all();
  };
  hot_ok = !solver.matrices_read_after_load();
  for (int k = 1; k < N && hot_ok; ++k)
    hot_ok = same(pattern.A[k], pattern.A[0]) && same(pattern.B[k], pattern.B[0]) &&
             same(pattern.Q[k], pattern.Q[0]) && same(pattern.R[k], pattern.R[0]) &&
             same(pattern.S[k], pattern.S[0]) && same(pattern.C[k], pattern.C[0]) &&
             same(pattern.D[k], pattern.D[0]);
  if (hot_ok) hot = Blocks{data.A[0], data.B[0], data.Q[0], data.R[0], data.S[0], data.C[0], data.D[0]};
}

// the hot blocks in place of the data's matrices of node k (and back)
void Nmpc::Impl::swap_hot(int k) {
  data.A[k].swap(hot.A);
  data.B[k].swap(hot.B);
  data.Q[k].swap(hot.Q);
  data.R[k].swap(hot.R);
  data.S[k].swap(hot.S);
  data.C[k].swap(hot.C);
  data.D[k].swap(hot.D);
}

void Nmpc::Impl::release_hot() {
  if (hot_at >= 0) swap_hot(hot_at);
  hot_at = -1;
}

// the data's matrices of nodes 0..N-1 rebuilt at the linearisation point
// (the iterate), if the fused pass left them out of date
void Nmpc::Impl::write_data() {
  if (!data_stale) return;
  for (int k = 0; k < N; ++k) node_blocks_at_iterate(k);
  data_stale = false;
}

// node_blocks of node k at the iterate
double Nmpc::Impl::node_blocks_at_iterate(int k) {
  const int kp = std::min(k + 1, N), ku = std::min(k, N - 1);
  return node_blocks(k, xs[k], us[ku], xs[kp], xr[k], ur[ku]);
}

// the QP data of node k at the iterate, its cost and KKT residual added to
// cost_prepared and kkt_prepared (the residual is taken while the node's
// blocks are still in cache)
void Nmpc::Impl::linearize_node(int k) {
  const bool term = k == N;
  cost_prepared += node_blocks_at_iterate(k);
  data.lg[k] = (term ? lower_t : lower_s) - g[k];
  data.ug[k] = (term ? upper_t : upper_s) - g[k];
  release_state_rows(k);
  kkt_prepared = std::max(kkt_prepared, kkt_residual(k));
}

// the QP data at the iterate, node by node
void Nmpc::Impl::linearize() {
  solver.complete_update(sol);  // kkt_residual reads the multipliers
  cost_prepared = kkt_prepared = 0.0;
  for (int k = 0; k <= N; ++k) linearize_node(k);
  data_stale = false;
  linearized = true;
  rt_prepared = false;
}

// prepare_step(true): node k linearised right before the QP solver's backward
// pass reads it (timed as linearisation), its matrices into the hot blocks
void Nmpc::Impl::write_stage(int k) {
  const auto t0 = Clock::now();
  release_hot();
  if (hot_ok && k < N) {
    swap_hot(k);
    hot_at = k;
    data_stale = true;
  }
  linearize_node(k);
  lin_first = k;
  stats.linearize_time_s += seconds_since(t0);
}

// the QP's primal iterate at the linearisation point (zero steps)
void Nmpc::Impl::zero_primal() {
  for (int k = 0; k <= N; ++k) sol.x[k].setZero();
  for (int k = 0; k < N; ++k) sol.u[k].setZero();
}

// rti: the interior-point step at the current linearisation, up to the
// measurement, from the linearisation point (x_0 = 0 predicted). a short
// predicted step (see SolverParams::restart_step) is followed by more steps
// at the predicted state, up to solver.newton_steps Newton systems in all,
// then replaced by the QP solved (from the start of solver.restart_floor).
// fused: the QP data are built on the way by the first Newton system's
// backward pass (the QP solver's writer), from node N to 0, each node in
// cache when the solver reads it; a failed pass leaves the nodes below it to
// be linearised after.
void Nmpc::Impl::prepare_step(bool fused) {
  if (!fused) write_data();
  data.x0.setZero();
  zero_primal();
  if (fused) {
    cost_prepared = kkt_prepared = 0.0;
    lin_first = N + 1;
  }
  rt_prepared = true;
  rt_restarted = false;
  rt_newton = 0;
  for (;;) {
    const double lin0 = stats.linearize_time_s;
    rt_prepare_status = solver.prepare(data, sol, fused ? this : nullptr);
    stats.factor_time_s += solver.stats().factor_time_s - (stats.linearize_time_s - lin0);
    if (fused) {
      for (int k = lin_first - 1; k >= 0; --k) write_stage(k);
      release_hot();
      linearized = true;
      fused = false;
    }
    ++rt_newton;
    if (rt_prepare_status != qp::OcpQpStatus::success) break;
    if (solver.stats().step_length >= p.solver.restart_step) return;
    if (rt_newton >= p.solver.newton_steps) break;
    // take the predicted step and prepare again from there
    if (solver.feedback(data.x0, sol) != qp::OcpQpStatus::success) break;
    write_data();
  }
  rt_restarted = true;
  const RestartSolve r = solve_restart();  // its time is part of the preparation's
  rt_prepare_status = r.status;
  rt_newton += r.failed_iterations + solver.stats().iterations;
  if (rt_prepare_status != qp::OcpQpStatus::success) return;
  // the step from the solution: zero at x0 = 0, the feedback law otherwise
  rt_prepare_status = solver.prepare(data, sol);
  stats.factor_time_s += solver.stats().factor_time_s;
}

Nmpc::Impl::RestartSolve Nmpc::Impl::solve_restart() {
  write_data();
  zero_primal();
  RestartSolve r{solver.solve(data, sol)};
  if (r.status == qp::OcpQpStatus::success || !solver.options().warm_start) return r;
  r.failed_iterations = solver.stats().iterations;
  r.failed_time_s = solver.stats().solve_time_s;
  r.status = solver.solve_cold(data, sol);
  return r;
}

// before constraints.state_free_time the state-only rows are left free
void Nmpc::Impl::release_state_rows(int k) {
  if (k >= state_free_nodes) return;
  const int b = con.state_rows_begin(k == N), m = con.state_rows();
  data.lg[k].segment(b, m).setConstant(-std::numeric_limits<double>::infinity());
  data.ug[k].segment(b, m).setConstant(std::numeric_limits<double>::infinity());
}

// inf-norm of the first-order optimality conditions of the soft-constrained
// NLP at the current iterate, with the multipliers lam of the last QP and the
// optimal slacks sl = max(0, lower - g), su = max(0, g - upper): stationarity,
// shooting gaps, lam (g - lower + sl) = 0, (cap - lam) sl = 0 and
// 0 <= lam <= cap = l1 + quadratic sl (same for the upper side). the
// stationarity w.r.t. x_0 is excluded (its multiplier is free), and so is
// the initial-state residual (the caller adds it). the terms of node k, from
// its QP data.
double Nmpc::Impl::kkt_residual(int k) {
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
double Nmpc::Impl::path_violation() {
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

void Nmpc::Impl::step(const qp::OcpQpSolution& s) {
  for (int k = 0; k <= N; ++k) {
    retract(xs[k], s.x[k], xtmp);
    xs[k] = xtmp;
    if (k < N) us[k] += s.u[k];
  }
}

void Nmpc::Impl::shift_trajectory(std::vector<VectorXd>& X, std::vector<VectorXd>& U, double d) {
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

void Nmpc::Impl::shift_multipliers(int m) {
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

void Nmpc::Impl::clear_multipliers() {
  solver.complete_update(sol);  // nothing of the step left to land on the cleared values
  rt_warm = false;
  for (int k = 0; k <= N; ++k) {
    if (k < N) sol.pi[k].setZero();
    sol.lam_lg[k].setZero();
    sol.lam_ug[k].setZero();
  }
  sol.lam_x0.setZero();
}

void Nmpc::Impl::build_uav_references() { uav_builder.build(out_x, out_u, heading, uav_refs); }

void Nmpc::Impl::set_output_from_iterate() {
  for (int k = 0; k <= N; ++k) out_x[k] = xs[k];
  for (int k = 0; k < N; ++k) out_u[k] = us[k];
  output_valid = true;
  output_hold = false;
  build_uav_references();
}

// failed step: keep the iterate, fall back on the output side
SolveStats& Nmpc::Impl::fail(SolveStatus status) {
  stats.status = status;
  stats.consecutive_failures += 1;
  clear_multipliers();
  if (output_valid && !output_hold && stats.consecutive_failures <= p.solver.fallback_steps) {
    stats.fallback = Fallback::shifted_previous;
  } else if (output_hold) {
    stats.fallback = Fallback::hold_pose;
  } else if (have_measurement) {
    hold_trajectory(xlast, out_x, out_u);
    output_valid = output_hold = true;
    build_uav_references();
    stats.fallback = Fallback::hold_pose;
  } else {
    stats.fallback = Fallback::none;
  }
  if (stats.consecutive_failures > p.solver.fallback_steps) reinit_pending = true;
  return stats;
}

// --- public interface ---------------------------------------------------------

Nmpc::Nmpc(const NmpcParams& params) : impl_(std::make_unique<Impl>(params)) {}
Nmpc::~Nmpc() = default;

const NmpcParams& Nmpc::params() const { return impl_->p; }
int Nmpc::num_cables() const { return impl_->n; }
int Nmpc::nodes() const { return impl_->N; }
double Nmpc::dt() const { return impl_->dt; }
int Nmpc::state_free_nodes() const { return impl_->state_free_nodes; }

SolveStatus Nmpc::reset(const Eigen::Ref<const VectorXd>& x) {
  Impl& m = *impl_;
  if (!m.normalize_state(x, m.xmeas)) return SolveStatus::nan_detected;
  m.hold_trajectory(m.xmeas, m.xs, m.us);
  m.clear_multipliers();
  m.initialized = true;
  m.reinit_pending = false;
  m.linearized = false;
  return SolveStatus::success;
}

SolveStatus Nmpc::prepare(const Reference& ref) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  bool ok = static_cast<int>(ref.x.size()) == m.N + 1 && static_cast<int>(ref.u.size()) == m.N &&
            static_cast<int>(ref.heading.size()) == m.n;
  for (int k = 0; ok && k <= m.N; ++k) {
    ok = ref.x[k].size() == nx(m.n) && ref.x[k].allFinite() && ref.x[k].segment<4>(kQ).norm() > 1e-6;
    if (ok && k < m.N) ok = ref.u[k].size() == nu(m.n) && ref.u[k].allFinite();
  }
  for (int i = 0; ok && i < m.n; ++i) ok = std::isfinite(ref.heading[i]);
  m.reference_ok = ok;
  if (!ok) {
    m.stats.prepare_time_s = seconds_since(t0);
    return SolveStatus::nan_detected;
  }
  for (int k = 0; k <= m.N; ++k) {
    m.xr[k] = ref.x[k];
    m.xr[k].segment<4>(kQ).normalize();
  }
  for (int k = 0; k < m.N; ++k) m.ur[k] = ref.u[k];
  m.heading = ref.heading;
  m.stats.linearize_time_s = m.stats.factor_time_s = 0.0;
  if (m.initialized && !m.reinit_pending) {
    if (m.p.solver.mode == SolverMode::rti && m.rt_warm) {
      m.prepare_step(true);  // the linearisation fused into its backward pass
    } else {
      const auto t_lin = Clock::now();
      m.linearize();
      m.stats.linearize_time_s = seconds_since(t_lin);
    }
  } else {
    m.linearized = false;
  }
  m.stats.prepare_time_s = seconds_since(t0);
  return SolveStatus::success;
}

SolveStats Nmpc::feedback(const Eigen::Ref<const VectorXd>& x) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  SolveStats& st = m.stats;
  st.sqp_iterations = st.qp_iterations = st.qp_status = 0;
  st.qp_time_s = 0.0;
  const auto done = [&](SolveStats& s) {
    s.feedback_time_s = seconds_since(t0);
    return s;
  };

  if (!m.normalize_state(x, m.xmeas)) return done(m.fail(SolveStatus::nan_detected));
  m.xlast = m.xmeas;
  m.have_measurement = true;
  if (!m.reference_ok) return done(m.fail(SolveStatus::nan_detected));
  if (!m.con.bounds_consistent()) return done(m.fail(SolveStatus::infeasible));
  // first call or after a long failure: start from the measured pose
  if (!m.initialized || m.reinit_pending) {
    m.hold_trajectory(m.xmeas, m.xs, m.us);
    m.clear_multipliers();
    m.initialized = true;
    m.reinit_pending = false;
    m.linearized = false;
  }
  const bool sqp = m.p.solver.mode == SolverMode::sqp;
  const bool rt = m.p.solver.mode == SolverMode::rti && m.rt_warm;
  if (!m.linearized) m.linearize();
  if (rt && !m.rt_prepared) m.prepare_step(false);

  local_coordinates(m.xs[0], m.xmeas, m.dx0);
  double kkt = std::max(m.kkt_prepared, m.dx0.cwiseAbs().maxCoeff());
  double cost_at = m.cost_prepared;
  SolveStatus status = SolveStatus::success;
  // bookkeeping of one QP (or real-time step); false: the step failed
  const auto qp_done = [&](qp::OcpQpStatus qs) {
    const qp::OcpQpStats& qst = m.solver.stats();
    st.qp_status = static_cast<int>(qs);
    st.qp_iterations += qst.iterations;
    st.qp_time_s += qst.solve_time_s;
    st.sqp_iterations += 1;
    m.linearized = false;
    bool finite = true;
    for (int k = 0; finite && k <= m.N; ++k)
      finite = m.sol.x[k].allFinite() && (k == m.N || m.sol.u[k].allFinite());
    if (qs == qp::OcpQpStatus::nan_detected || !finite) {
      m.fail(SolveStatus::nan_detected);
      return false;
    }
    if (qs != qp::OcpQpStatus::success) {
      m.fail(SolveStatus::qp_failure);
      return false;
    }
    m.step(m.sol);
    m.rt_warm = true;
    return true;
  };
  st.step_length = 1.0;
  st.restarted = false;
  if (rt) {
    // the prepared interior-point step, fed back the measurement
    m.rt_prepared = false;
    qp::OcpQpStatus qs = m.rt_prepare_status;
    st.restarted = m.rt_restarted;
    st.qp_iterations = m.rt_newton - 1;  // the last one is counted by its feedback
    if (qs == qp::OcpQpStatus::success) {
      qs = m.solver.feedback(m.dx0, m.sol);
      st.step_length = m.solver.stats().step_length;
      // the measurement changes the active set: the QP solved (from the
      // start of solver.restart_floor)
      if (qs == qp::OcpQpStatus::success && st.step_length < m.p.solver.restart_step) {
        st.restarted = true;
        st.qp_iterations += m.solver.stats().iterations;
        st.qp_time_s += m.solver.stats().solve_time_s;
        m.data.x0 = m.dx0;
        const Impl::RestartSolve r = m.solve_restart();
        qs = r.status;
        st.qp_iterations += r.failed_iterations;
        st.qp_time_s += r.failed_time_s;
      }
    }
    if (!qp_done(qs)) return done(st);
  }
  while (!rt) {
    if (sqp && kkt <= m.p.solver.tol_kkt) break;
    if (sqp && st.sqp_iterations == m.p.solver.max_iterations) {
      status = SolveStatus::max_iterations;
      break;
    }
    // one QP at the current linearisation
    m.data.x0 = m.dx0;
    if (m.solver.options().warm_start) {  // qp_warm_start, or rti's restart_floor
      m.zero_primal();
      m.sol.x[0] = m.dx0;
    }
    m.write_data();
    if (!qp_done(m.solver.solve(m.data, m.sol))) return done(st);
    if (!sqp) break;
    // re-linearise at the new iterate for the next iteration and the check
    m.linearize();
    local_coordinates(m.xs[0], m.xmeas, m.dx0);
    kkt = std::max(m.kkt_prepared, m.dx0.cwiseAbs().maxCoeff());
    cost_at = m.cost_prepared;
  }
  st.status = status;
  st.kkt_residual = kkt;
  st.cost = cost_at;
  st.max_violation = m.path_violation();
  st.consecutive_failures = 0;
  st.fallback = Fallback::none;
  m.set_output_from_iterate();
  return done(st);
}

long Nmpc::structure_violations() {
  Impl& m = *impl_;
  long n = m.solver.outside_structure(m.data);
  // the hot blocks, as node 0's (hot_ok implies a declared structure)
  if (m.hot_ok) {
    m.swap_hot(0);
    n += m.solver.outside_structure(m.data);
    m.swap_hot(0);
  }
  return n;
}

const qp::OcpQpSolution& Nmpc::qp_iterate() {
  impl_->solver.complete_update(impl_->sol);
  return impl_->sol;
}

void Nmpc::shift() { shift(impl_->dt); }

void Nmpc::shift(double d) {
  Impl& m = *impl_;
  if (!(d > 0) || !std::isfinite(d)) return;
  if (m.initialized) {
    m.shift_trajectory(m.xs, m.us, d);
    m.shift_multipliers(static_cast<int>(std::lround(d / m.dt)));
    m.linearized = false;
  }
  if (m.output_valid && !m.output_hold) {
    m.shift_trajectory(m.out_x, m.out_u, d);
    m.build_uav_references();
  }
}

void Nmpc::set_constraint_bounds(const ConstraintParams& c) {
  impl_->con.set_bounds(c);
  impl_->fill_penalties();
  impl_->linearized = false;
}

const VectorXd& Nmpc::state(int k) const { return impl_->out_x[k]; }
const VectorXd& Nmpc::input(int k) const { return impl_->out_u[k]; }
const UavReference& Nmpc::uav_reference(int i, int k) const { return impl_->uav_refs[i][k]; }
UavReference Nmpc::uav_reference_at(int i, double tau) const {
  return interpolate_uav_reference(impl_->uav_refs[i], impl_->dt, tau);
}
const SolveStats& Nmpc::stats() const { return impl_->stats; }

}  // namespace cablesim::nmpc
