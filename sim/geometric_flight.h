// the cooperative geometric controller (controller/cooperative.h) as a
// flight controller: the measured load and the reference at the step's time
// in, one position-mode command per UAV out (held until the next step). it
// believes the NMPC's nominal model (nmpc.model) and, like the NMPC, its
// commands take effect after nmpc.delay (or its measured CPU time).
#pragma once

#include <vector>

#include "controller/cooperative.h"
#include "sim/flight_controller.h"

namespace cablesim::sim {

class GeometricFlight : public FlightController {
 public:
  // throws std::invalid_argument on settings the controller refuses
  explicit GeometricFlight(const scenario::Scenario& s);

  const char* name() const override { return "geometric"; }
  double rate() const override { return s_.geometric.rate; }
  CommandMode mode() const override { return CommandMode::position; }
  int plan_nodes() const override { return 1; }
  double node_dt() const override { return 1.0 / s_.geometric.rate; }
  double max_delay() const override;
  StepCost step(const ControlInput& in, Plan& plan) override;

  const controller::CooperativeOutput& output() const { return out_; }

 private:
  const scenario::Scenario& s_;
  controller::CooperativeController ctl_;
  controller::CooperativeOutput out_;
  std::vector<double> heading_;
};

// the controller's parameters from the scenario (its nominal load and cables
// are the NMPC's model)
controller::CooperativeParams cooperative_params(const scenario::Scenario& s);

}  // namespace cablesim::sim
