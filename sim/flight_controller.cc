#include "sim/flight_controller.h"

#include <stdexcept>

#include "sim/geometric_flight.h"
#include "sim/nmpc_flight.h"

namespace cablesim::sim {

namespace {

// the open-loop stand-in: one step at the start, every UAV's rotors holding
// its static hover thrust (scenario::hover_thrusts) for good
class HoverFlight : public FlightController {
 public:
  explicit HoverFlight(const scenario::Scenario& s) : thrust_(scenario::hover_thrusts(s)) {}
  const char* name() const override { return "hover"; }
  double rate() const override { return 0; }
  CommandMode mode() const override { return CommandMode::rotors; }
  int plan_nodes() const override { return 1; }
  double node_dt() const override { return 1; }
  double max_delay() const override { return 0; }
  StepCost step(const ControlInput&, Plan& plan) override {
    for (size_t i = 0; i < plan.uav.size(); ++i) plan.uav[i][0].thrust = thrust_[i];
    return {};
  }

 private:
  std::vector<double> thrust_;
};

PythonMaker g_python_maker = nullptr;

}  // namespace

void set_python_maker(PythonMaker maker) { g_python_maker = maker; }

PythonMaker python_maker() { return g_python_maker; }

std::unique_ptr<FlightController> make_flight_controller(const scenario::Scenario& s) {
  switch (s.controller) {
    case scenario::ControllerKind::python:
      if (!g_python_maker) throw std::invalid_argument(kNoPython);
      return g_python_maker(s);
    case scenario::ControllerKind::hover: return std::make_unique<HoverFlight>(s);
    case scenario::ControllerKind::geometric: return std::make_unique<GeometricFlight>(s);
    case scenario::ControllerKind::nmpc: break;
  }
  return std::make_unique<NmpcFlight>(s);
}

StepCost FlightController::prepare(const ControlInput&) { return {}; }

}  // namespace cablesim::sim
