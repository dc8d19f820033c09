// what a Python controller sees and returns, as NumPy arrays: the
// observation of a control step (the measured state, the reference over the
// preview window, the time), the controller's info dict, and the commands
// read back strictly (shape, dtype, finite values). one implementation for
// the lockstep loop (python/) and the controllers named in a scenario
// (python_flight.h), so both see and return the same. the caller holds the
// GIL. shapes, units and frames: docs/python.md.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/flight_controller.h"

namespace cablesim::pyctl {

namespace py = pybind11;

// the observation of the step in of controller step number `step`: a dict
// of float64 arrays (t, step, load_*, cable_*, uav_*, ref_*); the reference
// at t + k preview_dt for k < preview
py::dict observation(const sim::ControlInput& in, const scenario::PythonSpec& spec, long step);

// what the controller is made with: the team's size, the rates, the mode,
// the nominal model (masses, cable lengths, attach points) and the
// command's columns
py::dict controller_info(const scenario::Scenario& s);

// the columns of a command row in a mode (position: 12, attitude: 8)
int command_columns(scenario::CommandKind mode);

// reads the commands of every UAV from cmd (a float64 array of shape
// (uavs, command_columns(mode)), finite; attitude quaternions normalised)
// into out; returns what is wrong with it, or "" (out then filled)
std::string read_command(py::handle cmd, scenario::CommandKind mode, std::vector<sim::CommandNode>& out);

}  // namespace cablesim::pyctl
