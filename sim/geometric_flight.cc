#include "sim/geometric_flight.h"

#include <algorithm>

#include "sim/adapters.h"

namespace cablesim::sim {

controller::CooperativeParams cooperative_params(const scenario::Scenario& s) {
  const nmpc::ModelParams m = nmpc_params(s).model;
  controller::CooperativeParams p;
  p.load_mass = m.load_mass;
  p.load_inertia = m.load_inertia.diagonal();
  p.attach = m.attach;
  p.cable_length = m.cable_length;
  p.uav_mass = m.uav_mass;
  p.tension_floor = s.geometric.tension_floor;
  const scenario::GeometricGainsSpec& g = s.geometric.gains;
  p.gains = {g.position_frequency, g.position_damping, g.attitude_frequency, g.attitude_damping,
             g.max_position_error};
  return p;
}

GeometricFlight::GeometricFlight(const scenario::Scenario& s)
    : s_(s), ctl_(cooperative_params(s)), out_(ctl_.make_output()) {
  for (const auto& u : s.uavs) heading_.push_back(u.heading);
}

double GeometricFlight::max_delay() const { return s_.nmpc.delay_measured ? s_.nmpc.horizon : s_.nmpc.delay; }

StepCost GeometricFlight::step(const ControlInput& in, Plan& plan) {
  const double cpu0 = thread_cpu_seconds();
  const bridge::LoadState& l = in.meas->load;
  controller::LoadMeasurement x;
  x.p = l.p;
  x.v = l.v;
  x.q = l.q;
  x.omega = l.omega;
  const PoseRef r = in.reference->at(in.t);
  controller::LoadSetpoint sp;
  sp.p = r.p;
  sp.v = r.v;
  sp.a = r.a;
  sp.q = r.q;
  sp.omega = r.w;
  sp.omega_dot = r.wdot;
  ctl_.step(x, sp, heading_, out_);
  for (size_t i = 0; i < plan.uav.size(); ++i) {
    CommandNode& c = plan.uav[i][0];
    const controller::Reference& u = out_.uav[i];
    c.p = u.p;
    c.v = u.v;
    c.a = u.a;
    c.cable_force = u.cable_force;
  }
  StepCost cost;
  cost.cpu_s = thread_cpu_seconds() - cpu0;
  cost.delay_s = s_.nmpc.delay_measured ? std::min(cost.cpu_s, s_.nmpc.horizon) : s_.nmpc.delay;
  return cost;
}

}  // namespace cablesim::sim
