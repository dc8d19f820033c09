// the closed loop: the bridge measures, the flight controller the scenario
// names (sim/flight_controller.h: the NMPC, hover, the geometric controller)
// plans at its own rate, the geometric inner loops fly every UAV at theirs.
// the controller's computation takes simulated time as the scenario's timing
// section says (ComputeTiming: a step's plan takes effect when its
// computation ends, ticks that pass meanwhile are skipped), plus the
// controller's delay; plans are interpolated along their nodes in between.
// everything is allocated at construction.
// disturbances: the controllers' bridge uses the NMPC's nominal load geometry
// (nmpc.model), its measurements pass the sensors (delay, noise), and
// controller updates may be skipped (the previous plan keeps running).
#pragma once

#include <memory>
#include <vector>

#include "bridge/bridge.h"
#include "controller/geometric.h"
#include "disturbances/computation.h"
#include "disturbances/sensing.h"
#include "scenarios/scenario.h"
#include "sim/compute_timing.h"
#include "sim/flight_controller.h"
#include "sim/nmpc_flight.h"
#include "sim/physics.h"
#include "sim/reference.h"

namespace cablesim::sim {

class ClosedLoop {
 public:
  ClosedLoop(const scenario::Scenario& s, const Physics& physics);
  // with a controller of the caller's in place of the scenario's
  ClosedLoop(const scenario::Scenario& s, const Physics& physics, std::unique_ptr<FlightController> controller);

  // called once per physics step after Physics::forward(), before integrating;
  // writes the rotor commands into d->ctrl. returns true if ctrl changed (the
  // caller then refreshes accelerations). never allocates, never throws.
  // it is sense(), control() when due, then act()
  bool step(mjData* d);
  // the step in its three parts, for a caller that sets the controller's
  // commands between them (the lockstep loop, sim/stepper.h): the
  // measurement and the schedule; true if the controller steps in this
  // physics step (its input: control_input())
  bool sense(const mjData* d);
  // the controller's step, its plan stored to take effect after its
  // computation and delay (only after a sense() that returned true)
  void control();
  // the plan in effect flown: the inner loops (or the rotors); true if ctrl changed
  bool act(mjData* d);
  // what the controller's step of this physics step sees (after a sense()
  // that returned true)
  const ControlInput& control_input() const { return in_; }

  // the latest measurement the controllers saw (valid after the first step)
  const bridge::Measurement& measurement() const { return meas_; }
  // controller updates that were due and skipped (disturbances.computation)
  long skipped_updates() const { return skips_.skipped(); }
  const disturbances::Sensors& sensors() const { return sensors_; }
  // the computation on the simulated clock: overruns and skipped ticks
  const ComputeTiming& timing() const { return timing_; }
  // the NMPC solve of this step, if the NMPC flies and made one
  const SolveRecord* new_solve() const { return stepped_ && nmpc_ ? &solve_ : nullptr; }
  // whether the controller stepped in this step, and what its last step cost
  bool stepped() const { return stepped_; }
  const StepCost& last_step_cost() const { return last_cost_; }
  // s of simulated time that step's computation took (preparation and
  // feedback, after timing.cpu_scale; 0 under timing ideal)
  double last_step_compute() const { return last_compute_; }
  // the plan in effect: node commands of every UAV, and its start time
  const std::vector<std::vector<CommandNode>>& active_plan() const;
  double active_plan_time() const;
  // true for the open-loop hover (no inner loop, nothing measured matters)
  bool open_loop() const { return ctl_->mode() == CommandMode::rotors; }
  const FlightController& controller() const { return *ctl_; }
  // the NMPC, when it flies (else null)
  const nmpc::Nmpc* nmpc() const { return nmpc_ ? &nmpc_->nmpc() : nullptr; }
  const ReferenceTrajectory& reference() const { return ref_traj_; }
  const std::vector<controller::GeometricController>& inner_loops() const { return inner_; }

 private:
  // the measurement through the sensors into meas_
  void measure(const mjData* d);
  // at a control tick: the one place that schedules the controller's steps
  // (timing_): a step is prepared when due (unless skipped) and fed back
  // when its preparation is done
  void schedule(const mjData* d);
  // the controller's preparation for tick t (in_ made for it)
  StepCost prepare(double t);
  // the step's feedback at tick t (its preparation made again for t first
  // by schedule() if it was made for an earlier tick: again_), its plan
  // stored to take effect after its computation and delay
  void feed_back(double t);
  // the newest stored plan whose delay has passed takes effect
  void activate(double t);
  // the inner loops (or the rotors) on the plan in effect; true if ctrl changed
  bool fly(mjData* d);

  const scenario::Scenario& s_;
  const Physics& phys_;
  bridge::Bridge bridge_;
  bridge::Measurement clean_, meas_;
  disturbances::Sensors sensors_;
  disturbances::UpdateSkips skips_;
  std::unique_ptr<FlightController> ctl_;
  NmpcFlight* nmpc_ = nullptr;  // ctl_ when the NMPC flies
  ReferenceTrajectory ref_traj_;
  std::vector<controller::GeometricController> inner_;
  controller::Reference il_ref_;
  controller::Output il_out_;
  // plans waiting for their delay to pass, and the one in effect (ring buffer)
  std::vector<Plan> plans_;
  int active_ = -1, newest_ = -1;
  int stored_ = 0;  // plans stored so far (at most plans_.size())
  int flown_ = -1;  // the plan the rotors hold (open loop)
  // N per UAV (scenario::hover_thrusts), held by its rotors until the first
  // plan takes effect (the team starts hovering)
  std::vector<double> hover_thrust_;
  long ctl_every_, inner_every_, step_ = 0;  // ctl_every_ 0: one step, at the start
  long periods_since_step_ = 0;  // controller periods since its last preparation
  ComputeTiming timing_;
  ControlInput in_;               // of the last preparation
  StepCost prep_;                 // its cost
  StepCost again_;                // of the preparation made again for the tick it is fed back at
  bool due_ = false;              // the controller steps in this physics step (sense())
  double due_t_ = 0;              // s, at that tick
  double prep_cost_ = 0;          // s, simulated
  bool stepped_ = false;
  StepCost last_cost_;            // of the last step: preparation and feedback
  double last_compute_ = 0;       // s, its computation on the simulated clock
  SolveRecord solve_;             // the NMPC's last solve, with its times
};

}  // namespace cablesim::sim
