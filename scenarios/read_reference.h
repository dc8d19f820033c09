// the reader of the `reference` section (set point, waypoints, a CSV file or
// an analytic shape), strict like every section: errors name file, line,
// column and key path (for a CSV, its own line and column).
#pragma once

#include <string>

#include "scenarios/yaml_reader.h"

namespace cablesim::scenario {

// a unit quaternion (w x y z) at key, tolerating hand-typed digits (norm
// within 1e-3 of 1); returned normalised
Arr4 unit_quaternion(MapReader& r, const std::string& key, const Arr4& def);

// the map r of `reference` into s.reference (the load section already read)
void read_reference(MapReader& r, Scenario& s);

}  // namespace cablesim::scenario
