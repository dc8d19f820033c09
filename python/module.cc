// the compiled part of the cablesim Python package: scenarios loaded with the
// command line's checks and errors, and runs returning their summary.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pyctl/convert.h"
#include "pyctl/python_flight.h"
#include "scenarios/keys.h"
#include "scenarios/scenario.h"
#include "sim/adapters.h"
#include "sim/run_summary.h"
#include "sim/runner.h"
#include "sim/stepper.h"

namespace py = pybind11;
using namespace cablesim;

namespace {

// "key=value" overrides from a dict: strings as they are, anything else as
// JSON text (which YAML reads), converted by the caller's json module
std::vector<std::string> overrides_of(const py::dict& d) {
  const py::object dumps = py::module_::import("json").attr("dumps");
  std::vector<std::string> out;
  for (const auto& [k, v] : d) {
    const std::string value = py::isinstance<py::str>(v) ? v.cast<std::string>() : dumps(v).cast<std::string>();
    out.push_back(py::str(k).cast<std::string>() + "=" + value);
  }
  return out;
}

// the summary as a dict, through its JSON text
py::object summary_dict(const sim::RunSummary& r) {
  return py::module_::import("json").attr("loads")(sim::summary_json(r));
}

// (without its video: the package renders it through cablesim render)
py::object run(const scenario::Scenario& s, const std::string& out_dir) {
  scenario::Scenario copy = s;
  copy.video.enabled = false;
  sim::RunOptions o;
  o.out_dir = out_dir;
  sim::RunSummary r;
  {
    py::gil_scoped_release release;
    r = sim::run_scenario(copy, o);
  }
  return summary_dict(r);
}

// the lockstep loop (sim/stepper.h) from Python: reset() starts a run and
// returns the first tick's observation, step(command) flies it to the next
// tick (without the GIL) and returns its observation, None once the run has
// ended; close() writes the run folder
class Simulation {
 public:
  Simulation(const scenario::Scenario& s, std::string out_dir) : s_(s), out_dir_(std::move(out_dir)) {}

  py::object reset(std::optional<unsigned> seed) {
    close();
    scenario::Scenario s = s_;
    if (seed) s.seed = *seed;
    sim::RunOptions o;
    o.out_dir = out_dir_;
    stepper_ = std::make_unique<sim::Stepper>(s, o);
    ticks_ = 0;
    bool at = false;
    {
      py::gil_scoped_release release;
      at = stepper_->advance();
    }
    return at ? tick_observation() : py::none();
  }

  py::object step(py::handle command) {
    if (!stepper_ || stepper_->closed()) throw std::runtime_error("no run: call reset() first");
    if (!stepper_->at_tick()) throw std::runtime_error("the run has ended: call close() or reset()");
    const std::string wrong = pyctl::read_command(command, stepper_->scenario().python.mode, stepper_->controller().command());
    if (!wrong.empty()) {
      char at[64];
      std::snprintf(at, sizeof at, " (t = %.6g s)", stepper_->input().t);
      const std::string why = "the lockstep controller step " + std::to_string(ticks_) + ": " + wrong;
      stepper_->fail(why);
      throw py::value_error(why + at);
    }
    ++ticks_;
    bool at = false;
    {
      py::gil_scoped_release release;
      at = stepper_->step();
    }
    return at ? tick_observation() : py::none();
  }

  // the summary of the run (closing it first)
  py::object close() {
    if (!stepper_) return summary_;
    if (!stepper_->closed()) {
      sim::RunSummary r;
      {
        py::gil_scoped_release release;
        r = stepper_->close();
      }
      summary_ = summary_dict(r);
    }
    return summary_;
  }

  bool done() const { return !stepper_ || !stepper_->at_tick(); }
  double time() const { return stepper_ && stepper_->at_tick() ? stepper_->input().t : 0.0; }
  py::dict info() const { return pyctl::controller_info(s_); }

 private:
  py::object tick_observation() const {
    return pyctl::observation(stepper_->input(), stepper_->scenario().python, ticks_);
  }

