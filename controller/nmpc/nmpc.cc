// the public interface of the NMPC: the control step's phases (the state
// and the modes are in nmpc_impl.h).
#include "controller/nmpc/nmpc.h"

#include <cmath>

#include "controller/nmpc/nmpc_impl.h"

namespace cablesim::nmpc {

using namespace layout;
using detail::Clock;
using detail::NmpcCore;
using detail::seconds_since;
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

void Reference::set_pose(int k, const Vec3& p, const Vec4& q) {
  VectorXd& xk = x[k];
  xk.setZero();
  xk.segment<3>(kP) = p;
  xk.segment<4>(kQ) = q;
}

void Reference::set_tensions(int k, double tension) {
  const int n = static_cast<int>(heading.size());
  VectorXd& uk = u[k];
  uk.setZero();
  for (int i = 0; i < n; ++i) uk[t(i)] = tension;
}

void Reference::set_constant(const Vec3& p, const Vec4& q, double tension) {
  for (size_t k = 0; k < x.size(); ++k) set_pose(static_cast<int>(k), p, q);
  for (size_t k = 0; k < u.size(); ++k) set_tensions(static_cast<int>(k), tension);
}

Nmpc::Nmpc(const NmpcParams& params) : impl_(std::make_unique<NmpcCore>(params)) {}
Nmpc::~Nmpc() = default;

const NmpcParams& Nmpc::params() const { return impl_->p; }
int Nmpc::num_cables() const { return impl_->n; }
int Nmpc::nodes() const { return impl_->N; }
double Nmpc::dt() const { return impl_->dt; }
int Nmpc::state_free_nodes() const { return impl_->state_free_nodes; }

SolveStatus Nmpc::reset(const Eigen::Ref<const VectorXd>& x) {
  NmpcCore& m = *impl_;
  if (!m.normalize_state(x, m.xmeas)) return SolveStatus::nan_detected;
  m.init_from(m.xmeas);
  return SolveStatus::success;
}

namespace {
// sizes as built by Reference(params), finite, nonzero attitudes
bool valid_reference(const Reference& ref, int n, int N) {
  bool ok = static_cast<int>(ref.x.size()) == N + 1 && static_cast<int>(ref.u.size()) == N &&
            static_cast<int>(ref.heading.size()) == n;
  for (int k = 0; ok && k <= N; ++k) {
    ok = ref.x[k].size() == nx(n) && ref.x[k].allFinite() && ref.x[k].segment<4>(kQ).norm() > 1e-6;
    if (ok && k < N) ok = ref.u[k].size() == nu(n) && ref.u[k].allFinite();
  }
  for (int i = 0; ok && i < n; ++i) ok = std::isfinite(ref.heading[i]);
  return ok;
}
}  // namespace

SolveStatus Nmpc::prepare(const Reference& ref) {
  NmpcCore& m = *impl_;
  const auto t0 = Clock::now();
  m.lin_count = m.newton_count = 0;
  m.start_budget(false);
  m.stats.budget_limited = false;
  const auto counted = [&] {
    m.end_budget_phase();
    m.stats.prepare_linearizations = m.lin_count;
    m.stats.prepare_newton = m.newton_count;
    m.lin_count = m.newton_count = 0;
  };
  m.reference_ok = valid_reference(ref, m.n, m.N);
  if (!m.reference_ok) {
    counted();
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
  if (m.iterate == detail::IterateState::valid)
    m.mode->prepare(m);
  else
    m.qp = detail::QpState::stale;
  counted();
  m.stats.prepare_time_s = seconds_since(t0);
  return SolveStatus::success;
}

SolveStats Nmpc::feedback(const Eigen::Ref<const VectorXd>& x) {
  NmpcCore& m = *impl_;
  const auto t0 = Clock::now();
  SolveStats& st = m.stats;
  st.sqp_iterations = st.qp_iterations = st.qp_status = 0;
  st.qp_time_s = 0.0;
  m.lin_count = m.newton_count = 0;
  m.start_budget(true);
  const auto done = [&](SolveStats& s) {
    m.end_budget_phase();
    s.feedback_linearizations = m.lin_count;
    s.feedback_newton = m.newton_count;
    m.lin_count = m.newton_count = 0;
    s.feedback_time_s = seconds_since(t0);
    return s;
  };

  if (!m.normalize_state(x, m.xmeas)) return done(m.fail(SolveStatus::nan_detected));
  m.xlast = m.xmeas;
  m.have_measurement = true;
  if (!m.reference_ok) return done(m.fail(SolveStatus::nan_detected));
  if (!m.con.bounds_consistent()) return done(m.fail(SolveStatus::infeasible));
  // first call or after a long failure: start from the measured pose
  if (m.iterate != detail::IterateState::valid) m.init_from(m.xmeas);
  st.step_length = 1.0;
  st.restarted = false;
  detail::SolvePoint at;
  if (m.mode->solve(m, at)) m.accept(at);
  return done(st);
}

void Nmpc::shift() { shift(impl_->dt); }

void Nmpc::shift(double d) {
  NmpcCore& m = *impl_;
  if (!(d > 0) || !std::isfinite(d)) return;
  m.last_shift = d;
  if (m.iterate != detail::IterateState::uninitialised) {
    m.shift_trajectory(m.xs, m.us, d);
    m.shift_multipliers(static_cast<int>(std::lround(d / m.dt)));
    m.qp = detail::QpState::stale;
  }
  if (m.output == detail::OutputState::plan) {
    m.shift_trajectory(m.out_x, m.out_u, d);
    m.build_uav_references();
    m.hold_tension_step(m.out_u, d);
  }
}

void Nmpc::set_constraint_bounds(const ConstraintParams& c) {
  impl_->con.set_bounds(c);
  impl_->fill_penalties();
  impl_->qp = detail::QpState::stale;
}

const VectorXd& Nmpc::state(int k) const { return impl_->out_x[k]; }
const VectorXd& Nmpc::input(int k) const { return impl_->out_u[k]; }
const UavReference& Nmpc::uav_reference(int i, int k) const { return impl_->uav_refs[i][k]; }
UavReference Nmpc::uav_reference_at(int i, double tau) const {
  return interpolate_uav_reference(impl_->uav_refs[i], impl_->dt, tau);
}
const SolveStats& Nmpc::stats() const { return impl_->stats; }

}  // namespace cablesim::nmpc
