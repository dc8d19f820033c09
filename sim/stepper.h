// the lockstep loop: a run's loop (sim/runner.h, the same as cablesim run's)
// stepped from outside one control tick at a time. the caller is the
// controller: at each tick it reads the controller's input (the measured
// state, the reference, the time), sets one command per UAV and steps on;
// the physics and the inner loops run in between without it. the commands'
// mode, rate, delay and preview window are the scenario's controller.python
// settings (whatever its controller). the run folder is written by close().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/flight_controller.h"
#include "sim/run_folder.h"
#include "sim/runner.h"

namespace cablesim::sim {

// the commands a Python controller's mode gives the inner loops
CommandMode command_mode(scenario::CommandKind k);

// a controller whose commands are set from outside before each step: its
// step holds them (one node per UAV) and is charged the thread CPU time since
// mark() (the caller's thinking between the input and the command)
class ExternalFlight : public FlightController {
 public:
  // controller.python's rate, mode and delay; one command per UAV
  explicit ExternalFlight(const scenario::Scenario& s);

  const char* name() const override { return "python"; }
  double rate() const override { return spec_.rate; }
  CommandMode mode() const override { return command_mode(spec_.mode); }
  int plan_nodes() const override { return 1; }
  double node_dt() const override { return 1.0 / spec_.rate; }
  double max_delay() const override { return spec_.delay; }
  StepCost step(const ControlInput& in, Plan& plan) override;

  // the next step's command of every UAV (the fields of the mode are used)
  std::vector<CommandNode>& command() { return cmd_; }
  // the caller got its input now
  void mark();

 protected:
  const scenario::PythonSpec& spec() const { return spec_; }
  // the cost of a step: the thread CPU time since mark(), the spec's delay
  StepCost cost_since_mark() const;

 private:
  scenario::PythonSpec spec_;
  std::vector<CommandNode> cmd_;
  double cpu0_ = 0;
};

class Stepper {
 public:
  // the run's folder and records (throws as run_scenario); the first tick
  // is not reached yet (advance)
  Stepper(const scenario::Scenario& s, const RunOptions& opt);
  ~Stepper();
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  // runs the loop to the next control tick: true at one (its input:
  // input(), the command to set: controller().command()), false once the
  // run has ended. never allocates
  bool advance();
  // the tick's step with the command set, then on to the next tick: false
  // once the run has ended
  bool step() { return finish_tick() && advance(); }
  // ends the run at this tick, status crashed (a bad command): why, at the current time
  void fail(const std::string& why);
  // whether the loop waits at a control tick, and whether the run has ended
  bool at_tick() const { return at_tick_; }
  bool ended() const { return ended_; }

  const ControlInput& input() const { return run_->loop().closed_loop()->control_input(); }
  ExternalFlight& controller() { return *ctl_; }
  const scenario::Scenario& scenario() const { return s_; }

  // ends the run where it is (before its end: status interrupted, "closed
  // before the end"), writes the summary and moves the files into the run
  // folder; once (throws std::runtime_error as run_scenario)
  RunResult close();
  bool closed() const { return closed_; }

 private:
  // the tick's step with the command set, the physics step of the tick
  // finished (no further): false once the run has ended
  bool finish_tick();
  const scenario::Scenario s_;
  RunOptions opt_;
  RunFolder folder_;
  ExternalFlight* ctl_ = nullptr;
  std::unique_ptr<Run> run_;
  bool at_tick_ = false, ended_ = false, closed_ = false;
  RunResult result_;
};

}  // namespace cablesim::sim
