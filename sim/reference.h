// the load's pose reference in time: a constant set point, or timed waypoints
// joined by minimum-jerk (quintic) blends in position and slerp in attitude.
#pragma once

#include <vector>

#include "common/so3.h"
#include "scenarios/scenario.h"

namespace cablesim::sim {

struct PoseRef {
  Vec3 p = Vec3::Zero();      // m, world, load CoM
  Vec4 q = Vec4(1, 0, 0, 0);  // w x y z, load to world
};

class ReferenceTrajectory {
 public:
  explicit ReferenceTrajectory(const scenario::ReferenceSpec& spec);
  // the pose at time t (s); before the first waypoint its pose, after the last the last
  PoseRef at(double t) const;
  double tension() const { return tension_; }

 private:
  struct Point {
    double t;
    Vec3 p;
    Vec4 q;
  };
  std::vector<Point> points_;
  double tension_;
};

}  // namespace cablesim::sim
