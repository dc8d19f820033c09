// generation of MuJoCo models (MJCF text) from a scenario.
// names in the generated model: bodies "load", "uav<i>"; sites "attach<i>"
// (load frame), "uav<i>_com", "uav<i>_rotor<k>"; actuators "uav<i>_rotor<k>"
// (thrust along body z, N, with reaction yaw torque); rigid and elastic cables
// are spatial tendons "cable<i>" (elastic ones add a tension-only spring
// actuator "cable<i>_spring"); rope cables are chains of bodies
// "cable<i>_seg<k>" welded to the load by an equality "cable<i>_end".
// actuator order (as MuJoCo requires, those without activation state first):
// the rotors of the UAVs without motor lag, the cable springs, then the rotors
// of the lagged UAVs, so a rotor's actuator id is not 4 i + k in general: it
// is models::ModelIndex::rotor[i][k].
#pragma once

#include <string>

#include "scenarios/scenario.h"

namespace cablesim::models {

// the whole system of the scenario, at its initial state
std::string build_mjcf(const scenario::Scenario& s);

// one UAV "uav0" at the origin with no load and no floor (inner-loop tests)
std::string single_uav_mjcf(const scenario::UavSpec& uav, double timestep);

}  // namespace cablesim::models