  const scenario::Scenario s_;
  const std::string out_dir_;
  std::unique_ptr<sim::Stepper> stepper_;
  long ticks_ = 0;
  py::object summary_ = py::none();
};

// the lockstep loop driven from C++ with one constant command (the bench's
// reference, bench/python_lockstep.py): the wall time of every control
// period (s), from a tick to the next
std::vector<double> constant_command_times(const scenario::Scenario& s, const std::string& out_dir, py::handle command) {
  sim::RunOptions o;
  o.out_dir = out_dir;
  sim::Stepper st(s, o);
  std::vector<sim::CommandNode> cmd(s.uavs.size());
  const std::string wrong = pyctl::read_command(command, s.python.mode, cmd);
  if (!wrong.empty()) throw py::value_error(wrong);
  std::vector<double> times;
  times.reserve(static_cast<size_t>(s.duration * s.python.rate) + 2);
  py::gil_scoped_release release;
  for (bool at = st.advance(); at;) {
    const auto t0 = std::chrono::steady_clock::now();
    st.controller().command() = cmd;
    at = st.step();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  st.close();
  return times;
}

}  // namespace

PYBIND11_MODULE(_cablesim, m) {
  m.doc() = "cablesim: quadrotors carrying a rigid load on cables, simulated in MuJoCo";
  // the Python exception carrying file, line, column and key path (set by __init__.py)
  static py::object error_type = py::none();
  m.def("_set_error_type", [](py::object t) { error_type = std::move(t); });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenario::ScenarioError& e) {
      if (error_type.is_none()) throw;
      const py::object err = error_type(e.what(), e.file, e.line, e.column, e.key);
      PyErr_SetObject(error_type.ptr(), err.ptr());
    }
  });

  py::class_<scenario::Scenario>(m, "Scenario", "a loaded, checked scenario (every default filled in)")
      .def_property_readonly("name", [](const scenario::Scenario& s) { return s.name; })
      .def_property_readonly("source", [](const scenario::Scenario& s) { return s.source; })
      .def_property_readonly("duration", [](const scenario::Scenario& s) { return s.duration; })
      .def_property_readonly("uavs", [](const scenario::Scenario& s) { return s.uavs.size(); })
      .def_property_readonly("video", [](const scenario::Scenario& s) { return s.video.enabled; })
      .def_property_readonly("controller",
                             [](const scenario::Scenario& s) { return std::string(scenario::kControllers(s.controller)); })
      .def("to_yaml", [](const scenario::Scenario& s) { return scenario::to_yaml(s); },
           "the resolved scenario as YAML, as a run's scenario.yaml");

  m.def(
      "_load_scenario",
      [](const std::string& path, const py::dict& overrides) { return sim::load_scenario(path, overrides_of(overrides)); },
      py::arg("path"), py::arg("overrides") = py::dict());
  m.def(
      "_load_string",
      [](const std::string& text, const std::string& name, const py::dict& overrides) {
        scenario::Scenario s = scenario::load_string(text, name, overrides_of(overrides));
        sim::check(s);
        return s;
      },
      py::arg("text"), py::arg("name"), py::arg("overrides") = py::dict());
  m.def("_run", &run, py::arg("scenario"), py::arg("out_dir"));
  py::class_<Simulation>(m, "_Simulation")
      .def(py::init<const scenario::Scenario&, std::string>(), py::arg("scenario"), py::arg("out_dir"))
      .def("reset", &Simulation::reset, py::arg("seed") = py::none())
      .def("step", &Simulation::step, py::arg("command"))
      .def("close", &Simulation::close)
      .def_property_readonly("done", &Simulation::done)
      .def_property_readonly("t", &Simulation::time)
      .def_property_readonly("info", &Simulation::info);
  m.def("_constant_command_times", &constant_command_times, py::arg("scenario"), py::arg("out_dir"),
        py::arg("command"));
  // Python controllers named in a scenario run in this interpreter
  sim::set_python_maker(&pyctl::make_python_flight);
  m.def("mujoco_version", [] { return std::string(mj_versionString()); });
}
