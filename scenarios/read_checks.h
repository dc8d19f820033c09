// the checks the reader makes of a section once its keys are read (the
// sections without checks of their own take the first overload), and those
// of the whole scenario. each throws ScenarioError at the key it is about.
#pragma once

#include <string>

#include "scenarios/describe.h"
#include "scenarios/yaml_reader.h"

namespace cablesim::scenario {

template <class T>
void check_read(MapReader&, const T&) {}

void check_read(MapReader& r, const LoadSpec& l);
void check_read(MapReader& r, const UavSection& u);
void check_read(MapReader& r, const CableSpec& c);
void check_read(MapReader& r, const VideoSpec& v);
void check_read(MapReader& r, const PythonSpec& p);
void check_read(MapReader& r, const InScenario<InnerLoopSpec>& il);
void check_read(MapReader& r, const InScenario<NmpcSpec>& n);
void check_read(MapReader& r, const InScenario<ActuatorDisturbances>& a);
void check_read(MapReader& r, const InScenario<AeroDisturbances>& a);
void check_read(MapReader& r, const InScenario<SensingDisturbances>& s);
void check_read(MapReader& r, const InScenario<ComputationDisturbances>& c);
// the whole scenario: its name, the rope's resolution, the start geometry,
// the floor
void check_read(MapReader& top, const Scenario& s);

// principal moments of a physical rigid body (1e-12 tolerance)
void check_triangle(MapReader& r, const std::string& key, const Arr3& j);

}  // namespace cablesim::scenario
