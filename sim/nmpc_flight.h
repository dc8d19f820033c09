// the NMPC as a flight controller: the measured load and cables into its
// state, the reference over its horizon (consistent with the load's dynamics
// where it moves, shifted by the optional integral action), one real-time
// iteration per step, and its predicted UAV references as the plan. its plans
// take effect after nmpc.delay, or after the measured solve time.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "controller/nmpc/consistent_reference.h"
#include "controller/nmpc/measured_state.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/step_cost.h"
#include "sim/flight_controller.h"

namespace cablesim::sim {

// one NMPC solve as the run saw it
struct SolveRecord {
  double t = 0;                  // s, measurement time
  double apply_t = 0;            // s, when its plan took effect
  // on the simulated clock (timing): start of the step's preparation and end
  // of its feedback (s), and its computation (s: preparation and feedback;
  // 0 under timing ideal)
  double start_t = 0, end_t = 0, compute_s = 0;
  double cpu_s = 0;    // s, thread CPU time of the step on this computer
  double model_s = 0;  // s, its modelled cost (nmpc::StepCostModel), before cpu_scale
  nmpc::SolveStats stats;
};

class NmpcFlight : public FlightController {
 public:
  explicit NmpcFlight(const scenario::Scenario& s);

  const char* name() const override { return "nmpc"; }
  double rate() const override { return s_.nmpc.rate; }
  CommandMode mode() const override;
  int plan_nodes() const override { return nmpc_->nodes() + 1; }
  double node_dt() const override { return nmpc_->dt(); }
  double max_delay() const override { return s_.nmpc.delay_measured ? s_.nmpc.horizon : s_.nmpc.delay; }
  // shift, reference and linearisation for the tick in.t (the real-time
  // iteration's preparation); step() embeds the measurement and solves
  StepCost prepare(const ControlInput& in) override;
  // nmpc.solver.budget (s), where the computation takes simulated time
  double budget_s() const override { return nmpc_->params().solver.budget; }
  StepCost step(const ControlInput& in, Plan& plan) override;

  const nmpc::Nmpc& nmpc() const { return *nmpc_; }
  // the solve of the last step (t, apply_t and stats; the closed loop adds
  // the times on the simulated clock)
  const SolveRecord& last_solve() const { return last_solve_; }

 private:
  // the NMPC's reference over the horizon from time t (s): the pose and the
  // static tension where the trajectory rests over it, else the consistent
  // reference of every node (nmpc::ConsistentReference)
  void fill_reference(const ReferenceTrajectory& ref, double t);
  // integral action: the error since the last solve (since, s) at time t (s)
  void update_target_shift(const ControlInput& in);
  // the measured state into the NMPC's ambient vector x
  void fill_state(const bridge::Measurement& meas, Eigen::VectorXd& x);

  const scenario::Scenario& s_;
  std::unique_ptr<nmpc::Nmpc> nmpc_;
  nmpc::Reference nref_;
  nmpc::ConsistentReference consistent_;
  nmpc::MeasuredState measured_;
  Eigen::VectorXd x_;
  const nmpc::StepCostModel cost_model_;
  // integral of (reference - measured) load position (m s, world) and the
  // target shift it makes (m, world; scenario::IntegralAction)
  Vec3 error_integral_ = Vec3::Zero();
  Vec3 target_shift_ = Vec3::Zero();
  SolveRecord last_solve_;
};

}  // namespace cablesim::sim
