// the scenario: every input of a run, loaded from YAML and validated.
// units are SI; frames: world (z up), load body frame (origin at the load's
// geometric centre), UAV body frame (origin at its centre of mass, z = thrust).
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller/geometric.h"
#include "controller/nmpc/params.h"
#include "render/video_options.h"

namespace cablesim::scenario {

using Arr3 = std::array<double, 3>;
using Arr4 = std::array<double, 4>;

enum class Integrator { euler, rk4, implicit };
enum class LoadShape { box, cylinder, sphere };
enum class CableModel { rigid, elastic, rope };

struct PhysicsSpec {
  double timestep = 0.001;            // s
  Integrator integrator = Integrator::rk4;
};

struct LoadSpec {
  double mass = 4.0;                  // kg
  LoadShape shape = LoadShape::box;
  Arr3 size{1.414, 1.414, 0.2};       // m, full extents (box: x y z; cylinder: diameter diameter height; sphere: diameter)
  Arr3 inertia{0, 0, 0};              // kg m^2, principal moments about the CoM (load axes)
  Arr3 com_offset{0, 0, 0};           // m, CoM in the load frame
  Arr3 position{0, 0, 0};             // m, world, initial position of the load frame origin
  Arr4 quaternion{1, 0, 0, 0};        // w x y z, initial attitude, load to world
};

struct UavSpec {
  double mass = 1.0;                  // kg
  Arr3 inertia{0.01, 0.01, 0.02};     // kg m^2, principal, body axes
  double arm_length = 0.2;            // m, centre to rotor
  double rotor_max_thrust = 12.0;     // N per rotor
  double rotor_time_constant = 0.0;   // s, first-order motor lag; 0 = ideal
  double yaw_moment_coefficient = 0.016;  // N m of yaw torque per N of thrust
  Arr3 attach{0, 0, 0};               // m, attach point of its cable, load frame
  double cable_length = 4.0;          // m
  double heading = 0.0;               // rad, reference yaw of the UAV (world)
};

struct CableSpec {
  CableModel model = CableModel::rigid;
  double stiffness = 20000;           // N/m, elastic and rope
  double damping = 50;                // N s/m, elastic and rope
  double mass = 0.0;                  // kg per cable, rope only
  int segments = 10;                  // rope only
};

struct LogSpec {
  double rate = 100;                  // Hz, rows per second of the time-series log
};

// how the UAVs are flown: the closed loop (NMPC and geometric inner loops), or
// the open-loop hover stand-in (each UAV holds its static hover thrust)
enum class ControllerKind { nmpc, hover };

// a pose of the load's centre of mass to reach at time t (world)
struct Waypoint {
  double t = 0;                       // s
  Arr3 position{0, 0, 0};             // m, world, load CoM
  Arr4 quaternion{1, 0, 0, 0};        // w x y z, load to world
};

struct ReferenceSpec {
  std::vector<Waypoint> waypoints;    // one entry: a constant set point
  double tension = 0;                 // N, reference of every cable's tension
};

struct NmpcSpec {
  double rate = 100;                  // Hz
  bool delay_measured = false;        // apply each solution after its real solve time
  double delay = 0;                   // s, fixed delay (when not measured)
  nmpc::NmpcParams params;            // model filled from the scenario's truth
};

struct InnerLoopSpec {
  inner_loop::Mode mode = inner_loop::Mode::attitude;
  double rate = 500;                  // Hz
  inner_loop::Gains gains;
  double max_tilt = 60;               // deg, position mode: largest tilt of the desired force
};

struct Scenario {
  std::string name = "scenario";
  std::string source;                 // file it was loaded from
  double duration = 10.0;             // s
  unsigned seed = 1;
  PhysicsSpec physics;
  std::optional<double> ground_height;  // m, z of the floor; none = no floor
  LoadSpec load;
  std::vector<UavSpec> uavs;          // 2..10
  CableSpec cable;
  // unit vectors s_i from UAV to attach point (world); empty = vertical
  std::vector<Arr3> initial_cable_directions;
  LogSpec log;
  ControllerKind controller = ControllerKind::nmpc;
  ReferenceSpec reference;
  NmpcSpec nmpc;
  InnerLoopSpec inner_loop;
  render::VideoOptions video;
};

// a scenario error: names the file, line, column (1-based) and key path.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, int line, int column, const std::string& key,
                const std::string& what);
  std::string file, key;
  int line, column;
};

// load, resolve defaults and validate; overrides are "key.path=value" strings
// applied before validation. throws ScenarioError.
Scenario load_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario load_string(const std::string& yaml, const std::string& name_for_errors,
                     const std::vector<std::string>& overrides = {});

// initial world positions of every attach point and every UAV (cables taut
// along initial_cable_directions), m
std::vector<Arr3> initial_attach_positions(const Scenario& s);
std::vector<Arr3> initial_uav_positions(const Scenario& s);

// the fully resolved scenario as YAML (every key, defaults filled in)
std::string to_yaml(const Scenario& s);

}  // namespace cablesim::scenario
