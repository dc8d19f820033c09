// truth metrics of the simulated system (not of any prediction), computed every
// physics step from MuJoCo's forces and the bridge's measurement.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "bridge/bridge.h"
#include "models/index.h"

namespace cablesim::bridge {

// a cable below this tension (N) counts as slack
inline constexpr double kSlackTension = 1e-3;

struct Truth {
  std::vector<double> tension;   // N, per cable, from constraint or spring force
  std::vector<double> thrust;    // N, per UAV, collective (sum of its rotors)
  std::vector<double> s_z;       // z of s_i in the load frame (dimensionless)
  std::vector<double> sigma;     // N, thrust vector of UAV i dotted with s_i
  std::vector<double> distance;  // m, n x n row-major: UAV i to cable j's segment (diagonal 0)
  std::vector<double> span;      // m, per cable, straight distance from UAV to attach point
  std::vector<bool> slack;       // per cable, tension below kSlackTension
  double distance_min = 0;       // m, over i != j
  double position_error = 0;     // m, load CoM to the reference position
  double attitude_error = 0;     // rad, load attitude to the reference attitude
};

// distance from point x to the segment a-b, m
double point_segment_distance(const Vec3& x, const Vec3& a, const Vec3& b);

class TruthMetrics {
 public:
  explicit TruthMetrics(const models::ModelIndex& ix) : ix_(ix) {}
  Truth make_truth() const;
  // reference: load CoM position (world, m) and attitude (w x y z); never allocates
  void compute(const mjData* d, const Measurement& meas, const Vec3& ref_p, const Vec4& ref_q,
               Truth& out) const;

 private:
  models::ModelIndex ix_;
};

}  // namespace cablesim::bridge
