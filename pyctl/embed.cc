#include "pyctl/embed.h"

#include <pybind11/embed.h>

#include "pyctl/python_flight.h"

namespace cablesim::pyctl {

namespace {

// the interpreter, started once and finished at the program's exit; the
// loop's thread keeps the GIL (a controller's step takes it again)
void start_interpreter() {
  static py::scoped_interpreter interpreter{false};  // the program keeps its own signal handlers
}

std::unique_ptr<sim::FlightController> make_embedded(const scenario::Scenario& s) {
  start_interpreter();
  return make_python_flight(s);
}

}  // namespace

void enable_embedded_python() { sim::set_python_maker(&make_embedded); }

}  // namespace cablesim::pyctl
