#include "sim/adapters.h"

#include <stdexcept>

#include "sim/flight_controller.h"

namespace cablesim::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

nmpc::SolverMode solver_mode(scenario::SolverMode m) {
  switch (m) {
    case scenario::SolverMode::rti: return nmpc::SolverMode::rti;
    case scenario::SolverMode::rti_qp: return nmpc::SolverMode::rti_qp;
    case scenario::SolverMode::sqp: return nmpc::SolverMode::sqp;
  }
  return nmpc::SolverMode::rti;
}

nmpc::SolverParams solver_params(const scenario::SolverSpec& o) {
  nmpc::SolverParams p;
  p.mode = solver_mode(o.mode);
  p.max_iterations = o.max_iterations;
  p.tol_kkt = o.tol_kkt;
  p.rk4_substeps = o.rk4_substeps;
  p.qp_max_iterations = o.qp_max_iterations;
  p.qp_tol = o.qp_tol;
  p.qp_warm_start = o.qp_warm_start;
  p.fallback_steps = o.fallback_steps;
  p.barrier_min = o.barrier_min;
  p.restart_step = o.restart_step;
  p.newton_steps = o.newton_steps;
  p.restart_floor = o.restart_floor;
  p.restart_iterations = o.restart_iterations;
  return p;
}

nmpc::WeightParams weight_params(const scenario::WeightsSpec& w) {
  nmpc::WeightParams q;
  q.p = w.p;
  q.v = w.v;
  q.q = w.q;
  q.w = w.w;
  q.s = w.s;
  q.r = w.r;
  q.rdot = w.rdot;
  q.c = w.c;
  q.t = w.t;
  return q;
}

nmpc::ModelParams model_params(const scenario::Scenario& s) {
  const scenario::ModelOverrides& o = s.nmpc.model;
  nmpc::ModelParams m;
  m.load_mass = o.load_mass ? *o.load_mass : s.load.mass * o.load_mass_scale.value_or(1.0);
  scenario::Arr3 j = s.load.inertia;
  for (double& c : j) c *= o.load_inertia_scale.value_or(1.0);
  if (o.load_inertia) j = *o.load_inertia;
  m.load_inertia = Vec3(j[0], j[1], j[2]).asDiagonal();
  const NominalGeometry g = nominal_geometry(s);
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    const auto& u = s.uavs[i];
    const auto& a = g.attach[i];
    m.attach.emplace_back(a[0] - g.com_offset[0], a[1] - g.com_offset[1], a[2] - g.com_offset[2]);
    m.cable_length.push_back(o.cable_length.empty() ? u.cable_length * o.cable_length_scale.value_or(1.0)
                                                    : o.cable_length[i]);
    m.uav_mass.push_back(u.mass);
  }
  return m;
}

// a library's std::invalid_argument as a located scenario error
template <class F>
void located(const scenario::Scenario& s, const std::string& path, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw scenario::error_at(s, path, e.what());
  }
}

}  // namespace

nmpc::ConstraintParams constraint_params(const scenario::ConstraintsSpec& k, const scenario::SlackSpec& slack) {
  nmpc::ConstraintParams c;
  c.tension.enabled = k.tension.enabled;
  c.tension.min = k.tension.min;
  c.tension.max = k.tension.max;
  c.thrust.enabled = k.thrust.enabled;
  c.thrust.min = k.thrust.min;
  c.thrust.max = k.thrust.max;
  c.cable_z.enabled = k.s_z_max.enabled;
  c.cable_z.s_z_max = k.s_z_max.value;
  c.sigma.enabled = k.sigma_max.enabled;
  c.sigma.sigma_max = k.sigma_max.value;
  c.distance.enabled = k.min_distance.enabled;
  c.distance.min_distance = k.min_distance.value;
  c.cable_jerk.enabled = k.cable_jerk_max.enabled;
  c.cable_jerk.max = k.cable_jerk_max.value;
  c.tension_rate.enabled = k.tension_rate_max.enabled;
  c.tension_rate.max = k.tension_rate_max.value;
  c.state_free_time = k.state_free_time;
  nmpc::SlackPenalty pen;
  pen.l1 = slack.l1;
  pen.quadratic = slack.quadratic;
  c.thrust.slack = c.distance.slack = c.cable_z.slack = c.sigma.slack = c.tension.slack = c.cable_jerk.slack = pen;
  return c;
}

NominalGeometry nominal_geometry(const scenario::Scenario& s) {
  const scenario::ModelOverrides& o = s.nmpc.model;
  NominalGeometry g;
  g.com_offset = o.com_offset.value_or(s.load.com_offset);
  for (size_t i = 0; i < s.uavs.size(); ++i) g.attach.push_back(o.attach.empty() ? s.uavs[i].attach : o.attach[i]);
  return g;
}

nmpc::NmpcParams nmpc_params(const scenario::Scenario& s) {
  nmpc::NmpcParams p;
  p.model = model_params(s);
  p.horizon = s.nmpc.horizon;
  p.nodes = s.nmpc.nodes;
  p.reference_input = s.nmpc.reference_input == scenario::ReferenceInput::interval ? nmpc::ReferenceInput::interval
                                                                                   : nmpc::ReferenceInput::node;
  p.weights = weight_params(s.nmpc.weights);
  p.constraints = constraint_params(s.nmpc.constraints, s.nmpc.slack);
  p.constraints.tension_rate.period = 1.0 / s.nmpc.rate;
  p.solver = solver_params(s.nmpc.solver);
  // the budget binds only where the computation takes simulated time, on
  // the clock that charges it
  if (s.timing.mode != scenario::TimingMode::ideal) {
    p.solver.budget = s.nmpc.solver.budget / s.nmpc.rate;
    p.solver.budget_clock = s.timing.mode == scenario::TimingMode::measured
                                ? nmpc::SolverParams::BudgetClock::measured
                                : nmpc::SolverParams::BudgetClock::modelled;
    p.solver.budget_scale = s.timing.cpu_scale;
  }
  return p;
}

controller::Params inner_loop_params(const scenario::Scenario& s, int i) {
  controller::Params p;
  p.mode = s.inner_loop.mode == scenario::InnerLoopMode::position ? controller::Mode::position
                                                                 : controller::Mode::attitude;
  p.rate = s.inner_loop.rate;
  const auto& g = s.inner_loop.gains;
  p.gains = {g.kx, g.kv, g.kR, g.kw};
  p.max_tilt = s.inner_loop.max_tilt * kPi / 180;
  const auto& u = s.uavs[i];
  p.vehicle = {u.mass, Vec3(u.inertia[0], u.inertia[1], u.inertia[2]), u.arm_length, u.rotor_max_thrust,
               u.yaw_moment_coefficient};
  return p;
}

void check(const scenario::Scenario& s) {
  if (s.controller == scenario::ControllerKind::python && !python_maker())
    located(s, "controller", [] { throw std::invalid_argument(kNoPython); });
  located(s, "nmpc", [&] { nmpc_params(s).validate(); });
  located(s, "limits", [&] { constraint_params(s.limits, s.nmpc.slack).validate(); });
  for (size_t i = 0; i < s.uavs.size(); ++i) {
    located(s, "inner_loop", [&] { inner_loop_params(s, static_cast<int>(i)).validate(); });
  }
}

scenario::Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  scenario::Scenario s = scenario::load_file(path, overrides);
  check(s);
  return s;
}

}  // namespace cablesim::sim
