// the compiled part of the cablesim Python package: scenarios loaded with the
// command line's checks and errors, and runs returning their summary.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "scenarios/keys.h"
#include "scenarios/scenario.h"
#include "sim/adapters.h"
#include "sim/run_summary.h"
#include "sim/runner.h"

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

py::object run(const scenario::Scenario& s, const std::string& out_dir, bool video) {
  scenario::Scenario copy = s;
  copy.video.enabled = video;
  sim::RunOptions o;
  o.out_dir = out_dir;
  sim::RunSummary r;
  {
    py::gil_scoped_release release;
    r = sim::run_scenario(copy, o);
  }
  return summary_dict(r);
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
  m.def("_run", &run, py::arg("scenario"), py::arg("out_dir"), py::arg("video") = false);
  m.def("mujoco_version", [] { return std::string(mj_versionString()); });
}
