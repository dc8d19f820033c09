// the closed loop: the bridge measures, the NMPC plans at its own rate, the
// geometric inner loops fly every UAV at theirs. the NMPC's computation takes
// simulated time as the scenario's timing section says (ComputeTiming: a
// step's plan takes effect when its computation ends, ticks that pass
// meanwhile are skipped), plus the fixed delay nmpc.delay; plans are
// interpolated along the prediction in between. everything is allocated at
// construction.
// disturbances: the controllers' bridge uses the NMPC's nominal load geometry
// (nmpc.model), its measurements pass the sensors (delay, noise), and NMPC
// updates may be skipped (the previous plan keeps running).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "bridge/bridge.h"
#include "controller/geometric.h"
#include "controller/nmpc/consistent_reference.h"
#include "controller/nmpc/measured_state.h"
#include "controller/nmpc/nmpc.h"
#include "disturbances/computation.h"
#include "disturbances/sensing.h"
#include "scenarios/scenario.h"
#include "controller/nmpc/step_cost.h"
#include "sim/compute_timing.h"
#include "sim/physics.h"
#include "sim/reference.h"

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

class ClosedLoop {
 public:
  ClosedLoop(const scenario::Scenario& s, const Physics& physics);

  // called once per physics step after Physics::forward(), before integrating;
  // writes the rotor commands into d->ctrl. returns true if ctrl changed (the
  // caller then refreshes accelerations). never allocates, never throws.
  bool step(mjData* d);

  // the latest measurement the controllers saw (valid after the first step)
  const bridge::Measurement& measurement() const { return meas_; }
  // NMPC updates that were due and skipped (disturbances.computation)
  long skipped_updates() const { return skips_.skipped(); }
  // the computation on the simulated clock: overruns and skipped ticks
  const ComputeTiming& timing() const { return timing_; }
  const disturbances::Sensors& sensors() const { return sensors_; }
  // the NMPC solve of this step, if one was made
  const SolveRecord* new_solve() const { return solved_ ? &last_solve_ : nullptr; }
  // the plan in effect: node references of every UAV, and its start time
  const std::vector<std::vector<nmpc::UavReference>>& active_plan() const;
  double active_plan_time() const;
  const nmpc::Nmpc& nmpc() const { return *nmpc_; }
  const ReferenceTrajectory& reference() const { return ref_traj_; }
  const std::vector<controller::GeometricController>& inner_loops() const { return inner_; }

 private:
  struct Plan {
    double t0 = 0, apply_t = 0;
    std::vector<std::vector<nmpc::UavReference>> uav;  // [uav][node]
  };
  // at an NMPC tick: the one place that schedules the NMPC's steps (timing_)
  void control_tick(const mjData* d);
  // shift, reference and preparation of a step for tick t; its thread CPU
  // time and modelled cost (s) are added to cpu and model
  void prepare(double t, double& cpu, double& model);
  // the step's feedback at the tick of d (prepared again first if its
  // preparation was made for an earlier tick), its plan stored
  void feed_back(const mjData* d);
  void store_plan();
  // the NMPC's reference over the horizon from time t (s): the pose and the
  // static tension where the trajectory rests over it, else the consistent
  // reference of every node (nmpc::ConsistentReference)
  void fill_reference(double t);
  // integral action: the error since the last solve (since, s) at time t (s)
  void update_target_shift(double t, double since);
  // the measured state (meas_) into the NMPC's ambient vector x
  void fill_state(Eigen::VectorXd& x);

  const scenario::Scenario& s_;
  const Physics& phys_;
  bridge::Bridge bridge_;
  bridge::Measurement clean_, meas_;
  disturbances::Sensors sensors_;
  disturbances::UpdateSkips skips_;
  std::unique_ptr<nmpc::Nmpc> nmpc_;
  nmpc::Reference nref_;
  ReferenceTrajectory ref_traj_;
  nmpc::ConsistentReference consistent_;
  nmpc::MeasuredState measured_;
  Eigen::VectorXd x_;
  std::vector<controller::GeometricController> inner_;
  controller::Reference il_ref_;
  controller::Output il_out_;
  // plans waiting for their delay to pass, and the one in effect (ring buffer)
  std::vector<Plan> plans_;
  int active_ = -1, newest_ = -1;
  int stored_ = 0;  // plans stored so far (at most plans_.size())
  // N per UAV (scenario::hover_thrusts), held by its rotors until the first
  // plan takes effect (the team starts hovering)
  std::vector<double> hover_thrust_;
  long nmpc_every_, inner_every_, step_ = 0;
  long periods_since_solve_ = 0;  // NMPC periods since the iterate was last shifted
  ComputeTiming timing_;
  const nmpc::StepCostModel cost_model_;
  double prep_cpu_ = 0, prep_model_ = 0, prep_cost_ = 0;  // s, of the pending step's preparation
  // integral of (reference - measured) load position (m s, world) and the
  // target shift it makes (m, world; scenario::IntegralAction)
  Vec3 error_integral_ = Vec3::Zero();
  Vec3 target_shift_ = Vec3::Zero();
  bool solved_ = false;
  SolveRecord last_solve_;
};

}  // namespace cablesim::sim
