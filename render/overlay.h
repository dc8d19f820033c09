// what a video frame shows besides the physical state: annotations of one instant.
#pragma once

#include <array>
#include <limits>
#include <vector>

namespace cablesim::render {

// tension limits that set the cable colours (N). a cable under `slack` is drawn grey;
// otherwise its colour goes from green (mid-range) to red at (or beyond) t_min or t_max.
// t_max <= t_min means no known limits: every taut cable is green.
struct TensionScale {
  double slack = 0.05;   // N, below this a cable counts as slack
  double t_min = 0.0;    // N
  double t_max = 0.0;    // N

  // throws std::invalid_argument
  void validate() const;
};

// rgba of a cable under tension t (N); NaN tension = unknown = white
std::array<float, 4> tension_colour(double t, const TensionScale& s);

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// per-frame annotations; NaN / empty = not available, that part is not drawn.
struct Overlay {
  double time = 0.0;                      // s, simulated time
  double pos_err = kUnknown;              // m, load position error
  double att_err_deg = kUnknown;          // deg, load attitude error
  double margin_min = kUnknown;           // smallest constraint margin (as logged)
  std::vector<double> cable_tension;      // N, per cable i (size = number of cables or 0)
  std::vector<double> rotor_thrust;       // N, per model actuator (size = nu or 0)

  // reference pose of the load: CoM position (world, m) and attitude (w x y z, load to world)
  bool has_reference = false;
  std::array<double, 3> ref_position{0, 0, 0};
  std::array<double, 4> ref_quaternion{1, 0, 0, 0};

  // the NMPC's prediction over the current horizon, nodes k = 0..N (path_nodes = N+1).
  // load_path: 3*path_nodes, load CoM, world m; uav_path: uav-major n*3*path_nodes, world m.
  int path_nodes = 0;
  std::vector<double> load_path;
  std::vector<double> uav_path;
};

}  // namespace cablesim::render
