#include "controller/nmpc/params.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cablesim::nmpc {
namespace {

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("nmpc params: " + field + " " + what);
}

bool finite(double a) { return std::isfinite(a); }

}  // namespace

void ModelParams::validate() const {
  const int n = num_cables();
  require(n >= 1, "model.attach", "must name at least one cable");
  require(static_cast<int>(cable_length.size()) == n, "model.cable_length",
          "must have one entry per attach point");
  require(static_cast<int>(uav_mass.size()) == n, "model.uav_mass",
          "must have one entry per attach point");
  require(finite(load_mass) && load_mass > 0, "model.load_mass", "must be > 0");
  require(load_inertia.allFinite() && (load_inertia - load_inertia.transpose()).norm() <=
                                          1e-9 * load_inertia.norm(),
          "model.load_inertia", "must be finite and symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(load_inertia);
  require(eig.eigenvalues().minCoeff() > 0, "model.load_inertia", "must be positive definite");
  require(gravity.allFinite(), "model.gravity", "must be finite");
  for (int i = 0; i < n; ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    require(attach[i].allFinite(), "model.attach" + idx, "must be finite");
    require(finite(cable_length[i]) && cable_length[i] > 0, "model.cable_length" + idx,
            "must be > 0");
    require(finite(uav_mass[i]) && uav_mass[i] > 0, "model.uav_mass" + idx, "must be > 0");
  }
}

void WeightParams::validate() const {
  const std::pair<const char*, double> all[] = {{"p", p},       {"v", v}, {"q", q},
                                                {"w", w},       {"s", s}, {"r", r},
                                                {"rdot", rdot}, {"c", c}, {"t", t}};
  for (const auto& [name, value] : all)
    require(finite(value) && value >= 0, std::string("weights.") + name, "must be >= 0");
  // the input weights make every QP strictly convex in u
  require(c > 0, "weights.c", "must be > 0");
  require(t > 0, "weights.t", "must be > 0");
}

void SlackPenalty::validate(const char* name) const {
  require(finite(l1) && l1 >= 0, std::string("constraints.") + name + ".slack.l1", "must be >= 0");
  require(finite(quadratic) && quadratic > 0,
          std::string("constraints.") + name + ".slack.quadratic", "must be > 0");
}

void ConstraintParams::validate() const {
  require(finite(thrust.min) && thrust.min >= 0, "constraints.thrust.min", "must be >= 0");
  require(finite(thrust.max) && thrust.max > thrust.min, "constraints.thrust.max",
          "must be > thrust.min");
  require(finite(distance.min_distance) && distance.min_distance > 0,
          "constraints.distance.min_distance", "must be > 0");
  require(finite(cable_z.s_z_max) && cable_z.s_z_max < 0 && cable_z.s_z_max > -1,
          "constraints.cable_z.s_z_max", "must be in (-1, 0)");
  require(finite(sigma.sigma_max) && sigma.sigma_max < 0, "constraints.sigma.sigma_max",
          "must be < 0");
  require(finite(tension.min) && tension.min > 0, "constraints.tension.min", "must be > 0");
  require(finite(tension.max) && tension.max > tension.min, "constraints.tension.max",
          "must be > tension.min");
  require(finite(cable_jerk.max) && cable_jerk.max > 0, "constraints.cable_jerk.max",
          "must be > 0");
  if (tension_rate.enabled) {
    require(tension.enabled, "constraints.tension_rate", "needs the tension constraint");
    require(finite(tension_rate.max) && tension_rate.max > 0, "constraints.tension_rate.max", "must be > 0 (N/s)");
    require(finite(tension_rate.period) && tension_rate.period > 0, "constraints.tension_rate.period",
            "must be > 0 (s)");
  }
  require(finite(state_free_time) && state_free_time >= 0, "constraints.state_free_time", "must be >= 0 (s)");
  thrust.slack.validate("thrust");
  distance.slack.validate("distance");
  cable_z.slack.validate("cable_z");
  sigma.slack.validate("sigma");
  tension.slack.validate("tension");
  cable_jerk.slack.validate("cable_jerk");
}

const char* to_string(SolverMode m) {
  switch (m) {
    case SolverMode::rti: return "rti";
    case SolverMode::rti_qp: return "rti_qp";
    case SolverMode::sqp: return "sqp";
  }
  return "unknown";
}

void SolverParams::validate() const {
  require(max_iterations >= 1, "solver.max_iterations", "must be >= 1");
  require(finite(tol_kkt) && tol_kkt > 0, "solver.tol_kkt", "must be > 0");
  require(rk4_substeps >= 1, "solver.rk4_substeps", "must be >= 1");
  require(qp_max_iterations >= 1, "solver.qp_max_iterations", "must be >= 1");
  require(finite(qp_tol) && qp_tol > 0, "solver.qp_tol", "must be > 0");
  require(finite(qp_regularization) && qp_regularization >= 0, "solver.qp_regularization",
          "must be >= 0");
  require(fallback_steps >= 0, "solver.fallback_steps", "must be >= 0");
  require(finite(barrier_min) && barrier_min > 0, "solver.barrier_min", "must be > 0");
  require(restart_step >= 0 && restart_step <= 1, "solver.restart_step", "must be in [0, 1]");
  require(newton_steps >= 1, "solver.newton_steps", "must be >= 1");
  require(finite(restart_floor) && restart_floor >= 0, "solver.restart_floor", "must be >= 0");
  require(restart_iterations >= 1, "solver.restart_iterations", "must be >= 1");
  require(finite(budget) && budget >= 0, "solver.budget", "must be >= 0");
  require(finite(budget_scale) && budget_scale > 0, "solver.budget_scale", "must be > 0");
}

void NmpcParams::validate() const {
  model.validate();
  require(finite(horizon) && horizon > 0, "horizon", "must be > 0");
  require(nodes >= 1, "nodes", "must be >= 1");
  weights.validate();
  constraints.validate();
  solver.validate();
}

}  // namespace cablesim::nmpc
