// the interface between the bridge and the inner loops: a flight controller
// sees the measured state (the load, its cables and every UAV, after the
// sensors), the load's reference (any preview it wants: the trajectory's
// at(t + tau)) and the time, and at its own rate makes a plan: per UAV a path
// of commands for the inner loops, node by node from its measurement time.
// the closed loop (sim/closed_loop.h) schedules its steps, holds its plans
// until their delay has passed and runs the inner loops on them. the NMPC
// (sim/nmpc_flight.h), the open-loop hover and the cooperative geometric
// controller (sim/geometric_flight.h) are its implementations.
#pragma once

#include <memory>
#include <vector>

#include "bridge/bridge.h"
#include "controller/nmpc/uav_reference.h"
#include "scenarios/scenario.h"
#include "sim/compute_timing.h"
#include "sim/reference.h"

namespace cablesim::sim {

// which commands a plan holds, and so which inner loop flies them
enum class CommandMode {
  position,  // p, v, a and the cable force fed forward (controller::Mode::position)
  attitude,  // collective thrust, attitude and body rate (controller::Mode::attitude)
  rotors     // open loop: each UAV's four rotors hold thrust / 4 (no inner loop)
};

// one command node of one UAV: the fields of its mode are used (position: p,
// v, a, cable_force; attitude: thrust, q, omega, cable_force; rotors: thrust)
using CommandNode = nmpc::UavReference;

// a plan: node k of UAV i applies at t0 + k dt (s) and is interpolated in
// between (nmpc::interpolate_uav_reference); a single node is held
struct Plan {
  double t0 = 0;       // s, time of the measurement it was made from
  double apply_t = 0;  // s, when it takes effect
  std::vector<std::vector<CommandNode>> uav;  // [uav][node]
};

// what a step saw
struct ControlInput {
  double t = 0;                                // s, measurement time
  double since = 0;                            // s, since the previous step was made (0 at the first)
  bool first = true;                           // no step was made before
  const bridge::Measurement* meas = nullptr;   // after the sensors
  const ReferenceTrajectory* reference = nullptr;
  // the computation takes simulated time (timing measured or modelled): the
  // plan's delay then counts from the end of the computation
  bool timed = false;
};

// what a phase of a step cost (sim/compute_timing.h charges it to the
// simulated clock) and, for the step itself, when its plan takes effect
struct StepCost {
  double cpu_s = 0;    // s, measured thread CPU time of the phase
  double model_s = 0;  // s, its deterministic modelled cost (before timing.cpu_scale)
  // s after the measurement (in.timed: after the end of the computation) at
  // which the plan takes effect
  double delay_s = 0;
};

class FlightController {
 public:
  virtual ~FlightController() = default;
  virtual const char* name() const = 0;
  // Hz, at which the closed loop calls step(); 0: once, at the start
  virtual double rate() const = 0;
  virtual CommandMode mode() const = 0;
  // nodes of a plan (at least 1) and their spacing (s)
  virtual int plan_nodes() const = 0;
  virtual double node_dt() const = 0;
  // the longest delay (s) a step may report: sizes the plans waiting for theirs
  virtual double max_delay() const = 0;
  // s of simulated computation the controller bounds its work per control
  // period to (a feedback and the next preparation); 0: unbounded
  virtual double budget_s() const { return 0; }
  // the part of a step that needs no measurement, run before step() for the
  // same tick (again if the step waits for a later tick); in.meas is the
  // measurement of the tick it was run at. default: none
  virtual StepCost prepare(const ControlInput& in);
  // one step: fills plan.uav (sized plan_nodes() per UAV) from in; never
  // allocates, never throws
  virtual StepCost step(const ControlInput& in, Plan& plan) = 0;
  // why the controller cannot go on (its last step failed: a Python
  // controller raised or returned a bad command), or null; the run then ends
  // with status crashed. default: never
  virtual const char* failure() const { return nullptr; }
};

// the controller the scenario names (throws std::invalid_argument on settings
// the controller refuses, and for a Python controller without a maker)
std::unique_ptr<FlightController> make_flight_controller(const scenario::Scenario& s);

// what makes the Python controllers (controller: {type: python}): set by a
// program or module that has Python (pyctl/, linked by the cablesim program
// built with Python support and by the Python package); none by default.
// the maker throws std::runtime_error when the module or class cannot be
// imported or made
using PythonMaker = std::unique_ptr<FlightController> (*)(const scenario::Scenario& s);
void set_python_maker(PythonMaker maker);
// the error of a Python controller in a program without Python support
inline constexpr char kNoPython[] =
    "a Python controller needs cablesim built with Python support (CMake option CABLESIM_PYTHON_MODULE, "
    "Debian's pybind11-dev and python3-dev)";
PythonMaker python_maker();

}  // namespace cablesim::sim
