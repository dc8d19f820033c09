#include "sim/closed_loop.h"

#include <algorithm>
#include <cmath>

#include "sim/adapters.h"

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

controller::Mode inner_mode(CommandMode m) {
  return m == CommandMode::position ? controller::Mode::position : controller::Mode::attitude;
}

}  // namespace

ClosedLoop::ClosedLoop(const scenario::Scenario& s, const Physics& physics)
    : ClosedLoop(s, physics, make_flight_controller(s)) {}

ClosedLoop::ClosedLoop(const scenario::Scenario& s, const Physics& physics, std::unique_ptr<FlightController> controller)
    : s_(s),
      phys_(physics),
      bridge_(physics.model(), physics.index(), nominal(s)),
      clean_(bridge_.make_measurement()),
      meas_(bridge_.make_measurement()),
      sensors_(s.disturbances.sensing, s.seed, s.physics.timestep, clean_),
      skips_(s.disturbances.computation.skip_probability, s.seed),
      ctl_(std::move(controller)),
      nmpc_(dynamic_cast<NmpcFlight*>(ctl_.get())),
      ref_traj_(s.reference),
      ctl_every_(ctl_->rate() > 0 ? every(ctl_->rate(), s.physics.timestep) : 0),
      inner_every_(every(s.inner_loop.rate, s.physics.timestep)),
      timing_(s.timing, static_cast<double>(std::max(ctl_every_, 1L)) * s.physics.timestep) {
  const int n = static_cast<int>(s.uavs.size());
  for (int i = 0; i < n; ++i) {
    controller::Params p = inner_loop_params(s, i);
    p.mode = inner_mode(ctl_->mode());
    inner_.emplace_back(p);
  }
  // enough plans for the longest delay the controller can report (under
  // timing measured or modelled a plan waits for its delay after its
  // computation, which is over before the next step starts)
  const int capacity = static_cast<int>(std::ceil(ctl_->max_delay() * ctl_->rate())) + 2;
  plans_.resize(capacity);
  for (auto& p : plans_) p.uav.assign(n, std::vector<CommandNode>(ctl_->plan_nodes()));
  hover_thrust_ = scenario::hover_thrusts(s);
}

const std::vector<std::vector<CommandNode>>& ClosedLoop::active_plan() const {
  return plans_[active_ >= 0 ? active_ : 0].uav;
}

double ClosedLoop::active_plan_time() const { return active_ >= 0 ? plans_[active_].t0 : 0.0; }

void ClosedLoop::measure(const mjData* d) {
  if (sensors_.active()) {
    bridge_.measure(d, clean_);
    sensors_.process(clean_, meas_);
  } else {
    bridge_.measure(d, meas_);
  }
}

void ClosedLoop::schedule(const mjData* d) {
  const bool due = ctl_every_ > 0 ? step_ % ctl_every_ == 0 : step_ == 0;
  if (!due) return;
  const double t = d->time;
  ++periods_since_step_;
  if (!timing_.pending()) {
    // a due update is made unless skipped; the first one always (no plan before it)
    if (!timing_.due(t) || (step_ > 0 && skips_.skip())) return;
    prep_ = prepare(t);
    prep_cost_ = timing_.cost(prep_.cpu_s, prep_.model_s);
    timing_.prepared(t, prep_cost_);
  }
  if (!timing_.ready(t)) return;
  // a preparation that missed its tick is made again for this one
  again_ = periods_since_step_ > 0 ? prepare(t) : StepCost{};
  due_ = true;
  due_t_ = t;
}

StepCost ClosedLoop::prepare(double t) {
  in_.t = t;
  in_.first = step_ == 0;
  in_.since = in_.first || ctl_every_ == 0 ? 0.0 : periods_since_step_ / ctl_->rate();
  in_.meas = &meas_;
  in_.reference = &ref_traj_;
  in_.timed = timing_.mode() != scenario::TimingMode::ideal;
  periods_since_step_ = 0;
  return ctl_->prepare(in_);
}

void ClosedLoop::feed_back(double t) {
  const StepCost& again = again_;
  // store the plan; it takes effect once its computation and delay are over
  newest_ = (newest_ + 1) % static_cast<int>(plans_.size());
  stored_ = std::min(stored_ + 1, static_cast<int>(plans_.size()));
  Plan& p = plans_[newest_];
  const StepCost fb = ctl_->step(in_, p);
  const double fb_cost = timing_.cost(again.cpu_s + fb.cpu_s, again.model_s + fb.model_s);
  const double start = timing_.step_start();
  // a controller with a budget prepares the next step within what is left of it
  const double budget = ctl_->budget_s();
  const double end = timing_.fed_back(t, fb_cost, budget > 0 ? budget - fb_cost : 1e300);
  p.t0 = t;
  p.apply_t = (in_.timed ? end : t) + fb.delay_s;
  last_cost_.cpu_s = prep_.cpu_s + again.cpu_s + fb.cpu_s;
  last_cost_.model_s = prep_.model_s + again.model_s + fb.model_s;
  last_cost_.delay_s = fb.delay_s;
  last_compute_ = prep_cost_ + fb_cost;
  if (nmpc_) {
    solve_.t = t;
    solve_.apply_t = p.apply_t;
    solve_.start_t = start;
    solve_.end_t = end;
    solve_.compute_s = last_compute_;
    solve_.cpu_s = last_cost_.cpu_s;
    solve_.model_s = last_cost_.model_s;
    solve_.stats = nmpc_->last_solve().stats;
  }
  stepped_ = true;
}

void ClosedLoop::activate(double t) {
  // of the stored plans (the other slots hold no plan yet)
  const int cap = static_cast<int>(plans_.size());
  for (int k = 0; k < stored_; ++k) {
    const int idx = ((newest_ - k) % cap + cap) % cap;
    if (idx == active_) break;
    if (plans_[idx].apply_t <= t + 1e-12 && plans_[idx].t0 >= (active_ >= 0 ? plans_[active_].t0 : -1e300)) {
      active_ = idx;
      break;
    }
  }
}

bool ClosedLoop::fly(mjData* d) {
  const auto& ix = phys_.index();
  const int n = bridge_.n_uavs();
  if (open_loop()) {
    // the rotors hold the plan's thrusts: written when a plan takes effect
    if (active_ < 0 || active_ == flown_) return false;
    flown_ = active_;
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = plans_[active_].uav[i][0].thrust / 4;
    return true;
  }
  if (step_ % inner_every_ != 0) return false;
  if (active_ < 0) {
    // no plan has taken effect yet (the controller's delay): hover
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = hover_thrust_[i] / 4;
    return true;
  }
  const Plan& p = plans_[active_];
  const double tau = d->time - p.t0;
  for (int i = 0; i < n; ++i) {
    const CommandNode r = nmpc::interpolate_uav_reference(p.uav[i], ctl_->node_dt(), tau);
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
  return true;
}

bool ClosedLoop::sense(const mjData* d) {
  stepped_ = false;
  due_ = false;
  measure(d);
  schedule(d);
  return due_;
}

void ClosedLoop::control() {
  if (!due_) return;
  due_ = false;
  feed_back(due_t_);
}

bool ClosedLoop::act(mjData* d) {
  activate(d->time);
  const bool changed = fly(d);
  ++step_;
  return changed;
}

bool ClosedLoop::step(mjData* d) {
  if (sense(d)) control();
  return act(d);
}

}  // namespace cablesim::sim
