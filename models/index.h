// ids of the named parts of a generated model (see models/mjcf.h), resolved
// once after compilation so that the run loop never looks names up.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

namespace cablesim::models {

enum class CableKind { tendon_rigid, tendon_elastic, rope };

struct ModelIndex {
  int load_body = -1;
  int load_geom = -1;
  int floor_geom = -1;                     // -1: no floor
  CableKind cable_kind = CableKind::tendon_rigid;
  std::vector<int> uav_body;               // per UAV
  std::vector<int> attach_site;            // per UAV, on the load
  std::vector<int> uav_site;               // per UAV, at its CoM
  std::vector<std::array<int, 4>> rotor;   // actuator id per UAV and rotor (not 4 i + k: models/mjcf.h)
  std::vector<int> cable_tendon;           // tendon cables
  std::vector<int> cable_spring;           // elastic cables: spring actuator
  std::vector<int> cable_end;              // rope cables: equality at the load
  std::vector<std::vector<int>> rope_segments;  // rope cables: segment bodies

  // throws std::runtime_error naming the missing part
  static ModelIndex resolve(const mjModel* m, int n_uavs);
  int n_uavs() const { return static_cast<int>(uav_body.size()); }
};

// compile MJCF text; throws std::runtime_error with MuJoCo's message
mjModel* compile_mjcf(const std::string& xml);

// cable i's tension, N (>= 0), from the constraint or spring force of the last mj_forward
double cable_tension(const mjData* d, const ModelIndex& ix, int i);
// straight distance from the UAV's CoM to its attach point, m
double cable_span(const mjData* d, const ModelIndex& ix, int i);

}  // namespace cablesim::models
