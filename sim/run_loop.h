// the run loop: a step advances the physics, the flight controls (the closed
// loop with the scenario's controller) and the disturbances acting on the
// truth (wind, actuator faults); then the loop measures the truth once and
// shows the step to its observers, and ends the run on a divergence, a crash,
// the end of the scenario or a stop request. everything is allocated at
// construction and in start(); step() (and its halves, begin_step() and
// end_step()) never allocates and never throws.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bridge/bridge.h"
#include "bridge/metrics.h"
#include "disturbances/actuators.h"
#include "disturbances/wind.h"
#include "sim/closed_loop.h"
#include "sim/physics.h"
#include "sim/reference.h"
#include "sim/run_observer.h"
#include "sim/run_summary.h"

namespace cablesim::sim {

class RunLoop {
 public:
  // configuration: the controls, the disturbances, the truth's measurement
  // (throws on an invalid scenario)
  RunLoop(const scenario::Scenario& s, Physics& physics);
  // with a controller of the caller's in place of the scenario's (null: the scenario's)
  RunLoop(const scenario::Scenario& s, Physics& physics, std::unique_ptr<FlightController> controller);
  RunLoop(const RunLoop&) = delete;
  RunLoop& operator=(const RunLoop&) = delete;

  // observers are notified in the order they were added (before start)
  void add(RunObserver& o) { observers_.push_back(&o); }
  // every observer's on_start; dir is the run folder (throws if an observer cannot start)
  void start(const std::filesystem::path& dir);
  // one physics step and its notifications; stop (may be null) is polled
  // once a step. false once the run has ended (its status and reason: report)
  bool step(const std::atomic<bool>* stop);
  // step() in two halves, for a caller that sets the controller's commands
  // in between (the lockstep loop, sim/stepper.h): begin_step() runs the
  // step up to the controller's (wind, forward dynamics, the closed loop's
  // measurement and schedule) and returns false if the run has ended;
  // control_due() then says whether the controller steps in it;
  // end_step() makes that step, flies, notifies the observers and
  // integrates (false once the run has ended)
  bool begin_step();
  bool control_due() const { return due_; }
  bool end_step(const std::atomic<bool>* stop);
  // ends the run from outside (a lockstep caller's bad command): status s,
  // reason why at the current time
  void end_run(RunStatus s, const std::string& why) { finish(s, why.c_str()); }
  // after the last step: every observer's on_close (its files closed; a
  // failure there makes the run's status io_error)
  void close();
  // the loop's figures (status, reason, simulated time, warnings) and every
  // observer's into r
  void report(RunSummary& r) const;
  // every observer's on_end with the complete summary
  void end(const RunSummary& r);

  const ClosedLoop* closed_loop() const { return loop_.get(); }

 private:
  // the step's halves: wind, forward dynamics and the measurement; the
  // controller's step, new controls and actuator faults
  StepStatus advance_sense();
  StepStatus advance_act();
  // the truth of this instant into view_, then the observers
  void observe();
  bool finish(RunStatus s, const char* what);
  // true (and the run ended, status io_error) if an observer's write failed
  bool write_failed();

  const scenario::Scenario& s_;
  Physics& phys_;
  std::unique_ptr<ClosedLoop> loop_;
  disturbances::Wind wind_;
  disturbances::ActuatorFaults faults_;
  // the truth is measured apart from the controllers' view of it
  const bridge::Bridge truth_bridge_;
  bridge::Measurement truth_meas_;
  const bridge::TruthMetrics truth_metrics_;
  bridge::Truth truth_;
  const ReferenceTrajectory reference_;
  std::vector<RunObserver*> observers_;
  StepView view_;
  long k_ = 0, steps_, log_every_;
  RunStatus status_ = RunStatus::ok;
  std::string reason_;
  bool ended_ = false;
  bool due_ = false;  // the controller steps in the step begun
};

}  // namespace cablesim::sim
