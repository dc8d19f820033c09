// a Python controller named in a scenario (controller: {type: python,
// module, class}): a FlightController whose step calls the Python object's
// step(obs) with the observation of pyctl/convert.h and reads its command
// back. a step that raises or returns a bad command (wrong type, dtype or
// shape, not finite) makes the controller's failure(), which ends the run
// (status crashed) naming the controller and the step. its step's thread CPU
// time, the Python code's included, is its cost (timing: measured).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "scenarios/scenario.h"
#include "sim/flight_controller.h"
#include "sim/stepper.h"

namespace cablesim::pyctl {

namespace py = pybind11;

class PythonFlight : public sim::ExternalFlight {
 public:
  // imports the module (spec.path first on sys.path) and makes the object of
  // its class with controller_info(s); takes the GIL itself. throws
  // std::runtime_error naming the module and class if that fails
  explicit PythonFlight(const scenario::Scenario& s);
  ~PythonFlight() override;

  // takes the GIL for the call; never throws
  sim::StepCost step(const sim::ControlInput& in, sim::Plan& plan) override;
  const char* failure() const override { return failed_ ? failure_.c_str() : nullptr; }

 private:
  // the run ends: the controller, the step and what went wrong (the run loop adds the time)
  void fail(const std::string& what);

  std::string label_;  // "'module.Class'"
  py::object object_;
  long steps_ = 0;
  bool failed_ = false;
  std::string failure_;
};

// the maker of sim::set_python_maker for a process whose interpreter runs
// (the Python package)
std::unique_ptr<sim::FlightController> make_python_flight(const scenario::Scenario& s);

}  // namespace cablesim::pyctl
