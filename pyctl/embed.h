// Python controllers in a program: enable_embedded_python() makes the
// program's make_flight_controller (sim/flight_controller.h) build Python
// controllers, starting the interpreter (pybind11's embedding) at the first
// one. the cablesim program calls it when built with Python support.
#pragma once

namespace cablesim::pyctl {

void enable_embedded_python();

}  // namespace cablesim::pyctl
