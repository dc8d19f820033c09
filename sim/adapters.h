// the scenario's plain settings turned into the parameters of the libraries
// that run them (the NMPC, the inner loops), and the checks those libraries
// make of them, reported where the scenario set them.
#pragma once

#include <string>
#include <vector>

#include "controller/geometric.h"
#include "controller/nmpc/params.h"
#include "scenarios/scenario.h"

namespace cablesim::sim {

// the NMPC's bounds and penalties: a constraints section with its slack
nmpc::ConstraintParams constraint_params(const scenario::ConstraintsSpec& k, const scenario::SlackSpec& slack);
// the NMPC of the scenario: its settings, and its model, which is the
// simulated truth with the mismatch of nmpc.model applied
nmpc::NmpcParams nmpc_params(const scenario::Scenario& s);
// the inner loop of UAV i (its gains, rate and vehicle)
controller::Params inner_loop_params(const scenario::Scenario& s, int i);

// the load geometry as the NMPC knows it (load frame, from the geometric
// centre): the truth unless nmpc.model overrides it
struct NominalGeometry {
  scenario::Arr3 com_offset{0, 0, 0};  // m
  std::vector<scenario::Arr3> attach;  // m, per UAV
};
NominalGeometry nominal_geometry(const scenario::Scenario& s);

// the NMPC's and the inner loops' own checks of the scenario; throws
// scenario::ScenarioError located at the section they came from
void check(const scenario::Scenario& s);
// scenario::load_file and check
scenario::Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace cablesim::sim
