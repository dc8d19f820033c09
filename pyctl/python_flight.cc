#include "pyctl/python_flight.h"

#include <stdexcept>

#include "pyctl/convert.h"

namespace cablesim::pyctl {

namespace {

// the controller's object: its module imported from spec.path, its class made with info
py::object make_object(const scenario::Scenario& s) {
  const scenario::PythonSpec& p = s.python;
  py::list path = py::module_::import("sys").attr("path");
  if (path.empty() || std::string(py::str(path[0])) != p.path) path.insert(0, p.path);
  const py::object module = py::module_::import("importlib").attr("import_module")(p.module);
  return module.attr(p.class_name.c_str())(controller_info(s));
}

}  // namespace

PythonFlight::PythonFlight(const scenario::Scenario& s)
    : sim::ExternalFlight(s), label_("'" + s.python.module + "." + s.python.class_name + "'") {
  py::gil_scoped_acquire gil;
  try {
    object_ = make_object(s);
    if (!py::hasattr(object_, "step")) throw std::runtime_error("it has no step method");
  } catch (const std::exception& e) {
    object_ = py::object();
    throw std::runtime_error("controller " + label_ + " (from " + spec().path + ") cannot be made: " + e.what());
  }
}

PythonFlight::~PythonFlight() {
  py::gil_scoped_acquire gil;
  object_ = py::object();
}

void PythonFlight::fail(const std::string& what) {
  failed_ = true;
  failure_ = "controller " + label_ + " step " + std::to_string(steps_) + ": " + what;
}

sim::StepCost PythonFlight::step(const sim::ControlInput& in, sim::Plan& plan) {
  mark();
  if (!failed_) {
    py::gil_scoped_acquire gil;
    try {
      const py::object cmd = object_.attr("step")(observation(in, spec(), steps_));
      const std::string wrong = read_command(cmd, spec().mode, command());
      if (!wrong.empty()) fail(wrong);
    } catch (py::error_already_set& e) {
      // the exception's type and message (its traceback is the controller's to print)
      fail("raised " + std::string(py::str(e.type().attr("__name__"))) + ": " + std::string(py::str(e.value())));
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  ++steps_;
  // (a failed step leaves the plan as it was)
  return failed_ ? cost_since_mark() : sim::ExternalFlight::step(in, plan);
}

std::unique_ptr<sim::FlightController> make_python_flight(const scenario::Scenario& s) {
  return std::make_unique<PythonFlight>(s);
}

}  // namespace cablesim::pyctl
