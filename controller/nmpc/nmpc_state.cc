// construction, the measured state, the hold trajectory, failures and output.
#include "controller/nmpc/nmpc_impl.h"

#include <algorithm>
#include <cmath>

namespace cablesim::nmpc::detail {

using namespace layout;
using Eigen::VectorXd;

namespace {

qp::OcpQpOptions qp_options(const SolverParams& s) {
  qp::OcpQpOptions o;
  o.max_iterations = s.qp_max_iterations;
  o.tol_stationarity = o.tol_equality = o.tol_inequality = o.tol_complementarity = s.qp_tol;
  o.regularization = s.qp_regularization;
  o.warm_start = s.qp_warm_start;
  // the NMPC's warm starts lift the pairs and leave them off the central
  // path: its QPs change from one start to the next more than neighbouring
  // QPs do, and the central start measured worse in its restarts
  // (docs/speed.md)
  o.warm_start_min = kWarmStartLift;
  o.warm_start_mu = 0.0;
  // rti: restarts warm from restart_floor, or under a budget from its
  // continuation floor (a capped restart's iterate is where the next one
  // goes on, see SolverParams::restart_floor)
  const double floor = s.restart_floor > 0 ? s.restart_floor : s.budget > 0 ? kBudgetRestartFloor : 0.0;
  if (s.mode == SolverMode::rti && floor > 0) {
    o.warm_start = true;
    o.warm_start_min = floor;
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

NmpcCore::NmpcCore(const NmpcParams& params)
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
      uav_builder(model, params.nodes, dt, params.reference_input),
      dims(qp::OcpQpDims::uniform(N, ntx(n), nu(n), con.rows(false), con.rows(true))),
      data(dims),
      sol(dims),
      solver(dims, qp_options(params.solver)),
      mode(make_strategy(params.solver.mode)),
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
      step_tension(n),
      uav_refs(n, std::vector<UavReference>(N + 1)),
      eq_A(6, n),
      eq_M(n, n),
      eq_rhs(n),
      eq_t(n),
      eq_llt(n),
      unit_cost(StepCostModel::calibrated(n, N)) {
  for (int k = 0; k <= N; ++k) g.emplace_back(con.rows(k == N));
  const Reference ref(p);
  for (int k = 0; k <= N; ++k) xr[k] = ref.x[k];
  for (int k = 0; k < N; ++k) ur[k] = ref.u[k];
  fill_penalties();
  clear_multipliers();
  declare_structure();
}

// the constraint bounds enter the QP as lg = lower - g, ug = upper - g
void NmpcCore::fill_penalties() {
  con.bounds(false, lower_s, upper_s, l1_s, quad_s);
  con.bounds(true, lower_t, upper_t, l1_t, quad_t);
  for (int k = 0; k <= N; ++k) {
    const bool term = k == N;
    data.zl[k] = data.zu[k] = term ? l1_t : l1_s;
    data.Zl[k] = data.Zu[k] = term ? quad_t : quad_s;
  }
}

bool NmpcCore::normalize_state(const Eigen::Ref<const VectorXd>& in, VectorXd& out) const {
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
void NmpcCore::hold_trajectory(const VectorXd& x, std::vector<VectorXd>& X,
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

void NmpcCore::build_uav_references() { uav_builder.build(out_x, out_u, heading, uav_refs); }

void NmpcCore::set_output_from_iterate() {
  for (int k = 0; k <= N; ++k) out_x[k] = xs[k];
  for (int k = 0; k < N; ++k) out_u[k] = us[k];
  output = OutputState::plan;
  build_uav_references();
}

// the iterate at the load held at rest at the pose of x (normalised)
void NmpcCore::init_from(const VectorXd& x) {
  hold_trajectory(x, xs, us);
  // with no plan in effect the team hovers on the static tensions
  if (output != OutputState::plan) hold_tension_step(us, p.constraints.tension_rate.period);
  clear_multipliers();
  iterate = IterateState::valid;
  qp = QpState::stale;
}

// successful step: its stats, the new iterate as output
void NmpcCore::accept(const SolvePoint& at) {
  stats.status = at.status;
  stats.kkt_residual = at.kkt;
  stats.cost = at.cost;
  stats.max_violation = path_violation();
  stats.consecutive_failures = 0;
  stats.fallback = Fallback::none;
  set_output_from_iterate();
}

// failed step: keep the iterate, fall back on the output side
SolveStats& NmpcCore::fail(SolveStatus status) {
  stats.status = status;
  stats.consecutive_failures += 1;
  clear_multipliers();
  if (output == OutputState::plan && stats.consecutive_failures <= p.solver.fallback_steps) {
    stats.fallback = Fallback::shifted_previous;
  } else if (output == OutputState::hold_pose) {
    stats.fallback = Fallback::hold_pose;
  } else if (have_measurement) {
    hold_trajectory(xlast, out_x, out_u);
    output = OutputState::hold_pose;
    build_uav_references();
    stats.fallback = Fallback::hold_pose;
  } else {
    stats.fallback = Fallback::none;
  }
  // past the shifted fallback: the next good measurement re-initialises
  if (stats.consecutive_failures > p.solver.fallback_steps && iterate == IterateState::valid)
    iterate = IterateState::reinit_pending;
  return stats;
}

}  // namespace cablesim::nmpc::detail
