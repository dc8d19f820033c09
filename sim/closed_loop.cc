#include "sim/closed_loop.h"

#include <algorithm>
#include <cmath>

#include "controller/nmpc/layout.h"
#include "sim/adapters.h"
#include "sim/horizon_reference.h"

namespace cablesim::sim {

namespace {

long every(double rate, double dt) { return std::max(1L, std::lround(1.0 / (rate * dt))); }

// the scenario as the controllers believe it: the NMPC's nominal CoM offset and
// attach points in place of the truth (the bridge computes the CoM state and
// the cable directions from them)
scenario::Scenario nominal(const scenario::Scenario& s) {
  scenario::Scenario v = s;
  const NominalGeometry g = nominal_geometry(s);
  v.load.com_offset = g.com_offset;
  for (size_t i = 0; i < v.uavs.size(); ++i) v.uavs[i].attach = g.attach[i];
  return v;
}

}  // namespace

ClosedLoop::ClosedLoop(const scenario::Scenario& s, const Physics& physics)
    : s_(s),
      phys_(physics),
      bridge_(physics.model(), physics.index(), nominal(s)),
      clean_(bridge_.make_measurement()),
      meas_(bridge_.make_measurement()),
      sensors_(s.disturbances.sensing, s.seed, s.physics.timestep, clean_),
      skips_(s.disturbances.computation.skip_probability, s.seed),
      nmpc_(std::make_unique<nmpc::Nmpc>(nmpc_params(s))),
      nref_(nmpc_->params()),
      ref_traj_(s.reference),
      consistent_(nmpc_->params().model, rest_forces(s)),
      measured_(static_cast<int>(s.uavs.size())),
      x_(Eigen::VectorXd::Zero(nmpc::layout::nx(static_cast<int>(s.uavs.size())))),
      nmpc_every_(every(s.nmpc.rate, s.physics.timestep)),
      inner_every_(every(s.inner_loop.rate, s.physics.timestep)),
      timing_(s.timing, nmpc_every_ * s.physics.timestep),
      cost_model_(nmpc::StepCostModel::calibrated(static_cast<int>(s.uavs.size()), s.nmpc.nodes)) {
  const int n = static_cast<int>(s.uavs.size());
  for (int i = 0; i < n; ++i) {
    inner_.emplace_back(inner_loop_params(s, i));
    nref_.heading[i] = s.uavs[i].heading;
  }
  // enough plans for the longest delay the run can produce (a measured delay
  // is capped at the horizon; under timing measured or modelled a plan waits
  // for its fixed delay only, its computation is over before the next one)
  const double max_delay = s.nmpc.delay_measured ? s.nmpc.horizon : s.nmpc.delay;
  const int capacity = static_cast<int>(std::ceil(max_delay * s.nmpc.rate)) + 2;
  plans_.resize(capacity);
  for (auto& p : plans_) p.uav.assign(n, std::vector<nmpc::UavReference>(s.nmpc.nodes + 1));
  hover_thrust_ = scenario::hover_thrusts(s);
}

const std::vector<std::vector<nmpc::UavReference>>& ClosedLoop::active_plan() const {
  return plans_[active_ >= 0 ? active_ : 0].uav;
}

double ClosedLoop::active_plan_time() const { return active_ >= 0 ? plans_[active_].t0 : 0.0; }

void ClosedLoop::fill_state(Eigen::VectorXd& x) {
  nmpc::MeasuredState& m = measured_;
  m.p = meas_.load.p;
  m.v = meas_.load.v;
  m.q = meas_.load.q;
  m.omega = meas_.load.omega;
  for (int i = 0; i < bridge_.n_uavs(); ++i) {
    m.cables[i].s = meas_.cables[i].s;
    m.cables[i].r = meas_.cables[i].r;
    m.cables[i].rdot = meas_.cables[i].r_dot;
  }
  m.pack(x);
}

void ClosedLoop::update_target_shift(double t, double since) {
  const scenario::IntegralAction& ia = s_.nmpc.integral;
  if (ia.gain <= 0) return;
  // integrate near the reference only, then cap the shift (holding the integral there)
  const Vec3 e = ref_traj_.at(t).p - meas_.load.p;
  if (e.norm() < ia.radius) error_integral_ += since * e;
  target_shift_ = ia.gain * error_integral_;
  const double n = target_shift_.norm();
  if (n > ia.limit) {
    target_shift_ *= ia.limit / n;
    error_integral_ = target_shift_ / ia.gain;
  }
}

void ClosedLoop::fill_reference(double t) {
  const double h = nmpc_->dt(), e = kDifferenceStep;
  const int N = nmpc_->nodes();
  // shifted by the integral action
  if (!ref_traj_.moves(t - 2 * e, t + N * h + 2 * e)) {
    for (int k = 0; k <= N; ++k) {
      const PoseRef pr = ref_traj_.at(t + k * h);
      nref_.set_pose(k, pr.p + target_shift_, pr.q);
    }
    for (int k = 0; k < N; ++k) nref_.set_tensions(k, ref_traj_.tension());
    return;
  }
  consistent_horizon(ref_traj_, consistent_, t, h, target_shift_, nref_);
}

void ClosedLoop::prepare(double t, double& cpu, double& model) {
  const double c0 = thread_cpu_seconds();
  const double since = periods_since_solve_ / s_.nmpc.rate;
  if (step_ > 0) update_target_shift(t, since);
  fill_reference(t);
  // real-time iteration: shift the previous solution by the control periods
  // since it was made, linearise (before the measurement)
  if (step_ > 0) nmpc_->shift(since);
  periods_since_solve_ = 0;
  nmpc_->prepare(nref_);
  cpu += thread_cpu_seconds() - c0;
  model += cost_model_.prepare_cost(nmpc_->stats());
}

void ClosedLoop::control_tick(const mjData* d) {
  const double t = d->time;
  ++periods_since_solve_;
  if (!timing_.pending()) {
    // a due update is made unless skipped; the first one always (no plan before it)
    if (!timing_.due(t) || (step_ > 0 && skips_.skip())) return;
    prep_cpu_ = prep_model_ = 0;
    prepare(t, prep_cpu_, prep_model_);
    prep_cost_ = timing_.cost(prep_cpu_, prep_model_);
    timing_.prepared(t, prep_cost_);
  }
  if (timing_.ready(t)) feed_back(d);
}

void ClosedLoop::feed_back(const mjData* d) {
  const double t = d->time;
  double cpu = 0, model = 0;
  // a preparation that missed its tick is made again for this one
  if (periods_since_solve_ > 0) prepare(t, cpu, model);
  const double c0 = thread_cpu_seconds();
  fill_state(x_);
  last_solve_.stats = nmpc_->feedback(x_);
  cpu += thread_cpu_seconds() - c0;
  model += cost_model_.feedback_cost(last_solve_.stats);
  const double fb_cost = timing_.cost(cpu, model);
  last_solve_.t = t;
  last_solve_.start_t = timing_.step_start();
  // an NMPC with a budget prepares the next step within what is left of it
  const double budget = nmpc_->params().solver.budget;
  last_solve_.end_t = timing_.fed_back(t, fb_cost, budget > 0 ? budget - fb_cost : 1e300);
  last_solve_.compute_s = prep_cost_ + fb_cost;
  last_solve_.cpu_s = prep_cpu_ + cpu;
  last_solve_.model_s = prep_model_ + model;
  // ideal: the delay of nmpc.delay after the measurement (measured: the
  // feedback's wall time); otherwise the fixed delay after the computation
  if (timing_.mode() == scenario::TimingMode::ideal) {
    const double delay = s_.nmpc.delay_measured ? std::min(last_solve_.stats.feedback_time_s, s_.nmpc.horizon)
                                                 : s_.nmpc.delay;
    last_solve_.apply_t = t + delay;
  } else {
    last_solve_.apply_t = last_solve_.end_t + (s_.nmpc.delay_measured ? 0.0 : s_.nmpc.delay);
  }
  solved_ = true;
  store_plan();
}

// the plan of the last solve; it takes effect once its delay has passed
void ClosedLoop::store_plan() {
  newest_ = (newest_ + 1) % static_cast<int>(plans_.size());
  stored_ = std::min(stored_ + 1, static_cast<int>(plans_.size()));
  Plan& p = plans_[newest_];
  p.t0 = last_solve_.t;
  p.apply_t = last_solve_.apply_t;
  for (int i = 0; i < bridge_.n_uavs(); ++i) {
    for (int k = 0; k <= nmpc_->nodes(); ++k) p.uav[i][k] = nmpc_->uav_reference(i, k);
  }
}

bool ClosedLoop::step(mjData* d) {
  solved_ = false;
  if (sensors_.active()) {
    bridge_.measure(d, clean_);
    sensors_.process(clean_, meas_);
  } else {
    bridge_.measure(d, meas_);
  }
  if (step_ % nmpc_every_ == 0) control_tick(d);
  // the newest plan whose delay has passed takes effect (of the stored ones:
  // the other slots hold no plan yet)
  const int cap = static_cast<int>(plans_.size());
  for (int k = 0; k < stored_; ++k) {
    const int idx = ((newest_ - k) % cap + cap) % cap;
    if (idx == active_) break;
    if (plans_[idx].apply_t <= d->time + 1e-12 && plans_[idx].t0 >= (active_ >= 0 ? plans_[active_].t0 : -1e300)) {
      active_ = idx;
      break;
    }
  }
  bool changed = false;
  if (step_ % inner_every_ == 0 && active_ >= 0) {
    const Plan& p = plans_[active_];
    const double tau = d->time - p.t0;
    const auto& ix = phys_.index();
    for (int i = 0; i < bridge_.n_uavs(); ++i) {
      const nmpc::UavReference r = nmpc::interpolate_uav_reference(p.uav[i], nmpc_->dt(), tau);
      il_ref_.p = r.p;
      il_ref_.v = r.v;
      il_ref_.a = r.a;
      il_ref_.yaw = s_.uavs[i].heading;
      il_ref_.cable_force = r.cable_force;
      il_ref_.thrust = r.thrust;
      il_ref_.q_d = r.q;
      il_ref_.omega_d = r.omega;
      inner_[i].step(meas_.uavs[i], il_ref_, il_out_);
      for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = il_out_.allocation.rotor_thrust[k];
    }
    changed = true;
  } else if (step_ % inner_every_ == 0) {
    // no plan has taken effect yet (NMPC delay): hover
    const auto& ix = phys_.index();
    for (int i = 0; i < bridge_.n_uavs(); ++i)
      for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = hover_thrust_[i] / 4;
    changed = true;
  }
  ++step_;
  return changed;
}

}  // namespace cablesim::sim
