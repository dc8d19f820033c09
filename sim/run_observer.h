// what watches a run: observers see the run loop's steps and NMPC solves and
// make the run's records (its files, its metrics, its progress bar). the loop
// notifies them in the order they were added; none of them changes the run.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>

#include "bridge/bridge.h"
#include "bridge/metrics.h"
#include "scenarios/scenario.h"
#include "sim/closed_loop.h"
#include "sim/output_file.h"
#include "sim/physics.h"
#include "sim/reference.h"
#include "sim/run_summary.h"

namespace cablesim::sim {

// one physics step as the observers see it: after the controls and the
// disturbances acted on it, before it is integrated
struct StepView {
  long k = 0;                              // physics step (time k * timestep)
  const mjModel* m = nullptr;              // the model (its wind is this step's)
  const mjData* d = nullptr;               // the state, forces and accelerations
  const bridge::Measurement* truth_meas = nullptr;  // the truth measured (true geometry, no noise)
  const bridge::Truth* truth = nullptr;    // the truth metrics of this instant
  PoseRef ref;                             // the load's reference pose at d->time (world)
  int degraded_rotors = 0;                 // rotors below full effectiveness (actuator faults)
};

// what an observer is given before the first step
struct RunContext {
  const scenario::Scenario& scenario;
  const Physics& physics;
  const ClosedLoop* loop;             // the closed loop and its controller
  const std::filesystem::path& dir;   // the run folder (exists)
  // the state before the first step (its truth not measured yet: zeros), for
  // observers that describe their records from a view
  const StepView& initial;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // configuration: allocate, open files (throws std::runtime_error if one cannot be written)
  virtual void on_start(const RunContext&) {}
  // every step that was not ended by a divergence; never allocates, never throws
  virtual void on_step(const StepView&) {}
  // at the log rate, after every observer's on_step of that step; likewise
  virtual void on_log(const StepView&) {}
  // an NMPC solve of this step, before the step's on_step; likewise
  virtual void on_solve(const SolveRecord&) {}
  // the observer's file whose write failed, or null: polled after every step
  // (a failure ends the run, status io_error); never allocates
  virtual const OutputFile* failed_file() const { return nullptr; }
  // after the last step: close files (a failure shows in failed_file)
  virtual void on_close() {}
  // then: add this observer's figures to the summary
  virtual void report(RunSummary&) const {}
  // then, with the complete summary: flush, write (may throw)
  virtual void on_end(const RunSummary&) {}
};

}  // namespace cablesim::sim
